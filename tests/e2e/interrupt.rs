//! Interrupts (issue 11): Ctrl-C and SIGTERM stop any stage — the MAT's CPU
//! loops included — within 2 s, leave the previous dataset as it was and clean
//! up; `kill -9` leaves nothing the next command does not remove. Each case
//! runs the release binary as a child process on a simulated office (its MAT
//! takes seconds).

use crate::common;
use common::*;

use std::process::{Child, Command, Output};
use std::time::{Duration, Instant};

/// The promise: stopped this soon after the signal.
const STOP_WITHIN: Duration = Duration::from_secs(2);

/// The built-in `office` scene, simulated once per run: (cloud, trajectory).
fn office() -> (String, String) {
    let d = simulated_once("office", &[]).display().to_string();
    (format!("{d}/cloud.laz"), format!("{d}/trajectory.txt"))
}

fn signal(child: &Child, sig: &str) {
    assert!(Command::new("kill").args([sig, &child.id().to_string()]).status().unwrap().success());
}

/// Wait for the child after its signal, returning its output and how long it took.
fn wait(child: Child, limit: Duration) -> (Output, Duration) {
    wait_within(child, limit, "after the signal")
}

fn until(db: &ScratchDb, sql: &str, what: &str) {
    let t = Instant::now();
    while db.scalar(sql) != "1" {
        assert!(t.elapsed() < Duration::from_secs(120), "{what} never happened");
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// A replacing load of `name` whose extraction (its first stage: the MAT) is running.
fn extraction_running(db: &ScratchDb, name: &str) {
    until(
        db,
        &format!(
            "SELECT count(*) FROM indoor.dataset d JOIN pg_class c ON c.relname = 'mat_point_p' || d.id
             JOIN pg_inherits i ON i.inhrelid = c.oid WHERE d.pending_name = '{name}' AND d.name IS NULL AND d.status = 'loading'"
        ),
        "the extraction",
    );
}

/// Everything of dataset `name` that must survive, as one line.
fn state(db: &ScratchDb, name: &str) -> String {
    db.scalar(&format!(
        "SELECT concat_ws(' ', d.id, d.status, d.n_points,
            (SELECT count(*) FROM indoor.voxel v WHERE v.dataset_id = d.id AND v.walkable),
            (SELECT count(*) FROM indoor.wall_voxel v WHERE v.dataset_id = d.id),
            (SELECT count(*) FROM indoor.mat_point v WHERE v.dataset_id = d.id),
            (SELECT count(*) FROM indoor.door x WHERE x.dataset_id = d.id),
            (SELECT count(*) FROM indoor.space x WHERE x.dataset_id = d.id),
            (SELECT count(*) FROM indoor.edge x WHERE x.dataset_id = d.id),
            (SELECT count(*) FROM ds_{name}.spaces))
         FROM indoor.dataset d WHERE d.name = '{name}'"
    ))
}

/// No load in progress and no table of a dataset that is not there.
fn clean(db: &ScratchDb) {
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.dataset WHERE status = 'loading' OR name IS NULL"), "0", "no loading row");
    let stray = db.scalar(
        "SELECT coalesce(string_agg(c.relname, ' '), '') FROM pg_class c WHERE c.relnamespace = 'indoor'::regnamespace AND c.relkind = 'r'
           AND c.relname ~ '_p[0-9]+$' AND NOT EXISTS (SELECT 1 FROM indoor.dataset d WHERE c.relname ~ ('_p' || d.id || '$'))",
    );
    assert_eq!(stray, "", "no partition of a dataset that is gone");
}

#[test]
fn signals_stop_the_mat_within_two_seconds_and_kill_9_leaves_nothing_behind() {
    // the office ingested (a copy of the run's one ingest of it)
    let db = ingested_copy("office", "interrupt");
    let scan = office();
    let ingest = ["ingest", &scan.0, "--trajectory", &scan.1, "--dataset", "office"];
    let before = state(&db, "office");
    assert!(!before.is_empty() && !before.ends_with(" 0"), "a whole dataset: {before}");

    // Ctrl-C while a replacing ingest runs its MAT.
    let child = spawn(&db.url, &ingest);
    extraction_running(&db, "office");
    std::thread::sleep(Duration::from_millis(800));
    signal(&child, "-INT");
    let (out, took) = wait(child, Duration::from_secs(30));
    let e = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{e}");
    eprintln!("Ctrl-C during the MAT of a replacing ingest: exited after {took:?}");
    assert!(took < STOP_WITHIN, "stopped {took:?} after Ctrl-C: {e}");
    assert!(e.contains("interrupted"), "{e}");
    assert!(!e.contains("dataset office:"), "it did not finish the extraction: {e}");
    assert_eq!(state(&db, "office"), before, "the previous dataset as it was");
    clean(&db);

    // SIGTERM while `process` runs its MAT: the transaction is rolled back.
    let id = before.split(' ').next().unwrap().to_string();
    let child = spawn(&db.url, &["process", "--dataset", "office"]);
    until(
        &db,
        &format!("SELECT count(*) FROM pg_locks WHERE locktype = 'advisory' AND database = (SELECT oid FROM pg_database WHERE datname = current_database()) AND classid = {} AND objid = {id} AND objsubid = 2 AND granted", indoorload::db::LOCK_NS),
        "the process",
    );
    std::thread::sleep(Duration::from_millis(2500));
    signal(&child, "-TERM");
    let (out, took) = wait(child, Duration::from_secs(30));
    let e = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(143), "{e}");
    eprintln!("SIGTERM during process: exited after {took:?}");
    assert!(took < STOP_WITHIN, "stopped {took:?} after SIGTERM: {e}");
    assert_eq!(state(&db, "office"), before, "the earlier result stays");
    clean(&db);

    // kill -9 during the MAT: the nameless load stays until the next command removes it.
    let child = spawn(&db.url, &ingest);
    extraction_running(&db, "office");
    std::thread::sleep(Duration::from_millis(800));
    signal(&child, "-KILL");
    let (out, _) = wait(child, Duration::from_secs(10));
    assert_eq!(out.status.code(), None, "killed");
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.dataset WHERE status = 'loading'"), "1", "the dead load is still there");
    // Its server session ends once the server sees the connection gone.
    until(&db, &format!("SELECT (count(*) = 0)::int FROM pg_locks WHERE locktype = 'advisory' AND database = (SELECT oid FROM pg_database WHERE datname = current_database()) AND classid = {} AND granted", indoorload::db::LOCK_NS), "the end of the dead session");
    let list = run(&db.url, &["datasets", "list"]);
    assert!(list.status.success(), "{}", String::from_utf8_lossy(&list.stderr));
    assert!(String::from_utf8_lossy(&list.stdout).contains("office"));
    assert_eq!(state(&db, "office"), before);
    clean(&db);

    // After all that, the dataset is replaced normally.
    let out = run(&db.url, &ingest);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_ne!(state(&db, "office").split(' ').next(), before.split(' ').next(), "a new id");
    clean(&db);
}
