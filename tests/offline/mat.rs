//! End-to-end tests of the MAT stage on the synthetic test building
//! (`indoorload_sim::testscene::test_building`), σ = 1.5 cm noise.
//!
//! Run with `cargo test --release --test offline mat:: -- --nocapture` to see the
//! measured coverage, precision and radii (the MAT is slow in debug builds).

use indoorload::grid::Grid;
use indoorload_sim::testscene::{ScanParams, ScanSample, Scene, TestSolids, test_building};
use indoorload::mat::{MatOutput, MatParams, run, wall_voxels};
use std::sync::OnceLock;

/// Density of the test scan (points/m² of visible face). A ZEB-REVO walk-through
/// gives thousands; 1500 keeps the test at a few seconds.
const DENSITY: f64 = 1500.0;

struct Fixture {
    scene: Scene,
    ids: TestSolids,
    scan: ScanSample,
    out: MatOutput,
    grid: Grid,
}

fn fixture() -> &'static Fixture {
    static F: OnceLock<Fixture> = OnceLock::new();
    F.get_or_init(|| {
        let (scene, ids) = test_building();
        let scan = scene.scan(&ScanParams { density: DENSITY, sigma: 0.015, ..ScanParams::default() });
        let out = run(&scan.points, &MatParams::default()).expect("MAT runs");
        let t = &out.timings;
        println!(
            "test building: {} points -> {} thinned -> {} balls -> {} sheets, {} wall sheets, {} wall balls; {:.2} s",
            t.input_points,
            t.thinned_points,
            t.balls,
            t.sheets_n,
            t.wall_sheets,
            t.wall_balls,
            t.total()
        );
        Fixture { scene, ids, scan, out, grid: Grid::new([0.0; 3], 0.07) }
    })
}

/// Radii of the wall balls whose centre lies inside solid `i` (grown by `pad`).
fn wall_radii_in(f: &Fixture, i: usize, pad: f64) -> Vec<f64> {
    let b = f.scene.solids[i].aabb;
    let mut r: Vec<f64> = f.out.balls.iter().filter(|m| m.is_wall && b.contains(m.centre, pad)).map(|m| m.radius).collect();
    r.sort_by(f64::total_cmp);
    r
}

#[test]
fn wall_sheet_radius_is_half_the_thickness() {
    let f = fixture();
    for (name, i, t) in [("0.10", f.ids.w10, 0.10), ("0.20", f.ids.w20, 0.20), ("0.30", f.ids.w30, 0.30), ("0.08", f.ids.w08, 0.08)] {
        let r = wall_radii_in(f, i, 0.035);
        assert!(r.len() > 200, "{name} m wall: only {} wall balls", r.len());
        let med = r[r.len() / 2];
        let err = (med - t / 2.0).abs() / (t / 2.0);
        println!("{name} m wall: {} wall balls, median radius {med:.4} m (expected {:.3}, error {:.1} %)", r.len(), t / 2.0, 100.0 * err);
        assert!(err < 0.10, "{name} m wall: median radius {med} vs {}", t / 2.0);
    }
}

#[test]
fn coverage_and_precision_on_the_test_building() {
    let f = fixture();
    let vox = wall_voxels(&f.out, &f.grid);
    let m = f.scene.wall_metrics(&f.scan, &vox, &f.grid);
    println!("{m}");
    assert!(m.both_side_cells > 2000, "{m:?}");
    // Measured 0.79 (see the crate report); the margin absorbs seed changes.
    assert!(m.coverage() > 0.72, "{m:?}");
    assert!(m.precision() > 0.98, "{m:?}");
}

#[test]
fn floor_slab_between_storeys_is_rejected_by_nz() {
    let f = fixture();
    let slab = f.scene.solids[f.ids.mid_slab].aabb;
    let walls: Vec<_> = f
        .scene
        .solids
        .iter()
        .filter(|s| matches!(s.kind, indoorload_sim::testscene::SolidKind::Wall { .. }))
        .map(|s| s.aabb)
        .collect();
    // Balls in the slab, away from every wall: the slab's own medial sheet.
    let in_slab = |c: [f64; 3]| slab.contains(c, 0.0) && !walls.iter().any(|w| w.contains(c, 0.15));
    let slab_balls: Vec<_> = f.out.balls.iter().filter(|b| in_slab(b.centre)).collect();
    // The slab (0.25 m, scanned from below and above) does produce flat
    // medial balls of radius ≈ 0.125 m that grow into sheets ...
    let flat = slab_balls.iter().filter(|b| b.theta > 0.8 * std::f64::consts::PI && (b.radius - 0.125).abs() < 0.02).count();
    assert!(flat > 1000, "only {flat} flat slab balls");
    let sheets: std::collections::BTreeSet<u32> = slab_balls.iter().filter_map(|b| b.sheet).collect();
    let big = sheets.iter().filter(|&&s| f.out.sheets[s as usize].stats.n_points > 500).count();
    assert!(big > 0, "no large slab sheet");
    // ... none of which is a wall sheet.
    for &s in &sheets {
        let sh = &f.out.sheets[s as usize];
        println!("slab sheet {s}: {:?} wall={}", sh.stats, sh.is_wall);
        assert!(!sh.is_wall, "slab sheet {s} kept: {:?}", sh.stats);
    }
    // The core of the slab's sheet (its flat, r ≈ 0.125 m balls) as a sheet of
    // its own passes every test of Table 5.2 but n_z: with the n_z tests off
    // the filter would keep it, with them on it does not.
    let main = slab_balls.iter().filter_map(|b| b.sheet).max_by_key(|&s| f.out.sheets[s as usize].stats.n_points).unwrap();
    let mut core: Vec<_> = slab_balls
        .iter()
        .filter(|b| b.sheet == Some(main) && (b.radius - 0.125).abs() < 0.02)
        .map(|b| indoorload::mat::MedialBall { sheet: Some(0), ..**b })
        .collect();
    let on = MatParams::default().filter;
    let off = indoorload::mat::FilterParams { max_median_nz: 1.0, point_max_nz: 1.0, ..on.clone() };
    let cell = MatParams::default().sheets.area_cell;
    let without_nz = indoorload::mat::filter::classify(&mut core, 1, cell, &off);
    assert!(without_nz[0].is_wall, "{:?}", without_nz[0].stats);
    let with_nz = indoorload::mat::filter::classify(&mut core, 1, cell, &on);
    assert!(!with_nz[0].is_wall && core.iter().all(|b| !b.is_wall), "{:?}", with_nz[0].wall_part);
    let kept = slab_balls.iter().filter(|b| b.is_wall).count();
    println!("slab: {} balls, {flat} flat, {} sheets, {kept} kept as wall", slab_balls.len(), sheets.len());
    assert!(kept * 100 <= slab_balls.len(), "{kept} of {} slab balls kept as wall", slab_balls.len());
}

#[test]
fn wall_scanned_from_one_side_gives_no_wall_sheet() {
    let f = fixture();
    assert_eq!(f.scene.wall_sides_scanned(f.ids.one_sided), (true, false));
    let r = wall_radii_in(f, f.ids.one_sided, 0.035);
    println!("one-sided 0.15 m wall: {} wall balls", r.len());
    // Its neighbour of similar thickness scanned from both sides has hundreds.
    assert!(wall_radii_in(f, f.ids.w10, 0.035).len() > 200);
    assert!(r.len() < 10, "{} wall balls inside the one-sided wall", r.len());
}

#[test]
fn wall_on_a_slab_keeps_only_its_wall_part() {
    let f = fixture();
    let upper = f.scene.solids[f.ids.upper].aabb;
    let slab = f.scene.solids[f.ids.mid_slab].aabb;
    // The 0.10 m wall of storey 2 is found ...
    let r = wall_radii_in(f, f.ids.upper, 0.035);
    assert!(r.len() > 200, "upper wall: {} wall balls", r.len());
    // ... every retained ball of every wall sheet has a near-horizontal normal ...
    let p = MatParams::default();
    assert!(f.out.balls.iter().filter(|b| b.is_wall).all(|b| b.nz().abs() < p.filter.point_max_nz));
    // ... and below the upper wall, inside the slab, nothing is kept although
    // the sheets there have flat, thin balls.
    let under = |c: [f64; 3]| {
        slab.contains(c, 0.0) && c[0] > upper.min[0] - 0.3 && c[0] < upper.max[0] + 0.3 && c[2] < slab.max[2] - 0.05
    };
    let n_under = f.out.balls.iter().filter(|b| under(b.centre) && b.sheet.is_some()).count();
    let kept_under = f.out.balls.iter().filter(|b| under(b.centre) && b.is_wall).count();
    println!("under the upper wall: {n_under} sheet balls, {kept_under} kept");
    assert!(n_under > 50);
    assert!(kept_under * 50 <= n_under, "{kept_under} of {n_under} kept");
    // Mixed sheets (wall part plus floor part) report both statistics.
    let mixed: Vec<_> = f.out.sheets.iter().filter(|s| s.is_wall && s.wall_part.n_points < s.stats.n_points).collect();
    let floor_balls: usize = mixed.iter().map(|s| s.stats.n_points - s.wall_part.n_points).sum();
    println!("{} wall sheets contain {} balls with |n_z| >= {} that were dropped", mixed.len(), floor_balls, p.filter.point_max_nz);
}

#[test]
fn output_is_consistent() {
    let f = fixture();
    let o = &f.out;
    assert_eq!(o.timings.balls, o.balls.len());
    assert_eq!(o.timings.sheets_n, o.sheets.len());
    for (i, s) in o.sheets.iter().enumerate() {
        assert_eq!(s.id as usize, i);
        let n = o.balls.iter().filter(|b| b.sheet == Some(s.id)).count();
        assert_eq!(n, s.stats.n_points);
        assert!(s.stats.n_points >= MatParams::default().sheets.min_points);
        assert!(s.stats.area_m2 > 0.0);
    }
    for b in &o.balls {
        assert!(b.radius > 0.0 && b.radius <= MatParams::default().shrink.initial_radius);
        assert!((0.0..=std::f64::consts::PI).contains(&b.theta));
        assert!(!b.is_wall || b.sheet.is_some_and(|s| o.sheets[s as usize].is_wall));
    }
    let st = o.timings.stages();
    assert_eq!(st.map(|(key, _)| key), ["normals", "mat", "sheets"]);
    assert_eq!(st[2].1.output, o.sheets.iter().filter(|s| s.is_wall).count() as u64);
}
