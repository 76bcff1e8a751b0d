//! Commands safe to send to a real robot, for every robot type at once: limits that keep
//! the path, steering that stays in its range and turns within its rate, timeouts,
//! halts, and faults that never reach a wheel. `no_std`, no heap.
//!
//! Every wheel motion is linear in the robot's body velocity at a given steering (eqs.
//! 10, 17-20), so scaling the whole velocity by s in [0, 1] scales every wheel command
//! by s and keeps the steering angles, the direction of motion and the curvature
//! omega / v: the path. [`Safe`] picks the largest such s that keeps every limit, instead
//! of clipping wheels one by one (which would change the path).
//!
//! Steering angles are continuous from the controller to the command: an unlimited
//! wheel takes the branch beta + k pi nearest its commanded angle (the steering rule of
//! [`crate::steer`]), a ranged one the reachable branch nearest it, and the rate limiter
//! turns each wheel by the plain difference, so a wheel never jumps a turn nor crosses
//! out of its range. A motion that needs an angle no branch of the range reaches (the
//! command's `reorient` flag) is the planned stop of Table 4: [`Status::Reorienting`].

use crate::command::{OrientableCommand, Rates, WheelCommand};
use crate::control::{ControlError, Controller, body_velocity};
use crate::kinematics::{Kinematics, MAX_WHEELS};
use crate::limits::{LimitError, Limits};
use crate::math::Float;
use crate::plan::{Flip, may_flip_in};
use crate::reference::Sample;
use crate::steer;
use crate::types::{Posture, Velocity, WheelKind, to_global};
use core::fmt;

/// Largest |x| and |y| (m) of an estimated posture or a reference that is not a fault:
/// farther than any map of the Earth's surface (its circumference is 4e7 m). A posture
/// beyond it is a broken estimate, whatever its finiteness.
pub const MAX_POSITION: f64 = 1.0e8;

/// Largest |theta| (rad) of an estimated posture or a reference that is not a fault: an
/// unwrapped heading after three years of turning at 10 rad/s, which `f64` still
/// resolves to 1.2e-7 rad.
pub const MAX_HEADING: f64 = 1.0e9;

/// How far (rad) a steered wheel may lag behind the angle its motion needs while the
/// robot moves: the robot slows linearly with the lag and is stopped from here on.
const CATCH_UP: f64 = 0.35;

/// What a safe step did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Status<F> {
    /// The controller's command, within every limit.
    Tracking,
    /// The command scaled by this factor (< 1) to keep the limits.
    Scaled(F),
    /// A stop to reorient the steering (the planned stop of Table 4): the motion asked
    /// for needs a steering angle outside a wheel's range, or one the wheels lag 0.35
    /// rad or more behind. The robot brakes along its last motion within its
    /// acceleration limits with the steering held; at rest, the driven wheels stay at
    /// zero and the steering turns within its rate limit toward the angles needed,
    /// clamped to the ranges. Tracking resumes once the controller's motion is
    /// reachable; while it is not (a car asked to turn tighter than it can), the robot
    /// stays at rest.
    Reorienting,
    /// The reference or the posture estimate is older than the timeout, or the limits
    /// could not be met along the command: decelerating along the last motion within
    /// the acceleration limits, then at rest.
    Decelerating,
    /// Every driven wheel at zero, steering held.
    Halted,
    /// The inputs were refused (the reason); the wheels are halted at once.
    Fault(&'static str),
}

/// A safe step's commands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SafeOutput<'a, F> {
    /// Every wheel, in file order.
    pub wheels: &'a [WheelCommand<F>],
    /// The robot velocity they realize.
    pub velocity: Rates<F>,
    /// What happened.
    pub status: Status<F>,
}

/// One safe step's inputs. Ages are seconds from when the value was measured to now:
/// 0 or more, infinity for never.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inputs<'a, F> {
    /// The reference sample; `None` brakes the robot to a stop.
    pub reference: Option<&'a Sample<F>>,
    /// How old the reference sample is (s).
    pub reference_age: F,
    /// The estimated posture.
    pub posture: &'a Posture<F>,
    /// How old the posture estimate is (s): a dropped-out localization is a timeout
    /// of its own.
    pub posture_age: F,
    /// Per wheel, the sensed angles of castors (other entries ignored; empty: keep the
    /// last ones).
    pub sensed: &'a [F],
    /// The time since the previous step, as measured (s); `None`: the controller's
    /// sample time. Every per-step limit (acceleration, jerk, steering rate) uses it,
    /// and so does the controller ([`Controller::step_measured`]: integral action,
    /// compensation, discretization).
    pub dt: Option<F>,
}

impl<'a, F: Float> Inputs<'a, F> {
    /// A fresh reference (or none) and posture, no sensed angles, the nominal period;
    /// set the other fields with struct update syntax.
    pub fn new(reference: Option<&'a Sample<F>>, posture: &'a Posture<F>) -> Self {
        Inputs {
            reference,
            reference_age: F::ZERO,
            posture,
            posture_age: F::ZERO,
            sensed: &[],
            dt: None,
        }
    }
}

/// A time input that is no time: the step was refused and nothing changed (call
/// [`Safe::halt`] or retry with the right value).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum TimeError {
    /// The reference's age (s) is negative or NaN.
    ReferenceAge(f64),
    /// The posture estimate's age (s) is negative or NaN.
    PostureAge(f64),
    /// The measured time since the previous step (s) is not positive and finite.
    SampleTime(f64),
}

impl fmt::Display for TimeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let age = |f: &mut fmt::Formatter<'_>, what: &str, v: f64| {
            write!(
                f,
                "{what} age {v} s is no age: give the seconds since it was measured, 0 or \
                 more (infinity if never)"
            )
        };
        match *self {
            TimeError::ReferenceAge(v) => age(f, "reference", v),
            TimeError::PostureAge(v) => age(f, "posture", v),
            TimeError::SampleTime(v) => write!(
                f,
                "measured sample time {v} s must be positive and finite (the seconds since \
                 the previous step)"
            ),
        }
    }
}

impl core::error::Error for TimeError {}

/// A controller behind limits, steering ranges, timeouts and fault handling.
#[derive(Clone, Debug)]
pub struct Safe<K: Kinematics> {
    controller: Controller<K>,
    limits: Limits<K::Float>,
    wheels: [WheelCommand<K::Float>; MAX_WHEELS],
    /// Body velocity (u, v, w) of the last command.
    body: [K::Float; 3],
    /// ... and of the one before, for the jerk limits.
    body_before: [K::Float; 3],
    /// The time between those two commands.
    dt_last: K::Float,
    halted: bool,
    n: usize,
}

impl<K: Kinematics> Safe<K> {
    /// Wraps a controller with the robot's limits (from its description), or others.
    /// Either are checked as the description's parser checks them
    /// ([`Limits::validate`]): a zero, negative, NaN or infinite limit would disable a
    /// check or stall the robot.
    pub fn new(
        controller: Controller<K>,
        limits: Option<Limits<K::Float>>,
    ) -> Result<Self, LimitError> {
        let kin = controller.kinematics();
        let n = kin.wheel_count().min(MAX_WHEELS);
        let limits = limits.unwrap_or_else(|| kin.limits());
        limits.validate()?;
        let mut wheels = [WheelCommand::rest(WheelKind::Fixed, K::Float::ZERO); MAX_WHEELS];
        for (i, w) in wheels.iter_mut().enumerate().take(n) {
            let spec = kin.wheel(i);
            *w = WheelCommand::rest(spec.kind, spec.initial_angle);
        }
        let dt_last = controller.sample_time();
        Ok(Safe {
            controller,
            limits,
            wheels,
            body: [K::Float::ZERO; 3],
            body_before: [K::Float::ZERO; 3],
            dt_last,
            halted: false,
            n,
        })
    }

    /// The wrapped controller.
    pub fn controller(&self) -> &Controller<K> {
        &self.controller
    }

    /// The limits in force.
    pub fn limits(&self) -> &Limits<K::Float> {
        &self.limits
    }

    /// Whether the last step left every driven wheel at rest.
    pub fn is_halted(&self) -> bool {
        self.halted
    }

    /// Stops at once: every driven wheel to zero, steering held. The next `step` with a
    /// good, fresh reference resumes.
    pub fn halt(&mut self) -> SafeOutput<'_, K::Float> {
        self.halt_wheels(self.controller.sample_time());
        self.output(Status::Halted, None)
    }

    fn halt_wheels(&mut self, dt: K::Float) {
        for w in &mut self.wheels[..self.n] {
            *w = w.at_rest();
        }
        self.commit([K::Float::ZERO; 3], dt);
        self.halted = true;
    }

    /// Records the body velocity of the command just made.
    fn commit(&mut self, body: [K::Float; 3], dt: K::Float) {
        self.body_before = self.body;
        self.body = body;
        self.dt_last = dt;
    }

    fn at_rest(&self) -> bool {
        let [u, v, w] = self.body;
        u.hypot(v) + w.abs() <= K::Float::STANDSTILL
    }

    fn output(
        &self,
        status: Status<K::Float>,
        theta: Option<K::Float>,
    ) -> SafeOutput<'_, K::Float> {
        let [u, v, w] = self.body;
        let (vx, vy) = to_global(theta.unwrap_or(K::Float::ZERO).sin_cos(), u, v);
        SafeOutput { wheels: &self.wheels[..self.n], velocity: Rates { vx, vy, omega: w }, status }
    }

    /// One safe step.
    ///
    /// A reference older than the timeout, or none, or a posture estimate older than
    /// it, decelerates the robot to a stop within its acceleration limits (an infinite
    /// age does so without a timeout too). A non-finite posture, reference or sensed
    /// angle, or a posture or reference position beyond [`MAX_POSITION`] or heading
    /// beyond [`MAX_HEADING`], halts the wheels and reports a fault; the next good step
    /// resumes. A negative or NaN age, or a measured `dt` that is not positive and
    /// finite, is refused with an error that leaves everything as it was.
    pub fn step(
        &mut self,
        inputs: Inputs<'_, K::Float>,
    ) -> Result<SafeOutput<'_, K::Float>, TimeError> {
        let z = K::Float::ZERO;
        let age_ok = |a: K::Float| a >= z;
        if !age_ok(inputs.reference_age) {
            return Err(TimeError::ReferenceAge(inputs.reference_age.to_f64()));
        }
        if !age_ok(inputs.posture_age) {
            return Err(TimeError::PostureAge(inputs.posture_age.to_f64()));
        }
        let dt = match inputs.dt {
            Some(dt) if !(dt.is_finite() && dt > z) => {
                return Err(TimeError::SampleTime(dt.to_f64()));
            }
            Some(dt) => dt,
            None => self.controller.sample_time(),
        };
        let Inputs { reference, posture: estimate, sensed, .. } = inputs;
        if let Some(fault) = fault(reference, estimate, sensed) {
            // At rest, the heading does not matter (and may be the fault).
            self.halt_wheels(dt);
            return Ok(self.output(Status::Fault(fault), None));
        }
        let timeout = self.limits.timeout;
        let stale = |age: K::Float| !age.is_finite() || timeout.is_some_and(|t| age > t);
        let reference = match reference {
            Some(r) if !stale(inputs.reference_age) && !stale(inputs.posture_age) => r,
            _ => return Ok(self.decelerate(estimate, sensed, dt, Status::Decelerating)),
        };
        let n = self.n;
        let mut wheels = self.wheels;
        let velocity = match self.controller.step_measured(reference, estimate, sensed, dt) {
            Ok(o) => {
                wheels[..n].copy_from_slice(o.wheels);
                o.velocity
            }
            Err(ControlError::NonFinite(what)) => {
                self.halt_wheels(dt);
                return Ok(self.output(Status::Fault(what), None));
            }
            Err(_) => {
                // The inverse kinematics refused the control velocity: stop rather than
                // guess.
                return Ok(self.decelerate(estimate, sensed, dt, Status::Decelerating));
            }
        };
        // The controller chose each branch near its own previous angles; the wheels are
        // at the commanded ones.
        let mut reorient = false;
        for (i, (w, was)) in wheels[..n].iter_mut().zip(&self.wheels).enumerate() {
            if let WheelCommand::Orientable(c) = w {
                let from = was.beta().unwrap_or(c.beta);
                let range = self.controller.kinematics().wheel(i).steering_range;
                *c = nearest_branch(*c, range, from);
                reorient |= c.reorient;
            }
        }
        // ... and where the robot decides the flips, it decides them about those angles
        // too, so that no wheel is sent back the other way (allwpilib #5313).
        let kin = self.controller.kinematics();
        if !reorient && kin.flip() == Flip::Robot {
            let was = &self.wheels;
            steer::flip_wheels(
                &mut wheels[..n],
                |i| was[i].beta().unwrap_or(K::Float::ZERO),
                |i| Some(kin.wheel(i).steering_range).filter(|&r| may_flip_in(r)),
            );
        }
        if reorient {
            return Ok(self.reorient(estimate, sensed, dt, &wheels));
        }
        let body = body_velocity(&velocity, estimate.theta);
        // Steering that cannot turn this far in one step turns at the limit, and the robot
        // slows until it catches up: an upper bound on the scale, as hard as the others,
        // so the acceleration limits still hold.
        let prev = self.wheels;
        let behind = self.steer_toward(&mut wheels, &prev, dt);
        let catch_up = max(z, K::Float::ONE - behind / K::Float::from_f64(CATCH_UP));
        let s = match self.scale(&body, &wheels, dt, catch_up) {
            Some(s) if s >= z && s <= K::Float::ONE => s,
            _ => return Ok(self.decelerate(estimate, sensed, dt, Status::Decelerating)),
        };
        for w in &mut wheels[..n] {
            *w = w.scaled(s);
        }
        if wheels[..n].iter().any(|w| !w.is_finite()) {
            self.halt_wheels(dt);
            return Ok(
                self.output(Status::Fault("a command would not be finite"), Some(estimate.theta))
            );
        }
        self.wheels = wheels;
        self.commit([body[0] * s, body[1] * s, body[2] * s], dt);
        self.halted = self.at_rest();
        let status = if s == z && behind > z {
            Status::Reorienting
        } else if s < K::Float::ONE {
            Status::Scaled(s)
        } else {
            Status::Tracking
        };
        Ok(self.output(status, Some(estimate.theta)))
    }

    /// The stop of [`Status::Reorienting`]: brake along the last motion; at rest, turn
    /// the steering toward `targets` (the controller's command, each branch nearest the
    /// commanded angle), inside the ranges and within the rate limit, every driven
    /// wheel at zero.
    fn reorient(
        &mut self,
        estimate: &Posture<K::Float>,
        sensed: &[K::Float],
        dt: K::Float,
        targets: &[WheelCommand<K::Float>; MAX_WHEELS],
    ) -> SafeOutput<'_, K::Float> {
        if !self.at_rest() {
            return self.decelerate(estimate, sensed, dt, Status::Reorienting);
        }
        let mut wheels = self.wheels;
        for (w, t) in wheels[..self.n].iter_mut().zip(&targets[..self.n]) {
            *w = t.at_rest();
        }
        let prev = self.wheels;
        self.steer_toward(&mut wheels, &prev, dt);
        self.wheels = wheels;
        self.commit([K::Float::ZERO; 3], dt);
        self.halted = true;
        self.output(Status::Reorienting, Some(estimate.theta))
    }

    /// Turns each orientable wheel of `wheels` from its angle in `previous` toward its
    /// own, by at most the steering rate times `dt`, and keeps it inside its range;
    /// returns the largest angle any wheel is left behind by. The difference is taken as
    /// it is, never wrapped: the branch was chosen nearest the previous angle, so an
    /// unlimited wheel turns the short way and a ranged one stays between two angles of
    /// its range.
    fn steer_toward(
        &self,
        wheels: &mut [WheelCommand<K::Float>; MAX_WHEELS],
        previous: &[WheelCommand<K::Float>; MAX_WHEELS],
        dt: K::Float,
    ) -> K::Float {
        let step = self.limits.steering_rate.map(|rate| rate * dt);
        let mut behind = K::Float::ZERO;
        for i in 0..self.n {
            if let (WheelCommand::Orientable(c), WheelCommand::Orientable(q)) =
                (&mut wheels[i], &previous[i])
            {
                let range = self.controller.kinematics().wheel(i).steering_range;
                let target = clamp_to(range, c.beta);
                let want = target - q.beta;
                c.beta = match step {
                    Some(step) if want.abs() > step => {
                        behind = max(behind, want.abs() - step);
                        clamp_to(range, q.beta + if want > K::Float::ZERO { step } else { -step })
                    }
                    _ => target,
                };
                c.reorient = false;
            }
        }
        behind
    }

    /// The largest s no speed limit forbids (a bound on braking too: braking harder is
    /// always safe, exceeding a speed is not).
    fn speed_bound(
        &self,
        body: &[K::Float; 3],
        wheels: &[WheelCommand<K::Float>; MAX_WHEELS],
        upper: K::Float,
    ) -> K::Float {
        let l = &self.limits;
        let mut hi = upper;
        let speed = body[0].hypot(body[1]);
        if let Some(v) = l.linear_speed
            && speed > v
        {
            hi = min(hi, v / speed);
        }
        if let Some(w) = l.angular_speed
            && body[2].abs() > w
        {
            hi = min(hi, w / body[2].abs());
        }
        if let Some(m) = l.wheel_speed {
            for (i, w) in wheels[..self.n].iter().enumerate() {
                let phi = w.phi_dot().abs();
                if phi > m && self.controller.kinematics().wheel(i).driven {
                    hi = min(hi, m / phi);
                }
            }
        }
        hi
    }

    /// The interval of scales s in [0, upper] that keep every speed and acceleration
    /// limit from the last command, or `None` if it is empty.
    fn bounds(
        &self,
        body: &[K::Float; 3],
        wheels: &[WheelCommand<K::Float>; MAX_WHEELS],
        dt: K::Float,
        upper: K::Float,
    ) -> Option<(K::Float, K::Float)> {
        let l = &self.limits;
        let (prev, prev_body) = (&self.wheels, &self.body);
        let mut lo = K::Float::ZERO;
        let mut hi = self.speed_bound(body, wheels, upper);
        for i in 0..self.n {
            // |s phi - was| <= a dt. A castor's rotation also follows its swing, which no
            // scale can undo: its acceleration limit is not enforced (soft).
            if let Some(a) = l.wheel_acceleration
                && self.controller.kinematics().wheel(i).driven
                && !matches!(wheels[i], WheelCommand::Castor(_))
            {
                let (x, y) = interval(wheels[i].phi_dot(), prev[i].phi_dot(), a * dt)?;
                lo = max(lo, x);
                hi = min(hi, y);
            }
        }
        if let Some(a) = l.linear_acceleration {
            let (x, y) = interval2([body[0], body[1]], [prev_body[0], prev_body[1]], a * dt)?;
            lo = max(lo, x);
            hi = min(hi, y);
        }
        if let Some(a) = l.angular_acceleration {
            let (x, y) = interval(body[2], prev_body[2], a * dt)?;
            lo = max(lo, x);
            hi = min(hi, y);
        }
        // A bound within rounding of the one asked for is that one: exactly on a limit
        // (a command at nav2's exported bounds), the frame rotations and the inverse
        // kinematics round either way, and a scale of 1 - 1e-14 is no limit reached.
        let slack = K::Float::ROUNDING;
        if hi < upper && hi >= upper - slack * upper {
            hi = upper;
        }
        (lo <= hi + slack).then_some((lo, hi))
    }

    /// The largest s in [0, upper] within every limit (jerk as near as they allow), or
    /// `None` if none is.
    fn scale(
        &self,
        body: &[K::Float; 3],
        wheels: &[WheelCommand<K::Float>; MAX_WHEELS],
        dt: K::Float,
        upper: K::Float,
    ) -> Option<K::Float> {
        let (lo, hi) = self.bounds(body, wheels, dt, upper)?;
        let speed = body[0].hypot(body[1]);
        let l = &self.limits;
        // Jerk (soft): the change of acceleration along the path (of the speed, which the
        // scale sets; the direction is the command's) and of omega, each acceleration
        // over its own step. Where it conflicts with the hard limits above it yields: s
        // goes as near its interval as they allow.
        let (now, before) = (&self.body, &self.body_before);
        // Where the last acceleration would carry this step's value.
        let ahead = |x: K::Float, was: K::Float| x + (x - was) * dt / self.dt_last;
        let (mut jl, mut jh) = (K::Float::from_f64(-1e300), K::Float::from_f64(1e300));
        if let Some(j) = l.linear_jerk {
            let at = ahead(now[0].hypot(now[1]), before[0].hypot(before[1]));
            if let Some((x, y)) = interval(speed, at, j * dt * dt) {
                jl = max(jl, x);
                jh = min(jh, y);
            }
        }
        if let Some(j) = l.angular_jerk
            && let Some((x, y)) = interval(body[2], ahead(now[2], before[2]), j * dt * dt)
        {
            jl = max(jl, x);
            jh = min(jh, y);
        }
        // The largest s in both intervals; where they do not meet, the hard one's point
        // nearest the jerk interval.
        Some(if jl > jh {
            hi
        } else if jh < lo {
            lo
        } else if jl > hi {
            hi
        } else {
            min(jh, hi)
        })
    }

    /// Slows the last motion as fast as the limits allow (at once where there are
    /// none), keeping its body velocity's direction: its path. The wheels are those of
    /// the last body velocity at the current posture, commanded steering and sensed
    /// castor angles (a castor's motion depends on its angle, which moved), scaled by the
    /// smallest s the acceleration limits accept; if the inverse kinematics refuses, the
    /// last command is scaled. At rest, every driven wheel at zero and steering held.
    fn decelerate(
        &mut self,
        estimate: &Posture<K::Float>,
        sensed: &[K::Float],
        dt: K::Float,
        status: Status<K::Float>,
    ) -> SafeOutput<'_, K::Float> {
        let z = K::Float::ZERO;
        if self.at_rest() {
            self.halt_wheels(dt);
            return self.output(status, Some(estimate.theta));
        }
        let (n, body) = (self.n, self.body);
        let kin = self.controller.kinematics();
        let mut angles = [z; MAX_WHEELS];
        for (i, (angle, was)) in angles[..n].iter_mut().zip(&self.wheels).enumerate() {
            let castor = kin.wheel(i).kind == WheelKind::Castor;
            *angle = match sensed.get(i) {
                Some(a) if castor => *a,
                _ => was.beta().unwrap_or(z),
            };
        }
        let [u, v, w] = body;
        let (vx, vy) = to_global(estimate.theta.sin_cos(), u, v);
        let mut now = self.wheels;
        let solved = kin
            .inverse_into(estimate, &Velocity::new(vx, vy, w), &angles[..n], &mut now[..n])
            .is_ok()
            && now[..n].iter().all(|c| c.is_finite());
        let mut base = if solved { now } else { self.wheels };
        // Steering keeps its range and rate limit while braking too.
        let prev = self.wheels;
        self.steer_toward(&mut base, &prev, dt);
        // The smallest scale the limits accept (s = 0, a stop, where they allow it).
        let s = match self.bounds(&body, &base, dt, K::Float::ONE) {
            Some((lo, _)) => min(max(lo, z), K::Float::ONE),
            None => {
                // The wheel limits cannot all hold (a castor swung): keep the body's
                // acceleration limits, slowing by s changes x by (1 - s)|x|, and every
                // speed limit.
                let mut s = z;
                for (limit, x) in [
                    (self.limits.linear_acceleration, u.hypot(v)),
                    (self.limits.angular_acceleration, w.abs()),
                ] {
                    if let Some(a) = limit
                        && x > z
                    {
                        s = max(s, K::Float::ONE - a * dt / x);
                    }
                }
                min(s, self.speed_bound(&body, &base, K::Float::ONE))
            }
        };
        if s <= z {
            self.halt_wheels(dt);
            return self.output(status, Some(estimate.theta));
        }
        for (w, b) in self.wheels[..n].iter_mut().zip(&base[..n]) {
            *w = b.scaled(s);
        }
        self.commit([u * s, v * s, w * s], dt);
        self.halted = false;
        self.output(status, Some(estimate.theta))
    }
}

/// Why these inputs must not reach a wheel, if they must not.
fn fault<F: Float>(
    reference: Option<&Sample<F>>,
    estimate: &Posture<F>,
    sensed: &[F],
) -> Option<&'static str> {
    let (pos, head) = (F::from_f64(MAX_POSITION), F::from_f64(MAX_HEADING));
    let beyond = |x: F, y: F, theta: F| x.abs() > pos || y.abs() > pos || theta.abs() > head;
    let p = estimate;
    if !(p.x.is_finite() && p.y.is_finite() && p.theta.is_finite()) {
        return Some("the estimated posture is not finite");
    }
    if beyond(p.x, p.y, p.theta) {
        return Some(
            "the estimated posture is beyond any physical size (|x|, |y| <= 1e8 m, |theta| <= 1e9 rad)",
        );
    }
    if sensed.iter().any(|a| !a.is_finite()) {
        return Some("a sensed angle is not finite");
    }
    // A non-finite reference is the controller's to report.
    if let Some(r) = reference
        && beyond(r.x, r.y, r.theta)
    {
        return Some(
            "the reference is beyond any physical size (|x|, |y| <= 1e8 m, |theta| <= 1e9 rad)",
        );
    }
    None
}

/// Of an orientable wheel's command beta + k pi (phi_dot flipped for odd k, eqs. 8 and
/// 10), the branch nearest the angle `from`, by the steering rules themselves: an
/// unlimited wheel's nearest one; a ranged wheel's reachable one nearest, or the command
/// as it is where none is reachable (flagged `reorient`, its branch nearest the range).
fn nearest_branch<F: Float>(
    c: OrientableCommand<F>,
    range: Option<(F, F)>,
    from: F,
) -> OrientableCommand<F> {
    // Within a quarter turn of `from` no other branch is nearer (nor, in range, nearer
    // and reachable).
    if c.reorient || (c.beta - from).abs() <= F::PI / F::from_f64(2.0) {
        return c;
    }
    // The contact direction (a, b) = -(sin beta, cos beta) has c.beta as its branch of
    // phi_dot = +1 at r = 1 (eqs. 8, 10): the rules' answer is beta + 2 m pi where they
    // return phi_dot > 0, beta + pi + 2 m pi (phi_dot flipped) otherwise.
    let (s, co) = c.beta.sin_cos();
    let unit = match range {
        None => steer::steer_free(-s, -co, F::ONE, from),
        Some(r) => steer::steer_wide(-s, -co, F::ONE, r, from),
    };
    let phi_dot = if unit.phi_dot > F::ZERO { c.phi_dot } else { -c.phi_dot };
    OrientableCommand { beta: unit.beta, phi_dot, reorient: unit.reorient }
}

/// `beta` clamped to `range`, if any.
fn clamp_to<F: Float>(range: Option<(F, F)>, beta: F) -> F {
    match range {
        Some((lo, _)) if beta < lo => lo,
        Some((_, hi)) if beta > hi => hi,
        _ => beta,
    }
}

/// The s with |s x - was| <= r, as an interval; `None` if empty.
fn interval<F: Float>(x: F, was: F, r: F) -> Option<(F, F)> {
    if x == F::ZERO {
        return (was.abs() <= r).then_some((F::from_f64(-1e300), F::from_f64(1e300)));
    }
    let (a, b) = ((was - r) / x, (was + r) / x);
    Some(if a < b { (a, b) } else { (b, a) })
}

/// The s with |s c - p| <= r for 2-vectors, as an interval; `None` if empty.
fn interval2<F: Float>(c: [F; 2], p: [F; 2], r: F) -> Option<(F, F)> {
    let cc = c[0] * c[0] + c[1] * c[1];
    let cp = c[0] * p[0] + c[1] * p[1];
    let pp = p[0] * p[0] + p[1] * p[1];
    if cc == F::ZERO {
        return (pp <= r * r).then_some((F::from_f64(-1e300), F::from_f64(1e300)));
    }
    let disc = cp * cp - cc * (pp - r * r);
    if disc < F::ZERO {
        return None;
    }
    let d = disc.sqrt();
    Some(((cp - d) / cc, (cp + d) / cc))
}

fn min<F: Float>(a: F, b: F) -> F {
    if a < b { a } else { b }
}

fn max<F: Float>(a: F, b: F) -> F {
    if a > b { a } else { b }
}
