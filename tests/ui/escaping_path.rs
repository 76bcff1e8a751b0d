use wmr::WmrController;

#[derive(WmrController)]
#[wmr(path = "../robots/forklift.yaml")]
pub struct Bad;

fn main() {
    // The skeleton keeps uses of the robot compiling: only the description's errors show.
    let _ = <Bad as wmr::Robot>::INFO;
}
