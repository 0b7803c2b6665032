//! The Millard 2013 musculotendon (OpenSim 4.6's `Millard2012EquilibriumMuscle`):
//! parameters, pennation, the fiber-velocity solve and static equilibrium.
//!
//! Sign convention: OpenSim's normalized fiber velocity ṽ = v/(l_opt·v_max) is positive when
//! **lengthening**, and the curves take it that way. Everything this module returns to the
//! rest of hillsim is converted to the project's convention, **shortening positive**.

use crate::curves::bezier::{AffineWarmStart, QuinticBezierCurve};
use crate::curves::millard::{ActiveForceLengthParams, CurveMode, FiberForceLengthParams, ForceVelocityShape, MillardCurveParams, MillardCurves, TendonShape};
use crate::activation::FirstOrderActivation;
use crate::math::{larger, smaller};
use serde::Serialize;
use std::cell::Cell;
use std::sync::Arc;

/// OpenSim's default maximum pennation angle, acos(0.1) [rad].
pub const MAXIMUM_PENNATION_ANGLE: f64 = 1.4706289056333368;
/// Below this fiber damping OpenSim uses the undamped (inverse force-velocity) model.
pub const MIN_DAMPING: f64 = 0.001;

/// Millard model parameters, SI. Defaults are OpenSim 4.6's `Millard2012EquilibriumMuscle`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MillardParams {
    /// Maximum isometric force F0 [N] (1000). Positive.
    pub max_isometric_force: f64,
    /// Optimal fiber length l_opt [m] (0.1). Positive.
    pub optimal_fiber_length: f64,
    /// Tendon slack length l_ts [m] (0.2). Positive.
    pub tendon_slack_length: f64,
    /// Pennation angle at optimal fiber length φ_opt [rad] (0). In [0, acos(0.1)).
    pub pennation_angle_at_optimal: f64,
    /// Maximum contraction velocity v_max [l_opt/s] (10). Positive.
    pub max_contraction_velocity: f64,
    /// Fiber damping β [-] (0.1), in F0 per unit ṽ. Below 0.001 the undamped model is used.
    pub fiber_damping: f64,
    /// Treat the tendon as rigid (false): fiber length follows the musculotendon length.
    pub rigid_tendon: bool,
    /// Activation time constant τ_act [s] (0.010).
    pub tau_act: f64,
    /// Deactivation time constant τ_deact [s] (0.040).
    pub tau_deact: f64,
    /// Minimum activation a_min [-] (0.01); at least 0.01 for the undamped elastic model.
    pub minimum_activation: f64,
    /// Tendon strain at one normalized force ε0 [-] (0.049).
    pub tendon_strain_at_one_norm_force: f64,
    /// Force-velocity multiplier at the maximum lengthening velocity [-] (1.4). Above 1.
    /// OpenSim's `ForceVelocityCurve/max_eccentric_velocity_force_multiplier`.
    pub max_eccentric_force_multiplier: f64,
    /// Activation follows the excitation, without dynamics (false): a = clamp(u, a_min, 1).
    pub ignore_activation_dynamics: bool,
    /// The largest pennation angle [rad] (acos 0.1); it sets the shortest fiber,
    /// l_opt·sin φ_opt / sin φ_max.
    pub maximum_pennation_angle: f64,
    /// `ActiveForceLengthCurve`'s properties as given (the muscle sets its minimum for its
    /// formulation: see [`MillardCurveParams::in_muscle`]).
    pub active_force_length_curve: ActiveForceLengthParams,
    /// `ForceVelocityCurve`'s slopes and curvinesses as given (the multiplier is
    /// `max_eccentric_force_multiplier`).
    pub force_velocity_curve: ForceVelocityShape,
    /// `FiberForceLengthCurve`'s properties (`None`: computed as OpenSim computes it).
    pub fiber_force_length_curve: FiberForceLengthParams,
    /// `TendonForceLengthCurve`'s optional properties (the strain is
    /// `tendon_strain_at_one_norm_force`).
    pub tendon_force_length_curve: TendonShape,
}

impl Default for MillardParams {
    fn default() -> Self {
        MillardParams {
            max_isometric_force: 1000.0,
            optimal_fiber_length: 0.1,
            tendon_slack_length: 0.2,
            pennation_angle_at_optimal: 0.0,
            max_contraction_velocity: 10.0,
            fiber_damping: 0.1,
            rigid_tendon: false,
            tau_act: 0.010,
            tau_deact: 0.040,
            minimum_activation: 0.01,
            tendon_strain_at_one_norm_force: 0.049,
            max_eccentric_force_multiplier: 1.4,
            ignore_activation_dynamics: false,
            maximum_pennation_angle: MAXIMUM_PENNATION_ANGLE,
            active_force_length_curve: ActiveForceLengthParams::default(),
            force_velocity_curve: ForceVelocityShape::default(),
            fiber_force_length_curve: FiberForceLengthParams::default(),
            tendon_force_length_curve: TendonShape::default(),
        }
    }
}

impl MillardParams {
    /// Which in-muscle curve set OpenSim uses for these parameters.
    pub fn curve_mode(&self) -> CurveMode {
        if self.fiber_damping >= MIN_DAMPING || self.rigid_tendon {
            CurveMode::Damped
        } else {
            CurveMode::UndampedElastic
        }
    }

    /// Fixed-width parallelogram height h = l_opt·sin φ_opt [m].
    pub fn pennation_height(&self) -> f64 {
        self.optimal_fiber_length * self.pennation_angle_at_optimal.sin()
    }

    /// The properties of the four curve objects, as given.
    pub fn curve_params(&self) -> MillardCurveParams {
        MillardCurveParams {
            active_force_length: self.active_force_length_curve,
            force_velocity: self.force_velocity_curve.with_multiplier(self.max_eccentric_force_multiplier),
            fiber_force_length: self.fiber_force_length_curve,
            tendon_force_length: self.tendon_force_length_curve.with_strain(self.tendon_strain_at_one_norm_force),
        }
    }
}

/// OpenSim's minimum fiber length: the larger of the active-force-length curve's left end
/// (`min_norm_active_fiber_length`, 0.4441 by default, times l_opt) and the length at which
/// pennation reaches its maximum (`MuscleFixedWidthPennationModel`: h/sin φ_max, or 1 % of
/// l_opt when φ_max is 0).
pub fn minimum_fiber_length(p: &MillardParams) -> f64 {
    let min_active = p.active_force_length_curve.min_norm_active_fiber_length * p.optimal_fiber_length;
    let min_pennated = if p.maximum_pennation_angle > SIGNIFICANT_REAL { p.pennation_height() / p.maximum_pennation_angle.sin() } else { 0.01 * p.optimal_fiber_length };
    min_active.max(min_pennated).max(1e-12)
}

/// OpenSim's `SimTK::SignificantReal` (ε^(7/8)).
const SIGNIFICANT_REAL: f64 = 1.8189894035458617e-14;

/// Residual (normalized force) at which the damped velocity solve stops: 2e-10 N at F0 = 20 N.
/// Tighter costs iterations and does not move the agreement with OpenSim's tight runs.
const VELOCITY_SOLVE_TOLERANCE: f64 = 1e-11;

/// Everything the muscle produces at one instant (SI, shortening-positive velocities).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MillardOutputs {
    pub activation: f64,
    pub fiber_length: f64,
    pub tendon_length: f64,
    pub pennation_angle: f64,
    /// Fiber velocity [m/s], positive when shortening.
    pub fiber_shortening_velocity: f64,
    pub tendon_force: f64,
    /// Force along the fiber: active + passive elastic + damping [N].
    pub fiber_force: f64,
    pub active_fiber_force: f64,
    pub passive_fiber_force: f64,
    pub damping_force: f64,
    pub active_force_length_multiplier: f64,
    pub force_velocity_multiplier: f64,
    pub passive_force_multiplier: f64,
    /// Equilibrium residual (fiber force·cos φ − tendon force) [N].
    pub residual: f64,
    /// Newton iterations of the damped velocity solve (0 otherwise).
    pub iterations: u32,
    /// The fiber sits at its minimum-length clamp with no shortening allowed.
    pub clamped: bool,
}

/// The status of a static-equilibrium solve. It is reported, never papered over.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EquilibriumStatus {
    /// The residual met the tolerance.
    Converged,
    /// No root above the minimum fiber length: the fiber starts at its clamp.
    AtFiberLengthBound,
    /// No root was found; the residual is reported.
    Failed,
}

/// The result of a static-equilibrium solve.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Equilibrium {
    pub status: EquilibriumStatus,
    /// Fiber length [m].
    pub fiber_length: f64,
    /// Musculotendon length [m].
    pub musculotendon_length: f64,
    /// Force residual at the solution [N].
    pub residual: f64,
    pub iterations: u32,
}

/// A ready-to-evaluate Millard musculotendon.
#[derive(Clone, Debug)]
pub struct Millard {
    pub params: MillardParams,
    /// Shared between muscles with the same curve parameters (see [`MillardCurves::shared`]).
    pub curves: Arc<MillardCurves>,
    pub activation: FirstOrderActivation,
    pub mode: CurveMode,
    /// Parallelogram height h [m].
    height: f64,
    /// Minimum fiber length [m].
    pub min_fiber_length: f64,
    /// sin φ_max.
    max_sin_pennation: f64,
    /// Velocity scale l_opt·v_max [m/s].
    velocity_scale: f64,
    /// The rigid-tendon fiber last evaluated (see [`Millard::rigid_fiber`]).
    last_rigid_fiber: Cell<Option<RigidFiber>>,
}

/// A rigid tendon's fiber on a path: length, pennation, normalized velocity and the curves at
/// them (OpenSim's signs: ṽ positive when lengthening).
#[derive(Clone, Copy, Debug, PartialEq)]
struct RigidFiber {
    /// the path length [m] and its lengthening speed [m/s] it is for
    l_mt: f64,
    v_mt: f64,
    /// fiber length the path asks for, and that length held at the clamp [m]
    unclamped_length: f64,
    length: f64,
    cos_phi: f64,
    fl: f64,
    fpe: f64,
    norm_v: f64,
    fv: f64,
}

impl Millard {
    pub fn new(params: MillardParams) -> Millard {
        let mode = params.curve_mode();
        Millard {
            curves: MillardCurves::shared_for(mode, &params.curve_params()),
            activation: FirstOrderActivation { tau_act: params.tau_act, tau_deact: params.tau_deact, minimum_activation: params.minimum_activation },
            mode,
            height: params.pennation_height(),
            min_fiber_length: minimum_fiber_length(&params),
            max_sin_pennation: params.maximum_pennation_angle.sin(),
            velocity_scale: params.optimal_fiber_length * params.max_contraction_velocity,
            last_rigid_fiber: Cell::new(None),
            params,
        }
    }

    pub fn is_rigid(&self) -> bool {
        self.params.rigid_tendon
    }

    fn damped(&self) -> bool {
        self.params.fiber_damping >= MIN_DAMPING
    }

    /// cos φ for fiber length `fiber_length` (fixed-width parallelogram).
    #[inline]
    pub fn cos_pennation(&self, fiber_length: f64) -> f64 {
        if self.height <= 0.0 {
            return 1.0;
        }
        // at or below the minimum length the angle is held at its maximum
        let sin_phi = smaller(self.max_sin_pennation, self.height / larger(self.min_fiber_length, fiber_length));
        (1.0 - sin_phi * sin_phi).sqrt()
    }

    /// Fiber length for a rigid tendon at musculotendon length `l_mt` [m], at least the clamp.
    #[inline]
    pub fn rigid_fiber_length(&self, l_mt: f64) -> f64 {
        self.rigid_path_fiber_length(l_mt).max(self.min_fiber_length)
    }

    /// The fiber length the path asks for with a rigid tendon, before the clamp [m].
    #[inline]
    fn rigid_path_fiber_length(&self, l_mt: f64) -> f64 {
        // a path shorter than the slack tendon asks for a fiber of "negative" length: keep the sign
        let along_tendon = l_mt - self.params.tendon_slack_length;
        if self.height <= 0.0 {
            // unpennated: the fiber lies along the tendon (√(x²) = |x| exactly, so no square root)
            return along_tendon;
        }
        (self.height * self.height + along_tendon * along_tendon).sqrt().copysign(along_tendon)
    }

    /// Tendon force [N] at tendon length `tendon_length` [m].
    #[inline]
    pub fn tendon_force(&self, tendon_length: f64) -> f64 {
        self.params.max_isometric_force * self.curves.tendon_force_length.value(tendon_length / self.params.tendon_slack_length)
    }

    /// Tendon stiffness on the linear part of the curve [N/m]: F0·fT'(1 + ε0)/l_ts.
    /// With OpenSim's defaults fT' = 1.375/ε0, so ε0 = 0.049 gives F0·28.06/l_ts.
    pub fn linear_tendon_stiffness(&self) -> f64 {
        let p = &self.params;
        let slope = self.curves.tendon_force_length.derivative(1.0 + p.tendon_strain_at_one_norm_force);
        p.max_isometric_force * slope / p.tendon_slack_length
    }

    /// Elastic energy stored in the tendon [J] at `tendon_length` [m]: F0·l_ts·∫ fT dε̃.
    pub fn tendon_energy(&self, tendon_length: f64) -> f64 {
        let curve: &QuinticBezierCurve = &self.curves.tendon_force_length;
        let (start, _) = curve.domain();
        let norm = tendon_length / self.params.tendon_slack_length;
        if norm <= start {
            return 0.0;
        }
        self.params.max_isometric_force * self.params.tendon_slack_length * curve.integral(norm)
    }

    /// Elastic energy stored in the passive fiber element [J] at `fiber_length` [m].
    pub fn passive_fiber_energy(&self, fiber_length: f64) -> f64 {
        let curve = &self.curves.fiber_force_length;
        let (start, _) = curve.domain();
        let norm = fiber_length / self.params.optimal_fiber_length;
        if norm <= start {
            return 0.0;
        }
        self.params.max_isometric_force * self.params.optimal_fiber_length * curve.integral(norm)
    }

    /// With a rigid tendon: the path's lengthening speed [m/s] at which the tendon force is
    /// `force` [N] at activation `activation` on a path `l_mt` [m] long, from
    /// (a·fL·fV(ṽ) + fPE + β·ṽ)·cos φ = F/F0 solved for ṽ as the damped or undamped model does.
    pub fn rigid_speed_at_force(&self, activation: f64, l_mt: f64, force: f64, warm: &mut AffineWarmStart) -> f64 {
        let p = &self.params;
        let a = self.activation.clamp(activation);
        let fiber = self.rigid_fiber(l_mt, 0.0);
        let ft = force / p.max_isometric_force;
        // (a rigid tendon uses the damped curve set, whose inverse OpenSim never builds for use:
        // the forward curve is solved, with β = 0 when undamped)
        let norm_v = if self.damped() || self.mode == CurveMode::Damped {
            let beta = if self.damped() { p.fiber_damping } else { 0.0 };
            self.solve_damped_velocity(a * fiber.fl, fiber.fpe, ft, beta, fiber.cos_phi, warm).0
        } else {
            let afl = larger(1e-12, a * fiber.fl);
            self.curves.force_velocity_inverse.value((ft / fiber.cos_phi - fiber.fpe) / afl)
        };
        // d(l_f)/dt = cos φ · d(l_mt)/dt for the fixed-width model
        norm_v * self.velocity_scale / larger(1e-9, fiber.cos_phi)
    }

    /// The normalized fiber velocity ṽ (lengthening positive, OpenSim's) at which the fiber
    /// carries `norm_force` [F0 along the fiber] at activation `activation` and fiber length
    /// `norm_fiber_length` [l_opt]: a·fL·fV(ṽ) + fPE + β·ṽ = f, solved as the model does.
    pub fn fiber_velocity_at_force(&self, activation: f64, norm_fiber_length: f64, norm_force: f64, warm: &mut AffineWarmStart) -> f64 {
        let a = self.activation.clamp(activation);
        let (fl, fpe) = (self.curves.active_force_length.value(norm_fiber_length), self.curves.fiber_force_length.value(norm_fiber_length));
        if self.damped() || self.mode == CurveMode::Damped {
            let beta = if self.damped() { self.params.fiber_damping } else { 0.0 };
            self.solve_damped_velocity(a * fl, fpe, norm_force, beta, 1.0, warm).0
        } else {
            self.curves.force_velocity_inverse.value((norm_force - fpe) / larger(1e-12, a * fl))
        }
    }

    /// The tendon length [m] at which the tendon carries `force` [N] (the slack length for a
    /// rigid tendon or no force): the tendon curve inverted by bisection.
    pub fn tendon_length_at_force(&self, force: f64) -> f64 {
        let p = &self.params;
        let target = force / p.max_isometric_force;
        if self.is_rigid() || !(target > 0.0) {
            return p.tendon_slack_length;
        }
        let curve = &self.curves.tendon_force_length;
        let (mut low, mut high) = (1.0, 1.0 + p.tendon_strain_at_one_norm_force);
        while curve.value(high) < target && high < 1e3 {
            (low, high) = (high, 1.0 + 2.0 * (high - 1.0));
        }
        for _ in 0..200 {
            let middle = 0.5 * (low + high);
            if middle <= low || middle >= high {
                break;
            }
            if curve.value(middle) < target { low = middle } else { high = middle }
        }
        0.5 * (low + high) * p.tendon_slack_length
    }

    /// Evaluate the muscle at activation state `activation`, fiber length `fiber_length`
    /// (ignored for a rigid tendon), musculotendon length `l_mt` and its lengthening speed
    /// `v_mt` [m/s]. `warm` carries the damped velocity solve from one evaluation to the next.
    #[inline(always)]
    pub fn evaluate(&self, activation: f64, fiber_length: f64, l_mt: f64, v_mt: f64, warm: &mut AffineWarmStart) -> MillardOutputs {
        let p = &self.params;
        let f0 = p.max_isometric_force;
        let a = self.activation.clamp(activation);
        let beta = if self.damped() { p.fiber_damping } else { 0.0 };

        // fiber geometry: from the state (elastic) or from the path (rigid), never below the clamp
        let (unclamped_lf, lf, cos_phi, fl, fpe, rigid_velocity) = if self.is_rigid() {
            let fiber = self.rigid_fiber(l_mt, v_mt);
            (fiber.unclamped_length, fiber.length, fiber.cos_phi, fiber.fl, fiber.fpe, Some((fiber.norm_v, fiber.fv)))
        } else {
            let lf = larger(self.min_fiber_length, fiber_length);
            let norm_lf = lf / p.optimal_fiber_length;
            let (fl, fpe) = (self.curves.active_force_length.value(norm_lf), self.curves.fiber_force_length.value(norm_lf));
            (fiber_length, lf, self.cos_pennation(lf), fl, fpe, None)
        };

        // tendon
        let tendon_length = if self.is_rigid() { p.tendon_slack_length } else { l_mt - lf * cos_phi };

        // normalized fiber velocity (lengthening positive, OpenSim's sign) and tendon force
        let (norm_v, fv, ft, iterations) = if let Some((norm_v, fv)) = rigid_velocity {
            let ft = (a * fl * fv + fpe + beta * norm_v) * cos_phi;
            (norm_v, fv, ft, 0)
        } else {
            let ft = self.curves.tendon_force_length.value(tendon_length / p.tendon_slack_length);
            if beta > 0.0 {
                let (norm_v, fv, iterations) = self.solve_damped_velocity(a * fl, fpe, ft, beta, cos_phi, warm);
                (norm_v, fv, ft, iterations)
            } else {
                // undamped: invert force-velocity; a ≥ a_min and fL ≥ 0.1 keep this finite
                let afl = larger(1e-12, a * fl);
                let fv = (ft / cos_phi - fpe) / afl;
                (self.curves.force_velocity_inverse.value(fv), fv, ft, 0)
            }
        };

        // minimum-length clamp: a fiber at its shortest may not shorten further
        let clamped = unclamped_lf <= self.min_fiber_length && norm_v <= 0.0;
        let norm_v = if clamped { 0.0 } else { norm_v };

        let active = f0 * a * fl * fv;
        let passive = f0 * fpe;
        let damping = f0 * beta * norm_v;
        let fiber_force = active + passive + damping;
        let tendon_force = f0 * ft;
        MillardOutputs {
            activation: a,
            fiber_length: lf,
            tendon_length,
            // (no libm call for an unpennated muscle: acos(1) = 0 exactly)
            pennation_angle: if self.height <= 0.0 { 0.0 } else { cos_phi.clamp(-1.0, 1.0).acos() },
            fiber_shortening_velocity: -norm_v * self.velocity_scale,
            tendon_force,
            fiber_force,
            active_fiber_force: active,
            passive_fiber_force: passive,
            damping_force: damping,
            active_force_length_multiplier: fl,
            force_velocity_multiplier: fv,
            passive_force_multiplier: fpe,
            residual: if clamped { 0.0 } else { fiber_force * cos_phi - tendon_force },
            iterations,
            clamped,
        }
    }

    /// The fiber of a rigid tendon on the path at length `l_mt`, lengthening at `v_mt`: all of it
    /// but the activation's part. It depends on the path alone, so the last one is kept and
    /// reused while the path stands still (an isometric run: every evaluation after the first).
    #[inline]
    fn rigid_fiber(&self, l_mt: f64, v_mt: f64) -> RigidFiber {
        // (bits, not ==: −0.0 and 0.0 would give zeros of different signs)
        if let Some(fiber) = self.last_rigid_fiber.get() {
            if fiber.l_mt.to_bits() == l_mt.to_bits() && fiber.v_mt.to_bits() == v_mt.to_bits() {
                return fiber;
            }
        }
        let p = &self.params;
        let unclamped_length = self.rigid_path_fiber_length(l_mt);
        let length = larger(self.min_fiber_length, unclamped_length);
        let cos_phi = self.cos_pennation(length);
        let norm_lf = length / p.optimal_fiber_length;
        // d(l_f)/dt = cos φ · d(l_mt)/dt for the fixed-width model
        let norm_v = v_mt * cos_phi / self.velocity_scale;
        let fiber = RigidFiber {
            l_mt,
            v_mt,
            unclamped_length,
            length,
            cos_phi,
            fl: self.curves.active_force_length.value(norm_lf),
            fpe: self.curves.fiber_force_length.value(norm_lf),
            norm_v,
            fv: self.curves.force_velocity.value(norm_v),
        };
        self.last_rigid_fiber.set(Some(fiber));
        fiber
    }

    /// Solve (a·fL·fV(ṽ) + fPE + β·ṽ)·cos φ = fT for ṽ. Returns (ṽ, fV(ṽ), iterations).
    ///
    /// The left side rises strictly with ṽ (fV' ≥ 0, β > 0), so the root is unique. The
    /// force-velocity curve solves a·fL·fV(ṽ) + β·ṽ = fT/cos φ − fPE in its own Bézier parameter
    /// (bracketed Newton, one polynomial evaluation per iteration; no inner solve for the
    /// parameter of each trial velocity), started from where the last solve left `warm`, to a
    /// residual of [`VELOCITY_SOLVE_TOLERANCE`].
    fn solve_damped_velocity(&self, afl: f64, fpe: f64, ft: f64, beta: f64, cos_phi: f64, warm: &mut AffineWarmStart) -> (f64, f64, u32) {
        let target = ft / cos_phi - fpe;
        self.curves.force_velocity.solve_affine_warm(afl, beta, target, warm, VELOCITY_SOLVE_TOLERANCE)
    }

    /// Static fiber equilibrium at activation `activation` and musculotendon length `l_mt`,
    /// with zero velocity: (a·fL + fPE)·cos φ = fT. Bracketed regula falsi (Illinois) on the fiber length.
    pub fn static_equilibrium(&self, activation: f64, l_mt: f64) -> Equilibrium {
        let a = self.activation.clamp(activation);
        let p = &self.params;
        if self.is_rigid() {
            let lf = self.rigid_fiber_length(l_mt);
            let status = if l_mt - p.tendon_slack_length <= self.min_fiber_length * self.cos_pennation(self.min_fiber_length) {
                EquilibriumStatus::AtFiberLengthBound
            } else {
                EquilibriumStatus::Converged
            };
            return Equilibrium { status, fiber_length: lf, musculotendon_length: l_mt, residual: 0.0, iterations: 0 };
        }
        // residual in normalized force: fiber minus tendon, rising with fiber length
        let residual = |lf: f64| {
            let cos_phi = self.cos_pennation(lf);
            let norm_lf = lf / p.optimal_fiber_length;
            let fiber = (a * self.curves.active_force_length.value(norm_lf) + self.curves.fiber_force_length.value(norm_lf)) * cos_phi;
            let tendon = self.curves.tendon_force_length.value((l_mt - lf * cos_phi) / p.tendon_slack_length);
            fiber - tendon
        };
        // the longest fiber has a slack tendon (residual ≥ 0); the shortest is the clamp
        let mut low = self.min_fiber_length;
        let along = (l_mt - p.tendon_slack_length).max(0.0);
        let mut high = (self.height * self.height + along * along).sqrt().max(low);
        let (r_low, r_high) = (residual(low), residual(high));
        // round-off in the curves is ~1e-16; a residual this small at the clamp is zero
        if r_low >= -1e-12 {
            let status = EquilibriumStatus::AtFiberLengthBound;
            return Equilibrium { status, fiber_length: low, musculotendon_length: l_mt, residual: r_low * p.max_isometric_force, iterations: 0 };
        }
        if r_high < 0.0 {
            return Equilibrium { status: EquilibriumStatus::Failed, fiber_length: high, musculotendon_length: l_mt, residual: r_high * p.max_isometric_force, iterations: 0 };
        }
        // regula falsi, Illinois variant: an end kept twice in a row has its residual halved in
        // the secant, so the iteration does not creep up on the root from one side (plain regula
        // falsi converges only linearly on these convex residuals); bisection if it ever leaves
        // the bracket
        let (mut weight_low, mut weight_high) = (r_low, r_high);
        let (mut kept_low, mut kept_high) = (false, false);
        let mut lf = 0.5 * (low + high);
        for iteration in 1..=200 {
            let secant = low - weight_low * (high - low) / (weight_high - weight_low);
            lf = if secant > low && secant < high { secant } else { 0.5 * (low + high) };
            let r = residual(lf);
            if r.abs() < 1e-13 || high - low < 1e-15 {
                return Equilibrium { status: EquilibriumStatus::Converged, fiber_length: lf, musculotendon_length: l_mt, residual: r * p.max_isometric_force, iterations: iteration };
            }
            if r < 0.0 {
                low = lf;
                weight_low = r;
                if kept_high {
                    weight_high *= 0.5;
                }
                (kept_low, kept_high) = (false, true);
            } else {
                high = lf;
                weight_high = r;
                if kept_low {
                    weight_low *= 0.5;
                }
                (kept_low, kept_high) = (true, false);
            }
        }
        let r = residual(lf);
        let status = if r.abs() < 1e-9 { EquilibriumStatus::Converged } else { EquilibriumStatus::Failed };
        Equilibrium { status, fiber_length: lf, musculotendon_length: l_mt, residual: r * p.max_isometric_force, iterations: 200 }
    }

    /// Static equilibrium with a hanging load of weight `weight` [N]: the tendon and the
    /// fiber both carry the weight. Solves the tendon length, then the fiber length, and
    /// returns the musculotendon length that holds them.
    pub fn hanging_equilibrium(&self, activation: f64, weight: f64) -> Equilibrium {
        let a = self.activation.clamp(activation);
        let p = &self.params;
        let target = weight / p.max_isometric_force;
        // tendon: fT(l_T / l_ts) = weight / F0 (monotone above slack); rigid: the slack length
        let (tendon_length, r_tendon, it_tendon) = if self.is_rigid() {
            (p.tendon_slack_length, 0.0, 0)
        } else {
            let tendon_residual = |lt: f64| self.curves.tendon_force_length.value(lt / p.tendon_slack_length) - target;
            match first_root(tendon_residual, p.tendon_slack_length, p.tendon_slack_length * 0.005, 20000) {
                Some(root) => root,
                None => {
                    let residual = tendon_residual(p.tendon_slack_length) * p.max_isometric_force;
                    return Equilibrium { status: EquilibriumStatus::Failed, fiber_length: self.min_fiber_length, musculotendon_length: p.tendon_slack_length, residual, iterations: 0 };
                }
            }
        };
        // fiber: (a fL + fPE) cos φ = weight / F0, first root from the shortest fiber
        let fiber_residual = |lf: f64| {
            let norm_lf = lf / p.optimal_fiber_length;
            (a * self.curves.active_force_length.value(norm_lf) + self.curves.fiber_force_length.value(norm_lf)) * self.cos_pennation(lf) - target
        };
        let (status, fiber_length, r_fiber, it_fiber) = match first_root(fiber_residual, self.min_fiber_length, p.optimal_fiber_length * 0.02, 2000) {
            Some((lf, r, it)) => (EquilibriumStatus::Converged, lf, r, it),
            // the shortest fiber already pulls more than the weight: it starts at its clamp
            None if fiber_residual(self.min_fiber_length) > 0.0 => (EquilibriumStatus::AtFiberLengthBound, self.min_fiber_length, fiber_residual(self.min_fiber_length), 0),
            None => (EquilibriumStatus::Failed, self.min_fiber_length, fiber_residual(self.min_fiber_length), 0),
        };
        Equilibrium {
            status,
            fiber_length,
            musculotendon_length: tendon_length + fiber_length * self.cos_pennation(fiber_length),
            residual: if status == EquilibriumStatus::Converged { (r_fiber.abs() + r_tendon.abs()) * p.max_isometric_force } else { r_fiber * p.max_isometric_force },
            iterations: it_fiber + it_tendon,
        }
    }
}

/// First sign change of `f` scanning up from `start` in steps of `step` (at most `max_steps`),
/// refined by bisection-safeguarded secant. Returns (root, residual, iterations).
fn first_root(f: impl Fn(f64) -> f64, start: f64, step: f64, max_steps: usize) -> Option<(f64, f64, u32)> {
    let (mut low, mut r_low) = (start, f(start));
    if r_low == 0.0 {
        return Some((low, 0.0, 0));
    }
    if r_low > 0.0 {
        return None;
    }
    for _ in 0..max_steps {
        let high = low + step;
        let r_high = f(high);
        if r_high >= 0.0 {
            let (mut lo, mut hi, mut r_lo, mut r_hi) = (low, high, r_low, r_high);
            let mut x = hi;
            for iteration in 1..=200u32 {
                let secant = lo - r_lo * (hi - lo) / (r_hi - r_lo);
                x = if secant > lo && secant < hi && iteration % 4 != 0 { secant } else { 0.5 * (lo + hi) };
                let r = f(x);
                if r.abs() < 1e-14 || hi - lo < 1e-16 {
                    return Some((x, r, iteration));
                }
                if r < 0.0 {
                    lo = x;
                    r_lo = r;
                } else {
                    hi = x;
                    r_hi = r;
                }
            }
            return Some((x, f(x), 200));
        }
        low = high;
        r_low = r_high;
    }
    None
}
