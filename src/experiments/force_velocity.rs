//! Force-velocity: afterloaded isotonic contractions at loads from 0.05 to 0.95 F0 (Hill 1938).
//! The muscle is held at optimal fiber length until its tendon force reaches the load, then
//! shortens against it; the velocity is measured as a physiologist does, at the peak of the
//! musculotendon's shortening velocity after lift-off, with the fiber's velocity at that moment.

use super::{column, evenly, series, Curve, Outcome, Protocol, Trace};
use crate::activation::Excitation;
use crate::error::Result;
use crate::muscles::Muscle;
use crate::scenario::{Scenario, System};
use crate::systems::isotonic::IsotonicSpec;

pub const DESCRIPTION: &str = "afterloaded isotonic contractions at loads from 0.05 to 0.95 F0: the shortening velocity against the load, over the model's force-velocity curve";

const DEFINITION: &str = "Each load is lifted from optimal fiber length under full excitation. The velocity is taken at the peak of the musculotendon's shortening velocity after lift-off: the fiber's velocity at that moment (norm_fiber_velocity, in optimal lengths per second), the musculotendon's beside it. model_norm_velocity is the model's own force-velocity relation at the activation, fiber length and fiber force of that moment; the curve is that relation at full activation and optimal length.";

/// The protocol's run length [s].
const DURATION: f64 = 0.5;

/// The loads lifted.
pub const LOADS: usize = 10;

pub fn run(base: &Scenario) -> Result<Outcome> {
    run_part(base, 0..LOADS)
}

/// The loads `range` (of 0..LOADS) alone: their rows, summaries and traces (see
/// [`super::Experiment::parts`]).
pub fn run_part(base: &Scenario, range: std::ops::Range<usize>) -> Result<Outcome> {
    let mut protocol = Protocol::new(base);
    let (f0, lo) = (protocol.architecture.max_isometric_force, protocol.architecture.optimal_length);
    let held = protocol.rest_path(1.0);
    let all = evenly(0.05, 0.95, LOADS);
    let loads = all[range.start.min(LOADS)..range.end.clamp(range.start.min(LOADS), LOADS)].to_vec();
    let (mut path_velocity, mut fiber_velocity, mut norm_velocity, mut model, mut activation, mut length) = (vec![], vec![], vec![], vec![], vec![], vec![]);
    let (mut summaries, mut traces) = (Vec::new(), Vec::new());
    // a model that reports its energy rate (Huxley's): the rate and the power at each measurement
    let (mut energy_rate, mut power) = (vec![], vec![]);
    for &fraction in &loads {
        let system = System::Isotonic(IsotonicSpec { load_force: fraction * f0, musculotendon_length: Some(held), release_time: None });
        let run = protocol.simulate(system, Some(Excitation::default()), DURATION)?;
        let f = &run.summary.figures;
        let (v_path, v_fiber, at) = (f.get("peak_shortening_velocity"), f.get("fiber_velocity_at_peak_shortening"), f.get("time_of_peak_shortening_velocity"));
        let (mut a, mut l, mut predicted) = (f64::NAN, f64::NAN, f64::NAN);
        if let Some(&at) = at {
            // the state at the measurement: the model's relation there
            let time = series(&run, "time");
            let i = time.partition_point(|&t| t < at).min(time.len() - 1);
            a = series(&run, "activation")[i];
            let fiber = series(&run, "muscle_length")[i];
            l = fiber / lo;
            let force_along_fiber = series(&run, "tendon_force")[i] / protocol.muscle.cos_pennation(fiber) / f0;
            // (from the protocol's untouched muscle: each row's solve starts cold, whatever the
            // rows before it, so a range of the loads gives the whole family's rows)
            predicted = protocol.muscle.clone().steady_velocity(a, l, force_along_fiber);
            if let Some(rate) = run.column("atp_energy_rate") {
                energy_rate.push(rate[i]);
                power.push(series(&run, "muscle_power")[i]);
            }
        } else if run.column("atp_energy_rate").is_some() {
            energy_rate.push(f64::NAN);
            power.push(f64::NAN);
        }
        path_velocity.push(v_path.copied().unwrap_or(f64::NAN));
        fiber_velocity.push(v_fiber.copied().unwrap_or(f64::NAN));
        norm_velocity.push(v_fiber.map_or(f64::NAN, |v| v / lo));
        model.push(predicted);
        activation.push(a);
        length.push(l);
        summaries.push(run.summary.clone());
        traces.push(Trace { label: format!("{:.2} F0", fraction), run });
    }
    let forces = evenly(0.0, 1.0, 101);
    let curve_velocity: Vec<f64> = forces.iter().map(|&f| protocol.muscle.steady_velocity(1.0, 1.0, f)).collect();
    let mut curves = vec![Curve { name: "force-velocity at full activation and optimal length", x_name: "norm_load", x_unit: "F0", y_name: "norm_fiber_velocity", y_unit: "l_opt/s", x: forces.clone(), y: curve_velocity.clone() }];
    let mut table = vec![
        column("load_force", "N", loads.iter().map(|f| f * f0).collect()),
        column("norm_load", "F0", loads),
        column("peak_musculotendon_velocity", "m/s", path_velocity),
        column("fiber_velocity", "m/s", fiber_velocity),
        column("norm_fiber_velocity", "l_opt/s", norm_velocity),
        column("activation", "-", activation),
        column("norm_fiber_length", "l_opt", length),
        column("model_norm_velocity", "l_opt/s", model),
    ];
    if matches!(base.model, crate::scenario::Model::Huxley(_)) {
        // Hill's equation with the course model's a/F0 and Huxley's v_max, to compare shapes:
        // v = b·(1 − F)/(F + a), b = a·v_max
        let a = crate::muscles::course::CourseParams::default().hill_a;
        let vmax = curve_velocity[0];
        let hill = forces.iter().map(|&f| a * vmax * (1.0 - f) / (f + a)).collect();
        curves.push(Curve { name: "Hill's equation, a = 0.25 F0, the same v_max", x_name: "norm_load", x_unit: "F0", y_name: "norm_fiber_velocity", y_unit: "l_opt/s", x: forces, y: hill });
    }
    if !energy_rate.is_empty() {
        table.push(column("atp_energy_rate", "W", energy_rate));
        table.push(column("muscle_power", "W", power));
    }
    Ok(Outcome {
        name: "force-velocity",
        definition: DEFINITION,
        table,
        plots: vec![("norm_load", "norm_fiber_velocity")],
        curves,
        summaries,
        traces,
    })
}
