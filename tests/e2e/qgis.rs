//! Real QGIS against the published layers: tests/qgis/check_layers.py (PyQGIS,
//! headless) opens every view of the example dataset through the `postgres`
//! provider, checks validity, feature counts, geometry types, CRS and that the
//! default styles from public.layer_styles were applied, and renders a PNG.
//! Without QGIS (`/usr/bin/python3 -c "import qgis"` fails) the test prints
//! `SKIPPED qgis: <reason>` and returns, or fails under `CI=true` (`common::skip`; scripts/setup-qgis.sh installs it).

use crate::common;
use crate::support;
use common::*;
use support::*;

use std::process::Command;
use std::time::Instant;

/// The Python with PyQGIS (Debian's); `INDOORLOAD_QGIS_PYTHON` overrides it.
fn python() -> String {
    std::env::var("INDOORLOAD_QGIS_PYTHON").unwrap_or_else(|_| "/usr/bin/python3".into())
}

/// Why QGIS cannot be used here, if it cannot.
fn qgis_missing() -> Option<String> {
    let py = python();
    let out = Command::new(&py).args(["-c", "import qgis.core"]).env("QT_QPA_PLATFORM", "offscreen").output();
    match out {
        Ok(o) if o.status.success() => None,
        Ok(o) => {
            let mut reason = format!("{py} cannot import qgis ({})", String::from_utf8_lossy(&o.stderr).lines().last().unwrap_or("").trim());
            if let Ok(r) = std::fs::read_to_string("/tmp/indoorload-qgis-skip-reason") {
                reason += &format!("; {}", r.trim());
            }
            Some(reason + "; run scripts/setup-qgis.sh")
        }
        Err(e) => Some(format!("{py} does not run ({e})")),
    }
}

/// Run tests/qgis/check_layers.py headless on `schema` with the expectations
/// `expect`; returns its stdout (the test fails if the script does) and the PNG.
fn check_layers(db: &ScratchDb, dir: &std::path::Path, schema: &str, expect: &serde_json::Map<String, serde_json::Value>) -> (String, Vec<u8>) {
    let expect_path = dir.join("expect.json");
    std::fs::write(&expect_path, serde_json::to_string_pretty(expect).unwrap()).unwrap();
    let png = dir.join(format!("{schema}.png"));
    let t0 = Instant::now();
    let out = Command::new(python())
        .arg(root().join("tests/qgis/check_layers.py"))
        .args(["--dbname", &db.name, "--schema", schema, "--srid", "28992"])
        .arg("--expect")
        .arg(&expect_path)
        .arg("--png")
        .arg(&png)
        .env("QT_QPA_PLATFORM", "offscreen")
        .env("XDG_RUNTIME_DIR", dir)
        .output()
        .expect("python runs");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    println!("{stdout}\n(check_layers.py took {:.1} s)", t0.elapsed().as_secs_f64());
    assert!(out.status.success(), "check_layers.py failed:\n{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(!stdout.contains("FAIL"), "{stdout}");
    let bytes = std::fs::read(&png).expect("the PNG was written");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "not a PNG");
    (stdout, bytes)
}

#[test]
fn qgis_opens_styles_and_renders_every_layer() {
    if let Some(reason) = qgis_missing() {
        return common::skip("qgis", &reason);
    }
    let db = example_db("qgis");
    publish_with_library(&db);
    let dir = temp_dir("qgis");
    let expect: serde_json::Map<String, serde_json::Value> = EXAMPLE_LAYERS
        .iter()
        .map(|(l, n, t, r)| (l.to_string(), serde_json::json!({"count": n, "type": t, "renderer": r})))
        .collect();
    let (stdout, bytes) = check_layers(&db, &dir, EXAMPLE_SCHEMA, &expect);
    for (layer, n, _, _) in EXAMPLE_LAYERS {
        assert!(stdout.contains(&format!("ok   {layer}: {n} features")), "{layer} not checked:\n{stdout}");
    }
    assert!(stdout.contains("ok   doors: symbol colour"), "{stdout}");
    // The PNG is not blank.
    assert!(bytes.len() > 5_000, "PNG of {} bytes looks blank", bytes.len());
    let nonblank: usize = stdout
        .split_whitespace()
        .find_map(|w| w.strip_prefix("nonblank_pixels="))
        .and_then(|v| v.parse().ok())
        .expect("nonblank_pixels reported");
    assert!(nonblank > 2000, "{nonblank} non-background pixels");
}

/// The demo building through the whole pipeline, then every one of its
/// published layers in real QGIS: the counts QGIS sees through the
/// `postgres` provider must equal what SQL counts in the views.
#[test]
fn qgis_opens_and_renders_every_layer_of_the_demo_dataset() {
    if let Some(reason) = qgis_missing() {
        return common::skip("qgis", &reason);
    }
    // A copy of the run's demo database; the QGIS project stored in it names the database the
    // demo ran in, so it is stored again for this one (the storeys stage, the last, republishes
    // the layers and the project).
    let (db, dir, _) = demo_copy("qgisdemo");
    ok(&run(&db.url, &["process", "--dataset", "demo", "--from", "storeys"]));
    let names_this_db = "SELECT position(convert_to('dbname=&apos;' || current_database() || '&apos;', 'UTF8') IN content) > 0 FROM public.qgis_projects WHERE name = 'demo'";
    assert_eq!(db.scalar(names_this_db), "t", "the project's layers read this database");
    let schema = "ds_demo";
    let expect: serde_json::Map<String, serde_json::Value> = EXAMPLE_LAYERS
        .iter()
        .map(|(l, _, t, r)| {
            let n: usize = db.scalar(&format!("SELECT count(*) FROM {schema}.{l}")).parse().unwrap();
            (l.to_string(), serde_json::json!({"count": n, "type": t, "renderer": r}))
        })
        .collect();
    for l in ["spaces", "doors", "stair_nodes", "navigation_edges", "walkable_voxels"] {
        assert!(expect[l]["count"].as_u64().unwrap() > 0, "{l} is empty");
    }
    let (stdout, _) = check_layers(&db, &dir, schema, &expect);
    for (layer, v) in &expect {
        assert!(stdout.contains(&format!("ok   {layer}: {} features", v["count"])), "{layer} not checked:\n{stdout}");
    }

    // The stored project: a group per storey, every layer's count per storey equal to SQL's.
    let groups = project_expectation(&db, "demo");
    assert_eq!(groups.keys().cloned().collect::<Vec<_>>(), ["Storey 0", "Storey 1"], "the demo has two storeys");
    let expect = serde_json::json!({"srid": 28992, "groups": groups, "order": ["Storey 0", "Storey 1"]});
    let stdout = check_project(&db, &dir, "demo", &expect);
    for (group, layers) in &groups {
        for (layer, n) in layers.as_object().unwrap() {
            assert!(stdout.contains(&format!("ok   {group}/{layer}: {n} features (SQL: {n})")), "{group}/{layer} not checked:\n{stdout}");
        }
    }
    for k in 0..2 {
        let png = std::fs::read(dir.join(format!("storey{k}.png"))).expect("one PNG per storey");
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        assert!(png.len() > 20_000, "storey {k}: PNG of {} bytes looks blank", png.len());
    }
    // Dropping the dataset drops its project.
    assert_eq!(db.scalar("SELECT count(*) FROM public.qgis_projects WHERE name = 'demo'"), "1");
    let out = run(&db.url, &["datasets", "drop", "demo"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(db.scalar("SELECT count(*) FROM public.qgis_projects WHERE name = 'demo'"), "0");
}

/// Per storey group of the stored project (`indoorload::project`), every
/// layer's feature count by SQL with the project's own filter.
fn project_expectation(db: &ScratchDb, dataset: &str) -> serde_json::Map<String, serde_json::Value> {
    let rt = tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap();
    let storeys = rt.block_on(async {
        let client = indoorload::db::connect(&db.url).await.expect("connect");
        let d = indoorload::db::read::grid(&client, dataset).await.expect("dataset");
        indoorload::db::io::storeys::read(&client, d.id).await.expect("storeys")
    });
    let schema = db.scalar(&format!("SELECT indoor._il_layer_schema('{dataset}')"));
    let mut groups = serde_json::Map::new();
    for s in &storeys {
        let mut layers = serde_json::Map::new();
        for l in indoorload::project::LAYERS {
            let n: u64 = db.scalar(&format!("SELECT count(*) FROM {schema}.{} WHERE {}", l.view, indoorload::project::filter(l, s.id))).parse().unwrap();
            layers.insert(l.name.to_string(), n.into());
        }
        groups.insert(indoorload::project::group_name(s), layers.into());
    }
    groups
}

/// Run tests/qgis/check_project.py on the stored project `project`; returns its stdout
/// (the test fails if the script does). PNGs: `dir/storey<n>.png`.
fn check_project(db: &ScratchDb, dir: &std::path::Path, project: &str, expect: &serde_json::Value) -> String {
    let expect_path = dir.join("project-expect.json");
    std::fs::write(&expect_path, serde_json::to_string_pretty(expect).unwrap()).unwrap();
    let t0 = Instant::now();
    let out = Command::new(python())
        .arg(root().join("tests/qgis/check_project.py"))
        .args(["--dbname", &db.name, "--project", project, "--expect"])
        .arg(&expect_path)
        .arg("--png-prefix")
        .arg(dir.join("storey"))
        .env("QT_QPA_PLATFORM", "offscreen")
        .env("XDG_RUNTIME_DIR", dir)
        .output()
        .expect("python runs");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    println!("{stdout}\n(check_project.py took {:.1} s)", t0.elapsed().as_secs_f64());
    assert!(out.status.success(), "check_project.py failed:\n{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(!stdout.contains("FAIL"), "{stdout}");
    stdout
}
