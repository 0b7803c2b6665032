//! Stretch-shortening: the same shortening, from rest and after an active prestretch. Both
//! are fully excited from t = 0; (a) is held at l_rest + d while the force rises, (b) is
//! stretched from l_rest to l_rest + d in the same time; both then shorten from l_rest + d to
//! l_rest at the same speed. The work and peak power of the shortening, and the enhancement.

use super::{column, series, work_between, Outcome, Protocol, Trace};
use crate::activation::Excitation;
use crate::error::Result;
use crate::scenario::{Scenario, System};
use crate::systems::path::LengthProgram;

pub const DESCRIPTION: &str = "the same shortening from an isometric start and after an active prestretch: the work and peak power of each, and the enhancement";

const DEFINITION: &str = "Both runs are fully excited from t = 0. Isometric: held at l_rest + d for 0.1 s, then shortened to l_rest in 0.1 s. Prestretch: stretched from l_rest to l_rest + d in the first 0.1 s, then the same shortening (d = 10 % of l_opt; l_rest puts the relaxed fiber at optimal length). Work and peak power are those delivered to the apparatus during the shortening; the enhancement is prestretch ÷ isometric.";

const HOLD: f64 = 0.1;
const SHORTENING: f64 = 0.1;
const DISTANCE: f64 = 0.1;

pub fn run(base: &Scenario) -> Result<Outcome> {
    let protocol = Protocol::new(base);
    let rest = protocol.rest_path(1.0);
    let d = DISTANCE * protocol.architecture.optimal_length;
    let end = HOLD + SHORTENING;
    let programs = [
        ("isometric start", vec![[0.0, rest + d], [HOLD, rest + d], [end, rest]]),
        ("active prestretch", vec![[0.0, rest], [HOLD, rest + d], [end, rest]]),
    ];
    let (mut work, mut peak_power) = (vec![], vec![]);
    let (mut summaries, mut traces) = (Vec::new(), Vec::new());
    for (label, points) in programs {
        let run = protocol.simulate(System::Path { length: LengthProgram::Points { points } }, Some(Excitation::default()), end)?;
        let (time, power) = (series(&run, "time"), series(&run, "path_power"));
        work.push(work_between(&run, HOLD, end));
        peak_power.push(time.iter().zip(power).filter(|(&t, _)| t > HOLD).map(|(_, &p)| p).fold(f64::NAN, f64::max));
        summaries.push(run.summary.clone());
        traces.push(Trace { label: label.into(), run });
    }
    let enhancement = [work[1] / work[0], peak_power[1] / peak_power[0]];
    Ok(Outcome {
        name: "stretch-shortening",
        definition: DEFINITION,
        table: vec![
            column("prestretch", "-", vec![0.0, 1.0]),
            column("shortening_work", "J", work),
            column("peak_power", "W", peak_power),
            column("work_enhancement", "-", vec![1.0, enhancement[0]]),
            column("power_enhancement", "-", vec![1.0, enhancement[1]]),
        ],
        plots: vec![("prestretch", "shortening_work")],
        curves: Vec::new(),
        summaries,
        traces,
    })
}
