//! Activation: the course's analytic rise and OpenSim's first-order dynamics.
//!
//! Excitation `u` is the neural input in [0, 1]; activation `a` scales the active force.

use crate::error::Result;
use crate::schema::{format_number, ObjectReader, Range};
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

/// The course model's activation for any excitation u(t): the linear first-order dynamics
/// τ·dα/dt = u − α, whose answer to a step from 0 to 1 at t = 0 is the assignment's
/// α(t) = 1 − e^(−t/τ). It is solved in closed form piece by piece between the excitation's
/// breakpoints (u constant, or linear on a ramp), so α is a function of time, not a state.
/// α starts at u just before t = 0 (the muscle at rest under its excitation before the run).
#[derive(Clone, Debug, PartialEq)]
pub struct CourseActivation {
    tau: f64,
    /// Per piece: its start time, α there, u there and du/dt on it.
    pieces: Vec<[f64; 4]>,
}

impl CourseActivation {
    pub fn new(excitation: &Excitation, tau: f64, t_end: f64) -> Self {
        let slope_at = |t: f64| match *excitation {
            Excitation::Ramp { t_start, t_stop, from, to } if t >= t_start && t < t_stop => (to - from) / (t_stop - t_start),
            _ => 0.0,
        };
        let mut pieces = Vec::new();
        let mut alpha = excitation.at(0.0f64.next_down());
        let starts = std::iter::once(0.0).chain(excitation.breakpoints(t_end));
        for start in starts {
            if let Some(&last) = pieces.last() {
                alpha = Self::on_piece(last, tau, start);
            }
            pieces.push([start, alpha, excitation.at(start), slope_at(start)]);
        }
        CourseActivation { tau, pieces }
    }

    /// α on one piece at time t.
    #[inline(always)]
    fn on_piece([start, alpha, u, slope]: [f64; 4], tau: f64, t: f64) -> f64 {
        let decay = crate::math::exp(-(t - start) / tau);
        if slope == 0.0 {
            // (the step from 0 to 1 at t = 0 gives 1 + (0 − 1)·e^(−t/τ), bit for bit 1 − e^(−t/τ))
            u + (alpha - u) * decay
        } else {
            // u = u0 + s·(t − t0): the particular answer u − s·τ plus the decaying difference
            (u + slope * (t - start)) - slope * tau + (alpha - u + slope * tau) * decay
        }
    }

    /// α(t) [-].
    #[inline(always)]
    pub fn at(&self, t: f64) -> f64 {
        if t <= 0.0 {
            return self.pieces[0][1];
        }
        let index = if self.pieces.len() == 1 { 0 } else { self.pieces.partition_point(|p| p[0] <= t).max(1) - 1 };
        Self::on_piece(self.pieces[index], self.tau, t)
    }
}

/// OpenSim 4.6's `MuscleFirstOrderActivationDynamicModel`.
///
/// da/dt = (u − a)/τ(u, a) with τ = τ_act·(0.5 + 1.5a) when u > a and
/// τ_deact/(0.5 + 1.5a) otherwise; a is clamped to [a_min, 1] and u to [0, 1] first.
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
    ///
    /// As OpenSim 4.6 does, only the activation is held to [a_min, 1]; the excitation is held to
    /// [0, 1], so an excitation below a_min drives the state below a_min (the force sees the
    /// clamped activation), and the next rise starts from there (measured against OpenSim's
    /// work loops, tests/data/opensim/workloop/).
    #[inline]
    pub fn derivative(&self, activation: f64, excitation: f64) -> f64 {
        let a = self.clamp(activation);
        let u = excitation.clamp(0.0, 1.0);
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
    /// The optional `excitation` field of a model (the default step when absent).
    pub fn read_optional(model: &mut ObjectReader) -> Result<Excitation> {
        match model.optional_child("excitation")? {
            Some(mut child) => Excitation::read(&mut child),
            None => Ok(Excitation::default()),
        }
    }

    /// Read an excitation object, with its defaults, units and ranges.
    pub fn read(reader: &mut ObjectReader) -> Result<Excitation> {
        let unit_range = Range::closed(0.0, 1.0);
        let time_range = Range::closed(0.0, 1e4);
        let excitation = match reader.tag("type", &crate::scenario::EXCITATION_TYPES)? {
            "step" => Excitation::Step {
                t_on: reader.number("t_on", 0.0, "s", time_range)?,
                before: reader.number("before", 0.0, "", unit_range)?,
                value: reader.number("value", 1.0, "", unit_range)?,
            },
            "ramp" => {
                let t_start = reader.number("t_start", 0.0, "s", time_range)?;
                let t_stop = reader.number("t_stop", 0.1, "s", time_range)?;
                if t_stop <= t_start {
                    return Err(reader.error("t_stop", t_stop, "s", format!("must be greater than t_start = {} s", format_number(t_start))));
                }
                Excitation::Ramp { t_start, t_stop, from: reader.number("from", 0.0, "", unit_range)?, to: reader.number("to", 1.0, "", unit_range)? }
            }
            _ => {
                let t_start = reader.number("t_start", 0.0, "s", time_range)?;
                let period = reader.number("period", 0.1, "s", Range::closed(1e-3, 1e4))?;
                let width = reader.number("width", 0.05, "s", Range::above(0.0, 1e4))?;
                if width >= period {
                    return Err(reader.error("width", width, "s", format!("must be less than period = {} s", format_number(period))));
                }
                Excitation::PulseTrain { t_start, period, width, low: reader.number("low", 0.0, "", unit_range)?, high: reader.number("high", 1.0, "", unit_range)? }
            }
        };
        reader.finish()?;
        Ok(excitation)
    }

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
        crate::math::sorted_times(times, t_end)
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
    fn course_activation_follows_any_excitation() {
        let tau = 0.02;
        // the assignment's step, bit for bit
        let step = CourseActivation::new(&Excitation::default(), tau, 1.0);
        for t in [0.0, 1e-4, 0.01, 0.02, 0.3, 1.0] {
            assert_eq!(step.at(t), course_activation(t, tau), "t = {t}");
        }
        // a pulse train and a ramp against forward Euler on τ·dα/dt = u − α with a tiny step
        for excitation in [
            Excitation::PulseTrain { t_start: 0.01, period: 0.05, width: 0.02, low: 0.1, high: 0.9 },
            Excitation::Ramp { t_start: 0.02, t_stop: 0.12, from: 0.2, to: 1.0 },
            Excitation::Step { t_on: 0.05, before: 0.3, value: 0.6 },
        ] {
            let closed = CourseActivation::new(&excitation, tau, 0.3);
            let (dt, mut alpha, mut t) = (1e-6, excitation.at(-1e-9), 0.0);
            let mut worst: f64 = 0.0;
            while t < 0.3 {
                // midpoint excitation: second order in dt across the ramp
                alpha += dt * (excitation.at(t + 0.5 * dt) - alpha) / tau;
                t += dt;
                worst = worst.max((closed.at(t) - alpha).abs());
            }
            assert!(worst < 1e-4, "{excitation:?}: {worst}");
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
        // falling from a = 1 toward u = 0 (not toward a_min: OpenSim 4.6 holds u to [0, 1] only,
        // as its work loops show, tests/experiments.rs): tau = 0.040 / 2
        let rate = act.derivative(1.0, 0.0);
        assert!((rate - (0.0 - 1.0) / 0.02).abs() < 1e-9);
        // below a_min the state falls on, at the rate a_min sets
        assert!((act.derivative(0.005, 0.0) - (0.0 - 0.01) / (0.040 / 0.515)).abs() < 1e-9);
    }
}
