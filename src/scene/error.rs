//! Errors in user input files: every one names the file, the line:column and the field.

use std::fmt;
use std::path::{Path, PathBuf};

/// A bad input file: unreadable, malformed RON, an unknown or missing field, or a value that is
/// not finite or physically impossible. The CLI prints it and exits with status 2.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneError {
    /// The file the problem is in.
    pub file: PathBuf,
    /// 1-based line (0 when the problem has no position, e.g. the file is missing).
    pub line: usize,
    /// 1-based column (0 when unknown).
    pub column: usize,
    /// Dotted path of the offending field, when there is one (e.g. `motor.inductance`).
    pub field: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl SceneError {
    /// An error at a known position.
    pub fn at(
        file: &Path,
        (line, column): (usize, usize),
        field: Option<String>,
        message: impl Into<String>,
    ) -> SceneError {
        SceneError {
            file: file.to_path_buf(),
            line,
            column,
            field,
            // Long digit runs and words quoted from the input are shortened.
            message: crate::robot::clip_message(&message.into()),
        }
    }

    /// An error about a field whose position is looked up in the file's text. A field that is
    /// not written (it took its default) is reported at the innermost enclosing field that is
    /// written, or at the file's outer struct, and the message says it is a default.
    pub fn field(file: &Path, src: &str, field: &str, message: impl Into<String>) -> SceneError {
        let message = message.into();
        if let Some(pos) = locate_field(src, field) {
            return SceneError::at(file, pos, Some(field.to_string()), message);
        }
        let parts: Vec<&str> = field.split('.').collect();
        let enclosing = (1..parts.len())
            .rev()
            .find_map(|n| locate_field(src, &parts[..n].join(".")));
        let pos = enclosing.unwrap_or_else(|| outer_position(src));
        let message = format!("{message} (`{field}` is not written in the file: its default)");
        SceneError::at(file, pos, Some(field.to_string()), message)
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if self.line > 0 {
            write!(f, ":{}:{}", self.line, self.column)?;
        }
        write!(f, ": ")?;
        if let Some(field) = &self.field {
            write!(f, "field `{field}`: ")?;
        }
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for SceneError {}

/// Finds the 1-based (line, column) of a dotted field path (`motor.inductance`, `steps[2].v`
/// is looked up as `steps` then `v`) in RON text: each path element is searched as an identifier
/// followed by `:` after the position of the previous one. Comments are skipped. Returns `None`
/// when the field is not written in the file (e.g. it took its default).
pub fn locate_field(src: &str, dotted: &str) -> Option<(usize, usize)> {
    field_offset(&blank_comments(src), dotted).map(|byte| line_col(src, byte))
}

/// The search of [`locate_field`] in text already passed through [`blank_comments`]: the byte
/// offset of the last path element's key.
pub fn field_offset(code: &str, dotted: &str) -> Option<usize> {
    let mut from = 0usize;
    let mut found = None;
    for part in dotted.split('.') {
        let name = part.split('[').next().unwrap_or(part);
        let at = find_key(&code[from..], name)? + from;
        from = at + name.len();
        found = Some(at);
    }
    found
}

/// Position of the file's outer value (its first character that is not blank or in a comment),
/// where an error about the file as a whole points; (1, 1) for an empty file.
pub fn outer_position(src: &str) -> (usize, usize) {
    let code = blank_comments(src);
    let at = code.find(|c: char| !c.is_whitespace()).unwrap_or(0);
    line_col(src, at)
}

/// Byte offset of the `/*` that is never closed, if any (strings and `//` comments skipped).
pub fn unclosed_comment(src: &str) -> Option<usize> {
    let b = src.as_bytes();
    let (mut i, mut in_str) = (0, false);
    while i < b.len() {
        match (in_str, b[i], b.get(i + 1)) {
            (true, b'\\', _) => i += 1,
            (true, b'"', _) | (false, b'"', _) => in_str = !in_str,
            (false, b'/', Some(b'/')) => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            (false, b'/', Some(b'*')) => match src[i + 2..].find("*/") {
                Some(end) => i += end + 3,
                None => return Some(i),
            },
            _ => {}
        }
        i += 1;
    }
    None
}

/// 1-based line and column of a byte offset.
pub fn line_col(src: &str, byte: usize) -> (usize, usize) {
    let before = &src[..byte.min(src.len())];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rfind('\n')
        .map_or(before.len(), |i| before.len() - i - 1)
        + 1;
    (line, col)
}

/// The identifier just before a position (the field being parsed when RON reported an error).
pub fn field_before(src: &str, line: usize, col: usize) -> Option<String> {
    let code = blank_comments(src);
    let mut offset = 0usize;
    for (i, l) in code.split_inclusive('\n').enumerate() {
        if i + 1 == line {
            offset += (col.saturating_sub(1)).min(l.len());
            break;
        }
        offset += l.len();
    }
    let head = &code[..offset.min(code.len())];
    let colon = head.rfind(':')?;
    ident_at_end(&head[..colon])
}

/// The identifier that `text` ends with (trailing blanks ignored), if any.
pub fn ident_at_end(text: &str) -> Option<String> {
    let ident: String = text
        .trim_end()
        .chars()
        .rev()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect();
    (!ident.is_empty()).then_some(ident)
}

fn find_key(code: &str, name: &str) -> Option<usize> {
    if name.is_empty() {
        return None;
    }
    let bytes = code.as_bytes();
    let mut start = 0;
    while let Some(i) = code[start..].find(name) {
        let at = start + i;
        let before_ok = at == 0 || !is_ident(bytes[at - 1]);
        let after = &code[at + name.len()..];
        let after_ok = after.bytes().next().is_some_and(|b| !is_ident(b))
            && after.trim_start().starts_with(':');
        if before_ok && after_ok {
            return Some(at);
        }
        start = at + name.len();
    }
    None
}

fn is_ident(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

/// The text with `//` and `/* */` comments and the contents of strings replaced by spaces (byte
/// offsets and line breaks preserved), so that a field name inside a comment or a string is never
/// taken for a key.
pub fn blank_comments(src: &str) -> String {
    let b = src.as_bytes();
    let mut out = b.to_vec();
    let mut i = 0;
    let mut in_str = false;
    while i < b.len() {
        if in_str {
            if b[i] == b'\\' {
                out[i] = b' ';
                if i + 1 < b.len() && b[i + 1] != b'\n' {
                    out[i + 1] = b' ';
                }
                i += 2;
                continue;
            }
            if b[i] == b'"' {
                in_str = false;
            } else if b[i] != b'\n' {
                out[i] = b' ';
            }
            i += 1;
        } else if b[i] == b'"' {
            in_str = true;
            i += 1;
        } else if b[i] == b'/' && i + 1 < b.len() && b[i + 1] == b'/' {
            while i < b.len() && b[i] != b'\n' {
                out[i] = b' ';
                i += 1;
            }
        } else if b[i] == b'/' && i + 1 < b.len() && b[i + 1] == b'*' {
            while i < b.len() && !(b[i] == b'*' && i + 1 < b.len() && b[i + 1] == b'/') {
                if b[i] != b'\n' {
                    out[i] = b' ';
                }
                i += 1;
            }
            if i < b.len() {
                out[i] = b' ';
                out[i + 1] = b' ';
                i += 2;
            }
        } else {
            i += 1;
        }
    }
    // Every byte of a multi-byte character lies inside a comment or a string and was replaced as
    // a whole by ASCII spaces, so this is still valid UTF-8.
    String::from_utf8(out).unwrap_or_else(|_| src.to_string())
}
