//! Cases: the wing plus everything a computation needs (MODEL.md §5).
//!
//! A [`Case`] groups the section properties, the springs, the wing geometry, the aerodynamic
//! model, an optional dimensional reference and the initial condition. Its tables and keys are
//! those of the TOML case files (`[section]`, `[springs]`, `[wing]`, `[aero]`, `[reference]`,
//! `[initial]`); `Default` is the `eken-kaya-2015` case, so a file only states what differs.

use crate::aero;
use crate::error::Error;
use crate::math::{cos, deg2rad, tan};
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
}

#[cfg(feature = "serde")]
fn is_one(n: &u8) -> bool {
    *n == 1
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
pub const PRESETS: [&str; 3] = ["eken-kaya-2015", "lee-1997", "lee-1997-freeplay"];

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

    /// A built-in case by name (see [`PRESETS`]).
    pub fn preset(name: &str) -> Option<Self> {
        match name {
            "eken-kaya-2015" => Some(Self::eken_kaya_2015()),
            "lee-1997" => Some(Self::lee_1997()),
            "lee-1997-freeplay" => Some(Self::lee_1997_freeplay()),
            _ => None,
        }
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
        for f in &FIELDS {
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
        match crate::fields::field(field).map(|f| f.kind) {
            Some(Kind::Number { set, .. }) => set(self, value),
            Some(Kind::LiftSlope) => self.aero.lift_slope = LiftSlope::Value(value),
            Some(Kind::Count { set, .. }) => {
                if !(libm::trunc(value) == value && (0.0..=f64::from(u8::MAX)).contains(&value)) {
                    let f = crate::fields::field(field).expect("the field was found");
                    return Err(Error::InvalidField { field: f.key, value, allowed: "must be a whole number" });
                }
                set(self, value as u8)
            }
            _ => return Err(Error::UnknownField { field: "case" }),
        }
        Ok(())
    }

    /// A numeric field's value by TOML key or keyword (`aero.lift_slope`: the slope in use).
    pub fn get(&self, field: &str) -> Result<f64, Error> {
        use crate::fields::Kind;
        match crate::fields::field(field).map(|f| f.kind) {
            Some(Kind::Number { get, .. }) => Ok(get(self)),
            Some(Kind::LiftSlope) => Ok(self.lift_slope_value()),
            Some(Kind::Count { get, .. }) => Ok(f64::from(get(self))),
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
        for base in [Case::eken_kaya_2015(), swept, Case::lee_1997()] {
            for field in crate::fields::numeric_keys() {
                for v in extremes {
                    let mut c = base;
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
                        Err(Error::InvalidField { field: f, .. }) => assert_eq!(f, field, "{field} = {v}"),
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
