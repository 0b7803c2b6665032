//! Parameter maps: one scenario run over a grid of two fields' values (x fastest), keeping
//! each run's summary figures; a sweep is its one-axis case. The base scenario is read once;
//! each point sets its numbers on the base's JSON and is validated, then run summary-only.
//!
//! Natively the points may run on every core (`map_with`, given a parallel `for_each`): each
//! point is independent and written to its own slot, so the map is the same on 1 thread or N.

use crate::error::{Error, Result};
use crate::output::{StopReason, Summary, WarningCode};
use crate::scenario::Scenario;
use serde::Serialize;
use std::collections::BTreeMap;

/// Most points one map may have (nx·ny).
pub const MAX_MAP_POINTS: usize = 250_000;
/// Most values one axis may have.
pub const MAX_AXIS_VALUES: usize = 10_000;

/// The key that sets the tendon stiffness [N/m] whichever the model (see
/// [`Scenario::with_tendon_stiffness`]).
pub const TENDON_STIFFNESS_KEY: &str = "tendon_stiffness";

/// One axis: a field (`key` as in `--set`, or [`TENDON_STIFFNESS_KEY`]) and its values.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Axis {
    pub key: String,
    pub values: Vec<f64>,
}

/// The summary's figures every point reports (NaN where a point did not run, or for a figure
/// its system lacks), in this order; then the system's own figures (`Summary::figures`).
pub const FIGURES: [&str; 17] = [
    "power_amplification",
    "peak_mass_power",
    "peak_muscle_power",
    "norm_peak_muscle_power",
    "muscle_work",
    "peak_tendon_force",
    "peak_muscle_force",
    "time_to_90_percent_force",
    "time_of_peak_force",
    "time_of_peak_muscle_power",
    "peak_muscle_velocity",
    "peak_mass_velocity",
    "min_muscle_length",
    "final_muscle_length",
    "final_tendon_force",
    "final_mass_position",
    "stop_time",
];

fn figures_of(s: &Summary) -> [f64; FIGURES.len()] {
    let or_nan = |x: Option<f64>| x.unwrap_or(f64::NAN);
    [
        or_nan(s.power_amplification),
        or_nan(s.peak_mass_power),
        s.peak_muscle_power,
        s.norm_peak_muscle_power,
        s.muscle_work,
        s.peak_tendon_force,
        s.peak_muscle_force,
        or_nan(s.time_to_90_percent_force),
        s.time_of_peak_force,
        s.time_of_peak_muscle_power,
        s.peak_muscle_velocity,
        or_nan(s.peak_mass_velocity),
        s.min_muscle_length,
        s.final_muscle_length,
        s.final_tendon_force,
        or_nan(s.final_mass_position),
        s.stop_time,
    ]
}

/// The figures of every point, x fastest: point (i, j) is at `j·nx + i`.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Map {
    pub nx: usize,
    pub ny: usize,
    pub x: Option<Axis>,
    pub y: Option<Axis>,
    /// Each figure of [`FIGURES`], then the system's own, one value per point.
    pub figures: BTreeMap<&'static str, Vec<f64>>,
    /// Each point's stop reason (None where it could not run).
    pub stop_reason: Vec<Option<StopReason>>,
    /// Each point's warning codes.
    pub warnings: Vec<Vec<WarningCode>>,
    /// Why a point could not run (None where it ran).
    pub error: Vec<Option<String>>,
}

/// One point's outcome.
pub type Point = std::result::Result<Summary, String>;

fn axis_error(field: &str, value: String, allowed: String) -> Error {
    Error::InvalidField { field: field.into(), value, unit: "", allowed }
}

/// Check the axes' sizes and values (finite), before any point runs.
pub fn check_axes(x: &Axis, y: Option<&Axis>) -> Result<(usize, usize)> {
    for (name, axis) in [("map.x", Some(x)), ("map.y", y)] {
        let Some(axis) = axis else { continue };
        if axis.key.trim().is_empty() {
            return Err(axis_error(&format!("{name}.key"), "\"\"".into(), "must name a scenario field as --set does (e.g. k_se, mass, tau)".into()));
        }
        if axis.values.is_empty() || axis.values.len() > MAX_AXIS_VALUES {
            return Err(axis_error(&format!("{name}.values"), format!("{} values", axis.values.len()), format!("must have 1 to {MAX_AXIS_VALUES} values")));
        }
        if let Some(bad) = axis.values.iter().find(|v| !v.is_finite()) {
            return Err(axis_error(&format!("{name}.values"), format!("{bad}"), "must be finite numbers".into()));
        }
    }
    if let Some(y) = y {
        if y.key.trim() == x.key.trim() {
            return Err(axis_error("map.y.key", format!("\"{}\"", y.key), "must differ from map.x.key".into()));
        }
    }
    let (nx, ny) = (x.values.len(), y.map_or(1, |y| y.values.len()));
    if nx * ny > MAX_MAP_POINTS {
        return Err(axis_error("map", format!("{nx} × {ny} = {} points", nx * ny), format!("must have at most {MAX_MAP_POINTS} points")));
    }
    Ok((nx, ny))
}

/// The base scenario, read once, and the axes: what each point is made from.
pub struct Grid<'a> {
    base: &'a Scenario,
    value: serde_json::Value,
    x: &'a Axis,
    y: Option<&'a Axis>,
    pub nx: usize,
    pub ny: usize,
}

impl<'a> Grid<'a> {
    pub fn new(base: &'a Scenario, x: &'a Axis, y: Option<&'a Axis>) -> Result<Self> {
        // a value no field takes (NaN, ±∞) is named by its field, unit and range, as `--set` names it
        for axis in std::iter::once(x).chain(y) {
            if let Some(&bad) = axis.values.iter().find(|v| !v.is_finite()).filter(|_| axis.key.trim() != TENDON_STIFFNESS_KEY) {
                base.with_number(&axis.key, bad)?;
            }
        }
        let (nx, ny) = check_axes(x, y)?;
        Ok(Grid { base, value: base.to_value(), x, y, nx, ny })
    }

    /// The scenario of point `k` (= j·nx + i). An error is the request's (the field does not
    /// take the value), not the point's.
    pub fn scenario(&self, k: usize) -> Result<Scenario> {
        let (i, j) = (k % self.nx, k / self.nx);
        let mut sets: Vec<(&str, f64)> = vec![(self.x.key.as_str(), self.x.values[i])];
        if let Some(y) = self.y {
            sets.push((y.key.as_str(), y.values[j]));
        }
        // the tendon stiffness goes last: for Millard it is a strain that depends on F0 and l_ts
        sets.sort_by_key(|(key, _)| key.trim() == TENDON_STIFFNESS_KEY);
        let stiffness = sets.last().filter(|(key, _)| key.trim() == TENDON_STIFFNESS_KEY).map(|&(_, v)| v);
        if let Some(stiffness) = stiffness {
            sets.pop();
            let scenario = if sets.is_empty() { self.base.clone() } else { Scenario::value_with_numbers(&self.value, &sets)? };
            return scenario.with_tendon_stiffness(stiffness);
        }
        Scenario::value_with_numbers(&self.value, &sets)
    }

    /// Run point `k`: Err(request error) if its field refuses the value; Ok(Err(text)) if the
    /// run could not start.
    pub fn run(&self, k: usize) -> Result<Point> {
        let scenario = self.scenario(k)?;
        Ok(crate::summarize(&scenario).map_err(|e| e.to_string()))
    }

    /// Gather the points' outcomes (in point order) into a map.
    pub fn collect(&self, points: Vec<Point>) -> Map {
        let n = points.len();
        let mut figures: BTreeMap<&'static str, Vec<f64>> = FIGURES.iter().map(|&name| (name, Vec::with_capacity(n))).collect();
        let mut out = Map { nx: self.nx, ny: self.ny, x: Some(self.x.clone()), y: self.y.cloned(), ..Map::default() };
        for (k, point) in points.iter().enumerate() {
            match point {
                Ok(s) => {
                    for (name, value) in FIGURES.iter().zip(figures_of(s)) {
                        if let Some(v) = figures.get_mut(name) {
                            v.push(value);
                        }
                    }
                    // the system's figures: a new name starts with NaN for the points before it
                    for (&name, &value) in &s.figures {
                        let column = figures.entry(name).or_insert_with(|| vec![f64::NAN; k]);
                        column.resize(k, f64::NAN);
                        column.push(value);
                    }
                    out.stop_reason.push(Some(s.stop_reason));
                    out.warnings.push(s.warnings.iter().map(|w| w.code).collect());
                    out.error.push(None);
                }
                Err(e) => {
                    out.stop_reason.push(None);
                    out.warnings.push(Vec::new());
                    out.error.push(Some(e.clone()));
                }
            }
            for values in figures.values_mut() {
                values.resize(k + 1, f64::NAN);
            }
        }
        out.figures = figures;
        out
    }
}

/// Run `scenario` over the grid of `x` and `y` (x fastest), one point after another.
pub fn map(scenario: &Scenario, x: &Axis, y: Option<&Axis>) -> Result<Map> {
    let grid = Grid::new(scenario, x, y)?;
    let points = (0..grid.nx * grid.ny).map(|k| grid.run(k)).collect::<Result<Vec<_>>>()?;
    Ok(grid.collect(points))
}

/// Axis values from `FROM:TO:N[:log]` (N evenly spaced values from FROM to TO, inclusive; `log`
/// spaces them evenly in log, both ends > 0). `field` names the option in errors.
pub fn parse_range(field: &str, text: &str) -> Result<Vec<f64>> {
    let bad = |allowed: String| axis_error(field, format!("\"{text}\""), allowed);
    let syntax = "must be FROM:TO:N or FROM:TO:N:log (e.g. 100:10000:40:log)";
    let parts: Vec<&str> = text.split(':').map(str::trim).collect();
    if !(parts.len() == 3 || parts.len() == 4) {
        return Err(bad(syntax.into()));
    }
    let number = |s: &str, what: &str| s.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| bad(format!("{what} \"{s}\" must be a finite number; {syntax}")));
    let (from, to) = (number(parts[0], "FROM")?, number(parts[1], "TO")?);
    let n: usize = parts[2].parse().map_err(|_| bad(format!("N \"{}\" must be a whole number from 1 to {MAX_AXIS_VALUES}", parts[2])))?;
    if n == 0 || n > MAX_AXIS_VALUES {
        return Err(bad(format!("N = {n} must be from 1 to {MAX_AXIS_VALUES}")));
    }
    let log = match parts.get(3) {
        None => false,
        Some(&"log") => true,
        Some(other) => return Err(bad(format!("the fourth part \"{other}\" must be \"log\" or absent; {syntax}"))),
    };
    axis_values(from, to, n, log).map_err(|e| bad(e.to_string()))
}

/// N values from `from` to `to` inclusive, evenly spaced (in log when `log`; both ends > 0):
/// the values of `FROM:TO:N[:log]`, the page's and the CLI's alike.
pub fn axis_values(from: f64, to: f64, n: usize, log: bool) -> Result<Vec<f64>> {
    let bad = |allowed: &str| axis_error("axis", format!("{from}:{to}:{n}{}", if log { ":log" } else { "" }), allowed.into());
    if !(from.is_finite() && to.is_finite()) {
        return Err(bad("FROM and TO must be finite numbers"));
    }
    if n == 0 || n > MAX_AXIS_VALUES {
        return Err(bad("N must be from 1 to 10000"));
    }
    if log && !(from > 0.0 && to > 0.0) {
        return Err(bad("a log axis needs FROM > 0 and TO > 0"));
    }
    if n == 1 {
        return Ok(vec![from]);
    }
    let (a, b) = if log { (ln(from), ln(to)) } else { (from, to) };
    Ok((0..n)
        .map(|i| {
            // the ends exactly as given
            if i == 0 {
                return from;
            }
            if i == n - 1 {
                return to;
            }
            let v = a + (b - a) * i as f64 / (n - 1) as f64;
            if log { crate::math::exp(v) } else { v }
        })
        .collect())
}

/// ln x for a finite x > 0, the same bits natively and in wasm (whose `f64::ln`/`exp` are not
/// the platform's): Newton on the crate's own exp, y ← y − 1 + x·e^(−y), from the binary
/// exponent, to a fixed point (or 100 steps).
fn ln(x: f64) -> f64 {
    let exponent = ((x.to_bits() >> 52) & 0x7ff) as i64 - 1023;
    let mut y = exponent as f64 * std::f64::consts::LN_2;
    for _ in 0..100 {
        let next = y - 1.0 + x / crate::math::exp(y);
        if next == y {
            break;
        }
        y = next;
    }
    y
}

impl Map {
    /// The names of the figures, in column order: [`FIGURES`] first, then the system's.
    pub fn figure_names(&self) -> Vec<&'static str> {
        let mut names: Vec<&'static str> = FIGURES.iter().copied().filter(|n| self.figures.contains_key(n)).collect();
        names.extend(self.figures.keys().copied().filter(|n| !FIGURES.contains(n)));
        names
    }

    /// CSV: a header (the axes' keys, the figures, `stop_reason`), then one row per point, x
    /// fastest; numbers in shortest round-trip form, NaN where a point has no value, the stop
    /// reason's code (empty where the point did not run).
    pub fn to_csv(&self, figures: &[&str]) -> String {
        use std::fmt::Write;
        let axes: Vec<&Axis> = self.x.iter().chain(self.y.iter()).collect();
        let mut out = String::new();
        let header: Vec<&str> = axes.iter().map(|a| a.key.as_str()).chain(figures.iter().copied()).chain(["stop_reason"]).collect();
        out.push_str(&header.join(","));
        out.push('\n');
        let columns: Vec<&[f64]> = figures.iter().map(|name| self.figures.get(name).map_or(&[][..], |v| &v[..])).collect();
        for k in 0..self.nx * self.ny {
            let (i, j) = (k % self.nx, k / self.nx);
            let mut cells: Vec<String> = Vec::with_capacity(header.len());
            cells.push(format!("{:?}", axes[0].values[i]));
            if let Some(y) = axes.get(1) {
                cells.push(format!("{:?}", y.values[j]));
            }
            for column in &columns {
                cells.push(column.get(k).map_or_else(|| "NaN".into(), |v| format!("{v:?}")));
            }
            // (the code as the JSON has it: time_limit, unstable, ...)
            cells.push(self.stop_reason[k].and_then(|s| serde_json::to_string(&s).ok()).map_or(String::new(), |s| s.trim_matches('"').to_string()));
            let _ = writeln!(out, "{}", cells.join(","));
        }
        out
    }
}
