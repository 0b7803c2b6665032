//! Work loops (Josephson 1985): the musculotendon length follows a sinusoid about the rest
//! length and a pulse train stimulates it once a cycle, phase-locked to the length. The net
//! work per cycle W = −∮F_T·dl_MT (positive: the muscle did work on the apparatus) of the last
//! cycle, and the average power W·f, across a sweep of the stimulus phase.

use super::{column, work_between, Outcome, Protocol, Trace};
use crate::activation::Excitation;
use crate::error::Result;
use crate::scenario::{Scenario, System};
use crate::systems::path::LengthProgram;

pub const DESCRIPTION: &str = "sinusoidal length (2 Hz, ±5 % l_opt) with a phase-locked stimulus (25 % of the cycle): net work per cycle and average power across 12 stimulus phases, and the loops";

const DEFINITION: &str = "The musculotendon length is l_rest + A·sin(2π f t) (A = 5 % of l_opt, f = 2 Hz; t = 0 at the rest length, lengthening), where l_rest puts the relaxed fiber at optimal length. Full excitation for 25 % of each cycle starts at the stimulus phase (0° = the start of the cycle, 90° = the longest length). 3 cycles are run and the last is measured: net work W = −∮F_T dl_MT (positive: work done by the muscle on the apparatus), average power W·f.";

pub const FREQUENCY: f64 = 2.0;
pub const CYCLES: usize = 3;
pub const PHASES: usize = 12;
pub const DUTY: f64 = 0.25;
pub const AMPLITUDE: f64 = 0.05;

/// The work loop's path and excitation at a stimulus phase [degrees], for a protocol.
fn setup(protocol: &Protocol, phase_degrees: f64) -> (System, Excitation) {
    let period = 1.0 / FREQUENCY;
    let length = LengthProgram::Sine { mean: protocol.rest_path(1.0), amplitude: AMPLITUDE * protocol.architecture.optimal_length, frequency: FREQUENCY, phase: 0.0 };
    let onset = phase_degrees / 360.0 * period;
    (System::Path { length }, Excitation::PulseTrain { t_start: onset, period, width: DUTY * period, low: 0.0, high: 1.0 })
}

/// The loop at one stimulus phase [degrees]: the run and its last cycle's net work [J].
pub fn one_loop(base: &Scenario, phase_degrees: f64) -> Result<(crate::output::Run, f64)> {
    let protocol = Protocol::new(base);
    let (system, excitation) = setup(&protocol, phase_degrees);
    let period = 1.0 / FREQUENCY;
    let run = protocol.simulate(system, Some(excitation), CYCLES as f64 * period)?;
    let work = work_between(&run, (CYCLES - 1) as f64 * period, CYCLES as f64 * period);
    Ok((run, work))
}

pub fn run(base: &Scenario) -> Result<Outcome> {
    run_part(base, 0..PHASES)
}

/// The phases `phases` (of 0..PHASES) alone: their rows of the table, summaries and traces.
/// Each phase is its own run, so the parts of 0..PHASES, concatenated, are [`run`]'s outcome.
pub fn run_part(base: &Scenario, phases: std::ops::Range<usize>) -> Result<Outcome> {
    let (mut phase_values, mut work, mut power) = (vec![], vec![], vec![]);
    let (mut summaries, mut traces) = (Vec::new(), Vec::new());
    for k in phases.start.min(PHASES)..phases.end.min(PHASES) {
        let phase = 360.0 * k as f64 / PHASES as f64;
        let (run, w) = one_loop(base, phase)?;
        phase_values.push(phase);
        work.push(w);
        power.push(w * FREQUENCY);
        summaries.push(run.summary.clone());
        traces.push(Trace { label: format!("{phase:.0}°"), run });
    }
    Ok(Outcome {
        name: "work-loop",
        definition: DEFINITION,
        table: vec![column("stimulus_phase", "°", phase_values), column("net_work", "J", work), column("average_power", "W", power)],
        plots: vec![("stimulus_phase", "net_work")],
        curves: Vec::new(),
        summaries,
        traces,
    })
}
