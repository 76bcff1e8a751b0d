//! The top-level `skid_steer` block (docs/description.md, "Skid steer") and the rules
//! it puts on the wheels. Classifying and solving a skid-steer robot is not done here.

use super::Checker;
use super::keys::SKID_STEER_KEYS;
use super::values::join;
use super::wheel::WheelCx;
use crate::locate::{Seg, Target};
use serde_yaml::Value;
use std::f64::consts::PI;

/// Two axles whose angles `beta` differ by less than this (radians, modulo a half turn)
/// are parallel.
pub const AXLE_TOLERANCE: f64 = 1.0e-9;

/// Whether two wheel axles of angles `a` and `b` (radians) are parallel: equal modulo
/// 180 degrees, to [`AXLE_TOLERANCE`].
pub fn parallel_axles(a: f64, b: f64) -> bool {
    let d = (a - b).rem_euclid(PI);
    d.min(PI - d) <= AXLE_TOLERANCE
}

/// `skid_steer: {icr_factor: CHI}`: the robot turns by skidding its fixed wheels, all on
/// parallel axles, and is modelled as the equivalent differential drive of Mandow et
/// al., "Experimental kinematics for wheeled skid-steer mobile robots", IROS 2007.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SkidSteer {
    /// CHI >= 1 (finite): the expansion of the treads' instantaneous centres of rotation.
    /// 1 (the default) is the ideal no-skid model; larger values are measured.
    pub icr_factor: f64,
}

impl Default for SkidSteer {
    fn default() -> Self {
        SkidSteer { icr_factor: 1.0 }
    }
}

impl Checker<'_> {
    /// The `skid_steer` block itself (its rules on the wheels are
    /// [`Checker::check_skid_steer_kinds`] and [`Checker::check_skid_steer_axles`]).
    pub(super) fn skid_steer(&mut self, v: &Value) -> Option<SkidSteer> {
        let path = [Seg::Key("skid_steer")];
        let map = self.block(v, &path, None, "skid_steer", SKID_STEER_KEYS)?;
        let icr_factor = match map.get("icr_factor") {
            None => Some(1.0),
            Some(chi) => self.icr_factor(chi, join(&path, "icr_factor")),
        };
        Some(SkidSteer { icr_factor: icr_factor? })
    }

    /// CHI scales each wheel's lever about the virtual axle: below 1 it would contract
    /// the treads' instantaneous centres of rotation, which skidding never does.
    fn icr_factor(&mut self, v: &Value, path: Vec<Seg>) -> Option<f64> {
        let chi = self.number(v, path.clone(), None, "icr_factor")?;
        if chi < 1.0 {
            self.report(
                path,
                Target::Value,
                None,
                format!(
                    "`icr_factor` must be at least 1, found {chi}: CHI = 1 is the ideal no-skid model, larger values the measured expansion of the treads' instantaneous centres of rotation (Mandow et al., IROS 2007); omit it for 1"
                ),
            );
            return None;
        }
        Some(chi)
    }

    /// The skid-steer model replaces fixed wheels on parallel axles by one virtual
    /// differential axle; it has no place for the constraints of orientable, castor or
    /// Swedish wheels. Checked on the raw entries, so that it is reported even when the
    /// wheel has other problems.
    pub(super) fn check_skid_steer_kinds(&mut self, list: &[Value]) {
        for (i, entry) in list.iter().enumerate() {
            let Some(map) = entry.as_mapping() else { continue };
            let Some(kind) = map.get("kind").and_then(Value::as_str) else { continue };
            if !matches!(kind, "orientable" | "castor" | "swedish") {
                continue;
            }
            let w = WheelCx::new(i, map);
            self.report(
                w.here("kind"),
                Target::Value,
                w.subject(),
                format!(
                    "`kind: {kind}` may not be combined with `skid_steer`: the skid-steer model (an equivalent differential drive, Mandow et al., IROS 2007) has fixed wheels on parallel axles only; make this wheel `kind: fixed` or remove `skid_steer`"
                ),
            );
        }
    }

    /// A skid-steer robot's wheels share one rolling direction, and their virtual axle
    /// is parallel to every real one: axles that are not all parallel leave no direction
    /// the robot could roll in without every wheel sliding sideways. Checked on the raw
    /// entries, against the first fixed wheel with a valid `beta`.
    pub(super) fn check_skid_steer_axles(&mut self, list: &[Value]) {
        let unit = if self.degrees { "degrees" } else { "rad" };
        let mut first: Option<(f64, String, String)> = None; // beta (rad), as written, subject
        for (i, entry) in list.iter().enumerate() {
            let Some(map) = entry.as_mapping() else { continue };
            if map.get("kind").and_then(Value::as_str) != Some("fixed") {
                continue;
            }
            let Some(Value::Number(n)) = map.get("beta") else { continue };
            let Some(b) = n.as_f64().filter(|b| b.is_finite()) else { continue };
            let beta = if self.degrees { b.to_radians() } else { b };
            let w = WheelCx::new(i, map);
            let Some((beta0, written0, first_wheel)) = &first else {
                first = Some((beta, n.to_string(), w.subject.clone()));
                continue;
            };
            if !parallel_axles(beta, *beta0) {
                self.report(
                    w.here("beta"),
                    Target::Value,
                    w.subject(),
                    format!(
                        "this fixed wheel's axle (beta = {n} {unit}) is not parallel to the axle of {first_wheel} (beta = {written0} {unit}): with `skid_steer` every axle must be parallel (equal `beta` modulo 180 degrees); give this wheel the same `beta` as {first_wheel}, or remove `skid_steer`"
                    ),
                );
            }
        }
    }
}
