//! `wmr new --template KIND NAME`: every template is accepted by `wmr inspect` as it is,
//! as the type its layout has, and commented; usage errors and refusals exit with 2
//! and an exact message.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn wmr_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wmr")).args(args).current_dir(dir).output().expect("wmr runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8(bytes.to_vec()).expect("UTF-8 output")
}

/// A fresh directory of this test's own.
fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wmr-new-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Every template: its value, the type it must classify as, and the axle line of
/// `wmr inspect`.
const TEMPLATES: [(&str, u8, &str); 7] = [
    (
        "differential",
        2,
        "axle: origin of R on the fixed wheels' axle (omega must be given: eq. 11)",
    ),
    ("car", 4, "axle: origin of R on the fixed wheels' axle (omega must be given: eq. 11)"),
    ("forklift", 4, "axle: origin of R off the fixed wheels' axle (omega completed by eq. 12)"),
    ("mecanum", 1, "axle: no fixed wheel"),
    ("omni", 1, "axle: no fixed wheel"),
    ("swerve", 5, "axle: no fixed wheel"),
    ("skid-steer", 2, "axle: origin of R on the fixed wheels' axle (omega must be given: eq. 11)"),
];

#[test]
fn every_template_passes_inspect_as_its_type() {
    let dir = scratch("inspect");
    for (kind, robot_type, axle) in TEMPLATES {
        let name = format!("my_{}", kind.replace('-', "_"));
        let out = wmr_in(&dir, &["new", "--template", kind, &name]);
        assert_eq!(out.status.code(), Some(0), "{kind}: {}", text(&out.stderr));
        let file = format!("{name}.yaml");
        assert_eq!(
            text(&out.stdout),
            format!(
                "wrote {file}: a type {robot_type} robot; edit it, then check it with `wmr inspect {file}`\n"
            )
        );
        assert_eq!(text(&out.stderr), "");
        let inspect = wmr_in(&dir, &["inspect", &file]);
        assert_eq!(inspect.status.code(), Some(0), "{kind}: {}", text(&inspect.stderr));
        let report = text(&inspect.stdout);
        let lines: Vec<&str> = report.lines().collect();
        assert_eq!(lines[0], format!("{name} ({file})"), "{kind}");
        assert!(lines[2].starts_with(&format!("type {robot_type}: ")), "{kind}: {}", lines[2]);
        assert_eq!(lines[3], axle, "{kind}");
    }
}

/// Commented for a user to edit: a header saying what the layout is and how to check
/// it, where the format and the conventions are, and a comment on the lines that matter.
#[test]
fn every_template_is_commented() {
    let dir = scratch("comments");
    for (kind, _, _) in TEMPLATES {
        let out = wmr_in(&dir, &["new", "--template", kind, "robot", "--out", "-"]);
        assert_eq!(out.status.code(), Some(0), "{kind}");
        let yaml = text(&out.stdout);
        assert!(yaml.starts_with("# "), "{kind}");
        for needle in ["`wmr inspect THIS_FILE`", "docs/description.md", "docs/conventions.md"] {
            assert!(yaml.contains(needle), "{kind}: no {needle}");
        }
        // The first wheel's kind, position, axle angle (or steering range) and radius
        // say what they are.
        let first_wheel: Vec<&str> = yaml
            .lines()
            .skip_while(|l| !l.starts_with("  - name:"))
            .skip(1)
            .take_while(|l| !l.starts_with("  - name:"))
            .collect();
        for key in ["kind:", "position:", "radius:"] {
            let line = first_wheel.iter().find(|l| l.trim_start().starts_with(key));
            assert!(line.is_some_and(|l| l.contains(" # ")), "{kind}: {key} {line:?}");
        }
        // The docs the header names are in the repository.
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        assert!(root.join("docs/description.md").is_file());
        assert!(root.join("docs/conventions.md").is_file());
    }
}

#[test]
fn the_list_of_templates_is_the_binarys() {
    let out = wmr_in(&scratch("list"), &["new", "--template", "tank", "x"]);
    assert_eq!(out.status.code(), Some(2));
    let values: Vec<&str> = TEMPLATES.iter().map(|t| t.0).collect();
    assert_eq!(
        text(&out.stderr),
        format!(
            "error: invalid value 'tank' for '--template <KIND>'\n  [possible values: {}]\n\nFor more information, try '--help'.\n",
            values.join(", ")
        )
    );
    assert_eq!(text(&out.stdout), "");
}

#[test]
fn usage_errors_exit_with_2() {
    let dir = scratch("usage");
    let out = wmr_in(&dir, &["new", "my_robot"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        text(&out.stderr),
        "error: the following required arguments were not provided:\n  --template <KIND>\n\nUsage: wmr new --template <KIND> <NAME>\n\nFor more information, try '--help'.\n"
    );
    let out = wmr_in(&dir, &["new", "--template", "car"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        text(&out.stderr),
        "error: the following required arguments were not provided:\n  <NAME>\n\nUsage: wmr new --template <KIND> <NAME>\n\nFor more information, try '--help'.\n"
    );
    // The alias of the value the issue spells with an underscore.
    let out = wmr_in(&dir, &["new", "--template", "skid_steer", "base", "--out", "-"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(text(&out.stdout).contains("\nskid_steer:\n"));
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "nothing written");
}

#[test]
fn an_existing_file_is_never_overwritten() {
    let dir = scratch("exists");
    std::fs::write(dir.join("mine.yaml"), "keep me\n").unwrap();
    let out = wmr_in(&dir, &["new", "--template", "omni", "mine"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        text(&out.stderr),
        "error: mine.yaml exists: wmr new never overwrites a file; choose another NAME or --out FILE\n"
    );
    assert_eq!(text(&out.stdout), "");
    assert_eq!(std::fs::read_to_string(dir.join("mine.yaml")).unwrap(), "keep me\n");
    // --out chooses another file.
    let out = wmr_in(&dir, &["new", "--template", "omni", "mine", "--out", "other.yaml"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let written = std::fs::read_to_string(dir.join("other.yaml")).unwrap();
    let printed = wmr_in(&dir, &["new", "--template", "omni", "mine", "--out", "-"]);
    assert_eq!(text(&printed.stdout), written);
    assert!(written.contains("\nname: mine\n"), "{written}");
}

#[test]
fn a_bad_name_is_the_parsers_error_and_writes_nothing() {
    let dir = scratch("name");
    let out = wmr_in(&dir, &["new", "--template", "car", "My Car"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        text(&out.stderr),
        "error: My Car.yaml:8:7: robot name `My Car` is malformed: use a lowercase letter followed by lowercase letters, digits or `_`, e.g. `my_car`\n  |\n8 | name: \"My Car\"\n  |       ^\n"
    );
    let out = wmr_in(&dir, &["new", "--template", "car", "loop"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).starts_with(
            "error: loop.yaml:8:7: robot name `loop` is a Rust keyword and cannot name a field of generated code: use e.g. `loop_wheel`\n"
        ),
        "{}",
        text(&out.stderr)
    );
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "nothing written");
}
