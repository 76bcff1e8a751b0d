//! The generic run-time kinematics over a model: inverse kinematics of every wheel
//! (paper eqs. 7-20, equations.md section 3) and forward kinematics by least squares
//! over the stacked no-slip rows. This is what the CLI runs, and the reference the
//! generated controllers are tested against. The steering branch choice, the least
//! squares and the errors are the runtime's, shared with generated code.

use crate::Model;
use crate::constraints::{Row, dot, rolling, sliding};
use crate::description::{KindParams, Wheel};
use serde::Serialize;
use wmr_runtime::kinematics::{
    NamedWheel, check_inputs, check_lateral, check_omega, least_squares, missing_omega_message,
    steer,
};
use wmr_runtime::{
    AxleCase, CastorCommand, FixedCommand, FkError, IkError, Odometry, Posture, Rates,
    SwedishCommand, Velocity, WheelCommand, WheelKind,
};

/// One wheel's motion in a generic solution.
#[derive(Clone, Debug, PartialEq)]
pub struct WheelSolution {
    /// The wheel's name.
    pub name: String,
    /// Its motion.
    pub command: WheelCommand<f64>,
}

impl Serialize for WheelSolution {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        NamedWheel(&self.name, self.command).serialize(s)
    }
}

/// The inverse kinematics of the whole robot, serialized as `wmr ik --json` prints it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Solution {
    /// The robot velocity, with omega completed where the robot fixes it.
    pub velocity: Rates,
    /// Every wheel, in file order.
    pub wheels: Vec<WheelSolution>,
}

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
    ) -> Result<([f64; 3], Rates), IkError<'_>> {
        check_inputs(posture, velocity)?;
        let (u, v) = velocity.in_robot_frame(posture.theta);
        let class = &self.class;
        let missing = IkError::MissingOmega(missing_omega_message(class.robot_type, class.axle));
        let omega = match (class.axle, class.constraint_wheel) {
            (AxleCase::OffAxle, Some(c)) => {
                let w = &self.description.wheels[c];
                let row = sliding(w.x, w.y, w.beta);
                let required = -(row[0] * u + row[1] * v) / row[2]; // eq. (12)
                let linear = (u.abs() + v.abs()) / class.scale;
                check_omega(&w.name, velocity.omega, required, linear)?
            }
            (AxleCase::OnAxle, Some(c)) => {
                let w = &self.description.wheels[c];
                let row = sliding(w.x, w.y, w.beta);
                check_lateral(&w.name, row[0] * u + row[1] * v, u.abs() + v.abs())?; // eq. (11)
                velocity.omega.ok_or(missing)?
            }
            _ => velocity.omega.ok_or(missing)?,
        };
        let rates = Rates { vx: velocity.vx, vy: velocity.vy, omega };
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
    ) -> Result<Solution, IkError<'_>> {
        let wheels = &self.description.wheels;
        if angles.len() != wheels.len() {
            return Err(IkError::AngleCount { expected: wheels.len(), found: angles.len() });
        }
        if angles.iter().any(|a| !a.is_finite()) {
            return Err(IkError::NonFinite("a sensed steering angle"));
        }
        let (eta, rates) = self.complete(posture, velocity)?;
        let wheels: Vec<WheelSolution> = wheels
            .iter()
            .zip(angles)
            .map(|(w, &prev)| WheelSolution {
                name: w.name.clone(),
                command: wheel_ik(w, eta, prev),
            })
            .collect();
        if wheels.iter().any(|w| !w.command.is_finite()) {
            return Err(IkError::NonFinite(wmr_runtime::kinematics::TOO_LARGE));
        }
        Ok(Solution { velocity: rates, wheels })
    }

    /// The readings a robot's sensors would give for a solution: the rotation rate of
    /// every driven wheel, every steering angle, the steering rate of steered castors.
    pub fn readings(&self, solution: &Solution) -> Vec<WheelReading> {
        self.description
            .wheels
            .iter()
            .zip(&solution.wheels)
            .map(|(w, s)| reading(w, &s.command))
            .collect()
    }

    /// Forward kinematics (odometry): the robot velocity from wheel readings at heading
    /// `theta`, by least squares over every no-slip row whose wheel motions are known.
    pub fn forward(&self, theta: f64, readings: &[WheelReading]) -> Result<Odometry, FkError> {
        let wheels = &self.description.wheels;
        if readings.len() != wheels.len() {
            return Err(FkError::ReadingCount { expected: wheels.len(), found: readings.len() });
        }
        if !theta.is_finite() {
            return Err(FkError::NonFinite("heading theta"));
        }
        let finite = |o: Option<f64>| o.is_none_or(f64::is_finite);
        if readings.iter().any(|r| !r.beta.is_finite() || !finite(r.phi_dot) || !finite(r.beta_dot))
        {
            return Err(FkError::NonFinite("a wheel reading"));
        }
        let mut rows: Vec<Row> = Vec::new();
        let mut rhs: Vec<f64> = Vec::new();
        for (w, r) in wheels.iter().zip(readings) {
            known_rows(w, r, &mut rows, &mut rhs);
        }
        // Solve for (u, v, w * scale) so that the columns are commensurate.
        let scale = self.class.scale;
        for r in &mut rows {
            r[2] /= scale;
        }
        let (sol, residual) = least_squares(&mut rows, &mut rhs)?;
        let eta = [sol[0], sol[1], sol[2] / scale];
        let (s, c) = theta.sin_cos();
        let velocity =
            Rates { vx: eta[0] * c - eta[1] * s, vy: eta[0] * s + eta[1] * c, omega: eta[2] };
        if !(velocity.vx + velocity.vy + velocity.omega + residual).is_finite() {
            return Err(FkError::NonFinite(wmr_runtime::kinematics::READINGS_TOO_LARGE));
        }
        Ok(Odometry { velocity, residual })
    }
}

/// What a wheel's sensors read of its motion: the rotation rate if driven, the angle,
/// the steering rate of a steered castor.
fn reading(w: &Wheel, c: &WheelCommand) -> WheelReading {
    WheelReading {
        phi_dot: w.driven.then_some(c.phi_dot()),
        beta: c.beta().unwrap_or(w.beta),
        beta_dot: c.beta_dot().filter(|_| w.steering_actuated()),
    }
}

/// One wheel's inverse kinematics for body velocity eta = (u, v, w).
fn wheel_ik(w: &Wheel, eta: [f64; 3], previous: f64) -> WheelCommand {
    let [u, v, om] = eta;
    let (x, y, r) = (w.x, w.y, w.radius);
    match w.params {
        KindParams::Fixed => WheelCommand::Fixed(FixedCommand {
            phi_dot: -dot(rolling(x, y, w.beta), eta) / r, // eq. (10), beta constant
        }),
        KindParams::Orientable { steering_range } => {
            let (a, b) = (-u + om * y, v + om * x); // eq. (7)
            WheelCommand::Orientable(steer(a, b, 1.0 / r, steering_range, previous))
        }
        KindParams::Castor { offset: d, delta, .. } => {
            let row = sliding(x, y, previous + delta);
            let dc = d * delta.cos();
            WheelCommand::Castor(CastorCommand {
                beta: previous,
                beta_dot: (row[0] * u + row[1] * v + (row[2] - dc) * om) / dc, // eq. (17)
                phi_dot: -dot(rolling(x, y, previous), eta) / (r * delta.cos()), // eq. (18)
            })
        }
        KindParams::Swedish { gamma, roller_radius } => {
            let sg = gamma.sin();
            WheelCommand::Swedish(SwedishCommand {
                phi_dot: -dot(sliding(x, y, w.beta + gamma), eta) / (r * sg), // eq. (19)
                roller_phi_dot: dot(sliding(x, y, w.beta), eta) / (roller_radius * sg), // eq. (20)
            })
        }
    }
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
            let beta = if w.kind() == WheelKind::Fixed { w.beta } else { r.beta };
            push(sliding(x, y, beta), 0.0);
            if let Some(p) = r.phi_dot {
                push(rolling(x, y, beta), -rad * p);
            }
        }
        KindParams::Castor { offset: d, delta, .. } => {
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

/// The generic model behind the runtime's common interface, so that the control loop
/// and the simulator run on any description at run time.
impl wmr_runtime::Kinematics for &Model {
    type Float = f64;

    fn robot_type(&self) -> wmr_runtime::RobotType {
        self.class.robot_type
    }
    fn axle(&self) -> AxleCase {
        self.class.axle
    }
    fn rolling_direction(&self) -> Option<f64> {
        Model::rolling_direction(self)
    }
    fn scale(&self) -> f64 {
        self.class.scale
    }
    fn limits(&self) -> wmr_runtime::Limits<f64> {
        self.description.limits
    }
    fn wheel_count(&self) -> usize {
        self.description.wheels.len()
    }
    fn wheel(&self, i: usize) -> wmr_runtime::WheelSpec<f64> {
        let w = &self.description.wheels[i.min(self.description.wheels.len().saturating_sub(1))];
        wmr_runtime::WheelSpec {
            kind: w.kind(),
            driven: w.driven,
            steered: w.steering_actuated(),
            steering_range: match w.params {
                KindParams::Orientable { steering_range } => steering_range,
                _ => None,
            },
            initial_angle: w.beta,
        }
    }
    fn wheel_name(&self, i: usize) -> &str {
        self.description.wheels.get(i).map_or("", |w| w.name.as_str())
    }
    fn inverse_into(
        &self,
        posture: &Posture,
        velocity: &Velocity,
        angles: &[f64],
        out: &mut [WheelCommand],
    ) -> Result<Rates, IkError<'_>> {
        let n = self.description.wheels.len();
        if angles.len() < n || out.len() < n {
            return Err(IkError::AngleCount { expected: n, found: angles.len().min(out.len()) });
        }
        let sol = self.inverse(posture, velocity, &angles[..n])?;
        for (slot, w) in out.iter_mut().zip(&sol.wheels) {
            *slot = w.command;
        }
        Ok(sol.velocity)
    }
    fn forward_from(&self, theta: f64, wheels: &[WheelCommand]) -> Result<Odometry, FkError> {
        let readings: Vec<WheelReading> =
            self.description.wheels.iter().zip(wheels).map(|(w, c)| reading(w, c)).collect();
        self.forward(theta, &readings)
    }
}
