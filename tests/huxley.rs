//! Huxley's 1957 cross-bridge model: against its closed forms (the isometric rise, the steady
//! distribution and force at constant shortening speed), the grid's convergence order, the
//! assignment's Parts 1 and 2 with the cross-bridge element, every system and experiment, and
//! bad input.
#![cfg(not(target_arch = "wasm32"))]

use hillsim::muscles::huxley::{distribution, HuxleyMuscle, HuxleyParams, Kinetics};
use hillsim::muscles::Muscle;
use hillsim::scenario::{Integrator, Model, Scenario, System};
use hillsim::systems::path::LengthProgram;
use serde_json::json;

const F0: f64 = 20.0;

/// A Huxley scenario: full activation at once, a tendon `k_se` stiff, on `system`, RK4 at `dt`.
fn scenario(params: HuxleyParams, system: System, t_end: f64, dt: f64) -> Scenario {
    let mut s = Scenario::preset("huxley-part1").unwrap();
    s.model = Model::Huxley(params);
    s.system = system;
    s.t_end = t_end;
    s.integrator = Integrator::Rk4 { dt };
    // a row every millisecond (or every step above that)
    s.output_dt = Some(dt * (1e-3 / dt).round().max(1.0));
    s.stop_norm_muscle_length = None;
    Scenario::from_value(&s.to_value()).unwrap()
}

fn clamped(bins: usize, k_se: f64) -> HuxleyParams {
    HuxleyParams { bins, k_se, ignore_activation_dynamics: true, ..HuxleyParams::default() }
}

fn column<'a>(run: &'a hillsim::output::Run, name: &str) -> &'a [f64] {
    run.column(name).unwrap_or_else(|| panic!("no column {name}"))
}

/// A path shortening at `speed` [m/s] from its rest length from t = 0 (past `t_end`).
fn ramp(params: &HuxleyParams, speed: f64, t_end: f64) -> System {
    let rest = params.optimal_length + params.tendon_slack_length;
    let end = 1.2 * t_end;
    System::Path { length: LengthProgram::Points { points: vec![[0.0, rest], [end, rest - speed * end]] } }
}

#[test]
fn isometric_rise_follows_the_closed_form() {
    let params = clamped(400, 1e9);
    let run = hillsim::simulate(&scenario(params.clone(), System::Isometric { musculotendon_length: None }, 0.5, 1e-4)).unwrap();
    let kinetics = Kinetics::of(&params);
    let (time, force) = (column(&run, "time"), column(&run, "muscle_force"));
    let worst = time.iter().zip(force).map(|(&t, &f)| (f / params.max_isometric_force - kinetics.isometric_force(1.0, t)).abs()).fold(0.0, f64::max);
    let last = force[force.len() - 1] / params.max_isometric_force;
    eprintln!("isometric rise: max |F/F0 − closed form| = {worst:.2e}; F/F0 at 0.5 s = {last:.6}");
    assert!(worst < 1e-4, "{worst:e}");
    // the closed form reaches F0 at α = 1 (slowly: the bridges near x = 0 attach slowly)
    assert!((kinetics.isometric_force(1.0, 50.0) - 1.0).abs() < 1e-6);
}

/// The late force of a run shortening at `speed` [m/s of fiber] and the last row's distribution.
/// (The fiber shortens by at most half its optimal length: 0.1 m.)
fn steady_run(params: &HuxleyParams, speed: f64, t_end: f64, dt: f64) -> (f64, Vec<f64>, Vec<f64>) {
    let t_end = t_end.min(0.1 / speed);
    let s = scenario(params.clone(), ramp(params, speed, t_end), t_end, dt);
    let (d, run) = distribution(&s).unwrap();
    let force = column(&run, "muscle_force");
    let last = d.time.len() - 1;
    let n = d.n[last * d.bins..(last + 1) * d.bins].to_vec();
    let x = (0..d.bins).map(|i| d.x_start[last] + i as f64 * d.dx).collect();
    (force[force.len() - 1] / params.max_isometric_force, x, n)
}

#[test]
fn steady_shortening_gives_huxleys_force_and_distribution() {
    let params = clamped(400, 1e6);
    let kinetics = Kinetics::of(&params);
    let muscle = HuxleyMuscle::new(&params);
    let ratio = params.half_sarcomere_length / params.optimal_length;
    eprintln!("| v/vmax | P/P0 closed form | late F/F0 | error | max |n − n_steady| |");
    for fraction in [0.05, 0.15, 0.3, 0.5, 0.8] {
        let speed = fraction * muscle.max_velocity();
        let (force, x, n) = steady_run(&params, speed, 1.0, 2e-5);
        let u = speed * ratio;
        let expected = kinetics.steady_force(1.0, u);
        let worst_n = x.iter().zip(&n).map(|(&x, &n)| (n - kinetics.steady_n(1.0, u, x)).abs()).fold(0.0, f64::max);
        eprintln!("| {fraction} | {expected:.6} | {force:.6} | {:.1e} | {worst_n:.1e} |", force - expected);
        assert!((force - expected).abs() < 1e-3, "v = {fraction} vmax: {force} against {expected}");
        assert!(worst_n < 1e-3, "v = {fraction} vmax: n off by {worst_n:e}");
    }
}

#[test]
fn the_force_converges_at_second_order_in_the_grid() {
    let fraction = 0.3;
    let mut errors = Vec::new();
    for bins in [50, 100, 200, 400] {
        let params = clamped(bins, 1e6);
        let muscle = HuxleyMuscle::new(&params);
        let speed = fraction * muscle.max_velocity();
        let u = speed * params.half_sarcomere_length / params.optimal_length;
        let (force, _, _) = steady_run(&params, speed, 1.0, 1e-5);
        errors.push((bins, (force - Kinetics::of(&params).steady_force(1.0, u)).abs()));
    }
    let orders: Vec<f64> = errors.windows(2).map(|w| (w[0].1 / w[1].1).log2()).collect();
    eprintln!("grid convergence (bins, |F/F0 − P/P0|): {errors:?}; orders {orders:?}");
    let mean = orders.iter().sum::<f64>() / orders.len() as f64;
    assert!(mean > 1.7 && mean < 2.5, "{orders:?}");
}


#[test]
fn the_default_force_velocity_curve_is_hill_like() {
    let mut muscle = HuxleyMuscle::new(&HuxleyParams::default());
    let kinetics = muscle.kinetics;
    let u_max = kinetics.max_speed();
    // P falls from 1 at u = 0 to 0 at a finite u_max, bowed towards the origin as Hill's hyperbola
    let p: Vec<f64> = (0..=50).map(|i| kinetics.steady_force(1.0, u_max * i as f64 / 50.0)).collect();
    assert!((p[0] - 1.0).abs() < 1e-12 && p[50].abs() < 1e-9, "{} {}", p[0], p[50]);
    assert!(p.windows(2).all(|w| w[1] < w[0]), "force must fall with speed");
    // (below 0.03 u_max it is straight, P ≈ 1 − u/φ − ½((f1+g1)/g2)²(u/φ)²: convex from there on)
    assert!(p[2..].windows(3).all(|w| w[0] - 2.0 * w[1] + w[2] > 0.0), "the curve must be convex (Hill-like)");
    // Hill's a/F0 from the curve at half of vmax: F = a/(1 + 2a) there gives a = F/(1 − 2F)
    let half = kinetics.steady_force(1.0, u_max / 2.0);
    let hill_a = half / (1.0 - 2.0 * half);
    let vmax = muscle.max_velocity() / 0.2;
    eprintln!("default Huxley: vmax = {vmax:.3} l_opt/s, F(vmax/2) = {half:.4} F0, Hill's a/F0 there = {hill_a:.3}");
    assert!(hill_a > 0.1 && hill_a < 0.5, "{hill_a}");
    // the trait's relation inverts it
    let v = muscle.steady_velocity(1.0, 1.0, 0.3);
    assert!((kinetics.steady_force(1.0, v * 1.1e-6) - 0.3).abs() < 1e-9);
    // the curve the page draws is that relation
    let s = Scenario::preset("huxley-part1").unwrap();
    let (values, _) = hillsim::curves::sample_for_scenario(&s, "huxley_force_velocity", &[0.0, 0.5, 1.0]).unwrap();
    assert!((values[0] - vmax).abs() < 1e-6 * vmax && values[2].abs() < 1e-6, "{values:?}");
    // Hill's equation beside it: F0 at rest, 0 at the same v_max
    let (hill, _) = hillsim::curves::sample_for_scenario(&s, "huxley_hill_force", &[0.0, vmax]).unwrap();
    assert!((hill[0] - 1.0).abs() < 1e-12 && hill[1].abs() < 1e-12, "{hill:?}");
}

#[test]
fn shortening_costs_more_energy_than_holding_the_fenn_effect() {
    let params = clamped(200, 1e6);
    let muscle = HuxleyMuscle::new(&params);
    let late = |run: &hillsim::output::Run, name: &str| *column(run, name).last().unwrap();
    // (held by a stiff tendon, the bins stay on the grid's places: x = h on a bin edge)
    // (20 s: the bridges near x = 0 attach at (f1 + g1)·x/h, slowly)
    let hold = hillsim::simulate(&scenario(clamped(200, 1e9), System::Isometric { musculotendon_length: None }, 20.0, 1e-3)).unwrap();
    let isometric_rate = late(&hold, "atp_energy_rate");
    // the closed form: ∫ f·(1 − n) dx = f1·(1 − n∞)·h/2 at the isometric n
    let h = params.h;
    let expected = muscle.energy_rate(params.f1 * (1.0 - Kinetics::of(&params).n_inf()) * h / 2.0);
    eprintln!("| v/vmax | ATP energy rate [W] | mechanical power [W] | efficiency |");
    eprintln!("| 0 | {isometric_rate:.4} | 0 | 0 |");
    assert!((isometric_rate - expected).abs() < 1e-3 * expected, "{isometric_rate} against {expected}");
    for fraction in [0.1, 0.3, 0.5] {
        let speed = fraction * muscle.max_velocity();
        let t_end = 0.1 / speed;
        let run = hillsim::simulate(&scenario(params.clone(), ramp(&params, speed, t_end), t_end, 5e-5)).unwrap();
        let (rate, power) = (late(&run, "atp_energy_rate"), late(&run, "muscle_power"));
        eprintln!("| {fraction} | {rate:.4} | {power:.4} | {:.3} |", power / rate);
        assert!(rate > isometric_rate, "shortening at {fraction} vmax must cost more than holding");
        assert!(power > 0.0 && power < rate, "the work cannot exceed the energy spent");
    }
}

#[test]
fn the_distribution_is_the_runs_state_at_each_row() {
    for preset in ["huxley-part1", "huxley-part2"] {
        let s = Scenario::preset(preset).unwrap();
        let (d, run) = distribution(&s).unwrap();
        let Model::Huxley(params) = &s.model else { unreachable!() };
        let scale = params.max_isometric_force / (Kinetics::of(params).n_inf() * params.h * params.h / 2.0);
        let force = column(&run, "muscle_force");
        assert_eq!(d.time.len(), force.len());
        for (r, &f) in force.iter().enumerate() {
            let moment: f64 = (0..d.bins).map(|i| (d.x_start[r] + i as f64 * d.dx) * d.n[r * d.bins + i]).sum::<f64>() * d.dx;
            assert!((scale * moment - f).abs() <= 1e-9 * params.max_isometric_force, "{preset} row {r}: {} against {f}", scale * moment);
        }
        // the rates drawn beneath: f on [0, h] only, g2 below 0
        assert!(d.rate_x.iter().zip(&d.rate_f).all(|(&x, &f)| (f > 0.0) == (x > 0.0 && x <= params.h)));
        assert!(d.rate_x.iter().zip(&d.rate_g).all(|(&x, &g)| x >= 0.0 || g == params.g2));
    }
}

// ---- the assignment with the cross-bridge element --------------------------------------------

#[test]
fn part1_holds_the_force_balance_and_reaches_the_tendons_equilibrium() {
    for k_se in [500.0, 10000.0] {
        let s = Scenario::preset("huxley-part1").unwrap().with_overrides(&[format!("k_se={k_se}"), "t_end=2".into()]).unwrap();
        let run = hillsim::simulate(&s).unwrap();
        let (fm, ft) = (column(&run, "muscle_force"), column(&run, "tendon_force"));
        let worst = fm.iter().zip(ft).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        // the fiber shortens by F/K_SE as the tendon takes the force, and the force nears F0
        let (lm, last) = (column(&run, "muscle_length"), ft[ft.len() - 1]);
        let shortening = 0.2 - lm[lm.len() - 1];
        eprintln!("Part 1, K_SE = {k_se}: max |F_M − F_T| = {worst:.1e} N; F_T(2 s) = {last:.4} N; fiber shortening {shortening:.5} m = F_T/K_SE + {:.1e}", shortening - last / k_se);
        assert!(worst < 1e-4 * F0, "{worst}");
        assert!((shortening - last / k_se).abs() < 1e-9);
        assert!(last > 0.9 * F0 && last < F0);
    }
}

fn part2(k_se: f64) -> hillsim::output::Run {
    let s = Scenario::preset("huxley-part2").unwrap().with_overrides(&[format!("k_se={k_se}")]).unwrap();
    hillsim::simulate(&s).unwrap()
}

#[test]
fn part2_momentum_equals_impulse_every_step() {
    let run = part2(500.0);
    let (t, ft, v) = (column(&run, "time"), column(&run, "tendon_force"), column(&run, "mass_velocity"));
    let (fm, mass) = (column(&run, "muscle_force"), 5.0);
    let mut impulse = 0.0;
    let mut worst: f64 = 0.0;
    for i in 1..t.len() {
        impulse += 0.5 * (ft[i] + ft[i - 1]) * (t[i] - t[i - 1]);
        worst = worst.max((mass * v[i] - impulse).abs());
    }
    let balance = fm.iter().zip(ft).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    eprintln!("Part 2: max |m·v − ∫F_T dt| = {worst:.2e} N·s of {:.3} N·s; max |F_M − F_T| = {balance:.1e} N", mass * v[v.len() - 1]);
    assert!(worst < 1e-4 * mass * v[v.len() - 1], "{worst}");
    assert!(balance < 1e-4 * F0, "{balance}");
}

#[test]
fn part2_the_compliant_tendon_amplifies_power() {
    let soft = part2(500.0).summary;
    let stiff = part2(100_000.0).summary;
    eprintln!("Part 2 power amplification: K_SE = 500: {:?}, 1e5: {:?}", soft.power_amplification, stiff.power_amplification);
    assert!(soft.power_amplification.unwrap() > 1.2);
    assert!(stiff.power_amplification.unwrap() < 1.05);
    assert!(soft.warnings.is_empty(), "{:?}", soft.warnings);
}

// ---- every system, every experiment ------------------------------------------------------------

#[test]
fn runs_on_every_system() {
    let huxley = |f0: f64, lo: f64, slack: f64, k: f64| HuxleyParams { max_isometric_force: f0, optimal_length: lo, tendon_slack_length: slack, k_se: k, ..HuxleyParams::default() };
    let p = HuxleyParams::default();
    let arm = hillsim::systems::hinge::HingeSpec::default();
    let arm_slack = arm.geometry(0.0).length - 0.13;
    let cases = vec![
        ("isometric", p.clone(), System::Isometric { musculotendon_length: None }),
        ("mass", p.clone(), System::Mass { mass: 5.0, initial_musculotendon_length: None }),
        ("suspended", p.clone(), System::Suspended { mass: 0.5, gravity: 9.81 }),
        ("hinge", huxley(400.0, 0.13, arm_slack, 40000.0), System::Hinge(arm)),
        ("path", p.clone(), System::Path { length: LengthProgram::Sine { mean: 0.3, amplitude: 0.005, frequency: 2.0, phase: 0.0 } }),
        ("isotonic", p.clone(), System::Isotonic(hillsim::systems::isotonic::IsotonicSpec { load_force: 8.0, musculotendon_length: None, release_time: None })),
    ];
    for (name, params, system) in cases {
        let f0 = params.max_isometric_force;
        let mut s = scenario(params, system, 0.5, 1e-3);
        s.stop_norm_muscle_length = Some(0.6);
        let run = hillsim::simulate(&s).unwrap_or_else(|e| panic!("{name}: {e}"));
        let balance = column(&run, "muscle_force").iter().zip(column(&run, "tendon_force")).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let finite = run.data.iter().all(|x| x.is_finite());
        eprintln!("{name}: {} rows, stop {:?}, max |F_M − F_T| = {balance:.1e} N, warnings {:?}", run.rows, run.summary.stop_reason, run.summary.warnings.iter().map(|w| w.code).collect::<Vec<_>>());
        assert!(finite, "{name}");
        assert!(run.summary.stop_reason != hillsim::output::StopReason::Unstable, "{name}");
        assert!(balance < 1e-3 * f0, "{name}: {balance}");
    }
}

#[test]
fn runs_every_experiment() {
    let base = Scenario::preset("huxley-part1").unwrap();
    for name in hillsim::experiments::names() {
        let outcome = hillsim::experiments::run(name, &base).unwrap_or_else(|e| panic!("{name}: {e}"));
        let values = outcome.table.iter().flat_map(|c| c.values.iter()).filter(|v| v.is_finite()).count();
        eprintln!("{name}: {} columns, {values} finite values", outcome.table.len());
        assert!(values > 0, "{name}");
        if name == "force_velocity" {
            // the lighter the load, the faster
            let v = &outcome.table.iter().find(|c| c.name == "norm_fiber_velocity").unwrap().values;
            assert!(v.windows(2).all(|w| w[1] < w[0]), "{v:?}");
        }
    }
}

// ---- bad input ------------------------------------------------------------------------------------

#[test]
fn bad_input_names_the_field_value_and_range() {
    let cases: [(&str, serde_json::Value, &str); 9] = [
        ("f1", json!(-1.0), "(0, 1e6]"),
        ("g1", json!(0.0), "(0, 1e6]"),
        ("g2", json!("fast"), "number"),
        ("h", json!(0.0), "(0, 1e-6]"),
        ("h", json!(-1e-8), "(0, 1e-6]"),
        ("bins", json!(0), "20"),
        ("bins", json!(1e12), "20000"),
        ("bins", json!(2.5), "whole number"),
        ("half_sarcomere_length", json!(-1.0), "(0, 0.001]"),
    ];
    for (field, value, allowed) in cases {
        let scenario = json!({ "model": { "type": "huxley", field: value }, "system": { "type": "isometric" } });
        let err = Scenario::from_value(&scenario).expect_err(field);
        let text = err.to_string();
        eprintln!("{field} = {value}: {text}");
        assert!(text.contains(&format!("model.{field}")) && text.contains(allowed), "{text}");
    }
    // a distribution too large to hold is refused before the run
    let big = Scenario::preset("huxley-part2").unwrap().with_overrides(&["model.bins=20000", "dt=1e-5"]).unwrap();
    let text = distribution(&big).unwrap_err().to_string();
    assert!(text.contains("model.bins") && text.contains("output rows"), "{text}");
    // a path shorter than the tendon leaves no fiber
    let short = json!({ "model": { "type": "huxley" }, "system": { "type": "isometric", "musculotendon_length": 0.1 } });
    let text = Scenario::from_value(&short).unwrap_err().to_string();
    assert!(text.contains("system.musculotendon_length") && text.contains("tendon_slack_length"), "{text}");
}

#[test]
fn extreme_parameters_give_finite_runs() {
    for sets in [&["model.f1=1e5", "model.g2=1e-3"][..], &["model.h=1e-6", "model.bins=20"], &["model.g1=1e5", "model.f1=1e-3"], &["model.k_se=1e9"], &["model.k_se=1e-3"]] {
        let s = Scenario::preset("huxley-part2").unwrap().with_overrides(sets).unwrap();
        let run = hillsim::simulate(&s).unwrap_or_else(|e| panic!("{sets:?}: {e}"));
        assert!(run.data.iter().all(|x| x.is_finite()), "{sets:?}");
    }
}
