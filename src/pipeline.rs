//! The stages of the method in order, with timing (written to
//! `indoor.dataset.stats` as `{"stages": {"<stage>": {"seconds", "input", "output"}}, "peak_rss_bytes"}`).

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Time and sizes of one stage run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct StageStat {
    /// Wall-clock seconds.
    pub seconds: f64,
    /// Items in (points, voxels, spaces…).
    pub input: u64,
    /// Items out.
    pub output: u64,
}

/// Stats of a run, in stage order of insertion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct RunStats {
    /// Per stage.
    pub stages: BTreeMap<String, StageStat>,
    /// Peak resident memory of the process (VmHWM), bytes.
    pub peak_rss_bytes: u64,
    /// What the leak cutting did and the doors that still join a space to
    /// itself ([`crate::walkable::leaks`]); absent for a load without extraction.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub leaks: Option<crate::walkable::leaks::LeakReport>,
}

impl RunStats {
    /// Record one stage.
    pub fn record(&mut self, stage: &str, seconds: f64, input: u64, output: u64) {
        self.stages.insert(stage.to_string(), StageStat { seconds, input, output });
        self.peak_rss_bytes = peak_rss_bytes();
    }

    /// As JSON for the dataset row.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).expect("stats serialise")
    }
}

/// Peak resident set size of this process (Linux VmHWM), 0 where unknown.
pub fn peak_rss_bytes() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse::<u64>().ok())
        })
        .map(|kb| kb * 1024)
        .unwrap_or(0)
}
