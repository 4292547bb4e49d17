//! Reading RON files into typed values, with errors that name file, line:column and field.

use super::error::{
    blank_comments, field_before, ident_at_end, line_col, unclosed_comment, SceneError,
};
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

/// Largest input file the program reads, bytes: 16 MiB, about 400 times the largest bundled
/// input (the ORCA track) and room for a sweep of a million listed values. Every input file
/// (scene, robot, track, weights, sweep, the sweep's base scene and the manifest `sweep.json`
/// of a results folder) is read through [`read_capped`].
pub const MAX_INPUT_BYTES: u64 = 16 * 1024 * 1024;

/// Reads a whole file of at most [`MAX_INPUT_BYTES`]. At most one byte more than the cap is
/// read, so a larger file, or an endless one such as `/dev/zero`, is refused (an
/// `InvalidData` error saying so) without filling memory.
pub fn read_capped(path: &Path) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    let file = std::fs::File::open(path)?;
    let mut bytes = Vec::new();
    file.take(MAX_INPUT_BYTES + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "larger than {} MiB ({MAX_INPUT_BYTES} bytes), the limit of an input file",
                MAX_INPUT_BYTES >> 20
            ),
        ));
    }
    Ok(bytes)
}

/// [`read_capped`] as UTF-8 text (invalid UTF-8 is an `InvalidData` error, as in
/// `std::fs::read_to_string`).
pub fn read_capped_text(path: &Path) -> std::io::Result<String> {
    String::from_utf8(read_capped(path)?).map_err(|_| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        )
    })
}

/// Reads an input file's text (at most [`MAX_INPUT_BYTES`]), without a leading UTF-8
/// byte-order mark (positions count from the character after it, as editors show them); a
/// missing, unreadable or too large file is an error at line 0 of `path`.
pub fn read_source(path: &Path) -> Result<String, SceneError> {
    let text = read_capped_text(path).map_err(|e| SceneError {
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
            // An unknown variant is the value of the key that encloses it (a list item's list).
            E::NoSuchEnumVariant { .. } => {
                enclosing_key(source, pos.0, pos.1).or_else(|| field_before(source, pos.0, pos.1))
            }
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

/// The key whose value holds the position (1-based line, column): walking back from it, the
/// identifier before the first `:` that is not inside a value closed before the position (a
/// list item's own fields are skipped, so an item of `segments: [..]` gives `segments`).
fn enclosing_key(src: &str, line: usize, col: usize) -> Option<String> {
    let code = blank_comments(src);
    let mut offset = 0usize;
    for (i, l) in code.split_inclusive('\n').enumerate() {
        if i + 1 == line {
            offset += col.saturating_sub(1).min(l.len());
            break;
        }
        offset += l.len();
    }
    let bytes = code.as_bytes();
    let mut depth = 0i64;
    for at in (0..offset.min(bytes.len())).rev() {
        match bytes[at] {
            b')' | b']' | b'}' => depth += 1,
            b'(' | b'[' | b'{' => depth -= 1,
            b':' if depth <= 0 => {
                return ident_at_end(&code[..at]);
            }
            _ => {}
        }
    }
    None
}
