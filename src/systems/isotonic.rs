//! An ideal isotonic lever (a force clamp). The path is held at `musculotendon_length` [m]
//! until the tendon force first reaches `load_force` [N] (afterloaded), or with
//! `release_time` [s] until that time (quick release: the force drops to the load at once and
//! the tendon recoils by the step its force-length curve gives, l_T(F_before) − l_T(load)).
//! From then the tendon force is held at the load and the path moves as the muscle does
//! (the muscle gives that speed: [`Muscle::clamp_speed`]).
//!
//! States: [l_MT [m], W_lever [J]], the work the musculotendon has delivered to the lever
//! (with the tendon's recoil at a quick release, so that the energy balance closes).

use super::{Drive, Finished, Start, System};
use crate::error::Result;
use crate::muscles::{Muscle, MuscleSample, Path};
use crate::output::{ColumnInfo, Summary};
use crate::schema::{ObjectReader, Range};
use serde::Serialize;

/// The lever's settings, as the scenario gives them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct IsotonicSpec {
    /// The load the tendon force is held at after lift-off [N] (10).
    pub load_force: f64,
    /// The path length while held [m] (null: optimal + tendon slack length).
    pub musculotendon_length: Option<f64>,
    /// Release at this time instead of at lift-off [s] (null: afterloaded).
    pub release_time: Option<f64>,
}

impl IsotonicSpec {
    /// Read the system's fields (after its `type`), with their defaults, units and ranges.
    pub fn read(reader: &mut ObjectReader) -> Result<IsotonicSpec> {
        Ok(IsotonicSpec {
            load_force: reader.number("load_force", 10.0, "N", Range::closed(0.0, 1e7))?,
            musculotendon_length: reader.optional_number("musculotendon_length", "m", Range::above(0.0, 100.0))?,
            release_time: reader.optional_number("release_time", "s", Range::above(0.0, 1e4))?,
        })
    }
}

/// The lever ready to run.
#[derive(Clone, Debug)]
pub struct Isotonic {
    pub load_force: f64,
    pub held_length: f64,
    pub release_time: Option<f64>,
    /// When the clamp took over [s], the path's length step then [m] (shortening positive),
    /// and the tendon force just before [N].
    released: Option<(f64, f64, f64)>,
}

impl Isotonic {
    pub const COLUMNS: &'static [ColumnInfo] = &[
        ColumnInfo { name: "musculotendon_velocity", unit: "m/s", description: "musculotendon shortening velocity, positive when shortening" },
        ColumnInfo { name: "lever_power", unit: "W", description: "power the musculotendon delivers to the lever, tendon force × shortening velocity" },
        ColumnInfo { name: "lever_work", unit: "J", description: "work the musculotendon has delivered to the lever, the tendon's recoil at a quick release included" },
    ];

    /// The lever for `spec`; `rest_length` [m] is held when the spec gives no length.
    pub fn new(spec: IsotonicSpec, rest_length: f64) -> Isotonic {
        Isotonic { load_force: spec.load_force, held_length: spec.musculotendon_length.unwrap_or(rest_length), release_time: spec.release_time, released: None }
    }
}

impl System for Isotonic {
    fn state_count(&self) -> usize {
        2
    }

    #[inline]
    fn drive(&self, _t: f64, y: &[f64]) -> Drive {
        match self.released {
            None => Drive::Path(Path { length: self.held_length, lengthening_speed: 0.0 }),
            Some(_) => Drive::ForceClamp { length: y[0], force: self.load_force },
        }
    }

    #[inline]
    fn derivatives(&self, _y: &[f64], sample: &MuscleSample, dy: &mut [f64]) {
        let speed = sample.path.lengthening_speed;
        dy[0] = speed;
        dy[1] = -sample.tendon_force * speed;
    }

    fn start<M: Muscle>(&mut self, muscle: &M, y_muscle: &mut [f64], y: &mut [f64]) -> Result<Start> {
        let initialization = muscle.start_at(self.held_length, y_muscle)?;
        self.released = None;
        y[0] = self.held_length;
        y[1] = 0.0;
        Ok(Start { path_length: self.held_length, initialization, notes: Vec::new() })
    }

    fn columns(&self) -> &'static [ColumnInfo] {
        Self::COLUMNS
    }

    #[inline]
    fn record(&self, _t: f64, y: &[f64], sample: &MuscleSample, out: &mut [f64]) {
        super::record_work_delivered(sample, y[1], out);
    }

    fn breakpoints(&self, _t_end: f64) -> Vec<f64> {
        self.release_time.into_iter().collect()
    }

    /// Lift-off when the tendon force reaches the load; a quick release at its time.
    #[inline]
    fn event(&self, t: f64, _y: &[f64], sample: &MuscleSample) -> Option<f64> {
        match (self.released, self.release_time) {
            (Some(_), _) => None,
            (None, Some(time)) => Some(t - time),
            (None, None) => Some(sample.tendon_force - self.load_force),
        }
    }

    /// The clamp takes over; at a quick release the tendon recoils to the load's length at once.
    fn apply_event<M: Muscle>(&mut self, t: f64, y: &mut [f64], muscle: &M, sample: &MuscleSample, _muscle_work: f64) {
        let step = if self.release_time.is_some() { sample.tendon_length - muscle.tendon_length_at(self.load_force) } else { 0.0 };
        if step != 0.0 {
            // the energy the tendon gives up in the recoil goes to the lever
            let after = MuscleSample { tendon_force: self.load_force, tendon_length: sample.tendon_length - step, ..*sample };
            y[1] += muscle.tendon_energy(sample) - muscle.tendon_energy(&after);
        }
        y[0] -= step;
        self.released = Some((t, step, sample.tendon_force));
    }

    fn energy_columns(&self) -> Option<&'static [&'static str]> {
        Some(&["lever_work"])
    }

    /// (the peak shortening velocity after lift-off is searched over the rows)
    fn summary_needs_rows(&self) -> bool {
        true
    }

    fn summarize(&self, run: &Finished, summary: &mut Summary) {
        let Some((time, step, force)) = self.released else { return };
        let figures = &mut summary.figures;
        figures.insert("lift_off_time", time);
        figures.insert("release_length_step", step);
        figures.insert("force_at_release", force);
        // the shortening measured as a physiologist does: at the peak of the path's shortening
        // velocity after lift-off, with the fiber's velocity at that moment beside it
        let (Some(path_speed), Some(fiber_speed)) = ((run.column)("musculotendon_velocity"), (run.column)("muscle_velocity")) else { return };
        let after = run.time.partition_point(|&t| t < time);
        let peak = (after..run.time.len()).max_by(|&a, &b| path_speed[a].total_cmp(&path_speed[b]));
        if let Some(i) = peak {
            figures.insert("peak_shortening_velocity", path_speed[i]);
            figures.insert("time_of_peak_shortening_velocity", run.time[i]);
            figures.insert("fiber_velocity_at_peak_shortening", fiber_speed[i]);
        }
    }
}
