//! `#[derive(WmrController)]`: reads a robot description at compile time and emits a
//! specialized, allocation-free controller (see the `wmr` crate). The generator lives
//! in `wmr-codegen`; this crate is its shell.

use proc_macro::TokenStream;

/// Generates the kinematic controller of the robot described by
/// `#[wmr(path = "robots/x.yaml")]` (relative to the crate's `CARGO_MANIFEST_DIR`;
/// `float = "f32"` for single precision): `impl wmr::Robot`, and the `<Name>Command`
/// and `<Name>Sensed` types with one field per wheel.
#[proc_macro_derive(WmrController, attributes(wmr))]
pub fn derive_wmr_controller(input: TokenStream) -> TokenStream {
    let dir =
        std::env::var_os("CARGO_MANIFEST_DIR").map(std::path::PathBuf::from).unwrap_or_default();
    wmr_codegen::derive(input.into(), &dir).into()
}
