//! The summary's reductions over the rows, one row at a time: peaks and their times, t90's
//! crossing, the energy balance, the slack time. A summary-only run feeds them as it steps and
//! keeps no columns; a full run feeds its rows as it records them (and replays them at its end
//! only when an unstable stretch was dropped), through the same code, so that both give the
//! same figures, bit for bit.
//!
//! Energy balance: muscle work = Δ tendon energy + kinetic + potential energy of the load [J].

use crate::math::{larger, smaller};

/// Where the reduced values sit in a row (indices into the row's columns).
#[derive(Clone, Debug, Default)]
pub(super) struct Layout {
    /// The system's peak columns (see `System::peaks`).
    pub(super) system_peaks: Vec<usize>,
    /// The system's energy columns that the run has (see `System::energy_columns`), in order;
    /// `None` when the system does not close the balance.
    pub(super) energies: Option<Vec<usize>>,
    pub(super) mass_power: Option<usize>,
}

/// Common-column indices (the order of `COMMON_COLUMNS`).
const TIME: usize = 0;
const MUSCLE_FORCE: usize = 3;
const TENDON_FORCE: usize = 4;
const MUSCLE_LENGTH: usize = 5;
const MUSCLE_VELOCITY: usize = 8;
const MUSCLE_POWER: usize = 9;
const MUSCLE_WORK: usize = 11;
const TENDON_ENERGY: usize = 13;

/// A step of the t90 search: a sample that rose above every one before it, and the sample
/// before it (for the interpolation).
#[derive(Clone, Copy, Debug)]
struct Rise {
    before: Option<(f64, f64)>,
    at: (f64, f64),
}

/// The running reductions over the rows (and, for t90, the largest force between rows).
#[derive(Clone, Debug)]
pub(super) struct RowStream {
    pub(super) rows: usize,
    /// argmax over the rows (first index of the largest: strict `>`), as (time, value).
    tendon_force: (f64, f64),
    muscle_power: (f64, f64),
    pub(super) muscle_force: f64,
    pub(super) muscle_velocity: f64,
    pub(super) min_muscle_length: f64,
    system_peaks: Vec<f64>,
    /// t90: the samples, rows and between-row peaks merged in time order, that set a new high.
    rises: Vec<Rise>,
    previous: Option<(f64, f64)>,
    high: f64,
    /// The slack note: the first row loaded, and the first row slack after it.
    pub(super) loaded: Option<(f64, f64)>,
    pub(super) slack: Option<(f64, f64)>,
    /// Energy balance.
    energy: Option<Energy>,
}

#[derive(Clone, Debug, Default)]
struct Energy {
    previous: Option<(f64, f64, f64)>,
    tendon0: f64,
    flux_power: f64,
    flux_mass: f64,
    stored: f64,
    worst: (f64, f64),
}

impl RowStream {
    pub(super) fn new(layout: &Layout) -> Self {
        RowStream {
            rows: 0,
            tendon_force: (0.0, f64::NEG_INFINITY),
            muscle_power: (0.0, f64::NEG_INFINITY),
            muscle_force: 0.0,
            muscle_velocity: f64::NEG_INFINITY,
            min_muscle_length: f64::INFINITY,
            system_peaks: vec![f64::NEG_INFINITY; layout.system_peaks.len()],
            rises: Vec::new(),
            previous: None,
            high: f64::NEG_INFINITY,
            loaded: None,
            slack: None,
            energy: layout.energies.as_ref().map(|_| Energy::default()),
        }
    }

    /// A (time, tendon force) sample of t90's merged sequence.
    #[inline]
    pub(super) fn feed_force(&mut self, t: f64, force: f64) {
        if force > self.high {
            self.high = force;
            self.rises.push(Rise { before: self.previous, at: (t, force) });
        }
        self.previous = Some((t, force));
    }

    /// One row; `at(k)` is its value of column k.
    #[inline(always)]
    pub(super) fn observe(&mut self, layout: &Layout, at: impl Fn(usize) -> f64) {
        let (t, force) = (at(TIME), at(TENDON_FORCE));
        if force > self.tendon_force.1 {
            self.tendon_force = (t, force);
        }
        let power = at(MUSCLE_POWER);
        if power > self.muscle_power.1 {
            self.muscle_power = (t, power);
        }
        self.muscle_force = larger(self.muscle_force, at(MUSCLE_FORCE));
        self.muscle_velocity = larger(self.muscle_velocity, at(MUSCLE_VELOCITY));
        self.min_muscle_length = smaller(self.min_muscle_length, at(MUSCLE_LENGTH));
        for (peak, &k) in self.system_peaks.iter_mut().zip(&layout.system_peaks) {
            let v = at(k);
            if v > *peak {
                *peak = v;
            }
        }
        self.feed_force(t, force);
        match (self.loaded, self.slack) {
            (None, _) if force > 0.0 => self.loaded = Some((t, force)),
            (Some(_), None) if force <= 0.0 => self.slack = Some((t, force)),
            _ => {}
        }
        if let (Some(e), Some(energies)) = (&mut self.energy, &layout.energies) {
            let (work, tendon) = (at(MUSCLE_WORK), at(TENDON_ENERGY));
            let mass_power = layout.mass_power.map_or(0.0, |k| at(k));
            // what the system holds or has taken, summed over its energy columns
            let (mut system, mut largest) = (0.0, 0.0f64);
            for &k in energies {
                let v = at(k);
                system += v;
                largest = larger(largest, v.abs());
            }
            if let Some((t0, p0, m0)) = e.previous {
                e.flux_power += 0.5 * (power.abs() + p0.abs()) * (t - t0);
                e.flux_mass += 0.5 * (mass_power.abs() + m0.abs()) * (t - t0);
            } else {
                e.tendon0 = tendon;
            }
            e.previous = Some((t, power, mass_power));
            e.stored = larger(e.stored, larger(larger(work.abs(), tendon), largest));
            let imbalance = (work - (tendon - e.tendon0) - system).abs();
            if imbalance > e.worst.0 {
                e.worst = (imbalance, t);
            }
        }
        self.rows += 1;
    }

    /// (time, value) of the largest tendon force and muscle power over the rows (time 0 and
    /// value 0 when none is finite, as the columns' argmax).
    pub(super) fn peak_tendon_force(&self, first_time: f64) -> (f64, f64) {
        finite_peak(self.tendon_force, first_time)
    }
    pub(super) fn peak_muscle_power(&self, first_time: f64) -> (f64, f64) {
        finite_peak(self.muscle_power, first_time)
    }
    pub(super) fn system_peak(&self, i: usize) -> f64 {
        let v = self.system_peaks[i];
        if v.is_finite() { v } else { 0.0 }
    }

    /// First time the merged force samples reach `level`, linearly interpolated.
    pub(super) fn first_crossing(&self, level: f64) -> Option<f64> {
        if level <= 0.0 {
            return None;
        }
        let rise = self.rises.iter().find(|r| r.at.1 >= level)?;
        let Some((t0, v0)) = rise.before else { return Some(rise.at.0) };
        let (t1, v1) = rise.at;
        let fraction = if v1 > v0 { (level - v0) / (v1 - v0) } else { 1.0 };
        Some(t0 + fraction * (t1 - t0))
    }

    /// The worst imbalance relative to the energy exchanged, and where (None with fewer than
    /// two rows, or when the system does not close the balance). `floor` [J]: energies below it are round-off.
    pub(super) fn energy_imbalance(&self, floor: f64) -> Option<(f64, f64)> {
        let e = self.energy.as_ref()?;
        if self.rows < 2 {
            return None;
        }
        let scale = e.stored.max(e.flux_power).max(e.flux_mass).max(floor);
        if !scale.is_finite() {
            return None;
        }
        Some((e.worst.0 / scale, e.worst.1))
    }
}

fn finite_peak((t, v): (f64, f64), first_time: f64) -> (f64, f64) {
    if v.is_finite() { (t, v) } else { (first_time, 0.0) }
}
