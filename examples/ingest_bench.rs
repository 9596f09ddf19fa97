//! Ingest benchmark (issues "Foundation" and 13): points/s for read-only,
//! read+voxelise and the whole `--load-only` ingest (read, voxelise, patches,
//! COPY on two connections, indexes, publish) of a generated LAS and LAZ
//! file, peak RSS of each, and the storage of the points in bytes per point
//! (`pg_total_relation_size` of the dataset's `indoor.point_patch` partition
//! over its point count), for both patch layouts (block, time) with the
//! patches a 1 m × 1 m box query reads through the envelope index.
//!
//! ```sh
//! cargo run --release --example ingest_bench -- [POINTS]        # default 5000000
//! cargo run --release --example ingest_bench -- --scan PPS      # two_storey at PPS points/s, end to end + scorer
//! ```
//! The default run also loads a hand-held scan of about POINTS points in
//! scanner order (rows `walk-las`, `walk-laz`: the built-in `two_storey`
//! walk simulated into `target/bench/walk_POINTS_EXT`, needs
//! `target/release/indoorload`), next to the synthetic cloud (random order,
//! about 4.4 points a voxel: the voxel table's worst case).
//!
//! `--scan` simulates `two_storey` at PPS points per second (300000: ~100 M
//! points) into `target/bench/scan_PPS`, runs `target/release/indoorload
//! ingest` on it with the full extraction, and prints wall time, peak RSS
//! (`indoor.dataset.stats`), bytes per point and the scorer's SUMMARY
//! (`../shared/bench/score.py` with `.venv-score/bin/python`).
//!
//! Uses `DATABASE_URL` (default `postgres://postgres@127.0.0.1:5432/indoorload_bench`).
//! Each phase runs in a fresh child process so that its peak RSS is its own.

use indoorload::config::Config;
use indoorload::grid::Grid;
use indoorload::ingest::las::{Batch, CloudReader};
use indoorload::ingest::patches::{PatchLayout, PatchWriter, PointParams};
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
    indoorload::stage::peak_rss_bytes()
}

fn url() -> String {
    std::env::var("DATABASE_URL").unwrap_or_else(|_| "postgres://postgres@127.0.0.1:5432/indoorload_bench".into())
}

/// Bytes per point of dataset `name` and the mean patch count a 1 m box query
/// reads (over 20 boxes centred on points of the cloud).
async fn storage(c: &tokio_postgres::Client, name: &str) -> (f64, f64) {
    let r = c
        .query_one(
            "SELECT pg_total_relation_size(format('indoor.point_patch_p%s', id)::regclass)::float8 / n_points, id FROM indoor.dataset WHERE name = $1",
            &[&name],
        )
        .await
        .unwrap();
    let id: i32 = r.get(1);
    let q = c
        .query_one(
            "WITH b AS (SELECT ST_Expand(ST_Centroid(PC_EnvelopeGeometry(pa)), 0.5) AS box FROM indoor.point_patch WHERE dataset_id = $1 ORDER BY id LIMIT 20)
             SELECT avg((SELECT count(*) FROM indoor.point_patch p WHERE p.dataset_id = $1 AND PC_EnvelopeGeometry(p.pa) && b.box))::float8 FROM b",
            &[&id],
        )
        .await
        .unwrap();
    (r.get(0), q.get(0))
}

fn phase(which: &str, file: &Path) {
    let mut t0 = Instant::now();
    let mut n = 0u64;
    let mut voxels = 0usize;
    let mut secs = None;
    let mut extra: Option<(f64, f64)> = None;
    match which {
        "read" | "voxelise" | "patches" => {
            let mut r = CloudReader::open(file).unwrap();
            let info = r.info().clone();
            let grid = Grid::snapped(info.min, 0.07);
            let mut acc = VoxelAccumulator::new(grid);
            let mut pw = PatchWriter::new(ingest::patch_format(&info, false, grid), 1, 1, PointParams::default(), grid.origin);
            let mut b = Batch::default();
            while r.next_batch(1 << 18, &mut b).unwrap() {
                if which != "read" {
                    let t = b.gps_time.as_deref().unwrap();
                    for i in 0..b.len() {
                        acc.add([b.x[i], b.y[i], b.z[i]], t[i]);
                        if which == "patches" {
                            std::hint::black_box(pw.add([b.x[i], b.y[i], b.z[i]], t[i], b.intensity[i], b.classification[i]));
                        }
                    }
                }
                n += b.len() as u64;
            }
            voxels = acc.finish(2).len();
        }
        "ingest" | "ingest-time" => {
            let url = url();
            let rt = tokio::runtime::Builder::new_multi_thread().enable_all().build().unwrap();
            let mut config = Config::default();
            if which == "ingest-time" {
                config.points.layout = PatchLayout::Time;
            }
            let name = format!("bench_{}", which.replace('-', "_"));
            rt.block_on(async {
                // Connect and migrate outside the timing (a first run migrates).
                drop(indoorload::db::open(&url).await.unwrap());
                t0 = Instant::now();
                let mut c = indoorload::db::open(&url).await.unwrap();
                let req = IngestRequest {
                    cloud: file.to_path_buf(),
                    trajectory: None,
                    dataset: name.clone(),
                    srid: Some(28992),
                    load_only: true,
                    ignore_time: false,
                    config,
                    thin_to: None,
                    transform: None,
                    max_memory: None,
                    sources: None,
                };
                let l = ingest::load(&url, &mut c, &req).await.unwrap();
                ingest::publish_loaded(&mut c, &l).await.unwrap();
                n = l.n_points;
                voxels = l.voxels.len();
                secs = Some(t0.elapsed().as_secs_f64());
                extra = Some(storage(&c, &name).await);
            });
        }
        _ => unreachable!(),
    }
    let s = secs.unwrap_or_else(|| t0.elapsed().as_secs_f64());
    let (bpp, q) = extra.unwrap_or((f64::NAN, f64::NAN));
    println!("RESULT {which} {n} {s:.3} {} {voxels} {bpp:.2} {q:.1}", vm_hwm());
}

/// `--scan PPS`: two_storey at PPS points/s, end to end, then the scorer.
fn scan(pps: u64) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let bin = binary();
    let dir = root.join(format!("target/bench/scan_{pps}"));
    let url = url();
    // The scorer is checked before the run, so a missing one costs no minutes of ingest.
    let py = root.join(".venv-score/bin/python");
    let score_py = root.join("../shared/bench/score.py");
    if let Some(missing) = [&py, &score_py].into_iter().find(|p| !p.is_file()) {
        eprintln!("ingest_bench --scan: the scorer is missing: {} (run `bash scripts/setup-scorer.sh`; score.py lives in ../shared/bench)", missing.display());
        std::process::exit(2);
    }
    if !dir.join("truth.json").exists() {
        simulate_walk(&dir, pps, "laz");
    }
    let name = format!("scan_{pps}");
    let t = Instant::now();
    let st = std::process::Command::new(&bin)
        .env("DATABASE_URL", &url)
        .args(["-q", "ingest", dir.join("cloud.laz").to_str().unwrap(), "--trajectory", dir.join("trajectory.txt").to_str().unwrap(), "--dataset", &name])
        .status()
        .unwrap();
    assert!(st.success(), "ingest failed");
    let wall = t.elapsed().as_secs_f64();
    let rt = tokio::runtime::Builder::new_multi_thread().enable_all().build().unwrap();
    let (n, rss, bpp, q) = rt.block_on(async {
        let c = indoorload::db::open(&url).await.unwrap();
        let r = c
            .query_one("SELECT n_points, (stats->>'peak_rss_bytes')::float8 FROM indoor.dataset WHERE name = $1", &[&name])
            .await
            .unwrap();
        let (bpp, q) = storage(&c, &name).await;
        (r.get::<_, i64>(0), r.get::<_, f64>(1), bpp, q)
    });
    println!("scan two_storey at {pps} points/s: {n} points, end to end {wall:.1} s ({:.2} M points/s), peak RSS {:.0} MiB, {bpp:.2} bytes/point, {q:.1} patches per 1 m box", n as f64 / wall / 1e6, rss / 1048576.0);
    let out = match std::process::Command::new(&py)
        .env("DATABASE_URL", &url)
        .args([score_py.to_str().unwrap(), "--truth", dir.join("truth.json").to_str().unwrap(), "--dataset", &name])
        .output()
    {
        Ok(out) => out,
        Err(e) => {
            eprintln!("ingest_bench --scan: cannot run the scorer {}: {e}", py.display());
            std::process::exit(2);
        }
    };
    if !out.status.success() {
        eprintln!("ingest_bench --scan: the scorer failed ({}): {}", out.status, String::from_utf8_lossy(&out.stderr).trim());
        std::process::exit(1);
    }
    let text = String::from_utf8_lossy(&out.stdout);
    println!("{}", text.lines().last().unwrap_or("scorer printed nothing"));
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() == 4 && args[1] == "--phase" {
        phase(&args[2], Path::new(&args[3]));
        return;
    }
    if args.len() == 3 && args[1] == "--scan" {
        scan(args[2].parse().expect("--scan POINTS_PER_SECOND"));
        return;
    }
    let n: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(5_000_000);
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/bench");
    std::fs::create_dir_all(&dir).unwrap();
    println!("ingest benchmark, {n} points, {} cores", std::thread::available_parallelism().map(|v| v.get()).unwrap_or(1));
    println!(
        "{:<8} {:<11} {:>12} {:>9} {:>12} {:>11} {:>10} {:>8} {:>12}",
        "file", "phase", "points", "seconds", "points/s", "peak MiB", "voxels", "B/point", "patches/box"
    );
    for ext in ["las", "laz"] {
        let f = dir.join(format!("bench_{n}.{ext}"));
        if !f.exists() {
            let t = Instant::now();
            generate(&f, n, ext == "laz");
            eprintln!("generated {} in {:.1} s", f.display(), t.elapsed().as_secs_f64());
        }
        for ph in ["read", "voxelise", "patches", "ingest", "ingest-time"] {
            row(&args[0], ext, ph, &f);
        }
    }
    // The same load on a hand-held scan of about n points in scanner order:
    // the built-in two_storey walk simulated at the rate that gives n points.
    let pps = (n as f64 / WALK_SECONDS).round() as u64;
    for ext in ["las", "laz"] {
        let d = dir.join(format!("walk_{n}_{ext}"));
        let f = d.join(format!("cloud.{ext}"));
        if !f.exists() {
            simulate_walk(&d, pps, ext);
        }
        for ph in ["read", "voxelise", "ingest"] {
            row(&args[0], &format!("walk-{ext}"), ph, &f);
        }
    }
}

/// The release binary the scan rows run (`cargo build --release`).
fn binary() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/release/indoorload")
}

/// The built-in two_storey walk at `pps` points/s into `dir`, as `format` (las, laz).
fn simulate_walk(dir: &Path, pps: u64, format: &str) {
    let t = Instant::now();
    let st = std::process::Command::new(binary())
        .args(["-q", "simulate", "two_storey", "-o", dir.to_str().unwrap(), "--points-per-second", &pps.to_string(), "--format", format])
        .status()
        .unwrap();
    assert!(st.success(), "simulate failed (build the binary first: cargo build --release)");
    eprintln!("simulated {} in {:.1} s", dir.display(), t.elapsed().as_secs_f64());
}

/// How long the built-in two_storey walk lasts, s (13,969 poses at 100 Hz).
const WALK_SECONDS: f64 = 139.69;

/// Run phase `ph` on `file` in a child process (`exe --phase`) and print its row.
fn row(exe: &str, label: &str, ph: &str, file: &Path) {
    let out = std::process::Command::new(exe).args(["--phase", ph, file.to_str().unwrap()]).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    let Some(line) = text.lines().find(|l| l.starts_with("RESULT")) else {
        eprintln!("{ph} failed: {}", String::from_utf8_lossy(&out.stderr));
        return;
    };
    let v: Vec<&str> = line.split_whitespace().collect();
    let (pts, secs, rss, vox): (f64, f64, f64, &str) = (v[2].parse().unwrap(), v[3].parse().unwrap(), v[4].parse().unwrap(), v[5]);
    let (bpp, q) = (v[6], v[7]);
    println!("{label:<8} {ph:<11} {pts:>12} {secs:>9.2} {:>12.0} {:>11.1} {vox:>10} {bpp:>8} {q:>12}", pts / secs, rss / 1048576.0);
}
