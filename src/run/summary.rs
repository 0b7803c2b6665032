//! The summary of a finished run: peaks over every step, t90, the energy balance and the
//! notes of the muscle and the system.
//!
//! Energy balance: muscle work = Δ tendon energy + kinetic + potential energy of the load [J].

use super::recorder::Recorder;
use super::stream::RowStream;
use super::stability::round_down;
use super::{RunOptions, Simulation};
use crate::integrate::StepStats;
use crate::math::{larger, smaller};
use crate::muscles::Muscle;
use crate::muscles::millard::musculotendon::EquilibriumStatus;
use crate::output::{ColumnInfo, Initialization, Run, StopReason, Summary, WarningCode};
use crate::scenario::Integrator;
use crate::schema::{format_number, round_to_digits};
use crate::systems::{Finished, System};

/// An adaptive run's output interval above which its summary warns that its peaks are taken
/// over sparse rows [s].
const COARSE_ADAPTIVE_OUTPUT_DT: f64 = 0.005;

impl Recorder {
    pub(super) fn finish<M: Muscle, S: System>(mut self, sim: &Simulation<M, S>, options: &RunOptions, stop: StopReason, integrator: &'static str, stats: StepStats, init: Initialization) -> Run {
        if self.summary_only {
            self.write_last_row(sim);
        }
        self.compact();
        // rows dropped after they were reduced (an unstable stretch): the rows kept, again
        if !self.summary_only && self.stream_stale {
            self.replay();
        }
        let (data, rows) = (std::mem::take(&mut self.data), self.rows);
        let columns = std::mem::take(&mut self.columns);
        let get = |name: &str| column_of(&columns, &data, rows, name);
        let (lo, f0) = (self.optimal_length, self.max_isometric_force);
        // the energy balance tells an inaccurate (too coarse) solution from a good one
        if stop != StopReason::Unstable {
            if let Some(note) = self.stream.energy_imbalance(1e-9 * f0 * lo).and_then(|(relative, at)| energy_balance_note(options, relative, at)) {
                self.warn(WarningCode::EnergyBalance, note);
            }
        }
        let column = |name: &str| get(name).unwrap_or_default();
        // (summary-only: the first row and the last)
        let (time, tendon_force, length, work) = (column("time"), column("tendon_force"), column("muscle_length"), column("muscle_work"));
        let first_time = time.first().copied().unwrap_or(0.0);

        // the rows' peaks, and those of the steps between rows where they are larger
        let between = self.between_rows;
        let at_peak = |(t, value): (f64, f64), (t_between, between): (f64, f64)| if between > value { (t_between, between) } else { (t, value) };
        let stream = std::mem::replace(&mut self.stream, RowStream::new(&Default::default()));
        let stream = &stream;
        let (time_of_peak_force, peak_tendon_force) = at_peak(stream.peak_tendon_force(first_time), between.tendon_force);
        let (time_of_peak_muscle_power, peak_muscle_power) = at_peak(stream.peak_muscle_power(first_time), between.muscle_power);
        let system_peaks: Vec<f64> = (0..self.system_peak_columns.len()).map(|i| larger(stream.system_peak(i), between.system[i])).collect();

        let (clamped, max_residual) = if self.summary_only {
            (self.clamped_rows, self.max_residual)
        } else {
            (self.clamps.iter().filter(|&&c| c).count(), self.residuals.iter().copied().fold(0.0, larger))
        };
        if clamped > 0 {
            self.warn(WarningCode::FiberClamped, format!("the fiber reached its minimum length in {clamped} samples and was held there"));
        }
        // dense output between the adaptive steps is not watched: say when the rows are sparse
        if let (Integrator::Dopri45 { .. }, Some(interval)) = (options.integrator, options.output_dt) {
            if interval > COARSE_ADAPTIVE_OUTPUT_DT && time.len() > 1 {
                self.warn(WarningCode::SparseOutput, format!(
                    "the summary's peaks and t90 are taken over the output rows, every {} s here; a smaller output_dt (e.g. 0.0005 s) resolves them better",
                    format_number(interval)
                ));
            }
        }
        // (summary-only: the rows where the force first turned positive and slack again after)
        let turns: Vec<(f64, f64)> = stream.loaded.into_iter().chain(stream.slack).collect();
        let (turn_times, turn_forces): (Vec<f64>, Vec<f64>) = turns.into_iter().unzip();
        let (note_time, note_force) = if self.summary_only { (&turn_times[..], &turn_forces[..]) } else { (time, tendon_force) };
        for note in sim.muscle.notes(note_time, note_force) {
            self.warn(note.code, note.message);
        }
        if let Initialization::Equilibrium(eq) = init {
            if eq.status == EquilibriumStatus::AtFiberLengthBound {
                self.warn(WarningCode::EquilibriumAtBound, "the static equilibrium lies below the minimum fiber length; the fiber starts at its clamp".into());
            }
        }

        let peak_muscle_velocity = larger(stream.muscle_velocity, between.muscle_velocity);
        let mut summary = Summary {
            stop_reason: stop,
            stop_reason_text: stop.describe(),
            stop_time: time.last().copied().unwrap_or(0.0),
            rows: self.pushed,
            peak_muscle_force: larger(stream.muscle_force, between.muscle_force),
            peak_tendon_force,
            time_of_peak_force,
            time_to_90_percent_force: time_to_90_percent_of_the_rise(stream, tendon_force, peak_tendon_force),
            peak_muscle_power,
            time_of_peak_muscle_power,
            norm_peak_muscle_power: peak_muscle_power / (f0 * lo),
            muscle_work: work.last().copied().unwrap_or(0.0),
            peak_muscle_velocity,
            norm_peak_muscle_velocity: peak_muscle_velocity / lo,
            min_muscle_length: smaller(stream.min_muscle_length, between.min_muscle_length),
            final_muscle_length: length.last().copied().unwrap_or(0.0),
            final_tendon_force: tendon_force.last().copied().unwrap_or(0.0),
            peak_mass_power: None,
            power_amplification: None,
            peak_mass_velocity: None,
            final_mass_position: None,
            figures: Default::default(),
            max_force_residual: larger(max_residual, between.residual),
            velocity_solver_iterations: sim.solver_iterations,
            velocity_solver_max_iterations: sim.solver_max_iterations,
            clamped_samples: clamped,
            integrator,
            integrator_stats: stats,
            initialization: init,
            warnings: std::mem::take(&mut self.warnings),
        };
        let finished = Finished { time, tendon_force, column: &get, peaks: &system_peaks, peak_tendon_force, peak_muscle_power, architecture: sim.muscle.architecture() };
        sim.system.summarize(&finished, &mut summary);
        Run { columns, data, rows, summary }
    }
}

/// First time the tendon force covers 90 % of its rise from the starting force to its peak
/// (a suspended mass starts loaded with its weight: 90 % of the peak itself would be met at
/// once), interpolated through the rows and the largest force between rows.
fn time_to_90_percent_of_the_rise(stream: &RowStream, tendon_force: &[f64], peak: f64) -> Option<f64> {
    let start = *tendon_force.first()?;
    if !(peak > start) {
        return None;
    }
    stream.first_crossing(start + 0.9 * (peak - start))
}

/// Energy balance: muscle work = Δ tendon energy + kinetic + potential energy of the load.
/// The worst imbalance over the rows, relative to the energy exchanged (∫|P|dt of the muscle
/// and the load, or the largest stored energy; see `stream.rs`). A note when it exceeds 5 %:
/// the step (or the tolerance) is too coarse for this system.
fn energy_balance_note(options: &RunOptions, relative: f64, at: f64) -> Option<String> {
    if relative <= 0.05 {
        return None;
    }
    let advice = match options.integrator {
        Integrator::Euler { dt } | Integrator::Rk4 { dt } => format!("the step dt = {} s is too large for this system; use a smaller dt (e.g. {} s) or the dopri45 integrator", format_number(dt), format_number(round_down(dt / 10.0))),
        Integrator::Dopri45 { tolerance, .. } => format!("the tolerance {} is too loose for this system; use a smaller tolerance", format_number(tolerance)),
    };
    Some(format!(
        "the results are inaccurate: the energy balance (muscle work = Δ tendon energy + kinetic + potential energy) is off by {} % of the energy exchanged at t = {} s; {advice}",
        format_number(round_to_digits(100.0 * relative, 2)),
        format_number(round_to_digits(at, 4))
    ))
}

/// The values of the column `name`, if the run has it (out of line: inlined, each of the
/// summary's ~15 lookups was another copy of the search).
#[inline(never)]
fn column_of<'a>(columns: &[&'static ColumnInfo], data: &'a [f64], rows: usize, name: &str) -> Option<&'a [f64]> {
    columns.iter().position(|c| c.name == name).map(|i| &data[i * rows..(i + 1) * rows])
}
