//! Stands and walks on one clock: the scanner stands at each station while it
//! scans ([`StationParams::stand_seconds`]), then walks to the next at
//! [`StationParams::walk_speed`]. The trajectory has a sample every
//! 1/[`StationParams::sample_rate`] s; a station's points get times spread
//! over its stand.

use super::params::StationParams;
use crate::model::Sample;

/// The first stand starts at this time, s (any clock works; not zero, so a
/// time of 0 stays recognisable as "no time").
pub const START_TIME: f64 = 1000.0;

/// The walk and stands of a scan made from stations.
#[derive(Debug, Clone)]
pub struct Timeline {
    /// Trajectory samples, in time order.
    pub samples: Vec<Sample>,
    /// Each station's stand (start, end), by station index.
    pub stands: Vec<(f64, f64)>,
}

/// The time of point `k` of `n` of a stand.
pub fn point_time(stand: (f64, f64), k: u64, n: u64) -> f64 {
    stand.0 + (stand.1 - stand.0) * (k as f64 + 0.5) / n.max(1) as f64
}

/// Stand at each station of `order`, walking `legs[i]` (plan polyline from
/// `order[i]` to `order[i + 1]`) between them; the walk's height goes
/// linearly from one origin's height to the next.
pub fn build(order: &[usize], origins: &[[f64; 3]], legs: &[Vec<[f64; 2]>], prm: &StationParams) -> Timeline {
    let dt = 1.0 / prm.sample_rate;
    let mut t = START_TIME;
    let mut samples = Vec::new();
    let mut stands = vec![(0.0, 0.0); origins.len()];
    for (i, &s) in order.iter().enumerate() {
        let start = t;
        let o = origins[s];
        let steps = (prm.stand_seconds / dt).round().max(1.0) as usize;
        for _ in 0..steps {
            samples.push(Sample { t, p: o });
            t += dt;
        }
        stands[s] = (start, t);
        let Some(leg) = legs.get(i) else { continue };
        let next = origins[order[i + 1]];
        let total: f64 = leg.windows(2).map(|w| ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt()).sum();
        let step = prm.walk_speed * dt;
        // The next sample's distance along the leg.
        let mut next_at = step;
        let mut walked = 0.0;
        for w in leg.windows(2) {
            let len = ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt();
            while next_at < walked + len && next_at < total {
                let f = (next_at - walked) / len;
                let z = o[2] + (next[2] - o[2]) * (next_at / total);
                samples.push(Sample { t, p: [w[0][0] + f * (w[1][0] - w[0][0]), w[0][1] + f * (w[1][1] - w[0][1]), z] });
                t += dt;
                next_at += step;
            }
            walked += len;
        }
    }
    Timeline { samples, stands }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn stands_and_walks_follow_on_one_clock() {
        let prm = StationParams { stand_seconds: 1.0, sample_rate: 10.0, walk_speed: 1.0, ..StationParams::default() };
        let origins = [[0.0, 0.0, 1.5], [2.0, 0.0, 1.7]];
        let tl = build(&[0, 1], &origins, &[vec![[0.0, 0.0], [2.0, 0.0]]], &prm);
        assert!(tl.samples.windows(2).all(|w| w[1].t > w[0].t), "times increase");
        assert!((tl.stands[0].1 - tl.stands[0].0 - 1.0).abs() < 1e-9);
        assert!(tl.stands[1].0 > tl.stands[0].1 + 1.8, "two metres of walk at 1 m/s between the stands");
        let mid = tl.samples.iter().find(|s| (s.p[0] - 1.0).abs() < 0.05).unwrap();
        assert!((mid.p[2] - 1.6).abs() < 0.01, "height halfway: {:?}", mid.p);
        let steps: Vec<f64> = tl.samples.windows(2).map(|w| ((w[1].p[0] - w[0].p[0]).powi(2) + (w[1].p[1] - w[0].p[1]).powi(2)).sqrt()).collect();
        assert!(steps.iter().all(|&d| d < 0.1 + 1e-9), "no jump longer than a sample's walk");
    }

    #[test]
    fn point_times_lie_inside_the_stand() {
        let s = (10.0, 70.0);
        assert!(point_time(s, 0, 100) > 10.0 && point_time(s, 99, 100) < 70.0);
    }
}
