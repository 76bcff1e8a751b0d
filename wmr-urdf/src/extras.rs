//! What a [`wmr_model::Model`] does not carry (yet) but the exports need, read from the
//! description's own text: the version 1.1 keys `skid_steer.icr_factor` and
//! `actuator` (the model on this branch predates them), and the URDF joint names that
//! [`crate::import`] writes in each wheel's comment (`# urdf: drive "J", steer "S"`).

use serde_yaml::Value;
use wmr_model::Description;

/// A wheel's URDF joints, as the import's comment names them.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Joints {
    pub drive: Option<String>,
    pub drive_mimics: Option<String>,
    pub steer: Option<String>,
    pub steer_mimics: Option<String>,
}

/// One wheel's extras.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct WheelExtras {
    /// `actuator.drive.inverted`.
    pub drive_inverted: bool,
    /// `actuator.steer.inverted`.
    pub steer_inverted: bool,
    /// `actuator.steer.zero`, radians, where given.
    pub steer_zero: Option<f64>,
    /// From the import's comment; `None` for a wheel with no such comment.
    pub joints: Option<Joints>,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Extras {
    /// `skid_steer.icr_factor` (default 1) where `skid_steer` is present.
    pub skid_steer: Option<f64>,
    /// In the description's wheel order.
    pub wheels: Vec<WheelExtras>,
}

impl Extras {
    pub fn read(d: &Description) -> Extras {
        let root: Value = serde_yaml::from_str(&d.text).unwrap_or(Value::Null);
        let degrees = root.get("angles").and_then(Value::as_str) == Some("degrees");
        let angle = |v: &Value| v.as_f64().map(|x| if degrees { x.to_radians() } else { x });
        let skid_steer = root
            .get("skid_steer")
            .map(|s| s.get("icr_factor").and_then(Value::as_f64).unwrap_or(1.0));
        let list = root.get("wheels").and_then(Value::as_sequence);
        let wheels = d
            .wheels
            .iter()
            .enumerate()
            .map(|(i, w)| {
                let entry = list.and_then(|l| l.get(i));
                let actuator = entry.and_then(|e| e.get("actuator"));
                let flag = |part: &str| {
                    actuator
                        .and_then(|a| a.get(part))
                        .and_then(|p| p.get("inverted"))
                        .and_then(Value::as_bool)
                        .unwrap_or(false)
                };
                let line = d.text.lines().nth(w.at.0.saturating_sub(1)).unwrap_or("");
                WheelExtras {
                    drive_inverted: flag("drive"),
                    steer_inverted: flag("steer"),
                    steer_zero: actuator
                        .and_then(|a| a.get("steer"))
                        .and_then(|s| s.get("zero"))
                        .and_then(angle),
                    joints: line.find("# urdf:").map(|k| parse_comment(&line[k + 7..])),
                }
            })
            .collect();
        Extras { skid_steer, wheels }
    }
}

/// Reads `drive "J" (...) mimics "L", steer "S" (...)`.
pub(crate) fn parse_comment(s: &str) -> Joints {
    let mut out = Joints::default();
    let mut rest = s;
    let mut role: Option<&str> = None;
    let mut mimic = false;
    while !rest.is_empty() {
        let t = rest.trim_start();
        if t.is_empty() {
            break;
        }
        if let Some(after) = t.strip_prefix('"') {
            let (name, tail) = quoted(after);
            match (role, mimic) {
                (Some("drive"), false) => out.drive = Some(name),
                (Some("drive"), true) => out.drive_mimics = Some(name),
                (Some("steer"), false) => out.steer = Some(name),
                (Some("steer"), true) => out.steer_mimics = Some(name),
                _ => {}
            }
            mimic = false;
            rest = tail;
            continue;
        }
        let end = t.find([' ', '"', ',', '(']).unwrap_or(t.len()).max(1);
        let word = &t[..end];
        match word {
            "drive" | "steer" => {
                role = Some(if word == "drive" { "drive" } else { "steer" });
                mimic = false;
            }
            "mimics" => mimic = true,
            "(" => {
                // Skip a parenthesised remark.
                let close = t.find(')').map_or(t.len(), |c| c + 1);
                rest = &t[close..];
                continue;
            }
            _ => {}
        }
        rest = &t[end..];
    }
    out
}

/// A name up to its closing unescaped quote, and what follows.
fn quoted(s: &str) -> (String, &str) {
    let mut name = String::new();
    let mut chars = s.char_indices();
    while let Some((i, c)) = chars.next() {
        match c {
            '\\' => {
                if let Some((_, n)) = chars.next() {
                    name.push(n);
                }
            }
            '"' => return (name, &s[i + 1..]),
            c => name.push(c),
        }
    }
    (name, "")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_give_the_joints_back() {
        let j = parse_comment(
            r#" drive "front_left_wheel_joint" (continuous, line 142), steer "left \"s\" joint" (revolute, line 3) mimics "v\\f""#,
        );
        assert_eq!(j.drive.as_deref(), Some("front_left_wheel_joint"));
        assert_eq!(j.steer.as_deref(), Some("left \"s\" joint"));
        assert_eq!(j.steer_mimics.as_deref(), Some("v\\f"));
        assert_eq!(j.drive_mimics, None);
        let k = parse_comment(r#" steer "s" (revolute, line 185) mimics "v", no spin joint"#);
        assert_eq!(
            (k.drive, k.steer.as_deref(), k.steer_mimics.as_deref()),
            (None, Some("s"), Some("v"))
        );
    }
}
