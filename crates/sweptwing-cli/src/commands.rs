//! One function per command: parse the options into a request, run the operation, present the
//! record. Every computation lives in `sweptwing_core::ops`.

use crate::output::{Destination, Format, csv_lines, number, render, row_number};
use crate::{CaseArgs, CliError, HarmonicArgs, OutArgs, SpeedArgs, SweepArg, shorten};
use std::io::Write;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};
use sweptwing_core::io::{CaseError, read_case};
use sweptwing_core::ops::{self, Control, Record, RowSink, STATE_COLUMNS, SimulateStop, Speed};
use sweptwing_core::{Case, LiftSlope, State};

/// The most points a range option may expand to (the sweep cap of the operations layer).
const MAX_POINTS: usize = ops::limits::MAX_SWEEP_POINTS;

/// The case named on the command line: a built-in name, a TOML file, or `-` for TOML on stdin
/// (capped as a file is, [`sweptwing_core::io::MAX_CASE_FILE_BYTES`]).
fn load_case(name: &str) -> Result<Case, CaseError> {
    if name == "-" {
        return read_case(std::io::stdin().lock(), "<stdin>");
    }
    sweptwing_core::io::load_case(name)
}

/// The case with the command-line overrides applied and validated.
pub fn case_of(args: &CaseArgs, sweep: Option<f64>) -> Result<Case, CliError> {
    let case = load_case(&args.case)?;
    let overrides = ops::Overrides {
        sweep_deg: sweep,
        lift_slope: args.lift_slope.as_deref().map(lift_slope).transpose()?,
        modes: args.modes.as_deref().map(modes).transpose()?,
    };
    ops::prepare(case, &overrides).map_err(|e| CliError::from(e).context(&shorten(&args.case)))
}

fn lift_slope(s: &str) -> Result<LiftSlope, CliError> {
    s.parse().map_err(|_| CliError::input(format!("--lift-slope {}: must be 2pi, 3d or a number > 0", shorten(s))))
}

/// `N+M` with whole N and M (their range is the case's check).
fn modes(s: &str) -> Result<(u8, u8), CliError> {
    let bad = || CliError::input(format!("--modes {}: must be N+M with N and M from 1 to 4, e.g. 2+2", shorten(s)));
    let (n, m) = s.split_once('+').ok_or_else(bad)?;
    Ok((n.trim().parse().map_err(|_| bad())?, m.trim().parse().map_err(|_| bad())?))
}

fn parse_number(option: &str, text: &str, s: &str) -> Result<f64, CliError> {
    s.trim()
        .parse()
        .map_err(|_| CliError::input(format!("{option} {}: '{}' is not a number", shorten(text), shorten(s))))
}

/// `A:B:STEP` (inclusive of B when on the grid), `A,B,C`, or one number.
pub fn parse_range_step(option: &str, s: &str) -> Result<Vec<f64>, CliError> {
    let parts: Vec<&str> = s.split(':').collect();
    let values = match parts.as_slice() {
        [a, b, step] => {
            let (a, b, step) =
                (parse_number(option, s, a)?, parse_number(option, s, b)?, parse_number(option, s, step)?);
            if !(a.is_finite() && b.is_finite() && step.is_finite() && step > 0.0 && b >= a) {
                return Err(CliError::input(format!("{option} {}: needs finite A <= B and STEP > 0", shorten(s))));
            }
            let n = ((b - a) / step + 1e-9).floor();
            if n >= MAX_POINTS as f64 {
                return Err(CliError::input(format!(
                    "{option} {}: {} points, above the cap of {MAX_POINTS}",
                    shorten(s),
                    number(n + 1.0)
                )));
            }
            (0..=n as usize).map(|i| a + i as f64 * step).collect()
        }
        [_] => s.split(',').map(|v| parse_number(option, s, v)).collect::<Result<Vec<_>, _>>()?,
        _ => {
            return Err(CliError::input(format!(
                "{option} {}: expected A:B:STEP, a list A,B,C or one number",
                shorten(s)
            )));
        }
    };
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err(CliError::input(format!("{option} {}: {v} is not a finite number", shorten(s))));
    }
    if values.len() > MAX_POINTS {
        return Err(CliError::input(format!("{option}: {} values, above the cap of {MAX_POINTS}", values.len())));
    }
    Ok(values)
}

/// `A:B:N`: N points from A to B inclusive.
pub fn parse_linspace(option: &str, s: &str) -> Result<Vec<f64>, CliError> {
    let parts: Vec<&str> = s.split(':').collect();
    let [a, b, n] = parts.as_slice() else {
        return Err(CliError::input(format!("{option} {}: expected A:B:N (N points from A to B)", shorten(s))));
    };
    let (a, b) = (parse_number(option, s, a)?, parse_number(option, s, b)?);
    let n: u64 = n
        .trim()
        .parse()
        .map_err(|_| CliError::input(format!("{option} {}: N = '{}' is not a whole number", shorten(s), shorten(n))))?;
    if !(a.is_finite() && b.is_finite()) {
        return Err(CliError::input(format!("{option} {}: A and B must be finite", shorten(s))));
    }
    if n < 2 {
        return Err(CliError::input(format!("{option} {}: N = {n}: needs at least 2 points", shorten(s))));
    }
    if n > MAX_POINTS as u64 {
        return Err(CliError::input(format!("{option} {}: N = {n}: above the cap of {MAX_POINTS} points", shorten(s))));
    }
    Ok(ops::linspace(a, b, n as usize))
}

fn speed_of(s: &SpeedArgs) -> Speed {
    match (s.speed_ratio, s.speed) {
        (Some(r), _) => Speed::Ratio(r),
        (None, Some(u)) => Speed::Free(u),
        (None, None) => Speed::Ratio(f64::NAN),
    }
}

fn harmonics_of(h: &HarmonicArgs) -> ops::Harmonics {
    ops::Harmonics { harmonics: h.harmonics, all: h.all_harmonics }
}

/// Ctrl-C asks the running operation to stop; the points done are kept and written, and the
/// command exits 130. A second Ctrl-C exits at once.
pub fn interrupt_flag() -> &'static AtomicBool {
    use std::sync::OnceLock;
    static FLAG: OnceLock<&'static AtomicBool> = OnceLock::new();
    FLAG.get_or_init(|| {
        let flag: &'static AtomicBool = Box::leak(Box::new(AtomicBool::new(false)));
        let _ = ctrlc::set_handler(move || {
            if flag.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
        });
        flag
    })
}

fn interrupted() -> bool {
    interrupt_flag().load(Ordering::Relaxed)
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

/// Runs `op` under Ctrl-C and, for sweeps, a progress bar of `points` ticks.
fn controlled<T>(
    points: Option<(usize, &str)>,
    op: impl FnOnce(&Control<'_>) -> sweptwing_core::Result<T>,
) -> Result<T, CliError> {
    let bar = points.and_then(|(n, what)| progress_bar(n, what));
    let tick = || {
        if let Some(b) = &bar {
            b.inc(1);
        }
    };
    let control = Control { progress: Some(&tick), stop: Some(interrupt_flag()) };
    let out = op(&control);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    Ok(out?)
}

/// Presents a record: warnings on stderr, the table in the asked format, then exit 130 when the
/// run was interrupted (the rows done are written first).
fn present<R: Record>(record: &R, out: &OutArgs, dest: &Destination) -> Result<(), CliError> {
    let t = record.table();
    for w in &t.warnings {
        eprintln!("warning: {w}");
    }
    dest.write(&render(&t, out.format()))?;
    if interrupted() {
        return Err(CliError::interrupted(format!("interrupted: wrote the {} rows done", t.rows.len())));
    }
    Ok(())
}

/// `validate`: every published comparison ([`ops::validation`]); exit 1 after the table when a
/// row lies outside its claimed agreement.
pub fn validate(out: &OutArgs) -> Result<(), CliError> {
    let dest = Destination::new(out.output.as_deref())?;
    let record = controlled(Some((ops::COMPARISONS.len(), "comparisons")), ops::validation)?;
    present(&record, out, &dest)?;
    let outside: Vec<_> = record.disagreeing().map(|r| r.comparison.source).collect();
    if outside.is_empty() {
        Ok(())
    } else {
        Err(CliError::compute(format!(
            "{} of {} comparisons outside their claimed agreement ({})",
            outside.len(),
            record.rows.len(),
            outside.join("; ")
        )))
    }
}

pub fn cases(out: &OutArgs) -> Result<(), CliError> {
    let dest = Destination::new(out.output.as_deref())?;
    dest.write(&render(&ops::presets().table(), out.format()))
}

/// `case show`: the case as TOML, and with `derived` its conversion ([`ops::derived`]).
pub fn case_show(name: &str, output: Option<&str>, derived: bool, format: Option<Format>) -> Result<(), CliError> {
    let dest = Destination::new(output)?;
    let case = load_case(name)?;
    if !derived {
        return dest.write(&case.to_toml());
    }
    let format = format.unwrap_or(Format::Table);
    let table = render(&ops::derived(&case).table(), format);
    match format {
        // JSON and CSV stay machine-readable: the conversion alone.
        Format::Json | Format::Csv => dest.write(&table),
        _ => dest.write(&format!("{}\n{table}", case.to_toml())),
    }
}

pub fn flutter(
    args: &CaseArgs,
    sweep: &SweepArg,
    out: &OutArgs,
    max_speed: f64,
    aero: ops::AeroMethod,
) -> Result<(), CliError> {
    let dest = Destination::new(out.output.as_deref())?;
    let case = case_of(args, sweep.sweep_deg)?;
    let r = controlled(None, |c| ops::flutter(&case, &ops::FlutterRequest { max_speed, aero }, c))?;
    present(&r, out, &dest)
}

pub fn flutter_sweep(args: &CaseArgs, out: &OutArgs, sweeps: &str, with_table2: bool) -> Result<(), CliError> {
    let dest = Destination::new(out.output.as_deref())?;
    let case = case_of(args, None)?;
    if with_table2 {
        let r = controlled(None, |c| ops::table2(&case, &ops::FlutterRequest::default(), c))?;
        return present(&r, out, &dest);
    }
    let request = ops::FlutterSweepRequest {
        sweep_deg: parse_range_step("--sweep-deg", sweeps)?,
        lift_slopes: args.lift_slope.as_deref().map(lift_slope).transpose()?.into_iter().collect(),
        ..Default::default()
    };
    let n = request.sweep_deg.len() * request.lift_slopes.len().max(2);
    let r = controlled(Some((n, "flutter-sweep")), |c| ops::flutter_sweep(&case, &request, c))?;
    present(&r, out, &dest)
}

pub fn flutter_modes(args: &CaseArgs, sweep: &SweepArg, out: &OutArgs, max_modes: u8) -> Result<(), CliError> {
    let dest = Destination::new(out.output.as_deref())?;
    let case = case_of(args, sweep.sweep_deg)?;
    let request = ops::FlutterModesRequest { max_modes, flutter: ops::FlutterRequest::default() };
    let r = controlled(Some((usize::from(max_modes), "flutter-modes")), |c| ops::flutter_modes(&case, &request, c))?;
    present(&r, out, &dest)
}

pub fn vg(args: &CaseArgs, sweep: &SweepArg, out: &OutArgs, speeds: &str) -> Result<(), CliError> {
    let dest = Destination::new(out.output.as_deref())?;
    let case = case_of(args, sweep.sweep_deg)?;
    let request = ops::VgRequest { speeds: parse_linspace("--speeds", speeds)? };
    let r = controlled(None, |c| ops::vg(&case, &request, c))?;
    present(&r, out, &dest)
}

/// Run settings of `simulate`.
pub struct SimulateArgs {
    pub dt: f64,
    pub tau_end: f64,
    pub every: u64,
    pub decay_stop: bool,
    pub max_rows: u64,
    pub max_steps: u64,
}

/// Writes each state as it comes: CSV and table rows go straight to the (buffered) writer,
/// whole; JSON rows are kept (at most `max_rows`) and written whole at the end.
struct StateWriter<'a> {
    dest: &'a Destination,
    format: Format,
    out: Option<Box<dyn Write>>,
    json: Vec<[f64; 11]>,
    error: Option<CliError>,
    /// Whether the operation got as far as running (its input was valid).
    ran: bool,
}

impl StateWriter<'_> {
    fn line(&mut self, text: &str) -> ControlFlow<()> {
        if self.out.is_none() {
            match self.dest.open() {
                Ok(w) => self.out = Some(w),
                Err(e) => {
                    self.error = Some(e);
                    return ControlFlow::Break(());
                }
            }
        }
        let w = self.out.as_mut().expect("opened above");
        if let Err(e) = w.write_all(text.as_bytes()) {
            self.error = self.dest.failed(e).err();
            return ControlFlow::Break(());
        }
        ControlFlow::Continue(())
    }

    fn header(&mut self) -> ControlFlow<()> {
        let names: Vec<&str> = STATE_COLUMNS.iter().map(|c| c.name).collect();
        match self.format {
            Format::Csv => self.line(&csv_lines([names])),
            Format::Table => {
                let head: String = names.iter().map(|c| format!("{c:>14}")).collect();
                self.line(&format!("{head}\n"))
            }
            Format::Json => ControlFlow::Continue(()),
        }
    }

    fn finish(mut self) -> Result<(), CliError> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        if self.format == Format::Json {
            if self.json.is_empty() && !self.ran {
                // The run never started (bad input): nothing is written, no file is touched.
                return Ok(());
            }
            let rows = std::mem::take(&mut self.json);
            let t = ops::Table {
                columns: STATE_COLUMNS,
                single: false,
                rows: rows.iter().map(|r| r.iter().map(|&x| ops::Value::float(x)).collect()).collect(),
                notes: Vec::new(),
                warnings: Vec::new(),
            };
            return self.dest.write(&render(&t, Format::Json));
        }
        if let Some(mut w) = self.out.take() {
            w.flush().or_else(|e| self.dest.failed(e))?;
        }
        Ok(())
    }
}

impl RowSink for StateWriter<'_> {
    fn row(&mut self, tau: f64, x: &State, tip: [f64; 2]) -> ControlFlow<()> {
        let first = self.out.is_none() && self.json.is_empty();
        if first && self.header().is_break() {
            return ControlFlow::Break(());
        }
        match self.format {
            Format::Json => {
                let mut r = [0.0; 11];
                r[0] = tau;
                r[1..9].copy_from_slice(x);
                r[9..].copy_from_slice(&tip);
                self.json.push(r);
                ControlFlow::Continue(())
            }
            Format::Csv => {
                let cells: Vec<String> =
                    std::iter::once(tau).chain(x.iter().copied()).chain(tip).map(row_number).collect();
                self.line(&csv_lines([cells]))
            }
            Format::Table => {
                let cells: String =
                    std::iter::once(tau).chain(x.iter().copied()).chain(tip).map(|v| format!("{v:>14.6e}")).collect();
                self.line(&format!("{cells}\n"))
            }
        }
    }
}

pub fn simulate(
    args: &CaseArgs,
    sweep: &SweepArg,
    speed: &SpeedArgs,
    run: &SimulateArgs,
    format: Option<Format>,
    output: Option<&str>,
) -> Result<(), CliError> {
    let dest = Destination::new(output)?;
    let format = format.or(Format::of_path(dest.path())).unwrap_or(Format::Csv);
    let case = case_of(args, sweep.sweep_deg)?;
    let request = ops::SimulateRequest {
        speed: speed_of(speed),
        dt: run.dt,
        tau_end: run.tau_end,
        every: run.every,
        decay_stop: run.decay_stop,
        max_rows: run.max_rows,
        max_steps: run.max_steps,
        start: None,
    };
    let mut w = StateWriter { dest: &dest, format, out: None, json: Vec::new(), error: None, ran: false };
    let result = controlled(None, |c| ops::simulate(&case, &request, c, &mut w));
    w.ran = result.is_ok();
    // Whatever happened, the rows done are written out whole.
    let written = w.finish();
    let r = result?;
    written?;
    if r.stop == SimulateStop::Stopped {
        // The reader went away (a closed pipe): nothing more to say.
        return Ok(());
    }
    for n in r.notes() {
        eprintln!("{n}");
    }
    match r.stop {
        SimulateStop::Diverged => Err(CliError::compute(format!(
            "the response diverged at tau = {} (|theta| beyond 2 pi or a non-finite state)",
            number(r.tau_end)
        ))),
        SimulateStop::Interrupted => Err(CliError::interrupted(format!("interrupted: wrote the {} rows done", r.rows))),
        _ => Ok(()),
    }
}

/// Settings of `lco`, as typed.
pub struct LcoArgs {
    pub dt: f64,
    pub tau_end: f64,
    pub max_steps: u64,
    pub lyapunov: bool,
}

pub fn lco(args: &CaseArgs, sweep: &SweepArg, speed: &SpeedArgs, out: &OutArgs, a: LcoArgs) -> Result<(), CliError> {
    let dest = Destination::new(out.output.as_deref())?;
    let case = case_of(args, sweep.sweep_deg)?;
    let LcoArgs { dt, tau_end, max_steps, lyapunov } = a;
    let request = ops::LcoRequest { speed: speed_of(speed), dt, tau_end, max_steps, lyapunov };
    let r = controlled(None, |c| ops::lco(&case, &request, c))?;
    present(&r, out, &dest)
}

pub fn equilibria(args: &CaseArgs, sweep: &SweepArg, speed: &SpeedArgs, out: &OutArgs) -> Result<(), CliError> {
    let dest = Destination::new(out.output.as_deref())?;
    let case = case_of(args, sweep.sweep_deg)?;
    let request = ops::EquilibriaRequest { speed: speed_of(speed) };
    let r = controlled(None, |c| ops::equilibria(&case, &request, c))?;
    present(&r, out, &dest)
}

pub fn hb(
    args: &CaseArgs,
    sweep: &SweepArg,
    speed: &SpeedArgs,
    harmonics: &HarmonicArgs,
    out: &OutArgs,
) -> Result<(), CliError> {
    let dest = Destination::new(out.output.as_deref())?;
    let case = case_of(args, sweep.sweep_deg)?;
    let request =
        ops::HbRequest { speed: speed_of(speed), harmonics: harmonics_of(harmonics), floquet: harmonics.floquet };
    let r = controlled(None, |c| ops::hb(&case, &request, c))?;
    present(&r, out, &dest)
}

pub fn branch(
    args: &CaseArgs,
    sweep: &SweepArg,
    harmonics: &HarmonicArgs,
    out: &OutArgs,
    to: f64,
    from: Option<f64>,
    stability: bool,
) -> Result<(), CliError> {
    let dest = Destination::new(out.output.as_deref())?;
    let case = case_of(args, sweep.sweep_deg)?;
    let request = ops::BranchRequest {
        to,
        from,
        harmonics: harmonics_of(harmonics),
        stability,
        floquet: harmonics.floquet,
        ..ops::BranchRequest::default()
    };
    let r = controlled(None, |c| ops::branch(&case, &request, c))?;
    present(&r, out, &dest)
}

pub fn jumps(
    args: &CaseArgs,
    sweep: &SweepArg,
    harmonics: &HarmonicArgs,
    out: &OutArgs,
    to: f64,
    step: f64,
) -> Result<(), CliError> {
    let dest = Destination::new(out.output.as_deref())?;
    let case = case_of(args, sweep.sweep_deg)?;
    let request = ops::JumpsRequest { to, step, harmonics: harmonics_of(harmonics), floquet: harmonics.floquet };
    let r = controlled(None, |c| ops::jumps(&case, &request, c))?;
    present(&r, out, &dest)
}

/// Settings of `bifurcation`.
pub struct BifurcationArgs {
    pub from: f64,
    pub to: f64,
    pub points: usize,
    pub direction: ops::Direction,
    pub tau_end: f64,
    pub batched: bool,
}

pub fn bifurcation(args: &CaseArgs, sweep: &SweepArg, out: &OutArgs, b: &BifurcationArgs) -> Result<(), CliError> {
    let dest = Destination::new(out.output.as_deref())?;
    let case = case_of(args, sweep.sweep_deg)?;
    if !(b.from.is_finite() && b.to.is_finite() && b.from > 0.0 && b.to > b.from) {
        return Err(CliError::input(format!("--from {} --to {}: need 0 < R0 < R1", number(b.from), number(b.to))));
    }
    if !(2..=MAX_POINTS).contains(&b.points) {
        return Err(CliError::input(format!("--points {}: must be 2..={MAX_POINTS}", b.points)));
    }
    let request = ops::BifurcationRequest {
        speed_ratios: ops::linspace(b.from, b.to, b.points),
        direction: b.direction,
        tau_end: b.tau_end,
        batched: b.batched,
    };
    let total = if b.direction == ops::Direction::Both { 2 * b.points } else { b.points };
    let r = controlled(Some((total, "bifurcation")), |c| ops::bifurcation(&case, &request, c))?;
    present(&r, out, &dest)
}

/// Settings of `atlas`, as typed.
pub struct AtlasArgs {
    pub param: String,
    pub speed_ratio: Option<String>,
    pub speed: Option<String>,
    pub dt: f64,
    pub tau_end: f64,
    pub stability: bool,
    pub plot: Option<std::path::PathBuf>,
    pub curves: Option<std::path::PathBuf>,
}

/// The numeric case field `name` of the `--param` value `s`.
fn numeric_field(s: &str, name: &str) -> Result<&'static sweptwing_core::fields::Field, CliError> {
    sweptwing_core::fields::field(name).filter(|f| f.is_number()).ok_or_else(|| {
        CliError::input(format!(
            "--param {}: '{}' is not a numeric case field (give a TOML key or keyword such as sweep_deg or section.mu)",
            shorten(s),
            shorten(name)
        ))
    })
}

/// `FIELD=A:B:STEP` (or `FIELD=A,B,C`, `FIELD=A`): a numeric case field, its TOML key and its
/// values.
fn parse_param(s: &str) -> Result<(String, &'static str, Vec<f64>), CliError> {
    let Some((name, values)) = s.split_once('=') else {
        return Err(CliError::input(format!("--param {}: expected FIELD=A:B:STEP", shorten(s))));
    };
    let name = name.trim();
    let field = numeric_field(s, name)?;
    Ok((name.to_string(), field.key, parse_range_step("--param", values)?))
}

pub fn atlas(args: &CaseArgs, out: &OutArgs, a: &AtlasArgs) -> Result<(), CliError> {
    let dest = Destination::new(out.output.as_deref())?;
    let case = case_of(args, None)?;
    let (name, key, values) = parse_param(&a.param)?;
    let speeds = match (&a.speed_ratio, &a.speed) {
        (_, Some(u)) => ops::AtlasSpeeds::Free(parse_range_step("--speed", u)?),
        (r, None) => ops::AtlasSpeeds::Ratios(parse_range_step("--speed-ratio", r.as_deref().unwrap_or("1:3:0.02"))?),
    };
    // The curves to draw are read before anything runs: a bad file is bad input.
    let curves = match &a.curves {
        Some(path) => Some(crate::atlas_plot::read_curves(path)?),
        None => None,
    };
    if let Some(dir) = &a.plot {
        plot_dir(dir)?;
    }
    let request = ops::AtlasRequest {
        stability: a.stability,
        dt: a.dt,
        tau_end: a.tau_end,
        ..ops::AtlasRequest::at((name, values), speeds)
    };
    let n = request.param.1.len().saturating_mul(request.speeds.values().len());
    // With stability every point ticks twice: once settled, once balanced.
    let ticks = if a.stability { n.saturating_mul(2) } else { n };
    let r = controlled(Some((ticks, "atlas")), |c| ops::atlas(&case, &request, c)).map_err(|e| match e.code {
        // A param value outside the field's range (the message starts with its key): say
        // which option gave it.
        2 if e.message.starts_with(key) => e.context("--param"),
        _ => e,
    })?;
    let t = r.table();
    for w in &t.warnings {
        eprintln!("warning: {w}");
    }
    dest.write(&render(&t, out.format()))?;
    if let Some(dir) = &a.plot {
        let speed_axis = match request.speeds {
            ops::AtlasSpeeds::Ratios(_) => crate::atlas_plot::SpeedAxis::Ratio,
            ops::AtlasSpeeds::Free(_) => crate::atlas_plot::SpeedAxis::Free,
        };
        let written = crate::atlas_plot::write(&t, key, speed_axis, request.speeds.values(), curves.as_deref(), dir)?;
        for path in written {
            eprintln!("wrote {}", path.display());
        }
    }
    if interrupted() {
        return Err(CliError::interrupted(format!("interrupted: wrote the {} rows done", t.rows.len())));
    }
    Ok(())
}

/// The folder of `--plot`, created if missing; an error (bad input) when it cannot be.
fn plot_dir(dir: &std::path::Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|e| {
        CliError::input(format!("--plot {}: cannot create the folder: {e}", shorten(&dir.display().to_string())))
    })
}

/// `FIELD=LO:HI`: a numeric case field, its TOML key and its range.
fn parse_param_range(s: &str) -> Result<(String, &'static str, f64, f64), CliError> {
    let Some((name, range)) = s.split_once('=') else {
        return Err(CliError::input(format!("--param {}: expected FIELD=LO:HI", shorten(s))));
    };
    let name = name.trim();
    let field = numeric_field(s, name)?;
    let Some((lo, hi)) = range.split_once(':') else {
        return Err(CliError::input(format!("--param {}: expected FIELD=LO:HI", shorten(s))));
    };
    let (lo, hi) = (parse_number("--param", s, lo)?, parse_number("--param", s, hi)?);
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(CliError::input(format!("--param {}: needs finite LO < HI", shorten(s))));
    }
    Ok((name.to_string(), field.key, lo, hi))
}

pub fn curves(
    args: &CaseArgs,
    out: &OutArgs,
    param: &str,
    options: sweptwing_core::curves::CurveOptions,
) -> Result<(), CliError> {
    let dest = Destination::new(out.output.as_deref())?;
    let case = case_of(args, None)?;
    let (name, key, lo, hi) = parse_param_range(param)?;
    let request = ops::CurvesRequest { param: (name, lo, hi), options };
    let r =
        controlled(Some((options.seeds, "curves")), |c| ops::curves(&case, &request, c)).map_err(|e| match e.code {
            2 if e.message.starts_with(key) => e.context("--param"),
            _ => e,
        })?;
    present(&r, out, &dest)
}

/// `sweptwing completions SHELL`: the completion script of `command` on stdout (a closed pipe is
/// quiet, as for every other output).
pub fn completions(shell: clap_complete::Shell, command: &mut clap::Command) -> Result<(), CliError> {
    let mut script = Vec::new();
    clap_complete::generate(shell, command, "sweptwing", &mut script);
    Destination::new(None)?.write(&String::from_utf8_lossy(&script))
}
