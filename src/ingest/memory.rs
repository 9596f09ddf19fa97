//! An estimate of an ingest's peak memory, made from the header before
//! anything is loaded, and the refusal when it is above `--max-memory` (by
//! default the machine's available memory, `MemAvailable` of /proc/meminfo).
//!
//! # Algorithm
//! What an ingest keeps in memory grows with the occupied voxels, not with
//! the points (they stream through): the voxel map, the thinned cloud for the
//! MAT (one centroid per occupied cube of `mat.thin_to`, 5 cm by default:
//! about two a voxel on the built-in scenes), its medial balls and k-d trees. An indoor scan's occupied voxels are
//! its surfaces: floors, ceilings, walls and furniture, about
//! [`OCCUPANCY_FACTOR`] voxel layers over the footprint of each storey. So
//!
//! ```text
//! storeys  = max(1, ceil((z_max − z_min) / STOREY_HEIGHT_M))
//! voxels   = min(points, storeys · (x_max − x_min)(y_max − y_min) / voxel² · OCCUPANCY_FACTOR)
//! estimate = BASE_BYTES + voxels · BYTES_PER_VOXEL
//! ```
//!
//! The constants are measured: the built-in `tiny` and `office` scenes
//! (30 m² and 195 m², one storey) had 4.7 and 5.0 voxel layers and peaked
//! at 74 MB and 383 MB, 1.8 kB per voxel over a 22 MB base; the constants
//! round those up, so the estimate is a little above what a run takes.
//!
//! # Examples
//! ```
//! use indoorload::ingest::memory::estimate;
//! let e = estimate([0.0, 0.0, 0.0], [20.0, 10.0, 2.8], 1_600_000, 0.07);
//! assert_eq!(e.storeys, 1);
//! assert!(e.bytes > 300 << 20 && e.bytes < 600 << 20, "{}", e.bytes >> 20);
//! ```

use super::{IngestError, IngestRequest, las::CloudInfo};

/// Storey height for counting storeys in the header's z range, m.
pub const STOREY_HEIGHT_M: f64 = 3.0;
/// Occupied voxel layers over a storey's footprint (measured 4.7–5.0).
pub const OCCUPANCY_FACTOR: f64 = 6.0;
/// Memory of everything that does not grow with the scan (measured 22 MB).
pub const BASE_BYTES: u64 = 32 << 20;
/// Memory per occupied voxel through the whole extraction (measured 1.8 kB).
pub const BYTES_PER_VOXEL: u64 = 2048;

/// The estimate and what it was made of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Peak bytes.
    pub bytes: u64,
    /// Occupied voxels expected.
    pub voxels: u64,
    /// Footprint of the bounds, m².
    pub area_m2: f64,
    /// Storeys in the z range.
    pub storeys: u64,
}

/// Bytes on the database server of a point, in its patch (measured: 8.6–12.9
/// over the 17 pooled buildings of `scripts/score-random.sh`).
pub const DISK_BYTES_PER_POINT: u64 = 13;
/// Bytes on the database server of an occupied voxel, with everything derived
/// from it (its rows and indexes, the trajectory and wall voxels, the medial
/// points): 720–870 measured over the same buildings.
pub const DISK_BYTES_PER_VOXEL: u64 = 900;

/// The disk space a dataset takes on the database server, bytes: its points
/// and the voxels [`estimate`] expects ([`DISK_BYTES_PER_POINT`],
/// [`DISK_BYTES_PER_VOXEL`]).
pub fn disk_bytes(n_points: u64, e: &Estimate) -> u64 {
    n_points.saturating_mul(DISK_BYTES_PER_POINT).saturating_add(e.voxels.saturating_mul(DISK_BYTES_PER_VOXEL))
}

/// The peak memory of loading and processing a cloud with header bounds
/// `min`..`max` and `n_points` points on voxels of `voxel_size` m.
pub fn estimate(min: [f64; 3], max: [f64; 3], n_points: u64, voxel_size: f64) -> Estimate {
    let area_m2 = ((max[0] - min[0]) * (max[1] - min[1])).max(0.0);
    let storeys = ((max[2] - min[2]) / STOREY_HEIGHT_M).ceil().max(1.0) as u64;
    let surface = storeys as f64 * area_m2 / (voxel_size * voxel_size) * OCCUPANCY_FACTOR;
    let voxels = (surface.min(n_points as f64)).max(0.0) as u64;
    Estimate { bytes: BASE_BYTES + voxels.saturating_mul(BYTES_PER_VOXEL), voxels, area_m2, storeys }
}

/// `MemAvailable` of /proc/meminfo, bytes (None where unknown).
pub fn available() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/meminfo").ok()?;
    let kb: u64 = s.lines().find(|l| l.starts_with("MemAvailable:"))?.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Parse a size: bytes, or a number with `K`/`M`/`G`/`T` (`KiB`, `MB`, … powers of 1024).
pub fn parse_size(s: &str) -> Result<u64, String> {
    let t = s.trim();
    let split = t.find(|c: char| !(c.is_ascii_digit() || c == '.')).unwrap_or(t.len());
    let (num, unit) = t.split_at(split);
    let v: f64 = num.parse().map_err(|_| format!("{s:?}: expected a size such as 512MiB, 8GiB or 2G"))?;
    let shift = match unit.trim().to_ascii_uppercase().trim_end_matches('B').trim_end_matches('I') {
        "" => 0,
        "K" => 10,
        "M" => 20,
        "G" => 30,
        "T" => 40,
        _ => return Err(format!("{s:?}: unknown unit {unit:?} (K, M, G, T)")),
    };
    Ok((v * (1u64 << shift) as f64) as u64)
}

/// Refuse the ingest of `info` when its estimate `e` is above `--max-memory` (or, without
/// it, above the available memory).
pub fn check(req: &IngestRequest, info: &CloudInfo, e: &Estimate) -> Result<(), IngestError> {
    let (limit, from) = match req.max_memory {
        Some(m) => (m, "--max-memory".to_string()),
        None => match available() {
            Some(a) => (a, "the available memory, MemAvailable; set --max-memory to allow more".to_string()),
            None => return Ok(()),
        },
    };
    tracing::debug!("estimated peak memory {} MiB ({} voxels), limit {} MiB", e.bytes >> 20, e.voxels, limit >> 20);
    if e.bytes > limit {
        return Err(IngestError::TooMuchMemory {
            path: req.cloud.clone(),
            estimate_mib: e.bytes >> 20,
            limit_mib: limit >> 20,
            limit_from: from,
            voxels: e.voxels,
            area_m2: e.area_m2,
            storeys: e.storeys,
            voxel_size: req.config.voxel.size,
            n_points: info.n_points,
        });
    }
    Ok(())
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn the_estimate_covers_the_measured_scenes() {
        // tiny: 30 m², 28 700 voxels, 74 MB peak; office: 195 m², 198 531 voxels, 383 MB.
        for (max, n, voxels, peak) in [([7.8, 3.83, 2.7], 149_379u64, 28_700u64, 74_346_496u64), ([19.83, 9.84, 2.84], 1_633_505, 198_531, 383_143_936)] {
            let e = estimate([0.0; 3], max, n, 0.07);
            assert!(e.voxels >= voxels && e.voxels < voxels * 3 / 2, "{e:?} vs {voxels}");
            assert!(e.bytes >= peak && e.bytes < peak * 2, "{e:?} vs {peak}");
        }
        // Never more voxels than points; storeys from the height.
        assert_eq!(estimate([0.0; 3], [100.0, 100.0, 9.5], 1000, 0.07).voxels, 1000);
        assert_eq!(estimate([0.0; 3], [100.0, 100.0, 9.5], u64::MAX, 0.07).storeys, 4);
    }

    #[test]
    fn sizes_parse() {
        assert_eq!(parse_size("512MiB").unwrap(), 512 << 20);
        assert_eq!(parse_size("8G").unwrap(), 8 << 30);
        assert_eq!(parse_size("1.5GB").unwrap(), 3 << 29);
        assert_eq!(parse_size("1000").unwrap(), 1000);
        assert!(parse_size("lots").is_err());
        assert!(parse_size("5X").is_err());
    }
}
