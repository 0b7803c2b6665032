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
use crate::curves::millard::{ActiveForceLengthParams, CurveKind, FiberForceLengthParams, ForceVelocityShape, TendonShape};
use crate::schema::{format_number, ObjectReader, Range};
use musculotendon::{Equilibrium, EquilibriumStatus, Millard, MillardParams};
use serde::Serialize;
use serde_json::Value;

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
    ///
    /// Every property of OpenSim's `Millard2012EquilibriumMuscle` is a field, with OpenSim's
    /// name, unit and default. Where hillsim had its own name first, that name is the field and
    /// OpenSim's is accepted for it ([`OPENSIM_NAMES`]); giving both is an error. The four curve
    /// objects are nested objects (`active_force_length_curve`, ...).
    pub fn read(reader: &mut ObjectReader) -> Result<MillardModel> {
        let d = MillardParams::default();
        let lengths = "optimal lengths";
        let max_isometric_force = reader.number("max_isometric_force", d.max_isometric_force, "N", Range::closed(1e-3, 1e6))?;
        let optimal_fiber_length = reader.number("optimal_fiber_length", d.optimal_fiber_length, "m", Range::closed(1e-4, 10.0))?;
        let tendon_slack_length = reader.number("tendon_slack_length", d.tendon_slack_length, "m", Range::closed(1e-4, 10.0))?;
        let maximum_pennation_angle = reader.number("maximum_pennation_angle", d.maximum_pennation_angle, "rad", PENNATION_LIMIT)?;
        let pennation_angle_at_optimal = reader.number("pennation_angle_at_optimal", d.pennation_angle_at_optimal, "rad", Range::below(0.0, maximum_pennation_angle))?;
        let max_contraction_velocity = reader.number("max_contraction_velocity", d.max_contraction_velocity, "optimal lengths/s", Range::closed(0.1, 1e3))?;
        let fiber_damping = reader.number("fiber_damping", d.fiber_damping, "", Range::closed(0.0, 10.0))?;
        let rigid_tendon = boolean_or_alias(reader, "rigid_tendon", "ignore_tendon_compliance", d.rigid_tendon)?;
        let ignore_activation_dynamics = reader.boolean("ignore_activation_dynamics", d.ignore_activation_dynamics)?;
        let time_range = Range::closed(1e-4, 10.0);
        let tau_act = number_or_alias(reader, "tau_act", "activation_time_constant", d.tau_act, "s", time_range)?;
        let tau_deact = number_or_alias(reader, "tau_deact", "deactivation_time_constant", d.tau_deact, "s", time_range)?;
        let minimum_activation = reader.number("minimum_activation", d.minimum_activation, "", Range::below(0.0, 1.0))?;
        let strain_range = Range::closed(1e-3, 1.0);
        let mut tendon_strain_at_one_norm_force = reader.number("tendon_strain_at_one_norm_force", d.tendon_strain_at_one_norm_force, "", strain_range)?;
        let fmax_range = Range::closed(1.05, 3.0);
        let mut max_eccentric_force_multiplier = reader.number("max_eccentric_force_multiplier", d.max_eccentric_force_multiplier, "", fmax_range)?;

        // the curve objects (read from an empty object when absent, so that the schema lists their fields)
        let empty = Value::Object(Default::default());
        let active_force_length_curve = {
            let mut r = curve_reader(reader, "active_force_length_curve", &empty)?;
            let a = ActiveForceLengthParams::default();
            let value = ActiveForceLengthParams {
                min_norm_active_fiber_length: r.number("min_norm_active_fiber_length", a.min_norm_active_fiber_length, lengths, Range::below(0.0, 1.0))?,
                transition_norm_fiber_length: r.number("transition_norm_fiber_length", a.transition_norm_fiber_length, lengths, Range::below(0.0, 1.0))?,
                max_norm_active_fiber_length: r.number("max_norm_active_fiber_length", a.max_norm_active_fiber_length, lengths, Range::above(1.0, 10.0))?,
                shallow_ascending_slope: r.number("shallow_ascending_slope", a.shallow_ascending_slope, "", Range::closed(0.0, 100.0))?,
                minimum_value: r.number("minimum_value", a.minimum_value, "", Range::below(0.0, 1.0))?,
            };
            r.finish()?;
            value
        };
        let force_velocity_curve = {
            let mut r = curve_reader(reader, "force_velocity_curve", &empty)?;
            let v = ForceVelocityShape::default();
            let slope = Range::closed(0.0, 100.0);
            let near = Range::closed(MIN_NEAR_VMAX_SLOPE, 100.0);
            let value = ForceVelocityShape {
                concentric_slope_at_vmax: r.number("concentric_slope_at_vmax", v.concentric_slope_at_vmax, "", slope)?,
                concentric_slope_near_vmax: r.number("concentric_slope_near_vmax", v.concentric_slope_near_vmax, "", near)?,
                isometric_slope: r.number("isometric_slope", v.isometric_slope, "", Range::above(1.0, 100.0))?,
                eccentric_slope_at_vmax: r.number("eccentric_slope_at_vmax", v.eccentric_slope_at_vmax, "", slope)?,
                eccentric_slope_near_vmax: r.number("eccentric_slope_near_vmax", v.eccentric_slope_near_vmax, "", near)?,
                concentric_curviness: r.number("concentric_curviness", v.concentric_curviness, "", Range::closed(0.0, 1.0))?,
                eccentric_curviness: r.number("eccentric_curviness", v.eccentric_curviness, "", Range::closed(0.0, 1.0))?,
            };
            // OpenSim's name of max_eccentric_force_multiplier, in its own object
            if let Some(x) = r.optional_number("max_eccentric_velocity_force_multiplier", "", fmax_range)? {
                both_given(reader, "max_eccentric_force_multiplier", &r.path_of("max_eccentric_velocity_force_multiplier"), x)?;
                max_eccentric_force_multiplier = x;
            }
            r.finish()?;
            value
        };
        let fiber_force_length_curve = {
            let mut r = curve_reader(reader, "fiber_force_length_curve", &empty)?;
            let f = FiberForceLengthParams::default();
            let strain = Range::above(-1.0, 10.0);
            let stiffness = Range::above(0.0, 1e6);
            let value = FiberForceLengthParams {
                strain_at_zero_force: r.number("strain_at_zero_force", f.strain_at_zero_force, "", strain)?,
                strain_at_one_norm_force: r.number("strain_at_one_norm_force", f.strain_at_one_norm_force, "", strain)?,
                stiffness_at_low_force: r.optional_number("stiffness_at_low_force", "", stiffness)?,
                stiffness_at_one_norm_force: r.optional_number("stiffness_at_one_norm_force", "", stiffness)?,
                curviness: r.optional_number("curviness", "", Range::closed(0.0, 1.0))?,
            };
            r.finish()?;
            value
        };
        let tendon_force_length_curve = {
            let mut r = curve_reader(reader, "tendon_force_length_curve", &empty)?;
            let open_unit = Range { min: 0.0, min_inclusive: false, max: 1.0, max_inclusive: false };
            let value = TendonShape {
                stiffness_at_one_norm_force: r.optional_number("stiffness_at_one_norm_force", "", Range::above(0.0, 1e6))?,
                norm_force_at_toe_end: r.optional_number("norm_force_at_toe_end", "", open_unit)?,
                curviness: r.optional_number("curviness", "", Range::closed(0.0, 1.0))?,
            };
            // OpenSim's name of tendon_strain_at_one_norm_force, in its own object
            if let Some(x) = r.optional_number("strain_at_one_norm_force", "", strain_range)? {
                both_given(reader, "tendon_strain_at_one_norm_force", &r.path_of("strain_at_one_norm_force"), x)?;
                tendon_strain_at_one_norm_force = x;
            }
            r.finish()?;
            value
        };
        let params = MillardParams {
            max_isometric_force,
            optimal_fiber_length,
            tendon_slack_length,
            pennation_angle_at_optimal,
            max_contraction_velocity,
            fiber_damping,
            rigid_tendon,
            tau_act,
            tau_deact,
            minimum_activation,
            tendon_strain_at_one_norm_force,
            max_eccentric_force_multiplier,
            ignore_activation_dynamics,
            maximum_pennation_angle,
            active_force_length_curve,
            force_velocity_curve,
            fiber_force_length_curve,
            tendon_force_length_curve,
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
        // the curves OpenSim would build from these properties, as the muscle changes them
        // (with OpenSim's default force-velocity slopes every multiplier hillsim always took)
        let legacy_multiplier = params.force_velocity_curve == ForceVelocityShape::default();
        if let Err(problem) = params.curve_params().in_muscle(params.curve_mode()).check(legacy_multiplier) {
            return Err(Error::InvalidField { field: reader.path_of(&curve_field(problem.curve, problem.property)), value: format_number(problem.value), unit: "", allowed: problem.allowed });
        }
        let initial_activation = number_or_alias(reader, "initial_activation", "default_activation", 0.01, "", Range::closed(0.0, 1.0))?;
        if initial_activation < params.minimum_activation {
            return Err(reader.error("initial_activation", initial_activation, "", format!("must be in [minimum_activation = {}, 1]", format_number(params.minimum_activation))));
        }
        let excitation = Excitation::read_optional(reader)?;
        Ok(MillardModel { params, initial_activation, excitation })
    }
}

/// The largest maximum pennation angle: below π/2, where the fiber would stand across the tendon.
const PENNATION_LIMIT: Range = Range { min: 0.0, min_inclusive: false, max: std::f64::consts::FRAC_PI_2, max_inclusive: false };

/// OpenSim's smallest slope near vmax (`SimTK::SqrtEps`).
const MIN_NEAR_VMAX_SLOPE: f64 = 1.490_116_119_384_765_6e-8;

/// The fields whose OpenSim name differs from hillsim's: (OpenSim's path in the model object,
/// hillsim's). Either is read; the complete scenario writes hillsim's.
pub const OPENSIM_NAMES: [(&str, &str); 6] = [
    ("ignore_tendon_compliance", "rigid_tendon"),
    ("activation_time_constant", "tau_act"),
    ("deactivation_time_constant", "tau_deact"),
    ("default_activation", "initial_activation"),
    ("force_velocity_curve.max_eccentric_velocity_force_multiplier", "max_eccentric_force_multiplier"),
    ("tendon_force_length_curve.strain_at_one_norm_force", "tendon_strain_at_one_norm_force"),
];

/// hillsim's path (in the model object) of OpenSim's property `property` of curve `curve`.
pub fn curve_field(curve: CurveKind, property: &str) -> String {
    let object = match curve {
        CurveKind::ActiveForceLength => "active_force_length_curve",
        CurveKind::ForceVelocity => "force_velocity_curve",
        CurveKind::FiberForceLength => "fiber_force_length_curve",
        CurveKind::TendonForceLength => "tendon_force_length_curve",
    };
    let path = format!("{object}.{property}");
    OPENSIM_NAMES.iter().find(|(opensim, _)| *opensim == path).map_or(path, |(_, ours)| ours.to_string())
}

/// The reader of the nested curve object `key` (an empty one when it is absent).
fn curve_reader<'a: 'b, 'b>(reader: &mut ObjectReader<'a>, key: &'static str, empty: &'b Value) -> Result<ObjectReader<'b>> {
    match reader.optional_child(key)? {
        Some(child) => Ok(child),
        None => ObjectReader::new(&reader.path_of(key), empty),
    }
}

/// The error for a field given under both its names.
fn both_given(reader: &ObjectReader, ours: &str, theirs: &str, value: f64) -> Result<()> {
    if reader.has_key(ours) {
        return Err(Error::InvalidField {
            field: theirs.to_string(),
            value: format_number(value),
            unit: "",
            allowed: format!("must not be given with {} (the same property under hillsim's name): give one", reader.path_of(ours)),
        });
    }
    Ok(())
}

/// The number `key`, or OpenSim's name for it, `alias` (not both).
fn number_or_alias(reader: &mut ObjectReader, key: &'static str, alias: &'static str, default: f64, unit: &'static str, range: Range) -> Result<f64> {
    let value = reader.number(key, default, unit, range)?;
    match reader.optional_number(alias, unit, range)? {
        Some(x) => both_given(reader, key, &reader.path_of(alias), x).map(|_| x),
        None => Ok(value),
    }
}

/// The boolean `key`, or OpenSim's name for it, `alias` (not both).
fn boolean_or_alias(reader: &mut ObjectReader, key: &'static str, alias: &'static str, default: bool) -> Result<bool> {
    let value = reader.boolean(key, default)?;
    if !reader.has_key(alias) {
        return Ok(value);
    }
    let x = reader.boolean(alias, default)?;
    if reader.has_key(key) {
        return Err(Error::InvalidField {
            field: reader.path_of(alias),
            value: x.to_string(),
            unit: "",
            allowed: format!("must not be given with {} (the same property under hillsim's name): give one", reader.path_of(key)),
        });
    }
    Ok(x)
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
        // without activation dynamics the activation is the excitation, from the start
        let initial_activation = if model.params.ignore_activation_dynamics { model.excitation.at(0.0) } else { model.initial_activation };
        MillardMuscle { muscle: Millard::new(model.params), excitation: model.excitation.clone(), initial_activation, warm: AffineWarmStart::default() }
    }

    /// The activation at `t` with states `y` (before the clamp to [a_min, 1]): the state, or
    /// the excitation when activation dynamics are ignored.
    #[inline]
    fn activation_at(&self, t: f64, y: &[f64]) -> f64 {
        if self.muscle.params.ignore_activation_dynamics { self.excitation.at(t) } else { y[0] }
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
        let (activation, fiber_length) = (self.activation_at(t, y), if muscle.is_rigid() { 0.0 } else { y[1] });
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
            model_values: [0.0; 3],
        }
    }

    fn clamp_speed(&mut self, t: f64, y: &[f64], length: f64, force: f64) -> f64 {
        if self.muscle.is_rigid() {
            let activation = self.activation_at(t, y);
            return self.muscle.rigid_speed_at_force(activation, length, force, &mut self.warm);
        }
        // the tendon's length holds its force: the path moves as the fiber does along it
        -self.sample(t, y, Path { length, lengthening_speed: 0.0 }).muscle_velocity_along_tendon
    }

    fn force_length(&self, norm_fiber_length: f64) -> (f64, f64) {
        let curves = &self.muscle.curves;
        (curves.active_force_length.value(norm_fiber_length), curves.fiber_force_length.value(norm_fiber_length))
    }

    fn steady_velocity(&mut self, activation: f64, norm_fiber_length: f64, norm_force: f64) -> f64 {
        // OpenSim's ṽ is lengthening positive, in v_max: shortening in l_opt/s is −ṽ·v_max
        -self.muscle.fiber_velocity_at_force(activation, norm_fiber_length, norm_force, &mut self.warm) * self.muscle.params.max_contraction_velocity
    }

    fn path_length_at_rest(&self, fiber_length: f64) -> f64 {
        fiber_length * self.muscle.cos_pennation(fiber_length) + self.muscle.params.tendon_slack_length
    }

    fn cos_pennation(&self, fiber_length: f64) -> f64 {
        self.muscle.cos_pennation(fiber_length)
    }

    fn tendon_length_at(&self, force: f64) -> f64 {
        self.muscle.tendon_length_at_force(force)
    }

    #[inline(always)]
    fn derivatives(&self, y: &[f64], sample: &MuscleSample, _path: Path, dy: &mut [f64]) {
        // (the sample holds the excitation at t already)
        // (without activation dynamics the activation state is unused and stands still)
        dy[0] = if self.muscle.params.ignore_activation_dynamics { 0.0 } else { self.muscle.activation.derivative(y[0], sample.excitation) };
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

    fn settle_activation(&self, t: f64, y: &mut [f64]) {
        if !self.muscle.params.ignore_activation_dynamics {
            y[0] = self.muscle.activation.clamp(self.excitation.at(t));
        }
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
