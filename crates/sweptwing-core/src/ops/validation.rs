//! Every comparison with a published number, computed: sweptwing's value beside the literature's,
//! with the agreement it claims ([`Agreement`]).
//!
//! The published values are named once in [`crate::paper`]; the Rust test `tests/literature.rs`
//! holds every row to its agreement, `sweptwing validate` prints them, and the documentation's
//! validation page is generated from the same rows.

use super::schema::{Column, Kind::*, Record, Value, col};
use super::{AeroMethod, BranchRequest, FlutterRequest, Harmonics, branch, flutter};
use crate::continuation::Label;
use crate::control::Control;
use crate::paper::{self, TABLE2};
use crate::{Case, Error, LiftSlope};
use std::format;
use std::string::String;
use std::vec::Vec;

/// How close sweptwing's value must come to the published one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Agreement {
    /// To the digits quoted: |ours − theirs| ≤ half a unit of the last quoted decimal
    /// (`decimals` decimals).
    Digits {
        /// Decimals quoted.
        decimals: i32,
    },
    /// Within `percent` % of the published value.
    Percent {
        /// The bound, %.
        percent: f64,
    },
    /// Within `by` of the published value ("roughly", as the source says), in its unit.
    Within {
        /// The bound.
        by: f64,
    },
}

impl Agreement {
    /// The largest |ours − theirs| allowed.
    pub fn bound(&self, theirs: f64) -> f64 {
        match *self {
            Self::Digits { decimals } => 0.5 * libm::pow(10.0, -f64::from(decimals)),
            Self::Percent { percent } => percent / 100.0 * theirs.abs(),
            Self::Within { by } => by,
        }
    }

    /// The agreement in words (`to 4 decimals`, `1 %`, `±0.05`).
    pub fn describe(&self) -> String {
        match *self {
            Self::Digits { decimals } => format!("to {decimals} decimals"),
            Self::Percent { percent } => format!("{percent} %"),
            Self::Within { by } => format!("±{by}"),
        }
    }
}

/// What is computed for a comparison.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Measure {
    /// The linear flutter speed U* = U/(b ω_α).
    FlutterSpeed,
    /// The flutter speed in m/s.
    FlutterVelocity,
    /// The flutter frequency in rad/s.
    FlutterFrequency,
    /// The speed ratio U/U_L of the branch's lower fold (the lowest fold speed).
    LowerFold,
    /// The speed ratio U/U_L of the branch's upper fold (the highest fold speed).
    UpperFold,
}

impl Measure {
    /// The unit of the value.
    pub fn unit(&self) -> &'static str {
        match self {
            Self::FlutterSpeed | Self::LowerFold | Self::UpperFold => "",
            Self::FlutterVelocity => "m/s",
            Self::FlutterFrequency => "rad/s",
        }
    }

    /// The quantity in words.
    pub fn describe(&self) -> &'static str {
        match self {
            Self::FlutterSpeed => "flutter speed U*",
            Self::FlutterVelocity => "flutter speed",
            Self::FlutterFrequency => "flutter frequency",
            Self::LowerFold => "lower fold of the LCO branch, U/U_L",
            Self::UpperFold => "upper fold of the LCO branch, U/U_L",
        }
    }
}

/// One published number and how sweptwing computes its own.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Comparison {
    /// The publication.
    pub source: &'static str,
    /// The built-in case.
    pub case: &'static str,
    /// Sweep angle Λ, degrees (`None`: the case's).
    pub sweep_deg: Option<f64>,
    /// Lift slope (`None`: the case's).
    pub lift_slope: Option<LiftSlope>,
    /// Bending and torsion modes N = M.
    pub modes: u8,
    /// The unsteady aerodynamics.
    pub aero: AeroMethod,
    /// The quantity.
    pub measure: Measure,
    /// The published value, in [`Measure::unit`].
    pub theirs: f64,
    /// The agreement claimed.
    pub agreement: Agreement,
}

impl Comparison {
    /// The case as computed: the preset with this comparison's sweep, lift slope and modes.
    pub fn case(&self) -> Result<Case, Error> {
        let mut c = Case::preset(self.case).ok_or(Error::InvalidArgument {
            name: "case",
            value: f64::NAN,
            allowed: "must be a built-in case (sweptwing cases)",
        })?;
        if let Some(s) = self.sweep_deg {
            c.wing.sweep_deg = s;
        }
        if let Some(l) = self.lift_slope {
            c.aero.lift_slope = l;
        }
        c.wing.bending_modes = self.modes;
        c.wing.torsion_modes = self.modes;
        c.validate()?;
        Ok(c)
    }

    /// The setting in words: modes, aerodynamics, sweep, lift slope.
    pub fn setting(&self) -> String {
        let aero = match self.aero {
            AeroMethod::Jones => "Jones",
            AeroMethod::Theodorsen => "Theodorsen",
        };
        let mut s = format!("{m}+{m} modes, {aero}", m = self.modes);
        if let Some(d) = self.sweep_deg {
            s.push_str(&format!(", Λ = {d}°"));
        }
        match self.lift_slope {
            Some(LiftSlope::TwoPi) => s.push_str(", C_Lα = 2π"),
            Some(LiftSlope::ThreeD) => s.push_str(", 3-D C_Lα"),
            Some(LiftSlope::Value(v)) => s.push_str(&format!(", C_Lα = {v}")),
            None => {}
        }
        s
    }
}

/// Eken & Kaya (2015) and its Table 2.
const EKEN_KAYA: &str = "Eken & Kaya (2015), Table 2";
/// The experiment Table 2 quotes.
const BARMBY: &str = "Barmby et al. (1950), experiment, in Table 2";
/// The agreement with Table 2's swept rows: the paper's own coefficients (Appendix A/B) are
/// garbled and re-derived here (MODEL.md), so the swept rows differ by up to 2.4 %.
const TABLE2_AGREEMENT: Agreement = Agreement::Percent { percent: 3.0 };
/// Strip theory with one mode each against the wind-tunnel wing of Table 2.
const BARMBY_AGREEMENT: Agreement = Agreement::Percent { percent: 3.0 };

/// A single-mode, Jones-lag comparison of the Eken & Kaya wing.
const fn eken_kaya(
    source: &'static str,
    sweep_deg: f64,
    lift_slope: LiftSlope,
    theirs: f64,
    a: Agreement,
) -> Comparison {
    Comparison {
        source,
        case: "eken-kaya-2015",
        sweep_deg: Some(sweep_deg),
        lift_slope: Some(lift_slope),
        modes: 1,
        aero: AeroMethod::Jones,
        measure: Measure::FlutterVelocity,
        theirs,
        agreement: a,
    }
}

/// A flutter comparison of a dimensional wing with `modes` + `modes` modes.
const fn wing(
    source: &'static str,
    case: &'static str,
    modes: u8,
    aero: AeroMethod,
    measure: Measure,
    theirs: f64,
    percent: f64,
) -> Comparison {
    Comparison {
        source,
        case,
        sweep_deg: None,
        lift_slope: None,
        modes,
        aero,
        measure,
        theirs,
        agreement: Agreement::Percent { percent },
    }
}

/// Goland (1945), as the literature quotes it.
const GOLAND: &str = "Goland (1945)";
/// Patil, Hodges & Cesnik (2001).
const PATIL: &str = "Patil, Hodges & Cesnik (2001)";
/// Lee, Gong & Wong (1997).
const LEE: &str = "Lee, Gong & Wong (1997)";

/// A comparison on the lee-1997 section (one mode each, Jones's lags).
const fn lee(measure: Measure, theirs: f64, agreement: Agreement) -> Comparison {
    Comparison {
        source: LEE,
        case: "lee-1997",
        sweep_deg: None,
        lift_slope: None,
        modes: 1,
        aero: AeroMethod::Jones,
        measure,
        theirs,
        agreement,
    }
}

/// The strip-theory wing against a beam model and finite-state aerodynamics: 1 % in speed,
/// 1.5 % in frequency with Theodorsen's function (2.5 % with Jones's lags, whose fit of the
/// Wagner function shifts the frequency most).
const WING_SPEED_PCT: f64 = 1.0;
/// See [`WING_SPEED_PCT`].
const WING_FREQUENCY_PCT: f64 = 1.5;
/// See [`WING_SPEED_PCT`].
const WING_FREQUENCY_JONES_PCT: f64 = 2.5;
/// "Roughly" in Lee, Gong & Wong's bistable range, in U/U_L.
const LEE_FOLD_ROUGHLY: f64 = 0.05;

/// Every published number sweptwing is compared with.
pub const COMPARISONS: [Comparison; 21] = [
    lee(Measure::FlutterSpeed, paper::LEE_1997_FLUTTER_SPEED, Agreement::Digits { decimals: 4 }),
    eken_kaya(EKEN_KAYA, TABLE2[0].sweep_deg, LiftSlope::TwoPi, TABLE2[0].two_pi_m_s, TABLE2_AGREEMENT),
    eken_kaya(EKEN_KAYA, TABLE2[1].sweep_deg, LiftSlope::TwoPi, TABLE2[1].two_pi_m_s, TABLE2_AGREEMENT),
    eken_kaya(EKEN_KAYA, TABLE2[2].sweep_deg, LiftSlope::TwoPi, TABLE2[2].two_pi_m_s, TABLE2_AGREEMENT),
    eken_kaya(EKEN_KAYA, TABLE2[3].sweep_deg, LiftSlope::TwoPi, TABLE2[3].two_pi_m_s, TABLE2_AGREEMENT),
    eken_kaya(EKEN_KAYA, TABLE2[0].sweep_deg, LiftSlope::ThreeD, TABLE2[0].three_d_m_s, TABLE2_AGREEMENT),
    eken_kaya(EKEN_KAYA, TABLE2[1].sweep_deg, LiftSlope::ThreeD, TABLE2[1].three_d_m_s, TABLE2_AGREEMENT),
    eken_kaya(EKEN_KAYA, TABLE2[2].sweep_deg, LiftSlope::ThreeD, TABLE2[2].three_d_m_s, TABLE2_AGREEMENT),
    eken_kaya(EKEN_KAYA, TABLE2[3].sweep_deg, LiftSlope::ThreeD, TABLE2[3].three_d_m_s, TABLE2_AGREEMENT),
    eken_kaya(BARMBY, TABLE2[0].sweep_deg, LiftSlope::ThreeD, TABLE2[0].barmby_m_s, BARMBY_AGREEMENT),
    eken_kaya(BARMBY, TABLE2[1].sweep_deg, LiftSlope::ThreeD, TABLE2[1].barmby_m_s, BARMBY_AGREEMENT),
    eken_kaya(BARMBY, TABLE2[2].sweep_deg, LiftSlope::ThreeD, TABLE2[2].barmby_m_s, BARMBY_AGREEMENT),
    eken_kaya(BARMBY, TABLE2[3].sweep_deg, LiftSlope::ThreeD, TABLE2[3].barmby_m_s, BARMBY_AGREEMENT),
    wing(
        GOLAND,
        "goland",
        2,
        AeroMethod::Theodorsen,
        Measure::FlutterVelocity,
        paper::GOLAND_1945_SPEED_M_S,
        WING_SPEED_PCT,
    ),
    wing(
        GOLAND,
        "goland",
        2,
        AeroMethod::Theodorsen,
        Measure::FlutterFrequency,
        paper::GOLAND_1945_FREQUENCY_RAD_S,
        WING_FREQUENCY_PCT,
    ),
    wing(
        GOLAND,
        "goland",
        2,
        AeroMethod::Jones,
        Measure::FlutterVelocity,
        paper::GOLAND_1945_SPEED_M_S,
        WING_SPEED_PCT,
    ),
    wing(
        GOLAND,
        "goland",
        2,
        AeroMethod::Jones,
        Measure::FlutterFrequency,
        paper::GOLAND_1945_FREQUENCY_RAD_S,
        WING_FREQUENCY_JONES_PCT,
    ),
    wing(
        PATIL,
        "hale-patil-2001",
        4,
        AeroMethod::Theodorsen,
        Measure::FlutterVelocity,
        paper::PATIL_2001_SPEED_M_S,
        WING_SPEED_PCT,
    ),
    wing(
        PATIL,
        "hale-patil-2001",
        4,
        AeroMethod::Theodorsen,
        Measure::FlutterFrequency,
        paper::PATIL_2001_FREQUENCY_RAD_S,
        WING_FREQUENCY_PCT,
    ),
    lee(Measure::LowerFold, paper::LEE_1997_BISTABLE.0, Agreement::Within { by: LEE_FOLD_ROUGHLY }),
    lee(Measure::UpperFold, paper::LEE_1997_BISTABLE.1, Agreement::Within { by: LEE_FOLD_ROUGHLY }),
];

/// The harmonic balance of the fold comparisons: 21 odd harmonics (the lee-1997 LCOs reach
/// 40° of pitch between the folds; the fold speeds move by under 1e-4 from 15 harmonics on).
const FOLD_HARMONICS: usize = 21;
/// The branch of the fold comparisons runs to this speed ratio, past the upper fold.
const FOLD_BRANCH_TO: f64 = 3.0;

/// One comparison, computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidationRow {
    /// The comparison.
    pub comparison: Comparison,
    /// sweptwing's value (`None`: the computation found no such point, e.g. no fold).
    pub ours: Option<f64>,
}

impl ValidationRow {
    /// ours − theirs.
    pub fn difference(&self) -> Option<f64> {
        self.ours.map(|o| o - self.comparison.theirs)
    }

    /// Whether ours lies within the claimed agreement.
    pub fn agrees(&self) -> bool {
        self.difference().is_some_and(|d| d.abs() <= self.comparison.agreement.bound(self.comparison.theirs))
    }
}

/// Every comparison of [`COMPARISONS`], computed.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ValidationRecord {
    /// One row per comparison, in [`COMPARISONS`] order (fewer if interrupted).
    pub rows: Vec<ValidationRow>,
}

impl ValidationRecord {
    /// The rows whose value lies outside the agreement claimed (or was not found).
    pub fn disagreeing(&self) -> impl Iterator<Item = &ValidationRow> {
        self.rows.iter().filter(|r| !r.agrees())
    }
}

impl Record for ValidationRecord {
    const COLUMNS: &'static [Column] = &[
        col("source", "", Text, "the publication"),
        col("case", "", Text, "the built-in case"),
        col("setting", "", Text, "modes, aerodynamics, sweep and lift slope of sweptwing's run"),
        col("quantity", "", Text, "what is compared"),
        col("unit", "", Text, "the unit of theirs, ours and the difference"),
        col("theirs", "", Float, "the published value"),
        col("ours", "", OptFloat, "sweptwing's value (null: no such point found)"),
        col("difference", "", OptFloat, "ours − theirs"),
        col("difference_pct", "%", OptFloat, "ours against theirs"),
        col("agreement", "", Text, "the agreement sweptwing claims"),
        col("agrees", "", Bool, "whether ours lies within the agreement"),
    ];
    fn rows(&self) -> Vec<Vec<Value>> {
        self.rows
            .iter()
            .map(|r| {
                let c = &r.comparison;
                vec![
                    Value::text(c.source),
                    Value::text(c.case),
                    Value::string(c.setting()),
                    Value::text(c.measure.describe()),
                    Value::text(c.measure.unit()),
                    Value::float(c.theirs),
                    Value::opt(r.ours),
                    Value::opt(r.difference()),
                    Value::opt(super::percent(r.ours, c.theirs)),
                    Value::string(c.agreement.describe()),
                    Value::Bool(r.agrees()),
                ]
            })
            .collect()
    }
    fn notes(&self) -> Vec<String> {
        let (n, agree) = (self.rows.len(), self.rows.len() - self.disagreeing().count());
        let mut notes = std::vec![format!("{agree} of {n} published numbers within the agreement claimed")];
        if let Some(i) = super::schema::interrupted(n, COMPARISONS.len(), "comparisons") {
            notes.push(i);
        }
        notes
    }
}

/// The fold speeds of the lee-1997-type branch of `case`: (lowest, highest).
fn folds(case: &Case, control: &Control<'_>) -> Result<Option<(f64, f64)>, Error> {
    let request = BranchRequest {
        to: FOLD_BRANCH_TO,
        harmonics: Harmonics { harmonics: FOLD_HARMONICS, all: false },
        stability: false,
        ..BranchRequest::default()
    };
    let b = branch(case, &request, control)?;
    let speeds = b.branch.points.iter().filter(|p| p.label == Some(Label::Fold)).map(|p| p.speed_ratio);
    Ok(speeds.fold(None, |acc: Option<(f64, f64)>, s| Some(acc.map_or((s, s), |(lo, hi)| (lo.min(s), hi.max(s))))))
}

/// Fold speeds already computed, by case: the lower and the upper fold comparisons of a case
/// share one branch.
type FoldCache = Vec<(&'static str, Option<(f64, f64)>)>;

/// Computes one comparison.
pub fn compare(comparison: &Comparison, control: &Control<'_>) -> Result<ValidationRow, Error> {
    compare_with(comparison, control, &mut FoldCache::new())
}

/// [`compare`], with the fold speeds of earlier comparisons in `cache`.
fn compare_with(comparison: &Comparison, control: &Control<'_>, cache: &mut FoldCache) -> Result<ValidationRow, Error> {
    let case = comparison.case()?;
    let mut folds_of = |case: &Case| -> Result<Option<(f64, f64)>, Error> {
        if let Some(&(_, f)) = cache.iter().find(|(name, _)| *name == comparison.case) {
            return Ok(f);
        }
        let f = folds(case, control)?;
        cache.push((comparison.case, f));
        Ok(f)
    };
    let ours = match comparison.measure {
        Measure::FlutterSpeed | Measure::FlutterVelocity | Measure::FlutterFrequency => {
            let request = FlutterRequest { aero: comparison.aero, ..FlutterRequest::default() };
            let f = flutter(&case, &request, control)?.flutter;
            match comparison.measure {
                Measure::FlutterSpeed => Some(f.speed),
                Measure::FlutterVelocity => f.velocity_m_s,
                _ => f.frequency_rad_s,
            }
        }
        Measure::LowerFold => folds_of(&case)?.map(|f| f.0),
        Measure::UpperFold => folds_of(&case)?.map(|f| f.1),
    };
    Ok(ValidationRow { comparison: *comparison, ours })
}

/// Every published comparison, computed in order (stops between rows on Ctrl-C, keeping the
/// rows done).
pub fn validation(control: &Control<'_>) -> Result<ValidationRecord, Error> {
    let mut rows = Vec::with_capacity(COMPARISONS.len());
    let mut cache = FoldCache::new();
    for c in &COMPARISONS {
        if control.stopped() {
            break;
        }
        rows.push(compare_with(c, control, &mut cache)?);
        control.tick();
    }
    Ok(ValidationRecord { rows })
}
