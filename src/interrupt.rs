//! Ctrl-C: the dataset being loaded, so the handler can remove it.

use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};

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

/// Ask long-running work to stop.
pub fn cancel() {
    CANCELLED.store(true, Ordering::SeqCst);
}

/// Has Ctrl-C been pressed?
pub fn cancelled() -> bool {
    CANCELLED.load(Ordering::SeqCst)
}
