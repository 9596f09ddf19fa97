//! Faults of the server: a PostgreSQL restart (fast and immediate) during an
//! ingest's COPY and during its extraction, the COPY's backend terminated, and
//! the server down when a command starts. Each runs against a cluster of its
//! own (`pg_createcluster` on a free port, dropped at the end), so the rest of
//! the suite, running beside it, never sees a restart. Every fault must end the
//! command within [`FAIL_WITHIN`] with one error naming the phase, leave the
//! earlier dataset of the name as it was and no half-written one visible, and
//! a re-run must succeed.

use crate::common;
use common::*;

use std::process::{Child, Command};
use std::time::{Duration, Instant};

/// The promise: a command whose server went away ends this soon.
const FAIL_WITHIN: Duration = Duration::from_secs(60);

/// A PostgreSQL 15 cluster of this test's own, with trust authentication on
/// 127.0.0.1; dropped (stopped and removed) when it goes out of scope.
struct Cluster {
    name: String,
    port: u16,
}

impl Cluster {
    /// Whether clusters (and mounts) can be made here; [`skip`] if not.
    fn possible(tag: &str) -> bool {
        // Whether pg_createcluster is installed (it runs at all): not pg_lsclusters' exit
        // status, which fails while the test beside this one drops its cluster.
        let have = Command::new("pg_createcluster").arg("--help").output().is_ok();
        let root = Command::new("id").arg("-u").output().is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0");
        if !have || !root {
            skip(tag, "needs pg_createcluster (postgresql-common) run as root");
        }
        have && root
    }

    /// `None` (after [`skip`]) where clusters cannot be made here. Each test
    /// looks for a free port from its own `first` (the tests run side by side).
    fn new(tag: &str, first: u16) -> Option<Self> {
        if !Self::possible(tag) {
            return None;
        }
        let name = format!("il{tag}{}", std::process::id());
        // A port nobody listens on.
        let port = (first..first + 40).find(|p| std::net::TcpStream::connect(("127.0.0.1", *p)).is_err()).expect("a free port");
        let made = Command::new("pg_createcluster")
            .args(["15", &name, "-p", &port.to_string(), "--start", "--", "--auth=trust"])
            .output()
            .expect("pg_createcluster runs");
        assert!(made.status.success(), "pg_createcluster: {}", String::from_utf8_lossy(&made.stderr));
        let c = Cluster { name, port };
        c.psql("postgres", "CREATE DATABASE faults");
        Some(c)
    }

    fn url(&self) -> String {
        format!("postgres://postgres@127.0.0.1:{}/faults", self.port)
    }

    fn psql(&self, db: &str, sql: &str) -> String {
        let out = Command::new("psql")
            .args([&format!("postgres://postgres@127.0.0.1:{}/{db}", self.port), "-qAt", "-v", "ON_ERROR_STOP=1", "-c", sql])
            .output()
            .expect("psql runs");
        assert!(out.status.success(), "psql {sql}: {}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8_lossy(&out.stdout).trim().to_string()
    }

    /// `pg_ctlcluster … ACTION [-m MODE]`.
    fn ctl(&self, action: &str, mode: Option<&str>) {
        let mut args = vec!["15", &self.name, action];
        if let Some(m) = mode {
            args.extend(["-m", m]);
        }
        let out = Command::new("pg_ctlcluster").args(&args).output().expect("pg_ctlcluster runs");
        assert!(out.status.success(), "pg_ctlcluster {action}: {}", String::from_utf8_lossy(&out.stderr));
    }

    /// Polls `sql` (one count) until it is positive.
    fn until(&self, sql: &str, what: &str) {
        let t = Instant::now();
        while !self.try_scalar(sql).is_some_and(|v| v.parse::<i64>().is_ok_and(|n| n > 0)) {
            assert!(t.elapsed() < Duration::from_secs(120), "{what} never happened");
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    fn try_scalar(&self, sql: &str) -> Option<String> {
        let out = Command::new("psql").args([&self.url(), "-qAt", "-c", sql]).output().ok()?;
        out.status.success().then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
    }

    /// Dataset `name` as one line: id, status, points and counts of its layers.
    fn state(&self, name: &str) -> String {
        self.psql(
            "faults",
            &format!(
                "SELECT concat_ws(' ', d.id, d.status, d.n_points,
                    (SELECT count(*) FROM indoor.voxel v WHERE v.dataset_id = d.id AND v.walkable),
                    (SELECT count(*) FROM indoor.door x WHERE x.dataset_id = d.id),
                    (SELECT count(*) FROM indoor.space x WHERE x.dataset_id = d.id),
                    (SELECT count(*) FROM indoor.edge x WHERE x.dataset_id = d.id),
                    (SELECT count(*) FROM ds_{name}.spaces))
                 FROM indoor.dataset d WHERE d.name = '{name}'"
            ),
        )
    }

    /// The names `datasets list` shows (what readers see).
    fn listed(&self) -> Vec<String> {
        let out = run(&self.url(), &["datasets", "list"]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8_lossy(&out.stdout).lines().skip(1).filter_map(|l| l.split_whitespace().next().map(String::from)).collect()
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let _ = Command::new("pg_dropcluster").args(["15", &self.name, "--stop"]).output();
    }
}

/// Waits for `child`, which must fail within [`FAIL_WITHIN`] of `since` with an error naming `phase`.
fn fails_naming(child: Child, since: Instant, phase: &str) -> String {
    let (out, _) = wait_within(child, FAIL_WITHIN.saturating_sub(since.elapsed()), "after the fault");
    let took = since.elapsed();
    let e = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!out.status.success(), "it failed: {e}");
    assert!(!e.contains("panicked"), "{e}");
    let errors: Vec<&str> = e.lines().filter(|l| l.starts_with("error:")).collect();
    assert_eq!(errors.len(), 1, "one error: {e}");
    assert!(errors[0].contains(phase), "the error names {phase:?}: {e}");
    eprintln!("{phase}: ended {took:?} after the fault: {}", errors[0]);
    e
}

/// What a COPY of the points looks like in `pg_stat_activity`.
const COPY_RUNNING: &str = "SELECT count(*) FROM pg_stat_activity WHERE state = 'active' AND query ILIKE 'COPY indoor.point_patch%'";

#[test]
fn a_server_restart_or_a_dropped_connection_mid_ingest_ends_it_with_one_clear_error_and_keeps_the_earlier_dataset() {
    let Some(pg) = Cluster::new("server_faults", 5490) else { return };
    let url = pg.url();
    let d = simulated_once("office", &[]).display().to_string();
    let (cloud, traj) = (format!("{d}/cloud.laz"), format!("{d}/trajectory.txt"));
    let full = ["ingest", cloud.as_str(), "--trajectory", traj.as_str(), "--dataset", "office"];
    let load_only = ["ingest", cloud.as_str(), "--trajectory", traj.as_str(), "--dataset", "office", "--load-only"];

    // The server down when the command starts.
    pg.ctl("stop", Some("fast"));
    let t = Instant::now();
    let e = fails_naming(spawn(&url, &["datasets", "list"]), t, "connect");
    assert!(e.contains(&pg.port.to_string()), "names the server: {e}");
    pg.ctl("start", None);

    let out = run(&url, &full);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let before = pg.state("office");
    assert!(!before.is_empty() && !before.ends_with(" 0"), "a whole dataset: {before}");

    // A fast restart while the points are copied in.
    let child = spawn(&url, &load_only);
    pg.until(COPY_RUNNING, "the points' COPY");
    let t = Instant::now();
    pg.ctl("restart", Some("fast"));
    fails_naming(child, t, "COPY into indoor.point_patch");
    assert_eq!(pg.listed(), ["office"], "no half-written dataset is visible");
    assert_eq!(pg.state("office"), before, "the earlier dataset as it was");

    // The COPY's backend terminated (the server stays up).
    let child = spawn(&url, &load_only);
    pg.until(COPY_RUNNING, "the points' COPY");
    let t = Instant::now();
    pg.psql("faults", &COPY_RUNNING.replace("SELECT count(*)", "SELECT count(pg_terminate_backend(pid))"));
    fails_naming(child, t, "COPY into indoor.point_patch");
    assert_eq!(pg.listed(), ["office"]);
    assert_eq!(pg.state("office"), before);

    // An immediate restart (a crash and recovery) during the extraction's MAT.
    let child = spawn(&url, &full);
    pg.until(
        "SELECT count(*) FROM indoor.dataset d JOIN pg_class c ON c.relname = 'mat_point_p' || d.id
         JOIN pg_inherits i ON i.inhrelid = c.oid WHERE d.pending_name = 'office' AND d.name IS NULL AND d.status = 'loading'",
        "the extraction",
    );
    std::thread::sleep(Duration::from_millis(300));
    let t = Instant::now();
    pg.ctl("restart", Some("immediate"));
    let e = fails_naming(child, t, "extraction: stage mat");
    assert_eq!(e.matches("COPY into mat_point").count(), 1, "each cause once: {e}");
    assert_eq!(pg.listed(), ["office"]);
    assert_eq!(pg.state("office"), before);

    // The re-run succeeds, and what the failed loads left is gone.
    let out = run(&url, &full);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let after = pg.state("office");
    assert_ne!(after.split(' ').next(), before.split(' ').next(), "a new dataset: {after}");
    assert_eq!(after.split(' ').skip(1).collect::<Vec<_>>(), before.split(' ').skip(1).collect::<Vec<_>>(), "the same result");
    assert_eq!(pg.psql("faults", "SELECT count(*) FROM indoor.dataset WHERE status = 'loading' OR name IS NULL"), "0", "no failed load left");
}

/// A tmpfs of `mib` MiB mounted on a fresh directory, owned by the server's
/// user; unmounted when it goes out of scope.
struct SmallDisk {
    dir: std::path::PathBuf,
}

impl SmallDisk {
    fn new(tag: &str, mib: u32) -> Self {
        let dir = std::env::temp_dir().join(format!("indoorload-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let sh = |args: &[&str]| {
            let out = Command::new(args[0]).args(&args[1..]).output().expect("runs");
            assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
        };
        let d = dir.to_str().unwrap();
        sh(&["mount", "-t", "tmpfs", "-o", &format!("size={mib}m"), "tmpfs", d]);
        sh(&["chown", "postgres:postgres", d]);
        SmallDisk { dir }
    }

    /// Grows it to `mib` MiB (frees space without touching the data).
    fn grow(&self, mib: u32) {
        let out = Command::new("mount").args(["-o", &format!("remount,size={mib}m"), self.dir.to_str().unwrap()]).output().unwrap();
        assert!(out.status.success(), "remount: {}", String::from_utf8_lossy(&out.stderr));
    }
}

impl Drop for SmallDisk {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.dir).output();
        let _ = std::fs::remove_dir(&self.dir);
    }
}

#[test]
fn a_full_disk_stops_the_ingest_naming_the_space_it_needs_and_the_other_datasets_still_read() {
    if !Cluster::possible("full_disk") {
        return;
    }
    // Made before the cluster, so unmounted after it is dropped.
    let disk = SmallDisk::new("full-disk", 48);
    let Some(pg) = Cluster::new("full_disk", 5530) else { return };
    // Every table of the datasets goes to a tablespace on the small disk.
    pg.psql("faults", &format!("CREATE TABLESPACE small LOCATION '{}'", disk.dir.display()));
    pg.psql("faults", "ALTER DATABASE faults SET default_tablespace = small");
    let url = pg.url();
    let scan = |scene: &str| {
        let d = simulated_once(scene, &[]).display().to_string();
        (format!("{d}/cloud.laz"), format!("{d}/trajectory.txt"))
    };
    let (tiny, tiny_traj) = scan("tiny");
    let out = run(&url, &["ingest", &tiny, "--trajectory", &tiny_traj, "--dataset", "tiny"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let before = pg.state("tiny");

    // The office scan (about 180 MB on the server) does not fit.
    let (office, office_traj) = scan("office");
    let out = run(&url, &["ingest", &office, "--trajectory", &office_traj, "--dataset", "office"]);
    let e = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!out.status.success(), "{e}");
    let line = e.lines().find(|l| l.starts_with("error:")).unwrap_or_else(|| panic!("one error: {e}"));
    assert!(line.contains("disk is full") && line.contains("MiB there") && line.contains("1633505 points"), "{line}");
    let mib: u64 = line.split("needs about ").nth(1).and_then(|r| r.split(' ').next()).and_then(|v| v.parse().ok()).expect("the space needed");
    assert!((150..=400).contains(&mib), "the office needs about 180 MB: {line}");
    assert_eq!(pg.listed(), ["tiny"], "nothing half-visible");
    assert_eq!(pg.state("tiny"), before, "the other dataset as it was");
    assert!(pg.psql("faults", "SELECT count(*) FROM ds_tiny.spaces").parse::<i64>().unwrap() > 0, "and it reads");

    // Space freed: the same command succeeds.
    disk.grow(512);
    let out = run(&url, &["ingest", &office, "--trajectory", &office_traj, "--dataset", "office"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(pg.listed(), ["office", "tiny"]);
    assert_eq!(pg.psql("faults", "SELECT count(*) FROM indoor.dataset WHERE status = 'loading' OR name IS NULL"), "0", "no failed load left");
}
