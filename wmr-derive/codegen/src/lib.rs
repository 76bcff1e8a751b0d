//! The generator behind `#[derive(WmrController)]`.
//!
//! A plain library (the proc-macro crate is a thin shell around [`derive()`]) so that
//! the expansion can be tested and snapshotted without the compiler. It reads the
//! description with the model (parse, validate, classify, plan: nothing is decided
//! here) and prints the robot's kinematic plan: every constant folded to a literal,
//! zero and +/-1 terms dropped, sin/cos of each angle computed once, no loops, no heap,
//! no panicking operations. The same plan printed as C is [`c`] (`wmr generate --lang
//! c`).
#![deny(missing_docs)]

mod attr;
pub mod c;
mod emit;

use proc_macro2::TokenStream;
use std::path::Path;
use syn::DeriveInput;

pub use attr::{Attr, FloatType};
pub use emit::{expand_model, skeleton};

/// Expands the derive for `input`, resolving the description against `manifest_dir`
/// (the using crate's `CARGO_MANIFEST_DIR`). Errors become `compile_error!`s with a
/// skeleton of the generated items, so one bad file causes no cascade of errors.
pub fn derive(input: TokenStream, manifest_dir: &Path) -> TokenStream {
    let input: DeriveInput = match syn::parse2(input) {
        Ok(i) => i,
        Err(e) => return e.into_compile_error(),
    };
    let default_krate = quote::quote!(::wmr);
    let attr = match attr::parse(&input) {
        Ok(a) => a,
        Err(e) => {
            let mut out = e.into_compile_error();
            // A skeleton only where the item can carry one (a plain struct).
            if input.generics.params.is_empty() && matches!(input.data, syn::Data::Struct(_)) {
                out.extend(skeleton(&input.ident, &input.vis, FloatType::F64, &default_krate));
            }
            return out;
        }
    };
    let krate = attr.krate.clone().unwrap_or(default_krate);
    let file = manifest_dir.join(&attr.path);
    let text = match std::fs::read_to_string(&file) {
        Ok(t) => t,
        Err(e) => {
            let msg = format!(
                "cannot read robot description `{}` (paths are relative to the crate's CARGO_MANIFEST_DIR): {e}",
                attr.path
            );
            let mut out = syn::Error::new(attr.span, msg).into_compile_error();
            out.extend(skeleton(&input.ident, &input.vis, attr.float, &krate));
            return out;
        }
    };
    match wmr_model::Model::parse(&attr.path, &text) {
        Ok(model) => expand_model(&input.ident, &input.vis, &model, attr.float, &attr.path, &krate),
        Err(errors) => {
            let mut out = TokenStream::new();
            for d in &errors.0 {
                out.extend(syn::Error::new(attr.span, d.with_source()).into_compile_error());
            }
            out.extend(skeleton(&input.ident, &input.vis, attr.float, &krate));
            out
        }
    }
}
