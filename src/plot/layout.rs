//! World → canvas transform (north-up, equal aspect) and the scale bar length.

use super::{PlotError, PlotOptions, PlotScene};

/// Width of the legend panel, px.
pub(crate) const LEGEND_W: f64 = 200.0;
/// Height of the title band, px.
pub(crate) const TITLE_H: f64 = 30.0;
/// Height of the band below the map for the scale bar, px.
pub(crate) const BOTTOM_H: f64 = 34.0;

/// Where the map sits on the canvas and how world metres map to pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layout {
    /// Pixels per metre (the same along x and y).
    pub px_per_m: f64,
    /// World x and y of the lower-left corner of the drawn extent.
    pub world_min: [f64; 2],
    /// World x and y of the upper-right corner of the drawn extent.
    pub world_max: [f64; 2],
    /// Canvas position of `world_min`'s x and `world_max`'s y (top-left of the map).
    pub origin_px: [f64; 2],
    /// The map area on the canvas: x0, y0, x1, y1.
    pub map_px: [f64; 4],
    /// Length of the scale bar in metres (1, 2 or 5 × 10^k).
    pub scale_bar_m: f64,
}

impl Layout {
    /// Fit everything in `scene` into the canvas of `opts`.
    ///
    /// # Errors
    /// Empty scene, non-finite coordinates, bad voxel size, canvas too small.
    pub fn new(scene: &PlotScene, opts: &PlotOptions) -> Result<Self, PlotError> {
        let (lo, hi) = extent(scene)?;
        let legend = if opts.legend { LEGEND_W } else { 0.0 };
        let title = if scene.title.is_empty() { 0.0 } else { TITLE_H };
        let m = opts.margin_px.max(0.0);
        let map = [m, m + title, opts.width as f64 - m - legend, opts.height as f64 - m - BOTTOM_H];
        let (aw, ah) = (map[2] - map[0], map[3] - map[1]);
        if aw < 20.0 || ah < 20.0 {
            return Err(PlotError::CanvasTooSmall { width: opts.width, height: opts.height });
        }
        let (ww, wh) = (hi[0] - lo[0], hi[1] - lo[1]);
        let px_per_m = (aw / ww).min(ah / wh);
        // centre the extent in the map area
        let origin_px = [map[0] + (aw - ww * px_per_m) / 2.0, map[1] + (ah - wh * px_per_m) / 2.0];
        let scale_bar_m = nice_length(aw * 0.25 / px_per_m);
        Ok(Self { px_per_m, world_min: lo, world_max: hi, origin_px, map_px: map, scale_bar_m })
    }

    /// Canvas position of world point `p` (y grows downwards on the canvas: north up).
    pub fn to_px(&self, p: [f64; 2]) -> [f64; 2] {
        [
            self.origin_px[0] + (p[0] - self.world_min[0]) * self.px_per_m,
            self.origin_px[1] + (self.world_max[1] - p[1]) * self.px_per_m,
        ]
    }
}

/// The largest 1, 2 or 5 × 10^k that is at most `max` (for `max` > 0).
///
/// ```
/// use indoorload::plot::nice_length;
/// assert_eq!(nice_length(7.3), 5.0);
/// assert_eq!(nice_length(2.0), 2.0);
/// assert_eq!(nice_length(0.34), 0.2);
/// assert_eq!(nice_length(130.0), 100.0);
/// ```
pub fn nice_length(max: f64) -> f64 {
    if !(max > 0.0 && max.is_finite()) {
        return 1.0;
    }
    let p = 10f64.powf(max.log10().floor());
    // p * 10 may be representable as slightly above max; guard with a small tolerance
    let tol = 1e-9 * max;
    for k in [10.0, 5.0, 2.0, 1.0] {
        let v = round_sig(k * p);
        if v <= max + tol {
            return v;
        }
    }
    round_sig(p / 2.0)
}

/// `v` rounded to 12 significant digits (removes 0.30000000000000004-style noise).
fn round_sig(v: f64) -> f64 {
    format!("{v:.11e}").parse().unwrap_or(v)
}

fn check(what: &'static str, index: i64, vals: &[f64]) -> Result<(), PlotError> {
    match vals.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(PlotError::NonFinite { what, index, value }),
        None => Ok(()),
    }
}

/// World bounding box of everything drawn, padded to at least 1 m × 1 m.
fn extent(scene: &PlotScene) -> Result<([f64; 2], [f64; 2]), PlotError> {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    let mut add = |p: [f64; 2], r: f64| {
        for i in 0..2 {
            lo[i] = lo[i].min(p[i] - r);
            hi[i] = hi[i].max(p[i] + r);
        }
    };
    let has_voxels = !scene.walkable.is_empty() || !scene.wall_voxels.is_empty();
    if has_voxels && !(scene.voxel_size > 0.0 && scene.voxel_size.is_finite())
    {
        return Err(PlotError::BadVoxelSize(scene.voxel_size));
    }
    let h = scene.voxel_size / 2.0;
    for (k, (p, _)) in scene.walkable.iter().enumerate() {
        check("walkable voxel", k as i64, p)?;
        add(*p, h);
    }
    for (k, p) in scene.wall_voxels.iter().enumerate() {
        check("wall voxel", k as i64, p)?;
        add(*p, h);
    }
    for s in &scene.spaces {
        for poly in &s.polygons {
            for ring in std::iter::once(&poly.exterior).chain(&poly.holes) {
                for p in ring {
                    check("space", s.id, p)?;
                    add(*p, 0.0);
                }
            }
        }
    }
    for d in &scene.doors {
        check("door", d.id, &d.center)?;
        add([d.center[0], d.center[1]], d.width_m.filter(|w| w.is_finite()).unwrap_or(0.0) / 2.0);
    }
    for n in &scene.nodes {
        check("node", n.id, &n.pos)?;
        add([n.pos[0], n.pos[1]], 0.0);
    }
    for e in &scene.edges {
        for p in &e.line {
            check("edge", e.id, p)?;
            add([p[0], p[1]], 0.0);
        }
    }
    // nothing added: lo is still +inf
    if lo[0] > hi[0] {
        return Err(PlotError::EmptyScene);
    }
    for i in 0..2 {
        let w = hi[i] - lo[i];
        if w < 1.0 {
            lo[i] -= (1.0 - w) / 2.0;
            hi[i] += (1.0 - w) / 2.0;
        }
    }
    Ok((lo, hi))
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn nice_lengths_are_one_two_five() {
        for (max, want) in [(1.0, 1.0), (1.99, 1.0), (4.99, 2.0), (9.99, 5.0), (10.0, 10.0), (0.07, 0.05), (0.3, 0.2), (2500.0, 2000.0)] {
            assert_eq!(nice_length(max), want, "max {max}");
        }
    }

    #[test]
    fn layout_is_equal_aspect_north_up_and_centred() {
        let scene = PlotScene {
            nodes: vec![
                crate::model::Node {
                    id: 1,
                    graph: crate::model::GraphKind::Navigation,
                    kind: crate::model::NodeKind::Space,
                    space_id: None,
                    door_id: None,
                    pos: [100.0, 200.0, 0.0],
                },
                crate::model::Node {
                    id: 2,
                    graph: crate::model::GraphKind::Navigation,
                    kind: crate::model::NodeKind::Space,
                    space_id: None,
                    door_id: None,
                    pos: [110.0, 205.0, 0.0],
                },
            ],
            ..Default::default()
        };
        let opts = PlotOptions { width: 1000, height: 600, margin_px: 10.0, legend: false, ..Default::default() };
        let l = Layout::new(&scene, &opts).unwrap();
        // map area 980 x 546: width-limited, 98 px/m
        assert!((l.px_per_m - 98.0).abs() < 1e-9);
        let a = l.to_px([100.0, 200.0]);
        let b = l.to_px([110.0, 205.0]);
        assert!((b[0] - a[0] - 980.0).abs() < 1e-9);
        assert!((a[1] - b[1] - 490.0).abs() < 1e-9, "north is up");
        assert_eq!(l.scale_bar_m, 2.0); // 980 * 0.25 / 98 = 2.5 -> 2
        let empty = PlotScene::default();
        assert!(matches!(Layout::new(&empty, &opts), Err(PlotError::EmptyScene)));
    }
}
