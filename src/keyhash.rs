//! A fast hash for integer grid keys (voxel and block indices), used by the
//! per-point accumulators of the ingest. std's SipHash guards against
//! adversarial keys, which grid cells of a point cloud are not; this one
//! (the multiply-rotate step of rustc's FxHash) costs a few instructions per
//! key and is what makes streaming 10⁸ points through three hash maps cheap.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// FxHash-style hasher for small integer keys.
#[derive(Debug, Default, Clone, Copy)]
pub struct KeyHasher {
    hash: u64,
}

const SEED: u64 = 0x51_7c_c1_b7_27_22_0a_95;

impl KeyHasher {
    #[inline]
    fn mix(&mut self, v: u64) {
        self.hash = (self.hash.rotate_left(5) ^ v).wrapping_mul(SEED);
    }
}

impl Hasher for KeyHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        for c in bytes.chunks(8) {
            let mut a = [0u8; 8];
            a[..c.len()].copy_from_slice(c);
            self.mix(u64::from_le_bytes(a));
        }
    }
    #[inline]
    fn write_i32(&mut self, v: i32) {
        self.mix(u64::from(v as u32));
    }
    #[inline]
    fn write_u32(&mut self, v: u32) {
        self.mix(u64::from(v));
    }
    #[inline]
    fn write_u64(&mut self, v: u64) {
        self.mix(v);
    }
    #[inline]
    fn write_usize(&mut self, v: usize) {
        self.mix(v as u64);
    }
    #[inline]
    fn finish(&self) -> u64 {
        self.hash
    }
}

/// A HashMap keyed by grid cells with [`KeyHasher`].
pub type KeyMap<K, V> = HashMap<K, V, BuildHasherDefault<KeyHasher>>;

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn neighbouring_cells_spread_over_the_table() {
        let mut m: KeyMap<(i32, i32, i32), u32> = KeyMap::default();
        for i in -20..20 {
            for j in -20..20 {
                for k in 0..10 {
                    *m.entry((i, j, k)).or_default() += 1;
                }
            }
        }
        assert_eq!(m.len(), 16_000);
        assert!(m.values().all(|&v| v == 1));
        let hash = |k: (i32, i32, i32)| {
            use std::hash::{BuildHasher, Hash};
            let mut h = BuildHasherDefault::<KeyHasher>::default().build_hasher();
            k.hash(&mut h);
            h.finish()
        };
        assert_ne!(hash((0, 0, 1)), hash((0, 1, 0)));
        assert_ne!(hash((1, 0, 0)), hash((0, 0, 1)));
    }
}
