//! LZF decompression, for PCD files saved `DATA binary_compressed` (PCL's
//! `lzfDecompress`). The format (Marc Lehmann's liblzf): a stream of runs.
//! A control byte `c` below 32 starts a literal run of `c + 1` bytes; any other
//! is a back reference: length `(c >> 5) + 2` (when `c >> 5` is 7, the next
//! byte adds to it), offset `((c & 0x1f) << 8) + next byte + 1` back from the
//! end of the output so far.

/// Why a compressed block cannot be decoded.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("LZF data broken at byte {at}: {what}")]
pub struct LzfError {
    /// Offset in the compressed input.
    pub at: usize,
    /// What was wrong.
    pub what: &'static str,
}

/// Control bytes below this start a literal run.
const LITERAL_LIMIT: u8 = 32;
/// A back reference's length code that says "one more length byte follows".
const LONG_LENGTH: usize = 7;

/// Decompress `input` into exactly `expected` bytes.
pub fn decompress(input: &[u8], expected: usize) -> Result<Vec<u8>, LzfError> {
    let mut out = Vec::with_capacity(expected);
    let mut i = 0usize;
    let err = |at, what| Err(LzfError { at, what });
    while i < input.len() {
        let ctrl = input[i];
        i += 1;
        if ctrl < LITERAL_LIMIT {
            let n = usize::from(ctrl) + 1;
            let Some(run) = input.get(i..i + n) else { return err(i, "literal run past the end of the input") };
            out.extend_from_slice(run);
            i += n;
        } else {
            let mut len = usize::from(ctrl >> 5);
            if len == LONG_LENGTH {
                let Some(&b) = input.get(i) else { return err(i, "length byte past the end of the input") };
                len += usize::from(b);
                i += 1;
            }
            len += 2;
            let Some(&lo) = input.get(i) else { return err(i, "offset byte past the end of the input") };
            i += 1;
            let back = ((usize::from(ctrl & 0x1f)) << 8) + usize::from(lo) + 1;
            if back > out.len() {
                return err(i, "back reference before the start of the output");
            }
            // Byte by byte: a reference may overlap the bytes it produces.
            let start = out.len() - back;
            for k in 0..len {
                let b = out[start + k];
                out.push(b);
            }
        }
        if out.len() > expected {
            return err(i, "more output than the header's uncompressed size");
        }
    }
    if out.len() != expected {
        return err(i, "less output than the header's uncompressed size");
    }
    Ok(out)
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn literals_and_an_overlapping_back_reference_decode() {
        // "abc" as a literal run, then a reference 3 back of length 7: "abcabca".
        let input = [2, b'a', b'b', b'c', (5 << 5), 2];
        assert_eq!(decompress(&input, 10).unwrap(), b"abcabcabca");
    }

    #[test]
    fn a_long_back_reference_reads_its_extra_length_byte() {
        // One literal byte, then a reference 1 back of length 7 + 3 + 2 = 12.
        let input = [0, b'x', (7 << 5), 3, 0];
        assert_eq!(decompress(&input, 13).unwrap(), vec![b'x'; 13]);
    }

    #[test]
    fn broken_input_is_an_error_not_a_panic() {
        assert!(decompress(&[5, b'a'], 6).is_err(), "literal past the end");
        assert!(decompress(&[0, b'a', (1 << 5), 9], 4).is_err(), "reference before the start");
        assert!(decompress(&[0, b'a'], 2).is_err(), "short output");
    }
}
