//! The kinematic loop (paper Fig. 3, section III.C): position control (5) followed by
//! the robot's inverse kinematics, and dead-reckoning odometry. `no_std`, no allocation:
//! wheel data live in fixed arrays of [`MAX_WHEELS`].

use crate::command::{Acceleration, Rates, WheelAcceleration, WheelCommand};
use crate::error::IkError;
use crate::estimate::{EstimateError, compose, increment};
use crate::kinematics::{Kinematics, MAX_WHEELS, WheelSpec};
use crate::math::Float;
use crate::reference::{Sample, wrap};
use crate::types::{AxleCase, Posture, Velocity, WheelKind, to_global, to_robot};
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
    /// A parameter of the low-level model ([`LowLevel`]) is out of its domain.
    LowLevel {
        /// Which parameter.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// An option this robot cannot take (the reason, and what would do).
    Unsupported(&'static str),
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
            ControlError::LowLevel { what, value } => write!(
                f,
                "the low-level model's {what} is {value}: give a positive finite number{}",
                if *what == "steering time constant" { " (0 for ideal steering)" } else { "" }
            ),
            ControlError::Unsupported(why) => write!(f, "{why}"),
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
///
/// Options: integral action ([`Controller::with_integral`]), compensation of the low
/// level ([`Controller::with_compensation`]), discretization of the control velocity
/// ([`Controller::with_discretization`]) and cosine scaling of steered drives
/// ([`Controller::with_cosine_scaling`]).
#[derive(Clone, Debug)]
pub struct Controller<K: Kinematics> {
    kin: K,
    poles: [K::Float; 3],
    heading_pole: K::Float,
    integral: Option<Integral<K::Float>>,
    accumulated: [K::Float; 3],
    dt: K::Float,
    /// This step's sample time: the nominal `dt`, or the measured one of
    /// [`Controller::step_measured`].
    step_dt: K::Float,
    angles: [K::Float; MAX_WHEELS],
    wheels: [WheelCommand<K::Float>; MAX_WHEELS],
    kinematic: [WheelCommand<K::Float>; MAX_WHEELS],
    n: usize,
    compensation: Option<Compensation<K::Float>>,
    discretize: bool,
    cosine_scaling: bool,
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
            step_dt: dt,
            angles,
            wheels,
            kinematic: wheels,
            n,
            compensation: None,
            discretize: false,
            cosine_scaling: false,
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

    /// The steering angles the controller holds (its previous kinematic commands, before
    /// compensation; sensed castors).
    pub fn angles(&self) -> &[K::Float] {
        &self.angles[..self.n]
    }

    /// Compensates the low-level loops `model` (Fig. 3's steering and traction loops):
    /// each wheel is sent the loops' inverse applied to its kinematic command
    /// ([`feedforward`]), so that its actual motion follows the command, with the
    /// derivatives from the acceleration-level inverse kinematics.
    ///
    /// The acceleration is eq. (5) differentiated, pddot_ref + A (pdot_ref - pdot) (plus
    /// the integral gains times e), with pdot the velocity the modelled loops give the
    /// robot: the forward kinematics of their exact response to the commands sent. Along
    /// a line the error then obeys (s + a) D(s) e = 0, D the traction's characteristic
    /// polynomial: eq. (6) and the loops' own modes, stable for every pole. (Taking pdot
    /// as the command instead makes the loop gain a (1 - 2 zeta a / wn + a^2 / wn^2),
    /// which is a at the limit a = 2 zeta wn: the limit would not move.) Encoder rates
    /// are not differentiated: their noise would be amplified by 1 / T. pddot_ref is the
    /// reference's normal acceleration v_t w_t (eq. 23) plus the backward difference of
    /// v_t, alpha_ref the backward difference of omega_ref (none across a planned stop's
    /// boundaries), phi_dddot the backward difference of phi_ddot; R turns at the
    /// predicted omega. On the fixed axle the heading loop is differentiated too (its
    /// feed-forward dchi/dt by backward difference). A step whose acceleration level is
    /// refused sends the velocity level's commands.
    ///
    /// Only steering angles are bounded (clamped to their ranges): wrap the controller in
    /// [`crate::Safe`] for the robot's limits. The modelled loops follow the controller's
    /// own commands, not the scaled ones `Safe` sends: a model that does not wind up
    /// under the limits. (Following what was sent was measured worse: the forklift at a =
    /// 4.6 1/s behind 3 rad/s^2 and 0.3 rad/s comes within 1 mm of the line in 12.1 s this
    /// way, and not in 60 s that way.) Refused where the traction is modelled for
    /// robots with a driven castor whose steering is passive: its rotation depends on the
    /// swing the actual motion makes, which the acceleration level does not differentiate.
    pub fn with_compensation(mut self, model: LowLevel<K::Float>) -> Result<Self, ControlError> {
        model.validate()?;
        let passive_hub = (0..self.n).any(|i| {
            let w = self.kin.wheel(i);
            w.kind == WheelKind::Castor && w.driven && !w.steered
        });
        if passive_hub && model.traction.is_some() {
            return Err(ControlError::Unsupported(
                "traction compensation cannot follow a driven castor whose steering is \
                 passive: its rotation depends on the swing the actual motion makes; model \
                 the traction as ideal (compensate the steering only) or drive the castor's \
                 steering",
            ));
        }
        self.compensation = Some(Compensation::new(&self.kin, model, self.n));
        Ok(self)
    }

    /// The low-level model compensated, if any.
    pub fn compensation(&self) -> Option<LowLevel<K::Float>> {
        self.compensation.as_ref().map(|c| c.model)
    }

    /// Discretizes the control velocity over the sample time (WPILib's
    /// `ChassisSpeeds.discretize`, [`discretize`]): the twist the wheels realize, held for
    /// one sample along its arc, reaches the posture the control velocity (5), constant
    /// in G over the sample, reaches. Robots of full maneuverability only (types 1, 3,
    /// 5): a restricted robot's twist is tied to its fixed wheels (eqs. 11, 12).
    pub fn with_discretization(mut self) -> Result<Self, ControlError> {
        if !self.kin.robot_type().full_maneuverability() {
            return Err(ControlError::Unsupported(
                "discretization needs a robot of full maneuverability (types 1, 3, 5): a \
                 restricted robot's twist is tied to its fixed wheels (eqs. 11, 12), which the \
                 discretized twist would break; leave it off for this robot",
            ));
        }
        self.discretize = true;
        Ok(self)
    }

    /// Scales each orientable wheel's drive by cos(beta - beta_sensed) while its steering
    /// catches up (WPILib's `SwerveModuleState.cosineScale`): the rolling rate that moves
    /// the contact point, along the wheel's actual plane, as the kinematic command's
    /// contact velocity projected on it (the no-slip rolling row, eq. 2, at the sensed
    /// angle). The sensed angles are `step`'s `sensed` entries of orientable wheels
    /// (a wheel without one is not scaled); beta is the kinematic angle.
    pub fn with_cosine_scaling(mut self) -> Self {
        self.cosine_scaling = true;
        self
    }

    /// The last step's kinematic commands: the inverse kinematics of the control
    /// velocity, before compensation and cosine scaling.
    pub fn kinematic_commands(&self) -> &[WheelCommand<K::Float>] {
        if self.modifies() { &self.kinematic[..self.n] } else { &self.wheels[..self.n] }
    }

    /// Whether the commands sent differ from the kinematic ones (else those are not
    /// copied aside: the plain step stays as cheap as it was).
    fn modifies(&self) -> bool {
        self.compensation.is_some() || self.cosine_scaling
    }

    /// One step: eq. (5) from the reference sample and the estimated posture, then the
    /// inverse kinematics. `sensed` holds per wheel the sensed angles of castors (and,
    /// with cosine scaling, of orientable wheels; other entries are ignored; an empty
    /// slice keeps the castors' last ones).
    pub fn step(
        &mut self,
        reference: &Sample<K::Float>,
        estimate: &Posture<K::Float>,
        sensed: &[K::Float],
    ) -> Result<Output<'_, K::Float>, ControlError> {
        self.step_dt = self.dt;
        self.step_at(reference, estimate, sensed)
    }

    /// [`Controller::step`] where the loop measures its period: `dt` (s), the time since
    /// the last step, integrates the integral action, moves a compensating controller's
    /// model of the loops and takes the backward differences, and is the period
    /// [`Controller::with_discretization`] discretizes over, in place of the nominal
    /// sample time (which still bounds the poles). A `dt` that is not positive and finite
    /// is refused, and nothing changes.
    pub fn step_measured(
        &mut self,
        reference: &Sample<K::Float>,
        estimate: &Posture<K::Float>,
        sensed: &[K::Float],
        dt: K::Float,
    ) -> Result<Output<'_, K::Float>, ControlError> {
        if !(dt.is_finite() && dt > K::Float::ZERO) {
            return Err(ControlError::SampleTime(dt.to_f64()));
        }
        self.step_dt = dt;
        self.step_at(reference, estimate, sensed)
    }

    fn step_at(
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
            match self.kin.wheel(i).kind {
                WheelKind::Castor if !a.is_finite() => {
                    return Err(ControlError::NonFinite("a sensed castor angle"));
                }
                WheelKind::Orientable if self.cosine_scaling && !a.is_finite() => {
                    return Err(ControlError::NonFinite("a sensed steering angle"));
                }
                _ => {}
            }
        }
        for (i, a) in sensed.iter().enumerate().take(self.n) {
            if self.kin.wheel(i).kind == WheelKind::Castor {
                self.angles[i] = *a;
            }
        }
        let n = self.n;
        // The modelled low level moves under the commands sent last. (The compensation's
        // state is borrowed where it lies: moving it out and back copied 1.4 kB a step.)
        let predicted = self.compensation.as_mut().and_then(|c| {
            c.advance(&self.kin, n, self.step_dt);
            c.predicted(&self.kin, estimate.theta, &self.angles[..n])
        });
        let (velocity, aux) = if r.hold {
            (self.hold_velocity(r, estimate), None)
        } else {
            let (v, aux) = self.control_velocity(r, estimate);
            (v, Some(aux))
        };
        let velocity = if self.discretize && !r.hold {
            discretize_velocity(&velocity, estimate.theta, self.step_dt)
        } else {
            velocity
        };
        let result =
            self.kin.inverse_into(estimate, &velocity, &self.angles[..n], &mut self.wheels[..n]);
        let rates = match result {
            Ok(rates) => rates,
            Err(e) => return Err(ControlError::Kinematics(e)),
        };
        let stopped = r.hold && !self.turns_in_place();
        if stopped {
            // A planned stop: steer for the motion that follows, roll nothing.
            for w in &mut self.wheels[..n] {
                *w = w.at_rest();
            }
        }
        if self.modifies() {
            self.kinematic[..n].copy_from_slice(&self.wheels[..n]);
        }
        // The reference's and the heading loop's differences first, then the
        // acceleration (which reads the controller), then the state again.
        let differences = self.compensation.as_mut().map(|c| {
            let reference = c.reference_acceleration(r, self.step_dt);
            let chi_rate_dot = match (aux, predicted) {
                (Some(aux), Some(_)) => Some(c.chi_rate_dot(aux.chi_rate, self.step_dt)),
                _ => None,
            };
            (reference, chi_rate_dot)
        });
        let acceleration = match (differences, aux, predicted) {
            (Some((reference, Some(chi_rate_dot))), Some(aux), Some(p)) => {
                let parts = (&velocity, &rates, &aux, &p);
                Some(self.acceleration(r, estimate.theta, parts, reference, chi_rate_dot))
            }
            _ => None,
        };
        if let Some(c) = self.compensation.as_mut() {
            let mut accelerations = [WheelAcceleration::ZERO; MAX_WHEELS];
            let mut scratch = self.wheels;
            let solved = acceleration.is_some_and(|a| {
                self.kin
                    .inverse_acceleration_into(
                        estimate,
                        &velocity,
                        &a,
                        &self.angles[..n],
                        &mut scratch[..n],
                        &mut accelerations[..n],
                    )
                    .is_ok()
            });
            if solved {
                for (i, acc) in accelerations[..n].iter().enumerate() {
                    let spec = self.kin.wheel(i);
                    // A branch change (beta + pi, phi_dot flipped) is no motion to
                    // differentiate.
                    let flipped = match (self.kinematic[i], spec.kind) {
                        (WheelCommand::Orientable(k), WheelKind::Orientable) => {
                            (k.beta - self.angles[i]).abs() > F2::<K::Float>::half_pi()
                        }
                        _ => false,
                    };
                    let jerk = c.jerk(i, acc.phi_ddot, flipped, self.step_dt);
                    self.wheels[i] = feedforward(&c.model, &spec, self.kinematic[i], acc, jerk);
                }
            } else {
                c.unprime();
            }
        }
        if self.cosine_scaling {
            for (i, a) in sensed.iter().enumerate().take(n) {
                if let (WheelCommand::Orientable(k), WheelCommand::Orientable(c)) =
                    (self.kinematic[i], &mut self.wheels[i])
                {
                    c.phi_dot = c.phi_dot * cosine_scale(k.beta, *a);
                }
            }
        }
        let kinematic = if self.modifies() { &self.kinematic } else { &self.wheels };
        for (angle, k) in self.angles[..n].iter_mut().zip(&kinematic[..n]) {
            if let WheelCommand::Orientable(c) = k {
                *angle = c.beta;
            }
        }
        if let Some(c) = self.compensation.as_mut() {
            c.sent[..n].copy_from_slice(&self.wheels[..n]);
            c.started = true;
        }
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

    /// The derivative of the control velocity for the acceleration level (see
    /// [`Controller::with_compensation`]): eq. (5) differentiated along the predicted
    /// motion `p`, in the form the acceleration level reads (the frame R turning at the
    /// commanded omega, so the predicted turning rate enters as a correction).
    #[allow(clippy::type_complexity)]
    fn acceleration(
        &self,
        r: &Sample<K::Float>,
        theta: K::Float,
        (velocity, rates, aux, p): (
            &Velocity<K::Float>,
            &Rates<K::Float>,
            &Aux<K::Float>,
            &Rates<K::Float>,
        ),
        reference: [K::Float; 3],
        chi_rate_dot: K::Float,
    ) -> Acceleration<K::Float> {
        let a = self.poles;
        let mut d = [
            reference[0] + a[0] * (r.vx - p.vx),
            reference[1] + a[1] * (r.vy - p.vy),
            reference[2] + a[2] * (r.omega - p.omega),
        ];
        if let Some(i) = self.integral {
            for (k, d) in d.iter_mut().enumerate() {
                // The integrated error moves where it is not clamped.
                if self.accumulated[k].abs() < i.limit {
                    *d = *d + i.gains[k] * aux.e[k];
                }
            }
        }
        if let (AxleCase::OnAxle, Some(dir)) = (self.kin.axle(), self.kin.rolling_direction())
            && !self.kin.robot_type().full_maneuverability()
        {
            // The heading loop: along = w . h and omega = dchi/dt + a_h delta
            // differentiated, with w' = d and h turning at the predicted omega; the
            // feed-forward dchi/dt's own rate by backward difference.
            let (s, co) = (theta + dir).sin_cos();
            let w = aux.w;
            let along = velocity.vx * co + velocity.vy * s;
            let along_dot = d[0] * co + d[1] * s + p.omega * (-w[0] * s + w[1] * co);
            let norm2 = w[0] * w[0] + w[1] * w[1];
            let chi_dot = if norm2.sqrt() > K::Float::STANDSTILL {
                (w[0] * d[1] - w[1] * d[0]) / norm2
            } else {
                r.w_t
            };
            let alpha = chi_rate_dot + self.heading_pole * (chi_dot - p.omega);
            let omega = rates.omega;
            return Acceleration::new(
                along_dot * co - along * omega * s,
                along_dot * s + along * omega * co,
                alpha,
            );
        }
        // The acceleration level turns R at the commanded omega; it turns at the
        // predicted one: pddot' = pddot + (omega_p - omega) (vy, -vx).
        let turn = p.omega - rates.omega;
        let (ax, ay) = (d[0] + turn * velocity.vy, d[1] - turn * velocity.vx);
        if self.kin.robot_type().full_maneuverability() {
            Acceleration::new(ax, ay, d[2])
        } else {
            Acceleration::linear(ax, ay)
        }
    }

    /// Eq. (5), with the heading loop where the origin is on the fixed axle; also what
    /// the compensation differentiates.
    fn control_velocity(
        &mut self,
        r: &Sample<K::Float>,
        p: &Posture<K::Float>,
    ) -> (Velocity<K::Float>, Aux<K::Float>) {
        let a = self.poles;
        let raw = [r.x - p.x, r.y - p.y, wrap(r.theta - p.theta)];
        let mut e = raw;
        if let Some(i) = self.integral {
            for k in 0..3 {
                let acc = self.accumulated[k] + e[k] * self.step_dt;
                self.accumulated[k] = clamp(acc, i.limit);
                e[k] = e[k] + i.gains[k] / a[k] * self.accumulated[k];
            }
        }
        let vx = r.vx + a[0] * e[0];
        let vy = r.vy + a[1] * e[1];
        let mut aux = Aux { e: raw, w: [vx, vy], chi_rate: K::Float::ZERO };
        if self.kin.robot_type().full_maneuverability() {
            return (Velocity::new(vx, vy, r.omega + a[2] * e[2]), aux);
        }
        match (self.kin.axle(), self.kin.rolling_direction()) {
            (AxleCase::OnAxle, Some(dir)) => {
                let h = p.theta + dir;
                let (s, c) = (h.sin(), h.cos());
                let along = vx * c + vy * s;
                let mut err = K::Float::ZERO;
                if vx.hypot(vy) > K::Float::STANDSTILL {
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
                let chi_rate = if vx.hypot(vy) > K::Float::STANDSTILL {
                    (vx * dvy - vy * dvx) / norm2
                } else {
                    r.w_t
                };
                aux.chi_rate = chi_rate;
                let omega = chi_rate + self.heading_pole * err;
                (Velocity::new(along * c, along * s, omega), aux)
            }
            _ => (Velocity::linear(vx, vy), aux),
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

/// What eq. (5) computed on the way, for its derivative.
#[derive(Clone, Copy, Debug)]
struct Aux<F> {
    /// The errors p_ref - p (theta wrapped), before integral action.
    e: [F; 3],
    /// The control velocity's (x, y) before the heading loop projects it.
    w: [F; 2],
    /// The heading loop's feed-forward dchi/dt (on-axle robots).
    chi_rate: F,
}

/// A second-order loop: x'' + 2 zeta wn x' + wn^2 x = wn^2 u (a traction loop's rotation
/// rate x under the commanded rate u).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SecondOrder<F> {
    /// Natural frequency wn (rad/s).
    pub natural_frequency: F,
    /// Damping ratio zeta.
    pub damping: F,
}

/// The low-level loops between the kinematic commands and the wheels (paper Fig. 3), as
/// a compensating controller models them: the simulator's plant's loops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LowLevel<F> {
    /// Time constant tau (s) of first-order steering loops, tau beta' + beta = beta_cmd
    /// (the 2 % settling time over 4); zero: ideal steering.
    pub steering: F,
    /// Second-order traction loops; `None`: ideal traction.
    pub traction: Option<SecondOrder<F>>,
}

impl<F: Float> LowLevel<F> {
    /// Ideal loops: nothing to compensate.
    pub const IDEAL: LowLevel<F> = LowLevel { steering: F::ZERO, traction: None };

    /// The same loops with every time constant times `k` (tau k, wn / k, zeta kept): a
    /// model that is `k` times slower than the loops it describes.
    pub fn scaled(self, k: F) -> Self {
        LowLevel {
            steering: self.steering * k,
            traction: self.traction.map(|t| SecondOrder {
                natural_frequency: t.natural_frequency / k,
                damping: t.damping,
            }),
        }
    }

    /// Checks every parameter: tau finite and zero or more, wn and zeta positive and
    /// finite.
    pub fn validate(&self) -> Result<(), ControlError> {
        let bad = |what, x: F| Err(ControlError::LowLevel { what, value: x.to_f64() });
        if !(self.steering.is_finite() && self.steering >= F::ZERO) {
            return bad("steering time constant", self.steering);
        }
        if let Some(t) = self.traction {
            if !(t.natural_frequency.is_finite() && t.natural_frequency > F::ZERO) {
                return bad("traction natural frequency (rad/s)", t.natural_frequency);
            }
            if !(t.damping.is_finite() && t.damping > F::ZERO) {
                return bad("traction damping ratio", t.damping);
            }
        }
        Ok(())
    }
}

/// The command that makes a wheel's low-level loops, as `model` describes them, follow
/// its kinematic command `command` whose derivatives are `acceleration` and (the rotation
/// rate's second derivative) `phi_dddot`: the loops' inverse applied to the command.
/// A first-order steering loop takes beta + tau beta_dot (clamped to the wheel's range,
/// as the loop would clamp it); a second-order traction loop phi_dot + (2 zeta / wn)
/// phi_ddot + phi_dddot / wn^2 (every driven wheel's rotation). A castor's steering rate
/// passes as it is (the simulator steers castors ideally). With ideal loops the command
/// is returned as it is.
pub fn feedforward<F: Float>(
    model: &LowLevel<F>,
    spec: &WheelSpec<F>,
    command: WheelCommand<F>,
    acceleration: &WheelAcceleration<F>,
    phi_dddot: F,
) -> WheelCommand<F> {
    let traction = |phi: F| match model.traction {
        Some(t) if spec.driven => {
            let wn = t.natural_frequency;
            phi + F::from_f64(2.0) * t.damping / wn * acceleration.phi_ddot + phi_dddot / (wn * wn)
        }
        _ => phi,
    };
    match command {
        WheelCommand::Orientable(mut c) => {
            if model.steering > F::ZERO {
                let beta = c.beta + model.steering * acceleration.beta_dot;
                c.beta = match spec.steering_range {
                    Some((lo, _)) if beta < lo => lo,
                    Some((_, hi)) if beta > hi => hi,
                    _ => beta,
                };
            }
            c.phi_dot = traction(c.phi_dot);
            WheelCommand::Orientable(c)
        }
        other => other.with_phi_dot(traction(other.phi_dot())),
    }
}

/// WPILib's `cosineScale`: the factor cos(beta - sensed) by which an orientable wheel's
/// drive is scaled while its steering, at `sensed`, has not reached `beta`.
pub fn cosine_scale<F: Float>(beta: F, sensed: F) -> F {
    (beta - sensed).cos()
}

/// WPILib's `ChassisSpeeds.discretize`: the body twist (u, v, w) that, held for `dt`
/// along its arc (the exponential map of SE(2), [`increment`]), moves the robot to
/// (u dt, v dt, w dt) in its frame at the start: where the velocity (u, v) held in that
/// frame and the turn w dt take it. The twist is the logarithm of that pose over dt:
/// V(w dt)^-1 (u, v), V the exponential's matrix. Returned as it is where dt is not
/// positive and finite or w dt is a whole non-zero turn (no twist reaches that pose).
pub fn discretize<F: Float>(twist: [F; 3], dt: F) -> [F; 3] {
    let [u, v, w] = twist;
    if !(dt.is_finite() && dt > F::ZERO) {
        return twist;
    }
    // increment([1, 0, phi]) is V's first column: (sin(phi) / phi, (1 - cos(phi)) / phi).
    let [s, c, _] = increment([F::ONE, F::ZERO, w * dt]);
    let det = s * s + c * c;
    if !(det.is_finite() && det > F::EPSILON) {
        return twist;
    }
    [(s * u + c * v) / det, (s * v - c * u) / det, w]
}

/// A G velocity discretized over `dt` at heading `theta` ([`discretize`] of its body
/// twist, back in G).
fn discretize_velocity<F: Float>(v: &Velocity<F>, theta: F, dt: F) -> Velocity<F> {
    let Some(w) = v.omega else { return *v };
    let sc = theta.sin_cos();
    let (u, lateral) = to_robot(sc, v.vx, v.vy);
    let [du, dv, _] = discretize([u, lateral, w], dt);
    let (vx, vy) = to_global(sc, du, dv);
    Velocity::new(vx, vy, w)
}

/// A compensating controller's model of the low level and what it remembers.
#[derive(Clone, Copy, Debug)]
struct Compensation<F> {
    model: LowLevel<F>,
    /// The commands sent last (what the loops follow over the step).
    sent: [WheelCommand<F>; MAX_WHEELS],
    /// The modelled loops' state: steering angles, rotation rates and their derivatives.
    beta: [F; MAX_WHEELS],
    phi: [F; MAX_WHEELS],
    rate: [F; MAX_WHEELS],
    /// Each wheel's last kinematic phi_ddot, and whether it is one to difference.
    phi_ddot: [F; MAX_WHEELS],
    primed: [bool; MAX_WHEELS],
    started: bool,
    /// The last sample's (v_t, omega), where it was no planned stop.
    reference: Option<(F, F)>,
    /// The heading loop's last dchi/dt.
    chi_rate: Option<F>,
}

impl<F: Float> Compensation<F> {
    fn new<K: Kinematics<Float = F>>(kin: &K, model: LowLevel<F>, n: usize) -> Self {
        let mut sent = [WheelCommand::rest(WheelKind::Fixed, F::ZERO); MAX_WHEELS];
        let mut beta = [F::ZERO; MAX_WHEELS];
        for i in 0..n {
            let w = kin.wheel(i);
            sent[i] = WheelCommand::rest(w.kind, w.initial_angle);
            beta[i] = w.initial_angle;
        }
        Compensation {
            model,
            sent,
            beta,
            phi: [F::ZERO; MAX_WHEELS],
            rate: [F::ZERO; MAX_WHEELS],
            phi_ddot: [F::ZERO; MAX_WHEELS],
            primed: [false; MAX_WHEELS],
            started: false,
            reference: None,
            chi_rate: None,
        }
    }

    /// The modelled loops over one held step under the commands sent: exact solutions,
    /// as the plant's (the target angle clamped to the range first).
    fn advance<K: Kinematics<Float = F>>(&mut self, kin: &K, n: usize, dt: F) {
        if !self.started {
            return;
        }
        let tau = self.model.steering;
        let keep = if tau > F::ZERO { exp(-dt / tau) } else { F::ZERO };
        for i in 0..n {
            let cmd = self.sent[i];
            if let WheelCommand::Orientable(c) = cmd {
                let target = match kin.wheel(i).steering_range {
                    Some((lo, hi)) => min(max(c.beta, lo), hi),
                    None => c.beta,
                };
                self.beta[i] = target + (self.beta[i] - target) * keep;
            }
            let u = cmd.phi_dot();
            match self.model.traction {
                Some(t) => {
                    let (y, r) = second_order_step(t, self.phi[i] - u, self.rate[i], dt);
                    self.phi[i] = u + y;
                    self.rate[i] = r;
                }
                None => {
                    self.phi[i] = u;
                    self.rate[i] = F::ZERO;
                }
            }
        }
    }

    /// The robot's velocity the modelled wheel motions make (forward kinematics at the
    /// estimated heading; castors at their sensed angles).
    fn predicted<K: Kinematics<Float = F>>(
        &self,
        kin: &K,
        theta: F,
        angles: &[F],
    ) -> Option<Rates<F>> {
        let n = angles.len();
        let mut wheels = self.sent;
        for i in 0..n {
            wheels[i] = match self.sent[i].with_phi_dot(self.phi[i]) {
                WheelCommand::Orientable(mut c) => {
                    c.beta = self.beta[i];
                    WheelCommand::Orientable(c)
                }
                WheelCommand::Castor(mut c) => {
                    c.beta = angles[i];
                    WheelCommand::Castor(c)
                }
                other => other,
            };
        }
        kin.forward_from(theta, &wheels[..n]).ok().map(|o| o.velocity)
    }

    /// The reference's acceleration (ax, ay, alpha): its normal part v_t w_t (eq. 23)
    /// and the backward differences of v_t and omega_ref, none across a planned stop.
    fn reference_acceleration(&mut self, r: &Sample<F>, dt: F) -> [F; 3] {
        let z = F::ZERO;
        let (s, c) = if r.v_t > z { (r.vy / r.v_t, r.vx / r.v_t) } else { r.chi.sin_cos() };
        let (v_t_dot, alpha) = match self.reference {
            Some((v, w)) if !r.hold => ((r.v_t - v) / dt, (r.omega - w) / dt),
            _ => (z, z),
        };
        self.reference = (!r.hold).then_some((r.v_t, r.omega));
        let normal = r.v_t * r.w_t;
        let a = [v_t_dot * c - normal * s, v_t_dot * s + normal * c, alpha];
        if a.iter().all(|x| x.is_finite()) { a } else { [z; 3] }
    }

    /// The backward difference of the heading loop's dchi/dt (zero on the first step).
    fn chi_rate_dot(&mut self, chi_rate: F, dt: F) -> F {
        let d = self.chi_rate.map_or(F::ZERO, |was| (chi_rate - was) / dt);
        self.chi_rate = Some(chi_rate);
        d
    }

    /// Wheel `i`'s phi_dddot: the backward difference of its kinematic phi_ddot (zero on
    /// the first step, after an unprimed one and where the branch flipped).
    fn jerk(&mut self, i: usize, phi_ddot: F, flipped: bool, dt: F) -> F {
        let j =
            if self.primed[i] && !flipped { (phi_ddot - self.phi_ddot[i]) / dt } else { F::ZERO };
        self.phi_ddot[i] = phi_ddot;
        self.primed[i] = true;
        j
    }

    /// Nothing to difference on the next step.
    fn unprime(&mut self) {
        self.primed = [false; MAX_WHEELS];
        self.chi_rate = None;
    }
}

/// One exact step of x'' + 2 sigma x' + wn^2 x = 0 (sigma = zeta wn) over `dt` from
/// (x, x'): under-, critically or over-damped.
fn second_order_step<F: Float>(t: SecondOrder<F>, y0: F, r0: F, dt: F) -> (F, F) {
    let (wn, zeta) = (t.natural_frequency.to_f64(), t.damping.to_f64());
    let (y0, r0, dt) = (y0.to_f64(), r0.to_f64(), dt.to_f64());
    let sigma = zeta * wn;
    // x(t) = C(t) x0 + S(t) (x0' + sigma x0), x'(t) = C(t) x0' - S(t) (sigma x0' + wn^2 x0),
    // C and S carrying the decay e^(-sigma t).
    let (c, s) = if zeta < 1.0 - 1e-6 {
        let wd = wn * libm::sqrt(1.0 - zeta * zeta);
        let decay = libm::exp(-sigma * dt);
        (decay * libm::cos(wd * dt), decay * libm::sin(wd * dt) / wd)
    } else if zeta > 1.0 + 1e-6 {
        let mu = wn * libm::sqrt(zeta * zeta - 1.0);
        let (d1, d2) = (libm::exp((mu - sigma) * dt), libm::exp(-(mu + sigma) * dt));
        ((d1 + d2) / 2.0, (d1 - d2) / (2.0 * mu))
    } else {
        let decay = libm::exp(-sigma * dt);
        (decay, decay * dt)
    };
    let y = c * y0 + s * (r0 + sigma * y0);
    let r = c * r0 - s * (sigma * r0 + wn * wn * y0);
    (F::from_f64(y), F::from_f64(r))
}

fn exp<F: Float>(x: F) -> F {
    F::from_f64(libm::exp(x.to_f64()))
}

fn max<F: Float>(a: F, b: F) -> F {
    if a > b { a } else { b }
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

    /// The model's exact step of x'' + 2 zeta wn x' + wn^2 x = 0, under-, critically and
    /// over-damped, against RK4 with a step a thousand times finer.
    #[test]
    fn second_order_steps_are_exact_in_every_damping() {
        for zeta in [0.2, 0.517, 1.0, 1.0 + 5e-7, 2.5] {
            let t = SecondOrder { natural_frequency: 2.2, damping: zeta };
            let (wn, sigma) = (2.2, 2.2 * zeta);
            let f = |y: f64, r: f64| (r, -2.0 * sigma * r - wn * wn * y);
            let (mut y, mut r) = (0.7, -1.3);
            let h = 1e-5;
            for _ in 0..50_000 {
                let (k1, l1) = f(y, r);
                let (k2, l2) = f(y + h / 2.0 * k1, r + h / 2.0 * l1);
                let (k3, l3) = f(y + h / 2.0 * k2, r + h / 2.0 * l2);
                let (k4, l4) = f(y + h * k3, r + h * l3);
                y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
                r += h / 6.0 * (l1 + 2.0 * l2 + 2.0 * l3 + l4);
            }
            let (ye, re) = second_order_step(t, 0.7, -1.3, 0.5);
            // Near zeta = 1 the critical form stands in for both: its error is of the
            // order of |zeta - 1|.
            let tol = if (zeta - 1.0f64).abs() < 1e-3 { 1e-6 } else { 1e-12 };
            assert!(
                (ye - y).abs() < tol && (re - r).abs() < tol,
                "zeta {zeta}: {ye} {re}, {y} {r}"
            );
        }
    }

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
