//! The linear flutter speed of Eken & Kaya's wing (2015, Table 1) at a few sweep angles:
//! `cargo run --example flutter` from the workspace root.

use sweptwing_core::Case;
use sweptwing_core::ops::{self, Control, FlutterRequest};

fn main() -> Result<(), sweptwing_core::Error> {
    println!("Eken & Kaya (2015) wing, 3-D lift slope: the linear flutter boundary");
    println!("{:>9}  {:>8}  {:>8}  {:>8}  {:>6}", "sweep_deg", "U*_F", "U_n*", "m/s", "ω/ω_α");
    for sweep_deg in [0.0, 30.0, 60.0] {
        let mut case = Case::eken_kaya_2015();
        case.wing.sweep_deg = sweep_deg;
        let r = ops::flutter(&case, &FlutterRequest::default(), &Control::NONE)?;
        let f = &r.flutter;
        let m_s = f.velocity_m_s.map_or_else(|| "-".to_string(), |v| format!("{v:.1}"));
        println!("{sweep_deg:>9.0}  {:>8.4}  {:>8.4}  {m_s:>8}  {:>6.4}", f.speed, f.speed_normal, f.frequency_ratio);
    }
    Ok(())
}
