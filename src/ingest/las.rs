//! Streaming LAS 1.0–1.4 / LAZ reader: batches of columns, never the whole file.
//!
//! The `las` crate does the decoding. Around it this file adds what real files
//! need: the header is checked before decoding starts (signature, a VLR count
//! that cannot fit before the point data — one corpus header claims a billion —
//! is clamped with a warning, a file too short for its point count is reported
//! as truncated), and a panic inside the LAZ decompressor is caught at the file
//! boundary and turned into an error naming the file and the point.

use std::fs::File;
use std::io::{BufReader, Read, Seek, SeekFrom};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

/// Size of the fixed part of a VLR header (LAS spec §2.5).
const VLR_HEADER_BYTES: u64 = 54;
/// Byte offset of "number of variable length records" in the public header block.
const NVLR_OFFSET: u64 = 100;

/// A cloud file that cannot be read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LasError {
    /// Cannot open or read the file.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Not a LAS/LAZ file.
    #[error("{path}: not a LAS/LAZ file (signature {found:?}, expected \"LASF\")")]
    Signature {
        /// The file.
        path: PathBuf,
        /// The first four bytes.
        found: String,
    },
    /// The header or VLRs cannot be decoded.
    #[error("{path}: bad LAS header: {message}")]
    Header {
        /// The file.
        path: PathBuf,
        /// What the decoder said.
        message: String,
    },
    /// Fewer point bytes than the header's count needs.
    #[error("{path}: truncated: the header says {expected} points ({need} bytes from offset {offset}) but the file has {have} bytes there")]
    Truncated {
        /// The file.
        path: PathBuf,
        /// Points in the header.
        expected: u64,
        /// Bytes needed.
        need: u64,
        /// Offset to point data.
        offset: u64,
        /// Bytes present.
        have: u64,
    },
    /// Decoding points failed (corrupt LAZ, short read).
    #[error("{path}: cannot decode points {first}..{last}: {message}")]
    Decode {
        /// The file.
        path: PathBuf,
        /// First point index of the failing batch.
        first: u64,
        /// One past the last point index of the batch.
        last: u64,
        /// What the decoder said (or the panic message).
        message: String,
    },
    /// The file ended before the header's point count.
    #[error("{path}: ended after {read} of the {expected} points its header announces")]
    ShortRead {
        /// The file.
        path: PathBuf,
        /// Points read.
        read: u64,
        /// Points announced.
        expected: u64,
    },
    /// A coordinate is NaN or infinite.
    #[error("{path}: point {index} has a non-finite coordinate ({x}, {y}, {z})")]
    NotFinite {
        /// The file.
        path: PathBuf,
        /// Point index.
        index: u64,
        /// x.
        x: f64,
        /// y.
        y: f64,
        /// z.
        z: f64,
    },
}

/// What the header says about the cloud.
#[derive(Debug, Clone, PartialEq)]
pub struct CloudInfo {
    /// The file.
    pub path: PathBuf,
    /// LAS version, e.g. "1.4".
    pub version: String,
    /// Point data record format (0–10).
    pub point_format: u8,
    /// LAZ-compressed.
    pub compressed: bool,
    /// Number of points announced.
    pub n_points: u64,
    /// Header bounds: min x, y, z.
    pub min: [f64; 3],
    /// Header bounds: max x, y, z.
    pub max: [f64; 3],
    /// Points carry GPS time.
    pub has_gps_time: bool,
    /// Scale of the stored integer coordinates x, y, z (header).
    pub scale: [f64; 3],
    /// Offset of the stored integer coordinates x, y, z (header).
    pub offset: [f64; 3],
    /// EPSG code from the GeoTIFF keys or WKT VLR, when one is present.
    pub epsg: Option<i32>,
    /// Why the file's CRS cannot be used as it is, when it cannot: a
    /// geographic-only or geocentric CRS (degrees or earth-centred metres, not
    /// a plane in metres), a user-defined projected CRS or a WKT without an
    /// EPSG code ([`crs_refusal`]). `ingest` refuses such a file unless
    /// `--srid` (or `--transform`) says what the coordinates are.
    pub crs_refusal: Option<String>,
    /// Warnings about repaired header fields.
    pub warnings: Vec<String>,
}

/// One batch of points as columns.
#[derive(Debug, Default, Clone)]
pub struct Batch {
    /// Index of the first point of the batch in the file.
    pub first: u64,
    /// x (world).
    pub x: Vec<f64>,
    /// y (world).
    pub y: Vec<f64>,
    /// z (world).
    pub z: Vec<f64>,
    /// GPS time, when the format has it.
    pub gps_time: Option<Vec<f64>>,
    /// Intensity.
    pub intensity: Vec<u16>,
    /// Classification.
    pub classification: Vec<u8>,
}

impl Batch {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.x.len()
    }
    /// No points.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
}

/// A file with its VLR count patched in flight (header bytes 100..104).
struct PatchedFile {
    inner: BufReader<File>,
    pos: u64,
    nvlr: Option<[u8; 4]>,
}

impl Read for PatchedFile {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let start = self.pos;
        let n = self.inner.read(buf)?;
        if let Some(patch) = self.nvlr {
            for (i, b) in buf[..n].iter_mut().enumerate() {
                let at = start + i as u64;
                if (NVLR_OFFSET..NVLR_OFFSET + 4).contains(&at) {
                    *b = patch[(at - NVLR_OFFSET) as usize];
                }
            }
        }
        self.pos += n as u64;
        Ok(n)
    }
}

impl Seek for PatchedFile {
    fn seek(&mut self, to: SeekFrom) -> std::io::Result<u64> {
        self.pos = self.inner.seek(to)?;
        Ok(self.pos)
    }
}

pub(crate) fn panic_message(p: Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        format!("decoder panicked: {s}")
    } else if let Some(s) = p.downcast_ref::<String>() {
        format!("decoder panicked: {s}")
    } else {
        "decoder panicked".to_string()
    }
}

/// The EPSG code of the horizontal CRS in WKT 1 or 2: the `AUTHORITY`/`ID`
/// written directly inside the first `PROJCS`/`PROJCRS` (or, failing that,
/// `GEOGCS`/`GEOGCRS`) block — not those of its datum, units or of a vertical CRS.
fn epsg_from_wkt(wkt: &[u8]) -> Option<i32> {
    let s = String::from_utf8_lossy(wkt);
    ["PROJCS[", "PROJCRS[", "PROJECTEDCRS[", "GEOGCS[", "GEOGCRS[", "GEOGRAPHICCRS["]
        .iter()
        .find_map(|k| s.find(k).map(|at| &s[at + k.len()..]))
        .and_then(|body| {
            let mut depth = 0usize;
            let mut code = None;
            for (i, c) in body.char_indices() {
                match c {
                    '[' => depth += 1,
                    ']' if depth == 0 => break,
                    ']' => depth -= 1,
                    _ if depth == 0 && (body[i..].starts_with("AUTHORITY[\"EPSG\"") || body[i..].starts_with("ID[\"EPSG\"")) => {
                        code = body[i..].split(',').nth(1).and_then(|v| v.trim_matches(|c: char| !c.is_ascii_digit()).parse().ok());
                    }
                    _ => {}
                }
            }
            code
        })
}

/// GeoTIFF `GTModelTypeGeoKey` values (GeoTIFF 1.1 §7.5.1.1).
const MODEL_PROJECTED: u16 = 1;
/// Geographic latitude-longitude.
const MODEL_GEOGRAPHIC: u16 = 2;
/// Geocentric (earth-centred) cartesian.
const MODEL_GEOCENTRIC: u16 = 3;
/// GeoTIFF's code for "user-defined" in a CRS key.
const USER_DEFINED: u16 = 32767;

/// Why the CRS of the GeoTIFF keys or the WKT VLR cannot be used as a
/// metric projected CRS by its EPSG code (None: it can, or the file names
/// none: local metres). Every kind: projected with an EPSG code (usable);
/// projected user-defined or without a code; geographic only (degrees);
/// geocentric; a WKT of those kinds (`PROJCS`/`PROJCRS`, `GEOGCS`/`GEOGCRS`,
/// `GEOCCS`/`GEODCRS`, inside `COMPD_CS`/`COMPOUNDCRS` too).
pub fn crs_refusal(geotiff: Option<&las::crs::GeoTiffCrs>, wkt: Option<&[u8]>) -> Option<String> {
    if let Some(g) = geotiff {
        let model = g.get_gt_model_type_geo_key_value();
        let projected = g.get_projected_crs_geo_key_value();
        let geodetic = g.get_geodetic_crs_geo_key_value();
        return match (model, projected, geodetic) {
            (_, Some(USER_DEFINED), _) => Some("a user-defined projected CRS (GeoTIFF ProjectedCRSGeoKey 32767) without an EPSG code".into()),
            (_, Some(_), _) => None,
            (Some(MODEL_GEOCENTRIC), None, _) => Some("geocentric (GeoTIFF GTModelTypeGeoKey 3: earth-centred x, y, z), not a projected plane in metres".into()),
            (Some(MODEL_PROJECTED), None, _) => Some("projected (GeoTIFF GTModelTypeGeoKey 1) but names no projected CRS (no ProjectedCRSGeoKey)".into()),
            (Some(MODEL_GEOGRAPHIC), None, g) | (None, None, g @ Some(_)) => Some(format!(
                "geographic only ({}: latitude and longitude in degrees), not a projected CRS in metres",
                g.filter(|c| *c != USER_DEFINED).map(|c| format!("EPSG:{c}")).unwrap_or_else(|| "a user-defined geographic CRS".into())
            )),
            _ => None,
        };
    }
    let s = String::from_utf8_lossy(wkt?).to_ascii_uppercase();
    let has = |keys: &[&str]| keys.iter().any(|k| s.contains(k));
    if has(&["PROJCS[", "PROJCRS[", "PROJECTEDCRS["]) {
        return epsg_from_wkt(s.as_bytes()).is_none().then(|| "a projected CRS in WKT without an EPSG code (AUTHORITY/ID)".into());
    }
    if has(&["GEOCCS[", "GEODCRS[", "GEODETICCRS["]) && !has(&["GEOGCS[", "GEOGCRS[", "GEOGRAPHICCRS["]) {
        return Some("geocentric (WKT GEOCCS/GEODCRS: earth-centred x, y, z), not a projected plane in metres".into());
    }
    if has(&["GEOGCS[", "GEOGCRS[", "GEOGRAPHICCRS["]) {
        let code = epsg_from_wkt(s.as_bytes()).map(|c| format!("EPSG:{c}")).unwrap_or_else(|| "no EPSG code".into());
        return Some(format!("geographic only (WKT GEOGCS/GEOGCRS, {code}: latitude and longitude in degrees), not a projected CRS in metres"));
    }
    None
}

/// A streaming reader over one LAS/LAZ file.
pub struct CloudReader {
    info: CloudInfo,
    reader: las::Reader,
    data: las::PointData,
    next: u64,
}

impl CloudReader {
    /// Open and check a LAS/LAZ file.
    pub fn open(path: &Path) -> Result<Self, LasError> {
        let io = |e| LasError::Io { path: path.to_path_buf(), source: e };
        let mut f = File::open(path).map_err(io)?;
        let file_len = f.metadata().map_err(io)?.len();
        let mut sig = [0u8; 4];
        let got = f.read(&mut sig).map_err(io)?;
        if got < 4 || &sig != b"LASF" {
            return Err(LasError::Signature { path: path.into(), found: String::from_utf8_lossy(&sig[..got]).into_owned() });
        }
        f.seek(SeekFrom::Start(0)).map_err(io)?;
        let raw = las::raw::Header::read_from(&mut f)
            .map_err(|e| LasError::Header { path: path.into(), message: e.to_string() })?;
        let mut warnings: Vec<String> = Vec::new();
        let room = u64::from(raw.offset_to_point_data).saturating_sub(u64::from(raw.header_size));
        let max_vlrs = room / VLR_HEADER_BYTES;
        let patch = if u64::from(raw.number_of_variable_length_records) > max_vlrs {
            warnings.push(format!(
                "header claims {} VLRs but only {} fit before the point data at byte {}; reading {}",
                raw.number_of_variable_length_records, max_vlrs, raw.offset_to_point_data, max_vlrs
            ));
            Some((max_vlrs as u32).to_le_bytes())
        } else {
            None
        };
        let compressed = raw.point_data_record_format & 0x80 != 0 || raw.point_data_record_format & 0x40 != 0;
        f.seek(SeekFrom::Start(0)).map_err(io)?;
        let patched = PatchedFile { inner: BufReader::with_capacity(1 << 20, f), pos: 0, nvlr: patch };
        let opened = catch_unwind(AssertUnwindSafe(|| las::Reader::new(patched)));
        let reader = match opened {
            Ok(Ok(r)) => r,
            Ok(Err(e)) => return Err(LasError::Header { path: path.into(), message: e.to_string() }),
            Err(p) => return Err(LasError::Header { path: path.into(), message: panic_message(p) }),
        };
        let h = reader.header();
        let n_points = h.number_of_points();
        let fmt = h.point_format();
        if !fmt.is_compressed {
            let need = n_points.saturating_mul(u64::from(fmt.len()));
            let offset = u64::from(raw.offset_to_point_data);
            let have = file_len.saturating_sub(offset);
            if have < need {
                return Err(LasError::Truncated { path: path.into(), expected: n_points, need, offset, have });
            }
        }
        let b = h.bounds();
        let geotiff = match h.get_geotiff_crs() {
            Ok(g) => g,
            Err(e) => {
                warnings.push(format!("GeoTIFF CRS keys cannot be read ({e}); ignoring them"));
                None
            }
        };
        let crs_refusal = crs_refusal(geotiff.as_ref(), h.get_wkt_crs_bytes());
        let epsg = geotiff
            .as_ref()
            .and_then(|g| g.get_projected_crs_geo_key_value())
            .map(i32::from)
            .filter(|c| (1024..32767).contains(c))
            .or_else(|| h.get_wkt_crs_bytes().and_then(epsg_from_wkt));
        let info = CloudInfo {
            path: path.into(),
            version: format!("{}.{}", h.version().major, h.version().minor),
            point_format: fmt.to_u8().unwrap_or(255),
            compressed: compressed || fmt.is_compressed,
            n_points,
            min: [b.min.x, b.min.y, b.min.z],
            max: [b.max.x, b.max.y, b.max.z],
            has_gps_time: fmt.has_gps_time,
            scale: [h.transforms().x.scale, h.transforms().y.scale, h.transforms().z.scale],
            offset: [h.transforms().x.offset, h.transforms().y.offset, h.transforms().z.offset],
            epsg,
            crs_refusal,
            warnings,
        };
        let data = las::PointDataBuilder::new().for_header(h).build();
        Ok(Self { info, reader, data, next: 0 })
    }

    /// What the header says.
    pub fn info(&self) -> &CloudInfo {
        &self.info
    }

    /// Read the next batch of up to `n` points into `out` (its vectors are
    /// reused). Returns false at the end of the file.
    pub fn next_batch(&mut self, n: u64, out: &mut Batch) -> Result<bool, LasError> {
        let remaining = self.info.n_points - self.next;
        if remaining == 0 {
            return Ok(false);
        }
        let want = n.min(remaining);
        let path = &self.info.path;
        let first = self.next;
        let got = match catch_unwind(AssertUnwindSafe(|| self.reader.fill_points(want, &mut self.data))) {
            Ok(Ok(g)) => g,
            Ok(Err(e)) => {
                return Err(LasError::Decode { path: path.clone(), first, last: first + want, message: e.to_string() });
            }
            Err(p) => return Err(LasError::Decode { path: path.clone(), first, last: first + want, message: panic_message(p) }),
        };
        if got == 0 {
            return Err(LasError::ShortRead { path: path.clone(), read: first, expected: self.info.n_points });
        }
        out.first = first;
        out.x.clear();
        out.y.clear();
        out.z.clear();
        out.intensity.clear();
        out.classification.clear();
        out.x.extend(self.data.x());
        out.y.extend(self.data.y());
        out.z.extend(self.data.z());
        out.intensity.extend(self.data.intensity());
        out.classification.extend(self.data.classification());
        match self.data.gps_time() {
            Some(t) => {
                let v = out.gps_time.get_or_insert_with(Vec::new);
                v.clear();
                v.extend(t);
            }
            None => out.gps_time = None,
        }
        for i in 0..out.x.len() {
            let (x, y, z) = (out.x[i], out.y[i], out.z[i]);
            if !(x.is_finite() && y.is_finite() && z.is_finite()) {
                return Err(LasError::NotFinite { path: path.clone(), index: first + i as u64, x, y, z });
            }
        }
        self.next += got;
        Ok(true)
    }

    /// The GPS time range of `runs` runs of `run_len` points spread evenly over
    /// the file (the first and the last points included), read by seeking:
    /// a cheap look at the points' clock before anything is loaded. None
    /// without GPS time or points; a file that cannot seek gives the first run only.
    pub fn sample_time_range(&mut self, runs: u64, run_len: u64) -> Result<Option<(f64, f64)>, LasError> {
        let n = self.info.n_points;
        if n == 0 || !self.info.has_gps_time {
            return Ok(None);
        }
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let mut batch = Batch::default();
        let runs = runs.max(2);
        for r in 0..runs {
            let start = ((n.saturating_sub(run_len)) as u128 * r as u128 / (runs - 1) as u128) as u64;
            if r > 0 {
                let sought = catch_unwind(AssertUnwindSafe(|| self.reader.seek(start)));
                if !matches!(sought, Ok(Ok(()))) {
                    break;
                }
            }
            self.next = start;
            if !self.next_batch(run_len, &mut batch)? {
                break;
            }
            for t in batch.gps_time.iter().flatten().filter(|t| t.is_finite()) {
                lo = lo.min(*t);
                hi = hi.max(*t);
            }
        }
        Ok((lo <= hi).then_some((lo, hi)))
    }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn wkt_epsg_is_the_projected_crs_not_its_parts_or_the_vertical() {
        let w = br#"COMPD_CS["x",PROJCS["NAD83(HARN) / Oregon GIC Lambert (ft)",GEOGCS["NAD83(HARN)",AUTHORITY["EPSG","4152"]],UNIT["foot",0.3048,AUTHORITY["EPSG","9002"]],AUTHORITY["EPSG","2994"]],VERT_CS["NAVD88 height (ftUS)",AUTHORITY["EPSG","6360"]]]"#;
        assert_eq!(epsg_from_wkt(w), Some(2994));
        let w2 = br#"PROJCRS["Amersfoort / RD New",BASEGEOGCRS["Amersfoort",ID["EPSG",4289]],ID["EPSG",28992]]"#;
        assert_eq!(epsg_from_wkt(w2), Some(28992));
        assert_eq!(epsg_from_wkt(br#"LOCAL_CS["x"]"#), None);
    }
}
