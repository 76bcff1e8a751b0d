use wmr::WmrController;

#[derive(WmrController)]
pub struct Bad;

fn main() {}
