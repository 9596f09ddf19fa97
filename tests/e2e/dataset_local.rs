//! Dataset-local statements (issue 11, docs/scale.md): with two datasets
//! loaded, the plan of each statement the extraction, `process`, `plot`,
//! `export` and the QGIS layers run against the partitioned tables (and the
//! statements that clear or read the per-dataset rows of the plain tables)
//! names only the one dataset's partitions, and every plain table it reads
//! is filtered on `dataset_id`: the property that lets the tables be
//! distributed by `dataset_id` (Citus-style colocation).
//!
//! Not covered here: the statements inside the plpgsql functions of
//! the stage files of `sql/` (`12_doors.sql` … `16_graph.sql`; EXPLAIN of a
//! call shows only the call).

use crate::common;
use common::*;

/// Every "Relation Name" of a JSON plan with the node's conditions.
fn relations(plan: &serde_json::Value, out: &mut Vec<(String, String)>) {
    match plan {
        serde_json::Value::Object(m) => {
            // A ModifyTable node names its target; the scan under it carries the conditions.
            let target = m.get("Node Type").and_then(|v| v.as_str()) == Some("ModifyTable");
            if let Some(r) = m.get("Relation Name").and_then(|v| v.as_str()).filter(|_| !target) {
                let conds: Vec<String> = ["Index Cond", "Filter", "Recheck Cond"]
                    .iter()
                    .filter_map(|k| m.get(*k).and_then(|v| v.as_str()).map(str::to_string))
                    .collect();
                out.push((r.to_string(), conds.join(" ")));
            }
            for v in m.values() {
                relations(v, out);
            }
        }
        serde_json::Value::Array(a) => a.iter().for_each(|v| relations(v, out)),
        _ => {}
    }
}

#[test]
fn every_statement_touches_only_one_datasets_partitions() {
    let db = ScratchDb::new("local");
    let d = simulated_once("tiny", &[]).display().to_string();
    for n in ["one", "two"] {
        let out = run(&db.url, &["ingest", &format!("{d}/cloud.laz"), "--trajectory", &format!("{d}/trajectory.txt"), "--dataset", n]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    }
    let id: i32 = db.scalar("SELECT id FROM indoor.dataset WHERE name = 'two'").parse().unwrap();
    let other: i32 = db.scalar("SELECT id FROM indoor.dataset WHERE name = 'one'").parse().unwrap();
    // ($1 = the dataset's id, as the Rust code binds it; planned with the value, as a custom plan is.)
    let statements = [
        // pipeline::run (the stages' reads), db::io::read::extraction_input, plot
        "SELECT i, j, k FROM indoor.wall_voxel WHERE dataset_id = $1",
        "SELECT i, j, k FROM indoor.voxel WHERE dataset_id = $1 AND in_door",
        "SELECT i, j, k, n_points, t_first, t_last FROM indoor.voxel WHERE dataset_id = $1",
        "SELECT ST_X(geom), ST_Y(geom), ST_Z(geom), space_id FROM indoor.voxel WHERE dataset_id = $1 AND walkable",
        "SELECT ST_X(geom), ST_Y(geom), ST_Z(geom) FROM indoor.wall_voxel WHERE dataset_id = $1",
        "SELECT count(*) FROM indoor.trajectory WHERE dataset_id = $1",
        "SELECT seq, t, ST_X(geom) FROM indoor.trajectory WHERE dataset_id = $1 ORDER BY seq",
        "SELECT count(*) FROM indoor.point WHERE dataset_id = $1",
        "SELECT count(*) FROM indoor.point_patch WHERE dataset_id = $1",
        "SELECT count(*) FROM indoor.trajectory_voxel WHERE dataset_id = $1",
        // pipeline::clear_from (process)
        "DELETE FROM indoor.mat_point WHERE dataset_id = $1",
        "DELETE FROM indoor.wall_voxel WHERE dataset_id = $1",
        "UPDATE indoor.voxel SET walkable = false, surface = NULL, in_door = false, cluster_id = NULL, space_id = NULL, dynamic = false
         WHERE dataset_id = $1 AND (walkable OR in_door OR dynamic OR cluster_id IS NOT NULL OR space_id IS NOT NULL)",
        "DELETE FROM indoor.door WHERE dataset_id = $1",
        "DELETE FROM indoor.space WHERE dataset_id = $1",
        "DELETE FROM indoor.node WHERE dataset_id = $1",
        "DELETE FROM indoor.edge WHERE dataset_id = $1",
        "DELETE FROM indoor.mat_sheet WHERE dataset_id = $1",
        // extract (doors' spaces, counts), read::model
        "SELECT id FROM indoor.door WHERE dataset_id = $1 AND space_a = space_b ORDER BY id",
        "SELECT (SELECT count(*) FROM indoor.node WHERE dataset_id = $1), (SELECT count(*) FROM indoor.edge WHERE dataset_id = $1)",
        // The QGIS layers of the dataset.
        "SELECT count(*) + 0 * $1 FROM ds_two.walkable_voxels",
        "SELECT count(*) + 0 * $1 FROM ds_two.wall_voxels",
        "SELECT count(*) + 0 * $1 FROM ds_two.spaces",
        "SELECT count(*) + 0 * $1 FROM ds_two.doors",
        "SELECT count(*) + 0 * $1 FROM ds_two.navigation_edges",
        "SELECT count(*) + 0 * $1 FROM ds_two.nodes",
    ];
    let mut partition_scans = 0;
    for s in statements {
        let sql = s.replace("$1", &id.to_string());
        let json = db.query(&format!("EXPLAIN (FORMAT JSON) {sql}")).join("\n");
        let plan: serde_json::Value = serde_json::from_str(&json).unwrap_or_else(|e| panic!("{sql}: {e}: {json}"));
        let mut rels = Vec::new();
        relations(&plan, &mut rels);
        assert!(!rels.is_empty(), "{sql}: no relation in the plan");
        for (r, cond) in &rels {
            if let Some(n) = partition_id(r) {
                partition_scans += 1;
                assert_eq!(n, id, "{sql}\n  reads {r}, a partition of another dataset (plan: {rels:?})");
            } else if indoorload::db::dataset::PLAIN.contains(&r.as_str()) {
                assert!(cond.contains("dataset_id"), "{sql}\n  reads the plain table {r} without a dataset_id condition ({cond:?})");
            }
        }
        assert!(
            !rels.iter().any(|(r, _)| partition_id(r) == Some(other)),
            "{sql}: touches the other dataset's partitions: {rels:?}"
        );
    }
    // Not vacuous: the plans do name partitions (the dataset's own).
    assert!(partition_scans >= 15, "{partition_scans} partition scans in all the plans");
}

/// The dataset id of a partition `<table>_p<id>` (None: not a partition).
fn partition_id(name: &str) -> Option<i32> {
    let (_, tail) = name.rsplit_once("_p")?;
    if tail.is_empty() || !tail.chars().all(|c| c.is_ascii_digit()) {
        return None;
    }
    tail.parse().ok()
}
