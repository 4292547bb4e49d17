//! Runs are deterministic: the same scene run twice through the CLI writes byte-identical CSV
//! files on every plant (tracking) and on the racing MPC (LPV plant).

use std::process::Command;

fn run(scene: &str, plant: &str, out: &std::path::Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .args(["run", scene, "--plant", plant, "--json", "--out"])
        .arg(out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn same_scene_same_bytes() {
    let base = std::env::temp_dir().join(format!("diffdrive-determinism-{}", std::process::id()));
    for (scene, plant, csvs) in [
        (
            "scenes/tracking/p2-d2-pi4.ron",
            "all",
            vec!["p2-lpv.csv", "p2-nonlinear.csv", "p2-physics.csv"],
        ),
        ("scenes/racing/p1-d1-orca.ron", "lpv", vec!["p1-lpv.csv"]),
    ] {
        let (a, b) = (base.join("a"), base.join("b"));
        run(scene, plant, &a);
        run(scene, plant, &b);
        for f in csvs {
            let (x, y) = (
                std::fs::read(a.join(f)).unwrap(),
                std::fs::read(b.join(f)).unwrap(),
            );
            assert!(!x.is_empty());
            assert!(x == y, "{scene}: {f} differs between two runs");
        }
    }
}
