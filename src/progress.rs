//! Progress of long work: an indicatif bar on a terminal, plain `tracing`
//! lines (every few seconds) otherwise.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// Progress of one stage.
pub struct Progress {
    stage: String,
    total: Option<u64>,
    done: u64,
    bar: Option<ProgressBar>,
    started: Instant,
    last_log: Instant,
}

/// Seconds between plain log lines when stderr is not a terminal.
const LOG_EVERY: Duration = Duration::from_secs(5);

impl Progress {
    /// Start a stage of `total` items (points, voxels…) when known.
    pub fn new(stage: &str, total: Option<u64>, unit: &str) -> Self {
        let bar = if std::io::stderr().is_terminal() {
            let b = match total {
                Some(t) => ProgressBar::new(t),
                None => ProgressBar::new_spinner(),
            };
            let tmpl = format!("{{prefix:>9}} [{{elapsed_precise}}] {{bar:30}} {{human_pos}}/{{human_len}} {unit} ({{per_sec}}, eta {{eta}})");
            b.set_style(ProgressStyle::with_template(&tmpl).unwrap_or_else(|_| ProgressStyle::default_bar()));
            b.set_prefix(stage.to_string());
            Some(b)
        } else {
            None
        };
        tracing::info!(stage, total, "{stage}: started");
        let now = Instant::now();
        Self { stage: stage.into(), total, done: 0, bar, started: now, last_log: now }
    }

    /// `n` more items done.
    pub fn inc(&mut self, n: u64) {
        self.done += n;
        if let Some(b) = &self.bar {
            b.inc(n);
        } else if self.last_log.elapsed() >= LOG_EVERY {
            self.last_log = Instant::now();
            let rate = self.done as f64 / self.started.elapsed().as_secs_f64().max(1e-9);
            tracing::info!(stage = %self.stage, done = self.done, total = self.total, rate = rate as u64, "{}: {} done", self.stage, self.done);
        }
    }

    /// The stage is over; returns its seconds.
    pub fn finish(self) -> f64 {
        let s = self.started.elapsed().as_secs_f64();
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
        tracing::info!(stage = %self.stage, done = self.done, seconds = s, "{}: finished in {:.2} s", self.stage, s);
        s
    }
}
