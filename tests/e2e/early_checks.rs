//! Early input checks (issue 11): bad inputs are refused before the first
//! COPY row, with a message naming the problem, and leave no dataset and no
//! orphan partition.

use crate::common;
use common::*;
use std::io::{Seek, SeekFrom, Write};
use std::process::Command;

/// No dataset row and no partition table of any dataset.
fn nothing_left(db: &ScratchDb) {
    assert!(run(&db.url, &["datasets", "list"]).status.success());
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.dataset"), "0", "no dataset row");
    assert_eq!(db.scalar("SELECT count(*) FROM pg_tables WHERE schemaname = 'indoor' AND tablename ~ '_p[0-9]+$'"), "0", "no orphan partition");
}

fn refused(out: &std::process::Output, needles: &[&str]) -> String {
    let e = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!out.status.success(), "should fail: {e}");
    assert!(!e.contains("panicked"), "{e}");
    for n in needles {
        assert!(e.contains(n), "error should mention {n:?}: {e}");
    }
    assert!(!e.contains("points/s") && !e.contains("stages:"), "refused before loading: {e}");
    e
}

#[test]
fn a_nan_header_bound_is_refused() {
    let db = ScratchDb::new("nanbounds");
    let dir = temp_dir("nanbounds");
    let (cloud, traj, _) = small_scan(&dir, [0.0, 0.0]);
    // LAS 1.2 header: min x is the f64 at byte 187.
    let mut f = std::fs::OpenOptions::new().write(true).open(&cloud).unwrap();
    f.seek(SeekFrom::Start(187)).unwrap();
    f.write_all(&f64::NAN.to_le_bytes()).unwrap();
    drop(f);
    let out = run(&db.url, &["ingest", cloud.to_str().unwrap(), "--trajectory", traj.to_str().unwrap(), "--dataset", "nan"]);
    refused(&out, &["room.las", "bounds are not usable", "NaN"]);
    nothing_left(&db);
}

#[test]
fn a_trajectory_in_another_frame_or_a_stray_sample_is_refused() {
    let db = ScratchDb::new("trajframe");
    let dir = temp_dir("trajframe");
    let (cloud, _, _) = small_scan(&dir, [85000.0, 446000.0]);
    let c = cloud.to_str().unwrap();
    // The whole walk in the scanner's local frame while the cloud is in EPSG:28992 coordinates.
    let local = dir.join("local.txt");
    write_trajectory(&local, &(0..=100).map(|i| [1000.0 + i as f64 * 0.1, 0.5 + i as f64 * 0.03, 1.5, 1.3]).collect::<Vec<_>>());
    let out = run(&db.url, &["ingest", c, "--trajectory", local.to_str().unwrap(), "--dataset", "frame", "--srid", "28992"]);
    refused(&out, &["local.txt", "sample 0", "outside the cloud's bounds", "another frame"]);
    // One broken sample 10 km away (it would densify into millions of voxels).
    let stray = dir.join("stray.txt");
    let mut s: Vec<[f64; 4]> = (0..=100).map(|i| [1000.0 + i as f64 * 0.1, 85000.5 + i as f64 * 0.03, 446001.5, 1.3]).collect();
    s[57][1] += 10_000.0;
    write_trajectory(&stray, &s);
    let out = run(&db.url, &["ingest", c, "--trajectory", stray.to_str().unwrap(), "--dataset", "stray", "--srid", "28992"]);
    refused(&out, &["stray.txt", "sample 57", "t = 1005.700"]);
    nothing_left(&db);
}

#[test]
fn a_byte_order_mark_before_the_trajectory_header_is_ignored() {
    let db = ScratchDb::new("bom");
    let dir = temp_dir("bom");
    let (cloud, traj, _) = small_scan(&dir, [0.0, 0.0]);
    let text = std::fs::read_to_string(&traj).unwrap();
    let bom = dir.join("bom.txt");
    std::fs::write(&bom, format!("\u{feff}{text}")).unwrap();
    let out = run(&db.url, &["ingest", cloud.to_str().unwrap(), "--trajectory", bom.to_str().unwrap(), "--dataset", "bom", "--load-only"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.trajectory"), "101", "every sample, the header recognised");
}

/// Nothing was read into the database: the refusal came before the point stream.
fn before_the_stream(e: &str) {
    assert!(!e.contains("read: started"), "refused before the first COPY row: {e}");
}

/// A trajectory of `small_scan`'s walk on another clock (shifted by `dt` s).
fn shifted_trajectory(dir: &std::path::Path, dt: f64) -> std::path::PathBuf {
    let p = dir.join("shifted.txt");
    write_trajectory(&p, &(0..=100).map(|i| [1000.0 + dt + i as f64 * 0.1, 0.5 + i as f64 * 0.03, 1.5, 1.3]).collect::<Vec<_>>());
    p
}

#[test]
fn no_time_overlap_is_refused_before_the_stream_and_ignore_time_turns_the_time_filters_off() {
    let db = ScratchDb::new("timeoverlap");
    let dir = temp_dir("timeoverlap");
    let (cloud, _, n) = small_scan(&dir, [0.0, 0.0]);
    let c = cloud.to_str().unwrap();
    // The points' GPS times are 1000..1011 s; the trajectory's a day later (another clock).
    let traj = shifted_trajectory(&dir, 86_400.0);
    let t = traj.to_str().unwrap();
    let out = run(&db.url, &["ingest", c, "--trajectory", t, "--dataset", "late", "--load-only"]);
    let e = refused(&out, &["no time overlap", "shifted.txt", "87400.000", "--ignore-time"]);
    before_the_stream(&e);
    nothing_left(&db);

    // --ignore-time loads it, and the voxels get no times: neither time filter
    // (dynamic objects, seen from below) has anything to work on, in ingest or a later process.
    let out = run(&db.url, &["ingest", c, "--trajectory", t, "--dataset", "anyway", "--load-only", "--ignore-time"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.voxel WHERE t_first IS NOT NULL OR t_last IS NOT NULL"), "0", "no voxel times");
    assert!(db.scalar("SELECT count(*) FROM indoor.voxel").parse::<i64>().unwrap() > 100);
    // The raw points keep their GPS times.
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.point WHERE gps_time >= 1000"), n.to_string());
    // Without --ignore-time the same cloud and its own clock's walk get voxel times.
    let (_, own, _) = small_scan(&dir, [0.0, 0.0]);
    let out = run(&db.url, &["ingest", c, "--trajectory", own.to_str().unwrap(), "--dataset", "timed", "--load-only"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(
        db.scalar("SELECT count(*) FROM indoor.voxel v JOIN indoor.dataset d ON d.id = v.dataset_id WHERE d.name = 'timed' AND v.t_first >= 1000").parse::<i64>().unwrap() > 100
    );
}

/// `small_scan`'s cloud rewritten with CRS records: GeoTIFF keys (id, value) or a WKT (LAS 1.4).
fn with_crs(dir: &std::path::Path, name: &str, keys: &[(u16, u16)], wkt: Option<&str>) -> std::path::PathBuf {
    let (cloud, _, _) = small_scan(dir, [0.0, 0.0]);
    let mut reader = las::Reader::from_path(&cloud).unwrap();
    let d = reader.read_all().unwrap();
    let t: Vec<f64> = d.gps_time().unwrap().collect();
    let points: Vec<las::Point> = d
        .x()
        .zip(d.y())
        .zip(d.z())
        .zip(t)
        .map(|(((x, y), z), t)| las::Point { x, y, z, gps_time: Some(t), ..Default::default() })
        .collect();
    let mut b = las::Builder::from(if wkt.is_some() { (1, 4) } else { (1, 2) });
    b.point_format = las::point::Format::new(1).unwrap();
    b.transforms = *reader.header().transforms();
    if !keys.is_empty() {
        // GeoKeyDirectoryTag: version 1.1.0, the key count, then (key, location 0, count 1, value).
        let mut data: Vec<u16> = vec![1, 1, 0, keys.len() as u16];
        for (k, v) in keys {
            data.extend([*k, 0, 1, *v]);
        }
        let bytes = data.iter().flat_map(|v| v.to_le_bytes()).collect();
        b.vlrs.push(las::Vlr { user_id: "LASF_Projection".into(), record_id: 34735, description: "GeoKeyDirectoryTag".into(), data: bytes });
    }
    let mut header = b.into_header().unwrap();
    if let Some(w) = wkt {
        header.set_wkt_crs(w.as_bytes().to_vec()).unwrap();
    }
    let path = dir.join(format!("{name}.las"));
    let mut w = las::Writer::from_path(&path, header).unwrap();
    for p in points {
        w.write_point(p).unwrap();
    }
    w.close().unwrap();
    path
}

#[test]
fn crs_of_every_kind_is_used_or_refused_clearly() {
    let db = ScratchDb::new("crskinds");
    let dir = temp_dir("crskinds");
    let (_, traj, _) = small_scan(&dir, [0.0, 0.0]);
    let t = traj.to_str().unwrap();
    const WGS84: &str = r#"GEOGCS["WGS 84",DATUM["WGS_1984",SPHEROID["WGS 84",6378137,298.257223563,AUTHORITY["EPSG","7030"]],AUTHORITY["EPSG","6326"]],PRIMEM["Greenwich",0],UNIT["degree",0.0174532925199433],AUTHORITY["EPSG","4326"]]"#;
    let refusals: [(&str, &[(u16, u16)], Option<&str>, &[&str]); 6] = [
        // GTModelTypeGeoKey 2 (geographic), GeodeticCRSGeoKey 4326: degrees.
        ("geotiff_geographic", &[(1024, 2), (2048, 4326)], None, &["geographic only", "EPSG:4326", "degrees", "--srid"]),
        // A geodetic key alone, no model type.
        ("geotiff_geodetic_only", &[(2048, 4258)], None, &["geographic only", "EPSG:4258"]),
        // ProjectedCRSGeoKey user-defined.
        ("geotiff_user_defined", &[(1024, 1), (3072, 32767)], None, &["user-defined projected CRS", "--srid"]),
        // Geocentric.
        ("geotiff_geocentric", &[(1024, 3), (2048, 4978)], None, &["geocentric"]),
        // WKT 1 geographic.
        ("wkt_geographic", &[], Some(WGS84), &["geographic only", "WKT GEOGCS", "EPSG:4326"]),
        // WKT projected without any EPSG code.
        ("wkt_projected_no_code", &[], Some(r#"PROJCS["my grid",GEOGCS["x",DATUM["d",SPHEROID["s",6378137,298.25]]],PROJECTION["Transverse_Mercator"],UNIT["metre",1]]"#), &["without an EPSG code"]),
    ];
    for (name, keys, wkt, needles) in refusals {
        let cloud = with_crs(&dir, name, keys, wkt);
        let out = run(&db.url, &["ingest", cloud.to_str().unwrap(), "--trajectory", t, "--dataset", name, "--load-only"]);
        let mut all = vec![format!("{name}.las"), "the file's CRS is".to_string(), "projected CRS in metres".to_string()];
        all.extend(needles.iter().map(|s| s.to_string()));
        let e = refused(&out, &all.iter().map(String::as_str).collect::<Vec<_>>());
        before_the_stream(&e);
        nothing_left(&db);
    }
    // Usable kinds: a projected EPSG code (GeoTIFF or WKT), and --srid over a geographic file.
    let rd = with_crs(&dir, "geotiff_rd", &[(1024, 1), (3072, 28992)], None);
    let out = run(&db.url, &["ingest", rd.to_str().unwrap(), "--trajectory", t, "--dataset", "rd", "--load-only"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let wkt_rd = with_crs(&dir, "wkt_rd", &[], Some(r#"PROJCS["Amersfoort / RD New",GEOGCS["Amersfoort",DATUM["Amersfoort",SPHEROID["Bessel 1841",6377397.155,299.1528128]],AUTHORITY["EPSG","4289"]],PROJECTION["Oblique_Stereographic"],UNIT["metre",1],AUTHORITY["EPSG","28992"]]"#));
    let out = run(&db.url, &["ingest", wkt_rd.to_str().unwrap(), "--trajectory", t, "--dataset", "wkt_rd", "--load-only"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let geo = dir.join("geotiff_geographic.las");
    let out = run(&db.url, &["ingest", geo.to_str().unwrap(), "--trajectory", t, "--dataset", "overridden", "--load-only", "--srid", "28992"]);
    assert!(out.status.success(), "--srid says what the coordinates are: {}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(db.scalar("SELECT string_agg(name || ':' || srid, ',' ORDER BY name) FROM indoor.dataset"), "overridden:28992,rd:28992,wkt_rd:28992");
}

#[test]
fn a_peak_memory_estimate_above_max_memory_is_refused() {
    let db = ScratchDb::new("maxmem");
    let dir = temp_dir("maxmem");
    let (cloud, traj, _) = small_scan(&dir, [0.0, 0.0]);
    let (c, t) = (cloud.to_str().unwrap(), traj.to_str().unwrap());
    let out = run(&db.url, &["ingest", c, "--trajectory", t, "--dataset", "big", "--max-memory", "40MiB"]);
    let e = refused(&out, &["room.las", "estimated peak memory", "MiB", "above the limit of 40 MiB (--max-memory)", "voxels expected", "--voxel-size"]);
    before_the_stream(&e);
    nothing_left(&db);
    let out = run(&db.url, &["ingest", c, "--trajectory", t, "--dataset", "big", "--max-memory", "a lot"]);
    refused(&out, &["--max-memory", "a lot"]);
    nothing_left(&db);
    // Within the limit it loads (and the default limit, the available memory, lets it through).
    let out = run(&db.url, &["ingest", c, "--trajectory", t, "--dataset", "fits", "--load-only", "--max-memory", "4GiB"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = run(&db.url, &["ingest", c, "--trajectory", t, "--dataset", "default", "--load-only"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

/// `small_scan`'s room recorded over 55 s (1000..1055), and a trajectory file of
/// samples every 0.1 s over the spans `parts` (walking along the room).
fn slow_scan(dir: &std::path::Path) -> std::path::PathBuf {
    let mut pts = Vec::new();
    let mut t = 1000.0;
    for i in 0..200 {
        for j in 0..150 {
            pts.push([i as f64 * 0.02, j as f64 * 0.02, 0.0, t]);
            t += 55.0 / 55_000.0;
        }
    }
    for i in 0..200 {
        for k in 0..125 {
            pts.push([i as f64 * 0.02, 0.0, k as f64 * 0.02, t]);
            pts.push([i as f64 * 0.02, 3.0, k as f64 * 0.02, t]);
            t += 55.0 / 55_000.0;
        }
    }
    let cloud = dir.join("slow.las");
    write_las(&cloud, &pts);
    cloud
}

fn walk_over(dir: &std::path::Path, name: &str, parts: &[(f64, f64)]) -> std::path::PathBuf {
    let p = dir.join(name);
    let mut s = Vec::new();
    for &(a, b) in parts {
        let n = ((b - a) / 0.1).round() as usize;
        s.extend((0..=n).map(|i| {
            let t = a + i as f64 * 0.1;
            [t, 0.5 + (t - 1000.0) * 0.05, 1.5, 1.3]
        }));
    }
    write_trajectory(&p, &s);
    p
}

#[test]
fn a_trajectory_with_a_gap_covering_half_the_scan_or_two_poses_at_one_time_is_refused_before_the_stream() {
    let db = ScratchDb::new("trajcover");
    let dir = temp_dir("trajcover");
    let cloud = slow_scan(&dir);
    let c = cloud.to_str().unwrap();
    let ingest = |traj: &std::path::Path, name: &str, more: &[&str]| {
        let mut args = vec!["ingest", c, "--trajectory", traj.to_str().unwrap(), "--dataset", name, "--load-only"];
        args.extend_from_slice(more);
        run(&db.url, &args)
    };
    // The second half of the walk only.
    let half = walk_over(&dir, "half.txt", &[(1027.5, 1055.0)]);
    let e = refused(&ingest(&half, "half", &[]), &["half.txt", "spans 1027.500..1055.000 s", "of the scan has no trajectory", "--ignore-time"]);
    before_the_stream(&e);
    // Ten seconds with no sample in the middle of the scan.
    let gap = walk_over(&dir, "gap.txt", &[(1000.0, 1020.0), (1030.0, 1055.0)]);
    let e = refused(&ingest(&gap, "gap", &[]), &["gap.txt", "no sample from 1020.000 to 1030.000 s", "more than 5 s"]);
    before_the_stream(&e);
    // One time, two places.
    let rep = dir.join("rep.txt");
    write_trajectory(&rep, &[[1000.0, 0.5, 1.5, 1.3], [1000.1, 0.55, 1.5, 1.3], [1000.1, 1.5, 1.5, 1.3], [1055.0, 3.0, 1.5, 1.3]]);
    // (line 1 is the header.)
    refused(&ingest(&rep, "rep", &[]), &["rep.txt:4", "repeats the previous sample's at another place"]);
    nothing_left(&db);
    // The whole walk loads, and so does the gap with the time checks off.
    let whole = walk_over(&dir, "whole.txt", &[(1000.0, 1055.0)]);
    let out = ingest(&whole, "whole", &[]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = ingest(&gap, "gapped", &["--ignore-time"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.dataset"), "2");
}

#[test]
fn a_trajectory_in_millimetres_or_with_x_and_y_swapped_is_refused_saying_so() {
    let db = ScratchDb::new("trajunits");
    let dir = temp_dir("trajunits");
    let (cloud, _, _) = small_scan(&dir, [0.0, 0.0]);
    // small_scan's own walk (x 0.5..3.5, y 1.5, z 1.3 m) written in millimetres.
    let mm = dir.join("mm.txt");
    write_trajectory(&mm, &(0..=100).map(|i| [1000.0 + i as f64 * 0.1, 500.0 + i as f64 * 30.0, 1500.0, 1300.0]).collect::<Vec<_>>());
    let out = run(&db.url, &["ingest", cloud.to_str().unwrap(), "--trajectory", mm.to_str().unwrap(), "--dataset", "mm"]);
    refused(&out, &["mm.txt", "outside the cloud's bounds", "divided by 1000", "millimetres"]);
    // In a projected CRS the same walk with its x and y columns swapped.
    let (cloud, _, _) = small_scan(&dir, [85000.0, 446000.0]);
    let yx = dir.join("yx.txt");
    write_trajectory(&yx, &(0..=100).map(|i| [1000.0 + i as f64 * 0.1, 446001.5, 85000.5 + i as f64 * 0.03, 1.3]).collect::<Vec<_>>());
    let out = run(&db.url, &["ingest", cloud.to_str().unwrap(), "--trajectory", yx.to_str().unwrap(), "--dataset", "yx", "--srid", "28992"]);
    refused(&out, &["yx.txt", "x and y swapped"]);
    nothing_left(&db);
}

#[test]
fn a_two_gigabyte_file_of_random_bytes_as_trajectory_is_refused_in_little_memory() {
    let db = ScratchDb::new("trajbinary");
    let dir = temp_dir("trajbinary");
    let (cloud, _, _) = small_scan(&dir, [0.0, 0.0]);
    // 4 MiB of random bytes, then a sparse tail to 2 GiB (no disk used for it).
    let junk = dir.join("junk.bin");
    let mut f = std::fs::File::create(&junk).unwrap();
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut block = vec![0u8; 4 << 20];
    for b in block.chunks_mut(8) {
        x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = x;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        b.copy_from_slice(&(z ^ (z >> 31)).to_le_bytes()[..b.len()]);
    }
    f.write_all(&block).unwrap();
    f.set_len(2 << 30).unwrap();
    drop(f);
    let out = Command::new(bin())
        .env("DATABASE_URL", &db.url)
        .env("NO_COLOR", "1")
        .env("INDOORLOAD_LOG", "indoorload=debug")
        .args(["ingest", cloud.to_str().unwrap(), "--trajectory", junk.to_str().unwrap(), "--dataset", "junk"])
        .output()
        .expect("binary runs");
    let e = refused(&out, &["junk.bin:1", "not a trajectory text file"]);
    before_the_stream(&e);
    let peak: u64 = e
        .lines()
        .find_map(|l| l.split("peak memory: ").nth(1))
        .and_then(|v| v.trim_end_matches(" MiB").trim().parse().ok())
        .unwrap_or_else(|| panic!("no peak memory in the debug log: {e}"));
    assert!(peak < 200, "peak memory {peak} MiB while refusing a 2 GiB file");
    nothing_left(&db);
}
