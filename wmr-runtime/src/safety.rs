//! Commands safe to send to a real robot, for every robot type at once: limits that keep
//! the path, timeouts, halts, and faults that never reach a wheel. `no_std`, no heap.
//!
//! Every wheel motion is linear in the robot's body velocity at a given steering (eqs.
//! 10, 17-20), so scaling the whole velocity by s in [0, 1] scales every wheel command
//! by s and keeps the steering angles, the direction of motion and the curvature
//! omega / v: the path. [`Safe`] picks the largest such s that keeps every limit, instead
//! of clipping wheels one by one (which would change the path).

use crate::command::{Rates, WheelCommand};
use crate::control::{ControlError, Controller, body_velocity};
use crate::kinematics::{Kinematics, MAX_WHEELS};
use crate::limits::Limits;
use crate::math::Float;
use crate::reference::{Sample, wrap};
use crate::types::{Posture, WheelKind, to_global};

/// What a safe step did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Status<F> {
    /// The controller's command, within every limit.
    Tracking,
    /// The command scaled by this factor (< 1) to keep the limits.
    Scaled(F),
    /// The reference is older than the timeout, or the limits could not be met along
    /// the command: decelerating along the last motion within the acceleration limits.
    Decelerating,
    /// Every driven wheel at zero, steering held.
    Halted,
    /// The inputs were refused (the reason); the wheels are halted.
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

/// A controller behind limits, timeouts and fault handling.
#[derive(Clone, Debug)]
pub struct Safe<K: Kinematics> {
    controller: Controller<K>,
    limits: Limits<K::Float>,
    wheels: [WheelCommand<K::Float>; MAX_WHEELS],
    /// Body velocity (u, v, w) of the last command.
    body: [K::Float; 3],
    /// ... and of the one before, for the jerk limits.
    body_before: [K::Float; 3],
    halted: bool,
    n: usize,
}

impl<K: Kinematics> Safe<K> {
    /// Wraps a controller with the robot's limits (from its description), or others.
    pub fn new(controller: Controller<K>, limits: Option<Limits<K::Float>>) -> Self {
        let kin = controller.kinematics();
        let n = kin.wheel_count().min(MAX_WHEELS);
        let limits = limits.unwrap_or_else(|| kin.limits());
        let mut wheels = [WheelCommand::rest(WheelKind::Fixed, K::Float::ZERO); MAX_WHEELS];
        for (i, w) in wheels.iter_mut().enumerate().take(n) {
            let spec = kin.wheel(i);
            *w = WheelCommand::rest(spec.kind, spec.initial_angle);
        }
        Safe {
            controller,
            limits,
            wheels,
            body: [K::Float::ZERO; 3],
            body_before: [K::Float::ZERO; 3],
            halted: false,
            n,
        }
    }

    /// The wrapped controller.
    pub fn controller(&self) -> &Controller<K> {
        &self.controller
    }

    /// The limits in force.
    pub fn limits(&self) -> &Limits<K::Float> {
        &self.limits
    }

    /// Stops at once: every driven wheel to zero, steering held. The next `step` with a
    /// good, fresh reference resumes.
    pub fn halt(&mut self) -> SafeOutput<'_, K::Float> {
        self.halt_wheels();
        self.halted = true;
        self.output(Status::Halted)
    }

    fn halt_wheels(&mut self) {
        for w in &mut self.wheels[..self.n] {
            *w = w.at_rest();
        }
        self.body_before = self.body;
        self.body = [K::Float::ZERO; 3];
    }

    fn output(&self, status: Status<K::Float>) -> SafeOutput<'_, K::Float> {
        SafeOutput { wheels: &self.wheels[..self.n], velocity: self.g_velocity_of(None), status }
    }

    fn g_velocity_of(&self, theta: Option<K::Float>) -> Rates<K::Float> {
        let [u, v, w] = self.body;
        let (vx, vy) = to_global(theta.unwrap_or(K::Float::ZERO).sin_cos(), u, v);
        Rates { vx, vy, omega: w }
    }

    /// One safe step. `age` is how old the reference sample is (s); a sample older than
    /// the timeout, or none, decelerates the robot to a stop within its acceleration
    /// limits. Non-finite inputs halt the wheels and report a fault; the next good step
    /// resumes tracking.
    pub fn step(
        &mut self,
        reference: Option<&Sample<K::Float>>,
        age: K::Float,
        estimate: &Posture<K::Float>,
        sensed: &[K::Float],
    ) -> SafeOutput<'_, K::Float> {
        let dt = self.controller.sample_time();
        if !(estimate.x.is_finite() && estimate.y.is_finite() && estimate.theta.is_finite()) {
            self.halt_wheels();
            return self.output(Status::Fault("the estimated posture is not finite"));
        }
        if sensed.iter().any(|a| !a.is_finite()) {
            self.halt_wheels();
            return self.output(Status::Fault("a sensed angle is not finite"));
        }
        let stale = !age.is_finite() || self.limits.timeout.is_some_and(|t| age > t);
        let reference = match reference {
            Some(r) if !stale => r,
            _ => return self.decelerate(estimate, sensed, dt),
        };
        let prev_wheels = self.wheels;
        let prev_body = self.body;
        let out = match self.controller.step(reference, estimate, sensed) {
            Ok(o) => (o.velocity, {
                let mut w = [WheelCommand::rest(WheelKind::Fixed, K::Float::ZERO); MAX_WHEELS];
                w[..o.wheels.len()].copy_from_slice(o.wheels);
                w
            }),
            Err(ControlError::NonFinite(what)) => {
                self.halt_wheels();
                return self.output(Status::Fault(what));
            }
            Err(_) => {
                // The inverse kinematics refused the command (e.g. a steering angle that
                // must be reached by reorienting): stop rather than guess.
                return self.decelerate(estimate, sensed, dt);
            }
        };
        let (velocity, mut wheels) = out;
        let body = body_velocity(&velocity, estimate.theta);
        // Steering that cannot turn this far in one step turns at the limit, and the robot
        // slows until it catches up (stopped when 0.35 rad or more behind): an upper bound
        // on the scale, as hard as the others, so the acceleration limits still hold.
        let catch_up = match self.limits.steering_rate {
            Some(rate) => {
                let excess =
                    limit_steering(&mut wheels[..self.n], &prev_wheels[..self.n], rate * dt);
                max(K::Float::ZERO, K::Float::ONE - excess / K::Float::from_f64(0.35))
            }
            None => K::Float::ONE,
        };
        let Some(s) = self.scale(&body, &wheels, &prev_wheels, &prev_body, dt, catch_up) else {
            return self.decelerate(estimate, sensed, dt);
        };
        if !(s >= K::Float::ZERO && s <= K::Float::ONE) {
            return self.decelerate(estimate, sensed, dt);
        }
        for w in &mut wheels[..self.n] {
            *w = w.scaled(s);
        }
        if wheels[..self.n].iter().any(|w| !w.is_finite()) {
            self.halt_wheels();
            return self.output(Status::Fault("a command would not be finite"));
        }
        self.wheels = wheels;
        self.body_before = self.body;
        self.body = [body[0] * s, body[1] * s, body[2] * s];
        self.halted = false;
        let status = if s < K::Float::ONE { Status::Scaled(s) } else { Status::Tracking };
        SafeOutput {
            wheels: &self.wheels[..self.n],
            velocity: self.g_velocity_of(Some(estimate.theta)),
            status,
        }
    }

    /// The interval of scales s in [0, upper] that keep every speed and acceleration
    /// limit, or `None` if it is empty.
    fn bounds(
        &self,
        body: &[K::Float; 3],
        wheels: &[WheelCommand<K::Float>; MAX_WHEELS],
        prev: &[WheelCommand<K::Float>; MAX_WHEELS],
        prev_body: &[K::Float; 3],
        dt: K::Float,
        upper: K::Float,
    ) -> Option<(K::Float, K::Float)> {
        let z = K::Float::ZERO;
        let l = &self.limits;
        let mut lo = z;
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
        for i in 0..self.n {
            if !self.controller.kinematics().wheel(i).driven {
                continue;
            }
            let (phi, was) = (wheels[i].phi_dot(), prev[i].phi_dot());
            if let Some(m) = l.wheel_speed
                && phi.abs() > m
            {
                hi = min(hi, m / phi.abs());
            }
            // |s phi - was| <= a dt. A castor's rotation also follows its swing, which no
            // scale can undo: its acceleration limit is not enforced (soft).
            if let Some(a) = l.wheel_acceleration
                && !matches!(wheels[i], WheelCommand::Castor(_))
            {
                let (x, y) = interval(phi, was, a * dt)?;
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
        (lo <= hi + K::Float::from_f64(1e-12)).then_some((lo, hi))
    }

    /// The largest s in [0, 1] within every limit (jerk as near as they allow), or
    /// `None` if none is.
    fn scale(
        &self,
        body: &[K::Float; 3],
        wheels: &[WheelCommand<K::Float>; MAX_WHEELS],
        prev: &[WheelCommand<K::Float>; MAX_WHEELS],
        prev_body: &[K::Float; 3],
        dt: K::Float,
        upper: K::Float,
    ) -> Option<K::Float> {
        let (lo, hi) = self.bounds(body, wheels, prev, prev_body, dt, upper)?;
        let speed = body[0].hypot(body[1]);
        let l = &self.limits;
        // Jerk (soft): the change of acceleration along the path (of the speed, which the
        // scale sets; the direction is the command's) and of omega. Where it conflicts
        // with the hard limits above it yields: s goes as near its interval as they allow.
        let pp = &self.body_before;
        let (mut jl, mut jh) = (K::Float::from_f64(-1e300), K::Float::from_f64(1e300));
        if let Some(j) = l.linear_jerk {
            let (now, before) = (prev_body[0].hypot(prev_body[1]), pp[0].hypot(pp[1]));
            if let Some((x, y)) = interval(speed, now * two::<K::Float>() - before, j * dt * dt) {
                jl = max(jl, x);
                jh = min(jh, y);
            }
        }
        if let Some(j) = l.angular_jerk
            && let Some((x, y)) =
                interval(body[2], prev_body[2] * two::<K::Float>() - pp[2], j * dt * dt)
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
    /// the last body velocity at the current posture and sensed angles (a castor's motion
    /// depends on its angle, which moved), scaled by the smallest s the acceleration
    /// limits accept; if the inverse kinematics refuses, the last command is scaled.
    fn decelerate(
        &mut self,
        estimate: &Posture<K::Float>,
        sensed: &[K::Float],
        dt: K::Float,
    ) -> SafeOutput<'_, K::Float> {
        let z = K::Float::ZERO;
        let body = self.body;
        if body[0].hypot(body[1]) + body[2].abs() <= K::Float::from_f64(1e-9) {
            self.halt_wheels();
            self.halted = true;
            return self.output(Status::Decelerating);
        }
        let n = self.n;
        let mut angles = [z; MAX_WHEELS];
        angles[..n].copy_from_slice(self.controller.angles());
        for (i, a) in sensed.iter().enumerate().take(n) {
            if self.controller.kinematics().wheel(i).kind == WheelKind::Castor {
                angles[i] = *a;
            }
        }
        let g = self.g_velocity_of(Some(estimate.theta));
        let velocity = crate::types::Velocity::new(g.vx, g.vy, g.omega);
        let mut now = self.wheels;
        let solved = self
            .controller
            .kinematics()
            .inverse_into(estimate, &velocity, &angles[..n], &mut now[..n])
            .is_ok()
            && now[..n].iter().all(|c| c.is_finite());
        let mut base = if solved { now } else { self.wheels };
        // Steering keeps its rate limit while braking too.
        if let Some(rate) = self.limits.steering_rate {
            limit_steering(&mut base[..n], &self.wheels[..n], rate * dt);
        }
        // The smallest scale the limits accept (s = 0, a stop, where they allow it).
        let s = match self.bounds(&body, &base, &self.wheels, &body, dt, K::Float::ONE) {
            Some((lo, _)) => max(lo, z),
            None => {
                // The wheel limits cannot all hold (a castor swung): keep the body's
                // acceleration limits, slowing by s changes x by (1 - s)|x|.
                let mut s = z;
                for (limit, x) in [
                    (self.limits.linear_acceleration, body[0].hypot(body[1])),
                    (self.limits.angular_acceleration, body[2].abs()),
                ] {
                    if let Some(a) = limit
                        && x > z
                    {
                        s = max(s, K::Float::ONE - a * dt / x);
                    }
                }
                // (A swinging castor may then exceed its wheel limits while braking.)
                s
            }
        };
        if s <= z {
            self.halt_wheels();
            self.halted = true;
            return self.output(Status::Decelerating);
        }
        for (w, b) in self.wheels[..n].iter_mut().zip(&base[..n]) {
            *w = b.scaled(s);
        }
        self.body_before = self.body;
        self.body = [body[0] * s, body[1] * s, body[2] * s];
        SafeOutput {
            wheels: &self.wheels[..self.n],
            velocity: self.g_velocity_of(Some(estimate.theta)),
            status: Status::Decelerating,
        }
    }

    /// Whether the last step left every driven wheel at rest.
    pub fn is_halted(&self) -> bool {
        self.halted
    }
}

/// Turns each orientable wheel at most `step` from its previous angle; returns the
/// largest angle any wheel is left behind by.
fn limit_steering<F: Float>(
    wheels: &mut [WheelCommand<F>],
    previous: &[WheelCommand<F>],
    step: F,
) -> F {
    let mut behind = F::ZERO;
    for (w, p) in wheels.iter_mut().zip(previous) {
        if let (WheelCommand::Orientable(c), WheelCommand::Orientable(q)) = (w, p) {
            let want = wrap(c.beta - q.beta);
            if want.abs() > step {
                behind = max(behind, want.abs() - step);
                c.beta = q.beta + if want > F::ZERO { step } else { -step };
            }
        }
    }
    behind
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

fn two<F: Float>() -> F {
    F::from_f64(2.0)
}

fn min<F: Float>(a: F, b: F) -> F {
    if a < b { a } else { b }
}

fn max<F: Float>(a: F, b: F) -> F {
    if a > b { a } else { b }
}
