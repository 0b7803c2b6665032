//! The run: one muscle model and one system composed into an ODE, integrated to a stop, with
//! its rows recorded and summarized. It knows the parts only through [`Muscle`] and [`System`].
//!
//! State vector: [muscle states | system states | muscle work [J] | contractile work [J]].
//! The two work quadratures integrate F_M·v_M and F_active·v_M (shortening positive).
//!
//! - [`fixed_step`]: forward Euler (the course) and RK4, with the stability watch;
//! - [`adaptive`]: Dormand–Prince 5(4) with dense output on the output grid;
//! - [`recorder`]: the columns, and the peaks of the steps between rows;
//! - [`summary`]: the summary figures, t90 and the energy balance;
//! - [`stability`]: the signatures of an explicit step past its stability limit;
//! - `stream`: the summary's reductions, row by row (live in a summary-only run).
//!
//! [`summarize`] runs without columns (the first and last rows only) and gives the same
//! summary as [`simulate`], bit for bit: both reduce the same rows with the same code.

mod adaptive;
pub mod estimate;
mod fixed_step;
pub mod progress;
mod recorder;
mod stability;
mod stream;
mod summary;

use crate::error::{Error, Result};
use crate::integrate::{Ode, StepStats};
use crate::muscles::{AnyMuscle, Muscle, MuscleSample, Path};
use crate::output::{Run, StopReason, Summary, WarningCode};
use crate::scenario::{Integrator, Scenario};
use crate::systems::{AnySystem, Drive, Start, System};
use recorder::Recorder;

/// How a run is integrated and when it stops (the scenario's fields outside the model and
/// the system).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunOptions {
    pub integrator: Integrator,
    /// [s]
    pub t_end: f64,
    /// [s]; null = every step (fixed step) or every 0.5 ms (dopri45).
    pub output_dt: Option<f64>,
    /// Stop when the muscle length ≤ this × optimal length.
    pub stop_norm_muscle_length: Option<f64>,
    pub max_steps: u64,
}

impl RunOptions {
    pub fn of(scenario: &Scenario) -> RunOptions {
        RunOptions {
            integrator: scenario.integrator,
            t_end: scenario.t_end,
            output_dt: scenario.output_dt,
            stop_norm_muscle_length: scenario.stop_norm_muscle_length,
            max_steps: scenario.max_steps,
        }
    }
}

/// Run a validated scenario to its stop condition.
pub fn simulate(scenario: &Scenario) -> Result<Run> {
    let muscle = AnyMuscle::from_model(&scenario.model, scenario.t_end);
    let system = AnySystem::from_spec(&scenario.system, muscle.architecture());
    run(muscle, system, &RunOptions::of(scenario))
}

/// Run a validated scenario and keep only its summary (the same as `simulate`'s).
pub fn summarize(scenario: &Scenario) -> Result<Summary> {
    let muscle = AnyMuscle::from_model(&scenario.model, scenario.t_end);
    let system = AnySystem::from_spec(&scenario.system, muscle.architecture());
    summarize_run(muscle, system, &RunOptions::of(scenario))
}

/// A scenario's parts composed at t = 0 and their initial state, as an ODE: for benchmarks of a
/// bare step (`integrate::euler_step`) outside any driver.
#[doc(hidden)]
pub fn prepare(scenario: &Scenario) -> Result<(Simulation<AnyMuscle, AnySystem>, Vec<f64>)> {
    let muscle = AnyMuscle::from_model(&scenario.model, scenario.t_end);
    let system = AnySystem::from_spec(&scenario.system, muscle.architecture());
    Simulation::start(muscle, system).map(|(sim, y, _)| (sim, y))
}

/// [`run`] without columns: the summary only.
pub fn summarize_run<M: Muscle + Clone, S: System + Clone>(muscle: M, system: S, options: &RunOptions) -> Result<Summary> {
    // a system whose figures read whole columns (a joint's time to 90°) needs them
    if system.summary_needs_rows() {
        return run(muscle, system, options).map(|run| run.summary);
    }
    let (summary, truncated) = run_with(muscle.clone(), system.clone(), options, true, &mut progress::Unobserved)?;
    // an unstable stretch is dropped from the rows, and the reductions cannot drop it: the
    // run again with rows (rare: only unstable runs pay twice)
    if truncated {
        return run(muscle, system, options).map(|run| run.summary);
    }
    Ok(summary.summary)
}

/// Run any muscle model on any system.
pub fn run<M: Muscle, S: System>(muscle: M, system: S, options: &RunOptions) -> Result<Run> {
    run_with(muscle, system, options, false, &mut progress::Unobserved).map(|(run, _)| run)
}

/// The run, with its columns or summary-only (then also whether rows were dropped).
fn run_with<M: Muscle, S: System>(muscle: M, system: S, options: &RunOptions, summary_only: bool, progress: &mut dyn progress::Progress) -> Result<(Run, bool)> {
    let (mut sim, y0, start) = Simulation::start(muscle, system)?;
    let mut recorder = Recorder::new(&sim, options, summary_only);
    for note in start.notes {
        recorder.warn(note.code, note.message);
    }
    let first = sim.sample(0.0, &y0);
    if !recorder.push(&sim, 0.0, &y0, &first) {
        return Err(Error::Numerical { message: "the initial state gives non-finite outputs; check the lengths and masses".into() });
    }
    let (stop, name, stats) = if below_stop_length(options, &sim, &first) {
        (StopReason::MinMuscleLength, "none", StepStats::default())
    } else {
        match options.integrator {
            Integrator::Euler { dt } => {
                let (stop, stats) = fixed_step::run(&mut sim, &mut recorder, options, y0, &first, dt, true, progress);
                (stop, "euler", stats)
            }
            Integrator::Rk4 { dt } => {
                let (stop, stats) = fixed_step::run(&mut sim, &mut recorder, options, y0, &first, dt, false, progress);
                (stop, "rk4", stats)
            }
            Integrator::Dopri45 { tolerance, max_step } => {
                let max_step = max_step.unwrap_or(sim.muscle.default_max_step());
                let (stop, stats) = adaptive::run(&mut sim, &mut recorder, options, y0, tolerance, max_step, progress);
                (stop, "dopri45", stats)
            }
        }
    };
    let truncated = recorder.truncated;
    Ok((recorder.finish(&sim, options, stop, name, stats, start.initialization), truncated))
}

/// Where the muscle's or the system's right-hand side jumps in (0, t_end), in order.
fn breakpoints<M: Muscle, S: System>(sim: &Simulation<M, S>, t_end: f64) -> Vec<f64> {
    let mut times = sim.muscle.breakpoints(t_end);
    times.extend(sim.system.breakpoints(t_end));
    crate::math::sorted_times(times, t_end)
}

/// Whether the muscle has shortened to the run's stop length.
#[inline]
fn below_stop_length<M: Muscle, S: System>(options: &RunOptions, sim: &Simulation<M, S>, sample: &MuscleSample) -> bool {
    options.stop_norm_muscle_length.is_some_and(|x| sample.muscle_length <= x * sim.optimal_length)
}

/// One muscle on one system, as an ODE, with its bookkeeping.
#[derive(Clone, Debug)]
pub struct Simulation<M, S> {
    pub muscle: M,
    pub system: S,
    /// Where the system's states start (= the muscle's state count).
    system_index: usize,
    /// Index of the muscle-work quadrature.
    work_index: usize,
    optimal_length: f64,
    /// Solve counters from the muscle's samples.
    pub solver_iterations: u64,
    pub solver_max_iterations: u32,
    /// The most recent sample and where it was taken, kept while `cache_samples` is set: the
    /// fixed-step drivers ask for the same point twice every step; the adaptive one only to
    /// check a stop length at a step's end (its last stage).
    last_sample: Option<(f64, MuscleSample)>,
    last_state: Vec<f64>,
    cache_samples: bool,
}

impl<M: Muscle, S: System> Simulation<M, S> {
    /// Compose the parts and set the state at t = 0 (the system starts the muscle).
    fn start(muscle: M, mut system: S) -> Result<(Self, Vec<f64>, Start)> {
        let system_index = muscle.state_count();
        let work_index = system_index + system.state_count();
        let mut y = vec![0.0; work_index + 2];
        let (y_muscle, rest) = y.split_at_mut(system_index);
        let start = system.start(&muscle, y_muscle, &mut rest[..work_index - system_index])?;
        let optimal_length = muscle.architecture().optimal_length;
        let mut sim = Simulation {
            muscle,
            system,
            system_index,
            work_index,
            optimal_length,
            solver_iterations: 0,
            solver_max_iterations: 0,
            last_sample: None,
            last_state: vec![0.0; work_index + 2],
            cache_samples: true,
        };
        // a switch already due at the start happens at once (a load below the resting force)
        if sim.event(0.0, &y).is_some_and(|value| value >= 0.0) {
            sim.apply_event(0.0, &mut y);
        }
        Ok((sim, y, start))
    }

    /// The system's states within `y`.
    #[inline(always)]
    fn system_states<'a>(&self, y: &'a [f64]) -> &'a [f64] {
        &y[self.system_index..self.work_index]
    }

    /// The path's length at (t, y) [m].
    #[inline(always)]
    fn path_length(&self, t: f64, y: &[f64]) -> f64 {
        self.system.drive(t, self.system_states(y)).length()
    }

    /// Evaluate the muscle at (t, y).
    #[inline]
    pub fn sample(&mut self, t: f64, y: &[f64]) -> MuscleSample {
        // asked twice for the same point: RK4's first stage after the output row, and the
        // adaptive driver after a step whose last stage was evaluated there
        if let Some((ct, cached)) = &self.last_sample {
            if *ct == t && self.last_state.iter().zip(y).all(|(a, b)| a == b) {
                return *cached;
            }
        }
        let sample = self.evaluate(t, y);
        if self.cache_samples {
            self.last_sample = Some((t, sample));
            crate::math::copy_small(&mut self.last_state, y);
        }
        sample
    }

    /// Evaluate the muscle at (t, y), without the cache.
    #[inline]
    fn evaluate(&mut self, t: f64, y: &[f64]) -> MuscleSample {
        let y_muscle = &y[..self.system_index];
        let path = match self.system.drive(t, self.system_states(y)) {
            Drive::Path(path) => path,
            Drive::ForceClamp { length, force } => Path { length, lengthening_speed: self.muscle.clamp_speed(t, y_muscle, length, force) },
        };
        let mut sample = self.muscle.sample(t, y_muscle, path);
        sample.path = path;
        self.solver_iterations += sample.iterations as u64;
        self.solver_max_iterations = self.solver_max_iterations.max(sample.iterations);
        sample
    }

    /// With a rigid tendon the path cannot be shorter than the shortest fiber allows; a moving
    /// load can still drive it there, and the run stops at that point.
    #[inline]
    fn path_overrun(&self, t: f64, y: &[f64]) -> bool {
        self.system.state_count() > 0 && self.muscle.path_too_short(self.path_length(t, y))
    }

    fn overrun_note(&self, t: f64) -> (WarningCode, String) {
        use crate::schema::{format_number, round_to_digits};
        let shortest = self.muscle.shortest_path().unwrap_or(0.0);
        (
            WarningCode::RigidPathOverrun,
            format!(
                "the fiber reached its minimum length with a rigid tendon at t = {} s (the path at {} m): the musculotendon cannot shorten further, so the run stops there",
                format_number(round_to_digits(t, 6)),
                format_number(round_to_digits(shortest, 6))
            ),
        )
    }

    /// The system's pending switch at (t, y) (see [`System::event`]).
    #[inline]
    fn event(&mut self, t: f64, y: &[f64]) -> Option<f64> {
        // (most systems have none: the sample is taken only when one is pending)
        self.system.event(t, self.system_states(y), &MuscleSample::default())?;
        let sample = self.sample(t, y);
        self.system.event(t, self.system_states(y), &sample)
    }

    /// Make the system's switch at (t, y).
    fn apply_event(&mut self, t: f64, y: &mut [f64]) {
        let (m, w) = (self.system_index, self.work_index);
        let (work, sample) = (y[w], self.sample(t, y));
        self.system.apply_event(t, &mut y[m..w], &self.muscle, &sample, work);
        // the right-hand side has changed at this point
        self.last_sample = None;
    }

    #[inline]
    fn at_limit(&self, y: &[f64]) -> bool {
        self.system.at_limit(self.system_states(y))
    }

    #[inline(always)]
    fn derivatives_from(&self, y: &[f64], sample: &MuscleSample, dy: &mut [f64]) {
        let (m, w) = (self.system_index, self.work_index);
        self.muscle.derivatives(&y[..m], sample, sample.path, &mut dy[..m]);
        self.system.derivatives(&y[m..w], sample, &mut dy[m..w]);
        dy[w] = sample.muscle_force * sample.muscle_velocity;
        dy[w + 1] = sample.active_force * sample.muscle_velocity;
    }
}

impl<M: Muscle, S: System> Ode for Simulation<M, S> {
    fn dim(&self) -> usize {
        self.work_index + 2
    }
    /// The work quadratures are error-controlled too, so that `muscle_work` is as accurate as
    /// the states (it is checked against the energy balance; a kink such as a slack tendon
    /// becoming taut would otherwise be stepped over).
    fn error_dim(&self) -> usize {
        self.dim()
    }
    #[inline]
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        let sample = self.sample(t, y);
        self.derivatives_from(y, &sample, dy);
    }
}
