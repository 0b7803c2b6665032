//! The course assignment's Hill model.
//!
//! - activation: τ·dα/dt = u − α, in closed form (α(t) = 1 − e^(−t/τ) for the assignment's
//!   step to full excitation at t = 0; see [`CourseActivation`]);
//! - active force-length fL: linear through (0.5, 0), (0.7, 0.8), (0.8, 1), (1, 1), (1.5, 0)
//!   in Lo and F0max;
//! - Hill's equation v = b(α·fL·F0max − F)/(F + a·F0max) [Lo/s, shortening positive];
//! - tendon F_T = K_SE·ΔL_T [N], no force when slack; no passive element, no pennation.
//!
//! Each step follows the assignment: tendon force from the stretch, muscle force = tendon
//! force, the shortening velocity from Hill's equation, then L(t + Δt) = L − v·Δt. The
//! lecture's force state dp/dt = K[dL_MT/dt + v] (`force_state`) integrates the force instead.

use super::{HeldStart, Muscle, MuscleSample, Path};
use crate::activation::{CourseActivation, Excitation};
use crate::curves::course;
use crate::error::Result;
use crate::math::larger;
use crate::output::Initialization;
use crate::scenario::Architecture;
use crate::schema::{ObjectReader, Range};
use serde::Serialize;

/// The course model's parameters (SI).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CourseParams {
    /// Maximum isometric force F0max [N] (20).
    pub max_isometric_force: f64,
    /// Optimal muscle length Lo [m] (0.2).
    pub optimal_length: f64,
    /// Tendon slack length [m] (0.1). Not given by the assignment; it only offsets `tendon_length`.
    pub tendon_slack_length: f64,
    /// Series-elastic stiffness K_SE [N/m] (500).
    pub k_se: f64,
    /// Hill's constant a [F0max] (0.25).
    pub hill_a: f64,
    /// Hill's constant b [Lo/s] (2).
    pub hill_b: f64,
    /// Activation time constant τ [s] (0.02).
    pub tau: f64,
    /// Integrate force instead of length: the lecture's dp/dt = K[dL/dt + v_Hill] (false).
    pub force_state: bool,
    /// Excitation u(t) (the assignment's step to 1 at t = 0).
    pub excitation: Excitation,
}

impl Default for CourseParams {
    fn default() -> Self {
        CourseParams {
            max_isometric_force: 20.0,
            optimal_length: 0.2,
            tendon_slack_length: 0.1,
            k_se: 500.0,
            hill_a: 0.25,
            hill_b: 2.0,
            tau: 0.02,
            force_state: false,
            excitation: Excitation::default(),
        }
    }
}

impl CourseParams {
    /// Read the model's fields (after its `type`), with their defaults, units and ranges.
    pub fn read(reader: &mut ObjectReader) -> Result<CourseParams> {
        let d = CourseParams::default();
        Ok(CourseParams {
            max_isometric_force: reader.number("max_isometric_force", d.max_isometric_force, "N", Range::closed(1e-3, 1e6))?,
            optimal_length: reader.number("optimal_length", d.optimal_length, "m", Range::closed(1e-4, 10.0))?,
            tendon_slack_length: reader.number("tendon_slack_length", d.tendon_slack_length, "m", Range::closed(0.0, 10.0))?,
            k_se: reader.number("k_se", d.k_se, "N/m", Range::above(0.0, 1e9))?,
            hill_a: reader.number("hill_a", d.hill_a, "× F0max", Range::closed(1e-3, 10.0))?,
            hill_b: reader.number("hill_b", d.hill_b, "Lo/s", Range::closed(1e-3, 1e3))?,
            tau: reader.number("tau", d.tau, "s", Range::closed(1e-5, 10.0))?,
            force_state: reader.boolean("force_state", d.force_state)?,
            excitation: Excitation::read_optional(reader)?,
        })
    }

    /// |∂v/∂L|·K at its largest, when the tendon is just taut at full activation [1/s]:
    /// K·Lo·b·(1 + a)/(F0max·a²).
    fn stiffest_rate(&self) -> f64 {
        self.k_se * self.optimal_length * self.hill_b * (1.0 + self.hill_a) / (self.max_isometric_force * self.hill_a * self.hill_a)
    }
}

/// The course model ready to run: its parameters and activation in closed form.
/// One state: the muscle length [m], or with `force_state` the tendon force [N].
#[derive(Clone, Debug)]
pub struct CourseMuscle {
    pub params: CourseParams,
    activation: CourseActivation,
}

impl CourseMuscle {
    /// The model has no columns of its own.
    pub const COLUMNS: &'static [crate::output::ColumnInfo] = &[];

    pub fn new(params: &CourseParams, t_end: f64) -> CourseMuscle {
        CourseMuscle { activation: CourseActivation::new(&params.excitation, params.tau, t_end), params: params.clone() }
    }
}

impl Muscle for CourseMuscle {
    fn state_count(&self) -> usize {
        1
    }

    fn architecture(&self) -> Architecture {
        let p = &self.params;
        Architecture { optimal_length: p.optimal_length, tendon_slack_length: p.tendon_slack_length, max_isometric_force: p.max_isometric_force }
    }

    #[inline]
    fn sample(&mut self, t: f64, y: &[f64], path: Path) -> MuscleSample {
        let p = &self.params;
        let alpha = self.activation.at(t);
        let (state, l_mt) = (y[0], path.length);
        // 1. the tendon force from the stretch (or the state is the force)
        let (muscle_length, tendon_force) = if p.force_state {
            let force = larger(0.0, state);
            (l_mt - p.tendon_slack_length - force / p.k_se, force)
        } else {
            // ΔL_T = ΔL_MT − ΔL_M from the slack configuration (L_M = Lo), exactly 0 at the start
            let stretch = (l_mt - (p.optimal_length + p.tendon_slack_length)) - (state - p.optimal_length);
            (state, p.k_se * larger(0.0, stretch))
        };
        // 2. muscle force = tendon force; 3. Hill's equation with the isometric force α·fL
        let muscle_force = tendon_force;
        let fl = course::active_force_length(muscle_length / p.optimal_length);
        let norm_force = muscle_force / p.max_isometric_force;
        let norm_velocity = course::hill_shortening_velocity(alpha * fl, norm_force, p.hill_a, p.hill_b);
        let velocity = norm_velocity * p.optimal_length;
        MuscleSample {
            excitation: p.excitation.at(t),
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
            path,
            model_values: [0.0; 3],
        }
    }

    /// The tendon's length holds its force: the path moves as the muscle does.
    fn clamp_speed(&mut self, t: f64, y: &[f64], length: f64, _force: f64) -> f64 {
        -self.sample(t, y, Path { length, lengthening_speed: 0.0 }).muscle_velocity
    }

    fn force_length(&self, norm_fiber_length: f64) -> (f64, f64) {
        (course::active_force_length(norm_fiber_length), 0.0)
    }

    fn steady_velocity(&mut self, activation: f64, norm_fiber_length: f64, norm_force: f64) -> f64 {
        let p = &self.params;
        course::hill_shortening_velocity(activation * course::active_force_length(norm_fiber_length), norm_force, p.hill_a, p.hill_b)
    }

    fn path_length_at_rest(&self, fiber_length: f64) -> f64 {
        fiber_length + self.params.tendon_slack_length
    }

    fn tendon_length_at(&self, force: f64) -> f64 {
        self.params.tendon_slack_length + larger(0.0, force) / self.params.k_se
    }

    #[inline(always)]
    fn derivatives(&self, y: &[f64], sample: &MuscleSample, path: Path, dy: &mut [f64]) {
        let p = &self.params;
        dy[0] = if p.force_state {
            // lecture: dp/dt = K [dL_MT/dt + v_shortening]; a slack tendon stays slack
            let rate = p.k_se * (path.lengthening_speed + sample.muscle_velocity);
            if y[0] <= 0.0 && rate < 0.0 { 0.0 } else { rate }
        } else {
            // assignment: L(t + Δt) = L − v Δt
            -sample.muscle_velocity
        };
    }

    /// Muscle at Lo, the tendon taking up the rest of the path (slack if the path is short).
    fn start_at(&self, length: f64, y: &mut [f64]) -> Result<Initialization> {
        let p = &self.params;
        y[0] = if p.force_state { p.k_se * (length - p.optimal_length - p.tendon_slack_length).max(0.0) } else { p.optimal_length };
        Ok(Initialization::Given)
    }

    /// At zero activation the course muscle holds nothing: the load starts at rest with the
    /// tendon slack and is released at t = 0.
    fn start_holding(&self, _force: f64, _y: &mut [f64]) -> Result<Option<HeldStart>> {
        Ok(None)
    }

    #[inline]
    fn tendon_energy(&self, sample: &MuscleSample) -> f64 {
        // F = K·ΔL, so the stored energy is F²/(2K), exactly 0 when slack
        sample.tendon_force * sample.tendon_force / (2.0 * self.params.k_se)
    }

    fn breakpoints(&self, t_end: f64) -> Vec<f64> {
        self.params.excitation.breakpoints(t_end)
    }

    /// Activation is not a state: no limit.
    fn default_max_step(&self) -> f64 {
        f64::INFINITY
    }

    fn stiffness_bound(&self) -> f64 {
        self.params.stiffest_rate()
    }

    fn notes(&self, time: &[f64], tendon_force: &[f64]) -> Vec<crate::output::Warning> {
        use crate::schema::{format_number, round_to_digits};
        let slack = self.params.force_state.then(|| time_it_went_slack(time, tendon_force)).flatten();
        slack
            .map(|t| crate::output::Warning {
                code: crate::output::WarningCode::SlackTendon,
                message: format!(
                    "the tendon went slack at t = {} s: the force-state formulation cannot represent a slack tendon (its muscle length then follows the path); use the length state (model.force_state = false)",
                    format_number(round_to_digits(t, 6))
                ),
            })
            .into_iter()
            .collect()
    }
}

/// The first time the tendon force returns to zero after it was positive.
fn time_it_went_slack(time: &[f64], tendon_force: &[f64]) -> Option<f64> {
    let loaded = tendon_force.iter().position(|&f| f > 0.0)?;
    let slack = tendon_force[loaded..].iter().position(|&f| f <= 0.0)?;
    time.get(loaded + slack).copied()
}
