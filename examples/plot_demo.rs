//! Render the built-in sample storey (two rooms, a corridor, a stair, four
//! doors, both graphs) to `target/plot_demo.png` and `target/plot_demo.svg`,
//! and print the render times.
//!
//! `cargo run --example plot_demo [VOXEL_SIZE [KEEP]]`: VOXEL_SIZE in metres,
//! default 0.04 (about 58 000 voxels); KEEP in (0, 1] keeps that fraction of
//! the voxels at pseudo-random (default 1), so that runs of voxels break up
//! as in a real scan and the renderer draws many more rectangles.

use std::time::Instant;

use indoorload::plot::{PlotFormat, PlotOptions, render, sample_scene};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let voxel: f64 = std::env::args().nth(1).map_or(Ok(0.04), |a| a.parse())?;
    let keep: f64 = std::env::args().nth(2).map_or(Ok(1.0), |a| a.parse())?;
    let mut scene = sample_scene(voxel);
    if keep < 1.0 {
        // xorshift: the same subset on every run
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut coin = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 <= keep
        };
        scene.walkable.retain(|_| coin());
        scene.wall_voxels.retain(|_| coin());
    }
    let opts = PlotOptions::default();
    println!(
        "scene: {} walkable + {} wall voxels ({} total) of {voxel} m, {} spaces, {} doors, {} nodes, {} edges",
        scene.walkable.len(),
        scene.wall_voxels.len(),
        scene.walkable.len() + scene.wall_voxels.len(),
        scene.spaces.len(),
        scene.doors.len(),
        scene.nodes.len(),
        scene.edges.len()
    );
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target");
    std::fs::create_dir_all(&dir)?;
    for (format, name) in [(PlotFormat::Png, "plot_demo.png"), (PlotFormat::Svg, "plot_demo.svg")] {
        let t = Instant::now();
        let bytes = render(&scene, &opts, format)?;
        let s = t.elapsed().as_secs_f64();
        let path = dir.join(name);
        std::fs::write(&path, &bytes)?;
        println!("{:?}: {}x{} in {:.1} ms, {} kB -> {}", format, opts.width, opts.height, s * 1e3, bytes.len() / 1000, path.display());
    }
    Ok(())
}
