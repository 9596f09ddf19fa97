//! Little-endian bytes for the two binary formats this crate writes and
//! reads itself: EWKB ([`super::ewkb`]) and pgpointcloud patches
//! ([`super::pcpatch`]). Both open with a byte-order mark and count their
//! elements with 4-byte unsigned integers.

/// The byte-order mark of a little-endian EWKB geometry or patch.
pub(crate) const LITTLE_ENDIAN: u8 = 1;

/// Append `v` as 4 little-endian bytes.
pub(crate) fn put_u32(buf: &mut Vec<u8>, v: u32) {
    buf.extend_from_slice(&v.to_le_bytes());
}

/// Append an element or byte count `n` as a 4-byte little-endian integer.
pub(crate) fn put_count(buf: &mut Vec<u8>, n: usize) {
    put_u32(buf, n as u32);
}

/// Append `v` as 8 little-endian bytes.
pub(crate) fn put_f64(buf: &mut Vec<u8>, v: f64) {
    buf.extend_from_slice(&v.to_le_bytes());
}

/// A bounds-checked read position in a byte slice.
pub(crate) struct ByteCursor<'a> {
    bytes: &'a [u8],
    /// Offset of the next byte to read.
    pub(crate) at: usize,
}

impl<'a> ByteCursor<'a> {
    /// A cursor at the start of `bytes`.
    pub(crate) fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, at: 0 }
    }

    /// The next `n` bytes; `None`, without moving, when fewer are left.
    pub(crate) fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let s = self.bytes.get(self.at..self.at.checked_add(n)?)?;
        self.at += n;
        Some(s)
    }

    /// The next `N` bytes as an array (see [`ByteCursor::take`]).
    pub(crate) fn array<const N: usize>(&mut self) -> Option<[u8; N]> {
        self.take(N).map(|s| s.try_into().expect("take gives N bytes"))
    }

    /// Bytes not read yet.
    pub(crate) fn remaining(&self) -> usize {
        self.bytes.len() - self.at
    }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn writes_little_endian_counts_and_floats() {
        let mut b = vec![LITTLE_ENDIAN];
        put_u32(&mut b, 0x0102_0304);
        put_count(&mut b, 5);
        put_f64(&mut b, 1.0);
        assert_eq!(b, [1, 4, 3, 2, 1, 5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xf0, 0x3f]);
    }

    #[test]
    fn a_read_past_the_end_fails_without_moving() {
        let mut c = ByteCursor::new(&[1, 2, 3, 4, 5]);
        assert_eq!(c.take(1), Some(&[1u8][..]));
        assert_eq!(c.array::<4>(), Some([2, 3, 4, 5]));
        assert_eq!((c.at, c.remaining()), (5, 0));
        assert_eq!(c.take(1), None);
        assert_eq!(c.array::<4>(), None);
        assert_eq!(c.take(usize::MAX), None);
        assert_eq!(c.at, 5);
        assert_eq!(c.take(0), Some(&[][..]));
    }
}
