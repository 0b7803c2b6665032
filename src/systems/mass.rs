//! A point mass m [kg] on the musculotendon's free end, under gravity g [m/s²] acting to
//! lengthen it (g = 0: the assignment's horizontal track).
//!
//! States: [l_MT, dl_MT/dt]; d²l_MT/dt² = g − F_T/m. The mass position is measured from the
//! start, positive in the direction that shortens the musculotendon (up when suspended).

use super::{Drive, Finished, Start, System};
use crate::error::Result;
use crate::math::larger;
use crate::muscles::{Muscle, MuscleSample, Path};
use crate::output::{ColumnInfo, Summary};

/// A point mass pulled by the musculotendon; the horizontal mass is this with g = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mass {
    /// [kg]
    pub mass: f64,
    /// [m/s²], acting to lengthen the musculotendon.
    pub gravity: f64,
    /// The musculotendon length at the start [m].
    pub initial_length: f64,
}

impl Mass {
    pub const COLUMNS: &'static [ColumnInfo] = &[
        ColumnInfo { name: "mass_position", unit: "m", description: "mass displacement from its start, positive in the direction that shortens the musculotendon (up when suspended)" },
        ColumnInfo { name: "mass_velocity", unit: "m/s", description: "mass velocity, positive when shortening the musculotendon" },
        ColumnInfo { name: "mass_acceleration", unit: "m/s²", description: "mass acceleration, positive when shortening the musculotendon" },
        ColumnInfo { name: "mass_power", unit: "W", description: "power the tendon delivers to the mass, tendon_force × mass_velocity" },
        ColumnInfo { name: "kinetic_energy", unit: "J", description: "kinetic energy of the mass" },
        ColumnInfo { name: "potential_energy", unit: "J", description: "gravitational potential energy of the mass relative to its start" },
    ];
    const PEAKS: &'static [&'static str] = &["mass_power", "mass_velocity"];

    /// The assignment's mass on a horizontal track, at rest at `initial_length` [m].
    pub fn horizontal(mass: f64, initial_length: f64) -> Mass {
        Mass { mass, gravity: 0.0, initial_length }
    }
}

impl System for Mass {
    fn state_count(&self) -> usize {
        2
    }

    #[inline(always)]
    fn drive(&self, _t: f64, y: &[f64]) -> Drive {
        Drive::Path(Path { length: y[0], lengthening_speed: y[1] })
    }

    #[inline(always)]
    fn derivatives(&self, y: &[f64], sample: &MuscleSample, dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = self.gravity - sample.tendon_force / self.mass;
    }

    /// At rest at the initial length, the muscle started there.
    fn start<M: Muscle>(&mut self, muscle: &M, y_muscle: &mut [f64], y: &mut [f64]) -> Result<Start> {
        let initialization = muscle.start_at(self.initial_length, y_muscle)?;
        y[0] = self.initial_length;
        y[1] = 0.0;
        Ok(Start { path_length: self.initial_length, initialization, notes: Vec::new() })
    }

    fn columns(&self) -> &'static [ColumnInfo] {
        Self::COLUMNS
    }

    #[inline(always)]
    fn record(&self, _t: f64, _y: &[f64], sample: &MuscleSample, out: &mut [f64]) {
        let (mass, gravity, force, path) = (self.mass, self.gravity, sample.tendon_force, sample.path);
        let velocity = -path.lengthening_speed;
        let rise = self.initial_length - path.length;
        out[0] = rise;
        out[1] = velocity;
        out[2] = force / larger(f64::MIN_POSITIVE, mass) - gravity;
        out[3] = force * velocity;
        out[4] = 0.5 * mass * velocity * velocity;
        out[5] = mass * gravity * rise;
    }

    fn peaks(&self) -> &'static [&'static str] {
        Self::PEAKS
    }

    fn summarize(&self, run: &Finished, summary: &mut Summary) {
        let (peak_power, peak_velocity) = (run.peaks[0], run.peaks[1]);
        summary.peak_mass_power = Some(peak_power);
        summary.power_amplification = Some(if run.peak_muscle_power > 0.0 { peak_power / run.peak_muscle_power } else { 0.0 });
        summary.peak_mass_velocity = Some(peak_velocity);
        summary.final_mass_position = (run.column)("mass_position").and_then(|p| p.last().copied());
    }
}
