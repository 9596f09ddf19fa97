//! pgpointcloud patches (`pcpatch`, the pointcloud extension): the point
//! format registered in `pointcloud_formats`, and the patch WKB, written and
//! read here byte for byte (no libpc on the client).
//!
//! # The format
//! Six dimensions, in this order (PDAL's names, so `PC_Get(pt, 'X')`, PDAL's
//! `readers.pgpointcloud` and QGIS's point-cloud tools read them as usual):
//!
//! | dimension | stored as | meaning |
//! |---|---|---|
//! | `X`, `Y`, `Z` | `int32_t` at the file's scale and offset | coordinates: `stored · scale + offset` is the file's value to the last bit |
//! | `GpsTime` | `double` | GPS time (NaN when the file has none) |
//! | `Intensity` | `uint16_t` | |
//! | `Classification` | `uint8_t` | |
//!
//! # Patch WKB (pgpointcloud `lib/pc_patch_dimensional.c`, `lib/pc_bytes.c`)
//! ```text
//! u8   endian (1 = little endian: all words below are little endian)
//! u32  pcid
//! u32  compression: 0 none (npoints · 23-byte points follow), 1 dimensional
//! u32  npoints
//! dimensional: per dimension, in format order
//!   u8   dimension encoding: 0 none, 1 run-length, 2 significant bits, 3 zlib
//!   u32  byte length of what follows
//!   ...  the encoded values:
//!        none:     npoints values
//!        run-length: (u8 count, value) pairs, count ≤ 255
//!        sigbits:  two words of the value's width (number of unique low bits
//!                  n, the common high bits), then the unique n bits of every
//!                  value packed into words from their most significant bit on
//!        zlib:     a zlib stream of the npoints values
//! ```
//! The server keeps a dimensional patch as it is sent when the format says
//! `compression = dimensional` (`pc_patch_serialize` recompresses only on a
//! mismatch), so what [`encode_dimensional`] chose is what is stored, and
//! `pcpatch_out` hands the same bytes back. The encoder picks, per dimension
//! and patch, the smallest of none, run-length and significant bits (zlib is
//! only decoded: pgpointcloud's own compressor picks it, for example in the
//! migration that converted per-point datasets).
//!
//! # Examples
//! ```
//! use indoorload::db::pcpatch::{PatchColumns, PatchFormat, decode, encode_dimensional};
//! let f = PatchFormat { scale: [0.001; 3], offset: [85000.0, 446000.0, 0.0] };
//! let mut c = PatchColumns::default();
//! c.push(f.quantize([85001.234, 446002.5, 1.25]), 1.0e6, 300, 2);
//! c.push(f.quantize([85001.236, 446002.5, 1.30]), 1.0e6 + 1e-5, 310, 2);
//! let mut wkb = Vec::new();
//! encode_dimensional(7, &c, &mut wkb);
//! let (pcid, back) = decode(&wkb).unwrap();
//! assert_eq!((pcid, &back), (7, &c));
//! let w = f.world(back.xyz(1));
//! assert!((w[0] - 85001.236).abs() < 1e-9 && w[1] == 446002.5 && (w[2] - 1.3).abs() < 1e-9);
//! ```

use super::le_bytes::{ByteCursor, LITTLE_ENDIAN, put_count, put_f64, put_u32};

/// Patch compression 0 (pgpointcloud `PC_NONE`).
const PC_NONE: u32 = 0;
/// Patch compression 1 (pgpointcloud `PC_DIMENSIONAL`).
const PC_DIMENSIONAL: u32 = 1;
/// Dimension encodings (pgpointcloud `PC_DIM_*`).
const DIM_NONE: u8 = 0;
const DIM_RLE: u8 = 1;
const DIM_SIGBITS: u8 = 2;
const DIM_ZLIB: u8 = 3;

/// Bytes of one uncompressed point (4 + 4 + 4 + 8 + 2 + 1).
pub const POINT_SIZE: usize = 23;

/// The dimensions: name, pgpointcloud interpretation, size in bytes, description.
pub const DIMENSIONS: [(&str, &str, usize, &str); 6] = [
    ("X", "int32_t", 4, "X coordinate"),
    ("Y", "int32_t", 4, "Y coordinate"),
    ("Z", "int32_t", 4, "Z coordinate"),
    ("GpsTime", "double", 8, "GPS time (NaN when the file has none)"),
    ("Intensity", "uint16_t", 2, "Return intensity"),
    ("Classification", "uint8_t", 1, "ASPRS classification"),
];

/// A patch that cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PatchError {
    /// Not a patch of this crate's six-dimension format.
    #[error("patch WKB: {0}")]
    Format(String),
}

/// Scale and offset of the stored X, Y, Z (the file's, when not georeferenced on load).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatchFormat {
    /// Metres per stored unit, x, y, z.
    pub scale: [f64; 3],
    /// World value of stored 0, x, y, z.
    pub offset: [f64; 3],
}

impl PatchFormat {
    /// The stored integers of a world point (rounded to the scale; a file's
    /// own points come back exactly).
    #[inline]
    pub fn quantize(&self, p: [f64; 3]) -> [i32; 3] {
        let q = |k: usize| ((p[k] - self.offset[k]) / self.scale[k]).round() as i32;
        [q(0), q(1), q(2)]
    }

    /// The world point of stored integers.
    #[inline]
    pub fn world(&self, q: [i32; 3]) -> [f64; 3] {
        let w = |k: usize| f64::from(q[k]) * self.scale[k] + self.offset[k];
        [w(0), w(1), w(2)]
    }

    /// The `pointcloud_formats.schema` document (compression: dimensional).
    pub fn schema_xml(&self) -> String {
        let mut s = String::from(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<pc:PointCloudSchema xmlns:pc=\"http://pointcloud.org/schemas/PC/1.1\" xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n",
        );
        for (i, (name, interp, size, desc)) in DIMENSIONS.iter().enumerate() {
            let scale_offset = if i < 3 {
                format!("<pc:scale>{:?}</pc:scale><pc:offset>{:?}</pc:offset>", self.scale[i], self.offset[i])
            } else {
                String::new()
            };
            s += &format!(
                "<pc:dimension><pc:position>{}</pc:position><pc:size>{size}</pc:size><pc:description>{desc}</pc:description><pc:name>{name}</pc:name><pc:interpretation>{interp}</pc:interpretation>{scale_offset}<pc:active>true</pc:active></pc:dimension>\n",
                i + 1
            );
        }
        s += "<pc:metadata><Metadata name=\"compression\">dimensional</Metadata></pc:metadata>\n</pc:PointCloudSchema>\n";
        s
    }

    /// Read scale and offset of X, Y, Z back from a schema document written by
    /// [`PatchFormat::schema_xml`] (or any with dimensions named X, Y, Z).
    pub fn from_schema_xml(xml: &str) -> Result<Self, PatchError> {
        let tag = |d: &str, t: &str| -> Option<String> {
            let open = format!("<pc:{t}>");
            let a = d.find(&open)? + open.len();
            let b = d[a..].find(&format!("</pc:{t}>"))? + a;
            Some(d[a..b].trim().to_string())
        };
        let mut f = PatchFormat { scale: [1.0; 3], offset: [0.0; 3] };
        let mut seen = [false; 3];
        for d in xml.split("<pc:dimension>").skip(1) {
            let Some(name) = tag(d, "name") else { continue };
            let Some(k) = ["X", "Y", "Z"].iter().position(|n| n.eq_ignore_ascii_case(&name)) else { continue };
            let num = |t: &str, default: f64| -> Result<f64, PatchError> {
                tag(d, t).map_or(Ok(default), |v| v.parse().map_err(|_| PatchError::Format(format!("dimension {name}: bad {t} {v:?}"))))
            };
            f.scale[k] = num("scale", 1.0)?;
            f.offset[k] = num("offset", 0.0)?;
            seen[k] = true;
        }
        if seen != [true; 3] {
            return Err(PatchError::Format("the schema has no X, Y and Z dimensions".into()));
        }
        Ok(f)
    }
}

/// The points of one patch, one vector per dimension.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PatchColumns {
    /// Stored X.
    pub x: Vec<i32>,
    /// Stored Y.
    pub y: Vec<i32>,
    /// Stored Z.
    pub z: Vec<i32>,
    /// GPS time (NaN: none).
    pub t: Vec<f64>,
    /// Intensity.
    pub intensity: Vec<u16>,
    /// Classification.
    pub class: Vec<u8>,
}

impl PatchColumns {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// No points.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Add a point.
    #[inline]
    pub fn push(&mut self, q: [i32; 3], t: f64, intensity: u16, class: u8) {
        self.x.push(q[0]);
        self.y.push(q[1]);
        self.z.push(q[2]);
        self.t.push(t);
        self.intensity.push(intensity);
        self.class.push(class);
    }

    /// Stored X, Y, Z of point `i`.
    #[inline]
    pub fn xyz(&self, i: usize) -> [i32; 3] {
        [self.x[i], self.y[i], self.z[i]]
    }

    /// Empty every column, keeping the allocations.
    pub fn clear(&mut self) {
        self.x.clear();
        self.y.clear();
        self.z.clear();
        self.t.clear();
        self.intensity.clear();
        self.class.clear();
    }
}

fn header(out: &mut Vec<u8>, pcid: u32, compression: u32, n: usize) {
    out.push(LITTLE_ENDIAN);
    put_u32(out, pcid);
    put_u32(out, compression);
    put_count(out, n);
}

/// Append the uncompressed patch WKB of `c` (23 bytes a point) to `out`.
pub fn encode_uncompressed(pcid: u32, c: &PatchColumns, out: &mut Vec<u8>) {
    header(out, pcid, PC_NONE, c.len());
    for i in 0..c.len() {
        out.extend_from_slice(&c.x[i].to_le_bytes());
        out.extend_from_slice(&c.y[i].to_le_bytes());
        out.extend_from_slice(&c.z[i].to_le_bytes());
        put_f64(out, c.t[i]);
        out.extend_from_slice(&c.intensity[i].to_le_bytes());
        out.push(c.class[i]);
    }
}

/// Append the dimensional patch WKB of `c` to `out`, each dimension in the
/// smallest of none, run-length and significant bits.
pub fn encode_dimensional(pcid: u32, c: &PatchColumns, out: &mut Vec<u8>) {
    header(out, pcid, PC_DIMENSIONAL, c.len());
    dimension(out, 32, c.x.iter().map(|&v| u64::from(v as u32)));
    dimension(out, 32, c.y.iter().map(|&v| u64::from(v as u32)));
    dimension(out, 32, c.z.iter().map(|&v| u64::from(v as u32)));
    dimension(out, 64, c.t.iter().map(|v| v.to_bits()));
    dimension(out, 16, c.intensity.iter().map(|&v| u64::from(v)));
    dimension(out, 8, c.class.iter().map(|&v| u64::from(v)));
}

/// Bytes of a significant-bits encoding of `n` values of `w` bits with `nbits`
/// unique bits (pgpointcloud's sizes, padding included).
fn sigbits_size(w: u32, nbits: u32, n: usize) -> usize {
    let wb = (w / 8) as usize;
    let raw = nbits as usize * n / 8 + 1 + 2 * wb;
    if w == 16 { raw + raw % 2 } else { raw + (wb - raw % wb) }
}

/// Encode one dimension (values as `w`-bit words in the low bits of u64).
fn dimension<I: Iterator<Item = u64> + Clone>(out: &mut Vec<u8>, w: u32, values: I) {
    let wb = (w / 8) as usize;
    let mut n = 0usize;
    let mut runs = 0usize;
    let mut run_len = 0u32;
    let (mut and, mut or) = (u64::MAX, 0u64);
    let mut prev = None;
    for v in values.clone() {
        n += 1;
        and &= v;
        or |= v;
        if prev == Some(v) && run_len < 255 {
            run_len += 1;
        } else {
            runs += 1;
            run_len = 1;
        }
        prev = Some(v);
    }
    // Unique low bits: the width minus the high bits all values share.
    let nbits = if n == 0 { 0 } else { 64 - (and ^ or).leading_zeros() };
    let none = n * wb;
    let rle = runs * (1 + wb);
    // 8-bit sigbits is left out: pgpointcloud's 8-bit decoder differs in its edge cases.
    let sig = if nbits == 0 || w == 8 { usize::MAX } else { sigbits_size(w, nbits, n) };
    if rle <= none && rle <= sig {
        out.push(DIM_RLE);
        put_count(out, rle);
        let mut it = values.peekable();
        while let Some(v) = it.next() {
            let mut count = 1u8;
            while count < 255 && it.peek() == Some(&v) {
                it.next();
                count += 1;
            }
            out.push(count);
            out.extend_from_slice(&v.to_le_bytes()[..wb]);
        }
    } else if sig < none {
        out.push(DIM_SIGBITS);
        put_count(out, sig);
        let wmask = if w == 64 { u64::MAX } else { (1u64 << w) - 1 };
        let mask = if nbits == 64 { u64::MAX } else { (1u64 << nbits) - 1 };
        let common = and & !mask & wmask;
        let mut words = vec![0u64; sig / wb];
        words[0] = u64::from(nbits);
        words[1] = common;
        let mut cur = 2usize;
        let mut bit = w as i32;
        let nb = nbits as i32;
        for v in values {
            let val = v & mask;
            let shift = bit - nb;
            if shift >= 0 {
                words[cur] |= val << shift;
                bit -= nb;
                if bit <= 0 {
                    bit = w as i32;
                    cur += 1;
                }
            } else {
                let s = (-shift) as u32;
                words[cur] |= val >> s;
                cur += 1;
                bit = w as i32;
                words[cur] |= (val << (w - s)) & wmask;
                bit -= s as i32;
            }
        }
        for wd in words {
            out.extend_from_slice(&wd.to_le_bytes()[..wb]);
        }
    } else {
        out.push(DIM_NONE);
        put_count(out, none);
        for v in values {
            out.extend_from_slice(&v.to_le_bytes()[..wb]);
        }
    }
}

/// A read position in a (little-endian) patch.
struct Cursor<'a>(ByteCursor<'a>);

impl<'a> Cursor<'a> {
    fn truncated(&self) -> PatchError {
        PatchError::Format(format!("truncated at byte {}", self.0.at))
    }
    fn take(&mut self, n: usize) -> Result<&'a [u8], PatchError> {
        self.0.take(n).ok_or_else(|| self.truncated())
    }
    fn u32(&mut self) -> Result<u32, PatchError> {
        Ok(u32::from_le_bytes(self.0.array().ok_or_else(|| self.truncated())?))
    }
}

fn word(b: &[u8]) -> u64 {
    let mut a = [0u8; 8];
    a[..b.len()].copy_from_slice(b);
    u64::from_le_bytes(a)
}

/// Decode one dimension of `n` values of `wb` bytes into u64 words.
fn decode_dimension(c: &mut Cursor<'_>, wb: usize, n: usize, out: &mut Vec<u64>) -> Result<(), PatchError> {
    out.clear();
    let enc = c.take(1)?[0];
    let size = c.u32()? as usize;
    let data = c.take(size)?;
    let bad = |m: &str| PatchError::Format(format!("dimension of {wb} bytes: {m}"));
    match enc {
        DIM_NONE => {
            if size != n * wb {
                return Err(bad("wrong size"));
            }
            out.extend(data.chunks_exact(wb).map(word));
        }
        DIM_RLE => {
            for pair in data.chunks_exact(1 + wb) {
                let v = word(&pair[1..]);
                out.extend(std::iter::repeat_n(v, usize::from(pair[0])));
            }
        }
        DIM_SIGBITS => {
            let w = (wb * 8) as u32;
            let words: Vec<u64> = data.chunks_exact(wb).map(word).collect();
            if words.len() < 2 {
                return Err(bad("sigbits header missing"));
            }
            let nbits = words[0] as u32;
            let common = words[1];
            if nbits > w {
                return Err(bad("sigbits width too large"));
            }
            let mask = if nbits == 64 { u64::MAX } else { (1u64 << nbits) - 1 };
            // Read the packed bits most significant first, word after word.
            let mut pos = 0u64; // bit position in the packed stream
            for _ in 0..n {
                let mut v = 0u64;
                let mut need = nbits;
                while need > 0 {
                    let wi = 2 + (pos / u64::from(w)) as usize;
                    let off = (pos % u64::from(w)) as u32; // bits used in this word
                    let avail = w - off;
                    let k = avail.min(need);
                    let wd = *words.get(wi).ok_or_else(|| bad("sigbits data too short"))?;
                    let bits = (wd >> (avail - k)) & if k == 64 { u64::MAX } else { (1u64 << k) - 1 };
                    v = if k == 64 { bits } else { (v << k) | bits };
                    need -= k;
                    pos += u64::from(k);
                }
                out.push((v & mask) | common);
            }
        }
        DIM_ZLIB => {
            let raw = miniz_oxide::inflate::decompress_to_vec_zlib(data).map_err(|e| bad(&format!("zlib: {e:?}")))?;
            out.extend(raw.chunks_exact(wb).map(word));
        }
        e => return Err(bad(&format!("unknown encoding {e}"))),
    }
    if out.len() != n {
        return Err(bad(&format!("{} values for {n} points", out.len())));
    }
    Ok(())
}

/// Decode a patch WKB (uncompressed or dimensional) of the six-dimension format.
pub fn decode(wkb: &[u8]) -> Result<(u32, PatchColumns), PatchError> {
    let mut c = Cursor(ByteCursor::new(wkb));
    if c.take(1)?[0] != LITTLE_ENDIAN {
        return Err(PatchError::Format("big-endian patches are not read".into()));
    }
    let pcid = c.u32()?;
    let compression = c.u32()?;
    let n = c.u32()? as usize;
    let mut p = PatchColumns::default();
    match compression {
        PC_NONE => {
            let data = c.take(n * POINT_SIZE)?;
            for r in data.chunks_exact(POINT_SIZE) {
                let i = |a: usize| i32::from_le_bytes(r[a..a + 4].try_into().expect("4 bytes"));
                p.push(
                    [i(0), i(4), i(8)],
                    f64::from_le_bytes(r[12..20].try_into().expect("8 bytes")),
                    u16::from_le_bytes([r[20], r[21]]),
                    r[22],
                );
            }
        }
        PC_DIMENSIONAL => {
            let mut v = Vec::with_capacity(n);
            decode_dimension(&mut c, 4, n, &mut v)?;
            p.x = v.iter().map(|&w| w as u32 as i32).collect();
            decode_dimension(&mut c, 4, n, &mut v)?;
            p.y = v.iter().map(|&w| w as u32 as i32).collect();
            decode_dimension(&mut c, 4, n, &mut v)?;
            p.z = v.iter().map(|&w| w as u32 as i32).collect();
            decode_dimension(&mut c, 8, n, &mut v)?;
            p.t = v.iter().map(|&w| f64::from_bits(w)).collect();
            decode_dimension(&mut c, 2, n, &mut v)?;
            p.intensity = v.iter().map(|&w| w as u16).collect();
            decode_dimension(&mut c, 1, n, &mut v)?;
            p.class = v.iter().map(|&w| w as u8).collect();
        }
        other => return Err(PatchError::Format(format!("compression {other} is not read (only none and dimensional)"))),
    }
    if c.0.remaining() != 0 {
        return Err(PatchError::Format(format!("{} bytes after the last dimension", c.0.remaining())));
    }
    Ok((pcid, p))
}

const HEX: &[u8; 16] = b"0123456789ABCDEF";

/// Append `bytes` as upper-case hex (the text form `pcpatch_in` reads).
pub fn push_hex(out: &mut Vec<u8>, bytes: &[u8]) {
    out.reserve(bytes.len() * 2);
    for &b in bytes {
        out.push(HEX[usize::from(b >> 4)]);
        out.push(HEX[usize::from(b & 15)]);
    }
}

/// Parse hex text (the output of `pcpatch_out`) into `out`.
pub fn parse_hex(hex: &[u8], out: &mut Vec<u8>) -> Result<(), PatchError> {
    out.clear();
    if hex.len() % 2 != 0 {
        return Err(PatchError::Format("odd hex length".into()));
    }
    let nib = |c: u8| match c {
        b'0'..=b'9' => Ok(c - b'0'),
        b'A'..=b'F' => Ok(c - b'A' + 10),
        b'a'..=b'f' => Ok(c - b'a' + 10),
        _ => Err(PatchError::Format(format!("bad hex digit {:?}", c as char))),
    };
    out.reserve(hex.len() / 2);
    for p in hex.chunks_exact(2) {
        out.push((nib(p[0])? << 4) | nib(p[1])?);
    }
    Ok(())
}

#[cfg(test)]
mod test {
    use super::*;

    fn sample(n: usize, seed: u64) -> PatchColumns {
        let mut s = seed | 1;
        let mut rnd = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s
        };
        let mut c = PatchColumns::default();
        for i in 0..n {
            let r = rnd();
            c.push(
                [(r % 1000) as i32 - 500 + 1_000_000, -(((r >> 20) % 70_000) as i32), ((r >> 40) % 3) as i32],
                1.0e6 + i as f64 * 3.3e-6 + (r % 7) as f64,
                (r >> 8) as u16 & 0x0fff,
                if i % 300 < 200 { 2 } else { 6 },
            );
        }
        c
    }

    #[test]
    fn dimensional_round_trips_and_is_smaller() {
        for n in [1, 2, 7, 255, 256, 1000, 4097] {
            let c = sample(n, n as u64 * 77);
            let mut d = Vec::new();
            encode_dimensional(3, &c, &mut d);
            assert_eq!(decode(&d).unwrap(), (3, c.clone()), "n = {n}");
            let mut u = Vec::new();
            encode_uncompressed(3, &c, &mut u);
            assert_eq!(u.len(), 13 + n * POINT_SIZE);
            assert_eq!(decode(&u).unwrap(), (3, c.clone()));
            if n >= 255 {
                assert!(d.len() < u.len() * 2 / 3, "n = {n}: {} vs {}", d.len(), u.len());
            }
        }
    }

    #[test]
    fn every_sigbits_width_round_trips() {
        // Negative int32 (high bits set), nbits 1..=w, 16- and 64-bit words.
        for nb in [1u32, 3, 5, 13, 31, 32] {
            let mut c = PatchColumns::default();
            for i in 0..100u32 {
                let x = (-5_000_000i32).wrapping_add((i.wrapping_mul(2654435761) & ((1u64 << nb) - 1) as u32) as i32);
                c.push([x, x, x], f64::from_bits(0x4130_0000_0000_0000 | u64::from(i) * 12345), (i * 999) as u16, 1);
            }
            let mut d = Vec::new();
            encode_dimensional(1, &c, &mut d);
            assert_eq!(decode(&d).unwrap().1, c, "nbits {nb}");
        }
    }

    #[test]
    fn constant_dimensions_take_a_few_bytes() {
        let mut c = PatchColumns::default();
        for _ in 0..1000 {
            c.push([5, 5, 5], f64::NAN, 0, 0);
        }
        let mut d = Vec::new();
        encode_dimensional(1, &c, &mut d);
        // 13 header + 6 × 5 dimension headers + 4 runs (≤ 255 each) × (count + value).
        assert_eq!(d.len(), 13 + 6 * 5 + 4 * (5 * 3 + 9 + 3 + 2));
        let back = decode(&d).unwrap().1;
        assert!(back.t.iter().all(|t| t.is_nan()));
        assert_eq!(back.x, c.x);
    }

    #[test]
    fn truncated_or_foreign_patches_are_errors() {
        let c = sample(50, 9);
        let mut d = Vec::new();
        encode_dimensional(1, &c, &mut d);
        assert!(decode(&d[..d.len() - 1]).is_err());
        let mut longer = d.clone();
        longer.push(0);
        assert!(decode(&longer).is_err());
        let mut laz = d.clone();
        laz[5] = 2;
        assert!(decode(&laz).is_err());
    }

    #[test]
    fn schema_xml_round_trips_scale_and_offset() {
        let f = PatchFormat { scale: [0.001, 0.00025, 0.01], offset: [85000.0, 446000.5, -3.0] };
        let x = f.schema_xml();
        assert!(x.contains("<pc:name>GpsTime</pc:name>") && x.contains("dimensional"));
        assert_eq!(PatchFormat::from_schema_xml(&x).unwrap(), f);
        assert!(PatchFormat::from_schema_xml("<x/>").is_err());
        let p = [85012.345, 446001.25, 2.37];
        assert_eq!(f.world(f.quantize(p)), p);
    }

    #[test]
    fn hex_round_trips() {
        let b: Vec<u8> = (0..=255).collect();
        let mut h = Vec::new();
        push_hex(&mut h, &b);
        let mut back = Vec::new();
        parse_hex(&h, &mut back).unwrap();
        assert_eq!(back, b);
        assert!(parse_hex(b"0G", &mut back).is_err());
    }
}
