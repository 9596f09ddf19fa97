//! The stages of the extraction (after the load) and what a run of them
//! records: [`Stage`] gives each one's name, order, thesis section and the
//! stats keys it writes; [`RunStats`] their timing (written to
//! `indoor.dataset.stats` as `{"stages": {"<key>": {"seconds", "input",
//! "output"}}, "peak_rss_bytes"}`).
//!
//! The runner that drives them in this order ([`crate::pipeline::run`])
//! and each stage's glue live in [`crate::pipeline`]; this module is the
//! plain description every layer may read (errors, the CLI's `--from`).

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A stage of the extraction (after the load), in run order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, clap::ValueEnum)]
pub enum Stage {
    /// Normals, shrinking-ball medial axis, medial sheets, wall sheets.
    Mat,
    /// Trajectory surfaces, moving objects, walkable floor growth.
    Walkable,
    /// Doorway candidates, passages, fallback, measuring, merging.
    Doors,
    /// Walkable components with door voxels as barriers.
    Clusters,
    /// Wall gaps no walk went through cut; clusters merged in SQL.
    Leaks,
    /// α-shape floor polygons, partition, kinds, interior points.
    Spaces,
    /// Stair ends and the connectivity graph.
    Graph,
    /// The navigation graph (subspacing).
    Subspace,
    /// Storeys and every row's storey.
    Storeys,
}

impl Stage {
    /// Every stage, in run order.
    pub const ALL: [Stage; 9] =
        [Stage::Mat, Stage::Walkable, Stage::Doors, Stage::Clusters, Stage::Leaks, Stage::Spaces, Stage::Graph, Stage::Subspace, Stage::Storeys];

    /// The name (`process --from NAME`, logs, errors).
    pub fn name(self) -> &'static str {
        match self {
            Stage::Mat => "mat",
            Stage::Walkable => "walkable",
            Stage::Doors => "doors",
            Stage::Clusters => "clusters",
            Stage::Leaks => "leaks",
            Stage::Spaces => "spaces",
            Stage::Graph => "graph",
            Stage::Subspace => "subspace",
            Stage::Storeys => "storeys",
        }
    }

    /// Position in the run, 0 for the first.
    pub fn order(self) -> usize {
        self as usize
    }

    /// The thesis sections it implements (Flikweert 2019).
    pub fn thesis(self) -> &'static str {
        match self {
            Stage::Mat => "§2.4.2, §4.1, §5.2.2",
            Stage::Walkable => "§2.2.2, §5.2.1",
            Stage::Doors => "§4.2.2, §5.2.3",
            Stage::Clusters => "§4.3.1",
            Stage::Leaks => "§4.3.1 (beyond the thesis)",
            Stage::Spaces => "§4.3.3",
            Stage::Graph => "§4.3.2, §4.4.2",
            Stage::Subspace => "§4.4",
            Stage::Storeys => "§4.3.2, §5.2.8",
        }
    }

    /// The keys of `indoor.dataset.stats -> 'stages'` it records (fixed:
    /// SQL and tests read them).
    pub fn stats_keys(self) -> &'static [&'static str] {
        match self {
            Stage::Mat => &["normals", "mat", "sheets", "wall_voxels"],
            Stage::Walkable => &["walkable"],
            Stage::Doors => &["doors"],
            Stage::Clusters => &["clusters"],
            Stage::Leaks => &["leaks", "merge"],
            Stage::Spaces => &["spaces"],
            Stage::Graph => &["graph"],
            Stage::Subspace => &["subspace"],
            Stage::Storeys => &[],
        }
    }
}

impl std::fmt::Display for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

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
    /// itself ([`crate::leaks`]); absent for a load without extraction.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub leaks: Option<crate::leaks::LeakReport>,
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

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn stages_in_order_with_unique_names_and_keys() {
        for (n, s) in Stage::ALL.iter().enumerate() {
            assert_eq!(s.order(), n);
        }
        let mut names: Vec<&str> = Stage::ALL.iter().map(|s| s.name()).collect();
        let mut keys: Vec<&str> = Stage::ALL.iter().flat_map(|s| s.stats_keys().iter().copied()).collect();
        names.dedup();
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(names.len(), 9);
        assert_eq!(keys.len(), 12);
        // The CLI value of each stage is its name.
        for s in Stage::ALL {
            assert_eq!(<Stage as clap::ValueEnum>::from_str(s.name(), false).unwrap(), s);
        }
    }
}
