//! `run` on a race: a lap that completes gets the lap-time bounds of `bound` (cached in the
//! output folder) and its gaps; `--no-bound` leaves them null and computes nothing.

use std::process::Command;

/// `run scenes/racing/p2-d2-orca.ron --plant lpv --json --out DIR` plus `extra`: the one JSON
/// object it prints.
fn race(dir: &std::path::Path, extra: &[&str]) -> serde_json::Value {
    let o = Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .args([
            "run",
            "scenes/racing/p2-d2-orca.ron",
            "--plant",
            "lpv",
            "--json",
            "--out",
        ])
        .arg(dir)
        .args(extra)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8(o.stdout).unwrap();
    serde_json::from_str(out.lines().next().expect("one line per run")).unwrap()
}

#[test]
fn a_completed_race_gets_the_bounds_and_no_bound_skips_them() {
    let dir = crate::support::scratch::fresh_dir("run-bounds", "with");
    let bound = Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .args(["bound", "scenes/racing/p2-d2-orca.ron", "--json"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(bound.status.success());
    // One array with an object per robot.
    let all: serde_json::Value = serde_json::from_slice(&bound.stdout).unwrap();
    let b = &all[0];

    let m = &race(&dir, &[])["metrics"];
    let lap = m["lap_time_s"]
        .as_f64()
        .expect("P2 completes its lap on the LPV plant");
    let lower = b["lower_bound_s"].as_f64().unwrap();
    let reference = b["reference_lap_s"].as_f64().unwrap();
    assert_eq!(m["lower_bound_s"].as_f64(), Some(lower));
    assert_eq!(m["reference_lap_s"].as_f64(), Some(reference));
    assert_eq!(m["gap_to_reference"].as_f64(), Some(lap / reference - 1.0));
    assert_eq!(m["ratio_to_bound"].as_f64(), Some(lap / lower));
    assert!(
        dir.join("bound-cache").is_dir(),
        "the bounds are cached in --out"
    );

    let dir = crate::support::scratch::fresh_dir("run-bounds", "without");
    let m = &race(&dir, &["--no-bound"])["metrics"];
    assert!(m["lap_time_s"].as_f64().is_some());
    for k in [
        "lower_bound_s",
        "reference_lap_s",
        "gap_to_reference",
        "ratio_to_bound",
    ] {
        assert!(m[k].is_null(), "{k} with --no-bound: {}", m[k]);
    }
    assert!(
        !dir.join("bound-cache").exists(),
        "--no-bound computes no bound"
    );
}
