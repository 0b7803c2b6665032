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
use crate::integrate::{euler_step, rk4_step, Dopri45, Ode, State, StepStats, MAX_DIM};
use crate::musculotendon::{EquilibriumStatus, Millard};
use crate::output::{Column, Initialization, Run, StopReason, Summary};
use crate::scenario::{Integrator, Model, Scenario, System};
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
    /// Warm start for the damped velocity solve (normalized, lengthening positive).
    velocity_guess: f64,
    /// Velocity-solve counters.
    pub solver_iterations: u64,
    pub solver_max_iterations: u32,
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
        let (l_mt, v_mt) = self.path(y);
        let sample = self.muscle.sample(t, &y[..self.load_index], l_mt, v_mt, self.velocity_guess);
        if let MuscleModel::Millard { muscle, .. } = &self.muscle {
            self.velocity_guess = -sample.muscle_velocity / (muscle.params.optimal_fiber_length * muscle.params.max_contraction_velocity);
        }
        self.solver_iterations += sample.iterations as u64;
        self.solver_max_iterations = self.solver_max_iterations.max(sample.iterations);
        sample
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
    fn error_dim(&self) -> usize {
        self.work_index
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
                MuscleModel::Millard { muscle, .. } => {
                    let a0 = initial_activation(scenario);
                    let eq = muscle.hanging_equilibrium(a0, mass * gravity);
                    if eq.status == EquilibriumStatus::Failed {
                        return Err(Error::Numerical {
                            message: format!(
                                "no static equilibrium for a {mass} kg mass under g = {gravity} m/s² at activation {a0}: residual {:.3e} N",
                                eq.residual
                            ),
                        });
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
    let simulation = Simulation { muscle, load, load_index, work_index, velocity_guess: 0.0, solver_iterations: 0, solver_max_iterations: 0 };
    Ok((simulation, y, init))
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
    let stop_length = scenario.stop_norm_muscle_length.map(|x| x * scenario.optimal_length());
    let t_end = scenario.t_end;
    let mut stats = StepStats::default();
    let mut stop = StopReason::TimeLimit;

    let mut y = y0;
    let mut t = 0.0;
    let first = sim.sample(t, &y);
    recorder.push(&sim, t, &y, &first);
    let below_stop = |sample: &MuscleSample| stop_length.is_some_and(|limit| sample.muscle_length <= limit);
    let name;

    if below_stop(&first) {
        stop = StopReason::MinMuscleLength;
        name = "none";
    } else {
        match scenario.integrator {
            Integrator::Euler { dt } | Integrator::Rk4 { dt } => {
                let euler = matches!(scenario.integrator, Integrator::Euler { .. });
                name = if euler { "euler" } else { "rk4" };
                let stride = scenario.output_dt.map_or(1, |o| ((o / dt).round() as u64).max(1));
                let total = (t_end / dt - 1e-9).ceil().max(1.0) as u64;
                for n in 1..=total {
                    if n > scenario.max_steps {
                        stop = StopReason::StepCap;
                        break;
                    }
                    // the last step is shortened to land on t_end
                    let h = if n == total { t_end - dt * (n - 1) as f64 } else { dt };
                    y = if euler { euler_step(&mut sim, t, &y, h, &mut stats) } else { rk4_step(&mut sim, t, &y, h, &mut stats) };
                    t = if n == total { t_end } else { dt * n as f64 };
                    let sample = sim.sample(t, &y);
                    let finished = n == total || below_stop(&sample);
                    if !y[..sim.dim()].iter().all(|v| v.is_finite()) {
                        stop = StopReason::Unstable;
                        recorder.warn("the state became non-finite: the step is too large for this stiffness; use a smaller dt or the dopri45 integrator".into());
                        break;
                    }
                    if n % stride == 0 || finished {
                        recorder.push(&sim, t, &y, &sample);
                    }
                    if below_stop(&sample) {
                        stop = StopReason::MinMuscleLength;
                        break;
                    }
                }
            }
            Integrator::Dopri45 { tolerance, max_step } => {
                name = "dopri45";
                let mut integrator = Dopri45::new(tolerance, max_step.unwrap_or(f64::INFINITY));
                let output_dt = scenario.output_dt.unwrap_or(0.0005);
                let mut breakpoints = match &sim.muscle {
                    MuscleModel::Millard { excitation, .. } => excitation.breakpoints(t_end),
                    MuscleModel::Course(_) => Vec::new(),
                };
                breakpoints.push(t_end);
                let mut next_break = 0;
                let mut next_output = 1u64;
                'outer: while t < t_end {
                    if stats_steps(&integrator.stats) >= scenario.max_steps {
                        stop = StopReason::StepCap;
                        break;
                    }
                    while breakpoints[next_break] <= t {
                        next_break += 1;
                    }
                    let limit = breakpoints[next_break];
                    let Some(step) = integrator.step(&mut sim, t, &y, limit) else {
                        stop = StopReason::StepTooSmall;
                        recorder.warn(format!("the adaptive step fell below its minimum at t = {t} s"));
                        break;
                    };
                    if step.t0 + step.h >= limit {
                        // the right-hand side may jump here: do not reuse the stored derivative
                        integrator.reset();
                    }
                    let t_new = if step.t0 + step.h >= limit { limit } else { step.t0 + step.h };
                    // dense output on the uniform grid inside this step
                    loop {
                        let t_out = next_output as f64 * output_dt;
                        if t_out > t_new * (1.0 + 1e-14) || t_out > t_end * (1.0 + 1e-12) {
                            break;
                        }
                        let t_out = t_out.min(t_end);
                        let y_out = step.interpolate(t_out);
                        let sample = sim.sample(t_out, &y_out);
                        recorder.push(&sim, t_out, &y_out, &sample);
                        next_output += 1;
                        if below_stop(&sample) {
                            stop = StopReason::MinMuscleLength;
                            break 'outer;
                        }
                    }
                    t = t_new;
                    y = step.y1;
                    let sample = sim.sample(t, &y);
                    if below_stop(&sample) {
                        recorder.push(&sim, t, &y, &sample);
                        stop = StopReason::MinMuscleLength;
                        break;
                    }
                }
                // close on t_end if the grid did not land there
                if stop == StopReason::TimeLimit && recorder.last_time() < t_end * (1.0 - 1e-12) {
                    let sample = sim.sample(t, &y);
                    recorder.push(&sim, t, &y, &sample);
                }
                stats = integrator.stats;
            }
        }
    }
    Ok(recorder.finish(&sim, scenario, stop, name, stats, init))
}

fn stats_steps(stats: &StepStats) -> u64 {
    stats.accepted_steps + stats.rejected_steps
}

/// Collects output rows and builds the summary.
struct Recorder {
    columns: Vec<Column>,
    data: Vec<Vec<f64>>,
    optimal_length: f64,
    max_isometric_force: f64,
    initial_tendon_energy: f64,
    initial_length: f64,
    max_residual: f64,
    clamped: usize,
    warnings: Vec<String>,
}

impl Recorder {
    fn new(sim: &Simulation, scenario: &Scenario, y0: &State) -> Recorder {
        let millard = matches!(sim.muscle, MuscleModel::Millard { .. });
        let has_mass = matches!(sim.load, Load::Mass { .. });
        let columns: Vec<Column> = Column::ALL
            .iter()
            .copied()
            .filter(|c| {
                let millard_only = matches!(c, Column::Excitation | Column::PassiveForce | Column::PennationAngle);
                let mass_only = matches!(
                    c,
                    Column::MassPosition | Column::MassVelocity | Column::MassAcceleration | Column::MassPower | Column::KineticEnergy | Column::PotentialEnergy
                );
                (millard || !millard_only) && (has_mass || !mass_only)
            })
            .collect();
        let capacity = match scenario.integrator {
            Integrator::Euler { dt } | Integrator::Rk4 { dt } => (scenario.t_end / dt).min(2e6) as usize + 2,
            Integrator::Dopri45 { .. } => (scenario.t_end / scenario.output_dt.unwrap_or(0.0005)).min(2e6) as usize + 2,
        };
        let data = columns.iter().map(|_| Vec::with_capacity(capacity)).collect();
        let l_mt0 = match sim.load {
            Load::Fixed { length } => length,
            Load::Mass { .. } => y0[sim.load_index],
        };
        Recorder {
            columns,
            data,
            optimal_length: sim.muscle.optimal_length(),
            max_isometric_force: sim.muscle.max_isometric_force(),
            initial_tendon_energy: f64::NAN,
            initial_length: l_mt0,
            max_residual: 0.0,
            clamped: 0,
            warnings: Vec::new(),
        }
    }

    fn warn(&mut self, text: String) {
        if !self.warnings.contains(&text) {
            self.warnings.push(text);
        }
    }

    fn last_time(&self) -> f64 {
        self.data[0].last().copied().unwrap_or(0.0)
    }

    fn tendon_energy(sim: &Simulation, s: &MuscleSample) -> f64 {
        match &sim.muscle {
            // F = K·ΔL, so the stored energy is F²/(2K), exactly 0 when slack
            MuscleModel::Course(p) => s.tendon_force * s.tendon_force / (2.0 * p.k_se),
            MuscleModel::Millard { muscle, .. } => if muscle.is_rigid() { 0.0 } else { muscle.tendon_energy(s.tendon_length) },
        }
    }

    fn push(&mut self, sim: &Simulation, t: f64, y: &State, s: &MuscleSample) {
        let (l_mt, v_mt) = sim.path(y);
        let (mass, gravity) = match sim.load {
            Load::Mass { mass, gravity } => (mass, gravity),
            Load::Fixed { .. } => (0.0, 0.0),
        };
        let mass_velocity = -v_mt;
        let tendon_energy = Self::tendon_energy(sim, s);
        if self.initial_tendon_energy.is_nan() {
            self.initial_tendon_energy = tendon_energy;
        }
        // tendon lengthening rate = path lengthening − fiber shortening along the tendon... with sign care
        let tendon_lengthening = v_mt + s.muscle_velocity_along_tendon;
        self.max_residual = self.max_residual.max(s.residual.abs());
        if s.clamped {
            self.clamped += 1;
        }
        let lo = self.optimal_length;
        let f0 = self.max_isometric_force;
        for (column, data) in self.columns.iter().zip(self.data.iter_mut()) {
            let value = match column {
                Column::Time => t,
                Column::Excitation => s.excitation,
                Column::Activation => s.activation,
                Column::MuscleForce => s.muscle_force,
                Column::TendonForce => s.tendon_force,
                Column::MuscleLength => s.muscle_length,
                Column::TendonLength => s.tendon_length,
                Column::MusculotendonLength => l_mt,
                Column::MuscleVelocity => s.muscle_velocity,
                Column::MusclePower => s.muscle_force * s.muscle_velocity,
                Column::TendonPower => -s.tendon_force * tendon_lengthening,
                Column::MuscleWork => y[sim.work_index],
                Column::ContractileWork => y[sim.work_index + 1],
                Column::TendonEnergy => tendon_energy,
                Column::NormMuscleLength => s.muscle_length / lo,
                Column::NormMuscleForce => s.muscle_force / f0,
                Column::NormMuscleVelocity => s.muscle_velocity / lo,
                Column::NormMusclePower => s.muscle_force * s.muscle_velocity / (f0 * lo),
                Column::ActiveForceLength => s.active_force_length_multiplier,
                Column::ForceVelocity => s.force_velocity_multiplier,
                Column::PassiveForce => s.passive_force_multiplier,
                Column::PennationAngle => s.pennation_angle,
                Column::MassPosition => self.initial_length - l_mt,
                Column::MassVelocity => mass_velocity,
                Column::MassAcceleration => s.tendon_force / mass.max(f64::MIN_POSITIVE) - gravity,
                Column::MassPower => s.tendon_force * mass_velocity,
                Column::KineticEnergy => 0.5 * mass * mass_velocity * mass_velocity,
                Column::PotentialEnergy => mass * gravity * (self.initial_length - l_mt),
            };
            data.push(value);
        }
    }

    fn finish(mut self, sim: &Simulation, scenario: &Scenario, stop: StopReason, integrator: &'static str, stats: StepStats, init: Initialization) -> Run {
        let get = |c: Column, data: &Vec<Vec<f64>>, columns: &Vec<Column>| columns.iter().position(|&x| x == c).map(|i| data[i].clone());
        let time = get(Column::Time, &self.data, &self.columns).unwrap_or_default();
        let tendon_force = get(Column::TendonForce, &self.data, &self.columns).unwrap_or_default();
        let muscle_force = get(Column::MuscleForce, &self.data, &self.columns).unwrap_or_default();
        let power = get(Column::MusclePower, &self.data, &self.columns).unwrap_or_default();
        let velocity = get(Column::MuscleVelocity, &self.data, &self.columns).unwrap_or_default();
        let length = get(Column::MuscleLength, &self.data, &self.columns).unwrap_or_default();
        let work = get(Column::MuscleWork, &self.data, &self.columns).unwrap_or_default();
        let mass_power = get(Column::MassPower, &self.data, &self.columns);
        let mass_velocity = get(Column::MassVelocity, &self.data, &self.columns);
        let mass_position = get(Column::MassPosition, &self.data, &self.columns);

        let (peak_force_index, peak_tendon_force) = argmax(&tendon_force);
        let (peak_power_index, peak_muscle_power) = argmax(&power);
        let peak_mass_power = mass_power.as_ref().map(|p| argmax(p).1);
        let lo = self.optimal_length;
        let f0 = self.max_isometric_force;

        // oscillation detector for explicit steps on stiff tendons
        if matches!(scenario.integrator, Integrator::Euler { .. } | Integrator::Rk4 { .. }) && stop != StopReason::Unstable {
            if let Some(note) = detect_oscillation(&tendon_force, f0) {
                self.warn(note);
            }
        }
        if self.clamped > 0 {
            self.warn(format!("the fiber reached its minimum length in {} samples and was held there", self.clamped));
        }
        if let Initialization::Equilibrium(eq) = init {
            if eq.status == EquilibriumStatus::AtFiberLengthBound {
                self.warn("the static equilibrium lies below the minimum fiber length; the fiber starts at its clamp".into());
            }
        }
        if let (Load::Mass { gravity, mass }, Some(position)) = (sim.load, &mass_position) {
            if gravity > 0.0 && position.last().copied().unwrap_or(0.0) < -1e-3 && peak_tendon_force < mass * gravity {
                self.warn(format!("the muscle cannot lift the {mass} kg mass: peak tendon force {peak_tendon_force:.3} N is below its weight {:.3} N", mass * gravity));
            }
        }

        let summary = Summary {
            stop_reason: stop,
            stop_reason_text: stop.describe(),
            stop_time: time.last().copied().unwrap_or(0.0),
            rows: time.len(),
            peak_muscle_force: muscle_force.iter().copied().fold(0.0, f64::max),
            peak_tendon_force,
            time_of_peak_force: time.get(peak_force_index).copied().unwrap_or(0.0),
            time_to_90_percent_force: first_crossing(&time, &tendon_force, 0.9 * peak_tendon_force),
            peak_muscle_power,
            time_of_peak_muscle_power: time.get(peak_power_index).copied().unwrap_or(0.0),
            norm_peak_muscle_power: peak_muscle_power / (f0 * lo),
            muscle_work: work.last().copied().unwrap_or(0.0),
            peak_muscle_velocity: velocity.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            norm_peak_muscle_velocity: velocity.iter().copied().fold(f64::NEG_INFINITY, f64::max) / lo,
            min_muscle_length: length.iter().copied().fold(f64::INFINITY, f64::min),
            final_muscle_length: length.last().copied().unwrap_or(0.0),
            final_tendon_force: tendon_force.last().copied().unwrap_or(0.0),
            peak_mass_power,
            power_amplification: peak_mass_power.map(|p| if peak_muscle_power > 0.0 { p / peak_muscle_power } else { 0.0 }),
            peak_mass_velocity: mass_velocity.map(|v| argmax(&v).1),
            final_mass_position: mass_position.and_then(|p| p.last().copied()),
            max_force_residual: self.max_residual,
            velocity_solver_iterations: sim.solver_iterations,
            velocity_solver_max_iterations: sim.solver_max_iterations,
            clamped_samples: self.clamped,
            integrator,
            integrator_stats: stats,
            initialization: init,
            warnings: self.warnings,
        };
        Run { columns: self.columns, data: self.data, summary }
    }
}

/// (index, value) of the largest finite entry.
fn argmax(values: &[f64]) -> (usize, f64) {
    let best = values.iter().copied().enumerate().fold((0, f64::NEG_INFINITY), |best, (i, v)| if v > best.1 { (i, v) } else { best });
    if best.1.is_finite() { best } else { (0, 0.0) }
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

/// A fixed-step solution that flips direction every step with growing amplitude is the
/// signature of explicit-integrator instability, not physics.
fn detect_oscillation(force: &[f64], f0: f64) -> Option<String> {
    let n = force.len();
    if n < 8 {
        return None;
    }
    let mut alternating = 0usize;
    for i in 2..n {
        let (d1, d2) = (force[i - 1] - force[i - 2], force[i] - force[i - 1]);
        if d1 * d2 < 0.0 && d1.abs().max(d2.abs()) > 0.05 * f0 {
            alternating += 1;
        }
    }
    if alternating >= 4 {
        Some(format!(
            "the tendon force oscillates step to step ({alternating} reversals larger than 5 % of F0max): explicit integration is unstable at this stiffness and step; use a smaller dt or the dopri45 integrator"
        ))
    } else {
        None
    }
}
