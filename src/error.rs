//! The one error type of the core. The binding layer turns it into a JS `Error`;
//! the CLI prints it and exits non-zero. Nothing in the core panics on bad input.

use std::fmt;

/// Why a scenario could not be read or run.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// A field has a bad value: names the field, the value, the unit and the allowed range.
    InvalidField { field: String, value: String, unit: &'static str, allowed: String },
    /// A field the schema does not know.
    UnknownField { field: String, known: Vec<&'static str> },
    /// A required field is absent.
    MissingField { field: String, expected: String },
    /// The scenario text is not JSON.
    Json { message: String },
    /// The run could not start, e.g. no static equilibrium was found.
    Numerical { message: String },
    /// An OpenSim model file (.osim) could not be read: `field` names the muscle and the
    /// property (`soleus_r/optimal_fiber_length`), or `file` or `muscle`.
    Osim { field: String, message: String },
}

impl Error {
    /// The dotted path of the offending field, when there is one.
    pub fn field(&self) -> Option<&str> {
        match self {
            Error::InvalidField { field, .. }
            | Error::UnknownField { field, .. }
            | Error::MissingField { field, .. }
            | Error::Osim { field, .. } => Some(field),
            _ => None,
        }
    }
}

impl Error {
    /// A stable name for the kind of error (what the JS `Error`'s `kind` says).
    pub fn kind(&self) -> &'static str {
        match self {
            Error::InvalidField { .. } => "invalid_field",
            Error::UnknownField { .. } => "unknown_field",
            Error::MissingField { .. } => "missing_field",
            Error::Json { .. } => "json",
            Error::Numerical { .. } => "numerical",
            Error::Osim { .. } => "osim",
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::InvalidField { field, value, unit, allowed } => {
                let unit_text = if unit.is_empty() { String::new() } else { format!(" {unit}") };
                write!(f, "{field} = {value}{unit_text} is not allowed: {allowed}")
            }
            Error::UnknownField { field, known } => {
                write!(f, "{field} is not a known field; allowed here: {}", known.join(", "))
            }
            Error::MissingField { field, expected } => write!(f, "{field} is missing: expected {expected}"),
            Error::Json { message } => write!(f, "scenario is not valid JSON: {message}"),
            Error::Numerical { message } => write!(f, "{message}"),
            Error::Osim { field, message } => write!(f, "{field}: {message}"),
        }
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;
