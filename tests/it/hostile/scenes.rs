//! Hostile scene files at load: unknown fields inside enum variants (`Racing(..,
//! lap: 3)`, `Line(length, lenght)`, `Hold(.., omega)`, `Arc(.., radius)`, extras in
//! `Tracking(..)` / `Commands(..)`) are refused, and scene and robot names that would become
//! paths outside the output folder (absolute, `..`, separators, NUL, non-ASCII, too long) or
//! that repeat are refused with the field located. The unmodified scenes still load.

use diffdrive::scene::load_scene;
use std::path::{Path, PathBuf};

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// Writes `scenes/<rel>` with `from` replaced by `to` (which must occur) into a temporary
/// folder laid out like `scenes/` (so `../robots/..` and `../tracks/..` resolve), loads it and
/// returns the error text, or `None` if it loads.
fn load_mutated(rel: &str, from: &str, to: &str) -> Option<String> {
    let src = std::fs::read_to_string(repo(&format!("scenes/{rel}"))).unwrap();
    assert!(src.contains(from), "`{from}` not in {rel}");
    let tag = format!("{:x}", fxhash(&(rel.to_string() + from + to)));
    let root = std::env::temp_dir().join(format!(
        "diffdrive-hostile-scenes-{}-{tag}",
        std::process::id()
    ));
    let sub = Path::new(rel).parent().unwrap();
    std::fs::create_dir_all(root.join(sub)).unwrap();
    for link in ["robots", "tracks"] {
        let dst = root.join(link);
        if !dst.exists() {
            std::fs::create_dir_all(&dst).unwrap();
            for e in std::fs::read_dir(repo(&format!("scenes/{link}"))).unwrap() {
                let e = e.unwrap();
                std::fs::copy(e.path(), dst.join(e.file_name())).unwrap();
            }
        }
    }
    let file = root.join(rel);
    std::fs::write(&file, src.replacen(from, to, 1)).unwrap();
    let r = load_scene(&file).err().map(|e| e.to_string());
    std::fs::remove_dir_all(&root).ok();
    r
}

/// A small deterministic string hash (FNV-1a) for unique folder names.
fn fxhash(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
    })
}

#[test]
fn the_shipped_scenes_load() {
    for rel in [
        "tracking/p1-d1-pi3.ron",
        "tracking/p2-d2-pi5.ron",
        "racing/p1-d1-orca.ron",
        "validation/validate.ron",
    ] {
        assert_eq!(load_mutated(rel, "Scene(", "Scene("), None, "{rel}");
    }
}

#[test]
fn unknown_fields_inside_variants_are_refused() {
    for (rel, from, to, field) in [
        (
            "racing/p1-d1-orca.ron",
            "laps: 1,",
            "laps: 1, lap: 3,",
            "lap",
        ),
        (
            "tracking/p1-d1-pi3.ron",
            "Line(length: 5.0)",
            "Line(length: 2.0, lenght: 50.0)",
            "lenght",
        ),
        (
            "tracking/p1-d1-pi3.ron",
            "Arc(curvature: 1.0471975511965976,",
            "Arc(radius: 3.0, curvature: 1.0471975511965976,",
            "radius",
        ),
        (
            "tracking/p1-d1-pi3.ron",
            "rate_hz: 15.0,",
            "rate_hz: 15.0, extra: 1.0,",
            "extra",
        ),
        (
            "validation/validate.ron",
            "Hold(duration: 1.0, v_c: 1.0, omega_c: 0.0)",
            "Hold(duration: 1.0, v_c: 1.0, omega_c: 0.0, omega: 5.0)",
            "omega",
        ),
    ] {
        let err = load_mutated(rel, from, to);
        let err = err.unwrap_or_else(|| panic!("{rel}: `{to}` was accepted"));
        assert!(err.contains(field), "{rel}: {err}");
    }
}

#[test]
fn unsafe_or_repeated_names_are_refused_at_the_name() {
    let rel = "tracking/p1-d1-pi3.ron";
    let long = "x".repeat(65);
    for bad in [
        "/abs/path/R",
        "../../X",
        "a/b",
        "..",
        "nul\\u{0}",
        "é",
        long.as_str(),
    ] {
        let to = format!("RobotCase(name: \"{bad}\",");
        let err = load_mutated(rel, "RobotCase(name: \"p1\",", &to)
            .unwrap_or_else(|| panic!("robot name {bad:?} was accepted"));
        assert!(err.contains("robots[0].name"), "{bad:?}: {err}");
        let to = format!("name: \"{bad}\",");
        let err = load_mutated(rel, "name: \"tracking-p1-d1-pi3\",", &to)
            .unwrap_or_else(|| panic!("scene name {bad:?} was accepted"));
        assert!(err.contains("the scene name"), "{bad:?}: {err}");
    }
    let two = "RobotCase(name: \"p1\", file: \"../robots/p1.ron\", gains: D1),\n        \
               RobotCase(name: \"p1\", file: \"../robots/p2.ron\", gains: D2),";
    let err = load_mutated(
        rel,
        "RobotCase(name: \"p1\", file: \"../robots/p1.ron\", gains: D1),",
        two,
    )
    .expect("two robots named p1 were accepted");
    assert!(
        err.contains("robots[1].name") && err.contains("same name"),
        "{err}"
    );
}

#[test]
fn runs_too_large_to_record_are_refused_with_the_estimate() {
    // 1e6 s at 1 kHz is 1e9 samples, beyond the default 2e6.
    for (rel, from, to) in [
        (
            "validation/validate.ron",
            "Hold(duration: 1.0, v_c: 1.0, omega_c: 0.0)",
            "Hold(duration: 1e6, v_c: 1.0, omega_c: 0.0)",
        ),
        ("tracking/p1-d1-pi3.ron", "Line(length: 5.0)", "Line(length: 1e9)"),
        ("tracking/p1-d1-pi3.ron", "speed: 2.0,", "speed: 1e-6,"),
        (
            "tracking/p1-d1-pi3.ron",
            "Arc(curvature: 1.0471975511965976, angle: 1.5707963267948966)",
            "Arc(curvature: 0.001, angle: 1e6)",
        ),
        // Two durations of 1e308 sum to infinity.
        (
            "validation/validate.ron",
            "Hold(duration: 1.0, v_c: 1.0, omega_c: 0.0),\n            Hold(duration: 1.0, v_c: 2.0, omega_c: 0.0)",
            "Hold(duration: 1e308, v_c: 1.0, omega_c: 0.0),\n            Hold(duration: 1e308, v_c: 2.0, omega_c: 0.0)",
        ),
    ] {
        let err = load_mutated(rel, from, to).unwrap_or_else(|| panic!("{to} was accepted"));
        assert!(
            err.contains("samples") || err.contains("finite") || err.contains("must be"),
            "{to}: {err}"
        );
        assert!(err.len() < 600, "{to}: message too long: {err}");
    }
    // The message carries the estimate: 1e6 s * 1000 Hz + 1 = 1.000e9 samples.
    let err = load_mutated(
        "validation/validate.ron",
        "Hold(duration: 1.0, v_c: 1.0, omega_c: 0.0)",
        "Hold(duration: 1e6, v_c: 1.0, omega_c: 0.0)",
    )
    .unwrap();
    assert!(err.contains("1.000e9 samples"), "{err}");
}

#[test]
fn the_cap_is_the_callers_to_raise() {
    // The same 1e9-sample scene loads with a cap of 1e10 (what `run --max-samples 1e10` passes).
    let src = std::fs::read_to_string(repo("scenes/validation/validate.ron")).unwrap();
    let root = std::env::temp_dir().join(format!("diffdrive-hostile-cap-{}", std::process::id()));
    std::fs::create_dir_all(root.join("validation")).unwrap();
    std::fs::create_dir_all(root.join("robots")).unwrap();
    for e in std::fs::read_dir(repo("scenes/robots")).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), root.join("robots").join(e.file_name())).unwrap();
    }
    let f = root.join("validation/v.ron");
    let text = src.replacen(
        "Hold(duration: 1.0, v_c: 1.0, omega_c: 0.0)",
        "Hold(duration: 1e6, v_c: 1.0, omega_c: 0.0)",
        1,
    );
    std::fs::write(&f, text).unwrap();
    assert!(load_scene(&f).is_err());
    assert!(diffdrive::scene::load_scene_with(&f, 1e10).is_ok());
    std::fs::remove_dir_all(&root).ok();
}

#[test]
fn runs_shorter_than_one_outer_period_are_refused() {
    // Line(length: 1e-300) at 2 m/s lasts ~1e-300 s (plus the rest of the path), so shrink
    // every segment: one line of 1e-300 m.
    let src = std::fs::read_to_string(repo("scenes/tracking/p1-d1-pi3.ron")).unwrap();
    let start = src.find("segments: [").unwrap();
    let end = start + src[start..].find(']').unwrap() + 1;
    let from = &src[start..end];
    let err = load_mutated(
        "tracking/p1-d1-pi3.ron",
        from,
        "segments: [Line(length: 1e-300)]",
    )
    .expect("a 5e-301 s run was accepted");
    assert!(
        err.contains("less than one outer-loop period") || err.contains("length"),
        "{err}"
    );
}

#[test]
fn an_unknown_variant_names_the_key_that_holds_it() {
    // Not the last field of the item before it (`angle` of the Arc before the bad segment).
    let err = load_mutated(
        "tracking/p1-d1-pi3.ron",
        "Line(length: 4.0)",
        "Spiral(length: 4.0)",
    )
    .expect("an unknown segment was accepted");
    assert!(
        err.contains("field `segments`") && err.contains("Spiral"),
        "{err}"
    );
    let err = load_mutated(
        "validation/validate.ron",
        "Hold(duration: 1.0, v_c: 2.0, omega_c: 1.0)",
        "Hld(duration: 1.0, v_c: 2.0, omega_c: 1.0)",
    )
    .expect("an unknown command piece was accepted");
    assert!(
        err.contains("field `sequence`") && err.contains("Hld"),
        "{err}"
    );
    let err = load_mutated(
        "tracking/p1-d1-pi3.ron",
        "default: Physics",
        "default: Phys",
    )
    .expect("an unknown plant was accepted");
    assert!(err.contains("field `default`"), "{err}");
}
