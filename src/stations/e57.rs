//! E57 files (ASTM E2807): one scan per station, each with its pose (the
//! rigid transform of its scanner's frame into the file's frame). Read and
//! written with the `e57` crate; the pose is checked to be rigid before any
//! point is read, then applied to every point here.

use std::path::{Path, PathBuf};

use e57::{CartesianCoordinate, E57Reader, E57Writer, Record, RecordValue, Transform};

use super::StationError;
use super::pose::Pose;

fn err(path: &Path, what: impl Into<String>) -> StationError {
    StationError::E57 { path: path.to_path_buf(), what: what.into() }
}

/// One scan of an E57 file.
#[derive(Debug, Clone)]
pub struct E57Scan {
    /// The file.
    pub path: PathBuf,
    /// Index of the scan in the file.
    pub index: usize,
    /// Its name (the scan's `name`, else its number from 1).
    pub name: String,
    /// Its pose (identity when the file gives none).
    pub pose: Pose,
    /// Points it holds.
    pub records: u64,
}

fn pose_of(t: Option<&Transform>) -> Result<Pose, String> {
    match t {
        None => Ok(Pose::identity()),
        Some(t) => {
            let r = &t.rotation;
            let p = &t.translation;
            Pose::from_quaternion([p.x, p.y, p.z], [r.w, r.x, r.y, r.z])
        }
    }
}

/// The scans of an E57 file with their poses.
pub fn scans(path: &Path) -> Result<Vec<E57Scan>, StationError> {
    let r = E57Reader::from_file(path).map_err(|e| err(path, format!("cannot read as E57: {e}")))?;
    let clouds = r.pointclouds();
    if clouds.is_empty() {
        return Err(StationError::NoStations { path: path.to_path_buf(), what: "the E57 file holds no scan (data3D is empty)".into() });
    }
    let mut out = Vec::with_capacity(clouds.len());
    for (i, pc) in clouds.iter().enumerate() {
        let name = pc.name.clone().filter(|n| !n.trim().is_empty()).unwrap_or_else(|| (i + 1).to_string());
        if !pc.has_cartesian() && !pc.has_spherical() {
            return Err(err(path, format!("scan {name} has neither Cartesian nor spherical coordinates")));
        }
        let pose = pose_of(pc.transform.as_ref()).map_err(|why| StationError::NotRigid { station: format!("{name} ({} scan {})", path.display(), i + 1), why })?;
        out.push(E57Scan { path: path.to_path_buf(), index: i, name, pose, records: pc.records });
    }
    Ok(out)
}

impl E57Scan {
    /// Visit the scan's valid points in the file's frame, in batches.
    pub fn visit(&self, batch: usize, f: &mut dyn FnMut(&[[f64; 3]]) -> Result<(), StationError>) -> Result<u64, StationError> {
        let mut r = E57Reader::from_file(&self.path).map_err(|e| err(&self.path, format!("cannot read as E57: {e}")))?;
        let pcs = r.pointclouds();
        let pc = pcs.get(self.index).ok_or_else(|| err(&self.path, format!("scan {} is gone", self.index + 1)))?;
        let mut it = r.pointcloud_simple(pc).map_err(|e| err(&self.path, format!("scan {}: {e}", self.name)))?;
        // The pose is applied here, after it was checked to be rigid.
        it.apply_pose(false);
        it.spherical_to_cartesian(true);
        let mut buf = Vec::with_capacity(batch);
        let mut n = 0u64;
        for p in it {
            let p = p.map_err(|e| err(&self.path, format!("scan {}: point {n}: {e}", self.name)))?;
            if let CartesianCoordinate::Valid { x, y, z } = p.cartesian {
                buf.push(self.pose.apply([x, y, z]));
                n += 1;
                if buf.len() == batch {
                    f(&buf)?;
                    buf.clear();
                }
            }
        }
        if !buf.is_empty() {
            f(&buf)?;
        }
        Ok(n)
    }
}

/// One station to write: its pose and its points in the scanner's frame.
#[derive(Debug, Clone)]
pub struct ScanToWrite {
    /// The scan's name.
    pub name: String,
    /// Scanner pose in the file's frame.
    pub pose: Pose,
    /// Points in the scanner's frame.
    pub points: Vec<[f64; 3]>,
}

fn quaternion_of(p: &Pose) -> [f64; 4] {
    let m = nalgebra::Matrix3::from_fn(|i, j| p.rotation[i][j]);
    let q = nalgebra::UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(m));
    [q.w, q.i, q.j, q.k]
}

/// Write scans as an E57 file, one `data3D` entry per station with its pose.
pub fn write(path: &Path, scans: &[ScanToWrite]) -> Result<(), StationError> {
    let e = |what: &str, x: e57::Error| err(path, format!("{what}: {x}"));
    let mut w = E57Writer::from_file(path, "indoorload-stations").map_err(|x| e("cannot create", x))?;
    for (i, s) in scans.iter().enumerate() {
        let proto = vec![Record::CARTESIAN_X_F64, Record::CARTESIAN_Y_F64, Record::CARTESIAN_Z_F64];
        let mut pc = w.add_pointcloud(&format!("indoorload-scan-{i}"), proto).map_err(|x| e("scan", x))?;
        pc.set_name(Some(s.name.clone()));
        let q = quaternion_of(&s.pose);
        let t = s.pose.translation;
        pc.set_transform(Some(Transform {
            rotation: e57::Quaternion { w: q[0], x: q[1], y: q[2], z: q[3] },
            translation: e57::Translation { x: t[0], y: t[1], z: t[2] },
        }));
        for p in &s.points {
            pc.add_point(vec![RecordValue::Double(p[0]), RecordValue::Double(p[1]), RecordValue::Double(p[2])]).map_err(|x| e("point", x))?;
        }
        pc.finalize().map_err(|x| e("scan", x))?;
    }
    w.finalize().map_err(|x| e("finish", x))?;
    Ok(())
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn scans_written_with_their_poses_read_back_in_the_files_frame() {
        let path = std::env::temp_dir().join(format!("indoorload-e57-{}.e57", std::process::id()));
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let turned = Pose::from_quaternion([5.0, 1.0, 1.5], [h, 0.0, 0.0, h]).unwrap();
        let scans_in = [
            ScanToWrite { name: "A".into(), pose: Pose::at([0.0, 0.0, 1.5]), points: vec![[1.0, 0.0, 0.0], [0.0, 2.0, -1.5]] },
            ScanToWrite { name: "B".into(), pose: turned, points: vec![[1.0, 0.0, 0.0]] },
        ];
        write(&path, &scans_in).unwrap();
        let s = scans(&path).unwrap();
        assert_eq!(s.iter().map(|s| s.name.as_str()).collect::<Vec<_>>(), ["A", "B"]);
        assert_eq!(s[1].pose.translation, [5.0, 1.0, 1.5]);
        let mut got = Vec::new();
        s[1].visit(1000, &mut |b| {
            got.extend_from_slice(b);
            Ok(())
        })
        .unwrap();
        assert!((got[0][0] - 5.0).abs() < 1e-9 && (got[0][1] - 2.0).abs() < 1e-9 && (got[0][2] - 1.5).abs() < 1e-9, "{got:?}");
        std::fs::remove_file(path).unwrap();
    }
}
