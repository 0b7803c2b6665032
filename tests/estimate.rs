//! The cost estimate (`run::estimate`) against measured runs: its right-hand-side evaluations
//! against the run's own count, and its seconds against the run's wall time, each within a
//! factor of 3, across presets, integrators, tolerances and run lengths.
#![cfg(not(target_arch = "wasm32"))]

use hillsim::run::estimate::estimate;
use hillsim::scenario::{Scenario, PRESET_NAMES};
use std::time::Instant;

/// Allowed ratio either way between estimate and measurement.
const FACTOR: f64 = 3.0;

fn scenario(preset: &str, sets: &[&str]) -> Scenario {
    Scenario::preset(preset).unwrap().with_overrides(sets).unwrap()
}

/// The cases: every preset as it is, and longer, tighter and fixed-step variants.
fn cases() -> Vec<(String, Scenario)> {
    let mut cases: Vec<(String, Scenario)> = PRESET_NAMES.iter().map(|name| (name.to_string(), Scenario::preset(name).unwrap())).collect();
    let variants: &[(&str, &[&str])] = &[
        ("millard-suspended", &["t_end=100", "output_dt=0.1"]),
        ("millard-suspended", &["t_end=100", "tolerance=1e-10", "output_dt=0.1"]),
        ("millard-suspended", &["t_end=100", "tolerance=1e-13", "output_dt=0.1"]),
        ("millard-suspended", &["t_end=20", "tolerance=1e-4", "output_dt=0.01"]),
        ("millard-suspended", &["t_end=20", "method=rk4", "dt=0.0001", "output_dt=0.01"]),
        ("millard-isometric", &["t_end=100", "output_dt=0.1"]),
        ("millard-isometric", &["t_end=100", "tolerance=1e-13", "output_dt=0.1"]),
        ("assignment-part2", &["t_end=100", "dt=0.0001", "output_dt=0.01"]),
        ("course-suspended", &["t_end=50", "output_dt=0.01"]),
        ("elbow-flexion", &["t_end=20", "output_dt=0.01"]),
    ];
    for (preset, sets) in variants {
        cases.push((format!("{preset} {}", sets.join(" ")), scenario(preset, sets)));
    }
    cases
}

fn ratio(estimated: f64, measured: f64) -> f64 {
    estimated / measured.max(1e-300)
}

#[test]
fn the_estimate_counts_the_evaluations_within_a_factor_of_3() {
    let mut worst: f64 = 1.0;
    for (what, s) in cases() {
        let e = estimate(&s).unwrap();
        let run = hillsim::simulate(&s).unwrap();
        let measured = run.summary.integrator_stats.rhs_evaluations as f64;
        let r = ratio(e.rhs_evaluations, measured);
        let early = run.summary.stop_reason != hillsim::StopReason::TimeLimit;
        println!("{what:60} evaluations: estimated {:>10.0} measured {measured:>10.0} ratio {r:.2}{}", e.rhs_evaluations, if early { " (stopped early: a bound)" } else { "" });
        if early {
            // a stop before t_end (a stop length, a joint limit) cannot be foreseen: a bound
            assert!(r >= 1.0 / FACTOR, "{what}: {e:?} against {measured} evaluations");
            continue;
        }
        assert!((1.0 / FACTOR..=FACTOR).contains(&r), "{what}: {e:?} against {measured} evaluations");
        assert!((e.rows / run.rows() as f64 - 1.0).abs() < 0.01 || run.summary.stop_reason != hillsim::StopReason::TimeLimit, "{what}: rows {} against {}", e.rows, run.rows());
        worst = worst.max(r.max(1.0 / r));
    }
    println!("worst ratio {worst:.2}");
}

/// Wall-clock time depends on the machine and its load, so this runs in `make bench` (its step
/// `estimate`: `cargo test --release --test estimate -- --ignored`), not in `make test`; the
/// evaluation counts above are the deterministic check of the same model.
#[test]
#[ignore = "timed: run by make bench"]
fn the_estimate_predicts_the_native_time_within_a_factor_of_3() {
    let mut worst: f64 = 1.0;
    for (what, s) in cases() {
        let e = estimate(&s).unwrap();
        // the fastest of 3 (the machine is shared)
        let measured = (0..3)
            .map(|_| {
                let start = Instant::now();
                std::hint::black_box(hillsim::simulate(&s).unwrap());
                start.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min);
        let r = ratio(e.seconds, measured);
        let early = hillsim::simulate(&s).unwrap().summary.stop_reason != hillsim::StopReason::TimeLimit;
        println!("{what:60} seconds: estimated {:>9.5} measured {measured:>9.5} ratio {r:.2}{}", e.seconds, if early { " (stopped early: a bound)" } else { "" });
        if early {
            assert!(r >= 1.0 / FACTOR, "{what}: {e:?} against {measured} s");
            continue;
        }
        assert!((1.0 / FACTOR..=FACTOR).contains(&r), "{what}: {e:?} against {measured} s");
        worst = worst.max(r.max(1.0 / r));
    }
    println!("worst ratio {worst:.2}");
}

/// A known miss, pinned so that it does not grow: a link segment that keeps swinging at a
/// tight tolerance is held by accuracy, not stability, and the bound does not model that
/// (measured: 46,239 evaluations against 8,398 estimated).
#[test]
fn a_swinging_link_at_a_tight_tolerance_is_underestimated_within_a_factor_of_6() {
    let s = scenario("elbow-flexion", &["t_end=20", "tolerance=1e-10", "output_dt=0.01"]);
    let e = estimate(&s).unwrap();
    let measured = hillsim::simulate(&s).unwrap().summary.integrator_stats.rhs_evaluations as f64;
    let r = ratio(e.rhs_evaluations, measured);
    println!("elbow-flexion t_end=20 tolerance=1e-10: ratio {r:.2}");
    assert!((1.0 / 6.0..=FACTOR).contains(&r), "{e:?} against {measured}");
}

#[test]
fn the_estimate_is_cheap() {
    // the case: 10,000 s at tol 1e-13 (seconds to run), estimated in well under a ms
    let s = scenario("millard-suspended", &["t_end=10000", "tolerance=1e-13", "output_dt=10"]);
    let start = Instant::now();
    let e = estimate(&s).unwrap();
    let took = start.elapsed().as_secs_f64();
    println!("estimate {e:?} in {took:.6} s");
    // and within the factor of the 27.2 M evaluations it takes (measured)
    assert!((27.2e6 / FACTOR..27.2e6 * FACTOR).contains(&e.rhs_evaluations), "{e:?}");
    // (a loose bound: a loaded machine must not fail it; the figure itself goes to BENCHMARKS.md)
    assert!(took < 0.05, "{took} s");
    assert!(e.seconds > 1.0 && e.seconds.is_finite(), "{e:?}");
}

#[test]
fn the_estimate_is_finite_for_every_preset_and_method() {
    for name in PRESET_NAMES {
        for method in ["euler", "rk4", "dopri45"] {
            let Ok(s) = Scenario::preset(name).unwrap().with_overrides(&[format!("method={method}")]) else { continue };
            let e = estimate(&s).unwrap();
            for value in [e.steps, e.rhs_evaluations, e.rows, e.seconds] {
                assert!(value.is_finite() && value > 0.0, "{name} {method}: {e:?}");
            }
        }
    }
}
