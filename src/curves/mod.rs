//! Normalized muscle curves as free functions of normalized inputs.
//!
//! - [`course`]: the assignment's piecewise-linear force-length curve and Hill's equation.
//! - [`bezier`]: C2-continuous quintic Bézier segments (value, derivatives, integral).
//! - [`millard`]: the five Millard 2013 curves built as OpenSim 4.6 builds them.
pub mod bezier;
pub mod course;
pub mod millard;

use crate::error::{Error, Result};
use crate::scenario::{CourseParams, Model, Scenario};

/// Names accepted by [`sample_for_scenario`] for the course model.
pub const COURSE_CURVE_NAMES: [&str; 2] = ["course_force_length", "course_force_velocity"];

/// Names accepted by [`sample_for_scenario`] for Huxley's model.
pub const HUXLEY_CURVE_NAMES: [&str; 2] = ["huxley_force_velocity", "huxley_hill_force"];

/// Sample one of the scenario's curves at `x`: (values, first derivatives).
///
/// Millard curves take OpenSim's own arguments (see [`millard::CURVE_NAMES`]). The course
/// curves are `course_force_length` (fL against L/Lo) and `course_force_velocity` (shortening
/// velocity in Lo/s against force in F0max, at full activation and optimal length).
pub fn sample_for_scenario(scenario: &Scenario, curve: &str, x: &[f64]) -> Result<(Vec<f64>, Vec<f64>)> {
    let unknown = |names: &[&str]| Error::InvalidField {
        field: "curve".into(),
        value: format!("\"{curve}\""),
        unit: "",
        allowed: format!("must be one of {}", names.join(", ")),
    };
    match &scenario.model {
        Model::Course(p) => match curve {
            "course_force_length" => Ok((x.iter().map(|&l| course::active_force_length(l)).collect(), x.iter().map(|&l| course::active_force_length_slope(l)).collect())),
            "course_force_velocity" => Ok((
                x.iter().map(|&f| course::hill_shortening_velocity(1.0, f, p.hill_a, p.hill_b)).collect(),
                x.iter().map(|&f| -p.hill_b * (1.0 + p.hill_a) / ((f + p.hill_a) * (f + p.hill_a)).max(f64::MIN_POSITIVE)).collect(),
            )),
            _ => Err(unknown(&COURSE_CURVE_NAMES)),
        },
        // the steady shortening velocity [l_opt/s] against force [F0] at α = 1, and dv/dF
        Model::Huxley(p) => match curve {
            "huxley_force_velocity" => {
                let mut muscle = crate::muscles::huxley::HuxleyMuscle::new(p);
                let mut at = |f: f64| crate::muscles::Muscle::steady_velocity(&mut muscle, 1.0, 1.0, f);
                Ok(x.iter().map(|&f| (at(f), (at(f + 1e-6) - at(f - 1e-6)) / 2e-6)).unzip())
            }
            // Hill's force [F0] at a shortening velocity [l_opt/s], with the course model's a/F0
            // and Huxley's v_max: F = a·(v_max − v)/(v + a·v_max), and dF/dv
            "huxley_hill_force" => {
                let mut muscle = crate::muscles::huxley::HuxleyMuscle::new(p);
                let vmax = crate::muscles::Muscle::steady_velocity(&mut muscle, 1.0, 1.0, 0.0);
                let a = CourseParams::default().hill_a;
                Ok(x.iter().map(|&v| (a * (vmax - v) / (v + a * vmax), -a * vmax * (1.0 + a) / ((v + a * vmax) * (v + a * vmax)))).unzip())
            }
            _ => Err(unknown(&HUXLEY_CURVE_NAMES)),
        },
        Model::Millard(m) => {
            let curves = millard::MillardCurves::for_params(m.params.curve_mode(), &m.params.curve_params());
            let chosen = curves.by_name(curve).ok_or_else(|| unknown(&millard::CURVE_NAMES))?;
            Ok(x.iter().map(|&v| chosen.value_and_derivative(v)).unzip())
        }
    }
}
