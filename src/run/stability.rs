//! The stability watch: a fixed-step solution watched, step by step, for the signatures of an
//! explicit integrator past its stability limit, with a step suggested from the stiffness.

use super::Simulation;
use crate::integrate::Ode;
use crate::muscles::Muscle;
use crate::schema::{format_number, round_to_digits};
use crate::systems::System;

/// Watches a fixed-step solution, step by step, for the signatures of an explicit integrator
/// past its stability limit, which are never physics (a resolved solution changes smoothly over
/// many steps):
/// - the tendon force is *rough*: its step-to-step changes flip sign or spike, so that the
///   second differences outweigh the first (Σ|Δ²F| ≥ 1.2·Σ|ΔF| over the last 12 steps, with
///   changes above 5 % of F0max on average). Forward Euler on a stiff tendon zig-zags
///   (1 + λ·dt < −1) and gives 1.8; a tendon snapping slack and taut every few steps gives ~2;
///   a resolved oscillation of period P steps gives 2·sin(π/P), below 1.2 for P > 4.5 steps;
/// - the tendon force grows geometrically, each change ≥ 1.5 × the previous for 6 steps
///   (RK4 past its real-axis limit λ·dt < −2.785 grows without changing sign).
pub(super) struct StabilityWatch {
    /// Mean change below which nothing is flagged (5 % of F0max) [N].
    threshold: f64,
    dt: f64,
    euler: bool,
    previous: Option<f64>,
    /// The last step-to-step changes of the tendon force, each stored twice (at i and
    /// i + WINDOW) so that the window, oldest first, is always one contiguous slice.
    changes: [f64; 2 * Self::WINDOW],
    /// How many changes have been seen, and where the next one goes.
    seen: usize,
    /// The index (in `seen`'s count) of the last change larger than `threshold`: both
    /// signatures need one in the window, so most steps end at that check.
    last_large: Option<usize>,
    /// The last states, for the stiffness estimate in the note: a ring, the i-th state stored
    /// in slot i % (WINDOW + 1) (a fixed array: a deque's bookkeeping cost more than the
    /// copy, every step).
    states: Vec<(f64, Vec<f64>)>,
    /// How many states have been stored.
    stored: usize,
    /// The state at t = 0 (the slack start of the course model is its stiffest point).
    initial: Vec<f64>,
}

impl StabilityWatch {
    /// Steps looked back over.
    const WINDOW: usize = 12;
    /// Σ|Δ²F| / Σ|ΔF| at or above which the force is too rough to be resolved.
    const ROUGHNESS: f64 = 1.2;
    /// Consecutive growing changes (each ≥ 1.5 × the previous) that mark a blow-up.
    const GROWTH: usize = 6;

    /// Start from the initial state `y0` and its tendon force.
    pub(super) fn new(max_isometric_force: f64, dt: f64, euler: bool, y0: &[f64], force0: f64) -> Self {
        StabilityWatch {
            threshold: 0.05 * max_isometric_force,
            dt,
            euler,
            previous: Some(force0),
            changes: [0.0; 2 * Self::WINDOW],
            seen: 0,
            last_large: None,
            states: vec![(0.0, y0.to_vec()); Self::WINDOW + 1],
            stored: 1,
            initial: y0.to_vec(),
        }
    }

    /// The time of the last state before the watched changes: what came after is suspect.
    fn trusted_time(&self) -> f64 {
        // the oldest state kept; changes[k] is the change from the k-th oldest state to the next
        let oldest = if self.stored <= Self::WINDOW + 1 { 0 } else { self.stored % (Self::WINDOW + 1) };
        self.states[oldest].0
    }

    /// Record the tendon force after a step to (t, y). When the solution is unstable: the note
    /// and the time after which the recorded rows are not to be trusted.
    pub(super) fn observe<M: Muscle, S: System>(&mut self, sim: &Simulation<M, S>, t: f64, y: &[f64], force: f64) -> Option<(String, f64)> {
        // the states around the window's changes: one more than there are changes
        let slot = &mut self.states[self.stored % (Self::WINDOW + 1)];
        slot.0 = t;
        crate::math::copy_small(&mut slot.1, y);
        self.stored += 1;
        let previous = self.previous.replace(force)?;
        let (slot, change) = (self.seen % Self::WINDOW, force - previous);
        self.changes[slot] = change;
        self.changes[slot + Self::WINDOW] = change;
        if change.abs() > self.threshold {
            self.last_large = Some(self.seen);
        }
        self.seen += 1;
        let n = self.seen.min(Self::WINDOW);
        // a mean change above the threshold, or a growing run ending above it, needs one
        // change above it among the last n
        if self.last_large.is_none_or(|i| i < self.seen - n) {
            return None;
        }
        let changes = &self.changes[(self.seen - n) % Self::WINDOW..][..n];
        let first: f64 = changes.iter().map(|d| d.abs()).sum();
        let second = || changes.windows(2).map(|w| (w[1] - w[0]).abs()).sum::<f64>();
        // (from 6 changes on: a zig-zag scores 2·(n − 1)/n ≥ 1.67 already)
        if n >= 6 && first > self.threshold * n as f64 && second() >= Self::ROUGHNESS * first {
            let second = second();
            let what = format!("the tendon force jumps back and forth from step to step (second differences {:.1} × the first over {n} steps)", second / first);
            return Some((self.note(sim, t, &what), self.trusted_time()));
        }
        let growing = changes
            .windows(2)
            .rev()
            .take_while(|w| w[0] * w[1] > 0.0 && w[1].abs() > self.threshold && w[1].abs() >= 1.5 * w[0].abs())
            .count();
        if growing >= Self::GROWTH {
            let ratio = (changes[n - 1] / changes[n - 1 - growing]).abs().powf(1.0 / growing as f64);
            let what = format!("the tendon force grows geometrically (×{ratio:.2} per step for {growing} steps)");
            return Some((self.note(sim, t, &what), self.trusted_time()));
        }
        None
    }

    fn method(&self) -> &'static str {
        if self.euler { "forward Euler" } else { "RK4" }
    }

    /// The note, with a step suggested from the stiffness: the largest |λ| of the Jacobian over
    /// the recent states; forward Euler is stable for |λ|·dt < 2, RK4 for < 2.785 (real λ).
    fn note<M: Muscle, S: System>(&self, sim: &Simulation<M, S>, t: f64, what: &str) -> String {
        let rho = self.states[..self.stored.min(Self::WINDOW + 1)].iter().map(|(t, y)| stiffness(sim, *t, y)).fold(stiffness(sim, 0.0, &self.initial), f64::max);
        let rho = if rho.is_finite() { rho } else { 0.0 };
        // a model may be stiffer later in the run than anywhere it has been (the course model
        // when the tendon is just taut at full activation)
        let rho = rho.max(sim.muscle.stiffness_bound());
        let limit = if self.euler { 2.0 } else { 2.785 };
        let (scale, suggested) = if rho.is_finite() && rho * self.dt > 0.5 * limit {
            (format!(" (its fastest time scale is about {} s)", format_number(round_to_digits(1.0 / rho, 2))), round_down(0.5 * limit / rho))
        } else {
            (String::new(), round_down(0.1 * self.dt))
        };
        format!(
            "{what} at t = {} s: {} is unstable with dt = {} s for this system{scale}; use dt ≤ {} s or the dopri45 integrator",
            format_number(round_to_digits(t, 6)),
            self.method(),
            format_number(self.dt),
            format_number(suggested.min(round_down(0.5 * self.dt)))
        )
    }

    pub(super) fn non_finite_note<M: Muscle, S: System>(&self, sim: &Simulation<M, S>, t: f64) -> String {
        self.note(sim, t, "the solution became non-finite")
    }
}

/// Spectral radius of the Jacobian of the dynamic states (not the work quadratures) at (t, y)
/// [1/s]: central differences, then power iteration ‖Jᵏv‖^(1/k).
pub(super) fn stiffness<M: Muscle, S: System>(sim: &Simulation<M, S>, t: f64, y: &[f64]) -> f64 {
    let mut sim = sim.clone();
    let (n, dim) = (sim.work_index, sim.dim());
    let mut jacobian = vec![vec![0.0; n]; n];
    let (mut f_up, mut f_down) = (vec![0.0; dim], vec![0.0; dim]);
    for j in 0..n {
        let h = 1e-6 * y[j].abs() + 1e-9;
        let (mut up, mut down) = (y.to_vec(), y.to_vec());
        up[j] += h;
        down[j] -= h;
        sim.rhs(t, &up, &mut f_up);
        sim.rhs(t, &down, &mut f_down);
        for i in 0..n {
            jacobian[i][j] = (f_up[i] - f_down[i]) / (2.0 * h);
        }
    }
    let mut v: Vec<f64> = (0..n).map(|i| 1.0 + 0.1 * i as f64).collect();
    let mut w = vec![0.0; n];
    let (mut log_growth, mut iterations) = (0.0, 0);
    for _ in 0..60 {
        for i in 0..n {
            w[i] = (0..n).map(|j| jacobian[i][j] * v[j]).sum();
        }
        let (norm_v, norm_w) = (v.iter().map(|x| x * x).sum::<f64>().sqrt(), w.iter().map(|x| x * x).sum::<f64>().sqrt());
        if !(norm_w > 0.0 && norm_w.is_finite() && norm_v > 0.0) {
            break;
        }
        log_growth += (norm_w / norm_v).ln();
        iterations += 1;
        for i in 0..n {
            v[i] = w[i] / norm_w;
        }
    }
    if iterations == 0 { 0.0 } else { (log_growth / iterations as f64).exp() }
}

/// `x` rounded down to one significant digit (0.00037 → 0.0003).
pub(super) fn round_down(x: f64) -> f64 {
    if x <= 0.0 || !x.is_finite() {
        return x;
    }
    let k = x.log10().floor();
    if k.abs() > 22.0 {
        let scale = 10f64.powf(k);
        return (x / scale * (1.0 + 1e-12)).floor() * scale;
    }
    // d·10^k as the f64 nearest to it (what "3e-4" parses to, not 0.00030000000000000003): one
    // correctly rounded product or quotient of exact values, as 10^|k| is exact up to 10^22.
    // (formatting and parsing it again would pull core's float parser into the wasm)
    let power = 10f64.powi(k.abs() as i32);
    let digit = if k >= 0.0 { x / power } else { x * power };
    let digit = (digit * (1.0 + 1e-12)).floor();
    if k >= 0.0 { digit * power } else { digit / power }
}

#[cfg(test)]
mod tests {
    use super::round_down;

    /// The old definition: one significant digit, rounded down, through its shortest text.
    fn round_down_by_text(x: f64) -> f64 {
        let scale = 10f64.powf(x.log10().floor());
        let rounded = (x / scale * (1.0 + 1e-12)).floor() * scale;
        format!("{rounded:.0e}").parse().unwrap_or(rounded)
    }

    #[test]
    fn round_down_keeps_one_digit_as_its_text_would() {
        assert_eq!(round_down(3.7e-4), 3e-4);
        assert_eq!(round_down(9.99e-4), 9e-4);
        assert_eq!(round_down(1e-3), 1e-3);
        assert_eq!(round_down(0.3), 0.3);
        assert_eq!(round_down(25.0), 20.0);
        assert_eq!(round_down(1.0), 1.0);
        // bit for bit the nearest f64 to the digit's text, over 20 decades
        let mut x = 1.234e-12;
        while x < 1e8 {
            assert_eq!(round_down(x).to_bits(), round_down_by_text(x).to_bits(), "x = {x:e}");
            x *= 1.0173;
        }
    }
}
