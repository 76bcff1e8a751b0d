//! Every rejection class of the model, and every attribute mistake, as a compile error
//! with its exact text (`tests/ui/*.stderr`).

use std::path::{Path, PathBuf};

/// trybuild compiles the cases in its own project, whose CARGO_MANIFEST_DIR is under the
/// target directory; the cases' descriptions are put where their relative paths lead.
fn trybuild_project() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("target"));
    target.join("tests").join("trybuild").join("wmr")
}

#[test]
fn ui() {
    let dest = trybuild_project().join("robots");
    std::fs::create_dir_all(&dest).unwrap();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/ui/robots");
    for e in std::fs::read_dir(src).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, dest.join(p.file_name().unwrap())).unwrap();
    }
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
