//! LCO branches by pseudo-arclength continuation of the harmonic balance in speed, from the
//! Hopf (linear flutter) point through folds, with the stability of every point (Hill's method)
//! and bifurcation labels; and the jumps and bistable ranges those branches imply.
//!
//! Unknowns z = (u, ρ): the balance unknowns u (see [`crate::harmonic_balance`]) and the speed
//! ratio ρ = U/U_L. The branch leaves the Hopf point with amplitude ~0, where the speed is not a
//! good parameter, so its first two points fix θ's first-harmonic amplitude a₁^θ instead and solve
//! for (the rest of u, ρ). Then each step predicts z + Δs·t along the unit tangent t and corrects
//! with Newton on R(z) = 0, t·(z − z_pred) = 0; the tangent solves [∂R/∂z; t_oldᵀ] t = [0; 1].
//! Folds are where the tangent's ρ-component changes sign, located by the Illinois method on the
//! arclength. Stability changes are classified by the crossing Floquet exponent: real (multiplier
//! +1: a fold, or else a branch point such as the symmetry-breaking pitchfork of swept wings),
//! Im σ = ω/2 (multiplier −1: period doubling), otherwise Neimark-Sacker (torus).

use crate::case::Case;
use crate::error::Error;
use crate::floquet::{hill_exponents, is_stable, leading_real_part, phase_mode};
use crate::flutter::{Flutter, FlutterKind, FlutterOptions, flutter_of};
use crate::harmonic_balance::{
    HarmonicBalance, HarmonicSet, Layout, MAX_UNKNOWNS, PITCH, guess_from_mode, jacobian, lu_solve, pack, residual,
    unpack,
};
use crate::model::Aeroelastic;
use num_complex::Complex64;
use std::vec::Vec;

/// A bifurcation along a branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Label {
    /// The Hopf point the branch starts from (the linear flutter speed, amplitude 0).
    Hopf,
    /// A turning point in speed (saddle-node of limit cycles).
    Fold,
    /// A Floquet multiplier crosses −1.
    PeriodDoubling,
    /// A complex pair of multipliers crosses the unit circle.
    NeimarkSacker,
    /// A real multiplier crosses +1 without a fold (symmetry breaking or transcritical).
    BranchPoint,
}

impl Label {
    /// The name users see.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Hopf => "hopf",
            Self::Fold => "fold",
            Self::PeriodDoubling => "period-doubling",
            Self::NeimarkSacker => "neimark-sacker",
            Self::BranchPoint => "branch-point",
        }
    }
}

/// Onset of the limit cycles at the flutter point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Criticality {
    /// Small stable LCOs grow above the flutter speed.
    Supercritical,
    /// Unstable LCOs exist below the flutter speed (a dangerous, hysteretic onset).
    Subcritical,
}

impl Criticality {
    /// The name users see.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Supercritical => "supercritical",
            Self::Subcritical => "subcritical",
        }
    }
}

/// Settings of [`branch`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchOptions {
    /// Highest harmonic H.
    pub harmonics: usize,
    /// Odd harmonics only, or all (with the constant).
    pub set: HarmonicSet,
    /// Continue up to this speed ratio U/U_L.
    pub to: f64,
    /// θ's first-harmonic amplitude of the first point, radians.
    pub start_amplitude: f64,
    /// First arclength step.
    pub step: f64,
    /// Largest arclength step.
    pub max_step: f64,
    /// Smallest arclength step before the continuation gives up.
    pub min_step: f64,
    /// Most points.
    pub max_points: usize,
    /// Compute the stability of every point (Hill's method, in parallel once the branch is done).
    pub stability: bool,
}

impl Default for BranchOptions {
    fn default() -> Self {
        Self {
            harmonics: 9,
            set: HarmonicSet::Odd,
            to: 3.0,
            start_amplitude: 5e-3,
            step: 0.02,
            max_step: 0.1,
            min_step: 1e-6,
            max_points: 2000,
            stability: true,
        }
    }
}

/// One point of a branch.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchPoint {
    /// U/U_L.
    pub speed_ratio: f64,
    /// Free-stream U*.
    pub speed: f64,
    /// Half the peak-to-peak of θ, degrees.
    pub amplitude_deg: f64,
    /// Mean of θ, degrees.
    pub mean_deg: f64,
    /// Half the peak-to-peak of ξ.
    pub plunge_amplitude: f64,
    /// ω/ω_α.
    pub frequency_ratio: f64,
    /// Stability (`None` when not computed).
    pub stable: Option<bool>,
    /// The largest real part of the Floquet exponents other than the phase mode (per τ).
    pub leading_exponent: Option<f64>,
    /// A bifurcation at this point.
    pub label: Option<Label>,
    /// For a labelled stability change: the speed ratio where the leading Floquet exponent
    /// crosses zero, interpolated between this point and the one before (a fold's own ρ).
    pub label_at: Option<f64>,
    /// Truncation estimate of the balance (see [`HarmonicBalance::truncation`]).
    pub truncation: f64,
    /// The solution (none at the Hopf point).
    pub solution: Option<HarmonicBalance>,
}

/// A continued LCO branch.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    /// The flutter point it starts from.
    pub flutter: Flutter,
    /// Onset at the Hopf point.
    pub criticality: Criticality,
    /// ρ − 1 ≈ c (a₁^θ)² near the Hopf point: the sign gives the criticality.
    pub hopf_coefficient: f64,
    /// The points, in arclength order, labelled points included.
    pub points: Vec<BranchPoint>,
    /// Why the continuation stopped.
    pub end: BranchEnd,
}

/// Why a continuation stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BranchEnd {
    /// Reached the requested speed ratio.
    Reached,
    /// The branch turned back below the flutter speed.
    TurnedBack,
    /// The step fell below the minimum (the corrector kept failing).
    StepTooSmall,
    /// Point limit.
    MaxPoints,
}

/// The continuation state: a validated system, its flutter point and the harmonic layout.
struct Continuer<'a> {
    sys: &'a Aeroelastic,
    layout: Layout,
    un_l: f64,
    n: usize,
}

type Vector = [f64; MAX_UNKNOWNS];
type Matrix = [[f64; MAX_UNKNOWNS]; MAX_UNKNOWNS];

impl Continuer<'_> {
    fn model(&self, rho: f64) -> Result<crate::model::Model, Error> {
        self.sys.at_speed_normal(rho * self.un_l)
    }

    /// R(z) into r (n entries).
    fn residual(&self, z: &Vector, r: &mut Vector) -> Result<(), Error> {
        let model = self.model(z[self.n])?;
        residual(&model, &self.layout, &z[..self.n], &mut r[..self.n]);
        Ok(())
    }

    /// ∂R/∂z into the first n rows and n + 1 columns of `jac`.
    fn jacobian(&self, z: &Vector, jac: &mut Matrix) -> Result<(), Error> {
        let n = self.n;
        let rho = z[n];
        let model = self.model(rho)?;
        jacobian(&model, &self.layout, &z[..n], jac);
        let h = 1e-6 * rho;
        let (mut rp, mut rm) = ([0.0; MAX_UNKNOWNS], [0.0; MAX_UNKNOWNS]);
        residual(&self.model(rho + h)?, &self.layout, &z[..n], &mut rp[..n]);
        residual(&self.model(rho - h)?, &self.layout, &z[..n], &mut rm[..n]);
        for i in 0..n {
            jac[i][n] = (rp[i] - rm[i]) / (2.0 * h);
        }
        Ok(())
    }

    /// Newton on R(z) = 0, c·z = value from `z`. Returns the iterations used.
    fn correct(&self, z: &mut Vector, c: &Vector, value: f64) -> Result<usize, Error> {
        let n = self.n;
        let mut r = [0.0; MAX_UNKNOWNS];
        let mut jac = Box::new([[0.0; MAX_UNKNOWNS]; MAX_UNKNOWNS]);
        for it in 1..=12 {
            self.residual(z, &mut r)?;
            r[n] = dot(c, z, n + 1) - value;
            self.jacobian(z, &mut jac)?;
            jac[n][..=n].copy_from_slice(&c[..=n]);
            let mut step = [0.0; MAX_UNKNOWNS];
            for i in 0..=n {
                step[i] = -r[i];
            }
            lu_solve(&mut jac, n + 1, &mut step[..=n]).map_err(|_| Error::NoConvergence {
                what: "continuation corrector (singular Jacobian)",
                iterations: it,
                residual: norm(&r, n + 1),
            })?;
            for i in 0..=n {
                z[i] += step[i];
            }
            if !z[..=n].iter().all(|v| v.is_finite()) {
                break;
            }
            if norm(&step, n + 1) <= 1e-11 * (1.0 + norm(z, n + 1)) {
                return Ok(it);
            }
        }
        Err(Error::NoConvergence { what: "continuation corrector", iterations: 12, residual: norm(&r, n + 1) })
    }

    /// The unit tangent at z, oriented along `previous`.
    fn tangent(&self, z: &Vector, previous: &Vector) -> Result<Vector, Error> {
        let n = self.n;
        let mut jac = Box::new([[0.0; MAX_UNKNOWNS]; MAX_UNKNOWNS]);
        self.jacobian(z, &mut jac)?;
        jac[n][..=n].copy_from_slice(&previous[..=n]);
        let mut t = [0.0; MAX_UNKNOWNS];
        t[n] = 1.0;
        lu_solve(&mut jac, n + 1, &mut t[..=n]).map_err(|_| Error::NoConvergence {
            what: "continuation tangent (singular Jacobian)",
            iterations: 1,
            residual: f64::NAN,
        })?;
        let s = norm2(&t, n + 1);
        for v in t.iter_mut().take(n + 1) {
            *v /= s;
        }
        Ok(t)
    }

    fn solution(&self, z: &Vector) -> Result<HarmonicBalance, Error> {
        let (fourier, omega) = unpack(&self.layout, &z[..self.n]);
        Ok(HarmonicBalance {
            layout: self.layout,
            fourier,
            omega,
            speed_normal: z[self.n] * self.un_l,
            residual: 0.0,
            iterations: 0,
        })
    }
}

fn dot(a: &Vector, b: &Vector, n: usize) -> f64 {
    a[..n].iter().zip(&b[..n]).map(|(x, y)| x * y).sum()
}
fn norm(a: &Vector, n: usize) -> f64 {
    a[..n].iter().fold(0.0, |m, x| m.max(x.abs()))
}
fn norm2(a: &Vector, n: usize) -> f64 {
    a[..n].iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Floquet exponents of a harmonic-balance solution by Hill's method, with perturbation
/// harmonics up to N = H + 4 (at least 8): a perturbation of an orbit carrying harmonics up to H
/// needs a few more than H to resolve the physical exponents (checked against the monodromy
/// matrix in the tests).
pub fn stability(sys: &Aeroelastic, sol: &HarmonicBalance) -> Result<[Complex64; 8], Error> {
    let model = sys.at_speed_normal(sol.speed_normal)?;
    hill_exponents(&model, sol, hill_harmonics(sol.layout.order()))
}

/// The Hill truncation used for an orbit with highest harmonic `order`.
pub fn hill_harmonics(order: usize) -> usize {
    (order + 4).max(crate::floquet::DEFAULT_HILL_HARMONICS)
}

/// Continues the LCO branch of `case` from its flutter (Hopf) point up to `options.to`.
pub fn branch(case: &Case, options: &BranchOptions) -> Result<Branch, Error> {
    let sys = Aeroelastic::new(case)?;
    let o = options;
    if !(o.to.is_finite() && o.to > 1.0) {
        return Err(Error::InvalidArgument { name: "to", value: o.to, allowed: "must be a speed ratio > 1" });
    }
    let layout = Layout::new(o.set, o.harmonics)?;
    let fl = flutter_of(&sys, &FlutterOptions::default())?;
    match fl.kind {
        FlutterKind::Flutter => {}
        FlutterKind::Divergence => {
            return Err(Error::NoHopf { what: "the linear boundary is divergence, not flutter" });
        }
        FlutterKind::Stable => return Err(Error::NoFlutter { up_to: fl.speed }),
    }
    let n = layout.unknowns();
    let c = Continuer { sys: &sys, layout, un_l: fl.speed_normal, n };
    let omega0 = fl.eigenvalue.im;
    let a_slot = layout.slot(PITCH, 1, false);

    // First two points at fixed first-harmonic pitch amplitude.
    let mut e = [0.0; MAX_UNKNOWNS];
    e[a_slot] = 1.0;
    let start = |amp: f64, guess: Option<&Vector>| -> Result<Vector, Error> {
        let mut z = match guess {
            Some(g) => {
                let mut z = *g;
                let s = amp / g[a_slot];
                for i in 0..n {
                    if i != layout.omega_slot() {
                        z[i] *= s;
                    }
                }
                z
            }
            None => {
                let g = guess_from_mode(layout, fl.speed_normal, omega0, fl.eigenvector[0], amp);
                let mut z = [0.0; MAX_UNKNOWNS];
                pack(&layout, &g.fourier, g.omega, &mut z[..n]);
                z[n] = 1.0;
                z
            }
        };
        c.correct(&mut z, &e, amp)?;
        Ok(z)
    };
    let a0 = o.start_amplitude;
    let z0 = start(a0, None)?;
    let z1 = start(2.0 * a0, Some(&z0))?;
    let hopf_coefficient = (z1[n] - 1.0) / (4.0 * a0 * a0);
    let criticality = if z1[n] >= z0[n] { Criticality::Supercritical } else { Criticality::Subcritical };

    let mut points = vec![BranchPoint {
        speed_ratio: 1.0,
        speed: fl.speed,
        amplitude_deg: 0.0,
        mean_deg: 0.0,
        plunge_amplitude: 0.0,
        frequency_ratio: fl.frequency_ratio,
        stable: None,
        leading_exponent: None,
        label: Some(Label::Hopf),
        label_at: Some(1.0),
        truncation: 0.0,
        solution: None,
    }];
    let make_point = |z: &Vector, label: Option<Label>| -> Result<BranchPoint, Error> {
        let sol = c.solution(z)?;
        let ext = sol.extent();
        Ok(BranchPoint {
            speed_ratio: z[n],
            speed: z[n] * fl.speed,
            amplitude_deg: ext.amplitude.to_degrees(),
            mean_deg: ext.mean.to_degrees(),
            plunge_amplitude: ext.plunge_amplitude,
            frequency_ratio: sol.frequency_ratio(),
            stable: None,
            leading_exponent: None,
            label,
            label_at: label.map(|_| z[n]),
            truncation: sol.truncation(),
            solution: Some(sol),
        })
    };
    points.push(make_point(&z0, None)?);
    points.push(make_point(&z1, None)?);

    let mut t = [0.0; MAX_UNKNOWNS];
    for i in 0..=n {
        t[i] = z1[i] - z0[i];
    }
    let s = norm2(&t, n + 1);
    t.iter_mut().take(n + 1).for_each(|v| *v /= s);
    let mut t = c.tangent(&z1, &t)?;
    let mut z = z1;
    let mut ds = o.step;
    let end = loop {
        if points.len() >= o.max_points {
            break BranchEnd::MaxPoints;
        }
        let mut zp = z;
        for i in 0..=n {
            zp[i] += ds * t[i];
        }
        let value = dot(&t, &zp, n + 1);
        let mut zn = zp;
        let ok = c.correct(&mut zn, &t, value).and_then(|it| {
            let sol_ok = zn[layout.omega_slot()] > 0.0;
            let tn = c.tangent(&zn, &t)?;
            // Reject steps that turn the tangent by more than ~35°: the predictor jumped.
            if !sol_ok || dot(&tn, &t, n + 1) < 0.8 {
                return Err(Error::NoConvergence { what: "continuation step", iterations: it, residual: f64::NAN });
            }
            Ok((it, tn))
        });
        match ok {
            Err(_) => {
                ds *= 0.5;
                if ds < o.min_step {
                    break BranchEnd::StepTooSmall;
                }
            }
            Ok((it, tn)) => {
                if t[n] * tn[n] < 0.0 {
                    let zf = locate_fold(&c, &z, &t, ds)?;
                    points.push(make_point(&zf, Some(Label::Fold))?);
                }
                points.push(make_point(&zn, None)?);
                z = zn;
                t = tn;
                ds = if it <= 3 {
                    (ds * 1.5).min(o.max_step)
                } else if it >= 7 {
                    ds * 0.6
                } else {
                    ds
                };
                if z[n] >= o.to {
                    break BranchEnd::Reached;
                }
                if z[n] < 0.5 {
                    break BranchEnd::TurnedBack;
                }
            }
        }
    };
    if o.stability {
        label_stability(&sys, &mut points)?;
    }
    Ok(Branch { flutter: fl, criticality, hopf_coefficient, points, end })
}

/// Floquet exponents of every point (in parallel: each point is independent), then labels
/// where the stability changes away from a fold.
fn label_stability(sys: &Aeroelastic, points: &mut [BranchPoint]) -> Result<(), Error> {
    use rayon::prelude::*;
    let exponents: Vec<Option<[Complex64; 8]>> = points
        .par_iter()
        .map(|p| p.solution.as_ref().map(|s| stability(sys, s)).transpose())
        .collect::<Result<_, Error>>()?;
    for (p, ex) in points.iter_mut().zip(&exponents) {
        if let Some(ex) = ex {
            p.stable = Some(is_stable(ex, 1e-7));
            p.leading_exponent = Some(leading_real_part(ex));
        }
    }
    for i in 1..points.len() {
        let (prev, now) = (points[i - 1].stable, points[i].stable);
        if let (Some(a), Some(b), Some(ex)) = (prev, now, exponents[i].as_ref()) {
            // A real multiplier passes +1 at every fold: a stability change within three points of
            // one is the fold itself (the exponents are least accurate there).
            let near_fold =
                points[i.saturating_sub(3)..(i + 3).min(points.len())].iter().any(|q| q.label == Some(Label::Fold));
            if a != b && !near_fold && points[i].label.is_none() {
                let w = points[i].solution.as_ref().map_or(0.0, |s| s.omega);
                points[i].label = Some(classify(ex, w));
                let (ga, gb) =
                    (points[i - 1].leading_exponent.unwrap_or(0.0), points[i].leading_exponent.unwrap_or(0.0));
                let (ra, rb) = (points[i - 1].speed_ratio, points[i].speed_ratio);
                points[i].label_at = Some(if gb != ga { ra + (rb - ra) * (-ga) / (gb - ga) } else { rb });
            }
        }
    }
    Ok(())
}

/// Locates a fold between z (tangent t) and the point at arclength ds by the Illinois method on
/// the ρ-component of the tangent.
fn locate_fold(c: &Continuer<'_>, z: &Vector, t: &Vector, ds: f64) -> Result<Vector, Error> {
    let n = c.n;
    let at = |s: f64| -> Result<(Vector, f64), Error> {
        let mut zp = *z;
        for i in 0..=n {
            zp[i] += s * t[i];
        }
        let value = dot(t, &zp, n + 1);
        let mut zc = zp;
        c.correct(&mut zc, t, value)?;
        let tc = c.tangent(&zc, t)?;
        Ok((zc, tc[n]))
    };
    let (mut a, mut fa) = (0.0, t[n]);
    let (mut b, mut fb) = (ds, at(ds)?.1);
    let mut best = at(ds)?.0;
    let mut side = 0;
    for _ in 0..30 {
        let s = (a * fb - b * fa) / (fb - fa);
        let (zs, fs) = at(s)?;
        best = zs;
        if fs.abs() < 1e-10 || (b - a).abs() < 1e-12 * ds.abs().max(1e-300) {
            break;
        }
        if (fs > 0.0) == (fb > 0.0) {
            b = s;
            fb = fs;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = s;
            fa = fs;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    Ok(best)
}

/// Classifies a stability change by the crossing exponent (the leading one besides the phase
/// mode) at the point past it; `w` is the orbit's ω per τ.
fn classify(ex: &[Complex64; 8], w: f64) -> Label {
    let ph = phase_mode(ex);
    let (_, lead) = ex
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != ph)
        .max_by(|a, b| a.1.re.total_cmp(&b.1.re))
        .expect("eight exponents");
    let im = lead.im.abs();
    if im < 0.05 * w {
        Label::BranchPoint
    } else if (im - 0.5 * w).abs() < 0.05 * w {
        Label::PeriodDoubling
    } else {
        Label::NeimarkSacker
    }
}

/// Jump speeds and bistable ranges implied by a branch's stable segments. A stable segment
/// that ends at a fold (or a period-doubling or torus bifurcation) forces a jump; one that ends
/// at a branch point hands over to the bifurcating branch (for the supercritical pitchfork of
/// symmetric LCOs, continuously), so it is listed among the bifurcations, not the jumps.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchJumps {
    /// Speed ratios where a stable segment ends on increasing speed (the response must jump).
    pub up: Vec<f64>,
    /// Speed ratios where a stable segment ends on decreasing speed.
    pub down: Vec<f64>,
    /// Ranges of speed ratio where two stable LCOs coexist.
    pub bistable: Vec<(f64, f64)>,
}

/// Reads the jumps off a branch: its stable segments, their ends, and their overlaps.
pub fn jumps_of(branch: &Branch, to: f64) -> BranchJumps {
    // (lo, hi, starts at the Hopf point, reaches the end, ends at a branch point)
    let mut segments: Vec<(f64, f64, bool, bool, bool)> = Vec::new();
    let pts = &branch.points;
    let mut i = 0;
    while i < pts.len() {
        if pts[i].stable == Some(true) {
            let start = i;
            while i + 1 < pts.len() && pts[i + 1].stable == Some(true) {
                i += 1;
            }
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for p in &pts[start..=i] {
                lo = lo.min(p.speed_ratio);
                hi = hi.max(p.speed_ratio);
            }
            let from_hopf = start <= 1 || pts[start - 1].label == Some(Label::Hopf);
            if from_hopf {
                lo = 1.0;
            }
            let to_end = i + 1 == pts.len() && hi >= to;
            let at_branch_point = pts.get(i + 1).is_some_and(|q| q.label == Some(Label::BranchPoint));
            segments.push((lo, hi, from_hopf, to_end, at_branch_point));
        }
        i += 1;
    }
    let up = segments.iter().filter(|s| !s.3 && !s.4).map(|s| s.1).collect();
    let down = segments.iter().filter(|s| !s.2).map(|s| s.0).collect();
    let mut bistable = Vec::new();
    for (a, sa) in segments.iter().enumerate() {
        for sb in &segments[a + 1..] {
            let (lo, hi) = (sa.0.max(sb.0), sa.1.min(sb.1));
            if lo < hi {
                bistable.push((lo, hi));
            }
        }
    }
    BranchJumps { up, down, bistable }
}

/// Jumps and hysteresis of a case: read off the continued branch and confirmed by continued
/// time-domain sweeps up and down in speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Jumps {
    /// The branch's reading.
    pub branch: BranchJumps,
    /// Bifurcations along the branch other than folds: (label, speed ratio).
    pub bifurcations: Vec<(Label, f64)>,
    /// Jumps seen in the time domain raising the speed.
    pub up: Vec<f64>,
    /// Jumps seen in the time domain lowering the speed.
    pub down: Vec<f64>,
    /// The up sweep.
    pub up_sweep: Vec<crate::sweep::SweepPoint>,
    /// The down sweep.
    pub down_sweep: Vec<crate::sweep::SweepPoint>,
}

/// Settings of [`jumps`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JumpOptions {
    /// The branch to read jumps from.
    pub branch: BranchOptions,
    /// Speed-ratio step of the time-domain sweeps.
    pub step: f64,
    /// Lowest speed ratio of the sweeps.
    pub from: f64,
    /// Relative change in amplitude or frequency that counts as a jump.
    pub threshold: f64,
    /// Measurement settings of each time-domain run.
    pub lco: crate::lco::LcoOptions,
}

impl Default for JumpOptions {
    fn default() -> Self {
        Self {
            branch: BranchOptions::default(),
            step: 0.01,
            from: 1.02,
            threshold: 0.05,
            lco: crate::lco::LcoOptions::default(),
        }
    }
}

/// Finds the jump speeds and bistable ranges of a case from its continued branch, and confirms
/// them with time-domain sweeps up to `options.branch.to` and back down.
pub fn jumps(case: &Case, options: &JumpOptions) -> Result<Jumps, Error> {
    let o = options;
    if !(o.step.is_finite() && o.step > 0.0) {
        return Err(Error::InvalidArgument { name: "step", value: o.step, allowed: "must be > 0" });
    }
    let b = branch(case, &o.branch)?;
    let read = jumps_of(&b, o.branch.to);
    let bifurcations = b
        .points
        .iter()
        .filter_map(|p| {
            p.label
                .filter(|l| !matches!(l, Label::Hopf | Label::Fold))
                .map(|l| (l, p.label_at.unwrap_or(p.speed_ratio)))
        })
        .collect();
    let n = ((o.branch.to - o.from) / o.step).round().max(1.0) as usize;
    let ratios: Vec<f64> = (0..=n).map(|i| o.from + (o.branch.to - o.from) * i as f64 / n as f64).collect();
    let up_sweep = crate::sweep::continued_sweep(case, &ratios, &o.lco, None)?;
    let top = up_sweep.last().map(|p| p.lco.state);
    let down_ratios: Vec<f64> = ratios.iter().rev().copied().collect();
    let down_sweep = crate::sweep::continued_sweep(case, &down_ratios, &o.lco, top)?;
    Ok(Jumps {
        branch: read,
        bifurcations,
        up: crate::sweep::sweep_jumps(&up_sweep, o.threshold),
        down: crate::sweep::sweep_jumps(&down_sweep, o.threshold),
        up_sweep,
        down_sweep,
    })
}
