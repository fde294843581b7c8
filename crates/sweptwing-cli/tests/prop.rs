//! A black-box property test of the `sweptwing` command line that tries to break it the way a
//! hostile user would: case files made from a preset with a random subset of keys perturbed
//! (typical values, boundaries, NaN and infinities, wrong types, unknown keys, missing tables),
//! non-TOML files, empty files, directories and missing paths; every command with a mix of sane
//! options (small, so that runs are short) and hostile ones; `--format` and `-o` files.
//!
//! Each case runs the binary under a CPU-time cap (5 s), an address-space cap (4 GB) and a
//! file-size cap (50 MB, stdout included), with a wall-clock timeout and stdin from /dev/null,
//! in a fresh directory of its own. The properties, for every run:
//!
//! 1. the exit code is 0, 1, 2 or 130: never a signal (being killed by the CPU cap counts as a
//!    hang or too slow, by the file-size cap as too much output), never 101 (a panic);
//! 2. stderr never shows a panic or a backtrace hint; on exit 2 it is exactly one line; on
//!    exit 1 it says why (is not empty);
//! 3. no NaN or infinity in any output (table, CSV and TOML cells); on success the output is
//!    where it was asked for and not empty, JSON parses (so it holds no non-finite numbers),
//!    CSV rows are as wide as the header;
//! 4. no more rows than the request asks for (angles, speeds, steps, points), files under 50 MB;
//! 5. on exit 2 an `-o` file is left as it was: untouched if it existed, absent if not;
//! 6. `case show` prints TOML that `case show` reads back to the same text.
//!
//! Run: `cargo test -p sweptwing-cli --release --test prop -- --nocapture` (the summary line
//! reports the cases, the time and the time spent in runs that hit a cap).
//!
//! Environment: `SWEPTWING_PROP_CASES` (default 2000), `SWEPTWING_PROP_SEED` (default fixed, so
//! CI is deterministic), `SWEPTWING_PROP_THREADS` (default: cores + 1), `SWEPTWING_PROP_ONLY`
//! (comma-separated case indices to rerun), `SWEPTWING_PROP_SHRINK_SECS` (time to shrink each
//! distinct failure, default 10; 0 turns shrinking off), `SWEPTWING_PROP_CPU_SECS` (default 5),
//! `SWEPTWING_PROP_LOG=FILE` (one line per case: index, seconds, exit status, command, files, stderr).
//!
//! Every failing run is written as a self-contained shell script (case file, pre-existing
//! output file, the exact command) under `target/tmp/sweptwing-prop/failures/`, and listed in
//! the failure message with its command line; each distinct failure is shrunk (proptest value
//! trees) and its smallest form printed in full.

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_sweptwing");
const DEFAULT_SEED: u64 = 0x5eed_2015_0ec0_1997;
/// Output-file (and captured stdout) cap, and the property-4 bound on files.
const FILE_CAP: u64 = 50 * 1024 * 1024;
const MEMORY_CAP: u64 = 4_000_000_000;
const SENTINEL: &[u8] = b"pre-existing output: bad input must leave this file alone\n";

// ---------------------------------------------------------------------------------------------
// What a case is: a command line and the files it refers to.
// ---------------------------------------------------------------------------------------------

/// The file (or non-file) that `{CASE}` names.
#[derive(Clone, Debug)]
enum CaseSrc {
    /// A file written before the run: name in the run directory, content, a short summary.
    File { name: &'static str, content: Content, summary: String },
    /// `{CASE}` is a directory.
    Dir,
    /// `{CASE}` is a path that does not exist.
    Missing,
    /// A name passed as is (a preset or not).
    Name(&'static str),
    /// No case given.
    Omitted,
}

#[derive(Clone, Debug)]
enum Content {
    Text(String),
    Bytes(Vec<u8>),
}

/// Where output goes.
#[derive(Clone, Debug)]
enum Out {
    Stdout,
    /// `-o -`.
    Dash,
    /// A file in the run directory, created with [`SENTINEL`] first when `pre`.
    File {
        name: &'static str,
        pre: bool,
    },
    /// A file in a directory that does not exist.
    MissingDir,
    /// The run directory itself.
    Dir,
    /// `-o ""`.
    Empty,
    /// The case file itself.
    CaseFile,
}

/// How a command takes its case.
#[derive(Clone, Copy, Debug, PartialEq)]
enum CaseStyle {
    Flag,
    Positional,
    None,
}

#[derive(Clone, Debug)]
struct Cmd {
    /// Name for grouping failures (`case show`, `flutter`, ...).
    name: &'static str,
    words: Vec<&'static str>,
    args: Vec<String>,
    case_style: CaseStyle,
    takes_format: bool,
}

#[derive(Clone, Debug)]
struct Run {
    cmd: &'static str,
    argv: Vec<String>,
    case: CaseSrc,
    out: Out,
    /// `--help`, `--version` and the like: the output is not a result.
    meta: bool,
}

// ---------------------------------------------------------------------------------------------
// Case-file strategies.
// ---------------------------------------------------------------------------------------------

struct Key {
    table: usize,
    name: &'static str,
    eken: &'static str,
    lee: &'static str,
    typical: &'static [&'static str],
    kind: Kind,
}

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Number,
    Modes,
    LiftSlope,
    Reference,
}

const TABLES: [&str; 9] =
    ["section", "springs", "wing", "aero", "aero.wagner", "reference", "initial", "springs.pitch", "springs.plunge"];
/// Tables from this index on are optional: the presets do not have them, so they are written
/// only when an edit puts a key in them (their keys' preset values are "").
const OPTIONAL_TABLES: usize = 7;

macro_rules! key {
    ($t:expr, $n:expr, $e:expr, $l:expr, $typ:expr) => {
        key!($t, $n, $e, $l, $typ, Kind::Number)
    };
    ($t:expr, $n:expr, $e:expr, $l:expr, $typ:expr, $k:expr) => {
        Key { table: $t, name: $n, eken: $e, lee: $l, typical: &$typ, kind: $k }
    };
}

/// Every key of a case file, with the two presets' values (as `case show` prints them) and
/// typical physical values.
const KEYS: [Key; 37] = [
    key!(0, "mu", "37.8", "100.0", ["37.8", "100.0", "20.0", "5.0", "500.0", "1.0", "100"]),
    key!(0, "a", "-0.2", "-0.5", ["-0.5", "-0.2", "0.0", "0.3", "-1.0", "1.0"]),
    key!(0, "x_alpha", "0.12", "0.25", ["0.25", "0.12", "0.0", "-0.1", "0.5", "2.0"]),
    key!(0, "r_alpha", "0.526", "0.5", ["0.5", "0.526", "0.3", "1.0", "0.2"]),
    key!(0, "omega_ratio", "0.136", "0.2", ["0.2", "0.136", "0.5", "1.0", "1.5"]),
    key!(0, "zeta_xi", "0.0", "0.0", ["0.0", "0.01", "0.1", "1.0"]),
    key!(0, "zeta_alpha", "0.0", "0.0", ["0.0", "0.01", "0.1", "1.0"]),
    key!(1, "beta_xi", "1.0", "1.0", ["1.0", "0.5", "2.0"]),
    key!(1, "gamma_xi", "0.0", "0.0", ["0.0", "1.0", "-1.0", "10.0"]),
    key!(1, "beta_alpha", "1.0", "1.0", ["1.0", "0.5", "2.0"]),
    key!(1, "gamma_alpha", "3.0", "80.0", ["3.0", "80.0", "0.0", "-3.0", "40.0", "1000.0"]),
    key!(2, "modes", "\"cantilever\"", "\"section\"", ["\"section\"", "\"cantilever\""], Kind::Modes),
    key!(2, "sweep_deg", "0.0", "0.0", ["0.0", "30.0", "60.0", "-30.0", "45.0", "85.0", "89.99"]),
    key!(2, "span_ratio", "5.6", "5.6", ["5.6", "1.0", "10.0", "0.1"]),
    key!(
        2,
        "bending_root",
        "1.8752166549277474",
        "1.8752166549277474",
        ["1.8752166549277474", "1.875104068711961", "1.0", "4.694"]
    ),
    key!(2, "bending_modes", "", "", ["1", "2", "4", "3"]),
    key!(2, "torsion_modes", "", "", ["1", "2", "4", "1.5"]),
    key!(3, "lift_slope", "\"3d\"", "\"2pi\"", ["\"2pi\"", "\"3d\"", "6.0", "5.5", "3", "\"6.0\""], Kind::LiftSlope),
    key!(3, "section_lift_slope", "6.283185307179586", "6.283185307179586", ["6.283185307179586", "5.7", "1.0"]),
    key!(3, "aspect_ratio", "12.4", "12.4", ["12.4", "6.0", "1.0", "100.0", "0.5"]),
    key!(4, "psi1", "0.165", "0.165", ["0.165", "0.0", "0.5", "0.9"]),
    key!(4, "psi2", "0.335", "0.335", ["0.335", "0.0", "0.4"]),
    key!(4, "eps1", "0.0455", "0.0455", ["0.0455", "0.01", "1.0"]),
    key!(4, "eps2", "0.3", "0.3", ["0.3", "0.0455", "2.0"]),
    key!(5, "b_omega_alpha", "28.1587", "\"none\"", ["28.1587", "\"none\"", "10.0", "1.0"], Kind::Reference),
    key!(7, "kind", "", "", ["\"piecewise\"", "\"polynomial\"", "\"cubic\""], Kind::Modes),
    key!(7, "gamma5", "", "", ["0.0", "10.0", "-5.0", "1000.0"]),
    key!(7, "gap_start_deg", "", "", ["-0.25", "0.0", "-1.0", "0.3"]),
    key!(7, "gap_width_deg", "", "", ["0.5", "0.1", "1.0", "0.0", "5.0"]),
    key!(7, "inner_ratio", "", "", ["0.0", "0.5", "1.0", "2.0"]),
    key!(7, "preload_deg", "", "", ["0.0", "0.1", "-0.5"]),
    key!(8, "kind", "", "", ["\"piecewise\"", "\"polynomial\"", "\"cubic\""], Kind::Modes),
    key!(8, "gamma5", "", "", ["0.0", "10.0", "-5.0"]),
    key!(8, "gap_start", "", "", ["-0.05", "0.0", "0.1"]),
    key!(8, "gap_width", "", "", ["0.1", "0.01", "0.0", "1.0"]),
    key!(8, "inner_ratio", "", "", ["0.0", "0.5", "1.0"]),
    key!(8, "preload", "", "", ["0.0", "0.01", "-0.02"]),
];
/// `[initial] alpha_deg`, kept apart so that `KEYS` lists the keys of the other tables.
const ALPHA: Key = key!(6, "alpha_deg", "1.0", "1.0", ["1.0", "0.0", "5.0", "-3.0", "30.0", "89.0"]);
const NKEYS: usize = KEYS.len() + 1;

fn key_at(i: usize) -> &'static Key {
    if i < KEYS.len() { &KEYS[i] } else { &ALPHA }
}

/// Boundary values and wrong types for any key, as TOML.
const HOSTILE_TOML: &[&str] = &[
    "0",
    "0.0",
    "-1.0",
    "-0.0",
    "1e-300",
    "5e-324",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "nan",
    "-nan",
    "+nan",
    "inf",
    "-inf",
    "+inf",
    "9223372036854775807",
    "-9223372036854775808",
    "99999999999999999999",
    "1e400",
    "\"abc\"",
    "\"\"",
    "\"1.0\"",
    "\"nan\"",
    "\"none\"",
    "\"2pi\"",
    "[1.0, 2.0]",
    "[]",
    "true",
    "{ x = 1 }",
    "1979-05-27",
    "0x10",
    "1_000.5",
];
/// Near misses for the string-valued keys.
const HOSTILE_ENUM: &[&str] =
    &["\"Section\"", "\"CANTILEVER\"", "\"\"", "\"section \"", "1", "\"2PI\"", "\"3D\"", "\"None\"", "\"4d\"", "-6.0"];

const UNKNOWN_KEYS: &[&str] = &["mass", "Mu", "sweep", "extra", "\"mu\"", "mu.x", "sweep_deg", "alpha_deg"];
/// Lines appended at the end of the file (they land in its last table).
const RAW_LINES: &[&str] = &[
    "[extra]",
    "[section.extra]",
    "[[initial]]",
    "junk",
    "x = 1",
    "[section]",
    "mu = 1.0",
    "[aero.wagner.deeper]\nx = 1",
    "[aero]\nwagner = 3",
    "[wing]\nmodes = [\"section\"]",
];

#[derive(Clone, Debug)]
enum Edit {
    Set(usize, String),
    Remove(usize),
    Unknown(usize, &'static str),
    DropTable(usize),
    Duplicate(usize),
    Raw(&'static str),
}

type S<T> = BoxedStrategy<T>;

fn pick(values: &'static [&'static str]) -> S<String> {
    proptest::sample::select(values).prop_map(str::to_string).boxed()
}

/// Mostly one of `sane` (its first value is what shrinking prefers), sometimes `hostile`.
fn mix(sane: &'static [&'static str], hostile: &'static [&'static str]) -> S<String> {
    prop_oneof![7 => pick(sane), 1 => pick(hostile)].boxed()
}

fn edit() -> S<Edit> {
    prop_oneof![
        14 => (0..NKEYS).prop_flat_map(|i| pick(key_at(i).typical).prop_map(move |v| Edit::Set(i, v))),
        3 => (0..NKEYS).prop_flat_map(|i| {
            let hostile = if key_at(i).kind == Kind::Number {
                pick(HOSTILE_TOML)
            } else {
                prop_oneof![pick(HOSTILE_ENUM), pick(HOSTILE_TOML)].boxed()
            };
            hostile.prop_map(move |v| Edit::Set(i, v))
        }),
        2 => (0..NKEYS).prop_map(Edit::Remove),
        1 => (0..TABLES.len(), proptest::sample::select(UNKNOWN_KEYS)).prop_map(|(t, k)| Edit::Unknown(t, k)),
        1 => (0..TABLES.len()).prop_map(Edit::DropTable),
        1 => (0..NKEYS).prop_map(Edit::Duplicate),
        1 => proptest::sample::select(RAW_LINES).prop_map(Edit::Raw),
    ]
    .boxed()
}

/// Base 0: eken-kaya-2015, 1: lee-1997 (both complete), 2: an empty file (only the edits).
fn render_case(base: usize, edits: &[Edit]) -> (String, String) {
    let mut tables: Vec<Vec<(String, String)>> = vec![Vec::new(); TABLES.len()];
    let mut dropped = [false; TABLES.len()];
    if base < 2 {
        for i in 0..NKEYS {
            let k = key_at(i);
            let v = if base == 0 { k.eken } else { k.lee };
            if !v.is_empty() {
                tables[k.table].push((k.name.to_string(), v.to_string()));
            }
        }
    }
    let mut raw = Vec::new();
    let mut summary = vec![["eken-kaya-2015", "lee-1997", "empty file"][base].to_string()];
    for e in edits {
        match e {
            Edit::Set(i, v) => {
                let k = key_at(*i);
                let t = &mut tables[k.table];
                match t.iter_mut().find(|(n, _)| n == k.name) {
                    Some(entry) => entry.1 = v.clone(),
                    None => t.push((k.name.to_string(), v.clone())),
                }
                dropped[k.table] = false;
                summary.push(format!("{}.{} = {v}", TABLES[k.table], k.name));
            }
            Edit::Remove(i) => {
                let k = key_at(*i);
                tables[k.table].retain(|(n, _)| n != k.name);
                summary.push(format!("-{}.{}", TABLES[k.table], k.name));
            }
            Edit::Unknown(t, name) => {
                tables[*t].push((name.to_string(), "1.0".into()));
                summary.push(format!("+{}.{name}", TABLES[*t]));
            }
            Edit::DropTable(t) => {
                dropped[*t] = true;
                tables[*t].clear();
                summary.push(format!("-[{}]", TABLES[*t]));
            }
            Edit::Duplicate(i) => {
                let k = key_at(*i);
                let v = if base == 1 { k.lee } else { k.eken };
                let v = if v.is_empty() { k.typical[0] } else { v };
                tables[k.table].push((k.name.to_string(), v.to_string()));
                summary.push(format!("{}.{} twice", TABLES[k.table], k.name));
            }
            Edit::Raw(line) => {
                raw.push(*line);
                summary.push(format!("+{:?}", line));
            }
        }
    }
    let mut s = String::new();
    for (t, entries) in tables.iter().enumerate() {
        if dropped[t] || ((base == 2 || t >= OPTIONAL_TABLES) && entries.is_empty()) {
            continue;
        }
        if !s.is_empty() {
            s.push('\n');
        }
        let _ = writeln!(s, "[{}]", TABLES[t]);
        for (k, v) in entries {
            let _ = writeln!(s, "{k} = {v}");
        }
    }
    for line in raw {
        let _ = writeln!(s, "{line}");
    }
    (s, summary.join("; "))
}

/// Files that are not case files.
const JUNK: &[&str] = &[
    "[section\nmu = 3\n",
    "mu = 3\n",
    "\u{feff}[section]\nmu = 20.0\n",
    "[[section]]\nmu = 3.0\n",
    "section = 3\n",
    "[section]\n[section]\n",
    "{}",
    "[section]\nmu = \"",
    "<?xml version=\"1.0\"?><case/>",
    "{\"section\": {\"mu\": 3}}",
    "[section]\r\nmu = 20.0\r\n",
    "# only a comment\n",
    "\n\n\n",
    "\0\0\0",
    "[section]\nmu = 20.0 # \u{202e} bidi\n",
    "[section]\nmu = 20.0\n[section.mu]\n",
];

fn junk() -> S<String> {
    prop_oneof![
        4 => pick(JUNK),
        1 => proptest::sample::select(&[64usize, 5000][..])
            .prop_map(|n| format!("[section]\nmu = {}{}\n", "[".repeat(n), "]".repeat(n))),
        1 => proptest::sample::select(&[64usize, 5000][..])
            .prop_map(|n| format!("[section]\nmu = {}1{}\n", "{ a = ".repeat(n), " }".repeat(n))),
        1 => Just(format!("[section]\nmu = 20.0\n{}", "# padding\n".repeat(20_000))),
    ]
    .boxed()
}

const CASE_NAMES: &[&str] = &["case.toml", "my case é.toml", "case", ".hidden.toml", "-case.toml"];
const NAMES: &[&str] = &[
    "lee-1997",
    "eken-kaya-2015",
    "lee-1997-freeplay",
    "Lee-1997",
    "lee_1997",
    "",
    " lee-1997",
    "lee-1997 ",
    "eken-kaya",
    "/dev/null",
];

fn case_src() -> S<CaseSrc> {
    let name = prop_oneof![12 => Just("case.toml"), 1 => proptest::sample::select(CASE_NAMES)];
    let toml = (prop_oneof![1 => Just(2usize), 3 => Just(0), 3 => Just(1)], proptest::collection::vec(edit(), 0..4));
    // Shrinking prefers the earlier alternatives: no case, a name, then the smaller files.
    prop_oneof![
        2 => Just(CaseSrc::Omitted),
        3 => proptest::sample::select(NAMES).prop_map(CaseSrc::Name),
        40 => (name.clone(), toml).prop_map(|(name, (base, edits))| {
            let (text, summary) = render_case(base, &edits);
            CaseSrc::File { name, content: Content::Text(text), summary }
        }),
        2 => (name.clone(), junk()).prop_map(|(name, text)| {
            let summary = format!("not a case file ({} bytes)", text.len());
            CaseSrc::File { name, content: Content::Text(text), summary }
        }),
        1 => (name.clone(), proptest::collection::vec(any::<u8>(), 0..48)).prop_map(|(name, b)| {
            CaseSrc::File { name, summary: format!("{} random bytes", b.len()), content: Content::Bytes(b) }
        }),
        1 => name.prop_map(|name| CaseSrc::File { name, content: Content::Text(String::new()), summary: "empty file".into() }),
        1 => Just(CaseSrc::Dir),
        1 => Just(CaseSrc::Missing),
    ]
    .boxed()
}

// ---------------------------------------------------------------------------------------------
// Command strategies.
// ---------------------------------------------------------------------------------------------

const HOSTILE_NUM: &[&str] =
    &["0", "-1", "-0", "1e-300", "1e308", "-1e308", "nan", "NaN", "inf", "-inf", "1e309", "abc", "", " 1.5", "0x10"];

/// `flag value` (or `flag=value`) with probability `p`.
fn opt(p: f64, flag: &'static str, value: S<String>) -> S<Vec<String>> {
    let pair = (value, proptest::bool::weighted(0.25));
    let maybe = if p >= 1.0 { pair.prop_map(Some).boxed() } else { proptest::option::weighted(p, pair).boxed() };
    maybe
        .prop_map(move |o| match o {
            None => vec![],
            Some((v, true)) => vec![format!("{flag}={v}")],
            Some((v, false)) => vec![flag.to_string(), v],
        })
        .boxed()
}

fn switch(p: f64, flag: &'static str) -> S<Vec<String>> {
    proptest::bool::weighted(p).prop_map(move |on| if on { vec![flag.to_string()] } else { vec![] }).boxed()
}

fn lift_slope() -> S<Vec<String>> {
    opt(
        0.15,
        "--lift-slope",
        mix(&["2pi", "3d", "6.0", "5.5"], &["0", "-1", "nan", "inf", "1e308", "1e-300", "abc", "", "4d", "2PI"]),
    )
}

/// `--modes N+M`: the sane counts (the 4+4 runs are the slowest), and the malformed.
fn modes() -> S<Vec<String>> {
    opt(
        0.12,
        "--modes",
        mix(
            &["2+2", "1+1", "1+2", "3+1", "4+4"],
            &["5+1", "0+1", "2x2", "+", "2+", "-1+2", "2.5+1", "", "256+1", "1+1+1"],
        ),
    )
}

/// `--modes N+M` always, with several modes (the sane counts) or malformed.
fn several_modes() -> S<Vec<String>> {
    opt(1.0, "--modes", mix(&["2+2", "1+2", "3+1", "4+4", "2+1"], &["5+1", "0+1", "2x2", "+", "", "1+1+1"]))
}

fn sweep_deg() -> S<Vec<String>> {
    opt(
        0.4,
        "--sweep-deg",
        mix(
            &["30", "0", "60", "-45", "45"],
            &["90", "-90", "89.9999", "nan", "inf", "-inf", "1e308", "1e-300", "abc", "", "-0"],
        ),
    )
}

/// `--harmonics` with probability `p` (absent: 9, the slowest of the sane values), `--all-harmonics`.
fn harmonics(p: f64) -> S<Vec<String>> {
    // Every value here ends in 5 s when it is handled right (H = 25 too: stability is by the
    // monodromy matrix, whose cost does not grow with H).
    let h = mix(&["3", "1", "5", "7", "25"], &["0", "26", "-1", "1000000", "18446744073709551616", "nan", "2.5", ""]);
    (opt(p, "--harmonics", h), switch(0.3, "--all-harmonics")).prop_map(|(a, b)| [a, b].concat()).boxed()
}

fn speed() -> S<Vec<String>> {
    let ratio = || mix(&["1.5", "1.2", "0.8", "2"], HOSTILE_NUM);
    let free = || mix(&["6", "10", "3"], HOSTILE_NUM);
    prop_oneof![
        12 => opt(1.0, "--speed-ratio", ratio()),
        4 => opt(1.0, "--speed", free()),
        1 => (opt(1.0, "--speed-ratio", ratio()), opt(1.0, "--speed", free())).prop_map(|(a, b)| [a, b].concat()),
        1 => Just(vec![]),
    ]
    .boxed()
}

const HOSTILE_TAU: &[&str] = &["0", "-1", "-0", "nan", "inf", "1e308", "1e-300", "1e6", "abc"];
/// [`HOSTILE_TAU`] without the long runs a user may ask for (1e6: minutes of several modes).
const HOSTILE_SHORT_TAU: &[&str] = &["0", "-1", "-0", "nan", "inf", "1e308", "1e-300", "abc"];
const HOSTILE_DT: &[&str] = &["1e-12", "0", "-0.05", "nan", "inf", "1e308", "10", "1e-300", "abc"];
const HOSTILE_RATIO: &[&str] =
    &["0.5", "1", "0", "-1", "nan", "inf", "-inf", "1e308", "1e-300", "1.0000001", "3", "abc"];

fn cmd(
    name: &'static str,
    words: &'static [&'static str],
    case_style: CaseStyle,
    takes_format: bool,
    parts: Vec<S<Vec<String>>>,
) -> S<Cmd> {
    parts
        .prop_map(move |parts| Cmd { name, words: words.to_vec(), args: parts.concat(), case_style, takes_format })
        .boxed()
}

fn command() -> S<Cmd> {
    use CaseStyle::{Flag, None as NoCase, Positional};
    let flutter = cmd(
        "flutter",
        &["flutter"],
        Flag,
        true,
        vec![lift_slope(), modes(), sweep_deg(), opt(0.2, "--max-speed", mix(&["20", "50", "100"], HOSTILE_NUM))],
    );
    let flutter_sweep = cmd(
        "flutter-sweep",
        &["flutter-sweep"],
        Flag,
        true,
        vec![
            lift_slope(),
            modes(),
            opt(
                0.9,
                "--sweep-deg",
                mix(
                    &["0:60:30", "0:60:15", "30", "0,30,60", "-60:60:30", "0:45:45"],
                    &[
                        "-60:60:10",
                        "0:60:0",
                        "0:60:-1",
                        "60:0:1",
                        "nan",
                        "0:90:30",
                        "-90:90:45",
                        "0:60:1e-300",
                        "0:1e308:1e307",
                        "1e308",
                        "0:60",
                        "a:b:c",
                        "",
                        ",",
                        "0,,1",
                        "0:60:1:2",
                        "inf",
                        "0:89.9:0.1",
                        "0:60:1e-7",
                    ],
                ),
            ),
            switch(0.1, "--table2"),
        ],
    );
    let vg = cmd(
        "vg",
        &["vg"],
        Flag,
        true,
        vec![
            lift_slope(),
            modes(),
            sweep_deg(),
            opt(
                0.95,
                "--speeds",
                mix(
                    &["1:7:4", "0.5:8:5", "2:3:2", "7:1:3"],
                    &[
                        "0.1:8:1000000000",
                        "0:5:3",
                        "1:7:1",
                        "1:7:0",
                        "-1:5:3",
                        "1:1e308:3",
                        "1e-300:1:2",
                        "nan:1:3",
                        "1:inf:3",
                        "1:7:-3",
                        "1:7",
                        "1:7:4.5",
                        "",
                        "1:7:4:5",
                    ],
                ),
            ),
        ],
    );
    let simulate = cmd(
        "simulate",
        &["simulate"],
        Flag,
        true,
        vec![
            lift_slope(),
            modes(),
            sweep_deg(),
            speed(),
            opt(0.3, "--dt", mix(&["0.05", "0.1", "0.02"], HOSTILE_DT)),
            opt(0.95, "--tau-end", mix(&["50", "10", "20"], HOSTILE_TAU)),
            opt(
                0.4,
                "--every",
                mix(&["1", "10", "7"], &["0", "-1", "18446744073709551615", "18446744073709551616", "1.5", "nan", ""]),
            ),
            switch(0.2, "--no-decay-stop"),
        ],
    );
    let lco = cmd(
        "lco",
        &["lco"],
        Flag,
        true,
        vec![
            lift_slope(),
            modes(),
            sweep_deg(),
            speed(),
            opt(0.3, "--dt", mix(&["0.05", "0.1"], HOSTILE_DT)),
            opt(0.95, "--tau-end", mix(&["200", "100", "500"], HOSTILE_TAU)),
            // The exponent with any mode counts (Benettin on the 4(N + M)-state model).
            switch(0.15, "--lyapunov"),
        ],
    );
    let hb = cmd("hb", &["hb"], Flag, true, vec![lift_slope(), modes(), sweep_deg(), speed(), harmonics(0.5)]);
    let equilibria = cmd("equilibria", &["equilibria"], Flag, true, vec![lift_slope(), modes(), sweep_deg(), speed()]);
    let branch = cmd(
        "branch",
        &["branch"],
        Flag,
        true,
        vec![
            lift_slope(),
            modes(),
            sweep_deg(),
            harmonics(0.8),
            opt(0.97, "--to", mix(&["1.3", "1.2", "1.5"], HOSTILE_RATIO)),
            // Now and then from a given speed (the start for freeplay; smooth springs too).
            opt(0.1, "--from", mix(&["1.2", "1.4"], HOSTILE_RATIO)),
            // Half the time without stability. With it, by the monodromy matrix (a few tenths
            // of a millisecond an orbit, so even a 2000-point branch ends in time); Hill's
            // method (seconds for such a branch) only in the unit tests.
            switch(0.5, "--no-stability"),
            opt(0.2, "--floquet", mix(&["monodromy"], &["hill-method", "HILL", "", "monodromy,hill"])),
        ],
    );
    let jumps = cmd(
        "jumps",
        &["jumps"],
        Flag,
        true,
        vec![
            lift_slope(),
            modes(),
            sweep_deg(),
            harmonics(0.8),
            opt(0.95, "--to", mix(&["1.2", "1.3"], HOSTILE_RATIO)),
            opt(
                0.95,
                "--step",
                mix(&["0.05", "0.1"], &["0", "-0.05", "nan", "inf", "-inf", "1e-300", "1e-6", "1.2", "1e308"]),
            ),
        ],
    );
    let bifurcation = cmd(
        "bifurcation",
        &["bifurcation"],
        Flag,
        true,
        vec![
            lift_slope(),
            sweep_deg(),
            opt(0.5, "--from", mix(&["0.9", "1.1", "0.5"], HOSTILE_RATIO)),
            opt(0.6, "--to", mix(&["1.5", "2", "1.2"], HOSTILE_RATIO)),
            opt(
                0.95,
                "--points",
                mix(&["3", "2", "4"], &["1", "0", "-1", "1000001", "18446744073709551616", "2.5", ""]),
            ),
            opt(0.6, "--direction", mix(&["up", "down", "both", "from-rest"], &["sideways", "", "UP", "from_rest"])),
            opt(0.95, "--tau-end", mix(&["200", "100"], HOSTILE_TAU)),
            switch(0.15, "--batched"),
        ],
    );
    // Several modes run one RK4 per speed (the lockstep lanes take one mode): always a few
    // speeds and a short run, so that the 4+4 runs end within the CPU cap.
    let bifurcation_modes = cmd(
        "bifurcation",
        &["bifurcation"],
        Flag,
        true,
        vec![
            lift_slope(),
            several_modes(),
            sweep_deg(),
            opt(0.5, "--from", mix(&["0.9", "1.1", "1.2"], HOSTILE_RATIO)),
            opt(0.6, "--to", mix(&["1.5", "1.3", "1.2"], HOSTILE_RATIO)),
            opt(1.0, "--points", mix(&["3", "2", "1"], &["0", "-1", "1000001", "18446744073709551616", "2.5", ""])),
            opt(0.6, "--direction", mix(&["up", "down", "both", "from-rest"], &["sideways", "", "UP", "from_rest"])),
            opt(1.0, "--tau-end", mix(&["200", "100", "400"], HOSTILE_SHORT_TAU)),
            switch(0.3, "--batched"),
        ],
    );
    // The atlas on tiny grids (its default grid is thousands of points), one mode or several.
    let atlas = cmd(
        "atlas",
        &["atlas"],
        Flag,
        true,
        vec![
            lift_slope(),
            opt(0.6, "--modes", mix(&["2+2", "1+1", "1+2", "3+1", "4+4"], &["5+1", "0+1", "2x2", "", "1+1+1"])),
            opt(
                1.0,
                "--param",
                mix(
                    &["sweep_deg=30", "sweep_deg=0,45", "mu=40", "wing.sweep_deg=60", "gamma_alpha=20"],
                    &["sweep_deg=", "bogus=1", "sweep_deg=0:60:0", "sweep_deg=nan", "=1", "sweep_deg=95", "mu=-1"],
                ),
            ),
            opt(1.0, "--speed-ratio", mix(&["1.2", "0.9,1.2", "1.1:1.3:0.2"], HOSTILE_RATIO)),
            opt(1.0, "--tau-end", mix(&["300", "600", "150"], HOSTILE_SHORT_TAU)),
            opt(0.2, "--dt", mix(&["0.05", "0.02"], HOSTILE_DT)),
            switch(0.2, "--stability"),
        ],
    );
    let flutter_modes = cmd(
        "flutter-modes",
        &["flutter-modes"],
        Flag,
        true,
        vec![
            lift_slope(),
            sweep_deg(),
            opt(0.6, "--max-modes", mix(&["1", "2", "3", "4"], &["0", "5", "-1", "256", "2.5", "abc", ""])),
        ],
    );
    let show = cmd("case show", &["case", "show"], Positional, false, vec![]);
    let cases = cmd("cases", &["cases"], NoCase, true, vec![]);
    let nothing = cmd("(none)", &[], NoCase, false, vec![]);
    let bogus = cmd("(unknown)", &["fly"], Flag, true, vec![]);
    prop_oneof![
        12 => flutter,
        8 => flutter_sweep,
        4 => flutter_modes,
        8 => vg,
        12 => simulate,
        10 => lco,
        10 => hb,
        4 => equilibria,
        8 => branch,
        6 => jumps,
        10 => bifurcation,
        4 => bifurcation_modes,
        6 => atlas,
        8 => show,
        4 => cases,
        1 => nothing,
        1 => bogus,
    ]
    .boxed()
}

fn out() -> S<Out> {
    let file = (
        proptest::sample::select(&["out.csv", "out.json", "out.txt", "out", "OUT.CSV", "out.csv.json"][..]),
        proptest::bool::weighted(0.7),
    )
        .prop_map(|(name, pre)| Out::File { name, pre });
    prop_oneof![
        50 => Just(Out::Stdout),
        5 => Just(Out::Dash),
        35 => file,
        3 => Just(Out::MissingDir),
        2 => Just(Out::Dir),
        2 => Just(Out::Empty),
        3 => Just(Out::CaseFile),
    ]
    .boxed()
}

fn format() -> S<Option<String>> {
    prop_oneof![
        55 => Just(None),
        42 => pick(&["table", "json", "csv"]).prop_map(Some),
        3 => pick(&["xml", "", "JSON", "Csv"]).prop_map(Some),
    ]
    .boxed()
}

const EXTRA: &[&str] = &["--bogus", "--help", "-h", "--version", "stray", "--", "--format", "-o"];

fn run_strategy() -> S<Run> {
    let extra = proptest::collection::vec(proptest::sample::select(EXTRA), 0..2);
    (command(), case_src(), out(), format(), proptest::option::weighted(0.04, extra), proptest::bool::ANY)
        .prop_map(|(cmd, case, out, format, extra, long_out)| {
            let mut argv: Vec<String> = cmd.words.iter().map(|w| w.to_string()).collect();
            let case_token = match &case {
                CaseSrc::Omitted => None,
                CaseSrc::Name(n) => Some(n.to_string()),
                _ => Some("{CASE}".to_string()),
            };
            match (cmd.case_style, case_token) {
                (CaseStyle::Flag, Some(t)) => argv.extend(["--case".to_string(), t]),
                (CaseStyle::Positional, Some(t)) => argv.push(t),
                _ => {}
            }
            argv.extend(cmd.args.iter().cloned());
            if let (true, Some(f)) = (cmd.takes_format, &format) {
                argv.extend(["--format".to_string(), f.clone()]);
            }
            let path = match &out {
                Out::Stdout => None,
                Out::Dash => Some("-".to_string()),
                Out::File { name, .. } => Some(format!("{{DIR}}/{name}")),
                Out::MissingDir => Some("{DIR}/no-such-dir/out.csv".to_string()),
                Out::Dir => Some("{DIR}".to_string()),
                Out::Empty => Some(String::new()),
                Out::CaseFile => Some("{CASE}".to_string()),
            };
            if let Some(p) = path {
                if long_out {
                    argv.push(format!("--output={p}"));
                } else {
                    argv.extend(["-o".to_string(), p]);
                }
            }
            let extra: Vec<&str> = extra.unwrap_or_default();
            let meta = extra.iter().any(|e| matches!(*e, "--help" | "-h" | "--version"));
            argv.extend(extra.iter().map(|e| e.to_string()));
            let case = if cmd.case_style == CaseStyle::None && !matches!(out, Out::CaseFile) {
                CaseSrc::Omitted
            } else {
                case
            };
            Run { cmd: cmd.name, argv, case, out, meta }
        })
        .boxed()
}

// ---------------------------------------------------------------------------------------------
// Running a case.
// ---------------------------------------------------------------------------------------------

#[derive(Clone, Copy)]
enum Limiter {
    Prlimit,
    Shell,
}

struct Ctx {
    limiter: Limiter,
    cpu_secs: u64,
    wall: Duration,
    root: PathBuf,
}

struct Outcome {
    status: Option<ExitStatus>,
    timed_out: bool,
    stdout: Vec<u8>,
    stderr: Vec<u8>,
    /// The `-o` file after the run, if it is a regular file.
    out_file: Option<Vec<u8>>,
    out_file_len: u64,
}

impl Run {
    fn case_path(&self) -> &str {
        match &self.case {
            CaseSrc::File { name, .. } => name,
            CaseSrc::Dir => "casedir",
            CaseSrc::Missing => "missing.toml",
            CaseSrc::Name(n) => n,
            CaseSrc::Omitted => "case.toml",
        }
    }

    /// The arguments as they run, in the run directory (`{DIR}` is `.`).
    fn args(&self) -> Vec<String> {
        self.argv.iter().map(|a| a.replace("{CASE}", self.case_path()).replace("{DIR}", ".")).collect()
    }

    /// The `-o` path (relative to the run directory), when it names a file of ours.
    fn out_path(&self) -> Option<String> {
        match &self.out {
            Out::File { name, .. } => Some(format!("./{name}")),
            Out::CaseFile if matches!(self.case, CaseSrc::File { .. } | CaseSrc::Missing | CaseSrc::Omitted) => {
                Some(self.case_path().to_string())
            }
            _ => None,
        }
    }

    fn pre_existing(&self) -> Option<Vec<u8>> {
        match (&self.out, &self.case) {
            (Out::File { pre: true, .. }, _) => Some(SENTINEL.to_vec()),
            (Out::CaseFile, CaseSrc::File { content, .. }) => Some(content.bytes().to_vec()),
            _ => None,
        }
    }

    fn command_line(&self) -> String {
        let args: Vec<String> = self.args().iter().map(|a| sh_quote(a)).collect();
        format!("sweptwing {}", args.join(" "))
    }

    fn describe_files(&self) -> String {
        let mut s = match &self.case {
            CaseSrc::File { name, summary, .. } => format!("{name}: {summary}"),
            CaseSrc::Dir => "casedir: a directory".into(),
            CaseSrc::Missing => "missing.toml does not exist".into(),
            CaseSrc::Name(_) | CaseSrc::Omitted => "no case file".into(),
        };
        if let Out::File { name, pre: true } = &self.out {
            let _ = write!(s, "; {name} exists (sentinel)");
        }
        s
    }

    /// A shell script that recreates the files and runs the command under the same caps.
    fn script(&self, ctx: &Ctx, title: &str) -> String {
        let mut s = String::from("#!/bin/sh\n");
        let _ = writeln!(s, "# {title}");
        let _ = writeln!(s, "SWEPTWING=${{SWEPTWING:-{}}}", sh_quote(BIN));
        s.push_str("d=$(mktemp -d) && cd \"$d\" || exit 1\n");
        match &self.case {
            CaseSrc::File { name, content, .. } => {
                let _ = writeln!(s, "{} > {}", printf(content.bytes()), sh_quote(name));
            }
            CaseSrc::Dir => s.push_str("mkdir casedir\n"),
            _ => {}
        }
        if let Out::File { name, pre: true } = &self.out {
            let _ = writeln!(s, "{} > {}", printf(SENTINEL), sh_quote(name));
        }
        let args: Vec<String> = self.args().iter().map(|a| sh_quote(a)).collect();
        let _ = writeln!(s, "{} \"$SWEPTWING\" {} < /dev/null", limiter_prefix(ctx), args.join(" "));
        s.push_str("echo \"exit status $? in $d\"\n");
        s
    }

    fn repro(&self) -> String {
        let mut s = format!("  $ {}\n", self.command_line());
        match &self.case {
            CaseSrc::File { name, content: Content::Text(t), .. } if t.is_empty() => {
                let _ = writeln!(s, "  with {name} empty");
            }
            CaseSrc::File { name, content: Content::Text(t), .. } if t.len() <= 4096 => {
                let _ = writeln!(s, "  with {name}:");
                for line in t.lines() {
                    let _ = writeln!(s, "  | {line}");
                }
            }
            CaseSrc::File { name, content, summary } => {
                let _ = writeln!(s, "  with {name}: {summary}; as bytes: {}", printf(content.bytes()));
            }
            CaseSrc::Dir => s.push_str("  with casedir a directory\n"),
            CaseSrc::Missing => s.push_str("  with missing.toml absent\n"),
            CaseSrc::Name(_) | CaseSrc::Omitted => s.push_str("  with no case file\n"),
        }
        if let Out::File { name, pre: true } = &self.out {
            let _ = writeln!(s, "  and {name} existing with content {:?}", String::from_utf8_lossy(SENTINEL));
        }
        s
    }
}

impl Content {
    fn bytes(&self) -> &[u8] {
        match self {
            Content::Text(t) => t.as_bytes(),
            Content::Bytes(b) => b,
        }
    }
}

fn sh_quote(s: &str) -> String {
    if !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || "_./:=,+-@%".contains(c)) {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

/// `printf '...'` that writes exactly these bytes.
fn printf(bytes: &[u8]) -> String {
    let mut s = String::from("printf '");
    for &b in bytes {
        if b.is_ascii_alphanumeric() || b" .,:=_-[]{}#\"+".contains(&b) {
            s.push(b as char);
        } else {
            let _ = write!(s, "\\{b:03o}");
        }
    }
    s.push('\'');
    s
}

fn limiter_prefix(ctx: &Ctx) -> String {
    match ctx.limiter {
        Limiter::Prlimit => format!("prlimit --cpu={} --as={MEMORY_CAP} --fsize={FILE_CAP} --core=0 --", ctx.cpu_secs),
        Limiter::Shell => format!(
            "sh -c 'ulimit -t {}; ulimit -v {}; ulimit -f {}; ulimit -c 0; exec \"$@\"' sh",
            ctx.cpu_secs,
            MEMORY_CAP / 1024,
            FILE_CAP / 512
        ),
    }
}

fn limited(ctx: &Ctx, args: &[String]) -> Command {
    let mut c = match ctx.limiter {
        Limiter::Prlimit => {
            let mut c = Command::new("prlimit");
            c.arg(format!("--cpu={}", ctx.cpu_secs))
                .arg(format!("--as={MEMORY_CAP}"))
                .arg(format!("--fsize={FILE_CAP}"))
                .arg("--core=0")
                .arg("--")
                .arg(BIN);
            c
        }
        Limiter::Shell => {
            let mut c = Command::new("sh");
            c.arg("-c")
                .arg(format!(
                    "ulimit -t {}; ulimit -v {}; ulimit -f {}; ulimit -c 0; exec \"$@\"",
                    ctx.cpu_secs,
                    MEMORY_CAP / 1024,
                    FILE_CAP / 512
                ))
                .arg("sh")
                .arg(BIN);
            c
        }
    };
    c.args(args).env_remove("RUST_BACKTRACE").env_remove("RUST_LIB_BACKTRACE").env("LC_ALL", "C");
    c
}

/// Runs `args` in `dir` under the caps; stdout and stderr go to files beside `dir`.
fn spawn_capped(ctx: &Ctx, dir: &Path, args: &[String]) -> (Option<ExitStatus>, bool, Vec<u8>, Vec<u8>) {
    let (out_path, err_path) = (dir.with_extension("stdout"), dir.with_extension("stderr"));
    let stdout = std::fs::File::create(&out_path).expect("stdout capture file");
    let stderr = std::fs::File::create(&err_path).expect("stderr capture file");
    let mut child = limited(ctx, args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(stderr)
        .spawn()
        .expect("the binary starts");
    let start = Instant::now();
    let mut pause = Duration::from_millis(1);
    let (status, timed_out) = loop {
        match child.try_wait().expect("wait") {
            Some(s) => break (Some(s), false),
            None if start.elapsed() > ctx.wall => {
                let _ = child.kill();
                let _ = child.wait();
                break (None, true);
            }
            None => {
                std::thread::sleep(pause);
                pause = (pause * 2).min(Duration::from_millis(20));
            }
        }
    };
    let read = |p: &Path| std::fs::read(p).unwrap_or_default();
    let (o, e) = (read(&out_path), read(&err_path));
    let _ = std::fs::remove_file(&out_path);
    let _ = std::fs::remove_file(&err_path);
    (status, timed_out, o, e)
}

/// Runs a case in a fresh `dir`: writes its files, runs it, checks the properties.
fn evaluate(run: &Run, ctx: &Ctx, dir: &Path) -> (Outcome, Vec<Failure>) {
    let _ = std::fs::remove_dir_all(dir);
    std::fs::create_dir_all(dir).expect("run directory");
    match &run.case {
        CaseSrc::File { name, content, .. } => std::fs::write(dir.join(name), content.bytes()).expect("case file"),
        CaseSrc::Dir => std::fs::create_dir(dir.join("casedir")).expect("case directory"),
        _ => {}
    }
    if let (Out::File { name, pre: true }, _) = (&run.out, &run.case) {
        std::fs::write(dir.join(name), SENTINEL).expect("pre-existing output");
    }
    let (status, timed_out, stdout, stderr) = spawn_capped(ctx, dir, &run.args());
    let (out_file, out_file_len) = match run.out_path().map(|p| dir.join(p)) {
        Some(p) if p.is_file() => {
            let len = std::fs::metadata(&p).map(|m| m.len()).unwrap_or(0);
            let content = if len <= FILE_CAP { std::fs::read(&p).ok() } else { None };
            (content, len)
        }
        _ => (None, 0),
    };
    let outcome = Outcome { status, timed_out, stdout, stderr, out_file, out_file_len };
    let mut failures = check(run, &outcome);
    if failures.is_empty() {
        failures.extend(check_round_trip(run, &outcome, ctx, dir));
    }
    let _ = std::fs::remove_dir_all(dir);
    (outcome, failures)
}

// ---------------------------------------------------------------------------------------------
// The properties.
// ---------------------------------------------------------------------------------------------

#[derive(Clone, Debug)]
struct Failure {
    property: String,
    detail: String,
}

fn fail(property: impl Into<String>, detail: impl Into<String>) -> Failure {
    Failure { property: property.into(), detail: detail.into() }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Fmt {
    Table,
    Json,
    Csv,
    Toml,
}

fn last_value<'a>(args: &'a [String], flags: &[&str]) -> Option<&'a str> {
    let mut v = None;
    for (i, a) in args.iter().enumerate() {
        for f in flags {
            if a == f {
                v = args.get(i + 1).map(String::as_str);
            } else if let Some(rest) = a.strip_prefix(f).and_then(|r| r.strip_prefix('=')) {
                v = Some(rest);
            }
        }
    }
    v
}

fn has(args: &[String], flag: &str) -> bool {
    args.iter().any(|a| a == flag)
}

fn num_arg(args: &[String], flag: &str, default: f64) -> f64 {
    last_value(args, &[flag]).map_or(default, |s| s.parse().unwrap_or(f64::NAN))
}

/// The format the output should be in: `--format`, else the `-o` file's extension (README:
/// "a .csv or .json file name picks that format"), else the command's default.
fn expected_format(run: &Run, args: &[String]) -> Fmt {
    if run.cmd == "case show" {
        return Fmt::Toml;
    }
    match last_value(args, &["--format"]) {
        Some("json") => return Fmt::Json,
        Some("csv") => return Fmt::Csv,
        Some("table") => return Fmt::Table,
        _ => {}
    }
    match last_value(args, &["-o", "--output"]) {
        Some(p) if p.ends_with(".csv") => Fmt::Csv,
        Some(p) if p.ends_with(".json") => Fmt::Json,
        _ if run.cmd == "simulate" => Fmt::Csv,
        _ => Fmt::Table,
    }
}

/// The most rows the request can produce (infinite when it does not bound them).
fn row_bound(run: &Run, args: &[String]) -> f64 {
    let f = |flag, default| num_arg(args, flag, default);
    match run.cmd {
        "cases" => sweptwing_core::case::PRESETS.len() as f64,
        "flutter" | "lco" | "hb" => 1.0,
        "flutter-modes" => sweptwing_core::modes::MAX_MODES as f64,
        // The equilibria (at most one per region and seed) and one row per region.
        "equilibria" => (sweptwing_core::equilibria::MAX_EQUILIBRIA + sweptwing_core::equilibria::MAX_REGIONS) as f64,
        "flutter-sweep" if has(args, "--table2") => 4.0,
        "flutter-sweep" => {
            let spec = last_value(args, &["--sweep-deg"]).unwrap_or("0:60:1");
            let slopes = if last_value(args, &["--lift-slope"]).is_some() { 1.0 } else { 2.0 };
            let parts: Vec<&str> = spec.split(':').collect();
            let angles = match parts.as_slice() {
                [a, b, step] => match (a.trim().parse::<f64>(), b.trim().parse::<f64>(), step.trim().parse::<f64>()) {
                    (Ok(a), Ok(b), Ok(step)) if step > 0.0 && b >= a => ((b - a) / step + 1e-9).floor() + 1.0,
                    _ => 0.0,
                },
                [_] => spec.split(',').count() as f64,
                _ => 0.0,
            };
            angles * slopes
        }
        "vg" => {
            let spec = last_value(args, &["--speeds"]).unwrap_or("0.5:8:76");
            let n = spec.split(':').nth(2).and_then(|n| n.trim().parse::<f64>().ok()).unwrap_or(0.0);
            // Eight roots per speed for one mode of each, up to 4(4 + 4) with several.
            n * 4.0 * 2.0 * sweptwing_core::modes::MAX_MODES as f64
        }
        "simulate" => {
            let (dt, tau) = (f("--dt", 0.05), f("--tau-end", 1000.0));
            let every = last_value(args, &["--every"]).and_then(|s| s.parse::<u64>().ok()).unwrap_or(1) as f64;
            if dt > 0.0 && tau.is_finite() { (tau.max(0.0) / (dt * every)).floor() + 2.0 } else { f64::INFINITY }
        }
        "branch" => 2002.0,
        "jumps" => {
            let (to, step) = (f("--to", 3.0), f("--step", 0.01));
            4100.0 + 2.0 * (to / step).abs()
        }
        "bifurcation" => {
            let points = last_value(args, &["--points"]).and_then(|s| s.parse::<u64>().ok()).unwrap_or(100) as f64;
            let dirs = if last_value(args, &["--direction"]) == Some("both") { 2.0 } else { 1.0 };
            // The points of a speed are the pitch maxima of the collection run after the
            // measurement (DEFAULT_COLLECT_TAU, whatever --tau-end is; batched: the second half
            // of --tau-end): at most one per two steps of dτ = DEFAULT_DT (a maximum needs a
            // rise and a fall), and one point at rest.
            let tau = f("--tau-end", 10_000.0);
            let collect = sweptwing_core::sweep::DEFAULT_COLLECT_TAU.max(tau.max(0.0));
            let per_speed = collect / sweptwing_core::integrate::DEFAULT_DT / 2.0 + 1.0;
            if tau.is_finite() { points * dirs * per_speed } else { f64::INFINITY }
        }
        "atlas" => {
            // Param values times speeds, each A:B:STEP or a list.
            let count = |spec: &str| {
                let parts: Vec<f64> = spec.split(':').map(|p| p.trim().parse().unwrap_or(f64::NAN)).collect();
                match parts.as_slice() {
                    [a, b, step] if *step > 0.0 && b >= a => ((b - a) / step + 1e-9).floor() + 1.0,
                    _ => spec.split(',').count() as f64,
                }
            };
            let param = last_value(args, &["--param"]).unwrap_or("sweep_deg=0:60:1");
            let values = count(param.split_once('=').map_or(param, |(_, v)| v));
            values * count(last_value(args, &["--speed-ratio"]).unwrap_or("1:3:0.02"))
        }
        _ => f64::INFINITY,
    }
}

/// Killed by the CPU cap or by the wall-clock timeout.
const HANG: &str = "P1 hang or too slow: killed by the CPU cap or the wall-clock timeout";

fn signal_name(sig: i32) -> &'static str {
    match sig {
        6 => "SIGABRT",
        7 => "SIGBUS",
        9 => "SIGKILL",
        11 => "SIGSEGV",
        24 => "SIGXCPU",
        25 => "SIGXFSZ",
        _ => "signal",
    }
}

fn first_line(b: &[u8]) -> String {
    let s = String::from_utf8_lossy(b);
    let l = s.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
    if l.chars().count() > 300 { format!("{}...", l.chars().take(300).collect::<String>()) } else { l.to_string() }
}

/// A cell that spells a non-finite number.
fn non_finite(cell: &str) -> bool {
    let c = cell.trim().to_ascii_lowercase();
    let c = c.trim_start_matches(['+', '-']);
    c == "nan" || c == "inf" || c == "infinity"
}

fn find_non_finite(text: &str) -> Option<String> {
    text.lines()
        .find(|line| line.split(|c: char| c.is_whitespace() || ",:=[]{}()\"'".contains(c)).any(non_finite))
        .map(|l| l.chars().take(200).collect())
}

/// CSV cells, with double-quoted cells.
fn csv_cells(line: &str) -> Vec<String> {
    let (mut cells, mut cell, mut quoted, mut chars) = (Vec::new(), String::new(), false, line.chars().peekable());
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cell.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => cells.push(std::mem::take(&mut cell)),
            c => cell.push(c),
        }
    }
    cells.push(cell);
    cells
}

fn check(run: &Run, o: &Outcome) -> Vec<Failure> {
    let mut f = Vec::new();
    let args = run.args();
    let stderr = String::from_utf8_lossy(&o.stderr);
    // 1. Exit status.
    let code = match (o.timed_out, o.status) {
        (true, _) | (_, None) => {
            f.push(fail(HANG, "no exit within the wall-clock timeout"));
            return f;
        }
        (false, Some(s)) => {
            use std::os::unix::process::ExitStatusExt;
            if let Some(sig) = s.signal() {
                let what = match sig {
                    9 | 24 => HANG.to_string(),
                    25 => "P1 output beyond 50 MB: killed by the file-size cap".to_string(),
                    s => format!("P1 killed by {} ({s})", signal_name(s)),
                };
                f.push(fail(what, format!("signal {sig}; stderr: {}", first_line(&o.stderr))));
                return f;
            }
            s.code().unwrap_or(-1)
        }
    };
    match code {
        0 | 1 | 2 | 130 => {}
        101 => f.push(fail("P1 panic (exit 101)", first_line(&o.stderr))),
        c => f.push(fail(format!("P1 exit code {c}"), first_line(&o.stderr))),
    }
    // 2. Stderr.
    if stderr.contains("panicked") || stderr.contains("RUST_BACKTRACE") {
        f.push(fail("P2 panic message on stderr", first_line(&o.stderr)));
    }
    let lines = stderr.trim_end().lines().count();
    if code == 2 && lines != 1 {
        f.push(fail("P2 exit 2 without exactly one line on stderr", format!("{lines} lines: {stderr:?}")));
    }
    if code == 1 && stderr.trim().is_empty() {
        f.push(fail("P2 exit 1 without a reason on stderr", ""));
    }
    // 5. Bad input leaves the output file alone.
    if code == 2
        && let Some(path) = run.out_path()
    {
        match run.pre_existing() {
            Some(before) if o.out_file.as_deref() != Some(&before[..]) => f.push(fail(
                "P5 exit 2 changed the existing -o file",
                format!(
                    "{path} now holds {} bytes: {}",
                    o.out_file_len,
                    first_line(o.out_file.as_deref().unwrap_or(b""))
                ),
            )),
            None if o.out_file.is_some() => {
                f.push(fail("P5 exit 2 created the -o file", format!("{path} created with {} bytes", o.out_file_len)))
            }
            _ => {}
        }
    }
    // 3 and 4. The outputs.
    if o.out_file_len > FILE_CAP {
        f.push(fail("P4 output file over 50 MB", format!("{} bytes", o.out_file_len)));
    }
    // Output asked for somewhere other than stdout (a file of ours when `out_path` names it).
    let to_file = !matches!(run.out, Out::Stdout | Out::Dash);
    let mut outputs: Vec<(&str, &[u8])> = vec![("stdout", &o.stdout)];
    if let Some(b) = &o.out_file {
        // What the run wrote (a file left as it was is not output).
        if run.pre_existing().as_deref() != Some(&b[..]) {
            outputs.push(("-o file", b));
        }
    }
    for (what, bytes) in &outputs {
        if let Some(line) = find_non_finite(&String::from_utf8_lossy(bytes)) {
            f.push(fail("P3 non-finite number in the output", format!("{what}: {line}")));
        }
    }
    if code != 0 || run.meta {
        return f;
    }
    let result: &[u8] = if to_file {
        if !o.stdout.is_empty() {
            f.push(fail("P3 output on stdout despite -o FILE", first_line(&o.stdout)));
        }
        match (&o.out_file, run.out_path()) {
            (Some(b), _) => b,
            (None, Some(p)) => {
                f.push(fail("P3 exit 0 but no -o file", p));
                return f;
            }
            (None, None) => return f,
        }
    } else {
        &o.stdout
    };
    if result.is_empty() {
        f.push(fail("P3 exit 0 with empty output", ""));
        return f;
    }
    let text = String::from_utf8_lossy(result);
    let format = expected_format(run, &args);
    let bound = row_bound(run, &args);
    let rows = match format {
        Fmt::Json => match serde_json::from_str::<serde_json::Value>(&text) {
            Err(e) => {
                f.push(fail("P3 output is not JSON", format!("{e}; starts {:?}", first_line(result))));
                None
            }
            Ok(serde_json::Value::Array(a)) => Some(a.len() as f64),
            Ok(serde_json::Value::Object(_)) => Some(1.0),
            Ok(other) => {
                f.push(fail("P3 JSON is neither an array nor an object", first_line(other.to_string().as_bytes())));
                None
            }
        },
        Fmt::Csv => {
            let mut lines = text.lines();
            let width = lines.next().map_or(0, |h| csv_cells(h).len());
            let mut n = 0.0;
            for line in lines {
                n += 1.0;
                let cells = csv_cells(line);
                if cells.len() != width {
                    f.push(fail("P3 CSV row not as wide as the header", format!("{width} columns, row {line:?}")));
                    break;
                }
                if let Some(c) = cells.iter().find(|c| non_finite(c)) {
                    f.push(fail("P3 non-finite number in the output", format!("CSV cell {c:?}")));
                    break;
                }
            }
            Some(n)
        }
        Fmt::Table => Some((text.lines().count() as f64 - 25.0).max(0.0)),
        Fmt::Toml => None,
    };
    if let Some(rows) = rows
        && rows > bound
    {
        f.push(fail("P4 more rows than requested", format!("{rows} rows, at most {bound} asked for ({format:?})")));
    }
    f
}

/// 6. `case show` output reads back through `case show` to the same text.
fn check_round_trip(run: &Run, o: &Outcome, ctx: &Ctx, dir: &Path) -> Vec<Failure> {
    if run.cmd != "case show" || run.meta || o.status.and_then(|s| s.code()) != Some(0) {
        return vec![];
    }
    let shown = match (&run.out, &o.out_file) {
        (Out::Stdout | Out::Dash, _) => o.stdout.clone(),
        (_, Some(b)) => b.clone(),
        (_, None) => return vec![],
    };
    if std::fs::write(dir.join("shown.toml"), &shown).is_err() {
        return vec![];
    }
    let args: Vec<String> = ["case", "show", "shown.toml"].iter().map(|s| s.to_string()).collect();
    let (status, timed_out, stdout, stderr) = spawn_capped(ctx, dir, &args);
    if timed_out || status.and_then(|s| s.code()) != Some(0) {
        return vec![fail(
            "P6 case show output does not read back",
            format!("case show shown.toml: {status:?}: {}", first_line(&stderr)),
        )];
    }
    if stdout != shown {
        return vec![fail("P6 case show output is not a fixed point", first_line(&stdout))];
    }
    vec![]
}

// ---------------------------------------------------------------------------------------------
// The driver: cases in parallel, each from its own seed; distinct failures shrunk.
// ---------------------------------------------------------------------------------------------

fn env_num<T: std::str::FromStr>(name: &str, default: T) -> T {
    match std::env::var(name) {
        Ok(v) => v.trim().parse().unwrap_or_else(|_| panic!("{name}={v}: not a number")),
        Err(_) => default,
    }
}

fn seed_of(seed: u64, index: usize) -> [u8; 32] {
    // splitmix64 over (seed, index): each case has its own stream, whatever the thread count.
    let mut x = seed ^ (index as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    let mut out = [0u8; 32];
    for chunk in out.chunks_mut(8) {
        x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = x;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        chunk.copy_from_slice(&(z ^ (z >> 31)).to_le_bytes());
    }
    out
}

struct Found {
    index: usize,
    run: Run,
    failures: Vec<Failure>,
    status: String,
    stderr: String,
    script: PathBuf,
}

struct Shrunk {
    original: usize,
    run: Run,
    status: String,
    stderr: String,
    steps: usize,
}

fn status_text(o: &Outcome) -> String {
    use std::os::unix::process::ExitStatusExt;
    match (o.timed_out, o.status) {
        (true, _) | (_, None) => "timeout".into(),
        (_, Some(s)) => match (s.code(), s.signal()) {
            (Some(c), _) => format!("exit {c}"),
            (_, Some(sig)) => format!("signal {sig} ({})", signal_name(sig)),
            _ => format!("{s:?}"),
        },
    }
}

fn shrink(
    tree: &mut dyn ValueTree<Value = Run>,
    signature: &(String, String),
    ctx: &Ctx,
    dir: &Path,
    budget: Duration,
) -> (Run, String, String, usize) {
    let start = Instant::now();
    let mut best = tree.current();
    let (o, _) = evaluate(&best, ctx, dir);
    let (mut status, mut stderr) = (status_text(&o), first_line(&o.stderr));
    let mut steps = 0;
    if !tree.simplify() {
        return (best, status, stderr, steps);
    }
    while start.elapsed() < budget {
        let candidate = tree.current();
        let (o, failures) = evaluate(&candidate, ctx, dir);
        let same = candidate.cmd == signature.0 && failures.iter().any(|x| x.property == signature.1);
        let more = if same {
            best = candidate;
            status = status_text(&o);
            stderr = first_line(&o.stderr);
            steps += 1;
            tree.simplify()
        } else {
            tree.complicate()
        };
        if !more {
            break;
        }
    }
    (best, status, stderr, steps)
}

#[test]
fn the_cli_survives_hostile_input() {
    let cases: usize = env_num("SWEPTWING_PROP_CASES", 2000);
    let seed: u64 = match std::env::var("SWEPTWING_PROP_SEED") {
        Ok(v) => {
            let v = v.trim();
            v.strip_prefix("0x").map_or_else(|| v.parse(), |h| u64::from_str_radix(h, 16)).expect("SWEPTWING_PROP_SEED")
        }
        Err(_) => DEFAULT_SEED,
    };
    let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
    let threads: usize = env_num("SWEPTWING_PROP_THREADS", cores + 1).max(1);
    let shrink_budget = Duration::from_secs_f64(env_num("SWEPTWING_PROP_SHRINK_SECS", 10.0));
    let cpu_secs: u64 = env_num("SWEPTWING_PROP_CPU_SECS", 5);
    let only: Option<Vec<usize>> = std::env::var("SWEPTWING_PROP_ONLY")
        .ok()
        .map(|v| v.split(',').filter(|s| !s.trim().is_empty()).map(|s| s.trim().parse().expect("index")).collect());

    let limiter = match Command::new("prlimit").args(["--cpu=5", "--", "true"]).status() {
        Ok(s) if s.success() => Limiter::Prlimit,
        _ => Limiter::Shell,
    };
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sweptwing-prop");
    let failures_dir = root.join("failures");
    let _ = std::fs::remove_dir_all(&failures_dir);
    std::fs::create_dir_all(&failures_dir).expect("failures directory");
    let ctx = Ctx { limiter, cpu_secs, wall: Duration::from_secs(cpu_secs * 12), root };

    let indices: Vec<usize> = only.unwrap_or_else(|| (0..cases).collect());
    let next = AtomicUsize::new(0);
    let found: Mutex<Vec<Found>> = Mutex::new(Vec::new());
    let shrunk: Mutex<BTreeMap<(String, String), Option<Shrunk>>> = Mutex::new(BTreeMap::new());
    let log_path = std::env::var_os("SWEPTWING_PROP_LOG").map(PathBuf::from);
    let log_lines: Mutex<Vec<String>> = Mutex::new(Vec::new());
    let log = log_path.as_ref().map(|_| &log_lines);
    let capped_ms = AtomicUsize::new(0);
    let started = Instant::now();

    std::thread::scope(|scope| {
        for t in 0..threads {
            let (ctx, next, found, shrunk, indices, failures_dir) =
                (&ctx, &next, &found, &shrunk, &indices, &failures_dir);
            let (log, capped_ms) = (log, &capped_ms);
            scope.spawn(move || {
                let strategy = run_strategy();
                let dir = ctx.root.join(format!("run-{}-{t}", std::process::id()));
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&index) = indices.get(k) else { break };
                    let config = Config { failure_persistence: None, ..Config::default() };
                    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &seed_of(seed, index));
                    let mut runner = TestRunner::new_with_rng(config, rng);
                    let mut tree = strategy.new_tree(&mut runner).expect("a case");
                    let run = tree.current();
                    let t0 = Instant::now();
                    let (o, failures) = evaluate(&run, ctx, &dir);
                    if let Some(log) = log {
                        let line = format!(
                            "{index}\t{:.3}\t{}\t{}\t{}\t{}\n",
                            t0.elapsed().as_secs_f64(),
                            status_text(&o),
                            run.command_line(),
                            run.describe_files(),
                            first_line(&o.stderr)
                        );
                        log.lock().unwrap().push(line);
                    }
                    if failures.iter().any(|x| x.property == HANG) {
                        capped_ms.fetch_add(t0.elapsed().as_millis() as usize, Ordering::Relaxed);
                    }
                    if failures.is_empty() {
                        continue;
                    }
                    let title = format!(
                        "case {index} (SWEPTWING_PROP_SEED={seed:#x} SWEPTWING_PROP_ONLY={index}): {}",
                        failures.iter().map(|x| x.property.as_str()).collect::<Vec<_>>().join("; ")
                    );
                    let script = failures_dir.join(format!("case-{index:05}.sh"));
                    let _ = std::fs::write(&script, run.script(ctx, &title));
                    let signature = (run.cmd.to_string(), failures[0].property.clone());
                    let first = {
                        let mut s = shrunk.lock().unwrap();
                        let new = !s.contains_key(&signature);
                        s.entry(signature.clone()).or_insert(None);
                        new
                    };
                    found.lock().unwrap().push(Found {
                        index,
                        run: run.clone(),
                        failures: failures.clone(),
                        status: status_text(&o),
                        stderr: first_line(&o.stderr),
                        script,
                    });
                    if first && !shrink_budget.is_zero() {
                        let (small, status, stderr, steps) = shrink(&mut *tree, &signature, ctx, &dir, shrink_budget);
                        let s = Shrunk { original: index, run: small, status, stderr, steps };
                        shrunk.lock().unwrap().insert(signature, Some(s));
                    }
                }
                let _ = std::fs::remove_dir_all(&dir);
            });
        }
    });

    let elapsed = started.elapsed();
    if let Some(p) = &log_path {
        let mut lines = log_lines.into_inner().unwrap();
        lines.sort_by_key(|l| l.split('\t').next().and_then(|i| i.parse::<usize>().ok()));
        std::fs::write(p, lines.concat()).expect("SWEPTWING_PROP_LOG");
    }
    let mut found = found.into_inner().unwrap();
    found.sort_by_key(|f| f.index);
    let shrunk = shrunk.into_inner().unwrap();
    println!(
        "sweptwing property test: {} cases, seed {seed:#x}, {threads} threads, {:.1} s ({:.1} s of it in runs that hit a cap); \
         {} failing cases, {} distinct failures",
        indices.len(),
        elapsed.as_secs_f64(),
        capped_ms.load(Ordering::Relaxed) as f64 / 1000.0 / threads as f64,
        found.len(),
        shrunk.len()
    );
    if found.is_empty() {
        return;
    }
    let mut msg = String::new();
    let _ = writeln!(
        msg,
        "{} of {} cases broke a property (seed {seed:#x}; binary {BIN}; caps: {}).",
        found.len(),
        indices.len(),
        limiter_prefix(&ctx)
    );
    let _ = writeln!(
        msg,
        "Rerun one case: SWEPTWING_PROP_SEED={seed:#x} SWEPTWING_PROP_ONLY=I cargo test -p sweptwing-cli --release --test prop"
    );
    let _ = writeln!(msg, "Scripts that rerun each failing case: {}\n", failures_dir.display());
    let _ =
        writeln!(msg, "== {} distinct failures (command, property), each shrunk to a smallest case ==", shrunk.len());
    for ((cmd, property), s) in &shrunk {
        let count = found.iter().filter(|f| f.run.cmd == cmd && f.failures[0].property == *property).count();
        let _ = writeln!(msg, "\n[{cmd}] {property}  ({count} cases)");
        match s {
            Some(s) => {
                let _ = writeln!(
                    msg,
                    "  shrunk from case {} in {} steps -> {}; stderr: {}",
                    s.original, s.steps, s.status, s.stderr
                );
                msg.push_str(&s.run.repro());
            }
            None => {
                if let Some(f) = found.iter().find(|f| f.run.cmd == cmd && f.failures[0].property == *property) {
                    let _ = writeln!(msg, "  case {} -> {}; stderr: {}", f.index, f.status, f.stderr);
                    msg.push_str(&f.run.repro());
                }
            }
        }
    }
    let _ = writeln!(msg, "\n== every failing case ==");
    for f in &found {
        let props: Vec<String> = f.failures.iter().map(|x| format!("{} ({})", x.property, x.detail)).collect();
        let _ = writeln!(
            msg,
            "case {}: {} -> {}; stderr: {}\n  {}\n  files: {}\n  script: {}",
            f.index,
            f.run.command_line(),
            f.status,
            f.stderr,
            props.join("; "),
            f.run.describe_files(),
            f.script.display()
        );
    }
    let _ = std::fs::write(failures_dir.join("SUMMARY.txt"), &msg);
    panic!("{msg}");
}
