//! Motors, encoders and skid steer on the command line (issue 12): `wmr ik --actuators`,
//! `wmr fk --encoders`, what `wmr inspect` says of the conversions and of the ICR model,
//! and `wmr simulate --plant` with a wrong icr_factor. The expected numbers are computed
//! here from the descriptions' own gear ratios, units, zeros and couplings (read with a
//! YAML parser, not the model), or derived on paper; a few are worked by hand.

#[path = "../../tests/common/mod.rs"]
mod common;

mod run;

use run::{json, wmr};
use serde_json::Value;
use std::f64::consts::{PI, TAU};

fn text(args: &[&str]) -> String {
    let out = wmr(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// `a` equals `b` to `rel` of `scale` (the size of the terms that make the value, so
/// that a value near zero made of large terms is judged by them).
fn near(a: f64, b: f64, scale: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * scale.max(1e-300)
}

fn num(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("no number `{key}` in {v}"))
}

/// One wheel's conversions, computed from its description's `actuator` block as the
/// README states them: drive rate = kd (phi_dot - coupling beta_dot), steering position
/// = ks (beta - zero), steering rate = ks beta_dot.
#[derive(Debug)]
struct Conversion {
    name: String,
    /// Drive motor units per rad/s (`None`: the wheel is not driven).
    kd: Option<f64>,
    coupling: f64,
    /// Steering units per rad (`None`: the wheel does not steer).
    ks: Option<f64>,
    /// Radians.
    zero: f64,
}

fn yaml(path: &str) -> serde_yaml::Value {
    let text = std::fs::read_to_string(common::repo_root().join(path)).unwrap();
    serde_yaml::from_str(&text).unwrap()
}

fn conversions(path: &str) -> Vec<Conversion> {
    let doc = yaml(path);
    let degrees = doc["angles"].as_str() == Some("degrees");
    let f = |v: &serde_yaml::Value, k: &str, default: f64| v[k].as_f64().unwrap_or(default);
    doc["wheels"]
        .as_sequence()
        .unwrap()
        .iter()
        .map(|w| {
            let kind = w["kind"].as_str().unwrap();
            let driven = w["driven"].as_bool().unwrap_or(true);
            let steers = matches!(kind, "orientable" | "castor");
            let a = &w["actuator"];
            let (d, s) = (&a["drive"], &a["steer"]);
            let sign = |v: &serde_yaml::Value| {
                if v["inverted"].as_bool() == Some(true) { -1.0 } else { 1.0 }
            };
            let drive_unit = match d["unit"].as_str().unwrap_or("rad/s") {
                "rad/s" => 1.0,
                "rpm" => 60.0 / TAU,
                "counts/s" => f(d, "counts_per_rev", f64::NAN) / TAU,
                u => panic!("unit {u}"),
            };
            let steer_unit = match s["unit"].as_str().unwrap_or("rad") {
                "rad" => 1.0,
                "deg" => 180.0 / PI,
                "counts" => f(s, "counts_per_rev", f64::NAN) / TAU,
                u => panic!("unit {u}"),
            };
            let zero = f(s, "zero", 0.0) * if degrees { PI / 180.0 } else { 1.0 };
            Conversion {
                name: w["name"].as_str().unwrap().to_string(),
                kd: driven.then(|| sign(d) * f(d, "ratio", 1.0) * drive_unit),
                coupling: if driven && steers { f(a, "coupling", 0.0) } else { 0.0 },
                ks: steers.then(|| sign(s) * f(s, "ratio", 1.0) * steer_unit),
                zero: if steers { zero } else { 0.0 },
            }
        })
        .collect()
}

/// Checks every wheel entry of `wmr ik --actuators --json` against the conversions
/// applied to the entry's own phi_dot and beta and the steering rates given; the number
/// of values checked.
fn check_set_points(path: &str, out: &Value, rates: &[(&str, f64)]) -> usize {
    let conv = conversions(path);
    let wheels = out["wheels"].as_array().unwrap();
    assert_eq!(wheels.len(), conv.len());
    let mut checked = 0;
    for (w, c) in wheels.iter().zip(&conv) {
        assert_eq!(w["name"], c.name.as_str());
        let rate = rates.iter().find(|(n, _)| *n == c.name).map_or(0.0, |r| r.1);
        let phi = num(w, "phi_dot");
        match c.kd {
            Some(kd) => {
                let want = kd * (phi - c.coupling * rate);
                let scale = kd.abs() * (phi.abs() + (c.coupling * rate).abs());
                assert!(near(num(w, "drive"), want, scale, 1e-9), "{path} {w}: drive {want}");
                checked += 1;
            }
            None => assert!(w.get("drive").is_none(), "{path}: {w}"),
        }
        match c.ks {
            Some(ks) => {
                let beta = num(w, "beta");
                let want = ks * (beta - c.zero);
                let scale = ks.abs() * (beta.abs() + c.zero.abs());
                assert!(near(num(w, "steer"), want, scale, 1e-9), "{path} {w}: steer {want}");
                let want = ks * rate;
                assert!(near(num(w, "steer_rate"), want, want.abs(), 1e-9), "{w}: {want}");
                checked += 2;
            }
            None => assert!(w.get("steer").is_none() && w.get("steer_rate").is_none(), "{w}"),
        }
    }
    checked
}

fn ik_actuators(path: &str, posture: &str, velocity: &str, rates: &[(&str, f64)]) -> Value {
    let given: Vec<String> = rates.iter().map(|(n, r)| format!("{n}={r}")).collect();
    let mut args = vec!["ik", path, "--posture", posture, "--velocity", velocity, "--actuators"];
    for g in &given {
        args.extend(["--steering-rate", g.as_str()]);
    }
    args.push("--json");
    json(&args)
}

/// robots/swerve.yaml, SDS MK4i-class modules: drive 6.75:1 in counts/s (2048 counts
/// per motor revolution), steering 150/7:1 in counts from zero = 90 degrees, coupling
/// (50/14) / 6.75: every wheel's set-points against the conversions, with steering
/// rates given for three modules (the coupling enters the drive), and the README's
/// worked numbers.
#[test]
fn ik_actuators_json_gives_the_swerve_set_points_in_counts() {
    let rates = [("front_left", 1.3), ("front_right", -0.8), ("rear_right", 2.5)];
    let out = ik_actuators("robots/swerve.yaml", "1,-2,0.4", "0.4,-0.3,0.7", &rates);
    assert_eq!(check_set_points("robots/swerve.yaml", &out, &rates), 12);
    let out = ik_actuators("robots/swerve.yaml", "0,0,-2.5", "-0.9,0.2,-1.1", &[]);
    assert_eq!(check_set_points("robots/swerve.yaml", &out, &[]), 12);

    // By hand (README, "Motors, encoders and skid steer"). 1 m/s forward on 0.05 m
    // wheels: phi_dot = 20 rad/s; 20 x 6.75 x 2048 / (2 pi) = 276 480 / (2 pi) =
    // 44 003.16 counts/s (the README's 44 003).
    let out = ik_actuators("robots/swerve.yaml", "0,0,0", "1,0,0", &[]);
    for w in out["wheels"].as_array().unwrap() {
        assert!((num(w, "drive") - 44_003.16).abs() < 5e-3, "{w}");
        assert_eq!((num(w, "steer"), num(w, "steer_rate")), (0.0, 0.0), "{w}");
    }
    // 30 degrees left of forward (beta = 120 degrees, the branch nearest the initial
    // 90): (120 - 90) x 150/7 x 2048 / 360 = 9 216 000 / 2 520 = 3 657.142857 counts.
    let v = format!("{},{},0", (PI / 6.0).cos(), (PI / 6.0).sin());
    let out = ik_actuators("robots/swerve.yaml", "0,0,0", &v, &[]);
    for w in out["wheels"].as_array().unwrap() {
        assert!((num(w, "steer") - 3_657.142_857).abs() < 1e-5, "{w}");
    }
    // Steering at 1 rad/s at standstill: the bevel gear would roll the wheel at 0.529
    // rad/s; the drive removes it: -(50/14) x 2048 / (2 pi) = -1 164.1047 counts/s (the
    // drive ratio cancels), and the steering motor turns at 150/7 x 2048 / (2 pi) =
    // 6 984.6284 counts/s.
    let out = ik_actuators("robots/swerve.yaml", "0,0,0", "0,0,0", &[("front_left", 1.0)]);
    let fl = &out["wheels"][0];
    assert!((num(fl, "drive") + 1_164.104_7).abs() < 1e-4, "{fl}");
    assert!((num(fl, "steer_rate") - 6_984.628_4).abs() < 1e-4, "{fl}");
    assert_eq!(num(&out["wheels"][1], "drive"), 0.0, "no steering rate given: no coupling");
}

/// robots/car.yaml: rear hub motors behind 10:1 gears in rpm (no steering entries),
/// front steering columns 16:1 in degrees from straight ahead (not driven: no drive
/// entries).
#[test]
fn ik_actuators_json_gives_the_car_set_points_in_rpm_and_degrees() {
    let theta: f64 = 0.4;
    let v = format!("{},{},0.3", 1.5 * theta.cos(), 1.5 * theta.sin());
    let rates = [("front_left", 0.2), ("front_right", -0.35)];
    let out = ik_actuators("robots/car.yaml", "3,1,0.4", &v, &rates);
    // Two drives, and two steering positions and rates.
    assert_eq!(check_set_points("robots/car.yaml", &out, &rates), 6);

    // By hand, 1.5 m/s turning at 0.3 rad/s: the rear left wheel rolls at (1.5 - 0.3 x
    // 0.75) / 0.31 = 4.112903 rad/s, x 10 x 60 / (2 pi) = 392.7533 rpm; the front left
    // contact point moves at (1.275, 0.3 x 2.6 = 0.78) m/s in R, so its wheel points
    // atan(0.78 / 1.275) = 31.45682 degrees left, 16 x that = 503.3092 degrees on the
    // column; steering at 0.2 rad/s, the column turns at 16 x 0.2 x 180 / pi = 183.3465
    // degrees/s.
    let out = ik_actuators("robots/car.yaml", "0,0,0", "1.5,0,0.3", &[("front_left", 0.2)]);
    let w = &out["wheels"];
    assert!((num(&w[0], "drive") - 392.7533).abs() < 1e-4, "{w}");
    assert!((num(&w[2], "steer") - 503.3092).abs() < 1e-4, "{w}");
    assert!((num(&w[2], "steer_rate") - 183.3465).abs() < 1e-4, "{w}");
}

/// `wmr fk FILE --encoders ...` of the set-points `wmr ik --actuators --json` printed:
/// drive as --phi-dot (except the wheels in `unread`), steer as --beta, steer_rate as
/// --beta-dot (if `rates`).
fn fk_of_set_points(path: &str, theta: f64, out: &Value, unread: &[&str], rates: bool) -> Value {
    let mut owned: Vec<String> = vec![
        "fk".into(),
        path.into(),
        "--theta".into(),
        format!("{theta}"),
        "--encoders".into(),
        "--json".into(),
    ];
    for w in out["wheels"].as_array().unwrap() {
        let name = w["name"].as_str().unwrap();
        let mut flag = |flag: &str, key: &str| {
            if let Some(x) = w.get(key) {
                owned.push(flag.into());
                owned.push(format!("{name}={}", x.as_f64().unwrap()));
            }
        };
        if !unread.contains(&name) {
            flag("--phi-dot", "drive");
        }
        flag("--beta", "steer");
        if rates {
            flag("--beta-dot", "steer_rate");
        }
    }
    let args: Vec<&str> = owned.iter().map(String::as_str).collect();
    json(&args)
}

fn assert_velocity(odo: &Value, want: [f64; 3], what: &str) {
    let got =
        [num(&odo["velocity"], "vx"), num(&odo["velocity"], "vy"), num(&odo["velocity"], "omega")];
    for (g, w) in got.iter().zip(want) {
        assert!((g - w).abs() <= 1e-9 * (1.0 + w.abs()), "{what}: {got:?} vs {want:?}");
    }
}

/// `wmr fk --encoders` of the set-points `wmr ik --actuators --json` printed (motor
/// units) gives back the velocity given to ik, every component within 1e-9, with no
/// residual; on the swerve the steering motors' rates put the coupling back.
#[test]
fn fk_encoders_reads_the_ik_set_points_back_as_the_velocity() {
    // The swerve, with steering rates: the drive set-points have the coupling removed,
    // and --beta-dot (the steering motors' rates) puts it back.
    let rates = [("front_left", 1.3), ("front_right", -0.8), ("rear_right", 2.5)];
    let out = ik_actuators("robots/swerve.yaml", "1,-2,0.4", "0.4,-0.3,0.7", &rates);
    let odo = fk_of_set_points("robots/swerve.yaml", 0.4, &out, &[], true);
    assert_velocity(&odo, [0.4, -0.3, 0.7], "swerve");
    assert!(num(&odo, "residual") < 1e-9, "{odo}");
    // A wheel without its drive reading is not rolled: three drives (and the four
    // steering positions) give the same velocity.
    let odo = fk_of_set_points("robots/swerve.yaml", 0.4, &out, &["rear_left"], true);
    assert_velocity(&odo, [0.4, -0.3, 0.7], "swerve without rear_left");

    // A pure translation (0.6, 0.8) m/s at 1 m/s, every module steering at 2 rad/s: read
    // without the steering rates, every wheel seems to roll slower by r c beta_dot =
    // 0.05 x 0.5291005 x 2 m/s, so the odometry reads the same direction at
    // 1 - 0.0529101 m/s, still with no residual.
    let rates: Vec<(&str, f64)> = ["front_left", "front_right", "rear_left", "rear_right"]
        .iter()
        .map(|n| (*n, 2.0))
        .collect();
    let out = ik_actuators("robots/swerve.yaml", "0,0,0", "0.6,0.8,0", &rates);
    let odo = fk_of_set_points("robots/swerve.yaml", 0.0, &out, &[], true);
    assert_velocity(&odo, [0.6, 0.8, 0.0], "swerve translating");
    let odo = fk_of_set_points("robots/swerve.yaml", 0.0, &out, &[], false);
    let speed = 1.0 - 0.05 * (50.0 / 14.0 / 6.75) * 2.0;
    assert_velocity(&odo, [0.6 * speed, 0.8 * speed, 0.0], "swerve without --beta-dot");
    assert!(num(&odo, "residual") < 1e-9, "{odo}");

    // The car: rear drives in rpm, front steering columns in degrees.
    let theta: f64 = 0.4;
    let want = [1.5 * theta.cos(), 1.5 * theta.sin(), 0.3];
    let v = format!("{},{},{}", want[0], want[1], want[2]);
    let out = ik_actuators("robots/car.yaml", "3,1,0.4", &v, &[("front_left", 0.2)]);
    let odo = fk_of_set_points("robots/car.yaml", theta, &out, &[], true);
    assert_velocity(&odo, want, "car");
    assert!(num(&odo, "residual") < 1e-9, "{odo}");
}

/// Unknown wheels, readings without a value and readings the wheel cannot give: exit 2
/// with the message naming the flag and the wheel, exactly as printed.
#[test]
fn fk_encoders_errors_name_the_flag_and_the_wheel() {
    let swerve_wheels = "(wheels: front_left, front_right, rear_left, rear_right)";
    let cases: [(&[&str], String); 9] = [
        (
            &["fk", "robots/swerve.yaml", "--encoders", "--phi-dot", "front_lft=44003"],
            format!("error: --phi-dot front_lft=...: no wheel named `front_lft` {swerve_wheels}\n"),
        ),
        (
            &["fk", "robots/swerve.yaml", "--encoders", "--phi-dot", "front_left=1", "--beta", "rear_rigth=3657"],
            format!("error: --beta rear_rigth=...: no wheel named `rear_rigth` {swerve_wheels}\n"),
        ),
        (
            &["fk", "robots/swerve.yaml", "--encoders", "--beta-dot", "frontleft=6984"],
            format!("error: --beta-dot frontleft=...: no wheel named `frontleft` {swerve_wheels}\n"),
        ),
        (
            &["fk", "robots/car.yaml", "--encoders", "--phi-dot", "rear_left=300", "--beta", "rear_left=10"],
            "error: --beta rear_left=...: wheel `rear_left` is fixed: its axle angle is constant\n".into(),
        ),
        // A reading that no motor or encoder of the wheel converts is refused, not read as
        // zero: the car's front wheels are not driven, its rear ones do not steer.
        (
            &["fk", "robots/car.yaml", "--encoders", "--phi-dot", "rear_left=392", "--phi-dot", "front_left=100"],
            "error: --phi-dot front_left=...: with --encoders the reading is a motor's, and wheel `front_left` has no drive motor (`actuator.drive` is for driven wheels): give its motions in rad and rad/s without --encoders\n".into(),
        ),
        (
            &["fk", "robots/car.yaml", "--encoders", "--phi-dot", "rear_left=392", "--beta-dot", "rear_left=1"],
            "error: --beta-dot rear_left=...: wheel `rear_left` is fixed: only a castor's or an orientable wheel's steering motor rate is read\n".into(),
        ),
        (
            &["fk", "robots/car.yaml", "--phi-dot", "rear_left=10", "--beta-dot", "rear_left=1"],
            "error: --beta-dot rear_left=...: wheel `rear_left` is fixed: only a castor's steering rate is read (an orientable wheel's follows from its angle)\n".into(),
        ),
        // A reading without its value: clap's usage error, from the value parser.
        (
            &["fk", "robots/swerve.yaml", "--encoders", "--phi-dot", "front_left"],
            "error: invalid value 'front_left' for '--phi-dot <RATES>': expected WHEEL=NUMBER, e.g. caster=0.3\n\nFor more information, try '--help'.\n".into(),
        ),
        (
            &["fk", "robots/car.yaml", "--encoders", "--beta", "front_left="],
            "error: invalid value 'front_left=' for '--beta <BETAS>': `` is not a number\n\nFor more information, try '--help'.\n".into(),
        ),
    ];
    for (args, message) in cases {
        let out = wmr(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert_eq!(String::from_utf8(out.stderr).unwrap(), message, "{args:?}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
    // Every drive reading missing: the steering positions alone leave the speed along
    // the wheels free. This message names no flag and no wheel (it is the odometry's).
    let out = wmr(&["fk", "robots/swerve.yaml", "--encoders", "--beta", "front_left=0"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        String::from_utf8(out.stderr).unwrap(),
        "error: the readings determine only 2 of the 3 velocity components at this steering configuration\n"
    );
}

/// The line `wmr inspect` prints for a wheel's conversions (render.rs's wording), from
/// the numbers computed here.
fn motor_line(c: &Conversion, drive_unit: &str, steer_unit: &str) -> String {
    let mut parts = Vec::new();
    if let Some(kd) = c.kd {
        let coupling = if c.coupling != 0.0 {
            format!(" (phi_dot - {:.6} beta_dot)", c.coupling)
        } else {
            String::new()
        };
        parts.push(format!("drive {kd:.6} {drive_unit}{coupling} per rad/s"));
    }
    if let Some(ks) = c.ks {
        parts.push(format!("steering {ks:.6} {steer_unit} per rad from beta = {:.6} rad", c.zero));
    }
    format!("  {}: {}", c.name, parts.join("; "))
}

#[test]
fn inspect_describes_the_icr_model_and_each_conversion() {
    // The skid-steer base: CHI from the file, c the mean of the wheels' coordinates
    // along the axle (y here: the axles point along y), and the ICR rows.
    let doc = yaml("robots/skid_steer.yaml");
    let chi = doc["skid_steer"]["icr_factor"].as_f64().unwrap();
    assert_eq!(chi, 1.875);
    let wheels = doc["wheels"].as_sequence().unwrap();
    let ys: Vec<f64> = wheels.iter().map(|w| w["position"]["y"].as_f64().unwrap()).collect();
    let c = ys.iter().sum::<f64>() / ys.len() as f64;
    let report = text(&["inspect", "robots/skid_steer.yaml"]);
    let lines: Vec<&str> = report.lines().collect();
    let model = format!(
        "skid steer: instantaneous-centre-of-rotation model (Mandow et al. 2007), icr_factor CHI = {chi}; the wheels' levers are c + CHI (s - c) about c = {c:.4} m along the axle"
    );
    assert_eq!(
        model,
        "skid steer: instantaneous-centre-of-rotation model (Mandow et al. 2007), icr_factor CHI = 1.875; the wheels' levers are c + CHI (s - c) about c = 0.0000 m along the axle"
    );
    assert!(lines.contains(&model.as_str()), "{report}");
    assert!(
        lines
            .contains(&"axle: origin of R on the fixed wheels' axle (omega must be given: eq. 11)"),
        "{report}"
    );
    for w in wheels {
        let row = format!(
            "{:<14} {:<10} {:>8.4} {:>8.4} {:>8.4} {:>7.4} {:<7} {:<7} (ICR)",
            w["name"].as_str().unwrap(),
            "fixed",
            w["position"]["x"].as_f64().unwrap(),
            w["position"]["y"].as_f64().unwrap(),
            w["beta"].as_f64().unwrap().to_radians(),
            w["radius"].as_f64().unwrap(),
            "yes",
            "no"
        );
        assert!(lines.contains(&row.as_str()), "{row}\n{report}");
    }
    // No actuator blocks: no conversions listed.
    assert!(!report.contains("motors and encoders"), "{report}");

    // The same base with every wheel 0.1 m to the left and another CHI: c = 0.1 m.
    let dir = std::env::temp_dir().join(format!("wmr-cli-actuators-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let shifted = std::fs::read_to_string(common::repo_root().join("robots/skid_steer.yaml"))
        .unwrap()
        .replace("icr_factor: 1.875", "icr_factor: 1.4")
        .replace("y: 0.2854}", "y: 0.3854}")
        .replace("y: -0.2854}", "y: -0.1854}");
    let file = dir.join("shifted.yaml");
    std::fs::write(&file, shifted).unwrap();
    let report = text(&["inspect", file.to_str().unwrap()]);
    assert!(
        report.contains("icr_factor CHI = 1.4; the wheels' levers are c + CHI (s - c) about c = 0.1000 m along the axle\n"),
        "{report}"
    );
    std::fs::remove_dir_all(&dir).ok();

    // The swerve's and the car's conversions, one line per wheel, after the heading.
    for (path, drive_unit, steer_unit, first) in [
        (
            "robots/swerve.yaml",
            "counts/s",
            "counts",
            "  front_left: drive 2200.157933 counts/s (phi_dot - 0.529101 beta_dot) per rad/s; steering 6984.628360 counts per rad from beta = 1.570796 rad",
        ),
        ("robots/car.yaml", "rpm", "deg", "  rear_left: drive 95.492966 rpm per rad/s"),
    ] {
        let report = text(&["inspect", path]);
        let conv = conversions(path);
        let want: Vec<String> =
            conv.iter().map(|c| motor_line(c, drive_unit, steer_unit)).collect();
        // By hand: 6.75 x 2048 / (2 pi) = 2 200.157933; 150/7 x 2048 / (2 pi) =
        // 6 984.628360; 10 x 60 / (2 pi) = 95.492966; 16 x 180 / pi = 916.732472.
        assert_eq!(want[0], first);
        let block = format!("\nmotors and encoders:\n{}\n", want.join("\n"));
        assert!(report.ends_with(&block), "{path}:\n{report}\nwanted:{block}");
    }
    let car = conversions("robots/car.yaml");
    assert_eq!(
        motor_line(&car[2], "rpm", "deg"),
        "  front_left: steering 916.732472 deg per rad from beta = 1.570796 rad"
    );
}

/// The columns of a `wmr simulate --csv` file, by header name.
fn csv_columns(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    (header, rows)
}

/// `wmr simulate robots/skid_steer.yaml --plant OTHER`: the controller believes CHI =
/// 1.875, the plant (the same file with another icr_factor) turns by CHI'. On a circle
/// of radius R = 2 m at V = 0.5 m/s (Omega = V / R = 0.25 rad/s), started on it, the
/// loop settles where, in the frame turning with the robot:
/// - the plant turns at Omega = (CHI / CHI') omega_cmd, and omega_cmd = Omega + a_h
///   delta (the heading loop, a_h = 2 a = 2 1/s by default, its feed-forward the control
///   velocity's own turning rate, Omega once settled): the heading stays delta =
///   Omega (CHI' / CHI - 1) / a_h off the control velocity w = pdot_ref + a e (a = 1);
/// - the robot moves along its heading h at w's projection, so e' = -a e + sigma n with
///   sigma = |w| sin(delta) (n = h turned left); e turning at Omega gives
///   e = sigma (a I + Omega J)^-1 n = sigma / (a^2 + Omega^2) (Omega h + a n);
/// - |w| follows from |pdot_ref| = |w - a e| = V.
///
/// Then |e| = |sigma| / sqrt(a^2 + Omega^2): 15.252 mm for CHI' = 1.4, 13.840 mm for
/// 2.3. The run with the true CHI (the controller given the plant's file) tracks with
/// no error.
#[test]
fn simulate_with_a_wrong_icr_factor_settles_at_the_derived_error() {
    let dir = std::env::temp_dir().join(format!("wmr-cli-skid-plant-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let original =
        std::fs::read_to_string(common::repo_root().join("robots/skid_steer.yaml")).unwrap();
    let chi: f64 = 1.875;
    let (radius, speed, a): (f64, f64, f64) = (2.0, 0.5, 1.0);
    let omega = speed / radius;
    let heading_pole = 2.0 * a;
    let run = |controller: &str, plant: &str, csv: &std::path::Path| {
        text(&[
            "simulate",
            controller,
            "--plant",
            plant,
            "--reference",
            "circle:2,0.5",
            "--start",
            "2,0,1.5707963267948966",
            "--duration",
            "40",
            "--csv",
            csv.to_str().unwrap(),
        ])
    };
    let mut settled = Vec::new();
    for chi_plant in [1.4, 2.3] {
        let file = dir.join(format!("plant_{chi_plant}.yaml"));
        let changed = original.replace("icr_factor: 1.875", &format!("icr_factor: {chi_plant}"));
        assert_ne!(changed, original);
        std::fs::write(&file, changed).unwrap();
        let plant = file.to_str().unwrap();

        // The truth: the controller knows the plant's CHI.
        let csv = dir.join("true.csv");
        let summary = run(plant, plant, &csv);
        let final_error = |summary: &str, coordinate: &str| {
            let line = summary.lines().find(|l| l.starts_with(coordinate)).unwrap().to_string();
            line.split_whitespace().nth(3).unwrap().parse::<f64>().unwrap()
        };
        assert!(final_error(&summary, "x ").abs() < 1e-9, "{summary}");
        assert!(final_error(&summary, "y ").abs() < 1e-9, "{summary}");

        // The controller's CHI is wrong.
        let csv = dir.join("wrong.csv");
        let summary = run("robots/skid_steer.yaml", plant, &csv);
        let delta = omega * (chi_plant / chi - 1.0) / heading_pole;
        let d = a * a + omega * omega;
        let (sd, cd) = delta.sin_cos();
        let w =
            speed / ((cd - a * omega * sd / d).powi(2) + (omega * omega * sd / d).powi(2)).sqrt();
        let sigma = w * sd;
        let (e_h, e_n) = (sigma / d * omega, sigma / d * a);
        let size = sigma.abs() / d.sqrt();
        let (header, rows) = csv_columns(&csv);
        let col = |name: &str| header.iter().position(|h| h == name).unwrap();
        let (t, th, ex, ey) = (col("t"), col("theta"), col("e_x"), col("e_y"));
        let (v, wc, wp) = (col("v_cmd"), col("omega_cmd"), col("omega"));
        let mut checked = 0;
        for r in rows.iter().filter(|r| r[t] >= 30.0) {
            let (s, c) = r[th].sin_cos();
            let (along, across) = (r[ex] * c + r[ey] * s, -r[ex] * s + r[ey] * c);
            assert!(
                (along - e_h).abs() < 1e-6 * size && (across - e_n).abs() < 1e-6 * size,
                "{r:?}"
            );
            // The commanded and the realized turning rates, and the speed along h.
            assert!((r[wc] - omega * chi_plant / chi).abs() < 1e-9, "{r:?}");
            assert!((r[wp] - omega).abs() < 1e-9, "{r:?}");
            assert!((r[v] - w * cd).abs() < 1e-9, "{r:?}");
            checked += 1;
        }
        assert!(checked > 900, "{checked}");
        // The summary's final errors (4 digits) show the same size.
        let shown = final_error(&summary, "x ").hypot(final_error(&summary, "y "));
        assert!((shown / size - 1.0).abs() < 2e-3, "{shown} vs {size}\n{summary}");
        settled.push(size);
    }
    assert!(
        (settled[0] - 0.015_252).abs() < 1e-6 && (settled[1] - 0.013_840).abs() < 1e-6,
        "{settled:?}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
