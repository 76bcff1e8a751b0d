//! Campion's classification (paper section II.B): the type from the ranks of the
//! sliding rows, the axle case, and the adequate actuation criterion. What follows from
//! it for each wheel is the plan's ([`crate::plan`]).

use crate::constraints::{Row, SkidAxle, rolling, sliding};
use crate::description::{Description, KindParams, parallel_axles};
use crate::error::Errors;
use nalgebra::{DMatrix, SVD};
use wmr_runtime::{AxleCase, RobotType, WheelKind};

/// Convergence threshold of the SVD iterations: nalgebra's own default. A larger one
/// stops early and leaves errors far above rounding.
pub(crate) const SVD_EPS: f64 = 5.0 * f64::EPSILON;
/// Iteration bound, so that no input can make the SVD loop forever.
pub(crate) const SVD_ITERATIONS: usize = 1000;

/// Relative tolerance of the rank decisions, on rows scaled to unit size.
const RANK_TOLERANCE: f64 = 1.0e-9;

/// Everything the classification decides about a robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Classification {
    /// Campion type.
    pub robot_type: RobotType,
    /// Where the origin of R is relative to the fixed wheels' axle.
    pub axle: AxleCase,
    /// Types 3 and 5: whether some orientable wheel is off the origin (l != 0).
    /// `false` for a type 3 whose single orientable wheel is at the origin (eqs. 36, 37).
    pub orientable_off_origin: bool,
    /// The fixed wheel whose sliding row fixes omega (eq. 12) or the heading (eq. 11):
    /// the one farthest from the origin's line, for conditioning. `None` for a
    /// skid-steer base, whose constraint is its virtual axle's.
    pub constraint_wheel: Option<usize>,
    /// A skid-steer base's virtual axle (the ICR model), where the description has
    /// `skid_steer`.
    pub skid: Option<crate::constraints::SkidAxle>,
    /// Length scale of the geometry (metres), used to scale tolerances.
    pub scale: f64,
}

/// The length scale of a robot: its largest wheel distance or offset, at least 1 mm.
pub fn length_scale(d: &Description) -> f64 {
    d.wheels
        .iter()
        .map(|w| {
            let off = match w.params {
                KindParams::Castor { offset, .. } => offset.abs(),
                _ => 0.0,
            };
            w.x.hypot(w.y) + off
        })
        .fold(1.0e-3, f64::max)
}

/// A matrix of body-velocity rows, with omega scaled by the robot's size so that every
/// entry is a velocity of comparable magnitude.
fn matrix(rows: &[Row], scale: f64) -> DMatrix<f64> {
    // At least three rows so that V is complete (zero rows change nothing).
    let n = rows.len().max(3);
    DMatrix::<f64>::from_fn(n, 3, |i, j| match rows.get(i) {
        Some(r) => {
            let v = if j == 2 { r[2] / scale } else { r[j] };
            let norm = (r[0] * r[0] + r[1] * r[1] + (r[2] / scale).powi(2)).sqrt();
            if norm > 0.0 { v / norm } else { 0.0 }
        }
        None => 0.0,
    })
}

/// Rank and an orthonormal basis of the null space (in scaled coordinates).
pub(crate) fn rank_and_null(rows: &[Row], scale: f64) -> Option<(usize, Vec<[f64; 3]>)> {
    let m = matrix(rows, scale);
    if m.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let svd = SVD::try_new(m, false, true, SVD_EPS, SVD_ITERATIONS)?;
    let v_t = svd.v_t?;
    let sigma = &svd.singular_values;
    let top = sigma.iter().copied().fold(0.0, f64::max);
    let rank = sigma.iter().filter(|s| **s > RANK_TOLERANCE * top.max(1.0)).count();
    let null = (rank..3).map(|i| [v_t[(i, 0)], v_t[(i, 1)], v_t[(i, 2)]]).collect();
    Some((rank, null))
}

/// Deterministic, well-spread sample coefficients for generic configurations.
const SAMPLES: [[f64; 3]; 6] = [
    [0.7213, -0.3827, 0.5878],
    [-0.2588, 0.9239, 0.1951],
    [0.4540, 0.1564, -0.8910],
    [0.9511, 0.3090, 0.3420],
    [-0.6428, -0.7660, 0.1736],
    [0.1045, -0.5446, -0.8387],
];

/// Generic steering angles of the orientable wheels for the body velocity `eta`: each
/// wheel's sliding row annihilates eta (section 3). `None` where a wheel's contact point
/// is at the instantaneous centre of rotation (its angle is then undefined).
fn steering_for(d: &Description, eta: [f64; 3]) -> Option<Vec<f64>> {
    let [u, v, w] = eta;
    d.wheels
        .iter()
        .map(|wh| match wh.params {
            KindParams::Orientable { .. } => {
                let (a, b) = (-u + w * wh.y, v + w * wh.x);
                (a.hypot(b) > 1.0e-6 * (u.abs() + v.abs() + 1.0)).then(|| a.atan2(b))
            }
            _ => Some(wh.beta),
        })
        .collect()
}

/// Classifies a validated description, or says why it is none of the five types or is
/// under-actuated.
pub fn classify(d: &Description) -> Result<Classification, Errors> {
    let scale = length_scale(d);
    let robot_error = |message: String| {
        let (line, column) = d.wheels_at;
        Errors(vec![crate::error::Diagnostic::new(&d.file, &d.text, line, column, None, message)])
    };
    // A rejection in a sentence or two, and why in a note.
    let wheel_error = |i: usize, message: String, note: &str| -> Errors {
        let w = &d.wheels[i];
        Errors(vec![
            crate::error::Diagnostic::new(
                &d.file,
                &d.text,
                w.at.0,
                w.at.1,
                Some(format!("wheel \"{}\"", w.name)),
                message,
            )
            .with_note(note),
        ])
    };
    let failed = || {
        robot_error("the geometry is numerically degenerate (non-finite products): check the lengths and angles".to_string())
    };

    // C1f, wheel by wheel, so that a rejection can name the wheel that breaks it. A
    // skid-steer base skids by design: only its virtual axle's sliding row holds (the
    // parser checked that every wheel is fixed, on parallel axles).
    let fixed: Vec<usize> =
        (0..d.wheels.len()).filter(|&i| d.wheels[i].kind() == WheelKind::Fixed).collect();
    let skid = SkidAxle::of(d);
    let mut c1f: Vec<Row> = Vec::new();
    let mut raised_at = [None; 4]; // the fixed wheel that first brought rank C1f to 1, 2, 3
    match &skid {
        Some(axle) => c1f.push(axle.sliding),
        None => {
            for &i in &fixed {
                let w = &d.wheels[i];
                c1f.push(sliding(w.x, w.y, w.beta));
                let (r, _) = rank_and_null(&c1f, scale).ok_or_else(failed)?;
                raised_at[r].get_or_insert(i);
            }
        }
    }
    let first = fixed.first().map_or("", |&i| d.wheels[i].name.as_str());
    if let Some(i) = raised_at[3] {
        return Err(wheel_error(
            i,
            "the fixed wheels allow no motion (rank C1f = 3, m = 0); make some fixed wheels orientable or castor".to_string(),
            "with this wheel, no single point lies on every fixed wheel's axle, so the robot has no instantaneous centre of rotation",
        ));
    }
    if let Some(i) = raised_at[2] {
        // Parallel axles: the robot may be a skid-steer base, which the file can say.
        let skid_steer = match fixed.first() {
            Some(&f)
                if d.skid_steer.is_none() && parallel_axles(d.wheels[f].beta, d.wheels[i].beta) =>
            {
                "; for a skid-steer base (fixed wheels on parallel axles) add `skid_steer: {icr_factor: 1}`"
            }
            _ => "",
        };
        return Err(wheel_error(
            i,
            format!(
                "this fixed wheel's axle is not the axle of fixed wheel \"{first}\" (rank C1f = 2: none of the five types); put every fixed wheel on one common axle, or make this one orientable or castor{skid_steer}"
            ),
            "fixed wheels on two different axles pin the instantaneous centre of rotation (m = 1, s = 0): the robot could only spin about the point where the axles cross, or only translate if they are parallel",
        ));
    }
    let rank_f = if fixed.is_empty() { 0 } else { 1 };
    let (_, null_f) = rank_and_null(&c1f, scale).ok_or_else(failed)?;

    // Generic steering: the largest rank of C1* over sample velocities allowed by C1f.
    let mut best: Option<usize> = None;
    for c in SAMPLES {
        let mut eta = [0.0; 3];
        for (k, n) in null_f.iter().enumerate() {
            for j in 0..3 {
                eta[j] += c[k] * n[j];
            }
        }
        eta[2] /= scale; // back to rad/s
        let Some(betas) = steering_for(d, eta) else {
            continue;
        };
        let mut rows = c1f.clone();
        for (w, b) in d.wheels.iter().zip(&betas) {
            if w.kind() == WheelKind::Orientable {
                rows.push(sliding(w.x, w.y, *b));
            }
        }
        let (r, _) = rank_and_null(&rows, scale).ok_or_else(failed)?;
        best = Some(best.map_or(r, |b| b.max(r)));
    }
    let Some(rank_star) = best else {
        return Err(failed());
    };
    let m = 3 - rank_star as u8;
    let s = (rank_star - rank_f) as u8;
    let robot_type = match RobotType::from_degrees(m, s) {
        Some(t) => t,
        None if m == 0 => {
            return Err(robot_error(format!(
                "the wheels allow no motion (m = 0, s = {s}): no instantaneous centre of rotation is compatible with every wheel; make some fixed wheels orientable or castor"
            )));
        }
        None => {
            return Err(robot_error(format!(
                "(mobility, steerability) = ({m}, {s}) is none of Campion's five types (3,0), (2,0), (2,1), (1,1), (1,2)"
            )));
        }
    };

    actuation(d, robot_type, &c1f, skid.as_ref(), scale).map_err(|message| {
        let mut e = robot_error(message);
        let m = robot_type.mobility();
        e.0[0].note = Some(format!(
            "its mobility is m = {m}: {m} independent actuated motions determine its velocity (the adequate actuation criterion, paper section III.B)"
        ));
        e
    })?;

    let axle = if fixed.is_empty() {
        AxleCase::NoFixedWheel
    } else if c1f.iter().all(|row| row[2].abs() <= 1.0e-9 * scale) {
        AxleCase::OnAxle
    } else {
        AxleCase::OffAxle
    };
    // The first of the fixed wheels with the longest lever (ties: file order).
    let lever = |i: usize| sliding(d.wheels[i].x, d.wheels[i].y, d.wheels[i].beta)[2].abs();
    let constraint_wheel = match skid {
        Some(_) => None,
        None => fixed.iter().copied().min_by(|&a, &b| lever(b).total_cmp(&lever(a))),
    };
    let orientables: Vec<usize> =
        (0..d.wheels.len()).filter(|&i| d.wheels[i].kind() == WheelKind::Orientable).collect();
    let orientable_off_origin = orientables.len() > 1
        || orientables.iter().any(|&i| d.wheels[i].x.hypot(d.wheels[i].y) > 1.0e-9 * scale);

    Ok(Classification { robot_type, axle, orientable_off_origin, constraint_wheel, skid, scale })
}

/// The paper's adequate actuation criterion (section III.B): the actuated wheel motions
/// determine the robot velocity, i.e. they give rank m on the velocities the wheels
/// allow. Every orientable wheel's steering is actuated by construction; a castor's is
/// optional, and a passive castor adjusts itself.
fn actuation(
    d: &Description,
    t: RobotType,
    c1f: &[Row],
    skid: Option<&SkidAxle>,
    scale: f64,
) -> Result<(), String> {
    let m = t.mobility() as usize;
    let mut best = 0;
    for (k, c) in SAMPLES.iter().enumerate() {
        let (_, null_f) = rank_and_null(c1f, scale).ok_or("degenerate geometry")?;
        let mut eta = [0.0; 3];
        for (i, n) in null_f.iter().enumerate() {
            for j in 0..3 {
                eta[j] += c[i] * n[j];
            }
        }
        eta[2] /= scale;
        let Some(betas) = steering_for(d, eta) else {
            continue;
        };
        let mut constraint: Vec<Row> = c1f.to_vec();
        let mut actuated: Vec<Row> = Vec::new();
        for (w, &b) in d.wheels.iter().zip(&betas) {
            let (x, y) = (w.x, w.y);
            match w.params {
                KindParams::Fixed | KindParams::Orientable { .. } => {
                    if w.kind() == WheelKind::Orientable {
                        constraint.push(sliding(x, y, b));
                    }
                    if w.driven {
                        actuated.push(match skid {
                            Some(axle) => axle.rolling(w),
                            None => rolling(x, y, b),
                        });
                    }
                }
                KindParams::Castor { offset, delta, steered } => {
                    // A generic sensed castor angle, different for each sample.
                    let beta = w.beta + 0.9 * (k as f64 + 1.0);
                    let cd = delta.cos();
                    if steered {
                        let r = sliding(x, y, beta + delta);
                        actuated.push([r[0], r[1], r[2] - offset * cd]);
                    }
                    if w.driven {
                        actuated.push(rolling(x, y, beta));
                    }
                }
                KindParams::Swedish { gamma, .. } => {
                    if w.driven {
                        actuated.push(sliding(x, y, w.beta + gamma));
                    }
                }
            }
        }
        let (_, feasible) = rank_and_null(&constraint, scale).ok_or("degenerate geometry")?;
        // Actuated rows restricted to the feasible velocities (both in scaled units).
        let projected: Vec<Row> = actuated
            .iter()
            .map(|r| {
                let mut p = [0.0; 3];
                for (i, n) in feasible.iter().enumerate() {
                    p[i] = r[0] * n[0] + r[1] * n[1] + r[2] / scale * n[2];
                }
                p
            })
            .collect();
        let (r, _) = rank_and_null(&projected, 1.0).ok_or("degenerate geometry")?;
        best = best.max(r);
    }
    if best < m {
        return Err(format!(
            "under-actuated: a type {} robot needs {m} independent actuated wheel motions, but its driven wheels and steered castors give only {best}; set `driven: true` on more wheels (or `steered: true` on a castor)",
            t.number()
        ));
    }
    Ok(())
}
