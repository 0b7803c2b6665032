//! The five Millard 2013 muscle curves, built as OpenSim 4.6 builds them
//! (`SmoothSegmentedFunctionFactory` called by `ActiveForceLengthCurve`, `FiberForceLengthCurve`,
//! `ForceVelocityCurve`, `ForceVelocityInverseCurve` and `TendonForceLengthCurve`, with the
//! parameter changes `Millard2012EquilibriumMuscle` makes when it is finalized).
//!
//! Every curve is a [`QuinticBezierCurve`]: C2-continuous corner segments, extrapolated linearly
//! with its end slopes outside its domain.
//!
//! Reference: Millard M, Uchida T, Seth A, Delp SL (2013). Flexing computational muscle: modeling
//! and simulation of musculotendon dynamics. J Biomech Eng 135(2):021005.
//!
//! The parameter ranges below are the ones OpenSim accepts. These constructors do not check them
//! (the scenario layer does); within them the curves are finite and monotone where OpenSim's are.

use super::bezier::{corner_control_points, scale_curviness, QuinticBezierCurve};
use serde::Serialize;
use std::sync::{Arc, Mutex};

/// Smallest magnitude a parameter-derived denominator may have (OpenSim's `SimTK::SqrtEps`).
const MIN_DENOMINATOR: f64 = 1.490_116_119_384_765_6e-8;

/// `num / den` with `den` kept at least [`MIN_DENOMINATOR`] away from zero (sign kept), so that
/// parameters outside the valid ranges give large but finite numbers, never NaN or ∞.
fn guarded_div(num: f64, den: f64) -> f64 {
    let den = if den.abs() >= MIN_DENOMINATOR {
        den
    } else if den < 0.0 {
        -MIN_DENOMINATOR
    } else {
        MIN_DENOMINATOR
    };
    num / den
}

// ---------------------------------------------------------------------------------------------
// active force-length
// ---------------------------------------------------------------------------------------------

/// Parameters of OpenSim's `ActiveForceLengthCurve`: the active force multiplier as a function of
/// normalized fiber length `l_f / l_opt`. OpenSim builds it with a fixed curviness of 1.0 (scaled
/// c = 0.9); there is no curviness property.
///
/// Conditions: `0 ≤ min_norm_active_fiber_length < transition_norm_fiber_length < 1 <
/// max_norm_active_fiber_length` (each gap > √ε), `minimum_value ≥ 0`, and
/// `0 ≤ shallow_ascending_slope < (1 − minimum_value)/(1 − transition_norm_fiber_length)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ActiveForceLengthParams {
    /// Normalized fiber length where the steep ascending limb starts (force reaches
    /// `minimum_value`). Default 0.47 − 0.0259 = 0.4441: the sarcomere's zero-force length 0.47
    /// (Gollapudi & Lin 2009), less the width added for the rounded corner.
    pub min_norm_active_fiber_length: f64,
    /// Normalized fiber length where the steep ascending limb meets the shallow ascending
    /// plateau. Default 0.73 (OpenSim 4.x; formerly 0.6259).
    pub transition_norm_fiber_length: f64,
    /// Normalized fiber length where the descending limb reaches `minimum_value`. Default 1.8123
    /// (Gollapudi & Lin 2009).
    pub max_norm_active_fiber_length: f64,
    /// Slope of the shallow ascending plateau, between the transition length and the shoulder
    /// at 0.95. Default 0.8616.
    pub shallow_ascending_slope: f64,
    /// Value at and beyond both ends of the curve. Default 0.1; `Millard2012EquilibriumMuscle`
    /// uses 0 in its damped formulation and at least 0.1 in its undamped elastic one.
    pub minimum_value: f64,
}

impl Default for ActiveForceLengthParams {
    fn default() -> Self {
        ActiveForceLengthParams {
            min_norm_active_fiber_length: 0.47 - 0.0259,
            transition_norm_fiber_length: 0.73,
            max_norm_active_fiber_length: 1.8123,
            shallow_ascending_slope: 0.8616,
            minimum_value: 0.1,
        }
    }
}

/// The active force-length curve: five corner segments (steep ascending limb in two, shallow
/// plateau, shoulder to the peak of 1 at `l = 1`, descending limb in two), equal to
/// `minimum_value` with zero slope at both ends.
pub fn active_force_length_curve(p: &ActiveForceLengthParams) -> QuinticBezierCurve {
    let (corners, curviness) = active_force_length_corners(p);
    QuinticBezierCurve::from_corners(&corners, &curviness)
}

/// The corners (x, y, dy/dx) the active force-length curve passes through, and the scaled
/// curviness of each segment between them.
fn active_force_length_corners(p: &ActiveForceLengthParams) -> ([(f64, f64, f64); 6], [f64; 5]) {
    let x0 = p.min_norm_active_fiber_length;
    let x1 = p.transition_norm_fiber_length;
    let x2 = 1.0;
    let x3 = p.max_norm_active_fiber_length;
    let ylow = p.minimum_value;
    let dydx = p.shallow_ascending_slope;
    let c = scale_curviness(1.0);

    // shoulder, half a width of 0.05 left of the peak
    let x_delta = 0.05 * x2;
    let xs = x2 - x_delta;

    // ascending limb: its midpoint is placed as though the limb rose from 0 (not ylow)
    let y0 = 0.0;
    let dydx0 = 0.0;
    let y1 = 1.0 - dydx * (xs - x1);
    let dydx01 = 1.25 * guarded_div(y1 - y0, x1 - x0);
    let x01 = x0 + 0.5 * (x1 - x0);
    let y01 = y0 + 0.5 * (y1 - y0);

    // shallow ascending plateau midpoint
    let x1s = x1 + 0.5 * (xs - x1);
    let y1s = y1 + 0.5 * (1.0 - y1);
    let dydx1s = dydx;

    // peak
    let y2 = 1.0;
    let dydx2 = 0.0;

    // descending limb midpoint
    let y3 = 0.0;
    let dydx3 = 0.0;
    let x23 = (x2 + x_delta) + 0.5 * (x3 - (x2 + x_delta));
    let y23 = y2 + 0.5 * (y3 - y2);
    let dydx23 = guarded_div(y3 - y2, (x3 - x_delta) - (x2 + x_delta));

    (
        [
            (x0, ylow, dydx0),
            (x01, y01, dydx01),
            (x1s, y1s, dydx1s),
            (x2, y2, dydx2),
            (x23, y23, dydx23),
            (x3, ylow, dydx3),
        ],
        [c; 5],
    )
}

// ---------------------------------------------------------------------------------------------
// passive fiber force-length
// ---------------------------------------------------------------------------------------------

/// Parameters of OpenSim's `FiberForceLengthCurve`: the passive fiber force multiplier as a
/// function of normalized fiber length `l_f / l_opt`.
///
/// OpenSim requires the three optional parameters to be all given or all omitted; when omitted
/// it uses `stiffness_at_low_force = 0.2`, `stiffness_at_one_norm_force = 2/(e1 − e0)` and
/// `curviness = 0.75` (fitted to the Thelen 2003 curve and to the EDL data of Winters et al. 2011).
/// Here each omitted one takes its computed value independently.
///
/// Conditions: `strain_at_one_norm_force > strain_at_zero_force`,
/// `0 < stiffness_at_low_force < 1/(e1 − e0) < stiffness_at_one_norm_force`, `curviness ∈ [0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FiberForceLengthParams {
    /// Fiber strain `e0` where passive force starts (force 0 at `l = 1 + e0`). Default 0.
    pub strain_at_zero_force: f64,
    /// Fiber strain `e1` where passive force reaches 1 (at `l = 1 + e1`). Default 0.7.
    pub strain_at_one_norm_force: f64,
    /// Slope at the end of the toe, where the force is small. Default (computed) 0.2.
    pub stiffness_at_low_force: Option<f64>,
    /// Slope at `l = 1 + e1`, kept beyond it. Default (computed) `2/(e1 − e0)` = 2.857… for 0.7.
    pub stiffness_at_one_norm_force: Option<f64>,
    /// Bend of the curve between the toe and `l = 1 + e1`, in `[0, 1]`. Default (computed) 0.75.
    pub curviness: Option<f64>,
}

impl Default for FiberForceLengthParams {
    fn default() -> Self {
        FiberForceLengthParams {
            strain_at_zero_force: 0.0,
            strain_at_one_norm_force: 0.7,
            stiffness_at_low_force: None,
            stiffness_at_one_norm_force: None,
            curviness: None,
        }
    }
}

impl FiberForceLengthParams {
    /// `(stiffness_at_low_force, stiffness_at_one_norm_force, curviness)` in use, computing the
    /// omitted ones as OpenSim does.
    pub fn in_use(&self) -> (f64, f64, f64) {
        let e_span = self.strain_at_one_norm_force - self.strain_at_zero_force;
        (
            self.stiffness_at_low_force.unwrap_or(0.2),
            self.stiffness_at_one_norm_force
                .unwrap_or_else(|| guarded_div(2.0, e_span)),
            self.curviness.unwrap_or(0.75),
        )
    }
}

/// The passive fiber force-length curve: zero (with zero slope) up to `l = 1 + e0`, a short toe
/// ending at slope `stiffness_at_low_force`, then a corner up to 1 at `l = 1 + e1`, and linear
/// with slope `stiffness_at_one_norm_force` beyond.
pub fn fiber_force_length_curve(p: &FiberForceLengthParams) -> QuinticBezierCurve {
    let (corners, curviness) = fiber_force_length_corners(p);
    QuinticBezierCurve::from_corners(&corners, &curviness)
}

/// The corners of the passive fiber force-length curve and each segment's scaled curviness.
fn fiber_force_length_corners(p: &FiberForceLengthParams) -> ([(f64, f64, f64); 3], [f64; 2]) {
    let (k_low, k_iso, curviness) = p.in_use();
    let c = scale_curviness(curviness);

    let x_zero = 1.0 + p.strain_at_zero_force;
    let y_zero = 0.0;
    let x_iso = 1.0 + p.strain_at_one_norm_force;
    let y_iso = 1.0;

    // toe: ends a tenth of 1/k_iso (or of the strain span, if smaller) past x_zero, on the line
    // of slope k_low through the x-axis halfway along it
    let delta_x = (0.1 * guarded_div(1.0, k_iso)).min(0.1 * (x_iso - x_zero));
    let x_low = x_zero + delta_x;
    let x_foot = x_zero + 0.5 * (x_low - x_zero);
    let y_foot = 0.0;
    let y_low = y_foot + k_low * (x_low - x_foot);

    ([(x_zero, y_zero, 0.0), (x_low, y_low, k_low), (x_iso, y_iso, k_iso)], [c, c])
}

// ---------------------------------------------------------------------------------------------
// force-velocity and its inverse
// ---------------------------------------------------------------------------------------------

/// Parameters of OpenSim's `ForceVelocityCurve` (and `ForceVelocityInverseCurve`, which takes the
/// same parameters): the force-velocity multiplier as a function of normalized fiber velocity
/// `v / (l_opt·v_max)`, negative when shortening (concentric), positive when lengthening.
///
/// The curve passes through (−1, 0), (−0.9, ·), (0, 1), (0.9, ·), (1, fmax); the "near vmax"
/// points at ±0.9 sit where a line of the average of the two slopes through the end meets x = ±0.9.
///
/// Conditions (force-velocity curve): `max_eccentric_velocity_force_multiplier > 1`,
/// `0 ≤ concentric_slope_at_vmax < concentric_slope_near_vmax ≤ 1`, `isometric_slope > 1`,
/// `0 ≤ eccentric_slope_at_vmax ≤ eccentric_slope_near_vmax < fmax − 1`, curvinesses in `[0, 1]`.
/// The inverse additionally needs both slopes at vmax > 0 (its end slopes are their
/// reciprocals); slopes below √ε ≈ 1.49e-8 are raised to √ε there rather than giving ∞.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ForceVelocityParams {
    /// Slope at v = −1 (maximum shortening velocity), kept for v < −1. Default 0; the undamped
    /// elastic muscle raises it to at least half the near-vmax slope.
    pub concentric_slope_at_vmax: f64,
    /// Slope at v = −0.9. Default 0.25.
    pub concentric_slope_near_vmax: f64,
    /// Slope at v = 0 (isometric). Default 5.
    pub isometric_slope: f64,
    /// Slope at v = 1, kept for v > 1. Default 0; the undamped elastic muscle raises it to at
    /// least half the near-vmax slope.
    pub eccentric_slope_at_vmax: f64,
    /// Slope at v = 0.9. Default 0.15.
    pub eccentric_slope_near_vmax: f64,
    /// Force multiplier at v = 1 (maximum lengthening velocity). Default 1.4.
    pub max_eccentric_velocity_force_multiplier: f64,
    /// Bend of the concentric side, in `[0, 1]`. Default 0.6.
    pub concentric_curviness: f64,
    /// Bend of the eccentric side, in `[0, 1]`. Default 0.9.
    pub eccentric_curviness: f64,
}

impl Default for ForceVelocityParams {
    /// The stand-alone `ForceVelocityCurve` defaults (slopes at vmax 0).
    fn default() -> Self {
        ForceVelocityParams {
            concentric_slope_at_vmax: 0.0,
            concentric_slope_near_vmax: 0.25,
            isometric_slope: 5.0,
            eccentric_slope_at_vmax: 0.0,
            eccentric_slope_near_vmax: 0.15,
            max_eccentric_velocity_force_multiplier: 1.4,
            concentric_curviness: 0.6,
            eccentric_curviness: 0.9,
        }
    }
}

impl ForceVelocityParams {
    /// The stand-alone `ForceVelocityInverseCurve` defaults: as [`Default`] but with both slopes
    /// at vmax 0.1, so that the inverse has finite end slopes (10).
    pub fn inverse_defaults() -> Self {
        ForceVelocityParams {
            concentric_slope_at_vmax: 0.1,
            eccentric_slope_at_vmax: 0.1,
            ..Self::default()
        }
    }
}

/// The corners of the force-velocity curve, (x, y, dy/dx) = (velocity, multiplier, slope), and
/// each segment's scaled curviness.
fn force_velocity_corners(p: &ForceVelocityParams) -> ([(f64, f64, f64); 5], [f64; 4]) {
    let c_conc = scale_curviness(p.concentric_curviness);
    let c_ecc = scale_curviness(p.eccentric_curviness);
    let fmax = p.max_eccentric_velocity_force_multiplier;
    let (dydx_c, dydx_near_c) = (p.concentric_slope_at_vmax, p.concentric_slope_near_vmax);
    let (dydx_e, dydx_near_e) = (p.eccentric_slope_at_vmax, p.eccentric_slope_near_vmax);
    let dydx_iso = p.isometric_slope;

    let (x_c, y_c) = (-1.0, 0.0);
    let x_near_c = -0.9;
    let y_near_c = y_c + 0.5 * dydx_near_c * (x_near_c - x_c) + 0.5 * dydx_c * (x_near_c - x_c);
    let (x_iso, y_iso) = (0.0, 1.0);
    let (x_e, y_e) = (1.0, fmax);
    let x_near_e = 0.9;
    let y_near_e = y_e + 0.5 * dydx_near_e * (x_near_e - x_e) + 0.5 * dydx_e * (x_near_e - x_e);

    (
        [
            (x_c, y_c, dydx_c),
            (x_near_c, y_near_c, dydx_near_c),
            (x_iso, y_iso, dydx_iso),
            (x_near_e, y_near_e, dydx_near_e),
            (x_e, y_e, dydx_e),
        ],
        [c_conc, c_conc, c_ecc, c_ecc],
    )
}

/// The control points of the four force-velocity segments, as (x, y) = (velocity, multiplier).
fn force_velocity_segments(p: &ForceVelocityParams) -> ([[f64; 6]; 4], [[f64; 6]; 4]) {
    let (k, c) = force_velocity_corners(p);
    let segment = |i: usize| corner_control_points(k[i].0, k[i].1, k[i].2, k[i + 1].0, k[i + 1].1, k[i + 1].2, c[i]);
    let s = [segment(0), segment(1), segment(2), segment(3)];
    (
        [s[0].0, s[1].0, s[2].0, s[3].0],
        [s[0].1, s[1].1, s[2].1, s[3].1],
    )
}

/// The force-velocity curve on `[-1, 1]`: 0 at −1, 1 at 0, fmax at 1, linear beyond.
pub fn force_velocity_curve(p: &ForceVelocityParams) -> QuinticBezierCurve {
    let (cx, cy) = force_velocity_segments(p);
    QuinticBezierCurve::from_segments(
        &cx,
        &cy,
        p.concentric_slope_at_vmax,
        p.eccentric_slope_at_vmax,
    )
}

/// The inverse of [`force_velocity_curve`] for the same parameters (the same segments with x and
/// y swapped): normalized velocity as a function of the multiplier, on `[0, fmax]`, linear beyond
/// with slopes `1/concentric_slope_at_vmax` and `1/eccentric_slope_at_vmax`.
pub fn force_velocity_inverse_curve(p: &ForceVelocityParams) -> QuinticBezierCurve {
    let (cx, cy) = force_velocity_segments(p);
    QuinticBezierCurve::from_segments(
        &cy,
        &cx,
        guarded_div(1.0, p.concentric_slope_at_vmax.max(MIN_DENOMINATOR)),
        guarded_div(1.0, p.eccentric_slope_at_vmax.max(MIN_DENOMINATOR)),
    )
}

// ---------------------------------------------------------------------------------------------
// tendon force-length
// ---------------------------------------------------------------------------------------------

/// Parameters of OpenSim's `TendonForceLengthCurve`: the normalized tendon force as a function of
/// normalized tendon length `l_T / l_ts`.
///
/// OpenSim requires the three optional parameters to be all given or all omitted; when omitted
/// it uses `stiffness_at_one_norm_force = 1.375/e_iso`, `norm_force_at_toe_end = 2/3` and
/// `curviness = 0.5` (by eye against Maganaris & Paul 2002, Magnusson 2001, Sharkey 1995). Here each
/// omitted one takes its computed value independently.
///
/// Conditions: `strain_at_one_norm_force > 0`, `stiffness_at_one_norm_force > 1/e_iso`,
/// `norm_force_at_toe_end ∈ (0, 1)`, `curviness ∈ [0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TendonForceLengthParams {
    /// Tendon strain `e_iso` at one normalized force (at `l = 1 + e_iso`). Default 0.049
    /// (Maganaris & Paul 2002, in-vivo strain at maximum isometric contraction).
    pub strain_at_one_norm_force: f64,
    /// Slope of the linear region, reached at the toe end and kept beyond it. Default (computed)
    /// `1.375/e_iso` = 28.061… for 0.049.
    pub stiffness_at_one_norm_force: Option<f64>,
    /// Normalized force at the end of the toe, where the curve becomes linear. Default (computed)
    /// 2/3.
    pub norm_force_at_toe_end: Option<f64>,
    /// Bend of the toe, in `[0, 1]`. Default (computed) 0.5.
    pub curviness: Option<f64>,
}

impl Default for TendonForceLengthParams {
    fn default() -> Self {
        TendonForceLengthParams {
            strain_at_one_norm_force: 0.049,
            stiffness_at_one_norm_force: None,
            norm_force_at_toe_end: None,
            curviness: None,
        }
    }
}

/// OpenSim's tendon stiffness at one normalized force when it is not given, times the strain
/// there: k = 1.375/ε0 (F0 per l_ts).
pub const TENDON_STIFFNESS_TIMES_STRAIN: f64 = 1.375;

impl TendonForceLengthParams {
    /// `(stiffness_at_one_norm_force, norm_force_at_toe_end, curviness)` in use, computing the
    /// omitted ones as OpenSim does.
    pub fn in_use(&self) -> (f64, f64, f64) {
        (
            self.stiffness_at_one_norm_force
                .unwrap_or_else(|| guarded_div(TENDON_STIFFNESS_TIMES_STRAIN, self.strain_at_one_norm_force)),
            self.norm_force_at_toe_end.unwrap_or(2.0 / 3.0),
            self.curviness.unwrap_or(0.5),
        )
    }
}

/// The tendon force-length curve: zero (with zero slope) up to `l = 1`, a toe of two corner
/// segments up to `norm_force_at_toe_end`, then linear with slope `stiffness_at_one_norm_force`,
/// passing through 1 at `l = 1 + e_iso`. The Bézier domain ends at the toe end.
pub fn tendon_force_length_curve(p: &TendonForceLengthParams) -> QuinticBezierCurve {
    let (corners, curviness) = tendon_force_length_corners(p);
    QuinticBezierCurve::from_corners(&corners, &curviness)
}

/// The corners of the tendon force-length curve and each segment's scaled curviness.
fn tendon_force_length_corners(p: &TendonForceLengthParams) -> ([(f64, f64, f64); 3], [f64; 2]) {
    let (k_iso, f_toe, curviness) = p.in_use();
    let c = scale_curviness(curviness);
    let e_iso = p.strain_at_one_norm_force;

    let (x0, y0, dydx0) = (1.0, 0.0, 0.0);
    let x_iso = 1.0 + e_iso;
    let y_iso = 1.0;

    // toe end, on the linear region through (x_iso, 1)
    let y_toe = f_toe;
    let x_toe = guarded_div(y_toe - 1.0, k_iso) + x_iso;

    // the toe's secant lines pass through a foot on the x-axis a tenth of the way to the toe end
    let x_foot = 1.0 + (x_toe - 1.0) / 10.0;
    let y_foot = 0.0;

    // corner between the toe and the linear region: at half the toe force, on the linear line
    let y_toe_mid = y_toe * 0.5;
    let x_toe_mid = guarded_div(y_toe_mid - y_iso, k_iso) + x_iso;
    let dydx_toe_mid = guarded_div(y_toe_mid - y_foot, x_toe_mid - x_foot);

    // joint of the two toe segments, halfway from the foot to that corner, on the secant
    let x_toe_ctrl = x_foot + 0.5 * (x_toe_mid - x_foot);
    let y_toe_ctrl = y_foot + dydx_toe_mid * (x_toe_ctrl - x_foot);

    ([(x0, y0, dydx0), (x_toe_ctrl, y_toe_ctrl, dydx_toe_mid), (x_toe, y_toe, k_iso)], [c, c])
}

// ---------------------------------------------------------------------------------------------
// the properties a muscle gives its curves
// ---------------------------------------------------------------------------------------------

/// `ForceVelocityCurve`'s properties besides `max_eccentric_velocity_force_multiplier` (which a
/// Millard scenario keeps beside the muscle's other properties): the slopes and curvinesses, as
/// given, before the muscle changes the slopes at vmax for its formulation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ForceVelocityShape {
    pub concentric_slope_at_vmax: f64,
    pub concentric_slope_near_vmax: f64,
    pub isometric_slope: f64,
    pub eccentric_slope_at_vmax: f64,
    pub eccentric_slope_near_vmax: f64,
    pub concentric_curviness: f64,
    pub eccentric_curviness: f64,
}

impl Default for ForceVelocityShape {
    /// OpenSim's `ForceVelocityCurve` defaults.
    fn default() -> Self {
        let d = ForceVelocityParams::default();
        ForceVelocityShape {
            concentric_slope_at_vmax: d.concentric_slope_at_vmax,
            concentric_slope_near_vmax: d.concentric_slope_near_vmax,
            isometric_slope: d.isometric_slope,
            eccentric_slope_at_vmax: d.eccentric_slope_at_vmax,
            eccentric_slope_near_vmax: d.eccentric_slope_near_vmax,
            concentric_curviness: d.concentric_curviness,
            eccentric_curviness: d.eccentric_curviness,
        }
    }
}

impl ForceVelocityShape {
    /// The curve's parameters with the eccentric force multiplier `fmax`.
    pub fn with_multiplier(&self, fmax: f64) -> ForceVelocityParams {
        ForceVelocityParams {
            concentric_slope_at_vmax: self.concentric_slope_at_vmax,
            concentric_slope_near_vmax: self.concentric_slope_near_vmax,
            isometric_slope: self.isometric_slope,
            eccentric_slope_at_vmax: self.eccentric_slope_at_vmax,
            eccentric_slope_near_vmax: self.eccentric_slope_near_vmax,
            max_eccentric_velocity_force_multiplier: fmax,
            concentric_curviness: self.concentric_curviness,
            eccentric_curviness: self.eccentric_curviness,
        }
    }
}

/// `TendonForceLengthCurve`'s optional properties (its `strain_at_one_norm_force` is kept beside
/// the muscle's other properties); `None` is "computed as OpenSim computes it".
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct TendonShape {
    pub stiffness_at_one_norm_force: Option<f64>,
    pub norm_force_at_toe_end: Option<f64>,
    pub curviness: Option<f64>,
}

impl TendonShape {
    /// The curve's parameters with the strain at one normalized force `strain`.
    pub fn with_strain(&self, strain: f64) -> TendonForceLengthParams {
        TendonForceLengthParams {
            strain_at_one_norm_force: strain,
            stiffness_at_one_norm_force: self.stiffness_at_one_norm_force,
            norm_force_at_toe_end: self.norm_force_at_toe_end,
            curviness: self.curviness,
        }
    }
}

/// Every property of a Millard muscle's four curve objects, as the muscle is given them (before
/// `Millard2012EquilibriumMuscle` changes some of them for its formulation, see
/// [`MillardCurveParams::in_muscle`]). The default is OpenSim's.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MillardCurveParams {
    pub active_force_length: ActiveForceLengthParams,
    pub force_velocity: ForceVelocityParams,
    pub fiber_force_length: FiberForceLengthParams,
    pub tendon_force_length: TendonForceLengthParams,
}

impl MillardCurveParams {
    /// OpenSim's defaults with the tendon strain at one normalized force and the eccentric force
    /// multiplier given.
    pub fn with_strain_and_multiplier(tendon_strain_at_one_norm_force: f64, max_eccentric_velocity_force_multiplier: f64) -> Self {
        MillardCurveParams {
            force_velocity: ForceVelocityParams { max_eccentric_velocity_force_multiplier, ..ForceVelocityParams::default() },
            tendon_force_length: TendonForceLengthParams { strain_at_one_norm_force: tendon_strain_at_one_norm_force, ..TendonForceLengthParams::default() },
            ..Self::default()
        }
    }

    /// The parameters a finalized `Millard2012EquilibriumMuscle` of formulation `mode` builds
    /// its curves from (its `extendFinalizeFromProperties`): the damped formulation (damping ≥
    /// 0.001 or a rigid tendon) lowers a positive active-FL minimum to 0 and positive FV slopes
    /// at vmax to 0; the undamped elastic one raises the active-FL minimum to at least 0.1 and
    /// the FV slopes at vmax to at least half the near-vmax slopes. In both, the FV inverse has
    /// half the near-vmax slopes at vmax.
    pub fn in_muscle(&self, mode: CurveMode) -> InUseCurveParams {
        let mut afl = self.active_force_length;
        let mut fv = self.force_velocity;
        match mode {
            CurveMode::Damped => {
                if afl.minimum_value > 0.0 {
                    afl.minimum_value = 0.0;
                }
                if fv.concentric_slope_at_vmax > 0.0 {
                    fv.concentric_slope_at_vmax = 0.0;
                }
                if fv.eccentric_slope_at_vmax > 0.0 {
                    fv.eccentric_slope_at_vmax = 0.0;
                }
            }
            CurveMode::UndampedElastic => {
                if afl.minimum_value < 0.1 {
                    afl.minimum_value = 0.1;
                }
                if fv.concentric_slope_at_vmax < 0.5 * fv.concentric_slope_near_vmax {
                    fv.concentric_slope_at_vmax = 0.5 * fv.concentric_slope_near_vmax;
                }
                if fv.eccentric_slope_at_vmax < 0.5 * fv.eccentric_slope_near_vmax {
                    fv.eccentric_slope_at_vmax = 0.5 * fv.eccentric_slope_near_vmax;
                }
            }
        }
        let force_velocity_inverse = ForceVelocityParams {
            concentric_slope_at_vmax: 0.5 * fv.concentric_slope_near_vmax,
            eccentric_slope_at_vmax: 0.5 * fv.eccentric_slope_near_vmax,
            ..fv
        };
        InUseCurveParams {
            mode,
            active_force_length: afl,
            force_velocity: fv,
            force_velocity_inverse,
            fiber_force_length: self.fiber_force_length,
            tendon_force_length: self.tendon_force_length,
        }
    }
}

/// Which curve of a Millard muscle (for messages about its properties).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CurveKind {
    ActiveForceLength,
    ForceVelocity,
    FiberForceLength,
    TendonForceLength,
}

impl CurveKind {
    /// OpenSim's name of the curve object (`ActiveForceLengthCurve`, ...).
    pub fn opensim_name(self) -> &'static str {
        match self {
            CurveKind::ActiveForceLength => "ActiveForceLengthCurve",
            CurveKind::ForceVelocity => "ForceVelocityCurve",
            CurveKind::FiberForceLength => "FiberForceLengthCurve",
            CurveKind::TendonForceLength => "TendonForceLengthCurve",
        }
    }
}

/// A curve property that OpenSim would not build a curve from: which curve, which property
/// (OpenSim's name), its value and why.
#[derive(Clone, Debug, PartialEq)]
pub struct CurveProblem {
    pub curve: CurveKind,
    pub property: &'static str,
    pub value: f64,
    pub allowed: String,
}

/// OpenSim's `SimTK::SqrtEps`.
const SQRT_EPS: f64 = 1.490_116_119_384_765_6e-8;

/// Whether the corner between (x0, y0) with slope dydx0 and (x1, y1) with slope dydx1 is
/// C-shaped: the two tangent lines meet closer to each point than the points are to each other
/// (OpenSim's `calcQuinticBezierCornerControlPoints` refuses the rest, which would be S-shaped).
fn c_shaped_corner((x0, y0, dydx0): (f64, f64, f64), (x1, y1, dydx1): (f64, f64, f64)) -> bool {
    let x_c = if (dydx0 - dydx1).abs() > SQRT_EPS { (y1 - y0 - x1 * dydx1 + x0 * dydx0) / (dydx0 - dydx1) } else { 0.5 * (x1 + x0) };
    let y_c = (x_c - x1) * dydx1 + y1;
    let a = (x_c - x0).powi(2) + (y_c - y0).powi(2);
    let b = (x_c - x1).powi(2) + (y_c - y1).powi(2);
    let c = (x1 - x0).powi(2) + (y1 - y0).powi(2);
    c > a && c > b
}

/// The parameters a finalized muscle builds its five curves from (see
/// [`MillardCurveParams::in_muscle`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InUseCurveParams {
    pub mode: CurveMode,
    pub active_force_length: ActiveForceLengthParams,
    pub force_velocity: ForceVelocityParams,
    pub force_velocity_inverse: ForceVelocityParams,
    pub fiber_force_length: FiberForceLengthParams,
    pub tendon_force_length: TendonForceLengthParams,
}

impl InUseCurveParams {
    /// The exact bits of every parameter (and the mode): equal keys build equal curves.
    fn key(&self) -> Vec<u64> {
        let optional = |x: Option<f64>| [x.is_some() as u64, x.map_or(0, f64::to_bits)];
        let (a, v, f, t) = (&self.active_force_length, &self.force_velocity, &self.fiber_force_length, &self.tendon_force_length);
        let mut key = vec![self.mode as u64];
        key.extend([a.min_norm_active_fiber_length, a.transition_norm_fiber_length, a.max_norm_active_fiber_length, a.shallow_ascending_slope, a.minimum_value].map(f64::to_bits));
        for fv in [v, &self.force_velocity_inverse] {
            key.extend(
                [
                    fv.concentric_slope_at_vmax,
                    fv.concentric_slope_near_vmax,
                    fv.isometric_slope,
                    fv.eccentric_slope_at_vmax,
                    fv.eccentric_slope_near_vmax,
                    fv.max_eccentric_velocity_force_multiplier,
                    fv.concentric_curviness,
                    fv.eccentric_curviness,
                ]
                .map(f64::to_bits),
            );
        }
        key.extend([f.strain_at_zero_force.to_bits(), f.strain_at_one_norm_force.to_bits()]);
        for x in [f.stiffness_at_low_force, f.stiffness_at_one_norm_force, f.curviness, t.stiffness_at_one_norm_force, t.norm_force_at_toe_end, t.curviness] {
            key.extend(optional(x));
        }
        key.push(t.strain_at_one_norm_force.to_bits());
        key
    }

    /// The first parameter OpenSim 4.6 would refuse to build its curve from
    /// (`SmoothSegmentedFunctionFactory`'s conditions and its C-shaped corners, and the
    /// muscle's own: near-vmax slopes of at least √ε). Within these, every curve is monotone
    /// where OpenSim's is and every corner is C-shaped.
    ///
    /// `legacy_multiplier`: with OpenSim's default force-velocity slopes, take every eccentric
    /// force multiplier hillsim always took, [1.05, 3] (OpenSim refuses those below 1.15: its
    /// eccentric slope near vmax, 0.15, must be below the multiplier − 1).
    // (negated comparisons on purpose: a NaN fails every condition)
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    pub fn check(&self, legacy_multiplier: bool) -> Result<(), CurveProblem> {
        use CurveKind::*;
        let problem = |curve, property, value, allowed: String| Err(CurveProblem { curve, property, value, allowed });
        // active force-length
        let a = &self.active_force_length;
        let (x0, x1, x3) = (a.min_norm_active_fiber_length, a.transition_norm_fiber_length, a.max_norm_active_fiber_length);
        if !(x0 >= 0.0) {
            return problem(ActiveForceLength, "min_norm_active_fiber_length", x0, "must be at least 0".into());
        }
        if !(x1 > x0 + SQRT_EPS && 1.0 > x1 + SQRT_EPS) {
            return problem(ActiveForceLength, "transition_norm_fiber_length", x1, format!("must lie between min_norm_active_fiber_length = {} and 1", fmt(x0)));
        }
        if !(x3 > 1.0 + SQRT_EPS) {
            return problem(ActiveForceLength, "max_norm_active_fiber_length", x3, "must be greater than 1".into());
        }
        if !(a.minimum_value >= 0.0) {
            return problem(ActiveForceLength, "minimum_value", a.minimum_value, "must be at least 0".into());
        }
        let slope_limit = (1.0 - a.minimum_value) / (1.0 - x1);
        if !(a.shallow_ascending_slope >= 0.0 && a.shallow_ascending_slope < slope_limit) {
            return problem(
                ActiveForceLength,
                "shallow_ascending_slope",
                a.shallow_ascending_slope,
                format!(
                    "must be in [0, (1 − minimum_value)/(1 − transition_norm_fiber_length)) = [0, {}) (with the minimum value {} the muscle uses)",
                    fmt(slope_limit),
                    fmt(a.minimum_value)
                ),
            );
        }
        let (corners, _) = active_force_length_corners(a);
        if let Some(i) = (0..corners.len() - 1).find(|&i| !c_shaped_corner(corners[i], corners[i + 1])) {
            let property = ["min_norm_active_fiber_length", "transition_norm_fiber_length", "shallow_ascending_slope", "max_norm_active_fiber_length", "max_norm_active_fiber_length"][i];
            let value = [x0, x1, a.shallow_ascending_slope, x3, x3][i];
            return problem(ActiveForceLength, property, value, format!("gives an S-shaped segment {} of the curve (OpenSim refuses it: its corners must be C-shaped)", i + 1));
        }
        // force-velocity and its inverse
        let v = &self.force_velocity;
        let fmax = v.max_eccentric_velocity_force_multiplier;
        if !(fmax > 1.0) {
            return problem(ForceVelocity, "max_eccentric_velocity_force_multiplier", fmax, "must be greater than 1".into());
        }
        if !(v.concentric_slope_near_vmax >= SQRT_EPS && v.concentric_slope_near_vmax < 1.0) {
            return problem(ForceVelocity, "concentric_slope_near_vmax", v.concentric_slope_near_vmax, "must be in [1.49e-8, 1)".into());
        }
        if !(v.concentric_slope_at_vmax >= 0.0 && v.concentric_slope_at_vmax < v.concentric_slope_near_vmax) {
            return problem(
                ForceVelocity,
                "concentric_slope_at_vmax",
                v.concentric_slope_at_vmax,
                format!("must be in [0, concentric_slope_near_vmax = {}) as the muscle uses it", fmt(v.concentric_slope_near_vmax)),
            );
        }
        if !(v.isometric_slope > 1.0) {
            return problem(ForceVelocity, "isometric_slope", v.isometric_slope, "must be greater than 1".into());
        }
        if !(v.eccentric_slope_near_vmax >= SQRT_EPS && (v.eccentric_slope_near_vmax < fmax - 1.0 || legacy_multiplier)) {
            return problem(ForceVelocity, "eccentric_slope_near_vmax", v.eccentric_slope_near_vmax, format!("must be in [1.49e-8, max_eccentric_velocity_force_multiplier − 1 = {})", fmt(fmax - 1.0)));
        }
        if !(v.eccentric_slope_at_vmax >= 0.0 && v.eccentric_slope_at_vmax <= v.eccentric_slope_near_vmax) {
            return problem(
                ForceVelocity,
                "eccentric_slope_at_vmax",
                v.eccentric_slope_at_vmax,
                format!("must be in [0, eccentric_slope_near_vmax = {}] as the muscle uses it", fmt(v.eccentric_slope_near_vmax)),
            );
        }
        for (property, c) in [("concentric_curviness", v.concentric_curviness), ("eccentric_curviness", v.eccentric_curviness)] {
            if !(0.0..=1.0).contains(&c) {
                return problem(ForceVelocity, property, c, "must be in [0, 1]".into());
            }
        }
        for fv in [v, &self.force_velocity_inverse].into_iter().filter(|_| !legacy_multiplier) {
            let (corners, _) = force_velocity_corners(fv);
            if let Some(i) = (0..corners.len() - 1).find(|&i| !c_shaped_corner(corners[i], corners[i + 1])) {
                let property = ["concentric_slope_near_vmax", "isometric_slope", "isometric_slope", "eccentric_slope_near_vmax"][i];
                let value = [v.concentric_slope_near_vmax, v.isometric_slope, v.isometric_slope, v.eccentric_slope_near_vmax][i];
                return problem(ForceVelocity, property, value, format!("gives an S-shaped segment {} of the curve (OpenSim refuses it: its corners must be C-shaped)", i + 1));
            }
        }
        // passive fiber force-length
        let f = &self.fiber_force_length;
        let (e0, e1) = (f.strain_at_zero_force, f.strain_at_one_norm_force);
        if !(e1 > e0) {
            return problem(FiberForceLength, "strain_at_one_norm_force", e1, format!("must be greater than strain_at_zero_force = {}", fmt(e0)));
        }
        let (k_low, k_iso, curviness) = f.in_use();
        let secant = 1.0 / (e1 - e0);
        if !(k_low > 0.0 && k_low < secant) {
            return problem(FiberForceLength, "stiffness_at_low_force", k_low, format!("must be in (0, 1/(strain_at_one_norm_force − strain_at_zero_force)) = (0, {})", fmt(secant)));
        }
        if !(k_iso > secant) {
            return problem(FiberForceLength, "stiffness_at_one_norm_force", k_iso, format!("must be greater than 1/(strain_at_one_norm_force − strain_at_zero_force) = {}", fmt(secant)));
        }
        if !(0.0..=1.0).contains(&curviness) {
            return problem(FiberForceLength, "curviness", curviness, "must be in [0, 1]".into());
        }
        let (corners, _) = fiber_force_length_corners(f);
        if (0..corners.len() - 1).any(|i| !c_shaped_corner(corners[i], corners[i + 1])) {
            return problem(FiberForceLength, "stiffness_at_low_force", k_low, "gives an S-shaped segment of the curve (OpenSim refuses it: its corners must be C-shaped)".into());
        }
        // tendon force-length
        let t = &self.tendon_force_length;
        let e_iso = t.strain_at_one_norm_force;
        if !(e_iso > 0.0) {
            return problem(TendonForceLength, "strain_at_one_norm_force", e_iso, "must be greater than 0".into());
        }
        let (k_iso, f_toe, curviness) = t.in_use();
        if !(k_iso > 1.0 / e_iso) {
            return problem(TendonForceLength, "stiffness_at_one_norm_force", k_iso, format!("must be greater than 1/strain_at_one_norm_force = {}", fmt(1.0 / e_iso)));
        }
        if !(f_toe > 0.0 && f_toe < 1.0) {
            return problem(TendonForceLength, "norm_force_at_toe_end", f_toe, "must be in (0, 1)".into());
        }
        if !(0.0..=1.0).contains(&curviness) {
            return problem(TendonForceLength, "curviness", curviness, "must be in [0, 1]".into());
        }
        let (corners, _) = tendon_force_length_corners(t);
        if (0..corners.len() - 1).any(|i| !c_shaped_corner(corners[i], corners[i + 1])) {
            return problem(TendonForceLength, "stiffness_at_one_norm_force", k_iso, "gives an S-shaped segment of the curve (OpenSim refuses it: its corners must be C-shaped)".into());
        }
        Ok(())
    }

    /// The five curves.
    pub fn build(&self) -> MillardCurves {
        MillardCurves {
            active_force_length: active_force_length_curve(&self.active_force_length),
            fiber_force_length: fiber_force_length_curve(&self.fiber_force_length),
            force_velocity: force_velocity_curve(&self.force_velocity),
            force_velocity_inverse: force_velocity_inverse_curve(&self.force_velocity_inverse),
            tendon_force_length: tendon_force_length_curve(&self.tendon_force_length),
        }
    }
}

/// A number for messages.
fn fmt(x: f64) -> String {
    crate::schema::format_number(crate::schema::round_to_digits(x, 6))
}

// ---------------------------------------------------------------------------------------------
// the set a muscle uses
// ---------------------------------------------------------------------------------------------

/// Which formulation of `Millard2012EquilibriumMuscle` the curves are for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CurveMode {
    /// fiber damping ≥ 0.001 or rigid tendon
    Damped,
    /// elastic tendon without damping
    UndampedElastic,
}

/// How many curve sets [`MillardCurves::shared`] keeps (the oldest goes first).
pub const SHARED_CAPACITY: usize = 16;

/// The sets [`MillardCurves::shared`] has built, oldest first, keyed by the exact bits of the
/// parameters in use ([`InUseCurveParams::key`]).
#[allow(clippy::type_complexity)]
static SHARED: Mutex<Vec<(Vec<u64>, Arc<MillardCurves>)>> = Mutex::new(Vec::new());

/// The five curves of a Millard muscle.
#[derive(Clone, Debug)]
pub struct MillardCurves {
    /// Active force multiplier of `l_f / l_opt`.
    pub active_force_length: QuinticBezierCurve,
    /// Passive fiber force multiplier of `l_f / l_opt`.
    pub fiber_force_length: QuinticBezierCurve,
    /// Force-velocity multiplier of `v / (l_opt·v_max)`, positive when lengthening.
    pub force_velocity: QuinticBezierCurve,
    /// Normalized fiber velocity of the force-velocity multiplier.
    pub force_velocity_inverse: QuinticBezierCurve,
    /// Normalized tendon force of `l_T / l_ts`.
    pub tendon_force_length: QuinticBezierCurve,
}

/// CLI names of the curves, in the order of [`MillardCurves`]' fields.
pub const CURVE_NAMES: [&str; 5] = [
    "active_force_length",
    "fiber_force_length",
    "force_velocity",
    "force_velocity_inverse",
    "tendon_force_length",
];

impl MillardCurves {
    /// OpenSim's default stand-alone curve objects (the `default_*` reference set).
    pub fn standalone_defaults() -> Self {
        MillardCurves {
            active_force_length: active_force_length_curve(&ActiveForceLengthParams::default()),
            fiber_force_length: fiber_force_length_curve(&FiberForceLengthParams::default()),
            force_velocity: force_velocity_curve(&ForceVelocityParams::default()),
            force_velocity_inverse: force_velocity_inverse_curve(
                &ForceVelocityParams::inverse_defaults(),
            ),
            tendon_force_length: tendon_force_length_curve(&TendonForceLengthParams::default()),
        }
    }

    /// The curves a Millard2012EquilibriumMuscle uses in `mode` (the `inmuscle_*` sets) with
    /// OpenSim's default curve properties but the tendon strain at one normalized force (default
    /// 0.049) and eccentric force multiplier (default 1.4) given (see
    /// [`MillardCurveParams::in_muscle`] for what the muscle changes).
    pub fn for_muscle(
        mode: CurveMode,
        tendon_strain_at_one_norm_force: f64,
        max_eccentric_velocity_force_multiplier: f64,
    ) -> Self {
        MillardCurveParams::with_strain_and_multiplier(tendon_strain_at_one_norm_force, max_eccentric_velocity_force_multiplier).in_muscle(mode).build()
    }

    /// The curves of a muscle in `mode` whose curve objects have the properties `params`.
    pub fn for_params(mode: CurveMode, params: &MillardCurveParams) -> Self {
        params.in_muscle(mode).build()
    }

    /// The curves of [`MillardCurves::for_muscle`], built once per parameter set and shared.
    pub fn shared(
        mode: CurveMode,
        tendon_strain_at_one_norm_force: f64,
        max_eccentric_velocity_force_multiplier: f64,
    ) -> Arc<MillardCurves> {
        Self::shared_for(mode, &MillardCurveParams::with_strain_and_multiplier(tendon_strain_at_one_norm_force, max_eccentric_velocity_force_multiplier))
    }

    /// The curves of [`MillardCurves::for_params`], built once per parameter set and shared.
    ///
    /// Building the five curves takes about as long as a whole short simulation, and
    /// nearly every run (each point of a sweep, each repeat of a benchmark) asks for one of a
    /// few sets, so the last [`SHARED_CAPACITY`] sets are kept. The key is the exact bits of
    /// the parameters in use: a shared set is the very set `for_params` would build.
    pub fn shared_for(mode: CurveMode, params: &MillardCurveParams) -> Arc<MillardCurves> {
        let in_use = params.in_muscle(mode);
        let key = in_use.key();
        // (a panic elsewhere cannot leave the list inconsistent: keep using it)
        let mut shared = SHARED.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some((_, curves)) = shared.iter().find(|(k, _)| *k == key) {
            return Arc::clone(curves);
        }
        let curves = Arc::new(in_use.build());
        if shared.len() >= SHARED_CAPACITY {
            shared.remove(0);
        }
        shared.push((key, Arc::clone(&curves)));
        curves
    }

    /// Look up by CLI name: active_force_length, fiber_force_length, force_velocity, force_velocity_inverse, tendon_force_length.
    pub fn by_name(&self, name: &str) -> Option<&QuinticBezierCurve> {
        match name {
            "active_force_length" => Some(&self.active_force_length),
            "fiber_force_length" => Some(&self.fiber_force_length),
            "force_velocity" => Some(&self.force_velocity),
            "force_velocity_inverse" => Some(&self.force_velocity_inverse),
            "tendon_force_length" => Some(&self.tendon_force_length),
            _ => None,
        }
    }
}
