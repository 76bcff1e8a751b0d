//! Helpers shared by the integration tests: the catalogue, admissible velocities, and
//! the no-slip check against the constraint rows (the ground truth).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use wmr::model::constraints::{Motion, residual_scale, residuals, skid_residuals};
use wmr::model::{KindParams, Model, Solution};
use wmr::{AxleCase, Posture, Velocity, WheelCommand};

/// Every description in `robots/` and `tests/robots/` (unusual geometries kept for the
/// tests), sorted by file name within each.
pub fn catalogue() -> Vec<(PathBuf, Model)> {
    let root = repo_root();
    let mut out = Vec::new();
    for dir in ["robots", "tests/robots"] {
        let mut files: Vec<PathBuf> = std::fs::read_dir(root.join(dir))
            .expect("the description folders exist")
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
            .collect();
        files.sort();
        for p in files {
            let m = Model::load(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            out.push((p, m));
        }
    }
    out
}

/// The repository's root: the folder of the crate running the test, or the first of its
/// parents that holds `robots/` (the command line's tests run from `wmr-cli/`).
pub fn repo_root() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    here.ancestors().find(|p| p.join("robots").is_dir()).unwrap_or(here).to_path_buf()
}

/// An admissible velocity for the model, from three free numbers: the full velocity for
/// full maneuverability, (vx, vy) with omega left to complete off axle, and a velocity
/// along the rolling direction with a free omega on axle.
pub fn admissible(model: &Model, theta: f64, a: f64, b: f64, w: f64) -> Velocity {
    match (model.class.axle, model.rolling_direction()) {
        (AxleCase::OnAxle, Some(dir)) => {
            // In R, the velocity must be along the rolling direction (eq. 11).
            let (u, v) = (a * dir.cos(), a * dir.sin());
            let (s, co) = theta.sin_cos();
            Velocity::new(u * co - v * s, u * s + v * co, w)
        }
        (AxleCase::OffAxle, _) => Velocity::linear(a, b),
        _ => Velocity::new(a, b, w),
    }
}

/// The body velocity (u, v, w) of a solution, computed here from its G velocity (eq. 4).
pub fn body(solution: &Solution, theta: f64) -> [f64; 3] {
    let v = solution.velocity;
    let (s, c) = theta.sin_cos();
    [v.vx * c + v.vy * s, -v.vx * s + v.vy * c, v.omega]
}

/// Largest relative no-slip residual over every wheel's two equations (eqs. 1-3).
pub fn worst_residual(model: &Model, solution: &Solution, theta: f64) -> f64 {
    let commands: Vec<WheelCommand> = solution.wheels.iter().map(|w| w.command).collect();
    no_slip(model, &commands, body(solution, theta))
}

/// Largest relative no-slip residual of wheel commands for a body velocity (u, v, w).
pub fn no_slip(model: &Model, commands: &[WheelCommand], eta: [f64; 3]) -> f64 {
    // A skid-steer base's ground truth is its ICR model, whose wheels skid by design.
    if let Some(axle) = &model.class.skid {
        return model
            .description
            .wheels
            .iter()
            .zip(commands)
            .map(|(w, c)| {
                let [r1, r2] = skid_residuals(axle, w, eta, c.phi_dot());
                let scale = eta[0].abs()
                    + eta[1].abs()
                    + w.x.hypot(w.y) * axle.icr_factor * eta[2].abs()
                    + w.radius * c.phi_dot().abs();
                r1.abs().max(r2.abs()) / scale.max(1e-300)
            })
            .fold(0.0, f64::max);
    }
    model
        .description
        .wheels
        .iter()
        .zip(commands)
        .map(|(w, c)| {
            let m = Motion {
                phi_dot: c.phi_dot(),
                beta: c.beta().unwrap_or(w.beta),
                beta_dot: c.beta_dot().unwrap_or(0.0),
                roller_phi_dot: c.roller_phi_dot().unwrap_or(0.0),
            };
            let [r1, r2] = residuals(w, eta, &m);
            r1.abs().max(r2.abs()) / residual_scale(w, eta, &m).max(1e-300)
        })
        .fold(0.0, f64::max)
}

/// A heading from which a restricted robot moves forward along a path of tangent `chi`
/// (its fixed wheels' rolling direction, pointing away from them toward the origin);
/// theta_ref itself for full maneuverability.
pub fn start_heading(m: &Model, s: &wmr::Sample) -> f64 {
    if m.class.robot_type.full_maneuverability() {
        return s.theta;
    }
    // The fixed wheels' axle: its direction, and its middle (for a skid-steer base, the
    // virtual axle through the mean of the wheels).
    let fixed: Vec<_> =
        m.description.wheels.iter().filter(|w| w.params == KindParams::Fixed).collect();
    let c = &m.description.wheels[m.class.constraint_wheel.unwrap_or(0)];
    let (mx, my) = match &m.class.skid {
        Some(_) => {
            let n = fixed.len() as f64;
            (fixed.iter().map(|w| w.x).sum::<f64>() / n, fixed.iter().map(|w| w.y).sum::<f64>() / n)
        }
        None => (c.x, c.y),
    };
    let d = c.beta + std::f64::consts::FRAC_PI_2;
    let toward = d.cos() * mx + d.sin() * my;
    s.chi - if toward > 0.0 { d + std::f64::consts::PI } else { d }
}

/// Random sensed angles: castors get the given angle, others keep the initial ones.
pub fn angles(model: &Model, castor: f64) -> Vec<f64> {
    model
        .description
        .wheels
        .iter()
        .map(|w| match w.params {
            KindParams::Castor { .. } => castor,
            _ => w.beta,
        })
        .collect()
}

/// A posture from three numbers.
pub fn posture(x: f64, y: f64, theta: f64) -> Posture {
    Posture::new(x, y, theta)
}
