//! A counter-based random source: every ray draws from its own stream,
//! seeded by `(seed, ray index)`, so the cloud does not depend on how rayon
//! splits the work or how many threads there are.

pub use indoorload_geom::{SplitMix64 as Rng, mix};

/// The stream `stream` of seed `seed`.
#[inline]
pub fn stream(seed: u64, stream: u64) -> Rng {
    Rng::from_state(mix(seed ^ mix(stream.wrapping_add(0x5851_F42D_4C95_7F2D))))
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn streams_differ_and_repeat() {
        assert_ne!(stream(7, 1).next_u64(), stream(7, 2).next_u64());
        assert_ne!(stream(7, 1).next_u64(), stream(8, 1).next_u64());
        assert_eq!(stream(7, 1).next_u64(), stream(7, 1).next_u64());
    }
}
