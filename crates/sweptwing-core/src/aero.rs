//! Unsteady aerodynamics: the Wagner function and the swept 3-D lift slope (MODEL.md §3).

use crate::case::Wagner;
use crate::math::{cos, exp, sqrt};
use core::f64::consts::PI;

impl Wagner {
    /// φ(τ) = 1 − ψ₁e^(−ε₁τ) − ψ₂e^(−ε₂τ) (R. T. Jones, paper Eq. 6).
    pub fn phi(&self, tau: f64) -> f64 {
        1.0 - self.psi1 * exp(-self.eps1 * tau) - self.psi2 * exp(-self.eps2 * tau)
    }

    /// φ′(τ) = ψ₁ε₁e^(−ε₁τ) + ψ₂ε₂e^(−ε₂τ), the decay that drives the initial-value terms.
    pub fn phi_rate(&self, tau: f64) -> f64 {
        self.psi1 * self.eps1 * exp(-self.eps1 * tau) + self.psi2 * self.eps2 * exp(-self.eps2 * tau)
    }

    /// φ₀ = φ(0) = 1 − ψ₁ − ψ₂.
    pub fn phi0(&self) -> f64 {
        1.0 - self.psi1 - self.psi2
    }

    /// S = ψ₁ε₁ + ψ₂ε₂ = φ′(0).
    pub fn rate_sum(&self) -> f64 {
        self.psi1 * self.eps1 + self.psi2 * self.eps2
    }
}

/// Swept Helmbold lift slope per normal angle of attack (paper §4.1, Bisplinghoff & Ashley):
///
/// C_Lα^3D = C·AR / (C cos Λ/π + AR √(1 + (C cos Λ/(π AR))²)), AR = AR₀ cos²Λ,
///
/// with `section_slope` = C (2π for thin aerofoils), `sweep` = Λ in radians and
/// `aspect_ratio` = AR₀, the unswept aspect ratio.
pub fn lift_slope_3d(section_slope: f64, sweep: f64, aspect_ratio: f64) -> f64 {
    let c = section_slope;
    let cl = cos(sweep);
    let ar = aspect_ratio * cl * cl;
    let q = c * cl / (PI * ar);
    c * ar / (c * cl / PI + ar * sqrt(1.0 + q * q))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wagner_limits() {
        let w = Wagner::default();
        assert!((w.phi(0.0) - 0.5).abs() < 1e-15);
        assert!((w.phi(1e6) - 1.0).abs() < 1e-15);
        // φ′ is the derivative of φ.
        let h = 1e-5;
        for t in [0.0, 1.0, 7.5, 40.0] {
            let fd = (w.phi(t + h) - w.phi(t - h)) / (2.0 * h);
            assert!((fd - w.phi_rate(t)).abs() < 1e-9);
        }
        assert!((w.rate_sum() - w.phi_rate(0.0)).abs() < 1e-15);
    }

    #[test]
    fn lift_slope_3d_limits() {
        // MODEL.md §6: AR₀ = 12.4, Λ = 0 gives 5.35097.
        assert!((lift_slope_3d(2.0 * PI, 0.0, 12.4) - 5.35097).abs() < 5e-6);
        // Infinite aspect ratio recovers the section slope.
        assert!((lift_slope_3d(2.0 * PI, 0.0, 1e9) - 2.0 * PI).abs() < 1e-7);
        // Low aspect ratio: slender-wing limit π AR / 2.
        let ar = 1e-4;
        assert!((lift_slope_3d(2.0 * PI, 0.0, ar) / (PI * ar / 2.0) - 1.0).abs() < 1e-3);
    }
}
