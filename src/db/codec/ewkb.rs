//! Extended WKB (PostGIS's binary geometry format, little-endian, with Z and
//! SRID) for the geometry types the contract tables use: PointZ, LineStringZ,
//! PolygonZ and MultiPolygonZ. The binary COPY format of a PostGIS `geometry`
//! column is exactly this EWKB, so a row's geometry goes into the COPY as is
//! (FINDINGS: putting the geometry in the COPY is 5× faster than an UPDATE).
//!
//! Also a reader for (E)WKB coming back from `ST_AsEWKB`/`ST_AsBinary`, for
//! the exporters.

use super::le_bytes::{ByteCursor, LITTLE_ENDIAN, put_count, put_f64, put_u32};

const WKB_POINT: u32 = 1;
const WKB_LINESTRING: u32 = 2;
const WKB_POLYGON: u32 = 3;
const WKB_MULTIPOLYGON: u32 = 6;
const EWKB_Z: u32 = 0x8000_0000;
const EWKB_SRID: u32 = 0x2000_0000;
const ISO_Z: u32 = 1000;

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
#[error("bad WKB at byte {offset}: {what}")]
pub struct WkbError {
    /// Byte offset where decoding failed.
    pub offset: usize,
    /// What was wrong.
    pub what: String,
}

/// A read position in (E)WKB of either byte order (the last geometry
/// header's, [`read_geom`]).
struct Cursor<'a> {
    bytes: ByteCursor<'a>,
    le: bool,
}

impl<'a> Cursor<'a> {
    fn err(&self, what: &str) -> WkbError {
        WkbError { offset: self.bytes.at, what: what.to_string() }
    }
    fn take(&mut self, n: usize) -> Result<&'a [u8], WkbError> {
        self.bytes.take(n).ok_or_else(|| self.err("truncated"))
    }
    fn array<const N: usize>(&mut self) -> Result<[u8; N], WkbError> {
        self.bytes.array().ok_or_else(|| self.err("truncated"))
    }
    fn u32(&mut self) -> Result<u32, WkbError> {
        let s = self.array()?;
        Ok(if self.le { u32::from_le_bytes(s) } else { u32::from_be_bytes(s) })
    }
    fn f64(&mut self) -> Result<f64, WkbError> {
        let s = self.array()?;
        Ok(if self.le { f64::from_le_bytes(s) } else { f64::from_be_bytes(s) })
    }
    fn count(&mut self, item_bytes: usize) -> Result<usize, WkbError> {
        let n = self.u32()? as usize;
        if n.saturating_mul(item_bytes) > self.bytes.remaining() {
            return Err(self.err("element count exceeds the data"));
        }
        Ok(n)
    }
}

fn read_geom(c: &mut Cursor<'_>) -> Result<Geometry, WkbError> {
    c.le = match c.take(1)?[0] {
        0 => false,
        1 => true,
        _ => return Err(c.err("byte order must be 0 or 1")),
    };
    let code = c.u32()?;
    let mut has_z = code & EWKB_Z != 0;
    if code & EWKB_SRID != 0 {
        c.u32()?;
    }
    let mut ty = code & 0x0fff_ffff;
    if ty > ISO_Z {
        has_z |= (ty / 1000) % 2 == 1;
        ty %= 1000;
    }
    let dim = if has_z { 3 } else { 2 };
    let pt = |c: &mut Cursor<'_>| -> Result<[f64; 3], WkbError> {
        let x = c.f64()?;
        let y = c.f64()?;
        let z = if dim == 3 { c.f64()? } else { 0.0 };
        Ok([x, y, z])
    };
    let ring = |c: &mut Cursor<'_>| -> Result<Vec<[f64; 3]>, WkbError> {
        let n = c.count(8 * dim)?;
        (0..n).map(|_| pt(c)).collect()
    };
    Ok(match ty {
        WKB_POINT => Geometry::Point(pt(c)?),
        WKB_LINESTRING => Geometry::LineString(ring(c)?),
        WKB_POLYGON => {
            let n = c.count(4)?;
            Geometry::Polygon((0..n).map(|_| ring(c)).collect::<Result<_, _>>()?)
        }
        WKB_MULTIPOLYGON => {
            let n = c.count(9)?;
            let mut polys = Vec::with_capacity(n);
            for _ in 0..n {
                match read_geom(c)? {
                    Geometry::Polygon(p) => polys.push(p),
                    _ => return Err(c.err("multipolygon member is not a polygon")),
                }
            }
            Geometry::MultiPolygon(polys)
        }
        other => return Err(c.err(&format!("unsupported geometry type {other}"))),
    })
}

/// Decode one (E)WKB or ISO WKB geometry.
pub fn read(bytes: &[u8]) -> Result<Geometry, WkbError> {
    let mut c = Cursor { bytes: ByteCursor::new(bytes), le: true };
    read_geom(&mut c)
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
        assert!(read(&h).unwrap_err().what.contains("count"));
    }
}
