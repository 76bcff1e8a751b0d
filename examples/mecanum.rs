//! A four-wheel mecanum platform (type 1): x, y and theta decay at their own poles on a lemniscate, theta along the tangent.

#[path = "common/demo.rs"]
mod demo;
#[path = "common/types.rs"]
mod types;

fn main() -> Result<(), String> {
    let lemniscate = wmr::Lemniscate { cx: 0.0, cy: 0.0, size: 2.0, speed: 0.4 };
    let s = wmr::Reference::sample(&lemniscate, 0.0);
    types::track("robots/mecanum.yaml", &lemniscate, &[2.0, 1.5, 1.0], s.theta + 0.05, "mecanum")
}
