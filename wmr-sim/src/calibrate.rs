//! Odometry calibration in the spirit of Borenstein's UMBmark: the wheel radii and the
//! geometry scale (track, wheelbase: every position and castor offset together) that
//! make a logged run's wheel readings reproduce its logged postures (absolute fixes,
//! or a gyro's heading alone).
//!
//! The log is the CSV of `wmr simulate --csv` (see [`crate::report::csv`]): `t`, the
//! reference, `x`, `y`, `theta` (here: the measured posture; leave `x`, `y` empty or
//! NaN for a gyro-only log), the errors, then per wheel `NAME_phi_dot_cmd`,
//! `NAME_phi_dot` (the reading used), and for orientable and castor wheels
//! `NAME_beta_cmd`, `NAME_beta`. Row k holds the posture at t_k and the wheel motions
//! over (t_(k-1), t_k]; a castor's angle over that step is row k-1's, its steering
//! rate the difference of the two.
//!
//! Every wheel's rolling row is linear in r phi_dot, so a radius factor is a factor on
//! that wheel's readings; the geometry scale rebuilds the robot (the caller's
//! `build`). The fit is Levenberg-Marquardt on the pose errors of dead reckoning over
//! overlapping windows, each started at the logged posture.

use wmr_runtime::{DeadReckoning, Kinematics, Posture, WheelCommand, WheelKind};

/// A parsed run log.
#[derive(Clone, Debug, PartialEq)]
pub struct Log {
    /// Times (s).
    pub t: Vec<f64>,
    /// Logged postures (x, y NaN where the log has no position).
    pub pose: Vec<Posture>,
    /// Wheel readings over the step ending at each time (the first row's are unused).
    pub readings: Vec<Vec<WheelCommand>>,
    driven: Vec<bool>,
}

impl Log {
    /// Parses the CSV of `wmr simulate --csv` for this robot: its wheels' columns by
    /// name.
    pub fn parse<K: Kinematics<Float = f64>>(robot: &K, text: &str) -> Result<Log, String> {
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header: Vec<&str> = lines.next().ok_or("the log is empty")?.split(',').collect();
        let col = |name: &str| {
            header.iter().position(|h| h.trim() == name).ok_or_else(|| {
                format!(
                    "the log has no column `{name}` (expected the CSV of `wmr simulate --csv` for this robot)"
                )
            })
        };
        let (ct, cx, cy, cth) = (col("t")?, col("x")?, col("y")?, col("theta")?);
        let n = robot.wheel_count();
        let mut wheel_cols = Vec::with_capacity(n);
        for i in 0..n {
            let name = robot.wheel_name(i);
            let phi = col(&format!("{name}_phi_dot"))?;
            let beta = match robot.wheel(i).kind {
                WheelKind::Orientable | WheelKind::Castor => Some(col(&format!("{name}_beta"))?),
                _ => None,
            };
            wheel_cols.push((phi, beta));
        }
        let mut log = Log {
            t: Vec::new(),
            pose: Vec::new(),
            readings: Vec::new(),
            driven: (0..n).map(|i| robot.wheel(i).driven).collect(),
        };
        let mut last_beta = vec![0.0; n];
        for (row, line) in lines.enumerate() {
            let cells: Vec<&str> = line.split(',').collect();
            let num = |c: usize, optional: bool| -> Result<f64, String> {
                let s = cells.get(c).map_or("", |s| s.trim());
                if optional && (s.is_empty() || s.eq_ignore_ascii_case("nan")) {
                    return Ok(f64::NAN);
                }
                s.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| {
                    format!(
                        "row {}: column `{}` is `{s}`, not a finite number",
                        row + 2,
                        header.get(c).map_or("", |h| h.trim())
                    )
                })
            };
            let t = num(ct, false)?;
            if let Some(&prev) = log.t.last()
                && t <= prev
            {
                return Err(format!("row {}: time {t} s does not increase", row + 2));
            }
            let pose = Posture::new(num(cx, true)?, num(cy, true)?, num(cth, false)?);
            let dt = log.t.last().map_or(0.0, |p| t - p);
            let mut read = Vec::with_capacity(n);
            for (i, &(cphi, cbeta)) in wheel_cols.iter().enumerate() {
                let phi = num(cphi, false)?;
                let beta = cbeta.map(|c| num(c, false)).transpose()?.unwrap_or(0.0);
                let w = robot.wheel(i);
                let mut cmd = WheelCommand::rest(w.kind, beta).with_phi_dot(phi);
                if let WheelCommand::Castor(c) = &mut cmd
                    && row > 0
                {
                    c.beta = last_beta[i];
                    c.beta_dot = (beta - last_beta[i]) / dt;
                }
                last_beta[i] = beta;
                read.push(cmd);
            }
            log.t.push(t);
            log.pose.push(pose);
            log.readings.push(read);
        }
        if log.t.len() < 3 {
            return Err("the log needs at least 3 rows".into());
        }
        Ok(log)
    }

    /// Rows.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether the log has no row.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Its length in time (s).
    pub fn duration(&self) -> f64 {
        self.t.last().copied().unwrap_or(0.0) - self.t.first().copied().unwrap_or(0.0)
    }

    /// Whether it logs positions (absolute fixes), not only the heading.
    pub fn has_position(&self) -> bool {
        self.pose.iter().all(|p| p.x.is_finite() && p.y.is_finite())
    }
}

/// What a calibration found.
#[derive(Clone, Debug, PartialEq)]
pub struct Calibration {
    /// Factor on each wheel's radius (file order; 1 for wheels not driven).
    pub radius: Vec<f64>,
    /// Factor on every position (track, wheelbase) and castor offset.
    pub geometry: f64,
    /// Systematic error before: the distance between dead reckoning over the whole log
    /// and the logged end posture (m); the heading's error times the robot's scale for
    /// a gyro-only log.
    pub before: f64,
    /// The same with the corrected values.
    pub after: f64,
    /// Windows fitted.
    pub windows: usize,
}

/// Dead reckoning over rows `from..=to` from the logged posture at `from`, with radius
/// factors `k`.
fn reckon<K: Kinematics<Float = f64>>(
    robot: &K,
    log: &Log,
    k: &[f64],
    from: usize,
    to: usize,
) -> Result<Posture, String> {
    // A gyro-only log has no position: start anywhere, only the heading counts.
    let p = log.pose[from];
    let finite = |v: f64| if v.is_finite() { v } else { 0.0 };
    let mut odo = DeadReckoning::new(Posture::new(finite(p.x), finite(p.y), p.theta));
    let mut read = log.readings[from].clone();
    for j in from + 1..=to {
        for (r, (w, f)) in read.iter_mut().zip(log.readings[j].iter().zip(k)) {
            *r = w.with_phi_dot(w.phi_dot() * f);
        }
        odo.update(robot, &read, log.t[j] - log.t[j - 1])
            .map_err(|e| format!("row {}: {e}", j + 2))?;
    }
    Ok(odo.posture)
}

/// The end-point error of dead reckoning over the whole log.
fn end_error<K: Kinematics<Float = f64>>(robot: &K, log: &Log, k: &[f64]) -> Result<f64, String> {
    let last = log.len() - 1;
    let p = reckon(robot, log, k, 0, last)?;
    let q = log.pose[last];
    Ok(if log.has_position() {
        (p.x - q.x).hypot(p.y - q.y)
    } else {
        (p.theta - q.theta).abs() * robot.scale()
    })
}

/// Fits the radius factors of the driven wheels and the geometry scale on windows of
/// `window` seconds (overlapping by half). `build(scale)` gives the robot with every
/// position scaled.
pub fn calibrate<K, B>(log: &Log, window: f64, build: B) -> Result<Calibration, String>
where
    K: Kinematics<Float = f64>,
    B: Fn(f64) -> Result<K, String>,
{
    if !(window.is_finite() && window > 0.0) {
        return Err(format!("the window must be positive, found {window} s"));
    }
    let nominal = build(1.0)?;
    let n = nominal.wheel_count();
    let driven: Vec<usize> =
        (0..n).filter(|&i| log.driven.get(i).copied().unwrap_or(false)).collect();
    let position = log.has_position();
    // Windows: start rows every window / 2.
    let mut windows = Vec::new();
    let mut start = 0;
    while start < log.len() - 1 {
        let end = log.t.partition_point(|&t| t < log.t[start] + window).min(log.len() - 1);
        if end > start {
            windows.push((start, end));
        }
        let half = log.t.partition_point(|&t| t < log.t[start] + window / 2.0);
        start = half.max(start + 1);
        if end == log.len() - 1 {
            break;
        }
    }
    let scale = nominal.scale();
    let residuals = |params: &[f64]| -> Result<Vec<f64>, String> {
        let robot = build(params[driven.len()])?;
        let mut k = vec![1.0; n];
        for (j, &i) in driven.iter().enumerate() {
            k[i] = params[j];
        }
        let mut out = Vec::with_capacity(windows.len() * 3);
        for &(a, b) in &windows {
            let p = reckon(&robot, log, &k, a, b)?;
            let q = log.pose[b];
            if position {
                out.push(p.x - q.x);
                out.push(p.y - q.y);
            }
            out.push((p.theta - q.theta) * scale);
        }
        Ok(out)
    };
    let m = driven.len() + 1;
    let mut params = vec![1.0; m];
    let mut r = residuals(&params)?;
    let cost = |r: &[f64]| r.iter().map(|x| x * x).sum::<f64>();
    let mut lambda = 1e-6;
    for _ in 0..50 {
        // Jacobian by central differences.
        let h = 1e-6;
        let mut jac = vec![vec![0.0; m]; r.len()];
        for c in 0..m {
            let (mut up, mut down) = (params.clone(), params.clone());
            up[c] += h;
            down[c] -= h;
            let (ru, rd) = (residuals(&up)?, residuals(&down)?);
            for (row, (a, b)) in jac.iter_mut().zip(ru.iter().zip(&rd)) {
                row[c] = (a - b) / (2.0 * h);
            }
        }
        let mut jtj = vec![vec![0.0; m]; m];
        let mut jtr = vec![0.0; m];
        for (row, ri) in jac.iter().zip(&r) {
            for a in 0..m {
                jtr[a] -= row[a] * ri;
                for b in 0..m {
                    jtj[a][b] += row[a] * row[b];
                }
            }
        }
        let mut improved = false;
        for _ in 0..10 {
            let mut damped = jtj.clone();
            for a in 0..m {
                damped[a][a] += lambda * (jtj[a][a] + 1e-12);
            }
            let Some(step) = solve(damped, jtr.clone()) else {
                lambda *= 10.0;
                continue;
            };
            let trial: Vec<f64> = params.iter().zip(&step).map(|(p, s)| p + s).collect();
            if trial.iter().any(|p| !(p.is_finite() && *p > 0.0)) {
                lambda *= 10.0;
                continue;
            }
            let rt = residuals(&trial)?;
            if cost(&rt) < cost(&r) {
                let small = step.iter().all(|s| s.abs() < 1e-12);
                params = trial;
                r = rt;
                lambda = (lambda / 10.0).max(1e-12);
                improved = !small;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    let mut k = vec![1.0; n];
    for (j, &i) in driven.iter().enumerate() {
        k[i] = params[j];
    }
    let before = end_error(&nominal, log, &vec![1.0; n])?;
    let after = end_error(&build(params[driven.len()])?, log, &k)?;
    Ok(Calibration {
        radius: k,
        geometry: params[driven.len()],
        before,
        after,
        windows: windows.len(),
    })
}

/// Gaussian elimination with partial pivoting; `None` if singular.
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() < 1e-300 {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        let pivot = a[c].clone();
        for i in c + 1..n {
            let f = a[i][c] / pivot[c];
            for (x, p) in a[i][c..].iter_mut().zip(&pivot[c..]) {
                *x -= f * p;
            }
            b[i] -= f * b[c];
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|j| a[i][j] * x[j]).sum();
        x[i] = (b[i] - s) / a[i][i];
    }
    Some(x)
}
