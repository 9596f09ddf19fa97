//! A counter-based random source: every ray draws from its own stream,
//! seeded by `(seed, ray index)`, so the cloud does not depend on how rayon
//! splits the work or how many threads there are.

pub use crate::geom::{SplitMix64 as Rng, mix};

/// The stream `stream` of seed `seed`.
#[inline]
pub fn stream(seed: u64, stream: u64) -> Rng {
    Rng::from_state(mix(seed ^ mix(stream.wrapping_add(0x5851_F42D_4C95_7F2D))))
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn normal_has_unit_variance_and_streams_differ() {
        let mut r = stream(7, 0);
        let n = 200_000;
        let (mut s, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let x = r.normal();
            s += x;
            s2 += x * x;
        }
        let m = s / n as f64;
        let v = s2 / n as f64 - m * m;
        assert!(m.abs() < 0.01, "{m}");
        assert!((v - 1.0).abs() < 0.02, "{v}");
        assert_ne!(stream(7, 1).next_u64(), stream(7, 2).next_u64());
        assert_eq!(stream(7, 1).next_u64(), stream(7, 1).next_u64());
    }
}
