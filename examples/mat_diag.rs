//! Diagnostics of the MAT on `testscene::test_building`: coverage/precision, per
//! wall what the balls and sheets look like, and the sheets that only the area
//! test rejects.
//!
//! ```text
//! cargo run --release --example mat_diag [DENSITY] [PARAMS.toml]   # TOML of MatParams
//! ```
use indoorload_sim::testscene::{ScanParams, test_building};
use indoorload::mat::{MatParams, run};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let density: f64 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(1500.0);
    let mut p = MatParams::default();
    if let Some(s) = args.get(2) { p = toml::from_str(&std::fs::read_to_string(s).unwrap()).unwrap(); }
    let (scene, ids) = test_building();
    let scan = scene.scan(&ScanParams { density, ..ScanParams::default() });
    let out = run(&scan.points, &p).unwrap();
    println!("{:?}", out.timings);
    let grid = indoorload::grid::Grid::new([0.0; 3], 0.07);
    let m = scene.wall_metrics(&scan, &indoorload::mat::wall_voxels(&out, &grid), &grid);
    println!("coverage {:.3} precision {:.3} {m:?}", m.coverage(), m.precision());
    for (name, i, t) in [("w08", ids.w08, 0.08), ("w10", ids.w10, 0.10), ("w20", ids.w20, 0.2), ("w30", ids.w30, 0.3), ("upper", ids.upper, 0.1)] {
        let b = scene.solids[i].aabb;
        let inside: Vec<_> = out.balls.iter().filter(|m| b.contains(m.centre, 0.0)).collect();
        // balls from points on this wall's faces, pointing into it
        let from: Vec<_> = out.balls.iter().filter(|m| {
            let q = out.points[m.point as usize];
            (q[0] - b.min[0]).abs() < 0.04 || (q[0] - b.max[0]).abs() < 0.04
        }).filter(|m| { let q = out.points[m.point as usize]; q[1] > 0.2 && q[1] < 2.3 && q[2] > b.min[2] + 0.3 && q[2] < b.max[2] - 0.3 && m.normal[0].abs() > 0.5 && ((m.normal[0] > 0.0) == ((q[0] - b.min[0]).abs() < 0.04)) }).collect();
        let mut r: Vec<f64> = from.iter().map(|m| m.radius).collect();
        r.sort_by(f64::total_cmp);
        let q = |f: f64| if r.is_empty() { 0.0 } else { r[((r.len() - 1) as f64 * f) as usize] };
        let good = from.iter().filter(|m| (m.radius - t / 2.0).abs() < 0.1 * t / 2.0 && m.theta > 0.8 * std::f64::consts::PI).count();
        let in_sheet = inside.iter().filter(|m| m.sheet.is_some()).count();
        let wall = inside.iter().filter(|m| m.is_wall).count();
        let mut sheets: std::collections::BTreeMap<u32, usize> = Default::default();
        for m in &inside { if let Some(s) = m.sheet { *sheets.entry(s).or_default() += 1; } }
        let mut sv: Vec<_> = sheets.into_iter().collect();
        sv.sort_by_key(|x| std::cmp::Reverse(x.1));
        println!("{name}: from-face balls {} r quantiles 10/25/50/75/90 {:.3} {:.3} {:.3} {:.3} {:.3}; good {}; inside {} in_sheet {} wall {}", from.len(), q(0.1), q(0.25), q(0.5), q(0.75), q(0.9), good, inside.len(), in_sheet, wall);
        for (s, n) in sv.iter().take(4) {
            let sh = &out.sheets[*s as usize];
            println!("   sheet {s}: {n} here, {:?} wall={}", sh.wall_part, sh.is_wall);
        }
    }
    // Sheets that fail only the area test: how big, and are they in walls?
    let f = &p.filter;
    let mut rows = Vec::new();
    for sh in &out.sheets {
        let w = &sh.wall_part;
        let others = w.n_points > 0 && w.median_radius < f.max_median_radius && w.median_radius >= f.min_median_radius
            && w.median_theta > f.min_median_theta && w.std_radius < f.max_std_radius && w.median_nz.abs() < f.max_median_nz;
        if others {
            let balls: Vec<_> = out.balls.iter().filter(|b| b.sheet == Some(sh.id)).collect();
            let inw = balls.iter().filter(|b| scene.in_wall(b.centre, 0.035)).count();
            rows.push((w.area_m2, w.n_points, inw as f64 / balls.len() as f64, sh.is_wall));
        }
    }
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (a, n, fr, is) in rows {
        println!("passes all but area: area {a:.2} m2, {n} balls, {:.0} % in walls, wall={is}", 100.0 * fr);
    }
}
