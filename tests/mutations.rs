//! No input panics: thousands of mutated catalogue descriptions (deleted keys, swapped
//! kinds, NaN and huge numbers, broken YAML) each give a model or clean diagnostics, and
//! the models that survive solve without panicking.

mod common;

use proptest::prelude::*;
use wmr::model::Model;
use wmr::{Posture, Velocity};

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
            let mut count = 0;
            let mut out = String::new();
            let mut replaced = false;
            for tok in text.split_inclusive(|c: char| {
                c == ' ' || c == ',' || c == '}' || c == ']' || c == '\n'
            }) {
                let core = tok.trim_end_matches([' ', ',', '}', ']', '\n']);
                if !replaced && core.parse::<f64>().is_ok() {
                    if count == i % 40 {
                        out.push_str(NUMBERS[k]);
                        out.push_str(&tok[core.len()..]);
                        replaced = true;
                        continue;
                    }
                    count += 1;
                }
                out.push_str(tok);
            }
            return out;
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

proptest! {
    #![proptest_config(ProptestConfig { cases: 4000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_descriptions_never_panic(file in 0usize..64, edits in prop::collection::vec(edit(), 1..4), v in prop::array::uniform3(-5.0..5.0f64)) {
        let files = common::catalogue();
        let (path, _) = &files[file % files.len()];
        let mut text = std::fs::read_to_string(path).unwrap();
        for e in &edits {
            text = apply(&text, e);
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
