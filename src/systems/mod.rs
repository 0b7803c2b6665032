//! Systems: what the musculotendon pulls on, and the run driver.
//!
//! - `isometric`: both ends fixed; the muscle states only.
//! - `mass`: a mass on a horizontal track (no gravity), the assignment's Part 2.
//! - `suspended`: a mass hanging under gravity, the lecture's x1 (position, down), x2 (its
//!   velocity), x3 (fiber length), with l_T = x1 − x3·cos φ and ẋ2 = g − F_T/m.
//!
//! State vector: [muscle states (see [`muscle`]), load states (l_MT, dl_MT/dt), muscle work, CE work].
//! The mass states are the musculotendon length and its lengthening speed; a horizontal mass
//! is the same equations with g = 0.

pub mod muscle;

use crate::error::{Error, Result};
use crate::integrate::{euler_advance, rk4_step, rk4_step_onto_jump, Dopri45, Ode, State, StepStats, MAX_DIM};
use crate::musculotendon::{EquilibriumStatus, Millard};
use crate::output::{Column, Initialization, Run, StopReason, Summary, Warning, WarningCode};
use crate::scenario::{Integrator, Model, Scenario, System};
use crate::math::{larger, smaller};
use crate::schema::{format_number, round_to_digits};
use crate::curves::bezier::AffineWarmStart;
use muscle::{MuscleModel, MuscleSample};

/// What the musculotendon's free end is attached to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Load {
    /// Fixed musculotendon length [m].
    Fixed { length: f64 },
    /// A point mass [kg] under gravity [m/s²] acting to lengthen the musculotendon.
    Mass { mass: f64, gravity: f64 },
}

/// A system ready to integrate: the ODE and its bookkeeping.
#[derive(Clone, Debug)]
pub struct Simulation {
    pub muscle: MuscleModel,
    pub load: Load,
    /// Index of the first load state (= number of muscle states).
    load_index: usize,
    /// Index of the muscle-work quadrature.
    work_index: usize,
    /// Where the last damped velocity solve ended, to start the next.
    velocity_warm_start: AffineWarmStart,
    /// Velocity-solve counters.
    pub solver_iterations: u64,
    pub solver_max_iterations: u32,
    /// The most recent sample and where it was taken, kept only while `cache_samples` is set.
    last_sample: Option<(f64, State, MuscleSample)>,
    /// Whether [`Simulation::sample`] keeps its last sample: the fixed-step drivers ask for the
    /// same point twice every step; the adaptive one only to check a stop length at a step's
    /// end (its last stage). Otherwise keeping it costs ~3 % of a Millard run for nothing.
    cache_samples: bool,
}

impl Simulation {
    /// Musculotendon length and lengthening speed in state `y`.
    #[inline]
    fn path(&self, y: &State) -> (f64, f64) {
        match self.load {
            Load::Fixed { length } => (length, 0.0),
            Load::Mass { .. } => (y[self.load_index], y[self.load_index + 1]),
        }
    }

    /// Evaluate the muscle at (t, y).
    #[inline]
    pub fn sample(&mut self, t: f64, y: &State) -> MuscleSample {
        // asked twice for the same point: RK4's first stage after the output row, and the
        // adaptive driver after a step whose last stage was evaluated there
        if let Some((ct, cy, cached)) = &self.last_sample {
            if *ct == t && cy == y {
                return *cached;
            }
        }
        let sample = self.evaluate(t, y);
        if self.cache_samples {
            self.last_sample = Some((t, *y, sample));
        }
        sample
    }

    /// Evaluate the muscle at (t, y), without the cache.
    #[inline]
    fn evaluate(&mut self, t: f64, y: &State) -> MuscleSample {
        let (l_mt, v_mt) = self.path(y);
        let sample = self.muscle.sample(t, &y[..self.load_index], l_mt, v_mt, &mut self.velocity_warm_start);
        self.solver_iterations += sample.iterations as u64;
        self.solver_max_iterations = self.solver_max_iterations.max(sample.iterations);
        sample
    }

    /// With a rigid tendon the fiber cannot shorten below its minimum length, so the path cannot
    /// be shorter than the tendon slack length plus the shortest fiber along the tendon. A moving
    /// load can still drive it there; the run stops at that point.
    fn rigid_path_overrun(&self, y: &State) -> bool {
        match (&self.muscle, self.load) {
            (MuscleModel::Millard { muscle, .. }, Load::Mass { .. }) if muscle.is_rigid() => {
                let (l_mt, _) = self.path(y);
                let shortest = muscle.min_fiber_length * muscle.cos_pennation(muscle.min_fiber_length);
                l_mt - muscle.params.tendon_slack_length < shortest * (1.0 - 1e-12)
            }
            _ => false,
        }
    }

    fn rigid_overrun_note(&self, t: f64) -> String {
        let min = match &self.muscle {
            MuscleModel::Millard { muscle, .. } => muscle.min_fiber_length,
            MuscleModel::Course(_) => 0.0,
        };
        format!(
            "the fiber reached its minimum length ({} m) with a rigid tendon at t = {} s: the musculotendon cannot shorten further, so the run stops there",
            format_number(round_to_digits(min, 6)),
            format_number(round_to_digits(t, 6))
        )
    }

    fn derivatives_from(&self, t: f64, y: &State, sample: &MuscleSample, dy: &mut State) {
        let (_, v_mt) = self.path(y);
        self.muscle.derivatives(t, &y[..self.load_index], sample, v_mt, &mut dy[..self.load_index]);
        if let Load::Mass { mass, gravity } = self.load {
            dy[self.load_index] = v_mt;
            dy[self.load_index + 1] = gravity - sample.tendon_force / mass;
        }
        dy[self.work_index] = sample.muscle_force * sample.muscle_velocity;
        dy[self.work_index + 1] = sample.active_force * sample.muscle_velocity;
    }
}

impl Ode for Simulation {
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
    fn rhs(&mut self, t: f64, y: &State, dy: &mut State) {
        let sample = self.sample(t, y);
        self.derivatives_from(t, y, &sample, dy);
    }
}

/// Build the simulation and its initial state for a scenario.
pub fn prepare(scenario: &Scenario) -> Result<(Simulation, State, Initialization)> {
    let muscle = match &scenario.model {
        Model::Course(p) => MuscleModel::Course(*p),
        Model::Millard(m) => MuscleModel::Millard { muscle: Box::new(Millard::new(m.params)), excitation: m.excitation.clone() },
    };
    let load_index = muscle.state_count();
    let lo = scenario.optimal_length();
    let slack = scenario.tendon_slack_length();
    let mut y: State = [0.0; MAX_DIM];

    // the musculotendon length at the start and the load
    let (load, l_mt0, init) = match scenario.system {
        System::Isometric { musculotendon_length } => {
            let length = musculotendon_length.unwrap_or(lo + slack);
            (Load::Fixed { length }, length, Initialization::Given)
        }
        System::Mass { mass, initial_musculotendon_length } => {
            let length = initial_musculotendon_length.unwrap_or(lo + slack);
            (Load::Mass { mass, gravity: 0.0 }, length, Initialization::Given)
        }
        System::Suspended { mass, gravity } => {
            let load = Load::Mass { mass, gravity };
            match &muscle {
                MuscleModel::Course(_) => (load, lo + slack, Initialization::ReleasedAtTendonSlack),
                // without weight nothing sets the hanging length: start as the horizontal mass does
                MuscleModel::Millard { .. } if mass * gravity == 0.0 => (load, lo + slack, Initialization::Given),
                MuscleModel::Millard { muscle, .. } => {
                    let a0 = initial_activation(scenario);
                    let eq = muscle.hanging_equilibrium(a0, mass * gravity);
                    if eq.status == EquilibriumStatus::Failed {
                        return Err(Error::Numerical {
                            message: format!(
                                "no static equilibrium for a {mass} kg mass under g = {gravity} m/s² at activation {a0}: residual {:.3e} N; the muscle cannot hold it, use a lighter mass",
                                eq.residual
                            ),
                        });
                    }
                    if let Some((true, message)) = holding_note(muscle, a0, mass, gravity, &eq) {
                        return Err(Error::Numerical { message });
                    }
                    (load, eq.musculotendon_length, Initialization::Equilibrium(eq))
                }
            }
        }
    };

    // muscle states
    let mut init = init;
    match &muscle {
        MuscleModel::Course(p) => {
            // muscle at Lo, tendon at slack, no force
            y[0] = if p.force_state { p.k_se * (l_mt0 - lo - slack).max(0.0) } else { lo };
        }
        MuscleModel::Millard { muscle, .. } => {
            let a0 = initial_activation(scenario);
            y[0] = a0;
            let eq = match init {
                Initialization::Equilibrium(eq) => eq,
                _ => muscle.static_equilibrium(a0, l_mt0),
            };
            if eq.status == EquilibriumStatus::Failed {
                return Err(Error::Numerical {
                    message: format!("no fiber equilibrium at musculotendon length {l_mt0} m: residual {:.3e} N", eq.residual),
                });
            }
            if !muscle.is_rigid() {
                y[1] = eq.fiber_length;
            }
            init = Initialization::Equilibrium(eq);
        }
    }
    if let Load::Mass { .. } = load {
        y[load_index] = l_mt0;
        y[load_index + 1] = 0.0;
    }
    let work_index = load_index + if matches!(load, Load::Mass { .. }) { 2 } else { 0 };
    let simulation = Simulation { muscle, load, load_index, work_index, velocity_warm_start: AffineWarmStart::default(), solver_iterations: 0, solver_max_iterations: 0, last_sample: None, cache_samples: true };
    Ok((simulation, y, init))
}

/// Whether a hanging equilibrium lies where the muscle model is meaningful. A weight that
/// stretches the fiber past the end of the active force-length curve hangs on the passive
/// element alone: the muscle cannot lift it (a warning, the run goes on, as in OpenSim). Past
/// twice that length the (linearly extrapolated) passive curve is all that holds it, far
/// outside any muscle's range: that is an error. Both name the largest weight the muscle holds
/// within its active range at this activation. Returns (is_error, message).
fn holding_note(muscle: &Millard, activation: f64, mass: f64, gravity: f64, eq: &crate::musculotendon::Equilibrium) -> Option<(bool, String)> {
    let p = &muscle.params;
    let end = muscle.curves.active_force_length.domain().1;
    let longest = end * p.optimal_fiber_length;
    if eq.fiber_length <= longest {
        return None;
    }
    let a = muscle.activation.clamp(activation);
    // the largest force held statically by fibers between the clamp and the longest length
    let samples = 400;
    let capacity = (0..=samples)
        .map(|i| {
            let lf = muscle.min_fiber_length + (longest - muscle.min_fiber_length) * i as f64 / samples as f64;
            let norm = lf / p.optimal_fiber_length;
            p.max_isometric_force * (a * muscle.curves.active_force_length.value(norm) + muscle.curves.fiber_force_length.value(norm)) * muscle.cos_pennation(lf)
        })
        .fold(0.0, f64::max);
    let weight = mass * gravity;
    let stretch = eq.fiber_length / p.optimal_fiber_length;
    let capacity_text = format!(
        "at the initial activation {} the muscle holds at most {} N within that range, a mass of {} kg",
        format_number(activation),
        format_number(round_to_digits(capacity, 4)),
        format_number(round_to_digits(if gravity > 0.0 { capacity / gravity } else { f64::INFINITY }, 4))
    );
    if eq.fiber_length > 2.0 * longest {
        Some((true, format!(
            "the muscle cannot hold the {} kg mass under g = {} m/s²: its weight {} N would stretch the fiber to {} optimal lengths, more than twice the end of the active force-length curve ({} optimal lengths); {capacity_text}. Use a lighter mass or a higher initial_activation",
            format_number(mass),
            format_number(gravity),
            format_number(round_to_digits(weight, 4)),
            format_number(round_to_digits(stretch, 4)),
            format_number(round_to_digits(end, 4)),
        )))
    } else {
        Some((false, format!(
            "the muscle cannot lift the {} kg mass: its weight {} N stretches the fiber to {} optimal lengths, past the end of the active force-length curve ({} optimal lengths), so only the passive fiber holds it; {capacity_text}",
            format_number(mass),
            format_number(round_to_digits(weight, 4)),
            format_number(round_to_digits(stretch, 4)),
            format_number(round_to_digits(end, 4)),
        )))
    }
}

fn initial_activation(scenario: &Scenario) -> f64 {
    match &scenario.model {
        Model::Millard(m) => m.initial_activation,
        Model::Course(_) => 0.0,
    }
}

/// Run a scenario to its stop condition.
pub fn simulate(scenario: &Scenario) -> Result<Run> {
    let (mut sim, y0, init) = prepare(scenario)?;
    let mut recorder = Recorder::new(&sim, scenario, &y0);
    if let (MuscleModel::Millard { muscle, .. }, System::Suspended { mass, gravity }, Initialization::Equilibrium(eq)) = (&sim.muscle, scenario.system, init) {
        if let Some((_, note)) = holding_note(muscle, initial_activation(scenario), mass, gravity, &eq) {
            recorder.warn(WarningCode::CannotLift, note);
        }
    }
    let first = sim.sample(0.0, &y0);
    if !recorder.push(&sim, 0.0, &y0, &first) {
        return Err(Error::Numerical { message: "the initial state gives non-finite outputs; check the lengths and masses".into() });
    }
    let (stop, name, stats) = if below_stop_length(scenario, &first) {
        (StopReason::MinMuscleLength, "none", StepStats::default())
    } else {
        match scenario.integrator {
            Integrator::Euler { dt } => {
                let (stop, stats) = run_fixed_step(&mut sim, &mut recorder, scenario, y0, &first, dt, true);
                (stop, "euler", stats)
            }
            Integrator::Rk4 { dt } => {
                let (stop, stats) = run_fixed_step(&mut sim, &mut recorder, scenario, y0, &first, dt, false);
                (stop, "rk4", stats)
            }
            Integrator::Dopri45 { tolerance, max_step } => {
                let max_step = max_step.unwrap_or(sim.muscle.default_max_step());
                let (stop, stats) = run_adaptive(&mut sim, &mut recorder, scenario, y0, tolerance, max_step);
                (stop, "dopri45", stats)
            }
        }
    };
    Ok(recorder.finish(&sim, scenario, stop, name, stats, init))
}

/// Whether the muscle has shortened to the scenario's stop length.
#[inline]
fn below_stop_length(scenario: &Scenario, sample: &MuscleSample) -> bool {
    scenario.stop_norm_muscle_length.is_some_and(|x| sample.muscle_length <= x * scenario.optimal_length())
}

/// Forward Euler (`euler`) or RK4 with step `dt` from `y0` to t_end, an output row every
/// `output_dt / dt` steps. Watches for the signatures of an unstable explicit step.
fn run_fixed_step(sim: &mut Simulation, recorder: &mut Recorder, scenario: &Scenario, y0: State, first: &MuscleSample, dt: f64, euler: bool) -> (StopReason, StepStats) {
    let t_end = scenario.t_end;
    let stride = scenario.output_dt.map_or(1, |o| ((o / dt).round() as u64).max(1));
    let total = (t_end / dt - 1e-9).ceil().max(1.0) as u64;
    let mut stats = StepStats::default();
    let mut watch = StabilityWatch::new(recorder.max_isometric_force, dt, euler, &y0, first.tendon_force);
    // RK4's stages must not straddle an excitation edge (its order would drop to one there):
    // a step across one is taken in two, onto the edge from the left and on from its right
    let breakpoints = match &sim.muscle {
        MuscleModel::Millard { excitation, .. } if !euler => excitation.breakpoints(t_end),
        _ => Vec::new(),
    };
    let mut next_break = 0;
    // steps to the next output row (a countdown: `n % stride` was a division every step)
    let mut until_row = stride;
    let (mut t, mut y, mut sample) = (0.0, y0, *first);
    for n in 1..=total {
        if n > scenario.max_steps {
            // the state reached is the run's last row, on the output grid or not
            if recorder.last_time() < t {
                recorder.push(sim, t, &y, &sample);
            }
            return (StopReason::StepCap, stats);
        }
        // the last step is shortened to land on t_end
        let h = if n == total { t_end - dt * (n - 1) as f64 } else { dt };
        let t_next = if n == total { t_end } else { dt * n as f64 };
        if euler {
            // f(t, y) from the sample already taken for the last row
            let mut slope = [0.0; MAX_DIM];
            sim.derivatives_from(t, &y, &sample, &mut slope);
            euler_advance(sim.dim(), &mut y, h, &slope, &mut stats);
        } else {
            while next_break < breakpoints.len() && breakpoints[next_break] <= t {
                next_break += 1;
            }
            y = if next_break < breakpoints.len() && breakpoints[next_break] < t_next {
                let (mut t_part, mut y_part) = (t, y);
                while next_break < breakpoints.len() && breakpoints[next_break] < t_next {
                    let edge = breakpoints[next_break];
                    y_part = rk4_step_onto_jump(sim, t_part, &y_part, edge - t_part, &mut stats);
                    (t_part, next_break) = (edge, next_break + 1);
                }
                rk4_step(sim, t_part, &y_part, t_next - t_part, &mut stats)
            } else {
                rk4_step(sim, t, &y, h, &mut stats)
            };
        }
        t = t_next;
        if !y[..sim.dim()].iter().all(|v| v.is_finite()) {
            recorder.warn(WarningCode::Unstable, watch.non_finite_note(sim, t));
            return (StopReason::Unstable, stats);
        }
        if sim.rigid_path_overrun(&y) {
            recorder.warn(WarningCode::RigidPathOverrun, sim.rigid_overrun_note(t));
            return (StopReason::MinMuscleLength, stats);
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
        let below = below_stop_length(scenario, &sample);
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
    }
    (StopReason::TimeLimit, stats)
}

/// Adaptive Dormand–Prince 5(4) from `y0` to t_end, never stepping over an excitation
/// breakpoint, with rows on the uniform `output_dt` grid from the dense output.
fn run_adaptive(sim: &mut Simulation, recorder: &mut Recorder, scenario: &Scenario, y0: State, tolerance: f64, max_step: f64) -> (StopReason, StepStats) {
    let t_end = scenario.t_end;
    let non_finite = |t: f64| format!("the solution became non-finite at t = {} s; use a smaller tolerance", format_number(round_to_digits(t, 6)));
    let mut integrator = Dopri45::new(tolerance, max_step);
    // only the stop-length check below asks for a point twice
    sim.cache_samples = scenario.stop_norm_muscle_length.is_some();
    let output_dt = scenario.output_dt.unwrap_or(crate::scenario::DEFAULT_ADAPTIVE_OUTPUT_DT);
    let mut breakpoints = match &sim.muscle {
        MuscleModel::Millard { excitation, .. } => excitation.breakpoints(t_end),
        MuscleModel::Course(_) => Vec::new(),
    };
    breakpoints.push(t_end);
    let (mut next_break, mut next_output) = (0, 1u64);
    let (mut t, mut y) = (0.0, y0);
    while t < t_end {
        if stats_steps(&integrator.stats) >= scenario.max_steps {
            return (StopReason::StepCap, integrator.stats);
        }
        while breakpoints[next_break] <= t {
            next_break += 1;
        }
        let limit = breakpoints[next_break];
        let Some(mut step) = integrator.step(sim, t, &y, limit) else {
            recorder.warn(WarningCode::StepTooSmall, format!("the adaptive step fell below its minimum at t = {t} s"));
            return (StopReason::StepTooSmall, integrator.stats);
        };
        let t_new = if step.t0 + step.h >= limit {
            // the right-hand side may jump here: do not reuse the stored derivative
            integrator.reset();
            limit
        } else {
            step.t0 + step.h
        };
        if t_new <= t {
            // a step below the spacing of floating-point times makes no progress
            recorder.warn(WarningCode::StepTooSmall, format!("the adaptive step fell below the resolution of the time at t = {t} s"));
            return (StopReason::StepTooSmall, integrator.stats);
        }
        // dense output on the uniform grid inside this step
        loop {
            let t_out = next_output as f64 * output_dt;
            if t_out > t_new * (1.0 + 1e-14) || t_out > t_end * (1.0 + 1e-12) {
                break;
            }
            let t_out = t_out.min(t_end);
            let y_out = step.interpolate(sim, t_out, &mut integrator.stats);
            if sim.rigid_path_overrun(&y_out) {
                recorder.warn(WarningCode::RigidPathOverrun, sim.rigid_overrun_note(t_out));
                return (StopReason::MinMuscleLength, integrator.stats);
            }
            let sample = sim.sample(t_out, &y_out);
            if !recorder.push(sim, t_out, &y_out, &sample) {
                recorder.warn(WarningCode::Unstable, non_finite(t_out));
                return (StopReason::Unstable, integrator.stats);
            }
            next_output += 1;
            if below_stop_length(scenario, &sample) {
                return (StopReason::MinMuscleLength, integrator.stats);
            }
        }
        t = t_new;
        y = step.y1;
        if sim.rigid_path_overrun(&y) {
            recorder.warn(WarningCode::RigidPathOverrun, sim.rigid_overrun_note(t));
            return (StopReason::MinMuscleLength, integrator.stats);
        }
        if scenario.stop_norm_muscle_length.is_some() {
            // (the last stage was evaluated at this point: the cache answers)
            let sample = sim.sample(t, &y);
            if below_stop_length(scenario, &sample) {
                if !recorder.push(sim, t, &y, &sample) {
                    recorder.warn(WarningCode::Unstable, non_finite(t));
                    return (StopReason::Unstable, integrator.stats);
                }
                return (StopReason::MinMuscleLength, integrator.stats);
            }
        }
    }
    // close on t_end if the grid did not land there
    if recorder.last_time() < t_end * (1.0 - 1e-12) {
        let sample = sim.sample(t, &y);
        if !recorder.push(sim, t, &y, &sample) {
            recorder.warn(WarningCode::Unstable, non_finite(t));
            return (StopReason::Unstable, integrator.stats);
        }
    }
    (StopReason::TimeLimit, integrator.stats)
}

fn stats_steps(stats: &StepStats) -> u64 {
    stats.accepted_steps + stats.rejected_steps
}

/// The columns a run records, in output order, and how many: Millard adds excitation,
/// passive force and pennation; a mass adds its motion and energies.
const fn layout(millard: bool, mass: bool) -> ([Column; Column::COUNT], usize) {
    let (mut columns, mut count, mut i) = ([Column::Time; Column::COUNT], 0, 0);
    while i < Column::COUNT {
        let column = Column::ALL[i];
        let millard_only = matches!(column, Column::Excitation | Column::PassiveForce | Column::PennationAngle);
        let mass_only = matches!(
            column,
            Column::MassPosition | Column::MassVelocity | Column::MassAcceleration | Column::MassPower | Column::KineticEnergy | Column::PotentialEnergy
        );
        if (millard || !millard_only) && (mass || !mass_only) {
            columns[count] = column;
            count += 1;
        }
        i += 1;
    }
    (columns, count)
}

/// Collects output rows and builds the summary.
struct Recorder {
    /// The columns recorded: `layout(millard, has_mass)`.
    columns: Vec<Column>,
    millard: bool,
    has_mass: bool,
    /// Column-major rows: column k is `data[k * capacity..][..rows]`. One buffer, written in
    /// place, becomes the run's data (and the one copy handed to JS).
    data: Vec<f64>,
    capacity: usize,
    rows: usize,
    optimal_length: f64,
    max_isometric_force: f64,
    initial_tendon_energy: f64,
    initial_length: f64,
    /// |force-balance residual| and clamp flag of each recorded row (for truncation).
    residuals: Vec<f64>,
    clamps: Vec<bool>,
    /// Peaks of the steps between output rows (fixed steps with output_dt > dt).
    between_rows: BetweenRows,
    /// `between_rows` after each of the last between-row steps, with the step's time: an
    /// unstable stretch the stability watch discards (a dozen steps at most) is undone from it.
    between_history: [(f64, BetweenRows); BETWEEN_HISTORY],
    between_steps: usize,
    /// The largest tendon force (time, value) between each pair of rows that has steps between
    /// them, in time order; the last entry is the interval still open (its row count when opened
    /// in `interval_rows`). t90 interpolates through these as well as the rows.
    interval_peaks: Vec<(f64, f64)>,
    interval_rows: usize,
    warnings: Vec<Warning>,
}

/// Between-row steps whose peaks can be undone (more than the stability watch's window).
const BETWEEN_HISTORY: usize = 16;

/// The summary's peaks over the steps that write no row (a fixed-step run writing every k-th
/// step), so that the summary does not depend on output_dt. (time, value) pairs where the
/// summary reports when.
#[derive(Clone, Copy, Debug)]
struct BetweenRows {
    tendon_force: (f64, f64),
    muscle_force: f64,
    muscle_power: (f64, f64),
    muscle_velocity: f64,
    min_muscle_length: f64,
    mass_power: f64,
    mass_velocity: f64,
    residual: f64,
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
            mass_power: low,
            mass_velocity: low,
            residual: 0.0,
        }
    }
}

impl BetweenRows {
    fn observe(&mut self, t: f64, s: &MuscleSample, mass_velocity: Option<f64>) {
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
        if let Some(v) = mass_velocity {
            self.mass_power = larger(self.mass_power, s.tendon_force * v);
            self.mass_velocity = larger(self.mass_velocity, v);
        }
        self.residual = larger(self.residual, s.residual.abs());
    }
}

impl Recorder {
    /// The rows first allotted to a moving load's run with a stop length. (Not a multiple of
    /// 512: columns 4 KiB apart share cache sets, and 512 made part 2 slower than no cap.)
    const ROWS_BEFORE_A_STOP: f64 = 600.0;

    fn new(sim: &Simulation, scenario: &Scenario, y0: &State) -> Recorder {
        let millard = matches!(sim.muscle, MuscleModel::Millard { .. });
        let has_mass = matches!(sim.load, Load::Mass { .. });
        let (all, count) = layout(millard, has_mass);
        let columns = all[..count].to_vec();
        // the expected row count (+ the first row and a stop between grid points), capped: the
        // buffer grows if a run needs more
        let rows = match scenario.integrator {
            // the first row, one every `stride` steps and the last: exact for a full run, so
            // the buffer needs no compaction
            Integrator::Euler { dt } | Integrator::Rk4 { dt } => {
                let total = (scenario.t_end / dt - 1e-9).ceil().max(1.0);
                1.0 + (total / scenario.output_dt.map_or(1.0, |o| (o / dt).round().max(1.0))).ceil()
            }
            Integrator::Dopri45 { .. } => scenario.t_end / scenario.output_dt.unwrap_or(crate::scenario::DEFAULT_ADAPTIVE_OUTPUT_DT) + 2.0,
        };
        // a moving load with a stop length usually stops well before t_end (the course's part 2
        // after 301 of 2001 rows): start smaller there and grow, rather than zero a buffer
        // mostly left unused (it was 15 % of that run)
        let rows = if has_mass && scenario.stop_norm_muscle_length.is_some() { rows.min(Self::ROWS_BEFORE_A_STOP) } else { rows };
        let capacity = rows.min(1e5) as usize;
        let l_mt0 = match sim.load {
            Load::Fixed { length } => length,
            Load::Mass { .. } => y0[sim.load_index],
        };
        Recorder {
            data: vec![0.0; columns.len() * capacity],
            millard,
            has_mass,
            columns,
            capacity,
            rows: 0,
            optimal_length: sim.muscle.optimal_length(),
            max_isometric_force: sim.muscle.max_isometric_force(),
            initial_tendon_energy: f64::NAN,
            initial_length: l_mt0,
            residuals: Vec::with_capacity(capacity),
            clamps: Vec::with_capacity(capacity),
            between_rows: BetweenRows::default(),
            between_history: [(f64::NEG_INFINITY, BetweenRows::default()); BETWEEN_HISTORY],
            between_steps: 0,
            interval_peaks: Vec::new(),
            interval_rows: usize::MAX,
            warnings: Vec::new(),
        }
    }

    fn warn(&mut self, code: WarningCode, message: String) {
        if !self.warnings.iter().any(|w| w.message == message) {
            self.warnings.push(Warning { code, message });
        }
    }

    /// Drop the rows after time `t` (an unstable stretch of a fixed-step run); keeps row 0.
    fn truncate_after(&mut self, t: f64) {
        let time = &self.data[..self.rows];
        self.rows = time.iter().position(|&time| time > t).unwrap_or(self.rows).max(1);
        self.residuals.truncate(self.rows);
        self.clamps.truncate(self.rows);
        if self.between_steps > 0 {
            self.forget_between_rows_after(t);
        }
    }

    /// A step that writes no row: only its peaks are kept (non-finite values are the stability
    /// watch's and the next row's business).
    fn observe_between_rows(&mut self, sim: &Simulation, t: f64, y: &State, s: &MuscleSample) {
        let mass_velocity = self.has_mass.then(|| -sim.path(y).1);
        self.between_rows.observe(t, s, mass_velocity);
        self.between_history[self.between_steps % BETWEEN_HISTORY] = (t, self.between_rows);
        self.between_steps += 1;
        // a row was written since the open interval began: this step opens the next one
        if self.interval_rows != self.rows {
            self.interval_rows = self.rows;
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

    fn last_time(&self) -> f64 {
        if self.rows > 0 { self.data[self.rows - 1] } else { 0.0 }
    }

    fn tendon_energy(sim: &Simulation, s: &MuscleSample) -> f64 {
        match &sim.muscle {
            // F = K·ΔL, so the stored energy is F²/(2K), exactly 0 when slack
            MuscleModel::Course(p) => s.tendon_force * s.tendon_force / (2.0 * p.k_se),
            MuscleModel::Millard { muscle, .. } => if muscle.is_rigid() { 0.0 } else { muscle.tendon_energy(s.tendon_length) },
        }
    }

    /// Append one output row. A row with any non-finite value is not recorded: returns false.
    #[inline]
    fn push(&mut self, sim: &Simulation, t: f64, y: &State, s: &MuscleSample) -> bool {
        // one row writer per layout: its columns are known at compile time, so each value is
        // computed only if recorded and stored straight to its column
        match (self.millard, self.has_mass) {
            (false, false) => self.push_in::<false, false>(sim, t, y, s),
            (false, true) => self.push_in::<false, true>(sim, t, y, s),
            (true, false) => self.push_in::<true, false>(sim, t, y, s),
            (true, true) => self.push_in::<true, true>(sim, t, y, s),
        }
    }

    #[inline(always)]
    fn push_in<const MILLARD: bool, const MASS: bool>(&mut self, sim: &Simulation, t: f64, y: &State, s: &MuscleSample) -> bool {
        let (layout, count) = const { layout(MILLARD, MASS) };
        let tendon_energy = Self::tendon_energy(sim, s);
        let (l_mt, v_mt) = sim.path(y);
        let (mass, gravity) = match sim.load {
            Load::Mass { mass, gravity } => (mass, gravity),
            Load::Fixed { .. } => (0.0, 0.0),
        };
        let mass_velocity = -v_mt;
        // tendon lengthening rate = path lengthening + fiber shortening along the tendon
        let tendon_lengthening = v_mt + s.muscle_velocity_along_tendon;
        let (lo, f0, initial_length) = (self.optimal_length, self.max_isometric_force, self.initial_length);
        if self.rows == self.capacity {
            self.grow();
        }
        // the row, in layout order: `put!` checks each column against the layout (constants
        // once unrolled, so the check costs nothing; a closure here was not inlined). Collected
        // first and stored in one loop below: storing each value as it is computed cost ~190
        // more instructions a row (callgrind, part 1).
        let mut row = [0.0; Column::COUNT];
        let (mut k, mut finite) = (0, s.residual.is_finite());
        macro_rules! put {
            ($column:expr, $value:expr) => {{
                assert!(layout[k] as u8 == $column as u8, "recorder: {:?} is not column {k} of the layout", $column);
                let value: f64 = $value;
                // (checked here, in registers: a pass over the stored row reloaded it in 16-byte
                // pieces that missed store forwarding)
                finite &= value.is_finite();
                row[k] = value;
                k += 1;
            }};
        }
        put!(Column::Time, t);
        if MILLARD {
            put!(Column::Excitation, s.excitation);
        }
        put!(Column::Activation, s.activation);
        put!(Column::MuscleForce, s.muscle_force);
        put!(Column::TendonForce, s.tendon_force);
        put!(Column::MuscleLength, s.muscle_length);
        put!(Column::TendonLength, s.tendon_length);
        put!(Column::MusculotendonLength, l_mt);
        put!(Column::MuscleVelocity, s.muscle_velocity);
        put!(Column::MusclePower, s.muscle_force * s.muscle_velocity);
        put!(Column::TendonPower, -s.tendon_force * tendon_lengthening);
        put!(Column::MuscleWork, y[sim.work_index]);
        put!(Column::ContractileWork, y[sim.work_index + 1]);
        put!(Column::TendonEnergy, tendon_energy);
        put!(Column::NormMuscleLength, s.muscle_length / lo);
        put!(Column::NormMuscleForce, s.muscle_force / f0);
        put!(Column::NormMuscleVelocity, s.muscle_velocity / lo);
        put!(Column::NormMusclePower, s.muscle_force * s.muscle_velocity / (f0 * lo));
        put!(Column::ActiveForceLength, s.active_force_length_multiplier);
        put!(Column::ForceVelocity, s.force_velocity_multiplier);
        if MILLARD {
            put!(Column::PassiveForce, s.passive_force_multiplier);
            put!(Column::PennationAngle, s.pennation_angle);
        }
        if MASS {
            put!(Column::MassPosition, initial_length - l_mt);
            put!(Column::MassVelocity, mass_velocity);
            put!(Column::MassAcceleration, s.tendon_force / larger(f64::MIN_POSITIVE, mass) - gravity);
            put!(Column::MassPower, s.tendon_force * mass_velocity);
            put!(Column::KineticEnergy, 0.5 * mass * mass_velocity * mass_velocity);
            put!(Column::PotentialEnergy, mass * gravity * (initial_length - l_mt));
        }
        assert_eq!(k, count, "recorder: the row writer misses columns of the layout");
        if !finite {
            return false;
        }
        let row = &row[..count];
        // stored straight to the columns (one bounds check for all: `at` is below the
        // capacity, so every index is inside the buffer)
        let (at, capacity) = (self.rows, self.capacity);
        let data = &mut self.data[..count * capacity];
        for (k, &value) in row.iter().enumerate() {
            data[k * capacity + at] = value;
        }
        self.rows += 1;
        if self.initial_tendon_energy.is_nan() {
            self.initial_tendon_energy = tendon_energy;
        }
        self.residuals.push(s.residual.abs());
        self.clamps.push(s.clamped);
        true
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
    fn compact(&mut self) {
        if self.capacity != self.rows {
            for k in 1..self.columns.len() {
                self.data.copy_within(k * self.capacity..k * self.capacity + self.rows, k * self.rows);
            }
            self.data.truncate(self.columns.len() * self.rows);
            self.capacity = self.rows;
        }
    }

    fn finish(mut self, sim: &Simulation, scenario: &Scenario, stop: StopReason, integrator: &'static str, stats: StepStats, init: Initialization) -> Run {
        self.compact();
        let (data, rows) = (std::mem::take(&mut self.data), self.rows);
        let columns = std::mem::take(&mut self.columns);
        let get = |c: Column| columns.iter().position(|&x| x == c).map(|i| &data[i * rows..(i + 1) * rows]);
        // the energy balance tells an inaccurate (too coarse) solution from a good one
        if stop != StopReason::Unstable {
            if let Some(note) = self.energy_balance_note(scenario, get) {
                self.warn(WarningCode::EnergyBalance, note);
            }
        }
        let time = get(Column::Time).unwrap_or_default();
        let tendon_force = get(Column::TendonForce).unwrap_or_default();
        let muscle_force = get(Column::MuscleForce).unwrap_or_default();
        let power = get(Column::MusclePower).unwrap_or_default();
        let velocity = get(Column::MuscleVelocity).unwrap_or_default();
        let length = get(Column::MuscleLength).unwrap_or_default();
        let work = get(Column::MuscleWork).unwrap_or_default();
        let mass_power = get(Column::MassPower);
        let mass_velocity = get(Column::MassVelocity);
        let mass_position = get(Column::MassPosition);

        // the rows' peaks, and those of the steps between rows where they are larger
        let between = self.between_rows;
        let at_peak = |(index, value): (usize, f64), (t, between): (f64, f64)| {
            if between > value { (t, between) } else { (time.get(index).copied().unwrap_or(0.0), value) }
        };
        let (time_of_peak_force, peak_tendon_force) = at_peak(argmax(tendon_force), between.tendon_force);
        let (time_of_peak_muscle_power, peak_muscle_power) = at_peak(argmax(power), between.muscle_power);
        let peak_mass_power = mass_power.as_ref().map(|p| larger(argmax(p).1, between.mass_power));
        let lo = self.optimal_length;
        let f0 = self.max_isometric_force;

        let clamped = self.clamps.iter().filter(|&&c| c).count();
        if clamped > 0 {
            self.warn(WarningCode::FiberClamped, format!("the fiber reached its minimum length in {clamped} samples and was held there"));
        }
        // dense output between the adaptive steps is not watched: say when the rows are sparse
        if let (Integrator::Dopri45 { .. }, Some(interval)) = (scenario.integrator, scenario.output_dt) {
            if interval > COARSE_ADAPTIVE_OUTPUT_DT && time.len() > 1 {
                self.warn(WarningCode::SparseOutput, format!(
                    "the summary's peaks and t90 are taken over the output rows, every {} s here; a smaller output_dt (e.g. 0.0005 s) resolves them better",
                    format_number(interval)
                ));
            }
        }
        if let MuscleModel::Course(p) = &sim.muscle {
            if let Some(t) = p.force_state.then(|| time_it_went_slack(time, tendon_force)).flatten() {
                self.warn(WarningCode::SlackTendon, format!(
                    "the tendon went slack at t = {} s: the force-state formulation cannot represent a slack tendon (its muscle length then follows the path); use the length state (model.force_state = false)",
                    format_number(round_to_digits(t, 6))
                ));
            }
        }
        if let Initialization::Equilibrium(eq) = init {
            if eq.status == EquilibriumStatus::AtFiberLengthBound {
                self.warn(WarningCode::EquilibriumAtBound, "the static equilibrium lies below the minimum fiber length; the fiber starts at its clamp".into());
            }
        }
        if let (Load::Mass { gravity, mass }, Some(position)) = (sim.load, &mass_position) {
            let weight = mass * gravity;
            let falls = position.last().copied().unwrap_or(0.0) < -1e-3 * lo;
            if gravity > 0.0 && matches!(sim.muscle, MuscleModel::Course(_)) && weight > f0 {
                // the course muscle's largest steady force is F0max (α = 1, fL = 1)
                self.warn(WarningCode::CannotLift, format!(
                    "the muscle cannot lift the {} kg mass: its weight {} N exceeds the maximum isometric force {} N, so the mass falls{}",
                    format_number(mass),
                    format_number(round_to_digits(weight, 4)),
                    format_number(f0),
                    if falls { format!(" ({} m by the end)", format_number(round_to_digits(-position.last().copied().unwrap_or(0.0), 3))) } else { String::new() }
                ));
            } else if gravity > 0.0 && falls && peak_tendon_force < weight {
                self.warn(WarningCode::CannotLift, format!("the muscle cannot lift the {mass} kg mass: peak tendon force {peak_tendon_force:.3} N is below its weight {weight:.3} N"));
            }
        }

        let peak_muscle_velocity = larger(velocity.iter().copied().fold(f64::NEG_INFINITY, larger), between.muscle_velocity);
        let summary = Summary {
            stop_reason: stop,
            stop_reason_text: stop.describe(),
            stop_time: time.last().copied().unwrap_or(0.0),
            rows: time.len(),
            peak_muscle_force: larger(muscle_force.iter().copied().fold(0.0, larger), between.muscle_force),
            peak_tendon_force,
            time_of_peak_force,
            time_to_90_percent_force: self.time_to_90_percent_of_the_rise(time, tendon_force, peak_tendon_force),
            peak_muscle_power,
            time_of_peak_muscle_power,
            norm_peak_muscle_power: peak_muscle_power / (f0 * lo),
            muscle_work: work.last().copied().unwrap_or(0.0),
            peak_muscle_velocity,
            norm_peak_muscle_velocity: peak_muscle_velocity / lo,
            min_muscle_length: smaller(length.iter().copied().fold(f64::INFINITY, smaller), between.min_muscle_length),
            final_muscle_length: length.last().copied().unwrap_or(0.0),
            final_tendon_force: tendon_force.last().copied().unwrap_or(0.0),
            peak_mass_power,
            power_amplification: peak_mass_power.map(|p| if peak_muscle_power > 0.0 { p / peak_muscle_power } else { 0.0 }),
            peak_mass_velocity: mass_velocity.map(|v| larger(argmax(v).1, between.mass_velocity)),
            final_mass_position: mass_position.and_then(|p| p.last().copied()),
            max_force_residual: larger(self.residuals.iter().copied().fold(0.0, larger), between.residual),
            velocity_solver_iterations: sim.solver_iterations,
            velocity_solver_max_iterations: sim.solver_max_iterations,
            clamped_samples: clamped,
            integrator,
            integrator_stats: stats,
            initialization: init,
            warnings: self.warnings,
        };
        Run { columns, data, rows, summary }
    }
}

/// An adaptive run's output interval above which its summary warns that its peaks are taken
/// over sparse rows [s].
const COARSE_ADAPTIVE_OUTPUT_DT: f64 = 0.005;

/// The first time the tendon force returns to zero after it was positive.
fn time_it_went_slack(time: &[f64], tendon_force: &[f64]) -> Option<f64> {
    let loaded = tendon_force.iter().position(|&f| f > 0.0)?;
    let slack = tendon_force[loaded..].iter().position(|&f| f <= 0.0)?;
    time.get(loaded + slack).copied()
}

/// (index, value) of the largest finite entry.
fn argmax(values: &[f64]) -> (usize, f64) {
    let best = values.iter().copied().enumerate().fold((0, f64::NEG_INFINITY), |best, (i, v)| if v > best.1 { (i, v) } else { best });
    if best.1.is_finite() { best } else { (0, 0.0) }
}

impl Recorder {
    /// First time the tendon force covers 90 % of its rise from the starting force to its peak
    /// (a suspended mass starts loaded with its weight: 90 % of the peak itself would be met at
    /// t = 0), through the rows and the largest force between each pair of them. None when the
    /// force never rises above its start.
    fn time_to_90_percent_of_the_rise(&self, time: &[f64], tendon_force: &[f64], peak: f64) -> Option<f64> {
        let start = *tendon_force.first()?;
        if !(peak > start) {
            return None;
        }
        let level = start + 0.9 * (peak - start);
        if self.interval_peaks.is_empty() {
            return first_crossing(time, tendon_force, level);
        }
        // both in time order: merged, not sorted (a sort costs the wasm ~10 KB)
        let samples = time.len() + self.interval_peaks.len();
        let (mut times, mut forces) = (Vec::with_capacity(samples), Vec::with_capacity(samples));
        let mut peaks = self.interval_peaks.iter().peekable();
        for (&t, &f) in time.iter().zip(tendon_force) {
            while let Some(&&(tp, fp)) = peaks.peek().filter(|&&&(tp, _)| tp < t) {
                times.push(tp);
                forces.push(fp);
                peaks.next();
            }
            times.push(t);
            forces.push(f);
        }
        first_crossing(&times, &forces, level)
    }
}

/// First time `values` reaches `level`, linearly interpolated between samples.
fn first_crossing(time: &[f64], values: &[f64], level: f64) -> Option<f64> {
    if level <= 0.0 {
        return None;
    }
    for i in 0..values.len() {
        if values[i] >= level {
            if i == 0 {
                return Some(time[0]);
            }
            let (v0, v1) = (values[i - 1], values[i]);
            let fraction = if v1 > v0 { (level - v0) / (v1 - v0) } else { 1.0 };
            return Some(time[i - 1] + fraction * (time[i] - time[i - 1]));
        }
    }
    None
}

/// Watches a fixed-step solution, step by step, for the signatures of an explicit integrator
/// past its stability limit, which are never physics (a resolved solution changes smoothly over
/// many steps):
/// - the tendon force is *rough*: its step-to-step changes flip sign or spike, so that the
///   second differences outweigh the first (Σ|Δ²F| ≥ 1.2·Σ|ΔF| over the last 12 steps, with
///   changes above 5 % of F0max on average). Forward Euler on a stiff tendon zig-zags
///   (1 + λ·dt < −1) and gives 1.8; a tendon snapping slack and taut every few steps gives ~2;
///   a resolved oscillation of period P steps gives 2·sin(π/P), below 1.2 for P > 4.5 steps;
/// - the tendon force grows geometrically, each change ≥ 1.5 × the previous for 6 steps
///   (RK4 past its real-axis limit λ·dt < −2.785 grows without changing sign).
struct StabilityWatch {
    /// Mean change below which nothing is flagged (5 % of F0max) [N].
    threshold: f64,
    dt: f64,
    euler: bool,
    previous: Option<f64>,
    /// The last step-to-step changes of the tendon force, each stored twice (at i and
    /// i + WINDOW) so that the window, oldest first, is always one contiguous slice.
    changes: [f64; 2 * Self::WINDOW],
    /// How many changes have been seen, and where the next one goes.
    seen: usize,
    /// The index (in `seen`'s count) of the last change larger than `threshold`: both
    /// signatures need one in the window, so most steps end at that check.
    last_large: Option<usize>,
    /// The last states, for the stiffness estimate in the note: a ring, the i-th state stored
    /// in slot i % (WINDOW + 1) (a fixed array: a deque's bookkeeping cost more than the
    /// copy, every step).
    states: [(f64, State); Self::WINDOW + 1],
    /// How many states have been stored.
    stored: usize,
    /// The state at t = 0 (the slack start of the course model is its stiffest point).
    initial: State,
}

impl StabilityWatch {
    /// Steps looked back over.
    const WINDOW: usize = 12;
    /// Σ|Δ²F| / Σ|ΔF| at or above which the force is too rough to be resolved.
    const ROUGHNESS: f64 = 1.2;
    /// Consecutive growing changes (each ≥ 1.5 × the previous) that mark a blow-up.
    const GROWTH: usize = 6;

    /// Start from the initial state `y0` and its tendon force.
    fn new(max_isometric_force: f64, dt: f64, euler: bool, y0: &State, force0: f64) -> Self {
        StabilityWatch {
            threshold: 0.05 * max_isometric_force,
            dt,
            euler,
            previous: Some(force0),
            changes: [0.0; 2 * Self::WINDOW],
            seen: 0,
            last_large: None,
            states: [(0.0, *y0); Self::WINDOW + 1],
            stored: 1,
            initial: *y0,
        }
    }

    /// The time of the last state before the watched changes: what came after is suspect.
    fn trusted_time(&self) -> f64 {
        // the oldest state kept; changes[k] is the change from the k-th oldest state to the next
        let oldest = if self.stored <= Self::WINDOW + 1 { 0 } else { self.stored % (Self::WINDOW + 1) };
        self.states[oldest].0
    }

    /// Record the tendon force after a step to (t, y). When the solution is unstable: the note
    /// and the time after which the recorded rows are not to be trusted.
    fn observe(&mut self, sim: &Simulation, t: f64, y: &State, force: f64) -> Option<(String, f64)> {
        // the states around the window's changes: one more than there are changes
        self.states[self.stored % (Self::WINDOW + 1)] = (t, *y);
        self.stored += 1;
        let previous = self.previous.replace(force)?;
        let (slot, change) = (self.seen % Self::WINDOW, force - previous);
        self.changes[slot] = change;
        self.changes[slot + Self::WINDOW] = change;
        if change.abs() > self.threshold {
            self.last_large = Some(self.seen);
        }
        self.seen += 1;
        let n = self.seen.min(Self::WINDOW);
        // a mean change above the threshold, or a growing run ending above it, needs one
        // change above it among the last n
        if self.last_large.is_none_or(|i| i < self.seen - n) {
            return None;
        }
        let changes = &self.changes[(self.seen - n) % Self::WINDOW..][..n];
        let first: f64 = changes.iter().map(|d| d.abs()).sum();
        let second = || changes.windows(2).map(|w| (w[1] - w[0]).abs()).sum::<f64>();
        // (from 6 changes on: a zig-zag scores 2·(n − 1)/n ≥ 1.67 already)
        if n >= 6 && first > self.threshold * n as f64 && second() >= Self::ROUGHNESS * first {
            let second = second();
            let what = format!("the tendon force jumps back and forth from step to step (second differences {:.1} × the first over {n} steps)", second / first);
            return Some((self.note(sim, t, &what), self.trusted_time()));
        }
        let growing = changes
            .windows(2)
            .rev()
            .take_while(|w| w[0] * w[1] > 0.0 && w[1].abs() > self.threshold && w[1].abs() >= 1.5 * w[0].abs())
            .count();
        if growing >= Self::GROWTH {
            let ratio = (changes[n - 1] / changes[n - 1 - growing]).abs().powf(1.0 / growing as f64);
            let what = format!("the tendon force grows geometrically (×{ratio:.2} per step for {growing} steps)");
            return Some((self.note(sim, t, &what), self.trusted_time()));
        }
        None
    }

    fn method(&self) -> &'static str {
        if self.euler { "forward Euler" } else { "RK4" }
    }

    /// The note, with a step suggested from the stiffness: the largest |λ| of the Jacobian over
    /// the recent states; forward Euler is stable for |λ|·dt < 2, RK4 for < 2.785 (real λ).
    fn note(&self, sim: &Simulation, t: f64, what: &str) -> String {
        let rho = self.states[..self.stored.min(Self::WINDOW + 1)].iter().map(|(t, y)| stiffness(sim, *t, y)).fold(stiffness(sim, 0.0, &self.initial), f64::max);
        let rho = if rho.is_finite() { rho } else { 0.0 };
        // the course model is stiffest when the tendon is just taut at full activation:
        // |∂v/∂L|·K = K·Lo·b·(1 + a)/(F0max·a²), whether or not the run has got there yet
        let rho = match &sim.muscle {
            MuscleModel::Course(p) => rho.max(p.k_se * p.optimal_length * p.hill_b * (1.0 + p.hill_a) / (p.max_isometric_force * p.hill_a * p.hill_a)),
            MuscleModel::Millard { .. } => rho,
        };
        let limit = if self.euler { 2.0 } else { 2.785 };
        let (scale, suggested) = if rho.is_finite() && rho * self.dt > 0.5 * limit {
            (format!(" (its fastest time scale is about {} s)", format_number(round_to_digits(1.0 / rho, 2))), round_down(0.5 * limit / rho))
        } else {
            (String::new(), round_down(0.1 * self.dt))
        };
        format!(
            "{what} at t = {} s: {} is unstable with dt = {} s for this system{scale}; use dt ≤ {} s or the dopri45 integrator",
            format_number(round_to_digits(t, 6)),
            self.method(),
            format_number(self.dt),
            format_number(suggested.min(round_down(0.5 * self.dt)))
        )
    }

    fn non_finite_note(&self, sim: &Simulation, t: f64) -> String {
        self.note(sim, t, "the solution became non-finite")
    }
}

/// Spectral radius of the Jacobian of the dynamic states (not the work quadratures) at (t, y)
/// [1/s]: central differences, then power iteration ‖Jᵏv‖^(1/k).
fn stiffness(sim: &Simulation, t: f64, y: &State) -> f64 {
    let mut sim = sim.clone();
    let n = sim.work_index;
    let mut jacobian = [[0.0; MAX_DIM]; MAX_DIM];
    for j in 0..n {
        let h = 1e-6 * y[j].abs() + 1e-9;
        let (mut up, mut down) = (*y, *y);
        up[j] += h;
        down[j] -= h;
        let (mut f_up, mut f_down) = ([0.0; MAX_DIM], [0.0; MAX_DIM]);
        sim.rhs(t, &up, &mut f_up);
        sim.rhs(t, &down, &mut f_down);
        for i in 0..n {
            jacobian[i][j] = (f_up[i] - f_down[i]) / (2.0 * h);
        }
    }
    let mut v = [0.0; MAX_DIM];
    for (i, x) in v.iter_mut().enumerate().take(n) {
        *x = 1.0 + 0.1 * i as f64;
    }
    let (mut log_growth, mut iterations) = (0.0, 0);
    for _ in 0..60 {
        let mut w = [0.0; MAX_DIM];
        for i in 0..n {
            w[i] = (0..n).map(|j| jacobian[i][j] * v[j]).sum();
        }
        let (norm_v, norm_w) = ((0..n).map(|i| v[i] * v[i]).sum::<f64>().sqrt(), (0..n).map(|i| w[i] * w[i]).sum::<f64>().sqrt());
        if !(norm_w > 0.0 && norm_w.is_finite() && norm_v > 0.0) {
            break;
        }
        log_growth += (norm_w / norm_v).ln();
        iterations += 1;
        for i in 0..n {
            v[i] = w[i] / norm_w;
        }
    }
    if iterations == 0 { 0.0 } else { (log_growth / iterations as f64).exp() }
}

/// `x` rounded down to one significant digit (0.00037 → 0.0003).
fn round_down(x: f64) -> f64 {
    if x <= 0.0 || !x.is_finite() {
        return x;
    }
    let k = x.log10().floor();
    if k.abs() > 22.0 {
        let scale = 10f64.powf(k);
        return (x / scale * (1.0 + 1e-12)).floor() * scale;
    }
    // d·10^k as the f64 nearest to it (what "3e-4" parses to, not 0.00030000000000000003): one
    // correctly rounded product or quotient of exact values, as 10^|k| is exact up to 10^22.
    // (Formatting and parsing it again cost the wasm build core's float parser, 16 KB.)
    let power = 10f64.powi(k.abs() as i32);
    let digit = if k >= 0.0 { x / power } else { x * power };
    let digit = (digit * (1.0 + 1e-12)).floor();
    if k >= 0.0 { digit * power } else { digit / power }
}

impl Recorder {
    /// Energy balance: muscle work = Δ tendon energy + kinetic + potential energy of the load.
    /// The worst imbalance over the rows, relative to the energy exchanged (∫|P|dt of the muscle
    /// and the load, or the largest stored energy). A note when it exceeds 5 %: the step (or the
    /// tolerance) is too coarse for this system. Forward Euler at the course's dt = 1 ms stays
    /// below 1 % on the presets.
    fn energy_balance_note<'a>(&self, scenario: &Scenario, column: impl Fn(Column) -> Option<&'a [f64]>) -> Option<String> {
        let (time, work, tendon, power) = (column(Column::Time)?, column(Column::MuscleWork)?, column(Column::TendonEnergy)?, column(Column::MusclePower)?);
        let rows = time.len();
        if rows < 2 {
            return None;
        }
        let zeros = vec![0.0; rows];
        let kinetic = column(Column::KineticEnergy).unwrap_or(&zeros);
        let potential = column(Column::PotentialEnergy).unwrap_or(&zeros);
        let flux = |p: &[f64]| (1..rows).map(|i| 0.5 * (p[i].abs() + p[i - 1].abs()) * (time[i] - time[i - 1])).sum::<f64>();
        let stored = (0..rows).map(|i| larger(larger(larger(work[i].abs(), tendon[i]), kinetic[i]), potential[i].abs())).fold(0.0, larger);
        // energies below 1e-9 F0max·Lo are round-off
        let scale = stored.max(flux(power)).max(column(Column::MassPower).map_or(0.0, flux)).max(1e-9 * self.max_isometric_force * self.optimal_length);
        if !scale.is_finite() {
            return None;
        }
        let (worst, at) = (0..rows)
            .map(|i| ((work[i] - (tendon[i] - tendon[0]) - kinetic[i] - potential[i]).abs(), time[i]))
            .fold((0.0, 0.0), |best, x| if x.0 > best.0 { x } else { best });
        let relative = worst / scale;
        if relative <= 0.05 {
            return None;
        }
        let advice = match scenario.integrator {
            Integrator::Euler { dt } => format!("the step dt = {} s is too large for this system; use a smaller dt (e.g. {} s) or the dopri45 integrator", format_number(dt), format_number(round_down(dt / 10.0))),
            Integrator::Rk4 { dt } => format!("the step dt = {} s is too large for this system; use a smaller dt (e.g. {} s) or the dopri45 integrator", format_number(dt), format_number(round_down(dt / 10.0))),
            Integrator::Dopri45 { tolerance, .. } => format!("the tolerance {} is too loose for this system; use a smaller tolerance", format_number(tolerance)),
        };
        Some(format!(
            "the results are inaccurate: the energy balance (muscle work = Δ tendon energy + kinetic + potential energy) is off by {} % of the energy exchanged at t = {} s; {advice}",
            format_number(round_to_digits(100.0 * relative, 2)),
            format_number(round_to_digits(at, 4))
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::round_down;

    /// The old definition: one significant digit, rounded down, through its shortest text.
    fn round_down_by_text(x: f64) -> f64 {
        let scale = 10f64.powf(x.log10().floor());
        let rounded = (x / scale * (1.0 + 1e-12)).floor() * scale;
        format!("{rounded:.0e}").parse().unwrap_or(rounded)
    }

    #[test]
    fn round_down_keeps_one_digit_as_its_text_would() {
        assert_eq!(round_down(3.7e-4), 3e-4);
        assert_eq!(round_down(9.99e-4), 9e-4);
        assert_eq!(round_down(1e-3), 1e-3);
        assert_eq!(round_down(0.3), 0.3);
        assert_eq!(round_down(25.0), 20.0);
        assert_eq!(round_down(1.0), 1.0);
        // bit for bit the nearest f64 to the digit's text, over 20 decades
        let mut x = 1.234e-12;
        while x < 1e8 {
            assert_eq!(round_down(x).to_bits(), round_down_by_text(x).to_bits(), "x = {x:e}");
            x *= 1.0173;
        }
    }
}
