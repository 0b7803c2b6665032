//! Numerical edges: zero activation, the Millard model's singularities, the minimum-length
//! clamp, very stiff tendons under explicit steps, slack tendons, masses too heavy to hold,
//! and parameter corners. Each run must give finite numbers and say what happened (stop
//! reason, warnings, clamp counts) rather than show garbage.
#![cfg(not(target_arch = "wasm32"))]

use hillsim::muscles::millard::musculotendon::{minimum_fiber_length, Millard, MillardParams, MAXIMUM_PENNATION_ANGLE};
use hillsim::scenario::{Integrator, Model, Scenario};
use hillsim::{Run, StopReason};

fn scenario(preset: &str, sets: &[&str]) -> Scenario {
    Scenario::preset(preset).unwrap().with_overrides(sets).unwrap_or_else(|e| panic!("{preset} {sets:?}: {e}"))
}

fn run(preset: &str, sets: &[&str]) -> Run {
    let s = scenario(preset, sets);
    let run = hillsim::simulate(&s).unwrap_or_else(|e| panic!("{preset} {sets:?}: {e}"));
    assert_all_finite(&run, &format!("{preset} {sets:?}"));
    run
}

fn col<'a>(run: &'a Run, name: &str) -> &'a [f64] {
    run.column(name).unwrap_or_else(|| panic!("no column {name}"))
}

fn assert_all_finite(run: &Run, what: &str) {
    assert!(run.rows() > 0, "{what}: no rows");
    for (column, data) in run.column_slices() {
        assert!(data.iter().all(|v| v.is_finite()), "{what}: column {} has a non-finite value", column.name);
    }
    let s = &run.summary;
    for x in [s.peak_tendon_force, s.peak_muscle_power, s.muscle_work, s.max_force_residual, s.final_muscle_length, s.stop_time] {
        assert!(x.is_finite(), "{what}: summary figure {x}");
    }
}

fn has_warning(run: &Run, words: &[&str]) -> bool {
    run.summary.warnings.iter().any(|w| words.iter().all(|word| w.contains(word)))
}

/// Largest |muscle_work − Δtendon_energy − kinetic − potential| over the run.
fn energy_imbalance(run: &Run) -> f64 {
    let (w, e) = (col(run, "muscle_work"), col(run, "tendon_energy"));
    let zero = vec![0.0; run.rows()];
    let k = run.column("kinetic_energy").unwrap_or(&zero);
    let p = run.column("potential_energy").unwrap_or(&zero);
    (0..run.rows()).map(|i| (w[i] - (e[i] - e[0]) - k[i] - p[i]).abs()).fold(0.0, f64::max)
}

// ---- zero activation -------------------------------------------------------------------------

#[test]
fn course_with_a_very_slow_activation_barely_pulls() {
    // τ = 10 s: α(0.05 s) = 0.005, so the force stays near 0.5 % of F0max
    let run = run("assignment-part1", &["tau=10", "t_end=0.05"]);
    assert!(run.summary.peak_tendon_force < 0.01 * 20.0, "{}", run.summary.peak_tendon_force);
    assert_eq!(run.summary.stop_reason, StopReason::TimeLimit);
    assert!(run.summary.warnings.is_empty(), "{:?}", run.summary.warnings);
}

#[test]
fn millard_at_minimum_activation_with_no_excitation_stays_put() {
    // damped: a_min = 0 is allowed; the fiber holds its passive equilibrium
    for (damping, a_min) in [("0.1", "0"), ("0.001", "0"), ("0", "0.01")] {
        let sets = [
            "model.excitation={\"type\":\"step\",\"value\":0}".to_string(),
            format!("model.minimum_activation={a_min}"),
            format!("initial_activation={a_min}"),
            format!("fiber_damping={damping}"),
        ];
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        let run = run("millard-isometric", &sets);
        let activation = col(&run, "activation");
        let a_min: f64 = a_min.parse().unwrap();
        assert!(activation.iter().all(|&a| (a - a_min).abs() < 1e-12), "β = {damping}: activation leaves a_min");
        // (the undamped model at a = 0.01 is stiff: dopri45's 1e-7 m length tolerance is
        // ~1e-4 N of tendon force here)
        let force = col(&run, "tendon_force");
        let drift = force.iter().map(|f| (f - force[0]).abs()).fold(0.0, f64::max);
        assert!(drift < 1e-4 * 20.0, "β = {damping}: the force drifts by {drift} N at zero excitation");
        assert!(run.summary.max_force_residual < 1e-9, "β = {damping}: residual {}", run.summary.max_force_residual);
    }
}

// ---- the Millard singularities ---------------------------------------------------------------

#[test]
fn undamped_model_at_minimum_activation_and_minimum_force_length_stays_finite() {
    // undamped: fV = (fT/cos φ − fPE)/(a·fL) with a → a_min = 0.01 and fL → its floor 0.1
    // (fiber very short or very long); the inverse force-velocity curve is extrapolated
    for length in ["0.19", "0.5", "1.0"] {
        for value in ["0", "1"] {
            let excitation = format!("model.excitation={{\"type\":\"step\",\"value\":{value}}}");
            let length = format!("system.musculotendon_length={length}");
            let run = run("millard-isometric", &["fiber_damping=0", &excitation, &length]);
            assert!(run.summary.max_force_residual < 1e-8, "{length} u={value}: residual {}", run.summary.max_force_residual);
            assert_eq!(run.summary.stop_reason, StopReason::TimeLimit, "{length} u={value}");
        }
    }
}

#[test]
fn damped_model_at_zero_activation_and_the_smallest_damping_converges() {
    // β at its undamped threshold, a = 0: the bracketed Newton solve spans a wide bracket
    for length in ["0.2", "0.3", "0.6"] {
        let length = format!("system.musculotendon_length={length}");
        let run = run("millard-isometric", &["fiber_damping=0.001", "model.minimum_activation=0", "initial_activation=0", &length]);
        assert!(run.summary.max_force_residual < 1e-8, "{length}: residual {}", run.summary.max_force_residual);
        assert!(run.summary.velocity_solver_max_iterations < 60, "{length}: the Newton solve hit its iteration cap");
    }
}

#[test]
fn hanging_equilibrium_at_the_clamp_reports_a_musculotendon_length() {
    // A weight below what the shortest (clamped) fiber pulls: `hanging_equilibrium` reports
    // status AtFiberLengthBound, and the musculotendon length must still be a real one (the
    // tendon length for the weight plus the clamped fiber along it), not 0.
    let params = MillardParams { fiber_damping: 0.0, max_isometric_force: 20.0, optimal_fiber_length: 0.2, tendon_slack_length: 0.1, ..MillardParams::default() };
    let muscle = Millard::new(params);
    let eq = muscle.hanging_equilibrium(0.01, 0.001 * 0.1);
    assert!(eq.musculotendon_length > params.tendon_slack_length, "{eq:?}");
}

#[test]
fn hanging_mass_lighter_than_the_clamped_fiber_starts_at_a_real_length() {
    // undamped (fL floor 0.1): a 0.1 mN weight is less than a_min·0.1·F0 = 20 mN
    let run = run("millard-suspended", &["fiber_damping=0", "mass=0.001", "gravity=0.1"]);
    let (lmt, lm, lt) = (col(&run, "musculotendon_length"), col(&run, "muscle_length"), col(&run, "tendon_length"));
    assert!(lmt[0] > 0.1, "starts at l_MT = {}", lmt[0]);
    assert!((lmt[0] - (lm[0] + lt[0])).abs() < 1e-12);
    assert!(lt[0] >= 0.1, "the tendon carries the weight: l_T = {}", lt[0]);
    assert!(has_warning(&run, &["clamp"]), "{:?}", run.summary.warnings);
}

// ---- the minimum-length clamp ----------------------------------------------------------------

#[test]
fn fiber_reaching_its_minimum_length_is_clamped_and_reported() {
    // a very short path (the fiber starts at its clamp) and a compliant tendon under full
    // activation (the fiber shortens onto its clamp during the run)
    let min = minimum_fiber_length(&MillardParams { optimal_fiber_length: 0.2, ..MillardParams::default() });
    for sets in [
        &["system.musculotendon_length=0.145"][..],
        // undamped (fL ≥ 0.1): full activation pulls the fiber onto its clamp as the tendon goes slack
        &["system.musculotendon_length=0.1895", "fiber_damping=0"][..],
        &["system.musculotendon_length=0.19", "fiber_damping=0", "model.tendon_strain_at_one_norm_force=0.2"][..],
    ] {
        let run = run("millard-isometric", sets);
        assert!(run.summary.clamped_samples > 0, "{sets:?}: no clamped samples");
        assert!(has_warning(&run, &["minimum length"]), "{sets:?}: {:?}", run.summary.warnings);
        assert!(run.summary.min_muscle_length >= min * (1.0 - 1e-12), "{sets:?}: below the clamp");
        // a clamped fiber does not shorten
        let (lm, v) = (col(&run, "muscle_length"), col(&run, "muscle_velocity"));
        for i in 0..run.rows() {
            if lm[i] <= min * (1.0 + 1e-12) {
                assert!(v[i] <= 1e-12, "{sets:?}: clamped fiber shortening at {}", v[i]);
            }
        }
    }
}

#[test]
fn rigid_tendon_pulling_a_mass_to_the_minimum_fiber_length_stops_there() {
    // with a rigid tendon nothing holds the path: the run ends when the fiber is at its minimum
    let run = run("millard-suspended", &["rigid_tendon=true", "mass=0.2"]);
    assert_eq!(run.summary.stop_reason, StopReason::MinMuscleLength);
    assert!(has_warning(&run, &["minimum length", "rigid tendon"]), "{:?}", run.summary.warnings);
    let (lmt, lm, lt) = (col(&run, "musculotendon_length"), col(&run, "muscle_length"), col(&run, "tendon_length"));
    for i in 0..run.rows() {
        assert!((lmt[i] - (lm[i] + lt[i])).abs() < 1e-12, "row {i}: l_MT {} ≠ l_M + l_T {}", lmt[i], lm[i] + lt[i]);
    }
    // the same under fixed steps
    let run = self::run("millard-suspended", &["rigid_tendon=true", "mass=0.2", "integrator={\"method\":\"rk4\",\"dt\":1e-4}", "output_dt=null"]);
    assert_eq!(run.summary.stop_reason, StopReason::MinMuscleLength);
}

#[test]
fn rigid_tendon_below_the_minimum_path_is_flagged_clamped() {
    // `Millard::evaluate` with a rigid tendon and a path shorter than slack + minimum fiber
    // length holds the fiber at its minimum length and must say so (`clamped`), with no fiber
    // velocity while the path shortens. (The run driver stops before this state: previous test.)
    let params = MillardParams { rigid_tendon: true, max_isometric_force: 20.0, optimal_fiber_length: 0.2, tendon_slack_length: 0.1, ..MillardParams::default() };
    let muscle = Millard::new(params);
    let short = params.tendon_slack_length + 0.9 * muscle.min_fiber_length;
    let out = muscle.evaluate(1.0, 0.0, short, -0.1, &mut hillsim::curves::bezier::AffineWarmStart::default());
    assert!(out.clamped, "{out:?}");
}

// ---- stiff tendons under explicit steps ------------------------------------------------------

#[test]
fn stiff_tendon_under_forward_euler_is_stopped_as_unstable_with_a_usable_suggestion() {
    // dt = 1 ms: K_SE = 1e4 is stable; 1e5 and 1e6 put |λ|·dt far past 2 (|λ| ≈ 0.08·K at the
    // start, where the tendon force is 0). Before: 1e5 ran to t_end with a 63 N (3×F0max)
    // spike and only a warning; 1e6 oscillated to the end with 1.6 kN.
    for preset in ["assignment-part1", "assignment-part2", "course-suspended"] {
        let calm = run(preset, &["k_se=1e4"]);
        assert_ne!(calm.summary.stop_reason, StopReason::Unstable, "{preset}");
        assert!(calm.summary.warnings.is_empty(), "{preset}: {:?}", calm.summary.warnings);
        for k in ["1e5", "1e6"] {
            let k_se = format!("k_se={k}");
            let run = run(preset, &[&k_se]);
            assert_eq!(run.summary.stop_reason, StopReason::Unstable, "{preset} K = {k}");
            assert!(run.summary.stop_time < 0.05, "{preset} K = {k}: caught late, at {}", run.summary.stop_time);
            // no garbage: the recorded force never exceeds what the muscle can hold
            assert!(run.summary.peak_tendon_force < 70.0, "{preset} K = {k}: {} N", run.summary.peak_tendon_force);
            let note = run.summary.warnings.iter().find(|w| w.contains("unstable")).expect("a warning");
            assert!(note.contains("forward Euler") && note.contains("use dt ≤") && note.contains("dopri45"), "{note}");
            // the suggested step works
            let suggested = note.split("use dt ≤ ").nth(1).unwrap().split(" s").next().unwrap();
            let dt = format!("dt={suggested}");
            let retry = self::run(preset, &[&k_se, &dt, "output_dt=0.001"]);
            assert_ne!(retry.summary.stop_reason, StopReason::Unstable, "{preset} K = {k} dt = {suggested}: {:?}", retry.summary.warnings);
            assert!(retry.summary.warnings.is_empty(), "{preset} K = {k} dt = {suggested}: {:?}", retry.summary.warnings);
            // and the adaptive integrator needs no advice
            let adaptive = self::run(preset, &[&k_se, "integrator={\"method\":\"dopri45\"}"]);
            assert_ne!(adaptive.summary.stop_reason, StopReason::Unstable);
            assert!(adaptive.summary.warnings.is_empty(), "{preset} K = {k} dopri45: {:?}", adaptive.summary.warnings);
        }
    }
}

#[test]
fn stiff_tendon_under_rk4_is_stopped_as_unstable() {
    let run = run("assignment-part1", &["k_se=1e6", "method=rk4", "dt=1e-4"]);
    assert_eq!(run.summary.stop_reason, StopReason::Unstable);
    assert!(has_warning(&run, &["RK4", "use dt ≤"]), "{:?}", run.summary.warnings);
}

/// The run must say it is a numerical artefact: stopped as unstable, or an energy-balance warning.
fn assert_flagged_as_numerical(run: &Run) {
    assert!(
        run.summary.stop_reason == StopReason::Unstable || has_warning(run, &["energy balance"]),
        "{:?} {:?}",
        run.summary.stop_reason,
        run.summary.warnings
    );
}

#[test]
fn stiff_millard_tendon_under_explicit_steps_is_caught() {
    // a 0.1 % strain tendon: the fiber-tendon time scale is tens of µs
    let stiff = ["model.tendon_strain_at_one_norm_force=0.001", "integrator={\"method\":\"euler\",\"dt\":0.0005}", "output_dt=null"];
    let run = run("millard-isometric", &stiff);
    assert_flagged_as_numerical(&run);
}

#[test]
fn tiny_mass_on_a_stiff_tendon_is_flagged_not_shown_as_physics() {
    // a 4 g mass on the course muscle: the mass–tendon frequency is far above 1/dt; Euler
    // bounces it off the tendon every few steps (energy from nowhere)
    let run = run("assignment-part2", &["mass=0.004", "k_se=13000"]);
    assert_flagged_as_numerical(&run);
}

#[test]
fn euler_energy_error_is_first_order_in_dt() {
    // the course presets balance energy to O(dt): 0.6–0.8 % at 1 ms, ten times less at 0.1 ms
    for preset in ["assignment-part1", "assignment-part2", "course-suspended"] {
        let coarse = run(preset, &[]);
        let fine = run(preset, &["dt=1e-4"]);
        let scale = col(&coarse, "muscle_work").iter().fold(0.0f64, |m, w| m.max(w.abs())).max(1e-9);
        let (e1, e2) = (energy_imbalance(&coarse), energy_imbalance(&fine));
        assert!(e1 < 0.02 * scale, "{preset}: {e1} J at 1 ms");
        assert!(e2 < 0.15 * e1 && e2 > 0.05 * e1, "{preset}: {e1} J → {e2} J is not first order");
        assert!(coarse.summary.warnings.is_empty(), "{preset}: {:?}", coarse.summary.warnings);
    }
}

#[test]
fn coarse_euler_steps_get_an_energy_warning() {
    // dt = 20 ms on a τ = 20 ms activation: stable but inaccurate
    let run = run("course-suspended", &["dt=0.02"]);
    assert!(has_warning(&run, &["energy balance", "smaller dt"]) || run.summary.stop_reason == StopReason::Unstable, "{:?}", run.summary.warnings);
}

// ---- slack tendons ---------------------------------------------------------------------------

#[test]
fn slack_tendon_carries_no_force() {
    // course: a path of 0.25 m leaves the 0.1 m tendon 5 cm slack with the muscle at Lo = 0.2 m;
    // the muscle shortens unloaded, and the tendon carries force only once it is past its slack
    // length (muscle below 0.15 m)
    let run = run("assignment-part1", &["system.musculotendon_length=0.25", "stop_norm_muscle_length=null"]);
    let (force, tendon, work) = (col(&run, "tendon_force"), col(&run, "tendon_length"), col(&run, "muscle_work"));
    let taut = force.iter().position(|&f| f > 0.0).expect("the tendon tightens");
    assert!(taut > 1 && tendon[0] < 0.1 - 1e-9, "starts slack: {}", tendon[0]);
    for i in 0..force.len() {
        assert_eq!(force[i] > 0.0, tendon[i] > 0.1, "row {i}: force {} at tendon length {}", force[i], tendon[i]);
    }
    assert!(work[..taut].iter().all(|&w| w == 0.0), "no work while slack");
    // the force state cannot represent a slack tendon (the muscle length would follow the path)
    let message = Scenario::preset("assignment-part1").unwrap().with_overrides(&["system.musculotendon_length=0.25", "model.force_state=true"]).unwrap_err().to_string();
    assert!(message.contains("model.force_state = true") && message.contains("slack"), "{message}");
    // Millard: the shortest path allowed leaves the tendon slack and the fiber at its clamp
    let run = self::run("millard-isometric", &["system.musculotendon_length=0.1445"]);
    assert!(col(&run, "tendon_force").iter().all(|&f| f == 0.0));
    assert!(col(&run, "tendon_length").iter().all(|&l| l < 0.1));
    // a slack mass system: the horizontal mass stays put until the tendon is taut
    let run = self::run("assignment-part2", &["system.initial_musculotendon_length=0.25", "stop_norm_muscle_length=null"]);
    let (force, position) = (col(&run, "tendon_force"), col(&run, "mass_position"));
    let taut = force.iter().position(|&f| f > 0.0).expect("the tendon tightens");
    assert!(taut > 1 && position[..=taut].iter().all(|&x| x == 0.0));
    assert!(position.last().unwrap() > &0.0, "then the mass is pulled");
}

// ---- masses too heavy ------------------------------------------------------------------------

#[test]
fn course_muscle_cannot_lift_a_heavy_mass_and_says_so() {
    for mass in ["3", "10", "100"] {
        let set = format!("mass={mass}");
        let run = run("course-suspended", &[&set]);
        assert!(has_warning(&run, &["cannot lift", "exceeds the maximum isometric force 20 N"]), "{mass} kg: {:?}", run.summary.warnings);
        assert!(run.summary.final_mass_position.unwrap() < 0.0, "{mass} kg: the mass does not fall");
    }
    // a liftable mass gets no such warning
    let run = run("course-suspended", &["mass=1"]);
    assert!(!has_warning(&run, &["cannot lift"]), "{:?}", run.summary.warnings);
}

#[test]
fn millard_muscle_cannot_lift_or_hold_a_heavy_mass_and_says_so() {
    // 3 and 10 kg: the hanging fiber is stretched past the active force-length curve, the
    // passive fiber holds the weight and activation cannot lift it: a warning, as OpenSim runs it
    for mass in ["3", "10"] {
        let set = format!("mass={mass}");
        let run = run("millard-suspended", &[&set]);
        assert!(has_warning(&run, &["cannot lift", "past the end of the active force-length curve", "holds at most"]), "{mass} kg: {:?}", run.summary.warnings);
        assert!(run.summary.final_mass_position.unwrap().abs() < 1e-6, "{mass} kg: the mass moved");
    }
    // 100 kg would stretch the fiber to 18 optimal lengths, and 100 t has no equilibrium at all
    for (mass, expected) in [("100", "cannot hold the 100 kg mass"), ("1e5", "no static equilibrium for a 100000 kg mass")] {
        let set = format!("mass={mass}");
        let error = hillsim::simulate(&scenario("millard-suspended", &[&set])).unwrap_err();
        assert!(matches!(error, hillsim::Error::Numerical { .. }), "{error:?}");
        let message = error.to_string();
        assert!(message.contains(expected) && message.contains("9.81 m/s²") && message.contains("lighter mass"), "{message}");
    }
    // the largest mass quoted in the warning is held without one
    let warned = run("millard-suspended", &["mass=3"]);
    let note = warned.summary.warnings.iter().find(|w| w.contains("cannot lift")).unwrap();
    let held: f64 = note.split("a mass of ").nth(1).unwrap().split(" kg").next().unwrap().parse().unwrap();
    let set = format!("mass={}", held * 0.99);
    let run = run("millard-suspended", &[&set]);
    assert!(!has_warning(&run, &["cannot lift"]), "{held} kg: {:?}", run.summary.warnings);
    // and the preset's 2 kg is fine
    assert!(self::run("millard-suspended", &[]).summary.warnings.is_empty());
}

// ---- parameter corners -----------------------------------------------------------------------

#[test]
fn millard_parameter_corners_run_cleanly() {
    // every corner of the curve-shaping parameters, in each tendon mode, short runs
    let mut count = 0;
    for strain in [1e-3, 0.049, 1.0] {
        for fmax in [1.05, 3.0] {
            for (damping, rigid, a_min) in [(0.0, false, 0.01), (0.001, false, 0.0), (10.0, false, 0.0), (0.1, true, 0.0)] {
                for pennation in [0.0, 1.2, MAXIMUM_PENNATION_ANGLE - 1e-9] {
                    let mut s = scenario("millard-isometric", &["t_end=0.02", "tolerance=1e-6"]);
                    let Model::Millard(m) = &mut s.model else { unreachable!() };
                    m.params.tendon_strain_at_one_norm_force = strain;
                    m.params.max_eccentric_force_multiplier = fmax;
                    m.params.fiber_damping = damping;
                    m.params.rigid_tendon = rigid;
                    m.params.minimum_activation = a_min;
                    m.params.pennation_angle_at_optimal = pennation;
                    m.initial_activation = a_min.max(0.01);
                    // a path with room for the fiber at this pennation
                    let lmin = minimum_fiber_length(&m.params);
                    s.system = hillsim::scenario::System::Isometric { musculotendon_length: Some(m.params.tendon_slack_length + 1.5 * lmin.max(0.2)) };
                    // through the validator, as a user would give it
                    let s = Scenario::from_json(&s.to_json()).unwrap_or_else(|e| panic!("{strain} {fmax} {damping} {rigid} {pennation}: {e}"));
                    let what = format!("strain {strain}, fmax {fmax}, β {damping}, rigid {rigid}, φ {pennation}");
                    let run = hillsim::simulate(&s).unwrap_or_else(|e| panic!("{what}: {e}"));
                    assert_all_finite(&run, &what);
                    assert!(run.summary.max_force_residual < 1e-8 * 20.0, "{what}: residual {}", run.summary.max_force_residual);
                    count += 1;
                }
            }
        }
    }
    assert_eq!(count, 72);
}

#[test]
fn course_parameter_corners_run_cleanly() {
    for (f0, lo, a, b, tau) in [(1e-3, 1e-4, 1e-3, 1e-3, 1e-5), (1e6, 10.0, 10.0, 1e3, 10.0), (20.0, 0.2, 1e-3, 1e3, 1e-5), (1e6, 1e-4, 10.0, 1e-3, 10.0)] {
        for system in ["assignment-part1", "assignment-part2", "course-suspended"] {
            let sets = [
                format!("f0={f0}"),
                format!("lo={lo}"),
                format!("hill_a={a}"),
                format!("hill_b={b}"),
                format!("tau={tau}"),
                "t_end=0.05".into(),
                "dt=1e-5".into(),
            ];
            let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
            let s = scenario(system, &sets);
            let run = hillsim::simulate(&s).unwrap();
            assert_all_finite(&run, &format!("{system} {sets:?}"));
        }
    }
}

#[test]
fn step_caps_end_runs_with_their_own_stop_reason() {
    let run = run("assignment-part1", &["max_steps=10"]);
    assert_eq!(run.summary.stop_reason, StopReason::StepCap);
    assert_eq!(run.rows(), 11);
    let run = self::run("millard-isometric", &["max_steps=5"]);
    assert_eq!(run.summary.stop_reason, StopReason::StepCap);
}

#[test]
fn long_run_with_a_sparse_output_grid() {
    // 10^6 Euler steps, 101 rows: memory stays small and the run lands on t_end
    let run = run("assignment-part1", &["t_end=1000", "output_dt=10"]);
    assert_eq!(run.rows(), 101);
    assert_eq!(run.summary.stop_time, 1000.0);
    assert!((col(&run, "norm_muscle_length").last().unwrap() - 0.8).abs() < 1e-4);
}

#[test]
fn pulse_train_faster_than_the_output_grid() {
    // 1 ms pulses over 2 s: 4000 breakpoints for the adaptive integrator
    let run = run("millard-isometric", &["t_end=2", "model.excitation={\"type\":\"pulse_train\",\"period\":0.001,\"width\":0.0005}"]);
    assert_eq!(run.summary.stop_reason, StopReason::TimeLimit);
    assert!(matches!(scenario("millard-isometric", &[]).integrator, Integrator::Dopri45 { .. }));
}

// ---- the fuzz corpus as regression inputs ----------------------------------------------------

/// Replay fuzz/corpus/{scenario,overrides} (the committed libFuzzer corpus, see fuzz/Cargo.toml)
/// with the fuzz targets' checks: no panic, finite outputs or a proper error. Steps are capped
/// as in the targets, so this stays fast.
#[test]
fn fuzz_corpus_replays_cleanly() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus");
    let mut count = 0;
    for target in ["scenario", "overrides"] {
        let Ok(entries) = std::fs::read_dir(root.join(target)) else { continue };
        for entry in entries {
            let path = entry.unwrap().path();
            let data = std::fs::read(&path).unwrap();
            let scenario = match target {
                "scenario" => std::str::from_utf8(&data).ok().map(Scenario::from_json),
                _ => data.split_first().and_then(|(&first, rest)| {
                    let text = std::str::from_utf8(rest).ok()?;
                    let preset = hillsim::scenario::PRESET_NAMES[first as usize % hillsim::scenario::PRESET_NAMES.len()];
                    let sets: Vec<&str> = text.lines().take(16).collect();
                    Some(Scenario::preset(preset).unwrap().with_overrides(&sets))
                }),
            };
            count += 1;
            let Some(Ok(mut scenario)) = scenario else { continue };
            scenario.max_steps = scenario.max_steps.min(20_000);
            if let Integrator::Dopri45 { .. } = scenario.integrator {
                let interval = scenario.output_dt.unwrap_or(0.0005);
                scenario.t_end = scenario.t_end.min(interval * 40_000.0);
            }
            let what = path.display().to_string();
            match hillsim::simulate(&scenario) {
                Ok(run) => assert_all_finite(&run, &what),
                Err(e) => assert!(!e.to_string().is_empty(), "{what}"),
            }
        }
    }
    assert!(count >= 20, "only {count} corpus inputs");
}

/// The recorder's buffer is sized from the expected rows (at most 10^5 up front) and grows past
/// that: a 150 s isometric run at Δt = 1 ms has 150 001 rows, each column in order, and its first
/// second is bit for bit the 1 s run's (whose last, shortened step lands on t_end).
#[test]
fn a_run_longer_than_the_initial_buffer_grows_it_and_keeps_every_row() {
    let long = run("assignment-part1", &["t_end=150"]);
    let short = run("assignment-part1", &["t_end=1"]);
    assert_eq!(long.rows(), 150_001);
    assert_eq!(long.summary.stop_reason, StopReason::TimeLimit);
    let time = col(&long, "time");
    assert!(time.windows(2).all(|w| w[1] > w[0]), "time must increase row by row");
    assert_eq!(time[150_000], 150.0);
    let first_second = short.rows() - 1;
    for (index, (column, data)) in long.column_slices().enumerate() {
        let expected = &short.column_data(index)[..first_second];
        assert!(data[..first_second].iter().zip(expected).all(|(a, b)| a.to_bits() == b.to_bits()), "column {} differs from the 1 s run", column.name);
    }
}
