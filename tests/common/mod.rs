//! Helpers shared by the integration tests.
#![allow(dead_code)]

use hillsim::scenario::{Integrator, Model, Scenario, System};
use std::collections::HashMap;
use std::path::PathBuf;

/// Path under `tests/data/`.
pub fn data_path(relative: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(relative)
}

/// A CSV file with a header row, as named columns.
pub fn read_csv(relative: &str) -> HashMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(data_path(relative)).unwrap_or_else(|e| panic!("{relative}: {e}"));
    let mut lines = text.lines();
    let names: Vec<String> = lines.next().expect("header").split(',').map(str::to_string).collect();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    for line in lines.filter(|l| !l.trim().is_empty()) {
        for (i, cell) in line.split(',').enumerate() {
            columns[i].push(cell.parse().unwrap_or(f64::NAN));
        }
    }
    names.into_iter().zip(columns).collect()
}

/// The OpenSim reference case `name` (e.g. "suspended_m2kg_elastic_damp0p1") as a scenario
/// with our adaptive integrator at `tolerance`.
pub fn opensim_case(name: &str, tolerance: f64) -> Scenario {
    let preset = if name.starts_with("isometric") { "millard-isometric" } else { "millard-suspended" };
    let mut scenario = Scenario::preset(preset).expect("preset");
    if let Model::Millard(m) = &mut scenario.model {
        m.params.rigid_tendon = name.contains("rigid");
        m.params.fiber_damping = if name.ends_with("damp0") { 0.0 } else { 0.1 };
    }
    if let System::Suspended { mass, .. } = &mut scenario.system {
        *mass = 2.0;
    }
    scenario.integrator = Integrator::Dopri45 { tolerance, max_step: None };
    scenario
}

pub const OPENSIM_CASES: [&str; 8] = [
    "isometric_elastic_damp0",
    "isometric_elastic_damp0p1",
    "isometric_rigid_damp0",
    "isometric_rigid_damp0p1",
    "suspended_m2kg_elastic_damp0",
    "suspended_m2kg_elastic_damp0p1",
    "suspended_m2kg_rigid_damp0",
    "suspended_m2kg_rigid_damp0p1",
];

/// Largest |a − b| over paired samples.
pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}
