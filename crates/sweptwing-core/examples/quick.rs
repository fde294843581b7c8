use sweptwing_core::*;
fn main() {
    let o = FlutterOptions::default();
    let f = flutter::flutter(&Case::lee_1997(), &o).unwrap();
    println!("lee {:?} {:.7} {:.7}", f.kind, f.speed, f.frequency_ratio);
    let mut c = Case::eken_kaya_2015();
    c.wing.modes = ModeShapes::Section; c.aero.lift_slope = LiftSlope::TwoPi;
    let f = flutter::flutter(&c, &o).unwrap();
    println!("sec {:.7} {:.7}", f.speed, f.frequency_ratio);
    for slope in [LiftSlope::TwoPi, LiftSlope::ThreeD] {
        for s in [0.0, 15.0, 30.0, 45.0, 60.0] {
            let mut c = Case::eken_kaya_2015(); c.wing.sweep_deg = s; c.aero.lift_slope = slope;
            let f = flutter::flutter(&c, &o).unwrap();
            println!("{slope} {s} {:?} U*={:.6} w={:.5} V={:.3} C={:.5}", f.kind, f.speed, f.frequency_ratio, f.velocity_m_s.unwrap(), c.lift_slope_value());
        }
    }
}
