//! The sweep command end to end on the bundled quick sweep (8 racing cases on the LPV plant):
//! shards equal the full run, a resumed run equals an uninterrupted one, merge refuses mixed
//! sweeps and duplicate cases, a changed input file is refused.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_diffdrive"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn quick() -> PathBuf {
    root().join("scenes/sweeps/quick.ron")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("diffdrive-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn run(args: &[&str]) -> Output {
    let out = bin().args(args).output().expect("the binary runs");
    out
}

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "status {:?}\nstdout: {}\nstderr: {}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// The uninterrupted full run on two threads, shared by the tests.
fn full() -> &'static PathBuf {
    static FULL: OnceLock<PathBuf> = OnceLock::new();
    FULL.get_or_init(|| {
        let d = scratch("full");
        ok(&run(&[
            "sweep",
            s(&quick()),
            "--out",
            s(&d),
            "--jobs",
            "2",
            "--quiet",
        ]));
        d
    })
}

/// Creates `dir` with the full run's lap-time bound cache in it. The quick sweep's folders all
/// need the same bounds (one track, four robots, one v_max), so a folder seeded this way runs
/// only the races: what the tests below check is how cases are split, resumed and merged. The
/// comparison with the full run, whose bounds were computed, then also checks that a cached
/// bound gives the same bytes as a computed one.
fn seeded(dir: &Path) {
    let cache = dir.join("bound-cache");
    std::fs::create_dir_all(&cache).unwrap();
    for e in std::fs::read_dir(full().join("bound-cache")).expect("the full run's bound cache") {
        let e = e.unwrap();
        std::fs::copy(e.path(), cache.join(e.file_name())).unwrap();
    }
}

fn lines(dir: &Path) -> Vec<String> {
    std::fs::read_to_string(dir.join("results.jsonl"))
        .expect("results.jsonl")
        .lines()
        .map(str::to_string)
        .collect()
}

fn compare(a: &Path, b: &Path) -> Output {
    run(&["sweep", "compare", s(a), s(b)])
}

#[test]
fn the_full_run_has_every_case_once_in_order_with_outputs() {
    let d = full();
    let l = lines(d);
    assert_eq!(l.len(), 8, "4 offsets x 2 horizons x 1 plant");
    for (i, line) in l.iter().enumerate() {
        let v: serde_json::Value = serde_json::from_str(line).unwrap();
        assert_eq!(v["index"], i);
        assert_eq!(v["plant"], "lpv");
    }
    // Grid order, last axis fastest: case 3 is offset -0.02 with horizon 15.
    let v: serde_json::Value = serde_json::from_str(&l[3]).unwrap();
    assert_eq!(v["params"]["robots[0].cg_offset"], -0.02);
    assert_eq!(v["params"]["task.mpc.horizon"], 15);
    assert_eq!(v["stability"]["cg_offset"], -0.02);
    for f in [
        "summary.csv",
        "pareto-lpv.svg",
        "pareto-lpv.png",
        "axis-0.svg",
        "axis-1.png",
        "sweep.json",
    ] {
        assert!(d.join(f).exists(), "{f}");
    }
    let csv = std::fs::read_to_string(d.join("summary.csv")).unwrap();
    assert_eq!(csv.lines().count(), 9, "a header and 8 rows");
}

#[test]
fn shards_0_and_1_of_2_merged_equal_the_full_run() {
    let (a, b, m) = (scratch("shard0"), scratch("shard1"), scratch("merged"));
    for (k, d) in [("0/2", &a), ("1/2", &b)] {
        seeded(d);
        ok(&run(&[
            "sweep",
            s(&quick()),
            "--out",
            s(d),
            "--shard",
            k,
            "--jobs",
            "1",
            "--quiet",
        ]));
    }
    assert_eq!(lines(&a).len(), 4);
    for l in lines(&a) {
        let v: serde_json::Value = serde_json::from_str(&l).unwrap();
        assert_eq!(
            v["index"].as_u64().unwrap() % 2,
            0,
            "shard 0/2 holds the even cases"
        );
    }
    ok(&run(&["sweep", "merge", s(&a), s(&b), "--out", s(&m)]));
    ok(&compare(full(), &m));
    // Merge refuses a case present twice.
    let dup = run(&[
        "sweep",
        "merge",
        s(&a),
        s(full()),
        "--out",
        s(&scratch("dup")),
    ]);
    assert_eq!(dup.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&dup.stderr).contains("duplicate"));
}

#[test]
fn an_interrupted_sweep_resumed_equals_the_uninterrupted_one() {
    let d = scratch("resumed");
    // A run killed after three cases, in the middle of writing the fourth: copy the full run's
    // manifest and its first three lines plus half of the fourth.
    seeded(&d);
    let f = full();
    let l = lines(f);
    std::fs::copy(f.join("sweep.json"), d.join("sweep.json")).unwrap();
    let partial = format!("{}\n{}\n{}\n{}", l[5], l[0], l[2], &l[1][..l[1].len() / 2]);
    std::fs::write(d.join("results.jsonl"), partial).unwrap();
    let out = run(&["sweep", s(&quick()), "--out", s(&d), "--jobs", "2"]);
    ok(&out);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("3 of 8 cases already"), "{err}");
    assert!(err.contains("5 run now"), "{err}");
    ok(&compare(f, &d));
}

#[test]
fn a_changed_sweep_file_is_refused_not_mixed() {
    let dir = scratch("changed");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(quick()).unwrap().replace(
        "\"../racing/p2-d2-orca.ron\"",
        &format!("{:?}", root().join("scenes/racing/p2-d2-orca.ron")),
    );
    let sweep = dir.join("quick.ron");
    std::fs::write(&sweep, &text).unwrap();
    let out = dir.join("out");
    // Copy the full run's folder: same sweep, but the file moved, so its text changed.
    std::fs::create_dir_all(&out).unwrap();
    for f in ["sweep.json", "results.jsonl"] {
        std::fs::copy(full().join(f), out.join(f)).unwrap();
    }
    let r = run(&["sweep", s(&sweep), "--out", s(&out), "--quiet"]);
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("changed input files"));
    assert_eq!(lines(&out), lines(full()), "the refused run wrote nothing");
}

#[test]
fn merge_refuses_folders_of_different_sweeps() {
    let dir = scratch("other");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(quick())
        .unwrap()
        .replace(
            "\"../racing/p2-d2-orca.ron\"",
            &format!("{:?}", root().join("scenes/racing/p2-d2-orca.ron")),
        )
        .replace("List([-0.04, -0.02, 0.0, 0.02])", "List([-0.04])")
        .replace("List([10, 15])", "List([15])");
    let sweep = dir.join("one.ron");
    std::fs::write(&sweep, text).unwrap();
    let out = dir.join("out");
    ok(&run(&["sweep", s(&sweep), "--out", s(&out), "--quiet"]));
    assert_eq!(lines(&out).len(), 1);
    let m = run(&[
        "sweep",
        "merge",
        s(full()),
        s(&out),
        "--out",
        s(&dir.join("m")),
    ]);
    assert_eq!(m.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&m.stderr).contains("different sweeps"));
    // Compare notices the difference too (exit 1).
    assert_eq!(compare(full(), &out).status.code(), Some(1));
}

#[test]
fn compare_covers_the_summary_csv() {
    let d = scratch("summary-edited");
    std::fs::create_dir_all(&d).unwrap();
    for f in ["sweep.json", "results.jsonl", "summary.csv"] {
        std::fs::copy(full().join(f), d.join(f)).unwrap();
    }
    ok(&compare(full(), &d));
    let csv = std::fs::read_to_string(d.join("summary.csv")).unwrap();
    // The first row's index changed: 0 -> 90.
    std::fs::write(d.join("summary.csv"), csv.replacen("\n", "\n9", 1)).unwrap();
    let out = compare(full(), &d);
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("summary.csv"), "{text}");
    std::fs::remove_file(d.join("summary.csv")).unwrap();
    let out = compare(full(), &d);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stdout).contains("summary.csv"));
}
