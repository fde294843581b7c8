//! Results as tables for people, CSV and JSON for programs.

use serde_json::{Map, Value};
use std::fmt::Write as _;
use std::io::Write;

/// Output format of every printing command.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Aligned columns for people.
    Table,
    /// One JSON object (single results) or an array of objects (rows).
    Json,
    /// Comma-separated values with a header.
    Csv,
}

/// A result: named columns, one or more rows. `single` results print as one JSON object.
pub struct Table {
    pub columns: Vec<&'static str>,
    pub rows: Vec<Vec<Value>>,
    pub single: bool,
    /// Lines printed above a people's table (never in CSV or JSON).
    pub notes: Vec<String>,
}

impl Table {
    pub fn new(columns: Vec<&'static str>) -> Self {
        Self { columns, rows: Vec::new(), single: false, notes: Vec::new() }
    }

    pub fn push(&mut self, row: Vec<Value>) {
        debug_assert_eq!(row.len(), self.columns.len());
        self.rows.push(row);
    }

    pub fn render(&self, format: Format) -> String {
        match format {
            Format::Json => self.json(),
            Format::Csv => self.csv(),
            Format::Table if self.single => self.key_value(),
            Format::Table => self.aligned(),
        }
    }

    fn objects(&self) -> Vec<Value> {
        self.rows
            .iter()
            .map(|r| {
                let m: Map<String, Value> =
                    self.columns.iter().zip(r).map(|(k, v)| ((*k).to_string(), v.clone())).collect();
                Value::Object(m)
            })
            .collect()
    }

    fn json(&self) -> String {
        let mut objs = self.objects();
        let v = if self.single && objs.len() == 1 { objs.remove(0) } else { Value::Array(objs) };
        let mut s = serde_json::to_string_pretty(&v).expect("JSON values serialise");
        s.push('\n');
        s
    }

    fn csv(&self) -> String {
        let mut s = self.columns.join(",");
        s.push('\n');
        for r in &self.rows {
            let cells: Vec<String> = r.iter().map(csv_cell).collect();
            s.push_str(&cells.join(","));
            s.push('\n');
        }
        s
    }

    fn aligned(&self) -> String {
        let cells: Vec<Vec<String>> = self.rows.iter().map(|r| r.iter().map(human).collect()).collect();
        let mut widths: Vec<usize> = self.columns.iter().map(|c| c.len()).collect();
        for r in &cells {
            for (w, c) in widths.iter_mut().zip(r) {
                *w = (*w).max(c.len());
            }
        }
        let mut s = String::new();
        for n in &self.notes {
            let _ = writeln!(s, "{n}");
        }
        let head: Vec<String> = self.columns.iter().zip(&widths).map(|(c, w)| format!("{c:>w$}")).collect();
        let _ = writeln!(s, "{}", head.join("  "));
        for r in &cells {
            let line: Vec<String> = r.iter().zip(&widths).map(|(c, w)| format!("{c:>w$}")).collect();
            let _ = writeln!(s, "{}", line.join("  "));
        }
        s
    }

    fn key_value(&self) -> String {
        let w = self.columns.iter().map(|c| c.len()).max().unwrap_or(0);
        let mut s = String::new();
        for n in &self.notes {
            let _ = writeln!(s, "{n}");
        }
        for r in &self.rows {
            for (k, v) in self.columns.iter().zip(r) {
                let _ = writeln!(s, "{k:<w$}  {}", human(v));
            }
        }
        s
    }
}

fn csv_cell(v: &Value) -> String {
    match v {
        Value::Null => String::new(),
        Value::String(s) if s.contains([',', '"', '\n']) => format!("\"{}\"", s.replace('"', "\"\"")),
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// Seven significant digits for people; full precision stays in CSV and JSON.
fn human(v: &Value) -> String {
    match v {
        Value::Null => "-".into(),
        Value::String(s) => s.clone(),
        Value::Number(n) => match n.as_f64() {
            Some(x) if n.is_f64() => sig(x, 7),
            _ => n.to_string(),
        },
        other => other.to_string(),
    }
}

fn sig(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    // Short numbers (30, 0.165) print as they are; long ones are rounded.
    let shortest = format!("{x}");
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

/// A number, or null when absent or not finite (JSON has no NaN).
pub fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

pub fn opt(x: Option<f64>) -> Value {
    x.map_or(Value::Null, num)
}

pub fn text(s: impl Into<String>) -> Value {
    Value::String(s.into())
}

/// Writes to the file or, for `-` or none, to stdout.
pub fn emit(path: Option<&str>, content: &str) -> Result<(), crate::CliError> {
    match path {
        None | Some("-") => {
            let mut out = std::io::stdout().lock();
            // A closed pipe (e.g. `| head`) is not an error of ours.
            let _ = out.write_all(content.as_bytes()).and_then(|_| out.flush());
            Ok(())
        }
        Some(p) => std::fs::write(p, content).map_err(|e| crate::CliError::input(format!("{p}: cannot write: {e}"))),
    }
}
