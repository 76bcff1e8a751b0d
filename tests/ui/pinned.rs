use wmr::WmrController;

#[derive(WmrController)]
#[wmr(path = "robots/pinned.yaml")]
pub struct Bad;

// Fixed wheels on parallel axles: the message points to `skid_steer`.
#[derive(WmrController)]
#[wmr(path = "robots/pinned_parallel.yaml")]
pub struct SkidSteer;

fn main() {
    // The skeleton keeps uses of the robot compiling: only the description's errors show.
    let _ = <Bad as wmr::Robot>::INFO;
    let _ = <SkidSteer as wmr::Robot>::INFO;
}
