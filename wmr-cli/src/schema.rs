//! `wmr schema`: a JSON Schema (draft 7) of the description, for editors to validate
//! and complete robot files as they are typed. It is built here from the parser's own
//! tables (`wmr::model::description::keys`, `LimitKey::ALL`, the parser's bounds), so
//! that a key added to the format is a key of the schema.
//!
//! The parser reads the YAML by hand, so no schema can be derived from its types: the
//! structure is written once here, and `wmr-cli/tests/schema.rs` holds it to the
//! parser (every catalogue file and template validates; files the parser rejects for
//! their structure are rejected; no mutation the parser accepts is rejected). What a
//! schema cannot say (unique names, sin(gamma) != 0, parallel axles, the robot's type)
//! stays `wmr inspect`'s.

use serde_json::{Map, Value, json};
use wmr::LimitKey;
use wmr::WheelKind;
use wmr::model::description::keys::{
    ACTUATOR_KEYS, DRIVE_KEYS, DRIVE_UNITS, KIND_KEYS, RUST_KEYWORDS, SKID_STEER_KEYS, STEER_KEYS,
    STEER_UNITS, TOP_KEYS, WHEEL_KEYS, WHEEL_KINDS,
};
use wmr::model::description::{
    MAX_ACTUATOR_FACTOR, MAX_LENGTH, MAX_NAME_LENGTH, MAX_WHEELS, MIN_ACTUATOR_FACTOR, MIN_RADIUS,
    ZERO_TOLERANCE,
};

/// The keys every wheel must have, whatever its kind.
pub const REQUIRED_WHEEL_KEYS: &[&str] = &["name", "kind", "position", "radius"];

/// The further keys each kind of wheel must have.
pub fn required_for(kind: WheelKind) -> &'static [&'static str] {
    match kind {
        WheelKind::Fixed => &["beta"],
        WheelKind::Orientable => &[],
        WheelKind::Castor => &["offset"],
        WheelKind::Swedish => &["beta", "gamma", "roller_radius"],
    }
}

/// The schema, as `wmr schema` prints it (two-space indents, a final newline).
pub fn text() -> String {
    let mut out = serde_json::to_string_pretty(&schema()).expect("a JSON value serializes");
    out.push('\n');
    out
}

/// The schema of a description.
pub fn schema() -> Value {
    let mut top = Map::new();
    for key in TOP_KEYS {
        top.insert(key.to_string(), top_key(key).unwrap_or_else(|| json!({})));
    }
    json!({
        "$schema": "http://json-schema.org/draft-07/schema#",
        "title": "wmr robot description",
        "description": "One wheeled mobile robot: its wheels, where they are, and which of their motions are actuated (format 1.1). `wmr inspect FILE` is the final judge: it also checks what a schema cannot (unique names, the geometry, the robot's type).",
        "type": "object",
        "additionalProperties": false,
        "required": ["name", "wheels"],
        "properties": top,
        // A skid-steer base has fixed wheels only.
        "if": {"required": ["skid_steer"]},
        "then": {"properties": {"wheels": {"items": {"properties": {"kind": {"const": "fixed"}}}}}},
        "definitions": {
            "identifier": {
                "type": "string",
                "pattern": "^[a-z][a-z0-9_]*$",
                "not": {"enum": RUST_KEYWORDS},
                "description": "A lowercase letter followed by lowercase letters, digits or `_`; not a Rust keyword."
            },
            "length": {"type": "number", "minimum": -MAX_LENGTH, "maximum": MAX_LENGTH},
            "radius": {"type": "number", "minimum": MIN_RADIUS, "maximum": MAX_LENGTH},
            "angle": {"type": "number"},
            "factor": {"type": "number", "minimum": MIN_ACTUATOR_FACTOR, "maximum": MAX_ACTUATOR_FACTOR},
            "position": {
                "description": "Where the wheel's centre (a castor: its steering axis) is in frame R, metres: polar `{l: L, alpha: A}` or Cartesian `{x: X, y: Y}`.",
                "oneOf": [
                    {
                        "type": "object",
                        "additionalProperties": false,
                        "required": ["x", "y"],
                        "properties": {
                            "x": {"$ref": "#/definitions/length", "description": "Along X of R (metres)."},
                            "y": {"$ref": "#/definitions/length", "description": "Along Y of R (metres)."}
                        }
                    },
                    {
                        "type": "object",
                        "additionalProperties": false,
                        "required": ["l", "alpha"],
                        "properties": {
                            "l": {"type": "number", "minimum": 0, "maximum": MAX_LENGTH, "description": "Distance from the origin of R (metres, >= 0)."},
                            "alpha": {"$ref": "#/definitions/angle", "description": "Polar angle from X of R (in the file's `angles` unit)."}
                        }
                    }
                ]
            },
            "wheel": wheel(),
            "actuator": actuator(),
            "drive": motor(DRIVE_KEYS, DRIVE_UNITS, "The drive motor and its encoder: what they see of `phi_dot`."),
            "steer": motor(STEER_KEYS, STEER_UNITS, "The steering motor or encoder: what it sees of `beta`."),
        }
    })
}

fn top_key(key: &str) -> Option<Value> {
    Some(match key {
        "name" => json!({
            "allOf": [{"$ref": "#/definitions/identifier"}],
            "description": "The robot's identifier, e.g. `my_robot`."
        }),
        "description" => {
            json!({"type": "string", "description": "Free text, copied into generated docs."})
        }
        "angles" => json!({
            "enum": ["radians", "degrees"],
            "default": "radians",
            "description": "The unit of every angle in this file: beta, alpha, delta, gamma, steering_range, actuator.steer.zero."
        }),
        "wheels" => json!({
            "type": "array",
            "minItems": 1,
            "maxItems": MAX_WHEELS,
            "items": {"$ref": "#/definitions/wheel"},
            "description": "The wheels, 1 to 16; their order is the order of every output."
        }),
        "limits" => {
            let mut props = Map::new();
            for k in LimitKey::ALL {
                props.insert(
                    k.name().to_string(),
                    json!({
                        "type": "number",
                        "exclusiveMinimum": 0,
                        "description": format!("{} ({}); omit for no limit.", capitalized(k.meaning()), k.unit())
                    }),
                );
            }
            json!({
                "type": "object",
                "additionalProperties": false,
                "properties": props,
                "description": "Optional limits, each a positive number in SI units."
            })
        }
        "skid_steer" => {
            let mut props = Map::new();
            for k in SKID_STEER_KEYS {
                props.insert(k.to_string(), skid_steer_key(k)?);
            }
            json!({
                "type": "object",
                "additionalProperties": false,
                "properties": props,
                "description": "The robot turns by skidding: fixed wheels on parallel axles, modelled as an equivalent differential drive."
            })
        }
        _ => return None,
    })
}

fn skid_steer_key(key: &str) -> Option<Value> {
    Some(match key {
        "icr_factor" => json!({
            "type": "number",
            "minimum": 1,
            "default": 1,
            "description": "How much wider than the wheels the base turns (>= 1): 1 is the ideal model; measure it."
        }),
        _ => return None,
    })
}

fn wheel_key(key: &str) -> Option<Value> {
    Some(match key {
        "name" => json!({
            "allOf": [{"$ref": "#/definitions/identifier"}],
            "maxLength": MAX_NAME_LENGTH,
            "description": "The wheel's identifier, unique in the file; a field name in generated code."
        }),
        "kind" => json!({
            "enum": WHEEL_KINDS.iter().map(|k| k.as_str()).collect::<Vec<_>>(),
            "description": "fixed (its axle never turns), orientable (steered about its centre), castor (steered about an offset axis) or swedish (rollers on its rim: mecanum, omni)."
        }),
        "position" => json!({"$ref": "#/definitions/position"}),
        "radius" => {
            json!({"$ref": "#/definitions/radius", "description": "The wheel radius r (metres)."})
        }
        "beta" => json!({
            "$ref": "#/definitions/angle",
            "description": "The axle's angle from X of R: constant for fixed and Swedish wheels (required), the starting angle of orientable wheels and castors. 90 degrees rolls along X."
        }),
        "offset" => json!({
            "allOf": [
                {"$ref": "#/definitions/length"},
                {"not": {"exclusiveMinimum": -ZERO_TOLERANCE, "exclusiveMaximum": ZERO_TOLERANCE}}
            ],
            "description": "Castor: the steering link d from the steering axis to the wheel's centre (metres, non-zero)."
        }),
        "delta" => {
            json!({"$ref": "#/definitions/angle", "default": 0, "description": "Castor: the angle delta of the wheel to its steering link (default 0)."})
        }
        "gamma" => {
            json!({"$ref": "#/definitions/angle", "description": "Swedish: the rollers' angle to the wheel's plane (45 degrees: mecanum, 90: omni)."})
        }
        "roller_radius" => {
            json!({"$ref": "#/definitions/radius", "description": "Swedish: the rollers' radius (metres)."})
        }
        "steering_range" => json!({
            "type": "array",
            "minItems": 2,
            "maxItems": 2,
            "items": {"$ref": "#/definitions/angle"},
            "description": "Orientable: the reachable steering angles [min, max] (min < max); absent: unlimited."
        }),
        "driven" => {
            json!({"type": "boolean", "description": "Whether its rotation phi_dot is actuated (default: true, castors false)."})
        }
        "steered" => {
            json!({"type": "boolean", "default": false, "description": "Castor: whether its steering is actuated (default false)."})
        }
        "actuator" => json!({"$ref": "#/definitions/actuator"}),
        "odometry_deviation" => json!({
            "type": "number",
            "exclusiveMinimum": 0,
            "description": "The standard deviation of the wheel's readings in the odometry (m/s: encoder noise times the radius, plus slip); the odometry weighs each wheel by its inverse. Every wheel the odometry reads (driven, orientable, steered castor) has one, or none does."
        }),
        _ => return None,
    })
}

fn wheel() -> Value {
    let mut props = Map::new();
    for key in WHEEL_KEYS {
        props.insert(key.to_string(), wheel_key(key).unwrap_or_else(|| json!({})));
    }
    let is = |kind: &str| json!({"required": ["kind"], "properties": {"kind": {"const": kind}}});
    let mut rules = Vec::new();
    for &kind in WHEEL_KINDS {
        // The keys of other kinds do not belong.
        let mut banned = Map::new();
        for (key, kinds, _) in KIND_KEYS {
            if !kinds.contains(&kind) {
                banned.insert(key.to_string(), Value::Bool(false));
            }
        }
        if matches!(kind, WheelKind::Fixed | WheelKind::Swedish) {
            // A constant axle: nothing steers it, and no steering turns the wheel.
            banned.insert(
                "actuator".to_string(),
                json!({"properties": {"steer": false, "coupling": false}}),
            );
        }
        rules.push(json!({
            "if": is(kind.as_str()),
            "then": {"required": required_for(kind), "properties": banned}
        }));
    }
    // A wheel that is not driven has no drive motor (castors are not driven by default).
    let no_drive =
        json!({"properties": {"actuator": {"properties": {"drive": false, "coupling": false}}}});
    rules.push(json!({
        "if": {"required": ["driven"], "properties": {"driven": {"const": false}}},
        "then": no_drive
    }));
    rules.push(json!({
        "if": {"required": ["kind"], "properties": {"kind": {"const": "castor"}}, "not": {"required": ["driven"]}},
        "then": no_drive
    }));
    json!({
        "type": "object",
        "additionalProperties": false,
        "required": REQUIRED_WHEEL_KEYS,
        "properties": props,
        "allOf": rules
    })
}

fn actuator() -> Value {
    let mut props = Map::new();
    for key in ACTUATOR_KEYS {
        let v = match *key {
            "drive" => json!({"$ref": "#/definitions/drive"}),
            "steer" => json!({"$ref": "#/definitions/steer"}),
            "coupling" => json!({
                "type": "number",
                "default": 0,
                "description": "Wheel revolutions caused by one steering revolution with the drive motor held (coaxial swerve modules); driven wheels that steer only."
            }),
            _ => json!({}),
        };
        props.insert(key.to_string(), v);
    }
    json!({
        "type": "object",
        "additionalProperties": false,
        "properties": props,
        "description": "How the wheel's motors and encoders see its motions; absent: they see phi_dot (rad/s) and beta (rad) as they are."
    })
}

/// `drive` or `steer`: their keys, their units (the default first, the count unit last).
fn motor(keys: &[&str], units: &[&str], description: &str) -> Value {
    let counts = *units.last().expect("a unit table is not empty");
    let mut props = Map::new();
    for key in keys {
        let v = match *key {
            "inverted" => {
                json!({"type": "boolean", "default": false, "description": "The motor turns against the wheel's motion (mounted mirrored)."})
            }
            "zero" => {
                json!({"$ref": "#/definitions/angle", "default": 0, "description": "The wheel angle beta at which the encoder reads 0 (in the file's `angles` unit)."})
            }
            "ratio" => {
                json!({"$ref": "#/definitions/factor", "default": 1, "description": "Motor revolutions per wheel revolution."})
            }
            "unit" => {
                json!({"enum": units, "default": units[0], "description": format!("What the motor is read and commanded in (`{counts}` needs `counts_per_rev`).")})
            }
            "counts_per_rev" => {
                json!({"$ref": "#/definitions/factor", "description": format!("Encoder counts per motor revolution; with `unit: {counts}` only.")})
            }
            _ => json!({}),
        };
        props.insert(key.to_string(), v);
    }
    json!({
        "type": "object",
        "additionalProperties": false,
        "properties": props,
        "description": description,
        "if": {"required": ["unit"], "properties": {"unit": {"const": counts}}},
        "then": {"required": ["counts_per_rev"]},
        "else": {"properties": {"counts_per_rev": false}}
    })
}

fn capitalized(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every key of the parser's tables has its own fragment, not the accept-all `{}`.
    #[test]
    fn every_key_of_the_tables_has_a_fragment() {
        let missing: Vec<&str> = TOP_KEYS
            .iter()
            .filter(|k| top_key(k).is_none())
            .chain(WHEEL_KEYS.iter().filter(|k| wheel_key(k).is_none()))
            .chain(SKID_STEER_KEYS.iter().filter(|k| skid_steer_key(k).is_none()))
            .copied()
            .collect();
        assert_eq!(missing, Vec::<&str>::new());
        let s = schema();
        let d = &s["definitions"];
        for (block, keys) in
            [("actuator", ACTUATOR_KEYS), ("drive", DRIVE_KEYS), ("steer", STEER_KEYS)]
        {
            for k in keys {
                assert_ne!(d[block]["properties"][k], json!({}), "{block}.{k}");
            }
        }
    }

    #[test]
    fn limits_read_their_meaning_and_unit() {
        let s = schema();
        assert_eq!(
            s["properties"]["limits"]["properties"]["timeout"]["description"],
            "A reference or posture estimate older than this brakes the robot to a stop (s); omit for no limit."
        );
        assert_eq!(capitalized(""), "");
    }
}
