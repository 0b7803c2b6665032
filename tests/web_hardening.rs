//! Hardening of the JS API, run inside wasm: under Node (`wasm-pack test --node`) and in
//! headless Chrome (`WASM_BINDGEN_USE_BROWSER=1 wasm-pack test --headless --chrome`).
//!
//! - the bad-input table through `simulate`, `validateScenario` and `summarize`: JS NaN and
//!   ±Infinity (which the binding passes on as "NaN"/"Infinity"/"-Infinity"), wrong types,
//!   missing and unknown fields, absurd sizes, malformed and oversized JSON text, inputs that
//!   are not objects; each throws a JS `Error` whose message names the field, the value, the
//!   unit and the allowed range, and the module keeps working afterwards;
//! - the other entry points (`curveSamples`, `sweep`, `presetScenario`, `benchRepeat`) reject
//!   bad arguments the same way;
//! - determinism: the same scenario gives the same numbers twice, and the same numbers as the
//!   native build to 1e-12 relative (the `REFERENCE` table below, computed natively by
//!   tests/determinism.rs, which also re-checks it there).
#![cfg(target_arch = "wasm32")]

use hillsim::scenario::Scenario;
use hillsim::wasm;
use js_sys::{Array, Float64Array, Object, Reflect};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::*;

fn get(object: &JsValue, key: &str) -> JsValue {
    Reflect::get(object, &key.into()).unwrap_or(JsValue::UNDEFINED)
}

fn preset(name: &str) -> JsValue {
    wasm::preset_scenario(name).map_err(JsValue::from).expect("preset")
}

/// Set `path` (dotted) in a JS object, creating objects on the way.
fn set(object: &JsValue, path: &str, value: JsValue) {
    let parts: Vec<&str> = path.split('.').collect();
    let mut node = object.clone();
    for key in &parts[..parts.len() - 1] {
        let mut next = get(&node, key);
        if !next.is_object() {
            next = Object::new().into();
            Reflect::set(&node, &(*key).into(), &next).unwrap();
        }
        node = next;
    }
    Reflect::set(&node, &(*parts.last().unwrap()).into(), &value).unwrap();
}

fn delete(object: &JsValue, path: &str) {
    let parts: Vec<&str> = path.split('.').collect();
    let mut node = object.clone();
    for key in &parts[..parts.len() - 1] {
        node = get(&node, key);
    }
    Reflect::delete_property(&node.unchecked_into::<Object>(), &(*parts.last().unwrap()).into()).unwrap();
}

fn json(text: &str) -> JsValue {
    js_sys::JSON::parse(text).expect("test JSON")
}

/// A preset with changes: `(path, value)` to set, or `(path, undefined-marker)` to delete.
fn modified(name: &str, changes: Vec<(&str, Change)>) -> JsValue {
    let scenario = preset(name);
    for (path, change) in changes {
        match change {
            Change::Set(value) => set(&scenario, path, value),
            Change::Delete => delete(&scenario, path),
        }
    }
    scenario
}

enum Change {
    Set(JsValue),
    Delete,
}

fn to(value: impl Into<JsValue>) -> Change {
    Change::Set(value.into())
}

/// The message of the JS Error a call threw (panics if it returned).
fn thrown(result: Result<JsValue, JsValue>, what: &str) -> String {
    let error = match result {
        Ok(_) => panic!("{what}: accepted"),
        Err(e) => e,
    };
    let error: js_sys::Error = error.dyn_into().unwrap_or_else(|_| panic!("{what}: not a JS Error"));
    let message: String = error.message().into();
    assert!(!message.contains("panicked") && !message.contains("unreachable"), "{what}: {message}");
    message
}

fn check(message: &str, expect: &[&str], what: &str) {
    for part in expect {
        assert!(message.contains(part), "{what}: message lacks {part:?}: {message}");
    }
}

fn cases() -> Vec<(&'static str, JsValue, &'static [&'static str])> {
    let big_name = "x".repeat(1_000_100);
    let deep = json(&format!("{}1{}", "{\"a\":".repeat(20), "}".repeat(20)));
    let cyclic = preset("assignment-part1");
    set(&cyclic, "model.self", cyclic.clone());
    vec![
        // NaN and ±Infinity as JS numbers
        ("k_se NaN", modified("assignment-part1", vec![("model.k_se", to(f64::NAN))]), &["model.k_se = NaN N/m", "finite number in (0, 1e9] N/m"]),
        ("tau NaN", modified("assignment-part1", vec![("model.tau", to(f64::NAN))]), &["model.tau = NaN s", "[1e-5, 10] s"]),
        ("t_end Infinity", modified("assignment-part1", vec![("t_end", to(f64::INFINITY))]), &["t_end = Infinity s", "(0, 10000] s"]),
        ("mass -Infinity", modified("assignment-part2", vec![("system.mass", to(f64::NEG_INFINITY))]), &["system.mass = -Infinity kg", "[0.001, 100000] kg"]),
        ("dt NaN", modified("assignment-part1", vec![("integrator.dt", to(f64::NAN))]), &["integrator.dt = NaN s", "[1e-7, 1] s"]),
        ("tolerance Infinity", modified("millard-isometric", vec![("integrator.tolerance", to(f64::INFINITY))]), &["integrator.tolerance = Infinity", "[1e-13, 0.01]"]),
        ("initial activation NaN", modified("millard-isometric", vec![("model.initial_activation", to(f64::NAN))]), &["model.initial_activation = NaN", "[0, 1]"]),
        ("gravity Infinity", modified("millard-suspended", vec![("system.gravity", to(f64::INFINITY))]), &["system.gravity = Infinity m/s²", "[0, 100] m/s²"]),
        ("length NaN", modified("millard-isometric", vec![("system.musculotendon_length", to(f64::NAN))]), &["system.musculotendon_length = NaN m", "(0, 100] m"]),
        ("output_dt -Infinity", modified("millard-isometric", vec![("output_dt", to(f64::NEG_INFINITY))]), &["output_dt = -Infinity s", "(0, 10000] s"]),
        // zero or negative where positive is needed
        ("k_se zero", modified("assignment-part1", vec![("model.k_se", to(0.0))]), &["model.k_se = 0 N/m", "(0, 1e9] N/m"]),
        ("k_se negative", modified("assignment-part1", vec![("model.k_se", to(-5.0))]), &["model.k_se = -5 N/m", "(0, 1e9] N/m"]),
        ("F0 negative", modified("millard-isometric", vec![("model.max_isometric_force", to(-1.0))]), &["model.max_isometric_force = -1 N", "[0.001, 1e6] N"]),
        ("Lo zero", modified("assignment-part1", vec![("model.optimal_length", to(0.0))]), &["model.optimal_length = 0 m", "[0.0001, 10] m"]),
        ("mass zero", modified("assignment-part2", vec![("system.mass", to(0.0))]), &["system.mass = 0 kg", "[0.001, 100000] kg"]),
        ("t_end negative", modified("assignment-part1", vec![("t_end", to(-1.0))]), &["t_end = -1 s", "(0, 10000] s"]),
        ("dt zero", modified("assignment-part1", vec![("integrator.dt", to(0.0))]), &["integrator.dt = 0 s", "[1e-7, 1] s"]),
        ("output_dt zero", modified("assignment-part1", vec![("output_dt", to(0.0))]), &["output_dt = 0 s", "(0, 10000] s"]),
        ("gravity negative", modified("course-suspended", vec![("system.gravity", to(-9.81))]), &["system.gravity = -9.81 m/s²", "[0, 100] m/s²"]),
        ("tau_deact zero", modified("millard-isometric", vec![("model.tau_deact", to(0.0))]), &["model.tau_deact = 0 s", "[0.0001, 10] s"]),
        // out of range
        ("pennation 90°", modified("millard-isometric", vec![("model.pennation_angle_at_optimal", to(std::f64::consts::FRAC_PI_2))]), &["model.pennation_angle_at_optimal = 1.5707963267948966 rad", "[0, 1.4706289056333368) rad"]),
        ("pennation at maximum", modified("millard-isometric", vec![("model.pennation_angle_at_optimal", to(1.4706289056333368))]), &["[0, 1.4706289056333368) rad"]),
        ("activation 1.01", modified("millard-isometric", vec![("model.initial_activation", to(1.01))]), &["model.initial_activation = 1.01", "[0, 1]"]),
        ("excitation 1.5", modified("millard-isometric", vec![("model.excitation.value", to(1.5))]), &["model.excitation.value = 1.5", "[0, 1]"]),
        ("undamped at zero activation", modified("millard-isometric", vec![("model.fiber_damping", to(0.0)), ("model.minimum_activation", to(0.0)), ("model.initial_activation", to(0.0))]), &["model.minimum_activation = 0", "at least 0.01 when fiber_damping is 0"]),
        ("length below the fiber minimum", modified("millard-isometric", vec![("system.musculotendon_length", to(0.05))]), &["system.musculotendon_length = 0.05 m", "must be at least"]),
        // wrong types
        ("k_se a string", modified("assignment-part1", vec![("model.k_se", to("500"))]), &["model.k_se = \"500\" N/m", "not a string"]),
        ("force_state a string", modified("assignment-part1", vec![("model.force_state", to("true"))]), &["model.force_state = \"true\"", "true or false, not a string"]),
        ("rigid_tendon a number", modified("millard-isometric", vec![("model.rigid_tendon", to(1.0))]), &["model.rigid_tendon = 1", "true or false, not a number"]),
        ("t_end an array", modified("assignment-part1", vec![("t_end", Change::Set(Array::of1(&1.0.into()).into()))]), &["t_end = [1", "not an array"]),
        ("t_end an object", modified("assignment-part1", vec![("t_end", Change::Set(Object::new().into()))]), &["t_end = {}", "not an object"]),
        ("name a number", modified("assignment-part1", vec![("name", to(5.0))]), &["name = 5", "string of at most 200 characters"]),
        ("model a string", modified("assignment-part1", vec![("model", to("course"))]), &["model = \"course\"", "must be an object, not a string"]),
        ("system a boolean", modified("assignment-part1", vec![("system", to(true))]), &["system = true", "must be an object, not a boolean"]),
        ("model.type unknown", modified("assignment-part1", vec![("model.type", to("hill"))]), &["model.type = \"hill\"", "one of \"course\", \"millard\""]),
        ("system.type unknown", modified("assignment-part1", vec![("system.type", to("pendulum"))]), &["system.type = \"pendulum\"", "\"isometric\", \"mass\", \"suspended\""]),
        ("integrator unknown", modified("assignment-part1", vec![("integrator.method", to("leapfrog"))]), &["integrator.method = \"leapfrog\"", "\"euler\", \"rk4\", \"dopri45\""]),
        // missing fields (undefined and null count as absent)
        ("model deleted", modified("assignment-part1", vec![("model", Change::Delete)]), &["model is missing", "\"course\", \"millard\" or \"huxley\""]),
        ("model null", modified("assignment-part1", vec![("model", Change::Set(JsValue::NULL))]), &["model is missing"]),
        ("model undefined", modified("assignment-part1", vec![("model", Change::Set(JsValue::UNDEFINED))]), &["model is missing"]),
        ("model.type deleted", modified("assignment-part1", vec![("model.type", Change::Delete)]), &["model.type is missing", "\"course\", \"millard\""]),
        ("system deleted", modified("millard-isometric", vec![("system", Change::Delete)]), &["system is missing", "\"isometric\", \"mass\" or \"suspended\""]),
        ("system.type deleted", modified("millard-isometric", vec![("system.type", Change::Delete)]), &["system.type is missing"]),
        ("integrator.method deleted", modified("millard-isometric", vec![("integrator.method", Change::Delete)]), &["integrator.method is missing"]),
        // unknown fields
        ("unknown root field", modified("assignment-part1", vec![("bogus", to(1.0))]), &["bogus is not a known field", "allowed here: integrator, max_steps"]),
        ("misspelt model field", modified("assignment-part1", vec![("model.k_SE", to(500.0))]), &["model.k_SE is not a known field", "k_se"]),
        ("field of another system", modified("millard-suspended", vec![("system.musculotendon_length", to(0.3))]), &["system.musculotendon_length is not a known field", "allowed here: gravity, mass, type"]),
        // absurd sizes
        ("1e8 steps", modified("assignment-part1", vec![("integrator.dt", to(1e-7)), ("t_end", to(10.0))]), &["integrator.dt = 1e-7 s", "1e8 steps; at most 1e7"]),
        ("5e11 output rows", modified("millard-isometric", vec![("output_dt", to(1e-12))]), &["output_dt = 1e-12 s", "5e11 output rows; at most 1e6"]),
        ("output_dt between steps", modified("assignment-part1", vec![("output_dt", to(0.0015))]), &["output_dt = 0.0015 s", "whole multiple of integrator.dt = 0.001 s"]),
        ("1e7 rows of every step", modified("assignment-part1", vec![("integrator.dt", to(1e-7))]), &["integrator.dt = 1e-7 s", "1e7 output rows (one a step); at most 1e6", "a dt of at least 1e-6 s"]),
        ("t_end 1e5 s", modified("millard-isometric", vec![("t_end", to(1e5))]), &["t_end = 100000 s", "(0, 10000] s"]),
        ("max_steps 1e9", modified("assignment-part1", vec![("max_steps", to(1e9))]), &["max_steps = 1e9", "whole number in [1, 1e7]"]),
        // malformed and oversized JSON text
        ("empty text", JsValue::from(""), &["scenario is not valid JSON", "EOF"]),
        ("truncated text", JsValue::from("{\"model\": {\"type\": \"course\""), &["scenario is not valid JSON", "EOF while parsing an object"]),
        ("missing value", JsValue::from("{\"model\": }"), &["scenario is not valid JSON", "expected value"]),
        ("bare NaN in text", JsValue::from("{\"t_end\": NaN}"), &["scenario is not valid JSON"]),
        ("over 1 MB of text", JsValue::from(format!("{{\"name\": \"{big_name}\"}}")), &["scenario = 1000112 bytes is not allowed", "at most 1000000 bytes"]),
        // not objects
        ("a number", JsValue::from(5.0), &["scenario = 5", "must be an object, not a number"]),
        ("a boolean", JsValue::from(true), &["scenario = true", "must be an object, not a boolean"]),
        ("undefined", JsValue::UNDEFINED, &["scenario = null", "must be an object, not null"]),
        ("an array", Array::new().into(), &["scenario = []", "must be an object, not an array"]),
        ("JSON text of an array", JsValue::from("[1, 2]"), &["scenario = [1,2]", "must be an object, not an array"]),
        ("nested 20 deep", deep, &["nested too deeply"]),
        ("cyclic object", cyclic, &["nested too deeply"]),
        // infeasible at run time (simulate and summarize only)
        ("Millard cannot hold 100 kg", modified("millard-suspended", vec![("system.mass", to(100.0))]), &["the muscle cannot hold the 100 kg mass under g = 9.81 m/s²", "Use a lighter mass"]),
    ]
}

#[wasm_bindgen_test]
fn bad_input_table_throws_errors_naming_field_value_unit_and_range() {
    let cases = cases();
    assert!(cases.len() >= 40, "{} cases", cases.len());
    for (name, input, expect) in &cases {
        let message = thrown(wasm::simulate(input), name);
        check(&message, expect, name);
        // summarize reads the same way
        check(&thrown(wasm::summarize(input), name), expect, name);
        // validateScenario too, except where the problem only shows when running
        if !name.starts_with("Millard cannot hold") {
            check(&thrown(wasm::validate_scenario(input), name), expect, name);
        }
    }
    // and the module still works
    let run = wasm::simulate(&preset("assignment-part1")).map_err(JsValue::from).unwrap();
    assert_eq!(get(&run, "rows").as_f64(), Some(1001.0));
}

#[wasm_bindgen_test]
fn values_js_cannot_put_in_json_name_their_field() {
    // BigInt, functions and symbols: currently "scenario must be an object or a JSON string",
    // without the field (src/wasm.rs, js_to_json). FAILS until fixed. Fix: pass the dotted path
    // down js_to_json and return e.g. "model.k_se = 500n is not allowed: must be a finite number
    // in (0, 1e9] N/m, not a bigint" (or map BigInt through Number and let the validator judge).
    let cases: Vec<(&str, JsValue)> = vec![
        ("bigint", js_sys::BigInt::from(500u32).into()),
        ("function", js_sys::Function::new_no_args("return 500").into()),
        ("symbol", js_sys::Symbol::for_("k_se").into()),
    ];
    for (what, value) in cases {
        let scenario = modified("assignment-part1", vec![("model.k_se", Change::Set(value))]);
        let message = thrown(wasm::simulate(&scenario), what);
        check(&message, &["model.k_se"], what);
    }
}

#[wasm_bindgen_test]
fn other_entry_points_reject_bad_arguments() {
    let part2 = preset("assignment-part2");
    // sweep: a bad value names the field, a bad key is unknown, too many values are refused
    check(&thrown(wasm::sweep(&part2, "k_se", &[500.0, f64::NAN]), "sweep NaN"), &["model.k_se = NaN N/m", "(0, 1e9] N/m"], "sweep NaN");
    check(&thrown(wasm::sweep(&part2, "k_se", &[-1.0]), "sweep negative"), &["model.k_se = -1 N/m"], "sweep negative");
    check(&thrown(wasm::sweep(&part2, "bogus", &[1.0]), "sweep key"), &["bogus is not a known field"], "sweep key");
    check(&thrown(wasm::sweep(&part2, "model.k_se.x", &[1.0]), "sweep path"), &["cannot set model.k_se.x"], "sweep path");
    check(&thrown(wasm::sweep(&part2, "k_se", &vec![500.0; 10_001]), "sweep size"), &["sweep.values = 10001 values", "at most 10000"], "sweep size");
    check(&thrown(wasm::sweep(&JsValue::from(5.0), "k_se", &[1.0]), "sweep scenario"), &["must be an object"], "sweep scenario");
    // curves: unknown names for either model, bad scenarios
    check(&thrown(wasm::curve_samples(&part2, "force_velocity", &[0.0]), "course curve"), &["curve = \"force_velocity\"", "course_force_length"], "course curve");
    check(&thrown(wasm::curve_samples(&preset("millard-isometric"), "bogus", &[0.0]), "millard curve"), &["curve = \"bogus\"", "active_force_length"], "millard curve");
    check(&thrown(wasm::curve_samples(&JsValue::NULL, "active_force_length", &[0.0]), "curve null"), &["scenario = null"], "curve null");
    // non-finite sample points give values, not a trap
    let samples = wasm::curve_samples(&preset("millard-isometric"), "active_force_length", &[f64::NAN, f64::INFINITY, -1e308, 1e308]).map_err(JsValue::from).unwrap();
    assert_eq!(get(&samples, "value").dyn_into::<Float64Array>().unwrap().length(), 4);
    // presets and the bench hook
    check(&thrown(wasm::preset_scenario("nope"), "preset"), &["preset = \"nope\"", "must be one of assignment-part1"], "preset");
    let bench = wasm::bench_repeat(&JsValue::from("{"), 1);
    let message: String = JsValue::from(bench.unwrap_err()).dyn_into::<js_sys::Error>().unwrap().message().into();
    check(&message, &["scenario is not valid JSON"], "bench");
}

// ---- determinism -------------------------------------------------------------------------------

/// The scenario of a reference case, built as tests/determinism.rs builds it, handed to the JS
/// API as a JS object (JSON.parse of `to_json`, which reads Rust's shortest floats exactly).
fn reference_scenario(preset: &str, sets: &[&str]) -> JsValue {
    let scenario = Scenario::preset(preset).unwrap().with_overrides(sets).unwrap();
    json(&scenario.to_json())
}

fn column(run: &JsValue, name: &str) -> Vec<f64> {
    get(&get(run, "columns"), name).dyn_into::<Float64Array>().expect(name).to_vec()
}

/// `figures` of tests/determinism.rs, from the JS API's result.
fn figures(run: &JsValue) -> Vec<f64> {
    let s = get(run, "summary");
    let number = |key: &str| get(&s, key).as_f64().unwrap_or(-1.0);
    let rows = get(run, "rows").as_f64().unwrap() as usize;
    let mut out = vec![
        rows as f64,
        number("stop_time"),
        number("peak_tendon_force"),
        number("time_of_peak_force"),
        number("peak_muscle_power"),
        number("muscle_work"),
        number("min_muscle_length"),
        number("final_muscle_length"),
        number("final_tendon_force"),
        number("time_to_90_percent_force"),
    ];
    for name in ["tendon_force", "muscle_length", "muscle_work"] {
        let values = column(run, name);
        for k in 0..8 {
            out.push(values[k * (rows - 1) / 7]);
        }
    }
    out
}

#[wasm_bindgen_test]
fn same_scenario_same_numbers_twice() {
    for name in ["assignment-part2", "millard-suspended"] {
        let a = wasm::simulate(&preset(name)).map_err(JsValue::from).unwrap();
        let b = wasm::simulate(&preset(name)).map_err(JsValue::from).unwrap();
        let (a, b) = (get(&a, "data").dyn_into::<Float64Array>().unwrap().to_vec(), get(&b, "data").dyn_into::<Float64Array>().unwrap().to_vec());
        assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()) && a.len() == b.len(), "{name}");
    }
}

/// Figures that differ from the native table by more than `tolerance` (relative, with an
/// absolute floor of 1e-6·tolerance for values near zero).
fn differences_from_native(tolerance: f64) -> Vec<String> {
    let mut differences = Vec::new();
    for (preset, sets, reference) in REFERENCE {
        let run = wasm::simulate(&reference_scenario(preset, sets)).map_err(JsValue::from).unwrap();
        let ours = figures(&run);
        assert_eq!(ours.len(), reference.len(), "{preset} {sets:?}");
        for (i, (a, b)) in ours.iter().zip(reference.iter()).enumerate() {
            let relative = (a - b).abs() / a.abs().max(b.abs()).max(1e-6);
            if relative > tolerance {
                differences.push(format!("{preset} {sets:?} figure {i}: wasm {a:?}, native {b:?} (relative {relative:.1e})"));
            }
        }
    }
    differences
}

#[wasm_bindgen_test]
fn wasm_matches_the_native_reference_to_1e_12() {
    // Not 0: wasm's libm and the native one may round exp/ln in the last bit (the course
    // activation). The adaptive runs take the same steps on both: dopri45's step factor
    // error^(−1/5) is computed with basic IEEE operations only (src/integrate.rs, `step_factor`),
    // where a libm `powf` once made the steps differ by an ulp and velocity figures by ~1e-12.
    let differences = differences_from_native(1e-12);
    assert!(differences.is_empty(), "{}", differences.join("\n"));
}

// The native figures (tests/determinism.rs `figures`): rows, stop_time, peak_tendon_force,
// time_of_peak_force, peak_muscle_power, muscle_work, min_muscle_length, final_muscle_length,
// final_tendon_force, time_to_90_percent_force (−1 if none), then tendon_force, muscle_length
// and muscle_work at rows k·(rows − 1)/7 for k = 0..8. Generated, do not edit by hand.
// BEGIN NATIVE REFERENCE
const REFERENCE: &[(&str, &[&str], &[f64])] = &[
    ("assignment-part1", &[], &[1001.0, 1.0, 19.996431570151753, 1.0, 2.436960032134101, 0.39751113734990035, 0.1600071368596965, 0.1600071368596965, 19.996431570151753, 0.22190860968439735, 0.0, 15.853397478377385, 18.833181511674887, 19.64189576355596, 19.887571563809825, 19.96446152526875, 19.988742480812256, 19.996431570151753, 0.2, 0.16829320504324524, 0.16233363697665024, 0.1607162084728881, 0.16022485687238036, 0.16007107694946252, 0.1600225150383755, 0.1600071368596965, 0.0, 0.24906184105383766, 0.35234823313783553, 0.3834584509722229, 0.39316941538226385, 0.39623359083000537, 0.39720368823234015, 0.39751113734990035]),
    ("assignment-part1", &["k_se=10000", "method=rk4", "dt=0.0005"], &[2001.0, 1.0, 19.99999999999835, 0.652, 0.43692245780315814, 0.019999953268086932, 0.19800000000000018, 0.19800000000000018, 19.99999999999835, 0.05247812325999904, 0.0, 19.976607691591653, 19.999981626016293, 19.999999985579052, 19.999999999987526, 19.99999999999835, 19.99999999999835, 19.99999999999835, 0.2, 0.19800233923084085, 0.19800000183739838, 0.1980000000014421, 0.19800000000000126, 0.19800000000000018, 0.19800000000000018, 0.19800000000000018, 0.0, 0.019953196011059635, 0.019999916519923576, 0.019999953239034706, 0.01999995326785525, 0.019999953267936108, 0.01999995326801152, 0.019999953268086932]),
    ("assignment-part1", &["model.force_state=true", "t_end=0.3"], &[301.0, 0.3, 18.971371850029477, 0.3, 2.4369600321340963, 0.3575711822169159, 0.16205725629994108, 0.16205725629994108, 18.971371850029477, 0.17936392992040068, 1.3877787807814457e-14, 7.616491027380187, 12.570305425871192, 15.248060720678826, 16.841688108418033, 17.85302662666072, 18.52036852414714, 18.971371850029477, 0.2, 0.18476701794523967, 0.17485938914825766, 0.16950387855864238, 0.16631662378316397, 0.1642939467466786, 0.16295926295170576, 0.16205725629994108, 0.0, 0.05653156617908249, 0.15594152498254843, 0.23026121657876608, 0.2813401274760557, 0.3164040755165773, 0.34066707055538853, 0.3575711822169159]),
    ("assignment-part2", &[], &[301.0, 0.3, 12.067724284737125, 0.115, 2.4762340563259593, 0.5980769851635421, 0.11998641733222432, 0.11998641733222432, 2.094734989108851, 0.07457512742956848, 0.0, 7.479156564842382, 11.432211504550455, 11.980353839675661, 10.692342587131378, 8.26330349035459, 5.452366275307277, 2.094734989108851, 0.2, 0.18467978271183816, 0.17386445654961752, 0.16575316261702455, 0.15693483034025393, 0.14646681649494997, 0.13369069793613508, 0.11998641733222432, 0.0, 0.05659785785313147, 0.16058910150827319, 0.2571423743131054, 0.35805621664492926, 0.4577105680860529, 0.5459832816775396, 0.5980769851635421]),
    ("assignment-part2", &["k_se=2000", "mass=2.5", "tau=0.01"], &[217.0, 0.216, 13.159755329028243, 0.043000000000000003, 3.0557235421777436, 0.4758378019999446, 0.1194949918015636, 0.1194949918015636, 0.2651738894952904, 0.027780045337075215, 0.0, 12.236339116857565, 11.99718863274285, 8.74718772164307, 6.864349398953196, 5.443861252835413, 3.324318980863439, 0.2651738894952904, 0.2, 0.1931036532627389, 0.18830054360989898, 0.1804425982221315, 0.16845451510592158, 0.153556421958801, 0.13691814147319026, 0.1194949918015636, 0.0, 0.0439328529767706, 0.10528306186958196, 0.18542189421943797, 0.2775721888138427, 0.37049776724726297, 0.4440782637137481, 0.4758378019999446]),
    ("course-suspended", &[], &[1001.0, 1.0, 16.926616771303305, 0.105, 2.907145464680033, 0.6354402924547442, 0.12255588908012642, 0.12464840376470541, 9.756491576284006, 0.07453915172257551, 0.0, 14.869644873123852, 7.486231406381632, 8.686379690167682, 10.62365601748054, 9.363762639213888, 10.002570553397733, 9.756491576284006, 0.2, 0.17782303790074014, 0.13956409642902307, 0.12262238107050397, 0.12521380087381748, 0.12437261887600384, 0.12441387101759793, 0.12464840376470541, 0.0, 0.18506421124877356, 0.532107651072709, 0.6577085577608842, 0.6305805662900101, 0.6383679777244605, 0.6378043605234718, 0.6354402924547442]),
    ("course-suspended", &["mass=5"], &[1001.0, 1.0, 78.33661054724277, 0.314, 2.042521392594122, -15.507954611447165, 0.18450373196094588, 0.4760748790497497, 72.21055930072073, 0.2417632303314701, 0.0, 41.27833993754876, 77.02406475372261, 60.6270586400339, 22.8606392816115, 30.802190259271526, 68.36473948386146, 72.21055930072073, 0.2, 0.191757080674475, 0.22848427639486768, 0.27498961497529134, 0.3241780261604279, 0.37072627078365783, 0.4224607926750185, 0.4760748790497497, 0.0, -0.1489025359724736, -2.4818389885499723, -5.888671531557101, -7.874561311611291, -8.910462080233245, -11.495729007260337, -15.507954611447165]),
    ("millard-isometric", &[], &[1001.0, 0.5, 19.995531444969906, 0.5, 1.2162097390652438, 0.03957053859424941, 0.1951007962152599, 0.1951007962152599, 19.995531444969906, 0.04325110039996384, 0.19999999733681295, 19.501083911648315, 19.981654720177346, 19.995141747030466, 19.9955204806579, 19.99553113667375, 19.995531436532097, 19.995531444969906, 0.1997678790110199, 0.19518889777574264, 0.19510326879531384, 0.19510086565234727, 0.19510079816890094, 0.19510079627019267, 0.19510079621676335, 0.1951007962152599, 0.0, 0.0378306808870398, 0.039521115127159126, 0.039569150175852275, 0.03957049953016845, 0.039570537495839435, 0.039570538564186686, 0.03957053859424941]),
    ("millard-isometric", &["fiber_damping=0", "t_end=0.2"], &[401.0, 0.2, 19.994760311302542, 0.2, 1.2082901551108036, 0.039567715702161325, 0.1951009336172588, 0.1951009336172588, 19.994760311302542, 0.04292330699684804, 0.19999999733681295, 15.895191603235086, 19.016172824791443, 19.75968542901226, 19.938773161306187, 19.98187699610261, 19.99224630584233, 19.994760311302542, 0.1997678790110199, 0.19583140222342355, 0.19527530011485533, 0.19514281968719416, 0.19511090950943996, 0.19510322918978534, 0.19510138156732262, 0.1951009336172588, 0.0, 0.026459471734347994, 0.03616661418005643, 0.03873513629179629, 0.039368529201634465, 0.03952183102535936, 0.039558759605462394, 0.039567715702161325]),
    ("millard-isometric", &["rigid_tendon=true", "pennation=0.3", "t_end=0.2"], &[401.0, 0.2, 19.23874991992172, 0.2, -0.0, 0.0, 0.20855044402207928, 0.20855044402207928, 19.23874991992172, 0.03268480548694156, 0.2883045005819377, 16.857851705504437, 18.70644937597138, 19.113062785953293, 19.20894554535391, 19.23189899106372, 19.23741337732371, 19.23874991992172, 0.20855044402207928, 0.20855044402207928, 0.20855044402207928, 0.20855044402207928, 0.20855044402207928, 0.20855044402207928, 0.20855044402207928, 0.20855044402207928, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
    ("millard-suspended", &[], &[1001.0, 0.5, 21.690144033468055, 0.036000000000000004, 2.022368622877927, 0.4471787650699885, 0.3143562126026679, 0.3158166944511798, 19.412906366880378, 0.01836317311175631, 19.61999999999994, 21.366731472654923, 20.05400814791443, 18.8675667488977, 18.402061584837945, 18.610685608699868, 19.03862185169659, 19.412906366880378, 0.33857680589837985, 0.3361757901645261, 0.3301557966066159, 0.322973635612985, 0.3174249847551089, 0.314720652750123, 0.31451381827763764, 0.3158166944511798, 0.0, 0.05142012351163082, 0.175938200347707, 0.3154452892239875, 0.41855645071258835, 0.4684503733149988, 0.4722701664513703, 0.4471787650699885]),
    ("millard-suspended", &["fiber_damping=0", "t_end=0.2"], &[401.0, 0.2, 21.809309580998175, 0.036000000000000004, 2.1297334733329016, 0.3063983491219, 0.32352667488400216, 0.32352667488400216, 18.992299220815898, 0.018294507573477458, 19.61999999999994, 21.77838363621469, 21.661600349118423, 21.213827440048497, 20.654570778921272, 20.062422996751703, 19.493935075042344, 18.992299220815898, 0.3385715347488541, 0.33791579857719517, 0.3368376941287176, 0.33499959976452826, 0.33253767750248936, 0.32966253298621834, 0.32660268025209815, 0.32352667488400216, 0.0, 0.013814266728304464, 0.037273588406658446, 0.07667767923181357, 0.12820477698906727, 0.18672448977583403, 0.2472265794612249, 0.3063983491219]),
    ("millard-suspended", &["rigid_tendon=true", "t_end=0.2"], &[401.0, 0.2, 21.73673400440183, 0.034, 2.092403473586971, 0.2956086744387703, 0.3240175937367302, 0.3240175937367302, 18.987747683861546, 0.016869534742384784, 19.620000000000005, 21.71969681561718, 21.56903004817071, 21.120734109624514, 20.570971559049994, 19.995915266501953, 19.453558985315087, 18.987747683861546, 0.3385768058983799, 0.3383015379547806, 0.33721847647310343, 0.33535302365770314, 0.3328813873590224, 0.33002437466502077, 0.3270135770044764, 0.3240175937367302, 0.0, 0.005933489199266272, 0.02941050350718523, 0.06922617717310779, 0.12073834255521143, 0.1786743060830978, 0.23804467777455993, 0.2956086744387703]),
];
// END NATIVE REFERENCE
