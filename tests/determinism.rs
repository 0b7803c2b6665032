//! Determinism: the same scenario gives the same numbers on every run, on every path
//! (library, CLI, sweep, threads), and natively as in wasm.
//!
//! Native against wasm: `tests/web_hardening.rs` holds a table of reference figures (run
//! lengths, summary figures and sampled columns of a dozen scenarios) between the markers
//! `BEGIN NATIVE REFERENCE` / `END NATIVE REFERENCE`. The table was computed by this file's
//! native code path (`figures`), and `native_matches_the_reference_table_used_by_the_wasm_test`
//! re-checks it here to 1e-12 relative; the wasm test computes the same figures through the JS
//! API and checks them against the same table, also to 1e-12 relative. So native and wasm agree
//! to 1e-12 relative through one committed table. (The tolerance is not 0: wasm's libm and the
//! native one may round exp/ln/sin/cos differently in the last bit.) After an intended change
//! of the numbers, regenerate the table with
//! `HILLSIM_WRITE_REFERENCE=1 cargo test --release --test determinism native_matches`.
#![cfg(not(target_arch = "wasm32"))]

use hillsim::scenario::Scenario;
use hillsim::Run;
use std::process::Command;

/// The reference scenarios: a preset and `--set` overrides (simple key=value, no JSON).
/// Keep in step with `REFERENCE` in tests/web_hardening.rs (the write mode regenerates it).
const CASES: &[(&str, &[&str])] = &[
    ("assignment-part1", &[]),
    ("assignment-part1", &["k_se=10000", "method=rk4", "dt=0.0005"]),
    ("assignment-part1", &["model.force_state=true", "t_end=0.3"]),
    ("assignment-part2", &[]),
    ("assignment-part2", &["k_se=2000", "mass=2.5", "tau=0.01"]),
    ("course-suspended", &[]),
    ("course-suspended", &["mass=5"]),
    ("millard-isometric", &[]),
    ("millard-isometric", &["fiber_damping=0", "t_end=0.2"]),
    ("millard-isometric", &["rigid_tendon=true", "pennation=0.3", "t_end=0.2"]),
    ("millard-suspended", &[]),
    ("millard-suspended", &["fiber_damping=0", "t_end=0.2"]),
    ("millard-suspended", &["rigid_tendon=true", "t_end=0.2"]),
];

fn scenario(preset: &str, sets: &[&str]) -> Scenario {
    Scenario::preset(preset).unwrap().with_overrides(sets).unwrap()
}

fn run(preset: &str, sets: &[&str]) -> Run {
    hillsim::simulate(&scenario(preset, sets)).unwrap()
}

/// The figures compared across platforms: rows, last time, summary figures, and the tendon
/// force, muscle length and muscle work at 8 evenly spaced rows. The wasm test computes the
/// same list from the JS API's columns (`figures` there mirrors this one).
fn figures(run: &Run) -> Vec<f64> {
    let s = &run.summary;
    let mut out = vec![
        run.rows() as f64,
        s.stop_time,
        s.peak_tendon_force,
        s.time_of_peak_force,
        s.peak_muscle_power,
        s.muscle_work,
        s.min_muscle_length,
        s.final_muscle_length,
        s.final_tendon_force,
        s.time_to_90_percent_force.unwrap_or(-1.0),
    ];
    let rows = run.rows();
    for name in ["tendon_force", "muscle_length", "muscle_work"] {
        let column = run.column(name).unwrap();
        for k in 0..8 {
            out.push(column[k * (rows - 1) / 7]);
        }
    }
    out
}

fn close(a: f64, b: f64) -> bool {
    // 1e-12 relative, with an absolute floor for values that are (close to) zero
    a == b || (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-6)
}

#[test]
fn same_scenario_same_numbers_on_every_run() {
    for (preset, sets) in CASES {
        let first = run(preset, sets);
        for _ in 0..2 {
            assert!(run(preset, sets) == first, "{preset} {sets:?}: a repeated run differs");
        }
    }
}

#[test]
fn runs_on_other_threads_give_the_same_numbers() {
    let reference: Vec<Run> = CASES.iter().map(|(p, s)| run(p, s)).collect();
    let handles: Vec<_> = (0..2)
        .map(|_| std::thread::spawn(|| CASES.iter().map(|(p, s)| run(p, s)).collect::<Vec<Run>>()))
        .collect();
    for handle in handles {
        let runs = handle.join().unwrap();
        for (i, r) in runs.iter().enumerate() {
            assert!(r == &reference[i], "{:?}: differs on another thread", CASES[i]);
        }
    }
}

#[test]
fn one_scenario_after_another_does_not_leak_state() {
    // the velocity solve warm-starts from the previous sample: it must not carry across runs
    let alone = run("millard-suspended", &[]);
    let _ = run("millard-isometric", &["fiber_damping=0"]);
    let _ = run("millard-suspended", &["mass=0.5"]);
    assert!(run("millard-suspended", &[]) == alone);
}

#[test]
fn cli_prints_the_library_numbers_bit_for_bit() {
    // CSV numbers are written with Rust's shortest round-trip format and read back exactly
    for (preset, sets) in &CASES[..6] {
        let mut command = Command::new(env!("CARGO_BIN_EXE_hillsim"));
        command.args(["run", preset]);
        for set in *sets {
            command.args(["--set", set]);
        }
        let output = command.output().unwrap();
        assert!(output.status.success(), "{preset} {sets:?}: {}", String::from_utf8_lossy(&output.stderr));
        let text = String::from_utf8(output.stdout).unwrap();
        let library = run(preset, sets);
        let mut lines = text.lines();
        assert_eq!(lines.next().unwrap(), library.names().join(","));
        let mut rows = 0;
        for (row, line) in lines.enumerate() {
            for (c, cell) in line.split(',').enumerate() {
                let value: f64 = cell.parse().unwrap();
                assert_eq!(value.to_bits(), library.column_data(c)[row].to_bits(), "{preset} {sets:?} row {row} column {c}");
            }
            rows += 1;
        }
        assert_eq!(rows, library.rows());
    }
}

#[test]
fn sweep_gives_the_numbers_of_the_single_runs() {
    let base = scenario("assignment-part2", &[]);
    let values = [500.0, 2000.0, 10000.0];
    let sweep = hillsim::sweep::sweep(&base, "k_se", &values).unwrap();
    for (i, k) in values.iter().enumerate() {
        let single = hillsim::simulate(&base.with_overrides(&[format!("k_se={k:?}")]).unwrap()).unwrap();
        assert_eq!(sweep.peak_muscle_power[i].to_bits(), single.summary.peak_muscle_power.to_bits());
        assert_eq!(sweep.muscle_work[i].to_bits(), single.summary.muscle_work.to_bits());
        assert_eq!(sweep.stop_time[i].to_bits(), single.summary.stop_time.to_bits());
    }
}

#[test]
fn a_sweep_reports_each_point_and_goes_on_past_a_bad_one() {
    // a mass the muscle cannot hold is one point's error, not the sweep's
    let hanging = scenario("millard-suspended", &[]);
    let sweep = hillsim::sweep::sweep(&hanging, "mass", &[1.0, 100.0, 2.0]).unwrap();
    assert!(sweep.error[0].is_none() && sweep.error[2].is_none());
    assert!(sweep.error[1].as_deref().is_some_and(|e| e.contains("cannot hold the 100 kg mass")), "{:?}", sweep.error);
    assert!(sweep.peak_tendon_force[1].is_nan() && sweep.stop_reason[1].is_none());
    assert_eq!(sweep.stop_reason[0], Some(hillsim::StopReason::TimeLimit));
    // a value the field does not take is the request's error, naming the field
    let base = scenario("assignment-part1", &[]);
    let refused = hillsim::sweep::sweep(&base, "k_se", &[500.0, 0.0]).unwrap_err();
    assert_eq!(refused.field(), Some("model.k_se"));
    let sweep = hillsim::sweep::sweep(&base, "k_se", &[500.0]).unwrap();
    // an isometric run has no mass: its mass figures are NaN, not 0
    assert!(sweep.peak_mass_power[0].is_nan() && sweep.power_amplification[0].is_nan());
    // a system's own figures, per point
    let joint = hillsim::sweep::sweep(&scenario("elbow-flexion", &[]), "system.load_mass", &[1.0, 2.0]).unwrap();
    let single = hillsim::simulate(&scenario("elbow-flexion", &["system.load_mass=1"])).unwrap();
    assert_eq!(joint.figures["final_joint_angle"][0].to_bits(), single.summary.figures["final_joint_angle"].to_bits());
    assert!(!joint.figures.contains_key("release_range"));
    // the tendon stiffness of either model, by the same key
    let millard = scenario("millard-isometric", &[]);
    let by_stiffness = hillsim::sweep::sweep(&millard, "tendon_stiffness", &[5000.0]).unwrap();
    let by_strain = hillsim::simulate(&millard.with_overrides(&["tendon_stiffness=5000"]).unwrap()).unwrap();
    assert_eq!(by_stiffness.peak_tendon_force[0].to_bits(), by_strain.summary.peak_tendon_force.to_bits());
    assert!((millard.with_tendon_stiffness(5000.0).unwrap().tendon_stiffness() - 5000.0).abs() < 1e-9);
}

#[test]
fn preset_json_round_trip_gives_the_same_run() {
    // `hillsim scenario PRESET > f.json; hillsim run f.json` is `hillsim run PRESET`
    for (preset, sets) in CASES {
        let s = scenario(preset, sets);
        let back = Scenario::from_json(&s.to_json()).unwrap();
        assert_eq!(back, s, "{preset} {sets:?}");
        assert!(hillsim::simulate(&back).unwrap() == hillsim::simulate(&s).unwrap());
    }
}

#[test]
fn scenario_json_round_trip_is_exact_for_every_float() {
    // FAILS until serde_json parses floats exactly. `Scenario::to_json` writes the shortest
    // round-trip text, but serde_json's default float parser is not correctly rounded: some
    // values come back one ulp off (0.011163202154144661 → 0.01116320215414466), so a scenario
    // saved as JSON (CLI files, the page's URL state, JSON text given to the JS API) does not run
    // exactly as the original, and `--set` values can be off by an ulp too.
    // Fix (Cargo.toml): serde_json = { version = "1", features = ["float_roundtrip"] }.
    let tricky: [f64; 7] = [0.011163202154144661, 0.012898065377403243, 9.999999999999998, 0.10000000000000002, 0.0010000000000000002, 2.2250738585072014e-8, 123456.78901234567];
    let mut wrong = Vec::new();
    for x in tricky {
        let text = format!("{x:?}");
        let parsed: f64 = serde_json::from_str(&text).unwrap();
        if parsed.to_bits() != x.to_bits() {
            wrong.push(format!("{text} → {parsed:?}"));
        }
        // and through a whole scenario (as the tendon stiffness, whose range takes them all)
        let mut s = scenario("assignment-part2", &[]);
        if let hillsim::scenario::Model::Course(params) = &mut s.model {
            params.k_se = x;
        }
        let back = Scenario::from_json(&s.to_json()).unwrap();
        if back != s {
            wrong.push(format!("a scenario with model.k_se = {x:?} reads back changed"));
        }
    }
    assert!(wrong.is_empty(), "JSON does not round-trip: {wrong:?}");
}

// ---- the native reference table used by the wasm test -------------------------------------------

const WEB_TEST: &str = "tests/web_hardening.rs";
const BEGIN: &str = "// BEGIN NATIVE REFERENCE";
const END: &str = "// END NATIVE REFERENCE";

/// The table as Rust source: one line per case, `(preset, &[sets], &[figures]),`.
fn table_source() -> String {
    let mut out = String::from("const REFERENCE: &[(&str, &[&str], &[f64])] = &[\n");
    for (preset, sets) in CASES {
        let numbers: Vec<String> = figures(&run(preset, sets)).iter().map(|x| format!("{x:?}")).collect();
        let sets: Vec<String> = sets.iter().map(|s| format!("{s:?}")).collect();
        out.push_str(&format!("    ({preset:?}, &[{}], &[{}]),\n", sets.join(", "), numbers.join(", ")));
    }
    out.push_str("];\n");
    out
}

/// Parse the table back: (preset, sets, figures) per line.
fn parse_table(text: &str) -> Vec<(String, Vec<String>, Vec<f64>)> {
    let body = &text[text.find(BEGIN).expect("BEGIN marker")..text.find(END).expect("END marker")];
    body.lines()
        .filter(|l| l.trim_start().starts_with("(\""))
        .map(|line| {
            let line = line.trim().trim_start_matches('(').trim_end_matches("),");
            let (preset, rest) = line.split_once(", &[").unwrap();
            let (sets, numbers) = rest.split_once("], &[").unwrap();
            let sets = sets.split("\", \"").map(|s| s.trim_matches('"').to_string()).filter(|s| !s.is_empty()).collect();
            let numbers = numbers.trim_end_matches(']').split(", ").map(|x| x.parse().unwrap()).collect();
            (preset.trim_matches('"').to_string(), sets, numbers)
        })
        .collect()
}

#[test]
fn native_matches_the_reference_table_used_by_the_wasm_test() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(WEB_TEST);
    let text = std::fs::read_to_string(&path).unwrap();
    if std::env::var_os("HILLSIM_WRITE_REFERENCE").is_some() {
        let start = text.find(BEGIN).unwrap();
        let start = start + text[start..].find('\n').unwrap() + 1;
        let end = text.find(END).unwrap();
        let updated = format!("{}{}{}", &text[..start], table_source(), &text[end..]);
        std::fs::write(&path, updated).unwrap();
        return;
    }
    let table = parse_table(&text);
    assert_eq!(table.len(), CASES.len(), "the table in {WEB_TEST} is out of date: regenerate it (see the file comment)");
    for ((preset, sets), (t_preset, t_sets, reference)) in CASES.iter().zip(&table) {
        assert_eq!((*preset, sets.to_vec()), (t_preset.as_str(), t_sets.iter().map(String::as_str).collect::<Vec<_>>()));
        let native = figures(&run(preset, sets));
        assert_eq!(native.len(), reference.len());
        for (i, (a, b)) in native.iter().zip(reference).enumerate() {
            assert!(close(*a, *b), "{preset} {sets:?} figure {i}: native {a:?}, table {b:?}; regenerate the table if the change is intended");
        }
    }
}
