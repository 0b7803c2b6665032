//! OpenSim model files (.osim): the muscles a model holds, and each
//! `Millard2012EquilibriumMuscle` as a hillsim model, with every property the file gives and
//! OpenSim's default where it gives none.
//!
//! The XML is read by [`xml`], a small strict reader of its own. Each Millard muscle's properties
//! become a model object under OpenSim's names (which hillsim's model reader takes for its own
//! fields), validated as any scenario's model, complaints named in OpenSim's terms.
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
use crate::schema::format_number;
use serde::Serialize;
use serde_json::Value;
use xml::{Document, Element};

#[doc(hidden)]
pub mod xml;

/// The largest file read [bytes] (full-body models with all their geometry are a few MB).
pub const MAX_FILE_BYTES: usize = 32 << 20;
/// The most XML elements read (gait2392 has ~25 000).
const MAX_ELEMENTS: usize = 2_000_000;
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
    /// Its main properties, when supported (every property is in its scenario, [`scenario`]).
    pub properties: Option<MainProperties>,
    /// The model, when supported.
    #[serde(skip)]
    model: Option<MillardModel>,
    /// The error behind `error` (an [`Error::Osim`]): its field and message.
    #[serde(skip)]
    refusal: Option<Refusal>,
}

/// What a listing shows of a muscle (OpenSim's names and units).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MainProperties {
    /// [N]
    pub max_isometric_force: f64,
    /// [m]
    pub optimal_fiber_length: f64,
    /// [m]
    pub tendon_slack_length: f64,
    /// [rad]
    pub pennation_angle_at_optimal: f64,
    pub fiber_damping: f64,
    pub ignore_tendon_compliance: bool,
}

impl OsimMuscle {
    /// The Millard model, or the error that names why there is none.
    pub fn millard(&self) -> Result<&MillardModel> {
        self.model.as_ref().ok_or_else(|| self.refused())
    }

    fn refused(&self) -> Error {
        let (field, message) = self.refusal.as_ref().map_or((self.name.as_str(), "is not supported"), |(f, m)| (f.as_str(), m.as_str()));
        Error::Osim { field: field.into(), message: message.into() }
    }
}

impl OsimFile {
    /// The muscle named `name`, or an error naming it and the file's muscles.
    pub fn muscle(&self, name: &str) -> Result<&OsimMuscle> {
        self.muscles.iter().find(|m| m.name == name).ok_or_else(|| {
            let first = self.muscles.first().map_or("none", |m| m.name.as_str());
            Error::Osim { field: shown(name), message: ["no muscle of that name in the file (its first: ", first, "; `hillsim osim FILE` lists them)"].concat() }
        })
    }
}

impl OsimFile {
    /// The listing as JSON text: the object serde_json writes of it (the same once parsed),
    /// written by hand for the wasm's `osimMuscles` (serde's code for these types measured
    /// ~3 KB of the wasm, this ~1 KB).
    #[doc(hidden)]
    pub fn to_json(&self) -> String {
        let mut out = String::from("{\"model_name\":");
        json_string(&mut out, &self.model_name);
        let version = self.version.map(|v| format!("{v}"));
        push(&mut out, &[",\"version\":", version.as_deref().unwrap_or("null"), ",\"muscles\":["]);
        for (i, m) in self.muscles.iter().enumerate() {
            push(&mut out, &[if i == 0 { "{" } else { ",{" }, "\"name\":"]);
            json_string(&mut out, &m.name);
            out.push_str(",\"type\":");
            json_string(&mut out, &m.kind);
            push(&mut out, &[",\"supported\":", if m.supported { "true" } else { "false" }, ",\"error\":"]);
            match &m.error {
                Some(error) => json_string(&mut out, error),
                None => out.push_str("null"),
            }
            out.push_str(",\"properties\":");
            match &m.properties {
                Some(p) => {
                    for &(name, x) in opaque(&[
                        ("{\"max_isometric_force\":", p.max_isometric_force),
                        (",\"optimal_fiber_length\":", p.optimal_fiber_length),
                        (",\"tendon_slack_length\":", p.tendon_slack_length),
                        (",\"pennation_angle_at_optimal\":", p.pennation_angle_at_optimal),
                        (",\"fiber_damping\":", p.fiber_damping),
                    ]) {
                        // (finite: validated; a text that reads back as the same f64)
                        push(&mut out, &[name, &format_number(x)]);
                    }
                    push(&mut out, &[",\"ignore_tendon_compliance\":", if p.ignore_tendon_compliance { "true" } else { "false" }, "}}"]);
                }
                None => out.push_str("null}"),
            }
        }
        out.push_str("]}");
        out
    }
}

/// `text` as a JSON string appended to `out` (`"`, `\\` and control characters as `\u00XX`).
#[inline(never)]
fn json_string(out: &mut String, text: &str) {
    const HEX: &str = "0123456789abcdef";
    out.push('"');
    let mut from = 0;
    for (i, b) in text.bytes().enumerate() {
        if b == b'"' || b == b'\\' || b < 0x20 {
            // (ASCII bytes: character boundaries)
            let (high, low) = (usize::from(b >> 4), usize::from(b & 15));
            push(out, &[&text[from..i], "\\u00", &HEX[high..high + 1], &HEX[low..low + 1]]);
            from = i + 1;
        }
    }
    push(out, &[&text[from..], "\""]);
}

/// Read a model file's text: its muscles, each Millard one with its properties.
pub fn read(text: &str) -> Result<OsimFile> {
    let file = |message: String| Error::Osim { field: "file".into(), message };
    if text.len() > MAX_FILE_BYTES {
        return Err(file(format!("is {} bytes: at most {MAX_FILE_BYTES} bytes are read", text.len())));
    }
    let document = Document::parse(text, MAX_ELEMENTS).map_err(|e| file(["is not well-formed XML: ", &e].concat()))?;
    let root = document.root();
    let model = if root.name() == "Model" { Some(root) } else { root.child("Model") };
    let Some(model) = model else {
        return Err(file(["is not an OpenSim model: its root is <", root.name(), ">, with no <Model> in it"].concat()));
    };
    // (as u32's from_str reads it: an optional '+', decimal digits, no overflow)
    let version = root.attribute("Version").and_then(|v| xml::digits(trim(v).strip_prefix('+').unwrap_or(trim(v)).as_bytes(), 10));
    let defaults = model.child("defaults").and_then(|d| d.child(MILLARD));
    let model_name = model.attribute("name").unwrap_or_default().to_string();
    // every muscle element in the model, in file order: not in <defaults>, not in another muscle
    let muscles = document
        .elements()
        .filter(|e| is_muscle(*e) && e.attribute("name").is_some())
        .filter(|e| std::iter::successors(e.parent(), |p| p.parent()).all(|p| !is_muscle(p) && p.name() != "defaults"))
        .map(|e| muscle(e, defaults))
        .collect();
    Ok(OsimFile { model_name, version, muscles })
}

/// The muscle `name` of a model file's text as a complete scenario: the preset's (or, without
/// one, an isometric contraction at l_opt·cos φ_opt + l_ts) with the muscle as its model.
pub fn scenario(text: &str, muscle: &str, preset: Option<&str>) -> Result<Scenario> {
    let file = read(text)?;
    // (one way out: the listing dropped in one place)
    let scenario = file.muscle(muscle).and_then(|found| muscle_scenario(found.millard()?, &found.name, &file.model_name, preset));
    scenario
}

/// The scenario of a muscle `name` of the model `model_name`: the preset's with the muscle as
/// its model, or an isometric contraction at l_opt·cos φ_opt + l_ts.
fn muscle_scenario(model: &MillardModel, name: &str, model_name: &str, preset: Option<&str>) -> Result<Scenario> {
    let mut scenario = Scenario::preset(preset.unwrap_or("millard-isometric"))?;
    scenario.model = Model::Millard(model.clone());
    if preset.is_none() {
        let p = &model.params;
        let length = p.optimal_fiber_length * p.pennation_angle_at_optimal.cos() + p.tendon_slack_length;
        scenario.system = System::Isometric { musculotendon_length: Some(length) };
    }
    let label = if model_name.is_empty() { name.to_string() } else { [name, " (", model_name, ")"].concat() };
    scenario.name = cut(&label, 200).to_string();
    // (validated as any scenario is: the system's path against this muscle)
    Scenario::from_value(&scenario.to_value())
}

/// Whether an element's tag names an OpenSim muscle type (…Muscle, …Muscle_Deprecated).
fn is_muscle(e: Element) -> bool {
    e.name().ends_with("Muscle") || e.name().ends_with("Muscle_Deprecated")
}

fn muscle(node: Element, defaults: Option<Element>) -> OsimMuscle {
    let name = node.attribute("name").unwrap_or_default().to_string();
    let kind = node.name().to_string();
    let model = if kind != MILLARD {
        Err((name.clone(), ["is a ", &kind, ", which hillsim does not run (it runs ", MILLARD, " only)"].concat()))
    } else {
        Source { node, defaults, name: &name }.millard()
    };
    let (model, refusal) = match model {
        Ok(model) => (Some(model), None),
        Err(refusal) => (None, Some(refusal)),
    };
    let properties = model.as_ref().map(|m| {
        let p = &m.params;
        MainProperties {
            max_isometric_force: p.max_isometric_force,
            optimal_fiber_length: p.optimal_fiber_length,
            tendon_slack_length: p.tendon_slack_length,
            pennation_angle_at_optimal: p.pennation_angle_at_optimal,
            fiber_damping: p.fiber_damping,
            ignore_tendon_compliance: p.rigid_tendon,
        }
    });
    OsimMuscle { name, kind, supported: model.is_some(), error: refusal.as_ref().map(|(field, message)| [field, ": ", message].concat()), properties, model, refusal }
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
    /// `min_control`: a number kept for the check against `minimum_activation`, not in the model.
    MinControl,
    /// `minimum_activation`: a number, kept too for clamping the default activation.
    MinActivation,
    /// `default_activation`: a number, written clamped at the end.
    DefaultActivation,
}

/// A Millard property: its curve object (0 for the muscle's own, else 1 + its index in
/// [`CURVES`]), its OpenSim name, and how it is read. hillsim's model object takes it under the
/// same name (OpenSim's names of hillsim's fields are read as those fields), in the curve's
/// nested object.
struct Property {
    curve: u8,
    name: &'static str,
    kind: Kind,
}

const fn own(name: &'static str, kind: Kind) -> Property {
    Property { curve: 0, name, kind }
}

const fn of(curve: u8, name: &'static str, kind: Kind) -> Property {
    Property { curve: curve + 1, name, kind }
}

/// The curve objects: OpenSim's element, hillsim's nested object.
const CURVES: [(&str, &str); 4] = [
    ("ActiveForceLengthCurve", "active_force_length_curve"),
    ("ForceVelocityCurve", "force_velocity_curve"),
    ("FiberForceLengthCurve", "fiber_force_length_curve"),
    ("TendonForceLengthCurve", "tendon_force_length_curve"),
];

/// Every property of `Millard2012EquilibriumMuscle` hillsim reads (all of them but
/// `default_fiber_length`, which the start's equilibrium replaces, and those of the path), in
/// the order they are checked; the muscle's own first, then each curve's together.
const PROPERTIES: &[Property] = &[
    own("min_control", Kind::MinControl),
    own("max_isometric_force", Kind::Required),
    own("optimal_fiber_length", Kind::Required),
    own("tendon_slack_length", Kind::Required),
    own("pennation_angle_at_optimal", Kind::Number),
    own("max_contraction_velocity", Kind::Number),
    own("ignore_tendon_compliance", Kind::Boolean),
    own("ignore_activation_dynamics", Kind::Boolean),
    own("fiber_damping", Kind::Number),
    own("default_activation", Kind::DefaultActivation),
    own("activation_time_constant", Kind::Number),
    own("deactivation_time_constant", Kind::Number),
    own("minimum_activation", Kind::MinActivation),
    own("maximum_pennation_angle", Kind::Number),
    of(0, "min_norm_active_fiber_length", Kind::Number),
    of(0, "transition_norm_fiber_length", Kind::Number),
    of(0, "max_norm_active_fiber_length", Kind::Number),
    of(0, "shallow_ascending_slope", Kind::Number),
    of(0, "minimum_value", Kind::Number),
    of(1, "concentric_slope_at_vmax", Kind::Number),
    of(1, "concentric_slope_near_vmax", Kind::Number),
    of(1, "isometric_slope", Kind::Number),
    of(1, "eccentric_slope_at_vmax", Kind::Number),
    of(1, "eccentric_slope_near_vmax", Kind::Number),
    of(1, "max_eccentric_velocity_force_multiplier", Kind::Number),
    of(1, "concentric_curviness", Kind::Number),
    of(1, "eccentric_curviness", Kind::Number),
    of(2, "strain_at_zero_force", Kind::Number),
    of(2, "strain_at_one_norm_force", Kind::Number),
    of(2, "stiffness_at_low_force", Kind::Optional),
    of(2, "stiffness_at_one_norm_force", Kind::Optional),
    of(2, "curviness", Kind::Optional),
    of(3, "strain_at_one_norm_force", Kind::Number),
    of(3, "stiffness_at_one_norm_force", Kind::Optional),
    of(3, "norm_force_at_toe_end", Kind::Optional),
    of(3, "curviness", Kind::Optional),
];

/// The curves whose three optional properties OpenSim takes together or not at all.
const OPTIONAL_SETS: [(&str, [&str; 3]); 2] = [
    ("FiberForceLengthCurve", ["stiffness_at_low_force", "stiffness_at_one_norm_force", "curviness"]),
    ("TendonForceLengthCurve", ["stiffness_at_one_norm_force", "norm_force_at_toe_end", "curviness"]),
];

/// The element at `path` under `node` (its first child of that tag at each step).
#[inline(never)]
fn element<'a>(node: Element<'a>, path: &[&str]) -> Option<Element<'a>> {
    path.iter().try_fold(node, |n, tag| n.child(tag))
}

/// `text` without the XML white space (space, tab, CR, LF) at its ends.
fn trim(text: &str) -> &str {
    let space = |b: &u8| matches!(b, b' ' | b'\t' | b'\r' | b'\n');
    let bytes = text.as_bytes();
    let start = bytes.iter().position(|b| !space(b)).unwrap_or(bytes.len());
    let end = bytes.iter().rposition(|b| !space(b)).map_or(start, |i| i + 1);
    // (ASCII bytes at both cuts: character boundaries)
    &text[start..end]
}

/// A value as a message shows it: quoted, at most 40 characters.
fn shown(text: &str) -> String {
    let start = cut(text, 40);
    ["\"", start, if start.len() < text.len() { "…\"" } else { "\"" }].concat()
}

/// The first `n` characters of `text` (all of it if it has no more).
#[inline(never)]
fn cut(text: &str, n: usize) -> &str {
    &text[..text.char_indices().nth(n).map_or(text.len(), |(at, _)| at)]
}

/// A muscle's property text as a number: finite, with its text as JSON; or what it is not
/// (the end of a message that begins with the text).
///
/// The syntax is JSON's with C's liberties for a point (`5.`, `.5`) and a leading `+`; it is read
/// by serde_json's number parser, so that the wasm carries one float parser, not two. (C reads
/// leading zeros, `007`, too; JSON and hillsim do not.)
#[inline(never)]
fn number(text: &str) -> std::result::Result<(f64, String), &'static str> {
    // C's liberties JSON does not take: a leading '+', and a point with no digit on a side
    let signed = |t: &str| matches!(t.as_bytes().first(), Some(b'+' | b'-'));
    let unsigned = text.strip_prefix('+').filter(|t| !signed(t)).unwrap_or(text);
    let mut json = String::with_capacity(unsigned.len() + 2);
    for (i, piece) in unsigned.split('.').enumerate() {
        // (a point gets the digit it lacks on either side: `.5`, `-.5`, `5.`, `5.e3`; text with
        // two points is no number however they are filled)
        if i > 0 {
            if !json.as_bytes().last().is_some_and(u8::is_ascii_digit) {
                json.push('0');
            }
            json.push('.');
            if !piece.as_bytes().first().is_some_and(u8::is_ascii_digit) {
                json.push('0');
            }
        }
        json.push_str(piece);
    }
    // (a JSON number; serde_json refuses one beyond f64's range: 1e400 is no number here either)
    match parse_json(&json) {
        Ok(Value::Number(n)) if text.bytes().any(|b| b.is_ascii_digit()) => n.as_f64().map(|x| (x, json)).ok_or(" is not a number"),
        _ => {
            let word = if signed(text) { &text[1..] } else { text };
            Err(if opaque(&["inf", "infinity", "nan"]).iter().any(|w| word.eq_ignore_ascii_case(w)) { " is not a finite number" } else { " is not a number" })
        }
    }
}

/// Why a muscle is not read: the field and message of its [`Error::Osim`].
type Refusal = (String, String);

/// A Millard muscle element, the file's default Millard muscle, and the muscle's name.
struct Source<'a> {
    node: Element<'a>,
    defaults: Option<Element<'a>>,
    name: &'a str,
}

impl Source<'_> {
    /// The trimmed text of the property at `path`: the muscle's, or the defaults'.
    #[inline(never)]
    fn text(&self, path: &[&str]) -> Option<&str> {
        element(self.node, path).or_else(|| self.defaults.and_then(|d| element(d, path))).map(|e| trim(e.text()))
    }

    /// The refusal about the property at `path`: `message` is its parts.
    #[inline(never)]
    fn error(&self, path: &[&str], message: &[&str]) -> Refusal {
        ([self.name, "/", &path.join("/")].concat(), message.concat())
    }

    /// The muscle as a hillsim model: its properties as a model object (JSON text, under
    /// OpenSim's names), read and validated as any scenario's model.
    fn millard(&self) -> std::result::Result<MillardModel, Refusal> {
        let mut min_control = OPENSIM_DEFAULT_MIN_CONTROL;
        // (value, JSON text) of the minimum and the default activation: OpenSim's defaults (no
        // text for a default: its text is written)
        let mut a_min = (0.01, String::new());
        let mut activation = (OPENSIM_DEFAULT_ACTIVATION, String::new());
        // the model object in a scenario of its own, one curve's nested object open at a time
        let mut json = String::from("{\"model\":{\"type\":\"millard\"");
        let mut open_curve = 0;
        for p in opaque(PROPERTIES) {
            let at: &[&str] = match p.curve {
                0 => &[p.name],
                c => &[CURVES[usize::from(c) - 1].0, p.name],
            };
            let Some(text) = self.text(at) else {
                if p.kind == Kind::Required {
                    return Err(self.error(at, &["is missing (OpenSim would take its default without a word)"]));
                }
                continue;
            };
            // (an empty min_control is read as a number, and refused as one)
            if text.is_empty() && p.kind != Kind::MinControl {
                if p.kind == Kind::Optional {
                    continue;
                }
                return Err(self.error(at, &["is empty: it needs a value"]));
            }
            let read = match p.kind {
                Kind::Boolean => {
                    let truth = if text == "1" || text.eq_ignore_ascii_case("true") {
                        Some("true")
                    } else if text == "0" || text.eq_ignore_ascii_case("false") {
                        Some("false")
                    } else {
                        None
                    };
                    truth.map(|t| (0.0, String::from(t))).ok_or(" is not true or false")
                }
                _ => number(text),
            };
            let (x, value) = read.map_err(|m| self.error(at, &[&shown(text), m]))?;
            match p.kind {
                Kind::MinControl => {
                    min_control = x;
                    continue;
                }
                Kind::DefaultActivation => {
                    activation = (x, value);
                    continue; // (written clamped, below)
                }
                _ => {}
            }
            // (the muscle's own first, then each curve's nested object: closing the last one)
            let (close, object, open) = match (open_curve, p.curve) {
                (open, curve) if open == curve => ("", "", ""),
                (open, curve) => (if open != 0 { "}" } else { "" }, CURVES[usize::from(curve) - 1].1, "\":{\""),
            };
            push(&mut json, &[close, ",\"", object, open, p.name, "\":", &value]);
            open_curve = p.curve;
            if p.kind == Kind::MinActivation {
                a_min = (x, value);
            }
        }
        // the activation starts where OpenSim's setActivation puts the default: in [a_min, 1]
        // (the text of the value it is clamped to)
        let start = if activation.0.max(a_min.0) > 1.0 {
            "1"
        } else if activation.0 < a_min.0 {
            if a_min.1.is_empty() { "0.01" } else { &a_min.1 }
        } else if activation.1.is_empty() {
            "0.05"
        } else {
            &activation.1
        };
        push(&mut json, &[if open_curve != 0 { "}" } else { "" }, ",\"default_activation\":", start, "},\"system\":{\"type\":\"isometric\"}}"]);
        // a curve's optional properties: all or none
        for &(curve, names) in opaque(&OPTIONAL_SETS) {
            let given = names.map(|n| self.text(&[curve, n]).is_some_and(|t| !t.is_empty()));
            if let Some(first) = (0..3).find(|&i| given[i]).filter(|_| given.contains(&false)) {
                return Err(self.error(&[curve, names[first]], &["is given without all of ", names[0], ", ", names[1], " and ", names[2], ": OpenSim takes the three together or not at all"]));
            }
        }
        // read as any scenario's model is read (in a scenario of its own: the same code path)
        // (always JSON: every number in it was read as JSON, every name is the table's; were it
        // not, null would be refused as no scenario)
        let model = match Scenario::from_value(&parse_json(&json).unwrap_or(Value::Null)) {
            Ok(scenario) => match scenario.model {
                Model::Millard(m) => m,
                _ => unreachable!(),
            },
            Err(Error::InvalidField { field, value, unit, allowed }) => {
                let path = opensim_path(field.strip_prefix("model.").unwrap_or(&field));
                let space = if unit.is_empty() { "" } else { " " };
                return Err(([self.name, "/", &path].concat(), [&value, space, unit, " is not allowed: ", &allowed].concat()));
            }
            Err(other) => return Err((self.name.into(), other.to_string())),
        };
        // OpenSim refuses a minimum control below the minimum activation (in either formulation)
        if min_control < model.params.minimum_activation {
            return Err(self.error(
                &["min_control"],
                &[&format_number(min_control), " is below minimum_activation = ", &format_number(model.params.minimum_activation), ": OpenSim refuses the muscle (\"Minimum control cannot be less than minimum activation\")"],
            ));
        }
        Ok(model)
    }
}

/// `parts` appended to `out` (one out-of-line copy of the appends).
#[inline(never)]
fn push(out: &mut String, parts: &[&str]) {
    for part in parts {
        out.push_str(part);
    }
}

/// A constant table the compiler may not unroll its loops over (the reader runs once per file:
/// unrolled at opt-level 3, its loops took kilobytes of the wasm).
#[inline(always)]
fn opaque<T: ?Sized>(table: &T) -> &T {
    std::hint::black_box(table)
}

/// JSON text as a value (one copy of serde_json's parse for the reader's two uses).
#[inline(never)]
fn parse_json(text: &str) -> serde_json::Result<Value> {
    serde_json::from_str(text)
}

/// OpenSim's path (`ActiveForceLengthCurve/minimum_value`) of the property at `path` in
/// hillsim's model object (`active_force_length_curve.minimum_value`, or hillsim's name of a
/// field OpenSim names otherwise).
fn opensim_path(path: &str) -> String {
    let renamed = opaque(&crate::muscles::millard::OPENSIM_NAMES).iter().find(|(_, ours)| *ours == path);
    let path = renamed.map_or(path, |(theirs, _)| theirs);
    // (a path without a point: no object, which no curve is)
    let (object, property) = path.split_once('.').unwrap_or(("", path));
    let element = opaque(&CURVES).iter().find(|(_, o)| *o == object).map_or(object, |(element, _)| element);
    [element, if object.is_empty() { "" } else { "/" }, property].concat()
}

/// [`number`], for tests: a property's text as C reads a number.
#[doc(hidden)]
pub fn read_number(text: &str) -> std::result::Result<f64, String> {
    number(text).map(|(x, _)| x).map_err(|m| [shown(text).as_str(), m].concat())
}
