//! The kinematic loop (paper Fig. 3, section III.C): position control (5) followed by
//! the robot's inverse kinematics, and dead-reckoning odometry. `no_std`, no allocation:
//! wheel data live in fixed arrays of [`MAX_WHEELS`].

use crate::command::{Rates, WheelCommand};
use crate::error::IkError;
use crate::estimate::{EstimateError, compose, increment};
use crate::kinematics::{Kinematics, MAX_WHEELS};
use crate::math::Float;
use crate::reference::{Sample, wrap};
use crate::types::{AxleCase, Posture, Velocity, WheelKind, to_robot};
use core::fmt;

/// Why a controller cannot be built or a step cannot be taken.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum ControlError {
    /// Poles are one per referenced coordinate (2 or 3), or a single one for all.
    PoleCount {
        /// Coordinates the planner gives.
        expected: usize,
        /// Poles given.
        found: usize,
    },
    /// A pole is not a positive finite number.
    PoleNotPositive {
        /// The pole (1/s).
        pole: f64,
    },
    /// A pole breaks the discrete-time rule 1/a >= 10 T (paper section III.C).
    PoleTooFast {
        /// The pole (1/s).
        pole: f64,
        /// The largest pole the sample time allows, 1 / (10 T).
        max: f64,
    },
    /// The sample time is not positive and finite.
    SampleTime(f64),
    /// An input is NaN or infinite.
    NonFinite(&'static str),
    /// The inverse kinematics refused the control velocity.
    Kinematics(IkError),
}

impl fmt::Display for ControlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ControlError::PoleCount { expected, found } => write!(
                f,
                "{found} poles given: give one per referenced coordinate ({expected}) or one for all"
            ),
            ControlError::PoleNotPositive { pole } => {
                write!(f, "pole {pole} 1/s must be positive and finite")
            }
            ControlError::PoleTooFast { pole, max } => write!(
                f,
                "pole {pole} 1/s is too fast for the sample time: 1/a >= 10 T requires a <= {max} 1/s (paper section III.C)"
            ),
            ControlError::SampleTime(t) => {
                write!(f, "sample time {t} s must be positive and finite")
            }
            ControlError::NonFinite(what) => write!(f, "{what} is not a finite number"),
            ControlError::Kinematics(e) => write!(f, "{e}"),
        }
    }
}

impl core::error::Error for ControlError {}

/// What one control step commands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output<'a, F> {
    /// The control velocity (eq. 5), omega completed by the robot where it fixes it.
    pub velocity: Rates<F>,
    /// Every wheel's command, in file order.
    pub wheels: &'a [WheelCommand<F>],
}

/// Integral action with anti-windup: the integrated error is clamped, so that a long
/// saturation (an actuator deadzone, the paper's remark in III.C) cannot wind it up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Integral<F> {
    /// Integral gains (1/s^2), per coordinate.
    pub gains: [F; 3],
    /// Bound on each integrated error (m, m, rad) times s.
    pub limit: F,
}

/// The kinematic loop of one robot: eq. (5) over the referenced coordinates, then the
/// robot's inverse kinematics.
///
/// Full maneuverability (types 1, 3, 5): pdot_control = pdot_ref + A (p_ref - p) in
/// x, y and theta. Restricted, origin off the fixed axle (types 2, 4): the same in x, y;
/// the robot completes omega (eq. 12). Restricted with the origin on the fixed axle: (5)
/// cannot be realized exactly, since the origin moves only along its heading (eq. 11);
/// the robot turns toward the direction chi_c of the control velocity w = pdot_ref +
/// A (p_ref - p) with a heading loop, omega = dchi_c/dt + a_h wrap(chi_c - heading)
/// (the feed-forward is the control velocity's own turning rate; on the path it is the
/// reference's w_t, eq. 28), and drives at w's projection on its heading (forward or
/// backward, whichever is nearer). The heading error delta then decays at a_h, and each
/// referenced error obeys e' = -a e + sigma, where sigma = |w| sin(delta) across the
/// heading is the part of (5) the robot cannot realize: once aligned, every error
/// decays at its pole as (6) says; from a start with delta = 0, from the start.
#[derive(Clone, Debug)]
pub struct Controller<K: Kinematics> {
    kin: K,
    poles: [K::Float; 3],
    heading_pole: K::Float,
    integral: Option<Integral<K::Float>>,
    accumulated: [K::Float; 3],
    dt: K::Float,
    angles: [K::Float; MAX_WHEELS],
    wheels: [WheelCommand<K::Float>; MAX_WHEELS],
    n: usize,
}

impl<K: Kinematics> Controller<K> {
    /// A controller with poles `a` (1/s: one per referenced coordinate, or one for all)
    /// and sample time `dt` (s). Rejects poles that break 1/a >= 10 T.
    pub fn new(kin: K, poles: &[K::Float], dt: K::Float) -> Result<Self, ControlError> {
        if !(dt.is_finite() && dt > K::Float::ZERO) {
            return Err(ControlError::SampleTime(dt.to_f64()));
        }
        let refs = if kin.robot_type().full_maneuverability() { 3 } else { 2 };
        let mut a = [K::Float::ZERO; 3];
        match poles.len() {
            1 => a = [poles[0]; 3],
            n if n == refs => a[..n].copy_from_slice(poles),
            n => return Err(ControlError::PoleCount { expected: refs, found: n }),
        }
        if refs == 2 {
            a[2] = a[0];
        }
        let max = K::Float::ONE / (K::Float::from_f64(10.0) * dt);
        for &p in &a {
            check_pole(p, max)?;
        }
        let heading_pole = min(K::Float::from_f64(2.0) * max_of(a), max);
        let n = kin.wheel_count().min(MAX_WHEELS);
        let mut angles = [K::Float::ZERO; MAX_WHEELS];
        let mut wheels = [WheelCommand::rest(WheelKind::Fixed, K::Float::ZERO); MAX_WHEELS];
        for i in 0..n {
            let w = kin.wheel(i);
            angles[i] = w.initial_angle;
            wheels[i] = WheelCommand::rest(w.kind, w.initial_angle);
        }
        Ok(Controller {
            kin,
            poles: a,
            heading_pole,
            integral: None,
            accumulated: [K::Float::ZERO; 3],
            dt,
            angles,
            wheels,
            n,
        })
    }

    /// Adds integral action with anti-windup; gains must be finite and non-negative,
    /// the bound positive and finite.
    pub fn with_integral(mut self, integral: Integral<K::Float>) -> Result<Self, ControlError> {
        let ok = |g: K::Float| g.is_finite() && g >= K::Float::ZERO;
        let valid = integral.gains.iter().all(|g| ok(*g))
            && integral.limit.is_finite()
            && integral.limit > K::Float::ZERO;
        if !valid {
            return Err(ControlError::NonFinite(
                "an integral gain or bound (finite, gains >= 0, bound > 0)",
            ));
        }
        self.integral = Some(integral);
        Ok(self)
    }

    /// Sets the heading loop's pole (on-axle robots; default twice the fastest pole,
    /// within 1 / (10 T)).
    pub fn with_heading_pole(mut self, pole: K::Float) -> Result<Self, ControlError> {
        check_pole(pole, K::Float::ONE / (K::Float::from_f64(10.0) * self.dt))?;
        self.heading_pole = pole;
        Ok(self)
    }

    /// The robot's kinematics.
    pub fn kinematics(&self) -> &K {
        &self.kin
    }

    /// The poles (x, y, theta).
    pub fn poles(&self) -> [K::Float; 3] {
        self.poles
    }

    /// The heading loop's pole (used where the origin is on the fixed axle).
    pub fn heading_pole(&self) -> K::Float {
        self.heading_pole
    }

    /// The sample time.
    pub fn sample_time(&self) -> K::Float {
        self.dt
    }

    /// The steering angles the controller holds (previous commands; sensed castors).
    pub fn angles(&self) -> &[K::Float] {
        &self.angles[..self.n]
    }

    /// One step: eq. (5) from the reference sample and the estimated posture, then the
    /// inverse kinematics. `sensed` holds per wheel the sensed angles of castors (other
    /// entries are ignored; an empty slice keeps the last ones).
    pub fn step(
        &mut self,
        reference: &Sample<K::Float>,
        estimate: &Posture<K::Float>,
        sensed: &[K::Float],
    ) -> Result<Output<'_, K::Float>, ControlError> {
        let r = reference;
        let finite = [r.x, r.y, r.theta, r.vx, r.vy, r.omega, r.w_t].iter().all(|v| v.is_finite());
        if !finite {
            return Err(ControlError::NonFinite("the reference"));
        }
        if !(estimate.x.is_finite() && estimate.y.is_finite() && estimate.theta.is_finite()) {
            return Err(ControlError::NonFinite("the estimated posture"));
        }
        for (i, a) in sensed.iter().enumerate().take(self.n) {
            if self.kin.wheel(i).kind == WheelKind::Castor {
                if !a.is_finite() {
                    return Err(ControlError::NonFinite("a sensed castor angle"));
                }
                self.angles[i] = *a;
            }
        }
        let velocity = if r.hold {
            self.hold_velocity(r, estimate)
        } else {
            self.control_velocity(r, estimate)
        };
        let n = self.n;
        let rates = self
            .kin
            .inverse_into(estimate, &velocity, &self.angles[..n], &mut self.wheels[..n])
            .map_err(ControlError::Kinematics)?;
        if r.hold && !self.turns_in_place() {
            // A planned stop: steer for the motion that follows, roll nothing.
            for w in &mut self.wheels[..n] {
                *w = w.at_rest();
            }
        }
        for i in 0..n {
            if let WheelCommand::Orientable(c) = self.wheels[i] {
                self.angles[i] = c.beta;
            }
        }
        let stopped = r.hold && !self.turns_in_place();
        let velocity = if stopped {
            Rates { vx: K::Float::ZERO, vy: K::Float::ZERO, omega: K::Float::ZERO }
        } else {
            rates
        };
        Ok(Output { velocity, wheels: &self.wheels[..n] })
    }

    /// Type 2 on axle reorients by turning on the spot; others reorient their wheels.
    fn turns_in_place(&self) -> bool {
        self.kin.axle() == AxleCase::OnAxle && self.kin.robot_type() == crate::RobotType::Type2
    }

    /// Eq. (5), with the heading loop where the origin is on the fixed axle.
    fn control_velocity(
        &mut self,
        r: &Sample<K::Float>,
        p: &Posture<K::Float>,
    ) -> Velocity<K::Float> {
        let a = self.poles;
        let mut e = [r.x - p.x, r.y - p.y, wrap(r.theta - p.theta)];
        if let Some(i) = self.integral {
            for k in 0..3 {
                let acc = self.accumulated[k] + e[k] * self.dt;
                self.accumulated[k] = clamp(acc, i.limit);
                e[k] = e[k] + i.gains[k] / a[k] * self.accumulated[k];
            }
        }
        let vx = r.vx + a[0] * e[0];
        let vy = r.vy + a[1] * e[1];
        if self.kin.robot_type().full_maneuverability() {
            return Velocity::new(vx, vy, r.omega + a[2] * e[2]);
        }
        match (self.kin.axle(), self.kin.rolling_direction()) {
            (AxleCase::OnAxle, Some(dir)) => {
                let h = p.theta + dir;
                let (s, c) = (h.sin(), h.cos());
                let along = vx * c + vy * s;
                let mut err = K::Float::ZERO;
                if vx.hypot(vy) > K::Float::from_f64(1e-9) {
                    err = wrap(vy.atan2(vx) - h);
                    let half = F2::<K::Float>::half_pi();
                    if err > half {
                        err = err - K::Float::PI;
                    } else if err < -half {
                        err = err + K::Float::PI;
                    }
                }
                // Feed-forward of the control velocity's own turning rate, so that the
                // heading error decays at the heading pole exactly: d(chi_control)/dt =
                // (w x w') / |w|^2 for w = pdot_ref + A e, w' = pddot_ref + A (pdot_ref -
                // pdot), pdot the motion along the heading commanded here and pddot_ref
                // the reference's normal acceleration v_t w_t (eq. 23; its tangential part
                // is left out, it turns w only where the robot is already off the path).
                let dvx = -r.w_t * r.vy + a[0] * (r.vx - along * c);
                let dvy = r.w_t * r.vx + a[1] * (r.vy - along * s);
                let norm2 = vx * vx + vy * vy;
                let chi_rate = if vx.hypot(vy) > K::Float::from_f64(1e-9) {
                    (vx * dvy - vy * dvx) / norm2
                } else {
                    r.w_t
                };
                let omega = chi_rate + self.heading_pole * err;
                Velocity::new(along * c, along * s, omega)
            }
            _ => Velocity::linear(vx, vy),
        }
    }

    /// During a planned stop: the direction of the motion that follows (its magnitude
    /// does not matter to the angles), or a turn on the spot toward it.
    fn hold_velocity(&self, r: &Sample<K::Float>, p: &Posture<K::Float>) -> Velocity<K::Float> {
        let z = K::Float::ZERO;
        if self.turns_in_place() {
            let dir = self.kin.rolling_direction().unwrap_or(z);
            let mut err = z;
            if r.vx.hypot(r.vy) > z {
                err = wrap(r.vy.atan2(r.vx) - (p.theta + dir));
                let half = F2::<K::Float>::half_pi();
                if err > half {
                    err = err - K::Float::PI;
                } else if err < -half {
                    err = err + K::Float::PI;
                }
            }
            return Velocity::new(z, z, self.heading_pole * err);
        }
        if self.kin.robot_type().full_maneuverability() || self.kin.axle() == AxleCase::OnAxle {
            Velocity::new(r.vx, r.vy, r.omega)
        } else {
            Velocity::linear(r.vx, r.vy)
        }
    }
}

struct F2<F>(core::marker::PhantomData<F>);
impl<F: Float> F2<F> {
    fn half_pi() -> F {
        F::PI / F::from_f64(2.0)
    }
}

fn check_pole<F: Float>(p: F, max: F) -> Result<(), ControlError> {
    if !(p.is_finite() && p > F::ZERO) {
        return Err(ControlError::PoleNotPositive { pole: p.to_f64() });
    }
    if p > max {
        return Err(ControlError::PoleTooFast { pole: p.to_f64(), max: max.to_f64() });
    }
    Ok(())
}

fn min<F: Float>(a: F, b: F) -> F {
    if a < b { a } else { b }
}

fn max_of<F: Float>(a: [F; 3]) -> F {
    let m = if a[0] > a[1] { a[0] } else { a[1] };
    if m > a[2] { m } else { a[2] }
}

fn clamp<F: Float>(x: F, limit: F) -> F {
    if x > limit {
        limit
    } else if x < -limit {
        -limit
    } else {
        x
    }
}

/// One exact step of the posture for a body velocity (u, v, w) held for `dt`: the arc
/// the robot drives (the exponential map of SE(2), [`crate::estimate::increment`]), not a
/// straight-line Euler step.
pub fn arc_step<F: Float>(p: &Posture<F>, body: [F; 3], dt: F) -> Posture<F> {
    let [u, v, w] = body;
    compose(p, increment([u * dt, v * dt, w * dt]))
}

/// The body velocity (u, v, w) of a G velocity at heading theta (eq. 4).
pub fn body_velocity<F: Float>(v: &Rates<F>, theta: F) -> [F; 3] {
    let (u, w) = to_robot(theta.sin_cos(), v.vx, v.vy);
    [u, w, v.omega]
}

/// Posture estimation by integrating the forward kinematics of the sensed wheel
/// motions with exact arc steps. It starts where it is told (no first-step jump) and
/// can be set or reset at any time; `residual` is the last step's slip indicator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeadReckoning<F> {
    /// The estimate.
    pub posture: Posture<F>,
    /// The forward kinematics' residual at the last update (m/s).
    pub residual: F,
}

impl<F: Float> DeadReckoning<F> {
    /// Starts at a known posture.
    pub fn new(start: Posture<F>) -> Self {
        DeadReckoning { posture: start, residual: F::ZERO }
    }

    /// Sets the estimate (a fix from another sensor, or a reset).
    pub fn set(&mut self, p: Posture<F>) {
        self.posture = p;
        self.residual = F::ZERO;
    }

    /// Integrates the sensed wheel motions over `dt` (positive and finite). A refused
    /// update (bad dt, readings the forward kinematics refuses, a result that overflows)
    /// leaves the estimate as it was.
    pub fn update<K: Kinematics<Float = F>>(
        &mut self,
        kin: &K,
        sensed: &[WheelCommand<F>],
        dt: F,
    ) -> Result<Rates<F>, EstimateError> {
        if !(dt.is_finite() && dt > F::ZERO) {
            return Err(EstimateError::SampleTime(dt.to_f64()));
        }
        let odo = kin.forward_from(self.posture.theta, sensed)?;
        let next = arc_step(&self.posture, body_velocity(&odo.velocity, self.posture.theta), dt);
        if !(next.x.is_finite() && next.y.is_finite() && next.theta.is_finite()) {
            return Err(EstimateError::NonFinite("the estimate (the readings are too large)"));
        }
        self.residual = odo.residual;
        self.posture = next;
        Ok(odo.velocity)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arc_step_follows_the_circle() {
        // u = 1 m/s, w = 1 rad/s: a unit circle about (0, 1) from the origin.
        let p = arc_step(&Posture::new(0.0, 0.0, 0.0), [1.0, 0.0, 1.0], core::f64::consts::PI);
        assert!((p.x - 0.0).abs() < 1e-12 && (p.y - 2.0).abs() < 1e-12, "{p:?}");
        // Straight: the small-angle branch.
        let p =
            arc_step(&Posture::new(1.0, 1.0, core::f64::consts::FRAC_PI_2), [2.0, 0.0, 0.0], 0.5);
        assert!((p.x - 1.0).abs() < 1e-12 && (p.y - 2.0).abs() < 1e-12);
    }
}
