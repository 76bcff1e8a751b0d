//! A differential drive with the origin on its axle (type 2): it cannot realize eq. (5) exactly, so the heading loop turns it toward the control velocity; it converges to a circle.

#[path = "common/demo.rs"]
mod demo;
#[path = "common/types.rs"]
mod types;

fn main() -> Result<(), String> {
    let circle = wmr::Circle { cx: 0.0, cy: 0.0, radius: 2.0, speed: 0.5, phase: 0.0 };
    types::track("robots/differential_drive.yaml", &circle, &[2.0], 0.0, "differential_drive")
}
