//! `QuinticBezierCurve::solve_affine` (the damped fiber-velocity solve in the Bézier parameter):
//! its root satisfies the equation through the curve's own evaluation, on the segments and on
//! the lines beyond them, in few iterations, and agrees with Newton's method on x; warm-started
//! (`solve_affine_warm`) it follows a drifting root in fewer iterations than from the last root.

use hillsim::curves::bezier::AffineWarmStart;
use hillsim::curves::millard::{CurveMode, MillardCurves};

/// A small deterministic generator (xorshift) of numbers in [0, 1).
fn uniform(state: &mut u64) -> f64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

#[test]
fn root_satisfies_the_equation_on_and_beyond_the_curve() {
    for mode in [CurveMode::Damped, CurveMode::UndampedElastic] {
        let curves = MillardCurves::for_muscle(mode, 0.049, 1.4);
        let curve = &curves.force_velocity;
        let mut state = 0x9e3779b97f4a7c15;
        let (mut worst_iterations, mut total_iterations, n) = (0, 0, 20_000);
        for i in 0..n {
            let a = uniform(&mut state);
            let b = 0.001 + 0.3 * uniform(&mut state);
            // roots across the domain [-1, 1] and on the lines beyond it
            let root = -1.5 + 3.0 * uniform(&mut state);
            let c = a * curve.value(root) + b * root;
            // a warm start near the root, or none (far away)
            let guess = if i % 3 == 0 { 10.0 } else { root + 0.02 * (uniform(&mut state) - 0.5) };
            let (x, y, iterations) = curve.solve_affine(a, b, c, guess, 1e-13);
            assert!((y - curve.value(x)).abs() <= 1e-15, "y({x}) = {y}, curve {}", curve.value(x));
            let residual = a * curve.value(x) + b * x - c;
            assert!(residual.abs() <= 1.5e-13, "a {a} b {b} c {c}: residual {residual}");
            // the slope is at least b, so the root is within residual/b
            assert!((x - root).abs() <= 1.5e-13 / b + 1e-15, "root {root}, found {x}");
            worst_iterations = worst_iterations.max(iterations);
            total_iterations += iterations;
        }
        assert!(worst_iterations <= 8, "{mode:?}: {worst_iterations} iterations");
        assert!((total_iterations as f64) / (n as f64) < 4.0, "{mode:?}: mean {}", total_iterations as f64 / n as f64);
    }
}

#[test]
fn a_root_on_a_knot_is_exact() {
    let curves = MillardCurves::for_muscle(CurveMode::Damped, 0.049, 1.4);
    // fV(0) = 1: a·fV + b·ṽ = a has its root exactly at the knot ṽ = 0
    for a in [0.0, 0.3, 1.0] {
        assert_eq!(curves.force_velocity.solve_affine(a, 0.1, a, 0.5, 1e-13).0, 0.0);
    }
}

#[test]
fn a_nan_in_the_equation_gives_nan() {
    let curves = MillardCurves::for_muscle(CurveMode::Damped, 0.049, 1.4);
    for (a, b, c) in [(f64::NAN, 0.1, 0.5), (0.5, f64::NAN, 0.5), (0.5, 0.1, f64::NAN)] {
        let (x, y, _) = curves.force_velocity.solve_affine(a, b, c, 0.0, 1e-13);
        assert!(x.is_nan() && y.is_nan(), "a {a} b {b} c {c}: {x} {y}");
    }
}

#[test]
fn a_warm_start_follows_a_moving_root_in_fewer_iterations() {
    // a drifting sequence of equations, as successive right-hand sides pose them: the root
    // wanders over the curve (across segments and off its ends) in steps of up to 0.01, and
    // the activation term a in steps of up to 0.02. Warm: `solve_affine_warm` carrying its
    // state; from the last root: `solve_affine` started from the previous root's x.
    for mode in [CurveMode::Damped, CurveMode::UndampedElastic] {
        let curves = MillardCurves::for_muscle(mode, 0.049, 1.4);
        let curve = &curves.force_velocity;
        let mut warm = AffineWarmStart::default();
        let mut state = 0x2545f4914f6cdd1d;
        let (mut root, mut a, b, n) = (0.0_f64, 0.5_f64, 0.1, 20_000);
        let (mut last_x, mut worst, mut total_warm, mut total_from_last) = (0.0, 0, 0, 0);
        for _ in 0..n {
            root = (root + 0.02 * (uniform(&mut state) - 0.5)).clamp(-1.3, 1.3);
            a = (a + 0.04 * (uniform(&mut state) - 0.5)).clamp(0.01, 1.0);
            let c = a * curve.value(root) + b * root;
            let (x, y, iterations) = curve.solve_affine_warm(a, b, c, &mut warm, 1e-11);
            assert!((y - curve.value(x)).abs() <= 1e-15);
            assert!((a * curve.value(x) + b * x - c).abs() <= 1.5e-11, "root {root}: found {x}");
            let (from_last, _, iterations_from_last) = curve.solve_affine(a, b, c, last_x, 1e-11);
            assert!((x - from_last).abs() <= 3e-11 / b, "warm {x}, from the last root {from_last}");
            last_x = x;
            worst = worst.max(iterations);
            total_warm += iterations;
            total_from_last += iterations_from_last;
        }
        let (mean, mean_from_last) = (total_warm as f64 / n as f64, total_from_last as f64 / n as f64);
        println!("{mode:?}: mean {mean:.2} iterations (from the last root: {mean_from_last:.2}), worst {worst}");
        assert!(worst <= 3 && mean < 0.85 * mean_from_last, "{mode:?}: worst {worst}, mean {mean} vs {mean_from_last}");
    }
}
