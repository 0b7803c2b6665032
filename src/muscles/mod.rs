//! Muscle models: one part each, behind the [`Muscle`] interface.
//!
//! A muscle model owns its states (the first ones of a run's state vector) and turns them,
//! with the musculotendon path's length l_MT [m] and lengthening speed dl_MT/dt [m/s], into a
//! [`MuscleSample`]: forces [N], lengths [m], velocities [m/s, positive when shortening] and
//! the curve multipliers. It never knows what the path is attached to: that is the system's
//! (see [`crate::systems`]). The run (see [`crate::run`]) knows only this interface.
//!
//! - [`course`]: the assignment's Hill model (Hill's equation, linear tendon);
//! - [`millard`]: Millard 2013, as OpenSim 4.6's `Millard2012EquilibriumMuscle`;
//! - [`huxley`]: Huxley's 1957 cross-bridge kinetics with the course model's tendon.
//!
//! Adding a model: its file(s) here, implementing [`Muscle`], and one line in [`AnyMuscle`]'s
//! registration below (plus its schema reader's arm in `scenario.rs`).

pub mod course;
pub mod huxley;
pub mod millard;

use crate::error::Result;
use crate::output::{ColumnInfo, Initialization, Warning};
use crate::scenario::{Architecture, Model};

/// The musculotendon path at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Path {
    /// Musculotendon length l_MT [m].
    pub length: f64,
    /// Its lengthening speed dl_MT/dt [m/s] (positive when lengthening).
    pub lengthening_speed: f64,
}

/// Muscle quantities at one instant (SI; velocities positive when shortening).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MuscleSample {
    pub excitation: f64,
    pub activation: f64,
    pub muscle_force: f64,
    pub tendon_force: f64,
    pub muscle_length: f64,
    pub tendon_length: f64,
    pub muscle_velocity: f64,
    /// Shortening rate of the fiber projected on the tendon line [m/s].
    pub muscle_velocity_along_tendon: f64,
    pub active_force: f64,
    pub pennation_angle: f64,
    pub active_force_length_multiplier: f64,
    pub force_velocity_multiplier: f64,
    pub passive_force_multiplier: f64,
    /// Force-balance residual: muscle force·cos φ − tendon force [N].
    pub residual: f64,
    /// Iterations of a solve inside the sample (Millard's damped velocity solve; 0 otherwise).
    pub iterations: u32,
    /// The fiber sits at its minimum-length clamp.
    pub clamped: bool,
    /// The path the sample was taken on.
    pub path: Path,
    /// Values the model records in its own columns (see [`Muscle::record`]).
    pub model_values: [f64; 3],
}

/// How the muscle starts when its path holds a weight at rest (a hanging mass).
#[derive(Clone, Debug, PartialEq)]
pub struct HeldStart {
    /// The path length at which the muscle holds the weight [m].
    pub path_length: f64,
    pub initialization: Initialization,
    /// Set when the weight stretches the fiber past its active range.
    pub beyond_active_range: Option<BeyondActiveRange>,
}

/// A weight held by the passive fiber alone, past the end of the active force-length curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BeyondActiveRange {
    /// The fiber length that holds it [optimal lengths].
    pub norm_fiber_length: f64,
    /// The end of the active force-length curve [optimal lengths].
    pub curve_end: f64,
    /// The largest force the muscle holds statically within its active range [N].
    pub capacity: f64,
    /// The activation this is for [-].
    pub activation: f64,
}

/// A muscle model: its states, their derivatives, its sample, its start and what it adds to a
/// run's output. Every model works with every system.
pub trait Muscle: Clone {
    /// How many leading states the muscle owns.
    fn state_count(&self) -> usize;

    /// Optimal length, tendon slack length and maximum isometric force.
    fn architecture(&self) -> Architecture;

    /// Evaluate at time `t` and muscle states `y` on `path`.
    fn sample(&mut self, t: f64, y: &[f64], path: Path) -> MuscleSample;

    /// Derivatives of the muscle states, from a sample at (t, y) (which holds what depends on t).
    fn derivatives(&self, y: &[f64], sample: &MuscleSample, path: Path, dy: &mut [f64]);

    /// The states with the path held at rest at `length` (static equilibrium where the model
    /// has one), and how they were found.
    fn start_at(&self, length: f64, y: &mut [f64]) -> Result<Initialization>;

    /// Where the path comes to rest under a weight `force` [N] pulling it longer, and the
    /// states there. A solve that failed is reported in the initialization's status. `None` when the model has no such equilibrium at its start (the course
    /// model cannot hold a weight at zero activation): the system then starts at slack.
    fn start_holding(&self, force: f64, y: &mut [f64]) -> Result<Option<HeldStart>>;

    /// The path's lengthening speed [m/s] at which the tendon force stays at `force` [N] (an
    /// ideal force clamp), at states `y` on a path `length` [m] long that carries that force.
    fn clamp_speed(&mut self, t: f64, y: &[f64], length: f64, force: f64) -> f64;

    /// The tendon length [m] at which the tendon carries `force` [N].
    fn tendon_length_at(&self, force: f64) -> f64;

    /// The model's force-length relations at a fiber length [l_opt]: (active fL, passive fPE),
    /// normalized to the maximum isometric force along the fiber.
    fn force_length(&self, norm_fiber_length: f64) -> (f64, f64);

    /// The model's force-velocity relation: the fiber's shortening velocity [l_opt/s] when it
    /// carries the normalized force `norm_force` [F0, along the fiber] at `activation` and
    /// `norm_fiber_length` [l_opt].
    fn steady_velocity(&mut self, activation: f64, norm_fiber_length: f64, norm_force: f64) -> f64;

    /// The path length [m] on which the relaxed muscle's fiber is `fiber_length` [m] long with
    /// the tendon at slack (where length-controlled experiments set the muscle).
    fn path_length_at_rest(&self, fiber_length: f64) -> f64;

    /// cos φ of the fiber at `fiber_length` [m] (1 without pennation).
    fn cos_pennation(&self, _fiber_length: f64) -> f64 {
        1.0
    }

    /// Elastic energy stored in the tendon [J].
    fn tendon_energy(&self, sample: &MuscleSample) -> f64;

    /// Times in (0, t_end) where the right-hand side jumps (excitation edges): no step spans them.
    fn breakpoints(&self, t_end: f64) -> Vec<f64>;

    /// The adaptive integrator's largest step when the scenario leaves `max_step` null [s].
    fn default_max_step(&self) -> f64;

    /// The shortest path the muscle allows (a rigid tendon's fiber at its clamp) [m]: a moving
    /// load that drives the path below it ends the run.
    fn shortest_path(&self) -> Option<f64> {
        None
    }

    /// Whether a path of `length` [m] is shorter than [`Muscle::shortest_path`].
    fn path_too_short(&self, _length: f64) -> bool {
        false
    }

    /// A bound on the fastest rate [1/s] of the muscle states that a run may meet later, for
    /// the advice of the stability watch (0 when the Jacobian at the states seen is enough).
    fn stiffness_bound(&self) -> f64 {
        0.0
    }

    /// Set the activation state to where the excitation holds it at `t` (the cost estimate's
    /// settled state; a model whose activation is not a state has nothing to set).
    fn settle_activation(&self, _t: f64, _y: &mut [f64]) {}

    /// The columns the model adds after the common ones.
    fn columns(&self) -> &'static [ColumnInfo] {
        &[]
    }

    /// The values of [`Muscle::columns`] for a sample, in order.
    fn record(&self, _sample: &MuscleSample, _out: &mut [f64]) {}

    /// Notes on a finished run from its time and tendon-force columns.
    fn notes(&self, _time: &[f64], _tendon_force: &[f64]) -> Vec<Warning> {
        Vec::new()
    }
}

/// Registration: every model the scenario can name. Each arm forwards to its part.
macro_rules! register_muscles {
    ($($variant:ident($part:ty)),* $(,)?) => {
        /// A muscle model from a scenario (enum dispatch over the registered models).
        #[derive(Clone, Debug)]
        pub enum AnyMuscle { $($variant($part)),* }

        impl Muscle for AnyMuscle {
            #[inline] fn state_count(&self) -> usize { match self { $(AnyMuscle::$variant(m) => m.state_count()),* } }
            #[inline] fn architecture(&self) -> Architecture { match self { $(AnyMuscle::$variant(m) => m.architecture()),* } }
            #[inline] fn sample(&mut self, t: f64, y: &[f64], path: Path) -> MuscleSample { match self { $(AnyMuscle::$variant(m) => m.sample(t, y, path)),* } }
            #[inline(always)] fn derivatives(&self, y: &[f64], sample: &MuscleSample, path: Path, dy: &mut [f64]) { match self { $(AnyMuscle::$variant(m) => m.derivatives(y, sample, path, dy)),* } }
            fn clamp_speed(&mut self, t: f64, y: &[f64], length: f64, force: f64) -> f64 { match self { $(AnyMuscle::$variant(m) => m.clamp_speed(t, y, length, force)),* } }
            fn tendon_length_at(&self, force: f64) -> f64 { match self { $(AnyMuscle::$variant(m) => m.tendon_length_at(force)),* } }
            fn force_length(&self, l: f64) -> (f64, f64) { match self { $(AnyMuscle::$variant(m) => m.force_length(l)),* } }
            fn steady_velocity(&mut self, a: f64, l: f64, f: f64) -> f64 { match self { $(AnyMuscle::$variant(m) => m.steady_velocity(a, l, f)),* } }
            fn path_length_at_rest(&self, fiber_length: f64) -> f64 { match self { $(AnyMuscle::$variant(m) => m.path_length_at_rest(fiber_length)),* } }
            fn cos_pennation(&self, fiber_length: f64) -> f64 { match self { $(AnyMuscle::$variant(m) => m.cos_pennation(fiber_length)),* } }
            fn start_at(&self, length: f64, y: &mut [f64]) -> Result<Initialization> { match self { $(AnyMuscle::$variant(m) => m.start_at(length, y)),* } }
            fn start_holding(&self, force: f64, y: &mut [f64]) -> Result<Option<HeldStart>> { match self { $(AnyMuscle::$variant(m) => m.start_holding(force, y)),* } }
            #[inline] fn tendon_energy(&self, sample: &MuscleSample) -> f64 { match self { $(AnyMuscle::$variant(m) => m.tendon_energy(sample)),* } }
            fn breakpoints(&self, t_end: f64) -> Vec<f64> { match self { $(AnyMuscle::$variant(m) => m.breakpoints(t_end)),* } }
            fn default_max_step(&self) -> f64 { match self { $(AnyMuscle::$variant(m) => m.default_max_step()),* } }
            #[inline] fn shortest_path(&self) -> Option<f64> { match self { $(AnyMuscle::$variant(m) => m.shortest_path()),* } }
            #[inline] fn path_too_short(&self, length: f64) -> bool { match self { $(AnyMuscle::$variant(m) => m.path_too_short(length)),* } }
            fn stiffness_bound(&self) -> f64 { match self { $(AnyMuscle::$variant(m) => m.stiffness_bound()),* } }
            fn settle_activation(&self, t: f64, y: &mut [f64]) { match self { $(AnyMuscle::$variant(m) => m.settle_activation(t, y)),* } }
            #[inline] fn columns(&self) -> &'static [ColumnInfo] { match self { $(AnyMuscle::$variant(m) => m.columns()),* } }
            #[inline(always)] fn record(&self, sample: &MuscleSample, out: &mut [f64]) { match self { $(AnyMuscle::$variant(m) => m.record(sample, out)),* } }
            fn notes(&self, time: &[f64], tendon_force: &[f64]) -> Vec<Warning> { match self { $(AnyMuscle::$variant(m) => m.notes(time, tendon_force)),* } }
        }

        /// Every column any registered model adds.
        pub fn all_columns() -> Vec<&'static ColumnInfo> {
            let mut out: Vec<&'static ColumnInfo> = Vec::new();
            $(crate::systems::add_columns(&mut out, <$part>::COLUMNS);)*
            out
        }
    };
}

register_muscles! {
    Course(course::CourseMuscle),
    Millard(millard::MillardMuscle),
    Huxley(huxley::HuxleyMuscle),
}

impl AnyMuscle {
    /// The muscle a scenario's model describes, ready to run to `t_end`.
    pub fn from_model(model: &Model, t_end: f64) -> AnyMuscle {
        match model {
            Model::Course(p) => AnyMuscle::Course(course::CourseMuscle::new(p, t_end)),
            Model::Millard(m) => AnyMuscle::Millard(millard::MillardMuscle::new(m)),
            Model::Huxley(p) => AnyMuscle::Huxley(huxley::HuxleyMuscle::new(p)),
        }
    }
}
