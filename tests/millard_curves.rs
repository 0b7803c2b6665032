//! The Millard 2013 curves against OpenSim 4.6 reference samples, and their mathematical
//! properties (derivatives, continuity, inverse, integral, landmark values).

use hillsim::curves::bezier::QuinticBezierCurve;
use hillsim::curves::millard::{
    active_force_length_curve, fiber_force_length_curve, force_velocity_curve,
    force_velocity_inverse_curve, tendon_force_length_curve, ActiveForceLengthParams, CurveMode,
    FiberForceLengthParams, ForceVelocityParams, MillardCurves, TendonForceLengthParams,
    CURVE_NAMES,
};
use std::path::PathBuf;

fn data_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/opensim/curves")
}

/// OpenSim's class name of each curve, in the order of `CURVE_NAMES`.
const OPENSIM_NAMES: [&str; 5] = [
    "ActiveForceLengthCurve",
    "FiberForceLengthCurve",
    "ForceVelocityCurve",
    "ForceVelocityInverseCurve",
    "TendonForceLengthCurve",
];

const SETS: [&str; 3] = ["default", "inmuscle_damped", "inmuscle_undamped_elastic"];

fn curves_for_set(set: &str) -> MillardCurves {
    match set {
        "default" => MillardCurves::standalone_defaults(),
        "inmuscle_damped" => MillardCurves::for_muscle(CurveMode::Damped, 0.049, 1.4),
        "inmuscle_undamped_elastic" => {
            MillardCurves::for_muscle(CurveMode::UndampedElastic, 0.049, 1.4)
        }
        _ => panic!("unknown set {set}"),
    }
}

/// Rows `(x, value, deriv)` of a reference CSV (header skipped).
fn read_csv(file: &str) -> Vec<(f64, f64, f64)> {
    let path = data_dir().join(file);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines.next().expect("empty csv");
    assert_eq!(header.trim(), "x,value,deriv", "{file}: unexpected header");
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let f: Vec<f64> = l
                .split(',')
                .map(|s| s.trim().parse::<f64>().expect("bad number"))
                .collect();
            assert_eq!(f.len(), 3, "{file}: bad row {l}");
            (f[0], f[1], f[2])
        })
        .collect()
}

fn curve_info() -> serde_json::Value {
    let text = std::fs::read_to_string(data_dir().join("curve_info.json")).expect("curve_info");
    serde_json::from_str(&text).expect("curve_info.json parse")
}

fn num(v: &serde_json::Value) -> f64 {
    v.as_f64().expect("number")
}

/// Every (set, curve name, curve) combination.
fn all_curves() -> Vec<(String, &'static str, QuinticBezierCurve)> {
    let mut out = Vec::new();
    for set in SETS {
        let c = curves_for_set(set);
        for name in CURVE_NAMES {
            out.push((set.to_string(), name, c.by_name(name).unwrap().clone()));
        }
    }
    out
}

/// A sample range covering the domain and some extrapolation on both sides.
fn test_range(c: &QuinticBezierCurve) -> (f64, f64) {
    let (a, b) = c.domain();
    let w = b - a;
    (a - 0.1 * w, b + 0.1 * w)
}

fn linspace(a: f64, b: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| a + (b - a) * i as f64 / (n - 1) as f64)
}

#[test]
fn matches_opensim_reference_samples() {
    let info = curve_info();
    let mut report = String::new();
    let mut worst_value: f64 = 0.0;
    let mut worst_deriv: f64 = 0.0;
    for set in SETS {
        let curves = curves_for_set(set);
        let (mut set_v, mut set_d) = (0.0_f64, 0.0_f64);
        for (name, os_name) in CURVE_NAMES.iter().zip(OPENSIM_NAMES) {
            let curve = curves.by_name(name).unwrap();
            let entry = &info["sets"][set][os_name];
            // the domain OpenSim reports
            let dom = &entry["curve_domain"];
            let (a, b) = curve.domain();
            assert!(
                (a - num(&dom[0])).abs() < 1e-12 && (b - num(&dom[1])).abs() < 1e-12,
                "{set} {name}: domain ({a}, {b}) vs {dom}"
            );
            let rows = read_csv(entry["file"].as_str().unwrap());
            assert_eq!(rows.len() as u64, entry["n"].as_u64().unwrap());
            for &(x, v_ref, d_ref) in &rows {
                let (v, d) = curve.value_and_derivative(x);
                assert_eq!(v, curve.value(x));
                assert_eq!(d, curve.derivative(x));
                let (ev, ed) = ((v - v_ref).abs(), (d - d_ref).abs());
                assert!(ev <= 1e-9, "{set} {name} x={x}: value {v} vs {v_ref}");
                assert!(ed <= 1e-7, "{set} {name} x={x}: deriv {d} vs {d_ref}");
                set_v = set_v.max(ev);
                set_d = set_d.max(ed);
            }
        }
        report.push_str(&format!(
            "{set}: max |value err| {set_v:.3e}, max |deriv err| {set_d:.3e}\n"
        ));
        worst_value = worst_value.max(set_v);
        worst_deriv = worst_deriv.max(set_d);
    }
    println!("{report}");
    assert!(worst_value <= 1e-9 && worst_deriv <= 1e-7);
}

#[test]
fn parameters_in_use_match_opensim() {
    let info = curve_info();
    let p = &info["sets"]["default"]["params"];
    let (k_low, k_iso, curv) = FiberForceLengthParams::default().in_use();
    let fp = &p["FiberForceLengthCurve"];
    assert_eq!(k_low, num(&fp["stiffness_at_low_force_in_use"]));
    assert!((k_iso - num(&fp["stiffness_at_one_norm_force_in_use"])).abs() < 1e-14);
    assert_eq!(curv, num(&fp["curviness_in_use"]));
    let (k_t, f_toe, c_t) = TendonForceLengthParams::default().in_use();
    let tp = &p["TendonForceLengthCurve"];
    assert!((k_t - num(&tp["stiffness_at_one_norm_force_in_use"])).abs() < 1e-12);
    assert!((f_toe - num(&tp["norm_force_at_toe_end_in_use"])).abs() < 1e-15);
    assert_eq!(c_t, num(&tp["curviness_in_use"]));
    let a = ActiveForceLengthParams::default();
    let ap = &p["ActiveForceLengthCurve"];
    assert!(
        (a.min_norm_active_fiber_length - num(&ap["min_norm_active_fiber_length"])).abs() < 1e-15
    );
    assert_eq!(
        a.transition_norm_fiber_length,
        num(&ap["transition_norm_fiber_length"])
    );
    assert_eq!(a.minimum_value, num(&ap["minimum_value"]));
    let fv = ForceVelocityParams::default();
    assert_eq!(
        fv.concentric_slope_at_vmax,
        num(&p["ForceVelocityCurve"]["concentric_slope_at_vmax"])
    );
    let inv = ForceVelocityParams::inverse_defaults();
    assert_eq!(
        inv.eccentric_slope_at_vmax,
        num(&p["ForceVelocityInverseCurve"]["eccentric_slope_at_vmax"])
    );
}

#[test]
fn derivatives_match_central_differences() {
    for (set, name, c) in all_curves() {
        let (lo, hi) = test_range(&c);
        let (a, b) = c.domain();
        let h = 1e-6 * (b - a);
        let knots = c.segment_boundaries();
        let mut d_scale: f64 = 0.0;
        let mut dd_scale: f64 = 0.0;
        for x in linspace(lo, hi, 400) {
            d_scale = d_scale.max(c.derivative(x).abs());
            dd_scale = dd_scale.max(c.second_derivative(x).abs());
        }
        for x in linspace(lo, hi, 997) {
            let fd = (c.value(x + h) - c.value(x - h)) / (2.0 * h);
            let d = c.derivative(x);
            assert!(
                (fd - d).abs() <= 1e-6 * d_scale.max(1.0),
                "{set} {name} x={x}: derivative {d} vs central difference {fd}"
            );
            // d3 jumps at joints (the curve is C2, not C3): there the central difference of
            // the first derivative is off by O(h·jump), so the joints are left to the
            // continuity test
            if knots.iter().any(|&k| (x - k).abs() < 2.0 * h) {
                continue;
            }
            let fdd = (c.derivative(x + h) - c.derivative(x - h)) / (2.0 * h);
            let dd = c.second_derivative(x);
            assert!(
                (fdd - dd).abs() <= 1e-5 * dd_scale.max(1.0),
                "{set} {name} x={x}: second derivative {dd} vs central difference {fdd}"
            );
        }
    }
}

#[test]
fn value_and_derivatives_consistent() {
    for (set, name, c) in all_curves() {
        let (lo, hi) = test_range(&c);
        for x in linspace(lo, hi, 301) {
            let (v, d, dd) = c.value_and_derivatives(x);
            assert_eq!(v, c.value(x), "{set} {name}");
            assert!(
                (d - c.derivative(x)).abs() <= 1e-15 * d.abs().max(1.0),
                "{set} {name}"
            );
            assert_eq!(dd, c.second_derivative(x), "{set} {name}");
            assert!(
                v.is_finite() && d.is_finite() && dd.is_finite(),
                "{set} {name} x={x}"
            );
        }
    }
}

#[test]
fn c0_c1_c2_continuous_at_every_joint() {
    for (set, name, c) in all_curves() {
        let (lo, hi) = test_range(&c);
        let (a, b) = c.domain();
        let knots = c.segment_boundaries();
        assert_eq!(knots.first(), Some(&a));
        assert_eq!(knots.last(), Some(&b));
        assert!(
            knots.windows(2).all(|w| w[1] > w[0]),
            "{set} {name}: knots not increasing"
        );
        // scales of the value and its derivatives over the test range
        // (scale[3] bounds d3, from differences of d2 on the grid)
        let mut scale = [0.0_f64; 4];
        let n = 4000;
        let dx = (hi - lo) / (n - 1) as f64;
        let mut prev_dd: Option<f64> = None;
        for x in linspace(lo, hi, n) {
            let (v, d, dd) = c.value_and_derivatives(x);
            scale[0] = scale[0].max(v.abs());
            scale[1] = scale[1].max(d.abs());
            scale[2] = scale[2].max(dd.abs());
            if let Some(p) = prev_dd {
                scale[3] = scale[3].max(((dd - p) / dx).abs());
            }
            prev_dd = Some(dd);
        }
        // one-sided values just left and right of each joint (ends included: there the curve
        // meets its linear extrapolation) must agree
        let eps = 1e-10 * (b - a);
        let tol = [1e-9, 1e-7, 1e-5];
        for &xj in &knots {
            let l = c.value_and_derivatives(xj - eps);
            let r = c.value_and_derivatives(xj + eps);
            let at = c.value_and_derivatives(xj);
            for (k, (gl, gr)) in [(l.0, r.0), (l.1, r.1), (l.2, r.2)].into_iter().enumerate() {
                // a continuous g changes by at most 2·eps·max|g'| across the gap
                let allowed = tol[k] * scale[k].max(1.0) + 4.0 * eps * scale[k + 1];
                assert!(
                    (gl - gr).abs() <= allowed,
                    "{set} {name}: C{k} jump at x={xj}: {gl} vs {gr}"
                );
            }
            // and the curvature at a joint is zero (interior control points are doubled)
            assert!(
                at.2.abs() <= 1e-6 * scale[2].max(1.0),
                "{set} {name}: d2 {} at {xj}",
                at.2
            );
        }
    }
}

#[test]
fn force_velocity_inverse_round_trip() {
    for mode in [CurveMode::Damped, CurveMode::UndampedElastic] {
        let c = MillardCurves::for_muscle(mode, 0.049, 1.4);
        // the inverse is built from the FV parameters with slopes at vmax 0.125 and 0.075,
        // which is the undamped elastic FV curve: against that curve it is an exact inverse
        // everywhere, including the linear extrapolation
        let fv = MillardCurves::for_muscle(CurveMode::UndampedElastic, 0.049, 1.4).force_velocity;
        for v in linspace(-1.2, 1.2, 2401) {
            let f = fv.value(v);
            let back = c.force_velocity_inverse.value(f);
            assert!(
                (back - v).abs() <= 1e-12,
                "{mode:?} v={v}: fv_inv(fv(v)) = {back}"
            );
            // inverse function theorem
            let prod = c.force_velocity_inverse.derivative(f) * fv.derivative(v);
            assert!(
                (prod - 1.0).abs() <= 1e-9,
                "{mode:?} v={v}: slope product {prod}"
            );
        }
        // and the other way round over the inverse's domain
        for f in linspace(-0.05, 1.45, 1501) {
            let back = fv.value(c.force_velocity_inverse.value(f));
            assert!(
                (back - f).abs() <= 1e-12,
                "{mode:?} f={f}: fv(fv_inv(f)) = {back}"
            );
        }
        // the muscle's own FV curve
        let mut worst: f64 = 0.0;
        for v in linspace(-1.0, 1.0, 2001) {
            let back = c.force_velocity_inverse.value(c.force_velocity.value(v));
            worst = worst.max((back - v).abs());
        }
        match mode {
            CurveMode::UndampedElastic => assert!(worst <= 1e-12, "undamped: {worst}"),
            // damped: FV has zero slopes at vmax, which also moves its near-vmax points
            // (y at ±0.9 uses the mean of the two slopes), so the inverse is only close to it
            // (OpenSim uses it only for an initial fiber-velocity guess); it still agrees at
            // v = -1, 0 and 1
            CurveMode::Damped => {
                assert!(worst > 1e-2 && worst < 0.05, "damped: worst {worst}");
                for v in [-1.0, 0.0, 1.0] {
                    let back = c.force_velocity_inverse.value(c.force_velocity.value(v));
                    assert!((back - v).abs() <= 1e-12, "damped v={v}: {back}");
                }
            }
        }
    }
    // another eccentric multiplier
    let c = MillardCurves::for_muscle(CurveMode::UndampedElastic, 0.049, 1.8);
    for v in linspace(-1.2, 1.2, 1201) {
        let back = c.force_velocity_inverse.value(c.force_velocity.value(v));
        assert!((back - v).abs() <= 1e-12, "fmax 1.8 v={v}: {back}");
    }
}

/// ∫_a^b f by composite 5-point Gauss-Legendre on `n` panels.
fn gauss(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    const T: [f64; 5] = [
        -0.906_179_845_938_664,
        -0.538_469_310_105_683,
        0.0,
        0.538_469_310_105_683,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.236_926_885_056_189,
        0.478_628_670_499_366,
        0.568_888_888_888_889,
        0.478_628_670_499_366,
        0.236_926_885_056_189,
    ];
    let h = (b - a) / n as f64;
    let mut s = 0.0;
    for i in 0..n {
        let m = a + (i as f64 + 0.5) * h;
        for k in 0..5 {
            s += W[k] * f(m + 0.5 * h * T[k]);
        }
    }
    s * 0.5 * h
}

#[test]
fn integral_is_the_antiderivative() {
    for (set, name, c) in all_curves() {
        let (lo, hi) = test_range(&c);
        let (a, b) = c.domain();
        assert_eq!(c.integral(a), 0.0, "{set} {name}");
        let h = 1e-5 * (b - a);
        let mut v_scale: f64 = 1.0;
        for x in linspace(lo, hi, 500) {
            v_scale = v_scale.max(c.value(x).abs());
        }
        // derivative of the integral is the value
        for x in linspace(lo, hi, 701) {
            let fd = (c.integral(x + h) - c.integral(x - h)) / (2.0 * h);
            assert!(
                (fd - c.value(x)).abs() <= 1e-7 * v_scale,
                "{set} {name} x={x}: d/dx integral {fd} vs value {}",
                c.value(x)
            );
        }
        // against an independent fine quadrature of value()
        for x in linspace(lo, hi, 23) {
            let q = gauss(|t| c.value(t), a, x, 4000);
            let i = c.integral(x);
            assert!(
                (q - i).abs() <= 1e-11 * v_scale * (b - a).max(1.0),
                "{set} {name} x={x}: integral {i} vs quadrature {q}"
            );
        }
    }
}

#[test]
fn tendon_landmarks() {
    for strain in [0.02, 0.033, 0.049, 0.1] {
        let p = TendonForceLengthParams {
            strain_at_one_norm_force: strain,
            ..Default::default()
        };
        let t = tendon_force_length_curve(&p);
        let k = 1.375 / strain;
        // one normalized force at the strain at one normalized force, on the linear region
        assert!(
            (t.value(1.0 + strain) - 1.0).abs() < 1e-12,
            "strain {strain}"
        );
        assert!((t.derivative(1.0 + strain) - k).abs() < 1e-9 * k);
        // slack: zero force and slope at and below l = 1
        assert_eq!(t.value(1.0), 0.0);
        assert!(t.derivative(1.0).abs() < 1e-9 * k);
        assert_eq!(t.value(0.95), 0.0);
        assert_eq!(t.derivative(0.95), 0.0);
        // the toe ends at 2/3 force with the linear stiffness
        let (_, b) = t.domain();
        assert!((t.value(b) - 2.0 / 3.0).abs() < 1e-14);
        assert!((t.derivative(b) - k).abs() < 1e-9 * k);
        // stiffening: force and stiffness never decrease
        let mut prev = (-1.0, -1.0);
        for x in linspace(0.99, 1.0 + 1.2 * strain, 1000) {
            let (v, d) = t.value_and_derivative(x);
            assert!(
                v >= prev.0 - 1e-15 && d >= prev.1 - 1e-9 * k,
                "strain {strain} x={x}"
            );
            prev = (v, d);
        }
        // elastic energy at one normalized force: less than the linear spring's 0.5·strain
        let e = t.integral(1.0 + strain);
        assert!(e > 0.0 && e < 0.5 * strain, "strain {strain}: energy {e}");
    }
}

#[test]
fn active_force_length_landmarks() {
    for p in [
        ActiveForceLengthParams::default(),
        ActiveForceLengthParams {
            minimum_value: 0.0,
            ..Default::default()
        },
    ] {
        let c = active_force_length_curve(&p);
        // peak of 1 with zero slope at the optimal length, and the maximum
        assert!((c.value(1.0) - 1.0).abs() < 1e-14);
        assert!(c.derivative(1.0).abs() < 1e-12);
        assert!(c.second_derivative(0.99) < 0.0 && c.second_derivative(1.01) < 0.0);
        for x in linspace(0.0, 2.5, 2501) {
            let v = c.value(x);
            assert!(
                v <= 1.0 + 1e-14 && v >= p.minimum_value - 1e-14,
                "x={x}: {v}"
            );
            // rising before the peak, falling after
            let d = c.derivative(x);
            if x < 1.0 {
                assert!(d >= -1e-12, "x={x}: slope {d}");
            } else {
                assert!(d <= 1e-12, "x={x}: slope {d}");
            }
        }
        // minimum value, flat, at and beyond both ends
        let (a, b) = c.domain();
        assert_eq!(
            (a, b),
            (
                p.min_norm_active_fiber_length,
                p.max_norm_active_fiber_length
            )
        );
        for x in [0.1, a, b, 2.2] {
            assert!((c.value(x) - p.minimum_value).abs() < 1e-15);
            assert!(c.derivative(x).abs() < 1e-12);
        }
    }
}

#[test]
fn fiber_force_length_landmarks() {
    let p = FiberForceLengthParams::default();
    let (k_low, k_iso, _) = p.in_use();
    let c = fiber_force_length_curve(&p);
    assert!((k_iso - 2.0 / 0.7).abs() < 1e-15);
    assert_eq!(c.domain(), (1.0, 1.7));
    assert_eq!(c.value(1.0), 0.0);
    assert_eq!(c.value(0.8), 0.0);
    assert!((c.value(1.7) - 1.0).abs() < 1e-14);
    assert!((c.derivative(1.7) - k_iso).abs() < 1e-12);
    assert!((c.value(1.8) - 1.0 - 0.1 * k_iso).abs() < 1e-12);
    // end of the toe: slope k_low, a short way past the slack length
    let knots = c.segment_boundaries();
    assert_eq!(knots.len(), 3);
    assert!((c.derivative(knots[1]) - k_low).abs() < 1e-12);
    // convex and increasing on the domain
    for x in linspace(1.0, 1.7, 701) {
        assert!(
            c.derivative(x) >= 0.0 && c.second_derivative(x) >= -1e-9,
            "x={x}"
        );
    }
    // a shifted curve is the same curve translated
    let q = FiberForceLengthParams {
        strain_at_zero_force: 0.1,
        strain_at_one_norm_force: 0.8,
        ..Default::default()
    };
    let s = fiber_force_length_curve(&q);
    for x in linspace(0.9, 1.9, 101) {
        assert!((s.value(x + 0.1) - c.value(x)).abs() < 1e-12, "x={x}");
    }
}

#[test]
fn force_velocity_landmarks() {
    for fmax in [1.4, 1.8] {
        let p = ForceVelocityParams {
            max_eccentric_velocity_force_multiplier: fmax,
            ..Default::default()
        };
        let c = force_velocity_curve(&p);
        assert_eq!(c.domain(), (-1.0, 1.0));
        assert!(c.value(-1.0).abs() < 1e-15);
        assert!((c.value(0.0) - 1.0).abs() < 1e-14);
        assert!((c.derivative(0.0) - p.isometric_slope).abs() < 1e-10);
        assert!((c.value(1.0) - fmax).abs() < 1e-14);
        assert!((c.derivative(-0.9) - p.concentric_slope_near_vmax).abs() < 1e-12);
        assert!((c.derivative(0.9) - p.eccentric_slope_near_vmax).abs() < 1e-12);
        // monotone, and flat beyond vmax for zero slopes at vmax
        for v in linspace(-1.0, 1.0, 2001) {
            assert!(c.derivative(v) >= -1e-12, "v={v}");
        }
        assert_eq!(c.value(-1.5), 0.0);
        assert_eq!(c.value(1.5), fmax);
        // the inverse maps the landmarks back
        let inv = force_velocity_inverse_curve(&ForceVelocityParams::inverse_defaults());
        assert_eq!(inv.domain(), (0.0, 1.4));
        assert!((inv.value(1.0)).abs() < 1e-14);
        assert!((inv.value(0.0) + 1.0).abs() < 1e-14);
        assert!((inv.derivative(1.0) - 0.2).abs() < 1e-12);
        assert!((inv.derivative(-0.1) - 10.0).abs() < 1e-12);
    }
}

#[test]
fn curves_finite_across_valid_parameters() {
    // a sweep through OpenSim's valid ranges: no NaN or infinity anywhere
    for &e in &[0.01, 0.049, 0.2] {
        for &f_toe in &[0.1, 0.5, 0.9] {
            for &curv in &[0.0, 0.5, 1.0] {
                let t = tendon_force_length_curve(&TendonForceLengthParams {
                    strain_at_one_norm_force: e,
                    stiffness_at_one_norm_force: Some(2.0 / e),
                    norm_force_at_toe_end: Some(f_toe),
                    curviness: Some(curv),
                });
                check_finite(&t, "tendon");
                assert!((t.value(1.0 + e) - 1.0).abs() < 1e-12);
            }
        }
    }
    for &curv in &[0.0, 1.0] {
        for &slope_c in &[0.0, 0.1] {
            let p = ForceVelocityParams {
                concentric_slope_at_vmax: slope_c,
                eccentric_slope_at_vmax: 0.0,
                concentric_curviness: curv,
                eccentric_curviness: curv,
                ..Default::default()
            };
            check_finite(&force_velocity_curve(&p), "fv");
            // zero slope at vmax is outside the inverse's valid range, still finite
            check_finite(&force_velocity_inverse_curve(&p), "fv inverse");
        }
    }
    check_finite(
        &fiber_force_length_curve(&FiberForceLengthParams {
            strain_at_zero_force: -0.1,
            strain_at_one_norm_force: 0.3,
            stiffness_at_low_force: Some(0.5),
            stiffness_at_one_norm_force: Some(10.0),
            curviness: Some(0.0),
        }),
        "fiber",
    );
    check_finite(
        &active_force_length_curve(&ActiveForceLengthParams {
            shallow_ascending_slope: 0.0,
            minimum_value: 0.0,
            ..Default::default()
        }),
        "afl",
    );
}

fn check_finite(c: &QuinticBezierCurve, what: &str) {
    let (lo, hi) = test_range(c);
    for x in linspace(lo, hi, 500) {
        let (v, d, dd) = c.value_and_derivatives(x);
        let i = c.integral(x);
        assert!(
            v.is_finite() && d.is_finite() && dd.is_finite() && i.is_finite(),
            "{what} x={x}: {v} {d} {dd} {i}"
        );
    }
}

#[test]
fn by_name_covers_every_curve() {
    let c = MillardCurves::standalone_defaults();
    for name in CURVE_NAMES {
        assert!(c.by_name(name).is_some(), "{name}");
    }
    assert!(c.by_name("nope").is_none());
    assert_eq!(
        c.by_name("tendon_force_length").unwrap().domain(),
        c.tendon_force_length.domain()
    );
}
