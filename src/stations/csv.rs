//! The stations CSV that goes with LAS/LAZ station clouds:
//! `station,x,y,z` (the scanner's origin in the cloud's frame) and, for a
//! station whose cloud is in the scanner's own frame, `qw,qx,qy,qz` (its
//! rotation into the common frame; the cloud is then turned and moved to the
//! origin). A header row naming the columns is required; columns are matched
//! by name (case-insensitive), comma- or whitespace-separated, `#` starts a
//! comment line.

use std::path::Path;

use super::StationError;
use super::pose::Pose;

/// One row.
#[derive(Debug, Clone, PartialEq)]
pub struct StationRow {
    /// Station name (the `station` column).
    pub name: String,
    /// Scanner origin in the common frame.
    pub origin: [f64; 3],
    /// The rotation of a cloud in the scanner's frame (None: the cloud is in the common frame).
    pub pose: Option<Pose>,
    /// 1-based line.
    pub line: usize,
}

fn err(path: &Path, line: usize, what: impl Into<String>) -> StationError {
    StationError::Csv { path: path.to_path_buf(), line, what: what.into() }
}

/// Read a stations CSV.
pub fn read(path: &Path) -> Result<Vec<StationRow>, StationError> {
    let text = std::fs::read_to_string(path).map_err(|e| err(path, 0, format!("cannot read: {e}")))?;
    parse(path, &text)
}

/// Parse the text of a stations CSV (`path` names it in errors).
pub fn parse(path: &Path, text: &str) -> Result<Vec<StationRow>, StationError> {
    let split = |l: &str| -> Vec<String> { l.split(|c: char| c == ',' || c.is_whitespace()).filter(|s| !s.is_empty()).map(str::to_string).collect() };
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((hline, header)) = lines.next() else { return Err(err(path, 0, "the file is empty: a header `station,x,y,z[,qw,qx,qy,qz]` and one row per station are needed")) };
    let names: Vec<String> = split(header).iter().map(|s| s.to_ascii_lowercase()).collect();
    let col = |n: &str| names.iter().position(|c| c == n);
    let (Some(cs), Some(cx), Some(cy), Some(cz)) = (col("station"), col("x"), col("y"), col("z")) else {
        return Err(err(path, hline + 1, format!("the header {header:?} must name the columns station, x, y, z (and qw, qx, qy, qz for clouds in the scanner's frame)")));
    };
    let quat = [col("qw"), col("qx"), col("qy"), col("qz")];
    if quat.iter().any(Option::is_some) && !quat.iter().all(Option::is_some) {
        return Err(err(path, hline + 1, "the header names some of qw, qx, qy, qz but not all four"));
    }
    let mut rows: Vec<StationRow> = Vec::new();
    for (i, l) in lines {
        let line = i + 1;
        let cells = split(l);
        let cell = |c: usize, name: &str| cells.get(c).cloned().ok_or_else(|| err(path, line, format!("the row has {} columns; column {} ({name}) is missing", cells.len(), c + 1)));
        let num = |c: usize, name: &str| -> Result<f64, StationError> {
            let s = cell(c, name)?;
            s.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| err(path, line, format!("{name} {s:?} is not a finite number")))
        };
        let name = cell(cs, "station")?;
        if rows.iter().any(|r| r.name == name) {
            return Err(err(path, line, format!("station {name:?} is listed twice")));
        }
        let origin = [num(cx, "x")?, num(cy, "y")?, num(cz, "z")?];
        let pose = match quat {
            [Some(w), Some(x), Some(y), Some(z)] => {
                let q = [num(w, "qw")?, num(x, "qx")?, num(y, "qy")?, num(z, "qz")?];
                Some(Pose::from_quaternion(origin, q).map_err(|why| StationError::NotRigid { station: format!("{name} ({}:{line})", path.display()), why })?)
            }
            _ => None,
        };
        rows.push(StationRow { name, origin, pose, line });
    }
    if rows.is_empty() {
        return Err(err(path, 0, "no station rows after the header"));
    }
    Ok(rows)
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn rows_are_matched_by_column_name() {
        let rows = parse(Path::new("s.csv"), "# stations\nz,y,x,station\n1.5,2,3,A\n1.6 4 5 B\n").unwrap();
        assert_eq!(rows[0].name, "A");
        assert_eq!(rows[0].origin, [3.0, 2.0, 1.5]);
        assert_eq!(rows[1].origin, [5.0, 4.0, 1.6]);
        assert!(rows[0].pose.is_none());
    }

    #[test]
    fn a_rotation_column_set_gives_a_pose_at_the_origin() {
        let rows = parse(Path::new("s.csv"), "station,x,y,z,qw,qx,qy,qz\n1,10,20,1.7,0,0,0,1\n").unwrap();
        let p = rows[0].pose.unwrap();
        let q = p.apply([1.0, 0.0, 0.0]);
        assert!((q[0] - 9.0).abs() < 1e-12 && (q[1] - 20.0).abs() < 1e-12, "half a turn about z: {q:?}");
    }

    #[test]
    fn a_bad_row_names_its_line_and_a_scaling_quaternion_its_station() {
        let e = parse(Path::new("s.csv"), "station,x,y,z\n1,0,0,0\n2,0,x,0\n").unwrap_err().to_string();
        assert!(e.starts_with("s.csv:3:") && e.contains("y \"x\""), "{e}");
        let e = parse(Path::new("s.csv"), "station,x,y,z,qw,qx,qy,qz\n7,0,0,0,1,1,0,0\n").unwrap_err().to_string();
        assert!(e.contains("station 7") && e.contains("not a rigid transform"), "{e}");
    }
}
