//! Regression tests for rooms leaking into each other (issue 10), on
//! buildings of the second, independent scanner model
//! (`../shared/bench/simscan.py --scene R`), each chosen for the kinds of
//! opening that merged rooms before:
//!
//! | seed | kinds |
//! |---|---|
//! | 3 | an opening up to the ceiling (walked), a floor-to-door-height glass pane beside a door, a door in a 6 cm partition across the corridor with its leaf at 90° |
//! | 14 | a 1.4 m door whose leaf stands flat against the corridor wall, a glass pane |
//! | 2 | a door in a partition across a corridor narrower than `doors.fallback.max_width` (no wall sheet: found by the fallback, by its lintel), a glass pane whose head gave a false *above* door open to the ceiling |
//! | 24 | an unwalked door in a thin partition across the corridor (no wall sheet, nothing walked beyond it: cut under its lintel, `leaks::lintels`) |
//! | 22 | a 1.6 m glass pane beside a walked door upstairs, whose room's floor reached through under the pane (its head bars the footprint) |
//!
//! Each is scanned, ingested with the full extraction and scored: no space
//! may hold two rooms (`undersegmented = 0`), none may be split, every
//! walked door joins its two rooms in the connectivity graph, and the floor
//! polygons are the rooms (mean IoU ≥ 0.9).

use crate::common;

use common::*;
use std::collections::HashMap;

fn scan_and_score(seed: u32) -> (ScratchDb, HashMap<String, f64>) {
    let dir = simscan_once(seed);
    let cloud = simscan_cloud(&dir);
    let db = ScratchDb::new(&format!("leak{seed}"));
    let name = format!("r{seed}");
    ok(&run(&db.url, &["ingest", cloud.to_str().unwrap(), "--trajectory", dir.join("trajectory.txt").to_str().unwrap(), "--dataset", &name]));
    let s = score(&db, &dir.join("truth.json"), &name);
    (db, s)
}

/// Scans, ingests and checks seed `seed`; returns its scratch database for more checks.
fn assert_rooms_apart(seed: u32) -> ScratchDb {
    let (db, s) = scan_and_score(seed);
    assert_eq!(s["undersegmented"], 0.0, "seed {seed}: a space holds two rooms");
    assert_eq!(s["oversegmented"], 0.0, "seed {seed}: a room is split");
    assert_eq!(s["space_recall"], 1.0, "seed {seed}");
    assert_eq!(s["conn_edge_recall"], 1.0, "seed {seed}: a walked door does not join its two rooms");
    assert_eq!(s["wall_crossing_edges"], 0.0, "seed {seed}");
    assert!(s["space_iou_mean"] >= 0.9, "seed {seed}: space IoU {}", s["space_iou_mean"]);
    // No door joins a space to itself, and the run reports no suspected leak.
    let name = format!("r{seed}");
    let self_joined = db.scalar(&format!(
        "SELECT count(*) FROM indoor.door d JOIN indoor.dataset s ON s.id = d.dataset_id WHERE s.name = '{name}' AND d.space_a = d.space_b"
    ));
    assert_eq!(self_joined, "0");
    let flagged = db.scalar(&format!("SELECT coalesce(stats->'leaks'->>'suspect_doors', 'missing') FROM indoor.dataset WHERE name = '{name}'"));
    assert_eq!(flagged, "0", "seed {seed}: stats.leaks.suspect_doors");
    db
}

#[test]
fn full_height_opening_glass_beside_a_door_and_a_thin_partition_with_its_leaf_at_90_degrees() {
    assert_rooms_apart(3);
}

#[test]
fn a_wide_door_with_its_leaf_flat_against_the_corridor_wall() {
    assert_rooms_apart(14);
}

#[test]
fn a_partition_door_in_a_narrow_corridor_and_a_glass_pane_head() {
    assert_rooms_apart(2);
}

/// The run cut at least one unwalked doorway under its lintel (`stats.leaks.lintel_cuts`).
fn assert_lintel_cut(db: &ScratchDb, seed: u32) {
    let cuts = db.scalar(&format!("SELECT coalesce(stats->'leaks'->>'lintel_cuts', 'missing') FROM indoor.dataset WHERE name = 'r{seed}'"));
    assert!(cuts.parse::<u32>().is_ok_and(|n| n >= 1), "seed {seed}: stats.leaks.lintel_cuts = {cuts}");
}

#[test]
fn an_unwalked_door_in_a_thin_partition_keeps_the_unvisited_corridor_out() {
    let db = assert_rooms_apart(24);
    assert_lintel_cut(&db, 24);
}

#[test]
fn a_glass_pane_beside_a_door_upstairs_keeps_the_room_to_its_side_of_the_wall() {
    assert_rooms_apart(22);
}
