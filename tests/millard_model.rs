//! The Millard model beyond the OpenSim traces: closed forms, invariants, solver behaviour.

mod common;
use common::*;
use hillsim::muscles::millard::musculotendon::{EquilibriumStatus, Millard, MillardParams};
use hillsim::output::Initialization;
use hillsim::scenario::{Integrator, Scenario};
use hillsim::Run;

fn run(preset: &str, overrides: &[&str]) -> Run {
    hillsim::simulate(&Scenario::preset(preset).unwrap().with_overrides(overrides).unwrap()).unwrap()
}

fn col<'a>(run: &'a Run, name: &str) -> &'a [f64] {
    run.column(name).unwrap_or_else(|| panic!("no column {name}"))
}

#[test]
fn activation_rise_matches_its_closed_form() {
    // da/dt = (u − a)/(τ_act(0.5 + 1.5a)) with u = 1 separates:
    //   t(a) = τ_act·[−2·ln((1 − a)/(1 − a0)) − 1.5·(a − a0)]
    let run = run("millard-isometric", &["tolerance=1e-11"]);
    let (tau, a0) = (0.010, 0.01);
    for (t, a) in col(&run, "time").iter().zip(col(&run, "activation")).skip(1).take(400) {
        let exact = tau * (-2.0 * ((1.0 - a) / (1.0 - a0)).ln() - 1.5 * (a - a0));
        assert!((t - exact).abs() < 1e-8, "a = {a}: t = {t}, closed form {exact}");
    }
}

#[test]
fn initial_fiber_equilibrium_matches_opensim() {
    // OpenSim's equilibrated fiber length for l_MT = 0.3 m at a = 0.01 (isometric_elastic_damp0p1.json)
    let muscle = Millard::new(MillardParams { max_isometric_force: 20.0, optimal_fiber_length: 0.2, tendon_slack_length: 0.1, ..MillardParams::default() });
    let eq = muscle.static_equilibrium(0.01, 0.3);
    assert_eq!(eq.status, EquilibriumStatus::Converged);
    assert!((eq.fiber_length - 0.1997678790050071).abs() < 1e-9, "{}", eq.fiber_length);
    assert!(eq.residual.abs() < 1e-9);
    // the hanging 2 kg mass: OpenSim y0 = −0.4434090968074717 m, fiber 0.3385768058983808 m
    let hang = muscle.hanging_equilibrium(0.01, 2.0 * 9.81);
    assert_eq!(hang.status, EquilibriumStatus::Converged);
    assert!((hang.musculotendon_length - 0.4434090968074717).abs() < 1e-9);
    assert!((hang.fiber_length - 0.3385768058983808).abs() < 1e-9);
}

#[test]
fn equilibrium_reports_the_fiber_length_bound() {
    // a musculotendon shorter than slack + minimum fiber length cannot be equilibrated above the clamp
    let muscle = Millard::new(MillardParams { max_isometric_force: 20.0, optimal_fiber_length: 0.2, tendon_slack_length: 0.1, ..MillardParams::default() });
    let eq = muscle.static_equilibrium(1.0, 0.1 + 0.5 * muscle.min_fiber_length);
    assert_eq!(eq.status, EquilibriumStatus::AtFiberLengthBound, "{eq:?}");
    assert_eq!(eq.fiber_length, muscle.min_fiber_length);
}

#[test]
fn suspended_energy_balances() {
    // work done by the fiber = Δ(tendon elastic energy) + kinetic + potential energy of the mass
    for damping in ["0", "0.1"] {
        let run = run("millard-suspended", &["tolerance=1e-10", &format!("fiber_damping={damping}")]);
        let (work, tendon, kinetic, potential) = (col(&run, "muscle_work"), col(&run, "tendon_energy"), col(&run, "kinetic_energy"), col(&run, "potential_energy"));
        let worst = (0..run.rows()).map(|i| (work[i] - (tendon[i] - tendon[0] + kinetic[i] + potential[i])).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-7, "β = {damping}: energy imbalance {worst} J");
        assert!(potential.last().unwrap() > &0.0, "the mass was lifted");
    }
}

#[test]
fn pennated_fiber_keeps_width_and_length_bookkeeping() {
    // fixed-width parallelogram: l_f·sin φ = l_opt·sin φ_opt, and l_MT = l_f·cos φ + l_T
    let run = run("millard-suspended", &["pennation=0.35", "tolerance=1e-10"]);
    let height = 0.2 * 0.35f64.sin();
    let (lf, phi, lt, lmt) = (col(&run, "muscle_length"), col(&run, "pennation_angle"), col(&run, "tendon_length"), col(&run, "musculotendon_length"));
    for i in 0..run.rows() {
        assert!((lf[i] * phi[i].sin() - height).abs() < 1e-12, "row {i}");
        assert!((lf[i] * phi[i].cos() + lt[i] - lmt[i]).abs() < 1e-12, "row {i}");
    }
    // force balance along the tendon, to the velocity solver's precision
    assert!(run.summary.max_force_residual < 1e-9, "{}", run.summary.max_force_residual);
}

#[test]
fn damped_velocity_solve_converges_in_few_iterations() {
    let run = run("millard-suspended", &[]);
    let s = &run.summary;
    assert!(s.velocity_solver_max_iterations <= 8, "max iterations {}", s.velocity_solver_max_iterations);
    assert!(s.velocity_solver_iterations > 0);
    assert!(s.max_force_residual < 1e-9 * 20.0);
    match s.initialization {
        Initialization::Equilibrium(eq) => assert_eq!(eq.status, EquilibriumStatus::Converged),
        other => panic!("{other:?}"),
    }
}

#[test]
fn rk4_converges_at_fourth_order_on_the_damped_suspended_mass() {
    let reference = read_csv("opensim/sims/suspended_m2kg_elastic_damp0p1_tight.csv");
    let mut errors = Vec::new();
    for dt in [2.5e-4, 1.25e-4, 6.25e-5] {
        let mut scenario = opensim_case("suspended_m2kg_elastic_damp0p1", 1e-10);
        scenario.integrator = Integrator::Rk4 { dt };
        scenario.output_dt = Some(5e-4);
        let run = hillsim::simulate(&scenario).unwrap();
        errors.push(max_abs_diff(run.column("muscle_length").unwrap(), &reference["fiber_length"]));
    }
    let orders: Vec<f64> = errors.windows(2).map(|p| (p[0] / p[1]).log2()).collect();
    // the first halving is still pre-asymptotic (the activation rise is steep at t = 0)
    let last = *orders.last().unwrap();
    assert!((last - 4.0).abs() < 0.5, "observed orders {orders:?}, errors {errors:?}");
}

#[test]
fn adaptive_error_falls_with_tolerance() {
    let reference = read_csv("opensim/sims/isometric_elastic_damp0p1_tight.csv");
    let errors: Vec<f64> = [1e-5, 1e-7, 1e-9]
        .iter()
        .map(|&tol| max_abs_diff(hillsim::simulate(&opensim_case("isometric_elastic_damp0p1", tol)).unwrap().column("tendon_force").unwrap(), &reference["tendon_force"]))
        .collect();
    assert!(errors[0] > errors[1] && errors[1] > errors[2], "{errors:?}");
    assert!(errors[2] < 1e-5);
}

/// When the activation state, held below a_min by a zero excitation since t = 0, climbs back to
/// a_min after an excitation step to 1 at `t_on`: OpenSim 4.6 holds the activation, not the
/// excitation, to [a_min, 1], so the state falls at −a_min·(0.5 + 1.5·a_min)/τ_deact before the
/// step and climbs at (1 − a_min)/(τ_act·(0.5 + 1.5·a_min)) until it is back at a_min.
fn rise_start(t_on: f64, tau_act: f64, tau_deact: f64, a_min: f64) -> f64 {
    let fall = a_min * (0.5 + 1.5 * a_min) / tau_deact;
    let climb = (1.0 - a_min) / (tau_act * (0.5 + 1.5 * a_min));
    t_on + t_on * fall / climb
}

#[test]
fn a_step_in_excitation_mid_run_is_integrated_from_the_left_and_right() {
    // the excitation steps 0 → 1 at 0.3 s: the step ending there sees it from the left (no
    // rejections to find it, no error from it), and the rise after follows the closed form
    let (t_on, tau, a0) = (0.3, 0.010, 0.01);
    // (before = a_min: the state rests at a_min; an excitation below it would take the state
    // below a_min, as OpenSim does: see the test after this one)
    let run = run("millard-isometric", &["rigid_tendon=true", "t_end=0.6", "tolerance=1e-10", "model.excitation={\"type\":\"step\",\"t_on\":0.3,\"before\":0.01,\"value\":1}"]);
    let stats = run.summary.integrator_stats;
    assert!(stats.rejected_steps <= 1 && stats.min_step >= 1e-7, "{stats:?}");
    for (t, a) in col(&run, "time").iter().zip(col(&run, "activation")) {
        if *t <= t_on {
            assert_eq!(*a, a0, "t = {t}");
        } else if *a < 0.999 {
            let exact = t_on + tau * (-2.0 * ((1.0 - a) / (1.0 - a0)).ln() - 1.5 * (a - a0));
            assert!((t - exact).abs() < 1e-8, "a = {a}: t = {t}, closed form {exact}");
        }
    }
}

#[test]
fn an_excitation_below_the_minimum_activation_delays_the_next_rise() {
    // OpenSim 4.6 holds the activation, not the excitation, to [a_min, 1]: under a zero
    // excitation the state falls below a_min (the force sees a_min), and after the step to 1 it
    // climbs back to a_min before the rise of the closed form begins
    let (t_on, tau, a0) = (0.3, 0.010, 0.01);
    let run = run("millard-isometric", &["rigid_tendon=true", "t_end=0.6", "tolerance=1e-10", "model.excitation={\"type\":\"step\",\"t_on\":0.3,\"before\":0,\"value\":1}"]);
    let start = rise_start(t_on, tau, 0.040, a0);
    assert!((start - t_on - 2.0e-4).abs() < 1e-6, "{start}");
    for (t, a) in col(&run, "time").iter().zip(col(&run, "activation")) {
        if *t <= start {
            assert_eq!(*a, a0, "t = {t}");
        } else if *a < 0.999 {
            let exact = start + tau * (-2.0 * ((1.0 - a) / (1.0 - a0)).ln() - 1.5 * (a - a0));
            assert!((t - exact).abs() < 1e-8, "a = {a}: t = {t}, closed form {exact}");
        }
    }
}

#[test]
fn rk4_splits_a_step_at_an_excitation_edge() {
    // the edge at 0.30005 s lies inside a 0.1 ms step: taken in two there, RK4 keeps its order
    // and the rise follows the closed form (straddling the jump, its stages mixed both
    // excitations and the rise was off by 3e-5 s)
    let (t_on, tau, a0) = (0.30005, 0.010, 0.01);
    let run = run("millard-isometric", &["rigid_tendon=true", "t_end=0.6", "integrator={\"method\":\"rk4\",\"dt\":1e-4}", "output_dt=null", "model.excitation={\"type\":\"step\",\"t_on\":0.30005,\"before\":0.01,\"value\":1}"]);
    let mut worst: f64 = 0.0;
    for (t, a) in col(&run, "time").iter().zip(col(&run, "activation")) {
        if *t <= t_on {
            assert_eq!(*a, a0, "t = {t}");
        } else if *a < 0.999 {
            let exact = t_on + tau * (-2.0 * ((1.0 - a) / (1.0 - a0)).ln() - 1.5 * (a - a0));
            worst = worst.max((t - exact).abs());
        }
    }
    assert!(worst < 1e-9, "largest time error {worst} s");
    // one step more than the grid's: the split
    assert_eq!(run.summary.integrator_stats.accepted_steps, 6001);
}

#[test]
fn the_default_max_step_is_the_activation_time_constant_at_full_activation() {
    // max_step null: 2·τ_act for Millard; a given max_step overrides it
    for (tau_act, max_step) in [(0.010, None), (0.004, None), (0.010, Some(0.005))] {
        let mut scenario = opensim_case("isometric_rigid_damp0p1", 1e-6);
        if let hillsim::scenario::Model::Millard(m) = &mut scenario.model {
            m.params.tau_act = tau_act;
        }
        scenario.integrator = Integrator::Dopri45 { tolerance: 1e-6, max_step };
        let stats = hillsim::simulate(&scenario).unwrap().summary.integrator_stats;
        let limit = max_step.unwrap_or(2.0 * tau_act);
        // the late, settled phase runs at the limit (the last step may be cut short by t_end)
        assert!(stats.max_step <= limit * (1.0 + 1e-12) && stats.max_step > 0.9 * limit, "τ_act {tau_act}, max_step {max_step:?}: {stats:?}");
    }
    // the course model's activation is not a state: no limit (the same steps as with a huge one)
    let stats = |max_step| {
        let mut scenario = Scenario::preset("assignment-part2").unwrap();
        scenario.integrator = Integrator::Dopri45 { tolerance: 1e-6, max_step };
        hillsim::simulate(&scenario).unwrap().summary.integrator_stats
    };
    assert_eq!(stats(None), stats(Some(1e4)));
    assert!(stats(None).max_step > 2.0 * 0.010, "{:?}", stats(None));
}

#[test]
fn course_model_runs_on_the_suspended_system() {
    // no passive element and α(0) = 0: the mass is released at tendon slack, falls, then is caught
    let run = run("course-suspended", &[]);
    assert!(matches!(run.summary.initialization, Initialization::ReleasedAtTendonSlack));
    let position = col(&run, "mass_position");
    assert!(position.iter().all(|x| x.is_finite()));
    assert!(position.iter().cloned().fold(f64::INFINITY, f64::min) < 0.0, "the mass first drops");
    let (m, g) = (1.0, 9.81);
    let force = *col(&run, "tendon_force").last().unwrap();
    assert!((force - m * g).abs() < 0.5, "it ends near holding its weight: {force} N");
}

#[test]
fn linear_tendon_stiffness_follows_opensims_default_slope() {
    // OpenSim: stiffness at one normalized force = 1.375/ε0 = 28.0612 for ε0 = 0.049
    let muscle = Millard::new(MillardParams { max_isometric_force: 20.0, optimal_fiber_length: 0.2, tendon_slack_length: 0.1, ..MillardParams::default() });
    assert!((muscle.linear_tendon_stiffness() - 20.0 * 28.06122448979592 / 0.1).abs() < 1e-6);
}
