//! The summary-only path (`hillsim::summarize`: no columns) gives the same summary as the full
//! run (`simulate`), bit for bit: every preset, with and without an output interval, with a
//! step past the stability limit (the unstable stretch is dropped from both), and a stop
//! length. Random scenarios are checked in tests/properties.rs (`summary_only_*`).
#![cfg(not(target_arch = "wasm32"))]

use hillsim::scenario::{Scenario, PRESET_NAMES};

/// The two summaries as JSON text (shortest round-trip f64s: equal text is equal bits).
fn same(scenario: &Scenario, what: &str) {
    let full = hillsim::simulate(scenario).map(|run| serde_json::to_string(&run.summary).unwrap());
    let lean = hillsim::summarize(scenario).map(|summary| serde_json::to_string(&summary).unwrap());
    match (full, lean) {
        (Ok(full), Ok(lean)) => assert_eq!(full, lean, "{what}"),
        (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string(), "{what}"),
        (a, b) => panic!("{what}: full {a:?}, summary-only {b:?}"),
    }
}

#[test]
fn every_preset_gives_the_full_runs_summary() {
    for name in PRESET_NAMES {
        let preset = Scenario::preset(name).unwrap();
        same(&preset, name);
        // a row every few steps: the peaks between rows and t90 through them
        for output_dt in [0.002, 0.0035, 0.01] {
            if let Ok(s) = preset.with_number("output_dt", output_dt) {
                same(&s, &format!("{name}, output_dt {output_dt}"));
            }
        }
    }
}

#[test]
fn unstable_and_stopped_runs_give_the_full_runs_summary() {
    let part2 = Scenario::preset("assignment-part2").unwrap();
    for k in [500.0, 5e3, 1e5, 1e6, 1e7] {
        let s = part2.with_number("k_se", k).unwrap();
        same(&s, &format!("part 2, k_se {k}"));
        let part1 = Scenario::preset("assignment-part1").unwrap().with_number("k_se", k).unwrap();
        same(&part1, &format!("part 1, k_se {k}"));
    }
    for mass in [0.01, 0.5, 50.0, 500.0] {
        same(&part2.with_number("mass", mass).unwrap(), &format!("part 2, mass {mass}"));
    }
    let suspended = Scenario::preset("millard-suspended").unwrap();
    for mass in [0.1, 1.0, 5.0] {
        if let Ok(s) = suspended.with_number("mass", mass) {
            same(&s, &format!("millard suspended, mass {mass}"));
        }
    }
}

#[test]
fn a_summary_only_run_records_two_rows_but_counts_them_all() {
    let part2 = Scenario::preset("assignment-part2").unwrap();
    let full = hillsim::simulate(&part2).unwrap();
    let lean = hillsim::summarize(&part2).unwrap();
    assert!(full.rows() > 100);
    assert_eq!(lean.rows, full.rows());
}
