//! The steering branch choice of a centred orientable wheel: one function per
//! [`Branch`] rule, called by generated code and by the plan evaluator alike.
//!
//! The wheel's contact point must move at (-a, b) in R (eq. 7). Every angle
//! beta = atan2(a, b) + k pi satisfies both no-slip rows, with phi_dot = -sqrt(a^2 + b^2)
//! / r for even k and its opposite for odd k (eqs. 8, 10). The rules pick k.

use crate::command::{OrientableCommand, WheelAcceleration, WheelCommand};
use crate::kinematics::MAX_WHEELS;
use crate::math::Float;
use crate::plan::Branch;

/// The command that holds the previous angle and rolls nothing: at standstill the angle
/// is undefined ([`Float::STANDSTILL`]).
#[inline(always)]
fn hold<F: Float>(previous: F) -> OrientableCommand<F> {
    OrientableCommand { beta: previous, phi_dot: F::ZERO, reorient: false }
}

/// The contact point's speed, sqrt(a^2 + b^2) (rather than hypot: a, b come from finite
/// bounded inputs, and an overflow shows as a non-finite command, which every caller
/// rejects).
#[inline(always)]
fn speed<F: Float>(a: F, b: F) -> F {
    (a * a + b * b).sqrt()
}

/// Any rule, for the evaluator.
#[inline(always)]
pub fn steer<F: Float>(
    branch: &Branch<F>,
    a: F,
    b: F,
    inv_radius: F,
    previous: F,
) -> OrientableCommand<F> {
    match *branch {
        Branch::Free => steer_free(a, b, inv_radius, previous),
        Branch::TwoQuadrant => steer_two_quadrant(a, b, inv_radius, previous),
        Branch::Narrow { lo, hi, mid, sin_mid, cos_mid } => {
            steer_narrow(a, b, inv_radius, mid, (sin_mid, cos_mid), lo, hi, previous)
        }
        Branch::Wide { lo, hi } => steer_wide(a, b, inv_radius, (lo, hi), previous),
    }
}

/// [`Branch::Free`] (no range): the branch nearest the previous angle, so that the angle
/// is continuous and a reversal rolls the wheel backwards instead of turning it by half
/// a turn (what WPILib calls optimizing a module state). Inlined always, as the other
/// rules: in the evaluator's wheel arms the compiler otherwise calls it, returning the
/// command through memory.
#[inline(always)]
pub fn steer_free<F: Float>(a: F, b: F, inv_radius: F, previous: F) -> OrientableCommand<F> {
    let n = speed(a, b);
    if n <= F::STANDSTILL {
        return hold(previous);
    }
    let (beta, phi_dot) = (a.atan2(b), -n * inv_radius);
    // Within a quarter turn of the previous angle (the usual case): k = 0.
    let d = previous - beta;
    let half = F::PI / F::from_f64(2.0);
    if d < half && d >= -half {
        return OrientableCommand { beta, phi_dot, reorient: false };
    }
    let (beta, phi_dot) = nearest(beta, phi_dot, None, previous);
    OrientableCommand { beta, phi_dot, reorient: false }
}

/// [`Branch::TwoQuadrant`], eq. (43): beta = atan(a / b), phi_dot = -sign(b) n / r.
/// Where b is so small that atan(a / b) is within the angle tolerance of +/-pi/2, both
/// ends of the range are reachable, and the sign of b is rounding noise: the branch
/// nearer the previous angle is taken (out of line, rare), as [`steer_wide`] does, so
/// that a motion along the wheel's axle never flips the wheel by half a turn.
#[inline(always)]
pub fn steer_two_quadrant<F: Float>(
    a: F,
    b: F,
    inv_radius: F,
    previous: F,
) -> OrientableCommand<F> {
    let n = speed(a, b);
    // |b| above this: atan(a / b) is the one reachable branch, and the wheel is moving
    // (|b| <= n, so n > STANDSTILL): one test for both on the common path.
    let tiny = F::ANGLE_TOLERANCE * n;
    let tiny = if tiny > F::STANDSTILL { tiny } else { F::STANDSTILL };
    if b > tiny {
        OrientableCommand { beta: (a / b).atan(), phi_dot: -(n * inv_radius), reorient: false }
    } else if b < -tiny {
        OrientableCommand { beta: (a / b).atan(), phi_dot: n * inv_radius, reorient: false }
    } else if n <= F::STANDSTILL {
        hold(previous)
    } else {
        let half = F::PI / F::from_f64(2.0);
        let (beta, phi_dot) = steer_rare(a, b, inv_radius, (-half, half), previous);
        OrientableCommand { beta, phi_dot, reorient: false }
    }
}

/// [`Branch::Narrow`], a range narrower than a half turn, where at most one branch
/// beta + k pi is reachable: the one in the half turn around the range's middle `mid`,
/// `mid + atan(a' / b')`, with phi_dot signed by b' as in eq. (43) (which is this for
/// mid = 0). `(a', b')` is (a, b) rotated by -mid, `(a cos mid - b sin mid, a sin mid +
/// b cos mid)`, already folded into the forms by the plan; `(sin_mid, cos_mid)` undoes
/// it on the rare path. One atan, no atan2 and no rounding; out of the range (or not
/// finite), the same answer as [`steer_wide`].
#[inline(always)]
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
    let n = speed(a, b);
    if n <= F::STANDSTILL {
        return hold(previous);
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

/// [`Branch::Wide`], a range of a half turn or more: the reachable branch nearest the
/// previous angle (eq. 43 is this for the range [-pi/2, pi/2]); if none is reachable,
/// the one nearest the range, flagged `reorient` (the wheel must stop and reorient).
#[inline(always)]
pub fn steer_wide<F: Float>(
    a: F,
    b: F,
    inv_radius: F,
    range: (F, F),
    previous: F,
) -> OrientableCommand<F> {
    let n = speed(a, b);
    if n <= F::STANDSTILL {
        return hold(previous);
    }
    let (beta, phi_dot) = nearest(a.atan2(b), -n * inv_radius, Some(range), previous);
    OrientableCommand { beta, phi_dot, reorient: !within(range, beta) }
}

/// [`steer_wide`] out of line and as (beta, phi_dot), returned in registers: for the
/// rare branches of the other rules (b = 0 in eq. 43, an angle out of a narrow range),
/// so that their hot branches keep the command in registers. `reorient` is
/// `!within(range, beta)`.
#[inline(never)]
pub fn steer_rare<F: Float>(a: F, b: F, inv_radius: F, range: (F, F), previous: F) -> (F, F) {
    let c = steer_wide(a, b, inv_radius, range, previous);
    (c.beta, c.phi_dot)
}

/// An orientable wheel's steering rate and rotation acceleration (eqs. 8 and 10
/// differentiated), for its contact point at (-a, b) moving at (-a_dot, b_dot) (eq. 7 at
/// the body velocity and at the body acceleration) and its velocity-level `command` (its
/// branch: phi_dot's sign). With n^2 = a^2 + b^2:
///
/// - beta_dot = (a_dot b - a b_dot) / n^2, the same on every branch beta + k pi (at
///   b = 0, eq. 43's singular point, it is -b_dot / a: finite);
/// - phi_ddot = phi_dot (a a_dot + b b_dot) / n^2, which is -(a_dot sin(beta) + b_dot
///   cos(beta)) / r on the branch;
/// - at standstill (n at most [`Float::STANDSTILL`], where the velocity level holds the
///   angle and commands phi_dot = 0) the angle stays held: beta_dot = 0 and phi_ddot =
///   -(a_dot sin(beta - mid) + b_dot cos(beta - mid)) / r, the rate at which the rolling
///   speed grows along the held direction (the projection of the contact acceleration
///   on it): finite, never NaN.
///
/// `mid` is the angle the plan rotated the forms by (a narrow range's middle, else 0).
/// The command must be the velocity level's for (a, b): its phi_dot is zero exactly
/// where that held the angle (elsewhere |phi_dot| = n / r > 0), which is the test here.
#[inline]
pub fn steer_acceleration<F: Float>(
    (a, b): (F, F),
    (a_dot, b_dot): (F, F),
    inv_radius: F,
    mid: F,
    command: &OrientableCommand<F>,
) -> WheelAcceleration<F> {
    // The velocity level's standstill decision, as it made it.
    if command.phi_dot == F::ZERO {
        return held_acceleration(a_dot, b_dot, inv_radius, command.beta - mid);
    }
    let inv = F::ONE / (a * a + b * b);
    WheelAcceleration {
        phi_ddot: command.phi_dot * (a * a_dot + b * b_dot) * inv,
        beta_dot: (a_dot * b - a * b_dot) * inv,
        beta_ddot: F::ZERO,
        roller_phi_ddot: F::ZERO,
    }
}

/// [`steer_acceleration`] at standstill, out of line (one `sin_cos`).
#[inline(never)]
fn held_acceleration<F: Float>(
    a_dot: F,
    b_dot: F,
    inv_radius: F,
    angle: F,
) -> WheelAcceleration<F> {
    let (s, c) = angle.sin_cos();
    WheelAcceleration {
        phi_ddot: -(a_dot * s + b_dot * c) * inv_radius,
        beta_dot: F::ZERO,
        beta_ddot: F::ZERO,
        roller_phi_ddot: F::ZERO,
    }
}

/// The margin of the robot-wide flip decision ([`flip_robot`]), 15 degrees: a wheel whose
/// own branch turns it by at least a quarter turn less this, and whose other branch (the
/// opposite way round, phi_dot flipped) turns it by at most a quarter turn more, is
/// undecided: its two choices differ by at most 30 degrees of steering.
pub const FLIP_MARGIN: f64 = core::f64::consts::PI / 12.0;

/// One flip decision for the whole robot (allwpilib issue #5313): near a quarter turn
/// from their commands, wheels choosing their branch one by one can turn opposite ways
/// (three modules 88 degrees clockwise, the fourth 88 degrees anticlockwise), twisting
/// the robot while they turn. `commands` are the wheels' commands as their own rules
/// chose them (the wheels whose branch is [`Branch::Free`] or [`Branch::Wide`]),
/// `previous` their previous angles, `ranges` their steering ranges.
///
/// A moving wheel (phi_dot not zero, not flagged `reorient`) is undecided when its
/// steering change d = beta - previous and the other branch's, d -/+ pi (reachable in
/// its range), are both within [`FLIP_MARGIN`] of a quarter turn. Where undecided wheels
/// would turn both ways, the robot turns them all one way: of the two senses, the one
/// whose largest steering change over the wheels is smaller (then the smaller total),
/// each undecided wheel taking its branch in that sense (beta -/+ pi, phi_dot flipped:
/// the same no-slip rows). Decided wheels keep their own branch, so wheels a degree
/// either side of their commands never swing half a turn.
#[inline]
pub fn flip_robot<F: Float>(
    commands: &mut [OrientableCommand<F>],
    previous: &[F],
    ranges: &[Option<(F, F)>],
) {
    // The common case: no two undecided wheels turn opposite ways.
    let (mut anticlockwise, mut clockwise) = (false, false);
    for ((c, &p), &r) in commands.iter().zip(previous).zip(ranges) {
        if undecided(c, p, r).is_some() {
            if c.beta > p {
                anticlockwise = true;
            } else {
                clockwise = true;
            }
        }
    }
    if anticlockwise && clockwise {
        decide_flips(commands, previous, ranges);
    }
}

/// Of an undecided wheel ([`flip_robot`]), its other branch's angle.
#[inline]
fn undecided<F: Float>(c: &OrientableCommand<F>, previous: F, range: Option<(F, F)>) -> Option<F> {
    let half = F::PI / F::from_f64(2.0);
    let margin = F::from_f64(FLIP_MARGIN);
    let d = c.beta - previous;
    if c.phi_dot == F::ZERO || c.reorient || d.abs() < half - margin {
        return None;
    }
    let other = if d > F::ZERO { c.beta - F::PI } else { c.beta + F::PI };
    let reachable = range.is_none_or(|r| within(r, other));
    ((other - previous).abs() <= half + margin && reachable).then_some(other)
}

/// [`flip_robot`] over the orientable wheels among `wheels` that may flip: those for
/// which `range_of(i)` is `Some(range)` (their steering range, if any), each about its
/// previous angle `previous(i)`. The common case (no two undecided wheels turning
/// opposite ways) is one pass over the commands in place.
#[inline]
pub fn flip_wheels<F: Float>(
    wheels: &mut [WheelCommand<F>],
    previous: impl Fn(usize) -> F,
    range_of: impl Fn(usize) -> Option<Option<(F, F)>>,
) {
    let (mut anticlockwise, mut clockwise) = (false, false);
    for (i, w) in wheels.iter().enumerate() {
        if let (WheelCommand::Orientable(c), Some(range)) = (w, range_of(i)) {
            let p = previous(i);
            if undecided(c, p, range).is_some() {
                if c.beta > p {
                    anticlockwise = true;
                } else {
                    clockwise = true;
                }
            }
        }
    }
    if anticlockwise && clockwise {
        decide_wheels(wheels, previous, range_of);
    }
}

/// The rare case of [`flip_wheels`]: the wheels that may flip gathered for
/// [`decide_flips`], and written back.
#[inline(never)]
fn decide_wheels<F: Float>(
    wheels: &mut [WheelCommand<F>],
    previous: impl Fn(usize) -> F,
    range_of: impl Fn(usize) -> Option<Option<(F, F)>>,
) {
    let rest = OrientableCommand { beta: F::ZERO, phi_dot: F::ZERO, reorient: false };
    let mut commands = [rest; MAX_WHEELS];
    let mut before = [F::ZERO; MAX_WHEELS];
    let mut ranges = [None; MAX_WHEELS];
    let mut index = [0usize; MAX_WHEELS];
    let mut k = 0;
    for (i, w) in wheels.iter().enumerate().take(MAX_WHEELS) {
        if let (WheelCommand::Orientable(c), Some(range)) = (w, range_of(i)) {
            (commands[k], before[k], ranges[k], index[k]) = (*c, previous(i), range, i);
            k += 1;
        }
    }
    decide_flips(&mut commands[..k], &before[..k], &ranges[..k]);
    for (c, &i) in commands[..k].iter().zip(&index[..k]) {
        if let Some(slot) = wheels.get_mut(i) {
            *slot = WheelCommand::Orientable(*c);
        }
    }
}

/// The robot-wide choice of [`flip_robot`], out of line (rare).
#[inline(never)]
fn decide_flips<F: Float>(
    commands: &mut [OrientableCommand<F>],
    previous: &[F],
    ranges: &[Option<(F, F)>],
) {
    // (largest change, total change) when every undecided wheel turns anticlockwise
    // (`a`) or clockwise (`c`), in one pass.
    let (mut la, mut ta, mut lc, mut tc) = (F::ZERO, F::ZERO, F::ZERO, F::ZERO);
    for ((c, &p), &r) in commands.iter().zip(previous).zip(ranges) {
        let d = (c.beta - p).abs();
        let (da, dc) = match undecided(c, p, r) {
            Some(other) if c.beta > p => (d, (other - p).abs()),
            Some(other) => ((other - p).abs(), d),
            None => (d, d),
        };
        la = if da > la { da } else { la };
        lc = if dc > lc { dc } else { lc };
        ta = ta + da;
        tc = tc + dc;
    }
    // Largest changes equal to rounding (the same angles reached two ways) tie.
    let tie = (la - lc).abs() <= F::ANGLE_TOLERANCE;
    let anticlockwise = if tie { ta <= tc } else { la < lc };
    for ((c, &p), &r) in commands.iter_mut().zip(previous).zip(ranges) {
        if (c.beta > p) != anticlockwise
            && let Some(other) = undecided(c, p, r)
        {
            *c = OrientableCommand { beta: other, phi_dot: -c.phi_dot, reorient: false };
        }
    }
}

/// Whether `beta` is in `range`, to the type's [`Float::ANGLE_TOLERANCE`].
#[inline]
pub fn within<F: Float>((lo, hi): (F, F), beta: F) -> bool {
    let eps = F::ANGLE_TOLERANCE;
    beta >= lo - eps && beta <= hi + eps
}

/// Of beta + k pi (phi_dot flipped for odd k): without a range, the one nearest the
/// previous angle; with one, the reachable one nearest it, else the one nearest the
/// range.
#[inline]
fn nearest<F: Float>(beta: F, phi_dot: F, range: Option<(F, F)>, previous: F) -> (F, F) {
    let pi = F::PI;
    // Branch indices as integers (no libm rounding).
    let idx = |x: F| floor_index(x.to_f64());
    let near = idx((previous - beta) / pi + F::from_f64(0.5));
    let angle = |k: i64| beta + F::from_f64(k as f64) * pi;
    let signed = |k: i64| if k & 1 == 1 { -phi_dot } else { phi_dot };
    let Some((lo, hi)) = range else {
        return (angle(near), signed(near));
    };
    // The nearest and its neighbours, and the first and last inside the range.
    let first_in = -idx((beta - lo) / pi); // ceil((lo - beta) / pi)
    let last_in = idx((hi - beta) / pi);
    let candidates = [near - 1, near, near + 1, first_in, last_in];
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
        return (angle(k), signed(k));
    }
    let mut nearest = (0i64, F::from_f64(f64::INFINITY));
    for &k in &candidates {
        let x = angle(k);
        let out = if lo - x > x - hi { lo - x } else { x - hi };
        if out < nearest.1 {
            nearest = (k, out);
        }
    }
    (angle(nearest.0), signed(nearest.0))
}

/// floor(x) as an integer, saturated to +/-1e6 (branch indices of any real range).
#[inline]
fn floor_index(x: f64) -> i64 {
    let x = x.clamp(-1.0e6, 1.0e6);
    let t = x as i64; // truncates toward zero; NaN gives 0
    if (t as f64) > x { t - 1 } else { t }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::{FRAC_PI_2, PI};

    /// Both no-slip rows of an orientable wheel hold for (beta, phi_dot) when its contact
    /// point moves at (-a, b) with r = 1/inv: -a cos(beta) + b sin(beta) = 0 (sliding)
    /// and a sin(beta) + b cos(beta) + r phi_dot = 0 (rolling).
    fn no_slip(a: f64, b: f64, inv: f64, c: OrientableCommand<f64>) -> bool {
        let (s, co) = c.beta.sin_cos();
        let sliding = -a * co + b * s;
        let rolling = a * s + b * co + c.phi_dot / inv;
        sliding.abs() < 1e-12 && rolling.abs() < 1e-12
    }

    #[test]
    fn narrow_is_wide() {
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
                        let y = steer_wide(a, b, 2.0, (lo, hi), prev);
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
    fn two_quadrant_is_wide_on_its_range() {
        // A grid through b = 0, and b at rounding level of either sign (a motion along
        // the axle computed with cos(pi/2) = 6e-17).
        let mut bs = [0.0; 45];
        for (j, b) in bs.iter_mut().enumerate().take(41) {
            *b = (j as f64 - 20.0) * 0.11;
        }
        bs[41..].copy_from_slice(&[6e-17, -6e-17, 1e-13, -1e-13]);
        for i in 0..41 {
            for &b in &bs {
                let a = (i as f64 - 20.0) * 0.13;
                for prev in [-1.5, 0.0, 1.2] {
                    let x = steer_two_quadrant(a, b, 2.0, prev);
                    let y = steer_wide(a, b, 2.0, (-FRAC_PI_2, FRAC_PI_2), prev);
                    assert!(
                        (x.beta - y.beta).abs() < 1e-14 && (x.phi_dot - y.phi_dot).abs() < 1e-14,
                        "a {a} b {b} prev {prev}: {x:?} {y:?}"
                    );
                    assert!(!x.reorient);
                }
            }
        }
    }

    #[test]
    fn rules_pick_branches() {
        // Range [-pi/2, pi/2]: the branch beta - pi, phi_dot flipped (eq. 43).
        let c = steer_wide(1.0, -1.0, 2.0, (-FRAC_PI_2, FRAC_PI_2), 0.0);
        assert!(
            (c.beta - -PI / 4.0).abs() < 1e-15 && (c.phi_dot - 2.0 * 2f64.sqrt()).abs() < 1e-14
        );
        // Unreachable: flagged, with the branch nearest the range.
        let c = steer_wide(1.0, 0.0, 1.0, (-0.1, 0.1), 0.0);
        assert!(c.reorient && (c.beta.abs() - FRAC_PI_2).abs() < 1e-15);
        // Standstill: hold.
        let c = steer_free(0.0, 0.0, 1.0, 0.7);
        assert_eq!((c.beta, c.phi_dot, c.reorient), (0.7, 0.0, false));
    }

    #[test]
    fn free_wheels_turn_no_more_than_a_quarter_turn() {
        // A swerve module at 135 degrees asked to roll toward -45 degrees keeps its angle
        // and rolls the other way (issue: unlimited wheels took the phi_dot <= 0 branch).
        let prev = 0.75 * PI;
        // Contact velocity along -45 degrees of the wheel plane: atan2(a, b) = -pi/4.
        let (a, b) = ((-PI / 4.0).sin(), (-PI / 4.0).cos());
        let c = steer_free(a, b, 1.0, prev);
        assert!((c.beta - prev).abs() < 1e-15 && c.phi_dot > 0.0, "{c:?}");
        assert!(no_slip(a, b, 1.0, c));
        // Over random inputs: no-slip holds, and the angle moves at most pi/2.
        let mut seed = 7u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..10_000 {
            let (a, b, prev) = (3.0 * next(), 3.0 * next(), 20.0 * next());
            let c = steer_free(a, b, 1.7, prev);
            assert!(no_slip(a, b, 1.7, c), "{a} {b} {prev}: {c:?}");
            assert!((c.beta - prev).abs() <= FRAC_PI_2 + 1e-12, "{a} {b} {prev}: {c:?}");
        }
    }
}
