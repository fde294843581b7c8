//! The largest Lyapunov exponent by Benettin's method (Benettin, Galgani, Giorgilli & Strelcyn
//! 1980): a trajectory x(τ) and a tangent vector v(τ) of the variational equations
//!
//! ```text
//! x′ = F(x),   v′ = J(x) v,
//! ```
//!
//! integrated together by RK4; every [`RENORMALISE_STEPS`] steps |v| is reset to 1 and ln |v|
//! accumulated, so that
//!
//! ```text
//! λ = (1/T) Σ ln |v(τ_k)|   over the renormalisations in a time T after a transient.
//! ```
//!
//! λ > 0 is chaos, λ ≈ 0 a limit cycle or a torus (the direction along the flow neither grows
//! nor shrinks), λ < 0 an equilibrium. No allocation; generic over the state dimension.

use crate::error::Error;
use crate::math::{ln, sqrt};
use crate::model::{Model, STATE_DIM, State};
use crate::restoring::Region;

/// Steps between renormalisations of the tangent vector: |v| grows at most by e^(λ_max h K),
/// far from overflow for any bounded motion resolved by the step h.
pub const RENORMALISE_STEPS: usize = 10;

/// Settings of [`largest_exponent`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LyapunovOptions {
    /// RK4 step.
    pub dt: f64,
    /// Time integrated before the average starts (the tangent vector aligns with the leading
    /// direction).
    pub transient: f64,
    /// Time over which ln |v| is averaged.
    pub duration: f64,
}

/// Default averaging time of the aeroelastic exponent, τ: on a limit cycle the average tends to
/// 0 as (ln of the tangent's swing along the orbit)/T, below 1e-4 per τ over 2 × 10⁴ τ for the
/// presets' orbits (periods of 50-100 τ).
pub const DEFAULT_DURATION: f64 = 20_000.0;

/// Default transient of the aeroelastic exponent, τ: the tangent vector turns onto the leading
/// direction within a few of the slowest decay times.
pub const DEFAULT_TRANSIENT: f64 = 2_000.0;

/// Most steps of one exponent (a cap on the work a request can ask for).
pub const MAX_STEPS: f64 = 1e9;

/// The largest Lyapunov exponent of x′ = `rhs`(x) from `x0`, with `jvp`(x, v) = J(x) v.
pub fn largest_exponent<const N: usize>(
    rhs: impl Fn(&[f64; N]) -> [f64; N],
    jvp: impl Fn(&[f64; N], &[f64; N]) -> [f64; N],
    x0: &[f64; N],
    options: &LyapunovOptions,
) -> Result<f64, Error> {
    check(options)?;
    let o = options;
    let h = o.dt;
    let step = |x: &mut [f64; N], v: &mut [f64; N]| {
        let axpy = |a: &[f64; N], s: f64, b: &[f64; N]| core::array::from_fn::<f64, N, _>(|i| a[i] + s * b[i]);
        let (k1x, k1v) = (rhs(x), jvp(x, v));
        let (x2, v2) = (axpy(x, 0.5 * h, &k1x), axpy(v, 0.5 * h, &k1v));
        let (k2x, k2v) = (rhs(&x2), jvp(&x2, &v2));
        let (x3, v3) = (axpy(x, 0.5 * h, &k2x), axpy(v, 0.5 * h, &k2v));
        let (k3x, k3v) = (rhs(&x3), jvp(&x3, &v3));
        let (x4, v4) = (axpy(x, h, &k3x), axpy(v, h, &k3v));
        let (k4x, k4v) = (rhs(&x4), jvp(&x4, &v4));
        for i in 0..N {
            x[i] += h / 6.0 * (k1x[i] + 2.0 * k2x[i] + 2.0 * k3x[i] + k4x[i]);
            v[i] += h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
        }
    };
    benettin(step, x0, o)
}

/// Checks `options` ([`Error::InvalidArgument`] naming the setting).
fn check(o: &LyapunovOptions) -> Result<(), Error> {
    let positive = |name: &'static str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(Error::InvalidArgument { name, value: v, allowed: "must be a finite number > 0" })
        }
    };
    positive("dt", o.dt)?;
    positive("duration", o.duration)?;
    if !(o.transient.is_finite() && o.transient >= 0.0) {
        return Err(Error::InvalidArgument { name: "transient", value: o.transient, allowed: "must be >= 0" });
    }
    let steps = |t: f64| libm::ceil(t / o.dt);
    if steps(o.transient) + steps(o.duration) > MAX_STEPS {
        return Err(Error::InvalidArgument {
            name: "duration",
            value: o.duration,
            allowed: "needs more than 1e9 steps: shorten it or take a longer dt",
        });
    }
    Ok(())
}

/// Benettin's average with `step`(x, v) advancing the trajectory and its tangent by one step
/// of `options.dt` (checked by the caller).
fn benettin<const N: usize>(
    mut step: impl FnMut(&mut [f64; N], &mut [f64; N]),
    x0: &[f64; N],
    options: &LyapunovOptions,
) -> Result<f64, Error> {
    let o = options;
    let h = o.dt;
    let steps = |t: f64| libm::ceil(t / o.dt);
    let (transient, blocks) = (steps(o.transient) as usize, (steps(o.duration) as usize).div_ceil(RENORMALISE_STEPS));
    let mut x = *x0;
    let mut v = [0.0; N];
    // A start with a component along every direction.
    for (i, vi) in v.iter_mut().enumerate() {
        *vi = 1.0 / sqrt(N as f64) * if i % 2 == 0 { 1.0 } else { -1.0 };
    }
    let normalise = |v: &mut [f64; N]| -> f64 {
        let n = sqrt(v.iter().map(|a| a * a).sum());
        v.iter_mut().for_each(|a| *a /= n);
        n
    };
    let bad = |tau: f64| Error::NoConvergence {
        what: "Lyapunov exponent (the trajectory or its tangent left the finite numbers: the motion diverges)",
        iterations: libm::round(tau / h) as usize,
        residual: f64::NAN,
    };
    for k in 0..transient {
        step(&mut x, &mut v);
        if k % RENORMALISE_STEPS == RENORMALISE_STEPS - 1 {
            let n = normalise(&mut v);
            if !(n.is_finite() && n > 0.0 && x.iter().all(|a| a.is_finite())) {
                return Err(bad(k as f64 * h));
            }
        }
    }
    normalise(&mut v);
    let mut sum = 0.0;
    for b in 0..blocks {
        for _ in 0..RENORMALISE_STEPS {
            step(&mut x, &mut v);
        }
        let n = normalise(&mut v);
        if !(n.is_finite() && n > 0.0 && x.iter().all(|a| a.is_finite())) {
            return Err(bad(o.transient + (b * RENORMALISE_STEPS) as f64 * h));
        }
        sum += ln(n);
    }
    Ok(sum / ((blocks * RENORMALISE_STEPS) as f64 * h))
}

/// The largest Lyapunov exponent of the aeroelastic model (unforced) from `x0`, per unit τ.
///
/// With a piecewise-linear spring the trajectory takes the event-located steps of
/// [`crate::integrate::located_step`] and the tangent vector the same sub-steps, each on its
/// region's Jacobian (the outer J plus the region's slope, [`Model::spring_tangent_in`]). No
/// jump of the tangent is needed at a crossing: the saltation matrix
/// S = I + (F⁺ − F⁻) nᵀ / (nᵀ F⁻) of a switching surface with normal n is the identity, since the
/// restoring law is continuous there and so is F (F⁺ = F⁻ on the surface).
pub fn model_exponent(model: &Model, x0: &State, options: &LyapunovOptions) -> Result<f64, Error> {
    if model.is_piecewise() {
        check(options)?;
        let h = options.dt;
        return benettin(|x: &mut State, v: &mut State| (*x, *v) = located_pair(model, h, x, v), x0, options);
    }
    largest_exponent::<STATE_DIM>(
        |x| model.rhs(x, [0.0, 0.0]),
        |x, v| {
            let j = model.jacobian(x);
            core::array::from_fn(|r| (0..STATE_DIM).map(|c| j[(r, c)] * v[c]).sum())
        },
        x0,
        options,
    )
}

/// One RK4 step of length `h` of the trajectory `x` and its tangent `v` on the fields of
/// `regions` (unforced).
#[inline]
fn region_pair_step(m: &Model, x: &State, v: &State, h: f64, regions: [Region; 2]) -> (State, State) {
    let axpy = |a: &State, s: f64, b: &State| core::array::from_fn::<f64, STATE_DIM, _>(|i| a[i] + s * b[i]);
    let f = |x: &State, v: &State| {
        (m.rhs_in(x, [0.0, 0.0], regions), m.variational_rhs(v, &m.spring_tangent_in(x, regions)))
    };
    let (k1x, k1v) = f(x, v);
    let (k2x, k2v) = f(&axpy(x, 0.5 * h, &k1x), &axpy(v, 0.5 * h, &k1v));
    let (k3x, k3v) = f(&axpy(x, 0.5 * h, &k2x), &axpy(v, 0.5 * h, &k2v));
    let (k4x, k4v) = f(&axpy(x, h, &k3x), &axpy(v, h, &k3v));
    let sixth = h / 6.0;
    (
        core::array::from_fn(|i| x[i] + sixth * (k1x[i] + 2.0 * (k2x[i] + k3x[i]) + k4x[i])),
        core::array::from_fn(|i| v[i] + sixth * (k1v[i] + 2.0 * (k2v[i] + k3v[i]) + k4v[i])),
    )
}

/// [`crate::integrate::located_step`] (unforced) for the trajectory `x` with its tangent `v`
/// carried along the same sub-steps.
fn located_pair(m: &Model, h: f64, x: &State, v: &State) -> (State, State) {
    let mut regions = m.regions(x);
    let (mut xo, mut vo) = region_pair_step(m, x, v, h, regions);
    let surfaces = m.switching_surfaces();
    let (mut xs, mut vs, mut span) = (*x, *v, h);
    let mut n = 0;
    while let Some((t, dof, to)) = crate::integrate::next_switch(&xs, &xo, span, regions, surfaces) {
        n += 1;
        let h1 = t * span;
        if h1 > 0.0 {
            (xs, vs) = region_pair_step(m, &xs, &vs, h1, regions);
            span -= h1;
        }
        regions[dof] = to;
        if span <= 0.0 {
            return (xs, vs);
        }
        (xo, vo) = region_pair_step(m, &xs, &vs, span, regions);
        if n >= crate::integrate::MAX_SWITCHES_PER_STEP {
            break;
        }
    }
    (xo, vo)
}

/// [`model_exponent`] of several modes: the 4(N + M)-state [`crate::modal::ModalModel`]
/// (unforced) with its Jacobian, the tangent vector carried along the same event-located
/// sub-steps for a piecewise-linear spring (no saltation, as there).
pub fn modal_exponent<const S: usize>(
    model: &crate::modal::ModalModel<S>,
    x0: &[f64; S],
    options: &LyapunovOptions,
) -> Result<f64, Error> {
    let none = [0.0; crate::galerkin::MAX_DOF];
    let times = |j: &[[f64; S]; S], v: &[f64; S]| -> [f64; S] {
        core::array::from_fn(|r| (0..S).map(|c| j[r][c] * v[c]).sum())
    };
    if crate::integrate::Dynamics::<S>::piecewise(model) {
        check(options)?;
        let h = options.dt;
        let pair = |x: &[f64; S], v: &[f64; S], h: f64, regions: [Region; 2]| -> ([f64; S], [f64; S]) {
            let axpy = |a: &[f64; S], s: f64, b: &[f64; S]| core::array::from_fn::<f64, S, _>(|i| a[i] + s * b[i]);
            let f = |x: &[f64; S], v: &[f64; S]| {
                (model.rhs_in(x, &none, 1.0, regions), times(&model.jacobian_in(x, regions), v))
            };
            let (k1x, k1v) = f(x, v);
            let (k2x, k2v) = f(&axpy(x, 0.5 * h, &k1x), &axpy(v, 0.5 * h, &k1v));
            let (k3x, k3v) = f(&axpy(x, 0.5 * h, &k2x), &axpy(v, 0.5 * h, &k2v));
            let (k4x, k4v) = f(&axpy(x, h, &k3x), &axpy(v, h, &k3v));
            let sixth = h / 6.0;
            (
                core::array::from_fn(|i| x[i] + sixth * (k1x[i] + 2.0 * (k2x[i] + k3x[i]) + k4x[i])),
                core::array::from_fn(|i| v[i] + sixth * (k1v[i] + 2.0 * (k2v[i] + k3v[i]) + k4v[i])),
            )
        };
        let surfaces = crate::integrate::Dynamics::<S>::surfaces_of(model);
        let located = |x: &mut [f64; S], v: &mut [f64; S]| {
            let mut regions = model.regions(x);
            let (mut xo, mut vo) = pair(x, v, h, regions);
            let (mut xs, mut vs, mut span) = (*x, *v, h);
            let mut n = 0;
            while let Some((t, dof, to)) = crate::integrate::next_switch(&xs, &xo, span, regions, surfaces) {
                n += 1;
                let h1 = t * span;
                if h1 > 0.0 {
                    (xs, vs) = pair(&xs, &vs, h1, regions);
                    span -= h1;
                }
                regions[dof] = to;
                if span <= 0.0 {
                    (xo, vo) = (xs, vs);
                    break;
                }
                (xo, vo) = pair(&xs, &vs, span, regions);
                if n >= crate::integrate::MAX_SWITCHES_PER_STEP {
                    break;
                }
            }
            (*x, *v) = (xo, vo);
        };
        return benettin(located, x0, options);
    }
    // Smooth springs: J(x) v = J₀ v + the springs' tangent (3γy² + 5γ₅y⁴) v_y of ξ₁ and θ₁ in
    // every acceleration row, J₀ formed once.
    let j0 = model.linear_matrix();
    let (gamma, gamma5) = model.spring_constants();
    let map = *model.excess_map();
    let counts = model.counts();
    let jvp = |x: &[f64; S], v: &[f64; S]| {
        let mut out = times(&j0, v);
        for (dof, c) in [0usize, 2].into_iter().enumerate() {
            let y = x[c];
            let t = 3.0 * gamma[dof] * y * y + 5.0 * gamma5[dof] * y * y * y * y;
            for (r, m) in map.iter().enumerate().take(counts.dof()) {
                out[counts.slots(r)[1]] += m[dof] * t * v[c];
            }
        }
        out
    };
    largest_exponent::<S>(|x| model.rhs(x, &none), jvp, x0, options)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lorenz (σ = 10, ρ = 28, β = 8/3): λ_max = 0.9056 (Sprott, *Chaos and Time-Series
    /// Analysis*, 2003, Table A.1).
    #[test]
    fn lorenz_exponent() {
        let (s, r, b) = (10.0, 28.0, 8.0 / 3.0);
        let rhs = |x: &[f64; 3]| [s * (x[1] - x[0]), x[0] * (r - x[2]) - x[1], x[0] * x[1] - b * x[2]];
        let jvp = |x: &[f64; 3], v: &[f64; 3]| {
            [s * (v[1] - v[0]), (r - x[2]) * v[0] - v[1] - x[0] * v[2], x[1] * v[0] + x[0] * v[1] - b * v[2]]
        };
        let o = LyapunovOptions { dt: 0.005, transient: 50.0, duration: 2000.0 };
        let l = largest_exponent(rhs, jvp, &[1.0, 1.0, 1.0], &o).unwrap();
        assert!((l - 0.9056).abs() < 0.02 * 0.9056, "{l}");
    }

    #[test]
    fn bad_settings_are_refused() {
        let rhs = |x: &[f64; 1]| [-x[0]];
        let jvp = |_: &[f64; 1], v: &[f64; 1]| [-v[0]];
        for o in [
            LyapunovOptions { dt: 0.0, transient: 1.0, duration: 1.0 },
            LyapunovOptions { dt: 0.1, transient: -1.0, duration: 1.0 },
            LyapunovOptions { dt: 0.1, transient: 1.0, duration: f64::NAN },
            LyapunovOptions { dt: 1e-9, transient: 1.0, duration: 1e3 },
        ] {
            assert!(matches!(largest_exponent(rhs, jvp, &[1.0], &o), Err(Error::InvalidArgument { .. })));
        }
        // x′ = −x: λ = −1.
        let o = LyapunovOptions { dt: 0.01, transient: 1.0, duration: 10.0 };
        assert!((largest_exponent(rhs, jvp, &[1.0], &o).unwrap() + 1.0).abs() < 1e-6);
    }
}
