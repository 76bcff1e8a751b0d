//! No input panics: thousands of mutated catalogue descriptions (deleted keys, swapped
//! kinds, NaN and huge numbers, broken YAML, grafted and mangled `actuator` and
//! `skid_steer` blocks) each give a model or clean diagnostics, and the models that
//! survive solve without panicking.

mod common;

use proptest::prelude::*;
use std::sync::LazyLock;
use wmr::model::Model;
use wmr::model::description;
use wmr::{Posture, Velocity};

/// Version 1.1 descriptions to mutate besides the catalogue: every key of `actuator`
/// and `skid_steer`, in block and flow style.
const V1_1: &[&str] = &[
    "name: swerve
angles: degrees
wheels:
  - name: fl
    kind: orientable
    position: {x: 0.3, y: 0.3}
    beta: 90
    radius: 0.05
    actuator:
      drive: {inverted: true, ratio: 24.0, unit: counts/s, counts_per_rev: 2048}
      steer: {inverted: false, zero: 90, ratio: 1.0, unit: rad}
      coupling: 0.25
  - name: fr
    kind: orientable
    position: {x: 0.3, y: -0.3}
    beta: 90
    radius: 0.05
    actuator:
      drive:
        unit: rpm
        ratio: 6.75
      steer:
        unit: deg
        ratio: 12.8
        inverted: true
        zero: -90
  - name: rl
    kind: orientable
    position: {x: -0.3, y: 0.3}
    radius: 0.05
    steering_range: [45, 135]
    actuator: {drive: {}, steer: {unit: counts, counts_per_rev: 4096}}
  - name: rr
    kind: orientable
    position: {x: -0.3, y: -0.3}
    beta: 90
    radius: 0.05
",
    "name: skid
angles: degrees
skid_steer: {icr_factor: 1.5}
wheels:
  - {name: fl, kind: fixed, position: {x: 0.3, y: 0.3}, beta: 90, radius: 0.1, actuator: {drive: {ratio: 30, unit: rpm}}}
  - {name: fr, kind: fixed, position: {x: 0.3, y: -0.3}, beta: 270, radius: 0.1, actuator: {drive: {inverted: true, ratio: 30, unit: rpm}}}
  - {name: rl, kind: fixed, position: {x: -0.3, y: 0.3}, beta: 90, radius: 0.1}
  - {name: rr, kind: fixed, position: {x: -0.3, y: -0.3}, beta: -90, radius: 0.1}
",
    "name: tracked
skid_steer:
  icr_factor: 2
wheels:
  - name: left
    kind: fixed
    position: {x: 0, y: 0.25}
    beta: 1.5707963267948966
    radius: 0.1
  - name: right
    kind: fixed
    position: {x: 0, y: -0.25}
    beta: 1.5707963267948966
    radius: 0.1
",
    "name: castors
wheels:
  - {name: a, kind: castor, position: {x: 0.2, y: 0.25}, offset: 0.05, radius: 0.06, driven: true, steered: true, actuator: {coupling: -0.5, drive: {ratio: 3, unit: counts/s, counts_per_rev: 1024}, steer: {zero: 0.5, unit: deg}}}
  - {name: b, kind: castor, position: {x: 0.2, y: -0.25}, offset: 0.05, radius: 0.06, driven: true, steered: true, actuator: {}}
  - {name: c, kind: castor, position: {x: -0.3, y: 0}, offset: 0.04, radius: 0.04, actuator: {steer: {inverted: true}}}
",
];

/// Every text to mutate: the catalogue's files, then [`V1_1`].
static SEEDS: LazyLock<Vec<String>> = LazyLock::new(|| {
    let mut seeds: Vec<String> = common::catalogue()
        .iter()
        .map(|(path, _)| std::fs::read_to_string(path).unwrap())
        .collect();
    seeds.extend(V1_1.iter().map(|s| s.to_string()));
    seeds
});

/// Values of `actuator` grafted into a wheel (valid or not).
const ACTUATORS: &[&str] = &[
    "{drive: {inverted: true, ratio: 24.0, unit: counts/s, counts_per_rev: 2048}, steer: {zero: 90, ratio: 1.0, unit: rad}, coupling: 0.25}",
    "{drive: {unit: rpm, ratio: 6.75}}",
    "{steer: {unit: deg, inverted: true, zero: -90, ratio: 12.8}}",
    "{steer: {unit: counts, counts_per_rev: 4096}}",
    "{coupling: -0.5}",
    "{}",
    "{drive: {}, steer: {}}",
    "{drive: {unit: counts/s}}",
    "{steer: {counts_per_rev: 1}}",
    "{drive: {ratio: 1e-300}, steer: {ratio: 1e300}}",
    "~",
    "[drive]",
];

/// `skid_steer` lines put at the top of a file (valid or not).
const SKID_STEERS: &[&str] = &[
    "skid_steer: {icr_factor: 1.5}",
    "skid_steer: {}",
    "skid_steer:",
    "skid_steer: {icr_factor: 0.5}",
    "skid_steer: {icr_factor: .nan}",
    "skid_steer: {icr_facter: 2}",
    "skid_steer: 1",
    "skid_steer:\n  icr_factor: 1e308",
];

/// The words of version 1.1 (keys and units), and what replaces them.
const WORDS: &[&str] = &[
    "actuator",
    "drive",
    "steer",
    "coupling",
    "inverted",
    "ratio",
    "unit",
    "counts_per_rev",
    "zero",
    "skid_steer",
    "icr_factor",
    "rad/s",
    "rpm",
    "counts/s",
    "rad",
    "deg",
    "counts",
    "true",
    "false",
    "driven",
    "ratoi",
    "",
    "~",
];

const NUMBERS: &[&str] = &[
    ".nan", ".inf", "-.inf", "1e308", "-1e308", "0", "-0.0", "1e-320", "1e6", "3.0e5", "\"1\"",
    "~", "[]", "{}",
];
const KINDS: &[&str] = &["fixed", "orientable", "castor", "swedish", "wheel", ""];
const JUNK: &[&str] =
    &["[", "]", "{", "}", ":", ",", "- ", "\t", "&a ", "*a", "!!str ", "'", "\"", "#", "\n  "];

#[derive(Clone, Debug)]
enum Edit {
    DeleteLine(usize),
    DuplicateLine(usize),
    Number(usize, usize),
    Kind(usize, usize),
    Junk(usize, usize),
    Truncate(usize),
    SwapLines(usize, usize),
    /// Gives the i-th wheel an `actuator` (one of [`ACTUATORS`], or a block-style one).
    Actuator(usize, usize),
    /// Puts one of [`SKID_STEERS`] at the top of the file.
    SkidSteer(usize),
    /// Replaces the i-th version 1.1 word (of [`WORDS`]) by another.
    Word(usize, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        any::<usize>().prop_map(Edit::DeleteLine),
        any::<usize>().prop_map(Edit::DuplicateLine),
        (any::<usize>(), 0..NUMBERS.len()).prop_map(|(a, b)| Edit::Number(a, b)),
        (any::<usize>(), 0..KINDS.len()).prop_map(|(a, b)| Edit::Kind(a, b)),
        (any::<usize>(), 0..JUNK.len()).prop_map(|(a, b)| Edit::Junk(a, b)),
        any::<usize>().prop_map(Edit::Truncate),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::SwapLines(a, b)),
        (any::<usize>(), 0..=ACTUATORS.len()).prop_map(|(a, b)| Edit::Actuator(a, b)),
        (0..SKID_STEERS.len()).prop_map(Edit::SkidSteer),
        (any::<usize>(), 0..WORDS.len()).prop_map(|(a, b)| Edit::Word(a, b)),
    ]
}

fn apply(text: &str, e: &Edit) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let n = lines.len().max(1);
    match *e {
        Edit::DeleteLine(i) if !lines.is_empty() => {
            lines.remove(i % n);
        }
        Edit::DuplicateLine(i) if !lines.is_empty() => {
            let l = lines[i % n].clone();
            lines.insert(i % n, l);
        }
        Edit::SwapLines(i, j) if !lines.is_empty() => lines.swap(i % n, j % n),
        Edit::Number(i, k) => {
            // Replace the i-th number-looking token.
            return replace_token(text, i, NUMBERS[k], |core| core.parse::<f64>().is_ok());
        }
        Edit::Word(i, k) => return replace_token(text, i, WORDS[k], |core| WORDS.contains(&core)),
        Edit::SkidSteer(k) => return format!("{}\n{text}", SKID_STEERS[k]),
        Edit::Actuator(i, k) => {
            let kinds: Vec<usize> =
                (0..lines.len()).filter(|&j| lines[j].contains("kind:")).collect();
            if !kinds.is_empty() {
                let j = kinds[i % kinds.len()];
                let l = lines[j].clone();
                if let Some(flow) =
                    l.strip_suffix('}').filter(|_| l.trim_start().starts_with("- {"))
                {
                    let value = ACTUATORS.get(k).copied().unwrap_or("{drive: {ratio: 3}}");
                    lines[j] = format!("{flow}, actuator: {value}}}");
                } else {
                    let indent = &l[..l.len() - l.trim_start().len()];
                    let indent = indent.replace('-', " ");
                    let block = match ACTUATORS.get(k) {
                        Some(value) => format!("{indent}actuator: {value}"),
                        None => format!(
                            "{indent}actuator:\n{indent}  drive:\n{indent}    ratio: 3\n{indent}    unit: rpm\n{indent}  coupling: 0.1"
                        ),
                    };
                    lines.insert(j + 1, block);
                }
            }
        }
        Edit::Kind(i, k) => {
            let kinds: Vec<usize> =
                (0..lines.len()).filter(|&j| lines[j].contains("kind:")).collect();
            if !kinds.is_empty() {
                let j = kinds[i % kinds.len()];
                let l = &lines[j];
                let start = l.find("kind:").unwrap_or(0) + 5;
                let end = l[start..].find([',', '}']).map_or(l.len(), |e| start + e);
                lines[j] = format!("{} {}{}", &l[..start], KINDS[k], &l[end..]);
            }
        }
        Edit::Junk(i, k) => {
            let mut s = text.to_string();
            let mut at = i % (s.len() + 1);
            while !s.is_char_boundary(at) {
                at -= 1;
            }
            s.insert_str(at, JUNK[k]);
            return s;
        }
        Edit::Truncate(i) => {
            let mut at = i % (text.len() + 1);
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            return text[..at].to_string();
        }
        _ => {}
    }
    lines.join("\n") + "\n"
}

/// Replaces the i-th token (modulo their number) for which `pick` holds.
fn replace_token(text: &str, i: usize, by: &str, pick: impl Fn(&str) -> bool) -> String {
    const ENDS: [char; 7] = [' ', ',', '{', '}', ']', ':', '\n'];
    let tokens = || text.split_inclusive(ENDS).map(|tok| (tok, tok.trim_end_matches(ENDS)));
    let count = tokens().filter(|(_, core)| pick(core)).count();
    if count == 0 {
        return text.to_string();
    }
    let mut seen = 0;
    let mut out = String::new();
    for (tok, core) in tokens() {
        if pick(core) {
            if seen == i % count {
                out.push_str(by);
                out.push_str(&tok[core.len()..]);
                seen += 1;
                continue;
            }
            seen += 1;
        }
        out.push_str(tok);
    }
    out
}

/// What a description that parses must satisfy: every conversion is finite and
/// invertible, and a skid-steer factor is at least 1.
fn check_description(d: &description::Description) -> Result<(), TestCaseError> {
    for w in &d.wheels {
        let (kd, c) = w.actuator.drive_conversion();
        let (ks, zero) = w.actuator.steer_conversion();
        for k in [kd, ks] {
            prop_assert!(k.is_finite() && k != 0.0 && (1.0 / k).is_finite(), "{}: {k}", w.name);
        }
        prop_assert!(c.is_finite() && zero.is_finite(), "{}", w.name);
        prop_assert!(w.name.len() <= description::MAX_NAME_LENGTH);
    }
    if let Some(s) = d.skid_steer {
        prop_assert!(s.icr_factor.is_finite() && s.icr_factor >= 1.0);
        prop_assert!(d.wheels.iter().all(|w| w.params == wmr::model::KindParams::Fixed));
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 4000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_descriptions_never_panic(file in 0usize..1024, edits in prop::collection::vec(edit(), 1..4), v in prop::array::uniform3(-5.0..5.0f64)) {
        let mut text = SEEDS[file % SEEDS.len()].clone();
        for e in &edits {
            text = apply(&text, e);
        }
        let parsed = description::parse("m.yaml", &text);
        match &parsed {
            Ok(d) => check_description(d)?,
            // The model is rejected for the same reasons as its description.
            Err(errors) => prop_assert_eq!(&Model::parse("m.yaml", &text).unwrap_err(), errors),
        }
        match Model::parse("m.yaml", &text) {
            Ok(model) => {
                // Whatever survives must solve, or refuse, without panicking.
                let angles = model.initial_angles();
                for vel in [Velocity::linear(v[0], v[1]), Velocity::new(v[0], v[1], v[2]), Velocity::new(f64::NAN, 0.0, f64::INFINITY)] {
                    if let Ok(sol) = model.inverse(&Posture::new(0.0, 0.0, v[2]), &vel, &angles) {
                        prop_assert!(sol.wheels.iter().all(|w| w.command.is_finite()));
                        let _ = model.forward(v[2], &model.readings(&sol));
                    }
                }
            }
            Err(errors) => {
                prop_assert!(!errors.0.is_empty());
                for d in &errors.0 {
                    prop_assert!(d.line >= 1 && d.column >= 1, "{d}");
                    prop_assert!(d.to_string().starts_with("m.yaml:"), "{d}");
                    prop_assert!(!d.message.is_empty());
                }
            }
        }
    }
}
