//! # hillsim: Hill-type muscle simulation
//!
//! A pure Rust core: muscle models and mechanical systems, each one part behind one interface
//! ([`muscles::Muscle`], [`systems::System`]), composed by the run ([`run`]) and driven by a
//! JSON [`Scenario`]. The same core runs natively (the `hillsim` CLI), and in the browser
//! through the thin binding layer in `wasm.rs`. See ARCHITECTURE.md for the map.
//!
//! ## Models
//! **Course model** ([`muscles::course`], the BME 355 assignment): activation
//! τ·dα/dt = u − α (α(t) = 1 − e^(−t/τ) for the assignment's step); active force-length by
//! linear interpolation through (0.5, 0), (0.7, 0.8), (0.8, 1), (1, 1), (1.5, 0); Hill's
//! equation v = b(α·fL(L) − F)/(F + a) with a = 0.25 F0max, b = 2 Lo/s; a linear tendon
//! F_T = K_SE·ΔL_T that carries no force when slack; no passive element, no pennation.
//! Each forward-Euler step of Δt follows the assignment's algorithm, in this order:
//! 1. tendon force from the tendon stretch, F_T = K_SE·(L_MT − L_M − L_slack), zero if slack;
//! 2. muscle force = tendon force;
//! 3. shortening velocity from Hill's equation with the isometric force α(t)·fL(L_M/Lo);
//! 4. the system's accelerations under the tendon force (a mass: F_T/m, minus gravity);
//! 5. integrate: L_M(t+Δt) = L_M − v·Δt, and the system's states likewise.
//!
//! The lecture's force-state form dp/dt = K[dL/dt + b(p0 − p)/(p + a)] is the same physics
//! (`force_state: true`), integrating force instead of length.
//!
//! **Millard 2013** ([`muscles::millard`]), as OpenSim 4.6's `Millard2012EquilibriumMuscle`:
//! quintic-Bézier curves ([`curves::millard`]), equilibrium
//! F0(a·fL·fV + fPE + β·ṽ)·cos φ = F0·fT, with a damped (bracketed Newton), undamped
//! (inverse force-velocity) or rigid tendon, fixed-width pennation, first-order activation.
//!
//! ## Systems
//! Isometric, a horizontal mass, a suspended mass, and the link segment (a pin joint turned by
//! the muscle, which can throw its load): see [`systems`].
//!
//! ## Units and signs
//! | quantity | unit |
//! |---|---|
//! | length | m |
//! | time | s |
//! | force | N |
//! | mass | kg |
//! | angle | rad |
//! | `norm_` lengths, velocities, forces, powers | Lo, Lo/s, F0max, F0max·Lo/s |
//!
//! Muscle velocity is **positive when shortening** everywhere in hillsim's outputs (the
//! assignment's sign). OpenSim's curves take velocity positive when lengthening; the
//! conversion happens inside [`muscles::millard::musculotendon`] only.
//!
//! ## Modules
//! - [`muscles`]: the muscle interface; the course model and Millard
//! - [`systems`]: the system interface; isometric, mass, suspended, hinge
//! - [`run`]: the composition as an ODE, the drivers, recorder, summary and stability watch
//! - [`curves`]: course and Millard curves (value, derivative, integral)
//! - [`activation`]: the course's and OpenSim's activation dynamics, excitation patterns
//! - [`integrate`]: Euler, RK4, adaptive Dormand–Prince 5(4) with dense output
//! - [`scenario`]: the JSON schema, presets, validation and `--set` overrides; [`schema`]: the
//!   strict field reader, which also describes the schema (`schemaInfo()`)
//! - [`osim`]: OpenSim model files (.osim): their muscles, a Millard muscle as a model
//! - [`output`]: columns, warnings, stop reasons and the run summary; [`sto`]: a run as an
//!   OpenSim Storage (.sto) file
//! - [`sweep`]: one scenario re-run over many values of a field
//! - [`math`]: `exp` with the same bits natively and in wasm
//! - `wasm` (feature `wasm`): the JS binding, the only code that knows about wasm-bindgen

pub mod activation;
pub mod curves;
pub mod error;
pub mod experiments;
pub mod integrate;
pub mod math;
pub mod muscles;
pub mod osim;
pub mod output;
pub mod run;
pub mod scenario;
pub mod schema;
pub mod sto;
pub mod map;
pub mod sweep;
pub mod systems;

#[cfg(feature = "wasm")]
pub mod wasm;

pub use error::{Error, Result};
pub use output::{Run, StopReason, Summary};
pub use scenario::Scenario;

/// Read, validate and run a scenario given as JSON text.
pub fn simulate_json(text: &str) -> Result<Run> {
    run::simulate(&Scenario::from_json(text)?)
}

/// Run a validated scenario.
// never inlined: every JS export calls it, and one copy keeps the wasm small
#[inline(never)]
pub fn simulate(scenario: &Scenario) -> Result<Run> {
    run::simulate(scenario)
}

/// Run a validated scenario and keep only its summary: no columns are recorded, and the
/// summary equals `simulate`'s (bit for bit).
#[inline(never)]
pub fn summarize(scenario: &Scenario) -> Result<Summary> {
    run::summarize(scenario)
}
