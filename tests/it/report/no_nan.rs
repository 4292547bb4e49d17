//! No NaN is written for a missing value: an empty CSV cell (and `n/a` in text) says the value
//! does not exist, and every non-empty cell is a number.

use std::path::PathBuf;
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn rows(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

#[test]
fn the_stability_margin_csv_leaves_a_missing_offset_empty() {
    // marginal_d is the offset below which the plant turns unstable, and does not exist at a
    // speed where the plant is stable at the grid's most negative offset. Each row's cell is
    // checked against `analyze` at that operating point: stable there <=> the cell is empty.
    let out = std::env::temp_dir().join(format!("diffdrive-nonan-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    // Without back-EMF P2 is unstable at low speeds and offsets below the marginal one, so the
    // table has rows with and without a marginal offset.
    let robot = root().join("scenes/robots/p2-no-backemf.ron");
    let o = Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .args([
            "analyze",
            robot.to_str().unwrap(),
            "--map",
            "stability",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("stability_margin.csv")).unwrap();
    assert!(!text.to_lowercase().contains("nan"), "{text}");
    let grid = std::fs::read_to_string(out.join("stability_max_real_pole.csv")).unwrap();
    assert!(!grid.to_lowercase().contains("nan"), "{grid}");
    let dmin = rows(&grid)[1..]
        .iter()
        .map(|r| r[0].parse::<f64>().unwrap())
        .fold(f64::INFINITY, f64::min);
    let table = rows(&text);
    assert_eq!(table[0], ["v_eq", "marginal_d"]);
    let (mut empty, mut full) = (0, 0);
    for r in &table[1..] {
        let v = &r[0];
        let a = Command::new(env!("CARGO_BIN_EXE_diffdrive"))
            .args(["analyze", robot.to_str().unwrap(), "--json", "--v", v])
            .arg(format!("--cg-offset={dmin}"))
            .output()
            .unwrap();
        assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
        let j: serde_json::Value = serde_json::from_slice(&a.stdout).unwrap();
        let stable = j["stable"].as_bool().unwrap();
        if stable {
            assert_eq!(
                r[1], "",
                "v = {v}: stable at d = {dmin}, no marginal offset"
            );
            empty += 1;
        } else {
            let d: f64 = r[1]
                .parse()
                .unwrap_or_else(|_| panic!("v = {v}: {:?}", r[1]));
            assert!((dmin..=0.0).contains(&d), "v = {v}: {d}");
            full += 1;
        }
    }
    assert!(
        empty > 0 && full > 0,
        "{empty} rows without, {full} with an offset"
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn an_unfinished_lap_is_an_empty_cell_of_the_sweep_summary() {
    let quick = root().join("scenes/sweeps/quick.ron");
    let spec = diffdrive::scene::load_ron::<diffdrive::sweep::SweepSpec>(&quick)
        .unwrap()
        .value;
    let line = |index: usize, lap: serde_json::Value| {
        serde_json::json!({
            "hash": "0123456789abcdef", "index": index, "sample": index, "plant": "lpv",
            "params": {"robots[0].cg_offset": -0.04, "task.mpc.horizon": 10},
            "label": "timed_out", "outcome": {"kind": "timed_out"}, "flags": null,
            "notes": [], "metrics": {"lap_time_s": lap, "laps_completed": 0},
            "stability": {"cg_offset": -0.04, "v_eq": 2.0, "omega_eq": 1.2,
                          "max_real_pole": -1.5, "stable": true, "stability_margin": 1.5,
                          "boundary_speed": null},
            "timings": {}
        })
    };
    let results: Vec<diffdrive::sweep::results::CaseResult> = [
        line(0, serde_json::Value::Null),
        line(1, serde_json::json!(12.5)),
    ]
    .into_iter()
    .map(|v| serde_json::from_value(v).unwrap())
    .collect();
    let csv = diffdrive::report::sweep_summary::summary_csv(&spec, &results);
    assert!(!csv.to_lowercase().contains("nan"), "{csv}");
    let table = rows(&csv);
    let col = table[0].iter().position(|h| h == "lap_time_s").unwrap();
    assert_eq!(table[1][col], "", "{csv}");
    assert_eq!(table[2][col], "12.5", "{csv}");
}
