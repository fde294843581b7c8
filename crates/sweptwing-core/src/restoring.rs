//! Restoring laws of the springs: G(x) = β x + e(x), the linear term β x (in the equations'
//! linear rows, MODEL.md §4) and the part e(x) beyond it, per degree of freedom.
//!
//! - cubic: e(x) = γ x³ (paper Eqs. 16-17);
//! - polynomial to fifth order: e(x) = γ₃ x³ + γ₅ x⁵;
//! - piecewise-linear (Price, Alighanbari & Lee 1995), with α_f the start of the gap, δ its
//!   width, M the inner stiffness ratio and M₀ the preload:
//!
//! ```text
//! G(x)/β = M₀ + (x − α_f)                   x < α_f          (region 0, below)
//!        = M₀ + M (x − α_f)                 α_f ≤ x ≤ α_f + δ (region 1, in the gap)
//!        = M₀ + M δ + (x − α_f − δ)         x > α_f + δ      (region 2, above)
//! ```
//!
//!   so that in each region e(x) = p_r + q_r x is affine:
//!   p₀ = β(M₀ − α_f), q₀ = 0; p₁ = β(M₀ − M α_f), q₁ = β(M − 1); p₂ = β(M₀ − α_f + (M − 1)δ),
//!   q₂ = 0. M = 0 is freeplay, 0 < M < 1 bilinear. G is continuous at both switching surfaces
//!   x = α_f and x = α_f + δ; its slope jumps there.
//!
//! A law acts on one scalar coordinate (the first bending or torsion coordinate), whatever the
//! state dimension: the model composes one law per degree of freedom. Everything here is `Copy`
//! and allocation-free.

/// Where a coordinate lies relative to a piecewise law's switching surfaces.
pub type Region = u8;

/// Below the gap, x < α_f.
pub const BELOW: Region = 0;
/// In the gap, α_f ≤ x ≤ α_f + δ (both surfaces belong to it).
pub const INSIDE: Region = 1;
/// Above the gap, x > α_f + δ.
pub const ABOVE: Region = 2;

/// The region of `x` relative to the switching surfaces `s` = [α_f, α_f + δ] (a surface belongs
/// to the gap): the one rule every solver uses.
#[inline(always)]
pub fn region_of(x: f64, s: [f64; 2]) -> Region {
    if x < s[0] {
        BELOW
    } else if x > s[1] {
        ABOVE
    } else {
        INSIDE
    }
}

/// A piecewise-linear restoring law in the coordinate's own units (radians in pitch,
/// semichords in plunge), with the outer stiffness β.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piecewise {
    /// Outer stiffness factor β.
    pub beta: f64,
    /// Start of the gap α_f.
    pub start: f64,
    /// Width of the gap δ ≥ 0.
    pub width: f64,
    /// Inner stiffness ratio M ≥ 0.
    pub inner: f64,
    /// Preload M₀, as an equivalent deflection of the outer spring.
    pub preload: f64,
}

impl Piecewise {
    /// The switching surfaces α_f and α_f + δ.
    #[inline(always)]
    pub fn surfaces(&self) -> [f64; 2] {
        [self.start, self.start + self.width]
    }

    /// The region of `x` (a surface belongs to the gap).
    #[inline(always)]
    pub fn region(&self, x: f64) -> Region {
        region_of(x, self.surfaces())
    }

    /// (p_r, q_r) of region `r`: e(x) = p_r + q_r x there (module docs).
    #[inline(always)]
    pub fn affine(&self, r: Region) -> (f64, f64) {
        let Self { beta, start, width, inner, preload } = *self;
        match r {
            BELOW => (beta * (preload - start), 0.0),
            INSIDE => (beta * (preload - inner * start), beta * (inner - 1.0)),
            _ => (beta * (preload - start + (inner - 1.0) * width), 0.0),
        }
    }

    /// G(x)/β, the restoring term over β as Price, Alighanbari & Lee (1995) write it.
    pub fn normalised(&self, x: f64) -> f64 {
        let Self { start, width, inner, preload, .. } = *self;
        match self.region(x) {
            BELOW => preload + (x - start),
            INSIDE => preload + inner * (x - start),
            _ => preload + inner * width + (x - start - width),
        }
    }
}

/// One degree of freedom's restoring law beyond its linear term β x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Law {
    /// e(x) = γ x³.
    Cubic {
        /// γ.
        gamma: f64,
    },
    /// e(x) = γ₃ x³ + γ₅ x⁵.
    Polynomial {
        /// γ₃.
        gamma3: f64,
        /// γ₅.
        gamma5: f64,
    },
    /// Piecewise-linear (module docs).
    Piecewise(Piecewise),
}

impl Law {
    /// e(x), evaluated in the region `x` lies in.
    #[inline]
    pub fn excess(&self, x: f64) -> f64 {
        match self {
            Self::Cubic { gamma } => gamma * x * x * x,
            Self::Polynomial { gamma3, gamma5 } => gamma3 * x * x * x + gamma5 * x * x * x * x * x,
            Self::Piecewise(p) => {
                let (a, b) = p.affine(p.region(x));
                a + b * x
            }
        }
    }

    /// de/dx at `x` (on a switching surface: the slope inside the gap).
    #[inline]
    pub fn slope(&self, x: f64) -> f64 {
        match self {
            Self::Cubic { gamma } => 3.0 * gamma * x * x,
            Self::Polynomial { gamma3, gamma5 } => 3.0 * gamma3 * x * x + 5.0 * gamma5 * x * x * x * x,
            Self::Piecewise(p) => p.affine(p.region(x)).1,
        }
    }

    /// The piecewise law, if this is one.
    pub fn piecewise(&self) -> Option<&Piecewise> {
        match self {
            Self::Piecewise(p) => Some(p),
            _ => None,
        }
    }

    /// Whether e is smooth (a polynomial).
    pub fn is_smooth(&self) -> bool {
        !matches!(self, Self::Piecewise(_))
    }

    /// Whether e ≡ 0 (a linear spring).
    pub fn is_linear(&self) -> bool {
        match self {
            Self::Cubic { gamma } => *gamma == 0.0,
            Self::Polynomial { gamma3, gamma5 } => *gamma3 == 0.0 && *gamma5 == 0.0,
            Self::Piecewise(p) => {
                p.affine(BELOW) == (0.0, 0.0) && p.affine(INSIDE) == (0.0, 0.0) && p.affine(ABOVE) == (0.0, 0.0)
            }
        }
    }

    /// The equivalent stiffness of the whole restoring force over β, G′(x)/β, averaged over a
    /// harmonic motion x = A sin φ about the gap centre (the describing function of a
    /// freeplay or bilinear law, A ≥ δ/2): 1 − (1 − M)(2/π)(asin(δ/2A) + (δ/2A)√(1 − (δ/2A)²)).
    /// Only for the piecewise law with the gap centred on zero and no preload; `None` otherwise.
    /// (With M ≠ 0 the law is not odd about the centre, G/β = Mδ/2 there: that constant is the
    /// mean of G and does not enter the first harmonic.) The derivation script integrates N(A)
    /// arc by arc and the fixture test holds this formula to it.
    pub fn describing_stiffness(&self, amplitude: f64) -> Option<f64> {
        let p = self.piecewise()?;
        if p.preload != 0.0 || crate::math::abs(p.start + 0.5 * p.width) > 1e-15 * p.width.max(1e-300) {
            return None;
        }
        let r = (0.5 * p.width / amplitude).min(1.0);
        let shape = (2.0 / core::f64::consts::PI) * (crate::math::asin(r) + r * crate::math::sqrt(1.0 - r * r));
        Some(1.0 - (1.0 - p.inner) * shape)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn freeplay() -> Piecewise {
        Piecewise { beta: 1.0, start: -0.25, width: 0.5, inner: 0.0, preload: 0.0 }
    }

    /// e(x) + β x is the law as Price, Alighanbari & Lee write it, in every region.
    #[test]
    fn affine_pieces_are_the_published_law() {
        for p in [
            freeplay(),
            Piecewise { beta: 2.5, start: 0.1, width: 0.3, inner: 0.4, preload: 0.05 },
            Piecewise { beta: 0.7, start: -1.0, width: 0.2, inner: 3.0, preload: -0.2 },
        ] {
            let law = Law::Piecewise(p);
            for i in -400..=400 {
                let x = i as f64 * 0.005;
                let g = p.beta * x + law.excess(x);
                assert!((g - p.beta * p.normalised(x)).abs() < 1e-14, "{p:?} at {x}");
            }
            // Continuity at both surfaces, from both sides.
            for s in p.surfaces() {
                let (lo, hi) =
                    (law.excess(s - 1e-12) + p.beta * (s - 1e-12), law.excess(s + 1e-12) + p.beta * (s + 1e-12));
                assert!((lo - hi).abs() < 1e-10, "{p:?} jumps at {s}");
            }
        }
    }

    #[test]
    fn unit_inner_ratio_without_offsets_is_exactly_linear() {
        let law = Law::Piecewise(Piecewise { beta: 1.3, start: 0.0, width: 0.4, inner: 1.0, preload: 0.0 });
        assert!(law.is_linear());
        for x in [-1.0, 0.0, 0.2, 0.4, 3.0] {
            assert_eq!(law.excess(x), 0.0);
            assert_eq!(law.slope(x), 0.0);
        }
    }

    #[test]
    fn describing_stiffness_limits() {
        let law = Law::Piecewise(freeplay());
        // At the gap's edge the motion never leaves it: no stiffness; far out, the outer spring.
        assert_eq!(law.describing_stiffness(0.25), Some(0.0));
        assert!((law.describing_stiffness(1e6).unwrap() - 1.0).abs() < 1e-6);
        let shifted = Law::Piecewise(Piecewise { start: 0.0, ..freeplay() });
        assert_eq!(shifted.describing_stiffness(1.0), None);
    }
}
