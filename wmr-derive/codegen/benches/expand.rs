//! Expansion time of `#[derive(WmrController)]` per catalogue robot: parse, validate,
//! classify and emit (what the compiler runs for each derive).
//! Run: `cargo bench -p wmr-codegen`.

use divan::{Bencher, black_box};
use std::path::{Path, PathBuf};

fn main() {
    divan::main();
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

const ROBOTS: &[&str] = &[
    "bicycle",
    "car",
    "centre_steered",
    "differential_drive",
    "differential_drive_ahead",
    "forklift",
    "mecanum",
    "omni3",
    "powered_castor",
    "steered_castors",
    "swerve",
];

#[divan::bench(args = ROBOTS)]
fn expand(b: Bencher, robot: &str) {
    let input: proc_macro2::TokenStream =
        format!("#[wmr(path = \"robots/{robot}.yaml\")] pub struct Robot;")
            .parse()
            .expect("tokens");
    let dir = root();
    b.bench_local(|| black_box(wmr_codegen::derive(black_box(input.clone()), &dir)).is_empty());
}
