//! Ingest benchmark (issue "Foundation"): points/s for read-only, read+voxelise
//! and the whole ingest (read, voxelise, binary COPY on two connections,
//! indexes, publish) of a generated LAS and LAZ file, plus peak RSS of each.
//!
//! ```sh
//! cargo run --release --example ingest_bench -- [POINTS]   # default 5000000
//! ```
//! Uses `DATABASE_URL` (default `postgres://postgres@127.0.0.1:5432/indoorload_bench`).
//! Each phase runs in a fresh child process so that its peak RSS is its own.

use indoorload::config::Config;
use indoorload::grid::Grid;
use indoorload::ingest::las::{Batch, CloudReader};
use indoorload::ingest::{self, IngestRequest};
use indoorload::voxel::VoxelAccumulator;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A synthetic building-like cloud: points on the six faces of 8 × 6 × 3 m
/// rooms in a row, with 1 cm jitter, times at 43.2 kHz.
fn generate(path: &Path, n: u64, compressed: bool) {
    let mut b = las::Builder::from((1, 4));
    b.point_format = las::point::Format::new(6).unwrap();
    b.point_format.is_compressed = compressed;
    b.transforms = las::Vector {
        x: las::Transform { scale: 0.001, offset: 85000.0 },
        y: las::Transform { scale: 0.001, offset: 446000.0 },
        z: las::Transform { scale: 0.001, offset: 0.0 },
    };
    let mut w = las::Writer::from_path(path, b.into_header().unwrap()).unwrap();
    let mut s: u64 = 0x9e3779b97f4a7c15;
    let mut rnd = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    for i in 0..n {
        let room = (i * 40 / n) as f64;
        let (u, v, j) = (rnd(), rnd(), rnd() * 0.01);
        let face = (rnd() * 6.0) as u32;
        let (x, y, z) = match face {
            0 => (u * 8.0, v * 6.0, j),
            1 => (u * 8.0, v * 6.0, 3.0 - j),
            2 => (u * 8.0, j, v * 3.0),
            3 => (u * 8.0, 6.0 - j, v * 3.0),
            4 => (j, u * 6.0, v * 3.0),
            _ => (8.0 - j, u * 6.0, v * 3.0),
        };
        let p = las::Point { x: 85000.0 + room * 8.2 + x, y: 446000.0 + y, z, gps_time: Some(1.0e6 + i as f64 / 43200.0), ..Default::default() };
        w.write_point(p).unwrap();
    }
    w.close().unwrap();
}

fn vm_hwm() -> u64 {
    indoorload::pipeline::peak_rss_bytes()
}

fn phase(which: &str, file: &Path) {
    let t0 = Instant::now();
    let mut n = 0u64;
    let mut voxels = 0usize;
    match which {
        "read" | "voxelise" => {
            let mut r = CloudReader::open(file).unwrap();
            let info = r.info().clone();
            let mut acc = VoxelAccumulator::new(Grid::snapped(info.min, 0.07));
            let mut b = Batch::default();
            while r.next_batch(1 << 18, &mut b).unwrap() {
                if which == "voxelise" {
                    let t = b.gps_time.as_deref().unwrap();
                    for i in 0..b.len() {
                        acc.add([b.x[i], b.y[i], b.z[i]], t[i]);
                    }
                }
                n += b.len() as u64;
            }
            voxels = acc.finish(2).len();
        }
        "ingest" => {
            let url = std::env::var("DATABASE_URL").unwrap_or_else(|_| "postgres://postgres@127.0.0.1:5432/indoorload_bench".into());
            let rt = tokio::runtime::Builder::new_multi_thread().enable_all().build().unwrap();
            rt.block_on(async {
                let mut c = indoorload::db::open(&url).await.unwrap();
                let req = IngestRequest {
                    cloud: file.to_path_buf(),
                    trajectory: None,
                    dataset: "bench".into(),
                    srid: Some(28992),
                    load_only: true,
                    ignore_time: false,
                    config: Config::default(),
                    thin_to: None,
                    transform: None,
                };
                let l = ingest::load(&url, &c, &req).await.unwrap();
                ingest::publish_loaded(&mut c, &l).await.unwrap();
                n = l.n_points;
                voxels = l.voxels.len();
            });
        }
        _ => unreachable!(),
    }
    let s = t0.elapsed().as_secs_f64();
    println!("RESULT {which} {n} {s:.3} {} {voxels}", vm_hwm());
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() == 4 && args[1] == "--phase" {
        phase(&args[2], Path::new(&args[3]));
        return;
    }
    let n: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(5_000_000);
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/bench");
    std::fs::create_dir_all(&dir).unwrap();
    println!("ingest benchmark, {n} points, {} cores", std::thread::available_parallelism().map(|v| v.get()).unwrap_or(1));
    println!("{:<5} {:<9} {:>12} {:>9} {:>12} {:>11} {:>10}", "file", "phase", "points", "seconds", "points/s", "peak MiB", "voxels");
    for ext in ["las", "laz"] {
        let f = dir.join(format!("bench_{n}.{ext}"));
        if !f.exists() {
            let t = Instant::now();
            generate(&f, n, ext == "laz");
            eprintln!("generated {} in {:.1} s", f.display(), t.elapsed().as_secs_f64());
        }
        for ph in ["read", "voxelise", "ingest"] {
            let out = std::process::Command::new(&args[0]).args(["--phase", ph, f.to_str().unwrap()]).output().unwrap();
            let text = String::from_utf8_lossy(&out.stdout);
            let Some(line) = text.lines().find(|l| l.starts_with("RESULT")) else {
                eprintln!("{ph} failed: {}", String::from_utf8_lossy(&out.stderr));
                continue;
            };
            let v: Vec<&str> = line.split_whitespace().collect();
            let (pts, secs, rss, vox): (f64, f64, f64, &str) = (v[2].parse().unwrap(), v[3].parse().unwrap(), v[4].parse().unwrap(), v[5]);
            println!("{ext:<5} {ph:<9} {pts:>12} {secs:>9.2} {:>12.0} {:>11.1} {vox:>10}", pts / secs, rss / 1048576.0);
        }
    }
}
