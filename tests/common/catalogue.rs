// Every file in `robots/`, derived at compile time (build.rs writes the list), so that
// a new description is tested without editing test code. Include with
// `include!("common/catalogue.rs")` after defining nothing named `Visit` or `each`.

/// Something to do with each derived catalogue robot.
trait Visit {
    fn visit<R: wmr::Robot<Float = f64>>(&mut self, path: &str);
}

macro_rules! catalogue {
    ($(($module:ident, $path:tt)),* $(,)?) => {
        $(
            mod $module {
                /// A catalogue robot.
                #[derive(wmr::WmrController)]
                #[wmr(path = $path)]
                pub struct Bot;
            }
        )*
        /// Calls `visit` for every catalogue robot.
        fn each(v: &mut impl Visit) {
            $( v.visit::<$module::Bot>($path); )*
        }
    };
}

include!(concat!(env!("OUT_DIR"), "/catalogue.rs"));
