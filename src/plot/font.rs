//! A 5×7 bitmap font for PNG labels (upper case, digits, a little
//! punctuation; lower case is drawn as upper case, except the unit `m`). Each glyph is seven rows
//! of five bits, the most significant of the five the leftmost pixel.

/// Glyph advance in font pixels (5 wide + 1 space).
pub(crate) const ADVANCE: u32 = 6;
/// Glyph height in font pixels.
pub(crate) const HEIGHT: u32 = 7;

/// Rows of `c`; an unknown character is a hollow box.
pub(crate) fn glyph(c: char) -> [u8; 7] {
    let c = c.to_ascii_uppercase();
    match c {
        '0' => [0b01110, 0b10001, 0b10011, 0b10101, 0b11001, 0b10001, 0b01110],
        '1' => [0b00100, 0b01100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110],
        '2' => [0b01110, 0b10001, 0b00001, 0b00010, 0b00100, 0b01000, 0b11111],
        '3' => [0b11111, 0b00010, 0b00100, 0b00010, 0b00001, 0b10001, 0b01110],
        '4' => [0b00010, 0b00110, 0b01010, 0b10010, 0b11111, 0b00010, 0b00010],
        '5' => [0b11111, 0b10000, 0b11110, 0b00001, 0b00001, 0b10001, 0b01110],
        '6' => [0b00110, 0b01000, 0b10000, 0b11110, 0b10001, 0b10001, 0b01110],
        '7' => [0b11111, 0b00001, 0b00010, 0b00100, 0b01000, 0b01000, 0b01000],
        '8' => [0b01110, 0b10001, 0b10001, 0b01110, 0b10001, 0b10001, 0b01110],
        '9' => [0b01110, 0b10001, 0b10001, 0b01111, 0b00001, 0b00010, 0b01100],
        'A' => [0b01110, 0b10001, 0b10001, 0b11111, 0b10001, 0b10001, 0b10001],
        'B' => [0b11110, 0b10001, 0b10001, 0b11110, 0b10001, 0b10001, 0b11110],
        'C' => [0b01110, 0b10001, 0b10000, 0b10000, 0b10000, 0b10001, 0b01110],
        'D' => [0b11100, 0b10010, 0b10001, 0b10001, 0b10001, 0b10010, 0b11100],
        'E' => [0b11111, 0b10000, 0b10000, 0b11110, 0b10000, 0b10000, 0b11111],
        'F' => [0b11111, 0b10000, 0b10000, 0b11110, 0b10000, 0b10000, 0b10000],
        'G' => [0b01110, 0b10001, 0b10000, 0b10111, 0b10001, 0b10001, 0b01111],
        'H' => [0b10001, 0b10001, 0b10001, 0b11111, 0b10001, 0b10001, 0b10001],
        'I' => [0b01110, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110],
        'J' => [0b00111, 0b00010, 0b00010, 0b00010, 0b00010, 0b10010, 0b01100],
        'K' => [0b10001, 0b10010, 0b10100, 0b11000, 0b10100, 0b10010, 0b10001],
        'L' => [0b10000, 0b10000, 0b10000, 0b10000, 0b10000, 0b10000, 0b11111],
        'M' => [0b10001, 0b11011, 0b10101, 0b10101, 0b10001, 0b10001, 0b10001],
        'N' => [0b10001, 0b10001, 0b11001, 0b10101, 0b10011, 0b10001, 0b10001],
        'O' => [0b01110, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01110],
        'P' => [0b11110, 0b10001, 0b10001, 0b11110, 0b10000, 0b10000, 0b10000],
        'Q' => [0b01110, 0b10001, 0b10001, 0b10001, 0b10101, 0b10010, 0b01101],
        'R' => [0b11110, 0b10001, 0b10001, 0b11110, 0b10100, 0b10010, 0b10001],
        'S' => [0b01111, 0b10000, 0b10000, 0b01110, 0b00001, 0b00001, 0b11110],
        'T' => [0b11111, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100],
        'U' => [0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01110],
        'V' => [0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01010, 0b00100],
        'W' => [0b10001, 0b10001, 0b10001, 0b10101, 0b10101, 0b10101, 0b01010],
        'X' => [0b10001, 0b10001, 0b01010, 0b00100, 0b01010, 0b10001, 0b10001],
        'Y' => [0b10001, 0b10001, 0b10001, 0b01010, 0b00100, 0b00100, 0b00100],
        'Z' => [0b11111, 0b00001, 0b00010, 0b00100, 0b01000, 0b10000, 0b11111],
        ' ' => [0; 7],
        '.' => [0, 0, 0, 0, 0, 0b01100, 0b01100],
        ',' => [0, 0, 0, 0, 0b01100, 0b00100, 0b01000],
        ':' => [0, 0b01100, 0b01100, 0, 0b01100, 0b01100, 0],
        '-' => [0, 0, 0, 0b11111, 0, 0, 0],
        '+' => [0, 0b00100, 0b00100, 0b11111, 0b00100, 0b00100, 0],
        '=' => [0, 0, 0b11111, 0, 0b11111, 0, 0],
        '_' => [0, 0, 0, 0, 0, 0, 0b11111],
        '/' => [0, 0b00001, 0b00010, 0b00100, 0b01000, 0b10000, 0],
        '(' => [0b00010, 0b00100, 0b01000, 0b01000, 0b01000, 0b00100, 0b00010],
        ')' => [0b01000, 0b00100, 0b00010, 0b00010, 0b00010, 0b00100, 0b01000],
        '<' => [0b00010, 0b00100, 0b01000, 0b10000, 0b01000, 0b00100, 0b00010],
        '>' => [0b01000, 0b00100, 0b00010, 0b00001, 0b00010, 0b00100, 0b01000],
        '?' => [0b01110, 0b10001, 0b00001, 0b00010, 0b00100, 0, 0b00100],
        '\'' => [0b00100, 0b00100, 0b01000, 0, 0, 0, 0],
        '&' => [0b01100, 0b10010, 0b10100, 0b01000, 0b10101, 0b10010, 0b01101],
        '#' => [0b01010, 0b01010, 0b11111, 0b01010, 0b11111, 0b01010, 0b01010],
        _ => [0b11111, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b11111],
    }
}

/// Font pixel size for a nominal font size in canvas pixels.
pub(crate) fn scale_for(size: f64) -> u32 {
    ((size / 10.0).round() as u32).max(1)
}

/// Width of `text` in canvas pixels at `scale`.
pub(crate) fn text_width(text: &str, scale: u32) -> u32 {
    let n = text.chars().count() as u32;
    if n == 0 { 0 } else { (n * ADVANCE - 1) * scale }
}

/// Lower-case `m`, used for the unit metre (a lone `m` after a number).
const UNIT_M: [u8; 7] = [0, 0, 0b11010, 0b10101, 0b10101, 0b10001, 0b10001];

/// The glyph of the `k`-th character of `chars`: as [`glyph`], but a lone
/// `m` (start or space before it, end or space after it) stays lower case.
fn glyph_at(chars: &[char], k: usize) -> [u8; 7] {
    let lone = chars[k] == 'm'
        && (k == 0 || chars[k - 1] == ' ')
        && chars.get(k + 1).is_none_or(|c| *c == ' ' || c.is_ascii_punctuation());
    if lone { UNIT_M } else { glyph(chars[k]) }
}

/// Lit font pixels of `text`, as (column, row) in font pixels from the top-left.
pub(crate) fn pixels(text: &str) -> impl Iterator<Item = (u32, u32)> + '_ {
    let chars: Vec<char> = text.chars().collect();
    (0..chars.len()).flat_map(move |k| {
        let g = glyph_at(&chars, k);
        (0..HEIGHT).flat_map(move |row| {
            (0..5u32).filter(move |col| g[row as usize] >> (4 - col) & 1 == 1).map(move |col| (k as u32 * ADVANCE + col, row))
        })
    })
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn glyphs_fit_five_columns_and_lower_case_maps_to_upper() {
        for c in (' '..='~').chain(['?']) {
            assert!(glyph(c).iter().all(|r| *r < 32), "{c}");
        }
        assert_eq!(glyph('a'), glyph('A'));
        assert_eq!(glyph('m'), glyph('M'));
        let m = |t: &str| pixels(t).filter(|(x, _)| *x >= 5 * ADVANCE).count();
        assert_eq!(m("0.90 m"), UNIT_M.iter().map(|r| r.count_ones() as usize).sum::<usize>());
        assert_eq!(glyph_at(&['r', 'o', 'o', 'm'], 3), glyph('M'), "m inside a word is upper case");
        assert_eq!(glyph_at(&['2', ' ', 'm', ')'], 2), UNIT_M);
        assert_eq!(text_width("0.90 m", 2), (6 * 6 - 1) * 2);
        assert_eq!(pixels("1").count(), 10);
    }
}
