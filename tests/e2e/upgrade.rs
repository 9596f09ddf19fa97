//! Upgrades (issue 11): a database made and loaded by the release at commit
//! 3bfa16b works with this build — data intact, every command works on the old
//! dataset — and this build's functions and views are installed again whenever
//! their text changes, without losing the QGIS layer schemas.
//!
//! The old database is the checked-in dump `tests/fixtures/upgrade-3bfa16b/`
//! (scripts/make-upgrade-fixture.sh builds that release once and makes it);
//! the old binary's first step on the upgraded database, its refinery
//! migrations, is replayed with the migrations it embedded (V1-V5).

use crate::common;
use crate::support;

use common::{ScratchDb, run, simulated_once, temp_dir};

fn ok(out: &std::process::Output, what: &str) -> String {
    assert!(out.status.success(), "{what}: {}\n{}", String::from_utf8_lossy(&out.stderr), String::from_utf8_lossy(&out.stdout));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Row counts of one dataset in every table, as one comparable line.
fn counts(db: &ScratchDb, name: &str) -> String {
    db.scalar(&format!(
        "SELECT concat_ws(' ', d.n_points, (SELECT count(*) FROM indoor.point p WHERE p.dataset_id = d.id),
            (SELECT count(*) FROM indoor.trajectory t WHERE t.dataset_id = d.id),
            (SELECT count(*) FROM indoor.voxel v WHERE v.dataset_id = d.id),
            (SELECT count(*) FROM indoor.wall_voxel v WHERE v.dataset_id = d.id),
            (SELECT count(*) FROM indoor.door x WHERE x.dataset_id = d.id),
            (SELECT count(*) FROM indoor.space x WHERE x.dataset_id = d.id),
            (SELECT count(*) FROM indoor.node x WHERE x.dataset_id = d.id),
            (SELECT count(*) FROM indoor.edge x WHERE x.dataset_id = d.id))
         FROM indoor.dataset d WHERE d.name = '{name}'"
    ))
}

/// Every point of dataset `name` in id order: x, y, z, GPS time (as the server prints them: exact).
fn points_text(db: &ScratchDb, name: &str) -> Vec<String> {
    db.query(&format!(
        "SELECT concat_ws(' ', ST_X(p.geom), ST_Y(p.geom), ST_Z(p.geom), coalesce(p.gps_time, 'NaN'))
         FROM indoor.point p JOIN indoor.dataset d ON d.id = p.dataset_id WHERE d.name = '{name}' ORDER BY p.id"
    ))
}

/// [`points_text`] parsed.
fn points(db: &ScratchDb, name: &str) -> Vec<[f64; 4]> {
    points_text(db, name)
    .iter()
    .map(|l| {
        let v: Vec<f64> = l.split(' ').map(|x| x.parse().unwrap()).collect();
        [v[0], v[1], v[2], v[3]]
    })
    .collect()
}

/// V10 stores the points of a per-point dataset as patches at 0.1 mm from the
/// dataset's grid origin (migrations/V10__point_patches.sql): each coordinate
/// moves by at most half that step.
const PATCH_TOLERANCE_M: f64 = 0.5 * 0.0001 + 1e-9;

/// What must survive the conversion: every point, in file order, each
/// coordinate within [`PATCH_TOLERANCE_M`], its GPS time exactly.
fn assert_points_survive(before: &[[f64; 4]], after: &[[f64; 4]]) {
    assert_eq!(before.len(), after.len(), "every point kept");
    let mut worst = 0.0f64;
    for (n, (a, b)) in before.iter().zip(after).enumerate() {
        for c in 0..3 {
            let d = (a[c] - b[c]).abs();
            worst = worst.max(d);
            assert!(d <= PATCH_TOLERANCE_M, "point {n}: coordinate {c} moved {d} m ({a:?} -> {b:?})");
        }
        assert!(a[3] == b[3] || (a[3].is_nan() && b[3].is_nan()), "point {n}: GPS time {} -> {}", a[3], b[3]);
    }
    eprintln!("upgrade: {} points, largest coordinate change {worst:.2e} m", before.len());
}

#[test]
fn a_database_of_release_3bfa16b_upgrades_and_every_command_works() {
    // The database release 3bfa16b made: `simulate tiny`, `ingest … --dataset old_scan`.
    let db = ScratchDb::new("upgrade");
    common::restore_old_release_dump(&db);
    // The old release's migrations are the ones its database records (refinery's checksums agree).
    common::old_release_migrate(&db).expect("release 3bfa16b's migrations on its own database");
    let dir = temp_dir("upgrade");
    assert_eq!(db.scalar("SELECT count(*) FROM refinery_schema_history"), "5");
    let before = counts(&db, "old_scan");
    let points_before = points(&db, "old_scan");
    assert!(points_before.len() > 1000, "the old release loaded the points");
    let doors_before: i64 = db.scalar("SELECT count(*) FROM indoor.door").parse().unwrap();
    assert!(doors_before > 0, "the old release found doors: {before}");

    // The current build migrates (V6…) and installs its functions; nothing of the data changes.
    let list = ok(&run(&db.url, &["datasets", "list"]), "datasets list");
    assert!(list.contains("old_scan"), "{list}");
    assert_eq!(counts(&db, "old_scan"), before, "data intact after the upgrade");
    let points_after = points(&db, "old_scan");
    assert_points_survive(&points_before, &points_after);
    assert!(db.scalar("SELECT count(*) FROM refinery_schema_history").parse::<i64>().unwrap() >= 6);
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.sql_version"), indoorload::db::install::ROUTINES.len().to_string());
    // The QGIS layers were re-published and answer.
    assert_eq!(db.scalar("SELECT count(*) FROM ds_old_scan.doors"), doors_before.to_string());
    assert!(db.scalar("SELECT count(*) FROM public.layer_styles WHERE f_table_schema = 'ds_old_scan'").parse::<i64>().unwrap() >= 11);

    // Every command on the old dataset.
    let gml = dir.join("old.gml");
    ok(&run(&db.url, &["export", "--dataset", "old_scan", "--format", "indoorgml", "-o", &gml.display().to_string()]), "export indoorgml");
    let text = std::fs::read_to_string(&gml).unwrap();
    assert!(text.contains("IndoorFeatures") && text.contains("Transition"), "an IndoorGML document");
    let gj = dir.join("old.geojson");
    ok(&run(&db.url, &["export", "--dataset", "old_scan", "--format", "geojson", "-o", &gj.display().to_string()]), "export geojson");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&gj).unwrap()).unwrap();
    assert!(v["features"].as_array().unwrap().len() as i64 > doors_before);
    let png = dir.join("old.png");
    ok(&run(&db.url, &["plot", "--dataset", "old_scan", "-o", &png.display().to_string()]), "plot");
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
    let ends = db.query(
        "SELECT n.id FROM indoor.node n JOIN indoor.dataset d ON d.id = n.dataset_id
         WHERE d.name = 'old_scan' AND n.graph = 'navigation' AND n.kind = 'space' ORDER BY n.id",
    );
    assert!(ends.len() >= 2, "two rooms: {ends:?}");
    let route = ok(&run(&db.url, &["route", "--dataset", "old_scan", "--from", &ends[0], "--to", &ends[ends.len() - 1]]), "route");
    assert!(route.contains(" m over "), "{route}");
    // SQL API of the new build on the old data.
    let n: i64 = db.scalar(&format!("SELECT count(*) FROM indoor.route('old_scan', {}, {})", ends[0], ends[ends.len() - 1])).parse().unwrap();
    assert!(n >= 1);
    let processed = ok(&run(&db.url, &["process", "--dataset", "old_scan"]), "process");
    assert!(processed.contains("doors"), "{processed}");
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.door").parse::<i64>().unwrap(), doors_before, "the same doors after re-processing");
    let d = simulated_once("tiny", &[]).display().to_string();
    ok(&run(&db.url, &["ingest", &format!("{d}/cloud.laz"), "--trajectory", &format!("{d}/trajectory.txt"), "--dataset", "new_scan"]), "new ingest");

    // The old binary (its first step, the migrations) refuses the upgraded database with a clear message and changes nothing
    // (refinery 0.10 aborts on applied migrations it does not know): no silent downgrade.
    let before_old = counts(&db, "old_scan");
    let points_old = points_text(&db, "old_scan");
    let err = common::old_release_migrate(&db).expect_err("the old release's migrations refuse the upgraded database");
    assert!(err.contains("missing from the filesystem"), "{err}");
    assert_eq!(counts(&db, "old_scan"), before_old);
    assert!(points_text(&db, "old_scan") == points_old, "the old binary changed no point");
    let list = ok(&run(&db.url, &["datasets", "list"]), "datasets list");
    assert!(list.contains("old_scan") && list.contains("new_scan"), "{list}");

    ok(&run(&db.url, &["datasets", "drop", "old_scan"]), "drop");
    assert_eq!(db.scalar("SELECT count(*) FROM pg_namespace WHERE nspname = 'ds_old_scan'"), "0");
    assert_eq!(db.scalar("SELECT count(*) FROM pg_tables WHERE schemaname = 'indoor' AND tablename ~ '_p[0-9]+$'"), "6", "only new_scan's partitions");
}

#[test]
fn changed_functions_are_reinstalled_and_layers_survive() {
    let db = support::example_db("reinstall");
    support::publish_with_library(&db);
    assert_eq!(db.scalar("SELECT count(*) FROM ds_example.doors"), "3");
    // Pretend the installed text of two files is another build's.
    db.query("UPDATE indoor.sql_version SET hash = 'other' WHERE file IN ('30_layers.sql', '32_api.sql')");
    // Its function had another return type (CREATE OR REPLACE alone cannot change that).
    db.query("DROP FUNCTION indoor.doors_narrower_than(text, double precision)");
    db.query("CREATE FUNCTION indoor.doors_narrower_than(dataset text, w double precision) RETURNS integer LANGUAGE sql AS 'SELECT 0'");
    let err = run(&db.url, &["datasets", "list"]);
    assert!(err.status.success(), "{}", String::from_utf8_lossy(&err.stderr));
    assert!(String::from_utf8_lossy(&err.stderr).contains("installed the SQL functions"), "{}", String::from_utf8_lossy(&err.stderr));
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.sql_version WHERE hash = 'other'"), "0");
    // The real function is back, the layer schema is there again.
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.doors_narrower_than('example', 5)"), "3");
    assert_eq!(db.scalar("SELECT count(*) FROM ds_example.doors"), "3");
    // Nothing to do the next time.
    let again = run(&db.url, &["datasets", "list"]);
    assert!(!String::from_utf8_lossy(&again.stderr).contains("installed the SQL functions"));

    // A user's view over an indoorload view stops the upgrade with a clear message and nothing changes.
    db.query("CREATE VIEW public.my_subspaces AS SELECT * FROM indoor.subspace");
    db.query("UPDATE indoor.sql_version SET hash = 'other' WHERE file = '17_subspace.sql'");
    let out = run(&db.url, &["datasets", "list"]);
    assert!(!out.status.success());
    let msg = String::from_utf8_lossy(&out.stderr);
    assert!(msg.contains("my_subspaces") && msg.contains("depend on them"), "{msg}");
    assert_eq!(db.scalar("SELECT count(*) FROM ds_example.doors"), "3", "rolled back: the layers are still there");
    db.query("DROP VIEW public.my_subspaces");
    let out = run(&db.url, &["datasets", "list"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}
