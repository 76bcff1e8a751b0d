//! One steered drive wheel plus castors (type 3, eqs. 8, 10 and 17, 18): the errors decay at the poles on a circle.

#[path = "common/demo.rs"]
mod demo;
#[path = "common/types.rs"]
mod types;

fn main() -> Result<(), String> {
    let circle = wmr::Circle { cx: 0.0, cy: 0.0, radius: 2.0, speed: 0.4, phase: 0.0 };
    let s = wmr::Reference::sample(&circle, 0.0);
    types::track(
        "robots/steered_castors.yaml",
        &circle,
        &[2.0, 1.5, 1.0],
        s.theta + 0.05,
        "steered_castors",
    )
}
