//! Exit statuses as documented: 2 for a bad input or output location, found before any work;
//! an uncreatable `--out` and a sweep without objectives are bad input, not failures.

use std::path::PathBuf;
use std::process::{Command, Output};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn diffdrive(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

#[test]
fn an_uncreatable_out_is_refused_with_status_2_naming_it() {
    // Nothing can be created under /proc (not even by root), and /proc takes no file.
    for (out, what) in [
        ("/proc/x/out", "cannot create the folder /proc/x/out"),
        ("/proc", "cannot write into the folder /proc"),
    ] {
        for args in [
            vec![
                "run",
                "scenes/tracking/p2-d2-pi3.ron",
                "--plant",
                "lpv",
                "--out",
                out,
            ],
            vec![
                "analyze",
                "scenes/robots/p2.ron",
                "--map",
                "stability",
                "--out",
                out,
            ],
            vec!["sweep", "scenes/sweeps/quick.ron", "--out", out],
        ] {
            let o = diffdrive(&args);
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
            assert!(err.contains(&format!("--out: {what}")), "{args:?}: {err}");
        }
    }
}

#[test]
fn a_refused_out_check_leaves_no_folder_behind() {
    // A creatable --out with a bad input: the check's folders are removed again, and the run
    // is refused for its input (exit 2) with nothing created.
    let top = std::env::temp_dir().join(format!("diffdrive-exit-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&top);
    let out = top.join("a/b");
    let o = diffdrive(&["run", "no-such-scene.ron", "--out", out.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        !top.exists(),
        "the --out check left {} behind",
        top.display()
    );
}

#[test]
fn a_sweep_without_objectives_is_refused_on_load() {
    let dir = std::env::temp_dir().join(format!("diffdrive-noobj-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let base = root().join("scenes/racing/p2-d2-orca.ron");
    let file = dir.join("sweep.ron");
    let text = format!(
        "Sweep(\n  name: \"x\",\n  base: {base:?},\n  axes: [Axis(field: \"task.mpc.r\", values: List([1.0]))],\n  objectives: [],\n)\n"
    );
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let o = diffdrive(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    let want = format!(
        "{}:5:3: field `objectives`: a sweep needs at least one objective",
        file.display()
    );
    assert!(err.contains(&want), "{err}");
    assert!(
        !out.join("results.jsonl").exists(),
        "no case may run: {err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
