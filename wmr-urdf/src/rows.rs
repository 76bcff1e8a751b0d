//! Each wheel's rotation rate as a function of the body velocity (u, v, w) of R
//! (equations.md sections 2 and 3), for the bounds of the exports.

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

/// Skid steer (robot-description.md): each fixed wheel's lever along its axle is
/// c + chi (s_i - c), s_i = x cos(beta) + y sin(beta), c the mean s_i.
pub(crate) fn skid_levers(wheels: &[Wheel], chi: f64) -> Vec<Option<f64>> {
    let s: Vec<Option<f64>> = wheels
        .iter()
        .map(|w| {
            matches!(w.params, KindParams::Fixed).then(|| w.x * w.beta.cos() + w.y * w.beta.sin())
        })
        .collect();
    let fixed: Vec<f64> = s.iter().flatten().copied().collect();
    let c = fixed.iter().sum::<f64>() / fixed.len().max(1) as f64;
    s.into_iter().map(|s| s.map(|s| c + chi * (s - c))).collect()
}

/// The rate of wheel `w`; `lever` replaces the fixed wheel's l cos(beta - alpha) (skid
/// steer).
pub(crate) fn rate(w: &Wheel, lever: Option<f64>) -> Rate {
    let (x, y, r, b) = (w.x, w.y, w.radius, w.beta);
    match w.params {
        // -s(b) u + c(b) v + l c(b - a) w + r phi_dot = 0, l c(b - a) = x c(b) + y s(b).
        KindParams::Fixed => {
            let l = lever.unwrap_or(x * b.cos() + y * b.sin());
            Rate::Linear([b.sin() / r, -b.cos() / r, -l / r])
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
