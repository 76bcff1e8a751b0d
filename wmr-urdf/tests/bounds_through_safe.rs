//! The nav2 export's promise run through wmr's safety layer: inside the velocity and
//! acceleration bounds `wmr export nav2` writes, `wmr::Safe` (wmr-runtime/src/safety.rs)
//! with the robot's own limits scales nothing down.
//!
//! The export argues it by vertices (`wmr_urdf::nav2_bounds`); here the bounds are read
//! back from the YAML nav2 gets and driven through `Safe` with a reference the robot
//! follows exactly (the posture integrated along the commanded body velocity, so the
//! control error is zero and the control velocity is the reference's; castors swing as
//! their commands say): constant velocities at every vertex of the bounded set and at
//! points inside, and ramps from rest at the exported accelerations. Steered wheels are
//! turned first, at rest (a planned stop, `Sample::hold`, for the motion that follows),
//! and the steps are counted from the first one that moves: every one must be
//! `Status::Tracking`.
//!
//! What nav2 cannot be told, jerk and steering rates, `Safe` still enforces: those runs
//! assert that it does, and that the export's comments say so.

mod common;

use common::{num, tree};
use std::path::PathBuf;
use wmr_model::{KindParams, Model};
use wmr_runtime::{
    AxleCase, Controller, Inputs, Kinematics, Limits, Posture, RobotType, Safe, Sample, Status,
    WheelCommand,
};
use wmr_urdf::{MotionModel, nav2, nav2_bounds};

/// The loop's period (s) and its pole (1/s); the error is zero, so the pole only has to
/// be a valid one.
const DT: f64 = 0.01;
const POLE: f64 = 1.0;
/// How near a limit counts as reached: the bound is tight, not just safe.
const TIGHT: f64 = 1e-6;
/// Steps held at a constant velocity once reached.
const HOLD: usize = 100;

/// The reason `nav2` gives for a type 2 or 4 robot whose origin is off its fixed axle.
const OFF_AXLE: &str = "the origin of R is off the fixed wheels' axle, where it moves sideways while turning; nav2's DiffDrive and Ackermann models move their base frame along its X axis only: describe the robot with R on the axle (e.g. import the URDF with --base at a link there)";

/// Every description in the repository's `robots/`, sorted: its path and its text.
fn catalogue() -> Vec<(String, String)> {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = here.parent().expect("the workspace").join("robots");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{e}"));
            (format!("robots/{}", p.file_name().unwrap().to_string_lossy()), text)
        })
        .collect()
}

fn parse(file: &str, text: &str) -> Model {
    Model::parse(file, text).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// The catalogue robots `nav2` exports (the others' refusals are checked in
/// `catalogue_robots_export_or_are_refused_with_the_reason`).
fn exporting() -> Vec<(String, String)> {
    catalogue().into_iter().filter(|(f, t)| nav2(&parse(f, t)).is_ok()).collect()
}

/// The set nav2 samples.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Shape {
    Omni,
    DiffDrive,
    /// `min_turning_r`.
    Ackermann(f64),
}

/// The bounds as written: (vx, vy, wz) (vy 0 unless Omni) and their accelerations;
/// `None` where the file leaves every coordinate to nav2's defaults.
#[derive(Clone, Copy, Debug)]
struct Exported {
    shape: Shape,
    velocity: Option<[f64; 3]>,
    acceleration: Option<[f64; 3]>,
}

/// Reads the bounds back from `nav2`'s YAML, checks that the velocity smoother says the
/// same and that they are the numbers of `nav2_bounds`.
fn exported(m: &Model) -> Exported {
    let file = &m.description.file;
    let text = nav2(m).unwrap_or_else(|e| panic!("{e}"));
    let t = tree(&text);
    let p = &t["controller_server"]["ros__parameters"]["FollowPath"];
    let shape = match p["motion_model"].as_str() {
        Some("Omni") => Shape::Omni,
        Some("DiffDrive") => Shape::DiffDrive,
        Some("Ackermann") => Shape::Ackermann(num(&p["AckermannConstraints"]["min_turning_r"])),
        other => panic!("{file}: motion model {other:?}"),
    };
    let omni = shape == Shape::Omni;
    let get = |k: &str| p.get(k).map(num);
    // Each bound is symmetric: min = -max.
    let pair = |max: &str, min: &str| {
        let (hi, lo) = (get(max), get(min));
        assert_eq!(hi.map(|x| -x), lo, "{file}: {max} and {min}");
        hi
    };
    let lateral = |max: &str, min: Option<&str>| {
        if omni {
            match min {
                Some(min) => pair(max, min),
                None => get(max),
            }
        } else {
            assert!(p.get(max).is_none(), "{file}: {max} outside Omni");
            Some(0.0)
        }
    };
    let v = [pair("vx_max", "vx_min"), lateral("vy_max", None), get("wz_max")];
    let a = [pair("ax_max", "ax_min"), lateral("ay_max", Some("ay_min")), get("az_max")];
    let b = nav2_bounds(m).unwrap();
    let same = match (b.model, shape) {
        (MotionModel::Omni, Shape::Omni) | (MotionModel::DiffDrive, Shape::DiffDrive) => true,
        (MotionModel::Ackermann(a), Shape::Ackermann(r)) => a == r,
        _ => false,
    };
    assert!(same, "{file}: the file's motion model {shape:?} is not nav2_bounds' {:?}", b.model);
    assert_eq!(b.velocity, v, "{file}: the file's velocity bounds are nav2_bounds'");
    assert_eq!(b.acceleration, a, "{file}: the file's acceleration bounds are nav2_bounds'");
    let s = &t["velocity_smoother"]["ros__parameters"];
    let triple = |k: &str| -> Option<Vec<f64>> {
        s.get(k).map(|x| x.as_sequence().unwrap().iter().map(num).collect())
    };
    let all = |x: [Option<f64>; 3], what: &str| -> Option<[f64; 3]> {
        let given = x.iter().filter(|c| c.is_some()).count();
        // vy is 0 for DiffDrive and Ackermann whatever the description says.
        let free = if omni { 0 } else { 1 };
        match given {
            3 => Some(x.map(Option::unwrap)),
            n if n == free => None,
            _ => panic!("{file}: {what} bounded in some coordinates only: {x:?}"),
        }
    };
    let velocity = all(v, "velocity");
    let acceleration = all(a, "acceleration");
    let neg = |x: [f64; 3]| x.iter().map(|c| if *c == 0.0 { 0.0 } else { -c }).collect();
    assert_eq!(triple("max_velocity"), velocity.map(|x| x.to_vec()), "{file}: max_velocity");
    assert_eq!(triple("min_velocity"), velocity.map(neg), "{file}: min_velocity");
    assert_eq!(triple("max_accel"), acceleration.map(|x| x.to_vec()), "{file}: max_accel");
    assert_eq!(triple("max_decel"), acceleration.map(neg), "{file}: max_decel");
    if velocity.is_none() {
        assert!(text.contains("      # vx_max: the description sets no"), "{text}");
    }
    if acceleration.is_none() {
        assert!(text.contains("      # ax_max: the description sets no"), "{text}");
    }
    Exported { shape, velocity, acceleration }
}

/// The vertices of the set nav2 samples, written again from the exported numbers: the
/// box, cut for Ackermann by |wz| <= |vx| / min_turning_r (whose corners are then
/// (vx, +/-min(wz, vx / r)) and, where wz binds first, (wz r, +/-wz)).
fn vertices(shape: Shape, [vx, vy, wz]: [f64; 3]) -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for su in [1.0, -1.0] {
        for sw in [1.0, -1.0] {
            match shape {
                Shape::Omni => {
                    for sv in [1.0, -1.0] {
                        out.push([su * vx, sv * vy, sw * wz]);
                    }
                }
                Shape::DiffDrive => out.push([su * vx, 0.0, sw * wz]),
                Shape::Ackermann(r) => {
                    let w = wz.min(vx / r);
                    out.push([su * vx, 0.0, sw * w]);
                    if w < vx / r {
                        out.push([su * w * r, 0.0, sw * w]);
                    }
                }
            }
        }
    }
    out
}

/// Points of the set that are no vertex: the middle of each face the axes cross, and a
/// few inside.
fn inside(shape: Shape, [vx, vy, wz]: [f64; 3]) -> Vec<[f64; 3]> {
    match shape {
        Shape::Omni => vec![
            [vx, 0.0, 0.0],
            [-vx, 0.0, 0.0],
            [0.0, vy, 0.0],
            [0.0, -vy, 0.0],
            [0.0, 0.0, wz],
            [0.0, 0.0, -wz],
            [0.5 * vx, 0.5 * vy, 0.5 * wz],
            [-0.5 * vx, 0.5 * vy, -0.5 * wz],
            [0.7 * vx, -0.4 * vy, 0.3 * wz],
        ],
        Shape::DiffDrive => vec![
            [vx, 0.0, 0.0],
            [-vx, 0.0, 0.0],
            [0.0, 0.0, wz],
            [0.0, 0.0, -wz],
            [0.5 * vx, 0.0, 0.5 * wz],
            [-0.3 * vx, 0.0, 0.8 * wz],
        ],
        Shape::Ackermann(r) => vec![
            [vx, 0.0, 0.0],
            [-vx, 0.0, 0.0],
            [0.5 * vx, 0.0, 0.5 * wz.min(vx / r)],
            [-0.6 * vx, 0.0, -0.5 * wz.min(0.6 * vx / r)],
        ],
    }
}

/// Accelerations from rest nav2 may command: the vertices of the acceleration box
/// (for Ackermann those that stay in |wz| <= |vx| / r from rest) and each axis alone.
fn accelerations(shape: Shape, [ax, ay, az]: [f64; 3]) -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for su in [1.0, -1.0] {
        for sw in [1.0, -1.0] {
            match shape {
                Shape::Omni => {
                    for sv in [1.0, -1.0] {
                        out.push([su * ax, sv * ay, sw * az]);
                    }
                    out.push([0.0, 0.0, sw * az]);
                }
                Shape::DiffDrive => {
                    out.push([su * ax, 0.0, sw * az]);
                    out.push([0.0, 0.0, sw * az]);
                }
                Shape::Ackermann(r) => out.push([su * ax, 0.0, sw * az.min(ax / r)]),
            }
        }
        out.push([su * ax, 0.0, 0.0]);
        if shape == Shape::Omni {
            out.push([0.0, su * ay, 0.0]);
        }
    }
    out.dedup();
    out
}

/// What a run measured over its moving steps, each as a fraction of its limit (0 where
/// the robot has none).
#[derive(Clone, Debug, Default)]
struct Measured {
    /// Steps that were not `Status::Tracking`: step, status, commanded (u, v, w).
    bad: Vec<(usize, Status<f64>, [f64; 3])>,
    moving: usize,
    /// Largest |phi_dot| of a driven wheel over `wheel_speed`, and which wheel at which
    /// velocity.
    wheel_speed: f64,
    wheel_speed_at: (String, [f64; 3]),
    /// |(u, v)| over `linear_speed`, |w| over `angular_speed`.
    speed: f64,
    turn: f64,
    /// A driven wheel's (not a castor's) |phi_dot change| / (wheel_acceleration dt), and
    /// the body's.
    wheel_acceleration: f64,
    acceleration: f64,
    turn_acceleration: f64,
}

impl Measured {
    fn merge(&mut self, o: &Measured) {
        self.bad.extend(o.bad.iter().copied());
        self.moving += o.moving;
        if o.wheel_speed > self.wheel_speed {
            self.wheel_speed = o.wheel_speed;
            self.wheel_speed_at = o.wheel_speed_at.clone();
        }
        self.speed = self.speed.max(o.speed);
        self.turn = self.turn.max(o.turn);
        self.wheel_acceleration = self.wheel_acceleration.max(o.wheel_acceleration);
        self.acceleration = self.acceleration.max(o.acceleration);
        self.turn_acceleration = self.turn_acceleration.max(o.turn_acceleration);
    }

    /// The smallest scale Safe applied (1 if none).
    fn worst_scale(&self) -> f64 {
        self.bad
            .iter()
            .map(|(_, s, _)| match s {
                Status::Scaled(s) => *s,
                _ => 0.0,
            })
            .fold(1.0, f64::min)
    }
}

/// A `Safe` loop on one robot whose posture follows the reference exactly.
struct Run<'a> {
    m: &'a Model,
    safe: Safe<&'a Model>,
    posture: Posture,
    /// Per wheel the sensed angle (castors; the other entries are ignored).
    sensed: Vec<f64>,
    /// The previous moving step's wheels and body velocity.
    last: Option<(Vec<WheelCommand>, [f64; 3])>,
    limits: Limits,
    out: Measured,
}

/// The sample of a reference at posture `p` moving with body velocity (u, v, w): the
/// posture is the reference, its velocity the commanded one (w_t = w: the turning rate
/// of the path of the origin for the on-axle robots, whose heading is the path's).
fn sample(p: &Posture, [u, v, w]: [f64; 3], hold: bool) -> Sample {
    let (s, c) = p.theta.sin_cos();
    let (vx, vy) = (u * c - v * s, u * s + v * c);
    let v_t = vx.hypot(vy);
    let moving = v_t > 0.0;
    Sample {
        x: p.x,
        y: p.y,
        theta: p.theta,
        vx,
        vy,
        omega: w,
        chi: if moving { vy.atan2(vx) } else { p.theta },
        v_t,
        w_t: w,
        kappa: if moving { w / v_t } else { 0.0 },
        hold,
    }
}

/// The posture after `dt` at constant body velocity (an exact arc).
fn advance(p: &Posture, [u, v, w]: [f64; 3], dt: f64) -> Posture {
    let (dx, dy) = if w == 0.0 {
        (u * dt, v * dt)
    } else {
        let (s, c) = (w * dt).sin_cos();
        ((u * s - v * (1.0 - c)) / w, (u * (1.0 - c) + v * s) / w)
    };
    let (s, c) = p.theta.sin_cos();
    Posture::new(p.x + dx * c - dy * s, p.y + dx * s + dy * c, p.theta + w * dt)
}

impl<'a> Run<'a> {
    fn new(m: &'a Model, limits: Limits) -> Self {
        let controller = Controller::new(m, &[POLE], DT).unwrap();
        let safe = Safe::new(controller, Some(limits)).unwrap_or_else(|e| panic!("{e:?}"));
        Run {
            m,
            safe,
            posture: Posture::new(1.0, -2.0, 0.3),
            sensed: m.initial_angles(),
            last: None,
            limits,
            out: Measured::default(),
        }
    }

    /// At rest, the steering turned for the motion `eta` that follows (a planned stop):
    /// until Safe tracks again, with every driven wheel at zero.
    fn settle(&mut self, eta: [f64; 3]) {
        for _ in 0..2000 {
            let s = sample(&self.posture, eta, true);
            let out = self
                .safe
                .step(Inputs { sensed: &self.sensed, ..Inputs::new(Some(&s), &self.posture) })
                .unwrap();
            let driven = self.m.description.wheels.iter().map(|w| w.driven);
            assert!(
                out.wheels.iter().zip(driven).all(|(w, d)| !d || w.phi_dot() == 0.0),
                "{}: at rest while steering",
                self.m.description.file
            );
            if out.status == Status::Tracking {
                return;
            }
        }
        panic!("{}: the steering never settled for {eta:?}", self.m.description.file);
    }

    /// One moving step at body velocity `eta`; the robot then moves exactly so.
    fn step(&mut self, k: usize, eta: [f64; 3]) {
        let s = sample(&self.posture, eta, false);
        let out = self
            .safe
            .step(Inputs { sensed: &self.sensed, ..Inputs::new(Some(&s), &self.posture) })
            .unwrap();
        let m = self.m;
        let l = &self.limits;
        let o = &mut self.out;
        o.moving += 1;
        if out.status != Status::Tracking {
            o.bad.push((k, out.status, eta));
        }
        let (st, ct) = self.posture.theta.sin_cos();
        let v = out.velocity;
        let body = [v.vx * ct + v.vy * st, -v.vx * st + v.vy * ct, v.omega];
        let ratio = |x: f64, limit: Option<f64>| limit.map_or(0.0, |l| x / l);
        for (i, (w, d)) in out.wheels.iter().zip(&m.description.wheels).enumerate() {
            if !d.driven {
                continue;
            }
            let r = ratio(w.phi_dot().abs(), l.wheel_speed);
            if r > o.wheel_speed {
                o.wheel_speed = r;
                o.wheel_speed_at = (d.name.clone(), eta);
            }
            if let Some((was, _)) = &self.last
                && !matches!(w, WheelCommand::Castor(_))
            {
                let change = (w.phi_dot() - was[i].phi_dot()).abs();
                o.wheel_acceleration =
                    o.wheel_acceleration.max(ratio(change, l.wheel_acceleration.map(|a| a * DT)));
            }
        }
        o.speed = o.speed.max(ratio(body[0].hypot(body[1]), l.linear_speed));
        o.turn = o.turn.max(ratio(body[2].abs(), l.angular_speed));
        let before = self.last.as_ref().map_or([0.0; 3], |(_, b)| *b);
        let dv = (body[0] - before[0]).hypot(body[1] - before[1]);
        o.acceleration = o.acceleration.max(ratio(dv, l.linear_acceleration.map(|a| a * DT)));
        o.turn_acceleration = o
            .turn_acceleration
            .max(ratio((body[2] - before[2]).abs(), l.angular_acceleration.map(|a| a * DT)));
        // Castors swing as commanded.
        for (a, w) in self.sensed.iter_mut().zip(out.wheels) {
            if let WheelCommand::Castor(c) = w {
                *a = c.beta + c.beta_dot * DT;
            }
        }
        self.last = Some((out.wheels.to_vec(), body));
        self.posture = advance(&self.posture, eta, DT);
    }

    /// Settles for the first step's motion, then moves along `profile` (steps 1..=n).
    fn drive(mut self, profile: impl Fn(usize) -> [f64; 3], n: usize) -> Self {
        self.settle(profile(1));
        for k in 1..=n {
            self.step(k, profile(k));
        }
        self
    }

    /// At constant velocity `eta`: each driven castor at every angle in turn (a castor's
    /// angle is whatever its swing left, its rate bounded over every one), among them
    /// the one whose plane the steering axis moves along, which turns it fastest.
    fn sweep_castors(mut self, eta: [f64; 3], k0: usize) -> Self {
        let [u, v, w] = eta;
        let mut k = k0;
        for (i, d) in self.m.description.wheels.iter().enumerate() {
            let KindParams::Castor { delta, .. } = d.params else { continue };
            if !d.driven {
                continue;
            }
            // The axis moves at (u - w y, v + w x); the wheel rolls along (-sin b, cos b),
            // b = beta + delta.
            let along = (-(u - w * d.y)).atan2(v + w * d.x) - delta;
            let mut angles: Vec<f64> =
                (0..24).map(|j| j as f64 * std::f64::consts::PI / 12.0).collect();
            angles.extend([along, along + std::f64::consts::PI]);
            for a in angles {
                self.sensed[i] = a;
                k += 1;
                self.step(k, eta);
            }
        }
        self
    }
}

/// How long a smooth start to `eta` takes (s): 3 t^2 - 2 t^3 over T, whose peak
/// acceleration 1.5 |eta| / T is half the exported one per coordinate, whose jerk 6 |eta|
/// / T^2 is half the robot's jerk limits; at least 0.5 s.
fn approach_time(eta: [f64; 3], acceleration: Option<[f64; 3]>, l: &Limits) -> f64 {
    let mut t: f64 = 0.5;
    if let Some(a) = acceleration {
        for (x, a) in eta.iter().zip(a) {
            if a > 0.0 {
                t = t.max(3.0 * x.abs() / a);
            }
        }
    }
    if let Some(j) = l.linear_jerk {
        t = t.max((12.0 * eta[0].hypot(eta[1]) / j).sqrt());
    }
    if let Some(j) = l.angular_jerk {
        t = t.max((12.0 * eta[2].abs() / j).sqrt());
    }
    t
}

/// Constant velocity `eta` (reached smoothly from rest with the steering set for it,
/// every step counted), held, then with the driven castors at every angle.
fn hold(m: &Model, limits: Limits, e: &Exported, eta: [f64; 3]) -> Measured {
    let t = approach_time(eta, e.acceleration, &limits);
    let n = (t / DT).ceil() as usize;
    let profile = |k: usize| {
        let x = (k as f64 / n as f64).min(1.0);
        let s = x * x * (3.0 - 2.0 * x);
        eta.map(|c| c * s)
    };
    let run = Run::new(m, limits).drive(profile, n + HOLD);
    run.sweep_castors(eta, n + HOLD).out
}

/// From rest at acceleration `a` (steering set for it) until a coordinate reaches its
/// velocity bound, then held.
fn ramp(m: &Model, limits: Limits, v: [f64; 3], a: [f64; 3]) -> Measured {
    let t =
        (0..3).filter(|&i| a[i] != 0.0).map(|i| v[i] / a[i].abs()).fold(f64::INFINITY, f64::min);
    let n = (t / DT).ceil() as usize + HOLD;
    let profile = |k: usize| {
        let s = (k as f64 * DT).min(t);
        a.map(|c| c * s)
    };
    Run::new(m, limits).drive(profile, n).out
}

/// From rest to the velocity vertex `target`, each coordinate at its own exported
/// acceleration as the velocity smoother ramps them (wz also within |vx| / r for
/// Ackermann, as MPPI's motion model clamps it), then held.
fn ramp_to(m: &Model, limits: Limits, e: &Exported, target: [f64; 3]) -> Measured {
    let a = e.acceleration.unwrap();
    let t = (0..3).filter(|&i| a[i] > 0.0).map(|i| target[i].abs() / a[i]).fold(0.0, f64::max);
    let n = (t / DT).ceil() as usize + HOLD;
    let profile = |k: usize| {
        let time = k as f64 * DT;
        let mut eta = [0.0; 3];
        for i in 0..3 {
            eta[i] = target[i].signum() * (a[i] * time).min(target[i].abs());
        }
        if let Shape::Ackermann(r) = e.shape {
            eta[2] = eta[2].signum() * eta[2].abs().min(eta[0].abs() / r);
        }
        eta
    };
    Run::new(m, limits).drive(profile, n).out
}

/// Ackermann at speed, where the corner (ax, az) of the acceleration box is reachable:
/// from (vx, 0, -w) (w = min(wz, vx / r), reached smoothly) braking at ax while wz
/// swings at az to 0 (`full`: on to +w), as long as |wz| <= |vx| / r holds, then held;
/// each sign.
fn swing(m: &Model, limits: Limits, e: &Exported, r: f64, full: bool) -> Vec<(String, Measured)> {
    let ([vx, _, wz], [ax, _, az]) = (e.velocity.unwrap(), e.acceleration.unwrap());
    let w = wz.min(vx / r);
    let turn = if full { 2.0 * w } else { w };
    let tau = (turn / az).min((vx - r * w) / ax);
    let mut out = Vec::new();
    for su in [1.0, -1.0] {
        for sw in [1.0, -1.0] {
            let start = [su * vx, 0.0, -sw * w];
            let acc = [-su * ax, 0.0, sw * az];
            let n0 = (approach_time(start, e.acceleration, &limits) / DT).ceil() as usize;
            let n1 = (tau / DT).floor() as usize;
            let profile = |k: usize| {
                if k <= n0 + HOLD {
                    let x = (k as f64 / n0 as f64).min(1.0);
                    let s = x * x * (3.0 - 2.0 * x);
                    start.map(|c| c * s)
                } else {
                    let t = ((k - n0 - HOLD) as f64 * DT).min(n1 as f64 * DT);
                    [start[0] + acc[0] * t, 0.0, start[2] + acc[2] * t]
                }
            };
            let o = Run::new(m, limits).drive(profile, n0 + 2 * HOLD + n1).out;
            out.push((format!("swing at speed from {start:?} at {acc:?} for {tau} s"), o));
        }
    }
    out
}

/// Every step Tracking, or a report of the cases that were not.
fn failures(what: &str, cases: &[(String, Measured)]) -> Vec<String> {
    cases
        .iter()
        .filter(|(_, o)| !o.bad.is_empty())
        .map(|(case, o)| {
            let (k, s, eta) = o.bad[0];
            format!(
                "{what} {case}: {} of {} moving steps not Tracking, the first at step {k}: {s:?} at (u, v, w) = {eta:?}; smallest scale {}",
                o.bad.len(),
                o.moving,
                o.worst_scale()
            )
        })
        .collect()
}

/// Every vertex and the points inside, each held; the failures and what the vertices
/// measured.
fn velocity_cases(what: &str, m: &Model, l: Limits, e: &Exported) -> (Vec<String>, Measured) {
    let v = e.velocity.unwrap();
    let mut cases = Vec::new();
    let mut at_vertices = Measured::default();
    for eta in vertices(e.shape, v) {
        let o = hold(m, l, e, eta);
        at_vertices.merge(&o);
        cases.push((format!("vertex {eta:?}"), o));
    }
    for eta in inside(e.shape, v) {
        cases.push((format!("inside {eta:?}"), hold(m, l, e, eta)));
    }
    report(what, "vertices", &at_vertices);
    (failures(what, &cases), at_vertices)
}

/// The ramps: from rest at each acceleration of `accelerations`, to each velocity
/// vertex axis by axis, and for Ackermann the swings at speed; the failures and what
/// they measured.
fn ramp_cases(what: &str, m: &Model, l: Limits, e: &Exported) -> (Vec<String>, Measured) {
    let (v, a) = (e.velocity.unwrap(), e.acceleration.unwrap());
    let mut cases = Vec::new();
    for acc in accelerations(e.shape, a) {
        cases.push((format!("ramp at {acc:?}"), ramp(m, l, v, acc)));
    }
    for target in vertices(e.shape, v) {
        cases.push((format!("ramp axis by axis to {target:?}"), ramp_to(m, l, e, target)));
    }
    if let Shape::Ackermann(r) = e.shape {
        cases.extend(swing(m, l, e, r, false));
    }
    let mut all = Measured::default();
    for (_, o) in &cases {
        all.merge(o);
    }
    report(what, "ramps", &all);
    (failures(what, &cases), all)
}

/// The bound is tight: at some vertex a driven wheel turns at `wheel_speed` (within
/// `TIGHT`), or else every bound is the robot's own speed limit, which the body reaches
/// there; nothing exceeds a limit.
fn assert_tight(what: &str, l: &Limits, at: &Measured) {
    let wheel = at.wheel_speed >= 1.0 - TIGHT;
    let body = (l.linear_speed.is_some() && at.speed >= 1.0 - TIGHT)
        && (l.angular_speed.is_some() && at.turn >= 1.0 - TIGHT);
    assert!(
        wheel || body,
        "{what}: no vertex reaches a limit: wheel_speed {} ({:?}), linear_speed {}, angular_speed {}",
        at.wheel_speed,
        at.wheel_speed_at,
        at.speed,
        at.turn
    );
    for (x, limit) in [(at.wheel_speed, "wheel_speed"), (at.speed, "speed"), (at.turn, "turn")] {
        assert!(x <= 1.0 + 1e-12, "{what}: {limit} exceeded: {x}");
    }
}

/// The same for the accelerations over the ramps, where `Safe` enforces every driven
/// wheel's: a wheel at `wheel_acceleration`, or every bound the body's own limit.
/// (`Safe` does not enforce a castor's acceleration, which its swing changes, while the
/// export bounds it by the castor's rate over every angle: with a driven castor the
/// other wheels may stay below theirs, and only the fractions are reported.)
fn assert_tight_acceleration(what: &str, m: &Model, l: &Limits, all: &Measured) {
    let castor = m
        .description
        .wheels
        .iter()
        .any(|w| w.driven && matches!(w.params, KindParams::Castor { .. }));
    let wheel = all.wheel_acceleration >= 1.0 - TIGHT;
    let body = (l.linear_acceleration.is_some() && all.acceleration >= 1.0 - TIGHT)
        && (l.angular_acceleration.is_some() && all.turn_acceleration >= 1.0 - TIGHT);
    assert!(
        castor || wheel || body,
        "{what}: no ramp reaches an acceleration limit: wheel {}, linear {}, angular {}",
        all.wheel_acceleration,
        all.acceleration,
        all.turn_acceleration
    );
    let tight = [all.wheel_acceleration, all.acceleration, all.turn_acceleration];
    assert!(tight.iter().all(|x| *x <= 1.0 + 1e-12), "{what}: an acceleration exceeded: {tight:?}");
}

fn report(what: &str, kind: &str, m: &Measured) {
    println!(
        "{what} {kind}: {} moving steps; largest fractions of the limits: wheel_speed {:.15} ({} at {:?}), linear_speed {:.15}, angular_speed {:.15}, wheel_acceleration {:.15}, linear_acceleration {:.15}, angular_acceleration {:.15}",
        m.moving,
        m.wheel_speed,
        m.wheel_speed_at.0,
        m.wheel_speed_at.1,
        m.speed,
        m.turn,
        m.wheel_acceleration,
        m.acceleration,
        m.turn_acceleration
    );
}

/// The robot's own limits (its description's, which `Safe::new` takes by default).
fn own(m: &Model) -> Limits {
    Kinematics::limits(&m)
}

/// Its limits without the jerk limits, which nav2 has no parameter for (see
/// `ramps_with_the_robots_jerk_limits`).
fn without_jerk(m: &Model) -> Limits {
    Limits { linear_jerk: None, angular_jerk: None, ..own(m) }
}

/// Limits for the catalogue robots that have none, so that every geometry is covered:
/// the wheels' alone (every bound then from `wheel_speed` and `wheel_acceleration`),
/// and those of tests/safety.rs (wmr's own safety tests) less their steering rate, with
/// the body's too.
const ADDED: [(&str, &str); 2] = [
    ("wheel limits", "limits: {wheel_speed: 4.0, wheel_acceleration: 20.0}\n"),
    (
        "safety.rs limits",
        "limits: {wheel_speed: 4.0, wheel_acceleration: 20.0, linear_speed: 0.4, angular_speed: 0.6, linear_acceleration: 1.0, angular_acceleration: 2.0, timeout: 0.1}\n",
    ),
];

/// A robot to run: what to call it, its model (its description's limits) and its
/// exported bounds.
struct Robot {
    what: String,
    m: Model,
    e: Exported,
}

/// The catalogue robots `nav2` exports with a velocity bound, with their own limits.
fn own_robots() -> Vec<Robot> {
    let mut out = Vec::new();
    for (file, text) in exporting() {
        let m = parse(&file, &text);
        let e = exported(&m);
        let l = own(&m);
        if e.velocity.is_none() {
            // No speed limit, no velocity bound: Safe has none to scale by either.
            assert_eq!(
                (l.wheel_speed, l.linear_speed, l.angular_speed),
                (None, None, None),
                "{file}: unbounded velocity, yet speed limits"
            );
            assert_eq!(
                (l.wheel_acceleration, l.linear_acceleration, l.angular_acceleration),
                (None, None, None),
                "{file}: no velocity bound, yet acceleration limits"
            );
            continue;
        }
        out.push(Robot { what: file, m, e });
    }
    assert!(out.len() >= 2, "{:?}", out.iter().map(|r| &r.what).collect::<Vec<_>>());
    out
}

/// The catalogue robots `nav2` exports that have no limits, each with each of `ADDED`.
fn added_robots() -> Vec<Robot> {
    let mut out = Vec::new();
    for (file, text) in exporting() {
        if parse(&file, &text).description.limits != Limits::NONE {
            continue;
        }
        for (name, limits) in ADDED {
            let m = parse(&file, &format!("{text}{limits}"));
            let e = exported(&m);
            out.push(Robot { what: format!("{file} ({name})"), m, e });
        }
    }
    assert!(out.len() >= 2 * 6, "{:?}", out.iter().map(|r| &r.what).collect::<Vec<_>>());
    out
}

#[test]
fn catalogue_robots_export_or_are_refused_with_the_reason() {
    let (mut exported_n, mut refused) = (0, Vec::new());
    for (file, text) in catalogue() {
        let m = parse(&file, &text);
        match nav2(&m) {
            Ok(_) => {
                exported_n += 1;
                exported(&m);
            }
            Err(e) => {
                // Only DiffDrive and Ackermann robots are refused, and these for the
                // origin of R off their fixed axle.
                let t = m.class.robot_type;
                assert!(matches!(t, RobotType::Type2 | RobotType::Type4), "{file}: {e}");
                assert_eq!(m.class.axle, AxleCase::OffAxle, "{file}: {e}");
                assert_eq!((e.file.as_str(), e.wheel.as_deref()), (file.as_str(), None));
                assert_eq!(e.message, OFF_AXLE, "{file}");
                refused.push(file);
            }
        }
    }
    println!("exported: {exported_n}, refused: {refused:?}");
    assert!(exported_n > 0 && !refused.is_empty());
}

/// With the robot's own limits: every vertex of the exported velocity set and points
/// inside it, reached smoothly from rest and held, pass `Safe` unscaled, and at some
/// vertex a limit is reached (within 1e-6).
#[test]
fn vertices_pass_safe_unscaled() {
    let mut bad = Vec::new();
    for r in own_robots() {
        let l = own(&r.m);
        let (f, at) = velocity_cases(&r.what, &r.m, l, &r.e);
        bad.extend(f);
        assert_tight(&r.what, &l, &at);
    }
    assert!(bad.is_empty(), "Safe scaled inside the exported bounds:\n{}", bad.join("\n"));
}

/// With the robot's own limits less its jerk limits (`ramps_with_the_robots_jerk_limits`):
/// ramps from rest at the exported accelerations pass `Safe` unscaled, and some ramp
/// reaches an acceleration limit.
#[test]
fn ramps_pass_safe_unscaled() {
    let mut bad = Vec::new();
    for r in own_robots() {
        let l = without_jerk(&r.m);
        if r.e.acceleration.is_none() {
            assert_eq!(
                (l.wheel_acceleration, l.linear_acceleration, l.angular_acceleration),
                (None, None, None),
                "{}: unbounded acceleration, yet acceleration limits",
                r.what
            );
            continue;
        }
        let (f, all) = ramp_cases(&r.what, &r.m, l, &r.e);
        bad.extend(f);
        assert_tight_acceleration(&r.what, &r.m, &l, &all);
    }
    assert!(bad.is_empty(), "Safe scaled inside the exported bounds:\n{}", bad.join("\n"));
}

/// Every other geometry, with the limits of `ADDED`: vertices, points inside and ramps
/// pass `Safe` unscaled, the bounds tight.
#[test]
fn with_added_limits_every_geometry_passes_safe_unscaled() {
    let mut bad = Vec::new();
    for r in added_robots() {
        let l = own(&r.m);
        let e = r.e;
        let (f, at) = velocity_cases(&r.what, &r.m, l, &e);
        bad.extend(f);
        assert_tight(&r.what, &l, &at);
        let (f, all) = ramp_cases(&r.what, &r.m, l, &e);
        bad.extend(f);
        assert_tight_acceleration(&r.what, &r.m, &l, &all);
    }
    assert!(bad.is_empty(), "Safe scaled inside the exported bounds:\n{}", bad.join("\n"));
}

/// The robot's own jerk limits, which nav2 cannot express: its velocity smoother
/// changes the acceleration in one step, so a ramp from rest at ax_max is scaled at its
/// first step to the jerk's bound, s ax dt <= j dt^2, s = j dt / ax (car.yaml: 10 x 0.01
/// / 2.70545 = 0.03696), and the export says so in a comment.
#[test]
fn jerk_limits_are_no_nav2_bound_and_the_export_says_so() {
    let mut jerky = 0;
    for r in own_robots() {
        let l = own(&r.m);
        let (Some(j), Some(a)) = (l.linear_jerk, r.e.acceleration) else { continue };
        jerky += 1;
        let text = nav2(&r.m).unwrap();
        let note =
            "has no nav2 parameter: wmr's safety layer scales a step of the acceleration to it";
        assert!(
            text.contains(&format!("# limits.linear_jerk ({} m/s^3) {note}", fmt(j))),
            "{text}"
        );
        let v = r.e.velocity.unwrap();
        let o = ramp(&r.m, l, v, [a[0], 0.0, 0.0]);
        let (k, status, _) = o.bad[0];
        let expected = j * DT / a[0];
        assert_eq!(k, 1, "{}: {status:?}", r.what);
        let Status::Scaled(s) = status else { panic!("{}: {status:?}", r.what) };
        assert!((s - expected).abs() < 1e-9 * expected, "{}: {s} against {expected}", r.what);
    }
    assert!(jerky > 0);
}

/// A number as the export writes it.
fn fmt(x: f64) -> String {
    let t = format!("{x}");
    if t.contains('.') || t.contains('e') { t } else { format!("{t}.0") }
}

/// The limits of tests/safety.rs with their steering rate (2 rad/s).
const STEERING: &str = "limits: {wheel_speed: 4.0, wheel_acceleration: 20.0, steering_rate: 2.0, linear_speed: 0.4, angular_speed: 0.6, linear_acceleration: 1.0, angular_acceleration: 2.0, timeout: 0.1}\n";

/// A steering rate limit, which nav2 cannot express either: a change of direction
/// inside the bounds may turn a steered wheel faster than it may turn. The car's own
/// limits (less jerk), swinging wz from -w to +w at az_max while braking at ax_max from
/// vx_max; and the steered catalogue robots with the limits of tests/safety.rs, ramped
/// axis by axis to the velocity vertices.
#[test]
fn steering_rate_is_no_nav2_bound() {
    let car = own_robots().into_iter().find(|r| r.what.contains("car")).unwrap();
    let text = nav2(&car.m).unwrap();
    assert!(text.contains("# limits.steering_rate (0.8 rad/s) has no nav2 parameter: where a change of velocity inside these bounds needs steering faster, wmr's safety layer slows the robot until the wheels catch up."), "{text}");
    let mut bad = Vec::new();
    for r in own_robots() {
        if let Shape::Ackermann(rho) = r.e.shape
            && r.e.acceleration.is_some()
            && own(&r.m).steering_rate.is_some()
        {
            bad.extend(failures(&r.what, &swing(&r.m, without_jerk(&r.m), &r.e, rho, true)));
        }
    }
    for (file, text) in exporting() {
        let m = parse(&file, &text);
        let steered =
            m.description.wheels.iter().any(|w| matches!(w.params, KindParams::Orientable { .. }));
        if m.description.limits != Limits::NONE || !steered {
            continue;
        }
        let m = parse(&file, &format!("{text}{STEERING}"));
        let e = exported(&m);
        let what = format!("{file} (safety.rs limits with steering_rate)");
        let (f, _) = velocity_cases(&what, &m, own(&m), &e);
        bad.extend(f);
        let (f, _) = ramp_cases(&what, &m, own(&m), &e);
        bad.extend(f);
    }
    // Measured: the car braking from (8, 0, -0.8) at (-2.70545, 0, 1.35273) decelerates
    // 0.93 s in, where its inner front wheel would steer at 0.81 rad/s (limit 0.8); with
    // 2 rad/s the swerve's axis-by-axis ramps scale to 0.934, steered_castors' to 0.
    for robot in ["car.yaml", "swerve.yaml", "steered_castors.yaml"] {
        assert!(bad.iter().any(|b| b.contains(robot)), "{robot} never slowed: {bad:?}");
    }
}
