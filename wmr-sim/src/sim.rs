//! A plant simulator (the dynamic loop of Fig. 3): actuators with low-level dynamics and
//! limits, the true posture integrated from the *actual* wheel motions through the
//! forward kinematics (never from the command), seeded sensor noise, and a closed-loop
//! runner that records a trace. Behind the `std` feature.

// Wheels are indexed across parallel fixed arrays (specs, actual, commands, states).
#![allow(clippy::needless_range_loop)]

use std::collections::VecDeque;
use wmr_runtime::control::{LowLevel, SecondOrder, arc_step, body_velocity};
use wmr_runtime::reference::wrap;
use wmr_runtime::{
    CastorCommand, ControlError, Controller, DeadReckoning, EstimateError, Estimator, Fix, FkError,
    GyroReading, Kinematics, MAX_WHEELS, Posture, Rates, Reference, Sample, Velocity, WheelCommand,
    WheelKind,
};

/// Steps of history the plant's estimator keeps: late fixes up to this many control
/// steps old can be applied at their time (0.25 s latency at 1 kHz needs 250).
pub const HISTORY: usize = 1024;

/// The sensors an estimating plant adds to its encoders ([`Plant::with_estimator`]).
/// Their draws come from a generator of their own, so that the encoders' draws stay
/// those of the same seed without them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensors {
    /// Seed of the gyro's and the fixes' noise.
    pub seed: u64,
    /// A gyro reading the true heading plus white noise of this deviation (rad) every
    /// step, zeroed at the start heading; `None`: no gyro.
    pub gyro: Option<f64>,
    /// Absolute fixes, if any.
    pub fixes: Option<FixSensor>,
}

/// Absolute fixes of the true posture at a rate, with Gaussian noise, delivered late.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixSensor {
    /// Fixes per second.
    pub rate: f64,
    /// Deviation of x and y (m).
    pub sigma_xy: f64,
    /// Deviation of theta (rad); `None`: position-only fixes.
    pub sigma_theta: Option<f64>,
    /// Delay between measuring a fix and delivering it (s).
    pub latency: f64,
}

/// The estimator of a plant, its extra sensors and what they delivered.
#[derive(Clone, Debug)]
struct Estimating {
    estimator: Estimator<f64, HISTORY>,
    sensors: Sensors,
    rng: Rng,
    next_fix: f64,
    queue: VecDeque<(f64, Fix<f64>)>,
    delivered: Vec<(f64, Posture)>,
    refused: usize,
}

/// Steering actuator dynamics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SteerDynamics {
    /// The angle follows the command at once.
    Ideal,
    /// First order with the given 2 % settling time (s): tau = settling / 4.
    FirstOrder {
        /// Settling time (s).
        settling: f64,
    },
}

/// Traction actuator dynamics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DriveDynamics {
    /// The rotation rate follows the command at once.
    Ideal,
    /// Second order with the given 2 % settling time (s) and overshoot (fraction):
    /// zeta = -ln(os) / sqrt(pi^2 + ln(os)^2), omega_n = 4 / (zeta settling); solved
    /// exactly over each step.
    SecondOrder {
        /// Settling time (s).
        settling: f64,
        /// Overshoot, e.g. 0.15.
        overshoot: f64,
    },
}

/// Gaussian sensor noise (standard deviations), from a seeded generator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Noise {
    /// Seed: the same seed gives the same run, bit for bit.
    pub seed: u64,
    /// On x and y of the estimated posture (m).
    pub position: f64,
    /// On theta of the estimated posture and on sensed angles (rad).
    pub angle: f64,
    /// On the rates the encoders read ([`Plant::encoders`]): every wheel's phi_dot and a
    /// castor's beta_dot (rad/s), drawn each sample.
    pub encoder: f64,
}

/// The actuators of every wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Actuators {
    /// Steering loops (orientable wheels, steered castors).
    pub steer: SteerDynamics,
    /// Traction loops (driven wheels).
    pub drive: DriveDynamics,
    /// Largest steering rate (rad/s), if any.
    pub steer_rate_limit: Option<f64>,
    /// Sensor noise, if any.
    pub noise: Option<Noise>,
}

impl Actuators {
    /// Ideal low-level loops, no noise.
    pub const IDEAL: Actuators = Actuators {
        steer: SteerDynamics::Ideal,
        drive: DriveDynamics::Ideal,
        steer_rate_limit: None,
        noise: None,
    };

    /// The low-level loops measured on the paper's forklift (section V.C): first-order
    /// steering settling in 1.5 s, second-order traction settling in 3.5 s with 15 %
    /// overshoot.
    pub const PAPER_FORKLIFT: Actuators = Actuators {
        steer: SteerDynamics::FirstOrder { settling: 1.5 },
        drive: DriveDynamics::SecondOrder { settling: 3.5, overshoot: 0.15 },
        steer_rate_limit: None,
        noise: None,
    };
}

impl Actuators {
    /// The low-level loops as a compensating controller models them
    /// ([`wmr_runtime::Controller::with_compensation`]): tau = settling / 4 of first-order
    /// steering, (wn, zeta) of second-order traction ([`second_order`]). The rate limit
    /// and the noise are not part of the model.
    pub fn low_level(&self) -> LowLevel<f64> {
        LowLevel {
            steering: match self.steer {
                SteerDynamics::Ideal => 0.0,
                SteerDynamics::FirstOrder { settling } => settling / 4.0,
            },
            traction: match self.drive {
                DriveDynamics::Ideal => None,
                DriveDynamics::SecondOrder { settling, overshoot } => {
                    let (damping, natural_frequency) = second_order(settling, overshoot);
                    Some(SecondOrder { natural_frequency, damping })
                }
            },
        }
    }
}

/// The paper's practical stability criterion (section V.C): the kinematic loop's settling
/// time (about 5 / a) at least twice the slowest low-level settling time, so
/// a <= 5 / (2 * slowest). For the forklift, 5 / (2 * 3.5) = 0.71 1/s.
pub fn practical_pole_limit(settling_times: &[f64]) -> f64 {
    let slowest = settling_times.iter().copied().fold(0.0, f64::max);
    5.0 / (2.0 * slowest)
}

/// A small deterministic generator (splitmix64) with Gaussian draws.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// Seeded.
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Standard normal (Box-Muller).
    pub fn normal(&mut self) -> f64 {
        let u1 = self.uniform().max(1e-300);
        let u2 = self.uniform();
        libm::sqrt(-2.0 * libm::log(u1)) * libm::cos(2.0 * core::f64::consts::PI * u2)
    }
}

/// The simulated robot: true posture and the actual motion of every wheel.
#[derive(Clone, Debug)]
pub struct Plant<K: Kinematics<Float = f64>> {
    kin: K,
    actuators: Actuators,
    /// The true posture.
    pub posture: Posture,
    actual: [WheelCommand; MAX_WHEELS],
    rate: [f64; MAX_WHEELS], // d(phi_dot)/dt of second-order traction
    n: usize,
    rng: Rng,
    odometry: Option<DeadReckoning<f64>>,
    estimating: Option<Box<Estimating>>,
    time: f64,
    velocity: Rates,
    steering_sensors: bool,
}

impl<K: Kinematics<Float = f64>> Plant<K> {
    /// A robot at rest at `posture`, wheels at their initial angles.
    pub fn new(kin: K, actuators: Actuators, posture: Posture) -> Self {
        let n = kin.wheel_count().min(MAX_WHEELS);
        let mut actual = [WheelCommand::rest(WheelKind::Fixed, 0.0); MAX_WHEELS];
        for (i, a) in actual.iter_mut().enumerate().take(n) {
            let w = kin.wheel(i);
            *a = WheelCommand::rest(w.kind, w.initial_angle);
        }
        let seed = actuators.noise.map_or(0, |n| n.seed);
        let rng = Rng::new(seed);
        Plant {
            kin,
            actuators,
            posture,
            actual,
            rate: [0.0; MAX_WHEELS],
            n,
            rng,
            odometry: None,
            estimating: None,
            time: 0.0,
            velocity: Rates::default(),
            steering_sensors: false,
        }
    }

    /// Senses the orientable wheels' steering angles too ([`Plant::measured_angles`]),
    /// for a controller that reads them (cosine scaling).
    pub fn with_steering_sensors(mut self) -> Self {
        self.steering_sensors = true;
        self
    }

    /// Localizes by dead reckoning from the encoders ([`Plant::encoders`], noisy with
    /// the noise's `encoder` and `angle`) instead of a posture sensor: from here on
    /// [`Plant::measured_posture`] is the odometry's estimate, started at the true posture.
    pub fn with_odometry(mut self) -> Self {
        self.odometry = Some(DeadReckoning::new(self.posture));
        self
    }

    /// Localizes by `estimator` (configured by the caller: wheel noise, heading source,
    /// latency) fed with the encoders ([`Plant::encoders`]) and `sensors`: a gyro zeroed
    /// at the present heading, and fixes of the true posture delivered `latency` late.
    /// From here on [`Plant::measured_posture`] is the estimate.
    pub fn with_estimator(
        mut self,
        mut estimator: Estimator<f64, HISTORY>,
        sensors: Sensors,
    ) -> Self {
        estimator.set_gyro_offset(Some(self.posture.theta));
        self.estimating = Some(Box::new(Estimating {
            estimator,
            sensors,
            rng: Rng::new(sensors.seed ^ 0x6a09_e667_f3bc_c908),
            next_fix: self.time,
            queue: VecDeque::new(),
            delivered: Vec::new(),
            refused: 0,
        }));
        self
    }

    /// The estimator, when the plant localizes by one.
    pub fn estimator(&self) -> Option<&Estimator<f64, HISTORY>> {
        self.estimating.as_ref().map(|e| &e.estimator)
    }

    /// The fixes delivered to the estimator so far: (time measured, fix).
    pub fn fixes(&self) -> &[(f64, Posture)] {
        self.estimating.as_ref().map_or(&[], |e| &e.delivered)
    }

    /// Fixes the estimator refused (too late for its history).
    pub fn refused_fixes(&self) -> usize {
        self.estimating.as_ref().map_or(0, |e| e.refused)
    }

    /// The dead reckoning, when the plant localizes by it.
    pub fn odometry(&self) -> Option<&DeadReckoning<f64>> {
        self.odometry.as_ref()
    }

    /// The robot's velocity over the last step: the forward kinematics of the wheel
    /// motions averaged over it (zero before the first step).
    pub fn velocity(&self) -> Rates {
        self.velocity
    }

    /// The actual wheel motions (what encoders would read).
    pub fn wheels(&self) -> &[WheelCommand] {
        &self.actual[..self.n]
    }

    /// What the encoders read: the actual wheel motions with the noise's `encoder` on
    /// every rotation and steering rate and its `angle` on the steering angles; `out`
    /// takes one entry per wheel (extra entries are left alone). Without noise, the
    /// actual motions.
    pub fn encoders(&mut self, out: &mut [WheelCommand]) {
        let (rate, angle) = self.actuators.noise.map_or((0.0, 0.0), |n| (n.encoder, n.angle));
        for (o, actual) in out.iter_mut().zip(&self.actual[..self.n]) {
            let mut draw = |sigma: f64| if sigma > 0.0 { sigma * self.rng.normal() } else { 0.0 };
            *o = actual.with_phi_dot(actual.phi_dot() + draw(rate));
            match o {
                WheelCommand::Orientable(c) => c.beta += draw(angle),
                WheelCommand::Castor(c) => {
                    c.beta_dot += draw(rate);
                    c.beta += draw(angle);
                }
                WheelCommand::Fixed(_) | WheelCommand::Swedish(_) => {}
            }
        }
    }

    /// The posture a sensor reports: the true one plus noise, or the odometry's
    /// estimate ([`Plant::with_odometry`]).
    pub fn measured_posture(&mut self) -> Posture {
        if let Some(odometry) = &self.odometry {
            return odometry.posture;
        }
        if let Some(e) = &self.estimating {
            return e.estimator.posture();
        }
        match self.actuators.noise {
            Some(n) => Posture::new(
                self.posture.x + n.position * self.rng.normal(),
                self.posture.y + n.position * self.rng.normal(),
                self.posture.theta + n.angle * self.rng.normal(),
            ),
            None => self.posture,
        }
    }

    /// The castor angles a sensor reports, per wheel, and with steering sensors
    /// ([`Plant::with_steering_sensors`]) the orientable wheels' (other entries: 0).
    pub fn measured_angles(&mut self, out: &mut [f64]) {
        let noise = self.actuators.noise.map_or(0.0, |n| n.angle);
        for i in 0..self.n.min(out.len()) {
            out[i] = match self.actual[i] {
                WheelCommand::Castor(CastorCommand { beta, .. }) => beta,
                WheelCommand::Orientable(c) if self.steering_sensors => c.beta,
                _ => {
                    out[i] = 0.0;
                    continue;
                }
            };
            if noise > 0.0 {
                out[i] += noise * self.rng.normal();
            }
        }
    }

    /// Advances `dt` under the commands, held over the step (the controller's zero-order
    /// hold): actuator dynamics integrated exactly, then the motion that the wheel
    /// motions, averaged over the step, produce (forward kinematics, exact arc step).
    /// Averaging matters for the sample time's effect: moving on the motions reached at
    /// the step's end would advance the plant by dt / 2 and hide the hold's delay.
    pub fn step(&mut self, commands: &[WheelCommand], dt: f64) -> Result<(), FkError> {
        let a = self.actuators;
        // Each wheel's driven rotation and steering angle averaged over the step, where
        // the loops' dynamics make them differ from the motions at its end.
        let mut means: [Option<(f64, Option<f64>)>; MAX_WHEELS] = [None; MAX_WHEELS];
        for i in 0..self.n.min(commands.len()) {
            let spec = self.kin.wheel(i);
            let actual = &mut self.actual[i];
            let cmd = commands[i];
            let (phi, phi_mean) =
                drive(a.drive, actual.phi_dot(), &mut self.rate[i], cmd.phi_dot(), dt);
            *actual = match (*actual, cmd) {
                (WheelCommand::Fixed(mut c), _) => {
                    c.phi_dot = if spec.driven { phi } else { c.phi_dot };
                    WheelCommand::Fixed(c)
                }
                (WheelCommand::Swedish(mut c), _) => {
                    c.phi_dot = if spec.driven { phi } else { c.phi_dot };
                    WheelCommand::Swedish(c)
                }
                (WheelCommand::Orientable(mut c), WheelCommand::Orientable(k)) => {
                    let target = match spec.steering_range {
                        Some((lo, hi)) => k.beta.clamp(lo, hi),
                        None => k.beta,
                    };
                    let (beta, beta_mean) = steer(a, c.beta, target, dt);
                    c.beta = beta;
                    c.phi_dot = if spec.driven { phi } else { c.phi_dot };
                    let rotation = if spec.driven { phi_mean } else { c.phi_dot };
                    means[i] = Some((rotation, Some(beta_mean)));
                    WheelCommand::Orientable(c)
                }
                (WheelCommand::Castor(mut c), WheelCommand::Castor(k)) => {
                    if spec.steered {
                        c.beta_dot = k.beta_dot;
                    }
                    c.phi_dot = if spec.driven { phi } else { c.phi_dot };
                    WheelCommand::Castor(c)
                }
                (same, _) => same,
            };
            if means[i].is_none() && spec.driven {
                means[i] = Some((phi_mean, None));
            }
        }
        let mut mean = self.actual;
        let mut averaged = false;
        for i in 0..self.n {
            if let Some((phi, beta)) = means[i] {
                let mut m = mean[i].with_phi_dot(phi);
                if let (WheelCommand::Orientable(c), Some(b)) = (&mut m, beta) {
                    c.beta = b;
                }
                averaged |= m != mean[i];
                mean[i] = m;
            }
        }
        // Passive wheels (non-driven rotations, free castors) follow the motion: fill
        // them from the inverse kinematics of the velocity the driven ones produce.
        let odo = self.kin.forward_from(self.posture.theta, &self.actual[..self.n])?;
        let v = Velocity::new(odo.velocity.vx, odo.velocity.vy, odo.velocity.omega);
        let mut angles = [0.0; MAX_WHEELS];
        for (i, g) in angles.iter_mut().enumerate().take(self.n) {
            *g = self.actual[i].beta().unwrap_or(0.0);
        }
        let mut passive = self.actual;
        if self
            .kin
            .inverse_into(&self.posture, &v, &angles[..self.n], &mut passive[..self.n])
            .is_ok()
        {
            for i in 0..self.n {
                let spec = self.kin.wheel(i);
                self.actual[i] = match (self.actual[i], passive[i]) {
                    (WheelCommand::Castor(mut c), WheelCommand::Castor(p)) => {
                        if !spec.steered {
                            c.beta_dot = p.beta_dot;
                        }
                        if !spec.driven {
                            c.phi_dot = p.phi_dot;
                        }
                        c.beta += c.beta_dot * dt;
                        WheelCommand::Castor(c)
                    }
                    (w, p) if !spec.driven => w.with_phi_dot(p.phi_dot()),
                    (w, _) => w,
                };
            }
        }
        let moved = if averaged {
            self.kin.forward_from(self.posture.theta, &mean[..self.n])?.velocity
        } else {
            odo.velocity
        };
        self.velocity = moved;
        self.posture = arc_step(&self.posture, body_velocity(&moved, self.posture.theta), dt);
        self.time += dt;
        if self.odometry.is_some() || self.estimating.is_some() {
            // What the encoders read over this step, integrated as an application would.
            let mut read = self.actual;
            self.encoders(&mut read[..self.n]);
            if let Some(odometry) = &mut self.odometry {
                odometry.update(&self.kin, &read[..self.n], dt).map_err(fk)?;
            }
            if let Some(e) = &mut self.estimating {
                e.step(&self.kin, &read[..self.n], self.posture, self.time, dt)?;
            }
        }
        Ok(())
    }
}

/// The kinematic error behind an estimator's refusal (the plant's own steps are
/// positive and finite, so only the readings can be refused).
fn fk(e: EstimateError) -> FkError {
    match e {
        EstimateError::Kinematics(e) => e,
        _ => FkError::NonFinite("the estimate"),
    }
}

impl Estimating {
    /// One step: the gyro and the encoders, then the fixes that are due.
    fn step<K: Kinematics<Float = f64>>(
        &mut self,
        kin: &K,
        read: &[WheelCommand],
        truth: Posture,
        t: f64,
        dt: f64,
    ) -> Result<(), FkError> {
        let start = self.estimator.gyro_offset().unwrap_or(0.0);
        let gyro = self
            .sensors
            .gyro
            .map(|sigma| GyroReading::Angle(truth.theta - start + sigma * self.rng.normal()));
        self.estimator.update(kin, read, gyro, dt).map_err(fk)?;
        if let Some(f) = self.sensors.fixes {
            if f.rate > 0.0 && t + 1e-9 * dt >= self.next_fix {
                self.next_fix += 1.0 / f.rate;
                let x = truth.x + f.sigma_xy * self.rng.normal();
                let y = truth.y + f.sigma_xy * self.rng.normal();
                let fix = match f.sigma_theta {
                    Some(s) => {
                        let theta = truth.theta + s * self.rng.normal();
                        Fix::posture(Posture::new(x, y, theta), f.sigma_xy, s)
                    }
                    None => Fix::position(x, y, f.sigma_xy),
                };
                self.queue.push_back((t, fix));
            }
            while let Some(&(stamp, fix)) = self.queue.front() {
                if stamp + f.latency > t + 1e-9 * dt {
                    break;
                }
                self.queue.pop_front();
                match self.estimator.add_fix(fix, stamp) {
                    Ok(_) => self
                        .delivered
                        .push((stamp, Posture::new(fix.x, fix.y, fix.theta.unwrap_or(f64::NAN)))),
                    Err(_) => self.refused += 1,
                }
            }
        }
        Ok(())
    }
}

/// One step of a traction loop under a command `u` held for `dt`: the rate at the
/// step's end and its mean over the step. Ideal, or second order solved exactly
/// (underdamped: the clamp in [`second_order`] keeps zeta below 1), so that the
/// simulation's own step adds no numerical damping to the loop.
fn drive(d: DriveDynamics, x: f64, rate: &mut f64, u: f64, dt: f64) -> (f64, f64) {
    match d {
        DriveDynamics::Ideal => (u, u),
        DriveDynamics::SecondOrder { settling, overshoot } => {
            let (zeta, wn) = second_order(settling, overshoot);
            let (sigma, wd) = (zeta * wn, wn * libm::sqrt(1.0 - zeta * zeta));
            // y = x - u obeys y'' + 2 sigma y' + wn^2 y = 0.
            let (y0, r0) = (x - u, *rate);
            let decay = libm::exp(-sigma * dt);
            let (s, c) = (libm::sin(wd * dt), libm::cos(wd * dt));
            let y = decay * (y0 * c + (r0 + sigma * y0) / wd * s);
            let r = decay * (r0 * c - (sigma * r0 + wn * wn * y0) / wd * s);
            // The ODE integrated over the step gives the integral of y.
            let mean = -(r - r0 + 2.0 * sigma * (y - y0)) / (wn * wn * dt);
            *rate = r;
            (u + y, u + mean)
        }
    }
}

/// (zeta, omega_n) of a second-order loop with this settling time and overshoot.
pub fn second_order(settling: f64, overshoot: f64) -> (f64, f64) {
    let os = overshoot.clamp(1e-6, 0.99);
    let l = libm::log(os);
    let zeta = -l / libm::sqrt(core::f64::consts::PI * core::f64::consts::PI + l * l);
    (zeta, 4.0 / (zeta * settling))
}

/// One step of a steering loop toward `target` held for `dt`, with the rate limit: the
/// angle at the step's end and its mean over the step (exact for the first order; a
/// rate-limited step moves at the limit, its mean half way).
fn steer(a: Actuators, beta: f64, target: f64, dt: f64) -> (f64, f64) {
    let (step, mean) = match a.steer {
        SteerDynamics::Ideal => (target - beta, target - beta),
        SteerDynamics::FirstOrder { settling } => {
            let tau = settling / 4.0;
            let left = 1.0 - libm::exp(-dt / tau);
            ((target - beta) * left, (target - beta) * (1.0 - tau / dt * left))
        }
    };
    match a.steer_rate_limit {
        Some(limit) if step.abs() > limit * dt => {
            let step = step.clamp(-limit * dt, limit * dt);
            (beta + step, beta + step / 2.0)
        }
        _ => (beta + step, beta + mean),
    }
}

/// One recorded instant of a closed-loop run.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    /// Time (s).
    pub t: f64,
    /// The reference.
    pub reference: Sample,
    /// The true posture.
    pub posture: Posture,
    /// Tracking errors (x, y, theta) = p_ref - p (theta wrapped).
    pub errors: [f64; 3],
    /// The commands.
    pub commands: Vec<WheelCommand>,
    /// The actual wheel motions.
    pub actual: Vec<WheelCommand>,
    /// The robot velocity commanded: the control velocity (eq. 5), omega completed by
    /// the robot where it fixes it (the last one a step could give).
    pub commanded: Rates,
    /// The robot's actual velocity over the step the command is held for (the
    /// forward kinematics of the wheel motions averaged over it; the last record keeps
    /// the step before). The paper's Fig. 9(c) sets the two side by side.
    pub velocity: Rates,
    /// The posture the controller was given, where the plant localizes by odometry or
    /// an estimator (after the step's measurements).
    pub estimate: Option<Posture>,
}

/// A closed-loop run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    /// The instants, every `record_every` steps.
    pub records: Vec<Record>,
    /// Steps whose inverse kinematics failed (the wheels kept their last command).
    pub failed_steps: usize,
    /// Where the plant localizes by odometry: the distance between its estimate and the
    /// true posture at the end (m).
    pub drift: Option<f64>,
    /// The fixes an estimating plant delivered: (time measured, fix; theta NaN for
    /// position-only fixes).
    pub fixes: Vec<(f64, Posture)>,
    /// Fixes its estimator refused.
    pub refused_fixes: usize,
}

impl Trace {
    /// The estimate's position error |estimate - true| over the records: (mean, max,
    /// final), in m; `None` without an estimate.
    pub fn estimate_errors(&self) -> Option<(f64, f64, f64)> {
        let errors: Vec<f64> = self
            .records
            .iter()
            .filter_map(|r| r.estimate.map(|e| (e.x - r.posture.x).hypot(e.y - r.posture.y)))
            .collect();
        let last = *errors.last()?;
        let mean = errors.iter().sum::<f64>() / errors.len() as f64;
        Some((mean, errors.iter().copied().fold(0.0, f64::max), last))
    }

    /// Largest |error| of a coordinate from time `from` on.
    pub fn peak(&self, coord: usize, from: f64) -> f64 {
        self.records
            .iter()
            .filter(|r| r.t >= from)
            .map(|r| r.errors[coord].abs())
            .fold(0.0, f64::max)
    }
    /// Root mean square of a coordinate's error.
    pub fn rms(&self, coord: usize) -> f64 {
        let n = self.records.len().max(1) as f64;
        libm::sqrt(self.records.iter().map(|r| r.errors[coord] * r.errors[coord]).sum::<f64>() / n)
    }
    /// The last error of a coordinate.
    pub fn last(&self, coord: usize) -> f64 {
        self.records.last().map_or(0.0, |r| r.errors[coord])
    }
    /// Largest error over the referenced coordinates (x, y, and theta if `full`) in
    /// [from, to).
    pub fn envelope(&self, from: f64, to: f64, full: bool) -> f64 {
        let k = if full { 3 } else { 2 };
        self.records
            .iter()
            .filter(|r| r.t >= from && r.t < to)
            .flat_map(|r| r.errors[..k].iter().map(|e| e.abs()))
            .fold(0.0, f64::max)
    }

    /// Whether the errors converge: [`Trace::verdict`]'s answer.
    pub fn converges(&self, window: f64, full: bool) -> bool {
        self.verdict(window, full).converges
    }

    /// How the errors (x, y, and theta if `full`) end, judged on their envelope: the
    /// peaks over consecutive quarters of `window`. An exponential is fitted to it over
    /// the run's second half (after the start's transient); the level is the last
    /// quarter's peak against the first window's. The errors converge where the level
    /// is below 1 and the envelope decays exponentially (a positive rate, R^2 at least
    /// 0.9), or, decaying or not, once they settle within 2 % of the start (a noise
    /// floor; an envelope at the numerical floor has no fit). A sustained oscillation
    /// above that band does not converge. The verdict rests on the rate, which a longer
    /// run measures more precisely but does not change, so it does not depend on how
    /// long one looks.
    pub fn verdict(&self, window: f64, full: bool) -> Verdict {
        let end = self.records.last().map_or(0.0, |r| r.t);
        let late_peak = self.envelope(end - window, end + 1.0, full);
        let k = if full { 3 } else { 2 };
        let finite = self.records.iter().all(|r| r.errors[..k].iter().all(|e| e.is_finite()));
        let quarter = window / 4.0;
        let start = self.envelope(f64::NEG_INFINITY, window, full);
        let fails = Verdict { converges: false, fit: None, level: f64::INFINITY, late_peak };
        if !finite || quarter.is_nan() || quarter <= 0.0 || end < 2.0 * window {
            return fails;
        }
        let quarters = libm::floor(end / quarter + 1e-9) as usize;
        let peaks: Vec<(f64, f64)> = (0..quarters)
            .map(|i| {
                let from = i as f64 * quarter;
                (from + quarter / 2.0, self.envelope(from, from + quarter, full))
            })
            .collect();
        let last = peaks.last().map_or(f64::INFINITY, |p| p.1);
        let level = if start > 0.0 { last / start } else { 0.0 };
        // Below this the envelope is rounding, not motion.
        let floor = 1e-9 * start;
        let late: Vec<(f64, f64)> = peaks
            .iter()
            .filter(|p| p.0 >= end / 2.0 && p.1 > floor)
            .map(|p| (p.0, libm::log(p.1)))
            .collect();
        let fit = fit_envelope(&late);
        // Decaying means decaying exponentially, as a linear mode does: a sustained
        // oscillation's envelope wanders about a level that no exponential explains.
        let decays = fit.is_some_and(|f| f.rate > 0.0 && f.r_squared >= EXPONENTIAL);
        let converges = level < 1.0 && (decays || level <= SETTLED);
        Verdict { converges, fit, level, late_peak }
    }

    /// The decay rate of the errors' envelope (x, y, and theta if `full`) from the start:
    /// the exponential fitted to the envelope's peaks over consecutive `quarter`s (s),
    /// from the first on, while they stay above `floor` times the first. Where
    /// [`Trace::verdict`] judges the run's second half, this measures the main transient
    /// of a run that decays fast as well as of one that decays slowly. `None` with fewer
    /// than three quarters above the floor.
    pub fn envelope_decay(&self, quarter: f64, floor: f64, full: bool) -> Option<EnvelopeFit> {
        let end = self.records.last().map_or(0.0, |r| r.t);
        if !(quarter.is_finite() && quarter > 0.0) {
            return None;
        }
        let quarters = libm::floor(end / quarter + 1e-9) as usize;
        let mut pts = Vec::new();
        let mut first = None;
        for i in 0..quarters {
            let from = i as f64 * quarter;
            let peak = self.envelope(from, from + quarter, full);
            if !peak.is_finite() {
                return None;
            }
            let start = *first.get_or_insert(peak);
            if peak <= floor * start {
                break;
            }
            pts.push((from + quarter / 2.0, libm::log(peak)));
        }
        fit_envelope(&pts)
    }

    /// The decay rate (1/s) of a coordinate's error, fitted on its clean exponential
    /// part: from 0.1 s after its peak until it first falls below 1 % of the peak
    /// (below, the sampled-data tracking floor of a curved reference shows).
    /// `None` if the error never exceeded `significant`.
    pub fn fitted_decay(&self, coord: usize, significant: f64) -> Option<f64> {
        let (t_peak, peak) = self
            .records
            .iter()
            .map(|r| (r.t, r.errors[coord].abs()))
            .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        if peak < significant {
            return None;
        }
        let from = t_peak + 0.1;
        let to = self
            .records
            .iter()
            .find(|r| r.t > from && r.errors[coord].abs() < 1e-2 * peak)
            .map_or(f64::INFINITY, |r| r.t);
        self.decay_rate(coord, from, to, 0.0)
    }

    /// The decay rate (1/s) of a coordinate's error: minus the least-squares slope of
    /// ln|e| over [from, to], using the samples where |e| is above `floor`.
    pub fn decay_rate(&self, coord: usize, from: f64, to: f64, floor: f64) -> Option<f64> {
        let pts: Vec<(f64, f64)> = self
            .records
            .iter()
            .filter(|r| r.t >= from && r.t <= to && r.errors[coord].abs() > floor)
            .map(|r| (r.t, libm::log(r.errors[coord].abs())))
            .collect();
        if pts.len() < 3 {
            return None;
        }
        let n = pts.len() as f64;
        let (mt, my) =
            (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
        let sxy: f64 = pts.iter().map(|p| (p.0 - mt) * (p.1 - my)).sum();
        let sxx: f64 = pts.iter().map(|p| (p.0 - mt) * (p.0 - mt)).sum();
        (sxx > 0.0).then(|| -sxy / sxx)
    }
}

/// Runs the closed loop for `duration` with the controller's sample time: each step
/// measures the plant (posture, castor angles), steps the controller on the reference
/// sample, and advances the plant under the commands.
pub fn run<K, P, R>(
    controller: &mut Controller<K>,
    plant: &mut Plant<P>,
    reference: &R,
    duration: f64,
    record_every: usize,
    mut progress: impl FnMut(f64),
) -> Result<Trace, ControlError>
where
    K: Kinematics<Float = f64>,
    P: Kinematics<Float = f64>,
    R: Reference<f64> + ?Sized,
{
    let dt = controller.sample_time();
    let steps = libm::ceil(duration / dt) as usize;
    let n = plant.n;
    let mut trace = Trace::default();
    let mut sensed = [0.0; MAX_WHEELS];
    let mut last: [WheelCommand; MAX_WHEELS] = plant.actual;
    let mut commanded = Rates::default();
    for k in 0..=steps {
        let t = k as f64 * dt;
        let r = reference.sample(t);
        let p = plant.measured_posture();
        plant.measured_angles(&mut sensed[..n]);
        match controller.step(&r, &p, &sensed[..n]) {
            Ok(out) => {
                last[..n].copy_from_slice(out.wheels);
                commanded = out.velocity;
            }
            Err(ControlError::Kinematics(_)) => trace.failed_steps += 1,
            Err(ControlError::NonFinite(w)) => return Err(ControlError::NonFinite(w)),
            Err(_) => trace.failed_steps += 1,
        }
        if k % record_every.max(1) == 0 {
            let pt = plant.posture;
            trace.records.push(Record {
                t,
                reference: r,
                posture: pt,
                errors: [r.x - pt.x, r.y - pt.y, wrap(r.theta - pt.theta)],
                commands: last[..n].to_vec(),
                actual: plant.wheels().to_vec(),
                commanded,
                velocity: Rates::default(),
                estimate: plant
                    .odometry()
                    .map(|o| o.posture)
                    .or(plant.estimator().map(|e| e.posture())),
            });
            progress(t);
        }
        if k < steps && plant.step(&last[..n], dt).is_err() {
            trace.failed_steps += 1;
        }
        if k % record_every.max(1) == 0
            && let Some(record) = trace.records.last_mut()
        {
            record.velocity = plant.velocity();
        }
    }
    trace.drift = plant.odometry().map(|o| {
        let (e, p) = (o.posture, plant.posture);
        (e.x - p.x).hypot(e.y - p.y)
    });
    trace.fixes = plant.fixes().to_vec();
    trace.refused_fixes = plant.refused_fixes();
    Ok(trace)
}

/// The least-squares line through (t, ln e) points (from three on): minus its slope,
/// and the share of the points' variance it explains.
fn fit_envelope(pts: &[(f64, f64)]) -> Option<EnvelopeFit> {
    if pts.len() < 3 {
        return None;
    }
    let n = pts.len() as f64;
    let (mt, my) =
        (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let sxx: f64 = pts.iter().map(|p| (p.0 - mt) * (p.0 - mt)).sum();
    let syy: f64 = pts.iter().map(|p| (p.1 - my) * (p.1 - my)).sum();
    if sxx.is_nan() || sxx <= 0.0 {
        return None;
    }
    let slope = pts.iter().map(|p| (p.0 - mt) * (p.1 - my)).sum::<f64>() / sxx;
    let residual: f64 = pts.iter().map(|p| (p.1 - my - slope * (p.0 - mt)).powi(2)).sum();
    let r_squared = if syy > 0.0 { 1.0 - residual / syy } else { 0.0 };
    Some(EnvelopeFit { rate: -slope, r_squared })
}

/// An exponential fitted to an error envelope.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnvelopeFit {
    /// Decay rate (1/s); negative where the envelope grows.
    pub rate: f64,
    /// The share of ln(envelope)'s variance the exponential explains (R^2): near 1
    /// for a mode decaying or growing, small for a sustained oscillation.
    pub r_squared: f64,
}

/// How a run's errors end ([`Trace::verdict`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Verdict {
    /// Whether the errors converge.
    pub converges: bool,
    /// The exponential fitted to the envelope over the run's second half; `None` where
    /// the envelope is at the numerical floor or the run is too short to fit one.
    pub fit: Option<EnvelopeFit>,
    /// The envelope's last quarter window against its first window (infinite for a
    /// run too short to judge or with non-finite errors).
    pub level: f64,
    /// Peak error over the last window (m).
    pub late_peak: f64,
}

/// The share of an envelope's variance an exponential must explain for a decay.
const EXPONENTIAL: f64 = 0.9;
/// The band (against the start) within which errors have settled, as a 2 % settling
/// time counts them.
const SETTLED: f64 = 0.02;

/// One pole of a stability sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepPoint {
    /// The pole (1/s).
    pub pole: f64,
    /// Whether the errors converge, the envelope's rate and level; a run that could not
    /// be simulated does not converge.
    pub verdict: Verdict,
}

impl SweepPoint {
    /// Whether the errors converge.
    pub fn converges(&self) -> bool {
        self.verdict.converges
    }
}

/// Where a sweep's errors stop converging.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Threshold {
    /// `pole` is the first that does not converge after `below`, which does.
    /// `crossing` is where the envelope's decay rate reaches zero, extrapolated from
    /// the last two converging poles' rates, where it falls in [`below`, `pole`].
    At {
        /// The first pole that does not converge (1/s).
        pole: f64,
        /// The pole before it (1/s).
        below: f64,
        /// The decay rate's zero (1/s).
        crossing: Option<f64>,
    },
    /// The first pole already does not converge: the threshold is below the range.
    BelowRange {
        /// The sweep's first pole (1/s).
        first: f64,
    },
    /// Every pole converges: the threshold is above the range.
    AboveRange {
        /// The sweep's last pole (1/s).
        last: f64,
    },
}

impl Threshold {
    /// The first pole that does not converge, where the sweep saw the change.
    pub fn pole(&self) -> Option<f64> {
        match self {
            Threshold::At { pole, .. } => Some(*pole),
            _ => None,
        }
    }
}

/// The stability study: runs `simulate` for each pole (increasing) and judges whether
/// its errors converge ([`Trace::verdict`] with `window`), then where they stop.
pub fn sweep(
    poles: &[f64],
    window: f64,
    full: bool,
    mut simulate: impl FnMut(f64) -> Option<Trace>,
) -> (Vec<SweepPoint>, Threshold) {
    let mut points = Vec::new();
    for &pole in poles {
        let verdict = match simulate(pole) {
            Some(t) => t.verdict(window, full),
            None => Verdict {
                converges: false,
                fit: None,
                level: f64::INFINITY,
                late_peak: f64::INFINITY,
            },
        };
        points.push(SweepPoint { pole, verdict });
    }
    let threshold = match points.iter().position(|p| !p.converges()) {
        Some(0) => Threshold::BelowRange { first: points[0].pole },
        None => Threshold::AboveRange { last: points.last().map_or(f64::NAN, |p| p.pole) },
        Some(i) => {
            let (pole, below) = (points[i].pole, points[i - 1].pole);
            let rate = |p: &SweepPoint| p.verdict.fit.map(|f| f.rate);
            let crossing = match (i >= 2).then(|| (&points[i - 2], &points[i - 1])) {
                Some((a, b)) => match (rate(a), rate(b)) {
                    (Some(ra), Some(rb)) if ra > rb && rb > 0.0 => {
                        Some(b.pole + rb * (b.pole - a.pole) / (ra - rb))
                            .filter(|c| (below..=pole).contains(c))
                    }
                    _ => None,
                },
                None => None,
            };
            Threshold::At { pole, below, crossing }
        }
    };
    (points, threshold)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A trace whose x error is `e(t)`, sampled every 10 ms for `duration`.
    fn trace(duration: f64, e: impl Fn(f64) -> f64) -> Trace {
        let records = (0..=(duration * 100.0).round() as usize)
            .map(|k| {
                let t = k as f64 * 0.01;
                Record {
                    t,
                    reference: Sample::default(),
                    posture: Posture::new(0.0, 0.0, 0.0),
                    errors: [e(t), 0.0, 0.0],
                    commands: Vec::new(),
                    actual: Vec::new(),
                    commanded: Rates::default(),
                    velocity: Rates::default(),
                    estimate: None,
                }
            })
            .collect();
        Trace { records, ..Trace::default() }
    }

    #[test]
    fn the_verdict_rests_on_the_envelope_not_on_the_run_length() {
        for (duration, window) in [(60.0, 10.0), (120.0, 20.0)] {
            // A slowly decaying oscillation: its rate, however long one looks.
            let slow = trace(duration, |t| 0.3 * libm::exp(-0.01 * t) * libm::cos(2.2 * t));
            let v = slow.verdict(window, false);
            let fit = v.fit.unwrap();
            assert!(v.converges && (fit.rate / 0.01 - 1.0).abs() < 0.02, "{v:?}");
            // The same growing: no.
            let grows = trace(duration, |t| 0.3 * libm::exp(0.01 * t) * libm::cos(2.2 * t));
            let v = grows.verdict(window, false);
            assert!(!v.converges && (v.fit.unwrap().rate / -0.01 - 1.0).abs() < 0.02, "{v:?}");
            // A sustained oscillation below the start, beating: no exponential, no.
            let beats = trace(duration, |t| {
                0.3 * libm::exp(-t) + 0.2 * libm::cos(2.2 * t) * (1.0 + 0.1 * libm::cos(0.7 * t))
            });
            let v = beats.verdict(window, false);
            assert!(!v.converges && v.level > 0.2 && v.level < 1.0, "{v:?}");
            // A noise floor below 2 % of the start has settled.
            let floor = trace(duration, |t| 0.3 * libm::exp(-t) + 1e-4 * libm::sin(37.0 * t));
            assert!(floor.converges(window, false));
            // The numerical floor: nothing left to fit.
            let v = trace(duration, |t| 0.3 * libm::exp(-2.0 * t)).verdict(window, false);
            assert!(v.converges && v.fit.is_none() && v.level < 1e-9, "{v:?}");
        }
        // Too short to judge, and non-finite errors, do not converge.
        assert!(!trace(15.0, |t| libm::exp(-t)).converges(10.0, false));
        assert!(!trace(60.0, |t| if t > 30.0 { f64::NAN } else { 0.1 }).converges(10.0, false));
    }

    #[test]
    fn sweeps_say_where_the_threshold_is_or_that_it_is_outside() {
        // Rates falling through zero at a = 2.25: extrapolated from the last two.
        let rate = |a: f64| 0.2 * (2.25 - a);
        let run = |a: f64| Some(trace(60.0, move |t| 0.3 * libm::exp(-rate(a) * t)));
        let (points, threshold) = sweep(&[2.0, 2.1, 2.2, 2.3], 10.0, false, run);
        assert_eq!(
            points.iter().map(|p| p.converges()).collect::<Vec<_>>(),
            [true; 3].iter().copied().chain([false]).collect::<Vec<_>>()
        );
        let Threshold::At { pole, below, crossing: Some(c) } = threshold else {
            panic!("{threshold:?}")
        };
        assert_eq!((pole, below), (2.3, 2.2));
        assert!((c - 2.25).abs() < 1e-3, "{c}");
        assert_eq!(sweep(&[2.3, 2.4], 10.0, false, run).1, Threshold::BelowRange { first: 2.3 });
        assert_eq!(sweep(&[2.0, 2.1], 10.0, false, run).1, Threshold::AboveRange { last: 2.1 });
        // A run that cannot be simulated does not converge.
        assert_eq!(sweep(&[1.0], 10.0, false, |_| None).1, Threshold::BelowRange { first: 1.0 });
    }
}
