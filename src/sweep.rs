//! Parameter sweeps: one scenario re-run over a list of values of one field.

use crate::error::{Error, Result};
use crate::output::{StopReason, WarningCode};
use crate::scenario::Scenario;
use serde::Serialize;

/// Most values one sweep may take.
pub const MAX_SWEEP_POINTS: usize = 10_000;

/// Summary figures of each run of a sweep, one entry per value. A value the swept field does
/// not take fails the whole sweep (it names the field); a valid point whose run cannot start
/// (no equilibrium, a load the muscle cannot hold) has NaN figures and its error. A figure a
/// system does not have (the mass's, on an isometric run) is NaN.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Sweep {
    /// The swept field (an alias such as `k_se`, a dotted path, or `tendon_stiffness` [N/m]).
    pub key: String,
    pub values: Vec<f64>,
    pub peak_muscle_power: Vec<f64>,
    pub peak_mass_power: Vec<f64>,
    pub power_amplification: Vec<f64>,
    pub muscle_work: Vec<f64>,
    pub peak_tendon_force: Vec<f64>,
    pub stop_time: Vec<f64>,
    /// Each run's stop reason (None where it could not run).
    pub stop_reason: Vec<Option<StopReason>>,
    /// Each run's warning codes.
    pub warnings: Vec<Vec<WarningCode>>,
    /// Why a point could not run (None where it ran).
    pub error: Vec<Option<String>>,
    /// The system's own summary figures (`Summary::figures`, e.g. `peak_joint_power`), one
    /// value per point, NaN where a point lacks the figure.
    pub figures: std::collections::BTreeMap<&'static str, Vec<f64>>,
}

pub use crate::map::TENDON_STIFFNESS_KEY;

/// The scenario with `key` (as in `--set`, or [`TENDON_STIFFNESS_KEY`]) set to `value`.
pub fn with_value(scenario: &Scenario, key: &str, value: f64) -> Result<Scenario> {
    if key == TENDON_STIFFNESS_KEY {
        scenario.with_tendon_stiffness(value)
    } else {
        scenario.with_number(key, value)
    }
}

/// Run `scenario` once per value of `key`: the map's one-axis case.
pub fn sweep(scenario: &Scenario, key: &str, values: &[f64]) -> Result<Sweep> {
    if values.len() > MAX_SWEEP_POINTS {
        return Err(Error::InvalidField {
            field: "sweep.values".into(),
            value: format!("{} values", values.len()),
            unit: "",
            allowed: format!("must have at most {MAX_SWEEP_POINTS} values"),
        });
    }
    let mut out = Sweep { key: key.to_string(), values: values.to_vec(), ..Sweep::default() };
    if values.is_empty() {
        return Ok(out);
    }
    let mut map = crate::map::map(scenario, &crate::map::Axis { key: key.to_string(), values: values.to_vec() }, None)?;
    let mut take = |name: &str| map.figures.remove(name).unwrap_or_default();
    out.peak_muscle_power = take("peak_muscle_power");
    out.peak_mass_power = take("peak_mass_power");
    out.power_amplification = take("power_amplification");
    out.muscle_work = take("muscle_work");
    out.peak_tendon_force = take("peak_tendon_force");
    out.stop_time = take("stop_time");
    // the system's own figures (the common ones are Summary fields, not `figures`)
    for name in crate::map::FIGURES {
        map.figures.remove(name);
    }
    out.figures = map.figures;
    out.stop_reason = map.stop_reason;
    out.warnings = map.warnings;
    out.error = map.error;
    Ok(out)
}
