//! Ingest against a real PostGIS: counts, precision, atomic replace, bad input, the LAS corpus, Ctrl-C.

use crate::common;
use common::*;
use std::path::Path;
use std::time::{Duration, Instant};

fn ok(out: &std::process::Output) {
    assert!(out.status.success(), "failed: {}\n{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// One clear error: non-zero exit, exactly one `error:` line naming `needle`, no panic.
fn fails_clearly(out: &std::process::Output, needle: &str) {
    let e = stderr(out);
    assert!(!out.status.success(), "should fail: {e}");
    assert!(!e.contains("panicked"), "panic: {e}");
    let errs: Vec<&str> = e.lines().filter(|l| l.starts_with("error:")).collect();
    assert_eq!(errs.len(), 1, "one error line expected: {e}");
    assert!(errs[0].contains(needle), "error should mention {needle:?}: {}", errs[0]);
}

#[test]
fn ingest_keeps_full_precision_and_fills_every_raw_table() {
    let db = ScratchDb::new("ingest");
    let dir = temp_dir("ingest");
    let (cloud, traj, n) = small_scan(&dir, [85000.123, 446000.456]);
    let out = run(&db.url, &["ingest", cloud.to_str().unwrap(), "--trajectory", traj.to_str().unwrap(), "--dataset", "room", "--srid", "28992", "--load-only"]);
    ok(&out);
    assert_eq!(db.scalar("SELECT n_points FROM indoor.dataset WHERE name = 'room'"), n.to_string());
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.point p JOIN indoor.dataset d ON d.id = p.dataset_id WHERE d.name = 'room'"), n.to_string());
    // The first point is the floor corner: exact to the LAS 1 mm scale.
    let xy = db.scalar("SELECT ST_X(geom)::numeric(12,3) || ',' || ST_Y(geom)::numeric(12,3) || ',' || ST_SRID(geom) FROM indoor.point WHERE id = 0");
    assert_eq!(xy, "85000.123,446000.456,28992");
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.trajectory"), "101");
    // Every point lies in a voxel that is kept (all voxels here hold >= 2 points) and the counts add up.
    assert_eq!(db.scalar("SELECT sum(n_points) FROM indoor.voxel"), n.to_string());
    // Voxel centres (indoor.voxel_center) sit inside their voxel on the dataset grid, and every
    // point's voxel is there; a load stores no centres (V15: walkable voxels get theirs later).
    let bad = db.scalar(
        "SELECT count(*) FROM indoor.voxel v JOIN indoor.dataset d ON d.id = v.dataset_id, indoor.voxel_center(v.dataset_id, v.i, v.j, v.k) c
         WHERE floor((ST_X(c) - d.origin_x) / d.voxel_size) <> v.i OR floor((ST_Y(c) - d.origin_y) / d.voxel_size) <> v.j
            OR floor((ST_Z(c) - d.origin_z) / d.voxel_size) <> v.k OR ST_SRID(c) <> 28992",
    );
    assert_eq!(bad, "0");
    let outside = db.scalar(
        "SELECT count(*) FROM indoor.point p JOIN indoor.dataset d ON d.id = p.dataset_id
         WHERE NOT EXISTS (SELECT 1 FROM indoor.voxel v WHERE v.dataset_id = p.dataset_id
             AND (v.i, v.j, v.k) = (floor((ST_X(p.geom) - d.origin_x) / d.voxel_size)::int, floor((ST_Y(p.geom) - d.origin_y) / d.voxel_size)::int, floor((ST_Z(p.geom) - d.origin_z) / d.voxel_size)::int))",
    );
    assert_eq!(outside, "0");
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.voxel WHERE geom IS NOT NULL"), "0");
    // The trajectory voxels form a path at 1.3 m: one layer, ~ 3 m / 7 cm long.
    let tv: i64 = db.scalar("SELECT count(*) FROM indoor.trajectory_voxel").parse().unwrap();
    assert!((40..=50).contains(&tv), "{tv}");
    assert_eq!(db.scalar("SELECT count(DISTINCT k) FROM indoor.trajectory_voxel"), "1");
    let stats = db.scalar("SELECT stats->'stages'->'ingest'->>'input' FROM indoor.dataset");
    assert_eq!(stats, n.to_string());
    assert_eq!(db.scalar("SELECT status FROM indoor.dataset"), "loaded");
}

#[test]
fn rerun_replaces_the_dataset_atomically_and_migration_is_a_noop() {
    let db = ScratchDb::new("replace");
    let dir = temp_dir("replace");
    let a = dir.join("a.las");
    let b = dir.join("b.las");
    write_las(&a, &(0..1000).map(|i| [i as f64 * 0.01, 0.0, 0.0, 1.0]).collect::<Vec<_>>());
    write_las(&b, &(0..500).map(|i| [i as f64 * 0.01, 1.0, 0.0, 1.0]).collect::<Vec<_>>());
    ok(&run(&db.url, &["ingest", a.to_str().unwrap(), "--dataset", "s", "--load-only"]));
    let old_id = db.scalar("SELECT id FROM indoor.dataset WHERE name = 's'");
    ok(&run(&db.url, &["ingest", b.to_str().unwrap(), "--dataset", "s", "--load-only"]));
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.dataset"), "1");
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.point"), "500");
    let left = db.scalar(&format!("SELECT count(*) FROM pg_tables WHERE schemaname = 'indoor' AND tablename LIKE '%\\_p{old_id}'"));
    assert_eq!(left, "0", "the old dataset's partitions are gone");
    // A second dataset is independent of the first.
    ok(&run(&db.url, &["ingest", a.to_str().unwrap(), "--load-only"]));
    assert_eq!(db.scalar("SELECT string_agg(name || ':' || n_points, ',' ORDER BY name) FROM indoor.dataset"), "a:1000,s:500");
    ok(&run(&db.url, &["datasets", "drop", "a"]));
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.point"), "500");
    // Every migration ran once (numbers may have gaps: V6..V11 are reserved for other branches).
    let files = std::fs::read_dir(root().join("migrations")).unwrap().filter(|e| e.as_ref().unwrap().file_name().to_string_lossy().starts_with('V')).count();
    assert_eq!(db.scalar("SELECT count(*) FROM refinery_schema_history"), files.to_string());
    assert_eq!(db.scalar("SELECT count(DISTINCT version) FROM refinery_schema_history"), files.to_string());
    let listed = String::from_utf8_lossy(&run(&db.url, &["datasets", "list"]).stdout).into_owned();
    assert!(listed.contains("s ") && !listed.contains("\na "), "{listed}");
}

fn corrupt(path: &Path, at: u64, bytes: &[u8]) {
    use std::io::{Seek, SeekFrom, Write};
    let mut f = std::fs::OpenOptions::new().write(true).open(path).unwrap();
    f.seek(SeekFrom::Start(at)).unwrap();
    f.write_all(bytes).unwrap();
}

#[test]
fn bad_input_fails_with_one_clear_error_and_leaves_earlier_data_intact() {
    let db = ScratchDb::new("bad");
    let dir = temp_dir("bad");
    let (cloud, traj, n) = small_scan(&dir, [0.0, 0.0]);
    let c = cloud.to_str().unwrap();
    let t = traj.to_str().unwrap();
    ok(&run(&db.url, &["ingest", c, "--trajectory", t, "--dataset", "keep", "--load-only"]));

    let truncated = dir.join("truncated.las");
    std::fs::copy(&cloud, &truncated).unwrap();
    let len = std::fs::metadata(&truncated).unwrap().len();
    std::fs::OpenOptions::new().write(true).open(&truncated).unwrap().set_len(len / 2).unwrap();
    let signature = dir.join("signature.las");
    std::fs::copy(&cloud, &signature).unwrap();
    corrupt(&signature, 0, b"XXXX");
    let nan = dir.join("nan.las");
    std::fs::copy(&cloud, &nan).unwrap();
    corrupt(&nan, 131, &f64::NAN.to_le_bytes()); // x scale factor
    let w = |name: &str, body: &str| {
        let p = dir.join(name);
        std::fs::write(&p, body).unwrap();
        p.to_str().unwrap().to_string()
    };
    let empty = w("empty.txt", "");
    let one = w("one.txt", "%time x y z\n1000 0 0 1.3\n");
    let text = w("text.txt", "%time x y z\n1000 0 0 1.3\n1001 zero 0 1.3\n");
    let unsorted = w("unsorted.txt", "%time x y z\n1000 0 0 1.3\n999 0 0 1.3\n");
    let late = w("late.txt", "%time x y z\n5000 0 0 1.3\n5001 1 0 1.3\n");
    let broken_laz = shared().join("data/real/las-corpus/laszip/broken_compressor.laz");

    let cases: Vec<(Vec<String>, &str)> = vec![
        (vec!["ingest".into(), dir.join("missing.las").to_str().unwrap().into(), "--trajectory".into(), t.into(), "--dataset".into(), "keep".into()], "missing.las"),
        (vec!["ingest".into(), truncated.to_str().unwrap().into(), "--trajectory".into(), t.into(), "--dataset".into(), "keep".into()], "truncated"),
        (vec!["ingest".into(), signature.to_str().unwrap().into(), "--trajectory".into(), t.into(), "--dataset".into(), "keep".into()], "not a LAS"),
        (vec!["ingest".into(), broken_laz.to_str().unwrap().into(), "--load-only".into(), "--dataset".into(), "keep".into()], "broken_compressor.laz"),
        (vec!["ingest".into(), nan.to_str().unwrap().into(), "--trajectory".into(), t.into(), "--dataset".into(), "keep".into()], "non-finite"),
        (vec!["ingest".into(), c.into(), "--trajectory".into(), empty.clone(), "--dataset".into(), "keep".into()], "0 sample"),
        (vec!["ingest".into(), c.into(), "--trajectory".into(), one, "--dataset".into(), "keep".into()], "1 sample"),
        (vec!["ingest".into(), c.into(), "--trajectory".into(), text, "--dataset".into(), "keep".into()], "text.txt:3"),
        (vec!["ingest".into(), c.into(), "--trajectory".into(), unsorted, "--dataset".into(), "keep".into()], "sorted"),
        (vec!["ingest".into(), c.into(), "--trajectory".into(), late, "--dataset".into(), "keep".into()], "no time overlap"),
        (vec!["ingest".into(), c.into(), "--trajectory".into(), t.into(), "--dataset".into(), "keep; DROP TABLE x".into()], "plain identifier"),
        (vec!["ingest".into(), c.into(), "--dataset".into(), "keep".into()], "--trajectory is required"),
        (vec!["ingest".into(), c.into(), "--trajectory".into(), t.into(), "--dataset".into(), "keep".into(), "--srid".into(), "4326".into(), "--load-only".into()], "geographic"),
        (vec!["ingest".into(), c.into(), "--trajectory".into(), t.into(), "--dataset".into(), "keep".into(), "--voxel-size=-1".into()], "voxel.size"),
    ];
    for (args, needle) in &cases {
        let a: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
        fails_clearly(&run(&db.url, &a), needle);
    }
    let down = run("postgres://postgres@127.0.0.1:1/nowhere", &["ingest", c, "--trajectory", t, "--load-only"]);
    fails_clearly(&down, "cannot connect");

    assert_eq!(db.scalar("SELECT count(*) FROM indoor.dataset"), "1");
    assert_eq!(db.scalar("SELECT n_points || ' ' || status FROM indoor.dataset WHERE name = 'keep'"), format!("{n} loaded"));
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.point"), n.to_string());
    let parts = db.scalar("SELECT count(*) FROM pg_inherits i JOIN pg_class c ON c.oid = i.inhrelid WHERE c.relkind = 'r'");
    let tables = db.scalar("SELECT count(*) FROM pg_tables WHERE schemaname = 'indoor' AND tablename ~ '_p[0-9]+$'");
    assert_eq!(parts, tables, "no standalone (unattached) partition tables left");
}

fn las_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            las_files(&p, out);
        } else if matches!(p.extension().and_then(|e| e.to_str()), Some("las" | "laz")) {
            out.push(p);
        }
    }
}

#[test]
fn real_las_corpus_loads_with_the_right_count_or_fails_clearly() {
    let corpus = shared().join("data/real/las-corpus");
    assert!(corpus.is_dir(), "{} missing: CI has ../shared beside the project", corpus.display());
    let db = ScratchDb::new("corpus");
    let mut files = Vec::new();
    las_files(&corpus, &mut files);
    files.sort();
    assert!(files.len() >= 90, "corpus has {} files", files.len());
    let (mut loaded, mut failed) = (0, 0);
    for (i, f) in files.iter().enumerate() {
        let name = format!("c{i}");
        let started = Instant::now();
        let mut child = std::process::Command::new(bin())
            .env("DATABASE_URL", &db.url)
            .args(["ingest", f.to_str().unwrap(), "--load-only", "--dataset", &name, "--quiet"])
            .stderr(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        loop {
            if child.try_wait().unwrap().is_some() {
                break;
            }
            if started.elapsed() > Duration::from_secs(60) {
                let _ = child.kill();
                panic!("{} hangs", f.display());
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let out = child.wait_with_output().unwrap();
        let e = stderr(&out);
        assert!(!e.contains("panicked"), "{}: {e}", f.display());
        if out.status.success() {
            let header_count = las::Reader::from_path(f).map(|r| r.header().number_of_points());
            let db_count: u64 = db.scalar(&format!("SELECT count(*) FROM indoor.point p JOIN indoor.dataset d ON d.id = p.dataset_id WHERE d.name = '{name}'")).parse().unwrap();
            assert_eq!(Some(db_count), header_count.ok(), "{}", f.display());
            loaded += 1;
        } else {
            let errs: Vec<&str> = e.lines().filter(|l| l.starts_with("error:")).collect();
            assert_eq!(errs.len(), 1, "{}: {e}", f.display());
            let fname = f.file_name().unwrap().to_str().unwrap();
            assert!(errs[0].contains(fname), "{}: the error names the file: {}", f.display(), errs[0]);
            failed += 1;
        }
    }
    eprintln!("corpus: {loaded} loaded, {failed} failed clearly");
    assert!(loaded >= 80, "{loaded} loaded, {failed} failed");
    for broken in ["broken_coder.laz", "broken_compressor.laz", "broken_size.laz", "broken_type.laz", "broken_version.laz", "1.2-no-points.las"] {
        assert!(files.iter().any(|f| f.ends_with(broken)));
    }
    // The malformed files must not have produced datasets.
    let names = db.query("SELECT source_cloud FROM indoor.dataset");
    for broken in ["broken_coder.laz", "broken_compressor.laz", "broken_size.laz", "broken_type.laz", "broken_version.laz", "1.2-no-points.las"] {
        assert!(!names.iter().any(|n| n.ends_with(broken)), "{broken} was loaded");
    }
}

#[test]
fn ctrl_c_midway_leaves_no_partial_dataset() {
    let db = ScratchDb::new("sigint");
    let dir = temp_dir("sigint");
    let big = dir.join("big.las");
    let pts: Vec<[f64; 4]> = (0..3_000_000).map(|i| [(i % 2000) as f64 * 0.01, (i / 2000) as f64 * 0.01, 0.0, 1.0 + i as f64 * 1e-5]).collect();
    write_las(&big, &pts);
    let child = std::process::Command::new(bin())
        .env("DATABASE_URL", &db.url)
        .args(["ingest", big.to_str().unwrap(), "--load-only", "--dataset", "big"])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the load has registered itself, then interrupt.
    let started = Instant::now();
    loop {
        let n = db.query("SELECT count(*) FROM pg_tables WHERE schemaname = 'indoor' AND tablename LIKE 'point_patch_p%'");
        if n.first().map(|s| s != "0").unwrap_or(false) {
            break;
        }
        assert!(started.elapsed() < Duration::from_secs(60), "load never started");
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(200));
    let pid = child.id().to_string();
    assert!(std::process::Command::new("kill").args(["-INT", &pid]).status().unwrap().success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130), "{}", stderr(&out));
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.dataset"), "0");
    assert_eq!(db.scalar("SELECT count(*) FROM pg_tables WHERE schemaname = 'indoor' AND tablename ~ '_p[0-9]+$'"), "0");
}

#[test]
fn a_local_scan_is_georeferenced_by_transform() {
    let db = ScratchDb::new("georef");
    let dir = temp_dir("georef");
    let (cloud, traj, n) = small_scan(&dir, [0.0, 0.0]);
    // Rotate 90° about z, then move to RD coordinates.
    let out = run(
        &db.url,
        &["ingest", cloud.to_str().unwrap(), "--trajectory", traj.to_str().unwrap(), "--dataset", "geo", "--load-only", "--srid", "28992", "--transform", "85000,446000,10,90"],
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(db.scalar("SELECT srid FROM indoor.dataset WHERE name = 'geo'"), "28992");
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.point"), n.to_string());
    // The local point (x, y, z) lands at (85000 - y, 446000 + x, z + 10).
    let b = db.scalar("SELECT round(min(ST_X(geom))::numeric, 3) || ' ' || round(max(ST_X(geom))::numeric, 3) || ' ' || round(min(ST_Y(geom))::numeric, 3) || ' ' || round(min(ST_Z(geom))::numeric, 3) FROM indoor.point");
    assert_eq!(b, "84997.000 85000.000 446000.000 10.000");
    // The trajectory moved with it: its first sample was (0.5, 1.5, 1.3).
    let t = db.scalar("SELECT round(ST_X(geom)::numeric, 3) || ' ' || round(ST_Y(geom)::numeric, 3) || ' ' || round(ST_Z(geom)::numeric, 3) FROM indoor.trajectory WHERE seq = 0");
    assert_eq!(t, "84998.500 446000.500 11.300");
    assert_eq!(db.scalar("SELECT ST_SRID(geom) FROM indoor.point LIMIT 1"), "28992");
    // A transform that is not one is named.
    let out = run(&db.url, &["ingest", cloud.to_str().unwrap(), "--dataset", "geo2", "--load-only", "--transform", "1,2,3"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--transform \"1,2,3\": 3 numbers"), "{}", String::from_utf8_lossy(&out.stderr));
}
