//! A closed-loop run as a person reads it: the summary (peak, final, RMS error and the
//! fitted decay rate of each referenced coordinate), the time series as CSV, and SVG
//! plots. Generic over the robot's [`Kinematics`].

use crate::sim::{Record, Trace};
use plotters::prelude::*;
use std::fmt::Write as _;
use wmr_runtime::{AxleCase, Kinematics, Posture, Rates, WheelCommand, WheelKind};

/// How many coordinates the planner gives (x, y, and theta for full maneuverability).
pub fn referenced<K: Kinematics>(robot: &K) -> usize {
    usize::from(robot.tracking().references)
}

/// The run summary: peak, final and RMS error, and the fitted decay rate of each
/// referenced coordinate.
pub fn summary<K: Kinematics>(
    robot: &K,
    name: &str,
    trace: &Trace,
    poles: [f64; 3],
    stops: &[f64],
) -> String {
    let names = ["x", "y", "theta"];
    let mut out = String::new();
    let k = referenced(robot);
    let end = trace.records.last().map_or(0.0, |r| r.t);
    let _ = writeln!(out, "{name}: type {}, {:.3} s simulated", robot.robot_type().number(), end);
    if robot.axle() == AxleCase::OnAxle {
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
    if let Some((mean, max, last)) = trace.estimate_errors() {
        let _ = writeln!(out, "estimate: mean {mean:.3e} m, max {max:.3e} m, final {last:.3e} m");
        if !trace.fixes.is_empty() || trace.refused_fixes > 0 {
            let _ = writeln!(
                out,
                "fixes: {} applied at their time stamps, {} refused",
                trace.fixes.len(),
                trace.refused_fixes
            );
        }
    }
    out
}

fn steering(c: &WheelCommand) -> Option<f64> {
    c.beta()
}

/// The forward velocity (the speed of the origin of R, eq. 22 applied to the robot)
/// and the turning velocity of a robot velocity.
pub fn forward_turning(v: &Rates) -> (f64, f64) {
    (v.vx.hypot(v.vy), v.omega)
}

/// The time series as CSV. Columns: `t`, `x_ref`, `y_ref`, `theta_ref`, `x`, `y`,
/// `theta`, `e_x`, `e_y`, `e_theta`, `v_cmd`, `v`, `omega_cmd`, `omega` (the robot's
/// forward and turning velocities commanded and actual, [`forward_turning`]: the
/// paper's Fig. 9(c)), then per wheel `NAME_phi_dot_cmd`, `NAME_phi_dot` (actual), and
/// for steerable wheels `NAME_beta_cmd`, `NAME_beta`.
pub fn csv<K: Kinematics>(robot: &K, trace: &Trace) -> String {
    let mut out =
        String::from("t,x_ref,y_ref,theta_ref,x,y,theta,e_x,e_y,e_theta,v_cmd,v,omega_cmd,omega");
    let n = robot.wheel_count();
    let steered =
        |i: usize| matches!(robot.wheel(i).kind, WheelKind::Orientable | WheelKind::Castor);
    for i in 0..n {
        let name = robot.wheel_name(i);
        let _ = write!(out, ",{name}_phi_dot_cmd,{name}_phi_dot");
        if steered(i) {
            let _ = write!(out, ",{name}_beta_cmd,{name}_beta");
        }
    }
    out.push('\n');
    for r in &trace.records {
        let s = &r.reference;
        let p = &r.posture;
        let (v_cmd, w_cmd) = forward_turning(&r.commanded);
        let (v, w) = forward_turning(&r.velocity);
        let _ = write!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{v_cmd},{v},{w_cmd},{w}",
            r.t, s.x, s.y, s.theta, p.x, p.y, p.theta, r.errors[0], r.errors[1], r.errors[2]
        );
        for i in 0..n {
            let (c, a) = (r.commands.get(i), r.actual.get(i));
            let _ = write!(
                out,
                ",{},{}",
                c.map_or(0.0, |c| c.phi_dot()),
                a.map_or(0.0, |a| a.phi_dot())
            );
            if steered(i) {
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
fn fixed_midpoint<K: Kinematics<Float = f64>>(
    robot: &K,
    p: &wmr_runtime::Posture,
) -> Option<(f64, f64)> {
    let fixed: Vec<(f64, f64)> = (0..robot.wheel_count())
        .map(|i| robot.wheel(i))
        .filter(|w| w.kind == WheelKind::Fixed)
        .map(|w| w.position)
        .collect();
    if fixed.is_empty() {
        return None;
    }
    let n = fixed.len() as f64;
    let (x, y) =
        (fixed.iter().map(|w| w.0).sum::<f64>() / n, fixed.iter().map(|w| w.1).sum::<f64>() / n);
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

/// A step of about an eighth of `span`, the nearest of 1, 2, 5 times a power of ten.
fn snapshot_step(span: f64) -> f64 {
    let raw = (span / 8.0).max(1e-3);
    let decade = libm::pow(10.0, libm::floor(libm::log10(raw)));
    let nearest = |a: &f64, b: &f64| libm::log(a / raw).abs().total_cmp(&libm::log(b / raw).abs());
    [1.0, 2.0, 5.0, 10.0].into_iter().map(|k| k * decade).min_by(nearest).unwrap_or(raw)
}

/// The records at which the robot is drawn: every `every` seconds, and where a planned
/// stop begins and ends.
fn snapshots(trace: &Trace, every: f64) -> Vec<&Record> {
    let mut out: Vec<&Record> = Vec::new();
    let mut next = 0.0;
    let mut holding = false;
    for r in &trace.records {
        let edge = r.reference.hold != holding;
        holding = r.reference.hold;
        if r.t + 1e-9 >= next || edge {
            if r.t + 1e-9 >= next {
                next += every;
            }
            out.push(r);
        }
    }
    out
}

/// A line segment in G.
type Segment = [(f64, f64); 2];
/// A robot drawn: its wheels and the spokes from the origin of R to them.
type Outline = (Vec<Segment>, Vec<Segment>);
/// (forward, turning) velocity.
type Motion = (f64, f64);

/// The robot drawn at a posture as the paper's figures draw it: each wheel a segment
/// along its rolling direction at its angle (commanded for orientable wheels, sensed
/// for castors), joined to the origin of R. Returns the wheel segments and the spokes.
fn robot_outline<K: Kinematics<Float = f64>>(
    robot: &K,
    p: &Posture,
    commands: &[WheelCommand],
    actual: &[WheelCommand],
) -> Outline {
    let n = robot.wheel_count();
    let size = (0..n)
        .map(|i| robot.wheel(i).position)
        .map(|(x, y)| x.hypot(y))
        .fold(0.0, f64::max)
        .max(robot.scale());
    let half = (0.12 * size).max(0.02);
    let (s, c) = p.theta.sin_cos();
    let to_g = |x: f64, y: f64| (p.x + x * c - y * s, p.y + x * s + y * c);
    let mut wheels = Vec::new();
    let mut spokes = Vec::new();
    for i in 0..n {
        let w = robot.wheel(i);
        let beta = match w.kind {
            WheelKind::Orientable => commands.get(i).and_then(|c| c.beta()),
            WheelKind::Castor => actual.get(i).and_then(|c| c.beta()),
            WheelKind::Fixed | WheelKind::Swedish => None,
        }
        .unwrap_or(w.initial_angle);
        // A wheel with axle angle beta rolls along (-sin beta, cos beta) in R.
        let (sb, cb) = beta.sin_cos();
        let (x, y) = w.position;
        wheels.push([to_g(x + half * sb, y - half * cb), to_g(x - half * sb, y + half * cb)]);
        spokes.push([to_g(0.0, 0.0), to_g(x, y)]);
    }
    (wheels, spokes)
}

/// Plots a person would look at: the path (reference, tracked point, midpoint of the
/// fixed wheels, the robot itself every few seconds, and where the plant localizes by
/// an estimate, the estimate and its fixes), the errors, the steering angles, the wheel
/// speeds, and the robot's forward and turning velocities commanded and actual with
/// their differences (the paper's Fig. 9(c)).
pub fn svg<K: Kinematics<Float = f64>>(
    robot: &K,
    trace: &Trace,
    title: &str,
    path: &str,
) -> Result<(), String> {
    draw(robot, trace, title, path).map_err(|e| format!("cannot write {path}: {e}"))
}

fn draw<K: Kinematics<Float = f64>>(
    robot: &K,
    trace: &Trace,
    title: &str,
    path: &str,
) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (1200, 1350)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 22))?;
    let panels = root.split_evenly((3, 2));
    let recs = &trace.records;
    let t_end = recs.last().map_or(1.0, |r| r.t).max(1e-3);
    let n = robot.wheel_count();

    // Path.
    {
        let mids: Vec<(f64, f64)> =
            recs.iter().filter_map(|r| fixed_midpoint(robot, &r.posture)).collect();
        let xs =
            recs.iter().flat_map(|r| [r.reference.x, r.posture.x]).chain(mids.iter().map(|m| m.0));
        let ys =
            recs.iter().flat_map(|r| [r.reference.y, r.posture.y]).chain(mids.iter().map(|m| m.1));
        // The robots drawn stay inside the plot.
        let every = snapshot_step(t_end);
        let shots = snapshots(trace, every);
        let outlines: Vec<(f64, Outline)> = shots
            .iter()
            .map(|r| (r.t, robot_outline(robot, &r.posture, &r.commands, &r.actual)))
            .collect();
        let ends = || outlines.iter().flat_map(|(_, (w, _))| w.iter().flatten().copied());
        let (x0, x1) = bounds(xs.chain(ends().map(|p| p.0)));
        let (y0, y1) = bounds(ys.chain(ends().map(|p| p.1)));
        // Equal scales on both axes: the spans in the plot area's proportions (the
        // panel less its margins, label areas and caption).
        let (w, h) = panels[0].dim_in_pixel();
        let aspect = (f64::from(w) - 65.0).max(1.0) / (f64::from(h) - 76.0).max(1.0);
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        let half_y = ((x1 - x0) / aspect).max(y1 - y0) / 2.0;
        let half_x = half_y * aspect;
        let mut ch = ChartBuilder::on(&panels[0])
            .caption("path in G", ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(45)
            .build_cartesian_2d(cx - half_x..cx + half_x, cy - half_y..cy + half_y)?;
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
        let estimate: Vec<(f64, f64)> =
            recs.iter().filter_map(|r| r.estimate.map(|e| (e.x, e.y))).collect();
        if !estimate.is_empty() {
            ch.draw_series(DashedLineSeries::new(estimate, 5, 3, MAGENTA.into()))?
                .label("estimate")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], MAGENTA));
        }
        if !trace.fixes.is_empty() {
            let style = GREEN.mix(0.6).filled();
            ch.draw_series(trace.fixes.iter().map(|(_, f)| Circle::new((f.x, f.y), 2, style)))?
                .label("fixes")
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, style));
        }
        if !mids.is_empty() {
            ch.draw_series(LineSeries::new(mids.iter().copied(), &BLUE))?
                .label("fixed wheels' midpoint")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        }
        // The robot every few seconds and at planned stops: the reader sees a backward
        // start or a reorientation rather than infers it.
        let body = RGBColor(90, 90, 90);
        for (k, (t, (wheels, spokes))) in outlines.into_iter().enumerate() {
            let origin = spokes.first().map(|s| s[0]);
            ch.draw_series(
                spokes.into_iter().map(|s| PathElement::new(s.to_vec(), body.mix(0.5))),
            )?;
            let series = ch.draw_series(
                wheels.into_iter().map(|w| PathElement::new(w.to_vec(), body.stroke_width(3))),
            )?;
            if k == 0 {
                series
                    .label(format!(
                        "robot every {every} s and at stops (wheels at their commanded angles)"
                    ))
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], body.stroke_width(3))
                    });
            }
            if let Some(o) = origin {
                ch.draw_series(std::iter::once(Text::new(
                    format!("{t:.1} s"),
                    o,
                    ("sans-serif", 11).into_font().color(&body),
                )))?;
            }
        }
        ch.configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.7))
            .border_style(BLACK)
            .draw()?;
    }
    // Errors.
    {
        let k = referenced(robot);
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
        let used: Vec<usize> = (0..n)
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
                .label(robot.wheel_name(i).to_string())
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
    // The robot's forward and turning velocities, and their errors (Fig. 9(c)).
    let motion: Vec<(f64, Motion, Motion)> = recs
        .iter()
        .map(|r| (r.t, forward_turning(&r.commanded), forward_turning(&r.velocity)))
        .collect();
    {
        let (lo, hi) = bounds(motion.iter().flat_map(|(_, c, a)| [c.0, c.1, a.0, a.1]));
        let mut ch = ChartBuilder::on(&panels[4])
            .caption(
                "forward v and turning omega velocities (command, actual dashed)",
                ("sans-serif", 16),
            )
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..t_end, lo..hi)?;
        ch.configure_mesh().x_desc("t [s]").y_desc("m/s, rad/s").draw()?;
        for (k, (name, color)) in [("v", RED), ("omega", BLUE)].into_iter().enumerate() {
            let pick = |x: (f64, f64)| if k == 0 { x.0 } else { x.1 };
            ch.draw_series(LineSeries::new(motion.iter().map(|m| (m.0, pick(m.1))), &color))?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
            let actual: Vec<(f64, f64)> = motion.iter().map(|m| (m.0, pick(m.2))).collect();
            ch.draw_series(DashedLineSeries::new(actual, 6, 4, color.into()))?;
        }
        ch.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    }
    {
        // The last record has no step after it to compare its command with.
        let errors: Vec<(f64, f64, f64)> = motion[..motion.len().saturating_sub(1)]
            .iter()
            .map(|(t, c, a)| (*t, c.0 - a.0, c.1 - a.1))
            .collect();
        let (lo, hi) = bounds(errors.iter().flat_map(|e| [e.1, e.2]));
        let mut ch = ChartBuilder::on(&panels[5])
            .caption("velocity errors, command - actual (Fig. 9(c))", ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(65)
            .build_cartesian_2d(0.0..t_end, lo..hi)?;
        let small = |v: &f64| format!("{v:.1e}");
        let mut mesh = ch.configure_mesh();
        mesh.x_desc("t [s]").y_desc("m/s, rad/s");
        if hi - lo < 0.1 {
            // Tiny errors (ideal loops): one decimal would print 0.0 on every tick.
            mesh.y_label_formatter(&small);
        }
        mesh.draw()?;
        ch.draw_series(LineSeries::new(errors.iter().map(|e| (e.0, e.1)), &RED))?
            .label("v_cmd - v")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        ch.draw_series(LineSeries::new(errors.iter().map(|e| (e.0, e.2)), &BLUE))?
            .label("omega_cmd - omega")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        ch.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    }
    root.present()?;
    Ok(())
}

/// One curve of a sweep plot ([`sweep_svg`]): (pole, decay rate) points, measured or
/// predicted.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepCurve {
    /// The legend's text.
    pub label: String,
    /// (pole [1/s], decay rate [1/s]); non-finite rates are left out.
    pub points: Vec<(f64, f64)>,
    /// A prediction (a closed form), drawn dashed; a measurement is drawn solid with
    /// its points marked.
    pub predicted: bool,
}

/// Stability sweeps on one figure: the errors' decay rate against the pole, each curve
/// with its label, zero marked (where the errors stop converging) and vertical lines at
/// `marks` (pole, label).
pub fn sweep_svg(
    title: &str,
    curves: &[SweepCurve],
    marks: &[(f64, String)],
    path: &str,
) -> Result<(), String> {
    draw_sweeps(title, curves, marks, path).map_err(|e| format!("cannot write {path}: {e}"))
}

fn draw_sweeps(
    title: &str,
    curves: &[SweepCurve],
    marks: &[(f64, String)],
    path: &str,
) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (1100, 700)).into_drawing_area();
    root.fill(&WHITE)?;
    let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let points = || curves.iter().flat_map(|c| c.points.iter().filter(finite));
    let (x0, x1) = bounds(points().map(|p| p.0).chain(marks.iter().map(|m| m.0)));
    let (y0, y1) = bounds(points().map(|p| p.1).chain([0.0]));
    let mut ch = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    ch.configure_mesh()
        .x_desc("pole a [1/s]")
        .y_desc("decay rate of the error envelope [1/s]")
        .draw()?;
    ch.draw_series(LineSeries::new([(x0, 0.0), (x1, 0.0)], BLACK.mix(0.5)))?;
    for (m, label) in marks {
        let grey = RGBColor(120, 120, 120);
        ch.draw_series(DashedLineSeries::new([(*m, y0), (*m, y1)], 4, 4, grey.into()))?;
        ch.draw_series(std::iter::once(Text::new(
            label.clone(),
            (*m, y1 - 0.04 * (y1 - y0)),
            ("sans-serif", 13).into_font().color(&grey),
        )))?;
    }
    for (k, c) in curves.iter().enumerate() {
        let color = COLORS[k % COLORS.len()];
        let pts: Vec<(f64, f64)> = c.points.iter().filter(finite).copied().collect();
        let series = if c.predicted {
            ch.draw_series(DashedLineSeries::new(pts, 7, 5, color.stroke_width(2)))?
        } else {
            ch.draw_series(pts.iter().map(|p| Circle::new(*p, 3, color.filled())))?;
            ch.draw_series(LineSeries::new(pts, color.stroke_width(2)))?
        };
        series
            .label(c.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
    }
    ch.configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}
