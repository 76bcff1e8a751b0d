//! Writing YAML by hand: numbers that read back to the value meant, quoted strings,
//! identifiers.

use std::f64::consts::FRAC_PI_4;

/// Below this, a computed length or angle is a rounding residue (cos(pi/2) and the
/// like) and prints as 0.
pub(crate) const RESIDUE: f64 = 1e-12;

/// A length in metres: rounded to 1e-12 m (far below any mechanical meaning) and
/// printed in the fewest digits that read back to the rounded value, so that
/// `0.14399999999999996` from a chain of transforms prints as `0.144`.
pub(crate) fn length(x: f64) -> String {
    if x.abs() < RESIDUE {
        return "0".to_string();
    }
    let rounded = (x * 1e12).round() / 1e12;
    let s = format!("{rounded:?}");
    s.strip_suffix(".0").map_or(s.clone(), str::to_string)
}

/// An angle in radians: a multiple of pi/4 within 1e-12 prints as that multiple's exact
/// f64 (`1.5707963267948966`), anything else with every digit (`{:?}`).
pub(crate) fn angle(x: f64) -> String {
    if x.abs() < RESIDUE {
        return "0".to_string();
    }
    let k = (x / FRAC_PI_4).round();
    let snapped = if (x - k * FRAC_PI_4).abs() < RESIDUE { snap(k) } else { x };
    let s = format!("{snapped:?}");
    s.strip_suffix(".0").map_or(s.clone(), str::to_string)
}

/// k pi / 4 computed so that pi/2, pi, 3pi/4 ... come out as the constants do.
fn snap(k: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, PI};
    match k as i64 {
        1 => FRAC_PI_4,
        -1 => -FRAC_PI_4,
        2 => FRAC_PI_2,
        -2 => -FRAC_PI_2,
        4 => PI,
        -4 => -PI,
        _ => k * FRAC_PI_4,
    }
}

/// Any plain number (a factor, a speed): `{:?}` without a trailing `.0`.
pub(crate) fn number(x: f64) -> String {
    let s = format!("{x:?}");
    s.strip_suffix(".0").map_or(s.clone(), str::to_string)
}

/// A ROS parameter of type double: [`number`] with its `.0` kept (`8.0`, not `8`,
/// which YAML reads as an integer, a type a double parameter refuses), and -0 as 0.0.
pub(crate) fn float(x: f64) -> String {
    let s = number(if x == 0.0 { 0.0 } else { x });
    if s.contains(['.', 'e', 'n', 'N']) { s } else { format!("{s}.0") }
}

/// A length as a ROS double parameter: [`length`] (transform residues rounded away),
/// with its `.0` kept.
pub(crate) fn float_length(x: f64) -> String {
    let s = length(x);
    if s.contains(['.', 'e']) { s } else { format!("{s}.0") }
}

/// A YAML double-quoted string.
pub(crate) fn quoted(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20
                || c == '\u{7f}'
                || c == '\u{85}'
                || c == '\u{2028}'
                || c == '\u{2029}'
                || c == '\u{feff}' =>
            {
                out.push_str(&format!("\\u{:04x}", c as u32))
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Text safe inside a one-line YAML comment.
pub(crate) fn comment(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_control() || c == '\u{2028}' || c == '\u{2029}' { ' ' } else { c })
        .collect()
}

/// Rust keywords cannot be wmr names: wheel names become fields of generated code.
const RUST_KEYWORDS: &[&str] = &[
    "abstract", "as", "async", "await", "become", "box", "break", "const", "continue", "crate",
    "do", "dyn", "else", "enum", "extern", "false", "final", "fn", "for", "gen", "if", "impl",
    "in", "let", "loop", "macro", "match", "mod", "move", "mut", "override", "priv", "pub", "ref",
    "return", "self", "static", "struct", "super", "trait", "true", "try", "type", "typeof",
    "unsafe", "unsized", "use", "virtual", "where", "while", "yield",
];

/// `s` made a wmr identifier `[a-z][a-z0-9_]*`, not a Rust keyword: ASCII letters
/// lowercased, anything else `_`; `prefix_` before a leading digit or underscore;
/// `_<prefix>` after a keyword; `prefix` for nothing usable.
pub(crate) fn identifier(s: &str, prefix: &str) -> String {
    let mut out: String = s
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '_' })
        .collect();
    if out.trim_matches('_').is_empty() {
        return prefix.to_string();
    }
    out.truncate(out.trim_end_matches('_').len());
    if !out.starts_with(|c: char| c.is_ascii_lowercase()) {
        out = format!("{prefix}_{}", out.trim_start_matches('_'));
    }
    if RUST_KEYWORDS.contains(&out.as_str()) {
        out = format!("{out}_{prefix}");
    }
    out
}

/// `name`, or `name_2`, `name_3`... the first not in `taken`.
pub(crate) fn unique(name: String, taken: &[String]) -> String {
    if !taken.contains(&name) {
        return name;
    }
    (2..).map(|k| format!("{name}_{k}")).find(|n| !taken.contains(n)).unwrap_or(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_lose_transform_residues_only() {
        assert_eq!(length(0.14399999999999996), "0.144");
        assert_eq!(length(-0.2854), "-0.2854");
        assert_eq!(length(6.123e-17), "0");
        assert_eq!(length(2.0), "2");
        assert_eq!(length(0.016), "0.016");
    }

    #[test]
    fn angles_snap_to_quarter_turns_and_keep_every_digit_otherwise() {
        assert_eq!(angle(std::f64::consts::FRAC_PI_2 + 3e-16), "1.5707963267948966");
        assert_eq!(angle(-std::f64::consts::PI), "-3.141592653589793");
        assert_eq!(angle(0.4), "0.4");
        let x = std::f64::consts::FRAC_PI_2 + 0.4;
        assert_eq!(angle(x).parse::<f64>(), Ok(x), "every digit: reads back exactly");
        assert_eq!(angle(1e-17), "0");
    }

    #[test]
    fn identifiers_are_wmr_names() {
        assert_eq!(identifier("Front-Left Wheel", "wheel"), "front_left_wheel");
        assert_eq!(identifier("2nd_axle", "wheel"), "wheel_2nd_axle");
        assert_eq!(identifier("_x", "wheel"), "wheel_x");
        assert_eq!(identifier("move", "wheel"), "move_wheel");
        assert_eq!(identifier("--", "robot"), "robot");
        assert_eq!(identifier("ünï", "wheel"), "wheel_n");
        assert_eq!(unique("a".into(), &["a".into(), "a_2".into()]), "a_3");
    }

    #[test]
    fn ros_doubles_keep_their_point() {
        assert_eq!(float(8.0), "8.0");
        assert_eq!(float(-0.0), "0.0");
        assert_eq!(float(0.8), "0.8");
        assert_eq!(float(2.7054545454545456), "2.7054545454545456");
        assert_eq!(float(1e20), "1e20");
        assert_eq!(float_length(2.0), "2.0");
        assert_eq!(float_length(-0.0), "0.0");
        assert_eq!(float_length(0.14399999999999996), "0.144");
        for s in [float(8.0), float(1e20), float_length(2.0)] {
            let v: serde_yaml::Value = serde_yaml::from_str(&s).unwrap();
            assert!(v.as_f64().is_some() && v.as_i64().is_none(), "{s} reads as a float");
        }
    }

    #[test]
    fn quoted_strings_escape_what_yaml_needs() {
        assert_eq!(quoted("a \"b\" \\ c\n"), "\"a \\\"b\\\" \\\\ c\\n\"");
        let parsed: String = serde_yaml::from_str(&quoted("x\u{1}y: #z")).unwrap();
        assert_eq!(parsed, "x\u{1}y: #z");
    }
}
