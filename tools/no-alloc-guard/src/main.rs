//! Runs the no-alloc core without `std` or an allocator and exits 0 when the answers are
//! right: the lee-1997 flutter speed, a short RK4 run, and three LCO measurements on two
//! lockstep lanes equal to the single-trajectory ones, and the limit cycle of a 2+2 mode
//! model.
#![no_std]
#![no_main]

use sweptwing_core::Case;
use sweptwing_core::flutter::{FlutterOptions, flutter};
use sweptwing_core::integrate::{Rk4, initial_state};
use sweptwing_core::lco::{LcoKind, LcoOptions, measure, measure_of};
use sweptwing_core::modal::{self, ModalModel};
use sweptwing_core::model::Aeroelastic;
use sweptwing_core::settle::{Work, measure_all};

// The C runtime provides `_start`, `memcpy` and friends; nothing here provides an allocator.
#[link(name = "c")]
unsafe extern "C" {}

/// The prebuilt `core` refers to the unwinding personality even under `panic = "abort"`.
#[unsafe(no_mangle)]
extern "C" fn rust_eh_personality() {}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

fn check() -> Result<(), i32> {
    let case = Case::lee_1997();
    let f = flutter(&case, &FlutterOptions::default()).map_err(|_| 3)?;
    if (f.speed - 6.285092).abs() > 2e-6 {
        return Err(4);
    }
    let model = Aeroelastic::new(&case).map_err(|_| 5)?.at_speed(1.5 * f.speed).map_err(|_| 6)?;
    let mut x = initial_state(&case);
    let mut rk = Rk4::new(model, 0.05, &x, true).map_err(|_| 7)?;
    for _ in 0..20_000 {
        x = rk.step(&x);
    }
    if !x.iter().all(|v| v.is_finite()) || x[2].abs() > 1.0 {
        return Err(8);
    }
    // Three measurements on two lanes (one refill): rest, and two LCOs.
    let sys = Aeroelastic::new(&case).map_err(|_| 9)?;
    let mut work = [Work { model, x0: initial_state(&case), forced: true }; 3];
    for (w, r) in work.iter_mut().zip([0.9, 1.3, 1.6]) {
        w.model = sys.at_speed(r * f.speed).map_err(|_| 10)?;
    }
    let o = LcoOptions::default();
    let (mut wrong, mut done) = (0, 0);
    measure_all::<2>(&work, &o, &sweptwing_core::Control::NONE, |k, r| {
        done += 1;
        let single = measure(&work[k].model, &work[k].x0, true, &o);
        let kind = if k == 0 { LcoKind::Equilibrium } else { LcoKind::Lco };
        match (r, single) {
            (Ok(a), Ok(b)) if a.kind == kind && a.amplitude_deg.to_bits() == b.amplitude_deg.to_bits() => {}
            _ => wrong += 1,
        }
    });
    if wrong != 0 || done != 3 {
        return Err(11);
    }
    // Two bending and two torsion modes of eken-kaya-2015 above flutter: a limit cycle.
    let mut two = Case::eken_kaya_2015();
    two.wing.bending_modes = 2;
    two.wing.torsion_modes = 2;
    let model = ModalModel::<16>::new(&two, 4.4 * two.cos_sweep()).map_err(|_| 12)?;
    let x0 = modal::initial_state::<16>(&two);
    let (lco, state) = measure_of(&model, &x0, true, &o, &sweptwing_core::Control::NONE).map_err(|_| 13)?;
    if lco.kind != LcoKind::Lco || !(lco.amplitude_deg > 10.0) || !state.iter().all(|v| v.is_finite()) {
        return Err(14);
    }
    Ok(())
}

#[unsafe(no_mangle)]
pub extern "C" fn main(_argc: i32, _argv: *const *const u8) -> i32 {
    match check() {
        Ok(()) => 0,
        Err(code) => code,
    }
}
