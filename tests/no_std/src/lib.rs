//! Derived controllers in a `#![no_std]` crate with no allocator.
#![no_std]

use wmr::{Posture, Robot, Velocity, WmrController};

/// The paper's forklift.
#[derive(WmrController)]
#[wmr(path = "robots/forklift.yaml")]
pub struct Forklift;

/// The forklift on a single-precision FPU.
#[derive(WmrController)]
#[wmr(path = "robots/forklift.yaml", float = "f32")]
pub struct Forklift32;

/// Mecanum platform.
#[derive(WmrController)]
#[wmr(path = "robots/mecanum.yaml")]
pub struct Mecanum;

/// Swerve drive.
#[derive(WmrController)]
#[wmr(path = "robots/swerve.yaml")]
pub struct Swerve;

/// Powered castors.
#[derive(WmrController)]
#[wmr(path = "robots/powered_castor.yaml")]
pub struct PoweredCastor;

/// Car.
#[derive(WmrController)]
#[wmr(path = "robots/car.yaml")]
pub struct Car;

/// A differential drive on its axle (eq. 11 checked at run time) in single precision.
#[derive(WmrController)]
#[wmr(path = "robots/differential_drive.yaml", float = "f32")]
pub struct DifferentialDrive32;

/// The left wheel's rate of the f32 differential drive driving along its heading at
/// `speed` while turning at `omega` (NaN if rejected): the velocity is built in f32, as
/// an f32 planner would, and the eq. (11) test must accept it.
#[unsafe(no_mangle)]
pub extern "C" fn differential32_left(theta: f32, speed: f32, omega: f32) -> f32 {
    let (s, c) = (libm_sin(theta), libm_cos(theta));
    match DifferentialDrive32::inverse(
        &Posture::new(0.0, 0.0, theta),
        &Velocity::new(speed * c, speed * s, omega),
        &DifferentialDrive32Sensed::default(),
    ) {
        Ok(s) => s.command.left.phi_dot,
        Err(_) => f32::NAN,
    }
}

fn libm_sin(x: f32) -> f32 {
    <f32 as wmr::Float>::sin(x)
}

fn libm_cos(x: f32) -> f32 {
    <f32 as wmr::Float>::cos(x)
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

/// The forklift's steering angle for a velocity (NaN if rejected).
#[unsafe(no_mangle)]
pub extern "C" fn forklift_steer(theta: f64, vx: f64, vy: f64) -> f64 {
    match Forklift::inverse(
        &Posture::new(0.0, 0.0, theta),
        &Velocity::linear(vx, vy),
        &ForkliftSensed::default(),
    ) {
        Ok(s) => s.command.steer.beta,
        Err(_) => f64::NAN,
    }
}

/// The same in f32.
#[unsafe(no_mangle)]
pub extern "C" fn forklift32_steer(theta: f32, vx: f32, vy: f32) -> f32 {
    match Forklift32::inverse(
        &Posture::new(0.0, 0.0, theta),
        &Velocity::linear(vx, vy),
        &Forklift32Sensed::default(),
    ) {
        Ok(s) => s.command.steer.beta,
        Err(_) => f32::NAN,
    }
}

/// Odometry round trip of every robot here: the omega recovered from its own commands.
#[unsafe(no_mangle)]
pub extern "C" fn round_trip(theta: f64, vx: f64, vy: f64, omega: f64) -> f64 {
    fn one<R: Robot<Float = f64>>(theta: f64, v: Velocity) -> f64 {
        match R::inverse(&Posture::new(0.0, 0.0, theta), &v, &R::Sensed::default()) {
            Ok(s) => R::forward(theta, &s.command).map_or(f64::NAN, |o| o.velocity.omega),
            Err(_) => f64::NAN,
        }
    }
    let full = Velocity::new(vx, vy, omega);
    one::<Forklift>(theta, Velocity::linear(vx, vy))
        + one::<Mecanum>(theta, full)
        + one::<Swerve>(theta, full)
        + one::<PoweredCastor>(theta, full)
        + one::<Car>(
            theta,
            Velocity::new(
                vx * <f64 as wmr::Float>::cos(theta),
                vx * <f64 as wmr::Float>::sin(theta),
                omega,
            ),
        )
}

/// A drive motor's set-point (counts/s) and the wheel rate read back from it (rad/s).
#[repr(C)]
pub struct DriveReading {
    /// The set-point, in the motor's units.
    pub set_point: f64,
    /// The wheel's rotation rate that set-point reads as.
    pub read_back: f64,
}

/// The swerve's front-left drive for a velocity, from the description's actuator (gear
/// ratio, encoder counts, the steering's coupling), and read back: the motor conversions
/// without std or an allocator. NaN if rejected.
#[unsafe(no_mangle)]
pub extern "C" fn swerve_front_left_drive(
    theta: f64,
    vx: f64,
    vy: f64,
    omega: f64,
) -> DriveReading {
    let sensed = SwerveSensed::default();
    match Swerve::inverse(&Posture::new(0.0, 0.0, theta), &Velocity::new(vx, vy, omega), &sensed) {
        Ok(s) => {
            // Steering rates of zero: no coupling term.
            let motors = Swerve::to_motors(&s.command, &SwerveSensed::default());
            let read = Swerve::from_encoders(&motors);
            DriveReading { set_point: motors.front_left.drive, read_back: read.front_left.phi_dot }
        }
        Err(_) => DriveReading { set_point: f64::NAN, read_back: f64::NAN },
    }
}
