//! `sweptwing reproduce`: every table and figure of Eken & Kaya (2015) regenerated from the
//! built-in case, as CSV data, SVG plots and a report that says what matches and what does not;
//! and a section beyond the paper: the atlas of the settled motion over sweep × U/U_L for both
//! lift slopes with the Hopf and symmetry-breaking curves over its heat maps, and the verdicts
//! on the paper's statements those numbers decide.

use crate::CliError;
use crate::atlas_plot::{self, SpeedAxis};
use crate::output::{Format, render};
use crate::plot::{Figure, Marker, Series, Style, line_plot, panels, scatter_plot};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;
use sweptwing_core::continuation::{Branch, BranchPoint, Label};
use sweptwing_core::curves::{CurveKind, CurveOptions};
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
    /// Speeds of the freeplay bifurcation diagram over 0.2..1 U_L, and its τ per speed.
    freeplay_points: usize,
    freeplay_tau: f64,
    harmonics: usize,
    /// The atlas's sweep step (deg) over 0..60 and U/U_L step over 1..3.
    atlas_sweep_step: f64,
    atlas_ratio_step: f64,
}

const FULL: Grids = Grids {
    fig2_step_deg: 1.0,
    fig3_step: 0.02,
    fig5_points: 400,
    fig5_tau: 10_000.0,
    freeplay_points: 321,
    freeplay_tau: 12_000.0,
    harmonics: 9,
    atlas_sweep_step: 1.0,
    atlas_ratio_step: 0.02,
};
const QUICK: Grids = Grids {
    fig2_step_deg: 5.0,
    fig3_step: 0.1,
    fig5_points: 60,
    fig5_tau: 4_000.0,
    freeplay_points: 41,
    freeplay_tau: 5_000.0,
    harmonics: 7,
    atlas_sweep_step: 5.0,
    atlas_ratio_step: 0.1,
};

const SWEEPS: [f64; 4] = [0.0, 30.0, 45.0, 60.0];

/// What the report says about one comparison with the paper.
struct Finding {
    /// The report's section it belongs to.
    section: Section,
    what: String,
    paper: String,
    ours: String,
    verdict: String,
}

/// The report's sections with findings.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Section {
    /// The paper's tables and figures.
    Paper,
    /// The sweep × speed atlas and the bifurcation curves.
    Atlas,
    /// Pitch freeplay on the `lee-1997` section.
    Freeplay,
    /// Several bending and torsion modes: the paper's single mode quantified, real wings.
    Modes,
}

struct Out {
    dir: PathBuf,
    files: Vec<String>,
    findings: Vec<Finding>,
    /// The section new findings go to.
    section: Section,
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

    fn find(&mut self, what: &str, paper: String, ours: String, verdict: impl Into<String>) {
        self.findings.push(Finding { section: self.section, what: what.into(), paper, ours, verdict: verdict.into() });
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
    let mut out = Out { dir: dir.to_path_buf(), files: Vec::new(), findings: Vec::new(), section: Section::Paper };
    let case = Case::eken_kaya_2015();
    table_2(&mut out, &case)?;
    figure_2(&mut out, &case, g)?;
    let at60 = figure_3(&mut out, g)?;
    figure_4(&mut out)?;
    figure_5(&mut out, g)?;
    out.section = Section::Atlas;
    atlas_section(&mut out, g, &at60)?;
    out.section = Section::Freeplay;
    freeplay_section(&mut out, g)?;
    out.section = Section::Modes;
    modes_section(&mut out, &case, g)?;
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
    col(
        "method",
        "",
        Kind::Text,
        "rk4 (from rest), hb-odd / hb-all (the branch continued from the flutter point with odd or all harmonics), \
         hb-all-rk4 (all harmonics balanced from the motion rk4 settled into)",
    ),
    col("speed_ratio", "", Kind::Float, "U/U_L"),
    col("frequency_ratio", "", Kind::OptFloat, "ω/ω_α"),
    col("reduced_frequency", "", Kind::OptFloat, "ω b/U∞ = (ω/ω_α)/U*: per unit free-stream reduced time U∞ t/b"),
    col("amplitude_deg", "deg", Kind::OptFloat, "half the peak-to-peak of θ"),
    col("mean_deg", "deg", Kind::OptFloat, "mean of θ"),
    col("stable", "", Kind::OptBool, "Floquet stability (hb)"),
    col("label", "", Kind::OptText, "bifurcation label (hb-odd, hb-all)"),
];

/// What Fig. 3's runs at 60° say about the symmetry breaking there.
#[derive(Default)]
struct SymmetryAt60 {
    /// The symmetry-breaking points the all-harmonic branch labels (U/U_L).
    branch_points: Vec<f64>,
    /// The largest |mean| of θ on the odd-harmonic branch, degrees.
    odd_mean: f64,
    /// RK4 from rest: (U/U_L, mean of θ in degrees).
    rk4: Vec<(f64, f64)>,
    /// All harmonics balanced from the settled RK4 motion: (U/U_L, mean of θ in degrees).
    settled: Vec<(f64, f64)>,
    /// Jumps between neighbouring RK4 speeds.
    jumps: usize,
}

/// A continued branch's points as the stable and unstable pieces of a line: (x, y) each, NaN
/// where the other piece is drawn.
type Pieces = ([Vec<f64>; 2], [Vec<f64>; 2]);

fn stability_pieces(points: &[&BranchPoint], y: impl Fn(&BranchPoint) -> f64) -> Pieces {
    let (mut stable, mut unstable) = ([vec![], vec![]], [vec![], vec![]]);
    for p in points {
        let (on, off) =
            if p.stable == Some(false) { (&mut unstable, &mut stable) } else { (&mut stable, &mut unstable) };
        on[0].push(p.speed_ratio);
        on[1].push(y(p));
        off[0].push(f64::NAN);
        off[1].push(f64::NAN);
    }
    (stable, unstable)
}

/// The lines of one Fig. 3 panel, (x, y) each: RK4 from rest, the all-harmonic branch in its
/// stable and unstable pieces, the odd-harmonic branch, and all harmonics balanced from RK4's
/// settled motion.
struct Fig3Lines {
    rk: (Vec<f64>, Vec<f64>),
    all: Pieces,
    odd: (Vec<f64>, Vec<f64>),
    settled: (Vec<f64>, Vec<f64>),
}

/// One Fig. 3 panel: under everything the balance from the settled motion (orange: it follows
/// RK4 onto the asymmetric LCO past a branch point), the all-harmonic branch (solid where
/// stable, dashed where not), the odd-harmonic branch over it (black dashes: symmetric orbits by
/// construction), and the RK4 points on top.
fn fig3_panel(
    title: String,
    y_label: &str,
    colour: usize,
    harmonics: usize,
    l: Fig3Lines,
    markers: Vec<Marker>,
) -> Figure {
    let ([sx, sy], [ux, uy]) = l.all;
    Figure {
        title,
        x_label: "U/U_L".into(),
        y_label: y_label.into(),
        series: vec![
            Series {
                label: "HB all, from RK4's orbit".into(),
                x: l.settled.0,
                y: l.settled.1,
                style: Style::Solid,
                colour: 4,
            },
            Series { label: format!("HB all harmonics (H = {harmonics})"), x: sx, y: sy, style: Style::Solid, colour },
            Series { label: "HB all, unstable".into(), x: ux, y: uy, style: Style::Dashed, colour },
            Series { label: "HB odd harmonics".into(), x: l.odd.0, y: l.odd.1, style: Style::Dashed, colour: 6 },
            Series { label: "RK4".into(), x: l.rk.0, y: l.rk.1, style: Style::Points, colour },
        ],
        markers,
    }
}

fn hb_row(sweep: f64, method: &'static str, p: &BranchPoint) -> Vec<Value> {
    vec![
        Value::float(sweep),
        Value::text(method),
        Value::float(p.speed_ratio),
        Value::float(p.frequency_ratio),
        Value::float(ops::reduced_frequency(p.frequency_ratio, p.speed)),
        Value::float(p.amplitude_deg),
        Value::float(p.mean_deg),
        Value::opt_bool(p.stable),
        p.label.map_or(Value::Null, |l| Value::text(l.as_str())),
    ]
}

fn figure_3(out: &mut Out, g: &Grids) -> Result<SymmetryAt60, CliError> {
    let n = ((2.0 - 1.02) / g.fig3_step).round() as usize;
    let ratios: Vec<f64> = (0..=n).map(|i| 1.02 + (2.0 - 1.02) * i as f64 / n as f64).collect();
    let mut rows = Vec::new();
    let (mut figs, mut reduced) = (Vec::new(), Vec::new());
    let mut at_15 = Vec::new();
    let mut at60 = SymmetryAt60::default();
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
                Value::opt(sweep_record.reduced_frequency(p)),
                Value::float(p.lco.amplitude_deg),
                Value::float(p.lco.mean_deg),
                Value::Null,
                Value::Null,
            ]);
        }
        if let Some(p) = rk.iter().min_by(|a, b| (a.speed_ratio - 1.5).abs().total_cmp(&(b.speed_ratio - 1.5).abs())) {
            let nan = f64::NAN;
            at_15.push((
                sweep,
                p.speed_ratio,
                p.lco.frequency_ratio.unwrap_or(nan),
                sweep_record.reduced_frequency(p).unwrap_or(nan),
            ));
        }
        // The branch from the flutter point with all harmonics and with the odd ones only.
        let branch_of = |all: bool| {
            let request = ops::BranchRequest {
                to: 2.0,
                harmonics: ops::Harmonics { harmonics: g.harmonics, all },
                ..ops::BranchRequest::default()
            };
            op(|c| ops::branch(&case, &request, c)).map(|r| r.branch)
        };
        let (b, odd) = (branch_of(true)?, branch_of(false)?);
        let shown =
            |b: &'_ Branch| -> Vec<BranchPoint> { b.points.iter().filter(|p| p.speed_ratio >= 1.0).cloned().collect() };
        let (all_pts, odd_pts) = (shown(&b), shown(&odd));
        rows.extend(odd_pts.iter().map(|p| hb_row(sweep, "hb-odd", p)));
        rows.extend(all_pts.iter().map(|p| hb_row(sweep, "hb-all", p)));
        // All harmonics balanced from the motion each RK4 run settled into: the asymmetric
        // orbit where RK4 found one.
        let mut settled = Vec::new();
        let (mut settled_x, mut settled_w, mut settled_k) = (vec![], vec![], vec![]);
        for p in rk.iter().filter(|p| p.lco.kind == LcoKind::Lco) {
            let request = ops::HbRequest {
                speed: Speed::Ratio(p.speed_ratio),
                harmonics: ops::Harmonics { harmonics: g.harmonics, all: true },
                ..Default::default()
            };
            let r = match op(|c| ops::hb(&case, &request, c)) {
                Ok(r) => r,
                Err(e) if e.code == 130 => return Err(e),
                // No balance from this start: no row.
                Err(_) => continue,
            };
            let (e, w) = (r.solution.extent(), r.solution.frequency_ratio());
            settled.push((p.speed_ratio, e.mean.to_degrees()));
            settled_x.push(p.speed_ratio);
            settled_w.push(w);
            settled_k.push(ops::reduced_frequency(w, r.speed.speed));
            rows.push(vec![
                Value::float(sweep),
                Value::text("hb-all-rk4"),
                Value::float(p.speed_ratio),
                Value::float(w),
                Value::float(ops::reduced_frequency(w, r.speed.speed)),
                Value::float(e.amplitude.to_degrees()),
                Value::float(e.mean.to_degrees()),
                Value::Bool(r.stable),
                Value::Null,
            ]);
        }
        let mut markers = Vec::new();
        for p in all_pts.iter() {
            if let Some(l) = p.label.filter(|l| *l != Label::Hopf) {
                markers.push(Marker { x: p.label_at.unwrap_or(p.speed_ratio), label: format!("{} (HB)", l.as_str()) });
            }
        }
        for j in sweep_record.jumps() {
            markers.push(Marker { x: j, label: "RK4 jump".into() });
        }
        if sweep == 60.0 {
            at60 = SymmetryAt60 {
                branch_points: all_pts
                    .iter()
                    .filter(|p| p.label == Some(Label::BranchPoint))
                    .filter_map(|p| p.label_at)
                    .collect(),
                odd_mean: odd_pts.iter().fold(0.0, |m, p| m.max(p.mean_deg.abs())),
                rk4: rk.iter().map(|p| (p.speed_ratio, p.lco.mean_deg)).collect(),
                settled,
                jumps: sweep_record.jumps().len(),
            };
        }
        let all_ref: Vec<&BranchPoint> = all_pts.iter().collect();
        let rk_x: Vec<f64> = rk.iter().map(|p| p.speed_ratio).collect();
        let odd_x: Vec<f64> = odd_pts.iter().map(|p| p.speed_ratio).collect();
        figs.push(fig3_panel(
            format!("Λ = {sweep}°"),
            "ω/ω_α",
            k,
            g.harmonics,
            Fig3Lines {
                rk: (rk_x.clone(), rk.iter().map(|p| p.lco.frequency_ratio.unwrap_or(f64::NAN)).collect()),
                all: stability_pieces(&all_ref, |p| p.frequency_ratio),
                odd: (odd_x.clone(), odd_pts.iter().map(|p| p.frequency_ratio).collect()),
                settled: (settled_x.clone(), settled_w),
            },
            markers.clone(),
        ));
        let k_of = |p: &BranchPoint| ops::reduced_frequency(p.frequency_ratio, p.speed);
        reduced.push(fig3_panel(
            format!("Λ = {sweep}°"),
            "reduced frequency ω b/U∞",
            k,
            g.harmonics,
            Fig3Lines {
                rk: (rk_x, rk.iter().map(|p| sweep_record.reduced_frequency(p).unwrap_or(f64::NAN)).collect()),
                all: stability_pieces(&all_ref, k_of),
                odd: (odd_x, odd_pts.iter().map(k_of).collect()),
                settled: (settled_x, settled_k),
            },
            markers,
        ));
    }
    out.table("fig3_lco_frequency.csv", &figure_table(FIG3_COLUMNS, rows), Format::Csv)?;
    let p = out.dir.join("fig3a_lco_frequency_0deg.svg");
    out.figure("fig3a_lco_frequency_0deg.svg", line_plot(&figs[0], &p))?;
    let p = out.dir.join("fig3b_lco_frequency_swept.svg");
    out.figure("fig3b_lco_frequency_swept.svg", panels(&figs[1..], 3, &p))?;
    let p = out.dir.join("fig3c_reduced_frequency.svg");
    out.figure("fig3c_reduced_frequency.svg", panels(&reduced, 2, &p))?;
    // The paper's "frequencies decrease with sweep", in both measures: ω/ω_α at every sweep, and
    // ω b/U∞ from 30° on.
    let falls = |v: &[f64]| v.windows(2).all(|w| w[1] < w[0]);
    let rises = |v: &[f64]| v.windows(2).all(|w| w[1] > w[0]);
    let w: Vec<f64> = at_15.iter().map(|a| a.2).collect();
    let kf: Vec<f64> = at_15.iter().filter(|a| a.0 >= 30.0).map(|a| a.3).collect();
    let list = |v: &[f64]| at_15.iter().zip(v).map(|(a, x)| format!("{}°: {x:.4}", a.0)).collect::<Vec<_>>().join(", ");
    let kall: Vec<f64> = at_15.iter().map(|a| a.3).collect();
    out.find(
        "Fig. 3: LCO frequency against sweep at U/U_L = 1.5, as ω/ω_α and as ω b/U∞",
        "frequencies decrease with increasing sweep".into(),
        format!(
            "at U/U_L = {:.3}: ω/ω_α {}; ω b/U∞ {}",
            at_15.first().map_or(f64::NAN, |a| a.1),
            list(&w),
            list(&kall)
        ),
        match (falls(&w), falls(&kf), rises(&w)) {
            (true, _, _) => "matches: ω/ω_α decreases with sweep",
            (false, true, true) => "matches for ω b/U∞ (decreasing from 30° on); ω/ω_α rises with sweep",
            (false, true, false) => "matches for ω b/U∞ (decreasing from 30° on), not for ω/ω_α",
            (false, false, true) => "differs: ω/ω_α rises with sweep and ω b/U∞ does not fall from 30° on",
            (false, false, false) => "differs: neither measure falls with sweep",
        },
    );
    out.find(
        "Fig. 3b: jump phenomena at 60°",
        "jumps at U/U_L = 1.55 and 1.75".into(),
        format!("{} jumps between neighbouring RK4 speeds (see the atlas section: the branch point)", at60.jumps),
        if at60.jumps > 0 { "matches: RK4 jumps" } else { "differs: no jump in RK4 frequency or amplitude" },
    );
    Ok(at60)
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

/// The atlas of one lift slope over the grid, and its curves over sweep.
struct AtlasRun {
    record: ops::AtlasRecord,
    curves: ops::CurvesRecord,
}

impl AtlasRun {
    /// The grid point nearest (sweep, U/U_L).
    fn at(&self, sweep: f64, ratio: f64) -> Option<&ops::AtlasPoint> {
        let d = |p: &ops::AtlasPoint| (p.value - sweep).abs() + (p.speed_ratio.unwrap_or(f64::INFINITY) - ratio).abs();
        self.record.points.iter().min_by(|a, b| d(a).total_cmp(&d(b)))
    }

    /// The settled motion's mean of θ at the grid point nearest (sweep, U/U_L), degrees (NaN
    /// without a settled motion: not run, or divergent).
    fn mean(&self, sweep: f64, ratio: f64) -> f64 {
        self.at(sweep, ratio)
            .and_then(|p| p.lco)
            .filter(|l| l.kind != LcoKind::Divergent)
            .map_or(f64::NAN, |l| l.mean_deg)
    }

    /// The largest |mean| of θ at `sweep`'s grid points up to U/U_L = `to`, degrees.
    fn largest_mean(&self, sweep: f64, to: f64) -> f64 {
        let nearest = self.at(sweep, to).map_or(sweep, |p| p.value);
        self.record
            .points
            .iter()
            .filter(|p| p.value == nearest && p.speed_ratio.is_some_and(|r| r <= to + 1e-9))
            .filter_map(|p| p.lco.filter(|l| l.kind != LcoKind::Divergent))
            .fold(0.0, |m, l| m.max(l.mean_deg.abs()))
    }

    /// The symmetry-breaking branch point's U/U_L at `sweep` from the curve (the lowest, if the
    /// curve crosses more than once).
    fn branch_point(&self, sweep: f64) -> Option<f64> {
        self.curves.speed_ratios_at(CurveKind::BranchPoint, sweep).into_iter().min_by(f64::total_cmp)
    }
}

/// The mean θ̄ bounded by a magnitude that is zero or nearly: `θ̄ = 0°` or `θ̄ within ±1.2e-7°`
/// (no `|` in the report's table cells).
fn within(x: f64) -> String {
    if x == 0.0 { "θ̄ = 0°".into() } else { format!("θ̄ within ±{x:.1e}°") }
}

/// `a` to `b` by `step`, both ends included.
fn grid(a: f64, b: f64, step: f64) -> Vec<f64> {
    ops::linspace(a, b, ((b - a) / step).round() as usize + 1)
}

fn atlas_section(out: &mut Out, g: &Grids, at60: &SymmetryAt60) -> Result<(), CliError> {
    let sweeps = grid(0.0, 60.0, g.atlas_sweep_step);
    let ratios = grid(1.0, 3.0, g.atlas_ratio_step);
    let mut runs = Vec::new();
    for (name, slope, note) in [("3d", LiftSlope::ThreeD, "3-D lift slope"), ("2pi", LiftSlope::TwoPi, "C_Lα = 2π")] {
        let mut case = Case::eken_kaya_2015();
        case.aero.lift_slope = slope;
        let request =
            ops::AtlasRequest::at(("sweep_deg".into(), sweeps.clone()), ops::AtlasSpeeds::Ratios(ratios.clone()));
        let record = op(|c| ops::atlas(&case, &request, c))?;
        let table = record.table();
        out.table(&format!("atlas_{name}.csv"), &table, Format::Csv)?;
        let request = ops::CurvesRequest { param: ("sweep_deg".into(), 0.0, 60.0), options: CurveOptions::default() };
        let curves = op(|c| ops::curves(&case, &request, c))?;
        out.table(&format!("curves_{name}.csv"), &curves.table(), Format::Csv)?;
        let lines = atlas_plot::curve_lines(&curves);
        let prefix = format!("atlas_{name}");
        let target = atlas_plot::Target { dir: &out.dir, prefix: &prefix, title_note: note };
        let written = atlas_plot::write_to(&table, record.param, SpeedAxis::Ratio, &ratios, Some(&lines), &target)?;
        for p in written {
            out.files.push(p.file_name().map_or(String::new(), |f| f.to_string_lossy().into_owned()));
        }
        runs.push(AtlasRun { record, curves });
    }
    let (three, two) = (&runs[0], &runs[1]);
    let fmt = |x: Option<f64>| x.map_or("none".to_string(), |x| format!("{x:.4}"));

    // The jumps at 60° and the branch point.
    let bp = three.branch_point(60.0);
    let past = |v: &[(f64, f64)]| -> Vec<(f64, f64)> { v.iter().copied().filter(|p| p.0 >= 1.75).collect() };
    let (rk_past, hb_past) = (past(&at60.rk4), past(&at60.settled));
    let before = bp.map_or(0.0, |bp| {
        at60.rk4.iter().filter(|p| p.0 < bp + SYMMETRY_PROBES[0]).fold(0.0, |m: f64, p| m.max(p.1.abs()))
    });
    let off = |v: &[(f64, f64)]| !v.is_empty() && v.iter().all(|p| p.1.abs() > ASYMMETRIC_MEAN_DEG);
    let show = |v: &[(f64, f64)]| {
        let last = v.len().saturating_sub(1);
        [v.first(), v.get(last)]
            .iter()
            .flatten()
            .map(|p| format!("θ̄ = {:+.2}° at {:.2}", p.1, p.0))
            .collect::<Vec<_>>()
            .join(" … ")
    };
    let bracketed = bp.is_some_and(|b| 1.55 < b && b < 1.75);
    out.find(
        "Fig. 3b at 60°: the jumps at 1.55 and 1.75 and the symmetry-breaking branch point",
        "jumps at U/U_L = 1.55 and 1.75 that harmonic balance fails to capture".into(),
        format!(
            "branch point at U/U_L = {} (curve; the all-harmonic branch labels {}); odd-harmonic HB: {} \
             on its whole branch; RK4: {} below the branch point, from 1.75 on {}; all harmonics balanced \
             from RK4's settled motion, from 1.75 on: {}",
            fmt(bp),
            at60.branch_points.iter().map(|x| format!("{x:.4}")).collect::<Vec<_>>().join(", "),
            within(at60.odd_mean),
            within(before),
            show(&rk_past),
            show(&hb_past)
        ),
        if bracketed && at60.odd_mean < 1e-6 && before < SYMMETRIC_MEAN_DEG && off(&rk_past) && off(&hb_past) {
            "explained: 1.55 < U_BP/U_L < 1.75; odd-harmonic balance, symmetric by construction, cannot follow \
             the asymmetric LCO past it, RK4 and all-harmonic balance do"
        } else if bracketed {
            "in part: 1.55 < U_BP/U_L < 1.75, but the means do not show the symmetry breaking as stated"
        } else {
            "differs: the branch point lies outside 1.55–1.75"
        },
    );

    // Fig. 4's pattern with 2π in the nonlinear runs.
    let sym: Vec<(f64, f64)> = [0.0, 30.0].iter().map(|&s| (s, two.largest_mean(s, 2.5))).collect();
    let asym: Vec<(f64, f64, f64)> = [45.0, 60.0].iter().map(|&s| (s, two.mean(s, 2.0), two.mean(s, 2.5))).collect();
    let three_at_2: Vec<(f64, f64)> = [45.0, 60.0].iter().map(|&s| (s, three.mean(s, 2.0))).collect();
    let bps: Vec<(f64, Option<f64>)> = SWEEPS.iter().map(|&s| (s, two.branch_point(s))).collect();
    let pattern = sym.iter().all(|p| p.1 < 0.01) && asym.iter().all(|p| p.1.abs() < 0.01 && p.2.abs() > 0.5);
    let curve_agrees = bps
        .iter()
        .all(|(s, b)| if *s >= 45.0 { b.is_some_and(|b| 2.0 < b && b < 2.5) } else { b.is_none_or(|b| b > 2.5) });
    out.find(
        "Fig. 4 with C_Lα = 2π in the nonlinear runs: symmetric at 0° and 30°, asymmetric at 45° and 60° at 2.5",
        "symmetric at 0° and 30°; asymmetric at 45° and 60° at U/U_L = 2.5 (not at 2.0)".into(),
        format!(
            "2π atlas up to 2.5: {}; θ̄ at 2.0 and 2.5: {}; 2π branch point: {}; 3-D atlas, θ̄ at 2.0: {}",
            sym.iter().map(|(s, m)| format!("{s}° {}", within(*m))).collect::<Vec<_>>().join(", "),
            asym.iter().map(|(s, a, b)| format!("{s}° {a:+.3}°, {b:+.2}°")).collect::<Vec<_>>().join("; "),
            bps.iter().map(|(s, b)| format!("{s}° {}", fmt(*b))).collect::<Vec<_>>().join(", "),
            three_at_2.iter().map(|(s, m)| format!("{s}° {m:+.2}°")).collect::<Vec<_>>().join(", ")
        ),
        format!(
            "{}{}",
            match (pattern, curve_agrees) {
                (true, true) => "matches with 2π, on the atlas and the branch-point curve",
                (true, false) => "matches on the 2π atlas; the branch-point curve differs",
                (false, true) => "the 2π curve matches, the atlas grid points do not",
                (false, false) => "differs with 2π too",
            },
            if three_at_2.iter().all(|p| p.1.abs() > ASYMMETRIC_MEAN_DEG) {
                "; the 3-D slope breaks the symmetry at 45° and 60° already at 2.0"
            } else {
                ""
            }
        ),
    );

    // The paper's three onsets of asymmetry at 60°.
    let bp2 = two.branch_point(60.0);
    let in_jumps = |b: Option<f64>| b.is_some_and(|b| 1.55 < b && b < 1.75);
    let in_fig4 = |b: Option<f64>| b.is_some_and(|b| 2.0 < b && b < 2.5);
    let near_37 = |b: Option<f64>| b.is_some_and(|b| (b - 3.7).abs() < 0.2);
    let mut supported = Vec::new();
    for (what, test) in [
        ("1.55–1.75 (Fig. 3b)", &in_jumps as &dyn Fn(Option<f64>) -> bool),
        ("2.0–2.5 (Fig. 4)", &in_fig4),
        ("≈ 3.7 (Fig. 5)", &near_37),
    ] {
        let by: Vec<&str> = [("3-D", bp), ("2π", bp2)].iter().filter(|(_, b)| test(*b)).map(|(n, _)| *n).collect();
        supported.push(if by.is_empty() {
            format!("{what}: neither slope")
        } else {
            format!("{what}: the {} slope", by.join(" and "))
        });
    }
    out.find(
        "The onset of asymmetry at 60°: the paper's three statements",
        "1.55–1.75 (Fig. 3b jumps), between 2.0 and 2.5 (Fig. 4), about 3.7 (Fig. 5)".into(),
        format!("branch point at 60°: {} with the 3-D slope, {} with 2π", fmt(bp), fmt(bp2)),
        format!("one onset cannot be all three; supported: {}", supported.join("; ")),
    );

    // Where the motion from rest is asymmetric below the branch-point curve (no curve at a sweep:
    // the branch point lies above U/U_L = 3 there).
    for (run, name) in [(three, "3-D"), (two, "2π")] {
        let below: Vec<(f64, f64)> = run
            .record
            .points
            .iter()
            .filter_map(|p| {
                let (r, l) = (p.speed_ratio?, p.lco?);
                let bp = run.branch_point(p.value).unwrap_or(f64::INFINITY);
                (l.kind != LcoKind::Divergent && l.mean_deg.abs() > 0.5 && r < bp - 1e-9).then_some((p.value, r))
            })
            .collect();
        let asymmetric = run
            .record
            .points
            .iter()
            .filter(|p| p.lco.is_some_and(|l| l.kind != LcoKind::Divergent && l.mean_deg.abs() > 0.5))
            .count();
        let span = |f: fn(f64, f64) -> f64| below.iter().map(|p| p.0).fold(below.first().map_or(0.0, |p| p.0), f);
        let lowest = below.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1));
        // In the bistable band: at or above (within a grid cell) a fold curve of the asymmetric
        // LCOs at that sweep, below the branch point.
        let in_band = below
            .iter()
            .filter(|&&(sweep, r)| {
                run.curves.speed_ratios_at(CurveKind::Fold, sweep).iter().any(|&f| f - g.atlas_ratio_step <= r)
            })
            .count();
        out.find(
            &format!("Beyond the paper ({name} slope): asymmetric motion from rest below the branch-point curve"),
            "—".into(),
            match lowest {
                Some((s, r)) => format!(
                    "{} of {asymmetric} asymmetric grid points (θ̄ beyond ±0.5°) lie below the curve, at sweeps \
                     {}–{}°; the lowest at U/U_L = {r:.2}, {s}°",
                    below.len(),
                    span(f64::min),
                    span(f64::max)
                ),
                None => format!("none of {asymmetric} asymmetric grid points (θ̄ beyond ±0.5°) lies below the curve"),
            },
            if below.is_empty() {
                "the branch point is where the motion from rest turns asymmetric".to_string()
            } else if in_band == below.len() {
                format!(
                    "explained: all {in_band} lie between a fold curve of the asymmetric LCOs and the branch point; the \
                     pitchfork is subcritical there, the asymmetric branch turns back to that fold, and between the two \
                     a stable asymmetric LCO coexists with the stable symmetric one (the run from rest lands on \
                     either, by its basin)"
                )
            } else {
                format!(
                    "{in_band} of them lie between a fold curve of the asymmetric LCOs and the branch point (a \
                     subcritical pitchfork: the two LCOs coexist there); the other {} no computed curve accounts for",
                    below.len() - in_band
                )
            },
        );
    }
    Ok(())
}

/// `lee-1997-freeplay`: its bifurcation diagram from 0.2 to 1 U_L (each speed from α(0) = 1°),
/// with the kinds the motion settles into, and its equilibria below flutter.
fn freeplay_section(out: &mut Out, g: &Grids) -> Result<(), CliError> {
    let case = Case::lee_1997_freeplay();
    let n = g.freeplay_points;
    // Up to 0.99 U_L: at U_L itself the outer linear system is neutral and the amplitude grows
    // without bound.
    let ratios: Vec<f64> = (0..n).map(|i| 0.2 + 0.79 * i as f64 / (n - 1) as f64).collect();
    let request = ops::BifurcationRequest {
        speed_ratios: ratios,
        direction: ops::Direction::FromRest,
        tau_end: g.freeplay_tau,
        batched: false,
    };
    let record = op(|c| ops::bifurcation(&case, &request, c))?;
    let t = record.table();
    out.table("freeplay_bifurcation.csv", &t, Format::Csv)?;
    // One series per kind, so that period-1, period-k, quasi-periodic and chaotic motion and
    // rest read apart; once over the whole range and once below 0.72 U_L, where the orbits with
    // several maxima and the chaos lie within a degree (the amplitude near U_L hides them).
    let series_upto = |top: f64| -> Vec<Series> {
        let mut by_kind: Vec<(&'static str, Vec<f64>, Vec<f64>)> = Vec::new();
        for p in record.points.iter().filter(|p| p.speed_ratio <= top) {
            let kind = p.kind.as_str();
            let k = match by_kind.iter().position(|(name, ..)| *name == kind) {
                Some(k) => k,
                None => {
                    by_kind.push((kind, Vec::new(), Vec::new()));
                    by_kind.len() - 1
                }
            };
            for a in &p.alpha_deg {
                by_kind[k].1.push(p.speed_ratio);
                by_kind[k].2.push(*a);
            }
        }
        by_kind
            .into_iter()
            .enumerate()
            .map(|(i, (kind, x, y))| Series { label: kind.to_string(), x, y, style: Style::Points, colour: i })
            .collect()
    };
    for (name, top, title) in [
        ("freeplay_bifurcation.svg", f64::INFINITY, "Bifurcation diagram, lee-1997 with ±0.25° pitch freeplay"),
        ("freeplay_bifurcation_low.svg", 0.72, "The same below 0.72 U_L: period-k orbits and chaos"),
    ] {
        let fig = Figure {
            title: title.into(),
            x_label: "U/U_L".into(),
            y_label: "θ at its maxima (deg)".into(),
            series: series_upto(top),
            markers: Vec::new(),
        };
        let p = out.dir.join(name);
        out.figure(name, scatter_plot(&fig, &p))?;
    }
    // What the diagram shows, in numbers.
    let lowest = record.points.iter().find(|p| p.kind == LcoKind::Lco).map(|p| p.speed_ratio);
    out.find(
        "freeplay LCOs below the linear flutter speed",
        "exist below U_L (Price, Alighanbari & Lee 1995)".into(),
        lowest.map_or("none found".into(), |r| format!("from U/U_L = {r:.3} up")),
        if lowest.is_some_and(|r| r < 1.0) { "matches" } else { "differs" },
    );
    let multi = record.points.iter().filter(|p| p.alpha_deg.len() > 1).map(|p| p.speed_ratio);
    let (lo, hi) = multi.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| (a.min(r), b.max(r)));
    out.find(
        "orbits with several maxima per period",
        "below about 0.7 U_L".into(),
        if lo.is_finite() { format!("U/U_L {lo:.3} to {hi:.3}") } else { "none".into() },
        if lo.is_finite() && lo < 0.7 { "matches" } else { "differs" },
    );
    let chaotic: Vec<f64> =
        record.points.iter().filter(|p| p.kind == LcoKind::Chaotic).map(|p| p.speed_ratio).collect();
    out.find(
        "chaotic motion (largest Lyapunov exponent > 0)",
        "chaos in parts of the range below flutter (Price, Alighanbari & Lee 1995)".into(),
        match (chaotic.first(), chaotic.last()) {
            (Some(a), Some(b)) => format!("{} speeds between U/U_L {a:.3} and {b:.3}", chaotic.len()),
            _ => "none".into(),
        },
        if chaotic.is_empty() { "differs" } else { "matches" },
    );
    Ok(())
}

/// The mode counts of the several-mode Table 2: N bending and N torsion modes.
const TABLE2_MODES: [u8; 3] = [1, 2, 3];

const TABLE2_MODES_COLUMNS: &[Column] = &[
    col("sweep_deg", "deg", Kind::Float, "sweep angle Λ"),
    col("lift_slope", "", Kind::Text, "lift-slope model"),
    col("paper_m_s", "m/s", Kind::Float, "the paper's flutter speed (single mode)"),
    col("modes_1_1_m_s", "m/s", Kind::OptFloat, "ours with one bending and one torsion mode"),
    col("modes_2_2_m_s", "m/s", Kind::OptFloat, "ours with two of each"),
    col("modes_3_3_m_s", "m/s", Kind::OptFloat, "ours with three of each"),
    col("change_2_2_pct", "%", Kind::OptFloat, "2+2 against 1+1"),
    col("change_3_3_pct", "%", Kind::OptFloat, "3+3 against 1+1"),
];

/// Points of the 60° all-harmonic branches with several modes: enough to pass the first
/// branch point (about 60 points with 2+2 and 3+3). Past it, at 60°, the several-mode branch
/// folds back and forth at pitch amplitudes above 100° with the top harmonic carrying up to a
/// quarter of the motion (unconverged, and where RK4 diverges by 1.3 U_F), which a branch to
/// 2.0 U_F would follow for 2000 points.
const MODES_BRANCH_POINTS: usize = 400;

/// Offsets of the speed ratios (from the branch point) at which RK4 from rest shows the
/// symmetry of the settled motion: below and past it, as far as Fig. 3b's check at 60° looks
/// (near the branch point the asymmetric perturbation decays too slowly to settle).
const SYMMETRY_PROBES: [f64; 2] = [-0.02, 0.02];

/// |mean pitch| (deg) below which a settled motion counts as symmetric, and above which as
/// asymmetric (Fig. 3b's check at 60°).
const SYMMETRIC_MEAN_DEG: f64 = 0.01;
const ASYMMETRIC_MEAN_DEG: f64 = 0.5;

const SYMMETRY_MODES_COLUMNS: &[Column] = &[
    col("modes", "", Kind::Text, "bending + torsion modes"),
    col("flutter_speed", "", Kind::Float, "U_F* of the linear system"),
    col("flutter_m_s", "m/s", Kind::OptFloat, "U_F"),
    col(
        "branch_point_ratio",
        "",
        Kind::OptFloat,
        "first symmetry-breaking branch point of the all-harmonic branch, U/U_F",
    ),
    col("branch_point_m_s", "m/s", Kind::OptFloat, "its speed"),
    col("amplitude_deg", "deg", Kind::OptFloat, "pitch amplitude of the symmetric LCO there"),
    col(
        "rk4_mean_below_deg",
        "deg",
        Kind::OptFloat,
        "mean pitch RK4 from rest settles on at 0.02 U/U_F below the branch point",
    ),
    col("rk4_mean_above_deg", "deg", Kind::OptFloat, "mean pitch RK4 from rest settles on at 0.02 U/U_F past it"),
];

/// The 60° symmetry-breaking point with 1+1, 2+2 and 3+3 modes (`symmetry_breaking_modes.csv`):
/// the first branch point of the all-harmonic branch from the flutter point, and the mean pitch
/// RK4 from rest settles on either side of it.
fn symmetry_breaking_modes(out: &mut Out, case: &Case, g: &Grids) -> Result<(), CliError> {
    let mut rows = Vec::new();
    let mut found: Vec<(u8, Option<f64>, Option<f64>, bool)> = Vec::new();
    for n in TABLE2_MODES {
        let mut c = *case;
        c.wing.sweep_deg = 60.0;
        c.wing.bending_modes = n;
        c.wing.torsion_modes = n;
        let request = ops::BranchRequest {
            to: 2.0,
            harmonics: ops::Harmonics { harmonics: g.harmonics, all: true },
            max_points: MODES_BRANCH_POINTS,
            ..ops::BranchRequest::default()
        };
        let r = op(|ctl| ops::branch(&c, &request, ctl))?;
        let b = &r.branch;
        let first = b.points.iter().find(|p| p.label == Some(Label::BranchPoint));
        let at = first.and_then(|p| p.label_at);
        let per_ratio = c.velocity_m_s(b.flutter.speed);
        let mut means = [None, None];
        if let Some(bp) = at {
            for (slot, dr) in means.iter_mut().zip(SYMMETRY_PROBES) {
                let request = ops::LcoRequest { speed: Speed::Ratio(bp + dr), ..ops::LcoRequest::default() };
                let l = op(|ctl| ops::lco(&c, &request, ctl))?.lco;
                *slot = (l.kind == LcoKind::Lco || l.kind == LcoKind::Aperiodic).then_some(l.mean_deg);
            }
        }
        let confirmed =
            matches!(means, [Some(a), Some(b)] if a.abs() < SYMMETRIC_MEAN_DEG && b.abs() > ASYMMETRIC_MEAN_DEG);
        found.push((n, at, per_ratio.map(|v| at.map_or(f64::NAN, |r| r * v)), confirmed));
        rows.push(vec![
            Value::string(format!("{n}+{n}")),
            Value::float(b.flutter.speed),
            Value::opt(per_ratio),
            Value::opt(at),
            Value::opt(per_ratio.and_then(|v| at.map(|r| r * v))),
            Value::opt(first.map(|p| p.amplitude_deg)),
            Value::opt(means[0]),
            Value::opt(means[1]),
        ]);
    }
    out.table("symmetry_breaking_modes.csv", &figure_table(SYMMETRY_MODES_COLUMNS, rows), Format::Csv)?;
    let show = |(n, at, m_s, _): &(u8, Option<f64>, Option<f64>, bool)| match at {
        Some(r) => format!("{r:.4} U_F ({:.0} m/s) with {n}+{n}", m_s.unwrap_or(f64::NAN)),
        None => format!("none with {n}+{n}"),
    };
    let all_confirmed = found.iter().all(|f| f.3);
    let (one, three) = (found[0].1, found[2].1);
    let shift = match (one, three) {
        (Some(a), Some(b)) => 100.0 * (b - a) / a,
        _ => f64::NAN,
    };
    out.find(
        "The 60° symmetry-breaking point with 1+1, 2+2 and 3+3 modes (`symmetry_breaking_modes.csv`)",
        "one bending and one torsion mode".into(),
        format!(
            "{}; RK4 from rest {} either side of each",
            found.iter().map(show).collect::<Vec<_>>().join(", "),
            if all_confirmed { "settles on a symmetric and an asymmetric motion" } else { "does not confirm it" }
        ),
        if shift.abs() < 2.0 {
            "the single mode is converged to 2 %".to_string()
        } else {
            format!("the single mode is not converged: 3+3 moves the branch point by {shift:+.0} % of U/U_F")
        },
    );
    Ok(())
}

/// Table 2 with 1+1, 2+2 and 3+3 modes (`table2_modes.csv`): how far the paper's single-mode
/// Galerkin is from convergence.
fn modes_section(out: &mut Out, case: &Case, g: &Grids) -> Result<(), CliError> {
    let mut records = Vec::new();
    for n in TABLE2_MODES {
        let mut c = *case;
        c.wing.bending_modes = n;
        c.wing.torsion_modes = n;
        records.push(op(|control| ops::table2(&c, &ops::FlutterRequest::default(), control))?);
    }
    let pct = ops::percent;
    let mut rows = Vec::new();
    let mut worst = (0.0f64, 0.0, "");
    for (i, (paper, ..)) in records[0].rows.iter().enumerate() {
        for (slope, paper_m_s) in [("2pi", paper.two_pi_m_s), ("3d", paper.three_d_m_s)] {
            let v: Vec<Option<f64>> = records
                .iter()
                .map(|r| {
                    let (_, two_pi, three_d) = &r.rows[i];
                    if slope == "2pi" { two_pi.velocity_m_s } else { three_d.velocity_m_s }
                })
                .collect();
            let base = v[0].unwrap_or(f64::NAN);
            let change = |k: usize| pct(v[k], base);
            if let Some(c) = change(2).filter(|c| c.abs() > worst.0.abs()) {
                worst = (c, paper.sweep_deg, slope);
            }
            rows.push(vec![
                Value::float(paper.sweep_deg),
                Value::text(slope),
                Value::float(paper_m_s),
                Value::opt(v[0]),
                Value::opt(v[1]),
                Value::opt(v[2]),
                Value::opt(change(1)),
                Value::opt(change(2)),
            ]);
        }
    }
    // The converged model against the experiment, beside the single mode's agreement.
    let against_barmby = |r: &ops::Table2Record| {
        r.rows.iter().fold(0.0f64, |m, (p, _, three_d)| {
            let d = pct(three_d.velocity_m_s, p.barmby_m_s).unwrap_or(f64::NAN);
            if d.abs() > m.abs() { d } else { m }
        })
    };
    let (single, converged) = (against_barmby(&records[0]), against_barmby(&records[2]));
    out.table("table2_modes.csv", &figure_table(TABLE2_MODES_COLUMNS, rows), Format::Csv)?;
    out.find(
        "Table 2 with 1+1, 2+2 and 3+3 modes (`table2_modes.csv`)",
        "one bending and one torsion mode".into(),
        format!("3+3 moves the flutter speed by up to {:+.1} % ({}°, {})", worst.0, worst.1, worst.2),
        if worst.0.abs() < 1.0 { "the single mode is converged to 1 %" } else { "the single mode is not converged" },
    );
    out.find(
        "3-D slope against the experiment (Barmby et al. 1950), 1+1 and 3+3 modes",
        "close agreement (the paper's single mode)".into(),
        format!("largest difference {single:+.1} % with 1+1, {converged:+.1} % with 3+3"),
        if converged.abs() < 3.0 { "matches (within 3 %)" } else { "the agreement rests on the single mode" },
    );
    symmetry_breaking_modes(out, case, g)?;
    // Real wings against the literature: the flutter point with 1+1 to 4+4 modes.
    for (name, file, source, speed, frequency) in REAL_WINGS {
        let wing = Case::preset(name).ok_or_else(|| CliError::compute(format!("no preset {name}")))?;
        let record = op(|c| ops::flutter_modes(&wing, &ops::FlutterModesRequest::default(), c))?;
        out.table(file, &record.table(), Format::Csv)?;
        let last = record.rows.last().ok_or_else(|| CliError::compute("flutter-modes gave no rows"))?;
        let t = &last.theodorsen;
        let (v, w) = (t.velocity_m_s.unwrap_or(f64::NAN), t.frequency_rad_s.unwrap_or(f64::NAN));
        let (dv, dw) = (100.0 * (v - speed) / speed, 100.0 * (w - frequency) / frequency);
        out.find(
            &format!("{name}: flutter with Theodorsen's function, {0}+{0} modes (`{file}`)", last.modes),
            format!("{speed} m/s, {frequency} rad/s ({source})"),
            format!("{v:.2} m/s ({dv:+.2} %), {w:.2} rad/s ({dw:+.2} %)"),
            if dv.abs() < 1.0 && dw.abs() < 1.5 { "matches (1 % and 1.5 %)" } else { "differs" },
        );
    }
    Ok(())
}

/// The dimensional wings of the literature: preset, data file, source, flutter speed (m/s)
/// and frequency (rad/s).
const REAL_WINGS: [(&str, &str, &str, f64, f64); 2] = [
    ("goland", "goland_modes.csv", "Goland 1945", 137.2, 70.7),
    ("hale-patil-2001", "hale_modes.csv", "Patil, Hodges & Cesnik 2001", 32.21, 22.61),
];

fn report(out: &mut Out, case: &Case, quick: bool, seconds: f64) -> Result<(), CliError> {
    let mut md = String::new();
    let _ = writeln!(md, "# Eken & Kaya (2015) reproduced by sweptwing {}\n", env!("CARGO_PKG_VERSION"));
    let _ = writeln!(
        md,
        "Case `eken-kaya-2015` ({}), {} run in {seconds:.1} s. Every number below was computed by this run.\n",
        if quick { "coarse grids: `--quick`" } else { "full grids" },
        if quick { "quick" } else { "full" }
    );
    let findings = |md: &mut String, section: Section| {
        let _ = writeln!(md, "| item | paper | ours | verdict |\n|---|---|---|---|");
        for f in out.findings.iter().filter(|f| f.section == section) {
            let _ = writeln!(md, "| {} | {} | {} | {} |", f.what, f.paper, f.ours, f.verdict);
        }
    };
    let _ = writeln!(md, "## What matches and what differs\n");
    findings(&mut md, Section::Paper);
    let _ = writeln!(md, "\n## Beyond the paper: the sweep × speed atlas\n");
    let _ = writeln!(
        md,
        "The motion settled from the case's initial condition (RK4) over sweep 0–60° against U/U_L 1–3, once \
         with the 3-D lift slope (the case's) and once with C_Lα = 2π in the nonlinear runs \
         (`atlas_3d.csv`, `atlas_2pi.csv`; maps `atlas_3d_*.svg`, `atlas_2pi_*.svg`), with the bifurcation curves \
         over sweep drawn on the maps (`curves_3d.csv`, `curves_2pi.csv`): the Hopf curve (U/U_L = 1), the \
         symmetry-breaking branch point of the symmetric LCO, past which the settled oscillation's mean leaves \
         zero, and the fold of the asymmetric LCOs born there (where the pitchfork is subcritical, the band \
         between the fold and the branch point holds a stable symmetric and a stable asymmetric LCO). The \
         paper's statements these numbers decide:\n"
    );
    findings(&mut md, Section::Atlas);
    let _ = writeln!(md, "\n## Beyond the paper: pitch freeplay\n");
    let _ = writeln!(
        md,
        "The `lee-1997` section with a linear outer spring and ±0.25° of pitch freeplay (`lee-1997-freeplay`), \
         each speed from α(0) = 1° with the switching points located in every RK4 step \
         (`freeplay_bifurcation.csv`, `freeplay_bifurcation.svg`, `freeplay_bifurcation_low.svg`):\n"
    );
    findings(&mut md, Section::Freeplay);
    let _ = writeln!(md, "\n## Beyond the paper: several bending and torsion modes\n");
    let _ = writeln!(
        md,
        "The same wing with N cantilever bending and N torsion modes (MODEL.md §4b; the higher bending modes \
         with the exact roots, the spring laws on the first of each):\n"
    );
    findings(&mut md, Section::Modes);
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
