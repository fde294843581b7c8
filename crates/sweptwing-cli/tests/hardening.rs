//! The command line against hostile use: full disks, closed pipes, Ctrl-C, bad input next to
//! existing files, and values too large to echo.

use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_sweptwing");

/// Seconds from SIGINT to exit that tell "stopped" from "kept going": a hang detector, not a
/// speed test (a stop is polled every 1024 steps and between sweep points; on a loaded shared
/// machine one point of a sweep can still take seconds to finish).
const PROMPT: f64 = 10.0;

fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).stdin(Stdio::null()).output().expect("the binary runs")
}

/// A path in a temporary directory of its own, removed with everything in it when the value
/// drops (the runs write outputs of tens of megabytes).
struct Scratch {
    _dir: tempfile::TempDir,
    path: PathBuf,
}

impl std::ops::Deref for Scratch {
    type Target = PathBuf;
    fn deref(&self) -> &PathBuf {
        &self.path
    }
}

impl AsRef<std::path::Path> for Scratch {
    fn as_ref(&self) -> &std::path::Path {
        &self.path
    }
}

fn temp(name: &str) -> Scratch {
    let dir = tempfile::Builder::new().prefix("sweptwing-hardening-").tempdir().unwrap();
    let path = dir.path().join(name);
    Scratch { _dir: dir, path }
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Sends SIGINT after `after`, then waits; returns the output and the seconds from the signal to
/// the exit.
fn interrupt(mut child: Child, after: Duration) -> (Output, f64) {
    std::thread::sleep(after);
    let pid = child.id().to_string();
    let t = Instant::now();
    Command::new("kill").args(["-INT", &pid]).status().expect("kill runs");
    let deadline = Instant::now() + Duration::from_secs(20);
    while child.try_wait().unwrap().is_none() {
        if Instant::now() > deadline {
            child.kill().unwrap();
            panic!("still running 20 s after SIGINT");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let secs = t.elapsed().as_secs_f64();
    (child.wait_with_output().unwrap(), secs)
}

fn spawn(args: &[&str]) -> Child {
    Command::new(BIN).args(args).stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap()
}

/// A CSV file of whole rows: a header and lines of as many fields, each ending in a newline.
fn assert_whole_csv(path: &PathBuf, columns: usize) -> usize {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.is_empty() || text.ends_with('\n'), "{path:?} ends inside a row");
    let mut lines = text.lines();
    let header = lines.next().expect("a header");
    assert_eq!(header.split(',').count(), columns, "{header}");
    let mut n = 0;
    for l in lines {
        assert_eq!(l.split(',').count(), columns, "a cut row: {l}");
        n += 1;
    }
    n
}

#[test]
fn a_full_disk_is_exit_1_for_every_command() {
    let devfull = || std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    for args in [
        &["cases"][..],
        &["case", "show", "lee-1997"],
        &["flutter"],
        &["flutter-sweep", "--sweep-deg", "0:10:10"],
        &["vg", "--speeds", "1:2:3"],
        &["lco", "--case", "lee-1997", "--speed-ratio", "1.5", "--tau-end", "200"],
        &["hb", "--case", "lee-1997", "--speed-ratio", "1.5", "--harmonics", "3"],
        &["simulate", "--case", "lee-1997", "--speed-ratio", "1.5", "--tau-end", "50"],
        &["simulate", "--case", "lee-1997", "--speed-ratio", "1.5", "--tau-end", "50", "--format", "json"],
        &["bifurcation", "--case", "lee-1997", "--from", "1.2", "--to", "1.3", "--points", "2", "--tau-end", "300"],
    ] {
        let o = Command::new(BIN).args(args).stdin(Stdio::null()).stdout(devfull()).output().unwrap();
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains("No space left"), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    }
}

#[test]
fn a_closed_pipe_stays_quiet() {
    let mut child = spawn(&["simulate", "--case", "lee-1997", "--speed-ratio", "1.5", "--tau-end", "100000"]);
    let mut reader = BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    reader.read_line(&mut line).unwrap();
    assert!(line.starts_with("tau,"));
    drop(reader);
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).is_empty(), "{}", stderr(&o));
}

#[test]
fn bad_input_leaves_an_existing_output_file_alone() {
    let file = temp("existing.csv");
    for args in [
        vec!["simulate", "--case", "lee-1997", "--speed-ratio", "1.5", "--tau-end", "NaN"],
        vec!["simulate", "--case", "lee-1997", "--speed-ratio", "1.5", "--dt", "-0.05"],
        vec!["flutter", "--max-speed", "-1"],
        vec!["lco", "--case", "lee-1997", "--speed-ratio", "0"],
        vec!["vg", "--speeds", "0:5:3"],
    ] {
        std::fs::write(&file, "keep me\n").unwrap();
        let mut a = args.clone();
        a.extend(["-o", file.to_str().unwrap()]);
        let o = run(&a);
        assert_eq!(o.status.code(), Some(2), "{a:?}: {}", stderr(&o));
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep me\n", "{a:?}");
    }
}

#[test]
fn an_output_file_named_json_gets_json() {
    let file = temp("history.json");
    let o = run(&[
        "simulate",
        "--case",
        "lee-1997",
        "--speed-ratio",
        "1.5",
        "--tau-end",
        "1",
        "-o",
        file.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 21);
    assert_eq!(rows[20]["tau"].as_f64().unwrap(), 1.0);
}

#[test]
fn ctrl_c_stops_a_long_bifurcation_and_keeps_the_speeds_done() {
    for batched in [false, true] {
        let file = temp(&format!("bif-{batched}.csv"));
        let mut args = vec!["bifurcation", "--case", "lee-1997", "--from", "1", "--to", "1.2", "--points", "3"];
        args.extend(["--tau-end", "1e8", "-o", file.to_str().unwrap()]);
        if batched {
            args.extend(["--direction", "from-rest", "--batched"]);
        }
        let (o, secs) = interrupt(spawn(&args), Duration::from_millis(800));
        assert_eq!(o.status.code(), Some(130), "{args:?}: {}", stderr(&o));
        assert!(secs < PROMPT, "{args:?}: {secs} s from SIGINT to exit");
        assert_whole_csv(&file, <sweptwing_core::ops::BifurcationRecord as sweptwing_core::ops::Record>::COLUMNS.len());
    }
}

#[test]
fn ctrl_c_stops_a_long_simulation_on_a_whole_row() {
    let file = temp("long.csv");
    let args = [
        "simulate",
        "--case",
        "lee-1997",
        "--speed-ratio",
        "1.5",
        "--tau-end",
        "1e7",
        "--every",
        "100",
        "--no-decay-stop",
        "-o",
        file.to_str().unwrap(),
    ];
    let (o, secs) = interrupt(spawn(&args), Duration::from_millis(800));
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(secs < PROMPT, "{secs} s from SIGINT to exit");
    assert!(assert_whole_csv(&file, sweptwing_core::ops::STATE_COLUMNS.len()) > 100);
}

#[test]
fn ctrl_c_stops_a_flutter_sweep_and_keeps_the_rows_done() {
    let file = temp("sweep.csv");
    let args = ["flutter-sweep", "--sweep-deg", "0:60:0.0005", "-o", file.to_str().unwrap()];
    let (o, secs) = interrupt(spawn(&args), Duration::from_millis(800));
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(secs < PROMPT, "{secs} s from SIGINT to exit");
    use sweptwing_core::ops::Record;
    let rows = assert_whole_csv(&file, sweptwing_core::ops::FlutterSweepRecord::COLUMNS.len());
    assert!(rows > 0 && rows < 2 * 120_001, "{rows} rows");
}

#[test]
fn ctrl_c_stops_reproduce() {
    let dir = temp("reproduce-interrupted");
    let args = ["reproduce", "--out", dir.to_str().unwrap()];
    // The whole run takes well under a second on a fast build: interrupt it once its first file
    // (Table 2) is written, with the figures still to come, rather than after a fixed delay.
    let child = spawn(&args);
    let deadline = Instant::now() + Duration::from_secs(20);
    while !dir.join("table2.csv").exists() {
        assert!(Instant::now() < deadline, "no table2.csv after 20 s");
        std::thread::sleep(Duration::from_millis(1));
    }
    let (o, secs) = interrupt(child, Duration::ZERO);
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(secs < PROMPT, "{secs} s from SIGINT to exit");
}

#[test]
fn runs_that_would_take_unbounded_steps_name_the_cap() {
    let o =
        run(&["bifurcation", "--case", "lee-1997", "--from", "1", "--to", "1.2", "--points", "3", "--tau-end", "1e15"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("steps") && stderr(&o).contains("cap"), "{}", stderr(&o));
    let o = run(&["simulate", "--case", "lee-1997", "--speed-ratio", "1.5", "--tau-end", "1e15", "-o", "/dev/null"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--max-steps"), "{}", stderr(&o));
    let o = run(&["simulate", "--case", "lee-1997", "--speed-ratio", "1.5", "--tau-end", "1e6", "-o", "/dev/null"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--max-rows"), "{}", stderr(&o));
}

#[test]
fn messages_name_the_option_and_stay_short() {
    let one_line = |args: &[&str], needle: &str| {
        let o = run(args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(err.len() < 400, "{args:?}: {} characters", err.len());
    };
    one_line(&["lco", "--case", "lee-1997", "--speed-ratio", "1.5", "--dt", "-0.05"], "--dt = -0.05");
    one_line(&["vg", "--speeds", "0.1:8:1000000000"], "cap");
    one_line(&["flutter", "--sweep-deg", "1e308"], "1e308");
    let huge = "9".repeat(100_000);
    one_line(&["flutter", "--lift-slope", &huge], "--lift-slope");
    one_line(&["flutter", "--max-speed", &huge], "--max-speed");
    one_line(&["flutter", "--case", &huge], "characters");
}

#[test]
fn a_flutter_sweep_keeps_every_angle() {
    let o = run(&["flutter-sweep", "--sweep-deg=-60:60:10", "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 2 * 13);
    let not_found = rows.iter().filter(|r| r["kind"] == "not-found").count();
    assert!(not_found > 0 && stderr(&o).matches("warning:").count() == not_found, "{}", stderr(&o));
    assert!(rows.iter().filter(|r| r["kind"] == "not-found").all(|r| r["speed"].is_null()));
}

#[test]
fn ctrl_c_stops_jumps_and_keeps_a_valid_file() {
    let file = temp("jumps.csv");
    let args = ["jumps", "--case", "lee-1997", "--to", "3", "--step", "0.002", "-o", file.to_str().unwrap()];
    let (o, secs) = interrupt(spawn(&args), Duration::from_millis(1500));
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(secs < PROMPT, "{secs} s from SIGINT to exit");
    // Interrupted before the sweeps end there is no result to keep: no half-written file.
    assert!(!file.exists() || std::fs::read_to_string(&file).unwrap().ends_with('\n'));
}

#[test]
fn endless_inputs_and_speeds_beyond_the_model_are_refused() {
    let refused = |args: &[&str], needle: &str| {
        let o = run(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
    };
    refused(&["flutter", "--case", "/dev/zero"], "1 MiB");
    refused(&["lco", "--speed", "1e308"], "--speed = 1e308");
    refused(&["lco", "--speed-ratio", "1e300"], "--speed-ratio");
    refused(&["simulate", "--case", "lee-1997", "--speed-ratio", "1.5", "--dt", "1e-12", "-o", "/dev/null"], "steps");
    refused(&["lco", "--case", "lee-1997", "--speed-ratio", "1.5", "--dt", "10"], "--dt");
}

#[test]
fn numerical_trouble_is_said_not_dressed_as_physics() {
    let stiff = temp("stiff-cubic.toml");
    std::fs::write(&stiff, "[springs]\ngamma_alpha = 1e9\n").unwrap();
    let o = run(&["lco", "--case", stiff.to_str().unwrap(), "--speed-ratio", "1.3"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("numerical instability") && stderr(&o).contains("--dt below"), "{}", stderr(&o));
    let o =
        run(&["lco", "--case", stiff.to_str().unwrap(), "--speed-ratio", "1.3", "--dt", "0.002", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["kind"], "lco");
    let o = run(&["hb", "--speed-ratio", "1000"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("equilibrium"), "{}", stderr(&o));
}

#[test]
fn ctrl_c_stops_an_atlas_with_stability_and_keeps_whole_rows() {
    let file = temp("atlas-stability.csv");
    let args = [
        "atlas",
        "--param",
        "sweep_deg=0:60:0.5",
        "--speed-ratio",
        "1.1:3:0.01",
        "--stability",
        "-o",
        file.to_str().unwrap(),
    ];
    let (o, secs) = interrupt(spawn(&args), Duration::from_millis(800));
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(secs < PROMPT, "{secs} s from SIGINT to exit");
    // The motion's columns and the three of the balanced orbit, as the schema states them.
    let rows = assert_whole_csv(&file, sweptwing_core::ops::atlas_columns_for("wing.sweep_deg", true).len());
    assert!(rows < 121 * 191, "{rows} rows");
}
