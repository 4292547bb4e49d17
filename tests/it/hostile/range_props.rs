//! Property tests of the table of plausible ranges (`diffdrive::scene::ranges`): a bundled robot
//! or scene has one of its numbers replaced by a value drawn across and beyond that number's
//! range (its edges, just outside them, inside, zero, negative zero, a negated edge, 1e+-300).
//! A value outside the range is always refused with a located error (never loaded); a value
//! inside it is never refused *for its range* (a hard check of the same field, such as a c.g.
//! beyond the chassis, may still refuse it). In-process, so a panic fails the test.
//! `DIFFDRIVE_PROPTEST_CASES` and `DIFFDRIVE_PROPTEST_RANDOM` work as in `hostile_props.rs`.

use crate::support::hostile as hostile_common;

use diffdrive::scene::ranges::{self, Range};
use diffdrive::scene::{load_scene, parse_robot};
use hostile_common::runner;
use proptest::prelude::*;
use std::path::{Path, PathBuf};

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// A value around `r`: an edge, just outside or inside one, inside, or an extreme.
fn value_around(r: &'static Range) -> impl Strategy<Value = f64> {
    let (lo, hi) = (r.low, r.high);
    let mid = if lo > 0.0 { (lo * hi).sqrt() } else { 0.5 * hi };
    prop_oneof![
        Just(lo),
        Just(hi),
        Just(lo * (1.0 - 1e-9) - f64::MIN_POSITIVE),
        Just(hi * (1.0 + 1e-9)),
        Just(mid),
        Just(0.0),
        Just(-0.0),
        Just(-hi),
        Just(1e-300),
        Just(1e300),
        Just(-1e300),
        (0.0f64..1.0).prop_map(move |t| lo + t * (hi - lo)),
    ]
}

fn ron_number(v: f64) -> String {
    // RON reads `{:?}` of an f64 back exactly (it always has a `.` or an exponent).
    format!("{v:?}")
}

/// (text in table1.ron, the key, its range).
const ROBOT: &[(&str, &str, &Range)] = &[
    ("chassis_mass: 2.76", "chassis_mass", &ranges::CHASSIS_MASS),
    ("wheel_mass: 0.32", "wheel_mass", &ranges::WHEEL_MASS),
    (
        "wheel_inertia: 1.67e-6",
        "wheel_inertia",
        &ranges::WHEEL_INERTIA,
    ),
    ("yaw_inertia: 0.0521", "yaw_inertia", &ranges::YAW_INERTIA),
    ("wheel_radius: 0.042", "wheel_radius", &ranges::WHEEL_RADIUS),
    (
        "chassis_length: 0.28",
        "chassis_length",
        &ranges::CHASSIS_LENGTH,
    ),
    (
        "chassis_width: 0.25",
        "chassis_width",
        &ranges::CHASSIS_WIDTH,
    ),
    ("cg_offset: 0.025", "cg_offset", &ranges::CG_OFFSET),
    (
        "inductance: 1.729e-3",
        "motor.inductance",
        &ranges::INDUCTANCE,
    ),
    ("resistance: 3.01", "motor.resistance", &ranges::RESISTANCE),
    (
        "back_emf_constant: 9.5e-3",
        "motor.back_emf_constant",
        &ranges::BACK_EMF,
    ),
    (
        "torque_constant: 9.5e-3",
        "motor.torque_constant",
        &ranges::TORQUE_CONSTANT,
    ),
    ("gear_ratio: 50.0", "motor.gear_ratio", &ranges::GEAR_RATIO),
    ("damping: 3.29e-6", "motor.damping", &ranges::DAMPING),
];

fn robot_case() -> impl Strategy<Value = (usize, f64)> {
    (0..ROBOT.len()).prop_flat_map(|i| (Just(i), value_around(ROBOT[i].2)))
}

#[test]
fn robot_values_across_their_ranges() {
    let text = std::fs::read_to_string(repo("scenes/robots/table1.ron")).unwrap();
    runner(300)
        .run(&robot_case(), |(i, v)| {
            let (from, key, range) = ROBOT[i];
            let name = from.split(':').next().unwrap();
            let src = text.replacen(from, &format!("{name}: {}", ron_number(v)), 1);
            let r = parse_robot(Path::new("r.ron"), &src);
            if !range.contains(v) {
                let e = r.expect_err("an out-of-range value loaded");
                prop_assert!(e.line > 0, "{e}");
            } else if let Err(e) = r {
                prop_assert!(
                    !(e.field.as_deref() == Some(key) && e.message.contains("plausible range")),
                    "{v} is inside the range of {key} but refused for it: {e}"
                );
            }
            Ok(())
        })
        .unwrap();
}

/// (scene under scenes/, text, the text's number replaced, the field the error names, range).
const SCENE: &[(&str, &str, &str, &Range)] = &[
    (
        "tracking/p1-d1-pi3.ron",
        "inner: Inner(rate_hz: 1000.0",
        "inner.rate_hz",
        &ranges::INNER_RATE,
    ),
    (
        "tracking/p1-d1-pi3.ron",
        "lpv_relinearize_period: 0.06666666666666667",
        "plant.lpv_relinearize_period",
        &ranges::RELINEARIZE_PERIOD,
    ),
    (
        "tracking/p1-d1-pi3.ron",
        "speed: 2.0",
        "reference.speed",
        &ranges::REFERENCE_SPEED,
    ),
    (
        "tracking/p1-d1-pi3.ron",
        "omega_n1: 1.27",
        "gains.omega_n1",
        &ranges::NATURAL_FREQUENCY,
    ),
    (
        "tracking/p1-d1-pi3.ron",
        "Line(length: 4.0",
        "segments[2].length",
        &ranges::SEGMENT_LENGTH,
    ),
    (
        "validation/validate.ron",
        "Hold(duration: 1.0, v_c: 2.0",
        "sequence[1].v_c",
        &ranges::SPEED,
    ),
    (
        "validation/validate.ron",
        "amplitude: 1.0",
        "sequence[4].amplitude",
        &ranges::CHIRP_AMPLITUDE,
    ),
    (
        "racing/p1-d1-orca.ron",
        "q_rho: 1e6",
        "q_rho",
        &ranges::Q_RHO,
    ),
    (
        "racing/p1-d1-orca.ron",
        "trust_region: 1.5",
        "trust_region",
        &ranges::TRUST_REGION,
    ),
    (
        "racing/p1-d1-orca.ron",
        "scale: 5.0",
        "scale",
        &ranges::TRACK_SCALE,
    ),
];

fn scene_case() -> impl Strategy<Value = (usize, f64)> {
    (0..SCENE.len()).prop_flat_map(|i| (Just(i), value_around(SCENE[i].3)))
}

#[test]
fn scene_values_across_their_ranges() {
    let root = std::env::temp_dir().join(format!("diffdrive-range-props-{}", std::process::id()));
    for dir in ["robots", "tracks", "tracking", "validation", "racing"] {
        std::fs::create_dir_all(root.join(dir)).unwrap();
    }
    for dir in ["robots", "tracks"] {
        for e in std::fs::read_dir(repo(&format!("scenes/{dir}"))).unwrap() {
            let e = e.unwrap();
            std::fs::copy(e.path(), root.join(dir).join(e.file_name())).unwrap();
        }
    }
    let result = runner(200).run(&scene_case(), |(i, v)| {
        let (rel, from, field, range) = SCENE[i];
        let text = std::fs::read_to_string(repo(&format!("scenes/{rel}"))).unwrap();
        let at = from.rfind(' ').unwrap();
        let to = format!("{} {}", &from[..at], ron_number(v));
        let file = root.join(rel);
        std::fs::write(&file, text.replacen(from, &to, 1)).unwrap();
        let r = load_scene(&file);
        if !range.contains(v) {
            let e = r.expect_err("an out-of-range value loaded");
            prop_assert!(e.line > 0, "{e}");
        } else if let Err(e) = r {
            prop_assert!(
                !(e.field.as_deref() == Some(field) && e.message.contains("plausible range")),
                "{v} is inside the range of {field} but refused for it: {e}"
            );
        }
        Ok(())
    });
    std::fs::remove_dir_all(&root).ok();
    result.unwrap();
}
