//! The `#[wmr(path = "...", float = "f32")]` attribute.

use proc_macro2::Span;
use syn::{DeriveInput, LitStr};

/// The scalar type of a generated controller.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FloatType {
    /// Double precision (default).
    F64,
    /// Single precision, for single-precision FPUs.
    F32,
}

/// The parsed attribute.
#[derive(Clone, Debug)]
pub struct Attr {
    /// The description's path, relative to the using crate's manifest directory.
    pub path: String,
    /// Where the path literal is, for every error about the file.
    pub span: Span,
    /// The scalar type.
    pub float: FloatType,
    /// The path of the `wmr` crate as the user's crate names it (`crate = "..."`,
    /// as serde's attribute of the same name; default `::wmr`).
    pub krate: Option<proc_macro2::TokenStream>,
}

const USAGE: &str = "expected #[wmr(path = \"robots/name.yaml\")], with optional `float = \"f32\"` and `crate = \"path::to::wmr\"`";

/// Reads the attribute; every problem becomes one error, combined.
pub fn parse(input: &DeriveInput) -> syn::Result<Attr> {
    if !matches!(input.data, syn::Data::Struct(_)) || !input.generics.params.is_empty() {
        return Err(syn::Error::new_spanned(
            &input.ident,
            "#[derive(WmrController)] goes on a struct without generics, e.g. `pub struct Forklift;`",
        ));
    }
    let mut path: Option<LitStr> = None;
    let mut float: Option<(FloatType, LitStr)> = None;
    let mut krate: Option<proc_macro2::TokenStream> = None;
    let mut seen = false;
    let mut errors: Option<syn::Error> = None;
    let mut push = |e: syn::Error| match &mut errors {
        Some(all) => all.combine(e),
        None => errors = Some(e),
    };
    for a in input.attrs.iter().filter(|a| a.path().is_ident("wmr")) {
        seen = true;
        let parsed = a.parse_nested_meta(|meta| {
            if meta.path.is_ident("path") {
                let lit: LitStr = meta.value()?.parse()?;
                if path.is_some() {
                    return Err(syn::Error::new(lit.span(), "duplicate `path`: give one description per robot"));
                }
                path = Some(lit);
                Ok(())
            } else if meta.path.is_ident("float") {
                let lit: LitStr = meta.value()?.parse()?;
                let t = match lit.value().as_str() {
                    "f64" => FloatType::F64,
                    "f32" => FloatType::F32,
                    other => {
                        return Err(syn::Error::new(
                            lit.span(),
                            format!("unknown float type `{other}`: expected \"f64\" (default) or \"f32\""),
                        ));
                    }
                };
                if float.is_some() {
                    return Err(syn::Error::new(lit.span(), "duplicate `float`"));
                }
                float = Some((t, lit));
                Ok(())
            } else if meta.path.is_ident("crate") {
                let lit: LitStr = meta.value()?.parse()?;
                if krate.is_some() {
                    return Err(syn::Error::new(lit.span(), "duplicate `crate`"));
                }
                let path: syn::Path = lit.parse().map_err(|_| {
                    syn::Error::new(
                        lit.span(),
                        format!("`crate = \"{}\"` is not a path: expected e.g. \"::wmr\" or \"my_wmr\"", lit.value()),
                    )
                })?;
                krate = Some(quote::quote!(#path));
                Ok(())
            } else {
                Err(meta.error(format!("unknown key in #[wmr(...)]: {USAGE}")))
            }
        });
        if let Err(e) = parsed {
            push(e);
        }
    }
    if !seen {
        push(syn::Error::new_spanned(
            &input.ident,
            format!("missing #[wmr(path = ...)] attribute: {USAGE}"),
        ));
    }
    if let Some(e) = errors {
        return Err(e);
    }
    let Some(lit) = path else {
        return Err(syn::Error::new_spanned(
            &input.ident,
            format!("missing `path` in #[wmr(...)]: {USAGE}"),
        ));
    };
    let value = lit.value();
    check_path(&value).map_err(|m| syn::Error::new(lit.span(), m))?;
    Ok(Attr {
        path: value,
        span: lit.span(),
        float: float.map_or(FloatType::F64, |(t, _)| t),
        krate,
    })
}

/// The path must stay inside the using crate, so that builds are reproducible and the
/// `include_str!` that tracks the file resolves.
fn check_path(p: &str) -> Result<(), String> {
    if p.is_empty() {
        return Err("empty description path: expected e.g. \"robots/forklift.yaml\"".into());
    }
    if p.starts_with('/')
        || p.starts_with('\\')
        || p.get(1..3) == Some(":\\")
        || p.get(1..3) == Some(":/")
    {
        return Err(format!(
            "absolute description path `{p}`: give it relative to the crate's CARGO_MANIFEST_DIR, e.g. \"robots/forklift.yaml\""
        ));
    }
    if p.split(['/', '\\']).any(|c| c == "..") {
        return Err(format!(
            "description path `{p}` leaves the crate (`..`): put the file inside the crate, e.g. under robots/"
        ));
    }
    Ok(())
}
