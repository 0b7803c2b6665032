//! Time integrators on a state of any size: forward Euler (the course), classical RK4, and
//! adaptive Dormand–Prince 5(4) with a 5th-order dense output (two extra stages on top of
//! Shampine's 4th-order one). Each keeps its stages in buffers made once per run, so a step
//! allocates nothing.

use crate::math::{larger, smaller};
use serde::Serialize;

/// A first-order ODE y' = f(t, y) on `dim()` states.
pub trait Ode {
    /// Number of states.
    fn dim(&self) -> usize;
    /// Leading states that control the adaptive step (the rest are quadratures).
    fn error_dim(&self) -> usize {
        self.dim()
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]);
}

/// Counts reported in a run's summary.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct StepStats {
    pub accepted_steps: u64,
    pub rejected_steps: u64,
    pub rhs_evaluations: u64,
    /// Smallest and largest accepted step [s].
    pub min_step: f64,
    pub max_step: f64,
}

impl StepStats {
    fn record(&mut self, h: f64) {
        if self.accepted_steps == 0 {
            self.min_step = h;
            self.max_step = h;
        } else {
            self.min_step = smaller(self.min_step, h);
            self.max_step = larger(self.max_step, h);
        }
        self.accepted_steps += 1;
    }
}

/// out = y + h·Σ c_j·k_j, each sum in the order given. Generic in the number of terms and
/// always inlined, so that the coefficients (constants at every call) fold in.
#[inline(always)]
fn axpy<const T: usize>(out: &mut [f64], y: &[f64], h: f64, coefficients: [f64; T], stages: [&[f64]; T]) {
    let n = out.len();
    let (y, stages) = (&y[..n], stages.map(|k| &k[..n]));
    for i in 0..n {
        let mut sum = 0.0;
        for j in 0..T {
            sum += coefficients[j] * stages[j][i];
        }
        out[i] = y[i] + h * sum;
    }
}

/// One forward-Euler step in place: y ← y + h·f(t, y).
pub fn euler_step(ode: &mut impl Ode, t: f64, y: &mut [f64], h: f64, stats: &mut StepStats) {
    let mut slope = vec![0.0; y.len()];
    ode.rhs(t, y, &mut slope);
    euler_advance(y, h, &slope, stats);
}

/// The forward-Euler update y ← y + h·slope, for a slope f(t, y) already at hand (the driver
/// reuses the one it evaluated for the output row).
#[inline]
pub fn euler_advance(y: &mut [f64], h: f64, slope: &[f64], stats: &mut StepStats) {
    stats.rhs_evaluations += 1;
    stats.record(h);
    for (x, dx) in y.iter_mut().zip(slope) {
        *x += h * dx;
    }
}

/// Classical Runge–Kutta 4, with its stage buffers.
#[derive(Clone, Debug)]
pub struct Rk4 {
    k: [Vec<f64>; 4],
    stage: Vec<f64>,
}

impl Rk4 {
    pub fn new(dim: usize) -> Self {
        Rk4 { k: std::array::from_fn(|_| vec![0.0; dim]), stage: vec![0.0; dim] }
    }

    /// One step of size h in place.
    pub fn step(&mut self, ode: &mut impl Ode, t: f64, y: &mut [f64], h: f64, stats: &mut StepStats) {
        self.stages(ode, t, y, h, t + h, stats);
    }

    /// One step onto a jump of the right-hand side at t + h: its last stage sees that time
    /// from the left.
    pub fn step_onto_jump(&mut self, ode: &mut impl Ode, t: f64, y: &mut [f64], h: f64, stats: &mut StepStats) {
        self.stages(ode, t, y, h, (t + h).next_down(), stats);
    }

    fn stages(&mut self, ode: &mut impl Ode, t: f64, y: &mut [f64], h: f64, t_last_stage: f64, stats: &mut StepStats) {
        let [k1, k2, k3, k4] = &mut self.k;
        let stage = &mut self.stage;
        ode.rhs(t, y, k1);
        axpy(stage, y, 0.5 * h, [1.0], [k1]);
        ode.rhs(t + 0.5 * h, stage, k2);
        axpy(stage, y, 0.5 * h, [1.0], [k2]);
        ode.rhs(t + 0.5 * h, stage, k3);
        axpy(stage, y, h, [1.0], [k3]);
        ode.rhs(t_last_stage, stage, k4);
        stats.rhs_evaluations += 4;
        stats.record(h);
        axpy(stage, y, h / 6.0, [1.0, 2.0, 2.0, 1.0], [k1, k2, k3, k4]);
        crate::math::copy_small(y, stage);
    }
}

// Dormand–Prince 5(4) tableau
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A2: [f64; 1] = [1.0 / 5.0];
const A3: [f64; 2] = [3.0 / 40.0, 9.0 / 40.0];
const A4: [f64; 3] = [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0];
const A5: [f64; 4] = [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0];
const A6: [f64; 5] = [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0];
/// 5th-order weights (also row 7 of A: the FSAL stage).
const B: [f64; 7] = [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0];
/// Error weights: 5th-order minus embedded 4th-order.
const E: [f64; 7] = [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];
/// Dense output: y(t + θh) = y + h Σ_i k_i Σ_j P[i][j] θ^(j+1) (Shampine 1986, as in SciPy's RK45).
const P: [[f64; 4]; 7] = [
    [1.0, -8048581381.0 / 2820520608.0, 8663915743.0 / 2820520608.0, -12715105075.0 / 11282082432.0],
    [0.0, 0.0, 0.0, 0.0],
    [0.0, 131558114200.0 / 32700410799.0, -68118460800.0 / 10900136933.0, 87487479700.0 / 32700410799.0],
    [0.0, -1754552775.0 / 470086768.0, 14199869525.0 / 1410260304.0, -10690763975.0 / 1880347072.0],
    [0.0, 127303824393.0 / 49829197408.0, -318862633887.0 / 49829197408.0, 701980252875.0 / 199316789632.0],
    [0.0, -282668133.0 / 205662961.0, 2019193451.0 / 616988883.0, -1453857185.0 / 822651844.0],
    [0.0, 40617522.0 / 29380423.0, -110615467.0 / 29380423.0, 69997945.0 / 29380423.0],
];

/// The step-size factor 0.9·error^(−1/5), limited to [0.2, 3].
///
/// Growth is held to 3× per step (not the 5–10× of textbook codes): a Millard fiber at low
/// activation is stiff, and there the embedded estimate of a step that grew 5× can be a third of
/// its true error (measured: the start of an isometric run; the error then decays, but it is
/// the run's largest).
///
/// The fifth root is found with IEEE-exact operations only (no `powf`, whose last bit differs
/// between the native libm and wasm's), so native and wasm runs take identical steps: a first
/// estimate from the binary exponent and a polynomial in the mantissa, then two Newton steps.
/// (Once per step attempt, so it is kept short: each Newton step costs a division.)
fn step_factor(error: f64) -> f64 {
    // outside this range the limits apply: (0.9/3)^5 and (0.9/0.2)^5
    if error <= 2.43e-3 {
        return MAX_GROWTH;
    }
    if error >= 1845.28125 {
        return 0.2;
    }
    // error = 2^e·m, m in [1, 2), e = 5q + r: error^(1/5) = 2^q · 2^(r/5) · m^(1/5)
    let bits = error.to_bits();
    let e = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let m = f64::from_bits((bits & ((1u64 << 52) - 1)) | (1023u64 << 52));
    let (q, r) = (e.div_euclid(5), e.rem_euclid(5) as usize);
    let two_to_q = f64::from_bits(((q + 1023) as u64) << 52);
    // m^(1/5) to 1.1e-5: the degree-4 Chebyshev interpolant on [1, 2], in power form
    const M: [f64; 5] = [0.6850471376669169, 0.4785560306312651, -0.21953238857317428, 0.06379713899935584, -0.007857161925787611];
    const TWO_TO_FIFTHS: [f64; 5] = [1.0, 1.148698354997035, 1.3195079107728942, 1.515716566510398, 1.7411011265922482];
    let mantissa_root = M[0] + m * (M[1] + m * (M[2] + m * (M[3] + m * M[4])));
    let mut root = two_to_q * TWO_TO_FIFTHS[r] * mantissa_root;
    // Newton on root^5 = error: relative error 1.1e-5 → 2.4e-10 → 1e-19 (below rounding)
    for _ in 0..2 {
        root = 0.8 * root + 0.2 * error / (root * root * root * root);
    }
    (0.9 / root).clamp(0.2, MAX_GROWTH)
}

/// Largest factor by which one step may grow over the last.
const MAX_GROWTH: f64 = 3.0;

/// Nodes of the two extra stages of the 5th-order continuous extension (fractions of the step).
const EXTENSION_NODES: [f64; 2] = [1.0 / 3.0, 2.0 / 3.0];
/// The 5th-order continuous extension y(t0 + θh) = y0 + Σ_m q_m θ^(m+1), q_m = Σ_k Q[m][k]·d_k,
/// with the data d = (y1 − y0, h·f(0), h·f(1), h·f(⅓), h·f(⅔)): the quintic whose derivative is
/// the quartic through the four slopes and whose integral over the step is y1 − y0. The slopes
/// inside are f at Shampine's 4th-order values there, whose O(h⁵) error enters only times h, so
/// the quintic is accurate to O(h⁶) (exact rationals from solving those five conditions).
const Q: [[f64; 5]; 5] = [
    [0.0, 1.0, 0.0, 0.0, 0.0],
    [30.0, -13.0 / 2.0, -13.0 / 4.0, -27.0 / 4.0, -27.0 / 2.0],
    [-110.0, 67.0 / 4.0, 49.0 / 4.0, 135.0 / 4.0, 189.0 / 4.0],
    [135.0, -18.0, -63.0 / 4.0, -189.0 / 4.0, -54.0],
    [-54.0, 27.0 / 4.0, 27.0 / 4.0, 81.0 / 4.0, 81.0 / 4.0],
];

/// The last accepted Dormand–Prince step, kept for dense output on [t0, t0 + h].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DopriStep {
    pub t0: f64,
    pub h: f64,
}

/// Adaptive Dormand–Prince 5(4) with a mixed absolute/relative max-norm error test. It holds
/// its stages and the last accepted step (`y0` → `y1`), which the dense output reads.
#[derive(Clone, Debug)]
pub struct Dopri45 {
    pub tolerance: f64,
    pub max_step: f64,
    /// The next step to try [s] (0 = pick one from the first derivative).
    pub next_step: f64,
    pub stats: StepStats,
    /// The time of the stored last stage, when it can start the next step (first same as last).
    fsal: Option<f64>,
    k: [Vec<f64>; 7],
    stage: Vec<f64>,
    y0: Vec<f64>,
    y1: Vec<f64>,
    step: DopriStep,
    /// Coefficients q of the 5th-order extension of the last step, once made (five rows of n),
    /// and the slopes at its two inner nodes.
    quintic: Vec<f64>,
    quintic_made: bool,
    inner: [Vec<f64>; 2],
}

/// Smallest step before the integrator gives up [s].
pub const MIN_STEP: f64 = 1e-14;

impl Dopri45 {
    pub fn new(dim: usize, tolerance: f64, max_step: f64) -> Self {
        let zeros = || vec![0.0; dim];
        Dopri45 {
            tolerance,
            max_step,
            next_step: 0.0,
            stats: StepStats::default(),
            fsal: None,
            k: std::array::from_fn(|_| zeros()),
            stage: zeros(),
            y0: zeros(),
            y1: zeros(),
            step: DopriStep::default(),
            quintic: vec![0.0; 5 * dim],
            quintic_made: false,
            inner: [zeros(), zeros()],
        }
    }

    /// Start afresh after a discontinuity in the right-hand side: forget the stored derivative
    /// and pick the next step from the derivative after the jump, not from the steps before it.
    pub fn reset(&mut self) {
        self.fsal = None;
        self.next_step = 0.0;
    }

    /// The end state of the last accepted step.
    pub fn end_state(&self) -> &[f64] {
        &self.y1
    }

    /// Take one accepted step from (t, y) not past `t_limit`. `None` when the step would have
    /// to shrink below [`MIN_STEP`] (reported by the caller as a failure).
    pub fn step(&mut self, ode: &mut impl Ode, t: f64, y: &[f64], t_limit: f64) -> Option<DopriStep> {
        let error_n = ode.error_dim();
        match self.fsal {
            // the last stage of the step before is this step's first
            Some(t_prev) if t_prev == t => self.k.swap(0, 6),
            _ => {
                ode.rhs(t, y, &mut self.k[0]);
                self.stats.rhs_evaluations += 1;
            }
        }
        if self.next_step <= 0.0 {
            self.next_step = self.initial_step(y, error_n, t_limit - t);
        }
        let mut h = self.next_step.min(self.max_step);
        let stage = &mut self.stage;
        loop {
            let remaining = t_limit - t;
            let last = h >= remaining * (1.0 - 1e-12);
            if last {
                h = remaining;
            }
            let [k0, k1, k2, k3, k4, k5, k6] = &mut self.k;
            axpy(stage, y, h, [A2[0]], [k0]);
            ode.rhs(t + C[1] * h, stage, k1);
            axpy(stage, y, h, [A3[0], A3[1]], [k0, k1]);
            ode.rhs(t + C[2] * h, stage, k2);
            axpy(stage, y, h, [A4[0], A4[1], A4[2]], [k0, k1, k2]);
            ode.rhs(t + C[3] * h, stage, k3);
            axpy(stage, y, h, [A5[0], A5[1], A5[2], A5[3]], [k0, k1, k2, k3]);
            ode.rhs(t + C[4] * h, stage, k4);
            // a step cut at `t_limit` ends where the right-hand side may jump (an excitation
            // breakpoint): its last two stages see that time from the left, as the step does
            let t_end_stage = if last { t_limit.next_down() } else { t + h };
            axpy(stage, y, h, [A6[0], A6[1], A6[2], A6[3], A6[4]], [k0, k1, k2, k3, k4]);
            ode.rhs(t_end_stage, stage, k5);
            let y_new = &mut self.y1;
            axpy(y_new, y, h, [B[0], B[2], B[3], B[4], B[5]], [k0, k2, k3, k4, k5]);
            let t_new = if last { t_limit } else { t + h };
            ode.rhs(t_end_stage, y_new, k6);
            self.stats.rhs_evaluations += 6;

            // scaled max-norm of the embedded error estimate
            let k: [&[f64]; 7] = [k0, k1, k2, k3, k4, k5, k6];
            let mut error: f64 = 0.0;
            for i in 0..error_n {
                let estimate: f64 = h * (0..7).map(|s| E[s] * k[s][i]).sum::<f64>();
                let scale = self.tolerance * (1.0 + larger(y[i].abs(), y_new[i].abs()));
                error = larger(error, (estimate / scale).abs());
            }
            if !error.is_finite() {
                error = 1e10;
            }
            // step-size controller with safety factor and growth limits
            let factor = step_factor(error);
            if error <= 1.0 {
                self.stats.record(h);
                self.next_step = if last && h < self.next_step { self.next_step } else { h * factor };
                // (the last stage of a cut step is the left limit: not the next step's first)
                self.fsal = if last { None } else { Some(t_new) };
                crate::math::copy_small(&mut self.y0, y);
                self.step = DopriStep { t0: t, h };
                self.quintic_made = false;
                return Some(self.step);
            }
            self.stats.rejected_steps += 1;
            h *= factor.min(0.9);
            if h < MIN_STEP {
                return None;
            }
        }
    }

    fn theta(&self, t: f64) -> f64 {
        let DopriStep { t0, h } = self.step;
        if h > 0.0 {
            ((t - t0) / h).clamp(0.0, 1.0)
        } else {
            1.0
        }
    }

    /// Shampine's 4th-order continuous extension at fraction `theta` of the last step.
    fn shampine(&self, theta: f64, out: &mut [f64]) {
        let powers = [theta, theta * theta, theta * theta * theta, theta * theta * theta * theta];
        crate::math::copy_small(out, &self.y0);
        for (stage, k) in self.k.iter().enumerate() {
            let weight: f64 = (0..4).map(|j| P[stage][j] * powers[j]).sum();
            if weight != 0.0 {
                for (x, k) in out.iter_mut().zip(k) {
                    *x += self.step.h * weight * k;
                }
            }
        }
    }

    /// The 4th-order continuous extension at `t` in the last step (no further evaluations).
    pub fn interpolate_4th_order(&self, t: f64, out: &mut [f64]) {
        self.shampine(self.theta(t), out);
    }

    /// The solution at `t` in the last step from the 5th-order continuous extension: the
    /// step's own end values at its ends; inside, the first request costs two more evaluations
    /// of f (counted in the stats). Shampine's 4th-order extension alone is the larger error on
    /// a uniform output grid: 10–40× the error at the step ends, in the Millard runs.
    pub fn interpolate(&mut self, ode: &mut impl Ode, t: f64, out: &mut [f64]) {
        let theta = self.theta(t);
        if theta == 1.0 || t >= self.step.t0 + self.step.h {
            crate::math::copy_small(out, &self.y1);
            return;
        }
        if theta == 0.0 {
            crate::math::copy_small(out, &self.y0);
            return;
        }
        if !self.quintic_made {
            self.make_extension(ode);
            self.quintic_made = true;
        }
        let n = out.len();
        let q = &self.quintic;
        for i in 0..n {
            let sum = q[i] + theta * (q[n + i] + theta * (q[2 * n + i] + theta * (q[3 * n + i] + theta * q[4 * n + i])));
            out[i] = self.y0[i] + theta * sum;
        }
    }

    /// The coefficients q of the 5th-order extension (see [`Q`]).
    fn make_extension(&mut self, ode: &mut impl Ode) {
        let n = self.y0.len();
        let DopriStep { t0, h } = self.step;
        // (the stage buffer is free between steps)
        let (mut inner, mut at) = (std::mem::take(&mut self.inner), std::mem::take(&mut self.stage));
        for (node, slope) in EXTENSION_NODES.iter().zip(inner.iter_mut()) {
            self.shampine(*node, &mut at);
            ode.rhs(t0 + node * h, &at, slope);
        }
        self.stats.rhs_evaluations += 2;
        for i in 0..n {
            let data = [self.y1[i] - self.y0[i], h * self.k[0][i], h * self.k[6][i], h * inner[0][i], h * inner[1][i]];
            for (m, row) in Q.iter().enumerate() {
                self.quintic[m * n + i] = (0..5).map(|k| row[k] * data[k]).sum();
            }
        }
        (self.inner, self.stage) = (inner, at);
    }

    /// Hairer's starting-step heuristic from the first derivative.
    fn initial_step(&self, y: &[f64], n: usize, span: f64) -> f64 {
        let dy = &self.k[0];
        let (mut d0, mut d1): (f64, f64) = (0.0, 0.0);
        for i in 0..n {
            let scale = self.tolerance * (1.0 + y[i].abs());
            d0 = d0.max((y[i] / scale).abs());
            d1 = d1.max((dy[i] / scale).abs());
        }
        let h = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
        h.min(span.abs()).max(MIN_STEP * 10.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y' = −y (decay) and y'' = −y (oscillator), solutions e^(−t), cos t and sin t.
    struct Test;
    impl Ode for Test {
        fn dim(&self) -> usize {
            3
        }
        fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = -y[0];
            dy[1] = y[2];
            dy[2] = -y[1];
        }
    }

    fn start() -> Vec<f64> {
        vec![1.0, 1.0, 0.0]
    }

    fn error_at(t: f64, y: &[f64]) -> f64 {
        (y[0] - (-t).exp()).abs().max((y[1] - t.cos()).abs()).max((y[2] + t.sin()).abs())
    }

    fn fixed(rk4: bool, n: usize) -> f64 {
        let (mut y, h, mut stats) = (start(), 1.0 / n as f64, StepStats::default());
        let mut stepper = Rk4::new(3);
        for i in 0..n {
            if rk4 {
                stepper.step(&mut Test, i as f64 * h, &mut y, h, &mut stats);
            } else {
                euler_step(&mut Test, i as f64 * h, &mut y, h, &mut stats);
            }
        }
        error_at(1.0, &y)
    }

    #[test]
    fn step_factor_is_the_fifth_root_law() {
        for error in [2.5e-3, 1e-2, 0.1, 0.5, 1.0, 3.0, 100.0, 1800.0] {
            let exact = 0.9 * f64::powf(error, -0.2);
            assert!((step_factor(error) - exact).abs() < 1e-14 * exact, "{error}");
        }
        // densely over the whole range, across every binary exponent and mantissa
        let mut error = 2.44e-3;
        while error < 1845.0 {
            let exact = 0.9 * f64::powf(error, -0.2);
            assert!((step_factor(error) - exact).abs() < 1e-14 * exact, "{error}");
            error *= 1.0 + 1e-4 * std::f64::consts::PI;
        }
        assert_eq!(step_factor(0.0), MAX_GROWTH);
        assert_eq!(step_factor(2.4e-3), MAX_GROWTH);
        assert_eq!(step_factor(1e12), 0.2);
    }

    #[test]
    fn euler_and_rk4_converge_at_their_orders() {
        for (rk4, order) in [(false, 1.0), (true, 4.0)] {
            let (coarse, fine) = (fixed(rk4, 100), fixed(rk4, 200));
            let observed = (coarse / fine).log2();
            assert!((observed - order).abs() < 0.1, "order {observed}, expected {order}");
        }
    }

    #[test]
    fn dopri_meets_tolerance_and_dense_output_is_continuous() {
        for tolerance in [1e-6, 1e-9, 1e-12] {
            let mut integrator = Dopri45::new(3, tolerance, f64::INFINITY);
            let (mut t, mut y) = (0.0, start());
            let mut worst_dense: f64 = 0.0;
            let mut out = vec![0.0; 3];
            while t < 1.0 {
                let step = integrator.step(&mut Test, t, &y, 1.0).unwrap();
                // the continuous extension ends exactly on the step's end and tracks the solution inside
                integrator.interpolate(&mut Test, step.t0 + step.h, &mut out);
                assert_eq!(out, integrator.end_state());
                let tm = step.t0 + 0.5 * step.h;
                integrator.interpolate(&mut Test, tm, &mut out);
                worst_dense = worst_dense.max((out[0] - (-tm).exp()).abs()).max((out[1] - tm.cos()).abs());
                t = step.t0 + step.h;
                y.copy_from_slice(integrator.end_state());
            }
            let error = error_at(1.0, &y);
            assert!(error < 50.0 * tolerance, "tolerance {tolerance}: error {error}");
            assert!(worst_dense < 50.0 * tolerance, "tolerance {tolerance}: dense error {worst_dense}");
            assert!(integrator.stats.accepted_steps > 0 && integrator.stats.rhs_evaluations >= 6 * integrator.stats.accepted_steps);
        }
    }

    /// Local error of the continuous extensions at θ = 0.3 of one step of size h from t = 0.
    fn dense_errors(h: f64) -> (f64, f64) {
        let mut integrator = Dopri45::new(3, 1.0, f64::INFINITY);
        integrator.next_step = h;
        let step = integrator.step(&mut Test, 0.0, &start(), h).unwrap();
        assert_eq!(step.h, h);
        let t = 0.3 * h;
        let mut out = vec![0.0; 3];
        integrator.interpolate_4th_order(t, &mut out);
        let fourth = error_at(t, &out);
        integrator.interpolate(&mut Test, t, &mut out);
        let fifth = error_at(t, &out);
        // two more evaluations, made once per step
        integrator.interpolate(&mut Test, 0.6 * h, &mut out);
        assert_eq!(integrator.stats.rhs_evaluations, 7 + 2);
        (fourth, fifth)
    }

    #[test]
    fn the_dense_output_is_of_fifth_order() {
        // local errors O(h^(p+1)): halving h divides them by 2^(p+1)
        let (coarse, fine) = (dense_errors(0.2), dense_errors(0.1));
        let fifth = (coarse.1 / fine.1).log2();
        let fourth = (coarse.0 / fine.0).log2();
        assert!(fifth > 5.7, "5th-order extension: observed local order {fifth}");
        assert!((fourth - 5.0).abs() < 0.4, "Shampine's: observed local order {fourth}");
        assert!(fine.1 < 0.1 * fine.0, "{fine:?}");
        eprintln!("local error exponents (order + 1): 5th-order extension {fifth:.2}, Shampine's {fourth:.2}; errors at h = 0.1: {:.1e} vs {:.1e}", fine.1, fine.0);
    }
}
