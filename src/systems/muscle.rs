//! The muscle side of a system: the course model or Millard, with their states.
//!
//! Each model owns the first states of the system's state vector:
//! - course, length state: [muscle length]; force state: [tendon force];
//! - Millard elastic: [activation, fiber length]; Millard rigid: [activation].

use crate::activation::{course_activation, Excitation};
use crate::curves::bezier::AffineWarmStart;
use crate::curves::course;
use crate::math::larger;
use crate::musculotendon::Millard;
use crate::scenario::CourseParams;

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
    pub iterations: u32,
    pub clamped: bool,
}

/// A model ready to run.
#[derive(Clone, Debug)]
pub enum MuscleModel {
    Course(CourseParams),
    Millard { muscle: Box<Millard>, excitation: Excitation },
}

impl MuscleModel {
    /// How many leading states the muscle owns.
    pub fn state_count(&self) -> usize {
        match self {
            MuscleModel::Course(_) => 1,
            MuscleModel::Millard { muscle, .. } => if muscle.is_rigid() { 1 } else { 2 },
        }
    }

    /// The adaptive integrator's largest step when a scenario leaves `max_step` null [s].
    ///
    /// Millard: the activation time constant at full activation (20 ms with OpenSim's τ_act).
    /// As the activation settles the error controller alone lets the step grow until h·|λ|
    /// nears Dormand–Prince's stability limit (≈ 3.3), where its error estimate turns erratic
    /// and a step can be 30× less accurate than asked (measured on the isometric rigid-tendon
    /// run, a → 1 after 0.27 s); held at h·|λ| ≤ 1 the estimate stays reliable. The course
    /// model's activation is not a state: no limit.
    pub fn default_max_step(&self) -> f64 {
        match self {
            MuscleModel::Course(_) => f64::INFINITY,
            MuscleModel::Millard { muscle, .. } => muscle.activation.time_constant_at_full_activation(),
        }
    }

    pub fn optimal_length(&self) -> f64 {
        match self {
            MuscleModel::Course(p) => p.optimal_length,
            MuscleModel::Millard { muscle, .. } => muscle.params.optimal_fiber_length,
        }
    }

    pub fn max_isometric_force(&self) -> f64 {
        match self {
            MuscleModel::Course(p) => p.max_isometric_force,
            MuscleModel::Millard { muscle, .. } => muscle.params.max_isometric_force,
        }
    }

    /// Evaluate at time `t`, muscle states `y`, musculotendon length `l_mt` and its
    /// lengthening speed `v_mt` [m/s]. `warm` carries the damped Millard velocity solve from one
    /// evaluation to the next.
    #[inline]
    pub fn sample(&self, t: f64, y: &[f64], l_mt: f64, v_mt: f64, warm: &mut AffineWarmStart) -> MuscleSample {
        match self {
            MuscleModel::Course(p) => course_sample(p, t, y[0], l_mt),
            MuscleModel::Millard { muscle, excitation } => {
                let (activation, fiber_length) = (y[0], if muscle.is_rigid() { 0.0 } else { y[1] });
                let out = muscle.evaluate(activation, fiber_length, l_mt, v_mt, warm);
                // cos φ from the geometry (square roots only), not cos(acos(·)): exact the same
                // on every platform, where libm's cos and acos may round differently
                let cos_phi = muscle.cos_pennation(out.fiber_length);
                MuscleSample {
                    excitation: excitation.at(t),
                    activation: out.activation,
                    muscle_force: out.fiber_force,
                    tendon_force: out.tendon_force,
                    muscle_length: out.fiber_length,
                    tendon_length: out.tendon_length,
                    muscle_velocity: out.fiber_shortening_velocity,
                    muscle_velocity_along_tendon: out.fiber_shortening_velocity / larger(1e-9, cos_phi),
                    active_force: out.active_fiber_force,
                    pennation_angle: out.pennation_angle,
                    active_force_length_multiplier: out.active_force_length_multiplier,
                    force_velocity_multiplier: out.force_velocity_multiplier,
                    passive_force_multiplier: out.passive_force_multiplier,
                    residual: out.residual,
                    iterations: out.iterations,
                    clamped: out.clamped,
                }
            }
        }
    }

    /// Derivatives of the muscle states, from a sample at time `_t` (which holds what depends on it).
    #[inline]
    pub fn derivatives(&self, _t: f64, y: &[f64], sample: &MuscleSample, v_mt: f64, dy: &mut [f64]) {
        match self {
            MuscleModel::Course(p) => {
                if p.force_state {
                    // lecture: dp/dt = K [dL_MT/dt + v_shortening]; a slack tendon stays slack
                    let rate = p.k_se * (v_mt + sample.muscle_velocity);
                    dy[0] = if y[0] <= 0.0 && rate < 0.0 { 0.0 } else { rate };
                } else {
                    // assignment: L(t + Δt) = L − v Δt
                    dy[0] = -sample.muscle_velocity;
                }
            }
            MuscleModel::Millard { muscle, .. } => {
                // (the sample holds the excitation at t already)
                dy[0] = muscle.activation.derivative(y[0], sample.excitation);
                if !muscle.is_rigid() {
                    dy[1] = -sample.muscle_velocity;
                }
            }
        }
    }
}

/// The course model, following the assignment's algorithm:
/// 1. tendon force from tendon stretch, F_T = K_SE·ΔL_T (zero when slack);
/// 2. muscle force = tendon force (no pennation, massless muscle);
/// 3. shortening velocity from Hill's equation with isometric force α(t)·fL(L);
///
/// the caller then integrates L(t + Δt) = L − v·Δt.
#[inline]
fn course_sample(p: &CourseParams, t: f64, state: f64, l_mt: f64) -> MuscleSample {
    let alpha = course_activation(t, p.tau);
    // the state is either the muscle length or the tendon force
    let (muscle_length, tendon_force) = if p.force_state {
        let force = larger(0.0, state);
        (l_mt - p.tendon_slack_length - force / p.k_se, force)
    } else {
        // ΔL_T = ΔL_MT − ΔL_M from the slack configuration (L_M = Lo), exactly 0 at the start
        let stretch = (l_mt - (p.optimal_length + p.tendon_slack_length)) - (state - p.optimal_length);
        (state, p.k_se * larger(0.0, stretch))
    };
    let muscle_force = tendon_force;
    let fl = course::active_force_length(muscle_length / p.optimal_length);
    let norm_force = muscle_force / p.max_isometric_force;
    let norm_velocity = course::hill_shortening_velocity(alpha * fl, norm_force, p.hill_a, p.hill_b);
    let velocity = norm_velocity * p.optimal_length;
    MuscleSample {
        excitation: 1.0,
        activation: alpha,
        muscle_force,
        tendon_force,
        muscle_length,
        tendon_length: l_mt - muscle_length,
        muscle_velocity: velocity,
        muscle_velocity_along_tendon: velocity,
        active_force: muscle_force,
        pennation_angle: 0.0,
        active_force_length_multiplier: fl,
        force_velocity_multiplier: if alpha * fl > 0.0 { norm_force / (alpha * fl) } else { 0.0 },
        passive_force_multiplier: 0.0,
        residual: 0.0,
        iterations: 0,
        clamped: false,
    }
}
