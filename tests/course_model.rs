//! The course model against the assignment: closed forms, invariants, worked steps.

mod common;
use hillsim::activation::course_activation;
use hillsim::curves::course::active_force_length;
use hillsim::scenario::{Integrator, Model, Scenario};
use hillsim::{Run, StopReason};

fn part(name: &str, overrides: &[&str]) -> Run {
    let scenario = Scenario::preset(name).unwrap().with_overrides(overrides).unwrap();
    hillsim::simulate(&scenario).unwrap()
}

fn col<'a>(run: &'a Run, name: &str) -> &'a [f64] {
    run.column(name).unwrap_or_else(|| panic!("no column {name}"))
}

#[test]
fn activation_equals_closed_form_at_every_step() {
    for tau in ["0.02", "0.005", "0.1"] {
        let run = part("assignment-part1", &[&format!("tau={tau}")]);
        let tau: f64 = tau.parse().unwrap();
        for (t, a) in col(&run, "time").iter().zip(col(&run, "activation")) {
            assert_eq!(*a, course_activation(*t, tau));
            assert!((a - (1.0 - (-t / tau).exp())).abs() < 1e-15);
        }
    }
}

#[test]
fn muscle_force_equals_tendon_force_and_lengths_mirror_in_part1() {
    for k in ["500", "10000"] {
        let run = part("assignment-part1", &[&format!("k_se={k}")]);
        let (lm, lt) = (col(&run, "muscle_length"), col(&run, "tendon_length"));
        for i in 0..run.rows() {
            assert_eq!(col(&run, "muscle_force")[i], col(&run, "tendon_force")[i]);
            // ΔL_T = −ΔL_M: the musculotendon length is fixed
            let (d_tendon, d_muscle) = (lt[i] - lt[0], lm[i] - lm[0]);
            assert!((d_tendon + d_muscle).abs() < 1e-15, "row {i}: ΔL_T {d_tendon} vs ΔL_M {d_muscle}");
        }
    }
}

#[test]
fn part1_settles_where_tendon_force_balances_isometric_force() {
    // At steady state v = 0, so F = α·F0max·fL(Lm/Lo) with α → 1, and F = K·ΔL_T = K·(Lo − Lm).
    // K = 500 N/m:   500·(0.2 − Lm) = 20·fL.  At Lm = 0.8 Lo = 0.16 m: 500·0.04 = 20 = 20·fL(0.8). ✓
    //   (on the ascending limb fL = 1 − 2(0.8 − x) below 0.8 and the plateau is 1 above, so 0.8 is the only root)
    // K = 10000 N/m: on the plateau fL = 1, so 10000·(0.2 − Lm) = 20, Lm = 0.198 m = 0.99 Lo. ✓
    for (k, expected) in [(500.0, 0.8), (10000.0, 0.99)] {
        let run = part("assignment-part1", &[&format!("k_se={k}")]);
        let lm = *col(&run, "norm_muscle_length").last().unwrap();
        assert!((lm - expected).abs() < 1e-4, "K = {k}: Lm = {lm} Lo, expected {expected}");
        let force = *col(&run, "tendon_force").last().unwrap();
        assert!((force - 20.0 * active_force_length(lm)).abs() < 1e-2, "K = {k}: F = {force}");
        // Part 1 never reaches 0.6 Lo: t_end ends it
        assert_eq!(run.summary.stop_reason, StopReason::TimeLimit);
        assert_eq!(run.summary.stop_time, 1.0);
    }
}

#[test]
fn first_three_steps_match_hand_calculation() {
    // assignment: F0 = 20 N, Lo = 0.2 m, K = 500 N/m, a = 0.25, b = 2 Lo/s, τ = 0.02 s, Δt = 1 ms
    let (f0, lo, k, a, b, tau, dt) = (20.0, 0.2, 500.0, 0.25, 2.0, 0.02, 0.001);
    let run = part("assignment-part1", &[]);
    let mut lm: f64 = lo;
    for step in 0..3 {
        let t = step as f64 * dt;
        let alpha = 1.0 - f64::exp(-t / tau);
        // 1. tendon force from stretch (tendon slack at t = 0)  2. muscle force = tendon force
        let force = k * (lo - lm);
        // 3. Hill velocity [Lo/s] with isometric force α·fL; fL = 1 between 0.8 and 1 Lo
        let v = b * (alpha * 1.0 - force / f0) / (force / f0 + a);
        assert_eq!(col(&run, "time")[step], t);
        assert!((col(&run, "muscle_length")[step] - lm).abs() < 1e-16, "step {step}");
        assert!((col(&run, "muscle_force")[step] - force).abs() < 1e-13, "step {step}");
        assert!((col(&run, "norm_muscle_velocity")[step] - v).abs() < 1e-13, "step {step}");
        assert!((col(&run, "muscle_power")[step] - force * v * lo).abs() < 1e-13, "step {step}");
        // 4. integrate L(t + Δt) = L − v·Δt
        lm -= v * lo * dt;
    }
    // the hand values themselves: step 1 shortens at 8·α(1 ms) Lo/s, step 2 carries K·ΔL
    assert!((col(&run, "norm_muscle_velocity")[1] - 8.0 * (1.0 - f64::exp(-0.05))).abs() < 1e-12);
    assert!((col(&run, "muscle_force")[2] - 500.0 * 0.2 * 8.0 * (1.0 - f64::exp(-0.05)) * 0.001).abs() < 1e-12);
}

#[test]
fn part2_momentum_equals_impulse_and_stops_on_length_limit() {
    for k in ["500", "10000"] {
        let run = part("assignment-part2", &[&format!("k_se={k}")]);
        let (force, velocity, time) = (col(&run, "tendon_force"), col(&run, "mass_velocity"), col(&run, "time"));
        let mut impulse = 0.0;
        for i in 0..run.rows() {
            // m·v(t_n) = Σ_{k<n} F_k·Δt, exactly for forward Euler
            assert!((5.0 * velocity[i] - impulse).abs() < 1e-12, "K = {k}, row {i}");
            if i + 1 < run.rows() {
                impulse += force[i] * (time[i + 1] - time[i]);
            }
        }
        assert_eq!(run.summary.stop_reason, StopReason::MinMuscleLength);
        let lm = col(&run, "norm_muscle_length");
        assert!(*lm.last().unwrap() <= 0.6 && lm[lm.len() - 2] > 0.6, "stops at the first sample at or below 0.6 Lo");
        assert!(run.summary.stop_time < 2.0);
        // the mass displacement equals the musculotendon shortening
        let (x, lmt) = (col(&run, "mass_position"), col(&run, "musculotendon_length"));
        for i in 0..run.rows() {
            assert!((x[i] - (lmt[0] - lmt[i])).abs() < 1e-15);
        }
    }
}

#[test]
fn series_elasticity_amplifies_power_delivered_to_the_mass() {
    // the assignment's question, as a regression: the compliant tendon stores energy early and
    // returns it late, so the mass receives more peak power than the muscle produces
    let soft = part("assignment-part2", &["k_se=500"]).summary;
    let stiff = part("assignment-part2", &["k_se=10000"]).summary;
    assert!(soft.power_amplification.unwrap() > 1.2, "{:?}", soft.power_amplification);
    assert!(stiff.power_amplification.unwrap() < 1.05);
    assert!(soft.peak_mass_power.unwrap() > stiff.peak_mass_power.unwrap());
}

fn max_diff_on(a: &Run, b: &Run, name: &str) -> f64 {
    // compare on the common time grid of `a` (b is an integer multiple finer)
    let (ta, tb) = (col(a, "time"), col(b, "time"));
    let stride = ((ta[1] - ta[0]) / (tb[1] - tb[0])).round() as usize;
    col(a, name).iter().enumerate().filter(|(i, _)| i * stride < tb.len()).map(|(i, v)| (v - col(b, name)[i * stride]).abs()).fold(0.0, f64::max)
}

#[test]
fn force_state_formulation_agrees_and_converges_at_first_order() {
    // The lecture's dp/dt = K[dL_MT/dt + b(p0 − p)/(p + a)] is the same ODE as the length-state
    // model: p = K·(L_MT − L_M − L_slack) is a linear change of variables, and forward Euler
    // commutes with linear maps, so while the tendon is taut the two agree to round-off.
    // Both then converge to the exact solution at first order in Δt.
    let run = |dt: f64, force_state: bool| {
        let overrides = [format!("dt={dt}"), "t_end=0.25".to_string(), format!("model.force_state={force_state}")];
        part("assignment-part2", &overrides.iter().map(String::as_str).collect::<Vec<_>>())
    };
    let reference = run(1e-4 / 64.0, false);
    let mut errors = [Vec::new(), Vec::new()];
    for dt in [2e-4, 1e-4, 5e-5] {
        let (length_state, force_state) = (run(dt, false), run(dt, true));
        let agreement = max_diff_on(&length_state, &force_state, "tendon_force");
        assert!(agreement < 1e-9, "Δt = {dt}: formulations differ by {agreement} N");
        errors[0].push(max_diff_on(&length_state, &reference, "tendon_force"));
        errors[1].push(max_diff_on(&force_state, &reference, "tendon_force"));
    }
    for series in &errors {
        for pair in series.windows(2) {
            let order = (pair[0] / pair[1]).log2();
            assert!((order - 1.0).abs() < 0.2, "observed order {order}: errors {series:?}");
        }
    }
}

#[test]
fn euler_is_first_order_and_rk4_fourth_order() {
    // reference: RK4 at Δt = 1/64 ms, on the stiff-tendon isometric case (smooth on the plateau)
    let run_with = |method: &str, dt: f64| {
        let mut scenario = Scenario::preset("assignment-part1").unwrap().with_overrides(&["k_se=10000", "t_end=0.1"]).unwrap();
        scenario.integrator = if method == "euler" { Integrator::Euler { dt } } else { Integrator::Rk4 { dt } };
        hillsim::simulate(&scenario).unwrap()
    };
    let reference = run_with("rk4", 1e-3 / 64.0);
    for (method, expected_order, dts) in [("euler", 1.0, [2.5e-4, 1.25e-4, 6.25e-5]), ("rk4", 4.0, [5e-4, 2.5e-4, 1.25e-4])] {
        let errors: Vec<f64> = dts.iter().map(|&dt| max_diff_on(&run_with(method, dt), &reference, "tendon_force")).collect();
        for pair in errors.windows(2) {
            let order = (pair[0] / pair[1]).log2();
            assert!((order - expected_order).abs() < 0.35, "{method}: observed order {order}, errors {errors:?}");
        }
    }
}

#[test]
fn plateau_isometric_rise_matches_closed_form() {
    // With fL = 1 (Lm in [0.8, 1] Lo) Hill's equation in force is separable:
    //   dp/dt = c·(α − p)/(p + a),  c = K·Lo·b/F0.  For α ≡ 1:  t(p) = [−p − (1 + a)·ln(1 − p)]/c.
    // The analytic activation with τ = 10 µs delays this by τ (the early rise is linear in α).
    let tau = 1e-5;
    let mut scenario = Scenario::preset("assignment-part1").unwrap().with_overrides(&["k_se=10000", &format!("tau={tau}"), "t_end=0.05"]).unwrap();
    scenario.integrator = Integrator::Rk4 { dt: 1e-6 };
    let run = hillsim::simulate(&scenario).unwrap();
    let Model::Course(p) = scenario.model else { unreachable!() };
    let c = p.k_se * p.optimal_length * p.hill_b / p.max_isometric_force;
    for (t, force) in col(&run, "time").iter().zip(col(&run, "norm_muscle_force")).step_by(997).skip(1) {
        let exact_t = (-force - (1.0 + p.hill_a) * (1.0 - force).ln()) / c + tau;
        assert!((t - exact_t).abs() < 2e-6, "p = {force}: t = {t}, closed form {exact_t}");
    }
}

#[test]
fn a_run_that_outgrows_its_first_row_buffer_records_every_row_intact() {
    // a moving load with a stop length gets a small first buffer (it usually stops early);
    // a stop it never reaches makes the buffer grow, twice here (600 -> 1200 -> 2400 rows)
    let grown = part("assignment-part2", &["stop_norm_muscle_length=0.01", "mass=50"]);
    let full = part("assignment-part2", &["stop_norm_muscle_length=null", "mass=50"]);
    assert_eq!(grown.summary.stop_reason, StopReason::TimeLimit);
    assert_eq!(grown.rows(), 2001);
    assert_eq!(grown.data.len(), grown.columns.len() * grown.rows());
    // bit for bit the run recorded into one buffer of the final size
    assert_eq!(grown.data, full.data);
    let time = col(&grown, "time");
    for (i, t) in time.iter().enumerate() {
        assert!((t - 0.001 * i as f64).abs() < 1e-12, "row {i} at t = {t}");
    }
}

#[test]
fn the_summary_does_not_depend_on_the_output_interval() {
    // rows every 100 steps: the peaks between rows still count (before, the peak muscle power
    // of Part 2 read 2.300 W instead of 2.476 W and the amplification 1.476 instead of 1.386)
    let every_step = part("assignment-part2", &[]);
    let sparse = part("assignment-part2", &["output_dt=0.1"]);
    assert_eq!(sparse.rows(), 4);
    let (a, b) = (&every_step.summary, &sparse.summary);
    assert_eq!(a.peak_muscle_power, b.peak_muscle_power);
    assert_eq!(a.time_of_peak_muscle_power, b.time_of_peak_muscle_power);
    assert_eq!(a.peak_tendon_force, b.peak_tendon_force);
    assert_eq!(a.time_of_peak_force, b.time_of_peak_force);
    assert_eq!(a.peak_muscle_force, b.peak_muscle_force);
    assert_eq!(a.peak_muscle_velocity, b.peak_muscle_velocity);
    assert_eq!(a.min_muscle_length, b.min_muscle_length);
    assert_eq!(a.peak_mass_power, b.peak_mass_power);
    assert_eq!(a.peak_mass_velocity, b.peak_mass_velocity);
    assert_eq!(a.power_amplification, b.power_amplification);
    assert_eq!(a.max_force_residual, b.max_force_residual);
    // the final state is a row either way
    assert_eq!((a.stop_time, a.final_tendon_force, a.muscle_work), (b.stop_time, b.final_tendon_force, b.muscle_work));
    // t90 is interpolated between rows: within one output interval
    let (t90, t90_sparse) = (a.time_to_90_percent_force.unwrap(), b.time_to_90_percent_force.unwrap());
    assert!((t90 - t90_sparse).abs() <= 0.1, "{t90} vs {t90_sparse}");
}

#[test]
fn a_run_cut_by_its_step_cap_ends_on_the_state_it_reached() {
    let run = part("assignment-part1", &["max_steps=3", "output_dt=0.01"]);
    assert_eq!(run.summary.stop_reason, StopReason::StepCap);
    assert_eq!(run.summary.stop_time, 0.003);
    assert_eq!(col(&run, "time"), &[0.0, 0.003]);
}

#[test]
fn t90_of_a_hanging_mass_is_the_time_to_cover_90_percent_of_the_rise_from_its_weight() {
    // the Millard preset starts at static equilibrium under the 2 kg weight; 90 % of the peak
    // itself is less than that
    let run = part("millard-suspended", &[]);
    let (time, force) = (col(&run, "time"), col(&run, "tendon_force"));
    let s = &run.summary;
    let (start, peak) = (force[0], s.peak_tendon_force);
    assert!(start > 0.9 * peak, "the premise: {start} N at the start, peak {peak} N");
    let t90 = s.time_to_90_percent_force.unwrap();
    assert!(t90 > 0.0);
    let level = start + 0.9 * (peak - start);
    let i = time.iter().position(|&t| t >= t90).unwrap();
    assert!(force[i - 1] < level && force[i] >= level, "t90 = {t90} s brackets the level {level} N");
}

#[test]
fn the_force_state_muscle_shortens_at_the_velocity_it_reports() {
    // L = l_MT − l_slack − F/K and dF/dt = K·(dl_MT/dt + v) give dL/dt = −v: under forward Euler
    // on a fixed path, L(t + Δt) − L(t) = −v(t)·Δt to round-off, while the tendon is taut
    let run = part("assignment-part1", &["model.force_state=true"]);
    assert!(run.summary.warnings.is_empty(), "{:?}", run.summary.warnings);
    let (length, velocity) = (col(&run, "muscle_length"), col(&run, "muscle_velocity"));
    let scale = velocity.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for i in 0..length.len() - 1 {
        let rate = -(length[i + 1] - length[i]) / 0.001;
        assert!((rate - velocity[i]).abs() <= 1e-9 * scale, "row {i}: −ΔL/Δt = {rate}, v = {}", velocity[i]);
    }
}

#[test]
fn sparse_rows_keep_the_summary_of_an_unstable_run_and_a_t90_between_rows() {
    // Euler at 1 ms on K_SE = 1e5 zig-zags: the steps the stability watch discards must not
    // set the peaks, with rows every step or every 10
    let every_step = part("assignment-part2", &["k_se=100000"]);
    let sparse = part("assignment-part2", &["k_se=100000", "output_dt=0.01"]);
    assert_eq!(every_step.summary.stop_reason, StopReason::Unstable);
    let (a, b) = (&every_step.summary, &sparse.summary);
    assert_eq!((a.peak_tendon_force, a.peak_muscle_power, a.max_force_residual), (b.peak_tendon_force, b.peak_muscle_power, b.max_force_residual));
    assert!(b.time_of_peak_force <= b.stop_time);
    // two rows (the start and the stop at 0.216 s) around a peak of 13 N at 43 ms: t90 still
    // exists, between the start and the peak
    let two_rows = part("assignment-part2", &["k_se=2000", "mass=2.5", "tau=0.01", "output_dt=1"]);
    assert_eq!(two_rows.rows(), 2);
    let t90 = two_rows.summary.time_to_90_percent_force.expect("t90 through the peak between the rows");
    assert!(t90 > 0.0 && t90 <= two_rows.summary.time_of_peak_force, "t90 = {t90}");
}
