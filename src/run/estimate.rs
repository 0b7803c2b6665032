//! A run's cost, estimated before it runs (cheaply: the start's static equilibrium and one
//! Jacobian, no steps), so that the page can decide where to run it, or not to.
//!
//! - fixed step: steps = ⌈t_end/dt⌉ exactly; right-hand-side evaluations = 1 (Euler) or 4 (RK4)
//!   per step; rows from the output grid.
//! - dopri45: a bound from the step each phase allows. Once settled the step is held by the
//!   explicit method's stability, h ≈ C/ρ (C fitted) (ρ: the spectral radius of the Jacobian at the
//!   start's state with the activation the excitation holds at t_end [1/s]), or by `max_step`; each start and excitation edge adds a transient whose
//!   step count grows as tol^(−1/5); below tol ≈ 1e-11 the error estimate meets rounding and
//!   rejected steps multiply. 6 evaluations per attempted step (FSAL).
//!
//! seconds = c_run(model) + evaluations·c_eval(model) + steps·c_step(integrator) + rows·c_row, with the c's
//! measured natively (tests/estimate.rs checks the whole within a factor of 3).

use super::{stability, Simulation};
use crate::error::Result;
use crate::muscles::{AnyMuscle, Muscle};
use crate::scenario::{Integrator, Model, Scenario, System, DEFAULT_ADAPTIVE_OUTPUT_DT};
use crate::systems::AnySystem;
use serde::Serialize;

/// h·ρ of the settled dopri45 step, fitted to measured runs (millard-suspended, -isometric,
/// elbow-flexion): well above Dormand–Prince's real-axis limit (3.3), as ρ here is the
/// Jacobian's at an unequilibrated state and the error control holds the step, not stability.
const SETTLED_STEP_RHO: f64 = 20.0;
/// Steps of one transient (the start, or an excitation edge) at tol = 1e-7.
const TRANSIENT_STEPS: f64 = 100.0;
/// Native seconds per right-hand-side evaluation.
const EVAL_SECONDS_COURSE: f64 = 30e-9;
const EVAL_SECONDS_MILLARD: f64 = 90e-9;
/// Native seconds per right-hand-side evaluation and per bin of Huxley's distribution.
const EVAL_SECONDS_HUXLEY_BIN: f64 = 5e-9;
/// Added per evaluation on a link segment.
const EVAL_SECONDS_HINGE: f64 = 120e-9;
/// Native seconds per step beyond its evaluations (stability watch, recorder, error control).
const STEP_SECONDS_FIXED: f64 = 30e-9;
const STEP_SECONDS_ADAPTIVE: f64 = 150e-9;
/// Native seconds per output row (sample, columns, reductions).
const ROW_SECONDS: f64 = 80e-9;
/// Native seconds per run whatever its length (the start's equilibrium, the summary), Millard.
const RUN_SECONDS_MILLARD: f64 = 150e-6;

/// What a run will cost, before it runs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Estimate {
    /// Steps attempted (fixed: exact; dopri45: accepted and rejected, estimated).
    pub steps: f64,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: f64,
    /// Output rows.
    pub rows: f64,
    /// Native seconds on the machine the constants were measured on [s] (the page scales it by
    /// its own measured speed).
    pub seconds: f64,
    /// 1/ρ at the start [s] (dopri45 only; null when the start has no dynamics to speak of).
    pub fastest_time_scale: Option<f64>,
    /// "exact" (fixed step) or "bound" (dopri45).
    pub kind: &'static str,
}

/// Estimate a validated scenario's cost without running it.
pub fn estimate(scenario: &Scenario) -> Result<Estimate> {
    let t_end = scenario.t_end;
    let cap = scenario.max_steps as f64;
    let (eval_seconds, run_seconds) = match scenario.model {
        Model::Course(_) => (EVAL_SECONDS_COURSE, 0.0),
        Model::Millard(_) => (EVAL_SECONDS_MILLARD, RUN_SECONDS_MILLARD),
        Model::Huxley(ref p) => (EVAL_SECONDS_COURSE + p.bins as f64 * EVAL_SECONDS_HUXLEY_BIN, 0.0),
    };
    // the link segment's geometry (moment arm, gravity torque) on every evaluation
    let eval_seconds = eval_seconds + if matches!(scenario.system, System::Hinge(_)) { EVAL_SECONDS_HINGE } else { 0.0 };
    let output_rows = |output_dt: f64| (t_end / output_dt).ceil() + 1.0;
    let (steps, evaluations, rows, time_scale, kind, step_seconds) = match scenario.integrator {
        Integrator::Euler { dt } | Integrator::Rk4 { dt } => {
            let per_step = if matches!(scenario.integrator, Integrator::Euler { .. }) { 1.0 } else { 4.0 };
            let steps = (t_end / dt - 1e-9).ceil().max(1.0).min(cap);
            let stride = scenario.output_dt.map_or(1.0, |o| (o / dt).round().max(1.0));
            (steps, steps * per_step, (steps / stride).ceil() + 1.0, None, "exact", STEP_SECONDS_FIXED)
        }
        Integrator::Dopri45 { tolerance, max_step } => {
            let muscle = AnyMuscle::from_model(&scenario.model, t_end);
            let system = AnySystem::from_spec(&scenario.system, muscle.architecture());
            let (sim, y0, _) = Simulation::start(muscle, system)?;
            let max_step = max_step.unwrap_or(sim.muscle.default_max_step());
            // the Jacobian where the run spends its time: the activation where the excitation
            // leaves it at t_end (the start's transient is counted apart)
            let mut settled_state = y0.clone();
            sim.muscle.settle_activation(t_end, &mut settled_state);
            let rho = stability::stiffness(&sim, t_end, &settled_state).max(stability::stiffness(&sim, 0.0, &y0)).max(sim.muscle.stiffness_bound());
            let rho = if rho.is_finite() && rho > 0.0 { rho } else { 0.0 };
            // the settled step: stability or the cap, never past t_end
            let settled = if rho > 0.0 { (SETTLED_STEP_RHO / rho).min(max_step) } else { max_step };
            let settled = settled.min(t_end);
            // each edge, and a switch of the system (a release), starts a transient
            let mut edges = super::breakpoints(&sim, t_end).len() as f64;
            let mut sim = sim;
            if sim.event(0.0, &y0).is_some() {
                edges += 1.0;
            }
            let transient = TRANSIENT_STEPS * (1e-7 / tolerance).powf(0.2) * (1.0 + edges);
            // rounding in the error estimate: rejected steps pile up below ~1e-12
            let rounding = 1.0 + 1e-13 / tolerance;
            let steps = ((t_end / settled + transient) * rounding).min(cap);
            let rows = output_rows(scenario.output_dt.unwrap_or(DEFAULT_ADAPTIVE_OUTPUT_DT));
            (steps, 6.0 * steps + 1.0, rows, (rho > 0.0).then(|| 1.0 / rho), "bound", STEP_SECONDS_ADAPTIVE)
        }
    };
    let seconds = run_seconds + evaluations * eval_seconds + steps * step_seconds + rows * ROW_SECONDS;
    Ok(Estimate { steps, rhs_evaluations: evaluations, rows, seconds, fastest_time_scale: time_scale, kind })
}
