//! `atlas --plot DIR [--curves FILE.csv]`: heat maps of an atlas's amplitude, mean and reduced
//! frequency over its grid, with the bifurcation curves of a `sweptwing curves` CSV drawn over
//! them. Presentation only: the atlas table and the curves file are drawn as they are.

use crate::CliError;
use crate::plot::{Series, Style, atlas_map, heatmap};
use std::path::{Path, PathBuf};
use sweptwing_core::ops::{self, CurvesRecord, Table};

/// The speed axis an atlas was computed on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpeedAxis {
    /// U/U_L to each point's own flutter speed.
    Ratio,
    /// Free-stream U* = U/(b ω_α).
    Free,
}

impl SpeedAxis {
    fn label(self) -> &'static str {
        match self {
            Self::Ratio => "speed ratio U/U_L",
            Self::Free => "free-stream speed U* = U/(b ω_α)",
        }
    }
}

/// The maps drawn: column, file name after the prefix (`atlas_amplitude.svg` for the prefix
/// `atlas`), title and the colour bar's label (quantity and unit).
pub const MAPS: [(&str, &str, &str, &str); 3] = [
    ("amplitude_deg", "amplitude.svg", "LCO pitch amplitude", "pitch amplitude θ_A (deg)"),
    ("mean_deg", "mean.svg", "mean pitch of the settled motion", "mean pitch θ̄ (deg)"),
    ("reduced_frequency", "reduced_frequency.svg", "reduced frequency", "reduced frequency ω b/U∞ (–)"),
];

/// Where the maps go: the folder, the files' prefix (`atlas` gives `atlas_amplitude.svg`, ...)
/// and a note added to every title (empty for none).
pub struct Target<'a> {
    pub dir: &'a Path,
    pub prefix: &'a str,
    pub title_note: &'a str,
}

/// The grey cells' legend entry.
pub const NULL_NOTE: &str = "no value: rest (no oscillation), divergent, or no flutter point";

/// The legend entry of the cells whose orbit lies outside the model's validity (`valid` false).
pub fn outside_note() -> String {
    format!("outside model validity (peak |θ| > {}°)", sweptwing_core::lco::MAX_VALID_PITCH_DEG)
}

/// One curve of a `sweptwing curves` CSV: its kind, the param's values and both speeds.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveLine {
    pub kind: String,
    pub param: String,
    pub value: Vec<f64>,
    pub speed_ratio: Vec<f64>,
    pub speed: Vec<f64>,
}

/// How a curve kind is drawn over the viridis maps: (legend label, style, palette colour).
fn curve_style(kind: &str) -> (String, Style, usize) {
    match kind {
        "hopf" => ("Hopf curve (linear flutter boundary)".into(), Style::Solid, 6),
        "fold" => ("fold of LCOs".into(), Style::Dashed, 1),
        "branch-point" => ("symmetry-breaking branch point".into(), Style::Solid, 3),
        "period-doubling" => ("period doubling".into(), Style::Dashed, 5),
        "neimark-sacker" => ("Neimark–Sacker".into(), Style::Dashed, 4),
        other => (other.to_string(), Style::Solid, 0),
    }
}

/// Reads a CSV written by `sweptwing curves`: its header names `curve`, `curve_id`, the param
/// (third column), `speed_ratio` and `speed`; rows of one curve are consecutive. A file that
/// cannot be read or is not such a CSV is bad input naming `--curves`.
pub fn read_curves(path: &Path) -> Result<Vec<CurveLine>, CliError> {
    let shown = crate::shorten(&path.display().to_string());
    let bad = |why: String| CliError::input(format!("--curves {shown}: {why}"));
    let meta = std::fs::metadata(path).map_err(|e| bad(format!("cannot read: {e}")))?;
    if meta.len() > 256 << 20 {
        return Err(bad("larger than 256 MiB: not a curves CSV".into()));
    }
    let text = std::fs::read_to_string(path).map_err(|e| bad(format!("cannot read: {e}")))?;
    let mut reader = csv::ReaderBuilder::new().has_headers(false).flexible(true).from_reader(text.as_bytes());
    let mut records = reader.records();
    let header: Vec<String> = match records.next() {
        Some(Ok(r)) => r.iter().map(|h| h.trim().to_string()).collect(),
        Some(Err(e)) => return Err(bad(format!("not CSV: {e}"))),
        None => vec![],
    };
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| bad(format!("no '{name}' column (write it with `sweptwing curves -o FILE.csv`)")))
    };
    let (ck, ci, cr, cs) = (col("curve")?, col("curve_id")?, col("speed_ratio")?, col("speed")?);
    if header.len() < 3 {
        return Err(bad("no param column".into()));
    }
    let param = header[2].to_string();
    let mut out: Vec<CurveLine> = vec![];
    let mut last: Option<(String, String)> = None;
    for record in records {
        let cells = record.map_err(|e| bad(format!("not CSV: {e}")))?;
        let line = cells.position().map_or(0, |p| p.line());
        if cells.iter().all(|c| c.trim().is_empty()) {
            continue;
        }
        if cells.len() != header.len() {
            return Err(bad(format!("line {line}: {} cells for {} columns", cells.len(), header.len())));
        }
        let num = |i: usize| -> Result<f64, CliError> {
            let c = cells[i].trim();
            if c.is_empty() {
                return Ok(f64::NAN);
            }
            c.parse().map_err(|_| bad(format!("line {line}: '{}' is not a number", crate::shorten(c))))
        };
        let id = (cells[ck].trim().to_string(), cells[ci].trim().to_string());
        if last.as_ref() != Some(&id) {
            out.push(CurveLine {
                kind: id.0.clone(),
                param: param.clone(),
                value: vec![],
                speed_ratio: vec![],
                speed: vec![],
            });
            last = Some(id);
        }
        let c = out.last_mut().expect("pushed above");
        c.value.push(num(2)?);
        c.speed_ratio.push(num(cr)?);
        c.speed.push(num(cs)?);
    }
    Ok(out)
}

/// The curves of an `ops::curves` record as the lines drawn over a map (what `read_curves` reads
/// back from its CSV).
pub fn curve_lines(record: &CurvesRecord) -> Vec<CurveLine> {
    let param = ops::curves_columns(record.param)[2].name.to_string();
    record
        .curves
        .iter()
        .map(|c| CurveLine {
            kind: c.kind.as_str().to_string(),
            param: param.clone(),
            value: c.points.iter().map(|p| p.value).collect(),
            speed_ratio: c.points.iter().map(|p| p.speed_ratio).collect(),
            speed: c.points.iter().map(|p| p.speed).collect(),
        })
        .collect()
}

/// The curves as lines against `axis`, one legend entry per kind.
pub fn curve_series(curves: &[CurveLine], axis: SpeedAxis) -> Vec<Series> {
    let mut seen: Vec<&str> = vec![];
    curves
        .iter()
        .map(|c| {
            let (label, style, colour) = curve_style(&c.kind);
            let first = !seen.contains(&c.kind.as_str());
            seen.push(&c.kind);
            let y = match axis {
                SpeedAxis::Ratio => c.speed_ratio.clone(),
                SpeedAxis::Free => c.speed.clone(),
            };
            Series { label: if first { label } else { String::new() }, x: c.value.clone(), y, style, colour }
        })
        .collect()
}

/// The x-axis label of an atlas over the field with TOML key `key`.
fn param_label(key: &str) -> String {
    match sweptwing_core::fields::field(key) {
        Some(f) if f.key == "wing.sweep_deg" => "sweep angle Λ (deg)".into(),
        Some(f) if f.unit.is_empty() => f.doc.to_string(),
        // The unit says it: "..., semichords (b)" reads "... (b)".
        Some(f) => format!("{} ({})", f.doc.trim_end_matches(", semichords"), f.unit),
        None => key.to_string(),
    }
}

/// Writes the three heat maps of `table` (an atlas over the field `key`) into `dir` as
/// `atlas_*.svg`, with `curves` drawn over them; returns the files written. A curves file over
/// another field is bad input; a drawing or write failure is exit 1.
pub fn write(
    table: &Table,
    key: &str,
    axis: SpeedAxis,
    speeds: &[f64],
    curves: Option<&[CurveLine]>,
    dir: &Path,
) -> Result<Vec<PathBuf>, CliError> {
    write_to(table, key, axis, speeds, curves, &Target { dir, prefix: "atlas", title_note: "" })
}

/// [`write`] into `target`: its folder, file prefix and title note.
pub fn write_to(
    table: &Table,
    key: &str,
    axis: SpeedAxis,
    speeds: &[f64],
    curves: Option<&[CurveLine]>,
    target: &Target<'_>,
) -> Result<Vec<PathBuf>, CliError> {
    let param = table.columns.first().map_or("", |c| c.name);
    let lines = match curves {
        Some(c) => {
            if let Some(other) = c.iter().find(|l| l.param != param) {
                return Err(CliError::input(format!(
                    "--curves: the curves are over '{}', the atlas over '{param}'",
                    crate::shorten(&other.param)
                )));
            }
            curve_series(c, axis)
        }
        None => vec![],
    };
    if table.rows.is_empty() {
        eprintln!("warning: no atlas rows: no heat maps written");
        return Ok(vec![]);
    }
    let mut written = vec![];
    for (column, file, title, quantity) in MAPS {
        let mut map = atlas_map(table, column, speeds).map_err(CliError::compute)?;
        map.title = if target.title_note.is_empty() { title.into() } else { format!("{title}, {}", target.title_note) };
        map.x_label = param_label(key);
        map.y_label = axis.label().into();
        map.quantity = quantity.into();
        map.null_note = NULL_NOTE.into();
        map.outside_note = outside_note();
        map.curves = lines.clone();
        let path = target.dir.join(format!("{}_{file}", target.prefix));
        heatmap(&map, &path).map_err(CliError::compute)?;
        written.push(path);
    }
    Ok(written)
}
