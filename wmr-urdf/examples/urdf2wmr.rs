//! `urdf2wmr FILE [--base LINK] [--gamma JOINT=ANGLE]... [--radius JOINT=R]...
//! [--ignore JOINT]... [--skid-steer] [--nav2] [--ros2-control]`: imports a URDF and prints
//! the wmr description (notes on stderr); with `--nav2` or `--ros2-control`, the
//! parameters exported from it instead. Exit status 2 on an error.

use wmr_urdf::{ImportOptions, import};

fn pair(s: &str) -> Option<(String, f64)> {
    let (k, v) = s.split_once('=')?;
    Some((k.to_string(), v.parse().ok()?))
}

fn main() {
    let mut args = std::env::args().skip(1);
    let mut file = None;
    let mut options = ImportOptions::default();
    let mut export = None;
    while let Some(a) = args.next() {
        match a.as_str() {
            "--base" => options.base = args.next(),
            "--gamma" => options.gammas.extend(args.next().as_deref().and_then(pair)),
            "--radius" => options.radii.extend(args.next().as_deref().and_then(pair)),
            "--ignore" => options.ignore.extend(args.next()),
            "--skid-steer" => options.skid_steer = true,
            "--nav2" | "--ros2-control" => export = Some(a),
            _ => file = Some(a),
        }
    }
    let Some(file) = file else {
        eprintln!("usage: urdf2wmr FILE [options]");
        std::process::exit(2);
    };
    let text = std::fs::read_to_string(&file).unwrap_or_else(|e| {
        eprintln!("{file}: {e}");
        std::process::exit(2);
    });
    let imported = import(&file, &text, &options).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2);
    });
    for n in &imported.notes {
        eprintln!("note: {n}");
    }
    match export.as_deref() {
        None => print!("{}", imported.yaml),
        Some(which) => {
            // Until the parser accepts the version 1.1 keys: parse the description with
            // them commented out (same lines), and give the exports the full text.
            let plain: String = imported
                .yaml
                .lines()
                .map(|l| {
                    let t = l.trim_start();
                    if t.starts_with("actuator")
                        || t.starts_with("drive:")
                        || t.starts_with("steer:")
                    {
                        format!("# {l}\n")
                    } else {
                        format!("{l}\n")
                    }
                })
                .collect();
            let mut model = wmr_model::Model::parse(&file, &plain).unwrap_or_else(|e| {
                eprintln!("{e}");
                std::process::exit(2);
            });
            model.description.text = imported.yaml.clone();
            let out = if which == "--nav2" {
                wmr_urdf::nav2(&model)
            } else {
                wmr_urdf::ros2_control(&model)
            };
            match out {
                Ok(text) => print!("{text}"),
                Err(e) => {
                    eprintln!("{e}");
                    std::process::exit(2);
                }
            }
        }
    }
}
