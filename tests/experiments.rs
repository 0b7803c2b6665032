//! The length- and force-controlled systems and the classic experiments: against OpenSim 4.6
//! (work loops on a prescribed slider, tests/data/opensim/workloop/, made by
//! tools/opensim-workloop/make_references.py) and against closed forms.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::{data_path, read_csv};
use hillsim::experiments;
use hillsim::scenario::{Integrator, Model, Scenario, System};
use hillsim::systems::path::LengthProgram;
use serde_json::Value;

fn preset(name: &str, sets: &[&str]) -> Scenario {
    Scenario::preset(name).unwrap().with_overrides(sets).unwrap()
}

/// The work loop OpenSim ran for `case`, as a hillsim scenario at dopri45 `tolerance`.
fn workloop_scenario(case: &str, tolerance: f64) -> (Scenario, Value) {
    let json: Value = serde_json::from_str(&std::fs::read_to_string(data_path(&format!("opensim/workloop/{case}.json"))).unwrap()).unwrap();
    let t_on = if case == "stim_shortening" { 0.125 } else { 0.375 };
    let mut scenario = preset("millard-isometric", &[]);
    if let Model::Millard(m) = &mut scenario.model {
        m.excitation = hillsim::activation::Excitation::PulseTrain { t_start: t_on, period: 0.5, width: 0.125, low: 0.0, high: 1.0 };
        m.initial_activation = 0.01;
    }
    scenario.system = System::Path { length: LengthProgram::Sine { mean: 0.3, amplitude: 0.01, frequency: 2.0, phase: 0.0 } };
    scenario.t_end = 1.5;
    scenario.output_dt = Some(0.0005);
    scenario.integrator = Integrator::Dopri45 { tolerance, max_step: None };
    (Scenario::from_value(&scenario.to_value()).unwrap(), json)
}

#[test]
fn the_work_loop_agrees_with_opensim() {
    eprintln!("| case | max |ΔF_T| / F0 | net work, last cycle: ours | OpenSim | relative |");
    for case in ["stim_shortening", "stim_lengthening"] {
        let (scenario, json) = workloop_scenario(case, 1e-10);
        let run = hillsim::simulate(&scenario).unwrap();
        let reference = read_csv(&format!("opensim/workloop/{case}.csv"));
        assert_eq!(run.rows(), reference["time"].len(), "{case}");
        let force = common::max_abs_diff(run.column("tendon_force").unwrap(), &reference["tendon_force"]) / 20.0;
        // the last cycle's net work, −∮F dl, from the path-work state
        let (time, work) = (run.column("time").unwrap(), run.column("path_work").unwrap());
        let start = time.iter().position(|&t| t >= 1.0 - 1e-12).unwrap();
        let ours = work[work.len() - 1] - work[start];
        let theirs = json["work"]["net_work_per_cycle_J_0p05ms_run"][2].as_f64().unwrap();
        let relative = (ours - theirs).abs() / theirs.abs();
        eprintln!("| {case} | {force:.1e} | {ours:.9} J | {theirs:.9} J | {relative:.1e} |");
        assert!(force <= 1e-4, "{case}: |ΔF_T| = {force:e} F0");
        assert!(relative <= 1e-3, "{case}: net work {ours} J against OpenSim's {theirs} J");
    }
}

#[test]
fn over_a_cycle_the_muscles_work_is_the_work_on_the_path() {
    // muscle work = Δ tendon energy + work delivered to the path, at every row
    let (scenario, _) = workloop_scenario("stim_shortening", 1e-10);
    let run = hillsim::simulate(&scenario).unwrap();
    let (muscle, tendon, path) = (run.column("muscle_work").unwrap(), run.column("tendon_energy").unwrap(), run.column("path_work").unwrap());
    let worst = (0..muscle.len()).map(|i| (muscle[i] - (tendon[i] - tendon[0]) - path[i]).abs()).fold(0.0, f64::max);
    // the damper dissipates: the fiber's work includes its damping force, so the balance closes exactly
    assert!(worst < 1e-7, "imbalance {worst} J");
    assert!(run.summary.warnings.is_empty(), "{:?}", run.summary.warnings);
}

#[test]
fn force_velocity_points_lie_on_the_models_curve_with_a_rigid_tendon() {
    // undamped and rigid: the fiber's velocity is the inverse force-velocity curve at F/(a·fL)
    for sets in [&["rigid_tendon=true", "fiber_damping=0", "tolerance=1e-11"][..], &["rigid_tendon=true", "tolerance=1e-11"]] {
        let outcome = experiments::run("force-velocity", &preset("millard-isometric", sets)).unwrap();
        let (measured, model) = (outcome.column("norm_fiber_velocity").unwrap(), outcome.column("model_norm_velocity").unwrap());
        for (i, (m, p)) in measured.iter().zip(model).enumerate() {
            assert!((m - p).abs() < 1e-9, "{sets:?} load {i}: {m} vs the curve's {p}");
        }
        // Hill's shape: the lighter the load, the faster
        assert!(measured.windows(2).all(|w| w[1] < w[0]), "{measured:?}");
    }
    // the course model's points sit on Hill's equation at their own activation and length
    let course = experiments::run("force-velocity", &preset("assignment-part1", &[])).unwrap();
    let lifted: Vec<(f64, f64)> = course.column("norm_fiber_velocity").unwrap().iter().copied().zip(course.column("model_norm_velocity").unwrap().iter().copied()).filter(|(m, _)| m.is_finite()).collect();
    assert!(lifted.len() >= 9, "{lifted:?}");
    for (m, p) in lifted {
        assert!((m - p).abs() < 1e-9 * p.abs().max(1.0), "{m} vs {p}");
    }
}

#[test]
fn force_length_returns_the_models_curves_with_a_rigid_tendon() {
    // a rigid tendon holds the fiber at its length; no resting activation, full activation at the peak
    let base = preset("millard-isometric", &["rigid_tendon=true", "model.minimum_activation=0", "initial_activation=0", "tolerance=1e-11"]);
    let outcome = experiments::run("force-length", &base).unwrap();
    let column = |name| outcome.column(name).unwrap();
    for i in 0..column("target_norm_length").len() {
        let (active, model_active) = (column("norm_active_force")[i], column("model_active")[i]);
        let (passive, model_passive) = (column("norm_passive_force")[i], column("model_passive")[i]);
        assert!((active - model_active).abs() < 1e-9, "row {i}: active {active} vs {model_active}");
        assert!((passive - model_passive).abs() < 1e-9, "row {i}: passive {passive} vs {model_passive}");
        assert!((column("norm_fiber_length")[i] - column("target_norm_length")[i]).abs() < 1e-9, "row {i}: the fiber moved");
    }
    // an elastic tendon lets the fiber shorten under load: measured lengths fall below the targets
    let elastic = experiments::run("force-length", &preset("millard-isometric", &[])).unwrap();
    let (measured, target) = (elastic.column("norm_fiber_length").unwrap(), elastic.column("target_norm_length").unwrap());
    assert!(measured.iter().zip(target).all(|(m, t)| m < t), "{measured:?}");
}

#[test]
fn the_quick_release_step_is_the_tendon_curves_length_change() {
    for base in [preset("millard-isometric", &["tolerance=1e-11"]), preset("assignment-part1", &[])] {
        let outcome = experiments::run("quick-release", &base).unwrap();
        let (measured, model) = (outcome.column("length_step").unwrap(), outcome.column("model_length_step").unwrap());
        for (i, (m, p)) in measured.iter().zip(model).enumerate() {
            assert!((m - p).abs() < 1e-9, "load {i}: step {m} m vs the tendon curve's {p} m");
            assert!(*m > 0.0);
        }
    }
    // the course tendon is linear: the measured stiffness is K_SE at every load
    let course = experiments::run("quick-release", &preset("assignment-part1", &[])).unwrap();
    for k in course.column("measured_stiffness").unwrap() {
        assert!((k - 500.0).abs() < 1e-6, "{k} N/m");
    }
    // a rigid tendon has no recoil
    let rigid = experiments::run("quick-release", &preset("millard-isometric", &["rigid_tendon=true"])).unwrap();
    assert!(rigid.column("length_step").unwrap().iter().all(|&s| s.abs() < 1e-12));
}

#[test]
fn work_loops_change_sign_with_the_stimulus_phase() {
    let outcome = experiments::run("work-loop", &preset("millard-isometric", &[])).unwrap();
    let work = outcome.column("net_work").unwrap();
    assert_eq!(work.len(), 12);
    // stimulated while shortening the muscle does work; while lengthening, it absorbs it
    let (best, worst) = (work.iter().copied().fold(f64::MIN, f64::max), work.iter().copied().fold(f64::MAX, f64::min));
    assert!(best > 0.1 && worst < -0.1, "{work:?}");
    // the phase that starts at the longest length (90°) against the shortest (270°)
    assert!(work[3] > 0.0 && work[9] < 0.0, "{work:?}");
    // the table's work equals a single run of that phase, and the power is W·f
    let (_, single) = experiments::work_loop::one_loop(&preset("millard-isometric", &[]), 90.0).unwrap();
    assert_eq!(work[3].to_bits(), single.to_bits());
    assert_eq!(outcome.column("average_power").unwrap()[3], work[3] * 2.0);
}

#[test]
fn an_active_prestretch_enhances_the_shortening() {
    for base in [preset("millard-isometric", &[]), preset("assignment-part1", &[])] {
        let outcome = experiments::run("stretch-shortening", &base).unwrap();
        let work = outcome.column("shortening_work").unwrap();
        assert!(work[0] > 0.0 && work[1] > work[0], "{work:?}");
        assert!(outcome.column("work_enhancement").unwrap()[1] > 1.0);
    }
}

#[test]
fn every_experiment_runs_for_both_models_and_names_a_bad_one() {
    for base in [preset("millard-isometric", &[]), preset("assignment-part1", &[])] {
        for name in experiments::names() {
            let outcome = experiments::run(name, &base).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(!outcome.table.is_empty() && outcome.summaries.len() == outcome.traces.len(), "{name}");
            assert!(outcome.to_csv().lines().count() >= 3, "{name}");
        }
    }
    let error = experiments::run("tug-of-war", &preset("millard-isometric", &[])).unwrap_err();
    assert_eq!(error.field(), Some("experiment"));
}

#[test]
fn an_experiment_split_into_ranges_is_the_whole_concatenated() {
    // the page runs a family's ranges in two workers and concatenates them: the same bits
    for base in [preset("millard-isometric", &[]), preset("assignment-part2", &[])] {
        for name in experiments::names() {
            let whole = experiments::run(name, &base).unwrap();
            let count = experiments::parts(name).unwrap();
            if count == 0 {
                // one that does not split runs whole whatever the range
                let part = experiments::run_part(name, &base, 0..1).unwrap();
                assert_eq!(part.to_json_value(), whole.to_json_value(), "{name}");
                continue;
            }
            let cut = count / 2;
            let (a, b) = (experiments::run_part(name, &base, 0..cut).unwrap(), experiments::run_part(name, &base, cut..count).unwrap());
            assert_eq!((a.table[0].values.len(), b.table[0].values.len()), (cut, count - cut), "{name}");
            for (i, column) in whole.table.iter().enumerate() {
                let joined: Vec<f64> = a.table[i].values.iter().chain(&b.table[i].values).copied().collect();
                assert_eq!(joined.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), column.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), "{name}: {}", column.name);
            }
            assert_eq!([a.summaries, b.summaries].concat(), whole.summaries, "{name}");
            let traces: Vec<_> = a.traces.iter().chain(&b.traces).collect();
            assert_eq!(traces.len(), whole.traces.len(), "{name}");
            for (t, w) in traces.iter().zip(&whole.traces) {
                assert_eq!(t.label, w.label);
                assert_eq!(t.run.column("tendon_force"), w.run.column("tendon_force"), "{name}: {}", t.label);
            }
            assert_eq!((a.curves, a.plots), (whole.curves.clone(), whole.plots.clone()), "{name}");
        }
    }
}
