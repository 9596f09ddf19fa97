//! Medial axis benchmark: our chordal axis (spade CDT) against PostGIS
//! `ST_ApproximateMedialAxis` (SFCGAL) on the same polygons.
//!
//! `cargo run --release --example medial_axis_bench`
//!
//! Database: `MABENCH_URL` or postgres://postgres@127.0.0.1:5432/postgres; a
//! scratch database `indoorload_mabench` is created there with postgis and
//! postgis_sfcgal. Without a database only our timings are printed.

use std::time::Instant;

use geo::{LineString, MultiPolygon, Polygon, polygon};
use indoorload::subspace::{MedialAxis, SubspaceParams, medial_axis, navigate_space};

const RUNS: usize = 20;

fn polygons() -> Vec<(&'static str, MultiPolygon<f64>)> {
    let corridor = polygon![(x: 0., y: 0.), (x: 30., y: 0.), (x: 30., y: 2.), (x: 0., y: 2.)];
    let l = polygon![(x: 0., y: 0.), (x: 12., y: 0.), (x: 12., y: 12.), (x: 10., y: 12.), (x: 10., y: 2.), (x: 0., y: 2.)];
    let ext = LineString::from(vec![(0., 0.), (24., 0.), (24., 14.), (0., 14.), (0., 0.)]);
    let holes = [(5.0, 4.0), (11.5, 6.5), (18.0, 9.0)]
        .iter()
        .map(|&(x, y)| LineString::from(vec![(x, y), (x, y + 1.0), (x + 1.0, y + 1.0), (x + 1.0, y), (x, y)]))
        .collect();
    let hall = Polygon::new(ext, holes);
    vec![
        ("corridor 30x2", MultiPolygon(vec![corridor])),
        ("L 12+12 x2", MultiPolygon(vec![l])),
        ("hall 24x14, 3 columns", MultiPolygon(vec![hall])),
    ]
}

fn wkt_poly(mp: &MultiPolygon<f64>) -> String {
    let ring = |r: &LineString<f64>| {
        format!("({})", r.0.iter().map(|c| format!("{} {}", c.x, c.y)).collect::<Vec<_>>().join(","))
    };
    let polys: Vec<String> = mp
        .0
        .iter()
        .map(|p| {
            let mut rs = vec![ring(p.exterior())];
            rs.extend(p.interiors().iter().map(ring));
            format!("({})", rs.join(","))
        })
        .collect();
    format!("MULTIPOLYGON({})", polys.join(","))
}

fn wkt_axis(ax: &MedialAxis) -> String {
    let segs: Vec<String> = ax
        .edges
        .iter()
        .map(|&[a, b]| {
            let (p, q) = (ax.vertices[a], ax.vertices[b]);
            format!("({} {},{} {})", p[0], p[1], q[0], q[1])
        })
        .collect();
    format!("MULTILINESTRING({})", segs.join(","))
}

/// Best-of-RUNS wall time in milliseconds, and the last result.
fn time<T>(mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..RUNS {
        let t = Instant::now();
        let r = f();
        best = best.min(t.elapsed().as_secs_f64() * 1e3);
        out = Some(r);
    }
    (best, out.expect("RUNS > 0"))
}

async fn connect() -> Result<tokio_postgres::Client, String> {
    let base = std::env::var("MABENCH_URL").unwrap_or_else(|_| "postgres://postgres@127.0.0.1:5432/postgres".into());
    let (c, conn) = tokio_postgres::connect(&base, tokio_postgres::NoTls).await.map_err(|e| e.to_string())?;
    tokio::spawn(conn);
    let exists = c
        .query_opt("SELECT 1 FROM pg_database WHERE datname = 'indoorload_mabench'", &[])
        .await
        .map_err(|e| e.to_string())?
        .is_some();
    if !exists {
        c.batch_execute("CREATE DATABASE indoorload_mabench").await.map_err(|e| e.to_string())?;
    }
    let url = match base.rfind('/') {
        Some(i) => format!("{}/indoorload_mabench", &base[..i]),
        None => return Err("bad URL".into()),
    };
    let (c, conn) = tokio_postgres::connect(&url, tokio_postgres::NoTls).await.map_err(|e| e.to_string())?;
    tokio::spawn(conn);
    c.batch_execute("CREATE EXTENSION IF NOT EXISTS postgis; CREATE EXTENSION IF NOT EXISTS postgis_sfcgal;")
        .await
        .map_err(|e| e.to_string())?;
    Ok(c)
}

#[tokio::main(flavor = "current_thread")]
async fn main() {
    let db = match connect().await {
        Ok(c) => Some(c),
        Err(e) => {
            println!("no PostGIS/SFCGAL comparison: {e}");
            None
        }
    };
    println!(
        "{:<24} {:>9} {:>9} {:>11} {:>9} {:>9} {:>11} {:>11} {:>10}",
        "polygon", "ours ms", "ours m", "unpruned m", "sfcgal ms", "sfcgal m", "H(unpr,sf)", "H(ours,sf)", "ours->sf"
    );
    for (name, poly) in polygons() {
        let (t_ours, ax) = time(|| medial_axis(&poly, 0.1, 0.5));
        let raw = medial_axis(&poly, 0.1, f64::NEG_INFINITY);
        let mut row = format!("{:<24} {:>9.3} {:>9.2} {:>11.2}", name, t_ours, ax.length(), raw.length());
        if let Some(c) = &db {
            let wkt = wkt_poly(&poly);
            let rtt = {
                let (t, _) = time(|| ());
                let t0 = Instant::now();
                for _ in 0..RUNS {
                    c.query_one("SELECT 1", &[]).await.expect("select 1");
                }
                t + t0.elapsed().as_secs_f64() * 1e3 / RUNS as f64
            };
            let mut best = f64::INFINITY;
            for _ in 0..5 {
                let t0 = Instant::now();
                c.query_one("SELECT ST_NumGeometries(ST_ApproximateMedialAxis(ST_GeomFromText($1)))", &[&wkt])
                    .await
                    .expect("ST_ApproximateMedialAxis");
                best = best.min(t0.elapsed().as_secs_f64() * 1e3);
            }
            let mut best_dens = f64::INFINITY;
            for _ in 0..5 {
                let t0 = Instant::now();
                c.query_one("SELECT ST_NumGeometries(ST_ApproximateMedialAxis(ST_Segmentize(ST_GeomFromText($1), 0.1)))", &[&wkt])
                    .await
                    .expect("ST_ApproximateMedialAxis on the densified polygon");
                best_dens = best_dens.min(t0.elapsed().as_secs_f64() * 1e3);
            }
            let r = c
                .query_one(
                    "WITH s AS (SELECT ST_ApproximateMedialAxis(ST_GeomFromText($1)) AS sf,
                                       ST_GeomFromText($2) AS ours, ST_GeomFromText($3) AS raw)
                     SELECT ST_Length(sf),
                            ST_HausdorffDistance(raw, sf, 0.05),
                            ST_HausdorffDistance(ours, sf, 0.05),
                            (SELECT max(ST_Distance((d).geom, sf)) FROM ST_DumpPoints(ST_Segmentize(ours, 0.1)) d)
                     FROM s",
                    &[&wkt, &wkt_axis(&ax), &wkt_axis(&raw)],
                )
                .await
                .expect("comparison");
            let (l, h_raw, h, directed): (f64, f64, f64, f64) = (r.get(0), r.get(1), r.get(2), r.get(3));
            row += &format!(" {:>9.3} {:>9.2} {:>11.3} {:>11.3} {:>10.3}   (sfcgal on the 0.1 m densified ring: {:.1} ms; SELECT 1: {:.3} ms)", best, l, h_raw, h, directed, best_dens, rtt);
        }
        println!("{row}");
    }
    // the whole subspacing step on the same polygons, doors on the walls
    let doors: [&[(i64, [f64; 2])]; 3] = [
        &[(1, [0.0, 1.0]), (2, [10.0, 0.0]), (3, [20.0, 2.0]), (4, [30.0, 1.0])],
        &[(1, [0.0, 1.0]), (2, [5.0, 2.0]), (3, [11.0, 12.0])],
        &[(1, [0.0, 7.0]), (2, [12.0, 0.0]), (3, [24.0, 3.0]), (4, [12.0, 14.0]), (5, [3.0, 14.0])],
    ];
    for ((name, poly), d) in polygons().into_iter().zip(doors) {
        let (t, g) = time(|| navigate_space(&poly, d, &SubspaceParams::default()));
        println!("navigate_space {name:<24} {t:>8.3} ms  {} nodes, {} edges", g.nodes.len(), g.edges.len());
    }
    println!(
        "ours: chordal axis, boundary densified to 0.1 m, pruned at 0.5 m (best of {RUNS}); sfcgal: client-side time of the query incl. round trip (best of 5; a SELECT 1 round trip shown for scale).\n\
         H = Hausdorff distance (m); ours->sf = largest distance from our pruned axis to SFCGAL's (directed: how far ours strays)."
    );
}
