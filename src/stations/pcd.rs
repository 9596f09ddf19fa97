//! PCD files (PCL's Point Cloud Data, v0.5–0.7) with a `VIEWPOINT`: one
//! station's scan. `DATA ascii`, `binary` (records one after another) and
//! `binary_compressed` (an LZF block of the fields one after another) are read.
//!
//! A registered station file holds its points in the common frame and gives
//! its scanner's pose in that frame as `VIEWPOINT tx ty tz qw qx qy qz`: the
//! station's origin is that translation. Points that are not finite (the holes
//! of an organised cloud) are skipped.

use std::path::{Path, PathBuf};

use super::StationError;
use super::lzf;
use super::pose::Pose;

/// How the data section is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    /// Text, one point a line.
    Ascii,
    /// Records of all fields, point after point.
    Binary,
    /// `compressed size`, `uncompressed size` (u32 each), then LZF data of the
    /// fields one after another (all x, then all y, …).
    BinaryCompressed,
}

/// One field of the header (`FIELDS`, `SIZE`, `TYPE`, `COUNT`).
#[derive(Debug, Clone, PartialEq)]
struct Field {
    name: String,
    size: usize,
    kind: char,
    count: usize,
}

/// What a PCD header says.
#[derive(Debug, Clone, PartialEq)]
pub struct PcdHeader {
    fields: Vec<Field>,
    /// Points in the file (`POINTS`, else `WIDTH` × `HEIGHT`).
    pub n_points: usize,
    /// `VIEWPOINT`: the scanner's pose (identity when absent).
    pub viewpoint: Pose,
    /// Whether the header had a `VIEWPOINT` line.
    pub has_viewpoint: bool,
    /// The data section's encoding.
    pub encoding: Encoding,
    /// Byte offset of the data section.
    data_offset: usize,
}

impl PcdHeader {
    fn record_size(&self) -> usize {
        self.fields.iter().map(|f| f.size * f.count).sum()
    }

    /// Byte offset of field `name` within a record, with its size and type.
    fn locate(&self, name: &str) -> Option<(usize, &Field)> {
        let mut off = 0;
        for f in &self.fields {
            if f.name == name {
                return Some((off, f));
            }
            off += f.size * f.count;
        }
        None
    }
}

fn bad(path: &Path, what: impl Into<String>) -> StationError {
    StationError::Pcd { path: path.to_path_buf(), what: what.into() }
}

/// Parse the header of `bytes` (the whole file).
pub fn parse_header(path: &Path, bytes: &[u8]) -> Result<PcdHeader, StationError> {
    let mut names = Vec::new();
    let mut sizes = Vec::new();
    let mut kinds = Vec::new();
    let mut counts = Vec::new();
    let (mut width, mut height, mut points) = (None, None, None);
    let mut viewpoint = None;
    let mut pos = 0usize;
    let mut line_no = 0usize;
    loop {
        let Some(end) = bytes[pos..].iter().position(|&b| b == b'\n') else {
            return Err(bad(path, "the header ends before its DATA line"));
        };
        let line = String::from_utf8_lossy(&bytes[pos..pos + end]).trim().to_string();
        pos += end + 1;
        line_no += 1;
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let mut words = line.split_whitespace();
        let key = words.next().unwrap_or_default().to_ascii_uppercase();
        let rest: Vec<&str> = words.collect();
        let nums = |what: &str| -> Result<Vec<usize>, StationError> {
            rest.iter()
                .map(|w| w.parse::<usize>().map_err(|_| bad(path, format!("header line {line_no}: {what} {w:?} is not a whole number"))))
                .collect()
        };
        match key.as_str() {
            "VERSION" => {}
            "FIELDS" => names = rest.iter().map(|s| s.to_string()).collect(),
            "SIZE" => sizes = nums("SIZE")?,
            "TYPE" => kinds = rest.iter().map(|s| s.chars().next().unwrap_or('?').to_ascii_uppercase()).collect(),
            "COUNT" => counts = nums("COUNT")?,
            "WIDTH" => width = nums("WIDTH")?.first().copied(),
            "HEIGHT" => height = nums("HEIGHT")?.first().copied(),
            "POINTS" => points = nums("POINTS")?.first().copied(),
            "VIEWPOINT" => {
                let v: Result<Vec<f64>, _> = rest.iter().map(|w| w.parse::<f64>()).collect();
                let v = v.map_err(|_| bad(path, format!("header line {line_no}: VIEWPOINT holds a value that is not a number")))?;
                let [tx, ty, tz, qw, qx, qy, qz] = v[..] else {
                    return Err(bad(path, format!("header line {line_no}: VIEWPOINT needs 7 numbers (tx ty tz qw qx qy qz), found {}", v.len())));
                };
                viewpoint = Some(Pose::from_quaternion([tx, ty, tz], [qw, qx, qy, qz]).map_err(|why| bad(path, format!("VIEWPOINT: {why}")))?);
            }
            "DATA" => {
                let enc = match rest.first().map(|s| s.to_ascii_lowercase()).as_deref() {
                    Some("ascii") => Encoding::Ascii,
                    Some("binary") => Encoding::Binary,
                    Some("binary_compressed") => Encoding::BinaryCompressed,
                    other => return Err(bad(path, format!("header line {line_no}: DATA {other:?} is not ascii, binary or binary_compressed"))),
                };
                if counts.is_empty() {
                    counts = vec![1; names.len()];
                }
                if names.is_empty() || sizes.len() != names.len() || kinds.len() != names.len() || counts.len() != names.len() {
                    return Err(bad(path, format!(
                        "FIELDS ({}), SIZE ({}), TYPE ({}) and COUNT ({}) must name as many fields",
                        names.len(), sizes.len(), kinds.len(), counts.len()
                    )));
                }
                let fields: Vec<Field> = (0..names.len())
                    .map(|i| Field { name: names[i].to_ascii_lowercase(), size: sizes[i], kind: kinds[i], count: counts[i] })
                    .collect();
                let n_points = match (points, width, height) {
                    (Some(p), _, _) => p,
                    (None, Some(w), Some(h)) => w * h,
                    _ => return Err(bad(path, "the header gives neither POINTS nor WIDTH and HEIGHT")),
                };
                let h = PcdHeader {
                    fields,
                    n_points,
                    viewpoint: viewpoint.unwrap_or_else(Pose::identity),
                    has_viewpoint: viewpoint.is_some(),
                    encoding: enc,
                    data_offset: pos,
                };
                for axis in ["x", "y", "z"] {
                    match h.locate(axis) {
                        Some((_, f)) if f.kind == 'F' && (f.size == 4 || f.size == 8) => {}
                        Some((_, f)) => return Err(bad(path, format!("field {axis} is TYPE {} SIZE {}; a coordinate must be F 4 or F 8", f.kind, f.size))),
                        None => return Err(bad(path, format!("the file has no {axis} field (FIELDS {})", names.join(" ")))),
                    }
                }
                return Ok(h);
            }
            _ => {}
        }
    }
}

/// A station's PCD file.
#[derive(Debug, Clone)]
pub struct PcdScan {
    /// The file.
    pub path: PathBuf,
    /// Its header.
    pub header: PcdHeader,
}

impl PcdScan {
    /// Read the header of `path`.
    pub fn open(path: &Path) -> Result<Self, StationError> {
        let bytes = read(path)?;
        Ok(Self { path: path.to_path_buf(), header: parse_header(path, &bytes)? })
    }

    /// Every finite point of the file, as stored.
    pub fn points(&self) -> Result<Vec<[f64; 3]>, StationError> {
        let bytes = read(&self.path)?;
        let h = parse_header(&self.path, &bytes)?;
        let data = &bytes[h.data_offset..];
        let pts = match h.encoding {
            Encoding::Ascii => ascii_points(&self.path, &h, data)?,
            Encoding::Binary => {
                let need = h.n_points * h.record_size();
                if data.len() < need {
                    return Err(bad(&self.path, format!("the data holds {} bytes but {} points of {} bytes need {need}", data.len(), h.n_points, h.record_size())));
                }
                record_points(&h, data)
            }
            Encoding::BinaryCompressed => {
                let word = |at: usize| data.get(at..at + 4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize);
                let (Some(packed), Some(unpacked)) = (word(0), word(4)) else {
                    return Err(bad(&self.path, "the compressed data has no size words"));
                };
                let body = data.get(8..8 + packed).ok_or_else(|| bad(&self.path, format!("the compressed block of {packed} bytes runs past the end of the file")))?;
                let raw = lzf::decompress(body, unpacked).map_err(|e| bad(&self.path, e.to_string()))?;
                if raw.len() < h.n_points * h.record_size() {
                    return Err(bad(&self.path, "the uncompressed data is shorter than POINTS records"));
                }
                column_points(&h, &raw)
            }
        };
        Ok(pts.into_iter().filter(|p| p.iter().all(|v| v.is_finite())).collect())
    }
}

fn read(path: &Path) -> Result<Vec<u8>, StationError> {
    std::fs::read(path).map_err(|e| bad(path, format!("cannot read: {e}")))
}

fn float_at(b: &[u8], size: usize) -> f64 {
    if size == 8 {
        f64::from_le_bytes(b[..8].try_into().expect("8 bytes"))
    } else {
        f64::from(f32::from_le_bytes(b[..4].try_into().expect("4 bytes")))
    }
}

/// `binary`: record after record.
fn record_points(h: &PcdHeader, data: &[u8]) -> Vec<[f64; 3]> {
    let rs = h.record_size();
    let loc: Vec<(usize, usize)> = ["x", "y", "z"].iter().map(|a| h.locate(a).map(|(o, f)| (o, f.size)).expect("checked")).collect();
    (0..h.n_points)
        .map(|i| {
            let r = &data[i * rs..];
            [float_at(&r[loc[0].0..], loc[0].1), float_at(&r[loc[1].0..], loc[1].1), float_at(&r[loc[2].0..], loc[2].1)]
        })
        .collect()
}

/// `binary_compressed`: each field's values for all points, one field after another.
fn column_points(h: &PcdHeader, raw: &[u8]) -> Vec<[f64; 3]> {
    let mut starts = Vec::new();
    let mut off = 0;
    for f in &h.fields {
        starts.push(off);
        off += f.size * f.count * h.n_points;
    }
    let col = |axis: &str| {
        let i = h.fields.iter().position(|f| f.name == axis).expect("checked");
        let f = &h.fields[i];
        (starts[i], f.size * f.count, f.size)
    };
    let (cx, cy, cz) = (col("x"), col("y"), col("z"));
    (0..h.n_points)
        .map(|i| [cx, cy, cz].map(|(start, stride, size)| float_at(&raw[start + i * stride..], size)))
        .collect()
}

/// `ascii`: one point a line, the fields' values in order.
fn ascii_points(path: &Path, h: &PcdHeader, data: &[u8]) -> Result<Vec<[f64; 3]>, StationError> {
    let text = String::from_utf8_lossy(data);
    let col = |axis: &str| {
        let mut c = 0;
        for f in &h.fields {
            if f.name == axis {
                return c;
            }
            c += f.count;
        }
        c
    };
    let (ix, iy, iz) = (col("x"), col("y"), col("z"));
    let mut out = Vec::with_capacity(h.n_points);
    for (n, line) in text.lines().filter(|l| !l.trim().is_empty()).take(h.n_points).enumerate() {
        let w: Vec<&str> = line.split_whitespace().collect();
        let get = |i: usize| -> Result<f64, StationError> {
            let s = w.get(i).ok_or_else(|| bad(path, format!("data line {}: only {} values", n + 1, w.len())))?;
            s.parse::<f64>().or_else(|_| if s.eq_ignore_ascii_case("nan") { Ok(f64::NAN) } else { Err(bad(path, format!("data line {}: {s:?} is not a number", n + 1))) })
        };
        out.push([get(ix)?, get(iy)?, get(iz)?]);
    }
    Ok(out)
}

#[cfg(test)]
mod test {
    use super::*;

    fn header(data: &str) -> String {
        format!("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 1 2 3 1 0 0 0\nPOINTS 2\nDATA {data}\n")
    }

    fn write(name: &str, bytes: &[u8]) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("indoorload-pcd-{}-{name}", std::process::id()));
        std::fs::write(&dir, bytes).unwrap();
        dir
    }

    #[test]
    fn binary_records_and_the_viewpoint_are_read() {
        let mut bytes = header("binary").into_bytes();
        for v in [1.0f32, 2.0, 3.0, 0.0, 4.0, 5.0, 6.0, 0.0] {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        let p = write("bin", &bytes);
        let scan = PcdScan::open(&p).unwrap();
        assert_eq!(scan.header.viewpoint.translation, [1.0, 2.0, 3.0]);
        assert_eq!(scan.points().unwrap(), vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
        std::fs::remove_file(p).unwrap();
    }

    #[test]
    fn binary_compressed_columns_are_read() {
        // Fields one after another: x x y y z z rgb rgb, as 32 literal bytes.
        let mut raw = Vec::new();
        for v in [1.0f32, 4.0, 2.0, 5.0, 3.0, 6.0, 0.0, 0.0] {
            raw.extend_from_slice(&v.to_le_bytes());
        }
        let mut packed = vec![31u8];
        packed.extend_from_slice(&raw);
        let mut bytes = header("binary_compressed").into_bytes();
        bytes.extend_from_slice(&(packed.len() as u32).to_le_bytes());
        bytes.extend_from_slice(&(raw.len() as u32).to_le_bytes());
        bytes.extend_from_slice(&packed);
        let p = write("lzf", &bytes);
        assert_eq!(PcdScan::open(&p).unwrap().points().unwrap(), vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
        std::fs::remove_file(p).unwrap();
    }

    #[test]
    fn ascii_with_a_nan_point_skips_it() {
        let bytes = format!("{}1 2 3 0\nnan nan nan 0\n", header("ascii").replace("WIDTH 2", "WIDTH 2"));
        let p = write("ascii", bytes.as_bytes());
        assert_eq!(PcdScan::open(&p).unwrap().points().unwrap(), vec![[1.0, 2.0, 3.0]]);
        std::fs::remove_file(p).unwrap();
    }

    #[test]
    fn a_short_data_section_is_an_error_naming_the_file() {
        let mut bytes = header("binary").into_bytes();
        bytes.extend_from_slice(&[0u8; 20]);
        let p = write("short", &bytes);
        let e = PcdScan::open(&p).unwrap().points().unwrap_err().to_string();
        assert!(e.contains(&p.display().to_string()) && e.contains("need 32"), "{e}");
        std::fs::remove_file(p).unwrap();
    }

    #[test]
    fn a_header_without_z_is_refused() {
        let text = header("binary").replace("FIELDS x y z rgb", "FIELDS x y w rgb");
        let p = write("noz", text.as_bytes());
        let e = PcdScan::open(&p).unwrap_err().to_string();
        assert!(e.contains("no z field"), "{e}");
        std::fs::remove_file(p).unwrap();
    }
}
