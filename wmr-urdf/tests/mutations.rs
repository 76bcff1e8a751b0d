//! No input panics: thousands of seeded byte and line mutations of the fixtures (broken
//! XML, non-numbers, huge and non-finite numbers, lost or swapped lines) each import or
//! fail with an error naming the file, and whatever imports is a description wmr reads
//! back, which exports or is refused with a message.

mod common;

use proptest::prelude::*;
use wmr_urdf::{ImportOptions, import, nav2, ros2_control};

const FIXTURES: &[&str] =
    &["deep_chain", "castor", "tricycle", "car", "skid", "mecanum", "mesh_wheel", "malformed"];
const NUMBERS: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "1e309",
    "-1e308",
    "0",
    "-0",
    "1e-320",
    "1e7",
    "3.0e5",
    "abc",
    "",
    "1 2",
    "0x10",
    "1.5707963267948966",
    "-3.141592653589793",
];
const JUNK: &[&str] = &[
    "<",
    ">",
    "/>",
    "</joint>",
    "<joint name=\"j\" type=\"continuous\">",
    "\"",
    "&",
    "&amp;",
    "<!--",
    "-->",
    "<![CDATA[",
    "\u{0}",
    "é",
    "<link name=\"base_link\"/>",
    "<robot>",
    "\n",
    "<!DOCTYPE r [<!ENTITY a \"aaaaaaaa\">]>",
    "&a;",
];

#[derive(Clone, Debug)]
enum Edit {
    DeleteLine(usize),
    DuplicateLine(usize),
    SwapLines(usize, usize),
    Number(usize, usize),
    Junk(usize, usize),
    DeleteByte(usize),
    Truncate(usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        any::<usize>().prop_map(Edit::DeleteLine),
        any::<usize>().prop_map(Edit::DuplicateLine),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::SwapLines(a, b)),
        (any::<usize>(), 0..NUMBERS.len()).prop_map(|(a, b)| Edit::Number(a, b)),
        (any::<usize>(), 0..JUNK.len()).prop_map(|(a, b)| Edit::Junk(a, b)),
        any::<usize>().prop_map(Edit::DeleteByte),
        any::<usize>().prop_map(Edit::Truncate),
    ]
}

fn boundary(s: &str, at: usize) -> usize {
    let mut at = at % (s.len() + 1);
    while !s.is_char_boundary(at) {
        at -= 1;
    }
    at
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
            // Replace the i-th number inside an attribute value.
            let mut out = String::new();
            let mut count = 0;
            let mut replaced = false;
            for tok in text.split_inclusive([' ', '"']) {
                let core = tok.trim_end_matches([' ', '"']);
                if !replaced && core.parse::<f64>().is_ok() {
                    if count == i % 60 {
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
        Edit::Junk(i, k) => {
            let mut s = text.to_string();
            s.insert_str(boundary(text, i), JUNK[k]);
            return s;
        }
        Edit::DeleteByte(i) => {
            let mut s = text.to_string();
            let at = boundary(text, i);
            if at < s.len() {
                s.remove(at);
            }
            return s;
        }
        Edit::Truncate(i) => return text[..boundary(text, i)].to_string(),
        _ => {}
    }
    lines.join("\n") + "\n"
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_urdfs_never_panic(file in 0usize..FIXTURES.len(), edits in prop::collection::vec(edit(), 1..4), gammas in any::<bool>(), skid in any::<bool>()) {
        let name = FIXTURES[file];
        let mut text = common::fixture(name);
        for e in &edits {
            text = apply(&text, e);
        }
        let options = ImportOptions {
            gammas: if gammas {
                ["fl_wheel", "fr_wheel", "rl_wheel", "rr_wheel"].iter().zip([0.785, -0.785, -0.785, 0.785]).map(|(n, g)| (n.to_string(), g)).collect()
            } else {
                Vec::new()
            },
            skid_steer: skid,
            ..ImportOptions::default()
        };
        let lines = text.lines().count() + 1;
        match import("m.urdf", &text, &options) {
            Ok(out) => {
                let tree: serde_yaml::Value = serde_yaml::from_str(&out.yaml).expect("the output is YAML");
                prop_assert!(tree["wheels"].as_sequence().is_some_and(|w| !w.is_empty()));
                // The import validated it: wmr reads it back, and it exports or is
                // refused with a message naming the description.
                let model = wmr_model::Model::parse("m.yaml", &out.yaml);
                prop_assert!(model.is_ok(), "{:?}\n{}", model.err(), out.yaml);
                if let Ok(model) = model {
                    for r in [nav2(&model), ros2_control(&model)] {
                        match r {
                            Ok(text) => prop_assert!(serde_yaml::from_str::<serde_yaml::Value>(&text).is_ok(), "{text}"),
                            Err(e) => prop_assert!(e.to_string().starts_with("m.yaml: ") && !e.message.is_empty()),
                        }
                    }
                }
            }
            Err(e) => {
                let s = e.to_string();
                prop_assert!(s.starts_with("m.urdf:"), "{s}");
                prop_assert!(!e.message.is_empty());
                prop_assert!(e.line <= lines, "line {} of {lines}: {s}", e.line);
            }
        }
    }
}
