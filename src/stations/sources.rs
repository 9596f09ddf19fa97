//! Where station scans come from, and one station's points in the common frame.

use std::path::{Path, PathBuf};

use super::StationError;
use super::e57::{self, E57Scan};
use super::pcd::PcdScan;
use super::pose::Pose;
use crate::ingest::las::{Batch, CloudReader};

/// Points handed to a visitor at a time.
pub const VISIT_BATCH: usize = 1 << 16;

/// A scan made from stations, as given on the command line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum StationSource {
    /// An E57 file: one scan per station, each with its pose.
    E57(PathBuf),
    /// A folder of registered PCD files, each with its `VIEWPOINT`.
    PcdFolder(PathBuf),
    /// LAS/LAZ files, one per station, with a stations CSV.
    LasWithCsv {
        /// The stations CSV.
        csv: PathBuf,
        /// The clouds.
        clouds: Vec<PathBuf>,
    },
}

impl StationSource {
    /// What the inputs are: a station source, or `None` for one hand-held cloud.
    pub fn detect(inputs: &[PathBuf], stations_csv: Option<&Path>) -> Option<Self> {
        if let Some(csv) = stations_csv {
            return Some(Self::LasWithCsv { csv: csv.to_path_buf(), clouds: inputs.to_vec() });
        }
        match inputs {
            [one] if one.is_dir() => Some(Self::PcdFolder(one.clone())),
            [one] if one.extension().is_some_and(|e| e.eq_ignore_ascii_case("e57")) => Some(Self::E57(one.clone())),
            _ => None,
        }
    }

    /// A label for the dataset's source: the file or folder.
    pub fn label(&self) -> String {
        match self {
            Self::E57(p) | Self::PcdFolder(p) => p.display().to_string(),
            Self::LasWithCsv { csv, clouds } => format!("{} ({} clouds)", csv.display(), clouds.len()),
        }
    }

    /// The default dataset name: the file's or folder's stem.
    pub fn stem(&self) -> PathBuf {
        match self {
            Self::E57(p) | Self::PcdFolder(p) => p.clone(),
            Self::LasWithCsv { csv, .. } => csv.clone(),
        }
    }

    /// The stations, in their order.
    pub fn open(&self) -> Result<Vec<Station>, StationError> {
        match self {
            Self::E57(p) => Ok(e57::scans(p)?
                .into_iter()
                .map(|s| Station { name: s.name.clone(), origin: s.pose.translation, scan: Scan::E57(s) })
                .collect()),
            Self::PcdFolder(dir) => pcd_folder(dir),
            Self::LasWithCsv { csv, clouds } => las_with_csv(csv, clouds),
        }
    }
}

/// One station.
#[derive(Debug, Clone)]
pub struct Station {
    /// Its name (file stem, scan name or CSV `station`).
    pub name: String,
    /// The scanner's origin in the common frame.
    pub origin: [f64; 3],
    /// Its points.
    pub scan: Scan,
}

/// A station's points.
#[derive(Debug, Clone)]
pub enum Scan {
    /// A registered PCD file (points in the common frame).
    Pcd(PcdScan),
    /// A LAS/LAZ file, in the common frame (`pose` None) or in the scanner's frame.
    Las {
        /// The file.
        path: PathBuf,
        /// Scanner frame → common frame.
        pose: Option<Pose>,
    },
    /// A scan of an E57 file (its pose applied on reading).
    E57(E57Scan),
    /// Points in memory, in the common frame (tests, simulated stations).
    Memory(Vec<[f64; 3]>),
}

impl Station {
    /// Visit the station's points in the common frame, in batches; returns how many.
    pub fn visit(&self, f: &mut dyn FnMut(&[[f64; 3]]) -> Result<(), StationError>) -> Result<u64, StationError> {
        match &self.scan {
            Scan::Pcd(p) => {
                let pts = p.points()?;
                for c in pts.chunks(VISIT_BATCH) {
                    f(c)?;
                }
                Ok(pts.len() as u64)
            }
            Scan::Memory(pts) => {
                for c in pts.chunks(VISIT_BATCH) {
                    f(c)?;
                }
                Ok(pts.len() as u64)
            }
            Scan::E57(s) => s.visit(VISIT_BATCH, f),
            Scan::Las { path, pose } => {
                let mut r = CloudReader::open(path)?;
                let mut b = Batch::default();
                let mut buf = Vec::with_capacity(VISIT_BATCH);
                let mut n = 0u64;
                while r.next_batch(VISIT_BATCH as u64, &mut b)? {
                    buf.clear();
                    for i in 0..b.len() {
                        let p = [b.x[i], b.y[i], b.z[i]];
                        buf.push(pose.map_or(p, |q| q.apply(p)));
                    }
                    n += buf.len() as u64;
                    f(&buf)?;
                }
                Ok(n)
            }
        }
    }
}

/// Sort key that puts `scan2` before `scan10`: text and numbers in turn.
pub fn natural_key(s: &str) -> Vec<(String, u64)> {
    let mut out = Vec::new();
    let mut text = String::new();
    let mut num: Option<u64> = None;
    for c in s.chars() {
        match (c.to_digit(10), num) {
            (Some(d), Some(n)) => num = Some(n.saturating_mul(10).saturating_add(u64::from(d))),
            (Some(d), None) => num = Some(u64::from(d)),
            (None, Some(n)) => {
                out.push((std::mem::take(&mut text), n));
                num = None;
                text.push(c);
            }
            (None, None) => text.push(c),
        }
    }
    out.push((text, num.unwrap_or(0)));
    out
}

fn pcd_folder(dir: &Path) -> Result<Vec<Station>, StationError> {
    let rd = std::fs::read_dir(dir).map_err(|e| StationError::Io { path: dir.to_path_buf(), what: format!("cannot list: {e}") })?;
    let mut files: Vec<PathBuf> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("pcd")))
        .collect();
    if files.is_empty() {
        return Err(StationError::NoStations { path: dir.to_path_buf(), what: "the folder holds no .pcd file".into() });
    }
    files.sort_by_key(|p| natural_key(&p.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()));
    files
        .into_iter()
        .map(|p| {
            let scan = PcdScan::open(&p)?;
            if !scan.header.has_viewpoint {
                return Err(StationError::Pcd { path: p.clone(), what: "no VIEWPOINT line: the scanner's origin is unknown (a station scan needs its pose)".into() });
            }
            let name = p.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
            Ok(Station { name, origin: scan.header.viewpoint.translation, scan: Scan::Pcd(scan) })
        })
        .collect()
}

fn las_with_csv(csv: &Path, clouds: &[PathBuf]) -> Result<Vec<Station>, StationError> {
    let rows = super::csv::read(csv)?;
    let stem = |p: &PathBuf| p.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let by_name = rows.iter().all(|r| clouds.iter().filter(|c| stem(c) == r.name).count() == 1);
    if !by_name && rows.len() != clouds.len() {
        return Err(StationError::Csv {
            path: csv.to_path_buf(),
            line: 0,
            what: format!(
                "{} stations but {} clouds: give one cloud per station, named after its station (e.g. {}.laz) or in the order of the rows",
                rows.len(),
                clouds.len(),
                rows[0].name
            ),
        });
    }
    Ok(rows
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let path = if by_name { clouds.iter().find(|c| stem(c) == r.name).cloned().expect("matched") } else { clouds[i].clone() };
            Station { name: r.name.clone(), origin: r.origin, scan: Scan::Las { path, pose: r.pose } }
        })
        .collect())
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn scan_files_sort_as_numbers() {
        let mut v = vec!["scan10.pcd", "scan2.pcd", "scan1.pcd"];
        v.sort_by_key(|s| natural_key(s));
        assert_eq!(v, ["scan1.pcd", "scan2.pcd", "scan10.pcd"]);
    }

    #[test]
    fn inputs_are_told_apart() {
        let dir = std::env::temp_dir();
        assert_eq!(StationSource::detect(&[dir.clone()], None), Some(StationSource::PcdFolder(dir)));
        assert_eq!(StationSource::detect(&["a.E57".into()], None), Some(StationSource::E57("a.E57".into())));
        assert_eq!(StationSource::detect(&["a.laz".into()], None), None);
        assert!(matches!(StationSource::detect(&["a.laz".into()], Some(Path::new("s.csv"))), Some(StationSource::LasWithCsv { .. })));
    }
}
