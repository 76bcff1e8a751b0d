//! Table 4, executable: where a reference breaks the condition under which the robot's
//! type tracks it with no error, the manoeuvre that avoids the error, and a planner that
//! makes those manoeuvres: it connects position jumps and the robot's start to the
//! reference along the path eq. (6) drives ([`Connected`]), and stops where the connected
//! reference still breaks the condition (hold position, reorient the wheels or turn the
//! robot, continue: [`Planned`]); [`plan`] does both. Behind `std`.

// Wheels are indexed across parallel fixed arrays (specs, angles, commands).
#![allow(clippy::needless_range_loop)]

use core::f64::consts::FRAC_PI_2;
use wmr_runtime::reference::wrap;
use wmr_runtime::{
    AxleCase, Kinematics, MAX_WHEELS, Posture, Reference, Sample, Velocity, WheelCommand, WheelKind,
};

/// What breaks at an event.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Break {
    /// The position reference jumps (C0 fails).
    Posture,
    /// theta_ref jumps (full maneuverability: C0 fails).
    Heading,
    /// The tangent angle chi jumps.
    TangentAngle,
    /// The curvature kappa jumps.
    Curvature,
    /// The reference's derivative jumps (C1 fails).
    Derivative,
    /// Following the reference needs a steering angle outside wheel `wheel`'s range.
    SteeringRange {
        /// The wheel (file order).
        wheel: usize,
    },
    /// The robot does not start on the reference: `jump` is its distance (m) from
    /// p_ref(0), `heading` its heading's offset from theta_ref(0) (rad; full
    /// maneuverability, else 0).
    Start {
        /// theta_ref(0) - theta (rad).
        heading: f64,
    },
    /// Wheel `wheel` must turn by `jump` (rad) before the first motion: it starts at an
    /// angle other than the one that motion needs (a start from rest is a jump of the
    /// derivative).
    StartAngle {
        /// The wheel (file order).
        wheel: usize,
    },
}

pub use wmr_runtime::plan::Manoeuvre;

/// One place where the reference breaks the robot's condition.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event {
    /// Reference time (s).
    pub t: f64,
    /// What breaks.
    pub what: Break,
    /// Size of the jump (m, rad, 1/m or m/s).
    pub jump: f64,
    /// What to do.
    pub manoeuvre: Manoeuvre,
}

/// Jumps smaller than these between two samples 1 ms apart are continuous motion.
const POSITION_JUMP: f64 = 0.01;
const ANGLE_JUMP: f64 = 0.05;
const CURVATURE_JUMP: f64 = 0.01;
const VELOCITY_JUMP: f64 = 0.02;
/// Sampling step of the analysis (s).
pub const ANALYSIS_STEP: f64 = 1e-3;
/// How far after a stop its hold looks for the motion to orient for (s).
const LOOK_AHEAD: f64 = 50.0 * ANALYSIS_STEP;

/// The heading the robot has when it tracks the reference sample exactly, given its
/// heading a step before: theta_ref with full maneuverability, along the motion (forward
/// or backward, whichever is nearer) with the origin on the fixed axle; off the axle
/// the heading turns at the omega of (12), which the caller integrates.
fn heading_now<K: Kinematics<Float = f64>>(kin: &K, s: &Sample, previous: f64) -> f64 {
    if kin.robot_type().full_maneuverability() {
        return s.theta;
    }
    match kin.rolling_direction() {
        Some(dir) if s.v_t > 1e-9 => {
            let d = wrap(s.chi - dir - previous);
            if d.abs() <= core::f64::consts::FRAC_PI_2 {
                previous + d
            } else {
                previous + wrap(d + core::f64::consts::PI)
            }
        }
        _ => previous,
    }
}

/// Every time in [0, duration] where the reference breaks the robot's Table 4
/// condition, or where tracking it needs a steering angle outside a wheel's range, for a
/// robot starting on it at rest (heading `theta0` for restricted robots, theta_ref(0)
/// otherwise) with its wheels at their initial angles.
pub fn analyse<K, R>(kin: &K, reference: &R, duration: f64, theta0: f64) -> Vec<Event>
where
    K: Kinematics<Float = f64>,
    R: Reference<f64> + ?Sized,
{
    let s = reference.sample(0.0);
    let full = kin.robot_type().full_maneuverability();
    analyse_from(
        kin,
        reference,
        duration,
        Posture::new(s.x, s.y, if full { s.theta } else { theta0 }),
    )
}

/// [`analyse`] for a robot at rest at `start`: a start off the reference is a
/// [`Break::Start`] (connect it: [`Connected`], and analyse the connected reference for
/// the start's manoeuvres); on it, a wheel whose initial angle is not the one the first
/// motion needs is a [`Break::StartAngle`], and an on-axle robot whose heading is not
/// along the first motion a [`Break::TangentAngle`] at t = 0 (its heading against chi).
pub fn analyse_from<K, R>(kin: &K, reference: &R, duration: f64, start: Posture) -> Vec<Event>
where
    K: Kinematics<Float = f64>,
    R: Reference<f64> + ?Sized,
{
    // Table 4's row for this robot, as the plan decided it.
    let tracking = kin.tracking();
    let (chi_c0, kappa_c0, c1, theta_c0) =
        (tracking.chi_c0(), tracking.kappa_c0(), tracking.derivative_c1(), tracking.theta_c0());
    let manoeuvre = tracking.manoeuvre;
    let n = kin.wheel_count().min(MAX_WHEELS);
    let mut angles = [0.0; MAX_WHEELS];
    for i in 0..n {
        angles[i] = kin.wheel(i).initial_angle;
    }
    let mut out = [WheelCommand::rest(WheelKind::Fixed, 0.0); MAX_WHEELS];
    let mut events = Vec::new();
    let steps = (duration / ANALYSIS_STEP).ceil() as usize;
    let mut prev = reference.sample(0.0);
    let full = kin.robot_type().full_maneuverability();
    let offset = (prev.x - start.x).hypot(prev.y - start.y);
    let heading = if full { wrap(prev.theta - start.theta) } else { 0.0 };
    // Off the reference, the first motion is the connection's, not the reference's:
    // the start's own checks belong to the connected reference.
    let on = !(offset > POSITION_JUMP || heading.abs() > ANGLE_JUMP);
    if !on {
        events.push(Event {
            t: 0.0,
            what: Break::Start { heading },
            jump: offset,
            manoeuvre: Manoeuvre::Connect,
        });
    }
    let mut theta = start.theta;
    if on && kin.axle() == AxleCase::OnAxle && prev.v_t > 1e-9 {
        // The origin moves only along the heading: starting across it is a jump of chi.
        let turn = wrap(heading_now(kin, &prev, theta) - theta);
        if turn.abs() > ANGLE_JUMP {
            events.push(Event { t: 0.0, what: Break::TangentAngle, jump: turn.abs(), manoeuvre });
        }
    }
    let mut out_of_range = [false; MAX_WHEELS];
    for k in 0..=steps {
        let t = k as f64 * ANALYSIS_STEP;
        let s = reference.sample(t);
        let moving = k > 0 && s.v_t > 1e-9 && prev.v_t > 1e-9;
        let dchi = wrap(s.chi - prev.chi).abs();
        let turned = dchi > ANGLE_JUMP;
        if k > 0 {
            let mut push = |what, jump: f64, m| events.push(Event { t, what, jump, manoeuvre: m });
            let dp = (s.x - prev.x).hypot(s.y - prev.y);
            // No stop removes a jump of the position: the planner must connect the ends.
            if dp > POSITION_JUMP {
                push(Break::Posture, dp, Manoeuvre::Connect);
            }
            if chi_c0 && moving && dchi > ANGLE_JUMP {
                push(Break::TangentAngle, dchi, manoeuvre);
            }
            let dk = (s.kappa - prev.kappa).abs();
            if kappa_c0 && moving {
                // A jump of chi is an infinite curvature: the paper's double
                // reorientation of the orientable wheel.
                if dchi > ANGLE_JUMP {
                    push(Break::TangentAngle, dchi, manoeuvre);
                } else if dk > CURVATURE_JUMP {
                    push(Break::Curvature, dk, manoeuvre);
                }
            }
            let dv = (s.vx - prev.vx).hypot(s.vy - prev.vy).max((s.omega - prev.omega).abs());
            if c1 && dv > VELOCITY_JUMP {
                push(Break::Derivative, dv, manoeuvre);
            }
            // A jump of theta_ref: the robot stops and turns to it.
            let dth = wrap(s.theta - prev.theta).abs();
            if theta_c0 && dth > ANGLE_JUMP {
                push(Break::Heading, dth, Manoeuvre::ReorientRobot);
            }
        }
        theta = heading_now(kin, &s, theta);
        let p = Posture::new(s.x, s.y, theta);
        let v = if kin.robot_type().full_maneuverability() || kin.axle() == AxleCase::OnAxle {
            Velocity::new(
                s.vx,
                s.vy,
                if kin.robot_type().full_maneuverability() { s.omega } else { s.w_t },
            )
        } else {
            Velocity::linear(s.vx, s.vy)
        };
        if let Ok(rates) = kin.inverse_into(&p, &v, &angles[..n], &mut out[..n]) {
            if kin.axle() == AxleCase::OffAxle {
                // The heading at the next sample, turned by omega (12) over the step.
                theta += rates.omega * ANALYSIS_STEP;
            }
            for i in 0..n {
                if let WheelCommand::Orientable(c) = out[i] {
                    let turn = (c.beta - angles[i]).abs();
                    if on && k == 0 && s.v_t > 1e-9 && !c.reorient && turn > ANGLE_JUMP {
                        events.push(Event {
                            t,
                            what: Break::StartAngle { wheel: i },
                            jump: turn,
                            manoeuvre: Manoeuvre::ReorientWheels,
                        });
                    }
                    if c.reorient && !out_of_range[i] {
                        events.push(Event {
                            t,
                            what: Break::SteeringRange { wheel: i },
                            jump: 0.0,
                            manoeuvre: Manoeuvre::ReorientWheels,
                        });
                    }
                    out_of_range[i] = c.reorient;
                    // A jump of the angle while the motion's direction does not jump:
                    // the range left only the other branch, a half-turn of the wheel
                    // (unless the wheel sat on both branches at once, at the ends of a
                    // half-turn range, where the start's choice was arbitrary).
                    let swing = (c.beta - angles[i]).abs();
                    let range = kin.wheel(i).steering_range;
                    let either = range.is_some_and(|(lo, hi)| {
                        let alt =
                            angles[i] - core::f64::consts::PI.copysign(angles[i] - (lo + hi) / 2.0);
                        alt >= lo - 1e-9 && alt <= hi + 1e-9
                    });
                    if moving && !c.reorient && swing > FRAC_PI_2 && !turned && !either {
                        events.push(Event {
                            t,
                            what: Break::SteeringRange { wheel: i },
                            jump: swing,
                            manoeuvre: Manoeuvre::ReorientWheels,
                        });
                    }
                    angles[i] = c.beta;
                }
            }
        }
        prev = s;
    }
    events
}

/// A reference whose position jumps, and the robot's offset from it at the start, are
/// connected by the path along which the kinematic loop removes them: eq. (6) makes an
/// error d at t_j decay as d exp(-a (t - t_j)), so the connected reference is
/// p_ref(t) - sum_j d_j exp(-A (t - t_j)) for t >= t_j, per coordinate. It is
/// continuous, meets the reference, and starts where the robot is; where it still
/// breaks the robot's condition (a jump of chi or of the derivative at t_j, a wheel's
/// half-turn where the approach reverses), [`analyse_from`] finds it like any other
/// break. With ideal low-level loops an off-axle or full-maneuverability robot drives
/// exactly this path from a start off the reference.
#[derive(Clone, Debug)]
pub struct Connected<R> {
    /// The original reference.
    pub reference: R,
    /// Each connection: its time and the jump it removes (x, y, theta), the reference
    /// after less before (theta for full maneuverability only).
    pub blends: Vec<(f64, [f64; 3])>,
    /// The poles (1/s) the connections decay at.
    pub poles: [f64; 3],
    /// Whether theta is referenced (full maneuverability) and connected too.
    pub full: bool,
}

impl<R: Reference<f64>> Connected<R> {
    /// Connects a robot at `start` to `reference` and every [`Break::Posture`] of
    /// `events` (a jump's vector is read from the reference). `full`: theta is
    /// referenced too.
    pub fn new(
        reference: R,
        start: Posture,
        events: &[Event],
        poles: [f64; 3],
        full: bool,
    ) -> Self {
        let s0 = reference.sample(0.0);
        let heading = |d: f64| if full { wrap(d) } else { 0.0 };
        let mut blends =
            vec![(0.0, [s0.x - start.x, s0.y - start.y, heading(s0.theta - start.theta)])];
        for e in events.iter().filter(|e| e.what == Break::Posture) {
            let (after, before) = (reference.sample(e.t), reference.sample(e.t - ANALYSIS_STEP));
            // The jump less the step's own motion.
            let h = ANALYSIS_STEP;
            let d = [
                after.x - before.x - before.vx * h,
                after.y - before.y - before.vy * h,
                heading(after.theta - before.theta - before.omega * h),
            ];
            blends.push((e.t, d));
        }
        Connected { reference, blends, poles, full }
    }

    /// The connections' position, velocity and acceleration at `t`, per coordinate.
    fn blend(&self, t: f64) -> [[f64; 3]; 3] {
        let mut out = [[0.0; 3]; 3];
        for &(at, d) in &self.blends {
            if t < at {
                continue;
            }
            for k in 0..3 {
                let a = self.poles[k];
                let f = d[k] * libm::exp(-a * (t - at));
                out[0][k] -= f;
                out[1][k] += a * f;
                out[2][k] -= a * a * f;
            }
        }
        out
    }
}

impl<R: Reference<f64>> Reference<f64> for Connected<R> {
    fn sample(&self, t: f64) -> Sample {
        let base = self.reference.sample(t);
        let [p, v, acc] = self.blend(t);
        if p.iter().chain(&v).all(|x| *x == 0.0) {
            return base;
        }
        // The reference's own acceleration, from its velocity about t.
        let h = 1e-5;
        let (ahead, behind) =
            (self.reference.sample(t + h), self.reference.sample((t - h).max(0.0)));
        let span = t + h - (t - h).max(0.0);
        let ax = (ahead.vx - behind.vx) / span + acc[0];
        let ay = (ahead.vy - behind.vy) / span + acc[1];
        let mut s = base;
        s.x += p[0];
        s.y += p[1];
        s.vx += v[0];
        s.vy += v[1];
        s.v_t = s.vx.hypot(s.vy);
        if s.v_t > 1e-12 {
            // Unwrapped about the reference's own chi.
            s.chi = base.chi + wrap(s.vy.atan2(s.vx) - base.chi);
            s.w_t = (ay * s.vx - s.vy * ax) / (s.v_t * s.v_t); // eq. (23)
            s.kappa = s.w_t / s.v_t; // eq. (25)
        } else {
            (s.w_t, s.kappa) = (0.0, 0.0);
        }
        if self.full {
            s.theta += p[2];
            s.omega += v[2];
        } else {
            // Restricted robots: theta_ref is the tangent, here the connected path's.
            (s.theta, s.omega) = (s.chi, s.w_t);
        }
        s
    }
    fn duration(&self) -> f64 {
        self.reference.duration()
    }
}

/// A reference with planned stops: at each stop time the reference holds its position
/// for `hold` seconds, flagged so that the controller reorients (the robot or its
/// wheels) for the motion that follows; then it continues. Where theta_ref jumps (full
/// maneuverability), the stop turns the robot on the spot: a hold to orient the wheels
/// for the rotation, the turn (theta_ref from before to after at a constant rate over
/// `hold`), and a hold to orient them for the motion that follows.
#[derive(Clone, Debug)]
pub struct Planned<R> {
    /// The original reference.
    pub reference: R,
    /// Reference times of the stops, increasing.
    pub stops: Vec<f64>,
    /// The turn (rad) of theta_ref each stop makes, 0 where it does not turn.
    pub turns: Vec<f64>,
    /// How long each hold, and each turn, lasts (s): long enough for the steering to
    /// settle.
    pub hold: f64,
}

impl<R: Reference<f64>> Planned<R> {
    /// Stops at every event (several events within 10 ms count as one), turning where
    /// theta_ref jumps; a position jump cannot be stopped at: connect it first
    /// ([`Connected`], [`plan`]), and it is left out here.
    pub fn new(reference: R, events: &[Event], hold: f64) -> Self {
        let mut stops: Vec<f64> = Vec::new();
        let mut turns: Vec<f64> = Vec::new();
        for e in events.iter().filter(|e| e.manoeuvre != Manoeuvre::Connect) {
            if stops.last().is_none_or(|&s| e.t - s > 0.01) {
                stops.push(e.t);
                turns.push(0.0);
            }
            if e.what == Break::Heading {
                let (after, before) =
                    (reference.sample(e.t), reference.sample(e.t - ANALYSIS_STEP));
                if let Some(turn) = turns.last_mut() {
                    *turn = wrap(after.theta - before.theta);
                }
            }
        }
        Planned { reference, stops, turns, hold }
    }

    /// How long stop `i` lasts (s).
    fn length(&self, i: usize) -> f64 {
        if self.turns[i] != 0.0 { 3.0 * self.hold } else { self.hold }
    }
}

impl<R: Reference<f64>> Reference<f64> for Planned<R> {
    fn sample(&self, t: f64) -> Sample {
        let mut shift = 0.0;
        for (i, &stop) in self.stops.iter().enumerate() {
            let start = stop + shift;
            if t < start {
                break;
            }
            let length = self.length(i);
            if t < start + length {
                // Hold the point reached at the stop; aim at the motion just after it
                // (a few analysis steps on: where the motion reverses, the direction
                // at the stop itself is the singular one between the two branches).
                let here = self.reference.sample(stop);
                let next = self.reference.sample(stop + LOOK_AHEAD);
                let turn = self.turns[i];
                let held = |theta: f64, vx: f64, vy: f64, omega: f64, hold: bool| Sample {
                    x: here.x,
                    y: here.y,
                    theta,
                    vx,
                    vy,
                    omega,
                    chi: next.chi,
                    v_t: 0.0,
                    w_t: 0.0,
                    kappa: next.kappa,
                    hold,
                };
                let into = t - start;
                let before = next.theta - turn;
                let rate = turn / self.hold;
                return if turn == 0.0 || into >= 2.0 * self.hold {
                    held(next.theta, next.vx, next.vy, next.omega, true)
                } else if into < self.hold {
                    // Orient the wheels for the rotation.
                    held(before, 0.0, 0.0, rate, true)
                } else {
                    held(before + rate * (into - self.hold), 0.0, 0.0, rate, false)
                };
            }
            shift += length;
        }
        self.reference.sample(t - shift)
    }
    fn duration(&self) -> f64 {
        self.reference.duration() + (0..self.stops.len()).map(|i| self.length(i)).sum::<f64>()
    }
}

/// Table 4's manoeuvres planned for a robot at rest at `start` (poles `poles`, 1/s; one
/// per coordinate): the start and every position jump connected ([`Connected`]), then
/// a stop ([`Planned`], holds of `hold` s) wherever the connected reference, analysed
/// from `start` over `duration`, still breaks the robot's condition. Returns the planned
/// reference and the events it stops at.
pub fn plan<K, R>(
    kin: &K,
    reference: R,
    duration: f64,
    start: Posture,
    poles: [f64; 3],
    hold: f64,
) -> (Planned<Connected<R>>, Vec<Event>)
where
    K: Kinematics<Float = f64>,
    R: Reference<f64>,
{
    let full = kin.robot_type().full_maneuverability();
    let jumps = analyse_from(kin, &reference, duration, start);
    let connected = Connected::new(reference, start, &jumps, poles, full);
    let events = analyse_from(kin, &connected, duration, start);
    (Planned::new(connected, &events, hold), events)
}
