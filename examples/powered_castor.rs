//! An omnidirectional robot on powered castors (type 1, eqs. 17, 18 at the sensed castor angles): the errors decay at the poles on a circle.

#[path = "common/demo.rs"]
mod demo;
#[path = "common/types.rs"]
mod types;

fn main() -> Result<(), String> {
    let circle = wmr::Circle { cx: 0.0, cy: 0.0, radius: 2.0, speed: 0.4, phase: 0.0 };
    let s = wmr::Reference::sample(&circle, 0.0);
    types::track(
        "robots/powered_castor.yaml",
        &circle,
        &[2.0, 1.5, 1.0],
        s.theta + 0.05,
        "powered_castor",
    )
}
