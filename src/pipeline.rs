//! The stages of the method in order, with timing (written to `indoor.dataset.stats`).
