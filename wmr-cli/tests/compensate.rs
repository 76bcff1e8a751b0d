//! `wmr simulate` and `wmr sweep` with --compensate, --model-scale, --discretize and
//! --cosine-scaling: the forklift's sweep of section V.C with and without the
//! compensation, and the refusals, each with what is wrong.

mod run;

use run::wmr;

const LINE: [&str; 10] = [
    "robots/forklift.yaml",
    "--reference",
    "line:0.5,1.5707963267948966",
    "--start",
    "0.3,0,0",
    "--steer-settling",
    "1.5",
    "--drive-settling",
    "3.5",
    "--duration=60",
];

/// `wmr simulate` with these arguments: its summary (it must succeed).
fn simulate(args: &[&str]) -> String {
    let out = wmr(&[&["simulate"][..], args].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

fn sweep(extra: &[&str]) -> String {
    let mut args = vec!["sweep"];
    args.extend(LINE);
    args.extend(extra);
    let out = wmr(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// The plain sweep stops converging between 2.25 and 2.3 1/s (8 / (T_s + 4 T) = 2.283);
/// compensated, every pole up to 1 / (10 T) converges, and with a model 20 % slower up to
/// 40 1/s; the header says what the controller compensates.
#[test]
fn the_sweep_with_and_without_compensation() {
    let plain = sweep(&["--poles", "2.2:2.35:0.05"]);
    assert!(plain.contains("stop converging at a = 2.300 1/s (a = 2.250 converges)"), "{plain}");
    let comp = sweep(&["--poles", "10:100:30", "--compensate"]);
    assert!(comp.contains("; compensating the low level;"), "{comp}");
    assert!(comp.contains("every pole up to a = 100.000 1/s converges"), "{comp}");
    let off = sweep(&["--poles", "10:40:10", "--compensate", "--model-scale", "1.2"]);
    assert!(off.contains("modelled 1.2 times slower"), "{off}");
    assert!(off.contains("every pole up to a = 40.000 1/s converges"), "{off}");
}

/// A compensated simulation's summary is the plain one's format, with the model it
/// compensates (tau = 1.5 s / 4, wn = 4 / (zeta 3.5 s)); at a = 2 1/s the plain
/// loop ends 1.8 mm off along the line (it still rings), the compensated one at rounding.
#[test]
fn simulate_compensated() {
    let run = |extra: &[&str]| {
        let text = simulate(&[&LINE[..], &["--poles", "2"], extra].concat());
        let said = "compensating the low level: steering tau 0.3750 s, traction wn 2.2109 rad/s";
        assert_eq!(text.contains(said), !extra.is_empty(), "{text}");
        // The final errors, the summary's fourth column.
        let last = |c: &str| {
            let row = text.lines().find(|l| l.starts_with(c)).unwrap();
            row.split_whitespace().nth(3).unwrap().parse::<f64>().unwrap().abs()
        };
        last("x ").max(last("y "))
    };
    let (plain, comp) = (run(&[]), run(&["--compensate"]));
    assert!(comp < 1e-6 && plain > 1e-3, "plain {plain}, compensated {comp}");
}

/// Each refusal says what is wrong and what would do.
#[test]
fn refusals_say_what_would_do() {
    let fail = |args: &[&str], want: &str| {
        let out = wmr(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(want), "{args:?}: {err}");
    };
    let mut base = vec!["simulate"];
    base.extend(LINE);
    let with = |extra: &[&'static str]| {
        let mut a = base.clone();
        a.extend(extra);
        a
    };
    fail(&with(&["--model-scale", "1.2"]), "--model-scale needs --compensate");
    fail(&with(&["--compensate", "--model-scale=-1"]), "--model-scale must be positive");
    fail(&with(&["--compensate", "--model-scale", "0"]), "--model-scale must be positive");
    fail(&with(&["--discretize"]), "full maneuverability");
    fail(
        &[
            "simulate",
            "robots/steered_castors.yaml",
            "--reference",
            "line:0.3",
            "--drive-settling",
            "3.5",
            "--compensate",
        ],
        "driven castor",
    );
}

/// `--cosine-scaling` (WPILib's cosineScale) scales each drive rate by the cosine of its
/// wheel's steering error (tests/wpilib.rs checks the law itself). With the steering
/// lagging (1.5 s settling) the swerve's drives wait for their modules, so its lateral
/// error decays more slowly than the plain run's on the same line (rms 1.26 times);
/// with an ideal low level the modules are a step behind at most and the runs nearly
/// agree (x's rms within 1 %). The summary says it scales.
#[test]
fn cosine_scaling_waits_for_the_steering() {
    let run = |extra: &[&str]| {
        let args = ["robots/swerve.yaml", "--reference", "line:0.5,1.5707963267948966"];
        simulate(
            &[&args[..], &["--start", "0.3,0,0", "--duration=10", "--poles", "1"], extra].concat(),
        )
    };
    let said = "cosine scaling: each drive rate times the cosine of its wheel's steering error (the plant senses the angles)\n";
    // An error's rms, the summary's fifth column.
    let rms = |text: &str, c: &str| -> f64 {
        let row = text.lines().find(|l| l.starts_with(c)).unwrap();
        row.split_whitespace().nth(4).unwrap().parse().unwrap()
    };
    let (ideal, scaled) = (run(&[]), run(&["--cosine-scaling"]));
    assert!(scaled.ends_with(said) && !ideal.contains("cosine"), "{scaled}");
    assert!((rms(&scaled, "x ") / rms(&ideal, "x ") - 1.0).abs() < 0.01, "{scaled}\n{ideal}");
    let lag = ["--steer-settling", "1.5"];
    let plain = run(&lag);
    let scaled = run(&[&lag[..], &["--cosine-scaling"]].concat());
    assert!(scaled.ends_with(said), "{scaled}");
    assert!(rms(&scaled, "y ") > 1.1 * rms(&plain, "y "), "{scaled}\n{plain}");
}

/// `--discretize` says so in the summary; on a straight line without turning the twist
/// is the velocity itself (exp of a pure translation), so the errors are the plain run's.
#[test]
fn discretized_runs_say_so() {
    let run = |extra: &[&str]| {
        let args = ["robots/mecanum.yaml", "--reference", "line:0.5,0", "--start", "0,0.2,0"];
        simulate(&[&args[..], &["--duration=5"], extra].concat())
    };
    let said = "discretized: each command the constant twist that reaches the pose the velocity asks for over the step\n";
    assert_eq!(run(&["--discretize"]), format!("{}{said}", run(&[])));
}
