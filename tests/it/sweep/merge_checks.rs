//! `sweep merge` checks every row against its folder's own sweep and refuses to write where it
//! would destroy or mix results. The folders are written by hand: the manifest of
//! `scenes/sweeps/quick.ron` (8 cases: 4 offsets x 2 horizons on the LPV plant) and result rows
//! under its hash.

use diffdrive::sweep::results::{write_manifest, Manifest};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const HASH: &str = "0123456789abcdef";

fn scratch(name: &str) -> PathBuf {
    crate::support::scratch::fresh_dir("mergechk", name)
}

fn manifest(hash: &str, shard: Option<(usize, usize)>) -> Manifest {
    let quick = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/sweeps/quick.ron");
    let spec = diffdrive::scene::load_ron::<diffdrive::sweep::SweepSpec>(&quick)
        .unwrap()
        .value;
    Manifest {
        hash: hash.into(),
        spec,
        cases: 8,
        shard,
    }
}

/// One result line of case `index` (sample `sample`, plant `plant`).
fn row(index: usize, sample: usize, plant: &str) -> String {
    let v = serde_json::json!({
        "hash": HASH, "index": index, "sample": sample, "plant": plant,
        "params": {"robots[0].cg_offset": 0.0, "task.mpc.horizon": 10},
        "label": "completed", "outcome": {"kind": "completed"}, "flags": null,
        "notes": [], "metrics": {"lap_time_s": 10.0 + index as f64, "laps_completed": 1,
                                 "max_abs_delta_voltage": 3.0},
        "stability": {"cg_offset": 0.0, "v_eq": 2.0, "omega_eq": 1.2, "max_real_pole": -1.5,
                      "stable": true, "stability_margin": 1.5, "boundary_speed": null},
        "timings": {}
    });
    format!("{v}\n")
}

/// A results folder with the manifest `m` and the given rows.
fn folder(dir: &Path, m: &Manifest, rows: &[String]) {
    std::fs::create_dir_all(dir).unwrap();
    write_manifest(dir, m).unwrap();
    std::fs::write(dir.join("results.jsonl"), rows.concat()).unwrap();
}

fn merge(args: &[&Path], extra: &[&str]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_diffdrive"));
    c.args(["sweep", "merge"]);
    let (out, dirs) = args.split_last().unwrap();
    c.args(dirs.iter()).arg("--out").arg(out).args(extra);
    c.output().unwrap()
}

fn refused(o: &Output, want: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(want), "expected {want:?} in {err}");
}

#[test]
fn a_row_outside_the_sweeps_plan_is_refused() {
    let dir = scratch("rows");
    let m = manifest(HASH, None);
    let out = dir.join("merged");
    // A row of index 999999 in an 8-case sweep.
    let a = dir.join("index");
    folder(&a, &m, &[row(0, 0, "lpv"), row(999_999, 999_999, "lpv")]);
    refused(
        &merge(&[&a, &out], &[]),
        &format!(
            "{}: case 999999 is beyond the sweep's 8 cases",
            a.join("results.jsonl").display()
        ),
    );
    // The last case (7) is in range; 8 is one past it.
    let b = dir.join("edge");
    folder(&b, &m, &[row(7, 7, "lpv"), row(8, 8, "lpv")]);
    refused(
        &merge(&[&b, &out], &[]),
        "case 8 is beyond the sweep's 8 cases",
    );
    // A plant the sweep does not run.
    let c = dir.join("plant");
    folder(&c, &m, &[row(3, 3, "physics")]);
    refused(
        &merge(&[&c, &out], &[]),
        "case 3 is sample 3 on plant physics, but case 3 of the sweep is sample 3 on plant lpv",
    );
    // The right plant, the wrong sample.
    let d = dir.join("sample");
    folder(&d, &m, &[row(3, 2, "lpv")]);
    refused(&merge(&[&d, &out], &[]), "case 3 is sample 2 on plant lpv");
    // A row of another shard than the one the folder's manifest names.
    let e = dir.join("shard");
    folder(
        &e,
        &manifest(HASH, Some((1, 2))),
        &[row(1, 1, "lpv"), row(2, 2, "lpv")],
    );
    refused(
        &merge(&[&e, &out], &[]),
        "case 2 is not in shard 1/2, which sweep.json says the folder holds",
    );
    assert!(!out.exists(), "nothing may be merged");
    // The rows of shard 1/2 alone merge (exit 0, with a warning about the missing cases).
    let f = dir.join("good");
    folder(
        &f,
        &manifest(HASH, Some((1, 2))),
        &[row(1, 1, "lpv"), row(3, 3, "lpv")],
    );
    let o = merge(&[&f, &out], &[]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn merge_refuses_an_out_that_is_an_input() {
    let dir = scratch("self");
    let a = dir.join("a");
    folder(&a, &manifest(HASH, None), &[row(0, 0, "lpv")]);
    // The same folder spelled another way.
    let alias = dir.join("a/../a");
    let o = merge(&[&a, &alias], &[]);
    refused(&o, "is the input folder");
    let rows = std::fs::read_to_string(a.join("results.jsonl")).unwrap();
    assert_eq!(rows, row(0, 0, "lpv"), "the input is untouched");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn merge_replaces_another_sweeps_folder_only_with_force() {
    let dir = scratch("force");
    let a = dir.join("a");
    folder(&a, &manifest(HASH, None), &[row(0, 0, "lpv")]);
    let out = dir.join("other");
    folder(&out, &manifest("fedcba9876543210", None), &[]);
    refused(
        &merge(&[&a, &out], &[]),
        "holds results of another sweep (hash fedcba9876543210, the merged sweep has 0123456789abcdef)",
    );
    let kept = std::fs::read_to_string(out.join("sweep.json")).unwrap();
    assert!(kept.contains("fedcba9876543210"), "{kept}");
    let o = merge(&[&a, &out], &["--force"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let now = std::fs::read_to_string(out.join("sweep.json")).unwrap();
    assert!(now.contains(HASH), "{now}");
    // A folder of the same sweep is merged into without --force.
    let o = merge(&[&a, &out], &[]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
