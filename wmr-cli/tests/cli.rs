//! The `wmr` command line: JSON shapes, the values against the no-slip equations, and
//! exit status 2 with the diagnostic on stderr for every bad description or argument.

#[path = "../../tests/common/mod.rs"]
mod common;

mod run;

use run::{json, wmr};
use serde_json::Value;
use std::process::Output;

#[test]
fn inspect_json_has_the_documented_shape() {
    let v = json(&["inspect", "robots/forklift.yaml", "--json"]);
    let expected: Value = serde_json::from_str(
        r#"{"name": "forklift", "type": 4, "mobility": 1, "steerability": 1, "maneuverability": 2,
            "on_axle": false, "references": ["x", "y"],
            "reference_condition": "chi C0 (stop and reorient the orientable wheel at chi jumps)",
            "wheels": [
              {"name": "left", "kind": "fixed", "equations": ["16"], "driven": true, "steered": false},
              {"name": "right", "kind": "fixed", "equations": ["16"], "driven": true, "steered": false},
              {"name": "steer", "kind": "orientable", "equations": ["15", "16", "43"], "driven": true, "steered": true}]}"#,
    )
    .unwrap();
    assert_eq!(v, expected);
    let v = json(&["inspect", "robots/swerve.yaml", "--json"]);
    assert_eq!(v["type"], 5);
    assert_eq!(v["references"], serde_json::json!(["x", "y", "theta"]));
}

#[test]
fn inspect_report_names_type_and_equations() {
    let out = wmr(&["inspect", "robots/car.yaml"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains(
            "type 4: mobility m = 1, steerability s = 1, maneuverability g = 2 (restricted)"
        ),
        "{text}"
    );
    assert!(text.contains("axle: origin of R on the fixed wheels' axle"), "{text}");
    assert!(text.contains("(13) (14) (34) (35)"), "{text}");
}

#[test]
fn ik_json_matches_the_model_and_the_no_slip_equations() {
    for (path, model) in common::catalogue() {
        let file = path.to_string_lossy().to_string();
        let theta = 0.4;
        let v = common::admissible(&model, theta, 0.3, -0.7, 0.25);
        let vel = match v.omega {
            Some(w) => format!("{},{},{w}", v.vx, v.vy),
            None => format!("{},{}", v.vx, v.vy),
        };
        let mut args = vec![
            "ik".to_string(),
            file.clone(),
            "--posture".into(),
            format!("1,-2,{theta}"),
            "--velocity".into(),
            vel,
            "--json".into(),
        ];
        let mut angles = model.initial_angles();
        for (i, w) in model.description.wheels.iter().enumerate() {
            if w.kind() == wmr::WheelKind::Castor {
                angles[i] = 0.7;
                args.push("--beta".into());
                args.push(format!("{}=0.7", w.name));
            }
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = json(&args);
        let sol = model.inverse(&common::posture(1.0, -2.0, theta), &v, &angles).unwrap();
        assert_eq!(out, serde_json::to_value(&sol).unwrap(), "{file}");
        assert!(common::worst_residual(&model, &sol, theta) < 1e-9, "{file}");
        let wheels = out["wheels"].as_array().unwrap();
        assert_eq!(wheels.len(), model.description.wheels.len());
        for (w, d) in wheels.iter().zip(&model.description.wheels) {
            assert_eq!(w["name"], d.name.as_str());
            let has = |k: &str| w.get(k).is_some();
            match d.kind() {
                wmr::WheelKind::Fixed => {
                    assert!(!has("beta") && !has("beta_dot") && !has("roller_phi_dot"))
                }
                wmr::WheelKind::Orientable => assert!(has("beta") && !has("beta_dot")),
                wmr::WheelKind::Castor => assert!(has("beta") && has("beta_dot")),
                wmr::WheelKind::Swedish => assert!(has("roller_phi_dot") && !has("beta")),
            }
        }
    }
}

#[test]
fn ik_flags_reorientation() {
    // Straight sideways in R for the forklift: beta = +/- pi/2, at the range's edge;
    // past it (slightly backward) the branch flips, never out of range.
    let v = json(&[
        "ik",
        "robots/forklift.yaml",
        "--posture",
        "0,0,0",
        "--velocity",
        "1,-0.01",
        "--json",
    ]);
    let steer = &v["wheels"][2];
    assert!(steer.get("reorient").is_none());
    assert!(steer["beta"].as_f64().unwrap().abs() <= std::f64::consts::FRAC_PI_2);
}

/// Issue 11's case: with no steering range a module turns no further than it must
/// (WPILib's "optimize"). Diagonally at 1 m/s every swerve wheel (r = 0.05 m) rolls
/// along 45 degrees: its axle at 135 degrees with phi_dot = +20 rad/s, or at -45 with
/// -20. A module already at 135 keeps it and rolls forward (the negative branch was
/// once always taken); one at -45 keeps -45 and rolls backward; the others, at the
/// file's 90, take 135, 45 degrees away rather than 135.
#[test]
fn ik_turns_each_module_no_further_than_needed() {
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let (ahead, behind) = (3.0 * std::f64::consts::FRAC_PI_4, -std::f64::consts::FRAC_PI_4);
    let out = json(&[
        "ik",
        "robots/swerve.yaml",
        "--velocity",
        &format!("{h},{h},0"),
        "--beta",
        &format!("front_left={ahead}"),
        "--beta",
        &format!("front_right={behind}"),
        "--json",
    ]);
    let expected = [(20.0, ahead), (-20.0, behind), (20.0, ahead), (20.0, ahead)];
    for (w, (phi_dot, beta)) in out["wheels"].as_array().unwrap().iter().zip(expected) {
        assert!((w["phi_dot"].as_f64().unwrap() - phi_dot).abs() < 1e-9, "{w}");
        assert!((w["beta"].as_f64().unwrap() - beta).abs() < 1e-9, "{w}");
    }
}

#[test]
fn ik_posture_defaults_to_the_origin() {
    // Without --posture, G and R coincide: the velocity is the robot's own.
    let ik = |extra: &[&str]| {
        let mut args = vec!["ik", "robots/mecanum.yaml", "--velocity", "0.3,-0.7,0.4", "--json"];
        args.extend_from_slice(extra);
        json(&args)
    };
    assert_eq!(ik(&[]), ik(&["--posture", "0,0,0"]));
    // The textbook X mecanum front-left wheel: (vx - vy - (lx + ly) omega) / r.
    let fl = ik(&[])["wheels"][0]["phi_dot"].as_f64().unwrap();
    assert!((fl - (0.3 + 0.7 - 0.45 * 0.4) / 0.05).abs() < 1e-12, "{fl}");
}

#[test]
fn fk_recovers_what_ik_commands() {
    // wmr ik's wheel motions, read back by wmr fk, give the velocity (in G) back, with no
    // residual; a slipping encoder leaves one.
    let ik = json(&[
        "ik",
        "robots/forklift.yaml",
        "--posture",
        "1,2,0.3",
        "--velocity",
        "0.2,0.5",
        "--json",
    ]);
    let w = &ik["wheels"];
    let arg = |name: &str, x: &Value| format!("{name}={}", x.as_f64().unwrap());
    let fk = |left: f64| {
        let (l, r, s) = (
            format!("left={left}"),
            arg("right", &w[1]["phi_dot"]),
            arg("steer", &w[2]["phi_dot"]),
        );
        let b = arg("steer", &w[2]["beta"]);
        json(&[
            "fk",
            "robots/forklift.yaml",
            "--theta",
            "0.3",
            "--phi-dot",
            &l,
            "--phi-dot",
            &r,
            "--phi-dot",
            &s,
            "--beta",
            &b,
            "--json",
        ])
    };
    let odo = fk(w[0]["phi_dot"].as_f64().unwrap());
    for k in ["vx", "vy", "omega"] {
        let (a, b) = (odo["velocity"][k].as_f64().unwrap(), ik["velocity"][k].as_f64().unwrap());
        assert!((a - b).abs() < 1e-9, "{k}: {a} vs {b}");
    }
    assert!(odo["residual"].as_f64().unwrap() < 1e-9);
    let slipped = fk(w[0]["phi_dot"].as_f64().unwrap() + 1.0);
    assert!(slipped["residual"].as_f64().unwrap() > 0.01, "{slipped}");
}

#[test]
fn fk_errors_name_the_problem() {
    let cases: [(&[&str], &str); 4] = [
        (
            &["fk", "robots/forklift.yaml"],
            "error: the readings determine only 1 of the 2 velocity components the fixed wheels leave free at this steering configuration\n",
        ),
        (
            &["fk", "robots/forklift.yaml", "--phi-dot", "lef=1"],
            "error: --phi-dot lef=...: no wheel named `lef` (wheels: left, right, steer)\n",
        ),
        (
            &["fk", "robots/forklift.yaml", "--beta", "left=1"],
            "error: --beta left=...: wheel `left` is fixed: its axle angle is constant\n",
        ),
        (
            &["fk", "robots/forklift.yaml", "--beta-dot", "steer=1"],
            "error: --beta-dot steer=...: wheel `steer` is orientable: only a castor's steering rate is read (an orientable wheel's follows from its angle)\n",
        ),
    ];
    for (args, message) in cases {
        let out = wmr(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert_eq!(String::from_utf8(out.stderr).unwrap(), message);
    }
}

#[test]
fn simulate_on_odometry_reports_its_drift() {
    let run = |extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "robots/forklift.yaml",
            "--reference",
            "circle:4,0.5",
            "--duration",
            "10",
            "--odometry",
        ];
        args.extend_from_slice(extra);
        let out = wmr(&args);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let text = String::from_utf8(out.stdout).unwrap();
        let line =
            text.lines().find(|l| l.starts_with("localized by odometry")).unwrap().to_string();
        line.rsplit(' ').nth(1).unwrap().parse::<f64>().unwrap()
    };
    // Exact encoders: the odometry integrates exactly what moved the plant.
    assert_eq!(run(&[]), 0.0);
    // Noisy encoders drift, the same for the same seed.
    let noisy = run(&["--noise", "3", "--encoder-noise", "0.05"]);
    assert!(noisy > 1e-5 && noisy < 0.1, "{noisy}");
    assert_eq!(run(&["--noise", "3", "--encoder-noise", "0.05"]), noisy);
    let out = wmr(&[
        "simulate",
        "robots/forklift.yaml",
        "--reference",
        "circle:4,0.5",
        "--encoder-noise",
        "0.05",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        String::from_utf8(out.stderr).unwrap(),
        "error: --encoder-noise needs --noise SEED (the generator's seed)\n"
    );
}

#[test]
fn bad_descriptions_and_arguments_exit_2() {
    let dir = std::env::temp_dir().join(format!("wmr-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.yaml");
    std::fs::write(&bad, "name: bad\nwheels:\n  - name: caster\n    kind: castor\n    position: {x: 1, y: 0}\n    offset: 0\n    radius: 0.1\n").unwrap();
    let bad = bad.to_string_lossy().to_string();
    let out = wmr(&["inspect", &bad]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.starts_with(&format!(
            "error: {bad}:6:13: wheel \"caster\": offset must be non-zero (a castor with d = 0 is a centred orientable wheel: use kind: orientable)\n  |\n6 |     offset: 0\n  |             ^"
        )),
        "{err}"
    );
    let cases: &[&[&str]] = &[
        &["inspect", "robots/nope.yaml"],
        &["ik", "robots/forklift.yaml", "--posture", "0,0", "--velocity", "1,0"],
        &["ik", "robots/forklift.yaml", "--posture", "0,0,0", "--velocity", "1"],
        &["ik", "robots/forklift.yaml", "--posture", "0,0,x", "--velocity", "1,0"],
        &["ik", "robots/forklift.yaml", "--posture", "0,0,0", "--velocity", "1,0,0"],
        &[
            "ik",
            "robots/forklift.yaml",
            "--posture",
            "0,0,0",
            "--velocity",
            "1,0",
            "--beta",
            "wheel=1",
        ],
        &[
            "ik",
            "robots/forklift.yaml",
            "--posture",
            "0,0,0",
            "--velocity",
            "1,0",
            "--beta",
            "left=1",
        ],
        &["ik", "robots/swerve.yaml", "--posture", "0,0,0", "--velocity", "1,0"],
        &["ik", "robots/forklift.yaml", "--posture", "0,0,NaN", "--velocity", "1,0"],
        &["frobnicate"],
    ];
    for args in cases {
        let out = wmr(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(!out.stderr.is_empty(), "{args:?}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
    let out = wmr(&[
        "ik",
        "robots/forklift.yaml",
        "--posture",
        "0,0,0",
        "--velocity",
        "1,0",
        "--beta",
        "wheel=1",
    ]);
    assert_eq!(
        String::from_utf8(out.stderr).unwrap(),
        "error: --beta wheel=...: no wheel named `wheel` (wheels: left, right, steer)\n"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn simulate_writes_a_csv_whose_errors_decay_at_the_pole() {
    let dir = std::env::temp_dir().join(format!("wmr-sim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("run.csv");
    let svg = dir.join("run.svg");
    let out = wmr(&[
        "simulate",
        "robots/forklift.yaml",
        "--reference",
        "circle:6,0.5",
        "--poles",
        "2,1.5",
        "--duration",
        "3",
        "--start",
        "6.1,-0.05,0.05",
        "--csv",
        csv.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let summary = String::from_utf8(out.stdout).unwrap();
    assert!(summary.contains("forklift: type 4"), "{summary}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header,
        [
            "t",
            "x_ref",
            "y_ref",
            "theta_ref",
            "x",
            "y",
            "theta",
            "e_x",
            "e_y",
            "e_theta",
            "v_cmd",
            "v",
            "omega_cmd",
            "omega",
            "left_phi_dot_cmd",
            "left_phi_dot",
            "right_phi_dot_cmd",
            "right_phi_dot",
            "steer_phi_dot_cmd",
            "steer_phi_dot",
            "steer_beta_cmd",
            "steer_beta"
        ]
    );
    // Fit the decay of e_x and e_y from the CSV alone: log-slope over [0.2, 2.5] s.
    let rows: Vec<Vec<f64>> =
        lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    for (col, pole) in [(7, 2.0), (8, 1.5)] {
        let pts: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r[0] >= 0.2 && r[0] <= 2.5)
            .map(|r| (r[0], r[col].abs().ln()))
            .collect();
        let n = pts.len() as f64;
        let (mt, my) =
            (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
        let slope = pts.iter().map(|p| (p.0 - mt) * (p.1 - my)).sum::<f64>()
            / pts.iter().map(|p| (p.0 - mt).powi(2)).sum::<f64>();
        assert!(
            (-slope / pole - 1.0).abs() < 0.01,
            "column {col}: rate {} for pole {pole}",
            -slope
        );
    }
    // Ideal low level: the robot moves at the velocity commanded (v, omega against
    // v_cmd, omega_cmd), and v is the speed the posture's own differences show.
    for w in rows.windows(2) {
        let (r, next) = (&w[0], &w[1]);
        assert!((r[10] - r[11]).abs() < 1e-9 && (r[12] - r[13]).abs() < 1e-9, "{r:?}");
        let moved = (next[4] - r[4]).hypot(next[5] - r[5]) / (next[0] - r[0]);
        assert!((moved - r[11]).abs() < 0.02 * r[11], "{moved} against v = {}", r[11]);
    }
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn references_and_sweep_report_the_paper_results() {
    let out =
        wmr(&["references", "robots/forklift.yaml", "--reference", "polyline:0.5;0,-1;4,-1;4,3"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains(
            "t = 8.000 s: chi jumps by 1.5708 rad: stop and reorient the orientable wheels"
        ),
        "{text}"
    );
    // A type 1 robot: theta_ref = chi turns by a quarter turn at the corner (p_ref C0
    // breaks); a circle is tracked with no error.
    let out =
        wmr(&["references", "robots/mecanum.yaml", "--reference", "polyline:0.5;0,-1;4,-1;4,3"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("t = 8.000 s: theta_ref jumps by 1.5708 rad: stop and reorient the robot"),
        "{text}"
    );
    let out = wmr(&["references", "robots/mecanum.yaml", "--reference", "circle:2,0.5"]);
    assert!(String::from_utf8(out.stdout).unwrap().contains("no break"));
    // The polyline of issue 11: its corner turns theta_ref by a quarter turn; planned,
    // the robot stops there and turns on the spot, and the heading error is gone.
    let corner = "polyline:0.5;0,0;4,0;4,3";
    let text = String::from_utf8(
        wmr(&["references", "robots/mecanum.yaml", "--reference", corner]).stdout,
    )
    .unwrap();
    assert_eq!(
        text,
        "mecanum (type 1): Table 4 condition: p_ref C0\nt = 8.000 s: theta_ref jumps by 1.5708 rad: stop and reorient the robot\n"
    );
    let peak_theta = |plan: bool| {
        let mut args = vec!["simulate", "robots/mecanum.yaml", "--reference", corner];
        if plan {
            args.push("--plan-stops");
        }
        let text = String::from_utf8(wmr(&args).stdout).unwrap();
        let row = text.lines().find(|l| l.starts_with("theta ")).unwrap().to_string();
        row.split_whitespace().nth(2).unwrap().parse::<f64>().unwrap()
    };
    assert!((peak_theta(false) - std::f64::consts::FRAC_PI_2).abs() < 1e-3);
    assert!(peak_theta(true) < 1e-9, "{}", peak_theta(true));
    // From the paper's null posture (Fig. 7), the start and the path connecting it.
    let out = wmr(&[
        "references",
        "robots/forklift.yaml",
        "--reference",
        "polyline:0.5;0,-1;4,-1;4,3",
        "--start",
        "0,0,0",
        "--poles",
        "2",
    ]);
    assert_eq!(
        String::from_utf8(out.stdout).unwrap(),
        "forklift (type 4): Table 4 condition: chi C0 (stop and reorient the orientable wheel at chi jumps)
t = 0.000 s: the robot starts 1.0000 m off the reference: connect the two ends with a segment the robot can follow
t = 8.000 s: chi jumps by 1.5708 rad: stop and reorient the orientable wheels
connected along the path eq. (6) drives (poles 2 1/s) from (0, 0, 0): then
t = 0.000 s: wheel \"steer\" must turn by 0.2123 rad before it starts: stop and reorient the orientable wheels
t = 1.066 s: wheel \"steer\" must turn half a turn (its range leaves only the other branch): stop and reorient the orientable wheels
t = 8.000 s: chi jumps by 1.5708 rad: stop and reorient the orientable wheels
"
    );
    // The forklift's stability study (paper V.C): the envelope's decay rate reaches zero
    // at the along-track loop's Routh-Hurwitz bound with the hold's delay,
    // 8 / (T_s + 4 T) = 8 / 3.504 = 2.283 1/s at T = 1 ms.
    let sweep = |poles: &str| {
        let out = wmr(&[
            "sweep",
            "robots/forklift.yaml",
            "--reference",
            "line:0.5,1.5707963267948966",
            "--poles",
            poles,
            "--steer-settling",
            "1.5",
            "--drive-settling",
            "3.5",
            "--drive-overshoot",
            "0.15",
            "--start",
            "0.3,0,0",
        ]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout).unwrap()
    };
    let text = sweep("2.1:2.4:0.05");
    assert!(
        text.starts_with(
            "forklift: line:0.5,1.5707963267948966 over 60 s, dt 0.001 s; envelope judged in quarters of 10 s\n"
        ),
        "{text}"
    );
    assert!(
        text.contains(
            "threshold: the errors stop converging at a = 2.300 1/s (a = 2.250 converges); the envelope's decay rate reaches zero at a = 2.283 1/s (extrapolated)\n"
        ),
        "{text}"
    );
    let row = |pole: &str| text.lines().find(|l| l.trim_start().starts_with(pole)).unwrap();
    assert!(row("2.250").contains(" yes "), "{text}");
    assert!(row("2.300").contains(" no "), "{text}");
    assert!(
        text.contains("practical criterion (paper V.C): a <= 5 / (2 x 3.500 s) = 0.714 1/s"),
        "{text}"
    );
    assert!(sweep("2.4:2.5:0.1").contains(
        "threshold: below the range: the first pole, a = 2.400 1/s, already does not converge\n"
    ));
    assert!(
        sweep("1:1.5:0.5")
            .contains("threshold: above the range: every pole up to a = 1.500 1/s converges\n")
    );
}

#[test]
fn bad_simulation_arguments_exit_2() {
    let cases: &[&[&str]] = &[
        &["simulate", "robots/forklift.yaml", "--reference", "spiral:1"],
        &["simulate", "robots/forklift.yaml", "--reference", "circle:-1,0.5"],
        &["simulate", "robots/forklift.yaml", "--reference", "circle:1,0.5", "--poles", "500"],
        &["simulate", "robots/forklift.yaml", "--reference", "polyline:0.5;1,1"],
        &[
            "simulate",
            "robots/forklift.yaml",
            "--reference",
            "circle:1,0.5",
            "--drive-settling",
            "1",
            "--drive-overshoot",
            "2",
        ],
        &["sweep", "robots/forklift.yaml", "--reference", "line:0.5", "--poles", "3:1:0.1"],
        &["references", "robots/forklift.yaml", "--reference", "csv:/no/such/file.csv"],
    ];
    for args in cases {
        let out = wmr(args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stdout)
        );
        assert!(String::from_utf8_lossy(&out.stderr).contains("error"), "{args:?}");
    }
    let out =
        wmr(&["simulate", "robots/forklift.yaml", "--reference", "circle:1,0.5", "--poles", "500"]);
    assert_eq!(
        String::from_utf8(out.stderr).unwrap(),
        "error: pole 500 1/s is too fast for the sample time: 1/a >= 10 T requires a <= 100 1/s (paper section III.C)\n"
    );
}

/// `--estimator` closes the loop on the pose estimate: the summary's estimate line
/// (true posture against the estimate) is far below odometry alone's with fixes, the
/// same for the same seed, and the options without `--estimator` are an error.
#[test]
fn simulate_on_the_estimator_reports_its_error() {
    let run = |extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "robots/differential_drive.yaml",
            "--reference",
            "lemniscate:3,0.5",
            "--duration",
            "30",
            "--noise",
            "4",
            "--encoder-noise",
            "1",
            "--estimator",
        ];
        args.extend_from_slice(extra);
        let out = wmr(&args);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let text = String::from_utf8(out.stdout).unwrap();
        let line = text.lines().find(|l| l.starts_with("estimate: mean ")).unwrap().to_string();
        // estimate: mean M m, max X m, final F m
        let numbers: Vec<f64> =
            line.split(' ').filter_map(|w| w.trim_end_matches(',').parse().ok()).collect();
        assert_eq!(numbers.len(), 3, "{line}");
        (numbers, text)
    };
    let (alone, _) = run(&[]);
    let fixes =
        ["--gyro-noise", "0.05", "--fix-rate", "5", "--fix-noise", "0.1", "--fix-latency", "0.25"];
    let (fused, text) = run(&fixes);
    assert!(fused[0] < alone[0] / 3.0 && fused[1] < alone[1], "{fused:?} vs {alone:?}");
    assert!(text.contains("fixes: 149 applied at their time stamps, 0 refused"), "{text}");
    assert_eq!(run(&fixes).0, fused);
    // The SVG draws the estimate (a dashed magenta path, in the legend) and one green
    // dot per fix applied (r = 2 px; the legend's is 3 px).
    let svg = std::env::temp_dir().join(format!("wmr-estimate-{}.svg", std::process::id()));
    let svg_arg = svg.to_string_lossy().to_string();
    run(&[&fixes[..], &["--svg", &svg_arg]].concat());
    let drawn = std::fs::read_to_string(&svg).unwrap();
    let legend = |word: &str| drawn.lines().any(|l| l == word);
    assert!(legend("estimate") && legend("fixes"), "the legend names the estimate and the fixes");
    let dots = drawn.matches("r=\"2\" opacity=\"0.6\" fill=\"#00FF00\"").count();
    assert_eq!(dots, 149);
    assert!(drawn.matches("stroke=\"#FF00FF\"").count() > 50, "the estimate's dashes");
    let out = wmr(&[
        "simulate",
        "robots/differential_drive.yaml",
        "--reference",
        "circle:4,0.5",
        "--gyro-noise",
        "0.05",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        String::from_utf8(out.stderr).unwrap(),
        "error: --gyro-noise and --fix-* need --estimator\n"
    );
}

/// `wmr calibrate FILE` on the log of `wmr simulate` of the truth: `robots/FILE` with
/// `edit` applied, on a UMBmark-like square driven both ways; returns what calibrate
/// printed, and what it printed for `robots/forklift.yaml` (which the log does not fit).
fn calibrate_against(file: &str, tag: &str, edit: impl Fn(String) -> String) -> (String, Output) {
    let dir = std::env::temp_dir().join(format!("wmr-cal-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(common::repo_root().join("robots").join(file)).unwrap();
    let truth = dir.join("truth.yaml");
    std::fs::write(&truth, edit(text)).unwrap();
    let log = dir.join("run.csv");
    let square = "polyline:0.5;0,0;4,0;4,-4;0,-4;0,0;4,0;4,4;0,4;0,0";
    let (truth, log_path) = (truth.to_str().unwrap(), log.to_str().unwrap());
    let out = wmr(&["simulate", truth, "--reference", square, "--dt", "0.01", "--csv", log_path]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let nominal = format!("robots/{file}");
    let out = wmr(&["calibrate", &nominal, "--log", log_path]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    println!("{text}");
    let other = wmr(&["calibrate", "robots/forklift.yaml", "--log", log_path]);
    let _ = std::fs::remove_dir_all(&dir);
    (text, other)
}

/// `wmr calibrate` on a log of a differential drive whose left wheel is 2 % larger and
/// whose track is 5 % wider than the description finds both.
#[test]
fn calibrate_finds_the_radius_and_the_track() {
    let (text, other) = calibrate_against("differential_drive.yaml", "dd", |t| {
        t.replace("y: 0.25}", "y: 0.2625}")
            .replace("y: -0.25}", "y: -0.2625}")
            .replacen("radius: 0.1\n", "radius: 0.102\n", 1)
            .replace("x: -0.35, y: 0.0", "x: -0.3675, y: 0.0")
            .replace("offset: 0.04", "offset: 0.042")
    });
    assert!(text.contains("left                0.10000    0.10200   1.02000"), "{text}");
    assert!(text.contains("right               0.10000    0.10000   1.00000"), "{text}");
    assert!(text.contains("geometry scale (track, wheelbase, every position): 1.05000"), "{text}");
    assert_eq!(other.status.code(), Some(2));
    let err = String::from_utf8(other.stderr).unwrap();
    assert!(err.contains("the log has no column `steer_phi_dot`"), "{err}");
}

/// A skid-steer base turns by the lever CHI b / 2, so the calibration fits its
/// `icr_factor` (the track acts through it alone): a log of a Husky-class base whose
/// floor skids 4 % more than the file says (CHI 1.95 for 1.875) gives back 1.95, and the
/// radii, which are right, stay at factor 1.
#[test]
fn calibrate_finds_the_icr_factor_of_a_skid_steer_base() {
    let (text, _) = calibrate_against("skid_steer.yaml", "skid", |t| {
        t.replace("icr_factor: 1.875", "icr_factor: 1.95")
    });
    let line =
        "icr_factor (skid steer; the track acts through it alone): 1.87500 -> 1.95000 (x 1.04000)";
    assert!(text.contains(line), "{text}");
    for wheel in ["front_left", "front_right", "rear_left", "rear_right"] {
        let line = text.lines().find(|l| l.starts_with(wheel)).unwrap();
        assert!(line.ends_with("1.00000"), "{line}");
    }
}

/// `wmr fk` on the car with readings that disagree (the odometry issue's command): rear
/// encoders 10 and 10.5 rad/s, front angles that are not Ackermann's.
const CAR_READINGS: [&str; 11] = [
    "fk",
    "robots/car.yaml",
    "--phi-dot",
    "rear_left=10",
    "--phi-dot",
    "rear_right=10.5",
    "--beta",
    "front_left=1.8",
    "--beta",
    "front_right=1.75",
    "--json",
];

/// The car's odometry keeps its rear axle from sliding whatever the readings (the
/// fixed wheels' sliding constraint holds exactly): the command of the issue prints a
/// zero lateral speed, and the residual shows the readings' disagreement.
#[test]
fn fk_keeps_the_fixed_axle_from_sliding() {
    let v = json(&CAR_READINGS);
    // At theta = 0 the velocity in G is the robot's own: vy is the lateral speed.
    assert!(v["velocity"]["vy"].as_f64().unwrap().abs() < 1e-15, "{v}");
    assert!(v["residual"].as_f64().unwrap() > 0.05, "{v}");
}

#[test]
fn fk_deviations_weigh_the_wheels() {
    // The issue's readings, the front angles trusted 10^4 times less than the rear
    // encoders: the fit tends to what the rear axle alone says, u = r (10 + 10.5) / 2
    // and omega = r (10.5 - 10) / track (r = 0.31 m, track 1.5 m), to (1e-4)^2 of the
    // front rows' pull.
    let args = |extra: &[&'static str]| [&CAR_READINGS[..], extra].concat();
    let trusted = [
        "--deviation",
        "rear_left=0.01",
        "--deviation",
        "rear_right=0.01",
        "--deviation",
        "front_left=100",
        "--deviation",
        "front_right=100",
    ];
    let v = json(&args(&trusted));
    let (u, omega) = (0.31 * 10.25, 0.31 * 0.5 / 1.5);
    assert!((v["velocity"]["vx"].as_f64().unwrap() - u).abs() < 1e-6, "{v}");
    assert!((v["velocity"]["omega"].as_f64().unwrap() - omega).abs() < 1e-6, "{v}");
    assert!(v["velocity"]["vy"].as_f64().unwrap().abs() < 1e-15, "{v}");
    // Unweighted, the front angles pull omega far from it (0.24 rad/s).
    let plain = json(&args(&[]));
    assert!((plain["velocity"]["omega"].as_f64().unwrap() - omega).abs() > 0.1, "{plain}");
    // Refusals: a wheel left without one, a deviation that is not positive, a wheel the
    // odometry reads nothing of.
    let err = |extra: &[&'static str]| String::from_utf8(wmr(&args(extra)).stderr).unwrap();
    assert_eq!(
        err(&["--deviation", "rear_left=0.01"]),
        "error: --deviation: wheel `rear_right` has no deviation (in the description or by --deviation); the odometry weighs every wheel it reads by the inverse of its deviation, so give each of them one: --deviation rear_right=SIGMA\n"
    );
    assert_eq!(
        err(&["--deviation", "rear_left=-1"]),
        "error: --deviation rear_left=-1: a deviation is a positive speed in m/s (the wheel's readings' standard deviation), e.g. --deviation rear_left=0.02\n"
    );
    let castor = String::from_utf8(
        wmr(&["fk", "robots/differential_drive.yaml", "--deviation", "caster=0.1"]).stderr,
    )
    .unwrap();
    assert_eq!(
        castor,
        "error: --deviation caster=...: wheel `caster` is neither driven nor steered, so the odometry reads nothing of it\n"
    );
}
