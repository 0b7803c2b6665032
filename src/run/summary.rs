//! The summary of a finished run: peaks over every step, t90, the energy balance and the
//! notes of the muscle and the system.
//!
//! Energy balance: muscle work = Δ tendon energy + kinetic + potential energy of the load [J].

use super::recorder::Recorder;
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
        self.compact();
        let (data, rows) = (std::mem::take(&mut self.data), self.rows);
        let columns = std::mem::take(&mut self.columns);
        let get = |name: &str| column_of(&columns, &data, rows, name);
        // the energy balance tells an inaccurate (too coarse) solution from a good one
        if stop != StopReason::Unstable {
            if let Some(note) = sim.system.energy_columns().and_then(|energies| self.energy_balance_note(options, &get, energies)) {
                self.warn(WarningCode::EnergyBalance, note);
            }
        }
        let column = |name: &str| get(name).unwrap_or_default();
        let (time, tendon_force, muscle_force) = (column("time"), column("tendon_force"), column("muscle_force"));
        let (power, velocity, length, work) = (column("muscle_power"), column("muscle_velocity"), column("muscle_length"), column("muscle_work"));

        // the rows' peaks, and those of the steps between rows where they are larger
        let between = self.between_rows;
        let at_peak = |(index, value): (usize, f64), (t, between): (f64, f64)| {
            if between > value { (t, between) } else { (time.get(index).copied().unwrap_or(0.0), value) }
        };
        let (time_of_peak_force, peak_tendon_force) = at_peak(argmax(tendon_force), between.tendon_force);
        let (time_of_peak_muscle_power, peak_muscle_power) = at_peak(argmax(power), between.muscle_power);
        let system_peaks: Vec<f64> = self
            .system_peak_columns
            .iter()
            .enumerate()
            .map(|(i, &k)| larger(argmax(&data[k * rows..(k + 1) * rows]).1, between.system[i]))
            .collect();
        let (lo, f0) = (self.optimal_length, self.max_isometric_force);

        let clamped = self.clamps.iter().filter(|&&c| c).count();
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
        for note in sim.muscle.notes(time, tendon_force) {
            self.warn(note.code, note.message);
        }
        if let Initialization::Equilibrium(eq) = init {
            if eq.status == EquilibriumStatus::AtFiberLengthBound {
                self.warn(WarningCode::EquilibriumAtBound, "the static equilibrium lies below the minimum fiber length; the fiber starts at its clamp".into());
            }
        }

        let peak_muscle_velocity = larger(velocity.iter().copied().fold(f64::NEG_INFINITY, larger), between.muscle_velocity);
        let mut summary = Summary {
            stop_reason: stop,
            stop_reason_text: stop.describe(),
            stop_time: time.last().copied().unwrap_or(0.0),
            rows: time.len(),
            peak_muscle_force: larger(muscle_force.iter().copied().fold(0.0, larger), between.muscle_force),
            peak_tendon_force,
            time_of_peak_force,
            time_to_90_percent_force: self.time_to_90_percent_of_the_rise(time, tendon_force, peak_tendon_force),
            peak_muscle_power,
            time_of_peak_muscle_power,
            norm_peak_muscle_power: peak_muscle_power / (f0 * lo),
            muscle_work: work.last().copied().unwrap_or(0.0),
            peak_muscle_velocity,
            norm_peak_muscle_velocity: peak_muscle_velocity / lo,
            min_muscle_length: smaller(length.iter().copied().fold(f64::INFINITY, smaller), between.min_muscle_length),
            final_muscle_length: length.last().copied().unwrap_or(0.0),
            final_tendon_force: tendon_force.last().copied().unwrap_or(0.0),
            peak_mass_power: None,
            power_amplification: None,
            peak_mass_velocity: None,
            final_mass_position: None,
            figures: Default::default(),
            max_force_residual: larger(self.residuals.iter().copied().fold(0.0, larger), between.residual),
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

    /// First time the tendon force covers 90 % of its rise from the starting force to its peak
    /// (a suspended mass starts loaded with its weight: 90 % of the peak itself would be met at
    /// once), interpolated through the rows and the largest force between rows.
    fn time_to_90_percent_of_the_rise(&self, time: &[f64], tendon_force: &[f64], peak: f64) -> Option<f64> {
        let start = *tendon_force.first()?;
        if !(peak > start) {
            return None;
        }
        let level = start + 0.9 * (peak - start);
        if self.interval_peaks.is_empty() {
            return first_crossing(time, tendon_force, level);
        }
        // both in time order: merged, not sorted
        let samples = time.len() + self.interval_peaks.len();
        let (mut times, mut forces) = (Vec::with_capacity(samples), Vec::with_capacity(samples));
        let mut peaks = self.interval_peaks.iter().peekable();
        for (&t, &f) in time.iter().zip(tendon_force) {
            while let Some(&&(tp, fp)) = peaks.peek().filter(|&&&(tp, _)| tp < t) {
                times.push(tp);
                forces.push(fp);
                peaks.next();
            }
            times.push(t);
            forces.push(f);
        }
        first_crossing(&times, &forces, level)
    }

    /// Energy balance: muscle work = Δ tendon energy + kinetic + potential energy of the load.
    /// The worst imbalance over the rows, relative to the energy exchanged (∫|P|dt of the muscle
    /// and the load, or the largest stored energy). A note when it exceeds 5 %: the step (or the
    /// tolerance) is too coarse for this system.
    fn energy_balance_note<'a>(&self, options: &RunOptions, column: &impl Fn(&str) -> Option<&'a [f64]>, energies: &[&str]) -> Option<String> {
        let (time, work, tendon, power) = (column("time")?, column("muscle_work")?, column("tendon_energy")?, column("muscle_power")?);
        let rows = time.len();
        if rows < 2 {
            return None;
        }
        // what the system holds or has taken, summed over its energy columns
        let mut system = vec![0.0; rows];
        let mut largest_system = vec![0.0f64; rows];
        for energy in energies.iter().filter_map(|name| column(name)) {
            for i in 0..rows {
                system[i] += energy[i];
                largest_system[i] = larger(largest_system[i], energy[i].abs());
            }
        }
        let flux = |p: &[f64]| (1..rows).map(|i| 0.5 * (p[i].abs() + p[i - 1].abs()) * (time[i] - time[i - 1])).sum::<f64>();
        let stored = (0..rows).map(|i| larger(larger(work[i].abs(), tendon[i]), largest_system[i])).fold(0.0, larger);
        // energies below 1e-9 F0max·Lo are round-off
        let scale = stored.max(flux(power)).max(column("mass_power").map_or(0.0, flux)).max(1e-9 * self.max_isometric_force * self.optimal_length);
        if !scale.is_finite() {
            return None;
        }
        let (worst, at) = (0..rows)
            .map(|i| ((work[i] - (tendon[i] - tendon[0]) - system[i]).abs(), time[i]))
            .fold((0.0, 0.0), |best, x| if x.0 > best.0 { x } else { best });
        let relative = worst / scale;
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
}

/// The values of the column `name`, if the run has it (out of line: inlined, each of the
/// summary's ~15 lookups was another copy of the search).
#[inline(never)]
fn column_of<'a>(columns: &[&'static ColumnInfo], data: &'a [f64], rows: usize, name: &str) -> Option<&'a [f64]> {
    columns.iter().position(|c| c.name == name).map(|i| &data[i * rows..(i + 1) * rows])
}

/// (index, value) of the largest finite entry.
fn argmax(values: &[f64]) -> (usize, f64) {
    let best = values.iter().copied().enumerate().fold((0, f64::NEG_INFINITY), |best, (i, v)| if v > best.1 { (i, v) } else { best });
    if best.1.is_finite() { best } else { (0, 0.0) }
}

/// First time `values` reaches `level`, linearly interpolated between samples.
fn first_crossing(time: &[f64], values: &[f64], level: f64) -> Option<f64> {
    if level <= 0.0 {
        return None;
    }
    for i in 0..values.len() {
        if values[i] >= level {
            if i == 0 {
                return Some(time[0]);
            }
            let (v0, v1) = (values[i - 1], values[i]);
            let fraction = if v1 > v0 { (level - v0) / (v1 - v0) } else { 1.0 };
            return Some(time[i - 1] + fraction * (time[i] - time[i - 1]));
        }
    }
    None
}
