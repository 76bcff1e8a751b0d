//! A car-like robot with the origin at its rear axle (type 4 on axle): the heading loop, with gentle poles since the steering range bounds the curvature; it converges to a circle of 8 m.

#[path = "common/demo.rs"]
mod demo;
#[path = "common/types.rs"]
mod types;

fn main() -> Result<(), String> {
    let circle = wmr::Circle { cx: 0.0, cy: 0.0, radius: 8.0, speed: 1.0, phase: 0.0 };
    types::track("robots/car.yaml", &circle, &[0.5], std::f64::consts::FRAC_PI_2 + 0.05, "car")
}
