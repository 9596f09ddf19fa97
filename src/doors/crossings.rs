//! Step 2: candidate runs → passages (thesis §4.2.2). The trajectory samples
//! in SQL door-candidate voxels, in trajectory order, form runs, one per
//! passage through a doorway; a run longer than `max_run`, or an
//! *around*-only run longer than `max_around_run` (a narrow corridor, not a
//! door frame), is dropped.

use std::collections::HashMap;

use super::model::{Crossing, Method};
use super::params::DoorParams;
use super::walk::{CROSSING_DIR_REACH, path_len, walk_dir};
use crate::grid::{Grid, VoxelKey};
use crate::model::Sample;

/// Runs of flagged samples: (first, last) index, split where the flag is off
/// for more than `gap` seconds.
pub(super) fn runs(samples: &[Sample], flagged: &[bool], gap: f64) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut cur: Option<(usize, usize)> = None;
    for (i, &f) in flagged.iter().enumerate() {
        if !f {
            continue;
        }
        cur = match cur {
            Some((a, b)) if samples[i].t - samples[b].t <= gap => Some((a, i)),
            Some(r) => {
                out.push(r);
                Some((i, i))
            }
            None => Some((i, i)),
        };
    }
    out.extend(cur);
    out
}

/// Passages through the SQL candidates, in trajectory order (step 2).
pub fn crossings(grid: &Grid, samples: &[Sample], candidates: &HashMap<VoxelKey, Method>, p: &DoorParams) -> Vec<Crossing> {
    let methods: Vec<Option<Method>> = samples.iter().map(|s| candidates.get(&grid.key(s.p)).copied()).collect();
    let flagged: Vec<bool> = methods.iter().map(Option::is_some).collect();
    let mut out = Vec::new();
    for (a, b) in runs(samples, &flagged, p.run_gap) {
        let method = methods[a..=b].iter().flatten().fold(None, |m: Option<Method>, &x| Some(m.map_or(x, |m| m.join(x)))).unwrap();
        let len = path_len(samples, a, b);
        if len > p.max_run || (method == Method::Around && len > p.max_around_run) {
            continue;
        }
        let mid = (a + b) / 2;
        out.push(Crossing {
            seq: (a, b),
            at: [samples[mid].p[0], samples[mid].p[1]],
            scanner_z: samples[mid].p[2],
            dir: walk_dir(samples, mid, CROSSING_DIR_REACH),
            method,
            needs_lintel: false,
            // Measured where the floor was seen under the wall sheets' passage.
            floor_k: None,
            face: None,
        });
    }
    out
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::doors::fixtures::walk;

    #[test]
    fn candidate_runs_become_crossings_and_long_around_runs_are_dropped() {
        let g = Grid::new([0.0; 3], 0.05);
        let w = walk();
        let p = DoorParams::default();
        let mut cand = HashMap::new();
        for s in &w[190..215] {
            cand.insert(g.key(s.p), Method::Above);
        }
        let cs = crossings(&g, &w, &cand, &p);
        assert_eq!(cs.len(), 1);
        assert!((cs[0].dir[0] - 1.0).abs() < 1e-6);
        // 2.7 m of 'around' is a corridor.
        let long: HashMap<_, _> = w[50..350].iter().map(|s| (g.key(s.p), Method::Around)).collect();
        assert!(crossings(&g, &w, &long, &p).is_empty());
    }
}
