//! Millard 2013 (OpenSim 4.6's `Millard2012EquilibriumMuscle`) as a [`Muscle`].
//!
//! States: [activation, fiber length [m]] with an elastic tendon, [activation] with a rigid
//! one. Equilibrium F0·(a·fL(l̃)·fV(ṽ) + fPE(l̃) + β·ṽ)·cos φ = F0·fT(l̃T) gives the fiber
//! velocity (see [`musculotendon`]); activation follows da/dt = (u − a)/τ(u, a).

pub mod musculotendon;

use super::{BeyondActiveRange, HeldStart, Muscle, MuscleSample, Path};
use crate::activation::Excitation;
use crate::curves::bezier::AffineWarmStart;
use crate::error::{Error, Result};
use crate::math::larger;
use crate::output::{ColumnInfo, Initialization};
use crate::scenario::Architecture;
use crate::schema::{format_number, ObjectReader, Range};
use musculotendon::{Equilibrium, EquilibriumStatus, Millard, MillardParams};
use serde::Serialize;

/// The Millard 2013 model with its activation start and excitation pattern.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MillardModel {
    #[serde(flatten)]
    pub params: MillardParams,
    /// Activation at t = 0 [-] (0.01); the fiber starts in equilibrium at this activation.
    pub initial_activation: f64,
    /// Excitation u(t) (a step to 1 at t = 0).
    pub excitation: Excitation,
}

impl MillardModel {
    /// Read the model's fields (after its `type`), with their defaults, units and ranges.
    pub fn read(reader: &mut ObjectReader) -> Result<MillardModel> {
        let d = MillardParams::default();
        let params = MillardParams {
            max_isometric_force: reader.number("max_isometric_force", d.max_isometric_force, "N", Range::closed(1e-3, 1e6))?,
            optimal_fiber_length: reader.number("optimal_fiber_length", d.optimal_fiber_length, "m", Range::closed(1e-4, 10.0))?,
            tendon_slack_length: reader.number("tendon_slack_length", d.tendon_slack_length, "m", Range::closed(1e-4, 10.0))?,
            pennation_angle_at_optimal: reader.number("pennation_angle_at_optimal", d.pennation_angle_at_optimal, "rad", Range::below(0.0, musculotendon::MAXIMUM_PENNATION_ANGLE))?,
            max_contraction_velocity: reader.number("max_contraction_velocity", d.max_contraction_velocity, "optimal lengths/s", Range::closed(0.1, 1e3))?,
            fiber_damping: reader.number("fiber_damping", d.fiber_damping, "", Range::closed(0.0, 10.0))?,
            rigid_tendon: reader.boolean("rigid_tendon", d.rigid_tendon)?,
            tau_act: reader.number("tau_act", d.tau_act, "s", Range::closed(1e-4, 10.0))?,
            tau_deact: reader.number("tau_deact", d.tau_deact, "s", Range::closed(1e-4, 10.0))?,
            minimum_activation: reader.number("minimum_activation", d.minimum_activation, "", Range::below(0.0, 1.0))?,
            tendon_strain_at_one_norm_force: reader.number("tendon_strain_at_one_norm_force", d.tendon_strain_at_one_norm_force, "", Range::closed(1e-3, 1.0))?,
            max_eccentric_force_multiplier: reader.number("max_eccentric_force_multiplier", d.max_eccentric_force_multiplier, "", Range::closed(1.05, 3.0))?,
        };
        // the undamped elastic model divides by activation: it needs a positive floor
        if params.fiber_damping < musculotendon::MIN_DAMPING && !params.rigid_tendon && params.minimum_activation < 0.01 {
            return Err(reader.error(
                "minimum_activation",
                params.minimum_activation,
                "",
                "must be at least 0.01 when fiber_damping is 0 and the tendon is elastic (the undamped model is singular at zero activation)".into(),
            ));
        }
        let initial_activation = reader.number("initial_activation", 0.01, "", Range::closed(0.0, 1.0))?;
        if initial_activation < params.minimum_activation {
            return Err(reader.error("initial_activation", initial_activation, "", format!("must be in [minimum_activation = {}, 1]", format_number(params.minimum_activation))));
        }
        let excitation = Excitation::read_optional(reader)?;
        Ok(MillardModel { params, initial_activation, excitation })
    }
}

/// Millard ready to run: the musculotendon, its excitation, and where the last damped velocity
/// solve ended (the next one starts there).
#[derive(Clone, Debug)]
pub struct MillardMuscle {
    pub muscle: Millard,
    pub excitation: Excitation,
    pub initial_activation: f64,
    warm: AffineWarmStart,
}

impl MillardMuscle {
    /// The columns Millard adds after the common ones.
    pub const COLUMNS: &'static [ColumnInfo] = &[
        ColumnInfo { name: "passive_force_multiplier", unit: "-", description: "passive fiber force multiplier fPE (Millard)" },
        ColumnInfo { name: "pennation_angle", unit: "rad", description: "pennation angle (Millard)" },
    ];

    pub fn new(model: &MillardModel) -> MillardMuscle {
        MillardMuscle { muscle: Millard::new(model.params), excitation: model.excitation.clone(), initial_activation: model.initial_activation, warm: AffineWarmStart::default() }
    }

    fn check(&self, eq: Equilibrium, what: impl FnOnce() -> String) -> Result<Equilibrium> {
        if eq.status == EquilibriumStatus::Failed {
            return Err(Error::Numerical { message: format!("{}: residual {:.3e} N", what(), eq.residual) });
        }
        Ok(eq)
    }

    /// Start from an equilibrium: the activation, and the fiber length with an elastic tendon.
    fn start_from(&self, eq: &Equilibrium, y: &mut [f64]) {
        y[0] = self.initial_activation;
        if !self.muscle.is_rigid() {
            y[1] = eq.fiber_length;
        }
    }

    /// Where a held weight stretches the fiber past the end of the active force-length curve:
    /// how far, and the largest force the muscle holds within its active range at the initial
    /// activation. (Then only the passive fiber holds the weight.)
    fn beyond_active_range(&self, eq: &Equilibrium) -> Option<BeyondActiveRange> {
        let m = &self.muscle;
        let p = &m.params;
        let end = m.curves.active_force_length.domain().1;
        let longest = end * p.optimal_fiber_length;
        if eq.fiber_length <= longest {
            return None;
        }
        let a = m.activation.clamp(self.initial_activation);
        // the largest force held statically by fibers between the clamp and the longest length
        let samples = 400;
        let capacity = (0..=samples)
            .map(|i| {
                let lf = m.min_fiber_length + (longest - m.min_fiber_length) * i as f64 / samples as f64;
                let norm = lf / p.optimal_fiber_length;
                p.max_isometric_force * (a * m.curves.active_force_length.value(norm) + m.curves.fiber_force_length.value(norm)) * m.cos_pennation(lf)
            })
            .fold(0.0, f64::max);
        Some(BeyondActiveRange { norm_fiber_length: eq.fiber_length / p.optimal_fiber_length, curve_end: end, capacity, activation: self.initial_activation })
    }
}

impl Muscle for MillardMuscle {
    fn state_count(&self) -> usize {
        if self.muscle.is_rigid() { 1 } else { 2 }
    }

    fn architecture(&self) -> Architecture {
        let p = &self.muscle.params;
        Architecture { optimal_length: p.optimal_fiber_length, tendon_slack_length: p.tendon_slack_length, max_isometric_force: p.max_isometric_force }
    }

    #[inline]
    fn sample(&mut self, t: f64, y: &[f64], path: Path) -> MuscleSample {
        let muscle = &self.muscle;
        let (activation, fiber_length) = (y[0], if muscle.is_rigid() { 0.0 } else { y[1] });
        let out = muscle.evaluate(activation, fiber_length, path.length, path.lengthening_speed, &mut self.warm);
        // cos φ from the geometry (square roots only), not cos(acos(·)): exact the same
        // on every platform, where libm's cos and acos may round differently
        let cos_phi = muscle.cos_pennation(out.fiber_length);
        MuscleSample {
            excitation: self.excitation.at(t),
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
            path,
        }
    }

    fn clamp_speed(&mut self, t: f64, y: &[f64], length: f64, force: f64) -> f64 {
        if self.muscle.is_rigid() {
            return self.muscle.rigid_speed_at_force(y[0], length, force, &mut self.warm);
        }
        // the tendon's length holds its force: the path moves as the fiber does along it
        -self.sample(t, y, Path { length, lengthening_speed: 0.0 }).muscle_velocity_along_tendon
    }

    fn tendon_length_at(&self, force: f64) -> f64 {
        self.muscle.tendon_length_at_force(force)
    }

    #[inline]
    fn derivatives(&self, y: &[f64], sample: &MuscleSample, _path: Path, dy: &mut [f64]) {
        // (the sample holds the excitation at t already)
        dy[0] = self.muscle.activation.derivative(y[0], sample.excitation);
        if !self.muscle.is_rigid() {
            dy[1] = -sample.muscle_velocity;
        }
    }

    fn start_at(&self, length: f64, y: &mut [f64]) -> Result<Initialization> {
        let eq = self.check(self.muscle.static_equilibrium(self.initial_activation, length), || format!("no fiber equilibrium at musculotendon length {length} m"))?;
        self.start_from(&eq, y);
        Ok(Initialization::Equilibrium(eq))
    }

    fn start_holding(&self, force: f64, y: &mut [f64]) -> Result<Option<HeldStart>> {
        // (a failed solve is the system's to word: it knows what the weight is)
        let eq = self.muscle.hanging_equilibrium(self.initial_activation, force);
        self.start_from(&eq, y);
        let beyond_active_range = self.beyond_active_range(&eq);
        Ok(Some(HeldStart { path_length: eq.musculotendon_length, initialization: Initialization::Equilibrium(eq), beyond_active_range }))
    }

    #[inline]
    fn tendon_energy(&self, sample: &MuscleSample) -> f64 {
        if self.muscle.is_rigid() { 0.0 } else { self.muscle.tendon_energy(sample.tendon_length) }
    }

    fn breakpoints(&self, t_end: f64) -> Vec<f64> {
        self.excitation.breakpoints(t_end)
    }

    /// The activation time constant at full activation (20 ms with OpenSim's τ_act). As the
    /// activation settles the error controller alone lets the step grow until h·|λ| nears
    /// Dormand–Prince's stability limit (≈ 3.3), where its error estimate turns erratic; held
    /// at h·|λ| ≤ 1 the estimate stays reliable.
    fn default_max_step(&self) -> f64 {
        self.muscle.activation.time_constant_at_full_activation()
    }

    /// A rigid tendon's fiber cannot shorten below its minimum length: the path cannot be
    /// shorter than the slack length plus the shortest fiber along the tendon.
    #[inline]
    fn shortest_path(&self) -> Option<f64> {
        let m = &self.muscle;
        m.is_rigid().then(|| m.params.tendon_slack_length + m.min_fiber_length * m.cos_pennation(m.min_fiber_length))
    }

    #[inline]
    fn path_too_short(&self, length: f64) -> bool {
        let m = &self.muscle;
        m.is_rigid() && length - m.params.tendon_slack_length < m.min_fiber_length * m.cos_pennation(m.min_fiber_length) * (1.0 - 1e-12)
    }

    fn columns(&self) -> &'static [ColumnInfo] {
        Self::COLUMNS
    }

    #[inline]
    fn record(&self, sample: &MuscleSample, out: &mut [f64]) {
        out[0] = sample.passive_force_multiplier;
        out[1] = sample.pennation_angle;
    }
}
