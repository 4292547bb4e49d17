//! Bad sweep files: exit status 2 before any case runs, with file:line:col and the field.

use std::path::PathBuf;
use std::process::Command;

fn check(name: &str, body: &str, want_pos: &str, want_field: &str, want_msg: &str) {
    let dir =
        std::env::temp_dir().join(format!("diffdrive-sweep-err-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let base = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/racing/p2-d2-orca.ron");
    let text = body.replace("BASE", &format!("{base:?}"));
    let file = dir.join("bad.ron");
    std::fs::write(&file, text).unwrap();
    let out_dir = dir.join("out");
    let out = Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .args([
            "sweep",
            file.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{name}: {err}");
    let at = format!("{}:{want_pos}", file.display());
    assert!(err.contains(&at), "{name}: expected {at} in {err}");
    assert!(
        err.contains(&format!("field `{want_field}`")),
        "{name}: {err}"
    );
    assert!(
        err.contains(want_msg),
        "{name}: expected {want_msg:?} in {err}"
    );
    assert!(!err.contains("panicked"), "{name}: {err}");
    assert!(!out_dir.exists(), "{name}: nothing may run or be written");
}

#[test]
fn an_unknown_field_path_is_located() {
    check(
        "path",
        "Sweep(\n  name: \"x\",\n  base: BASE,\n  axes: [\n    Axis(field: \"task.mpc.horizn\", values: List([10])),\n  ],\n)\n",
        "5:10",
        "axes[0].field",
        "there is no field `task.mpc.horizn`",
    );
    check(
        "robotpath",
        "Sweep(\n  name: \"x\",\n  base: BASE,\n  axes: [\n    Axis(field: \"robots[0].cg_offset\", values: List([0.0])),\n    Axis(field: \"robots[0].robot.contact.mu\", values: List([0.3])),\n  ],\n)\n",
        "6:10",
        "axes[1].field",
        "there is no field `contact.mu`",
    );
    check(
        "index",
        "Sweep(\n  name: \"x\",\n  base: BASE,\n  axes: [\n    Axis(field: \"robots[3].cg_offset\", values: List([0.0])),\n  ],\n)\n",
        "5:10",
        "axes[0].field",
        "has 1 items, so no [3]",
    );
}

#[test]
fn a_wrong_value_type_is_located() {
    check(
        "type",
        "Sweep(\n  name: \"x\",\n  base: BASE,\n  axes: [\n    Axis(field: \"task.mpc.horizon\", values: List([10, 12.5])),\n  ],\n)\n",
        "5:37",
        "axes[0].values",
        "takes a whole number, got 12.5",
    );
    check(
        "kind",
        "Sweep(\n  name: \"x\",\n  base: BASE,\n  axes: [\n    Axis(field: \"task.mpc.r\", values: List([\"big\"])),\n  ],\n)\n",
        "5:31",
        "axes[0].values",
        "holds a number, the axis gives a string",
    );
    // A value of the right type that the scene loader rejects (a negative friction coefficient).
    check(
        "invalid",
        "Sweep(\n  name: \"x\",\n  base: BASE,\n  axes: [\n    Axis(field: \"robots[0].robot.contact.friction_coefficient\", values: List([-1.0])),\n  ],\n)\n",
        "5:65",
        "axes[0].values",
        "friction_coefficient",
    );
}

#[test]
fn empty_axes_and_unknown_keys_are_located() {
    check(
        "empty",
        "Sweep(\n  name: \"x\",\n  base: BASE,\n  axes: [\n    Axis(field: \"task.mpc.horizon\", values: List([])),\n  ],\n)\n",
        "5:37",
        "axes[0].values",
        "no values",
    );
    check(
        "steps",
        "Sweep(\n  name: \"x\",\n  base: BASE,\n  axes: [\n    Axis(field: \"task.mpc.r\", values: Range(from: 1.0, to: 2.0, steps: 0)),\n  ],\n)\n",
        "5:31",
        "axes[0].values",
        "no steps",
    );
    check(
        "noaxes",
        "Sweep(\n  name: \"x\",\n  base: BASE,\n  axes: [],\n)\n",
        "4:3",
        "axes",
        "at least one axis",
    );
    check(
        "unknown",
        "Sweep(\n  name: \"x\",\n  base: BASE,\n  axes: [Axis(field: \"task.mpc.r\", values: List([1.0]))],\n  jobs: 3,\n)\n",
        "5:3",
        "jobs",
        "",
    );
    check(
        "objective",
        "Sweep(\n  name: \"x\",\n  base: BASE,\n  axes: [Axis(field: \"task.mpc.r\", values: List([1.0]))],\n  objectives: [Minimize(\"lap_tme\")],\n)\n",
        "5:3",
        "objectives",
        "unknown objective `lap_tme`",
    );
}
