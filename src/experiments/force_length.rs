//! Force-length: isometric contractions at lengths from 0.5 to 1.7 optimal fiber lengths. At
//! each length the relaxed muscle's force is the passive force; under full excitation its peak
//! less the passive force is the active force, plotted at the fiber length measured at the peak
//! (an elastic tendon lets the fiber shorten as force rises).

use super::{column, evenly, series, Curve, Outcome, Protocol, Trace};
use crate::activation::Excitation;
use crate::error::Result;
use crate::muscles::Muscle;
use crate::scenario::{Scenario, System};

pub const DESCRIPTION: &str = "isometric contractions from 0.5 to 1.7 optimal lengths: peak active and passive force against the model's force-length curves";

const DEFINITION: &str = "At each length the path is set where the relaxed fiber has that length (a length the model cannot start at is a row of NaN). The passive force is the tendon force of the relaxed muscle (excitation 0, the model's minimum activation); the active force is the peak tendon force under full excitation less the passive force. Both are taken along the fiber (÷ cos φ) and normalized to F0, and plotted at the fiber length measured at the peak. model_active and model_passive are the model's curves at that length.";

/// The protocol's run length [s]: long enough for the force to settle.
const DURATION: f64 = 1.0;

/// The lengths measured.
pub const LENGTHS: usize = 13;

pub fn run(base: &Scenario) -> Result<Outcome> {
    let outcome = run_part(base, 0..LENGTHS)?;
    if outcome.traces.is_empty() {
        return Err(crate::error::Error::Numerical { message: "the muscle cannot be set at any of the force-length experiment's lengths".into() });
    }
    Ok(outcome)
}

/// The lengths `range` (of 0..LENGTHS) alone: their rows, summaries and traces (see
/// [`super::Experiment::parts`]); a part of lengths the muscle cannot start at is rows of NaN.
pub fn run_part(base: &Scenario, range: std::ops::Range<usize>) -> Result<Outcome> {
    let protocol = Protocol::new(base);
    let (f0, lo) = (protocol.architecture.max_isometric_force, protocol.architecture.optimal_length);
    let all = evenly(0.5, 1.7, LENGTHS);
    let targets = all[range.start.min(LENGTHS)..range.end.clamp(range.start.min(LENGTHS), LENGTHS)].to_vec();
    let relaxed = Excitation::Step { t_on: 0.0, before: 0.0, value: 0.0 };
    let (mut measured_length, mut total, mut passive, mut active, mut norm_active, mut norm_passive, mut model_active, mut model_passive) = (vec![], vec![], vec![], vec![], vec![], vec![], vec![], vec![]);
    let (mut summaries, mut traces) = (Vec::new(), Vec::new());
    for &target in &targets {
        let system = System::Isometric { musculotendon_length: Some(protocol.rest_path(target)) };
        // a length the model cannot start at (the course muscle starts at its optimal length,
        // so its path must be longer than that) is a row of NaN, not the end of the experiment
        let (rest, run) = match (protocol.simulate(system.clone(), Some(relaxed.clone()), 0.05), protocol.simulate(system, Some(Excitation::default()), DURATION)) {
            (Ok(rest), Ok(run)) => (rest, run),
            (Err(error), _) | (_, Err(error)) if matches!(error, crate::error::Error::InvalidField { .. }) => {
                for values in [&mut measured_length, &mut total, &mut passive, &mut active, &mut norm_active, &mut norm_passive, &mut model_active, &mut model_passive] {
                    values.push(f64::NAN);
                }
                continue;
            }
            (Err(error), _) | (_, Err(error)) => return Err(error),
        };
        let s = &run.summary;
        let passive_force = *series(&rest, "tendon_force").last().unwrap_or(&f64::NAN);
        let time = series(&run, "time");
        let at_peak = time.partition_point(|&t| t < s.time_of_peak_force).min(time.len() - 1);
        let fiber = series(&run, "muscle_length")[at_peak];
        let (rest_fiber, cos_peak) = (*series(&rest, "muscle_length").last().unwrap_or(&fiber), protocol.muscle.cos_pennation(fiber));
        let (fl, fpe) = protocol.muscle.force_length(fiber / lo);
        measured_length.push(fiber / lo);
        total.push(s.peak_tendon_force);
        passive.push(passive_force);
        active.push(s.peak_tendon_force - passive_force);
        norm_active.push(s.peak_tendon_force / (f0 * cos_peak) - passive_force / (f0 * protocol.muscle.cos_pennation(rest_fiber)));
        norm_passive.push(passive_force / (f0 * protocol.muscle.cos_pennation(rest_fiber)));
        model_active.push(fl);
        model_passive.push(fpe);
        summaries.push(s.clone());
        traces.push(Trace { label: format!("{target:.1} l_opt"), run });
    }
    let lengths = evenly(0.4, 1.8, 141);
    let (fl, fpe): (Vec<f64>, Vec<f64>) = lengths.iter().map(|&l| protocol.muscle.force_length(l)).unzip();
    Ok(Outcome {
        name: "force-length",
        definition: DEFINITION,
        table: vec![
            column("target_norm_length", "l_opt", targets),
            column("norm_fiber_length", "l_opt", measured_length),
            column("peak_force", "N", total),
            column("passive_force", "N", passive),
            column("active_force", "N", active),
            column("norm_active_force", "F0", norm_active),
            column("norm_passive_force", "F0", norm_passive),
            column("model_active", "F0", model_active),
            column("model_passive", "F0", model_passive),
        ],
        plots: vec![("norm_fiber_length", "norm_active_force"), ("norm_fiber_length", "norm_passive_force")],
        curves: vec![
            Curve { name: "active force-length", x_name: "norm_fiber_length", x_unit: "l_opt", y_name: "norm_active_force", y_unit: "F0", x: lengths.clone(), y: fl },
            Curve { name: "passive force-length", x_name: "norm_fiber_length", x_unit: "l_opt", y_name: "norm_passive_force", y_unit: "F0", x: lengths, y: fpe },
        ],
        summaries,
        traces,
    })
}
