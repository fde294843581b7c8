//! Several bending and torsion modes (MODEL.md §4b): the mode-pair integrals, the projected
//! matrices and the layout of the state.
//!
//! With h = b Σᵢ φ_h,i(η) ξᵢ and α = Σⱼ φ_α,j(η) θⱼ, Galerkin test functions φ_h,i for the
//! plunge equations and φ_α,j for the pitch equations, and one pair of Wagner lag states per
//! generalised coordinate, the projected equations in q = [ξ₁..ξ_N, θ₁..θ_M] are
//!
//! ```text
//! M q″ + C q′ + K q + L₁ w₁ + L₂ w₂ + K_s q = F q(0) φ′(τ),   w_e′ = q − ε_e w_e,
//! ```
//!
//! and every entry is the single-mode coefficient ([`Coefficients`]) with its modal constant
//! replaced by the integral of the mode pair (the single-mode coefficients are homogeneous
//! linear in c1..c13; `tools/derive_coefficients.py` step 7 proves this and the fixture holds
//! the assembled matrices to the multi-mode derivation):
//!
//! | equation (test) | unknowns | c3 / c4 | c6 / c11 | c8 / c13 | c5 | c7 / c10 | c9 / c12 |
//! |---|---|---|---|---|---|---|---|
//! | plunge i | ξ_k | ∫φ_h,i φ_h,k | ∫φ_h,i φ_h,k′ | ∫φ_h,i φ_h,k″ | | | |
//! | plunge i | θ_l | | | | ∫φ_h,i φ_α,l | ∫φ_h,i φ_α,l′ | ∫φ_h,i φ_α,l″ |
//! | pitch j | ξ_k | | | | ∫φ_α,j φ_h,k | ∫φ_α,j φ_h,k′ | ∫φ_α,j φ_h,k″ |
//! | pitch j | θ_l | ∫φ_α,j φ_α,l | ∫φ_α,j φ_α,l′ | ∫φ_α,j φ_α,l″ | | | |
//!
//! The structural stiffness is the Rayleigh form of the first modes' frequencies:
//! K_s(ξᵢ, ξ_k) = (ω̄/U_n*)² (c3/c1)₁ ∫φ_h,i″φ_h,k″ and K_s(θⱼ, θ_l) = (1/U_n*²)(c4/c2)₁ ∫φ_α,j′φ_α,l′,
//! which for one mode are A11 and B11. The spring laws act on ξ₁ and θ₁ (the paper's modal
//! springs): their linear stiffness β scales the diagonal entries K_s(ξ₁, ξ₁) and K_s(θ₁, θ₁);
//! the higher modes are linear.

use crate::case::{Case, ModeShapes};
use crate::model::Coefficients;
use crate::modes::{MAX_MODES, ModalConstants, bending_mode, bending_roots, gauss_legendre, torsion_mode};

/// Most generalised coordinates: [`MAX_MODES`] of each family.
pub const MAX_DOF: usize = 2 * MAX_MODES;

/// Most state components: four per coordinate (deflection, rate, two lag states).
pub const MAX_STATE: usize = 4 * MAX_DOF;

/// A square matrix of the projected equations, D × D used (D = N + M).
pub type DofMatrix = [[f64; MAX_DOF]; MAX_DOF];

type Pair = [[f64; MAX_MODES]; MAX_MODES];

/// Numbers of bending (N) and torsion (M) modes, each 1..=[`MAX_MODES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModeCounts {
    /// N.
    pub bending: usize,
    /// M.
    pub torsion: usize,
}

impl ModeCounts {
    /// The counts of a case.
    pub fn of(case: &Case) -> Self {
        Self { bending: usize::from(case.wing.bending_modes), torsion: usize::from(case.wing.torsion_modes) }
    }

    /// Whether this is the paper's single-mode model (one bending, one torsion mode).
    pub fn single(&self) -> bool {
        self.bending == 1 && self.torsion == 1
    }

    /// D = N + M generalised coordinates.
    pub fn dof(&self) -> usize {
        self.bending + self.torsion
    }

    /// The state dimension 4(N + M).
    pub fn state_dim(&self) -> usize {
        4 * self.dof()
    }

    /// The state slots `[deflection, rate, lag with ε₁, lag with ε₂]` of coordinate `q` (in the
    /// order [ξ₁..ξ_N, θ₁..θ_M]). The first eight components are the single-mode state
    /// [ξ₁, ξ₁′, θ₁, θ₁′, w(θ₁,ε₁), w(θ₁,ε₂), w(ξ₁,ε₁), w(ξ₁,ε₂)] (paper Eq. 27); then four per
    /// extra bending mode, then four per extra torsion mode.
    pub fn slots(&self, q: usize) -> [usize; 4] {
        let n = self.bending;
        if q == 0 {
            [0, 1, 6, 7]
        } else if q == n {
            [2, 3, 4, 5]
        } else {
            let base = if q < n { 8 + 4 * (q - 1) } else { 8 + 4 * (n - 1) + 4 * (q - n - 1) };
            [base, base + 1, base + 2, base + 3]
        }
    }
}

/// The mode-pair integrals over η ∈ [0, 1] (derivatives in η): `hh[n][i][k]` = ∫φ_h,i dⁿφ_h,k,
/// `ha[n][i][l]` = ∫φ_h,i dⁿφ_α,l, `ah[n][j][k]` = ∫φ_α,j dⁿφ_h,k, `aa[n][j][l]` = ∫φ_α,j dⁿφ_α,l,
/// the stiffness integrals `khh` = ∫φ_h,i″φ_h,k″ and `kaa` = ∫φ_α,j′φ_α,l′, and the tip values
/// φ(1) of every mode.
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(missing_docs)]
pub struct ModePairIntegrals {
    pub counts: ModeCounts,
    pub hh: [Pair; 3],
    pub ha: [Pair; 3],
    pub ah: [Pair; 3],
    pub aa: [Pair; 3],
    pub khh: Pair,
    pub kaa: Pair,
    /// φ_h,i(1).
    pub tip_bending: [f64; MAX_MODES],
    /// φ_α,j(1).
    pub tip_torsion: [f64; MAX_MODES],
}

impl ModePairIntegrals {
    /// The integrals of a case's modes (typical section: one mode of each, φ = 1).
    pub fn of(case: &Case) -> Self {
        let counts = ModeCounts::of(case);
        match case.wing.modes {
            ModeShapes::Cantilever => Self::cantilever(case.wing.bending_root, counts),
            ModeShapes::Section => Self::section(),
        }
    }

    /// φ_h = φ_α = 1: every integral with a derivative is zero.
    pub fn section() -> Self {
        let mut out = Self::zero(ModeCounts { bending: 1, torsion: 1 });
        for fam in [&mut out.hh, &mut out.ha, &mut out.ah, &mut out.aa] {
            fam[0][0][0] = 1.0;
        }
        out.tip_bending[0] = 1.0;
        out.tip_torsion[0] = 1.0;
        out
    }

    fn zero(counts: ModeCounts) -> Self {
        let z = [[0.0; MAX_MODES]; MAX_MODES];
        Self {
            counts,
            hh: [z; 3],
            ha: [z; 3],
            ah: [z; 3],
            aa: [z; 3],
            khh: z,
            kaa: z,
            tip_bending: [0.0; MAX_MODES],
            tip_torsion: [0.0; MAX_MODES],
        }
    }

    /// Cantilever modes: bending roots from [`bending_roots`] (mode 1 the case's β₁), torsion
    /// sin((2j − 1)πη/2), by the Gauss-Legendre quadrature of the single-mode constants
    /// ([`crate::modes::QUADRATURE_POINTS`]; it integrates the fourth modes' products, β₄ ≈ 11,
    /// to 1e-14, which the tests check against 64 points).
    pub fn cantilever(beta1: f64, counts: ModeCounts) -> Self {
        Self::cantilever_with::<{ crate::modes::QUADRATURE_POINTS }>(beta1, counts)
    }

    /// [`ModePairIntegrals::cantilever`] with `P` quadrature points.
    pub fn cantilever_with<const P: usize>(beta1: f64, counts: ModeCounts) -> Self {
        let (n, m) = (counts.bending.min(MAX_MODES), counts.torsion.min(MAX_MODES));
        let roots = bending_roots(beta1, n);
        let mut out = Self::zero(counts);
        let (nodes, weights) = gauss_legendre::<P>();
        for (&x, &w) in nodes.iter().zip(weights.iter()) {
            let eta = 0.5 * (x + 1.0);
            let w = 0.5 * w;
            let mut h = [crate::modes::ModeValue { value: 0.0, slope: 0.0, curvature: 0.0 }; MAX_MODES];
            let mut t = h;
            for k in 0..n {
                h[k] = bending_mode(k + 1, roots[k], eta);
            }
            for l in 0..m {
                t[l] = torsion_mode(l + 1, eta);
            }
            let d = |v: &crate::modes::ModeValue| [v.value, v.slope, v.curvature];
            for i in 0..n {
                for k in 0..n {
                    let dk = d(&h[k]);
                    for o in 0..3 {
                        out.hh[o][i][k] += w * (dk[o] * h[i].value);
                    }
                    out.khh[i][k] += w * (h[i].curvature * h[k].curvature);
                }
                for l in 0..m {
                    let dl = d(&t[l]);
                    for o in 0..3 {
                        out.ha[o][i][l] += w * (dl[o] * h[i].value);
                    }
                }
            }
            for j in 0..m {
                for k in 0..n {
                    let dk = d(&h[k]);
                    for o in 0..3 {
                        out.ah[o][j][k] += w * (dk[o] * t[j].value);
                    }
                }
                for l in 0..m {
                    let dl = d(&t[l]);
                    for o in 0..3 {
                        out.aa[o][j][l] += w * (dl[o] * t[j].value);
                    }
                    out.kaa[j][l] += w * (t[j].slope * t[l].slope);
                }
            }
        }
        for k in 0..n {
            out.tip_bending[k] = bending_mode(k + 1, roots[k], 1.0).value;
        }
        for l in 0..m {
            out.tip_torsion[l] = torsion_mode(l + 1, 1.0).value;
        }
        out
    }

    /// The bending stiffness per unit (ω̄/U_n*)²: (c3/c1)₁ ∫φ_h,i″φ_h,k″ (for section modes,
    /// whose c1 is zero, the single entry c3).
    pub fn bending_stiffness(&self, i: usize, k: usize) -> f64 {
        if self.khh[0][0] > 0.0 { self.hh[0][0][0] / self.khh[0][0] * self.khh[i][k] } else { self.hh[0][i][k] }
    }

    /// The torsion stiffness per unit 1/U_n*²: (c4/c2)₁ ∫φ_α,j′φ_α,l′ (section modes: c4).
    pub fn torsion_stiffness(&self, j: usize, l: usize) -> f64 {
        if self.kaa[0][0] > 0.0 { self.aa[0][0][0] / self.kaa[0][0] * self.kaa[j][l] } else { self.aa[0][j][l] }
    }

    /// The integral standing for modal constant `c` (0-based: 0 is c1) between test mode `i`
    /// of equation family `plunge_eq` and trial mode `k` of unknown family `plunge_unknown`, per
    /// the table of the module docs; `None` where the constant does not occur there.
    pub fn standing_for(&self, c: usize, plunge_eq: bool, plunge_unknown: bool, i: usize, k: usize) -> Option<f64> {
        let (fam, order) = match (plunge_eq, plunge_unknown, c + 1) {
            (true, true, 3) => (&self.hh, 0),
            (true, true, 6) => (&self.hh, 1),
            (true, true, 8) => (&self.hh, 2),
            (true, false, 5) => (&self.ha, 0),
            (true, false, 7) => (&self.ha, 1),
            (true, false, 9) => (&self.ha, 2),
            (false, true, 5) => (&self.ah, 0),
            (false, true, 10) => (&self.ah, 1),
            (false, true, 12) => (&self.ah, 2),
            (false, false, 4) => (&self.aa, 0),
            (false, false, 11) => (&self.aa, 1),
            (false, false, 13) => (&self.aa, 2),
            _ => return None,
        };
        Some(fam[order][i][k])
    }
}

/// Where a single-mode coefficient goes in the projected matrices.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Slot {
    Mass,
    Damping,
    Stiffness,
    Lag(usize),
    Forcing,
}

/// The single-mode coefficient of equation family `plunge_eq` (A or B) multiplying the
/// `slot` term of an unknown of family `plunge_unknown`: A1..A10, A12 and B1..B10, B12 in the
/// order of [`Coefficients`] (MODEL.md §4).
fn coefficient(co: &Coefficients, plunge_eq: bool, plunge_unknown: bool, slot: Slot) -> f64 {
    let row = if plunge_eq { &co.a } else { &co.b };
    let forcing = if plunge_eq { &co.a12 } else { &co.b12 };
    let u = usize::from(!plunge_unknown);
    match slot {
        Slot::Mass => row[u],
        Slot::Damping => row[2 + u],
        Slot::Stiffness => row[4 + u],
        // Lag states of θ are w1, w2 (A7, A8), of ξ w3, w4 (A9, A10).
        Slot::Lag(e) => row[if plunge_unknown { 8 + e } else { 6 + e }],
        Slot::Forcing => forcing[u],
    }
}

/// The projected matrices of the equations in q = [ξ₁..ξ_N, θ₁..θ_M] at one normal speed,
/// rows [plunge₁..plunge_N, pitch₁..pitch_M] each in its single-mode scaling (module docs).
/// Only the leading D × D block of each array is used.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projected {
    /// The mode counts.
    pub counts: ModeCounts,
    /// M, coefficients of q″.
    pub mass: DofMatrix,
    /// C, of q′.
    pub damping: DofMatrix,
    /// K, of q (the loads; the structure is `structural`).
    pub stiffness: DofMatrix,
    /// K_s with unit springs (β = 1): of q, from the strain energy.
    pub structural: DofMatrix,
    /// L₁, L₂: of the lag states w_e of q with ε_e.
    pub lag: [DofMatrix; 2],
    /// F: of q(0) in the initial-value forcing F q(0) φ′(τ) on the right-hand side.
    pub forcing: DofMatrix,
}

impl Projected {
    /// The matrices at normal speed `speed_normal` with lift slope `lift_slope`, built by
    /// linearity from the single-mode coefficient function: its value with c = e_c (the c-th
    /// unit constant) is the weight of c, and each entry is Σ_c weight × integral.
    pub fn new(case: &Case, integrals: &ModePairIntegrals, lift_slope: f64, speed_normal: f64) -> Self {
        let mut weights = [None; 13];
        for (c, w) in weights.iter_mut().enumerate() {
            let mut unit = [0.0; 13];
            unit[c] = 1.0;
            *w = Some(Coefficients::new(case, &ModalConstants::from_array(unit), lift_slope, speed_normal));
        }
        let weights = weights.map(|w| w.expect("every weight is computed"));
        let counts = integrals.counts;
        let n = counts.bending;
        let z = [[0.0; MAX_DOF]; MAX_DOF];
        let mut out = Self { counts, mass: z, damping: z, stiffness: z, structural: z, lag: [z; 2], forcing: z };
        // (family, index within it) of coordinate q.
        let family = |q: usize| if q < n { (true, q) } else { (false, q - n) };
        for r in 0..counts.dof() {
            let (plunge_eq, i) = family(r);
            for q in 0..counts.dof() {
                let (plunge_unknown, k) = family(q);
                let entry = |slot: Slot| -> f64 {
                    let mut sum = 0.0;
                    for (c, w) in weights.iter().enumerate() {
                        if let Some(v) = integrals.standing_for(c, plunge_eq, plunge_unknown, i, k) {
                            sum += coefficient(w, plunge_eq, plunge_unknown, slot) * v;
                        }
                    }
                    sum
                };
                out.mass[r][q] = entry(Slot::Mass);
                out.damping[r][q] = entry(Slot::Damping);
                out.stiffness[r][q] = entry(Slot::Stiffness);
                out.lag[0][r][q] = entry(Slot::Lag(0));
                out.lag[1][r][q] = entry(Slot::Lag(1));
                out.forcing[r][q] = entry(Slot::Forcing);
                out.structural[r][q] = match (plunge_eq, plunge_unknown) {
                    // A11 is c3 (ω̄/U_n*)², B11 is c4/U_n*²: their weights are the factors.
                    (true, true) => weights[2].a[10] * integrals.bending_stiffness(i, k),
                    (false, false) => weights[3].b[10] * integrals.torsion_stiffness(i, k),
                    _ => 0.0,
                };
            }
        }
        out
    }

    /// The structural stiffness with the case's linear springs: β_ξ scales K_s(ξ₁, ξ₁) and β_α
    /// scales K_s(θ₁, θ₁) (the modal springs of the first coordinates).
    pub fn structural_with_springs(&self, case: &Case) -> DofMatrix {
        let mut k = self.structural;
        k[0][0] *= case.springs.beta_xi;
        let n = self.counts.bending;
        k[n][n] *= case.springs.beta_alpha;
        k
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::BENDING_ROOT_PAPER;
    use crate::model::Aeroelastic;

    fn counts(bending: usize, torsion: usize) -> ModeCounts {
        ModeCounts { bending, torsion }
    }

    /// One mode of each: the integrals are the modal constants c1..c13 and the matrices the
    /// single-mode coefficients.
    #[test]
    fn one_mode_each_is_the_single_mode_model() {
        let mut case = Case::eken_kaya_2015();
        case.wing.sweep_deg = 40.0;
        let c = ModalConstants::cantilever(BENDING_ROOT_PAPER).to_array();
        let g = ModePairIntegrals::cantilever(BENDING_ROOT_PAPER, counts(1, 1));
        let pairs = [
            (g.khh[0][0], c[0]),
            (g.kaa[0][0], c[1]),
            (g.hh[0][0][0], c[2]),
            (g.aa[0][0][0], c[3]),
            (g.ha[0][0][0], c[4]),
            (g.ah[0][0][0], c[4]),
            (g.hh[1][0][0], c[5]),
            (g.ha[1][0][0], c[6]),
            (g.hh[2][0][0], c[7]),
            (g.ha[2][0][0], c[8]),
            (g.ah[1][0][0], c[9]),
            (g.aa[1][0][0], c[10]),
            (g.ah[2][0][0], c[11]),
            (g.aa[2][0][0], c[12]),
        ];
        for (n, (got, want)) in pairs.iter().enumerate() {
            assert_eq!(got, want, "pair {n}");
        }
        let sys = Aeroelastic::new(&case).unwrap();
        let un = 2.7;
        let co = Coefficients::new(&case, sys.modal(), sys.lift_slope(), un);
        let p = Projected::new(&case, &g, sys.lift_slope(), un);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * (1.0 + b.abs());
        let (a, b) = (&co.a, &co.b);
        let want = [
            (p.mass[0][0], a[0]),
            (p.mass[0][1], a[1]),
            (p.mass[1][0], b[0]),
            (p.mass[1][1], b[1]),
            (p.damping[0][0], a[2]),
            (p.damping[0][1], a[3]),
            (p.damping[1][0], b[2]),
            (p.damping[1][1], b[3]),
            (p.stiffness[0][0], a[4]),
            (p.stiffness[0][1], a[5]),
            (p.stiffness[1][0], b[4]),
            (p.stiffness[1][1], b[5]),
            (p.lag[0][0][1], a[6]),
            (p.lag[1][0][1], a[7]),
            (p.lag[0][0][0], a[8]),
            (p.lag[1][0][0], a[9]),
            (p.lag[0][1][1], b[6]),
            (p.lag[1][1][1], b[7]),
            (p.lag[0][1][0], b[8]),
            (p.lag[1][1][0], b[9]),
            (p.structural[0][0], a[10]),
            (p.structural[1][1], b[10]),
            (p.forcing[0][0], co.a12[0]),
            (p.forcing[0][1], co.a12[1]),
            (p.forcing[1][0], co.b12[0]),
            (p.forcing[1][1], co.b12[1]),
        ];
        for (n, (got, want)) in want.iter().enumerate() {
            assert!(close(*got, *want), "entry {n}: {got} vs {want}");
        }
    }

    /// Every modal constant's weight is zero wherever the table of the module docs has no
    /// integral for it: the linearity map loses nothing.
    #[test]
    fn constants_occur_only_where_the_table_puts_them() {
        let mut case = Case::eken_kaya_2015();
        case.wing.sweep_deg = 35.0;
        case.section.zeta_xi = 0.02;
        case.section.zeta_alpha = 0.03;
        let g = ModePairIntegrals::cantilever(BENDING_ROOT_PAPER, counts(1, 1));
        for c in 0..13 {
            let mut unit = [0.0; 13];
            unit[c] = 1.0;
            let w = Coefficients::new(&case, &ModalConstants::from_array(unit), 5.1, 1.9);
            for (pe, pu) in [(true, true), (true, false), (false, true), (false, false)] {
                if g.standing_for(c, pe, pu, 0, 0).is_some() {
                    continue;
                }
                for slot in [Slot::Mass, Slot::Damping, Slot::Stiffness, Slot::Lag(0), Slot::Lag(1), Slot::Forcing] {
                    assert_eq!(coefficient(&w, pe, pu, slot), 0.0, "c{} in {pe}/{pu} {slot:?}", c + 1);
                }
            }
            // The stiffness coefficients A11, B11 carry c3 and c4 only.
            assert_eq!(w.a[10] != 0.0, c == 2, "A11 and c{}", c + 1);
            assert_eq!(w.b[10] != 0.0, c == 3, "B11 and c{}", c + 1);
        }
    }

    /// Exact cantilever modes are orthogonal in mass and stiffness, with ∫φ″² = β⁴∫φ², and the
    /// torsion modes in ∫φ² and ∫φ′². The shape s(cos − cosh) + sinh − sin is −s times the
    /// unit-norm mode (Bishop & Johnson), so ∫φ² = s² and |φ(1)| = 2s. The quadrature has
    /// converged: 64 points change nothing beyond rounding.
    #[test]
    fn exact_modes_are_orthogonal_and_the_quadrature_converged() {
        let g = ModePairIntegrals::cantilever(crate::case::BENDING_ROOT_EXACT, counts(4, 4));
        let roots = bending_roots(crate::case::BENDING_ROOT_EXACT, 4);
        for i in 0..4 {
            for k in 0..4 {
                let (m, s) = (g.hh[0][i][k], g.khh[i][k]);
                if i == k {
                    assert!((s - roots[i].powi(4) * m).abs() < 1e-11 * s, "mode {i}: {s} vs β⁴ {m}");
                    let sr = crate::modes::bending_ratio(roots[i]);
                    assert!((m - sr * sr).abs() < 1e-12 * m, "∫φ² of mode {i} = {m}, s² = {}", sr * sr);
                    assert!((g.aa[0][i][k] - 0.5).abs() < 1e-14);
                } else {
                    assert!(m.abs() < 1e-12 && s.abs() < 1e-9 * g.khh[3][3], "modes {i}, {k}: {m}, {s}");
                    assert!(g.aa[0][i][k].abs() < 1e-14 && g.kaa[i][k].abs() < 1e-12);
                }
            }
            let sr = crate::modes::bending_ratio(roots[i]);
            assert!((g.tip_bending[i].abs() - 2.0 * sr).abs() < 1e-11, "tip of mode {i}: {}", g.tip_bending[i]);
        }
        let fine = ModePairIntegrals::cantilever_with::<64>(crate::case::BENDING_ROOT_EXACT, counts(4, 4));
        for o in 0..3 {
            for i in 0..4 {
                for k in 0..4 {
                    let (a, b) = (g.hh[o][i][k], fine.hh[o][i][k]);
                    assert!((a - b).abs() < 2e-14 * (1.0 + b.abs()), "hh{o}[{i}][{k}]: {a} vs {b}");
                }
            }
        }
    }

    #[test]
    fn slots_cover_the_state_once() {
        for n in 1..=4 {
            for m in 1..=4 {
                let c = counts(n, m);
                let mut seen = [false; MAX_STATE];
                for q in 0..c.dof() {
                    for s in c.slots(q) {
                        assert!(s < c.state_dim() && !seen[s], "{n}+{m}: slot {s}");
                        seen[s] = true;
                    }
                }
                assert!(seen[..c.state_dim()].iter().all(|&s| s));
            }
        }
    }
}
