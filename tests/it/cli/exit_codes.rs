//! The command line: good runs exit 0 and print parseable JSON with the documented keys; bad
//! files and parameters exit with status 2 and a message naming the file (never a panic, which
//! would be status 101).

use crate::support::independent;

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
    // The values against the independent model of `tests/independent` (eq. (2) with both
    // motors, linearised here): the poles' sum is trace A and their product det A (the
    // characteristic polynomial's s^3 and s^0 coefficients), the largest is its largest real
    // root; the DC gain is -C A^-1 B; the singular values at 0.01 rad/s by the 2x2 closed form.
    let robot = diffdrive::scene::load_robot(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/robots/p2-no-backemf.ron"
    )))
    .unwrap();
    let c = independent::charpoly(&independent::jacobian(&robot, 2.0, 1.2));
    let re: Vec<f64> = (0..4)
        .map(|k| v["poles"][k]["re"].as_f64().unwrap())
        .collect();
    assert!(v["poles"]
        .as_array()
        .unwrap()
        .iter()
        .all(|p| p["im"] == 0.0));
    let (sum, prod) = (re.iter().sum::<f64>(), re.iter().product::<f64>());
    assert!((sum + c[0]).abs() < 1e-9 * c[0].abs(), "{sum} vs {}", -c[0]);
    assert!(
        (prod - c[3]).abs() < 1e-6 * c[3].abs(),
        "{prod} vs {}",
        c[3]
    );
    let top = re.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let want = independent::largest_real_root(&robot, 2.0, 1.2).unwrap();
    assert!((top - want).abs() < 1e-6, "{top} vs {want}");
    let g = independent::dc_gain(&robot, 2.0, 1.2);
    for i in 0..2 {
        for j in 0..2 {
            let got = v["dc_gain"][i][j].as_f64().unwrap();
            assert!(
                (got - g[(i, j)]).abs() < 1e-6 * g[(i, j)].abs(),
                "dc[{i}][{j}] {got}"
            );
        }
    }
    let (hi, lo) = independent::sigma2x2(&independent::plant_at(&robot, 2.0, 1.2, 0.01));
    let db = &v["low_frequency_sigma"]["sigma_db"];
    assert!((db[0].as_f64().unwrap() - 20.0 * hi.log10()).abs() < 1e-6);
    assert!((db[1].as_f64().unwrap() - 20.0 * lo.log10()).abs() < 1e-6);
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
    assert!(out.join("p1-nonlinear-path.png").exists());
    // The metrics recomputed here from the run's CSV (every 1 kHz row, full precision): the
    // largest |x_e|, |y_e|, |theta_e|, the RMS of y_e over the rows, the largest |e_r - e_l| and
    // |e_r|, |e_l|, the largest friction use where the plant reports one.
    let text = std::fs::read_to_string(out.join("p1-nonlinear.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            // An empty cell is a value the plant does not report (e.g. friction use).
            l.split(',')
                .map(|x| {
                    if x.is_empty() {
                        f64::NAN
                    } else {
                        x.parse::<f64>().unwrap()
                    }
                })
                .collect()
        })
        .collect();
    let max_abs = |k: usize| rows.iter().map(|r| r[k].abs()).fold(0.0, f64::max);
    let (er, el) = (col("e_r"), col("e_l"));
    let ye = col("y_e");
    let rms = (rows.iter().map(|r| r[ye] * r[ye]).sum::<f64>() / rows.len() as f64).sqrt();
    let fu = col("friction_use");
    let friction = rows
        .iter()
        .filter(|r| !r[fu].is_nan())
        .map(|r| r[fu])
        .fold(0.0, f64::max);
    let delta = rows
        .iter()
        .map(|r| (r[er] - r[el]).abs())
        .fold(0.0, f64::max);
    for (k, want) in [
        ("max_abs_x_error", max_abs(col("x_e"))),
        ("max_abs_y_error", max_abs(ye)),
        ("max_abs_heading_error", max_abs(col("theta_e"))),
        ("rms_y_error", rms),
        ("max_abs_delta_voltage", delta),
        ("max_abs_voltage", max_abs(er).max(max_abs(el))),
        ("max_friction_use", friction),
    ] {
        let got = v["metrics"][k].as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-9 * want.abs(),
            "{k}: {got} vs {want}"
        );
    }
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
