//! The scenario: one JSON schema for the CLI, the JS API and the page's URL state.
//!
//! [`Scenario::from_json`] reads and validates; [`Scenario::to_json`] writes the complete
//! form (every field, defaults filled in), which reads back unchanged. SI units throughout.

use crate::activation::Excitation;
use crate::error::{Error, Result};
pub use crate::muscles::course::CourseParams;
pub use crate::muscles::millard::MillardModel;
pub use crate::muscles::huxley::HuxleyParams;
use crate::muscles::millard::musculotendon::{self, MillardParams};
use crate::systems::hinge::HingeSpec;
use crate::schema::{format_number, round_to_digits, ObjectReader, Range};
use serde::Serialize;
use serde_json::Value;

/// Most fixed steps a run may ask for (t_end/dt), and the largest `max_steps`.
pub const MAX_STEPS_LIMIT: u64 = 10_000_000;
/// Most output rows a run may write: each row holds up to 28 columns of f64, so 10^6 rows are
/// ~220 MB (and the JS API copies them once more). Runs with more steps set `output_dt`.
pub const MAX_OUTPUT_ROWS: u64 = 1_000_000;
/// The output interval of dopri45 when `output_dt` is null [s].
pub const DEFAULT_ADAPTIVE_OUTPUT_DT: f64 = 0.0005;
/// The version tag written into every scenario.
pub const SCHEMA_VERSION: &str = "hillsim-scenario/1";

/// A complete, validated description of one run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Scenario {
    /// Schema tag ("hillsim-scenario/1").
    pub schema: String,
    /// Free label, shown in legends and file names ("").
    pub name: String,
    pub model: Model,
    pub system: System,
    pub integrator: Integrator,
    /// Simulated time at which the run stops [s] (1.0 course Part 1, 2.0 Part 2, 0.5 Millard).
    pub t_end: f64,
    /// Output sample interval [s]; null = every step for fixed-step methods, 0.0005 s for dopri45.
    pub output_dt: Option<f64>,
    /// Stop when muscle length ≤ this × optimal length [-] (0.6 course, null Millard = never).
    pub stop_norm_muscle_length: Option<f64>,
    /// Step cap; reaching it ends the run with stop reason "step_cap" (10^7).
    pub max_steps: u64,
}

/// What every muscle model has, in SI: for charts, normalization and derived settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Architecture {
    /// Optimal (fiber) length [m].
    pub optimal_length: f64,
    /// Tendon slack length [m].
    pub tendon_slack_length: f64,
    /// Maximum isometric force [N].
    pub max_isometric_force: f64,
}

/// The muscle model and its parameters.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Model {
    Course(CourseParams),
    Millard(MillardModel),
    Huxley(HuxleyParams),
}

/// What the musculotendon is attached to.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum System {
    /// Both ends fixed. `musculotendon_length` [m]; null = optimal length + tendon slack length.
    Isometric { musculotendon_length: Option<f64> },
    /// A mass on a frictionless horizontal track, no gravity (the assignment's Part 2).
    /// Starts at rest; `initial_musculotendon_length` [m], null = optimal + slack length.
    Mass { mass: f64, initial_musculotendon_length: Option<f64> },
    /// A mass hanging under gravity, starting at static equilibrium (the lecture's 3-state system).
    Suspended { mass: f64, gravity: f64 },
    /// The link segment: a pin joint turned by the muscle (see `systems::hinge`).
    Hinge(crate::systems::hinge::HingeSpec),
    /// The musculotendon length prescribed in time (see `systems::path`).
    Path { length: crate::systems::path::LengthProgram },
    /// An ideal isotonic lever (see `systems::isotonic`).
    Isotonic(crate::systems::isotonic::IsotonicSpec),
}

/// The time integrator.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "method", rename_all = "snake_case")]
pub enum Integrator {
    /// Forward Euler with fixed step `dt` [s] (the course: 0.001).
    Euler { dt: f64 },
    /// Classical fixed-step Runge–Kutta 4 with step `dt` [s].
    Rk4 { dt: f64 },
    /// Adaptive Dormand–Prince 5(4) with error `tolerance` (relative and absolute; 1e-7 unless given)
    /// and an optional `max_step` [s] (null: 2·τ_act for Millard, unlimited for the course model;
    /// see `MuscleModel::default_max_step`).
    Dopri45 { tolerance: f64, max_step: Option<f64> },
}

// ---- presets ---------------------------------------------------------------------------------

/// The throw preset's release angle [rad] (where its ballistic range is longest).
pub const THROW_RELEASE_ANGLE: f64 = -0.6;

/// Names accepted by [`Scenario::preset`].
pub const PRESET_NAMES: [&str; 10] = [
    "assignment-part1",
    "assignment-part2",
    "millard-isometric",
    "millard-suspended",
    "course-suspended",
    "elbow-flexion",
    "course-elbow",
    "throw",
    "huxley-part1",
    "huxley-part2",
];

impl Scenario {
    /// A named preset, complete and valid.
    pub fn preset(name: &str) -> Result<Scenario> {
        let course = |system, t_end| Scenario {
            schema: SCHEMA_VERSION.into(),
            name: name.into(),
            model: Model::Course(CourseParams::default()),
            system,
            integrator: Integrator::Euler { dt: 0.001 },
            t_end,
            output_dt: None,
            stop_norm_muscle_length: Some(0.6),
            max_steps: MAX_STEPS_LIMIT,
        };
        let millard = |system| Scenario {
            schema: SCHEMA_VERSION.into(),
            name: name.into(),
            model: Model::Millard(MillardModel {
                params: MillardParams { max_isometric_force: 20.0, optimal_fiber_length: 0.2, tendon_slack_length: 0.1, ..MillardParams::default() },
                initial_activation: 0.01,
                excitation: Excitation::Step { t_on: 0.0, before: 0.0, value: 1.0 },
            }),
            system,
            integrator: Integrator::Dopri45 { tolerance: 1e-7, max_step: None },
            t_end: 0.5,
            output_dt: Some(0.0005),
            stop_norm_muscle_length: None,
            max_steps: MAX_STEPS_LIMIT,
        };
        match name {
            "assignment-part1" => Ok(course(System::Isometric { musculotendon_length: None }, 1.0)),
            // the assignment's Parts 1 and 2 with Huxley's cross-bridges for Hill's element
            "huxley-part1" | "huxley-part2" => {
                let system = if name == "huxley-part1" { System::Isometric { musculotendon_length: None } } else { System::Mass { mass: 5.0, initial_musculotendon_length: None } };
                let mut scenario = course(system, if name == "huxley-part1" { 1.0 } else { 2.0 });
                scenario.model = Model::Huxley(HuxleyParams::default());
                scenario.integrator = HUXLEY_INTEGRATOR;
                Ok(scenario)
            }
            "assignment-part2" => Ok(course(System::Mass { mass: 5.0, initial_musculotendon_length: None }, 2.0)),
            "course-suspended" => Ok(course(System::Suspended { mass: 1.0, gravity: 9.81 }, 1.0)),
            "millard-isometric" => Ok(millard(System::Isometric { musculotendon_length: Some(0.3) })),
            "millard-suspended" => Ok(millard(System::Suspended { mass: 2.0, gravity: 9.81 })),
            "elbow-flexion" | "throw" => {
                let mut scenario = millard(System::Hinge(HingeSpec::default()));
                if let Model::Millard(m) = &mut scenario.model {
                    // a biceps-like muscle that lifts the forearm and a 2 kg load from the
                    // horizontal through about 86° in 0.5 s (tests/data/opensim/hinge/)
                    m.params = MillardParams { max_isometric_force: 400.0, optimal_fiber_length: 0.13, tendon_slack_length: 0.15, ..MillardParams::default() };
                }
                if name == "throw" {
                    // a light lever that throws a 0.2 kg ball, let go where the range is longest
                    scenario.system = System::Hinge(HingeSpec {
                        segment_mass: 0.5,
                        segment_com: 0.15,
                        segment_inertia: 0.004,
                        load_mass: 0.2,
                        load_distance: 0.35,
                        origin: [-0.02, 0.30],
                        insertion: [0.05, 0.01],
                        initial_angle: -1.6,
                        release_angle: Some(THROW_RELEASE_ANGLE),
                        ..HingeSpec::default()
                    });
                    scenario.t_end = 0.6;
                }
                Ok(scenario)
            }
            "course-elbow" => {
                // the course muscle on the same arm: F0max and K_SE so that it lifts it, the
                // tendon just taut at the start (Lo + slack = the path at the horizontal)
                let arm = HingeSpec::default();
                let mut scenario = course(System::Hinge(arm), 0.5);
                scenario.model = Model::Course(CourseParams {
                    max_isometric_force: 400.0,
                    optimal_length: 0.13,
                    tendon_slack_length: round_to_digits(arm.geometry(0.0).length - 0.13, 6),
                    k_se: 40000.0,
                    ..CourseParams::default()
                });
                Ok(scenario)
            }
            other => Err(Error::InvalidField {
                field: "preset".into(),
                value: format!("\"{other}\""),
                unit: "",
                allowed: format!("must be one of {}", PRESET_NAMES.join(", ")),
            }),
        }
    }

    /// Optimal length of the muscle fiber [m], whichever the model.
    pub fn optimal_length(&self) -> f64 {
        match &self.model {
            Model::Course(p) => p.optimal_length,
            Model::Millard(m) => m.params.optimal_fiber_length,
            Model::Huxley(p) => p.optimal_length,
        }
    }

    pub fn tendon_slack_length(&self) -> f64 {
        match &self.model {
            Model::Course(p) => p.tendon_slack_length,
            Model::Millard(m) => m.params.tendon_slack_length,
            Model::Huxley(p) => p.tendon_slack_length,
        }
    }

    pub fn max_isometric_force(&self) -> f64 {
        match &self.model {
            Model::Course(p) => p.max_isometric_force,
            Model::Millard(m) => m.params.max_isometric_force,
            Model::Huxley(p) => p.max_isometric_force,
        }
    }

    /// Optimal length, tendon slack length and maximum isometric force, whichever the model.
    pub fn architecture(&self) -> Architecture {
        Architecture { optimal_length: self.optimal_length(), tendon_slack_length: self.tendon_slack_length(), max_isometric_force: self.max_isometric_force() }
    }

    /// Tendon stiffness [N/m]: K_SE for the course model; for Millard the slope of the tendon
    /// curve's linear region, F0·fT'/l_ts (infinite for a rigid tendon).
    pub fn tendon_stiffness(&self) -> f64 {
        match &self.model {
            Model::Course(p) => p.k_se,
            Model::Huxley(p) => p.k_se,
            Model::Millard(m) if m.params.rigid_tendon => f64::INFINITY,
            Model::Millard(m) => musculotendon::Millard::new(m.params).linear_tendon_stiffness(),
        }
    }

    /// The scenario with the tendon stiffness set to `stiffness` [N/m] (see
    /// [`Scenario::tendon_stiffness`]). For Millard this sets the tendon strain at F0: OpenSim's
    /// tendon curve has the slope 1.375/ε0 (F0 per l_ts) in its linear region, so
    /// ε0 = 1.375·F0/(K·l_ts). Validated like any other edit.
    pub fn with_tendon_stiffness(&self, stiffness: f64) -> Result<Scenario> {
        match &self.model {
            Model::Course(_) | Model::Huxley(_) => self.with_number("model.k_se", stiffness),
            Model::Millard(m) => {
                let p = &m.params;
                let strain = crate::curves::millard::TENDON_STIFFNESS_TIMES_STRAIN * p.max_isometric_force / (stiffness * p.tendon_slack_length);
                self.with_number("model.tendon_strain_at_one_norm_force", strain)
            }
        }
    }

    /// The complete scenario as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    pub fn to_value(&self) -> Value {
        // through the JSON text rather than `serde_json::to_value`: the scenario's `Serialize` is
        // then instantiated for one serializer only (the text one, which every JS result uses),
        // not a second time for `Value` (~10 KB of wasm). The same value: every field is finite
        // (validated) and the text keeps each f64 exact (float_roundtrip).
        serde_json::to_string(self).ok().and_then(|text| serde_json::from_str(&text).ok()).unwrap_or(Value::Null)
    }

    /// Read and validate scenario JSON text.
    pub fn from_json(text: &str) -> Result<Scenario> {
        // guard against absurd input before parsing
        if text.len() > 1_000_000 {
            return Err(Error::InvalidField {
                field: "scenario".into(),
                value: format!("{} bytes", text.len()),
                unit: "",
                allowed: "must be at most 1000000 bytes of JSON".into(),
            });
        }
        let value: Value = serde_json::from_str(text).map_err(|e| Error::Json { message: e.to_string() })?;
        Scenario::from_value(&value)
    }

    /// Read and validate an already-parsed JSON value.
    pub fn from_value(value: &Value) -> Result<Scenario> {
        let mut root = ObjectReader::new("", value)?;
        let schema = root.string("schema", SCHEMA_VERSION, 64)?;
        if schema != SCHEMA_VERSION {
            return Err(Error::InvalidField {
                field: "schema".into(),
                value: format!("\"{schema}\""),
                unit: "",
                allowed: format!("must be \"{SCHEMA_VERSION}\""),
            });
        }
        let name = root.string("name", "", 200)?;
        let model = read_model(&mut root.child("model", "an object with \"type\": \"course\", \"millard\" or \"huxley\"")?)?;
        let system = read_system(&mut root.child("system", "an object with \"type\": \"isometric\", \"mass\" or \"suspended\"")?, &model)?;
        let default_integrator = match model {
            Model::Course(_) => Integrator::Euler { dt: 0.001 },
            Model::Millard(_) => Integrator::Dopri45 { tolerance: 1e-7, max_step: None },
            Model::Huxley(_) => HUXLEY_INTEGRATOR,
        };
        let integrator = match root.optional_child("integrator")? {
            Some(mut reader) => read_integrator(&mut reader)?,
            None => default_integrator,
        };
        let (default_t_end, default_stop) = match (&model, &system) {
            (Model::Course(_) | Model::Huxley(_), System::Mass { .. }) => (2.0, Some(0.6)),
            (Model::Course(_) | Model::Huxley(_), _) => (1.0, Some(0.6)),
            (Model::Millard(_), _) => (0.5, None),
        };
        let t_end = root.number("t_end", default_t_end, "s", Range::above(0.0, 1e4))?;
        let output_dt = root.optional_number("output_dt", "s", Range::above(0.0, 1e4))?;
        // a fixed-step run writes every k-th step: an interval between multiples would be rounded
        if let (Some(interval), Integrator::Euler { dt } | Integrator::Rk4 { dt }) = (output_dt, integrator) {
            let steps = interval / dt;
            if steps < 1.0 - 1e-9 || (steps - steps.round()).abs() > 1e-9 * steps {
                let nearest = (steps.floor().max(1.0) * dt, (steps.floor() + 1.0).max(2.0) * dt);
                return Err(root.error("output_dt", interval, "s", format!(
                    "must be a whole multiple of integrator.dt = {} s (a row every k-th step), such as {} or {} s",
                    format_number(dt), format_number(round_to_digits(nearest.0, 12)), format_number(round_to_digits(nearest.1, 12))
                )));
            }
        }
        // absent means the model's default; an explicit null means never stop on length
        let stop_present = root.has_key("stop_norm_muscle_length");
        let stop_value = root.optional_number("stop_norm_muscle_length", "× optimal length", Range::below(0.0, 10.0))?;
        let stop_norm_muscle_length = if stop_present { stop_value } else { default_stop };
        let max_steps = root.integer("max_steps", MAX_STEPS_LIMIT, 1, MAX_STEPS_LIMIT)?;
        root.finish()?;

        let scenario = Scenario { schema, name, model, system, integrator, t_end, output_dt, stop_norm_muscle_length, max_steps };
        scenario.check_sizes()?;
        Ok(scenario)
    }

    /// Cross-field limits: run length against step size, and the number of output rows.
    fn check_sizes(&self) -> Result<()> {
        let t_end = format_number(self.t_end);
        let too_many = |field: &str, value: String, unit: &'static str, count: f64, what: &str, limit: u64, advice: String| Error::InvalidField {
            field: field.into(),
            value,
            unit,
            allowed: format!(
                "t_end = {t_end} s would need {} {what}; at most {} are allowed, so {advice}",
                format_number(count.ceil()),
                format_number(limit as f64)
            ),
        };

        if let Integrator::Euler { dt } | Integrator::Rk4 { dt } = self.integrator {
            let steps = self.t_end / dt;
            if steps > MAX_STEPS_LIMIT as f64 {
                return Err(too_many("integrator.dt", format_number(dt), "s", steps, "steps", MAX_STEPS_LIMIT, "use a larger integrator.dt or a shorter t_end".into()));
            }
        }
        // the rows written: every output_dt, or (null) every fixed step or every 0.5 ms (dopri45)
        // (fixed steps write every round(output_dt/dt)-th step, so count those too)
        let rows = match self.integrator {
            Integrator::Euler { dt } | Integrator::Rk4 { dt } => {
                let steps = (self.t_end / dt - 1e-9).ceil().max(1.0);
                let written = (steps / self.output_dt.map_or(1.0, |o| (o / dt).round().max(1.0))).ceil();
                written.max(self.output_dt.map_or(0.0, |o| self.t_end / o))
            }
            Integrator::Dopri45 { .. } => self.t_end / self.output_dt.unwrap_or(DEFAULT_ADAPTIVE_OUTPUT_DT),
        };
        if rows > MAX_OUTPUT_ROWS as f64 {
            let at_least = format_number(self.t_end / MAX_OUTPUT_ROWS as f64);
            return Err(match (self.output_dt, self.integrator) {
                // a row every fixed step: the step is what the user chose (the page has no output_dt)
                (None, Integrator::Euler { dt } | Integrator::Rk4 { dt }) => {
                    // output_dt must be a whole number of steps
                    let interval = format_number(round_to_digits((self.t_end / MAX_OUTPUT_ROWS as f64 / dt).ceil() * dt, 12));
                    too_many(
                        "integrator.dt", format_number(dt), "s", rows, "output rows (one a step)", MAX_OUTPUT_ROWS,
                        format!("use a dt of at least {at_least} s, a shorter t_end, or an output_dt of at least {interval} s (a row every k-th step)"),
                    )
                }
                _ => {
                    let (value, unit) = self.output_dt.map_or(("null".to_string(), ""), |o| (format_number(o), "s"));
                    too_many("output_dt", value, unit, rows, "output rows", MAX_OUTPUT_ROWS, format!("set output_dt to at least {at_least} s or use a shorter t_end"))
                }
            });
        }
        Ok(())
    }

    /// Apply `key=value` overrides (the CLI's `--set`). `key` is a short alias
    /// (see [`SET_ALIASES`]) or a dotted path such as `model.k_se`. `value` is JSON
    /// (numbers, true/false, null, quoted or bare strings).
    pub fn with_overrides<S: AsRef<str>>(&self, assignments: &[S]) -> Result<Scenario> {
        let mut value = self.to_value();
        for assignment in assignments {
            let assignment = assignment.as_ref();
            let parts = assignment.split_once('=').filter(|(key, _)| {
                let key = key.trim();
                !key.is_empty() && key.split('.').all(|part| !part.is_empty())
            });
            let Some((key, raw)) = parts else {
                return Err(Error::InvalidField {
                    field: "--set".into(),
                    value: format!("\"{assignment}\""),
                    unit: "",
                    allowed: "must have the form key=value with a key such as k_se or model.k_se, e.g. k_se=10000".into(),
                });
            };
            // the tendon stiffness [N/m] of either model is a derived setting, made by the core
            if key.trim() == crate::sweep::TENDON_STIFFNESS_KEY {
                let stiffness = raw.trim().parse::<f64>().map_err(|_| Error::InvalidField {
                    field: "--set".into(),
                    value: format!("\"{assignment}\""),
                    unit: "N/m",
                    allowed: "tendon_stiffness must be a number in N/m".into(),
                })?;
                value = Scenario::from_value(&value)?.with_tendon_stiffness(stiffness)?.to_value();
                continue;
            }
            let numeric = is_numeric_field(&value, &resolve_alias(key.trim(), &value));
            let parsed: Value = serde_json::from_str(raw.trim()).unwrap_or_else(|_| if numeric { text_or_overflow(raw.trim()) } else { Value::String(raw.trim().to_string()) });
            set_override(&mut value, key.trim(), parsed, || assignment.to_string())?;
        }
        Scenario::from_value(&value)
    }

    /// A scenario from `value` (this scenario's JSON, made once by the caller) with each
    /// `(key, number)` set, validated once: a map's point, without JSON text.
    pub fn value_with_numbers(value: &Value, sets: &[(&str, f64)]) -> Result<Scenario> {
        let mut value = value.clone();
        for &(key, number) in sets {
            let json = serde_json::Number::from_f64(number).map_or_else(|| Value::String(number.to_string()), Value::Number);
            set_override(&mut value, key.trim(), json, || format!("{key}={number:?}"))?;
        }
        Scenario::from_value(&value)
    }

    /// The scenario with the field `key` (as in [`Scenario::with_overrides`]) set to `number`:
    /// what a sweep does at each point, without writing and re-reading `key=value` text.
    pub fn with_number(&self, key: &str, number: f64) -> Result<Scenario> {
        let mut value = self.to_value();
        // a non-finite number stays text, as `--set k_se=NaN` would, so the validator names it
        let json = serde_json::Number::from_f64(number).map_or_else(|| Value::String(number.to_string()), Value::Number);
        set_override(&mut value, key.trim(), json, || format!("{key}={number:?}"))?;
        Scenario::from_value(&value)
    }
}

/// Whether the field at dotted `path` holds a number (or null, or nothing yet) rather than text
/// or an object: only there is `1e400` a number too large rather than text.
fn is_numeric_field(scenario: &Value, path: &str) -> bool {
    let pointer = format!("/{}", path.replace('.', "/"));
    matches!(scenario.pointer(&pointer), None | Some(Value::Null | Value::Number(_)))
}

/// A `--set` value that is not JSON, for a numeric field: text, except a number too large for
/// f64 (`1e400`), which is the infinity it rounds to, so that the validator reports it as out of
/// range and not as text.
fn text_or_overflow(raw: &str) -> Value {
    match raw.parse::<f64>() {
        Ok(x) if x.is_infinite() && raw.bytes().any(|b| b.is_ascii_digit()) => Value::String(if x > 0.0 { "Infinity" } else { "-Infinity" }.into()),
        _ => Value::String(raw.to_string()),
    }
}

/// Set the field `key` (an alias or a dotted path) of a scenario's JSON; `assignment` gives
/// the `key=value` text for the message if it cannot be set.
fn set_override(value: &mut Value, key: &str, new: Value, assignment: impl Fn() -> String) -> Result<()> {
    let path = resolve_alias(key, value);
    set_path(value, &path, new).map_err(|reason| Error::InvalidField {
        field: "--set".into(),
        value: format!("\"{}\"", assignment()),
        unit: "",
        allowed: format!("cannot set {path}: {reason}"),
    })?;
    if path == "integrator.method" {
        keep_only_the_methods_fields(value);
    }
    Ok(())
}

/// The fields each integrator method takes besides `method`.
const METHOD_FIELDS: [(&str, &[&str]); 3] = [("euler", &["dt"]), ("rk4", &["dt"]), ("dopri45", &["tolerance", "max_step"])];

/// After `--set method=…`: drop the integrator fields the new method does not take, so that
/// switching a fixed-step preset to dopri45 does not leave it a `dt` that dopri45 rejects (and
/// the new method's defaults apply). An unknown method is left for the validator to name.
fn keep_only_the_methods_fields(scenario: &mut Value) {
    let Some(Value::Object(integrator)) = scenario.get_mut("integrator") else { return };
    let method = integrator.get("method").and_then(Value::as_str).unwrap_or_default().to_string();
    if let Some((_, fields)) = METHOD_FIELDS.iter().find(|(name, _)| *name == method) {
        // (rebuilt by inserts rather than `retain`ed: removal from serde_json's map grows the wasm)
        for (key, value) in std::mem::take(integrator) {
            if key == "method" || fields.contains(&key.as_str()) {
                integrator.insert(key, value);
            }
        }
        // a fixed step writes every step unless output_dt is set after the method (an adaptive
        // preset's 0.5 ms grid is no whole multiple of the default 1 ms step)
        if fields.contains(&"dt") {
            if let Value::Object(root) = scenario {
                root.insert("output_dt".into(), Value::Null);
            }
        }
    }
}

/// Short `--set` keys and the field each one sets.
pub const SET_ALIASES: [(&str, &str); 19] = [
    ("tau", "model.tau"),
    ("k_se", "model.k_se"),
    ("f0", "model.max_isometric_force"),
    ("lo", "model.optimal_length"),
    ("hill_a", "model.hill_a"),
    ("hill_b", "model.hill_b"),
    ("mass", "system.mass"),
    ("gravity", "system.gravity"),
    ("dt", "integrator.dt"),
    ("tolerance", "integrator.tolerance"),
    ("method", "integrator.method"),
    ("t_end", "t_end"),
    ("output_dt", "output_dt"),
    ("fiber_damping", "model.fiber_damping"),
    ("rigid_tendon", "model.rigid_tendon"),
    ("pennation", "model.pennation_angle_at_optimal"),
    ("tau_act", "model.tau_act"),
    ("tau_deact", "model.tau_deact"),
    ("initial_activation", "model.initial_activation"),
];

fn resolve_alias(key: &str, scenario: &Value) -> String {
    // (`get`s rather than `pointer("/model/type")`: the pointer parser is ~3 KB of wasm)
    let is_millard = scenario.get("model").and_then(|m| m.get("type")).and_then(Value::as_str) == Some("millard");
    match key {
        // the same physical parameter has the model's own field name
        "f0" => "model.max_isometric_force".into(),
        "lo" if is_millard => "model.optimal_fiber_length".into(),
        "tendon_strain" => "model.tendon_strain_at_one_norm_force".into(),
        // OpenSim's name of a Millard field set under hillsim's (the scenario holds that one)
        _ if is_millard && key.strip_prefix("model.").is_some_and(|k| crate::muscles::millard::OPENSIM_NAMES.iter().any(|(theirs, _)| *theirs == k)) => {
            let k = &key["model.".len()..];
            let ours = crate::muscles::millard::OPENSIM_NAMES.iter().find(|(theirs, _)| *theirs == k).map_or(k, |(_, ours)| ours);
            format!("model.{ours}")
        }
        _ => SET_ALIASES.iter().find(|(alias, _)| *alias == key).map(|(_, path)| path.to_string()).unwrap_or_else(|| key.to_string()),
    }
}

/// Set the dotted `path` in `root`, creating objects on the way; the reason when a part of
/// the path is not an object.
fn set_path(root: &mut Value, path: &str, new_value: Value) -> std::result::Result<(), String> {
    let mut node = root;
    let parts: Vec<&str> = path.split('.').collect();
    for (i, part) in parts.iter().enumerate() {
        // an element of a pair field (system.insertion.0): only the last part, in range
        if let (Value::Array(items), true) = (&mut *node, i + 1 == parts.len()) {
            let index = part.parse::<usize>().ok().filter(|&k| k < items.len()).ok_or_else(|| format!("{} has {} elements: give an index from 0 to {}", parts[..i].join("."), items.len(), items.len().saturating_sub(1)))?;
            items[index] = new_value;
            return Ok(());
        }
        let Value::Object(map) = node else {
            // e.g. model.tau.x: model.tau is a number, it has no fields
            return Err(format!("{} is {}, not an object with fields", parts[..i].join("."), crate::schema::type_name(node)));
        };
        if i + 1 == parts.len() {
            map.insert(part.to_string(), new_value);
            return Ok(());
        }
        node = map.entry(part.to_string()).or_insert_with(|| Value::Object(Default::default()));
    }
    Ok(())
}


// ---- readers ---------------------------------------------------------------------------------

fn read_model(reader: &mut ObjectReader) -> Result<Model> {
    let model = match reader.tag("type", &MODEL_TYPES)? {
        "course" => Model::Course(CourseParams::read(reader)?),
        "huxley" => Model::Huxley(HuxleyParams::read(reader)?),
        _ => Model::Millard(MillardModel::read(reader)?),
    };
    reader.finish()?;
    Ok(model)
}

fn read_system(reader: &mut ObjectReader, model: &Model) -> Result<System> {
    let length_range = Range::above(0.0, 100.0);
    let mass_range = Range::closed(1e-3, 1e5);
    let system = match reader.tag("type", &SYSTEM_TYPES)? {
        "isometric" => System::Isometric { musculotendon_length: reader.optional_number("musculotendon_length", "m", length_range)? },
        "mass" => System::Mass {
            mass: reader.number("mass", 5.0, "kg", mass_range)?,
            initial_musculotendon_length: reader.optional_number("initial_musculotendon_length", "m", length_range)?,
        },
        "suspended" => System::Suspended {
            mass: reader.number("mass", 2.0, "kg", mass_range)?,
            gravity: reader.number("gravity", 9.81, "m/s²", Range::closed(0.0, 100.0))?,
        },
        "hinge" => System::Hinge(crate::systems::hinge::HingeSpec::read(reader)?),
        "path" => System::Path { length: crate::systems::path::LengthProgram::read(&mut reader.child("length", "an object with \"type\": \"sine\" or \"points\"")?)? },
        _ => System::Isotonic(crate::systems::isotonic::IsotonicSpec::read(reader)?),
    };
    if let System::Hinge(spec) = &system {
        // the path at the initial angle must suit the muscle, as a fixed length must
        let length = spec.geometry(spec.initial_angle).length;
        return check_path_length(reader, model, "initial_angle", length).map_err(|e| match e {
            Error::InvalidField { allowed, .. } => reader.error(
                "initial_angle",
                spec.initial_angle,
                "rad",
                format!("gives a musculotendon path of {} m with this origin and insertion, which {allowed}", format_number(round_to_digits(length, 6))),
            ),
            other => other,
        }).and_then(|_| reader.finish()).map(|_| system);
    }
    // a fixed path length, checked against the model: the field and the length
    let fixed_length = match system {
        System::Isometric { musculotendon_length: Some(l) } => Some(("musculotendon_length", l)),
        System::Mass { initial_musculotendon_length: Some(l), .. } => Some(("initial_musculotendon_length", l)),
        System::Isotonic(crate::systems::isotonic::IsotonicSpec { musculotendon_length: Some(l), .. }) => Some(("musculotendon_length", l)),
        System::Path { ref length } => Some(("length", length.at(0.0).length)),
        _ => None,
    };
    if let Some((key, l)) = fixed_length {
        check_path_length(reader, model, key, l)?;
    }
    reader.finish()?;
    Ok(system)
}

/// A path length `l` [m] given by the system's field `key`, checked against the model.
fn check_path_length(reader: &ObjectReader, model: &Model, key: &str, l: f64) -> Result<()> {
    let fixed_length = Some((key, l));
    if let (Some((key, l)), Model::Course(p)) = (fixed_length, model) {
        // the course muscle starts at its optimal length: a shorter path would give the tendon a negative length
        if l <= p.optimal_length {
            return Err(reader.error(key, l, "m", format!(
                "must be greater than model.optimal_length = {} m (the muscle starts at its optimal length, so a shorter path leaves the tendon a negative length)",
                format_number(p.optimal_length)
            )));
        }
        // the force state (tendon force) cannot represent a slack tendon: the muscle length would
        // be tied to the path (l_MT − l_slack − F/K) instead of starting at Lo
        let taut_length = p.optimal_length + p.tendon_slack_length;
        if p.force_state && l < taut_length * (1.0 - 1e-12) {
            return Err(Error::InvalidField {
                field: "model.force_state".into(),
                value: "true".into(),
                unit: "",
                allowed: format!(
                    "must be false when the tendon starts slack (system.{key} = {} m is below optimal_length + tendon_slack_length = {} m): the force-state formulation cannot represent a slack tendon; use the length state",
                    format_number(l),
                    format_number(round_to_digits(taut_length, 12))
                ),
            });
        }
    }
    // the Huxley fiber takes up the slack: the path must be longer than the tendon
    if let (Some((key, l)), Model::Huxley(p)) = (fixed_length, model) {
        let shortest = p.tendon_slack_length + 0.05 * p.optimal_length;
        if l <= shortest {
            return Err(reader.error(key, l, "m", format!(
                "must be greater than model.tendon_slack_length + 0.05·model.optimal_length = {} m (the fiber takes up the rest of the path)",
                format_number(round_to_digits(shortest, 12))
            )));
        }
    }
    // a fixed length must leave room for the fiber
    if let (Some((key, l)), Model::Millard(m)) = (fixed_length, model) {
        let p = &m.params;
        let min_length = p.tendon_slack_length * 0.5 + musculotendon::minimum_fiber_length(p) * 1.0001;
        if p.rigid_tendon && l <= p.tendon_slack_length + musculotendon::minimum_fiber_length(p) {
            return Err(reader.error(key, l, "m", format!(
                "must exceed tendon_slack_length + minimum fiber length = {} m for a rigid tendon",
                format_number(p.tendon_slack_length + musculotendon::minimum_fiber_length(p))
            )));
        }
        if l < min_length {
            return Err(reader.error(key, l, "m", format!("must be at least {} m for this muscle", format_number(min_length))));
        }
    }
    Ok(())
}

fn read_integrator(reader: &mut ObjectReader) -> Result<Integrator> {
    let integrator = match reader.tag("method", &INTEGRATOR_METHODS)? {
        "euler" => Integrator::Euler { dt: reader.number("dt", 0.001, "s", Range::closed(1e-7, 1.0))? },
        "rk4" => Integrator::Rk4 { dt: reader.number("dt", 0.001, "s", Range::closed(1e-7, 1.0))? },
        _ => Integrator::Dopri45 {
            tolerance: reader.number("tolerance", 1e-7, "", Range::closed(1e-13, 1e-2))?,
            max_step: reader.optional_number("max_step", "s", Range::closed(1e-7, 1e4))?,
        },
    };
    reader.finish()?;
    Ok(integrator)
}

// ---- the schema, described ------------------------------------------------------------------

/// Everything the page needs to know about the schema without repeating it: each model's,
/// system's, integrator's and excitation's fields (default, unit, range), the complete default
/// scenario of each model and system, the presets, the `--set` keys, the columns, and the codes
/// of warnings and stop reasons.
#[derive(Clone, Debug, Serialize)]
pub struct SchemaInfo {
    pub schema: &'static str,
    pub models: Vec<PartInfo>,
    pub systems: Vec<PartInfo>,
    pub integrators: Vec<PartInfo>,
    pub excitations: Vec<PartInfo>,
    /// The complete scenario with nothing but the model and system types given.
    pub defaults: Vec<DefaultScenario>,
    pub presets: Vec<PresetInfo>,
    pub set_aliases: Vec<(&'static str, &'static str)>,
    pub columns: Vec<crate::output::Column>,
    pub warning_codes: Vec<crate::output::WarningCode>,
    pub stop_reasons: Vec<(crate::output::StopReason, &'static str)>,
}

/// One kind of model, system, integrator or excitation and the fields it takes.
#[derive(Clone, Debug, Serialize)]
pub struct PartInfo {
    /// Its tag (`type`, or `method` for integrators).
    pub name: &'static str,
    pub fields: Vec<crate::schema::FieldInfo>,
}

#[derive(Clone, Debug, Serialize)]
pub struct DefaultScenario {
    pub model: &'static str,
    pub system: &'static str,
    pub scenario: Scenario,
    /// Every field read, with its path from the scenario's root.
    pub fields: Vec<crate::schema::FieldInfo>,
}

#[derive(Clone, Debug, Serialize)]
pub struct PresetInfo {
    pub name: &'static str,
    pub scenario: Scenario,
}

/// Model, system, integrator and excitation tags, as the readers take them.
pub const MODEL_TYPES: [&str; 3] = ["course", "millard", "huxley"];

/// Huxley's model's default integrator: RK4 at 1 ms (its kinetic rates reach g2 ≈ 200/s,
/// where forward Euler's error is a few per cent).
pub const HUXLEY_INTEGRATOR: Integrator = Integrator::Rk4 { dt: 0.001 };
pub const SYSTEM_TYPES: [&str; 6] = ["isometric", "mass", "suspended", "hinge", "path", "isotonic"];
pub const INTEGRATOR_METHODS: [&str; 3] = ["euler", "rk4", "dopri45"];
pub const EXCITATION_TYPES: [&str; 3] = ["step", "ramp", "pulse_train"];

/// The schema described (see [`SchemaInfo`]).
pub fn schema_info() -> SchemaInfo {
    let mut defaults = Vec::new();
    for model in MODEL_TYPES {
        for system in SYSTEM_TYPES {
            let value = object(vec![("model", tagged("type", model)), ("system", tagged("type", system))]);
            let mut scenario = None;
            let fields = fields_read(value, &mut |v| Scenario::from_value(v).map(|s| scenario = Some(s)));
            if let Some(scenario) = scenario {
                defaults.push(DefaultScenario { model, system, scenario, fields });
            }
        }
    }
    SchemaInfo {
        schema: SCHEMA_VERSION,
        models: parts("type", &MODEL_TYPES, &|v| ObjectReader::new("model", v).and_then(|mut r| read_model(&mut r)).map(drop)),
        systems: parts("type", &SYSTEM_TYPES, &|v| ObjectReader::new("system", v).and_then(|mut r| read_system(&mut r, &Model::Course(CourseParams::default()))).map(drop)),
        integrators: parts("method", &INTEGRATOR_METHODS, &|v| ObjectReader::new("integrator", v).and_then(|mut r| read_integrator(&mut r)).map(drop)),
        excitations: parts("type", &EXCITATION_TYPES, &|v| ObjectReader::new("model.excitation", v).and_then(|mut r| Excitation::read(&mut r)).map(drop)),
        defaults,
        presets: PRESET_NAMES.iter().filter_map(|&name| Scenario::preset(name).ok().map(|scenario| PresetInfo { name, scenario })).collect(),
        set_aliases: SET_ALIASES.to_vec(),
        columns: crate::output::all_columns(),
        warning_codes: crate::output::WarningCode::ALL.to_vec(),
        stop_reasons: crate::output::StopReason::ALL.iter().map(|&s| (s, s.describe())).collect(),
    }
}

// (the helpers below are out of line and take `dyn` readers: inlined or generic, each part's
// map inserts, drops and catalog were another copy in the wasm)

/// Each tag's part: the fields `read` asks for in `{key: tag}`.
#[inline(never)]
fn parts(key: &str, tags: &[&'static str], read: &dyn Fn(&Value) -> Result<()>) -> Vec<PartInfo> {
    tags.iter().map(|&name| PartInfo { name, fields: fields_read(tagged(key, name), &mut |v| read(v)) }).collect()
}

/// The fields `read` asks for in `value` (see [`crate::schema::catalog`]); its result is dropped.
#[inline(never)]
fn fields_read(value: Value, read: &mut dyn FnMut(&Value) -> Result<()>) -> Vec<crate::schema::FieldInfo> {
    let (_, fields) = crate::schema::catalog(|| read(&value));
    fields
}

/// `{key: tag}`.
#[inline(never)]
fn tagged(key: &str, tag: &str) -> Value {
    object(vec![(key, Value::from(tag))])
}

/// An object of these entries.
#[inline(never)]
fn object(entries: Vec<(&str, Value)>) -> Value {
    // (inserted one by one: collecting into the map would bring in a sort)
    let mut map = serde_json::Map::new();
    for (key, value) in entries {
        map.insert(key.to_string(), value);
    }
    Value::Object(map)
}
