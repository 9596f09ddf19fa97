//! Compare the simulated office scan with a real indoor scan.
//!
//! ```text
//! cargo run --release --example sim_vs_real [-- REAL.pcd|.las|.laz] [--pps N] [--all]
//! ```
//!
//! `--all` first simulates every built-in scene and prints points and timings;
//! `--pps N` scans the office at N points per second (the ZEB-REVO's 43,200
//! for a like-for-like density).
//!
//! For both clouds it prints
//! * the median nearest-neighbour spacing,
//! * the noise: median over wall patches (0.15 m radius, horizontal normal)
//!   of the RMS distance to the patch's least-squares plane,
//! * the point density on walls seen at 1–3 m range (points per m² of the
//!   patch disc), the range being taken from the scanner position at the
//!   point's time (simulated) or from the sensor at the origin (real: the PCL
//!   tutorial scans are single static scans with the sensor at the origin).
//!
//! The real default is `shared/data/real/indoor/pcl/room_scan1.pcd`
//! (PointCloudLibrary/data, BSD-3-Clause), PCD `binary_compressed` (LZF),
//! read by the small reader below.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use indoorload_sim::{SimOptions, simulate_builtin};

type P = [f64; 3];

/// LZF decompression (the format of PCD `binary_compressed`).
fn lzf_decompress(input: &[u8], out_len: usize) -> Result<Vec<u8>, String> {
    let mut out = Vec::with_capacity(out_len);
    let mut ip = 0;
    while ip < input.len() {
        let ctrl = input[ip] as usize;
        ip += 1;
        if ctrl < 32 {
            let n = ctrl + 1;
            if ip + n > input.len() {
                return Err("LZF literal runs past the end".into());
            }
            out.extend_from_slice(&input[ip..ip + n]);
            ip += n;
        } else {
            let mut len = ctrl >> 5;
            if len == 7 {
                len += *input.get(ip).ok_or("LZF truncated")? as usize;
                ip += 1;
            }
            let back = ((ctrl & 0x1f) << 8) + *input.get(ip).ok_or("LZF truncated")? as usize + 1;
            ip += 1;
            if back > out.len() {
                return Err("LZF back reference before the start".into());
            }
            let start = out.len() - back;
            for k in 0..len + 2 {
                let b = out[start + k];
                out.push(b);
            }
        }
    }
    if out.len() != out_len {
        return Err(format!("LZF gave {} bytes, header says {out_len}", out.len()));
    }
    Ok(out)
}

/// Read x, y, z of a PCD file (ascii, binary or binary_compressed; float fields).
fn read_pcd(path: &Path) -> Result<Vec<P>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut pos = 0;
    let mut fields = Vec::new();
    let mut sizes = Vec::new();
    let mut types = Vec::new();
    let mut counts = Vec::new();
    let mut n = 0usize;
    let data;
    loop {
        let end = bytes[pos..].iter().position(|&b| b == b'\n').ok_or("PCD header without DATA")? + pos;
        let line = String::from_utf8_lossy(&bytes[pos..end]).trim().to_string();
        pos = end + 1;
        let mut it = line.split_whitespace();
        match it.next() {
            Some("FIELDS") => fields = it.map(str::to_string).collect(),
            Some("SIZE") => sizes = it.map(|s| s.parse::<usize>().unwrap()).collect(),
            Some("TYPE") => types = it.map(str::to_string).collect(),
            Some("COUNT") => counts = it.map(|s| s.parse::<usize>().unwrap()).collect(),
            Some("POINTS") => n = it.next().unwrap().parse().unwrap(),
            Some("DATA") => {
                data = it.next().unwrap().to_string();
                break;
            }
            _ => {}
        }
    }
    if counts.is_empty() {
        counts = vec![1; fields.len()];
    }
    let idx = |name: &str| fields.iter().position(|f| f == name).ok_or(format!("no field {name}"));
    let (ix, iy, iz) = (idx("x")?, idx("y")?, idx("z")?);
    for &i in &[ix, iy, iz] {
        if types[i] != "F" || sizes[i] != 4 || counts[i] != 1 {
            return Err("x, y, z must be float32".into());
        }
    }
    let f32_at = |b: &[u8], o: usize| f32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]) as f64;
    let mut pts = Vec::with_capacity(n);
    match data.as_str() {
        "ascii" => {
            for line in String::from_utf8_lossy(&bytes[pos..]).lines().filter(|l| !l.trim().is_empty()) {
                let v: Vec<f64> = line.split_whitespace().map(|s| s.parse().unwrap_or(f64::NAN)).collect();
                pts.push([v[ix], v[iy], v[iz]]);
            }
        }
        "binary" => {
            let stride: usize = sizes.iter().zip(&counts).map(|(s, c)| s * c).sum();
            let off = |f: usize| sizes[..f].iter().zip(&counts).map(|(s, c)| s * c).sum::<usize>();
            for k in 0..n {
                let b = pos + k * stride;
                pts.push([f32_at(&bytes, b + off(ix)), f32_at(&bytes, b + off(iy)), f32_at(&bytes, b + off(iz))]);
            }
        }
        "binary_compressed" => {
            let u32_at = |o: usize| u32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]) as usize;
            let (csize, usize_) = (u32_at(pos), u32_at(pos + 4));
            let raw = lzf_decompress(&bytes[pos + 8..pos + 8 + csize], usize_)?;
            // structure of arrays: all of field 0, then all of field 1, ...
            let off = |f: usize| sizes[..f].iter().zip(&counts).map(|(s, c)| s * c * n).sum::<usize>();
            let (ox, oy, oz) = (off(ix), off(iy), off(iz));
            for k in 0..n {
                pts.push([f32_at(&raw, ox + 4 * k), f32_at(&raw, oy + 4 * k), f32_at(&raw, oz + 4 * k)]);
            }
        }
        other => return Err(format!("PCD DATA {other} not supported")),
    }
    pts.retain(|p| p.iter().all(|v| v.is_finite()));
    Ok(pts)
}

/// A uniform hash grid for neighbour queries.
struct Grid {
    cell: f64,
    map: HashMap<(i32, i32, i32), Vec<u32>>,
}

impl Grid {
    fn new(pts: &[P], cell: f64) -> Self {
        let mut map: HashMap<(i32, i32, i32), Vec<u32>> = HashMap::new();
        for (i, p) in pts.iter().enumerate() {
            map.entry(Self::key_of(p, cell)).or_default().push(i as u32);
        }
        Grid { cell, map }
    }
    fn key_of(p: &P, cell: f64) -> (i32, i32, i32) {
        ((p[0] / cell).floor() as i32, (p[1] / cell).floor() as i32, (p[2] / cell).floor() as i32)
    }
    /// Indices within `r` (≤ cell) of `q`.
    fn within(&self, pts: &[P], q: &P, r: f64, out: &mut Vec<u32>) {
        out.clear();
        let k = Self::key_of(q, self.cell);
        let reach = (r / self.cell).ceil() as i32;
        for dx in -reach..=reach {
            for dy in -reach..=reach {
                for dz in -reach..=reach {
                    if let Some(v) = self.map.get(&(k.0 + dx, k.1 + dy, k.2 + dz)) {
                        for &i in v {
                            if d2(&pts[i as usize], q) <= r * r {
                                out.push(i);
                            }
                        }
                    }
                }
            }
        }
    }
    /// Distance to the nearest other point (searching outwards ring by ring).
    fn nearest(&self, pts: &[P], i: usize) -> f64 {
        let q = &pts[i];
        let k = Self::key_of(q, self.cell);
        let mut best = f64::INFINITY;
        for ring in 0..6i32 {
            for dx in -ring..=ring {
                for dy in -ring..=ring {
                    for dz in -ring..=ring {
                        if dx.abs().max(dy.abs()).max(dz.abs()) != ring {
                            continue;
                        }
                        if let Some(v) = self.map.get(&(k.0 + dx, k.1 + dy, k.2 + dz)) {
                            for &j in v {
                                if j as usize != i && pts[j as usize] != *q {
                                    best = best.min(d2(&pts[j as usize], q));
                                }
                            }
                        }
                    }
                }
            }
            // everything in ring+1 is at least ring * cell away
            if best.sqrt() <= ring as f64 * self.cell {
                break;
            }
        }
        best.sqrt()
    }
}

fn d2(a: &P, b: &P) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}

/// Smallest eigenvector and the eigenvalues of a symmetric 3×3 matrix (Jacobi).
fn eigen_sym(mut a: [[f64; 3]; 3]) -> ([f64; 3], [f64; 3]) {
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..50 {
        let (mut p, mut q, mut m) = (0, 1, 0.0);
        for i in 0..3 {
            for j in i + 1..3 {
                if a[i][j].abs() > m {
                    m = a[i][j].abs();
                    p = i;
                    q = j;
                }
            }
        }
        if m < 1e-15 {
            break;
        }
        let th = 0.5 * (2.0 * a[p][q]).atan2(a[q][q] - a[p][p]);
        let (s, c) = th.sin_cos();
        let mut b = a;
        for k in 0..3 {
            b[k][p] = c * a[k][p] - s * a[k][q];
            b[k][q] = s * a[k][p] + c * a[k][q];
        }
        let b2 = b;
        for k in 0..3 {
            b[p][k] = c * b2[p][k] - s * b2[q][k];
            b[q][k] = s * b2[p][k] + c * b2[q][k];
        }
        a = b;
        for row in v.iter_mut() {
            let (x, y) = (row[p], row[q]);
            row[p] = c * x - s * y;
            row[q] = s * x + c * y;
        }
    }
    let ev = [a[0][0], a[1][1], a[2][2]];
    let k = (0..3).min_by(|&i, &j| ev[i].total_cmp(&ev[j])).unwrap();
    ([v[0][k], v[1][k], v[2][k]], ev)
}

struct Stats {
    points: usize,
    spacing_median: f64,
    noise_rms_median: f64,
    wall_density_median: f64,
    patches: usize,
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// `range_of(i)`: distance from the scanner when point `i` was taken.
fn analyse(pts: &[P], range_of: &dyn Fn(usize) -> f64) -> Stats {
    let grid = Grid::new(pts, 0.15);
    // spacing: a fixed sample of 50k points; exact duplicates (repeated
    // returns of an organised scan) are not neighbours
    let step = (pts.len() / 50_000).max(1);
    let spacing = median((0..pts.len()).step_by(step).map(|i| grid.nearest(pts, i)).filter(|&d| d > 0.0).collect());
    // wall patches
    let r = 0.15;
    let mut rms = Vec::new();
    let mut dens = Vec::new();
    let mut nb = Vec::new();
    let pstep = (pts.len() / 20_000).max(1);
    for i in (0..pts.len()).step_by(pstep) {
        grid.within(pts, &pts[i], r, &mut nb);
        if nb.len() < 15 {
            continue;
        }
        let n = nb.len() as f64;
        let mut c = [0.0; 3];
        for &j in &nb {
            for a in 0..3 {
                c[a] += pts[j as usize][a] / n;
            }
        }
        let mut m = [[0.0; 3]; 3];
        for &j in &nb {
            let d = [pts[j as usize][0] - c[0], pts[j as usize][1] - c[1], pts[j as usize][2] - c[2]];
            for a in 0..3 {
                for b in 0..3 {
                    m[a][b] += d[a] * d[b] / n;
                }
            }
        }
        let (nrm, ev) = eigen_sym(m);
        // a wall: horizontal normal, spread in two directions (not an edge or a corner cord)
        let mut e = ev;
        e.sort_by(f64::total_cmp);
        if nrm[2].abs() > 0.15 || e[1] < 0.3 * e[2] {
            continue;
        }
        let rr = range_of(i);
        rms.push(e[0].max(0.0).sqrt());
        if (1.0..=3.0).contains(&rr) {
            dens.push(n / (std::f64::consts::PI * r * r));
        }
    }
    Stats { points: pts.len(), spacing_median: spacing, noise_rms_median: median(rms.clone()), wall_density_median: median(dens), patches: rms.len() }
}

fn print(name: &str, s: &Stats) {
    println!(
        "{name:<34} {:>9} pts  spacing {:>6.1} mm  noise {:>5.1} mm RMS ({} wall patches)  wall density at 1-3 m {:>8.0} pts/m²",
        s.points,
        s.spacing_median * 1000.0,
        s.noise_rms_median * 1000.0,
        s.patches,
        s.wall_density_median
    );
}

fn read_las(path: &Path) -> Vec<(P, f64)> {
    let mut r = las::Reader::from_path(path).expect("readable LAS/LAZ");
    r.read_all().expect("points").points().map(|p| p.expect("point")).map(|p| ([p.x, p.y, p.z], p.gps_time.unwrap_or(0.0))).collect()
}

fn read_trajectory(path: &Path) -> Vec<[f64; 4]> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('%') && !l.starts_with('#') && !l.starts_with("time"))
        .map(|l| {
            let v: Vec<f64> = l.split(|c: char| c == ' ' || c == ',').filter(|s| !s.is_empty()).map(|s| s.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3]]
        })
        .collect()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut real = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data/real/indoor/pcl/room_scan1.pcd"));
    if !real.exists() {
        real = PathBuf::from("/work/shared/data/real/indoor/pcl/room_scan1.pcd");
    }
    let mut pps: Option<u32> = None;
    let mut all = false;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if a == "--all" {
            all = true;
        } else if a == "--pps" {
            pps = Some(it.next().expect("--pps N").parse().expect("a number"));
        } else {
            real = PathBuf::from(a);
        }
    }

    if all {
        // every built-in scene at its default options
        println!("{:<12} {:>10} {:>8} {:>10} {:>10} {:>7}  walked doors", "scene", "points", "poses", "scan [s]", "wall [s]", "Mray/s");
        for name in ["tiny", "office", "two_storey"] {
            let out = std::env::temp_dir().join(format!("indoorload-builtin-{name}"));
            let r = simulate_builtin(name, &out, &SimOptions::default()).expect("simulate");
            println!(
                "{name:<12} {:>10} {:>8} {:>10.1} {:>10.2} {:>7.2}  {}",
                r.points,
                r.poses,
                r.seconds,
                r.elapsed,
                r.rays_per_second / 1e6,
                r.walked_doors.join(",")
            );
        }
        println!();
    }

    // --- simulated office
    let out = std::env::temp_dir().join("indoorload-sim-vs-real");
    let opts = SimOptions { points_per_second: pps, ..Default::default() };
    let rep = simulate_builtin("office", &out, &opts).expect("simulate office");
    println!(
        "simulated office: {} points in {:.1} s of scan, {:.1} s wall clock ({:.2} M rays/s), {}",
        rep.points,
        rep.seconds,
        rep.elapsed,
        rep.rays_per_second / 1e6,
        rep.cloud.display()
    );
    let cloud = read_las(&rep.cloud);
    let traj = read_trajectory(&rep.trajectory);
    // work relative to the origin so f64 sums stay small
    let o = [traj[0][1].floor(), traj[0][2].floor(), 0.0];
    let pts: Vec<P> = cloud.iter().map(|(p, _)| [p[0] - o[0], p[1] - o[1], p[2] - o[2]]).collect();
    let t0 = traj[0][0];
    let range = |i: usize| {
        let t = cloud[i].1;
        let k = (((t - t0) * 100.0) as usize).min(traj.len() - 1);
        let s = traj[k];
        ((pts[i][0] - (s[1] - o[0])).powi(2) + (pts[i][1] - (s[2] - o[1])).powi(2) + (pts[i][2] - s[3]).powi(2)).sqrt()
    };
    let sim = analyse(&pts, &range);
    let sim_label = format!("simulated office ({} pts/s)", pps.map_or("scene".to_string(), |p| p.to_string()));

    // --- real
    let real_pts = match real.extension().and_then(|e| e.to_str()) {
        Some("pcd") => read_pcd(&real).expect("PCD"),
        _ => read_las(&real).into_iter().map(|(p, _)| p).collect(),
    };
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in &real_pts {
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    let mut keys: Vec<[u32; 3]> = real_pts.iter().map(|p| [p[0] as f32, p[1] as f32, p[2] as f32].map(f32::to_bits)).collect();
    keys.sort_unstable();
    keys.dedup();
    println!(
        "real {}: {} points ({} distinct), bounds x {:.2}..{:.2} y {:.2}..{:.2} z {:.2}..{:.2}",
        real.display(),
        real_pts.len(),
        keys.len(),
        lo[0],
        hi[0],
        lo[1],
        hi[1],
        lo[2],
        hi[2]
    );
    let rp = real_pts.clone();
    let real_stats = analyse(&real_pts, &move |i| (rp[i][0].powi(2) + rp[i][1].powi(2) + rp[i][2].powi(2)).sqrt());

    println!();
    print(&sim_label, &sim);
    print(&format!("real {}", real.file_name().unwrap().to_string_lossy()), &real_stats);
}
