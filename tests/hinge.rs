//! The link segment (`hinge`): against OpenSim 4.6 (a `PinJoint` turned by a
//! `Millard2012EquilibriumMuscle` on a two-point path, tests/data/opensim/hinge/, made by
//! tools/opensim-hinge/make_references.py) and against closed forms: the moment arm, the
//! energy balance, a released load's ballistic range, and the joint-limit stop.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::{data_path, max_abs_diff, read_csv};
use hillsim::scenario::{Integrator, Model, Scenario, System};
use hillsim::systems::hinge::HingeSpec;
use hillsim::StopReason;
use serde_json::Value;

const CASES: [&str; 5] = ["elbow_elastic_damped", "elbow_rigid", "elbow_undamped", "fast_no_gravity", "throw_like"];

/// The scenario an OpenSim case's JSON describes, integrated by dopri45 at `tolerance`.
fn opensim_scenario(case: &str, tolerance: f64) -> (Scenario, Value) {
    let text = std::fs::read_to_string(data_path(&format!("opensim/hinge/{case}.json"))).unwrap();
    let json: Value = serde_json::from_str(&text).unwrap();
    let mut scenario = Scenario::preset("elbow-flexion").unwrap();
    let (geometry, muscle) = (&json["scenario"], &json["muscle"]);
    let number = |v: &Value, key: &str| v[key].as_f64().unwrap_or_else(|| panic!("{case}: {key}"));
    let pair = |key: &str| [geometry[key][0].as_f64().unwrap(), geometry[key][1].as_f64().unwrap()];
    scenario.system = System::Hinge(HingeSpec {
        segment_mass: number(geometry, "segment_mass"),
        segment_com: number(geometry, "segment_com"),
        segment_inertia: number(geometry, "segment_inertia"),
        load_mass: number(geometry, "load_mass"),
        load_distance: number(geometry, "load_distance"),
        origin: pair("origin"),
        insertion: pair("insertion"),
        initial_angle: number(geometry, "initial_angle"),
        initial_angular_velocity: number(geometry, "initial_angular_velocity"),
        gravity: number(geometry, "gravity"),
        angle_limits: [-3.0, 2.6],
        release_angle: None,
    });
    if let Model::Millard(m) = &mut scenario.model {
        m.params.max_isometric_force = number(muscle, "max_isometric_force");
        m.params.optimal_fiber_length = number(muscle, "optimal_fiber_length");
        m.params.tendon_slack_length = number(muscle, "tendon_slack_length");
        m.params.pennation_angle_at_optimal = number(muscle, "pennation_angle_at_optimal");
        m.params.fiber_damping = number(muscle, "fiber_damping");
        m.params.rigid_tendon = muscle["ignore_tendon_compliance"].as_bool().unwrap();
        m.params.tau_act = number(muscle, "activation_time_constant");
        m.params.tau_deact = number(muscle, "deactivation_time_constant");
        m.params.minimum_activation = number(muscle, "minimum_activation");
        m.initial_activation = number(&json, "initial_activation");
    }
    scenario.t_end = number(&json["integrator"], "t_end");
    scenario.integrator = Integrator::Dopri45 { tolerance, max_step: None };
    scenario.output_dt = Some(0.0005);
    (scenario, json)
}

#[test]
fn the_hinge_agrees_with_opensim_over_the_whole_run() {
    eprintln!("| case | max |Δθ| [rad] | max |ΔF_T| / F0 | max |Δr| [m] | start |Δl_fiber| [m] |");
    for case in CASES {
        let (scenario, json) = opensim_scenario(case, 1e-10);
        let run = hillsim::simulate(&scenario).unwrap();
        let reference = read_csv(&format!("opensim/hinge/{case}.csv"));
        assert_eq!(run.rows(), reference["time"].len(), "{case}: rows");
        assert!(max_abs_diff(run.column("time").unwrap(), &reference["time"]) < 1e-15, "{case}: time grid");
        let f0 = json["muscle"]["max_isometric_force"].as_f64().unwrap();
        let angle = max_abs_diff(run.column("joint_angle").unwrap(), &reference["joint_angle"]);
        let force = max_abs_diff(run.column("tendon_force").unwrap(), &reference["tendon_force"]) / f0;
        let arm = max_abs_diff(run.column("moment_arm").unwrap(), &reference["moment_arm"]);
        let start = (run.column("muscle_length").unwrap()[0] - reference["fiber_length"][0]).abs();
        eprintln!("| {case} | {angle:.1e} | {force:.1e} | {arm:.1e} | {start:.1e} |");
        assert!(angle <= 1e-5, "{case}: |Δθ| = {angle:e} rad");
        assert!(force <= 1e-4, "{case}: |ΔF_T| = {force:e} F0");
        assert!(arm <= 1e-9, "{case}: |Δr| = {arm:e} m");
        assert!(start <= 1e-9, "{case}: start fiber length off by {start:e} m");
    }
}

#[test]
fn the_moment_arm_is_minus_the_derivative_of_the_path_length() {
    for spec in [HingeSpec::default(), HingeSpec { origin: [-0.02, 0.30], insertion: [0.05, 0.01], ..HingeSpec::default() }] {
        for k in -30..=30 {
            let angle = 0.1 * k as f64;
            let h = 1e-6;
            let derivative = (spec.geometry(angle + h).length - spec.geometry(angle - h).length) / (2.0 * h);
            let arm = spec.geometry(angle).moment_arm;
            assert!((arm + derivative).abs() < 1e-9, "θ = {angle}: r = {arm}, −dl/dθ = {}", -derivative);
        }
    }
}

fn run(preset: &str, sets: &[&str]) -> hillsim::Run {
    hillsim::simulate(&Scenario::preset(preset).unwrap().with_overrides(sets).unwrap()).unwrap()
}

/// Muscle work = Δ tendon energy + kinetic + potential energy, worst over the rows [J].
fn energy_imbalance(run: &hillsim::Run) -> f64 {
    let (work, tendon, kinetic, potential) = (run.column("muscle_work").unwrap(), run.column("tendon_energy").unwrap(), run.column("kinetic_energy").unwrap(), run.column("potential_energy").unwrap());
    (0..work.len()).map(|i| (work[i] - (tendon[i] - tendon[0]) - kinetic[i] - potential[i]).abs()).fold(0.0, f64::max)
}

#[test]
fn the_muscles_work_goes_into_the_arms_energy() {
    // elastic damped Millard dissipates in its damper: an undamped rigid tendon and an undamped
    // elastic one are conservative loads on the contractile element; the damped one loses work
    for sets in [&["tolerance=1e-10"][..], &["fiber_damping=0", "tolerance=1e-10"], &["rigid_tendon=true", "tolerance=1e-10"]] {
        let run = run("elbow-flexion", sets);
        let work = run.summary.muscle_work;
        assert!(work > 1.0, "{sets:?}: {work} J");
        assert!(energy_imbalance(&run) < 1e-6 * work, "{sets:?}: imbalance {} J of {work} J", energy_imbalance(&run));
    }
    // through the release too: the ball carries its energy away, conserved in flight
    let throw = run("throw", &["tolerance=1e-10"]);
    assert!(energy_imbalance(&throw) < 1e-6 * throw.summary.muscle_work, "throw: {}", energy_imbalance(&throw));
}

#[test]
fn a_released_load_flies_its_ballistic_range() {
    let run = run("throw", &["tolerance=1e-11"]);
    let f = &run.summary.figures;
    let (t_release, angle) = (f["release_time"], f["release_angle"]);
    assert!((angle - hillsim::scenario::THROW_RELEASE_ANGLE).abs() < 1e-9, "released at {angle} rad");
    // the load leaves from the segment with the load point's velocity: speed = ω·d, at 90° to it
    let time = run.column("time").unwrap();
    let i = time.iter().position(|&t| t >= t_release).unwrap();
    let omega = run.column("joint_angular_velocity").unwrap()[i - 1];
    assert!((f["release_speed"] - omega * 0.35).abs() < 1e-2 * f["release_speed"], "speed {} vs ω·d {}", f["release_speed"], omega * 0.35);
    assert!((f["release_velocity_angle"] - (angle + std::f64::consts::FRAC_PI_2)).abs() < 1e-9);
    // the flight: y(t) = y_r + v_y·τ − g·τ²/2 from the recorded path of the ball, and its range
    let (x, y) = (run.column("load_x").unwrap(), run.column("load_y").unwrap());
    let (v, theta, g) = (f["release_speed"], f["release_velocity_angle"], 9.81);
    let (x0, y0) = (0.35 * angle.cos(), 0.35 * angle.sin());
    for k in i..time.len() {
        let tau = time[k] - t_release;
        assert!((x[k] - (x0 + v * theta.cos() * tau)).abs() < 1e-9 && (y[k] - (y0 + v * theta.sin() * tau - 0.5 * g * tau * tau)).abs() < 1e-9, "t = {}", time[k]);
    }
    let flight = (v * theta.sin() + ((v * theta.sin()).powi(2) + 2.0 * g * y0).sqrt()) / g;
    assert!((f["release_range"] - (x0 + v * theta.cos() * flight)).abs() < 1e-12);
    assert!(f["release_range"] > 2.0, "range {} m", f["release_range"]);
    // the kinetic energy the ball took away
    assert!((f["load_kinetic_energy_at_release"] - 0.5 * 0.2 * v * v).abs() < 1e-12);
    assert!(f["muscle_work_at_release"] > f["load_kinetic_energy_at_release"]);
}

#[test]
fn a_joint_limit_ends_the_run_there() {
    for method in [&["tolerance=1e-9"][..], &["method=rk4", "dt=0.0001"]] {
        let sets: Vec<&str> = method.iter().copied().chain(["system.angle_limits=[-3.0, 1.0]"]).collect();
        let run = run("elbow-flexion", &sets);
        assert_eq!(run.summary.stop_reason, StopReason::JointLimit, "{sets:?}");
        let last = run.summary.figures["final_joint_angle"];
        let tolerance = if method.len() == 1 { 1e-9 } else { 1e-3 };
        assert!((last - 1.0).abs() < tolerance && last >= 1.0, "{sets:?}: stopped at {last} rad");
        assert!(run.summary.stop_time < 0.5);
    }
}

#[test]
fn bad_hinge_geometry_is_refused_naming_the_field() {
    let cases: [(&[&str], &str); 4] = [
        (&["system.insertion=[0.0, 0.28]", "system.origin=[0.0, 0.28]"], "system.insertion"),
        (&["system.angle_limits=[0.5, 2.6]"], "system.angle_limits"),
        (&["system.release_angle=-1"], "system.release_angle"),
        (&["system.origin=[0.0, 0.05]", "system.insertion=[0.0, 0.0]"], "system.initial_angle"),
    ];
    for (sets, field) in cases {
        let error = Scenario::preset("elbow-flexion").unwrap().with_overrides(sets).unwrap_err();
        assert_eq!(error.field(), Some(field), "{sets:?}: {error}");
        let text = error.to_string();
        assert!(text.contains("not allowed") && !text.contains("NaN"), "{sets:?}: {text}");
    }
}

#[test]
fn all_three_presets_run_and_lift() {
    for preset in ["elbow-flexion", "course-elbow", "throw"] {
        let run = run(preset, &[]);
        let s = &run.summary;
        assert_eq!(s.stop_reason, StopReason::TimeLimit, "{preset}: {s:?}");
        assert!(s.warnings.is_empty(), "{preset}: {:?}", s.warnings);
        let final_angle = s.figures["final_joint_angle"];
        assert!(final_angle > 1.0, "{preset}: ends at {final_angle} rad");
    }
    // the elbow preset lifts through 60-100° in 0.5 s
    let angle = run("elbow-flexion", &[]).summary.figures["final_joint_angle"].to_degrees();
    assert!((60.0..=100.0).contains(&angle), "{angle}°");
}
