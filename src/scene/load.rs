//! Reading RON files into typed values, with errors that name file, line:column and field.

use super::error::{field_before, line_col, unclosed_comment, SceneError};
use serde::de::DeserializeOwned;
use std::path::Path;

/// A parsed file together with its text, kept so that later validation can point at a field.
#[derive(Clone, Debug)]
pub struct Loaded<T> {
    /// The parsed value.
    pub value: T,
    /// The file's text.
    pub source: String,
}

/// Reads an input file's text, without a leading UTF-8 byte-order mark (positions count from
/// the character after it, as editors show them); a missing or unreadable file is an error at
/// line 0 of `path`.
pub fn read_source(path: &Path) -> Result<String, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|e| SceneError {
        file: path.to_path_buf(),
        line: 0,
        column: 0,
        field: None,
        message: format!("cannot read the file: {e}"),
    })?;
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_string(),
        None => text,
    })
}

/// Reads and parses a RON file. Unknown fields are rejected by the types
/// (`#[serde(deny_unknown_fields)]`), missing ones reported by name.
pub fn load_ron<T: DeserializeOwned>(path: &Path) -> Result<Loaded<T>, SceneError> {
    let source = read_source(path)?;
    let value = parse_ron(path, &source)?;
    Ok(Loaded { value, source })
}

/// Parses RON text (the path is only used in error messages). Text from [`read_source`] has no
/// byte-order mark; one left at the start is refused by the parser.
pub fn parse_ron<T: DeserializeOwned>(path: &Path, source: &str) -> Result<T, SceneError> {
    let options = ron::Options::default().with_default_extension(
        ron::extensions::Extensions::IMPLICIT_SOME
            | ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES,
    );
    options.from_str::<T>(source).map_err(|e| {
        use ron::error::Error as E;
        if let (E::UnclosedBlockComment, Some(at)) = (&e.code, unclosed_comment(source)) {
            // Not a field's fault: point at the comment's opening.
            let message = "this `/*` comment is never closed (no `*/` after it)";
            return SceneError::at(path, line_col(source, at), None, message);
        }
        let pos = (e.span.start.line, e.span.start.col);
        let field = match &e.code {
            E::NoSuchStructField { found, .. } => Some(found.clone()),
            E::MissingStructField { field, .. } => Some(field.to_string()),
            E::DuplicateStructField { field, .. } => Some(field.to_string()),
            _ => field_before(source, pos.0, pos.1),
        };
        let message = match &e.code {
            E::MissingStructField { field, outer } => match outer {
                Some(o) => format!("missing field `{field}` in `{o}`"),
                None => format!("missing field `{field}`"),
            },
            other => other.to_string(),
        };
        let field = field.map(|f| crate::robot::clip_message(&f));
        SceneError::at(path, pos, field, message)
    })
}
