//! Adaptive Dormand–Prince 5(4) from t = 0 to t_end, never stepping over an excitation
//! breakpoint, with rows on the uniform output_dt grid [s] from the 5th-order dense output.

use super::progress::{Progress, ADAPTIVE_STEPS_PER_REPORT};
use super::recorder::Recorder;
use super::{below_stop_length, RunOptions, Simulation};
use crate::integrate::{Dopri45, Ode, StepStats};
use crate::muscles::Muscle;
use crate::output::{StopReason, WarningCode};
use crate::scenario::DEFAULT_ADAPTIVE_OUTPUT_DT;
use crate::schema::{format_number, round_to_digits};
use crate::systems::System;

fn non_finite_note(t: f64) -> String {
    format!("the solution became non-finite at t = {} s; use a smaller tolerance", format_number(round_to_digits(t, 6)))
}

/// A Dormand–Prince run in progress: [`Adaptive::step`] takes one step (the plain run takes
/// them all in one go, a sliced run some at a time: the same code, so the same bits).
pub(super) struct Adaptive {
    t_end: f64,
    integrator: Dopri45,
    output_dt: f64,
    breakpoints: Vec<f64>,
    next_break: usize,
    next_output: u64,
    t: f64,
    y: Vec<f64>,
    y_out: Vec<f64>,
}

impl Adaptive {
    pub(super) fn new<M: Muscle, S: System>(sim: &mut Simulation<M, S>, options: &RunOptions, y0: Vec<f64>, tolerance: f64, max_step: f64) -> Self {
        let t_end = options.t_end;
        let integrator = Dopri45::new(sim.dim(), tolerance, max_step);
        // only the stop-length check below asks for a point twice
        sim.cache_samples = options.stop_norm_muscle_length.is_some();
        let output_dt = options.output_dt.unwrap_or(DEFAULT_ADAPTIVE_OUTPUT_DT);
        let mut breakpoints = super::breakpoints(sim, t_end);
        breakpoints.push(t_end);
        let y_out = vec![0.0; y0.len()];
        Adaptive { t_end, integrator, output_dt, breakpoints, next_break: 0, next_output: 1, t: 0.0, y: y0, y_out }
    }

    /// The time reached [s].
    pub(super) fn time(&self) -> f64 {
        self.t
    }

    /// One step; the stop reason and the counts when the run has ended.
    #[inline]
    pub(super) fn step<M: Muscle, S: System>(&mut self, sim: &mut Simulation<M, S>, recorder: &mut Recorder, options: &RunOptions) -> Option<(StopReason, StepStats)> {
        let (t_end, output_dt) = (self.t_end, self.output_dt);
        if self.t >= t_end {
            return self.close(sim, recorder);
        }
        let (mut t, mut next_break, mut next_output) = (self.t, self.next_break, self.next_output);
        let Adaptive { integrator, breakpoints, y, y_out, .. } = self;
        let (integrator, y, y_out): (&mut Dopri45, &mut Vec<f64>, &mut Vec<f64>) = (integrator, y, y_out);
        let (mut integrator, mut y, mut y_out) = (integrator, y, y_out);
        let breakpoints = &*breakpoints;
            if integrator.stats.accepted_steps + integrator.stats.rejected_steps >= options.max_steps {
                return Some((StopReason::StepCap, integrator.stats));
            }
            while breakpoints[next_break] <= t {
                next_break += 1;
            }
            let limit = breakpoints[next_break];
            let Some(step) = integrator.step(sim, t, &y, limit) else {
                recorder.warn(WarningCode::StepTooSmall, format!("the adaptive step fell below its minimum at t = {t} s"));
                return Some((StopReason::StepTooSmall, integrator.stats));
            };
            let mut t_new = if step.t0 + step.h >= limit {
                // the right-hand side may jump here: do not reuse the stored derivative
                integrator.reset();
                limit
            } else {
                step.t0 + step.h
            };
            // a switch of the system inside the step: the step ends there, found on the dense output
            let end = integrator.end_state().to_vec();
            let switch = match (sim.event(t, &y), sim.event(t_new, &end)) {
                (Some(before), Some(after)) if before < 0.0 && after >= 0.0 => Some(locate(sim, &mut integrator, t, t_new, &mut y_out, |sim, t, y| sim.event(t, y).is_some_and(|v| v >= 0.0))),
                _ => None,
            };
            if let Some(t_event) = switch {
                t_new = t_event;
            }
            // leaving the system's range ends the run where it happens
            let limit_at = sim.at_limit(integrator.end_state()).then(|| locate(sim, &mut integrator, t, t_new, &mut y_out, |sim, _, y| sim.at_limit(y)));
            if let Some(t_limit) = limit_at {
                t_new = t_limit;
            }
            if t_new <= t {
                // a step below the spacing of floating-point times makes no progress
                recorder.warn(WarningCode::StepTooSmall, format!("the adaptive step fell below the resolution of the time at t = {t} s"));
                return Some((StopReason::StepTooSmall, integrator.stats));
            }
            // dense output on the uniform grid inside this step
            loop {
                let t_out = next_output as f64 * output_dt;
                if t_out > t_new * (1.0 + 1e-14) || t_out > t_end * (1.0 + 1e-12) {
                    break;
                }
                let t_out = t_out.min(t_end);
                integrator.interpolate(sim, t_out, &mut y_out);
                if sim.path_overrun(t_out, &y_out) {
                    let (code, note) = sim.overrun_note(t_out);
                    recorder.warn(code, note);
                    return Some((StopReason::MinMuscleLength, integrator.stats));
                }
                let sample = sim.sample(t_out, &y_out);
                if !recorder.push(sim, t_out, &y_out, &sample) {
                    recorder.warn(WarningCode::Unstable, non_finite_note(t_out));
                    return Some((StopReason::Unstable, integrator.stats));
                }
                next_output += 1;
                if below_stop_length(options, sim, &sample) {
                    return Some((StopReason::MinMuscleLength, integrator.stats));
                }
            }
            if let Some(t_limit) = limit_at {
                integrator.interpolate(sim, t_limit, &mut y);
                if recorder.last_time() < t_limit {
                    let sample = sim.sample(t_limit, &y);
                    recorder.push(sim, t_limit, &y, &sample);
                }
                return Some((StopReason::JointLimit, integrator.stats));
            }
            t = t_new;
            match switch {
                Some(t_event) => {
                    integrator.interpolate(sim, t_event, &mut y);
                    sim.apply_event(t_event, &mut y);
                    integrator.reset();
                }
                None => crate::math::copy_small(&mut y, integrator.end_state()),
            }
            if sim.path_overrun(t, &y) {
                let (code, note) = sim.overrun_note(t);
                recorder.warn(code, note);
                return Some((StopReason::MinMuscleLength, integrator.stats));
            }
            if options.stop_norm_muscle_length.is_some() {
                // (the last stage was evaluated at this point: the cache answers)
                let sample = sim.sample(t, &y);
                if below_stop_length(options, sim, &sample) {
                    if !recorder.push(sim, t, &y, &sample) {
                        recorder.warn(WarningCode::Unstable, non_finite_note(t));
                        return Some((StopReason::Unstable, integrator.stats));
                    }
                    return Some((StopReason::MinMuscleLength, integrator.stats));
                }
            }
            (self.t, self.next_break, self.next_output) = (t, next_break, next_output);
        None
    }

    /// The end at t_end.
    fn close<M: Muscle, S: System>(&mut self, sim: &mut Simulation<M, S>, recorder: &mut Recorder) -> Option<(StopReason, StepStats)> {
        let Adaptive { t_end, integrator, t, y, .. } = self;
        let (t_end, t) = (*t_end, *t);
        // close on t_end if the grid did not land there
        if recorder.last_time() < t_end * (1.0 - 1e-12) {
            let sample = sim.sample(t, &y);
            if !recorder.push(sim, t, &y, &sample) {
                recorder.warn(WarningCode::Unstable, non_finite_note(t));
                return Some((StopReason::Unstable, integrator.stats));
            }
        }
        Some((StopReason::TimeLimit, integrator.stats))
    }
}

pub(super) fn run<M: Muscle, S: System>(sim: &mut Simulation<M, S>, recorder: &mut Recorder, options: &RunOptions, y0: Vec<f64>, tolerance: f64, max_step: f64, progress: &mut dyn Progress) -> (StopReason, StepStats) {
    let mut stepper = Adaptive::new(sim, options, y0, tolerance, max_step);
    let mut until_report = ADAPTIVE_STEPS_PER_REPORT;
    loop {
        if let Some(end) = stepper.step(sim, recorder, options) {
            return end;
        }
        // the observer stopped the run: its result is dropped (see `progress`)
        until_report -= 1;
        if until_report == 0 {
            until_report = ADAPTIVE_STEPS_PER_REPORT;
            if !progress.reached(stepper.t) {
                return (StopReason::StepCap, stepper.integrator.stats);
            }
        }
    }
}

/// The first time in (t0, t1] where `reached` holds within the last step (it holds at t1 and
/// not at t0): bisection on the dense output, to the resolution of the time.
fn locate<M: Muscle, S: System>(sim: &mut Simulation<M, S>, integrator: &mut Dopri45, t0: f64, t1: f64, scratch: &mut [f64], reached: impl Fn(&mut Simulation<M, S>, f64, &[f64]) -> bool) -> f64 {
    let (mut low, mut high) = (t0, t1);
    for _ in 0..200 {
        let middle = 0.5 * (low + high);
        if middle <= low || middle >= high {
            break;
        }
        integrator.interpolate(sim, middle, scratch);
        if reached(sim, middle, scratch) {
            high = middle;
        } else {
            low = middle;
        }
    }
    high
}
