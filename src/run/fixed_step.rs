//! Forward Euler (the course's x(t + Δt) = x + Δt·f) and classical RK4 with a fixed step dt
//! [s] to t_end, an output row every output_dt/dt steps, watched for the signatures of an
//! explicit step past its stability limit.

use super::progress::{Progress, STEPS_PER_REPORT};
use super::recorder::Recorder;
use super::stability::StabilityWatch;
use super::{below_stop_length, RunOptions, Simulation};
use crate::integrate::{euler_advance, Ode, Rk4, StepStats};
use crate::muscles::{Muscle, MuscleSample};
use crate::output::{StopReason, WarningCode};
use crate::systems::System;

/// A fixed-step run in progress: [`FixedStep::step`] takes one step (the plain run takes them
/// all in one go, a sliced run some at a time: the same code, so the same bits).
pub(super) struct FixedStep {
    t_end: f64,
    dt: f64,
    euler: bool,
    stride: u64,
    total: u64,
    n: u64,
    stats: StepStats,
    watch: StabilityWatch,
    breakpoints: Vec<f64>,
    next_break: usize,
    rk4: Rk4,
    slope: Vec<f64>,
    until_row: u64,
    t: f64,
    y: Vec<f64>,
    sample: MuscleSample,
    event: Option<f64>,
}

impl FixedStep {
    pub(super) fn new<M: Muscle, S: System>(sim: &mut Simulation<M, S>, recorder: &Recorder, options: &RunOptions, y0: Vec<f64>, first: &MuscleSample, dt: f64, euler: bool) -> Self {
        let t_end = options.t_end;
        let stride = options.output_dt.map_or(1, |o| ((o / dt).round() as u64).max(1));
        let total = (t_end / dt - 1e-9).ceil().max(1.0) as u64;
        let watch = StabilityWatch::new(recorder.max_isometric_force, dt, euler, &y0, first.tendon_force);
        // RK4's stages must not straddle an excitation edge (its order would drop to one there):
        // a step across one is taken in two, onto the edge from the left and on from its right
        let breakpoints = if euler { Vec::new() } else { super::breakpoints(sim, t_end) };
        // the system's pending switch (a load let go), made at the end of the step that crosses it
        let event = sim.event(0.0, &y0);
        FixedStep {
            t_end,
            dt,
            euler,
            stride,
            total,
            n: 0,
            stats: StepStats::default(),
            watch,
            breakpoints,
            next_break: 0,
            rk4: Rk4::new(sim.dim()),
            slope: vec![0.0; sim.dim()],
            // steps to the next output row (a countdown: `n % stride` was a division every step)
            until_row: stride,
            t: 0.0,
            y: y0,
            sample: *first,
            event,
        }
    }

    /// The time reached [s].
    pub(super) fn time(&self) -> f64 {
        self.t
    }

    /// One step; the stop reason and the counts when the run has ended.
    #[inline(always)]
    pub(super) fn step<M: Muscle, S: System>(&mut self, sim: &mut Simulation<M, S>, recorder: &mut Recorder, options: &RunOptions) -> Option<(StopReason, StepStats)> {
        self.n += 1;
        let (n, total, dt, t_end, euler) = (self.n, self.total, self.dt, self.t_end, self.euler);
        if n > total {
            return Some((StopReason::TimeLimit, self.stats));
        }
        let FixedStep { stats, watch, breakpoints, next_break, rk4, slope, until_row, t, y, sample, event, stride, .. } = self;
        let (breakpoints, stride) = (&*breakpoints, *stride);
        if n > options.max_steps {
            // the state reached is the run's last row, on the output grid or not
            if recorder.last_time() < *t {
                recorder.push(sim, *t, y, sample);
            }
            return Some((StopReason::StepCap, *stats));
        }
        // the last step is shortened to land on t_end
        let h = if n == total { t_end - dt * (n - 1) as f64 } else { dt };
        let t_next = if n == total { t_end } else { dt * n as f64 };
        if euler {
            // f(t, y) from the sample already taken for the last row
            sim.derivatives_from(y, sample, slope);
            euler_advance(y, h, slope, stats);
        } else {
            while *next_break < breakpoints.len() && breakpoints[*next_break] <= *t {
                *next_break += 1;
            }
            let mut t_part = *t;
            while *next_break < breakpoints.len() && breakpoints[*next_break] < t_next {
                let edge = breakpoints[*next_break];
                rk4.step_onto_jump(sim, t_part, y, edge - t_part, stats);
                (t_part, *next_break) = (edge, *next_break + 1);
            }
            rk4.step(sim, t_part, y, if t_part == *t { h } else { t_next - t_part }, stats);
        }
        *t = t_next;
        let t = *t;
        if !y.iter().all(|v| v.is_finite()) {
            recorder.warn(WarningCode::Unstable, watch.non_finite_note(sim, t));
            return Some((StopReason::Unstable, *stats));
        }
        if sim.path_overrun(t, y) {
            let (code, note) = sim.overrun_note(t);
            recorder.warn(code, note);
            return Some((StopReason::MinMuscleLength, *stats));
        }
        if let Some(before) = *event {
            match sim.event(t, y) {
                Some(after) if before < 0.0 && after >= 0.0 => {
                    sim.apply_event(t, y);
                    *event = sim.event(t, y);
                }
                now => *event = now,
            }
        }
        // (RK4's first stage asks for this point again: the cache answers it)
        *sample = if euler { sim.evaluate(t, y) } else { sim.sample(t, y) };
        // step-to-step zig-zag or geometric growth: the explicit step is unstable here
        if let Some((note, trusted)) = watch.observe(sim, t, y, sample.tendon_force) {
            // the zig-zag of the last steps is numerical garbage: do not show it
            recorder.truncate_after(trusted);
            recorder.warn(WarningCode::Unstable, note);
            return Some((StopReason::Unstable, *stats));
        }
        let below = below_stop_length(options, sim, sample);
        *until_row -= 1;
        let on_grid = *until_row == 0;
        if on_grid {
            *until_row = stride;
        }
        if on_grid || n == total || below {
            if !recorder.push(sim, t, y, sample) {
                recorder.warn(WarningCode::Unstable, watch.non_finite_note(sim, t));
                return Some((StopReason::Unstable, *stats));
            }
        } else {
            recorder.observe_between_rows(sim, t, y, sample);
        }
        if below {
            return Some((StopReason::MinMuscleLength, *stats));
        }
        if sim.at_limit(y) {
            if n != total && !on_grid {
                recorder.push(sim, t, y, sample);
            }
            return Some((StopReason::JointLimit, *stats));
        }
        None
    }
}

pub(super) fn run<M: Muscle, S: System>(sim: &mut Simulation<M, S>, recorder: &mut Recorder, options: &RunOptions, y0: Vec<f64>, first: &MuscleSample, dt: f64, euler: bool, progress: &mut dyn Progress) -> (StopReason, StepStats) {
    let mut stepper = FixedStep::new(sim, recorder, options, y0, first, dt, euler);
    loop {
        if let Some(end) = stepper.step(sim, recorder, options) {
            return end;
        }
        // the observer stopped the run: its result is dropped (see `progress`)
        if stepper.n % STEPS_PER_REPORT == 0 && !progress.reached(stepper.t) {
            return (StopReason::StepCap, stepper.stats);
        }
    }
}
