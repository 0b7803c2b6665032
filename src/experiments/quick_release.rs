//! Quick release: a tetanus at optimal fiber length, then at `RELEASE_TIME` the force is
//! dropped at once to a set of loads. The tendon recoils by the length step its force-length
//! curve gives between the two forces (the series elastic element measured), and the muscle
//! then shortens against the load.

use super::{column, evenly, Curve, Outcome, Protocol, Trace};
use crate::activation::Excitation;
use crate::error::Result;
use crate::muscles::Muscle;
use crate::scenario::{Scenario, System};
use crate::systems::isotonic::IsotonicSpec;

pub const DESCRIPTION: &str = "a tetanus, then quick releases to loads from 0.1 to 0.9 F0: the recoil step against the force drop (the series elasticity), then the shortening velocity";

const DEFINITION: &str = "The muscle is held at optimal fiber length under full excitation until the release, when the force drops at once to the load and the musculotendon shortens by the step the series elastic element gives (length_step). The measured stiffness is the force drop over that step; model_length_step is the model's tendon curve between the two forces (0 for a rigid tendon, whose stiffness is infinite: NaN). The shortening velocity is the peak of the musculotendon's shortening velocity after the release.";

/// When the force is dropped [s], on the isometric plateau.
const RELEASE_TIME: f64 = 0.3;
const DURATION: f64 = 0.4;

pub fn run(base: &Scenario) -> Result<Outcome> {
    let protocol = Protocol::new(base);
    let f0 = protocol.architecture.max_isometric_force;
    let held = protocol.rest_path(1.0);
    let loads = evenly(0.1, 0.9, 9);
    let (mut before, mut steps, mut model_steps, mut stiffness, mut velocity) = (vec![], vec![], vec![], vec![], vec![]);
    let (mut summaries, mut traces) = (Vec::new(), Vec::new());
    for &fraction in &loads {
        let load = fraction * f0;
        let system = System::Isotonic(IsotonicSpec { load_force: load, musculotendon_length: Some(held), release_time: Some(RELEASE_TIME) });
        let run = protocol.simulate(system, Some(Excitation::default()), DURATION)?;
        let f = &run.summary.figures;
        // the force held when the lever let go
        let force = f.get("force_at_release").copied().unwrap_or(f64::NAN);
        let step = f.get("release_length_step").copied().unwrap_or(f64::NAN);
        let model_step = protocol.muscle.tendon_length_at(force) - protocol.muscle.tendon_length_at(load);
        before.push(force);
        steps.push(step);
        model_steps.push(model_step);
        stiffness.push(if step > 0.0 { (force - load) / step } else { f64::NAN });
        velocity.push(f.get("peak_shortening_velocity").copied().unwrap_or(f64::NAN));
        summaries.push(run.summary.clone());
        traces.push(Trace { label: format!("{:.1} F0", fraction), run });
    }
    // the model's tendon: the length step from the plateau force down to each force
    let plateau = before.iter().copied().fold(f64::NAN, f64::max);
    let drops = evenly(0.0, plateau, 101);
    let curve_steps = drops.iter().map(|&drop| protocol.muscle.tendon_length_at(plateau) - protocol.muscle.tendon_length_at(plateau - drop)).collect();
    Ok(Outcome {
        name: "quick-release",
        definition: DEFINITION,
        table: vec![
            column("load_force", "N", loads.iter().map(|f| f * f0).collect()),
            column("force_before", "N", before.clone()),
            column("force_drop", "N", before.iter().zip(&loads).map(|(b, f)| b - f * f0).collect()),
            column("length_step", "m", steps),
            column("model_length_step", "m", model_steps),
            column("measured_stiffness", "N/m", stiffness),
            column("peak_shortening_velocity", "m/s", velocity),
        ],
        plots: vec![("force_drop", "length_step")],
        curves: vec![Curve { name: "tendon recoil from the plateau force", x_name: "force_drop", x_unit: "N", y_name: "length_step", y_unit: "m", x: drops, y: curve_steps }],
        summaries,
        traces,
    })
}
