//! Error positions that do not mislead. An unclosed `/*` is reported at the
//! comment, as no field; a UTF-8 byte-order mark is accepted and positions count from the
//! character after it; a field that took its default is reported at the enclosing field (or the
//! file's outer struct) and the message says so, never at 1:1 as if it were written there; a
//! field name inside a string (or a comment) is never taken for the key.

use diffdrive::scene::{load_robot, locate_field, parse_robot, SceneError};
use std::path::Path;

fn p1() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/robots/p1.ron"))
        .unwrap()
}

/// The 1-based line of the first line of `src` containing `needle`.
fn line_of(src: &str, needle: &str) -> usize {
    src.lines().position(|l| l.contains(needle)).unwrap() + 1
}

#[test]
fn an_unclosed_block_comment_is_reported_at_the_comment_as_no_field() {
    let src = p1().replacen(
        "    resistance:",
        "    /* forgot to close\n    resistance:",
        1,
    );
    let e = parse_robot(Path::new("r.ron"), &src).unwrap_err();
    assert_eq!(e.field, None, "{e}");
    let line = line_of(&src, "/* forgot");
    let column = src.lines().nth(line - 1).unwrap().find("/*").unwrap() + 1;
    assert_eq!((e.line, e.column), (line, column), "{e}");
    assert!(e.message.contains("never closed"), "{e}");
    // A closed one is only a comment.
    let src = p1().replacen("    resistance:", "    /* closed */ resistance:", 1);
    parse_robot(Path::new("r.ron"), &src).unwrap();
}

fn temp_file(tag: &str, bytes: &[u8]) -> std::path::PathBuf {
    let p = std::env::temp_dir().join(format!(
        "diffdrive-positions-{}-{tag}.ron",
        std::process::id()
    ));
    std::fs::write(&p, bytes).unwrap();
    p
}

#[test]
fn a_byte_order_mark_is_accepted_and_does_not_shift_positions() {
    let plain = temp_file("plain", p1().as_bytes());
    let bom = temp_file("bom", format!("\u{feff}{}", p1()).as_bytes());
    assert_eq!(load_robot(&bom).unwrap(), load_robot(&plain).unwrap());
    // A bad value is reported at the same line:column with and without the mark.
    let bad = p1().replacen("resistance: 3.01", "resistance: -3.01", 1);
    let plain_bad = temp_file("plain-bad", bad.as_bytes());
    let bom_bad = temp_file("bom-bad", format!("\u{feff}{bad}").as_bytes());
    let (a, b) = (
        load_robot(&plain_bad).unwrap_err(),
        load_robot(&bom_bad).unwrap_err(),
    );
    assert_eq!(
        (a.line, a.column, &a.field),
        (b.line, b.column, &b.field),
        "{a} / {b}"
    );
    assert_eq!(a.line, line_of(&bad, "resistance: -3.01"), "{a}");
    for p in [plain, bom, plain_bad, bom_bad] {
        std::fs::remove_file(p).ok();
    }
}

#[test]
fn a_defaulted_field_is_reported_at_its_enclosing_field_and_called_a_default() {
    let src = "// a comment first\nScene(\n    name: \"s\",\n    inner: Inner(discretization: Tustin),\n)\n";
    let e = SceneError::field(Path::new("s.ron"), src, "inner.rate_hz", "must be positive");
    assert_eq!((e.line, e.column), (4, 5), "{e}");
    assert!(e.message.contains("default"), "{e}");
    // Nothing of the path written: the outer struct, not 1:1 (line 1 is a comment).
    let e = SceneError::field(
        Path::new("s.ron"),
        src,
        "plant.substeps",
        "must be positive",
    );
    assert_eq!((e.line, e.column), (2, 1), "{e}");
    assert!(e.message.contains("default"), "{e}");
    // A written field is reported where it is, without the note.
    let e = SceneError::field(Path::new("s.ron"), src, "name", "bad");
    assert_eq!((e.line, e.column, e.message.as_str()), (3, 5, "bad"), "{e}");
}

#[test]
fn a_field_name_inside_a_string_or_comment_is_not_the_key() {
    let src = "Scene(\n    name: \"rate_hz: 5\",\n    // rate_hz: 6\n    note: \"a \\\" rate_hz: 7\",\n    inner: Inner(\n        rate_hz: 0.0,\n    ),\n)\n";
    assert_eq!(locate_field(src, "rate_hz"), Some((6, 9)));
    assert_eq!(locate_field(src, "inner.rate_hz"), Some((6, 9)));
    // Non-ASCII inside strings keeps byte positions right.
    let src = "Robot(\n    name: \"é rate_hz: ü\", rate_hz: 1.0,\n)\n";
    assert_eq!(locate_field(src, "rate_hz"), Some((2, 29)));
}
