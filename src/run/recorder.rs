//! The recorder: a run's rows, column-major in one buffer, and the peaks of the steps that
//! write no row (a fixed-step run writing every k-th step), so that the summary does not
//! depend on output_dt.
//!
//! A row is [time, the common muscle columns, the model's columns, the system's columns].
//!
//! A summary-only recorder keeps the first row and the latest one (a buffer of two rows) and
//! feeds every row to the summary's reductions (`stream.rs`) as it comes.

use super::Simulation;
use crate::math::{larger, smaller};
use crate::muscles::{Muscle, MuscleSample};
use crate::output::{ColumnInfo, Warning, WarningCode, COMMON_COLUMNS};
use crate::scenario::{Integrator, DEFAULT_ADAPTIVE_OUTPUT_DT};
use crate::systems::System;

use super::stream::{Layout, RowStream};
use super::RunOptions;

/// Most figures a system may ask the recorder to take peaks of over every step.
pub(super) const MAX_SYSTEM_PEAKS: usize = 8;
/// Most columns a model and a system may add together.
pub(super) const MAX_PART_COLUMNS: usize = 32;

/// Collects output rows; [`Recorder::finish`] (in `summary.rs`) builds the run.
pub(super) struct Recorder {
    pub(super) columns: Vec<&'static ColumnInfo>,
    /// Column-major rows: column k is `data[k * capacity..][..rows]`. One buffer, written in
    /// place, becomes the run's data (and the one copy handed to JS).
    pub(super) data: Vec<f64>,
    capacity: usize,
    pub(super) rows: usize,
    /// The system's columns of a step between rows (for its peaks).
    row: Vec<f64>,
    /// Where the model's and the system's columns start in a row.
    model_at: usize,
    system_at: usize,
    /// The rows of the system's peak figures (see [`System::peaks`]).
    pub(super) system_peak_columns: Vec<usize>,
    pub(super) optimal_length: f64,
    pub(super) max_isometric_force: f64,
    pub(super) initial_tendon_energy: f64,
    /// |force-balance residual| and clamp flag of each recorded row (for truncation).
    pub(super) residuals: Vec<f64>,
    pub(super) clamps: Vec<bool>,
    /// Peaks of the steps between output rows.
    pub(super) between_rows: BetweenRows,
    /// `between_rows` after each of the last between-row steps, with the step's time: an
    /// unstable stretch the stability watch discards (a dozen steps at most) is undone from it.
    between_history: [(f64, BetweenRows); BETWEEN_HISTORY],
    between_steps: usize,
    /// The largest tendon force (time, value) between each pair of rows that has steps between
    /// them, in time order; the last entry is the interval still open (its row count when opened
    /// in `interval_rows`). t90 interpolates through these as well as the rows.
    pub(super) interval_peaks: Vec<(f64, f64)>,
    interval_rows: usize,
    pub(super) warnings: Vec<Warning>,
    /// Summary only: no columns kept beyond the first and the latest row.
    pub(super) summary_only: bool,
    /// Rows pushed (= `rows` in a full run).
    pub(super) pushed: usize,
    /// Where the summary's reductions read a row; the reductions themselves, fed as the rows
    /// come (replayed from the columns at the end when rows were dropped).
    pub(super) layout: Layout,
    pub(super) stream: RowStream,
    /// Between-row peaks already fed to `stream`.
    fed_intervals: usize,
    /// A full run dropped rows after `stream` had them (an unstable stretch): replay them.
    pub(super) stream_stale: bool,
    /// Summary-only: largest |residual| and clamped rows, and whether rows were dropped (an
    /// unstable stretch: the caller re-runs it in full).
    pub(super) max_residual: f64,
    pub(super) clamped_rows: usize,
    pub(super) truncated: bool,
    /// Summary-only: the latest row's time, states and sample (its row is written at the end).
    last: Option<(f64, Vec<f64>, MuscleSample)>,
}

/// Between-row steps whose peaks can be undone (more than the stability watch's window).
const BETWEEN_HISTORY: usize = 16;

/// The summary's peaks over the steps that write no row. (time, value) pairs where the
/// summary reports when.
#[derive(Clone, Copy, Debug)]
pub(super) struct BetweenRows {
    pub(super) tendon_force: (f64, f64),
    pub(super) muscle_force: f64,
    pub(super) muscle_power: (f64, f64),
    pub(super) muscle_velocity: f64,
    pub(super) min_muscle_length: f64,
    pub(super) residual: f64,
    /// The system's peak figures, in the order of [`System::peaks`].
    pub(super) system: [f64; MAX_SYSTEM_PEAKS],
}

impl Default for BetweenRows {
    fn default() -> Self {
        let low = f64::NEG_INFINITY;
        BetweenRows {
            tendon_force: (0.0, low),
            muscle_force: low,
            muscle_power: (0.0, low),
            muscle_velocity: low,
            min_muscle_length: f64::INFINITY,
            residual: 0.0,
            system: [low; MAX_SYSTEM_PEAKS],
        }
    }
}

impl BetweenRows {
    /// Placeholder for history slots not yet written (never read: see `forget_between_rows_after`).
    const ZERO: BetweenRows = BetweenRows { tendon_force: (0.0, 0.0), muscle_force: 0.0, muscle_power: (0.0, 0.0), muscle_velocity: 0.0, min_muscle_length: 0.0, residual: 0.0, system: [0.0; MAX_SYSTEM_PEAKS] };

    fn observe(&mut self, t: f64, s: &MuscleSample, system: impl Iterator<Item = f64>) {
        if s.tendon_force > self.tendon_force.1 {
            self.tendon_force = (t, s.tendon_force);
        }
        let power = s.muscle_force * s.muscle_velocity;
        if power > self.muscle_power.1 {
            self.muscle_power = (t, power);
        }
        // (the peak so far first, as in the rows' folds: a NaN sample cannot replace it)
        self.muscle_force = larger(self.muscle_force, s.muscle_force);
        self.muscle_velocity = larger(self.muscle_velocity, s.muscle_velocity);
        self.min_muscle_length = smaller(self.min_muscle_length, s.muscle_length);
        for (peak, value) in self.system.iter_mut().zip(system) {
            *peak = larger(*peak, value);
        }
        self.residual = larger(self.residual, s.residual.abs());
    }
}

impl Recorder {
    /// The rows first allotted to a moving load's run with a stop length. (Not a multiple of
    /// 512: columns 4 KiB apart share cache sets.)
    const ROWS_BEFORE_A_STOP: f64 = 600.0;

    pub(super) fn new<M: Muscle, S: System>(sim: &Simulation<M, S>, options: &RunOptions, summary_only: bool) -> Recorder {
        let mut columns: Vec<&'static ColumnInfo> = COMMON_COLUMNS.iter().collect();
        let model_at = columns.len();
        columns.extend(sim.muscle.columns());
        let system_at = columns.len();
        columns.extend(sim.system.columns());
        assert!(columns.len() - model_at <= MAX_PART_COLUMNS, "a model and a system may add at most {MAX_PART_COLUMNS} columns together");
        // (the system's peaks are among its own columns)
        let system_peak_columns: Vec<usize> =
            sim.system.peaks().iter().filter_map(|name| columns[system_at..].iter().position(|c| c.name == *name).map(|i| i + system_at)).take(MAX_SYSTEM_PEAKS).collect();
        // the expected row count (+ the first row and a stop between grid points), capped: the
        // buffer grows if a run needs more
        let rows = match options.integrator {
            // the first row, one every `stride` steps and the last: exact for a full run, so
            // the buffer needs no compaction
            Integrator::Euler { dt } | Integrator::Rk4 { dt } => {
                let total = (options.t_end / dt - 1e-9).ceil().max(1.0);
                1.0 + (total / options.output_dt.map_or(1.0, |o| (o / dt).round().max(1.0))).ceil()
            }
            Integrator::Dopri45 { .. } => options.t_end / options.output_dt.unwrap_or(DEFAULT_ADAPTIVE_OUTPUT_DT) + 2.0,
        };
        // a moving load with a stop length usually stops well before t_end (the course's part 2
        // after 301 of 2001 rows): start smaller there and grow, rather than zero a buffer
        // mostly left unused
        let moving = sim.system.state_count() > 0;
        let rows = if moving && options.stop_norm_muscle_length.is_some() { rows.min(Self::ROWS_BEFORE_A_STOP) } else { rows };
        let capacity = if summary_only { 2 } else { rows.min(1e5) as usize };
        let architecture = sim.muscle.architecture();
        let find = |name: &str| columns.iter().position(|c| c.name == name);
        let layout = Layout {
            system_peaks: system_peak_columns.clone(),
            energies: sim.system.energy_columns().map(|names| names.iter().filter_map(|name| find(name)).collect()),
            mass_power: find("mass_power"),
        };
        let stream = RowStream::new(&layout);
        // the live reductions read the common and the system's columns only
        let summary_only = summary_only && layout.system_peaks.iter().chain(layout.energies.iter().flatten()).chain(&layout.mass_power).all(|&k| k < model_at || k >= system_at);
        Recorder {
            data: vec![0.0; columns.len() * capacity],
            row: vec![0.0; columns.len() - system_at],
            model_at,
            system_at,
            system_peak_columns,
            columns,
            capacity,
            rows: 0,
            optimal_length: architecture.optimal_length,
            max_isometric_force: architecture.max_isometric_force,
            initial_tendon_energy: f64::NAN,
            residuals: Vec::with_capacity(if summary_only { 0 } else { capacity }),
            clamps: Vec::with_capacity(if summary_only { 0 } else { capacity }),
            between_rows: BetweenRows::default(),
            between_history: [(0.0, BetweenRows::ZERO); BETWEEN_HISTORY],
            between_steps: 0,
            interval_peaks: Vec::new(),
            interval_rows: usize::MAX,
            warnings: Vec::new(),
            summary_only,
            pushed: 0,
            layout,
            stream,
            fed_intervals: 0,
            stream_stale: false,
            max_residual: 0.0,
            clamped_rows: 0,
            truncated: false,
            last: None,
        }
    }

    pub(super) fn warn(&mut self, code: WarningCode, message: String) {
        crate::output::push_warning(&mut self.warnings, code, message);
    }

    /// Drop the rows after time `t` (an unstable stretch of a fixed-step run); keeps row 0.
    pub(super) fn truncate_after(&mut self, t: f64) {
        if self.summary_only {
            // the reductions cannot be undone: the caller runs it again with columns
            self.truncated = true;
            return;
        }
        let time = &self.data[..self.rows];
        self.rows = time.iter().position(|&time| time > t).unwrap_or(self.rows).max(1);
        self.stream_stale = true;
        self.residuals.truncate(self.rows);
        self.clamps.truncate(self.rows);
        self.pushed = self.rows;
        if self.between_steps > 0 {
            self.forget_between_rows_after(t);
        }
    }

    /// A step that writes no row: only its peaks are kept (non-finite values are the stability
    /// watch's and the next row's business).
    pub(super) fn observe_between_rows<M: Muscle, S: System>(&mut self, sim: &Simulation<M, S>, t: f64, y: &[f64], s: &MuscleSample) {
        if !self.system_peak_columns.is_empty() {
            // the system's values of this step, for its peaks
            sim.system.record(t, sim.system_states(y), s, &mut self.row);
        }
        let row = &self.row;
        self.between_rows.observe(t, s, self.system_peak_columns.iter().map(|&k| row[k - self.system_at]));
        self.between_history[self.between_steps % BETWEEN_HISTORY] = (t, self.between_rows);
        self.between_steps += 1;
        // a row was written since the open interval began: this step opens the next one
        if self.interval_rows != self.pushed {
            self.interval_rows = self.pushed;
            self.interval_peaks.push((t, s.tendon_force));
        } else if let Some(peak) = self.interval_peaks.last_mut() {
            if s.tendon_force > peak.1 {
                *peak = (t, s.tendon_force);
            }
        }
    }

    /// Forget the between-row steps after `t` (see [`Recorder::truncate_after`]).
    fn forget_between_rows_after(&mut self, t: f64) {
        let kept = (0..self.between_steps.min(BETWEEN_HISTORY))
            .map(|back| self.between_history[(self.between_steps - 1 - back) % BETWEEN_HISTORY])
            .find(|&(time, _)| time <= t);
        // (none kept in the history: no between-row step came before t, as the watch's window
        // is shorter than the history)
        self.between_rows = kept.map_or_else(BetweenRows::default, |(_, peaks)| peaks);
        self.interval_peaks.retain(|&(time, _)| time <= t);
        self.interval_rows = usize::MAX;
    }

    pub(super) fn last_time(&self) -> f64 {
        if let Some((t, _, _)) = &self.last {
            return *t;
        }
        // (column 0 is time, in either layout)
        if self.rows > 0 { self.data[self.rows - 1] } else { 0.0 }
    }

    /// Append one output row. A row with any non-finite value is not recorded: returns false.
    #[inline]
    pub(super) fn push<M: Muscle, S: System>(&mut self, sim: &Simulation<M, S>, t: f64, y: &[f64], s: &MuscleSample) -> bool {
        if self.summary_only && self.rows > 0 {
            return self.push_lean(sim, t, y, s);
        }
        let tendon_energy = sim.muscle.tendon_energy(s);
        let path = s.path;
        // tendon lengthening rate = path lengthening + fiber shortening along the tendon
        let tendon_lengthening = path.lengthening_speed + s.muscle_velocity_along_tendon;
        let (lo, f0) = (self.optimal_length, self.max_isometric_force);
        let w = sim.work_index;
        // the common columns, in the order of COMMON_COLUMNS
        let common = [
            t,
            s.excitation,
            s.activation,
            s.muscle_force,
            s.tendon_force,
            s.muscle_length,
            s.tendon_length,
            path.length,
            s.muscle_velocity,
            s.muscle_force * s.muscle_velocity,
            -s.tendon_force * tendon_lengthening,
            y[w],
            y[w + 1],
            tendon_energy,
            s.muscle_length / lo,
            s.muscle_force / f0,
            s.muscle_velocity / lo,
            s.muscle_force * s.muscle_velocity / (f0 * lo),
            s.active_force_length_multiplier,
            s.force_velocity_multiplier,
        ];
        // the parts' own columns, after the common ones (a fixed array: no heap, one check below)
        let mut parts = [0.0; MAX_PART_COLUMNS];
        let (model, system) = (self.system_at - self.model_at, self.columns.len() - self.system_at);
        if model > 0 {
            sim.muscle.record(s, &mut parts[..model]);
        }
        if system > 0 {
            sim.system.record(t, sim.system_states(y), s, &mut parts[model..model + system]);
        }
        let parts = &parts[..model + system];
        // (folded without a branch a value, in separate loops: a chained iterator cost more than
        // the checks themselves)
        let mut finite = s.residual.is_finite();
        for value in &common {
            finite &= value.is_finite();
        }
        for value in parts {
            finite &= value.is_finite();
        }
        if !finite {
            return false;
        }
        if self.summary_only {
            return self.push_summary_only(&common, parts, s);
        }
        if self.rows == self.capacity {
            self.grow();
        }
        // each value to its column (column k is the k-th run of `capacity` rows)
        let (at, capacity) = (self.rows, self.capacity);
        let (common_data, parts_data) = self.data.split_at_mut(COMMON_COLUMNS.len() * capacity);
        for (k, &value) in common.iter().enumerate() {
            common_data[k * capacity + at] = value;
        }
        for (k, &value) in parts.iter().enumerate() {
            parts_data[k * capacity + at] = value;
        }
        self.rows += 1;
        if self.initial_tendon_energy.is_nan() {
            self.initial_tendon_energy = tendon_energy;
        }
        self.reduce(&common, parts);
        self.residuals.push(s.residual.abs());
        self.clamps.push(s.clamped);
        self.pushed += 1;
        true
    }

    /// A summary-only row after the first: only what the reductions read is computed; the
    /// sample is kept, and its row written when the run ends.
    #[inline]
    fn push_lean<M: Muscle, S: System>(&mut self, sim: &Simulation<M, S>, t: f64, y: &[f64], s: &MuscleSample) -> bool {
        let w = sim.work_index;
        let tendon_energy = sim.muscle.tendon_energy(s);
        if !self.row.is_empty() {
            sim.system.record(t, sim.system_states(y), s, &mut self.row);
        }
        // the values the full row is made of (a product of finite values overflowing to
        // infinity is the one case told apart from a full run's check)
        let mut finite = s.residual.is_finite() & y[w].is_finite() & y[w + 1].is_finite() & tendon_energy.is_finite();
        for v in [s.excitation, s.activation, s.muscle_force, s.tendon_force, s.muscle_length, s.tendon_length, s.muscle_velocity, s.muscle_velocity_along_tendon, s.path.length, s.path.lengthening_speed, s.active_force_length_multiplier, s.force_velocity_multiplier] {
            finite &= v.is_finite();
        }
        for v in &self.row {
            finite &= v.is_finite();
        }
        if !finite {
            return false;
        }
        for &(t, force) in &self.interval_peaks[self.fed_intervals..] {
            self.stream.feed_force(t, force);
        }
        self.fed_intervals = self.interval_peaks.len();
        let (row, system_at) = (&self.row, self.system_at);
        let power = s.muscle_force * s.muscle_velocity;
        self.stream.observe(&self.layout, |k| match k {
            0 => t,
            3 => s.muscle_force,
            4 => s.tendon_force,
            5 => s.muscle_length,
            8 => s.muscle_velocity,
            9 => power,
            11 => y[w],
            13 => tendon_energy,
            _ => row[k - system_at],
        });
        match &mut self.last {
            Some((time, states, sample)) => {
                *time = t;
                crate::math::copy_small(states, y);
                *sample = *s;
            }
            None => self.last = Some((t, y.to_vec(), *s)),
        }
        self.rows = 2;
        self.pushed += 1;
        self.max_residual = larger(self.max_residual, s.residual.abs());
        self.clamped_rows += s.clamped as usize;
        true
    }

    /// The summary's reductions fed one row (the between-row peaks before it first, in t90's
    /// time order).
    #[inline(always)]
    fn reduce(&mut self, common: &[f64; COMMON_COLUMNS.len()], parts: &[f64]) {
        for &(t, force) in &self.interval_peaks[self.fed_intervals..] {
            self.stream.feed_force(t, force);
        }
        self.fed_intervals = self.interval_peaks.len();
        let n = common.len();
        self.stream.observe(&self.layout, |k| if k < n { common[k] } else { parts[k - n] });
    }

    /// Summary-only, at the end: the latest row written after the first.
    pub(super) fn write_last_row<M: Muscle, S: System>(&mut self, sim: &Simulation<M, S>) {
        if let Some((t, y, s)) = self.last.take() {
            // (through the full path, as the first row: slot 1, then back to the count)
            // (its reductions were made when it came: they are set aside meanwhile)
            let pushed = self.pushed;
            let (summary_only, rows) = (std::mem::replace(&mut self.summary_only, false), self.rows);
            let (stream, fed) = (std::mem::replace(&mut self.stream, RowStream::new(&self.layout)), self.fed_intervals);
            self.rows = 1;
            self.push(sim, t, &y, &s);
            self.residuals.clear();
            self.clamps.clear();
            (self.summary_only, self.rows, self.pushed) = (summary_only, rows, pushed);
            (self.stream, self.fed_intervals) = (stream, fed);
        }
    }

    /// A summary-only row: reduced at once; kept as the latest (row 0 stays).
    #[inline(always)]
    fn push_summary_only(&mut self, common: &[f64; COMMON_COLUMNS.len()], parts: &[f64], s: &MuscleSample) -> bool {
        self.reduce(common, parts);
        let at = self.rows.min(1);
        let n = common.len();
        let (common_data, parts_data) = self.data.split_at_mut(n * 2);
        for (k, &value) in common.iter().enumerate() {
            common_data[k * 2 + at] = value;
        }
        for (k, &value) in parts.iter().enumerate() {
            parts_data[k * 2 + at] = value;
        }
        self.rows = at + 1;
        self.pushed += 1;
        self.max_residual = larger(self.max_residual, s.residual.abs());
        self.clamped_rows += s.clamped as usize;
        true
    }

    /// Feed the recorded columns through the summary's reductions (a full run, at its end).
    pub(super) fn replay(&mut self) {
        let (rows, mut next) = (self.rows, 0);
        let mut stream = RowStream::new(&self.layout);
        let data = &self.data;
        for i in 0..rows {
            let t = data[i];
            while next < self.interval_peaks.len() && self.interval_peaks[next].0 < t {
                stream.feed_force(self.interval_peaks[next].0, self.interval_peaks[next].1);
                next += 1;
            }
            stream.observe(&self.layout, |k| data[k * rows + i]);
        }
        self.stream = stream;
    }

    /// Double the rows per column (a run longer than expected).
    #[cold]
    fn grow(&mut self) {
        let capacity = (2 * self.capacity).max(16);
        let mut data = vec![0.0; self.columns.len() * capacity];
        for k in 0..self.columns.len() {
            data[k * capacity..][..self.rows].copy_from_slice(&self.data[k * self.capacity..][..self.rows]);
        }
        self.data = data;
        self.capacity = capacity;
    }

    /// Close the gaps between the columns: `rows` per column, one after the other.
    pub(super) fn compact(&mut self) {
        if self.capacity != self.rows {
            for k in 1..self.columns.len() {
                self.data.copy_within(k * self.capacity..k * self.capacity + self.rows, k * self.rows);
            }
            self.data.truncate(self.columns.len() * self.rows);
            self.capacity = self.rows;
        }
    }
}
