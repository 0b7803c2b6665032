//! Parameter maps: a point equals `summarize` of the same scenario, bit for bit; x runs
//! fastest; a sweep is the one-axis map; bad axes are named errors; the range syntax.
#![cfg(not(target_arch = "wasm32"))]

use hillsim::map::{map, parse_range, Axis};
use hillsim::scenario::Scenario;

fn axis(key: &str, values: &[f64]) -> Axis {
    Axis { key: key.into(), values: values.to_vec() }
}

#[test]
fn a_map_point_is_the_summary_of_its_scenario() {
    let base = Scenario::preset("assignment-part2").unwrap();
    let (ks, masses) = ([300.0, 1000.0, 5000.0], [1.0, 5.0]);
    let m = map(&base, &axis("k_se", &ks), Some(&axis("mass", &masses))).unwrap();
    assert_eq!((m.nx, m.ny), (3, 2));
    for (j, &mass) in masses.iter().enumerate() {
        for (i, &k) in ks.iter().enumerate() {
            let s = hillsim::summarize(&base.with_number("k_se", k).unwrap().with_number("mass", mass).unwrap()).unwrap();
            let at = j * m.nx + i;
            assert_eq!(m.figures["power_amplification"][at].to_bits(), s.power_amplification.unwrap().to_bits());
            assert_eq!(m.figures["peak_muscle_power"][at].to_bits(), s.peak_muscle_power.to_bits());
            assert_eq!(m.figures["muscle_work"][at].to_bits(), s.muscle_work.to_bits());
            assert_eq!(m.figures["time_to_90_percent_force"][at].to_bits(), s.time_to_90_percent_force.unwrap().to_bits());
            assert_eq!(m.stop_reason[at], Some(s.stop_reason));
        }
    }
}

#[test]
fn a_sweep_is_the_one_axis_map() {
    let base = Scenario::preset("assignment-part2").unwrap();
    let values = [200.0, 800.0, 3000.0];
    let s = hillsim::sweep::sweep(&base, "k_se", &values).unwrap();
    let m = map(&base, &axis("k_se", &values), None).unwrap();
    assert_eq!(s.power_amplification, m.figures["power_amplification"]);
    assert_eq!(s.peak_mass_power, m.figures["peak_mass_power"]);
}

#[test]
fn tendon_stiffness_sets_either_model_and_combines_with_the_other_axis() {
    let millard = Scenario::preset("millard-suspended").unwrap();
    let (k0, f0) = (millard.tendon_stiffness(), millard.architecture().max_isometric_force);
    let (ks, f0s) = ([0.7 * k0, 1.4 * k0], [0.9 * f0, 1.2 * f0]);
    let m = map(&millard, &axis("tendon_stiffness", &ks), Some(&axis("f0", &f0s))).unwrap();
    for j in 0..2 {
        for i in 0..2 {
            let s = millard.with_number("f0", f0s[j]).unwrap().with_tendon_stiffness(ks[i]).unwrap();
            // the stiffness of the point's scenario is the axis value, whatever F0 is
            assert!((s.tendon_stiffness() / ks[i] - 1.0).abs() < 1e-12);
            let summary = hillsim::summarize(&s).unwrap();
            assert_eq!(m.figures["peak_tendon_force"][j * 2 + i].to_bits(), summary.peak_tendon_force.to_bits());
        }
    }
}

#[test]
fn bad_axes_are_named() {
    let base = Scenario::preset("assignment-part2").unwrap();
    let message = |x: Axis, y: Option<Axis>| map(&base, &x, y.as_ref()).unwrap_err().to_string();
    assert!(message(axis("k_se", &[]), None).contains("map.x.values"));
    // (a value no field takes is named by its field, as `--set k_se=NaN` names it)
    let nan = message(axis("k_se", &[f64::NAN]), None);
    assert!(nan.contains("model.k_se = NaN N/m") && nan.contains("(0, 1e9] N/m"), "{nan}");
    assert!(message(axis("tendon_stiffness", &[f64::INFINITY]), None).contains("map.x.values"));
    assert!(message(axis("k_se", &[1.0]), Some(axis("k_se", &[2.0]))).contains("map.y.key"));
    // a value the field refuses names the field and its range
    let refused = message(axis("k_se", &[500.0, -1.0]), None);
    assert!(refused.contains("k_se") && refused.contains("-1"), "{refused}");
    let unknown = message(axis("no_such_field", &[1.0]), None);
    assert!(unknown.contains("no_such_field"), "{unknown}");
    assert!(message(axis("k_se", &vec![1000.0; 600]), Some(axis("mass", &vec![1.0; 600]))).contains("at most 250000 points"));
}

#[test]
fn a_point_that_cannot_start_is_its_own_error() {
    let hanging = Scenario::preset("millard-suspended").unwrap();
    let m = map(&hanging, &axis("mass", &[1.0, 100.0]), None).unwrap();
    assert!(m.error[0].is_none() && m.error[1].as_deref().is_some_and(|e| e.contains("cannot hold")));
    assert!(m.figures["peak_tendon_force"][1].is_nan());
}

#[test]
fn ranges_parse_with_their_ends_exact() {
    assert_eq!(parse_range("--x", "1:3:3").unwrap(), vec![1.0, 2.0, 3.0]);
    let log = parse_range("--x", "100:10000:3:log").unwrap();
    assert_eq!((log[0], log[2]), (100.0, 10000.0));
    assert!((log[1] - 1000.0).abs() < 1e-9);
    assert_eq!(parse_range("--x", "5:9:1").unwrap(), vec![5.0]);
    // log values: within rounding of the geometric progression, over many decades
    let values = parse_range("--x", "1e-6:1e6:121:log").unwrap();
    for (i, v) in values.iter().enumerate() {
        let exact = 10f64.powf(-6.0 + 0.1 * i as f64);
        assert!((v / exact - 1.0).abs() < 1e-13, "{i}: {v} against {exact}");
    }
    for bad in ["1:2", "1:2:0", "1:2:x", "a:2:3", "0:10:5:log", "1:2:3:lin", "1:2:100001", "1:inf:3"] {
        let e = parse_range("--x", bad).unwrap_err().to_string();
        assert!(e.contains("--x") && e.contains(bad), "{bad}: {e}");
    }
}
