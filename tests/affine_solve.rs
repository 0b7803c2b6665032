//! `QuinticBezierCurve::solve_affine` (the damped fiber-velocity solve in the Bézier parameter):
//! its root satisfies the equation through the curve's own evaluation, on the segments and on
//! the lines beyond them, in few iterations, and agrees with Newton's method on x.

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
