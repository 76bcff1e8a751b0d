//! A four-module swerve drive (type 5, eqs. 8, 10): x, y, theta decay at their poles on a lemniscate.

#[path = "common/demo.rs"]
mod demo;
#[path = "common/types.rs"]
mod types;

fn main() -> Result<(), String> {
    let lemniscate = wmr::Lemniscate { cx: 0.0, cy: 0.0, size: 3.0, speed: 0.5 };
    let s = wmr::Reference::sample(&lemniscate, 0.0);
    types::track("robots/swerve.yaml", &lemniscate, &[2.0, 1.5, 1.0], s.theta + 0.05, "swerve")
}
