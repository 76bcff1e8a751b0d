//! The C translations of the runtime helpers that generated code calls: the steering
//! rules, the robot-wide flip decision and the orientable wheel's acceleration
//! (`wmr_runtime::steer`), the omega, alpha and axle checks (`wmr_runtime::error`), the
//! least squares and its norm (`wmr_runtime::lsq`).
//! Each is a line-by-line translation of its Rust original (same operations in the same
//! order, so the same rounding), the one second form of those functions that a second
//! language makes unavoidable; the compile-and-compare tests run each against its Rust
//! original on random inputs.
//!
//! The texts are templates: `$P` is the prefix, `$U` the upper-case prefix, `$T` the
//! float type, `$f` the literal suffix (`f` for `float`), `$FLIP_MARGIN` the flip
//! decision's margin as a literal of that type, and `$sqrt(`, `$sin(`, `$cos(`,
//! `$fabs(`, `$atan2(`, `$atan(` the math functions of that type.

use std::collections::BTreeSet;

/// One helper: its name (after the prefix), the helpers it calls, and its text.
struct Helper {
    name: &'static str,
    needs: &'static [&'static str],
    text: &'static str,
}

/// Every helper, each after the ones it calls.
const HELPERS: &[Helper] = &[
    Helper {
        name: "speed",
        needs: &[],
        text: r#"/* The contact point's speed sqrt(a^2 + b^2) (eqs. 8, 10); an overflow shows as a
 * non-finite command, which the caller rejects. */
static inline $T $P_speed($T a, $T b)
{
    return $sqrt(a * a + b * b);
}
"#,
    },
    Helper {
        name: "hold",
        needs: &[],
        text: r#"/* At standstill the angle is undefined: hold the previous one, roll nothing. */
static inline $P_orientable_command $P_hold($T previous)
{
    $P_orientable_command c;
    c.beta = previous;
    c.phi_dot = 0.0$f;
    c.reorient = false;
    return c;
}
"#,
    },
    Helper {
        name: "floor_index",
        needs: &[],
        text: r#"/* floor(x) as an integer, saturated to +/-1e6 (branch indices of any real range);
 * NaN gives 0. */
static inline int64_t $P_floor_index(double x)
{
    int64_t t;
    if (isnan(x)) {
        return 0;
    }
    if (x < -1.0e6) {
        x = -1.0e6;
    }
    if (x > 1.0e6) {
        x = 1.0e6;
    }
    t = (int64_t)x;
    return ((double)t > x) ? t - 1 : t;
}
"#,
    },
    Helper {
        name: "within",
        needs: &[],
        text: r#"/* Whether beta is in [lo, hi], to the angle tolerance. */
static inline bool $P_within($T lo, $T hi, $T beta)
{
    const $T eps = $U_ANGLE_TOLERANCE;
    return beta >= lo - eps && beta <= hi + eps;
}
"#,
    },
    Helper {
        name: "nearest",
        needs: &["floor_index", "within"],
        text: r#"/* Of beta + k pi (phi_dot flipped for odd k): without a range, the one nearest the
 * previous angle; with one, the reachable one nearest it, else the one nearest the
 * range. */
static inline $P_branch $P_nearest(
    $T beta, $T phi_dot, bool ranged, $T lo, $T hi, $T previous)
{
    const $T pi = $U_PI;
    const int64_t near = $P_floor_index((double)((previous - beta) / pi + 0.5$f));
    int64_t candidates[5];
    int64_t best = 0;
    $T best_d = 0.0$f;
    bool found = false;
    $P_branch out;
    int i;
    if (!ranged) {
        out.beta = beta + ($T)near * pi;
        out.phi_dot = (near % 2 != 0) ? -phi_dot : phi_dot;
        return out;
    }
    candidates[0] = near - 1;
    candidates[1] = near;
    candidates[2] = near + 1;
    candidates[3] = -$P_floor_index((double)((beta - lo) / pi)); /* ceil((lo - beta) / pi) */
    candidates[4] = $P_floor_index((double)((hi - beta) / pi));
    for (i = 0; i < 5; ++i) {
        const $T x = beta + ($T)candidates[i] * pi;
        if ($P_within(lo, hi, x)) {
            const $T d = $fabs(x - previous);
            if (!found || d < best_d) {
                found = true;
                best = candidates[i];
                best_d = d;
            }
        }
    }
    if (!found) {
        $T nearest = ($T)INFINITY;
        for (i = 0; i < 5; ++i) {
            const $T x = beta + ($T)candidates[i] * pi;
            const $T off = (lo - x > x - hi) ? lo - x : x - hi;
            if (off < nearest) {
                best = candidates[i];
                nearest = off;
            }
        }
    }
    out.beta = beta + ($T)best * pi;
    out.phi_dot = (best % 2 != 0) ? -phi_dot : phi_dot;
    return out;
}
"#,
    },
    Helper {
        name: "steer_wide",
        needs: &["speed", "hold", "nearest", "within"],
        text: r#"/* A range of a half turn or more: the reachable branch nearest the previous angle
 * (eq. 43 is this for [-pi/2, pi/2]); if none is reachable, the one nearest the range,
 * flagged reorient (stop and reorient the wheel). */
static inline $P_orientable_command $P_steer_wide(
    $T a, $T b, $T inv_radius, $T lo, $T hi, $T previous)
{
    const $T n = $P_speed(a, b);
    $P_branch k;
    $P_orientable_command c;
    if (n <= $U_STANDSTILL) {
        return $P_hold(previous);
    }
    k = $P_nearest($atan2(a, b), -n * inv_radius, true, lo, hi, previous);
    c.beta = k.beta;
    c.phi_dot = k.phi_dot;
    c.reorient = !$P_within(lo, hi, k.beta);
    return c;
}
"#,
    },
    Helper {
        name: "steer_rare",
        needs: &["steer_wide"],
        text: r#"/* The wide rule out of line, for the rare branches of the others (b = 0 in eq. 43,
 * an angle out of a narrow range). */
$U_RARE $P_branch $P_steer_rare(
    $T a, $T b, $T inv_radius, $T lo, $T hi, $T previous)
{
    const $P_orientable_command c = $P_steer_wide(a, b, inv_radius, lo, hi, previous);
    $P_branch k;
    k.beta = c.beta;
    k.phi_dot = c.phi_dot;
    return k;
}
"#,
    },
    Helper {
        name: "steer_free",
        needs: &["speed", "hold", "nearest"],
        text: r#"/* No steering range (eqs. 8, 10): the branch nearest the previous angle, so that the
 * angle is continuous and a reversal rolls the wheel backwards. */
static inline $P_orientable_command $P_steer_free(
    $T a, $T b, $T inv_radius, $T previous)
{
    const $T n = $P_speed(a, b);
    $P_branch k;
    $P_orientable_command c;
    if (n <= $U_STANDSTILL) {
        return $P_hold(previous);
    }
    k = $P_nearest($atan2(a, b), -n * inv_radius, false, 0.0$f, 0.0$f, previous);
    c.beta = k.beta;
    c.phi_dot = k.phi_dot;
    c.reorient = false;
    return c;
}
"#,
    },
    Helper {
        name: "steer_two_quadrant",
        needs: &["speed", "hold", "steer_rare"],
        text: r#"/* Eq. (43), the range [-pi/2, pi/2]: beta = atan(a / b), phi_dot = -sign(b) n / r;
 * where |b| is within the angle tolerance of zero, the branch nearer the previous
 * angle (out of line). */
static inline $P_orientable_command $P_steer_two_quadrant(
    $T a, $T b, $T inv_radius, $T previous)
{
    const $T n = $P_speed(a, b);
    const $T scaled = $U_ANGLE_TOLERANCE * n;
    const $T tiny = (scaled > $U_STANDSTILL) ? scaled : $U_STANDSTILL;
    $P_orientable_command c;
    c.reorient = false;
    if (b > tiny) {
        c.beta = $atan(a / b);
        c.phi_dot = -(n * inv_radius);
    } else if (b < -tiny) {
        c.beta = $atan(a / b);
        c.phi_dot = n * inv_radius;
    } else if (n <= $U_STANDSTILL) {
        return $P_hold(previous);
    } else {
        const $T half = $U_PI / 2.0$f;
        const $P_branch k = $P_steer_rare(a, b, inv_radius, -half, half, previous);
        c.beta = k.beta;
        c.phi_dot = k.phi_dot;
    }
    return c;
}
"#,
    },
    Helper {
        name: "steer_narrow",
        needs: &["speed", "hold", "within", "steer_rare"],
        text: r#"/* A range narrower than a half turn: at most one branch is reachable,
 * mid + atan(a' / b') with (a', b') rotated by -mid (folded into the forms), phi_dot
 * signed by b' as in eq. (43); out of the range, the wide rule, flagged reorient. */
static inline $P_orientable_command $P_steer_narrow(
    $T a, $T b, $T inv_radius, $T mid, $T sin_mid, $T cos_mid,
    $T lo, $T hi, $T previous)
{
    const $T n = $P_speed(a, b);
    $T x;
    $P_branch k;
    $P_orientable_command c;
    if (n <= $U_STANDSTILL) {
        return $P_hold(previous);
    }
    /* b' = 0 gives mid +/- pi/2, outside a range narrower than a half turn. */
    x = mid + $atan(a / b);
    if ($P_within(lo, hi, x)) {
        const $T phi_dot = n * inv_radius;
        c.beta = x;
        c.phi_dot = (b > 0.0$f) ? -phi_dot : phi_dot;
        c.reorient = false;
        return c;
    }
    k = $P_steer_rare(
        a * cos_mid + b * sin_mid, b * cos_mid - a * sin_mid, inv_radius, lo, hi, previous);
    c.beta = k.beta;
    c.phi_dot = k.phi_dot;
    c.reorient = !$P_within(lo, hi, k.beta);
    return c;
}
"#,
    },
    Helper {
        name: "undecided",
        needs: &["within"],
        text: r#"/** The margin of the robot-wide flip decision, 15 degrees (wmr's steer::FLIP_MARGIN). */
#define $U_FLIP_MARGIN $FLIP_MARGIN

/* Of the robot-wide flip decision: whether a moving wheel (phi_dot not zero, not
 * flagged reorient) is undecided, its steering change d = beta - previous and the
 * other branch's, d -/+ pi (reachable in its range), both within the margin of a
 * quarter turn; if so, the other branch's angle into *other. */
static inline bool $P_undecided(
    $P_orientable_command c, $T previous, bool ranged, $T lo, $T hi, $T *other)
{
    const $T half = $U_PI / 2.0$f;
    const $T margin = $U_FLIP_MARGIN;
    const $T d = c.beta - previous;
    $T x;
    if (c.phi_dot == 0.0$f || c.reorient || $fabs(d) < half - margin) {
        return false;
    }
    x = (d > 0.0$f) ? c.beta - $U_PI : c.beta + $U_PI;
    if (!($fabs(x - previous) <= half + margin && (!ranged || $P_within(lo, hi, x)))) {
        return false;
    }
    *other = x;
    return true;
}
"#,
    },
    Helper {
        name: "decide_flips",
        needs: &["undecided"],
        text: r#"/* The robot-wide choice, out of line (rare): of the two senses, the one whose largest
 * steering change over the wheels is smaller (then the smaller total; largest changes
 * equal to the angle tolerance tie), each undecided wheel taking its branch in that
 * sense (beta -/+ pi, phi_dot flipped: the same no-slip rows, eqs. 8, 10). */
$U_RARE void $P_decide_flips(
    $P_orientable_command *commands, const $T *previous, const bool *ranged,
    const $T *lo, const $T *hi, int n)
{
    $T la = 0.0$f;
    $T ta = 0.0$f;
    $T lc = 0.0$f;
    $T tc = 0.0$f;
    $T other = 0.0$f;
    bool anticlockwise;
    int i;
    /* (largest change, total change) when every undecided wheel turns anticlockwise
     * (a) or clockwise (c), in one pass. */
    for (i = 0; i < n; ++i) {
        const $P_orientable_command c = commands[i];
        const $T p = previous[i];
        const $T d = $fabs(c.beta - p);
        $T da = d;
        $T dc = d;
        if ($P_undecided(c, p, ranged[i], lo[i], hi[i], &other)) {
            if (c.beta > p) {
                dc = $fabs(other - p);
            } else {
                da = $fabs(other - p);
            }
        }
        la = (da > la) ? da : la;
        lc = (dc > lc) ? dc : lc;
        ta = ta + da;
        tc = tc + dc;
    }
    anticlockwise = ($fabs(la - lc) <= $U_ANGLE_TOLERANCE) ? ta <= tc : la < lc;
    for (i = 0; i < n; ++i) {
        const $P_orientable_command c = commands[i];
        if ((c.beta > previous[i]) != anticlockwise
            && $P_undecided(c, previous[i], ranged[i], lo[i], hi[i], &other)) {
            commands[i].beta = other;
            commands[i].phi_dot = -c.phi_dot;
            commands[i].reorient = false;
        }
    }
}
"#,
    },
    Helper {
        name: "flip_robot",
        needs: &["undecided", "decide_flips"],
        text: r#"/* One flip decision for the whole robot (allwpilib issue #5313): near a quarter turn
 * from their commands, wheels choosing their branch one by one can turn opposite ways,
 * twisting the robot while they turn. commands are the n wheels' commands as their own
 * rules chose them (no range, or one of a half turn or more), previous their previous
 * angles, ranged, lo, hi their steering ranges. Where undecided wheels would turn both
 * ways, the robot turns them all one way; decided wheels keep their own branch. */
static inline void $P_flip_robot(
    $P_orientable_command *commands, const $T *previous, const bool *ranged,
    const $T *lo, const $T *hi, int n)
{
    bool anticlockwise = false;
    bool clockwise = false;
    $T other = 0.0$f;
    int i;
    /* The common case: no two undecided wheels turn opposite ways. */
    for (i = 0; i < n; ++i) {
        if ($P_undecided(commands[i], previous[i], ranged[i], lo[i], hi[i], &other)) {
            if (commands[i].beta > previous[i]) {
                anticlockwise = true;
            } else {
                clockwise = true;
            }
        }
    }
    if (anticlockwise && clockwise) {
        $P_decide_flips(commands, previous, ranged, lo, hi, n);
    }
}
"#,
    },
    Helper {
        name: "held_acceleration",
        needs: &[],
        text: r#"/* An orientable wheel's accelerations at standstill, out of line: the angle stays
 * held (beta_dot = 0) and phi_ddot = -(a_dot sin(angle) + b_dot cos(angle)) / r, the
 * rate at which the rolling speed grows along the held direction. */
$U_RARE $P_wheel_acceleration $P_held_acceleration(
    $T a_dot, $T b_dot, $T inv_radius, $T angle)
{
    const $T s = $sin(angle);
    const $T c = $cos(angle);
    $P_wheel_acceleration out;
    out.phi_ddot = -(a_dot * s + b_dot * c) * inv_radius;
    out.beta_dot = 0.0$f;
    out.beta_ddot = 0.0$f;
    out.roller_phi_ddot = 0.0$f;
    return out;
}
"#,
    },
    Helper {
        name: "steer_acceleration",
        needs: &["held_acceleration"],
        text: r#"/* An orientable wheel's steering rate and rotation acceleration (eqs. 8 and 10
 * differentiated), its contact point at (-a, b) moving at (-a_dot, b_dot) and command
 * its velocity-level command (its branch: phi_dot's sign). With n^2 = a^2 + b^2:
 * beta_dot = (a_dot b - a b_dot) / n^2, the same on every branch, and phi_ddot =
 * phi_dot (a a_dot + b b_dot) / n^2. Where the velocity level held the angle (phi_dot
 * zero exactly), the held rule, the angle measured from mid (the angle the plan rotated
 * the forms by). */
static inline $P_wheel_acceleration $P_steer_acceleration(
    $T a, $T b, $T a_dot, $T b_dot, $T inv_radius, $T mid,
    $P_orientable_command command)
{
    $P_wheel_acceleration out;
    $T inv;
    if (command.phi_dot == 0.0$f) {
        return $P_held_acceleration(a_dot, b_dot, inv_radius, command.beta - mid);
    }
    inv = 1.0$f / (a * a + b * b);
    out.phi_ddot = command.phi_dot * (a * a_dot + b * b_dot) * inv;
    out.beta_dot = (a_dot * b - a * b_dot) * inv;
    out.beta_ddot = 0.0$f;
    out.roller_phi_ddot = 0.0$f;
    return out;
}
"#,
    },
    Helper {
        name: "check_alpha",
        needs: &[],
        text: r#"/* Eq. (12) differentiated: a given alpha must agree with the one the fixed wheels
 * require, to the tolerance relative to both and to the body acceleration's size over
 * the length scale (linear). */
static inline $P_status $P_check_alpha($T given, $T required, $T linear)
{
    $T big;
    if (!isfinite(given)) {
        return $U_ERR_NON_FINITE;
    }
    big = ($fabs(required) > $fabs(given)) ? $fabs(required) : $fabs(given);
    if ($fabs(given - required) > $U_TOLERANCE * (big + linear)) {
        return $U_ERR_ALPHA_CONTRADICTS;
    }
    return $U_OK;
}
"#,
    },
    Helper {
        name: "check_lateral_acceleration",
        needs: &[],
        text: r#"/* Eq. (11) differentiated: the rate of the velocity along the fixed axle within the
 * tolerance of the body acceleration's size |a_u| + |a_v| + |omega| (|u| + |v|). */
static inline $P_status $P_check_lateral_acceleration($T lateral, $T size)
{
    if ($fabs(lateral) > $U_TOLERANCE * size) {
        return $U_ERR_LATERAL_ACCELERATION;
    }
    return $U_OK;
}
"#,
    },
    Helper {
        name: "check_omega",
        needs: &[],
        text: r#"/* Eq. (12): a given omega must agree with the one the fixed wheels require, to the
 * tolerance relative to both and to |u| + |v| over the length scale (linear). */
static inline $P_status $P_check_omega($T given, $T required, $T linear)
{
    $T big;
    if (!isfinite(given)) {
        return $U_ERR_NON_FINITE;
    }
    big = ($fabs(required) > $fabs(given)) ? $fabs(required) : $fabs(given);
    if ($fabs(given - required) > $U_TOLERANCE * (big + linear)) {
        return $U_ERR_OMEGA_CONTRADICTS;
    }
    return $U_OK;
}
"#,
    },
    Helper {
        name: "check_lateral",
        needs: &[],
        text: r#"/* Eq. (11): no velocity along the fixed axle beyond the tolerance of |u| + |v|. */
static inline $P_status $P_check_lateral($T lateral, $T speed)
{
    if ($fabs(lateral) > $U_TOLERANCE * speed) {
        return $U_ERR_LATERAL_VELOCITY;
    }
    return $U_OK;
}
"#,
    },
    Helper {
        name: "norm",
        needs: &[],
        text: r#"/* Euclidean norm; rescaled by the largest entry only where the sum of squares
 * overflows, so that huge finite values stay finite. */
static inline $T $P_norm(const $T *xs, int n)
{
    $T ss = 0.0$f;
    $T top = 0.0$f;
    int i;
    for (i = 0; i < n; ++i) {
        ss = ss + xs[i] * xs[i];
    }
    if (isfinite(ss)) {
        return $sqrt(ss);
    }
    for (i = 0; i < n; ++i) {
        const $T a = $fabs(xs[i]);
        top = (top > a) ? top : a;
    }
    if (!(isfinite(top) && top > 0.0$f)) {
        return top;
    }
    ss = 0.0$f;
    for (i = 0; i < n; ++i) {
        const $T y = xs[i] / top;
        ss = ss + y * y;
    }
    return top * $sqrt(ss);
}
"#,
    },
    Helper {
        name: "column_norm",
        needs: &[],
        text: r#"/* Norm of column j of n rows. */
static inline $T $P_column_norm($T (*rows)[3], int n, int j)
{
    $T s = 0.0$f;
    int i;
    for (i = 0; i < n; ++i) {
        s = s + rows[i][j] * rows[i][j];
    }
    return $sqrt(s);
}
"#,
    },
    Helper {
        name: "least_squares_in",
        needs: &["norm", "column_norm"],
        text: r#"/* Least squares rows . z = rhs over the first cols (1 to 3) columns, by modified
 * Gram-Schmidt with column pivoting on the augmented matrix (Bjorck): z (zero past
 * cols) and the residual's norm. A column left below the tolerance of the largest is
 * rank deficiency (SINGULAR). Overwrites rows and rhs. */
static inline $P_status $P_least_squares_in(
    $T (*rows)[3], $T *rhs, int n, int cols, $T *eta, $T *residual)
{
    int perm[3] = {0, 1, 2};
    $T r[3][3] = {{0.0$f, 0.0$f, 0.0$f}, {0.0$f, 0.0$f, 0.0$f}, {0.0$f, 0.0$f, 0.0$f}};
    $T z[3] = {0.0$f, 0.0$f, 0.0$f};
    $T y[3] = {0.0$f, 0.0$f, 0.0$f};
    $T top = 0.0$f;
    $T tol;
    int i, j, k, c, step, later;
    cols = (cols < 1) ? 1 : (cols > 3) ? 3 : cols;
    for (j = 0; j < cols; ++j) {
        const $T nj = $P_column_norm(rows, n, j);
        top = (top > nj) ? top : nj;
    }
    if (!isfinite(top)) {
        return $U_ERR_NON_FINITE;
    }
    tol = $U_TOLERANCE * top;
    for (step = 0; step < cols; ++step) {
        /* Pivot: the remaining column with the largest norm. */
        int pick = step;
        $T best = $P_column_norm(rows, n, perm[step]);
        $T d;
        for (c = step + 1; c < cols; ++c) {
            const $T nc = $P_column_norm(rows, n, perm[c]);
            if (nc > best) {
                best = nc;
                pick = c;
            }
        }
        c = perm[step];
        perm[step] = perm[pick];
        perm[pick] = c;
        /* Earlier rows of R refer to columns by position: keep them with their columns. */
        for (i = 0; i < step; ++i) {
            const $T t = r[i][step];
            r[i][step] = r[i][pick];
            r[i][pick] = t;
        }
        if (!(best > tol)) {
            return $U_ERR_SINGULAR;
        }
        j = perm[step];
        for (i = 0; i < n; ++i) {
            rows[i][j] = rows[i][j] / best;
        }
        r[step][step] = best;
        for (later = step + 1; later < cols; ++later) {
            k = perm[later];
            d = 0.0$f;
            for (i = 0; i < n; ++i) {
                d = d + rows[i][j] * rows[i][k];
            }
            for (i = 0; i < n; ++i) {
                rows[i][k] = rows[i][k] - d * rows[i][j];
            }
            r[step][later] = d;
        }
        d = 0.0$f;
        for (i = 0; i < n; ++i) {
            d = d + rows[i][j] * rhs[i];
        }
        for (i = 0; i < n; ++i) {
            rhs[i] = rhs[i] - d * rows[i][j];
        }
        z[step] = d;
    }
    /* Back substitution in pivoted order. */
    for (i = cols - 1; i >= 0; --i) {
        $T s = z[i];
        for (k = i + 1; k < cols; ++k) {
            s = s - r[i][k] * y[k];
        }
        y[i] = s / r[i][i];
    }
    eta[0] = 0.0$f;
    eta[1] = 0.0$f;
    eta[2] = 0.0$f;
    for (i = 0; i < cols; ++i) {
        eta[perm[i]] = y[i];
    }
    *residual = $P_norm(rhs, n);
    return $U_OK;
}
"#,
    },
];

/// The helpers `used` names and every helper they call, in dependency order, with the
/// template's placeholders filled.
pub(super) fn print(used: &BTreeSet<&'static str>, fill: &dyn Fn(&str) -> String) -> String {
    let mut wanted: BTreeSet<&str> = used.clone();
    // Close over the calls (a helper's needs precede it in HELPERS, so one backward pass
    // reaches every dependency).
    for h in HELPERS.iter().rev() {
        if wanted.contains(h.name) {
            wanted.extend(h.needs.iter().copied());
        }
    }
    let mut out = String::new();
    for h in HELPERS.iter().filter(|h| wanted.contains(h.name)) {
        out.push_str(&fill(h.text));
        out.push('\n');
    }
    out
}

/// Whether a helper of this name exists (the printer only asks for these).
#[cfg(test)]
pub(super) fn exists(name: &str) -> bool {
    HELPERS.iter().any(|h| h.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn needs_precede_their_users() {
        for (i, h) in HELPERS.iter().enumerate() {
            for n in h.needs {
                let at = HELPERS.iter().position(|x| x.name == *n);
                assert!(at.is_some_and(|at| at < i), "{} needs {n}", h.name);
            }
        }
    }

    /// No helper calls itself, and each calls only helpers it names as needs, which come
    /// before it: with no forward declarations, the printed C cannot recurse.
    #[test]
    fn no_recursion() {
        for (i, h) in HELPERS.iter().enumerate() {
            let body = &h.text[h.text.find('{').expect("a body")..];
            for (j, other) in HELPERS.iter().enumerate() {
                if body.contains(&format!("$P_{}(", other.name)) {
                    assert!(
                        j < i && h.needs.contains(&other.name),
                        "{} calls {}",
                        h.name,
                        other.name
                    );
                }
            }
        }
    }

    #[test]
    fn dependencies_are_printed_once_in_order() {
        let used: BTreeSet<&str> = ["steer_two_quadrant", "steer_narrow"].into_iter().collect();
        let text = print(&used, &|t| t.to_string());
        let at = |name: &str| {
            let sig = format!(" $P_{name}(");
            text.find(&sig).unwrap_or_else(|| panic!("{name} missing"))
        };
        // steer_rare calls steer_wide, which calls nearest, within, floor_index.
        let order = ["floor_index", "within", "nearest", "steer_wide", "steer_rare"];
        for pair in order.windows(2) {
            assert!(at(pair[0]) < at(pair[1]), "{pair:?}");
        }
        assert!(at("steer_rare") < at("steer_two_quadrant"));
        assert!(!text.contains("$P_steer_free("), "not asked for");
        assert!(!text.contains("$P_least_squares_in("), "not asked for");
        assert_eq!(text.matches("static inline $P_orientable_command $P_steer_wide(").count(), 1);
    }
}
