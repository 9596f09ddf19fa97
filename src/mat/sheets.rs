//! Medial sheets: region growing over medial balls, and per-sheet statistics.
//!
//! # Algorithm
//! Peters (2018, skel3d) grows sheets from seed balls over their `k` nearest
//! ball centres, adding a neighbour when its separation angle θ differs by
//! less than 10° and its bisector (the mean of the unit spokes c→p and c→q)
//! by less than 10°, with a second pass that joins balls with θ > 175° on Δθ
//! alone; sheets with fewer than 10 balls are noise.
//!
//! For a ball squeezed between the two faces of a wall θ ≈ π and the bisector
//! is the sum of two nearly opposite unit vectors: its direction is noise, so
//! under the bisector test wall sheets shatter into fragments, and with noisy
//! hand-held scans θ of wall balls is 160–180°, not above 175°. The stable
//! descriptor of such a ball is its *chord* q − p, which is the wall's normal.
//! Hence the similarity used here, for balls `a`, `b` among each other's
//! neighbours (within `max_distance`):
//!
//! - if both θ ≥ `flat_theta_deg` (*flat* balls): |θa − θb| <
//!   `flat_theta_diff_deg`, the unsigned angle between the chords is below
//!   `max_axis_diff_deg`, and the radii differ by less than
//!   `max_radius_diff` × the larger one (a wall has one thickness: this keeps a
//!   wall sheet from leaking into the sheets of corners and rooms, whose
//!   radii grow quickly);
//! - otherwise |θa − θb| < `max_theta_diff_deg` and the angle between the
//!   bisectors is below `max_bisector_diff_deg` (Peters' test).
//!
//! With σ = 1.5 cm noise the θ of balls in 8–10 cm walls scatters by ±10°
//! (160–175°): under Peters' 10° the sheets of thin walls fell apart into
//! patches of < 0.3 m² (measured on `testscene::test_building`); 20° with
//! the radius test keeps them whole without merging walls into rooms.
//!
//! Sheets are the connected components of this similarity graph (union–find;
//! independent of seed order, unlike a breadth-first growth from random
//! seeds, which it otherwise equals when the similarity is symmetric).
//! Components with fewer than `min_points` balls get no sheet.
//!
//! # Statistics
//! [`sheet_stats`] gives the count, median and standard deviation of the
//! radius, median θ, median |n_z| and an area estimate: the ball centres are
//! projected onto the sheet's PCA plane and the occupied squares of edge
//! `area_cell` are counted. Unlike a ball count this does not depend on the
//! scan density (thesis §5.2.2, §7.2, §7.4).

use super::KdTree3;
use super::normals::fit_plane;
use super::shrink::{MedialBall, angle};
use crate::geom::{UnionFind, dist3d, median};
use crate::params::{ParamError, check_count, check_range};
use kiddo::SquaredEuclidean;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::num::NonZeroUsize;

/// Parameters of sheet growing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SheetParams {
    /// Neighbouring ball centres examined per ball (skel3d: 10).
    pub k: usize,
    /// Neighbours farther than this are not linked (m): keeps sheets from
    /// jumping gaps. 0.15 m ≈ 3 thinning cells.
    pub max_distance: f64,
    /// Largest |Δθ| between linked balls (degrees; skel3d: 10).
    pub max_theta_diff_deg: f64,
    /// Largest angle between bisectors of linked balls (degrees; skel3d: 10).
    pub max_bisector_diff_deg: f64,
    /// Balls with θ at or above this are compared by chord instead of
    /// bisector (degrees). At 150° the bisector still has length
    /// |ûp + ûq| = 2cos(75°) ≈ 0.5; above it the chord is the steadier axis.
    /// (Table 5.2 calls a sheet a wall from a median θ of 0.8π = 144°.)
    pub flat_theta_deg: f64,
    /// Largest unsigned angle between chords of linked flat balls (degrees).
    /// 25°: neighbouring wall balls' chords differ by the normal noise plus
    /// the lateral offset of q (≈ 10–20° in 0.08–0.1 m walls at 5 cm thinning).
    pub max_axis_diff_deg: f64,
    /// Largest |Δθ| between linked flat balls (degrees); see the module docs.
    pub flat_theta_diff_deg: f64,
    /// Largest relative radius difference |ra − rb| / max(ra, rb) of linked
    /// flat balls. 0.25: the radii in an 8 cm wall scatter by ±15 % with
    /// σ = 1.5 cm noise.
    pub max_radius_diff: f64,
    /// Components with fewer balls get no sheet (skel3d: 10).
    pub min_points: usize,
    /// Cell edge of the area estimate (m). 0.1 m: larger than the spacing of
    /// ball centres at 5 cm thinning, so a continuous sheet fills its cells.
    pub area_cell: f64,
}

impl Default for SheetParams {
    fn default() -> Self {
        Self {
            k: 10,
            max_distance: 0.15,
            max_theta_diff_deg: 10.0,
            max_bisector_diff_deg: 10.0,
            flat_theta_deg: 150.0,
            max_axis_diff_deg: 25.0,
            flat_theta_diff_deg: 20.0,
            max_radius_diff: 0.25,
            min_points: 10,
            area_cell: 0.1,
        }
    }
}

impl SheetParams {
    /// Check the values.
    pub fn validate(&self) -> Result<(), ParamError> {
        if !(2..=256).contains(&self.k) {
            return Err(ParamError::new("mat.sheets.k", self.k, "must be in 2..=256"));
        }
        check_range("mat.sheets.max_distance", self.max_distance, 0.0, 10.0)?;
        check_range("mat.sheets.max_theta_diff_deg", self.max_theta_diff_deg, 0.0, 180.0)?;
        check_range("mat.sheets.max_bisector_diff_deg", self.max_bisector_diff_deg, 0.0, 180.0)?;
        check_range("mat.sheets.flat_theta_deg", self.flat_theta_deg, 0.0, 180.0)?;
        check_range("mat.sheets.max_axis_diff_deg", self.max_axis_diff_deg, 0.0, 90.0)?;
        check_range("mat.sheets.flat_theta_diff_deg", self.flat_theta_diff_deg, 0.0, 180.0)?;
        check_range("mat.sheets.max_radius_diff", self.max_radius_diff, 0.0, 1.0)?;
        check_count("mat.sheets.min_points", self.min_points, 1, 1_000_000)?;
        check_range("mat.sheets.area_cell", self.area_cell, 0.0, 10.0)
    }
}

/// Summary of a set of balls (a sheet, or its wall part).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SheetStats {
    /// Number of balls.
    pub n_points: usize,
    /// Median radius (m).
    pub median_radius: f64,
    /// Standard deviation of the radius (m).
    pub std_radius: f64,
    /// Median separation angle (rad).
    pub median_theta: f64,
    /// Median |n_z| of the generating points' normals.
    pub median_nz: f64,
    /// Area estimate (m²), see the module docs.
    pub area_m2: f64,
}

/// A medial sheet.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Sheet {
    /// Sheet id (index into `MatOutput::sheets`).
    pub id: u32,
    /// Statistics of all its balls.
    pub stats: SheetStats,
    /// Statistics of its balls that pass the per-point n_z test (its wall
    /// part), on which the wall decision is made (see [`super::filter`]).
    pub wall_part: SheetStats,
    /// Whether it is a wall sheet.
    pub is_wall: bool,
}

/// Geometry of a ball needed for the similarity test.
struct Descriptor {
    theta: f64,
    radius: f64,
    chord: [f64; 3],
    bisector: [f64; 3],
}

fn descriptor(b: &MedialBall, points: &[[f64; 3]]) -> Descriptor {
    let p = points[b.point as usize];
    let q = points[b.touching as usize];
    let c = b.centre;
    let chord = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
    let (r1, r2) = (dist3d(p, c).max(1e-12), dist3d(q, c).max(1e-12));
    let bisector = [0, 1, 2].map(|a| (p[a] - c[a]) / r1 + (q[a] - c[a]) / r2);
    Descriptor { theta: b.theta, radius: b.radius, chord, bisector }
}

/// The similarity test of the module docs (angles in radians).
fn similar(a: &Descriptor, b: &Descriptor, t: &Thresholds) -> bool {
    let dtheta = (a.theta - b.theta).abs();
    if a.theta >= t.flat && b.theta >= t.flat {
        if dtheta >= t.flat_theta || (a.radius - b.radius).abs() >= t.radius * a.radius.max(b.radius) {
            return false;
        }
        let g = angle(&a.chord, &b.chord);
        g.min(std::f64::consts::PI - g) < t.axis
    } else {
        dtheta < t.theta && angle(&a.bisector, &b.bisector) < t.bisector
    }
}

struct Thresholds {
    theta: f64,
    flat_theta: f64,
    radius: f64,
    flat: f64,
    axis: f64,
    bisector: f64,
}

/// Balls linked per batch of the similarity graph (bounds the edge buffer).
const BATCH: usize = 1 << 20;

/// Grow sheets: set `ball.sheet` for every ball in a component of at least
/// `min_points` balls (ids dense from 0, in order of each component's first
/// ball) and return the number of sheets.
///
/// # Parameters
/// - `balls`: medial balls; their `point`/`touching` index `points`.
/// - `points`: the surface points the balls were shrunk on.
pub fn grow(balls: &mut [MedialBall], points: &[[f64; 3]], params: &SheetParams) -> usize {
    let n = balls.len();
    for b in balls.iter_mut() {
        b.sheet = None;
    }
    if n == 0 {
        return 0;
    }
    let centres: Vec<[f64; 3]> = balls.iter().map(|b| b.centre).collect();
    let desc: Vec<Descriptor> = balls.par_iter().map(|b| descriptor(b, points)).collect();
    let tree = KdTree3::new_from_slice(&centres).expect("k-d tree construction");
    let t = Thresholds {
        theta: params.max_theta_diff_deg.to_radians(),
        flat_theta: params.flat_theta_diff_deg.to_radians(),
        radius: params.max_radius_diff,
        flat: params.flat_theta_deg.to_radians(),
        axis: params.max_axis_diff_deg.to_radians(),
        bisector: params.max_bisector_diff_deg.to_radians(),
    };
    let k = NonZeroUsize::new((params.k + 1).min(n)).expect("k >= 1");
    let max_d2 = params.max_distance * params.max_distance;
    let mut dsu = UnionFind::new(n);
    for start in (0..n).step_by(BATCH) {
        // Interrupted: stop between batches (mat::run reports it).
        if crate::interrupt::cancelled() {
            break;
        }
        let end = (start + BATCH).min(n);
        let edges: Vec<(u32, u32)> = (start..end)
            .into_par_iter()
            .with_min_len(512)
            .flat_map_iter(|i| {
                if crate::interrupt::cancelled() {
                    return Vec::new();
                }
                let nb = tree.query(&centres[i]).nearest_n::<SquaredEuclidean<f64>>(k).within(max_d2).execute();
                let d = &desc[i];
                nb.into_iter()
                    .filter(|r| r.item as usize != i && similar(d, &desc[r.item as usize], &t))
                    .map(|r| (i as u32, r.item))
                    .collect::<Vec<_>>()
            })
            .collect();
        for (a, b) in edges {
            dsu.union(a as usize, b as usize);
        }
    }
    // Dense ids for components large enough.
    let mut id_of_root: Vec<u32> = vec![u32::MAX; n];
    let mut next = 0u32;
    for i in 0..n {
        let r = dsu.find(i);
        if dsu.size(r) >= params.min_points {
            if id_of_root[r] == u32::MAX {
                id_of_root[r] = next;
                next += 1;
            }
            balls[i].sheet = Some(id_of_root[r]);
        }
    }
    next as usize
}

/// Statistics of the balls `members` (indices into `balls`); see the module docs.
pub fn sheet_stats(balls: &[MedialBall], members: &[u32], area_cell: f64) -> SheetStats {
    let n = members.len();
    if n == 0 {
        return SheetStats::default();
    }
    let mut r: Vec<f64> = members.iter().map(|&i| balls[i as usize].radius).collect();
    let mean = r.iter().sum::<f64>() / n as f64;
    let var = r.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
    let mut th: Vec<f64> = members.iter().map(|&i| balls[i as usize].theta).collect();
    let mut nz: Vec<f64> = members.iter().map(|&i| balls[i as usize].nz().abs()).collect();
    SheetStats {
        n_points: n,
        median_radius: median(&mut r).unwrap_or(0.0),
        std_radius: var.sqrt(),
        median_theta: median(&mut th).unwrap_or(0.0),
        median_nz: median(&mut nz).unwrap_or(0.0),
        area_m2: area(balls, members, area_cell),
    }
}

/// The in-plane axes of a sheet's footprint are crossed from its normal and
/// the x axis, or the y axis when the normal is within this |n_x| of x (the
/// cross product would be too short to normalise well).
const HELPER_AXIS_MAX_NX: f64 = 0.9;

/// Area of the ball centres' footprint on their PCA plane (see the module docs).
fn area(balls: &[MedialBall], members: &[u32], cell: f64) -> f64 {
    let c: Vec<[f64; 3]> = members.iter().map(|&i| balls[i as usize].centre).collect();
    let Some(fit) = fit_plane(&c) else { return 0.0 };
    let n = nalgebra::Vector3::from(fit.normal);
    let helper = if n.x.abs() < HELPER_AXIS_MAX_NX { nalgebra::Vector3::x() } else { nalgebra::Vector3::y() };
    let u = n.cross(&helper).normalize();
    let v = n.cross(&u);
    let mut cells: Vec<(i64, i64)> = c
        .iter()
        .map(|p| {
            let d = nalgebra::Vector3::new(p[0] - fit.centroid[0], p[1] - fit.centroid[1], p[2] - fit.centroid[2]);
            ((d.dot(&u) / cell).floor() as i64, (d.dot(&v) / cell).floor() as i64)
        })
        .collect();
    cells.sort_unstable();
    cells.dedup();
    cells.len() as f64 * cell * cell
}

/// Ball indices of every sheet: `members[s]` lists the balls of sheet `s`.
pub fn members(balls: &[MedialBall], n_sheets: usize) -> Vec<Vec<u32>> {
    let mut m = vec![Vec::new(); n_sheets];
    for (i, b) in balls.iter().enumerate() {
        if let Some(s) = b.sheet {
            m[s as usize].push(i as u32);
        }
    }
    m
}

#[cfg(test)]
mod test {
    use super::*;
    use std::f64::consts::PI;

    /// A flat ball with centre `c`, chord along `axis`, radius `r`.
    /// `perp` (unit, ⟂ axis) is the bisector direction.
    fn flat_ball(
        points: &mut Vec<[f64; 3]>,
        c: [f64; 3],
        axis: [f64; 3],
        perp: [f64; 3],
        r: f64,
        theta: f64,
    ) -> MedialBall {
        let half = theta / 2.0;
        // p and q at ±half from the bisector, in the plane of axis and perp.
        let p = [0, 1, 2].map(|a| c[a] - r * half.sin() * axis[a] + r * half.cos() * perp[a]);
        let q = [0, 1, 2].map(|a| c[a] + r * half.sin() * axis[a] + r * half.cos() * perp[a]);
        points.push(p);
        points.push(q);
        let n = [0, 1, 2].map(|a| ((c[a] - p[a]) / r) as f32);
        MedialBall {
            centre: c,
            radius: r,
            point: points.len() as u32 - 2,
            touching: points.len() as u32 - 1,
            theta,
            normal: n,
            sheet: None,
            is_wall: false,
        }
    }

    #[test]
    fn wall_and_slab_grids_become_two_sheets_despite_bisector_noise() {
        let mut pts = Vec::new();
        let mut balls = Vec::new();
        // Wall mid-plane x = 0: y, z in [0, 1] at 4 cm, θ alternating 172°/178°,
        // chords along x, bisectors flipping between +z, -z, +y and -y (as the
        // noise makes them do): Peters' bisector test alone would shatter it.
        let perps = [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [0.0, -1.0, 0.0]];
        for i in 0..25 {
            for j in 0..25 {
                let th = if (i + j) % 2 == 0 { 172.0f64 } else { 178.0 }.to_radians();
                let c = [0.0, i as f64 * 0.04, j as f64 * 0.04];
                balls.push(flat_ball(&mut pts, c, [1.0, 0.0, 0.0], perps[(i * 3 + j) % 4], 0.05, th));
            }
        }
        // Slab mid-plane z = 3: chords along z.
        for i in 0..25 {
            for j in 0..25 {
                let c = [i as f64 * 0.04, j as f64 * 0.04, 3.0];
                balls.push(flat_ball(&mut pts, c, [0.0, 0.0, 1.0], [1.0, 0.0, 0.0], 0.12, PI));
            }
        }
        // A few isolated balls: too small to be a sheet.
        for i in 0..3 {
            let c = [5.0 + i as f64, 5.0, 5.0];
            balls.push(flat_ball(&mut pts, c, [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], 0.05, PI));
        }
        let n = grow(&mut balls, &pts, &SheetParams::default());
        assert_eq!(n, 2);
        assert!(balls[..625].iter().all(|b| b.sheet == Some(0)));
        assert!(balls[625..1250].iter().all(|b| b.sheet == Some(1)));
        assert!(balls[1250..].iter().all(|b| b.sheet.is_none()));
        let m = members(&balls, n);
        let s = sheet_stats(&balls, &m[0], 0.1);
        assert!((s.median_radius - 0.05).abs() < 1e-12);
        assert!(s.std_radius < 1e-12);
        // |n_z| = cos(θ/2) for the balls whose bisector is vertical: ≤ 0.07 at θ = 172°.
        assert!(s.median_nz < 0.1, "{s:?}");
        // 0.96 m x 0.96 m of centres: 10 x 10 cells of 0.1 m (give or take one row).
        assert!((0.9..=1.21).contains(&s.area_m2), "area {}", s.area_m2);
        let s1 = sheet_stats(&balls, &m[1], 0.1);
        assert!((s1.median_nz - 1.0).abs() < 1e-6);
    }

    #[test]
    fn bisector_test_separates_perpendicular_corner_sheets() {
        // Two rows of θ = 90° balls side by side whose bisectors differ by 90°.
        let mut pts = Vec::new();
        let mut balls = Vec::new();
        for i in 0..30 {
            let x = i as f64 * 0.03;
            balls.push(flat_ball(&mut pts, [x, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], 0.1, PI / 2.0));
            balls.push(flat_ball(&mut pts, [x, 0.0, 0.05], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0], 0.1, PI / 2.0));
        }
        let n = grow(&mut balls, &pts, &SheetParams::default());
        assert_eq!(n, 2);
        assert_ne!(balls[0].sheet, balls[1].sheet);
    }
}
