//! Shared by the fuzz targets: run a validated scenario with a step cap and check the result.

use hillsim::scenario::{Integrator, Scenario};

/// Fixed or adaptive steps per input, so that each input runs in milliseconds.
pub const STEP_CAP: u64 = 20_000;

/// Run `scenario` (capped) and check what the core promises for any valid input: no panic
/// (libFuzzer reports one), finite outputs, a proper error message otherwise.
pub fn run_checked(mut scenario: Scenario) {
    scenario.max_steps = scenario.max_steps.min(STEP_CAP);
    // the output grid of dopri45 is not bounded by max_steps: keep rows near the step cap too
    if let Integrator::Dopri45 { .. } = scenario.integrator {
        let interval = scenario.output_dt.unwrap_or(0.0005);
        if scenario.t_end / interval > 2.0 * STEP_CAP as f64 {
            scenario.t_end = interval * 2.0 * STEP_CAP as f64;
        }
    }
    // the complete form must read back as a valid scenario
    let text = scenario.to_json();
    if let Err(e) = Scenario::from_json(&text) {
        panic!("to_json output rejected: {e}\n{text}");
    }
    match hillsim::simulate(&scenario) {
        Ok(run) => {
            assert!(run.rows() >= 1, "no rows");
            for (column, data) in run.column_slices() {
                assert!(data.iter().all(|v| v.is_finite()), "non-finite {}", column.name);
            }
            let s = &run.summary;
            for x in [s.peak_tendon_force, s.muscle_work, s.max_force_residual, s.stop_time, s.min_muscle_length] {
                assert!(x.is_finite(), "non-finite summary figure {x}");
            }
            assert!(s.stop_time <= scenario.t_end * (1.0 + 1e-12), "ran past t_end");
            let _ = run.to_csv();
            let _ = run.to_json_value();
        }
        Err(e) => {
            let message = e.to_string();
            assert!(!message.is_empty() && !message.contains("NaN N"), "bad message: {message}");
        }
    }
}
