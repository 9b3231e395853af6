//! Scratch: dual-number vs finite-difference derivatives of a JSBSim
//! aircraft's actions (developer check).
use flightlin::model::aerodynamics::{AeroModel, AirData, Ambient};
use nalgebra::{SVector, Vector3};
use num_dual::Dual64;

fn main() {
    let path = std::env::args().nth(1).expect("file");
    let ac = flightlin::io::jsbsim::load(&path).expect("load");
    let x0 = [120.0, 2.0, 8.0, 0.1, 0.05, -0.02, 0.3, -0.1, 0.05, 0.0];
    let eval = |x: &[Dual64]| {
        let c = |v: f64| Dual64::from(v);
        let air = AirData::new(
            Vector3::new(x[0], x[1], x[2]),
            Vector3::new(x[3], x[4], x[5]),
            Vector3::new(c(0.0), c(0.0), c(0.0)),
            SVector::from([x[9] * 1e4 + c(1e4), x[6], x[7], x[8]]),
            Ambient::at(c(3000.0), c(0.909), c(328.0)),
        );
        let a = ac.aero.actions(&air);
        [a.force.x, a.force.y, a.force.z, a.moment.x, a.moment.y, a.moment.z]
    };
    for k in 0..10 {
        let xs: Vec<Dual64> = (0..10).map(|i| if i == k { Dual64::new(x0[i], 1.0) } else { Dual64::from(x0[i]) }).collect();
        let d = eval(&xs);
        let h = 1e-6 * (1.0 + f64::abs(x0[k]));
        let f = |s: f64| {
            let xs: Vec<Dual64> = (0..10).map(|i| Dual64::from(x0[i] + if i == k { s } else { 0.0 })).collect();
            eval(&xs).map(|v| v.re)
        };
        let (fp, fm) = (f(h), f(-h));
        for r in 0..6 {
            let fd = (fp[r] - fm[r]) / (2.0 * h);
            let err = (d[r].eps - fd).abs() / (1.0 + fd.abs());
            if err > 1e-4 {
                println!("var {k} row {r}: dual {} fd {}", d[r].eps, fd);
            }
        }
    }
    println!("done");
}
