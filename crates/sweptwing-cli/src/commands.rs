//! One function per command: load the case, compute with the core, hand a table to `output`.

use crate::output::Format;
use crate::output::{Table, emit, num, opt, text};
use crate::{CaseArgs, CliError, HarmonicArgs, OutArgs, SpeedArgs, SweepArg};
use std::io::Write;
use std::ops::ControlFlow;
use sweptwing_core::case::PRESETS;
use sweptwing_core::continuation::{BranchOptions, JumpOptions};
use sweptwing_core::flutter::Speed;
use sweptwing_core::flutter::{FlutterOptions, vg as vg_data};
use sweptwing_core::harmonic_balance::{HarmonicSet, HbOptions, Layout};
use sweptwing_core::integrate::{DecayStop, Rk4, RunOptions, Sink, StopReason, initial_state, run};
use sweptwing_core::io::load_case;
use sweptwing_core::lco::{LcoOptions, measure};
use sweptwing_core::model::Aeroelastic;
use sweptwing_core::sweep::{Table2Comparison, flutter_sweep as sweep_flutter, table2};
use sweptwing_core::{Case, Flutter, LiftSlope};

/// The case with the command-line overrides applied and validated.
fn case_of(args: &CaseArgs, sweep: Option<f64>) -> Result<Case, CliError> {
    let mut case = load_case(&args.case)?;
    if let Some(s) = sweep {
        case.wing.sweep_deg = s;
    }
    if let Some(l) = &args.lift_slope {
        case.aero.lift_slope = parse_lift_slope(l)?;
    }
    case.validate().map_err(|e| CliError::input(format!("{}: {e}", args.case)))?;
    Ok(case)
}

fn parse_lift_slope(s: &str) -> Result<LiftSlope, CliError> {
    s.parse().map_err(|_| CliError::input(format!("--lift-slope {s}: must be 2pi, 3d or a number > 0")))
}

/// `A:B:STEP` (inclusive of B when on the grid), `A,B,C`, or one number.
pub fn parse_range_step(option: &str, s: &str) -> Result<Vec<f64>, CliError> {
    let bad = || CliError::input(format!("{option} {s}: expected A:B:STEP, a list A,B,C or one number"));
    let parts: Vec<&str> = s.split(':').collect();
    let values = match parts.as_slice() {
        [a, b, step] => {
            let (a, b, step): (f64, f64, f64) = (
                a.trim().parse().map_err(|_| bad())?,
                b.trim().parse().map_err(|_| bad())?,
                step.trim().parse().map_err(|_| bad())?,
            );
            if !(a.is_finite() && b.is_finite() && step.is_finite() && step > 0.0 && b >= a) {
                return Err(CliError::input(format!("{option} {s}: needs A <= B and STEP > 0")));
            }
            let n = ((b - a) / step + 1e-9).floor() as usize;
            if n > 1_000_000 {
                return Err(CliError::input(format!("{option} {s}: more than a million points")));
            }
            (0..=n).map(|i| a + i as f64 * step).collect()
        }
        [_] => s.split(',').map(|v| v.trim().parse::<f64>().map_err(|_| bad())).collect::<Result<Vec<_>, _>>()?,
        _ => return Err(bad()),
    };
    if values.iter().any(|v| !v.is_finite()) {
        return Err(bad());
    }
    Ok(values)
}

/// `A:B:N`: N points from A to B inclusive.
pub fn parse_linspace(option: &str, s: &str) -> Result<Vec<f64>, CliError> {
    let bad = || CliError::input(format!("{option} {s}: expected A:B:N with N >= 2 points"));
    let parts: Vec<&str> = s.split(':').collect();
    let [a, b, n] = parts.as_slice() else { return Err(bad()) };
    let (a, b): (f64, f64) = (a.trim().parse().map_err(|_| bad())?, b.trim().parse().map_err(|_| bad())?);
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if !(a.is_finite() && b.is_finite() && (2..=1_000_000).contains(&n)) {
        return Err(bad());
    }
    Ok((0..n).map(|i| a + (b - a) * i as f64 / (n - 1) as f64).collect())
}

pub fn cases(out: &OutArgs) -> Result<(), CliError> {
    let mut t = Table::new(vec!["name", "modes", "sweep_deg", "lift_slope", "description"]);
    for name in PRESETS {
        let c = Case::preset(name).expect("listed presets exist");
        let description = match name {
            "eken-kaya-2015" => "Eken & Kaya (2015) Table 1 swept cantilever wing",
            _ => "Lee, Gong & Wong (1997) two-dimensional typical section",
        };
        t.push(vec![
            text(name),
            text(c.wing.modes.to_string()),
            num(c.wing.sweep_deg),
            text(c.aero.lift_slope.to_string()),
            text(description),
        ]);
    }
    emit(out.output.as_deref(), &t.render(out.format()))
}

pub fn case_show(name: &str, output: Option<&str>) -> Result<(), CliError> {
    let case = load_case(name)?;
    emit(output, &case.to_toml())
}

const FLUTTER_COLUMNS: [&str; 7] =
    ["kind", "speed", "speed_normal", "frequency_ratio", "velocity_m_s", "sweep_deg", "lift_slope"];

fn flutter_row(case: &Case, f: &Flutter) -> Vec<serde_json::Value> {
    vec![
        text(f.kind.as_str()),
        num(f.speed),
        num(f.speed_normal),
        num(f.frequency_ratio),
        opt(f.velocity_m_s),
        num(case.wing.sweep_deg),
        num(case.lift_slope_value()),
    ]
}

pub fn flutter(args: &CaseArgs, sweep: &SweepArg, out: &OutArgs, max_speed: f64) -> Result<(), CliError> {
    let case = case_of(args, sweep.sweep_deg)?;
    let options = FlutterOptions { max_speed, ..FlutterOptions::default() };
    let f = sweptwing_core::flutter::flutter(&case, &options)?;
    let mut t = Table::new(FLUTTER_COLUMNS.to_vec());
    t.single = true;
    if f.kind == sweptwing_core::FlutterKind::Stable {
        t.notes.push(format!("stable up to U* = {} (the search limit, --max-speed)", f.speed));
    }
    t.push(flutter_row(&case, &f));
    emit(out.output.as_deref(), &t.render(out.format()))
}

pub fn flutter_sweep(args: &CaseArgs, out: &OutArgs, sweeps: &str, with_table2: bool) -> Result<(), CliError> {
    let case = case_of(args, None)?;
    let options = FlutterOptions::default();
    if with_table2 {
        if case.reference.b_omega_alpha.is_none() {
            return Err(CliError::input(format!(
                "{}: --table2 needs a case with reference.b_omega_alpha to convert to m/s",
                args.case
            )));
        }
        return print_table2(&table2(&case, &options)?, out);
    }
    let angles = parse_range_step("--sweep-deg", sweeps)?;
    let slopes = match &args.lift_slope {
        Some(l) => vec![parse_lift_slope(l)?],
        None => vec![LiftSlope::TwoPi, LiftSlope::ThreeD],
    };
    let rows = sweep_flutter(&case, &angles, &slopes, &options)?;
    let mut t = Table::new(vec![
        "sweep_deg",
        "lift_slope",
        "lift_slope_value",
        "kind",
        "speed",
        "speed_normal",
        "frequency_ratio",
        "velocity_m_s",
    ]);
    for r in &rows {
        let f = &r.flutter;
        t.push(vec![
            num(r.sweep_deg),
            text(r.lift_slope.to_string()),
            num(r.lift_slope_value),
            text(f.kind.as_str()),
            num(f.speed),
            num(f.speed_normal),
            num(f.frequency_ratio),
            opt(f.velocity_m_s),
        ]);
    }
    emit(out.output.as_deref(), &t.render(out.format()))
}

fn print_table2(rows: &[Table2Comparison], out: &OutArgs) -> Result<(), CliError> {
    emit(out.output.as_deref(), &table2_table(rows).render(out.format()))
}

/// The paper's Table 2 beside ours, with the differences in percent.
pub fn table2_table(rows: &[Table2Comparison]) -> Table {
    let mut t = Table::new(vec![
        "sweep_deg",
        "barmby_m_s",
        "paper_2pi_m_s",
        "ours_2pi_m_s",
        "diff_2pi_pct",
        "paper_3d_m_s",
        "ours_3d_m_s",
        "diff_3d_pct",
        "ours_3d_vs_barmby_pct",
    ]);
    t.notes.push("Eken & Kaya (2015) Table 2 beside sweptwing; differences are ours against the paper's.".into());
    for r in rows {
        let p = &r.paper;
        let (a, b) = (r.two_pi.velocity_m_s, r.three_d.velocity_m_s);
        t.push(vec![
            num(p.sweep_deg),
            num(p.barmby_m_s),
            num(p.two_pi_m_s),
            opt(a),
            opt(Table2Comparison::percent(a, p.two_pi_m_s)),
            num(p.three_d_m_s),
            opt(b),
            opt(Table2Comparison::percent(b, p.three_d_m_s)),
            opt(Table2Comparison::percent(b, p.barmby_m_s)),
        ]);
    }
    t
}

pub fn vg(args: &CaseArgs, sweep: &SweepArg, out: &OutArgs, speeds: &str) -> Result<(), CliError> {
    let case = case_of(args, sweep.sweep_deg)?;
    let speeds = parse_linspace("--speeds", speeds)?;
    if speeds.iter().any(|&s| s <= 0.0) {
        return Err(CliError::input("--speeds: every speed must be > 0"));
    }
    let points = vg_data(&case, &speeds)?;
    let mut t = Table::new(vec!["speed", "root", "real", "imag", "growth_rate", "damping_ratio", "frequency_ratio"]);
    for p in &points {
        for (i, r) in p.roots.iter().enumerate() {
            t.push(vec![
                num(p.speed),
                serde_json::Value::from(i),
                num(r.eigenvalue.re),
                num(r.eigenvalue.im),
                num(r.growth_rate),
                num(r.damping_ratio),
                num(r.frequency_ratio),
            ]);
        }
    }
    emit(out.output.as_deref(), &t.render(out.format()))
}

/// U*/U*_L for a run at U*: from the boundary the speed was resolved against, else computed
/// (`None` when the case has no flutter or divergence in the search range).
fn ratio_of(sys: &Aeroelastic, u: f64, boundary: Option<sweptwing_core::Flutter>) -> Option<f64> {
    boundary
        .or_else(|| sweptwing_core::flutter::flutter_of(sys, &FlutterOptions::default()).ok())
        .filter(|f| f.kind != sweptwing_core::FlutterKind::Stable)
        .map(|f| u / f.speed)
}

fn speed_of(s: &SpeedArgs) -> Speed {
    match (s.speed_ratio, s.speed) {
        (Some(r), _) => Speed::Ratio(r),
        (None, Some(u)) => Speed::Free(u),
        (None, None) => unreachable!("clap requires one of --speed-ratio, --speed"),
    }
}

/// Run settings of `simulate`.
pub struct SimulateArgs {
    pub dt: f64,
    pub tau_end: f64,
    pub every: u64,
    pub decay_stop: bool,
}

/// Streams sampled states straight to the writer: nothing is kept in memory.
struct RowWriter<W: Write> {
    out: W,
    format: Format,
    rows: u64,
    error: Option<std::io::Error>,
}

const STATE_COLUMNS: [&str; 9] = ["tau", "xi", "xi_rate", "theta", "theta_rate", "w1", "w2", "w3", "w4"];

impl<W: Write> RowWriter<W> {
    fn header(&mut self) -> std::io::Result<()> {
        match self.format {
            Format::Csv => writeln!(self.out, "{}", STATE_COLUMNS.join(",")),
            Format::Json => write!(self.out, "["),
            Format::Table => {
                let head: Vec<String> = STATE_COLUMNS.iter().map(|c| format!("{c:>14}")).collect();
                writeln!(self.out, "{}", head.join(""))
            }
        }
    }

    fn footer(&mut self) -> std::io::Result<()> {
        if self.format == Format::Json {
            writeln!(self.out, "\n]")?;
        }
        self.out.flush()
    }
}

impl<W: Write> Sink for RowWriter<W> {
    fn sample(&mut self, tau: f64, x: &sweptwing_core::State) -> ControlFlow<()> {
        let r = match self.format {
            Format::Csv => {
                writeln!(self.out, "{tau},{},{},{},{},{},{},{},{}", x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7])
            }
            Format::Json => {
                let sep = if self.rows == 0 { "\n" } else { ",\n" };
                let fields: Vec<String> = STATE_COLUMNS[1..]
                    .iter()
                    .zip(x.iter())
                    .map(|(k, v)| format!("\"{k}\": {}", serde_json::Value::from(*v)))
                    .collect();
                write!(self.out, "{sep}  {{\"tau\": {}, {}}}", serde_json::Value::from(tau), fields.join(", "))
            }
            Format::Table => {
                let cells: Vec<String> =
                    std::iter::once(tau).chain(x.iter().copied()).map(|v| format!("{v:>14.6e}")).collect();
                writeln!(self.out, "{}", cells.join(""))
            }
        };
        self.rows += 1;
        match r {
            Ok(()) => ControlFlow::Continue(()),
            Err(e) => {
                self.error = Some(e);
                ControlFlow::Break(())
            }
        }
    }
}

pub fn simulate(
    args: &CaseArgs,
    sweep: &SweepArg,
    speed: &SpeedArgs,
    run_args: &SimulateArgs,
    format: Format,
    output: Option<&str>,
) -> Result<(), CliError> {
    let case = case_of(args, sweep.sweep_deg)?;
    let sys = Aeroelastic::new(&case)?;
    let (u, _) = speed_of(speed).resolve(&sys)?;
    let x0 = initial_state(&case);
    let mut rk = Rk4::new(sys.at_speed(u)?, run_args.dt, &x0, true)?;
    let options = RunOptions {
        dt: run_args.dt,
        tau_end: run_args.tau_end,
        every: run_args.every,
        decay: run_args.decay_stop.then(DecayStop::default),
        ..RunOptions::default()
    };
    if options.every == 0 {
        return Err(CliError::input("--every 0: must be >= 1"));
    }
    let sink: Box<dyn Write> = match output {
        None | Some("-") => Box::new(std::io::BufWriter::new(std::io::stdout().lock())),
        Some(p) => Box::new(std::io::BufWriter::new(
            std::fs::File::create(p).map_err(|e| CliError::input(format!("{p}: cannot write: {e}")))?,
        )),
    };
    let mut w = RowWriter { out: sink, format, rows: 0, error: None };
    let io = |e: std::io::Error| CliError::compute(format!("writing the output failed: {e}"));
    w.header().map_err(io)?;
    let outcome = run(&mut rk, &x0, &options, &mut w)?;
    if let Some(e) = w.error.take() {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            return Ok(());
        }
        return Err(io(e));
    }
    w.footer().map_err(io)?;
    let how = match outcome.reason {
        StopReason::EndTime => "reached the end time".to_string(),
        StopReason::Decayed => "decayed to rest (use --no-decay-stop to keep going)".to_string(),
        StopReason::Diverged | StopReason::NumericalInstability { .. } => "diverged".to_string(),
        StopReason::Sink | StopReason::Interrupted => "stopped".to_string(),
    };
    eprintln!("U* = {u}: {how} at tau = {:.6}, {} rows", outcome.tau, w.rows);
    if matches!(outcome.reason, StopReason::Diverged | StopReason::NumericalInstability { .. }) {
        return Err(CliError::compute(format!(
            "the response diverged at tau = {:.6} (|theta| beyond 2 pi or a non-finite state)",
            outcome.tau
        )));
    }
    Ok(())
}

pub fn lco(
    args: &CaseArgs,
    sweep: &SweepArg,
    speed: &SpeedArgs,
    out: &OutArgs,
    dt: f64,
    tau_end: f64,
) -> Result<(), CliError> {
    let case = case_of(args, sweep.sweep_deg)?;
    let sys = Aeroelastic::new(&case)?;
    let (u, boundary) = speed_of(speed).resolve(&sys)?;
    let options = LcoOptions { dt, tau_max: tau_end, ..LcoOptions::default() };
    let m = measure(&sys.at_speed(u)?, &initial_state(&case), true, &options)?;
    let ratio = ratio_of(&sys, u, boundary);
    let mut t = Table::new(vec![
        "kind",
        "amplitude_deg",
        "mean_deg",
        "plunge_amplitude",
        "frequency_ratio",
        "period_k",
        "tau_end",
        "converged",
        "speed",
        "speed_ratio",
    ]);
    t.single = true;
    let finite = |x: f64| if x.is_finite() { num(x) } else { serde_json::Value::Null };
    t.push(vec![
        text(m.kind.as_str()),
        finite(m.amplitude_deg),
        num(m.mean_deg),
        finite(m.plunge_amplitude),
        opt(m.frequency_ratio),
        serde_json::Value::from(m.period_k),
        num(m.tau_end),
        serde_json::Value::from(m.converged),
        num(u),
        opt(ratio),
    ]);
    if !m.converged {
        t.notes.push(format!("not settled by tau = {tau_end}: the figures are those of the last cycles"));
    }
    emit(out.output.as_deref(), &t.render(out.format()))
}

fn layout_of(h: &HarmonicArgs) -> Result<Layout, CliError> {
    let set = if h.all_harmonics { HarmonicSet::All } else { HarmonicSet::Odd };
    Layout::new(set, h.harmonics).map_err(|_| CliError::input(format!("--harmonics {}: must be 1..=25", h.harmonics)))
}

pub fn hb(
    args: &CaseArgs,
    sweep: &SweepArg,
    speed: &SpeedArgs,
    harmonics: &HarmonicArgs,
    out: &OutArgs,
) -> Result<(), CliError> {
    let case = case_of(args, sweep.sweep_deg)?;
    let layout = layout_of(harmonics)?;
    let sys = Aeroelastic::new(&case)?;
    let (u, boundary) = speed_of(speed).resolve(&sys)?;
    let sol = sweptwing_core::harmonic_balance::solve_at(&sys, u, layout, boundary.as_ref(), &HbOptions::default())?;
    let ex = sweptwing_core::continuation::stability(&sys, &sol)?;
    let e = sol.extent();
    let ratio = ratio_of(&sys, u, boundary);
    let mut t = Table::new(vec![
        "kind",
        "amplitude_deg",
        "mean_deg",
        "plunge_amplitude",
        "frequency_ratio",
        "period_k",
        "tau_end",
        "harmonics",
        "all_harmonics",
        "residual",
        "truncation",
        "stable",
        "leading_exponent",
        "speed",
        "speed_ratio",
    ]);
    t.single = true;
    t.push(vec![
        text("lco"),
        num(e.amplitude.to_degrees()),
        num(e.mean.to_degrees()),
        num(e.plunge_amplitude),
        num(sol.frequency_ratio()),
        serde_json::Value::from(1),
        serde_json::Value::Null,
        serde_json::Value::from(harmonics.harmonics),
        serde_json::Value::from(harmonics.all_harmonics),
        num(sol.residual),
        num(sol.truncation()),
        serde_json::Value::from(sweptwing_core::floquet::is_stable(&ex, 1e-7)),
        num(sweptwing_core::floquet::leading_real_part(&ex)),
        num(u),
        opt(ratio),
    ]);
    if sol.truncation() > 1e-3 {
        t.notes.push(format!(
            "the top harmonic carries {:.1e} of the motion: raise --harmonics for a converged answer",
            sol.truncation()
        ));
    }
    emit(out.output.as_deref(), &t.render(out.format()))
}

pub fn branch(
    args: &CaseArgs,
    sweep: &SweepArg,
    harmonics: &HarmonicArgs,
    out: &OutArgs,
    to: f64,
    stability: bool,
) -> Result<(), CliError> {
    let case = case_of(args, sweep.sweep_deg)?;
    let layout = layout_of(harmonics)?;
    let options =
        BranchOptions { harmonics: harmonics.harmonics, set: layout.set(), to, stability, ..BranchOptions::default() };
    let b = sweptwing_core::continuation::branch(&case, &options)?;
    let mut t = Table::new(vec![
        "speed_ratio",
        "speed",
        "velocity_m_s",
        "amplitude_deg",
        "mean_deg",
        "plunge_amplitude",
        "frequency_ratio",
        "stable",
        "leading_exponent",
        "label",
        "label_at",
        "truncation",
    ]);
    t.notes.push(format!(
        "{} onset at U*_L = {} (hopf coefficient {:.4}); continuation {}",
        b.criticality.as_str(),
        b.flutter.speed,
        b.hopf_coefficient,
        match b.end {
            sweptwing_core::continuation::BranchEnd::Reached => "reached the requested speed",
            sweptwing_core::continuation::BranchEnd::TurnedBack => "stopped: the branch turned back below flutter",
            sweptwing_core::continuation::BranchEnd::StepTooSmall => "stopped: the step fell below its minimum",
            sweptwing_core::continuation::BranchEnd::MaxPoints => "stopped at the point limit",
        }
    ));
    for p in &b.points {
        t.push(vec![
            num(p.speed_ratio),
            num(p.speed),
            opt(case.velocity_m_s(p.speed)),
            num(p.amplitude_deg),
            num(p.mean_deg),
            num(p.plunge_amplitude),
            num(p.frequency_ratio),
            p.stable.map_or(serde_json::Value::Null, serde_json::Value::from),
            opt(p.leading_exponent),
            p.label.map_or(serde_json::Value::Null, |l| text(l.as_str())),
            opt(p.label_at),
            num(p.truncation),
        ]);
    }
    emit(out.output.as_deref(), &t.render(out.format()))
}

pub fn jumps(
    args: &CaseArgs,
    sweep: &SweepArg,
    harmonics: &HarmonicArgs,
    out: &OutArgs,
    to: f64,
    step: f64,
) -> Result<(), CliError> {
    let case = case_of(args, sweep.sweep_deg)?;
    let layout = layout_of(harmonics)?;
    if !(step.is_finite() && step > 0.0 && step < to) {
        return Err(CliError::input(format!("--step {step}: must be > 0 and below --to")));
    }
    let options = JumpOptions {
        branch: BranchOptions { harmonics: harmonics.harmonics, set: layout.set(), to, ..BranchOptions::default() },
        step,
        ..JumpOptions::default()
    };
    let j = sweptwing_core::continuation::jumps(&case, &options)?;
    let mut t = Table::new(vec!["source", "event", "speed_ratio", "speed_ratio_to"]);
    let row = |t: &mut Table, source: &str, event: &str, a: f64, b: Option<f64>| {
        t.push(vec![text(source), text(event), num(a), opt(b)]);
    };
    for &u in &j.branch.up {
        row(&mut t, "branch", "jump-up", u, None);
    }
    for &d in &j.branch.down {
        row(&mut t, "branch", "jump-down", d, None);
    }
    for &(a, b) in &j.branch.bistable {
        row(&mut t, "branch", "bistable", a, Some(b));
    }
    for (label, at) in &j.bifurcations {
        row(&mut t, "branch", label.as_str(), *at, None);
    }
    for &u in &j.up {
        row(&mut t, "time-domain", "jump-up", u, None);
    }
    for &d in &j.down {
        row(&mut t, "time-domain", "jump-down", d, None);
    }
    if t.rows.is_empty() {
        t.notes.push(format!("no jumps and no bistable range up to U/U_L = {to}"));
    }
    emit(out.output.as_deref(), &t.render(out.format()))
}

/// Ctrl-C asks a long sweep to stop; the points done are kept and written.
pub fn interrupt_flag() -> &'static std::sync::atomic::AtomicBool {
    use std::sync::OnceLock;
    use std::sync::atomic::{AtomicBool, Ordering};
    static FLAG: OnceLock<&'static AtomicBool> = OnceLock::new();
    FLAG.get_or_init(|| {
        let flag: &'static AtomicBool = Box::leak(Box::new(AtomicBool::new(false)));
        let _ = ctrlc::set_handler(move || flag.store(true, Ordering::Relaxed));
        flag
    })
}

/// A progress bar on stderr when it is a terminal; silent otherwise.
pub fn progress_bar(len: usize, what: &str) -> Option<indicatif::ProgressBar> {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new(len as u64);
    if let Ok(style) = indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({eta})") {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(what.to_string());
    Some(bar)
}

#[allow(clippy::too_many_arguments)]
pub fn bifurcation(
    args: &CaseArgs,
    sweep: &SweepArg,
    out: &OutArgs,
    from: f64,
    to: f64,
    points: usize,
    direction: crate::DirectionArg,
    tau_end: f64,
    batched: bool,
) -> Result<(), CliError> {
    use sweptwing_core::sweep::{BifurcationOptions, Control, Direction, bifurcation as diagram};
    let case = case_of(args, sweep.sweep_deg)?;
    if !(from.is_finite() && to.is_finite() && from > 0.0 && to > from) {
        return Err(CliError::input(format!("--from {from} --to {to}: need 0 < R0 < R1")));
    }
    if !(2..=100_000).contains(&points) {
        return Err(CliError::input(format!("--points {points}: must be 2..=100000")));
    }
    let ratios: Vec<f64> = (0..points).map(|i| from + (to - from) * i as f64 / (points - 1) as f64).collect();
    let dir = match direction {
        crate::DirectionArg::Up => Direction::Up,
        crate::DirectionArg::Down => Direction::Down,
        crate::DirectionArg::Both => Direction::Both,
        crate::DirectionArg::FromRest => Direction::FromRest,
    };
    let total = if dir == Direction::Both { 2 * points } else { points };
    let bar = progress_bar(total, "bifurcation");
    let tick = || {
        if let Some(b) = &bar {
            b.inc(1);
        }
    };
    let stop = interrupt_flag();
    let control = Control { progress: Some(&tick), stop: Some(stop) };
    let options = BifurcationOptions {
        lco: LcoOptions { tau_max: tau_end, ..LcoOptions::default() },
        ..BifurcationOptions::default()
    };
    let pts = if batched {
        if dir != Direction::FromRest {
            return Err(CliError::input("--batched needs --direction from-rest (lockstep runs are independent)"));
        }
        sweptwing_core::sweep::bifurcation_batched(&case, &ratios, tau_end, 0.5 * tau_end, 1e-4, &control)?
    } else {
        diagram(&case, &ratios, dir, &options, &control)?
    };
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let mut t = bifurcation_table(&pts);
    if stop.load(std::sync::atomic::Ordering::Relaxed) {
        t.notes.push(format!("interrupted: {} of {total} speeds done", pts.len()));
        eprintln!("interrupted: writing the {} speeds done", pts.len());
    }
    emit(out.output.as_deref(), &t.render(out.format()))
}

/// A bifurcation diagram as a table: one row per Poincaré point.
pub fn bifurcation_table(pts: &[sweptwing_core::sweep::BifurcationPoint]) -> Table {
    let mut t = Table::new(vec!["speed_ratio", "direction", "alpha_deg", "kind", "mean_deg", "converged"]);
    for p in pts {
        for a in &p.alpha_deg {
            t.push(vec![
                num(p.speed_ratio),
                text(p.direction.as_str()),
                num(*a),
                text(p.kind.as_str()),
                opt(p.mean_deg),
                serde_json::Value::from(p.converged),
            ]);
        }
    }
    t
}
