//! The kinematic plan: every decision about how a robot's wheel motions follow from its
//! velocity, made once (by `wmr-model`, from the classified description) and then only
//! consumed: evaluated here at run time ([`crate::eval`]), printed as Rust by the
//! derive, as C by `wmr generate`, and shown by reports through `Display`.
//!
//! A plan is plain data, `no_std` and without heap: fixed arrays of
//! [`MAX_WHEELS`]. Its linear forms carry their constants already folded (omega
//! substituted where the fixed wheels fix it, eq. 12), so that a consumer never goes
//! back to the constraint rows.

use crate::error::{Constraint, WheelName};
use crate::kinematics::{MAX_WHEELS, WheelSpec};
use crate::limits::Limits;
use crate::math::Float;
use crate::types::{AxleCase, RobotType, WheelKind};
use core::fmt;

/// Rows of the forward kinematics: at most two no-slip equations per wheel.
pub const MAX_ROWS: usize = 2 * MAX_WHEELS;

/// An equation of the paper that a part of the plan implements.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Equation {
    /// Velocity of R in R (the rotation G to R).
    E4,
    /// Contact-point velocity of a centred orientable wheel.
    E7,
    /// Four-quadrant steering angle of an orientable wheel.
    E8,
    /// Rotation rate of a wheel from its rolling equation.
    E10,
    /// Origin on the fixed axle: no velocity along it.
    E11,
    /// Omega from the fixed wheels' sliding constraint.
    E12,
    /// Steering angle, origin on the fixed axle (type 4).
    E13,
    /// Rotation rate, origin on the fixed axle.
    E14,
    /// Steering angle, origin off the fixed axle (type 4).
    E15,
    /// Rotation rate, origin off the fixed axle.
    E16,
    /// Castor steering rate.
    E17,
    /// Castor rotation rate.
    E18,
    /// Swedish wheel rotation rate.
    E19,
    /// Swedish roller rotation rate.
    E20,
    /// Omega of a type 2 robot on its axle: the path's turning rate.
    E28,
    /// Rotation rates of a type 2 robot on its axle.
    E29,
    /// Omega of a type 4 robot on its axle: curvature times speed.
    E33,
    /// Steering angle of a type 4 robot on its axle.
    E34,
    /// Rotation rate of the orientable wheel of a type 4 robot on its axle.
    E35,
    /// Steering angle of a single orientable wheel at the origin (type 3).
    E36,
    /// Its rotation rate.
    E37,
    /// Two-quadrant steering (a range of [-pi/2, pi/2]).
    E43,
    /// Not the paper's: the instantaneous-centre-of-rotation model of a skid-steer base
    /// (Mandow et al., IROS 2007).
    Icr,
}

impl Equation {
    /// The paper's number, as written in its text.
    pub const fn number(self) -> &'static str {
        match self {
            Equation::E4 => "4",
            Equation::E7 => "7",
            Equation::E8 => "8",
            Equation::E10 => "10",
            Equation::E11 => "11",
            Equation::E12 => "12",
            Equation::E13 => "13",
            Equation::E14 => "14",
            Equation::E15 => "15",
            Equation::E16 => "16",
            Equation::E17 => "17",
            Equation::E18 => "18",
            Equation::E19 => "19",
            Equation::E20 => "20",
            Equation::E28 => "28",
            Equation::E29 => "29",
            Equation::E33 => "33",
            Equation::E34 => "34",
            Equation::E35 => "35",
            Equation::E36 => "36",
            Equation::E37 => "37",
            Equation::E43 => "43",
            Equation::Icr => "ICR",
        }
    }
}

impl fmt::Display for Equation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({})", self.number())
    }
}

/// A list of equations shown as `(8), (10)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Equations(pub &'static [Equation]);

impl fmt::Display for Equations {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, e) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            write!(f, "{e}")?;
        }
        Ok(())
    }
}

/// A linear form `u c_u + v c_v + w c_w` of the body velocity (u, v, w) of eq. (4).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Lin<F = f64> {
    /// Coefficient of u.
    pub u: F,
    /// Coefficient of v.
    pub v: F,
    /// Coefficient of w (zero where omega was substituted by eq. 12).
    pub w: F,
}

impl<F: Float> Lin<F> {
    /// The form at (u, v, w).
    #[inline(always)]
    pub fn eval(&self, u: F, v: F, w: F) -> F {
        self.u * u + self.v * v + self.w * w
    }

    /// The form at (u, v, 0), for the rules that read no omega (eqs. 11, 12): no product
    /// with a zero the compiler cannot drop (0 w is not 0 for every float).
    #[inline(always)]
    pub fn eval_uv(&self, u: F, v: F) -> F {
        self.u * u + self.v * v
    }

    /// The form in another float type.
    pub fn cast<G: Float>(&self) -> Lin<G> {
        let c = |x: F| G::from_f64(x.to_f64());
        Lin { u: c(self.u), v: c(self.v), w: c(self.w) }
    }
}

/// Two linear forms of (u, v, w) stored coefficient by coefficient (`u[k]` is form k's
/// coefficient of u), so that an evaluator computes both with one multiply per
/// coordinate instead of pairing their coefficients first.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Lin2<F = f64> {
    /// The coefficients of u.
    pub u: [F; 2],
    /// The coefficients of v.
    pub v: [F; 2],
    /// The coefficients of w.
    pub w: [F; 2],
}

impl<F: Float> Lin2<F> {
    /// The pair (`first`, `second`).
    pub fn new(first: Lin<F>, second: Lin<F>) -> Lin2<F> {
        Lin2 { u: [first.u, second.u], v: [first.v, second.v], w: [first.w, second.w] }
    }

    /// Form `k` (0 or 1; the second for any other).
    #[inline(always)]
    pub fn form(&self, k: usize) -> Lin<F> {
        let k = usize::from(k != 0);
        Lin { u: self.u[k], v: self.v[k], w: self.w[k] }
    }

    /// Both forms at (u, v, w) ([`Lin::eval`] each).
    #[inline(always)]
    pub fn eval(&self, u: F, v: F, w: F) -> [F; 2] {
        [self.form(0).eval(u, v, w), self.form(1).eval(u, v, w)]
    }

    /// The pair in another float type.
    pub fn cast<G: Float>(&self) -> Lin2<G> {
        Lin2::new(self.form(0).cast(), self.form(1).cast())
    }
}

/// A coefficient `k + s sin(beta) + c cos(beta)` in a wheel's steering angle beta.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Trig<F = f64> {
    /// Constant part.
    pub k: F,
    /// Coefficient of sin(beta).
    pub s: F,
    /// Coefficient of cos(beta).
    pub c: F,
}

impl<F: Float> Trig<F> {
    /// A constant coefficient.
    pub const fn constant(k: F) -> Self
    where
        F: Float,
    {
        Trig { k, s: F::ZERO, c: F::ZERO }
    }

    /// The coefficient at (sin beta, cos beta).
    #[inline(always)]
    pub fn eval(&self, sin: F, cos: F) -> F {
        self.k + self.s * sin + self.c * cos
    }

    /// Its derivative with respect to beta: s cos(beta) - c sin(beta).
    pub fn derivative(&self) -> Trig<F> {
        Trig { k: F::ZERO, s: -self.c, c: self.s }
    }

    /// Whether it does not depend on beta.
    pub fn is_constant(&self) -> bool {
        self.s == F::ZERO && self.c == F::ZERO
    }

    /// The coefficient in another float type.
    pub fn cast<G: Float>(&self) -> Trig<G> {
        let c = |x: F| G::from_f64(x.to_f64());
        Trig { k: c(self.k), s: c(self.s), c: c(self.c) }
    }
}

/// A linear form of (u, v, w) whose coefficients depend on a wheel's steering angle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TrigLin<F = f64> {
    /// Coefficient of u.
    pub u: Trig<F>,
    /// Coefficient of v.
    pub v: Trig<F>,
    /// Coefficient of w.
    pub w: Trig<F>,
}

impl<F: Float> TrigLin<F> {
    /// The form at (sin beta, cos beta) and (u, v, w).
    #[inline(always)]
    pub fn eval(&self, (sin, cos): (F, F), u: F, v: F, w: F) -> F {
        self.u.eval(sin, cos) * u + self.v.eval(sin, cos) * v + self.w.eval(sin, cos) * w
    }

    /// Its derivative with respect to beta.
    pub fn derivative(&self) -> TrigLin<F> {
        TrigLin { u: self.u.derivative(), v: self.v.derivative(), w: self.w.derivative() }
    }

    /// The form in another float type.
    pub fn cast<G: Float>(&self) -> TrigLin<G> {
        TrigLin { u: self.u.cast(), v: self.v.cast(), w: self.w.cast() }
    }
}

/// Where omega comes from (paper section III.D).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Omega<F = f64> {
    /// Full maneuverability (types 1, 3, 5): omega is an input.
    Given,
    /// Origin off the fixed axle (types 2, 4): omega = `form`(u, v) by eq. (12) from the
    /// sliding constraint of fixed wheel `wheel`; a given omega must agree with it.
    /// `inv_scale` is 1 / the robot's length scale, for the agreement's tolerance.
    Completed {
        /// The sliding constraint that fixes omega.
        constraint: Constraint,
        /// omega as a form of (u, v) (its w coefficient is zero).
        form: Lin<F>,
        /// 1 / length scale (1/m).
        inv_scale: F,
    },
    /// Origin on the fixed axle: the velocity has no component `lateral`(u, v) along the
    /// axle (eq. 11), and omega is an input (eqs. 28, 33).
    OnAxle {
        /// Whose axle it is.
        constraint: Constraint,
        /// The component along the axle, as a form of (u, v).
        lateral: Lin<F>,
    },
}

impl<F: Float> Omega<F> {
    /// The equation that applies.
    pub fn equation(&self) -> Option<Equation> {
        match self {
            Omega::Given => None,
            Omega::Completed { .. } => Some(Equation::E12),
            Omega::OnAxle { .. } => Some(Equation::E11),
        }
    }

    fn cast<G: Float>(&self) -> Omega<G> {
        match *self {
            Omega::Given => Omega::Given,
            Omega::Completed { constraint, form, inv_scale } => Omega::Completed {
                constraint,
                form: form.cast(),
                inv_scale: G::from_f64(inv_scale.to_f64()),
            },
            Omega::OnAxle { constraint, lateral } => {
                Omega::OnAxle { constraint, lateral: lateral.cast() }
            }
        }
    }
}

/// How a centred orientable wheel picks among the angles beta + k pi that all satisfy
/// its no-slip rows (the rotation rate flips sign with odd k).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Branch<F = f64> {
    /// No steering range (eqs. 8, 10): the branch nearest the previous angle, so the
    /// angle is continuous and a wheel never turns more than a quarter turn to follow a
    /// reversal (it rolls the other way instead).
    Free,
    /// The range [-pi/2, pi/2]: the paper's two-quadrant form (eq. 43),
    /// beta = atan(a / b), phi_dot signed by b.
    TwoQuadrant,
    /// A range narrower than a half turn: at most one branch is reachable,
    /// `mid + atan(a' / b')`, with the forms (a', b') already rotated by -mid.
    Narrow {
        /// Lower end (rad).
        lo: F,
        /// Upper end (rad).
        hi: F,
        /// Middle of the range (rad).
        mid: F,
        /// sin(mid).
        sin_mid: F,
        /// cos(mid).
        cos_mid: F,
    },
    /// A range of a half turn or more: the reachable branch nearest the previous angle.
    Wide {
        /// Lower end (rad).
        lo: F,
        /// Upper end (rad).
        hi: F,
    },
}

impl<F: Float> Branch<F> {
    /// Whether the wheel may take either of two branches (beta, beta +/- pi), so that a
    /// robot with several such wheels decides their flips together ([`Flip::Robot`]):
    /// [`Branch::Free`] and [`Branch::Wide`]. (A two-quadrant or narrow range has one
    /// reachable branch.)
    pub fn may_flip(&self) -> bool {
        matches!(self, Branch::Free | Branch::Wide { .. })
    }

    /// The steering range the branch keeps to, if any.
    pub fn range(&self) -> Option<(F, F)> {
        match *self {
            Branch::Free => None,
            Branch::TwoQuadrant => Some((-F::PI / F::from_f64(2.0), F::PI / F::from_f64(2.0))),
            Branch::Narrow { lo, hi, .. } | Branch::Wide { lo, hi } => Some((lo, hi)),
        }
    }

    fn cast<G: Float>(&self) -> Branch<G> {
        let c = |x: F| G::from_f64(x.to_f64());
        match *self {
            Branch::Free => Branch::Free,
            Branch::TwoQuadrant => Branch::TwoQuadrant,
            Branch::Narrow { lo, hi, mid, sin_mid, cos_mid } => Branch::Narrow {
                lo: c(lo),
                hi: c(hi),
                mid: c(mid),
                sin_mid: c(sin_mid),
                cos_mid: c(cos_mid),
            },
            Branch::Wide { lo, hi } => Branch::Wide { lo: c(lo), hi: c(hi) },
        }
    }
}

/// How one wheel's motion follows from the body velocity (u, v, w).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Motion<F = f64> {
    /// Fixed wheel: phi_dot = `phi`(u, v, w) (eq. 10 with beta constant; 14 or 16).
    Fixed {
        /// The rotation rate's form.
        phi: Lin<F>,
    },
    /// Swedish wheel: eqs. (19), (20).
    Swedish {
        /// The rotation rate's form (0, eq. 19) and the roller's (1, eq. 20).
        forms: Lin2<F>,
    },
    /// Centred orientable wheel: its contact point moves at (-a, b) in R (eq. 7); the
    /// branch rule picks beta, and phi_dot = -/+ sqrt(a^2 + b^2) / r (eqs. 8, 10, 43).
    Orientable {
        /// The forms a (0) and b (1), for a narrow range rotated by -mid.
        forms: Lin2<F>,
        /// 1 / r.
        inv_radius: F,
        /// The branch rule.
        branch: Branch<F>,
    },
    /// Castor at its sensed angle: eqs. (17), (18), coefficients in that angle.
    Castor {
        /// Steering rate.
        beta_dot: TrigLin<F>,
        /// Rotation rate.
        phi: TrigLin<F>,
    },
}

impl<F: Float> Motion<F> {
    /// The wheel kind this motion belongs to.
    pub fn kind(&self) -> WheelKind {
        match self {
            Motion::Fixed { .. } => WheelKind::Fixed,
            Motion::Swedish { .. } => WheelKind::Swedish,
            Motion::Orientable { .. } => WheelKind::Orientable,
            Motion::Castor { .. } => WheelKind::Castor,
        }
    }

    fn cast<G: Float>(&self) -> Motion<G> {
        match *self {
            Motion::Fixed { phi } => Motion::Fixed { phi: phi.cast() },
            Motion::Swedish { forms } => Motion::Swedish { forms: forms.cast() },
            Motion::Orientable { forms, inv_radius, branch } => Motion::Orientable {
                forms: forms.cast(),
                inv_radius: G::from_f64(inv_radius.to_f64()),
                branch: branch.cast(),
            },
            Motion::Castor { beta_dot, phi } => {
                Motion::Castor { beta_dot: beta_dot.cast(), phi: phi.cast() }
            }
        }
    }
}

/// The time derivative of a wheel's [`Motion`]: eqs. (10) and (17)-(20) differentiated,
/// made by [`Motion::derivative`] from the same forms. It gives the wheel's accelerations
/// from the body velocity (u, v, w), the body acceleration (u_dot, v_dot, w_dot) of
/// eq. (4) differentiated (u_dot = a_u + w v, v_dot = a_v - w u, w_dot = alpha, with
/// omega's rate completed by eq. 12 differentiated where the fixed wheels fix omega), and
/// the velocity-level command (its branch and sensed angle). For a linear form f of the
/// body velocity, d/dt f(u, v, w) = f(u_dot, v_dot, w_dot).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MotionDerivative<F = f64> {
    /// Fixed wheel: phi_ddot = `phi`(u_dot, v_dot, w_dot).
    Fixed {
        /// The rotation rate's form (the velocity level's).
        phi: Lin<F>,
    },
    /// Swedish wheel: phi_ddot = `phi`(u_dot, v_dot, w_dot), the roller's likewise.
    Swedish {
        /// Rotation rate's form.
        phi: Lin<F>,
        /// Roller rotation rate's form.
        roller: Lin<F>,
    },
    /// Centred orientable wheel, contact point at (-a, b) (eq. 7): with a_dot =
    /// `a`(u_dot, v_dot, w_dot), b_dot likewise and n^2 = a^2 + b^2, the steering rate
    /// beta_dot = (a_dot b - a b_dot) / n^2 (eq. 8 differentiated, every branch) and
    /// phi_ddot = phi_dot (a a_dot + b b_dot) / n^2 (eq. 10 differentiated, the branch's
    /// sign in phi_dot). At standstill (n at most [`Float::STANDSTILL`]) the angle is held:
    /// beta_dot = 0 and phi_ddot = -(a_dot sin(beta - mid) + b_dot cos(beta - mid)) / r,
    /// the rate at which the rolling speed grows along the held direction.
    Orientable {
        /// The form a (for a narrow range: rotated by -mid, as the velocity level's).
        a: Lin<F>,
        /// The form b (likewise).
        b: Lin<F>,
        /// 1 / r.
        inv_radius: F,
        /// The angle the forms are rotated by: a narrow range's middle, else 0.
        mid: F,
    },
    /// Castor at its sensed angle beta, moving at eq. (17)'s beta_dot: beta_ddot =
    /// `beta_dot_beta`(beta; u, v, w) beta_dot + `beta_dot`(beta; u_dot, v_dot, w_dot)
    /// (eq. 17 differentiated), phi_ddot likewise from eq. (18).
    Castor {
        /// Eq. (17)'s form.
        beta_dot: TrigLin<F>,
        /// Its derivative in beta.
        beta_dot_beta: TrigLin<F>,
        /// Eq. (18)'s form.
        phi: TrigLin<F>,
        /// Its derivative in beta.
        phi_beta: TrigLin<F>,
    },
}

impl<F: Float> Motion<F> {
    /// Its time derivative (see [`MotionDerivative`]).
    pub fn derivative(&self) -> MotionDerivative<F> {
        match *self {
            Motion::Fixed { phi } => MotionDerivative::Fixed { phi },
            Motion::Swedish { forms } => {
                MotionDerivative::Swedish { phi: forms.form(0), roller: forms.form(1) }
            }
            Motion::Orientable { forms, inv_radius, branch } => {
                let mid = match branch {
                    Branch::Narrow { mid, .. } => mid,
                    _ => F::ZERO,
                };
                let (a, b) = (forms.form(0), forms.form(1));
                MotionDerivative::Orientable { a, b, inv_radius, mid }
            }
            Motion::Castor { beta_dot, phi } => MotionDerivative::Castor {
                beta_dot,
                beta_dot_beta: beta_dot.derivative(),
                phi,
                phi_beta: phi.derivative(),
            },
        }
    }
}

impl<F: Float> MotionDerivative<F> {
    fn cast<G: Float>(&self) -> MotionDerivative<G> {
        match *self {
            MotionDerivative::Fixed { phi } => MotionDerivative::Fixed { phi: phi.cast() },
            MotionDerivative::Swedish { phi, roller } => {
                MotionDerivative::Swedish { phi: phi.cast(), roller: roller.cast() }
            }
            MotionDerivative::Orientable { a, b, inv_radius, mid } => {
                MotionDerivative::Orientable {
                    a: a.cast(),
                    b: b.cast(),
                    inv_radius: G::from_f64(inv_radius.to_f64()),
                    mid: G::from_f64(mid.to_f64()),
                }
            }
            MotionDerivative::Castor { beta_dot, beta_dot_beta, phi, phi_beta } => {
                MotionDerivative::Castor {
                    beta_dot: beta_dot.cast(),
                    beta_dot_beta: beta_dot_beta.cast(),
                    phi: phi.cast(),
                    phi_beta: phi_beta.cast(),
                }
            }
        }
    }
}

/// Whether a steering range makes the two-quadrant form (eq. 43) the whole answer: it
/// is [-pi/2, pi/2], so `atan(A / B)` is always reachable and the branch choice adds
/// nothing ([`Branch::TwoQuadrant`]).
pub fn two_quadrant<F: Float>((lo, hi): (F, F)) -> bool {
    let half = F::PI / F::from_f64(2.0);
    (lo + half).abs() <= F::RANGE_END && (hi - half).abs() <= F::RANGE_END
}

/// Whether a steering range reaches at most one of the branches beta, beta +/- pi: it
/// is narrower than a half turn ([`Branch::Narrow`]).
pub fn narrow<F: Float>((lo, hi): (F, F)) -> bool {
    // 1e-9 in f64; the angle tolerance where the float type cannot hold that (in f32 a
    // half turn cast from f64 may come out an ulp short of pi: still a half turn).
    let (fine, coarse) = (F::from_f64(1.0e-9), F::ANGLE_TOLERANCE);
    hi - lo < F::PI - if fine > coarse { fine } else { coarse }
}

/// Whether an orientable wheel steering within `range` may take either branch (no
/// range, or one of a half turn or more other than [-pi/2, pi/2]):
/// [`Branch::may_flip`] of the branch the plan gives it.
pub fn may_flip_in<F: Float>(range: Option<(F, F)>) -> bool {
    range.is_none_or(|r| !two_quadrant(r) && !narrow(r))
}

/// Who decides the branch (beta or beta +/- pi) of wheels that can take either.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Flip {
    /// Each wheel by its own rule ([`Branch`]): robots with at most one wheel that may
    /// flip (a [`Branch::Free`] or [`Branch::Wide`] one).
    #[default]
    PerWheel,
    /// The robot, once, for its [`Branch::Free`] and [`Branch::Wide`] wheels
    /// ([`crate::steer::flip_robot`]): near a quarter turn from their commands, modules
    /// choosing one by one can turn opposite ways (allwpilib issue #5313).
    Robot,
}

/// How a wheel's motors and encoders see its motions (the description's `actuator`),
/// as the numbers of the conversions, each exact and invertible:
/// drive motor rate = `drive` (phi_dot - `coupling` beta_dot), steering motor position
/// = `steer` (beta - `zero`), steering motor rate = `steer` beta_dot; and back,
/// phi_dot = rate / `drive` + `coupling` beta_dot, beta = `zero` + position / `steer`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActuatorPlan<F = f64> {
    /// Drive motor rate per rad/s of the wheel (sign, gear ratio and unit folded); 0
    /// where the wheel has no drive motor.
    pub drive: F,
    /// Wheel revolutions per steering revolution with the drive motor held (coaxial
    /// swerve modules).
    pub coupling: F,
    /// Steering motor position per radian of the wheel (sign, ratio, unit); 0 where the
    /// wheel does not steer.
    pub steer: F,
    /// The wheel's angle (rad) where the steering encoder reads zero.
    pub zero: F,
}

impl<F: Float> ActuatorPlan<F> {
    /// No motor.
    pub const NONE: ActuatorPlan<F> =
        ActuatorPlan { drive: F::ZERO, coupling: F::ZERO, steer: F::ZERO, zero: F::ZERO };

    /// Whether the wheel has a motor or an encoder (a drive, or a steering axis).
    pub fn has_motor(&self) -> bool {
        self.drive != F::ZERO || self.steer != F::ZERO
    }

    fn cast<G: Float>(&self) -> ActuatorPlan<G> {
        let c = |x: F| G::from_f64(x.to_f64());
        ActuatorPlan {
            drive: c(self.drive),
            coupling: c(self.coupling),
            steer: c(self.steer),
            zero: c(self.zero),
        }
    }
}

/// One wheel of a plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelPlan<F = f64> {
    /// Its name.
    pub name: WheelName,
    /// What the control loop needs to know of it.
    pub spec: WheelSpec<F>,
    /// How its motion follows from the robot's.
    pub motion: Motion<F>,
    /// How its accelerations follow from the robot's: `motion`'s time derivative.
    pub derivative: MotionDerivative<F>,
    /// The paper's equations that give it.
    pub equations: &'static [Equation],
    /// Its motors' and encoders' conversions.
    pub actuator: ActuatorPlan<F>,
}

impl<F: Float> WheelPlan<F> {
    /// A placeholder for the unused entries of a plan's fixed array.
    pub const UNUSED: WheelPlan<F> = WheelPlan {
        name: WheelName::EMPTY,
        spec: WheelSpec {
            kind: WheelKind::Fixed,
            driven: false,
            steered: false,
            steering_range: None,
            initial_angle: F::ZERO,
            position: (F::ZERO, F::ZERO),
        },
        motion: Motion::Fixed { phi: Lin { u: F::ZERO, v: F::ZERO, w: F::ZERO } },
        derivative: MotionDerivative::Fixed { phi: Lin { u: F::ZERO, v: F::ZERO, w: F::ZERO } },
        equations: &[],
        actuator: ActuatorPlan::NONE,
    };
}

/// What a forward-kinematics row reads, besides the wheel's steering angle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Needs {
    /// Nothing: a sliding row with zero right-hand side.
    Nothing,
    /// The wheel's rotation rate.
    Phi,
    /// A castor's steering rate.
    BetaDot,
    /// Both.
    PhiAndBetaDot,
    /// The rotation rate of a castor whose steering rate is not read (eq. 18).
    PhiWithoutBetaDot,
}

impl Needs {
    /// Whether readings with these motions known take this row.
    #[inline]
    pub fn met(self, phi: bool, beta_dot: bool) -> bool {
        match self {
            Needs::Nothing => true,
            Needs::Phi => phi,
            Needs::BetaDot => beta_dot,
            Needs::PhiAndBetaDot => phi && beta_dot,
            Needs::PhiWithoutBetaDot => phi && !beta_dot,
        }
    }
}

/// One no-slip row of the forward kinematics, `coef . z = phi phi_dot + beta_dot
/// beta_dot`, over the plan's unknowns z (see [`ForwardPlan::basis`]), its coefficients
/// functions of the wheel's sensed angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FkRow<F = f64> {
    /// The wheel (file order).
    pub wheel: u8,
    /// The readings it takes.
    pub needs: Needs,
    /// Coefficients of the unknowns (entries past the plan's `dof` are zero).
    pub coef: [Trig<F>; 3],
    /// Factor of the rotation-rate reading in the right-hand side.
    pub phi: F,
    /// Factor of the steering-rate reading.
    pub beta_dot: F,
}

impl<F: Float> FkRow<F> {
    const UNUSED: FkRow<F> = FkRow {
        wheel: 0,
        needs: Needs::Nothing,
        coef: [Trig { k: F::ZERO, s: F::ZERO, c: F::ZERO }; 3],
        phi: F::ZERO,
        beta_dot: F::ZERO,
    };
}

/// A product of readings that a folded forward kinematics weighs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Term {
    /// phi_dot of the wheel.
    Phi(u8),
    /// sin(beta) phi_dot of a driven orientable wheel (its rows rotated back to beta = 0).
    SinPhi(u8),
    /// cos(beta) phi_dot likewise.
    CosPhi(u8),
}

impl Term {
    /// The wheel it reads.
    pub fn wheel(self) -> usize {
        match self {
            Term::Phi(i) | Term::SinPhi(i) | Term::CosPhi(i) => usize::from(i),
        }
    }
}

/// The forward kinematics folded to constants where every row is constant, or a
/// rotation of a constant one (a driven orientable wheel's pair is R(beta) times its
/// pair at beta = 0, with the same least squares): the body velocity is a constant
/// matrix times reading terms, and so is the residual.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Folded<F = f64> {
    /// The reading terms.
    pub terms: [Term; MAX_ROWS],
    /// How many terms.
    pub n_terms: u8,
    /// Every field the robot reads (see `eval::reading`) enters a term, so a NaN or an
    /// infinity among the readings shows in the sums: no castor's angle left out, no
    /// undriven steered wheel's angle.
    pub reads_in_terms: bool,
    /// Per reading term k, its coefficients: in (u, v, w) (entries 0 to 2), then in each
    /// component of an orthonormal projection of the residual, whose norm is the no-slip
    /// residual's (rows that measure the same disagreement are merged). Stored by term,
    /// so that the evaluator reads one term's coefficients together; [`Folded::row`]
    /// gives one output's across the terms, as the printers write it.
    pub columns: [[F; FOLDED_OUTPUTS]; MAX_ROWS],
    /// How many residual components.
    pub n_residual: u8,
}

/// The outputs of a folded forward kinematics: u, v, w and at most [`MAX_ROWS`]
/// residual components.
pub const FOLDED_OUTPUTS: usize = 3 + MAX_ROWS;

impl<F: Float> Folded<F> {
    /// Output `j`'s coefficients over the terms (0 to 2: u, v, w; 3 + i: the residual's
    /// component i): `output_j = row(j) . terms`.
    pub fn row(&self, j: usize) -> [F; MAX_ROWS] {
        let mut row = [F::ZERO; MAX_ROWS];
        for (r, col) in row.iter_mut().zip(&self.columns) {
            *r = col.get(j).copied().unwrap_or(F::ZERO);
        }
        row
    }
}

/// The forward kinematics (odometry): a least squares over every read no-slip row, in
/// the velocities the robot can have: with fixed wheels, their sliding constraint holds
/// exactly (the unknowns z span its null space, `dof` = 2), else all three (`dof` = 3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForwardPlan<F = f64> {
    /// Unknowns: 2 with fixed wheels, else 3.
    pub dof: u8,
    /// (u, v, w) = sum of z_k `basis[k]`: orthonormal in (u, v, w times the length
    /// scale), so that the columns of the least squares are commensurate.
    pub basis: [Lin<F>; 3],
    /// The rows.
    pub rows: [FkRow<F>; MAX_ROWS],
    /// How many rows.
    pub n_rows: u8,
    /// The same least squares folded, for the readings every robot reads (driven
    /// wheels' rates, steering angles, steered castors' rates), where the geometry
    /// allows it.
    pub folded: Option<Folded<F>>,
}

/// Table 4's condition on the reference (for tracking with no error).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Condition {
    /// Type 1: p_ref continuous (x, y and theta).
    PostureC0,
    /// Type 2 off axle: x_ref, y_ref continuous.
    PositionC0,
    /// Type 2 on axle, type 4 off axle: the tangent angle chi continuous.
    ChiC0,
    /// Type 4 on axle: the curvature kappa continuous.
    KappaC0,
    /// Types 3, 5 with an orientable wheel off the origin: p_ref continuously
    /// differentiable.
    PostureC1,
    /// Type 3 with its orientable wheel at the origin: theta_ref and chi continuous.
    HeadingAndChiC0,
}

/// What the robot must do where the reference breaks its condition.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Manoeuvre {
    /// Stop and reorient the robot (type 2 on axle).
    ReorientRobot,
    /// Stop and reorient the orientable wheels.
    ReorientWheels,
    /// Nothing stops a position jump: the planner must connect the two ends with a
    /// segment the robot can follow (types 1 and 2 off axle).
    Connect,
}

impl Manoeuvre {
    /// A short description.
    pub fn as_str(self) -> &'static str {
        match self {
            Manoeuvre::ReorientRobot => "stop and reorient the robot",
            Manoeuvre::ReorientWheels => "stop and reorient the orientable wheels",
            Manoeuvre::Connect => "connect the two ends with a segment the robot can follow",
        }
    }
}

/// Table 4, as data: the references the planner gives and the condition under which
/// the robot tracks them with no error.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Tracking {
    /// 3 (x, y, theta) for full maneuverability, else 2 (x, y).
    pub references: u8,
    /// The condition.
    pub condition: Condition,
    /// What to do where the reference breaks it.
    pub manoeuvre: Manoeuvre,
}

impl Tracking {
    /// The coordinates the planner gives.
    pub fn references(&self) -> &'static [&'static str] {
        if self.references == 3 { &["x", "y", "theta"] } else { &["x", "y"] }
    }
    /// Whether the position (x, y) must be continuous (every type).
    pub fn position_c0(&self) -> bool {
        true
    }
    /// Whether theta_ref must be continuous.
    pub fn theta_c0(&self) -> bool {
        matches!(
            self.condition,
            Condition::PostureC0 | Condition::PostureC1 | Condition::HeadingAndChiC0
        )
    }
    /// Whether the tangent angle must be continuous.
    pub fn chi_c0(&self) -> bool {
        matches!(self.condition, Condition::ChiC0 | Condition::HeadingAndChiC0)
    }
    /// Whether the curvature must be continuous.
    pub fn kappa_c0(&self) -> bool {
        self.condition == Condition::KappaC0
    }
    /// Whether the reference's derivative must be continuous.
    pub fn derivative_c1(&self) -> bool {
        self.condition == Condition::PostureC1
    }
}

impl fmt::Display for Tracking {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self.condition {
            Condition::PostureC0 => "p_ref C0",
            Condition::PositionC0 => "x_ref, y_ref C0",
            Condition::ChiC0 if self.manoeuvre == Manoeuvre::ReorientRobot => {
                "chi C0 (stop and reorient the robot at chi jumps)"
            }
            Condition::ChiC0 => "chi C0 (stop and reorient the orientable wheel at chi jumps)",
            Condition::KappaC0 => {
                "kappa C0 (stop and reorient the orientable wheel at kappa jumps)"
            }
            Condition::PostureC1 => {
                "p_ref C1 (stop and reorient the orientable wheels at derivative jumps)"
            }
            Condition::HeadingAndChiC0 => {
                "theta_ref C0, chi C0 (stop and reorient the orientable wheel at chi jumps)"
            }
        })
    }
}

/// A robot's whole kinematic plan (large: share it by reference).
#[derive(Clone, Debug, PartialEq)]
pub struct Plan<F = f64> {
    /// Campion type.
    pub robot_type: RobotType,
    /// Axle case.
    pub axle: AxleCase,
    /// Where omega comes from.
    pub omega: Omega<F>,
    /// The wheels (the first `wheel_count`), in file order.
    pub wheels: [WheelPlan<F>; MAX_WHEELS],
    /// How many wheels.
    pub wheel_count: u8,
    /// The odometry.
    pub forward: ForwardPlan<F>,
    /// Table 4.
    pub tracking: Tracking,
    /// Length scale of the geometry (m).
    pub scale: F,
    /// With the origin on the fixed axle: the angle in R of the direction it moves along.
    pub rolling_direction: Option<F>,
    /// The limits.
    pub limits: Limits<F>,
    /// Whether the fixed wheels skid by design (the ICR model of a skid-steer base).
    pub skid_steer: bool,
    /// Who decides the branch of the wheels that may flip.
    pub flip: Flip,
}

impl<F: Float> Plan<F> {
    /// The wheels in use.
    pub fn wheels(&self) -> &[WheelPlan<F>] {
        &self.wheels[..usize::from(self.wheel_count).min(MAX_WHEELS)]
    }

    /// The equations that complete or constrain the robot velocity.
    pub fn velocity_equations(&self) -> &'static [Equation] {
        match (self.omega, self.robot_type) {
            (Omega::Completed { .. }, _) => &[Equation::E12],
            (Omega::OnAxle { .. }, RobotType::Type2) => &[Equation::E11, Equation::E28],
            (Omega::OnAxle { .. }, _) => &[Equation::E11, Equation::E33],
            (Omega::Given, _) => &[],
        }
    }

    /// The same plan in another float type (a single-precision controller loaded at
    /// run time).
    pub fn cast<G: Float>(&self) -> Plan<G> {
        let c = |x: F| G::from_f64(x.to_f64());
        let mut wheels = [WheelPlan::<G>::UNUSED; MAX_WHEELS];
        for (out, w) in wheels.iter_mut().zip(self.wheels.iter()) {
            *out = WheelPlan {
                name: w.name,
                spec: w.spec.cast(),
                motion: w.motion.cast(),
                derivative: w.derivative.cast(),
                equations: w.equations,
                actuator: w.actuator.cast(),
            };
        }
        let fw = &self.forward;
        let mut rows = [FkRow::<G>::UNUSED; MAX_ROWS];
        for (out, r) in rows.iter_mut().zip(fw.rows.iter()) {
            *out = FkRow {
                wheel: r.wheel,
                needs: r.needs,
                coef: [r.coef[0].cast(), r.coef[1].cast(), r.coef[2].cast()],
                phi: c(r.phi),
                beta_dot: c(r.beta_dot),
            };
        }
        let folded = fw.folded.map(|f| Folded {
            terms: f.terms,
            n_terms: f.n_terms,
            reads_in_terms: f.reads_in_terms,
            columns: f.columns.map(|col| col.map(c)),
            n_residual: f.n_residual,
        });
        Plan {
            robot_type: self.robot_type,
            axle: self.axle,
            omega: self.omega.cast(),
            wheels,
            wheel_count: self.wheel_count,
            forward: ForwardPlan {
                dof: fw.dof,
                basis: fw.basis.map(|b| b.cast()),
                rows,
                n_rows: fw.n_rows,
                folded,
            },
            tracking: self.tracking,
            scale: c(self.scale),
            rolling_direction: self.rolling_direction.map(c),
            limits: self.limits.cast(),
            skid_steer: self.skid_steer,
            flip: self.flip,
        }
    }

    /// An empty plan to fill (every array unused).
    pub const EMPTY: Plan<F> = Plan {
        robot_type: RobotType::Type1,
        axle: AxleCase::NoFixedWheel,
        omega: Omega::Given,
        wheels: [WheelPlan::UNUSED; MAX_WHEELS],
        wheel_count: 0,
        forward: ForwardPlan {
            dof: 3,
            basis: [Lin { u: F::ZERO, v: F::ZERO, w: F::ZERO }; 3],
            rows: [FkRow::UNUSED; MAX_ROWS],
            n_rows: 0,
            folded: None,
        },
        tracking: Tracking {
            references: 3,
            condition: Condition::PostureC0,
            manoeuvre: Manoeuvre::Connect,
        },
        scale: F::ONE,
        rolling_direction: None,
        limits: Limits::NONE,
        skid_steer: false,
        flip: Flip::PerWheel,
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A half turn stays a half turn in f32: cast from f64, its width may come out an
    /// ulp short of pi (the old `pi - 1e-9`, which rounds to pi in f32, called such a
    /// range narrow), and the two-quadrant range stays two-quadrant.
    #[test]
    fn range_rules_agree_across_float_types() {
        let mut short = 0;
        for k in 0..200 {
            let lo = -3.0 + 0.0271 * k as f64;
            let (lo32, hi32) = (lo as f32, (lo + core::f64::consts::PI) as f32);
            short += usize::from(hi32 - lo32 < core::f32::consts::PI);
            assert!(!narrow((lo, lo + core::f64::consts::PI)));
            assert!(!narrow((lo32, hi32)), "[{lo32}, {hi32}] is a half turn");
            assert!(narrow((lo32, hi32 - 1e-3)), "[{lo32}, {}] is narrower", hi32 - 1e-3);
        }
        assert!(short > 10, "only {short} ranges came out short in f32");
        let half = core::f64::consts::FRAC_PI_2;
        assert!(two_quadrant((-half, half)));
        assert!(two_quadrant((-half as f32, half as f32)));
        assert!(!two_quadrant((-half as f32, half as f32 + 1e-3)));
    }
}
