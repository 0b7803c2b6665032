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

/// The key that sets the tendon stiffness [N/m] whichever the model (see
/// [`Scenario::with_tendon_stiffness`]).
pub const TENDON_STIFFNESS_KEY: &str = "tendon_stiffness";

/// The scenario with `key` (as in `--set`, or [`TENDON_STIFFNESS_KEY`]) set to `value`.
pub fn with_value(scenario: &Scenario, key: &str, value: f64) -> Result<Scenario> {
    if key == TENDON_STIFFNESS_KEY {
        scenario.with_tendon_stiffness(value)
    } else {
        scenario.with_number(key, value)
    }
}

/// Run `scenario` once per value of `key`.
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
        out.values.push(value);
        // a value the field does not take is the request's error; a run that cannot start is the point's
        let run = crate::simulate(&with_value(scenario, key, value)?);
        let (figures, stop, warnings, error) = match &run {
            Ok(run) => {
                let s = &run.summary;
                let figures = [s.peak_muscle_power, s.peak_mass_power.unwrap_or(f64::NAN), s.power_amplification.unwrap_or(f64::NAN), s.muscle_work, s.peak_tendon_force, s.stop_time];
                (figures, Some(s.stop_reason), s.warnings.iter().map(|w| w.code).collect(), None)
            }
            Err(e) => ([f64::NAN; 6], None, Vec::new(), Some(e.to_string())),
        };
        for (column, figure) in [&mut out.peak_muscle_power, &mut out.peak_mass_power, &mut out.power_amplification, &mut out.muscle_work, &mut out.peak_tendon_force, &mut out.stop_time].into_iter().zip(figures) {
            column.push(figure);
        }
        // the system's figures: a new name starts with NaN for the points before it
        let point = out.values.len() - 1;
        if let Ok(run) = &run {
            for (&name, &value) in &run.summary.figures {
                out.figures.entry(name).or_insert_with(|| vec![f64::NAN; point]).push(value);
            }
        }
        for values in out.figures.values_mut() {
            values.resize(point + 1, f64::NAN);
        }
        out.stop_reason.push(stop);
        out.warnings.push(warnings);
        out.error.push(error);
    }
    Ok(out)
}
