//! Grouping the streamed points into pgpointcloud patches and encoding them
//! as rows of a text COPY into `indoor.point_patch` (see [`crate::db::codec::pcpatch`]).
//!
//! # Layouts
//! * [`PatchLayout::Block`] (default): a patch holds the points of one cube
//!   of `block` metres, in file order, and is written when it holds
//!   `max_points` (a cube seen again later gets another patch). Envelopes of
//!   at most a cube, so the envelope index answers "the points near here" by
//!   reading few patches; every point costs a (small) map lookup and the open
//!   cubes are buffered.
//! * [`PatchLayout::Time`]: `max_points` consecutive points of the file per
//!   patch, a slice of the walk (2000 points: 28 ms of a 72 kHz scanner, a
//!   part of one sweep, spanning the room). Cheapest to build, nothing
//!   buffered, GPS times pack into few bits.
//!
//! Measured (`examples/ingest_bench.rs`, docs/performance.md) on the
//! 10 M-point two-storey scan: 11.61 (block) vs 11.53 (time) bytes a point;
//! load stage 17.1 vs 12.8 s; peak RSS of the whole run 605 vs 489 MiB; a
//! 1 m × 1 m box query reads 196 vs 1509 patches (0.4 M vs 3 M points). The
//! extraction reads every point either way; analysts' spatial queries decide.

//! # Why text COPY
//! `pcpatch` has no binary receive function (pointcloud 1.2.4 leaves
//! `send`/`receive` out of `CREATE TYPE pcpatch`), so a binary COPY cannot
//! carry it; its text input is the hex of the patch WKB, which is what is
//! written here (the rows are otherwise a handful of integers).
//!
//! Memory: the open blocks' points (23 bytes a point in columns, at most
//! `max_points` per block) and a few 1 MiB COPY chunks; when more than
//! [`MAX_BUFFERED`] points wait in open blocks, the fullest half is written.

use bytes::{BufMut, Bytes, BytesMut};

use crate::db::pcpatch::{self, PatchColumns, PatchFormat};
use crate::keyhash::KeyMap;

/// Points waiting in open blocks before the fullest are written early.
pub const MAX_BUFFERED: usize = 8 << 20;
/// A COPY chunk is handed over at about this size.
const CHUNK: usize = 1 << 20;

pub use crate::config::{PatchLayout, PointParams};

/// Columns of the COPY into `indoor.point_patch`.
pub const COPY_COLUMNS: [&str; 5] = ["dataset_id", "id", "first_point", "n_points", "pa"];

/// Builds patches from points and encodes them as text COPY rows.
pub struct PatchWriter {
    format: PatchFormat,
    pcid: u32,
    dataset: i32,
    params: PointParams,
    origin: [f64; 3],
    next_id: i64,
    next_point: i64,
    slice: PatchColumns,
    blocks: KeyMap<(i32, i32, i32), PatchColumns>,
    buffered: usize,
    wkb: Vec<u8>,
    hex: Vec<u8>,
    out: BytesMut,
    patches: u64,
    wkb_bytes: u64,
}

impl PatchWriter {
    /// A writer for dataset `dataset` in format `pcid`; blocks are counted
    /// from `origin`.
    pub fn new(format: PatchFormat, pcid: u32, dataset: i32, params: PointParams, origin: [f64; 3]) -> Self {
        Self {
            format,
            pcid,
            dataset,
            params,
            origin,
            next_id: 0,
            next_point: 0,
            slice: PatchColumns::default(),
            blocks: KeyMap::default(),
            buffered: 0,
            wkb: Vec::new(),
            hex: Vec::new(),
            out: BytesMut::with_capacity(CHUNK + (1 << 16)),
            patches: 0,
            wkb_bytes: 0,
        }
    }

    /// Add a point (world coordinates); returns a COPY chunk when ~1 MiB is ready.
    #[inline]
    pub fn add(&mut self, p: [f64; 3], t: f64, intensity: u16, class: u8) -> Option<Bytes> {
        let q = self.format.quantize(p);
        let max = self.params.max_points as usize;
        match self.params.layout {
            PatchLayout::Time => {
                self.slice.push(q, t, intensity, class);
                if self.slice.len() >= max {
                    let c = std::mem::take(&mut self.slice);
                    self.write(&c);
                    self.slice = c;
                    self.slice.clear();
                }
            }
            PatchLayout::Block => {
                let s = self.params.block;
                let key = (
                    ((p[0] - self.origin[0]) / s).floor() as i32,
                    ((p[1] - self.origin[1]) / s).floor() as i32,
                    ((p[2] - self.origin[2]) / s).floor() as i32,
                );
                let b = self.blocks.entry(key).or_default();
                b.push(q, t, intensity, class);
                self.buffered += 1;
                if b.len() >= max {
                    let mut c = std::mem::take(b);
                    self.buffered -= c.len();
                    self.write(&c);
                    c.clear();
                    *self.blocks.get_mut(&key).expect("present") = c;
                }
                if self.buffered > MAX_BUFFERED {
                    self.flush_fullest();
                }
            }
        }
        (self.out.len() >= CHUNK).then(|| self.out.split().freeze())
    }

    /// Write the fuller half of the open blocks (memory bound).
    fn flush_fullest(&mut self) {
        let mut sizes: Vec<usize> = self.blocks.values().map(|b| b.len()).filter(|&n| n > 0).collect();
        sizes.sort_unstable();
        let cut = sizes.get(sizes.len() / 2).copied().unwrap_or(0).max(1);
        let keys: Vec<_> = self.blocks.iter().filter(|(_, b)| b.len() >= cut).map(|(k, _)| *k).collect();
        for k in keys {
            let c = self.blocks.remove(&k).expect("present");
            self.buffered -= c.len();
            self.write(&c);
        }
    }

    /// Encode one patch as a COPY row.
    fn write(&mut self, c: &PatchColumns) {
        if c.is_empty() {
            return;
        }
        self.wkb.clear();
        pcpatch::encode_dimensional(self.pcid, c, &mut self.wkb);
        self.hex.clear();
        pcpatch::push_hex(&mut self.hex, &self.wkb);
        let row = format!("{}\t{}\t{}\t{}\t", self.dataset, self.next_id, self.next_point, c.len());
        self.out.reserve(row.len() + self.hex.len() + 1);
        self.out.put_slice(row.as_bytes());
        self.out.put_slice(&self.hex);
        self.out.put_u8(b'\n');
        self.next_id += 1;
        self.next_point += c.len() as i64;
        self.patches += 1;
        self.wkb_bytes += self.wkb.len() as u64;
    }

    /// Write what is still open, handing the rows to `emit` in chunks of
    /// about 1 MiB as they are encoded (the open blocks can hold most of a
    /// cloud: one chunk would leave a single connection to parse them all).
    pub fn finish<E>(&mut self, mut emit: impl FnMut(Bytes) -> Result<(), E>) -> Result<(), E> {
        let c = std::mem::take(&mut self.slice);
        self.write(&c);
        let mut keys: Vec<_> = self.blocks.keys().copied().collect();
        keys.sort_unstable();
        for k in keys {
            let c = self.blocks.remove(&k).expect("present");
            self.buffered -= c.len();
            self.write(&c);
            if self.out.len() >= CHUNK {
                emit(self.out.split().freeze())?;
            }
        }
        if !self.out.is_empty() {
            emit(self.out.split().freeze())?;
        }
        Ok(())
    }

    /// Patches written so far.
    pub fn patches(&self) -> u64 {
        self.patches
    }

    /// Bytes of patch WKB written so far.
    pub fn wkb_bytes(&self) -> u64 {
        self.wkb_bytes
    }
}

#[cfg(test)]
mod test {
    use super::*;

    fn rows(b: &[u8]) -> Vec<(i64, i64, usize, PatchColumns)> {
        std::str::from_utf8(b)
            .unwrap()
            .lines()
            .map(|l| {
                let f: Vec<&str> = l.split('\t').collect();
                assert_eq!(f.len(), 5);
                assert_eq!(f[0], "4");
                let mut wkb = Vec::new();
                pcpatch::parse_hex(f[4].as_bytes(), &mut wkb).unwrap();
                let (pcid, c) = pcpatch::decode(&wkb).unwrap();
                assert_eq!(pcid, 9);
                (f[1].parse().unwrap(), f[2].parse().unwrap(), f[3].parse().unwrap(), c)
            })
            .collect()
    }

    fn run(layout: PatchLayout) -> (Vec<(i64, i64, usize, PatchColumns)>, Vec<[f64; 3]>) {
        let f = PatchFormat { scale: [0.001; 3], offset: [100.0, 200.0, 0.0] };
        let params = PointParams { layout, block: 1.0, max_points: 100 };
        let mut w = PatchWriter::new(f, 9, 4, params, [100.0, 200.0, 0.0]);
        let mut out = Vec::new();
        let mut pts = Vec::new();
        for i in 0..1000 {
            // A walk along x that comes back: blocks are revisited.
            let u = (i % 500) as f64 * 0.01;
            let p = [100.0 + u, 200.0 + (i % 7) as f64 * 0.3, 1.0 + (i % 3) as f64 * 0.1];
            pts.push(p);
            if let Some(b) = w.add(p, i as f64, i as u16, (i % 2) as u8) {
                out.extend_from_slice(&b);
            }
        }
        w.finish(|b| {
            out.extend_from_slice(&b);
            Ok::<_, ()>(())
        })
        .unwrap();
        assert_eq!(w.patches() as usize, rows(&out).len());
        (rows(&out), pts)
    }

    #[test]
    fn time_slices_keep_file_order_and_dense_ids() {
        let (r, pts) = run(PatchLayout::Time);
        assert_eq!(r.len(), 10);
        for (k, (id, first, n, c)) in r.iter().enumerate() {
            assert_eq!((*id, *first, *n), (k as i64, k as i64 * 100, 100));
            let f = PatchFormat { scale: [0.001; 3], offset: [100.0, 200.0, 0.0] };
            for i in 0..*n {
                let j = *first as usize + i;
                assert_eq!(c.t[i], j as f64);
                let w = f.world(c.xyz(i));
                assert!((0..3).all(|a| (w[a] - pts[j][a]).abs() < 5e-4));
            }
        }
    }

    #[test]
    fn blocks_hold_one_cube_each_and_every_point_once() {
        let (r, _) = run(PatchLayout::Block);
        let mut seen = vec![false; 1000];
        let mut next = 0i64;
        for (k, (id, first, n, c)) in r.iter().enumerate() {
            assert_eq!((*id, *first), (k as i64, next));
            next += *n as i64;
            assert!(*n <= 100);
            // One cube: the integer block index of every point is the same.
            let cube = |i: usize| (c.x[i].div_euclid(1000), c.y[i].div_euclid(1000), c.z[i].div_euclid(1000));
            assert!((0..*n).all(|i| cube(i) == cube(0)), "patch {k} spans cubes");
            // File order inside a patch.
            assert!(c.t.windows(2).all(|w| w[0] < w[1]));
            for &t in &c.t {
                assert!(!seen[t as usize]);
                seen[t as usize] = true;
            }
        }
        assert!(seen.iter().all(|&s| s));
        assert_eq!(next, 1000);
    }

    #[test]
    fn the_open_blocks_leave_in_chunks_of_about_a_mebibyte() {
        let f = PatchFormat { scale: [0.001; 3], offset: [0.0; 3] };
        let params = PointParams { layout: PatchLayout::Block, block: 1.0, max_points: 2000 };
        let mut w = PatchWriter::new(f, 9, 4, params, [0.0; 3]);
        // 300,000 points in 400 cubes, none full: everything waits for `finish`.
        for i in 0..300_000u32 {
            let p = [(i % 20) as f64 + 0.5, ((i / 20) % 20) as f64 + 0.5, (i % 997) as f64 * 1e-3];
            assert!(w.add(p, f64::from(i), 1, 2).is_none());
        }
        let mut chunks = Vec::new();
        w.finish(|b| {
            chunks.push(b);
            Ok::<_, ()>(())
        })
        .unwrap();
        assert!(chunks.len() >= 3, "{} chunks", chunks.len());
        let longest_row = chunks.iter().flat_map(|c| c.split(|&b| b == b'\n')).map(<[u8]>::len).max().unwrap();
        assert!(chunks.iter().all(|c| c.len() <= CHUNK + longest_row + 1 && c.ends_with(b"\n")));
        let all: Vec<u8> = chunks.concat();
        assert_eq!(rows(&all).iter().map(|r| r.2).sum::<usize>(), 300_000);
        assert_eq!(w.buffered, 0);
    }
}
