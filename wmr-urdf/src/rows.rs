//! Each wheel's rotation rate as a function of the body velocity (u, v, w) of R
//! (docs/equations.md: the no-slip rows and the inverse kinematics), for the bounds of the exports.

use wmr_model::constraints::SkidAxle;
use wmr_model::{KindParams, Wheel};

/// How a wheel's `phi_dot` follows the body velocity eta = (u, v, w).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Rate {
    /// phi_dot = row . eta exactly (fixed and Swedish wheels, eqs. 10, 19).
    Linear([f64; 3]),
    /// |phi_dot| = |velocity of the point (x, y)| * k: a centred orientable wheel
    /// (eq. 10, k = 1/r), or at most that for a castor whatever its angle (eq. 18,
    /// k = 1/(r |cos delta|), (x, y) its steering axis).
    Point { x: f64, y: f64, k: f64 },
}

impl Rate {
    /// |phi_dot| at eta (for `Point`, its bound).
    pub fn speed(&self, eta: [f64; 3]) -> f64 {
        match *self {
            Rate::Linear(r) => (r[0] * eta[0] + r[1] * eta[1] + r[2] * eta[2]).abs(),
            Rate::Point { x, y, k } => (eta[0] - eta[2] * y).hypot(eta[1] + eta[2] * x) * k,
        }
    }
}

/// The rate of wheel `w`. `skid` is a skid-steer base's virtual axle
/// (`Model.class.skid`): its fixed wheels roll by the ICR model's row
/// ([`SkidAxle::rolling`], docs/description.md, "Skid steer"), whose lever along the
/// axle is c + CHI (s - c) instead of the wheel's own l cos(beta - alpha).
pub(crate) fn rate(w: &Wheel, skid: Option<&SkidAxle>) -> Rate {
    let (x, y, r, b) = (w.x, w.y, w.radius, w.beta);
    match w.params {
        // -s(b) u + c(b) v + l c(b - a) w + r phi_dot = 0, l c(b - a) = x c(b) + y s(b):
        // phi_dot = -(row . eta) / r for the row (-s(b), c(b), lever).
        KindParams::Fixed => {
            let row = match skid {
                Some(axle) => axle.rolling(w),
                None => [-b.sin(), b.cos(), x * b.cos() + y * b.sin()],
            };
            Rate::Linear(row.map(|c| -c / r))
        }
        // c(b+g) u + s(b+g) v + l s(b+g-a) w + r s(g) phi_dot = 0,
        // l s(b+g-a) = x s(b+g) - y c(b+g).
        KindParams::Swedish { gamma, .. } => {
            let (s, c) = (b + gamma).sin_cos();
            let k = -1.0 / (r * gamma.sin());
            Rate::Linear([c * k, s * k, (x * s - y * c) * k])
        }
        KindParams::Orientable { .. } => Rate::Point { x, y, k: 1.0 / r },
        KindParams::Castor { delta, .. } => Rate::Point { x, y, k: 1.0 / (r * delta.cos().abs()) },
    }
}
