//! Trajectory text files: GeoSLAM Hub (`%time x y z q0 q1 q2 q3 …`), GeoSLAM
//! Connect (`//world_time, x, y, z, …`), TUM (headerless `t x y z qx qy qz qw`),
//! NavVis (`#nsecs, x, y, z, …`, nanoseconds), plain CSV with a header, and
//! headerless files (first four columns = time, x, y, z). Contract: "Input
//! formats".
//!
//! # Algorithm
//! Lines are split on commas and/or whitespace. Leading lines that start with
//! `#`, `%` or `//`, or that hold a non-numeric token, are header candidates; the
//! last candidate that names a time column and `x`, `y`, `z` (case-insensitive)
//! gives the column positions. Rows may hold more columns than the header names:
//! columns are matched by name and the rest ignored. Without such a header the
//! first four columns are time, x, y, z.

use std::io::BufRead;
use std::path::Path;

pub use crate::model::Sample;

/// A trajectory file that cannot be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TrajectoryError {
    /// The file cannot be opened or read.
    #[error("trajectory {path}: cannot read: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A cell is not a number.
    #[error("trajectory {path}:{line}: column {column} ({name}) is not a number: {value:?}")]
    NotANumber {
        /// The file.
        path: String,
        /// 1-based line number.
        line: usize,
        /// 1-based column.
        column: usize,
        /// Column name.
        name: &'static str,
        /// The cell.
        value: String,
    },
    /// A row has fewer cells than the columns needed.
    #[error("trajectory {path}:{line}: row has {found} columns, column {needed} ({name}) is missing")]
    ShortRow {
        /// The file.
        path: String,
        /// 1-based line number.
        line: usize,
        /// Cells found.
        found: usize,
        /// 1-based column needed.
        needed: usize,
        /// Its name.
        name: &'static str,
    },
    /// A coordinate or time is NaN or infinite.
    #[error("trajectory {path}:{line}: {name} is not finite ({value})")]
    NotFinite {
        /// The file.
        path: String,
        /// 1-based line number.
        line: usize,
        /// Column name.
        name: &'static str,
        /// The value.
        value: f64,
    },
    /// Time goes backwards.
    #[error("trajectory {path}:{line}: time {t} is earlier than the previous sample's {prev}: the trajectory must be sorted by time")]
    Unsorted {
        /// The file.
        path: String,
        /// 1-based line number.
        line: usize,
        /// This sample's time.
        t: f64,
        /// The previous sample's time.
        prev: f64,
    },
    /// A line longer than [`MAX_LINE_BYTES`]: not a trajectory text file.
    #[error("trajectory {path}:{line}: line longer than {max} bytes: this is not a trajectory text file")]
    LineTooLong {
        /// The file.
        path: String,
        /// 1-based line number.
        line: usize,
        /// The longest line read, bytes.
        max: usize,
    },
    /// A line that is not UTF-8 text.
    #[error("trajectory {path}:{line}: not text (invalid UTF-8): this is not a trajectory text file")]
    NotText {
        /// The file.
        path: String,
        /// 1-based line number.
        line: usize,
    },
    /// Two samples at one time in two places.
    #[error("trajectory {path}:{line}: time {t} repeats the previous sample's at another place ({x}, {y}, {z} after {px}, {py}, {pz}): one time has one pose")]
    Repeated {
        /// The file.
        path: String,
        /// 1-based line number.
        line: usize,
        /// The repeated time.
        t: f64,
        /// This sample's position.
        x: f64,
        /// See `x`.
        y: f64,
        /// See `x`.
        z: f64,
        /// The previous sample's position.
        px: f64,
        /// See `px`.
        py: f64,
        /// See `px`.
        pz: f64,
    },
    /// Fewer than two samples.
    #[error("trajectory {path}: has {n} sample(s); at least 2 are needed")]
    TooFew {
        /// The file.
        path: String,
        /// Samples found.
        n: usize,
    },
}

/// Column positions (0-based) and the time unit.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Columns {
    t: usize,
    x: usize,
    y: usize,
    z: usize,
    /// Multiply time by this to get seconds (1e-9 for NavVis `nsecs`).
    t_scale: f64,
}

/// The longest line read, bytes: a trajectory row is under 200 bytes, and a
/// header with every column of a GeoSLAM or NavVis export under 1 KiB. A
/// longer line (a binary file given by mistake) is refused once this much of
/// it is read, so a file of gigabytes without a newline never fills memory.
pub const MAX_LINE_BYTES: usize = 64 * 1024;

/// A row at the previous row's time within this many metres of it is the same
/// sample written twice and is dropped; farther, two poses at one time are refused.
pub const REPEAT_TOLERANCE_M: f64 = 0.001;

const HEADERLESS: Columns = Columns { t: 0, x: 1, y: 2, z: 3, t_scale: 1.0 };

/// The next line of `input` without its line end, read into `buf`; `None` at
/// the end. At most [`MAX_LINE_BYTES`] are read of a line.
fn next_line<'b>(input: &mut impl BufRead, buf: &'b mut Vec<u8>, name: &str, lineno: usize) -> Result<Option<&'b str>, TrajectoryError> {
    use std::io::Read;
    buf.clear();
    let n = input
        .by_ref()
        .take(MAX_LINE_BYTES as u64 + 1)
        .read_until(b'\n', buf)
        .map_err(|e| TrajectoryError::Io { path: name.to_string(), source: e })?;
    if n == 0 {
        return Ok(None);
    }
    if buf.len() > MAX_LINE_BYTES {
        return Err(TrajectoryError::LineTooLong { path: name.into(), line: lineno, max: MAX_LINE_BYTES });
    }
    let text = std::str::from_utf8(buf).map_err(|_| TrajectoryError::NotText { path: name.into(), line: lineno })?;
    Ok(Some(text.trim_end_matches(['\n', '\r'])))
}

fn split(line: &str) -> impl Iterator<Item = &str> {
    line.split(|c: char| c == ',' || c == ';' || c.is_whitespace()).filter(|s| !s.is_empty())
}

fn strip_comment(line: &str) -> (&str, bool) {
    let t = line.trim_start();
    for p in ["//", "#", "%"] {
        if let Some(rest) = t.strip_prefix(p) {
            return (rest, true);
        }
    }
    (t, false)
}

/// Recognise a header line; `None` when it does not name time, x, y and z.
fn parse_header(line: &str) -> Option<Columns> {
    let (body, _) = strip_comment(line);
    let names: Vec<String> = split(body)
        .map(|s| s.trim_matches(|c| c == '%' || c == '#' || c == '"' || c == '/').to_ascii_lowercase())
        .collect();
    let find = |cands: &[&str]| names.iter().position(|n| cands.contains(&n.as_str()));
    let (t, t_scale) = if let Some(i) = find(&["time", "t", "gpstime", "gps_time", "timestamp", "world_time", "sec", "secs", "seconds"]) {
        (i, 1.0)
    } else if let Some(i) = find(&["nsecs", "nsec", "ns", "timestamp_ns", "time_ns"]) {
        (i, 1e-9)
    } else {
        return None;
    };
    let x = find(&["x", "tx", "pos_x", "px"])?;
    let y = find(&["y", "ty", "pos_y", "py"])?;
    let z = find(&["z", "tz", "pos_z", "pz"])?;
    Some(Columns { t, x, y, z, t_scale })
}

fn is_numeric_row(line: &str) -> bool {
    let mut any = false;
    for tok in split(line) {
        if tok.parse::<f64>().is_err() {
            return false;
        }
        any = true;
    }
    any
}

/// Read a whole trajectory file (trajectories are small: 100 Hz × 1 h = 360 k rows).
pub fn read_path(path: &Path) -> Result<Vec<Sample>, TrajectoryError> {
    let name = path.display().to_string();
    let f = std::fs::File::open(path).map_err(|e| TrajectoryError::Io { path: name.clone(), source: e })?;
    read(std::io::BufReader::new(f), &name)
}

/// Read a trajectory from any reader; `name` is used in error messages.
pub fn read(mut input: impl BufRead, name: &str) -> Result<Vec<Sample>, TrajectoryError> {
    let mut cols: Option<Columns> = None;
    let mut in_preamble = true;
    let mut out: Vec<Sample> = Vec::new();
    let mut buf: Vec<u8> = Vec::new();
    for ln in 0.. {
        let lineno = ln + 1;
        let Some(line) = next_line(&mut input, &mut buf, name, lineno)? else { break };
        // A UTF-8 byte-order mark (Windows editors) is not part of the header.
        let trimmed = if ln == 0 { line.trim_start_matches('\u{feff}') } else { line }.trim();
        if trimmed.is_empty() {
            continue;
        }
        let (body, commented) = strip_comment(trimmed);
        if in_preamble && (commented || !is_numeric_row(body)) {
            if let Some(c) = parse_header(trimmed) {
                cols = Some(c);
            } else if !commented && out.is_empty() && cols.is_none() {
                // A first line that is neither numbers nor a usable header.
                let bad = split(body).next().unwrap_or("").to_string();
                return Err(TrajectoryError::NotANumber { path: name.into(), line: lineno, column: 1, name: "time", value: bad });
            }
            continue;
        }
        if commented {
            continue; // comment lines between rows
        }
        in_preamble = false;
        let c = cols.unwrap_or(HEADERLESS);
        let cells: Vec<&str> = split(body).collect();
        let get = |idx: usize, cname: &'static str| -> Result<f64, TrajectoryError> {
            let cell = cells.get(idx).ok_or(TrajectoryError::ShortRow {
                path: name.into(),
                line: lineno,
                found: cells.len(),
                needed: idx + 1,
                name: cname,
            })?;
            let v: f64 = cell.parse().map_err(|_| TrajectoryError::NotANumber {
                path: name.into(),
                line: lineno,
                column: idx + 1,
                name: cname,
                value: cell.to_string(),
            })?;
            if !v.is_finite() {
                return Err(TrajectoryError::NotFinite { path: name.into(), line: lineno, name: cname, value: v });
            }
            Ok(v)
        };
        let t = get(c.t, "time")? * c.t_scale;
        let p = [get(c.x, "x")?, get(c.y, "y")?, get(c.z, "z")?];
        if let Some(prev) = out.last() {
            if t < prev.t {
                return Err(TrajectoryError::Unsorted { path: name.into(), line: lineno, t, prev: prev.t });
            }
            if t == prev.t {
                let moved = (0..3).map(|a| (p[a] - prev.p[a]).powi(2)).sum::<f64>().sqrt();
                if moved > REPEAT_TOLERANCE_M {
                    let [px, py, pz] = prev.p;
                    return Err(TrajectoryError::Repeated { path: name.into(), line: lineno, t, x: p[0], y: p[1], z: p[2], px, py, pz });
                }
                // The same sample written twice (a logger's flush): kept once.
                continue;
            }
        }
        out.push(Sample { t, p });
    }
    if out.len() < 2 {
        return Err(TrajectoryError::TooFew { path: name.into(), n: out.len() });
    }
    Ok(out)
}

#[cfg(test)]
mod test {
    use super::*;
    use std::io::Read;

    fn parse(s: &str) -> Result<Vec<Sample>, TrajectoryError> {
        read(s.as_bytes(), "t.txt")
    }

    #[test]
    fn geoslam_hub_header() {
        let s = parse("%time x y z q0 q1 q2 q3\n10.0 1 2 3 1 0 0 0\n10.01 1.1 2 3 1 0 0 0\n").unwrap();
        assert_eq!(s.len(), 2);
        assert_eq!(s[1].p, [1.1, 2.0, 3.0]);
        assert_eq!(s[1].t, 10.01);
    }

    #[test]
    fn geoslam_connect_comma_header_reordered_columns() {
        let s = parse("//world_time, x, y, z, q0, q1, q2, q3\n5, 1, 2, 3, 1, 0, 0, 0\n6, 4, 5, 6, 1, 0, 0, 0\n").unwrap();
        assert_eq!(s[1].p, [4.0, 5.0, 6.0]);
        let s = parse("x,y,z,time\n1,2,3,100\n4,5,6,101\n").unwrap();
        assert_eq!(s[0].t, 100.0);
        assert_eq!(s[0].p, [1.0, 2.0, 3.0]);
    }

    #[test]
    fn navvis_nanoseconds_are_converted() {
        let s = parse("#nsecs, x, y, z, ori_w\n1500000000000000000, 1, 2, 3, 1\n1500000000500000000, 1, 2, 3, 1\n").unwrap();
        assert!((s[1].t - s[0].t - 0.5).abs() < 1e-3);
        assert!((s[0].t - 1.5e9).abs() < 1.0);
    }

    #[test]
    fn tum_headerless_and_header_with_fewer_columns_than_rows() {
        let s = parse("1.0 0 0 0 0 0 0 1\n2.0 1 1 1 0 0 0 1\n").unwrap();
        assert_eq!(s[1].p, [1.0, 1.0, 1.0]);
        let s = parse("time x y z\n1 0 0 0 9 9 9\n2 1 0 0 9 9 9\n").unwrap();
        assert_eq!(s[1].p, [1.0, 0.0, 0.0]);
    }

    #[test]
    fn binary_bytes_and_a_line_without_end_are_refused_naming_the_line() {
        let e = read(&b"time x y z\n0 0 0 1\n\xff\xfe\x00 1\n"[..], "t.txt").unwrap_err().to_string();
        assert!(e.contains("t.txt:3") && e.contains("not text"), "{e}");
        // A gigabyte without a newline is refused after MAX_LINE_BYTES, not read whole.
        let zeros = std::io::repeat(0).take(1 << 30);
        let e = read(std::io::BufReader::new(zeros), "z.bin").unwrap_err().to_string();
        assert!(e.contains("z.bin:1") && e.contains("longer than 65536 bytes"), "{e}");
        // A last line without a line end is read.
        assert_eq!(parse("0 0 0 1\n1 1 0 1").unwrap().len(), 2);
    }

    #[test]
    fn a_repeated_row_is_kept_once_and_a_repeated_time_elsewhere_is_refused() {
        let t = parse("0 0 0 1.5\n0.1 0.1 0 1.5\n0.1 0.1 0 1.5\n0.2 0.2 0 1.5\n").unwrap();
        assert_eq!(t.iter().map(|s| s.t).collect::<Vec<_>>(), vec![0.0, 0.1, 0.2]);
        let e = parse("0 0 0 1.5\n0.1 0.1 0 1.5\n0.1 0.4 0 1.5\n").unwrap_err().to_string();
        assert!(e.contains("t.txt:3") && e.contains("repeats") && e.contains("0.4"), "{e}");
    }

    #[test]
    fn bad_input_names_line_and_column() {
        let e = parse("time x y z\n1 0 0 0\n2 0 abc 0\n").unwrap_err().to_string();
        assert!(e.contains("t.txt:3") && e.contains("abc") && e.contains("(y)"), "{e}");
        let e = parse("time x y z\n2 0 0 0\n1 0 0 0\n").unwrap_err().to_string();
        assert!(e.contains("t.txt:3") && e.contains("sorted"), "{e}");
        let e = parse("time x y z\n1 0 0 0\n").unwrap_err().to_string();
        assert!(e.contains("1 sample"), "{e}");
        let e = parse("").unwrap_err().to_string();
        assert!(e.contains("0 sample"), "{e}");
        let e = parse("1 0 0 0\n2 0 NaN 0\n").unwrap_err().to_string();
        assert!(e.contains("not finite"), "{e}");
        let e = parse("1 0 0\n").unwrap_err().to_string();
        assert!(e.contains("missing"), "{e}");
    }
}
