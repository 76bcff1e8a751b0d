//! The keys of a description, each table in one place (docs/description.md, "The
//! top level", "Wheels", "Actuators and encoders", "Skid steer"). They are public so
//! that the documentation's tests (`tests/docs.rs`) and `wmr schema` read them.

use wmr_runtime::WheelKind;

/// The keys of the top-level mapping, in the order of docs/description.md's table.
pub const TOP_KEYS: &[&str] = &["name", "description", "angles", "wheels", "limits", "skid_steer"];

/// The keys of a wheel, in the order of docs/description.md's table. Which kinds each
/// belongs to is [`KIND_KEYS`]; a key not listed there belongs to every kind.
pub const WHEEL_KEYS: &[&str] = &[
    "name",
    "kind",
    "position",
    "radius",
    "beta",
    "offset",
    "delta",
    "gamma",
    "roller_radius",
    "steering_range",
    "driven",
    "steered",
    "actuator",
    "odometry_deviation",
];

/// The kinds of wheel, in the order of docs/description.md; `kind` spells each as
/// [`WheelKind::as_str`] does.
pub const WHEEL_KINDS: &[WheelKind] =
    &[WheelKind::Fixed, WheelKind::Orientable, WheelKind::Castor, WheelKind::Swedish];

/// The values of `kind`, as messages list them.
pub const KINDS: &str = "`fixed`, `orientable`, `castor` or `swedish`";

/// The wheel keys that belong to some kinds only: (key, the kinds it belongs to, why, for
/// "does not belong" messages).
pub const KIND_KEYS: &[(&str, &[WheelKind], &str)] = &[
    ("offset", &[WheelKind::Castor], "only castor wheels have a steering-link offset"),
    ("delta", &[WheelKind::Castor], "only castor wheels have a delta angle"),
    (
        "steered",
        &[WheelKind::Castor],
        "only a castor's steering may be actuated or not; an orientable wheel's always is",
    ),
    ("gamma", &[WheelKind::Swedish], "only Swedish wheels have rollers"),
    ("roller_radius", &[WheelKind::Swedish], "only Swedish wheels have rollers"),
    ("steering_range", &[WheelKind::Orientable], "only orientable wheels have a steering range"),
];

/// Which kinds a wheel key belongs to, and why, if it belongs to some kinds only
/// ([`KIND_KEYS`]).
pub fn key_kinds(key: &str) -> Option<(&'static [WheelKind], &'static str)> {
    KIND_KEYS.iter().find(|(k, _, _)| *k == key).map(|&(_, kinds, why)| (kinds, why))
}

/// The keys of a wheel's `actuator` block. Which wheels each belongs to depends on the
/// kind and on `driven` (see the `check_*_belongs` rules of the checker).
pub const ACTUATOR_KEYS: &[&str] = &["drive", "steer", "coupling"];

/// The keys of `actuator.drive`.
pub const DRIVE_KEYS: &[&str] = &["inverted", "ratio", "unit", "counts_per_rev"];

/// The keys of `actuator.steer`.
pub const STEER_KEYS: &[&str] = &["inverted", "zero", "ratio", "unit", "counts_per_rev"];

/// The values of `actuator.drive.unit`, the default first, the count unit last.
pub const DRIVE_UNITS: &[&str] = &["rad/s", "rpm", "counts/s"];

/// The values of `actuator.steer.unit`, the default first, the count unit last.
pub const STEER_UNITS: &[&str] = &["rad", "deg", "counts"];

/// The keys of `skid_steer`.
pub const SKID_STEER_KEYS: &[&str] = &["icr_factor"];

/// Rust keywords cannot be field names, and wheel names become fields of generated code.
pub const RUST_KEYWORDS: &[&str] = &[
    "abstract", "as", "async", "await", "become", "box", "break", "const", "continue", "crate",
    "do", "dyn", "else", "enum", "extern", "false", "final", "fn", "for", "gen", "if", "impl",
    "in", "let", "loop", "macro", "match", "mod", "move", "mut", "override", "priv", "pub", "ref",
    "return", "self", "static", "struct", "super", "trait", "true", "try", "type", "typeof",
    "unsafe", "unsized", "use", "virtual", "where", "while", "yield",
];
