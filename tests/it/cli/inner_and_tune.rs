//! The `inner` and `tune` commands end to end: JSON shape, and exit status 2 (no panic) on bad
//! input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .args(args)
        .output()
        .unwrap()
}

fn robot(name: &str) -> String {
    root(&format!("scenes/robots/{name}.ron"))
        .display()
        .to_string()
}

fn assert_input_error(args: &[&str], needle: &str) {
    let out = run(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert!(
        err.contains(needle),
        "{args:?}: expected `{needle}` in {err}"
    );
}

#[test]
fn inner_json_is_one_object_with_the_required_fields() {
    let out = run(&["inner", &robot("p1"), "--design", "d1", "--json"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.trim().lines().count(), 1);
    let v: serde_json::Value = serde_json::from_str(text.trim()).unwrap();
    assert_eq!(v["stable"], true);
    assert_eq!(v["closed_loop_poles"].as_array().unwrap().len(), 8);
    assert!(v["closed_loop_poles"][0]["re"].as_f64().unwrap() < 0.0);
    for ch in ["v", "omega"] {
        for key in [
            "rise_time",
            "settling_time",
            "overshoot",
            "peak",
            "peak_time",
            "bandwidth",
        ] {
            assert!(v["channels"][ch][key].is_number(), "{ch}.{key}");
        }
    }
    for key in ["S_e", "T_e", "S_c", "T_c", "KS_e", "PS_c"] {
        let abs = v["peaks"][key].as_f64().unwrap();
        let db = v["peaks_db"][key].as_f64().unwrap();
        assert!((db - 20.0 * abs.log10()).abs() < 1e-9, "{key}");
    }
    // Same numbers as the library (a second path to them).
    let r = diffdrive::scene::load_robot(&root("scenes/robots/p1.ron")).unwrap();
    let a =
        diffdrive::control::LoopAnalysis::for_robot(&r, 2.0, 1.2, &diffdrive::control::PiGains::D1)
            .unwrap();
    assert_eq!(v["peaks"]["S_e"].as_f64().unwrap(), a.peaks.s_e.gain);
}

#[test]
fn inner_writes_figure5_and_step_responses() {
    let dir = std::env::temp_dir().join(format!("diffdrive-inner-cli-{}", std::process::id()));
    let out = run(&[
        "inner",
        &robot("p2-no-backemf"),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("D-II") && text.contains("B_omega"));
    for f in [
        "figure5.svg",
        "figure5.png",
        "inner-steps.png",
        "inner.json",
    ] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn inner_rejects_bad_input_with_status_2() {
    let p1 = robot("p1");
    assert_input_error(&["inner", &p1, "--gains", "10,nan,10,16"], "z1");
    assert_input_error(&["inner", &p1, "--gains", "10,12.5,inf,16"], "g2");
    assert_input_error(&["inner", &p1, "--gains", "-1,12.5,10,16"], "g1");
    assert_input_error(&["inner", &p1, "--gains", "1,2,3"], "four numbers");
    assert_input_error(&["inner", &p1, "--rolloff", "0"], "rolloff");
    assert_input_error(&["inner", &p1, "--rolloff", "-5"], "rolloff");
    assert_input_error(&["inner", &p1, "--v", "-1"], "--v");
    assert_input_error(&["inner", &p1, "--design", "d3"], "d3");
    assert_input_error(&["inner", &p1, "--cg-offset", "nan"], "cg_offset");
    // Gains that do not stabilise the unstable no-back-EMF P2: reported, then status 2.
    let out = run(&[
        "inner",
        &robot("p2-no-backemf"),
        "--gains",
        "10.8,12.5,0.001,0.001",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let v: serde_json::Value =
        serde_json::from_str(String::from_utf8(out.stdout).unwrap().trim()).unwrap();
    assert_eq!(v["stable"], false);
    assert!(String::from_utf8_lossy(&out.stderr).contains("not internally stable"));
}

#[test]
fn tune_json_and_bad_weights() {
    let out = run(&[
        "tune",
        &robot("p2"),
        "--starts",
        "1",
        "--seed",
        "3",
        "--json",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.trim().lines().count(), 1);
    let v: serde_json::Value = serde_json::from_str(text.trim()).unwrap();
    assert!(v["gamma"].as_f64().unwrap() > 0.0);
    assert_eq!(v["gains"].as_array().unwrap().len(), 4);
    assert_eq!(v["starts"].as_array().unwrap().len(), 2);
    assert_eq!(v["stable"], true);
    assert!(v["channels"]["omega"]["bandwidth"].is_number());
    // The first start is the paper's D-II (d < 0).
    assert_eq!(v["starts"][0]["initial"][3].as_f64().unwrap(), 3.5);
    assert!(v["gamma"].as_f64().unwrap() <= v["starts"][0]["initial_gamma"].as_f64().unwrap());

    let dir = std::env::temp_dir().join(format!("diffdrive-tune-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = std::fs::read_to_string(root("scenes/weights/default.ron")).unwrap();
    let bad = dir.join("bad.ron");
    std::fs::write(&bad, good.replace("hf_gain: 10.0", "hf_gain: inf")).unwrap();
    assert_input_error(
        &["tune", &robot("p1"), "--weights", bad.to_str().unwrap()],
        "w3[0].hf_gain",
    );
    std::fs::write(&bad, good.replace("crossover: 300.0", "crossover: 0.0")).unwrap();
    assert_input_error(
        &["tune", &robot("p1"), "--weights", bad.to_str().unwrap()],
        "unstable weight",
    );
    std::fs::write(&bad, "Weights(w1: [").unwrap();
    assert_input_error(
        &["tune", &robot("p1"), "--weights", bad.to_str().unwrap()],
        "bad.ron:1:",
    );
    assert_input_error(&["tune", &robot("p1"), "--v", "-0.5"], "--v");
    let _ = std::fs::remove_dir_all(&dir);
}
