//! The command line as users meet it: outputs, exit codes and one-line errors.

use std::process::{Command, Output};

fn sweptwing(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sweptwing")).args(args).output().expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

/// Exit code 2 and exactly one line on stderr that contains `needle`, no panic or backtrace.
fn assert_bad_input(args: &[&str], needle: &str) {
    let o = sweptwing(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err}");
    assert!(!err.contains("panicked") && !err.contains("RUST_BACKTRACE"), "{err}");
}

#[test]
fn cases_lists_the_presets() {
    let o = sweptwing(&["cases"]);
    assert!(o.status.success());
    let s = stdout(&o);
    assert!(s.contains("eken-kaya-2015") && s.contains("lee-1997"));
}

#[test]
fn case_show_prints_complete_toml_that_reads_back() {
    let o = sweptwing(&["case", "show", "lee-1997"]);
    assert!(o.status.success());
    let toml = stdout(&o);
    for key in [
        "[section]",
        "mu = 100.0",
        "[springs]",
        "gamma_alpha = 80.0",
        "[wing]",
        "modes = \"section\"",
        "[aero]",
        "lift_slope = \"2pi\"",
        "[aero.wagner]",
        "[reference]",
        "[initial]",
    ] {
        assert!(toml.contains(key), "missing {key}:\n{toml}");
    }
    let dir = std::env::temp_dir().join(format!("sweptwing-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("lee.toml");
    std::fs::write(&path, &toml).unwrap();
    let o = sweptwing(&["flutter", "--case", path.to_str().unwrap(), "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!((v["speed"].as_f64().unwrap() - 6.285092).abs() < 2e-6);
}

#[test]
fn flutter_json_has_the_documented_keys() {
    let o = sweptwing(&[
        "flutter",
        "--case",
        "eken-kaya-2015",
        "--sweep-deg",
        "30",
        "--lift-slope",
        "2pi",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    for key in ["speed", "speed_normal", "frequency_ratio", "kind", "velocity_m_s"] {
        assert!(v.get(key).is_some(), "missing {key} in {v}");
    }
    assert_eq!(v["kind"], "flutter");
    let (u, un) = (v["speed"].as_f64().unwrap(), v["speed_normal"].as_f64().unwrap());
    assert!((un - u * 30f64.to_radians().cos()).abs() < 1e-12);
    assert!((v["velocity_m_s"].as_f64().unwrap() - 96.02).abs() < 0.01);
    // No reference: velocity is null.
    let o = sweptwing(&["flutter", "--case", "lee-1997", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(v["velocity_m_s"].is_null());
}

#[test]
fn flutter_sweep_gives_both_lift_slopes_per_angle() {
    let o = sweptwing(&["flutter-sweep", "--sweep-deg", "0:60:15", "--format", "csv"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    let lines: Vec<&str> = s.lines().collect();
    assert!(lines[0].starts_with("sweep_deg,lift_slope,"));
    assert_eq!(lines.len(), 1 + 5 * 2);
    assert!(lines[1].starts_with("0.0,2pi,") && lines[2].starts_with("0.0,3d,"));
}

#[test]
fn table2_beside_the_paper() {
    let o = sweptwing(&["flutter-sweep", "--table2", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 4);
    for r in rows {
        assert!(r["diff_2pi_pct"].as_f64().unwrap().abs() < 3.0);
        assert!(r["diff_3d_pct"].as_f64().unwrap().abs() < 3.0);
    }
    assert!(rows[0]["diff_2pi_pct"].as_f64().unwrap().abs() < 0.01);
}

#[test]
fn vg_rows_per_root() {
    let o = sweptwing(&["vg", "--case", "lee-1997", "--speeds", "1:7:4", "--format", "csv"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o).lines().count(), 1 + 4 * 8);
}

#[test]
fn bad_input_exits_2_with_one_line() {
    assert_bad_input(&["flutter", "--case", "no-such-case"], "no-such-case");
    assert_bad_input(&["flutter", "--lift-slope", "4d"], "--lift-slope");
    assert_bad_input(&["flutter", "--sweep-deg", "90"], "wing.sweep_deg");
    assert_bad_input(&["flutter-sweep", "--sweep-deg", "60:0:1"], "--sweep-deg");
    assert_bad_input(&["flutter-sweep", "--case", "lee-1997", "--table2"], "b_omega_alpha");
    assert_bad_input(&["vg", "--speeds", "0:5:3"], "--speeds");

    let dir = std::env::temp_dir().join(format!("sweptwing-cli-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad_value = dir.join("bad-value.toml");
    std::fs::write(&bad_value, "[section]\nmu = -3\n").unwrap();
    assert_bad_input(&["flutter", "--case", bad_value.to_str().unwrap()], "section.mu");
    let bad_key = dir.join("bad-key.toml");
    std::fs::write(&bad_key, "[wing]\nsweep = 30\n").unwrap();
    assert_bad_input(&["flutter", "--case", bad_key.to_str().unwrap()], "bad-key.toml:2");
    let bad_syntax = dir.join("bad-syntax.toml");
    std::fs::write(&bad_syntax, "[section\nmu = 3\n").unwrap();
    assert_bad_input(&["flutter", "--case", bad_syntax.to_str().unwrap()], "bad-syntax.toml:1");

    // Dimensional tables: a missing key, a negative stiffness, an elastic axis outside the
    // chord, a key the table determines given beside it.
    let goland = stdout(&sweptwing(&["case", "show", "goland"]));
    let dimensional = [
        (goland.replace("gj_n_m2 = 990000.0\n", ""), "wing.dimensional.gj_n_m2"),
        (goland.replace("ei_n_m2 = 9770000.0", "ei_n_m2 = -1.0"), "wing.dimensional.ei_n_m2"),
        (
            goland.replace("elastic_axis = 0.33", "elastic_axis = -0.1"),
            "wing.dimensional.elastic_axis = -0.1: outside the chord",
        ),
        (goland.replace("[section]\n", "[section]\nmu = 11\n"), "section.mu: determined by [wing.dimensional]"),
    ];
    for (i, (text, needle)) in dimensional.iter().enumerate() {
        assert_ne!(text, &goland, "{needle}");
        let path = dir.join(format!("bad-dimensional-{i}.toml"));
        std::fs::write(&path, text).unwrap();
        assert_bad_input(&["flutter", "--case", path.to_str().unwrap()], needle);
    }
    assert_bad_input(&["atlas", "--param", "gj_n_m2=1e6", "--speed-ratio", "1"], "needs [wing.dimensional]");
}

/// `case show goland --derived`: the TOML, then every derived quantity; its JSON values agree
/// with the flutter command's frequency columns (ω = ratio · ω_α, f = ω/2π).
#[test]
fn case_show_derived_and_frequencies_in_rad_s_and_hz() {
    let o = sweptwing(&["case", "show", "goland", "--derived"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(s.starts_with("[section]") && s.contains("[wing.dimensional]"), "{s}");
    for q in [
        "mu",
        "r_alpha",
        "omega_ratio",
        "span_ratio",
        "semichord_m",
        "omega_h_hz",
        "omega_alpha_rad_s",
        "b_omega_alpha",
    ] {
        assert!(s.lines().any(|l| l.trim_start().starts_with(&format!("{q} "))), "{q}: {s}");
    }
    let o = sweptwing(&["case", "show", "goland", "--derived", "--format", "json"]);
    let rows: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let value =
        |q: &str| rows.as_array().unwrap().iter().find(|r| r["quantity"] == q).unwrap()["value"].as_f64().unwrap();
    let omega_alpha = value("omega_alpha_rad_s");
    assert!((value("omega_alpha_hz") - omega_alpha / (2.0 * std::f64::consts::PI)).abs() < 1e-12 * omega_alpha);
    let o = sweptwing(&["flutter", "--case", "goland", "--format", "json"]);
    let f: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let ratio = f["frequency_ratio"].as_f64().unwrap();
    assert!((f["frequency_rad_s"].as_f64().unwrap() - ratio * omega_alpha).abs() < 1e-9 * omega_alpha);
    assert!((f["velocity_m_s"].as_f64().unwrap() - f["speed"].as_f64().unwrap() * value("b_omega_alpha")).abs() < 1e-9);
    // Without a table: no dimensional reference, and null frequencies.
    let s = stdout(&sweptwing(&["case", "show", "eken-kaya-2015", "--derived"]));
    assert!(s.contains("no dimensional reference"), "{s}");
    let f: serde_json::Value =
        serde_json::from_str(&stdout(&sweptwing(&["flutter", "--case", "lee-1997", "--format", "json"]))).unwrap();
    assert!(f["frequency_rad_s"].is_null() && f["frequency_hz"].is_null());
}

#[test]
fn simulate_writes_tau_and_the_eight_states() {
    let o = sweptwing(&["simulate", "--case", "lee-1997", "--speed-ratio", "1.5", "--tau-end", "10", "--every", "20"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    let lines: Vec<&str> = s.lines().collect();
    assert_eq!(lines[0], "tau,xi,xi_rate,theta,theta_rate,w1,w2,w3,w4,tip_twist_deg,tip_deflection");
    // τ = 0, 1, ..., 10 with dτ = 0.05 and every 20th step.
    assert_eq!(lines.len(), 1 + 11);
    assert!(lines[11].starts_with("10,"));
    assert!(lines[1].starts_with("0,0,0,0.017453292519943295,"));
    // One mode of each with φ_α(1) = 1: the tip twist is θ in degrees.
    for line in &lines[1..] {
        let v: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        assert!((v[9] - v[3].to_degrees()).abs() < 1e-12 * (1.0 + v[9].abs()), "{line}");
    }
}

#[test]
fn lco_json_has_the_documented_keys() {
    let o = sweptwing(&["lco", "--case", "lee-1997", "--speed-ratio", "1.5", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    for key in ["kind", "amplitude_deg", "mean_deg", "plunge_amplitude", "frequency_ratio", "period_k", "tau_end"] {
        assert!(v.get(key).is_some(), "missing {key} in {v}");
    }
    assert_eq!(v["kind"], "lco");
    assert!((v["amplitude_deg"].as_f64().unwrap() / 8.1357 - 1.0).abs() < 1e-3);
    assert_eq!(v["period_k"], 1);
    assert!(v.get("lyapunov").is_none(), "only with --lyapunov");
    let o = sweptwing(&["lco", "--case", "lee-1997", "--speed-ratio", "1.5", "--lyapunov", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(v["lyapunov"].as_f64().unwrap().abs() < 1e-3, "zero on a limit cycle: {v}");
}

/// `lco` with several modes runs, and its tip twist is the sum over the torsion modes; for one
/// mode of each (φ_α(1) = 1) it is the pitch amplitude itself.
#[test]
fn lco_with_several_modes_and_the_tip_columns() {
    let json = |args: &[&str]| -> serde_json::Value {
        let o = sweptwing(&[args, &["--format", "json"]].concat());
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        serde_json::from_str(&stdout(&o)).unwrap()
    };
    let one = json(&["lco", "--case", "eken-kaya-2015", "--speed-ratio", "1.2"]);
    assert_eq!(one["kind"], "lco");
    let (amp, tip) = (one["amplitude_deg"].as_f64().unwrap(), one["tip_twist_deg"].as_f64().unwrap());
    assert!((tip / amp - 1.0).abs() < 1e-6, "1+1: tip twist {tip} vs amplitude {amp}");
    assert!(one["tip_deflection"].as_f64().unwrap() > 0.0);
    let two = json(&["lco", "--case", "eken-kaya-2015", "--modes", "2+2", "--speed-ratio", "1.2"]);
    assert_eq!(two["kind"], "lco", "{two}");
    assert_eq!(two["period_k"], 1);
    let tip2 = two["tip_twist_deg"].as_f64().unwrap();
    assert!(tip2.is_finite() && tip2 > 0.0, "{two}");
    assert!((two["speed_ratio"].as_f64().unwrap() - 1.2).abs() < 1e-12);
    // The simulate rows carry the tip columns too.
    let o = sweptwing(&[
        "simulate",
        "--case",
        "eken-kaya-2015",
        "--modes",
        "2+2",
        "--speed-ratio",
        "1.2",
        "--tau-end",
        "5",
        "--format",
        "csv",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let header = out.lines().next().unwrap();
    assert!(header.ends_with(",w4,tip_twist_deg,tip_deflection"), "{header}");
}

/// The maps with several modes: `atlas --modes 2+2` is `lco --modes 2+2` at its point, and a
/// batched `bifurcation --modes 2+2` notes (above its table) that its speeds ran one by one.
#[test]
fn atlas_and_bifurcation_with_several_modes() {
    let run = |args: &[&str]| {
        let o = sweptwing(args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        o
    };
    let base = ["--case", "eken-kaya-2015", "--modes", "2+2", "--format", "json"];
    let atlas = run(&[&["atlas", "--param", "sweep_deg=60", "--speed-ratio", "1.2"], &base[..]].concat());
    let atlas: serde_json::Value = serde_json::from_str(&stdout(&atlas)).unwrap();
    let lco = run(&[&["lco", "--sweep-deg", "60", "--speed-ratio", "1.2"], &base[..]].concat());
    let lco: serde_json::Value = serde_json::from_str(&stdout(&lco)).unwrap();
    for key in ["kind", "amplitude_deg", "mean_deg", "frequency_ratio", "period_k", "speed"] {
        assert_eq!(atlas[0][key], lco[key], "{key}: atlas {atlas}, lco {lco}");
    }
    let args = ["bifurcation", "--from", "1.1", "--to", "1.2", "--points", "2", "--direction", "from-rest"];
    let batched = [&args[..], &["--batched", "--tau-end", "4000"], &base[..4]].concat();
    let table = stdout(&run(&batched));
    assert!(table.starts_with("several modes: each speed ran on its own RK4"), "{table}");
    let rows: serde_json::Value = serde_json::from_str(&stdout(&run(&[&batched[..], &base[4..]].concat()))).unwrap();
    assert_eq!(rows.as_array().unwrap().len(), 2, "one point per speed, settled: {rows}");
    assert!(rows.as_array().unwrap().iter().all(|r| r["kind"] == "lco"), "{rows}");
    let settled = stdout(&run(&[&args[..], &base[..4]].concat()));
    assert!(!settled.contains("RK4"), "{settled}");
}

#[test]
fn time_domain_bad_input_exits_2() {
    assert_bad_input(&["simulate", "--case", "lee-1997"], "--speed");
    assert_bad_input(&["simulate", "--case", "lee-1997", "--speed", "3", "--speed-ratio", "2"], "cannot be used");
    assert_bad_input(&["simulate", "--case", "lee-1997", "--speed", "-3"], "speed");
    assert_bad_input(&["simulate", "--case", "lee-1997", "--speed", "3", "--dt", "0"], "dt");
    assert_bad_input(&["lco", "--case", "lee-1997", "--speed-ratio", "0"], "--speed-ratio");
    assert_bad_input(&["simulate", "--case", "lee-1997", "--speed", "3", "--every", "0"], "every");
}

#[test]
fn hb_json_has_the_lco_keys_plus_harmonics_and_stability() {
    let o = sweptwing(&["hb", "--case", "lee-1997", "--speed-ratio", "1.5", "--harmonics", "9", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    for key in [
        "kind",
        "amplitude_deg",
        "mean_deg",
        "plunge_amplitude",
        "frequency_ratio",
        "period_k",
        "tau_end",
        "harmonics",
        "residual",
        "stable",
    ] {
        assert!(v.get(key).is_some(), "missing {key} in {v}");
    }
    // MODEL.md §6: harmonic balance up to the 9th harmonic, 8.1353° and 0.69199.
    assert!((v["amplitude_deg"].as_f64().unwrap() - 8.1353).abs() < 1e-4);
    assert!((v["frequency_ratio"].as_f64().unwrap() - 0.69199).abs() < 1e-5);
    assert_eq!(v["stable"], true);
}

#[test]
fn branch_writes_csv_by_extension_and_labels_the_branch_point() {
    let dir = std::env::temp_dir().join(format!("sweptwing-cli-branch-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("branch.csv");
    let o = sweptwing(&[
        "branch",
        "--sweep-deg",
        "60",
        "--all-harmonics",
        "--harmonics",
        "7",
        "--to",
        "1.8",
        "-o",
        path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(&path).unwrap();
    let mut lines = csv.lines();
    assert!(
        lines.next().unwrap().starts_with("speed_ratio,speed,velocity_m_s,frequency_rad_s,frequency_hz,amplitude_deg,")
    );
    let rows: Vec<&str> = lines.collect();
    assert!(rows[0].contains(",hopf,"));
    assert_eq!(rows.iter().filter(|r| r.contains(",branch-point,")).count(), 1, "{csv}");
}

/// `branch --from`: the freeplay branch (no Hopf start) from 0.85 U_L down through its fold to
/// the grazing of the gap's edge, which the note names; without `--from` a typed refusal.
#[test]
fn branch_from_a_speed_follows_the_freeplay_branch_to_grazing() {
    let args = ["branch", "--case", "lee-1997-freeplay", "--from", "0.85", "--to", "0.02", "--harmonics", "15"];
    let o = sweptwing(&[&args[..], &["--format", "csv"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = stdout(&o);
    assert!(csv.lines().next().unwrap().starts_with("speed_ratio,"));
    assert_eq!(csv.lines().filter(|r| r.contains(",fold,")).count(), 1, "{csv}");
    let table = stdout(&sweptwing(&args));
    assert!(table.contains("grazes the edge of the gap"), "{table}");
    assert_bad_input(&["branch", "--case", "lee-1997-freeplay"], "piecewise-linear");
    assert_bad_input(&["branch", "--case", "lee-1997-freeplay", "--from", "nan"], "from");
}

#[test]
fn jumps_lists_events() {
    let o = sweptwing(&[
        "jumps",
        "--sweep-deg",
        "60",
        "--all-harmonics",
        "--harmonics",
        "7",
        "--to",
        "1.8",
        "--step",
        "0.02",
        "--format",
        "csv",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(s.starts_with("source,event,speed_ratio,speed_ratio_to"));
    assert!(s.contains("branch,branch-point,"), "{s}");
}

#[test]
fn harmonic_balance_bad_input_exits_2() {
    assert_bad_input(&["hb", "--case", "lee-1997", "--speed-ratio", "1.5", "--harmonics", "0"], "--harmonics");
    assert_bad_input(&["hb", "--case", "lee-1997", "--speed-ratio", "1.5", "--harmonics", "40"], "--harmonics");
    assert_bad_input(&["branch", "--case", "lee-1997", "--to", "0.5"], "to");
    assert_bad_input(&["jumps", "--case", "lee-1997", "--step", "0"], "--step");
    assert_bad_input(&["hb", "--case", "lee-1997", "--speed-ratio", "1.5", "--floquet", "floquet"], "--floquet");
}

/// `--floquet hill` (the cross-check) labels the same points stable as the default monodromy
/// matrix, and `--floquet monodromy` is the default.
#[test]
fn floquet_methods_give_the_same_stability() {
    let run = |extra: &[&str]| {
        let mut args = vec!["branch", "--case", "lee-1997", "--to", "2.5", "--format", "json"];
        args.extend_from_slice(extra);
        let o = sweptwing(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        let rows = v.as_array().or_else(|| v["rows"].as_array()).cloned().unwrap_or_default();
        rows.iter().map(|r| r["stable"].as_bool()).collect::<Vec<_>>()
    };
    let (default, mono, hill) = (run(&[]), run(&["--floquet", "monodromy"]), run(&["--floquet", "hill"]));
    assert!(default.len() > 10 && default.contains(&Some(false)) && default.contains(&Some(true)));
    assert_eq!(default, mono);
    assert_eq!(default, hill);
}

#[test]
fn atlas_csv_has_one_row_per_grid_point() {
    let dir = std::env::temp_dir().join(format!("sweptwing-cli-atlas-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("atlas.csv");
    let o = sweptwing(&[
        "atlas",
        "--param",
        "sweep_deg=0:60:30",
        "--speed-ratio",
        "0.9,1.5",
        "--lift-slope",
        "2pi",
        "-o",
        path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = s.lines().collect();
    assert_eq!(
        lines[0],
        "sweep_deg,speed_ratio,speed,kind,amplitude_deg,mean_deg,plunge_amplitude,frequency_ratio,\
         reduced_frequency,period_k,converged,valid"
    );
    assert_eq!(lines.len(), 1 + 3 * 2);
    // Param outer, speed inner.
    assert!(lines[1].starts_with("0.0,0.9,") && lines[2].starts_with("0.0,1.5,"), "{s}");
    assert!(lines[5].starts_with("60.0,0.9,") && lines[6].starts_with("60.0,1.5,"), "{s}");
    assert!(lines[2].contains(",lco,") && lines[1].contains(",equilibrium,"), "{s}");
    // Free-stream speeds, as JSON.
    let o = sweptwing(&["atlas", "--case", "lee-1997", "--param", "mu=50,100", "--speed", "5", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[1]["mu"].as_f64(), Some(100.0));
    assert_eq!(rows[1]["speed"].as_f64(), Some(5.0));
}

#[test]
fn bad_atlas_input_exits_2_with_one_line() {
    assert_bad_input(&["atlas", "--param", "no_such=0:1:1", "--speed-ratio", "1"], "--param");
    assert_bad_input(&["atlas", "--param", "sweep_deg", "--speed-ratio", "1"], "--param");
    assert_bad_input(&["atlas", "--param", "sweep_deg=0:x:1", "--speed-ratio", "1"], "--param");
    assert_bad_input(&["atlas", "--param", "sweep_deg=0:95:5", "--speed-ratio", "1"], "--param");
    assert_bad_input(&["atlas", "--param", "sweep_deg=0", "--speed-ratio", "3:1:0.1"], "--speed-ratio");
    assert_bad_input(&["atlas", "--param", "sweep_deg=0", "--speed-ratio", "-1"], "--speed-ratio");
    assert_bad_input(&["atlas", "--param", "sweep_deg=0", "--speed", "0"], "--speed");
    assert_bad_input(&["atlas", "--param", "sweep_deg=0", "--speed", "1", "--speed-ratio", "1"], "--speed");
    assert_bad_input(&["atlas", "--param", "mu=1:2000:1", "--speed-ratio", "1:3:0.001"], "--param");
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("sweptwing-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn atlas_stability_adds_the_balanced_orbit_columns() {
    let o = sweptwing(&[
        "atlas",
        "--param",
        "sweep_deg=0,30",
        "--speed-ratio",
        "0.9,1.5",
        "--stability",
        "--format",
        "csv",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    let lines: Vec<&str> = s.lines().collect();
    assert!(lines[0].ends_with(",converged,valid,hb_amplitude_deg,stable,leading_multiplier"), "{}", lines[0]);
    assert_eq!(lines.len(), 1 + 4);
    // Rest below flutter: nothing to balance; the settled LCO above it is stable.
    assert!(lines[1].contains(",equilibrium,") && lines[1].ends_with(",true,true,,,"), "{s}");
    let lco: Vec<&str> = lines[2].split(',').collect();
    assert_eq!(lco[3], "lco", "{s}");
    let (rk4, hb): (f64, f64) = (lco[4].parse().unwrap(), lco[12].parse().unwrap());
    assert!((hb - rk4).abs() < 1e-3 * rk4, "{rk4} vs {hb}");
    assert_eq!(lco[11], if rk4 <= 15.0 { "true" } else { "false" }, "valid, {rk4}°");
    assert_eq!(lco[13], "true");
    let mu: f64 = lco[14].parse().unwrap();
    assert!(mu > 0.0 && mu < 1.0, "{mu}");
    // JSON keys: the stability columns, with null where no orbit was balanced.
    let o = sweptwing(&["atlas", "--param", "sweep_deg=0", "--speed-ratio", "0.9", "--stability", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let row = &v.as_array().unwrap()[0];
    for key in ["hb_amplitude_deg", "stable", "leading_multiplier"] {
        assert!(row[key].is_null(), "{key}: {row}");
    }
    // Without the flag the columns are absent.
    let o = sweptwing(&["atlas", "--param", "sweep_deg=0", "--speed-ratio", "0.9", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(v[0].get("stable").is_none() && v[0].get("hb_amplitude_deg").is_none(), "{v}");
}

#[test]
fn atlas_plot_writes_heat_maps_with_labels_and_curves() {
    let dir = temp_dir("atlas-plot");
    let maps = dir.join("maps");
    let curves = dir.join("curves.csv");
    // A curves file as `sweptwing curves` writes it: two curves of two kinds.
    std::fs::write(
        &curves,
        "curve,curve_id,sweep_deg,speed_ratio,speed,frequency_ratio,amplitude_deg,mean_deg,lyapunov,label\n\
         hopf,0,0.0,1.0,3.6,0.6,0.0,0.0,-0.1,seed\n\
         hopf,0,30.0,1.0,3.7,0.6,0.0,0.0,-0.1,\n\
         hopf,0,60.0,1.0,4.0,0.6,0.0,0.0,-0.1,end\n\
         fold,0,10.0,0.95,3.5,0.6,5.0,0.0,,seed\n\
         fold,0,50.0,1.3,5.0,0.6,9.0,0.0,,end\n",
    )
    .unwrap();
    let o = sweptwing(&[
        "atlas",
        "--param",
        "sweep_deg=0:60:30",
        "--speed-ratio",
        "0.9,1.5",
        "--plot",
        maps.to_str().unwrap(),
        "--curves",
        curves.to_str().unwrap(),
        "-o",
        dir.join("atlas.csv").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for (file, quantity) in [
        ("atlas_amplitude.svg", "pitch amplitude θ_A (deg)"),
        ("atlas_mean.svg", "mean pitch θ̄ (deg)"),
        ("atlas_reduced_frequency.svg", "reduced frequency ω b/U∞ (–)"),
    ] {
        let svg = std::fs::read_to_string(maps.join(file)).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"), "{file}");
        for text in [quantity, "sweep angle Λ (deg)", "speed ratio U/U_L"] {
            assert!(svg.contains(text), "{file}: missing {text:?}");
        }
        // Rest has no frequency: grey cells, with their legend note (amplitude 0 is a value).
        assert_eq!(svg.contains("no value: rest"), file == "atlas_reduced_frequency.svg", "{file}");
        assert!(svg.contains("Hopf curve (linear flutter boundary)") && svg.contains("fold of LCOs"), "{file}");
    }
    // Bad curves files and plot folders are bad input naming the option.
    std::fs::write(dir.join("bad.csv"), "a,b\n1,2\n").unwrap();
    let bad = dir.join("bad.csv");
    let atlas = |extra: &[&str]| {
        let mut a = vec!["atlas", "--param", "sweep_deg=0", "--speed-ratio", "1.5"];
        a.extend_from_slice(extra);
        a.into_iter().map(String::from).collect::<Vec<_>>()
    };
    let run = |args: Vec<String>| assert_bad_input(&args.iter().map(String::as_str).collect::<Vec<_>>(), "--curves");
    run(atlas(&["--plot", maps.to_str().unwrap(), "--curves", bad.to_str().unwrap()]));
    run(atlas(&["--plot", maps.to_str().unwrap(), "--curves", dir.join("missing.csv").to_str().unwrap()]));
    // --curves needs --plot.
    let needs = atlas(&["--curves", curves.to_str().unwrap()]);
    assert_bad_input(&needs.iter().map(String::as_str).collect::<Vec<_>>(), "--plot");
    let over_mu = dir.join("mu.csv");
    std::fs::write(&over_mu, "curve,curve_id,mu,speed_ratio,speed\nhopf,0,50,1,3\n").unwrap();
    run(atlas(&["--plot", maps.to_str().unwrap(), "--curves", over_mu.to_str().unwrap()]));
    let file = dir.join("a_file");
    std::fs::write(&file, "x").unwrap();
    assert_bad_input(
        &atlas(&["--plot", file.to_str().unwrap()]).iter().map(String::as_str).collect::<Vec<_>>(),
        "--plot",
    );
}

#[test]
fn curves_writes_its_header_and_checks_its_options() {
    let o = sweptwing(&["curves", "--param", "sweep_deg=0:60", "--format", "csv"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        stdout(&o).lines().next(),
        Some("curve,curve_id,sweep_deg,speed_ratio,speed,frequency_ratio,amplitude_deg,mean_deg,lyapunov,label,valid")
    );
    let o = sweptwing(&["curves", "--param", "mu=20:100", "--seeds", "3", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(serde_json::from_str::<serde_json::Value>(&stdout(&o)).unwrap().is_array());
    for (args, needle) in [
        (&["--param", "sweep_deg"][..], "--param"),
        (&["--param", "sweep_deg=0"], "--param"),
        (&["--param", "sweep_deg=60:0"], "--param"),
        (&["--param", "sweep_deg=0:x"], "--param"),
        (&["--param", "no_such=0:1"], "--param"),
        (&["--param", "sweep_deg=0:95"], "--param"),
        (&["--harmonics", "0"], "--harmonics"),
        (&["--harmonics", "26"], "--harmonics"),
        (&["--to", "1"], "--to"),
        (&["--to", "1000"], "--to"),
        (&["--seeds", "0"], "--seeds"),
        (&["--seeds", "x"], "--seeds"),
        (&["--max-points", "1"], "--max-points"),
        (&["--max-points", "10000000"], "--max-points"),
    ] {
        let mut a = vec!["curves"];
        a.extend_from_slice(args);
        assert_bad_input(&a, needle);
    }
}

/// `completions SHELL` prints a script that knows every subcommand; an unknown shell is bad
/// input.
#[test]
fn completions_name_every_subcommand() {
    let help = stdout(&sweptwing(&["--help"]));
    // The subcommands as `--help` lists them (indented name, then its description).
    let names: Vec<String> = help
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next().map(String::from))
        .filter(|n| n != "help")
        .collect();
    assert!(names.len() > 15 && names.iter().any(|n| n == "completions"), "{names:?}");
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let o = sweptwing(&["completions", shell]);
        assert!(o.status.success(), "{shell}: {}", stderr(&o));
        let script = stdout(&o);
        for n in &names {
            assert!(script.contains(n.as_str()), "{shell}: no {n}");
        }
    }
    assert_bad_input(&["completions", "nushell"], "nushell");
}

/// `--case -` reads the case as TOML from stdin: the Goland wing piped through `case show`
/// gives the flutter point of `--case goland`; an empty stdin is the default case, and a
/// malformed one is bad input naming `<stdin>`.
#[test]
fn a_case_from_stdin() {
    use std::io::Write;
    use std::process::Stdio;
    let piped = |input: &[u8], args: &[&str]| {
        let mut child = Command::new(env!("CARGO_BIN_EXE_sweptwing"))
            .args(args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the binary runs");
        child.stdin.take().unwrap().write_all(input).unwrap();
        child.wait_with_output().unwrap()
    };
    let toml = stdout(&sweptwing(&["case", "show", "goland"]));
    let from_stdin = piped(toml.as_bytes(), &["flutter", "--case", "-", "--format", "json"]);
    assert!(from_stdin.status.success(), "{}", stderr(&from_stdin));
    let by_name = sweptwing(&["flutter", "--case", "goland", "--format", "json"]);
    assert_eq!(stdout(&from_stdin), stdout(&by_name));
    let shown = piped(toml.as_bytes(), &["case", "show", "-"]);
    assert_eq!(stdout(&shown), toml);
    let empty = piped(b"", &["case", "show", "-"]);
    assert_eq!(stdout(&empty), stdout(&sweptwing(&["case", "show", "eken-kaya-2015"])));
    let bad = piped(b"[wing]\nsweep_deg = \"x\"\n", &["flutter", "--case", "-"]);
    let err = stderr(&bad);
    assert_eq!(bad.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("<stdin>"), "{err}");
}

/// `validate`: one JSON row per published comparison, each with theirs, ours and whether it
/// agrees; the table ends with the note counting them; exit 0 when every row agrees. Every row
/// of the JSON agrees with its own difference and bound as stated.
#[test]
fn validate_prints_every_comparison() {
    let o = sweptwing(&["validate", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), sweptwing_core::ops::COMPARISONS.len());
    for r in rows {
        let (theirs, ours) = (r["theirs"].as_f64().unwrap(), r["ours"].as_f64().unwrap());
        assert!((r["difference"].as_f64().unwrap() - (ours - theirs)).abs() < 1e-9, "{r}");
        assert_eq!(r["agrees"], serde_json::Value::Bool(true), "{r}");
    }
    let table = stdout(&sweptwing(&["validate"]));
    let n = rows.len();
    assert!(table.contains(&format!("{n} of {n} published numbers within the agreement claimed")), "{table}");
}

#[test]
fn lco_records_say_whether_the_orbit_is_within_the_model_validity() {
    // 1.03 U_L: about 9° of pitch (valid); 1.2 U_L: about 26° (beyond the 15° limit).
    for (command, ratio, valid) in
        [("lco", "1.03", true), ("lco", "1.2", false), ("hb", "1.03", true), ("hb", "1.2", false)]
    {
        let o = sweptwing(&[command, "--speed-ratio", ratio, "--format", "json"]);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        let peak = v["amplitude_deg"].as_f64().unwrap() + v["mean_deg"].as_f64().unwrap().abs();
        assert_eq!(peak <= 15.0, valid, "{command} {ratio}: peak {peak}");
        assert_eq!(v["valid"], serde_json::Value::Bool(valid), "{command} {ratio}");
    }
    // The atlas maps lighten the points outside validity, with a legend entry.
    let dir = std::env::temp_dir().join(format!("sweptwing-cli-validity-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let o = sweptwing(&[
        "atlas",
        "--param",
        "sweep_deg=0:60:60",
        "--speed-ratio",
        "1.02,1.5",
        "--format",
        "csv",
        "--plot",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.lines().next().unwrap().ends_with(",valid"), "{text}");
    let flags: Vec<&str> = text.lines().skip(1).map(|l| l.rsplit(',').next().unwrap()).collect();
    assert_eq!(flags, ["true", "false", "true", "false"]);
    let svg = std::fs::read_to_string(dir.join("atlas_amplitude.svg")).unwrap();
    assert!(svg.contains("outside model validity"), "no legend entry");
    // All valid: no entry.
    let o =
        sweptwing(&["atlas", "--param", "sweep_deg=0:60:60", "--speed-ratio", "1.02", "--plot", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(dir.join("atlas_amplitude.svg")).unwrap();
    assert!(!svg.contains("outside model validity"));
    let _ = std::fs::remove_dir_all(&dir);
}
