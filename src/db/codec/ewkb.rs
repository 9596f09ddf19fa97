//! Extended WKB (PostGIS's binary geometry format, little-endian, with Z and
//! SRID) for the geometry types the contract tables use: PointZ, LineStringZ,
//! PolygonZ and MultiPolygonZ. The binary COPY format of a PostGIS `geometry`
//! column is exactly this EWKB, so a row's geometry goes into the COPY as is
//! (FINDINGS: putting the geometry in the COPY is 5× faster than an UPDATE).
//!
//! # Writing: by hand
//! The writers here are not the `wkb` crate's: its writer (0.9) produces ISO
//! WKB only. Its [`wkb::writer::WriteOptions`] holds the byte order alone, so
//! it can neither set the EWKB SRID flag (`0x2000_0000`) nor write the SRID
//! after the type code, and it marks Z the ISO way (type `1001`, `1003`, …)
//! where the COPY needs EWKB's Z flag (`0x8000_0000`, here on every member
//! of a multipolygon too). Its polygons are also written as given, where
//! [`polygon_z`] and [`multipolygon_z`] close open rings.
//!
//! # Reading: the `wkb` crate
//! [`read`] decodes (E)WKB or ISO WKB coming back from `ST_AsEWKB` /
//! `ST_AsBinary` with [`wkb::reader`] (which skips an EWKB SRID), for the
//! exporters; [`Geometry`] is also a [`FromSql`](postgres_types::FromSql) of
//! a `bytea` or `geometry` column.

use geo_traits::{CoordTrait, GeometryTrait, GeometryType, LineStringTrait, MultiPolygonTrait, PointTrait, PolygonTrait};

use super::le_bytes::{LITTLE_ENDIAN, put_count, put_f64, put_u32};

const WKB_POINT: u32 = 1;
const WKB_LINESTRING: u32 = 2;
const WKB_POLYGON: u32 = 3;
const WKB_MULTIPOLYGON: u32 = 6;
const EWKB_Z: u32 = 0x8000_0000;
const EWKB_SRID: u32 = 0x2000_0000;

fn header(buf: &mut Vec<u8>, ty: u32, srid: Option<i32>) {
    buf.push(LITTLE_ENDIAN);
    put_u32(buf, ty | EWKB_Z | if srid.is_some() { EWKB_SRID } else { 0 });
    if let Some(s) = srid {
        put_u32(buf, s as u32);
    }
}

fn coords(buf: &mut Vec<u8>, p: [f64; 3]) {
    for v in p {
        put_f64(buf, v);
    }
}

/// EWKB of a PointZ.
pub fn point_z(buf: &mut Vec<u8>, srid: i32, p: [f64; 3]) {
    header(buf, WKB_POINT, Some(srid));
    coords(buf, p);
}

/// EWKB of a LineStringZ.
pub fn linestring_z(buf: &mut Vec<u8>, srid: i32, pts: &[[f64; 3]]) {
    header(buf, WKB_LINESTRING, Some(srid));
    put_count(buf, pts.len());
    for p in pts {
        coords(buf, *p);
    }
}

fn rings(buf: &mut Vec<u8>, rings: &[Vec<[f64; 3]>]) {
    put_count(buf, rings.len());
    for r in rings {
        let closed = r.len() > 1 && r.first() == r.last();
        let n = r.len() + usize::from(!closed && !r.is_empty());
        put_count(buf, n);
        for p in r {
            coords(buf, *p);
        }
        if !closed && !r.is_empty() {
            coords(buf, r[0]);
        }
    }
}

/// EWKB of a PolygonZ. Rings may be open (first != last); they are closed here.
pub fn polygon_z(buf: &mut Vec<u8>, srid: i32, ring_list: &[Vec<[f64; 3]>]) {
    header(buf, WKB_POLYGON, Some(srid));
    rings(buf, ring_list);
}

/// EWKB of a MultiPolygonZ: a list of polygons, each a list of rings (exterior first).
pub fn multipolygon_z(buf: &mut Vec<u8>, srid: i32, polys: &[Vec<Vec<[f64; 3]>>]) {
    header(buf, WKB_MULTIPOLYGON, Some(srid));
    put_count(buf, polys.len());
    for p in polys {
        header(buf, WKB_POLYGON, None);
        rings(buf, p);
    }
}

/// A geometry read back from (E)WKB.
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// A point.
    Point([f64; 3]),
    /// A line.
    LineString(Vec<[f64; 3]>),
    /// Rings, exterior first (closed, as stored).
    Polygon(Vec<Vec<[f64; 3]>>),
    /// Polygons.
    MultiPolygon(Vec<Vec<Vec<[f64; 3]>>>),
}

/// (E)WKB that cannot be decoded.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("bad WKB: {what}")]
pub struct WkbError {
    /// What was wrong.
    pub what: String,
}

/// x, y and z (0 when the geometry has none) of one coordinate.
fn xyz(c: impl CoordTrait<T = f64>, has_z: bool) -> [f64; 3] {
    [c.x(), c.y(), if has_z { c.nth_or_panic(2) } else { 0.0 }]
}

fn read_ring(r: impl LineStringTrait<T = f64>, has_z: bool) -> Vec<[f64; 3]> {
    r.coords().map(|c| xyz(c, has_z)).collect()
}

fn read_rings(p: impl PolygonTrait<T = f64>, has_z: bool) -> Vec<Vec<[f64; 3]>> {
    p.exterior().into_iter().map(|r| read_ring(r, has_z)).chain(p.interiors().map(|r| read_ring(r, has_z))).collect()
}

/// Decode one (E)WKB or ISO WKB geometry.
pub fn read(bytes: &[u8]) -> Result<Geometry, WkbError> {
    let g = wkb::reader::read_wkb(bytes).map_err(|e| WkbError { what: e.to_string() })?;
    let has_z = matches!(g.dimension(), wkb::reader::Dimension::Xyz | wkb::reader::Dimension::Xyzm);
    Ok(match g.as_type() {
        // An empty point is stored as NaN coordinates.
        GeometryType::Point(p) => Geometry::Point(p.coord().map_or([f64::NAN, f64::NAN, if has_z { f64::NAN } else { 0.0 }], |c| xyz(c, has_z))),
        GeometryType::LineString(l) => Geometry::LineString(read_ring(l, has_z)),
        GeometryType::Polygon(p) => Geometry::Polygon(read_rings(p, has_z)),
        GeometryType::MultiPolygon(m) => Geometry::MultiPolygon(m.polygons().map(|p| read_rings(p, has_z)).collect()),
        _ => return Err(WkbError { what: format!("unsupported geometry type {:?}", g.geometry_type()) }),
    })
}

impl<'a> postgres_types::FromSql<'a> for Geometry {
    fn from_sql(_: &postgres_types::Type, raw: &'a [u8]) -> Result<Self, Box<dyn std::error::Error + Sync + Send>> {
        Ok(read(raw)?)
    }

    /// `bytea` (`ST_AsEWKB`, `ST_AsBinary`) or PostGIS `geometry` (whose binary output is EWKB).
    fn accepts(ty: &postgres_types::Type) -> bool {
        *ty == postgres_types::Type::BYTEA || ty.name() == "geometry"
    }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn point_round_trips_with_full_precision() {
        let mut b = Vec::new();
        point_z(&mut b, 28992, [85000.123, 446000.456, 1.5]);
        assert_eq!(b.len(), 1 + 4 + 4 + 24);
        assert_eq!(read(&b).unwrap(), Geometry::Point([85000.123, 446000.456, 1.5]));
    }

    #[test]
    fn polygon_rings_are_closed_and_multipolygon_round_trips() {
        let ring = vec![[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [1.0, 1.0, 1.0]];
        let mut b = Vec::new();
        multipolygon_z(&mut b, 0, &[vec![ring.clone()]]);
        match read(&b).unwrap() {
            Geometry::MultiPolygon(p) => {
                assert_eq!(p[0][0].len(), 4);
                assert_eq!(p[0][0][3], ring[0]);
            }
            g => panic!("{g:?}"),
        }
    }

    #[test]
    fn truncated_and_hostile_counts_are_errors_not_panics() {
        let mut b = Vec::new();
        linestring_z(&mut b, 0, &[[0.0; 3], [1.0; 3]]);
        assert!(read(&b[..b.len() - 3]).is_err());
        let mut h = b.clone();
        h[9..13].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(read(&h).is_err());
    }

    #[test]
    fn point_bytes_are_ewkb_with_z_and_srid() {
        let mut b = Vec::new();
        point_z(&mut b, 28992, [1.0, 2.0, 3.0]);
        let mut want = vec![1, 0x01, 0, 0, 0xa0, 0x40, 0x71, 0, 0];
        for v in [1.0f64, 2.0, 3.0] {
            want.extend_from_slice(&v.to_le_bytes());
        }
        assert_eq!(b, want);
        let mut m = Vec::new();
        multipolygon_z(&mut m, 7415, &[vec![vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]]]);
        // Multipolygon: Z and SRID flags; its polygon: the Z flag only.
        assert_eq!(&m[..13], &[1, 6, 0, 0, 0xa0, 0xf7, 0x1c, 0, 0, 1, 0, 0, 0]);
        assert_eq!(&m[13..18], &[1, 3, 0, 0, 0x80]);
    }

    #[test]
    fn iso_wkb_big_endian_and_empty_points_are_read() {
        let mut b = Vec::new();
        point_z(&mut b, 0, [f64::NAN; 3]);
        assert!(matches!(read(&b).unwrap(), Geometry::Point(p) if p.iter().all(|v| v.is_nan())));
        let mut l = Vec::new();
        linestring_z(&mut l, 28992, &[]);
        assert_eq!(read(&l).unwrap(), Geometry::LineString(vec![]));
        // ISO WKB, little-endian: Point (2D), LineString Z (1002).
        let mut iso = vec![1];
        iso.extend_from_slice(&1u32.to_le_bytes());
        iso.extend_from_slice(&3.5f64.to_le_bytes());
        iso.extend_from_slice(&(-7.25f64).to_le_bytes());
        assert_eq!(read(&iso).unwrap(), Geometry::Point([3.5, -7.25, 0.0]));
        let mut iso = vec![1];
        iso.extend_from_slice(&1002u32.to_le_bytes());
        iso.extend_from_slice(&2u32.to_le_bytes());
        for v in [1.0f64, 2.0, 3.0, 4.0, 5.0, 6.0] {
            iso.extend_from_slice(&v.to_le_bytes());
        }
        assert_eq!(read(&iso).unwrap(), Geometry::LineString(vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]));
        // Big-endian: Polygon (2D) with one ring, and an EWKB PointZ with SRID.
        let mut be = vec![0];
        be.extend_from_slice(&3u32.to_be_bytes());
        be.extend_from_slice(&1u32.to_be_bytes());
        be.extend_from_slice(&4u32.to_be_bytes());
        for v in [0.0f64, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0] {
            be.extend_from_slice(&v.to_be_bytes());
        }
        let ring = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 0.0, 0.0]];
        assert_eq!(read(&be).unwrap(), Geometry::Polygon(vec![ring]));
        let mut be = vec![0];
        be.extend_from_slice(&(WKB_POINT | EWKB_Z | EWKB_SRID).to_be_bytes());
        be.extend_from_slice(&4326u32.to_be_bytes());
        for v in [5.0f64, 52.0, 2.0] {
            be.extend_from_slice(&v.to_be_bytes());
        }
        assert_eq!(read(&be).unwrap(), Geometry::Point([5.0, 52.0, 2.0]));
        for bad in [&[][..], &[2, 1, 0, 0, 0][..], &[1, 4, 0, 0, 0, 0, 0, 0, 0][..]] {
            assert!(read(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn polygon_and_multipolygon_round_trip_with_holes() {
        let ring = vec![[0.0, 0.0, 1.5], [4.0, 0.0, 1.5], [4.0, 3.0, 1.5], [0.0, 3.0, 1.5]];
        let hole = vec![[1.0, 1.0, 1.5], [2.0, 1.0, 1.5], [2.0, 2.0, 1.5], [1.0, 1.0, 1.5]];
        let closed = |r: &Vec<[f64; 3]>| {
            let mut c = r.clone();
            if c.first() != c.last() {
                c.push(c[0]);
            }
            c
        };
        let mut b = Vec::new();
        polygon_z(&mut b, 28992, &[ring.clone(), hole.clone()]);
        assert_eq!(read(&b).unwrap(), Geometry::Polygon(vec![closed(&ring), hole.clone()]));
        let moved: Vec<[f64; 3]> = ring.iter().map(|p| [p[0] + 10.0, p[1], 4.5]).collect();
        let mut m = Vec::new();
        multipolygon_z(&mut m, 28992, &[vec![ring.clone(), hole.clone()], vec![moved.clone()]]);
        assert_eq!(read(&m).unwrap(), Geometry::MultiPolygon(vec![vec![closed(&ring), hole], vec![closed(&moved)]]));
        let mut e = Vec::new();
        multipolygon_z(&mut e, 28992, &[]);
        assert_eq!(read(&e).unwrap(), Geometry::MultiPolygon(vec![]));
    }
}
