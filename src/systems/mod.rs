//! Systems: what the musculotendon pulls on, one part each, behind the [`System`] interface.
//!
//! A system owns its states (after the muscle's in a run's state vector), gives the path's
//! length l_MT [m] and lengthening speed [m/s] from them, takes the tendon force [N] that acts
//! on it, starts at rest (in static equilibrium where it has one), and adds its own columns
//! and summary figures. It never knows which muscle model pulls: the muscle is one
//! [`Muscle`], asked for its start through that interface.
//!
//! - [`isometric`]: both ends fixed;
//! - [`mass`]: a point mass on the path, horizontal (the assignment's Part 2);
//! - [`suspended`]: a mass hanging under gravity from static equilibrium (the lecture's
//!   x1, x2, x3 system, with x1 the path length and x3 the fiber length);
//! - [`hinge`]: the link segment, a muscle turning a pin joint, lifting and throwing a load;
//! - [`path`]: the musculotendon length prescribed in time (work loops);
//! - [`isotonic`]: an ideal isotonic lever, afterloaded or quick-released.
//!
//! Adding a system: its file here, implementing [`System`], and one line in [`AnySystem`]'s
//! registration below (plus its schema reader's arm in `scenario.rs`).

pub mod hinge;
pub mod isometric;
pub mod isotonic;
pub mod mass;
pub mod path;
pub mod suspended;

use crate::error::Result;
use crate::muscles::{Muscle, MuscleSample, Path};
use crate::output::{ColumnInfo, Initialization, Summary, Warning};
use crate::scenario::{Architecture, System as SystemSpec};

/// How a system drives the musculotendon path at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Drive {
    /// The path's length and lengthening speed are the system's.
    Path(Path),
    /// An ideal force clamp: the tendon force is held at `force` [N] on a path now `length` [m]
    /// long; the muscle says how fast the path must move for that ([`Muscle::clamp_speed`]).
    ForceClamp { length: f64, force: f64 },
}

impl Drive {
    /// The path length [m].
    #[inline]
    pub fn length(&self) -> f64 {
        match *self {
            Drive::Path(p) => p.length,
            Drive::ForceClamp { length, .. } => length,
        }
    }
}

/// How a system started: the path length at t = 0 and how the muscle was started there.
#[derive(Clone, Debug, PartialEq)]
pub struct Start {
    pub path_length: f64,
    pub initialization: Initialization,
    /// Notes about the start (a weight held outside the muscle's active range, ...).
    pub notes: Vec<Warning>,
}

/// The columns of a finished run that a system reads for its summary and notes.
pub struct Finished<'a> {
    pub time: &'a [f64],
    pub tendon_force: &'a [f64],
    /// A column by name, if the run recorded it.
    pub column: &'a dyn Fn(&str) -> Option<&'a [f64]>,
    /// The peak of each of the system's [`System::peaks`] over every step.
    pub peaks: &'a [f64],
    pub peak_tendon_force: f64,
    pub peak_muscle_power: f64,
    pub architecture: Architecture,
}

/// The three columns of an apparatus that takes the musculotendon's work (a prescribed path, a
/// lever): its shortening velocity [m/s], the power delivered [W] and the work so far [J].
#[inline]
pub(crate) fn record_work_delivered(sample: &MuscleSample, work: f64, out: &mut [f64]) {
    let shortening = -sample.path.lengthening_speed;
    out[0] = shortening;
    out[1] = sample.tendon_force * shortening;
    out[2] = work;
}

/// `columns` added to `out`, each once (for the registries' lists of every column).
pub(crate) fn add_columns(out: &mut Vec<&'static ColumnInfo>, columns: &'static [ColumnInfo]) {
    for column in columns {
        if !out.contains(&column) {
            out.push(column);
        }
    }
}

/// A mechanical system driven by one musculotendon.
pub trait System: Clone {
    /// How many states the system owns.
    fn state_count(&self) -> usize;

    /// How the system drives the path at time `t` [s] and its states `y`.
    fn drive(&self, t: f64, y: &[f64]) -> Drive;

    /// Derivatives of the system's states, from the sample (its tendon force [N], and the path
    /// it was taken on).
    fn derivatives(&self, y: &[f64], sample: &MuscleSample, dy: &mut [f64]);

    /// Set the system's states `y` and the muscle's `y_muscle` at t = 0, the system at rest.
    fn start<M: Muscle>(&mut self, muscle: &M, y_muscle: &mut [f64], y: &mut [f64]) -> Result<Start>;

    /// The columns the system adds after the muscle's.
    fn columns(&self) -> &'static [ColumnInfo] {
        &[]
    }

    /// The values of [`System::columns`] at time `t` and states `y` with a muscle sample, in order.
    fn record(&self, _t: f64, _y: &[f64], _sample: &MuscleSample, _out: &mut [f64]) {}

    /// Times in (0, t_end) where the system's drive jumps (a prescribed path's corners): no
    /// step spans them.
    fn breakpoints(&self, _t_end: f64) -> Vec<f64> {
        Vec::new()
    }

    /// A switch of the system (a load let go, a lever released) pending at (t, y) with the
    /// muscle's sample there: a function that crosses from negative to ≥ 0 where it happens.
    /// `None` when none is pending.
    fn event(&self, _t: f64, _y: &[f64], _sample: &MuscleSample) -> Option<f64> {
        None
    }

    /// Make the switch at time `t` and states `y` (which it may change), with the muscle and
    /// its sample there; `muscle_work` [J] is the muscle's work so far.
    fn apply_event<M: Muscle>(&mut self, _t: f64, _y: &mut [f64], _muscle: &M, _sample: &MuscleSample, _muscle_work: f64) {}

    /// The columns whose sum is the energy the system holds or has taken (relative to the
    /// start), for the energy balance muscle work = Δ tendon energy + that sum; `None` when
    /// the system does not close the balance (an ideal lever that takes work in jumps).
    fn energy_columns(&self) -> Option<&'static [&'static str]> {
        Some(&["kinetic_energy", "potential_energy"])
    }

    /// Whether the states have left the system's range (a joint limit): the run stops there.
    fn at_limit(&self, _y: &[f64]) -> bool {
        false
    }

    /// Columns whose peaks over every step (not only the output rows) the summary reports.
    fn peaks(&self) -> &'static [&'static str] {
        &[]
    }

    /// The system's summary figures and notes on a finished run.
    fn summarize(&self, _run: &Finished, _summary: &mut Summary) {}

    /// Whether `summarize` reads whole columns, not only peaks and last values (a summary-only
    /// run then records them all).
    fn summary_needs_rows(&self) -> bool {
        false
    }
}

/// Registration: every system the scenario can name. Each arm forwards to its part.
macro_rules! register_systems {
    ($($variant:ident($part:ty)),* $(,)?) => {
        /// A system from a scenario (enum dispatch over the registered systems).
        #[derive(Clone, Debug)]
        pub enum AnySystem { $($variant($part)),* }

        impl System for AnySystem {
            #[inline] fn state_count(&self) -> usize { match self { $(AnySystem::$variant(s) => s.state_count()),* } }
            #[inline(always)] fn drive(&self, t: f64, y: &[f64]) -> Drive { match self { $(AnySystem::$variant(s) => s.drive(t, y)),* } }
            #[inline(always)] fn derivatives(&self, y: &[f64], sample: &MuscleSample, dy: &mut [f64]) { match self { $(AnySystem::$variant(s) => s.derivatives(y, sample, dy)),* } }
            fn start<M: Muscle>(&mut self, muscle: &M, y_muscle: &mut [f64], y: &mut [f64]) -> Result<Start> { match self { $(AnySystem::$variant(s) => s.start(muscle, y_muscle, y)),* } }
            #[inline] fn columns(&self) -> &'static [ColumnInfo] { match self { $(AnySystem::$variant(s) => s.columns()),* } }
            #[inline(always)] fn record(&self, t: f64, y: &[f64], sample: &MuscleSample, out: &mut [f64]) { match self { $(AnySystem::$variant(s) => s.record(t, y, sample, out)),* } }
            fn breakpoints(&self, t_end: f64) -> Vec<f64> { match self { $(AnySystem::$variant(s) => s.breakpoints(t_end)),* } }
            #[inline] fn event(&self, t: f64, y: &[f64], sample: &MuscleSample) -> Option<f64> { match self { $(AnySystem::$variant(s) => s.event(t, y, sample)),* } }
            fn apply_event<M: Muscle>(&mut self, t: f64, y: &mut [f64], muscle: &M, sample: &MuscleSample, muscle_work: f64) { match self { $(AnySystem::$variant(s) => s.apply_event(t, y, muscle, sample, muscle_work)),* } }
            fn energy_columns(&self) -> Option<&'static [&'static str]> { match self { $(AnySystem::$variant(s) => s.energy_columns()),* } }
            #[inline] fn at_limit(&self, y: &[f64]) -> bool { match self { $(AnySystem::$variant(s) => s.at_limit(y)),* } }
            #[inline] fn peaks(&self) -> &'static [&'static str] { match self { $(AnySystem::$variant(s) => s.peaks()),* } }
            fn summarize(&self, run: &Finished, summary: &mut Summary) { match self { $(AnySystem::$variant(s) => s.summarize(run, summary)),* } }
            fn summary_needs_rows(&self) -> bool { match self { $(AnySystem::$variant(s) => s.summary_needs_rows()),* } }
        }

        /// Every column any registered system adds.
        pub fn all_columns() -> Vec<&'static ColumnInfo> {
            let mut out: Vec<&'static ColumnInfo> = Vec::new();
            $(add_columns(&mut out, <$part>::COLUMNS);)*
            out
        }
    };
}

register_systems! {
    Isometric(isometric::Isometric),
    Mass(mass::Mass),
    Suspended(suspended::Suspended),
    Hinge(hinge::Hinge),
    Path(path::PrescribedPath),
    Isotonic(isotonic::Isotonic),
}

impl AnySystem {
    /// The system a scenario describes, for a muscle of this architecture.
    pub fn from_spec(spec: &SystemSpec, architecture: Architecture) -> AnySystem {
        let rest = architecture.optimal_length + architecture.tendon_slack_length;
        match spec.clone() {
            SystemSpec::Isometric { musculotendon_length } => AnySystem::Isometric(isometric::Isometric { length: musculotendon_length.unwrap_or(rest) }),
            SystemSpec::Mass { mass, initial_musculotendon_length } => AnySystem::Mass(mass::Mass::horizontal(mass, initial_musculotendon_length.unwrap_or(rest))),
            SystemSpec::Suspended { mass, gravity } => AnySystem::Suspended(suspended::Suspended::new(mass, gravity, rest)),
            SystemSpec::Hinge(spec) => AnySystem::Hinge(hinge::Hinge::new(spec)),
            SystemSpec::Path { length } => AnySystem::Path(path::PrescribedPath { length }),
            SystemSpec::Isotonic(spec) => AnySystem::Isotonic(isotonic::Isotonic::new(spec, rest)),
        }
    }
}
