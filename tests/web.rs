//! The JS API, run inside wasm: under Node (`wasm-pack test --node`) and in headless Chrome
//! (`WASM_BINDGEN_USE_BROWSER=1 wasm-pack test --headless --chrome`).
#![cfg(target_arch = "wasm32")]

use hillsim::wasm;
use js_sys::{Float64Array, Reflect};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::*;

fn get(object: &JsValue, key: &str) -> JsValue {
    Reflect::get(object, &key.into()).expect(key)
}

fn column(run: &JsValue, name: &str) -> Vec<f64> {
    get(&get(run, "columns"), name).dyn_into::<Float64Array>().expect(name).to_vec()
}

fn preset(name: &str) -> JsValue {
    wasm::preset_scenario(name).map_err(JsValue::from).expect("preset")
}

fn set(object: &JsValue, path: &[&str], value: JsValue) {
    let mut node = object.clone();
    for key in &path[..path.len() - 1] {
        node = get(&node, key);
    }
    Reflect::set(&node, &(*path.last().unwrap()).into(), &value).unwrap();
}

#[wasm_bindgen_test]
fn part1_settles_at_the_force_length_balance() {
    // K = 500 N/m: K·(Lo − Lm) = F0·fL(Lm) at Lm = 0.8 Lo (see tests/course_model.rs)
    let run = wasm::simulate(&preset("assignment-part1")).map_err(JsValue::from).unwrap();
    let length = column(&run, "norm_muscle_length");
    assert_eq!(length.len(), 1001);
    assert!((length[1000] - 0.8).abs() < 1e-4);
    let (muscle, tendon) = (column(&run, "muscle_force"), column(&run, "tendon_force"));
    assert_eq!(muscle, tendon);
    let summary = get(&run, "summary");
    assert_eq!(get(&summary, "stop_reason").as_string().unwrap(), "time_limit");
}

#[wasm_bindgen_test]
fn columns_are_views_of_one_buffer() {
    let run = wasm::simulate(&preset("assignment-part2")).map_err(JsValue::from).unwrap();
    let data = get(&run, "data").dyn_into::<Float64Array>().unwrap();
    let time = get(&get(&run, "columns"), "time").dyn_into::<Float64Array>().unwrap();
    assert_eq!(time.buffer(), data.buffer());
    let rows = get(&run, "rows").as_f64().unwrap() as u32;
    let names = js_sys::Array::from(&get(&run, "names"));
    assert_eq!(data.length(), rows * names.length());
    assert_eq!(get(&get(&run, "summary"), "stop_reason").as_string().unwrap(), "min_muscle_length");
}

#[wasm_bindgen_test]
fn scenario_as_json_text_gives_the_same_run() {
    let scenario = preset("assignment-part2");
    let text = js_sys::JSON::stringify(&scenario).unwrap();
    let from_object = column(&wasm::simulate(&scenario).map_err(JsValue::from).unwrap(), "mass_velocity");
    let from_text = column(&wasm::simulate(&text.into()).map_err(JsValue::from).unwrap(), "mass_velocity");
    assert_eq!(from_object, from_text);
}

#[wasm_bindgen_test]
fn invalid_input_throws_an_error_naming_field_value_unit_and_range() {
    let cases: [(&[&str], JsValue, &str); 4] = [
        (&["model", "k_se"], JsValue::from(-5.0), "model.k_se = -5"),
        (&["model", "tau"], JsValue::from(f64::NAN), "model.tau = NaN"),
        (&["system", "mass"], JsValue::from("heavy"), "system.mass = \"heavy\""),
        (&["t_end"], JsValue::from(f64::INFINITY), "t_end = Infinity"),
    ];
    for (path, value, expected) in cases {
        let scenario = preset("assignment-part2");
        set(&scenario, path, value);
        let error = JsValue::from(wasm::simulate(&scenario).unwrap_err());
        let error: js_sys::Error = error.dyn_into().expect("a JS Error");
        let message: String = error.message().into();
        assert!(message.starts_with(expected), "{message}");
        assert!(message.contains("must be"), "{message}");
    }
}

#[wasm_bindgen_test]
fn millard_isometric_matches_opensim_steady_force() {
    // OpenSim 4.6 tight run: steady tendon force 19.995531 N; 90 % of the rise from its 0.2 N
    // start, interpolated on its 0.5 ms samples, at 43.25 ms (β = 0.1)
    let run = wasm::simulate(&preset("millard-isometric")).map_err(JsValue::from).unwrap();
    let force = column(&run, "tendon_force");
    assert!((force.last().unwrap() - 19.995531444973146).abs() < 2e-3);
    let t90 = get(&get(&run, "summary"), "time_to_90_percent_force").as_f64().unwrap();
    assert!((t90 - 0.04325).abs() < 1e-4, "t90 = {t90}");
}

#[wasm_bindgen_test]
fn sweep_over_stiffness_returns_one_figure_per_value() {
    let values = [500.0, 2000.0, 10000.0];
    let result = wasm::sweep(&preset("assignment-part2"), "k_se", &values).map_err(JsValue::from).unwrap();
    let amplification = get(&result, "power_amplification").dyn_into::<Float64Array>().unwrap().to_vec();
    assert_eq!(amplification.len(), 3);
    assert!(amplification[0] > amplification[2], "{amplification:?}");
}

/// `{ x: { key, values }, y: { key, values } }` as JS builds it.
fn axes(x: (&str, &[f64]), y: (&str, &[f64])) -> JsValue {
    let out = js_sys::Object::new();
    for (name, (key, values)) in [("x", x), ("y", y)] {
        let axis = js_sys::Object::new();
        Reflect::set(&axis, &"key".into(), &key.into()).unwrap();
        Reflect::set(&axis, &"values".into(), &js_sys::Array::from_iter(values.iter().map(|&v| JsValue::from(v)))).unwrap();
        Reflect::set(&out, &name.into(), &axis).unwrap();
    }
    out.into()
}

#[wasm_bindgen_test]
fn a_map_point_is_the_summary_of_its_scenario() {
    let (ks, masses) = ([400.0, 3000.0], [1.0, 5.0, 20.0]);
    let base = preset("assignment-part2");
    let map = wasm::map(&base, &axes(("k_se", &ks), ("mass", &masses))).map_err(JsValue::from).unwrap();
    assert_eq!((get(&map, "nx").as_f64(), get(&map, "ny").as_f64()), (Some(2.0), Some(3.0)));
    let amplification = get(&get(&map, "figures"), "power_amplification").dyn_into::<Float64Array>().unwrap().to_vec();
    for (j, &m) in masses.iter().enumerate() {
        for (i, &k) in ks.iter().enumerate() {
            let s = preset("assignment-part2");
            set(&s, &["model", "k_se"], k.into());
            set(&s, &["system", "mass"], m.into());
            let summary = wasm::summarize(&s).map_err(JsValue::from).unwrap();
            assert_eq!(amplification[j * 2 + i].to_bits(), get(&summary, "power_amplification").as_f64().unwrap().to_bits());
        }
    }
    // bad axes name their part
    let error = wasm::map(&base, &axes(("k_se", &[]), ("mass", &[1.0]))).unwrap_err();
    assert_eq!(get(&error, "field").as_string().unwrap(), "map.x.values");
    // (a value no field takes is named by its field, as `--set k_se=NaN` names it)
    let error = wasm::map(&base, &axes(("k_se", &[f64::NAN]), ("mass", &[1.0]))).unwrap_err();
    assert_eq!(get(&error, "field").as_string().unwrap(), "model.k_se");
    let error = wasm::map(&base, &axes(("k_se", &[500.0]), ("k_se", &[1.0]))).unwrap_err();
    assert_eq!(get(&error, "field").as_string().unwrap(), "map.y.key");
    let error = wasm::map(&base, &axes(("k_se", &[-500.0]), ("mass", &[1.0]))).unwrap_err();
    assert_eq!(get(&error, "field").as_string().unwrap(), "model.k_se");
    // the axis values are the CLI's
    let values = wasm::map_axis(100.0, 100000.0, 40, true).map_err(JsValue::from).unwrap().to_vec();
    assert_eq!(values, hillsim::map::axis_values(100.0, 100000.0, 40, true).unwrap());
}

#[wasm_bindgen_test]
fn errors_and_warnings_are_typed() {
    // a field error carries its parts, so that the page never parses the message
    let scenario = preset("assignment-part1");
    set(&scenario, &["model", "k_se"], JsValue::from(-5.0));
    let error = wasm::simulate(&scenario).unwrap_err();
    assert_eq!(get(&error, "kind").as_string().unwrap(), "invalid_field");
    assert_eq!(get(&error, "field").as_string().unwrap(), "model.k_se");
    assert_eq!(get(&error, "value").as_string().unwrap(), "-5");
    assert_eq!(get(&error, "unit").as_string().unwrap(), "N/m");
    assert!(get(&error, "allowed").as_string().unwrap().contains("(0, 1e9]"));
    // a warning has a stable code beside its message
    let stiff = preset("assignment-part1");
    set(&stiff, &["model", "k_se"], JsValue::from(50000.0));
    let summary = get(&wasm::simulate(&stiff).unwrap(), "summary");
    let warning = js_sys::Array::from(&get(&summary, "warnings")).get(0);
    assert_eq!(get(&warning, "code").as_string().unwrap(), "unstable");
    assert!(get(&warning, "message").as_string().unwrap().contains("unstable"));
}

#[wasm_bindgen_test]
fn the_schema_describes_every_field_with_its_default_and_range() {
    let info = wasm::schema_info().unwrap();
    let models = js_sys::Array::from(&get(&info, "models"));
    let course = models.iter().find(|m| get(m, "name").as_string().unwrap() == "course").unwrap();
    let fields = js_sys::Array::from(&get(&course, "fields"));
    let k_se = fields.iter().find(|f| get(f, "path").as_string().unwrap() == "model.k_se").unwrap();
    assert_eq!(get(&k_se, "default").as_f64().unwrap(), 500.0);
    assert_eq!(get(&k_se, "unit").as_string().unwrap(), "N/m");
    let range = get(&k_se, "range");
    assert_eq!(get(&range, "max").as_f64().unwrap(), 1e9);
    assert!(!get(&range, "min_inclusive").as_bool().unwrap());
    // the hinge is among the systems, with its presets
    let systems = js_sys::Array::from(&get(&info, "systems"));
    assert!(systems.iter().any(|s| get(&s, "name").as_string().unwrap() == "hinge"));
    let presets = js_sys::Array::from(&get(&info, "presets"));
    for name in ["elbow-flexion", "course-elbow", "throw"] {
        assert!(presets.iter().any(|p| get(&p, "name").as_string().unwrap() == name), "{name}");
    }
}

#[wasm_bindgen_test]
fn the_throw_reports_its_release_in_the_summary() {
    let summary = get(&wasm::simulate(&preset("throw")).unwrap(), "summary");
    let range = get(&summary, "release_range").as_f64().unwrap();
    assert!(range > 2.0, "{range}");
    assert_eq!(get(&summary, "stop_reason").as_string().unwrap(), "time_limit");
}
