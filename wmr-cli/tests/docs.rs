//! The command-line examples of `docs/*.md` print what the pages show. A page's
//! ```` ```console ```` blocks run in order in a directory of its own, where each
//! ```` ```yaml ```` block whose first line names a file (`# NAME.yaml`) has been saved
//! under that name, and `robots/` is the catalogue; each `$ wmr ...` line must print
//! exactly the lines that follow it (standard output, then standard error) and exit with
//! 0, or with 2 when what it shows is an error.

#[path = "../../tests/support/markdown.rs"]
mod markdown;

use std::path::{Path, PathBuf};
use std::process::Command;

/// A fresh directory for one page, with the catalogue in `robots/`.
fn scratch(page: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wmr-docs-{}-{page}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("robots")).unwrap();
    for e in std::fs::read_dir(markdown::root().join("robots")).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, dir.join("robots").join(p.file_name().unwrap())).unwrap();
    }
    dir
}

/// The file a YAML block asks to be saved as, from its first line `# NAME.yaml`.
fn file_name(body: &str) -> Option<&str> {
    let first = body.lines().next()?.strip_prefix("# ")?;
    (first.ends_with(".yaml") && !first.contains(' ')).then_some(first)
}

/// Each command of a console block and the output it shows.
fn commands(body: &str) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    for line in body.lines() {
        if let Some(cmd) = line.strip_prefix("$ ") {
            out.push((cmd.to_string(), String::new()));
        } else {
            let (_, shown) = out.last_mut().expect("a console block starts with `$ `");
            shown.push_str(line);
            shown.push('\n');
        }
    }
    out
}

fn run(dir: &Path, cmd: &str) -> (Option<i32>, String) {
    assert!(
        !cmd.contains(['|', '>', '<', '"', '\'', '*']),
        "`{cmd}`: the examples run without a shell"
    );
    let mut words = cmd.split_whitespace();
    assert_eq!(words.next(), Some("wmr"), "`{cmd}`");
    let out = Command::new(env!("CARGO_BIN_EXE_wmr"))
        .args(words)
        .current_dir(dir)
        .output()
        .expect("wmr runs");
    let mut text = String::from_utf8(out.stdout).unwrap();
    text.push_str(&String::from_utf8(out.stderr).unwrap());
    (out.status.code(), text)
}

#[test]
fn every_console_example_prints_what_the_page_shows() {
    let mut wrong = Vec::new();
    let mut ran = 0;
    for (page, doc) in markdown::pages() {
        let dir = scratch(&page);
        for b in markdown::blocks(&doc) {
            if b.info == "yaml"
                && let Some(name) = file_name(&b.body)
            {
                std::fs::write(dir.join(name), &b.body).unwrap();
            }
            if b.info != "console" {
                continue;
            }
            for (cmd, shown) in commands(&b.body) {
                let (status, printed) = run(&dir, &cmd);
                let want = if shown.starts_with("error:") { Some(2) } else { Some(0) };
                if printed != shown || status != want {
                    wrong.push(format!(
                        "{page}:{}: `{cmd}` exited {status:?} (want {want:?}) and printed:\n{printed}",
                        b.line
                    ));
                }
                ran += 1;
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    assert!(ran >= 8, "{ran} commands");
}
