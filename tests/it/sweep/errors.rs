//! Bad sweep files: exit status 2 before any case runs, with file:line:col and the field.

use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

fn check(name: &str, body: &str, want_pos: &str, want_field: &str, want_msg: &str) {
    check_with(name, body, &[], want_pos, want_field, want_msg);
}

/// A sweep this large must be refused before its values are expanded: well within this time
/// (expanding 1e8 values alone takes longer and gigabytes).
const QUICK: Duration = Duration::from_secs(20);

fn check_with(
    name: &str,
    body: &str,
    extra: &[&str],
    want_pos: &str,
    want_field: &str,
    want_msg: &str,
) {
    let dir =
        std::env::temp_dir().join(format!("diffdrive-sweep-err-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let base = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/racing/p2-d2-orca.ron");
    let text = body.replace("BASE", &format!("{base:?}"));
    let file = dir.join("bad.ron");
    std::fs::write(&file, text).unwrap();
    let out_dir = dir.join("out");
    let started = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .args([
            "sweep",
            file.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
        ])
        .args(extra)
        .output()
        .unwrap();
    let took = started.elapsed();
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
    assert!(took < QUICK, "{name}: refused only after {took:?}");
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

/// A sweep over `task.mpc.r` (line 5, `values` at column 31) with `values` and `rest` after the
/// axes.
fn sized(values: &str, rest: &str) -> String {
    format!(
        "Sweep(\n  name: \"x\",\n  base: BASE,\n  axes: [\n    Axis(field: \"task.mpc.r\", values: {values}),\n  ],\n{rest})\n"
    )
}

#[test]
fn oversized_sweeps_are_refused_before_work() {
    // Sizes that once panicked on a capacity overflow, aborted allocating or ran on: each is
    // refused at the value that makes the sweep too large.
    let limit = "beyond the limit of 100000 cases of a sweep (raise it with `sweep --max-cases N`";
    check(
        "steps-max",
        &sized(
            "Range(from: -0.04, to: 0.04, steps: 18446744073709551615)",
            "",
        ),
        "5:31",
        "axes[0].values",
        &format!("the axis has 1.845e19 values, {limit}"),
    );
    check(
        "steps-1e8",
        &sized("Range(from: 1.0, to: 2.0, steps: 100000000)", ""),
        "5:31",
        "axes[0].values",
        &format!("the axis has 1.000e8 values, {limit}"),
    );
    check(
        "sobol-max",
        &sized(
            "List([1.0, 2.0])",
            "  samples: Sobol(count: 18446744073709551615, seed: 1),\n",
        ),
        "7:3",
        "samples",
        &format!("the Sobol sample has 1.845e19 samples, {limit}"),
    );
    check(
        "sobol-1e8",
        &sized(
            "List([1.0, 2.0])",
            "  samples: Sobol(count: 100000000, seed: 1),\n",
        ),
        "7:3",
        "samples",
        &format!("the Sobol sample has 1.000e8 samples, {limit}"),
    );
    // Three axes of 2^32 - 1 values: the first alone is over the limit, even the highest one.
    let three = "Sweep(\n  name: \"x\",\n  base: BASE,\n  axes: [\n    Axis(field: \"task.mpc.r\", values: Range(from: 1.0, to: 2.0, steps: 4294967295)),\n    Axis(field: \"task.mpc.horizon\", values: Range(from: 10.0, to: 20.0, steps: 4294967295)),\n    Axis(field: \"robots[0].cg_offset\", values: Range(from: 0.0, to: 0.01, steps: 4294967295)),\n  ],\n)\n";
    check(
        "three-axes",
        three,
        "5:31",
        "axes[0].values",
        &format!("the axis has 4.295e9 values, {limit}"),
    );
    check_with(
        "three-axes-raised",
        three,
        &["--max-cases", "1000000"],
        "5:31",
        "axes[0].values",
        "the axis has 4.295e9 values, beyond the limit of 1000000 cases",
    );
}

#[test]
fn a_grid_and_its_plants_are_counted_together() {
    // 1000 x 1000 values: each axis is within the limit, their grid of 1e6 samples is not; the
    // second axis takes it over.
    let grid = "Sweep(\n  name: \"x\",\n  base: BASE,\n  axes: [\n    Axis(field: \"task.mpc.r\", values: Range(from: 1.0, to: 2.0, steps: 1000)),\n    Axis(field: \"task.mpc.horizon\", values: Range(from: 10.0, to: 20.0, steps: 1000)),\n  ],\n)\n";
    check(
        "grid",
        grid,
        "6:37",
        "axes[1].values",
        "the grid of axes 0 to 1 has 1000 x 1000 = 1.000e6 samples, beyond the limit of 100000",
    );
    // Two samples fit a limit of 5, two samples on three plants (six cases) do not.
    check_with(
        "plants",
        &sized("List([1.0, 2.0])", "  plants: [Lpv, Nonlinear, Physics],\n"),
        &["--max-cases", "5"],
        "7:3",
        "plants",
        "2 samples on 3 plants are 6 cases, beyond the limit of 5",
    );
}

#[test]
fn the_case_limit_is_raised_or_lowered_by_the_flag() {
    // Two values on one plant: two cases. A limit of 1 refuses them; a limit of 2 lets the size
    // check pass, and the plan is then refused for its invalid friction value instead.
    let two = "Sweep(\n  name: \"x\",\n  base: BASE,\n  axes: [\n    Axis(field: \"robots[0].robot.contact.friction_coefficient\", values: List([0.5, -1.0])),\n  ],\n)\n";
    check_with(
        "limit-1",
        two,
        &["--max-cases", "1"],
        "5:65",
        "axes[0].values",
        "the axis has 2 values, beyond the limit of 1 cases",
    );
    check_with(
        "limit-2",
        two,
        &["--max-cases", "2"],
        "5:65",
        "axes[0].values",
        "`robots[0].robot.contact.friction_coefficient` = -1.0",
    );
}

#[test]
fn the_case_limit_flag_has_a_ceiling() {
    let dir = std::env::temp_dir().join(format!("diffdrive-sweep-ceiling-{}", std::process::id()));
    let quick = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/sweeps/quick.ron");
    for n in ["0", "1000001"] {
        let out = Command::new(env!("CARGO_BIN_EXE_diffdrive"))
            .args(["sweep", quick.to_str().unwrap(), "--out"])
            .arg(&dir)
            .args(["--max-cases", n])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{n}: {err}");
        assert!(
            err.contains(&format!("--max-cases: must be 1 to 1000000, got {n}")),
            "{n}: {err}"
        );
        assert!(!dir.exists(), "{n}: nothing may be written");
    }
}
