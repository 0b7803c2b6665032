//! The `hillsim` command line: formats, round trips and the curve sampler.

mod common;
use std::process::Command;

fn hillsim(args: &[&str]) -> (String, String, i32) {
    let output = Command::new(env!("CARGO_BIN_EXE_hillsim")).args(args).output().expect("run hillsim");
    (String::from_utf8_lossy(&output.stdout).into(), String::from_utf8_lossy(&output.stderr).into(), output.status.code().unwrap_or(-1))
}

const REQUIRED_COLUMNS: [&str; 10] = [
    "time", "activation", "muscle_force", "tendon_force", "muscle_length", "tendon_length",
    "muscle_velocity", "muscle_power", "norm_muscle_velocity", "norm_muscle_power",
];

#[test]
fn csv_has_the_documented_header_and_one_row_per_step() {
    let (out, _, code) = hillsim(&["run", "assignment-part1"]);
    assert_eq!(code, 0);
    let mut lines = out.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for name in REQUIRED_COLUMNS {
        assert!(header.contains(&name), "missing {name}");
    }
    assert!(!header.contains(&"mass_position"), "no load, no mass columns");
    assert_eq!(lines.count(), 1001, "t = 0 … 1 s every 1 ms");
    let (out, _, _) = hillsim(&["run", "assignment-part2"]);
    let header = out.lines().next().unwrap();
    assert!(header.contains("mass_position") && header.contains("mass_velocity"));
}

#[test]
fn set_overrides_change_the_run() {
    let (soft, _, _) = hillsim(&["run", "assignment-part1", "--set", "k_se=500", "--set", "t_end=0.1"]);
    let (stiff, _, _) = hillsim(&["run", "assignment-part1", "--set", "k_se=10000", "--set", "t_end=0.1", "--set", "tau=0.01", "--set", "dt=0.0005"]);
    assert_eq!(soft.lines().count(), 102);
    assert_eq!(stiff.lines().count(), 202);
    assert_ne!(soft.lines().nth(50), stiff.lines().nth(50));
}

#[test]
fn scenario_json_round_trips_through_a_file() {
    for preset in ["assignment-part2", "millard-suspended"] {
        let (json, _, code) = hillsim(&["scenario", preset, "--set", "mass=3"]);
        assert_eq!(code, 0);
        let path = std::env::temp_dir().join(format!("hillsim-cli-{preset}-{}.json", std::process::id()));
        std::fs::write(&path, &json).unwrap();
        let (from_file, _, code) = hillsim(&["run", path.to_str().unwrap()]);
        assert_eq!(code, 0);
        let (from_preset, _, _) = hillsim(&["run", preset, "--set", "mass=3"]);
        assert_eq!(from_file, from_preset, "{preset}");
        // printing the file's scenario again gives the same text
        let (again, _, _) = hillsim(&["scenario", path.to_str().unwrap()]);
        assert_eq!(again, json);
        std::fs::remove_file(path).ok();
    }
}

#[test]
fn json_output_holds_columns_summary_and_scenario() {
    let (out, _, code) = hillsim(&["run", "assignment-part2", "--format", "json"]);
    assert_eq!(code, 0);
    let value: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(value["summary"]["stop_reason"], "min_muscle_length");
    assert_eq!(value["units"]["norm_muscle_power"], "F0max·Lo/s");
    let time = value["columns"]["time"].as_array().unwrap();
    assert_eq!(time.len() as u64, value["summary"]["rows"].as_u64().unwrap());
    // the embedded scenario is itself a valid scenario
    hillsim::Scenario::from_value(&value["scenario"]).unwrap();
}

#[test]
fn curve_command_reproduces_opensim_samples() {
    let reference = common::read_csv("opensim/curves/inmuscle_damped_TendonForceLengthCurve.csv");
    let xs: Vec<String> = reference["x"].iter().step_by(20).map(|x| format!("{x:?}")).collect();
    let mut args = vec!["curve", "tendon_force_length", "--mode", "damped"];
    args.extend(xs.iter().map(String::as_str));
    let (out, _, code) = hillsim(&args);
    assert_eq!(code, 0);
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("x,value,derivative"));
    for (i, line) in lines.enumerate() {
        let cells: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        assert!((cells[1] - reference["value"][i * 20]).abs() < 1e-9, "{line}");
        assert!((cells[2] - reference["deriv"][i * 20]).abs() < 1e-7, "{line}");
    }
    // OpenSim's sign: lengthening is positive, so fV(+0.5) > 1 > fV(−0.5)
    let (out, _, _) = hillsim(&["curve", "force_velocity", "--mode", "undamped", "-0.5", "0.5"]);
    let values: Vec<f64> = out.lines().skip(1).map(|l| l.split(',').nth(1).unwrap().parse().unwrap()).collect();
    assert!(values[0] < 1.0 && values[1] > 1.0, "{values:?}");
}

#[test]
fn errors_exit_with_code_2_and_name_the_problem() {
    let (_, err, code) = hillsim(&["run", "assignment-part1", "--set", "k_se=-1"]);
    assert_eq!(code, 2);
    assert!(err.contains("model.k_se = -1") && err.contains("N/m") && err.contains("(0, 1e9]"), "{err}");
    assert!(!err.contains("panicked"));
    let (_, err, code) = hillsim(&["run", "no-such-preset"]);
    assert_eq!(code, 2);
    assert!(err.contains("assignment-part1"), "lists the presets: {err}");
    let (_, err, code) = hillsim(&["curve", "nope", "1.0"]);
    assert_eq!(code, 2);
    assert!(err.contains("tendon_force_length"), "{err}");
    // on its linear extension the tendon curve would overflow to inf at 1e308
    let (out, err, code) = hillsim(&["curve", "tendon_force_length", "1.02", "1e308"]);
    assert_eq!(code, 2, "{out}");
    assert!(err.contains("x = 1e308") && err.contains("[-1e6, 1e6]"), "{err}");
    let (out, _, code) = hillsim(&["curve", "tendon_force_length", "1e6"]);
    assert_eq!(code, 0);
    let value: f64 = out.lines().nth(1).unwrap().split(',').nth(1).unwrap().parse().unwrap();
    assert!(value.is_finite() && value > 1e6, "{out}");
}

#[test]
fn set_method_switches_the_integrator_and_drops_the_old_methods_fields() {
    // a fixed-step preset to the adaptive method: its dt goes, dopri45's defaults apply
    let (out, err, code) = hillsim(&["scenario", "assignment-part1", "--set", "method=dopri45"]);
    assert_eq!(code, 0, "{err}");
    let scenario: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(scenario["integrator"], serde_json::json!({"method": "dopri45", "tolerance": 1e-7, "max_step": null}));
    // and back, in either order of the keys
    for sets in [["method=rk4", "dt=1e-4"], ["dt=1e-4", "method=rk4"]] {
        let mut args = vec!["scenario", "millard-isometric"];
        for set in sets {
            args.extend(["--set", set]);
        }
        let (out, err, code) = hillsim(&args);
        assert_eq!(code, 0, "{sets:?}: {err}");
        let scenario: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(scenario["integrator"], serde_json::json!({"method": "rk4", "dt": 1e-4}), "{sets:?}");
        // the adaptive preset's 0.5 ms output grid is no multiple of a step: a row every step
        assert_eq!(scenario["output_dt"], serde_json::Value::Null, "{sets:?}");
    }
    // the run itself
    let (_, err, code) = hillsim(&["run", "assignment-part1", "--set", "method=dopri45", "--set", "t_end=0.05"]);
    assert_eq!(code, 0, "{err}");
}
