#!/usr/bin/env python3
"""Derive the equation coefficients A1..A12, B1..B12 of MODEL.md §4 from first principles.

Nothing of the coefficient table is typed in for the derivation: the equations of motion are
built symbolically (sympy) from the energies and the strip-theory loads, projected on the modes,
made dimensionless and then read off term by term. The MODEL.md table is typed once, in
``model_md_table``, and used only to compare with the result.

Conventions (MODEL.md §1). h plunge positive down, α pitch positive nose up, lift L positive
up, moment M about the elastic axis (EA) positive nose up. y runs along the EA from the root
(0) to the tip (l), η = y/l. Single-mode Galerkin (several modes: step 7): h = b φ_h(η) ξ,
α = φ_α(η) θ. Reduced time τ = U_n t/b, with U_n = U cos Λ and U_s = U sin Λ = U_n tan Λ; ′ is
d/dτ.

Steps, one function each:

1. Structure (``structural_densities``). Spanwise densities of the kinetic energy
   T = ½∫[m(ḣ + b x_α α̇)² + I_cg α̇²]dy, the strain energy V = ½∫[EI h″² + GJ α′²]dy and the
   Rayleigh dissipation D = ½∫[C_h ḣ² + C_α α̇²]dy (paper Eqs. 9-11). Since ξ, θ do not depend
   on η, the Euler-Lagrange operator d/dt ∂/∂q̇ − ∂/∂q (+ ∂/∂q̇ of D, + ∂/∂q of V; Eqs. 7-8 with
   the dissipation differentiated by the rate, as Rayleigh's function must be) is applied to the
   densities and the span integral is taken afterwards. The stiffness (from V) is kept apart: it
   becomes the lumped G_ξ, G_α terms.
2. Loads (``section_loads``). Strip theory normal to the EA: every time derivative is
   D = ∂/∂t + U_s ∂/∂y = (U_n/b)∂τ + (U_n tan Λ/l)∂η. Downwash at ¾ chord
   w = Dh + U_n α + b(½ − a)Dα; lift and moment of MODEL.md §3 with the Wagner response
   w(0)φ(τ) + ∫₀^τ φ(τ−σ) dw/dσ dσ. ``wagner_response`` integrates it by parts (``by_parts``)
   to φ(0)w(τ) + ∫φ′(τ−σ)w(σ)dσ, splits φ′ into its exponentials and turns each exponential
   convolution into lag states (``exponential_lag``): ∫e^(−ε(τ−σ))q dσ is the lag state of q,
   and ∫e^(−ε(τ−σ))q′ dσ = q − e^(−ετ)q(0) − ε·(lag state), again by parts. Lag states:
   w1, w2 of θ with ε1, ε2; w3, w4 of ξ with ε1, ε2 (paper Eq. 23).
3. Projection (``generalised_forces``, ``span_integral``). Virtual work of the loads,
   δW = ∫(−L δh + M δα)dy (the minus sign because lift is up and h is down), gives
   Q_ξ = −b l∫Lφ_h dη and Q_θ = l∫Mφ_α dη. Every span integral is expanded into terms
   (coefficient) × (product of two mode factors); each product is put under a placeholder
   ∫₀¹ … dη and the placeholder is identified with its constant c1..c13 (MODEL.md §2). An
   integral with no constant is an error.
4. Nondimensionalisation (``nondimensionalise``). μ = m/(πρb²), I_α = I_cg + m b² x_α² =
   m b² r_α², ω_h² = c1 EI/(c3 m l⁴), ω_α² = c2 GJ/(c4 I_α l²), ω̄ = ω_h/ω_α,
   U_n* = U_n/(b ω_α), κ = (b/l) tan Λ, damping in the 2ζω convention C_h = 2ζ_ξ ω_h m,
   C_α = 2ζ_α ω_α I_α (so the mass-normalised equations carry 2ζ_ξω_h c3 and 2ζ_αω_α c4). The
   plunge equation (coordinate ξ, structural inertia m l b² c3 ξ̈ = m l U_n² c3 ξ″) is divided
   by m l U_n², which is the paper's division of the h-equation by m l U_n²/b; the pitch
   equation (inertia I_α l c4 θ̈) by m l r_α² U_n².
5. Coefficients (``equation_coefficients``). The dimensionless left-hand side is linear in
   ξ″, θ″, ξ′, θ′, ξ, θ, w1..w4 and the initial values ξ(0), θ(0); the latter come with
   e^(−ε_j τ) and must add up to a multiple of φ′(τ), which moves to the right-hand side as
   A12, B12. The stiffness from V gives A11 = c3(ω̄/U_n*)², B11 = c4/U_n*² (the linear
   structural stiffness is β times these).

6. Restoring laws (``restoring_laws``). The piecewise-linear law of Price, Alighanbari & Lee
   (1995) is typed once, as they write G(x)/β region by region; the affine pieces of the
   excess e(x) = G(x) − βx that the model evaluates (e = p_r + q_r x in region r) are read off
   it, its continuity at both switching surfaces is proven (so the vector field does not jump
   and the saltation matrix of the monodromy is the identity), and its describing function
   (the first-harmonic equivalent stiffness of G over β for x = A sin φ about a centred gap,
   N(A) = (1/(πAβ))∫₀^{2π} G(A sin φ) sin φ dφ, arc by arc) is integrated symbolically. The fixture holds
   p_r, q_r and N(A) at random parameter sets.
7. Several modes (``Modes``, ``several_modes``, ``derive_equations``, ``check_linearity``).
   Steps 1-5 take the Galerkin basis as their argument: h = b Σ_i φ_h,i(η) ξ_i(τ),
   α = Σ_j φ_α,j(η) θ_j(τ) (1 ≤ N, M ≤ 4), the Euler-Lagrange operator and the virtual work
   taken per coordinate, so that φ_h,i is the test function of plunge equation i and φ_α,j that
   of pitch equation j; one pair of lag states per coordinate (q_k with ε1 and with ε2); every
   span integral identified as a mode-pair integral ∫φ_{e,i} dⁿφ_{f,k}/dηⁿ (``PAIR_ROLES`` "efn",
   e the family of the test function, f that of the trial mode, n = 0, 1, 2) or one of the
   stiffness integrals ∫φ_h,i″φ_h,k″, ∫φ_α,j′φ_α,l′; ω_h and ω_α the Rayleigh frequencies of
   bending mode 1 and torsion mode 1 (c1, c3 and c2, c4 of those modes in step 4). The
   single-mode derivation is the instance N = M = 1 (``single_mode``, whose mode-pair integrals
   are c1..c13, ``ROLE_TO_CONSTANT``). For N = M = 2 with generic (undefined) shapes the script
   asserts that the single-mode coefficients are homogeneous linear in c1..c13 and that every
   entry is its single-mode coefficient with c → mode-pair integral: c3, c6, c8 → hh0, hh1, hh2
   (plunge equation, plunge unknown), c5, c7, c9 → ha0, ha1, ha2, c5, c10, c12 → ah0, ah1, ah2,
   c4, c11, c13 → aa0, aa1, aa2, and A11 → (ω̄/U_n*)²(c3/c1)|mode 1·khh, B11 →
   (c4/c2)|mode 1·kaa/U_n*². The fixture's "multimode" cases hold the matrices of the several-mode
   derivation itself (not of that substitution) for cantilever modes: bending mode 1 at the
   case's β₁, mode n ≥ 2 at the root of 1 + cos β cosh β = 0 near (2n − 1)π/2, torsion mode j
   sin((2j − 1)πη/2).

Numbers: c1..c13 for the cantilever modes (mpmath.quad at 30 digits) and for section modes
(φ_h = φ_α = 1), the mode-pair integrals of step 7 likewise, and the coefficients evaluated
from the derived expressions at 30 digits.

Usage:
  derive_coefficients.py                 print the derivation and the comparison with MODEL.md
  derive_coefficients.py --fixture PATH  write the JSON fixture read by tests/coefficients.rs
  derive_coefficients.py --check PATH    exit 1 if PATH differs from a fresh fixture
"""

import argparse
import json
import math
import random
import sys

import mpmath
import sympy as sp

GENERATOR = "tools/derive_coefficients.py"
DIGITS = 30
SEED = 2015
CASES = 8
CHECK_TOLERANCE = 1e-14

mpmath.mp.dps = DIGITS

# Independent variables: physical time, reduced time, span station, convolution variable, lag.
t, tau, eta, sigma, s = sp.symbols("t tau eta sigma s", real=True)

# Dimensional quantities.
m, I_cg, I_alpha, b, l, EI, GJ, C_h, C_alpha, rho, U_n, omega_h, omega_alpha = sp.symbols(
    "m I_cg I_alpha b l EI GJ C_h C_alpha rho U_n omega_h omega_alpha", positive=True
)
sweep = sp.Symbol("Lambda", real=True)

# Dimensionless parameters (the fixture inputs, with κ in place of sweep and span ratio).
mu, r_alpha, omega_ratio, speed, C = sp.symbols("mu r_alpha omega_bar U_n_star C", positive=True)
a, x_alpha, kappa = sp.symbols("a x_alpha kappa", real=True)
zeta_xi, zeta_alpha, psi1, psi2, eps1, eps2 = sp.symbols(
    "zeta_xi zeta_alpha psi1 psi2 epsilon1 epsilon2", nonnegative=True
)
PARAMETERS = (mu, a, x_alpha, r_alpha, omega_ratio, zeta_xi, zeta_alpha, kappa, C, psi1, psi2, eps1, eps2, speed)

# Modal constants, lag states, time modes and mode shapes.
c = sp.symbols("c1:14", real=True)
w1, w2, w3, w4 = sp.symbols("w1:5", real=True)
LAG_STATES = {("theta", eps1): w1, ("theta", eps2): w2, ("xi", eps1): w3, ("xi", eps2): w4}
xi, theta = sp.Function("xi", real=True), sp.Function("theta", real=True)
phi_h, phi_alpha = sp.Function("phi_h")(eta), sp.Function("phi_alpha")(eta)

# MODEL.md §2: the integrands of c1..c13 over η ∈ [0, 1], derivatives in η.
MODAL_INTEGRANDS = (
    sp.diff(phi_h, eta, 2) ** 2,
    sp.diff(phi_alpha, eta) ** 2,
    phi_h**2,
    phi_alpha**2,
    phi_h * phi_alpha,
    sp.diff(phi_h, eta) * phi_h,
    sp.diff(phi_alpha, eta) * phi_h,
    sp.diff(phi_h, eta, 2) * phi_h,
    sp.diff(phi_alpha, eta, 2) * phi_h,
    sp.diff(phi_h, eta) * phi_alpha,
    sp.diff(phi_alpha, eta) * phi_alpha,
    sp.diff(phi_h, eta, 2) * phi_alpha,
    sp.diff(phi_alpha, eta, 2) * phi_alpha,
)
INTEGRAL_TO_CONSTANT = {sp.Integral(f, (eta, 0, 1)): ck for f, ck in zip(MODAL_INTEGRANDS, c)}

# Mode-pair integrals (step 7). Role "efn": ∫ φ_{e,i} dⁿφ_{f,k}/dηⁿ, e the family of the test
# function (the equation), f that of the trial mode (the unknown), h bending and a torsion;
# "khh" ∫φ_h,i″φ_h,k″ and "kaa" ∫φ_α,j′φ_α,l′ from the strain energy. With one mode of each
# family every role is one of c1..c13 (ha0 and ah0 are both c5): ROLE_TO_CONSTANT.
PAIR_ROLES = ("hh0", "hh1", "hh2", "ha0", "ha1", "ha2", "ah0", "ah1", "ah2", "aa0", "aa1", "aa2", "khh", "kaa")
ROLE_TO_CONSTANT = dict(
    zip(PAIR_ROLES, (c[2], c[5], c[7], c[4], c[6], c[8], c[4], c[9], c[11], c[3], c[10], c[12], c[0], c[1]))
)


def pair_integrand(role, test, trial):
    """The integrand of a mode-pair role for test function `test` and trial mode `trial`."""
    if role == "khh":
        return sp.diff(test, eta, 2) * sp.diff(trial, eta, 2)
    if role == "kaa":
        return sp.diff(test, eta) * sp.diff(trial, eta)
    return test * sp.diff(trial, eta, int(role[2]))


class Modes:
    """The Galerkin basis h = b Σ φ_h,i(η) ξ_i(τ), α = Σ φ_α,j(η) θ_j(τ).

    `bending`, `torsion`: the mode functions of η (test functions of the plunge and pitch
    equations); `xis`, `thetas`: the coordinate functions; `lag_states`: {(coordinate name, ε):
    symbol}; `integrals`: {∫₀¹ product dη: symbol}, the identification used by ``span_integral``;
    `rayleigh`: the symbols (c1, c2, c3, c4) of bending mode 1 and torsion mode 1, which fix
    ω_h and ω_α. Coordinates are ordered q = [ξ_1..ξ_N, θ_1..θ_M], equations likewise.
    """

    def __init__(self, bending, torsion, xis, thetas, lag_states, integrals, rayleigh):
        self.bending, self.torsion = tuple(bending), tuple(torsion)
        self.xi, self.theta = tuple(xis), tuple(thetas)
        self.coordinates = self.xi + self.theta
        self.lag_states, self.integrals, self.rayleigh = lag_states, integrals, rayleigh
        # (family, index in family) of each coordinate and equation, in q order.
        self.slots = [("h", i) for i in range(len(self.xi))] + [("a", j) for j in range(len(self.theta))]

    def family(self, letter):
        return self.bending if letter == "h" else self.torsion

    def pair(self, role, i, k):
        """The symbol of the mode-pair integral `role` for test mode i and trial mode k."""
        test_family, trial_family = ("h", "h") if role == "khh" else ("a", "a") if role == "kaa" else role[:2]
        integrand = pair_integrand(role, self.family(test_family)[i], self.family(trial_family)[k])
        return self.integrals[sp.Integral(integrand, (eta, 0, 1))]


def pair_integral_table(bending, torsion, name):
    """{∫ product dη: symbol} for every role and mode pair; a product that two roles share
    (∫φ_h,i φ_h,k = ∫φ_h,k φ_h,i, ∫φ_h,i φ_α,l = ∫φ_α,l φ_h,i) gets the first role's symbol."""
    families = {"h": bending, "a": torsion}
    table = {}
    for role in PAIR_ROLES:
        test_family, trial_family = ("h", "h") if role == "khh" else ("a", "a") if role == "kaa" else role[:2]
        for i, test_mode in enumerate(families[test_family]):
            for k, trial_mode in enumerate(families[trial_family]):
                integral = sp.Integral(pair_integrand(role, test_mode, trial_mode), (eta, 0, 1))
                table.setdefault(integral, name(role, i, k))
    return table


def single_mode():
    """The single-mode basis of steps 1-5: φ_h, φ_α with ξ, θ, lag states w1..w4 and c1..c13."""
    generic = pair_integral_table([phi_h], [phi_alpha], lambda role, i, k: ROLE_TO_CONSTANT[role])
    assert generic == INTEGRAL_TO_CONSTANT, "the mode-pair roles of one mode are not c1..c13"
    return Modes([phi_h], [phi_alpha], [xi], [theta], LAG_STATES, INTEGRAL_TO_CONSTANT, c[:4])


def several_modes(n_bending, n_torsion):
    """N bending and M torsion modes with generic (undefined) shapes φ_h,i, φ_α,j."""
    bending = [sp.Function(f"phi_h{i}")(eta) for i in range(1, n_bending + 1)]
    torsion = [sp.Function(f"phi_alpha{j}")(eta) for j in range(1, n_torsion + 1)]
    xis = [sp.Function(f"xi{i}", real=True) for i in range(1, n_bending + 1)]
    thetas = [sp.Function(f"theta{j}", real=True) for j in range(1, n_torsion + 1)]
    lag_states = {
        (q.__name__, eps): sp.Symbol(f"w_{q.__name__}_{e}", real=True)
        for q in xis + thetas
        for e, eps in enumerate((eps1, eps2), 1)
    }
    integrals = pair_integral_table(
        bending, torsion, lambda role, i, k: sp.Symbol(f"{role}_{i + 1}_{k + 1}", real=True)
    )
    modes = Modes(bending, torsion, xis, thetas, lag_states, integrals, None)
    modes.rayleigh = tuple(modes.pair(role, 0, 0) for role in ("khh", "kaa", "hh0", "aa0"))
    return modes


# ---------------------------------------------------------------- step 1: structure


def d_dy(f, n=1):
    """∂ⁿf/∂yⁿ with y = l η."""
    return sp.diff(f, eta, n) / l**n


def displacements(modes, time):
    """h = b Σ φ_h,i ξ_i(time), α = Σ φ_α,j θ_j(time)."""
    h = b * sum(f * q(time) for f, q in zip(modes.bending, modes.xi))
    alpha = sum(f * q(time) for f, q in zip(modes.torsion, modes.theta))
    return h, alpha


def structural_densities(modes):
    """Euler-Lagrange on the spanwise densities of T, V and D (paper Eqs. 7-11), physical time.

    Returns {name: (inertia and damping, stiffness)} for every coordinate, per unit span.
    """
    h, alpha = displacements(modes, t)
    h_t, alpha_t = sp.diff(h, t), sp.diff(alpha, t)
    kinetic = (m * (h_t + b * x_alpha * alpha_t) ** 2 + I_cg * alpha_t**2) / 2
    potential = (EI * d_dy(h, 2) ** 2 + GJ * d_dy(alpha) ** 2) / 2
    dissipation = (C_h * h_t**2 + C_alpha * alpha_t**2) / 2
    equations = {}
    for q in (f(t) for f in modes.coordinates):
        q_t = sp.diff(q, t)
        inertia = sp.diff(sp.diff(kinetic, q_t), t) - sp.diff(kinetic, q) + sp.diff(dissipation, q_t)
        equations[q.func.__name__] = (inertia, sp.diff(potential, q))
    return equations


def to_reduced_time(expr, modes):
    """Rewrites the q(t) and their t-derivatives in τ = U_n t/b: d/dt = (U_n/b) d/dτ."""
    rules = {}
    for q in modes.coordinates:
        rules[q(t)] = q(tau)
        for n in (1, 2):
            rules[sp.Derivative(q(t), (t, n))] = (U_n / b) ** n * sp.Derivative(q(tau), (tau, n))
    return expr.xreplace(rules)


# ---------------------------------------------------------------- step 2: loads


def strip_derivative(f):
    """D = ∂/∂t + U_s ∂/∂y in reduced time: (U_n/b)∂f/∂τ + (U_n tan Λ/l)∂f/∂η."""
    return U_n / b * sp.diff(f, tau) + U_n * sp.tan(sweep) / l * sp.diff(f, eta)


def wagner(x):
    """R. T. Jones's Wagner function φ(x) = 1 − ψ1 e^(−ε1 x) − ψ2 e^(−ε2 x)."""
    return 1 - psi1 * sp.exp(-eps1 * x) - psi2 * sp.exp(-eps2 * x)


def by_parts(u, v):
    """∫₀^τ u ∂v/∂σ dσ = [u v]₀^τ + ∫₀^τ (−∂u/∂σ) v dσ: the boundary term and the new integrand."""
    uv = u * v
    return uv.subs(sigma, tau) - uv.subs(sigma, 0), -sp.diff(u, sigma) * v


def exponential_lag(w, eps, modes):
    """∫₀^τ e^(−ε(τ−σ)) w(σ) dσ for w linear in the q and q′ (coefficients may depend on η).

    ∫e^(−ε(τ−σ)) q dσ is the lag state of q; the rates are integrated by parts, which gives
    q(τ) − e^(−ετ) q(0) − ε·(lag state of q).
    """
    kernel = sp.exp(-eps * (tau - sigma))
    rules = {}
    for q in modes.coordinates:
        state = modes.lag_states[(q.__name__, eps)]
        boundary, integrand = by_parts(kernel, q(sigma))
        rate = sp.simplify(integrand / (kernel * q(sigma)))
        assert not rate.has(sigma, tau), rate
        rules[sp.Derivative(q(tau), tau)] = boundary + rate * state
        rules[q(tau)] = state
    return w.xreplace(rules)


def wagner_response(w, modes):
    """w(0)φ(τ) + ∫₀^τ φ(τ−σ) dw/dσ dσ in lag states, for a downwash w(τ) linear in the q, q′.

    By parts it is φ(0)w(τ) + ∫₀^τ φ′(τ−σ) w(σ) dσ; φ′ is a sum of exponentials, each of which
    ``exponential_lag`` turns into lag states and initial values.
    """
    assert not w.has(*(sp.Derivative(q(tau), (tau, 2)) for q in modes.coordinates))
    W = sp.Function("W")
    boundary, integrand = by_parts(wagner(tau - sigma), W(sigma))
    instantaneous = sp.expand(W(0) * wagner(tau) + boundary)
    assert not instantaneous.has(W(0)), instantaneous
    response = instantaneous.coeff(W(tau)) * w
    kernels = sp.expand((integrand / W(sigma)).subs(sigma, tau - s))
    for term in sp.Add.make_args(kernels):
        weight, exponential = term.as_independent(s)
        assert isinstance(exponential, sp.exp), term
        response += weight * exponential_lag(w, -exponential.args[0] / s, modes)
    return response


def section_loads(modes):
    """h, α and the lift and moment per unit span of MODEL.md §3 (strip theory, reduced time)."""
    h, alpha = displacements(modes, tau)
    D = strip_derivative
    aft = sp.Rational(1, 2) - a
    downwash = D(h) + U_n * alpha + b * aft * D(alpha)
    circulatory = wagner_response(downwash, modes)
    lift = C / 2 * rho * b**2 * (D(D(h)) + U_n * D(alpha) - b * a * D(D(alpha))) + C * rho * U_n * b * circulatory
    moment = (
        C / 2 * rho * b**2 * (b * a * D(D(h)) - U_n * b * aft * D(alpha) - b**2 * (sp.Rational(1, 8) + a**2) * D(D(alpha)))
        + C * rho * U_n * b**2 * (sp.Rational(1, 2) + a) * circulatory
    )
    return h, alpha, lift, moment


# ---------------------------------------------------------------- step 3: projection


def span_integral(density, modes):
    """∫₀^l density dy = l ∫₀¹ density dη, with every mode-factor product identified as its
    constant (c1..c13 for one mode, the mode-pair integral for several)."""
    terms = []
    for term in sp.Add.make_args(sp.expand(density)):
        coefficient, shape = term.as_independent(eta)
        terms.append(coefficient * sp.Integral(shape, (eta, 0, 1)))
    projected = sp.Add(*terms).xreplace(modes.integrals)
    left = projected.atoms(sp.Integral)
    if left:
        raise ValueError(f"span integrals with no modal constant: {left}")
    return l * projected


def generalised_forces(modes, h, alpha, lift, moment):
    """Q_q by virtual work δW = ∫(−L δh + M δα)dy with δh = Σ ∂h/∂ξ_i δξ_i, δα = Σ ∂α/∂θ_j δθ_j."""
    virtual = {q.__name__: sp.Symbol(f"delta_{q.__name__}") for q in modes.coordinates}
    lift, moment = sp.expand(lift), sp.expand(moment)
    virtual_work = -lift * sum(sp.diff(h, q(tau)) * virtual[q.__name__] for q in modes.xi) + moment * sum(
        sp.diff(alpha, q(tau)) * virtual[q.__name__] for q in modes.theta
    )
    return {name: span_integral(sp.diff(virtual_work, d), modes) for name, d in virtual.items()}


# ---------------------------------------------------------------- step 4: nondimensionalisation


def nondimensional_substitutions(c1, c2, c3, c4):
    """Applied in this order: each line may introduce the symbols that later lines eliminate.
    (c1, c3) are those of bending mode 1 and (c2, c4) of torsion mode 1 (Rayleigh frequencies)."""
    return (
        (I_cg, I_alpha - m * b**2 * x_alpha**2),
        (EI, omega_h**2 * c3 * m * l**4 / c1),
        (GJ, omega_alpha**2 * c4 * I_alpha * l**2 / c2),
        (C_h, 2 * zeta_xi * omega_h * m),
        (C_alpha, 2 * zeta_alpha * omega_alpha * I_alpha),
        (I_alpha, m * b**2 * r_alpha**2),
        (omega_h, omega_ratio * omega_alpha),
        (omega_alpha, U_n / (b * speed)),
        (m, mu * sp.pi * rho * b**2),
        (sp.tan(sweep), kappa * l / b),
    )


DIMENSIONAL = {m, I_cg, I_alpha, b, l, EI, GJ, C_h, C_alpha, rho, U_n, omega_h, omega_alpha, sweep}


def composed_substitutions(substitutions):
    """The sequential substitutions as one simultaneous map: each right-hand side with the later
    lines applied. Exact because no line reintroduces a symbol that an earlier line eliminated."""
    composed = {}
    for n, (old, new) in enumerate(substitutions):
        assert not any(new.has(earlier) for earlier, _ in substitutions[:n]), (old, new)
        for later, value in substitutions[n + 1 :]:
            new = new.subs(later, value)
        composed[old] = new
    return composed


def nondimensionalise(expr, scale, modes):
    """expr/scale in the dimensionless groups of MODEL.md §1; fails if a dimension is left."""
    rules = composed_substitutions(nondimensional_substitutions(*modes.rayleigh))
    out = sp.Add(*(term.xreplace(rules) for term in sp.Add.make_args(sp.expand(expr / scale))))
    out = sp.expand(sp.powsimp(sp.expand(out)))
    assert not out.free_symbols & DIMENSIONAL, out.free_symbols & DIMENSIONAL
    return out


# ---------------------------------------------------------------- step 5: coefficients


def equation_coefficients(rest, stiffness, modes):
    """Reads off one dimensionless equation: {"mass", "damping", "stiffness", "lag", "forcing",
    "structural"}, lists over the coordinates q (lag: q_0 with ε1, q_0 with ε2, q_1 with ε1, …).

    `rest` is the left-hand side without the structural stiffness, `stiffness` that stiffness,
    linear in the q. The initial values q(0) come with e^(−ε_j τ) and must add up to a multiple
    of φ′(τ), which moves to the right-hand side ("forcing").
    """
    groups = {
        "mass": [sp.Derivative(q(tau), (tau, 2)) for q in modes.coordinates],
        "damping": [sp.Derivative(q(tau), tau) for q in modes.coordinates],
        "stiffness": [q(tau) for q in modes.coordinates],
        "lag": [modes.lag_states[(q.__name__, eps)] for q in modes.coordinates for eps in (eps1, eps2)],
        "initial": [q(0) for q in modes.coordinates],
    }
    unknowns = [u for group in groups.values() for u in group]
    placeholders = sp.symbols(f"u0:{len(unknowns)}")
    coefficients = linear_coefficients(sp.expand(rest.xreplace(dict(zip(unknowns, placeholders)))), placeholders)
    out, position = {}, 0
    for name, group in groups.items():
        out[name] = coefficients[position : position + len(group)]
        position += len(group)
    for name in ("mass", "damping", "stiffness", "lag"):
        assert not any(k.has(tau) for k in out[name]), (name, out[name])
    wagner_rate = sp.diff(wagner(tau), tau)
    # On the left −(coefficient)·φ′(τ)·q(0); it moves to the right-hand side.
    out["forcing"] = [sp.cancel(-k / wagner_rate) for k in out.pop("initial")]
    assert not any(k.has(tau) for k in out["forcing"]), out["forcing"]
    displacement = placeholders[: len(modes.coordinates)]
    stiff = sp.expand(stiffness.xreplace(dict(zip(groups["stiffness"], displacement))))
    out["structural"] = linear_coefficients(stiff, displacement)
    assert not any(k.has(tau) for k in out["structural"]), out["structural"]
    return out


def linear_coefficients(expr, placeholders):
    """The coefficients of an expanded expression that must be linear and homogeneous in the
    placeholders; any other term (a product of two, or one without any) is an error."""
    terms = {u: [] for u in placeholders}
    for term in sp.Add.make_args(expr):
        if term == 0:
            continue
        coefficient, unknown = term.as_independent(*placeholders, as_Add=False)
        assert unknown in terms and not coefficient.has(*placeholders), term
        terms[unknown].append(coefficient)
    return [sp.Add(*terms[u]) for u in placeholders]


def derive_equations(modes):
    """Steps 1-5 for a basis: one dict of ``equation_coefficients`` per equation, in q order,
    sympy expressions in PARAMETERS and the basis's modal constants."""
    structure = structural_densities(modes)
    forces = generalised_forces(modes, *section_loads(modes))
    # Structural inertia: m l b² c3 ξ̈ = m l U_n² c3 ξ″ and I_α l c4 θ̈ = m l r_α² U_n² c4 θ″.
    scales = {"h": m * l * U_n**2, "a": m * l * r_alpha**2 * U_n**2}
    rows = []
    for q, (family, _) in zip(modes.coordinates, modes.slots):
        inertia, stiffness = structure[q.__name__]
        rest = to_reduced_time(span_integral(inertia, modes), modes) - forces[q.__name__]
        stiff = to_reduced_time(span_integral(stiffness, modes), modes)
        rows.append(
            equation_coefficients(
                nondimensionalise(rest, scales[family], modes), nondimensionalise(stiff, scales[family], modes), modes
            )
        )
    return rows


# Which single-mode coefficient is the entry of each matrix for an unknown of family h or a;
# lag columns by (family, ε index).
SINGLE_MODE_ENTRIES = {
    "mass": {"h": "1", "a": "2"},
    "damping": {"h": "3", "a": "4"},
    "stiffness": {"h": "5", "a": "6"},
    "lag": {("a", 0): "7", ("a", 1): "8", ("h", 0): "9", ("h", 1): "10"},
    "forcing": {"h": "12xi", "a": "12theta"},
}


def derive():
    """The coefficients A1..A12θ, B1..B12θ as sympy expressions in PARAMETERS and c1..c13: the
    N = M = 1 instance of ``derive_equations``."""
    modes = single_mode()
    derived = {}
    for (family, _), row, letter in zip(modes.slots, derive_equations(modes), "AB"):
        for name, entries in SINGLE_MODE_ENTRIES.items():
            for slot, suffix in entries.items():
                unknown, e = (slot, 0) if isinstance(slot, str) else slot
                column = modes.slots.index((unknown, 0)) * (2 if name == "lag" else 1) + e
                derived[f"{letter}{suffix}"] = sp.simplify(row[name][column])
        own = modes.slots.index((family, 0))
        assert all(k == 0 for n, k in enumerate(row["structural"]) if n != own), row["structural"]
        derived[f"{letter}11"] = sp.simplify(row["structural"][own])
    return derived


COEFFICIENT_NAMES = (
    [f"A{n}" for n in range(1, 12)] + ["A12xi", "A12theta"] + [f"B{n}" for n in range(1, 12)] + ["B12xi", "B12theta"]
)


# ---------------------------------------------------------------- step 6: restoring laws

beta_s, start_s, width_s, inner_s, preload_s, x_s = sp.symbols("beta alpha_f delta M M_0 x", real=True)
amp_s, phi_s = sp.symbols("A phi", positive=True)
PIECEWISE_PARAMETERS = (beta_s, start_s, width_s, inner_s, preload_s)


def price_law():
    """G(x)/β of Price, Alighanbari & Lee (1995), region by region: below, in and above the gap."""
    return (
        preload_s + (x_s - start_s),
        preload_s + inner_s * (x_s - start_s),
        preload_s + inner_s * width_s + (x_s - start_s - width_s),
    )


def restoring_laws():
    """The affine pieces (p_r, q_r) of e(x) = G(x) − βx, checked continuous at the surfaces, and
    the describing function N(A) of a centred gap without preload."""
    pieces = []
    for g in price_law():
        e = sp.expand(beta_s * g - beta_s * x_s)
        q = sp.diff(e, x_s)
        p = sp.simplify(e - q * x_s)
        assert sp.diff(q, x_s) == 0, e
        pieces.append((p, q))
    below, inside, above = price_law()
    for left, right, surface in ((below, inside, start_s), (inside, above, start_s + width_s)):
        assert sp.simplify((left - right).subs(x_s, surface)) == 0, "G jumps at a switching surface"
    # Describing function over a whole period: the motion x = A sin φ is in the gap while
    # |sin φ| < δ/(2A), above it around φ = π/2 and below it around 3π/2. (The law is not odd
    # about the gap's centre when M ≠ 0: G/β = Mδ/2 there. The constant is the mean of G and
    # does not enter the first harmonic.)
    centred = {start_s: -width_s / 2, preload_s: 0}
    phi_c = sp.asin(width_s / (2 * amp_s))
    arcs = (
        (inside, 0, phi_c),
        (above, phi_c, sp.pi - phi_c),
        (inside, sp.pi - phi_c, sp.pi + phi_c),
        (below, sp.pi + phi_c, 2 * sp.pi - phi_c),
        (inside, 2 * sp.pi - phi_c, 2 * sp.pi),
    )
    first = sum(
        sp.integrate(g.subs(centred).subs(x_s, amp_s * sp.sin(phi_s)) * sp.sin(phi_s), (phi_s, lo, hi))
        for g, lo, hi in arcs
    )
    describing = sp.simplify(first / (sp.pi * amp_s))
    return pieces, describing


# ---------------------------------------------------------------- MODEL.md, for comparison only


def model_md_table():
    """MODEL.md §4 typed by hand. Used ONLY by ``compare_with_model``, never by the fixture."""
    c1, c2, c3, c4, c5, c6, c7, c8, c9, c10, c11, c12, c13 = c
    k = kappa
    qh = C / (sp.pi * mu)
    qa = C / (sp.pi * mu * r_alpha**2)
    nh = C / (2 * sp.pi * mu)
    na = C / (2 * sp.pi * mu * r_alpha**2)
    p = sp.Rational(1, 2) - a
    P = sp.Rational(1, 2) + a
    phi0 = 1 - psi1 - psi2
    S = psi1 * eps1 + psi2 * eps2
    e2 = sp.Rational(1, 8) + a**2
    table = {
        "A1": c3 * (1 + nh),
        "A2": c5 * (x_alpha - nh * a),
        "A3": 2 * zeta_xi * c3 * omega_ratio / speed + qh * phi0 * c3 + 2 * nh * k * c6,
        "A4": qh * phi0 * p * c5 + nh * (c5 - 2 * a * k * c7),
        "A5": qh * (phi0 * k * c6 + S * c3) + nh * k**2 * c8,
        "A6": qh * (phi0 * (c5 + p * k * c7) + S * p * c5) + nh * (k * c7 - a * k**2 * c9),
        "A11": c3 * (omega_ratio / speed) ** 2,
        "A12xi": qh * c3,
        "A12theta": qh * p * c5,
        "B1": c5 * (x_alpha / r_alpha**2 - na * a),
        "B2": c4 * (1 + na * e2),
        "B3": -qa * P * phi0 * c5 - 2 * na * a * k * c10,
        "B4": 2 * zeta_alpha * c4 / speed - qa * P * phi0 * p * c4 + na * (p * c4 + 2 * e2 * k * c11),
        "B5": -qa * P * (phi0 * k * c10 + S * c5) - na * a * k**2 * c12,
        "B6": -qa * P * (phi0 * (c4 + p * k * c11) + S * p * c4) + na * (p * k * c11 + e2 * k**2 * c13),
        "B11": c4 / speed**2,
        "B12xi": -qa * P * c5,
        "B12theta": -qa * P * p * c4,
    }
    for j, (psi, eps) in enumerate(((psi1, eps1), (psi2, eps2)), 1):
        table[f"A{6 + j}"] = qh * psi * eps * (c5 + p * k * c7 - eps * p * c5)
        table[f"A{8 + j}"] = qh * psi * eps * (k * c6 - eps * c3)
        table[f"B{6 + j}"] = -qa * P * psi * eps * (c4 + p * k * c11 - eps * p * c4)
        table[f"B{8 + j}"] = -qa * P * psi * eps * (k * c10 - eps * c5)
    return table


def compare_with_model(derived):
    """Prints each derived coefficient and whether it agrees with MODEL.md; True if all agree."""
    table = model_md_table()
    all_agree = True
    for name in COEFFICIENT_NAMES:
        expr = derived[name]
        print(f"{name} = {sp.sstr(sp.collect(sp.expand(expr), c, sp.factor))}")
        difference = sp.simplify(expr - table[name])
        if difference == 0:
            print("    MODEL.md: agrees")
        else:
            all_agree = False
            print(f"    MODEL.md: DIFFERS, derived - MODEL.md = {sp.sstr(sp.factor(difference))}")
    return all_agree


# ---------------------------------------------------------------- numbers


def cantilever_bending(beta):
    """s(cos βη − cosh βη) + sinh βη − sin βη, s = (sinh β + sin β)/(cosh β + cos β)."""
    ratio = (sp.sinh(beta) + sp.sin(beta)) / (sp.cosh(beta) + sp.cos(beta))
    return ratio * (sp.cos(beta * eta) - sp.cosh(beta * eta)) + sp.sinh(beta * eta) - sp.sin(beta * eta)


def cantilever_torsion(j):
    """Torsion mode j of a cantilever: sin((2j − 1)πη/2)."""
    return sp.sin((2 * j - 1) * sp.pi * eta / 2)


def cantilever_roots(first, count):
    """β₁ = `first` (the case's input) and, for n ≥ 2, the roots of 1 + cos β cosh β = 0 near
    (2n − 1)π/2 (mpmath.findroot at DIGITS)."""
    roots = [mpmath.mpf(first)]
    for n in range(2, count + 1):
        root = mpmath.findroot(lambda x: 1 + mpmath.cos(x) * mpmath.cosh(x), (2 * n - 1) * mpmath.pi / 2)
        assert abs(root - (2 * n - 1) * mpmath.pi / 2) < 0.1, (n, root)
        roots.append(root)
    return roots


def mode_shapes(kind, beta):
    """(φ_h, φ_α) in η: cantilever bending and torsion modes, or section modes (both 1)."""
    if kind == "cantilever":
        return cantilever_bending(beta), cantilever_torsion(1)
    if kind == "section":
        return sp.Integer(1), sp.Integer(1)
    raise ValueError(f"unknown mode shapes {kind!r}")


def modal_integrands(kind):
    """The c1..c13 integrands as mpmath functions of (η, β₁) for the given mode shapes."""
    beta = sp.Symbol("beta_1", positive=True)
    shape_h, shape_alpha = mode_shapes(kind, beta)
    concrete = {phi_h: shape_h, phi_alpha: shape_alpha}
    return [sp.lambdify((eta, beta), f.subs(concrete).doit(), "mpmath") for f in MODAL_INTEGRANDS]


def modal_constants(integrands, beta):
    """c1..c13 at 30 digits: mpmath.quad over η ∈ [0, 1] at bending root `beta`."""
    root = mpmath.mpf(beta)
    return [mpmath.quad(lambda x, f=f: f(x, root), [0, 1]) for f in integrands]


def random_inputs(rng, index):
    """One fixture parameter set; every third set uses section modes."""
    x_alpha_value = rng.uniform(-0.2, 0.4)

    def r(x):
        return round(x, 6)

    return {
        "mu": r(rng.uniform(5.0, 150.0)),
        "a": r(rng.uniform(-0.45, 0.45)),
        "x_alpha": r(x_alpha_value),
        # r_α > |x_α| keeps the structural mass matrix positive definite.
        "r_alpha": r(abs(x_alpha_value) + rng.uniform(0.1, 0.5)),
        "omega_ratio": r(rng.uniform(0.1, 1.0)),
        "zeta_xi": r(rng.uniform(0.005, 0.08)),
        "zeta_alpha": r(rng.uniform(0.005, 0.08)),
        "modes": "section" if index % 3 == 2 else "cantilever",
        "bending_root": r(rng.uniform(1.7, 2.1)),
        "sweep_deg": r(rng.uniform(-60.0, 75.0)),
        "span_ratio": r(rng.uniform(2.0, 12.0)),
        "lift_slope": r(rng.uniform(2.5, 6.5)),
        "psi1": r(rng.uniform(0.1, 0.25)),
        "psi2": r(rng.uniform(0.25, 0.45)),
        "eps1": r(rng.uniform(0.02, 0.1)),
        "eps2": r(rng.uniform(0.2, 0.6)),
        "speed_normal": r(rng.uniform(0.5, 6.0)),
    }


# ---------------------------------------------------------------- step 7: several modes

# Fixture cases of the several-mode derivation: (N bending, M torsion); the first is the one
# whose generic derivation is checked against the single-mode coefficients.
MULTIMODE = ((2, 2), (3, 2), (1, 3), (4, 4))
MATRICES = ("mass", "damping", "stiffness", "structural", "lag", "forcing")


def substituted_single_mode(single, name, block, i, k, modes):
    """The single-mode coefficient `name` with its modal constants replaced by the mode-pair
    integrals of block (e, f) for test mode i and trial mode k (the linearity statement)."""
    if name in ("A11", "B11"):
        # A11 = c3(ω̄/U_n*)² → (c3/c1)|mode 1 · ∫φ_h,i″φ_h,k″; B11 = c4/U_n*² → (c4/c2)|mode 1 · ∫φ_α,j′φ_α,l′.
        constant, role, rayleigh_c, rayleigh_k = (
            (c[2], "khh", modes.rayleigh[2], modes.rayleigh[0])
            if name == "A11"
            else (c[3], "kaa", modes.rayleigh[3], modes.rayleigh[1])
        )
        return single[name].xreplace({constant: rayleigh_c / rayleigh_k * modes.pair(role, i, k)})
    rules = {ROLE_TO_CONSTANT[block + str(n)]: modes.pair(block + str(n), i, k) for n in range(3)}
    return single[name].xreplace(rules)


def check_linearity(single, modes, rows):
    """Asserts that every several-mode coefficient is its single-mode coefficient with the modal
    constants replaced by the mode-pair integrals, and that the single-mode coefficients are
    homogeneous linear in c1..c13. Returns the number of entries checked."""
    for name, expr in single.items():
        slopes = [sp.diff(expr, ck) for ck in c]
        assert not any(k.has(*c) for k in slopes), f"{name} is not linear in c1..c13"
        assert sp.expand(expr - sum(ck * k for ck, k in zip(c, slopes))) == 0, f"{name} is not homogeneous in c1..c13"
    failures, checked = [], 0
    for (e, i), row in zip(modes.slots, rows):
        letter = "A" if e == "h" else "B"
        for column, (f, k) in enumerate(modes.slots):
            block = e + f
            expected = {name: f"{letter}{entries[f]}" for name, entries in SINGLE_MODE_ENTRIES.items() if name != "lag"}
            expected.update({("lag", n): f"{letter}{SINGLE_MODE_ENTRIES['lag'][(f, n)]}" for n in (0, 1)})
            expected["structural"] = f"{letter}11" if e == f else None
            for key, name in expected.items():
                found = row[key[0]][2 * column + key[1]] if isinstance(key, tuple) else row[key][column]
                want = 0 if name is None else substituted_single_mode(single, name, block, i, k, modes)
                difference = sp.expand(found - want)
                if difference != 0:
                    difference = sp.simplify(difference)
                checked += 1
                if difference != 0:
                    failures.append(
                        f"{key} of equation {e}{i + 1}, unknown {f}{k + 1} (single-mode {name}): "
                        f"derived − substituted = {difference}"
                    )
    assert not failures, "the linearity statement fails:\n" + "\n".join(failures)
    return checked


def mode_pair_values(modes, roots):
    """The mode-pair integrals {role: [[value]]} of cantilever modes (bending roots `roots`,
    torsion modes 1..M) by mpmath.quad at DIGITS, from the same ``pair_integrand`` that names
    them in the derivation."""
    beta_s, j_s = sp.Symbol("beta", positive=True), sp.Symbol("j", positive=True)
    bending = [sp.lambdify((eta, beta_s), sp.diff(cantilever_bending(beta_s), eta, n), "mpmath") for n in range(3)]
    torsion = [sp.lambdify((eta, j_s), sp.diff(cantilever_torsion(j_s), eta, n), "mpmath") for n in range(3)]

    def memoised(f, argument):
        # Every quadrature samples the same nodes: each shape is evaluated once per node.
        cache = {}

        def value(x):
            if x not in cache:
                cache[x] = f(x, argument)
            return cache[x]

        return value

    shapes = {
        "h": [[memoised(f, r) for f in bending] for r in roots],
        "a": [[memoised(f, j) for f in torsion] for j in range(1, len(modes.theta) + 1)],
    }
    nodes = mpmath.linspace(0, 1, 5)
    values = {}
    for role in PAIR_ROLES:
        if role in ("khh", "kaa"):
            e = f = role[1]
            n_test = n_trial = 2 if role == "khh" else 1
        else:
            e, f, n_test, n_trial = role[0], role[1], 0, int(role[2])
        values[role] = [
            [mpmath.quad(lambda x, u=u[n_test], v=v[n_trial]: u(x) * v(x), nodes) for v in shapes[f]]
            for u in shapes[e]
        ]
    # Exact cantilever modes are orthogonal in mass and stiffness (mode 1 uses the input root).
    for role, first in (("hh0", 1), ("khh", 1), ("aa0", 0), ("kaa", 0)):
        table = values[role]
        for i in range(first, len(table)):
            for k in range(first, len(table)):
                assert i == k or abs(table[i][k]) < mpmath.mpf(10) ** (10 - DIGITS), (role, i, k, table[i][k])
    return values


def multimode_case(inputs, modes, rows):
    """One "multimode" fixture entry: the several-mode matrices at the case's parameters."""
    roots = cantilever_roots(inputs["bending_root"], len(modes.xi))
    values = mode_pair_values(modes, roots)
    constants = {}
    for role in PAIR_ROLES:
        for i, line in enumerate(values[role]):
            for k, value in enumerate(line):
                constants.setdefault(modes.pair(role, i, k), value)
    symbols = sorted(constants, key=sp.default_sort_key)
    entries = [row[name] for row in rows for name in MATRICES]
    evaluate = sp.lambdify(PARAMETERS + tuple(symbols), entries, "mpmath")
    numbers = iter(evaluate(*parameter_values(inputs), *(constants[x] for x in symbols)))
    matrices = {name: [] for name in MATRICES}
    for _ in rows:
        for name in MATRICES:
            matrices[name].append([float(v) for v in next(numbers)])
    return {
        "inputs": inputs,
        "bending_roots": [float(r) for r in roots],
        **matrices,
        "integrals": {role: [[float(v) for v in line] for line in values[role]] for role in PAIR_ROLES},
    }


def multimode_fixture(rng, single):
    """The "multimode" section; the first case's derivation is checked for linearity first."""
    cases = []
    for index, (n_bending, n_torsion) in enumerate(MULTIMODE):
        inputs = random_inputs(rng, index)
        inputs["modes"] = "cantilever"
        inputs["bending_modes"], inputs["torsion_modes"] = n_bending, n_torsion
        modes = several_modes(n_bending, n_torsion)
        rows = derive_equations(modes)
        if index == 0:
            check_linearity(single, modes, rows)
        cases.append(multimode_case(inputs, modes, rows))
    return cases


def parameter_values(inputs):
    """PARAMETERS at a fixture input set, at DIGITS (κ = tan Λ/(l/b))."""
    mp = {key: mpmath.mpf(v) for key, v in inputs.items() if key in RANDOM_KEYS and key != "modes"}
    k = mpmath.tan(mpmath.radians(mp["sweep_deg"])) / mp["span_ratio"]
    return (
        mp["mu"], mp["a"], mp["x_alpha"], mp["r_alpha"], mp["omega_ratio"], mp["zeta_xi"],
        mp["zeta_alpha"], k, mp["lift_slope"], mp["psi1"], mp["psi2"], mp["eps1"], mp["eps2"],
        mp["speed_normal"],
    )


RANDOM_KEYS = tuple(random_inputs(random.Random(0), 0))


def build_fixture(derived):
    """The fixture: CASES random parameter sets with their c1..c13 and coefficients."""
    evaluate = {
        name: sp.lambdify(PARAMETERS + c, derived[name], "mpmath") for name in COEFFICIENT_NAMES
    }
    integrands = {kind: modal_integrands(kind) for kind in ("cantilever", "section")}
    rng = random.Random(SEED)
    cases = []
    for index in range(CASES):
        inputs = random_inputs(rng, index)
        modal = modal_constants(integrands[inputs["modes"]], inputs["bending_root"])
        values = {name: float(evaluate[name](*parameter_values(inputs), *modal)) for name in COEFFICIENT_NAMES}
        cases.append(
            {
                "inputs": inputs,
                "modal": [float(v) for v in modal],
                "a": [values[f"A{n}"] for n in range(1, 12)],
                "a12": [values["A12xi"], values["A12theta"]],
                "b": [values[f"B{n}"] for n in range(1, 12)],
                "b12": [values["B12xi"], values["B12theta"]],
            }
        )
    pieces, describing = restoring_laws()
    affine = [sp.lambdify(PIECEWISE_PARAMETERS, [p, q], "mpmath") for p, q in pieces]
    n_of = sp.lambdify((width_s, inner_s, amp_s), describing, "mpmath")
    laws = []
    for _ in range(CASES):
        law = {
            "beta": round(rng.uniform(0.2, 3.0), 6),
            "start": round(rng.uniform(-0.05, 0.02), 6),
            "width": round(rng.uniform(0.001, 0.05), 6),
            "inner": round(rng.choice([0.0, rng.uniform(0.0, 1.5)]), 6),
            "preload": round(rng.uniform(-0.01, 0.01), 6),
        }
        args = [mpmath.mpf(law[k]) for k in ("beta", "start", "width", "inner", "preload")]
        amplitude = round(law["width"] / 2 * rng.uniform(1.0, 8.0), 6)
        laws.append(
            {
                "law": law,
                "affine": [[float(v) for v in f(*args)] for f in affine],
                "amplitude": amplitude,
                "describing": float(n_of(args[2], args[3], mpmath.mpf(amplitude))),
            }
        )
    multimode = multimode_fixture(rng, derived)
    return {"generator": GENERATOR, "cases": cases, "piecewise": laws, "multimode": multimode}


def fixture_differences(expected, found, where="fixture"):
    """Human-readable differences between two fixtures (numbers beyond CHECK_TOLERANCE relative)."""
    if isinstance(expected, dict):
        if not isinstance(found, dict) or set(expected) != set(found):
            return [f"{where}: keys {sorted(found) if isinstance(found, dict) else found!r} != {sorted(expected)}"]
        return [d for key in expected for d in fixture_differences(expected[key], found[key], f"{where}.{key}")]
    if isinstance(expected, list):
        if not isinstance(found, list) or len(found) != len(expected):
            return [f"{where}: length differs"]
        return [d for i, (e, f) in enumerate(zip(expected, found)) for d in fixture_differences(e, f, f"{where}[{i}]")]
    if isinstance(expected, float):
        ok = isinstance(found, (int, float)) and not isinstance(found, bool)
        if ok and math.isclose(found, expected, rel_tol=CHECK_TOLERANCE, abs_tol=0.0):
            return []
        return [f"{where}: file has {found!r}, derivation gives {expected!r}"]
    return [] if found == expected else [f"{where}: file has {found!r}, derivation gives {expected!r}"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--fixture", metavar="PATH", help="write the JSON fixture to PATH")
    group.add_argument("--check", metavar="PATH", help="exit 1 if the fixture at PATH is stale")
    args = parser.parse_args()

    derived = derive()
    if args.fixture:
        with open(args.fixture, "w", encoding="utf-8") as out:
            json.dump(build_fixture(derived), out, indent=1)
            out.write("\n")
        print(f"wrote {args.fixture} ({CASES} cases, {len(MULTIMODE)} several-mode cases)")
        return 0
    if args.check:
        with open(args.check, encoding="utf-8") as f:
            found = json.load(f)
        differences = fixture_differences(build_fixture(derived), found)
        for line in differences:
            print(line, file=sys.stderr)
        if differences:
            print(f"{args.check} differs from the derivation; regenerate with --fixture", file=sys.stderr)
            return 1
        print(f"{args.check} agrees with the derivation")
        return 0
    return 0 if compare_with_model(derived) else 1


if __name__ == "__main__":
    sys.exit(main())
