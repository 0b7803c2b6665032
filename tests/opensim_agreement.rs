//! Agreement with OpenSim 4.6's Millard2012EquilibriumMuscle, tight runs (RK Merson at 1e-10,
//! sampled every 0.5 ms; `tests/data/opensim/sims/`).
//!
//! Tolerances (issue 3): max |ΔF_T| ≤ 2e-3 N and max |Δl_fiber| ≤ 1e-5 m over the whole trace,
//! and the static starting position within 1e-6 m.

mod common;
use common::*;

fn compare(case: &str, tolerance: f64) -> (f64, f64, f64, usize) {
    let reference = read_csv(&format!("opensim/sims/{case}_tight.csv"));
    let run = hillsim::simulate(&opensim_case(case, tolerance)).expect("run");
    let time = run.column("time").unwrap();
    let ref_time = &reference["time"];
    assert_eq!(time.len(), ref_time.len(), "{case}: sample count");
    assert!(max_abs_diff(time, ref_time) < 1e-9, "{case}: sample times differ");
    let force_error = max_abs_diff(run.column("tendon_force").unwrap(), &reference["tendon_force"]);
    let fiber_error = max_abs_diff(run.column("muscle_length").unwrap(), &reference["fiber_length"]);
    let start_error = (run.column("musculotendon_length").unwrap()[0] - reference["mt_length"][0]).abs();
    (force_error, fiber_error, start_error, run.summary.integrator_stats.accepted_steps as usize)
}

#[test]
fn every_opensim_case_agrees_within_stated_tolerances() {
    for case in OPENSIM_CASES {
        let (force_error, fiber_error, start_error, steps) = compare(case, 1e-10);
        println!("{case:34} max|ΔF_T| = {force_error:.2e} N  max|Δl_f| = {fiber_error:.2e} m  start {start_error:.1e} m  ({steps} steps)");
        assert!(force_error <= 2e-3, "{case}: tendon force differs by {force_error} N");
        assert!(fiber_error <= 1e-5, "{case}: fiber length differs by {fiber_error} m");
        assert!(start_error <= 1e-6, "{case}: starting musculotendon length differs by {start_error} m");
    }
}

/// The tolerances `make bench` picked (BENCHMARKS.md, section 3): at each, our error on the
/// 0.5 ms grid is within OpenSim's own at accuracy 1e-6 (its grid run, as the sims JSON records).
/// A change to the integrator that loses accuracy per tolerance fails here.
#[test]
fn at_the_benchmarked_tolerances_our_error_is_within_opensims_own() {
    let matched = [
        ("isometric_elastic_damp0p1", 1.78e-6),
        ("isometric_elastic_damp0", 1e-5),
        ("isometric_rigid_damp0p1", 1e-8),
        ("isometric_rigid_damp0", 1e-8),
        ("suspended_m2kg_elastic_damp0p1", 5.62e-8),
        ("suspended_m2kg_elastic_damp0", 5.62e-8),
        ("suspended_m2kg_rigid_damp0p1", 1e-8),
        ("suspended_m2kg_rigid_damp0", 1e-8),
    ];
    for (case, tolerance) in matched {
        let meta: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(data_path(&format!("opensim/sims/{case}.json"))).unwrap()).unwrap();
        let opensim_error = meta["max_abs_diff_acc1e-6_vs_1e-10"]["tendon_force"].as_f64().unwrap();
        let (force_error, _, _, steps) = compare(case, tolerance);
        println!("{case:34} tolerance {tolerance:.2e}: max|ΔF_T| = {force_error:.2e} N ≤ OpenSim's {opensim_error:.2e} N ({steps} steps)");
        assert!(force_error <= opensim_error, "{case} at tolerance {tolerance}: {force_error} N > OpenSim's {opensim_error} N");
    }
}
