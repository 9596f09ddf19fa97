//! What a walker stands on, and the surface under every trajectory sample
//! (thesis §2.2.2): step 1 of the walkable stage ([`super`]).
//!
//! # Algorithm
//! The walk's angle over `angle_window` metres of horizontal walk centred
//! on each sample: above `stair_angle_deg` it is a stair, above
//! `slope_angle_deg` a slope, else a floor. Runs of stair or slope shorter
//! than `min_run` become floor.

use serde::{Deserialize, Serialize};

use super::WalkableParams;
use crate::geom::hdist;
use crate::model::Sample;

/// What a walker stands on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Surface {
    /// Level floor.
    Floor,
    /// A flight of steps.
    Stair,
    /// A ramp.
    Slope,
}

impl Surface {
    /// The contract's name.
    pub fn as_str(self) -> &'static str {
        match self {
            Surface::Floor => "floor",
            Surface::Stair => "stair",
            Surface::Slope => "slope",
        }
    }
}


/// The surface under every trajectory sample, from the walk's angle over
/// `angle_window` metres of horizontal walk centred on the sample; stretches
/// of stair/slope shorter than `min_run` become floor, and a walker standing
/// still keeps the surface he was on.
pub fn classify_trajectory(samples: &[Sample], p: &WalkableParams) -> Vec<Surface> {
    let n = samples.len();
    let mut out = vec![Surface::Floor; n];
    if n < 2 {
        return out;
    }
    // Cumulative horizontal distance along the walk.
    let mut s = vec![0.0; n];
    for i in 1..n {
        s[i] = s[i - 1] + hdist(samples[i - 1].p, samples[i].p);
    }
    let half = p.angle_window / 2.0;
    let (tan_stair, tan_slope) = (p.stair_angle_deg.to_radians().tan(), p.slope_angle_deg.to_radians().tan());
    let (mut lo, mut hi) = (0usize, 0usize);
    for i in 0..n {
        while s[i] - s[lo] > half {
            lo += 1;
        }
        while hi + 1 < n && s[hi + 1] - s[i] <= half {
            hi += 1;
        }
        let h = s[hi] - s[lo];
        if h < half {
            out[i] = if i > 0 { out[i - 1] } else { Surface::Floor };
            continue;
        }
        let g = (samples[hi].p[2] - samples[lo].p[2]).abs() / h;
        out[i] = if g > tan_stair {
            Surface::Stair
        } else if g > tan_slope {
            Surface::Slope
        } else {
            Surface::Floor
        };
    }
    // Drop short runs of stair/slope.
    let mut i = 0;
    while i < n {
        let mut j = i;
        while j + 1 < n && out[j + 1] == out[i] {
            j += 1;
        }
        if out[i] != Surface::Floor && s[j] - s[i] < p.min_run {
            for o in &mut out[i..=j] {
                *o = Surface::Floor;
            }
        }
        i = j + 1;
    }
    out
}


#[cfg(test)]
mod test {
    use super::*;
    use crate::walkable::fixtures::walk_line;

    #[test]
    fn stairs_and_ramps_are_told_from_floors() {
        let p = WalkableParams::default();
        // 3 m flat, 3 m of stair (30°), 3 m flat.
        let mut s = walk_line([0.0, 0.0, 1.3], [3.0, 0.0, 1.3], 300);
        s.extend(walk_line([3.0, 0.0, 1.3], [6.0, 0.0, 1.3 + 3.0 * 30f64.to_radians().tan()], 300));
        s.extend(walk_line([6.0, 0.0, 3.03], [9.0, 0.0, 3.03], 300));
        let c = classify_trajectory(&s, &p);
        assert_eq!(c[100], Surface::Floor);
        assert_eq!(c[450], Surface::Stair);
        assert_eq!(c[800], Surface::Floor);
        // A 1:12 ramp is a slope.
        let r = walk_line([0.0, 0.0, 1.3], [6.0, 0.0, 1.8], 600);
        assert_eq!(classify_trajectory(&r, &p)[300], Surface::Slope);
    }
}
