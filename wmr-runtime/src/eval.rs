//! The plan evaluator: a robot's kinematics from its [`Plan`] at run time, `no_std` and
//! without allocation. What the derive prints as straight-line code, this computes by
//! walking the same plan; the two are tested against each other and against the
//! no-slip rows on every catalogue robot.

use crate::command::{Acceleration, RobotAcceleration, WheelAcceleration};
use crate::command::{CastorCommand, FixedCommand, Odometry, Rates, SwedishCommand, WheelCommand};
use crate::error::{FkError, IkError, READINGS_TOO_LARGE, non_finite, non_finite_acceleration};
use crate::error::{check_alpha, check_lateral_acceleration, missing_alpha_message};
use crate::error::{check_lateral, check_omega, missing_omega_message};
use crate::kinematics::WheelSpec;
use crate::lsq::{least_squares_in, norm};
use crate::math::Float;
use crate::plan::Term;
use crate::plan::{Flip, Folded, ForwardPlan, MAX_ROWS, Motion, MotionDerivative, Omega, Plan};
use crate::steer::{flip_wheels, steer, steer_acceleration};
use crate::types::{Posture, Velocity, WheelKind, to_global, to_robot};

/// Omega by the plan's rule (eqs. 11, 12), from the body velocity's (u, v).
#[inline]
pub fn omega<F: Float>(plan: &Plan<F>, u: F, v: F, given: Option<F>) -> Result<F, IkError> {
    match plan.omega {
        Omega::Completed { constraint, form, inv_scale } => {
            let required = form.eval_uv(u, v);
            check_omega(constraint, given, required, (u.abs() + v.abs()) * inv_scale)
        }
        Omega::OnAxle { constraint, lateral } => {
            check_lateral(constraint, lateral.eval_uv(u, v), u.abs() + v.abs())?;
            given.ok_or_else(|| {
                IkError::MissingOmega(missing_omega_message(plan.robot_type, plan.axle))
            })
        }
        Omega::Given => given.ok_or_else(|| {
            IkError::MissingOmega(missing_omega_message(plan.robot_type, plan.axle))
        }),
    }
}

/// One wheel's command for the body velocity (u, v, w); `angle` is its previous
/// (orientable) or sensed (castor) steering angle.
#[inline]
pub fn wheel<F: Float>(motion: &Motion<F>, u: F, v: F, w: F, angle: F) -> WheelCommand<F> {
    let mut c = WheelCommand::Fixed(FixedCommand { phi_dot: F::ZERO });
    wheel_into(motion, (u, v, w), w, &angle, &mut c);
    c
}

/// [`wheel`] into `slot` (written in each kind's arm: one store of that kind's fields),
/// returning the sum of its outputs and of the angle it read (orientable and castor
/// wheels; 0 for the others), for the one finiteness test. The linear forms take omega
/// as `w_forms`: zero where the plan substituted it (eq. 12: their w coefficients are
/// zero), so that they need not wait for it; a castor's forms take `w`. The angle is
/// passed by reference so that only the arms that read it load it.
#[inline(always)]
fn wheel_into<F: Float>(
    motion: &Motion<F>,
    (u, v, w): (F, F, F),
    w_forms: F,
    angle: &F,
    slot: &mut WheelCommand<F>,
) -> F {
    match motion {
        Motion::Fixed { phi } => {
            let phi_dot = phi.eval(u, v, w_forms);
            *slot = WheelCommand::Fixed(FixedCommand { phi_dot });
            phi_dot
        }
        Motion::Swedish { forms } => {
            let [phi_dot, roller_phi_dot] = forms.eval(u, v, w_forms);
            *slot = WheelCommand::Swedish(SwedishCommand { phi_dot, roller_phi_dot });
            phi_dot + roller_phi_dot
        }
        Motion::Orientable { forms, inv_radius, branch } => {
            let angle = *angle;
            let [a, b] = forms.eval(u, v, w_forms);
            let c = steer(branch, a, b, *inv_radius, angle);
            *slot = WheelCommand::Orientable(c);
            c.phi_dot + c.beta + angle
        }
        Motion::Castor { beta_dot, phi } => {
            let angle = *angle;
            let sc = angle.sin_cos();
            let (beta_dot, phi_dot) = (beta_dot.eval(sc, u, v, w), phi.eval(sc, u, v, w));
            *slot = WheelCommand::Castor(CastorCommand { beta: angle, beta_dot, phi_dot });
            phi_dot + angle + beta_dot + angle
        }
    }
}

/// Inverse kinematics: every wheel's command for a robot velocity at a posture, into
/// `out` (one entry per wheel); `angles` holds per wheel the previous steering angle
/// (orientable) or the sensed one (castor); other entries are ignored. Where the plan
/// decides the flips for the robot ([`Flip::Robot`]), [`crate::steer::flip_robot`] does.
///
/// Not inlined: its registers are allocated for it alone, not with its caller's loop.
/// Inlined into a caller's loop it kept the body velocity on the stack, reloaded in
/// every wheel's arm, and its time moved with the caller's code (the mecanum's from 31
/// to 40 ns per call between two timing loops); the call costs 35-42 instructions and
/// saves 10-20% of the time.
#[inline(never)]
pub fn inverse_into<F: Float>(
    plan: &Plan<F>,
    posture: &Posture<F>,
    velocity: &Velocity<F>,
    angles: &[F],
    out: &mut [WheelCommand<F>],
) -> Result<Rates<F>, IkError> {
    velocity_level(plan, posture, velocity, angles, out).map(|(rates, _)| rates)
}

/// The velocity level's state the acceleration level reuses: (sin, cos) of the heading
/// and the body velocity (u, v, w).
#[derive(Clone, Copy)]
struct Body<F> {
    sin_cos: (F, F),
    u: F,
    v: F,
    w: F,
}

/// [`inverse_into`], with the body velocity.
#[inline(always)]
fn velocity_level<F: Float>(
    plan: &Plan<F>,
    posture: &Posture<F>,
    velocity: &Velocity<F>,
    angles: &[F],
    out: &mut [WheelCommand<F>],
) -> Result<(Rates<F>, Body<F>), IkError> {
    let wheels = plan.wheels();
    let n = wheels.len();
    if angles.len() < n || out.len() < n {
        return Err(IkError::AngleCount { expected: n, found: angles.len().min(out.len()) });
    }
    let sin_cos = posture.theta.sin_cos();
    let (u, v) = to_robot(sin_cos, velocity.vx, velocity.vy); // eq. (4)
    let w = omega(plan, u, v, velocity.omega)?;
    // One finiteness test for every input and output, as the derived code does: NaN and
    // infinities propagate through the sum (u carries theta, vx and vy; w a given
    // omega); the slow path names the culprit.
    let mut sum = posture.x + posture.y + u;
    if !matches!(plan.omega, Omega::Completed { .. }) {
        sum = sum + w;
    }
    // Omega for the linear forms: zero where they have it substituted (see `wheel_into`).
    let w_forms = if matches!(plan.omega, Omega::Completed { .. }) { F::ZERO } else { w };
    let body = ((u, v, w), w_forms);
    // The usual wheel counts with the loop unrolled (the count a constant): no loop
    // control, and the sum kept in a register across the wheels' dispatch.
    sum = match n {
        3 => wheels_n::<F, 3>(wheels, angles, out, body, sum),
        4 => wheels_n::<F, 4>(wheels, angles, out, body, sum),
        _ => wheels_summed(wheels, angles, out, body, sum),
    };
    if !sum.is_finite() {
        let sensed = wheels.iter().zip(angles).all(|(wp, a)| {
            !matches!(wp.spec.kind, WheelKind::Orientable | WheelKind::Castor) || a.is_finite()
        });
        return Err(non_finite(posture, velocity, sensed));
    }
    if plan.flip == Flip::Robot {
        flip(plan, angles, out);
    }
    Ok((Rates { vx: velocity.vx, vy: velocity.vy, omega: w }, Body { sin_cos, u, v, w }))
}

/// Every wheel's command into `out` ([`wheel_into`]); returns `sum` plus their totals.
#[inline(always)]
fn wheels_summed<F: Float>(
    wheels: &[crate::plan::WheelPlan<F>],
    angles: &[F],
    out: &mut [WheelCommand<F>],
    (uvw, w_forms): ((F, F, F), F),
    mut sum: F,
) -> F {
    for ((wp, angle), slot) in wheels.iter().zip(angles).zip(out.iter_mut()) {
        sum = sum + wheel_into(&wp.motion, uvw, w_forms, angle, slot);
    }
    sum
}

/// [`wheels_summed`] over the first `N` wheels (`N` at most 4), unrolled.
#[inline(always)]
fn wheels_n<F: Float, const N: usize>(
    wheels: &[crate::plan::WheelPlan<F>],
    angles: &[F],
    out: &mut [WheelCommand<F>],
    (uvw, w_forms): ((F, F, F), F),
    mut sum: F,
) -> F {
    const { assert!(N <= 4, "each! below unrolls four wheels") };
    let (Some(wheels), Some(angles), Some(out)) =
        (wheels.first_chunk::<N>(), angles.first_chunk::<N>(), out.first_chunk_mut::<N>())
    else {
        // The caller checked the lengths: not reached.
        return wheels_summed(wheels, angles, out, (uvw, w_forms), sum);
    };
    // Unrolled by hand (the compiler keeps a loop over the wheels' dispatch, the sum
    // spilled to the stack): `get` on the arrays with a constant index folds away.
    macro_rules! each {
        ($($i:literal)*) => {$(
            if let (Some(wp), Some(angle), Some(slot)) =
                (wheels.get($i), angles.get($i), out.get_mut($i))
            {
                sum = sum + wheel_into(&wp.motion, uvw, w_forms, angle, slot);
            }
        )*};
    }
    each!(0 1 2 3);
    sum
}

/// The robot-wide flip decision ([`crate::steer::flip_robot`]) over the wheels that may
/// flip.
fn flip<F: Float>(plan: &Plan<F>, angles: &[F], out: &mut [WheelCommand<F>]) {
    let wheels = plan.wheels();
    flip_wheels(
        out,
        |i| angles.get(i).copied().unwrap_or(F::ZERO),
        |i| match wheels.get(i).map(|w| &w.motion) {
            Some(Motion::Orientable { branch, .. }) if branch.may_flip() => Some(branch.range()),
            _ => None,
        },
    );
}

/// Eq. (4) differentiated: the body acceleration (u_dot, v_dot), the time derivative of
/// (u, v), from the acceleration (ax, ay) in G, the heading's (sin, cos) and the body
/// velocity: u_dot = a_u + w v, v_dot = a_v - w u, with (a_u, a_v) the acceleration in R.
#[inline]
pub fn body_acceleration<F: Float>(sin_cos: (F, F), ax: F, ay: F, u: F, v: F, w: F) -> (F, F) {
    let (au, av) = to_robot(sin_cos, ax, ay);
    (au + w * v, av - w * u)
}

/// Alpha by the plan's rule (eqs. 11, 12 differentiated), from the body velocity and
/// the body acceleration's (u_dot, v_dot): completed from the fixed wheels (a given one
/// must agree), or given, where on the fixed axle the acceleration must keep the
/// velocity along it.
#[inline]
pub fn alpha<F: Float>(
    plan: &Plan<F>,
    (u, v, w): (F, F, F),
    (ud, vd): (F, F),
    given: Option<F>,
) -> Result<F, IkError> {
    // The size of (u_dot, v_dot)'s parts, for the tolerances: at least |a_u| + |a_v|
    // and |w| (|u| + |v|).
    let size = ud.abs() + vd.abs() + w.abs() * (u.abs() + v.abs());
    let missing = || IkError::MissingAlpha(missing_alpha_message(plan.robot_type, plan.axle));
    match plan.omega {
        Omega::Completed { constraint, form, inv_scale } => {
            check_alpha(constraint, given, form.eval_uv(ud, vd), size * inv_scale)
        }
        Omega::OnAxle { constraint, lateral } => {
            check_lateral_acceleration(constraint, lateral.eval_uv(ud, vd), size)?;
            given.ok_or_else(missing)
        }
        Omega::Given => given.ok_or_else(missing),
    }
}

/// One wheel's accelerations ([`MotionDerivative`]) for the body velocity (u, v, w),
/// the body acceleration (u_dot, v_dot, w_dot) and its velocity-level `command`.
#[inline]
pub fn wheel_acceleration<F: Float>(
    derivative: &MotionDerivative<F>,
    (u, v, w): (F, F, F),
    (ud, vd, wd): (F, F, F),
    command: &WheelCommand<F>,
) -> WheelAcceleration<F> {
    let z = F::ZERO;
    match (derivative, command) {
        (MotionDerivative::Fixed { phi }, _) => {
            WheelAcceleration { phi_ddot: phi.eval(ud, vd, wd), ..WheelAcceleration::ZERO }
        }
        (MotionDerivative::Swedish { phi, roller }, _) => WheelAcceleration {
            phi_ddot: phi.eval(ud, vd, wd),
            beta_dot: z,
            beta_ddot: z,
            roller_phi_ddot: roller.eval(ud, vd, wd),
        },
        (MotionDerivative::Orientable { a, b, inv_radius, mid }, WheelCommand::Orientable(c)) => {
            steer_acceleration(
                (a.eval(u, v, w), b.eval(u, v, w)),
                (a.eval(ud, vd, wd), b.eval(ud, vd, wd)),
                *inv_radius,
                *mid,
                c,
            )
        }
        (MotionDerivative::Castor { beta_dot, beta_dot_beta, phi, phi_beta }, c) => {
            let rate = c.beta_dot().unwrap_or(z);
            let sc = c.beta().unwrap_or(z).sin_cos();
            WheelAcceleration {
                phi_ddot: phi_beta.eval(sc, u, v, w) * rate + phi.eval(sc, ud, vd, wd),
                beta_dot: rate,
                beta_ddot: beta_dot_beta.eval(sc, u, v, w) * rate + beta_dot.eval(sc, ud, vd, wd),
                roller_phi_ddot: z,
            }
        }
        // A command of another kind than its plan: not made by this evaluator.
        (MotionDerivative::Orientable { .. }, _) => WheelAcceleration::ZERO,
    }
}

/// Acceleration-level inverse kinematics: the velocity level's commands into `out` (as
/// [`inverse_into`]) and every wheel's accelerations into `accelerations` (one entry per
/// wheel), the time derivative of the velocity level along a motion with this velocity
/// and acceleration: eq. (4) differentiated for the body acceleration, alpha by eq. (12)
/// differentiated where the fixed wheels fix omega (a given alpha must agree) and the
/// lateral condition of eq. (11) differentiated on the axle, then each wheel's
/// [`MotionDerivative`]. Returns the completed velocity and acceleration. NaN and
/// infinite inputs are refused as by the velocity level.
#[allow(clippy::too_many_arguments)]
pub fn inverse_acceleration_into<F: Float>(
    plan: &Plan<F>,
    posture: &Posture<F>,
    velocity: &Velocity<F>,
    acceleration: &Acceleration<F>,
    angles: &[F],
    out: &mut [WheelCommand<F>],
    accelerations: &mut [WheelAcceleration<F>],
) -> Result<(Rates<F>, RobotAcceleration<F>), IkError> {
    let n = plan.wheels().len();
    if accelerations.len() < n {
        return Err(IkError::AngleCount { expected: n, found: accelerations.len() });
    }
    let (rates, Body { sin_cos, u, v, w }) = velocity_level(plan, posture, velocity, angles, out)?;
    let (ud, vd) = body_acceleration(sin_cos, acceleration.ax, acceleration.ay, u, v, w);
    let wd = alpha(plan, (u, v, w), (ud, vd), acceleration.alpha)?;
    // One finiteness test, as the velocity level's: u_dot and v_dot carry ax and ay (and
    // the velocity level's numbers, already finite), w_dot a given alpha.
    let mut sum = ud + vd;
    if !matches!(plan.omega, Omega::Completed { .. }) {
        sum = sum + wd;
    }
    for ((wp, c), slot) in plan.wheels().iter().zip(out.iter()).zip(accelerations.iter_mut()) {
        let a = wheel_acceleration(&wp.derivative, (u, v, w), (ud, vd, wd), c);
        sum = sum + a.total();
        *slot = a;
    }
    if !sum.is_finite() {
        return Err(non_finite_acceleration(acceleration));
    }
    let (ax, ay) = (acceleration.ax, acceleration.ay);
    Ok((rates, RobotAcceleration { ax, ay, alpha: wd }))
}

/// What is read of one wheel, for the forward kinematics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelReading<F = f64> {
    /// Measured rotation rate, where the wheel has an encoder (driven wheels do).
    pub phi_dot: Option<F>,
    /// Sensed steering angle (orientable, castor); ignored for fixed and Swedish wheels.
    pub beta: F,
    /// Measured steering rate of a castor, where sensed.
    pub beta_dot: Option<F>,
}

/// What a robot's sensors read of a wheel's motion: the rotation rate if driven, the
/// steering angle, the steering rate of a steered castor.
#[inline]
pub fn reading<F: Float>(
    spec: &crate::kinematics::WheelSpec<F>,
    c: &WheelCommand<F>,
) -> WheelReading<F> {
    WheelReading {
        phi_dot: spec.driven.then_some(c.phi_dot()),
        beta: c.beta().unwrap_or(spec.initial_angle),
        beta_dot: c.beta_dot().filter(|_| spec.steered),
    }
}

/// Forward kinematics from wheel motions given as commands, read as every robot reads
/// them (see [`reading`]): the folded plan where there is one. Inlined into its caller,
/// as the derived code's forward kinematics is: the call and the result returned through
/// memory were 24-38 instructions of it.
#[inline(always)]
pub fn forward_from<F: Float>(
    plan: &Plan<F>,
    theta: F,
    wheels: &[WheelCommand<F>],
) -> Result<Odometry<F>, FkError> {
    let specs = plan.wheels();
    let n = specs.len();
    if wheels.len() < n {
        return Err(FkError::ReadingCount { expected: n, found: wheels.len() });
    }
    let Some(folded) = &plan.forward.folded else {
        // The rows, read straight from the commands.
        let mut finite = true;
        for (i, (wp, c)) in specs.iter().zip(wheels).enumerate() {
            if c.kind() != wp.spec.kind {
                return Err(FkError::WrongKind { wheel: i });
            }
            let r = reading(&wp.spec, c);
            finite &= r.beta.is_finite()
                && r.phi_dot.is_none_or(F::is_finite)
                && r.beta_dot.is_none_or(F::is_finite);
        }
        if !theta.is_finite() {
            return Err(FkError::NonFinite("heading theta"));
        }
        if !finite {
            return Err(FkError::NonFinite("a wheel reading"));
        }
        return solve_rows(plan, theta, |i| reading(&specs[i].spec, &wheels[i]), |_| F::ONE);
    };
    // Every field a robot reads is tested, also those the fold leaves out (a castor's
    // angle on a differential drive): one sum, as the derived code tests them. Where
    // every read field enters the fold's sums, their result shows a non-finite reading.
    let sum = match n {
        3 => checked_sum_n::<F, 3>(specs, wheels, folded.reads_in_terms, theta)?,
        4 => checked_sum_n::<F, 4>(specs, wheels, folded.reads_in_terms, theta)?,
        _ => checked_sum(specs, wheels, folded.reads_in_terms, theta)?,
    };
    // Most robots leave few residual components: a small accumulator for them.
    let sums = match folded.n_residual {
        0..=1 => folded_sums::<F, 1>(folded, wheels),
        2 => folded_sums::<F, 2>(folded, wheels),
        3..=5 => folded_sums::<F, 5>(folded, wheels),
        6..=8 => folded_sums::<F, 8>(folded, wheels),
        _ => folded_sums::<F, MAX_ROWS>(folded, wheels),
    };
    let result = finish(theta, sums);
    if result.is_err() || !sum.is_finite() {
        if !theta.is_finite() {
            return Err(FkError::NonFinite("heading theta"));
        }
        let finite = |(wp, c): (&crate::plan::WheelPlan<F>, &WheelCommand<F>)| {
            read_fields(&wp.spec, c).all(F::is_finite)
        };
        if !specs.iter().zip(wheels).all(finite) {
            return Err(FkError::NonFinite("a wheel reading"));
        }
    }
    result
}

/// Every reading's kind checked against its wheel's, and (unless the fold reads every
/// field, `in_terms`) the readings summed onto `sum` for the one finiteness test.
#[inline(always)]
fn checked_sum<F: Float>(
    specs: &[crate::plan::WheelPlan<F>],
    wheels: &[WheelCommand<F>],
    in_terms: bool,
    mut sum: F,
) -> Result<F, FkError> {
    for (i, (wp, c)) in specs.iter().zip(wheels).enumerate() {
        if c.kind() != wp.spec.kind {
            return Err(FkError::WrongKind { wheel: i });
        }
        if !in_terms {
            sum = sum + read_sum(&wp.spec, c);
        }
    }
    Ok(sum)
}

/// [`checked_sum`] over the first `N` wheels: the count a constant, the loop unrolled.
#[inline(always)]
fn checked_sum_n<F: Float, const N: usize>(
    specs: &[crate::plan::WheelPlan<F>],
    wheels: &[WheelCommand<F>],
    in_terms: bool,
    sum: F,
) -> Result<F, FkError> {
    match (specs.first_chunk::<N>(), wheels.first_chunk::<N>()) {
        (Some(specs), Some(wheels)) => checked_sum(specs, wheels, in_terms, sum),
        _ => checked_sum(specs, wheels, in_terms, sum),
    }
}

/// The sum of [`read_fields`], without the iterator (the fast path's test).
#[inline]
fn read_sum<F: Float>(spec: &WheelSpec<F>, c: &WheelCommand<F>) -> F {
    let phi = if spec.driven { c.phi_dot() } else { F::ZERO };
    match c {
        WheelCommand::Fixed(_) | WheelCommand::Swedish(_) => phi,
        WheelCommand::Orientable(o) => phi + o.beta,
        WheelCommand::Castor(k) if spec.steered => phi + k.beta + k.beta_dot,
        WheelCommand::Castor(k) => phi + k.beta,
    }
}

/// The fields of a wheel's command that odometry reads: a driven wheel's rate, a
/// steering angle, a steered castor's steering rate.
#[inline]
fn read_fields<F: Float>(spec: &WheelSpec<F>, c: &WheelCommand<F>) -> impl Iterator<Item = F> {
    let phi = if spec.driven { Some(c.phi_dot()) } else { None };
    let steered_castor = spec.kind == WheelKind::Castor && spec.steered;
    let beta_dot = if steered_castor { c.beta_dot() } else { None };
    phi.into_iter().chain(c.beta()).chain(beta_dot)
}

/// Forward kinematics (odometry) from any readings at heading `theta`: least squares
/// over every no-slip row whose motions are read, inside the velocities the robot can
/// have (its fixed wheels' sliding constraint holds exactly), with the residual's norm.
pub fn forward<F: Float>(
    plan: &Plan<F>,
    theta: F,
    readings: &[WheelReading<F>],
) -> Result<Odometry<F>, FkError> {
    let n = plan.wheels().len();
    if readings.len() != n {
        return Err(FkError::ReadingCount { expected: n, found: readings.len() });
    }
    check_readings(theta, readings)?;
    solve_rows(plan, theta, |i| readings[i], |_| F::ONE)
}

/// [`forward`] with a trust per wheel: wheel `i`'s rows count with `weights[i]` (the
/// inverse of its readings' standard deviation, in 1/(m/s): a wheel known to slip
/// counts less). The fixed wheels' sliding constraint still holds exactly; the
/// residual is the weighted misfit's norm. Weights must be positive and finite.
pub fn forward_weighted<F: Float>(
    plan: &Plan<F>,
    theta: F,
    readings: &[WheelReading<F>],
    weights: &[F],
) -> Result<Odometry<F>, FkError> {
    let n = plan.wheels().len();
    if readings.len() != n || weights.len() != n {
        return Err(FkError::ReadingCount {
            expected: n,
            found: readings.len().min(weights.len()),
        });
    }
    if !weights.iter().all(|w| w.is_finite() && *w > F::ZERO) {
        return Err(FkError::NonFinite("a wheel's weight (positive and finite)"));
    }
    check_readings(theta, readings)?;
    solve_rows(plan, theta, |i| readings[i], |i| weights[i])
}

/// The least squares of the plan's rows that the readings of wheel `i`, `read(i)`,
/// select (the readings checked finite by the caller), each wheel's rows weighted by
/// `weight(i)`.
#[inline]
fn solve_rows<F: Float>(
    plan: &Plan<F>,
    theta: F,
    read: impl Fn(usize) -> WheelReading<F>,
    weight: impl Fn(usize) -> F,
) -> Result<Odometry<F>, FkError> {
    let n = plan.wheels().len();
    let fw: &ForwardPlan<F> = &plan.forward;
    let mut rows = [[F::ZERO; 3]; MAX_ROWS];
    let mut rhs = [F::ZERO; MAX_ROWS];
    let mut k = 0;
    // sin and cos of each wheel's angle once (its rows are consecutive), and only
    // where a row depends on it.
    let mut trig: (usize, (F, F)) = (usize::MAX, (F::ZERO, F::ONE));
    for row in &fw.rows[..usize::from(fw.n_rows).min(MAX_ROWS)] {
        let i = usize::from(row.wheel).min(n.saturating_sub(1));
        let r = read(i);
        if !row.needs.met(r.phi_dot.is_some(), r.beta_dot.is_some()) {
            continue;
        }
        if trig.0 != i && !row.coef.iter().all(|t| t.is_constant()) {
            trig = (i, r.beta.sin_cos());
        }
        let (s, c) = trig.1;
        let q = weight(i);
        rows[k] =
            [q * row.coef[0].eval(s, c), q * row.coef[1].eval(s, c), q * row.coef[2].eval(s, c)];
        rhs[k] = q
            * (row.phi * r.phi_dot.unwrap_or(F::ZERO)
                + row.beta_dot * r.beta_dot.unwrap_or(F::ZERO));
        k += 1;
    }
    let dof = usize::from(fw.dof);
    let (z, residual) = least_squares_in(&mut rows[..k], &mut rhs[..k], dof)?;
    let b = &fw.basis;
    let comb = |part: fn(&crate::plan::Lin<F>) -> F| {
        part(&b[0]) * z[0] + part(&b[1]) * z[1] + part(&b[2]) * z[2]
    };
    finish(theta, [comb(|l| l.u), comb(|l| l.v), comb(|l| l.w), residual])
}

/// The NaN and infinity check of the readings, naming the culprit.
fn check_readings<F: Float>(theta: F, readings: &[WheelReading<F>]) -> Result<(), FkError> {
    if !theta.is_finite() {
        return Err(FkError::NonFinite("heading theta"));
    }
    let finite = |o: Option<F>| o.is_none_or(F::is_finite);
    if readings.iter().any(|r| !r.beta.is_finite() || !finite(r.phi_dot) || !finite(r.beta_dot)) {
        return Err(FkError::NonFinite("a wheel reading"));
    }
    Ok(())
}

/// (u, v, w, residual) of a folded plan: one pass over its reading terms, each term's
/// coefficients read together ([`Folded::columns`]), accumulating the velocity and the
/// residual's components (at most `R` of them). The terms of one orientable wheel come
/// in pairs: one sin_cos per wheel. A NaN or an infinity among the terms' readings
/// shows in the result, which the caller tests once.
#[inline]
fn folded_sums<F: Float, const R: usize>(folded: &Folded<F>, wheels: &[WheelCommand<F>]) -> [F; 4] {
    let nt = usize::from(folded.n_terms).min(MAX_ROWS);
    let nr = usize::from(folded.n_residual).min(R);
    let mut acc = [F::ZERO; 3];
    let mut r = [F::ZERO; R];
    let mut trig: (usize, (F, F)) = (usize::MAX, (F::ZERO, F::ONE));
    for (term, column) in folded.terms[..nt].iter().zip(&folded.columns[..nt]) {
        let i = term.wheel();
        // A term's wheel is one of the plan's, which the caller checked `wheels` holds:
        // read as zero otherwise, without a branch around the sums.
        let c = wheels.get(i);
        let phi = c.map_or(F::ZERO, |c| c.phi_dot());
        let x = match term {
            Term::Phi(_) => phi,
            Term::SinPhi(_) | Term::CosPhi(_) => {
                if trig.0 != i {
                    trig = (i, c.and_then(|c| c.beta()).unwrap_or(F::ZERO).sin_cos());
                }
                let (s, co) = trig.1;
                if matches!(term, Term::SinPhi(_)) { s * phi } else { co * phi }
            }
        };
        acc = [acc[0] + column[0] * x, acc[1] + column[1] * x, acc[2] + column[2] * x];
        // A small accumulator in full, a fixed width the compiler unrolls (components
        // past `nr` are ignored): no branch per component.
        let width = if R <= 8 { R } else { nr };
        for (rj, k) in r[..width].iter_mut().zip(&column[3..]) {
            *rj = *rj + *k * x;
        }
    }
    [acc[0], acc[1], acc[2], norm(&r[..nr])]
}

/// The velocity in G from (u, v, w) at `theta`, refused where finite readings overflowed.
fn finish<F: Float>(theta: F, [u, v, w, residual]: [F; 4]) -> Result<Odometry<F>, FkError> {
    let (vx, vy) = to_global(theta.sin_cos(), u, v);
    let velocity = Rates { vx, vy, omega: w };
    if !(vx + vy + w + residual).is_finite() {
        return Err(FkError::NonFinite(READINGS_TOO_LARGE));
    }
    Ok(Odometry { velocity, residual })
}

/// Motor set-points of a wheel command (the plan's [`crate::plan::ActuatorPlan`]):
/// `steering_rate` is the wheel's steering rate (rad/s) for the coupling of a coaxial
/// module; a castor's own `beta_dot` is used for it.
#[inline]
pub fn motor<F: Float>(
    actuator: &crate::plan::ActuatorPlan<F>,
    command: &WheelCommand<F>,
    steering_rate: F,
) -> crate::command::Motor<F> {
    let rate = command.beta_dot().unwrap_or(steering_rate);
    let beta = command.beta().unwrap_or(actuator.zero);
    crate::command::Motor {
        drive: actuator.drive * (command.phi_dot() - actuator.coupling * rate),
        steer: actuator.steer * (beta - actuator.zero),
        steer_rate: actuator.steer * rate,
    }
}

/// The wheel readings (the forward kinematics' input shape, `like` gives the kind and
/// the fixed angle) of a wheel's encoder values: the inverse of [`motor`]. Where the
/// wheel has no drive motor, its rotation rate reads zero; with no steering axis, its
/// angle is `like`'s.
#[inline]
pub fn reading_of_motor<F: Float>(
    actuator: &crate::plan::ActuatorPlan<F>,
    encoders: &crate::command::Motor<F>,
    like: WheelCommand<F>,
) -> WheelCommand<F> {
    let a = actuator;
    let (beta, rate) = if a.steer != F::ZERO {
        (a.zero + encoders.steer / a.steer, encoders.steer_rate / a.steer)
    } else {
        (like.beta().unwrap_or(F::ZERO), F::ZERO)
    };
    let phi =
        if a.drive != F::ZERO { encoders.drive / a.drive + a.coupling * rate } else { F::ZERO };
    match like {
        WheelCommand::Fixed(_) => WheelCommand::Fixed(FixedCommand { phi_dot: phi }),
        WheelCommand::Swedish(_) => {
            WheelCommand::Swedish(SwedishCommand { phi_dot: phi, roller_phi_dot: F::ZERO })
        }
        WheelCommand::Orientable(_) => {
            WheelCommand::Orientable(crate::command::OrientableCommand {
                beta,
                phi_dot: phi,
                reorient: false,
            })
        }
        WheelCommand::Castor(_) => {
            WheelCommand::Castor(CastorCommand { beta, beta_dot: rate, phi_dot: phi })
        }
    }
}
