//! RK4's region of absolute stability, and the largest step it allows for a set of eigenvalues.
//!
//! Applied to y′ = λy, one classical RK4 step multiplies y by the amplification factor
//!
//! ```text
//! R(z) = 1 + z + z²/2 + z³/6 + z⁴/24,   z = λ dτ,
//! ```
//!
//! the degree-4 Taylor polynomial of e^z. The step is absolutely stable for λ when
//! |R(λ dτ)| ≤ 1. Along the ray z = r d (d = λ/|λ|, r = |λ| dτ ≥ 0) the region's boundary is the
//! first root r*(d) > 0 of
//!
//! ```text
//! |R(r d)|² − 1 = 0,
//! ```
//!
//! so the largest stable step for λ is dτ_max = r*(d)/|λ|. On the imaginary axis
//! |R(iy)|² − 1 = y⁶(y² − 8)/576, so r* = 2√2; on the negative real axis r* is the real root of
//! r³ − 4r² + 12r − 24 = 0, r* ≈ 2.7853.
//!
//! An eigenvalue with Re λ > 0 is a physical instability (above flutter or divergence): the exact
//! solution grows too, and no step makes |R| ≤ 1 near the origin. For it the extent is measured
//! along the mirror direction −conj(λ)/|λ| (same frequency, decaying): the step must still resolve
//! the eigenvalue's magnitude as it would a decaying one, and growth at that rate is not
//! numerical instability.

use crate::math::{abs, brent};
use crate::model::LinearMatrix;
use num_complex::Complex64;

/// RK4's amplification factor R(z) = 1 + z + z²/2 + z³/6 + z⁴/24 (Horner form).
#[inline]
pub fn amplification(z: Complex64) -> Complex64 {
    let one = Complex64::new(1.0, 0.0);
    one + z * (one + z * (one * 0.5 + z * (one / 6.0 + z / 24.0)))
}

/// Radius step of the outward scan for the first boundary crossing: far below the region's size
/// (its extent is between 2.62, at 123° from the positive real axis, and 2.96, at 98°, in every
/// direction of the left half plane) so that the first crossing is the one bracketed.
const SCAN_STEP: f64 = 0.05;
/// For |z| ≥ 8, |z⁴/24| ≥ 170.7 exceeds 1 + |z| + |z|²/2 + |z|³/6 + 1 ≈ 127.3, so |R| > 1:
/// every ray has left the region by then.
const SCAN_END: f64 = 8.0;

/// The region's extent along the unit direction `d` (Re d ≤ 0): the first root r* > 0 of
/// |R(r d)|² − 1 = 0, by an outward scan in steps of 0.05 and Brent's method.
pub fn extent(d: Complex64) -> f64 {
    let g = |r: f64| -> Result<f64, core::convert::Infallible> { Ok(amplification(d * r).norm_sqr() - 1.0) };
    let gv = |r: f64| g(r).unwrap_or(f64::NAN);
    let mut a = SCAN_STEP;
    let mut ga = gv(a);
    if ga >= 0.0 {
        // Not inside near the origin (only for Re d > 0, which callers mirror away).
        return 0.0;
    }
    while a < SCAN_END {
        let b = a + SCAN_STEP;
        let gb = gv(b);
        if gb >= 0.0 {
            return match brent(g, a, b, ga, gb, 1e-15, 200) {
                Ok(Some(r)) => r,
                _ => b,
            };
        }
        a = b;
        ga = gb;
    }
    SCAN_END
}

/// The largest step dτ for which RK4 is absolutely stable for every eigenvalue λ in
/// `eigenvalues`, i.e. |R(λ dτ)| ≤ 1 for all of them (and for every smaller step):
/// min over λ of r*(λ/|λ|)/|λ| (see the module documentation for the equation), with
/// eigenvalues in the right half plane measured along their mirror image −conj(λ).
/// Zero eigenvalues set no limit (`f64::INFINITY` when all are zero or there are none); a
/// non-finite eigenvalue gives 0.
pub fn stable_step(eigenvalues: &[Complex64]) -> f64 {
    let mut best = f64::INFINITY;
    for &l in eigenvalues {
        if !(l.re.is_finite() && l.im.is_finite()) {
            return 0.0;
        }
        let n = l.norm();
        if n == 0.0 {
            continue;
        }
        if !n.is_finite() {
            return 0.0;
        }
        // Decaying direction with the same frequency (conjugate symmetry: only |Im| matters).
        let d = Complex64::new(-abs(l.re) / n, abs(l.im) / n);
        best = best.min(extent(d) / n);
    }
    best
}

/// The eight eigenvalues of an 8×8 matrix (real Schur form), or `None` when the matrix is not
/// finite or the iteration does not converge.
pub fn eigenvalues_of(j: &LinearMatrix) -> Option<[Complex64; 8]> {
    if !j.iter().all(|v| v.is_finite()) {
        return None;
    }
    let schur = nalgebra::Schur::try_new(*j, f64::EPSILON, 10_000)?;
    let ev = schur.complex_eigenvalues();
    let mut out = [Complex64::new(0.0, 0.0); 8];
    for (o, e) in out.iter_mut().zip(ev.iter()) {
        *o = Complex64::new(e.re, e.im);
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The real root of r³ − 4r² + 12r − 24 = 0 by Cardano's formula (independent of the scan).
    fn real_axis_limit() -> f64 {
        // r = t + 4/3: t³ + p t + q = 0.
        let (a, b, c) = (-4.0f64, 12.0f64, -24.0f64);
        let p = b - a * a / 3.0;
        let q = 2.0 * a * a * a / 27.0 - a * b / 3.0 + c;
        let disc = (q * q / 4.0 + p * p * p / 27.0).sqrt();
        (-q / 2.0 + disc).cbrt() + (-q / 2.0 - disc).cbrt() - a / 3.0
    }

    #[test]
    fn imaginary_axis_limit_is_two_root_two() {
        for w in [1.0, 0.37, 250.0] {
            let h = stable_step(&[Complex64::new(0.0, w), Complex64::new(0.0, -w)]);
            assert!((h * w / (2.0 * 2f64.sqrt()) - 1.0).abs() < 1e-13, "ω = {w}: {h}");
        }
    }

    #[test]
    fn real_axis_limit_is_the_root_of_the_cubic() {
        let r = real_axis_limit();
        assert!((r - 2.785293563405282).abs() < 1e-12, "{r}");
        for s in [1.0, 0.3, 1e4] {
            let h = stable_step(&[Complex64::new(-s, 0.0)]);
            assert!((h * s / r - 1.0).abs() < 1e-13, "λ = −{s}: {h}");
        }
        // |R| is exactly 1 there and below 1 just inside.
        let z = Complex64::new(-r, 0.0);
        assert!((amplification(z).norm() - 1.0).abs() < 1e-13);
        assert!(amplification(z * 0.999).norm() < 1.0);
    }

    #[test]
    fn the_step_is_set_by_the_fastest_eigenvalue_and_is_on_the_boundary() {
        let ev = [
            Complex64::new(-0.01, 1.0),
            Complex64::new(-0.3, 0.0),
            Complex64::new(-2.0, 20.0),
            Complex64::new(0.0, 0.0),
        ];
        let h = stable_step(&ev);
        // Set by −2 + 20i; |R| = 1 on the boundary, < 1 just inside, > 1 just outside.
        let z = ev[2] * h;
        assert!((amplification(z).norm() - 1.0).abs() < 1e-12);
        assert!(amplification(z * 0.99).norm() < 1.0 && amplification(z * 1.01).norm() > 1.0);
        for l in ev {
            assert!(amplification(l * h).norm() <= 1.0 + 1e-12);
        }
        // Within the region's extremes (2.62 at 123°, 2.96 at 98°); −2 + 20i lies at 95.7°.
        let r = h * ev[2].norm();
        assert!((2.83..2.96).contains(&r), "{r}");
        let extents: Vec<f64> =
            (90..=180).map(|deg| extent(Complex64::from_polar(1.0, (deg as f64).to_radians()))).collect();
        let (lo, hi) = extents.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &e| (a.min(e), b.max(e)));
        assert!((lo - 2.616).abs() < 2e-3 && (hi - 2.961).abs() < 2e-3, "{lo} {hi}");
    }

    #[test]
    fn growing_eigenvalues_are_measured_like_their_decaying_mirror() {
        let grow = stable_step(&[Complex64::new(0.05, 1.0)]);
        let decay = stable_step(&[Complex64::new(-0.05, 1.0)]);
        assert_eq!(grow, decay);
        assert!(grow > 2.0 && grow.is_finite());
        assert_eq!(stable_step(&[]), f64::INFINITY);
        assert_eq!(stable_step(&[Complex64::new(f64::NAN, 0.0)]), 0.0);
    }
}
