//! Scans made from stations (no trajectory): an E57 file of a simulated
//! building against the hand-held scan of the same building, the real
//! apartment scanned from 16 stations (a folder of PCD files) against its
//! hand-drawn truth, and the refusals (scans not registered).

use crate::common::{ScratchDb, ingested_once, ok, root, run, score, shared, simulated_once, temp_dir, write_las};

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
    // measured: doors 5 of 5 (no false one), every room its own space with
    // its doors joined, IoU 0.868 (rooms 0.758-0.904), no edge through a wall
    assert_eq!(s["door_precision"], 1.0, "{s:?}");
    assert_eq!(s["door_recall"], 1.0, "{s:?}");
    assert_eq!(s["space_recall"], 1.0, "{s:?}");
    assert_eq!(s["oversegmented"], 0.0, "{s:?}");
    assert_eq!(s["undersegmented"], 0.0, "the living room and the corridor are two spaces: {s:?}");
    assert_eq!(s["conn_edge_recall"], 1.0, "{s:?}");
    assert!(s["space_iou_mean"] >= 0.85, "{s:?}");
    assert_eq!(s["wall_crossing_edges"], 0.0, "{s:?}");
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

/// The same station scans as LAS files, each in its scanner's own frame,
/// with a stations CSV of origins and rotations: the same doors, spaces and
/// polygons as the E57 they came from. A CSV row too few is refused, naming
/// the count and the files.
#[test]
fn las_per_station_with_a_stations_csv_matches_the_e57() {
    let dir = temp_dir("stations_las_csv");
    ok(&run("", &["simulate", "tiny", "--stations", "-o", dir.to_str().unwrap()]));
    let scans = indoorload::stations::e57::scans(&dir.join("scan.e57")).unwrap();
    let mut csv = String::from("station,x,y,z,qw,qx,qy,qz\n");
    let mut clouds = Vec::new();
    for sc in &scans {
        let (r, t) = (sc.pose.rotation, sc.pose.translation);
        let mut pts = Vec::new();
        sc.visit(65536, &mut |batch| {
            for p in batch {
                // back into the scanner's frame: Rᵀ (p − t)
                let d = [p[0] - t[0], p[1] - t[1], p[2] - t[2]];
                let l = [0, 1, 2].map(|j| r[0][j] * d[0] + r[1][j] * d[1] + r[2][j] * d[2]);
                pts.push([l[0], l[1], l[2], 0.0]);
            }
            Ok(())
        })
        .unwrap();
        let path = dir.join(format!("{}.las", sc.name));
        write_las(&path, &pts);
        clouds.push(path);
        let m = nalgebra::Matrix3::from_fn(|i, j| r[i][j]);
        let q = nalgebra::UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(m));
        csv += &format!("{},{},{},{},{},{},{},{}\n", sc.name, t[0], t[1], t[2], q.w, q.i, q.j, q.k);
    }
    let table = dir.join("stations.csv");
    std::fs::write(&table, &csv).unwrap();
    let db = ScratchDb::new("stations_las_csv");
    let mut args: Vec<&str> = vec!["ingest"];
    args.extend(clouds.iter().map(|c| c.to_str().unwrap()));
    args.extend(["--stations", table.to_str().unwrap(), "--dataset", "las"]);
    ok(&run(&db.url, &args));
    ok(&run(&db.url, &["ingest", dir.join("scan.e57").to_str().unwrap(), "--dataset", "e57"]));
    let (a, b) = (score(&db, &dir.join("truth.json"), "las"), score(&db, &dir.join("truth.json"), "e57"));
    for k in ["door_recall", "door_precision", "space_recall", "conn_edge_recall"] {
        assert_eq!(a[k], b[k], "{k}: LAS+CSV {a:?} vs E57 {b:?}");
    }
    assert_eq!(a["door_recall"], 1.0, "{a:?}");
    assert!((a["space_iou_mean"] - b["space_iou_mean"]).abs() <= 0.01, "LAS+CSV {a:?} vs E57 {b:?}");

    // one station missing from the CSV, the files not named after the rows
    let short: String = csv.lines().take(scans.len()).map(|l| format!("{l}\n")).collect();
    std::fs::write(&table, short.replace("s1,", "a1,")).unwrap();
    let out = run(&db.url, &args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(err.contains("stations.csv") && err.contains(&format!("{} stations but {} clouds", scans.len() - 1, scans.len())), "{err}");
}
