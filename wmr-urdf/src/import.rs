//! URDF in, wmr description (YAML, version 1.1) out.
//!
//! The joint tree is posed at every joint's zero position and expressed in the base
//! link's frame, whose origin projected on the ground is the origin of R. A wheel is a
//! `continuous` joint turning about a horizontal axis; the nearest `revolute` or
//! `continuous` joint above it turning about a vertical axis is its steering. What the
//! URDF cannot say (a roller angle, a radius without a collision cylinder or sphere) is
//! asked for by options, named by the URDF joint.

use crate::emit;
use crate::error::ImportError;
use crate::math::{Pose, V3, wrap};
use crate::urdf::{At, Geometry, Joint, JointKind, Link, Urdf};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// How far (radians) a wheel's spin axis may tilt out of the ground plane, and a
/// steering axis from the vertical; also the tolerance for a collision cylinder being
/// coaxial with its joint. 15 degrees admits cambered wheels and the `1.57`-for-pi/2
/// of hand-written URDFs, and nothing that is meant otherwise.
pub const AXIS_TOLERANCE: f64 = 15.0 * PI / 180.0;

/// A wheel centre within this horizontal distance (metres) of its steering axis is a
/// centred orientable wheel; farther, a castor with that offset.
pub const CENTRED_TOLERANCE: f64 = 1.0e-3;

/// The default roller radius of a Swedish wheel, as a fraction of the wheel radius
/// (wmr only uses it for the rollers' own rate, which nothing measures).
pub const DEFAULT_ROLLER_FRACTION: f64 = 0.25;

/// What the URDF does not say, and choices of the import.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportOptions {
    /// The link whose frame is R (its origin projected on the ground); default: the
    /// root link.
    pub base: Option<String>,
    /// Roller angles (radians) of Swedish wheels, keyed by the wheel's URDF joint name
    /// (`--gamma JOINT=ANGLE`): a wheel named here is Swedish.
    pub gammas: Vec<(String, f64)>,
    /// Wheel radii (metres) keyed by URDF joint name (`--radius JOINT=R`), for wheels
    /// whose link has no collision cylinder or sphere; they override the collision.
    pub radii: Vec<(String, f64)>,
    /// Roller radius of Swedish wheels as a fraction of the wheel radius.
    pub roller_fraction: f64,
    /// URDF joints to leave out (spin or steering joints that are no wheels).
    pub ignore: Vec<String>,
    /// Import fixed wheels on parallel axles as skid steer even where the URDF mentions
    /// mecanum wheels.
    pub skid_steer: bool,
}

impl Default for ImportOptions {
    fn default() -> Self {
        ImportOptions {
            base: None,
            gammas: Vec::new(),
            radii: Vec::new(),
            roller_fraction: DEFAULT_ROLLER_FRACTION,
            ignore: Vec::new(),
            skid_steer: false,
        }
    }
}

/// An imported description.
#[derive(Clone, Debug, PartialEq)]
pub struct Import {
    /// The wmr description (YAML, version 1.1), with a comment per wheel naming the
    /// joints it came from and the notes at the top.
    pub yaml: String,
    /// What was left out, assumed or is to be checked, one sentence each.
    pub notes: Vec<String>,
}

/// Reads a URDF and describes its wheels for wmr. `file` names it in errors.
///
/// ```
/// let urdf = r#"<robot name="Diff Bot">
///   <link name="base"/>
///   <link name="l"><collision><geometry><cylinder radius="0.1" length="0.02"/></geometry></collision></link>
///   <link name="r"><collision><geometry><cylinder radius="0.1" length="0.02"/></geometry></collision></link>
///   <joint name="left" type="continuous"><parent link="base"/><child link="l"/>
///     <origin xyz="0 0.2 0.1" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
///   <joint name="right" type="continuous"><parent link="base"/><child link="r"/>
///     <origin xyz="0 -0.2 0.1" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
/// </robot>"#;
/// let import = wmr_urdf::import("bot.urdf", urdf, &Default::default()).unwrap();
/// assert!(import.yaml.contains("name: diff_bot\n"));
/// let model = wmr_model::Model::parse("bot.yaml", &import.yaml).unwrap();
/// assert_eq!(model.class.robot_type.number(), 2);
/// ```
pub fn import(file: &str, text: &str, options: &ImportOptions) -> Result<Import, ImportError> {
    // Every error quotes the line it names (as a description's errors do).
    import_text(file, text, options).map_err(|e| {
        let (line, column) = (e.line, e.column);
        let note = e.note.clone();
        let mut quoted =
            crate::error::diagnostic(&e.file, text, line, column, e.subject, e.message);
        quoted.note = note;
        quoted
    })
}

fn import_text(file: &str, text: &str, options: &ImportOptions) -> Result<Import, ImportError> {
    let urdf = crate::urdf::parse(file, text)?;
    let tree = Tree::new(file, &urdf, options)?;
    let mut cx = Importer { file, urdf: &urdf, tree: &tree, options, notes: Vec::new() };
    let robot = cx.robot()?;
    let yaml = robot.render(file, &urdf, &tree, &cx.notes);
    // The description must be one wmr accepts, read back as `wmr` reads it.
    if let Err(errors) = wmr_model::Model::parse(file, &yaml) {
        let what: Vec<String> = errors
            .0
            .iter()
            .map(|d| {
                let s = d.subject.as_ref().map_or(String::new(), |s| format!("{s}: "));
                format!("{s}{}", d.message)
            })
            .collect();
        return Err(crate::error::diagnostic(
            file,
            "",
            0,
            0,
            None,
            format!(
                "the imported wheels make no robot wmr accepts: {}{}",
                what.join("; "),
                if cx.notes.is_empty() {
                    String::new()
                } else {
                    format!(" (import notes: {})", cx.notes.join(" "))
                }
            ),
        ));
    }
    Ok(Import { yaml, notes: std::mem::take(&mut cx.notes) })
}

/// The joint tree posed at zero, in the base frame.
struct Tree {
    base: usize,
    /// Per link: the joint whose child it is.
    parent_joint: Vec<Option<usize>>,
    /// Per link: its frame in the base frame; `None` when the base is not above it.
    in_base: Vec<Option<Pose>>,
}

impl Tree {
    fn new(file: &str, urdf: &Urdf, options: &ImportOptions) -> Result<Tree, ImportError> {
        let err = |at: At, subject: Option<String>, message: String| {
            crate::error::diagnostic(
                file,
                "",
                at.line as usize,
                at.column as usize,
                subject,
                message,
            )
        };
        let link_index = |name: &str| urdf.links.iter().position(|l| l.name == name);
        let mut parent_joint: Vec<Option<usize>> = vec![None; urdf.links.len()];
        for (j, joint) in urdf.joints.iter().enumerate() {
            let Some(c) = link_index(&joint.child) else { continue };
            if let Some(first) = parent_joint[c] {
                return Err(err(
                    joint.at,
                    Some(format!("joint \"{}\"", joint.name)),
                    format!(
                        "link \"{}\" is already the child of joint \"{}\" (line {}): a URDF is a tree, each link has one parent",
                        joint.child, urdf.joints[first].name, urdf.joints[first].at.line
                    ),
                ));
            }
            parent_joint[c] = Some(j);
        }
        // Every link must reach a root in at most as many steps as there are links.
        let parent_link =
            |l: usize| parent_joint[l].and_then(|j| link_index(&urdf.joints[j].parent));
        for start in 0..urdf.links.len() {
            let mut l = start;
            for step in 0..=urdf.links.len() {
                match parent_link(l) {
                    Some(p) => l = p,
                    None => break,
                }
                if step == urdf.links.len() {
                    let link = &urdf.links[start];
                    return Err(err(
                        link.at,
                        Some(format!("link \"{}\"", link.name)),
                        "the joints above this link form a cycle: a URDF is a tree".to_string(),
                    ));
                }
            }
        }
        let roots: Vec<usize> =
            (0..urdf.links.len()).filter(|&l| parent_joint[l].is_none()).collect();
        let base = match &options.base {
            Some(name) => link_index(name).ok_or_else(|| {
                let names: Vec<&str> = urdf.links.iter().take(12).map(|l| l.name.as_str()).collect();
                err(At::default(), None, format!("--base names link \"{name}\", which this URDF does not define (its links include {})", names.join(", ")))
            })?,
            None => match roots.as_slice() {
                [r] => *r,
                [] => return Err(err(urdf.name_at, None, "the URDF defines no link".to_string())),
                many => {
                    let names: Vec<String> = many.iter().map(|&l| format!("\"{}\"", urdf.links[l].name)).collect();
                    return Err(err(
                        urdf.links[many[1]].at,
                        None,
                        format!("the URDF has {} root links ({}): join them with joints, or name the base with --base", many.len(), names.join(", ")),
                    ));
                }
            },
        };
        // Poses in the base frame: walk up from each link to the base, composing the
        // joint origins (every joint at zero).
        let mut in_base = vec![None; urdf.links.len()];
        for (l, slot) in in_base.iter_mut().enumerate() {
            let mut chain = Vec::new();
            let mut k = l;
            let mut reached = k == base;
            while !reached {
                let Some(j) = parent_joint[k] else { break };
                chain.push(j);
                match link_index(&urdf.joints[j].parent) {
                    Some(p) => k = p,
                    None => break,
                }
                reached = k == base;
            }
            if reached {
                let mut pose = Pose::IDENTITY;
                for &j in chain.iter().rev() {
                    pose = pose.then(urdf.joints[j].origin);
                }
                *slot = Some(pose);
            }
        }
        Ok(Tree { base, parent_joint, in_base })
    }

    /// The joint's frame (its child link's, at zero) in the base frame.
    fn joint_pose(&self, urdf: &Urdf, j: usize) -> Option<Pose> {
        let joint = &urdf.joints[j];
        let p = urdf.links.iter().position(|l| l.name == joint.parent)?;
        Some(self.in_base[p]?.then(joint.origin))
    }

    /// The joint's axis in the base frame.
    fn joint_axis(&self, urdf: &Urdf, j: usize) -> Option<V3> {
        Some(self.joint_pose(urdf, j)?.rotation * urdf.joints[j].axis)
    }

    /// The joints from the base down to (and without) joint `j`, nearest first.
    fn above(&self, urdf: &Urdf, j: usize) -> Vec<usize> {
        let mut out = Vec::new();
        let mut l = urdf.links.iter().position(|l| l.name == urdf.joints[j].parent);
        while let Some(k) = l {
            if k == self.base {
                break;
            }
            let Some(pj) = self.parent_joint[k] else { break };
            out.push(pj);
            l = urdf.links.iter().position(|x| x.name == urdf.joints[pj].parent);
            if out.len() > urdf.joints.len() {
                break;
            }
        }
        out
    }
}

fn vertical(a: V3) -> bool {
    a.2.abs() >= AXIS_TOLERANCE.cos()
}

fn horizontal(a: V3) -> bool {
    a.2.abs() <= AXIS_TOLERANCE.sin()
}

/// The angle of the projected axis `a` on the ground, as a wmr axle angle beta in
/// [0, pi): the representative whose rolling direction (sin beta, -cos beta) points
/// forward (+X), so that an X-forward robot's wheels have beta = pi/2 and roll forward
/// with phi_dot > 0. Returns beta and whether positive rotation about `a` is negative
/// phi_dot (`actuator.drive.inverted`).
fn axle_angle(a: V3) -> (f64, bool) {
    let theta = a.1.atan2(a.0);
    let mut beta = theta.rem_euclid(PI);
    if PI - beta < emit::RESIDUE {
        beta = 0.0;
    }
    let inverted = (theta - beta).cos() < 0.0;
    (beta, inverted)
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Fixed,
    Swedish { gamma: f64 },
    Orientable,
    Castor { offset: f64, delta: f64 },
}

/// One imported wheel.
#[derive(Clone, Debug)]
struct Wheel {
    name: String,
    /// The spin joint; `None` for a wheel that hangs on its steering joint.
    spin: Option<usize>,
    steer: Option<usize>,
    kind: Kind,
    /// Position in R: the wheel centre (castor: its steering axis) on the ground.
    x: f64,
    y: f64,
    /// The wheel centre's height, and the lowest point of its rim.
    contact_z: f64,
    radius: f64,
    /// Where the radius came from, for the comment.
    radius_from: &'static str,
    beta: f64,
    drive_inverted: bool,
    driven: bool,
    steering_range: Option<(f64, f64)>,
    /// Castor: whether its steering is actuated (`steered`).
    steered: bool,
    /// `actuator.steer`: (inverted, zero), for steered or sensed steering.
    steer_actuator: Option<(bool, f64)>,
}

struct Robot {
    name: String,
    wheels: Vec<Wheel>,
    /// `Some(chi)`: a skid-steer robot.
    skid_steer: Option<f64>,
    /// Swedish wheels' roller radius over wheel radius.
    roller_fraction: f64,
}

struct Importer<'a> {
    file: &'a str,
    urdf: &'a Urdf,
    tree: &'a Tree,
    options: &'a ImportOptions,
    notes: Vec<String>,
}

/// A usable collision of a wheel link: radius and centre in the base frame.
enum Rim {
    Found { radius: f64, centre: V3, shape: &'static str },
    NoCollision,
    Unusable(String),
}

impl<'a> Importer<'a> {
    fn err(&self, at: At, subject: Option<String>, message: String) -> ImportError {
        crate::error::diagnostic(
            self.file,
            "",
            at.line as usize,
            at.column as usize,
            subject,
            message,
        )
    }

    fn joint_subject(&self, j: usize) -> Option<String> {
        Some(format!("joint \"{}\"", self.urdf.joints[j].name))
    }

    fn link_of(&self, name: &str) -> Option<usize> {
        self.urdf.links.iter().position(|l| l.name == name)
    }

    fn joint_named(&self, name: &str) -> Option<usize> {
        self.urdf.joints.iter().position(|j| j.name == name)
    }

    /// Whether joint `j` is commanded (sensed), itself or through the joint it mimics.
    fn interface(&self, j: usize, list: &[String]) -> bool {
        let mut k = j;
        for _ in 0..=self.urdf.joints.len() {
            let joint = &self.urdf.joints[k];
            if list.contains(&joint.name) {
                return true;
            }
            match joint.mimic.as_ref().and_then(|(leader, _)| self.joint_named(leader)) {
                Some(l) => k = l,
                None => return false,
            }
        }
        false
    }

    fn commanded(&self, j: usize) -> bool {
        self.interface(j, &self.urdf.interfaces.commanded)
    }

    fn sensed(&self, j: usize) -> bool {
        self.interface(j, &self.urdf.interfaces.sensed) || self.commanded(j)
    }

    /// The largest collision cylinder coaxial with `axis` or sphere of `link`.
    fn rim(&self, link: &Link, pose: Pose, axis: V3) -> Rim {
        if link.collisions.is_empty() {
            return Rim::NoCollision;
        }
        let mut best: Option<(f64, V3, &'static str)> = None;
        let mut seen = Vec::new();
        for c in &link.collisions {
            let frame = pose.then(c.origin);
            let found = match c.geometry {
                Geometry::Cylinder { radius, .. } => {
                    let along = frame.rotation.z_axis().dot(axis).abs();
                    if along >= AXIS_TOLERANCE.cos() {
                        Some((radius, "collision cylinder"))
                    } else {
                        seen.push(format!(
                            "a cylinder whose axis is {:.0} degrees off the joint axis",
                            along.clamp(-1.0, 1.0).acos().to_degrees()
                        ));
                        None
                    }
                }
                Geometry::Sphere { radius } => Some((radius, "collision sphere")),
                Geometry::Box { .. } => {
                    seen.push("a box".to_string());
                    None
                }
                Geometry::Other(ref g) => {
                    seen.push(format!("a {g}"));
                    None
                }
            };
            if let Some((r, shape)) = found
                && best.is_none_or(|(b, _, _)| r > b)
            {
                best = Some((r, frame.translation, shape));
            }
        }
        match best {
            Some((radius, centre, shape)) => Rim::Found { radius, centre, shape },
            None => Rim::Unusable(seen.join(", ")),
        }
    }

    fn robot(&mut self) -> Result<Robot, ImportError> {
        let urdf = self.urdf;
        let tree = self.tree;
        // Options must name joints that are there, with usable numbers.
        for (what, list) in [("--radius", &self.options.radii), ("--gamma", &self.options.gammas)] {
            for (name, v) in list {
                let Some(j) = self.joint_named(name) else {
                    return Err(self.err(
                        At::default(),
                        None,
                        format!("{what} names joint \"{name}\", which this URDF does not define"),
                    ));
                };
                if !v.is_finite() || (what == "--radius" && *v <= 0.0) {
                    return Err(self.err(
                        urdf.joints[j].at,
                        self.joint_subject(j),
                        format!(
                            "{what} {name}={v}: expected a finite{} number",
                            if what == "--radius" { ", positive" } else { "" }
                        ),
                    ));
                }
            }
        }
        if !(self.options.roller_fraction.is_finite() && self.options.roller_fraction > 0.0) {
            return Err(self.err(
                At::default(),
                None,
                format!(
                    "the roller fraction must be positive, found {}",
                    self.options.roller_fraction
                ),
            ));
        }
        for name in &self.options.ignore {
            if self.joint_named(name).is_none() {
                return Err(self.err(
                    At::default(),
                    None,
                    format!("--ignore names joint \"{name}\", which this URDF does not define"),
                ));
            }
        }
        let options = self.options;
        let ignored = |j: usize| options.ignore.contains(&urdf.joints[j].name);
        let named = |j: usize| {
            find(&options.radii, &urdf.joints[j].name).is_some()
                || find(&options.gammas, &urdf.joints[j].name).is_some()
        };

        let mut wheels: Vec<Wheel> = Vec::new();
        let mut used_steering: Vec<usize> = Vec::new();
        // Links that belong to a wheel (its link and everything below its joints).
        let mut wheel_links: Vec<usize> = Vec::new();

        for (j, joint) in urdf.joints.iter().enumerate() {
            if ignored(j) {
                continue;
            }
            let Some(axis) = tree.joint_axis(urdf, j) else {
                if joint.kind == JointKind::Continuous && horizontal(joint.axis) {
                    self.notes.push(format!(
                        "joint \"{}\" is not below the base link \"{}\": left out.",
                        joint.name, urdf.links[tree.base].name
                    ));
                }
                if named(j) {
                    return Err(self.err(
                        joint.at,
                        self.joint_subject(j),
                        format!(
                            "the joint is not below the base link \"{}\"",
                            urdf.links[tree.base].name
                        ),
                    ));
                }
                continue;
            };
            if joint.kind != JointKind::Continuous {
                if named(j) {
                    return Err(self.err(
                        joint.at,
                        self.joint_subject(j),
                        format!(
                            "a wheel's spin joint is `continuous`; this one is `{}`",
                            joint.kind.as_str()
                        ),
                    ));
                }
                continue;
            }
            if vertical(axis) {
                if named(j) {
                    return Err(self.err(
                        joint.at,
                        self.joint_subject(j),
                        "its axis is vertical: a steering joint, not a wheel's spin".to_string(),
                    ));
                }
                continue;
            }
            if !horizontal(axis) {
                let tilt = axis.2.abs().clamp(0.0, 1.0).asin().to_degrees();
                if named(j) {
                    return Err(self.err(joint.at, self.joint_subject(j), format!("its axis is tilted {tilt:.1} degrees out of the ground plane: a wheel spins about a horizontal axis (within {:.0} degrees)", AXIS_TOLERANCE.to_degrees())));
                }
                self.notes.push(format!("continuous joint \"{}\" turns about an axis tilted {tilt:.1} degrees out of the ground plane: not a wheel, left out.", joint.name));
                continue;
            }
            let pose = tree.joint_pose(urdf, j).unwrap_or(Pose::IDENTITY);
            let Some(link) = self.link_of(&joint.child) else { continue };
            let origin = pose.translation;
            let (radius, centre, radius_from) = match (
                find(&options.radii, &joint.name),
                self.rim(&urdf.links[link], pose, axis),
            ) {
                (Some(r), _) => (r, origin, "--radius"),
                (None, Rim::Found { radius, centre, shape }) => (radius, centre, shape),
                (None, Rim::NoCollision) => {
                    self.notes.push(format!(
                        "continuous joint \"{}\": link \"{}\" has no collision, so the wheel does not touch the ground (a virtual or visual-only wheel): left out; give --radius {}=R to include it.",
                        joint.name, joint.child, joint.name
                    ));
                    continue;
                }
                (None, Rim::Unusable(seen)) => {
                    return Err(self.err(
                        urdf.links[link].at,
                        Some(format!("link \"{}\"", joint.child)),
                        format!(
                            "the wheel of joint \"{}\" has no collision cylinder along its axis nor sphere to give its radius (it has {seen}): give it with --radius {}=R (metres), or leave the joint out with --ignore {}",
                            joint.name, joint.name, joint.name
                        ),
                    ));
                }
            };
            // The wheel centre: on the spin axis, level with the collision's centre.
            let centre = origin + axis * (centre - origin).dot(axis);
            let contact_z = centre.2 - radius * (1.0 - axis.2 * axis.2).max(0.0).sqrt();

            // Its steering: the nearest joint above turning about a vertical axis.
            let above = tree.above(urdf, j);
            let mut steering = Vec::new();
            for &k in &above {
                let kj = &urdf.joints[k];
                if matches!(kj.kind, JointKind::Floating | JointKind::Planar) {
                    return Err(self.err(kj.at, self.joint_subject(k), format!("a {} joint between the base and wheel joint \"{}\": wmr needs the wheels fixed to the base but for their spin and steering", kj.kind.as_str(), joint.name)));
                }
                if kj.kind.rotates()
                    && tree.joint_axis(urdf, k).is_some_and(vertical)
                    && !ignored(k)
                {
                    steering.push(k);
                }
            }
            if steering.len() > 1 {
                let names: Vec<String> =
                    steering.iter().map(|&k| format!("\"{}\"", urdf.joints[k].name)).collect();
                return Err(self.err(joint.at, self.joint_subject(j), format!("{} joints with vertical axes are above this wheel ({}): a wmr wheel has one steering axis; leave the others out with --ignore", steering.len(), names.join(", "))));
            }
            let steer = steering.first().copied();
            if let Some(s) = steer
                && let Some(other) = wheels.iter().find(|w| w.steer == Some(s))
            {
                return Err(self.err(urdf.joints[s].at, self.joint_subject(s), format!(
                    "this steering joint carries two wheels (\"{}\" and \"{}\"): wmr steers each wheel about its own axis",
                    other.spin.map_or("?", |o| urdf.joints[o].name.as_str()), joint.name
                )));
            }
            let gamma = find(&options.gammas, &joint.name);
            let (beta_axle, inverted) = axle_angle(axis);
            let driven_default = !self.urdf.interfaces.any;
            let mut w = Wheel {
                name: String::new(),
                spin: Some(j),
                steer,
                kind: Kind::Fixed,
                x: centre.0,
                y: centre.1,
                contact_z,
                radius,
                radius_from,
                beta: beta_axle,
                drive_inverted: inverted,
                driven: driven_default || self.commanded(j),
                steering_range: None,
                steered: false,
                steer_actuator: None,
            };
            match (steer, gamma) {
                (None, None) => {}
                (None, Some(g)) => w.kind = Kind::Swedish { gamma: g },
                (Some(s), Some(_)) => {
                    return Err(self.err(joint.at, self.joint_subject(j), format!("--gamma makes it a Swedish wheel, but steering joint \"{}\" turns it: wmr has no steered Swedish wheel", urdf.joints[s].name)));
                }
                (Some(s), None) => self.steered(&mut w, s, centre, axis)?,
            }
            if let Some(s) = steer {
                used_steering.push(s);
            }
            wheel_links.extend(self.links_below(link));
            wheels.push(w);
        }
        if let Some((name, _)) = self.options.gammas.iter().find(|(n, _)| {
            !wheels.iter().any(|w| w.spin.is_some_and(|j| urdf.joints[j].name == *n))
        }) {
            let j = self.joint_named(name).unwrap_or(0);
            return Err(self.err(
                urdf.joints[j].at,
                self.joint_subject(j),
                "--gamma names a joint that is not a wheel's spin joint".to_string(),
            ));
        }

        // The ground: the lowest rim of the wheels that have a spin joint.
        let ground = wheels.iter().map(|w| w.contact_z).fold(f64::INFINITY, f64::min);
        let tolerance = |r: f64| (0.005f64).max(0.05 * r);

        // Steering joints with a wheel-like link and no spin joint below (a wheel that
        // hangs on its steering joint and cannot roll in the model).
        for (s, joint) in urdf.joints.iter().enumerate() {
            if used_steering.contains(&s) || ignored(s) || !joint.kind.rotates() {
                continue;
            }
            let (Some(axis), Some(pose)) = (tree.joint_axis(urdf, s), tree.joint_pose(urdf, s))
            else {
                continue;
            };
            if !vertical(axis) {
                continue;
            }
            let Some(link) = self.link_of(&joint.child) else { continue };
            let mut best: Option<(f64, Pose)> = None;
            for c in &urdf.links[link].collisions {
                if let Geometry::Cylinder { radius, .. } = c.geometry {
                    let frame = pose.then(c.origin);
                    if horizontal(frame.rotation.z_axis()) && best.is_none_or(|(b, _)| radius > b) {
                        best = Some((radius, frame));
                    }
                }
            }
            let Some((radius, frame)) = best else { continue };
            let spin_axis = frame.rotation.z_axis();
            let centre = frame.translation;
            let contact_z = centre.2 - radius * (1.0 - spin_axis.2 * spin_axis.2).max(0.0).sqrt();
            if ground.is_finite() && (contact_z - ground).abs() > tolerance(radius) {
                continue;
            }
            let (beta_axle, _) = axle_angle(spin_axis);
            let mut w = Wheel {
                name: String::new(),
                spin: None,
                steer: Some(s),
                kind: Kind::Orientable,
                x: centre.0,
                y: centre.1,
                contact_z,
                radius,
                radius_from: "collision cylinder",
                beta: beta_axle,
                drive_inverted: false,
                driven: false,
                steering_range: None,
                steered: false,
                steer_actuator: None,
            };
            self.steered(&mut w, s, centre, spin_axis)?;
            if let Kind::Castor { .. } = w.kind {
                self.notes.push(format!("joint \"{}\" steers link \"{}\", a cylinder off its axis with no spin joint: not a wheel wmr can model, left out.", joint.name, joint.child));
                continue;
            }
            self.notes.push(format!(
                "joint \"{}\": link \"{}\" hangs on this steering joint with no spin joint below it: imported as an orientable wheel whose rolling is passive (driven: false).",
                joint.name, joint.child
            ));
            wheel_links.extend(self.links_below(link));
            wheels.push(w);
        }

        if wheels.is_empty() {
            return Err(self.err(urdf.name_at, None, format!(
                "no wheel found below link \"{}\": a wheel is a `continuous` joint turning about a horizontal axis, whose link has a collision cylinder or sphere (or a --radius)",
                urdf.links[tree.base].name
            )));
        }
        wheels.sort_by_key(|w| w.spin.or(w.steer).map_or(0, |j| urdf.joints[j].at.line));

        // Wheels that do not reach the ground, and ground contacts that are no wheels.
        let ground = wheels.iter().map(|w| w.contact_z).fold(f64::INFINITY, f64::min);
        for w in &wheels {
            let above = w.contact_z - ground;
            if above > tolerance(w.radius) {
                let j = w.spin.or(w.steer).unwrap_or(0);
                self.notes.push(format!(
                    "the wheel of joint \"{}\" reaches {} mm above the lowest wheel at the joints' zero positions: check that it touches the ground.",
                    urdf.joints[j].name, emit::length(above * 1000.0)
                ));
            }
        }
        self.contacts(&wheel_links, ground);
        for w in &wheels {
            // An axle a hair off a quarter turn is usually `1.57` written for pi/2.
            let off = (w.beta / FRAC_PI_2 - (w.beta / FRAC_PI_2).round()) * FRAC_PI_2;
            if off.abs() > 1e-9 && off.abs() < 5e-3 {
                let j = w.spin.or(w.steer).unwrap_or(0);
                self.notes.push(format!(
                    "the axle of joint \"{}\" is {} rad off a quarter turn (beta = {}): the URDF's angles say so (1.57 for pi/2?); kept as it is.",
                    urdf.joints[j].name, emit::number((off * 1e6).round() / 1e6), emit::angle(w.beta)
                ));
            }
        }

        // Actuation.
        if !urdf.interfaces.any {
            self.notes.push("the URDF has no <ros2_control> or <transmission>: every wheel's spin is assumed driven, castors passive.".to_string());
        }
        for (name, at) in &urdf.interfaces.unknown {
            self.notes.push(format!("line {}: <ros2_control> or <transmission> names joint \"{name}\", which the URDF does not define: ignored.", at.line));
        }
        for w in &wheels {
            if w.kind == Kind::Orientable
                && urdf.interfaces.any
                && let Some(s) = w.steer
                && !self.commanded(s)
            {
                self.notes.push(format!("steering joint \"{}\" has no command interface, but wmr actuates every orientable wheel's steering.", urdf.joints[s].name));
            }
        }
        self.mimics(&wheels);

        // Names: from the joints, wmr identifiers, unique.
        let mut taken: Vec<String> = Vec::new();
        for w in &mut wheels {
            let j = w.spin.or(w.steer).unwrap_or(0);
            let name = emit::unique(emit::identifier(&urdf.joints[j].name, "wheel"), &taken);
            if name != urdf.joints[j].name {
                self.notes.push(format!("joint \"{}\" is wheel `{name}` (wmr names are [a-z][a-z0-9_]*, unique, no Rust keyword).", urdf.joints[j].name));
            }
            taken.push(name.clone());
            w.name = name;
        }
        let name = emit::identifier(&urdf.name, "robot");

        let skid_steer = self.skid_steer(&wheels)?;
        Ok(Robot { name, wheels, skid_steer, roller_fraction: self.options.roller_fraction })
    }

    /// Every link at or below `link`.
    fn links_below(&self, link: usize) -> Vec<usize> {
        let urdf = self.urdf;
        let mut out = vec![link];
        let mut i = 0;
        while i < out.len() && out.len() <= urdf.links.len() {
            let name = &urdf.links[out[i]].name;
            for j in urdf.joints.iter().filter(|j| &j.parent == name) {
                if let Some(c) = self.link_of(&j.child)
                    && !out.contains(&c)
                {
                    out.push(c);
                }
            }
            i += 1;
        }
        out
    }

    /// Fills in a steered wheel: centred (orientable) or offset (castor), its range,
    /// its actuator's zero.
    fn steered(
        &mut self,
        w: &mut Wheel,
        s: usize,
        centre: V3,
        spin_axis: V3,
    ) -> Result<(), ImportError> {
        let urdf = self.urdf;
        let joint: &Joint = &urdf.joints[s];
        let pose = self.tree.joint_pose(urdf, s).unwrap_or(Pose::IDENTITY);
        let axis = pose.rotation * joint.axis;
        // Where the steering axis meets the wheel centre's height.
        let p = pose.translation + axis * ((centre.2 - pose.translation.2) / axis.2);
        let offset = V3(centre.0 - p.0, centre.1 - p.1, 0.0);
        let sign = if axis.2 > 0.0 { 1.0 } else { -1.0 };
        let d = offset.horizontal();
        let (beta_axle, inverted) = axle_angle(spin_axis);
        let theta_axle = spin_axis.1.atan2(spin_axis.0);
        if d <= CENTRED_TOLERANCE {
            if d > 1e-9 {
                self.notes.push(format!("the wheel under steering joint \"{}\" is {} mm off the steering axis: taken as centred (orientable).", joint.name, emit::length(d * 1000.0)));
            }
            w.kind = Kind::Orientable;
            w.beta = beta_axle;
            w.drive_inverted = inverted;
            if let (JointKind::Revolute, Some((lo, hi))) = (joint.kind, joint.limit) {
                let (a, b) = (beta_axle + sign * lo, beta_axle + sign * hi);
                let range = (a.min(b), a.max(b));
                w.steering_range = Some(range);
                if !(range.0..=range.1).contains(&beta_axle) {
                    w.beta = 0.5 * (range.0 + range.1);
                }
            }
            w.steer_actuator = Some((sign < 0.0, beta_axle));
        } else {
            // Castor (paper Fig. 1 and eq. 1, docs/equations.md): the steering link of length d
            // points from the steering axis to the wheel centre at angle beta + pi/2, and
            // the wheel's axle is at beta + delta.
            let link_angle = offset.1.atan2(offset.0);
            let beta = wrap(link_angle - FRAC_PI_2);
            let mut delta = wrap(theta_axle - beta);
            let mut flipped = false;
            if delta.abs() > FRAC_PI_2 + 1e-12 {
                delta = wrap(delta - PI);
                flipped = true;
            }
            if delta.cos().abs() < 1e-3 {
                return Err(self.err(joint.at, self.joint_subject(s), format!(
                    "its wheel's centre is {} m off the steering axis along the wheel's own axle (delta = 90 degrees): wmr's castor needs the offset across the axle (cos(delta) != 0)",
                    emit::length(d)
                )));
            }
            if joint.kind == JointKind::Revolute {
                self.notes.push(format!("castor steering joint \"{}\" has limits, which wmr's castor model does not have: ignored.", joint.name));
            }
            w.kind = Kind::Castor {
                offset: d,
                delta: if delta.abs() < emit::RESIDUE { 0.0 } else { delta },
            };
            w.x = p.0;
            w.y = p.1;
            w.beta = beta;
            w.drive_inverted = flipped;
            w.steered = self.urdf.interfaces.any && self.commanded(s);
            w.driven = self.urdf.interfaces.any && w.spin.is_some_and(|j| self.commanded(j));
            if w.steered || (self.urdf.interfaces.any && self.sensed(s)) {
                w.steer_actuator = Some((sign < 0.0, beta));
            }
        }
        Ok(())
    }

    /// Notes the links below the base (not wheels) whose collision reaches the ground:
    /// passive castors and skids, which wmr leaves out.
    fn contacts(&mut self, wheel_links: &[usize], ground: f64) {
        let urdf = self.urdf;
        for (l, link) in urdf.links.iter().enumerate() {
            if wheel_links.contains(&l) {
                continue;
            }
            let Some(pose) = self.tree.in_base[l] else { continue };
            for c in &link.collisions {
                let f = pose.then(c.origin);
                let m = f.rotation.0[2];
                let (low, what) = match c.geometry {
                    Geometry::Sphere { radius } => (
                        f.translation.2 - radius,
                        format!("a sphere of radius {}", emit::length(radius)),
                    ),
                    Geometry::Box { size } => (
                        f.translation.2
                            - 0.5
                                * (m[0].abs() * size.0 + m[1].abs() * size.1 + m[2].abs() * size.2),
                        "a box".to_string(),
                    ),
                    Geometry::Cylinder { radius, length } => {
                        let az = m[2];
                        (
                            f.translation.2
                                - radius * (1.0 - az * az).max(0.0).sqrt()
                                - 0.5 * length * az.abs(),
                            format!("a cylinder of radius {}", emit::length(radius)),
                        )
                    }
                    Geometry::Other(_) => continue,
                };
                if (low - ground).abs() <= 0.005 {
                    let joint = self.tree.parent_joint[l]
                        .map(|j| urdf.joints[j].kind.as_str())
                        .unwrap_or("no");
                    self.notes.push(format!(
                        "link \"{}\" ({what} at x = {}, y = {}, on a {joint} joint) touches the ground but has no wheel joint: a passive castor or skid, left out.",
                        link.name, emit::length(f.translation.0), emit::length(f.translation.1)
                    ));
                    break;
                }
            }
        }
    }

    /// Notes wheels driven or steered through `<mimic>`: their hardware moves them
    /// together, which wmr's no-slip commands may not.
    fn mimics(&mut self, wheels: &[Wheel]) {
        let urdf = self.urdf;
        let mut leaders: Vec<(String, Vec<String>)> = Vec::new();
        for w in wheels {
            for j in [w.spin, w.steer].into_iter().flatten() {
                if let Some((leader, _)) = &urdf.joints[j].mimic {
                    match leaders.iter_mut().find(|(l, _)| l == leader) {
                        Some((_, f)) => f.push(urdf.joints[j].name.clone()),
                        None => leaders.push((leader.clone(), vec![urdf.joints[j].name.clone()])),
                    }
                }
            }
        }
        for (leader, followers) in leaders {
            let f: Vec<String> = followers.iter().map(|n| format!("\"{n}\"")).collect();
            self.notes.push(format!(
                "joint{} {} mimic{} \"{leader}\": one actuator moves {}, where wmr commands each wheel on its own.",
                if f.len() > 1 { "s" } else { "" },
                f.join(", "),
                if f.len() > 1 { "" } else { "s" },
                if f.len() > 1 { "them together" } else { "it" }
            ));
        }
    }

    /// Fixed wheels on several parallel axles: skid steer (icr_factor 1), unless the
    /// URDF says they are mecanum wheels.
    fn skid_steer(&mut self, wheels: &[Wheel]) -> Result<Option<f64>, ImportError> {
        let urdf = self.urdf;
        let fixed: Vec<&Wheel> = wheels.iter().filter(|w| w.kind == Kind::Fixed).collect();
        if fixed.len() < 2 {
            return Ok(None);
        }
        let b0 = fixed[0].beta;
        let parallel = fixed.iter().all(|w| (w.beta - b0).sin().abs() < 1e-6);
        if !parallel {
            return Ok(None);
        }
        // Distance of each wheel from the first wheel's axle line.
        let (s, c) = b0.sin_cos();
        let across = |w: &Wheel| -(w.x - fixed[0].x) * s + (w.y - fixed[0].y) * c;
        let scale = fixed.iter().map(|w| w.x.hypot(w.y)).fold(1e-3, f64::max);
        let mut axles: Vec<f64> = Vec::new();
        for w in &fixed {
            let a = across(w);
            if !axles.iter().any(|b| (a - b).abs() <= 1e-6 * scale + 1e-6) {
                axles.push(a);
            }
        }
        if axles.len() < 2 {
            return Ok(None);
        }
        let names: Vec<String> = fixed
            .iter()
            .map(|w| format!("\"{}\"", w.spin.map_or("?", |j| urdf.joints[j].name.as_str())))
            .collect();
        let hint = urdf
            .mecanum
            .map(|at| format!("the URDF mentions mecanum wheels (line {})", at.line))
            .or_else(|| {
                let slippery: Vec<&str> = fixed
                    .iter()
                    .filter_map(|w| w.spin.map(|j| urdf.joints[j].child.as_str()))
                    .filter(|l| urdf.frictionless.iter().any(|f| f == l))
                    .collect();
                (!slippery.is_empty()).then(|| {
                    format!(
                        "their links are frictionless in Gazebo (mu1 = 0: {})",
                        slippery.join(", ")
                    )
                })
            });
        if let Some(hint) = hint
            && !self.options.skid_steer
        {
            let cx = fixed.iter().map(|w| w.x).sum::<f64>() / fixed.len() as f64;
            let cy = fixed.iter().map(|w| w.y).sum::<f64>() / fixed.len() as f64;
            let example: Vec<String> = fixed
                .iter()
                .filter_map(|w| {
                    let j = w.spin?;
                    let g = if (w.x - cx) * (w.y - cy) >= 0.0 { FRAC_PI_4 } else { -FRAC_PI_4 };
                    Some(format!("--gamma {}={}", urdf.joints[j].name, emit::angle(g)))
                })
                .collect();
            return Err(self.err(urdf.name_at, None, format!(
                "the wheels of joints {} are fixed wheels on {} parallel axles, and {hint}: URDF cannot express a roller angle. For mecanum wheels give each one's roller angle in radians, e.g. {} (the usual X layout, with the wheels' axles along Y); to import them as skid steer instead, pass --skid-steer",
                names.join(", "), axles.len(), example.join(" ")
            )));
        }
        if let Some(other) = wheels.iter().find(|w| w.kind != Kind::Fixed) {
            return Err(self.err(urdf.name_at, None, format!(
                "the wheels of joints {} are fixed wheels on {} parallel axles (skid steer), and wmr's skid steer takes fixed wheels only, but the robot also has wheel `{}`",
                names.join(", "), axles.len(), other.name
            )));
        }
        self.notes.push(format!(
            "the fixed wheels of joints {} are on {} parallel axles: a skid-steer robot, imported with skid_steer.icr_factor 1 (the ideal model), to be calibrated. If they are mecanum or omni wheels, give --gamma JOINT=ANGLE for each.",
            names.join(", "), axles.len()
        ));
        Ok(Some(1.0))
    }
}

impl Robot {
    /// The description (version 1.1: with `actuator` and `skid_steer` where they apply).
    fn render(&self, file: &str, urdf: &Urdf, tree: &Tree, notes: &[String]) -> String {
        let mut o = String::new();
        let base = &urdf.links[tree.base].name;
        o.push_str(&format!(
            "# wmr robot description (version 1.1), imported by wmr-urdf from {}\n",
            emit::comment(file)
        ));
        o.push_str(&format!("# Frame R: the origin of link \"{}\" on the ground, X forward, Y left; angles in radians.\n", emit::comment(base)));
        for n in notes {
            o.push_str(&format!("# Note: {}\n", emit::comment(n)));
        }
        o.push_str(&format!("name: {}\n", self.name));
        o.push_str(&format!(
            "description: {}\n",
            emit::quoted(&format!("URDF robot \"{}\" ({file}), base link \"{base}\"", urdf.name))
        ));
        if let Some(chi) = self.skid_steer {
            o.push_str("skid_steer:\n");
            o.push_str(&format!(
                "  icr_factor: {}  # the ideal model: calibrate it (Mandow et al. 2007)\n",
                emit::number(chi)
            ));
        }
        o.push_str("wheels:\n");
        for w in &self.wheels {
            o.push_str(&format!("  - name: {}  # urdf: {}\n", w.name, joints_comment(urdf, w)));
            let kind = match w.kind {
                Kind::Fixed => "fixed",
                Kind::Swedish { .. } => "swedish",
                Kind::Orientable => "orientable",
                Kind::Castor { .. } => "castor",
            };
            o.push_str(&format!("    kind: {kind}\n"));
            o.push_str(&format!(
                "    position: {{x: {}, y: {}}}\n",
                emit::length(w.x),
                emit::length(w.y)
            ));
            o.push_str(&format!("    radius: {}  # {}\n", emit::length(w.radius), w.radius_from));
            o.push_str(&format!("    beta: {}\n", emit::angle(w.beta)));
            match w.kind {
                Kind::Swedish { gamma } => {
                    o.push_str(&format!("    gamma: {}\n", emit::angle(gamma)));
                    // A URDF has no roller geometry: the radius is assumed, and said so.
                    // Only the roller's own rate depends on it (eq. 20), not the wheel's.
                    o.push_str(&format!(
                        "    roller_radius: {}  # assumed: {} of the wheel radius (the URDF has no rollers); only the roller's rate depends on it\n",
                        emit::length(w.radius * self.roller_fraction),
                        self.roller_fraction
                    ));
                }
                Kind::Castor { offset, delta } => {
                    o.push_str(&format!("    offset: {}\n", emit::length(offset)));
                    if delta != 0.0 {
                        o.push_str(&format!("    delta: {}\n", emit::angle(delta)));
                    }
                    if w.steered {
                        o.push_str("    steered: true\n");
                    }
                }
                Kind::Fixed | Kind::Orientable => {}
            }
            if let Some((lo, hi)) = w.steering_range {
                o.push_str(&format!(
                    "    steering_range: [{}, {}]\n",
                    emit::angle(lo),
                    emit::angle(hi)
                ));
            }
            let default_driven = !matches!(w.kind, Kind::Castor { .. });
            if w.driven != default_driven {
                o.push_str(&format!("    driven: {}\n", w.driven));
            }
            let drive = w.driven && w.drive_inverted;
            match (drive, w.steer_actuator) {
                (false, None) => {}
                (true, None) => o.push_str("    actuator: {drive: {inverted: true}}\n"),
                (drive, Some((inverted, zero))) => {
                    o.push_str("    actuator:\n");
                    if drive {
                        o.push_str("      drive: {inverted: true}\n");
                    }
                    o.push_str(&format!(
                        "      steer: {{inverted: {inverted}, zero: {}}}\n",
                        emit::angle(zero)
                    ));
                }
            }
        }
        o
    }
}

/// `drive "J" (continuous, line N) mimics "L", steer "S" (revolute, line M)`: the
/// joints a wheel came from, in a form `crate::joints` reads back.
fn joints_comment(urdf: &Urdf, w: &Wheel) -> String {
    let one = |role: &str, j: usize| {
        let joint = &urdf.joints[j];
        let mut s = format!(
            "{role} {} ({}, line {})",
            escape(&joint.name),
            joint.kind.as_str(),
            joint.at.line
        );
        if let Some((leader, k)) = &joint.mimic {
            s.push_str(&format!(" mimics {}", escape(leader)));
            if *k != 1.0 {
                s.push_str(&format!(" x {}", emit::number(*k)));
            }
        }
        s
    };
    let mut parts = Vec::new();
    if let Some(j) = w.spin {
        parts.push(one("drive", j));
    }
    if let Some(s) = w.steer {
        parts.push(one("steer", s));
    }
    if w.spin.is_none() {
        parts.push("no spin joint".to_string());
    }
    emit::comment(&parts.join(", "))
}

/// The value given for joint `name` in an option list.
fn find(list: &[(String, f64)], name: &str) -> Option<f64> {
    list.iter().find(|(n, _)| n == name).map(|(_, v)| *v)
}

/// A joint name in double quotes, `"` and `\` escaped.
fn escape(name: &str) -> String {
    format!("\"{}\"", name.replace('\\', "\\\\").replace('"', "\\\""))
}
