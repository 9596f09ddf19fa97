//! The raw cloud as pgpointcloud patches (issue 13), against a real PostGIS
//! with pgpointcloud: the patch WKB written by Rust read by pgpointcloud
//! (`PC_AsText`, `PC_Explode`, `PC_Summary`), the `indoor.point` view, the
//! envelope index, and the migration that converts per-point datasets.

use crate::common;
use common::*;
use indoorload::db::pcpatch::{self, PatchColumns, PatchFormat};
use std::path::Path;

fn ok(out: &std::process::Output) {
    assert!(out.status.success(), "failed: {}\n{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
}

/// (x, y, z, t, intensity, class) of a LAS 1.4 point-format-6 file at 1 mm.
type Pt = ([f64; 3], f64, u16, u8);

fn write_las6(path: &Path, pts: &[Pt]) {
    let mut b = las::Builder::from((1, 4));
    b.point_format = las::point::Format::new(6).unwrap();
    b.transforms = las::Vector {
        x: las::Transform { scale: 0.001, offset: 85000.0 },
        y: las::Transform { scale: 0.001, offset: 446000.0 },
        z: las::Transform { scale: 0.001, offset: 0.0 },
    };
    let mut w = las::Writer::from_path(path, b.into_header().unwrap()).unwrap();
    for (p, t, i, c) in pts {
        let c = las::point::Classification::new(*c).unwrap();
        w.write_point(las::Point { x: p[0], y: p[1], z: p[2], gps_time: Some(*t), intensity: *i, classification: c, ..Default::default() }).unwrap();
    }
    w.close().unwrap();
}

/// A walk past two walls and a floor, revisited (so blocks get several patches).
fn scan(n: usize) -> Vec<Pt> {
    let mut s: u64 = 0x2545f4914f6cdd1d;
    let mut rnd = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|i| {
            let (u, v) = (rnd(), rnd());
            let walk = (i % (n / 2)) as f64 / (n / 2) as f64 * 6.0;
            let p = match i % 3 {
                0 => [walk + u, v * 3.0, 0.0],
                1 => [walk + u, 0.0, v * 2.6],
                _ => [walk + u, 3.0, v * 2.6],
            };
            // Round to the file's 1 mm so the expected values are the stored ones.
            let r = |x: f64| (x * 1000.0).round() / 1000.0;
            ([85000.0 + r(p[0] + 10.0), 446000.0 + r(p[1] + 20.0), r(p[2])], 300_000.0 + i as f64 / 43_200.0, (rnd() * 4000.0) as u16, [2u8, 6, 1][i % 3])
        })
        .collect()
}

#[test]
fn points_load_as_patches_that_pgpointcloud_reads_exactly() {
    let db = ScratchDb::new("patches");
    let dir = temp_dir("patches");
    let pts = scan(20_000);
    let las = dir.join("walk.las");
    write_las6(&las, &pts);
    // The block layout (the default).
    ok(&run(&db.url, &["ingest", las.to_str().unwrap(), "--dataset", "walk", "--srid", "28992", "--load-only"]));

    // Patches, each a dimensional pcpatch of the dataset's format, covering every point once.
    assert_eq!(db.scalar("SELECT params->'points'->>'layout' FROM indoor.dataset"), "block");
    let n_patches: usize = db.scalar("SELECT count(*) FROM indoor.point_patch").parse().unwrap();
    assert!((10..=200).contains(&n_patches), "{n_patches} patches");
    assert_eq!(db.scalar("SELECT sum(PC_NumPoints(pa)) FROM indoor.point_patch"), "20000");
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.point_patch WHERE PC_NumPoints(pa) <> n_points"), "0");
    assert_eq!(db.scalar("SELECT string_agg(DISTINCT PC_Summary(pa)::json->>'compr', ',') FROM indoor.point_patch"), "dimensional");
    assert_eq!(db.scalar("SELECT string_agg(DISTINCT f.srid::text, ',') FROM indoor.point_patch p JOIN pointcloud_formats f ON f.pcid = PC_PCId(p.pa)"), "28992");

    // The view: every point with its exact file values (1 mm coordinates, full GPS time).
    let rows = db.query(
        "SELECT round(ST_X(geom) * 1000)::bigint, round(ST_Y(geom) * 1000)::bigint, round(ST_Z(geom) * 1000)::bigint, gps_time, intensity, classification, ST_SRID(geom), id
         FROM indoor.point WHERE dataset_id = (SELECT id FROM indoor.dataset WHERE name = 'walk') ORDER BY gps_time",
    );
    assert_eq!(rows.len(), pts.len());
    let mut ids = Vec::new();
    for (r, (p, t, i, c)) in rows.iter().zip(&pts) {
        let f: Vec<&str> = r.split('|').collect();
        let mm = |k: usize| (p[k] * 1000.0).round() as i64;
        assert_eq!([f[0], f[1], f[2]].map(|s| s.parse::<i64>().unwrap()), [mm(0), mm(1), mm(2)], "{r}");
        assert_eq!(f[3].parse::<f64>().unwrap(), *t, "{r}");
        assert_eq!((f[4].parse::<u16>().unwrap(), f[5].parse::<u8>().unwrap(), f[6]), (*i, *c, "28992"));
        ids.push(f[7].parse::<i64>().unwrap());
    }
    ids.sort_unstable();
    assert_eq!(ids, (0..pts.len() as i64).collect::<Vec<_>>(), "ids are 0..n, each once");

    // PC_Get of a patch's first point (full precision) is the view's (PC_Explode) point.
    let first = db.scalar("SELECT array_to_string(PC_Get(PC_PointN(pa, 1)), ',') FROM indoor.point_patch WHERE id = 0 AND dataset_id = 1");
    let v = db.scalar(
        "SELECT ST_X(geom) || ',' || ST_Y(geom) || ',' || ST_Z(geom) || ',' || gps_time || ',' || intensity || ',' || classification
         FROM indoor.point WHERE dataset_id = 1 AND id = (SELECT first_point FROM indoor.point_patch WHERE id = 0 AND dataset_id = 1)",
    );
    assert_eq!(first, v);

    // Patches are spatially compact: a 1 m block layout gives envelopes of at most ~1 m.
    let max_edge: f64 = db
        .scalar("SELECT max(greatest(ST_XMax(e) - ST_XMin(e), ST_YMax(e) - ST_YMin(e))) FROM (SELECT PC_EnvelopeGeometry(pa) e FROM indoor.point_patch) s")
        .parse()
        .unwrap();
    assert!(max_edge <= 1.0, "{max_edge}");

    // The envelope index exists on the partition and serves points_near; the
    // answer equals the brute-force one from the view.
    let idx = db.scalar("SELECT indexdef FROM pg_indexes WHERE schemaname = 'indoor' AND tablename LIKE 'point_patch_p%' AND indexdef LIKE '%gist%'");
    assert!(idx.to_lowercase().contains("pc_envelopegeometry(pa)"), "{idx}");
    let near = db.scalar("SELECT count(*) FROM indoor.points_near('walk', ST_MakePoint(85013.0, 446021.5), 0.5)");
    let brute = db.scalar("SELECT count(*) FROM indoor.point WHERE dataset_id = 1 AND ST_DWithin(geom, ST_SetSRID(ST_MakePoint(85013.0, 446021.5), 28992), 0.5)");
    assert_eq!(near, brute);
    assert!(near.parse::<i64>().unwrap() > 100, "{near}");
    let plan = db.query("SET enable_seqscan = off; EXPLAIN SELECT * FROM indoor.point_patch WHERE PC_EnvelopeGeometry(pa) && ST_MakeEnvelope(85010, 446020, 85011, 446021, 28992)").join("\n");
    assert!(plan.contains("Index Scan") || plan.contains("Bitmap"), "{plan}");

    // Dropping the dataset drops its patches; the format stays for the next load.
    ok(&run(&db.url, &["datasets", "drop", "walk"]));
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.point_patch"), "0");
    assert_eq!(db.scalar("SELECT count(*) FROM pg_tables WHERE tablename LIKE 'point_patch_p%'"), "0");

    // Time slices: 2000 consecutive points a patch, ids in file order.
    let cfg = dir.join("time.toml");
    std::fs::write(&cfg, "[points]\nlayout = \"time\"\n").unwrap();
    ok(&run(&db.url, &["ingest", las.to_str().unwrap(), "--dataset", "walk", "--srid", "28992", "--load-only", "--config", cfg.to_str().unwrap()]));
    assert_eq!(db.scalar("SELECT string_agg(n_points::text, ',' ORDER BY id) FROM indoor.point_patch"), vec!["2000"; 10].join(","));
    let first = db.scalar("SELECT gps_time FROM indoor.point WHERE id = 4321");
    assert_eq!(first.parse::<f64>().unwrap(), pts[4321].1);
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.points_near('walk', ST_MakePoint(85013.0, 446021.5), 0.5)"), near);
}

#[test]
fn patch_wkb_written_in_rust_is_what_pc_astext_and_pc_explode_read() {
    let db = ScratchDb::new("wkb");
    ok(&run(&db.url, &["datasets", "list"])); // migrates
    let f = PatchFormat { scale: [0.001, 0.001, 0.0005], offset: [85000.0, 446000.0, -1.0] };
    let pcid: u32 = db.scalar(&format!("SELECT indoor.point_format(28992, $x${}$x$)", f.schema_xml())).parse().unwrap();
    // Registering the same format again gives the same pcid.
    assert_eq!(db.scalar(&format!("SELECT indoor.point_format(28992, $x${}$x$)", f.schema_xml())), pcid.to_string());
    let mut c = PatchColumns::default();
    let pts = [
        ([85001.234, 446002.5, 1.25], 302400.123456789, 300u16, 2u8),
        ([84999.999, 446000.001, -0.9995], 302400.25, 65535, 2),
        ([85010.0, 446003.75, 2.5], f64::NAN, 0, 7),
    ];
    for (p, t, i, k) in pts {
        c.push(f.quantize(p), t, i, k);
    }
    // PC_AsText prints 6 significant digits; PC_Get gives the full doubles.
    let expect_text = "[85001.2,446002,1.25,302400,300,2],[85000,446000,-0.9995,302400,65535,2],[85010,446004,2.5,nan,0,7]";
    let expect_get = ["85001.234,446002.5,1.25,302400.123456789,300,2", "84999.999,446000.001,-0.9995,302400.25,65535,2", "85010,446003.75,2.5,NaN,0,7"];
    for dimensional in [false, true] {
        let mut wkb = Vec::new();
        if dimensional {
            pcpatch::encode_dimensional(pcid, &c, &mut wkb);
        } else {
            pcpatch::encode_uncompressed(pcid, &c, &mut wkb);
        }
        let mut hex = Vec::new();
        pcpatch::push_hex(&mut hex, &wkb);
        let hex = String::from_utf8(hex).unwrap();
        let text = db.scalar(&format!("SELECT PC_AsText('{hex}'::pcpatch)"));
        assert_eq!(text, format!("{{\"pcid\":{pcid},\"pts\":[{expect_text}]}}"), "dimensional = {dimensional}");
        let exploded = db.query(&format!("SELECT array_to_string(PC_Get(pt), ',') FROM PC_Explode('{hex}'::pcpatch) pt"));
        assert_eq!(exploded, expect_get, "dimensional = {dimensional}");
        // Stored dimensional either way: the format says so and the server compresses an uncompressed patch.
        assert_eq!(db.scalar(&format!("SELECT PC_Compression('{hex}'::pcpatch)")), "1");
        // What the server hands back (pcpatch_out) decodes to the same columns.
        let back = db.scalar(&format!("SELECT '{hex}'::pcpatch::text"));
        let mut bytes = Vec::new();
        pcpatch::parse_hex(back.as_bytes(), &mut bytes).unwrap();
        let (id, got) = pcpatch::decode(&bytes).unwrap();
        assert_eq!(id, pcid);
        assert_eq!((got.x.clone(), got.intensity.clone(), got.class.clone()), (c.x.clone(), c.intensity.clone(), c.class.clone()));
        assert_eq!(got.t[..2], c.t[..2]);
        assert!(got.t[2].is_nan());
    }
    // pgpointcloud's own compressor (zlib, RLE, sigbits as it likes) is read too.
    let agg = db.scalar(&format!(
        "SELECT PC_Patch(PC_MakePoint({pcid}, ARRAY[85000 + i * 0.001, 446000 + (i % 7) * 0.25, i * 0.0005, 302400 + i * 0.001, i % 9, 2]::float8[]))::text FROM generate_series(1, 500) i"
    ));
    let mut bytes = Vec::new();
    pcpatch::parse_hex(agg.as_bytes(), &mut bytes).unwrap();
    let (_, got) = pcpatch::decode(&bytes).unwrap();
    assert_eq!(got.len(), 500);
    assert_eq!(f.world(got.xyz(499)), [85000.5, 446000.0 + (500 % 7) as f64 * 0.25, 0.25]);
    assert_eq!(got.t[9], 302400.01);
}

#[test]
fn migration_converts_per_point_datasets() {
    let db = ScratchDb::new("convert");
    // The schema before the patches (V1–V5), with one per-point dataset as ingest wrote it.
    let rt = tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap();
    rt.block_on(async {
        let mut c = indoorload::db::connect(&db.url).await.unwrap();
        indoorload::db::migrate_until(&mut c, 5).await.unwrap();
    });
    assert_eq!(db.scalar("SELECT max(version) FROM refinery_schema_history"), "5");
    db.query(
        "INSERT INTO indoor.dataset (id, name, srid, voxel_size, origin_x, origin_y, origin_z, status, n_points)
         VALUES (7, 'old', 28992, 0.07, 85000.0, 446000.0, -0.5, 'loaded', 2500);
         CREATE TABLE indoor.point_p7 (LIKE indoor.point INCLUDING DEFAULTS INCLUDING CONSTRAINTS);
         INSERT INTO indoor.point_p7
           SELECT 7, i, ST_SetSRID(ST_MakePoint(85000.0 + i * 0.0013, 446000.0 + (i % 50) * 0.02, 1.2345 - (i % 3) * 0.5), 28992),
                  CASE WHEN i % 100 = 5 THEN NULL ELSE 1000.0 + i * 1e-5 END, i % 4000, (i % 3)::smallint
           FROM generate_series(0, 2499) i;
         ALTER TABLE indoor.point ATTACH PARTITION indoor.point_p7 FOR VALUES IN (7);
         -- A load that died midway leaves an unattached partition.
         CREATE TABLE indoor.point_p8 (LIKE indoor.point INCLUDING DEFAULTS INCLUDING CONSTRAINTS);",
    );
    let before = db.query("SELECT id, ST_X(geom), ST_Y(geom), ST_Z(geom), gps_time, intensity, classification FROM indoor.point ORDER BY id");
    // Any command migrates the rest.
    ok(&run(&db.url, &["datasets", "list"]));
    assert_eq!(db.scalar("SELECT relkind FROM pg_class WHERE oid = 'indoor.point'::regclass"), "v");
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.point_patch WHERE dataset_id = 7"), "3");
    assert_eq!(db.scalar("SELECT count(*) FROM pg_tables WHERE schemaname = 'indoor' AND tablename ~ '^point_p[0-9]+$'"), "0");
    let after = db.query("SELECT id, ST_X(geom), ST_Y(geom), ST_Z(geom), gps_time, intensity, classification FROM indoor.point ORDER BY id");
    assert_eq!(after.len(), before.len());
    for (a, b) in after.iter().zip(&before) {
        let (a, b): (Vec<&str>, Vec<&str>) = (a.split('|').collect(), b.split('|').collect());
        assert_eq!(a[0], b[0]);
        for k in 1..4 {
            let (x, y): (f64, f64) = (a[k].parse().unwrap(), b[k].parse().unwrap());
            assert!((x - y).abs() <= 0.5e-4 + 1e-9, "id {} coordinate {k}: {x} vs {y}", a[0]);
        }
        assert_eq!(a[4..], b[4..], "id {}", a[0]);
    }
    // Converted patches carry the envelope index and read like new ones.
    assert_eq!(db.scalar("SELECT count(*) FROM pg_indexes WHERE tablename = 'point_patch_p7' AND indexdef ILIKE '%pc_envelopegeometry%'"), "1");
    let rt = tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap();
    let n = rt.block_on(async {
        let c = indoorload::db::connect(&db.url).await.unwrap();
        let mut sum = [0.0f64; 3];
        let n = indoorload::db::points::for_each_point(&c, 7, |p| (0..3).for_each(|k| sum[k] += p[k])).await.unwrap();
        assert!((sum[0] / n as f64 - (85000.0 + 1249.5 * 0.0013)).abs() < 1e-4, "{sum:?}");
        n
    });
    assert_eq!(n, 2500);
    ok(&run(&db.url, &["datasets", "drop", "old"]));
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.point_patch"), "0");
}

#[test]
fn a_missing_pointcloud_extension_says_how_to_install_it() {
    let e = indoorload::db::DbError::NoPointcloud { message: "extension pointcloud is not available".into() };
    let m = e.to_string();
    assert!(m.contains("postgresql-15-pointcloud") && m.contains("setup-postgis.sh") && m.contains("docker-compose"), "{m}");
}
