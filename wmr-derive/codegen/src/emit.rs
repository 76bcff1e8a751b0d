//! Token emission: the selected equations of each wheel, with constants folded.

use crate::attr::FloatType;
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};
use syn::Visibility;
use wmr_model::Model;
use wmr_model::classify::two_quadrant;
use wmr_model::constraints::{rolling, sliding};
use wmr_model::description::{KindParams, Wheel};
use wmr_runtime::{AxleCase, RobotType, WheelKind};

/// Coefficients below this fraction of the largest one in a sum are zero in exact
/// arithmetic (cos(pi/2) = 6e-17): dropped, as LLVM may not fold `x * 0.0` under IEEE.
const ZERO: f64 = 1.0e-15;

struct Gen {
    float: FloatType,
    f: TokenStream,
}

/// A term of a sum: a coefficient times an expression, or a bare constant.
type Term = (f64, Option<TokenStream>);

/// A constant no-slip row (omega column scaled) and its right-hand side, a coefficient
/// times one reading, or zero.
type ConstantRow = ([f64; 3], Option<(f64, TokenStream)>);

impl Gen {
    fn new(float: FloatType) -> Self {
        let f = match float {
            FloatType::F64 => quote!(f64),
            FloatType::F32 => quote!(f32),
        };
        Gen { float, f }
    }

    /// A literal of the controller's float type. Negative values are a `-` and a
    /// positive literal (negative literal tokens do not survive every round trip).
    fn lit(&self, x: f64) -> TokenStream {
        let f = &self.f;
        if !x.is_finite() {
            // The model bounds every length and radius, so this cannot happen; if it did,
            // the finiteness check of the outputs turns it into an error, not a panic.
            return quote!(#f::NAN);
        }
        let mag = x.abs();
        let l = match self.float {
            FloatType::F64 => Literal::f64_suffixed(mag),
            FloatType::F32 => Literal::f32_suffixed(mag as f32),
        };
        if x < 0.0 { quote!(-#l) } else { quote!(#l) }
    }

    /// `sum(c_i * e_i)` with zero terms dropped and unit coefficients elided.
    fn sum(&self, terms: &[Term]) -> TokenStream {
        let top = terms.iter().map(|(c, _)| c.abs()).fold(0.0, f64::max);
        let mut out = TokenStream::new();
        let mut first = true;
        for (c, e) in terms {
            if *c == 0.0 || c.abs() <= ZERO * top {
                continue;
            }
            let neg = *c < 0.0;
            let mag = c.abs();
            let unit = (mag - 1.0).abs() <= 4.0 * f64::EPSILON;
            let term = match (e, unit) {
                (Some(e), true) => quote!(#e),
                (Some(e), false) => {
                    let l = self.lit(mag);
                    quote!(#l * #e)
                }
                (None, _) => self.lit(mag),
            };
            out = match (first, neg) {
                (true, false) => term,
                (true, true) => quote!(-#term),
                (false, false) => quote!(#out + #term),
                (false, true) => quote!(#out - #term),
            };
            first = false;
        }
        if first { self.lit(0.0) } else { out }
    }

    /// A linear form in the body velocity (u, v, w).
    fn lin(&self, c: [f64; 3]) -> TokenStream {
        self.sum(&[(c[0], Some(quote!(u))), (c[1], Some(quote!(v))), (c[2], Some(quote!(w)))])
    }

    fn call(&self, name: &str, args: TokenStream) -> TokenStream {
        let f = &self.f;
        let m = format_ident!("{}", name);
        quote!(<#f as ::wmr::Float>::#m(#args))
    }
}

/// Where omega comes from, and the linear forms with it substituted where the geometry
/// fixes it (eq. 12: w = ku u + kv v).
struct Omega {
    substitute: Option<(f64, f64)>,
}

impl Omega {
    fn apply(&self, c: [f64; 3]) -> [f64; 3] {
        match self.substitute {
            Some((ku, kv)) => [c[0] + c[2] * ku, c[1] + c[2] * kv, 0.0],
            None => c,
        }
    }
}

fn scale3(r: [f64; 3], k: f64) -> [f64; 3] {
    [r[0] * k, r[1] * k, r[2] * k]
}

fn robot_type_tokens(t: RobotType) -> TokenStream {
    match t {
        RobotType::Type1 => quote!(::wmr::RobotType::Type1),
        RobotType::Type2 => quote!(::wmr::RobotType::Type2),
        RobotType::Type3 => quote!(::wmr::RobotType::Type3),
        RobotType::Type4 => quote!(::wmr::RobotType::Type4),
        RobotType::Type5 => quote!(::wmr::RobotType::Type5),
    }
}

fn axle_tokens(a: AxleCase) -> TokenStream {
    match a {
        AxleCase::NoFixedWheel => quote!(::wmr::AxleCase::NoFixedWheel),
        AxleCase::OnAxle => quote!(::wmr::AxleCase::OnAxle),
        AxleCase::OffAxle => quote!(::wmr::AxleCase::OffAxle),
    }
}

fn kind_tokens(k: WheelKind) -> (TokenStream, TokenStream) {
    match k {
        WheelKind::Fixed => (quote!(::wmr::WheelKind::Fixed), quote!(Fixed)),
        WheelKind::Orientable => (quote!(::wmr::WheelKind::Orientable), quote!(Orientable)),
        WheelKind::Castor => (quote!(::wmr::WheelKind::Castor), quote!(Castor)),
        WheelKind::Swedish => (quote!(::wmr::WheelKind::Swedish), quote!(Swedish)),
    }
}

fn command_type(k: WheelKind, f: &TokenStream) -> TokenStream {
    match k {
        WheelKind::Fixed => quote!(::wmr::FixedCommand<#f>),
        WheelKind::Orientable => quote!(::wmr::OrientableCommand<#f>),
        WheelKind::Castor => quote!(::wmr::CastorCommand<#f>),
        WheelKind::Swedish => quote!(::wmr::SwedishCommand<#f>),
    }
}

fn equations_text(eqs: &[&str]) -> String {
    eqs.iter().map(|e| format!("({e})")).collect::<Vec<_>>().join(", ")
}

/// The items generated for a robot: its command and sensed types, `Commands` and
/// `Robot` impls, and the `include_str!` that rebuilds the crate when the file changes.
pub fn expand_model(
    ident: &Ident,
    vis: &Visibility,
    model: &Model,
    float: FloatType,
    path: &str,
) -> TokenStream {
    let g = Gen::new(float);
    let f = &g.f;
    let d = &model.description;
    let c = &model.class;
    let cmd = format_ident!("{}Command", ident);
    let sensed = format_ident!("{}Sensed", ident);
    let names: Vec<Ident> = d.wheels.iter().map(|w| format_ident!("{}", w.name)).collect();

    // ---- The command type and its generic access.
    let cmd_fields = d.wheels.iter().zip(&names).zip(&c.wheel_equations).map(|((w, n), eqs)| {
        let ty = command_type(w.kind(), f);
        let doc =
            format!(" Wheel `{}` ({}): eqs. {}.", w.name, w.kind().as_str(), equations_text(eqs));
        quote!(#[doc = #doc] pub #n: #ty)
    });
    let infos = d.wheels.iter().zip(&c.wheel_equations).map(|(w, eqs)| {
        let name = &w.name;
        let (kind, _) = kind_tokens(w.kind());
        let (driven, steered) = (w.driven, w.steering_actuated());
        let range = match w.params {
            KindParams::Orientable { steering_range: Some((lo, hi)) } => {
                let (lo, hi) = (Literal::f64_suffixed(lo), Literal::f64_suffixed(hi));
                quote!(::core::option::Option::Some((#lo, #hi)))
            }
            _ => quote!(::core::option::Option::None),
        };
        let initial = Literal::f64_suffixed(w.beta);
        quote!(::wmr::WheelInfo {
            name: #name,
            kind: #kind,
            equations: &[#(#eqs),*],
            driven: #driven,
            steered: #steered,
            steering_range: #range,
            initial_angle: #initial,
        })
    });
    let arms = names.iter().zip(&d.wheels).enumerate().map(|(i, (n, w))| {
        let (_, variant) = kind_tokens(w.kind());
        quote!(#i => ::core::option::Option::Some(::wmr::WheelCommand::#variant(self.#n)))
    });
    let set_wheel_arms = names.iter().zip(&d.wheels).enumerate().map(|(i, (n, w))| {
        let (_, variant) = kind_tokens(w.kind());
        quote!((#i, ::wmr::WheelCommand::#variant(c)) => { self.#n = c; true })
    });

    // ---- The sensed type: one angle per orientable or castor wheel.
    let steerable: Vec<(&Wheel, &Ident)> = d
        .wheels
        .iter()
        .zip(&names)
        .filter(|(w, _)| matches!(w.kind(), WheelKind::Orientable | WheelKind::Castor))
        .collect();
    let sensed_fields = steerable.iter().map(|(w, n)| {
        let doc = match w.kind() {
            WheelKind::Castor => format!(" Sensed steering angle of castor `{}` (rad).", w.name),
            _ => format!(" Previous steering angle of `{}` (rad), held at standstill.", w.name),
        };
        quote!(#[doc = #doc] pub #n: #f)
    });
    let sensed_defaults = steerable.iter().map(|(w, n)| {
        let l = g.lit(w.beta);
        quote!(#n: #l)
    });
    let remember = steerable
        .iter()
        .filter(|(w, _)| w.kind() == WheelKind::Orientable)
        .map(|(_, n)| quote!(sensed.#n = command.#n.beta;));
    let set_arms = d
        .wheels
        .iter()
        .zip(&names)
        .enumerate()
        .filter(|(_, (w, _))| matches!(w.kind(), WheelKind::Orientable | WheelKind::Castor))
        .map(|(i, (_, n))| quote!(#i => { sensed.#n = angle; true }));
    // Finiteness is tested on sums: NaN and infinities propagate through them.
    let sensed_terms: Vec<TokenStream> =
        steerable.iter().map(|(_, n)| quote!(+ sensed.#n)).collect();
    let zero_lit = g.lit(0.0);
    let sensed_check = g.call("is_finite", quote!(#zero_lit #(#sensed_terms)*));

    // ---- Inverse kinematics.
    let (omega, omega_code) = omega_code(&g, model);
    // Wheels that call libm (steered: atan, sin_cos) first, the linear ones after, so
    // that fewer values live across the calls.
    let mut order: Vec<usize> = (0..d.wheels.len()).collect();
    order
        .sort_by_key(|&i| !matches!(d.wheels[i].kind(), WheelKind::Orientable | WheelKind::Castor));
    let temps: Vec<Ident> = (0..d.wheels.len()).map(|i| format_ident!("wheel_{}", i)).collect();
    let wheel_lets = order.iter().map(|&i| {
        let body = wheel_code(&g, &d.wheels[i], &names[i], &omega);
        let t = &temps[i];
        quote!(let #t = #body;)
    });
    let commands = names.iter().zip(&temps).map(|(n, t)| quote!(#n: #t));
    let finite_checks = d.wheels.iter().zip(&names).map(|(w, n)| {
        let fields: &[&str] = match w.kind() {
            WheelKind::Fixed => &["phi_dot"],
            WheelKind::Orientable => &["phi_dot", "beta"],
            WheelKind::Castor => &["phi_dot", "beta_dot"],
            WheelKind::Swedish => &["phi_dot", "roller_phi_dot"],
        };
        let terms = fields.iter().map(|fl| {
            let fl = format_ident!("{}", fl);
            quote!(+ command.#n.#fl)
        });
        quote!(#(#terms)*)
    });
    // One finiteness test for every input and output: NaN and infinities propagate
    // through the sum. u covers theta, vx and vy (a non-finite one makes u NaN or
    // infinite, whatever the heading), w a given omega (one the fixed wheels complete
    // comes from u); x, y and the sensed angles may reach no output, so they are added.
    let w_term = if omega.substitute.is_some() { quote!() } else { quote!(+ w) };
    let output_check_with_inputs = g.call(
        "is_finite",
        quote!(posture.x + posture.y + u #w_term #(#sensed_terms)* #(#finite_checks)*),
    );
    let sin_cos_t = g.call("sin_cos", quote!(posture.theta));

    // ---- Forward kinematics.
    let forward = forward_code(&g, model, &names);

    // ---- Metadata and docs.
    let rt = c.robot_type;
    let type_tokens = robot_type_tokens(rt);
    let axle = axle_tokens(c.axle);
    let name = &d.name;
    let refs = c.references;
    let condition = c.reference_condition;
    let doc = robot_doc(model);
    let rolling = match model.rolling_direction() {
        Some(a) => {
            let a = Literal::f64_suffixed(a);
            quote!(::core::option::Option::Some(#a))
        }
        None => quote!(::core::option::Option::None),
    };
    let scale = Literal::f64_suffixed(c.scale);
    let limits = {
        let l = &d.limits;
        let o = |x: Option<f64>| match x {
            Some(v) => {
                let v = Literal::f64_suffixed(v);
                quote!(::core::option::Option::Some(#v))
            }
            None => quote!(::core::option::Option::None),
        };
        let (a, b, c2, d2, e) = (
            o(l.wheel_speed),
            o(l.wheel_acceleration),
            o(l.steering_rate),
            o(l.linear_speed),
            o(l.angular_speed),
        );
        let (f2, g2, j1, j2, h) = (
            o(l.linear_acceleration),
            o(l.angular_acceleration),
            o(l.linear_jerk),
            o(l.angular_jerk),
            o(l.timeout),
        );
        quote!(::wmr::Limits {
            wheel_speed: #a,
            wheel_acceleration: #b,
            steering_rate: #c2,
            linear_speed: #d2,
            angular_speed: #e,
            linear_acceleration: #f2,
            angular_acceleration: #g2,
            linear_jerk: #j1,
            angular_jerk: #j2,
            timeout: #h,
        })
    };
    let cmd_doc = format!(
        " Wheel commands of `{}`, one field per wheel of `{path}`, named as in the file.",
        ident
    );
    let sensed_doc = format!(
        " Sensed castor angles and previous steering angles of `{}`; `Default` is the file's initial angles.",
        ident
    );
    let include = quote!(::core::concat!(::core::env!("CARGO_MANIFEST_DIR"), "/", #path));

    quote! {
        #[doc = #cmd_doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        #vis struct #cmd {
            #(#cmd_fields,)*
        }

        #[doc = #sensed_doc]
        #[derive(Clone, Copy, Debug, PartialEq)]
        #vis struct #sensed {
            #(#sensed_fields,)*
        }

        // Folded constants (pi/2, 1/sqrt 2, ...) and straight-line code trip style lints
        // that are no concern of the user's crate.
        #[allow(clippy::all, clippy::pedantic)]
        const _: () = {
            // Editing the description rebuilds the crate.
            const _: &str = ::core::include_str!(#include);

            impl ::core::default::Default for #sensed {
                #[inline]
                fn default() -> Self {
                    Self { #(#sensed_defaults,)* }
                }
            }

            #[automatically_derived]
            impl ::wmr::Commands<#f> for #cmd {
                const WHEELS: &'static [::wmr::WheelInfo] = &[#(#infos),*];
                #[inline]
                fn wheel(&self, index: usize) -> ::core::option::Option<::wmr::WheelCommand<#f>> {
                    match index {
                        #(#arms,)*
                        _ => ::core::option::Option::None,
                    }
                }
                #[inline]
                fn set_wheel(&mut self, index: usize, command: ::wmr::WheelCommand<#f>) -> bool {
                    match (index, command) {
                        #(#set_wheel_arms)*
                        _ => false,
                    }
                }
            }

            #[doc = #doc]
            #[automatically_derived]
            impl ::wmr::Robot for #ident {
                type Float = #f;
                type Command = #cmd;
                type Sensed = #sensed;
                const INFO: ::wmr::RobotInfo = ::wmr::RobotInfo {
                    name: #name,
                    robot_type: #type_tokens,
                    axle: #axle,
                    references: &[#(#refs),*],
                    reference_condition: #condition,
                    wheels: <#cmd as ::wmr::Commands<#f>>::WHEELS,
                    rolling_direction: #rolling,
                    scale: #scale,
                    limits: #limits,
                };

                #[inline]
                fn inverse(
                    posture: &::wmr::Posture<#f>,
                    velocity: &::wmr::Velocity<#f>,
                    sensed: &#sensed,
                ) -> ::core::result::Result<::wmr::Solution<#cmd, #f>, ::wmr::IkError<'static>> {
                    let (s, c) = #sin_cos_t;
                    // Velocity in R (eq. 4).
                    let u = velocity.vx * c + velocity.vy * s;
                    let v = velocity.vy * c - velocity.vx * s;
                    #omega_code
                    #(#wheel_lets)*
                    let command = #cmd { #(#commands,)* };
                    // The slow path names the culprit.
                    if !#output_check_with_inputs {
                        return ::core::result::Result::Err(::wmr::kinematics::non_finite(
                            posture,
                            velocity,
                            #sensed_check,
                        ));
                    }
                    ::core::result::Result::Ok(::wmr::Solution {
                        velocity: ::wmr::Rates { vx: velocity.vx, vy: velocity.vy, omega: w },
                        command,
                    })
                }

                #[inline]
                fn forward(
                    theta: #f,
                    readings: &#cmd,
                ) -> ::core::result::Result<::wmr::Odometry<#f>, ::wmr::FkError> {
                    #forward
                }

                #[inline]
                #[allow(unused_variables)]
                fn remember(sensed: &mut #sensed, command: &#cmd) {
                    #(#remember)*
                }

                #[inline]
                #[allow(unused_variables)]
                fn set_angle(sensed: &mut #sensed, index: usize, angle: #f) -> bool {
                    match index {
                        #(#set_arms)*
                        _ => false,
                    }
                }
            }
        };
    }
}

/// The code that binds `w`: completed from the fixed wheels off axle (eq. 12), checked
/// against the axle on it (eq. 11), or given (full maneuverability).
fn omega_code(g: &Gen, model: &Model) -> (Omega, TokenStream) {
    let c = &model.class;
    let rt = robot_type_tokens(c.robot_type);
    let axle = axle_tokens(c.axle);
    let given = quote! {
        let w = match velocity.omega {
            ::core::option::Option::Some(w) => w,
            ::core::option::Option::None => {
                return ::core::result::Result::Err(::wmr::IkError::MissingOmega(
                    ::wmr::kinematics::missing_omega_message(#rt, #axle),
                ));
            }
        };
    };
    let abs_u = g.call("abs", quote!(u));
    let abs_v = g.call("abs", quote!(v));
    match (c.axle, c.constraint_wheel) {
        (AxleCase::OffAxle, Some(i)) => {
            let w = &model.description.wheels[i];
            let row = sliding(w.x, w.y, w.beta);
            let (ku, kv) = (-row[0] / row[2], -row[1] / row[2]);
            let required = g.lin([ku, kv, 0.0]);
            let name = &w.name;
            let inv_scale = g.lit(1.0 / c.scale);
            let code = quote! {
                // Eq. (12): the fixed wheels fix omega; a given one must agree.
                let w = #required;
                if let ::core::option::Option::Some(given) = velocity.omega {
                    ::wmr::kinematics::check_omega(#name, ::core::option::Option::Some(given), w, (#abs_u + #abs_v) * #inv_scale)?;
                }
            };
            (Omega { substitute: Some((ku, kv)) }, code)
        }
        (AxleCase::OnAxle, Some(i)) => {
            let w = &model.description.wheels[i];
            let row = sliding(w.x, w.y, w.beta);
            let lateral = g.lin([row[0], row[1], 0.0]);
            let name = &w.name;
            let code = quote! {
                // Eq. (11): no velocity along the fixed axle at the origin.
                ::wmr::kinematics::check_lateral(#name, #lateral, #abs_u + #abs_v)?;
                #given
            };
            (Omega { substitute: None }, code)
        }
        _ => (Omega { substitute: None }, given),
    }
}

/// One wheel's command expression.
fn wheel_code(g: &Gen, w: &Wheel, n: &Ident, omega: &Omega) -> TokenStream {
    let (x, y, r) = (w.x, w.y, w.radius);
    match w.params {
        KindParams::Fixed => {
            // Eq. (10) with beta constant; (14)/(16) after omega is fixed.
            let phi = g.lin(omega.apply(scale3(rolling(x, y, w.beta), -1.0 / r)));
            quote!(::wmr::FixedCommand { phi_dot: #phi })
        }
        KindParams::Swedish { gamma, roller_radius } => {
            let sg = gamma.sin();
            let phi = g.lin(omega.apply(scale3(sliding(x, y, w.beta + gamma), -1.0 / (r * sg)))); // (19)
            let roller =
                g.lin(omega.apply(scale3(sliding(x, y, w.beta), 1.0 / (roller_radius * sg)))); // (20)
            quote!(::wmr::SwedishCommand { phi_dot: #phi, roller_phi_dot: #roller })
        }
        KindParams::Orientable { steering_range } => {
            // Eq. (7): the contact point moves at (-a, b) in R.
            let (ca, cb) = (omega.apply([-1.0, 0.0, y]), omega.apply([0.0, 1.0, x]));
            // A range narrower than a half turn reaches at most one branch, the one within
            // a quarter turn of its middle: (a, b) is rotated by -mid here, at expansion.
            let narrow = steering_range.filter(|&(lo, hi)| hi - lo < std::f64::consts::PI - 1e-9);
            let mid = narrow.map_or(0.0, |(lo, hi)| 0.5 * (lo + hi));
            let (sm, cm) = mid.sin_cos();
            let rot = |p: f64, q: f64| [0, 1, 2].map(|i| p * ca[i] + q * cb[i]);
            let (a, b) = match narrow {
                Some(_) => (g.lin(rot(cm, -sm)), g.lin(rot(sm, cm))),
                None => (g.lin(ca), g.lin(cb)),
            };
            let inv_r = g.lit(1.0 / r);
            let standstill = g.lit(wmr_runtime::STANDSTILL_SPEED);
            let zero = g.lit(0.0);
            // a, b are bounded by the finite inputs; an overflow shows in the output check.
            let n_expr = g.call("sqrt", quote!(a * a + b * b));
            let hold = quote!(::wmr::OrientableCommand { beta: sensed.#n, phi_dot: #zero, reorient: false });
            let choose = match steering_range {
                None => {
                    // Eqs. (8), (10): four quadrants, phi_dot <= 0.
                    let atan2 = g.call("atan2", quote!(a, b));
                    quote! {
                        let n = #n_expr;
                        if n <= #standstill {
                            #hold
                        } else {
                            ::wmr::OrientableCommand { beta: #atan2, phi_dot: -(n * #inv_r), reorient: false }
                        }
                    }
                }
                Some(range) if two_quadrant(range) => {
                    // Eq. (43): two quadrants, phi_dot signed by b. At b = 0 both
                    // +/-pi/2 are reachable: the branch choice takes the nearer.
                    let atan = g.call("atan", quote!(a / b));
                    let (lo, hi) = (g.lit(range.0), g.lit(range.1));
                    quote! {
                        let n = #n_expr;
                        if n <= #standstill {
                            #hold
                        } else if b > #zero {
                            ::wmr::OrientableCommand { beta: #atan, phi_dot: -(n * #inv_r), reorient: false }
                        } else if b < #zero {
                            ::wmr::OrientableCommand { beta: #atan, phi_dot: n * #inv_r, reorient: false }
                        } else {
                            // b = 0: both +/-pi/2 are reachable (no reorientation).
                            let (beta, phi_dot) = ::wmr::kinematics::steer_rare(a, b, #inv_r, (#lo, #hi), sensed.#n);
                            ::wmr::OrientableCommand { beta, phi_dot, reorient: false }
                        }
                    }
                }
                Some((lo, hi)) if narrow.is_some() => {
                    let (lo, hi, mid, sm, cm) =
                        (g.lit(lo), g.lit(hi), g.lit(mid), g.lit(sm), g.lit(cm));
                    quote!(::wmr::kinematics::steer_narrow(a, b, #inv_r, #mid, (#sm, #cm), #lo, #hi, sensed.#n))
                }
                Some((lo, hi)) => {
                    let (lo, hi) = (g.lit(lo), g.lit(hi));
                    quote!(::wmr::kinematics::steer(a, b, #inv_r, ::core::option::Option::Some((#lo, #hi)), sensed.#n))
                }
            };
            quote!({
                let a = #a;
                let b = #b;
                #choose
            })
        }
        KindParams::Castor { offset: d, delta, .. } => {
            // Eqs. (17), (18) at the sensed angle.
            let (sd, cd) = delta.sin_cos();
            let sin_cos_b = g.call("sin_cos", quote!(beta));
            let shifted = if delta == 0.0 {
                quote!(let sbd = sb; let cbd = cb;)
            } else {
                let sbd = g.sum(&[(cd, Some(quote!(sb))), (sd, Some(quote!(cb)))]);
                let cbd = g.sum(&[(cd, Some(quote!(cb))), (-sd, Some(quote!(sb)))]);
                quote!(let sbd = #sbd; let cbd = #cbd;)
            };
            let dc = d * cd;
            let w_coef_17 = g.sum(&[(x, Some(quote!(sbd))), (-y, Some(quote!(cbd))), (-dc, None)]);
            let w_coef_18 = g.sum(&[(x, Some(quote!(cb))), (y, Some(quote!(sb)))]);
            let inv_dc = g.lit(1.0 / dc);
            let inv_rc = g.lit(-1.0 / (r * cd));
            quote!({
                let beta = sensed.#n;
                let (sb, cb) = #sin_cos_b;
                #shifted
                ::wmr::CastorCommand {
                    beta,
                    beta_dot: (cbd * u + sbd * v + (#w_coef_17) * w) * #inv_dc,
                    phi_dot: (cb * v - sb * u + (#w_coef_18) * w) * #inv_rc,
                }
            })
        }
    }
}

/// Forward kinematics: the known no-slip rows of every wheel (as the model's
/// `known_rows`), solved by the runtime's least squares with omega scaled by the size.
fn forward_code(g: &Gen, model: &Model, names: &[Ident]) -> TokenStream {
    let l = model.class.scale;
    let mut prelude = TokenStream::new();
    let mut rows: Vec<TokenStream> = Vec::new();
    let mut rhs: Vec<TokenStream> = Vec::new();
    let mut checks: Vec<TokenStream> = Vec::new();
    // Rows whose entries are all constants, with their right-hand side as one
    // coefficient times one reading term (or zero); a driven orientable wheel's pair
    // counts, rotated back to beta = 0. Where every row is, the least squares folds to
    // a constant pseudo-inverse at expansion time.
    let mut constant: Vec<Option<ConstantRow>> = Vec::new();
    let mut push = |row: [TokenStream; 3], b: TokenStream, numeric: Option<ConstantRow>| {
        rows.push(quote!([#(#row),*]));
        rhs.push(b);
        constant.push(numeric);
    };
    let konst = |r: [f64; 3]| [g.lit(r[0]), g.lit(r[1]), g.lit(r[2] / l)];
    let scaled = |r: [f64; 3]| [r[0], r[1], r[2] / l];
    for (w, n) in model.description.wheels.iter().zip(names) {
        let (x, y, r) = (w.x, w.y, w.radius);
        let phi = quote!(readings.#n.phi_dot);
        if w.driven {
            checks.push(phi.clone());
        }
        match w.params {
            KindParams::Fixed => {
                let sl = sliding(x, y, w.beta);
                push(konst(sl), g.lit(0.0), Some((scaled(sl), None)));
                if w.driven {
                    let ro = rolling(x, y, w.beta);
                    push(
                        konst(ro),
                        g.sum(&[(-r, Some(phi.clone()))]),
                        Some((scaled(ro), Some((-r, phi)))),
                    );
                }
            }
            KindParams::Orientable { .. } => {
                let (sb, cb) = (format_ident!("s_{}", n), format_ident!("c_{}", n));
                let beta = quote!(readings.#n.beta);
                checks.push(beta.clone());
                let sin_cos_b = g.call("sin_cos", beta);
                prelude.extend(quote!(let (#sb, #cb) = #sin_cos_b;));
                let lever = g.sum(&[(x / l, Some(quote!(#sb))), (-y / l, Some(quote!(#cb)))]);
                if w.driven {
                    // Both rows are R(beta) times the rows at beta = 0, and R is a rotation:
                    // the least squares is that of the beta = 0 rows (constant) with the
                    // readings rotated back, R^T (0, -r phi_dot) = (r s phi_dot, -r c phi_dot),
                    // and the residual norm is the same.
                    let arm = g.sum(&[(x / l, Some(quote!(#cb))), (y / l, Some(quote!(#sb)))]);
                    let (sl, ro) = (sliding(x, y, 0.0), rolling(x, y, 0.0));
                    push(
                        [quote!(#cb), quote!(#sb), lever],
                        g.lit(0.0),
                        Some((scaled(sl), Some((r, quote!(#sb * #phi))))),
                    );
                    push(
                        [quote!(-#sb), quote!(#cb), arm],
                        g.sum(&[(-r, Some(phi.clone()))]),
                        Some((scaled(ro), Some((-r, quote!(#cb * #phi))))),
                    );
                } else {
                    push([quote!(#cb), quote!(#sb), lever], g.lit(0.0), None);
                }
            }
            KindParams::Castor { offset: d, delta, steered } => {
                let (sd, cd) = delta.sin_cos();
                let (sb, cb) = (format_ident!("s_{}", n), format_ident!("c_{}", n));
                let (sbd, cbd) = (format_ident!("sd_{}", n), format_ident!("cd_{}", n));
                let beta = quote!(readings.#n.beta);
                let beta_dot = quote!(readings.#n.beta_dot);
                checks.push(beta.clone());
                let sin_cos_b = g.call("sin_cos", beta);
                prelude.extend(quote!(let (#sb, #cb) = #sin_cos_b;));
                if steered {
                    checks.push(beta_dot.clone());
                    let s_shift = g.sum(&[(cd, Some(quote!(#sb))), (sd, Some(quote!(#cb)))]);
                    let c_shift = g.sum(&[(cd, Some(quote!(#cb))), (-sd, Some(quote!(#sb)))]);
                    prelude.extend(quote!(let #sbd = #s_shift; let #cbd = #c_shift;));
                    let lever = g.sum(&[
                        (x / l, Some(quote!(#sbd))),
                        (-y / l, Some(quote!(#cbd))),
                        (-d * cd / l, None),
                    ]);
                    push(
                        [quote!(#cbd), quote!(#sbd), lever],
                        g.sum(&[(d * cd, Some(beta_dot.clone()))]),
                        None,
                    );
                    if w.driven {
                        let arm = g.sum(&[
                            (x / l, Some(quote!(#cbd))),
                            (y / l, Some(quote!(#sbd))),
                            (d * sd / l, None),
                        ]);
                        let b = g.sum(&[(-d * sd, Some(beta_dot)), (-r, Some(phi))]);
                        push([quote!(-#sbd), quote!(#cbd), arm], b, None);
                    }
                } else if w.driven {
                    let arm = g.sum(&[(x / l, Some(quote!(#cb))), (y / l, Some(quote!(#sb)))]);
                    push([quote!(-#sb), quote!(#cb), arm], g.sum(&[(-r * cd, Some(phi))]), None);
                }
            }
            KindParams::Swedish { gamma, .. } => {
                if w.driven {
                    let sl = sliding(x, y, w.beta + gamma);
                    let k = -r * gamma.sin();
                    push(
                        konst(sl),
                        g.sum(&[(k, Some(phi.clone()))]),
                        Some((scaled(sl), Some((k, phi)))),
                    );
                }
            }
        }
    }
    let k = rows.len();
    let f = &g.f;
    let inv_l = g.lit(1.0 / l);
    let sin_cos_t = g.call("sin_cos", quote!(theta));
    let theta_ok = g.call("is_finite", quote!(theta));
    let inputs_ok = g.call("is_finite", quote!(theta #(+ #checks)*));
    let each_ok: Vec<TokenStream> = checks.iter().map(|x| g.call("is_finite", x.clone())).collect();
    let odometry_ok = g.call("is_finite", quote!(velocity.vx + velocity.vy + w + residual));
    let all_constant: Option<Vec<ConstantRow>> = constant.into_iter().collect();
    let solve = match all_constant {
        Some(c) => folded_least_squares(g, &c),
        None => quote! {
            let mut rows: [[#f; 3]; #k] = [#(#rows),*];
            let mut rhs: [#f; #k] = [#(#rhs),*];
            let ([eu, ev, ew], residual) = ::wmr::kinematics::least_squares(&mut rows, &mut rhs)?;
        },
    };
    quote! {
        // One finiteness test on a sum (NaN and infinities propagate); only where it
        // fails (or huge finite readings overflowed it) is each one tested.
        if !#inputs_ok {
            if !#theta_ok {
                return ::core::result::Result::Err(::wmr::FkError::NonFinite("heading theta"));
            }
            if !(true #(&& #each_ok)*) {
                return ::core::result::Result::Err(::wmr::FkError::NonFinite("a wheel reading"));
            }
        }
        #prelude
        #solve
        let w = ew * #inv_l;
        let (s, c) = #sin_cos_t;
        let velocity = ::wmr::Rates { vx: eu * c - ev * s, vy: eu * s + ev * c, omega: w };
        // Finite readings can still overflow the sums (the model tests the same).
        if !#odometry_ok {
            return ::core::result::Result::Err(::wmr::FkError::NonFinite(::wmr::kinematics::READINGS_TOO_LARGE));
        }
        ::core::result::Result::Ok(::wmr::Odometry { velocity, residual })
    }
}

/// Least squares with constant rows, folded at expansion time: (u, v, w scale) is the
/// pseudo-inverse times the reading terms, computed here by the runtime's own least
/// squares on each unit right-hand side, and the residual is (M P - I) b written out.
fn folded_least_squares(g: &Gen, rows: &[ConstantRow]) -> TokenStream {
    let k = rows.len();
    // Column i of the pseudo-inverse: the solution for rhs = e_i.
    let mut pinv: Vec<[f64; 3]> = Vec::with_capacity(k);
    for i in 0..k {
        let mut m: Vec<[f64; 3]> = rows.iter().map(|r| r.0).collect();
        let mut b: Vec<f64> = (0..k).map(|j| if i == j { 1.0 } else { 0.0 }).collect();
        match wmr_runtime::kinematics::least_squares(&mut m, &mut b) {
            Ok((x, _)) => pinv.push(x),
            Err(wmr_runtime::FkError::Singular { rank }) => {
                return quote!(return ::core::result::Result::Err(::wmr::FkError::Singular { rank: #rank }););
            }
            Err(_) => {
                return quote!(return ::core::result::Result::Err(::wmr::FkError::Singular { rank: 0 }););
            }
        }
    }
    // eta_j = sum_i P[j][i] c_i x_i over the rows with a reading.
    let eta = |j: usize| {
        let terms: Vec<(f64, Option<TokenStream>)> = rows
            .iter()
            .enumerate()
            .filter_map(|(i, r)| r.1.as_ref().map(|(c, x)| (pinv[i][j] * c, Some(x.clone()))))
            .collect();
        g.sum(&terms)
    };
    let (eu, ev, ew) = (eta(0), eta(1), eta(2));
    // Residual row k: (M P)_{k i} c_i x_i - c_k x_k.
    let residuals = rows.iter().enumerate().map(|(kk, rk)| {
        let terms: Vec<(f64, Option<TokenStream>)> = rows
            .iter()
            .enumerate()
            .filter_map(|(i, r)| {
                let (c, x) = r.1.as_ref()?;
                let mp: f64 = (0..3).map(|j| rk.0[j] * pinv[i][j]).sum();
                let delta = if i == kk { 1.0 } else { 0.0 };
                Some(((mp - delta) * c, Some(x.clone())))
            })
            .collect();
        g.sum(&terms)
    });
    let names: Vec<Ident> = (0..k).map(|i| format_ident!("r_{}", i)).collect();
    quote! {
        #(let #names = #residuals;)*
        let eu = #eu;
        let ev = #ev;
        let ew = #ew;
        // The runtime's norm rescales where the squares overflow (huge finite readings).
        let residual = ::wmr::kinematics::norm(&[#(#names),*]);
    }
}

/// The rustdoc of the `Robot` impl: the classification and the wheels.
fn robot_doc(model: &Model) -> String {
    let d = &model.description;
    let c = &model.class;
    let t = c.robot_type;
    let mut s = format!(" Controller for `{}`", d.name);
    if let Some(text) = &d.description {
        s.push_str(&format!(": {}", text.trim().replace('\n', " ")));
    }
    s.push_str(&format!(
        "\n\n Campion type {} (mobility m = {}, steerability s = {}, maneuverability g = {}); ",
        t.number(),
        t.mobility(),
        t.steerability(),
        t.maneuverability()
    ));
    s.push_str(match c.axle {
        AxleCase::NoFixedWheel => "no fixed wheel.",
        AxleCase::OnAxle => "origin of R on the fixed wheels' axle (omega must be given, eq. 11).",
        AxleCase::OffAxle => "origin of R off the fixed wheels' axle (omega completed by eq. 12).",
    });
    s.push_str(&format!(
        "\n The planner gives {}; Table 4: {}.\n\n | wheel | kind | x (m) | y (m) | driven | steered | equations |\n |---|---|---|---|---|---|---|\n",
        c.references.join(", "),
        c.reference_condition
    ));
    for (w, eqs) in d.wheels.iter().zip(&c.wheel_equations) {
        s.push_str(&format!(
            " | `{}` | {} | {} | {} | {} | {} | {} |\n",
            w.name,
            w.kind().as_str(),
            short(w.x),
            short(w.y),
            w.driven,
            w.steering_actuated(),
            equations_text(eqs)
        ));
    }
    s
}

/// A length for docs: rounded to the nanometre (cos(pi/2) terms print as 0).
fn short(x: f64) -> String {
    let r = (x * 1e9).round() / 1e9;
    format!("{}", if r == 0.0 { 0.0 } else { r })
}

/// What a rejected description still generates, so that its errors do not cascade.
pub fn skeleton(ident: &Ident, vis: &Visibility, float: FloatType) -> TokenStream {
    let g = Gen::new(float);
    let f = &g.f;
    let cmd = format_ident!("{}Command", ident);
    let sensed = format_ident!("{}Sensed", ident);
    let msg = "the robot description was rejected at compile time";
    quote! {
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        #vis struct #cmd {}
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        #vis struct #sensed {}
        #[allow(clippy::all, clippy::pedantic)]
        const _: () = {
            impl ::wmr::Commands<#f> for #cmd {
                const WHEELS: &'static [::wmr::WheelInfo] = &[];
                fn wheel(&self, _: usize) -> ::core::option::Option<::wmr::WheelCommand<#f>> {
                    ::core::option::Option::None
                }
                fn set_wheel(&mut self, _: usize, _: ::wmr::WheelCommand<#f>) -> bool {
                    false
                }
            }
            impl ::wmr::Robot for #ident {
                type Float = #f;
                type Command = #cmd;
                type Sensed = #sensed;
                const INFO: ::wmr::RobotInfo = ::wmr::RobotInfo {
                    name: "",
                    robot_type: ::wmr::RobotType::Type1,
                    axle: ::wmr::AxleCase::NoFixedWheel,
                    references: &[],
                    reference_condition: "",
                    wheels: &[],
                    rolling_direction: ::core::option::Option::None,
                    scale: 1.0,
                    limits: ::wmr::Limits::NONE,
                };
                fn inverse(
                    _: &::wmr::Posture<#f>,
                    _: &::wmr::Velocity<#f>,
                    _: &#sensed,
                ) -> ::core::result::Result<::wmr::Solution<#cmd, #f>, ::wmr::IkError<'static>> {
                    ::core::result::Result::Err(::wmr::IkError::NonFinite(#msg))
                }
                fn forward(_: #f, _: &#cmd) -> ::core::result::Result<::wmr::Odometry<#f>, ::wmr::FkError> {
                    ::core::result::Result::Err(::wmr::FkError::NonFinite(#msg))
                }
                fn remember(_: &mut #sensed, _: &#cmd) {}
                fn set_angle(_: &mut #sensed, _: usize, _: #f) -> bool {
                    false
                }
            }
        };
    }
}
