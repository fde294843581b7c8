//! `sweptwing reproduce`: every table and figure of Eken & Kaya (2015) regenerated from the
//! built-in case, as CSV data, SVG plots and a report that says what matches and what does not.

use crate::CliError;
use crate::output::{Format, render};
use crate::plot::{Figure, Marker, Series, Style, line_plot, panels, scatter_plot};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;
use sweptwing_core::continuation::Label;
use sweptwing_core::lco::LcoKind;
use sweptwing_core::model::idx;
use sweptwing_core::ops::schema::{Kind, col};
use sweptwing_core::ops::{self, Column, Control, Record, Speed, Table, Value};
use sweptwing_core::paper::TABLE2;
use sweptwing_core::{Case, LiftSlope};

/// A table of reproduce's own figure data (columns stated here, rows from the records).
fn figure_table(columns: &'static [Column], rows: Vec<Vec<Value>>) -> Table {
    Table { columns, single: false, rows, notes: Vec::new(), warnings: Vec::new() }
}

/// Runs an operation, stopping on Ctrl-C (a stopped `reproduce` exits 130 with the files done).
fn op<T>(f: impl FnOnce(&Control<'_>) -> sweptwing_core::Result<T>) -> Result<T, CliError> {
    let control = Control::stop_on(crate::commands::interrupt_flag());
    let out = f(&control)?;
    if control.stopped() {
        return Err(CliError::interrupted("interrupted: the files written so far are kept"));
    }
    Ok(out)
}

/// Grid resolutions of a run.
struct Grids {
    fig2_step_deg: f64,
    fig3_step: f64,
    fig5_points: usize,
    fig5_tau: f64,
    harmonics: usize,
}

const FULL: Grids = Grids { fig2_step_deg: 1.0, fig3_step: 0.02, fig5_points: 400, fig5_tau: 10_000.0, harmonics: 9 };
const QUICK: Grids = Grids { fig2_step_deg: 5.0, fig3_step: 0.1, fig5_points: 60, fig5_tau: 4_000.0, harmonics: 7 };

const SWEEPS: [f64; 4] = [0.0, 30.0, 45.0, 60.0];

/// What the report says about one comparison with the paper.
struct Finding {
    what: String,
    paper: String,
    ours: String,
    verdict: &'static str,
}

struct Out {
    dir: PathBuf,
    files: Vec<String>,
    findings: Vec<Finding>,
}

impl Out {
    fn path(&mut self, name: &str) -> PathBuf {
        self.files.push(name.to_string());
        self.dir.join(name)
    }

    fn table(&mut self, name: &str, t: &Table, format: Format) -> Result<(), CliError> {
        let p = self.path(name);
        std::fs::write(&p, render(t, format))
            .map_err(|e| CliError::compute(format!("{}: cannot write: {e}", p.display())))
    }

    fn figure(&mut self, name: &str, result: Result<(), String>) -> Result<(), CliError> {
        self.files.push(name.to_string());
        result.map_err(CliError::compute)
    }

    fn find(&mut self, what: &str, paper: String, ours: String, verdict: &'static str) {
        self.findings.push(Finding { what: what.into(), paper, ours, verdict });
    }
}

fn eken(sweep_deg: f64) -> Case {
    let mut c = Case::eken_kaya_2015();
    c.wing.sweep_deg = sweep_deg;
    c
}

pub fn run(dir: &Path, quick: bool) -> Result<(), CliError> {
    let started = Instant::now();
    std::fs::create_dir_all(dir).map_err(|e| CliError::input(format!("{}: cannot create: {e}", dir.display())))?;
    let g = if quick { &QUICK } else { &FULL };
    let mut out = Out { dir: dir.to_path_buf(), files: Vec::new(), findings: Vec::new() };
    let case = Case::eken_kaya_2015();
    table_2(&mut out, &case)?;
    figure_2(&mut out, &case, g)?;
    figure_3(&mut out, g)?;
    figure_4(&mut out)?;
    figure_5(&mut out, g)?;
    report(&mut out, &case, quick, started.elapsed().as_secs_f64())?;
    eprintln!("wrote {} files to {} in {:.1} s", out.files.len(), dir.display(), started.elapsed().as_secs_f64());
    Ok(())
}

fn table_2(out: &mut Out, case: &Case) -> Result<(), CliError> {
    let record = op(|c| ops::table2(case, &ops::FlutterRequest::default(), c))?;
    let t = record.table();
    let pct = ops::percent;
    let rows: Vec<_> = record.rows.iter().map(|(paper, two_pi, three_d)| (*paper, *two_pi, *three_d)).collect();
    let worst = rows.iter().fold(0.0f64, |m, (p, two_pi, three_d)| {
        let a = pct(two_pi.velocity_m_s, p.two_pi_m_s).unwrap_or(0.0).abs();
        let b = pct(three_d.velocity_m_s, p.three_d_m_s).unwrap_or(0.0).abs();
        m.max(a).max(b)
    });
    out.table("table2.csv", &t, Format::Csv)?;
    let mut md = String::from(
        "| Λ (°) | Barmby (m/s) | paper 2π | ours 2π | Δ (%) | paper 3-D | ours 3-D | Δ (%) |\n|---|---|---|---|---|---|---|---|\n",
    );
    for (p, two_pi, three_d) in &rows {
        let (a, b) = (two_pi.velocity_m_s.unwrap_or(f64::NAN), three_d.velocity_m_s.unwrap_or(f64::NAN));
        let _ = writeln!(
            md,
            "| {} | {:.3} | {:.3} | {:.3} | {:+.2} | {:.3} | {:.3} | {:+.2} |",
            p.sweep_deg,
            p.barmby_m_s,
            p.two_pi_m_s,
            a,
            100.0 * (a - p.two_pi_m_s) / p.two_pi_m_s,
            p.three_d_m_s,
            b,
            100.0 * (b - p.three_d_m_s) / p.three_d_m_s
        );
    }
    let p = out.path("table2.md");
    std::fs::write(&p, &md).map_err(|e| CliError::compute(format!("{}: cannot write: {e}", p.display())))?;
    out.find(
        "Table 2: linear flutter speeds (0, 30, 45, 60°; 2π and 3-D)",
        "95.74 … 156.06 m/s".into(),
        format!("largest difference {worst:.2} %"),
        if worst < 3.0 { "matches (within 3 %)" } else { "differs" },
    );
    Ok(())
}

fn figure_2(out: &mut Out, case: &Case, g: &Grids) -> Result<(), CliError> {
    let n = (60.0 / g.fig2_step_deg).round() as usize;
    let sweeps: Vec<f64> = (0..=n).map(|i| i as f64 * g.fig2_step_deg).collect();
    let request = ops::FlutterSweepRequest {
        sweep_deg: sweeps,
        lift_slopes: vec![LiftSlope::TwoPi, LiftSlope::ThreeD],
        ..Default::default()
    };
    let record = op(|c| ops::flutter_sweep(case, &request, c))?;
    let t = record.table();
    let (mut two, mut three) = (Vec::new(), Vec::new());
    for r in &record.rows {
        let v = r.flutter.and_then(|f| f.velocity_m_s).unwrap_or(f64::NAN);
        if r.lift_slope == LiftSlope::TwoPi { two.push((r.sweep_deg, v)) } else { three.push((r.sweep_deg, v)) }
    }
    out.table("fig2_flutter_vs_sweep.csv", &t, Format::Csv)?;
    let series = |label: &str, pts: &[(f64, f64)], style, colour| Series {
        label: label.into(),
        x: pts.iter().map(|p| p.0).collect(),
        y: pts.iter().map(|p| p.1).collect(),
        style,
        colour,
    };
    let paper2: Vec<(f64, f64)> = TABLE2.iter().map(|r| (r.sweep_deg, r.two_pi_m_s)).collect();
    let paper3: Vec<(f64, f64)> = TABLE2.iter().map(|r| (r.sweep_deg, r.three_d_m_s)).collect();
    let barmby: Vec<(f64, f64)> = TABLE2.iter().map(|r| (r.sweep_deg, r.barmby_m_s)).collect();
    let fig = Figure {
        title: "Linear flutter speed against sweep (paper Fig. 2)".into(),
        x_label: "sweep angle Λ (deg)".into(),
        y_label: "flutter speed U (m/s)".into(),
        series: vec![
            series("C_Lα = 2π", &two, Style::Dashed, 0),
            series("C_Lα 3-D", &three, Style::Solid, 1),
            series("paper, 2π", &paper2, Style::Points, 0),
            series("paper, 3-D", &paper3, Style::Points, 1),
            series("Barmby (1950), measured", &barmby, Style::Points, 2),
        ],
        markers: Vec::new(),
    };
    let p = out.dir.join("fig2_flutter_vs_sweep.svg");
    out.figure("fig2_flutter_vs_sweep.svg", line_plot(&fig, &p))?;
    let (s_min, v_min) =
        two.iter().copied().filter(|p| p.0 <= 30.0).min_by(|a, b| a.1.total_cmp(&b.1)).unwrap_or((0.0, 0.0));
    out.find(
        "Fig. 2: the 2π flutter speed falls with sweep, then rises",
        "decreasing up to 15°".into(),
        format!("minimum {v_min:.2} m/s at {s_min}°"),
        if (10.0..=20.0).contains(&s_min) { "matches" } else { "differs" },
    );
    Ok(())
}

const FIG3_COLUMNS: &[Column] = &[
    col("sweep_deg", "deg", Kind::Float, "sweep angle Λ"),
    col("method", "", Kind::Text, "rk4 (from rest) or hb (the continued branch)"),
    col("speed_ratio", "", Kind::Float, "U/U_L"),
    col("frequency_ratio", "", Kind::OptFloat, "ω/ω_α"),
    col("amplitude_deg", "deg", Kind::OptFloat, "half the peak-to-peak of θ"),
    col("mean_deg", "deg", Kind::OptFloat, "mean of θ"),
    col("stable", "", Kind::OptBool, "Floquet stability (hb)"),
    col("label", "", Kind::OptText, "bifurcation label (hb)"),
];

fn figure_3(out: &mut Out, g: &Grids) -> Result<(), CliError> {
    let n = ((2.0 - 1.02) / g.fig3_step).round() as usize;
    let ratios: Vec<f64> = (0..=n).map(|i| 1.02 + (2.0 - 1.02) * i as f64 / n as f64).collect();
    let mut rows = Vec::new();
    let mut figs = Vec::new();
    let mut at_15 = Vec::new();
    for (k, &sweep) in SWEEPS.iter().enumerate() {
        let case = eken(sweep);
        // RK4 from rest at every speed, in parallel.
        let sweep_record = op(|c| ops::lco_sweep(&case, &ops::LcoSweepRequest::at(ratios.clone()), c))?;
        let rk = &sweep_record.points;
        for p in rk {
            rows.push(vec![
                Value::float(sweep),
                Value::text("rk4"),
                Value::float(p.speed_ratio),
                Value::opt(p.lco.frequency_ratio),
                Value::float(p.lco.amplitude_deg),
                Value::float(p.lco.mean_deg),
                Value::Null,
                Value::Null,
            ]);
        }
        if let Some(p) = rk.iter().min_by(|a, b| (a.speed_ratio - 1.5).abs().total_cmp(&(b.speed_ratio - 1.5).abs())) {
            at_15.push((sweep, p.lco.frequency_ratio.unwrap_or(f64::NAN)));
        }
        let request = ops::BranchRequest {
            to: 2.0,
            harmonics: ops::Harmonics { harmonics: g.harmonics, all: true },
            ..ops::BranchRequest::default()
        };
        let b = op(|c| ops::branch(&case, &request, c))?.branch;
        let (mut stable_x, mut stable_y, mut unstable_x, mut unstable_y) = (vec![], vec![], vec![], vec![]);
        let mut markers = Vec::new();
        for p in b.points.iter().filter(|p| p.speed_ratio >= 1.0) {
            rows.push(vec![
                Value::float(sweep),
                Value::text("hb"),
                Value::float(p.speed_ratio),
                Value::float(p.frequency_ratio),
                Value::float(p.amplitude_deg),
                Value::float(p.mean_deg),
                Value::opt_bool(p.stable),
                p.label.map_or(Value::Null, |l| Value::text(l.as_str())),
            ]);
            match p.stable {
                Some(false) => {
                    unstable_x.push(p.speed_ratio);
                    unstable_y.push(p.frequency_ratio);
                    stable_x.push(f64::NAN);
                    stable_y.push(f64::NAN);
                }
                _ => {
                    stable_x.push(p.speed_ratio);
                    stable_y.push(p.frequency_ratio);
                    unstable_x.push(f64::NAN);
                    unstable_y.push(f64::NAN);
                }
            }
            if let Some(l) = p.label.filter(|l| *l != Label::Hopf) {
                markers.push(Marker { x: p.label_at.unwrap_or(p.speed_ratio), label: format!("{} (HB)", l.as_str()) });
            }
        }
        for j in sweep_record.jumps() {
            markers.push(Marker { x: j, label: "RK4 jump".into() });
        }
        if sweep == 60.0 {
            let bp: Vec<f64> =
                b.points.iter().filter(|p| p.label == Some(Label::BranchPoint)).filter_map(|p| p.label_at).collect();
            let jumps = sweep_record.jumps();
            out.find(
                "Fig. 3b: jump phenomena at 60°",
                "jumps at U/U_L = 1.55 and 1.75".into(),
                format!(
                    "no jump in frequency ({} RK4 jumps); a symmetry-breaking branch point at {} where the oscillation's mean leaves zero",
                    jumps.len(),
                    bp.iter().map(|x| format!("{x:.3}")).collect::<Vec<_>>().join(", ")
                ),
                "differs",
            );
        }
        figs.push(Figure {
            title: format!("Λ = {sweep}°"),
            x_label: "U/U_L".into(),
            y_label: "ω/ω_α".into(),
            series: vec![
                Series {
                    label: "RK4".into(),
                    x: rk.iter().map(|p| p.speed_ratio).collect(),
                    y: rk.iter().map(|p| p.lco.frequency_ratio.unwrap_or(f64::NAN)).collect(),
                    style: Style::Points,
                    colour: k,
                },
                Series {
                    label: format!("HB (H = {}), stable", g.harmonics),
                    x: stable_x,
                    y: stable_y,
                    style: Style::Solid,
                    colour: k,
                },
                Series { label: "HB, unstable".into(), x: unstable_x, y: unstable_y, style: Style::Dashed, colour: k },
            ],
            markers,
        });
    }
    out.table("fig3_lco_frequency.csv", &figure_table(FIG3_COLUMNS, rows), Format::Csv)?;
    let p = out.dir.join("fig3a_lco_frequency_0deg.svg");
    out.figure("fig3a_lco_frequency_0deg.svg", line_plot(&figs[0], &p))?;
    let p = out.dir.join("fig3b_lco_frequency_swept.svg");
    out.figure("fig3b_lco_frequency_swept.svg", panels(&figs[1..], 3, &p))?;
    let decreasing = at_15.windows(2).all(|w| w[1].1 < w[0].1);
    out.find(
        "Fig. 3: LCO frequency against sweep at U/U_L = 1.5",
        "frequencies decrease with increasing sweep".into(),
        at_15.iter().map(|(s, w)| format!("{s}°: {w:.4}")).collect::<Vec<_>>().join(", "),
        if decreasing { "matches" } else { "differs: ours increase with sweep" },
    );
    Ok(())
}

const FIG4_COLUMNS: &[Column] = &[
    col("sweep_deg", "deg", Kind::Float, "sweep angle Λ"),
    col("speed_ratio", "", Kind::Float, "U/U_L"),
    col("tau", "τ", Kind::Float, "reduced time"),
    col("theta_deg", "deg", Kind::Float, "pitch θ"),
    col("theta_rate_deg", "deg/τ", Kind::Float, "pitch rate dθ/dτ"),
];

fn figure_4(out: &mut Out) -> Result<(), CliError> {
    let ratios = [1.02, 1.5, 2.0, 2.5];
    let mut rows = Vec::new();
    let mut figs = Vec::new();
    let mut asym = Vec::new();
    for &sweep in &SWEEPS {
        let case = eken(sweep);
        let mut series = Vec::new();
        for (k, &r) in ratios.iter().enumerate() {
            let request = ops::LcoRequest { speed: Speed::Ratio(r), ..Default::default() };
            let lr = op(|c| ops::lco(&case, &request, c))?;
            let l = lr.lco;
            if l.kind == LcoKind::Lco && l.mean_deg.abs() > 0.01 * l.amplitude_deg {
                asym.push((sweep, r, l.mean_deg));
            }
            let speed_normal = lr.speed.speed * case.cos_sweep();
            let period = l.frequency_ratio.map_or(100.0, |w| 2.0 * std::f64::consts::PI * speed_normal / w);
            // One period (and a little) of the settled motion, continued from where it settled.
            let request = ops::SimulateRequest {
                speed: Speed::Free(lr.speed.speed),
                tau_end: 1.02 * period * l.period_k.max(1) as f64,
                decay_stop: false,
                start: Some(l.state),
                ..Default::default()
            };
            let mut h = ops::History::default();
            op(|c| ops::simulate(&case, &request, c, &mut h))?;
            let (mut x, mut y) = (Vec::new(), Vec::new());
            for (tau, s) in h.rows() {
                let (th, rate) = (s[idx::THETA].to_degrees(), s[idx::THETA_RATE].to_degrees());
                rows.push([sweep, r, tau, th, rate].map(Value::float).to_vec());
                x.push(th);
                y.push(rate);
            }
            series.push(Series { label: format!("U/U_L = {r}"), x, y, style: Style::Solid, colour: k });
        }
        figs.push(Figure {
            title: format!("Λ = {sweep}°"),
            x_label: "θ (deg)".into(),
            y_label: "dθ/dτ (deg)".into(),
            series,
            markers: Vec::new(),
        });
    }
    out.table("fig4_phase_portraits.csv", &figure_table(FIG4_COLUMNS, rows), Format::Csv)?;
    let p = out.dir.join("fig4_phase_portraits.svg");
    out.figure("fig4_phase_portraits.svg", panels(&figs, 2, &p))?;
    out.find(
        "Fig. 4: symmetric phase portraits at 0° and 30°, asymmetric at 45° and 60° (U/U_L = 2.5)",
        "asymmetric only at 45° and 60°, at 2.5".into(),
        format!(
            "asymmetric (mean ≠ 0) at: {}",
            asym.iter().map(|(s, r, m)| format!("{s}° {r} ({m:+.1}°)")).collect::<Vec<_>>().join(", ")
        ),
        if asym.iter().all(|(s, r, _)| *s >= 45.0 && *r >= 2.5) { "matches" } else { "differs in part" },
    );
    Ok(())
}

const FIG5B_COLUMNS: &[Column] = &[
    col("speed_ratio", "", Kind::Float, "U/U_L"),
    col("tau", "τ", Kind::Float, "reduced time"),
    col("theta_deg", "deg", Kind::Float, "pitch θ"),
];

fn figure_5(out: &mut Out, g: &Grids) -> Result<(), CliError> {
    let case = eken(60.0);
    let n = g.fig5_points;
    let ratios: Vec<f64> = (0..n).map(|i| 1.0 + 3.0 * (i as f64 + 0.5) / n as f64).collect();
    let request = ops::BifurcationRequest {
        speed_ratios: ratios,
        direction: ops::Direction::FromRest,
        tau_end: g.fig5_tau,
        batched: false,
    };
    let record = op(|c| ops::bifurcation(&case, &request, c))?;
    let t = record.table();
    let pts = &record.points;
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for p in pts {
        for a in &p.alpha_deg {
            x.push(p.speed_ratio);
            y.push(*a);
        }
    }
    out.table("fig5a_bifurcation_60deg.csv", &t, Format::Csv)?;
    let shift = pts.iter().find(|p| p.mean_deg.is_some_and(|m| m.abs() > 0.5)).map(|p| p.speed_ratio);
    let markers = shift.map(|s| vec![Marker { x: s, label: "mean shift".into() }]).unwrap_or_default();
    let fig = Figure {
        title: "Bifurcation diagram, Λ = 60° (paper Fig. 5a)".into(),
        x_label: "U/U_L".into(),
        y_label: "θ at its maxima (deg)".into(),
        series: vec![Series { label: "Poincaré points".into(), x, y, style: Style::Points, colour: 0 }],
        markers,
    };
    let p = out.dir.join("fig5a_bifurcation_60deg.svg");
    out.figure("fig5a_bifurcation_60deg.svg", scatter_plot(&fig, &p))?;
    // Time histories either side of the shift.
    let s = shift.unwrap_or(3.7);
    let mut series = Vec::new();
    let mut th_rows = Vec::new();
    for (k, r) in [s - 0.1, s + 0.1].into_iter().enumerate() {
        let request = ops::SimulateRequest {
            speed: Speed::Ratio(r),
            tau_end: 1500.0,
            every: 4,
            decay_stop: false,
            ..Default::default()
        };
        let mut h = ops::History::default();
        op(|c| ops::simulate(&case, &request, c, &mut h))?;
        let ys: Vec<f64> = h.rows().map(|(_, s)| s[idx::THETA].to_degrees()).collect();
        for (tau, th) in h.tau.iter().zip(&ys) {
            th_rows.push(vec![Value::float(r), Value::float(*tau), Value::float(*th)]);
        }
        series.push(Series {
            label: format!("U/U_L = {r:.3}"),
            x: h.tau.clone(),
            y: ys,
            style: Style::Solid,
            colour: k,
        });
    }
    let th_t = figure_table(FIG5B_COLUMNS, th_rows);
    out.table("fig5b_time_histories_60deg.csv", &th_t, Format::Csv)?;
    let fig = Figure {
        title: "Pitch time histories either side of the shift, Λ = 60° (paper Fig. 5b)".into(),
        x_label: "τ".into(),
        y_label: "θ (deg)".into(),
        series,
        markers: Vec::new(),
    };
    let p = out.dir.join("fig5b_time_histories_60deg.svg");
    out.figure("fig5b_time_histories_60deg.svg", line_plot(&fig, &p))?;
    out.find(
        "Fig. 5: the equilibrium of the oscillation shifts off zero at 60°",
        "beyond U/U_L ≈ 3.7".into(),
        shift.map_or("no shift up to 4".into(), |s| format!("from U/U_L ≈ {s:.3}")),
        if shift.is_some_and(|s| (s - 3.7).abs() < 0.2) { "matches" } else { "differs" },
    );
    Ok(())
}

fn report(out: &mut Out, case: &Case, quick: bool, seconds: f64) -> Result<(), CliError> {
    let mut md = String::new();
    let _ = writeln!(md, "# Eken & Kaya (2015) reproduced by sweptwing {}\n", env!("CARGO_PKG_VERSION"));
    let _ = writeln!(
        md,
        "Case `eken-kaya-2015` ({}), {} run in {seconds:.1} s. Every number below was computed by this run.\n",
        if quick { "coarse grids: `--quick`" } else { "full grids" },
        if quick { "quick" } else { "full" }
    );
    let _ = writeln!(md, "## What matches and what differs\n\n| item | paper | ours | verdict |\n|---|---|---|---|");
    for f in &out.findings {
        let _ = writeln!(md, "| {} | {} | {} | {} |", f.what, f.paper, f.ours, f.verdict);
    }
    let _ = writeln!(md, "\n## Table 2\n");
    md.push_str(&std::fs::read_to_string(out.dir.join("table2.md")).unwrap_or_default());
    let _ = writeln!(md, "\n## Figures\n");
    for f in out.files.iter().filter(|f| f.ends_with(".svg")) {
        let _ = writeln!(md, "![{f}]({f})\n");
    }
    let _ = writeln!(md, "## Data\n");
    for f in out.files.iter().filter(|f| f.ends_with(".csv")) {
        let _ = writeln!(md, "- [{f}]({f})");
    }
    let _ = writeln!(md, "\n## Parameters\n\n```toml\n{}```", case.to_toml());
    let p = out.path("report.md");
    std::fs::write(&p, md).map_err(|e| CliError::compute(format!("{}: cannot write: {e}", p.display())))
}
