//! The bad-input table: invalid scenarios through the library, the CLI (a file, stdin and
//! `--set`) and, in `tests/web_hardening.rs`, the JS API. Every one is rejected with a message
//! naming the field, the value, the unit (where it has one) and the allowed range; the CLI
//! prints `error: <message>`, exits with status 2 and never panics.
//!
//! Each case lists the parts its message must contain. `CASES` is the table; `case_count`
//! checks its size (the README's reliability section quotes it).
#![cfg(not(target_arch = "wasm32"))]

use hillsim::scenario::Scenario;
use std::io::Write;
use std::process::{Command, Stdio};

/// How a bad scenario is given.
#[derive(Clone, Debug)]
enum Input {
    /// JSON text: through `Scenario::from_json` + `simulate`, and `hillsim run FILE`.
    Json(String),
    /// `--set` overrides on a preset: through `with_overrides` + `simulate`, and `hillsim run PRESET --set ...`.
    Set(&'static str, &'static [&'static str]),
}

struct Case {
    name: &'static str,
    input: Input,
    /// Substrings the message must contain: field, value, unit, range.
    expect: &'static [&'static str],
}

fn json(text: &str) -> Input {
    Input::Json(text.to_string())
}

/// A minimal valid course scenario with `patch` merged into it (JSON pointer style, by value).
fn course_with(patch: serde_json::Value) -> Input {
    let mut base = serde_json::json!({"model": {"type": "course"}, "system": {"type": "isometric"}});
    merge(&mut base, patch);
    Input::Json(base.to_string())
}

fn millard_with(patch: serde_json::Value) -> Input {
    let mut base = serde_json::json!({"model": {"type": "millard"}, "system": {"type": "isometric"}});
    merge(&mut base, patch);
    Input::Json(base.to_string())
}

fn merge(base: &mut serde_json::Value, patch: serde_json::Value) {
    match (base, patch) {
        (serde_json::Value::Object(b), serde_json::Value::Object(p)) => {
            for (k, v) in p {
                match b.get_mut(&k) {
                    Some(existing) if existing.is_object() && v.is_object() => merge(existing, v),
                    _ => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (b, p) => *b = p,
    }
}

fn cases() -> Vec<Case> {
    use serde_json::json as j;
    let mut c = vec![
        // ---- NaN and ±Infinity (JSON cannot hold them: --set and the strings "NaN"/"Infinity") ----
        Case { name: "tau NaN", input: Input::Set("assignment-part1", &["tau=NaN"]), expect: &["model.tau = NaN s", "finite number in [1e-5, 10] s"] },
        Case { name: "k_se Infinity", input: Input::Set("assignment-part1", &["k_se=Infinity"]), expect: &["model.k_se = Infinity N/m", "finite number in (0, 1e9] N/m"] },
        Case { name: "t_end -Infinity", input: Input::Set("assignment-part1", &["t_end=-Infinity"]), expect: &["t_end = -Infinity s", "(0, 10000] s"] },
        Case { name: "dt inf", input: Input::Set("assignment-part1", &["dt=inf"]), expect: &["integrator.dt = inf s", "[1e-7, 1] s"] },
        Case { name: "mass NaN (JSON string)", input: course_with(j!({"system": {"type": "mass", "mass": "NaN"}})), expect: &["system.mass = NaN kg", "[0.001, 100000] kg"] },
        Case { name: "initial activation Infinity", input: millard_with(j!({"model": {"initial_activation": "Infinity"}})), expect: &["model.initial_activation = Infinity", "[0, 1]"] },
        Case { name: "gravity -Infinity", input: Input::Set("millard-suspended", &["gravity=-Infinity"]), expect: &["system.gravity = -Infinity m/s²", "[0, 100] m/s²"] },
        Case { name: "tolerance nan", input: Input::Set("millard-isometric", &["tolerance=nan"]), expect: &["integrator.tolerance = nan", "[1e-13, 0.01]"] },
        // ---- zero or negative where a positive value is needed ----
        Case { name: "k_se zero", input: Input::Set("assignment-part1", &["k_se=0"]), expect: &["model.k_se = 0 N/m", "(0, 1e9] N/m"] },
        Case { name: "k_se negative", input: Input::Set("assignment-part2", &["k_se=-500"]), expect: &["model.k_se = -500 N/m", "(0, 1e9] N/m"] },
        Case { name: "F0 negative", input: Input::Set("assignment-part1", &["f0=-20"]), expect: &["model.max_isometric_force = -20 N", "[0.001, 1e6] N"] },
        Case { name: "Lo zero (course)", input: Input::Set("assignment-part1", &["lo=0"]), expect: &["model.optimal_length = 0 m", "[0.0001, 10] m"] },
        Case { name: "Lo negative (Millard)", input: Input::Set("millard-isometric", &["lo=-0.1"]), expect: &["model.optimal_fiber_length = -0.1 m", "[0.0001, 10] m"] },
        Case { name: "mass zero", input: Input::Set("assignment-part2", &["mass=0"]), expect: &["system.mass = 0 kg", "[0.001, 100000] kg"] },
        Case { name: "dt zero", input: Input::Set("assignment-part1", &["dt=0"]), expect: &["integrator.dt = 0 s", "[1e-7, 1] s"] },
        Case { name: "dt negative", input: Input::Set("assignment-part1", &["dt=-0.001"]), expect: &["integrator.dt = -0.001 s", "[1e-7, 1] s"] },
        Case { name: "t_end zero", input: Input::Set("assignment-part1", &["t_end=0"]), expect: &["t_end = 0 s", "(0, 10000] s"] },
        Case { name: "output_dt zero", input: Input::Set("assignment-part1", &["output_dt=0"]), expect: &["output_dt = 0 s", "(0, 10000] s"] },
        Case { name: "tolerance zero", input: Input::Set("millard-isometric", &["tolerance=0"]), expect: &["integrator.tolerance = 0", "[1e-13, 0.01]"] },
        Case { name: "tau_act zero", input: Input::Set("millard-isometric", &["tau_act=0"]), expect: &["model.tau_act = 0 s", "[0.0001, 10] s"] },
        Case { name: "hill_a negative", input: Input::Set("assignment-part1", &["hill_a=-0.25"]), expect: &["model.hill_a = -0.25 × F0max", "[0.001, 10] × F0max"] },
        Case { name: "Millard slack zero", input: millard_with(j!({"model": {"tendon_slack_length": 0}})), expect: &["model.tendon_slack_length = 0 m", "[0.0001, 10] m"] },
        Case { name: "gravity negative", input: Input::Set("course-suspended", &["gravity=-9.81"]), expect: &["system.gravity = -9.81 m/s²", "[0, 100] m/s²"] },
        Case { name: "length negative", input: course_with(j!({"system": {"musculotendon_length": -0.3}})), expect: &["system.musculotendon_length = -0.3 m", "(0, 100] m"] },
        Case { name: "max_steps zero", input: Input::Set("assignment-part1", &["max_steps=0"]), expect: &["max_steps = 0", "whole number in [1, 1e7]"] },
        Case { name: "vmax zero", input: millard_with(j!({"model": {"max_contraction_velocity": 0}})), expect: &["model.max_contraction_velocity = 0 optimal lengths/s", "[0.1, 1000] optimal lengths/s"] },
        Case { name: "pulse period zero", input: millard_with(j!({"model": {"excitation": {"type": "pulse_train", "period": 0}}})), expect: &["model.excitation.period = 0 s", "[0.001, 10000] s"] },
        // ---- out of range ----
        Case { name: "pennation 90°", input: Input::Set("millard-isometric", &["pennation=1.5707963267948966"]), expect: &["model.pennation_angle_at_optimal = 1.5707963267948966 rad", "[0, 1.4706289056333368) rad"] },
        Case { name: "pennation at its maximum", input: Input::Set("millard-isometric", &["pennation=1.4706289056333368"]), expect: &["model.pennation_angle_at_optimal = 1.4706289056333368 rad", "[0, 1.4706289056333368) rad"] },
        Case { name: "pennation negative", input: Input::Set("millard-isometric", &["pennation=-0.1"]), expect: &["model.pennation_angle_at_optimal = -0.1 rad", "[0, 1.4706289056333368) rad"] },
        Case { name: "activation above 1", input: Input::Set("millard-isometric", &["initial_activation=1.5"]), expect: &["model.initial_activation = 1.5", "[0, 1]"] },
        Case { name: "excitation above 1", input: millard_with(j!({"model": {"excitation": {"type": "step", "value": 2}}})), expect: &["model.excitation.value = 2", "[0, 1]"] },
        Case { name: "minimum activation 1", input: millard_with(j!({"model": {"minimum_activation": 1}})), expect: &["model.minimum_activation = 1", "[0, 1)"] },
        Case { name: "undamped at zero activation", input: millard_with(j!({"model": {"fiber_damping": 0, "minimum_activation": 0, "initial_activation": 0}})), expect: &["model.minimum_activation = 0", "at least 0.01 when fiber_damping is 0"] },
        Case { name: "initial below minimum activation", input: millard_with(j!({"model": {"minimum_activation": 0.05, "initial_activation": 0.01}})), expect: &["model.initial_activation = 0.01", "[minimum_activation = 0.05, 1]"] },
        Case { name: "stop length 10 Lo", input: Input::Set("assignment-part1", &["stop_norm_muscle_length=10"]), expect: &["stop_norm_muscle_length = 10 × optimal length", "[0, 10) × optimal length"] },
        Case { name: "tau too long", input: Input::Set("assignment-part1", &["tau=100"]), expect: &["model.tau = 100 s", "[1e-5, 10] s"] },
        Case { name: "Millard length below the fiber's minimum", input: millard_with(j!({"system": {"musculotendon_length": 0.01}})), expect: &["system.musculotendon_length = 0.01 m", "must be at least", " m for this muscle"] },
        Case { name: "rigid tendon too short", input: millard_with(j!({"model": {"rigid_tendon": true}, "system": {"musculotendon_length": 0.2}})), expect: &["system.musculotendon_length = 0.2 m", "must exceed tendon_slack_length + minimum fiber length", "for a rigid tendon"] },
        Case { name: "ramp backwards", input: millard_with(j!({"model": {"excitation": {"type": "ramp", "t_start": 0.2, "t_stop": 0.1}}})), expect: &["model.excitation.t_stop = 0.1 s", "greater than t_start = 0.2 s"] },
        Case { name: "pulse wider than period", input: millard_with(j!({"model": {"excitation": {"type": "pulse_train", "period": 0.1, "width": 0.2}}})), expect: &["model.excitation.width = 0.2 s", "less than period = 0.1 s"] },
        Case { name: "tendon strain 2", input: millard_with(j!({"model": {"tendon_strain_at_one_norm_force": 2}})), expect: &["model.tendon_strain_at_one_norm_force = 2", "[0.001, 1]"] },
        Case { name: "eccentric multiplier 1", input: millard_with(j!({"model": {"max_eccentric_force_multiplier": 1}})), expect: &["model.max_eccentric_force_multiplier = 1", "[1.05, 3]"] },
        Case { name: "mass 1e6 kg", input: Input::Set("assignment-part2", &["mass=1e6"]), expect: &["system.mass = 1e6 kg", "[0.001, 100000] kg"] },
        Case { name: "F0 above 1e6", input: Input::Set("millard-isometric", &["f0=2e6"]), expect: &["model.max_isometric_force = 2e6 N", "[0.001, 1e6] N"] },
        // ---- wrong types ----
        Case { name: "k_se a string", input: course_with(j!({"model": {"k_se": "stiff"}})), expect: &["model.k_se = \"stiff\" N/m", "finite number in (0, 1e9] N/m, not a string"] },
        Case { name: "k_se a numeric string", input: course_with(j!({"model": {"k_se": "500"}})), expect: &["model.k_se = \"500\" N/m", "not a string"] },
        Case { name: "force_state a number", input: course_with(j!({"model": {"force_state": 1}})), expect: &["model.force_state = 1", "true or false, not a number"] },
        Case { name: "rigid_tendon a string", input: millard_with(j!({"model": {"rigid_tendon": "yes"}})), expect: &["model.rigid_tendon = \"yes\"", "true or false, not a string"] },
        Case { name: "t_end an array", input: course_with(j!({"t_end": [1]})), expect: &["t_end = [1]", "(0, 10000] s, not an array"] },
        Case { name: "mass an object", input: course_with(j!({"system": {"type": "mass", "mass": {"kg": 5}}})), expect: &["system.mass = {\"kg\":5} kg", "not an object"] },
        Case { name: "name a number", input: course_with(j!({"name": 5})), expect: &["name = 5", "string of at most 200 characters"] },
        Case { name: "name too long", input: course_with(j!({"name": "x".repeat(201)})), expect: &["name = \"xxx", "string of at most 200 characters"] },
        Case { name: "model a number", input: json(r#"{"model": 5, "system": {"type": "isometric"}}"#), expect: &["model = 5", "must be an object, not a number"] },
        Case { name: "system a string", input: json(r#"{"model": {"type": "course"}, "system": "isometric"}"#), expect: &["system = \"isometric\"", "must be an object, not a string"] },
        Case { name: "integrator an array", input: course_with(j!({"integrator": []})), expect: &["integrator = []", "must be an object, not an array"] },
        Case { name: "model.type a number", input: json(r#"{"model": {"type": 7}, "system": {"type": "isometric"}}"#), expect: &["model.type = 7", "one of \"course\", \"millard\""] },
        Case { name: "model.type unknown", input: json(r#"{"model": {"type": "hill"}, "system": {"type": "isometric"}}"#), expect: &["model.type = \"hill\"", "one of \"course\", \"millard\""] },
        Case { name: "system.type unknown", input: course_with(j!({"system": {"type": "pendulum"}})), expect: &["system.type = \"pendulum\"", "one of \"isometric\", \"mass\", \"suspended\""] },
        Case { name: "integrator unknown", input: Input::Set("assignment-part1", &["method=leapfrog"]), expect: &["integrator.method = \"leapfrog\"", "one of \"euler\", \"rk4\", \"dopri45\""] },
        Case { name: "excitation type unknown", input: millard_with(j!({"model": {"excitation": {"type": "sine"}}})), expect: &["model.excitation.type = \"sine\"", "one of \"step\", \"ramp\", \"pulse_train\""] },
        Case { name: "schema version", input: course_with(j!({"schema": "hillsim-scenario/2"})), expect: &["schema = \"hillsim-scenario/2\"", "must be \"hillsim-scenario/1\""] },
        Case { name: "max_steps fractional", input: course_with(j!({"max_steps": 1.5})), expect: &["max_steps = 1.5", "whole number in [1, 1e7]"] },
        Case { name: "root an array", input: json("[]"), expect: &["scenario = []", "must be an object, not an array"] },
        Case { name: "root null", input: json("null"), expect: &["scenario = null", "must be an object, not null"] },
        Case { name: "root a number", input: json("42"), expect: &["scenario = 42", "must be an object, not a number"] },
        // ---- missing fields ----
        Case { name: "empty object", input: json("{}"), expect: &["model is missing", "expected an object with \"type\": \"course\", \"millard\" or \"huxley\""] },
        Case { name: "model.type missing", input: json(r#"{"model": {"k_se": 500}, "system": {"type": "isometric"}}"#), expect: &["model.type is missing", "expected one of \"course\", \"millard\""] },
        Case { name: "system missing", input: json(r#"{"model": {"type": "course"}}"#), expect: &["system is missing", "\"isometric\", \"mass\" or \"suspended\""] },
        Case { name: "system.type missing", input: json(r#"{"model": {"type": "course"}, "system": {"mass": 5}}"#), expect: &["system.type is missing", "expected one of \"isometric\", \"mass\", \"suspended\""] },
        Case { name: "system set to null", input: Input::Set("assignment-part1", &["system=null"]), expect: &["system is missing"] },
        Case { name: "integrator.method missing", input: course_with(j!({"integrator": {"dt": 0.001}})), expect: &["integrator.method is missing", "\"euler\", \"rk4\", \"dopri45\""] },
        Case { name: "excitation.type missing", input: millard_with(j!({"model": {"excitation": {"value": 1}}})), expect: &["model.excitation.type is missing", "\"step\", \"ramp\", \"pulse_train\""] },
        // ---- unknown fields ----
        Case { name: "unknown root field", input: course_with(j!({"bogus": 1})), expect: &["bogus is not a known field", "allowed here: integrator, max_steps, model, name, output_dt, schema"] },
        Case { name: "course field on Millard", input: millard_with(j!({"model": {"k_se": 500}})), expect: &["model.k_se is not a known field", "allowed here:", "fiber_damping"] },
        Case { name: "mass on an isometric system", input: Input::Set("assignment-part1", &["mass=5"]), expect: &["system.mass is not a known field", "allowed here: musculotendon_length, type"] },
        Case { name: "tolerance on euler", input: Input::Set("assignment-part1", &["tolerance=1e-6"]), expect: &["integrator.tolerance is not a known field", "allowed here: dt, method"] },
        Case { name: "misspelt excitation field", input: millard_with(j!({"model": {"excitation": {"type": "step", "t_off": 0.1}}})), expect: &["model.excitation.t_off is not a known field", "allowed here: before, t_on, type, value"] },
        Case { name: "--set into a number", input: Input::Set("assignment-part1", &["model.tau.x=1"]), expect: &["--set = \"model.tau.x=1\"", "cannot set model.tau.x: model.tau is a number"] },
        Case { name: "--set without =", input: Input::Set("assignment-part1", &["tau"]), expect: &["--set = \"tau\"", "must have the form key=value"] },
        Case { name: "--set empty key", input: Input::Set("assignment-part1", &["=5"]), expect: &["--set = \"=5\"", "must have the form key=value"] },
        Case { name: "--set empty path part", input: Input::Set("assignment-part1", &["model..k_se=5"]), expect: &["--set = \"model..k_se=5\"", "must have the form key=value"] },
        // ---- absurd sizes ----
        Case { name: "1e8 Euler steps", input: Input::Set("assignment-part1", &["dt=1e-7", "t_end=10"]), expect: &["integrator.dt = 1e-7 s", "t_end = 10 s would need 1e8 steps; at most 1e7 are allowed"] },
        Case { name: "1e11 RK4 steps", input: Input::Set("assignment-part1", &["method=rk4", "dt=1e-7", "t_end=10000"]), expect: &["integrator.dt = 1e-7 s", "1e11 steps; at most 1e7"] },
        Case { name: "output_dt between steps", input: Input::Set("assignment-part1", &["output_dt=0.0015"]), expect: &["output_dt = 0.0015 s", "whole multiple of integrator.dt = 0.001 s", "such as 0.001 or 0.002 s"] },
        Case { name: "output_dt below dt", input: Input::Set("assignment-part1", &["method=rk4", "dt=0.01", "output_dt=0.004"]), expect: &["output_dt = 0.004 s", "whole multiple of integrator.dt = 0.01 s", "such as 0.01 or 0.02 s"] },
        Case { name: "course path shorter than the muscle", input: Input::Set("assignment-part1", &["system.musculotendon_length=0.01"]), expect: &["system.musculotendon_length = 0.01 m", "greater than model.optimal_length = 0.2 m"] },
        Case { name: "course mass path at the muscle length", input: Input::Set("assignment-part2", &["system.initial_musculotendon_length=0.2"]), expect: &["system.initial_musculotendon_length = 0.2 m", "greater than model.optimal_length = 0.2 m"] },
        Case { name: "F0 subnormal", input: Input::Set("millard-suspended", &["f0=5e-324"]), expect: &["model.max_isometric_force = 5e-324 N", "[0.001, 1e6] N"] },
        Case { name: "t_end past the largest f64", input: Input::Set("assignment-part1", &["t_end=1e400"]), expect: &["t_end = Infinity s", "finite number in (0, 10000] s"] },
        Case { name: "a dopri45 field after switching to rk4", input: Input::Set("millard-isometric", &["method=rk4", "tolerance=1e-8"]), expect: &["integrator.tolerance is not a known field", "dt, method"] },
        Case { name: "5e11 output rows", input: Input::Set("millard-isometric", &["output_dt=1e-12"]), expect: &["output_dt = 1e-12 s", "t_end = 0.5 s would need 5e11 output rows; at most 1e6 are allowed", "set output_dt to at least 5e-7 s"] },
        Case { name: "dopri45 output over 1e4 s", input: Input::Set("millard-isometric", &["t_end=10000"]), expect: &["output_dt = 0.0005 s", "2e7 output rows; at most 1e6 are allowed", "at least 0.01 s"] },
        Case { name: "dopri45 default output over 1e4 s", input: Input::Set("millard-isometric", &["t_end=10000", "output_dt=null"]), expect: &["output_dt = null", "2e7 output rows; at most 1e6 are allowed", "at least 0.01 s"] },
        Case { name: "every Euler step of 1e7", input: Input::Set("assignment-part1", &["dt=1e-7"]), expect: &["integrator.dt = 1e-7 s", "1e7 output rows (one a step); at most 1e6", "a dt of at least 1e-6 s"] },
        Case { name: "t_end 1e5 s", input: Input::Set("assignment-part1", &["t_end=1e5"]), expect: &["t_end = 100000 s", "(0, 10000] s"] },
        Case { name: "max_steps above the cap", input: course_with(j!({"max_steps": 1e8})), expect: &["max_steps = 1e8", "whole number in [1, 1e7]"] },
        // ---- malformed JSON ----
        Case { name: "empty text", input: json(""), expect: &["scenario is not valid JSON", "EOF while parsing", "line 1 column 0"] },
        Case { name: "trailing comma", input: json(r#"{"model": {"type": "course"}, "system": {"type": "isometric"},}"#), expect: &["scenario is not valid JSON", "trailing comma", "line 1"] },
        Case { name: "truncated", input: json(r#"{"model": {"type": "course""#), expect: &["scenario is not valid JSON", "EOF while parsing an object"] },
        Case { name: "trailing garbage", input: json(r#"{"model": {"type": "course"}, "system": {"type": "isometric"}} x"#), expect: &["scenario is not valid JSON", "trailing characters"] },
        Case { name: "single quotes", input: json("{'model': {}}"), expect: &["scenario is not valid JSON", "key must be a string"] },
        Case { name: "bare NaN", input: json(r#"{"t_end": NaN}"#), expect: &["scenario is not valid JSON", "expected value"] },
        Case { name: "number out of range", input: json(r#"{"model": {"type": "course"}, "system": {"type": "isometric"}, "t_end": 1e999}"#), expect: &["scenario is not valid JSON", "number out of range"] },
        Case { name: "nested 200 deep", input: json(&("[".repeat(200) + &"]".repeat(200))), expect: &["scenario is not valid JSON", "recursion limit exceeded"] },
        Case { name: "invalid escape", input: json(r#"{"name": "\q"}"#), expect: &["scenario is not valid JSON", "invalid escape"] },
        // ---- oversized input ----
        Case { name: "over 1 MB", input: course_with(j!({"name": "x".repeat(1_000_001)})), expect: &["scenario = 10000", " bytes is not allowed: must be at most 1000000 bytes of JSON"] },
        // ---- infeasible at run time: a clear error, not a run ----
        Case { name: "Millard cannot hold 100 kg", input: Input::Set("millard-suspended", &["mass=100"]), expect: &["the muscle cannot hold the 100 kg mass under g = 9.81 m/s²", "981 N", "optimal lengths", "holds at most", "Use a lighter mass"] },
        Case { name: "Millard no equilibrium at 1e5 kg", input: Input::Set("millard-suspended", &["mass=1e5"]), expect: &["no static equilibrium for a 100000 kg mass under g = 9.81 m/s²", "residual", "use a lighter mass"] },
    ];
    // (the case list is long on purpose; keep it readable)
    c.shrink_to_fit();
    c
}

/// The message of the library's error for a case, or a panic if it was accepted.
fn library_message(case: &Case) -> String {
    let result = match &case.input {
        Input::Json(text) => Scenario::from_json(text).and_then(|s| hillsim::simulate(&s).map(|_| s)),
        Input::Set(preset, sets) => Scenario::preset(preset).and_then(|p| p.with_overrides(sets)).and_then(|s| hillsim::simulate(&s).map(|_| s)),
    };
    match result {
        Ok(s) => panic!("{}: accepted: {}", case.name, s.to_json()),
        Err(e) => e.to_string(),
    }
}

fn check_parts(name: &str, message: &str, expect: &[&str]) {
    for part in expect {
        assert!(message.contains(part), "{name}: message lacks {part:?}:\n  {message}");
    }
    assert!(!message.contains("panicked"), "{name}: {message}");
}

#[test]
fn case_count() {
    let n = cases().len();
    println!("{n} bad-input cases");
    assert!(n >= 40, "{n} cases");
}

#[test]
fn library_rejects_every_case_with_field_value_unit_and_range() {
    let failures: Vec<String> = cases()
        .iter()
        .filter_map(|case| std::panic::catch_unwind(|| check_parts(case.name, &library_message(case), case.expect)).err())
        .map(|e| e.downcast_ref::<String>().cloned().unwrap_or_default())
        .collect();
    assert!(failures.is_empty(), "{} failing cases:\n{}", failures.len(), failures.join("\n"));
}

fn hillsim() -> Command {
    Command::new(env!("CARGO_BIN_EXE_hillsim"))
}

/// Exit status 2, `error: <the library's message>` on stderr, nothing on stdout, no panic.
fn check_cli(name: &str, output: std::process::Output, expect: &[&str]) -> String {
    let stderr = String::from_utf8_lossy(&output.stderr).to_string();
    assert_eq!(output.status.code(), Some(2), "{name}: status {:?}, stderr {stderr}", output.status);
    assert!(!stderr.contains("panicked"), "{name}: {stderr}");
    assert!(stderr.starts_with("error: "), "{name}: {stderr}");
    assert!(output.stdout.is_empty(), "{name}: wrote to stdout");
    check_parts(name, &stderr, expect);
    stderr
}

#[test]
fn cli_rejects_every_case_with_status_2_and_no_panic() {
    let dir = std::env::temp_dir().join(format!("hillsim-bad-input-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (i, case) in cases().iter().enumerate() {
        let output = match &case.input {
            Input::Json(text) => {
                let path = dir.join(format!("case{i}.json"));
                std::fs::write(&path, text).unwrap();
                hillsim().arg("run").arg(&path).output().unwrap()
            }
            Input::Set(preset, sets) => {
                let mut command = hillsim();
                command.args(["run", preset]);
                for set in *sets {
                    command.args(["--set", set]);
                }
                command.output().unwrap()
            }
        };
        let stderr = check_cli(case.name, output, case.expect);
        // the CLI prints exactly the library's message
        assert_eq!(stderr.trim_end(), format!("error: {}", library_message(case)), "{}", case.name);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn cli_reads_bad_json_from_stdin_too() {
    for (name, text, expect) in [
        ("NaN as a string", r#"{"model": {"type": "course", "tau": "NaN"}, "system": {"type": "isometric"}}"#, &["model.tau = NaN s", "[1e-5, 10] s"][..]),
        ("malformed", "{", &["scenario is not valid JSON"][..]),
        ("missing system", r#"{"model": {"type": "course"}}"#, &["system is missing"][..]),
    ] {
        let mut child = hillsim().args(["run", "-"]).stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
        child.stdin.take().unwrap().write_all(text.as_bytes()).unwrap();
        check_cli(name, child.wait_with_output().unwrap(), expect);
    }
}

#[test]
fn cli_scenario_command_and_bad_arguments_fail_cleanly() {
    // `hillsim scenario` validates the same way
    let output = hillsim().args(["scenario", "assignment-part1", "--set", "k_se=-1"]).output().unwrap();
    check_cli("scenario --set", output, &["model.k_se = -1 N/m", "(0, 1e9] N/m"]);
    // neither a preset nor a file
    let output = hillsim().args(["run", "no-such-preset"]).output().unwrap();
    check_cli("unknown preset", output, &["cannot read scenario file \"no-such-preset\"", "presets: assignment-part1"]);
    // a directory is not a scenario file
    let output = hillsim().args(["run", env!("CARGO_MANIFEST_DIR")]).output().unwrap();
    check_cli("a directory", output, &["cannot read scenario file"]);
    // argument errors are clap's (status 2, no panic)
    for args in [&["run", "assignment-part1", "--format", "xml"][..], &["run"][..], &["curve", "force_velocity", "NaN"][..], &["curve", "bogus", "1"][..]] {
        let output = hillsim().args(args).output().unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

#[test]
fn non_utf8_file_is_rejected() {
    let path = std::env::temp_dir().join(format!("hillsim-non-utf8-{}.json", std::process::id()));
    std::fs::write(&path, [0x7b, 0xff, 0xfe, 0x7d]).unwrap();
    let output = hillsim().arg("run").arg(&path).output().unwrap();
    let _ = std::fs::remove_file(&path);
    check_cli("non-UTF-8 file", output, &["cannot read scenario file", "UTF-8"]);
}
