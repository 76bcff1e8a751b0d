//! The planning loop's output: posture references (paper section IV). A [`Reference`]
//! gives p_ref(t), its derivative, and the path quantities of eqs. (21)-(25): the
//! tangent angle chi, the forward velocity v_t, the turning velocity w_t and the
//! curvature kappa. Built in: straight line, circle, lemniscate, polyline.

use crate::math::Float;

/// A reference at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Sample<F = f64> {
    /// x_ref (m).
    pub x: F,
    /// y_ref (m).
    pub y: F,
    /// theta_ref (rad): the tangent angle chi unless a heading is imposed.
    pub theta: F,
    /// dx_ref/dt (m/s).
    pub vx: F,
    /// dy_ref/dt (m/s).
    pub vy: F,
    /// dtheta_ref/dt (rad/s).
    pub omega: F,
    /// Tangent angle chi = atan2(vy, vx) (eq. 21).
    pub chi: F,
    /// Forward velocity v_t = |(vx, vy)| (eq. 22).
    pub v_t: F,
    /// Turning velocity w_t = dchi/dt (eq. 23).
    pub w_t: F,
    /// Curvature kappa = w_t / v_t (eq. 25).
    pub kappa: F,
    /// A planned stop: hold (x, y, theta) and reorient for the motion (vx, vy, omega)
    /// that follows, without moving.
    pub hold: bool,
}

/// A posture reference p_ref(t).
pub trait Reference<F: Float> {
    /// The reference at time `t` (s).
    fn sample(&self, t: F) -> Sample<F>;
    /// How long the reference lasts (s); periodic references give one period.
    fn duration(&self) -> F;
}

impl<F: Float, R: Reference<F> + ?Sized> Reference<F> for &R {
    fn sample(&self, t: F) -> Sample<F> {
        (**self).sample(t)
    }
    fn duration(&self) -> F {
        (**self).duration()
    }
}

#[cfg(feature = "std")]
impl<F: Float, R: Reference<F> + ?Sized> Reference<F> for std::boxed::Box<R> {
    fn sample(&self, t: F) -> Sample<F> {
        (**self).sample(t)
    }
    fn duration(&self) -> F {
        (**self).duration()
    }
}

/// The sample of a path point moving at velocity (vx, vy) with turning rate w_t.
fn path_sample<F: Float>(x: F, y: F, vx: F, vy: F, w_t: F, chi: F) -> Sample<F> {
    let v_t = vx.hypot(vy);
    let kappa = if v_t > F::ZERO { w_t / v_t } else { F::ZERO };
    Sample { x, y, theta: chi, vx, vy, omega: w_t, chi, v_t, w_t, kappa, hold: false }
}

/// A straight line from (x0, y0) along `heading` at `speed`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line<F = f64> {
    /// Start x (m).
    pub x0: F,
    /// Start y (m).
    pub y0: F,
    /// Direction (rad).
    pub heading: F,
    /// Speed (m/s).
    pub speed: F,
    /// Length in time (s).
    pub duration: F,
}

impl<F: Float> Reference<F> for Line<F> {
    fn sample(&self, t: F) -> Sample<F> {
        let (s, c) = (self.heading.sin(), self.heading.cos());
        let d = self.speed * t;
        path_sample(
            self.x0 + d * c,
            self.y0 + d * s,
            self.speed * c,
            self.speed * s,
            F::ZERO,
            self.heading,
        )
    }
    fn duration(&self) -> F {
        self.duration
    }
}

/// A circle about (cx, cy) of `radius`, counter-clockwise at `speed`, from the point at
/// polar angle `phase`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle<F = f64> {
    /// Centre x (m).
    pub cx: F,
    /// Centre y (m).
    pub cy: F,
    /// Radius (m).
    pub radius: F,
    /// Speed (m/s).
    pub speed: F,
    /// Polar angle of the start point (rad).
    pub phase: F,
}

impl<F: Float> Reference<F> for Circle<F> {
    fn sample(&self, t: F) -> Sample<F> {
        let w = self.speed / self.radius;
        let a = self.phase + w * t;
        let (s, c) = (a.sin(), a.cos());
        let chi = a + F::PI / F::from_f64(2.0); // unwrapped, so theta_ref is continuous
        path_sample(
            self.cx + self.radius * c,
            self.cy + self.radius * s,
            -self.speed * s,
            self.speed * c,
            w,
            chi,
        )
    }
    fn duration(&self) -> F {
        F::from_f64(2.0) * F::PI * self.radius / self.speed
    }
}

/// Gerono's lemniscate about (cx, cy): x = a sin(w t), y = (a / 2) sin(2 w t), with
/// w = speed / a (the speed at the crossing is sqrt(2) times `speed`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lemniscate<F = f64> {
    /// Centre x (m).
    pub cx: F,
    /// Centre y (m).
    pub cy: F,
    /// Half width a (m).
    pub size: F,
    /// Speed scale (m/s).
    pub speed: F,
}

impl<F: Float> Reference<F> for Lemniscate<F> {
    fn sample(&self, t: F) -> Sample<F> {
        let a = self.size;
        let w = self.speed / a;
        let two = F::from_f64(2.0);
        let (s1, c1) = ((w * t).sin(), (w * t).cos());
        let (s2, c2) = ((two * w * t).sin(), (two * w * t).cos());
        let (vx, vy) = (a * w * c1, a * w * c2);
        let (ax, ay) = (-a * w * w * s1, -two * a * w * w * s2);
        let v2 = vx * vx + vy * vy;
        let w_t = if v2 > F::ZERO { (ay * vx - vy * ax) / v2 } else { F::ZERO }; // eq. (23)
        path_sample(self.cx + a * s1, self.cy + a / two * s2, vx, vy, w_t, vy.atan2(vx))
    }
    fn duration(&self) -> F {
        two_pi::<F>() * self.size / self.speed
    }
}

fn two_pi<F: Float>() -> F {
    F::from_f64(2.0) * F::PI
}

/// A polyline through waypoints at constant speed; it stops at the last one. Its
/// corners are where chi jumps (the paper's Fig. 7).
#[derive(Clone, Debug, PartialEq)]
pub struct Polyline<P, F = f64> {
    /// The waypoints (m), at least two.
    pub points: P,
    /// Speed (m/s).
    pub speed: F,
}

impl<P: AsRef<[[F; 2]]>, F: Float> Polyline<P, F> {
    /// Total length (m).
    pub fn length(&self) -> F {
        let p = self.points.as_ref();
        let mut total = F::ZERO;
        for w in p.windows(2) {
            total = total + (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
        }
        total
    }

    /// The times (s) at which the polyline reaches each inner waypoint.
    pub fn corner_times(&self) -> impl Iterator<Item = F> + '_ {
        let p = self.points.as_ref();
        let mut acc = F::ZERO;
        p.windows(2).take(p.len().saturating_sub(2)).map(move |w| {
            acc = acc + (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
            acc / self.speed
        })
    }
}

impl<P: AsRef<[[F; 2]]>, F: Float> Reference<F> for Polyline<P, F> {
    fn sample(&self, t: F) -> Sample<F> {
        let p = self.points.as_ref();
        let Some(first) = p.first() else {
            return path_sample(F::ZERO, F::ZERO, F::ZERO, F::ZERO, F::ZERO, F::ZERO);
        };
        let mut left = self.speed * if t > F::ZERO { t } else { F::ZERO };
        let mut last_chi = F::ZERO;
        for w in p.windows(2) {
            let (dx, dy) = (w[1][0] - w[0][0], w[1][1] - w[0][1]);
            let len = dx.hypot(dy);
            if len <= F::ZERO {
                continue;
            }
            let chi = dy.atan2(dx);
            last_chi = chi;
            if left < len {
                let k = left / len;
                let (ux, uy) = (dx / len, dy / len);
                return path_sample(
                    w[0][0] + k * dx,
                    w[0][1] + k * dy,
                    self.speed * ux,
                    self.speed * uy,
                    F::ZERO,
                    chi,
                );
            }
            left = left - len;
        }
        let end = p.last().unwrap_or(first);
        let mut s = path_sample(end[0], end[1], F::ZERO, F::ZERO, F::ZERO, last_chi);
        s.theta = last_chi;
        s
    }
    fn duration(&self) -> F {
        self.length() / self.speed
    }
}

/// A reference with an imposed constant heading theta_ref (for full-maneuverability
/// robots that should not turn with the path).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WithHeading<R, F = f64> {
    /// The path.
    pub path: R,
    /// theta_ref (rad).
    pub theta: F,
}

impl<F: Float, R: Reference<F>> Reference<F> for WithHeading<R, F> {
    fn sample(&self, t: F) -> Sample<F> {
        let mut s = self.path.sample(t);
        s.theta = self.theta;
        s.omega = F::ZERO;
        s
    }
    fn duration(&self) -> F {
        self.path.duration()
    }
}

/// Wraps an angle to (-pi, pi].
pub fn wrap<F: Float>(a: F) -> F {
    let two = two_pi::<F>();
    let x = a.to_f64();
    let r = x - libm::floor((x + core::f64::consts::PI) / two.to_f64()) * two.to_f64();
    let r = F::from_f64(r);
    if r <= -F::PI { r + two } else { r }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Finite differences of each reference agree with its derivatives (eqs. 21-25).
    #[test]
    fn derivatives_match_finite_differences() {
        let refs: [&dyn Reference<f64>; 3] = [
            &Line { x0: 1.0, y0: 2.0, heading: 0.4, speed: 0.5, duration: 10.0 },
            &Circle { cx: 0.0, cy: 0.0, radius: 2.0, speed: 0.5, phase: 0.3 },
            &Lemniscate { cx: 0.0, cy: 0.0, size: 3.0, speed: 0.5 },
        ];
        let h = 1e-6;
        for r in refs {
            for k in 1..50 {
                let t = k as f64 * 0.37;
                let (a, b, s) = (r.sample(t - h), r.sample(t + h), r.sample(t));
                assert!(((b.x - a.x) / (2.0 * h) - s.vx).abs() < 1e-6);
                assert!(((b.y - a.y) / (2.0 * h) - s.vy).abs() < 1e-6);
                assert!((wrap(b.chi - a.chi) / (2.0 * h) - s.w_t).abs() < 1e-5);
                assert!((s.kappa * s.v_t - s.w_t).abs() < 1e-12);
                assert!((wrap(s.vy.atan2(s.vx) - s.chi)).abs() < 1e-12);
            }
        }
        // A circle's curvature is 1 / R.
        let c = Circle { cx: 0.0, cy: 0.0, radius: 2.0, speed: 0.5, phase: 0.3 };
        assert!((c.sample(3.0).kappa - 0.5).abs() < 1e-15);
    }

    #[test]
    fn polyline_turns_at_its_corner_and_stops_at_the_end() {
        let p = Polyline { points: [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0]], speed: 0.5 };
        assert_eq!(p.length(), 3.0);
        let mut corners = p.corner_times();
        assert_eq!((corners.next(), corners.next()), (Some(4.0), None));
        let before = p.sample(3.9);
        let after = p.sample(4.1);
        assert!((before.x - 1.95).abs() < 1e-12 && before.chi == 0.0);
        assert!(
            (after.y - 0.05).abs() < 1e-12
                && (after.chi - core::f64::consts::FRAC_PI_2).abs() < 1e-15
        );
        let end = p.sample(100.0);
        assert_eq!((end.x, end.y, end.v_t), (2.0, 1.0, 0.0));
    }

    #[test]
    fn wrap_is_into_minus_pi_pi() {
        use core::f64::consts::PI;
        for (a, w) in [(3.0 * PI, PI), (-PI, PI), (0.5, 0.5), (-7.0, -7.0 + 2.0 * PI)] {
            assert!((wrap(a) - w).abs() < 1e-12, "{a}: {}", wrap(a));
        }
    }
}
