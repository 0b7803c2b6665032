//! Parameter sweeps: one scenario re-run over a list of values of one field.

use crate::error::{Error, Result};
use crate::scenario::Scenario;
use serde::Serialize;

/// Most values one sweep may take.
pub const MAX_SWEEP_POINTS: usize = 10_000;

/// Summary figures of each run of a sweep, one entry per value.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Sweep {
    /// The swept field (an alias such as `k_se`, or a dotted path).
    pub key: String,
    pub values: Vec<f64>,
    pub peak_muscle_power: Vec<f64>,
    /// Zero for systems without a mass.
    pub peak_mass_power: Vec<f64>,
    pub power_amplification: Vec<f64>,
    pub muscle_work: Vec<f64>,
    pub peak_tendon_force: Vec<f64>,
    pub stop_time: Vec<f64>,
}

/// Run `scenario` once per value of `key` (as in `--set key=value`).
pub fn sweep(scenario: &Scenario, key: &str, values: &[f64]) -> Result<Sweep> {
    if values.len() > MAX_SWEEP_POINTS {
        return Err(Error::InvalidField {
            field: "sweep.values".into(),
            value: format!("{} values", values.len()),
            unit: "",
            allowed: format!("must have at most {MAX_SWEEP_POINTS} values"),
        });
    }
    let mut out = Sweep { key: key.to_string(), ..Sweep::default() };
    for &value in values {
        let run = crate::simulate(&scenario.with_number(key, value)?)?;
        let s = &run.summary;
        out.values.push(value);
        out.peak_muscle_power.push(s.peak_muscle_power);
        out.peak_mass_power.push(s.peak_mass_power.unwrap_or(0.0));
        out.power_amplification.push(s.power_amplification.unwrap_or(0.0));
        out.muscle_work.push(s.muscle_work);
        out.peak_tendon_force.push(s.peak_tendon_force);
        out.stop_time.push(s.stop_time);
    }
    Ok(out)
}
