//! Spanwise mode shapes and the modal constants c1..c13 (MODEL.md §2, paper Eqs. 12-13).
//!
//! Single-mode Galerkin: h = b φ_h(η) ξ(τ), α = φ_α(η) θ(τ), η = y/l ∈ [0, 1], with
//!
//! - φ_h(η) = s [cos β₁η − cosh β₁η] + sinh β₁η − sin β₁η, s = (sinh β₁ + sin β₁)/(cosh β₁ + cos β₁),
//! - φ_α(η) = sin(πη/2),
//!
//! and the constants (derivatives in η, no b/l factors: those are carried by κ):
//! c1 = ∫φ_h″², c2 = ∫φ_α′², c3 = ∫φ_h², c4 = ∫φ_α², c5 = ∫φ_h φ_α, c6 = ∫φ_h′φ_h,
//! c7 = ∫φ_α′φ_h, c8 = ∫φ_h″φ_h, c9 = ∫φ_α″φ_h, c10 = ∫φ_h′φ_α, c11 = ∫φ_α′φ_α,
//! c12 = ∫φ_h″φ_α, c13 = ∫φ_α″φ_α.

use crate::case::{Case, ModeShapes};
use crate::math::{cos, cosh, sin, sinh};
use core::f64::consts::FRAC_PI_2;

/// Number of Gauss-Legendre points: the integrands are entire functions of η, and 24 points
/// integrate them to rounding.
pub const QUADRATURE_POINTS: usize = 24;

/// Value and first two η-derivatives of a mode shape at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeValue {
    /// φ(η).
    pub value: f64,
    /// dφ/dη.
    pub slope: f64,
    /// d²φ/dη².
    pub curvature: f64,
}

/// First cantilever bending mode with root `beta` (Eq. 12), and its derivatives.
pub fn bending(beta: f64, eta: f64) -> ModeValue {
    let s = bending_ratio(beta);
    let x = beta * eta;
    let (sx, cx, shx, chx) = (sin(x), cos(x), sinh(x), cosh(x));
    ModeValue {
        value: s * (cx - chx) + shx - sx,
        slope: beta * (s * (-sx - shx) + chx - cx),
        curvature: beta * beta * (s * (-cx - chx) + shx + sx),
    }
}

/// s = (sinh β + sin β)/(cosh β + cos β) of the bending mode.
pub fn bending_ratio(beta: f64) -> f64 {
    (sinh(beta) + sin(beta)) / (cosh(beta) + cos(beta))
}

/// First torsion mode sin(πη/2) (Eq. 13), and its derivatives.
pub fn torsion(eta: f64) -> ModeValue {
    let x = FRAC_PI_2 * eta;
    let (s, c) = (sin(x), cos(x));
    ModeValue { value: s, slope: FRAC_PI_2 * c, curvature: -FRAC_PI_2 * FRAC_PI_2 * s }
}

/// Most cantilever modes per family (bending and torsion) a case may use: four of each is
/// where the strip model's other approximations dominate the truncation (MODEL.md §4b).
pub const MAX_MODES: usize = 4;

/// Root βₙ of the n-th (1-based) clamped-free bending mode, the n-th positive root of
/// 1 + cos β cosh β = 0 (Bishop & Johnson 1960), by Newton's method from (2n − 1)π/2, near
/// which it lies for n ≥ 2 to 1e-3. No table: the roots are computed.
pub fn cantilever_root(n: usize) -> f64 {
    let guess = if n <= 1 { crate::case::BENDING_ROOT_EXACT } else { (2 * n - 1) as f64 * FRAC_PI_2 };
    let mut b = guess;
    for _ in 0..50 {
        // f = 1 + cos β cosh β, f′ = cos β sinh β − sin β cosh β; divided by cosh β for scale.
        let (c, sn, t) = (cos(b), sin(b), crate::math::tanh(b));
        let f = 1.0 / cosh(b) + c;
        let df = c * t - sn - t / cosh(b);
        let step = f / df;
        b -= step;
        if crate::math::abs(step) < 1e-15 * b {
            break;
        }
    }
    b
}

/// The roots of a case's bending modes 1..=n: mode 1 with the case's `beta1` (the paper's
/// 0.5969π, or exact), the others exact ([`cantilever_root`]).
pub fn bending_roots(beta1: f64, n: usize) -> [f64; MAX_MODES] {
    let mut r = [0.0; MAX_MODES];
    for (k, root) in r.iter_mut().enumerate().take(n.min(MAX_MODES)) {
        *root = if k == 0 { beta1 } else { cantilever_root(k + 1) };
    }
    r
}

/// A bending mode of root `beta` written without the cancellation of s cosh βη − sinh βη at
/// large βη: sinh x − s cosh x = ((1 − s)eˣ − (1 + s)e⁻ˣ)/2 with
/// 1 − s = (e^(−β) + cos β − sin β)/(cosh β + cos β). The same function as [`bending`], to
/// rounding; used for the higher modes (β up to 11, where the direct form loses five digits).
pub fn bending_stable(beta: f64, eta: f64) -> ModeValue {
    let (cb, sb) = (cos(beta), sin(beta));
    let den = cosh(beta) + cb;
    let one_minus_s = (crate::math::exp(-beta) + cb - sb) / den;
    let s = 1.0 - one_minus_s;
    let x = beta * eta;
    let (sx, cx) = (sin(x), cos(x));
    let (ep, em) = (crate::math::exp(x), crate::math::exp(-x));
    // g = sinh x − s cosh x and its derivatives in x: g′ = cosh x − s sinh x, g″ = g.
    let g = 0.5 * (one_minus_s * ep - (1.0 + s) * em);
    let dg = 0.5 * (one_minus_s * ep + (1.0 + s) * em);
    ModeValue { value: s * cx - sx + g, slope: beta * (-s * sx - cx + dg), curvature: beta * beta * (-s * cx + sx + g) }
}

/// Torsion mode j (1-based) of a clamped-free shaft, sin((2j − 1)πη/2), and its derivatives;
/// j = 1 is [`torsion`].
pub fn torsion_mode(j: usize, eta: f64) -> ModeValue {
    if j <= 1 {
        return torsion(eta);
    }
    let k = (2 * j - 1) as f64 * FRAC_PI_2;
    let (s, c) = (sin(k * eta), cos(k * eta));
    ModeValue { value: s, slope: k * c, curvature: -k * k * s }
}

/// Bending mode n (1-based) with the roots of [`bending_roots`]: mode 1 is [`bending`] itself
/// (so that one mode is the paper's model bit for bit), the others [`bending_stable`].
pub fn bending_mode(n: usize, root: f64, eta: f64) -> ModeValue {
    if n <= 1 { bending(root, eta) } else { bending_stable(root, eta) }
}

/// The modal constants c1..c13.
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(missing_docs)]
pub struct ModalConstants {
    pub c1: f64,
    pub c2: f64,
    pub c3: f64,
    pub c4: f64,
    pub c5: f64,
    pub c6: f64,
    pub c7: f64,
    pub c8: f64,
    pub c9: f64,
    pub c10: f64,
    pub c11: f64,
    pub c12: f64,
    pub c13: f64,
}

impl ModalConstants {
    /// The constants of a case's mode shapes.
    pub fn new(case: &Case) -> Self {
        match case.wing.modes {
            ModeShapes::Cantilever => Self::cantilever(case.wing.bending_root),
            ModeShapes::Section => Self::section(),
        }
    }

    /// Typical section: φ_h = φ_α = 1, so c3 = c4 = c5 = 1 and every constant with a spanwise
    /// derivative is zero.
    pub fn section() -> Self {
        Self::from_array([0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    }

    /// Cantilever modes with bending root β₁, by Gauss-Legendre quadrature on [0, 1].
    pub fn cantilever(beta: f64) -> Self {
        let (nodes, weights) = gauss_legendre::<QUADRATURE_POINTS>();
        let mut c = [0.0; 13];
        for (&x, &w) in nodes.iter().zip(weights.iter()) {
            let eta = 0.5 * (x + 1.0);
            let w = 0.5 * w;
            let h = bending(beta, eta);
            let t = torsion(eta);
            let integrands = [
                h.curvature * h.curvature,
                t.slope * t.slope,
                h.value * h.value,
                t.value * t.value,
                h.value * t.value,
                h.slope * h.value,
                t.slope * h.value,
                h.curvature * h.value,
                t.curvature * h.value,
                h.slope * t.value,
                t.slope * t.value,
                h.curvature * t.value,
                t.curvature * t.value,
            ];
            for (ci, f) in c.iter_mut().zip(integrands) {
                *ci += w * f;
            }
        }
        Self::from_array(c)
    }

    /// From `[c1, ..., c13]`.
    pub fn from_array(c: [f64; 13]) -> Self {
        let [c1, c2, c3, c4, c5, c6, c7, c8, c9, c10, c11, c12, c13] = c;
        Self { c1, c2, c3, c4, c5, c6, c7, c8, c9, c10, c11, c12, c13 }
    }

    /// `[c1, ..., c13]`.
    pub fn to_array(&self) -> [f64; 13] {
        [
            self.c1, self.c2, self.c3, self.c4, self.c5, self.c6, self.c7, self.c8, self.c9, self.c10, self.c11,
            self.c12, self.c13,
        ]
    }
}

/// Gauss-Legendre nodes and weights on [−1, 1], by Newton's method on P_N from the
/// Tricomi initial guesses (no tables, no allocation).
pub fn gauss_legendre<const N: usize>() -> ([f64; N], [f64; N]) {
    let mut x = [0.0; N];
    let mut w = [0.0; N];
    let n = N as f64;
    for i in 0..N.div_ceil(2) {
        let mut z = cos(core::f64::consts::PI * (i as f64 + 0.75) / (n + 0.5));
        let mut dp = 0.0;
        for _ in 0..100 {
            let (p, d) = legendre(N, z);
            dp = d;
            let dz = p / d;
            z -= dz;
            if crate::math::abs(dz) < 1e-16 {
                break;
            }
        }
        let (_, d) = legendre(N, z);
        if d != 0.0 {
            dp = d;
        }
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        x[i] = -z;
        x[N - 1 - i] = z;
        w[i] = wi;
        w[N - 1 - i] = wi;
    }
    (x, w)
}

/// P_n(z) and P_n′(z) by the three-term recurrence.
fn legendre(n: usize, z: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, z);
    for k in 2..=n {
        let k = k as f64;
        let p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    let dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
    (p1, dp)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::{BENDING_ROOT_EXACT, BENDING_ROOT_PAPER};
    use core::f64::consts::PI;

    #[test]
    fn quadrature_integrates_polynomials_exactly() {
        let (x, w) = gauss_legendre::<QUADRATURE_POINTS>();
        for p in 0..(2 * QUADRATURE_POINTS) {
            let q: f64 = x.iter().zip(w.iter()).map(|(&x, &w)| w * libm::pow(x, p as f64)).sum();
            let exact = if p % 2 == 1 { 0.0 } else { 2.0 / (p as f64 + 1.0) };
            assert!((q - exact).abs() < 1e-14, "x^{p}: {q} vs {exact}");
        }
    }

    #[test]
    fn constants_match_closed_forms() {
        for beta in [BENDING_ROOT_PAPER, BENDING_ROOT_EXACT, 1.7, 2.3] {
            let c = ModalConstants::cantilever(beta);
            let tip = bending(beta, 1.0).value;
            assert!((c.c2 - PI * PI / 8.0).abs() < 1e-12);
            assert!((c.c4 - 0.5).abs() < 1e-12);
            assert!((c.c11 - 0.5).abs() < 1e-12);
            assert!((c.c13 + PI * PI / 8.0).abs() < 1e-12);
            // ∫φ_h′φ_h = φ_h(1)²/2 since φ_h(0) = 0.
            assert!((c.c6 - 0.5 * tip * tip).abs() < 1e-12);
            // ∫(φ_α′φ_h + φ_h′φ_α) = φ_h(1) φ_α(1).
            assert!((c.c7 + c.c10 - tip).abs() < 1e-12);
            // Integration by parts: c8 = φ_h′(1)φ_h(1) − ∫φ_h′², c9 = φ_α′(1)φ_h(1) − ∫φ_α′φ_h′ = −c10-type identities.
        }
    }

    #[test]
    fn constants_match_model_check_values() {
        // MODEL.md §2, six decimals, β₁ = 0.5969π.
        let c = ModalConstants::cantilever(BENDING_ROOT_PAPER).to_array();
        let check = [
            22.944288, 1.233701, 1.855979, 0.5, -0.923482, 3.711903, -0.657606, 1.592691, 2.278601, -2.067060, 0.5,
            -1.471832, -1.233701,
        ];
        for (i, (got, want)) in c.iter().zip(check).enumerate() {
            assert!((got - want).abs() < 6e-7, "c{}: {got} vs {want}", i + 1);
        }
    }

    #[test]
    fn exact_root_gives_clamped_free_mode() {
        let b = BENDING_ROOT_EXACT;
        let root = bending(b, 0.0);
        let tip = bending(b, 1.0);
        assert!(root.value.abs() < 1e-15 && root.slope.abs() < 1e-14);
        // Free end: zero moment φ″(1) = 0 for the exact root.
        assert!(tip.curvature.abs() < 1e-9, "{}", tip.curvature);
        // For the exact eigenmode c1 = β⁴ c3.
        let c = ModalConstants::cantilever(b);
        assert!((c.c1 - b.powi(4) * c.c3).abs() < 1e-9 * c.c1);
    }
}
