//! Classic muscle experiments: named protocols that run a family of scenarios on a base
//! scenario's muscle and derive the points an experimenter would measure, with the model curve
//! they are compared with.
//!
//! - [`force_velocity`]: afterloaded isotonic contractions (Hill's curve);
//! - [`force_length`]: isometric contractions at many lengths;
//! - [`quick_release`]: a tetanus, then releases to a set of loads (the series elasticity);
//! - [`work_loop`]: sinusoidal length with a phase-locked pulse train (Josephson);
//! - [`stretch_shortening`]: shortening with and without an active prestretch.
//!
//! Each takes the base scenario's model (with its parameters) and integrator; the protocol sets
//! the system, the excitation and the run length. Forces [N], lengths [m], velocities [m/s,
//! shortening positive], work [J]; `norm_` columns in F0 and l_opt.

pub mod force_length;
pub mod force_velocity;
pub mod quick_release;
pub mod stretch_shortening;
pub mod work_loop;

use crate::activation::Excitation;
use crate::error::{Error, Result};
use crate::muscles::{AnyMuscle, Muscle};
use crate::output::{Run, Summary};
use crate::scenario::{Architecture, Model, Scenario, System};
use serde::Serialize;

/// One column of an experiment's derived table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TableColumn {
    pub name: &'static str,
    pub unit: &'static str,
    pub values: Vec<f64>,
}

/// A model curve the measured points are drawn over.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Curve {
    pub name: &'static str,
    pub x_name: &'static str,
    pub x_unit: &'static str,
    pub y_name: &'static str,
    pub y_unit: &'static str,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

/// One run of the family the page draws (a label, and its run).
#[derive(Clone, Debug)]
pub struct Trace {
    pub label: String,
    pub run: Run,
}

/// What an experiment measured.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub name: &'static str,
    /// What the experiment measures and how (the definitions behind the table).
    pub definition: &'static str,
    pub table: Vec<TableColumn>,
    /// Columns of the table to plot, as (x, y) pairs, each over the curve of the same index.
    pub plots: Vec<(&'static str, &'static str)>,
    pub curves: Vec<Curve>,
    /// Every run's summary, in the order of the table's rows (a work loop: one per phase).
    pub summaries: Vec<Summary>,
    pub traces: Vec<Trace>,
}

impl Outcome {
    /// A table column by name.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.table.iter().find(|c| c.name == name).map(|c| c.values.as_slice())
    }

    /// The derived table as CSV (a header row of names, a `#` row of units).
    pub fn to_csv(&self) -> String {
        let mut out = self.table.iter().map(|c| c.name).collect::<Vec<_>>().join(",");
        out.push_str("\n# unit: ");
        out.push_str(&self.table.iter().map(|c| if c.unit.is_empty() { "-" } else { c.unit }).collect::<Vec<_>>().join(","));
        out.push('\n');
        let rows = self.table.first().map_or(0, |c| c.values.len());
        for row in 0..rows {
            let line: Vec<String> = self.table.iter().map(|c| format!("{:?}", c.values[row])).collect();
            out.push_str(&line.join(","));
            out.push('\n');
        }
        out
    }

    /// The table, the curves, the definition and every run's summary as JSON.
    pub fn to_json_value(&self) -> serde_json::Value {
        serde_json::json!({
            "experiment": self.name,
            "definition": self.definition,
            "table": self.table,
            "plots": self.plots,
            "curves": self.curves,
            "summaries": self.summaries,
            "traces": self.traces.iter().map(|t| t.label.clone()).collect::<Vec<_>>(),
        })
    }
}

/// An experiment: its name, a line on what it does, and its protocol.
pub struct Experiment {
    pub name: &'static str,
    pub description: &'static str,
    pub run: fn(&Scenario) -> Result<Outcome>,
    /// An experiment whose runs are independent rows (no figure across them): how many, and
    /// the protocol over a range of them. The outcomes of consecutive ranges, their table
    /// columns, summaries and traces concatenated, are `run`'s (the page splits such a family
    /// across workers).
    pub parts: Option<(usize, fn(&Scenario, std::ops::Range<usize>) -> Result<Outcome>)>,
}

/// Registration: every experiment, by name.
pub const EXPERIMENTS: [Experiment; 5] = [
    Experiment { name: "force-velocity", description: force_velocity::DESCRIPTION, run: force_velocity::run, parts: Some((force_velocity::LOADS, force_velocity::run_part)) },
    Experiment { name: "force-length", description: force_length::DESCRIPTION, run: force_length::run, parts: Some((force_length::LENGTHS, force_length::run_part)) },
    Experiment { name: "quick-release", description: quick_release::DESCRIPTION, run: quick_release::run, parts: None },
    Experiment { name: "work-loop", description: work_loop::DESCRIPTION, run: work_loop::run, parts: Some((work_loop::PHASES, work_loop::run_part)) },
    Experiment { name: "stretch-shortening", description: stretch_shortening::DESCRIPTION, run: stretch_shortening::run, parts: None },
];

/// The experiments' names.
pub fn names() -> Vec<&'static str> {
    EXPERIMENTS.iter().map(|e| e.name).collect()
}

/// The experiment `name`, or the error naming the experiments.
fn find(name: &str) -> Result<&'static Experiment> {
    EXPERIMENTS.iter().find(|e| e.name == name).ok_or_else(|| Error::InvalidField {
        field: "experiment".into(),
        value: format!("\"{name}\""),
        unit: "",
        allowed: format!("must be one of {}", names().join(", ")),
    })
}

/// Run the experiment `name` on the base scenario.
pub fn run(name: &str, base: &Scenario) -> Result<Outcome> {
    (find(name)?.run)(base)
}

/// How many independent runs (rows) the experiment `name` can be split into; 0 if it cannot.
pub fn parts(name: &str) -> Result<usize> {
    Ok(find(name)?.parts.map_or(0, |(count, _)| count))
}

/// The rows `range` of the experiment `name` (see [`Experiment::parts`]); one that cannot be
/// split runs whole whatever the range.
pub fn run_part(name: &str, base: &Scenario, range: std::ops::Range<usize>) -> Result<Outcome> {
    let experiment = find(name)?;
    match experiment.parts {
        Some((_, part)) => part(base, range),
        None => (experiment.run)(base),
    }
}

// ---- what the protocols share -----------------------------------------------------------------

/// The base scenario's muscle, its architecture, and a scenario on `system` with `excitation`
/// run to `t_end` (the base's integrator and model otherwise).
struct Protocol {
    base: Scenario,
    muscle: AnyMuscle,
    architecture: Architecture,
}

impl Protocol {
    fn new(base: &Scenario) -> Protocol {
        let muscle = AnyMuscle::from_model(&base.model, base.t_end);
        Protocol { architecture: muscle.architecture(), muscle, base: base.clone() }
    }

    /// The base scenario on another system, excitation and length of run, validated as any.
    fn scenario(&self, system: System, excitation: Option<Excitation>, t_end: f64) -> Result<Scenario> {
        let mut scenario = self.base.clone();
        scenario.system = system;
        scenario.t_end = t_end;
        // the protocol runs until its own end, not to a stop length
        scenario.stop_norm_muscle_length = None;
        if let Some(excitation) = excitation {
            match &mut scenario.model {
                Model::Course(p) => p.excitation = excitation,
                Model::Millard(m) => m.excitation = excitation,
                Model::Huxley(p) => p.excitation = excitation,
            }
        }
        // validated again: the protocol's lengths must suit the muscle
        Scenario::from_value(&scenario.to_value())
    }

    fn simulate(&self, system: System, excitation: Option<Excitation>, t_end: f64) -> Result<Run> {
        crate::simulate(&self.scenario(system, excitation, t_end)?)
    }

    /// The path on which the relaxed fiber is at `norm_length` optimal lengths [m].
    fn rest_path(&self, norm_length: f64) -> f64 {
        self.muscle.path_length_at_rest(norm_length * self.architecture.optimal_length)
    }
}

/// `count` values evenly from `from` to `to`.
fn evenly(from: f64, to: f64, count: usize) -> Vec<f64> {
    (0..count).map(|i| from + (to - from) * i as f64 / (count - 1).max(1) as f64).collect()
}

fn column(name: &'static str, unit: &'static str, values: Vec<f64>) -> TableColumn {
    TableColumn { name, unit, values }
}

/// A run's column by name (empty if the run lacks it).
fn series<'a>(run: &'a Run, name: &str) -> &'a [f64] {
    run.column(name).unwrap_or(&[])
}

/// The net work delivered to the path over [from, to] [J]: the `path_work` column's change,
/// interpolated linearly at the ends.
fn work_between(run: &Run, from: f64, to: f64) -> f64 {
    let (time, work) = (series(run, "time"), series(run, "path_work"));
    let at = |t: f64| {
        let i = time.partition_point(|&x| x < t).clamp(1, time.len().saturating_sub(1).max(1));
        if time.len() < 2 {
            return work.first().copied().unwrap_or(0.0);
        }
        let (t0, t1) = (time[i - 1], time[i]);
        let fraction = if t1 > t0 { ((t - t0) / (t1 - t0)).clamp(0.0, 1.0) } else { 1.0 };
        work[i - 1] + fraction * (work[i] - work[i - 1])
    };
    at(to) - at(from)
}
