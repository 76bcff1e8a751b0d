//! What every controller returns and the pieces of kinematics that generated code and
//! the generic model share: the wheel commands, the steering branch choice (eqs. 8, 10,
//! 43 with a steering range), the least-squares forward kinematics, and the errors.

use crate::math::Float;
use crate::types::{AxleCase, Posture, RobotType, Velocity, WheelKind};
use core::fmt;

/// A completed robot velocity in G (m/s, m/s, rad/s).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "std", derive(serde::Serialize))]
pub struct Rates<F = f64> {
    /// Along G's X axis.
    pub vx: F,
    /// Along G's Y axis.
    pub vy: F,
    /// Angular velocity.
    pub omega: F,
}

/// Command of a fixed wheel (eq. 10 with beta constant).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FixedCommand<F = f64> {
    /// Rotation rate (rad/s).
    pub phi_dot: F,
}

/// Command of a centred orientable wheel (eqs. 8, 10 or their particular forms).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct OrientableCommand<F = f64> {
    /// Steering angle (rad).
    pub beta: F,
    /// Rotation rate (rad/s).
    pub phi_dot: F,
    /// The angle is outside the steering range: stop and reorient this wheel.
    pub reorient: bool,
}

/// Command of a castor wheel (eqs. 17, 18), for the sensed angle `beta`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CastorCommand<F = f64> {
    /// The sensed steering angle the motion was computed for (rad).
    pub beta: F,
    /// Steering rate (rad/s).
    pub beta_dot: F,
    /// Rotation rate (rad/s).
    pub phi_dot: F,
}

/// Command of a Swedish wheel (eqs. 19, 20).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SwedishCommand<F = f64> {
    /// Rotation rate (rad/s).
    pub phi_dot: F,
    /// Roller rotation rate (rad/s).
    pub roller_phi_dot: F,
}

/// Any wheel's command, for reading wheels generically.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WheelCommand<F = f64> {
    /// A fixed wheel.
    Fixed(FixedCommand<F>),
    /// A centred orientable wheel.
    Orientable(OrientableCommand<F>),
    /// A castor wheel.
    Castor(CastorCommand<F>),
    /// A Swedish wheel.
    Swedish(SwedishCommand<F>),
}

impl<F: Float> WheelCommand<F> {
    /// The wheel's kind.
    pub fn kind(&self) -> WheelKind {
        match self {
            WheelCommand::Fixed(_) => WheelKind::Fixed,
            WheelCommand::Orientable(_) => WheelKind::Orientable,
            WheelCommand::Castor(_) => WheelKind::Castor,
            WheelCommand::Swedish(_) => WheelKind::Swedish,
        }
    }
    /// Rotation rate, every kind.
    pub fn phi_dot(&self) -> F {
        match self {
            WheelCommand::Fixed(c) => c.phi_dot,
            WheelCommand::Orientable(c) => c.phi_dot,
            WheelCommand::Castor(c) => c.phi_dot,
            WheelCommand::Swedish(c) => c.phi_dot,
        }
    }
    /// Steering angle: commanded (orientable) or sensed (castor).
    pub fn beta(&self) -> Option<F> {
        match self {
            WheelCommand::Orientable(c) => Some(c.beta),
            WheelCommand::Castor(c) => Some(c.beta),
            _ => None,
        }
    }
    /// Steering rate of a castor.
    pub fn beta_dot(&self) -> Option<F> {
        match self {
            WheelCommand::Castor(c) => Some(c.beta_dot),
            _ => None,
        }
    }
    /// Roller rotation rate of a Swedish wheel.
    pub fn roller_phi_dot(&self) -> Option<F> {
        match self {
            WheelCommand::Swedish(c) => Some(c.roller_phi_dot),
            _ => None,
        }
    }
    /// Whether this wheel must stop and reorient (orientable, out of range).
    pub fn reorient(&self) -> bool {
        matches!(self, WheelCommand::Orientable(c) if c.reorient)
    }
    /// Whether every number in the command is finite.
    pub fn is_finite(&self) -> bool {
        self.phi_dot().is_finite()
            && self.beta().is_none_or(Float::is_finite)
            && self.beta_dot().is_none_or(Float::is_finite)
            && self.roller_phi_dot().is_none_or(Float::is_finite)
    }
}

/// What a description says of one wheel, as a constant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelInfo {
    /// Its name in the file (and field name in generated code).
    pub name: &'static str,
    /// Its kind.
    pub kind: WheelKind,
    /// The paper's equations that give its motion.
    pub equations: &'static [&'static str],
    /// Whether `phi_dot` is actuated (and sensed, for odometry).
    pub driven: bool,
    /// Whether its steering is actuated.
    pub steered: bool,
    /// Reachable steering angles of an orientable wheel (rad); `None`: unlimited.
    pub steering_range: Option<(f64, f64)>,
    /// The description's `beta`: the axle angle (fixed, Swedish) or initial angle (rad).
    pub initial_angle: f64,
}

/// Optional limits of a robot (the description's `limits`), SI units: rad/s, rad/s^2,
/// m/s, m/s^2, s. `None`: unlimited.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Limits<F = f64> {
    /// Largest |phi_dot| of any driven wheel (rad/s).
    pub wheel_speed: Option<F>,
    /// Largest change of any driven wheel's phi_dot per second (rad/s^2).
    pub wheel_acceleration: Option<F>,
    /// Largest steering rate of an orientable wheel (rad/s).
    pub steering_rate: Option<F>,
    /// Largest speed of the origin of R (m/s).
    pub linear_speed: Option<F>,
    /// Largest |omega| (rad/s).
    pub angular_speed: Option<F>,
    /// Largest change of the origin's velocity per second (m/s^2).
    pub linear_acceleration: Option<F>,
    /// Largest change of omega per second (rad/s^2).
    pub angular_acceleration: Option<F>,
    /// Largest change of the origin's acceleration per second (m/s^3).
    pub linear_jerk: Option<F>,
    /// Largest change of the angular acceleration per second (rad/s^3).
    pub angular_jerk: Option<F>,
    /// A reference older than this (s) brings the robot to a stop.
    pub timeout: Option<F>,
}

impl<F: Float> Limits<F> {
    /// No limit at all.
    pub const NONE: Limits<F> = Limits {
        wheel_speed: None,
        wheel_acceleration: None,
        steering_rate: None,
        linear_speed: None,
        angular_speed: None,
        linear_acceleration: None,
        angular_acceleration: None,
        linear_jerk: None,
        angular_jerk: None,
        timeout: None,
    };

    /// The same limits in another float type.
    pub fn cast<G: Float>(&self) -> Limits<G> {
        let c = |x: Option<F>| x.map(|v| G::from_f64(v.to_f64()));
        Limits {
            wheel_speed: c(self.wheel_speed),
            wheel_acceleration: c(self.wheel_acceleration),
            steering_rate: c(self.steering_rate),
            linear_speed: c(self.linear_speed),
            angular_speed: c(self.angular_speed),
            linear_acceleration: c(self.linear_acceleration),
            angular_acceleration: c(self.angular_acceleration),
            linear_jerk: c(self.linear_jerk),
            angular_jerk: c(self.angular_jerk),
            timeout: c(self.timeout),
        }
    }
}

/// What the classification says of a robot, as a constant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotInfo {
    /// The robot's name.
    pub name: &'static str,
    /// Campion type.
    pub robot_type: RobotType,
    /// Axle case.
    pub axle: AxleCase,
    /// The coordinates the planner gives.
    pub references: &'static [&'static str],
    /// Table 4's condition.
    pub reference_condition: &'static str,
    /// The wheels, in file order.
    pub wheels: &'static [WheelInfo],
    /// With the origin on the fixed axle: the angle in R of the only direction the
    /// origin can move along (the fixed wheels' rolling direction, eq. 11).
    pub rolling_direction: Option<f64>,
    /// Length scale of the geometry (m), for tolerances.
    pub scale: f64,
    /// The description's limits.
    pub limits: Limits<f64>,
}

impl RobotInfo {
    /// Index of the wheel called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.wheels.iter().position(|w| w.name == name)
    }
}

/// Wheel commands readable by index and name without allocating.
pub trait Commands<F: Float> {
    /// The wheels, in file order.
    const WHEELS: &'static [WheelInfo];
    /// The command of wheel `index` (file order).
    fn wheel(&self, index: usize) -> Option<WheelCommand<F>>;
    /// Sets wheel `index` (file order); `false` if the index or the kind is wrong.
    fn set_wheel(&mut self, index: usize, command: WheelCommand<F>) -> bool;
    /// The command of the wheel called `name`.
    fn wheel_named(&self, name: &str) -> Option<WheelCommand<F>> {
        let i = Self::WHEELS.iter().position(|w| w.name == name)?;
        self.wheel(i)
    }
    /// Every wheel's name and command, in file order.
    fn wheels(&self) -> WheelIter<'_, Self, F>
    where
        Self: Sized,
    {
        WheelIter { commands: self, next: 0, _f: core::marker::PhantomData }
    }
}

/// Iterator over a command's wheels.
pub struct WheelIter<'a, C, F> {
    commands: &'a C,
    next: usize,
    _f: core::marker::PhantomData<F>,
}

impl<C: Commands<F>, F: Float> Iterator for WheelIter<'_, C, F> {
    type Item = (&'static str, WheelCommand<F>);
    fn next(&mut self) -> Option<Self::Item> {
        let info = C::WHEELS.get(self.next)?;
        let cmd = self.commands.wheel(self.next)?;
        self.next += 1;
        Some((info.name, cmd))
    }
}

/// The inverse kinematics of a whole robot: the completed velocity and every command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution<C, F = f64> {
    /// The robot velocity, omega completed where the robot fixes it.
    pub velocity: Rates<F>,
    /// Per-wheel commands.
    pub command: C,
}

/// The forward kinematics' answer.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "std", derive(serde::Serialize))]
pub struct Odometry<F = f64> {
    /// Robot velocity in G.
    pub velocity: Rates<F>,
    /// Norm of the no-slip residual of the least-squares fit (m/s): a slip indicator.
    pub residual: F,
}

/// Why an inverse kinematics request cannot be answered. `'a` borrows wheel names.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum IkError<'a> {
    /// An input is NaN or infinite, or an output would be.
    NonFinite(&'static str),
    /// The number of sensed angles is not the number of wheels.
    AngleCount {
        /// Wheels in the robot.
        expected: usize,
        /// Angles given.
        found: usize,
    },
    /// Omega must be given; the text says why.
    MissingOmega(&'static str),
    /// The given omega breaks the fixed wheels' sliding constraint (eq. 12).
    OmegaContradicts {
        /// The wheel whose constraint fixes omega.
        wheel: &'a str,
        /// Omega given.
        given: f64,
        /// Omega the constraint requires.
        required: f64,
    },
    /// Origin on the fixed axle and a velocity along that axle (violates eq. 11).
    LateralVelocity {
        /// The wheel whose axle it is.
        wheel: &'a str,
        /// The velocity component along the axle (m/s).
        lateral: f64,
    },
}

impl fmt::Display for IkError<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IkError::NonFinite(what) => write!(f, "{what} is not a finite number"),
            IkError::AngleCount { expected, found } => {
                write!(f, "{found} sensed angles given for {expected} wheels")
            }
            IkError::MissingOmega(why) => f.write_str(why),
            IkError::OmegaContradicts { wheel, given, required } => write!(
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

#[cfg(feature = "std")]
impl std::error::Error for IkError<'_> {}

/// Why the forward kinematics cannot answer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum FkError {
    /// A reading or the heading is NaN or infinite.
    NonFinite(&'static str),
    /// The number of readings is not the number of wheels.
    ReadingCount {
        /// Wheels in the robot.
        expected: usize,
        /// Readings given.
        found: usize,
    },
    /// The readings do not determine the velocity (too few, or a singular steering).
    Singular {
        /// How many of the 3 components they determine.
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

#[cfg(feature = "std")]
impl std::error::Error for FkError {}

/// Missing-omega messages, per robot type, shared by every solver.
pub fn missing_omega_message(t: RobotType, axle: AxleCase) -> &'static str {
    match (axle, t) {
        (AxleCase::OnAxle, _) => {
            "the origin of R is on the fixed wheels' axle, so the linear velocity does not fix omega: give omega (eqs. 28, 33: omega = turning rate of the path)"
        }
        (_, RobotType::Type1) => {
            "a type 1 robot has full maneuverability: give omega as well as vx, vy"
        }
        (_, RobotType::Type3) => {
            "a type 3 robot has full maneuverability: give omega as well as vx, vy"
        }
        _ => "a type 5 robot has full maneuverability: give omega as well as vx, vy",
    }
}

/// Checks that a posture and velocity are finite, naming the first bad component.
/// Each is tested on its own: finite inputs whose motions overflow are reported by the
/// wheels, as the generated code does.
#[inline]
pub fn check_inputs<F: Float>(p: &Posture<F>, v: &Velocity<F>) -> Result<(), IkError<'static>> {
    let omega = v.omega.unwrap_or(F::ZERO);
    if [p.x, p.y, p.theta, v.vx, v.vy, omega].iter().all(|x| x.is_finite()) {
        return Ok(());
    }
    Err(IkError::NonFinite(name_non_finite(p, v).unwrap_or(TOO_LARGE)))
}

/// Message of an odometry that overflows although every reading is finite.
pub const READINGS_TOO_LARGE: &str = "the odometry (the readings are too large for this geometry)";

/// Message of a wheel motion that overflows although every input is finite.
pub const TOO_LARGE: &str = "a wheel motion (the velocity is too large for this geometry)";

/// The slow path of a failed finiteness test over inputs and outputs: names the first
/// non-finite input, else the sensed angles, else the outputs (the velocity overflowed).
#[cold]
pub fn non_finite<F: Float>(
    p: &Posture<F>,
    v: &Velocity<F>,
    sensed_finite: bool,
) -> IkError<'static> {
    IkError::NonFinite(match name_non_finite(p, v) {
        Some(what) => what,
        None if !sensed_finite => "a sensed steering angle",
        None => TOO_LARGE,
    })
}

/// Which input is not finite, if any.
#[cold]
fn name_non_finite<F: Float>(p: &Posture<F>, v: &Velocity<F>) -> Option<&'static str> {
    let checks = [
        (p.x, "posture x"),
        (p.y, "posture y"),
        (p.theta, "posture theta"),
        (v.vx, "velocity vx"),
        (v.vy, "velocity vy"),
        (v.omega.unwrap_or(F::ZERO), "velocity omega"),
    ];
    checks.iter().find(|(x, _)| !x.is_finite()).map(|(_, what)| *what)
}

/// Relative tolerance of the omega (eq. 12) and lateral velocity (eq. 11) checks.
pub const CONSTRAINT_TOLERANCE: f64 = 1.0e-9;

/// Checks a given omega against the one the fixed wheels require (eq. 12).
#[inline]
/// `linear` is |u| + |v| divided by the robot's length scale.
pub fn check_omega<'a, F: Float>(
    wheel: &'a str,
    given: Option<F>,
    required: F,
    linear: F,
) -> Result<F, IkError<'a>> {
    if let Some(g) = given {
        if !g.is_finite() {
            return Err(IkError::NonFinite("velocity omega"));
        }
        let tol = F::from_f64(CONSTRAINT_TOLERANCE) * (max(required.abs(), g.abs()) + linear);
        if (g - required).abs() > tol {
            return Err(IkError::OmegaContradicts {
                wheel,
                given: g.to_f64(),
                required: required.to_f64(),
            });
        }
    }
    Ok(required)
}

/// Checks the velocity component along the fixed axle (eq. 11), given |u| + |v|.
#[inline]
pub fn check_lateral<F: Float>(wheel: &str, lateral: F, speed: F) -> Result<(), IkError<'_>> {
    if lateral.abs() > F::from_f64(CONSTRAINT_TOLERANCE) * speed {
        return Err(IkError::LateralVelocity { wheel, lateral: lateral.to_f64() });
    }
    Ok(())
}

#[inline]
fn max<F: Float>(a: F, b: F) -> F {
    if a > b { a } else { b }
}

/// Inverse kinematics of a centred orientable wheel whose contact point must move at
/// (-a, b) in R (eq. 7: a = -u + w l sin(alpha), b = v + w l cos(alpha)).
///
/// Without a range: beta = atan2(a, b) (eq. 8), phi_dot = -sqrt(a^2 + b^2) / r (eq. 10).
/// With one: beta + k pi, phi_dot flipped for odd k, all satisfy the no-slip rows; the
/// reachable one nearest the previous angle is taken (eq. 43 is this for the range
/// [-pi/2, pi/2]); if none is reachable, the one nearest the range, flagged. At
/// standstill the angle is held and phi_dot is zero.
pub fn steer<F: Float>(
    a: F,
    b: F,
    inv_radius: F,
    range: Option<(F, F)>,
    previous: F,
) -> OrientableCommand<F> {
    // sqrt(a^2 + b^2) rather than hypot: a, b come from finite bounded inputs, and an
    // overflow shows as a non-finite command, which every caller rejects.
    let n = (a * a + b * b).sqrt();
    if n <= F::from_f64(crate::STANDSTILL_SPEED) {
        return OrientableCommand { beta: previous, phi_dot: F::ZERO, reorient: false };
    }
    let beta = a.atan2(b);
    let phi_dot = -n * inv_radius;
    let Some((lo, hi)) = range else {
        return OrientableCommand { beta, phi_dot, reorient: false };
    };
    let pi = F::PI;
    // Branch indices as integers (no libm rounding): the one nearest the previous
    // angle and its neighbours, and the first and last inside the range.
    let idx = |x: F| floor_index(x.to_f64());
    let near = idx((previous - beta) / pi + F::from_f64(0.5));
    let first_in = -idx((beta - lo) / pi); // ceil((lo - beta) / pi)
    let last_in = idx((hi - beta) / pi);
    let candidates = [near - 1, near, near + 1, first_in, last_in];
    let angle = |k: i64| beta + F::from_f64(k as f64) * pi;
    let signed = |k: i64| if k & 1 == 1 { -phi_dot } else { phi_dot };
    let mut best: Option<(i64, F)> = None; // (k, distance)
    for &k in &candidates {
        let x = angle(k);
        if within((lo, hi), x) {
            let d = (x - previous).abs();
            if best.is_none_or(|(_, bd)| d < bd) {
                best = Some((k, d));
            }
        }
    }
    if let Some((k, _)) = best {
        return OrientableCommand { beta: angle(k), phi_dot: signed(k), reorient: false };
    }
    let mut nearest = (0i64, F::from_f64(f64::INFINITY));
    for &k in &candidates {
        let x = angle(k);
        let out = max(lo - x, x - hi);
        if out < nearest.1 {
            nearest = (k, out);
        }
    }
    let k = nearest.0;
    OrientableCommand { beta: angle(k), phi_dot: signed(k), reorient: true }
}

/// [`steer`] with a range, out of line and as (beta, phi_dot), returned in registers:
/// for the rare branches of the generated code (b = 0 in eq. 43, an angle out of a
/// narrow range), so that the hot branches keep their command in registers. The flag
/// is `!within(range, beta)`: `steer` flags exactly the angles outside the range.
#[inline(never)]
pub fn steer_rare<F: Float>(a: F, b: F, inv_radius: F, range: (F, F), previous: F) -> (F, F) {
    let c = steer(a, b, inv_radius, Some(range), previous);
    (c.beta, c.phi_dot)
}

/// Whether `beta` is in `range`, to the tolerance of the branch choice.
#[inline]
pub fn within<F: Float>((lo, hi): (F, F), beta: F) -> bool {
    let eps = F::from_f64(1.0e-12);
    beta >= lo - eps && beta <= hi + eps
}

/// [`steer`] for a range narrower than a half turn, where at most one branch
/// beta + k pi is reachable: the one in the half turn around the range's middle `mid`,
/// `mid + atan(a' / b')`, with phi_dot signed by b' as in eq. (43), which is this for
/// mid = 0. `(a', b')` is (a, b) rotated by -mid, `(a cos mid - b sin mid, a sin mid +
/// b cos mid)`, and `(sin_mid, cos_mid)` its constants: the generated code folds the
/// rotation into a and b. One atan, no atan2 and no rounding; out of the range (or not
/// finite), the same answer as `steer`.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn steer_narrow<F: Float>(
    a: F,
    b: F,
    inv_radius: F,
    mid: F,
    (sin_mid, cos_mid): (F, F),
    lo: F,
    hi: F,
    previous: F,
) -> OrientableCommand<F> {
    let n = (a * a + b * b).sqrt();
    if n <= F::from_f64(crate::STANDSTILL_SPEED) {
        return OrientableCommand { beta: previous, phi_dot: F::ZERO, reorient: false };
    }
    // b' = 0 gives mid +/- pi/2, outside a range narrower than a half turn.
    let x = mid + (a / b).atan();
    if within((lo, hi), x) {
        let phi_dot = n * inv_radius;
        return OrientableCommand {
            beta: x,
            phi_dot: if b > F::ZERO { -phi_dot } else { phi_dot },
            reorient: false,
        };
    }
    let (beta, phi_dot) = steer_rare(
        a * cos_mid + b * sin_mid,
        b * cos_mid - a * sin_mid,
        inv_radius,
        (lo, hi),
        previous,
    );
    OrientableCommand { beta, phi_dot, reorient: !within((lo, hi), beta) }
}

/// floor(x) as an integer, saturated to +/-1e6 (branch indices of any real range).
#[inline]
fn floor_index(x: f64) -> i64 {
    let x = x.clamp(-1.0e6, 1.0e6);
    let t = x as i64; // truncates toward zero; NaN gives 0
    if (t as f64) > x { t - 1 } else { t }
}

/// Least squares `rows . eta = rhs` by modified Gram-Schmidt with column pivoting on the
/// augmented matrix (Björck): the velocity and the norm of the residual, without
/// squaring the conditioning. Columns should be commensurate (scale omega by the
/// robot's size). Overwrites its arguments; allocates nothing.
pub fn least_squares<F: Float>(rows: &mut [[F; 3]], rhs: &mut [F]) -> Result<([F; 3], F), FkError> {
    let col_norm = |rows: &[[F; 3]], j: usize| {
        let mut s = F::ZERO;
        for r in rows.iter() {
            s = s + r[j] * r[j];
        }
        s.sqrt()
    };
    let mut top = F::ZERO;
    for j in 0..3 {
        top = max(top, col_norm(rows, j));
    }
    if !top.is_finite() {
        return Err(FkError::NonFinite("a wheel reading"));
    }
    let tol = F::from_f64(1.0e-9) * top;
    let mut perm = [0usize, 1, 2];
    let mut r = [[F::ZERO; 3]; 3];
    let mut z = [F::ZERO; 3];
    for step in 0..3 {
        // Pivot: the remaining column with the largest norm.
        let mut pick = step;
        let mut best = col_norm(rows, perm[step]);
        for (c, &p) in perm.iter().enumerate().skip(step + 1) {
            let n = col_norm(rows, p);
            if n > best {
                best = n;
                pick = c;
            }
        }
        perm.swap(step, pick);
        // Earlier rows of R refer to columns by position: keep them with their columns.
        for row in r.iter_mut().take(step) {
            row.swap(step, pick);
        }
        if best.partial_cmp(&tol) != Some(core::cmp::Ordering::Greater) {
            return Err(FkError::Singular { rank: step });
        }
        let j = perm[step];
        for row in rows.iter_mut() {
            row[j] = row[j] / best;
        }
        r[step][step] = best;
        for later in step + 1..3 {
            let k = perm[later];
            let mut d = F::ZERO;
            for row in rows.iter() {
                d = d + row[j] * row[k];
            }
            for row in rows.iter_mut() {
                row[k] = row[k] - d * row[j];
            }
            r[step][later] = d;
        }
        let mut d = F::ZERO;
        for (row, b) in rows.iter().zip(rhs.iter()) {
            d = d + row[j] * *b;
        }
        for (row, b) in rows.iter().zip(rhs.iter_mut()) {
            *b = *b - d * row[j];
        }
        z[step] = d;
    }
    // Back substitution in pivoted order.
    let mut y = [F::ZERO; 3];
    for i in (0..3).rev() {
        let mut s = z[i];
        for k in i + 1..3 {
            s = s - r[i][k] * y[k];
        }
        y[i] = s / r[i][i];
    }
    let mut eta = [F::ZERO; 3];
    for i in 0..3 {
        eta[perm[i]] = y[i];
    }
    Ok((eta, norm(rhs)))
}

/// Euclidean norm; the sum of squares, rescaled by the largest entry only where it
/// overflows (readings near 1e154 and above), so that huge finite values stay finite.
#[inline]
pub fn norm<F: Float>(xs: &[F]) -> F {
    let mut ss = F::ZERO;
    for &x in xs {
        ss = ss + x * x;
    }
    if ss.is_finite() { ss.sqrt() } else { scaled_norm(xs) }
}

#[cold]
fn scaled_norm<F: Float>(xs: &[F]) -> F {
    let top = xs.iter().fold(F::ZERO, |m, x| max(m, x.abs()));
    if !(top.is_finite() && top > F::ZERO) {
        return top;
    }
    let mut ss = F::ZERO;
    for &x in xs {
        let y = x / top;
        ss = ss + y * y;
    }
    top * ss.sqrt()
}

/// A robot whose controller `#[derive(WmrController)]` generated.
pub trait Robot {
    /// The scalar type (`f64` by default, `f32` with `float = "f32"`).
    type Float: Float;
    /// Per-wheel commands; also the readings of the forward kinematics.
    type Command: Commands<Self::Float> + Copy + Default + core::fmt::Debug;
    /// Sensed castor angles and previous steering angles, one field per steerable wheel.
    type Sensed: Default + Copy + core::fmt::Debug;
    /// The classification and wheels.
    const INFO: RobotInfo;
    /// Inverse kinematics: every wheel's motion for a robot velocity at a posture,
    /// with the same inputs and meaning as the model's generic solver and `wmr ik`.
    fn inverse(
        posture: &Posture<Self::Float>,
        velocity: &Velocity<Self::Float>,
        sensed: &Self::Sensed,
    ) -> Result<Solution<Self::Command, Self::Float>, IkError<'static>>;
    /// Forward kinematics (odometry) at heading `theta` from wheel readings given as a
    /// command: the rotation rate of driven wheels, the angle of orientable and castor
    /// wheels and the steering rate of steered castors are read; the rest is ignored.
    fn forward(
        theta: Self::Float,
        readings: &Self::Command,
    ) -> Result<Odometry<Self::Float>, FkError>;
    /// Updates the previous steering angles from the last command (orientable wheels).
    fn remember(sensed: &mut Self::Sensed, command: &Self::Command);
    /// Sets the sensed (castor) or previous (orientable) angle of wheel `index`, in file
    /// order; `false` if that wheel has no steering angle.
    fn set_angle(sensed: &mut Self::Sensed, index: usize, angle: Self::Float) -> bool;
}

#[cfg(feature = "std")]
mod ser {
    use super::*;
    use serde::ser::{Serialize, SerializeMap, SerializeSeq, SerializeStruct, Serializer};

    /// One wheel as `wmr ik --json` prints it.
    pub struct NamedWheel<'a, F>(pub &'a str, pub WheelCommand<F>);

    impl<F: Float + Serialize> Serialize for NamedWheel<'_, F> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let c = &self.1;
            let mut m = s.serialize_map(None)?;
            m.serialize_entry("name", self.0)?;
            m.serialize_entry("kind", c.kind().as_str())?;
            m.serialize_entry("phi_dot", &c.phi_dot())?;
            if let Some(b) = c.beta() {
                m.serialize_entry("beta", &b)?;
            }
            if let Some(b) = c.beta_dot() {
                m.serialize_entry("beta_dot", &b)?;
            }
            if let Some(b) = c.roller_phi_dot() {
                m.serialize_entry("roller_phi_dot", &b)?;
            }
            if c.reorient() {
                m.serialize_entry("reorient", &true)?;
            }
            m.end()
        }
    }

    struct Wheels<'a, C, F>(&'a C, core::marker::PhantomData<F>);

    impl<C: Commands<F>, F: Float + Serialize> Serialize for Wheels<'_, C, F> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let mut seq = s.serialize_seq(Some(C::WHEELS.len()))?;
            for (name, cmd) in self.0.wheels() {
                seq.serialize_element(&NamedWheel(name, cmd))?;
            }
            seq.end()
        }
    }

    impl<C: Commands<F>, F: Float + Serialize> Serialize for Solution<C, F> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let mut st = s.serialize_struct("Solution", 2)?;
            st.serialize_field("velocity", &self.velocity)?;
            st.serialize_field("wheels", &Wheels(&self.command, core::marker::PhantomData))?;
            st.end()
        }
    }
}

#[cfg(feature = "std")]
pub use ser::NamedWheel;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn least_squares_solves_and_measures_the_residual() {
        // rows . (1, -2, 0.5) = rhs exactly for the first four; the fifth is off by 1.
        let eta = [1.0, -2.0, 0.5];
        let mut rows =
            [[0.0, 1.0, 3.0], [2.0, 0.5, 0.0], [1.0, 1.0, 1.0], [0.0, 0.0, 1.0], [0.3, -0.7, 0.2]];
        let mut rhs = [0.0; 5];
        for (b, r) in rhs.iter_mut().zip(rows.iter()) {
            *b = r[0] * eta[0] + r[1] * eta[1] + r[2] * eta[2];
        }
        let (x, res) = least_squares(&mut rows.clone(), &mut rhs.clone()).unwrap();
        for i in 0..3 {
            assert!((x[i] - eta[i]).abs() < 1e-14, "{x:?}");
        }
        assert!(res < 1e-14);
        rhs[4] += 1.0;
        let (_, res) = least_squares(&mut rows, &mut rhs).unwrap();
        // The residual of a least-squares fit is the part of rhs outside the column
        // space: here, with the projection of e5 onto the columns' complement.
        assert!(res > 0.1 && res < 1.0, "{res}");
    }

    #[test]
    fn least_squares_reports_rank() {
        let mut rows = [[1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let mut rhs = [1.0, 2.0, 3.0];
        assert_eq!(least_squares(&mut rows, &mut rhs), Err(FkError::Singular { rank: 2 }));
        let mut rows = [[0.0, 0.0, 0.0]];
        assert_eq!(least_squares(&mut rows, &mut [1.0]), Err(FkError::Singular { rank: 0 }));
        let mut rows = [[f64::NAN, 0.0, 0.0]];
        assert!(least_squares(&mut rows, &mut [1.0]).is_err());
    }

    #[test]
    fn norm_stays_finite_for_huge_finite_values() {
        assert_eq!(norm(&[3.0, 4.0]), 5.0);
        assert!((norm(&[3e300, -4e300]) / 5e300 - 1.0).abs() < 1e-15);
        assert_eq!(norm(&[f64::INFINITY, 1.0]), f64::INFINITY);
        assert!(norm(&[f64::NAN, 1.0]).is_nan());
        assert_eq!(norm::<f64>(&[]), 0.0);
    }

    #[test]
    fn steer_narrow_is_steer() {
        let ranges = [(0.96, 2.18), (-0.5, 0.5), (2.0, 4.5), (-7.0, -5.0), (0.52, 2.61)];
        let (mut checked, mut reachable) = (0, 0);
        for i in 0..40 {
            for j in 0..40 {
                let (a, b) = ((i as f64 - 20.0) * 0.13, (j as f64 - 20.0) * 0.11);
                for &(lo, hi) in &ranges {
                    let mid: f64 = 0.5 * (lo + hi);
                    let (sm, cm) = mid.sin_cos();
                    let (ar, br) = (a * cm - b * sm, a * sm + b * cm);
                    for prev in [lo, mid, hi] {
                        let x = steer_narrow(ar, br, 2.0, mid, (sm, cm), lo, hi, prev);
                        let y = steer(a, b, 2.0, Some((lo, hi)), prev);
                        let same = (x.beta - y.beta).abs() < 1e-14
                            && (x.phi_dot - y.phi_dot).abs() < 1e-14
                            && x.reorient == y.reorient;
                        assert!(same, "a {a} b {b} range ({lo}, {hi}) prev {prev}: {x:?} {y:?}");
                        reachable += usize::from(!y.reorient);
                        checked += 1;
                    }
                }
            }
        }
        assert_eq!(checked, 40 * 40 * 5 * 3);
        // Both outcomes are exercised: the direct branch and the flagged fallback.
        assert!(reachable > checked / 4 && reachable < checked * 3 / 4, "{reachable} of {checked}");
    }

    #[test]
    fn steer_picks_branches() {
        use core::f64::consts::{FRAC_PI_2, PI};
        // No range: four quadrants, phi_dot <= 0.
        let c = steer(1.0, -1.0, 2.0, None, 0.0);
        assert!((c.beta - 3.0 * PI / 4.0).abs() < 1e-15 && c.phi_dot < 0.0);
        // Range [-pi/2, pi/2]: the branch beta - pi, phi_dot flipped (eq. 43).
        let c = steer(1.0, -1.0, 2.0, Some((-FRAC_PI_2, FRAC_PI_2)), 0.0);
        assert!(
            (c.beta - -PI / 4.0).abs() < 1e-15 && (c.phi_dot - 2.0 * 2f64.sqrt()).abs() < 1e-14
        );
        // Unreachable: flagged, with the branch nearest the range.
        let c = steer(1.0, 0.0, 1.0, Some((-0.1, 0.1)), 0.0);
        assert!(c.reorient && (c.beta.abs() - FRAC_PI_2).abs() < 1e-15);
        // Standstill: hold.
        let c = steer(0.0, 0.0, 1.0, None, 0.7);
        assert_eq!((c.beta, c.phi_dot, c.reorient), (0.7, 0.0, false));
    }
}
