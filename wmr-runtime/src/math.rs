//! Math without `std`: every transcendental function the controllers use, through libm.
//!
//! In `no_std`, `f64::sin` and friends do not exist; generated code and the runtime call
//! them only through [`Float`], so one implementation serves `f32` and `f64`.

/// A floating-point scalar a controller can be generated for (`f32` or `f64`).
pub trait Float:
    Copy
    + PartialOrd
    + core::fmt::Debug
    + core::ops::Add<Output = Self>
    + core::ops::Sub<Output = Self>
    + core::ops::Mul<Output = Self>
    + core::ops::Div<Output = Self>
    + core::ops::Neg<Output = Self>
{
    /// Zero.
    const ZERO: Self;
    /// One.
    const ONE: Self;
    /// Pi.
    const PI: Self;
    /// The machine epsilon of the type.
    const EPSILON: Self;
    /// Relative tolerance of every decision taken on rounded numbers at run time: the
    /// no-slip constraints on the input velocity (eqs. 11, 12) and the rank of the
    /// odometry's least squares. 1e-9 in `f64`; 64 epsilons (7.6e-6) in `f32`, whose
    /// rounding alone exceeds 1e-9 (a velocity built in f32 along the rolling direction
    /// keeps about 1e-7 of it across the axle).
    const TOLERANCE: Self;
    /// Below this wheel-plane speed (m/s) a steered wheel's angle is undefined: it holds
    /// the previous angle and rolls at zero. 1e-9 in `f64`; 256 epsilons (3.1e-5) in
    /// `f32`, above the rounding of the contact velocity of a robot moving at metres
    /// per second.
    const STANDSTILL: Self;
    /// Absolute tolerance of steering-range membership (rad): 1e-12 in `f64`, 100
    /// epsilons (1.2e-5) in `f32`, above the rounding of an angle within a few turns.
    const ANGLE_TOLERANCE: Self;
    /// Relative rounding of a value computed against a bound it was computed to meet
    /// (the safety layer's limits): 1e-12 in `f64`, 64 epsilons (7.6e-6) in `f32`.
    const ROUNDING: Self;
    /// How far a steering range's end, read from a file and converted, may be from the
    /// exact quarter turn and still be the paper's two-quadrant range: 1e-12 in `f64`,
    /// 4 epsilons (4.8e-7) in `f32`.
    const RANGE_END: Self;
    /// Converts an `f64` literal (rounding for `f32`).
    fn from_f64(x: f64) -> Self;
    /// Widens to `f64`.
    fn to_f64(self) -> f64;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Sine and cosine together (one range reduction).
    fn sin_cos(self) -> (Self, Self);
    /// Four-quadrant arctangent of `self / x`.
    fn atan2(self, x: Self) -> Self;
    /// Two-quadrant arctangent.
    fn atan(self) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// `sqrt(self^2 + y^2)` without undue overflow.
    fn hypot(self, y: Self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// Whether the value is neither infinite nor NaN.
    fn is_finite(self) -> bool;
}

macro_rules! impl_float {
    ($t:ty, $sin:ident, $cos:ident, $sincos:ident, $atan2:ident, $atan:ident, $sqrt:ident, $hypot:ident, $fabs:ident, $pi:expr) => {
        impl Float for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const PI: Self = $pi;
            const EPSILON: Self = <$t>::EPSILON;
            const TOLERANCE: Self = max_const(1.0e-9, 64.0 * <$t>::EPSILON as f64) as $t;
            const STANDSTILL: Self = max_const(1.0e-9, 256.0 * <$t>::EPSILON as f64) as $t;
            const ANGLE_TOLERANCE: Self = max_const(1.0e-12, 100.0 * <$t>::EPSILON as f64) as $t;
            const ROUNDING: Self = max_const(1.0e-12, 64.0 * <$t>::EPSILON as f64) as $t;
            const RANGE_END: Self = max_const(1.0e-12, 4.0 * <$t>::EPSILON as f64) as $t;
            #[inline]
            fn from_f64(x: f64) -> Self {
                x as $t
            }
            #[inline]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline]
            fn sin(self) -> Self {
                libm::$sin(self)
            }
            #[inline]
            fn cos(self) -> Self {
                libm::$cos(self)
            }
            #[inline]
            fn sin_cos(self) -> (Self, Self) {
                libm::$sincos(self)
            }
            #[inline]
            fn atan2(self, x: Self) -> Self {
                libm::$atan2(self, x)
            }
            #[inline]
            fn atan(self) -> Self {
                libm::$atan(self)
            }
            #[inline]
            fn sqrt(self) -> Self {
                libm::$sqrt(self)
            }
            #[inline]
            fn hypot(self, y: Self) -> Self {
                libm::$hypot(self, y)
            }
            #[inline]
            fn abs(self) -> Self {
                libm::$fabs(self)
            }
            #[inline]
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
        }
    };
}

/// `max` in constant context (tolerances are computed from the type's epsilon).
const fn max_const(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

impl_float!(f64, sin, cos, sincos, atan2, atan, sqrt, hypot, fabs, core::f64::consts::PI);
impl_float!(f32, sinf, cosf, sincosf, atan2f, atanf, sqrtf, hypotf, fabsf, core::f32::consts::PI);
