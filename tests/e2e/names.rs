//! Dataset names (issue 11): one rule in Rust (`db::check_name`) and SQL
//! (CHECK `dataset_name_rule` of migration V7), unique regardless of case
//! (`Scan` and `scan` would share the layer schema `ds_scan`).

use crate::common;
use common::*;

fn sql_str(s: &str) -> String {
    format!("'{}'", s.replace('\'', "''"))
}

#[test]
fn rust_and_sql_accept_the_same_names() {
    let db = ScratchDb::new("names");
    assert!(run(&db.url, &["datasets", "list"]).status.success());
    let regex = db.scalar(
        "SELECT substring(pg_get_constraintdef(oid) from $$name ~ '([^']*)'$$) FROM pg_constraint WHERE conname = 'dataset_name_rule'",
    );
    assert!(regex.starts_with('^'), "the CHECK's pattern: {regex}");
    let long = "x".repeat(63);
    let too_long = "x".repeat(64);
    for name in ["demo", "Scan_2019", "_x", "A1", "", "1scan", "a b", "x;drop table", "a-b", "é", "scän", &long, &too_long, "ds.x", "x\n"] {
        let rust = indoorload::db::check_name(name).is_ok();
        let sql = db.scalar(&format!("SELECT {} ~ {}", sql_str(name), sql_str(&regex))) == "t";
        assert_eq!(rust, sql, "{name:?}: Rust {rust}, SQL {sql}");
    }
    // The CHECK holds in the table: a bad name cannot be written by hand either.
    let out = std::process::Command::new("psql")
        .args([&db.url, "-qAtX", "-v", "ON_ERROR_STOP=1", "-c"])
        .arg("INSERT INTO indoor.dataset (pending_name, srid, voxel_size, origin_x, origin_y, origin_z, params, status) VALUES ('a-b', 0, 0.07, 0, 0, 0, '{}', 'loading')")
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("dataset_name_rule"));
}

#[test]
fn a_name_differing_only_by_case_is_refused_before_loading() {
    let db = ScratchDb::new("namecase");
    let dir = temp_dir("namecase");
    let (cloud, traj, _) = small_scan(&dir, [0.0, 0.0]);
    let (c, t) = (cloud.to_str().unwrap(), traj.to_str().unwrap());
    let out = run(&db.url, &["ingest", c, "--trajectory", t, "--dataset", "Scan", "--load-only"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let partitions = "SELECT count(*) FROM pg_tables WHERE schemaname = 'indoor' AND tablename ~ '_p[0-9]+$'";
    let before = db.scalar(partitions);

    let out = run(&db.url, &["ingest", c, "--trajectory", t, "--dataset", "scan", "--load-only"]);
    assert!(!out.status.success());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("differs only by case") && e.contains("\"Scan\""), "{e}");
    assert!(!e.contains("points/s"), "refused before reading the points: {e}");
    assert_eq!(db.scalar("SELECT string_agg(coalesce(name, pending_name), ',') FROM indoor.dataset"), "Scan", "no second row");
    assert_eq!(db.scalar(partitions), before, "no orphan partition");

    // The same name in the same case replaces, as always.
    let out = run(&db.url, &["ingest", c, "--trajectory", t, "--dataset", "Scan", "--load-only"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.dataset"), "1");

    // SQL enforces it too (an analyst's hand-written row).
    let out = std::process::Command::new("psql")
        .args([&db.url, "-qAtX", "-v", "ON_ERROR_STOP=1", "-c"])
        .arg("INSERT INTO indoor.dataset (name, srid, voxel_size, origin_x, origin_y, origin_z, params, status) VALUES ('SCAN', 0, 0.07, 0, 0, 0, '{}', 'ready')")
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("dataset_name_ci"), "{}", String::from_utf8_lossy(&out.stderr));
}

/// A database of a build before V7 (names unique only as written) holding
/// case twins: built with the migrations up to V6 only, as such a build left
/// it, then opened by this build, which applies V7 and everything after.
#[test]
fn an_old_database_with_case_twins_upgrades() {
    let db = ScratchDb::new("nametwins");
    let rt = tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap();
    rt.block_on(async {
        let mut c = indoorload::db::connect(&db.url).await.unwrap();
        indoorload::db::migrate_until(&mut c, 6).await.unwrap();
    });
    assert_eq!(db.scalar("SELECT max(version) FROM refinery_schema_history"), "6", "the state before V7");
    assert_eq!(db.scalar("SELECT count(*) FROM pg_indexes WHERE indexname = 'dataset_name_ci'"), "0");
    // The twins an earlier build allowed.
    db.query(
        "INSERT INTO indoor.dataset (name, srid, voxel_size, origin_x, origin_y, origin_z, params, status)
         VALUES ('scan', 0, 0.07, 0, 0, 0, '{}', 'ready'), ('Scan', 0, 0.07, 0, 0, 0, '{}', 'ready'), ('other', 0, 0.07, 0, 0, 0, '{}', 'ready')",
    );
    let out = run(&db.url, &["datasets", "list"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let last: i32 = db.scalar("SELECT max(version) FROM refinery_schema_history").parse().unwrap();
    assert!(last > 7, "V7 and the later migrations applied (last V{last})");
    let names = db.scalar("SELECT string_agg(name, ',' ORDER BY id) FROM indoor.dataset");
    let second = db.scalar("SELECT id FROM indoor.dataset WHERE name LIKE 'Scan%'");
    assert_eq!(names, format!("scan,Scan_{second},other"), "the older keeps its name");
    assert_eq!(db.scalar("SELECT count(*) FROM pg_indexes WHERE indexname = 'dataset_name_ci'"), "1");
    // The rule holds from now on.
    let out = std::process::Command::new("psql")
        .args([&db.url, "-qAtX", "-v", "ON_ERROR_STOP=1", "-c"])
        .arg("UPDATE indoor.dataset SET name = 'OTHER' WHERE name = 'scan'")
        .output()
        .unwrap();
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("dataset_name_ci"));
}

/// The gap between a load's INSERT and its advisory lock (issue 11): a sweep
/// of orphans running at the same time never removes a live load.
#[test]
fn an_orphan_sweep_never_removes_a_load_that_just_began() {
    let db = ScratchDb::new("sweepgap");
    assert!(run(&db.url, &["datasets", "list"]).status.success());
    let rt = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().unwrap();
    rt.block_on(async {
        let loader = indoorload::db::connect(&db.url).await.unwrap();
        let mut sweeper = indoorload::db::connect(&db.url).await.unwrap();
        let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let s2 = stop.clone();
        let sweep = tokio::spawn(async move {
            let mut n = 0;
            while !s2.load(std::sync::atomic::Ordering::SeqCst) {
                indoorload::db::dataset::collect_orphans(&mut sweeper).await.unwrap();
                // The sweep takes the free locks it probes; give them back.
                sweeper.batch_execute("SELECT pg_advisory_unlock_all()").await.unwrap();
                n += 1;
            }
            n
        });
        for i in 0..150 {
            let d = indoorload::db::dataset::NewDataset {
                name: format!("live_{i}"),
                srid: 0,
                grid: indoorload::grid::Grid::new([0.0; 3], 0.07),
                params: serde_json::json!({}),
                source_cloud: None,
                source_trajectory: None,
            };
            let id = indoorload::db::dataset::begin(&loader, &d).await.unwrap();
            tokio::task::yield_now().await;
            let n: i64 = loader.query_one("SELECT count(*) FROM indoor.dataset WHERE id = $1", &[&id]).await.unwrap().get(0);
            assert_eq!(n, 1, "load {i} (id {id}) was swept while alive");
        }
        stop.store(true, std::sync::atomic::Ordering::SeqCst);
        let sweeps = sweep.await.unwrap();
        assert!(sweeps > 10, "the sweep ran alongside ({sweeps} times)");
    });
}
