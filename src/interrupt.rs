//! Ctrl-C and SIGTERM: a flag the long stages check (the point stream, the
//! MAT's loops, every extraction stage), the dataset being loaded (so the
//! handler can remove it), and the server sessions of this process (so a
//! statement still running after [`CANCEL_RUNNING_AFTER`] is cancelled).
//!
//! # How a command stops
//! 1. The signal watcher (`commands::watch_signals`, a task on the runtime's
//!    worker threads, so a CPU stage on the main thread does not hold it up)
//!    sets [`cancel`].
//! 2. The stage returns an `Interrupted` error at its next check (each
//!    check at most milliseconds apart); a running SQL statement is cancelled
//!    with `pg_cancel_backend` after [`CANCEL_RUNNING_AFTER`] unless the
//!    cleanup has begun ([`cleaning`]).
//! 3. The error path rolls back the transaction (`process`: the earlier
//!    result stays) or removes the partial load (`dataset::abort`), and the
//!    command exits with 130 (SIGINT) or 143 (SIGTERM), within 2 s of the signal.
//! 4. A second signal quits at once; what is left (a nameless `loading` row
//!    without a live owner) is removed by the next command, as after `kill -9`.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
use std::time::Duration;

/// How long a stopping command may let a SQL statement run before it is cancelled.
pub const CANCEL_RUNNING_AFTER: Duration = Duration::from_millis(300);

static LOADING: AtomicI32 = AtomicI32::new(0);

/// Record the id of the dataset being loaded (0: none).
pub fn set_loading(id: i32) {
    LOADING.store(id, Ordering::SeqCst);
}

/// The dataset being loaded, if any.
pub fn loading() -> Option<i32> {
    match LOADING.load(Ordering::SeqCst) {
        0 => None,
        id => Some(id),
    }
}

static CANCELLED: AtomicBool = AtomicBool::new(false);
static SIGNAL: AtomicI32 = AtomicI32::new(0);
static CLEANING: AtomicBool = AtomicBool::new(false);
static BACKENDS: Mutex<Vec<i32>> = Mutex::new(Vec::new());

/// Ask long-running work to stop.
pub fn cancel() {
    CANCELLED.store(true, Ordering::SeqCst);
}

/// Ask long-running work to stop because of signal `signo` (2 SIGINT, 15 SIGTERM).
pub fn cancel_by(signo: i32) {
    SIGNAL.store(signo, Ordering::SeqCst);
    cancel();
}

/// Has Ctrl-C (or SIGTERM) been received?
pub fn cancelled() -> bool {
    CANCELLED.load(Ordering::SeqCst)
}

/// The exit code of an interrupted command: 128 + the signal (130 by default).
pub fn exit_code() -> u8 {
    match SIGNAL.load(Ordering::SeqCst) {
        0 => 130,
        s => (128 + s).clamp(0, 255) as u8,
    }
}

/// The command has begun removing its partial work: running statements are no longer cancelled.
pub fn set_cleaning() {
    CLEANING.store(true, Ordering::SeqCst);
}

/// Has the cleanup begun?
pub fn cleaning() -> bool {
    CLEANING.load(Ordering::SeqCst)
}

/// Remember the server process of a new connection.
pub fn register_backend(pid: i32) {
    if let Ok(mut b) = BACKENDS.lock() {
        b.push(pid);
    }
}

/// The server processes of this process's connections.
pub fn backends() -> Vec<i32> {
    BACKENDS.lock().map(|b| b.clone()).unwrap_or_default()
}

/// `Err(())` once cancelled: `interrupt::check().map_err(|_| MyError::Interrupted)?` in a loop.
#[allow(clippy::result_unit_err)]
pub fn check() -> Result<(), ()> {
    if cancelled() { Err(()) } else { Ok(()) }
}
