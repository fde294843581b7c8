//! One function per command: load the case, compute with the core, hand a table to `output`.

use crate::output::{Table, emit, num, opt, text};
use crate::{CaseArgs, CliError, OutArgs, SweepArg};
use sweptwing_core::case::PRESETS;
use sweptwing_core::flutter::{FlutterOptions, vg as vg_data};
use sweptwing_core::io::load_case;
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
    emit(out.output.as_deref(), &t.render(out.format))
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
    emit(out.output.as_deref(), &t.render(out.format))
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
    emit(out.output.as_deref(), &t.render(out.format))
}

fn print_table2(rows: &[Table2Comparison], out: &OutArgs) -> Result<(), CliError> {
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
    emit(out.output.as_deref(), &t.render(out.format))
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
    emit(out.output.as_deref(), &t.render(out.format))
}
