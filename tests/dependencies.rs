//! What an application that embeds a controller builds: `wmr` with its default features
//! pulls none of the command line's, the simulation's or the plotting's crates, and the
//! `no_std` runtime without features pulls no serde and no allocator-needing crate.
//! Read from `cargo tree` (offline: the test's own build has fetched everything).

use std::process::Command;

/// The names of the packages `cargo tree ARGS` lists for the workspace at the root
/// (normal and build dependencies: what a dependent compiles).
fn tree(args: &[&str]) -> Vec<String> {
    let root = env!("CARGO_MANIFEST_DIR");
    let out = Command::new(env!("CARGO"))
        .args(["tree", "--offline", "--prefix", "none", "-e", "normal,build", "--manifest-path"])
        .arg(format!("{root}/Cargo.toml"))
        .args(args)
        .output()
        .expect("cargo runs");
    assert!(out.status.success(), "cargo tree {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    let mut names: Vec<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_owned))
        .collect();
    names.sort();
    names.dedup();
    names
}

#[test]
fn an_embedding_application_builds_no_command_line_crate() {
    let default = tree(&["-p", "wmr"]);
    // It does build what it is for: the derive, the runtime and the run-time loader.
    for needed in ["wmr-derive", "wmr-runtime", "wmr-model", "nalgebra"] {
        assert!(default.iter().any(|n| n == needed), "{needed} missing from {default:?}");
    }
    for cli in ["clap", "plotters", "indicatif", "wmr-sim", "wmr-cli", "wmr-urdf", "roxmltree"] {
        assert!(!default.iter().any(|n| n == cli), "wmr's defaults build {cli}: {default:?}");
    }
}

#[test]
fn the_bare_runtime_builds_no_serde_and_no_parser() {
    let bare = tree(&["-p", "wmr-runtime", "--no-default-features"]);
    for std_only in ["serde", "serde_core", "yaml_serde", "wmr-model", "clap"] {
        assert!(
            !bare.iter().any(|n| n == std_only),
            "the bare runtime builds {std_only}: {bare:?}"
        );
    }
    assert!(bare.iter().any(|n| n == "libm"), "{bare:?}");
    // Nor does a derived controller without the run-time loader.
    let derived = tree(&["-p", "wmr", "--no-default-features"]);
    for runtime_free in ["clap", "plotters", "indicatif", "wmr-sim"] {
        assert!(!derived.iter().any(|n| n == runtime_free), "{derived:?}");
    }
}
