//! Activation: the course's analytic rise and OpenSim's first-order dynamics.
//!
//! Excitation `u` is the neural input in [0, 1]; activation `a` scales the active force.

use serde::Serialize;

/// The course's analytic activation for a step from 0 to full excitation at t = 0:
/// α(t) = 1 − e^(−t/τ). `tau` [s] must be positive (validated upstream).
#[inline]
pub fn course_activation(time: f64, tau: f64) -> f64 {
    if time <= 0.0 {
        return 0.0;
    }
    // crate::math::exp: the same bits natively and in wasm, and fast in wasm
    1.0 - crate::math::exp(-time / tau)
}

/// OpenSim 4.6's `MuscleFirstOrderActivationDynamicModel`.
///
/// da/dt = (u − a)/τ(u, a) with τ = τ_act·(0.5 + 1.5a) when u > a and
/// τ_deact/(0.5 + 1.5a) otherwise. Both `a` and `u` are clamped to [a_min, 1] first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FirstOrderActivation {
    /// Activation time constant [s] (0.010). Must be positive.
    pub tau_act: f64,
    /// Deactivation time constant [s] (0.040). Must be positive.
    pub tau_deact: f64,
    /// Lower bound on activation [-] (0.01). In [0, 1).
    pub minimum_activation: f64,
}

impl Default for FirstOrderActivation {
    fn default() -> Self {
        Self { tau_act: 0.010, tau_deact: 0.040, minimum_activation: 0.01 }
    }
}

impl FirstOrderActivation {
    /// The time constant of activation settling at full activation, τ_act·(0.5 + 1.5) [s]: the
    /// slowest decay rate an activating muscle ends on.
    pub fn time_constant_at_full_activation(&self) -> f64 {
        2.0 * self.tau_act
    }

    /// Clamp to the valid interval [a_min, 1].
    #[inline]
    pub fn clamp(&self, value: f64) -> f64 {
        value.clamp(self.minimum_activation, 1.0)
    }

    /// da/dt [1/s] at activation `activation` and excitation `excitation`.
    #[inline]
    pub fn derivative(&self, activation: f64, excitation: f64) -> f64 {
        let a = self.clamp(activation);
        let u = self.clamp(excitation);
        // the time constant depends on direction and on the current activation
        let tau = if u > a {
            self.tau_act * (0.5 + 1.5 * a)
        } else {
            self.tau_deact / (0.5 + 1.5 * a)
        };
        (u - a) / tau
    }
}

/// Excitation as a function of time. Values are in [0, 1]; times in s.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Excitation {
    /// `before` until `t_on`, then `value` (a step at t_on; at t_on itself the value is `value`).
    Step { t_on: f64, before: f64, value: f64 },
    /// `from` until `t_start`, linear to `to` at `t_stop`, then `to`.
    Ramp { t_start: f64, t_stop: f64, from: f64, to: f64 },
    /// `low`, with pulses of `high` lasting `width` every `period`, from `t_start`.
    PulseTrain { t_start: f64, period: f64, width: f64, low: f64, high: f64 },
}

impl Default for Excitation {
    fn default() -> Self {
        Excitation::Step { t_on: 0.0, before: 0.0, value: 1.0 }
    }
}

impl Excitation {
    /// Excitation at `time` [s].
    #[inline]
    pub fn at(&self, time: f64) -> f64 {
        match *self {
            Excitation::Step { t_on, before, value } => {
                if time >= t_on {
                    value
                } else {
                    before
                }
            }
            Excitation::Ramp { t_start, t_stop, from, to } => {
                if time <= t_start {
                    from
                } else if time >= t_stop {
                    to
                } else {
                    // t_stop > t_start is validated, so the division is safe
                    from + (to - from) * (time - t_start) / (t_stop - t_start)
                }
            }
            Excitation::PulseTrain { t_start, period, width, low, high } => {
                if time < t_start {
                    return low;
                }
                // the pulse that started last, by the same arithmetic as `breakpoints`, so that
                // the value changes exactly at the edges the integrator stops on
                let mut k = ((time - t_start) / period).floor();
                if time < pulse_start(t_start, period, k) {
                    k -= 1.0;
                } else if time >= pulse_start(t_start, period, k + 1.0) {
                    k += 1.0;
                }
                if time < pulse_start(t_start, period, k) + width {
                    high
                } else {
                    low
                }
            }
        }
    }

    /// Times in [0, t_end] where the excitation jumps or kinks; the adaptive
    /// integrator stops on them so no step straddles a discontinuity.
    pub fn breakpoints(&self, t_end: f64) -> Vec<f64> {
        let mut times = Vec::new();
        match *self {
            Excitation::Step { t_on, .. } => times.push(t_on),
            Excitation::Ramp { t_start, t_stop, .. } => times.extend([t_start, t_stop]),
            Excitation::PulseTrain { t_start, period, width, .. } => {
                // a pulse train may have many edges; cap to keep memory bounded
                let mut k = 0.0;
                while pulse_start(t_start, period, k) < t_end && times.len() < 200_000 {
                    let start = pulse_start(t_start, period, k);
                    times.extend([start, start + width]);
                    k += 1.0;
                }
            }
        }
        times.retain(|&t| t > 0.0 && t < t_end);
        times.sort_by(f64::total_cmp);
        times.dedup();
        times
    }
}

/// When pulse `k` (0, 1, …) of a pulse train starts [s]: one expression for both
/// [`Excitation::at`] and [`Excitation::breakpoints`] (a running sum would drift from it by ulps).
#[inline]
fn pulse_start(t_start: f64, period: f64, k: f64) -> f64 {
    t_start + k * period
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pulse_train_changes_exactly_at_its_breakpoints() {
        let train = Excitation::PulseTrain { t_start: 0.1, period: 0.2, width: 0.05, low: 0.0, high: 1.0 };
        let edges = train.breakpoints(10.0);
        assert_eq!(edges.len(), 100);
        for (i, &edge) in edges.iter().enumerate() {
            // on at even edges, off at odd ones: the new value from the edge on, the old one before
            let (before, after) = if i % 2 == 0 { (0.0, 1.0) } else { (1.0, 0.0) };
            assert_eq!(train.at(edge), after, "edge {i} at {edge}");
            assert_eq!(train.at(edge.next_down()), before, "just before edge {i} at {edge}");
        }
    }

    #[test]
    fn course_activation_closed_form() {
        assert_eq!(course_activation(0.0, 0.02), 0.0);
        assert!((course_activation(0.02, 0.02) - (1.0 - (-1.0f64).exp())).abs() < 1e-15);
    }

    #[test]
    fn first_order_uses_direction_dependent_tau() {
        let act = FirstOrderActivation::default();
        // rising from a = 0.01: tau = 0.010 * (0.5 + 0.015)
        let rate = act.derivative(0.01, 1.0);
        assert!((rate - 0.99 / (0.010 * 0.515)).abs() < 1e-9);
        // falling from a = 1: tau = 0.040 / 2
        let rate = act.derivative(1.0, 0.0);
        assert!((rate - (0.01 - 1.0) / 0.02).abs() < 1e-9);
    }
}
