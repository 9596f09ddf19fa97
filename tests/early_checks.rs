//! Early input checks (issue 11): bad inputs are refused before the first
//! COPY row, with a message naming the problem, and leave no dataset and no
//! orphan partition.

mod common;
use common::*;
use std::io::{Seek, SeekFrom, Write};

/// No dataset row and no partition table of any dataset.
fn nothing_left(db: &ScratchDb) {
    assert!(run(&db.url, &["datasets", "list"]).status.success());
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.dataset"), "0", "no dataset row");
    assert_eq!(db.scalar("SELECT count(*) FROM pg_tables WHERE schemaname = 'indoor' AND tablename ~ '_p[0-9]+$'"), "0", "no orphan partition");
}

fn refused(out: &std::process::Output, needles: &[&str]) -> String {
    let e = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!out.status.success(), "should fail: {e}");
    assert!(!e.contains("panicked"), "{e}");
    for n in needles {
        assert!(e.contains(n), "error should mention {n:?}: {e}");
    }
    assert!(!e.contains("points/s") && !e.contains("stages:"), "refused before loading: {e}");
    e
}

#[test]
fn a_nan_header_bound_is_refused() {
    let db = ScratchDb::new("nanbounds");
    let dir = temp_dir("nanbounds");
    let (cloud, traj, _) = small_scan(&dir, [0.0, 0.0]);
    // LAS 1.2 header: min x is the f64 at byte 187.
    let mut f = std::fs::OpenOptions::new().write(true).open(&cloud).unwrap();
    f.seek(SeekFrom::Start(187)).unwrap();
    f.write_all(&f64::NAN.to_le_bytes()).unwrap();
    drop(f);
    let out = run(&db.url, &["ingest", cloud.to_str().unwrap(), "--trajectory", traj.to_str().unwrap(), "--dataset", "nan"]);
    refused(&out, &["room.las", "bounds are not usable", "NaN"]);
    nothing_left(&db);
}

#[test]
fn a_trajectory_in_another_frame_or_a_stray_sample_is_refused() {
    let db = ScratchDb::new("trajframe");
    let dir = temp_dir("trajframe");
    let (cloud, _, _) = small_scan(&dir, [85000.0, 446000.0]);
    let c = cloud.to_str().unwrap();
    // The whole walk in the scanner's local frame while the cloud is in EPSG:28992 coordinates.
    let local = dir.join("local.txt");
    write_trajectory(&local, &(0..=100).map(|i| [1000.0 + i as f64 * 0.1, 0.5 + i as f64 * 0.03, 1.5, 1.3]).collect::<Vec<_>>());
    let out = run(&db.url, &["ingest", c, "--trajectory", local.to_str().unwrap(), "--dataset", "frame", "--srid", "28992"]);
    refused(&out, &["local.txt", "sample 0", "outside the cloud's bounds", "another frame"]);
    // One broken sample 10 km away (it would densify into millions of voxels).
    let stray = dir.join("stray.txt");
    let mut s: Vec<[f64; 4]> = (0..=100).map(|i| [1000.0 + i as f64 * 0.1, 85000.5 + i as f64 * 0.03, 446001.5, 1.3]).collect();
    s[57][1] += 10_000.0;
    write_trajectory(&stray, &s);
    let out = run(&db.url, &["ingest", c, "--trajectory", stray.to_str().unwrap(), "--dataset", "stray", "--srid", "28992"]);
    refused(&out, &["stray.txt", "sample 57", "t = 1005.700"]);
    nothing_left(&db);
}

#[test]
fn a_byte_order_mark_before_the_trajectory_header_is_ignored() {
    let db = ScratchDb::new("bom");
    let dir = temp_dir("bom");
    let (cloud, traj, _) = small_scan(&dir, [0.0, 0.0]);
    let text = std::fs::read_to_string(&traj).unwrap();
    let bom = dir.join("bom.txt");
    std::fs::write(&bom, format!("\u{feff}{text}")).unwrap();
    let out = run(&db.url, &["ingest", cloud.to_str().unwrap(), "--trajectory", bom.to_str().unwrap(), "--dataset", "bom", "--load-only"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.trajectory"), "101", "every sample, the header recognised");
}
