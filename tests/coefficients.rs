//! The equation coefficients and modal constants of sweptwing-core against the symbolic
//! derivation `tools/derive_coefficients.py`.
//!
//! The fixture `data/coefficients.json` holds eight random parameter sets (both mode shapes,
//! swept forward and back, damped, varied Wagner coefficients) with c1..c13 and A1..A12, B1..B12
//! evaluated at 30 digits from expressions derived from the energies and strip-theory loads.
//! Regenerate it with `python3 tools/derive_coefficients.py --fixture tests/data/coefficients.json`
//! and check it is current with `--check`.

use serde::Deserialize;
use sweptwing_core::model::Coefficients;
use sweptwing_core::modes::ModalConstants;
use sweptwing_core::{Case, LiftSlope, ModeShapes};

const FIXTURE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data/coefficients.json");

/// Relative tolerance, absolute for values below 1.
const TOLERANCE: f64 = 1e-12;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Fixture {
    generator: String,
    cases: Vec<Entry>,
    piecewise: Vec<PiecewiseEntry>,
    multimode: Vec<MultimodeEntry>,
}

/// Several modes: the mode-pair integrals and the projected matrices of the multi-mode
/// derivation (step 7), rows [plunge₁..plunge_N, pitch₁..pitch_M], columns q = [ξ₁..ξ_N, θ₁..θ_M].
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MultimodeEntry {
    inputs: MultimodeInputs,
    bending_roots: Vec<f64>,
    mass: Vec<Vec<f64>>,
    damping: Vec<Vec<f64>>,
    stiffness: Vec<Vec<f64>>,
    structural: Vec<Vec<f64>>,
    lag: Vec<Vec<f64>>,
    forcing: Vec<Vec<f64>>,
    integrals: std::collections::BTreeMap<String, Vec<Vec<f64>>>,
}

#[derive(Deserialize)]
struct MultimodeInputs {
    #[serde(flatten)]
    single: Inputs,
    bending_modes: u8,
    torsion_modes: u8,
}

/// A piecewise-linear restoring law with the affine pieces (p_r, q_r) of its excess
/// e = G − βx per region (below, in, above the gap) and its describing function at one amplitude,
/// as the derivation reads them off Price, Alighanbari & Lee's form.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PiecewiseEntry {
    law: PiecewiseInputs,
    affine: [[f64; 2]; 3],
    amplitude: f64,
    describing: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PiecewiseInputs {
    beta: f64,
    start: f64,
    width: f64,
    inner: f64,
    preload: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Entry {
    inputs: Inputs,
    modal: [f64; 13],
    a: [f64; 11],
    a12: [f64; 2],
    b: [f64; 11],
    b12: [f64; 2],
}

#[derive(Deserialize)]
struct Inputs {
    mu: f64,
    a: f64,
    x_alpha: f64,
    r_alpha: f64,
    omega_ratio: f64,
    zeta_xi: f64,
    zeta_alpha: f64,
    modes: String,
    bending_root: f64,
    sweep_deg: f64,
    span_ratio: f64,
    lift_slope: f64,
    psi1: f64,
    psi2: f64,
    eps1: f64,
    eps2: f64,
    speed_normal: f64,
}

impl Inputs {
    fn case(&self) -> Case {
        let mut case = Case::default();
        let s = &mut case.section;
        s.mu = self.mu;
        s.a = self.a;
        s.x_alpha = self.x_alpha;
        s.r_alpha = self.r_alpha;
        s.omega_ratio = self.omega_ratio;
        s.zeta_xi = self.zeta_xi;
        s.zeta_alpha = self.zeta_alpha;
        let w = &mut case.wing;
        w.modes = match self.modes.as_str() {
            "cantilever" => ModeShapes::Cantilever,
            "section" => ModeShapes::Section,
            other => panic!("unknown modes {other:?} in the fixture"),
        };
        w.sweep_deg = self.sweep_deg;
        w.span_ratio = self.span_ratio;
        w.bending_root = self.bending_root;
        case.aero.lift_slope = LiftSlope::Value(self.lift_slope);
        let g = &mut case.aero.wagner;
        g.psi1 = self.psi1;
        g.psi2 = self.psi2;
        g.eps1 = self.eps1;
        g.eps2 = self.eps2;
        case
    }
}

fn fixture() -> Fixture {
    let text = std::fs::read_to_string(FIXTURE).unwrap_or_else(|e| panic!("{FIXTURE}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{FIXTURE}: {e}"))
}

/// Asserts `got[i]` ≈ `want[i]` for every i; `label(i)` names the quantity in the message.
fn assert_close(case: usize, label: impl Fn(usize) -> String, got: &[f64], want: &[f64]) {
    assert_eq!(got.len(), want.len());
    for (i, (&g, &w)) in got.iter().zip(want).enumerate() {
        let allowed = TOLERANCE * w.abs().max(1.0);
        assert!(
            (g - w).abs() <= allowed,
            "case {case}: {}: Rust {g:e}, derivation {w:e} (difference {:e}, allowed {allowed:e})",
            label(i),
            g - w
        );
    }
}

#[test]
fn fixture_covers_the_parameter_space() {
    let f = fixture();
    assert_eq!(f.generator, "tools/derive_coefficients.py");
    assert_eq!(f.cases.len(), 8);
    let inputs: Vec<&Inputs> = f.cases.iter().map(|e| &e.inputs).collect();
    assert!(inputs.iter().any(|i| i.modes == "cantilever") && inputs.iter().any(|i| i.modes == "section"));
    assert!(inputs.iter().any(|i| i.sweep_deg < 0.0) && inputs.iter().any(|i| i.sweep_deg > 0.0));
    for i in &inputs {
        assert!(i.a != -0.5 && i.zeta_xi > 0.0 && i.zeta_alpha > 0.0);
        assert!(i.r_alpha * i.r_alpha > i.x_alpha * i.x_alpha);
        assert!(i.case().validate().is_ok());
    }
}

#[test]
fn modal_constants_match_the_derivation() {
    for (n, entry) in fixture().cases.iter().enumerate() {
        let modal = ModalConstants::new(&entry.inputs.case()).to_array();
        assert_close(n, |i| format!("c{}", i + 1), &modal, &entry.modal);
    }
}

#[test]
fn coefficients_match_the_derivation() {
    for (n, entry) in fixture().cases.iter().enumerate() {
        let case = entry.inputs.case();
        let modal = ModalConstants::new(&case);
        let co = Coefficients::new(&case, &modal, entry.inputs.lift_slope, entry.inputs.speed_normal);
        let forcing = |letter: char| move |i: usize| format!("{letter}12{}", ["xi", "theta"][i]);
        assert_close(n, |i| format!("A{}", i + 1), &co.a, &entry.a);
        assert_close(n, forcing('A'), &co.a12, &entry.a12);
        assert_close(n, |i| format!("B{}", i + 1), &co.b, &entry.b);
        assert_close(n, forcing('B'), &co.b12, &entry.b12);
    }
}

#[test]
fn piecewise_laws_match_the_derivation() {
    use sweptwing_core::restoring::{Law, Piecewise};
    let f = fixture();
    assert_eq!(f.piecewise.len(), 8);
    assert!(f.piecewise.iter().any(|e| e.law.inner == 0.0) && f.piecewise.iter().any(|e| e.law.inner > 1.0));
    for (n, e) in f.piecewise.iter().enumerate() {
        let l = &e.law;
        let p = Piecewise { beta: l.beta, start: l.start, width: l.width, inner: l.inner, preload: l.preload };
        for r in 0..3u8 {
            let (a, b) = p.affine(r);
            assert_close(n, |i| format!("region {r} {}", ["p", "q"][i]), &[a, b], &e.affine[r as usize]);
        }
        // The describing function is for a centred gap without preload.
        let centred = Law::Piecewise(Piecewise { start: -0.5 * l.width, preload: 0.0, ..p });
        let got = centred.describing_stiffness(e.amplitude).unwrap();
        assert_close(n, |_| "describing function".into(), &[got], &[e.describing]);
    }
}

/// The several-mode matrices, which the core builds by linearity from the single-mode
/// coefficient function, against the multi-mode derivation (its own projection of the loads).
#[test]
fn several_mode_matrices_match_the_derivation() {
    use sweptwing_core::galerkin::{ModePairIntegrals, Projected};
    let f = fixture();
    assert!(f.multimode.len() >= 4);
    assert!(f.multimode.iter().any(|e| e.inputs.bending_modes == 4 && e.inputs.torsion_modes == 4));
    for (n, e) in f.multimode.iter().enumerate() {
        let mut case = e.inputs.single.case();
        case.wing.bending_modes = e.inputs.bending_modes;
        case.wing.torsion_modes = e.inputs.torsion_modes;
        case.validate().unwrap();
        let (nb, nt) = (usize::from(e.inputs.bending_modes), usize::from(e.inputs.torsion_modes));
        let roots = sweptwing_core::modes::bending_roots(case.wing.bending_root, nb);
        assert_close(n, |i| format!("bending root {}", i + 1), &roots[..nb], &e.bending_roots);
        let g = ModePairIntegrals::of(&case);
        let pairs: [(&str, usize, usize, Entry2); 14] = [
            ("hh0", nb, nb, Box::new(|i, k| g.hh[0][i][k])),
            ("hh1", nb, nb, Box::new(|i, k| g.hh[1][i][k])),
            ("hh2", nb, nb, Box::new(|i, k| g.hh[2][i][k])),
            ("ha0", nb, nt, Box::new(|i, k| g.ha[0][i][k])),
            ("ha1", nb, nt, Box::new(|i, k| g.ha[1][i][k])),
            ("ha2", nb, nt, Box::new(|i, k| g.ha[2][i][k])),
            ("ah0", nt, nb, Box::new(|i, k| g.ah[0][i][k])),
            ("ah1", nt, nb, Box::new(|i, k| g.ah[1][i][k])),
            ("ah2", nt, nb, Box::new(|i, k| g.ah[2][i][k])),
            ("aa0", nt, nt, Box::new(|i, k| g.aa[0][i][k])),
            ("aa1", nt, nt, Box::new(|i, k| g.aa[1][i][k])),
            ("aa2", nt, nt, Box::new(|i, k| g.aa[2][i][k])),
            ("khh", nb, nb, Box::new(|i, k| g.khh[i][k])),
            ("kaa", nt, nt, Box::new(|i, k| g.kaa[i][k])),
        ];
        for (name, rows, cols, get) in &pairs {
            let want = &e.integrals[*name];
            assert_eq!((want.len(), want[0].len()), (*rows, *cols), "case {n}: {name}");
            for i in 0..*rows {
                let got: Vec<f64> = (0..*cols).map(|k| get(i, k)).collect();
                assert_close_scaled(n, |k| format!("{name}[{i}][{k}]"), &got, &want[i], scale(want));
            }
        }
        let p = Projected::new(&case, &g, e.inputs.single.lift_slope, e.inputs.single.speed_normal);
        let d = nb + nt;
        let matrices: [(&str, &Vec<Vec<f64>>, Entry2); 5] = [
            ("mass", &e.mass, Box::new(|r, c| p.mass[r][c])),
            ("damping", &e.damping, Box::new(|r, c| p.damping[r][c])),
            ("stiffness", &e.stiffness, Box::new(|r, c| p.stiffness[r][c])),
            ("structural", &e.structural, Box::new(|r, c| p.structural[r][c])),
            ("forcing", &e.forcing, Box::new(|r, c| p.forcing[r][c])),
        ];
        for (name, want, get) in &matrices {
            assert_eq!(want.len(), d, "case {n}: {name}");
            for r in 0..d {
                let got: Vec<f64> = (0..d).map(|c| get(r, c)).collect();
                assert_close_scaled(n, |c| format!("{name}[{r}][{c}]"), &got, &want[r], scale(want));
            }
        }
        for r in 0..d {
            let got: Vec<f64> = (0..2 * d).map(|c| p.lag[c % 2][r][c / 2]).collect();
            assert_close_scaled(n, |c| format!("lag[{r}][{c}]"), &got, &e.lag[r], scale(&e.lag));
        }
    }
}

/// Reads entry [i][k] of a matrix of the core.
type Entry2<'a> = Box<dyn Fn(usize, usize) -> f64 + 'a>;

/// The largest magnitude in a matrix: entries that cancel to near zero (the orthogonality of
/// the exact higher modes) are compared against it.
fn scale(m: &[Vec<f64>]) -> f64 {
    m.iter().flatten().fold(1.0f64, |a, &v| a.max(v.abs()))
}

fn assert_close_scaled(case: usize, label: impl Fn(usize) -> String, got: &[f64], want: &[f64], scale: f64) {
    assert_eq!(got.len(), want.len());
    for (i, (&g, &w)) in got.iter().zip(want).enumerate() {
        let allowed = TOLERANCE * scale;
        assert!(
            (g - w).abs() <= allowed,
            "case {case}: {}: Rust {g:e}, derivation {w:e} (difference {:e}, allowed {allowed:e})",
            label(i),
            g - w
        );
    }
}
