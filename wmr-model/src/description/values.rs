//! Readers of single values (identifiers, numbers, lengths, angles, booleans, nested
//! mappings), each reporting its own problem, and the wording messages share.

use super::keys::RUST_KEYWORDS;
use super::{Checker, MAX_LENGTH, MIN_RADIUS};
use crate::locate::{Seg, Target};
use serde_yaml::{Mapping, Value};

impl Checker<'_> {
    pub(super) fn identifier(
        &mut self,
        v: &Value,
        path: Vec<Seg>,
        subject: Option<&str>,
        what: &str,
    ) -> Option<String> {
        let Some(s) = v.as_str() else {
            let found = describe(v);
            self.report(
                path,
                Target::Value,
                subject,
                format!("{what} must be an identifier like `left_wheel`, found {found}"),
            );
            return None;
        };
        let mut chars = s.chars();
        let well_formed = chars.next().is_some_and(|c| c.is_ascii_lowercase())
            && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
        if !well_formed {
            self.report(
                path,
                Target::Value,
                subject,
                format!(
                    "{what} `{s}` is malformed: use a lowercase letter followed by lowercase letters, digits or `_`, e.g. `{}`",
                    suggest_identifier(s)
                ),
            );
            return None;
        }
        if RUST_KEYWORDS.contains(&s) {
            self.report(
                path,
                Target::Value,
                subject,
                format!("{what} `{s}` is a Rust keyword and cannot name a field of generated code: use e.g. `{s}_wheel`"),
            );
            return None;
        }
        Some(s.to_string())
    }

    /// A finite number at `path`, or a reported problem.
    pub(super) fn number(
        &mut self,
        v: &Value,
        path: Vec<Seg>,
        subject: Option<&str>,
        key: &str,
    ) -> Option<f64> {
        match v {
            Value::Number(n) => match n.as_f64() {
                Some(x) if x.is_finite() => Some(x),
                _ => {
                    self.report(
                        path,
                        Target::Value,
                        subject,
                        format!("`{key}` must be a finite number, found {n}"),
                    );
                    None
                }
            },
            other => {
                let found = describe(other);
                self.report(
                    path,
                    Target::Value,
                    subject,
                    format!("`{key}` must be a number, found {found}"),
                );
                None
            }
        }
    }

    pub(super) fn length(
        &mut self,
        v: &Value,
        path: Vec<Seg>,
        subject: Option<&str>,
        key: &str,
    ) -> Option<f64> {
        let x = self.number(v, path.clone(), subject, key)?;
        if x.abs() > MAX_LENGTH {
            self.report(
                path,
                Target::Value,
                subject,
                format!("`{key}` = {x:e} m is out of range: lengths are metres, at most {MAX_LENGTH:e} in magnitude"),
            );
            return None;
        }
        Some(x)
    }

    /// An angle in the file's unit (`angles:`), in radians.
    pub(super) fn angle(
        &mut self,
        v: &Value,
        path: Vec<Seg>,
        subject: Option<&str>,
        key: &str,
    ) -> Option<f64> {
        let x = self.number(v, path, subject, key)?;
        Some(if self.degrees { x.to_radians() } else { x })
    }

    pub(super) fn boolean(
        &mut self,
        v: &Value,
        path: Vec<Seg>,
        subject: Option<&str>,
        key: &str,
    ) -> Option<bool> {
        match v {
            Value::Bool(b) => Some(*b),
            other => {
                let found = describe(other);
                self.report(
                    path,
                    Target::Value,
                    subject,
                    format!("`{key}` must be `true` or `false`, found {found}"),
                );
                None
            }
        }
    }

    /// A radius: a length of at least [`MIN_RADIUS`].
    pub(super) fn positive(
        &mut self,
        v: &Value,
        path: Vec<Seg>,
        subject: Option<&str>,
        key: &str,
        what: &str,
    ) -> Option<f64> {
        let r = self.length(v, path.clone(), subject, key)?;
        if r <= 0.0 {
            self.report(
                path,
                Target::Value,
                subject,
                format!("{what} must be positive, found {r}; give it in metres, e.g. `{key}: 0.1`"),
            );
            return None;
        }
        if r < MIN_RADIUS {
            self.report(
                path,
                Target::Value,
                subject,
                format!(
                    "{what} = {r:e} m is too small: at least {MIN_RADIUS:e} m (radii are metres)"
                ),
            );
            return None;
        }
        Some(r)
    }

    /// A nested block of optional keys (`actuator`, `drive`, `steer`, `skid_steer`): a
    /// mapping, possibly empty, whose keys are all in `allowed`.
    pub(super) fn block<'v>(
        &mut self,
        v: &'v Value,
        path: &[Seg],
        subject: Option<&str>,
        key: &str,
        allowed: &[&str],
    ) -> Option<&'v Mapping> {
        let Some(map) = v.as_mapping() else {
            let found = describe(v);
            self.report(
                path.to_vec(),
                Target::Value,
                subject,
                format!(
                    "`{key}` must be a mapping of {} (`{{}}` for the defaults), found {found}",
                    list(allowed)
                ),
            );
            return None;
        };
        self.unknown_keys(map, path, allowed, subject);
        Some(map)
    }
}

/// `path` followed by `key`.
pub(super) fn join(path: &[Seg], key: &'static str) -> Vec<Seg> {
    let mut p = path.to_vec();
    p.push(Seg::Key(key));
    p
}

/// A short description of a YAML value for "found ..." messages.
pub(super) fn describe(v: &Value) -> String {
    match v {
        Value::Null => "nothing (null)".to_string(),
        Value::Bool(b) => format!("`{b}`"),
        Value::Number(n) => format!("the number {n}"),
        Value::String(s) => format!("the text `{s}`"),
        Value::Sequence(_) => "a list".to_string(),
        Value::Mapping(_) => "a mapping".to_string(),
        Value::Tagged(t) => format!("a value tagged `{}`", t.tag),
    }
}

/// "`a`, `b`, `c`".
pub(super) fn list(keys: &[&str]) -> String {
    keys.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ")
}

/// "`a`, `b` or `c`".
pub(super) fn alternatives(keys: &[&str]) -> String {
    match keys.split_last() {
        None => String::new(),
        Some((last, [])) => format!("`{last}`"),
        Some((last, rest)) => format!("{} or `{last}`", list(rest)),
    }
}

/// The allowed key nearest to a misspelt one, if it is near enough to be a typo.
pub(super) fn closest<'k>(key: &str, allowed: &[&'k str]) -> Option<&'k str> {
    allowed
        .iter()
        .map(|a| (edit_distance(key, a), *a))
        .filter(|(d, a)| *d <= 2.max(a.len() / 4) && *d < a.len())
        .min_by_key(|(d, _)| *d)
        .map(|(_, a)| a)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = if ca == *cb { prev } else { 1 + prev.min(row[j]).min(cur) };
            prev = cur;
        }
    }
    row[b.len()]
}

fn suggest_identifier(s: &str) -> String {
    let mut out: String = s
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '_' })
        .collect();
    if !out.starts_with(|c: char| c.is_ascii_lowercase()) {
        out.insert(0, 'w');
    }
    out
}
