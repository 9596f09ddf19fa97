//! End to end on a real PostGIS: `simulate` → `ingest` (full extraction) →
//! contract tables, scorer against truth.json, `export` validated against
//! the OGC schemas, `route`, `process` reruns and their atomicity.

use crate::common;

use common::*;
use std::path::Path;
use std::process::Command;

/// Validate an IndoorGML file against the offline OGC schemas.
fn validate_gml(gml: &Path) {
    let v = Command::new("xmllint").args(["--nonet", "--noout", "--schema"]).arg(indoorgml_xsd()).arg(gml).output().expect("xmllint runs");
    assert!(v.status.success(), "{}: {}", gml.display(), String::from_utf8_lossy(&v.stderr));
}

#[test]
fn tiny_scene_end_to_end() {
    let db = ScratchDb::new("tiny");
    let dir = simulate_scene("tiny", "tiny");
    let summary = ingest_scene(&db, &dir, "tiny", false);
    assert!(summary.contains("doors"), "{summary}");

    // The dataset is ready, with stats for every stage.
    assert_eq!(db.scalar("SELECT status FROM indoor.dataset WHERE name = 'tiny'"), "ready");
    for stage in ["ingest", "normals", "mat", "sheets", "walkable", "doors", "clusters", "spaces", "graph", "subspace"] {
        let s = db.scalar(&format!("SELECT stats->'stages' ? '{stage}' FROM indoor.dataset WHERE name = 'tiny'"));
        assert_eq!(s, "t", "no stats for stage {stage}");
    }
    // Wall sheets exist; walkable voxels carry a surface and most a space.
    assert!(db.scalar("SELECT count(*) FROM indoor.wall_voxel").parse::<i64>().unwrap() > 50);
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.voxel WHERE walkable AND surface IS NULL"), "0");
    // Walkable voxels, and only they, store their centre (V15), the grid's.
    assert_eq!(
        db.scalar(
            "SELECT count(*) FROM indoor.voxel v
             WHERE (v.geom IS NOT NULL) <> v.walkable OR (v.walkable AND v.geom::text <> indoor.voxel_center(v.dataset_id, v.i, v.j, v.k)::text)"
        ),
        "0"
    );
    // Door frames were marked on the floor (indoor.mark_door_voxels works from the keys).
    assert!(db.scalar("SELECT count(*) FROM indoor.voxel WHERE in_door").parse::<i64>().unwrap() > 5);
    // The voxels' spatial index holds the walkable voxels (V14): a search by
    // place over them goes through it and answers as a scan does.
    let defs = db.query("SELECT indexdef FROM pg_indexes WHERE schemaname = 'indoor' AND tablename ~ '^voxel_p[0-9]+$' ORDER BY 1");
    assert_eq!(defs.len(), 2, "{defs:?}");
    assert!(defs.iter().any(|d| d.contains("USING gist (geom) WHERE walkable")), "{defs:?}");
    let near = "SELECT count(*) FROM indoor.voxel v WHERE v.walkable AND ST_DWithin(v.geom, (SELECT geom FROM indoor.trajectory ORDER BY seq LIMIT 1), 1.5)";
    let plan = db.query(&format!("SET enable_seqscan = off; EXPLAIN {near}")).join("\n");
    assert!(plan.contains("voxel_p") && plan.contains("geom_idx"), "{plan}");
    let by_index = db.scalar(near);
    assert!(by_index.parse::<i64>().unwrap() > 10, "{by_index}");
    assert_eq!(db.query(&format!("SET enable_indexscan = off; SET enable_bitmapscan = off; {near}")).last().unwrap(), &by_index);
    // Each door joins two different spaces; each door node has an edge to both.
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.door WHERE space_a IS NULL OR space_b IS NULL OR space_a = space_b"), "0");
    assert_eq!(
        db.scalar(
            "SELECT count(*) FROM indoor.node n WHERE graph = 'connectivity' AND kind = 'door'
               AND (SELECT count(*) FROM indoor.edge e WHERE e.graph = 'connectivity' AND n.id IN (e.source, e.target)) <> 2"
        ),
        "0"
    );
    // Nodes sit at floor level: within 0.1 m of their space's floor.
    assert_eq!(
        db.scalar(
            "SELECT count(*) FROM indoor.node n JOIN indoor.space s ON s.dataset_id = n.dataset_id AND s.id = n.space_id
             WHERE s.kind NOT IN ('stair', 'slope') AND abs(ST_Z(n.geom) - s.floor_z) > 0.1"
        ),
        "0"
    );
    // Navigation edges stay inside the walkable space (the spaces' polygons, slightly buffered at doors).
    assert_eq!(
        db.scalar(
            "SELECT count(*) FROM indoor.edge e WHERE graph = 'navigation'
               AND NOT ST_CoveredBy(ST_Force2D(e.geom), (SELECT ST_Buffer(ST_Union(ST_Force2D(geom)), 0.35) FROM indoor.space))"
        ),
        "0"
    );
    // Costs are the geometry's length.
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.edge WHERE abs(cost - ST_3DLength(geom)) > 1e-6 OR cost <> reverse_cost"), "0");

    // The Subspaces view (§5.2.8): every subspace node belongs to a space and has neighbours.
    assert_ne!(db.scalar("SELECT count(*) FROM indoor.subspace"), "0");
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.subspace WHERE space_id IS NULL OR cardinality(neighbours) = 0"), "0");

    // The analyst's rebuild gives the same connectivity graph.
    let before = db.query("SELECT source, target, round(cost::numeric, 6) FROM indoor.edge WHERE graph = 'connectivity' ORDER BY 1, 2");
    assert_eq!(db.scalar("SELECT indoor.rebuild_connectivity('tiny')"), before.len().to_string());
    assert_eq!(db.query("SELECT source, target, round(cost::numeric, 6) FROM indoor.edge WHERE graph = 'connectivity' ORDER BY 1, 2"), before);
    assert_eq!(db.scalar("SELECT indoor.rebuild_connectivity('nope') IS NULL"), "t");

    // Against the ground truth.
    let s = score(&db, &dir.join("truth.json"), "tiny");
    assert_eq!(s["door_recall"], 1.0, "{s:?}");
    assert_eq!(s["door_precision"], 1.0, "{s:?}");
    assert_eq!(s["space_recall"], 1.0, "{s:?}");
    assert_eq!(s["conn_edge_recall"], 1.0, "{s:?}");
    assert_eq!(s["wall_crossing_edges"], 0.0, "{s:?}");
    assert!(s["width_mae"] <= 0.05 && s["height_mae"] <= 0.05, "{s:?}");

    // IndoorGML export validates against the OGC schemas.
    let gml = dir.join("tiny.gml");
    ok(&run(&db.url, &["export", "--dataset", "tiny", "--format", "indoorgml", "-o", gml.to_str().unwrap()]));
    validate_gml(&gml);
    let text = std::fs::read_to_string(&gml).unwrap();
    let doors: usize = db.scalar("SELECT count(*) FROM indoor.door").parse().unwrap();
    assert!(text.matches("<core:CellSpace ").count() + text.matches("<navi:").count() > doors);
    let gj = dir.join("tiny.geojson");
    ok(&run(&db.url, &["export", "--dataset", "tiny", "--format", "geojson", "-o", gj.to_str().unwrap()]));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&gj).unwrap()).unwrap();
    assert!(v["features"].as_array().unwrap().len() >= doors);

    // A route from the door's node to a space node and back has equal length.
    let door = db.scalar("SELECT min(door_id) FROM indoor.node WHERE graph = 'navigation' AND kind = 'door'");
    let space = db.scalar("SELECT max(id) FROM indoor.node WHERE graph = 'navigation' AND kind <> 'door'");
    let there = ok(&run(&db.url, &["route", "--dataset", "tiny", "--from", &format!("door:{door}"), "--to", &space]));
    let back = ok(&run(&db.url, &["route", "--dataset", "tiny", "--from", &space, "--to", &format!("door:{door}"), "--geojson"]));
    let len: f64 = there.split_whitespace().nth(4).unwrap().parse().unwrap();
    let f: serde_json::Value = serde_json::from_str(back.trim()).unwrap();
    assert!((f["properties"]["length_m"].as_f64().unwrap() - len).abs() < 0.01, "{there} / {back}");
    assert_eq!(f["geometry"]["type"], "LineString");

    // Dropping the dataset drops its QGIS layers too.
    assert_eq!(db.scalar("SELECT count(*) FROM information_schema.views WHERE table_schema = 'ds_tiny'"), "11");
    ok(&run(&db.url, &["datasets", "drop", "tiny"]));
    assert_eq!(db.scalar("SELECT count(*) FROM information_schema.schemata WHERE schema_name = 'ds_tiny'"), "0");
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.node"), "0");
}

#[test]
fn process_reruns_with_new_parameters_and_a_failed_rerun_keeps_the_old_result() {
    let db = ScratchDb::new("rerun");
    let dir = simulate_scene("tiny", "rerun");
    ingest_scene(&db, &dir, "t", false);
    let doors = db.scalar("SELECT count(*) FROM indoor.door");
    let nodes = db.scalar("SELECT count(*) FROM indoor.node");
    let first_walk = db.scalar("SELECT count(*) FROM indoor.voxel WHERE walkable");
    // Rerun from the doors with the fallback off and a smaller clearance: still a valid result.
    let cfg = dir.join("p.toml");
    std::fs::write(&cfg, "[doors.fallback]\nenabled = false\n[walkable]\nclearance = 0.07\n").unwrap();
    ok(&run(&db.url, &["process", "--dataset", "t", "--from", "doors", "--config", cfg.to_str().unwrap()]));
    assert_eq!(db.scalar("SELECT params->'doors'->'fallback'->>'enabled' FROM indoor.dataset WHERE name = 't'"), "false");
    assert_ne!(db.scalar("SELECT count(*) FROM indoor.voxel WHERE walkable"), "0");
    // A full rerun with the defaults reproduces the first result.
    ok(&run(&db.url, &["process", "--dataset", "t"]));
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.door"), doors);
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.node"), nodes);
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.voxel WHERE walkable"), first_walk);
    // A rerun that fails (a door search band the walkable floor cannot satisfy) changes nothing.
    std::fs::write(&cfg, "[walkable.seed]\nmin = 4.0\nmax = 5.0\n").unwrap();
    let out = run(&db.url, &["process", "--dataset", "t", "--config", cfg.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("walkable"), "{err}");
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.door"), doors);
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.node"), nodes);
    assert_eq!(db.scalar("SELECT status FROM indoor.dataset WHERE name = 't'"), "ready");
    // Bad parameters are named before any work.
    std::fs::write(&cfg, "[doors]\nmax_width = -1\n").unwrap();
    let out = run(&db.url, &["process", "--dataset", "t", "--config", cfg.to_str().unwrap()]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("doors.max_width"));
}

#[test]
fn demo_runs_the_two_storey_building_with_the_hard_cases() {
    let (db, dir, out) = demo_copy("demo");
    assert!(out.contains("IndoorGML"), "{out}");
    assert!(dir.join("demo.geojson").exists());
    validate_gml(&dir.join("demo.gml"));
    // Open leaves hiding walls, a full-height door, a thin partition, a diagonal wall, a ramp and a stair.
    let s = score(&db, &dir.join("truth.json"), "demo");
    assert_eq!(s["door_recall"], 1.0, "{s:?}");
    assert_eq!(s["door_precision"], 1.0, "{s:?}");
    assert!(s["space_recall"] >= 0.875, "{s:?}");
    assert_eq!(s["undersegmented"], 0.0, "{s:?}");
    assert!(s["conn_edge_recall"] >= 0.85, "{s:?}");
    assert_eq!(s["stair_recall"], 1.0, "{s:?}");
    assert_eq!(s["wall_crossing_edges"], 0.0, "{s:?}");
    assert!(s["route_ratio_median"] < 1.2, "{s:?}");
    assert!(s["width_mae"] <= 0.05 && s["height_mae"] <= 0.05, "{s:?}");
    // The stair is not wheelchair accessible; nor is the ramp, which rises 0.3 m over 2.2 m (13.6 %,
    // steeper than access.max_ramp_gradient, 1:12), in either graph, until the limit is raised to 15 %.
    let flights = |kind: &str| {
        db.query(&format!(
            "SELECT e.wheelchair FROM indoor.edge e
               JOIN indoor.node a ON a.dataset_id = e.dataset_id AND a.id = e.source AND a.kind = 'stair'
               JOIN indoor.node b ON b.dataset_id = e.dataset_id AND b.id = e.target AND b.kind = 'stair' AND b.space_id = a.space_id
               JOIN indoor.space s ON s.dataset_id = e.dataset_id AND s.id = a.space_id AND s.kind = '{kind}'
             WHERE e.graph = 'navigation'"
        ))
    };
    let slope_ends = "SELECT e.wheelchair FROM indoor.edge e
        JOIN indoor.node a ON a.dataset_id = e.dataset_id AND a.id = e.source AND a.kind = 'stair'
        JOIN indoor.space s ON s.dataset_id = e.dataset_id AND s.id = a.space_id AND s.kind = 'slope'
        WHERE e.graph = 'connectivity'";
    assert!(!flights("stair").is_empty() && flights("stair").iter().all(|w| w == "f"), "{:?}", flights("stair"));
    assert!(!flights("slope").is_empty() && flights("slope").iter().all(|w| w == "f"), "{:?}", flights("slope"));
    assert!(!db.query(slope_ends).is_empty() && db.query(slope_ends).iter().all(|w| w == "f"), "{:?}", db.query(slope_ends));
    assert_eq!(db.scalar("SELECT count(*) > 0 FROM indoor.space WHERE kind = 'slope'"), "t");
    // The slope space is the ramp (1 m x 2.2 m, its level foot and head excluded), not the level
    // floor of g3 beside it (walkable::ramps; before, the slope took 5.3 m² and the strip between
    // the ramp and g3's east wall).
    let slope_area: f64 = db.scalar("SELECT sum(area_m2) FROM indoor.space WHERE kind = 'slope'").parse().unwrap();
    assert!((1.0..3.0).contains(&slope_area), "slope space of {slope_area} m²");
    let beside_ramp = "SELECT string_agg(kind, ',') FROM indoor.space
        WHERE floor_z < 1 AND ST_Contains(geom, ST_SetSRID(ST_MakePoint(85013.45, 446003.3), ST_SRID(geom)))";
    assert_eq!(db.scalar(beside_ramp), "room");
    let cfg = dir.join("ramp15.toml");
    std::fs::write(&cfg, "[access]\nmax_ramp_gradient = 0.15\n").unwrap();
    ok(&run(&db.url, &["process", "--dataset", "demo", "--from", "graph", "--config", cfg.to_str().unwrap()]));
    assert!(flights("slope").iter().all(|w| w == "t") && flights("stair").iter().all(|w| w == "f"), "{:?}", flights("slope"));
    assert!(db.query(slope_ends).iter().all(|w| w == "t"), "{:?}", db.query(slope_ends));
    // A plan of each storey renders.
    for storey in ["0", "1"] {
        let png = dir.join(format!("plan{storey}.png"));
        ok(&run(&db.url, &["plot", "--dataset", "demo", "--storey", storey, "-o", png.to_str().unwrap()]));
        let bytes = std::fs::read(&png).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
    }
    let out = run(&db.url, &["plot", "--dataset", "demo", "--storey", "5", "-o", dir.join("x.png").to_str().unwrap()]);
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("--storey 5"));
    // Storeys (issue 15): two, "0" and "1", and every space, door, stair end, node and edge has one;
    // the stair joins them.
    assert_eq!(db.query("SELECT id, level, name FROM indoor.storey ORDER BY id"), ["0|0|0", "1|1|1"]);
    for t in ["space", "door", "stair_end", "node", "edge"] {
        assert_eq!(db.scalar(&format!("SELECT count(*) FROM indoor.{t} WHERE storey IS NULL")), "0", "{t} without storey");
    }
    assert_eq!(db.scalar("SELECT string_agg(storey || '-' || storey_to, ',') FROM indoor.space WHERE kind = 'stair'"), "0-1");
    // The plan's title names the dataset and the storey, heights with 2 decimals, doors in cm.
    let svg = dir.join("plan1.svg");
    ok(&run(&db.url, &["plot", "--dataset", "demo", "--storey", "1", "-o", svg.to_str().unwrap()]));
    let text = std::fs::read_to_string(&svg).unwrap();
    let floor = db.scalar("SELECT to_char(floor_z, 'FM990.00') FROM indoor.storey WHERE id = 1");
    assert!(text.contains(&format!("demo, storey 1 (floor {floor} m)")), "title:\n{}", &text[..text.len().min(3000)]);
    assert!(text.contains(" cm</text>"), "door widths in cm");
}

#[test]
fn office_floor_scores() {
    // shared with indoorgml_scenes::office_scene_exports_a_clean_partition_and_graph (both only read it)
    let db = ingested_once("office");
    let dir = simulate_scene("office", "office");
    let s = score(&db, &dir.join("truth.json"), "office");
    assert_eq!(s["door_recall"], 1.0, "{s:?}");
    assert_eq!(s["door_precision"], 1.0, "{s:?}");
    assert_eq!(s["space_recall"], 1.0, "{s:?}");
    assert_eq!(s["conn_edge_recall"], 1.0, "{s:?}");
    assert_eq!(s["wall_crossing_edges"], 0.0, "{s:?}");
    assert!(s["route_ratio_p90"] < 1.3, "{s:?}");
    let gml = dir.join("office.gml");
    ok(&run(&db.url, &["export", "--dataset", "office", "--format", "indoorgml", "-o", gml.to_str().unwrap()]));
    validate_gml(&gml);
}

/// Every row of the graph layers, for comparing two runs.
fn graph_rows(db: &ScratchDb) -> Vec<String> {
    let mut rows = db.query("SELECT 'node', id, graph, kind, space_id, door_id, ST_AsText(geom), storey FROM indoor.node ORDER BY graph, id");
    rows.extend(
        db.query(
            "SELECT 'edge', id, graph, source, target, cost, wheelchair, ST_AsText(geom), storey, storey_to FROM indoor.edge ORDER BY graph, id",
        ),
    );
    rows.extend(db.query("SELECT 'stair_end', id, stair_space, floor_space, \"end\", ST_AsText(geom) FROM indoor.stair_end ORDER BY id"));
    rows.extend(db.query("SELECT 'storey', id, level, name, floor_z FROM indoor.storey ORDER BY id"));
    rows
}

/// Every row a stage from `walkable` on writes, for comparing two runs.
fn derived_rows(db: &ScratchDb) -> Vec<String> {
    let mut rows = graph_rows(db);
    // Width and height to the nanometre: measured on the thinned points, cell means whose
    // last bits follow the order the cloud was read in (a height once came back 1e-15 m apart).
    rows.extend(db.query(
        "SELECT 'door', id, ST_AsText(geom), round(width_m::numeric, 9), round(height_m::numeric, 9), method, space_a, space_b, storey FROM indoor.door ORDER BY id",
    ));
    rows.extend(db.query("SELECT 'space', id, kind, ST_AsText(geom), storey FROM indoor.space ORDER BY id"));
    rows.extend(db.query(
        "SELECT 'voxel', count(*) FILTER (WHERE walkable), count(*) FILTER (WHERE dynamic), count(*) FILTER (WHERE in_door),
                count(DISTINCT cluster_id), count(DISTINCT space_id), sum(i * 7 + j * 3 + k) FILTER (WHERE cluster_id IS NOT NULL),
                string_agg(DISTINCT surface, ',')
         FROM indoor.voxel",
    ));
    rows.extend(db.query("SELECT 'stage_voxel', kind, count(*), sum(i * 7 + j * 3 + k + coalesce(value, 0)) FROM indoor.stage_voxel GROUP BY kind ORDER BY kind"));
    rows
}

/// The stats keys of this dataset's last run, sorted.
fn stage_keys(db: &ScratchDb) -> Vec<String> {
    db.query("SELECT k FROM indoor.dataset, jsonb_object_keys(stats->'stages') k WHERE name = 'demo' ORDER BY k")
}

#[test]
fn process_from_any_stage_runs_only_it_and_the_later_ones_and_gives_the_same_result() {
    // `--from` takes every stage of the registry (indoorload::stage::Stage); what
    // the earlier stages stored is read back, so they do not run again.
    let (db, _, _) = demo_copy("from");
    let first = derived_rows(&db);
    let leaks = db.scalar("SELECT stats->'leaks' FROM indoor.dataset WHERE name = 'demo'");
    assert!(first.iter().any(|r| r.starts_with("stage_voxel|component|")), "the clusters stage stored its components: {first:?}");
    // The stats keys each stage records (indoorload::stage::Stage::stats_keys), in run order.
    let keys: [(&str, &[&str]); 9] = [
        ("mat", &["normals", "mat", "sheets", "wall_voxels"]),
        ("walkable", &["walkable"]),
        ("doors", &["doors"]),
        ("clusters", &["clusters"]),
        ("leaks", &["leaks", "merge"]),
        ("spaces", &["spaces"]),
        ("graph", &["graph"]),
        ("subspace", &["subspace"]),
        ("storeys", &[]),
    ];
    for n in (1..keys.len()).rev() {
        let from = keys[n].0;
        let out = ok(&run(&db.url, &["process", "--dataset", "demo", "--from", from]));
        assert!(out.contains("doors"), "{out}");
        let mut want: Vec<String> = keys[n..].iter().flat_map(|(_, k)| k.iter().map(|s| s.to_string())).collect();
        want.sort();
        assert_eq!(stage_keys(&db), want, "--from {from} ran other stages");
        assert_eq!(derived_rows(&db), first, "--from {from} changed the result");
        assert_eq!(db.scalar("SELECT stats->'leaks' FROM indoor.dataset WHERE name = 'demo'"), leaks, "--from {from}: the leak report");
    }
    assert!(!run(&db.url, &["process", "--dataset", "demo", "--from", "nosuch"]).status.success());
}
