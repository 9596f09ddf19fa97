//! Writers: the point cloud (LAZ 1.4 point format 6, or LAS 1.2 point format 1)
//! and the trajectory (GeoSLAM Hub text or CSV).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use las::{Builder, Point, Transform, Vector};

use super::scan::Return;
use super::walk::Pose;
use super::{CloudFormat, SimError, TrajectoryFormat};
use super::geom::V3;

/// Streams points into a LAS/LAZ file; bounds and counts are written on close.
pub struct CloudWriter {
    w: las::Writer<BufWriter<File>>,
    origin: [f64; 3],
    path: std::path::PathBuf,
}

fn las_err(path: &Path, e: las::Error) -> SimError {
    SimError::Las { path: path.to_path_buf(), source: e }
}

impl CloudWriter {
    /// Create `path`; `lo`/`hi` are the scene-local bounds (offsets are chosen from them).
    pub fn create(path: &Path, format: CloudFormat, origin: [f64; 3], lo: V3, hi: V3) -> Result<Self, SimError> {
        let mut b = match format {
            CloudFormat::Laz => Builder::from((1, 4)),
            CloudFormat::Las => Builder::from((1, 2)),
        };
        let pf = match format {
            CloudFormat::Laz => 6,
            CloudFormat::Las => 1,
        };
        b.point_format = las::point::Format::new(pf).map_err(|e| las_err(path, e))?;
        b.point_format.is_compressed = format == CloudFormat::Laz;
        let off = |a: usize| (origin[a] + lo.axis(a)).floor();
        let _ = hi;
        b.transforms = Vector {
            x: Transform { scale: 0.001, offset: off(0) },
            y: Transform { scale: 0.001, offset: off(1) },
            z: Transform { scale: 0.001, offset: off(2) },
        };
        b.date = None;
        b.generating_software = "indoorload simulate".to_string();
        b.system_identifier = "simulated ZEB-REVO-like scan".to_string();
        let header = b.into_header().map_err(|e| las_err(path, e))?;
        let w = las::Writer::from_path(path, header).map_err(|e| las_err(path, e))?;
        Ok(CloudWriter { w, origin, path: path.to_path_buf() })
    }

    /// Write one return; `t0` is the GPS time of the scan start.
    pub fn write(&mut self, r: &Return, t0: f64) -> Result<(), SimError> {
        let p = Point {
            x: r.pos.x + self.origin[0],
            y: r.pos.y + self.origin[1],
            z: r.pos.z + self.origin[2],
            intensity: r.intensity,
            return_number: 1,
            number_of_returns: 1,
            scan_angle: r.angle,
            user_data: r.surface as u8,
            point_source_id: 1,
            gps_time: Some(t0 + r.t),
            ..Default::default()
        };
        self.w.write_point(p).map_err(|e| las_err(&self.path, e))
    }

    /// Finish the file.
    pub fn close(mut self) -> Result<(), SimError> {
        let path = self.path.clone();
        self.w.close().map_err(|e| las_err(&path, e))
    }
}

/// Write the trajectory with drift and origin applied.
pub fn write_trajectory(path: &Path, poses: &[Pose], t0: f64, origin: [f64; 3], drift: impl Fn(f64) -> V3, format: TrajectoryFormat) -> Result<(), SimError> {
    let io = |e| SimError::Io { path: path.to_path_buf(), source: e };
    let f = File::create(path).map_err(io)?;
    let mut w = BufWriter::new(f);
    let sep = match format {
        TrajectoryFormat::Geoslam => {
            writeln!(w, "%time x y z q0 q1 q2 q3").map_err(io)?;
            ' '
        }
        TrajectoryFormat::Csv => {
            writeln!(w, "time,x,y,z,qw,qx,qy,qz").map_err(io)?;
            ','
        }
    };
    for p in poses {
        let d = drift(p.t);
        let q = p.quaternion();
        writeln!(
            w,
            "{:.6}{sep}{:.4}{sep}{:.4}{sep}{:.4}{sep}{:.6}{sep}{:.6}{sep}{:.6}{sep}{:.6}",
            t0 + p.t,
            p.pos.x + d.x + origin[0],
            p.pos.y + d.y + origin[1],
            p.pos.z + d.z + origin[2],
            q[0],
            q[1],
            q[2],
            q[3]
        )
        .map_err(io)?;
    }
    w.flush().map_err(io)
}
