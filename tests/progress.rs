//! The observed run (`run::progress::simulate_observed`): it reports the simulated time at a
//! bounded rate, equals the plain run bit for bit, and stops soon when told to.
#![cfg(not(target_arch = "wasm32"))]

use hillsim::run::progress::simulate_observed;
use hillsim::scenario::{Scenario, PRESET_NAMES};
use std::time::Instant;

fn heavy() -> Scenario {
    Scenario::preset("millard-suspended").unwrap().with_overrides(&["t_end=10000", "tolerance=1e-13", "output_dt=10"]).unwrap()
}

fn same_bits(a: &hillsim::Run, b: &hillsim::Run, what: &str) {
    assert_eq!(a.data.len(), b.data.len(), "{what}");
    assert!(a.data.iter().zip(&b.data).all(|(x, y)| x.to_bits() == y.to_bits()), "{what}: columns differ");
    assert_eq!(serde_json::to_string(&a.summary).unwrap(), serde_json::to_string(&b.summary).unwrap(), "{what}");
}

#[test]
fn an_observed_run_equals_the_plain_run_bit_for_bit() {
    let mut cases: Vec<(String, Scenario)> = PRESET_NAMES.iter().map(|n| (n.to_string(), Scenario::preset(n).unwrap())).collect();
    for (preset, sets) in [("millard-suspended", vec!["t_end=20", "output_dt=0.01"]), ("millard-suspended", vec!["method=rk4", "dt=0.0001"]), ("assignment-part1", vec!["t_end=5"]), ("throw", vec!["tolerance=1e-10"])] {
        cases.push((format!("{preset} {sets:?}"), Scenario::preset(preset).unwrap().with_overrides(&sets).unwrap()));
    }
    for (what, s) in cases {
        let plain = hillsim::simulate(&s).unwrap();
        let mut times = Vec::new();
        let observed = simulate_observed(&s, &mut |t: f64| {
            times.push(t);
            true
        })
        .unwrap()
        .expect("not stopped");
        same_bits(&plain, &observed, &what);
        // the times reported go forward and stay within the run
        assert!(times.windows(2).all(|w| w[0] <= w[1]) && times.iter().all(|t| (0.0..=s.t_end).contains(t)), "{what}: {times:?}");
    }
}

#[test]
fn a_long_run_reports_often_and_stops_within_100_ms_when_told() {
    let s = heavy();
    let started = Instant::now();
    let mut last = started;
    let (mut reports, mut longest_gap, mut stopped_at) = (0, 0.0f64, None);
    let result = simulate_observed(&s, &mut |t: f64| {
        let now = Instant::now();
        longest_gap = longest_gap.max((now - last).as_secs_f64());
        last = now;
        reports += 1;
        // stop after 0.3 s of work
        if (now - started).as_secs_f64() > 0.3 {
            stopped_at = Some((now, t));
            return false;
        }
        true
    })
    .unwrap();
    let (when, t) = stopped_at.expect("it was stopped");
    let latency = when.elapsed().as_secs_f64();
    println!("{reports} reports, longest gap {:.3} ms, stopped at t = {t} s, returned {:.3} ms after", longest_gap * 1e3, latency * 1e3);
    assert!(result.is_none());
    assert!(latency < 0.1, "{latency} s");
    // the core asks often enough for a 50 ms report rate
    assert!(longest_gap < 0.05, "{longest_gap} s");
    assert!(t > 0.0 && t < s.t_end);
}

#[test]
fn a_sliced_run_equals_the_plain_run_bit_for_bit() {
    use hillsim::run::progress::SlicedRun;
    let mut cases: Vec<(String, Scenario)> = PRESET_NAMES.iter().map(|n| (n.to_string(), Scenario::preset(n).unwrap())).collect();
    for (preset, sets) in [
        ("millard-suspended", vec!["t_end=20", "output_dt=0.01"]),
        ("millard-suspended", vec!["method=rk4", "dt=0.0001"]),
        ("assignment-part1", vec!["t_end=5"]),
        ("assignment-part1", vec!["k_se=100000"]),
        ("throw", vec!["tolerance=1e-10"]),
        ("millard-suspended", vec!["t_end=2", "max_steps=500"]),
    ] {
        cases.push((format!("{preset} {sets:?}"), Scenario::preset(preset).unwrap().with_overrides(&sets).unwrap()));
    }
    for (what, s) in cases {
        let plain = hillsim::simulate(&s).unwrap();
        // slices of odd sizes, and to times
        for slice in [1u64, 7, 1000] {
            let mut run = SlicedRun::start(&s).unwrap();
            let mut last = 0.0;
            let mut slices = 0;
            while !run.advance(f64::INFINITY, slice) {
                assert!(run.time() >= last && run.time() <= s.t_end, "{what}: time {} after {last}", run.time());
                last = run.time();
                slices += 1;
            }
            same_bits(&plain, &run.finish(), &format!("{what}, slices of {slice} steps ({slices})"));
        }
        let mut run = SlicedRun::start(&s).unwrap();
        for k in 1..=10 {
            run.advance(s.t_end * k as f64 / 10.0, u64::MAX);
            assert!(run.time() >= (s.t_end * k as f64 / 10.0).min(plain.summary.stop_time) - 1e-12 || k == 10, "{what}: {} at slice {k}", run.time());
        }
        same_bits(&plain, &run.finish(), &format!("{what}, to tenths of t_end"));
    }
}

#[test]
fn a_sliced_heavy_run_takes_slices_of_a_few_ms() {
    use hillsim::run::progress::SlicedRun;
    let mut run = SlicedRun::start(&heavy()).unwrap();
    let mut longest: f64 = 0.0;
    for _ in 0..50 {
        let start = Instant::now();
        assert!(!run.advance(f64::INFINITY, 2000));
        longest = longest.max(start.elapsed().as_secs_f64());
    }
    println!("50 slices of 2000 steps reach t = {} s; longest slice {:.2} ms", run.time(), longest * 1e3);
    assert!(longest < 0.05, "{longest} s");
    assert!(run.time() > 0.0);
}
