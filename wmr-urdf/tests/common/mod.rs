//! Shared by the tests: fixtures, and reading outputs back (as YAML trees, and as wmr
//! models).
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

/// The description read back by wmr: `Model::parse` must accept every import.
pub fn round_trip(file: &str, yaml: &str) -> Model {
    Model::parse(file, yaml).unwrap_or_else(|e| panic!("{file} does not parse: {e}\n{yaml}"))
}

/// Wheel `name` of a model.
pub fn model_wheel<'a>(m: &'a Model, name: &str) -> &'a wmr_model::Wheel {
    m.description
        .wheels
        .iter()
        .find(|w| w.name == name)
        .unwrap_or_else(|| panic!("no wheel {name} in {}", m.description.file))
}

/// The wheel names of a model, in file order.
pub fn names(m: &Model) -> Vec<&str> {
    m.description.wheels.iter().map(|w| w.name.as_str()).collect()
}

/// Checks a wheel's `actuator` as the import writes it (a sign and a zero, ratio 1, no
/// unit, no coupling): `drive` is `Some(inverted)` for a drive block, `steer`
/// `Some((inverted, zero))` for a steer block.
pub fn actuator(w: &wmr_model::Wheel, drive: Option<bool>, steer: Option<(bool, f64)>) {
    use wmr_model::description::{DriveUnit, SteerUnit};
    let a = &w.actuator;
    assert_eq!(a.drive.map(|d| d.inverted), drive, "{}: actuator.drive", w.name);
    if let Some(d) = a.drive {
        assert_eq!((d.ratio, d.unit), (1.0, DriveUnit::RadPerSecond), "{}: drive", w.name);
    }
    assert_eq!(a.steer.map(|s| s.inverted), steer.map(|s| s.0), "{}: actuator.steer", w.name);
    if let (Some(s), Some((_, zero))) = (a.steer, steer) {
        close(s.zero, zero, &format!("{}: actuator.steer.zero", w.name));
        assert_eq!((s.ratio, s.unit), (1.0, SteerUnit::Radian), "{}: steer", w.name);
    }
    assert_eq!(a.coupling, 0.0, "{}: coupling", w.name);
}
