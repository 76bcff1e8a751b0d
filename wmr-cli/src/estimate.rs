//! `wmr simulate --estimator`: the pose estimator the plant localizes by (encoders,
//! gyro, late fixes), and `wmr calibrate`: wheel radii and geometry scale from a logged
//! run.

use crate::args::RunArgs;
use wmr::model::Model;
use wmr::{Estimator, Heading, Posture};
use wmr_sim::calibrate::{Log, calibrate as fit};
use wmr_sim::sim::{FixSensor, HISTORY, Sensors};

/// The estimator options of a run, checked.
#[derive(clap::Args, Clone)]
pub struct EstimatorArgs {
    /// Localize by the pose estimator (encoders through the forward kinematics, and the
    /// gyro and fixes below): the controller sees its estimate; the summary adds its
    /// error against the true posture.
    #[arg(long)]
    pub estimator: bool,
    /// A gyro reading the heading with this white noise (rad), fused with the wheels.
    #[arg(long)]
    pub gyro_noise: Option<f64>,
    /// Absolute position fixes per second.
    #[arg(long)]
    pub fix_rate: Option<f64>,
    /// Deviation of a fix's x and y (m).
    #[arg(long)]
    pub fix_noise: Option<f64>,
    /// Deviation of a fix's heading (rad); without it fixes give the position only.
    #[arg(long)]
    pub fix_heading_noise: Option<f64>,
    /// Delay between measuring a fix and its arrival (s); applied at its time.
    #[arg(long, default_value_t = 0.0)]
    pub fix_latency: f64,
}

fn non_negative(x: f64, what: &str) -> Result<f64, String> {
    if x.is_finite() && x >= 0.0 {
        Ok(x)
    } else {
        Err(format!("error: {what} must be zero or positive, found {x}"))
    }
}

/// The estimator and its sensors, where `--estimator` asks for them.
pub fn estimator(
    run: &RunArgs,
    e: &EstimatorArgs,
) -> Result<Option<(Estimator<f64, HISTORY>, Sensors)>, String> {
    let any = e.gyro_noise.is_some()
        || e.fix_rate.is_some()
        || e.fix_noise.is_some()
        || e.fix_heading_noise.is_some()
        || e.fix_latency != 0.0;
    if !e.estimator {
        if any {
            return Err("error: --gyro-noise and --fix-* need --estimator".into());
        }
        return Ok(None);
    }
    if run.odometry {
        return Err("error: --odometry and --estimator both localize: choose one".into());
    }
    let encoder = run.encoder_noise.unwrap_or(0.0);
    let mut est = Estimator::new(run.start.unwrap_or(Posture::new(0.0, 0.0, 0.0)), 0.0)
        .with_wheel_noise(encoder)
        .and_then(|x| x.with_steering_noise(encoder))
        .map_err(|x| format!("error: {x}"))?;
    let gyro = e.gyro_noise.map(|g| non_negative(g, "--gyro-noise")).transpose()?;
    let heading = match gyro {
        Some(s) if s > 0.0 => Heading::Fused { sigma: s },
        Some(_) => Heading::Gyro { sigma: 0.0 },
        None => Heading::Wheels,
    };
    est = est.with_heading(heading, None).map_err(|x| format!("error: {x}"))?;
    let fixes = match (e.fix_rate, e.fix_noise) {
        (None, None) if e.fix_heading_noise.is_none() && e.fix_latency == 0.0 => None,
        (Some(rate), Some(noise)) => {
            if !(rate.is_finite() && rate > 0.0) {
                return Err(format!("error: --fix-rate must be positive, found {rate}"));
            }
            if !(noise.is_finite() && noise > 0.0) {
                return Err(format!("error: --fix-noise must be positive, found {noise}"));
            }
            let latency = non_negative(e.fix_latency, "--fix-latency")?;
            let held = (HISTORY - 2) as f64 * run.dt;
            if latency > held {
                return Err(format!(
                    "error: --fix-latency {latency} s is longer than the estimator's history of {HISTORY} steps at --dt {} s ({held} s): lower it or raise --dt",
                    run.dt
                ));
            }
            let sigma_theta = e
                .fix_heading_noise
                .map(|s| {
                    if s.is_finite() && s > 0.0 {
                        Ok(s)
                    } else {
                        Err(format!("error: --fix-heading-noise must be positive, found {s}"))
                    }
                })
                .transpose()?;
            est =
                est.with_max_latency(latency + 2.0 * run.dt).map_err(|x| format!("error: {x}"))?;
            Some(FixSensor { rate, sigma_xy: noise, sigma_theta, latency })
        }
        _ => return Err("error: fixes need both --fix-rate HZ and --fix-noise S".into()),
    };
    let sensors = Sensors { seed: run.noise.unwrap_or(0), gyro, fixes };
    Ok(Some((est, sensors)))
}

/// `wmr calibrate`: the wheel radii and the geometry scale that make the logged wheel
/// readings reproduce the logged postures.
pub fn calibrate(model: &Model, log: &str, window: f64) -> Result<String, String> {
    let text =
        std::fs::read_to_string(log).map_err(|e| format!("error: cannot read {log}: {e}"))?;
    let log = Log::parse(model, &text).map_err(|e| format!("error: {log}: {e}"))?;
    // A skid-steer base turns by the lever CHI b / 2 alone (its virtual axle through the
    // wheels' centre), so its track and icr_factor cannot be told apart: the one scale
    // fitted is CHI's.
    let skid = model.description.skid_steer.map(|s| s.icr_factor);
    let build = |k: f64| match skid {
        Some(chi) => with_icr_factor(model, chi * k),
        None => scaled(model, k),
    };
    let c = fit(&log, window, build).map_err(|e| format!("error: {e}"))?;
    use std::fmt::Write as _;
    let mut out = format!(
        "{}: {} samples over {:.3} s, fitted on {:.1} s windows ({} by {})\n",
        model.description.name,
        log.len(),
        log.duration(),
        window,
        c.windows,
        if log.has_position() { "absolute fixes" } else { "gyro heading" }
    );
    let _ = writeln!(out, "{:<16} {:>10} {:>10} {:>9}", "wheel", "radius", "corrected", "factor");
    for (i, w) in model.description.wheels.iter().enumerate() {
        if !w.driven {
            continue;
        }
        let k = c.radius[i];
        let _ =
            writeln!(out, "{:<16} {:>10.5} {:>10.5} {:>9.5}", w.name, w.radius, w.radius * k, k);
    }
    match skid {
        Some(chi) => {
            let _ = writeln!(
                out,
                "icr_factor (skid steer; the track acts through it alone): {:.5} -> {:.5} (x {:.5})",
                chi,
                chi * c.geometry,
                c.geometry
            );
        }
        None => {
            let _ = writeln!(
                out,
                "geometry scale (track, wheelbase, every position): {:.5} (positions x {:.5})",
                c.geometry, c.geometry
            );
        }
    }
    let _ = writeln!(
        out,
        "systematic error (dead reckoning over the log, end point): before {:.4e} m, after {:.4e} m ({:.1}x smaller)",
        c.before,
        c.after,
        c.before / c.after.max(1e-300)
    );
    Ok(out)
}

/// The model with another skid-steer `icr_factor` (the fit may try one below the
/// parser's bound of 1: the ICR model holds for any positive one).
pub fn with_icr_factor(model: &Model, chi: f64) -> Result<Model, String> {
    if !(chi.is_finite() && chi > 0.0) {
        return Err(format!("the fit reached icr_factor {chi}: the log does not fix the turn"));
    }
    let mut d = model.description.clone();
    d.skid_steer = Some(wmr::model::description::SkidSteer { icr_factor: chi });
    rebuilt(d)
}

/// The model with every position (and castor offset) scaled.
pub fn scaled(model: &Model, scale: f64) -> Result<Model, String> {
    let mut d = model.description.clone();
    for w in &mut d.wheels {
        w.x *= scale;
        w.y *= scale;
        if let wmr::model::KindParams::Castor { offset, .. } = &mut w.params {
            *offset *= scale;
        }
    }
    rebuilt(d)
}

/// A model of an edited description: classified and planned again.
fn rebuilt(d: wmr::model::Description) -> Result<Model, String> {
    Model::from_description(d).map_err(|e| e.to_string())
}
