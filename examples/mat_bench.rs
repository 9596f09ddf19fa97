//! Throughput of the MAT stage on a synthetic two-storey office.
//!
//! ```text
//! cargo run --release --example mat_bench [DENSITY_PTS_PER_M2] [THIN_TO_M]
//! ```
//! Defaults: 1500 points/m² (≈ 1.6 M raw points, the size of the demo scan),
//! thinning 0.05 m. Prints points/s per step, counts, and the coverage and
//! precision of the wall-sheet voxels (7 cm grid) against the known walls.

use indoorload::grid::Grid;
use indoorload_sim::testscene::{OfficeLayout, ScanParams, office};
use indoorload::mat::{MatParams, run, wall_voxels};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let density: f64 = args.get(1).map_or(1500.0, |s| s.parse().expect("density (points/m²)"));
    let thin_to: f64 = args.get(2).map_or(0.05, |s| s.parse().expect("thin_to (m)"));
    let scene = office(&OfficeLayout::default());
    let clock = Instant::now();
    let scan = scene.scan(&ScanParams { density, ..ScanParams::default() });
    println!(
        "office: {} storeys, {} raw points (σ = 1.5 cm, {density} pts/m²), simulated in {:.1} s, {} rayon threads",
        OfficeLayout::default().storeys,
        scan.points.len(),
        clock.elapsed().as_secs_f64(),
        rayon::current_num_threads()
    );
    let params = MatParams { thin_to, ..MatParams::default() };
    let clock = Instant::now();
    let out = run(&scan.points, &params).expect("MAT runs");
    let wall = clock.elapsed().as_secs_f64();
    let t = &out.timings;
    let rate = |n: usize, s: f64| if s > 0.0 { n as f64 / s } else { f64::INFINITY };
    println!("{:<10} {:>10} {:>10} {:>9} {:>14}", "step", "in", "out", "seconds", "in points/s");
    for (name, n_in, n_out, s) in [
        ("thin", t.input_points, t.thinned_points, t.thin),
        ("normals", t.thinned_points, t.thinned_points, t.normals),
        ("shrink", t.thinned_points, t.balls, t.shrink),
        ("sheets", t.balls, t.sheets_n, t.sheets),
        ("filter", t.balls, t.wall_balls, t.filter),
    ] {
        println!("{name:<10} {n_in:>10} {n_out:>10} {s:>9.2} {:>14.0}", rate(n_in, s));
    }
    println!(
        "{:<10} {:>10} {:>10} {:>9.2} {:>14.0}   ({} wall sheets of {})",
        "run",
        t.input_points,
        t.wall_balls,
        wall,
        rate(t.input_points, wall),
        t.wall_sheets,
        t.sheets_n
    );
    for (key, s) in t.stages() {
        println!("stage {:<8} {:>6.2} s  {} -> {}", key, s.seconds, s.input, s.output);
    }
    let grid = Grid::new([0.0; 3], 0.07);
    let vox = wall_voxels(&out, &grid);
    let m = scene.wall_metrics(&scan, &vox, &grid);
    println!("wall-sheet voxels: {m}");
}
