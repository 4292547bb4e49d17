//! Guarantee: a robot file's `contact: Contact(caster_x, friction_coefficient, cg_height,
//! caster_rolling_resistance)` is read as written, its fields default as documented, and every
//! invalid contact field is reported with its file, line and field (a `SceneError`, never a
//! panic).

use diffdrive::scene::parse_robot;
use std::path::Path;

fn table1() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/robots/table1.ron");
    std::fs::read_to_string(path).expect("table1.ron")
}

/// table1.ron with `contact` (the text inside `Contact(..)`) added as the last field, on its own
/// line.
fn with_contact(contact: &str) -> String {
    let text = table1();
    let end = text.rfind(')').expect("closing parenthesis");
    format!(
        "{}\n    contact: Contact({contact}),\n{}",
        &text[..end],
        &text[end..]
    )
}

#[test]
fn contact_fields_are_read_and_default() {
    let text = with_contact("caster_x: Some(-0.1), friction_coefficient: 0.3, cg_height: 0.05");
    let r = parse_robot(
        Path::new("r.ron"),
        &text.replace("cg_offset: 0.025", "cg_offset: -0.025"),
    )
    .expect("valid");
    assert_eq!(r.contact.caster_x, Some(-0.1));
    assert_eq!(r.contact.friction_coefficient, 0.3);
    assert_eq!(r.contact.cg_height, 0.05);
    assert_eq!(r.contact.caster_rolling_resistance, 0.0);
    let d = parse_robot(Path::new("r.ron"), &with_contact("")).expect("valid");
    assert_eq!(d.contact.caster_x, None);
    assert_eq!(d.contact.friction_coefficient, 0.8);
    assert_eq!(d.contact.cg_height, 0.0);
    let zero = parse_robot(
        Path::new("r.ron"),
        &with_contact("friction_coefficient: 0.0"),
    );
    assert!(zero.is_ok(), "mu = 0 is a valid (ice) floor: {zero:?}");
}

#[test]
fn bad_contact_fields_are_located() {
    for (contact, field) in [
        ("friction_coefficient: -0.1", "contact.friction_coefficient"),
        ("friction_coefficient: inf", "contact.friction_coefficient"),
        ("cg_height: -0.01", "contact.cg_height"),
        ("cg_height: 0.28", "contact.cg_height"),
        (
            "caster_rolling_resistance: -0.02",
            "contact.caster_rolling_resistance",
        ),
        ("caster_x: Some(0.5)", "contact.caster_x"),
    ] {
        let text = with_contact(contact);
        let e = parse_robot(Path::new("bad.ron"), &text).expect_err(contact);
        println!("{e}");
        assert_eq!(e.field.as_deref(), Some(field), "{e}");
        let line = text
            .lines()
            .position(|l| l.trim_start().starts_with("contact: Contact("))
            .unwrap()
            + 1;
        assert_eq!(e.line, line, "{e}");
        assert!(e.to_string().starts_with("bad.ron:"), "{e}");
    }
}
