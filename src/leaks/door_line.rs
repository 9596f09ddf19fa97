//! A found door as a line on the floor plan, and whether a step of the
//! walk went through it.

/// A found door as a line on the floor plan (world xy, like the trajectory): the walker passed
/// through it when his path crosses the line within its width.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DoorLine {
    /// Centre of the opening, xy.
    pub center: [f64; 2],
    /// Unit normal of the wall (the walking direction through it).
    pub normal: [f64; 2],
    /// Half the opening's width, m.
    pub half_width: f64,
}

impl DoorLine {
    /// Does the segment a→b cross the line within the opening (plus `margin` m each side)?
    pub fn crossed_by(&self, a: [f64; 2], b: [f64; 2], margin: f64) -> bool {
        let side = |q: [f64; 2]| (q[0] - self.center[0]) * self.normal[0] + (q[1] - self.center[1]) * self.normal[1];
        let (sa, sb) = (side(a), side(b));
        if sa * sb > 0.0 || sa == sb {
            return false;
        }
        let f = sa / (sa - sb);
        let x = [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
        let along = (x[0] - self.center[0]) * -self.normal[1] + (x[1] - self.center[1]) * self.normal[0];
        along.abs() <= self.half_width + margin
    }
}
