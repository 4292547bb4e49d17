//! Every input file is read with a size cap (16 MiB, `diffdrive::scene::MAX_INPUT_BYTES`): an
//! endless file (`/dev/zero`) or one a byte over the cap is refused with exit 2 naming the file,
//! quickly and without filling memory, wherever it is named (the command line, a scene's robot
//! `file:`, its `track`, a sweep's `base:`, `--weights`, a results folder's `results.jsonl`).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// 16 MiB, the cap as the README states it.
const CAP: usize = 16 * 1024 * 1024;

/// Reading one cap's worth of bytes takes milliseconds; an uncapped read of `/dev/zero` runs
/// until memory is exhausted.
const QUICK: Duration = Duration::from_secs(20);

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    crate::support::scratch::fresh_dir("cap", name)
}

fn run(args: &[&str]) -> Output {
    let started = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        started.elapsed() < QUICK,
        "{args:?} took {:?}",
        started.elapsed()
    );
    out
}

/// Exit 2, the message naming `file` and the cap, no panic.
fn refused(out: &Output, file: &str, what: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{what}: {err}");
    assert!(
        err.contains(&format!("{file}: cannot read"))
            && err.contains("larger than 16 MiB (16777216 bytes), the limit of an input file"),
        "{what}: {err}"
    );
    assert!(!err.contains("panicked"), "{what}: {err}");
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn the_cap_constant_is_16_mib() {
    assert_eq!(diffdrive::scene::MAX_INPUT_BYTES, CAP as u64);
}

#[test]
fn dev_zero_is_refused_wherever_it_is_named() {
    let out = run(&["analyze", "/dev/zero"]);
    refused(&out, "/dev/zero", "analyze");

    let dir = scratch("zero");
    let p2 = root().join("scenes/robots/p2.ron");
    let tracking = std::fs::read_to_string(root().join("scenes/tracking/p2-d2-pi3.ron")).unwrap();
    let robot_zero = dir.join("robot-zero.ron");
    std::fs::write(
        &robot_zero,
        tracking.replace("../robots/p2.ron", "/dev/zero"),
    )
    .unwrap();
    let out = run(&[
        "run",
        s(&robot_zero),
        "--plant",
        "lpv",
        "--out",
        s(&dir.join("o1")),
    ]);
    refused(&out, "/dev/zero", "robot file:");

    let racing = std::fs::read_to_string(root().join("scenes/racing/p2-d2-orca.ron")).unwrap();
    let track_zero = dir.join("track-zero.ron");
    let text = racing
        .replace("../robots/p2.ron", s(&p2))
        .replace("../tracks/orca.ron", "/dev/zero");
    std::fs::write(&track_zero, text).unwrap();
    let out = run(&[
        "run",
        s(&track_zero),
        "--plant",
        "lpv",
        "--out",
        s(&dir.join("o2")),
    ]);
    refused(&out, "/dev/zero", "track");

    let sweep = dir.join("sweep.ron");
    std::fs::write(
        &sweep,
        "Sweep(name: \"z\", base: \"/dev/zero\", axes: [Axis(field: \"task.mpc.r\", values: List([1.0]))])\n",
    )
    .unwrap();
    let out = run(&["sweep", s(&sweep), "--out", s(&dir.join("o3"))]);
    refused(&out, "/dev/zero", "sweep base:");

    let p1 = root().join("scenes/robots/p1.ron");
    let out = run(&["tune", s(&p1), "--weights", "/dev/zero"]);
    refused(&out, "/dev/zero", "--weights");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A robot file padded with blanks to `len` bytes (blanks after the value are valid RON).
fn padded_robot(dir: &Path, len: usize) -> PathBuf {
    let mut text = std::fs::read_to_string(root().join("scenes/robots/p1.ron")).unwrap();
    assert!(text.len() < len);
    text.push_str(&" ".repeat(len - text.len()));
    let file = dir.join(format!("p1-{len}.ron"));
    std::fs::write(&file, text).unwrap();
    file
}

#[test]
fn a_file_of_the_cap_is_read_and_one_byte_more_is_refused() {
    let dir = scratch("edge");
    let at_cap = padded_robot(&dir, CAP);
    let out = run(&["analyze", s(&at_cap)]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");

    let over = padded_robot(&dir, CAP + 1);
    let out = run(&["analyze", s(&over)]);
    refused(&out, s(&over), "one byte over the cap");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_endless_results_file_is_refused_by_merge() {
    // A results folder whose manifest is valid and whose results.jsonl is /dev/zero: the first
    // line never ends, so it is refused at the line limit (64 KiB), not read to the end.
    let dir = scratch("merge");
    let shard = dir.join("shard");
    std::fs::create_dir_all(&shard).unwrap();
    let quick = root().join("scenes/sweeps/quick.ron");
    let spec = diffdrive::scene::load_ron::<diffdrive::sweep::SweepSpec>(&quick)
        .unwrap()
        .value;
    let manifest = diffdrive::sweep::results::Manifest {
        hash: "0123456789abcdef".into(),
        spec,
        cases: 8,
        shard: None,
    };
    diffdrive::sweep::results::write_manifest(&shard, &manifest).unwrap();
    std::os::unix::fs::symlink("/dev/zero", shard.join("results.jsonl")).unwrap();
    let out = run(&["sweep", "merge", s(&shard), "--out", s(&dir.join("merged"))]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    let want = format!(
        "{}:1: a line longer than 64 KiB, the limit of a case result",
        shard.join("results.jsonl").display()
    );
    assert!(err.contains(&want), "{err}");
    assert!(!dir.join("merged").exists(), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
