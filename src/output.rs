//! A run's result: named columns (one value per output sample) and a summary.

use crate::integrate::StepStats;
use crate::musculotendon::Equilibrium;
use serde::Serialize;

/// A column's name, unit and meaning. Units are SI unless the name starts with `norm_`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ColumnInfo {
    pub name: &'static str,
    pub unit: &'static str,
    pub description: &'static str,
}

macro_rules! columns {
    ($($id:ident, $name:literal, $unit:literal, $doc:literal;)*) => {
        /// Every column a run can produce, in output order.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Column { $($id),* }
        /// Name, unit and description of each [`Column`], in the same order.
        pub const COLUMNS: &[ColumnInfo] = &[$(ColumnInfo { name: $name, unit: $unit, description: $doc }),*];
        impl Column {
            pub const ALL: &'static [Column] = &[$(Column::$id),*];
            /// How many columns there are.
            pub const COUNT: usize = Self::ALL.len();
            pub fn info(self) -> &'static ColumnInfo { &COLUMNS[self as usize] }
        }
    };
}

columns! {
    Time, "time", "s", "simulated time";
    Excitation, "excitation", "-", "neural excitation u (Millard; 1 for the course model)";
    Activation, "activation", "-", "activation (α for the course model)";
    MuscleForce, "muscle_force", "N", "force along the muscle fiber (contractile + passive + damping)";
    TendonForce, "tendon_force", "N", "tendon (series-elastic) force";
    MuscleLength, "muscle_length", "m", "muscle (fiber) length";
    TendonLength, "tendon_length", "m", "tendon length";
    MusculotendonLength, "musculotendon_length", "m", "musculotendon length";
    MuscleVelocity, "muscle_velocity", "m/s", "fiber velocity, positive when shortening";
    MusclePower, "muscle_power", "W", "power produced by the muscle, muscle_force × muscle_velocity";
    TendonPower, "tendon_power", "W", "power released by the tendon (positive when it recoils)";
    MuscleWork, "muscle_work", "J", "cumulative work done by the muscle fiber";
    ContractileWork, "ce_work", "J", "cumulative work of the active contractile element alone";
    TendonEnergy, "tendon_energy", "J", "elastic energy stored in the tendon";
    NormMuscleLength, "norm_muscle_length", "Lo", "muscle length / optimal length";
    NormMuscleForce, "norm_muscle_force", "F0max", "muscle force / maximum isometric force";
    NormMuscleVelocity, "norm_muscle_velocity", "Lo/s", "muscle velocity / optimal length, positive when shortening";
    NormMusclePower, "norm_muscle_power", "F0max·Lo/s", "muscle power / (F0max × Lo)";
    ActiveForceLength, "active_force_length_multiplier", "-", "active force-length multiplier fL";
    ForceVelocity, "force_velocity_multiplier", "-", "force-velocity multiplier fV";
    PassiveForce, "passive_force_multiplier", "-", "passive fiber force multiplier fPE (Millard)";
    PennationAngle, "pennation_angle", "rad", "pennation angle (Millard)";
    MassPosition, "mass_position", "m", "mass displacement from its start, positive in the direction that shortens the musculotendon (up when suspended)";
    MassVelocity, "mass_velocity", "m/s", "mass velocity, positive when shortening the musculotendon";
    MassAcceleration, "mass_acceleration", "m/s²", "mass acceleration, positive when shortening the musculotendon";
    MassPower, "mass_power", "W", "power the tendon delivers to the mass, tendon_force × mass_velocity";
    KineticEnergy, "kinetic_energy", "J", "kinetic energy of the mass";
    PotentialEnergy, "potential_energy", "J", "gravitational potential energy of the mass relative to its start";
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
}

impl StopReason {
    pub const ALL: [StopReason; 5] = [StopReason::TimeLimit, StopReason::MinMuscleLength, StopReason::StepCap, StopReason::StepTooSmall, StopReason::Unstable];

    pub fn describe(self) -> &'static str {
        match self {
            StopReason::TimeLimit => "reached t_end",
            StopReason::MinMuscleLength => "muscle shortened to the stop length",
            StopReason::StepCap => "reached the step cap before t_end",
            StopReason::StepTooSmall => "the adaptive step became too small",
            StopReason::Unstable => "the fixed-step solution became unstable",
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
        self.columns.iter().map(|c| c.info().name).collect()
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
        self.columns.iter().position(|c| c.info().name == name).map(|i| self.column_data(i))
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
            columns.insert(column.info().name.into(), serde_json::json!(data));
            units.insert(column.info().name.into(), column.info().unit.into());
        }
        serde_json::json!({ "columns": columns, "units": units, "summary": self.summary })
    }
}

/// Shortest text that reads back to the same f64.
fn push_number(out: &mut String, x: f64) {
    use std::fmt::Write;
    let _ = write!(out, "{x:?}");
}
