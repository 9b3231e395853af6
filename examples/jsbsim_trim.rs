//! Scratch: trim a JSBSim aircraft from several starts (developer check).
use flightlin::analysis::trim::{trim, FlightCondition, TrimOptions, TrimPoint};

fn main() {
    let path = std::env::args().nth(1).expect("file");
    let ac = flightlin::io::jsbsim::load(&path).expect("load");
    let cond = FlightCondition::level(230.0, 10000.0);
    for (a, de, dt) in [(0.0, 0.0, 0.5), (0.05, -0.2, 3e4), (0.05, 0.0, 3e4), (0.0, 0.0, 1e4)] {
        let mut start = TrimPoint::default();
        start.alpha = a;
        start.controls = [dt, de, 0.0, 0.0];
        let opts = TrimOptions { start: Some(start), ..Default::default() };
        match trim(&ac, &cond, &opts) {
            Ok(t) => println!("ok {:?}", t.point.controls),
            Err(e) => println!("err {e}"),
        }
    }
}
