//! Hostile output paths at the command line and in the tracking study: every output path
//! is checked to lie inside its folder (`scene::names::join_inside`), `--out` naming an existing
//! file is exit 2 naming `--out` before any work, `--dump-qp` into an unwritable place is exit 2
//! naming `--dump-qp`, `--dump-qp` on a scene without an MPC says it does nothing, and the
//! tracking study reads each scene's corner curvature from the file's reference, not its name.

use diffdrive::plant::PlantKind;
use diffdrive::scene::names::join_inside;
use diffdrive::study::tracking::run_tracking_study;
use std::path::{Path, PathBuf};
use std::process::Command;

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn temp(tag: &str) -> PathBuf {
    crate::support::scratch::fresh_dir("outputs", tag)
}

fn diffdrive(args: &[&str], dir: &Path) -> (Option<i32>, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn join_inside_accepts_plain_names_only() {
    let d = Path::new("out");
    assert_eq!(join_inside(d, "p1-lpv.csv").unwrap(), d.join("p1-lpv.csv"));
    for bad in ["", ".", "..", "../x", "/abs/x", "a/b", "a/", "./a"] {
        assert!(join_inside(d, bad).is_err(), "`{bad}` accepted");
    }
}

#[test]
fn out_naming_an_existing_file_is_exit_2_naming_out() {
    let d = temp("out-file");
    std::fs::write(d.join("taken"), "not a folder").unwrap();
    let scene = repo("scenes/tracking/p1-d1-pi3.ron");
    let (code, err) = diffdrive(
        &[
            "run",
            scene.to_str().unwrap(),
            "--plant",
            "lpv",
            "--out",
            "taken",
        ],
        &d,
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("--out") && err.contains("not a folder"),
        "{err}"
    );
    // Nothing was written beside it.
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn dump_qp_into_an_unwritable_place_is_exit_2_naming_the_flag() {
    let d = temp("dump-bad");
    std::fs::write(d.join("file"), "a file, not a folder").unwrap();
    let scene = repo("scenes/racing/p1-d1-orca.ron");
    let (code, err) = diffdrive(
        &[
            "run",
            scene.to_str().unwrap(),
            "--out",
            "out",
            "--dump-qp",
            "file/qp",
        ],
        &d,
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("--dump-qp"), "{err}");
    // Refused before running: no output folder.
    assert!(!d.join("out").exists());
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn dump_qp_on_a_scene_without_an_mpc_says_it_does_nothing() {
    let d = temp("dump-noop");
    let scene = repo("scenes/tracking/p1-d1-pi3.ron");
    let (code, err) = diffdrive(
        &[
            "run",
            scene.to_str().unwrap(),
            "--plant",
            "lpv",
            "--json",
            "--out",
            "out",
            "--dump-qp",
            "qp",
        ],
        &d,
    );
    assert_eq!(code, Some(0), "{err}");
    assert!(err.contains("--dump-qp does nothing"), "{err}");
    assert!(!d.join("qp").exists());
    std::fs::remove_dir_all(&d).ok();
}

/// Copies the six bundled tracking scenes into a folder, with the contents of the pi5 and pi3
/// files swapped (robot paths made absolute).
fn swapped_scenes(tag: &str) -> PathBuf {
    let d = temp(tag);
    let robots = repo("scenes/robots");
    for prefix in ["p1-d1", "p2-d2"] {
        for (from, to) in [("pi5", "pi3"), ("pi4", "pi4"), ("pi3", "pi5")] {
            let src =
                std::fs::read_to_string(repo(&format!("scenes/tracking/{prefix}-{from}.ron")))
                    .unwrap()
                    .replace("../robots", robots.to_str().unwrap());
            std::fs::write(d.join(format!("{prefix}-{to}.ron")), src).unwrap();
        }
    }
    d
}

#[test]
fn the_tracking_study_reads_the_curvature_from_the_file() {
    let d = swapped_scenes("study-swapped");
    let rows = run_tracking_study(&d, &[PlantKind::Lpv], false, || {}).unwrap();
    let pi = std::f64::consts::PI;
    for r in &rows[0].1 {
        // The scene's own name (from its contents) says which corners it has.
        let want = if r.result.scene.ends_with("pi5") {
            pi / 5.0
        } else if r.result.scene.ends_with("pi4") {
            pi / 4.0
        } else {
            pi / 3.0
        };
        assert_eq!(r.curvature, want, "{}", r.result.scene);
    }
    // Two files of one design with the same corners: refused, naming the second file.
    std::fs::copy(d.join("p1-d1-pi4.ron"), d.join("p1-d1-pi5.ron")).unwrap();
    let e = run_tracking_study(&d, &[PlantKind::Lpv], false, || {}).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("segments"), "{e}");
    assert!(e.message.contains("same as"), "{e}");
    std::fs::remove_dir_all(&d).ok();
}
