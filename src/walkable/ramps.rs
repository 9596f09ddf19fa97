//! Where a ramp is (beyond the thesis): the floor that the growth reaches
//! from a ramp's seeds is a ramp only where it lies on the walked incline.
//!
//! [`super::grow`] gives each walkable voxel the surface of the seed it was
//! reached from (§2.2.2). A ramp's lower end is level with the floor around
//! it, so without this test the slope's growth ran out over the level floor
//! beside the ramp, as far as it got before the floor's own growth: on
//! `two_storey` the slope space took the east half of room g3 (IoU 0.65).
//!
//! # Algorithm
//! 1. Each run of consecutive slope seeds (trajectory order) is a walked line
//!    on the ramp: the polyline of their voxel centres, with each seed's arc
//!    length `s` along it (horizontal).
//! 2. A ramp rises steadily along its walk, straight or curved: its height
//!    is `z = a + b s`, least squares over the run's seeds (which smooths the
//!    voxel steps of the seeds' own heights).
//! 3. A voxel is on the ramp when, for some run, the nearest point of the
//!    walked line to it (in xy) is not beyond the line's ends by more than a
//!    voxel, and its centre is within half a voxel plus
//!    [`WalkableParams::ramp_tolerance`] of `a + b s` there. The level floor
//!    beside a ramp leaves it where the ramp is more than a voxel above it
//!    (0.8–1.3 m up a 1:12 ramp at 7 cm voxels), the floor beyond the
//!    ramp's top at once.
//! 4. Where the ramp is still level with its foot or its head (within the
//!    same tolerance of the incline's height at either end of the walked
//!    line) it cannot be told from the floor beside it: it is floor, so the
//!    floor beside a ramp's foot stays joined to the room it is part of
//!    (before, a strip of g3 between the ramp and the wall was cut off by the
//!    slope's foot and lost).

use super::{Surface, WalkableParams};
use crate::geom::{dist2d, hdist, sq_dist_point_segment};
use crate::grid::{Grid, VoxelKey};

/// One walked line up or down a ramp, with its fitted incline.
#[derive(Debug, Clone, PartialEq)]
pub struct RampLine {
    /// Seed voxel centres in walk order (world).
    points: Vec<[f64; 3]>,
    /// Arc length of each point along the line (xy), m.
    s: Vec<f64>,
    /// Height at arc length 0, m.
    a: f64,
    /// Rise per metre of walk.
    b: f64,
}

impl RampLine {
    /// The line through `points` (walk order; at least two), its incline fitted.
    pub fn fit(points: Vec<[f64; 3]>) -> Option<Self> {
        if points.len() < 2 {
            return None;
        }
        let mut s = vec![0.0];
        for w in points.windows(2) {
            s.push(s[s.len() - 1] + hdist(w[0], w[1]));
        }
        let (a, b) = line_fit(&s, &points.iter().map(|p| p[2]).collect::<Vec<_>>())?;
        Some(Self { points, s, a, b })
    }

    /// Length of the line, m (xy).
    pub fn length(&self) -> f64 {
        self.s[self.s.len() - 1]
    }

    /// Rise per metre of walk.
    pub fn gradient(&self) -> f64 {
        self.b
    }

    /// Arc length of the nearest point of the line to `q` (xy), unclamped
    /// past the two ends (negative before the first point).
    fn arc_length_at(&self, q: [f64; 2]) -> f64 {
        let mut best = (f64::INFINITY, 0.0);
        let last = self.points.len() - 2;
        for (i, w) in self.points.windows(2).enumerate() {
            let (a, b) = ([w[0][0], w[0][1]], [w[1][0], w[1][1]]);
            let d = sq_dist_point_segment(q, a, b);
            if d < best.0 {
                // Only the end segments extend past their ends.
                let lo = if i == 0 { f64::NEG_INFINITY } else { 0.0 };
                let hi = if i == last { f64::INFINITY } else { dist2d(a, b) };
                best = (d, self.s[i] + along(q, a, b).clamp(lo, hi));
            }
        }
        best.1
    }

    /// Height of the fitted incline at arc length `s`, m.
    fn height_at(&self, s: f64) -> f64 {
        self.a + self.b * s
    }

    /// Is a voxel centred at `c` on this ramp (module docs, step 3), and not
    /// level with either of its ends (step 4)?
    pub fn holds(&self, c: [f64; 3], voxel: f64, tolerance: f64) -> bool {
        let s = self.arc_length_at([c[0], c[1]]);
        let near = |z: f64| (c[2] - z).abs() <= voxel / 2.0 + tolerance;
        s >= -voxel
            && s <= self.length() + voxel
            && near(self.height_at(s))
            && !near(self.height_at(0.0))
            && !near(self.height_at(self.length()))
    }
}

/// Signed distance of `q`'s projection from `a` along the segment `a b`,
/// not clamped to the segment (0 when it has no length).
fn along(q: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let l = dist2d(a, b);
    if l > 0.0 { ((q[0] - a[0]) * (b[0] - a[0]) + (q[1] - a[1]) * (b[1] - a[1])) / l } else { 0.0 }
}

/// Least-squares line `y = a + b x`; `None` when every `x` is the same.
fn line_fit(x: &[f64], y: &[f64]) -> Option<(f64, f64)> {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxx: f64 = x.iter().map(|v| (v - mx) * (v - mx)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let sxy: f64 = x.iter().zip(y).map(|(u, v)| (u - mx) * (v - my)).sum();
    let b = sxy / sxx;
    Some((my - b * mx, b))
}

/// The walked lines of every run of consecutive slope seeds (module docs, steps 1–2).
pub fn walked_ramps(grid: &Grid, seeds: &[(VoxelKey, Surface)]) -> Vec<RampLine> {
    let mut out = Vec::new();
    let mut run: Vec<[f64; 3]> = Vec::new();
    for (i, &(v, s)) in seeds.iter().enumerate() {
        if s == Surface::Slope {
            run.push(grid.center(v));
        }
        let ends = s != Surface::Slope || i + 1 == seeds.len();
        if ends && !run.is_empty() {
            out.extend(RampLine::fit(std::mem::take(&mut run)));
        }
    }
    out
}

/// Does a voxel that the growth reached from a slope seed lie on one of the
/// walked `ramps` (and so stay slope)?
pub fn on_a_ramp(ramps: &[RampLine], grid: &Grid, v: VoxelKey, p: &WalkableParams) -> bool {
    let c = grid.center(v);
    ramps.iter().any(|r| r.holds(c, grid.size, p.ramp_tolerance))
}

#[cfg(test)]
mod test {
    use super::*;

    /// A walk along y over a 1:8 ramp rising from z = 0 at y = 0 to 0.25 at y = 2, seeds every 7 cm.
    fn ramp(grid: &Grid) -> Vec<(VoxelKey, Surface)> {
        (0..29).map(|n| {
            let y = n as f64 * 0.07;
            (grid.key([0.5, y, y / 8.0]), Surface::Slope)
        }).collect()
    }

    #[test]
    fn the_walked_incline_is_fitted_through_the_voxel_steps() {
        let grid = Grid::new([0.0, -1.0, -0.5], 0.07);
        let lines = walked_ramps(&grid, &ramp(&grid));
        assert_eq!(lines.len(), 1);
        let r = &lines[0];
        assert!((r.gradient() - 0.125).abs() < 0.01, "gradient {}", r.gradient());
        assert!((r.length() - 1.96).abs() < 0.05, "length {}", r.length());
    }

    #[test]
    fn the_ramp_holds_its_own_surface_but_not_the_level_floor_beside_or_beyond_it() {
        let grid = Grid::new([0.0, -1.0, -0.5], 0.07);
        let lines = walked_ramps(&grid, &ramp(&grid));
        let p = WalkableParams::default();
        let on = |x: f64, y: f64, z: f64| on_a_ramp(&lines, &grid, grid.key([x, y, z]), &p);
        // The ramp's surface half a metre beside the walk, all along it between its level ends.
        for n in 6..15 {
            let y = n as f64 * 0.1;
            assert!(on(1.0, y, y / 8.0), "ramp surface at y = {y}");
        }
        // The level floor beside the ramp, from where the ramp is more than a voxel above it.
        for n in 9..20 {
            let y = n as f64 * 0.1;
            assert!(!on(1.5, y, 0.0), "level floor at y = {y}");
        }
        // The level landing beyond its top, at the top's own height.
        assert!(!on(0.5, 2.4, 0.25));
        // Near its foot and its head the ramp is level with the floors: floor.
        assert!(!on(1.5, 0.1, 0.0) && !on(0.5, 0.1, 0.0));
        assert!(!on(0.5, 1.9, 0.24));
    }

    #[test]
    fn separate_runs_are_separate_lines_and_single_seeds_none() {
        let grid = Grid::new([0.0, -1.0, -0.5], 0.07);
        let mut seeds = ramp(&grid);
        seeds.push((grid.key([0.5, 2.5, 0.25]), Surface::Floor));
        seeds.extend(ramp(&grid).into_iter().rev());
        seeds.push((grid.key([3.0, 3.0, 0.0]), Surface::Floor));
        seeds.push((grid.key([3.0, 3.0, 0.0]), Surface::Slope));
        assert_eq!(walked_ramps(&grid, &seeds).len(), 2);
    }
}
