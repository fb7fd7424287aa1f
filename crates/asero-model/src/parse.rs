//! Reading and writing the model schema from and to strings (RON and JSON). No file I/O:
//! the caller reads the file and passes its text, and reports the file name with the error.

use crate::model::Model;
use crate::validate::ModelError;
use serde::{Serialize, de::DeserializeOwned};

/// The two serializations of the model schema.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Rusty Object Notation, with the `implicit_some` extension on (an optional field is
    /// written as its value, without `Some(..)`).
    Ron,
    /// JSON.
    Json,
}

impl Format {
    /// The format for a file extension (`ron` or `json`, any case).
    pub fn from_extension(extension: &str) -> Result<Format, ModelError> {
        match extension.to_ascii_lowercase().as_str() {
            "ron" => Ok(Format::Ron),
            "json" => Ok(Format::Json),
            _ => Err(ModelError::UnknownFormat { extension: extension.into() }),
        }
    }

    /// The format for a path, by its extension.
    pub fn from_path(path: &std::path::Path) -> Result<Format, ModelError> {
        Format::from_extension(path.extension().and_then(|e| e.to_str()).unwrap_or(""))
    }
}

fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
}

/// Deserializes any serde type from RON or JSON text, mapping parser errors to
/// [`ModelError::Ron`] / [`ModelError::Json`] with line and column. Other crates use it
/// for their own files (fits, constraint sets) so that every file reports errors alike.
pub fn from_str<T: DeserializeOwned>(text: &str, format: Format) -> Result<T, ModelError> {
    match format {
        Format::Ron => ron_options().from_str(text).map_err(|e| ModelError::Ron {
            line: e.span.start.line,
            column: e.span.start.col,
            message: e.code.to_string(),
        }),
        Format::Json => serde_json::from_str(text).map_err(|e| ModelError::Json {
            line: e.line(),
            column: e.column(),
            message: {
                let full = e.to_string();
                let suffix = format!(" at line {} column {}", e.line(), e.column());
                full.strip_suffix(&suffix).unwrap_or(&full).to_string()
            },
        }),
    }
}

/// Serializes any serde type as pretty RON or JSON.
pub fn to_string<T: Serialize>(value: &T, format: Format) -> String {
    match format {
        Format::Ron => ron_options()
            .to_string_pretty(value, ron::ser::PrettyConfig::default().struct_names(false))
            .expect("serializing to RON cannot fail for asero's plain data types"),
        Format::Json => {
            let mut s = serde_json::to_string_pretty(value)
                .expect("serializing to JSON cannot fail for asero's plain data types");
            s.push('\n');
            s
        }
    }
}

impl Model {
    /// Parses and validates a model from text in the given format.
    pub fn from_str_as(text: &str, format: Format) -> Result<Model, ModelError> {
        let m: Model = from_str(text, format)?;
        m.validate()?;
        Ok(m)
    }

    /// Parses and validates a model from RON text.
    pub fn from_ron_str(text: &str) -> Result<Model, ModelError> {
        Model::from_str_as(text, Format::Ron)
    }

    /// Parses and validates a model from JSON text.
    pub fn from_json_str(text: &str) -> Result<Model, ModelError> {
        Model::from_str_as(text, Format::Json)
    }

    /// Writes the model as RON or JSON text.
    pub fn to_string_as(&self, format: Format) -> String {
        to_string(self, format)
    }
}
