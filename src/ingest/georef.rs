//! Georeferencing a scan made in a local frame (thesis §7.4 names this as
//! missing): a rigid transform applied to every point and trajectory sample
//! as they are read, before voxelising, so everything downstream (QGIS
//! included) lines up with outdoor data in the target CRS (`--srid`).

use std::str::FromStr;

/// An affine transform of world coordinates: `p' = R p + t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Georef {
    /// Row-major 3×3 linear part.
    pub r: [[f64; 3]; 3],
    /// Translation.
    pub t: [f64; 3],
}

impl Georef {
    /// A rotation about the vertical axis by `deg` (counter-clockwise) then a translation.
    pub fn rotate_translate(deg: f64, t: [f64; 3]) -> Self {
        let (s, c) = deg.to_radians().sin_cos();
        Self { r: [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]], t }
    }

    /// Apply to a point.
    #[inline]
    pub fn apply(&self, p: [f64; 3]) -> [f64; 3] {
        let r = &self.r;
        [
            r[0][0] * p[0] + r[0][1] * p[1] + r[0][2] * p[2] + self.t[0],
            r[1][0] * p[0] + r[1][1] * p[1] + r[1][2] * p[2] + self.t[1],
            r[2][0] * p[0] + r[2][1] * p[1] + r[2][2] * p[2] + self.t[2],
        ]
    }

    /// The bounds of a transformed box (from its eight corners).
    pub fn bounds(&self, min: [f64; 3], max: [f64; 3]) -> ([f64; 3], [f64; 3]) {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for c in 0..8 {
            let p = [0, 1, 2].map(|a| if c >> a & 1 == 0 { min[a] } else { max[a] });
            let q = self.apply(p);
            for a in 0..3 {
                lo[a] = lo[a].min(q[a]);
                hi[a] = hi[a].max(q[a]);
            }
        }
        (lo, hi)
    }
}

/// `--transform` text that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("--transform {text:?}: {message}; give \"tx,ty,tz,rotation_degrees\" or the 16 numbers of a 4×4 matrix (row-major, last row 0,0,0,1)")]
pub struct GeorefError {
    /// What was given.
    pub text: String,
    /// What is wrong.
    pub message: String,
}

impl FromStr for Georef {
    type Err = GeorefError;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let err = |m: &str| GeorefError { text: text.to_string(), message: m.to_string() };
        let v: Vec<f64> = text
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|s| !s.is_empty())
            .map(|s| s.parse::<f64>().map_err(|_| err(&format!("{s:?} is not a number"))))
            .collect::<Result<_, _>>()?;
        if v.iter().any(|x| !x.is_finite()) {
            return Err(err("numbers must be finite"));
        }
        match v.len() {
            4 => Ok(Georef::rotate_translate(v[3], [v[0], v[1], v[2]])),
            16 => {
                if v[12..16] != [0.0, 0.0, 0.0, 1.0] {
                    return Err(err("the last row of the matrix must be 0,0,0,1"));
                }
                let r = [[v[0], v[1], v[2]], [v[4], v[5], v[6]], [v[8], v[9], v[10]]];
                let det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
                    + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
                if det.abs() < 1e-9 {
                    return Err(err("the matrix is singular"));
                }
                Ok(Georef { r, t: [v[3], v[7], v[11]] })
            }
            n => Err(err(&format!("{n} numbers"))),
        }
    }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn rotation_and_translation_and_matrix_agree() {
        let g: Georef = "85000, 446000, 1.5, 90".parse().unwrap();
        let p = g.apply([1.0, 0.0, 0.0]);
        assert!((p[0] - 85000.0).abs() < 1e-9 && (p[1] - 446001.0).abs() < 1e-9 && (p[2] - 1.5).abs() < 1e-12);
        let m: Georef = "0,-1,0,85000  1,0,0,446000  0,0,1,1.5  0,0,0,1".parse().unwrap();
        let q = m.apply([1.0, 0.0, 0.0]);
        assert!((0..3).all(|a| (p[a] - q[a]).abs() < 1e-9));
        let (lo, hi) = g.bounds([0.0; 3], [2.0, 1.0, 3.0]);
        assert!((lo[0] - 84999.0).abs() < 1e-9 && (hi[1] - 446002.0).abs() < 1e-9 && (hi[2] - 4.5).abs() < 1e-9);
    }

    #[test]
    fn bad_transforms_are_named() {
        assert!("1,2,3".parse::<Georef>().unwrap_err().to_string().contains("3 numbers"));
        assert!("1,2,x,4".parse::<Georef>().unwrap_err().to_string().contains("\"x\""));
        let singular = "0,0,0,1 0,0,0,2 0,0,0,3 0,0,0,1";
        assert!(singular.parse::<Georef>().unwrap_err().to_string().contains("singular"));
        assert!("1,0,0,0 0,1,0,0 0,0,1,0 1,0,0,1".parse::<Georef>().unwrap_err().to_string().contains("last row"));
    }
}
