//! Runs that report how far they have come and can be stopped, two ways:
//! - observed: the drivers ask a [`Progress`] every [`STEPS_PER_REPORT`] steps (fixed) or
//!   [`ADAPTIVE_STEPS_PER_REPORT`] attempts (dopri45); false stops the run;
//! - sliced ([`SlicedRun`]): advance to a time or by a number of steps, report where it is,
//!   continue. A worker runs a heavy case in slices of a few ms and reads its messages (Cancel)
//!   between them: a busy worker cannot, and a browser takes seconds to kill one.
//! Both take the very steps of the plain run (the drivers' `step`), so both equal it bit for bit.

use super::adaptive::Adaptive;
use super::fixed_step::FixedStep;
use super::recorder::Recorder;
use super::{below_stop_length, run_with, RunOptions, Simulation};
use crate::error::{Error, Result};
use crate::integrate::StepStats;
use crate::muscles::{AnyMuscle, Muscle};
use crate::output::{Initialization, Run, StopReason};
use crate::scenario::Integrator;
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

enum Driver {
    Fixed(FixedStep, &'static str),
    Adaptive(Adaptive),
    Ended(StopReason, StepStats, &'static str),
}

/// A run taken in slices: [`SlicedRun::advance`] to a time or by a number of steps, then
/// [`SlicedRun::time`] says where it is; [`SlicedRun::finish`] gives the run.
pub struct SlicedRun {
    sim: Simulation<AnyMuscle, AnySystem>,
    recorder: Recorder,
    options: RunOptions,
    driver: Driver,
    initialization: Initialization,
    t_end: f64,
}

impl SlicedRun {
    /// Start a validated scenario (the static equilibrium, the first row); no steps yet.
    pub fn start(scenario: &Scenario) -> Result<SlicedRun> {
        let muscle = AnyMuscle::from_model(&scenario.model, scenario.t_end);
        let system = AnySystem::from_spec(&scenario.system, muscle.architecture());
        let options = RunOptions::of(scenario);
        // as run_with
        let (mut sim, y0, start) = Simulation::start(muscle, system)?;
        let mut recorder = Recorder::new(&sim, &options, false);
        for note in start.notes {
            recorder.warn(note.code, note.message);
        }
        let first = sim.sample(0.0, &y0);
        if !recorder.push(&sim, 0.0, &y0, &first) {
            return Err(Error::Numerical { message: "the initial state gives non-finite outputs; check the lengths and masses".into() });
        }
        let driver = if below_stop_length(&options, &sim, &first) {
            Driver::Ended(StopReason::MinMuscleLength, StepStats::default(), "none")
        } else {
            match options.integrator {
                Integrator::Euler { dt } => Driver::Fixed(FixedStep::new(&mut sim, &recorder, &options, y0, &first, dt, true), "euler"),
                Integrator::Rk4 { dt } => Driver::Fixed(FixedStep::new(&mut sim, &recorder, &options, y0, &first, dt, false), "rk4"),
                Integrator::Dopri45 { tolerance, max_step } => {
                    let max_step = max_step.unwrap_or(sim.muscle.default_max_step());
                    Driver::Adaptive(Adaptive::new(&mut sim, &options, y0, tolerance, max_step))
                }
            }
        };
        Ok(SlicedRun { sim, recorder, options, driver, initialization: start.initialization, t_end: scenario.t_end })
    }

    /// Step until the time reaches `until` [s], `steps` steps have been taken, or the run
    /// ends; true when it has ended.
    pub fn advance(&mut self, until: f64, steps: u64) -> bool {
        let (sim, recorder, options) = (&mut self.sim, &mut self.recorder, &self.options);
        let ended = match &mut self.driver {
            Driver::Ended(..) => return true,
            Driver::Fixed(stepper, name) => {
                let mut ended = None;
                for _ in 0..steps {
                    if stepper.time() >= until && stepper.time() < self.t_end {
                        break;
                    }
                    if let Some((stop, stats)) = stepper.step(sim, recorder, options) {
                        ended = Some((stop, stats, *name));
                        break;
                    }
                }
                ended
            }
            Driver::Adaptive(stepper) => {
                let mut ended = None;
                for _ in 0..steps {
                    if stepper.time() >= until && stepper.time() < self.t_end {
                        break;
                    }
                    if let Some((stop, stats)) = stepper.step(sim, recorder, options) {
                        ended = Some((stop, stats, "dopri45"));
                        break;
                    }
                }
                ended
            }
        };
        match ended {
            Some((stop, stats, name)) => {
                self.driver = Driver::Ended(stop, stats, name);
                true
            }
            None => false,
        }
    }

    /// The simulated time reached [s].
    pub fn time(&self) -> f64 {
        match &self.driver {
            Driver::Fixed(stepper, _) => stepper.time(),
            Driver::Adaptive(stepper) => stepper.time(),
            Driver::Ended(..) => self.t_end.min(self.recorder.last_time()),
        }
    }

    /// The run's t_end [s].
    pub fn t_end(&self) -> f64 {
        self.t_end
    }

    /// The run (taking the steps left, if any).
    pub fn finish(mut self) -> Run {
        while !self.advance(f64::INFINITY, u64::MAX) {}
        let Driver::Ended(stop, stats, name) = self.driver else { unreachable!("advance ended the run") };
        self.recorder.finish(&self.sim, &self.options, stop, name, stats, self.initialization)
    }
}
