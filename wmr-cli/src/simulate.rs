//! `wmr simulate`, `wmr sweep` and `wmr references`: the closed loop on the model, the
//! stability study and Table 4's breaks.

use crate::args::{PoleRange, Poles, RunArgs, actuators, compensation, hold_time};
use crate::estimate::EstimatorArgs;
use wmr::model::Model;
use wmr::{Controller, Posture, Reference};
use wmr_sim::analysis::{Break, Connected, Event, analyse, analyse_from, plan};
use wmr_sim::sim::practical_pole_limit;
use wmr_sim::spec::parse_reference;
use wmr_sim::{Plant, Threshold, Trace, run};

/// `wmr simulate`: one closed loop, its summary, and optionally CSV and SVG.
pub fn simulate(
    model: &Model,
    run: &RunArgs,
    poles: Poles,
    plan_stops: bool,
    csv: Option<&str>,
    svg: Option<&str>,
    estimator: &EstimatorArgs,
) -> Result<String, String> {
    let plain = parse_reference(&run.reference, run.duration.unwrap_or(60.0))
        .map_err(|e| format!("error: {e}"))?;
    let mut duration = duration_of(run, plain.as_ref())?;
    let start = run.start.unwrap_or(Posture::new(0.0, 0.0, 0.0));
    let (reference, stops): (Box<dyn Reference<f64>>, Vec<f64>) = if plan_stops {
        // Connect the start and any position jump, then stop where Table 4 asks.
        let hold = hold_time(run);
        let (planned, _) = plan(model, plain, duration, start, poles.0, hold);
        duration = duration - planned.reference.duration() + planned.duration();
        let stops = planned.stops.clone();
        (Box::new(planned), stops)
    } else {
        (plain, Vec::new())
    };
    let trace = closed_loop(
        model,
        run,
        reference.as_ref(),
        &poles.0[..poles.1],
        duration,
        true,
        Some(estimator),
    )?;
    if let Some(path) = csv {
        std::fs::write(path, wmr_sim::report::csv(model, &trace))
            .map_err(|e| format!("error: cannot write {path}: {e}"))?;
    }
    if let Some(path) = svg {
        let title = format!("{}: {}", model.description.name, run.reference);
        wmr_sim::report::svg(model, &trace, &title, path).map_err(|e| format!("error: {e}"))?;
    }
    let mut out = wmr_sim::report::summary(model, &model.description.name, &trace, poles.0, &stops);
    if let Some(low) = compensation(run, &actuators(run)?)? {
        let traction = low.traction.map_or("ideal".to_string(), |t| {
            format!("wn {:.4} rad/s, zeta {:.4}", t.natural_frequency, t.damping)
        });
        out.push_str(&format!(
            "compensating the low level: steering tau {:.4} s, traction {traction}\n",
            low.steering
        ));
    }
    if run.cosine_scaling {
        out.push_str("cosine scaling: each drive rate times the cosine of its wheel's steering error (the plant senses the angles)\n");
    }
    if run.discretize {
        out.push_str("discretized: each command the constant twist that reaches the pose the velocity asks for over the step\n");
    }
    Ok(out)
}

/// `wmr sweep`: whether the errors converge, pole by pole.
pub fn sweep(
    model: &Model,
    run: &RunArgs,
    poles: &PoleRange,
    window: f64,
) -> Result<String, String> {
    let reference = parse_reference(&run.reference, run.duration.unwrap_or(60.0))
        .map_err(|e| format!("error: {e}"))?;
    let duration = duration_of(run, reference.as_ref())?;
    if !(window.is_finite() && window > 0.0 && 2.0 * window < duration) {
        return Err(format!(
            "error: --window must be positive and less than half the duration ({duration} s)"
        ));
    }
    let act = actuators(run)?;
    let compensated = compensation(run, &act)?;
    let full = model.class.robot_type.full_maneuverability();
    let mut failure = None;
    let (points, threshold) = wmr_sim::sweep(&poles.0, window, full, |a| {
        match closed_loop(model, run, reference.as_ref(), &[a], duration, false, None) {
            Ok(t) => Some(t),
            Err(e) => {
                failure.get_or_insert(e);
                None
            }
        }
    });
    if let Some(e) = failure {
        return Err(e);
    }
    use std::fmt::Write as _;
    let how = match (compensated, run.model_scale) {
        (None, _) => String::new(),
        (Some(_), Some(k)) if k != 1.0 => {
            format!("; compensating the low level, modelled {k} times slower")
        }
        (Some(_), _) => "; compensating the low level".to_string(),
    };
    let mut out = format!(
        "{}: {} over {duration} s, dt {} s{how}; envelope judged in quarters of {window} s\n{:>8} {:>10} {:>18} {:>10} {:>15}\n",
        model.description.name,
        run.reference,
        run.dt,
        "pole",
        "converges",
        "decay [1/s] (R^2)",
        "level",
        "late peak [m]"
    );
    for p in &points {
        let v = p.verdict;
        let yes = if v.converges { "yes" } else { "no" };
        let rate = v.fit.map_or("-".to_string(), |f| format!("{:.4} ({:.2})", f.rate, f.r_squared));
        let _ = writeln!(
            out,
            "{:>8.3} {:>10} {:>18} {:>10.2e} {:>15.3e}",
            p.pole, yes, rate, v.level, v.late_peak
        );
    }
    let _ = match threshold {
        Threshold::At { pole, below, crossing } => {
            let _ = write!(
                out,
                "threshold: the errors stop converging at a = {pole:.3} 1/s (a = {below:.3} converges)"
            );
            match crossing {
                Some(c) => writeln!(
                    out,
                    "; the envelope's decay rate reaches zero at a = {c:.3} 1/s (extrapolated)"
                ),
                None => writeln!(out),
            }
        }
        Threshold::BelowRange { first } => writeln!(
            out,
            "threshold: below the range: the first pole, a = {first:.3} 1/s, already does not converge"
        ),
        Threshold::AboveRange { last } => writeln!(
            out,
            "threshold: above the range: every pole up to a = {last:.3} 1/s converges"
        ),
    };
    let settlings: Vec<f64> =
        [run.steer_settling, run.drive_settling].into_iter().flatten().collect();
    if !settlings.is_empty() {
        let _ = writeln!(
            out,
            "practical criterion (paper V.C): a <= 5 / (2 x {:.3} s) = {:.3} 1/s",
            settlings.iter().copied().fold(0.0, f64::max),
            practical_pole_limit(&settlings)
        );
    }
    Ok(out)
}

/// `wmr references`: where a reference breaks the robot's Table 4 condition; from
/// `start`, also where the path connecting the start to it does.
pub fn references(
    model: &Model,
    reference: &str,
    duration: Option<f64>,
    theta0: f64,
    start: Option<Posture>,
    poles: Poles,
) -> Result<String, String> {
    let r =
        parse_reference(reference, duration.unwrap_or(60.0)).map_err(|e| format!("error: {e}"))?;
    let d = duration.unwrap_or_else(|| r.duration());
    if !(d.is_finite() && d > 0.0 && d <= 1.0e5) {
        return Err(format!("error: duration must be in (0, 1e5] s, found {d}"));
    }
    // Validated as a run would (positive, within the sample time's rule).
    Controller::new(model, &poles.0[..poles.1], 1e-3).map_err(|e| format!("error: {e}"))?;
    let events = match start {
        Some(p) => analyse_from(model, r.as_ref(), d, p),
        None => analyse(model, r.as_ref(), d, theta0),
    };
    use std::fmt::Write as _;
    let mut out = format!(
        "{} (type {}): Table 4 condition: {}\n",
        model.description.name,
        model.class.robot_type.number(),
        model.plan.tracking
    );
    if events.is_empty() {
        let _ = writeln!(out, "{reference}: no break over {d} s: tracked with no error");
    }
    describe(&mut out, model, &events);
    let connects = events.iter().any(|e| matches!(e.what, Break::Posture | Break::Start { .. }));
    if let (Some(p), true) = (start, connects) {
        let full = model.class.robot_type.full_maneuverability();
        let connected = Connected::new(r, p, &events, poles.0, full);
        let after = analyse_from(model, &connected, d, p);
        let a: Vec<String> = poles.0[..poles.1].iter().map(|a| format!("{a}")).collect();
        let _ = writeln!(
            out,
            "connected along the path eq. (6) drives (poles {} 1/s) from ({}, {}, {}): {}",
            a.join(", "),
            p.x,
            p.y,
            p.theta,
            if after.is_empty() { "no break" } else { "then" }
        );
        describe(&mut out, model, &after);
    }
    Ok(out)
}

/// One line per event: when, what breaks, and the manoeuvre.
fn describe(out: &mut String, model: &Model, events: &[Event]) {
    use std::fmt::Write as _;
    let wheel = |i: usize| &model.description.wheels[i].name;
    for e in events {
        let what = match e.what {
            Break::Posture => format!("the position reference jumps by {:.4} m", e.jump),
            Break::Heading => format!("theta_ref jumps by {:.4} rad", e.jump),
            Break::TangentAngle => format!("chi jumps by {:.4} rad", e.jump),
            Break::Curvature => format!("kappa jumps by {:.4} 1/m", e.jump),
            Break::Derivative => format!("the derivative jumps by {:.4}", e.jump),
            Break::SteeringRange { wheel: i } if e.jump > 0.0 => format!(
                "wheel \"{}\" must turn half a turn (its range leaves only the other branch)",
                wheel(i)
            ),
            Break::SteeringRange { wheel: i } => {
                format!("wheel \"{}\" needs an angle outside its steering range", wheel(i))
            }
            Break::Start { heading } if heading != 0.0 => {
                format!("the robot starts {:.4} m and {heading:.4} rad off the reference", e.jump)
            }
            Break::Start { .. } => format!("the robot starts {:.4} m off the reference", e.jump),
            Break::StartAngle { wheel: i } => {
                format!("wheel \"{}\" must turn by {:.4} rad before it starts", wheel(i), e.jump)
            }
        };
        let _ = writeln!(out, "t = {:.3} s: {what}: {}", e.t, e.manoeuvre.as_str());
    }
}

/// The plant's description, where its wheels are the controller's (names and kinds, in
/// order): the commands of one must drive the other.
fn same_wheels(model: &Model, plant: Model, file: &str) -> Result<Model, String> {
    let name_kind = |m: &Model| -> Vec<(String, &'static str)> {
        m.description.wheels.iter().map(|w| (w.name.clone(), w.kind().as_str())).collect()
    };
    if name_kind(model) != name_kind(&plant) {
        let list = |m: &Model| {
            name_kind(m).iter().map(|(n, k)| format!("{n} ({k})")).collect::<Vec<_>>().join(", ")
        };
        return Err(format!(
            "error: --plant {file}: its wheels [{}] are not the controller's [{}]: give the same wheels, in the same order, of the same kinds",
            list(&plant),
            list(model)
        ));
    }
    Ok(plant)
}

/// Runs one closed loop on the model.
fn closed_loop(
    model: &Model,
    r: &RunArgs,
    reference: &dyn Reference<f64>,
    poles: &[f64],
    duration: f64,
    show_progress: bool,
    estimator: Option<&EstimatorArgs>,
) -> Result<Trace, String> {
    let act = actuators(r)?;
    if !(r.dt.is_finite() && r.dt > 0.0 && r.dt <= 1.0) {
        return Err(format!("error: --dt must be in (0, 1] s, found {}", r.dt));
    }
    if duration / r.dt > 1.0e8 {
        return Err(format!(
            "error: {duration} s at --dt {:e} s is {:.0e} steps: at most 1e8",
            r.dt,
            duration / r.dt
        ));
    }
    let mut ctrl = Controller::new(model, poles, r.dt).map_err(|e| format!("error: {e}"))?;
    if let Some(low) = compensation(r, &act)? {
        ctrl = ctrl.with_compensation(low).map_err(|e| format!("error: {e}"))?;
    }
    if r.discretize {
        ctrl = ctrl.with_discretization().map_err(|e| format!("error: --discretize: {e}"))?;
    }
    if r.cosine_scaling {
        ctrl = ctrl.with_cosine_scaling();
    }
    let start = r.start.unwrap_or(Posture::new(0.0, 0.0, 0.0));
    let plant_model = match &r.plant {
        Some(file) => same_wheels(model, crate::load(file)?, file)?,
        None => model.clone(),
    };
    let mut plant = Plant::new(&plant_model, act, start);
    if r.cosine_scaling {
        plant = plant.with_steering_sensors();
    }
    if r.odometry {
        plant = plant.with_odometry();
    }
    if let Some((est, sensors)) =
        estimator.map(|e| crate::estimate::estimator(r, e)).transpose()?.flatten()
    {
        plant = plant.with_estimator(est, sensors);
    }
    let steps = (duration / r.dt) as u64;
    let bar = if show_progress && steps > 200_000 {
        let b = indicatif::ProgressBar::new(steps);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {percent}% simulated, {eta} left")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    };
    let every = ((0.01 / r.dt).round() as usize).max(1);
    let trace = run(&mut ctrl, &mut plant, reference, duration, every, |t| {
        if let Some(b) = &bar {
            b.set_position((t / r.dt) as u64);
        }
    })
    .map_err(|e| format!("error: {e}"))?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    Ok(trace)
}

fn duration_of(r: &RunArgs, reference: &dyn Reference<f64>) -> Result<f64, String> {
    let d = r.duration.unwrap_or_else(|| reference.duration());
    if !(d.is_finite() && d > 0.0 && d <= 1.0e5) {
        return Err(format!("error: duration must be in (0, 1e5] s, found {d}"));
    }
    Ok(d)
}
