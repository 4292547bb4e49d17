//! JSON output: pretty-printed files and a NaN-safe number conversion.

use std::path::Path;

use serde::Serialize;
use serde_json::Value;

use super::error::ReportError;

/// `value` as a JSON value (keys sorted, non-finite numbers as `null`): the form every command's
/// `--json` output and JSON file is printed from.
pub fn to_json<T: Serialize>(value: &T) -> Value {
    serde_json::to_value(value).unwrap_or(Value::Null)
}

/// A JSON number for finite `x`, `null` otherwise (JSON has no NaN or infinity).
pub fn finite_or_null(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

/// A JSON array of numbers with non-finite entries as `null`.
pub fn finite_array(xs: &[f64]) -> Value {
    Value::Array(xs.iter().map(|&x| finite_or_null(x)).collect())
}

/// Write any serialisable value to `path` as pretty JSON with a trailing newline
/// (serde_json writes non-finite floats as `null`).
pub fn write_json<T: Serialize + ?Sized>(path: &Path, value: &T) -> Result<(), ReportError> {
    let mut text = serde_json::to_string_pretty(value).map_err(|source| ReportError::Json {
        path: path.to_path_buf(),
        source,
    })?;
    text.push('\n');
    std::fs::write(path, text).map_err(|source| ReportError::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// Write a `serde_json::Value` to `path` as pretty JSON with a trailing newline.
pub fn write_json_value(path: &Path, value: &Value) -> Result<(), ReportError> {
    write_json(path, value)
}
