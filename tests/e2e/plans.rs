//! Buildings of our own plan families (`indoorload simulate
//! plan:<family>:<seed>`, crates/indoorload-sim/src/plans), each chosen for
//! a failure class the families found, simulated, ingested with the full
//! extraction and scored (`../shared/bench/score.py`):
//!
//! | plan | class |
//! |---|---|
//! | `corridors:4` | a U-shaped corridor whose inner corner lines up with the open leaf of a door across it: a false door open to the ceiling at the corner split the corridor (a jamb that is a corridor's side wall, `doors::measure`); routes round its corners were 1.26 × the walk at p90 along the medial axis (`subspace::corners`) |
//! | `corridors:8` | a 1.91 m double door, both leaves open, between the corridor's end and a room: wider than the old `doors.max_width` of 1.8 m, missed, the corridor and the room one space |

use crate::common;

use common::*;

/// Simulate, ingest and score `plan:<family>:<seed>`; every door found and
/// no false one, no space split or merged, every walked door in the
/// connectivity graph, no edge through a wall, routes within the targets.
fn assert_plan_right(family: &str, seed: u32) -> std::collections::HashMap<String, f64> {
    let name = format!("plan:{family}:{seed}");
    let dir = simulated_once(&name, &[]);
    assert!(dir.join("scene.toml").is_file(), "{name}: simulate writes its scene file");
    let db = ScratchDb::new(&format!("plan_{family}{seed}"));
    let dataset = format!("{family}_{seed}");
    ingest_scene(&db, &dir, &dataset, true);
    let s = score(&db, &dir.join("truth.json"), &dataset);
    for key in ["door_recall", "door_precision", "space_recall", "conn_edge_recall"] {
        assert_eq!(s[key], 1.0, "{name}: {key}: {s:?}");
    }
    for key in ["oversegmented", "undersegmented", "wall_crossing_edges"] {
        assert_eq!(s[key], 0.0, "{name}: {key}: {s:?}");
    }
    assert!(s["route_ratio_median"] <= 1.10 && s["route_ratio_p90"] <= 1.20, "{name}: routes {s:?}");
    assert!(s["space_iou_mean"] >= 0.93, "{name}: {s:?}");
    s
}

#[test]
fn a_u_corridor_is_not_cut_at_its_corner_and_its_routes_cut_the_corners() {
    let s = assert_plan_right("corridors", 4);
    assert!(s["route_ratio_p90"] <= 1.16, "the corners are cut: {s:?}");
}

#[test]
fn a_double_door_of_1_9_m_is_found() {
    assert_plan_right("corridors", 8);
}
