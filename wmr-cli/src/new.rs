//! `wmr new --template KIND NAME`: a commented starting description for a common layout,
//! which `wmr inspect` accepts as it is. The templates are `templates/*.yaml`, each a
//! valid description named after its layout; `new` renames it.

use clap::ValueEnum;
use std::io::Write;
use wmr::model::Model;

/// The layouts `wmr new` has a template for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Template {
    /// Two driven wheels on one axle and a castor (type 2).
    Differential,
    /// Ackermann steering, rear-wheel drive (type 4, R on the rear axle).
    Car,
    /// Two fixed drive wheels and a steered rear wheel, R at the forks (type 4).
    Forklift,
    /// Four mecanum wheels (type 1).
    Mecanum,
    /// Three omni wheels (type 1).
    Omni,
    /// Four swerve modules (type 5).
    Swerve,
    /// Four fixed wheels that turn by skidding (type 2, `skid_steer`).
    #[value(alias = "skid_steer")]
    SkidSteer,
}

impl Template {
    /// The template's text, a description named after the layout.
    pub fn text(self) -> &'static str {
        match self {
            Template::Differential => include_str!("../templates/differential.yaml"),
            Template::Car => include_str!("../templates/car.yaml"),
            Template::Forklift => include_str!("../templates/forklift.yaml"),
            Template::Mecanum => include_str!("../templates/mecanum.yaml"),
            Template::Omni => include_str!("../templates/omni.yaml"),
            Template::Swerve => include_str!("../templates/swerve.yaml"),
            Template::SkidSteer => include_str!("../templates/skid_steer.yaml"),
        }
    }
}

/// The template's text with the robot named `name` (its one top-level `name:` line). A
/// name that YAML would not read as plain text is quoted, so that the parser judges the
/// name itself.
pub fn render(template: Template, name: &str) -> String {
    let plain = !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    let name = if plain { name.to_string() } else { serde_json::Value::from(name).to_string() };
    let mut out = String::with_capacity(template.text().len() + name.len());
    for line in template.text().lines() {
        if line.starts_with("name: ") {
            out.push_str("name: ");
            out.push_str(&name);
        } else {
            out.push_str(line);
        }
        out.push('\n');
    }
    out
}

/// Writes the description to `out` (default `NAME.yaml`; `-`: standard output) after
/// reading it back as `wmr inspect` would, never over an existing file.
pub fn new(template: Template, name: &str, out: Option<&str>) -> Result<String, String> {
    let default = format!("{name}.yaml");
    let path = out.unwrap_or(&default);
    let text = render(template, name);
    // The name is the user's: the parser judges it, with its own message.
    let model = Model::parse(path, &text).map_err(|errors| {
        let shown: Vec<String> =
            errors.0.iter().map(|d| format!("error: {}", d.with_source())).collect();
        shown.join("\n")
    })?;
    if path == "-" {
        return Ok(text);
    }
    let mut file = std::fs::OpenOptions::new().write(true).create_new(true).open(path).map_err(
        |e| match e.kind() {
            std::io::ErrorKind::AlreadyExists => format!(
                "error: {path} exists: wmr new never overwrites a file; choose another NAME or --out FILE"
            ),
            _ => format!("error: cannot write {path}: {e}"),
        },
    )?;
    file.write_all(text.as_bytes()).map_err(|e| format!("error: cannot write {path}: {e}"))?;
    Ok(format!(
        "wrote {path}: a type {} robot; edit it, then check it with `wmr inspect {path}`\n",
        model.class.robot_type.number()
    ))
}
