use wmr::WmrController;

#[derive(WmrController)]
#[wmr(path = "robots/castor_offset.yaml")]
pub enum Bad {
    A,
}

fn main() {}
