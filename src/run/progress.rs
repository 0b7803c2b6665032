//! A run that reports how far it has come and can be stopped: the drivers ask a [`Progress`]
//! every [`STEPS_PER_REPORT`] steps (fixed) or [`ADAPTIVE_STEPS_PER_REPORT`] attempts
//! (dopri45). Asking changes nothing in the arithmetic, so an observed run equals the plain
//! run bit for bit; the observer decides how often to pass it on (the page: every 50 ms).

use super::{run_with, RunOptions};
use crate::error::Result;
use crate::muscles::{AnyMuscle, Muscle};
use crate::output::Run;
use crate::scenario::Scenario;
use crate::systems::{AnySystem, System};

/// Fixed steps between reports (about 0.1 ms of work for a Millard RK4 step).
pub const STEPS_PER_REPORT: u64 = 256;
/// Adaptive step attempts between reports (6 evaluations each).
pub const ADAPTIVE_STEPS_PER_REPORT: u64 = 64;

/// Told the simulated time reached [s]; false stops the run.
pub trait Progress {
    fn reached(&mut self, t: f64) -> bool;
}

/// No observer (the plain run).
pub struct Unobserved;

impl Progress for Unobserved {
    #[inline]
    fn reached(&mut self, _t: f64) -> bool {
        true
    }
}

impl<F: FnMut(f64) -> bool> Progress for F {
    #[inline]
    fn reached(&mut self, t: f64) -> bool {
        self(t)
    }
}

/// Remembers whether the observer stopped the run (the drivers end it as at a step cap).
struct Stopper<'a> {
    inner: &'a mut dyn Progress,
    stopped: bool,
}

impl Progress for Stopper<'_> {
    fn reached(&mut self, t: f64) -> bool {
        let go_on = self.inner.reached(t);
        self.stopped |= !go_on;
        go_on
    }
}

/// Run a validated scenario, reporting progress; `None` when the observer stopped it.
pub fn simulate_observed(scenario: &Scenario, progress: &mut dyn Progress) -> Result<Option<Run>> {
    let muscle = AnyMuscle::from_model(&scenario.model, scenario.t_end);
    let system = AnySystem::from_spec(&scenario.system, muscle.architecture());
    run_observed(muscle, system, &RunOptions::of(scenario), progress)
}

/// [`super::run`] with an observer.
pub fn run_observed<M: Muscle, S: System>(muscle: M, system: S, options: &RunOptions, progress: &mut dyn Progress) -> Result<Option<Run>> {
    let mut stopper = Stopper { inner: progress, stopped: false };
    let (run, _) = run_with(muscle, system, options, false, &mut stopper)?;
    Ok((!stopper.stopped).then_some(run))
}
