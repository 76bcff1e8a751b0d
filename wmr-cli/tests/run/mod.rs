//! Running the `wmr` binary from the command-line tests, from the repository's root (so
//! that `robots/...` paths resolve as in the README).

use std::process::{Command, Output};

/// `wmr ARGS...`, run from the repository's root; its exit status and output.
pub fn wmr(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wmr"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .output()
        .expect("wmr runs")
}

/// The JSON `wmr ARGS...` prints, where it must succeed.
#[allow(dead_code)]
pub fn json(args: &[&str]) -> serde_json::Value {
    let out = wmr(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}
