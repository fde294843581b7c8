"""The lee-1997 section (Lee, Gong & Wong 1997; docs/MODEL.md section 5) and the coefficients
of its equations of motion (docs/MODEL.md section 4), written independently of sweptwing for the
peer baselines in this folder (hb_fsolve.py, bifurcation_solve_ivp.py)."""

import math

MU, A, X_ALPHA, R_ALPHA, OMEGA_BAR = 100.0, -0.5, 0.25, 0.5, 0.2
ZETA_XI = ZETA_ALPHA = 0.0
BETA_XI, BETA_ALPHA, GAMMA_XI, GAMMA_ALPHA = 1.0, 1.0, 0.0, 80.0
C_LA = 2.0 * math.pi
PSI1, PSI2, EPS1, EPS2 = 0.165, 0.335, 0.0455, 0.3
# Section modes: c3 = c4 = c5 = 1, the spanwise constants are zero, kappa = (b/l) tan(0) = 0.
C3 = C4 = C5 = 1.0
C6 = C7 = C8 = C9 = C10 = C11 = C12 = C13 = 0.0
KAPPA = 0.0


def coefficients(un):
    """A1..A11, B1..B11 (0-based lists) and (A12xi, A12theta), (B12xi, B12theta) at U_n*."""
    qh = C_LA / (math.pi * MU)
    qa = qh / R_ALPHA**2
    nh, na = 0.5 * qh, 0.5 * qa
    p, pp = 0.5 - A, 0.5 + A
    e2 = 0.125 + A * A
    phi0 = 1.0 - PSI1 - PSI2
    s = PSI1 * EPS1 + PSI2 * EPS2
    k = KAPPA
    a = [0.0] * 11
    b = [0.0] * 11
    a[0] = C3 * (1 + nh)
    a[1] = C5 * (X_ALPHA - nh * A)
    a[2] = 2 * ZETA_XI * C3 * OMEGA_BAR / un + qh * phi0 * C3 + 2 * nh * k * C6
    a[3] = qh * phi0 * p * C5 + nh * (C5 - 2 * A * k * C7)
    a[4] = qh * (phi0 * k * C6 + s * C3) + nh * k * k * C8
    a[5] = qh * (phi0 * (C5 + p * k * C7) + s * p * C5) + nh * (k * C7 - A * k * k * C9)
    b[0] = C5 * (X_ALPHA / R_ALPHA**2 - na * A)
    b[1] = C4 * (1 + na * e2)
    b[2] = -qa * pp * phi0 * C5 - 2 * na * A * k * C10
    b[3] = 2 * ZETA_ALPHA * C4 / un - qa * pp * phi0 * p * C4 + na * (p * C4 + 2 * e2 * k * C11)
    b[4] = -qa * pp * (phi0 * k * C10 + s * C5) - na * A * k * k * C12
    b[5] = -qa * pp * (phi0 * (C4 + p * k * C11) + s * p * C4) + na * (p * k * C11 + e2 * k * k * C13)
    for j, (psi, eps) in enumerate(((PSI1, EPS1), (PSI2, EPS2))):
        a[6 + j] = qh * psi * eps * (C5 + p * k * C7 - eps * p * C5)
        a[8 + j] = qh * psi * eps * (k * C6 - eps * C3)
        b[6 + j] = -qa * pp * psi * eps * (C4 + p * k * C11 - eps * p * C4)
        b[8 + j] = -qa * pp * psi * eps * (k * C10 - eps * C5)
    a[10] = C3 * (OMEGA_BAR / un) ** 2
    b[10] = C4 / un**2
    a12 = (qh * C3, qh * p * C5)
    b12 = (-qa * pp * C5, -qa * pp * p * C4)
    return a, b, a12, b12
