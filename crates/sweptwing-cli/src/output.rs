//! Results for people (aligned tables) and programs (CSV, JSON), written in one place.
//!
//! Every command renders an [`ops::Table`](sweptwing_core::ops::Table) here and hands it to
//! [`Destination::write`], which writes it whole, flushes, and turns write failures into exit 1
//! (a closed pipe, as under `| head`, stays quiet). A destination file is checked before any
//! computation starts and opened only once there is something to write, so bad input never
//! truncates an existing file.

use crate::CliError;
use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;
use sweptwing_core::ops::{Column, Table, Value};

/// Output format of every printing command.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Aligned columns for people.
    Table,
    /// One JSON object (single results) or an array of objects (rows), keys in column order.
    Json,
    /// Comma-separated values with a header.
    Csv,
}

impl Format {
    /// The format an output file's extension names.
    pub fn of_path(path: Option<&str>) -> Option<Format> {
        match path {
            Some(p) if p.ends_with(".csv") => Some(Format::Csv),
            Some(p) if p.ends_with(".json") => Some(Format::Json),
            _ => None,
        }
    }
}

/// A number in its shortest form that reads back to the same bits (`1e-300`, not 300 zeros).
pub fn number(x: f64) -> String {
    serde_json::Number::from_f64(x).map_or_else(|| "null".into(), |n| n.to_string())
}

/// A number for a time-history row: whole numbers without a trailing `.0` (`10`, `0`), others
/// in their shortest round-trip form.
pub fn row_number(x: f64) -> String {
    if x.is_finite() && x == x.trunc() && x.abs() < 1e15 { format!("{}", x as i64) } else { number(x) }
}

fn json_value(v: &Value) -> String {
    match v {
        Value::Float(x) => number(*x),
        Value::Int(n) => n.to_string(),
        Value::Bool(b) => b.to_string(),
        Value::Text(s) => serde_json::Value::String(s.to_string()).to_string(),
        Value::Null => "null".into(),
    }
}

/// A cell's CSV text before quoting (the `csv` writer quotes it where needed).
fn csv_value(v: &Value) -> String {
    match v {
        Value::Null => String::new(),
        Value::Text(s) => s.to_string(),
        other => json_value(other),
    }
}

/// Rows as CSV text by the `csv` crate: fields with a comma, quote or line break are quoted
/// (RFC 4180), others written as they are; lines end in `\n`.
pub fn csv_lines<I, R, F>(rows: I) -> String
where
    I: IntoIterator<Item = R>,
    R: IntoIterator<Item = F>,
    F: AsRef<[u8]>,
{
    let mut w = csv::WriterBuilder::new().flexible(true).from_writer(Vec::new());
    for r in rows {
        // Writing to memory cannot fail.
        let _ = w.write_record(r);
    }
    let bytes = w.into_inner().unwrap_or_default();
    String::from_utf8(bytes).unwrap_or_default()
}

/// Seven significant digits for people; full precision stays in CSV and JSON.
fn human(v: &Value) -> String {
    match v {
        Value::Null => "-".into(),
        Value::Text(s) => s.to_string(),
        Value::Float(x) => sig(*x, 7),
        other => json_value(other),
    }
}

fn sig(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    // Short numbers (30, 0.165) print as they are; long ones are rounded.
    let shortest = number(x);
    if shortest.trim_start_matches('-').len() <= digits + 1 {
        return shortest;
    }
    let mag = x.abs().log10().floor() as i32;
    if !(-4..=7).contains(&mag) {
        return format!("{:.*e}", digits - 1, x);
    }
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    format!("{x:.decimals$}")
}

/// One JSON object, keys in column order.
fn json_object(columns: &[Column], row: &[Value], indent: &str) -> String {
    let mut s = String::from("{");
    for (i, (c, v)) in columns.iter().zip(row).enumerate() {
        let sep = if i == 0 { "" } else { "," };
        let _ = write!(s, "{sep}\n{indent}  \"{}\": {}", c.name, json_value(v));
    }
    let _ = write!(s, "\n{indent}}}");
    s
}

/// The table rendered in `format`.
pub fn render(t: &Table, format: Format) -> String {
    match format {
        Format::Json => {
            let mut s = if t.single && t.rows.len() == 1 {
                json_object(t.columns, &t.rows[0], "")
            } else if t.rows.is_empty() {
                "[]".into()
            } else {
                let objs: Vec<String> =
                    t.rows.iter().map(|r| format!("  {}", json_object(t.columns, r, "  "))).collect();
                format!("[\n{}\n]", objs.join(",\n"))
            };
            s.push('\n');
            s
        }
        Format::Csv => {
            let header = t.columns.iter().map(|c| c.name.to_string()).collect::<Vec<_>>();
            csv_lines(std::iter::once(header).chain(t.rows.iter().map(|r| r.iter().map(csv_value).collect())))
        }
        Format::Table if t.single => {
            let w = t.columns.iter().map(|c| c.name.len()).max().unwrap_or(0);
            let mut s = String::new();
            for n in &t.notes {
                let _ = writeln!(s, "{n}");
            }
            for r in &t.rows {
                for (c, v) in t.columns.iter().zip(r) {
                    let _ = writeln!(s, "{:<w$}  {}", c.name, human(v));
                }
            }
            s
        }
        Format::Table => {
            let cells: Vec<Vec<String>> = t.rows.iter().map(|r| r.iter().map(human).collect()).collect();
            let mut widths: Vec<usize> = t.columns.iter().map(|c| c.name.len()).collect();
            for r in &cells {
                for (w, c) in widths.iter_mut().zip(r) {
                    *w = (*w).max(c.chars().count());
                }
            }
            let mut s = String::new();
            for n in &t.notes {
                let _ = writeln!(s, "{n}");
            }
            let head: Vec<String> = t.columns.iter().zip(&widths).map(|(c, w)| format!("{:>w$}", c.name)).collect();
            let _ = writeln!(s, "{}", head.join("  "));
            for r in &cells {
                let line: Vec<String> = r.iter().zip(&widths).map(|(c, w)| format!("{c:>w$}")).collect();
                let _ = writeln!(s, "{}", line.join("  "));
            }
            s
        }
    }
}

/// Where a command's output goes: stdout, or a file checked up front and opened only to write.
#[derive(Debug, Clone)]
pub struct Destination {
    path: Option<String>,
}

impl Destination {
    /// `None` or `-` is stdout. A file path is checked now (its folder exists, it is not a
    /// folder itself) without opening it, so a mistyped path fails before the computation.
    pub fn new(path: Option<&str>) -> Result<Self, CliError> {
        let path = path.filter(|p| *p != "-").map(str::to_string);
        if let Some(p) = &path {
            let shown = crate::shorten(p);
            let file = Path::new(p);
            if file.is_dir() {
                return Err(CliError::input(format!("--output {shown}: is a directory")));
            }
            let parent = file.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
            if !parent.is_dir() {
                return Err(CliError::input(format!("--output {shown}: no such directory {}", parent.display())));
            }
        }
        Ok(Self { path })
    }

    /// The file path, when not stdout.
    pub fn path(&self) -> Option<&str> {
        self.path.as_deref()
    }

    /// Opens the destination for writing (a buffered writer on stdout or the created file).
    pub fn open(&self) -> Result<Box<dyn Write>, CliError> {
        Ok(match &self.path {
            None => Box::new(std::io::BufWriter::new(std::io::stdout().lock())),
            Some(p) => Box::new(std::io::BufWriter::new(
                std::fs::File::create(p)
                    .map_err(|e| CliError::compute(format!("cannot write {}: {e}", crate::shorten(p))))?,
            )),
        })
    }

    /// Writes `content` whole and flushes it.
    pub fn write(&self, content: &str) -> Result<(), CliError> {
        let mut out = self.open()?;
        out.write_all(content.as_bytes()).and_then(|_| out.flush()).or_else(|e| self.failed(e))
    }

    /// A write error as the command's outcome: quiet for a closed pipe on stdout, exit 1 with
    /// the reason otherwise.
    pub fn failed(&self, e: std::io::Error) -> Result<(), CliError> {
        if self.path.is_none() && e.kind() == std::io::ErrorKind::BrokenPipe {
            return Ok(());
        }
        let what = self.path.as_deref().map_or_else(|| "stdout".to_string(), crate::shorten);
        Err(CliError::compute(format!("writing {what} failed: {e}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sweptwing_core::ops::Kind;
    use sweptwing_core::ops::schema::col;

    const COLUMNS: &[Column] = &[
        col("name", "", Kind::Text, "a name"),
        col("x", "", Kind::Float, "a number"),
        col("note", "", Kind::OptText, "a note"),
    ];

    #[test]
    fn csv_quotes_commas_quotes_and_line_breaks_and_reads_back() {
        let awkward = "wing \"A\", swept\nsecond line";
        let t = Table {
            columns: COLUMNS,
            single: false,
            rows: vec![
                vec![Value::string(awkward.into()), Value::Float(1.5), Value::Null],
                vec![Value::text("plain"), Value::Float(-2.0), Value::text("a,b")],
            ],
            notes: vec![],
            warnings: vec![],
        };
        let text = render(&t, Format::Csv);
        let mut r = csv::Reader::from_reader(text.as_bytes());
        assert_eq!(r.headers().unwrap().iter().collect::<Vec<_>>(), ["name", "x", "note"]);
        let rows: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[0].iter().collect::<Vec<_>>(), [awkward, "1.5", ""]);
        assert_eq!(rows[1].iter().collect::<Vec<_>>(), ["plain", "-2.0", "a,b"]);
        // Ordinary fields are written bare, as before the csv crate.
        assert!(text.starts_with("name,x,note\n"), "{text}");
        assert!(text.ends_with("plain,-2.0,\"a,b\"\n"), "{text}");
    }
}
