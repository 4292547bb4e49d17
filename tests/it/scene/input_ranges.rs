//! Guarantee: every numeric input has a plausible range and every work knob a ceiling, from the
//! one table of `diffdrive::scene::ranges`, mirrored in `docs/input-ranges.md`. A value just
//! outside a range is refused at load (a `SceneError` naming file, line, field and the range;
//! exit status 2 from the CLI), the edge value just inside still loads, every bundled input
//! loads, and `--outside-range NAME` lets a deliberate study through with a note on stderr.

use diffdrive::scene::ranges;
use diffdrive::scene::{load_robot, load_scene, parse_robot};
use std::path::{Path, PathBuf};
use std::process::Command;

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(repo(rel)).unwrap()
}

fn diffdrive(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

/// A scratch copy of `scenes/` (robots and tracks) with `rel` rewritten: `from` (which must
/// occur) replaced by `to`. Returns the scene's path; the folder is unique per `tag`.
fn scene_variant(tag: &str, rel: &str, from: &str, to: &str) -> PathBuf {
    let src = read(&format!("scenes/{rel}"));
    assert!(src.contains(from), "`{from}` not in {rel}");
    let root = std::env::temp_dir().join(format!("diffdrive-ranges-{}-{tag}", std::process::id()));
    let sub = Path::new(rel).parent().unwrap();
    std::fs::create_dir_all(root.join(sub)).unwrap();
    for link in ["robots", "tracks"] {
        let dst = root.join(link);
        std::fs::create_dir_all(&dst).unwrap();
        for e in std::fs::read_dir(repo(&format!("scenes/{link}"))).unwrap() {
            let e = e.unwrap();
            std::fs::copy(e.path(), dst.join(e.file_name())).unwrap();
        }
    }
    let file = root.join(rel);
    std::fs::write(&file, src.replacen(from, to, 1)).unwrap();
    file
}

fn cleanup(file: &Path) {
    // The scratch root is two levels up from `<root>/<dir>/<scene>.ron`.
    if let Some(root) = file.parent().and_then(Path::parent) {
        std::fs::remove_dir_all(root).ok();
    }
}

/// Loads the variant; `Err(text)` with the error, `Ok(())` if it loads.
fn load_variant(tag: &str, rel: &str, from: &str, to: &str) -> Result<(), String> {
    let file = scene_variant(tag, rel, from, to);
    let r = load_scene(&file).map(|_| ()).map_err(|e| {
        assert!(e.line > 0, "no position: {e}");
        e.to_string()
    });
    cleanup(&file);
    r
}

#[test]
fn every_bundled_input_loads() {
    for dir in [
        "scenes/tracking",
        "scenes/validation",
        "scenes/racing",
        "scenes/robots",
        "scenes/sweeps",
    ] {
        for entry in std::fs::read_dir(repo(dir)).unwrap() {
            let p = entry.unwrap().path();
            if p.extension().is_none_or(|e| e != "ron") {
                continue;
            }
            let r = match dir {
                "scenes/robots" => load_robot(&p).map(|_| ()),
                "scenes/sweeps" => diffdrive::sweep::load_plan(&p).map(|_| ()),
                _ => load_scene(&p).map(|_| ()),
            };
            r.unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        }
    }
}

#[test]
fn the_docs_mirror_the_table() {
    let doc = read("docs/input-ranges.md");
    let table = ranges::markdown();
    let marker = "<!-- The tables below are generated";
    if std::env::var_os("DIFFDRIVE_UPDATE_DOCS").is_some() {
        let at = doc.find(marker).expect("the marker line");
        let head_end = at + doc[at..].find('\n').unwrap() + 1;
        let text = format!("{}\n{table}", &doc[..head_end]);
        std::fs::write(
            repo("docs/input-ranges.md"),
            text.trim_end().to_string() + "\n",
        )
        .unwrap();
        return;
    }
    assert!(
        doc.contains(table.trim_end()),
        "docs/input-ranges.md is out of date; its tables must read:\n{table}"
    );
}

/// table1.ron with `from` replaced by `to`.
fn robot_with(from: &str, to: &str) -> String {
    let text = read("scenes/robots/table1.ron");
    assert!(text.contains(from), "{from}");
    text.replacen(from, to, 1)
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

#[test]
fn robot_values_outside_their_range_are_refused_at_their_line() {
    for (from, to, field) in [
        ("chassis_mass: 2.76", "chassis_mass: 1e-300", "chassis_mass"),
        ("wheel_mass: 0.32", "wheel_mass: 1e-300", "wheel_mass"),
        (
            "wheel_inertia: 1.67e-6",
            "wheel_inertia: 1e-300",
            "wheel_inertia",
        ),
        (
            "chassis_length: 0.28",
            "chassis_length: 1e300",
            "chassis_length",
        ),
        (
            "chassis_width: 0.25",
            "chassis_width: 1e300",
            "chassis_width",
        ),
        ("gear_ratio: 50.0", "gear_ratio: 1e5", "motor.gear_ratio"),
        (
            "supply_voltage: None",
            "supply_voltage: Some(1e-300)",
            "motor.supply_voltage",
        ),
        (
            "supply_voltage: None",
            "supply_voltage: Some(1e300)",
            "motor.supply_voltage",
        ),
        (
            "supply_voltage: None",
            "supply_voltage: Some(1001.0)",
            "motor.supply_voltage",
        ),
        (
            "supply_voltage: None",
            "supply_voltage: Some(0.99)",
            "motor.supply_voltage",
        ),
    ] {
        let text = robot_with(from, to);
        let e = parse_robot(Path::new("r.ron"), &text).expect_err(to);
        assert_eq!(e.field.as_deref(), Some(field), "{e}");
        assert_eq!(e.line, line_of(&text, to.split(':').next().unwrap()), "{e}");
        assert!(e.message.contains("must be in"), "{e}");
        assert!(e.message.contains("--outside-range"), "{e}");
    }
}

#[test]
fn robot_edge_values_inside_their_range_load() {
    for (from, to) in [
        ("supply_voltage: None", "supply_voltage: Some(1.0)"),
        ("supply_voltage: None", "supply_voltage: Some(1000.0)"),
        ("gear_ratio: 50.0", "gear_ratio: 1e4"),
        ("damping: 3.29e-6", "damping: 0.0"),
    ] {
        let text = robot_with(from, to);
        parse_robot(Path::new("r.ron"), &text).unwrap_or_else(|e| panic!("{to}: {e}"));
    }
}

/// table1.ron with a `contact: Contact(..)` line.
fn robot_with_contact(contact: &str) -> String {
    let text = read("scenes/robots/table1.ron");
    let end = text.rfind(')').unwrap();
    format!(
        "{}\n    contact: Contact({contact}),\n{}",
        &text[..end],
        &text[end..]
    )
}

#[test]
fn friction_outside_its_range_is_refused_but_the_frictionless_floor_loads() {
    for mu in ["1e-300", "-0.0", "1e300", "3.01", "0.0009"] {
        let text = robot_with_contact(&format!("friction_coefficient: {mu}"));
        let e = parse_robot(Path::new("r.ron"), &text).expect_err(mu);
        assert_eq!(
            e.field.as_deref(),
            Some("contact.friction_coefficient"),
            "{e}"
        );
        assert!(e.message.contains("0 or [0.001, 3]"), "{e}");
    }
    for mu in ["0.0", "0.001", "3.0"] {
        let text = robot_with_contact(&format!("friction_coefficient: {mu}"));
        parse_robot(Path::new("r.ron"), &text).unwrap_or_else(|e| panic!("{mu}: {e}"));
    }
    let text = robot_with_contact("caster_rolling_resistance: 1e300");
    let e = parse_robot(Path::new("r.ron"), &text).unwrap_err();
    assert_eq!(
        e.field.as_deref(),
        Some("contact.caster_rolling_resistance")
    );
}

const TRACKING: &str = "tracking/p1-d1-pi3.ron";
const VALIDATE: &str = "validation/validate.ron";
const RACING: &str = "racing/p1-d1-orca.ron";
const PLANT: &str = "substeps: 1, lpv_relinearize_period: 0.06666666666666667";
const HOLD: &str = "Hold(duration: 1.0, v_c: 1.0, omega_c: 0.0)";
const CHIRP: &str =
    "Sweep(duration: 3.0, v_c: 2.0, omega_c: 0.0, amplitude: 1.0, f0_hz: 0.2, f1_hz: 3.0)";
const MPC: &str =
    "mpc: Mpc(horizon: 15, rate_hz: 15.0, q_rho: 1e6, r: 0.3, trust_region: 1.5, v_max: 2.0,";

fn mpc_with(extra: &str) -> String {
    MPC.replacen("horizon: 15,", &format!("horizon: 15, {extra},"), 1)
}

/// (scene, from, to, the field the message must name), each value just outside its range.
fn refused_scene_values() -> Vec<(&'static str, &'static str, String, &'static str)> {
    let chirp = |f: &str| CHIRP.replacen("f0_hz: 0.2, f1_hz: 3.0", f, 1);
    vec![
        (TRACKING, "rate_hz: 1000.0", "rate_hz: 9.99".into(), "inner.rate_hz"),
        (TRACKING, "rate_hz: 1000.0", "rate_hz: 100001.0".into(), "inner.rate_hz"),
        (TRACKING, PLANT, PLANT.replace("substeps: 1", "substeps: 101"), "plant.substeps"),
        (TRACKING, PLANT, PLANT.replace("0.06666666666666667", "1e300"), "plant.lpv_relinearize_period"),
        (TRACKING, PLANT, PLANT.replace("0.06666666666666667", "1e-300"), "plant.lpv_relinearize_period"),
        (TRACKING, "speed: 2.0,", "speed: 100.0,".into(), "reference.speed"),
        (TRACKING, "speed: 2.0,", "speed: 0.00099,".into(), "reference.speed"),
        (TRACKING, "Line(length: 5.0)", "Line(length: 100001.0)".into(), "segments[0].length"),
        (TRACKING, "rate_hz: 15.0", "rate_hz: 0.09".into(), "task.rate_hz"),
        (TRACKING, "zeta_1: 0.7071067811865476", "zeta_1: 11.0".into(), "gains.zeta_1"),
        (TRACKING, "v_r: 2.0", "v_r: 51.0".into(), "gains.v_r"),
        (VALIDATE, HOLD, "Hold(duration: 1.0, v_c: 1e300, omega_c: 0.0)".into(), "sequence[0].v_c"),
        (VALIDATE, HOLD, "Hold(duration: 1.0, v_c: 50.1, omega_c: 0.0)".into(), "sequence[0].v_c"),
        (VALIDATE, HOLD, "Hold(duration: 1.0, v_c: 1.0, omega_c: 100.1)".into(), "sequence[0].omega_c"),
        (VALIDATE, HOLD, "Hold(duration: 1.0, v_c: 49.0, omega_c: 20.0)".into(), "sequence[0].v_c"),
        (VALIDATE, CHIRP, chirp("f0_hz: 0.2, f1_hz: 1e6"), "sequence[4].f1_hz"),
        (VALIDATE, CHIRP, chirp("f0_hz: 0.2, f1_hz: 500.0"), "sequence[4].f1_hz"),
        (VALIDATE, CHIRP, chirp("f0_hz: 3.0, f1_hz: 0.2"), "sequence[4].f0_hz"),
        (VALIDATE, CHIRP, CHIRP.replace("amplitude: 1.0", "amplitude: 1e300"), "sequence[4].amplitude"),
        (RACING, "scale: 5.0", "scale: 1000.0".into(), "scale"),
        (RACING, "laps: 1,", "laps: 1001,".into(), "laps"),
        (RACING, "laps: 1,\n        max_time: 120.0", "laps: 1000,\n        max_time: 10.0".into(), "laps"),
        (RACING, "max_time: 120.0", "max_time: 1e6".into(), "max_time"),
        (RACING, MPC, MPC.replace("q_rho: 1e6", "q_rho: 1e300"), "q_rho"),
        (RACING, MPC, MPC.replace("q_rho: 1e6", "q_rho: 1e-300"), "q_rho"),
        (RACING, MPC, MPC.replace("r: 0.3", "r: 1e300"), "mpc.r"),
        (RACING, MPC, MPC.replace("trust_region: 1.5", "trust_region: 1e300"), "trust_region"),
        (RACING, MPC, MPC.replace("trust_region: 1.5", "trust_region: 1e-300"), "trust_region"),
        (RACING, MPC, mpc_with("slack_linear_weight: 1e300"), "slack_linear_weight"),
        (RACING, MPC, mpc_with("solver: Clarabel(iterative_refinement: false, static_regularization: false, equilibrate_max_iter: 4294967295, tolerance: 1e-8, max_iter: 100)"), "solver.equilibrate_max_iter"),
        (RACING, MPC, mpc_with("solver: Clarabel(iterative_refinement: false, static_regularization: false, equilibrate_max_iter: 0, tolerance: 1e-8, max_iter: 100)"), "solver.equilibrate_max_iter"),
        (RACING, MPC, mpc_with("solver: Clarabel(iterative_refinement: false, static_regularization: false, equilibrate_max_iter: 10, tolerance: 1e300, max_iter: 100)"), "solver.tolerance"),
        (RACING, MPC, mpc_with("solver: Clarabel(iterative_refinement: false, static_regularization: false, equilibrate_max_iter: 10, tolerance: 1e-300, max_iter: 100)"), "solver.tolerance"),
        (RACING, MPC, mpc_with("solver: Clarabel(iterative_refinement: false, static_regularization: false, equilibrate_max_iter: 10, tolerance: 1e-8, max_iter: 1001)"), "solver.max_iter"),
    ]
}

#[test]
fn scene_values_outside_their_range_are_refused_naming_the_field() {
    for (k, (rel, from, to, field)) in refused_scene_values().into_iter().enumerate() {
        let err = load_variant(&format!("out{k}"), rel, from, &to)
            .err()
            .unwrap_or_else(|| panic!("{to} was accepted"));
        assert!(err.contains(&format!("field `{field}`")), "{to}: {err}");
        assert!(
            err.contains("must") || err.contains("cannot") || err.contains("beyond"),
            "{to}: {err}"
        );
    }
}

#[test]
fn scene_edge_values_inside_their_range_load() {
    let chirp = |f: &str| CHIRP.replacen("f0_hz: 0.2, f1_hz: 3.0", f, 1);
    let solver = |s: &str| {
        mpc_with(&format!(
            "solver: Clarabel(iterative_refinement: false, static_regularization: false, {s})"
        ))
    };
    for (k, (rel, from, to)) in [
        (
            TRACKING,
            PLANT,
            PLANT.replace("substeps: 1", "substeps: 100"),
        ),
        (TRACKING, "rate_hz: 1000.0", "rate_hz: 100000.0".into()),
        (TRACKING, "speed: 2.0,", "speed: 50.0,".into()),
        (
            VALIDATE,
            HOLD,
            "Hold(duration: 1.0, v_c: 50.0, omega_c: 0.0)".into(),
        ),
        (
            VALIDATE,
            HOLD,
            "Hold(duration: 1.0, v_c: 0.0, omega_c: 100.0)".into(),
        ),
        (VALIDATE, CHIRP, chirp("f0_hz: 3.0, f1_hz: 3.0")),
        (VALIDATE, CHIRP, chirp("f0_hz: 0.2, f1_hz: 499.0")),
        (RACING, "scale: 5.0", "scale: 100.0".into()),
        (RACING, "laps: 1,", "laps: 3,".into()),
        (RACING, MPC, MPC.replace("q_rho: 1e6", "q_rho: 1e10")),
        (
            RACING,
            MPC,
            solver("equilibrate_max_iter: 100, tolerance: 1e-2, max_iter: 1000"),
        ),
        (
            RACING,
            MPC,
            solver("equilibrate_max_iter: 1, tolerance: 1e-12, max_iter: 1"),
        ),
    ]
    .into_iter()
    .enumerate()
    {
        load_variant(&format!("in{k}"), rel, from, &to).unwrap_or_else(|e| panic!("{to}: {e}"));
    }
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn cli_operating_points_and_budgets_are_refused_with_status_2() {
    let p2 = "scenes/robots/p2.ron";
    for (args, flag) in [
        (vec!["analyze", p2, "--v", "100", "--omega", "1.2"], "--v"),
        (
            vec!["analyze", p2, "--v", "2", "--omega", "100.5"],
            "--omega",
        ),
        (vec!["inner", p2, "--design", "d2", "--v", "50.5"], "--v"),
        (
            vec!["tune", p2, "--omega", "-101", "--starts", "0"],
            "--omega",
        ),
        (vec!["tune", p2, "--starts", "21"], "--starts"),
        (vec!["tune", p2, "--starts", "100"], "--starts"),
        (vec!["inner", p2, "--gains", "10.8,12.5,8.5,1e-7"], "z2"),
        (
            vec!["analyze", p2, "--outside-range", "no.such.entry"],
            "--outside-range",
        ),
    ] {
        let out = diffdrive(&args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    let out = diffdrive(&["analyze", p2, "--v", "50", "--omega", "-100"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

#[test]
fn an_override_lets_a_deliberate_study_through_and_says_so() {
    let dir =
        std::env::temp_dir().join(format!("diffdrive-ranges-override-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let robot = dir.join("mu5.ron");
    std::fs::write(&robot, robot_with_contact("friction_coefficient: 5.0")).unwrap();
    let robot = robot.to_str().unwrap();
    let out = diffdrive(&["analyze", robot]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("contact.friction_coefficient") && err.contains(":2"),
        "{err}"
    );
    let out = diffdrive(&[
        "analyze",
        robot,
        "--outside-range",
        "contact.friction_coefficient",
    ]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(
        err.contains("note:") && err.contains("contact.friction_coefficient") && err.contains('5'),
        "{err}"
    );
    // The override lifts the plausible range only, not the hard checks.
    std::fs::write(
        dir.join("neg.ron"),
        robot_with_contact("friction_coefficient: -1.0"),
    )
    .unwrap();
    let out = diffdrive(&[
        "analyze",
        dir.join("neg.ron").to_str().unwrap(),
        "--outside-range",
        "contact.friction_coefficient",
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_sweep_stability_yaw_rate_outside_its_range_is_refused() {
    let dir = std::env::temp_dir().join(format!("diffdrive-ranges-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = repo("scenes/racing/p2-d2-orca.ron");
    let text = format!(
        "Sweep(\n  name: \"x\",\n  base: \"{}\",\n  axes: [\n    Axis(field: \"robots[0].cg_offset\", values: List([0.0])),\n  ],\n  stability_omega: 1e300,\n)\n",
        base.display()
    );
    let file = dir.join("s.ron");
    std::fs::write(&file, &text).unwrap();
    let Err(e) = diffdrive::sweep::load_plan(&file) else {
        panic!("stability_omega 1e300 was accepted")
    };
    assert_eq!(e.field.as_deref(), Some("stability_omega"), "{e}");
    assert_eq!(e.line, 7, "{e}");
    std::fs::write(&file, text.replace("1e300", "-100.0")).unwrap();
    diffdrive::sweep::load_plan(&file).unwrap_or_else(|e| panic!("{e}"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn plant_steps_beyond_the_budget_are_refused_before_the_run() {
    // 1 011 s at 1 kHz is 1.011e6 samples: 100 substeps make 1.011e8 plant steps, beyond
    // 10 times the 2e6-sample cap; 10 substeps (1.011e7) are within it.
    let long = "Hold(duration: 1000.0, v_c: 1.0, omega_c: 0.0)";
    let file = scene_variant("steps", VALIDATE, HOLD, long);
    let text = std::fs::read_to_string(&file).unwrap();
    let with = |n: &str| text.replacen("substeps: 1,", &format!("substeps: {n},"), 1);
    std::fs::write(&file, with("100")).unwrap();
    let e = load_scene(&file).expect_err("1e8 plant steps were accepted");
    assert_eq!(e.field.as_deref(), Some("plant.substeps"), "{e}");
    assert!(
        e.message.contains("plant steps") && e.message.contains("--max-samples"),
        "{e}"
    );
    std::fs::write(&file, with("10")).unwrap();
    load_scene(&file).unwrap_or_else(|e| panic!("{e}"));
    cleanup(&file);
}
