//! A differential drive tracking a point 0.3 m ahead of its axle (type 2 off axle): any C0 trajectory, omega from eq. (12); the errors decay at the poles on a lemniscate.

#[path = "common/demo.rs"]
mod demo;
#[path = "common/types.rs"]
mod types;

fn main() -> Result<(), String> {
    let lemniscate = wmr::Lemniscate { cx: 0.0, cy: 0.0, size: 3.0, speed: 0.5 };
    types::track(
        "robots/differential_drive_ahead.yaml",
        &lemniscate,
        &[2.0, 1.5],
        std::f64::consts::FRAC_PI_4,
        "differential_drive_ahead",
    )
}
