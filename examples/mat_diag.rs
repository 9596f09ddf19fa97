//! Diagnostics of the MAT on the test building: per wall, what the balls look like.
use indoorload::mat::testscene::{ScanParams, test_building};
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
}
