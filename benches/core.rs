//! Native benchmarks of the hillsim core (criterion, short measurement times).
//!
//! `cargo bench --bench core` runs the criterion groups:
//! - `course`: whole runs of the assignment's Part 1 (isometric) and Part 2 (mass), and one bare
//!   forward-Euler step of each (per-step cost without the output recorder);
//! - `millard`: whole 0.5 s runs, isometric and suspended, damped / undamped / rigid tendon,
//!   at the preset tolerance (1e-7);
//! - `curves`: Millard quintic-Bézier value+derivative and the course curves, per evaluation;
//! - `scenario`: parsing/validating scenario JSON and applying one `--set` override (what a
//!   sweep does per point), and a native 100-point K_SE sweep.
//!
//! A second mode, for `tools/bench-wasm.mjs` (wasm against native in the same session): with
//! `HILLSIM_NATIVE_TIMING=<spec.json>` the binary skips criterion, runs each job of the spec
//! and prints one JSON object per job on stdout. A spec is
//! `{"jobs": [{"label": "...", "scenario": {...complete scenario...}, "repeats": N,
//!   "rounds": R, "kind": "repeat" | "simulate_json" | "sweep", "key": "k_se", "values": [...]}]}`.
//! `repeat` is the native twin of the wasm `benchRepeat` (parse once, run N times, sum the final
//! tendon forces); `simulate_json` parses the JSON text every run (the native twin of a
//! `simulate()` call without the boundary); `sweep` runs `hillsim::sweep::sweep`.

use criterion::{black_box, BenchmarkId, Criterion, Throughput};
use hillsim::curves::course;
use hillsim::curves::millard::{CurveMode, MillardCurves};
use hillsim::integrate::{euler_step, StepStats};
use hillsim::scenario::Scenario;
use std::time::{Duration, Instant};

fn preset(name: &str, overrides: &[&str]) -> Scenario {
    let base = Scenario::preset(name).expect("preset");
    if overrides.is_empty() {
        base
    } else {
        base.with_overrides(overrides).expect("overrides")
    }
}

fn bench_course(c: &mut Criterion) {
    let mut group = c.benchmark_group("course");
    group.warm_up_time(Duration::from_millis(300)).measurement_time(Duration::from_millis(1500)).sample_size(30);
    for (label, name) in [("part1", "assignment-part1"), ("part2", "assignment-part2")] {
        let scenario = preset(name, &[]);
        let steps = hillsim::simulate(&scenario).expect("run").summary.integrator_stats.accepted_steps;
        // whole run, including the output recorder and the summary; throughput = Euler steps
        group.throughput(Throughput::Elements(steps));
        group.bench_function(BenchmarkId::new("run", label), |b| b.iter(|| hillsim::simulate(black_box(&scenario)).expect("run")));
        // one bare forward-Euler step of the same ODE (no recording)
        let (mut sim, y0) = hillsim::run::prepare(&scenario).expect("prepare");
        group.throughput(Throughput::Elements(1));
        group.bench_function(BenchmarkId::new("euler_step", label), |b| {
            let (mut stats, mut y) = (StepStats::default(), y0.clone());
            // (each step from the same state: the copy is part of the measured time)
            b.iter(|| {
                y.copy_from_slice(&y0);
                euler_step(&mut sim, black_box(0.05), black_box(&mut y), 0.001, &mut stats);
                y[0]
            })
        });
    }
    group.finish();
}

/// (label, preset, overrides) of the Millard runs.
const MILLARD_CASES: [(&str, &str, &[&str]); 6] = [
    ("isometric_damped", "millard-isometric", &["fiber_damping=0.1"]),
    ("isometric_undamped", "millard-isometric", &["fiber_damping=0"]),
    ("isometric_rigid", "millard-isometric", &["rigid_tendon=true", "fiber_damping=0.1"]),
    ("suspended_damped", "millard-suspended", &["fiber_damping=0.1"]),
    ("suspended_undamped", "millard-suspended", &["fiber_damping=0"]),
    ("suspended_rigid", "millard-suspended", &["rigid_tendon=true", "fiber_damping=0.1"]),
];

fn bench_millard(c: &mut Criterion) {
    let mut group = c.benchmark_group("millard");
    group.warm_up_time(Duration::from_millis(300)).measurement_time(Duration::from_millis(1500)).sample_size(20);
    for (label, name, overrides) in MILLARD_CASES {
        let scenario = preset(name, overrides);
        let steps = hillsim::simulate(&scenario).expect("run").summary.integrator_stats.accepted_steps;
        group.throughput(Throughput::Elements(steps));
        group.bench_function(BenchmarkId::new("run", label), |b| b.iter(|| hillsim::simulate(black_box(&scenario)).expect("run")));
    }
    group.finish();
}

const CURVE_POINTS: usize = 256;

fn grid(from: f64, to: f64) -> Vec<f64> {
    (0..CURVE_POINTS).map(|i| from + (to - from) * i as f64 / (CURVE_POINTS - 1) as f64).collect()
}

fn bench_curves(c: &mut Criterion) {
    let mut group = c.benchmark_group("curves");
    group.warm_up_time(Duration::from_millis(200)).measurement_time(Duration::from_millis(800)).sample_size(20);
    group.throughput(Throughput::Elements(CURVE_POINTS as u64));
    let curves = MillardCurves::for_muscle(CurveMode::Damped, 0.049, 1.4);
    let undamped = MillardCurves::for_muscle(CurveMode::UndampedElastic, 0.049, 1.4);
    // arguments spanning each curve's working range (and a little beyond its ends)
    let cases = [
        ("millard_active_force_length", &curves.active_force_length, grid(0.3, 2.0)),
        ("millard_fiber_force_length", &curves.fiber_force_length, grid(0.8, 1.8)),
        ("millard_force_velocity", &curves.force_velocity, grid(-1.1, 1.1)),
        ("millard_force_velocity_inverse", &undamped.force_velocity_inverse, grid(0.0, 1.4)),
        ("millard_tendon_force_length", &curves.tendon_force_length, grid(0.99, 1.06)),
    ];
    for (label, curve, xs) in &cases {
        group.bench_function(*label, |b| {
            b.iter(|| {
                let mut sum = 0.0;
                for &x in xs {
                    let (v, d) = curve.value_and_derivative(black_box(x));
                    sum += v + d;
                }
                sum
            })
        });
    }
    let lengths = grid(0.4, 1.6);
    group.bench_function("course_active_force_length", |b| {
        b.iter(|| lengths.iter().map(|&x| course::active_force_length(black_box(x))).sum::<f64>())
    });
    let forces = grid(0.0, 1.2);
    group.bench_function("course_hill_shortening_velocity", |b| {
        b.iter(|| forces.iter().map(|&f| course::hill_shortening_velocity(black_box(0.9), black_box(f), 0.25, 2.0)).sum::<f64>())
    });
    group.finish();
}

fn bench_scenario(c: &mut Criterion) {
    let mut group = c.benchmark_group("scenario");
    group.warm_up_time(Duration::from_millis(200)).measurement_time(Duration::from_millis(1000)).sample_size(20);
    let part2 = preset("assignment-part2", &[]);
    let text = part2.to_json();
    group.bench_function("from_json_part2", |b| b.iter(|| Scenario::from_json(black_box(&text)).expect("parse")));
    group.bench_function("with_override_part2", |b| b.iter(|| part2.with_overrides(&["k_se=1234.5"]).expect("override")));
    let values = log_space(100.0, 100_000.0, 100);
    group.sample_size(10).measurement_time(Duration::from_millis(2500));
    group.bench_function("sweep_k_se_100_part2", |b| b.iter(|| hillsim::sweep::sweep(&part2, "k_se", black_box(&values)).expect("sweep")));
    group.finish();
}

fn log_space(from: f64, to: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| from * (to / from).powf(i as f64 / (n - 1).max(1) as f64)).collect()
}

// ---- the timing mode used by tools/bench-wasm.mjs ------------------------------------------

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

fn timing_mode(path: &str) {
    use serde_json::{json, Value};
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let spec: Value = serde_json::from_str(&text).expect("spec JSON");
    for job in spec["jobs"].as_array().expect("jobs") {
        let label = job["label"].as_str().unwrap_or("job").to_string();
        let kind = job["kind"].as_str().unwrap_or("repeat");
        let repeats = job["repeats"].as_u64().unwrap_or(100).max(1);
        let rounds = job["rounds"].as_u64().unwrap_or(5).max(1);
        let scenario_text = serde_json::to_string(&job["scenario"]).expect("scenario");
        let scenario = Scenario::from_json(&scenario_text).unwrap_or_else(|e| panic!("{label}: {e}"));
        let values: Vec<f64> = job["values"].as_array().map(|a| a.iter().filter_map(Value::as_f64).collect()).unwrap_or_default();
        let key = job["key"].as_str().unwrap_or("k_se").to_string();
        let mut checksum = 0.0;
        let once = || -> f64 {
            match kind {
                "simulate_json" => {
                    let s = Scenario::from_json(black_box(&scenario_text)).expect("parse");
                    hillsim::simulate(&s).expect("run").summary.final_tendon_force
                }
                "sweep" => hillsim::sweep::sweep(&scenario, &key, black_box(&values)).expect("sweep").peak_tendon_force.iter().sum(),
                _ => hillsim::simulate(black_box(&scenario)).expect("run").summary.final_tendon_force,
            }
        };
        // warm-up: one round's worth, at most ~0.2 s
        let warm_start = Instant::now();
        for _ in 0..repeats {
            black_box(once());
            if warm_start.elapsed() > Duration::from_millis(200) {
                break;
            }
        }
        let mut per_call = Vec::with_capacity(rounds as usize);
        for round in 0..rounds {
            let start = Instant::now();
            let mut sum = 0.0;
            for _ in 0..repeats {
                sum += once();
            }
            per_call.push(start.elapsed().as_secs_f64() / repeats as f64);
            if round == 0 {
                checksum = sum;
            }
        }
        let min = per_call.iter().copied().fold(f64::INFINITY, f64::min);
        let med = median(&mut per_call.clone());
        println!(
            "{}",
            json!({ "label": label, "kind": kind, "repeats": repeats, "rounds": rounds, "median_s": med, "min_s": min, "all_s": per_call, "checksum": checksum })
        );
    }
}

fn main() {
    if let Ok(path) = std::env::var("HILLSIM_NATIVE_TIMING") {
        timing_mode(&path);
        return;
    }
    let mut criterion = Criterion::default().configure_from_args();
    bench_course(&mut criterion);
    bench_millard(&mut criterion);
    bench_curves(&mut criterion);
    bench_scenario(&mut criterion);
    criterion.final_summary();
}
