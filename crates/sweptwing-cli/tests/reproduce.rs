//! `sweptwing reproduce --quick` writes every table, figure and the report, and they parse.

use std::process::Command;

#[test]
fn quick_reproduction_writes_every_file() {
    let dir = std::env::temp_dir().join(format!("sweptwing-reproduce-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let o = Command::new(env!("CARGO_BIN_EXE_sweptwing"))
        .args(["reproduce", "--quick", "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let expected_csv = [
        "table2.csv",
        "fig2_flutter_vs_sweep.csv",
        "fig3_lco_frequency.csv",
        "fig4_phase_portraits.csv",
        "fig5a_bifurcation_60deg.csv",
        "fig5b_time_histories_60deg.csv",
    ];
    let expected_svg = [
        "fig2_flutter_vs_sweep.svg",
        "fig3a_lco_frequency_0deg.svg",
        "fig3b_lco_frequency_swept.svg",
        "fig4_phase_portraits.svg",
        "fig5a_bifurcation_60deg.svg",
        "fig5b_time_histories_60deg.svg",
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
                if h.ends_with("_deg") || h.ends_with("_ratio") || h.ends_with("_m_s") || *h == "tau" {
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
    let _ = std::fs::remove_dir_all(&dir);
}
