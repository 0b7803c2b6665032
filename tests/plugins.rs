//! A muscle model and a system are each one part behind one interface: a toy model (a
//! constant-force actuator with a linear tendon) and a toy system (a linear spring-mass load)
//! written here, in test code only, run in every combination with the real parts through
//! `hillsim::run::run`, and the physics of each combination is checked.
#![cfg(not(target_arch = "wasm32"))]

use hillsim::error::Result;
use hillsim::muscles::{AnyMuscle, HeldStart, Muscle, MuscleSample, Path};
use hillsim::output::{ColumnInfo, Initialization, Summary};
use hillsim::run::{run, RunOptions};
use hillsim::scenario::{Architecture, Integrator, Scenario};
use hillsim::systems::{AnySystem, Drive, Finished, Start, System};

/// A constant-force actuator in series with a linear tendon: the "fiber" pulls with F0 at any
/// length and speed, so its velocity follows from the tendon: F_T = F0 ⇒ the tendon stays at
/// l_slack + F0/K, and the fiber length is l_MT − that. State: none.
#[derive(Clone, Debug)]
struct ConstantForce {
    force: f64,
    stiffness: f64,
    slack: f64,
}

impl ConstantForce {
    const COLUMNS: &'static [ColumnInfo] = &[ColumnInfo { name: "toy_actuator_force", unit: "N", description: "the actuator's constant force" }];
}

impl Muscle for ConstantForce {
    fn state_count(&self) -> usize {
        0
    }
    fn architecture(&self) -> Architecture {
        Architecture { optimal_length: 0.1, tendon_slack_length: self.slack, max_isometric_force: self.force }
    }
    fn sample(&mut self, _t: f64, _y: &[f64], path: Path) -> MuscleSample {
        let tendon_length = self.slack + self.force / self.stiffness;
        MuscleSample {
            excitation: 1.0,
            activation: 1.0,
            muscle_force: self.force,
            tendon_force: self.force,
            muscle_length: path.length - tendon_length,
            tendon_length,
            // the tendon's length is constant, so the fiber takes all of the path's motion
            muscle_velocity: -path.lengthening_speed,
            muscle_velocity_along_tendon: -path.lengthening_speed,
            active_force: self.force,
            active_force_length_multiplier: 1.0,
            force_velocity_multiplier: 1.0,
            path,
            ..MuscleSample::default()
        }
    }
    fn derivatives(&self, _y: &[f64], _s: &MuscleSample, _p: Path, _dy: &mut [f64]) {}
    fn clamp_speed(&mut self, _t: f64, _y: &[f64], _length: f64, _force: f64) -> f64 {
        0.0
    }
    fn tendon_length_at(&self, _force: f64) -> f64 {
        self.slack + self.force / self.stiffness
    }
    fn force_length(&self, _l: f64) -> (f64, f64) {
        (1.0, 0.0)
    }
    fn steady_velocity(&mut self, _a: f64, _l: f64, _f: f64) -> f64 {
        0.0
    }
    fn path_length_at_rest(&self, fiber_length: f64) -> f64 {
        fiber_length + self.slack + self.force / self.stiffness
    }
    fn start_at(&self, _length: f64, _y: &mut [f64]) -> Result<Initialization> {
        Ok(Initialization::Given)
    }
    fn start_holding(&self, _force: f64, _y: &mut [f64]) -> Result<Option<HeldStart>> {
        Ok(None)
    }
    fn tendon_energy(&self, s: &MuscleSample) -> f64 {
        s.tendon_force * s.tendon_force / (2.0 * self.stiffness)
    }
    fn breakpoints(&self, _t_end: f64) -> Vec<f64> {
        Vec::new()
    }
    fn default_max_step(&self) -> f64 {
        f64::INFINITY
    }
    fn columns(&self) -> &'static [ColumnInfo] {
        Self::COLUMNS
    }
    fn record(&self, _s: &MuscleSample, out: &mut [f64]) {
        out[0] = self.force;
    }
}

/// A mass m on the path's end and on a linear spring k that pulls it toward `spring_length`:
/// m·l̈ = k·(l_spring − l) − F_T. States: [l_MT, dl_MT/dt].
#[derive(Clone, Debug)]
struct SpringMass {
    mass: f64,
    k: f64,
    spring_length: f64,
    start: f64,
}

impl SpringMass {
    const COLUMNS: &'static [ColumnInfo] = &[
        ColumnInfo { name: "kinetic_energy", unit: "J", description: "kinetic energy of the toy mass" },
        ColumnInfo { name: "potential_energy", unit: "J", description: "spring energy relative to the start" },
        ColumnInfo { name: "toy_mass_speed", unit: "m/s", description: "shortening speed of the path" },
    ];
    fn spring_energy(&self, l: f64) -> f64 {
        0.5 * self.k * (l - self.spring_length).powi(2)
    }
}

impl System for SpringMass {
    fn state_count(&self) -> usize {
        2
    }
    fn drive(&self, _t: f64, y: &[f64]) -> Drive {
        Drive::Path(Path { length: y[0], lengthening_speed: y[1] })
    }
    fn derivatives(&self, y: &[f64], sample: &MuscleSample, dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = (self.k * (self.spring_length - y[0]) - sample.tendon_force) / self.mass;
    }
    fn start<M: Muscle>(&mut self, muscle: &M, y_muscle: &mut [f64], y: &mut [f64]) -> Result<Start> {
        let initialization = muscle.start_at(self.start, y_muscle)?;
        y[0] = self.start;
        y[1] = 0.0;
        Ok(Start { path_length: self.start, initialization, notes: Vec::new() })
    }
    fn columns(&self) -> &'static [ColumnInfo] {
        Self::COLUMNS
    }
    fn record(&self, _t: f64, y: &[f64], s: &MuscleSample, out: &mut [f64]) {
        let path = s.path;
        out[0] = 0.5 * self.mass * path.lengthening_speed * path.lengthening_speed;
        out[1] = self.spring_energy(y[0]) - self.spring_energy(self.start);
        out[2] = -path.lengthening_speed;
    }
    fn peaks(&self) -> &'static [&'static str] {
        &["toy_mass_speed"]
    }
    fn summarize(&self, run: &Finished, summary: &mut Summary) {
        summary.figures.insert("toy_peak_speed", run.peaks[0]);
    }
}

fn options(t_end: f64) -> RunOptions {
    RunOptions { integrator: Integrator::Dopri45 { tolerance: 1e-10, max_step: None }, t_end, output_dt: Some(0.0005), stop_norm_muscle_length: None, max_steps: 10_000_000 }
}

fn real_muscles() -> Vec<(&'static str, AnyMuscle)> {
    ["assignment-part1", "millard-isometric"]
        .into_iter()
        .map(|preset| {
            let s = Scenario::preset(preset).unwrap();
            (preset, AnyMuscle::from_model(&s.model, 0.5))
        })
        .collect()
}

fn real_systems(architecture: Architecture) -> Vec<(&'static str, AnySystem)> {
    ["assignment-part1", "assignment-part2", "millard-suspended"]
        .into_iter()
        .map(|preset| {
            let s = Scenario::preset(preset).unwrap();
            (preset, AnySystem::from_spec(&s.system, architecture))
        })
        .collect()
}

fn toy_muscle() -> ConstantForce {
    ConstantForce { force: 10.0, stiffness: 2000.0, slack: 0.1 }
}

fn toy_system() -> SpringMass {
    SpringMass { mass: 1.0, k: 400.0, spring_length: 0.32, start: 0.3 }
}

/// Muscle work = Δ tendon energy + kinetic + potential energy, over the whole run.
fn energy_balance_error(run: &hillsim::Run) -> f64 {
    let work = run.column("muscle_work").unwrap();
    let tendon = run.column("tendon_energy").unwrap();
    let zeros = vec![0.0; work.len()];
    let kinetic = run.column("kinetic_energy").unwrap_or(&zeros);
    let potential = run.column("potential_energy").unwrap_or(&zeros);
    (0..work.len()).map(|i| (work[i] - (tendon[i] - tendon[0]) - kinetic[i] - potential[i]).abs()).fold(0.0, f64::max)
}

#[test]
fn the_toy_muscle_runs_on_every_real_system() {
    for (name, system) in real_systems(toy_muscle().architecture()) {
        let run = run(toy_muscle(), system, &options(0.3)).unwrap();
        let s = &run.summary;
        // the actuator's force is constant whatever it pulls
        assert!(run.column("tendon_force").unwrap().iter().all(|&f| f == 10.0), "{name}");
        assert_eq!(run.column("toy_actuator_force").unwrap()[0], 10.0, "{name}");
        assert!(energy_balance_error(&run) < 1e-8, "{name}: {}", energy_balance_error(&run));
        if let Some(position) = run.column("mass_position") {
            // a constant force on a free mass: x = F t²/(2m) (less gravity when suspended)
            let m = if name == "assignment-part2" { 5.0 } else { 2.0 };
            let g = if name == "millard-suspended" { 9.81 } else { 0.0 };
            let t = *run.column("time").unwrap().last().unwrap();
            let exact = 0.5 * (10.0 / m - g) * t * t;
            assert!((position.last().unwrap() - exact).abs() < 1e-9, "{name}: {} vs {exact}", position.last().unwrap());
            assert!(s.peak_mass_power.is_some());
        }
    }
}

#[test]
fn every_real_muscle_runs_on_the_toy_system() {
    for (name, muscle) in real_muscles() {
        let run = run(muscle, toy_system(), &options(0.3)).unwrap();
        let s = &run.summary;
        assert!(s.peak_tendon_force > 0.0, "{name}: {s:?}");
        // the system's own columns and figures reach the run
        let speed = run.column("toy_mass_speed").unwrap();
        let peak = speed.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(s.figures["toy_peak_speed"], peak, "{name}");
        // momentum: m·Δv = ∫(spring − F_T)dt, by the trapezoid rule on the 0.5 ms rows
        let (time, force, length) = (run.column("time").unwrap(), run.column("tendon_force").unwrap(), run.column("musculotendon_length").unwrap());
        let net = |i: usize| 400.0 * (0.32 - length[i]) - force[i];
        let impulse: f64 = (1..time.len()).map(|i| 0.5 * (net(i) + net(i - 1)) * (time[i] - time[i - 1])).sum();
        let velocity = -speed.last().unwrap();
        assert!((velocity - impulse).abs() < 1e-3 * impulse.abs().max(1e-3), "{name}: v {velocity} vs impulse {impulse}");
        assert!(energy_balance_error(&run) < 1e-6 * s.peak_tendon_force.max(1.0), "{name}: {}", energy_balance_error(&run));
        assert!(s.warnings.is_empty(), "{name}: {:?}", s.warnings);
    }
}

#[test]
fn the_toy_muscle_runs_on_the_toy_system() {
    // F0 = 10 N against the spring: equilibrium where k·(0.32 − l) = 10, l = 0.295 m, and the
    // mass oscillates about it with ω = √(k/m) = 20 rad/s from l = 0.3 m at rest
    let run = run(toy_muscle(), toy_system(), &options(0.5)).unwrap();
    let (time, length) = (run.column("time").unwrap(), run.column("musculotendon_length").unwrap());
    for (t, l) in time.iter().zip(length) {
        let exact = 0.295 + 0.005 * (20.0 * t).cos();
        assert!((l - exact).abs() < 1e-9, "t = {t}: {l} vs {exact}");
    }
    assert!(energy_balance_error(&run) < 1e-10);
}
