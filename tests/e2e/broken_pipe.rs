//! Output into a reader that went away (`indoorload datasets list | head -1`,
//! issue 12): the command exits 0 without a panic message, as `ls | head` does.

use crate::common;
use common::*;

use std::io::Read;
use std::process::{Command, Stdio};

/// Run `args` with stdout a pipe whose read end is closed before the command writes.
fn into_closed_pipe(db: &str, args: &[&str]) -> (std::process::ExitStatus, String) {
    let mut child = Command::new(bin())
        .env("DATABASE_URL", db)
        .env("NO_COLOR", "1")
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("binary runs");
    drop(child.stdout.take());
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    (child.wait().unwrap(), err)
}

#[test]
fn datasets_list_into_a_closed_pipe_exits_0() {
    let db = ScratchDb::new("pipe");
    // Migrate first, so the list is written at once.
    assert!(run(&db.url, &["datasets", "list"]).status.success());
    let (status, err) = into_closed_pipe(&db.url, &["datasets", "list"]);
    assert!(status.success(), "exit {status:?}, stderr: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(!err.contains("error"), "{err}");
}
