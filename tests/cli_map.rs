//! `hillsim map` and `hillsim batch`: the same numbers on 1 thread and on N, as the library's
//! map and summarize; input order kept; bad input named, exit code 2, no panic.
#![cfg(not(target_arch = "wasm32"))]

use std::io::Write;
use std::process::{Command, Stdio};

fn hillsim(args: &[&str], threads: &str, stdin: &str) -> (String, String, i32) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_hillsim"))
        .args(args)
        .env("RAYON_NUM_THREADS", threads)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run hillsim");
    child.stdin.take().unwrap().write_all(stdin.as_bytes()).unwrap();
    let output = child.wait_with_output().unwrap();
    (String::from_utf8_lossy(&output.stdout).into(), String::from_utf8_lossy(&output.stderr).into(), output.status.code().unwrap_or(-1))
}

#[test]
fn a_map_is_the_same_on_one_thread_and_four_and_as_the_library() {
    let args = ["map", "assignment-part2", "--x", "k_se=100:10000:9:log", "--y", "mass=0.5:10:5", "--format", "json"];
    let (one, _, code) = hillsim(&args, "1", "");
    assert_eq!(code, 0);
    let (four, _, _) = hillsim(&args, "4", "");
    assert_eq!(one, four);
    let printed: serde_json::Value = serde_json::from_str(&one).unwrap();
    let base = hillsim::scenario::Scenario::preset("assignment-part2").unwrap();
    let x = hillsim::map::Axis { key: "k_se".into(), values: hillsim::map::parse_range("x", "100:10000:9:log").unwrap() };
    let y = hillsim::map::Axis { key: "mass".into(), values: hillsim::map::parse_range("y", "0.5:10:5").unwrap() };
    let library = hillsim::map::map(&base, &x, Some(&y)).unwrap();
    let amplification: Vec<f64> = printed["figures"]["power_amplification"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert_eq!(amplification, library.figures["power_amplification"]);
    // the CSV has a row per point, x fastest
    let (csv, _, _) = hillsim(&["map", "assignment-part2", "--x", "k_se=100:10000:9:log", "--y", "mass=0.5:10:5", "--figure", "power_amplification"], "2", "");
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows[0], "k_se,mass,power_amplification,stop_reason");
    assert_eq!(rows.len(), 1 + 45);
    let second: Vec<&str> = rows[2].split(',').collect();
    assert_eq!(second[0].parse::<f64>().unwrap(), x.values[1]);
    assert_eq!(second[2].parse::<f64>().unwrap(), library.figures["power_amplification"][1]);
}

#[test]
fn bad_map_arguments_are_named() {
    for (args, words) in [
        (vec!["--x", "k_se=1:2"], vec!["--x", "FROM:TO:N"]),
        (vec!["--x", "k_se=1:2:0"], vec!["--x", "N = 0"]),
        (vec!["--x", "k_se=1:2:99999999"], vec!["--x", "10000"]),
        (vec!["--x", "k_se"], vec!["--x", "KEY=FROM:TO:N"]),
        (vec!["--x", "no_such=1:2:2"], vec!["no_such"]),
        (vec!["--x", "k_se=-5:10:3"], vec!["k_se", "-5"]),
        (vec!["--x", "k_se=0:10:3:log"], vec!["log"]),
        (vec!["--x", "k_se=100:200:2", "--figure", "nope"], vec!["--figure", "nope", "power_amplification"]),
    ] {
        let mut all = vec!["map", "assignment-part2"];
        all.extend(&args);
        let (out, err, code) = hillsim(&all, "2", "");
        assert_eq!(code, 2, "{args:?}: {out}{err}");
        assert!(!err.contains("panicked"), "{err}");
        for w in words {
            assert!(err.contains(w), "{args:?}: {err}");
        }
    }
}

#[test]
fn batch_keeps_the_input_order_and_reports_bad_lines() {
    let scenario = |k: f64| hillsim::scenario::Scenario::preset("assignment-part2").unwrap().with_number("k_se", k).unwrap();
    let ks: Vec<f64> = (0..40).map(|i| 200.0 + 100.0 * i as f64).collect();
    let mut input: String = ks.iter().map(|&k| serde_json::to_string(&scenario(k)).unwrap() + "\n").collect();
    input.push_str("\n{\"model\": 3}\nnot json\n");
    let (out, _, code) = hillsim(&["batch"], "4", &input);
    assert_eq!(code, 0);
    let lines: Vec<serde_json::Value> = out.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 42, "blank lines skipped");
    for (i, &k) in ks.iter().enumerate() {
        let expected = hillsim::summarize(&scenario(k)).unwrap();
        assert_eq!(lines[i]["peak_mass_power"].as_f64().unwrap().to_bits(), expected.peak_mass_power.unwrap().to_bits());
    }
    assert_eq!(lines[40]["line"], 42);
    assert!(lines[40]["error"].as_str().unwrap().contains("model"));
    assert_eq!(lines[41]["line"], 43);
}
