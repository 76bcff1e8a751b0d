//! Printing a robot's kinematic plan as Rust: every constant of the plan written as a
//! literal, zero and unit terms dropped, sin/cos of each angle computed once, no loops,
//! no heap, no panicking operation. Nothing here decides an equation: the plan
//! (`wmr_runtime::plan`, made by `wmr_model::plan`) did; each function below prints one
//! generated item or one part of the plan.

use crate::attr::FloatType;
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};
use syn::Visibility;
use wmr_model::Model;
use wmr_runtime::plan::{
    Branch, Condition, Equation, Equations, Flip, Folded, ForwardPlan, Lin, Manoeuvre, Motion,
    MotionDerivative, Omega, Plan, Term, Trig, TrigLin, WheelPlan,
};
use wmr_runtime::{AxleCase, Constraint, LimitKey, RobotType, WheelKind};

/// The printer: the float type and the path to the runtime.
pub(crate) struct Gen {
    float: FloatType,
    f: TokenStream,
    /// What generated code calls: `KRATE::__private`, with KRATE `::wmr` or the
    /// attribute's `crate = "..."`.
    rt: TokenStream,
}

/// A term of a sum: a coefficient times an expression, or a bare constant.
type Term2 = (f64, Option<TokenStream>);

impl Gen {
    pub(crate) fn new(float: FloatType, krate: &TokenStream) -> Self {
        let f = match float {
            FloatType::F64 => quote!(f64),
            FloatType::F32 => quote!(f32),
        };
        Gen { float, f, rt: quote!(#krate::__private) }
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

    /// An `f64` literal (the constants of `RobotInfo` are `f64` whatever the float).
    fn lit64(x: f64) -> TokenStream {
        let l = Literal::f64_suffixed(x.abs());
        if x < 0.0 { quote!(-#l) } else { quote!(#l) }
    }

    /// `sum(c_i * e_i)` with zero terms dropped (the plan zeroed those at rounding
    /// level) and unit coefficients elided.
    fn sum(&self, terms: &[Term2]) -> TokenStream {
        let mut out = TokenStream::new();
        let mut first = true;
        for (c, e) in terms {
            if *c == 0.0 {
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

    /// A linear form of the body velocity (u, v, w).
    fn lin(&self, l: &Lin) -> TokenStream {
        self.sum(&[(l.u, Some(quote!(u))), (l.v, Some(quote!(v))), (l.w, Some(quote!(w)))])
    }

    /// A linear form at the body acceleration (u_dot, v_dot, w_dot), bound to `ud`, `vd`,
    /// `wd`: the form's time derivative.
    fn lin_dot(&self, l: &Lin) -> TokenStream {
        self.sum(&[(l.u, Some(quote!(ud))), (l.v, Some(quote!(vd))), (l.w, Some(quote!(wd)))])
    }

    /// A coefficient k + s sin(beta) + c cos(beta), with (sin, cos) bound to `s`, `c`.
    fn trig(&self, t: &Trig, s: &Ident, c: &Ident) -> Vec<Term2> {
        vec![(t.k, None), (t.s, Some(quote!(#s))), (t.c, Some(quote!(#c)))]
    }

    /// A coefficient times an expression: `(k + s sb + c cb) * x`, the product
    /// distributed over the terms so that no parenthesis is left.
    fn trig_times(&self, t: &Trig, s: &Ident, c: &Ident, x: &TokenStream) -> Vec<Term2> {
        vec![(t.k, Some(quote!(#x))), (t.s, Some(quote!(#s * #x))), (t.c, Some(quote!(#c * #x)))]
    }

    /// A form of (u, v, w) with coefficients in an angle.
    fn trig_lin(&self, l: &TrigLin, s: &Ident, c: &Ident) -> TokenStream {
        self.trig_lin_at(l, s, c, [quote!(u), quote!(v), quote!(w)])
    }

    /// The same form at other arguments (the body acceleration `ud`, `vd`, `wd`).
    fn trig_lin_at(&self, l: &TrigLin, s: &Ident, c: &Ident, x: [TokenStream; 3]) -> TokenStream {
        let mut terms = self.trig_times(&l.u, s, c, &x[0]);
        terms.extend(self.trig_times(&l.v, s, c, &x[1]));
        terms.extend(self.trig_times(&l.w, s, c, &x[2]));
        self.sum(&terms)
    }

    /// A call of a `Float` method.
    fn call(&self, name: &str, args: TokenStream) -> TokenStream {
        let f = &self.f;
        let rt = &self.rt;
        let m = format_ident!("{}", name);
        quote!(<#f as #rt::Float>::#m(#args))
    }

    fn option(&self, x: Option<TokenStream>) -> TokenStream {
        let rt = &self.rt;
        match x {
            Some(t) => quote!(#rt::core::option::Option::Some(#t)),
            None => quote!(#rt::core::option::Option::None),
        }
    }
}

fn robot_type_tokens(g: &Gen, t: RobotType) -> TokenStream {
    let rt = &g.rt;
    let v = format_ident!("Type{}", t.number());
    quote!(#rt::RobotType::#v)
}

fn axle_tokens(g: &Gen, a: AxleCase) -> TokenStream {
    let rt = &g.rt;
    match a {
        AxleCase::NoFixedWheel => quote!(#rt::AxleCase::NoFixedWheel),
        AxleCase::OnAxle => quote!(#rt::AxleCase::OnAxle),
        AxleCase::OffAxle => quote!(#rt::AxleCase::OffAxle),
    }
}

fn kind_variant(k: WheelKind) -> Ident {
    format_ident!(
        "{}",
        match k {
            WheelKind::Fixed => "Fixed",
            WheelKind::Orientable => "Orientable",
            WheelKind::Castor => "Castor",
            WheelKind::Swedish => "Swedish",
        }
    )
}

fn command_type(g: &Gen, k: WheelKind) -> TokenStream {
    let (f, rt) = (&g.f, &g.rt);
    let ty = format_ident!("{}Command", kind_variant(k));
    quote!(#rt::#ty<#f>)
}

fn equation_tokens(g: &Gen, eqs: &[Equation]) -> TokenStream {
    let rt = &g.rt;
    let items = eqs.iter().map(|e| {
        let v = format_ident!("{}", format!("{e:?}"));
        quote!(#rt::Equation::#v)
    });
    quote!(&[#(#items),*])
}

fn tracking_tokens(g: &Gen, plan: &Plan) -> TokenStream {
    let rt = &g.rt;
    let t = plan.tracking;
    let refs = t.references;
    let condition = format_ident!(
        "{}",
        match t.condition {
            Condition::PostureC0 => "PostureC0",
            Condition::PositionC0 => "PositionC0",
            Condition::ChiC0 => "ChiC0",
            Condition::KappaC0 => "KappaC0",
            Condition::PostureC1 => "PostureC1",
            Condition::HeadingAndChiC0 => "HeadingAndChiC0",
        }
    );
    let manoeuvre = format_ident!(
        "{}",
        match t.manoeuvre {
            Manoeuvre::ReorientRobot => "ReorientRobot",
            Manoeuvre::ReorientWheels => "ReorientWheels",
            Manoeuvre::Connect => "Connect",
        }
    );
    quote!(#rt::Tracking {
        references: #refs,
        condition: #rt::Condition::#condition,
        manoeuvre: #rt::Manoeuvre::#manoeuvre,
    })
}

/// The names of the generated types and the wheels' field names.
struct Names {
    ident: Ident,
    cmd: Ident,
    sensed: Ident,
    motors: Ident,
    accels: Ident,
    wheels: Vec<Ident>,
}

/// The items generated for a robot: its command and sensed types, `Commands` and
/// `Robot` impls, and the `include_str!` that rebuilds the crate when the file changes.
pub fn expand_model(
    ident: &Ident,
    vis: &Visibility,
    model: &Model,
    float: FloatType,
    path: &str,
    krate: &TokenStream,
) -> TokenStream {
    let g = Gen::new(float, krate);
    let plan = &model.plan;
    let names = Names {
        ident: ident.clone(),
        cmd: format_ident!("{}Command", ident),
        sensed: format_ident!("{}Sensed", ident),
        motors: format_ident!("{}Motors", ident),
        accels: format_ident!("{}Accelerations", ident),
        wheels: plan.wheels().iter().map(|w| format_ident!("{}", w.name.as_str())).collect(),
    };
    let command = command_struct(&g, plan, &names, vis, path);
    let sensed = sensed_struct(&g, plan, &names, vis);
    let motors = motors_struct(&g, plan, &names, vis);
    let accels = accelerations_struct(&g, plan, &names, vis);
    let sensed_default = sensed_default(&g, plan, &names);
    let commands = commands_impl(&g, plan, &names);
    let accels_impl = accelerations_impl(&g, plan, &names);
    let robot = robot_impl(&g, model, &names);
    let include = quote!(::core::concat!(::core::env!("CARGO_MANIFEST_DIR"), "/", #path));
    quote! {
        #command
        #sensed
        #motors
        #accels
        // Folded constants (pi/2, 1/sqrt 2, ...) and straight-line code trip style lints
        // that are no concern of the user's crate.
        #[allow(clippy::all, clippy::pedantic)]
        const _: () = {
            // Editing the description rebuilds the crate.
            const _: &str = ::core::include_str!(#include);
            #sensed_default
            #commands
            #accels_impl
            #robot
        };
    }
}

/// `<Name>Accelerations`: one `WheelAcceleration` field per wheel, documented with the
/// equations it differentiates.
fn accelerations_struct(g: &Gen, plan: &Plan, n: &Names, vis: &Visibility) -> TokenStream {
    let (f, rt) = (&g.f, &g.rt);
    let fields = plan.wheels().iter().zip(&n.wheels).map(|(w, field)| {
        let what = match w.spec.kind {
            WheelKind::Fixed => "phi_ddot",
            WheelKind::Orientable => "phi_ddot, beta_dot",
            WheelKind::Castor => "phi_ddot, beta_dot, beta_ddot",
            WheelKind::Swedish => "phi_ddot, roller_phi_ddot",
        };
        let doc = format!(
            " Wheel `{}` ({}): {what}, eqs. {} differentiated.",
            w.name,
            w.spec.kind.as_str(),
            Equations(w.equations)
        );
        quote!(#[doc = #doc] pub #field: #rt::WheelAcceleration<#f>)
    });
    let doc = format!(
        " Wheel accelerations of `{}` (the time derivative of its commands), one field per wheel, named as in the file.",
        n.ident
    );
    let accels = &n.accels;
    quote! {
        #[doc = #doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        #vis struct #accels {
            #(#fields,)*
        }
    }
}

/// `impl WheelAccelerations`: access by index.
fn accelerations_impl(g: &Gen, plan: &Plan, n: &Names) -> TokenStream {
    let (f, rt) = (&g.f, &g.rt);
    let get = n
        .wheels
        .iter()
        .zip(plan.wheels())
        .enumerate()
        .map(|(i, (field, _))| quote!(#i => #rt::core::option::Option::Some(self.#field)));
    let accels = &n.accels;
    quote! {
        #[automatically_derived]
        impl #rt::WheelAccelerations<#f> for #accels {
            #[inline]
            fn acceleration(&self, index: usize) -> #rt::core::option::Option<#rt::WheelAcceleration<#f>> {
                match index {
                    #(#get,)*
                    _ => #rt::core::option::Option::None,
                }
            }
        }
    }
}

/// `<Name>Command`: one field per wheel, typed by kind, documented with its equations.
fn command_struct(g: &Gen, plan: &Plan, n: &Names, vis: &Visibility, path: &str) -> TokenStream {
    let fields = plan.wheels().iter().zip(&n.wheels).map(|(w, f)| {
        let ty = command_type(g, w.spec.kind);
        let doc = format!(
            " Wheel `{}` ({}): eqs. {}.",
            w.name,
            w.spec.kind.as_str(),
            Equations(w.equations)
        );
        quote!(#[doc = #doc] pub #f: #ty)
    });
    let doc = format!(
        " Wheel commands of `{}`, one field per wheel of `{path}`, named as in the file.",
        n.ident
    );
    let cmd = &n.cmd;
    quote! {
        #[doc = #doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        #vis struct #cmd {
            #(#fields,)*
        }
    }
}

/// The wheels with a steering angle (orientable and castor), in file order.
fn steerable<'a>(
    plan: &'a Plan,
    n: &'a Names,
) -> impl Iterator<Item = (usize, &'a WheelPlan, &'a Ident)> {
    plan.wheels()
        .iter()
        .zip(&n.wheels)
        .enumerate()
        .filter(|(_, (w, _))| matches!(w.spec.kind, WheelKind::Orientable | WheelKind::Castor))
        .map(|(i, (w, f))| (i, w, f))
}

/// The wheels with a motor or an encoder, in file order.
fn motorized<'a>(plan: &'a Plan, n: &'a Names) -> impl Iterator<Item = (&'a WheelPlan, &'a Ident)> {
    plan.wheels().iter().zip(&n.wheels).filter(|(w, _)| w.actuator.has_motor())
}

/// `<Name>Motors`: motor set-points or encoder readings, one field per wheel with a
/// motor or an encoder, documented with its conversion.
fn motors_struct(g: &Gen, plan: &Plan, n: &Names, vis: &Visibility) -> TokenStream {
    let (f, rt) = (&g.f, &g.rt);
    let fields = motorized(plan, n).map(|(w, field)| {
        let a = &w.actuator;
        let mut parts = Vec::new();
        if a.drive != 0.0 {
            parts.push(format!("drive = {} (phi_dot - {} beta_dot)", a.drive, a.coupling));
        }
        if a.steer != 0.0 {
            parts.push(format!(
                "steer = {} (beta - {} rad), steer_rate = {} beta_dot",
                a.steer, a.zero, a.steer
            ));
        }
        let doc = format!(" Wheel `{}`: {}.", w.name, parts.join("; "));
        quote!(#[doc = #doc] pub #field: #rt::Motor<#f>)
    });
    let doc = format!(
        " Motor set-points or encoder readings of `{}`, in the motors' units (the description's `actuator`).",
        n.ident
    );
    let motors = &n.motors;
    let actuators = format_ident!("{}Actuators", n.ident);
    let alias = format!(" The actuators' values of `{}`: [`{}`].", n.ident, motors);
    quote! {
        #[doc = #doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        #vis struct #motors {
            #(#fields,)*
        }

        #[doc = #alias]
        #[allow(dead_code)]
        #vis type #actuators = #motors;
    }
}

/// The body of `to_motors`: the conversions with their constants folded.
fn to_motors_body(g: &Gen, plan: &Plan, n: &Names) -> TokenStream {
    let rt = &g.rt;
    let motors = &n.motors;
    let z = g.lit(0.0);
    let fields = motorized(plan, n).map(|(w, field)| {
        let a = &w.actuator;
        // A castor's command carries its steering rate; others take the given one.
        let rate = match w.spec.kind {
            WheelKind::Castor => quote!(command.#field.beta_dot),
            _ => quote!(steering_rates.#field),
        };
        let drive = if a.drive != 0.0 {
            g.sum(&[
                (a.drive, Some(quote!(command.#field.phi_dot))),
                (-a.drive * a.coupling, Some(rate.clone())),
            ])
        } else {
            z.clone()
        };
        let (steer, steer_rate) = if a.steer != 0.0 {
            (
                g.sum(&[(a.steer, Some(quote!(command.#field.beta))), (-a.steer * a.zero, None)]),
                g.sum(&[(a.steer, Some(rate))]),
            )
        } else {
            (z.clone(), z.clone())
        };
        quote!(#field: #rt::Motor { drive: #drive, steer: #steer, steer_rate: #steer_rate })
    });
    quote!(#motors { #(#fields,)* })
}

/// The body of `from_encoders`: the inverse conversions, constants folded.
fn from_encoders_body(g: &Gen, plan: &Plan, n: &Names) -> TokenStream {
    let rt = &g.rt;
    let cmd = &n.cmd;
    let z = g.lit(0.0);
    let fields = plan.wheels().iter().zip(&n.wheels).map(|(w, field)| {
        let a = &w.actuator;
        let e = quote!(encoders.#field);
        let (beta, rate) = if a.steer != 0.0 {
            (
                g.sum(&[(a.zero, None), (1.0 / a.steer, Some(quote!(#e.steer)))]),
                g.sum(&[(1.0 / a.steer, Some(quote!(#e.steer_rate)))]),
            )
        } else {
            (g.lit(w.spec.initial_angle), z.clone())
        };
        let phi = if a.drive != 0.0 {
            let mut terms = vec![(1.0 / a.drive, Some(quote!(#e.drive)))];
            if a.steer != 0.0 {
                terms.push((a.coupling / a.steer, Some(quote!(#e.steer_rate))));
            }
            g.sum(&terms)
        } else {
            z.clone()
        };
        let value = match w.spec.kind {
            WheelKind::Fixed => quote!(#rt::FixedCommand { phi_dot: #phi }),
            WheelKind::Swedish => quote!(#rt::SwedishCommand { phi_dot: #phi, roller_phi_dot: #z }),
            WheelKind::Orientable => {
                quote!(#rt::OrientableCommand { beta: #beta, phi_dot: #phi, reorient: false })
            }
            WheelKind::Castor => {
                quote!(#rt::CastorCommand { beta: #beta, beta_dot: #rate, phi_dot: #phi })
            }
        };
        quote!(#field: #value)
    });
    quote!(#cmd { #(#fields,)* })
}

/// `<Name>Sensed`: one angle per orientable or castor wheel.
fn sensed_struct(g: &Gen, plan: &Plan, n: &Names, vis: &Visibility) -> TokenStream {
    let f = &g.f;
    let fields = steerable(plan, n).map(|(_, w, field)| {
        let doc = match w.spec.kind {
            WheelKind::Castor => format!(" Sensed steering angle of castor `{}` (rad).", w.name),
            _ => format!(" Previous steering angle of `{}` (rad), held at standstill.", w.name),
        };
        quote!(#[doc = #doc] pub #field: #f)
    });
    let doc = format!(
        " Sensed castor angles and previous steering angles of `{}`; `Default` is the file's initial angles.",
        n.ident
    );
    let sensed = &n.sensed;
    quote! {
        #[doc = #doc]
        #[derive(Clone, Copy, Debug, PartialEq)]
        #vis struct #sensed {
            #(#fields,)*
        }
    }
}

fn sensed_default(g: &Gen, plan: &Plan, n: &Names) -> TokenStream {
    let values = steerable(plan, n).map(|(_, w, field)| {
        let l = g.lit(w.spec.initial_angle);
        quote!(#field: #l)
    });
    let sensed = &n.sensed;
    quote! {
        impl ::core::default::Default for #sensed {
            #[inline]
            fn default() -> Self {
                Self { #(#values,)* }
            }
        }
    }
}

/// `impl Commands`: the wheel table and access by index.
fn commands_impl(g: &Gen, plan: &Plan, n: &Names) -> TokenStream {
    let (f, rt) = (&g.f, &g.rt);
    let infos = plan.wheels().iter().map(|w| {
        let name = w.name.as_str();
        let kind = kind_variant(w.spec.kind);
        let (driven, steered) = (w.spec.driven, w.spec.steered);
        let range = g.option(w.spec.steering_range.map(|(lo, hi)| {
            let (lo, hi) = (Gen::lit64(lo), Gen::lit64(hi));
            quote!((#lo, #hi))
        }));
        let initial = Gen::lit64(w.spec.initial_angle);
        let (x, y) = (Gen::lit64(w.spec.position.0), Gen::lit64(w.spec.position.1));
        let eqs = equation_tokens(g, w.equations);
        let a = &w.actuator;
        let (ad, ac, ast, az) =
            (Gen::lit64(a.drive), Gen::lit64(a.coupling), Gen::lit64(a.steer), Gen::lit64(a.zero));
        quote!(#rt::WheelInfo {
            name: #name,
            kind: #rt::WheelKind::#kind,
            equations: #eqs,
            driven: #driven,
            steered: #steered,
            steering_range: #range,
            initial_angle: #initial,
            position: (#x, #y),
            actuator: #rt::ActuatorPlan { drive: #ad, coupling: #ac, steer: #ast, zero: #az },
        })
    });
    let get = n.wheels.iter().zip(plan.wheels()).enumerate().map(|(i, (field, w))| {
        let variant = kind_variant(w.spec.kind);
        quote!(#i => #rt::core::option::Option::Some(#rt::WheelCommand::#variant(self.#field)))
    });
    let set = n.wheels.iter().zip(plan.wheels()).enumerate().map(|(i, (field, w))| {
        let variant = kind_variant(w.spec.kind);
        quote!((#i, #rt::WheelCommand::#variant(c)) => { self.#field = c; true })
    });
    let cmd = &n.cmd;
    quote! {
        #[automatically_derived]
        impl #rt::Commands<#f> for #cmd {
            const WHEELS: &'static [#rt::WheelInfo] = &[#(#infos),*];
            #[inline]
            fn wheel(&self, index: usize) -> #rt::core::option::Option<#rt::WheelCommand<#f>> {
                match index {
                    #(#get,)*
                    _ => #rt::core::option::Option::None,
                }
            }
            #[inline]
            fn set_wheel(&mut self, index: usize, command: #rt::WheelCommand<#f>) -> bool {
                match (index, command) {
                    #(#set)*
                    _ => false,
                }
            }
        }
    }
}

/// `impl Robot`: the robot's constants, inverse and forward kinematics.
fn robot_impl(g: &Gen, model: &Model, n: &Names) -> TokenStream {
    let (f, rt) = (&g.f, &g.rt);
    let plan = &model.plan;
    let (ident, cmd, sensed, motors, accels) = (&n.ident, &n.cmd, &n.sensed, &n.motors, &n.accels);
    let to_motors = to_motors_body(g, plan, n);
    let from_encoders = from_encoders_body(g, plan, n);
    let doc = robot_doc(model);
    let name = &model.description.name;
    let type_tokens = robot_type_tokens(g, plan.robot_type);
    let axle = axle_tokens(g, plan.axle);
    let tracking = tracking_tokens(g, plan);
    let rolling = g.option(plan.rolling_direction.map(Gen::lit64));
    let scale = Gen::lit64(plan.scale);
    let limits = limits_tokens(g, plan);
    let flip_tokens = match plan.flip {
        Flip::PerWheel => quote!(#rt::Flip::PerWheel),
        Flip::Robot => quote!(#rt::Flip::Robot),
    };
    let inverse = inverse_body(g, plan, n);
    let inverse_doc = inverse_doc(plan);
    let acceleration = acceleration_body(g, plan, n);
    let acceleration_doc = acceleration_doc(plan);
    let forward = forward_body(g, &plan.forward, plan, n);
    let remember = steerable(plan, n)
        .filter(|(_, w, _)| w.spec.kind == WheelKind::Orientable)
        .map(|(_, _, field)| quote!(sensed.#field = command.#field.beta;));
    let set_arms =
        steerable(plan, n).map(|(i, _, field)| quote!(#i => { sensed.#field = angle; true }));
    quote! {
        #[doc = #doc]
        #[automatically_derived]
        impl #rt::Robot for #ident {
            type Float = #f;
            type Command = #cmd;
            type Sensed = #sensed;
            type Motors = #motors;
            type Accelerations = #accels;
            const INFO: #rt::RobotInfo = #rt::RobotInfo {
                name: #name,
                robot_type: #type_tokens,
                axle: #axle,
                tracking: #tracking,
                wheels: <#cmd as #rt::Commands<#f>>::WHEELS,
                rolling_direction: #rolling,
                scale: #scale,
                limits: #limits,
                flip: #flip_tokens,
            };

            #[doc = #inverse_doc]
            #[inline]
            fn inverse(
                posture: &#rt::Posture<#f>,
                velocity: &#rt::Velocity<#f>,
                sensed: &#sensed,
            ) -> #rt::core::result::Result<#rt::Solution<#cmd, #f>, #rt::IkError> {
                #inverse
            }

            #[doc = #acceleration_doc]
            #[inline]
            fn inverse_acceleration(
                posture: &#rt::Posture<#f>,
                velocity: &#rt::Velocity<#f>,
                acceleration: &#rt::Acceleration<#f>,
                sensed: &#sensed,
            ) -> #rt::core::result::Result<#rt::AccelerationSolution<#cmd, #accels, #f>, #rt::IkError> {
                #acceleration
            }

            /// Odometry: least squares over every read no-slip row (eqs. 1-3), inside
            /// the velocities the fixed wheels allow, folded to constants where the
            /// geometry allows it.
            #[inline]
            fn forward(
                theta: #f,
                readings: &#cmd,
            ) -> #rt::core::result::Result<#rt::Odometry<#f>, #rt::FkError> {
                #forward
            }

            #[inline]
            #[allow(unused_variables)]
            fn to_motors(command: &#cmd, steering_rates: &#sensed) -> #motors {
                #to_motors
            }

            #[inline]
            #[allow(unused_variables)]
            fn from_encoders(encoders: &#motors) -> #cmd {
                #from_encoders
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
    }
}

/// The limits, one field per key of the runtime's table.
fn limits_tokens(g: &Gen, plan: &Plan) -> TokenStream {
    let rt = &g.rt;
    let fields = LimitKey::ALL.iter().map(|&k| {
        let field = format_ident!("{}", k.name());
        let value = g.option(plan.limits.get(k).map(Gen::lit64));
        quote!(#field: #value)
    });
    quote!(#rt::Limits { #(#fields,)* })
}

/// The docs of `inverse`: which equation gives what, in order.
fn inverse_doc(plan: &Plan) -> String {
    let mut s = String::from(" Inverse kinematics: the velocity in R (eq. 4)");
    match plan.omega {
        Omega::Completed { constraint, .. } => {
            s.push_str(&format!(", omega from the sliding constraint of {constraint} (eq. 12)"))
        }
        Omega::OnAxle { constraint, .. } => {
            s.push_str(&format!(", no velocity along the axle of {constraint} (eq. 11)"))
        }
        Omega::Given => {}
    }
    s.push_str(", then per wheel:");
    for w in plan.wheels() {
        s.push_str(&format!(" `{}` {};", w.name, Equations(w.equations)));
    }
    s.pop();
    s.push('.');
    s
}

/// The code that binds `w` (eqs. 11, 12, or given).
fn omega_code(g: &Gen, plan: &Plan) -> TokenStream {
    let rt = &g.rt;
    let t = robot_type_tokens(g, plan.robot_type);
    let axle = axle_tokens(g, plan.axle);
    let given = quote! {
        let w = match velocity.omega {
            #rt::core::option::Option::Some(w) => w,
            #rt::core::option::Option::None => {
                return #rt::core::result::Result::Err(#rt::IkError::MissingOmega(
                    #rt::missing_omega_message(#t, #axle),
                ));
            }
        };
    };
    let abs_uv = {
        let (au, av) = (g.call("abs", quote!(u)), g.call("abs", quote!(v)));
        quote!((#au + #av))
    };
    match plan.omega {
        Omega::Completed { constraint, form, inv_scale } => {
            let required = g.lin(&form);
            let constraint = constraint_tokens(g, constraint);
            let inv_scale = g.lit(inv_scale);
            quote! {
                // Eq. (12): the fixed wheels fix omega; a given one must agree.
                let w = #required;
                if let #rt::core::option::Option::Some(given) = velocity.omega {
                    const CONSTRAINT: #rt::Constraint = #constraint;
                    #rt::check_omega(CONSTRAINT, #rt::core::option::Option::Some(given), w, #abs_uv * #inv_scale)?;
                }
            }
        }
        Omega::OnAxle { constraint, lateral } => {
            let lateral = g.lin(&lateral);
            let constraint = constraint_tokens(g, constraint);
            quote! {
                // Eq. (11): no velocity along the fixed axle at the origin.
                const CONSTRAINT: #rt::Constraint = #constraint;
                #rt::check_lateral(CONSTRAINT, #lateral, #abs_uv)?;
                #given
            }
        }
        Omega::Given => given,
    }
}

/// A constraint as a constant expression.
fn constraint_tokens(g: &Gen, c: Constraint) -> TokenStream {
    let rt = &g.rt;
    match c {
        Constraint::Wheel(name) => {
            let name = name.as_str();
            quote!(#rt::Constraint::Wheel(#rt::WheelName::new(#name)))
        }
        Constraint::SkidAxle => quote!(#rt::Constraint::SkidAxle),
    }
}

/// One wheel's command expression.
fn motion_code(g: &Gen, w: &WheelPlan, field: &Ident) -> TokenStream {
    let rt = &g.rt;
    match &w.motion {
        Motion::Fixed { phi } => {
            let phi = g.lin(phi);
            quote!(#rt::FixedCommand { phi_dot: #phi })
        }
        Motion::Swedish { forms } => {
            let (phi, roller) = (g.lin(&forms.form(0)), g.lin(&forms.form(1)));
            quote!(#rt::SwedishCommand { phi_dot: #phi, roller_phi_dot: #roller })
        }
        Motion::Orientable { forms, inv_radius, branch } => {
            let (a, b, inv_r) = (g.lin(&forms.form(0)), g.lin(&forms.form(1)), g.lit(*inv_radius));
            let prev = quote!(sensed.#field);
            let choose = match *branch {
                Branch::Free => quote!(#rt::steer_free(a, b, #inv_r, #prev)),
                Branch::TwoQuadrant => quote!(#rt::steer_two_quadrant(a, b, #inv_r, #prev)),
                Branch::Narrow { lo, hi, mid, sin_mid, cos_mid } => {
                    let (lo, hi, mid, sm, cm) =
                        (g.lit(lo), g.lit(hi), g.lit(mid), g.lit(sin_mid), g.lit(cos_mid));
                    quote!(#rt::steer_narrow(a, b, #inv_r, #mid, (#sm, #cm), #lo, #hi, #prev))
                }
                Branch::Wide { lo, hi } => {
                    let (lo, hi) = (g.lit(lo), g.lit(hi));
                    quote!(#rt::steer_wide(a, b, #inv_r, (#lo, #hi), #prev))
                }
            };
            quote!({
                // Eq. (7): the contact point moves at (-a, b) in R.
                let a = #a;
                let b = #b;
                #choose
            })
        }
        Motion::Castor { beta_dot, phi } => {
            let (s, c) = (format_ident!("sb"), format_ident!("cb"));
            let sin_cos = g.call("sin_cos", quote!(beta));
            let (beta_dot, phi) = (g.trig_lin(beta_dot, &s, &c), g.trig_lin(phi, &s, &c));
            quote!({
                let beta = sensed.#field;
                let (sb, cb) = #sin_cos;
                #rt::CastorCommand { beta, beta_dot: #beta_dot, phi_dot: #phi }
            })
        }
    }
}

/// The velocity level's statements, shared by `inverse` and `inverse_acceleration`:
/// they bind `u`, `v` (eq. 4), `w` (eqs. 11, 12, or given) and `command` (each wheel's
/// equation, then the robot's flip decision where the plan makes one), after the
/// finiteness test. `sin_cos`: the tokens of (sin, cos) of the heading.
fn velocity_code(g: &Gen, plan: &Plan, n: &Names, sin_cos: &TokenStream) -> TokenStream {
    let rt = &g.rt;
    let cmd = &n.cmd;
    let omega = omega_code(g, plan);
    // Wheels that call libm (steered: atan, sin_cos) first, the linear ones after, so
    // that fewer values live across the calls: a struct literal evaluates its fields in
    // the order written.
    let mut order: Vec<usize> = (0..plan.wheels().len()).collect();
    order.sort_by_key(|&i| {
        !matches!(plan.wheels()[i].spec.kind, WheelKind::Orientable | WheelKind::Castor)
    });
    let fields = order.iter().map(|&i| {
        let field = &n.wheels[i];
        let body = motion_code(g, &plan.wheels()[i], field);
        quote!(#field: #body)
    });
    // One finiteness test for every input and output: NaN and infinities propagate
    // through the sum. u covers theta, vx and vy (a non-finite one makes u NaN or
    // infinite, whatever the heading), w a given omega (one the fixed wheels complete
    // comes from u); x, y and the sensed angles may reach no output, so they are added.
    let sensed_terms: Vec<TokenStream> =
        steerable(plan, n).map(|(_, _, field)| quote!(sensed.#field)).collect();
    let outputs = plan.wheels().iter().zip(&n.wheels).flat_map(|(w, field)| {
        let parts: &[&str] = match w.spec.kind {
            WheelKind::Fixed => &["phi_dot"],
            WheelKind::Orientable => &["phi_dot", "beta"],
            WheelKind::Castor => &["phi_dot", "beta_dot"],
            WheelKind::Swedish => &["phi_dot", "roller_phi_dot"],
        };
        parts.iter().map(move |p| {
            let p = format_ident!("{}", p);
            quote!(command.#field.#p)
        })
    });
    let w_term = match plan.omega {
        Omega::Completed { .. } => None,
        _ => Some(quote!(w)),
    };
    let all: Vec<TokenStream> = [quote!(posture.x), quote!(posture.y), quote!(u)]
        .into_iter()
        .chain(w_term)
        .chain(sensed_terms.iter().cloned())
        .chain(outputs)
        .collect();
    let all_finite = g.call("is_finite", quote!(#(#all)+*));
    let sensed_finite = if sensed_terms.is_empty() {
        quote!(true)
    } else {
        g.call("is_finite", quote!(#(#sensed_terms)+*))
    };
    let flip = flip_code(g, plan, n);
    let binding = if flip.is_empty() { quote!(let command) } else { quote!(let mut command) };
    quote! {
        // Eq. (4): the velocity in R.
        let (u, v) = #rt::to_robot(#sin_cos, velocity.vx, velocity.vy);
        #omega
        #binding = #cmd { #(#fields,)* };
        // The slow path names the culprit.
        if !#all_finite {
            return #rt::core::result::Result::Err(#rt::non_finite(posture, velocity, #sensed_finite));
        }
        #flip
    }
}

/// The robot's flip decision over the wheels that may flip (the plan's `Flip::Robot`),
/// or nothing.
fn flip_code(g: &Gen, plan: &Plan, n: &Names) -> TokenStream {
    let rt = &g.rt;
    if plan.flip != Flip::Robot {
        return TokenStream::new();
    }
    let mut fields = Vec::new();
    let mut ranges = Vec::new();
    for (w, field) in plan.wheels().iter().zip(&n.wheels) {
        if let Motion::Orientable { branch, .. } = w.motion
            && branch.may_flip()
        {
            fields.push(field.clone());
            ranges.push(g.option(branch.range().map(|(lo, hi)| {
                let (lo, hi) = (g.lit(lo), g.lit(hi));
                quote!((#lo, #hi))
            })));
        }
    }
    quote! {
        // One flip decision for the robot (allwpilib #5313): undecided wheels near a
        // quarter turn all turn the same way.
        {
            let mut steered = [#(command.#fields),*];
            #rt::flip_robot(&mut steered, &[#(sensed.#fields),*], &[#(#ranges),*]);
            [#(command.#fields),*] = steered;
        }
    }
}

/// The body of `inverse`.
fn inverse_body(g: &Gen, plan: &Plan, n: &Names) -> TokenStream {
    let rt = &g.rt;
    let sin_cos = g.call("sin_cos", quote!(posture.theta));
    let velocity = velocity_code(g, plan, n, &sin_cos);
    quote! {
        #velocity
        #rt::core::result::Result::Ok(#rt::Solution {
            velocity: #rt::Rates { vx: velocity.vx, vy: velocity.vy, omega: w },
            command,
        })
    }
}

/// The docs of `inverse_acceleration`.
fn acceleration_doc(plan: &Plan) -> String {
    let mut s = String::from(
        " Acceleration-level inverse kinematics: `inverse`'s commands, and the time derivative of each: eq. (4) differentiated for the body acceleration",
    );
    match plan.omega {
        Omega::Completed { constraint, .. } => s.push_str(&format!(
            ", alpha from the sliding constraint of {constraint} (eq. 12 differentiated)"
        )),
        Omega::OnAxle { constraint, .. } => s.push_str(&format!(
            ", the velocity kept along the axle of {constraint} (eq. 11 differentiated)"
        )),
        Omega::Given => {}
    }
    s.push_str(", then per wheel:");
    for w in plan.wheels() {
        s.push_str(&format!(" `{}` {} differentiated;", w.name, Equations(w.equations)));
    }
    s.pop();
    s.push('.');
    s
}

/// The code that binds `wd` (alpha: eqs. 11, 12 differentiated, or given).
fn alpha_code(g: &Gen, plan: &Plan) -> TokenStream {
    let rt = &g.rt;
    let t = robot_type_tokens(g, plan.robot_type);
    let axle = axle_tokens(g, plan.axle);
    let given = quote! {
        let wd = match acceleration.alpha {
            #rt::core::option::Option::Some(wd) => wd,
            #rt::core::option::Option::None => {
                return #rt::core::result::Result::Err(#rt::IkError::MissingAlpha(
                    #rt::missing_alpha_message(#t, #axle),
                ));
            }
        };
    };
    // The size of (u_dot, v_dot)'s parts, for the tolerances (as the evaluator's).
    let size = {
        let abs = |x: TokenStream| g.call("abs", x);
        let (aud, avd, aw, au, av) =
            (abs(quote!(ud)), abs(quote!(vd)), abs(quote!(w)), abs(quote!(u)), abs(quote!(v)));
        quote!((#aud + #avd + #aw * (#au + #av)))
    };
    match plan.omega {
        Omega::Completed { constraint, form, inv_scale } => {
            let required = g.lin_dot(&form);
            let constraint = constraint_tokens(g, constraint);
            let inv_scale = g.lit(inv_scale);
            quote! {
                // Eq. (12) differentiated: the fixed wheels fix alpha; a given one must agree.
                let wd = #required;
                if let #rt::core::option::Option::Some(given) = acceleration.alpha {
                    const CONSTRAINT: #rt::Constraint = #constraint;
                    #rt::check_alpha(CONSTRAINT, #rt::core::option::Option::Some(given), wd, #size * #inv_scale)?;
                }
            }
        }
        Omega::OnAxle { constraint, lateral } => {
            let lateral = g.lin_dot(&lateral);
            let constraint = constraint_tokens(g, constraint);
            quote! {
                // Eq. (11) differentiated: the velocity stays along the fixed axle's
                // rolling direction.
                {
                    const CONSTRAINT: #rt::Constraint = #constraint;
                    #rt::check_lateral_acceleration(CONSTRAINT, #lateral, #size)?;
                }
                #given
            }
        }
        Omega::Given => given,
    }
}

/// One wheel's acceleration expression (the plan's `MotionDerivative`).
fn acceleration_code(g: &Gen, w: &WheelPlan, field: &Ident) -> TokenStream {
    let rt = &g.rt;
    let z = g.lit(0.0);
    match &w.derivative {
        MotionDerivative::Fixed { phi } => {
            let phi = g.lin_dot(phi);
            quote!(#rt::WheelAcceleration { phi_ddot: #phi, beta_dot: #z, beta_ddot: #z, roller_phi_ddot: #z })
        }
        MotionDerivative::Swedish { phi, roller } => {
            let (phi, roller) = (g.lin_dot(phi), g.lin_dot(roller));
            quote!(#rt::WheelAcceleration { phi_ddot: #phi, beta_dot: #z, beta_ddot: #z, roller_phi_ddot: #roller })
        }
        MotionDerivative::Orientable { a, b, inv_radius, mid } => {
            let (a0, b0, a1, b1) = (g.lin(a), g.lin(b), g.lin_dot(a), g.lin_dot(b));
            let (inv_r, mid) = (g.lit(*inv_radius), g.lit(*mid));
            quote!(#rt::steer_acceleration((#a0, #b0), (#a1, #b1), #inv_r, #mid, &command.#field))
        }
        MotionDerivative::Castor { beta_dot, beta_dot_beta, phi, phi_beta } => {
            let (s, c) = (format_ident!("sb"), format_ident!("cb"));
            let sin_cos = g.call("sin_cos", quote!(command.#field.beta));
            let at = || [quote!(ud), quote!(vd), quote!(wd)];
            let (bb, b1) =
                (g.trig_lin(beta_dot_beta, &s, &c), g.trig_lin_at(beta_dot, &s, &c, at()));
            let (pb, p1) = (g.trig_lin(phi_beta, &s, &c), g.trig_lin_at(phi, &s, &c, at()));
            quote!({
                // Eqs. (17), (18) differentiated along the castor's own swing.
                let (sb, cb) = #sin_cos;
                let rate = command.#field.beta_dot;
                #rt::WheelAcceleration {
                    phi_ddot: (#pb) * rate + #p1,
                    beta_dot: rate,
                    beta_ddot: (#bb) * rate + #b1,
                    roller_phi_ddot: #z,
                }
            })
        }
    }
}

/// The body of `inverse_acceleration`.
fn acceleration_body(g: &Gen, plan: &Plan, n: &Names) -> TokenStream {
    let rt = &g.rt;
    let accels = &n.accels;
    let sin_cos = g.call("sin_cos", quote!(posture.theta));
    let velocity = velocity_code(g, plan, n, &quote!(theta_sc));
    let alpha = alpha_code(g, plan);
    let fields = plan.wheels().iter().zip(&n.wheels).map(|(w, field)| {
        let body = acceleration_code(g, w, field);
        quote!(#field: #body)
    });
    // One finiteness test: u_dot and v_dot carry ax and ay, w_dot a given alpha.
    let wd_term = match plan.omega {
        Omega::Completed { .. } => None,
        _ => Some(quote!(wd)),
    };
    let outputs = plan.wheels().iter().zip(&n.wheels).flat_map(|(w, field)| {
        let parts: &[&str] = match w.spec.kind {
            WheelKind::Fixed => &["phi_ddot"],
            WheelKind::Orientable => &["phi_ddot", "beta_dot"],
            WheelKind::Castor => &["phi_ddot", "beta_ddot"],
            WheelKind::Swedish => &["phi_ddot", "roller_phi_ddot"],
        };
        parts.iter().map(move |p| {
            let p = format_ident!("{}", p);
            quote!(accelerations.#field.#p)
        })
    });
    let all: Vec<TokenStream> =
        [quote!(ud), quote!(vd)].into_iter().chain(wd_term).chain(outputs).collect();
    let all_finite = g.call("is_finite", quote!(#(#all)+*));
    quote! {
        let theta_sc = #sin_cos;
        #velocity
        // Eq. (4) differentiated: the body acceleration.
        let (ud, vd) = #rt::body_acceleration(theta_sc, acceleration.ax, acceleration.ay, u, v, w);
        #alpha
        let accelerations = #accels { #(#fields,)* };
        if !#all_finite {
            return #rt::core::result::Result::Err(#rt::non_finite_acceleration(acceleration));
        }
        #rt::core::result::Result::Ok(#rt::AccelerationSolution {
            velocity: #rt::Rates { vx: velocity.vx, vy: velocity.vy, omega: w },
            acceleration: #rt::RobotAcceleration { ax: acceleration.ax, ay: acceleration.ay, alpha: wd },
            command,
            accelerations,
        })
    }
}

/// The body of `forward`: the plan's folded least squares, or its rows solved by the
/// runtime's least squares.
fn forward_body(g: &Gen, fw: &ForwardPlan, plan: &Plan, n: &Names) -> TokenStream {
    let rt = &g.rt;
    let wheels = plan.wheels();
    // What every robot reads: driven wheels' rates, steering angles, steered castors'
    // rates.
    let mut checks: Vec<TokenStream> = Vec::new();
    for (w, field) in wheels.iter().zip(&n.wheels) {
        if w.spec.driven {
            checks.push(quote!(readings.#field.phi_dot));
        }
        if matches!(w.spec.kind, WheelKind::Orientable | WheelKind::Castor) {
            checks.push(quote!(readings.#field.beta));
        }
        if w.spec.kind == WheelKind::Castor && w.spec.steered {
            checks.push(quote!(readings.#field.beta_dot));
        }
    }
    let theta_ok = g.call("is_finite", quote!(theta));
    let inputs_ok = g.call("is_finite", quote!(theta #(+ #checks)*));
    let each_ok: Vec<TokenStream> = checks.iter().map(|x| g.call("is_finite", x.clone())).collect();
    let readings_check = if each_ok.is_empty() {
        quote!()
    } else {
        quote! {
            if !(#(#each_ok)&&*) {
                return #rt::core::result::Result::Err(#rt::FkError::NonFinite("a wheel reading"));
            }
        }
    };
    let angle = |i: usize| (format_ident!("s_{}", n.wheels[i]), format_ident!("c_{}", n.wheels[i]));
    let mut uses_angle = vec![false; wheels.len()];
    let solve = match &fw.folded {
        Some(folded) => {
            for t in &folded.terms[..usize::from(folded.n_terms)] {
                if matches!(t, Term::SinPhi(_) | Term::CosPhi(_)) {
                    uses_angle[t.wheel()] = true;
                }
            }
            folded_code(g, folded, n)
        }
        None => rows_code(g, fw, plan, n, &mut uses_angle),
    };
    let prelude = uses_angle.iter().enumerate().filter(|(_, u)| **u).map(|(i, _)| {
        let (s, c) = angle(i);
        let field = &n.wheels[i];
        let sin_cos = g.call("sin_cos", quote!(readings.#field.beta));
        quote!(let (#s, #c) = #sin_cos;)
    });
    let sin_cos_t = g.call("sin_cos", quote!(theta));
    let odometry_ok = g.call("is_finite", quote!(vx + vy + w + residual));
    quote! {
        // One finiteness test on a sum (NaN and infinities propagate); only where it
        // fails (or huge finite readings overflowed it) is each one tested.
        if !#inputs_ok {
            if !#theta_ok {
                return #rt::core::result::Result::Err(#rt::FkError::NonFinite("heading theta"));
            }
            #readings_check
        }
        #(#prelude)*
        #solve
        let (vx, vy) = #rt::to_global(#sin_cos_t, u, v);
        // Finite readings can still overflow the sums (the model tests the same).
        if !#odometry_ok {
            return #rt::core::result::Result::Err(#rt::FkError::NonFinite(#rt::READINGS_TOO_LARGE));
        }
        #rt::core::result::Result::Ok(#rt::Odometry {
            velocity: #rt::Rates { vx, vy, omega: w },
            residual,
        })
    }
}

/// A reading term as an expression.
fn term_expr(t: Term, n: &Names) -> TokenStream {
    let field = &n.wheels[t.wheel()];
    let (s, c) = (format_ident!("s_{}", field), format_ident!("c_{}", field));
    match t {
        Term::Phi(_) => quote!(readings.#field.phi_dot),
        Term::SinPhi(_) => quote!(#s * readings.#field.phi_dot),
        Term::CosPhi(_) => quote!(#c * readings.#field.phi_dot),
    }
}

/// (u, v, w) and the residual as constant combinations of the reading terms.
fn folded_code(g: &Gen, folded: &Folded, n: &Names) -> TokenStream {
    let rt = &g.rt;
    let nt = usize::from(folded.n_terms);
    let terms: Vec<TokenStream> = folded.terms[..nt].iter().map(|&t| term_expr(t, n)).collect();
    let combine = |row: &[f64]| {
        let parts: Vec<Term2> =
            row[..nt].iter().zip(&terms).map(|(c, t)| (*c, Some(t.clone()))).collect();
        g.sum(&parts)
    };
    let (u, v, w) = (combine(&folded.row(0)), combine(&folded.row(1)), combine(&folded.row(2)));
    let nr = usize::from(folded.n_residual);
    let names: Vec<Ident> = (0..nr).map(|i| format_ident!("r_{}", i)).collect();
    let residuals = (0..nr).map(|i| combine(&folded.row(3 + i)));
    let residual = if nr == 0 {
        g.lit(0.0)
    } else {
        // The runtime's norm rescales where the squares overflow (huge finite readings).
        quote!(#rt::norm(&[#(#names),*]))
    };
    quote! {
        // The folded least squares: (u, v, w) and an orthonormal projection of the
        // no-slip residual, constant combinations of the readings.
        let u = #u;
        let v = #v;
        let w = #w;
        #(let #names = #residuals;)*
        let residual = #residual;
    }
}

/// The rows the usual readings select, solved by the runtime's least squares.
fn rows_code(
    g: &Gen,
    fw: &ForwardPlan,
    plan: &Plan,
    n: &Names,
    uses_angle: &mut [bool],
) -> TokenStream {
    let (f, rt) = (&g.f, &g.rt);
    let wheels = plan.wheels();
    let dof = usize::from(fw.dof);
    let mut rows: Vec<TokenStream> = Vec::new();
    let mut rhs: Vec<TokenStream> = Vec::new();
    for row in &fw.rows[..usize::from(fw.n_rows)] {
        let i = usize::from(row.wheel);
        let w = &wheels[i];
        let beta_dot = w.spec.kind == WheelKind::Castor && w.spec.steered;
        if !row.needs.met(w.spec.driven, beta_dot) {
            continue;
        }
        let field = &n.wheels[i];
        let (s, c) = (format_ident!("s_{}", field), format_ident!("c_{}", field));
        if row.coef.iter().any(|t| !t.is_constant()) {
            uses_angle[i] = true;
        }
        let coefs = row.coef.iter().map(|t| g.sum(&g.trig(t, &s, &c)));
        rows.push(quote!([#(#coefs),*]));
        rhs.push(g.sum(&[
            (row.phi, Some(quote!(readings.#field.phi_dot))),
            (row.beta_dot, Some(quote!(readings.#field.beta_dot))),
        ]));
    }
    let k = rows.len();
    let unknowns = (0..3).map(|j| {
        if j < dof {
            let z = format_ident!("z{}", j);
            quote!(#z)
        } else {
            quote!(_)
        }
    });
    let basis = |part: fn(&Lin) -> f64| {
        let terms: Vec<Term2> = fw.basis[..dof]
            .iter()
            .enumerate()
            .map(|(j, b)| {
                let z = format_ident!("z{}", j);
                (part(b), Some(quote!(#z)))
            })
            .collect();
        g.sum(&terms)
    };
    let (u, v, w) = (basis(|b| b.u), basis(|b| b.v), basis(|b| b.w));
    quote! {
        // Least squares over the unknowns z of the velocities the robot can have.
        let mut rows: [[#f; 3]; #k] = [#(#rows),*];
        let mut rhs: [#f; #k] = [#(#rhs),*];
        let ([#(#unknowns),*], residual) = #rt::least_squares_in(&mut rows, &mut rhs, #dof)?;
        let u = #u;
        let v = #v;
        let w = #w;
    }
}

/// The rustdoc of the `Robot` impl: the classification and the wheels.
fn robot_doc(model: &Model) -> String {
    let d = &model.description;
    let plan = &model.plan;
    let t = plan.robot_type;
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
    s.push_str(match plan.axle {
        AxleCase::NoFixedWheel => "no fixed wheel.",
        AxleCase::OnAxle => "origin of R on the fixed wheels' axle (omega must be given, eq. 11).",
        AxleCase::OffAxle => "origin of R off the fixed wheels' axle (omega completed by eq. 12).",
    });
    s.push_str(&format!(
        "\n The planner gives {}; Table 4: {}.\n\n | wheel | kind | x (m) | y (m) | driven | steered | equations |\n |---|---|---|---|---|---|---|\n",
        plan.tracking.references().join(", "),
        plan.tracking
    ));
    for w in plan.wheels() {
        s.push_str(&format!(
            " | `{}` | {} | {} | {} | {} | {} | {} |\n",
            w.name,
            w.spec.kind.as_str(),
            short(w.spec.position.0),
            short(w.spec.position.1),
            w.spec.driven,
            w.spec.steered,
            Equations(w.equations)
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
pub fn skeleton(
    ident: &Ident,
    vis: &Visibility,
    float: FloatType,
    krate: &TokenStream,
) -> TokenStream {
    let g = Gen::new(float, krate);
    let (f, rt) = (&g.f, &g.rt);
    let cmd = format_ident!("{}Command", ident);
    let sensed = format_ident!("{}Sensed", ident);
    let motors = format_ident!("{}Motors", ident);
    let accels = format_ident!("{}Accelerations", ident);
    quote! {
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        #vis struct #cmd {}
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        #vis struct #sensed {}
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        #vis struct #motors {}
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        #vis struct #accels {}
        #[allow(clippy::all, clippy::pedantic)]
        const _: () = {
            impl #rt::WheelAccelerations<#f> for #accels {
                fn acceleration(&self, _: usize) -> #rt::core::option::Option<#rt::WheelAcceleration<#f>> {
                    #rt::core::option::Option::None
                }
            }
            impl #rt::Commands<#f> for #cmd {
                const WHEELS: &'static [#rt::WheelInfo] = &[];
                fn wheel(&self, _: usize) -> #rt::core::option::Option<#rt::WheelCommand<#f>> {
                    #rt::core::option::Option::None
                }
                fn set_wheel(&mut self, _: usize, _: #rt::WheelCommand<#f>) -> bool {
                    false
                }
            }
            impl #rt::Robot for #ident {
                type Float = #f;
                type Command = #cmd;
                type Sensed = #sensed;
                type Motors = #motors;
                type Accelerations = #accels;
                const INFO: #rt::RobotInfo = #rt::RobotInfo {
                    name: "",
                    robot_type: #rt::RobotType::Type1,
                    axle: #rt::AxleCase::NoFixedWheel,
                    tracking: #rt::Tracking {
                        references: 3,
                        condition: #rt::Condition::PostureC0,
                        manoeuvre: #rt::Manoeuvre::Connect,
                    },
                    wheels: &[],
                    rolling_direction: #rt::core::option::Option::None,
                    scale: 1.0,
                    limits: #rt::Limits::NONE,
                    flip: #rt::Flip::PerWheel,
                };
                fn inverse(
                    _: &#rt::Posture<#f>,
                    _: &#rt::Velocity<#f>,
                    _: &#sensed,
                ) -> #rt::core::result::Result<#rt::Solution<#cmd, #f>, #rt::IkError> {
                    #rt::core::result::Result::Err(#rt::IkError::Rejected)
                }
                fn inverse_acceleration(
                    _: &#rt::Posture<#f>,
                    _: &#rt::Velocity<#f>,
                    _: &#rt::Acceleration<#f>,
                    _: &#sensed,
                ) -> #rt::core::result::Result<#rt::AccelerationSolution<#cmd, #accels, #f>, #rt::IkError> {
                    #rt::core::result::Result::Err(#rt::IkError::Rejected)
                }
                fn forward(_: #f, _: &#cmd) -> #rt::core::result::Result<#rt::Odometry<#f>, #rt::FkError> {
                    #rt::core::result::Result::Err(#rt::FkError::Rejected)
                }
                fn to_motors(_: &#cmd, _: &#sensed) -> #motors {
                    #motors {}
                }
                fn from_encoders(_: &#motors) -> #cmd {
                    #cmd {}
                }
                fn remember(_: &mut #sensed, _: &#cmd) {}
                fn set_angle(_: &mut #sensed, _: usize, _: #f) -> bool {
                    false
                }
            }
        };
    }
}
