//! Rigid transforms of the URDF joint chain: 3-vectors, rotation matrices and URDF's
//! fixed-axis roll-pitch-yaw, R = Rz(yaw) Ry(pitch) Rx(roll).

use std::ops::{Add, Mul, Neg, Sub};

/// A 3-vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct V3(pub f64, pub f64, pub f64);

impl V3 {
    pub const X: V3 = V3(1.0, 0.0, 0.0);
    pub const ZERO: V3 = V3(0.0, 0.0, 0.0);

    pub fn dot(self, o: V3) -> f64 {
        self.0 * o.0 + self.1 * o.1 + self.2 * o.2
    }

    pub fn norm(self) -> f64 {
        self.dot(self).sqrt()
    }

    /// The unit vector along `self`, or `None` for a zero or non-finite vector.
    pub fn unit(self) -> Option<V3> {
        let n = self.norm();
        (n.is_finite() && n > 1e-12).then(|| self * (1.0 / n))
    }

    /// Length of the horizontal (XY) part.
    pub fn horizontal(self) -> f64 {
        self.0.hypot(self.1)
    }
}

impl Add for V3 {
    type Output = V3;
    fn add(self, o: V3) -> V3 {
        V3(self.0 + o.0, self.1 + o.1, self.2 + o.2)
    }
}

impl Sub for V3 {
    type Output = V3;
    fn sub(self, o: V3) -> V3 {
        V3(self.0 - o.0, self.1 - o.1, self.2 - o.2)
    }
}

impl Neg for V3 {
    type Output = V3;
    fn neg(self) -> V3 {
        V3(-self.0, -self.1, -self.2)
    }
}

impl Mul<f64> for V3 {
    type Output = V3;
    fn mul(self, k: f64) -> V3 {
        V3(self.0 * k, self.1 * k, self.2 * k)
    }
}

/// A rotation matrix, row major.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct M3(pub [[f64; 3]; 3]);

impl M3 {
    pub const IDENTITY: M3 = M3([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);

    /// URDF's `rpy`: roll about the fixed X axis, then pitch about fixed Y, then yaw
    /// about fixed Z, i.e. R = Rz(yaw) Ry(pitch) Rx(roll).
    pub fn rpy(roll: f64, pitch: f64, yaw: f64) -> M3 {
        let (sr, cr) = roll.sin_cos();
        let (sp, cp) = pitch.sin_cos();
        let (sy, cy) = yaw.sin_cos();
        M3([
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ])
    }

    /// The third column: where the local Z axis points.
    pub fn z_axis(self) -> V3 {
        V3(self.0[0][2], self.0[1][2], self.0[2][2])
    }
}

impl Mul<V3> for M3 {
    type Output = V3;
    fn mul(self, v: V3) -> V3 {
        let m = self.0;
        V3(
            m[0][0] * v.0 + m[0][1] * v.1 + m[0][2] * v.2,
            m[1][0] * v.0 + m[1][1] * v.1 + m[1][2] * v.2,
            m[2][0] * v.0 + m[2][1] * v.1 + m[2][2] * v.2,
        )
    }
}

impl Mul for M3 {
    type Output = M3;
    fn mul(self, o: M3) -> M3 {
        let mut out = [[0.0; 3]; 3];
        for (i, row) in out.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = (0..3).map(|k| self.0[i][k] * o.0[k][j]).sum();
            }
        }
        M3(out)
    }
}

/// A rigid transform: a point p in the child frame is `rotation * p + translation` in
/// the parent frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Pose {
    pub rotation: M3,
    pub translation: V3,
}

impl Pose {
    pub const IDENTITY: Pose = Pose { rotation: M3::IDENTITY, translation: V3::ZERO };

    /// `self` followed by `child`: the child frame's pose in `self`'s parent.
    pub fn then(self, child: Pose) -> Pose {
        Pose {
            rotation: self.rotation * child.rotation,
            translation: self.rotation * child.translation + self.translation,
        }
    }
}

/// `x` wrapped into (-pi, pi].
pub(crate) fn wrap(x: f64) -> f64 {
    let pi = std::f64::consts::PI;
    let mut y = x % (2.0 * pi);
    if y > pi {
        y -= 2.0 * pi;
    } else if y <= -pi {
        y += 2.0 * pi;
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn close(a: V3, b: V3) -> bool {
        (a - b).norm() < 1e-12
    }

    #[test]
    fn rpy_is_fixed_axis_roll_then_pitch_then_yaw() {
        // Roll alone turns Y into Z; yaw alone turns X into Y.
        assert!(close(M3::rpy(FRAC_PI_2, 0.0, 0.0) * V3(0.0, 1.0, 0.0), V3(0.0, 0.0, 1.0)));
        assert!(close(M3::rpy(0.0, 0.0, FRAC_PI_2) * V3::X, V3(0.0, 1.0, 0.0)));
        // Both: the roll acts first (fixed axes), so Y -> Z (roll) -> Z (yaw keeps Z).
        let r = M3::rpy(FRAC_PI_2, 0.0, FRAC_PI_2);
        assert!(close(r * V3(0.0, 1.0, 0.0), V3(0.0, 0.0, 1.0)));
        // ... and X -> X (roll) -> Y (yaw).
        assert!(close(r * V3::X, V3(0.0, 1.0, 0.0)));
        // Pitch +90 degrees turns X into -Z.
        assert!(close(M3::rpy(0.0, FRAC_PI_2, 0.0) * V3::X, V3(0.0, 0.0, -1.0)));
    }

    #[test]
    fn poses_compose() {
        let a = Pose { rotation: M3::rpy(0.1, -0.2, 0.3), translation: V3(1.0, 2.0, 3.0) };
        let b = Pose { rotation: M3::rpy(-0.4, 0.5, 0.6), translation: V3(-1.0, 0.5, 0.25) };
        let p = V3(0.3, -0.7, 0.9);
        let point = |f: Pose, p: V3| f.rotation * p + f.translation;
        assert!(close(point(a.then(b), p), point(a, point(b, p))));
    }

    #[test]
    fn wrap_lands_in_the_half_open_turn() {
        let pi = std::f64::consts::PI;
        assert_eq!(wrap(pi), pi);
        assert!((wrap(-pi) - pi).abs() < 1e-15);
        assert!((wrap(3.0 * pi / 2.0) + pi / 2.0).abs() < 1e-12);
    }
}
