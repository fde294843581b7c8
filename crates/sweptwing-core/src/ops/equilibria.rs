//! Static equilibria and the linear stability of each region's system at one speed
//! ([`crate::equilibria`]).

use super::schema::{Column, Kind::*, Record, SPEED, SPEED_RATIO, Value, col};
use super::speed::{Speed, SpeedPoint, resolve_speed};
use crate::case::Case;
use crate::control::Control;
use crate::equilibria::{Equilibria, Linear, Shape};
use crate::equilibria::{Statics, classify_eigenvalues};
use crate::error::Error;
use crate::model::{Aeroelastic, State, idx};
use crate::restoring::Law;
use crate::restoring::{ABOVE, BELOW, Region};
use num_complex::Complex64;
use std::format;
use std::string::String;
use std::vec;
use std::vec::Vec;

/// Settings of [`equilibria`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EquilibriaRequest {
    /// The speed.
    pub speed: Speed,
}

/// The static equilibria and the region systems of a case at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EquilibriaRecord {
    /// The speed.
    pub speed: SpeedPoint,
    /// U_n* of the model (eigenvalues are per unit τ at this normal speed).
    pub speed_normal: f64,
    /// Which degrees of freedom have piecewise laws (plunge, pitch).
    pub piecewise: [bool; 2],
    /// The result.
    pub result: Equilibria,
}

/// The static equilibria and every region's linear system (module docs of
/// [`crate::equilibria`]); several modes through the condensed statics (`SeveralStatics`).
pub fn equilibria(case: &Case, request: &EquilibriaRequest, _control: &Control<'_>) -> Result<EquilibriaRecord, Error> {
    if !crate::galerkin::ModeCounts::of(case).single() {
        let sys = crate::multimode::ModalSystem::new(case)?;
        let speed = super::speed::resolve_speed_of_case(case, request.speed)?;
        let statics = SeveralStatics::new(&sys, speed.speed * case.cos_sweep());
        let result = crate::equilibria::equilibria_of(&statics)?;
        return Ok(EquilibriaRecord {
            speed,
            speed_normal: statics.speed_normal,
            piecewise: [statics.laws[0].piecewise().is_some(), statics.laws[1].piecewise().is_some()],
            result,
        });
    }
    let sys = Aeroelastic::new(case)?;
    let speed = resolve_speed(&sys, request.speed)?;
    let model = sys.at_speed(speed.speed)?;
    let result = crate::equilibria::equilibria(&model)?;
    Ok(EquilibriaRecord {
        speed,
        speed_normal: model.speed_normal(),
        piecewise: [model.surfaces(0).is_some(), model.surfaces(1).is_some()],
        result,
    })
}

const COLUMNS: &[Column] = &[
    col(
        "what",
        "",
        Text,
        "point (an isolated equilibrium), continuum (a segment of them) or region (a region's linear system)",
    ),
    col("plunge_region", "", Text, "below, gap or above the plunge law's gap; all for a smooth law"),
    col("pitch_region", "", Text, "below, gap or above the pitch law's gap; all for a smooth law"),
    col("plunge", "b", OptFloat, "plunge ξ of the equilibrium (a continuum's first end)"),
    col("alpha_deg", "deg", OptFloat, "pitch θ of the equilibrium (a continuum's first end)"),
    col("plunge_end", "b", OptFloat, "plunge at a continuum's other end"),
    col("alpha_end_deg", "deg", OptFloat, "pitch at a continuum's other end"),
    col(
        "stability",
        "",
        Text,
        "of the linearisation: stable, flutter, divergence or neutral (a zero eigenvalue, nothing unstable)",
    ),
    col("growth_rate", "ω_α", Float, "Re λ U_n* of the leading eigenvalue, per unit ω_α t"),
    col("frequency_ratio", "", Float, "|Im λ| U_n* of the leading eigenvalue: ω/ω_α"),
    col("zero_eigenvalue", "", Bool, "whether an eigenvalue is zero (a free direction), also when another is unstable"),
    SPEED,
    SPEED_RATIO,
];

fn region_word(piecewise: bool, r: Region) -> &'static str {
    match (piecewise, r) {
        (false, _) => "all",
        (true, BELOW) => "below",
        (true, ABOVE) => "above",
        _ => "gap",
    }
}

impl EquilibriaRecord {
    fn row(&self, what: &'static str, regions: [Region; 2], ends: [Option<(f64, f64)>; 2], l: &Linear) -> Vec<Value> {
        let un = self.speed_normal;
        let pair = |e: Option<(f64, f64)>| match e {
            Some((xi, th)) => [Value::float(xi), Value::float(th.to_degrees())],
            None => [Value::Null, Value::Null],
        };
        let [p0, a0] = pair(ends[0]);
        let [p1, a1] = pair(ends[1]);
        vec![
            Value::text(what),
            Value::text(region_word(self.piecewise[0], regions[0])),
            Value::text(region_word(self.piecewise[1], regions[1])),
            p0,
            a0,
            p1,
            a1,
            Value::text(l.stability.as_str()),
            Value::float(l.leading.re * un),
            Value::float(l.leading.im.abs() * un),
            Value::Bool(l.zero_eigenvalue),
            Value::float(self.speed.speed),
            Value::opt(self.speed.speed_ratio),
        ]
    }
}

impl Record for EquilibriaRecord {
    const COLUMNS: &'static [Column] = COLUMNS;
    fn rows(&self) -> Vec<Vec<Value>> {
        let q = |x: &crate::model::State| Some((x[idx::XI], x[idx::THETA]));
        let mut rows: Vec<Vec<Value>> = self
            .result
            .equilibria()
            .map(|e| match e.shape {
                Shape::Point(x) => self.row("point", e.regions, [q(&x), None], &e.linear),
                Shape::Continuum(a, b) => self.row("continuum", e.regions, [q(&a), q(&b)], &e.linear),
            })
            .collect();
        rows.extend(self.result.regions().map(|r| self.row("region", r.regions, [None, None], &r.linear)));
        rows
    }
    fn notes(&self) -> Vec<String> {
        let mut notes = Vec::new();
        if self.result.equilibria().any(|e| matches!(e.shape, Shape::Continuum(..))) {
            notes.push(String::from(
                "continuum: every state on the segment is an equilibrium (no stiffness in the gap and no aerodynamic \
                 moment that depends on the angle, as with the elastic axis at the quarter chord)",
            ));
        }
        if self.piecewise == [false, false] {
            notes.push(String::from("smooth springs: one region, the linearisation at the origin"));
        }
        let unstable = self.result.regions().filter(|r| r.linear.stability != crate::equilibria::Stability::Stable);
        let n = unstable.count();
        if n > 0 && self.piecewise != [false, false] {
            notes.push(format!(
                "{n} region(s) with an unstable or neutral linear system: a freeplay LCO lives between such a gap \
                 system and a stable outer one"
            ));
        }
        notes
    }
}

/// The statics of several modes. At rest the higher modes are linear, D_ll(0) q_l + D_ln(0) q_n
/// = 0, so the static equations on n = (ξ₁, θ₁) are those of the condensed operator at λ = 0:
///
/// ```text
/// S(ξ₁, θ₁) = D_red(0) q_n + [A11 e_ξ(ξ₁), B11 e_α(θ₁)],   D_red = D_nn − D_nl D_ll⁻¹ D_ln,
/// ```
///
/// (forces, where the single-mode S are accelerations: the same zeros), K = D_red(0) +
/// diag(A11 e_ξ′, B11 e_α′). A region's linear system is J of the 4(N + M)-state model plus the
/// region's spring slopes ([`crate::modal::ModalModel::jacobian_in`]), classified by its
/// eigenvalues (balanced real Schur form).
struct SeveralStatics<'a> {
    sys: &'a crate::multimode::ModalSystem,
    speed_normal: f64,
    laws: [Law; 2],
    gains: [f64; 2],
    stiffness: [[f64; 2]; 2],
    eps: [f64; 2],
}

impl<'a> SeveralStatics<'a> {
    fn new(sys: &'a crate::multimode::ModalSystem, speed_normal: f64) -> Self {
        use crate::harmonic_balance::Balanced;
        let c = crate::multimode::CondensedSystem::new(sys, speed_normal);
        let d = c.dynamic_matrix(Complex64::new(0.0, 0.0));
        let w = &sys.case().aero.wagner;
        Self {
            sys,
            speed_normal,
            laws: *c.laws(),
            gains: c.restoring_gains(),
            stiffness: [[d[0][0].re, d[0][1].re], [d[1][0].re, d[1][1].re]],
            eps: [w.eps1, w.eps2],
        }
    }

    /// e and de/dx of coordinate `dof` at x in region r.
    fn excess(&self, dof: usize, x: f64, r: crate::restoring::Region) -> (f64, f64) {
        match self.laws[dof].piecewise() {
            Some(p) => {
                let (a, b) = p.affine(r);
                (a + b * x, b)
            }
            None => (self.laws[dof].excess(x), self.laws[dof].slope(x)),
        }
    }

    /// The eigenvalues of J at ξ₁, θ₁ = q on the fields of `regions`.
    fn classify(&self, q: [f64; 2], regions: [Region; 2]) -> Result<crate::equilibria::Linear, Error> {
        let j = crate::modal::for_state_dim(self.sys.counts(), RegionJacobian { at: self, q, regions })?;
        let failed = Error::EigenFailed { speed_normal: self.speed_normal };
        if !j.iter().all(|v| v.is_finite()) {
            return Err(failed);
        }
        let mut j = j;
        nalgebra::linalg::balancing::balance_parlett_reinsch(&mut j);
        let schur = nalgebra::Schur::try_new(j, f64::EPSILON, crate::flutter::SCHUR_MAX_ITERATIONS).ok_or(failed)?;
        let ev: Vec<Complex64> = schur.complex_eigenvalues().iter().map(|e| Complex64::new(e.re, e.im)).collect();
        Ok(classify_eigenvalues(&ev))
    }
}

impl Statics for SeveralStatics<'_> {
    fn laws(&self) -> &[Law; 2] {
        &self.laws
    }
    fn statics(&self, q: [f64; 2], regions: [Region; 2]) -> ([f64; 2], [[f64; 2]; 2]) {
        let k0 = &self.stiffness;
        let (ex, sx) = self.excess(0, q[0], regions[0]);
        let (et, st) = self.excess(1, q[1], regions[1]);
        let [g0, g1] = self.gains;
        let s = [k0[0][0] * q[0] + k0[0][1] * q[1] + g0 * ex, k0[1][0] * q[0] + k0[1][1] * q[1] + g1 * et];
        (s, [[k0[0][0] + g0 * sx, k0[0][1]], [k0[1][0], k0[1][1] + g1 * st]])
    }
    fn region_linear(&self, regions: [Region; 2]) -> Result<crate::equilibria::Linear, Error> {
        self.classify([0.0, 0.0], regions)
    }
    fn linear_at(&self, q: [f64; 2], regions: [Region; 2]) -> Result<crate::equilibria::Linear, Error> {
        self.classify(q, regions)
    }
    fn state(&self, q: [f64; 2]) -> State {
        crate::equilibria::static_state_of(self.eps, q[0], q[1])
    }
}

/// J of the 4(N + M)-state model at ξ₁, θ₁ = q on the fields of `regions`.
struct RegionJacobian<'s, 'a> {
    at: &'s SeveralStatics<'a>,
    q: [f64; 2],
    regions: [Region; 2],
}

impl crate::modal::ForStateDim for RegionJacobian<'_, '_> {
    type Output = nalgebra::DMatrix<f64>;
    fn with<const S: usize>(self) -> Result<Self::Output, Error> {
        let sys = self.at.sys;
        let m = crate::modal::ModalModel::<S>::with_integrals(sys.case(), sys.integrals(), self.at.speed_normal)?;
        let mut x = [0.0; S];
        x[idx::XI] = self.q[0];
        x[idx::THETA] = self.q[1];
        let j = m.jacobian_in(&x, self.regions);
        Ok(nalgebra::DMatrix::from_fn(S, S, |r, c| j[r][c]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::equilibria::{Equilibria, Shape, Stability};

    fn single(case: &Case, ratio: f64) -> Equilibria {
        let sys = Aeroelastic::new(case).unwrap();
        let f = crate::flutter::flutter_of(&sys, &crate::flutter::FlutterOptions::default()).unwrap();
        crate::equilibria::equilibria(&sys.at_speed(ratio * f.speed).unwrap()).unwrap()
    }

    fn several(case: &Case, ratio: f64) -> (Equilibria, crate::multimode::ModalSystem, f64) {
        let sys = crate::multimode::ModalSystem::new(case).unwrap();
        let f = crate::multimode::flutter_of(&sys, &crate::flutter::FlutterOptions::default()).unwrap();
        let un = ratio * f.speed_normal;
        (crate::equilibria::equilibria_of(&SeveralStatics::new(&sys, un)).unwrap(), sys, un)
    }

    fn ends(s: &Shape) -> [State; 2] {
        match *s {
            Shape::Point(x) => [x, x],
            Shape::Continuum(a, b) => [a, b],
        }
    }

    /// One mode of each through the several-mode statics: the single-mode equilibria and
    /// region systems (a continuum, a preload, three cubic equilibria).
    #[test]
    fn one_mode_each_through_the_several_mode_statics_is_the_single_mode_answer() {
        let mut preload = Case::lee_1997_freeplay();
        preload.section.a = -0.3;
        preload.springs.pitch = crate::case::SpringLaw { preload: 1.0, ..crate::case::SpringLaw::freeplay(0.5) };
        let mut soft = Case::lee_1997();
        soft.springs.gamma_alpha = -10.0;
        for (case, ratio) in [(Case::lee_1997_freeplay(), 0.55), (preload, 0.5), (soft, 0.5), (soft, 1.2)] {
            let (a, (b, _, _)) = (single(&case, ratio), several(&case, ratio));
            assert_eq!(a.equilibria().count(), b.equilibria().count(), "{a:?} vs {b:?}");
            for (p, q) in a.equilibria().zip(b.equilibria()) {
                assert_eq!(p.regions, q.regions);
                assert_eq!(p.linear.stability, q.linear.stability);
                assert_eq!(p.linear.zero_eigenvalue, q.linear.zero_eigenvalue);
                assert!((p.linear.leading - q.linear.leading).norm() < 1e-9 * (1.0 + p.linear.leading.norm()));
                for (x, y) in ends(&p.shape).iter().zip(&ends(&q.shape)) {
                    for i in [idx::XI, idx::THETA] {
                        assert!((x[i] - y[i]).abs() < 1e-10 * (1.0 + x[i].abs()), "{p:?} vs {q:?}");
                    }
                }
            }
            assert_eq!(a.regions().count(), b.regions().count());
            for (p, q) in a.regions().zip(b.regions()) {
                assert_eq!((p.regions, p.linear.stability), (q.regions, q.linear.stability));
            }
        }
    }

    /// eken-kaya-2015 at 30° with 2+2 modes and a softening cubic pitch spring: three equilibria, each at rest in the full
    /// 16-state model (the higher modes' static amplitudes X_l = −D_ll⁻¹(0) D_ln(0) X_n, the lag
    /// states X/ε); the origin stable below the 2+2 flutter speed and fluttering above it, the
    /// outer two diverging.
    #[test]
    fn two_plus_two_softening_cubic() {
        let mut case = Case::eken_kaya_2015();
        case.wing.sweep_deg = 30.0;
        case.springs.gamma_alpha = -10.0;
        case.wing.bending_modes = 2;
        case.wing.torsion_modes = 2;
        for (ratio, origin) in [(0.5, Stability::Stable), (1.2, Stability::Flutter)] {
            let (e, sys, un) = several(&case, ratio);
            assert_eq!(e.equilibria().count(), 3, "{e:?}");
            let condensed = crate::multimode::CondensedSystem::new(&sys, un);
            let model = crate::modal::ModalModel::<16>::new(&case, un).unwrap();
            let w = case.aero.wagner;
            for q in e.equilibria() {
                let Shape::Point(x8) = q.shape else { panic!("{q:?}") };
                let zero = Complex64::new(0.0, 0.0);
                let all = condensed.expand(zero, Complex64::new(x8[idx::XI], 0.0), Complex64::new(x8[idx::THETA], 0.0));
                let mut x = [0.0; 16];
                for (c, v) in all.iter().enumerate() {
                    let [a, _, w1, w2] = sys.counts().slots(c);
                    x[a] = v.re;
                    x[w1] = v.re / w.eps1;
                    x[w2] = v.re / w.eps2;
                }
                let f = model.rhs(&x, &[0.0; crate::galerkin::MAX_DOF]);
                let size = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                assert!(f.iter().all(|v| v.abs() < 1e-12 * (1.0 + size)), "{q:?}: F = {f:?}");
                let want = if x8[idx::THETA] == 0.0 { origin } else { Stability::Divergence };
                assert_eq!(q.linear.stability, want, "at {ratio} U_F: {q:?}");
            }
        }
    }
}
