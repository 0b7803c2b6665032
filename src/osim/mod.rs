//! OpenSim model files (.osim): the muscles a model holds, and each
//! `Millard2012EquilibriumMuscle` as a hillsim model, with every property the file gives and
//! OpenSim's default where it gives none.
//!
//! Read: OpenSim 4.x documents (`Version="4xxxx"`) and 3.x ones (`Version="3xxxx"`, e.g.
//! Rajagopal 2015); a Millard muscle's properties have the same names in both. As OpenSim does,
//! a property a muscle does not give is taken from the file's `<defaults>` block when that has
//! it, and from OpenSim's own default otherwise. Other muscle types (Thelen2003Muscle,
//! DeGrooteFregly2016Muscle, ...) are listed, as not supported. The muscle's path (its path
//! points, wrapping, the bodies) is not read: the system gives the path.
//!
//! hillsim is stricter than OpenSim about what it reads. OpenSim takes text that is no number
//! as its default without a word (`abc` as 0.1, `0,2` as 0): here it is an error that names the
//! muscle and the property (`soleus_r/optimal_fiber_length: "abc" is not a number`), as is an
//! empty value, a non-finite one, a value outside hillsim's range for the field, and a muscle
//! without its maximum isometric force, optimal fiber length or tendon slack length (OpenSim
//! would use 1000 N, 0.1 m, 0.2 m). What OpenSim refuses is refused too: the curve properties it
//! cannot build a curve from, a partial set of a curve's optional properties, a `min_control`
//! below `minimum_activation`.
//!
//! The default activation is clamped into [minimum_activation, 1], as OpenSim's `setActivation`
//! does; OpenSim's default is 0.05 (hillsim's own scenario default is 0.01).

use crate::error::{Error, Result};
use crate::muscles::millard::MillardModel;
use crate::scenario::{Model, Scenario, System};
use crate::schema::ObjectReader;
use roxmltree::{Document, Node, ParsingOptions};
use serde::Serialize;
use serde_json::{Map, Value};

/// The largest file read [bytes] (full-body models with all their geometry are a few MB).
pub const MAX_FILE_BYTES: usize = 32 << 20;
/// The most XML nodes read (elements, text and comments; gait2392 has ~35 000).
const MAX_NODES: u32 = 4_000_000;
/// The muscle type hillsim runs.
pub const MILLARD: &str = "Millard2012EquilibriumMuscle";
/// OpenSim's default `default_activation` of a Millard muscle.
const OPENSIM_DEFAULT_ACTIVATION: f64 = 0.05;
/// OpenSim's default `min_control` of a Millard muscle (its default minimum activation).
const OPENSIM_DEFAULT_MIN_CONTROL: f64 = 0.01;

/// A model file's muscles.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OsimFile {
    /// The `<Model name="...">`.
    pub model_name: String,
    /// The document's `Version` (30000, 40000, ...), when it gives one.
    pub version: Option<u32>,
    pub muscles: Vec<OsimMuscle>,
}

/// One muscle of a model file.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OsimMuscle {
    pub name: String,
    /// Its OpenSim type, e.g. `Millard2012EquilibriumMuscle`, `Thelen2003Muscle`.
    #[serde(rename = "type")]
    pub kind: String,
    /// Whether hillsim runs it: a Millard muscle whose properties hillsim reads.
    pub supported: bool,
    /// Why it is not supported (its type, or the first property refused).
    pub error: Option<String>,
    /// The model (a scenario's `model` object) when supported.
    pub model: Option<Model>,
    /// The error behind `error`, as [`OsimMuscle::millard`] returns it.
    #[serde(skip)]
    refusal: Option<Error>,
}

impl OsimMuscle {
    /// The Millard model, or the error that names why there is none.
    pub fn millard(&self) -> Result<&MillardModel> {
        match &self.model {
            Some(Model::Millard(m)) => Ok(m),
            _ => Err(self.refusal.clone().unwrap_or_else(|| Error::Osim { field: self.name.clone(), message: "is not supported".into() })),
        }
    }
}

impl OsimFile {
    /// The muscle named `name`, or an error naming it and the file's muscles.
    pub fn muscle(&self, name: &str) -> Result<&OsimMuscle> {
        self.muscles.iter().find(|m| m.name == name).ok_or_else(|| {
            let names: Vec<&str> = self.muscles.iter().map(|m| m.name.as_str()).collect();
            let listed = if names.is_empty() {
                "the file has no muscles".to_string()
            } else if names.len() <= 12 {
                format!("its muscles: {}", names.join(", "))
            } else {
                format!("its {} muscles include {}, …", names.len(), names[..12].join(", "))
            };
            Error::Osim { field: shown(name), message: format!("no muscle of that name in the file ({listed})") }
        })
    }
}

/// Read a model file's text: its muscles, each Millard one with its properties.
pub fn read(text: &str) -> Result<OsimFile> {
    let file_error = |message: String| Error::Osim { field: "file".into(), message };
    if text.len() > MAX_FILE_BYTES {
        return Err(file_error(format!("is {} bytes: at most {} bytes are read", text.len(), MAX_FILE_BYTES)));
    }
    let options = ParsingOptions { allow_dtd: false, nodes_limit: MAX_NODES, ..ParsingOptions::default() };
    let document = Document::parse_with_options(text, options).map_err(|e| file_error(format!("is not well-formed XML: {e}")))?;
    let root = document.root_element();
    let model = if root.has_tag_name("Model") { Some(root) } else { root.children().find(|n| n.has_tag_name("Model")) };
    let Some(model) = model else {
        return Err(file_error(format!("is not an OpenSim model: its root is <{}>, with no <Model> in it", root.tag_name().name())));
    };
    let version = root.attribute("Version").and_then(|v| v.trim().parse().ok());
    let defaults = model.children().find(|n| n.has_tag_name("defaults"));
    let mut muscles = Vec::new();
    collect_muscles(model, defaults, &mut muscles);
    Ok(OsimFile { model_name: model.attribute("name").unwrap_or_default().to_string(), version, muscles })
}

/// The muscle `name` of a model file's text as a complete scenario: the preset's (or, without
/// one, an isometric contraction at l_opt·cos φ_opt + l_ts) with the muscle as its model.
pub fn scenario(text: &str, muscle: &str, preset: Option<&str>) -> Result<Scenario> {
    let file = read(text)?;
    let found = file.muscle(muscle)?;
    let model = found.millard()?;
    let base = match preset {
        Some(name) => Scenario::preset(name)?,
        None => Scenario::preset("millard-isometric")?,
    };
    let mut value = base.to_value();
    value["model"] = serde_json::to_value(Model::Millard(model.clone())).unwrap_or(Value::Null);
    if preset.is_none() {
        let p = &model.params;
        let length = p.optimal_fiber_length * p.pennation_angle_at_optimal.cos() + p.tendon_slack_length;
        value["system"] = serde_json::to_value(System::Isometric { musculotendon_length: Some(length) }).unwrap_or(Value::Null);
    }
    let label = if file.model_name.is_empty() { found.name.clone() } else { format!("{} ({})", found.name, file.model_name) };
    value["name"] = Value::String(label.chars().take(200).collect());
    Scenario::from_value(&value)
}

/// Every muscle under `node` (not inside `<defaults>`, not inside another muscle), in file order.
fn collect_muscles(node: Node, defaults: Option<Node>, out: &mut Vec<OsimMuscle>) {
    // (an explicit stack, not recursion: the nesting depth is the file's to choose)
    let mut stack: Vec<Node> = node.children().filter(Node::is_element).collect();
    stack.reverse();
    while let Some(n) = stack.pop() {
        if n.has_tag_name("defaults") {
            continue;
        }
        let tag = n.tag_name().name();
        if is_muscle_type(tag) && n.attribute("name").is_some() {
            out.push(muscle(n, defaults));
            continue;
        }
        let first = stack.len();
        stack.extend(n.children().filter(Node::is_element));
        stack[first..].reverse();
    }
}

/// Whether an element's tag names an OpenSim muscle type (…Muscle, …Muscle_Deprecated).
fn is_muscle_type(tag: &str) -> bool {
    tag.ends_with("Muscle") || tag.ends_with("Muscle_Deprecated")
}

fn muscle(node: Node, defaults: Option<Node>) -> OsimMuscle {
    let name = node.attribute("name").unwrap_or_default().to_string();
    let kind = node.tag_name().name().to_string();
    if kind != MILLARD {
        let refusal = Error::Osim { field: name.clone(), message: format!("is a {kind}, which hillsim does not run (it runs {MILLARD} only)") };
        return OsimMuscle { name, kind, supported: false, error: Some(refusal.to_string()), model: None, refusal: Some(refusal) };
    }
    let defaults = defaults.and_then(|d| d.children().find(|n| n.has_tag_name(MILLARD)));
    match millard(node, defaults, &name) {
        Ok(model) => OsimMuscle { name, kind, supported: true, error: None, model: Some(Model::Millard(model)), refusal: None },
        Err(e) => OsimMuscle { name, kind, supported: false, error: Some(e.to_string()), model: None, refusal: Some(e) },
    }
}

/// How a property is read.
#[derive(Clone, Copy, PartialEq)]
enum Kind {
    /// A number that must be there (in the muscle or the defaults).
    Required,
    /// A number with OpenSim's default when absent.
    Number,
    /// A number that may be absent or empty (computed by OpenSim then).
    Optional,
    Boolean,
}

/// A Millard property: its path in the muscle element, its path in hillsim's model object
/// (dots for nesting), and how it is read.
struct Property {
    opensim: &'static [&'static str],
    hillsim: &'static str,
    kind: Kind,
}

const fn property(opensim: &'static [&'static str], hillsim: &'static str, kind: Kind) -> Property {
    Property { opensim, hillsim, kind }
}

/// Every property of `Millard2012EquilibriumMuscle` hillsim reads (all of them but
/// `default_fiber_length`, which the start's equilibrium replaces, and those of the path).
const PROPERTIES: &[Property] = &[
    property(&["max_isometric_force"], "max_isometric_force", Kind::Required),
    property(&["optimal_fiber_length"], "optimal_fiber_length", Kind::Required),
    property(&["tendon_slack_length"], "tendon_slack_length", Kind::Required),
    property(&["pennation_angle_at_optimal"], "pennation_angle_at_optimal", Kind::Number),
    property(&["max_contraction_velocity"], "max_contraction_velocity", Kind::Number),
    property(&["ignore_tendon_compliance"], "rigid_tendon", Kind::Boolean),
    property(&["ignore_activation_dynamics"], "ignore_activation_dynamics", Kind::Boolean),
    property(&["fiber_damping"], "fiber_damping", Kind::Number),
    property(&["default_activation"], "initial_activation", Kind::Number),
    property(&["activation_time_constant"], "tau_act", Kind::Number),
    property(&["deactivation_time_constant"], "tau_deact", Kind::Number),
    property(&["minimum_activation"], "minimum_activation", Kind::Number),
    property(&["maximum_pennation_angle"], "maximum_pennation_angle", Kind::Number),
    property(&["ActiveForceLengthCurve", "min_norm_active_fiber_length"], "active_force_length_curve.min_norm_active_fiber_length", Kind::Number),
    property(&["ActiveForceLengthCurve", "transition_norm_fiber_length"], "active_force_length_curve.transition_norm_fiber_length", Kind::Number),
    property(&["ActiveForceLengthCurve", "max_norm_active_fiber_length"], "active_force_length_curve.max_norm_active_fiber_length", Kind::Number),
    property(&["ActiveForceLengthCurve", "shallow_ascending_slope"], "active_force_length_curve.shallow_ascending_slope", Kind::Number),
    property(&["ActiveForceLengthCurve", "minimum_value"], "active_force_length_curve.minimum_value", Kind::Number),
    property(&["ForceVelocityCurve", "concentric_slope_at_vmax"], "force_velocity_curve.concentric_slope_at_vmax", Kind::Number),
    property(&["ForceVelocityCurve", "concentric_slope_near_vmax"], "force_velocity_curve.concentric_slope_near_vmax", Kind::Number),
    property(&["ForceVelocityCurve", "isometric_slope"], "force_velocity_curve.isometric_slope", Kind::Number),
    property(&["ForceVelocityCurve", "eccentric_slope_at_vmax"], "force_velocity_curve.eccentric_slope_at_vmax", Kind::Number),
    property(&["ForceVelocityCurve", "eccentric_slope_near_vmax"], "force_velocity_curve.eccentric_slope_near_vmax", Kind::Number),
    property(&["ForceVelocityCurve", "max_eccentric_velocity_force_multiplier"], "max_eccentric_force_multiplier", Kind::Number),
    property(&["ForceVelocityCurve", "concentric_curviness"], "force_velocity_curve.concentric_curviness", Kind::Number),
    property(&["ForceVelocityCurve", "eccentric_curviness"], "force_velocity_curve.eccentric_curviness", Kind::Number),
    property(&["FiberForceLengthCurve", "strain_at_zero_force"], "fiber_force_length_curve.strain_at_zero_force", Kind::Number),
    property(&["FiberForceLengthCurve", "strain_at_one_norm_force"], "fiber_force_length_curve.strain_at_one_norm_force", Kind::Number),
    property(&["FiberForceLengthCurve", "stiffness_at_low_force"], "fiber_force_length_curve.stiffness_at_low_force", Kind::Optional),
    property(&["FiberForceLengthCurve", "stiffness_at_one_norm_force"], "fiber_force_length_curve.stiffness_at_one_norm_force", Kind::Optional),
    property(&["FiberForceLengthCurve", "curviness"], "fiber_force_length_curve.curviness", Kind::Optional),
    property(&["TendonForceLengthCurve", "strain_at_one_norm_force"], "tendon_strain_at_one_norm_force", Kind::Number),
    property(&["TendonForceLengthCurve", "stiffness_at_one_norm_force"], "tendon_force_length_curve.stiffness_at_one_norm_force", Kind::Optional),
    property(&["TendonForceLengthCurve", "norm_force_at_toe_end"], "tendon_force_length_curve.norm_force_at_toe_end", Kind::Optional),
    property(&["TendonForceLengthCurve", "curviness"], "tendon_force_length_curve.curviness", Kind::Optional),
];

/// The curves whose three optional properties OpenSim takes together or not at all.
const OPTIONAL_SETS: [(&str, [&str; 3]); 2] = [
    ("FiberForceLengthCurve", ["stiffness_at_low_force", "stiffness_at_one_norm_force", "curviness"]),
    ("TendonForceLengthCurve", ["stiffness_at_one_norm_force", "norm_force_at_toe_end", "curviness"]),
];

/// The element at `path` under `node` (its first child of that tag at each step).
fn element<'a, 'input>(node: Node<'a, 'input>, path: &[&str]) -> Option<Node<'a, 'input>> {
    path.iter().try_fold(node, |n, tag| n.children().find(|c| c.has_tag_name(*tag)))
}

/// The text of an element (its text children, comments left out), trimmed.
fn text_of(node: Node) -> String {
    let text: String = node.children().filter(Node::is_text).filter_map(|t| t.text()).collect();
    text.trim().to_string()
}

/// A value as a message shows it: quoted, at most 40 characters.
fn shown(text: &str) -> String {
    let cut: String = text.chars().take(40).collect();
    let more = if text.chars().count() > 40 { "…" } else { "" };
    format!("{:?}", format!("{cut}{more}"))
}

/// A muscle's property text as a number: finite, or the reason it is none.
fn number(text: &str) -> std::result::Result<f64, String> {
    match text.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(format!("{} is not a finite number", shown(text))),
        Err(_) => Err(format!("{} is not a number", shown(text))),
    }
}

fn boolean(text: &str) -> std::result::Result<bool, String> {
    match text.to_ascii_lowercase().as_str() {
        "true" | "1" => Ok(true),
        "false" | "0" => Ok(false),
        _ => Err(format!("{} is not true or false", shown(text))),
    }
}

/// Set the dotted `path` of a JSON object.
fn set(object: &mut Map<String, Value>, path: &str, value: Value) {
    match path.split_once('.') {
        Some((head, rest)) => {
            let child = object.entry(head.to_string()).or_insert_with(|| Value::Object(Map::new()));
            if let Value::Object(map) = child {
                set(map, rest, value);
            }
        }
        None => {
            object.insert(path.to_string(), value);
        }
    }
}

/// A Millard muscle element (and the file's default Millard muscle) as a hillsim model.
fn millard(node: Node, defaults: Option<Node>, name: &str) -> Result<MillardModel> {
    let error = |opensim: &[&str], message: String| Error::Osim { field: format!("{name}/{}", opensim.join("/")), message };
    // the property's element: the muscle's, or the defaults'
    let find = |path: &[&str]| element(node, path).or_else(|| defaults.and_then(|d| element(d, path)));
    let mut model = Map::new();
    model.insert("type".into(), Value::String("millard".into()));
    let mut min_control = OPENSIM_DEFAULT_MIN_CONTROL;
    if let Some(e) = find(&["min_control"]) {
        min_control = number(&text_of(e)).map_err(|m| error(&["min_control"], m))?;
    }
    for p in PROPERTIES {
        let text = find(p.opensim).map(text_of);
        let value = match (p.kind, text) {
            (Kind::Required, None) => {
                return Err(error(p.opensim, "is missing: a muscle must give it (OpenSim would take its default without a word)".into()));
            }
            (Kind::Optional, None) => continue,
            (Kind::Optional, Some(t)) if t.is_empty() => continue,
            (_, None) => continue,
            (_, Some(t)) if t.is_empty() => return Err(error(p.opensim, "is empty: it needs a value".into())),
            (Kind::Boolean, Some(t)) => Value::Bool(boolean(&t).map_err(|m| error(p.opensim, m))?),
            (_, Some(t)) => Value::from(number(&t).map_err(|m| error(p.opensim, m))?),
        };
        set(&mut model, p.hillsim, value);
    }
    // a curve's optional properties: all or none
    for (curve, set_names) in OPTIONAL_SETS {
        let given: Vec<bool> = set_names.iter().map(|n| find(&[curve, n]).is_some_and(|e| !text_of(e).is_empty())).collect();
        if given.iter().any(|&g| g) && !given.iter().all(|&g| g) {
            let first = set_names[given.iter().position(|&g| g).unwrap_or(0)];
            let missing: Vec<&str> = set_names.iter().zip(&given).filter(|(_, &g)| !g).map(|(n, _)| *n).collect();
            return Err(error(&[curve, first], format!("is given without {}: OpenSim takes {} together or not at all", missing.join(" and "), set_names.join(", "))));
        }
    }
    // the activation starts where OpenSim's setActivation puts the default: in [a_min, 1]
    let a_min = model.get("minimum_activation").and_then(Value::as_f64).unwrap_or(0.01);
    let default_activation = model.get("initial_activation").and_then(Value::as_f64).unwrap_or(OPENSIM_DEFAULT_ACTIVATION);
    model.insert("initial_activation".into(), Value::from(default_activation.max(a_min).min(1.0)));
    let value = Value::Object(model);
    let parsed = ObjectReader::new("model", &value).and_then(|mut reader| {
        reader.tag("type", &["millard"])?;
        let m = MillardModel::read(&mut reader)?;
        reader.finish()?;
        Ok(m)
    });
    let model = parsed.map_err(|e| match e {
        Error::InvalidField { field, value, unit, allowed } => {
            let unit = if unit.is_empty() { String::new() } else { format!(" {unit}") };
            let path = opensim_path(field.strip_prefix("model.").unwrap_or(&field));
            Error::Osim { field: format!("{name}/{path}"), message: format!("{value}{unit} is not allowed: {allowed}") }
        }
        other => Error::Osim { field: name.to_string(), message: other.to_string() },
    })?;
    // OpenSim refuses a minimum control below the minimum activation (in either formulation)
    if min_control < model.params.minimum_activation {
        return Err(error(
            &["min_control"],
            format!("{min_control} is below minimum_activation = {}: OpenSim refuses the muscle (\"Minimum control cannot be less than minimum activation\")", model.params.minimum_activation),
        ));
    }
    Ok(model)
}

/// OpenSim's path of the property at hillsim's `path` in the model object.
fn opensim_path(path: &str) -> String {
    PROPERTIES.iter().find(|p| p.hillsim == path).map_or_else(|| path.replace('.', "/"), |p| p.opensim.join("/"))
}
