//! Equations of motion: the coefficients A1..A12, B1..B12, the 8-state right-hand side and the
//! linear matrix J(U_n*) (MODEL.md §4, paper Eqs. 21-28).
//!
//! With qh = C/(πμ), qa = C/(πμr_α²), nh = C/(2πμ), na = C/(2πμr_α²), p = ½ − a, P = ½ + a,
//! κ = (b/l) tan Λ, φ₀ = 1 − ψ₁ − ψ₂ and S = ψ₁ε₁ + ψ₂ε₂, the projected equations are
//!
//! ```text
//! A1 ξ″ + A2 θ″ + A3 ξ′ + A4 θ′ + A5 ξ + A6 θ + A7 w1 + A8 w2 + A9 w3 + A10 w4 + A11 G_ξ(ξ)
//!     = (A12ξ ξ(0) + A12θ θ(0)) φ′(τ)
//! B1 ξ″ + B2 θ″ + B3 ξ′ + B4 θ′ + B5 ξ + B6 θ + B7 w1 + B8 w2 + B9 w3 + B10 w4 + B11 G_α(θ)
//!     = (B12ξ ξ(0) + B12θ θ(0)) φ′(τ)
//! ```
//!
//! with w1,2 = ∫₀^τ e^(−ε₁,₂(τ−σ)) θ dσ and w3,4 the same with ξ. In first-order form
//! X = [ξ, ξ′, θ, θ′, w1, w2, w3, w4] (Eq. 27) and X′ = F(X, τ) (Eq. 28).

use crate::case::Case;
use crate::error::Error;
use crate::modes::ModalConstants;
use crate::restoring::{ABOVE, BELOW, INSIDE, Law, Region, region_of};
use core::f64::consts::PI;
use nalgebra::SMatrix;
use num_complex::Complex64;

/// The 8-state vector X = [ξ, ξ′, θ, θ′, w1, w2, w3, w4] (paper Eq. 27).
pub type State = [f64; STATE_DIM];

/// Components of the state: ξ, ξ′, θ, θ′ and the four Wagner lag states (see [`idx`]).
pub const STATE_DIM: usize = 8;

/// The linear matrix J(U_n*) of X′ = J X (cubic terms and forcing dropped).
pub type LinearMatrix = SMatrix<f64, 8, 8>;

/// Indices into [`State`].
pub mod idx {
    /// Plunge ξ = h/b.
    pub const XI: usize = 0;
    /// Plunge rate ξ′.
    pub const XI_RATE: usize = 1;
    /// Pitch θ, radians.
    pub const THETA: usize = 2;
    /// Pitch rate θ′.
    pub const THETA_RATE: usize = 3;
    /// w1 = ∫e^(−ε₁(τ−σ)) θ dσ.
    pub const W1: usize = 4;
    /// w2 = ∫e^(−ε₂(τ−σ)) θ dσ.
    pub const W2: usize = 5;
    /// w3 = ∫e^(−ε₁(τ−σ)) ξ dσ.
    pub const W3: usize = 6;
    /// w4 = ∫e^(−ε₂(τ−σ)) ξ dσ.
    pub const W4: usize = 7;
}

/// The coefficients of the plunge (A) and pitch (B) equations at one normal speed U_n*.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients {
    /// A1..A11 at indices 0..10.
    pub a: [f64; 11],
    /// A12ξ, A12θ: the initial-value forcing of the plunge equation.
    pub a12: [f64; 2],
    /// B1..B11 at indices 0..10.
    pub b: [f64; 11],
    /// B12ξ, B12θ: the initial-value forcing of the pitch equation.
    pub b12: [f64; 2],
}

impl Coefficients {
    /// The table of MODEL.md §4 at normal speed `speed_normal` = U_n*, with lift slope
    /// `lift_slope` = C. The case is assumed valid.
    pub fn new(case: &Case, c: &ModalConstants, lift_slope: f64, speed_normal: f64) -> Self {
        let s = &case.section;
        let w = &case.aero.wagner;
        let (mu, a, xa, ra2) = (s.mu, s.a, s.x_alpha, s.r_alpha * s.r_alpha);
        let k = case.kappa();
        let un = speed_normal;
        let qh = lift_slope / (PI * mu);
        let qa = qh / ra2;
        let nh = 0.5 * qh;
        let na = 0.5 * qa;
        let p = 0.5 - a;
        let pp = 0.5 + a;
        let e2 = 0.125 + a * a;
        let phi0 = w.phi0();
        let sum = w.rate_sum();
        let lags = [(w.psi1, w.eps1), (w.psi2, w.eps2)];

        let mut ca = [0.0; 11];
        ca[0] = c.c3 * (1.0 + nh);
        ca[1] = c.c5 * (xa - nh * a);
        ca[2] = 2.0 * s.zeta_xi * c.c3 * s.omega_ratio / un + qh * phi0 * c.c3 + 2.0 * nh * k * c.c6;
        ca[3] = qh * phi0 * p * c.c5 + nh * (c.c5 - 2.0 * a * k * c.c7);
        ca[4] = qh * (phi0 * k * c.c6 + sum * c.c3) + nh * k * k * c.c8;
        ca[5] = qh * (phi0 * (c.c5 + p * k * c.c7) + sum * p * c.c5) + nh * (k * c.c7 - a * k * k * c.c9);
        for (j, (psi, eps)) in lags.iter().enumerate() {
            ca[6 + j] = qh * psi * eps * (c.c5 + p * k * c.c7 - eps * p * c.c5);
            ca[8 + j] = qh * psi * eps * (k * c.c6 - eps * c.c3);
        }
        ca[10] = c.c3 * (s.omega_ratio / un) * (s.omega_ratio / un);

        let mut cb = [0.0; 11];
        cb[0] = c.c5 * (xa / ra2 - na * a);
        cb[1] = c.c4 * (1.0 + na * e2);
        cb[2] = -qa * pp * phi0 * c.c5 - 2.0 * na * a * k * c.c10;
        cb[3] = 2.0 * s.zeta_alpha * c.c4 / un - qa * pp * phi0 * p * c.c4 + na * (p * c.c4 + 2.0 * e2 * k * c.c11);
        cb[4] = -qa * pp * (phi0 * k * c.c10 + sum * c.c5) - na * a * k * k * c.c12;
        cb[5] = -qa * pp * (phi0 * (c.c4 + p * k * c.c11) + sum * p * c.c4) + na * (p * k * c.c11 + e2 * k * k * c.c13);
        for (j, (psi, eps)) in lags.iter().enumerate() {
            cb[6 + j] = -qa * pp * psi * eps * (c.c4 + p * k * c.c11 - eps * p * c.c4);
            cb[8 + j] = -qa * pp * psi * eps * (k * c.c10 - eps * c.c5);
        }
        cb[10] = c.c4 / (un * un);

        Self { a: ca, a12: [qh * c.c3, qh * p * c.c5], b: cb, b12: [-qa * pp * c.c5, -qa * pp * p * c.c4] }
    }
}

/// A validated case with its speed-independent constants: the modal constants and the lift
/// slope. Build models at given speeds from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aeroelastic {
    case: Case,
    modal: ModalConstants,
    lift_slope: f64,
}

impl Aeroelastic {
    /// Validates the case and computes its modal constants and lift slope. The single-mode model: a case with several modes is refused
    /// ([`Error::SeveralModes`]; [`crate::multimode`] takes it).
    pub fn new(case: &Case) -> Result<Self, Error> {
        case.validate()?;
        if case.wing.bending_modes != 1 || case.wing.torsion_modes != 1 {
            return Err(Error::SeveralModes { bending: case.wing.bending_modes, torsion: case.wing.torsion_modes });
        }
        Ok(Self { case: *case, modal: ModalConstants::new(case), lift_slope: case.lift_slope_value() })
    }

    /// The case.
    pub fn case(&self) -> &Case {
        &self.case
    }

    /// Modal constants c1..c13.
    pub fn modal(&self) -> &ModalConstants {
        &self.modal
    }

    /// The lift slope C used in the loads.
    pub fn lift_slope(&self) -> f64 {
        self.lift_slope
    }

    /// The model at normal speed U_n* (> 0).
    pub fn at_speed_normal(&self, speed_normal: f64) -> Result<Model, Error> {
        if !(speed_normal.is_finite() && speed_normal > 0.0) {
            return Err(Error::InvalidArgument {
                name: "speed",
                value: speed_normal,
                allowed: "must be a finite number > 0",
            });
        }
        Ok(Model::from_coefficients(
            &self.case,
            Coefficients::new(&self.case, &self.modal, self.lift_slope, speed_normal),
            speed_normal,
        ))
    }

    /// The model at free-stream speed U* = U/(b ω_α) (> 0); U_n* = U* cos Λ.
    pub fn at_speed(&self, speed: f64) -> Result<Model, Error> {
        if !(speed.is_finite() && speed > 0.0) {
            return Err(Error::InvalidArgument { name: "speed", value: speed, allowed: "must be a finite number > 0" });
        }
        self.at_speed_normal(speed * self.case.cos_sweep())
    }
}

/// The aeroelastic system at one speed, in first-order form X′ = F(X, τ) (paper Eq. 28):
/// the mass matrix [[A1, A2], [B1, B2]] is inverted once, so that
///
/// ```text
/// ξ″ = r_ξ · X + k_ξξ ξ³ + k_ξθ θ³ + d_ξ(τ),   θ″ = r_θ · X + k_θξ ξ³ + k_θθ θ³ + d_θ(τ)
/// w1′ = θ − ε₁w1,  w2′ = θ − ε₂w2,  w3′ = ξ − ε₁w3,  w4′ = ξ − ε₂w4
/// ```
///
/// where d(τ) = M⁻¹ [A12·x(0); B12·x(0)] φ′(τ) is the initial-value forcing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Model {
    /// The coefficients this model was built from.
    pub coefficients: Coefficients,
    speed_normal: f64,
    rows: [[f64; 8]; 2],
    cubic: [[f64; 2]; 2],
    forcing: [[f64; 2]; 2],
    eps: [f64; 2],
    beta: [f64; 2],
    gamma: [f64; 2],
    omega_ratio: f64,
    wagner: crate::case::Wagner,
    laws: [Law; 2],
    /// M⁻¹ diag(−A11, −B11): accelerations per unit restoring excess e_ξ, e_θ.
    map: [[f64; 2]; 2],
    /// The quintic terms like `cubic` (zero unless a law is polynomial).
    quintic: [[f64; 2]; 2],
    /// Whether `quintic` has a non-zero entry.
    has_quintic: bool,
    /// Whether a law is piecewise (the state space has switching surfaces).
    piecewise: bool,
    /// Per degree of freedom, its piecewise law's (p_r, q_r) by region (zero for smooth laws).
    affine: [[(f64, f64); 3]; 2],
    /// Per degree of freedom, its switching surfaces (±∞ for smooth laws, so that every
    /// coordinate is "inside").
    surfaces: [[f64; 2]; 2],
}

impl Model {
    /// Assembles the first-order form from the coefficients.
    pub fn from_coefficients(case: &Case, co: Coefficients, speed_normal: f64) -> Self {
        let (a, b) = (&co.a, &co.b);
        let sp = &case.springs;
        let det = a[0] * b[1] - a[1] * b[0];
        // Right-hand sides per unit state, in state order [ξ, ξ′, θ, θ′, w1, w2, w3, w4].
        let pa = [-(a[4] + a[10] * sp.beta_xi), -a[2], -a[5], -a[3], -a[6], -a[7], -a[8], -a[9]];
        let pb = [-b[4], -b[2], -(b[5] + b[10] * sp.beta_alpha), -b[3], -b[6], -b[7], -b[8], -b[9]];
        let mut rows = [[0.0; 8]; 2];
        for j in 0..8 {
            rows[0][j] = (b[1] * pa[j] - a[1] * pb[j]) / det;
            rows[1][j] = (-b[0] * pa[j] + a[0] * pb[j]) / det;
        }
        let (ga, gb) = (-a[10] * sp.gamma_xi, -b[10] * sp.gamma_alpha);
        let cubic = [[b[1] * ga / det, -a[1] * gb / det], [-b[0] * ga / det, a[0] * gb / det]];
        let inv = [[b[1] / det, -a[1] / det], [-b[0] / det, a[0] / det]];
        let fa = co.a12;
        let fb = co.b12;
        let forcing = [
            [inv[0][0] * fa[0] + inv[0][1] * fb[0], inv[0][0] * fa[1] + inv[0][1] * fb[1]],
            [inv[1][0] * fa[0] + inv[1][1] * fb[0], inv[1][0] * fa[1] + inv[1][1] * fb[1]],
        ];
        let w = case.aero.wagner;
        let laws = sp.laws();
        let map = [[b[1] * -a[10] / det, -a[1] * -b[10] / det], [-b[0] * -a[10] / det, a[0] * -b[10] / det]];
        let mut quintic = [[0.0; 2]; 2];
        let mut affine = [[(0.0, 0.0); 3]; 2];
        let mut surfaces = [[f64::NEG_INFINITY, f64::INFINITY]; 2];
        for (d, law) in laws.iter().enumerate() {
            match law {
                Law::Polynomial { gamma5, .. } => {
                    for r in 0..2 {
                        quintic[r][d] = map[r][d] * gamma5;
                    }
                }
                Law::Piecewise(p) => {
                    affine[d] = [p.affine(BELOW), p.affine(INSIDE), p.affine(ABOVE)];
                    surfaces[d] = p.surfaces();
                }
                Law::Cubic { .. } => {}
            }
        }
        Self {
            laws,
            map,
            quintic,
            has_quintic: quintic.iter().flatten().any(|&v| v != 0.0),
            piecewise: !sp.smooth(),
            affine,
            surfaces,
            coefficients: co,
            speed_normal,
            rows,
            cubic,
            forcing,
            eps: [w.eps1, w.eps2],
            beta: [sp.beta_xi, sp.beta_alpha],
            gamma: [sp.gamma_xi, sp.gamma_alpha],
            omega_ratio: case.section.omega_ratio,
            wagner: w,
        }
    }

    /// U_n* of this model.
    pub fn speed_normal(&self) -> f64 {
        self.speed_normal
    }

    /// Cubic spring constants (γ_ξ, γ_α).
    pub fn cubic_stiffness(&self) -> [f64; 2] {
        self.gamma
    }

    /// ω̄ = ω_h/ω_α of the case.
    pub fn omega_ratio(&self) -> f64 {
        self.omega_ratio
    }

    /// Wagner lag rates ε₁, ε₂.
    pub fn lag_rates(&self) -> [f64; 2] {
        self.eps
    }

    /// The Wagner coefficients.
    pub fn wagner(&self) -> &crate::case::Wagner {
        &self.wagner
    }

    /// Accelerations (ξ″, θ″) per unit φ′(τ) of the initial-value forcing for a run that starts
    /// at ξ(0) = `xi0`, θ(0) = `theta0` with w1..w4 = 0: M⁻¹ [A12ξ ξ0 + A12θ θ0; B12ξ ξ0 + B12θ θ0].
    pub fn initial_forcing(&self, xi0: f64, theta0: f64) -> [f64; 2] {
        let f = &self.forcing;
        [f[0][0] * xi0 + f[0][1] * theta0, f[1][0] * xi0 + f[1][1] * theta0]
    }

    /// F(X) with the forcing accelerations `drive` = (d_ξ, d_θ) already evaluated at this τ.
    /// Piecewise laws are evaluated in the regions X lies in ([`Model::rhs_in`]).
    #[inline(always)]
    pub fn rhs(&self, x: &State, drive: [f64; 2]) -> State {
        if self.piecewise { self.rhs_in(x, drive, self.regions(x)) } else { self.rhs_smooth(x, drive) }
    }

    /// F(X) with every piecewise law evaluated on the affine piece of the given region, also
    /// where X lies outside it: the smooth extension of one region's vector field, which a
    /// step that locates the switching surfaces integrates ([`crate::integrate`]). For smooth
    /// springs this is [`Model::rhs`].
    #[inline(always)]
    pub fn rhs_in(&self, x: &State, drive: [f64; 2], regions: [Region; 2]) -> State {
        let mut f = self.rhs_smooth(x, drive);
        let e = self.piecewise_excess(x, regions);
        let m = &self.map;
        f[1] += m[0][0] * e[0] + m[0][1] * e[1];
        f[3] += m[1][0] * e[0] + m[1][1] * e[1];
        f
    }

    /// The piecewise laws' excess e = p_r + q_r x per degree of freedom in `regions` (zero for
    /// smooth laws).
    #[inline(always)]
    fn piecewise_excess(&self, x: &State, regions: [Region; 2]) -> [f64; 2] {
        let (xi, th) = (x[idx::XI], x[idx::THETA]);
        let (p0, q0) = self.affine[0][regions[0] as usize];
        let (p1, q1) = self.affine[1][regions[1] as usize];
        [p0 + q0 * xi, p1 + q1 * th]
    }

    /// The regions of ξ and θ relative to their laws' switching surfaces
    /// ([`crate::restoring::INSIDE`] for a smooth law).
    #[inline(always)]
    pub fn regions(&self, x: &State) -> [Region; 2] {
        [region_of(x[idx::XI], self.surfaces[0]), region_of(x[idx::THETA], self.surfaces[1])]
    }

    /// Per degree of freedom, its switching surfaces, ±∞ for a smooth law (whose coordinate is
    /// always [`INSIDE`]).
    #[inline(always)]
    pub fn switching_surfaces(&self) -> &[[f64; 2]; 2] {
        &self.surfaces
    }

    /// Per degree of freedom, its piecewise law's (p_r, q_r) of e = p_r + q_r x by region
    /// (zero for a smooth law).
    #[inline(always)]
    pub fn affine_pieces(&self) -> &[[(f64, f64); 3]; 2] {
        &self.affine
    }

    /// Whether a law is piecewise, so that the state space has switching surfaces.
    #[inline(always)]
    pub fn is_piecewise(&self) -> bool {
        self.piecewise
    }

    /// The switching surfaces of degree of freedom `dof` (0 plunge ξ, 1 pitch θ), in the
    /// state's units; `None` for a smooth law.
    pub fn surfaces(&self, dof: usize) -> Option<[f64; 2]> {
        self.laws[dof].piecewise().map(|p| p.surfaces())
    }

    /// The restoring laws of (plunge ξ, pitch θ), in the state's units.
    pub fn laws(&self) -> &[Law; 2] {
        &self.laws
    }

    /// Coefficients of the quintic terms of polynomial laws, like [`Model::cubic`]:
    /// `[[ξ⁵ in ξ″, θ⁵ in ξ″], [ξ⁵ in θ″, θ⁵ in θ″]]` (zero without them).
    pub fn quintic(&self) -> [[f64; 2]; 2] {
        self.quintic
    }

    /// Whether a quintic coefficient is non-zero.
    pub fn has_quintic(&self) -> bool {
        self.has_quintic
    }

    /// M⁻¹ diag(−A11, −B11): the accelerations `[ξ″, θ″][a]` per unit restoring excess of
    /// degree of freedom `d`.
    pub fn excess_map(&self) -> [[f64; 2]; 2] {
        self.map
    }

    /// F(X) of the smooth springs: the cubic (and quintic) terms, as written out below.
    #[inline(always)]
    fn rhs_smooth(&self, x: &State, drive: [f64; 2]) -> State {
        let (xi, th) = (x[0], x[2]);
        let (xi3, th3) = (xi * xi * xi, th * th * th);
        let r = &self.rows;
        let c = &self.cubic;
        let lin0 = r[0][0] * x[0]
            + r[0][1] * x[1]
            + r[0][2] * x[2]
            + r[0][3] * x[3]
            + r[0][4] * x[4]
            + r[0][5] * x[5]
            + r[0][6] * x[6]
            + r[0][7] * x[7];
        let lin1 = r[1][0] * x[0]
            + r[1][1] * x[1]
            + r[1][2] * x[2]
            + r[1][3] * x[3]
            + r[1][4] * x[4]
            + r[1][5] * x[5]
            + r[1][6] * x[6]
            + r[1][7] * x[7];
        let mut f = [
            x[1],
            lin0 + c[0][0] * xi3 + c[0][1] * th3 + drive[0],
            x[3],
            lin1 + c[1][0] * xi3 + c[1][1] * th3 + drive[1],
            th - self.eps[0] * x[4],
            th - self.eps[1] * x[5],
            xi - self.eps[0] * x[6],
            xi - self.eps[1] * x[7],
        ];
        if self.has_quintic {
            let (xi5, th5) = (xi3 * xi * xi, th3 * th * th);
            let q = &self.quintic;
            f[1] += q[0][0] * xi5 + q[0][1] * th5;
            f[3] += q[1][0] * xi5 + q[1][1] * th5;
        }
        f
    }

    /// The variational equations' right-hand side y′ = A y with A = J(U_n*) + the springs'
    /// tangent stiffness `t` ([`Model::spring_tangent`]) in the acceleration rows: the rows of
    /// [`Model::rhs`] with the cubic terms replaced by their linearisation, i.e. the product
    /// [`Model::jacobian`] · y (checked in the tests). Generic over what a component is: one
    /// number, or the same component of several perturbations at once (the monodromy matrix's
    /// columns), so that one expression serves both.
    #[inline(always)]
    pub fn variational_rhs<V>(&self, y: &[V; 8], t: &[[f64; 2]; 2]) -> [V; 8]
    where
        V: Copy + core::ops::Add<Output = V> + core::ops::Sub<Output = V>,
        f64: core::ops::Mul<V, Output = V>,
    {
        let r = &self.rows;
        let lin0 = r[0][0] * y[0]
            + r[0][1] * y[1]
            + r[0][2] * y[2]
            + r[0][3] * y[3]
            + r[0][4] * y[4]
            + r[0][5] * y[5]
            + r[0][6] * y[6]
            + r[0][7] * y[7];
        let lin1 = r[1][0] * y[0]
            + r[1][1] * y[1]
            + r[1][2] * y[2]
            + r[1][3] * y[3]
            + r[1][4] * y[4]
            + r[1][5] * y[5]
            + r[1][6] * y[6]
            + r[1][7] * y[7];
        [
            y[1],
            lin0 + t[0][0] * y[0] + t[0][1] * y[2],
            y[3],
            lin1 + t[1][0] * y[0] + t[1][1] * y[2],
            y[2] - self.eps[0] * y[4],
            y[2] - self.eps[1] * y[5],
            y[0] - self.eps[0] * y[6],
            y[0] - self.eps[1] * y[7],
        ]
    }

    /// F(X, τ) for a run started at (ξ0, θ0) with zero lag states, evaluating φ′(τ) directly.
    pub fn rhs_at(&self, tau: f64, x: &State, xi0: f64, theta0: f64) -> State {
        let d = self.initial_forcing(xi0, theta0);
        let r = self.wagner.phi_rate(tau);
        self.rhs(x, [d[0] * r, d[1] * r])
    }

    /// ∂F/∂X at X: J(U_n*) plus the springs' tangent stiffness ([`Model::spring_tangent`]) in
    /// the acceleration rows (ξ′, θ′) and deflection columns (ξ, θ).
    pub fn jacobian(&self, x: &State) -> LinearMatrix {
        let mut j = self.linear_matrix();
        let t = self.spring_tangent(x);
        for (a, row) in [idx::XI_RATE, idx::THETA_RATE].into_iter().enumerate() {
            for (d, col) in [idx::XI, idx::THETA].into_iter().enumerate() {
                j[(row, col)] += t[a][d];
            }
        }
        j
    }

    /// The nonlinear springs' tangent stiffness in the accelerations at X:
    /// `t[a][d]` = ∂(ξ″, θ″)_a / ∂(ξ, θ)_d of the spring terms beyond the linear ones:
    /// 3 c_ad x_d² for the cubic springs c_aξ ξ³ + c_aθ θ³, 5 c⁽⁵⁾_ad x_d⁴ more for the quintic
    /// ones, and m_ad q_r for a piecewise law in region r (its slope there, inside the gap on a
    /// surface). It depends on X through the deflections ξ and θ only.
    #[inline]
    pub fn spring_tangent(&self, x: &State) -> [[f64; 2]; 2] {
        self.spring_tangent_in(x, self.regions(x))
    }

    /// [`Model::spring_tangent`] with the piecewise laws on the pieces of `regions`.
    #[inline]
    pub fn spring_tangent_in(&self, x: &State, regions: [Region; 2]) -> [[f64; 2]; 2] {
        let (xi, th) = (x[idx::XI], x[idx::THETA]);
        let c = &self.cubic;
        let mut t =
            [[3.0 * c[0][0] * xi * xi, 3.0 * c[0][1] * th * th], [3.0 * c[1][0] * xi * xi, 3.0 * c[1][1] * th * th]];
        if self.has_quintic {
            let q = &self.quintic;
            let (xi4, th4) = (xi * xi * xi * xi, th * th * th * th);
            for a in 0..2 {
                t[a][0] += 5.0 * q[a][0] * xi4;
                t[a][1] += 5.0 * q[a][1] * th4;
            }
        }
        if self.piecewise {
            let slope = [self.affine[0][regions[0] as usize].1, self.affine[1][regions[1] as usize].1];
            for a in 0..2 {
                for d in 0..2 {
                    t[a][d] += self.map[a][d] * slope[d];
                }
            }
        }
        t
    }

    /// The linear system of one region of the piecewise laws: X′ = J_r X + c_r, with J_r the
    /// outer J plus the region's slopes and c_r its constant terms p_r in the accelerations.
    /// For smooth springs it is (J, 0), the linearisation at the origin.
    pub fn region_system(&self, regions: [Region; 2]) -> (LinearMatrix, State) {
        let mut j = self.linear_matrix();
        let t = self.spring_tangent_in(&[0.0; STATE_DIM], regions);
        let e = self.piecewise_excess(&[0.0; STATE_DIM], regions);
        let mut c = [0.0; STATE_DIM];
        for (a, row) in [idx::XI_RATE, idx::THETA_RATE].into_iter().enumerate() {
            for (d, col) in [idx::XI, idx::THETA].into_iter().enumerate() {
                j[(row, col)] += t[a][d];
            }
            c[row] = self.map[a][0] * e[0] + self.map[a][1] * e[1];
        }
        (j, c)
    }

    /// J(U_n*): X′ = J X for the linear system (γ = 0, no forcing).
    pub fn linear_matrix(&self) -> LinearMatrix {
        let mut j = LinearMatrix::zeros();
        j[(0, 1)] = 1.0;
        j[(2, 3)] = 1.0;
        for k in 0..8 {
            j[(1, k)] = self.rows[0][k];
            j[(3, k)] = self.rows[1][k];
        }
        j[(4, 2)] = 1.0;
        j[(4, 4)] = -self.eps[0];
        j[(5, 2)] = 1.0;
        j[(5, 5)] = -self.eps[1];
        j[(6, 0)] = 1.0;
        j[(6, 6)] = -self.eps[0];
        j[(7, 0)] = 1.0;
        j[(7, 7)] = -self.eps[1];
        j
    }

    /// dD/dλ, the derivative of [`Model::dynamic_matrix`]:
    /// dD11/dλ = 2A1λ + A3 − A9/(λ+ε₁)² − A10/(λ+ε₂)², and likewise for the other entries.
    pub fn dynamic_matrix_rate(&self, lambda: Complex64) -> [[Complex64; 2]; 2] {
        let (a, b) = (&self.coefficients.a, &self.coefficients.b);
        let one = Complex64::new(1.0, 0.0);
        let s1 = one / ((lambda + self.eps[0]) * (lambda + self.eps[0]));
        let s2 = one / ((lambda + self.eps[1]) * (lambda + self.eps[1]));
        [
            [
                lambda * (2.0 * a[0]) + a[2] - s1 * a[8] - s2 * a[9],
                lambda * (2.0 * a[1]) + a[3] - s1 * a[6] - s2 * a[7],
            ],
            [
                lambda * (2.0 * b[0]) + b[2] - s1 * b[8] - s2 * b[9],
                lambda * (2.0 * b[1]) + b[3] - s1 * b[6] - s2 * b[7],
            ],
        ]
    }

    /// Coefficients of the cubic terms: `[[ξ³ in ξ″, θ³ in ξ″], [ξ³ in θ″, θ³ in θ″]]`.
    pub fn cubic(&self) -> [[f64; 2]; 2] {
        self.cubic
    }

    /// The linear operator in the Laplace (or harmonic) domain for (ξ, θ) ∝ e^(λτ), with the lag
    /// states eliminated exactly, w = x/(λ + ε):
    ///
    /// ```text
    /// D11 = A1λ² + A3λ + A5 + A11β_ξ + A9/(λ+ε₁) + A10/(λ+ε₂)
    /// D12 = A2λ² + A4λ + A6 + A7/(λ+ε₁) + A8/(λ+ε₂)
    /// D21 = B1λ² + B3λ + B5 + B9/(λ+ε₁) + B10/(λ+ε₂)
    /// D22 = B2λ² + B4λ + B6 + B11β_α + B7/(λ+ε₁) + B8/(λ+ε₂)
    /// ```
    ///
    /// λ is an eigenvalue of J exactly when det D(λ) = 0.
    pub fn dynamic_matrix(&self, lambda: Complex64) -> [[Complex64; 2]; 2] {
        let [beta_xi, beta_alpha] = self.beta;
        let (a, b) = (&self.coefficients.a, &self.coefficients.b);
        let l1 = Complex64::new(1.0, 0.0) / (lambda + self.eps[0]);
        let l2 = Complex64::new(1.0, 0.0) / (lambda + self.eps[1]);
        let l2sq = lambda * lambda;
        [
            [
                l2sq * a[0] + lambda * a[2] + a[4] + a[10] * beta_xi + l1 * a[8] + l2 * a[9],
                l2sq * a[1] + lambda * a[3] + a[5] + l1 * a[6] + l2 * a[7],
            ],
            [
                l2sq * b[0] + lambda * b[2] + b[4] + l1 * b[8] + l2 * b[9],
                l2sq * b[1] + lambda * b[3] + b[5] + b[10] * beta_alpha + l1 * b[6] + l2 * b[7],
            ],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_matrix_matches_rhs() {
        let case = Case::eken_kaya_2015();
        let mut case = case;
        case.wing.sweep_deg = 30.0;
        case.springs.gamma_alpha = 0.0;
        let m = Aeroelastic::new(&case).unwrap().at_speed(3.0).unwrap();
        let j = m.linear_matrix();
        let x: State = [0.01, -0.02, 0.03, 0.004, -0.05, 0.06, 0.07, -0.08];
        let f = m.rhs(&x, [0.0, 0.0]);
        let jx = j * nalgebra::SVector::<f64, 8>::from(x);
        for i in 0..8 {
            assert!((f[i] - jx[i]).abs() < 1e-13 * (1.0 + f[i].abs()));
        }
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let mut case = Case::eken_kaya_2015();
        case.springs.gamma_xi = 2.0;
        let m = Aeroelastic::new(&case).unwrap().at_speed(3.5).unwrap();
        let x: State = [0.1, -0.2, 0.3, 0.04, -0.05, 0.06, 0.07, -0.08];
        let j = m.jacobian(&x);
        let h = 1e-6;
        for k in 0..8 {
            let (mut xp, mut xm) = (x, x);
            xp[k] += h;
            xm[k] -= h;
            let (fp, fm) = (m.rhs(&xp, [0.0; 2]), m.rhs(&xm, [0.0; 2]));
            for i in 0..8 {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                assert!((fd - j[(i, k)]).abs() < 1e-7 * (1.0 + fd.abs()), "J[{i},{k}]");
            }
        }
    }
}
