//! The command line: good runs exit 0 and print parseable JSON with the documented keys; bad
//! files and parameters exit with status 2 and a message naming the file (never a panic, which
//! would be status 101).

use std::process::Command;

fn diffdrive(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

#[test]
fn analyze_json_has_the_documented_keys() {
    let o = diffdrive(&["analyze", "scenes/robots/p2-no-backemf.ron", "--json"]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for k in [
        "cg_offset",
        "v_eq",
        "omega_eq",
        "stable",
        "poles",
        "dc_gain",
        "mechanical_poles",
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    // docs/paper-notes.md: without back-EMF, P2 is unstable at (2, 1.2).
    assert_eq!(v["stable"], false);
    assert_eq!(v["poles"].as_array().unwrap().len(), 4);
}

#[test]
fn run_json_has_the_documented_keys() {
    let out = std::env::temp_dir().join(format!("diffdrive-cli-run-{}", std::process::id()));
    let o = diffdrive(&[
        "run",
        "scenes/tracking/p1-d1-pi5.ron",
        "--plant",
        "nonlinear",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for k in ["scene", "plant", "completed", "outcome", "metrics"] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    for k in [
        "max_abs_x_error",
        "max_abs_y_error",
        "max_abs_heading_error",
        "rms_y_error",
        "max_abs_delta_voltage",
        "max_abs_voltage",
        "omega_overshoot",
        "max_friction_use",
    ] {
        assert!(v["metrics"].get(k).is_some(), "missing metric {k}");
    }
    assert!(out.join("p1-nonlinear.csv").exists());
    assert!(out.join("p1-nonlinear-path.png").exists());
}

#[test]
fn bad_inputs_exit_with_status_2() {
    let dir = std::env::temp_dir().join(format!("diffdrive-cli-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.ron");
    std::fs::write(&bad, "Robot(chassis_mass: 1.0,").unwrap();
    let cases: Vec<Vec<String>> = vec![
        vec!["analyze".into(), "/nonexistent.ron".into()],
        vec!["analyze".into(), bad.display().to_string()],
        vec![
            "analyze".into(),
            "scenes/robots/p1.ron".into(),
            "--v".into(),
            "-1".into(),
        ],
        vec![
            "analyze".into(),
            "scenes/robots/p1.ron".into(),
            "--cg-offset".into(),
            "0.5".into(),
        ],
        vec!["run".into(), "scenes/robots/p1.ron".into()],
        vec![
            "run".into(),
            "scenes/tracking/p1-d1-pi5.ron".into(),
            "--plant".into(),
            "magic".into(),
        ],
        vec!["validate".into(), "scenes/tracking/p1-d1-pi5.ron".into()],
        vec![
            "analyze".into(),
            "scenes/robots/p1.ron".into(),
            "--map".into(),
            "nope".into(),
        ],
        vec!["no-such-command".into()],
    ];
    for args in cases {
        let a: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
        let o = diffdrive(&a);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(!o.stderr.is_empty());
    }
}
