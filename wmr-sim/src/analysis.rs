//! Table 4, executable: where a reference breaks the condition under which the robot's
//! type tracks it with no error, the manoeuvre that avoids the error, and a planner that
//! inserts those manoeuvres (hold position, reorient, continue). Behind `std`.

// Wheels are indexed across parallel fixed arrays (specs, angles, commands).
#![allow(clippy::needless_range_loop)]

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

/// The heading the robot has when it tracks the reference sample exactly, given its
/// heading a step before (restricted robots turn as their constraint dictates).
fn ideal_heading<K: Kinematics<Float = f64>>(
    kin: &K,
    s: &Sample,
    previous: f64,
    dt: f64,
    angles: &[f64],
) -> f64 {
    if kin.robot_type().full_maneuverability() {
        return s.theta;
    }
    if let Some(dir) = kin.rolling_direction() {
        if s.v_t > 1e-9 {
            // Forward or backward, whichever is nearer the previous heading.
            let h = s.chi - dir;
            let d = wrap(h - previous);
            return if d.abs() <= core::f64::consts::FRAC_PI_2 {
                previous + d
            } else {
                previous + wrap(d + core::f64::consts::PI)
            };
        }
        return previous;
    }
    let n = kin.wheel_count().min(MAX_WHEELS);
    let mut out = [WheelCommand::rest(WheelKind::Fixed, 0.0); MAX_WHEELS];
    match kin.inverse_into(
        &Posture::new(s.x, s.y, previous),
        &Velocity::linear(s.vx, s.vy),
        &angles[..n],
        &mut out[..n],
    ) {
        Ok(r) => previous + r.omega * dt,
        Err(_) => previous,
    }
}

/// Every time in [0, duration] where the reference breaks the robot's Table 4
/// condition, or where tracking it needs a steering angle outside a wheel's range,
/// starting from heading `theta0` for restricted robots.
pub fn analyse<K, R>(kin: &K, reference: &R, duration: f64, theta0: f64) -> Vec<Event>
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
    let mut theta = theta0;
    let mut out_of_range = [false; MAX_WHEELS];
    // Whether each orientable wheel runs on the flipped branch (beta +/- pi, phi_dot >= 0)
    // that its range forces: switching branch while moving is a half-turn of the wheel.
    let mut flipped: [Option<bool>; MAX_WHEELS] = [None; MAX_WHEELS];
    for k in 0..=steps {
        let t = k as f64 * ANALYSIS_STEP;
        let s = reference.sample(t);
        if k > 0 {
            let mut push = |what, jump: f64, m| events.push(Event { t, what, jump, manoeuvre: m });
            let dp = (s.x - prev.x).hypot(s.y - prev.y);
            // No stop removes a jump of the position: the planner must connect the ends.
            if dp > POSITION_JUMP {
                push(Break::Posture, dp, Manoeuvre::Connect);
            }
            let moving = s.v_t > 1e-9 && prev.v_t > 1e-9;
            let dchi = wrap(s.chi - prev.chi).abs();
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
        theta = ideal_heading(kin, &s, theta, ANALYSIS_STEP, &angles[..n]);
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
        if kin.inverse_into(&p, &v, &angles[..n], &mut out[..n]).is_ok() {
            for i in 0..n {
                if let WheelCommand::Orientable(c) = out[i] {
                    if c.reorient && !out_of_range[i] {
                        events.push(Event {
                            t,
                            what: Break::SteeringRange { wheel: i },
                            jump: 0.0,
                            manoeuvre: Manoeuvre::ReorientWheels,
                        });
                    }
                    out_of_range[i] = c.reorient;
                    if c.phi_dot != 0.0 {
                        let now = c.phi_dot > 0.0;
                        if flipped[i].is_some_and(|was| was != now) && !c.reorient {
                            events.push(Event {
                                t,
                                what: Break::SteeringRange { wheel: i },
                                jump: core::f64::consts::PI,
                                manoeuvre: Manoeuvre::ReorientWheels,
                            });
                        }
                        flipped[i] = Some(now);
                    }
                    angles[i] = c.beta;
                }
            }
        }
        prev = s;
    }
    events
}

/// A reference with planned stops: at each stop time the reference holds its position
/// for `hold` seconds, flagged so that the controller reorients (the robot or its
/// wheels) for the motion that follows; then it continues.
#[derive(Clone, Debug)]
pub struct Planned<R> {
    /// The original reference.
    pub reference: R,
    /// Reference times of the stops, increasing.
    pub stops: Vec<f64>,
    /// How long each stop lasts (s): long enough for the steering to settle.
    pub hold: f64,
}

impl<R: Reference<f64>> Planned<R> {
    /// Stops at every event (several events within 10 ms count as one).
    pub fn new(reference: R, events: &[Event], hold: f64) -> Self {
        let mut stops: Vec<f64> = Vec::new();
        for e in events {
            if stops.last().is_none_or(|&s| e.t - s > 0.01) {
                stops.push(e.t);
            }
        }
        Planned { reference, stops, hold }
    }
}

impl<R: Reference<f64>> Reference<f64> for Planned<R> {
    fn sample(&self, t: f64) -> Sample {
        let mut shift = 0.0;
        for &stop in &self.stops {
            let start = stop + shift;
            if t < start {
                break;
            }
            if t < start + self.hold {
                // Hold the point reached at the stop; aim at the motion just after it.
                let here = self.reference.sample(stop);
                let next = self.reference.sample(stop + ANALYSIS_STEP);
                return Sample {
                    x: here.x,
                    y: here.y,
                    theta: here.theta,
                    vx: next.vx,
                    vy: next.vy,
                    omega: next.omega,
                    chi: next.chi,
                    v_t: 0.0,
                    w_t: 0.0,
                    kappa: next.kappa,
                    hold: true,
                };
            }
            shift += self.hold;
        }
        self.reference.sample(t - shift)
    }
    fn duration(&self) -> f64 {
        self.reference.duration() + self.hold * self.stops.len() as f64
    }
}
