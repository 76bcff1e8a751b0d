//! The expansion of every catalogue robot, formatted, as insta snapshots: a change to
//! the generated code shows up as a diff to review. CI never accepts new snapshots.

use std::path::Path;

fn expand(file: &str) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let path = format!("robots/{file}");
    let input: proc_macro2::TokenStream =
        format!("#[wmr(path = \"{path}\")] pub struct Robot;").parse().unwrap();
    let tokens = wmr_codegen::derive(input, &root);
    let file: syn::File = syn::parse2(tokens).expect("the expansion is valid Rust");
    prettyplease::unparse(&file)
}

#[test]
fn expansions() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots");
    let mut files: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".yaml"))
        .collect();
    files.sort();
    assert!(files.len() >= 10);
    for f in files {
        let name = f.trim_end_matches(".yaml").to_string();
        insta::assert_snapshot!(name, expand(&f));
    }
}
