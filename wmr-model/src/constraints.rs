//! The no-slip constraint rows of each wheel kind: the ground truth (paper eqs. 1-3,
//! docs/equations.md, "The no-slip rows"). Classification, the solvers and the tests all use these.
//!
//! Positions are Cartesian: with (x, y) = l (cos alpha, sin alpha),
//! l sin(b - alpha) = x sin b - y cos b and l cos(b - alpha) = x cos b + y sin b,
//! which also holds at l = 0 where alpha is undefined.

use crate::description::{KindParams, Wheel};

/// Coefficients of the body velocity (u, v, w) in one scalar equation.
pub type Row = [f64; 3];

/// Sliding row of a wheel whose plane is at angle `b` and sits at (x, y):
/// `[cos b, sin b, l sin(b - alpha)]`.
#[inline]
pub fn sliding(x: f64, y: f64, b: f64) -> Row {
    let (s, c) = b.sin_cos();
    [c, s, x * s - y * c]
}

/// Rolling row `[-sin b, cos b, l cos(b - alpha)]`.
#[inline]
pub fn rolling(x: f64, y: f64, b: f64) -> Row {
    let (s, c) = b.sin_cos();
    [-s, c, x * c + y * s]
}

/// Dot product of a row with the body velocity.
#[inline]
pub fn dot(row: Row, eta: [f64; 3]) -> f64 {
    row[0] * eta[0] + row[1] * eta[1] + row[2] * eta[2]
}

/// The wheel motions that enter a wheel's two no-slip equations.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// Wheel rotation rate.
    pub phi_dot: f64,
    /// Steering angle (orientable, castor); ignored for fixed and Swedish wheels.
    pub beta: f64,
    /// Steering rate (castor).
    pub beta_dot: f64,
    /// Roller rotation rate (Swedish).
    pub roller_phi_dot: f64,
}

/// Both no-slip residuals (first row, second row) of a wheel for body velocity `eta`.
/// Zero for motions that do not slip. Fixed and Swedish wheels use their own `beta`.
pub fn residuals(wheel: &Wheel, eta: [f64; 3], m: &Motion) -> [f64; 2] {
    let (x, y, r) = (wheel.x, wheel.y, wheel.radius);
    match wheel.params {
        KindParams::Fixed => [
            dot(sliding(x, y, wheel.beta), eta),
            dot(rolling(x, y, wheel.beta), eta) + r * m.phi_dot,
        ],
        KindParams::Orientable { .. } => {
            [dot(sliding(x, y, m.beta), eta), dot(rolling(x, y, m.beta), eta) + r * m.phi_dot]
        }
        KindParams::Castor { offset: d, delta, .. } => {
            let b = m.beta + delta;
            let (sd, cd) = delta.sin_cos();
            let s1 = sliding(x, y, b);
            let r2 = rolling(x, y, b);
            [
                s1[0] * eta[0] + s1[1] * eta[1] + (s1[2] - d * cd) * eta[2] - d * cd * m.beta_dot,
                r2[0] * eta[0]
                    + r2[1] * eta[1]
                    + (r2[2] + d * sd) * eta[2]
                    + d * sd * m.beta_dot
                    + r * m.phi_dot,
            ]
        }
        KindParams::Swedish { gamma, roller_radius } => {
            let g = wheel.beta + gamma;
            let (sg, cg) = gamma.sin_cos();
            [
                dot(sliding(x, y, g), eta) + r * sg * m.phi_dot,
                dot(rolling(x, y, g), eta) + r * cg * m.phi_dot + roller_radius * m.roller_phi_dot,
            ]
        }
    }
}

/// The scale of a residual: the largest term that enters it, so that residuals can be
/// judged relative to the magnitudes involved.
pub fn residual_scale(wheel: &Wheel, eta: [f64; 3], m: &Motion) -> f64 {
    let l = wheel.x.hypot(wheel.y);
    let extra = match wheel.params {
        KindParams::Castor { offset, .. } => offset.abs() * (eta[2].abs() + m.beta_dot.abs()),
        KindParams::Swedish { roller_radius, .. } => roller_radius * m.roller_phi_dot.abs(),
        _ => 0.0,
    };
    eta[0].abs() + eta[1].abs() + l * eta[2].abs() + wheel.radius * m.phi_dot.abs() + extra
}

/// The instantaneous-centre-of-rotation model of a skid-steer base (Mandow et al.,
/// "Experimental kinematics for wheeled skid-steer mobile robots", IROS 2007), as the
/// description's `skid_steer` defines it: the robot is the equivalent differential
/// drive whose axle is the line, parallel to the wheels' axles, through the mean of
/// their positions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SkidAxle {
    /// The axles' angle beta (every fixed wheel's, modulo pi: the first wheel's).
    pub beta: f64,
    /// The virtual axle's sliding row: the only sliding constraint that holds.
    pub sliding: Row,
    /// c: the mean of the wheels' coordinates along the axle direction.
    pub centre: f64,
    /// CHI >= 1: the expansion of the treads' instantaneous centres (1: no skid).
    pub icr_factor: f64,
}

impl SkidAxle {
    /// The virtual axle of a skid-steer description (`None` without `skid_steer` or
    /// without fixed wheels).
    pub fn of(d: &crate::Description) -> Option<SkidAxle> {
        let chi = d.skid_steer?.icr_factor;
        let fixed: Vec<&Wheel> =
            d.wheels.iter().filter(|w| w.params == KindParams::Fixed).collect();
        let first = fixed.first()?;
        let n = fixed.len() as f64;
        let (mx, my) = (
            fixed.iter().map(|w| w.x).sum::<f64>() / n,
            fixed.iter().map(|w| w.y).sum::<f64>() / n,
        );
        let beta = first.beta;
        let (sb, cb) = beta.sin_cos();
        Some(SkidAxle {
            beta,
            sliding: sliding(mx, my, beta),
            centre: mx * cb + my * sb,
            icr_factor: chi,
        })
    }

    /// A fixed wheel's rolling row in the ICR model: its lever s_i = x cos(beta) +
    /// y sin(beta) (its coordinate along the axle) becomes c + CHI (s_i - c). The wheel's
    /// own beta is used (parallel axles may be a half turn apart: the row's sign follows
    /// the wheel's rolling direction).
    pub fn rolling(&self, w: &Wheel) -> Row {
        let (sb, cb) = w.beta.sin_cos();
        let (s_ax, c_ax) = self.beta.sin_cos();
        // Coordinates along the virtual axle's direction; the row's lever is along the
        // wheel's own axle, which is the same line, possibly reversed.
        let along = w.x * c_ax + w.y * s_ax;
        let lever = self.centre + self.icr_factor * (along - self.centre);
        let sign = cb * c_ax + sb * s_ax; // +1 or -1: same or opposite direction
        [-sb, cb, sign * lever]
    }
}

/// Both residuals of a skid-steer base's fixed wheel in the ICR model: the virtual
/// axle's sliding row (the same for every wheel) and the wheel's ICR rolling row. The
/// ground truth of skid steer, as [`residuals`] is of the no-slip models.
pub fn skid_residuals(axle: &SkidAxle, wheel: &Wheel, eta: [f64; 3], phi_dot: f64) -> [f64; 2] {
    [dot(axle.sliding, eta), dot(axle.rolling(wheel), eta) + wheel.radius * phi_dot]
}
