//! LCO settling in lockstep against the single-trajectory measurement: every work item that a
//! lane of [`settle`] measures (lanes refilled from the queue) gives [`lco::measure`]'s result
//! bit for bit, errors included, and the from-rest bifurcation diagram on lockstep lanes is the
//! per-speed `poincare_at` diagram point for point.

use std::sync::atomic::{AtomicBool, Ordering};
use sweptwing_core::flutter::{self, FlutterKind};
use sweptwing_core::integrate::initial_state;
use sweptwing_core::lco::{self, Lco, LcoKind, LcoOptions};
use sweptwing_core::model::{Aeroelastic, Model, State};
use sweptwing_core::settle::{Work, measure_all, settle};
use sweptwing_core::sweep::{
    BifurcationOptions, BifurcationPoint, Control, Direction, Quantity, bifurcation, grid_sweep, poincare_at,
};
use sweptwing_core::{Case, Error, FlutterOptions};

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(f)
}

fn swept(deg: f64) -> Case {
    let mut case = Case::eken_kaya_2015();
    case.wing.sweep_deg = deg;
    case
}

/// The case's models at `ratios` × its linear flutter speed.
fn models_at(case: &Case, ratios: &[f64]) -> Vec<Model> {
    let sys = Aeroelastic::new(case).unwrap();
    let f = flutter::flutter_of(&sys, &FlutterOptions::default()).unwrap();
    assert_eq!(f.kind, FlutterKind::Flutter, "{f:?}");
    ratios.iter().map(|r| sys.at_speed(r * f.speed).unwrap()).collect()
}

fn from_rest(case: &Case, ratios: &[f64]) -> Vec<Work> {
    let x0 = initial_state(case);
    models_at(case, ratios).into_iter().map(|model| Work { model, x0, forced: true }).collect()
}

/// Nineteen runs of three cases: rest, period-1 LCOs, a period-1 orbit with three maxima (Lee
/// 1997 past its secondary bifurcation), period-doubled orbits (the 60° wing from 6 U_L, at half
/// the frequency of 5.5 U_L), runs that do not settle by τ_max (Lee at 6 U_L), divergence (the
/// 60° wing from 7.5 U_L), and unforced starts off rest.
fn work() -> Vec<Work> {
    let mut w = from_rest(&swept(60.0), &[0.5, 0.9, 1.5, 2.0, 4.0, 5.5, 6.0, 6.5, 7.0, 7.5, 8.0]);
    w.extend(from_rest(&Case::lee_1997(), &[0.9, 1.5, 2.2, 6.0]));
    let off_rest: State = [0.02, 0.0, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0];
    for model in models_at(&Case::lee_1997(), &[1.3, 2.5]) {
        w.push(Work { model, x0: off_rest, forced: false });
    }
    w.extend(from_rest(&swept(0.0), &[1.2, 3.0]));
    w
}

/// Equal bit for bit, NaN means and all.
fn same(a: &Lco, b: &Lco) -> bool {
    let bits = |v: f64| v.to_bits();
    a.kind == b.kind
        && bits(a.amplitude_deg) == bits(b.amplitude_deg)
        && bits(a.mean_deg) == bits(b.mean_deg)
        && bits(a.plunge_amplitude) == bits(b.plunge_amplitude)
        && bits(a.plunge_mean) == bits(b.plunge_mean)
        && a.frequency_ratio.map(bits) == b.frequency_ratio.map(bits)
        && a.period_k == b.period_k
        && a.converged == b.converged
        && bits(a.tau_end) == bits(b.tau_end)
        && a.state.iter().zip(&b.state).all(|(p, q)| bits(*p) == bits(*q))
}

fn same_result(a: &Result<Lco, Error>, b: &Result<Lco, Error>) -> bool {
    match (a, b) {
        (Ok(a), Ok(b)) => same(a, b),
        (Err(a), Err(b)) => a == b,
        _ => false,
    }
}

/// `measure_all` on `N` lanes: one result per item reported, in input order (`None`: none).
fn lockstep<const N: usize>(work: &[Work], options: &LcoOptions) -> Vec<Option<Result<Lco, Error>>> {
    let mut out: Vec<Option<Result<Lco, Error>>> = vec![None; work.len()];
    measure_all::<N>(work, options, &Control::NONE, |k, r| {
        assert!(out[k].is_none(), "item {k} reported twice");
        out[k] = Some(r);
    });
    out
}

fn single(w: &Work, options: &LcoOptions) -> Result<Lco, Error> {
    lco::measure(&w.model, &w.x0, w.forced, options)
}

#[test]
fn lockstep_settling_is_the_single_measurement_bit_for_bit() {
    let work = work();
    assert_eq!(work.len(), 19);
    let options = LcoOptions::default();
    let expected: Vec<Result<Lco, Error>> = work.iter().map(|w| single(w, &options)).collect();
    // What the items cover.
    let ok: Vec<&Lco> = expected.iter().map(|r| r.as_ref().unwrap()).collect();
    let has = |f: &dyn Fn(&Lco) -> bool| ok.iter().any(|l| f(l));
    assert!(has(&|l| l.kind == LcoKind::Equilibrium));
    assert!(has(&|l| l.kind == LcoKind::Lco && l.period_k == 1 && l.converged));
    assert!(has(&|l| l.kind == LcoKind::Lco && l.period_k == 3));
    assert!(has(&|l| l.kind == LcoKind::Divergent));
    assert!(has(&|l| !l.converged && l.tau_end == options.tau_max));
    // Period doubling on the 60° wing: four maxima per period at about half the frequency.
    let (before, after) = (ok[5], ok[6]);
    assert_eq!((before.period_k, after.period_k), (2, 4), "{before:?} {after:?}");
    assert!(after.frequency_ratio.unwrap() < 0.6 * before.frequency_ratio.unwrap());
    // Lane counts that the item count is not a multiple of (19 = 2·8 + 3 = 6·3 + 1), and one lane.
    for got in [lockstep::<8>(&work, &options), lockstep::<3>(&work, &options), lockstep::<1>(&work, &options)] {
        for (k, (g, e)) in got.iter().zip(&expected).enumerate() {
            let g = g.as_ref().unwrap_or_else(|| panic!("item {k} not reported"));
            assert!(same_result(g, e), "item {k}: lockstep {g:?} != single {e:?}");
        }
    }
    // Other settings reach every lane the same way.
    let tight = LcoOptions { tau_max: 3000.0, block: 8, rel_tol: 1e-9, ..LcoOptions::default() };
    let got = lockstep::<8>(&work, &tight);
    for (k, (g, w)) in got.iter().zip(&work).enumerate() {
        let e = single(w, &tight);
        assert!(same_result(g.as_ref().unwrap(), &e), "item {k}: {g:?} != {e:?}");
    }
}

#[test]
fn errors_are_the_single_measurement_s_and_the_first_one_stops_the_queue() {
    // β_α = 10⁶ at U* = 50: dτ = 0.05 is refused before the run (StepUnstable). γ_α = 10⁹ at
    // 1.3 U_L: the stiffened motion blows the step up during the run (NumericalInstability).
    let mut stiff = Case::eken_kaya_2015();
    stiff.springs.beta_alpha = 1e6;
    let refused = Aeroelastic::new(&stiff).unwrap().at_speed(50.0).unwrap();
    let mut hard = Case::eken_kaya_2015();
    hard.springs.gamma_alpha = 1e9;
    let blows_up = models_at(&hard, &[1.3])[0];
    let fine = work();
    let options = LcoOptions::default();
    let item = |model: Model, case: &Case| Work { model, x0: initial_state(case), forced: true };
    for (bad, at) in [(item(refused, &stiff), 3), (item(blows_up, &hard), 3), (item(blows_up, &hard), 10)] {
        let mut queue: Vec<Work> = fine[..12].to_vec();
        queue.insert(at, bad);
        let expected: Vec<Result<Lco, Error>> = queue.iter().map(|w| single(w, &options)).collect();
        let first = expected.iter().position(Result::is_err).unwrap();
        assert_eq!(first, at);
        assert!(matches!(expected[at], Err(Error::StepUnstable { .. } | Error::NumericalInstability { .. })));
        let got = lockstep::<8>(&queue, &options);
        // Everything up to the failing item is reported; anything reported is the single result.
        for (k, (g, x)) in got.iter().zip(&expected).enumerate() {
            match g {
                Some(g) => assert!(same_result(g, x), "item {k}: {g:?} != {x:?}"),
                None => assert!(k > first, "item {k} before the failing one not reported"),
            }
        }
    }
    // The sweeps return the first failing item's error, as a serial run of the single
    // measurement does.
    let err = sweptwing_core::ops::lco_sweep(
        &hard,
        &sweptwing_core::ops::LcoSweepRequest::at(vec![0.5, 0.8, 1.3, 1.5]),
        &Control::NONE,
    )
    .unwrap_err();
    let serial = from_rest(&hard, &[0.5, 0.8, 1.3, 1.5]).iter().find_map(|w| single(w, &options).err()).unwrap();
    assert_eq!(err, serial);
    // Options refused for every item are refused once.
    let bad = LcoOptions { block: 1, ..LcoOptions::default() };
    let got = lockstep::<8>(&fine, &bad);
    assert_eq!(got[0], Some(single(&fine[0], &bad)));
    assert!(got[1..].iter().all(Option::is_none));
    assert!(lockstep::<8>(&[], &bad).is_empty());
}

#[test]
fn a_stop_keeps_the_items_done_and_ends_the_others_as_interrupted() {
    let work = work();
    let options = LcoOptions::default();
    let stop = AtomicBool::new(false);
    let control = Control::stop_on(&stop);
    let mut got: Vec<Option<Result<Lco, Error>>> = vec![None; work.len()];
    let mut done = 0;
    settle::<8>(
        &options,
        None,
        &control,
        {
            let mut items = work.iter().copied().enumerate();
            move || items.next()
        },
        |_, _| {},
        |k, r| {
            got[k] = Some(r);
            done += 1;
            if done == 3 {
                stop.store(true, Ordering::Relaxed);
            }
        },
    );
    let finished: Vec<usize> = (0..work.len()).filter(|&k| matches!(got[k], Some(Ok(_)))).collect();
    assert_eq!(finished.len(), 3, "{got:?}");
    for &k in &finished {
        assert!(same_result(got[k].as_ref().unwrap(), &single(&work[k], &options)), "item {k}");
    }
    // The lanes running at the stop end interrupted; nothing after them starts.
    let interrupted = got.iter().filter(|g| matches!(g, Some(Err(Error::Interrupted)))).count();
    assert!((1..=8).contains(&interrupted), "{got:?}");
    assert!(got.iter().flatten().all(|r| matches!(r, Ok(_) | Err(Error::Interrupted))));
}

/// The from-rest diagram as it was computed before the lockstep lanes: `poincare_at` per speed.
fn per_speed(case: &Case, ratios: &[f64], o: &BifurcationOptions) -> Vec<BifurcationPoint> {
    let sys = Aeroelastic::new(case).unwrap();
    let fl = flutter::flutter_of(&sys, &FlutterOptions::default()).unwrap();
    let x0 = initial_state(case);
    ratios
        .iter()
        .map(|&r| {
            let model = sys.at_speed(r * fl.speed).unwrap();
            let (l, alpha_deg) = poincare_at(&model, &x0, true, o, &Control::NONE).unwrap();
            BifurcationPoint {
                speed_ratio: r,
                direction: Direction::FromRest,
                kind: l.kind,
                converged: l.converged,
                alpha_deg,
                mean_deg: Some(l.mean_deg).filter(|m| !m.is_nan()),
            }
        })
        .collect()
}

fn same_point(a: &BifurcationPoint, b: &BifurcationPoint) -> bool {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    a.speed_ratio == b.speed_ratio
        && a.direction == b.direction
        && a.kind == b.kind
        && a.converged == b.converged
        && bits(&a.alpha_deg) == bits(&b.alpha_deg)
        && a.mean_deg.map(f64::to_bits) == b.mean_deg.map(f64::to_bits)
}

#[test]
fn from_rest_diagram_is_the_per_speed_diagram_point_for_point() {
    let o = BifurcationOptions::default();
    // Rest, period-1, the three-maxima orbit, period doubling and divergence; 13 and 11 speeds.
    let cases: [(Case, Vec<f64>); 2] = [
        (Case::lee_1997(), vec![0.9, 1.1, 1.3, 1.5, 1.7, 1.9, 2.1, 2.2, 2.3, 2.4, 2.5, 2.6, 3.0]),
        (swept(60.0), vec![0.5, 0.9, 1.5, 2.0, 4.0, 5.5, 6.0, 6.5, 7.0, 7.5, 8.0]),
    ];
    for (case, ratios) in &cases {
        let expected = per_speed(case, ratios, &o);
        for threads in [1, 2] {
            let got = in_pool(threads, || bifurcation(case, ratios, Direction::FromRest, &o, &Control::NONE)).unwrap();
            assert_eq!(got.len(), expected.len());
            for (g, e) in got.iter().zip(&expected) {
                assert!(same_point(g, e), "{threads} threads, U/U_L = {}: {g:?} != {e:?}", e.speed_ratio);
            }
        }
    }
    // The diagram of the 60° wing has its rest and its divergence.
    let ek = per_speed(&cases[1].0, &cases[1].1, &o);
    assert!(ek.iter().any(|p| p.kind == LcoKind::Divergent && p.alpha_deg.is_empty()));
    assert!(ek.iter().any(|p| p.kind == LcoKind::Equilibrium && p.alpha_deg.len() == 1));
}

#[test]
fn lco_sweep_and_lco_grid_are_the_single_measurement_per_point() {
    let case = Case::lee_1997();
    let ratios = vec![0.9, 1.2, 1.5, 1.8, 2.2, 2.6, 3.0, 0.7, 1.1, 4.0];
    let options = LcoOptions::default();
    let expected: Vec<Lco> = from_rest(&case, &ratios).iter().map(|w| single(w, &options).unwrap()).collect();
    for threads in [1, 2] {
        let rec = in_pool(threads, || {
            sweptwing_core::ops::lco_sweep(
                &case,
                &sweptwing_core::ops::LcoSweepRequest::at(ratios.clone()),
                &Control::NONE,
            )
        })
        .unwrap();
        assert_eq!(rec.points.iter().map(|p| p.speed_ratio).collect::<Vec<_>>(), ratios);
        for (p, e) in rec.points.iter().zip(&expected) {
            assert!(same(&p.lco, e), "U/U_L = {}: {:?} != {e:?}", p.speed_ratio, p.lco);
        }
    }
    // An LCO grid: each point its own case and flutter speed.
    let gammas = [20.0, 40.0, 80.0];
    let mus = [50.0, 100.0, 150.0];
    let rows = grid_sweep(
        &case,
        &[("gamma_alpha", &gammas), ("mu", &mus)],
        Quantity::Lco { speed_ratio: 1.5 },
        &Control::NONE,
    )
    .unwrap();
    assert_eq!(rows.len(), 9);
    for row in &rows {
        let mut c = case;
        c.set("gamma_alpha", row.values[0]).unwrap();
        c.set("mu", row.values[1]).unwrap();
        let w = &from_rest(&c, &[1.5])[0];
        let e = single(w, &options).unwrap();
        assert!(same(row.lco.as_ref().unwrap(), &e), "{:?}: {:?} != {e:?}", row.values, row.lco);
    }
}
