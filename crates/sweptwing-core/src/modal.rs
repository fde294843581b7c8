//! The nonlinear system of several modes in first-order form (MODEL.md §4b), no-alloc: the
//! model RK4 marches ([`crate::integrate::Dynamics`]) for N bending and M torsion modes,
//! `S` = 4(N + M) states in the layout of [`ModeCounts::slots`] (the first eight are the
//! single-mode state [ξ₁, ξ₁′, θ₁, θ₁′, w1..w4]).
//!
//! With the projected matrices of [`Projected`] at one speed, q = [ξ₁..ξ_N, θ₁..θ_M] and the
//! lag states w_e of every coordinate (w_e′ = q − ε_e w_e),
//!
//! ```text
//! M q″ + C q′ + (K + K_s) q + L₁ w₁ + L₂ w₂ + K_s(ξ₁,ξ₁) e_ξ(ξ₁) u_ξ₁ + K_s(θ₁,θ₁) e_α(θ₁) u_θ₁
//!     = F q(0) φ′(τ)
//! ```
//!
//! where K_s carries the linear springs β on its (ξ₁, ξ₁) and (θ₁, θ₁) entries
//! ([`Projected::structural_with_springs`]), u_ξ₁, u_θ₁ are the unit vectors of the plunge₁ and
//! pitch₁ equations, and e(x) = G(x) − βx is a spring law's excess over its linear part: γx³
//! (+ γ₅x⁵ for a polynomial law), or p_r + q_r x in region r of a piecewise law. The excess
//! enters with the coefficient K_s(ξ₁,ξ₁) (resp. K_s(θ₁,θ₁)) at unit β, as A11 and B11 do in
//! the single-mode equations ([`crate::model`]). The mass matrix is inverted once (Gauss-Jordan
//! with partial pivoting, no allocation), so that
//!
//! ```text
//! q″ = M⁻¹(−C q′ − (K + K_s) q − L₁w₁ − L₂w₂ − K_s,ξ e_ξ u_ξ₁ − K_s,α e_α u_θ₁ + F q(0) φ′(τ))
//! ```
//!
//! With one mode of each it is [`crate::model::Model`] (to rounding, tested).

use crate::case::{Case, Wagner};
use crate::error::Error;
use crate::galerkin::{DofMatrix, MAX_DOF, ModeCounts, ModePairIntegrals, Projected};
use crate::integrate::Dynamics;
use crate::math::abs;
use crate::modes::MAX_MODES;
use crate::restoring::{ABOVE, BELOW, INSIDE, Law, Region, region_of};

/// The accelerations of the D coordinates (only the leading D entries are used).
pub type Accelerations = [f64; MAX_DOF];

/// The several-mode aeroelastic system at one speed in first-order form X′ = F(X, τ) with
/// `S` = 4(N + M) states (module docs). `Copy`, no allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModalModel<const S: usize> {
    counts: ModeCounts,
    speed_normal: f64,
    /// `rows[r][k]`: q_r″ per unit state component k (the linear terms, M⁻¹ applied).
    rows: [[f64; S]; MAX_DOF],
    /// The state slots [deflection, rate, w(ε₁), w(ε₂)] of every coordinate.
    slots: [[usize; 4]; MAX_DOF],
    /// M⁻¹F: q″ per unit q(0) and unit φ′.
    forcing: DofMatrix,
    /// `map[r][d]`: q_r″ per unit excess e of degree of freedom d (ξ₁, θ₁): −M⁻¹ K_s,d u_d.
    map: [[f64; 2]; MAX_DOF],
    gamma: [f64; 2],
    gamma5: [f64; 2],
    has_quintic: bool,
    piecewise: bool,
    affine: [[(f64, f64); 3]; 2],
    surfaces: [[f64; 2]; 2],
    eps: [f64; 2],
    wagner: Wagner,
    omega_ratio: f64,
}

/// The inverse of the leading `d` × `d` block of `m` by Gauss-Jordan elimination with partial
/// pivoting; `None` when a pivot vanishes (singular to rounding).
pub fn invert(m: &DofMatrix, d: usize) -> Option<DofMatrix> {
    let mut a = *m;
    let mut inv = [[0.0; MAX_DOF]; MAX_DOF];
    for (i, row) in inv.iter_mut().enumerate().take(d) {
        row[i] = 1.0;
    }
    let scale = (0..d).flat_map(|r| (0..d).map(move |c| (r, c))).fold(0.0f64, |s, (r, c)| s.max(abs(m[r][c])));
    for col in 0..d {
        let mut p = col;
        for r in col + 1..d {
            if abs(a[r][col]) > abs(a[p][col]) {
                p = r;
            }
        }
        // A vanishing pivot, or a NaN one: singular.
        if abs(a[p][col]).partial_cmp(&(1e-14 * scale)) != Some(core::cmp::Ordering::Greater) {
            return None;
        }
        a.swap(col, p);
        inv.swap(col, p);
        let pivot = a[col][col];
        for c in 0..d {
            a[col][c] /= pivot;
            inv[col][c] /= pivot;
        }
        for r in 0..d {
            if r == col {
                continue;
            }
            let f = a[r][col];
            if f == 0.0 {
                continue;
            }
            for c in 0..d {
                a[r][c] -= f * a[col][c];
                inv[r][c] -= f * inv[col][c];
            }
        }
    }
    Some(inv)
}

/// The tip values of the modes: tip twist Σⱼ θⱼ φ_α,j(1) (radians) and tip deflection
/// Σᵢ ξᵢ φ_h,i(1) (semichords) of a state in the layout of [`ModeCounts::slots`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tip {
    /// (deflection slot, rate slot, φ_α,j(1)) of the torsion modes (unused ones zero).
    twist: [(usize, usize, f64); MAX_MODES],
    /// The same of the bending modes.
    deflection: [(usize, usize, f64); MAX_MODES],
}

impl Tip {
    /// The tip values of a case's modes.
    pub fn of(integrals: &ModePairIntegrals) -> Self {
        let counts = integrals.counts;
        let n = counts.bending;
        let mut twist = [(0, 0, 0.0); MAX_MODES];
        let mut deflection = [(0, 0, 0.0); MAX_MODES];
        for (i, t) in deflection.iter_mut().enumerate().take(n) {
            let [x, v, _, _] = counts.slots(i);
            *t = (x, v, integrals.tip_bending[i]);
        }
        for (j, t) in twist.iter_mut().enumerate().take(counts.torsion) {
            let [x, v, _, _] = counts.slots(n + j);
            *t = (x, v, integrals.tip_torsion[j]);
        }
        Self { twist, deflection }
    }

    /// Tip twist and its rate, radians and radians per τ.
    #[inline]
    pub fn twist<const S: usize>(&self, x: &[f64; S]) -> (f64, f64) {
        combine(&self.twist, x)
    }

    /// Tip deflection and its rate, semichords and semichords per τ.
    #[inline]
    pub fn deflection<const S: usize>(&self, x: &[f64; S]) -> (f64, f64) {
        combine(&self.deflection, x)
    }
}

#[inline]
fn combine<const S: usize>(terms: &[(usize, usize, f64); MAX_MODES], x: &[f64; S]) -> (f64, f64) {
    terms.iter().fold((0.0, 0.0), |(y, d), &(i, v, c)| (y + c * x[i], d + c * x[v]))
}

impl<const S: usize> ModalModel<S> {
    /// The model of a case at normal speed U_n* (> 0), from its mode-pair integrals. Refuses
    /// an invalid case, a state size `S` other than 4(N + M) ([`Error::StateDimension`]) and a
    /// singular mass matrix.
    pub fn new(case: &Case, speed_normal: f64) -> Result<Self, Error> {
        case.validate()?;
        Self::with_integrals(case, &ModePairIntegrals::of(case), speed_normal)
    }

    /// [`ModalModel::new`] with the case's mode-pair integrals already computed (the case is
    /// assumed valid).
    pub fn with_integrals(case: &Case, integrals: &ModePairIntegrals, speed_normal: f64) -> Result<Self, Error> {
        let counts = integrals.counts;
        if counts.state_dim() != S {
            return Err(Error::StateDimension {
                state: S,
                bending: counts.bending as u8,
                torsion: counts.torsion as u8,
            });
        }
        if !(speed_normal.is_finite() && speed_normal > 0.0) {
            return Err(Error::InvalidArgument {
                name: "speed",
                value: speed_normal,
                allowed: "must be a finite number > 0",
            });
        }
        let p = Projected::new(case, integrals, case.lift_slope_value(), speed_normal);
        Self::from_projected(case, &p, speed_normal)
    }

    /// The model from the projected matrices `p` of the case at U_n* = `speed_normal`.
    pub fn from_projected(case: &Case, p: &Projected, speed_normal: f64) -> Result<Self, Error> {
        let counts = p.counts;
        if counts.state_dim() != S {
            return Err(Error::StateDimension {
                state: S,
                bending: counts.bending as u8,
                torsion: counts.torsion as u8,
            });
        }
        let d = counts.dof();
        let n = counts.bending;
        let inv = invert(&p.mass, d).ok_or(Error::MassMatrixNotPositiveDefinite { determinant: 0.0 })?;
        let ks = p.structural_with_springs(case);
        let mut slots = [[0usize; 4]; MAX_DOF];
        for (q, s) in slots.iter_mut().enumerate().take(d) {
            *s = counts.slots(q);
        }
        // The right-hand side per unit state of each equation, before M⁻¹.
        let mut eq_rows = [[0.0; S]; MAX_DOF];
        for (eq, row) in eq_rows.iter_mut().enumerate().take(d) {
            for q in 0..d {
                let [x, v, w1, w2] = slots[q];
                row[v] -= p.damping[eq][q];
                row[x] -= p.stiffness[eq][q] + ks[eq][q];
                row[w1] -= p.lag[0][eq][q];
                row[w2] -= p.lag[1][eq][q];
            }
        }
        let mut rows = [[0.0; S]; MAX_DOF];
        let mut forcing = [[0.0; MAX_DOF]; MAX_DOF];
        let mut map = [[0.0; 2]; MAX_DOF];
        // The spring excess of ξ₁ enters the plunge₁ equation (row 0), that of θ₁ pitch₁ (row n).
        let excess = [(0, -p.structural[0][0]), (n, -p.structural[n][n])];
        for r in 0..d {
            for eq in 0..d {
                let m = inv[r][eq];
                if m == 0.0 {
                    continue;
                }
                for k in 0..S {
                    rows[r][k] += m * eq_rows[eq][k];
                }
                for q in 0..d {
                    forcing[r][q] += m * p.forcing[eq][q];
                }
            }
            for (dof, &(eq, k)) in excess.iter().enumerate() {
                map[r][dof] = inv[r][eq] * k;
            }
        }
        let sp = &case.springs;
        let laws = sp.laws();
        let mut gamma5 = [0.0; 2];
        let mut affine = [[(0.0, 0.0); 3]; 2];
        let mut surfaces = [[f64::NEG_INFINITY, f64::INFINITY]; 2];
        for (dof, law) in laws.iter().enumerate() {
            match law {
                Law::Polynomial { gamma5: g, .. } => gamma5[dof] = *g,
                Law::Piecewise(pw) => {
                    affine[dof] = [pw.affine(BELOW), pw.affine(INSIDE), pw.affine(ABOVE)];
                    surfaces[dof] = pw.surfaces();
                }
                Law::Cubic { .. } => {}
            }
        }
        let w = case.aero.wagner;
        Ok(Self {
            counts,
            speed_normal,
            rows,
            slots,
            forcing,
            map,
            gamma: [sp.gamma_xi, sp.gamma_alpha],
            gamma5,
            has_quintic: gamma5 != [0.0, 0.0],
            piecewise: !sp.smooth(),
            affine,
            surfaces,
            eps: [w.eps1, w.eps2],
            wagner: w,
            omega_ratio: case.section.omega_ratio,
        })
    }

    /// The mode counts.
    pub fn counts(&self) -> ModeCounts {
        self.counts
    }

    /// The acceleration row (the rate slot) of every coordinate, in q order.
    pub fn rate_rows(&self) -> [usize; MAX_DOF] {
        core::array::from_fn(|r| self.slots[r][1])
    }

    /// `map[r][d]`: q_r″ per unit restoring excess of ξ₁ (d = 0) and θ₁ (d = 1).
    pub fn excess_map(&self) -> &[[f64; 2]; MAX_DOF] {
        &self.map
    }

    /// The cubic spring constants (γ_ξ, γ_α) and the quintic ones (γ₅, 0 unless polynomial).
    pub fn spring_constants(&self) -> ([f64; 2], [f64; 2]) {
        (self.gamma, self.gamma5)
    }

    /// Whether a spring law is piecewise-linear.
    pub fn is_piecewise(&self) -> bool {
        self.piecewise
    }

    /// U_n* of this model.
    pub fn speed_normal(&self) -> f64 {
        self.speed_normal
    }

    /// q″ per unit φ′(τ) of the initial-value forcing of a run from `x0` (zero lag states):
    /// M⁻¹ F q(0).
    pub fn initial_forcing(&self, x0: &[f64; S]) -> Accelerations {
        let d = self.counts.dof();
        let mut a = [0.0; MAX_DOF];
        for (r, ar) in a.iter_mut().enumerate().take(d) {
            for q in 0..d {
                *ar += self.forcing[r][q] * x0[self.slots[q][0]];
            }
        }
        a
    }

    /// The springs' excess e(ξ₁), e(θ₁) over their linear parts at X, piecewise laws in
    /// `regions`.
    #[inline(always)]
    fn excess(&self, x: &[f64; S], regions: [Region; 2]) -> [f64; 2] {
        let mut e = [0.0; 2];
        for (dof, c) in [0usize, 2].into_iter().enumerate() {
            let y = x[c];
            let y3 = y * y * y;
            e[dof] = self.gamma[dof] * y3;
            if self.has_quintic {
                e[dof] += self.gamma5[dof] * y3 * y * y;
            }
            if self.piecewise {
                let (p, q) = self.affine[dof][regions[dof] as usize];
                e[dof] += p + q * y;
            }
        }
        e
    }

    /// F(X) with the forcing accelerations `amp` × `s` and the piecewise laws on the pieces of
    /// `regions` (the smooth extension of that region's field).
    #[inline]
    pub fn rhs_in(&self, x: &[f64; S], amp: &Accelerations, s: f64, regions: [Region; 2]) -> [f64; S] {
        let d = self.counts.dof();
        let mut f = [0.0; S];
        let e = self.excess(x, regions);
        for r in 0..d {
            let [xs, v, w1, w2] = self.slots[r];
            f[xs] = x[v];
            f[w1] = x[xs] - self.eps[0] * x[w1];
            f[w2] = x[xs] - self.eps[1] * x[w2];
            let row = &self.rows[r];
            let mut a = 0.0;
            for k in 0..S {
                a += row[k] * x[k];
            }
            f[v] = a + self.map[r][0] * e[0] + self.map[r][1] * e[1] + amp[r] * s;
        }
        f
    }

    /// F(X) with the forcing accelerations `drive` already evaluated at this τ, the piecewise
    /// laws in the regions X lies in.
    #[inline]
    pub fn rhs(&self, x: &[f64; S], drive: &Accelerations) -> [f64; S] {
        self.rhs_in(x, drive, 1.0, self.regions(x))
    }

    /// The regions of ξ₁ and θ₁ relative to their laws' switching surfaces.
    #[inline(always)]
    pub fn regions(&self, x: &[f64; S]) -> [Region; 2] {
        [region_of(x[0], self.surfaces[0]), region_of(x[2], self.surfaces[1])]
    }

    /// J(U_n*): X′ = J X of the linear system (no spring excess, no forcing), row-major.
    pub fn linear_matrix(&self) -> [[f64; S]; S] {
        let mut j = [[0.0; S]; S];
        for r in 0..self.counts.dof() {
            let [x, v, w1, w2] = self.slots[r];
            j[x][v] = 1.0;
            j[w1][x] = 1.0;
            j[w1][w1] = -self.eps[0];
            j[w2][x] = 1.0;
            j[w2][w2] = -self.eps[1];
            j[v] = self.rows[r];
        }
        j
    }

    /// ∂F/∂X at X: J plus the springs' tangent stiffness (3γx² + 5γ₅x⁴ + the piecewise slope
    /// of the region X lies in) of ξ₁ and θ₁ in the acceleration rows.
    pub fn jacobian(&self, x: &[f64; S]) -> [[f64; S]; S] {
        self.jacobian_in(x, self.regions(x))
    }

    /// ∂F/∂X at X on the smooth field of `regions` of the piecewise laws (like
    /// [`ModalModel::rhs_in`]).
    pub fn jacobian_in(&self, x: &[f64; S], regions: [Region; 2]) -> [[f64; S]; S] {
        let mut j = self.linear_matrix();
        for (dof, c) in [0usize, 2].into_iter().enumerate() {
            let y = x[c];
            let mut t = 3.0 * self.gamma[dof] * y * y + 5.0 * self.gamma5[dof] * y * y * y * y;
            if self.piecewise {
                t += self.affine[dof][regions[dof] as usize].1;
            }
            for r in 0..self.counts.dof() {
                j[self.slots[r][1]][c] += self.map[r][dof] * t;
            }
        }
        j
    }
}

/// Work to do with a model of `S` = 4(N + M) states, `S` chosen at run time from the mode
/// counts by [`for_state_dim`].
pub trait ForStateDim {
    /// What the work gives.
    type Output;
    /// Does the work with `S` states.
    fn with<const S: usize>(self) -> Result<Self::Output, Error>;
}

/// Runs `work` with `S` = 4(N + M) of `counts` (8, 12, …, 32): the one place where the state
/// size of several modes is instantiated.
pub fn for_state_dim<V: ForStateDim>(counts: ModeCounts, work: V) -> Result<V::Output, Error> {
    match counts.state_dim() {
        8 => work.with::<8>(),
        12 => work.with::<12>(),
        16 => work.with::<16>(),
        20 => work.with::<20>(),
        24 => work.with::<24>(),
        28 => work.with::<28>(),
        32 => work.with::<32>(),
        s => Err(Error::StateDimension { state: s, bending: counts.bending as u8, torsion: counts.torsion as u8 }),
    }
}

/// The initial state of a case's run with `S` states: θ₁(0) from `initial.alpha_deg`,
/// everything else zero.
pub fn initial_state<const S: usize>(case: &Case) -> [f64; S] {
    let mut x = [0.0; S];
    x[crate::model::idx::THETA] = case.initial_pitch();
    x
}

/// A [`crate::integrate::Sink`] that follows the range of the tip twist and tip deflection
/// over a run: at every step, and at the extrema inside a step (where the rate changes sign)
/// on the cubic Hermite interpolant of the tip value with its rate as slope (the rates are
/// state components, so no field evaluation is needed).
#[derive(Debug, Clone, Copy)]
pub struct TipRange {
    tip: Tip,
    dt: f64,
    prev: [(f64, f64); 2],
    lo: [f64; 2],
    hi: [f64; 2],
}

impl TipRange {
    /// The range of a run with step `dt` from `x0`.
    pub fn new<const S: usize>(tip: Tip, dt: f64, x0: &[f64; S]) -> Self {
        let prev = [tip.twist(x0), tip.deflection(x0)];
        Self { tip, dt, prev, lo: [prev[0].0, prev[1].0], hi: [prev[0].0, prev[1].0] }
    }

    /// Half the peak-to-peak of (tip twist, radians; tip deflection, semichords).
    pub fn amplitudes(&self) -> [f64; 2] {
        [0.5 * (self.hi[0] - self.lo[0]), 0.5 * (self.hi[1] - self.lo[1])]
    }
}

impl<const S: usize> crate::integrate::Sink<S> for TipRange {
    fn step(&mut self, _tau: f64, x: &[f64; S]) -> core::ops::ControlFlow<()> {
        let now = [self.tip.twist(x), self.tip.deflection(x)];
        for k in 0..2 {
            let ((y0, d0), (y1, d1)) = (self.prev[k], now[k]);
            let mut lo = self.lo[k].min(y1);
            let mut hi = self.hi[k].max(y1);
            if d0 * d1 < 0.0 {
                let t = crate::integrate::extremum(y0, y1, d0, d1, self.dt);
                let y = crate::integrate::hermite(y0, y1, d0, d1, self.dt, t);
                lo = lo.min(y);
                hi = hi.max(y);
            }
            self.lo[k] = lo;
            self.hi[k] = hi;
        }
        self.prev = now;
        core::ops::ControlFlow::Continue(())
    }
}

/// The amplitudes (half the peak-to-peak) of the tip twist (degrees) and tip deflection
/// (semichords) of a measured motion `lco` whose whole final state is `state`: the range over
/// a further run from that state (no forcing) with the measurement's step, one period of an
/// LCO (the fundamental, T = 2π U_n*/(ω/ω_α)), or `block` mean cycles of bounded motion without
/// a period; 0 at rest, +∞ when divergent, NaN when nothing was measured.
pub fn tip_amplitudes<M: Dynamics<S>, const S: usize>(
    model: &M,
    tip: &Tip,
    lco: &crate::lco::Lco,
    state: &[f64; S],
    options: &crate::lco::LcoOptions,
    control: &crate::control::Control<'_>,
) -> Result<[f64; 2], Error> {
    use crate::lco::LcoKind;
    let period = match (lco.kind, lco.frequency_ratio) {
        (LcoKind::Divergent, _) => return Ok([f64::INFINITY; 2]),
        (LcoKind::Equilibrium, _) => return Ok([0.0; 2]),
        (_, None) => return Ok([f64::NAN; 2]),
        (_, Some(f)) => 2.0 * core::f64::consts::PI * model.normal_speed() / f,
    };
    let span = if lco.kind == LcoKind::Lco { period } else { options.block as f64 * period };
    let mut rk = crate::integrate::Rk4::new(*model, options.dt, state, false)?;
    let run_options = crate::integrate::RunOptions {
        dt: options.dt,
        tau_end: span,
        every: u64::MAX,
        sections: &[],
        decay: None,
        theta_bound: f64::INFINITY,
        xi_bound: f64::INFINITY,
        stop: control.stop_flag(),
    };
    let mut range = TipRange::new(*tip, options.dt, state);
    let out = crate::integrate::run(&mut rk, state, &run_options, &mut range)?;
    if out.reason == crate::integrate::StopReason::Interrupted {
        return Err(Error::Interrupted);
    }
    let [twist, deflection] = range.amplitudes();
    Ok([twist.to_degrees(), deflection])
}

#[cfg(feature = "std")]
fn eigenvalues<const S: usize>(j: &[[f64; S]; S]) -> Option<std::vec::Vec<num_complex::Complex64>> {
    if !j.iter().flatten().all(|v| v.is_finite()) {
        return None;
    }
    let mut m = nalgebra::DMatrix::from_fn(S, S, |r, c| j[r][c]);
    nalgebra::linalg::balancing::balance_parlett_reinsch(&mut m);
    let schur = nalgebra::Schur::try_new(m, f64::EPSILON, crate::flutter::SCHUR_MAX_ITERATIONS)?;
    Some(schur.complex_eigenvalues().iter().map(|e| num_complex::Complex64::new(e.re, e.im)).collect())
}

impl<const S: usize> Dynamics<S> for ModalModel<S> {
    type Forcing = Accelerations;

    fn forcing_of(&self, x0: &[f64; S]) -> Accelerations {
        self.initial_forcing(x0)
    }

    fn no_forcing(&self) -> Accelerations {
        [0.0; MAX_DOF]
    }

    #[inline(always)]
    fn rhs_forced(&self, x: &[f64; S], amp: &Accelerations, s: f64) -> [f64; S] {
        self.rhs_in(x, amp, s, self.regions(x))
    }

    #[inline(always)]
    fn rhs_forced_in(&self, x: &[f64; S], amp: &Accelerations, s: f64, regions: [Region; 2]) -> [f64; S] {
        self.rhs_in(x, amp, s, regions)
    }

    #[inline(always)]
    fn regions_of(&self, x: &[f64; S]) -> [Region; 2] {
        self.regions(x)
    }

    fn surfaces_of(&self) -> &[[f64; 2]; 2] {
        &self.surfaces
    }

    fn piecewise(&self) -> bool {
        self.piecewise
    }

    fn wagner_of(&self) -> &Wagner {
        &self.wagner
    }

    fn lags(&self) -> [f64; 2] {
        self.eps
    }

    fn normal_speed(&self) -> f64 {
        self.speed_normal
    }

    fn frequency_ratio(&self) -> f64 {
        self.omega_ratio
    }

    /// The range of [`crate::integrate::step_range`] from the 4(N + M) eigenvalues of J
    /// (balanced real Schur form; std). Without std no range is claimed.
    fn steps_accepted(&self) -> Result<(f64, f64), Error> {
        #[cfg(feature = "std")]
        {
            let j = self.linear_matrix();
            if !j.iter().flatten().all(|v| v.is_finite()) {
                return Ok((0.0, 0.0));
            }
            let ev = eigenvalues(&j).ok_or(Error::EigenFailed { speed_normal: self.speed_normal })?;
            Ok(crate::integrate::step_range_of(&ev))
        }
        #[cfg(not(feature = "std"))]
        {
            Ok((0.0, f64::INFINITY))
        }
    }

    /// RK4's stability limit for the local Jacobian at `x` (std; without std, no claim).
    fn stable_step_of(&self, x: &[f64; S]) -> f64 {
        if !(x[0].is_finite() && x[2].is_finite()) {
            return f64::INFINITY;
        }
        #[cfg(feature = "std")]
        {
            let j = self.jacobian(x);
            if !j.iter().flatten().all(|v| v.is_finite()) {
                return 0.0;
            }
            eigenvalues(&j).map_or(f64::INFINITY, |ev| crate::integrate::stable_step(&ev))
        }
        #[cfg(not(feature = "std"))]
        {
            f64::INFINITY
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Aeroelastic;

    /// With one mode of each the several-mode field is the single-mode one, with its cubic
    /// springs and its initial-value forcing.
    #[test]
    fn one_mode_each_is_the_single_mode_model() {
        let mut case = Case::eken_kaya_2015();
        case.wing.sweep_deg = 20.0;
        case.springs.gamma_xi = 1.5;
        let un = 3.1;
        let single = Aeroelastic::new(&case).unwrap().at_speed_normal(un).unwrap();
        let modal = ModalModel::<8>::new(&case, un).unwrap();
        let x = [0.05, -0.02, 0.1, 0.03, -0.05, 0.06, 0.07, -0.08];
        let amp = modal.initial_forcing(&x);
        let amp1 = single.initial_forcing(x[0], x[2]);
        for (a, b) in amp.iter().zip(amp1) {
            assert!((a - b).abs() < 1e-13 * (1.0 + b.abs()), "{a} {b}");
        }
        let s = 0.37;
        let f = modal.rhs_in(&x, &amp, s, modal.regions(&x));
        let g = single.rhs(&x, [amp1[0] * s, amp1[1] * s]);
        for i in 0..8 {
            assert!((f[i] - g[i]).abs() < 1e-14 * (1.0 + g[i].abs()), "{i}: {} {}", f[i], g[i]);
        }
    }

    /// J of the first-order form is the several-mode linear matrix of [`crate::multimode`],
    /// and the field's Jacobian at a deflected state is its finite difference.
    #[test]
    fn linearisation_is_the_modal_systems_matrix() {
        let mut case = Case::eken_kaya_2015();
        case.wing.bending_modes = 3;
        case.wing.torsion_modes = 2;
        case.springs.gamma_xi = 0.7;
        let un = 2.4;
        let model = ModalModel::<20>::new(&case, un).unwrap();
        let j = model.linear_matrix();
        let reference = crate::multimode::ModalSystem::new(&case).unwrap().linear_matrix(un).unwrap();
        for r in 0..20 {
            for c in 0..20 {
                let e = reference[(r, c)];
                assert!((j[r][c] - e).abs() < 1e-12 * (1.0 + e.abs()), "J[{r},{c}] = {} vs {e}", j[r][c]);
            }
        }
        let x: [f64; 20] = core::array::from_fn(|i| 0.1 * ((i as f64) * 0.7).sin());
        let jx = model.jacobian(&x);
        let zero = [0.0; MAX_DOF];
        let h = 1e-6;
        for k in 0..20 {
            let (mut xp, mut xm) = (x, x);
            xp[k] += h;
            xm[k] -= h;
            let (fp, fm) = (model.rhs(&xp, &zero), model.rhs(&xm, &zero));
            for i in 0..20 {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                assert!((fd - jx[i][k]).abs() < 1e-6 * (1.0 + fd.abs()), "J[{i},{k}]");
            }
        }
    }

    /// A freeplay pitch spring on a cantilever wing, one mode of each: the several-mode field in
    /// every region is the single-mode one, and a located RK4 run through the gap follows the
    /// single-mode run to rounding (the same switches).
    #[test]
    fn one_mode_each_with_freeplay_is_the_single_mode_model() {
        use crate::integrate::{Rk4, Switching};
        let mut case = Case::eken_kaya_2015();
        case.springs.gamma_alpha = 0.0;
        case.springs.pitch = crate::case::SpringLaw::freeplay(0.5);
        let un = 3.4;
        let single = Aeroelastic::new(&case).unwrap().at_speed_normal(un).unwrap();
        let modal = ModalModel::<8>::new(&case, un).unwrap();
        let x = [0.05, -0.02, 0.1, 0.03, -0.05, 0.06, 0.07, -0.08];
        for r in [[INSIDE, BELOW], [INSIDE, INSIDE], [INSIDE, ABOVE]] {
            let f = modal.rhs_in(&x, &[0.0; MAX_DOF], 0.0, r);
            let g = single.rhs_in(&x, [0.0; 2], r);
            for i in 0..8 {
                assert!((f[i] - g[i]).abs() < 1e-14 * (1.0 + g[i].abs()), "{r:?} {i}: {} {}", f[i], g[i]);
            }
        }
        let x0 = crate::integrate::initial_state(&case);
        let mut a = Rk4::new(single, 0.05, &x0, true).unwrap();
        let mut b = Rk4::new(modal, 0.05, &x0, true).unwrap();
        assert_eq!(b.switching(), Switching::Located);
        let (mut xa, mut xb) = (x0, x0);
        for _ in 0..4000 {
            xa = a.step(&xa);
            xb = b.step(&xb);
        }
        assert!(a.switch_counts().1 > 10, "{:?}", a.switch_counts());
        assert_eq!(a.switch_counts(), b.switch_counts());
        for i in 0..8 {
            assert!((xa[i] - xb[i]).abs() < 1e-9 * (1.0 + xa[i].abs()), "{i}: {} {}", xa[i], xb[i]);
        }
    }

    #[test]
    fn a_wrong_state_size_is_refused() {
        let mut case = Case::eken_kaya_2015();
        case.wing.bending_modes = 2;
        assert!(matches!(ModalModel::<8>::new(&case, 2.0), Err(Error::StateDimension { state: 8, .. })));
        assert!(ModalModel::<12>::new(&case, 2.0).is_ok());
    }

    #[test]
    fn gauss_jordan_inverts() {
        let mut m = [[0.0; MAX_DOF]; MAX_DOF];
        let d = 5;
        for r in 0..d {
            for c in 0..d {
                m[r][c] = if r == c { 4.0 + r as f64 } else { 1.0 / (1.0 + r as f64 + 2.0 * c as f64) };
            }
        }
        m[0][0] = 0.0;
        let inv = invert(&m, d).unwrap();
        for r in 0..d {
            for c in 0..d {
                let v: f64 = (0..d).map(|k| m[r][k] * inv[k][c]).sum();
                assert!((v - if r == c { 1.0 } else { 0.0 }).abs() < 1e-13);
            }
        }
    }
}
