//! Shared by the tests: fixtures, reading outputs back, and models of outputs that use
//! the description's version 1.1 keys before the parser accepts them.
#![allow(dead_code)]

use serde_yaml::Value;
use wmr_model::Model;
use wmr_urdf::{Import, ImportOptions, import};

/// The text of fixture `tests/urdf/NAME.urdf`.
pub fn fixture(name: &str) -> String {
    let path = format!("{}/tests/urdf/{name}.urdf", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

pub fn imported(name: &str, options: &ImportOptions) -> Import {
    let text = fixture(name);
    import(&format!("{name}.urdf"), &text, options).unwrap_or_else(|e| panic!("{e}"))
}

/// The YAML read back as a tree.
pub fn tree(yaml: &str) -> Value {
    serde_yaml::from_str(yaml).unwrap_or_else(|e| panic!("{e}\n{yaml}"))
}

/// Wheel `name` of a description tree.
pub fn wheel<'a>(t: &'a Value, name: &str) -> &'a Value {
    t["wheels"]
        .as_sequence()
        .and_then(|l| l.iter().find(|w| w["name"].as_str() == Some(name)))
        .unwrap_or_else(|| panic!("no wheel {name}"))
}

pub fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v:?}"))
}

pub fn close(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() <= 1e-9 * (1.0 + b.abs()), "{what}: {a} != {b}");
}

/// Whether a parse error is only the parser not knowing the version 1.1 keys yet.
pub fn only_new_keys(e: &wmr_model::Errors) -> bool {
    !e.0.is_empty()
        && e.0.iter().all(|d| {
            d.message.starts_with("unknown key `actuator`")
                || d.message.starts_with("unknown key `skid_steer`")
        })
}

/// Round trip through `Model::parse`: the model, or `None` (with a note on stderr)
/// when the parser on this branch does not know `actuator` / `skid_steer` yet.
/// TODO(after merging the version 1.1 parser): remove the skip.
pub fn round_trip(file: &str, yaml: &str) -> Option<Model> {
    match Model::parse(file, yaml) {
        Ok(m) => Some(m),
        Err(e) if only_new_keys(&e) => {
            eprintln!(
                "SKIPPED round trip of {file}: the parser does not accept the version 1.1 keys yet ({e})"
            );
            None
        }
        Err(e) => panic!("{file} does not parse: {e}\n{yaml}"),
    }
}

/// A model of `yaml` for the export tests: parsed as is where the parser can, else with
/// the `actuator` lines commented out (same line numbers) and the full text put back as
/// the description's text, which is where the exports read the version 1.1 keys from.
pub fn model(file: &str, yaml: &str) -> Model {
    if let Ok(m) = Model::parse(file, yaml) {
        return m;
    }
    let plain: String = yaml
        .lines()
        .map(|l| {
            let t = l.trim_start();
            if t.starts_with("actuator") || t.starts_with("drive:") || t.starts_with("steer:") {
                format!("# {l}\n")
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    let mut m = Model::parse(file, &plain).unwrap_or_else(|e| panic!("{e}\n{plain}"));
    m.description.text = yaml.to_string();
    m
}
