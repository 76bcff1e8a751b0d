//! `wmr generate`: a robot's controller printed from its kinematic plan, as a
//! header-only C99 file or as the derive's expansion in a plain Rust file.

use std::path::Path;
use wmr::model::Model;
use wmr_codegen::{FloatType, c};

/// The language of `wmr generate`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Lang {
    /// A header-only C99 controller, NAME.h (also valid C++).
    C,
    /// The derive's expansion as a plain Rust file, NAME.rs.
    Rust,
}

/// The scalar type of the generated controller.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Scalar {
    /// Double precision (f64).
    #[value(alias = "f64")]
    Double,
    /// Single precision (f32), for single-precision FPUs.
    #[value(alias = "f32")]
    Float,
}

/// What `wmr generate` was asked for.
pub struct Request<'a> {
    /// The description's path as given (named in the generated file).
    pub file: &'a str,
    /// The language.
    pub lang: Lang,
    /// The scalar type.
    pub float: Scalar,
    /// The prefix (C) or, camel-cased, the struct's name (Rust); default: the robot's name.
    pub prefix: Option<&'a str>,
    /// The folder to write into, or `-` for standard output.
    pub out: &'a str,
}

/// Prints the controller and writes it to `out/NAME.h` or `out/NAME.rs` (or standard
/// output); returns what to print.
pub fn generate(model: &Model, r: &Request) -> Result<String, String> {
    let prefix = r.prefix.map_or_else(|| c::default_prefix(model), str::to_string);
    c::check_prefix(&prefix).map_err(|e| format!("error: --prefix: {e}"))?;
    let float = match r.float {
        Scalar::Double => FloatType::F64,
        Scalar::Float => FloatType::F32,
    };
    let (name, text) = match r.lang {
        Lang::C => {
            let options = c::Options { float, prefix: prefix.clone(), source: r.file.to_string() };
            (format!("{prefix}.h"), c::header(model, &options).map_err(|e| format!("error: {e}"))?)
        }
        Lang::Rust => {
            let text = wmr_codegen::rust_file(model, &camel(&prefix), float, r.file)
                .map_err(|e| format!("error: --prefix: {e}"))?;
            (format!("{prefix}.rs"), text)
        }
    };
    if r.out == "-" {
        return Ok(text);
    }
    let dir = Path::new(r.out);
    if !dir.is_dir() {
        return Err(format!("error: --out {}: not a directory", r.out));
    }
    let path = dir.join(name);
    std::fs::write(&path, text)
        .map_err(|e| format!("error: cannot write {}: {e}", path.display()))?;
    Ok(format!("wrote {}\n", path.display()))
}

/// `differential_drive` as `DifferentialDrive` (a Rust type's name).
fn camel(s: &str) -> String {
    s.split('_')
        .filter(|p| !p.is_empty())
        .map(|p| {
            let mut c = p.chars();
            c.next().map_or_else(String::new, |f| f.to_ascii_uppercase().to_string() + c.as_str())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::camel;

    #[test]
    fn camel_case() {
        assert_eq!(camel("forklift"), "Forklift");
        assert_eq!(camel("differential_drive_ahead"), "DifferentialDriveAhead");
        assert_eq!(camel("omni3"), "Omni3");
        assert_eq!(camel("MyBot"), "MyBot");
    }
}
