//! Knowing where the robot is (the estimator of the paper's Fig. 3): odometry
//! integrated exactly on SE(2), gyro heading, and a pose estimator that fuses the
//! odometry with absolute fixes, late ones included. `no_std`, no allocation: the
//! history of past steps is a fixed ring of `H` entries.
//!
//! The filter is an extended Kalman filter on (x, y, theta) whose process is the
//! odometry itself: each step's body twist comes from the forward kinematics of the
//! wheel readings, and its covariance from the readings' deviations carried through
//! the same forward kinematics (the velocity is linear in the rotation rates at given
//! steering angles, so one call per read rate gives its column exactly). Heading and
//! position errors are therefore correlated as the wheels make them (a bicycle's
//! heading error is its distance error times the curvature), which is what lets a gyro
//! correct distance on a turn. WPILib's pose estimator, by contrast, blends fixes with
//! a constant diagonal gain q / (q + sqrt(q r)); this one computes the gain from the
//! covariance at the fix's time.

// 3x3 and 6x6 matrices are indexed by row and column throughout.
#![allow(clippy::needless_range_loop)]

use crate::command::WheelCommand;
use crate::error::FkError;
use crate::kinematics::{Kinematics, MAX_WHEELS};
use crate::math::Float;
use crate::reference::wrap;
use crate::types::{Posture, WheelKind};
use core::fmt;

/// The pose change (dx, dy, dtheta), in the frame of R at the start, of a body twist
/// `xi` = (u dt, v dt, w dt) held over the step: the exponential map of SE(2),
/// (dx, dy) = V(dtheta) (u dt, v dt) with V = [[sin/phi, -(1 - cos)/phi],
/// [(1 - cos)/phi, sin/phi]]. Exact for a constant twist (the arc, not the Euler step);
/// `1 - cos` is computed without cancellation, and below 1e-3 rad by its series.
pub fn increment<F: Float>(xi: [F; 3]) -> [F; 3] {
    let [a, b, phi] = xi;
    let (sa, ca) = sinc_cosc(phi);
    [a * sa - b * ca, a * ca + b * sa, phi]
}

/// (sin(phi) / phi, (1 - cos(phi)) / phi), accurate to rounding at every phi.
fn sinc_cosc<F: Float>(phi: F) -> (F, F) {
    if phi.abs() < F::from_f64(1e-3) {
        // Series to phi^5: the first omitted terms are below 1e-22.
        let p2 = phi * phi;
        let s = F::ONE - p2 / F::from_f64(6.0) * (F::ONE - p2 / F::from_f64(20.0));
        let c = phi / F::from_f64(2.0)
            * (F::ONE - p2 / F::from_f64(12.0) * (F::ONE - p2 / F::from_f64(30.0)));
        return (s, c);
    }
    let (s, c) = phi.sin_cos();
    // 1 - cos = sin^2 / (1 + cos) where cos > 0 (no cancellation); else no cancellation.
    let one_minus_cos = if c > F::ZERO { s * s / (F::ONE + c) } else { F::ONE - c };
    (s / phi, one_minus_cos / phi)
}

/// `p` moved by the increment `d` = (dx, dy, dtheta) given in R at `p`.
pub fn compose<F: Float>(p: &Posture<F>, d: [F; 3]) -> Posture<F> {
    let (s, c) = p.theta.sin_cos();
    Posture::new(p.x + d[0] * c - d[1] * s, p.y + d[0] * s + d[1] * c, p.theta + d[2])
}

/// How the estimator gets the heading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Heading<F> {
    /// From the wheels: the forward kinematics' omega.
    Wheels,
    /// The gyro replaces the wheels' heading: each step turns by the gyro's change (an
    /// angle reading) or its rate times dt (a rate reading), as WPILib's odometry does.
    /// `sigma` is the deviation of one step's turn so measured (rad).
    Gyro {
        /// Deviation of one step's turn (rad).
        sigma: F,
    },
    /// The gyro fuses with the wheels: the wheels predict the turn; an angle reading is
    /// a measurement of the heading (deviation `sigma`, rad) in the Kalman filter, a
    /// rate reading a measurement of the step's omega (deviation `sigma`, rad/s) that
    /// conditions the whole body twist on it.
    Fused {
        /// Deviation of one reading (rad for angles, rad/s for rates).
        sigma: F,
    },
}

/// One gyro reading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GyroReading<F> {
    /// The gyro's angle (rad), in its own zero: the estimator keeps the offset to the
    /// heading in G (set by [`Estimator::reset`] or the first reading).
    Angle(F),
    /// The gyro's rate (rad/s) over the step.
    Rate(F),
}

/// An absolute fix: (x, y) and optionally theta, with their deviations (GPS, lidar
/// localization, vision tags).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fix<F> {
    /// x in G (m).
    pub x: F,
    /// y in G (m).
    pub y: F,
    /// Heading in G (rad), if the sensor gives one.
    pub theta: Option<F>,
    /// Deviation of x and of y (m).
    pub sigma_xy: F,
    /// Deviation of theta (rad); ignored without theta.
    pub sigma_theta: F,
}

impl<F: Float> Fix<F> {
    /// A fix of the whole posture.
    pub fn posture(p: Posture<F>, sigma_xy: F, sigma_theta: F) -> Self {
        Fix { x: p.x, y: p.y, theta: Some(p.theta), sigma_xy, sigma_theta }
    }
    /// A fix of the position alone.
    pub fn position(x: F, y: F, sigma_xy: F) -> Self {
        Fix { x, y, theta: None, sigma_xy, sigma_theta: F::ONE }
    }
}

/// Why an estimator refuses a reading, a fix or a setting. A refused call leaves the
/// estimate as it was.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum EstimateError {
    /// The time step is not positive and finite.
    SampleTime(f64),
    /// An input is NaN or infinite.
    NonFinite(&'static str),
    /// A standard deviation is negative, zero where it must be positive, or not finite.
    Deviation {
        /// What it is the deviation of.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// The forward kinematics refused the wheel readings.
    Kinematics(FkError),
    /// A fix is stamped after the estimator's present.
    FixInFuture {
        /// The fix's time stamp (s).
        t: f64,
        /// The estimator's time (s).
        now: f64,
    },
    /// A fix is older than the latency the estimator accepts.
    FixTooLate {
        /// How old the fix is (s).
        age: f64,
        /// The largest age accepted (s).
        max_latency: f64,
    },
    /// A fix is older than the history kept: it cannot be applied at its time.
    FixBeforeHistory {
        /// The fix's time stamp (s).
        t: f64,
        /// The oldest time a fix can be applied at (s).
        oldest: f64,
        /// The history's length in steps.
        capacity: usize,
    },
    /// A wheel index past the robot's wheels.
    WheelIndex {
        /// The index given.
        index: usize,
        /// Wheels in the robot.
        wheels: usize,
    },
}

impl fmt::Display for EstimateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EstimateError::SampleTime(t) => {
                write!(f, "the time step {t} s must be positive and finite")
            }
            EstimateError::NonFinite(what) => write!(f, "{what} is not a finite number"),
            EstimateError::Deviation { what, value } => write!(
                f,
                "the standard deviation of {what} is {value}: give a positive finite number"
            ),
            EstimateError::Kinematics(e) => write!(f, "the wheel readings: {e}"),
            EstimateError::FixInFuture { t, now } => write!(
                f,
                "the fix is stamped t = {t} s, after the estimator's present {now} s: stamp it with the time it was measured, at most the present"
            ),
            EstimateError::FixTooLate { age, max_latency } => write!(
                f,
                "the fix is {age} s old, more than the {max_latency} s latency accepted: drop it or raise the latency (within the history)"
            ),
            EstimateError::FixBeforeHistory { t, oldest, capacity } => write!(
                f,
                "the fix at t = {t} s is older than the history of {capacity} steps, which reaches back to {oldest} s: it is refused, not applied at the wrong time; keep a longer history"
            ),
            EstimateError::WheelIndex { index, wheels } => {
                write!(
                    f,
                    "wheel {index} does not exist: the robot has {wheels} wheels (0 to {})",
                    wheels.saturating_sub(1)
                )
            }
        }
    }
}

impl core::error::Error for EstimateError {}

impl From<FkError> for EstimateError {
    fn from(e: FkError) -> Self {
        EstimateError::Kinematics(e)
    }
}

type Mat<F> = [[F; 3]; 3];

fn zero<F: Float>() -> Mat<F> {
    [[F::ZERO; 3]; 3]
}

/// One step of the history: the odometry's twist and covariance over the step, the
/// measurements applied at its end, and the estimate after them.
#[derive(Clone, Copy, Debug)]
struct Entry<F> {
    /// End of the step (s).
    t: F,
    /// Length of the step (s).
    dt: F,
    /// Body twist (u dt, v dt, w dt).
    twist: [F; 3],
    /// Its covariance, in R.
    q: Mat<F>,
    /// A gyro heading measurement (in G) and its variance, applied at the end.
    gyro: Option<(F, F)>,
    /// A fix applied at the end.
    fix: Option<Fix<F>>,
    /// The estimate after the step.
    post: Posture<F>,
    /// Its covariance.
    cov: Mat<F>,
}

impl<F: Float> Entry<F> {
    fn empty() -> Self {
        Entry {
            t: F::ZERO,
            dt: F::ZERO,
            twist: [F::ZERO; 3],
            q: zero(),
            gyro: None,
            fix: None,
            post: Posture::new(F::ZERO, F::ZERO, F::ZERO),
            cov: zero(),
        }
    }
}

/// A pose estimator for any robot: exact SE(2) odometry from the wheels through
/// [`Kinematics`], optional gyro ([`Heading`]), absolute fixes with deviations applied
/// at their time stamps (the odometry replayed on top) within a history of `H` steps,
/// and slip gating. No allocation; every refused input leaves the estimate unchanged.
///
/// Without noise settings it is pure dead reckoning (the covariance stays what it was
/// set to, and fixes then weigh nothing): give the wheels' deviation with
/// [`Estimator::with_wheel_noise`] for fixes to count.
#[derive(Clone, Debug)]
pub struct Estimator<F, const H: usize = 64> {
    posture: Posture<F>,
    cov: Mat<F>,
    time: F,
    heading: Heading<F>,
    gyro_offset: Option<F>,
    last_gyro: Option<F>,
    sigma: [F; MAX_WHEELS],
    steer_sigma: [F; MAX_WHEELS],
    slip: Option<F>,
    max_latency: F,
    residual: F,
    // The state at the start of the oldest entry.
    base_time: F,
    base: Posture<F>,
    base_cov: Mat<F>,
    entries: [Entry<F>; H],
    head: usize,
    len: usize,
}

impl<F: Float, const H: usize> Estimator<F, H> {
    const HISTORY: () = assert!(H > 0, "the estimator's history needs at least one entry");

    /// Starts at a known posture at time `time` (s), with no uncertainty, the heading
    /// from the wheels, no wheel noise, no slip gating, and fixes accepted as far back
    /// as the history reaches.
    pub fn new(start: Posture<F>, time: F) -> Self {
        let () = Self::HISTORY;
        Estimator {
            posture: start,
            cov: zero(),
            time,
            heading: Heading::Wheels,
            gyro_offset: None,
            last_gyro: None,
            sigma: [F::ZERO; MAX_WHEELS],
            steer_sigma: [F::ZERO; MAX_WHEELS],
            slip: None,
            max_latency: F::from_f64(f64::MAX),
            residual: F::ZERO,
            base_time: time,
            base: start,
            base_cov: zero(),
            entries: [Entry::empty(); H],
            head: 0,
            len: 0,
        }
    }

    /// The deviation (rad/s) of every driven wheel's rotation-rate reading.
    pub fn with_wheel_noise(mut self, sigma: F) -> Result<Self, EstimateError> {
        check_deviation("a wheel rate reading", sigma, true)?;
        self.sigma = [sigma; MAX_WHEELS];
        Ok(self)
    }

    /// The deviation (rad/s) of every steered castor's steering-rate reading.
    pub fn with_steering_noise(mut self, sigma: F) -> Result<Self, EstimateError> {
        check_deviation("a steering rate reading", sigma, true)?;
        self.steer_sigma = [sigma; MAX_WHEELS];
        Ok(self)
    }

    /// The deviations (rad/s) of one wheel's readings (file order): its rotation rate
    /// and, for a steered castor, its steering rate. They may change at every step (a
    /// noise proportional to the speed).
    pub fn set_wheel_noise(
        &mut self,
        wheel: usize,
        rotation: F,
        steering: F,
    ) -> Result<(), EstimateError> {
        check_deviation("a wheel rate reading", rotation, true)?;
        check_deviation("a steering rate reading", steering, true)?;
        if wheel >= MAX_WHEELS {
            return Err(EstimateError::WheelIndex { index: wheel, wheels: MAX_WHEELS });
        }
        self.sigma[wheel] = rotation;
        self.steer_sigma[wheel] = steering;
        Ok(())
    }

    /// The initial uncertainty: deviations of x, y (m) and theta (rad).
    pub fn with_initial_deviation(mut self, sigma: [F; 3]) -> Result<Self, EstimateError> {
        for s in sigma {
            check_deviation("the initial posture", s, true)?;
        }
        self.cov = zero();
        for (i, s) in sigma.iter().enumerate() {
            self.cov[i][i] = *s * *s;
        }
        self.base_cov = self.cov;
        Ok(self)
    }

    /// How the heading is measured. `gyro` is the gyro's angle now, if it reads angles:
    /// its offset to the present heading is kept from here on (without it, the first
    /// angle reading sets the offset).
    pub fn with_heading(
        mut self,
        heading: Heading<F>,
        gyro: Option<F>,
    ) -> Result<Self, EstimateError> {
        match heading {
            Heading::Wheels => {}
            Heading::Gyro { sigma } | Heading::Fused { sigma } => {
                check_deviation("the gyro", sigma, !matches!(heading, Heading::Fused { .. }))?
            }
        }
        if gyro.is_some_and(|g| !g.is_finite()) {
            return Err(EstimateError::NonFinite("the gyro angle"));
        }
        self.heading = heading;
        self.gyro_offset = gyro.map(|g| self.posture.theta - g);
        self.last_gyro = gyro;
        Ok(self)
    }

    /// Slip gating: where the forward kinematics' residual exceeds `threshold` (m/s) the
    /// readings disagree beyond their noise, and the step is trusted less: the residual
    /// is added as a deviation of each body velocity component (u and v in m/s, omega
    /// as residual / scale in rad/s) over the step.
    pub fn with_slip_threshold(mut self, threshold: F) -> Result<Self, EstimateError> {
        check_deviation("the slip threshold", threshold, false)?;
        self.slip = Some(threshold);
        Ok(self)
    }

    /// The oldest fix accepted (s); older ones are refused.
    pub fn with_max_latency(mut self, latency: F) -> Result<Self, EstimateError> {
        check_deviation("the fix latency", latency, true)?;
        self.max_latency = latency;
        Ok(self)
    }

    /// The estimate.
    pub fn posture(&self) -> Posture<F> {
        self.posture
    }

    /// Its covariance (x, y, theta).
    pub fn covariance(&self) -> [[F; 3]; 3] {
        self.cov
    }

    /// The estimator's time (s): the start plus every step's dt.
    pub fn time(&self) -> F {
        self.time
    }

    /// The forward kinematics' residual at the last update (m/s): the slip indicator.
    pub fn residual(&self) -> F {
        self.residual
    }

    /// The gyro's offset: heading in G = gyro angle + offset.
    pub fn gyro_offset(&self) -> Option<F> {
        self.gyro_offset
    }

    /// Sets the gyro's offset (heading in G = gyro angle + offset); `None`: the next
    /// angle reading sets it to the present heading.
    pub fn set_gyro_offset(&mut self, offset: Option<F>) {
        self.gyro_offset = offset.filter(|o| o.is_finite());
        self.last_gyro = None;
    }

    /// Sets the estimate (a reset, or a fix taken as exact), at the present time, with
    /// the given deviations; the history is cleared. `gyro`, the gyro's angle now,
    /// re-zeroes it to this heading (as WPILib's `resetPosition`); without it the next
    /// angle reading does.
    pub fn reset(
        &mut self,
        posture: Posture<F>,
        sigma: [F; 3],
        gyro: Option<F>,
    ) -> Result<(), EstimateError> {
        if !(posture.x.is_finite() && posture.y.is_finite() && posture.theta.is_finite()) {
            return Err(EstimateError::NonFinite("the reset posture"));
        }
        if gyro.is_some_and(|g| !g.is_finite()) {
            return Err(EstimateError::NonFinite("the gyro angle"));
        }
        for s in sigma {
            check_deviation("the reset posture", s, true)?;
        }
        self.posture = posture;
        self.cov = zero();
        for (i, s) in sigma.iter().enumerate() {
            self.cov[i][i] = *s * *s;
        }
        self.gyro_offset = gyro.map(|g| posture.theta - g);
        self.last_gyro = gyro;
        self.base_time = self.time;
        self.base = posture;
        self.base_cov = self.cov;
        self.len = 0;
        self.head = 0;
        Ok(())
    }

    /// One step of odometry: the wheel readings (as commands, file order, as
    /// [`Kinematics::forward_from`] takes them) and the gyro over the last `dt` seconds.
    /// Returns the new estimate.
    pub fn update<K: Kinematics<Float = F>>(
        &mut self,
        kin: &K,
        readings: &[WheelCommand<F>],
        gyro: Option<GyroReading<F>>,
        dt: F,
    ) -> Result<Posture<F>, EstimateError> {
        if !(dt.is_finite() && dt > F::ZERO) {
            return Err(EstimateError::SampleTime(dt.to_f64()));
        }
        match gyro {
            Some(GyroReading::Angle(g)) if !g.is_finite() => {
                return Err(EstimateError::NonFinite("the gyro angle"));
            }
            Some(GyroReading::Rate(g)) if !g.is_finite() => {
                return Err(EstimateError::NonFinite("the gyro rate"));
            }
            _ => {}
        }
        // The body twist: the forward kinematics at theta = 0 answers in R.
        let odo = kin.forward_from(F::ZERO, readings)?;
        let mut eta = [odo.velocity.vx, odo.velocity.vy, odo.velocity.omega];
        let mut c = self.velocity_covariance(kin, readings)?;
        if let Some(threshold) = self.slip
            && odo.residual > threshold
        {
            let r = odo.residual;
            let w = r / kin.scale();
            c[0][0] = c[0][0] + r * r;
            c[1][1] = c[1][1] + r * r;
            c[2][2] = c[2][2] + w * w;
        }
        let mut gyro_measurement = None;
        let mut last_gyro = self.last_gyro;
        let mut offset = self.gyro_offset;
        match (self.heading, gyro) {
            (Heading::Gyro { sigma }, Some(reading)) => {
                let turn = match reading {
                    GyroReading::Angle(g) => {
                        let turn = last_gyro.map(|l| wrap(g - l));
                        last_gyro = Some(g);
                        turn
                    }
                    GyroReading::Rate(r) => Some(r * dt),
                };
                if let Some(turn) = turn {
                    // The wheels' omega and its correlations give way to the gyro's turn.
                    eta[2] = turn / dt;
                    for k in 0..3 {
                        c[2][k] = F::ZERO;
                        c[k][2] = F::ZERO;
                    }
                    c[2][2] = sigma * sigma / (dt * dt);
                }
            }
            (Heading::Fused { sigma }, Some(GyroReading::Rate(r))) => {
                // Condition the body velocity on omega = r + noise (Gaussian conditioning).
                let s = c[2][2] + sigma * sigma;
                if s > F::ZERO {
                    let k = [c[0][2] / s, c[1][2] / s, c[2][2] / s];
                    let innovation = r - eta[2];
                    let row = c[2];
                    for i in 0..3 {
                        eta[i] = eta[i] + k[i] * innovation;
                        for j in 0..3 {
                            c[i][j] = c[i][j] - k[i] * row[j];
                        }
                    }
                }
            }
            (Heading::Fused { sigma }, Some(GyroReading::Angle(g))) => {
                let o = *offset.get_or_insert(self.posture.theta - g);
                gyro_measurement = Some((g + o, sigma * sigma));
                last_gyro = Some(g);
            }
            _ => {}
        }
        let dt2 = dt * dt;
        let mut q = zero();
        for i in 0..3 {
            for j in 0..3 {
                q[i][j] = c[i][j] * dt2;
            }
        }
        let entry = Entry {
            t: self.time + dt,
            dt,
            twist: [eta[0] * dt, eta[1] * dt, eta[2] * dt],
            q,
            gyro: gyro_measurement,
            fix: None,
            post: self.posture,
            cov: self.cov,
        };
        let (post, cov) = apply(self.posture, self.cov, &entry);
        if !(post.x.is_finite() && post.y.is_finite() && post.theta.is_finite()) {
            return Err(EstimateError::NonFinite("the estimate (the readings are too large)"));
        }
        if self.len == H {
            self.evict();
        }
        let i = self.index(self.len);
        self.entries[i] = Entry { post, cov, ..entry };
        self.len += 1;
        self.posture = post;
        self.cov = cov;
        self.time = entry.t;
        self.residual = odo.residual;
        self.last_gyro = last_gyro;
        self.gyro_offset = offset;
        Ok(post)
    }

    /// Applies an absolute fix measured at time `t` (s): at its time within the history
    /// (the step it falls in is split there, exactly on the arc), with the odometry and
    /// every later measurement replayed on top. Returns the new present estimate.
    pub fn add_fix(&mut self, fix: Fix<F>, t: F) -> Result<Posture<F>, EstimateError> {
        if !(fix.x.is_finite() && fix.y.is_finite() && fix.theta.is_none_or(Float::is_finite)) {
            return Err(EstimateError::NonFinite("the fix"));
        }
        if !t.is_finite() {
            return Err(EstimateError::NonFinite("the fix's time stamp"));
        }
        check_deviation("the fix's position", fix.sigma_xy, false)?;
        if fix.theta.is_some() {
            check_deviation("the fix's heading", fix.sigma_theta, false)?;
        }
        let slack = F::TOLERANCE * (F::ONE + self.time.abs());
        if t > self.time + slack {
            return Err(EstimateError::FixInFuture { t: t.to_f64(), now: self.time.to_f64() });
        }
        let t = if t > self.time { self.time } else { t };
        let age = self.time - t;
        if age > self.max_latency {
            return Err(EstimateError::FixTooLate {
                age: age.to_f64(),
                max_latency: self.max_latency.to_f64(),
            });
        }
        // With a full history, the oldest step gives way to the split: a fix must be
        // after its end.
        let oldest = if self.len == H { self.entry(0).t } else { self.base_time };
        if t < oldest - slack {
            return Err(EstimateError::FixBeforeHistory {
                t: t.to_f64(),
                oldest: oldest.to_f64(),
                capacity: H,
            });
        }
        if self.len == 0 {
            let (p, c) = measure_fix(self.posture, self.cov, &fix);
            self.posture = p;
            self.cov = c;
            self.base = p;
            self.base_cov = c;
            return Ok(p);
        }
        if self.len == H {
            self.evict();
        }
        let k = (0..self.len).find(|&k| self.entry(k).t >= t).unwrap_or(self.len - 1);
        let e = *self.entry(k);
        let t0 = e.t - e.dt;
        let f = if e.dt > F::ZERO { clamp01((t - t0) / e.dt) } else { F::ONE };
        if f >= F::ONE && e.fix.is_none() {
            self.entry_mut(k).fix = Some(fix);
        } else {
            let g = F::ONE - f;
            // One reading's error holds over its whole step: the first part's
            // twist has f^2 of its variance; the rest takes the remainder, so that the
            // step's end keeps the variance of the whole (the correlation across the
            // fix is dropped).
            let first = Entry {
                t: if t < t0 { t0 } else { t },
                dt: e.dt * f,
                twist: scale3(e.twist, f),
                q: scale_m(&e.q, f * f),
                gyro: None,
                fix: Some(fix),
                ..e
            };
            let rest = Entry {
                dt: e.dt * g,
                twist: scale3(e.twist, g),
                q: scale_m(&e.q, F::ONE - f * f),
                ..e
            };
            for j in (k + 1..self.len).rev() {
                let (from, to) = (self.index(j), self.index(j + 1));
                self.entries[to] = self.entries[from];
            }
            let (a, b) = (self.index(k), self.index(k + 1));
            self.entries[a] = first;
            self.entries[b] = rest;
            self.len += 1;
        }
        self.replay(k);
        Ok(self.posture)
    }

    /// The estimate at time `t` within the history (the step it falls in interpolated
    /// on its arc), as later fixes left it; `None` outside the history.
    pub fn posture_at(&self, t: F) -> Option<Posture<F>> {
        if !(t.is_finite() && t >= self.base_time && t <= self.time) {
            return None;
        }
        let mut prior = self.base;
        for k in 0..self.len {
            let e = self.entry(k);
            if e.t >= t {
                let f = if e.dt > F::ZERO { clamp01((t - (e.t - e.dt)) / e.dt) } else { F::ONE };
                if f >= F::ONE {
                    return Some(e.post);
                }
                return Some(compose(&prior, increment(scale3(e.twist, f))));
            }
            prior = e.post;
        }
        Some(self.posture)
    }

    fn replay(&mut self, from: usize) {
        let (mut p, mut c) = if from == 0 {
            (self.base, self.base_cov)
        } else {
            let e = self.entry(from - 1);
            (e.post, e.cov)
        };
        for k in from..self.len {
            let e = *self.entry(k);
            (p, c) = apply(p, c, &e);
            let slot = self.entry_mut(k);
            slot.post = p;
            slot.cov = c;
        }
        self.posture = p;
        self.cov = c;
    }

    /// Covariance of the body velocity (u, v, w) from the read rates' deviations: the
    /// forward kinematics is linear in the rates at given steering angles, so the
    /// readings with one rate set to its deviation and the others at rest give that
    /// rate's contribution exactly.
    fn velocity_covariance<K: Kinematics<Float = F>>(
        &self,
        kin: &K,
        readings: &[WheelCommand<F>],
    ) -> Result<Mat<F>, EstimateError> {
        let n = kin.wheel_count().min(MAX_WHEELS).min(readings.len());
        let mut c = zero();
        if self.sigma[..n].iter().chain(&self.steer_sigma[..n]).all(|s| *s == F::ZERO) {
            return Ok(c);
        }
        let mut probe = [WheelCommand::rest(WheelKind::Fixed, F::ZERO); MAX_WHEELS];
        for (p, r) in probe.iter_mut().zip(&readings[..n]) {
            *p = r.at_rest();
        }
        for i in 0..n {
            let (sigma, steer) = (self.sigma[i], self.steer_sigma[i]);
            if sigma == F::ZERO && steer == F::ZERO {
                continue;
            }
            let spec = kin.wheel(i);
            let rest = probe[i];
            let mut add = |probe: &mut [WheelCommand<F>], one: WheelCommand<F>| {
                probe[i] = one;
                let col = kin.forward_from(F::ZERO, &probe[..n]);
                probe[i] = rest;
                let v = col?.velocity;
                let m = [v.vx, v.vy, v.omega];
                for a in 0..3 {
                    for b in 0..3 {
                        c[a][b] = c[a][b] + m[a] * m[b];
                    }
                }
                Ok::<(), FkError>(())
            };
            if spec.driven && sigma > F::ZERO {
                add(&mut probe, rest.with_phi_dot(sigma))?;
            }
            if let (true, true, WheelCommand::Castor(mut cc)) =
                (spec.steered, steer > F::ZERO, rest)
            {
                cc.beta_dot = steer;
                add(&mut probe, WheelCommand::Castor(cc))?;
            }
        }
        Ok(c)
    }

    fn index(&self, i: usize) -> usize {
        (self.head + i) % H
    }

    fn entry(&self, i: usize) -> &Entry<F> {
        &self.entries[self.index(i)]
    }

    fn entry_mut(&mut self, i: usize) -> &mut Entry<F> {
        let i = self.index(i);
        &mut self.entries[i]
    }

    /// Drops the oldest entry: the base moves to its end.
    fn evict(&mut self) {
        if self.len == 0 {
            return;
        }
        let e = self.entries[self.head];
        self.base_time = e.t;
        self.base = e.post;
        self.base_cov = e.cov;
        self.head = (self.head + 1) % H;
        self.len -= 1;
    }
}

fn check_deviation<F: Float>(what: &'static str, s: F, zero_ok: bool) -> Result<(), EstimateError> {
    let ok = s.is_finite() && (s > F::ZERO || (zero_ok && s == F::ZERO));
    if ok { Ok(()) } else { Err(EstimateError::Deviation { what, value: s.to_f64() }) }
}

fn clamp01<F: Float>(x: F) -> F {
    if x < F::ZERO {
        F::ZERO
    } else if x > F::ONE {
        F::ONE
    } else {
        x
    }
}

fn scale3<F: Float>(v: [F; 3], s: F) -> [F; 3] {
    [v[0] * s, v[1] * s, v[2] * s]
}

fn scale_m<F: Float>(m: &Mat<F>, s: F) -> Mat<F> {
    let mut out = *m;
    for row in &mut out {
        for x in row.iter_mut() {
            *x = *x * s;
        }
    }
    out
}

/// One history entry on a prior: the gyro's heading (if any) conditions the step's
/// twist, the pose moves along it, then the fix (if any) is measured.
fn apply<F: Float>(p: Posture<F>, cov: Mat<F>, e: &Entry<F>) -> (Posture<F>, Mat<F>) {
    let (p, c) = predict(p, cov, e.twist, &e.q, e.gyro);
    match &e.fix {
        Some(fix) => measure_fix(p, c, fix),
        None => (p, c),
    }
}

/// EKF step on SE(2) in the augmented state (x, y, theta, xi): the prior pose and the
/// step's twist xi = (u dt, v dt, w dt) are independent, with covariances P and Q. A
/// gyro heading z of the pose after the step measures theta + xi_w, which is linear in
/// the augmented state: it is applied there, exactly, before the nonlinear motion, so
/// that a twist the wheels fix poorly (a castor's omega near a singular steering) is
/// corrected before it bends the arc. Then p+ = p (+) exp(xi) and
/// P+ = J S J^T, J = [d p+ / d p, d p+ / d xi] (the exact Jacobians of the arc).
fn predict<F: Float>(
    p: Posture<F>,
    cov: Mat<F>,
    xi: [F; 3],
    q: &Mat<F>,
    gyro: Option<(F, F)>,
) -> (Posture<F>, Mat<F>) {
    let mut s = [[F::ZERO; 6]; 6];
    for i in 0..3 {
        for j in 0..3 {
            s[i][j] = cov[i][j];
            s[i + 3][j + 3] = q[i][j];
        }
    }
    let mut state = [p.x, p.y, p.theta, xi[0], xi[1], xi[2]];
    if let Some((z, r)) = gyro {
        // h = e_theta + e_xi_w.
        let hs: [F; 6] = core::array::from_fn(|j| s[2][j] + s[5][j]);
        let var = hs[2] + hs[5] + r;
        if var > F::ZERO {
            // Wrapped against the prior heading only: the step's turn stays unwrapped,
            // so that a wild wheel turn is corrected, not taken modulo a turn.
            let innovation = wrap(z - state[2]) - state[5];
            for i in 0..6 {
                let k = hs[i] / var;
                state[i] = state[i] + k * innovation;
                for j in 0..6 {
                    s[i][j] = s[i][j] - k * hs[j];
                }
            }
        }
    }
    let (p, xi) = (Posture::new(state[0], state[1], state[2]), [state[3], state[4], state[5]]);
    let d = increment(xi);
    let (sn, cs) = p.theta.sin_cos();
    let (gx, gy) = (d[0] * cs - d[1] * sn, d[0] * sn + d[1] * cs);
    let next = Posture::new(p.x + gx, p.y + gy, p.theta + d[2]);
    // d p+ / d xi: the translation is R(theta) V(phi) (a, b); its phi column is
    // R(theta) V'(phi) (a, b).
    let (sa, ca) = sinc_cosc(xi[2]);
    let (ds, dc) = sinc_cosc_derivative(xi[2]);
    let (a, b) = (xi[0], xi[1]);
    let (tx, ty) = (a * ds - b * dc, a * dc + b * ds);
    let rot = |u: F, v: F| (u * cs - v * sn, u * sn + v * cs);
    let (j00, j10) = rot(sa, ca);
    let (j01, j11) = rot(-ca, sa);
    let (j02, j12) = rot(tx, ty);
    let z = F::ZERO;
    let o = F::ONE;
    let jac = [[o, z, -gy, j00, j01, j02], [z, o, gx, j10, j11, j12], [z, z, o, z, z, o]];
    let mut js = [[F::ZERO; 6]; 3];
    for i in 0..3 {
        for j in 0..6 {
            let mut acc = F::ZERO;
            for k in 0..6 {
                acc = acc + jac[i][k] * s[k][j];
            }
            js[i][j] = acc;
        }
    }
    let mut out = zero();
    for i in 0..3 {
        for j in 0..3 {
            let mut acc = F::ZERO;
            for k in 0..6 {
                acc = acc + js[i][k] * jac[j][k];
            }
            out[i][j] = acc;
        }
    }
    (next, symmetric(out))
}

/// The derivatives of (sin(phi) / phi, (1 - cos(phi)) / phi) in phi.
fn sinc_cosc_derivative<F: Float>(phi: F) -> (F, F) {
    if phi.abs() < F::from_f64(1e-3) {
        let p2 = phi * phi;
        let ds = -phi / F::from_f64(3.0) * (F::ONE - p2 / F::from_f64(10.0));
        let dc =
            F::from_f64(0.5) * (F::ONE - p2 / F::from_f64(4.0) * (F::ONE - p2 / F::from_f64(18.0)));
        return (ds, dc);
    }
    let (s, c) = phi.sin_cos();
    let (sa, ca) = sinc_cosc(phi);
    ((c - sa) / phi, (s - ca) / phi)
}

/// A scalar Kalman update of component `i` (0 x, 1 y, 2 theta) measured as `z` with
/// variance `r`; the heading's innovation is wrapped.
fn measure<F: Float>(p: Posture<F>, cov: Mat<F>, i: usize, z: F, r: F) -> (Posture<F>, Mat<F>) {
    let s = cov[i][i] + r;
    if s <= F::ZERO || !s.is_finite() {
        return (p, cov);
    }
    let state = [p.x, p.y, p.theta];
    let innovation = if i == 2 { wrap(z - state[2]) } else { z - state[i] };
    let k = [cov[0][i] / s, cov[1][i] / s, cov[2][i] / s];
    let row = cov[i];
    let mut c = cov;
    for a in 0..3 {
        for b in 0..3 {
            c[a][b] = cov[a][b] - k[a] * row[b];
        }
    }
    let next = Posture::new(
        state[0] + k[0] * innovation,
        state[1] + k[1] * innovation,
        state[2] + k[2] * innovation,
    );
    (next, symmetric(c))
}

/// A fix as sequential scalar updates (exactly the joint update: its noise is diagonal
/// and each row measures one coordinate).
fn measure_fix<F: Float>(p: Posture<F>, cov: Mat<F>, fix: &Fix<F>) -> (Posture<F>, Mat<F>) {
    let r = fix.sigma_xy * fix.sigma_xy;
    let (p, c) = measure(p, cov, 0, fix.x, r);
    let (p, c) = measure(p, c, 1, fix.y, r);
    match fix.theta {
        Some(theta) => measure(p, c, 2, theta, fix.sigma_theta * fix.sigma_theta),
        None => (p, c),
    }
}

fn symmetric<F: Float>(mut m: Mat<F>) -> Mat<F> {
    let half = F::from_f64(0.5);
    for i in 0..3 {
        for j in i + 1..3 {
            let a = (m[i][j] + m[j][i]) * half;
            m[i][j] = a;
            m[j][i] = a;
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn increment_is_the_arc() {
        // u = 1 m/s, w = 1 rad/s for pi s: half the unit circle about (0, 1).
        let d = increment([core::f64::consts::PI, 0.0, core::f64::consts::PI]);
        assert!(d[0].abs() < 1e-15 && (d[1] - 2.0).abs() < 1e-15, "{d:?}");
        // Either side of the series' threshold: chord length 2 sin(phi / 2) / phi * a.
        for phi in [0.999e-3, 1.001e-3, 1e-7, 0.3, 3.0, -2.0] {
            let d = increment([1.0, 0.0, phi]);
            let chord = 2.0 * libm::sin(phi / 2.0) / phi;
            assert!((libm::hypot(d[0], d[1]) - chord.abs()).abs() < 1e-15, "{phi}: {d:?}");
            // The chord is at half the turn.
            assert!((libm::atan2(d[1], d[0]) - phi / 2.0).abs() < 1e-12, "{phi}");
        }
    }
}
