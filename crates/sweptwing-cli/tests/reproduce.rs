//! `sweptwing reproduce --quick` writes every table, figure and the report, and they parse.

use std::process::Command;

#[test]
fn quick_reproduction_writes_every_file() {
    let dir = std::env::temp_dir().join(format!("sweptwing-reproduce-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    // The command line is the example of `reproduce --help` (tests/help_examples.rs runs the
    // others), its --out folder replaced by ours.
    let help = Command::new(env!("CARGO_BIN_EXE_sweptwing")).args(["reproduce", "--help"]).output().unwrap();
    let help = String::from_utf8(help.stdout).unwrap();
    let example: Vec<&str> = help
        .lines()
        .skip_while(|l| l.trim() != "Examples:")
        .nth(1)
        .expect("reproduce --help has an example")
        .split_whitespace()
        .collect();
    assert_eq!(example[..2], ["sweptwing", "reproduce"]);
    assert!(example.contains(&"--quick"), "the example is the quick one: {example:?}");
    let mut args: Vec<&str> = example[1..].to_vec();
    let out = args.iter().position(|a| *a == "--out").expect("the example names --out");
    args[out + 1] = dir.to_str().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_sweptwing")).args(&args).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let expected_csv = [
        "table2.csv",
        "fig2_flutter_vs_sweep.csv",
        "fig3_lco_frequency.csv",
        "fig4_phase_portraits.csv",
        "fig5a_bifurcation_60deg.csv",
        "fig5b_time_histories_60deg.csv",
        "atlas_3d.csv",
        "atlas_2pi.csv",
        "curves_3d.csv",
        "curves_2pi.csv",
    ];
    let expected_svg = [
        "fig2_flutter_vs_sweep.svg",
        "fig3a_lco_frequency_0deg.svg",
        "fig3b_lco_frequency_swept.svg",
        "fig4_phase_portraits.svg",
        "fig5a_bifurcation_60deg.svg",
        "fig5b_time_histories_60deg.svg",
        "fig3c_reduced_frequency.svg",
        "atlas_3d_amplitude.svg",
        "atlas_3d_mean.svg",
        "atlas_3d_reduced_frequency.svg",
        "atlas_2pi_amplitude.svg",
        "atlas_2pi_mean.svg",
        "atlas_2pi_reduced_frequency.svg",
    ];
    for f in expected_csv {
        let text = std::fs::read_to_string(dir.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let rows: Vec<&str> = lines.collect();
        assert!(!rows.is_empty(), "{f} has no rows");
        for r in &rows {
            assert_eq!(r.split(',').count(), header.len(), "{f}: ragged row {r}");
        }
        // Every numeric cell parses (empty cells are nulls).
        for r in &rows {
            for (h, c) in header.iter().zip(r.split(',')) {
                if h.ends_with("_deg")
                    || h.ends_with("_ratio")
                    || h.ends_with("_m_s")
                    || *h == "tau"
                    || h.ends_with("frequency")
                {
                    assert!(c.is_empty() || c.parse::<f64>().is_ok(), "{f}: {h} = {c}");
                }
            }
        }
    }
    let table2 = std::fs::read_to_string(dir.join("table2.csv")).unwrap();
    assert_eq!(table2.lines().count(), 1 + 4);
    for f in expected_svg {
        let svg = std::fs::read_to_string(dir.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(svg.trim_start().starts_with("<svg") && svg.trim_end().ends_with("</svg>"), "{f} is not an SVG");
        assert!(svg.contains("<text"), "{f} has no text");
    }
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    for f in expected_svg.iter().chain(expected_csv.iter()) {
        assert!(report.contains(&format!("({f})")), "report.md does not link {f}");
    }
    assert!(report.contains("| Table 2"), "{report}");
    assert!(report.contains("## Beyond the paper"), "{report}");
    // The quick atlas: 13 sweeps × 21 speed ratios for each lift slope.
    for f in ["atlas_3d.csv", "atlas_2pi.csv"] {
        assert_eq!(std::fs::read_to_string(dir.join(f)).unwrap().lines().count(), 1 + 13 * 21, "{f}");
    }
    // Fig. 3: both harmonic-balance branches and the balance from RK4's settled motion, each with
    // the reduced frequency.
    let fig3 = std::fs::read_to_string(dir.join("fig3_lco_frequency.csv")).unwrap();
    assert!(fig3.lines().next().unwrap().contains("reduced_frequency"));
    for method in ["rk4", "hb-odd", "hb-all", "hb-all-rk4"] {
        assert!(fig3.lines().any(|l| l.split(',').nth(1) == Some(method)), "no {method} rows");
    }
    let _ = std::fs::remove_dir_all(&dir);
    verdicts_follow_the_numbers(&report);
}

/// The report's row of `item`, split into its cells (item, paper, ours, verdict).
fn row<'a>(report: &'a str, item: &str) -> Vec<&'a str> {
    let line = report.lines().find(|l| l.starts_with(&format!("| {item}"))).unwrap_or_else(|| panic!("no row {item}"));
    line.trim_matches('|').split(" | ").map(str::trim).collect()
}

/// The number after `after` in `text`.
fn number_after(text: &str, after: &str) -> f64 {
    let rest = &text[text.find(after).unwrap_or_else(|| panic!("no '{after}' in {text}")) + after.len()..];
    let n: String = rest.trim_start().chars().take_while(|c| c.is_ascii_digit() || *c == '.' || *c == '-').collect();
    n.parse().unwrap_or_else(|_| panic!("no number after '{after}' in {text}"))
}

/// The verdicts of the atlas section agree with the numbers the same rows quote.
fn verdicts_follow_the_numbers(report: &str) {
    // Every findings row has its four cells: no stray `|` inside one (Table 2's rows start with
    // Λ or a number).
    let findings =
        report.lines().filter(|l| l.starts_with("| ") && !l[2..].starts_with(|c: char| c == 'Λ' || c.is_ascii_digit()));
    for l in findings {
        assert_eq!(l.matches('|').count(), 5, "{l}");
    }
    let onsets = row(report, "The onset of asymmetry at 60°");
    let (three, two) = (number_after(onsets[2], "60°:"), number_after(onsets[2], "with the 3-D slope,"));
    assert!(1.55 < three && three < 1.75, "3-D branch point {three}");
    assert!(2.0 < two && two < 2.5, "2π branch point {two}");
    assert!(onsets[3].contains("1.55–1.75 (Fig. 3b): the 3-D slope"), "{}", onsets[3]);
    assert!(onsets[3].contains("2.0–2.5 (Fig. 4): the 2π slope"), "{}", onsets[3]);
    assert!(onsets[3].contains("≈ 3.7 (Fig. 5): neither slope"), "{}", onsets[3]);
    let jumps = row(report, "Fig. 3b at 60°");
    let bp = number_after(jumps[2], "branch point at U/U_L =");
    assert_eq!(bp, three, "one branch point quoted");
    assert!(jumps[3].starts_with("explained"), "{}", jumps[3]);
    assert!(jumps[2].contains("odd-harmonic HB: θ̄ = 0°"), "{}", jumps[2]);
    let freq = row(report, "Fig. 3: LCO frequency");
    let w = |s: &str| number_after(freq[2].split("ω b/U∞").next().unwrap(), s);
    let k = |s: &str| number_after(freq[2].split("ω b/U∞").nth(1).unwrap(), s);
    assert!(w("0°:") < w("30°:") && w("30°:") < w("45°:") && w("45°:") < w("60°:"), "{}", freq[2]);
    assert!(k("30°:") > k("45°:") && k("45°:") > k("60°:"), "{}", freq[2]);
    assert!(freq[3].starts_with("matches for ω b/U∞"), "{}", freq[3]);
    let fig4 = row(report, "Fig. 4 with C_Lα = 2π");
    assert!(fig4[3].starts_with("matches with 2π"), "{}", fig4[3]);
    assert!(number_after(fig4[2], "2π branch point: 0° none, 30° none, 45°") > 2.0, "{}", fig4[2]);
}
