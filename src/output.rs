//! A run's result: named columns (one value per output sample) and a summary.

use crate::integrate::StepStats;
use crate::muscles::millard::musculotendon::Equilibrium;
use serde::Serialize;

/// A column's name, unit and meaning. Units are SI unless the name starts with `norm_`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ColumnInfo {
    pub name: &'static str,
    pub unit: &'static str,
    pub description: &'static str,
}

/// A column's entry.
const fn column(name: &'static str, unit: &'static str, description: &'static str) -> ColumnInfo {
    ColumnInfo { name, unit, description }
}

/// The columns of every run, in output order: time, then what every muscle model gives. The
/// model's own columns follow, then the system's (see `Muscle::columns`, `System::columns`).
pub const COMMON_COLUMNS: [ColumnInfo; 20] = [
    column("time", "s", "simulated time"),
    column("excitation", "-", "neural excitation u"),
    column("activation", "-", "activation (α for the course model)"),
    column("muscle_force", "N", "force along the muscle fiber (contractile + passive + damping)"),
    column("tendon_force", "N", "tendon (series-elastic) force"),
    column("muscle_length", "m", "muscle (fiber) length"),
    column("tendon_length", "m", "tendon length"),
    column("musculotendon_length", "m", "musculotendon length"),
    column("muscle_velocity", "m/s", "fiber velocity, positive when shortening"),
    column("muscle_power", "W", "power produced by the muscle, muscle_force × muscle_velocity"),
    column("tendon_power", "W", "power released by the tendon (positive when it recoils)"),
    column("muscle_work", "J", "cumulative work done by the muscle fiber"),
    column("ce_work", "J", "cumulative work of the active contractile element alone"),
    column("tendon_energy", "J", "elastic energy stored in the tendon"),
    column("norm_muscle_length", "Lo", "muscle length / optimal length"),
    column("norm_muscle_force", "F0max", "muscle force / maximum isometric force"),
    column("norm_muscle_velocity", "Lo/s", "muscle velocity / optimal length, positive when shortening"),
    column("norm_muscle_power", "F0max·Lo/s", "muscle power / (F0max × Lo)"),
    column("active_force_length_multiplier", "-", "active force-length multiplier fL"),
    column("force_velocity_multiplier", "-", "force-velocity multiplier fV"),
];

/// A column of a run: its entry in [`COMMON_COLUMNS`] or in a model's or system's list.
pub type Column = &'static ColumnInfo;

/// Every column a run can produce: the common ones, then each registered model's and system's.
pub fn all_columns() -> Vec<Column> {
    let mut out: Vec<Column> = COMMON_COLUMNS.iter().collect();
    for c in crate::muscles::all_columns().into_iter().chain(crate::systems::all_columns()) {
        if !out.contains(&c) {
            out.push(c);
        }
    }
    out
}

/// Why a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// Reached t_end.
    TimeLimit,
    /// The muscle shortened to the scenario's `stop_norm_muscle_length`.
    MinMuscleLength,
    /// Reached `max_steps` before t_end.
    StepCap,
    /// The adaptive step fell below its minimum.
    StepTooSmall,
    /// The fixed-step solution diverged (non-finite or growing oscillation); see the summary's warning.
    Unstable,
    /// The system left its range (a joint reached an angle limit).
    JointLimit,
}

impl StopReason {
    pub const ALL: [StopReason; 6] = [StopReason::TimeLimit, StopReason::MinMuscleLength, StopReason::StepCap, StopReason::StepTooSmall, StopReason::Unstable, StopReason::JointLimit];

    pub fn describe(self) -> &'static str {
        match self {
            StopReason::TimeLimit => "reached t_end",
            StopReason::MinMuscleLength => "muscle shortened to the stop length",
            StopReason::StepCap => "reached the step cap before t_end",
            StopReason::StepTooSmall => "the adaptive step became too small",
            StopReason::Unstable => "the fixed-step solution became unstable",
            StopReason::JointLimit => "the joint reached an angle limit",
        }
    }
}

/// What a warning is about: a stable code the page and scripts can decide on, whatever the
/// wording of the message.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WarningCode {
    /// A fixed-step solution went unstable or non-finite: its numbers are an integrator artefact.
    Unstable,
    /// The muscle cannot lift (or hold) its load: the load's motion comes from gravity.
    CannotLift,
    /// The fiber was held at its minimum-length clamp.
    FiberClamped,
    /// With a rigid tendon the path was driven below the shortest fiber: the run stopped there.
    RigidPathOverrun,
    /// The static equilibrium lies below the minimum fiber length.
    EquilibriumAtBound,
    /// The force-state formulation met a slack tendon.
    SlackTendon,
    /// The energy balance is off: the step or the tolerance is too coarse.
    EnergyBalance,
    /// The adaptive step fell below its minimum.
    StepTooSmall,
    /// An adaptive run's rows are too sparse for its peaks.
    SparseOutput,
}

impl WarningCode {
    pub const ALL: [WarningCode; 9] = [
        WarningCode::Unstable,
        WarningCode::CannotLift,
        WarningCode::FiberClamped,
        WarningCode::RigidPathOverrun,
        WarningCode::EquilibriumAtBound,
        WarningCode::SlackTendon,
        WarningCode::EnergyBalance,
        WarningCode::StepTooSmall,
        WarningCode::SparseOutput,
    ];
}

/// A note about a run: a stable code and a plain-language message.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Warning {
    pub code: WarningCode,
    pub message: String,
}

/// A warning reads as its message (`w.contains("unstable")`).
impl std::ops::Deref for Warning {
    type Target = str;
    fn deref(&self) -> &str {
        &self.message
    }
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

/// How the starting state was found.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "method", rename_all = "snake_case")]
pub enum Initialization {
    /// The scenario gives the start: muscle at optimal length, tendon at slack.
    Given,
    /// The course muscle cannot hold a weight at zero activation, so the mass starts at rest
    /// with the tendon slack and is released at t = 0.
    ReleasedAtTendonSlack,
    /// Static equilibrium was solved (Millard).
    Equilibrium(Equilibrium),
}

/// Scalar results of a run. Peaks and extremes are taken over every step of a fixed-step run
/// (whatever its output_dt) and over the output rows of an adaptive one (its dense output,
/// every 0.5 ms by default; a coarser output_dt than 5 ms adds a warning).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    pub stop_reason: StopReason,
    pub stop_reason_text: &'static str,
    /// Time of the last sample [s].
    pub stop_time: f64,
    pub rows: usize,
    pub peak_muscle_force: f64,
    pub peak_tendon_force: f64,
    pub time_of_peak_force: f64,
    /// First time the tendon force covers 90 % of its rise from the start to its peak,
    /// F(0) + 0.9·(F_peak − F(0)) (interpolated between output rows; F(0) = 0 unless a
    /// weight hangs on it) [s].
    pub time_to_90_percent_force: Option<f64>,
    pub peak_muscle_power: f64,
    pub time_of_peak_muscle_power: f64,
    pub norm_peak_muscle_power: f64,
    /// Net muscle work at the end [J].
    pub muscle_work: f64,
    pub peak_muscle_velocity: f64,
    pub norm_peak_muscle_velocity: f64,
    pub min_muscle_length: f64,
    pub final_muscle_length: f64,
    pub final_tendon_force: f64,
    /// Peak power delivered to the mass [W] (loads only).
    pub peak_mass_power: Option<f64>,
    /// peak mass power / peak muscle power (loads only).
    pub power_amplification: Option<f64>,
    pub peak_mass_velocity: Option<f64>,
    pub final_mass_position: Option<f64>,
    /// Figures a system adds (by name), in the summary's JSON beside the others.
    #[serde(flatten)]
    pub figures: std::collections::BTreeMap<&'static str, f64>,
    /// Largest |muscle force·cos φ − tendon force| over the samples [N].
    pub max_force_residual: f64,
    /// Damped Millard velocity solves: total and largest Newton iterations.
    pub velocity_solver_iterations: u64,
    pub velocity_solver_max_iterations: u32,
    /// Samples with the fiber held at its minimum-length clamp.
    pub clamped_samples: usize,
    pub integrator: &'static str,
    pub integrator_stats: StepStats,
    pub initialization: Initialization,
    /// Notes about the run (instability, clamps, slack tendon, ...), each with a stable code.
    pub warnings: Vec<Warning>,
}

impl Summary {
    /// Add a warning (once: the same message twice is one warning).
    pub fn warn(&mut self, code: WarningCode, message: String) {
        push_warning(&mut self.warnings, code, message);
    }
}

/// Add a warning to `warnings` unless the same message is there. One out-of-line copy for the
/// recorder's and the summary's ~20 call sites (inlined, each was ~200 bytes of wasm).
#[inline(never)]
pub(crate) fn push_warning(warnings: &mut Vec<Warning>, code: WarningCode, message: String) {
    if !warnings.iter().any(|w| w.message == message) {
        warnings.push(Warning { code, message });
    }
}

/// Columns and summary of one run.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub columns: Vec<Column>,
    /// Column-major, one buffer: column `c` is `data[c * rows .. (c + 1) * rows]`. The wasm
    /// binding hands this buffer to JS in one copy.
    pub data: Vec<f64>,
    pub rows: usize,
    pub summary: Summary,
}

impl Run {
    pub fn names(&self) -> Vec<&'static str> {
        self.columns.iter().map(|c| c.name).collect()
    }

    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The values of the `index`-th column.
    pub fn column_data(&self, index: usize) -> &[f64] {
        &self.data[index * self.rows..(index + 1) * self.rows]
    }

    /// Each column with its values, in output order.
    pub fn column_slices(&self) -> impl Iterator<Item = (Column, &[f64])> + '_ {
        self.columns.iter().enumerate().map(|(i, &c)| (c, self.column_data(i)))
    }

    /// A column by name.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns.iter().position(|c| c.name == name).map(|i| self.column_data(i))
    }

    /// CSV with a header row of column names.
    pub fn to_csv(&self) -> String {
        let mut out = String::with_capacity(self.rows * self.columns.len() * 20);
        out.push_str(&self.names().join(","));
        out.push('\n');
        for row in 0..self.rows {
            for i in 0..self.columns.len() {
                if i > 0 {
                    out.push(',');
                }
                push_number(&mut out, self.data[i * self.rows + row]);
            }
            out.push('\n');
        }
        out
    }

    /// JSON: `{"columns": {name: [...]}, "units": {...}, "summary": {...}}`.
    pub fn to_json_value(&self) -> serde_json::Value {
        let mut columns = serde_json::Map::new();
        let mut units = serde_json::Map::new();
        for (column, data) in self.column_slices() {
            columns.insert(column.name.into(), serde_json::json!(data));
            units.insert(column.name.into(), column.unit.into());
        }
        serde_json::json!({ "columns": columns, "units": units, "summary": self.summary })
    }
}

/// Shortest text that reads back to the same f64.
fn push_number(out: &mut String, x: f64) {
    use std::fmt::Write;
    let _ = write!(out, "{x:?}");
}
