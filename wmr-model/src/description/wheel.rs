//! One wheel: the keys every kind has, the parameters of each kind, and the rules that
//! tie several keys together. [`Checker::wheel`] reads the keys in a fixed order (so
//! that problems at the same place are reported in the same order every time) and
//! leaves each decision to a function of its own.

use super::keys::{KINDS, WHEEL_KEYS, WHEEL_KINDS, key_kinds};
use super::values::{describe, join};
use super::{Checker, KindParams, MAX_NAME_LENGTH, Wheel, ZERO_TOLERANCE};
use crate::locate::{Seg, Target};
use serde_yaml::{Mapping, Value};
use wmr_runtime::WheelKind;

/// The wheel being read: where it stands, its keys, and how messages name it.
pub(super) struct WheelCx<'v> {
    pub(super) index: usize,
    pub(super) map: &'v Mapping,
    pub(super) subject: String,
}

impl<'v> WheelCx<'v> {
    pub(super) fn new(index: usize, map: &'v Mapping) -> Self {
        // Named first: every message about this wheel names it, even when the name
        // itself is rejected.
        let subject = match map.get("name").and_then(Value::as_str) {
            Some(n) => format!("wheel \"{n}\""),
            None => format!("wheel {}", index + 1),
        };
        WheelCx { index, map, subject }
    }

    pub(super) fn subject(&self) -> Option<&str> {
        Some(&self.subject)
    }

    /// The path of the wheel's entry.
    pub(super) fn at(&self) -> Vec<Seg> {
        vec![Seg::Key("wheels"), Seg::Index(self.index)]
    }

    /// The path of one of its keys.
    pub(super) fn here(&self, key: &'static str) -> Vec<Seg> {
        join(&self.at(), key)
    }

    pub(super) fn get(&self, key: &str) -> Option<&'v Value> {
        self.map.get(key)
    }
}

impl Checker<'_> {
    /// One entry of `wheels`.
    pub(super) fn wheel(&mut self, index: usize, v: &Value) -> Option<Wheel> {
        let Some(map) = v.as_mapping() else {
            let found = describe(v);
            let subject = format!("wheel {}", index + 1);
            self.report(
                vec![Seg::Key("wheels"), Seg::Index(index)],
                Target::Value,
                Some(&subject),
                format!("a wheel is a mapping with keys `name`, `kind`, `position`, `radius`, ...; found {found}"),
            );
            return None;
        };
        let w = WheelCx::new(index, map);
        self.unknown_keys(map, &w.at(), WHEEL_KEYS, w.subject());

        let name = self.wheel_name(&w);
        let kind = self.wheel_kind(&w);
        if let Some(kind) = kind {
            self.check_kind_keys(&w, kind);
        }
        let position = self.position(&w);
        let radius = match w.get("radius") {
            None => {
                self.missing(&w.at(), "radius", w.subject(), "the wheel radius r > 0, in metres");
                None
            }
            Some(r) => {
                self.positive(r, w.here("radius"), w.subject(), "radius", "the wheel radius r")
            }
        };
        let beta = self.beta(&w, kind);
        let driven = match w.get("driven") {
            None => Some(kind != Some(WheelKind::Castor)),
            Some(d) => self.boolean(d, w.here("driven"), w.subject(), "driven"),
        };
        let params = match kind {
            None => None,
            Some(WheelKind::Fixed) => Some(KindParams::Fixed),
            Some(WheelKind::Orientable) => self.orientable(&w),
            Some(WheelKind::Castor) => self.castor(&w),
            Some(WheelKind::Swedish) => self.swedish(&w),
        };
        let beta = match (params, beta) {
            (Some(params), Some(beta)) => self.initial_angle(&w, params, beta),
            _ => None,
        };
        let actuator = self.actuator(&w, kind, driven);
        let odometry_deviation = self.odometry_deviation(&w, params, driven);

        let (x, y) = position?;
        let at = self.position_of(&w.at(), Target::Value);
        Some(Wheel {
            name: name?,
            x,
            y,
            radius: radius?,
            beta: beta?,
            driven: driven?,
            params: params?,
            actuator: actuator?,
            odometry_deviation: odometry_deviation?,
            at,
        })
    }

    /// `odometry_deviation`: a positive speed (m/s), on a wheel the odometry reads.
    /// `Some(None)` where it is absent, `None` where it is wrong.
    fn odometry_deviation(
        &mut self,
        w: &WheelCx,
        params: Option<KindParams>,
        driven: Option<bool>,
    ) -> Option<Option<f64>> {
        const KEY: &str = "odometry_deviation";
        let Some(v) = w.get(KEY) else { return Some(None) };
        let sigma = self.number(v, w.here(KEY), w.subject(), KEY)?;
        if sigma <= 0.0 {
            self.report(
                w.here(KEY),
                Target::Value,
                w.subject(),
                format!(
                    "`{KEY}` must be positive, found {sigma}; give the standard deviation of the wheel's readings in m/s (encoder noise times the radius, plus slip), e.g. `{KEY}: 0.02`"
                ),
            );
            return None;
        }
        if !super::odometry_reads(&params?, driven?) {
            let mut p = w.at();
            p.push(Seg::Key(KEY));
            self.report(
                p,
                Target::Key,
                w.subject(),
                format!(
                    "`{KEY}` weighs a wheel's readings in the odometry, but this wheel is neither driven nor steered, so the odometry reads nothing of it; remove the key"
                ),
            );
            return None;
        }
        Some(Some(sigma))
    }

    fn wheel_name(&mut self, w: &WheelCx) -> Option<String> {
        let name = match w.get("name") {
            None => {
                self.missing(
                    &w.at(),
                    "name",
                    w.subject(),
                    "a unique identifier, e.g. `name: left`",
                );
                return None;
            }
            Some(n) => self.identifier(n, w.here("name"), w.subject(), "wheel name")?,
        };
        self.check_name_length(w, name)
    }

    /// Generated error types carry the name of the wheel at fault inline, in a buffer of
    /// fixed size, so that reporting an error never allocates: the name must fit.
    fn check_name_length(&mut self, w: &WheelCx, name: String) -> Option<String> {
        // An identifier is ASCII: its length in bytes is its length in characters.
        let n = name.len();
        if n > MAX_NAME_LENGTH {
            self.report(
                w.here("name"),
                Target::Value,
                w.subject(),
                format!(
                    "wheel name `{name}` is {n} characters long: use at most {MAX_NAME_LENGTH} (error types carry the wheel's name inline, without allocating)"
                ),
            );
            return None;
        }
        Some(name)
    }

    fn wheel_kind(&mut self, w: &WheelCx) -> Option<WheelKind> {
        match w.get("kind") {
            None => {
                self.missing(&w.at(), "kind", w.subject(), &format!("one of {KINDS}"));
                None
            }
            Some(Value::String(k)) => {
                let kind = WHEEL_KINDS.iter().copied().find(|kind| kind.as_str() == k);
                if kind.is_none() {
                    self.report(
                        w.here("kind"),
                        Target::Value,
                        w.subject(),
                        format!("unknown kind `{k}`: expected {KINDS}"),
                    );
                }
                kind
            }
            Some(other) => {
                let found = describe(other);
                self.report(
                    w.here("kind"),
                    Target::Value,
                    w.subject(),
                    format!("`kind` must be {KINDS}, found {found}"),
                );
                None
            }
        }
    }

    /// A key of another kind is a mistake about what the wheel is (or a leftover from
    /// changing `kind`): reading it would give a parameter the equations never use, and
    /// ignoring it would hide the mistake.
    fn check_kind_keys(&mut self, w: &WheelCx, kind: WheelKind) {
        for key in w.map.keys().filter_map(Value::as_str) {
            if let Some((kinds, why)) = key_kinds(key)
                && !kinds.contains(&kind)
            {
                let mut p = w.at();
                p.push(Seg::OwnedKey(key.to_string()));
                self.report(
                    p,
                    Target::Key,
                    w.subject(),
                    format!(
                        "`{key}` does not belong to a {} wheel: {why}; remove it or change `kind`",
                        kind.as_str()
                    ),
                );
            }
        }
    }

    /// `beta` as given: `Some(None)` when it is absent and the kind has a default (see
    /// [`Checker::initial_angle`]), `None` after a problem.
    fn beta(&mut self, w: &WheelCx, kind: Option<WheelKind>) -> Option<Option<f64>> {
        match w.get("beta") {
            None => match kind {
                Some(k @ (WheelKind::Fixed | WheelKind::Swedish)) => {
                    self.missing(
                        &w.at(),
                        "beta",
                        w.subject(),
                        &format!("a {} wheel needs its constant axle angle", k.as_str()),
                    );
                    None
                }
                _ => Some(None),
            },
            Some(b) => self.angle(b, w.here("beta"), w.subject(), "beta").map(Some),
        }
    }

    /// An orientable or castor wheel's `beta` is only where it starts, so it may be left
    /// out; the wheel must then start at an angle it can reach: 0, or the middle of its
    /// `steering_range` when 0 is outside it (a car described X forward steers about
    /// 90 degrees). A `beta` given outside the range is a mistake in the file.
    fn initial_angle(&mut self, w: &WheelCx, params: KindParams, beta: Option<f64>) -> Option<f64> {
        let KindParams::Orientable { steering_range: Some((lo, hi)) } = params else {
            return Some(beta.unwrap_or(0.0));
        };
        let inside = |b: f64| (lo..=hi).contains(&b);
        match beta {
            None if inside(0.0) => Some(0.0),
            // Halves first: the sum of two huge angles could overflow.
            None => Some(0.5 * lo + 0.5 * hi),
            Some(b) if inside(b) => Some(b),
            Some(b) => {
                self.report(
                    w.here("beta"),
                    Target::Value,
                    w.subject(),
                    format!(
                        "initial angle beta = {b} rad is outside steering_range [{lo}, {hi}] rad: give a `beta` inside the range"
                    ),
                );
                None
            }
        }
    }

    fn orientable(&mut self, w: &WheelCx) -> Option<KindParams> {
        let steering_range = match w.get("steering_range") {
            None => None,
            Some(r) => Some(self.range(r, w.here("steering_range"), w.subject())?),
        };
        Some(KindParams::Orientable { steering_range })
    }

    fn castor(&mut self, w: &WheelCx) -> Option<KindParams> {
        let offset = match w.get("offset") {
            None => {
                self.missing(
                    &w.at(),
                    "offset",
                    w.subject(),
                    "the steering-link length d != 0 (paper Fig. 1)",
                );
                None
            }
            Some(d) => self.castor_offset(w, d),
        };
        let delta = match w.get("delta") {
            None => Some(0.0),
            Some(v) => self.castor_delta(w, v),
        };
        let steered = match w.get("steered") {
            None => Some(false),
            Some(s) => self.boolean(s, w.here("steered"), w.subject(), "steered"),
        };
        Some(KindParams::Castor { offset: offset?, delta: delta?, steered: steered? })
    }

    /// A castor with no offset is a centred orientable wheel, and eqs. 17, 18 divide by d.
    fn castor_offset(&mut self, w: &WheelCx, v: &Value) -> Option<f64> {
        let d = self.length(v, w.here("offset"), w.subject(), "offset")?;
        if d.abs() < ZERO_TOLERANCE {
            self.report(
                w.here("offset"),
                Target::Value,
                w.subject(),
                "offset must be non-zero (a castor with d = 0 is a centred orientable wheel: use kind: orientable)".to_string(),
            );
            return None;
        }
        Some(d)
    }

    /// With delta = +/-90 degrees the wheel cannot roll in its steering direction, and
    /// eqs. 17, 18 divide by cos(delta).
    fn castor_delta(&mut self, w: &WheelCx, v: &Value) -> Option<f64> {
        let delta = self.angle(v, w.here("delta"), w.subject(), "delta")?;
        if delta.cos().abs() < ZERO_TOLERANCE {
            self.report(
                w.here("delta"),
                Target::Value,
                w.subject(),
                "cos(delta) must be non-zero: with delta = +/-90 degrees the wheel cannot roll in its steering direction (eqs. 17, 18 divide by cos(delta)); use a delta between -90 and 90 degrees".to_string(),
            );
            return None;
        }
        Some(delta)
    }

    fn swedish(&mut self, w: &WheelCx) -> Option<KindParams> {
        let gamma = match w.get("gamma") {
            None => {
                self.missing(
                    &w.at(),
                    "gamma",
                    w.subject(),
                    "the roller angle (45 degrees: mecanum, 90 degrees: omni)",
                );
                None
            }
            Some(v) => self.swedish_gamma(w, v),
        };
        let roller_radius = match w.get("roller_radius") {
            None => {
                self.missing(
                    &w.at(),
                    "roller_radius",
                    w.subject(),
                    "the roller radius r_r > 0, in metres",
                );
                None
            }
            Some(r) => self.positive(
                r,
                w.here("roller_radius"),
                w.subject(),
                "roller_radius",
                "the roller radius r_r",
            ),
        };
        Some(KindParams::Swedish { gamma: gamma?, roller_radius: roller_radius? })
    }

    /// Rollers parallel to the wheel make it a plain fixed wheel, and eqs. 19, 20 divide
    /// by sin(gamma).
    fn swedish_gamma(&mut self, w: &WheelCx, v: &Value) -> Option<f64> {
        let gamma = self.angle(v, w.here("gamma"), w.subject(), "gamma")?;
        if gamma.sin().abs() < ZERO_TOLERANCE {
            self.report(
                w.here("gamma"),
                Target::Value,
                w.subject(),
                "sin(gamma) must be non-zero: rollers parallel to the wheel make it a plain fixed wheel (eqs. 19, 20 divide by sin(gamma)); use e.g. 45 degrees (mecanum) or 90 degrees (omni), or kind: fixed".to_string(),
            );
            return None;
        }
        Some(gamma)
    }

    fn position(&mut self, w: &WheelCx) -> Option<(f64, f64)> {
        let subject = w.subject();
        let path = w.here("position");
        let Some(v) = w.get("position") else {
            self.missing(
                &w.at(),
                "position",
                subject,
                "polar `{l: L, alpha: A}` or Cartesian `{x: X, y: Y}`, in frame R, metres",
            );
            return None;
        };
        let Some(map) = v.as_mapping() else {
            let found = describe(v);
            self.report(
                path,
                Target::Value,
                subject,
                format!(
                    "`position` must be `{{l: L, alpha: A}}` or `{{x: X, y: Y}}`, found {found}"
                ),
            );
            return None;
        };
        let has = |k: &str| map.contains_key(k);
        let sub = |k: &'static str| join(&path, k);
        let polar = has("l") || has("alpha");
        let cartesian = has("x") || has("y");
        if polar && cartesian {
            self.report(path, Target::Value, subject, "`position` mixes polar (`l`, `alpha`) and Cartesian (`x`, `y`) keys: use `{l: L, alpha: A}` or `{x: X, y: Y}`".to_string());
            return None;
        }
        let allowed: &[&str] = if polar { &["l", "alpha"] } else { &["x", "y"] };
        let before = self.problems.len();
        self.unknown_keys(map, &path, allowed, subject);
        let (a, b) = (allowed[0], allowed[1]);
        for k in [a, b] {
            if !has(k) {
                self.missing(&path, k, subject, &format!("a position is `{{{a}: .., {b}: ..}}`"));
            }
        }
        if self.problems.len() > before {
            return None;
        }
        if polar {
            let l = self.length(&map["l"], sub("l"), subject, "l");
            let alpha = self.angle(&map["alpha"], sub("alpha"), subject, "alpha");
            let l = l?;
            if l < 0.0 {
                self.report(sub("l"), Target::Value, subject, format!("`l` is a distance and must be >= 0, found {l}; turn `alpha` by half a turn instead"));
                return None;
            }
            let alpha = alpha?;
            Some((l * alpha.cos(), l * alpha.sin()))
        } else {
            let x = self.length(&map["x"], sub("x"), subject, "x");
            let y = self.length(&map["y"], sub("y"), subject, "y");
            Some((x?, y?))
        }
    }

    fn range(&mut self, v: &Value, path: Vec<Seg>, subject: Option<&str>) -> Option<(f64, f64)> {
        let items = match v.as_sequence() {
            Some(s) if s.len() == 2 => s,
            _ => {
                let found = describe(v);
                self.report(
                    path,
                    Target::Value,
                    subject,
                    format!("`steering_range` must be `[min, max]`, found {found}"),
                );
                return None;
            }
        };
        let item = |i: usize| {
            let mut p = path.clone();
            p.push(Seg::Index(i));
            p
        };
        let lo = self.angle(&items[0], item(0), subject, "steering_range");
        let hi = self.angle(&items[1], item(1), subject, "steering_range");
        let (lo, hi) = (lo?, hi?);
        if lo >= hi {
            let what = if lo == hi { "is empty" } else { "has min > max" };
            self.report(
                path,
                Target::Value,
                subject,
                format!("`steering_range` [{lo}, {hi}] {what}: give `[min, max]` with min < max (a wheel that cannot steer is kind: fixed)"),
            );
            return None;
        }
        Some((lo, hi))
    }
}
