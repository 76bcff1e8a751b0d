//! The forklift's C header (`wmr generate --lang c`) as an insta snapshot: a change to
//! the printed C shows up as a diff to review, beside the Rust expansions'. CI never
//! accepts new snapshots. That the header compiles and agrees with the Rust model is
//! `wmr-cli/tests/generate.rs`.

use std::path::Path;
use wmr_codegen::FloatType;
use wmr_codegen::c::{Options, header};

fn forklift() -> wmr_model::Model {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/forklift.yaml");
    wmr_model::Model::load(path).expect("the catalogue's forklift")
}

#[test]
fn forklift_header() {
    let options = Options {
        float: FloatType::F64,
        prefix: "forklift".into(),
        source: "robots/forklift.yaml".into(),
    };
    insta::assert_snapshot!("forklift", header(&forklift(), &options).unwrap());
}

#[test]
fn float_header_prints_float_literals_and_functions() {
    let model = forklift();
    let options =
        Options { float: FloatType::F32, prefix: "fk".into(), source: "forklift.yaml".into() };
    let h = header(&model, &options).unwrap();
    // Eq. (12)'s coefficient, 1 / 1.45 as f32, and the f32 tolerances of wmr's Float.
    assert!(h.contains("const float w = -0.6896552f * u;"), "{h}");
    assert!(h.contains("#define FK_TOLERANCE 7.6293945e-6f"), "{h}");
    assert!(h.contains("#define FK_STANDSTILL 3.0517578e-5f"), "{h}");
    assert!(h.contains("#define FK_ANGLE_TOLERANCE 1.1920929e-5f"), "{h}");
    assert!(h.contains("sinf(posture->theta)") && h.contains("atanf(a / b)"), "{h}");
    // No double arithmetic sneaks into the code (comments aside): every math call is
    // the float one.
    let code = without_comments(&h);
    assert!(code.contains("atan2f(a, b)") && code.contains("sqrtf(a * a + b * b)"));
    for f in ["sin(", "cos(", "atan(", "atan2(", "sqrt(", "fabs("] {
        assert!(!code.contains(&format!(" {f}")) && !code.contains(&format!("({f}")), "{f}");
    }
}

#[test]
fn prefixes_must_be_c_identifiers() {
    let model = forklift();
    for (prefix, msg) in [
        ("2fast", "prefix `2fast` is not a C identifier"),
        ("fork-lift", "prefix `fork-lift` is not a C identifier"),
        (
            "_fork",
            "prefix `_fork` starts with `_`: C reserves such names at file scope; use e.g. `fork`",
        ),
    ] {
        let options =
            Options { float: FloatType::F64, prefix: prefix.into(), source: String::new() };
        let e = header(&model, &options).unwrap_err();
        assert!(e.starts_with(msg), "{e}");
    }
}

/// C text without its `/* ... */` comments.
fn without_comments(c: &str) -> String {
    let mut out = String::new();
    let mut rest = c;
    while let Some(start) = rest.find("/*") {
        out.push_str(&rest[..start]);
        rest = rest[start..].find("*/").map_or("", |end| &rest[start + end + 2..]);
    }
    out.push_str(rest);
    out
}
