//! `sweptwing`: flutter boundaries and limit-cycle oscillations of swept wings.
//!
//! Exit codes: 0 success; 2 bad input (one line on stderr naming the file, key or option);
//! 1 a computation that could not finish, with the reason.

mod atlas_plot;
mod commands;
mod output;
mod plot;
mod reproduce;

use clap::{Args, Parser, Subcommand};
use output::Format;
use std::process::ExitCode;
use sweptwing_core::curves::CurveOptions;

/// The "Examples:" block of each command's `--help`: real command lines, each run by the test
/// `help_examples` (tests/help_examples.rs), so none can go stale.
mod examples {
    pub const CASES: &str = "Examples:\n  sweptwing cases\n  sweptwing cases --format json";
    pub const CASE: &str = "Examples:\n  sweptwing case show eken-kaya-2015\n  sweptwing case show goland --derived";
    pub const FLUTTER: &str = "Examples:\n  sweptwing flutter --sweep-deg 30\n  sweptwing flutter --sweep-deg 45 --lift-slope 2pi --format json\n  sweptwing flutter --case goland --aero theodorsen";
    pub const FLUTTER_SWEEP: &str =
        "Examples:\n  sweptwing flutter-sweep --sweep-deg 0:60:10 -o flutter.csv\n  sweptwing flutter-sweep --table2";
    pub const FLUTTER_MODES: &str = "Examples:\n  sweptwing flutter-modes --sweep-deg 30 --max-modes 2";
    pub const VG: &str = "Examples:\n  sweptwing vg --sweep-deg 30 --speeds 1:6:26 -o vg.csv";
    pub const SIMULATE: &str = "Examples:\n  sweptwing simulate --speed-ratio 1.2 --tau-end 200 --every 10 -o history.csv\n  sweptwing simulate --sweep-deg 60 --speed 5 --tau-end 50 --format json -o history.json";
    pub const LCO: &str = "Examples:\n  sweptwing lco --sweep-deg 30 --speed-ratio 1.2\n  sweptwing lco --speed 4 --lyapunov --format json\n  sweptwing lco --case goland --modes 2+2 --speed-ratio 1.1";
    pub const EQUILIBRIA: &str = "Examples:\n  sweptwing equilibria --speed-ratio 1.5\n  sweptwing equilibria --case lee-1997-freeplay --speed-ratio 0.5";
    pub const HB: &str = "Examples:\n  sweptwing hb --speed-ratio 1.2 --harmonics 5\n  sweptwing hb --sweep-deg 60 --speed-ratio 1.8 --all-harmonics --floquet hill";
    pub const BRANCH: &str = "Examples:\n  sweptwing branch --sweep-deg 30 --to 2 -o branch.csv\n  sweptwing branch --case lee-1997-freeplay --from 0.85 --to 0.3";
    pub const BIFURCATION: &str = "Examples:\n  sweptwing bifurcation --sweep-deg 60 --from 1 --to 2 --points 11 -o fig5a.csv\n  sweptwing bifurcation --sweep-deg 60 --from 1 --to 2 --points 8 --direction from-rest --batched --tau-end 500";
    pub const ATLAS: &str = "Examples:\n  sweptwing atlas --param sweep_deg=0:60:30 --speed-ratio 1.1:1.5:0.2 -o atlas.csv --plot maps\n  sweptwing atlas --param mu=50:150:50 --speed-ratio 1.2 --stability --format json";
    pub const CURVES: &str =
        "Examples:\n  sweptwing curves --param sweep_deg=50:60 --seeds 2 --max-points 20 --harmonics 5 -o curves.csv";
    pub const REPRODUCE: &str = "Examples:\n  sweptwing reproduce --quick --out results";
    pub const JUMPS: &str = "Examples:\n  sweptwing jumps --sweep-deg 60 --to 2 --step 0.05";
    pub const CASE_SHOW: &str =
        "Examples:\n  sweptwing case show lee-1997 -o lee.toml\n  sweptwing case show goland --derived --format json";
    pub const COMPLETIONS: &str = "Examples:\n  sweptwing completions bash > ~/.local/share/bash-completion/completions/sweptwing\n  sweptwing completions zsh > ~/.zfunc/_sweptwing\n  sweptwing completions fish > ~/.config/fish/completions/sweptwing.fish";
}

#[derive(Parser)]
#[command(
    name = "sweptwing",
    version,
    about = "Flutter boundaries and limit-cycle oscillations of swept wings (Eken & Kaya 2015 and beyond)",
    propagate_version = true
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The case and the overrides every computing command takes.
#[derive(Args, Clone)]
pub struct CaseArgs {
    /// Built-in case name (see `sweptwing cases`), a TOML case file, or `-` for TOML on stdin.
    #[arg(long, default_value = "eken-kaya-2015", value_name = "NAME|FILE|-")]
    pub case: String,
    /// Lift slope: `2pi`, `3d` or a number per radian (overrides the case).
    #[arg(long, value_name = "2pi|3d|NUM")]
    pub lift_slope: Option<String>,
    /// Bending and torsion modes N+M, each 1 to 4 (overrides the case's `wing.bending_modes`
    /// and `wing.torsion_modes`; 1+1 is the paper's single mode).
    #[arg(long, value_name = "N+M")]
    pub modes: Option<String>,
}

/// The sweep-angle override of single-sweep commands.
#[derive(Args, Clone)]
pub struct SweepArg {
    /// Sweep angle of the elastic axis in degrees (overrides the case).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub sweep_deg: Option<f64>,
}

/// Where and how results are written.
#[derive(Args, Clone)]
pub struct OutArgs {
    /// Output format [default: table, or csv/json for an --output file named *.csv/*.json].
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// Write to FILE instead of stdout (`-` is stdout).
    #[arg(long, short, value_name = "FILE")]
    pub output: Option<String>,
}

impl OutArgs {
    /// The format asked for, else the one the output file's extension names, else a table.
    pub fn format(&self) -> Format {
        self.format.or(Format::of_path(self.output.as_deref())).unwrap_or(Format::Table)
    }
}

#[derive(Subcommand)]
enum Command {
    /// List the built-in cases.
    #[command(after_help = examples::CASES)]
    Cases(OutArgs),
    /// Work with one case.
    #[command(subcommand)]
    #[command(after_help = examples::CASE)]
    Case(CaseCommand),
    /// Linear flutter (or divergence) speed and frequency.
    #[command(allow_negative_numbers = true)]
    #[command(after_help = examples::FLUTTER)]
    Flutter {
        #[command(flatten)]
        case: CaseArgs,
        #[command(flatten)]
        sweep: SweepArg,
        #[command(flatten)]
        out: OutArgs,
        /// Search limit in free-stream speed U* = U/(b ω_α).
        #[arg(long, default_value_t = 100.0)]
        max_speed: f64,
        /// Unsteady aerodynamics: `jones` (R. T. Jones's approximation of Wagner's function,
        /// the state-space eigenvalues) or `theodorsen` (Theodorsen's exact C(k), solved in the
        /// frequency domain; linear flutter only).
        #[arg(long, value_enum, default_value_t = AeroArg::Jones)]
        aero: AeroArg,
    },
    /// Flutter speed against sweep angle for both lift slopes (paper Fig. 2).
    #[command(allow_negative_numbers = true)]
    #[command(after_help = examples::FLUTTER_SWEEP)]
    FlutterSweep {
        #[command(flatten)]
        case: CaseArgs,
        #[command(flatten)]
        out: OutArgs,
        /// Sweep angles in degrees: A:B:STEP (inclusive), a list A,B,C, or one value.
        #[arg(long, default_value = "0:60:1", value_name = "A:B:STEP", allow_hyphen_values = true)]
        sweep_deg: String,
        /// Print the paper's Table 2 beside ours, with the differences in percent.
        #[arg(long)]
        table2: bool,
    },
    /// Flutter with 1+1, 2+2, ... modes: the convergence of the boundary in the number of
    /// bending and torsion modes, with R. T. Jones's lags and with Theodorsen's function.
    #[command(allow_negative_numbers = true)]
    #[command(after_help = examples::FLUTTER_MODES)]
    FlutterModes {
        #[command(flatten)]
        case: CaseArgs,
        #[command(flatten)]
        sweep: SweepArg,
        #[command(flatten)]
        out: OutArgs,
        /// The most modes of each family, 1 to 4: rows 1+1 up to N+N.
        #[arg(long, default_value_t = 4, value_name = "N")]
        max_modes: u8,
    },
    /// Damping and frequency of every root against speed (V-g / V-f data).
    #[command(allow_negative_numbers = true)]
    #[command(after_help = examples::VG)]
    Vg {
        #[command(flatten)]
        case: CaseArgs,
        #[command(flatten)]
        sweep: SweepArg,
        #[command(flatten)]
        out: OutArgs,
        /// Free-stream speeds U* as A:B:N (N points from A to B).
        #[arg(long, default_value = "0.5:8:76", value_name = "A:B:N")]
        speeds: String,
    },
    /// Time history by RK4: τ and the eight states (paper Figs. 4 and 5b).
    #[command(allow_negative_numbers = true)]
    #[command(after_help = examples::SIMULATE)]
    Simulate {
        #[command(flatten)]
        case: CaseArgs,
        #[command(flatten)]
        sweep: SweepArg,
        #[command(flatten)]
        speed: SpeedArgs,
        /// RK4 step in τ.
        #[arg(long, default_value_t = sweptwing_core::integrate::DEFAULT_DT)]
        dt: f64,
        /// End time τ.
        #[arg(long, default_value_t = 1000.0)]
        tau_end: f64,
        /// Write every K-th step.
        #[arg(long, default_value_t = 1, value_name = "K")]
        every: u64,
        /// Keep going after the motion has decayed to rest (by default the run stops there).
        #[arg(long)]
        no_decay_stop: bool,
        /// Output format [default: csv, or json for an --output file named *.json].
        #[arg(long, value_enum)]
        format: Option<Format>,
        /// Write to FILE instead of stdout (`-` is stdout).
        #[arg(long, short, value_name = "FILE")]
        output: Option<String>,
        /// Most rows written (a cap on disk and memory; raise it for longer histories).
        #[arg(long, default_value_t = sweptwing_core::ops::limits::MAX_ROWS, value_name = "N")]
        max_rows: u64,
        /// Most RK4 steps.
        #[arg(long, default_value_t = sweptwing_core::ops::limits::MAX_STEPS, value_name = "N")]
        max_steps: u64,
    },
    /// Measure the limit cycle (or rest, or divergence) a run settles into.
    #[command(allow_negative_numbers = true)]
    #[command(after_help = examples::LCO)]
    Lco {
        #[command(flatten)]
        case: CaseArgs,
        #[command(flatten)]
        sweep: SweepArg,
        #[command(flatten)]
        speed: SpeedArgs,
        #[command(flatten)]
        out: OutArgs,
        /// RK4 step in τ.
        #[arg(long, default_value_t = sweptwing_core::integrate::DEFAULT_DT)]
        dt: f64,
        /// Longest run in τ (the measurement stops earlier once the transient has settled).
        #[arg(long, default_value_t = 10_000.0)]
        tau_end: f64,
        /// Most RK4 steps.
        #[arg(long, default_value_t = sweptwing_core::ops::limits::MAX_STEPS, value_name = "N")]
        max_steps: u64,
        /// Also the largest Lyapunov exponent of the settled motion (Benettin), per unit τ:
        /// > 0 chaos, ≈ 0 a limit cycle or torus, < 0 rest.
        #[arg(long)]
        lyapunov: bool,
    },
    /// Static equilibria (isolated, or a continuum across a freeplay gap) and the linear
    /// stability of each region of the piecewise springs: stable, flutter, divergence or neutral.
    #[command(allow_negative_numbers = true)]
    #[command(after_help = examples::EQUILIBRIA)]
    Equilibria {
        #[command(flatten)]
        case: CaseArgs,
        #[command(flatten)]
        sweep: SweepArg,
        #[command(flatten)]
        speed: SpeedArgs,
        #[command(flatten)]
        out: OutArgs,
    },
    /// The limit cycle by Newton harmonic balance, with its Floquet stability.
    #[command(allow_negative_numbers = true)]
    #[command(after_help = examples::HB)]
    Hb {
        #[command(flatten)]
        case: CaseArgs,
        #[command(flatten)]
        sweep: SweepArg,
        #[command(flatten)]
        speed: SpeedArgs,
        #[command(flatten)]
        harmonics: HarmonicArgs,
        #[command(flatten)]
        out: OutArgs,
    },
    /// The LCO branch from the flutter point by continuation, with stability and bifurcations.
    #[command(allow_negative_numbers = true)]
    #[command(after_help = examples::BRANCH)]
    Branch {
        #[command(flatten)]
        case: CaseArgs,
        #[command(flatten)]
        sweep: SweepArg,
        #[command(flatten)]
        harmonics: HarmonicArgs,
        #[command(flatten)]
        out: OutArgs,
        /// Continue up to this speed ratio U/U_L (with --from: towards it, above or below).
        #[arg(long, default_value_t = 3.0, value_name = "R")]
        to: f64,
        /// Start from the limit cycle at this speed ratio U/U_L instead of the flutter (Hopf)
        /// point, e.g. `--from 0.85 --to 0.3` down a freeplay branch (piecewise springs have no
        /// Hopf start).
        #[arg(long, value_name = "R")]
        from: Option<f64>,
        /// Skip the Floquet stability of each point (faster).
        #[arg(long)]
        no_stability: bool,
    },
    /// Bifurcation diagram: pitch maxima after transients against speed (paper Fig. 5a).
    #[command(allow_negative_numbers = true)]
    #[command(after_help = examples::BIFURCATION)]
    Bifurcation {
        #[command(flatten)]
        case: CaseArgs,
        #[command(flatten)]
        sweep: SweepArg,
        #[command(flatten)]
        out: OutArgs,
        /// Lowest speed ratio U/U_L.
        #[arg(long, default_value_t = 0.9, value_name = "R0")]
        from: f64,
        /// Highest speed ratio U/U_L.
        #[arg(long, default_value_t = 3.0, value_name = "R1")]
        to: f64,
        /// Number of speeds.
        #[arg(long, default_value_t = 100, value_name = "N")]
        points: usize,
        /// Sweep direction: up or down continue each run from the previous one; from-rest runs
        /// every speed from the initial condition, in parallel.
        #[arg(long, value_enum, default_value_t = DirectionArg::Up)]
        direction: DirectionArg,
        /// Longest settling run at each speed, in τ.
        #[arg(long, default_value_t = 10_000.0)]
        tau_end: f64,
        /// From rest only: run the speeds in lockstep batches of 8, each to --tau-end, and take
        /// the maxima after τ_end/2 (fixed length instead of the settling test).
        #[arg(long)]
        batched: bool,
    },
    /// The atlas: the motion settled from rest over a case field against speed, one row per
    /// grid point (param outer, speed inner).
    #[command(allow_negative_numbers = true)]
    #[command(after_help = examples::ATLAS)]
    Atlas {
        #[command(flatten)]
        case: CaseArgs,
        #[command(flatten)]
        out: OutArgs,
        /// The grid's case field and its values: FIELD=A:B:STEP (inclusive), FIELD=A,B,C or
        /// FIELD=A; FIELD is a numeric TOML key or keyword (sweep_deg, mu, gamma_alpha, ...).
        #[arg(long, default_value = "sweep_deg=0:60:1", value_name = "FIELD=A:B:STEP", allow_hyphen_values = true)]
        param: String,
        /// Speed ratios U/U_L to each point's own flutter speed: A:B:STEP, a list or one value
        /// [default: 1:3:0.02].
        #[arg(long, value_name = "A:B:STEP", allow_hyphen_values = true, conflicts_with = "speed")]
        speed_ratio: Option<String>,
        /// Free-stream speeds U* = U/(b ω_α) instead: A:B:STEP, a list or one value.
        #[arg(long, value_name = "A:B:STEP", allow_hyphen_values = true)]
        speed: Option<String>,
        /// RK4 step in τ.
        #[arg(long, default_value_t = sweptwing_core::integrate::DEFAULT_DT)]
        dt: f64,
        /// Longest run at each point in τ (each stops earlier once its transient has settled).
        #[arg(long, default_value_t = 10_000.0)]
        tau_end: f64,
        /// Also balance each periodic point's orbit (harmonic balance from the settled state, all
        /// harmonics to 9) with its Floquet stability: columns hb_amplitude_deg, stable,
        /// leading_multiplier.
        #[arg(long)]
        stability: bool,
        /// Write SVG heat maps of amplitude_deg, mean_deg and reduced_frequency over the grid
        /// into DIR (created if missing).
        #[arg(long, value_name = "DIR")]
        plot: Option<std::path::PathBuf>,
        /// Draw the bifurcation curves of a CSV written by `sweptwing curves` over the heat maps.
        #[arg(long, value_name = "FILE.csv", requires = "plot")]
        curves: Option<std::path::PathBuf>,
    },
    /// Bifurcation curves over a case field and speed: the Hopf (flutter) curve and the folds,
    /// branch points, period doublings and Neimark-Sacker curves of the limit cycles, by
    /// continuation.
    #[command(allow_negative_numbers = true)]
    #[command(after_help = examples::CURVES)]
    Curves {
        #[command(flatten)]
        case: CaseArgs,
        #[command(flatten)]
        out: OutArgs,
        /// The case field and its range: FIELD=LO:HI (LO < HI); FIELD is a numeric TOML key or
        /// keyword (sweep_deg, mu, gamma_alpha, ...).
        #[arg(long, default_value = "sweep_deg=0:60", value_name = "FIELD=LO:HI", allow_hyphen_values = true)]
        param: String,
        /// Highest harmonic H of the limit-cycle curves (1..=25).
        #[arg(long, default_value_t = CurveOptions::default().harmonics, value_name = "H")]
        harmonics: usize,
        /// Highest speed ratio U/U_L of the seeding branches and of the curves.
        #[arg(long, default_value_t = CurveOptions::default().to, value_name = "R")]
        to: f64,
        /// Param values (evenly spaced, ends included) whose branches seed the limit-cycle curves.
        #[arg(long, default_value_t = CurveOptions::default().seeds, value_name = "N")]
        seeds: usize,
        /// Most points per curve.
        #[arg(long, default_value_t = CurveOptions::default().max_points, value_name = "N")]
        max_points: usize,
    },
    /// Every table and figure of Eken & Kaya (2015) and a sweep × speed atlas: CSV data, SVG plots and report.md.
    #[command(allow_negative_numbers = true)]
    #[command(after_help = examples::REPRODUCE)]
    Reproduce {
        /// Output folder.
        #[arg(long, default_value = "results/eken-kaya-2015", value_name = "DIR")]
        out: std::path::PathBuf,
        /// Coarser grids (seconds instead of a minute), for checks.
        #[arg(long)]
        quick: bool,
    },
    /// Print the shell completion script of `sweptwing` for bash, zsh, fish, elvish or powershell.
    #[command(after_help = examples::COMPLETIONS)]
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// Every published number sweptwing is compared with: theirs, ours, the difference and the
    /// agreement claimed (exit 1 if any lies outside it)
    #[command(after_help = "Examples:\n  \
        sweptwing validate\n  \
        sweptwing validate --format csv -o validation.csv")]
    Validate(OutArgs),
    /// Jump speeds and bistable ranges, from the branch and from time-domain sweeps up and down.
    #[command(allow_negative_numbers = true)]
    #[command(after_help = examples::JUMPS)]
    Jumps {
        #[command(flatten)]
        case: CaseArgs,
        #[command(flatten)]
        sweep: SweepArg,
        #[command(flatten)]
        harmonics: HarmonicArgs,
        #[command(flatten)]
        out: OutArgs,
        /// Sweep up to this speed ratio U/U_L.
        #[arg(long, default_value_t = 3.0, value_name = "R")]
        to: f64,
        /// Speed-ratio step of the time-domain sweeps.
        #[arg(long, default_value_t = 0.01)]
        step: f64,
    },
}

/// The speed of a time-domain run: a ratio to the linear flutter speed, or U* itself.
#[derive(Args, Clone)]
#[group(required = true, multiple = false)]
pub struct SpeedArgs {
    /// Speed ratio U*/U*_L to the case's linear flutter speed.
    #[arg(long, value_name = "R", allow_negative_numbers = true)]
    pub speed_ratio: Option<f64>,
    /// Free-stream speed U* = U/(b ω_α).
    #[arg(long, value_name = "U", allow_negative_numbers = true)]
    pub speed: Option<f64>,
}

/// The unsteady aerodynamics of `flutter --aero`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum AeroArg {
    /// R. T. Jones's approximation of Wagner's function.
    Jones,
    /// Theodorsen's exact function.
    Theodorsen,
}

impl From<AeroArg> for sweptwing_core::ops::AeroMethod {
    fn from(a: AeroArg) -> Self {
        match a {
            AeroArg::Jones => Self::Jones,
            AeroArg::Theodorsen => Self::Theodorsen,
        }
    }
}

/// Directions of a bifurcation sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum DirectionArg {
    /// Increasing speed, each run from the previous final state.
    Up,
    /// Decreasing speed, likewise.
    Down,
    /// Up, then down.
    Both,
    /// Every speed from rest (the case's initial condition), in parallel.
    FromRest,
}

/// The harmonic-balance settings.
#[derive(Args, Clone)]
pub struct HarmonicArgs {
    /// Highest harmonic H of the Fourier series (1..=25).
    #[arg(long, default_value_t = 9, value_name = "H")]
    pub harmonics: usize,
    /// Carry every harmonic 0..=H (constant and even terms: asymmetric LCOs), not only the odd ones.
    #[arg(long)]
    pub all_harmonics: bool,
    /// How the Floquet stability is computed: the monodromy matrix along the orbit, or Hill's
    /// method (the slower cross-check).
    #[arg(long, default_value = "monodromy", value_name = "METHOD", value_parser = floquet_parser())]
    pub floquet: sweptwing_core::floquet::Method,
}

/// `--floquet`: the names of [`sweptwing_core::floquet::Method`], listed in `--help`.
fn floquet_parser() -> impl clap::builder::TypedValueParser<Value = sweptwing_core::floquet::Method> {
    use clap::builder::TypedValueParser;
    use sweptwing_core::floquet::Method;
    clap::builder::PossibleValuesParser::new(Method::NAMES).map(|s| s.parse::<Method>().unwrap_or_default())
}

#[derive(Subcommand)]
enum CaseCommand {
    /// Print a case as complete TOML (every key; a dimensional case's `[wing.dimensional]`
    /// replaces the keys it determines).
    #[command(after_help = examples::CASE_SHOW)]
    Show {
        /// Built-in case name, TOML file, or `-` for TOML on stdin.
        name: String,
        /// Write to FILE instead of stdout.
        #[arg(long, short, value_name = "FILE")]
        output: Option<String>,
        /// Then print the conversion: the dimensional inputs and every derived quantity (μ, a,
        /// x_α, r_α, ω̄, l/b, b, ω_h and ω_α in rad/s and Hz, b ω_α).
        #[arg(long)]
        derived: bool,
        /// Format of the --derived table [default: table].
        #[arg(long, value_enum, requires = "derived")]
        format: Option<output::Format>,
    },
}

/// A failure with its exit code: 2 for bad input, 1 for a computation that could not finish,
/// 130 after Ctrl-C.
#[derive(Debug)]
pub struct CliError {
    pub code: u8,
    pub message: String,
}

impl CliError {
    pub fn input(message: impl Into<String>) -> Self {
        Self { code: 2, message: message.into() }
    }
    pub fn compute(message: impl Into<String>) -> Self {
        Self { code: 1, message: message.into() }
    }
    pub fn interrupted(message: impl Into<String>) -> Self {
        Self { code: 130, message: message.into() }
    }
    /// The message prefixed with where it applies (a case file's name).
    pub fn context(mut self, prefix: &str) -> Self {
        self.message = format!("{prefix}: {}", self.message);
        self
    }
}

/// Option names as users type them: `tau_end` is `--tau-end`.
fn option_name(name: &str) -> String {
    if name.contains('.') { name.to_string() } else { format!("--{}", name.replace('_', "-")) }
}

impl From<sweptwing_core::Error> for CliError {
    fn from(e: sweptwing_core::Error) -> Self {
        use sweptwing_core::Error as E;
        match e {
            E::Interrupted => Self::interrupted("interrupted"),
            E::InvalidArgument { name, value, allowed } => {
                Self::input(format!("{} = {}: {allowed}", option_name(name), sweptwing_core::Shown(value)))
            }
            // Their messages start with the step's name, `dt = ...`: the option is `--dt`.
            E::StepUnstable { .. } | E::StepTooSmall { .. } => Self::input(format!("--{e}")),
            e if e.is_input() => Self::input(e.to_string()),
            e => Self::compute(e.to_string()),
        }
    }
}

impl From<sweptwing_core::io::CaseError> for CliError {
    fn from(e: sweptwing_core::io::CaseError) -> Self {
        Self::input(e.to_string())
    }
}

/// A user-given text as messages show it: long values are cut (a 100 MB argument is not echoed).
pub fn shorten(s: &str) -> String {
    const KEEP: usize = 60;
    if s.chars().count() <= KEEP {
        return s.to_string();
    }
    let head: String = s.chars().take(KEEP).collect();
    format!("{head}... ({} characters)", s.chars().count())
}

/// Each long word of a message cut as by [`shorten`].
fn shorten_words(message: &str) -> String {
    message.split(' ').map(shorten).collect::<Vec<_>>().join(" ")
}

fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Cases(out) => commands::cases(&out),
        Command::Case(CaseCommand::Show { name, output, derived, format }) => {
            commands::case_show(&name, output.as_deref(), derived, format)
        }
        Command::Flutter { case, sweep, out, max_speed, aero } => {
            commands::flutter(&case, &sweep, &out, max_speed, aero.into())
        }
        Command::FlutterSweep { case, out, sweep_deg, table2 } => {
            commands::flutter_sweep(&case, &out, &sweep_deg, table2)
        }
        Command::FlutterModes { case, sweep, out, max_modes } => {
            commands::flutter_modes(&case, &sweep, &out, max_modes)
        }
        Command::Vg { case, sweep, out, speeds } => commands::vg(&case, &sweep, &out, &speeds),
        Command::Simulate {
            case,
            sweep,
            speed,
            dt,
            tau_end,
            every,
            no_decay_stop,
            format,
            output,
            max_rows,
            max_steps,
        } => {
            let run = commands::SimulateArgs { dt, tau_end, every, decay_stop: !no_decay_stop, max_rows, max_steps };
            commands::simulate(&case, &sweep, &speed, &run, format, output.as_deref())
        }
        Command::Lco { case, sweep, speed, out, dt, tau_end, max_steps, lyapunov } => {
            commands::lco(&case, &sweep, &speed, &out, commands::LcoArgs { dt, tau_end, max_steps, lyapunov })
        }
        Command::Equilibria { case, sweep, speed, out } => commands::equilibria(&case, &sweep, &speed, &out),
        Command::Hb { case, sweep, speed, harmonics, out } => commands::hb(&case, &sweep, &speed, &harmonics, &out),
        Command::Branch { case, sweep, harmonics, out, to, from, no_stability } => {
            commands::branch(&case, &sweep, &harmonics, &out, to, from, !no_stability)
        }
        Command::Bifurcation { case, sweep, out, from, to, points, direction, tau_end, batched } => {
            let direction = match direction {
                DirectionArg::Up => sweptwing_core::ops::Direction::Up,
                DirectionArg::Down => sweptwing_core::ops::Direction::Down,
                DirectionArg::Both => sweptwing_core::ops::Direction::Both,
                DirectionArg::FromRest => sweptwing_core::ops::Direction::FromRest,
            };
            let b = commands::BifurcationArgs { from, to, points, direction, tau_end, batched };
            commands::bifurcation(&case, &sweep, &out, &b)
        }
        Command::Atlas { case, out, param, speed_ratio, speed, dt, tau_end, stability, plot, curves } => {
            let a = commands::AtlasArgs { param, speed_ratio, speed, dt, tau_end, stability, plot, curves };
            commands::atlas(&case, &out, &a)
        }
        Command::Curves { case, out, param, harmonics, to, seeds, max_points } => {
            let options = CurveOptions { harmonics, to, seeds, max_points };
            commands::curves(&case, &out, &param, options)
        }
        Command::Reproduce { out, quick } => reproduce::run(&out, quick),
        Command::Completions { shell } => commands::completions(shell, &mut <Cli as clap::CommandFactory>::command()),
        Command::Jumps { case, sweep, harmonics, out, to, step } => {
            commands::jumps(&case, &sweep, &harmonics, &out, to, step)
        }
        Command::Validate(out) => commands::validate(&out),
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // Help and version go to stdout as clap prints them.
        Err(e) if !e.use_stderr() => e.exit(),
        // Usage errors: clap's message folded onto one line, without the usage block; exit 2.
        Err(e) => {
            let text = e.render().to_string();
            let message: Vec<&str> = text
                .lines()
                .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
                .map(str::trim)
                .filter(|l| !l.is_empty())
                .collect();
            eprintln!("{} (see --help)", shorten_words(&message.join(" ")));
            return ExitCode::from(2);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", shorten_words(&e.message.replace('\n', " ")));
            ExitCode::from(e.code)
        }
    }
}
