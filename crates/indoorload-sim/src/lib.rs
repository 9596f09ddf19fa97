//! A simulated hand-held rotating-head laser scanner with ground truth (thesis §5.1.2).
//!
//! There is no public indoor scan with its trajectory small enough to ship,
//! so this crate makes them: a building described in TOML (`scenes/*.toml`,
//! documented in `docs/scenes.md`) is scanned along a walk by a
//! GeoSLAM ZEB-REVO-like scanner, and written as
//!
//! * `DIR/cloud.laz` — LAS 1.4, point format 6 (GPS week time, intensity;
//!   `user_data` holds the [`Surface`] hit), or `DIR/cloud.las` (LAS 1.2,
//!   point format 1) with [`CloudFormat::Las`];
//! * `DIR/trajectory.txt` — 100 Hz poses, GeoSLAM Hub style
//!   (`%time x y z q0 q1 q2 q3`) or CSV (`time,x,y,z,qw,qx,qy,qz`);
//! * `DIR/truth.json` — doors, spaces and stairs exactly as in CONTRACT.md.
//!
//! The hard cases of real scans (thesis §6.1–6.2) can all be described: open
//! door leaves hiding the wall behind them, doors up to the ceiling, thin
//! partitions, closed doors and glass panes, low lamps, furniture, people
//! walking through the scan, walls at any angle, stairs, ramps and raised
//! floors, and large projected coordinates (`origin`).
//!
//! | file | does |
//! |---|---|
//! | [`scene`] | the TOML description and its validation |
//! | [`build`] | scene → triangles (and moving people) |
//! | [`bvh`] | nearest-hit ray casting (binned-SAH BVH) |
//! | [`walk`] | the operator's 100 Hz trajectory |
//! | [`scan`] | the rotating-head line scanner, noise, drift |
//! | [`truth`] | truth.json |
//! | [`output`] | LAS/LAZ and trajectory writers |
//! | [`testscene`] | synthetic axis-aligned scenes with known walls, for the MAT's tests and benchmarks |
//!
//! The `indoorload` binary (`simulate`, `demo`) and the tests and examples of
//! `indoorload` use this crate; the `indoorload` library does not.
//!
//! # Examples
//! ```no_run
//! use indoorload_sim::{SimOptions, simulate_builtin};
//! let report = simulate_builtin("tiny", "target/tiny".as_ref(), &SimOptions::default()).unwrap();
//! println!("{} points, doors walked: {:?}", report.points, report.walked_doors);
//! ```

#![deny(missing_docs)]

pub mod build;
pub mod bvh;
pub mod geom;
pub mod output;
pub mod plans;
pub mod rng;
pub mod scan;
pub mod scene;
pub mod stations;
pub mod testscene;
pub mod truth;
pub mod walk;

use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;

pub use build::{Surface, World, build_world};
pub use scan::{Artefacts, Return, Scanner};
pub use scene::SceneFile;
pub use walk::Pose;

/// Errors of the simulator.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Cause.
        #[source]
        source: std::io::Error,
    },
    /// The scene file is not valid TOML for a scene.
    #[error("{file}: {message}")]
    Parse {
        /// Scene file.
        file: String,
        /// The TOML parser's message (with line and column).
        message: String,
    },
    /// A scene element is invalid.
    #[error("{file}: {element}: {message}")]
    Invalid {
        /// Scene file.
        file: String,
        /// The element, e.g. `wall[3]` or `walk`.
        element: String,
        /// What is wrong.
        message: String,
    },
    /// Writing the LAS/LAZ file failed.
    #[error("{path}: {source}")]
    Las {
        /// The file.
        path: PathBuf,
        /// Cause.
        #[source]
        source: las::Error,
    },
    /// No such built-in scene.
    #[error("unknown built-in scene {0:?} (known: {known})", known = BUILTIN.iter().map(|b| b.0).collect::<Vec<_>>().join(", "))]
    UnknownScene(String),
    /// A generated plan that cannot be drawn or walked.
    #[error("{0}")]
    Plan(String),
}

/// Point cloud file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CloudFormat {
    /// `cloud.laz`, LAS 1.4 point format 6.
    #[default]
    Laz,
    /// `cloud.las`, LAS 1.2 point format 1, uncompressed.
    Las,
}

/// Trajectory file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TrajectoryFormat {
    /// GeoSLAM Hub: `%time x y z q0 q1 q2 q3`, space separated.
    #[default]
    Geoslam,
    /// `time,x,y,z,qw,qx,qy,qz`.
    Csv,
}

/// Options of a run (overriding the scene's `[scanner]` where set).
#[derive(Debug, Clone)]
pub struct SimOptions {
    /// Random seed (1).
    pub seed: u64,
    /// Points (rays) per second instead of the scene's `[scanner] points_per_second`
    /// (None: the scene's; the built-in scenes use 12,000/s to keep the demo fast,
    /// a real ZEB-REVO does 43,200/s).
    pub points_per_second: Option<u32>,
    /// Range noise σ instead of the scene's.
    pub noise: Option<f64>,
    /// Cloud format.
    pub format: CloudFormat,
    /// Trajectory format.
    pub trajectory_format: TrajectoryFormat,
    /// Threads (default: rayon's global pool).
    pub threads: Option<usize>,
    /// Artefacts of real scans to add (none by default).
    pub artefacts: scan::Artefacts,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            seed: 1,
            points_per_second: None,
            noise: None,
            format: CloudFormat::Laz,
            trajectory_format: TrajectoryFormat::Geoslam,
            threads: None,
            artefacts: scan::Artefacts::default(),
        }
    }
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct SimReport {
    /// Points written.
    pub points: u64,
    /// Rays cast.
    pub rays: u64,
    /// Trajectory poses written.
    pub poses: usize,
    /// Scan duration in seconds.
    pub seconds: f64,
    /// Wall-clock seconds of the whole run.
    pub elapsed: f64,
    /// Rays cast per wall-clock second (casting only).
    pub rays_per_second: f64,
    /// Ids of the doors walked through.
    pub walked_doors: Vec<String>,
    /// The cloud file.
    pub cloud: PathBuf,
    /// The trajectory file.
    pub trajectory: PathBuf,
    /// truth.json.
    pub truth: PathBuf,
}

/// The built-in scenes (name, file, text).
pub const BUILTIN: &[(&str, &str, &str)] = &[
    ("tiny", "scenes/tiny.toml", include_str!("../../../scenes/tiny.toml")),
    ("office", "scenes/office.toml", include_str!("../../../scenes/office.toml")),
    ("two_storey", "scenes/two_storey.toml", include_str!("../../../scenes/two_storey.toml")),
];

/// The TOML text of a built-in scene (`tiny`, `office`, `two_storey`).
pub fn builtin_scene(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|b| b.0 == name).map(|b| b.2)
}

/// A parsed, geometry-built scene with its walk: everything but the scan.
pub struct Prepared {
    /// The scene.
    pub scene: SceneFile,
    /// Its geometry.
    pub world: World,
    /// The walk (scene-local, no drift).
    pub poses: Vec<Pose>,
    /// Name of the scene file in messages.
    pub file: String,
}

impl Prepared {
    /// Parse, validate, build and walk.
    pub fn new(text: &str, file: &str) -> Result<Self, SimError> {
        let scene = SceneFile::parse(text, file)?;
        let world = build_world(&scene);
        // resolving the truth first catches inconsistent spaces before the walk
        truth::resolve(&scene, file)?;
        let poses = walk::walk(&scene, &world, file)?;
        Ok(Prepared { scene, world, poses, file: file.to_string() })
    }

    /// truth.json text and the walked door ids, for the trajectory as a
    /// scanner with these parameters writes it (drift included).
    pub fn truth(&self, scanner: &Scanner) -> Result<(String, Vec<String>), SimError> {
        let (spaces, doors, stairs) = truth::resolve(&self.scene, &self.file)?;
        let track: Vec<truth::TrackSample> = self
            .poses
            .iter()
            .map(|p| {
                let d = scanner.drift(p.t);
                [p.pos.x + d.x, p.pos.y + d.y, p.floor]
            })
            .collect();
        truth::truth_json(&self.scene, &spaces, &doors, &stairs, &track, &self.file)
    }

    /// The resolved scanner spec with the run options applied (validated).
    pub fn scanner_spec(&self, opts: &SimOptions) -> Result<scene::ScannerSpec, SimError> {
        let mut spec = self.scene.scanner.clone();
        if let Some(p) = opts.points_per_second {
            spec.points_per_second = p;
        }
        if let Some(n) = opts.noise {
            spec.noise = n;
        }
        let mut check = self.scene.clone();
        check.scanner = spec.clone();
        check.validate(&self.file)?;
        Ok(spec)
    }

    /// The scanner of a run: its spec, seed and the scan duration.
    pub fn scanner(&self, opts: &SimOptions) -> Result<Scanner, SimError> {
        let spec = self.scanner_spec(opts)?;
        let mut s = Scanner::new(&spec, opts.seed, self.duration());
        s.artefacts = opts.artefacts;
        Ok(s)
    }

    /// Scan duration in seconds.
    pub fn duration(&self) -> f64 {
        self.poses.last().map_or(0.0, |p| p.t)
    }

    /// Number of rays a scanner casts over the walk.
    pub fn total_rays(&self, scanner: &Scanner) -> u64 {
        ((self.duration() * scanner.spec.line_rate).floor() as u64) * scanner.per_line as u64
    }

    /// All returns of rays `range` (in memory; for tests and analysis).
    pub fn returns(&self, scanner: &Scanner, range: std::ops::Range<u64>) -> Vec<Return> {
        (range.start as usize..range.end as usize).into_par_iter().with_min_len(512).filter_map(|i| scanner.shoot(&self.world, &self.poses, i as u64)).collect()
    }
}

/// Simulate a scene file into `out` (created if missing).
pub fn simulate_file(scene: &Path, out: &Path, opts: &SimOptions) -> Result<SimReport, SimError> {
    let text = std::fs::read_to_string(scene).map_err(|e| SimError::Io { path: scene.to_path_buf(), source: e })?;
    simulate_str(&text, &scene.display().to_string(), out, opts)
}

/// Simulate a built-in scene.
pub fn simulate_builtin(name: &str, out: &Path, opts: &SimOptions) -> Result<SimReport, SimError> {
    let b = BUILTIN.iter().find(|b| b.0 == name).ok_or_else(|| SimError::UnknownScene(name.to_string()))?;
    simulate_str(b.2, b.1, out, opts)
}

/// Simulate the generated plan `plan:<family>:<seed>` ([`plans`]); its
/// scene file is written beside the scan as `scene.toml`.
pub fn simulate_plan(name: &str, out: &Path, opts: &SimOptions) -> Result<SimReport, SimError> {
    plans::parse(name).ok_or_else(|| SimError::UnknownScene(name.to_string()))?;
    simulate_named(name, out, opts)
}

/// What a station scan ([`simulate_stations`]) produced.
pub struct StationsReport {
    /// One scan per waypoint of the walk.
    pub scans: Vec<stations::StationScan>,
    /// Rays cast over all stations.
    pub rays: u64,
    /// Wall-clock seconds of the scan.
    pub elapsed: f64,
    /// Ids of the doors the walk goes through.
    pub walked_doors: Vec<String>,
    /// truth.json.
    pub truth: PathBuf,
}

/// The text of `scene` and the name it goes by in messages: a generated
/// plan `plan:<family>:<seed>` (its scene file is written into `out` as
/// `scene.toml`), a built-in scene's name (unless a file of that name
/// exists), or a scene file.
fn scene_source(scene: &str, out: &Path) -> Result<(String, String), SimError> {
    if let Some((family, seed)) = plans::parse(scene) {
        let text = plans::scene_toml(family, seed).map_err(SimError::Plan)?;
        std::fs::create_dir_all(out).map_err(|e| SimError::Io { path: out.to_path_buf(), source: e })?;
        let path = out.join("scene.toml");
        std::fs::write(&path, &text).map_err(|e| SimError::Io { path, source: e })?;
        Ok((text, scene.to_string()))
    } else if let (Some(b), false) = (BUILTIN.iter().find(|b| b.0 == scene), Path::new(scene).exists()) {
        Ok((b.2.to_string(), b.1.to_string()))
    } else {
        let text = std::fs::read_to_string(scene).map_err(|e| SimError::Io { path: PathBuf::from(scene), source: e })?;
        Ok((text, scene.to_string()))
    }
}

/// Simulate `scene` ([`scene_source`]: a generated plan, a built-in scene or a scene file).
pub fn simulate_named(scene: &str, out: &Path, opts: &SimOptions) -> Result<SimReport, SimError> {
    let (text, file) = scene_source(scene, out)?;
    simulate_str(&text, &file, out, opts)
}

/// Scan `scene` (a scene file, a built-in name or `plan:<family>:<seed>`)
/// from stations at its walk's waypoints ([`stations`]); writes truth.json
/// into `out` and returns the scans in memory for the caller to write.
pub fn simulate_stations(scene: &str, out: &Path, opts: &SimOptions, grid: &stations::StationGrid) -> Result<StationsReport, SimError> {
    let start = Instant::now();
    let (text, file) = scene_source(scene, out)?;
    let prep = Prepared::new(&text, &file)?;
    let scanner = prep.scanner(opts)?;
    let (json, walked) = prep.truth(&scanner)?;
    std::fs::create_dir_all(out).map_err(|e| SimError::Io { path: out.to_path_buf(), source: e })?;
    let truth = out.join("truth.json");
    std::fs::write(&truth, json).map_err(|e| SimError::Io { path: truth.clone(), source: e })?;
    let scan = || stations::scan_stations(&prep, &scanner, grid);
    let scans = match opts.threads {
        Some(n) => rayon::ThreadPoolBuilder::new().num_threads(n).build().expect("thread pool").install(scan),
        None => scan(),
    };
    let rays = (scans.len() * stations::rays_per_station(grid)) as u64;
    Ok(StationsReport { scans, rays, elapsed: start.elapsed().as_secs_f64(), walked_doors: walked, truth })
}

/// Simulate scene text (`file` names it in messages).
pub fn simulate_str(text: &str, file: &str, out: &Path, opts: &SimOptions) -> Result<SimReport, SimError> {
    let prep = Prepared::new(text, file)?;
    match opts.threads {
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(n).build().expect("thread pool");
            pool.install(|| run(&prep, out, opts))
        }
        None => run(&prep, out, opts),
    }
}

fn run(prep: &Prepared, out: &Path, opts: &SimOptions) -> Result<SimReport, SimError> {
    let start = Instant::now();
    let scene = &prep.scene;
    std::fs::create_dir_all(out).map_err(|e| SimError::Io { path: out.to_path_buf(), source: e })?;
    let scanner = prep.scanner(opts)?;
    let spec = scanner.spec.clone();
    let poses = &prep.poses;
    let duration = prep.duration();
    let (json, walked) = prep.truth(&scanner)?;
    let truth_path = out.join("truth.json");
    std::fs::write(&truth_path, json).map_err(|e| SimError::Io { path: truth_path.clone(), source: e })?;
    let traj_path = out.join("trajectory.txt");
    output::write_trajectory(&traj_path, poses, spec.start_time, scene.origin, |t| scanner.drift(t), opts.trajectory_format)?;

    let cloud_path = out.join(match opts.format {
        CloudFormat::Laz => "cloud.laz",
        CloudFormat::Las => "cloud.las",
    });
    let (lo, hi) = prep.world.bounds();
    let mut writer = output::CloudWriter::create(&cloud_path, opts.format, scene.origin, lo - geom::v3(1.0, 1.0, 1.0), hi)?;
    let total_rays = prep.total_rays(&scanner);
    let chunk = (scanner.per_line as u64 * spec.line_rate.ceil() as u64).max(4096);
    let mut points = 0u64;
    let mut cast_secs = 0.0;
    let mut i0 = 0u64;
    while i0 < total_rays {
        let i1 = (i0 + chunk).min(total_rays);
        let c0 = Instant::now();
        let rets: Vec<Option<Return>> = (i0 as usize..i1 as usize).into_par_iter().with_min_len(512).map(|i| scanner.shoot(&prep.world, poses, i as u64)).collect();
        cast_secs += c0.elapsed().as_secs_f64();
        for r in rets.iter().flatten() {
            writer.write(r, spec.start_time)?;
            points += 1;
        }
        i0 = i1;
    }
    writer.close()?;
    Ok(SimReport {
        points,
        rays: total_rays,
        poses: poses.len(),
        seconds: duration,
        elapsed: start.elapsed().as_secs_f64(),
        rays_per_second: total_rays as f64 / cast_secs.max(1e-9),
        walked_doors: walked,
        cloud: cloud_path,
        trajectory: traj_path,
        truth: truth_path,
    })
}

#[cfg(test)]
mod test {
    use super::*;
    use geom::{V3, v3};
    use serde_json::Value;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("indoorload-sim-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    fn prepared(name: &str) -> Prepared {
        let b = BUILTIN.iter().find(|b| b.0 == name).unwrap();
        Prepared::new(b.2, b.1).unwrap_or_else(|e| panic!("{e}"))
    }

    fn truth_of(p: &Prepared) -> (Value, Vec<String>) {
        let sc = p.scanner(&SimOptions::default()).unwrap();
        let (json, walked) = p.truth(&sc).unwrap();
        (serde_json::from_str(&json).unwrap(), walked)
    }

    fn ids(v: &Value, key: &str, filter: impl Fn(&Value) -> bool) -> Vec<String> {
        v[key].as_array().unwrap().iter().filter(|x| filter(x)).map(|x| x["id"].as_str().unwrap().to_string()).collect()
    }

    /// Every door has two known spaces, every polygon is CCW and not closed, keys as in CONTRACT.md.
    fn check_shape(v: &Value) {
        assert_eq!(v["units"], "m");
        assert!(v["srid"].is_i64());
        let spaces = ids(v, "spaces", |_| true);
        for s in v["spaces"].as_array().unwrap() {
            let poly: Vec<[f64; 2]> = s["polygon"].as_array().unwrap().iter().map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()]).collect();
            assert!(poly.len() >= 3 && poly[0] != poly[poly.len() - 1], "{s}");
            assert!(geom::signed_area2(&poly) > 0.0, "not CCW: {s}");
            assert!(["room", "corridor", "hall", "stair", "slope"].contains(&s["kind"].as_str().unwrap()));
            assert!(s["floor_z"].is_f64() && s["visited"].is_boolean());
        }
        for d in v["doors"].as_array().unwrap() {
            assert_eq!(d["center"].as_array().unwrap().len(), 3);
            assert!(d["width"].as_f64().unwrap() > 0.5 && d["height"].as_f64().unwrap() > 0.5);
            assert!(["lintel", "full", "closed", "glass"].contains(&d["kind"].as_str().unwrap()));
            let sp = d["spaces"].as_array().unwrap();
            assert_eq!(sp.len(), 2, "{d}");
            for s in sp {
                assert!(spaces.contains(&s.as_str().unwrap().to_string()), "{d}");
            }
        }
        for s in v["stairs"].as_array().unwrap() {
            assert_eq!(s["bottom"].as_array().unwrap().len(), 3);
            assert_eq!(s["top"].as_array().unwrap().len(), 3);
            assert_eq!(s["spaces"].as_array().unwrap().len(), 2);
        }
    }

    #[test]
    fn truth_per_builtin_scene() {
        let p = prepared("tiny");
        let (v, walked) = truth_of(&p);
        check_shape(&v);
        assert_eq!((v["doors"].as_array().unwrap().len(), v["spaces"].as_array().unwrap().len(), v["stairs"].as_array().unwrap().len()), (1, 2, 0));
        assert_eq!(walked, vec!["d1"]);
        assert_eq!(ids(&v, "spaces", |s| s["visited"] == true).len(), 2);
        // the door centre sits on the partition's centre line at floor level
        assert_eq!(v["doors"][0]["center"], serde_json::json!([4.0, 2.0, 0.0]));
        // inside faces: the room polygon is moved in by half the wall thickness
        let a = &v["spaces"][0]["polygon"];
        let xs: Vec<f64> = a.as_array().unwrap().iter().map(|p| p[0].as_f64().unwrap()).collect();
        assert!(xs.contains(&0.15) && xs.contains(&3.925), "{a}");

        let p = prepared("office");
        let (v, walked) = truth_of(&p);
        check_shape(&v);
        assert_eq!((v["doors"].as_array().unwrap().len(), v["spaces"].as_array().unwrap().len(), v["stairs"].as_array().unwrap().len()), (6, 6, 0));
        assert_eq!(walked.len(), 5, "{walked:?}");
        assert_eq!(ids(&v, "spaces", |s| s["visited"] == true).len(), 6);
        // origin applied
        assert!(v["doors"][0]["center"][0].as_f64().unwrap() > 85_000.0);

        let p = prepared("two_storey");
        let (v, walked) = truth_of(&p);
        check_shape(&v);
        assert_eq!((v["doors"].as_array().unwrap().len(), v["spaces"].as_array().unwrap().len(), v["stairs"].as_array().unwrap().len()), (9, 10, 2));
        let mut w = walked.clone();
        w.sort();
        assert_eq!(w, ["d_diag", "d_g1", "d_g2", "d_g3", "d_thin", "d_u1", "d_u2"]);
        assert_eq!(ids(&v, "doors", |d| d["walked"] == false), ["w_g3", "d_closed"]);
        assert_eq!(ids(&v, "spaces", |s| s["visited"] == false), Vec::<String>::new());
        let kinds: Vec<&str> = v["doors"].as_array().unwrap().iter().map(|d| d["kind"].as_str().unwrap()).collect();
        for k in ["lintel", "full", "closed", "glass"] {
            assert!(kinds.contains(&k), "{k}");
        }
        let st = &v["stairs"][0];
        assert_eq!(st["id"], "st1");
        assert!((st["top"][2].as_f64().unwrap() - 3.05).abs() < 1e-9);
        assert_eq!(st["spaces"], serde_json::json!(["hall", "landing"]));
        assert_eq!(v["stairs"][1]["spaces"], serde_json::json!(["g3", "stage"]));
    }

    /// 100 Hz, strictly increasing, scanner 1.2–1.5 m above the walking surface, also on the stair and the ramp.
    #[test]
    fn trajectory_is_100hz_and_follows_the_floor() {
        for name in ["tiny", "office", "two_storey"] {
            let p = prepared(name);
            let mut zmax = f64::MIN;
            for (i, w) in p.poses.windows(2).enumerate() {
                assert!((w[1].t - w[0].t - 0.01).abs() < 1e-9, "{name}: pose {i}");
                let q = w[1];
                let floor = p.world.floor_below(q.pos.x, q.pos.y, q.pos.z, 3.0).unwrap();
                let h = q.pos.z - floor;
                assert!((1.2..=1.5).contains(&h), "{name}: pose {i} at {:?}: {h:.3} m above the floor", q.pos);
                zmax = zmax.max(floor);
            }
            if name == "two_storey" {
                assert!((zmax - 3.05).abs() < 1e-6, "the walk reaches the upper floor: {zmax}");
            }
        }
    }

    fn tiny_with(edit: impl Fn(String) -> String) -> Prepared {
        let text = edit(builtin_scene("tiny").unwrap().to_string());
        Prepared::new(&text, "tiny-variant.toml").unwrap_or_else(|e| panic!("{e}"))
    }

    fn all_returns(p: &Prepared, opts: &SimOptions) -> Vec<Return> {
        let sc = p.scanner(opts).unwrap();
        p.returns(&sc, 0..p.total_rays(&sc))
    }

    fn with_artefacts(list: &str) -> SimOptions {
        SimOptions { artefacts: Artefacts::parse(&[list.to_string()]).unwrap(), ..SimOptions::default() }
    }

    /// Returns whose range differs by more than `gap` from the surface the
    /// ray really meets (recast from the scanner's position without noise):
    /// points floating in free space or behind a surface.
    fn off_surface(p: &Prepared, opts: &SimOptions, gap: f64) -> (usize, usize) {
        let sc = p.scanner(opts).unwrap();
        let rets = p.returns(&sc, 0..p.total_rays(&sc));
        let off = rets
            .iter()
            .filter(|r| {
                // the world is not drifted: take the drift off the point
                let o = sc.origin_at(&p.poses, r.t);
                let d = r.pos - sc.drift(r.t) - o;
                let hit = p.world.cast(o, d.unit(), r.t, sc.spec.range).map_or(f64::INFINITY, |h| h.t);
                (d.norm() - hit).abs() > gap
            })
            .count();
        (off, rets.len())
    }

    /// tiny with its partition at x = 3 (the rooms are no mirror images of
    /// each other) and a glass pane in it.
    fn glass_scene() -> Prepared {
        tiny_with(|t| {
            t.replace("[4.0, ", "[3.0, ").replace(
                "leaf = { angle = 90.0, hinge = \"start\", side = \"left\" }\n",
                "leaf = { angle = 90.0, hinge = \"start\", side = \"left\" }\n\n[[wall.opening]]\nid = \"glass\"\nkind = \"glass\"\nat = 3.2\nwidth = 0.8\nsill = 0.9\nheight = 1.0\n",
            )
        })
    }

    #[test]
    fn artefact_names_parse_and_unknown_ones_are_refused() {
        let a = Artefacts::parse(&["sparse-floor,ghosts".into()]).unwrap();
        assert!(a.sparse_floor && a.ghosts && !a.mixed_pixels && !a.misregistration);
        assert_eq!(Artefacts::parse(&["all".into()]).unwrap(), Artefacts { sparse_floor: true, mixed_pixels: true, misregistration: true, ghosts: true });
        let e = Artefacts::parse(&["mirror".into()]).unwrap_err();
        assert!(e.contains("mirror") && e.contains("ghosts"), "{e}");
    }

    /// `sparse-floor` thins the floor seen at grazing angles (far from the
    /// scanner) and leaves the floor below it and the walls alone.
    #[test]
    fn sparse_floor_thins_the_grazing_floor_only() {
        let p = prepared("tiny");
        let count = |opts: &SimOptions| {
            let sc = p.scanner(opts).unwrap();
            let rets = p.returns(&sc, 0..p.total_rays(&sc));
            let far = |r: &Return| {
                let o = sc.origin_at(&p.poses, r.t);
                r.surface == Surface::Floor && (r.pos.x - o.x).hypot(r.pos.y - o.y) > 3.0
            };
            let near = |r: &Return| {
                let o = sc.origin_at(&p.poses, r.t);
                r.surface == Surface::Floor && (r.pos.x - o.x).hypot(r.pos.y - o.y) < 0.5
            };
            let walls = rets.iter().filter(|r| r.surface == Surface::Wall).count();
            (rets.iter().filter(|r| far(r)).count(), rets.iter().filter(|r| near(r)).count(), walls)
        };
        let (far0, near0, w0) = count(&SimOptions::default());
        let (far1, near1, w1) = count(&with_artefacts("sparse-floor"));
        // beyond 3 m the incidence is below 24°: kept at most (0.41 / 0.5)² = 0.67, less further out
        assert!(far0 > 500 && (far1 as f64) < 0.6 * far0 as f64, "far floor {far0} → {far1}");
        assert_eq!(near1, near0, "the floor under the scanner is seen steeply");
        assert_eq!(w1, w0, "walls are not thinned");
    }

    /// `mixed-pixels` puts returns in free space at depth edges (door frames, wall ends); without it only the noise moves them.
    #[test]
    fn mixed_pixels_float_between_edges() {
        let p = prepared("tiny");
        let (off0, n0) = off_surface(&p, &SimOptions::default(), 0.15);
        let (off1, _) = off_surface(&p, &with_artefacts("mixed-pixels"), 0.15);
        // without it, a few returns at grazing incidence (0.3 %)
        assert!(off0 * 200 < n0, "{off0} of {n0} off their surface without the artefact");
        assert!(off1 > 5 * off0 && off1 * 20 < n0, "{off1} of {n0} mixed (without: {off0})");
    }

    /// `misregistration` shifts the second half of the scan (points and
    /// trajectory alike) by 3 cm horizontally, and nothing before it.
    #[test]
    fn misregistration_steps_the_second_half() {
        let p = prepared("tiny");
        let a = p.scanner(&SimOptions::default()).unwrap();
        let b = p.scanner(&with_artefacts("misregistration")).unwrap();
        let half = p.duration() / 2.0;
        for t in [0.0, half * 0.5, half - 0.01] {
            assert_eq!(a.drift(t), b.drift(t));
        }
        for t in [half, half * 1.5, p.duration()] {
            let d = b.drift(t) - a.drift(t);
            assert!((d.x.hypot(d.y) - scan::MISREGISTRATION).abs() < 1e-12 && d.z == 0.0, "{d:?}");
        }
    }

    /// `ghosts`: a ray square onto the glass pane is reflected about a
    /// third of the time and then lies behind the pane at the mirror image
    /// of the wall behind the scanner; the others go through to the next
    /// room's wall. Without the artefact every one goes through.
    #[test]
    fn ghosts_lie_behind_glass() {
        let p = glass_scene();
        // in room a (x 0..3), level with the pane (x = 3, y 2.8..3.6, z 0.9..1.9), looking at it
        let (o, d) = (v3(1.5, 3.2, 1.4), v3(1.0, 0.0, 0.0));
        // mirror image of room a's end wall face (x = 0.15): 3 + (3 - 0.15); room b's end wall face: 7.85
        let (ghost_x, through_x) = (5.85, 7.85);
        let count = |opts: &SimOptions| {
            let sc = p.scanner(opts).unwrap();
            let xs: Vec<f64> = (0..2000u64).filter_map(|k| sc.measure(&p.world, o, d, 0.0, k)).map(|(q, _, _)| q.x).collect();
            let near = |x0: f64| xs.iter().filter(|x| (*x - x0).abs() < 0.1).count();
            (near(ghost_x), near(through_x), xs.len())
        };
        let (g0, t0, n0) = count(&SimOptions::default());
        assert_eq!((g0, t0), (0, n0), "without ghosts every ray goes through");
        let (g1, t1, n1) = count(&with_artefacts("ghosts"));
        assert_eq!(g1 + t1, n1);
        let share = g1 as f64 / n1 as f64;
        assert!((share - scan::GHOST_SHARE).abs() < 0.05, "{g1} ghosts of {n1}");
        // the plain scene has no glass: no ghosts, the same cloud
        let plain = prepared("tiny");
        let (a, b) = (plain.scanner(&SimOptions::default()).unwrap(), plain.scanner(&with_artefacts("ghosts")).unwrap());
        let n = plain.total_rays(&a).min(200_000);
        let pa: Vec<V3> = plain.returns(&a, 0..n).iter().map(|r| r.pos).collect();
        let pb: Vec<V3> = plain.returns(&b, 0..n).iter().map(|r| r.pos).collect();
        assert_eq!(pa, pb);
    }

    /// A glass pane in the partition returns nothing, though the rooms on both sides are scanned.
    #[test]
    fn glass_gives_no_returns() {
        let p = tiny_with(|t| {
            t.replace(
                "leaf = { angle = 90.0, hinge = \"start\", side = \"left\" }\n",
                "leaf = { angle = 90.0, hinge = \"start\", side = \"left\" }\n\n[[wall.opening]]\nid = \"glass\"\nkind = \"glass\"\nat = 3.2\nwidth = 0.8\nsill = 0.9\nheight = 1.0\n",
            )
        });
        let rets = all_returns(&p, &SimOptions::default());
        assert!(rets.len() > 50_000);
        // the pane: x = 4 ± 0.075, y 2.8..3.6, z 0.9..1.9; keep 8 cm clear of the jambs (noise)
        let inside = |q: V3| (q.x - 4.0).abs() < 0.075 + 0.03 && q.y > 2.88 && q.y < 3.52 && q.z > 0.98 && q.z < 1.82;
        let n = rets.iter().filter(|r| inside(r.pos)).count();
        assert_eq!(n, 0, "{n} returns on the glass pane");
        // the wall right next to the pane is hit
        let beside = |q: V3| (q.x - 4.0).abs() < 0.075 + 0.03 && q.y > 3.7 && q.y < 3.9 && q.z > 0.98 && q.z < 1.82;
        assert!(rets.iter().filter(|r| beside(r.pos)).count() > 20);
    }

    /// A room never entered behind a closed door has no points; with the door open and walked, both faces of the partition are hit.
    #[test]
    fn occlusion() {
        let closed = tiny_with(|t| {
            t.replace("kind = \"lintel\"\nleaf = { angle = 90.0, hinge = \"start\", side = \"left\" }\n", "kind = \"closed\"\n")
                .replace("waypoints = [[1.2, 1.0], [2.5, 2.2], [5.5, 2.0], [6.8, 1.2], [7.0, 2.5]]", "waypoints = [[1.2, 1.0], [2.5, 2.2], [3.0, 3.0], [1.0, 3.2]]")
        });
        let rets = all_returns(&closed, &SimOptions::default());
        assert!(rets.len() > 30_000);
        let beyond = rets.iter().filter(|r| r.pos.x > 4.0 + 0.075 + 0.08).count();
        assert_eq!(beyond, 0, "{beyond} points in the room never entered");
        // only the west face of the partition is seen
        let east_face = rets.iter().filter(|r| (r.pos.x - 4.075).abs() < 0.04 && r.pos.z > 0.3 && r.pos.z < 2.3).count();
        let west_face = rets.iter().filter(|r| (r.pos.x - 3.925).abs() < 0.04 && r.pos.z > 0.3 && r.pos.z < 2.3).count();
        assert!(west_face > 2000 && east_face < west_face / 50, "west {west_face} east {east_face}");

        let open = prepared("tiny");
        let rets = all_returns(&open, &SimOptions::default());
        let east_face = rets.iter().filter(|r| (r.pos.x - 4.075).abs() < 0.04 && r.pos.z > 0.3 && r.pos.z < 2.3 && (r.pos.y - 2.0).abs() > 0.6).count();
        let far_wall = rets.iter().filter(|r| (r.pos.x - 7.85).abs() < 0.05).count();
        assert!(east_face > 1000 && far_wall > 1000, "east face {east_face}, far wall {far_wall}");
        // every return is stamped with a time inside the scan, and the lamp/furniture surfaces exist
        let dur = open.duration();
        assert!(rets.iter().all(|r| r.t >= 0.0 && r.t <= dur));
        assert!(rets.iter().any(|r| r.surface == Surface::Furniture));
    }

    /// The LAZ file reads back with the las crate: count, mm-precision coordinates at a large origin, GPS times.
    #[test]
    fn laz_and_las_read_back_at_the_origin() {
        let text = format!("origin = [85000.0, 446000.0, 2.0]\n{}", builtin_scene("tiny").unwrap());
        let dir = tmp("laz");
        let scene = dir.join("tiny.toml");
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(&scene, &text).unwrap();
        let opts = SimOptions { points_per_second: Some(6000), ..Default::default() };
        let rep = simulate_file(&scene, &dir.join("out"), &opts).unwrap();
        assert!(rep.points > 20_000 && rep.points < 300_000, "{}", rep.points);
        assert_eq!(rep.cloud.file_name().unwrap(), "cloud.laz");
        let mut r = las::Reader::from_path(&rep.cloud).unwrap();
        let h = r.header().clone();
        let data = r.read_all().unwrap();
        assert_eq!(h.version(), las::Version::new(1, 4));
        assert_eq!(h.number_of_points(), rep.points);
        assert_eq!(h.transforms().x.scale, 0.001);
        assert!((h.transforms().x.offset - 85_000.0).abs() < 3.0);
        let t0 = 302_400.0;
        let mut n = 0u64;
        let mut last_t = 0.0;
        for p in data.points() {
            let p = p.unwrap();
            assert!(p.x > 85_000.0 - 0.5 && p.x < 85_008.5 && p.y > 446_000.0 - 0.5 && p.y < 446_004.5, "{} {}", p.x, p.y);
            assert!(p.z > 2.0 - 0.5 && p.z < 2.0 + 3.0);
            // coordinates on the 1 mm grid of the offset
            let mm = (p.x - h.transforms().x.offset) * 1000.0;
            assert!((mm - mm.round()).abs() < 1e-3, "{}", p.x);
            let t = p.gps_time.unwrap();
            assert!(t >= t0 && t <= t0 + rep.seconds + 1e-6 && t >= last_t);
            last_t = t;
            n += 1;
        }
        assert_eq!(n, rep.points);
        // the trajectory: GeoSLAM header, 100 Hz, at the origin
        let traj = std::fs::read_to_string(&rep.trajectory).unwrap();
        let mut lines = traj.lines();
        assert_eq!(lines.next().unwrap(), "%time x y z q0 q1 q2 q3");
        let rows: Vec<Vec<f64>> = lines.map(|l| l.split(' ').map(|x| x.parse().unwrap()).collect()).collect();
        assert_eq!(rows.len(), rep.poses);
        for w in rows.windows(2) {
            assert!((w[1][0] - w[0][0] - 0.01).abs() < 2e-6);
            assert_eq!(w[0].len(), 8);
        }
        assert!(rows.iter().all(|r| r[1] > 85_000.0 && r[2] > 446_000.0 && r[3] > 2.0 + 1.1));
        let truth: Value = serde_json::from_str(&std::fs::read_to_string(&rep.truth).unwrap()).unwrap();
        assert_eq!(truth["doors"][0]["center"], serde_json::json!([85_004.0, 446_002.0, 2.0]));
        assert_eq!(rep.walked_doors, vec!["d1"]);

        // LAS 1.2 + CSV
        let opts = SimOptions { points_per_second: Some(3000), format: CloudFormat::Las, trajectory_format: TrajectoryFormat::Csv, ..Default::default() };
        let rep = simulate_file(&scene, &dir.join("las"), &opts).unwrap();
        assert_eq!(rep.cloud.file_name().unwrap(), "cloud.las");
        let r = las::Reader::from_path(&rep.cloud).unwrap();
        assert_eq!(r.header().version(), las::Version::new(1, 2));
        assert_eq!(r.header().number_of_points(), rep.points);
        let traj = std::fs::read_to_string(&rep.trajectory).unwrap();
        assert!(traj.starts_with("time,x,y,z,qw,qx,qy,qz\n"));
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// The same seed gives the same cloud on one thread and on many.
    #[test]
    fn deterministic_across_threads() {
        let p = prepared("tiny");
        let sc = p.scanner(&SimOptions::default()).unwrap();
        let a = p.returns(&sc, 0..20_000);
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let b = pool.install(|| p.returns(&sc, 0..20_000));
        assert_eq!(a.len(), b.len());
        assert!(a.iter().zip(&b).all(|(x, y)| x.pos == y.pos && x.t == y.t));
    }

    /// Noise: returns from a wall scatter about it with σ ≈ the configured noise.
    #[test]
    fn range_noise_matches_sigma() {
        let p = prepared("tiny");
        let rets = all_returns(&p, &SimOptions { points_per_second: Some(4000), ..Default::default() });
        // the west face of the west wall is at x = 0.15; use the middle of the wall
        let d: Vec<f64> = rets.iter().filter(|r| r.surface == Surface::Wall && (r.pos.x - 0.15).abs() < 0.1 && r.pos.y > 0.8 && r.pos.y < 3.2 && r.pos.z > 0.5 && r.pos.z < 2.0).map(|r| r.pos.x - 0.15).collect();
        assert!(d.len() > 500, "{}", d.len());
        let rms = (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt();
        // σ = 1.5 cm along the ray, plus up to 3 cm of slow drift
        assert!(rms > 0.008 && rms < 0.04, "{rms}");
    }

    fn err_of(text: &str) -> String {
        match Prepared::new(text, "x.toml") {
            Ok(_) => panic!("accepted"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn validation_names_the_element() {
        let tiny = builtin_scene("tiny").unwrap();
        let mut s = SceneFile::parse(tiny, "x.toml").unwrap();
        s.walls[3].thickness = 0.0;
        let e = s.validate("x.toml").unwrap_err().to_string();
        assert_eq!(e, "x.toml: wall[3]: thickness must be > 0");

        let e = err_of(&tiny.replace("at = 2.0", "at = 3.9"));
        assert!(e.contains("wall[4].opening[0]") && e.contains("outside"), "{e}");
        let e = err_of(&tiny.replace("size = [1.2, 0.6, 0.75]", "size = [1.2, -0.6, 0.75]"));
        assert!(e.starts_with("x.toml: furniture[0]: size"), "{e}");
        let e = err_of(&tiny.replace("storey = \"g\"\ncenter", "storey = \"h\"\ncenter"));
        assert!(e.contains("furniture[0]: unknown storey \"h\""), "{e}");
        let e = err_of(&tiny.replace("thickness = 0.15", "thicknes = 0.15"));
        assert!(e.contains("x.toml") && e.contains("thicknes"), "{e}");
        // walking through a wall, or out of the building, names the walk
        let e = err_of(&tiny.replace("[5.5, 2.0]", "[5.5, 0.5]").replace("[2.5, 2.2]", "[2.5, 0.5]"));
        assert!(e.starts_with("x.toml: walk: walks into wall[4]"), "{e}");
        let e = err_of(&tiny.replace("[7.0, 2.5]", "[9.0, 2.5]"));
        assert!(e.starts_with("x.toml: walk:"), "{e}");
        // through a closed door
        let e = err_of(&tiny.replace("kind = \"lintel\"\nleaf = { angle = 90.0, hinge = \"start\", side = \"left\" }\n", "kind = \"closed\"\n"));
        assert!(e.contains("walk") && e.contains("wall[4]"), "{e}");
        assert!(matches!(simulate_builtin("nope", "/nonexistent".as_ref(), &SimOptions::default()), Err(SimError::UnknownScene(_))));
    }

    /// In two_storey the person walking through the hall is hit at different places over time, and the low lamps are seen.
    #[test]
    fn person_moves_and_lamps_are_seen() {
        let p = prepared("two_storey");
        let sc = p.scanner(&SimOptions::default()).unwrap();
        let per_s = sc.rays_per_second() as u64;
        let rets = p.returns(&sc, 0..40 * per_s);
        let person: Vec<&Return> = rets.iter().filter(|r| r.surface == Surface::Person).collect();
        assert!(person.len() > 200, "{}", person.len());
        // early and late hits of the person are metres apart along the hall
        let early = person.iter().filter(|r| r.t < 10.0).map(|r| r.pos.x).sum::<f64>() / person.iter().filter(|r| r.t < 10.0).count().max(1) as f64;
        let late = person.iter().filter(|r| r.t > 28.0).map(|r| r.pos.x).sum::<f64>() / person.iter().filter(|r| r.t > 28.0).count().max(1) as f64;
        assert!((late - early).abs() > 2.0, "person at x {early:.2} then {late:.2}");
        assert!(person.iter().all(|r| (r.pos.y - 6.5).abs() < 0.5 && r.pos.z < 1.9));
        assert!(rets.iter().filter(|r| r.surface == Surface::Lamp).count() > 100);
    }

    /// The built-in scenes stay demo-sized at their default options.
    #[test]
    fn builtin_scene_sizes() {
        for (name, lo, hi) in [("tiny", 50_000u64, 300_000u64), ("office", 500_000, 2_000_000), ("two_storey", 500_000, 2_000_000)] {
            let p = prepared(name);
            let sc = p.scanner(&SimOptions::default()).unwrap();
            let n = p.total_rays(&sc);
            assert!(n >= lo && n <= hi, "{name}: {n} rays");
        }
        // the option overrides the scene
        let p = prepared("tiny");
        let sc = p.scanner(&SimOptions { points_per_second: Some(43_200), ..Default::default() }).unwrap();
        assert_eq!(sc.per_line, 1080);
    }

    #[test]
    fn builtins_are_embedded() {
        for n in ["tiny", "office", "two_storey"] {
            assert!(builtin_scene(n).unwrap().contains("[walk]"));
        }
        assert!(builtin_scene("x").is_none());
        let _ = v3(0.0, 0.0, 0.0);
    }
}
