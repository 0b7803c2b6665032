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

pub(super) fn run<M: Muscle, S: System>(sim: &mut Simulation<M, S>, recorder: &mut Recorder, options: &RunOptions, y0: Vec<f64>, first: &MuscleSample, dt: f64, euler: bool, progress: &mut dyn Progress) -> (StopReason, StepStats) {
    let t_end = options.t_end;
    let stride = options.output_dt.map_or(1, |o| ((o / dt).round() as u64).max(1));
    let total = (t_end / dt - 1e-9).ceil().max(1.0) as u64;
    let mut stats = StepStats::default();
    let mut watch = StabilityWatch::new(recorder.max_isometric_force, dt, euler, &y0, first.tendon_force);
    // RK4's stages must not straddle an excitation edge (its order would drop to one there):
    // a step across one is taken in two, onto the edge from the left and on from its right
    let breakpoints = if euler { Vec::new() } else { super::breakpoints(sim, t_end) };
    let mut next_break = 0;
    let mut rk4 = Rk4::new(sim.dim());
    let mut slope = vec![0.0; sim.dim()];
    // steps to the next output row (a countdown: `n % stride` was a division every step)
    let mut until_row = stride;
    let (mut t, mut y, mut sample) = (0.0, y0, *first);
    // the system's pending switch (a load let go), made at the end of the step that crosses it
    let mut event = sim.event(0.0, &y);
    for n in 1..=total {
        if n > options.max_steps {
            // the state reached is the run's last row, on the output grid or not
            if recorder.last_time() < t {
                recorder.push(sim, t, &y, &sample);
            }
            return (StopReason::StepCap, stats);
        }
        // the observer stopped the run: its result is dropped (see `progress`)
        if n % STEPS_PER_REPORT == 0 && !progress.reached(t) {
            return (StopReason::StepCap, stats);
        }
        // the last step is shortened to land on t_end
        let h = if n == total { t_end - dt * (n - 1) as f64 } else { dt };
        let t_next = if n == total { t_end } else { dt * n as f64 };
        if euler {
            // f(t, y) from the sample already taken for the last row
            sim.derivatives_from(&y, &sample, &mut slope);
            euler_advance(&mut y, h, &slope, &mut stats);
        } else {
            while next_break < breakpoints.len() && breakpoints[next_break] <= t {
                next_break += 1;
            }
            let mut t_part = t;
            while next_break < breakpoints.len() && breakpoints[next_break] < t_next {
                let edge = breakpoints[next_break];
                rk4.step_onto_jump(sim, t_part, &mut y, edge - t_part, &mut stats);
                (t_part, next_break) = (edge, next_break + 1);
            }
            rk4.step(sim, t_part, &mut y, if t_part == t { h } else { t_next - t_part }, &mut stats);
        }
        t = t_next;
        if !y.iter().all(|v| v.is_finite()) {
            recorder.warn(WarningCode::Unstable, watch.non_finite_note(sim, t));
            return (StopReason::Unstable, stats);
        }
        if sim.path_overrun(t, &y) {
            let (code, note) = sim.overrun_note(t);
            recorder.warn(code, note);
            return (StopReason::MinMuscleLength, stats);
        }
        if let Some(before) = event {
            match sim.event(t, &y) {
                Some(after) if before < 0.0 && after >= 0.0 => {
                    sim.apply_event(t, &mut y);
                    event = sim.event(t, &y);
                }
                now => event = now,
            }
        }
        // (RK4's first stage asks for this point again: the cache answers it)
        sample = if euler { sim.evaluate(t, &y) } else { sim.sample(t, &y) };
        // step-to-step zig-zag or geometric growth: the explicit step is unstable here
        if let Some((note, trusted)) = watch.observe(sim, t, &y, sample.tendon_force) {
            // the zig-zag of the last steps is numerical garbage: do not show it
            recorder.truncate_after(trusted);
            recorder.warn(WarningCode::Unstable, note);
            return (StopReason::Unstable, stats);
        }
        let below = below_stop_length(options, sim, &sample);
        until_row -= 1;
        let on_grid = until_row == 0;
        if on_grid {
            until_row = stride;
        }
        if on_grid || n == total || below {
            if !recorder.push(sim, t, &y, &sample) {
                recorder.warn(WarningCode::Unstable, watch.non_finite_note(sim, t));
                return (StopReason::Unstable, stats);
            }
        } else {
            recorder.observe_between_rows(sim, t, &y, &sample);
        }
        if below {
            return (StopReason::MinMuscleLength, stats);
        }
        if sim.at_limit(&y) {
            if n != total && !on_grid {
                recorder.push(sim, t, &y, &sample);
            }
            return (StopReason::JointLimit, stats);
        }
    }
    (StopReason::TimeLimit, stats)
}
