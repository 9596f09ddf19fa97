//! Scans made from stations (no trajectory): an E57 file of a simulated
//! building against the hand-held scan of the same building, the real
//! apartment scanned from 16 stations (a folder of PCD files) against its
//! hand-drawn truth, and the refusals (scans not registered).

use crate::common::{ScratchDb, ingested_once, ok, root, run, score, shared, simulated_once, temp_dir};

/// `simulate tiny --stations` (one station per waypoint, 5) written as an
/// E57 file and ingested: the same doors and spaces as the hand-held scan
/// of the building, polygons no worse than 0.02 IoU below it.
#[test]
fn e57_of_stations_scores_like_the_hand_held_scan() {
    let dir = temp_dir("stations_e57");
    let out = ok(&run("", &["simulate", "tiny", "--stations", "-o", dir.to_str().unwrap()]));
    assert!(out.contains("5 stations"), "{out}");
    let e57 = dir.join("scan.e57");
    let db = ScratchDb::new("stations_e57");
    let log = ok(&run(&db.url, &["ingest", e57.to_str().unwrap(), "--dataset", "st"]));
    assert!(log.contains("s5"), "the stations are listed: {log}");
    // the derived walk: five stands of 60 s on one clock
    assert_eq!(db.scalar("SELECT max(t) - min(t) >= 300 FROM indoor.trajectory tr JOIN indoor.dataset d ON d.id = tr.dataset_id WHERE d.name = 'st'"), "t");
    let st = score(&db, &dir.join("truth.json"), "st");

    let hand = ingested_once("tiny");
    let hh = score(hand, &simulated_once("tiny", &[]).join("truth.json"), "tiny");
    for k in ["door_recall", "door_precision", "space_recall", "conn_edge_recall"] {
        assert_eq!(st[k], hh[k], "{k}: stations {st:?} vs hand-held {hh:?}");
    }
    assert_eq!(st["door_recall"], 1.0, "{st:?}");
    assert_eq!(st["door_precision"], 1.0, "{st:?}");
    // The stations see the floor denser than the walker's fan does (0.989 against 0.957 when measured):
    // no worse than the hand-held scan by more than 0.02.
    assert!(st["space_iou_mean"] >= hh["space_iou_mean"] - 0.02, "IoU: stations {st:?} vs hand-held {hh:?}");
}

/// The real apartment (16 registered PCD scans with their viewpoints) goes
/// through `ingest` as a folder and scores against the truth drawn by hand
/// (tests/fixtures/apartment16/TRUTH.md). What it reaches now is held here
/// so that it cannot get worse unseen.
#[test]
fn apartment16_from_its_folder_of_stations() {
    let scans = shared().join("data/real/indoor/apartment16");
    let db = ScratchDb::new("stations_apartment");
    let log = ok(&run(&db.url, &["ingest", scans.to_str().unwrap(), "--dataset", "apt"]));
    assert!(log.contains("16 stations") || log.matches("scan").count() >= 16, "{log}");
    let s = score(&db, &root().join("tests/fixtures/apartment16/truth.json"), "apt");
    assert_eq!(s["door_precision"], 1.0, "{s:?}");
    assert!(s["door_recall"] >= 0.4, "{s:?}");
    assert!(s["space_recall"] >= 0.66, "{s:?}");
    assert!(s["space_iou_mean"] >= 0.40, "{s:?}");
}

/// Two PCD scans each in its own frame (both at the origin) are refused as
/// not registered, and no dataset is left behind.
#[test]
fn unregistered_pcd_pair_is_refused() {
    let dir = temp_dir("stations_pcl_pair");
    for f in ["room_scan1.pcd", "room_scan2.pcd"] {
        std::fs::copy(shared().join("data/real/indoor/pcl").join(f), dir.join(f)).unwrap();
    }
    let db = ScratchDb::new("stations_pcl");
    let out = run(&db.url, &["ingest", dir.to_str().unwrap(), "--dataset", "pair"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(err.contains("not registered") && err.contains("room_scan1") && err.contains("room_scan2"), "{err}");
    if db.scalar("SELECT to_regclass('indoor.dataset') IS NOT NULL") == "t" {
        assert_eq!(db.scalar("SELECT count(*) FROM indoor.dataset WHERE name = 'pair'"), "0");
    }
}
