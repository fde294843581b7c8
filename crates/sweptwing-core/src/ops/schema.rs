//! One statement of every result's columns: name, unit, kind and meaning.
//!
//! Each record type states its columns once ([`Record::COLUMNS`]) and gives its rows as
//! [`Value`]s. The CLI's table, CSV and JSON, the Python results (attributes, `to_dict`, numpy
//! arrays) and `reproduce` all read this statement, so a column exists, is named and is typed in
//! one place. A value that is absent or not finite is [`Value::Null`]: `null` in JSON, an empty
//! CSV cell, `-` in a table, `None` in Python.

use std::borrow::Cow;
use std::string::String;
use std::vec::Vec;

/// What a column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A finite number.
    Float,
    /// A finite number or null.
    OptFloat,
    /// A whole number.
    Int,
    /// true or false.
    Bool,
    /// true, false or null.
    OptBool,
    /// A name (an enum's `as_str`).
    Text,
    /// A name or null.
    OptText,
}

impl Kind {
    /// Whether the column may hold nulls.
    pub fn nullable(self) -> bool {
        matches!(self, Kind::OptFloat | Kind::OptBool | Kind::OptText)
    }
}

/// One column of a record: its key (the CLI's JSON key and the Python attribute), unit and
/// meaning.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Column {
    /// Key, snake_case.
    pub name: &'static str,
    /// Unit (`"deg"`, `"m/s"`, `"U*"` for speeds per b ω_α, `""` for pure numbers).
    pub unit: &'static str,
    /// What it holds.
    pub kind: Kind,
    /// One line for people.
    pub doc: &'static str,
}

/// Shorthand for a column.
pub const fn col(name: &'static str, unit: &'static str, kind: Kind, doc: &'static str) -> Column {
    Column { name, unit, kind, doc }
}

/// Free-stream speed U* (every record of a run at one speed).
pub const SPEED: Column = col("speed", "U*", Kind::Float, "free-stream speed U/(b ω_α)");
/// U/U_L of a run given as U*, when the case has a flutter point.
pub const SPEED_RATIO: Column =
    col("speed_ratio", "", Kind::OptFloat, "U/U_L (null when the case has no flutter point)");
/// Whether a time-domain measurement settled.
pub const CONVERGED: Column = col("converged", "", Kind::Bool, "whether the transient settled before the τ limit");

/// Whether an LCO record's orbit lies within the model's validity
/// ([`crate::lco::within_validity`]: peak |θ| = |mean| + amplitude at most
/// [`crate::lco::MAX_VALID_PITCH_DEG`], small angles and attached flow).
pub const VALID: Column = col(
    "valid",
    "",
    Kind::Bool,
    "peak pitch |mean| + amplitude within the model's validity, 15° (small angles, attached flow)",
);

/// The warning of a sweep stopped before its end.
pub fn interrupted(done: usize, requested: usize, what: &str) -> Option<String> {
    (done < requested).then(|| std::format!("interrupted: {done} of {requested} {what} done"))
}

/// One cell.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A finite number.
    Float(f64),
    /// A whole number.
    Int(i64),
    /// A flag.
    Bool(bool),
    /// A name.
    Text(Cow<'static, str>),
    /// Absent, not applicable, or not finite.
    Null,
}

impl Value {
    /// A number; null when not finite (no NaN or inf ever leaves a record).
    pub fn float(x: f64) -> Self {
        if x.is_finite() { Value::Float(x) } else { Value::Null }
    }
    /// An optional number.
    pub fn opt(x: Option<f64>) -> Self {
        x.map_or(Value::Null, Value::float)
    }
    /// A count.
    pub fn int(n: impl TryInto<i64>) -> Self {
        n.try_into().map_or(Value::Null, Value::Int)
    }
    /// A static name.
    pub fn text(s: &'static str) -> Self {
        Value::Text(Cow::Borrowed(s))
    }
    /// An owned name.
    pub fn string(s: String) -> Self {
        Value::Text(Cow::Owned(s))
    }
    /// An optional flag.
    pub fn opt_bool(b: Option<bool>) -> Self {
        b.map_or(Value::Null, Value::Bool)
    }
    /// The number, when it is one.
    pub fn as_f64(&self) -> Option<f64> {
        match *self {
            Value::Float(x) => Some(x),
            Value::Int(n) => Some(n as f64),
            _ => None,
        }
    }
}

/// A result that is a table: its columns, stated once, and its rows.
pub trait Record {
    /// The columns, in output order.
    const COLUMNS: &'static [Column];
    /// Whether the record is one row (printed as one JSON object, Python scalars) rather than
    /// a table of rows (a JSON array, Python arrays).
    const SINGLE: bool = false;
    /// The rows; each has one value per column, in column order.
    fn rows(&self) -> Vec<Vec<Value>>;
    /// Notes for people (shown above a table, never in CSV or JSON).
    fn notes(&self) -> Vec<String> {
        Vec::new()
    }
    /// Warnings about the result (printed on stderr by the CLI, `warnings.warn` in Python).
    fn warnings(&self) -> Vec<String> {
        Vec::new()
    }
    /// The record as a [`Table`].
    fn table(&self) -> Table {
        Table {
            columns: Self::COLUMNS,
            single: Self::SINGLE,
            rows: self.rows(),
            notes: self.notes(),
            warnings: self.warnings(),
        }
    }
}

/// A record's statement and rows, for front ends that present any record the same way.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The columns.
    pub columns: &'static [Column],
    /// One row (an object) rather than rows (an array).
    pub single: bool,
    /// The rows.
    pub rows: Vec<Vec<Value>>,
    /// Notes for people.
    pub notes: Vec<String>,
    /// Warnings.
    pub warnings: Vec<String>,
}

impl Table {
    /// The index of a column by name.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c.name == name)
    }
    /// One column's values, top to bottom.
    pub fn column(&self, name: &str) -> Option<impl Iterator<Item = &Value>> {
        let i = self.index(name)?;
        Some(self.rows.iter().map(move |r| &r[i]))
    }
}
