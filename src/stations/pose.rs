//! A station's pose: the rigid transform from its scanner's frame into the
//! common frame (rotation, then translation). A pose that is not rigid (a
//! quaternion that is not of unit length, a matrix that scales, shears or
//! mirrors) is refused: the points of such a station would not be where the
//! scanner saw them.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion};

/// How far a quaternion's length may be from 1 (written poses carry 6–9 digits).
pub const UNIT_TOLERANCE: f64 = 1e-3;

/// A rigid transform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Rotation (row-major 3×3, orthonormal, determinant +1).
    pub rotation: [[f64; 3]; 3],
    /// Translation: the scanner's origin in the common frame.
    pub translation: [f64; 3],
}

impl Pose {
    /// No rotation, no translation.
    pub fn identity() -> Self {
        Self { rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], translation: [0.0; 3] }
    }

    /// Only a translation.
    pub fn at(translation: [f64; 3]) -> Self {
        Self { translation, ..Self::identity() }
    }

    /// From a translation and a quaternion `[w, x, y, z]`.
    pub fn from_quaternion(t: [f64; 3], q: [f64; 4]) -> Result<Self, String> {
        if !t.iter().chain(q.iter()).all(|v| v.is_finite()) {
            return Err(format!("translation {t:?} and quaternion {q:?} must be finite numbers"));
        }
        let quat = Quaternion::new(q[0], q[1], q[2], q[3]);
        let norm = quat.norm();
        if (norm - 1.0).abs() > UNIT_TOLERANCE {
            return Err(format!(
                "the quaternion (w, x, y, z) = {q:?} has length {norm:.6}, not 1: it is not a rotation, so the pose is not a rigid transform"
            ));
        }
        let m = UnitQuaternion::from_quaternion(quat).to_rotation_matrix().into_inner();
        Ok(Self { rotation: rows(&m), translation: t })
    }

    /// From a row-major 3×3 rotation and a translation, checked to be rigid.
    pub fn from_matrix(r: [[f64; 3]; 3], t: [f64; 3]) -> Result<Self, String> {
        let m = Matrix3::from_fn(|i, j| r[i][j]);
        let gram = m.transpose() * m;
        let off = (gram - Matrix3::identity()).abs().max();
        if !(off <= UNIT_TOLERANCE) || !(m.determinant() > 0.0) {
            return Err(format!("the rotation {r:?} is not orthonormal with determinant +1 (it scales, shears or mirrors): the pose is not a rigid transform"));
        }
        Ok(Self { rotation: r, translation: t })
    }

    /// Whether the rotation is the identity (within rounding).
    pub fn is_translation_only(&self) -> bool {
        (0..3).all(|i| (0..3).all(|j| (self.rotation[i][j] - if i == j { 1.0 } else { 0.0 }).abs() < 1e-12))
    }

    /// Transform a point of the scanner's frame into the common frame.
    pub fn apply(&self, p: [f64; 3]) -> [f64; 3] {
        let r = &self.rotation;
        let t = &self.translation;
        [0, 1, 2].map(|i| r[i][0] * p[0] + r[i][1] * p[1] + r[i][2] * p[2] + t[i])
    }
}

fn rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| m[(i, j)]))
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn a_quarter_turn_about_z_moves_x_to_y_then_translates() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let p = Pose::from_quaternion([10.0, 0.0, 1.0], [h, 0.0, 0.0, h]).unwrap();
        let q = p.apply([1.0, 0.0, 0.0]);
        assert!((q[0] - 10.0).abs() < 1e-12 && (q[1] - 1.0).abs() < 1e-12 && (q[2] - 1.0).abs() < 1e-12, "{q:?}");
    }

    #[test]
    fn a_quaternion_of_length_two_is_not_a_rigid_transform() {
        let e = Pose::from_quaternion([0.0; 3], [2.0, 0.0, 0.0, 0.0]).unwrap_err();
        assert!(e.contains("length 2.000000") && e.contains("not a rigid transform"), "{e}");
    }

    #[test]
    fn a_scaling_or_mirroring_matrix_is_refused() {
        assert!(Pose::from_matrix([[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], [0.0; 3]).is_err());
        assert!(Pose::from_matrix([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], [0.0; 3]).is_err());
        assert!(Pose::from_matrix([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]], [0.0; 3]).is_ok());
    }
}
