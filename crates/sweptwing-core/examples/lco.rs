//! The limit-cycle oscillation of Eken & Kaya's wing (2015, Table 1) at 1.2 times its flutter
//! speed, by time marching (RK4) and by harmonic balance: `cargo run --example lco` from the
//! workspace root.

use sweptwing_core::Case;
use sweptwing_core::lco::MAX_VALID_PITCH_DEG;
use sweptwing_core::ops::{self, Control, HbRequest, LcoRequest, Speed};

fn main() -> Result<(), sweptwing_core::Error> {
    let case = Case::eken_kaya_2015();
    let speed = Speed::Ratio(1.2);
    let rk4 = ops::lco(&case, &LcoRequest { speed, ..LcoRequest::default() }, &Control::NONE)?;
    let hb = ops::hb(&case, &HbRequest { speed, ..HbRequest::default() }, &Control::NONE)?;
    let e = hb.solution.extent();
    println!("Eken & Kaya (2015) wing at U = 1.2 U_F (U* = {:.4}):", rk4.speed.speed);
    println!(
        "  RK4:              {} of pitch amplitude {:.3}°, ω/ω_α = {:.4}",
        rk4.lco.kind.as_str(),
        rk4.lco.amplitude_deg,
        rk4.lco.frequency_ratio.unwrap_or(f64::NAN)
    );
    println!(
        "  harmonic balance: pitch amplitude {:.3}°, ω/ω_α = {:.4}, Floquet-{}",
        e.amplitude.to_degrees(),
        hb.solution.frequency_ratio(),
        if hb.stable { "stable" } else { "unstable" }
    );
    let peak = rk4.lco.amplitude_deg + rk4.lco.mean_deg.abs();
    if peak > MAX_VALID_PITCH_DEG {
        println!(
            "  (peak pitch {peak:.1}° is beyond the model's {MAX_VALID_PITCH_DEG}° validity: small angles, attached flow)"
        );
    }
    Ok(())
}
