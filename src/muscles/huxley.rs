//! Huxley's 1957 cross-bridge model as a [`Muscle`], in series with the course model's linear
//! tendon.
//!
//! Kinetics (A. F. Huxley, 1957, "Muscle structure and theories of contraction"). A myosin head
//! at displacement x from its equilibrium position attaches with rate f(x) = α·f1·x/h on
//! [0, h] (0 elsewhere) and detaches with g(x) = g1·x/h for x ≥ 0 and g2 for x < 0. The
//! fraction attached n(x, t) obeys
//!
//! ```text
//!   ∂n/∂t − u·∂n/∂x = (1 − n)·f(x) − n·g(x),      u = v_M·s/l_opt  [m/s of x, shortening +]
//!   F_M = C·∫ x·n dx,                             C = F0 / (f1/(f1+g1)·h²/2)
//! ```
//!
//! with s the half-sarcomere length and l_opt the optimal length (l_opt/s half-sarcomeres in
//! series), so that the isometric force at α = 1 is F0. There is no force-length relation and
//! no passive element.
//!
//! Numerics: method of characteristics. The bins move with the filament: bin i sits at
//! x_i = x_min + ((i + ½)·Δx − δ) mod L, δ = (l_opt − l_M)·s/l_opt the sliding, and carries
//! dn_i/dt = (1 − n_i)·f(x_i) − n_i·g(x_i): each bin is a characteristic, so n_i is n(x_i)
//! up to the time integration (whose error is first order in the step where a bin crosses
//! x = 0 or x = h, where the rates jump). The grid [x_min, x_min + L] covers where n is not
//! negligible: at the steady maximum shortening speed n decays below x = 0 as e^(g2·x/u), and
//! 10 such lengths are kept; above h, 4·h. A bin that leaves one end re-enters at the other. So
//! that it leaves empty, the detachment rate rises by up to 1000/s over the last h at either
//! end (part of g below): lengthening faster than about 1 l_opt/s (or shortening past v_max)
//! loses there bridges that Huxley's model would keep (see the README). The force
//! F_M = C·Σ x_i·n_i·Δx is second order in Δx.
//!
//! Sliding velocity from the force balance. The force depends on the distribution, not on the
//! velocity. Along characteristics dx_i/dt = −u, so (with n ≈ 0 at the ends)
//!
//! ```text
//!   dF_M/dt = C·Σ (x_i·ṅ_i − u·n_i)·Δx = R − K_M·v_M,
//!   R   = C·Σ x_i·((1 − n_i)·f_i − n_i·g_i)·Δx   [N/s]   the kinetics at fixed filaments
//!   K_M = C·Σ n_i·Δx · s/l_opt                   [N/m]   the bridges' stiffness (per m of fiber)
//! ```
//!
//! and the tendon F_T = K_SE·(l_MT − l_M − l_slack) gives dF_T/dt = K_SE·(dl_MT/dt + v_M).
//! Keeping F_M = F_T: R − K_M·v_M = K_SE·(dl_MT/dt + v_M), so
//!
//! ```text
//!   v_M = (R − K_SE·dl_MT/dt + β·(F_M − F_T)) / (K_SE + K_M)
//! ```
//!
//! The β term (β = 500/s) returns the balance after a jump of the path (a quick release moves
//! the path at once; the bridges recoil within 1/β) and holds the integrator's drift; in a
//! smooth run F_M − F_T stays at the integrator's error. A slack tendon adds no K_SE·dl_MT/dt
//! (it keeps K_SE in the denominator, which bounds the speed of a fiber with no bridges).
//!
//! Activation: first order as Millard's (τ_act, τ_deact), or α = u(t) when
//! `ignore_activation_dynamics`. Energy: each cycle splits one ATP; its energy is taken as
//! the elastic energy of a bridge attached at x = h, k·h²/2 (the most work one cycle can do),
//! so the ATP energy rate is (l_opt/s)·C·(h²/2)·∫ f·(1 − n) dx [W], beside the mechanical
//! power F_M·v_M.
//!
//! States: [activation, fiber length l_M [m], n_0 … n_{bins−1}].

use super::{HeldStart, Muscle, MuscleSample, Path};
use crate::activation::{Excitation, FirstOrderActivation};
use crate::error::Result;
use crate::math::{exp, larger};
use crate::output::{ColumnInfo, Initialization};
use crate::scenario::Architecture;
use crate::schema::{ObjectReader, Range};
use serde::Serialize;
use std::cell::RefCell;
use std::rc::Rc;

/// The rate [1/s] at which the force balance is restored after a jump of the path.
pub const BALANCE_RATE: f64 = 500.0;
/// Decay lengths u_max/g2 of the tail below x = 0 that the grid keeps.
const TAIL_LENGTHS: f64 = 10.0;
/// The grid's extent above x = h [h].
const RIGHT_EXTENT: f64 = 4.0;
/// The detachment rate added at the grid's ends [1/s], ramping up over the last h: a bin
/// reaches the end empty, so that it re-enters at the other end with n ≈ 0 and the force
/// does not jump (Euler and RK4 at 1 ms stay stable under it).
const SINK_RATE: f64 = 1000.0;
/// The fastest sliding allowed, in maximum shortening speeds (a slack fiber with no bridges).
const SPEED_CAP: f64 = 20.0;

/// Huxley's model's parameters (SI).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HuxleyParams {
    /// Maximum isometric force F0 at α = 1 [N] (20).
    pub max_isometric_force: f64,
    /// Optimal fiber length l_opt [m] (0.2): the length of l_opt/s half-sarcomeres in series.
    pub optimal_length: f64,
    /// Series-elastic stiffness K_SE [N/m] (500), as the course model's.
    pub k_se: f64,
    /// Tendon slack length [m] (0.1).
    pub tendon_slack_length: f64,
    /// Attachment rate constant f1 [1/s] (43.3).
    pub f1: f64,
    /// Detachment rate constant for x ≥ 0, g1 [1/s] (10).
    pub g1: f64,
    /// Detachment rate for x < 0, g2 [1/s] (209).
    pub g2: f64,
    /// Reach of attachment h [m] (1.56e-8).
    pub h: f64,
    /// Half-sarcomere length s at optimal length [m] (1.1e-6).
    pub half_sarcomere_length: f64,
    /// Bins of the distribution n(x) (200).
    pub bins: usize,
    /// Excitation u(t) (a step to 1 at t = 0).
    pub excitation: Excitation,
    /// Activation at t = 0 [-] (0): the bridges start at the isometric distribution for it.
    pub initial_activation: f64,
    /// Activation time constant [s] (0.01).
    pub tau_act: f64,
    /// Deactivation time constant [s] (0.04).
    pub tau_deact: f64,
    /// α follows the excitation at once (false).
    pub ignore_activation_dynamics: bool,
}

impl Default for HuxleyParams {
    fn default() -> Self {
        HuxleyParams {
            max_isometric_force: 20.0,
            optimal_length: 0.2,
            k_se: 500.0,
            tendon_slack_length: 0.1,
            f1: 43.3,
            g1: 10.0,
            g2: 209.0,
            h: 1.56e-8,
            half_sarcomere_length: 1.1e-6,
            bins: 200,
            excitation: Excitation::default(),
            initial_activation: 0.0,
            tau_act: 0.01,
            tau_deact: 0.04,
            ignore_activation_dynamics: false,
        }
    }
}

/// Fewest and most bins.
pub const BINS_RANGE: (u64, u64) = (20, 20_000);

impl HuxleyParams {
    /// Read the model's fields (after its `type`), with their defaults, units and ranges.
    pub fn read(reader: &mut ObjectReader) -> Result<HuxleyParams> {
        let d = HuxleyParams::default();
        let rate = Range::above(0.0, 1e6);
        let time_range = Range::closed(1e-4, 10.0);
        Ok(HuxleyParams {
            max_isometric_force: reader.number("max_isometric_force", d.max_isometric_force, "N", Range::closed(1e-3, 1e6))?,
            optimal_length: reader.number("optimal_length", d.optimal_length, "m", Range::closed(1e-4, 10.0))?,
            k_se: reader.number("k_se", d.k_se, "N/m", Range::above(0.0, 1e9))?,
            tendon_slack_length: reader.number("tendon_slack_length", d.tendon_slack_length, "m", Range::closed(0.0, 10.0))?,
            f1: reader.number("f1", d.f1, "1/s", rate)?,
            g1: reader.number("g1", d.g1, "1/s", rate)?,
            g2: reader.number("g2", d.g2, "1/s", rate)?,
            h: reader.number("h", d.h, "m", Range::above(0.0, 1e-6))?,
            half_sarcomere_length: reader.number("half_sarcomere_length", d.half_sarcomere_length, "m", Range::above(0.0, 1e-3))?,
            bins: reader.integer("bins", d.bins as u64, BINS_RANGE.0, BINS_RANGE.1)? as usize,
            excitation: Excitation::read_optional(reader)?,
            initial_activation: reader.number("initial_activation", d.initial_activation, "", Range::closed(0.0, 1.0))?,
            tau_act: reader.number("tau_act", d.tau_act, "s", time_range)?,
            tau_deact: reader.number("tau_deact", d.tau_deact, "s", time_range)?,
            ignore_activation_dynamics: reader.boolean("ignore_activation_dynamics", d.ignore_activation_dynamics)?,
        })
    }
}

// ---- closed forms ------------------------------------------------------------------------------

/// Huxley's steady state at constant sliding speed, in closed form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinetics {
    pub f1: f64,
    pub g1: f64,
    pub g2: f64,
    pub h: f64,
}

impl Kinetics {
    pub fn of(p: &HuxleyParams) -> Kinetics {
        Kinetics { f1: p.f1, g1: p.g1, g2: p.g2, h: p.h }
    }

    /// φ = (α·f1 + g1)·h/2 [m/s].
    pub fn phi(&self, alpha: f64) -> f64 {
        (alpha * self.f1 + self.g1) * self.h / 2.0
    }

    /// The isometric fraction attached on [0, h] at α = 1, f1/(f1 + g1).
    pub fn n_inf(&self) -> f64 {
        self.f1 / (self.f1 + self.g1)
    }

    /// The steady n(x) at activation α and sliding speed u [m/s, shortening positive].
    pub fn steady_n(&self, alpha: f64, u: f64, x: f64) -> f64 {
        let (a, k, h) = (alpha * self.f1, alpha * self.f1 + self.g1, self.h);
        let ratio = if k > 0.0 { a / k } else { 0.0 };
        if u > 0.0 {
            let phi = self.phi(alpha);
            let at_zero = ratio * (1.0 - exp(-phi / u));
            if x > h {
                0.0
            } else if x >= 0.0 {
                ratio * (1.0 - exp(phi * (x * x - h * h) / (h * h * u)))
            } else {
                at_zero * exp(self.g2 * x / u)
            }
        } else if u < 0.0 {
            // lengthening: bridges come from x < 0 (none attached) and are carried past h
            let w = -u;
            let at_h = ratio * (1.0 - exp(-k * h / (2.0 * w)));
            if x < 0.0 {
                0.0
            } else if x <= h {
                ratio * (1.0 - exp(-k * x * x / (2.0 * h * w)))
            } else {
                at_h * exp(-self.g1 * (x * x - h * h) / (2.0 * h * w))
            }
        } else if (0.0..=h).contains(&x) {
            ratio
        } else {
            0.0
        }
    }

    /// The steady force F/F0 at activation α and sliding speed u [m/s, shortening positive]:
    /// ∫ x·n dx over f1/(f1+g1)·h²/2. For u > 0 this is Huxley's
    /// P/P0 = 1 − (u/φ)(1 − e^(−φ/u))(1 + ½((f1+g1)/g2)²(u/φ)) (at α = 1).
    pub fn steady_force(&self, alpha: f64, u: f64) -> f64 {
        let (a, k, h) = (alpha * self.f1, alpha * self.f1 + self.g1, self.h);
        let ratio = if k > 0.0 { a / k } else { 0.0 };
        let scale = ratio / self.n_inf();
        if u > 0.0 {
            let w = u / self.phi(alpha);
            let kg = k / self.g2;
            scale * (1.0 - w * (1.0 - exp(-1.0 / w)) * (1.0 + 0.5 * kg * kg * w))
        } else if u < 0.0 {
            // ∫0^h x·n = ratio·(h²/2 − (w h/k)(1 − e^(−kh/2w))), ∫h^∞ x·n = n(h)·h·w/g1
            let w = -u;
            let e = 1.0 - exp(-k * h / (2.0 * w));
            let moment = ratio * (h * h / 2.0 - w * h / k * e) + ratio * e * h * w / self.g1;
            scale * moment / (ratio * h * h / 2.0).max(f64::MIN_POSITIVE)
        } else {
            scale
        }
    }

    /// The steady sliding speed [m/s] at which the force is `force` F0 at activation α: the
    /// inverse of [`Kinetics::steady_force`] (decreasing in u), by bisection; held to ±`bound`.
    pub fn steady_speed(&self, alpha: f64, force: f64, bound: f64) -> f64 {
        let (mut lo, mut hi) = (-bound, bound);
        if !(force.is_finite()) || alpha <= 0.0 {
            return 0.0;
        }
        if self.steady_force(alpha, hi) >= force {
            return hi;
        }
        if self.steady_force(alpha, lo) <= force {
            return lo;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.steady_force(alpha, mid) > force {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo <= 1e-15 * bound {
                break;
            }
        }
        0.5 * (lo + hi)
    }

    /// The steady maximum shortening speed at α = 1 [m/s]: where the steady force is zero.
    pub fn max_speed(&self) -> f64 {
        // P(u) < 0 for u large: widen until it is, then bisect
        let mut hi = self.phi(1.0);
        for _ in 0..60 {
            if self.steady_force(1.0, hi) < 0.0 {
                break;
            }
            hi *= 2.0;
        }
        self.steady_speed(1.0, 0.0, hi)
    }

    /// The isometric rise from n = 0 at u = 0 and constant α: n = f/(f+g)·(1 − e^(−(f+g)t)).
    pub fn isometric_n(&self, alpha: f64, x: f64, t: f64) -> f64 {
        let (f, g) = self.rates(alpha, x);
        if f + g <= 0.0 { 0.0 } else { f / (f + g) * (1.0 - exp(-(f + g) * t)) }
    }

    /// The isometric force F/F0 at time t from n = 0 (the integral of [`Kinetics::isometric_n`]):
    /// on [0, h] f + g = k·x with k = (α·f1 + g1)/h, so ∫ x·e^(−k x t) dx is in closed form.
    pub fn isometric_force(&self, alpha: f64, t: f64) -> f64 {
        let (k, h) = ((alpha * self.f1 + self.g1) / self.h, self.h);
        let ratio = alpha * self.f1 / (alpha * self.f1 + self.g1);
        let b = k * t;
        let decayed = if b * h < 1e-6 { h * h / 2.0 * (1.0 - 2.0 * b * h / 3.0) } else { (1.0 - exp(-b * h) * (1.0 + b * h)) / (b * b) };
        ratio * (h * h / 2.0 - decayed) / (self.n_inf() * h * h / 2.0)
    }

    /// (f(x), g(x)) at a point [1/s].
    pub fn rates(&self, alpha: f64, x: f64) -> (f64, f64) {
        let h = self.h;
        let f = if x >= 0.0 && x <= h { alpha * self.f1 * x / h } else { 0.0 };
        let g = if x >= 0.0 { self.g1 * x / h } else { self.g2 };
        (f, g)
    }
}

// ---- the grid -----------------------------------------------------------------------------------

/// The bins: Δx = h/k with x = 0 and x = h on bin edges at zero sliding.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    pub bins: usize,
    pub dx: f64,
    pub x_min: f64,
    /// The period L = bins·Δx [m].
    pub length: f64,
}

impl Grid {
    pub fn new(kinetics: &Kinetics, bins: usize) -> Grid {
        let h = kinetics.h;
        // the tail below 0 at the steady maximum speed, at least h
        let left = (TAIL_LENGTHS * kinetics.max_speed() / (kinetics.g2 * h)).clamp(1.0, 20.0);
        let per_h = ((bins as f64 / (left + 1.0 + RIGHT_EXTENT)).floor() as usize).max(1);
        let dx = h / per_h as f64;
        let below = ((left * per_h as f64).round() as usize).min(bins.saturating_sub(per_h));
        Grid { bins, dx, x_min: -(below as f64) * dx, length: bins as f64 * dx }
    }

    /// The position of bin i at sliding δ [m].
    #[inline(always)]
    pub fn position(&self, i: usize, sliding: f64) -> f64 {
        self.x_min + ((i as f64 + 0.5) * self.dx - sliding).rem_euclid(self.length)
    }

    /// The wrapped shift −δ in [0, L) and the first bin that wraps: bins below it sit at
    /// x_min + (i + ½)Δx + shift, the others one period lower.
    #[inline(always)]
    fn layout(&self, sliding: f64) -> (f64, usize) {
        let shift = (-sliding).rem_euclid(self.length);
        let first = ((self.length - shift) / self.dx - 0.5).ceil().clamp(0.0, self.bins as f64) as usize;
        (shift, first)
    }
}

/// The model ready to run.
#[derive(Clone, Debug)]
pub struct HuxleyMuscle {
    pub params: HuxleyParams,
    pub kinetics: Kinetics,
    pub grid: Grid,
    activation: FirstOrderActivation,
    /// C [N/m²]: F_M = C·∫ x·n dx.
    scale: f64,
    /// s/l_opt: x per m of fiber.
    ratio: f64,
    /// Steady maximum speed, fiber [m/s].
    max_velocity: f64,
    /// Where the states of the recorded rows go, when asked for (see [`distribution`]).
    capture: Option<Rc<RefCell<Capture>>>,
    /// dn/dt of the bins at the last sample, and that sample's key: the derivatives that
    /// follow it take them from here instead of a second pass over the bins.
    rates: Vec<f64>,
    rates_key: [u64; 5],
}

/// What identifies a sample's state for [`HuxleyMuscle::rates`].
fn rates_key(s: &MuscleSample) -> [u64; 5] {
    [s.muscle_length.to_bits(), s.muscle_force.to_bits(), s.activation.to_bits(), s.model_values[0].to_bits(), s.model_values[2].to_bits()]
}

/// The states behind recent samples, and those of the rows recorded.
#[derive(Clone, Debug, Default)]
struct Capture {
    /// (a sample's fingerprint, its time, its states), the latest few.
    recent: Vec<([u64; 4], f64, Vec<f64>)>,
    next: usize,
    /// (time, states) of each row recorded.
    rows: Vec<(f64, Vec<f64>)>,
}

/// A sample's fingerprint: what the recorder hands back to [`Muscle::record`].
fn fingerprint(s: &MuscleSample) -> [u64; 4] {
    [s.muscle_length.to_bits(), s.muscle_force.to_bits(), s.path.length.to_bits(), s.activation.to_bits()]
}

/// How many recent samples the capture keeps (a row's sample is among the last few taken).
const RECENT: usize = 8;

/// The sums over the bins at one state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BinSums {
    /// ∫ x·n dx [m²]
    pub moment: f64,
    /// ∫ n dx [m]
    pub attached: f64,
    /// ∫ x·ṅ dx at fixed filaments [m²/s]
    pub moment_rate: f64,
    /// ∫ f·(1 − n) dx [m/s]
    pub attachment_flux: f64,
}

impl HuxleyMuscle {
    /// The columns Huxley's model adds after the common ones.
    pub const COLUMNS: &'static [ColumnInfo] = &[
        ColumnInfo { name: "atp_energy_rate", unit: "W", description: "ATP energy rate, (l_opt/s)·C·(h²/2)·∫ f·(1 − n) dx (Huxley)" },
        ColumnInfo { name: "crossbridge_stiffness", unit: "N/m", description: "stiffness of the attached bridges per m of fiber, C·∫ n dx·s/l_opt (Huxley)" },
        ColumnInfo { name: "attached_fraction", unit: "-", description: "bridges attached, ∫ n dx / h (Huxley)" },
    ];

    pub fn new(params: &HuxleyParams) -> HuxleyMuscle {
        let kinetics = Kinetics::of(params);
        let grid = Grid::new(&kinetics, params.bins);
        let ratio = params.half_sarcomere_length / params.optimal_length;
        let scale = params.max_isometric_force / (kinetics.n_inf() * params.h * params.h / 2.0);
        let max_velocity = kinetics.max_speed() / ratio;
        let activation = FirstOrderActivation { tau_act: params.tau_act, tau_deact: params.tau_deact, minimum_activation: 0.0 };
        HuxleyMuscle { params: params.clone(), kinetics, grid, activation, scale, ratio, max_velocity, capture: None, rates: vec![0.0; params.bins], rates_key: [u64::MAX; 5] }
    }

    /// The sliding δ [m of x] at fiber length l_M [m].
    #[inline(always)]
    pub fn sliding(&self, fiber_length: f64) -> f64 {
        (self.params.optimal_length - fiber_length) * self.ratio
    }

    /// The activation at t with states y.
    #[inline]
    fn activation_at(&self, t: f64, y: &[f64]) -> f64 {
        if self.params.ignore_activation_dynamics { self.params.excitation.at(t).clamp(0.0, 1.0) } else { y[0].clamp(0.0, 1.0) }
    }

    /// Visit each bin: (index, position, f/α, g).
    #[inline(always)]
    fn for_each_bin(&self, fiber_length: f64, mut visit: impl FnMut(usize, f64, f64, f64)) {
        let g = &self.grid;
        let (shift, first) = g.layout(self.sliding(fiber_length));
        let start = g.x_min + 0.5 * g.dx + shift;
        let k = &self.kinetics;
        let h = k.h;
        let (f1, g1, inv_h) = (k.f1 / h, k.g1 / h, 1.0 / h);
        let (low, high) = (g.x_min + h, g.x_min + g.length - h);
        for i in 0..g.bins {
            let x = start + i as f64 * g.dx - if i >= first { g.length } else { 0.0 };
            // Huxley's rates (as Kinetics::rates), then the sinks at the ends (see SINK_RATE)
            let (f, mut gr) = if x < 0.0 { (0.0, k.g2) } else if x <= h { (f1 * x, g1 * x) } else { (0.0, g1 * x) };
            if x > high {
                gr += SINK_RATE * (x - high) * inv_h;
            } else if x < low {
                gr += SINK_RATE * (low - x) * inv_h;
            }
            visit(i, x, f, gr);
        }
    }

    /// The sums over the bins n at fiber length l_M and activation α.
    pub fn sums(&self, alpha: f64, fiber_length: f64, n: &[f64]) -> BinSums {
        self.sums_and_rates(alpha, fiber_length, n, None)
    }

    /// [`HuxleyMuscle::sums`], and each bin's dn/dt into `rates` when given.
    fn sums_and_rates(&self, alpha: f64, fiber_length: f64, n: &[f64], mut rates: Option<&mut [f64]>) -> BinSums {
        let mut s = BinSums::default();
        self.for_each_bin(fiber_length, |i, x, f, g| {
            let (ni, fa) = (n[i], alpha * f);
            let attaching = fa * (1.0 - ni);
            let rate = attaching - ni * g;
            s.moment += x * ni;
            s.attached += ni;
            s.moment_rate += x * rate;
            s.attachment_flux += attaching;
            if let Some(out) = rates.as_deref_mut() {
                out[i] = rate;
            }
        });
        let dx = self.grid.dx;
        BinSums { moment: s.moment * dx, attached: s.attached * dx, moment_rate: s.moment_rate * dx, attachment_flux: s.attachment_flux * dx }
    }

    /// The bins' positions [m] at fiber length l_M, in bin order.
    pub fn positions(&self, fiber_length: f64) -> Vec<f64> {
        let mut out = vec![0.0; self.grid.bins];
        self.for_each_bin(fiber_length, |i, x, _, _| out[i] = x);
        out
    }

    /// The bridges' force [N] and stiffness per m of fiber [N/m] from the sums.
    #[inline]
    fn force_and_stiffness(&self, s: &BinSums) -> (f64, f64) {
        (self.scale * s.moment, self.scale * s.attached * self.ratio)
    }

    /// The steady maximum shortening velocity of the fiber at α = 1 [m/s].
    pub fn max_velocity(&self) -> f64 {
        self.max_velocity
    }

    /// The ATP energy rate [W] of the bins' attachment flux (see the module doc).
    pub fn energy_rate(&self, attachment_flux: f64) -> f64 {
        let h = self.params.h;
        self.scale * h * h / 2.0 * attachment_flux / self.ratio
    }

    /// Set the bins to the isometric distribution at α on fiber length l_M.
    fn isometric_bins(&self, alpha: f64, fiber_length: f64, n: &mut [f64]) {
        self.for_each_bin(fiber_length, |i, _, f, g| {
            let fa = alpha * f;
            n[i] = if fa + g > 0.0 { fa / (fa + g) } else { 0.0 };
        });
    }
}

impl Muscle for HuxleyMuscle {
    fn state_count(&self) -> usize {
        2 + self.grid.bins
    }

    fn architecture(&self) -> Architecture {
        let p = &self.params;
        Architecture { optimal_length: p.optimal_length, tendon_slack_length: p.tendon_slack_length, max_isometric_force: p.max_isometric_force }
    }

    // (out of line: a 200-bin loop is not worth a copy at every call site of the drivers)
    #[inline(never)]
    fn sample(&mut self, t: f64, y: &[f64], path: Path) -> MuscleSample {
        let p = &self.params;
        let alpha = self.activation_at(t, y);
        let fiber_length = y[1];
        let mut rates = std::mem::take(&mut self.rates);
        let sums = self.sums_and_rates(alpha, fiber_length, &y[2..], Some(&mut rates));
        self.rates = rates;
        let (muscle_force, bridge_stiffness) = self.force_and_stiffness(&sums);
        // the course model's tendon; slack: no force, no stiffness
        let stretch = path.length - fiber_length - p.tendon_slack_length;
        let (tendon_force, tendon_stiffness) = if stretch >= 0.0 { (p.k_se * stretch, p.k_se) } else { (0.0, 0.0) };
        // the force balance, differentiated (see the module doc), with its restoring term
        let rate = self.scale * sums.moment_rate;
        let numerator = rate - tendon_stiffness * path.lengthening_speed + BALANCE_RATE * (muscle_force - tendon_force);
        // (K_SE stays in the denominator when slack: with no bridges attached a fiber under no
        // load would otherwise have no speed limit; it takes up slack at a finite rate)
        let velocity = numerator / (p.k_se + bridge_stiffness);
        let cap = SPEED_CAP * self.max_velocity;
        let velocity = velocity.clamp(-cap, cap);
        let isometric = p.max_isometric_force * self.kinetics.steady_force(alpha, 0.0);
        let sample = MuscleSample {
            excitation: p.excitation.at(t),
            activation: alpha,
            muscle_force,
            tendon_force,
            muscle_length: fiber_length,
            tendon_length: path.length - fiber_length,
            muscle_velocity: velocity,
            muscle_velocity_along_tendon: velocity,
            active_force: muscle_force,
            pennation_angle: 0.0,
            active_force_length_multiplier: 1.0,
            force_velocity_multiplier: if isometric > 0.0 { muscle_force / isometric } else { 0.0 },
            passive_force_multiplier: 0.0,
            residual: muscle_force - tendon_force,
            iterations: 0,
            clamped: false,
            path,
            model_values: [self.energy_rate(sums.attachment_flux), bridge_stiffness, sums.attached / p.h],
        };
        self.rates_key = rates_key(&sample);
        if let Some(capture) = &self.capture {
            let mut c = capture.borrow_mut();
            let entry = (fingerprint(&sample), t, y.to_vec());
            if c.recent.len() < RECENT {
                c.recent.push(entry);
            } else {
                let slot = c.next;
                c.recent[slot] = entry;
            }
            c.next = (c.next + 1) % RECENT;
        }
        sample
    }

    #[inline(never)]
    fn derivatives(&self, y: &[f64], sample: &MuscleSample, _path: Path, dy: &mut [f64]) {
        dy[0] = if self.params.ignore_activation_dynamics { 0.0 } else { self.activation.derivative(y[0], sample.excitation) };
        dy[1] = -sample.muscle_velocity;
        let alpha = sample.activation;
        let (n, dn) = (&y[2..], &mut dy[2..]);
        // along the characteristics: the bins move with the filament, only the kinetics remain
        // (computed by the sample of this state, unless another sample came between)
        if rates_key(sample) == self.rates_key {
            dn.copy_from_slice(&self.rates);
        } else {
            self.for_each_bin(y[1], |i, _, f, g| dn[i] = (1.0 - n[i]) * alpha * f - n[i] * g);
        }
    }

    /// The tendon's length holds its force: the path moves as the fiber does; the fiber moves
    /// so that the bridges keep their force, R = K_M·v_M (with the restoring term).
    fn clamp_speed(&mut self, t: f64, y: &[f64], _length: f64, force: f64) -> f64 {
        let alpha = self.activation_at(t, y);
        let sums = self.sums(alpha, y[1], &y[2..]);
        let (muscle_force, stiffness) = self.force_and_stiffness(&sums);
        let velocity = (self.scale * sums.moment_rate + BALANCE_RATE * (muscle_force - force)) / larger(stiffness, 1e-9 * self.params.k_se);
        let cap = SPEED_CAP * self.max_velocity;
        -velocity.clamp(-cap, cap)
    }

    fn tendon_length_at(&self, force: f64) -> f64 {
        self.params.tendon_slack_length + larger(0.0, force) / self.params.k_se
    }

    /// No force-length relation in Huxley's 1957 model (no filament overlap), no passive element.
    fn force_length(&self, _norm_fiber_length: f64) -> (f64, f64) {
        (1.0, 0.0)
    }

    fn steady_velocity(&mut self, activation: f64, _norm_fiber_length: f64, norm_force: f64) -> f64 {
        let bound = 100.0 * self.kinetics.max_speed();
        self.kinetics.steady_speed(activation.clamp(0.0, 1.0), norm_force, bound) / self.params.half_sarcomere_length
    }

    fn path_length_at_rest(&self, fiber_length: f64) -> f64 {
        fiber_length + self.params.tendon_slack_length
    }

    /// The bridges at the isometric distribution of the initial activation (none at 0), the
    /// fiber where the tendon carries their force (at slack for none: a relaxed fiber without
    /// a passive element takes up any slack).
    fn start_at(&self, length: f64, y: &mut [f64]) -> Result<Initialization> {
        let p = &self.params;
        // (without activation dynamics α is the excitation just before t = 0, as the course model's)
        let alpha = if p.ignore_activation_dynamics { p.excitation.at(0.0f64.next_down()).clamp(0.0, 1.0) } else { p.initial_activation };
        y[0] = alpha;
        let mut fiber_length = length - p.tendon_slack_length;
        // the bins sit where the fiber is: a few passes settle both
        for _ in 0..4 {
            self.isometric_bins(alpha, fiber_length, &mut y[2..]);
            let (force, _) = self.force_and_stiffness(&self.sums(alpha, fiber_length, &y[2..]));
            fiber_length = length - p.tendon_slack_length - larger(0.0, force) / p.k_se;
        }
        y[1] = fiber_length;
        Ok(Initialization::Given)
    }

    /// At rest the bridges' force is the isometric one: a weight is not held in equilibrium
    /// unless it equals it, so the load starts at rest with the tendon at slack, released at t = 0.
    fn start_holding(&self, _force: f64, _y: &mut [f64]) -> Result<Option<HeldStart>> {
        Ok(None)
    }

    #[inline]
    fn tendon_energy(&self, sample: &MuscleSample) -> f64 {
        sample.tendon_force * sample.tendon_force / (2.0 * self.params.k_se)
    }

    fn breakpoints(&self, t_end: f64) -> Vec<f64> {
        self.params.excitation.breakpoints(t_end)
    }

    /// The activation's time constant, and the restoring rate's (h·β ≤ 1).
    fn default_max_step(&self) -> f64 {
        (2.0 * self.params.tau_act).min(1.0 / BALANCE_RATE)
    }

    /// The fastest kinetic rate or the restoring rate [1/s].
    fn stiffness_bound(&self) -> f64 {
        let k = &self.kinetics;
        let right = (self.grid.x_min + self.grid.length) / k.h;
        BALANCE_RATE.max(k.g2).max(k.f1 + k.g1 * right).max(SINK_RATE)
    }

    fn columns(&self) -> &'static [ColumnInfo] {
        Self::COLUMNS
    }

    #[inline]
    fn record(&self, sample: &MuscleSample, out: &mut [f64]) {
        out[..3].copy_from_slice(&sample.model_values);
        if let Some(capture) = &self.capture {
            let mut c = capture.borrow_mut();
            let key = fingerprint(sample);
            if let Some((_, t, y)) = c.recent.iter().rev().find(|(k, _, _)| *k == key).cloned() {
                c.rows.push((t, y));
            }
        }
    }
}

// ---- the distribution of a run ------------------------------------------------------------------

/// n(x) at each row of a run, with the rates it came from: what the page draws.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Distribution {
    pub bins: usize,
    /// Bin width [m].
    pub dx: f64,
    /// h [m].
    pub h: f64,
    /// The run's row times [s].
    pub time: Vec<f64>,
    /// The lowest bin's position at each row [m]: row r's bins sit at x_start[r] + i·dx.
    pub x_start: Vec<f64>,
    /// n at each row, bins in increasing x (rows × bins, row-major).
    pub n: Vec<f64>,
    /// Points x [m] and the rates there at α = 1 [1/s]: f(x) and g(x).
    pub rate_x: Vec<f64>,
    pub rate_f: Vec<f64>,
    pub rate_g: Vec<f64>,
}

/// Most values (rows × bins) a distribution may hold: 160 MB of f64.
pub const MAX_DISTRIBUTION_VALUES: f64 = 2e7;

/// Run a Huxley scenario and return the distribution n(x) at each of its rows (with the run).
pub fn distribution(scenario: &crate::scenario::Scenario) -> Result<(Distribution, crate::output::Run)> {
    let crate::scenario::Model::Huxley(params) = &scenario.model else {
        return Err(crate::error::Error::InvalidField {
            field: "model.type".into(),
            value: "not \"huxley\"".into(),
            unit: "",
            allowed: "must be \"huxley\": only Huxley's model has a cross-bridge distribution".into(),
        });
    };
    // every row's bins are kept: bound their number before the run
    let rows = match scenario.integrator {
        crate::scenario::Integrator::Euler { dt } | crate::scenario::Integrator::Rk4 { dt } => {
            let stride = scenario.output_dt.map_or(1.0, |o| (o / dt).round().max(1.0));
            (scenario.t_end / dt / stride).ceil() + 1.0
        }
        crate::scenario::Integrator::Dopri45 { .. } => (scenario.t_end / scenario.output_dt.unwrap_or(crate::scenario::DEFAULT_ADAPTIVE_OUTPUT_DT)).ceil() + 1.0,
    };
    if rows * params.bins as f64 > MAX_DISTRIBUTION_VALUES {
        return Err(crate::error::Error::InvalidField {
            field: "model.bins".into(),
            value: params.bins.to_string(),
            unit: "",
            allowed: format!(
                "times the run's {} output rows must be at most {} for the distribution; use fewer bins, a larger output_dt or a shorter t_end",
                crate::schema::format_number(rows),
                crate::schema::format_number(MAX_DISTRIBUTION_VALUES)
            ),
        });
    }
    let mut muscle = HuxleyMuscle::new(params);
    let capture = Rc::new(RefCell::new(Capture::default()));
    muscle.capture = Some(capture.clone());
    let shape = muscle.clone();
    let system = crate::systems::AnySystem::from_spec(&scenario.system, muscle.architecture());
    // (as the registered model: the drivers are not instantiated a second time for it)
    let run = crate::run::run(super::AnyMuscle::Huxley(muscle), system, &crate::run::RunOptions::of(scenario))?;
    let rows = std::mem::take(&mut capture.borrow_mut().rows);
    let time = run.column("time").unwrap_or(&[]).to_vec();
    let g = shape.grid;
    let (mut x_start, mut n) = (Vec::with_capacity(time.len()), Vec::with_capacity(time.len() * g.bins));
    // each row's states, matched by time (a row the recorder dropped has none)
    let mut k = 0;
    for &t in &time {
        while k + 1 < rows.len() && rows[k].0 < t {
            k += 1;
        }
        let y = rows.get(k).filter(|r| r.0 == t).map(|r| r.1.as_slice());
        let Some(y) = y else {
            x_start.push(f64::NAN);
            n.extend(std::iter::repeat_n(f64::NAN, g.bins));
            continue;
        };
        // the bins in increasing x: from the first that wrapped, round the period
        let (_, first) = g.layout(shape.sliding(y[1]));
        let first = first % g.bins;
        x_start.push(g.position(first, shape.sliding(y[1])));
        n.extend((0..g.bins).map(|i| y[2 + (first + i) % g.bins]));
    }
    let (rate_x, (rate_f, rate_g)): (Vec<f64>, (Vec<f64>, Vec<f64>)) = (0..=400)
        .map(|i| {
            let x = g.x_min + g.length * i as f64 / 400.0;
            (x, shape.kinetics.rates(1.0, x))
        })
        .unzip();
    Ok((Distribution { bins: g.bins, dx: g.dx, h: params.h, time, x_start, n, rate_x, rate_f, rate_g }, run))
}
