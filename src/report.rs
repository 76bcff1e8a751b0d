//! Running the loops from the command line and the examples: reference specs, the
//! run summary, CSV traces and SVG plots.

use plotters::prelude::*;
use std::fmt::Write as _;
use wmr_model::{KindParams, Model};
use wmr_runtime::reference::{Circle, Lemniscate, Line, Polyline, Reference};
use wmr_runtime::sim::Trace;
use wmr_runtime::{AxleCase, WheelCommand};

/// A reference parsed from a spec (see [`parse_reference`]).
pub type BoxedReference = Box<dyn Reference<f64>>;

/// Parses a reference spec:
/// `line:SPEED[,HEADING[,X0,Y0]]`, `circle:RADIUS,SPEED[,CX,CY]`,
/// `lemniscate:SIZE,SPEED[,CX,CY]`, `polyline:SPEED;X,Y;X,Y[;...]` or
/// `csv:FILE[,SPEED]` (waypoints `x,y` per line; `#` comments and a header allowed).
/// Angles in radians, lengths in metres, speeds in m/s. `duration` bounds a line.
pub fn parse_reference(spec: &str, duration: f64) -> Result<BoxedReference, String> {
    let (kind, rest) = spec
        .split_once(':')
        .ok_or_else(|| format!("reference `{spec}`: expected KIND:PARAMS, e.g. circle:2,0.5"))?;
    let nums = |s: &str, min: usize, max: usize| -> Result<Vec<f64>, String> {
        let v: Vec<f64> = s
            .split(',')
            .map(|p| {
                p.trim()
                    .parse::<f64>()
                    .map_err(|_| format!("reference `{spec}`: `{p}` is not a number"))
            })
            .collect::<Result<_, _>>()?;
        if v.len() < min || v.len() > max || v.iter().any(|x| !x.is_finite()) {
            return Err(format!(
                "reference `{spec}`: expected {min} to {max} finite numbers after `{kind}:`"
            ));
        }
        Ok(v)
    };
    let positive = |x: f64, what: &str| {
        if x > 0.0 {
            Ok(x)
        } else {
            Err(format!("reference `{spec}`: {what} must be positive, found {x}"))
        }
    };
    Ok(match kind {
        "line" => {
            let v = nums(rest, 1, 4)?;
            let g = |i: usize| v.get(i).copied().unwrap_or(0.0);
            Box::new(Line {
                x0: g(2),
                y0: g(3),
                heading: g(1),
                speed: positive(v[0], "speed")?,
                duration,
            })
        }
        "circle" => {
            let v = nums(rest, 2, 4)?;
            let g = |i: usize| v.get(i).copied().unwrap_or(0.0);
            Box::new(Circle {
                cx: g(2),
                cy: g(3),
                radius: positive(v[0], "radius")?,
                speed: positive(v[1], "speed")?,
                phase: 0.0,
            })
        }
        "lemniscate" => {
            let v = nums(rest, 2, 4)?;
            let g = |i: usize| v.get(i).copied().unwrap_or(0.0);
            Box::new(Lemniscate {
                cx: g(2),
                cy: g(3),
                size: positive(v[0], "size")?,
                speed: positive(v[1], "speed")?,
            })
        }
        "polyline" => {
            let mut parts = rest.split(';');
            let speed = positive(nums(parts.next().unwrap_or(""), 1, 1)?[0], "speed")?;
            let points: Vec<[f64; 2]> =
                parts.map(|p| nums(p, 2, 2).map(|v| [v[0], v[1]])).collect::<Result<_, _>>()?;
            Box::new(polyline(points, speed, spec)?)
        }
        "csv" => {
            let (file, speed) = match rest.rsplit_once(',') {
                Some((f, s)) if s.trim().parse::<f64>().is_ok() => {
                    (f, s.trim().parse::<f64>().unwrap_or(0.5))
                }
                _ => (rest, 0.5),
            };
            let text = std::fs::read_to_string(file)
                .map_err(|e| format!("reference `{spec}`: cannot read `{file}`: {e}"))?;
            Box::new(polyline(parse_waypoints(&text, file)?, positive(speed, "speed")?, spec)?)
        }
        other => {
            return Err(format!(
                "reference `{spec}`: unknown kind `{other}`: expected line, circle, lemniscate, polyline or csv"
            ));
        }
    })
}

fn polyline(
    points: Vec<[f64; 2]>,
    speed: f64,
    spec: &str,
) -> Result<Polyline<Vec<[f64; 2]>>, String> {
    if points.len() < 2 {
        return Err(format!("reference `{spec}`: a polyline needs at least two waypoints"));
    }
    Ok(Polyline { points, speed })
}

/// Waypoints from CSV text: `x,y` per line; blank lines, `#` comments and one header
/// line of non-numbers are skipped.
pub fn parse_waypoints(text: &str, file: &str) -> Result<Vec<[f64; 2]>, String> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let cols: Vec<&str> = line.split(',').map(str::trim).collect();
        let parsed: Option<Vec<f64>> = cols.iter().take(2).map(|c| c.parse::<f64>().ok()).collect();
        match parsed {
            Some(v) if v.len() == 2 && v.iter().all(|x| x.is_finite()) => out.push([v[0], v[1]]),
            _ if out.is_empty() && i == 0 => {} // a header
            _ => return Err(format!("{file}:{}: expected `x,y` (metres), found `{line}`", i + 1)),
        }
    }
    Ok(out)
}

/// The referenced coordinates of a model.
pub fn referenced(model: &Model) -> usize {
    model.class.references.len()
}

/// The run summary: peak, final and RMS error, and the fitted decay rate of each
/// referenced coordinate.
pub fn summary(model: &Model, trace: &Trace, poles: [f64; 3], stops: &[f64]) -> String {
    let names = ["x", "y", "theta"];
    let mut out = String::new();
    let k = referenced(model);
    let end = trace.records.last().map_or(0.0, |r| r.t);
    let _ = writeln!(
        out,
        "{}: type {}, {:.3} s simulated",
        model.description.name,
        model.class.robot_type.number(),
        end
    );
    if model.class.axle == AxleCase::OnAxle {
        let _ = writeln!(
            out,
            "origin on the fixed axle: heading loop toward the control velocity (eq. 5 projected)"
        );
    }
    if !stops.is_empty() {
        let times: Vec<String> = stops.iter().map(|t| format!("{t:.3}")).collect();
        let _ = writeln!(
            out,
            "stops inserted: {} (reference times {} s)",
            stops.len(),
            times.join(", ")
        );
    }
    if trace.failed_steps > 0 {
        let _ = writeln!(out, "steps whose inverse kinematics failed: {}", trace.failed_steps);
    }
    let _ = writeln!(
        out,
        "{:<8} {:>8} {:>12} {:>12} {:>12} {:>12}",
        "error", "pole", "peak", "final", "rms", "decay rate"
    );
    for c in 0..k {
        let peak = trace.peak(c, 0.0);
        let rate = trace.fitted_decay(c, 1e-3).map_or("-".to_string(), |r| format!("{r:.4}"));
        let _ = writeln!(
            out,
            "{:<8} {:>8.3} {:>12.3e} {:>12.3e} {:>12.3e} {:>12}",
            names[c],
            poles[c],
            peak,
            trace.last(c),
            trace.rms(c),
            rate
        );
    }
    if let Some(d) = trace.drift {
        let _ = writeln!(
            out,
            "localized by odometry: the errors are the true ones; the estimate drifted {d:.3e} m"
        );
    }
    out
}

fn steering(c: &WheelCommand) -> Option<f64> {
    c.beta()
}

/// The time series as CSV. Columns: `t`, `x_ref`, `y_ref`, `theta_ref`, `x`, `y`,
/// `theta`, `e_x`, `e_y`, `e_theta`, then per wheel `NAME_phi_dot_cmd`,
/// `NAME_phi_dot` (actual), and for steerable wheels `NAME_beta_cmd`, `NAME_beta`.
pub fn csv(model: &Model, trace: &Trace) -> String {
    let mut out = String::from("t,x_ref,y_ref,theta_ref,x,y,theta,e_x,e_y,e_theta");
    let wheels = &model.description.wheels;
    for w in wheels {
        let _ = write!(out, ",{0}_phi_dot_cmd,{0}_phi_dot", w.name);
        if matches!(w.params, KindParams::Orientable { .. } | KindParams::Castor { .. }) {
            let _ = write!(out, ",{0}_beta_cmd,{0}_beta", w.name);
        }
    }
    out.push('\n');
    for r in &trace.records {
        let s = &r.reference;
        let p = &r.posture;
        let _ = write!(
            out,
            "{},{},{},{},{},{},{},{},{},{}",
            r.t, s.x, s.y, s.theta, p.x, p.y, p.theta, r.errors[0], r.errors[1], r.errors[2]
        );
        for (i, w) in wheels.iter().enumerate() {
            let (c, a) = (r.commands.get(i), r.actual.get(i));
            let _ = write!(
                out,
                ",{},{}",
                c.map_or(0.0, |c| c.phi_dot()),
                a.map_or(0.0, |a| a.phi_dot())
            );
            if matches!(w.params, KindParams::Orientable { .. } | KindParams::Castor { .. }) {
                let cb = c.and_then(steering).unwrap_or(0.0);
                let ab = a.and_then(steering).unwrap_or(0.0);
                let _ = write!(out, ",{cb},{ab}");
            }
        }
        out.push('\n');
    }
    out
}

/// The midpoint of the fixed wheels in G, where a robot has fixed wheels.
fn fixed_midpoint(model: &Model, p: &wmr_runtime::Posture) -> Option<(f64, f64)> {
    let fixed: Vec<_> =
        model.description.wheels.iter().filter(|w| w.params == KindParams::Fixed).collect();
    if fixed.is_empty() {
        return None;
    }
    let n = fixed.len() as f64;
    let (x, y) =
        (fixed.iter().map(|w| w.x).sum::<f64>() / n, fixed.iter().map(|w| w.y).sum::<f64>() / n);
    let (s, c) = p.theta.sin_cos();
    Some((p.x + x * c - y * s, p.y + x * s + y * c))
}

const COLORS: [RGBColor; 6] = [RED, BLUE, GREEN, MAGENTA, CYAN, BLACK];

fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-6);
    (lo - pad, hi + pad)
}

/// Plots a person would look at: the path (reference, tracked point, midpoint of the
/// fixed wheels), the errors, the steering angles and the wheel speeds over time.
pub fn svg(model: &Model, trace: &Trace, title: &str, path: &str) -> Result<(), String> {
    draw(model, trace, title, path).map_err(|e| format!("cannot write {path}: {e}"))
}

fn draw(
    model: &Model,
    trace: &Trace,
    title: &str,
    path: &str,
) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (1200, 900)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 22))?;
    let panels = root.split_evenly((2, 2));
    let recs = &trace.records;
    let t_end = recs.last().map_or(1.0, |r| r.t).max(1e-3);
    let wheels = &model.description.wheels;

    // Path.
    {
        let mids: Vec<(f64, f64)> =
            recs.iter().filter_map(|r| fixed_midpoint(model, &r.posture)).collect();
        let xs =
            recs.iter().flat_map(|r| [r.reference.x, r.posture.x]).chain(mids.iter().map(|m| m.0));
        let ys =
            recs.iter().flat_map(|r| [r.reference.y, r.posture.y]).chain(mids.iter().map(|m| m.1));
        let (x0, x1) = bounds(xs);
        let (y0, y1) = bounds(ys);
        // Equal scales on both axes.
        let span = (x1 - x0).max(y1 - y0);
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        let mut ch = ChartBuilder::on(&panels[0])
            .caption("path in G", ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(45)
            .build_cartesian_2d(
                cx - span / 2.0..cx + span / 2.0,
                cy - span / 2.0..cy + span / 2.0,
            )?;
        ch.configure_mesh().x_desc("x [m]").y_desc("y [m]").draw()?;
        ch.draw_series(LineSeries::new(
            recs.iter().map(|r| (r.reference.x, r.reference.y)),
            &BLACK,
        ))?
        .label("reference")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        ch.draw_series(LineSeries::new(recs.iter().map(|r| (r.posture.x, r.posture.y)), &RED))?
            .label("origin of R")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        if !mids.is_empty() {
            ch.draw_series(LineSeries::new(mids.iter().copied(), &BLUE))?
                .label("fixed wheels' midpoint")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        }
        ch.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    }
    // Errors.
    {
        let k = referenced(model);
        let (lo, hi) = bounds(recs.iter().flat_map(|r| r.errors[..k].to_vec()));
        let mut ch = ChartBuilder::on(&panels[1])
            .caption("tracking errors p_ref - p", ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..t_end, lo..hi)?;
        ch.configure_mesh().x_desc("t [s]").y_desc("m, rad").draw()?;
        for (c, name) in ["e_x", "e_y", "e_theta"].iter().enumerate().take(k) {
            let color = COLORS[c];
            ch.draw_series(LineSeries::new(recs.iter().map(|r| (r.t, r.errors[c])), &color))?
                .label(*name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        }
        ch.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    }
    // Steering angles and wheel speeds.
    for (panel, steer) in [(&panels[2], true), (&panels[3], false)] {
        let value = |c: &WheelCommand| if steer { c.beta() } else { Some(c.phi_dot()) };
        let used: Vec<usize> = (0..wheels.len())
            .filter(|&i| recs.first().and_then(|r| r.commands.get(i)).and_then(value).is_some())
            .collect();
        let (lo, hi) = bounds(recs.iter().flat_map(|r| {
            used.iter().filter_map(|&i| r.commands.get(i).and_then(value)).collect::<Vec<_>>()
        }));
        let (caption, unit) = if steer {
            ("steering angles beta (command, actual dashed)", "rad")
        } else {
            ("wheel speeds phi_dot (command)", "rad/s")
        };
        let mut ch = ChartBuilder::on(panel)
            .caption(caption, ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..t_end, lo..hi)?;
        ch.configure_mesh().x_desc("t [s]").y_desc(unit).draw()?;
        for (j, &i) in used.iter().enumerate() {
            let color = COLORS[j % COLORS.len()];
            let cmd: Vec<(f64, f64)> =
                recs.iter().filter_map(|r| Some((r.t, value(r.commands.get(i)?)?))).collect();
            ch.draw_series(LineSeries::new(cmd, &color))?
                .label(wheels[i].name.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
            if steer {
                let act: Vec<(f64, f64)> =
                    recs.iter().filter_map(|r| Some((r.t, value(r.actual.get(i)?)?))).collect();
                ch.draw_series(DashedLineSeries::new(act, 6, 4, color.into()))?;
            }
        }
        if !used.is_empty() {
            ch.configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()?;
        }
    }
    root.present()?;
    Ok(())
}

/// A closed-loop demonstration: what the examples run.
pub struct Demo<'a> {
    /// The description, relative to the repository root.
    pub robot: &'a str,
    /// The reference.
    pub reference: &'a dyn Reference<f64>,
    /// The poles (1/s).
    pub poles: &'a [f64],
    /// Initial posture.
    pub start: wmr_runtime::Posture,
    /// Low-level loops.
    pub actuators: wmr_runtime::sim::Actuators,
    /// Simulated time (s).
    pub duration: f64,
    /// Name of the SVG (without extension), written under `target/plots/`.
    pub name: &'a str,
}

/// Where demonstrations write their plots: `target/plots/` of the repository.
pub fn plot_path(name: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target").join("plots");
    let _ = std::fs::create_dir_all(&dir);
    dir.join(format!("{name}.svg"))
}

/// Runs a demonstration at 1 kHz, writes its SVG and returns the model and trace.
pub fn demo(d: &Demo) -> Result<(Model, Trace), String> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(d.robot);
    let model = Model::load(&path).map_err(|e| e.to_string())?;
    let mut ctrl =
        wmr_runtime::Controller::new(&model, d.poles, 1e-3).map_err(|e| e.to_string())?;
    let mut plant = wmr_runtime::sim::Plant::new(&model, d.actuators, d.start);
    let trace = wmr_runtime::sim::run(&mut ctrl, &mut plant, d.reference, d.duration, 10, |_| {})
        .map_err(|e| e.to_string())?;
    let svg_path = plot_path(d.name);
    svg(
        &model,
        &trace,
        &format!("{}: {}", model.description.name, d.name),
        &svg_path.to_string_lossy(),
    )?;
    println!("plots: {}", svg_path.display());
    Ok((model, trace))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn waypoints_from_csv() {
        let text = "x,y\n0,0\n# a comment\n4, 0\n\n4,3 # corner\n";
        assert_eq!(
            parse_waypoints(text, "w.csv").unwrap(),
            vec![[0.0, 0.0], [4.0, 0.0], [4.0, 3.0]]
        );
        assert_eq!(
            parse_waypoints("0,0\n1,x\n", "w.csv").unwrap_err(),
            "w.csv:2: expected `x,y` (metres), found `1,x`"
        );
        let r = parse_reference("polyline:0.5;0,0;4,0;4,3", 1.0).unwrap();
        assert_eq!(r.duration(), 14.0);
        assert!(parse_reference("circle:1", 1.0).is_err());
    }
}
