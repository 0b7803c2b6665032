//! The JS binding: thin wrappers that forward to the core and turn errors into JS `Error`s.
//! Nothing else in the crate depends on wasm-bindgen.


use crate::scenario::{Scenario, PRESET_NAMES};
use js_sys::{Array, Float64Array, Object, Reflect};
use serde::Serialize;
use serde_json::Value;
use wasm_bindgen::prelude::*;

/// A JS `Error` with the message, and for a core error its parts as properties: `kind`, and
/// `field`, `value`, `unit`, `allowed` where the error names a field. The page decides on these,
/// never on the wording of the message.
fn js_error(error: impl Into<ErrorParts>) -> JsValue {
    let parts = error.into();
    let out = js_sys::Error::new(&parts.message);
    let set = |key: &str, value: &str| {
        let _ = Reflect::set(&out, &key.into(), &value.into());
    };
    set("kind", parts.kind);
    if let Some(crate::Error::InvalidField { field, value, unit, allowed }) = &parts.error {
        set("field", field);
        set("value", value);
        set("unit", unit);
        set("allowed", allowed);
    } else if let Some(field) = parts.error.as_ref().and_then(|e| e.field()) {
        set("field", field);
    }
    out.into()
}

/// A message and, when it came from the core, the error it was made from.
struct ErrorParts {
    message: String,
    kind: &'static str,
    error: Option<crate::Error>,
}

impl From<crate::Error> for ErrorParts {
    fn from(error: crate::Error) -> Self {
        ErrorParts { message: error.to_string(), kind: error.kind(), error: Some(error) }
    }
}

impl From<String> for ErrorParts {
    fn from(message: String) -> Self {
        ErrorParts { message, kind: "invalid_input", error: None }
    }
}

impl From<&str> for ErrorParts {
    fn from(message: &str) -> Self {
        message.to_string().into()
    }
}

impl From<serde_json::Error> for ErrorParts {
    fn from(error: serde_json::Error) -> Self {
        error.to_string().into()
    }
}

/// A JS copy of `values`: a new array filled by one `set` from a view of wasm memory (V8 copies
/// that faster than `new Float64Array(view)`; see BENCHMARKS.md).
fn float64_array(values: &[f64]) -> Float64Array {
    let array = Float64Array::new_with_length(values.len() as u32);
    array.copy_from(values);
    array
}

fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsValue> {
    // one JSON text and one JSON.parse: far fewer boundary crossings than building the object
    // field by field (serde's JSON keeps every finite f64 exact; a non-finite one would arrive
    // as null)
    let text = serde_json::to_string(value).map_err(js_error)?;
    json_to_js(&text)
}

/// JSON text as a JS value (one out-of-line copy for `to_js` of every type).
#[inline(never)]
fn json_to_js(text: &str) -> Result<JsValue, JsValue> {
    js_sys::JSON::parse(text).map_err(|_| js_error("could not build the result"))
}

/// Read and validate a JS scenario (object or JSON text). One out-of-line copy for every
/// entry point: inlined into each, the way in was the larger part of their shims.
#[inline(never)]
fn read_scenario(input: &JsValue) -> Result<Scenario, JsValue> {
    let value = scenario_value(input)?;
    Scenario::from_value(&value).map_err(js_error)
}

/// Turn a JS scenario (object or JSON text) into JSON, keeping NaN and ±Infinity as the
/// strings "NaN"/"Infinity"/"-Infinity" so the validator can name them.
fn scenario_value(input: &JsValue) -> Result<Value, JsValue> {
    if let Some(text) = input.as_string() {
        if text.len() > 1_000_000 {
            return Err(js_error(crate::Error::InvalidField {
                field: "scenario".into(),
                value: format!("{} bytes", text.len()),
                unit: "",
                allowed: "must be at most 1000000 bytes of JSON".into(),
            }));
        }
        return serde_json::from_str(&text).map_err(|e| js_error(crate::Error::Json { message: e.to_string() }));
    }
    // the fast way: one JSON.stringify on the JS side. It gives up (None) on what JSON cannot
    // hold; the walk below then names the field
    if let Some(value) = scenario_json_text(input).and_then(|text| serde_json::from_str::<Value>(&text).ok()) {
        if nesting(&value) <= MAX_NESTING {
            return Ok(value);
        }
    }
    js_to_json(input, FieldPath::Root, 0)
}

#[wasm_bindgen(inline_js = r#"
// Whether JSON.stringify alone gives what the replacer below would: finite numbers, strings,
// booleans, null, and arrays and plain objects of them, fewer than 16 levels deep (MAX_NESTING
// on the Rust side). With a replacer V8 leaves its fast path (see BENCHMARKS.md).
function plainJson(v, depth) {
  switch (typeof v) {
    case 'number': return Number.isFinite(v);
    case 'string': case 'boolean': return true;
    case 'object': {
      if (v === null) return true;
      if (depth >= 16 || typeof v.toJSON === 'function') return false;
      if (Array.isArray(v)) {
        for (let i = 0; i < v.length; i++) if (!plainJson(v[i], depth + 1)) return false;
        return true;
      }
      for (const key in v) if (Object.prototype.hasOwnProperty.call(v, key) && !plainJson(v[key], depth + 1)) return false;
      return true;
    }
    default: return false; // undefined, bigint, function, symbol
  }
}
export function scenarioJsonText(value) {
  try {
    if (plainJson(value, 0)) return JSON.stringify(value);
  } catch (e) {
    // a getter that throws: the replacer path below gives up on it too
  }
  let plain = true;
  const replacer = (key, v) => {
    switch (typeof v) {
      case 'number': return Number.isFinite(v) ? v : String(v);
      case 'undefined': return null;
      case 'bigint': case 'function': case 'symbol': plain = false; return null;
      default: return v;
    }
  };
  try {
    const text = JSON.stringify(value, replacer);
    return plain && typeof text === 'string' ? text : undefined;
  } catch (e) {
    return undefined;
  }
}
"#)]
extern "C" {
    /// The scenario as JSON text from one `JSON.stringify`, NaN and ±Infinity as the strings
    /// and undefined as null, as the walk gives them; `None` for what JSON cannot hold (BigInt,
    /// a function, a symbol, a cycle). A plain object (the usual case) is checked in JS and
    /// stringified without a replacer.
    #[wasm_bindgen(js_name = scenarioJsonText)]
    fn scenario_json_text(value: &JsValue) -> Option<String>;
}

/// How deeply a scenario may nest objects and arrays (the schema needs 3 levels).
const MAX_NESTING: usize = 16;

/// The nesting depth of a JSON value (a number is 0, `[1]` is 1).
fn nesting(value: &Value) -> usize {
    match value {
        Value::Array(items) => 1 + items.iter().map(nesting).max().unwrap_or(0),
        Value::Object(map) => 1 + map.values().map(nesting).max().unwrap_or(0),
        _ => 0,
    }
}

/// Where a value sits in the scenario (`model.k_se`, `excitation.times.2`); made into text only
/// when a message needs it.
#[derive(Clone, Copy)]
enum FieldPath<'a> {
    Root,
    Key(&'a FieldPath<'a>, &'a str),
    Index(&'a FieldPath<'a>, usize),
}

impl std::fmt::Display for FieldPath<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            FieldPath::Root => f.write_str("scenario"),
            FieldPath::Key(FieldPath::Root, key) => f.write_str(key),
            FieldPath::Index(FieldPath::Root, index) => write!(f, "{index}"),
            FieldPath::Key(parent, key) => write!(f, "{parent}.{key}"),
            FieldPath::Index(parent, index) => write!(f, "{parent}.{index}"),
        }
    }
}

/// Convert a JS value to JSON; `path` names the field, for messages.
fn js_to_json(value: &JsValue, path: FieldPath, depth: usize) -> Result<Value, JsValue> {
    if depth > MAX_NESTING {
        return Err(js_error(crate::Error::InvalidField {
            field: path.to_string(),
            value: "a value nested too deeply".into(),
            unit: "",
            allowed: format!("must be nested at most {MAX_NESTING} levels deep"),
        }));
    }
    // most fields are numbers: ask that first (each question is a call into JS)
    if let Some(x) = value.as_f64() {
        return Ok(serde_json::Number::from_f64(x).map(Value::Number).unwrap_or_else(|| {
            Value::String(if x.is_nan() { "NaN" } else if x > 0.0 { "Infinity" } else { "-Infinity" }.into())
        }));
    }
    if let Some(s) = value.as_string() {
        return Ok(Value::String(s));
    }
    if let Some(b) = value.as_bool() {
        return Ok(Value::Bool(b));
    }
    if value.is_null() || value.is_undefined() {
        return Ok(Value::Null);
    }
    // (unchecked casts: `Array::from` would copy each array on the JS side)
    if Array::is_array(value) {
        let array: &Array = value.unchecked_ref();
        return array.iter().enumerate().map(|(i, v)| js_to_json(&v, FieldPath::Index(&path, i), depth + 1)).collect::<Result<Vec<_>, _>>().map(Value::Array);
    }
    if value.is_object() && !value.is_function() {
        let mut map = serde_json::Map::new();
        let entries = Object::entries(value.unchecked_ref());
        for entry in entries.iter() {
            let pair: Array = entry.unchecked_into();
            let key = pair.get(0).as_string().unwrap_or_default();
            let converted = js_to_json(&pair.get(1), FieldPath::Key(&path, &key), depth + 1)?;
            map.insert(key, converted);
        }
        return Ok(Value::Object(map));
    }
    // BigInt, functions and symbols have no JSON form
    let kind = value.js_typeof().as_string().unwrap_or_default();
    let shown = if value.is_bigint() { format!("{}n", String::from(js_sys::BigInt::from(value.clone()).to_string(10).unwrap_or_default())) } else { format!("a {kind}") };
    Err(js_error(crate::Error::InvalidField {
        field: path.to_string(),
        value: shown,
        unit: "",
        allowed: format!("must be a number, string, boolean, null, array or object, not a {kind}"),
    }))
}

/// Run a scenario (a JS object or JSON text).
///
/// Returns `{ names, units, columns: {name: Float64Array}, data: Float64Array, rows, summary }`.
/// All columns are views (`subarray`) into the one `data` buffer, column-major, copied across
/// the boundary once. Throws an `Error` naming the field, value, unit and range on bad input.
#[wasm_bindgen]
pub fn simulate(scenario: &JsValue) -> Result<JsValue, JsValue> {
    let scenario = read_scenario(scenario)?;
    let run = crate::simulate(&scenario).map_err(js_error)?;
    run_result(&run, &scenario)
}

/// A run's cost before it runs: `{ steps, rhs_evaluations, rows, seconds, fastest_time_scale,
/// kind }` (`seconds`: native; the page scales it by its own measured speed).
#[wasm_bindgen(js_name = estimateCost)]
pub fn estimate_cost(scenario: &JsValue) -> Result<JsValue, JsValue> {
    let scenario = read_scenario(scenario)?;
    to_js(&crate::run::estimate::estimate(&scenario).map_err(js_error)?)
}

/// `simulate`, calling `on_progress(t)` with the simulated time reached [s] every few hundred
/// steps (the caller thins it by the clock); a falsy return stops the run, which then returns
/// null. The result equals `simulate`'s bit for bit.
#[wasm_bindgen(js_name = simulateObserved)]
pub fn simulate_observed(scenario: &JsValue, on_progress: &js_sys::Function) -> Result<JsValue, JsValue> {
    let scenario = read_scenario(scenario)?;
    let mut error = None;
    let mut report = |t: f64| match on_progress.call1(&JsValue::NULL, &JsValue::from_f64(t)) {
        Ok(go_on) => go_on.is_truthy(),
        Err(thrown) => {
            error = Some(thrown);
            false
        }
    };
    let run = crate::run::progress::simulate_observed(&scenario, &mut report).map_err(js_error)?;
    if let Some(thrown) = error {
        return Err(thrown);
    }
    match run {
        Some(run) => run_result(&run, &scenario),
        None => Ok(JsValue::NULL),
    }
}

/// A run taken in slices (`new RunInSlices(scenario)`; `advance(steps)` → ended?; `time`;
/// `finish()` → `simulate`'s result, bit for bit; `free()`): a worker reads its messages
/// (Cancel) between slices.
#[wasm_bindgen]
pub struct RunInSlices {
    run: Option<crate::run::progress::SlicedRun>,
    scenario: Scenario,
}

#[wasm_bindgen]
impl RunInSlices {
    #[wasm_bindgen(constructor)]
    pub fn new(scenario: &JsValue) -> Result<RunInSlices, JsValue> {
        let scenario = read_scenario(scenario)?;
        let run = crate::run::progress::SlicedRun::start(&scenario).map_err(js_error)?;
        Ok(RunInSlices { run: Some(run), scenario })
    }

    /// Take up to `steps` steps; true when the run has ended.
    pub fn advance(&mut self, steps: u32) -> bool {
        self.run.as_mut().is_none_or(|run| run.advance(f64::INFINITY, steps as u64))
    }

    /// The simulated time reached [s].
    #[wasm_bindgen(getter)]
    pub fn time(&self) -> f64 {
        self.run.as_ref().map_or(self.scenario.t_end, |run| run.time())
    }

    /// The run (its steps left taken first); once.
    pub fn finish(&mut self) -> Result<JsValue, JsValue> {
        let run = self.run.take().ok_or_else(|| js_error(crate::Error::Numerical { message: "this run has already been finished".into() }))?;
        run_result(&run.finish(), &self.scenario)
    }
}

/// A run as the JS result (see `simulate`).
fn run_result(run: &crate::Run, scenario: &Scenario) -> Result<JsValue, JsValue> {

    // everything but the columns as one JSON text, parsed on the JS side in one call; the
    // placeholders keep the keys in the documented order
    #[derive(Serialize)]
    struct Head<'a> {
        names: (),
        units: (),
        columns: (),
        data: (),
        rows: usize,
        summary: &'a crate::Summary,
        scenario: &'a Scenario,
    }
    let head = Head { names: (), units: (), columns: (), data: (), rows: run.rows(), summary: &run.summary, scenario };
    let result = to_js(&head)?;
    let (names, units) = column_labels(&run.columns);
    // the columns: one copy of the whole buffer, then a view per column
    let rows = run.rows() as u32;
    let data = float64_array(&run.data);
    let columns: PlainObject = Object::new().unchecked_into();
    for i in 0..run.columns.len() as u32 {
        columns.set(&names.get(i), &data.subarray(i * rows, (i + 1) * rows));
    }
    let result: PlainObject = result.unchecked_into();
    for (key, value) in [("names", names.as_ref()), ("units", units.as_ref()), ("columns", columns.as_ref()), ("data", data.as_ref())] {
        result.set(&JsValue::from_str(key), value);
    }
    Ok(result.into())
}

#[wasm_bindgen]
extern "C" {
    /// An object of our own making (from `Object::new` or `JSON.parse`).
    #[wasm_bindgen(extends = Object)]
    type PlainObject;
    /// `object[key] = value`: unlike `Reflect::set`, not wrapped in a try/catch (nothing here can throw).
    #[wasm_bindgen(method, structural, indexing_setter)]
    fn set(this: &PlainObject, key: &JsValue, value: &JsValue);
}

thread_local! {
    /// The `names` array and `units` object of each column layout seen so far (a run has one
    /// of four: course or Millard, with or without a mass). Frozen, so every result can share them.
    static COLUMN_LABELS: std::cell::RefCell<Vec<(Vec<crate::output::Column>, Array, Object)>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// The frozen `names` and `units` of a column layout, made once.
fn column_labels(columns: &[crate::output::Column]) -> (Array, Object) {
    COLUMN_LABELS.with(|cache| {
        let mut cache = cache.borrow_mut();
        if let Some((_, names, units)) = cache.iter().find(|(layout, _, _)| layout == columns) {
            return (names.clone(), units.clone());
        }
        let (names, units) = (Array::new(), Object::new());
        for column in columns {
            let info = column;
            names.push(&info.name.into());
            units.unchecked_ref::<PlainObject>().set(&info.name.into(), &info.unit.into());
        }
        Object::freeze(&names);
        Object::freeze(&units);
        cache.push((columns.to_vec(), names.clone(), units.clone()));
        (names, units)
    })
}

/// Validate a scenario and return its complete form (defaults filled in), or throw.
#[wasm_bindgen(js_name = validateScenario)]
pub fn validate_scenario(scenario: &JsValue) -> Result<JsValue, JsValue> {
    let scenario = read_scenario(scenario)?;
    to_js(&scenario)
}

/// The complete scenario of a named preset.
#[wasm_bindgen(js_name = presetScenario)]
pub fn preset_scenario(name: &str) -> Result<JsValue, JsValue> {
    to_js(&Scenario::preset(name).map_err(js_error)?)
}

/// Names of the presets.
#[wasm_bindgen(js_name = presetNames)]
pub fn preset_names() -> Array {
    PRESET_NAMES.iter().map(|n| JsValue::from(*n)).collect()
}

/// Every column's name, unit and description.
#[wasm_bindgen(js_name = columnInfo)]
pub fn column_info() -> Result<JsValue, JsValue> {
    to_js(&crate::output::all_columns())
}

/// Sample a model's normalized curves for charts: `{ x, value, derivative }` for each `x`.
/// `curve` is one of `active_force_length`, `fiber_force_length`, `force_velocity`,
/// `force_velocity_inverse`, `tendon_force_length` (Millard, OpenSim's arguments and signs), or
/// `course_force_length`, `course_force_velocity` (shortening velocity in Lo/s against force),
/// or `huxley_force_velocity` (Huxley's steady shortening velocity in l_opt/s against force).
#[wasm_bindgen(js_name = curveSamples)]
pub fn curve_samples(scenario: &JsValue, curve: &str, x: &[f64]) -> Result<JsValue, JsValue> {
    let scenario = read_scenario(scenario)?;
    let (values, derivatives) = crate::curves::sample_for_scenario(&scenario, curve, x).map_err(js_error)?;
    let result = Object::new();
    let _ = Reflect::set(&result, &"x".into(), &float64_array(x));
    let _ = Reflect::set(&result, &"value".into(), &float64_array(&values));
    let _ = Reflect::set(&result, &"derivative".into(), &float64_array(&derivatives));
    Ok(result.into())
}

/// Run a Huxley scenario and return its cross-bridge distribution at each output row:
/// `{ bins, dx, h, time, x_start, n, rate_x, rate_f, rate_g }` (SI; Float64Arrays). Row r's bins
/// sit at `x_start[r] + i·dx` [m] with fractions `n[r·bins + i]`; `rate_f`, `rate_g` [1/s] are
/// f(x) at α = 1 and g(x) at `rate_x` [m]. Throws for any other model.
#[wasm_bindgen(js_name = huxleyDistribution)]
pub fn huxley_distribution(scenario: &JsValue) -> Result<JsValue, JsValue> {
    let scenario = read_scenario(scenario)?;
    let (d, _) = crate::muscles::huxley::distribution(&scenario).map_err(js_error)?;
    let result = Object::new();
    let _ = Reflect::set(&result, &"bins".into(), &JsValue::from(d.bins as f64));
    let _ = Reflect::set(&result, &"dx".into(), &JsValue::from(d.dx));
    let _ = Reflect::set(&result, &"h".into(), &JsValue::from(d.h));
    for (key, values) in [("time", &d.time), ("x_start", &d.x_start), ("n", &d.n), ("rate_x", &d.rate_x), ("rate_f", &d.rate_f), ("rate_g", &d.rate_g)] {
        let _ = Reflect::set(&result, &key.into(), &float64_array(values));
    }
    Ok(result.into())
}

/// Run a scenario and return only its summary (no columns cross the boundary).
#[wasm_bindgen]
pub fn summarize(scenario: &JsValue) -> Result<JsValue, JsValue> {
    let scenario = read_scenario(scenario)?;
    to_js(&crate::summarize(&scenario).map_err(js_error)?)
}

/// Re-run `scenario` for each of `values` of the field `key` (a `--set` key such as `k_se`, a
/// dotted path, or `tendon_stiffness` [N/m] for either model). Returns `{ key, values,
/// peak_muscle_power, peak_mass_power, power_amplification, muscle_work, peak_tendon_force,
/// stop_time }` as `Float64Array`s (NaN where a point did not run, or for a figure the system
/// lacks), `figures: { name: Float64Array }` with the system's own figures (a joint's
/// `peak_joint_power`, ...), and `stop_reason` (code or null), `warnings` (codes) and `error`
/// (text or null) per point.
#[wasm_bindgen]
pub fn sweep(scenario: &JsValue, key: &str, values: &[f64]) -> Result<JsValue, JsValue> {
    let scenario = read_scenario(scenario)?;
    let result = crate::sweep::sweep(&scenario, key, values).map_err(js_error)?;
    #[derive(Serialize)]
    struct PerPoint<'a> {
        key: &'a str,
        stop_reason: &'a [Option<crate::output::StopReason>],
        warnings: &'a [Vec<crate::output::WarningCode>],
        error: &'a [Option<String>],
    }
    let out: PlainObject = to_js(&PerPoint { key: &result.key, stop_reason: &result.stop_reason, warnings: &result.warnings, error: &result.error })?.unchecked_into();
    for (name, data) in [
        ("values", &result.values),
        ("peak_muscle_power", &result.peak_muscle_power),
        ("peak_mass_power", &result.peak_mass_power),
        ("power_amplification", &result.power_amplification),
        ("muscle_work", &result.muscle_work),
        ("peak_tendon_force", &result.peak_tendon_force),
        ("stop_time", &result.stop_time),
    ] {
        out.set(&name.into(), &float64_array(data));
    }
    let figures: PlainObject = Object::new().unchecked_into();
    for (name, data) in &result.figures {
        figures.set(&(*name).into(), &float64_array(data));
    }
    out.set(&"figures".into(), &figures);
    Ok(out.into())
}

/// One axis of a map from JS: `{ key, values }` (values an array or a Float64Array).
fn read_axis(axes: &JsValue, name: &str) -> Result<Option<crate::map::Axis>, JsValue> {
    let axis = Reflect::get(axes, &name.into()).unwrap_or(JsValue::UNDEFINED);
    if axis.is_undefined() || axis.is_null() {
        return Ok(None);
    }
    let field = |what: &str, value: String, allowed: &str| js_error(crate::Error::InvalidField { field: format!("map.{name}.{what}"), value, unit: "", allowed: allowed.into() });
    let key = Reflect::get(&axis, &"key".into()).ok().and_then(|k| k.as_string()).ok_or_else(|| field("key", "not text".into(), "must name a scenario field as --set does (e.g. k_se, mass, tau)"))?;
    let values = Reflect::get(&axis, &"values".into()).unwrap_or(JsValue::UNDEFINED);
    if !(Array::is_array(&values) || values.is_instance_of::<Float64Array>()) {
        return Err(field("values", "not an array".into(), "must be an array of numbers"));
    }
    // (a non-number becomes NaN here, which the core refuses by name)
    Ok(Some(crate::map::Axis { key, values: Float64Array::new(&values).to_vec() }))
}

/// Run `scenario` over a grid: `axes = { x: { key, values }, y: { key, values } }` (y
/// optional; keys as in `--set`, or `tendon_stiffness` [N/m]). The scenario is read once and
/// each point runs summary-only. Returns `{ nx, ny, x, y, figures: { name: Float64Array(nx·ny) },
/// stop_reason, warnings, error }`, x fastest (point (i, j) at j·nx + i), NaN where a point did
/// not run or lacks the figure. Throws naming the axis or the field on bad input.
#[wasm_bindgen]
pub fn map(scenario: &JsValue, axes: &JsValue) -> Result<JsValue, JsValue> {
    let scenario = read_scenario(scenario)?;
    let x = read_axis(axes, "x")?.ok_or_else(|| js_error(crate::Error::InvalidField { field: "map.x".into(), value: "missing".into(), unit: "", allowed: "must be { key, values }".into() }))?;
    let y = read_axis(axes, "y")?;
    let result = crate::map::map(&scenario, &x, y.as_ref()).map_err(js_error)?;
    #[derive(Serialize)]
    struct PerPoint<'a> {
        nx: usize,
        ny: usize,
        names: Vec<&'static str>,
        x: &'a Option<crate::map::Axis>,
        y: &'a Option<crate::map::Axis>,
        stop_reason: &'a [Option<crate::output::StopReason>],
        warnings: &'a [Vec<crate::output::WarningCode>],
        error: &'a [Option<String>],
    }
    let head = PerPoint { nx: result.nx, ny: result.ny, names: result.figure_names(), x: &result.x, y: &result.y, stop_reason: &result.stop_reason, warnings: &result.warnings, error: &result.error };
    let out: PlainObject = to_js(&head)?.unchecked_into();
    let figures: PlainObject = Object::new().unchecked_into();
    for (name, data) in &result.figures {
        figures.set(&(*name).into(), &float64_array(data));
    }
    out.set(&"figures".into(), &figures);
    Ok(out.into())
}

/// N axis values from `from` to `to` inclusive, evenly spaced (in log when `log`): exactly the
/// values `hillsim map --x KEY=FROM:TO:N[:log]` runs.
#[wasm_bindgen(js_name = mapAxis)]
pub fn map_axis(from: f64, to: f64, n: u32, log: bool) -> Result<Float64Array, JsValue> {
    Ok(float64_array(&crate::map::axis_values(from, to, n as usize, log).map_err(js_error)?))
}

/// Benchmark hook: parse the scenario once, then run it `repeats` times inside wasm with no
/// boundary crossing per run. Returns the sum of the final tendon forces (so the work is kept).
#[wasm_bindgen(js_name = benchRepeat)]
pub fn bench_repeat(scenario: &JsValue, repeats: u32) -> Result<f64, JsValue> {
    let scenario = read_scenario(scenario)?;
    let mut checksum = 0.0;
    for _ in 0..repeats {
        checksum += crate::simulate(&scenario).map_err(js_error)?.summary.final_tendon_force;
    }
    Ok(checksum)
}

/// Tendon stiffness of the scenario's model [N/m]: K_SE for the course model; for Millard the
/// slope of the linear region, F0·fT'/l_ts (infinite for a rigid tendon).
#[wasm_bindgen(js_name = tendonStiffness)]
pub fn tendon_stiffness(scenario: &JsValue) -> Result<f64, JsValue> {
    Ok(read_scenario(scenario)?.tendon_stiffness())
}

/// The scenario with its tendon stiffness set to `stiffness` [N/m]: K_SE for the course model,
/// the tendon strain at F0 that gives this slope for Millard. Validated; throws out of range.
#[wasm_bindgen(js_name = withTendonStiffness)]
pub fn with_tendon_stiffness(scenario: &JsValue, stiffness: f64) -> Result<JsValue, JsValue> {
    to_js(&read_scenario(scenario)?.with_tendon_stiffness(stiffness).map_err(js_error)?)
}

/// The muscle's architecture, whichever the model: `{ optimal_length, tendon_slack_length,
/// max_isometric_force }` [m, m, N].
#[wasm_bindgen]
pub fn architecture(scenario: &JsValue) -> Result<JsValue, JsValue> {
    to_js(&read_scenario(scenario)?.architecture())
}

/// The schema described: every field's default, unit and range by model, system, integrator
/// and excitation; the default scenarios, presets, `--set` keys, columns, warning codes and
/// stop reasons (see `scenario::SchemaInfo`). The page takes its defaults and ranges from here.
#[wasm_bindgen(js_name = schemaInfo)]
pub fn schema_info() -> Result<JsValue, JsValue> {
    to_js(&crate::scenario::schema_info())
}

/// The muscles of an OpenSim model file's text (.osim, 4.x or 3.x): `{ model_name, version,
/// muscles: [{ name, type, supported, error, properties }] }`: `properties` (max_isometric_force,
/// optimal_fiber_length, tendon_slack_length, pennation_angle_at_optimal, fiber_damping,
/// ignore_tendon_compliance) for each supported (Millard) muscle, `error` why a muscle is not
/// supported. Every property of a muscle is in its scenario (`osimScenario`).
/// Throws (`kind` "osim", `field` "file") for a file that is no model or far too large.
#[cfg(feature = "osim")]
#[wasm_bindgen(js_name = osimMuscles)]
pub fn osim_muscles(xml_text: &JsValue) -> Result<JsValue, JsValue> {
    let listing = crate::osim::read(&text_argument(xml_text, "xmlText")?).map_err(js_error)?;
    // (the JSON text that to_js would make of it, written by hand: smaller)
    json_to_js(&listing.to_json())
}

/// The complete scenario of muscle `muscle_name` of an OpenSim model file's text: the preset's
/// scenario with the muscle as its model, or (`preset` null) an isometric contraction at
/// l_opt·cos φ + l_ts. Throws (`kind` "osim", `field` naming the muscle and property) when the
/// muscle is not there or hillsim does not run it.
#[cfg(feature = "osim")]
#[wasm_bindgen(js_name = osimScenario)]
pub fn osim_scenario(xml_text: &JsValue, muscle_name: &JsValue, preset: &JsValue) -> Result<JsValue, JsValue> {
    let preset = if preset.is_null() || preset.is_undefined() { None } else { Some(text_argument(preset, "preset")?) };
    let scenario = crate::osim::scenario(&text_argument(xml_text, "xmlText")?, &text_argument(muscle_name, "muscleName")?, preset.as_deref());
    to_js(&scenario.map_err(js_error)?)
}

/// The columns OpenSim's `Muscle` has an output for, as a .sto file names them (see `sto.rs`):
/// one `hillsim_name opensim_name` pair a line, `-opensim_name` where OpenSim's sign is the
/// opposite. The page writes its .sto downloads with these, as `hillsim run --format sto` does.
#[cfg(feature = "osim")]
#[wasm_bindgen(js_name = stoNames)]
pub fn sto_names() -> String {
    crate::sto::OPENSIM_NAMES.to_string()
}

/// A string argument (taken as a JsValue, so that anything else is refused with a typed Error).
#[cfg(feature = "osim")]
fn text_argument(value: &JsValue, name: &str) -> Result<String, JsValue> {
    value.as_string().ok_or_else(|| js_error(format!("{name} must be a string")))
}

/// The crate version.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// The experiments: `[{ name, description }]`.
#[wasm_bindgen(js_name = experimentNames)]
pub fn experiment_names() -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct Entry {
        name: &'static str,
        description: &'static str,
    }
    to_js(&crate::experiments::EXPERIMENTS.iter().map(|e| Entry { name: e.name, description: e.description }).collect::<Vec<_>>())
}

/// Run the experiment `name` on a base scenario's muscle. Returns `{ name, definition, table:
/// { column: Float64Array }, units: { column: unit }, order: [column names], plots: [[x, y]],
/// curves: [{ name, x_name, x_unit, y_name, y_unit, x: Float64Array, y: Float64Array }],
/// summaries: [summary], traces: [{ label, columns: { name: Float64Array } }] }`; the traces
/// carry the columns a page draws (time, forces, lengths, velocities, activation, powers and
/// works).
#[wasm_bindgen]
pub fn experiment(name: &str, scenario: &JsValue) -> Result<JsValue, JsValue> {
    let scenario = read_scenario(scenario)?;
    let outcome = crate::experiments::run(name, &scenario).map_err(js_error)?;
    outcome_to_js(&outcome)
}

/// How many independent runs the experiment `name` splits into (0: it does not split): the
/// page runs consecutive ranges in its workers and concatenates them.
#[wasm_bindgen(js_name = experimentParts)]
pub fn experiment_parts(name: &str) -> Result<usize, JsValue> {
    crate::experiments::parts(name).map_err(js_error)
}

/// The runs `from..to` of the experiment `name`, as `experiment` returns (the table's rows,
/// the summaries and the traces of those runs; the rest as the whole experiment's). The
/// consecutive ranges' tables, summaries and traces, concatenated, are `experiment`'s.
#[wasm_bindgen(js_name = experimentPart)]
pub fn experiment_part(name: &str, scenario: &JsValue, from: usize, to: usize) -> Result<JsValue, JsValue> {
    let scenario = read_scenario(scenario)?;
    let outcome = crate::experiments::run_part(name, &scenario, from..to).map_err(js_error)?;
    outcome_to_js(&outcome)
}

fn outcome_to_js(outcome: &crate::experiments::Outcome) -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct Head<'a> {
        name: &'static str,
        definition: &'static str,
        order: Vec<&'static str>,
        units: std::collections::BTreeMap<&'static str, &'static str>,
        plots: &'a [(&'static str, &'static str)],
        summaries: &'a [crate::Summary],
    }
    let head = Head {
        name: outcome.name,
        definition: outcome.definition,
        order: outcome.table.iter().map(|c| c.name).collect(),
        units: outcome.table.iter().map(|c| (c.name, c.unit)).collect(),
        plots: &outcome.plots,
        summaries: &outcome.summaries,
    };
    let out: PlainObject = to_js(&head)?.unchecked_into();
    let table: PlainObject = Object::new().unchecked_into();
    for column in &outcome.table {
        table.set(&column.name.into(), &float64_array(&column.values));
    }
    out.set(&"table".into(), &table);
    let curves = Array::new();
    for curve in &outcome.curves {
        let c: PlainObject = to_js(&serde_json::json!({ "name": curve.name, "x_name": curve.x_name, "x_unit": curve.x_unit, "y_name": curve.y_name, "y_unit": curve.y_unit }))?.unchecked_into();
        c.set(&"x".into(), &float64_array(&curve.x));
        c.set(&"y".into(), &float64_array(&curve.y));
        curves.push(&c);
    }
    out.set(&"curves".into(), &curves);
    const DRAWN: [&str; 12] = ["time", "activation", "tendon_force", "muscle_force", "muscle_length", "musculotendon_length", "muscle_velocity", "musculotendon_velocity", "path_power", "path_work", "lever_power", "norm_muscle_length"];
    let traces = Array::new();
    for trace in &outcome.traces {
        let columns: PlainObject = Object::new().unchecked_into();
        for name in DRAWN {
            if let Some(values) = trace.run.column(name) {
                columns.set(&name.into(), &float64_array(values));
            }
        }
        let t: PlainObject = Object::new().unchecked_into();
        t.set(&"label".into(), &trace.label.as_str().into());
        t.set(&"columns".into(), &columns);
        traces.push(&t);
    }
    out.set(&"traces".into(), &traces);
    Ok(out.into())
}
