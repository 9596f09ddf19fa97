//! The analyst SQL API and the QGIS layer functions against a real PostGIS:
//! every tagged query of docs/sql.md gives the output stored in docs/sql.expected
//! (pgRouting's docqueries habit; `INDOORLOAD_BLESS=1` rewrites the file), plus
//! properties the documentation only shows: the wheelchair route avoids the
//! stair and is longer, pgRouting and the PL/pgSQL fallback agree on every pair,
//! one-way edges are respected, every layer has a unique key and typed geometry.

use crate::common;
use crate::support;
use common::*;
use support::*;

use std::process::Command;

/// The `/* -- qN */` queries of docs/sql.md, in order: (tag, query).
fn doc_queries() -> Vec<(String, String)> {
    let md = std::fs::read_to_string(root().join("docs/sql.md")).unwrap();
    let mut out: Vec<(String, String)> = Vec::new();
    let mut in_sql = false;
    let mut current: Option<(String, String)> = None;
    for line in md.lines() {
        if line.starts_with("```") {
            if let Some(q) = current.take() {
                out.push(q);
            }
            in_sql = !in_sql && line.trim() == "```sql";
            continue;
        }
        if in_sql {
            let t = line.trim();
            if t.starts_with("/* -- q") && t.ends_with("*/") {
                if let Some(q) = current.take() {
                    out.push(q);
                }
                current = Some((t.to_string(), String::new()));
            } else if let Some((_, q)) = current.as_mut() {
                q.push_str(line);
                q.push('\n');
            }
        }
    }
    out
}

/// psql unaligned output (header + rows) of one query.
fn psql_out(db: &ScratchDb, sql: &str) -> String {
    let out = Command::new("psql")
        .args([&db.url, "-X", "-A", "-P", "footer=off", "-v", "ON_ERROR_STOP=1", "-c", sql])
        .output()
        .expect("psql runs");
    assert!(out.status.success(), "doc query failed:\n{sql}\n{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).trim_end().to_string()
}

/// docs/sql.expected as (tag, output) pairs.
fn expected() -> Vec<(String, String)> {
    let text = std::fs::read_to_string(root().join("docs/sql.expected")).unwrap_or_default();
    let mut out: Vec<(String, String)> = Vec::new();
    for line in text.lines() {
        if line.starts_with("/* -- q") {
            out.push((line.to_string(), String::new()));
        } else if let Some((_, body)) = out.last_mut() {
            body.push_str(line);
            body.push('\n');
        }
    }
    out.into_iter().map(|(t, b)| (t, b.trim_end().to_string())).collect()
}

#[test]
fn doc_queries_give_the_documented_output() {
    let db = example_db("sqldoc");
    let queries = doc_queries();
    assert!(queries.len() >= 10, "docs/sql.md has {} tagged queries", queries.len());
    let got: Vec<(String, String)> = queries.iter().map(|(tag, q)| (tag.clone(), psql_out(&db, q))).collect();
    if std::env::var("INDOORLOAD_BLESS").is_ok() {
        let text: String = got.iter().map(|(t, o)| format!("{t}\n{o}\n\n")).collect();
        std::fs::write(root().join("docs/sql.expected"), text).unwrap();
        return;
    }
    let want = expected();
    assert_eq!(
        want.iter().map(|(t, _)| t.as_str()).collect::<Vec<_>>(),
        got.iter().map(|(t, _)| t.as_str()).collect::<Vec<_>>(),
        "docs/sql.expected has other tags than docs/sql.md (INDOORLOAD_BLESS=1 regenerates it)"
    );
    for ((tag, w), (_, g)) in want.iter().zip(&got) {
        assert_eq!(g, w, "{tag} of docs/sql.md gives other output than docs/sql.expected");
    }
}

#[test]
fn wheelchair_route_avoids_the_stair_and_narrow_door_and_is_longer() {
    let db = example_db("route");
    // pgRouting is installed by the migration where the server has it (it does on the CI machine).
    let has_pgr = db.scalar("SELECT count(*) FROM pg_available_extensions WHERE name = 'pgrouting'") != "0";
    if has_pgr {
        assert_eq!(db.scalar("SELECT count(*) FROM pg_extension WHERE extname = 'pgrouting'"), "1");
    }
    let walk: f64 = db.scalar("SELECT max(agg_cost) FROM indoor.route('example', 1, 9)").parse().unwrap();
    let wheel: f64 = db.scalar("SELECT max(agg_cost) FROM indoor.route('example', 1, 9, true)").parse().unwrap();
    assert!((walk - 19.298).abs() < 1e-3, "walking route {walk}");
    assert!(wheel > walk + 2.0, "wheelchair route {wheel} should be longer than {walk}");
    // The walking route climbs the stair (edge 7); the wheelchair route uses no edge closed to wheelchairs.
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.route('example', 1, 9) WHERE edge = 7"), "1");
    assert_eq!(
        db.scalar("SELECT count(*) FROM indoor.route('example', 1, 9, true) r JOIN indoor.edge e ON e.dataset_id = 7 AND e.id = r.edge WHERE NOT e.wheelchair"),
        "0"
    );
    assert_eq!(db.scalar("SELECT string_agg(edge::text, ',' ORDER BY seq) FROM indoor.route('example', 1, 9, true)"), "1,2,9,10,11,-1");
    // The path is connected: each edge's geometry starts where the previous one ended, at its node.
    assert_eq!(
        db.scalar(
            "SELECT count(*) FROM indoor.route('example', 1, 9, true) r JOIN indoor.node n ON n.dataset_id = 7 AND n.id = r.node
             WHERE r.edge <> -1 AND NOT ST_3DDWithin(ST_StartPoint(r.geom), n.geom, 1e-9)"
        ),
        "0"
    );
    // agg_cost adds up the costs.
    assert_eq!(
        db.scalar("SELECT count(*) FROM (SELECT agg_cost, sum(cost) OVER (ORDER BY seq) - cost AS s FROM indoor.route('example', 1, 13, true)) x WHERE abs(agg_cost - s) > 1e-9"),
        "0"
    );
    // Room B is behind the narrow door: reachable on foot, not in a wheelchair.
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.route('example', 1, 5)"), "5");
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.route('example', 1, 5, true)"), "0");
    // An unknown dataset is a clear error.
    assert!(psql_error(&db, "SELECT * FROM indoor.route('nope', 1, 2)").contains("dataset nope not found"));
}

#[test]
fn pgrouting_and_the_plpgsql_fallback_agree_on_every_pair() {
    let db = example_db("fallback");
    if db.scalar("SELECT count(*) FROM pg_proc WHERE proname = 'pgr_dijkstra'") == "0" {
        return common::skip("pgrouting", "pgRouting is not installed on this server; only the fallback is in use (Debian: apt-get install postgresql-15-pgrouting)");
    }
    let differ = "SELECT count(*) FROM
        (SELECT a.id AS f, b.id AS t FROM indoor.node a, indoor.node b WHERE a.graph = 'navigation' AND b.graph = 'navigation') p,
        (VALUES (true), (false)) w(w),
        LATERAL (
          (SELECT seq, node, edge, round(cost::numeric, 9), round(agg_cost::numeric, 9), ST_AsEWKB(geom) FROM indoor._il_route_pgr(7, p.f, p.t, w.w)
           EXCEPT SELECT seq, node, edge, round(cost::numeric, 9), round(agg_cost::numeric, 9), ST_AsEWKB(geom) FROM indoor._il_route_plain(7, p.f, p.t, w.w))
          UNION ALL
          (SELECT seq, node, edge, round(cost::numeric, 9), round(agg_cost::numeric, 9), ST_AsEWKB(geom) FROM indoor._il_route_plain(7, p.f, p.t, w.w)
           EXCEPT SELECT seq, node, edge, round(cost::numeric, 9), round(agg_cost::numeric, 9), ST_AsEWKB(geom) FROM indoor._il_route_pgr(7, p.f, p.t, w.w))) x";
    assert_eq!(db.scalar(differ), "0");
    // Not vacuous: most pairs have a route.
    let rows: i64 = db
        .scalar("SELECT count(*) FROM indoor.node a, indoor.node b, LATERAL indoor._il_route_plain(7, a.id, b.id, false) WHERE a.graph = 'navigation' AND b.graph = 'navigation'")
        .parse()
        .unwrap();
    assert!(rows > 13 * 12 * 3, "{rows} route rows");
    // One-way: closing the ramp downhill (reverse_cost < 0) leaves no wheelchair route down, in both.
    db.query("UPDATE indoor.edge SET reverse_cost = -1 WHERE dataset_id = 7 AND id = 10");
    assert_eq!(db.scalar("SELECT count(*) FROM indoor._il_route_pgr(7, 9, 1, true)"), "0");
    assert_eq!(db.scalar("SELECT count(*) FROM indoor._il_route_plain(7, 9, 1, true)"), "0");
    assert_eq!(db.scalar("SELECT count(*) FROM indoor._il_route_plain(7, 1, 9, true)"), "6");
    assert_eq!(db.scalar("SELECT string_agg(node::text, ',' ORDER BY seq) FROM indoor._il_route_plain(7, 9, 1, false)"), "9,8,7,6,3,2,1");
    assert_eq!(db.scalar(differ), "0");
}

#[test]
fn accessibility_queries() {
    let db = example_db("access");
    assert_eq!(db.scalar("SELECT string_agg(id::text, ',') FROM indoor.doors_narrower_than('example', 0.8)"), "2");
    assert_eq!(db.scalar("SELECT string_agg(id::text, ',') FROM indoor.doors_narrower_than('example', 1.5)"), "2,1,3");
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.doors_narrower_than('example', 0.5)"), "0");
    // Without the stair the upper floor is reached by the ramp (and the stair top from the upper corridor).
    let reach = db.scalar("SELECT string_agg(node::text, ',' ORDER BY node) FROM indoor.reachable_without_stairs('example', 1)");
    assert_eq!(reach, "1,2,3,4,5,6,7,8,9,10,11,12,13");
    // Take the ramp away: the upper floor is out of reach (the foot of the ramp, 10, is not).
    db.query("UPDATE indoor.edge SET cost = -1, reverse_cost = -1 WHERE dataset_id = 7 AND id = 10");
    assert_eq!(db.scalar("SELECT string_agg(node::text, ',' ORDER BY node) FROM indoor.reachable_without_stairs('example', 1)"), "1,2,3,4,5,6,7,10");
    // From the top of the stair one stays upstairs.
    assert_eq!(db.scalar("SELECT string_agg(node::text, ',' ORDER BY node) FROM indoor.reachable_without_stairs('example', 8)"), "8,9,11,12,13");
    // Storeys: rooms A, B and the corridor at 0 m (60 m²), the upper corridor and room C at 3 m (36 m²).
    assert_eq!(
        db.query("SELECT storey, floor_z, n_spaces, area_m2 FROM indoor.floor_area_per_storey('example')"),
        vec!["0|0|3|60".to_string(), "1|3|2|36".to_string()]
    );
    // Per storey: the stair and the ramp (and their edges) count on both storeys they join.
    assert_eq!(
        db.query("SELECT storey, level, name, n_spaces, n_doors, n_nodes, n_edges FROM indoor.storeys('example')"),
        vec!["0|0|0|5|2|15|17".to_string(), "1|1|1|4|1|9|11".to_string()]
    );
    // Every space, door, stair node, node and edge has a storey.
    for t in ["space", "door", "node", "edge"] {
        assert_eq!(db.scalar(&format!("SELECT count(*) FROM indoor.{t} WHERE dataset_id = 7 AND storey IS NULL")), "0", "{t}");
    }
    // The storeys come from indoor.storey, nowhere else: one storey for everything, and the API follows.
    db.query("DELETE FROM indoor.storey WHERE dataset_id = 7 AND id = 1");
    db.query("UPDATE indoor.storey SET z_max = 'Infinity' WHERE dataset_id = 7");
    db.query("SELECT indoor.assign_storeys(7)");
    assert_eq!(db.query("SELECT storey, n_spaces FROM indoor.floor_area_per_storey('example')"), vec!["0|5".to_string()]);
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.edge WHERE dataset_id = 7 AND storey_to <> 0"), "0");
    // The old two-argument form with its own gap rule is gone.
    assert!(psql_error(&db, "SELECT * FROM indoor.floor_area_per_storey('example', 5.0)").contains("does not exist"));
}

#[test]
fn layers_have_unique_keys_typed_geometry_and_default_styles() {
    let db = example_db("layers");
    assert_eq!(db.scalar("SELECT indoor.publish_layers(7)"), EXAMPLE_SCHEMA);
    // Twice is fine and leaves one style per layer.
    assert_eq!(db.scalar("SELECT indoor.publish_styles(7)"), "11");
    assert_eq!(db.scalar("SELECT indoor.publish_layers(7)"), EXAMPLE_SCHEMA);
    assert_eq!(db.scalar("SELECT indoor.publish_styles(7)"), "11");
    for (layer, count, wkb, renderer) in EXAMPLE_LAYERS {
        let q = format!("SELECT count(*), count(DISTINCT id), count(id) FROM {EXAMPLE_SCHEMA}.{layer}");
        assert_eq!(db.scalar(&q), format!("{count}|{count}|{count}"), "{layer}: rows | distinct keys | non-null keys");
        assert_eq!(
            db.scalar(&format!("SELECT format_type(atttypid, atttypmod) FROM pg_attribute WHERE attrelid = '{EXAMPLE_SCHEMA}.{layer}'::regclass AND attname = 'id'")),
            "integer",
            "{layer}: integer key"
        );
        let pg_type = wkb.to_uppercase().trim_end_matches('Z').to_string();
        assert_eq!(
            db.scalar(&format!("SELECT type || '|' || coord_dimension || '|' || srid FROM geometry_columns WHERE f_table_schema = '{EXAMPLE_SCHEMA}' AND f_table_name = '{layer}'")),
            format!("{pg_type}|3|28992"),
            "{layer}: typed geometry"
        );
        assert_eq!(
            db.scalar(&format!(
                "SELECT count(*) || '|' || bool_and(useasdefault) || '|' || ((xpath('/qgis/renderer-v2/@type', min(styleqml::text)::xml))[1])::text
                 FROM public.layer_styles WHERE f_table_catalog = current_database() AND f_table_schema = '{EXAMPLE_SCHEMA}' AND f_table_name = '{layer}' AND f_geometry_column = 'geom'"
            )),
            format!("1|true|{renderer}"),
            "{layer}: one default style"
        );
    }
    // Doors red in the QML; spaces have one category per space.
    assert!(db.scalar("SELECT styleqml::text FROM public.layer_styles WHERE f_table_name = 'doors'").contains("227,26,28,255"));
    assert_eq!(db.scalar("SELECT count(*) FROM public.layer_styles s, unnest(xpath('//category', s.styleqml)) c WHERE s.f_table_name = 'spaces'"), "7");
    // Dashed lines only for the edges closed to wheelchairs.
    assert_eq!(
        db.scalar("SELECT count(*) FROM public.layer_styles s, unnest(xpath('//rule[contains(@filter, \"NOT\")]', s.styleqml)) r WHERE s.f_table_name = 'edges'"),
        "2"
    );
    assert_eq!(db.scalar("SELECT count(*) FROM public.layer_styles s, unnest(xpath('//Option[@name=\"line_style\" and @value=\"dash\"]', s.styleqml)) r WHERE s.f_table_name = 'edges'"), "2");
    // Names are sanitised into identifiers.
    assert_eq!(db.scalar("SELECT indoor._il_layer_schema('Scan-2019 B')"), "ds_scan_2019_b");
    // A scan in the local engineering CRS (LOCAL_SRID) gets that SRID in its typmods.
    db.query(
        "INSERT INTO spatial_ref_sys (srid, auth_name, auth_srid, srtext, proj4text) VALUES (990001, 'indoorload', 990001,
           'LOCAL_CS[\"indoorload local metres\",LOCAL_DATUM[\"scanner frame\",0],UNIT[\"metre\",1,AUTHORITY[\"EPSG\",\"9001\"]],AXIS[\"X\",EAST],AXIS[\"Y\",NORTH]]', '')
         ON CONFLICT DO NOTHING;
         INSERT INTO indoor.dataset (id, name, srid, voxel_size, origin_x, origin_y, origin_z, status) VALUES (8, 'Local_Scan', 990001, 0.05, 0, 0, 0, 'ready');
         INSERT INTO indoor.door (dataset_id, id, geom, width_m, method) VALUES (8, 1, ST_SetSRID(ST_MakePoint(1, 2, 0), 990001), 0.8, 'both')",
    );
    assert_eq!(db.scalar("SELECT indoor.publish_layers(8)"), "ds_local_scan");
    assert_eq!(db.scalar("SELECT srid FROM geometry_columns WHERE f_table_schema = 'ds_local_scan' AND f_table_name = 'doors'"), "990001");
    assert_eq!(db.scalar("SELECT count(*) FROM ds_local_scan.doors"), "1");
    assert_eq!(db.scalar("SELECT count(*) FROM ds_local_scan.walkable_voxels"), "0");
    // The example's layers did not move.
    assert_eq!(db.scalar("SELECT count(*) FROM ds_example.doors"), "3");
    // drop_layers removes the schema and its styles, and only those.
    db.query("SELECT indoor.publish_styles(8); SELECT indoor.drop_layers(7)");
    assert_eq!(db.scalar("SELECT count(*) FROM pg_namespace WHERE nspname = 'ds_example'"), "0");
    assert_eq!(db.scalar("SELECT count(*) FROM public.layer_styles WHERE f_table_schema = 'ds_example'"), "0");
    assert_eq!(db.scalar("SELECT count(*) FROM public.layer_styles WHERE f_table_schema = 'ds_local_scan'"), "11");
    // Unknown datasets are errors naming the id.
    assert!(psql_error(&db, "SELECT indoor.publish_layers(99)").contains("no dataset with id 99"));
}

#[test]
fn library_publish_layers_makes_views_and_styles() {
    let db = example_db("libpub");
    publish_with_library(&db);
    assert_eq!(db.scalar("SELECT count(*) FROM information_schema.views WHERE table_schema = 'ds_example'"), "11");
    assert_eq!(db.scalar("SELECT count(*) FROM public.layer_styles WHERE f_table_schema = 'ds_example' AND useasdefault"), "11");
}
