//! Every published number sweptwing is compared with (`ops::COMPARISONS`: Lee, Gong & Wong 1997;
//! Eken & Kaya 2015 Table 2 and the Barmby experiment it quotes; Goland 1945; Patil, Hodges &
//! Cesnik 2001), computed by `ops::validation` — the rows `sweptwing validate` prints and the
//! documentation's validation page shows — each within the agreement it claims.

use std::sync::OnceLock;
use sweptwing_core::ops::{self, Agreement, COMPARISONS, Control, ValidationRecord};

fn record() -> &'static ValidationRecord {
    static RECORD: OnceLock<ValidationRecord> = OnceLock::new();
    RECORD.get_or_init(|| ops::validation(&Control::NONE).unwrap())
}

#[test]
fn every_published_number_within_its_claimed_agreement() {
    let record = record();
    assert_eq!(record.rows.len(), COMPARISONS.len());
    for r in &record.rows {
        let c = &r.comparison;
        let d = r.difference().unwrap_or(f64::NAN);
        println!(
            "{:<40} {:<16} {:<40} theirs {:>10} ours {:>12.6} diff {:+.2e}",
            c.source,
            c.case,
            c.setting(),
            c.theirs,
            r.ours.unwrap_or(f64::NAN),
            d
        );
        assert!(
            r.agrees(),
            "{} {}: ours {:?} against {} ({})",
            c.source,
            c.setting(),
            r.ours,
            c.theirs,
            c.agreement.describe()
        );
    }
}

#[test]
fn an_agreement_is_a_bound_that_can_fail() {
    assert_eq!(Agreement::Digits { decimals: 4 }.bound(6.2851), 0.5e-4);
    assert!((Agreement::Percent { percent: 3.0 }.bound(-100.0) - 3.0).abs() < 1e-12);
    // A row moved just past its bound no longer agrees.
    let record = record();
    let mut r = record.rows[0];
    let bound = r.comparison.agreement.bound(r.comparison.theirs);
    r.ours = Some(r.comparison.theirs + 1.01 * bound);
    assert!(!r.agrees());
    r.ours = None;
    assert!(!r.agrees());
}

/// The rows of `validation` (which shares one branch between a case's two fold comparisons) are
/// each comparison computed alone.
#[test]
fn the_shared_fold_branch_gives_each_comparison_alone() {
    let record = record();
    for (row, c) in record.rows.iter().zip(&COMPARISONS) {
        if matches!(c.measure, ops::Measure::LowerFold | ops::Measure::UpperFold) {
            assert_eq!(row.ours, ops::compare(c, &Control::NONE).unwrap().ours, "{}", c.measure.describe());
        }
    }
    assert_eq!(record.disagreeing().count(), 0);
}
