//! The generic run-time kinematics over a model: inverse kinematics of every wheel
//! (paper eqs. 7-20, equations.md section 3) and forward kinematics by least squares
//! over the stacked no-slip rows. This is what the CLI runs, and the reference the
//! generated controllers are tested against.

use crate::Model;
use crate::classify::rank_and_null;
use crate::constraints::{Row, dot, rolling, sliding};
use crate::description::{KindParams, Wheel};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;
use std::fmt;
use wmr_runtime::{AxleCase, Posture, STANDSTILL_SPEED, Velocity, WheelKind};

/// A completed robot velocity in G.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Rates {
    /// m/s along G's X.
    pub vx: f64,
    /// m/s along G's Y.
    pub vy: f64,
    /// rad/s.
    pub omega: f64,
}

/// The motions of one wheel that realize the robot velocity.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WheelSolution {
    /// The wheel's name.
    pub name: String,
    /// Its kind.
    pub kind: WheelKind,
    /// Rotation rate (rad/s), every kind.
    pub phi_dot: f64,
    /// Steering angle (rad): orientable wheels (command), castors (the sensed angle used).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub beta: Option<f64>,
    /// Steering rate (rad/s), castors.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub beta_dot: Option<f64>,
    /// Roller rotation rate (rad/s), Swedish wheels.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub roller_phi_dot: Option<f64>,
    /// The angle this motion needs is outside the steering range: the robot must stop
    /// and this wheel reorient (paper section V.B, Table 4).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub reorient: bool,
}

/// The inverse kinematics of the whole robot.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Solution {
    /// The robot velocity, with omega completed where the robot fixes it.
    pub velocity: Rates,
    /// Every wheel, in file order.
    pub wheels: Vec<WheelSolution>,
}

/// Why an inverse kinematics request cannot be answered.
#[derive(Clone, Debug, PartialEq)]
pub enum IkError {
    /// An input is NaN or infinite.
    NonFinite(&'static str),
    /// The number of sensed angles is not the number of wheels.
    AngleCount {
        /// Wheels in the model.
        expected: usize,
        /// Angles given.
        found: usize,
    },
    /// Omega must be given (full maneuverability, or origin on the fixed axle).
    MissingOmega(&'static str),
    /// The given omega breaks the fixed wheels' sliding constraint (eq. 12).
    OmegaContradicts {
        /// The wheel whose constraint fixes omega.
        wheel: String,
        /// Omega given.
        given: f64,
        /// Omega the constraint requires.
        required: f64,
    },
    /// Origin on the fixed axle and a velocity along that axle (violates eq. 11).
    LateralVelocity {
        /// The wheel whose axle it is.
        wheel: String,
        /// The velocity component along the axle (m/s).
        lateral: f64,
    },
}

impl fmt::Display for IkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IkError::NonFinite(what) => write!(f, "{what} is not a finite number"),
            IkError::AngleCount { expected, found } => {
                write!(f, "{found} sensed angles given for {expected} wheels")
            }
            IkError::MissingOmega(why) => f.write_str(why),
            IkError::OmegaContradicts {
                wheel,
                given,
                required,
            } => write!(
                f,
                "omega = {given:.6} rad/s contradicts the sliding constraint of fixed wheel \"{wheel}\" (eq. 12), which requires omega = {required:.6} rad/s for this linear velocity; omit omega to have it completed"
            ),
            IkError::LateralVelocity { wheel, lateral } => write!(
                f,
                "the origin of R is on the axle of fixed wheel \"{wheel}\", so it cannot move along that axle (eq. 11), but the velocity has {lateral:.6} m/s along it; give a velocity along the rolling direction"
            ),
        }
    }
}

impl std::error::Error for IkError {}

/// What is sensed of one wheel, for the forward kinematics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelReading {
    /// Measured rotation rate, where the wheel has an encoder (driven wheels do).
    pub phi_dot: Option<f64>,
    /// Sensed steering angle (orientable, castor); ignored for fixed and Swedish wheels.
    pub beta: f64,
    /// Measured steering rate of a castor, where sensed.
    pub beta_dot: Option<f64>,
}

/// The forward kinematics' answer.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Odometry {
    /// Robot velocity in G.
    pub velocity: Rates,
    /// Norm of the no-slip residual of the least-squares fit (m/s): zero when the
    /// readings agree, growing with slip or sensor error.
    pub residual: f64,
}

/// Why the forward kinematics cannot answer.
#[derive(Clone, Debug, PartialEq)]
pub enum FkError {
    /// A reading or the heading is NaN or infinite.
    NonFinite(&'static str),
    /// The number of readings is not the number of wheels.
    ReadingCount {
        /// Wheels in the model.
        expected: usize,
        /// Readings given.
        found: usize,
    },
    /// The readings do not determine the velocity (too few, or a singular steering).
    Singular {
        /// Rank of the stacked rows (3 is needed).
        rank: usize,
    },
}

impl fmt::Display for FkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FkError::NonFinite(what) => write!(f, "{what} is not a finite number"),
            FkError::ReadingCount { expected, found } => {
                write!(f, "{found} wheel readings given for {expected} wheels")
            }
            FkError::Singular { rank } => write!(
                f,
                "the readings determine only {rank} of the 3 velocity components at this steering configuration"
            ),
        }
    }
}

impl std::error::Error for FkError {}

/// Orientable-wheel inverse kinematics (eqs. 7-10, 43): the steering angle and rotation
/// rate for contact-point velocity (-A, B), choosing the reachable branch.
/// Returns (beta, phi_dot, reorient).
pub fn orientable_ik(
    a: f64,
    b: f64,
    radius: f64,
    range: Option<(f64, f64)>,
    previous: f64,
) -> (f64, f64, bool) {
    let n = a.hypot(b);
    if n <= STANDSTILL_SPEED {
        // At standstill the angle is undefined: hold it, do not spin.
        return (previous, 0.0, false);
    }
    let beta = a.atan2(b); // eq. (8), four quadrants
    let phi_dot = -n / radius; // eq. (10), always <= 0
    let Some((lo, hi)) = range else {
        return (beta, phi_dot, false);
    };
    // beta + k pi with phi_dot flipped for odd k all satisfy the no-slip rows (eq. 43
    // is k in {-1, 0, 1} for the range (-pi/2, pi/2)). Take the reachable one nearest the
    // previous angle; if none is reachable, the nearest to the range, flagged.
    let pi = std::f64::consts::PI;
    let k_of = |x: f64| x.clamp(-1.0e6, 1.0e6);
    let near = k_of(((previous - beta) / pi).round());
    let first_in = k_of(((lo - beta) / pi).ceil());
    let last_in = k_of(((hi - beta) / pi).floor());
    let candidates = [near - 1.0, near, near + 1.0, first_in, last_in];
    let angle = |k: f64| beta + k * pi;
    let sign = |k: f64| {
        if (k as i64).rem_euclid(2) == 0 {
            1.0
        } else {
            -1.0
        }
    };
    let inside = |x: f64| x >= lo - 1.0e-12 && x <= hi + 1.0e-12;
    let reachable = candidates
        .iter()
        .copied()
        .filter(|&k| inside(angle(k)))
        .min_by(|&p, &q| {
            (angle(p) - previous)
                .abs()
                .total_cmp(&(angle(q) - previous).abs())
        });
    match reachable {
        Some(k) => (angle(k), sign(k) * phi_dot, false),
        None => {
            let outside = |x: f64| (lo - x).max(x - hi);
            let k = candidates
                .iter()
                .copied()
                .min_by(|&p, &q| outside(angle(p)).total_cmp(&outside(angle(q))))
                .unwrap_or(0.0);
            (angle(k), sign(k) * phi_dot, true)
        }
    }
}

impl Model {
    /// Initial steering angles of every wheel, as the description gives them (the
    /// constant axle angle for fixed and Swedish wheels).
    pub fn initial_angles(&self) -> Vec<f64> {
        self.description.wheels.iter().map(|w| w.beta).collect()
    }

    /// Completes the robot velocity as the robot's type requires (equations.md section 5):
    /// full maneuverability takes (vx, vy, omega) as given; off the fixed axle omega
    /// follows from eq. (12); on it, omega must be given and the velocity must be along
    /// the rolling direction (eq. 11). Returns the body velocity (u, v, w) and G's rates.
    pub fn complete(
        &self,
        posture: &Posture,
        velocity: &Velocity,
    ) -> Result<([f64; 3], Rates), IkError> {
        let finite = |v: f64, what| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(IkError::NonFinite(what))
            }
        };
        finite(posture.x, "posture x")?;
        finite(posture.y, "posture y")?;
        finite(posture.theta, "posture theta")?;
        finite(velocity.vx, "velocity vx")?;
        finite(velocity.vy, "velocity vy")?;
        if let Some(w) = velocity.omega {
            finite(w, "velocity omega")?;
        }
        let (u, v) = velocity.in_robot_frame(posture.theta);
        let class = &self.class;
        let number = class.robot_type.number();
        let omega = match (class.axle, class.constraint_wheel) {
            (AxleCase::OffAxle, Some(c)) => {
                let w = &self.description.wheels[c];
                let row = sliding(w.x, w.y, w.beta);
                let required = -(row[0] * u + row[1] * v) / row[2]; // eq. (12)
                if let Some(given) = velocity.omega {
                    let tol = 1.0e-9
                        * (required.abs().max(given.abs()) + (u.abs() + v.abs()) / class.scale);
                    if (given - required).abs() > tol {
                        return Err(IkError::OmegaContradicts {
                            wheel: w.name.clone(),
                            given,
                            required,
                        });
                    }
                }
                required
            }
            (AxleCase::OnAxle, Some(c)) => {
                let w = &self.description.wheels[c];
                let row = sliding(w.x, w.y, w.beta);
                let lateral = row[0] * u + row[1] * v; // eq. (11)
                if lateral.abs() > 1.0e-9 * (u.abs() + v.abs()) {
                    return Err(IkError::LateralVelocity {
                        wheel: w.name.clone(),
                        lateral,
                    });
                }
                velocity.omega.ok_or(IkError::MissingOmega(
                    "the origin of R is on the fixed wheels' axle, so the linear velocity does not fix omega: give omega (eqs. 28, 33: omega = turning rate of the path)",
                ))?
            }
            _ => velocity.omega.ok_or(IkError::MissingOmega(match number {
                1 => "a type 1 robot has full maneuverability: give omega as well as vx, vy",
                3 => "a type 3 robot has full maneuverability: give omega as well as vx, vy",
                _ => "a type 5 robot has full maneuverability: give omega as well as vx, vy",
            }))?,
        };
        let rates = Rates {
            vx: velocity.vx,
            vy: velocity.vy,
            omega,
        };
        Ok(([u, v, omega], rates))
    }

    /// Inverse kinematics: the motions of every wheel for a robot velocity at a posture.
    /// `angles` holds, per wheel, the previous steering angle (orientable) or the sensed
    /// one (castor); entries of fixed and Swedish wheels are ignored.
    pub fn inverse(
        &self,
        posture: &Posture,
        velocity: &Velocity,
        angles: &[f64],
    ) -> Result<Solution, IkError> {
        let wheels = &self.description.wheels;
        if angles.len() != wheels.len() {
            return Err(IkError::AngleCount {
                expected: wheels.len(),
                found: angles.len(),
            });
        }
        if angles.iter().any(|a| !a.is_finite()) {
            return Err(IkError::NonFinite("a sensed steering angle"));
        }
        let (eta, rates) = self.complete(posture, velocity)?;
        let wheels: Vec<WheelSolution> = wheels
            .iter()
            .zip(angles)
            .map(|(w, &prev)| wheel_ik(w, eta, prev))
            .collect();
        let finite = |o: Option<f64>| o.is_none_or(f64::is_finite);
        if wheels.iter().any(|w| {
            !w.phi_dot.is_finite()
                || !finite(w.beta)
                || !finite(w.beta_dot)
                || !finite(w.roller_phi_dot)
        }) {
            return Err(IkError::NonFinite(
                "a wheel motion (the velocity is too large for this geometry)",
            ));
        }
        Ok(Solution {
            velocity: rates,
            wheels,
        })
    }

    /// The readings a robot's sensors would give for a solution: the rotation rate of
    /// every driven wheel, every steering angle, the steering rate of steered castors.
    pub fn readings(&self, solution: &Solution) -> Vec<WheelReading> {
        self.description
            .wheels
            .iter()
            .zip(&solution.wheels)
            .map(|(w, s)| WheelReading {
                phi_dot: w.driven.then_some(s.phi_dot),
                beta: s.beta.unwrap_or(w.beta),
                beta_dot: if w.steering_actuated() {
                    s.beta_dot
                } else {
                    None
                },
            })
            .collect()
    }

    /// Forward kinematics (odometry): the robot velocity from wheel readings at heading
    /// `theta`, by least squares over every no-slip row whose wheel motions are known.
    pub fn forward(&self, theta: f64, readings: &[WheelReading]) -> Result<Odometry, FkError> {
        let wheels = &self.description.wheels;
        if readings.len() != wheels.len() {
            return Err(FkError::ReadingCount {
                expected: wheels.len(),
                found: readings.len(),
            });
        }
        if !theta.is_finite() {
            return Err(FkError::NonFinite("heading theta"));
        }
        let finite = |o: Option<f64>| o.is_none_or(f64::is_finite);
        if readings
            .iter()
            .any(|r| !r.beta.is_finite() || !finite(r.phi_dot) || !finite(r.beta_dot))
        {
            return Err(FkError::NonFinite("a wheel reading"));
        }
        let mut rows: Vec<Row> = Vec::new();
        let mut rhs: Vec<f64> = Vec::new();
        for (w, r) in wheels.iter().zip(readings) {
            known_rows(w, r, &mut rows, &mut rhs);
        }
        let scale = self.class.scale;
        let (rank, _) = rank_and_null(&rows, scale).ok_or(FkError::NonFinite("a wheel reading"))?;
        if rank < 3 {
            return Err(FkError::Singular { rank });
        }
        // Solve for (u, v, w * scale) so that the columns are commensurate.
        let m = DMatrix::<f64>::from_fn(rows.len(), 3, |i, j| {
            if j == 2 {
                rows[i][2] / scale
            } else {
                rows[i][j]
            }
        });
        let b = DVector::from_vec(rhs);
        // Householder QR: least squares without squaring the conditioning.
        let qr = m.clone().qr();
        let qtb = qr.q().transpose() * &b;
        let sol = qr
            .r()
            .solve_upper_triangular(&qtb)
            .ok_or(FkError::Singular { rank })?;
        let eta = [sol[0], sol[1], sol[2] / scale];
        let residual = (&m * &sol - &b).norm();
        let (s, c) = theta.sin_cos();
        let velocity = Rates {
            vx: eta[0] * c - eta[1] * s,
            vy: eta[0] * s + eta[1] * c,
            omega: eta[2],
        };
        Ok(Odometry { velocity, residual })
    }
}

/// One wheel's inverse kinematics for body velocity eta = (u, v, w).
fn wheel_ik(w: &Wheel, eta: [f64; 3], previous: f64) -> WheelSolution {
    let [u, v, om] = eta;
    let (x, y, r) = (w.x, w.y, w.radius);
    let mut out = WheelSolution {
        name: w.name.clone(),
        kind: w.kind(),
        phi_dot: 0.0,
        beta: None,
        beta_dot: None,
        roller_phi_dot: None,
        reorient: false,
    };
    match w.params {
        KindParams::Fixed => {
            out.phi_dot = -dot(rolling(x, y, w.beta), eta) / r; // eq. (10), beta constant
        }
        KindParams::Orientable { steering_range } => {
            let (a, b) = (-u + om * y, v + om * x); // eq. (7)
            let (beta, phi_dot, reorient) = orientable_ik(a, b, r, steering_range, previous);
            out.beta = Some(beta);
            out.phi_dot = phi_dot;
            out.reorient = reorient;
        }
        KindParams::Castor {
            offset: d, delta, ..
        } => {
            let row = sliding(x, y, previous + delta);
            let dc = d * delta.cos();
            out.beta = Some(previous);
            out.beta_dot = Some((row[0] * u + row[1] * v + (row[2] - dc) * om) / dc); // eq. (17)
            out.phi_dot = -dot(rolling(x, y, previous), eta) / (r * delta.cos()); // eq. (18)
        }
        KindParams::Swedish {
            gamma,
            roller_radius,
        } => {
            let sg = gamma.sin();
            out.phi_dot = -dot(sliding(x, y, w.beta + gamma), eta) / (r * sg); // eq. (19)
            out.roller_phi_dot = Some(dot(sliding(x, y, w.beta), eta) / (roller_radius * sg)); // eq. (20)
        }
    }
    out
}

/// The no-slip rows of one wheel that involve only known motions, as `row . eta = rhs`.
/// Unknown motions are eliminated: a castor with only phi_dot known gives (18), a
/// Swedish wheel's unknown roller leaves its first row (19).
fn known_rows(w: &Wheel, r: &WheelReading, rows: &mut Vec<Row>, rhs: &mut Vec<f64>) {
    let (x, y, rad) = (w.x, w.y, w.radius);
    let mut push = |row: Row, b: f64| {
        rows.push(row);
        rhs.push(b);
    };
    match w.params {
        KindParams::Fixed | KindParams::Orientable { .. } => {
            let beta = if w.kind() == WheelKind::Fixed {
                w.beta
            } else {
                r.beta
            };
            push(sliding(x, y, beta), 0.0);
            if let Some(p) = r.phi_dot {
                push(rolling(x, y, beta), -rad * p);
            }
        }
        KindParams::Castor {
            offset: d, delta, ..
        } => {
            let (sd, cd) = delta.sin_cos();
            let b = r.beta + delta;
            match (r.beta_dot, r.phi_dot) {
                (Some(bd), phi) => {
                    let s = sliding(x, y, b);
                    push([s[0], s[1], s[2] - d * cd], d * cd * bd);
                    if let Some(p) = phi {
                        let q = rolling(x, y, b);
                        push([q[0], q[1], q[2] + d * sd], -d * sd * bd - rad * p);
                    }
                }
                (None, Some(p)) => push(rolling(x, y, r.beta), -rad * cd * p),
                (None, None) => {}
            }
        }
        KindParams::Swedish { gamma, .. } => {
            if let Some(p) = r.phi_dot {
                push(sliding(x, y, w.beta + gamma), -rad * gamma.sin() * p);
            }
        }
    }
}
