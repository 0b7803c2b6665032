//! A small, strict reader for scenario JSON: every field is checked for type and range,
//! unknown fields are rejected, and each error names the field, value, unit and allowed range.
//!
//! Non-finite numbers cannot appear in JSON; the binding layer and `--set` pass them as
//! the strings "NaN", "Infinity" and "-Infinity", which are reported as such.

use crate::error::{Error, Result};
use serde::Serialize;
use serde_json::{Map, Value};
use std::cell::RefCell;

/// One field of the schema as a reader asks for it: what `schemaInfo()` hands the page, so that
/// the page never repeats a default, a unit or a range of the core.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FieldInfo {
    /// Dotted path, e.g. `model.k_se`.
    pub path: String,
    /// "number", "optional_number", "integer", "boolean", "string" or "tag".
    pub kind: &'static str,
    /// The default (null for an optional number, or a tag, which has none).
    pub default: Value,
    pub unit: &'static str,
    /// The allowed numbers (numbers and integers only).
    pub range: Option<Range>,
    /// The allowed names (tags only).
    pub options: Vec<&'static str>,
}

thread_local! {
    /// While `Some`, every field a reader asks for is written down (see [`catalog`]).
    static CATALOG: RefCell<Option<Vec<FieldInfo>>> = const { RefCell::new(None) };
    static CATALOG_ON: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// The fields `read` asks for, in order, with their defaults, units and ranges: `read` runs
/// a reader over a minimal object, and the catalog records what it takes.
pub fn catalog<T>(read: impl FnOnce() -> T) -> (T, Vec<FieldInfo>) {
    CATALOG.with(|c| *c.borrow_mut() = Some(Vec::new()));
    CATALOG_ON.with(|on| on.set(true));
    let out = read();
    CATALOG_ON.with(|on| on.set(false));
    let fields = CATALOG.with(|c| c.borrow_mut().take()).unwrap_or_default();
    (out, fields)
}

/// A field's default as a reader knows it, made into JSON only while a catalog is taken.
#[derive(Clone, Copy)]
enum FieldDefault<'d> {
    Null,
    Number(f64),
    Pair([f64; 2]),
    Integer(u64),
    Boolean(bool),
    Text(&'d str),
}

impl FieldDefault<'_> {
    fn to_json(self) -> Value {
        match self {
            FieldDefault::Null => Value::Null,
            FieldDefault::Number(x) => Value::from(x),
            FieldDefault::Pair(pair) => Value::from(pair.to_vec()),
            FieldDefault::Integer(n) => Value::from(n),
            FieldDefault::Boolean(b) => Value::from(b),
            FieldDefault::Text(text) => Value::from(text),
        }
    }
}

/// An allowed interval for a number, with open or closed ends.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Range {
    pub min: f64,
    pub min_inclusive: bool,
    pub max: f64,
    pub max_inclusive: bool,
}

impl Range {
    /// [min, max]
    pub const fn closed(min: f64, max: f64) -> Self {
        Range { min, min_inclusive: true, max, max_inclusive: true }
    }
    /// (min, max]
    pub const fn above(min: f64, max: f64) -> Self {
        Range { min, min_inclusive: false, max, max_inclusive: true }
    }
    /// [min, max)
    pub const fn below(min: f64, max: f64) -> Self {
        Range { min, min_inclusive: true, max, max_inclusive: false }
    }

    pub fn contains(&self, x: f64) -> bool {
        let above_min = if self.min_inclusive { x >= self.min } else { x > self.min };
        let below_max = if self.max_inclusive { x <= self.max } else { x < self.max };
        x.is_finite() && above_min && below_max
    }

    /// Human-readable, with the unit: "a finite number in (0, 1e9] N/m".
    pub fn describe(&self, unit: &str) -> String {
        let open = if self.min_inclusive { '[' } else { '(' };
        let close = if self.max_inclusive { ']' } else { ')' };
        let unit_text = if unit.is_empty() { String::new() } else { format!(" {unit}") };
        format!("must be a finite number in {open}{}, {}{close}{unit_text}", format_number(self.min), format_number(self.max))
    }
}

/// Compact number text for messages: 0.001, 1e9.
pub fn format_number(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else if x.is_infinite() {
        if x > 0.0 { "Infinity".into() } else { "-Infinity".into() }
    } else if x != 0.0 && (x.abs() >= 1e6 || x.abs() < 1e-4) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// `x` rounded to `digits` significant digits, for messages.
pub fn round_to_digits(x: f64, digits: i32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let scale = 10f64.powi(digits - 1 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}

/// The value as the user wrote it, for messages (strings quoted, long text cut).
fn show(value: &Value) -> String {
    let text = match value {
        Value::String(s) if is_non_finite_word(s) => s.clone(),
        // numbers as the messages write them elsewhere: 1e6, not 1000000.0
        Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), format_number),
        // (the same text as `Display`, which would also bring in the pretty printer's copy of
        // `Value`'s serializer)
        other => serde_json::to_string(other).unwrap_or_default(),
    };
    if text.chars().count() > 60 {
        format!("{}…", text.chars().take(60).collect::<String>())
    } else {
        text
    }
}

fn is_non_finite_word(s: &str) -> bool {
    matches!(s, "NaN" | "Infinity" | "-Infinity" | "+Infinity" | "nan" | "NAN" | "inf" | "-inf" | "+inf" | "infinity" | "-infinity")
}

/// "a number", "a string", ... for messages.
pub fn type_name(value: &Value) -> &'static str {
    match value {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// Reads one JSON object, remembering which keys were asked for so that
/// [`ObjectReader::finish`] can reject the rest.
pub struct ObjectReader<'a> {
    path: String,
    map: &'a Map<String, Value>,
    known: Vec<&'static str>,
}

impl<'a> ObjectReader<'a> {
    pub fn new(path: &str, value: &'a Value) -> Result<Self> {
        match value {
            Value::Object(map) => Ok(ObjectReader { path: path.to_string(), map, known: Vec::new() }),
            other => Err(Error::InvalidField {
                field: display_path(path),
                value: show(other),
                unit: "",
                allowed: format!("must be an object, not {}", type_name(other)),
            }),
        }
    }

    /// Write the field down while a [`catalog`] is being taken (a no-op otherwise).
    #[inline]
    fn note(&self, key: &str, kind: &'static str, default: FieldDefault, unit: &'static str, range: Option<Range>, options: &[&'static str]) {
        if CATALOG_ON.with(|on| on.get()) {
            self.write_down(key, kind, default, unit, range, options);
        }
    }

    /// [`ObjectReader::note`]'s work, out of line: one copy for every kind of field.
    #[inline(never)]
    fn write_down(&self, key: &str, kind: &'static str, default: FieldDefault, unit: &'static str, range: Option<Range>, options: &[&'static str]) {
        let path = self.field_path(key);
        CATALOG.with(|c| {
            if let Some(fields) = c.borrow_mut().as_mut() {
                if !fields.iter().any(|f| f.path == path) {
                    fields.push(FieldInfo { path, kind, default: default.to_json(), unit, range, options: options.to_vec() });
                }
            }
        });
    }

    fn field_path(&self, key: &str) -> String {
        if self.path.is_empty() { key.to_string() } else { format!("{}.{key}", self.path) }
    }

    /// The value at `key`; an explicit null counts as absent.
    fn get(&mut self, key: &'static str) -> Option<&'a Value> {
        self.known.push(key);
        self.map.get(key).filter(|v| !v.is_null())
    }

    fn invalid(&self, key: &str, value: &Value, unit: &'static str, allowed: String) -> Error {
        Error::InvalidField { field: self.field_path(key), value: show(value), unit, allowed }
    }

    /// A number in `range`, or `default` when absent.
    // (out of line: inlined into the ~35 readers' calls, each was another ~200 bytes of wasm)
    #[inline(never)]
    pub fn number(&mut self, key: &'static str, default: f64, unit: &'static str, range: Range) -> Result<f64> {
        self.note(key, "number", FieldDefault::Number(default), unit, Some(range), &[]);
        Ok(self.optional_number(key, unit, range)?.unwrap_or(default))
    }

    /// A number in `range`, or `None` when absent or null.
    pub fn optional_number(&mut self, key: &'static str, unit: &'static str, range: Range) -> Result<Option<f64>> {
        self.note(key, "optional_number", FieldDefault::Null, unit, Some(range), &[]);
        let Some(value) = self.get(key) else { return Ok(None) };
        let Some(x) = value.as_f64() else {
            let allowed = match value {
                Value::String(s) if is_non_finite_word(s) => range.describe(unit),
                other => format!("{}, not {}", range.describe(unit), type_name(other)),
            };
            return Err(self.invalid(key, value, unit, allowed));
        };
        if !range.contains(x) {
            return Err(self.invalid(key, value, unit, range.describe(unit)));
        }
        Ok(Some(x))
    }

    /// Two numbers `[a, b]`, each in `range` (a point [m], or an interval), or `default` when absent.
    pub fn pair(&mut self, key: &'static str, default: [f64; 2], unit: &'static str, range: Range) -> Result<[f64; 2]> {
        self.note(key, "pair", FieldDefault::Pair(default), unit, Some(range), &[]);
        let Some(value) = self.get(key) else { return Ok(default) };
        let numbers = value.as_array().filter(|items| items.len() == 2).map(|items| [items[0].as_f64(), items[1].as_f64()]);
        match numbers {
            Some([Some(a), Some(b)]) if range.contains(a) && range.contains(b) => Ok([a, b]),
            _ => Err(self.invalid(key, value, unit, format!("must be two numbers [a, b], each {}", range.describe(unit).trim_start_matches("must be ")))),
        }
    }

    /// A list of at least one `[a, b]` pair of finite numbers, at most `max` of them (required).
    pub fn points(&mut self, key: &'static str, max: usize) -> Result<Vec<[f64; 2]>> {
        self.note(key, "points", FieldDefault::Null, "", None, &[]);
        let Some(value) = self.get(key) else {
            return Err(Error::MissingField { field: self.field_path(key), expected: "a list of [t, value] pairs".into() });
        };
        let Some(items) = value.as_array().filter(|items| !items.is_empty() && items.len() <= max) else {
            return Err(self.invalid(key, value, "", format!("must be a list of 1 to {max} [t, value] pairs")));
        };
        items
            .iter()
            .enumerate()
            .map(|(i, item)| match item.as_array().map(|p| (p.len(), p.first().and_then(Value::as_f64), p.get(1).and_then(Value::as_f64))) {
                Some((2, Some(a), Some(b))) if a.is_finite() && b.is_finite() => Ok([a, b]),
                _ => Err(Error::InvalidField { field: format!("{}.{i}", self.field_path(key)), value: show(item), unit: "", allowed: "must be a pair [t, value] of finite numbers".into() }),
            })
            .collect()
    }

    /// A whole number in [min, max], or `default` when absent.
    pub fn integer(&mut self, key: &'static str, default: u64, min: u64, max: u64) -> Result<u64> {
        self.note(key, "integer", FieldDefault::Integer(default), "", Some(Range::closed(min as f64, max as f64)), &[]);
        let Some(value) = self.get(key) else { return Ok(default) };
        match value.as_f64() {
            Some(x) if x.fract() == 0.0 && x >= min as f64 && x <= max as f64 => Ok(x as u64),
            _ => Err(self.invalid(key, value, "", format!("must be a whole number in [{min}, {}]", format_number(max as f64)))),
        }
    }

    pub fn boolean(&mut self, key: &'static str, default: bool) -> Result<bool> {
        self.note(key, "boolean", FieldDefault::Boolean(default), "", None, &[]);
        let Some(value) = self.get(key) else { return Ok(default) };
        value
            .as_bool()
            .ok_or_else(|| self.invalid(key, value, "", format!("must be true or false, not {}", type_name(value))))
    }

    pub fn string(&mut self, key: &'static str, default: &str, max_len: usize) -> Result<String> {
        self.note(key, "string", FieldDefault::Text(default), "", None, &[]);
        let Some(value) = self.get(key) else { return Ok(default.to_string()) };
        match value.as_str() {
            Some(s) if s.chars().count() <= max_len => Ok(s.to_string()),
            _ => Err(self.invalid(key, value, "", format!("must be a string of at most {max_len} characters"))),
        }
    }

    /// A required string naming one of `options` (the variant tag of an object).
    pub fn tag(&mut self, key: &'static str, options: &[&'static str]) -> Result<&'a str> {
        self.note(key, "tag", FieldDefault::Null, "", None, options);
        let allowed = format!("must be one of {}", options.iter().map(|o| format!("\"{o}\"")).collect::<Vec<_>>().join(", "));
        let Some(value) = self.get(key) else {
            return Err(Error::MissingField { field: self.field_path(key), expected: allowed.replace("must be ", "") });
        };
        match value.as_str() {
            Some(s) if options.contains(&s) => Ok(s),
            _ => Err(self.invalid(key, value, "", allowed)),
        }
    }

    /// A required nested object.
    pub fn child(&mut self, key: &'static str, expected: &str) -> Result<ObjectReader<'a>> {
        let path = self.field_path(key);
        match self.get(key) {
            Some(value) => ObjectReader::new(&path, value),
            None => Err(Error::MissingField { field: path, expected: expected.to_string() }),
        }
    }

    /// A nested object, or `None` when absent.
    pub fn optional_child(&mut self, key: &'static str) -> Result<Option<ObjectReader<'a>>> {
        let path = self.field_path(key);
        self.get(key).map(|value| ObjectReader::new(&path, value)).transpose()
    }

    /// Reject any key that was never asked for.
    pub fn finish(&self) -> Result<()> {
        // serde_json keeps a map's keys sorted (a BTreeMap; its `preserve_order` feature is
        // off), so the first unknown key is the smallest
        match self.map.keys().find(|k| !self.known.contains(&k.as_str())) {
            Some(key) => {
                // sorted and deduplicated as they go in (a few dozen names, on the error path;
                // a slice::sort here would grow the wasm)
                let mut known: Vec<&'static str> = Vec::with_capacity(self.known.len());
                for &name in &self.known {
                    if let Err(at) = known.binary_search(&name) {
                        known.insert(at, name);
                    }
                }
                Err(Error::UnknownField { field: self.field_path(key), known })
            }
            None => Ok(()),
        }
    }

    /// Whether `key` is present at all (an explicit null counts as present here).
    pub fn has_key(&self, key: &str) -> bool {
        self.map.contains_key(key)
    }

    /// The dotted path of `key` in this object, for messages.
    pub fn path_of(&self, key: &str) -> String {
        self.field_path(key)
    }

    /// An error about `key` found by a cross-field check after reading.
    pub fn error(&self, key: &str, value: f64, unit: &'static str, allowed: String) -> Error {
        Error::InvalidField { field: self.field_path(key), value: format_number(value), unit, allowed }
    }
}

fn display_path(path: &str) -> String {
    if path.is_empty() { "scenario".to_string() } else { path.to_string() }
}
