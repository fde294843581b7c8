//! Dimensional wings (`[wing.dimensional]`): the conversion against hand formulas, its inverse,
//! the paper's Table 2 through it, and the files that hold it.

use std::f64::consts::PI;
use sweptwing_core::case::{BENDING_ROOT_EXACT, DETERMINED_BY_DIMENSIONAL};
use sweptwing_core::fields::FIELDS;
use sweptwing_core::sweep::table2;
use sweptwing_core::{Case, Error, FlutterOptions, ModeShapes};

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// Every numeric nondimensional field (not a dimensional input) of two cases agrees to `tol`.
fn same_nondimensional(a: &Case, b: &Case, tol: f64, what: &str) {
    for f in FIELDS.iter().filter(|f| f.is_number() && !f.is_dimensional()) {
        let (x, y) = (a.get(f.key).unwrap(), b.get(f.key).unwrap());
        let close = if y == 0.0 { x == 0.0 } else { rel(x, y) <= tol };
        assert!(close, "{what}: {} = {x} against {y}", f.key);
    }
    let (ra, rb) = (a.reference.b_omega_alpha.unwrap(), b.reference.b_omega_alpha.unwrap());
    assert!(rel(ra, rb) <= tol, "{what}: b_omega_alpha {ra} against {rb}");
}

/// eken-kaya-2015 and lee-1997 (with cantilever modes) expressed in SI units and derived back
/// give every nondimensional field to 1e-12, the reference included.
#[test]
fn nondimensional_cases_round_trip_through_the_dimensional_form() {
    let eken = Case::eken_kaya_2015();
    let mut lee = Case::lee_1997();
    lee.wing.modes = ModeShapes::Cantilever;
    lee.wing.span_ratio = 8.0;
    lee.reference.b_omega_alpha = Some(0.3 * 2.0 * PI * 5.0);
    for (name, case, chord, rho, omega) in
        [("eken-kaya-2015", eken, 0.3, 1.225, None), ("lee-1997", lee, 0.6, 0.9, Some(2.0 * PI * 5.0))]
    {
        let dim = case.to_dimensional(chord, rho, omega).unwrap();
        let d = dim.wing.dimensional.unwrap();
        assert_eq!((d.chord_m, d.air_density_kg_m3), (chord, rho));
        same_nondimensional(&dim, &case, 1e-12, name);
        // The TOML of the dimensional case reads back as it.
        assert_eq!(Case::from_toml_str(&dim.to_toml()).unwrap(), dim, "{name}");
    }
}

/// The eken-kaya-2015 preset in SI units (its [aero] and bending root kept) gives the flutter
/// speeds and frequencies of its Table 2 sweep to 1e-9 of the nondimensional preset's.
#[test]
fn table2_through_the_dimensional_form_matches_the_preset() {
    let eken = Case::eken_kaya_2015();
    let dim = eken.to_dimensional(0.3, 1.225, None).unwrap();
    assert_eq!((dim.aero, dim.wing.bending_root), (eken.aero, eken.wing.bending_root));
    let (ours, theirs) =
        (table2(&dim, &FlutterOptions::default()).unwrap(), table2(&eken, &FlutterOptions::default()).unwrap());
    assert_eq!(ours.len(), theirs.len());
    for (o, t) in ours.iter().zip(&theirs) {
        for (a, b) in [(o.two_pi, t.two_pi), (o.three_d, t.three_d)] {
            assert_eq!(a.kind, b.kind);
            assert!(rel(a.speed, b.speed) < 1e-9, "Λ = {}: U* {} against {}", o.paper.sweep_deg, a.speed, b.speed);
            assert!(rel(a.frequency_ratio, b.frequency_ratio) < 1e-9, "Λ = {}", o.paper.sweep_deg);
            assert!(rel(a.velocity_m_s.unwrap(), b.velocity_m_s.unwrap()) < 1e-9);
            // The dimensional case knows ω_α; the nondimensional one does not.
            let w = dim.omega_alpha_rad_s().unwrap();
            assert!(rel(a.frequency_rad_s.unwrap(), a.frequency_ratio * w) < 1e-15);
            assert!(rel(a.frequency_hz.unwrap(), a.frequency_ratio * w / (2.0 * PI)) < 1e-15);
            assert_eq!((b.frequency_rad_s, b.frequency_hz), (None, None));
        }
    }
}

/// The Goland wing against the formulas by hand: μ = m/(πρb²), a = 2·0.33 − 1 = −0.34,
/// x_α = 2(0.43 − 0.33) = 0.2, r_α² = I/(m b²), l/b, ω_α = (π/2)/l·√(GJ/I) for sin(πη/2), and
/// ω_h = (β₁/l)²√(EI/m) for the exact cantilever root (c1/c3 = β₁⁴).
#[test]
fn goland_conversion_against_hand_formulas() {
    let g = Case::goland();
    let (l, c, m, i, ei, gj, rho) = (6.096, 1.8288, 35.71, 8.64, 9.77e6, 0.99e6, 1.225);
    let b = c / 2.0;
    let s = &g.section;
    assert!(rel(s.mu, m / (PI * rho * b * b)) < 1e-14, "mu {}", s.mu);
    assert!(rel(s.a, -0.34) < 1e-14, "a {}", s.a);
    assert!(rel(s.x_alpha, 0.2) < 1e-14, "x_alpha {}", s.x_alpha);
    assert!(rel(s.r_alpha * s.r_alpha, i / (m * b * b)) < 1e-14);
    assert!(rel(g.wing.span_ratio, l / b) < 1e-14);
    let omega_alpha = (PI / 2.0) / l * (gj / i).sqrt();
    assert!(rel(g.omega_alpha_rad_s().unwrap(), omega_alpha) < 1e-13, "{:?}", g.omega_alpha_rad_s());
    let beta = BENDING_ROOT_EXACT;
    let omega_h = (beta / l).powi(2) * (ei / m).sqrt();
    assert!(rel(s.omega_ratio, omega_h / omega_alpha) < 1e-9, "omega_ratio {}", s.omega_ratio);
    assert!(rel(g.reference.b_omega_alpha.unwrap(), b * omega_alpha) < 1e-13);
    assert!(rel(g.frequency_hz(1.0).unwrap(), omega_alpha / (2.0 * PI)) < 1e-13);
    // Linear, undamped, 2π strip theory at the exact root.
    assert_eq!(
        (g.springs.gamma_alpha, g.springs.gamma_xi, g.springs.beta_alpha, g.springs.beta_xi),
        (0.0, 0.0, 1.0, 1.0)
    );
    assert_eq!((s.zeta_xi, s.zeta_alpha, g.wing.sweep_deg, g.wing.bending_root), (0.0, 0.0, 0.0, beta));
}

/// The goland and hale-patil-2001 presets round trip through TOML exactly, and the file states
/// the table but none of the keys it determines.
#[test]
fn dimensional_presets_round_trip_through_toml() {
    for case in [Case::goland(), Case::hale_patil_2001()] {
        let text = case.to_toml();
        assert_eq!(Case::from_toml_str(&text).unwrap(), case, "{text}");
        assert!(text.contains("[wing.dimensional]\nsemi_span_m = "), "{text}");
        for key in DETERMINED_BY_DIMENSIONAL {
            let (_, k) = key.split_once('.').unwrap();
            assert!(!text.lines().any(|l| l.starts_with(&format!("{k} ="))), "{key} in\n{text}");
        }
    }
}

/// Setting a dimensional input re-derives the section; the keys the table determines cannot be
/// set beside it; a nondimensional case has no dimensional fields to get or set.
#[test]
fn set_and_get_through_the_registry() {
    let mut g = Case::goland();
    let before = g.section.omega_ratio;
    g.set("wing.dimensional.ei_n_m2", 4.0 * 9.77e6).unwrap();
    assert!(rel(g.section.omega_ratio, 2.0 * before) < 1e-14);
    g.set("gj_n_m2", 4.0 * 0.99e6).unwrap();
    assert!(rel(g.section.omega_ratio, before) < 1e-14);
    assert_eq!(g.get("semi_span_m").unwrap(), 6.096);
    g.validate().unwrap();
    for key in ["section.mu", "span_ratio", "omega_ratio"] {
        let e = g.set(key, 1.0).unwrap_err();
        assert!(
            matches!(e, Error::CaseRule { .. }) && e.to_string().contains("determined by [wing.dimensional]"),
            "{e}"
        );
    }
    let mut eken = Case::eken_kaya_2015();
    let e = eken.set("wing.dimensional.gj_n_m2", 1e6).unwrap_err();
    assert_eq!(e.to_string(), "wing.dimensional.gj_n_m2: needs [wing.dimensional] (this case is nondimensional)");
    assert!(eken.get("chord_m").is_err());
    assert_eq!(eken.omega_alpha_rad_s(), None);
    // A section changed behind the table's back is refused, naming the key.
    let mut g = Case::goland();
    g.section.mu = 20.0;
    assert!(g.validate().unwrap_err().to_string().starts_with("section.mu: determined by"));
}

/// Bad dimensional tables: one line naming the field.
#[test]
fn bad_dimensional_tables_name_the_field() {
    let full = Case::goland().to_toml();
    let with = |from: &str, to: &str| {
        assert!(full.contains(from), "{from}");
        full.replace(from, to)
    };
    let bad = [
        (with("chord_m = 1.8288\n", ""), "wing.dimensional.chord_m"),
        (with("ei_n_m2 = 9770000.0", "ei_n_m2 = -9770000.0"), "wing.dimensional.ei_n_m2"),
        (with("elastic_axis = 0.33", "elastic_axis = 1.2"), "wing.dimensional.elastic_axis = 1.2: outside the chord"),
        (with("[section]\n", "[section]\nmu = 11\n"), "section.mu: determined by [wing.dimensional]"),
        (with("[wing]\n", "[wing]\nspan_ratio = 6\n"), "wing.span_ratio: determined by [wing.dimensional]"),
        (full.clone() + "\n[reference]\nb_omega_alpha = 80\n", "reference.b_omega_alpha: determined by"),
        (with("modes = \"cantilever\"", "modes = \"section\""), "wing.modes: must be 'cantilever'"),
        (
            with("inertia_per_length_kg_m = 8.64", "inertia_per_length_kg_m = 0.3"),
            "wing.dimensional.inertia_per_length_kg_m",
        ),
        (with("semi_span_m = 6.096", "semi_span_m = 0.05"), "wing.dimensional.semi_span_m: gives wing.span_ratio"),
        (with("air_density_kg_m3 = 1.225", "air_density_kg_m3 = inf"), "wing.dimensional.air_density_kg_m3"),
        (with("chord_m = 1.8288", "chord = 1.8288"), "chord"),
    ];
    for (text, needle) in bad {
        let msg = Case::from_toml_str(&text).unwrap_err().to_string();
        assert!(msg.contains(needle) && !msg.contains('\n'), "{needle}: {msg}");
    }
}
