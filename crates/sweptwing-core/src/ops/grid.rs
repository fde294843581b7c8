//! Grid sweeps: the flutter point (and optionally the LCO) over the Cartesian product of
//! case-field axes, the engine of Python's distributed sweeps.

use super::schema::{Column, Kind::*, Record, Table, Value, col};
use crate::case::Case;
use crate::control::Control;
use crate::error::Error;
use crate::sweep::{GridRow, Quantity};
use std::string::String;
use std::vec::Vec;

/// A grid sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct GridRequest {
    /// The axes: a numeric case field (TOML key or keyword) and its values; C order, the last
    /// axis varies fastest.
    pub axes: Vec<(String, Vec<f64>)>,
    /// What each point computes.
    pub quantity: Quantity,
}

/// One row per grid point, in grid order.
#[derive(Debug, Clone, PartialEq)]
pub struct GridRecord {
    /// The axes' field names, as given.
    pub axes: Vec<String>,
    /// The points done.
    pub rows: Vec<GridRow>,
    /// What each point computed.
    pub quantity: Quantity,
}

/// The columns of a grid point after its axis values: the flutter point, then the LCO.
const GRID_COLUMNS: [Column; 15] = [
    col("kind", "", Text, "flutter, divergence or stable (up to the search limit)"),
    col("speed", "U*", Float, "flutter speed U/(b ω_α)"),
    col("speed_normal", "U*", Float, "U* cos Λ"),
    col("frequency_ratio", "", Float, "ω/ω_α at flutter"),
    col("velocity_m_s", "m/s", OptFloat, "flutter speed in m/s (null without a reference)"),
    col("frequency_rad_s", "rad/s", OptFloat, "flutter frequency in rad/s (null without [wing.dimensional])"),
    col("frequency_hz", "Hz", OptFloat, "flutter frequency in Hz (null without [wing.dimensional])"),
    col("lco_kind", "", Text, "what the motion settles into at the point's speed ratio"),
    col("amplitude_deg", "deg", OptFloat, "half the peak-to-peak of θ"),
    col("mean_deg", "deg", OptFloat, "time-averaged θ"),
    col("plunge_amplitude", "b", OptFloat, "half the peak-to-peak of ξ"),
    col("lco_frequency_ratio", "", OptFloat, "ω/ω_α of the oscillation"),
    col("period_k", "", Int, "distinct pitch maxima per period"),
    col("converged", "", Bool, "whether the transient settled before the τ limit"),
    super::schema::VALID,
];

/// The flutter columns alone.
const FLUTTER_COLUMNS: usize = 7;

impl GridRecord {
    /// The values of axis `k`, one per row.
    pub fn axis(&self, k: usize) -> impl Iterator<Item = f64> + '_ {
        self.rows.iter().map(move |r| r.values[k])
    }
}

impl Record for GridRecord {
    const COLUMNS: &'static [Column] = &GRID_COLUMNS;
    fn rows(&self) -> Vec<Vec<Value>> {
        self.rows
            .iter()
            .map(|r| {
                let f = &r.flutter;
                let mut row = std::vec![
                    Value::text(f.kind.as_str()),
                    Value::float(f.speed),
                    Value::float(f.speed_normal),
                    Value::float(f.frequency_ratio),
                    Value::opt(f.velocity_m_s),
                    Value::opt(f.frequency_rad_s),
                    Value::opt(f.frequency_hz),
                ];
                if let Some(l) = &r.lco {
                    let divergent = l.kind == crate::lco::LcoKind::Divergent;
                    let unless = |x: f64| if divergent { Value::Null } else { Value::float(x) };
                    row.extend([
                        Value::text(l.kind.as_str()),
                        unless(l.amplitude_deg),
                        unless(l.mean_deg),
                        unless(l.plunge_amplitude),
                        Value::opt(l.frequency_ratio),
                        Value::int(l.period_k),
                        Value::Bool(l.converged),
                        Value::Bool(crate::lco::within_validity(l.amplitude_deg, l.mean_deg)),
                    ]);
                }
                row
            })
            .collect()
    }
    /// The flutter columns alone for a flutter grid; with the LCO columns for an LCO grid.
    fn table(&self) -> Table {
        let columns = match self.quantity {
            Quantity::Flutter => &GRID_COLUMNS[..FLUTTER_COLUMNS],
            Quantity::Lco { .. } => &GRID_COLUMNS[..],
        };
        Table { columns, single: false, rows: self.rows(), notes: Vec::new(), warnings: Vec::new() }
    }
}

/// The grid sweep, in parallel; rows in grid order whatever the thread count.
pub fn grid(case: &Case, request: &GridRequest, control: &Control<'_>) -> Result<GridRecord, Error> {
    for (name, _) in &request.axes {
        if !crate::fields::field(name).is_some_and(|f| f.is_number()) {
            return Err(Error::UnknownField { field: "axis" });
        }
    }
    let axes: Vec<(&str, &[f64])> = request.axes.iter().map(|(n, v)| (n.as_str(), v.as_slice())).collect();
    let rows = crate::sweep::grid_sweep(case, &axes, request.quantity, control)?;
    Ok(GridRecord { axes: request.axes.iter().map(|(n, _)| n.clone()).collect(), rows, quantity: request.quantity })
}
