//! Static equilibria and the linear stability of each region's system, for springs with gaps,
//! preloads or nonlinear terms.
//!
//! At rest ξ′ = θ′ = 0 and the lag states are w₁,₂ = θ/ε₁,₂, w₃,₄ = ξ/ε₁,₂ (their equations
//! w′ = x − εw at rest), so an equilibrium is a zero of the two accelerations
//!
//! ```text
//! S(ξ, θ) = (ξ″, θ″)(X_s(ξ, θ)),   X_s = [ξ, 0, θ, 0, θ/ε₁, θ/ε₂, ξ/ε₁, ξ/ε₂]
//! ```
//!
//! — the static aeroelastic stiffness D(0) (aerodynamic and structural) against the restoring
//! laws. In one region r of the piecewise laws, S is affine, S = K_r (ξ, θ) + s_r:
//! - K_r regular: one candidate, −K_r⁻¹ s_r, an equilibrium when it lies in r (its closure);
//! - K_r singular (rank 1) and s_r in its range: a line of equilibria, cut to the region's box.
//!   With pitch freeplay (M = 0) and the elastic axis at the quarter chord (a = −½) the
//!   aerodynamic moment about the axis does not depend on θ, and inside the gap there is no
//!   pitch spring either: every angle in the gap is an equilibrium (a continuum), with the
//!   plunge that balances its lift.
//!
//! Smooth nonlinear laws (cubic, quintic) are solved by Newton from the origin and from
//! seeds at each law's own scale (where its nonlinear term matches the linear one).
//!
//! Every region's linear system X′ = J_r X + c_r ([`Model::region_system`]) is classified by
//! its eigenvalues: stable, flutter (a complex pair with Re λ > 0), divergence (a real λ > 0) or
//! neutral (a zero eigenvalue and nothing unstable). A freeplay LCO lives between a neutral or
//! stable gap and the outer system. No allocation: at most [`MAX_REGIONS`] regions and
//! [`MAX_EQUILIBRIA`] equilibria.
//!
//! The search works on any [`Statics`]: the single-mode [`Model`], or several modes with the
//! linear higher modes eliminated at rest (D_red(0) on ξ₁, θ₁; [`crate::ops::equilibria`]).

use crate::error::Error;
use crate::math::{abs, sqrt};
use crate::model::{LinearMatrix, Model, STATE_DIM, State, idx};
use crate::restoring::{ABOVE, BELOW, INSIDE, Law, Region};
use crate::stability_region::eigenvalues_of;
use num_complex::Complex64;

/// Region combinations of two piecewise laws (3 × 3).
pub const MAX_REGIONS: usize = 9;

/// Most equilibria reported: one per region and Newton seed.
pub const MAX_EQUILIBRIA: usize = 27;

/// An eigenvalue with |λ| below this fraction of the spectral radius is a zero eigenvalue (the
/// rounding of an 8 × 8 eigenvalue problem is ~1e-15 of it); so is a static stiffness
/// determinant below it times ‖K‖².
pub const NEUTRAL_TOL: f64 = 1e-9;

/// Newton on the static equations stops at this relative step.
const NEWTON_TOL: f64 = 1e-13;

/// Newton iterations per seed.
const NEWTON_ITERATIONS: usize = 60;

/// How a linear system behaves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stability {
    /// Every eigenvalue has Re λ < 0.
    Stable,
    /// A complex pair has Re λ > 0.
    Flutter,
    /// A real eigenvalue is > 0.
    Divergence,
    /// A zero eigenvalue, nothing unstable.
    Neutral,
}

impl Stability {
    /// The name users see.
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::Stable => "stable",
            Self::Flutter => "flutter",
            Self::Divergence => "divergence",
            Self::Neutral => "neutral",
        }
    }
}

/// The classification of a linear system by its eigenvalues, with the leading one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linear {
    /// What the system does.
    pub stability: Stability,
    /// The eigenvalue of largest real part (the unstable one, or the zero one when neutral).
    pub leading: Complex64,
    /// Whether an eigenvalue is zero (a continuum of equilibria, or a free direction), also
    /// when another one is unstable.
    pub zero_eigenvalue: bool,
}

/// Classifies X′ = J X of `model`'s case ([`Error::EigenFailed`] names its speed).
pub fn classify(model: &Model, j: &LinearMatrix) -> Result<Linear, Error> {
    let ev = eigenvalues_of(j).ok_or(Error::EigenFailed { speed_normal: model.speed_normal() })?;
    Ok(classify_eigenvalues(&ev))
}

/// Classifies a linear system by its eigenvalues `ev` (not empty).
pub fn classify_eigenvalues(ev: &[Complex64]) -> Linear {
    let radius = ev.iter().fold(0.0f64, |m, l| m.max(l.norm()));
    let tol = NEUTRAL_TOL * radius.max(f64::MIN_POSITIVE);
    let lead = ev.iter().copied().fold(ev[0], |a, b| if b.re > a.re { b } else { a });
    let zero = ev.iter().find(|l| l.norm() <= tol).copied();
    let zero_eigenvalue = zero.is_some();
    let (stability, leading) = if lead.re > tol {
        // The fastest-growing unstable root decides; a real one is divergence.
        (if abs(lead.im) > tol { Stability::Flutter } else { Stability::Divergence }, lead)
    } else if let Some(z) = zero {
        (Stability::Neutral, z)
    } else {
        (Stability::Stable, lead)
    };
    Linear { stability, leading, zero_eigenvalue }
}

/// What [`equilibria_of`] needs of a system: its two spring coordinates' laws, the static
/// equations S(ξ, θ) = 0 on them (for several modes with the linear higher modes eliminated
/// at rest), and the classification of its linear systems.
pub trait Statics {
    /// The restoring laws of (ξ, θ).
    fn laws(&self) -> &[Law; 2];
    /// The switching surfaces of a piecewise law of coordinate `dof`.
    fn surfaces(&self, dof: usize) -> Option<[f64; 2]> {
        self.laws()[dof].piecewise().map(|p| p.surfaces())
    }
    /// S(ξ, θ) in `regions` and its Jacobian K = ∂S/∂(ξ, θ).
    fn statics(&self, q: [f64; 2], regions: [Region; 2]) -> ([f64; 2], [[f64; 2]; 2]);
    /// The linear system X′ = J_r X + c_r of `regions`, classified.
    fn region_linear(&self, regions: [Region; 2]) -> Result<Linear, Error>;
    /// The linearisation at the equilibrium (ξ, θ) = q in `regions`, classified.
    fn linear_at(&self, q: [f64; 2], regions: [Region; 2]) -> Result<Linear, Error>;
    /// The state reported for the equilibrium q (the single-mode places: ξ, θ and the lag states
    /// at rest; with several modes those of ξ₁ and θ₁).
    fn state(&self, q: [f64; 2]) -> State;
}

impl Statics for Model {
    fn laws(&self) -> &[Law; 2] {
        Model::laws(self)
    }
    fn surfaces(&self, dof: usize) -> Option<[f64; 2]> {
        Model::surfaces(self, dof)
    }
    fn statics(&self, q: [f64; 2], regions: [Region; 2]) -> ([f64; 2], [[f64; 2]; 2]) {
        statics(self, q, regions)
    }
    fn region_linear(&self, regions: [Region; 2]) -> Result<Linear, Error> {
        let (j, _) = self.region_system(regions);
        classify(self, &j)
    }
    fn linear_at(&self, q: [f64; 2], regions: [Region; 2]) -> Result<Linear, Error> {
        let x = static_state(self, q[0], q[1]);
        let mut j = self.linear_matrix();
        let t = self.spring_tangent_in(&x, regions);
        for (a, row) in [idx::XI_RATE, idx::THETA_RATE].into_iter().enumerate() {
            for (d, col) in [idx::XI, idx::THETA].into_iter().enumerate() {
                j[(row, col)] += t[a][d];
            }
        }
        classify(self, &j)
    }
    fn state(&self, q: [f64; 2]) -> State {
        static_state(self, q[0], q[1])
    }
}

/// One region of the piecewise laws and its linear system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegionSystem {
    /// The regions of (ξ, θ) ([`INSIDE`] for a smooth law).
    pub regions: [Region; 2],
    /// The region's system classified.
    pub linear: Linear,
}

/// A static equilibrium: a point, or a segment of a continuum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// An isolated equilibrium.
    Point(State),
    /// Every state on the segment between the two ends is an equilibrium.
    Continuum(State, State),
}

/// A static equilibrium with the stability of its linearisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equilibrium {
    /// Where it lies.
    pub shape: Shape,
    /// The regions it lies in.
    pub regions: [Region; 2],
    /// The linearisation there (the region's system, with the smooth laws' tangent at the
    /// point).
    pub linear: Linear,
}

/// Every static equilibrium and every region's system of a model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equilibria {
    regions: [Option<RegionSystem>; MAX_REGIONS],
    equilibria: [Option<Equilibrium>; MAX_EQUILIBRIA],
}

impl Equilibria {
    /// The regions' systems.
    pub fn regions(&self) -> impl Iterator<Item = &RegionSystem> {
        self.regions.iter().flatten()
    }

    /// The equilibria, points before continua, in region order.
    pub fn equilibria(&self) -> impl Iterator<Item = &Equilibrium> {
        self.equilibria.iter().flatten()
    }
}

/// The static state X_s(ξ, θ) at rest with the lag states at their static values.
pub fn static_state(model: &Model, xi: f64, theta: f64) -> State {
    static_state_of(model.lag_rates(), xi, theta)
}

/// [`static_state`] with the lag rates ε₁, ε₂.
pub fn static_state_of([e1, e2]: [f64; 2], xi: f64, theta: f64) -> State {
    let mut x = [0.0; STATE_DIM];
    x[idx::XI] = xi;
    x[idx::THETA] = theta;
    x[idx::W1] = theta / e1;
    x[idx::W2] = theta / e2;
    x[idx::W3] = xi / e1;
    x[idx::W4] = xi / e2;
    x
}

/// S(ξ, θ) in `regions` and its Jacobian K = ∂S/∂(ξ, θ).
fn statics(model: &Model, q: [f64; 2], regions: [Region; 2]) -> ([f64; 2], [[f64; 2]; 2]) {
    let x = static_state(model, q[0], q[1]);
    let f = model.rhs_in(&x, [0.0; 2], regions);
    let mut j = model.linear_matrix();
    let t = model.spring_tangent_in(&x, regions);
    for (a, row) in [idx::XI_RATE, idx::THETA_RATE].into_iter().enumerate() {
        for (d, col) in [idx::XI, idx::THETA].into_iter().enumerate() {
            j[(row, col)] += t[a][d];
        }
    }
    // dX_s/dξ and dX_s/dθ.
    let [e1, e2] = model.lag_rates();
    let mut dx = [[0.0; STATE_DIM]; 2];
    dx[0][idx::XI] = 1.0;
    dx[0][idx::W3] = 1.0 / e1;
    dx[0][idx::W4] = 1.0 / e2;
    dx[1][idx::THETA] = 1.0;
    dx[1][idx::W1] = 1.0 / e1;
    dx[1][idx::W2] = 1.0 / e2;
    let mut k = [[0.0; 2]; 2];
    for (a, row) in [idx::XI_RATE, idx::THETA_RATE].into_iter().enumerate() {
        for d in 0..2 {
            k[a][d] = (0..STATE_DIM).map(|c| j[(row, c)] * dx[d][c]).sum();
        }
    }
    ([f[idx::XI_RATE], f[idx::THETA_RATE]], k)
}

/// The closed interval of a coordinate in region `r` of its law (the real line for a smooth
/// law).
fn interval<T: Statics + ?Sized>(model: &T, dof: usize, r: Region) -> (f64, f64) {
    match model.surfaces(dof) {
        None => (f64::NEG_INFINITY, f64::INFINITY),
        Some([lo, hi]) => match r {
            BELOW => (f64::NEG_INFINITY, lo),
            INSIDE => (lo, hi),
            _ => (hi, f64::INFINITY),
        },
    }
}

/// Whether (ξ, θ) lies in the closure of `regions`, to rounding.
fn within<T: Statics + ?Sized>(model: &T, q: [f64; 2], regions: [Region; 2]) -> bool {
    (0..2).all(|d| {
        let (lo, hi) = interval(model, d, regions[d]);
        let slack = 1e-12 * (1.0 + abs(q[d]));
        q[d] >= lo - slack && q[d] <= hi + slack
    })
}

/// Seeds of Newton for the smooth nonlinear laws: the origin and ± each law's scale.
fn seeds<T: Statics + ?Sized>(model: &T) -> ([[f64; 2]; 5], usize) {
    let mut out = [[0.0; 2]; 5];
    let mut n = 1;
    for (d, law) in model.laws().iter().enumerate() {
        let scale = match *law {
            Law::Cubic { gamma } if gamma != 0.0 => 1.0 / sqrt(abs(gamma)),
            Law::Polynomial { gamma3, gamma5 } if gamma3 != 0.0 || gamma5 != 0.0 => {
                let s3 = if gamma3 != 0.0 { 1.0 / sqrt(abs(gamma3)) } else { f64::INFINITY };
                let s5 = if gamma5 != 0.0 { 1.0 / sqrt(sqrt(abs(gamma5))) } else { f64::INFINITY };
                s3.min(s5)
            }
            _ => continue,
        };
        for sign in [1.0, -1.0] {
            out[n][d] = sign * scale;
            n += 1;
        }
    }
    (out, n)
}

/// Every static equilibrium of `model` and the linear system of every region (module docs).
pub fn equilibria(model: &Model) -> Result<Equilibria, Error> {
    equilibria_of(model)
}

/// [`equilibria`] of any [`Statics`] (several modes: [`crate::ops::equilibria`]).
pub fn equilibria_of<T: Statics + ?Sized>(model: &T) -> Result<Equilibria, Error> {
    let mut out = Equilibria { regions: [None; MAX_REGIONS], equilibria: [None; MAX_EQUILIBRIA] };
    let choices = |d: usize| -> &'static [Region] {
        if model.surfaces(d).is_some() { &[BELOW, INSIDE, ABOVE] } else { &[INSIDE] }
    };
    let smooth_nonlinear = model.laws().iter().any(|l| l.is_smooth() && !l.is_linear());
    let (seed, n_seeds) = seeds(model);
    let mut n_regions = 0;
    let mut n_eq = 0;
    let mut push = |e: Equilibrium, out: &mut Equilibria| {
        let dup = out.equilibria.iter().flatten().any(|o| match (o.shape, e.shape) {
            (Shape::Point(a), Shape::Point(b)) => {
                abs(a[idx::XI] - b[idx::XI]) <= 1e-10 * (1.0 + abs(a[idx::XI]))
                    && abs(a[idx::THETA] - b[idx::THETA]) <= 1e-10 * (1.0 + abs(a[idx::THETA]))
            }
            (a, b) => a == b,
        });
        if !dup && n_eq < MAX_EQUILIBRIA {
            out.equilibria[n_eq] = Some(e);
            n_eq += 1;
        }
    };
    for &r0 in choices(0) {
        for &r1 in choices(1) {
            let regions = [r0, r1];
            out.regions[n_regions] = Some(RegionSystem { regions, linear: model.region_linear(regions)? });
            n_regions += 1;

            let at = |q: [f64; 2]| -> Result<Linear, Error> { model.linear_at(q, regions) };

            if smooth_nonlinear {
                for s in &seed[..n_seeds] {
                    if let Some(q) = newton(model, *s, regions)
                        && within(model, q, regions)
                    {
                        let e = Equilibrium { shape: Shape::Point(model.state(q)), regions, linear: at(q)? };
                        push(e, &mut out);
                    }
                }
                continue;
            }
            // Affine in this region: S = K q + s with s = S(0).
            let (s, k) = model.statics([0.0; 2], regions);
            let det = k[0][0] * k[1][1] - k[0][1] * k[1][0];
            let norm2 = k.iter().flatten().map(|v| v * v).sum::<f64>();
            if abs(det) > NEUTRAL_TOL * norm2 {
                let q = [(-s[0] * k[1][1] + s[1] * k[0][1]) / det, (-s[1] * k[0][0] + s[0] * k[1][0]) / det];
                if within(model, q, regions) {
                    let e = Equilibrium { shape: Shape::Point(model.state(q)), regions, linear: at(q)? };
                    push(e, &mut out);
                }
            } else if let Some((a, b)) = line(model, k, s, regions) {
                let linear = at(a)?;
                let shape = if a == b {
                    Shape::Point(model.state(a))
                } else {
                    Shape::Continuum(model.state(a), model.state(b))
                };
                push(Equilibrium { shape, regions, linear }, &mut out);
            }
        }
    }
    // A point at the end of a continuum (found again in the neighbouring region's closure)
    // belongs to the continuum.
    let continua = out.equilibria;
    for slot in out.equilibria.iter_mut() {
        if let Some(Equilibrium { shape: Shape::Point(x), .. }) = slot {
            let on = continua.iter().flatten().any(|c| match c.shape {
                Shape::Continuum(a, b) => on_segment(x, &a, &b),
                Shape::Point(_) => false,
            });
            if on {
                *slot = None;
            }
        }
    }
    Ok(out)
}

/// Whether `x` lies on the segment from `a` to `b` in (ξ, θ), to rounding.
fn on_segment(x: &State, a: &State, b: &State) -> bool {
    let (i, t) = (idx::XI, idx::THETA);
    let d = [b[i] - a[i], b[t] - a[t]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let s = ((x[i] - a[i]) * d[0] + (x[t] - a[t]) * d[1]) / len2;
    let gap = [x[i] - a[i] - s * d[0], x[t] - a[t] - s * d[1]];
    let tol = 1e-9 * sqrt(len2);
    (-1e-9..=1.0 + 1e-9).contains(&s) && abs(gap[0]) <= tol && abs(gap[1]) <= tol
}

/// The segment of {q : K q + s = 0} (K of rank 1) inside the region's box, if it is consistent
/// and bounded there.
fn line<T: Statics + ?Sized>(
    model: &T,
    k: [[f64; 2]; 2],
    s: [f64; 2],
    regions: [Region; 2],
) -> Option<([f64; 2], [f64; 2])> {
    // The larger row of K states the one condition n·q = −s_i; the other row must agree.
    let rows = [k[0][0] * k[0][0] + k[0][1] * k[0][1], k[1][0] * k[1][0] + k[1][1] * k[1][1]];
    let i = if rows[0] >= rows[1] { 0 } else { 1 };
    let o = 1 - i;
    let scale = sqrt(rows[0].max(rows[1]));
    if scale == 0.0 {
        return None; // No static stiffness at all: nothing holds the wing.
    }
    let n = [k[i][0] / scale, k[i][1] / scale];
    let c = -s[i] / scale;
    // Consistency of the other row k_o = ρ k_i: its constant must be s_o = ρ s_i.
    let rho = (k[o][0] * n[0] + k[o][1] * n[1]) / scale;
    if abs(s[o] - rho * s[i]) > 1e-9 * (abs(s[o]) + abs(s[i])) + 1e-15 * scale {
        return None;
    }
    // q = p + t v with p the closest point to the origin, v ⟂ n.
    let p = [c * n[0], c * n[1]];
    let v = [-n[1], n[0]];
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for d in 0..2 {
        let (a, b) = interval(model, d, regions[d]);
        if abs(v[d]) < 1e-14 {
            if p[d] < a || p[d] > b {
                return None;
            }
            continue;
        }
        let (t1, t2) = ((a - p[d]) / v[d], (b - p[d]) / v[d]);
        lo = lo.max(t1.min(t2));
        hi = hi.min(t1.max(t2));
    }
    if !(lo.is_finite() && hi.is_finite()) || lo > hi {
        return None;
    }
    Some(([p[0] + lo * v[0], p[1] + lo * v[1]], [p[0] + hi * v[0], p[1] + hi * v[1]]))
}

/// Newton on S(q) = 0 in `regions` from `q`.
fn newton<T: Statics + ?Sized>(model: &T, mut q: [f64; 2], regions: [Region; 2]) -> Option<[f64; 2]> {
    for _ in 0..NEWTON_ITERATIONS {
        let (s, k) = model.statics(q, regions);
        let det = k[0][0] * k[1][1] - k[0][1] * k[1][0];
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let dq = [(-s[0] * k[1][1] + s[1] * k[0][1]) / det, (-s[1] * k[0][0] + s[0] * k[1][0]) / det];
        q = [q[0] + dq[0], q[1] + dq[1]];
        if !(q[0].is_finite() && q[1].is_finite()) {
            return None;
        }
        if abs(dq[0]) + abs(dq[1]) <= NEWTON_TOL * (1.0 + abs(q[0]) + abs(q[1])) {
            return Some(q);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::{Case, SpringLaw};
    use crate::model::Aeroelastic;

    fn model(case: &Case, ratio: f64) -> Model {
        let sys = Aeroelastic::new(case).unwrap();
        let f = crate::flutter::flutter_of(&sys, &crate::flutter::FlutterOptions::default()).unwrap();
        sys.at_speed(ratio * f.speed).unwrap()
    }

    /// Every reported equilibrium is a zero of the right-hand side (both ends of a continuum,
    /// and its midpoint).
    fn assert_at_rest(m: &Model, e: &Equilibria) {
        for eq in e.equilibria() {
            let pts: [State; 3] = match eq.shape {
                Shape::Point(x) => [x; 3],
                Shape::Continuum(a, b) => [a, b, core::array::from_fn(|i| 0.5 * (a[i] + b[i]))],
            };
            for x in pts {
                let f = m.rhs(&x, [0.0; 2]);
                assert!(f.iter().all(|v| abs(*v) < 1e-12), "{eq:?}: F = {f:?}");
            }
        }
    }

    #[test]
    fn quarter_chord_freeplay_is_a_continuum_across_the_gap() {
        let m = model(&Case::lee_1997_freeplay(), 0.55);
        let e = equilibria(&m).unwrap();
        assert_at_rest(&m, &e);
        assert_eq!(e.equilibria().count(), 1, "{e:?}");
        let eq = *e.equilibria().next().unwrap();
        let Shape::Continuum(a, b) = eq.shape else { panic!("{eq:?}") };
        let gap = m.surfaces(1).unwrap();
        let (lo, hi) = (a[idx::THETA].min(b[idx::THETA]), a[idx::THETA].max(b[idx::THETA]));
        assert!(abs(lo - gap[0]) < 1e-15 && abs(hi - gap[1]) < 1e-15, "{lo} {hi} {gap:?}");
        // In the gap there is no pitch stiffness: a zero eigenvalue (the continuum's direction),
        // and at this speed a real unstable root as well (the gap's system diverges; the LCO lives
        // between it and the stable outer system). Outside the gap the system is the outer linear
        // one, stable below U_L.
        assert!(eq.linear.zero_eigenvalue, "{eq:?}");
        assert_eq!(eq.linear.stability, Stability::Divergence);
        for r in e.regions() {
            if r.regions[1] == INSIDE {
                assert_eq!(r.linear, eq.linear);
            } else {
                assert_eq!(r.linear.stability, Stability::Stable, "{r:?}");
                assert!(!r.linear.zero_eigenvalue);
            }
        }
        // At 0.2 U_L the gap's system flutters instead.
        let slow = equilibria(&model(&Case::lee_1997_freeplay(), 0.2)).unwrap();
        let gap_system = slow.regions().find(|r| r.regions[1] == INSIDE).unwrap();
        assert_eq!(gap_system.linear.stability, Stability::Flutter, "{gap_system:?}");
    }

    /// With the elastic axis off the quarter chord, or with a bilinear inner spring, the gap's
    /// equilibria are isolated again, and with M = 1 the only one is the origin.
    #[test]
    fn the_continuum_needs_zero_stiffness_about_the_quarter_chord() {
        let mut case = Case::lee_1997_freeplay();
        case.springs.pitch.inner_ratio = 0.3;
        let m = model(&case, 0.55);
        let e = equilibria(&m).unwrap();
        assert_at_rest(&m, &e);
        assert!(e.equilibria().all(|q| matches!(q.shape, Shape::Point(_))), "{e:?}");
        case.springs.pitch.inner_ratio = 1.0;
        case.springs.pitch.gap_start = 0.0;
        let m = model(&case, 0.55);
        let e = equilibria(&m).unwrap();
        let only: [State; 1] = [match e.equilibria().next().unwrap().shape {
            Shape::Point(x) => x,
            s => panic!("{s:?}"),
        }];
        assert_eq!(e.equilibria().count(), 1);
        assert!(only[0].iter().all(|v| abs(*v) < 1e-15), "{only:?}");
    }

    #[test]
    fn preload_moves_the_isolated_equilibrium() {
        let mut case = Case::lee_1997_freeplay();
        case.section.a = -0.3; // aerodynamic moment depends on θ: isolated equilibria
        case.springs.pitch = SpringLaw { preload: 1.0, ..SpringLaw::freeplay(0.5) };
        let m = model(&case, 0.5);
        let e = equilibria(&m).unwrap();
        assert_at_rest(&m, &e);
        let n = e.equilibria().count();
        assert!(n >= 1, "no equilibrium");
        assert!(e.equilibria().all(|q| matches!(q.shape, Shape::Point(_))));
    }

    #[test]
    fn softening_cubic_has_three_equilibria() {
        let mut case = Case::lee_1997();
        case.springs.gamma_alpha = -10.0;
        let m = model(&case, 0.5);
        let e = equilibria(&m).unwrap();
        assert_at_rest(&m, &e);
        assert_eq!(e.equilibria().count(), 3);
        // The origin is stable below flutter; the softened outer ones diverge.
        for q in e.equilibria() {
            let Shape::Point(x) = q.shape else { panic!() };
            let want = if x[idx::THETA] == 0.0 { Stability::Stable } else { Stability::Divergence };
            assert_eq!(q.linear.stability, want, "{q:?}");
        }
    }
}
