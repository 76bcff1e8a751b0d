//! Making the kinematic plan (`wmr_runtime::plan`) from a classified description: every
//! decision about each wheel's equation, taken once here, from the no-slip rows of
//! [`crate::constraints`]. The evaluator, the derive, `wmr generate` and the reports
//! consume the plan and re-derive nothing.

use crate::classify::Classification;
use crate::constraints::{Row, rolling, sliding};
use crate::description::{Description, KindParams, Wheel};
use nalgebra::{DMatrix, SymmetricEigen};
use wmr_runtime::plan::{
    ActuatorPlan, Branch, Condition, Equation, FOLDED_OUTPUTS, FkRow, Flip, Folded, ForwardPlan,
    Lin, Lin2, MAX_ROWS, Manoeuvre, Motion, Needs, Omega, Plan, Term, Tracking, Trig, TrigLin,
    WheelPlan, narrow, two_quadrant,
};
use wmr_runtime::{AxleCase, Constraint, RobotType, WheelKind, WheelName, WheelSpec};

/// Singular values below this fraction of the largest count as zero in the fold.
const FOLD_RANK_TOLERANCE: f64 = 1.0e-9;

/// The plan of a validated, classified description.
pub fn plan(d: &Description, class: &Classification) -> Plan {
    let mut p = Plan::EMPTY;
    p.robot_type = class.robot_type;
    p.axle = class.axle;
    p.scale = class.scale;
    p.limits = d.limits;
    p.omega = omega_rule(d, class);
    p.tracking = tracking(class);
    // On the axle, the origin moves only along the axle's rolling direction (eq. 11).
    p.rolling_direction = match (class.axle, &class.skid, class.constraint_wheel) {
        (AxleCase::OnAxle, Some(axle), _) => Some(axle.beta + std::f64::consts::FRAC_PI_2),
        (AxleCase::OnAxle, None, Some(i)) => Some(d.wheels[i].beta + std::f64::consts::FRAC_PI_2),
        _ => None,
    };
    p.wheel_count = d.wheels.len().min(wmr_runtime::MAX_WHEELS) as u8;
    for (slot, w) in p.wheels.iter_mut().zip(&d.wheels) {
        let motion = clean_motion(motion(w, class, &p.omega));
        *slot = WheelPlan {
            name: WheelName::new(&w.name),
            spec: spec(w),
            motion,
            // The acceleration level: the same forms, differentiated (eqs. 10, 17-20).
            derivative: motion.derivative(),
            equations: equations(w, class),
            actuator: actuator(w),
        };
    }
    p.forward = forward(d, class);
    p.skid_steer = class.skid.is_some();
    p.flip = flip_rule(&p);
    p
}

/// Who decides the flips: the robot where two or more wheels may take either branch
/// (no range, or one of a half turn or more), so that they never turn opposite ways
/// near a quarter turn (allwpilib #5313); each wheel otherwise.
fn flip_rule(p: &Plan) -> Flip {
    let may_flip = p
        .wheels()
        .iter()
        .filter(|w| matches!(w.motion, Motion::Orientable { branch, .. } if branch.may_flip()))
        .count();
    if may_flip >= 2 { Flip::Robot } else { Flip::PerWheel }
}

/// The conversions of a wheel's motors and encoders (the description's `actuator`):
/// a drive where the wheel is driven, a steering axis where it steers or is a castor
/// (whose angle is always sensed).
fn actuator(w: &Wheel) -> ActuatorPlan {
    let (drive, coupling) = w.actuator.drive_conversion();
    let (steer, zero) = w.actuator.steer_conversion();
    let steers = matches!(w.kind(), WheelKind::Orientable | WheelKind::Castor);
    ActuatorPlan {
        drive: if w.driven { drive } else { 0.0 },
        coupling: if w.driven && steers { coupling } else { 0.0 },
        steer: if steers { steer } else { 0.0 },
        zero: if steers { zero } else { 0.0 },
    }
}

/// What the loop needs of a wheel.
fn spec(w: &Wheel) -> WheelSpec<f64> {
    WheelSpec {
        kind: w.kind(),
        driven: w.driven,
        steered: w.steering_actuated(),
        steering_range: match w.params {
            KindParams::Orientable { steering_range } => steering_range,
            _ => None,
        },
        initial_angle: w.beta,
        position: (w.x, w.y),
    }
}

/// Coefficients at rounding level next to the largest of their form are zero in exact
/// arithmetic (cos(pi/2) = 6e-17 and its products): zero them here, once, so that the
/// evaluator and the printed code compute with the same numbers (and the printed code
/// drops the terms: LLVM may not fold `x * 0.0` under IEEE).
const ROUNDING: f64 = 1.0e-15;

fn clean_lin(l: Lin) -> Lin {
    let top = l.u.abs().max(l.v.abs()).max(l.w.abs());
    let c = |x: f64| if x.abs() <= ROUNDING * top { 0.0 } else { x };
    Lin { u: c(l.u), v: c(l.v), w: c(l.w) }
}

fn clean_trig_lin(l: TrigLin) -> TrigLin {
    let all = [l.u, l.v, l.w];
    let top = all.iter().flat_map(|t| [t.k, t.s, t.c]).fold(0.0, |m: f64, x| m.max(x.abs()));
    let c = |x: f64| if x.abs() <= ROUNDING * top { 0.0 } else { x };
    let t = |t: Trig| Trig { k: c(t.k), s: c(t.s), c: c(t.c) };
    TrigLin { u: t(l.u), v: t(l.v), w: t(l.w) }
}

fn clean_motion(m: Motion) -> Motion {
    match m {
        Motion::Fixed { phi } => Motion::Fixed { phi: clean_lin(phi) },
        Motion::Swedish { forms } => {
            Motion::Swedish { forms: Lin2::new(clean_lin(forms.form(0)), clean_lin(forms.form(1))) }
        }
        Motion::Orientable { forms, inv_radius, branch } => Motion::Orientable {
            forms: Lin2::new(clean_lin(forms.form(0)), clean_lin(forms.form(1))),
            inv_radius,
            branch,
        },
        Motion::Castor { beta_dot, phi } => {
            Motion::Castor { beta_dot: clean_trig_lin(beta_dot), phi: clean_trig_lin(phi) }
        }
    }
}

/// Where omega comes from: eq. (12) off the fixed axle, eq. (11) on it, else given.
fn omega_rule(d: &Description, class: &Classification) -> Omega {
    // The sliding row that constrains the robot: a fixed wheel's, or a skid-steer
    // base's virtual axle.
    let (constraint, [r0, r1, r2]) = match (&class.skid, class.constraint_wheel) {
        (Some(axle), _) => (Constraint::SkidAxle, axle.sliding),
        (None, Some(i)) => {
            let w = &d.wheels[i];
            (Constraint::Wheel(WheelName::new(&w.name)), sliding(w.x, w.y, w.beta))
        }
        (None, None) => return Omega::Given,
    };
    match class.axle {
        // Eq. (12): r0 u + r1 v + r2 w = 0 with r2 = l sin(beta - alpha) != 0.
        AxleCase::OffAxle => Omega::Completed {
            constraint,
            form: clean_lin(Lin { u: -r0 / r2, v: -r1 / r2, w: 0.0 }),
            inv_scale: 1.0 / class.scale,
        },
        AxleCase::OnAxle => {
            Omega::OnAxle { constraint, lateral: clean_lin(Lin { u: r0, v: r1, w: 0.0 }) }
        }
        AxleCase::NoFixedWheel => Omega::Given,
    }
}

/// A fixed wheel's rolling row: the no-slip row, or a skid-steer base's ICR row.
fn fixed_rolling(w: &Wheel, class: &Classification) -> Row {
    match &class.skid {
        Some(axle) => axle.rolling(w),
        None => rolling(w.x, w.y, w.beta),
    }
}

/// A row times a factor, as a linear form.
fn lin(r: Row, k: f64) -> Lin {
    Lin { u: r[0] * k, v: r[1] * k, w: r[2] * k }
}

/// The form with omega substituted where the fixed wheels fix it (eq. 12): the paper's
/// f_k coefficients of (13)-(16).
fn substitute(l: Lin, omega: &Omega) -> Lin {
    match omega {
        Omega::Completed { form, .. } => {
            Lin { u: l.u + l.w * form.u, v: l.v + l.w * form.v, w: 0.0 }
        }
        _ => l,
    }
}

/// How the wheel's motion follows from the body velocity (eqs. 7-20).
fn motion(w: &Wheel, class: &Classification, omega: &Omega) -> Motion {
    let (x, y, r) = (w.x, w.y, w.radius);
    match w.params {
        // Eq. (10) with beta constant: phi_dot = -rolling . eta / r (the ICR row of a
        // skid-steer base).
        KindParams::Fixed => {
            Motion::Fixed { phi: substitute(lin(fixed_rolling(w, class), -1.0 / r), omega) }
        }
        KindParams::Swedish { gamma, roller_radius } => {
            let sg = gamma.sin();
            // Eq. (19), from the first row of (3).
            let phi = substitute(lin(sliding(x, y, w.beta + gamma), -1.0 / (r * sg)), omega);
            // Eq. (20) (with the roller radius, where the paper prints r).
            let roller = substitute(lin(sliding(x, y, w.beta), 1.0 / (roller_radius * sg)), omega);
            Motion::Swedish { forms: Lin2::new(phi, roller) }
        }
        KindParams::Orientable { steering_range } => {
            // Eq. (7): the contact point moves at (-a, b) in R.
            let a = substitute(Lin { u: -1.0, v: 0.0, w: y }, omega);
            let b = substitute(Lin { u: 0.0, v: 1.0, w: x }, omega);
            let (forms, inv_radius) = (Lin2::new(a, b), 1.0 / r);
            let Some((lo, hi)) = steering_range else {
                return Motion::Orientable { forms, inv_radius, branch: Branch::Free };
            };
            if two_quadrant((lo, hi)) {
                return Motion::Orientable { forms, inv_radius, branch: Branch::TwoQuadrant };
            }
            if narrow((lo, hi)) {
                // At most one branch is reachable, the one within a quarter turn of the
                // range's middle: (a, b) rotated by -mid, once, here.
                let mid = 0.5 * (lo + hi);
                let (sm, cm) = mid.sin_cos();
                let rot = |p: f64, q: f64| Lin {
                    u: p * a.u + q * b.u,
                    v: p * a.v + q * b.v,
                    w: p * a.w + q * b.w,
                };
                return Motion::Orientable {
                    forms: Lin2::new(rot(cm, -sm), rot(sm, cm)),
                    inv_radius,
                    branch: Branch::Narrow { lo, hi, mid, sin_mid: sm, cos_mid: cm },
                };
            }
            Motion::Orientable { forms, inv_radius, branch: Branch::Wide { lo, hi } }
        }
        KindParams::Castor { offset: d, delta, .. } => {
            let (sd, cd) = delta.sin_cos();
            let dc = d * cd;
            // cos(beta + delta) and sin(beta + delta) in sin(beta), cos(beta).
            let cos_bd = Trig { k: 0.0, s: -sd, c: cd };
            let sin_bd = Trig { k: 0.0, s: cd, c: sd };
            let scale = |t: Trig, k: f64| Trig { k: t.k * k, s: t.s * k, c: t.c * k };
            // Eq. (17): the first row of (1) solved for beta_dot.
            let beta_dot = TrigLin {
                u: scale(cos_bd, 1.0 / dc),
                v: scale(sin_bd, 1.0 / dc),
                // l sin(beta + delta - alpha) - d cos(delta)
                // = x sin(beta + delta) - y cos(beta + delta) - d cos(delta).
                w: Trig { k: -1.0, s: (x * cd + y * sd) / dc, c: (x * sd - y * cd) / dc },
            };
            // Eq. (18): phi_dot = -(-sin(beta) u + cos(beta) v + l cos(beta - alpha) w)
            // / (r cos(delta)).
            let k = -1.0 / (r * cd);
            let phi = TrigLin {
                u: Trig { k: 0.0, s: -k, c: 0.0 },
                v: Trig { k: 0.0, s: 0.0, c: k },
                w: Trig { k: 0.0, s: y * k, c: x * k },
            };
            Motion::Castor { beta_dot, phi }
        }
    }
}

/// The paper's equations that give a wheel's motion (paper sections III.D and IV).
fn equations(w: &Wheel, class: &Classification) -> &'static [Equation] {
    use Equation::*;
    let two =
        matches!(w.params, KindParams::Orientable { steering_range: Some(r) } if two_quadrant(r));
    match (w.params, class.axle) {
        (KindParams::Fixed, _) if class.skid.is_some() => &[Icr],
        (KindParams::Fixed, AxleCase::OnAxle) if class.robot_type == RobotType::Type2 => {
            &[E14, E29]
        }
        (KindParams::Fixed, AxleCase::OnAxle) => &[E14],
        (KindParams::Fixed, _) => &[E16],
        (KindParams::Orientable { .. }, AxleCase::OffAxle) if two => &[E15, E16, E43],
        (KindParams::Orientable { .. }, AxleCase::OffAxle) => &[E15, E16],
        (KindParams::Orientable { .. }, AxleCase::OnAxle) if two => &[E13, E14, E34, E35, E43],
        (KindParams::Orientable { .. }, AxleCase::OnAxle) => &[E13, E14, E34, E35],
        (KindParams::Orientable { .. }, AxleCase::NoFixedWheel)
            if class.orientable_off_origin && two =>
        {
            &[E8, E10, E43]
        }
        (KindParams::Orientable { .. }, AxleCase::NoFixedWheel) if class.orientable_off_origin => {
            &[E8, E10]
        }
        (KindParams::Orientable { .. }, AxleCase::NoFixedWheel) if two => &[E36, E37, E43],
        (KindParams::Orientable { .. }, AxleCase::NoFixedWheel) => &[E36, E37],
        (KindParams::Castor { .. }, _) => &[E17, E18],
        (KindParams::Swedish { .. }, _) => &[E19, E20],
    }
}

/// Table 4's row for the robot (paper section IV).
fn tracking(class: &Classification) -> Tracking {
    use Condition::*;
    let (references, condition, manoeuvre) = match (class.robot_type, class.axle) {
        (RobotType::Type1, _) => (3, PostureC0, Manoeuvre::Connect),
        (RobotType::Type2, AxleCase::OnAxle) => (2, ChiC0, Manoeuvre::ReorientRobot),
        (RobotType::Type2, _) => (2, PositionC0, Manoeuvre::Connect),
        (RobotType::Type4, AxleCase::OnAxle) => (2, KappaC0, Manoeuvre::ReorientWheels),
        (RobotType::Type4, _) => (2, ChiC0, Manoeuvre::ReorientWheels),
        (RobotType::Type3 | RobotType::Type5, _) if class.orientable_off_origin => {
            (3, PostureC1, Manoeuvre::ReorientWheels)
        }
        (RobotType::Type3 | RobotType::Type5, _) => (3, HeadingAndChiC0, Manoeuvre::ReorientWheels),
    };
    Tracking { references, condition, manoeuvre }
}

/// A no-slip row before projection: coefficients of (u, v, w) in the wheel's angle.
struct RawRow {
    wheel: usize,
    needs: Needs,
    coef: [Trig; 3],
    phi: f64,
    beta_dot: f64,
    /// For the fold: the row at beta = 0 and its reading term, where the row is
    /// constant or a rotation of one (driven orientable wheels).
    fold: Option<(Row, Option<(f64, Term)>)>,
}

fn constant(r: Row) -> [Trig; 3] {
    r.map(Trig::constant)
}

/// The odometry's least squares: every no-slip row of the wheels that involves only
/// read motions (unknown castor and roller motions eliminated), over the velocities the
/// fixed wheels allow.
fn forward(d: &Description, class: &Classification) -> ForwardPlan {
    let scale = class.scale;
    let mut raw: Vec<RawRow> = Vec::new();
    let mut constraints: Vec<Row> = Vec::new();
    for (i, w) in d.wheels.iter().enumerate() {
        let (x, y, r) = (w.x, w.y, w.radius);
        let idx = i as u8;
        match w.params {
            KindParams::Fixed => {
                // Its sliding row holds exactly: no reading enters it (a skid-steer
                // base's wheels skid: only its virtual axle's row holds).
                if class.skid.is_none() {
                    constraints.push(sliding(x, y, w.beta));
                }
                let ro = fixed_rolling(w, class);
                raw.push(RawRow {
                    wheel: i,
                    needs: Needs::Phi,
                    coef: constant(ro),
                    phi: -r,
                    beta_dot: 0.0,
                    fold: w.driven.then_some((ro, Some((-r, Term::Phi(idx))))),
                });
            }
            KindParams::Orientable { .. } => {
                // [cos b, sin b, x sin b - y cos b] and [-sin b, cos b, x cos b + y sin b]:
                // R(beta) times the rows at beta = 0, [1, 0, -y] and [0, 1, x]. Rotated
                // back, their right-hand sides are (r sin(beta), -r cos(beta)) phi_dot.
                let sl = [
                    Trig { k: 0.0, s: 0.0, c: 1.0 },
                    Trig { k: 0.0, s: 1.0, c: 0.0 },
                    Trig { k: 0.0, s: x, c: -y },
                ];
                let ro = [
                    Trig { k: 0.0, s: -1.0, c: 0.0 },
                    Trig { k: 0.0, s: 0.0, c: 1.0 },
                    Trig { k: 0.0, s: y, c: x },
                ];
                let driven = w.driven;
                raw.push(RawRow {
                    wheel: i,
                    needs: Needs::Nothing,
                    coef: sl,
                    phi: 0.0,
                    beta_dot: 0.0,
                    fold: driven.then_some((sliding(x, y, 0.0), Some((r, Term::SinPhi(idx))))),
                });
                raw.push(RawRow {
                    wheel: i,
                    needs: Needs::Phi,
                    coef: ro,
                    phi: -r,
                    beta_dot: 0.0,
                    fold: driven.then_some((rolling(x, y, 0.0), Some((-r, Term::CosPhi(idx))))),
                });
            }
            KindParams::Castor { offset: dd, delta, .. } => {
                let (sd, cd) = delta.sin_cos();
                let cos_bd = Trig { k: 0.0, s: -sd, c: cd };
                let sin_bd = Trig { k: 0.0, s: cd, c: sd };
                let neg = |t: Trig| Trig { k: -t.k, s: -t.s, c: -t.c };
                let comb = |p: f64, a: Trig, q: f64, b: Trig, k: f64| Trig {
                    k: p * a.k + q * b.k + k,
                    s: p * a.s + q * b.s,
                    c: p * a.c + q * b.c,
                };
                // The first row of (1): its rate beta_dot read.
                raw.push(RawRow {
                    wheel: i,
                    needs: Needs::BetaDot,
                    coef: [cos_bd, sin_bd, comb(x, sin_bd, -y, cos_bd, -dd * cd)],
                    phi: 0.0,
                    beta_dot: dd * cd,
                    fold: None,
                });
                // The second row of (1), with both rates read.
                raw.push(RawRow {
                    wheel: i,
                    needs: Needs::PhiAndBetaDot,
                    coef: [neg(sin_bd), cos_bd, comb(x, cos_bd, y, sin_bd, dd * sd)],
                    phi: -r,
                    beta_dot: -dd * sd,
                    fold: None,
                });
                // Eq. (18) with beta_dot eliminated: rolling(beta) . eta = -r cos(delta) phi.
                raw.push(RawRow {
                    wheel: i,
                    needs: Needs::PhiWithoutBetaDot,
                    coef: [
                        Trig { k: 0.0, s: -1.0, c: 0.0 },
                        Trig { k: 0.0, s: 0.0, c: 1.0 },
                        Trig { k: 0.0, s: y, c: x },
                    ],
                    phi: -r * cd,
                    beta_dot: 0.0,
                    fold: None,
                });
            }
            KindParams::Swedish { gamma, .. } => {
                // The first row of (3); the roller's rate is not read.
                let sl = sliding(x, y, w.beta + gamma);
                let k = -r * gamma.sin();
                raw.push(RawRow {
                    wheel: i,
                    needs: Needs::Phi,
                    coef: constant(sl),
                    phi: k,
                    beta_dot: 0.0,
                    fold: w.driven.then_some((sl, Some((k, Term::Phi(idx))))),
                });
            }
        }
    }

    // Each wheel's trust (`odometry_deviation`): its rows weighted by sigma_min / sigma,
    // so that the most trusted wheel's rows count as they are and the residual stays in
    // its m/s. One weight for all of a wheel's rows keeps a rotation of rows a rotation
    // (the fold below holds with weights too).
    let weights = d.odometry_weights();
    for r in &mut raw {
        let Some(q) = weights[r.wheel] else { continue };
        r.coef = r.coef.map(|t| Trig { k: q * t.k, s: q * t.s, c: q * t.c });
        r.phi *= q;
        r.beta_dot *= q;
        if let Some((row, term)) = &mut r.fold {
            *row = row.map(|x| q * x);
            if let Some((k, _)) = term {
                *k *= q;
            }
        }
    }
    if let Some(axle) = &class.skid {
        constraints.push(axle.sliding);
    }
    // The unknowns: an orthonormal basis (in u, v, w times the scale) of the velocities
    // the fixed wheels' sliding rows allow.
    let identity = vec![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let null = if constraints.is_empty() {
        identity
    } else {
        crate::classify::rank_and_null(&constraints, scale).map_or(identity, |(_, n)| n)
    };
    let dof = null.len().clamp(1, 3);
    let mut plan = ForwardPlan {
        dof: dof as u8,
        basis: [Lin::default(); 3],
        rows: [FkRow {
            wheel: 0,
            needs: Needs::Nothing,
            coef: [Trig::default(); 3],
            phi: 0.0,
            beta_dot: 0.0,
        }; MAX_ROWS],
        n_rows: 0,
        folded: None,
    };
    for (b, n) in plan.basis.iter_mut().zip(&null) {
        *b = clean_lin(Lin { u: n[0], v: n[1], w: n[2] / scale });
    }
    // A row over z: coef_k = (row_u, row_v, row_w / scale) . n_k, per Trig component.
    let project = |coef: &[Trig; 3]| -> [Trig; 3] {
        let mut out = [Trig::default(); 3];
        for (o, n) in out.iter_mut().zip(&null) {
            let f = [n[0], n[1], n[2] / scale];
            *o = Trig {
                k: coef[0].k * f[0] + coef[1].k * f[1] + coef[2].k * f[2],
                s: coef[0].s * f[0] + coef[1].s * f[1] + coef[2].s * f[2],
                c: coef[0].c * f[0] + coef[1].c * f[1] + coef[2].c * f[2],
            };
        }
        out
    };
    for (slot, r) in plan.rows.iter_mut().zip(&raw) {
        let [a, b, c] = project(&r.coef);
        let cleaned = clean_trig_lin(TrigLin { u: a, v: b, w: c });
        *slot = FkRow {
            wheel: r.wheel as u8,
            needs: r.needs,
            coef: [cleaned.u, cleaned.v, cleaned.w],
            phi: r.phi,
            beta_dot: r.beta_dot,
        };
    }
    plan.n_rows = raw.len().min(MAX_ROWS) as u8;
    plan.folded = fold(d, &raw, &null, scale);
    plan
}

/// The least squares folded to constants, for the readings every robot reads, where
/// every row those readings select is constant or a rotation of one. `None` otherwise,
/// or where the rows do not determine the velocity (the evaluator then reports it).
fn fold(d: &Description, raw: &[RawRow], null: &[[f64; 3]], scale: f64) -> Option<Folded> {
    // The rows the usual readings select.
    let selected: Vec<&RawRow> = raw
        .iter()
        .filter(|r| {
            let w = &d.wheels[r.wheel];
            let beta_dot = matches!(w.params, KindParams::Castor { steered: true, .. });
            r.needs.met(w.driven, beta_dot)
        })
        .collect();
    let rows: Vec<(Row, Option<(f64, Term)>)> =
        selected.iter().map(|r| r.fold).collect::<Option<_>>()?;
    let k = rows.len();
    let dof = null.len();
    if k == 0 || k > MAX_ROWS || dof == 0 {
        return None;
    }
    // A (k x dof): the constant rows over z.
    let a = DMatrix::<f64>::from_fn(k, dof, |i, j| {
        let r = rows[i].0;
        r[0] * null[j][0] + r[1] * null[j][1] + r[2] / scale * null[j][2]
    });
    let svd = a.clone().svd(true, true);
    let top = svd.singular_values.iter().copied().fold(0.0, f64::max);
    if svd.singular_values.iter().filter(|s| **s > FOLD_RANK_TOLERANCE * top).count() < dof {
        return None;
    }
    let pinv = svd.pseudo_inverse(FOLD_RANK_TOLERANCE * top).ok()?; // dof x k
    // The terms, and C (k x terms): row i's right-hand side is c_i times its term.
    let mut terms: Vec<Term> = Vec::new();
    let mut c = DMatrix::<f64>::zeros(k, rows.len());
    for (i, (_, t)) in rows.iter().enumerate() {
        if let Some((coef, term)) = t {
            let j = terms.iter().position(|x| x == term).unwrap_or_else(|| {
                terms.push(*term);
                terms.len() - 1
            });
            c[(i, j)] += coef;
        }
    }
    let nt = terms.len();
    let c = c.columns(0, nt).into_owned();
    // (u, v, w) = N (A+ C) t, N the basis in unscaled units.
    let n = DMatrix::<f64>::from_fn(
        3,
        dof,
        |i, j| if i == 2 { null[j][2] / scale } else { null[j][i] },
    );
    let velocity = &n * &pinv * &c;
    // Residual: (I - A A+) C t; its norm is that of Q^T C t, Q an orthonormal basis of
    // the complement of A's range (eigenvectors of the projector with eigenvalue 1).
    let proj = DMatrix::<f64>::identity(k, k) - &a * &pinv;
    let eig = SymmetricEigen::new(proj);
    let mut residual_rows: Vec<Vec<f64>> = Vec::new();
    for (idx, lambda) in eig.eigenvalues.iter().enumerate() {
        if *lambda > 0.5 {
            let q = eig.eigenvectors.column(idx);
            let row = q.transpose() * &c;
            residual_rows.push(row.iter().copied().collect());
        }
    }
    // Every field the robot reads enters a term: a driven wheel's rate, a steering angle
    // (through a driven orientable wheel's sin/cos terms; a steered castor's rate never).
    let reads_in_terms = d.wheels.iter().enumerate().all(|(i, w)| {
        let idx = i as u8;
        let rate = !w.driven || terms.iter().any(|t| t.wheel() == i);
        let angle = match w.params {
            KindParams::Orientable { .. } | KindParams::Castor { steered: false, .. } => {
                terms.contains(&Term::SinPhi(idx)) || terms.contains(&Term::CosPhi(idx))
            }
            KindParams::Castor { steered: true, .. } => false,
            _ => true,
        };
        rate && angle
    });
    let mut out = Folded {
        terms: [Term::Phi(0); MAX_ROWS],
        n_terms: nt as u8,
        reads_in_terms,
        columns: [[0.0; FOLDED_OUTPUTS]; MAX_ROWS],
        n_residual: residual_rows.len().min(MAX_ROWS) as u8,
    };
    out.terms[..nt].copy_from_slice(&terms);
    let top = velocity.iter().fold(0.0, |m: f64, x| m.max(x.abs()));
    let top_residual = residual_rows.iter().flatten().fold(0.0, |m: f64, x| m.max(x.abs()));
    for (t, column) in out.columns[..nt].iter_mut().enumerate() {
        for j in 0..3 {
            column[j] = clean(velocity[(j, t)], top);
        }
        for (slot, row) in column[3..].iter_mut().zip(&residual_rows) {
            *slot = clean(row[t], top_residual);
        }
    }
    Some(out)
}

/// Entries at rounding level of zero next to the largest (cos(pi/2) = 6e-17 and its
/// products) are zero, so that printed code drops them.
fn clean(x: f64, top: f64) -> f64 {
    if x.abs() <= 1e-15 * top { 0.0 } else { x }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_quadrant_only_for_the_half_turn_about_zero() {
        use std::f64::consts::FRAC_PI_2;
        assert!(two_quadrant((-FRAC_PI_2, FRAC_PI_2)));
        assert!(!two_quadrant((-FRAC_PI_2, FRAC_PI_2 + 0.1)));
        assert!(!two_quadrant((0.0, std::f64::consts::PI)));
    }
}
