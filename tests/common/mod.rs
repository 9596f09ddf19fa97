//! Shared test helpers: a scratch PostGIS database per test, the binary, synthetic LAS files.
#![allow(dead_code)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};

/// Server URL without a database: `INDOORLOAD_TEST_PG` or the machine default.
pub fn server() -> String {
    std::env::var("INDOORLOAD_TEST_PG").unwrap_or_else(|_| "postgres://postgres@127.0.0.1:5432".into())
}

static N: AtomicUsize = AtomicUsize::new(0);

/// A fresh database, dropped when the guard goes out of scope.
pub struct ScratchDb {
    pub name: String,
    pub url: String,
}

fn admin(sql: &str) {
    let out = Command::new("psql")
        .args([&format!("{}/postgres", server()), "-qAt", "-v", "ON_ERROR_STOP=1", "-c", sql])
        .output()
        .expect("psql runs");
    assert!(out.status.success(), "psql {sql}: {}", String::from_utf8_lossy(&out.stderr));
}

impl ScratchDb {
    /// Create `<prefix><test>_<pid>_<n>` (migrated lazily by the first command
    /// that uses it); the prefix is `INDOORLOAD_TEST_DB_PREFIX`, default `il_t_`
    /// (engineers sharing a server keep to their own names).
    pub fn new(tag: &str) -> Self {
        Self::create(tag, "")
    }

    /// A copy of the database `template` (`CREATE DATABASE … TEMPLATE`), named
    /// as [`ScratchDb::new`] names it. Nothing may be connected to `template`
    /// meanwhile: the templates of [`demo_copy`] and [`ingested_copy`] are
    /// read by no test.
    pub fn copy_of(tag: &str, template: &str) -> Self {
        static COPYING: Mutex<()> = Mutex::new(());
        let _one_at_a_time = COPYING.lock().unwrap_or_else(|e| e.into_inner());
        Self::create(tag, &format!(" TEMPLATE {template}"))
    }

    /// `CREATE DATABASE <prefix><tag>_<pid>_<n><options>` (see [`ScratchDb::new`]).
    fn create(tag: &str, options: &str) -> Self {
        let n = N.fetch_add(1, Ordering::SeqCst);
        let prefix = std::env::var("INDOORLOAD_TEST_DB_PREFIX").unwrap_or_else(|_| "il_t_".into());
        assert!(prefix.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_'), "INDOORLOAD_TEST_DB_PREFIX {prefix:?}: lower-case letters, digits, _");
        let name = format!("{prefix}{tag}_{}_{n}", std::process::id());
        admin(&format!("DROP DATABASE IF EXISTS {name}"));
        admin(&format!("CREATE DATABASE {name}{options}"));
        let url = format!("{}/{name}", server());
        Self { name, url }
    }

    /// Run SQL, return rows as `|`-separated text lines.
    pub fn query(&self, sql: &str) -> Vec<String> {
        let out = Command::new("psql").args([&self.url, "-qAt", "-v", "ON_ERROR_STOP=1", "-c", sql]).output().expect("psql runs");
        assert!(out.status.success(), "psql {sql}: {}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8_lossy(&out.stdout).lines().map(|s| s.to_string()).collect()
    }

    /// Run a script of any length (fed on standard input), return its rows.
    pub fn script(&self, sql: &str) -> Vec<String> {
        use std::io::Write;
        let mut child = Command::new("psql")
            .args([&self.url, "-qAt", "-v", "ON_ERROR_STOP=1", "-f", "-"])
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("psql runs");
        child.stdin.take().unwrap().write_all(sql.as_bytes()).unwrap();
        let out = child.wait_with_output().unwrap();
        assert!(out.status.success(), "psql script: {}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8_lossy(&out.stdout).lines().map(|s| s.to_string()).collect()
    }

    /// One value.
    pub fn scalar(&self, sql: &str) -> String {
        self.query(sql).into_iter().next().unwrap_or_default()
    }
}

impl Drop for ScratchDb {
    fn drop(&mut self) {
        if std::env::var("INDOORLOAD_KEEP_TEST_DB").is_err() {
            let _ = Command::new("psql")
                .args([&format!("{}/postgres", server()), "-qAt", "-c", &format!("DROP DATABASE IF EXISTS {} WITH (FORCE)", self.name)])
                .output();
        }
    }
}

/// The built binary.
pub fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_indoorload"))
}

/// Run the binary with `DATABASE_URL = db` and return its output.
pub fn run(db: &str, args: &[&str]) -> Output {
    Command::new(bin()).env("DATABASE_URL", db).env("NO_COLOR", "1").args(args).output().expect("binary runs")
}

/// Start the binary with `DATABASE_URL = db`, its output piped (for a test
/// that signals it, faults its server, or runs several at once).
pub fn spawn(db: &str, args: &[&str]) -> Child {
    Command::new(bin()).env("DATABASE_URL", db).env("NO_COLOR", "1").args(args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().expect("binary runs")
}

/// Wait for `child` at most `limit` (else kill it and fail, naming `what`):
/// its output and how long the wait took.
pub fn wait_within(mut child: Child, limit: std::time::Duration, what: &str) -> (Output, std::time::Duration) {
    let t = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t.elapsed() > limit {
            let _ = child.kill();
            let out = child.wait_with_output().unwrap();
            panic!("{what}: still running after {limit:?}: {}", String::from_utf8_lossy(&out.stderr));
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let took = t.elapsed();
    (child.wait_with_output().unwrap(), took)
}

/// Project root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `../shared` beside the project (where CI has it).
pub fn shared() -> PathBuf {
    root().join("../shared")
}

/// Assert that a command succeeded (else fail with its status, stdout and
/// stderr); returns its stdout and stderr.
pub fn ok_output(out: &Output) -> (String, String) {
    assert!(
        out.status.success(),
        "command failed ({}):\nstdout:\n{}\nstderr:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// [`ok_output`]'s stdout.
pub fn ok(out: &Output) -> String {
    ok_output(out).0
}

/// The binary's arguments `args`, after `-q` (no progress output) when `quiet`.
fn quiet_args<'a>(quiet: bool, args: &[&'a str]) -> Vec<&'a str> {
    let mut v = if quiet { vec!["-q"] } else { vec![] };
    v.extend_from_slice(args);
    v
}

/// The simulations of this run: `simulate` of each (scene, options) runs once
/// into `target/test-tmp/scenes_<pid>/` and every test gets a copy.
static SCENES: Mutex<BTreeMap<String, Arc<OnceLock<PathBuf>>>> = Mutex::new(BTreeMap::new());

/// What `simulate <scene> <options…>` writes, simulated once per test run
/// (the simulator is deterministic: same scene and options, same files);
/// the directory is shared, so callers only read it.
pub fn simulated_once(scene: &str, options: &[&str]) -> PathBuf {
    let key: String = std::iter::once(scene).chain(options.iter().copied()).collect::<Vec<_>>().join(" ");
    let cell = SCENES.lock().unwrap_or_else(|e| e.into_inner()).entry(key.clone()).or_default().clone();
    cell.get_or_init(|| {
        let name: String = key.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
        let dir = root().join(format!("target/test-tmp/scenes_{}", std::process::id())).join(format!("{name}_{}", N.fetch_add(1, Ordering::SeqCst)));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let mut args = vec!["-q", "simulate", scene, "-o", dir.to_str().unwrap()];
        args.extend_from_slice(options);
        ok(&run("", &args));
        dir
    })
    .clone()
}

/// Copy the files of `from` into `to` (recursively).
fn copy_tree(from: &Path, to: &Path) {
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let dst = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            std::fs::create_dir_all(&dst).unwrap();
            copy_tree(&e.path(), &dst);
        } else {
            std::fs::copy(e.path(), &dst).unwrap();
        }
    }
}

/// `simulate` the built-in `scene` (default options) into a fresh temp dir
/// named after `tag`; returns the dir. The scene is simulated once per run
/// ([`simulated_once`]); each caller gets its own copy to write beside.
pub fn simulate_scene(scene: &str, tag: &str) -> PathBuf {
    let dir = temp_dir(tag);
    copy_tree(&simulated_once(scene, &[]), &dir);
    dir
}

/// The scan of `../shared/bench/simscan.py --scene R --seed <seed>`: the
/// one scripts/prefetch-scans.sh made ahead (waiting for it while it is under
/// way), else scanned here into a temp directory. Callers only read it.
pub fn simscan_once(seed: u32) -> PathBuf {
    let ready = root().join(format!("target/test-scans/r{seed}"));
    let partial = root().join(format!("target/test-scans/r{seed}.partial"));
    let started = std::time::Instant::now();
    while partial.exists() && !ready.exists() && started.elapsed() < std::time::Duration::from_secs(600) {
        std::thread::sleep(std::time::Duration::from_millis(200));
    }
    if ready.join("truth.json").is_file() {
        return ready;
    }
    let dir = temp_dir(&format!("simscan{seed}"));
    ok(&Command::new(scorer_python())
        .arg(shared().join("bench/simscan.py"))
        .args(["--scene", "R", "--seed", &seed.to_string(), "-o", dir.to_str().unwrap(), "--quiet"])
        .output()
        .expect("simscan.py runs"));
    dir
}

/// The cloud simscan wrote to `dir` (LAS or LAZ).
pub fn simscan_cloud(dir: &Path) -> PathBuf {
    ["cloud.las", "cloud.laz"].iter().map(|f| dir.join(f)).find(|p| p.exists()).expect("simscan wrote a cloud")
}

/// `ingest` (full extraction) what `simulate` wrote to `dir` into `db` as dataset `name`; returns stdout.
pub fn ingest_scene(db: &ScratchDb, dir: &Path, name: &str, quiet: bool) -> String {
    let (cloud, trajectory) = (dir.join("cloud.laz"), dir.join("trajectory.txt"));
    ok(&run(&db.url, &quiet_args(quiet, &["ingest", cloud.to_str().unwrap(), "--trajectory", trajectory.to_str().unwrap(), "--dataset", name])))
}

/// The databases of this run that [`ingested_once`] made, dropped when the
/// test binary exits ([`drop_shared_dbs`]).
static SHARED_DBS: Mutex<Vec<String>> = Mutex::new(Vec::new());
static SHARED: Mutex<BTreeMap<String, &'static OnceLock<ScratchDb>>> = Mutex::new(BTreeMap::new());

unsafe extern "C" {
    /// The C library's exit hook (std's `process::exit` and a return from `main` run it).
    safe fn atexit(f: extern "C" fn()) -> i32;
}

/// Drop the databases of [`SHARED_DBS`] (unless `INDOORLOAD_KEEP_TEST_DB`).
extern "C" fn drop_shared_dbs() {
    if std::env::var("INDOORLOAD_KEEP_TEST_DB").is_ok() {
        return;
    }
    for name in SHARED_DBS.lock().unwrap_or_else(|e| e.into_inner()).drain(..) {
        let _ = Command::new("psql")
            .args([&format!("{}/postgres", server()), "-qAt", "-c", &format!("DROP DATABASE IF EXISTS {name} WITH (FORCE)")])
            .output();
    }
}

/// Add `name` to the databases dropped when the test binary exits.
fn drop_at_exit(name: &str) {
    let mut names = SHARED_DBS.lock().unwrap_or_else(|e| e.into_inner());
    if names.is_empty() {
        atexit(drop_shared_dbs);
    }
    names.push(name.to_string());
}

/// What `indoorload demo` made, once per test run: its database (read by no
/// test, only copied), its output directory and its stdout.
struct Demo {
    template: ScratchDb,
    dir: PathBuf,
    stdout: String,
}

static DEMO: OnceLock<Demo> = OnceLock::new();

/// `indoorload demo` (the built-in two-storey scene, simulated and ingested
/// as dataset `demo`), run once per test run: each caller gets a database of
/// its own holding that result ([`ScratchDb::copy_of`]), a copy of the
/// demo's output directory to write beside, and the demo's stdout.
pub fn demo_copy(tag: &str) -> (ScratchDb, PathBuf, String) {
    let demo = DEMO.get_or_init(|| {
        let template = ScratchDb::new("demo_template");
        drop_at_exit(&template.name);
        let dir = temp_dir("demo_template");
        let stdout = ok(&run(&template.url, &["demo", "-o", dir.to_str().unwrap()]));
        Demo { template, dir, stdout }
    });
    let db = ScratchDb::copy_of(tag, &demo.template.name);
    let dir = temp_dir(tag);
    copy_tree(&demo.dir, &dir);
    (db, dir, demo.stdout.clone())
}

static TEMPLATES: Mutex<BTreeMap<String, &'static OnceLock<ScratchDb>>> = Mutex::new(BTreeMap::new());

/// A database of the built-in `scene` (simulated once, [`simulated_once`])
/// ingested with the full extraction as dataset `scene`, once per test run,
/// that no test reads or changes: each caller gets a copy of its own
/// ([`ScratchDb::copy_of`]), to read or change, dropped with it.
pub fn ingested_copy(scene: &str, tag: &str) -> ScratchDb {
    let cell = *TEMPLATES.lock().unwrap_or_else(|e| e.into_inner()).entry(scene.to_string()).or_insert_with(|| &*Box::leak(Box::new(OnceLock::new())));
    let template = cell.get_or_init(|| {
        let db = ScratchDb::new(&format!("template_{scene}"));
        drop_at_exit(&db.name);
        ingest_scene(&db, &simulated_once(scene, &[]), scene, true);
        db
    });
    ScratchDb::copy_of(tag, &template.name)
}

/// One copy of [`ingested_copy`]'s `scene` shared by the tests that only
/// read it (they must not change it); dropped when the test binary exits.
pub fn ingested_once(scene: &str) -> &'static ScratchDb {
    let cell = *SHARED.lock().unwrap_or_else(|e| e.into_inner()).entry(scene.to_string()).or_insert_with(|| &*Box::leak(Box::new(OnceLock::new())));
    cell.get_or_init(|| {
        let db = ingested_copy(scene, &format!("shared_{scene}"));
        drop_at_exit(&db.name);
        db
    })
}

/// The IndoorGML 1.0 navigation schema among the offline OGC schemas in `../shared`.
pub fn indoorgml_xsd() -> PathBuf {
    shared().join("schemas/schemas.opengis.net/indoorgml/1.0/indoorgmlnavi.xsd")
}

/// The scorer's Python (`.venv-score`, made by scripts/setup-scorer.sh, which scripts/test.sh runs).
pub fn scorer_python() -> PathBuf {
    let py = root().join(".venv-score/bin/python");
    assert!(py.exists(), "{} is missing: run `bash scripts/setup-scorer.sh` (scripts/test.sh does)", py.display());
    py
}

/// Score `dataset` in `db` against `truth` (`../shared/bench/score.py`): its
/// SUMMARY line as key → value (NaN for a value that is not a number).
pub fn score(db: &ScratchDb, truth: &Path, dataset: &str) -> HashMap<String, f64> {
    let text = ok(&Command::new(scorer_python())
        .arg(shared().join("bench/score.py"))
        .args(["--truth", truth.to_str().unwrap(), "--dataset", dataset, "--database", &db.url])
        .output()
        .expect("score.py runs"));
    let line = text.lines().rev().find(|l| l.starts_with("SUMMARY")).expect("a SUMMARY line");
    println!("{dataset}: {line}");
    line.split_whitespace().skip(1).filter_map(|kv| kv.split_once('=')).map(|(k, v)| (k.to_string(), v.parse::<f64>().unwrap_or(f64::NAN))).collect()
}

/// A temp directory under target/, unique per call.
pub fn temp_dir(tag: &str) -> PathBuf {
    let n = N.fetch_add(1, Ordering::SeqCst);
    let d = root().join("target/test-tmp").join(format!("{tag}_{}_{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Write a LAS 1.2 point-format-1 file of `points` (x, y, z, gps_time), scale 1 mm,
/// offsets at the first point (keeps large coordinates exact).
pub fn write_las(path: &Path, points: &[[f64; 4]]) {
    let mut b = las::Builder::from((1, 2));
    b.point_format = las::point::Format::new(1).unwrap();
    let o = points.first().map(|p| [p[0].floor(), p[1].floor(), p[2].floor()]).unwrap_or([0.0; 3]);
    b.transforms = las::Vector {
        x: las::Transform { scale: 0.001, offset: o[0] },
        y: las::Transform { scale: 0.001, offset: o[1] },
        z: las::Transform { scale: 0.001, offset: o[2] },
    };
    let header = b.into_header().unwrap();
    let mut w = las::Writer::from_path(path, header).unwrap();
    for p in points {
        let pt = las::Point { x: p[0], y: p[1], z: p[2], gps_time: Some(p[3]), ..Default::default() };
        w.write_point(pt).unwrap();
    }
    w.close().unwrap();
}

/// A trajectory file (GeoSLAM Hub style) of (t, x, y, z).
pub fn write_trajectory(path: &Path, samples: &[[f64; 4]]) {
    let mut s = String::from("%time x y z q0 q1 q2 q3\n");
    for p in samples {
        s += &format!("{} {} {} {} 1 0 0 0\n", p[0], p[1], p[2], p[3]);
    }
    std::fs::write(path, s).unwrap();
}

/// A small synthetic "room": a 4 × 3 m floor and two walls, points every 2 cm,
/// times 1000..1010 s; plus a trajectory across it at 1.3 m.
pub fn small_scan(dir: &Path, origin: [f64; 2]) -> (PathBuf, PathBuf, usize) {
    let mut pts = Vec::new();
    let mut t = 1000.0;
    let step = 0.02;
    for i in 0..200 {
        for j in 0..150 {
            pts.push([origin[0] + i as f64 * step, origin[1] + j as f64 * step, 0.0, t]);
            t += 1e-4;
        }
    }
    for i in 0..200 {
        for k in 0..125 {
            pts.push([origin[0] + i as f64 * step, origin[1], k as f64 * step, t]);
            pts.push([origin[0] + i as f64 * step, origin[1] + 3.0, k as f64 * step, t]);
            t += 1e-4;
        }
    }
    let cloud = dir.join("room.las");
    write_las(&cloud, &pts);
    let traj = dir.join("room_traj.txt");
    let samples: Vec<[f64; 4]> = (0..=100).map(|i| [1000.0 + i as f64 * 0.1, origin[0] + 0.5 + i as f64 * 0.03, origin[1] + 1.5, 1.3]).collect();
    write_trajectory(&traj, &samples);
    (cloud, traj, pts.len())
}

/// Is this a CI run (`CI=true`, as GitHub/GitLab and `.ci/run` set it)?
pub fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| matches!(v.to_ascii_lowercase().as_str(), "true" | "1" | "yes"))
}

/// A test that cannot run on this machine. Under CI (`CI=true`) that is a
/// failure (CI installs what the suite needs); locally the test prints
/// `SKIPPED test: reason`, records the line in `target/test-skips.txt`
/// (scripts/test.sh counts them) and returns.
pub fn skip(test: &str, reason: &str) {
    if in_ci() {
        panic!("{test} cannot run in CI: {reason}");
    }
    println!("SKIPPED {test}: {reason}");
    eprintln!("SKIPPED {test}: {reason}");
    use std::io::Write;
    let path = std::env::var_os("INDOORLOAD_SKIP_FILE").map(PathBuf::from).unwrap_or_else(|| root().join("target/test-skips.txt"));
    if let Ok(mut f) = std::fs::OpenOptions::new().create(true).append(true).open(path) {
        let _ = writeln!(f, "{test}: {reason}");
    }
}

/// The release whose databases the current build must upgrade.
pub const OLD_RELEASE: &str = "3bfa16b";

/// The migrations [`OLD_RELEASE`] embedded: V1 to V5 of `migrations/`
/// (a released migration's text never changes).
pub const OLD_RELEASE_MIGRATIONS: u32 = 5;

/// The fixture of [`OLD_RELEASE`] (made by scripts/make-upgrade-fixture.sh):
/// `database.sql.gz`, a plain `pg_dump` of a database that release made and
/// loaded (`simulate tiny`, `ingest … --dataset old_scan`).
pub fn old_release_fixture() -> PathBuf {
    root().join(format!("tests/fixtures/upgrade-{OLD_RELEASE}"))
}

/// Restore the [`old_release_fixture`]'s dump into the empty database `db`.
pub fn restore_old_release_dump(db: &ScratchDb) {
    let dump = old_release_fixture().join("database.sql.gz");
    let gz = std::fs::File::open(&dump).unwrap_or_else(|e| panic!("{}: {e}", dump.display()));
    let unzip = Command::new("gzip").arg("-dc").stdin(gz).stdout(std::process::Stdio::piped()).spawn().expect("gzip runs");
    let out = Command::new("psql")
        .args([&db.url, "-qX", "-v", "ON_ERROR_STOP=1", "-f", "-"])
        .stdin(unzip.stdout.unwrap())
        .output()
        .expect("psql runs");
    assert!(out.status.success(), "restoring {}: {}", dump.display(), String::from_utf8_lossy(&out.stderr));
}

/// What [`OLD_RELEASE`]'s binary does first on any command (after checking
/// for PostGIS): refinery's runner over its embedded migrations
/// ([`OLD_RELEASE_MIGRATIONS`]), with divergent migrations refused;
/// refinery's error, if any.
pub fn old_release_migrate(db: &ScratchDb) -> Result<(), String> {
    let dir = root().join("migrations");
    let version = |f: &Path| f.file_name().and_then(|n| n.to_str()).and_then(|n| n.strip_prefix('V')?.split_once("__")?.0.parse::<u32>().ok());
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|f| f.extension().is_some_and(|e| e == "sql") && version(f.as_path()).is_some_and(|v| v <= OLD_RELEASE_MIGRATIONS))
        .collect();
    files.sort_by_key(|f| version(f.as_path()));
    let migrations: Vec<refinery::Migration> = files
        .iter()
        .map(|f| {
            let name = f.file_stem().unwrap().to_str().unwrap();
            refinery::Migration::unapplied(name, &std::fs::read_to_string(f).unwrap()).unwrap()
        })
        .collect();
    assert_eq!(migrations.len(), OLD_RELEASE_MIGRATIONS as usize, "{}: V1 to V{OLD_RELEASE_MIGRATIONS}", dir.display());
    let rt = tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap();
    rt.block_on(async {
        let (mut client, conn) = tokio_postgres::connect(&db.url, tokio_postgres::NoTls).await.map_err(|e| e.to_string())?;
        tokio::spawn(conn);
        refinery::Runner::new(&migrations).set_abort_divergent(true).run_async(&mut client).await.map(|_| ()).map_err(|e| e.to_string())
    })
}
