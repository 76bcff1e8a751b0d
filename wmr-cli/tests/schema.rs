//! `wmr schema` held to the parser: the committed copy is the command's output; its
//! keys are the parser's tables; every catalogue file, template and accepted example of
//! the docs validates; files the parser rejects for their structure are rejected; and
//! over thousands of mutations of those files, the schema rejects nothing the parser
//! accepts, and everything the parser rejects for a reason the schema states.

#[path = "../../tests/support/markdown.rs"]
mod markdown;

use serde_json::Value as Json;
use serde_yaml::Value as Yaml;
use std::collections::BTreeSet;
use std::path::PathBuf;
use std::process::Command;
use wmr::LimitKey;
use wmr::model::description::keys::{
    ACTUATOR_KEYS, DRIVE_KEYS, DRIVE_UNITS, SKID_STEER_KEYS, STEER_KEYS, STEER_UNITS, TOP_KEYS,
    WHEEL_KEYS, WHEEL_KINDS,
};

fn schema_text() -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_wmr")).arg("schema").output().expect("wmr runs");
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stderr.is_empty());
    String::from_utf8(out.stdout).unwrap()
}

fn schema() -> Json {
    serde_json::from_str(&schema_text()).expect("wmr schema prints JSON")
}

fn validator() -> jsonschema::Validator {
    jsonschema::validator_for(&schema()).expect("the schema is a valid draft-7 schema")
}

fn to_json(yaml: &Yaml) -> Json {
    serde_json::to_value(yaml).expect("a description converts to JSON")
}

fn yaml(text: &str) -> Yaml {
    serde_yaml::from_str(text).expect("valid YAML")
}

/// Why the schema rejects a file, for messages.
fn errors(v: &jsonschema::Validator, json: &Json) -> String {
    v.iter_errors(json)
        .map(|e| format!("{} at {}", e, e.instance_path()))
        .collect::<Vec<_>>()
        .join("; ")
}

/// Every description of the project: the catalogue, the test robots, the templates.
fn descriptions() -> Vec<(PathBuf, String)> {
    let root = markdown::root();
    let mut out = Vec::new();
    for dir in ["robots", "tests/robots", "wmr-cli/templates"] {
        let mut files: Vec<PathBuf> = std::fs::read_dir(root.join(dir))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
            .collect();
        files.sort();
        for f in files {
            let text = std::fs::read_to_string(&f).unwrap();
            out.push((f, text));
        }
    }
    assert!(out.len() >= 24, "{} descriptions", out.len());
    out
}

#[test]
fn the_committed_schema_is_the_commands_output() {
    let committed =
        std::fs::read_to_string(markdown::root().join("docs/description.schema.json")).unwrap();
    assert!(
        committed == schema_text(),
        "docs/description.schema.json is stale: run `cargo run -p wmr-cli -- schema > docs/description.schema.json`"
    );
}

#[test]
fn usage_errors_exit_with_2() {
    let out = Command::new(env!("CARGO_BIN_EXE_wmr"))
        .args(["schema", "robots/car.yaml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        String::from_utf8(out.stderr).unwrap(),
        "error: unexpected argument 'robots/car.yaml' found\n\nUsage: wmr schema\n\nFor more information, try '--help'.\n"
    );
    assert!(out.stdout.is_empty());
}

fn keys(v: &Json) -> Vec<String> {
    v.as_object().unwrap_or_else(|| panic!("not an object: {v}")).keys().cloned().collect()
}

fn strings(v: &Json) -> Vec<String> {
    v.as_array().unwrap().iter().map(|s| s.as_str().unwrap().to_string()).collect()
}

#[test]
fn the_schemas_keys_are_the_parsers_tables() {
    let s = schema();
    let d = &s["definitions"];
    let own = |t: &[&str]| t.iter().map(|k| k.to_string()).collect::<Vec<_>>();
    assert_eq!(keys(&s["properties"]), own(TOP_KEYS));
    assert_eq!(keys(&d["wheel"]["properties"]), own(WHEEL_KEYS));
    assert_eq!(keys(&d["actuator"]["properties"]), own(ACTUATOR_KEYS));
    assert_eq!(keys(&d["drive"]["properties"]), own(DRIVE_KEYS));
    assert_eq!(keys(&d["steer"]["properties"]), own(STEER_KEYS));
    assert_eq!(keys(&s["properties"]["skid_steer"]["properties"]), own(SKID_STEER_KEYS));
    let limits: Vec<String> = LimitKey::ALL.iter().map(|k| k.name().to_string()).collect();
    assert_eq!(keys(&s["properties"]["limits"]["properties"]), limits);
    assert_eq!(strings(&d["drive"]["properties"]["unit"]["enum"]), own(DRIVE_UNITS));
    assert_eq!(strings(&d["steer"]["properties"]["unit"]["enum"]), own(STEER_UNITS));
    let kinds: Vec<String> = WHEEL_KINDS.iter().map(|k| k.as_str().to_string()).collect();
    assert_eq!(strings(&d["wheel"]["properties"]["kind"]["enum"]), kinds);
    for key in WHEEL_KEYS.iter().chain(TOP_KEYS) {
        let v = if TOP_KEYS.contains(key) {
            &s["properties"][key]
        } else {
            &d["wheel"]["properties"][key]
        };
        assert_ne!(*v, serde_json::json!({}), "{key} accepts anything");
    }
}

/// The parser's position keys, read from its message for a key it does not know.
#[test]
fn position_keys_are_the_parsers() {
    let s = schema();
    let forms = s["definitions"]["position"]["oneOf"].as_array().unwrap();
    for (form, given) in [(0, "{x: 0, y: 0, zzzzzzzz: 1}"), (1, "{l: 0, alpha: 0, zzzzzzzz: 1}")] {
        let text = format!(
            "name: t\nwheels:\n  - {{name: a, kind: castor, position: {given}, offset: 0.1, radius: 0.1}}\n"
        );
        let err = wmr::model::description::parse("t.yaml", &text).unwrap_err().0;
        let message = &err[0].message;
        let listed =
            message.split("expected one of ").nth(1).unwrap_or_else(|| panic!("{message}"));
        assert_eq!(markdown::code(listed), keys(&forms[form]["properties"]), "{message}");
    }
}

#[test]
fn every_description_of_the_project_validates() {
    let v = validator();
    for (path, text) in descriptions() {
        let json = to_json(&yaml(&text));
        assert!(v.is_valid(&json), "{}: {}", path.display(), errors(&v, &json));
    }
}

/// The docs' full examples: those the parser accepts validate, those it rejects for
/// their structure do not.
#[test]
fn the_docs_examples_validate_as_the_parser_judges_them() {
    let v = validator();
    let mut seen = (0, 0);
    for (page, doc) in markdown::pages() {
        for b in markdown::blocks(&doc).into_iter().filter(|b| b.info == "yaml") {
            let json = to_json(&yaml(&b.body));
            match wmr::model::description::parse("robot.yaml", &b.body) {
                Ok(_) => {
                    assert!(v.is_valid(&json), "{page}:{}: {}", b.line, errors(&v, &json));
                    seen.0 += 1;
                }
                Err(e) if e.0.iter().any(|d| stated(&d.message)) => {
                    assert!(!v.is_valid(&json), "{page}:{}: the schema accepts {e}", b.line);
                    seen.1 += 1;
                }
                Err(_) => {}
            }
        }
    }
    assert!(seen.0 >= 6 && seen.1 >= 3, "{seen:?}");
}

/// Whether the schema states the rule behind a parser message (the rest, such as
/// unique names, sin(gamma) != 0, parallel axles or min < max, it cannot say).
fn stated(message: &str) -> bool {
    [
        "unknown key",
        "missing key",
        "does not belong",
        "unknown kind",
        "must be a number",
        "must be `true` or `false`",
        "must be text",
        "must be a mapping",
        "must be a list",
        "is a mapping with keys",
        "must be `[min, max]`",
        "must be `{l: L, alpha: A}` or `{x: X, y: Y}`",
        "mixes polar",
        "is malformed",
        "is a Rust keyword",
        "characters long",
        "must be an identifier",
        "unknown drive unit",
        "unknown steer unit",
        "`unit` must be",
        "`kind` must be",
        "`angles` must be",
        "must be positive",
        "is out of range",
        "is too small",
        "must be at least 1",
        "may not be combined with `skid_steer`",
        "offset must be non-zero",
        "is a distance and must be >= 0",
        "wheels; a robot has 1 to",
    ]
    .iter()
    .any(|s| message.contains(s))
}

/// The rejections the issue names, each with the parser's exact message.
#[test]
fn what_the_parser_rejects_for_its_structure_the_schema_rejects() {
    let base = "name: demo\nangles: degrees\nwheels:\n  - {name: left, kind: fixed, position: {x: 0, y: 0.2}, beta: 90, radius: 0.1}\n  - {name: right, kind: fixed, position: {x: 0, y: -0.2}, beta: 90, radius: 0.1}\n  - {name: caster, kind: castor, position: {x: -0.3, y: 0}, offset: 0.04, radius: 0.03}\n";
    let v = validator();
    assert!(v.is_valid(&to_json(&yaml(base))));
    assert!(wmr::model::Model::parse("t.yaml", base).is_ok());
    let cases: [(String, &[&str]); 9] = [
        (
            format!("{base}colour: red\n"),
            &[
                "unknown key `colour`: expected one of `name`, `description`, `angles`, `wheels`, `limits`, `skid_steer`",
            ],
        ),
        (
            base.replace("radius: 0.03", "radious: 0.03"),
            &[
                "missing key `radius`: the wheel radius r > 0, in metres",
                "unknown key `radious`: did you mean `radius`?",
            ],
        ),
        (
            base.replace("kind: castor", "kind: tank"),
            &["unknown kind `tank`: expected `fixed`, `orientable`, `castor` or `swedish`"],
        ),
        (
            base.replacen("beta: 90,", "beta: 90, gamma: 45,", 1),
            &[
                "`gamma` does not belong to a fixed wheel: only Swedish wheels have rollers; remove it or change `kind`",
            ],
        ),
        (
            base.replacen("beta: 90, ", "", 1),
            &["missing key `beta`: a fixed wheel needs its constant axle angle"],
        ),
        (
            base.replace("radius: 0.03", "radius: 0.03, actuator: {drive: {unit: rpm}}"),
            &[
                "`drive` does not belong to a wheel that is not driven (castors default to `driven: false`): only a driven wheel's rotation has a motor; set `driven: true` or remove `drive`",
            ],
        ),
        (
            base.replacen("radius: 0.1", "radius: 0.1, actuator: {drive: {unit: counts/s}}", 1),
            &[
                "missing key `counts_per_rev`: `unit: counts/s` needs the encoder counts per motor revolution, e.g. `counts_per_rev: 2048`",
            ],
        ),
        (
            base.replace("{x: -0.3, y: 0}", "{x: -0.3, alpha: 0}"),
            &[
                "`position` mixes polar (`l`, `alpha`) and Cartesian (`x`, `y`) keys: use `{l: L, alpha: A}` or `{x: X, y: Y}`",
            ],
        ),
        (
            format!("{base}skid_steer: {{}}\n"),
            &[
                "`kind: castor` may not be combined with `skid_steer`: the skid-steer model (an equivalent differential drive, Mandow et al., IROS 2007) has fixed wheels on parallel axles only; make this wheel `kind: fixed` or remove `skid_steer`",
            ],
        ),
    ];
    for (text, expected) in cases {
        let err = wmr::model::description::parse("t.yaml", &text).unwrap_err().0;
        let messages: Vec<&str> = err.iter().map(|d| d.message.as_str()).collect();
        assert_eq!(messages, expected);
        assert!(!v.is_valid(&to_json(&yaml(&text))), "the schema accepts: {expected:?}");
    }
}

/// One change to a description.
enum Mutation {
    Remove(Vec<Step>),
    Set(Vec<Step>, Yaml),
    Insert(Vec<Step>, String, Yaml),
}

#[derive(Clone)]
enum Step {
    Key(Yaml),
    Index(usize),
}

fn at<'a>(v: &'a mut Yaml, path: &[Step]) -> &'a mut Yaml {
    path.iter().fold(v, |v, s| match s {
        Step::Key(k) => v.as_mapping_mut().unwrap().get_mut(k).unwrap(),
        Step::Index(i) => &mut v.as_sequence_mut().unwrap()[*i],
    })
}

/// Values that each stand for a kind of mistake or of valid change.
fn pool() -> Vec<Yaml> {
    [
        "null",
        "true",
        "false",
        "0",
        "-1",
        "0.05",
        "1",
        "90",
        "2e6",
        "1e-7",
        "x",
        "fixed",
        "orientable",
        "castor",
        "swedish",
        "rpm",
        "counts",
        "deg",
        "degrees",
        "[0, 1]",
        "[1, 0]",
        "[0]",
        "{}",
        "{x: 0, y: 0}",
        "{l: 1, alpha: 0}",
        "{drive: {}}",
        "{steer: {zero: 1}}",
        "{coupling: 0.5}",
        "for",
        "Left",
    ]
    .iter()
    .map(|s| yaml(s))
    .collect()
}

fn mutations(v: &Yaml, path: &mut Vec<Step>, out: &mut Vec<Mutation>) {
    let all_keys: BTreeSet<&str> = TOP_KEYS
        .iter()
        .chain(WHEEL_KEYS)
        .chain(ACTUATOR_KEYS)
        .chain(DRIVE_KEYS)
        .chain(STEER_KEYS)
        .chain(SKID_STEER_KEYS)
        .copied()
        .chain(["zzz", "l", "alpha", "x", "y", "wheel_speed"])
        .collect();
    match v {
        Yaml::Mapping(m) => {
            for (k, child) in m {
                path.push(Step::Key(k.clone()));
                out.push(Mutation::Remove(path.clone()));
                mutations(child, path, out);
                path.pop();
            }
            for key in &all_keys {
                if !m.contains_key(*key) {
                    for value in ["0.1", "true", "1", "{}", "[0, 1]"] {
                        out.push(Mutation::Insert(path.clone(), key.to_string(), yaml(value)));
                    }
                }
            }
        }
        Yaml::Sequence(s) => {
            for (i, child) in s.iter().enumerate() {
                path.push(Step::Index(i));
                mutations(child, path, out);
                path.pop();
            }
        }
        _ => {}
    }
    if !path.is_empty() {
        for p in pool() {
            out.push(Mutation::Set(path.clone(), p));
        }
    }
}

fn apply(v: &Yaml, m: &Mutation) -> Yaml {
    let mut v = v.clone();
    match m {
        Mutation::Remove(path) => {
            let (last, parent) = path.split_last().unwrap();
            let Step::Key(k) = last else { unreachable!() };
            at(&mut v, parent).as_mapping_mut().unwrap().remove(k);
        }
        Mutation::Set(path, value) => *at(&mut v, path) = value.clone(),
        Mutation::Insert(path, key, value) => {
            at(&mut v, path)
                .as_mapping_mut()
                .unwrap()
                .insert(Yaml::from(key.as_str()), value.clone());
        }
    }
    v
}

#[test]
fn over_mutations_the_schema_agrees_with_the_parser() {
    let v = validator();
    let (mut accepted, mut rejected, mut unstated) = (0, 0, 0);
    // A few files of each shape: every kind, actuator blocks, skid steer, limits.
    let chosen = [
        "forklift.yaml",
        "car.yaml",
        "swerve.yaml",
        "skid_steer.yaml",
        "castor_delta.yaml",
        "mixed.yaml",
        "omni.yaml",
        "mecanum.yaml",
    ];
    for (path, text) in descriptions() {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        if !chosen.contains(&name.as_str()) {
            continue;
        }
        let original = yaml(&text);
        let mut all = Vec::new();
        mutations(&original, &mut Vec::new(), &mut all);
        for m in &all {
            let mutated = apply(&original, m);
            let text = serde_yaml::to_string(&mutated).unwrap();
            let json = to_json(&mutated);
            let valid = v.is_valid(&json);
            match wmr::model::description::parse("m.yaml", &text) {
                Ok(_) => {
                    assert!(
                        valid,
                        "{name}: the schema rejects what the parser accepts:\n{text}\n{}",
                        errors(&v, &json)
                    );
                    accepted += 1;
                }
                Err(e) if e.0.iter().any(|d| stated(&d.message)) => {
                    assert!(
                        !valid,
                        "{name}: the schema accepts what the parser rejects ({e}):\n{text}"
                    );
                    rejected += 1;
                }
                Err(_) => unstated += 1,
            }
        }
    }
    // Every outcome is exercised.
    assert!(accepted > 500 && rejected > 5000 && unstated > 20, "{accepted} {rejected} {unstated}");
}
