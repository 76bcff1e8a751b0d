//! Reading a plain (xacro-expanded) URDF into typed links and joints, with the text
//! position of everything, so that every later error can name its line.
//!
//! Only what the import needs is read: `<robot name>`, each top-level `<link>` with its
//! `<collision>` geometry, each top-level `<joint>` (type, parent, child, origin, axis,
//! limit, mimic), the joints that `<ros2_control>` and `<transmission>` actuate or sense,
//! and a few hints (`<gazebo reference><mu1>`, the word "mecanum"). Malformed XML and
//! malformed numbers are errors, never panics.

use crate::error::ImportError;
use crate::math::{M3, Pose, V3};
use roxmltree::{Document, Node};

/// Largest accepted coordinate or size (metres); wmr rejects larger lengths too.
pub(crate) const MAX_LENGTH: f64 = 1.0e6;

/// A text position (1-based line and column).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub(crate) struct At {
    pub line: u32,
    pub column: u32,
}

/// A collision geometry, with its origin in the link frame.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Collision {
    pub origin: Pose,
    pub geometry: Geometry,
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Geometry {
    /// Axis along the collision frame's Z.
    Cylinder {
        radius: f64,
        length: f64,
    },
    Sphere {
        radius: f64,
    },
    Box {
        size: V3,
    },
    /// A mesh or anything else: its extent is unknown here.
    Other(String),
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Link {
    pub name: String,
    pub at: At,
    pub collisions: Vec<Collision>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum JointKind {
    Fixed,
    Continuous,
    Revolute,
    Prismatic,
    Floating,
    Planar,
}

impl JointKind {
    pub fn as_str(self) -> &'static str {
        match self {
            JointKind::Fixed => "fixed",
            JointKind::Continuous => "continuous",
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
            JointKind::Floating => "floating",
            JointKind::Planar => "planar",
        }
    }

    /// Whether the joint turns about its axis.
    pub fn rotates(self) -> bool {
        matches!(self, JointKind::Continuous | JointKind::Revolute)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Joint {
    pub name: String,
    pub at: At,
    pub kind: JointKind,
    pub parent: String,
    pub child: String,
    /// The child frame in the parent frame at joint position zero.
    pub origin: Pose,
    /// Unit axis in the joint (child) frame.
    pub axis: V3,
    /// `<limit lower upper>`, for revolute joints.
    pub limit: Option<(f64, f64)>,
    /// `<mimic joint>`: the joint this one follows, and the multiplier.
    pub mimic: Option<(String, f64)>,
}

/// What the URDF says about actuation.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Interfaces {
    /// Joints with a `command_interface` in `<ros2_control>`, or in a `<transmission>`.
    pub commanded: Vec<String>,
    /// Joints with a `state_interface` in `<ros2_control>`.
    pub sensed: Vec<String>,
    /// Whether the file has any `<ros2_control>` joint or `<transmission>` at all.
    pub any: bool,
    /// Joint names in `<ros2_control>` or `<transmission>` that name no joint, and where.
    pub unknown: Vec<(String, At)>,
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Urdf {
    pub name: String,
    pub name_at: At,
    pub links: Vec<Link>,
    pub joints: Vec<Joint>,
    pub interfaces: Interfaces,
    /// Links whose `<gazebo reference>` sets `mu1` to 0: frictionless in simulation.
    pub frictionless: Vec<String>,
    /// Where the word "mecanum" first appears (element, attribute, text or comment).
    pub mecanum: Option<At>,
}

pub(crate) struct Reader<'a> {
    pub file: &'a str,
    doc: &'a Document<'a>,
}

impl<'a> Reader<'a> {
    pub fn at(&self, pos: usize) -> At {
        let p = self.doc.text_pos_at(pos);
        At { line: p.row, column: p.col }
    }

    fn node_at(&self, n: Node) -> At {
        self.at(n.range().start)
    }

    pub fn error(&self, at: At, subject: Option<String>, message: String) -> ImportError {
        crate::error::diagnostic(
            self.file,
            self.doc.input_text(),
            at.line as usize,
            at.column as usize,
            subject,
            message,
        )
    }

    /// A required attribute.
    fn attr(
        &self,
        n: Node<'a, 'a>,
        name: &str,
        subject: &Option<String>,
    ) -> Result<&'a str, ImportError> {
        n.attribute(name).ok_or_else(|| {
            self.error(
                self.node_at(n),
                subject.clone(),
                format!("<{}> needs a `{name}` attribute", n.tag_name().name()),
            )
        })
    }

    fn attr_at(&self, n: Node, name: &str) -> At {
        match n.attribute_node(name) {
            Some(a) => self.at(a.range_value().start),
            None => self.node_at(n),
        }
    }

    /// `count` finite numbers separated by whitespace, from attribute `name` of `n`.
    fn numbers(
        &self,
        n: Node<'a, 'a>,
        name: &str,
        count: usize,
        subject: &Option<String>,
    ) -> Result<Vec<f64>, ImportError> {
        let text = self.attr(n, name, subject)?;
        let at = self.attr_at(n, name);
        let fields: Vec<&str> = text.split_whitespace().collect();
        if fields.len() != count {
            return Err(self.error(
                at,
                subject.clone(),
                format!(
                    "`{name}=\"{}\"` must hold {count} number{}, found {}",
                    text.trim(),
                    if count == 1 { "" } else { "s" },
                    fields.len()
                ),
            ));
        }
        let mut out = Vec::with_capacity(count);
        for f in fields {
            match f.parse::<f64>() {
                Ok(x) if x.is_finite() => out.push(x),
                _ => {
                    return Err(self.error(
                        at,
                        subject.clone(),
                        format!("`{name}`: `{f}` is not a finite number"),
                    ));
                }
            }
        }
        Ok(out)
    }

    fn number(
        &self,
        n: Node<'a, 'a>,
        name: &str,
        subject: &Option<String>,
    ) -> Result<f64, ImportError> {
        Ok(self.numbers(n, name, 1, subject)?[0])
    }

    /// A length: finite, at most [`MAX_LENGTH`] in magnitude.
    fn lengths(
        &self,
        n: Node<'a, 'a>,
        name: &str,
        count: usize,
        subject: &Option<String>,
    ) -> Result<Vec<f64>, ImportError> {
        let v = self.numbers(n, name, count, subject)?;
        if let Some(x) = v.iter().find(|x| x.abs() > MAX_LENGTH) {
            return Err(self.error(
                self.attr_at(n, name),
                subject.clone(),
                format!("`{name}`: {x:e} m is out of range (at most {MAX_LENGTH:e} m)"),
            ));
        }
        Ok(v)
    }

    fn positive(
        &self,
        n: Node<'a, 'a>,
        name: &str,
        subject: &Option<String>,
    ) -> Result<f64, ImportError> {
        let x = self.lengths(n, name, 1, subject)?[0];
        if x <= 0.0 {
            return Err(self.error(
                self.attr_at(n, name),
                subject.clone(),
                format!("`{name}` must be positive, found {x}"),
            ));
        }
        Ok(x)
    }

    /// `<origin xyz rpy>` (each optional, default zero), or identity when absent.
    fn origin(&self, parent: Node<'a, 'a>, subject: &Option<String>) -> Result<Pose, ImportError> {
        let Some(o) = child(parent, "origin") else { return Ok(Pose::IDENTITY) };
        let xyz = match o.attribute("xyz") {
            Some(_) => self.lengths(o, "xyz", 3, subject)?,
            None => vec![0.0; 3],
        };
        let rpy = match o.attribute("rpy") {
            Some(_) => self.numbers(o, "rpy", 3, subject)?,
            None => vec![0.0; 3],
        };
        Ok(Pose {
            rotation: M3::rpy(rpy[0], rpy[1], rpy[2]),
            translation: V3(xyz[0], xyz[1], xyz[2]),
        })
    }
}

/// The first child element named `name`.
pub(crate) fn child<'a>(n: Node<'a, 'a>, name: &str) -> Option<Node<'a, 'a>> {
    n.children().find(|c| c.is_element() && c.tag_name().name() == name)
}

fn children<'a>(n: Node<'a, 'a>, name: &'a str) -> impl Iterator<Item = Node<'a, 'a>> + 'a {
    n.children().filter(move |c| c.is_element() && c.tag_name().name() == name)
}

/// Parses the text of a URDF. `file` names it in errors.
pub(crate) fn parse(file: &str, text: &str) -> Result<Urdf, ImportError> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        nodes_limit: 2_000_000,
        ..roxmltree::ParsingOptions::default()
    };
    let doc = match Document::parse_with_options(text, options) {
        Ok(d) => d,
        Err(e) => {
            let p = e.pos();
            let message = e.to_string();
            let cut = message.rfind(" at ").map_or(message.as_str(), |i| &message[..i]);
            return Err(crate::error::diagnostic(
                file,
                text,
                p.row as usize,
                p.col as usize,
                None,
                format!("invalid XML: {cut}"),
            ));
        }
    };
    let r = Reader { file, doc: &doc };
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(r.error(
            r.node_at(root),
            None,
            format!("a URDF's root element is <robot>, found <{}>", root.tag_name().name()),
        ));
    }
    let name = r.attr(root, "name", &None)?.to_string();
    let name_at = r.attr_at(root, "name");

    let mut links: Vec<Link> = Vec::new();
    for l in children(root, "link") {
        let lname = r.attr(l, "name", &None)?.to_string();
        let subject = Some(format!("link \"{lname}\""));
        if let Some(prev) = links.iter().find(|p| p.name == lname) {
            return Err(r.error(
                r.node_at(l),
                subject,
                format!("a second link of this name (the first is at line {}); link names must be unique", prev.at.line),
            ));
        }
        let mut collisions = Vec::new();
        for c in children(l, "collision") {
            let origin = r.origin(c, &subject)?;
            let Some(g) = child(c, "geometry") else { continue };
            let Some(shape) = g.children().find(|n| n.is_element()) else { continue };
            let geometry = match shape.tag_name().name() {
                "cylinder" => Geometry::Cylinder {
                    radius: r.positive(shape, "radius", &subject)?,
                    length: r.positive(shape, "length", &subject)?,
                },
                "sphere" => Geometry::Sphere { radius: r.positive(shape, "radius", &subject)? },
                "box" => {
                    let s = r.lengths(shape, "size", 3, &subject)?;
                    Geometry::Box { size: V3(s[0].abs(), s[1].abs(), s[2].abs()) }
                }
                other => Geometry::Other(other.to_string()),
            };
            collisions.push(Collision { origin, geometry });
        }
        links.push(Link { name: lname, at: r.node_at(l), collisions });
    }

    let mut joints: Vec<Joint> = Vec::new();
    for j in children(root, "joint") {
        let jname = r.attr(j, "name", &None)?.to_string();
        let subject = Some(format!("joint \"{jname}\""));
        if let Some(prev) = joints.iter().find(|p| p.name == jname) {
            return Err(r.error(
                r.node_at(j),
                subject,
                format!("a second joint of this name (the first is at line {}); joint names must be unique", prev.at.line),
            ));
        }
        let kind = match r.attr(j, "type", &subject)? {
            "fixed" => JointKind::Fixed,
            "continuous" => JointKind::Continuous,
            "revolute" => JointKind::Revolute,
            "prismatic" => JointKind::Prismatic,
            "floating" => JointKind::Floating,
            "planar" => JointKind::Planar,
            other => {
                return Err(r.error(
                    r.attr_at(j, "type"),
                    subject,
                    format!("unknown joint type `{other}`: expected fixed, continuous, revolute, prismatic, floating or planar"),
                ));
            }
        };
        let link_of = |tag: &str| -> Result<String, ImportError> {
            let n = child(j, tag).ok_or_else(|| {
                r.error(
                    r.node_at(j),
                    subject.clone(),
                    format!("a joint needs a <{tag} link=\"...\"/>"),
                )
            })?;
            let l = r.attr(n, "link", &subject)?;
            if !links.iter().any(|k| k.name == l) {
                return Err(r.error(
                    r.attr_at(n, "link"),
                    subject.clone(),
                    format!("<{tag}> names link \"{l}\", which this file does not define"),
                ));
            }
            Ok(l.to_string())
        };
        let parent = link_of("parent")?;
        let child_link = link_of("child")?;
        if parent == child_link {
            return Err(r.error(
                r.node_at(j),
                subject,
                format!("the joint's parent and child are both link \"{parent}\""),
            ));
        }
        let origin = r.origin(j, &subject)?;
        let axis = match child(j, "axis") {
            Some(a) if a.attribute("xyz").is_some() => {
                let v = r.numbers(a, "xyz", 3, &subject)?;
                V3(v[0], v[1], v[2]).unit().ok_or_else(|| {
                    r.error(
                        r.attr_at(a, "xyz"),
                        subject.clone(),
                        "the axis is the zero vector: give its direction, e.g. `0 1 0`".to_string(),
                    )
                })?
            }
            _ => V3::X,
        };
        let limit = match (kind, child(j, "limit")) {
            (JointKind::Revolute | JointKind::Prismatic, Some(l)) => {
                let lower = if l.attribute("lower").is_some() {
                    r.number(l, "lower", &subject)?
                } else {
                    0.0
                };
                let upper = if l.attribute("upper").is_some() {
                    r.number(l, "upper", &subject)?
                } else {
                    0.0
                };
                if lower > upper {
                    return Err(r.error(
                        r.attr_at(l, "lower"),
                        subject,
                        format!("`lower` = {lower} is above `upper` = {upper}"),
                    ));
                }
                Some((lower, upper))
            }
            _ => None,
        };
        let mimic = match child(j, "mimic") {
            Some(m) => {
                let leader = r.attr(m, "joint", &subject)?.to_string();
                let k = if m.attribute("multiplier").is_some() {
                    r.number(m, "multiplier", &subject)?
                } else {
                    1.0
                };
                Some((leader, k))
            }
            None => None,
        };
        joints.push(Joint {
            name: jname,
            at: r.node_at(j),
            kind,
            parent,
            child: child_link,
            origin,
            axis,
            limit,
            mimic,
        });
    }

    let mut interfaces = Interfaces::default();
    let note_joint = |name: &str, at: At, interfaces: &mut Interfaces| {
        if !joints.iter().any(|j| j.name == name)
            && !interfaces.unknown.iter().any(|(n, _)| n == name)
        {
            interfaces.unknown.push((name.to_string(), at));
        }
    };
    for rc in root.descendants().filter(|n| n.is_element() && n.tag_name().name() == "ros2_control")
    {
        for j in children(rc, "joint") {
            let Some(name) = j.attribute("name") else { continue };
            interfaces.any = true;
            note_joint(name, r.node_at(j), &mut interfaces);
            if child(j, "command_interface").is_some() {
                interfaces.commanded.push(name.to_string());
            }
            if child(j, "state_interface").is_some() {
                interfaces.sensed.push(name.to_string());
            }
        }
    }
    for t in root.descendants().filter(|n| n.is_element() && n.tag_name().name() == "transmission")
    {
        for j in children(t, "joint") {
            let Some(name) = j.attribute("name") else { continue };
            interfaces.any = true;
            note_joint(name, r.node_at(j), &mut interfaces);
            interfaces.commanded.push(name.to_string());
        }
    }

    let mut frictionless = Vec::new();
    for g in children(root, "gazebo") {
        let Some(link) = g.attribute("reference") else { continue };
        if let Some(mu) = child(g, "mu1").and_then(|m| m.text())
            && mu.trim().parse::<f64>() == Ok(0.0)
        {
            frictionless.push(link.to_string());
        }
    }

    let mecanum = doc.descendants().find_map(|n| {
        let hit = |s: &str| s.to_ascii_lowercase().contains("mecanum");
        if n.is_element() {
            if hit(n.tag_name().name()) {
                return Some(r.node_at(n));
            }
            for a in n.attributes() {
                if hit(a.value()) {
                    return Some(r.at(a.range_value().start));
                }
            }
            None
        } else if (n.is_text() || n.is_comment()) && n.text().is_some_and(hit) {
            Some(r.node_at(n))
        } else {
            None
        }
    });

    Ok(Urdf { name, name_at, links, joints, interfaces, frictionless, mecanum })
}
