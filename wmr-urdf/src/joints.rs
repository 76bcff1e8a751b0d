//! The URDF joints each wheel came from, as the import names them in the wheel's comment
//! (`- name: W  # urdf: drive "J" (continuous, line N), steer "S" (revolute, line M)`).
//!
//! This is the only thing the exports read from the description's text: a wmr
//! description has no key for URDF joint names (docs/description.md describes the
//! robot, not the URDF it came from), so the comment is the only place they are kept.
//! Everything else (`actuator`, `skid_steer`, the geometry) comes from the typed model.

use wmr_model::Description;

/// A wheel's URDF joints, as the import's comment names them.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Joints {
    pub drive: Option<String>,
    pub drive_mimics: Option<String>,
    pub steer: Option<String>,
    pub steer_mimics: Option<String>,
}

/// Per wheel, in the description's order: the joints of its `# urdf:` comment, on the
/// line where its entry starts; `None` for a wheel written without one.
pub(crate) fn read(d: &Description) -> Vec<Option<Joints>> {
    d.wheels
        .iter()
        .map(|w| {
            let line = d.text.lines().nth(w.at.0.saturating_sub(1)).unwrap_or("");
            line.find("# urdf:").map(|k| parse_comment(&line[k + 7..]))
        })
        .collect()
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
