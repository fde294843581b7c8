//! Batched RK4: up to `N` trajectories (different speeds of one case, different cases, or
//! different initial states) advanced in lockstep, stored as structure of arrays so that the
//! compiler vectorises across trajectories.
//!
//! - [`Batch`] holds the states and the per-lane coefficients component-major
//!   (`x[component][lane]`), and [`Batch::step`] advances every lane by one RK4 step. Each lane
//!   gives **bit-for-bit** the states of [`Rk4::step`](crate::integrate::Rk4::step) on the same
//!   model, step, initial state and forcing flag: the lane kernel performs the same floating-point
//!   operations in the same order as [`Model::rhs`] and `Rk4::step_with_slope` (including the
//!   initial-value forcing `drive`, its exponentials carried by multiplication with
//!   e^(−ε dτ/2) and flushed to zero below 10⁻²⁹⁰). Rust never contracts `a * b + c` into a
//!   fused multiply-add, so this holds for every target and `-C target-cpu`.
//! - Fewer trajectories than lanes: the unused lanes are padded with a copy of the last
//!   trajectory and ignored.
//! - Lanes can also be loaded one at a time ([`Batch::idle`], [`Batch::load`],
//!   [`Batch::set_lane`]), each with its own model, state and forcing, as
//!   [`Rk4::checked`](crate::integrate::Rk4::checked) / [`Rk4::new`](crate::integrate::Rk4::new)
//!   start one: the lockstep runs of [`crate::settle`] refill a lane whose run ended, and count
//!   each lane's τ themselves.
//! - [`poincare_batch`] drives a batch to τ_end for bifurcation sweeps: per lane it hands the
//!   pitch maxima (falling crossings of θ′ = 0, located inside the step exactly like
//!   [`integrate::run`](crate::integrate::run) does with
//!   [`PoincareSection::PITCH_EXTREMA`](crate::integrate::PoincareSection::PITCH_EXTREMA)) to a
//!   callback once the lane's transient is over, and stops a lane that diverges.
//!
//! - Piecewise-linear springs ([`crate::restoring`]): a batch with a piecewise lane runs the
//!   kernel with switching. Each lane's laws are evaluated on the affine pieces (p, q) of the
//!   regions its step starts in, chosen once per step (selects, so the loop still vectorises),
//!   which is the trial step of [`located_step`](crate::integrate::located_step); the lanes
//!   whose switched coordinate ends in another region or whose rate changed sign (a possible
//!   graze) are flagged, and their step is re-taken by the scalar located step from the start
//!   state and forcing kept for it. Every lane is thus the located
//!   [`Rk4`](crate::integrate::Rk4) run bit for bit; smooth lanes in such a batch keep their
//!   bits (the excess is added on piecewise lanes only). The same kernel adds the quintic terms
//!   of polynomial laws ([`Model::rhs`] order, on those lanes only), so a batch with a piecewise
//!   or a quintic lane runs it; a batch of cubic lanes runs the kernel without either,
//!   unchanged.
//!
//! Lane count: the default [`LANES`] = 8. On the SSE2 path 4, 8 and 16 lanes cost the same per
//! trajectory to within 3 %: the kernel is bound by its ~317 floating-point operations per
//! trajectory step, two lanes per instruction, whatever the lane count. On the AVX2 path 8 and
//! 16 tie (11.7 and 11.6 ns per step per trajectory); on the AVX-512 path 16 lanes are about
//! 4 % faster than 8 (8.2 against 8.6 ns). 8 wastes less on padding than 16 in a sweep and
//! keeps the batch half the size. See BENCHMARKS.md, "Batched integrator".
//!
//! Vector instructions: the kernels ([`Batch::step`], [`poincare_batch`]) run on the
//! [`simd`] path chosen at run time, AVX-512 or AVX2 where the CPU has them and the
//! portable SSE2 build otherwise, or the one `SWEPTWING_SIMD` forces; every path gives the same
//! bits. [`Batch::set_simd`] switches one batch.
//!
//! State dimension: the lane storage and the loops over components use [`DIM`]. The 2-DOF
//! structure is assumed only in `Lanes::rhs` (rows [`idx::XI_RATE`] and [`idx::THETA_RATE`] are
//! the accelerations, the others the kinematics and the four lag equations), in the two
//! forcing rows and the cubic terms of ξ and θ, and in the divergence and crossing checks on θ,
//! θ′ and ξ.
//!
//! Like [`Rk4`](crate::integrate::Rk4), the batch does not flush the *states*: a lane that decays
//! for long enough reaches subnormal numbers and then slows down every lane of its batch.
//! [`poincare_batch`] stops lanes only when they diverge.

use crate::error::Error;
use crate::integrate::{Outcome, StopReason, hermite};
use crate::math::{abs, exp};
use crate::model::{Aeroelastic, Model, STATE_DIM, State, idx};
use crate::simd::{self, Path, PathError};

/// Default number of lanes of a [`Batch`] (see the module documentation for why 8).
pub const LANES: usize = 8;

/// Components of a lane's state ([`STATE_DIM`]).
pub const DIM: usize = STATE_DIM;

/// Same flush threshold as [`Rk4`](crate::integrate::Rk4) (`integrate::FORCING_FLUSH`).
const FORCING_FLUSH: f64 = 1e-290;

/// `N` RK4 steppers in lockstep: one step dτ and one τ for all lanes, one model, initial state
/// and forcing per lane.
#[derive(Debug, Clone, Copy)]
pub struct Batch<const N: usize = LANES> {
    models: [Model; N],
    active: usize,
    dt: f64,
    steps: u64,
    /// The vector instructions the kernels run with.
    simd: Path,
    /// Whether some lane's model is piecewise or has quintic terms (the kernel with switching
    /// and quintic terms, module docs).
    piecewise: bool,
    l: Lanes<N>,
}

/// The per-lane numbers, component-major and lane-minor (`[component][lane]`), so that one
/// component of all lanes is contiguous. The alignment lets SSE2 use the coefficients as aligned
/// memory operands (for even `N`, every row starts on a 16-byte boundary).
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
struct Lanes<const N: usize> {
    /// States, `x[component][lane]`.
    x: [[f64; N]; DIM],
    /// Rows of the accelerations ξ″, θ″ per unit state: `rows[row][component][lane]`.
    rows: [[[f64; N]; DIM]; 2],
    /// Cubic terms, `cubic[row][ξ³ or θ³][lane]`.
    cubic: [[[f64; N]; 2]; 2],
    /// Lag rates ε₁, ε₂ per lane.
    eps: [[f64; N]; 2],
    /// Forcing accelerations per unit φ′ (zero when not forced).
    amp: [[f64; N]; 2],
    /// ψ_j ε_j e^(−ε_j τ) at the current τ.
    lag: [[f64; N]; 2],
    /// e^(−ε_j dτ/2).
    half: [[f64; N]; 2],
    /// θ and θ′ at the start of the last watched step.
    prev: [[f64; N]; 2],
    /// θ″ at the start of the last watched step (its first stage).
    theta_accel: [f64; N],
    /// [`SETTLE`] mode: the whole state at the start of the last step, `start[component][lane]`.
    start: [[f64; N]; 8],
    /// [`SETTLE`] mode: `lag` at the start of the last step (with `start`, its first stage).
    start_lag: [[f64; N]; 2],
    /// [`SETTLE`] mode: 1 where the lane's last step was flagged, else 0.
    flags: [f64; N],
    /// Piecewise laws: e = p + q x per degree of freedom and region, `pw[dof][region][lane]`
    /// as (p, q) in two arrays (zero for a smooth law).
    pw_p: [[[f64; N]; 3]; 2],
    /// See `pw_p`.
    pw_q: [[[f64; N]; 3]; 2],
    /// The accelerations per unit excess, `map[row][dof][lane]` ([`Model::excess_map`]).
    map: [[[f64; N]; 2]; 2],
    /// Switching surfaces, `surf[dof][surface][lane]` (±∞ for a smooth law).
    surf: [[[f64; N]; 2]; 2],
    /// 1 where the lane's model is piecewise, else 0.
    pw: [f64; N],
    /// Quintic terms, `quintic[row][ξ⁵ or θ⁵][lane]` ([`Model::quintic`]).
    quintic: [[[f64; N]; 2]; 2],
    /// 1 where the lane's model has quintic terms, else 0.
    qn: [f64; N],
    /// 1 where the last step of a piecewise lane has to be re-taken by the located step (its
    /// end regions differ from its start ones, or a switched coordinate's rate changed sign).
    redo: [f64; N],
}

/// Kernel mode of [`Lanes::advance`]: the step alone.
const PLAIN: u8 = 0;
/// Kernel mode of [`Lanes::advance`]: also keep the Hermite data of θ′ = 0 crossings and flag
/// pitch maxima and states out of bounds ([`poincare_batch`]).
const MAXIMA: u8 = 1;
/// Kernel mode of [`Lanes::advance`]: also keep each lane's whole state and forcing at the
/// start of the step (with them its first stage: what
/// [`Watch::after_step`](crate::integrate::Watch::after_step) needs to locate a crossing) and
/// flag the lanes whose ξ′ or θ′ changed sign or whose state left the bounds (the lockstep runs
/// of [`crate::settle`]).
pub(crate) const SETTLE: u8 = 2;

impl<const N: usize> Batch<N> {
    /// A batch of `models.len()` trajectories (1 ≤ len ≤ N) with step `dt` starting at
    /// τ = 0, checked for every model with [`check_step`](crate::integrate::check_step)
    /// ([`Error::StepUnstable`], [`Error::StepTooSmall`], or [`Error::InvalidArgument`] naming
    /// `dt`). Lane `k` runs `models[k]` from `x0s[k]`, with the initial-value forcing when
    /// `forced[k]` (exactly as [`Rk4::new`](crate::integrate::Rk4::new)). `x0s` and `forced`
    /// hold either one entry per model or a single entry used for every lane. Lanes from
    /// `models.len()` to `N` are padded with copies of the last trajectory. The kernels run on
    /// the [`simd::selected`] path.
    pub fn new(models: &[Model], dt: f64, x0s: &[State], forced: &[bool]) -> Result<Self, Error> {
        let n = models.len();
        if n == 0 || n > N {
            return Err(Error::InvalidArgument {
                name: "models",
                value: n as f64,
                allowed: "a batch takes between 1 and N (its lane count) models",
            });
        }
        if !(x0s.len() == n || x0s.len() == 1) {
            return Err(Error::InvalidArgument {
                name: "x0s",
                value: x0s.len() as f64,
                allowed: "one initial state per model, or a single one for all",
            });
        }
        if !(forced.len() == n || forced.len() == 1) {
            return Err(Error::InvalidArgument {
                name: "forced",
                value: forced.len() as f64,
                allowed: "one forcing flag per model, or a single one for all",
            });
        }
        // Every lane's step, as `Rk4::checked` (an eigenvalue decomposition per model: not a hot path).
        for m in models {
            crate::integrate::check_step(m, dt)?;
        }
        let src = |lane: usize, len: usize| if len == 1 { 0 } else { lane.min(n - 1) };
        let mut b = Self::idle(&models[0], dt);
        b.active = n;
        for j in 0..N {
            let m = models[j.min(n - 1)];
            b.set_lane(j, m, &x0s[src(j, x0s.len())], forced[src(j, forced.len())]);
        }
        Ok(b)
    }

    /// A batch with step `dt` whose lanes all hold `model` at rest, unforced (stopped, as by
    /// [`Batch::stop_lane`]), for runs that load their lanes one by one ([`Batch::load`]);
    /// [`Batch::active`] is `N`. Nothing is checked.
    pub fn idle(model: &Model, dt: f64) -> Self {
        let mut b = Self {
            models: [*model; N],
            active: N,
            dt,
            steps: 0,
            simd: simd::selected(),
            piecewise: false,
            l: Lanes {
                x: [[0.0; N]; DIM],
                rows: [[[0.0; N]; DIM]; 2],
                cubic: [[[0.0; N]; 2]; 2],
                eps: [[0.0; N]; 2],
                amp: [[0.0; N]; 2],
                lag: [[0.0; N]; 2],
                half: [[0.0; N]; 2],
                prev: [[0.0; N]; 2],
                theta_accel: [0.0; N],
                start: [[0.0; N]; 8],
                start_lag: [[0.0; N]; 2],
                flags: [0.0; N],
                pw_p: [[[0.0; N]; 3]; 2],
                pw_q: [[[0.0; N]; 3]; 2],
                map: [[[0.0; N]; 2]; 2],
                surf: [[[0.0; N]; 2]; 2],
                pw: [0.0; N],
                quintic: [[[0.0; N]; 2]; 2],
                qn: [0.0; N],
                redo: [0.0; N],
            },
        };
        for j in 0..N {
            b.set_lane(j, *model, &[0.0; 8], false);
        }
        b
    }

    /// Loads a new trajectory into `lane`: `model` from `x0`, with the initial-value forcing
    /// when `forced`, as [`Rk4::checked`](crate::integrate::Rk4::checked) starts one: the step
    /// is checked for `model` first ([`check_step`](crate::integrate::check_step), one
    /// eigenvalue decomposition), and on an error the lane is left as it was. The other lanes
    /// are untouched; the lane's τ is the caller's to count.
    pub fn load(&mut self, lane: usize, model: Model, x0: &State, forced: bool) -> Result<(), Error> {
        crate::integrate::check_step(&model, self.dt)?;
        self.set_lane(lane, model, x0, forced);
        Ok(())
    }

    /// [`Batch::load`] without the step check, as [`Rk4::new`](crate::integrate::Rk4::new)
    /// starts a trajectory (for a model whose step was checked already, e.g. continuing a run).
    pub fn set_lane(&mut self, lane: usize, model: Model, x0: &State, forced: bool) {
        let (j, dt) = (lane, self.dt);
        self.models[j] = model;
        let m = &self.models[j];
        // J holds the accelerations' rows unchanged (rows 1 and 3).
        let lin = m.linear_matrix();
        let cubic = m.cubic();
        for k in 0..DIM {
            self.l.x[k][j] = x0[k];
            self.l.rows[0][k][j] = lin[(idx::XI_RATE, k)];
            self.l.rows[1][k][j] = lin[(idx::THETA_RATE, k)];
        }
        for r in 0..2 {
            for c in 0..2 {
                self.l.cubic[r][c][j] = cubic[r][c];
            }
        }
        // As in `Rk4::new`.
        let w = *m.wagner();
        let amp = if forced { m.initial_forcing(x0[idx::XI], x0[idx::THETA]) } else { [0.0, 0.0] };
        let lag = if forced && amp != [0.0, 0.0] { [w.psi1 * w.eps1, w.psi2 * w.eps2] } else { [0.0, 0.0] };
        let half = [exp(-0.5 * w.eps1 * dt), exp(-0.5 * w.eps2 * dt)];
        let eps = m.lag_rates();
        for r in 0..2 {
            self.l.eps[r][j] = eps[r];
            self.l.amp[r][j] = amp[r];
            self.l.lag[r][j] = lag[r];
            self.l.half[r][j] = half[r];
        }
        let (pieces, map, surf) = (m.affine_pieces(), m.excess_map(), m.switching_surfaces());
        for d in 0..2 {
            for r in 0..3 {
                self.l.pw_p[d][r][j] = pieces[d][r].0;
                self.l.pw_q[d][r][j] = pieces[d][r].1;
            }
            for k in 0..2 {
                self.l.map[d][k][j] = map[d][k];
                self.l.surf[d][k][j] = surf[d][k];
            }
        }
        self.l.pw[j] = if m.is_piecewise() { 1.0 } else { 0.0 };
        let quintic = m.quintic();
        for r in 0..2 {
            for c in 0..2 {
                self.l.quintic[r][c][j] = quintic[r][c];
            }
        }
        self.l.qn[j] = if m.has_quintic() { 1.0 } else { 0.0 };
        self.l.redo[j] = 0.0;
        self.piecewise = self.l.pw.iter().chain(&self.l.qn).any(|&p| p != 0.0);
    }

    /// A batch of one case at several free-stream speeds U* (1 ≤ `speeds.len()` ≤ N), all from
    /// `x0` with the same forcing flag.
    pub fn from_speeds(sys: &Aeroelastic, speeds: &[f64], dt: f64, x0: &State, forced: bool) -> Result<Self, Error> {
        if speeds.is_empty() || speeds.len() > N {
            return Err(Error::InvalidArgument {
                name: "speeds",
                value: speeds.len() as f64,
                allowed: "a batch takes between 1 and N (its lane count) speeds",
            });
        }
        let first = sys.at_speed(speeds[0])?;
        let mut models = [first; N];
        for (m, &u) in models.iter_mut().zip(speeds).skip(1) {
            *m = sys.at_speed(u)?;
        }
        Self::new(&models[..speeds.len()], dt, core::slice::from_ref(x0), &[forced])
    }

    /// Number of lanes in use (the rest are padding).
    pub fn active(&self) -> usize {
        self.active
    }

    /// The model of `lane`.
    pub fn model(&self, lane: usize) -> &Model {
        &self.models[lane]
    }

    /// The step dτ.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// τ reached: steps × dτ, as [`Rk4::tau`](crate::integrate::Rk4::tau).
    pub fn tau(&self) -> f64 {
        self.steps as f64 * self.dt
    }

    /// The state of `lane`.
    pub fn state(&self, lane: usize) -> State {
        core::array::from_fn(|k| self.l.x[k][lane])
    }

    /// All states, component-major: `states()[component][lane]`.
    pub fn states(&self) -> &[[f64; N]; DIM] {
        &self.l.x
    }

    /// Stops `lane`: its state and forcing are set to zero, so it stays exactly at rest (no
    /// non-finite or subnormal numbers slow the other lanes down) and its state no longer
    /// means anything.
    pub fn stop_lane(&mut self, lane: usize) {
        for k in 0..DIM {
            self.l.x[k][lane] = 0.0;
        }
        for r in 0..2 {
            self.l.amp[r][lane] = 0.0;
            self.l.lag[r][lane] = 0.0;
        }
    }

    /// F(X) of `lane` at the current τ, as [`Rk4::slope`](crate::integrate::Rk4::slope).
    pub fn slope(&self, lane: usize, x: &State) -> State {
        let s = self.l.lag[0][lane] + self.l.lag[1][lane];
        self.models[lane].rhs(x, [self.l.amp[0][lane] * s, self.l.amp[1][lane] * s])
    }

    /// The vector instructions the batch's kernels run with.
    pub fn simd(&self) -> Path {
        self.simd
    }

    /// Runs the batch's kernels on `path` from now on: the same bits on every path, only the
    /// speed changes. [`PathError::Unsupported`] if this CPU or build cannot run it (see
    /// [`simd::supported`]); the batch keeps its path then.
    pub fn set_simd(&mut self, path: Path) -> Result<(), PathError> {
        if !path.is_supported() {
            return Err(PathError::Unsupported(path));
        }
        self.simd = path;
        Ok(())
    }

    /// One RK4 step of every lane; advances τ by dτ.
    #[inline]
    pub fn step(&mut self) {
        self.advance::<PLAIN>([0.0; 2]);
        self.steps += 1;
    }

    /// [`Lanes::advance`] on the batch's [`simd`](Self::simd) path (without advancing the step
    /// count).
    ///
    /// A batch with a piecewise lane runs the kernel with switching (`PW`): every lane's laws
    /// on the affine pieces of the regions its step starts in, the lanes flagged whose step
    /// needs location; their step is then re-taken from the kept start state and forcing by
    /// the scalar [`located_step`](crate::integrate::located_step), so that the lane is the
    /// located [`Rk4`](crate::integrate::Rk4) run bit for bit. A batch of smooth lanes runs the
    /// kernel without (`PW` = false), unchanged.
    #[inline(never)]
    fn advance<const MODE: u8>(&mut self, bounds: [f64; 2]) -> bool {
        let (l, dt) = (&mut self.l, self.dt);
        if !self.piecewise {
            return simd::run(
                self.simd,
                #[inline(always)]
                move || l.advance::<MODE, false>(dt, bounds),
            );
        }
        let event = simd::run(
            self.simd,
            #[inline(always)]
            move || l.advance::<MODE, true>(dt, bounds),
        );
        self.relocate();
        event
    }

    /// Re-takes the last step of every lane flagged by the kernel with switching with the
    /// scalar located step, from the lane's start state and forcing.
    #[cold]
    #[inline(never)]
    fn relocate(&mut self) {
        let dt = self.dt;
        for j in 0..N {
            if self.l.redo[j] == 0.0 {
                continue;
            }
            let x = self.start_state(j);
            let lag = [self.l.start_lag[0][j], self.l.start_lag[1][j]];
            let half = [self.l.half[0][j], self.l.half[1][j]];
            let amp = [self.l.amp[0][j], self.l.amp[1][j]];
            let (out, _, _) = crate::integrate::located_step(&self.models[j], dt, &x, lag, half, amp);
            for (k, v) in out.iter().enumerate() {
                self.l.x[k][j] = *v;
            }
        }
    }

    /// One RK4 step of every lane in [`SETTLE`] mode: keeps each lane's state and forcing
    /// at the start of the step ([`Batch::start_state`], [`Batch::start_slope`]), flags the lanes
    /// ([`Batch::flagged`]) whose new state is outside |θ| ≤ `bounds[0]`, |ξ| ≤ `bounds[1]` (or not
    /// finite), or whose ξ′ or θ′ crossed zero (strictly one side before, the other side or zero
    /// after), and returns whether it flagged any. Advances the batch's step count.
    #[inline]
    pub(crate) fn step_settle(&mut self, bounds: [f64; 2]) -> bool {
        let event = self.advance::<SETTLE>(bounds);
        self.steps += 1;
        event
    }

    /// The state of `lane` at the start of the last [`SETTLE`]-mode step.
    #[inline]
    pub(crate) fn start_state(&self, lane: usize) -> State {
        core::array::from_fn(|k| self.l.start[k][lane])
    }

    /// F(X) of `lane` at the start of the last [`SETTLE`]-mode step: its first stage k1,
    /// recomputed from the state and forcing kept then ([`Model::rhs`], the kernel's operations,
    /// so the same bits), as [`Rk4::step_with_slope`](crate::integrate::Rk4::step_with_slope)
    /// returns it.
    #[inline]
    pub(crate) fn start_slope(&self, lane: usize) -> State {
        let s = self.l.start_lag[0][lane] + self.l.start_lag[1][lane];
        self.models[lane].rhs(&self.start_state(lane), [self.l.amp[0][lane] * s, self.l.amp[1][lane] * s])
    }

    /// Whether the last [`SETTLE`]-mode step flagged `lane` (see [`Batch::step_settle`]).
    #[inline]
    pub(crate) fn flagged(&self, lane: usize) -> bool {
        self.l.flags[lane] != 0.0
    }
}

impl<const N: usize> Lanes<N> {
    /// F(X) of lane `j` with the forcing `d0`, `d1`: [`Model::rhs`] operation for operation.
    #[inline(always)]
    fn rhs(&self, j: usize, x: &State, d0: f64, d1: f64) -> State {
        let (xi, th) = (x[0], x[2]);
        let (xi3, th3) = (xi * xi * xi, th * th * th);
        let r = &self.rows;
        let c = &self.cubic;
        // r·x summed left to right, as `Model::rhs` writes it out.
        let (mut lin0, mut lin1) = (r[0][0][j] * x[0], r[1][0][j] * x[0]);
        for k in 1..DIM {
            lin0 += r[0][k][j] * x[k];
            lin1 += r[1][k][j] * x[k];
        }
        [
            x[1],
            lin0 + c[0][0][j] * xi3 + c[0][1][j] * th3 + d0,
            x[3],
            lin1 + c[1][0][j] * xi3 + c[1][1][j] * th3 + d1,
            th - self.eps[0][j] * x[4],
            th - self.eps[1][j] * x[5],
            xi - self.eps[0][j] * x[6],
            xi - self.eps[1][j] * x[7],
        ]
    }

    /// [`Lanes::rhs`] with the piecewise laws of lane `j` on the affine pieces `(p, q)` of its
    /// regions: [`Model::rhs_in`] operation for operation (the excess e = p + q x per degree of
    /// freedom added to the accelerations as M⁻¹ diag(−A11, −B11) e), on piecewise lanes only.
    #[inline(always)]
    fn rhs_pw(&self, j: usize, x: &State, d0: f64, d1: f64, pq: [[f64; 2]; 2], pw: bool) -> State {
        let mut f = self.rhs(j, x, d0, d1);
        // The quintic terms as `Model::rhs` adds them, after the forcing (on quintic lanes).
        let (xi, th) = (x[idx::XI], x[idx::THETA]);
        let (xi5, th5) = (xi * xi * xi * xi * xi, th * th * th * th * th);
        let q = &self.quintic;
        let b0 = f[idx::XI_RATE] + (q[0][0][j] * xi5 + q[0][1][j] * th5);
        let b1 = f[idx::THETA_RATE] + (q[1][0][j] * xi5 + q[1][1][j] * th5);
        let qn = self.qn[j] != 0.0;
        f[idx::XI_RATE] = if qn { b0 } else { f[idx::XI_RATE] };
        f[idx::THETA_RATE] = if qn { b1 } else { f[idx::THETA_RATE] };
        let e = [pq[0][0] + pq[0][1] * x[idx::XI], pq[1][0] + pq[1][1] * x[idx::THETA]];
        let m = &self.map;
        let a0 = f[idx::XI_RATE] + (m[0][0][j] * e[0] + m[0][1][j] * e[1]);
        let a1 = f[idx::THETA_RATE] + (m[1][0][j] * e[0] + m[1][1][j] * e[1]);
        f[idx::XI_RATE] = if pw { a0 } else { f[idx::XI_RATE] };
        f[idx::THETA_RATE] = if pw { a1 } else { f[idx::THETA_RATE] };
        f
    }

    /// The region of `v` relative to the surfaces of degree of freedom `d` as
    /// [`Model::regions`] decides it, as (below, above) (neither: inside), and the affine piece
    /// (p, q) there, by selects (no indexing, so that the loop vectorises).
    #[inline(always)]
    fn piece(&self, j: usize, d: usize, v: f64) -> [f64; 2] {
        let (below, above) = (v < self.surf[d][0][j], v > self.surf[d][1][j]);
        let pick = |a: &[[f64; N]; 3]| {
            let (lo, mid, hi) = (a[0][j], a[1][j], a[2][j]);
            let outer = if below { lo } else { hi };
            if below | above { outer } else { mid }
        };
        [pick(&self.pw_p[d]), pick(&self.pw_q[d])]
    }

    /// One step of every lane: `Rk4::step_with_slope` operation for operation, lane by lane in
    /// one loop the compiler vectorises across lanes. Inlined into each [`simd::run`] path (see
    /// `Batch::advance`), so it is compiled once per path.
    ///
    /// With `MODE` = [`MAXIMA`], it also keeps θ, θ′ at the start of the step and θ″ of the
    /// first stage (the Hermite data of a crossing), and returns whether any lane needs a look:
    /// its new state is outside the bounds `[θ, ξ]` (or not finite), or θ′ fell through zero.
    /// With [`SETTLE`], it keeps the whole state and forcing at the start of the step, flags
    /// the lanes whose new state is outside the bounds (or not finite), or whose ξ′ or θ′ crossed
    /// zero in either direction, and returns whether it flagged any. With [`PLAIN`] it returns
    /// `false`.
    ///
    /// With `PW` (a batch with piecewise lanes), every stage evaluates the lane's piecewise laws
    /// on the pieces of the regions its step starts in (chosen once per step), as the trial
    /// step of [`located_step`](crate::integrate::located_step) does; the whole start state and
    /// forcing are kept (as in [`SETTLE`] mode), and a piecewise lane is marked for the located
    /// step (`redo`) when a coordinate with a switching law ends in another region or its rate
    /// changed sign (a possible graze): a superset of the steps on which `located_step` locates
    /// a crossing, so the re-taken ones give its bits and the others are its trial. A marked
    /// lane also counts as an event in [`MAXIMA`] and is flagged in [`SETTLE`] mode, so that
    /// the exact checks run on its located state.
    #[inline(always)]
    fn advance<const MODE: u8, const PW: bool>(&mut self, h: f64, bounds: [f64; 2]) -> bool {
        let half_h = 0.5 * h;
        let sixth = h / 6.0;
        let mut event = false;
        // With switching, first (in loops of their own, which vectorise) the start state and
        // forcing kept, and every lane's pieces (p, q) of ξ and θ at the start.
        let mut pieces = [[0.0; N]; 4];
        if PW {
            for j in 0..N {
                for i in 0..DIM {
                    self.start[i][j] = self.x[i][j];
                }
                self.start_lag[0][j] = self.lag[0][j];
                self.start_lag[1][j] = self.lag[1][j];
            }
            for j in 0..N {
                let [p0, q0] = self.piece(j, 0, self.x[idx::XI][j]);
                let [p1, q1] = self.piece(j, 1, self.x[idx::THETA][j]);
                pieces[0][j] = p0;
                pieces[1][j] = q0;
                pieces[2][j] = p1;
                pieces[3][j] = q1;
            }
        }
        for j in 0..N {
            let (l0, l1) = (self.lag[0][j], self.lag[1][j]);
            let (h0, h1) = (self.half[0][j], self.half[1][j]);
            let (a0, a1) = (self.amp[0][j], self.amp[1][j]);
            let (m0, m1) = (l0 * h0, l1 * h1);
            let (e0, e1) = (m0 * h0, m1 * h1);
            let (s_start, s_mid, s_end) = (l0 + l1, m0 + m1, e0 + e1);
            let x: State = core::array::from_fn(|i| self.x[i][j]);

            let (k1, k2, k3, k4);
            if PW {
                let pw = self.pw[j] != 0.0;
                let pq = [[pieces[0][j], pieces[1][j]], [pieces[2][j], pieces[3][j]]];
                k1 = self.rhs_pw(j, &x, a0 * s_start, a1 * s_start, pq, pw);
                let t: State = core::array::from_fn(|i| x[i] + half_h * k1[i]);
                k2 = self.rhs_pw(j, &t, a0 * s_mid, a1 * s_mid, pq, pw);
                let t: State = core::array::from_fn(|i| x[i] + half_h * k2[i]);
                k3 = self.rhs_pw(j, &t, a0 * s_mid, a1 * s_mid, pq, pw);
                let t: State = core::array::from_fn(|i| x[i] + h * k3[i]);
                k4 = self.rhs_pw(j, &t, a0 * s_end, a1 * s_end, pq, pw);
            } else {
                k1 = self.rhs(j, &x, a0 * s_start, a1 * s_start);
                let t: State = core::array::from_fn(|i| x[i] + half_h * k1[i]);
                k2 = self.rhs(j, &t, a0 * s_mid, a1 * s_mid);
                let t: State = core::array::from_fn(|i| x[i] + half_h * k2[i]);
                k3 = self.rhs(j, &t, a0 * s_mid, a1 * s_mid);
                let t: State = core::array::from_fn(|i| x[i] + h * k3[i]);
                k4 = self.rhs(j, &t, a0 * s_end, a1 * s_end);
            }
            let out: State = core::array::from_fn(|i| x[i] + sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]));
            for i in 0..DIM {
                self.x[i][j] = out[i];
            }
            self.lag[0][j] = if e0 < FORCING_FLUSH { 0.0 } else { e0 };
            self.lag[1][j] = if e1 < FORCING_FLUSH { 0.0 } else { e1 };
            if MODE == MAXIMA {
                self.prev[0][j] = x[idx::THETA];
                self.prev[1][j] = x[idx::THETA_RATE];
                self.theta_accel[j] = k1[idx::THETA_RATE];
                // Any non-finite component makes the sum non-finite (a false alarm only when
                // finite components overflow it, and the exact test follows).
                let sum = out[1..].iter().fold(out[0], |s, &v| s + v);
                let inside = (abs(out[idx::THETA]) <= bounds[0]) & (abs(out[idx::XI]) <= bounds[1]) & sum.is_finite();
                let falling = (x[idx::THETA_RATE] > 0.0) & (out[idx::THETA_RATE] <= 0.0);
                event |= !inside | falling;
            }
            if MODE == SETTLE {
                for i in 0..DIM {
                    self.start[i][j] = x[i];
                }
                self.start_lag[0][j] = l0;
                self.start_lag[1][j] = l1;
                // As in `MAXIMA`, with the crossing rule of `integrate::Watch::after_step` on
                // ξ′ = 0 and θ′ = 0.
                let sum = out[0] + out[1] + out[2] + out[3] + out[4] + out[5] + out[6] + out[7];
                let inside = (abs(out[idx::THETA]) <= bounds[0]) & (abs(out[idx::XI]) <= bounds[1]) & sum.is_finite();
                let cross = |a: f64, b: f64| ((a < 0.0) & (b >= 0.0)) | ((a > 0.0) & (b <= 0.0));
                let flag = !inside
                    | cross(x[idx::XI_RATE], out[idx::XI_RATE])
                    | cross(x[idx::THETA_RATE], out[idx::THETA_RATE]);
                self.flags[j] = if flag { 1.0 } else { 0.0 };
                event |= flag;
            }
        }
        if PW {
            // The lanes to re-take, as `integrate::first_switch` decides there is nothing to
            // locate: the end in the start region and a rate that kept its sign (a NaN counts
            // as a change). A smooth law's surfaces are ±∞: its coordinate never changes
            // region, and its rate is not looked at.
            let mut any = false;
            for j in 0..N {
                let moved = |d: usize, c: usize| {
                    let (s0, s1) = (self.surf[d][0][j], self.surf[d][1][j]);
                    let (a, b) = (self.start[c][j], self.x[c][j]);
                    let switching = s0 > f64::NEG_INFINITY;
                    let rates = self.start[c + 1][j] * self.x[c + 1][j];
                    ((a < s0) != (b < s0)) | ((a > s1) != (b > s1)) | (switching & ((rates < 0.0) | rates.is_nan()))
                };
                let redo = (self.pw[j] != 0.0) & (moved(0, idx::XI) | moved(1, idx::THETA));
                self.redo[j] = if redo { 1.0 } else { 0.0 };
                if MODE == SETTLE && redo {
                    self.flags[j] = 1.0;
                }
                any |= redo;
            }
            if MODE != PLAIN {
                event |= any;
            }
        }
        event
    }
}

/// Settings of [`poincare_batch`].
#[derive(Debug, Clone, Copy)]
pub struct BatchOptions<'a, const N: usize = LANES> {
    /// End time τ_end (all lanes).
    pub tau_end: f64,
    /// Per lane: pitch maxima before this τ are not reported (the transient).
    pub tau_transient: [f64; N],
    /// Divergence bound on |θ|, radians (a lane also stops on any non-finite state).
    pub theta_bound: f64,
    /// Divergence bound on |ξ|, semichords.
    pub xi_bound: f64,
    /// Stop flag, polled every [`crate::control::POLL_STEPS`] steps: a set flag ends every lane
    /// with [`StopReason::Interrupted`].
    pub stop: Option<&'a core::sync::atomic::AtomicBool>,
}

impl<const N: usize> BatchOptions<'_, N> {
    /// Run to `tau_end`, reporting maxima from `tau_transient` on in every lane, with the
    /// divergence bounds of [`RunOptions::default`](crate::integrate::RunOptions) (|θ| ≤ 2π, |ξ| ≤ 10³).
    pub fn new(tau_end: f64, tau_transient: f64) -> Self {
        Self {
            tau_end,
            tau_transient: [tau_transient; N],
            theta_bound: crate::integrate::THETA_BOUND,
            xi_bound: crate::integrate::XI_BOUND,
            stop: None,
        }
    }
}

/// Runs `batch` from its current τ to `options.tau_end` (the same number of steps as
/// [`integrate::run`](crate::integrate::run)) and calls `on_max(lane, τ, θ)` for every pitch
/// maximum of an active lane at τ ≥ `options.tau_transient[lane]`, in time order per lane.
///
/// A maximum is a falling crossing of θ′ = 0 (θ′ > 0 before the step, ≤ 0 after it), located by
/// the Illinois variant of regula falsi on the cubic Hermite interpolant of θ′ inside the step,
/// with θ interpolated there: the same arithmetic as `integrate::run` with
/// [`PoincareSection::PITCH_EXTREMA`](crate::integrate::PoincareSection::PITCH_EXTREMA), so the
/// maxima agree with it exactly.
///
/// A lane whose new state is non-finite or leaves |θ| ≤ `theta_bound`, |ξ| ≤ `xi_bound` stops
/// there (no maximum is reported for that step, as in `run`) and is parked with
/// [`Batch::stop_lane`]. Returns one [`Outcome`] per lane: [`StopReason::EndTime`] with the final
/// state, or [`StopReason::Diverged`] with τ, the step count and the state where it diverged.
/// Entries from [`Batch::active`] on are padding. The run ends early once every lane has stopped.
pub fn poincare_batch<const N: usize>(
    batch: &mut Batch<N>,
    options: &BatchOptions<'_, N>,
    mut on_max: impl FnMut(usize, f64, f64),
) -> Result<[Outcome; N], Error> {
    let o = options;
    crate::integrate::check_tau_end(o.tau_end)?;
    if !(o.theta_bound > 0.0 && o.xi_bound > 0.0) {
        return Err(Error::InvalidArgument {
            name: "theta_bound",
            value: o.theta_bound,
            allowed: "bounds must be > 0",
        });
    }
    if let Some(t) = o.tau_transient.iter().find(|t| t.is_nan()) {
        return Err(Error::InvalidArgument { name: "tau_transient", value: *t, allowed: "must not be NaN" });
    }
    let dt = batch.dt;
    let n_steps = libm::ceil((o.tau_end - batch.tau()) / dt - 1e-9).max(0.0) as u64;
    let mut out: [Outcome; N] = core::array::from_fn(|j| Outcome {
        reason: StopReason::EndTime,
        tau: batch.tau(),
        steps: 0,
        state: batch.state(j),
    });
    let mut running = [true; N];
    let (tb, xb) = (o.theta_bound, o.xi_bound);
    let mut left = N;
    for n in 1..=n_steps {
        let tau0 = batch.tau();
        let event = batch.advance::<MAXIMA>([tb, xb]);
        batch.steps += 1;
        if n % crate::control::POLL_STEPS == 0 && o.stop.is_some_and(|s| s.load(core::sync::atomic::Ordering::Relaxed))
        {
            for j in 0..N {
                if running[j] {
                    out[j] =
                        Outcome { reason: StopReason::Interrupted, tau: batch.tau(), steps: n, state: batch.state(j) };
                }
            }
            return Ok(out);
        }
        if !event {
            continue;
        }
        let tau1 = batch.tau();
        for j in 0..N {
            if !running[j] {
                continue;
            }
            let x1 = batch.state(j);
            if !(abs(x1[idx::THETA]) <= tb && abs(x1[idx::XI]) <= xb && x1.iter().all(|v| v.is_finite())) {
                out[j] = Outcome { reason: StopReason::Diverged, tau: tau1, steps: n, state: x1 };
                running[j] = false;
                left -= 1;
                batch.stop_lane(j);
                continue;
            }
            let (a, b) = (batch.l.prev[1][j], x1[idx::THETA_RATE]);
            if !(a > 0.0 && b <= 0.0) || j >= batch.active {
                continue;
            }
            let f1 = batch.slope(j, &x1);
            let th0 = batch.l.prev[0][j];
            let (t, theta) = locate_max(th0, x1[idx::THETA], a, b, batch.l.theta_accel[j], f1[idx::THETA_RATE], dt);
            let tau = tau0 + t * dt;
            if tau >= o.tau_transient[j] {
                on_max(j, tau, theta);
            }
        }
        if left == 0 {
            break;
        }
    }
    for j in 0..N {
        if running[j] {
            out[j] = Outcome { reason: StopReason::EndTime, tau: batch.tau(), steps: n_steps, state: batch.state(j) };
        }
    }
    Ok(out)
}

/// The crossing of θ′ = 0 inside a step with θ = `th0` → `th1`, θ′ = `r0` → `r1` and θ″ =
/// `a0`, `a1` at its ends: the fraction t of the step and θ there, located exactly as
/// `integrate::run` locates it.
#[inline(never)]
fn locate_max(th0: f64, th1: f64, r0: f64, r1: f64, a0: f64, a1: f64, h: f64) -> (f64, f64) {
    let t = crate::integrate::crossing_fraction(r0, r1, a0, a1, h, 0.0);
    // θ′ is θ's slope: the Hermite data of θ are (θ, θ′) at both ends.
    (t, hermite(th0, th1, r0, r1, h, t))
}
