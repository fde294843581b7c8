//! Cases: the wing plus everything a computation needs (MODEL.md §5).
//!
//! A [`Case`] groups the section properties, the springs, the wing geometry, the aerodynamic
//! model, an optional dimensional reference and the initial condition. Its tables and keys are
//! those of the TOML case files (`[section]`, `[springs]`, `[wing]`, `[aero]`, `[reference]`,
//! `[initial]`); `Default` is the `eken-kaya-2015` case, so a file only states what differs.

use crate::aero;
use crate::error::Error;
use crate::math::{cos, deg2rad, sqrt, tan};
use crate::modes::ModalConstants;
use core::f64::consts::PI;

/// Bending root β₁ as the paper rounds it: 0.5969π (Eq. 12).
pub const BENDING_ROOT_PAPER: f64 = 0.5969 * PI;
/// Exact first root of 1 + cos β cosh β = 0.
pub const BENDING_ROOT_EXACT: f64 = 1.875_104_068_711_961;

// Physical ranges of the case fields (checked by `Case::validate`). Each bound says where the
// model stops describing a wing; within them every coefficient of the equations is finite.

/// Smallest mass ratio μ = m/(πρb²): at μ = 1 the section weighs as much as the air in the
/// cylinder around its chord; a hundredfold lighter is a membrane, not a wing.
pub const MIN_MASS_RATIO: f64 = 0.01;
/// Largest mass ratio: a solid steel section at 20 km altitude has μ ≈ 5·10³; twenty times that.
pub const MAX_MASS_RATIO: f64 = 1e5;
/// Largest |a|, semichords from mid-chord: the elastic axis lies within the chord.
pub const MAX_ELASTIC_AXIS: f64 = 1.0;
/// Largest |x_α|, semichords from the elastic axis: the centre of mass lies within a chord of it.
pub const MAX_CENTRE_OF_MASS: f64 = 2.0;
/// Smallest radius of gyration r_α, semichords: a hundredth of the semichord is a point mass
/// on the elastic axis (no pitch inertia).
pub const MIN_RADIUS_OF_GYRATION: f64 = 0.01;
/// Largest r_α: a uniform plate about mid-chord has r_α = 0.58; five semichords would put the
/// mass far outside the chord.
pub const MAX_RADIUS_OF_GYRATION: f64 = 5.0;
/// Smallest ω_h/ω_α: a thousandfold lower plunge frequency is a wing free in plunge.
pub const MIN_FREQUENCY_RATIO: f64 = 1e-3;
/// Largest ω_h/ω_α: a hundredfold higher plunge frequency is a wing clamped in plunge.
pub const MAX_FREQUENCY_RATIO: f64 = 100.0;
/// Largest viscous damping ratio: ten times critical (structural damping is 0.01-0.05).
pub const MAX_DAMPING_RATIO: f64 = 10.0;
/// Smallest linear stiffness factor β: the factors scale the springs that set ω_h and ω_α
/// (1 by definition); a thousandfold softer spring is a wing free in that degree of freedom.
pub const MIN_LINEAR_STIFFNESS: f64 = 1e-3;
/// Largest linear stiffness factor β: 10⁸ raises that mode's frequency ten-thousandfold, a
/// rigid support; the step RK4 needs to resolve it (`integrate::check_step`, which names it)
/// is then ~10⁻⁴ of the other mode's period. Stiff factors such as 10⁶ are legitimate inputs:
/// the step check, not validation, tells the user what they cost.
pub const MAX_LINEAR_STIFFNESS: f64 = 1e8;
/// Largest |γ| of the cubic springs: the cubic term matches the linear one at 1/√γ, 1 µrad at
/// 10¹², below which the motion is lost in the rounding of the state's other terms. Very stiff
/// cubics (10⁹ gives an LCO of 0.002°) are legitimate; the step check during the run tells the
/// user the step they need.
pub const MAX_CUBIC_STIFFNESS: f64 = 1e12;
/// Largest |gap_start|, gap width and |preload| of a pitch law, degrees: control-surface
/// freeplay in service is a fraction of a degree (certification limits are of that order); half
/// a right angle is far outside the small-angle aerodynamics already.
pub const MAX_GAP_DEG: f64 = 45.0;
/// Largest |gap_start|, gap width and |preload| of a plunge law, semichords: LCO plunge
/// amplitudes are O(1) semichords.
pub const MAX_GAP_SEMICHORDS: f64 = 10.0;
/// Largest inner stiffness ratio M of a piecewise law: a thousandfold stiffer inside the gap is
/// a stop, not a spring; the step check tells the user the step it needs.
pub const MAX_INNER_RATIO: f64 = 1e3;
/// Largest |γ₅| of a polynomial law: the quintic term matches the linear one at γ₅^(−1/4),
/// 1 mrad at 10¹².
pub const MAX_QUINTIC_STIFFNESS: f64 = 1e12;
/// The freeplay gap of `lee-1997-freeplay`, degrees (±0.25°).
pub const FREEPLAY_GAP_DEG: f64 = 0.5;
/// Sweep |Λ| must stay below this, degrees: at 90° no flow is normal to the elastic axis.
pub const MAX_SWEEP_DEG: f64 = 90.0;
/// Smallest span ratio l/b: a span of a twentieth of the chord is no strip.
pub const MIN_SPAN_RATIO: f64 = 0.1;
/// Largest span ratio l/b: sailplanes reach l/b ≈ 50; a thousand semichords is a tether.
pub const MAX_SPAN_RATIO: f64 = 1e3;
/// Smallest bending root β₁: the first cantilever root is 1.8751; below 1 the shape is no
/// cantilever mode, and at 0 it vanishes (zero modal mass).
pub const MIN_BENDING_ROOT: f64 = 1.0;
/// Largest bending root: beyond the sixth cantilever root (17.28). Above it the shape
/// s(cos − cosh) + sinh − sin loses log₁₀ cosh β₁ (8 at 20) of its 16 digits to cancellation.
pub const MAX_BENDING_ROOT: f64 = 20.0;
/// Largest lift slope, per radian (equation slope and section slope): twice thin-aerofoil
/// theory's 2π; measured section slopes stay below about 1.1 × 2π.
pub const MAX_LIFT_SLOPE: f64 = 4.0 * PI;
/// Smallest unswept aspect ratio AR₀ of the 3-D correction: the slender-wing slope π AR/2 is
/// then 0.016 per radian, no lift to speak of.
pub const MIN_ASPECT_RATIO: f64 = 0.01;
/// Largest AR₀: the 3-D slope then equals the section slope to 2·10⁻⁶ (a two-dimensional wing).
pub const MAX_ASPECT_RATIO: f64 = 1e6;
/// Largest Wagner lag rate ε, per unit τ (R. T. Jones: 0.0455 and 0.3): a lag over a hundredth
/// of a semichord of travel is instantaneous.
pub const MAX_WAGNER_RATE: f64 = 100.0;
/// Largest reference b·ω_α, m/s: a 1 m semichord at 100 Hz in pitch gives 630 m/s; 10⁴ m/s is
/// thirty times the speed of sound.
pub const MAX_REFERENCE_SPEED: f64 = 1e4;
/// The initial pitch |θ(0)| must stay below this, degrees: a quarter turn puts the wing
/// edge-on to the flow.
pub const MAX_INITIAL_PITCH_DEG: f64 = 90.0;

// Caps of the dimensional inputs (`[wing.dimensional]`, SI units). Each is far beyond any wing
// yet keeps the conversion's products (m l⁴, c2 GJ/(c4 I l²), ...) finite in f64; the derived
// nondimensional values must then also pass the section ranges above.

/// Largest semi-span or chord, m: ten kilometres is no wing (the largest spans are ~100 m).
pub const MAX_LENGTH_M: f64 = 1e4;
/// Largest mass per length, kg/m: a solid steel section 10 m × 10 m is 8·10⁵ kg/m.
pub const MAX_MASS_PER_LENGTH_KG_M: f64 = 1e6;
/// Largest pitch inertia per length about the elastic axis, kg·m: the largest mass per length
/// with a radius of gyration of a kilometre; r_α ≤ 5 semichords refuses most of it anyway.
pub const MAX_INERTIA_PER_LENGTH_KG_M: f64 = 1e12;
/// Largest bending or torsional stiffness EI, GJ, N·m²: a transport wing root is ~10¹⁰ N·m²; a
/// hundred thousand times that is a bridge girder, not a wing.
pub const MAX_STIFFNESS_N_M2: f64 = 1e15;
/// Largest air density, kg/m³: water (hydrofoils) is 10³; a gas denser than that is no air.
pub const MAX_AIR_DENSITY_KG_M3: f64 = 1e3;

/// The TOML keys a `[wing.dimensional]` table determines: they cannot be given beside it.
pub const DETERMINED_BY_DIMENSIONAL: [&str; 7] = [
    "section.mu",
    "section.a",
    "section.x_alpha",
    "section.r_alpha",
    "section.omega_ratio",
    "wing.span_ratio",
    "reference.b_omega_alpha",
];

/// Why a determined key cannot be given.
pub const DETERMINED_RULE: &str =
    "determined by [wing.dimensional]; give the dimensional inputs (or drop the table) instead";
/// Why a dimensional key cannot be read or set on a case without the table.
pub const NEEDS_DIMENSIONAL_RULE: &str = "needs [wing.dimensional] (this case is nondimensional)";
/// Why section modes cannot go with a dimensional table.
pub const DIMENSIONAL_MODES_RULE: &str =
    "must be 'cantilever' with [wing.dimensional]: its frequencies are the cantilever modes' Rayleigh quotients";

/// Section properties, normal to the elastic axis (MODEL.md §1).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct Section {
    /// Mass ratio μ = m/(π ρ b²).
    pub mu: f64,
    /// Elastic axis position a, in semichords aft of mid-chord.
    pub a: f64,
    /// Centre of mass x_α, in semichords aft of the elastic axis.
    pub x_alpha: f64,
    /// Radius of gyration about the elastic axis, r_α = √(I_α/(m b²)).
    pub r_alpha: f64,
    /// Frequency ratio ω̄ = ω_h/ω_α.
    pub omega_ratio: f64,
    /// Viscous damping ratio in plunge ζ_ξ (enters as 2ζ).
    pub zeta_xi: f64,
    /// Viscous damping ratio in pitch ζ_α (enters as 2ζ).
    pub zeta_alpha: f64,
}

/// Restoring forces G_ξ(ξ) = β_ξ ξ + e_ξ(ξ) and G_α(θ) = β_α θ + e_α(θ) (Eqs. 16-17), with the
/// cubic e = γ x³ by default; [`Springs::pitch`] and [`Springs::plunge`] choose another law
/// ([`crate::restoring`]). TOML: `[springs]` and the sub-tables `[springs.pitch]`,
/// `[springs.plunge]`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(from = "serde_impls::SpringsToml", into = "serde_impls::SpringsToml"))]
pub struct Springs {
    /// Linear plunge stiffness factor β_ξ (the outer stiffness of a piecewise law).
    pub beta_xi: f64,
    /// Cubic plunge stiffness γ_ξ (positive hardens); γ₃ of a polynomial law.
    pub gamma_xi: f64,
    /// Linear pitch stiffness factor β_α (the outer stiffness of a piecewise law).
    pub beta_alpha: f64,
    /// Cubic pitch stiffness γ_α (positive hardens); γ₃ of a polynomial law.
    pub gamma_alpha: f64,
    /// The pitch law: lengths in degrees (`[springs.pitch]`).
    pub pitch: SpringLaw,
    /// The plunge law: lengths in semichords (`[springs.plunge]`).
    pub plunge: SpringLaw,
}

/// Which restoring law a degree of freedom has (`kind` in `[springs.pitch]`, `[springs.plunge]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum SpringKind {
    /// β x + γ x³ (the paper's).
    #[default]
    Cubic,
    /// β x + γ₃ x³ + γ₅ x⁵.
    Polynomial,
    /// Piecewise-linear: freeplay, bilinear, preload (Price, Alighanbari & Lee 1995).
    Piecewise,
}

impl SpringKind {
    /// The TOML spelling.
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::Cubic => "cubic",
            Self::Polynomial => "polynomial",
            Self::Piecewise => "piecewise",
        }
    }

    /// The kind by its TOML spelling.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "cubic" => Some(Self::Cubic),
            "polynomial" => Some(Self::Polynomial),
            "piecewise" => Some(Self::Piecewise),
            _ => None,
        }
    }
}

/// One degree of freedom's law beyond the cubic, with its parameters. Lengths are in degrees
/// for pitch (the `_deg` keys) and in semichords for plunge. The parameters a kind does not use
/// stay 0 (checked by [`Case::validate`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpringLaw {
    /// The law.
    pub kind: SpringKind,
    /// γ₅ of the polynomial law.
    pub gamma5: f64,
    /// Start α_f of the gap (piecewise).
    pub gap_start: f64,
    /// Width δ ≥ 0 of the gap (piecewise).
    pub gap_width: f64,
    /// Inner stiffness ratio M (piecewise): 0 freeplay, 0 < M < 1 bilinear.
    pub inner_ratio: f64,
    /// Preload M₀ (piecewise), as a deflection of the outer spring.
    pub preload: f64,
}

impl SpringLaw {
    /// A centred freeplay of width `width` (in the degree of freedom's units).
    pub fn freeplay(width: f64) -> Self {
        Self { kind: SpringKind::Piecewise, gap_start: -0.5 * width, gap_width: width, ..Self::default() }
    }

    /// The law in the coordinate's own units: `scale` converts lengths (π/180 for pitch,
    /// 1 for plunge); β and γ₃ come from `[springs]`.
    pub fn law(&self, beta: f64, gamma3: f64, scale: f64) -> crate::restoring::Law {
        use crate::restoring::{Law, Piecewise};
        match self.kind {
            SpringKind::Cubic => Law::Cubic { gamma: gamma3 },
            SpringKind::Polynomial => Law::Polynomial { gamma3, gamma5: self.gamma5 },
            SpringKind::Piecewise => Law::Piecewise(Piecewise {
                beta,
                start: self.gap_start * scale,
                width: self.gap_width * scale,
                inner: self.inner_ratio,
                preload: self.preload * scale,
            }),
        }
    }
}

impl Springs {
    /// The laws of (plunge ξ, pitch θ) in the state's units (semichords, radians).
    pub fn laws(&self) -> [crate::restoring::Law; 2] {
        [
            self.plunge.law(self.beta_xi, self.gamma_xi, 1.0),
            self.pitch.law(self.beta_alpha, self.gamma_alpha, deg2rad(1.0)),
        ]
    }

    /// Whether every law is smooth (no switching surfaces).
    pub fn smooth(&self) -> bool {
        self.pitch.kind != SpringKind::Piecewise && self.plunge.kind != SpringKind::Piecewise
    }
}

/// Spanwise mode shapes of the single-mode Galerkin projection (MODEL.md §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum ModeShapes {
    /// First cantilever bending mode and first torsion mode sin(πη/2).
    Cantilever,
    /// Two-dimensional typical section: φ_h = φ_α = 1, no spanwise derivatives.
    Section,
}

/// Wing geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct Wing {
    /// Mode shapes.
    pub modes: ModeShapes,
    /// Sweep angle Λ of the elastic axis, degrees (positive swept back).
    pub sweep_deg: f64,
    /// Span ratio l/b: span along the elastic axis over the normal semichord.
    pub span_ratio: f64,
    /// Root β₁ of the bending mode (0.5969π in the paper, 1.8751040687 exact).
    pub bending_root: f64,
    /// Cantilever bending modes N (1..=4; 1 is the paper's single mode). Modes 2.. use the
    /// exact roots ([`crate::modes::cantilever_root`]).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "is_one"))]
    pub bending_modes: u8,
    /// Torsion modes M (1..=4): sin((2j − 1)πη/2).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "is_one"))]
    pub torsion_modes: u8,
    /// The wing in SI units (`[wing.dimensional]`), which then determines the section's μ, a,
    /// x_α, r_α, ω̄, the span ratio and the reference b ω_α ([`Case::rederive`]).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub dimensional: Option<Dimensional>,
}

#[cfg(feature = "serde")]
fn is_one(n: &u8) -> bool {
    *n == 1
}

/// A wing in SI units (TOML `[wing.dimensional]`, MODEL.md §1): uniform along the elastic
/// axis, sections normal to it. It determines the nondimensional section and reference
/// ([`Dimensional::derive`]), with b = c/2 and the case's cantilever modes (bending root β₁,
/// modal constants c1..c4 of [`ModalConstants::cantilever`]):
///
/// - a = 2 x_ea − 1, x_α = 2 (x_cg − x_ea) (chord fractions to semichords about mid-chord),
/// - μ = m/(π ρ b²), r_α² = I_α/(m b²), l/b,
/// - ω_α² = c2 GJ / (c4 I_α l²), ω_h² = c1 EI / (c3 m l⁴) (Rayleigh quotients of the modes),
/// - ω̄ = ω_h/ω_α and the reference speed b ω_α.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "serde_impls::DimensionalToml"))]
pub struct Dimensional {
    /// Semi-span l along the elastic axis, m.
    pub semi_span_m: f64,
    /// Chord c = 2b normal to the elastic axis, m.
    pub chord_m: f64,
    /// Elastic axis x_ea, fraction of the chord from the leading edge.
    pub elastic_axis: f64,
    /// Centre of gravity x_cg, fraction of the chord from the leading edge.
    pub centre_of_gravity: f64,
    /// Mass per length m, kg/m.
    pub mass_per_length_kg_m: f64,
    /// Pitch inertia per length about the elastic axis I_α, kg·m.
    pub inertia_per_length_kg_m: f64,
    /// Bending stiffness EI, N·m².
    pub ei_n_m2: f64,
    /// Torsional stiffness GJ, N·m².
    pub gj_n_m2: f64,
    /// Air density ρ, kg/m³.
    pub air_density_kg_m3: f64,
}

/// What a [`Dimensional`] wing determines, and the frequencies on the way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Derived {
    /// Semichord b = c/2, m.
    pub semichord_m: f64,
    /// μ = m/(π ρ b²).
    pub mu: f64,
    /// a = 2 x_ea − 1.
    pub a: f64,
    /// x_α = 2 (x_cg − x_ea).
    pub x_alpha: f64,
    /// r_α = √(I_α/(m b²)).
    pub r_alpha: f64,
    /// ω̄ = ω_h/ω_α.
    pub omega_ratio: f64,
    /// l/b.
    pub span_ratio: f64,
    /// ω_h = √(c1 EI/(c3 m l⁴)), rad/s.
    pub omega_h_rad_s: f64,
    /// ω_α = √(c2 GJ/(c4 I_α l²)), rad/s.
    pub omega_alpha_rad_s: f64,
    /// b ω_α, m/s.
    pub b_omega_alpha: f64,
}

impl Dimensional {
    /// The nondimensional values this wing determines with cantilever modes of root
    /// `bending_root` (see the type's formulas).
    pub fn derive(&self, bending_root: f64) -> Derived {
        let c = ModalConstants::cantilever(bending_root);
        let b = 0.5 * self.chord_m;
        let (m, i, l) = (self.mass_per_length_kg_m, self.inertia_per_length_kg_m, self.semi_span_m);
        let omega_alpha = sqrt(c.c2 * self.gj_n_m2 / (c.c4 * i * l * l));
        let omega_h = sqrt(c.c1 * self.ei_n_m2 / (c.c3 * m * (l * l) * (l * l)));
        Derived {
            semichord_m: b,
            mu: m / (PI * self.air_density_kg_m3 * b * b),
            a: 2.0 * self.elastic_axis - 1.0,
            x_alpha: 2.0 * (self.centre_of_gravity - self.elastic_axis),
            r_alpha: sqrt(i / (m * b * b)),
            omega_ratio: omega_h / omega_alpha,
            span_ratio: l / b,
            omega_h_rad_s: omega_h,
            omega_alpha_rad_s: omega_alpha,
            b_omega_alpha: b * omega_alpha,
        }
    }

    /// The inverse of [`Dimensional::derive`]: a nondimensional cantilever case expressed in SI
    /// units, given its chord, the air density and ω_α (rad/s; `None` takes b ω_α from the
    /// case's reference). The springs, damping, `[aero]`, sweep and bending root are not part
    /// of the table (they stay in the case).
    pub fn from_case(
        case: &Case,
        chord_m: f64,
        air_density_kg_m3: f64,
        omega_alpha_rad_s: Option<f64>,
    ) -> Result<Self, Error> {
        if case.wing.modes != ModeShapes::Cantilever {
            return Err(Error::CaseRule { field: "wing.modes", rule: DIMENSIONAL_MODES_RULE });
        }
        let b = 0.5 * chord_m;
        let omega_alpha = match (omega_alpha_rad_s, case.reference.b_omega_alpha) {
            (Some(w), _) => w,
            (None, Some(r)) => r / b,
            (None, None) => {
                return Err(Error::InvalidArgument {
                    name: "omega_alpha_rad_s",
                    value: f64::NAN,
                    allowed: "is needed: the case has no reference b ω_α to take it from",
                });
            }
        };
        if !(omega_alpha.is_finite() && omega_alpha > 0.0) {
            return Err(Error::InvalidArgument {
                name: "omega_alpha_rad_s",
                value: omega_alpha,
                allowed: "must be finite and > 0",
            });
        }
        let s = &case.section;
        let c = ModalConstants::cantilever(case.wing.bending_root);
        let m = s.mu * PI * air_density_kg_m3 * b * b;
        let i = s.r_alpha * s.r_alpha * m * b * b;
        let l = case.wing.span_ratio * b;
        let omega_h = s.omega_ratio * omega_alpha;
        let elastic_axis = 0.5 * (s.a + 1.0);
        Ok(Self {
            semi_span_m: l,
            chord_m,
            elastic_axis,
            centre_of_gravity: elastic_axis + 0.5 * s.x_alpha,
            mass_per_length_kg_m: m,
            inertia_per_length_kg_m: i,
            ei_n_m2: omega_h * omega_h * c.c3 * m * (l * l) * (l * l) / c.c1,
            gj_n_m2: omega_alpha * omega_alpha * c.c4 * i * l * l / c.c2,
            air_density_kg_m3,
        })
    }
}

/// Lift-curve slope C_Lα used in the loads (MODEL.md §3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LiftSlope {
    /// Thin-aerofoil theory, 2π (TOML `"2pi"`).
    TwoPi,
    /// Swept Helmbold slope from the section slope and aspect ratio (TOML `"3d"`).
    ThreeD,
    /// A given slope per radian.
    Value(f64),
}

/// Wagner function coefficients, R. T. Jones: φ(τ) = 1 − ψ₁e^(−ε₁τ) − ψ₂e^(−ε₂τ) (Eq. 6).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct Wagner {
    /// ψ₁.
    pub psi1: f64,
    /// ψ₂.
    pub psi2: f64,
    /// ε₁.
    pub eps1: f64,
    /// ε₂.
    pub eps2: f64,
}

/// Aerodynamic model.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct Aero {
    /// The lift slope used in the equations.
    pub lift_slope: LiftSlope,
    /// Section lift slope C entering the 3-D correction (2π for thin aerofoils).
    pub section_lift_slope: f64,
    /// Unswept aspect ratio AR₀ of the 3-D correction (AR = AR₀ cos²Λ).
    pub aspect_ratio: f64,
    /// Wagner function coefficients.
    pub wagner: Wagner,
}

/// Dimensional reference for reporting speeds in m/s.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Reference {
    /// b·ω_α in m/s (V = U* · b ω_α); `None` reports nondimensional speeds only
    /// (TOML `"none"`).
    pub b_omega_alpha: Option<f64>,
}

/// Initial condition: the pitch angle at τ = 0; every other state starts at zero (Eq. 29).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct Initial {
    /// Initial pitch θ(0) (the tip pitch, φ_α(1) = 1), degrees.
    pub alpha_deg: f64,
}

/// A complete case: wing, aerodynamics, reference and initial condition.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct Case {
    /// Section properties.
    pub section: Section,
    /// Springs.
    pub springs: Springs,
    /// Wing geometry and modes.
    pub wing: Wing,
    /// Aerodynamic model.
    pub aero: Aero,
    /// Dimensional reference.
    pub reference: Reference,
    /// Initial condition.
    pub initial: Initial,
}

/// Names of the built-in cases.
pub const PRESETS: [&str; 5] = ["eken-kaya-2015", "lee-1997", "lee-1997-freeplay", "goland", "hale-patil-2001"];

impl Default for Section {
    /// Paper Table 1.
    fn default() -> Self {
        Self { mu: 37.8, a: -0.2, x_alpha: 0.12, r_alpha: 0.526, omega_ratio: 0.136, zeta_xi: 0.0, zeta_alpha: 0.0 }
    }
}
impl Default for Springs {
    /// Paper Table 1: hardening cubic spring in pitch only.
    fn default() -> Self {
        Self {
            beta_xi: 1.0,
            gamma_xi: 0.0,
            beta_alpha: 1.0,
            gamma_alpha: 3.0,
            pitch: SpringLaw::default(),
            plunge: SpringLaw::default(),
        }
    }
}
impl Default for Wing {
    /// Cantilever modes with the paper's β₁; l/b = 5.6 reproduces Table 2's swept rows.
    fn default() -> Self {
        Self {
            modes: ModeShapes::Cantilever,
            sweep_deg: 0.0,
            span_ratio: 5.6,
            bending_root: BENDING_ROOT_PAPER,
            bending_modes: 1,
            torsion_modes: 1,
            dimensional: None,
        }
    }
}
impl Default for Wagner {
    /// R. T. Jones's approximation.
    fn default() -> Self {
        Self { psi1: 0.165, psi2: 0.335, eps1: 0.0455, eps2: 0.3 }
    }
}
impl Default for Aero {
    /// 3-D corrected slope from 2π with AR₀ = 12.4 (reproduces Table 2's 0° row).
    fn default() -> Self {
        Self {
            lift_slope: LiftSlope::ThreeD,
            section_lift_slope: 2.0 * PI,
            aspect_ratio: 12.4,
            wagner: Wagner::default(),
        }
    }
}
impl Default for Initial {
    fn default() -> Self {
        Self { alpha_deg: 1.0 }
    }
}
impl Default for Case {
    /// The `eken-kaya-2015` case.
    fn default() -> Self {
        Self::eken_kaya_2015()
    }
}

impl Case {
    /// `eken-kaya-2015`: paper Table 1 at Λ = 0, 3-D lift slope, b ω_α = 28.1587 m/s.
    ///
    /// ```
    /// use sweptwing_core::Case;
    ///
    /// let case = Case::eken_kaya_2015();
    /// assert_eq!(case.wing.sweep_deg, 0.0);
    /// // Its free-stream speeds in m/s: U = U* b ω_α.
    /// assert!((case.velocity_m_s(1.0).unwrap() - 28.1587).abs() < 1e-12);
    /// ```
    pub fn eken_kaya_2015() -> Self {
        Self {
            section: Section::default(),
            springs: Springs::default(),
            wing: Wing::default(),
            aero: Aero::default(),
            reference: Reference { b_omega_alpha: Some(28.1587) },
            initial: Initial::default(),
        }
    }

    /// `lee-1997`: the classic 2-D section of Lee, Gong & Wong (1997) with γ_α = 80.
    pub fn lee_1997() -> Self {
        Self {
            section: Section {
                mu: 100.0,
                a: -0.5,
                x_alpha: 0.25,
                r_alpha: 0.5,
                omega_ratio: 0.2,
                zeta_xi: 0.0,
                zeta_alpha: 0.0,
            },
            springs: Springs { gamma_alpha: 80.0, ..Springs::default() },
            wing: Wing { modes: ModeShapes::Section, sweep_deg: 0.0, ..Wing::default() },
            aero: Aero { lift_slope: LiftSlope::TwoPi, ..Aero::default() },
            reference: Reference { b_omega_alpha: None },
            initial: Initial::default(),
        }
    }

    /// `lee-1997-freeplay`: the `lee-1997` section with a linear outer spring and pitch freeplay
    /// from −0.25° to +0.25° (Price, Alighanbari & Lee 1995; Conner et al. 1997), α(0) = 1°.
    pub fn lee_1997_freeplay() -> Self {
        let mut case = Self::lee_1997();
        case.springs.gamma_alpha = 0.0;
        case.springs.pitch = SpringLaw::freeplay(FREEPLAY_GAP_DEG);
        case
    }

    /// A linear cantilever of given SI properties: 2π strip theory, exact bending root, linear
    /// springs (β = 1, γ = 0), no damping, unswept; the 3-D correction's AR₀ is set to l/b.
    fn dimensional_linear(d: Dimensional) -> Self {
        let mut case = Self {
            section: Section { zeta_xi: 0.0, zeta_alpha: 0.0, ..Section::default() },
            springs: Springs { gamma_alpha: 0.0, gamma_xi: 0.0, ..Springs::default() },
            wing: Wing { bending_root: BENDING_ROOT_EXACT, dimensional: Some(d), ..Wing::default() },
            aero: Aero { lift_slope: LiftSlope::TwoPi, ..Aero::default() },
            reference: Reference::default(),
            initial: Initial::default(),
        };
        case.rederive();
        case.aero.aspect_ratio = case.wing.span_ratio;
        case
    }

    /// `goland`: the Goland wing (Goland 1945), semi-span 6.096 m, chord 1.8288 m, elastic axis
    /// at 33 % and centre of gravity at 43 % of the chord, 35.71 kg/m, 8.64 kg·m about the
    /// elastic axis, EI 9.77·10⁶ N·m², GJ 0.99·10⁶ N·m², sea-level air; linear, 2π strip theory.
    pub fn goland() -> Self {
        Self::dimensional_linear(Dimensional {
            semi_span_m: 6.096,
            chord_m: 1.8288,
            elastic_axis: 0.33,
            centre_of_gravity: 0.43,
            mass_per_length_kg_m: 35.71,
            inertia_per_length_kg_m: 8.64,
            ei_n_m2: 9.77e6,
            gj_n_m2: 0.99e6,
            air_density_kg_m3: 1.225,
        })
    }

    /// `hale-patil-2001`: the HALE wing of Patil, Hodges & Cesnik (2001), semi-span 16 m, chord
    /// 1 m, elastic axis and centre of gravity at mid-chord, 0.75 kg/m, 0.1 kg·m, EI 2·10⁴ N·m²,
    /// GJ 10⁴ N·m², air at 20 km (0.0889 kg/m³); linear, 2π strip theory.
    pub fn hale_patil_2001() -> Self {
        Self::dimensional_linear(Dimensional {
            semi_span_m: 16.0,
            chord_m: 1.0,
            elastic_axis: 0.5,
            centre_of_gravity: 0.5,
            mass_per_length_kg_m: 0.75,
            inertia_per_length_kg_m: 0.1,
            ei_n_m2: 2e4,
            gj_n_m2: 1e4,
            air_density_kg_m3: 0.0889,
        })
    }

    /// A built-in case by name (see [`PRESETS`]).
    ///
    /// ```
    /// use sweptwing_core::Case;
    /// use sweptwing_core::case::PRESETS;
    ///
    /// for name in PRESETS {
    ///     let case = Case::preset(name).expect("a preset");
    ///     assert!(case.validate().is_ok(), "{name}");
    /// }
    /// assert_eq!(Case::preset("eken-kaya-2015"), Some(Case::eken_kaya_2015()));
    /// assert_eq!(Case::preset("no-such-wing"), None);
    /// ```
    pub fn preset(name: &str) -> Option<Self> {
        match name {
            "eken-kaya-2015" => Some(Self::eken_kaya_2015()),
            "lee-1997" => Some(Self::lee_1997()),
            "lee-1997-freeplay" => Some(Self::lee_1997_freeplay()),
            "goland" => Some(Self::goland()),
            "hale-patil-2001" => Some(Self::hale_patil_2001()),
            _ => None,
        }
    }

    /// The case expressed dimensionally ([`Dimensional::from_case`]): the same case with a
    /// `[wing.dimensional]` table that determines its section, span ratio and reference.
    pub fn to_dimensional(
        &self,
        chord_m: f64,
        air_density_kg_m3: f64,
        omega_alpha_rad_s: Option<f64>,
    ) -> Result<Self, Error> {
        let mut case = *self;
        case.wing.dimensional = Some(Dimensional::from_case(self, chord_m, air_density_kg_m3, omega_alpha_rad_s)?);
        case.rederive();
        case.validate()?;
        Ok(case)
    }

    /// What the dimensional table determines (`None` without one).
    pub fn derived(&self) -> Option<Derived> {
        self.wing.dimensional.map(|d| d.derive(self.wing.bending_root))
    }

    /// Writes what `[wing.dimensional]` determines into the section, span ratio and reference,
    /// so that every computation reading them sees the dimensional wing. Without the table, or
    /// with section modes (refused by [`Case::validate`]), nothing changes.
    pub fn rederive(&mut self) {
        if self.wing.modes != ModeShapes::Cantilever {
            return;
        }
        if let Some(d) = self.derived() {
            self.section.mu = d.mu;
            self.section.a = d.a;
            self.section.x_alpha = d.x_alpha;
            self.section.r_alpha = d.r_alpha;
            self.section.omega_ratio = d.omega_ratio;
            self.wing.span_ratio = d.span_ratio;
            self.reference.b_omega_alpha = Some(d.b_omega_alpha);
        }
    }

    /// ω_α in rad/s, when the case is dimensional.
    pub fn omega_alpha_rad_s(&self) -> Option<f64> {
        self.derived().map(|d| d.omega_alpha_rad_s)
    }

    /// The angular frequency ω in rad/s of a frequency ratio ω/ω_α, when the case is dimensional.
    pub fn frequency_rad_s(&self, ratio: f64) -> Option<f64> {
        self.omega_alpha_rad_s().map(|w| ratio * w)
    }

    /// The frequency f = ω/(2π) in Hz of a frequency ratio ω/ω_α, when the case is dimensional.
    pub fn frequency_hz(&self, ratio: f64) -> Option<f64> {
        self.frequency_rad_s(ratio).map(|w| w / (2.0 * PI))
    }

    /// Sweep angle Λ in radians.
    pub fn sweep_rad(&self) -> f64 {
        deg2rad(self.wing.sweep_deg)
    }

    /// κ = (b/l) tan Λ, the spanwise-flow parameter of the swept strip (MODEL.md §1).
    pub fn kappa(&self) -> f64 {
        tan(self.sweep_rad()) / self.wing.span_ratio
    }

    /// cos Λ: U_n* = U* cos Λ.
    pub fn cos_sweep(&self) -> f64 {
        cos(self.sweep_rad())
    }

    /// The lift slope C_Lα used in the equations, per radian.
    pub fn lift_slope_value(&self) -> f64 {
        match self.aero.lift_slope {
            LiftSlope::TwoPi => 2.0 * PI,
            LiftSlope::ThreeD => {
                aero::lift_slope_3d(self.aero.section_lift_slope, self.sweep_rad(), self.aero.aspect_ratio)
            }
            LiftSlope::Value(c) => c,
        }
    }

    /// Initial pitch θ(0) in radians.
    pub fn initial_pitch(&self) -> f64 {
        deg2rad(self.initial.alpha_deg)
    }

    /// Checks every field against its physical range (see the `MIN_`/`MAX_` constants of this
    /// module); the error names the field. Within the ranges every coefficient of the model is
    /// finite.
    pub fn validate(&self) -> Result<(), Error> {
        use crate::fields::{FIELDS, Kind};
        self.check_dimensional()?;
        for f in FIELDS.iter().filter(|f| !f.is_dimensional()) {
            match f.kind {
                Kind::Number { get, .. } => f.check(get(self))?,
                Kind::LiftSlope => {
                    if let LiftSlope::Value(c) = self.aero.lift_slope {
                        f.check(c)?;
                    }
                }
                Kind::Reference => {
                    if let Some(v) = self.reference.b_omega_alpha {
                        f.check(v)?;
                    }
                }
                Kind::Choice { .. } => {}
                Kind::Count { get, .. } => f.check(f64::from(get(self)))?,
            }
        }
        if self.wing.modes == ModeShapes::Section && (self.wing.bending_modes > 1 || self.wing.torsion_modes > 1) {
            let (key, n) = if self.wing.bending_modes > 1 {
                ("wing.bending_modes", self.wing.bending_modes)
            } else {
                ("wing.torsion_modes", self.wing.torsion_modes)
            };
            return Err(invalid(
                key,
                f64::from(n),
                "must be 1 with modes = \"section\" (a typical section has one mode of each)",
            ));
        }
        // Rules between fields.
        self.check_spring_laws()?;
        let wg = &self.aero.wagner;
        if wg.psi1 + wg.psi2 >= 1.0 {
            return Err(invalid("aero.wagner.psi2", wg.psi2, "psi1 + psi2 must be < 1 (phi(0) > 0)"));
        }
        if wg.eps1 == wg.eps2 {
            return Err(invalid("aero.wagner.eps2", wg.eps2, "must differ from eps1"));
        }
        self.check_mass_matrix(&ModalConstants::new(self))
    }

    /// The dimensional table: each input within its range, a positive pitch inertia about the
    /// centre of gravity, every derived value within its section range (naming the input most
    /// directly responsible), and the stored section, span ratio and reference equal to the
    /// derived ones.
    fn check_dimensional(&self) -> Result<(), Error> {
        use crate::fields::{FIELDS, field};
        let Some(dim) = self.wing.dimensional else { return Ok(()) };
        if self.wing.modes != ModeShapes::Cantilever {
            return Err(Error::CaseRule { field: "wing.modes", rule: DIMENSIONAL_MODES_RULE });
        }
        for f in FIELDS.iter().filter(|f| f.is_dimensional()) {
            if let crate::fields::Kind::Number { get, .. } = f.kind {
                f.check(get(self))?;
            }
        }
        let offset = (dim.centre_of_gravity - dim.elastic_axis) * dim.chord_m;
        let about_cg = dim.mass_per_length_kg_m * offset * offset;
        if dim.inertia_per_length_kg_m <= about_cg {
            return Err(invalid(
                "wing.dimensional.inertia_per_length_kg_m",
                dim.inertia_per_length_kg_m,
                "must exceed m (x_cg - x_ea)^2 c^2 (a positive pitch inertia about the centre of gravity)",
            ));
        }
        let d = dim.derive(self.wing.bending_root);
        let derived = [
            ("wing.span_ratio", "wing.dimensional.semi_span_m", d.span_ratio, self.wing.span_ratio),
            ("section.mu", "wing.dimensional.mass_per_length_kg_m", d.mu, self.section.mu),
            ("section.a", "wing.dimensional.elastic_axis", d.a, self.section.a),
            ("section.x_alpha", "wing.dimensional.centre_of_gravity", d.x_alpha, self.section.x_alpha),
            ("section.r_alpha", "wing.dimensional.inertia_per_length_kg_m", d.r_alpha, self.section.r_alpha),
            ("section.omega_ratio", "wing.dimensional.ei_n_m2", d.omega_ratio, self.section.omega_ratio),
        ];
        for (key, from, value, _) in derived {
            let f = field(key).expect("the determined keys are fields");
            if let Err(Error::InvalidField { field, value, allowed }) = f.check(value) {
                return Err(Error::DerivedField { from, field, value, allowed });
            }
        }
        if !(d.b_omega_alpha.is_finite() && d.b_omega_alpha > 0.0 && d.b_omega_alpha <= MAX_REFERENCE_SPEED) {
            return Err(Error::DerivedField {
                from: "wing.dimensional.gj_n_m2",
                field: "reference.b_omega_alpha",
                value: d.b_omega_alpha,
                allowed: "must be within 0 < b_omega_alpha <= 1e4 m/s",
            });
        }
        for (key, _, value, stored) in derived {
            if value != stored {
                return Err(Error::CaseRule { field: key, rule: DETERMINED_RULE });
            }
        }
        if self.reference.b_omega_alpha != Some(d.b_omega_alpha) {
            return Err(Error::CaseRule { field: "reference.b_omega_alpha", rule: DETERMINED_RULE });
        }
        Ok(())
    }

    /// A law's parameters belong to its kind, and a piecewise law replaces the cubic term of its
    /// degree of freedom (whose γ must then be 0).
    fn check_spring_laws(&self) -> Result<(), Error> {
        let sp = &self.springs;
        let dofs = [
            (
                &sp.pitch,
                "must be 0 with [springs.pitch] kind = \"piecewise\" (the piecewise law replaces the cubic term)",
                ("springs.gamma_alpha", sp.gamma_alpha),
                [
                    "springs.pitch.gamma5",
                    "springs.pitch.gap_start_deg",
                    "springs.pitch.gap_width_deg",
                    "springs.pitch.inner_ratio",
                    "springs.pitch.preload_deg",
                ],
            ),
            (
                &sp.plunge,
                "must be 0 with [springs.plunge] kind = \"piecewise\" (the piecewise law replaces the cubic term)",
                ("springs.gamma_xi", sp.gamma_xi),
                [
                    "springs.plunge.gamma5",
                    "springs.plunge.gap_start",
                    "springs.plunge.gap_width",
                    "springs.plunge.inner_ratio",
                    "springs.plunge.preload",
                ],
            ),
        ];
        for (law, contradiction, (gamma_key, gamma), keys) in dofs {
            let values = [law.gamma5, law.gap_start, law.gap_width, law.inner_ratio, law.preload];
            if law.kind != SpringKind::Polynomial && values[0] != 0.0 {
                return Err(invalid(keys[0], values[0], "applies only with kind = \"polynomial\""));
            }
            if law.kind != SpringKind::Piecewise {
                if let Some(i) = (1..5).find(|&i| values[i] != 0.0) {
                    return Err(invalid(keys[i], values[i], "applies only with kind = \"piecewise\""));
                }
            } else if gamma != 0.0 {
                return Err(invalid(gamma_key, gamma, contradiction));
            }
        }
        Ok(())
    }

    /// The symmetric structural mass matrix [[c3, c5 x_α], [c5 x_α, c4 r_α²]] (per m b² l) and
    /// its aerodynamically augmented form must be positive definite.
    pub(crate) fn check_mass_matrix(&self, c: &ModalConstants) -> Result<(), Error> {
        let s = &self.section;
        let structural = c.c3 * c.c4 * s.r_alpha * s.r_alpha - c.c5 * c.c5 * s.x_alpha * s.x_alpha;
        if c.c3 <= 0.0 || structural.partial_cmp(&0.0) != Some(core::cmp::Ordering::Greater) {
            return Err(Error::MassMatrixNotPositiveDefinite { determinant: structural });
        }
        let nh = self.lift_slope_value() / (2.0 * PI * s.mu);
        let m11 = c.c3 * (1.0 + nh);
        let m12 = c.c5 * (s.x_alpha - nh * s.a);
        let m22 = c.c4 * (s.r_alpha * s.r_alpha + nh * (0.125 + s.a * s.a));
        let total = m11 * m22 - m12 * m12;
        if total.partial_cmp(&0.0) != Some(core::cmp::Ordering::Greater) {
            return Err(Error::MassMatrixNotPositiveDefinite { determinant: total });
        }
        Ok(())
    }

    /// Sets a numeric field by its TOML key (`section.mu`, `wing.sweep_deg`, ...) or its
    /// keyword (`mu`, `sweep_deg`, ...; see [`crate::fields::FIELDS`]) for parameter sweeps.
    /// `aero.lift_slope` takes a number per radian. The value is not validated here:
    /// [`Case::validate`] does that.
    pub fn set(&mut self, field: &str, value: f64) -> Result<(), Error> {
        use crate::fields::Kind;
        let f = crate::fields::field(field).ok_or(Error::UnknownField { field: "case" })?;
        self.check_access(f)?;
        match f.kind {
            Kind::Number { set, .. } => set(self, value),
            Kind::LiftSlope => self.aero.lift_slope = LiftSlope::Value(value),
            Kind::Count { set, .. } => {
                if !(libm::trunc(value) == value && (0.0..=f64::from(u8::MAX)).contains(&value)) {
                    return Err(Error::InvalidField { field: f.key, value, allowed: "must be a whole number" });
                }
                set(self, value as u8)
            }
            _ => return Err(Error::UnknownField { field: "case" }),
        }
        self.rederive();
        Ok(())
    }

    /// Whether a field can be set on this case: a dimensional field needs the table, and a
    /// field the table determines cannot be set beside it.
    pub fn check_access(&self, f: &crate::fields::Field) -> Result<(), Error> {
        if f.is_dimensional() && self.wing.dimensional.is_none() {
            return Err(Error::CaseRule { field: f.key, rule: NEEDS_DIMENSIONAL_RULE });
        }
        if self.wing.dimensional.is_some() && DETERMINED_BY_DIMENSIONAL.contains(&f.key) {
            return Err(Error::CaseRule { field: f.key, rule: DETERMINED_RULE });
        }
        Ok(())
    }

    /// A numeric field's value by TOML key or keyword (`aero.lift_slope`: the slope in use); a
    /// dimensional field needs the table.
    pub fn get(&self, field: &str) -> Result<f64, Error> {
        use crate::fields::Kind;
        let f = crate::fields::field(field).ok_or(Error::UnknownField { field: "case" })?;
        if f.is_dimensional() && self.wing.dimensional.is_none() {
            return Err(Error::CaseRule { field: f.key, rule: NEEDS_DIMENSIONAL_RULE });
        }
        match f.kind {
            Kind::Number { get, .. } => Ok(get(self)),
            Kind::LiftSlope => Ok(self.lift_slope_value()),
            Kind::Count { get, .. } => Ok(f64::from(get(self))),
            _ => Err(Error::UnknownField { field: "case" }),
        }
    }

    /// Dimensional speed in m/s for a free-stream U*, when the case has a reference.
    pub fn velocity_m_s(&self, speed: f64) -> Option<f64> {
        self.reference.b_omega_alpha.map(|r| speed * r)
    }
}

fn invalid(field: &'static str, value: f64, allowed: &'static str) -> Error {
    Error::InvalidField { field, value, allowed }
}
impl core::str::FromStr for LiftSlope {
    type Err = Error;
    /// `2pi`, `3d` or a positive number per radian.
    fn from_str(s: &str) -> Result<Self, Error> {
        match s.trim() {
            "2pi" => Ok(Self::TwoPi),
            "3d" => Ok(Self::ThreeD),
            t => match t.parse::<f64>() {
                Ok(v) if v.is_finite() && v > 0.0 => Ok(Self::Value(v)),
                Ok(v) => Err(invalid("aero.lift_slope", v, "must be 2pi, 3d or a finite number > 0")),
                Err(_) => Err(invalid("aero.lift_slope", f64::NAN, "must be 2pi, 3d or a finite number > 0")),
            },
        }
    }
}

impl core::fmt::Display for LiftSlope {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::TwoPi => f.write_str("2pi"),
            Self::ThreeD => f.write_str("3d"),
            Self::Value(v) => write!(f, "{v}"),
        }
    }
}

impl ModeShapes {
    /// The TOML spelling.
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::Cantilever => "cantilever",
            Self::Section => "section",
        }
    }
}

impl core::fmt::Display for ModeShapes {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(feature = "serde")]
mod serde_impls {
    //! `lift_slope` is `"2pi"`, `"3d"` or a number; `b_omega_alpha` a number or `"none"`.
    use super::{LiftSlope, Reference, SpringKind, SpringLaw};
    use core::fmt;
    use serde::de::{self, Deserializer, MapAccess, Visitor};
    use serde::ser::{SerializeStruct, Serializer};
    use serde::{Deserialize, Serialize};

    impl Serialize for LiftSlope {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            match self {
                LiftSlope::TwoPi => s.serialize_str("2pi"),
                LiftSlope::ThreeD => s.serialize_str("3d"),
                LiftSlope::Value(v) => s.serialize_f64(*v),
            }
        }
    }

    struct LiftSlopeVisitor;
    impl Visitor<'_> for LiftSlopeVisitor {
        type Value = LiftSlope;
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("\"2pi\", \"3d\" or a number")
        }
        fn visit_str<E: de::Error>(self, v: &str) -> Result<LiftSlope, E> {
            match v {
                "2pi" => Ok(LiftSlope::TwoPi),
                "3d" => Ok(LiftSlope::ThreeD),
                _ => Err(E::invalid_value(de::Unexpected::Str(v), &self)),
            }
        }
        fn visit_f64<E: de::Error>(self, v: f64) -> Result<LiftSlope, E> {
            Ok(LiftSlope::Value(v))
        }
        fn visit_i64<E: de::Error>(self, v: i64) -> Result<LiftSlope, E> {
            Ok(LiftSlope::Value(v as f64))
        }
        fn visit_u64<E: de::Error>(self, v: u64) -> Result<LiftSlope, E> {
            Ok(LiftSlope::Value(v as f64))
        }
    }
    impl<'de> Deserialize<'de> for LiftSlope {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            d.deserialize_any(LiftSlopeVisitor)
        }
    }

    /// Either a number or the word "none".
    struct OptionalSpeed(Option<f64>);
    struct OptionalSpeedVisitor;
    impl Visitor<'_> for OptionalSpeedVisitor {
        type Value = OptionalSpeed;
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("a speed in m/s or \"none\"")
        }
        fn visit_str<E: de::Error>(self, v: &str) -> Result<OptionalSpeed, E> {
            if v == "none" { Ok(OptionalSpeed(None)) } else { Err(E::invalid_value(de::Unexpected::Str(v), &self)) }
        }
        fn visit_f64<E: de::Error>(self, v: f64) -> Result<OptionalSpeed, E> {
            Ok(OptionalSpeed(Some(v)))
        }
        fn visit_i64<E: de::Error>(self, v: i64) -> Result<OptionalSpeed, E> {
            Ok(OptionalSpeed(Some(v as f64)))
        }
        fn visit_u64<E: de::Error>(self, v: u64) -> Result<OptionalSpeed, E> {
            Ok(OptionalSpeed(Some(v as f64)))
        }
    }
    impl<'de> Deserialize<'de> for OptionalSpeed {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            d.deserialize_any(OptionalSpeedVisitor)
        }
    }

    impl Serialize for Reference {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let mut st = s.serialize_struct("Reference", 1)?;
            match self.b_omega_alpha {
                Some(v) => st.serialize_field("b_omega_alpha", &v)?,
                None => st.serialize_field("b_omega_alpha", "none")?,
            }
            st.end()
        }
    }

    #[derive(Deserialize)]
    #[serde(field_identifier, rename_all = "snake_case")]
    enum Field {
        BOmegaAlpha,
    }

    struct ReferenceVisitor;
    impl<'de> Visitor<'de> for ReferenceVisitor {
        type Value = Reference;
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("a [reference] table with b_omega_alpha")
        }
        fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Reference, A::Error> {
            let mut out = Reference::default_for_files();
            while let Some(Field::BOmegaAlpha) = map.next_key::<Field>()? {
                out.b_omega_alpha = map.next_value::<OptionalSpeed>()?.0;
            }
            Ok(out)
        }
    }
    impl<'de> Deserialize<'de> for Reference {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            d.deserialize_struct("Reference", &["b_omega_alpha"], ReferenceVisitor)
        }
    }

    /// `[springs]` as written in a file: the cubic keys and the optional law sub-tables.
    #[derive(Serialize, Deserialize)]
    #[serde(default, deny_unknown_fields)]
    pub(super) struct SpringsToml {
        beta_xi: f64,
        gamma_xi: f64,
        beta_alpha: f64,
        gamma_alpha: f64,
        #[serde(skip_serializing_if = "Option::is_none")]
        pitch: Option<PitchToml>,
        #[serde(skip_serializing_if = "Option::is_none")]
        plunge: Option<PlungeToml>,
    }

    impl Default for SpringsToml {
        fn default() -> Self {
            super::Springs::default().into()
        }
    }

    /// `[springs.pitch]`: lengths in degrees. Keys a kind does not use may be omitted; given
    /// with a value other than 0 they are refused by `Case::validate`, naming the key.
    #[derive(Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub(super) struct PitchToml {
        kind: SpringKind,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        gamma5: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        gap_start_deg: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        gap_width_deg: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        inner_ratio: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        preload_deg: Option<f64>,
    }

    /// `[springs.plunge]`: lengths in semichords.
    #[derive(Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub(super) struct PlungeToml {
        kind: SpringKind,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        gamma5: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        gap_start: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        gap_width: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        inner_ratio: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        preload: Option<f64>,
    }

    /// A law from a sub-table's values: an omitted gap start centres the gap on zero.
    fn law_of(
        kind: SpringKind,
        gamma5: Option<f64>,
        start: Option<f64>,
        width: Option<f64>,
        inner: Option<f64>,
        preload: Option<f64>,
    ) -> SpringLaw {
        let gap_width = width.unwrap_or(0.0);
        SpringLaw {
            kind,
            gamma5: gamma5.unwrap_or(0.0),
            gap_start: start.unwrap_or(if kind == SpringKind::Piecewise { -0.5 * gap_width } else { 0.0 }),
            gap_width,
            inner_ratio: inner.unwrap_or(0.0),
            preload: preload.unwrap_or(0.0),
        }
    }

    /// The keys of a law that a file states: those its kind uses (and any other one set).
    fn stated(l: &SpringLaw) -> [Option<f64>; 5] {
        let poly = l.kind == SpringKind::Polynomial;
        let pw = l.kind == SpringKind::Piecewise;
        let keep = |used: bool, v: f64| if used || v != 0.0 { Some(v) } else { None };
        [
            keep(poly, l.gamma5),
            keep(pw, l.gap_start),
            keep(pw, l.gap_width),
            keep(pw, l.inner_ratio),
            keep(pw, l.preload),
        ]
    }

    impl From<SpringsToml> for super::Springs {
        fn from(t: SpringsToml) -> Self {
            let pitch = t.pitch.map_or_else(SpringLaw::default, |p| {
                law_of(p.kind, p.gamma5, p.gap_start_deg, p.gap_width_deg, p.inner_ratio, p.preload_deg)
            });
            let plunge = t.plunge.map_or_else(SpringLaw::default, |p| {
                law_of(p.kind, p.gamma5, p.gap_start, p.gap_width, p.inner_ratio, p.preload)
            });
            Self {
                beta_xi: t.beta_xi,
                gamma_xi: t.gamma_xi,
                beta_alpha: t.beta_alpha,
                gamma_alpha: t.gamma_alpha,
                pitch,
                plunge,
            }
        }
    }

    impl From<super::Springs> for SpringsToml {
        fn from(s: super::Springs) -> Self {
            let pitch = (s.pitch != SpringLaw::default()).then(|| {
                let [gamma5, gap_start_deg, gap_width_deg, inner_ratio, preload_deg] = stated(&s.pitch);
                PitchToml { kind: s.pitch.kind, gamma5, gap_start_deg, gap_width_deg, inner_ratio, preload_deg }
            });
            let plunge = (s.plunge != SpringLaw::default()).then(|| {
                let [gamma5, gap_start, gap_width, inner_ratio, preload] = stated(&s.plunge);
                PlungeToml { kind: s.plunge.kind, gamma5, gap_start, gap_width, inner_ratio, preload }
            });
            Self {
                beta_xi: s.beta_xi,
                gamma_xi: s.gamma_xi,
                beta_alpha: s.beta_alpha,
                gamma_alpha: s.gamma_alpha,
                pitch,
                plunge,
            }
        }
    }

    /// `[wing.dimensional]` as read: every key is required, and a missing one is named.
    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    pub(super) struct DimensionalToml {
        semi_span_m: Option<f64>,
        chord_m: Option<f64>,
        elastic_axis: Option<f64>,
        centre_of_gravity: Option<f64>,
        mass_per_length_kg_m: Option<f64>,
        inertia_per_length_kg_m: Option<f64>,
        ei_n_m2: Option<f64>,
        gj_n_m2: Option<f64>,
        air_density_kg_m3: Option<f64>,
    }

    /// A missing key of `[wing.dimensional]`.
    pub(super) struct Missing(&'static str);
    impl fmt::Display for Missing {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "wing.dimensional.{}: missing (all nine keys of [wing.dimensional] are required)", self.0)
        }
    }

    impl TryFrom<DimensionalToml> for super::Dimensional {
        type Error = Missing;
        fn try_from(t: DimensionalToml) -> Result<Self, Missing> {
            let need = |v: Option<f64>, name: &'static str| v.ok_or(Missing(name));
            Ok(Self {
                semi_span_m: need(t.semi_span_m, "semi_span_m")?,
                chord_m: need(t.chord_m, "chord_m")?,
                elastic_axis: need(t.elastic_axis, "elastic_axis")?,
                centre_of_gravity: need(t.centre_of_gravity, "centre_of_gravity")?,
                mass_per_length_kg_m: need(t.mass_per_length_kg_m, "mass_per_length_kg_m")?,
                inertia_per_length_kg_m: need(t.inertia_per_length_kg_m, "inertia_per_length_kg_m")?,
                ei_n_m2: need(t.ei_n_m2, "ei_n_m2")?,
                gj_n_m2: need(t.gj_n_m2, "gj_n_m2")?,
                air_density_kg_m3: need(t.air_density_kg_m3, "air_density_kg_m3")?,
            })
        }
    }

    impl Reference {
        /// The `eken-kaya-2015` reference, which omitted keys take.
        fn default_for_files() -> Self {
            super::Case::eken_kaya_2015().reference
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Aeroelastic;

    /// Every numeric field at every extreme either validates, and then the model's coefficients
    /// and linear matrix are finite at speeds across the range, or is refused naming that field
    /// (never a mass-matrix error with determinant NaN).
    #[test]
    fn every_field_at_an_extreme_is_finite_or_named() {
        let extremes = [1e308, -1e308, 1e-308, -1e-308, 0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
        let mut swept = Case::eken_kaya_2015();
        swept.wing.sweep_deg = 45.0;
        for base in [Case::eken_kaya_2015(), swept, Case::lee_1997(), Case::goland(), Case::hale_patil_2001()] {
            for field in crate::fields::numeric_keys() {
                let f = crate::fields::field(field).unwrap();
                let dimensional = base.wing.dimensional.is_some();
                for v in extremes {
                    let mut c = base;
                    // A dimensional key needs the table; a key the table determines is not set.
                    let refused =
                        if dimensional { DETERMINED_BY_DIMENSIONAL.contains(&field) } else { f.is_dimensional() };
                    if refused {
                        let e = c.set(field, v).unwrap_err();
                        assert!(matches!(e, Error::CaseRule { field: k, .. } if k == field), "{field}: {e}");
                        continue;
                    }
                    c.set(field, v).unwrap();
                    match Aeroelastic::new(&c) {
                        Ok(sys) => {
                            assert!(sys.lift_slope().is_finite(), "{field} = {v}");
                            for u in [0.05, 1.0, 10.0, 100.0] {
                                let m = sys.at_speed(u).unwrap();
                                let co = m.coefficients;
                                let all = co.a.iter().chain(&co.b).chain(&co.a12).chain(&co.b12);
                                assert!(all.clone().all(|x| x.is_finite()), "{field} = {v}, U* = {u}: {co:?}");
                                assert!(m.linear_matrix().iter().all(|x| x.is_finite()), "{field} = {v}, U* = {u}");
                            }
                        }
                        // Another input's inertia bound (a c.g. moved aft of a tight inertia).
                        Err(Error::InvalidField { field: "wing.dimensional.inertia_per_length_kg_m", .. })
                            if dimensional => {}
                        Err(Error::InvalidField { field: f, .. }) => assert_eq!(f, field, "{field} = {v}"),
                        // A dimensional input whose derived value leaves its range names itself.
                        Err(Error::DerivedField { from, .. }) if dimensional => {
                            assert!(from.starts_with("wing.dimensional."), "{field} = {v}: {from}")
                        }
                        Err(e) => panic!("{field} = {v}: {e}"),
                    }
                }
            }
        }
    }

    /// The bounds the messages state are the constants.
    #[test]
    fn messages_state_the_bounds() {
        let cases: [(&str, f64, f64); 9] = [
            ("section.mu", 1e308, MAX_MASS_RATIO),
            ("section.r_alpha", 1e308, MAX_RADIUS_OF_GYRATION),
            ("section.omega_ratio", 1e308, MAX_FREQUENCY_RATIO),
            ("springs.gamma_alpha", 1e308, MAX_CUBIC_STIFFNESS),
            ("wing.span_ratio", 1e308, MAX_SPAN_RATIO),
            ("wing.bending_root", 1e308, MAX_BENDING_ROOT),
            ("aero.section_lift_slope", 1e308, MAX_LIFT_SLOPE),
            ("aero.aspect_ratio", 1e308, MAX_ASPECT_RATIO),
            ("aero.wagner.eps1", 1e308, MAX_WAGNER_RATE),
        ];
        for (field, v, bound) in cases {
            let mut c = Case::eken_kaya_2015();
            c.set(field, v).unwrap();
            let msg = c.validate().unwrap_err().to_string();
            assert!(msg.starts_with(&format!("{field} = 1e308: must be")), "{msg}");
            // The number after "<=", with "pi" read as π.
            let after = msg.rsplit("<= ").next().unwrap();
            let word: Vec<&str> = after.split(' ').take(2).collect();
            let stated = match word[..] {
                [n, "pi", ..] => n.parse::<f64>().unwrap() * PI,
                [n, ..] => n.trim_end_matches(',').parse::<f64>().unwrap(),
                _ => unreachable!(),
            };
            assert_eq!(stated, bound, "{msg}");
        }
        let mut c = Case::eken_kaya_2015();
        c.reference.b_omega_alpha = Some(1e308);
        assert!(c.validate().unwrap_err().to_string().contains("<= 1e4 m/s"));
        assert_eq!(MAX_REFERENCE_SPEED, 1e4);
    }
}
