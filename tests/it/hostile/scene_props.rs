//! Property tests of hostile scene files for `run` (on the LPV plant, the fastest).
//!
//! Each case takes a shipped tracking or validation scene and replaces one of its numbers by a
//! value from the pool of extremes, or a name by an unsafe one (absolute path, `..`, a
//! separator, non-ASCII, 5 000 characters), or deletes or duplicates a line; then runs
//! `diffdrive run` in a fresh folder, with or without `--out`, and asserts what
//! `tests/it/hostile/props.rs` asserts: returns within the time limit, no panic, exit 0 or 2 (2
//! with a message, naming the scene file when the input is certainly bad), no 40-digit number
//! in the message, and no file outside the case's input and output folders (`out/` is where a
//! run without `--out` writes).
//!
//! Racing scenes and track files have their own suite, `tests/it/hostile/track_props.rs`.
//! `DIFFDRIVE_PROPTEST_CASES` and `DIFFDRIVE_PROPTEST_RANDOM` work as in
//! `hostile_props.rs`.

use crate::support::hostile as hostile_common;

use hostile_common::*;
use proptest::prelude::*;

const SCENES: &[&str] = &["tracking/p1-d1-pi3.ron", "validation/validate.ron"];
const UNSAFE_NAMES: &[&str] = &["/abs/path/R", "../../X", "a/b", "..", "é", ".hidden"];

#[derive(Clone, Debug)]
enum SceneMutation {
    /// The k-th `key: number` replaced by a pool value (certainly bad if a non-number).
    Number(usize, String, bool),
    /// A `name: "..."` (k-th) replaced by an unsafe name.
    Name(usize, String),
    /// The k-th line deleted.
    Delete(usize),
    /// The k-th line duplicated.
    Duplicate(usize),
}

fn scene_mutation() -> impl Strategy<Value = SceneMutation> {
    prop_oneof![
        6 => (0..40usize, pool_value()).prop_map(|(k, (v, bad))| SceneMutation::Number(k, v, bad)),
        2 => (0..2usize, prop_oneof![
            proptest::sample::select(UNSAFE_NAMES).prop_map(str::to_string),
            Just("x".repeat(5000)),
        ])
            .prop_map(|(k, n)| SceneMutation::Name(k, n)),
        1 => (0..40usize).prop_map(SceneMutation::Delete),
        1 => (0..40usize).prop_map(SceneMutation::Duplicate),
    ]
}

/// Applies the mutation; returns the text and whether it is certainly bad.
fn apply(src: &str, m: &SceneMutation) -> (String, bool) {
    match m {
        SceneMutation::Number(k, v, bad) => {
            let mut count = 0;
            let out = mutate_nth_number(src, *k, v, &mut count);
            let changed = out != src;
            (out, *bad && changed)
        }
        SceneMutation::Name(k, n) => {
            let mut out = String::new();
            let mut seen = 0;
            let mut rest = src;
            while let Some(p) = rest.find("name: \"") {
                let (head, tail) = rest.split_at(p + 7);
                let end = tail.find('"').unwrap();
                out.push_str(head);
                out.push_str(if seen == *k { n } else { &tail[..end] });
                seen += 1;
                rest = &tail[end..];
            }
            out.push_str(rest);
            let changed = seen > *k;
            (out, changed)
        }
        SceneMutation::Delete(k) | SceneMutation::Duplicate(k) => {
            let mut lines: Vec<&str> = src.lines().collect();
            let k = k % lines.len();
            if matches!(m, SceneMutation::Delete(_)) {
                lines.remove(k);
            } else {
                lines.insert(k, lines[k]);
            }
            (lines.join("\n"), false)
        }
    }
}

#[test]
fn run_survives_hostile_scenes() {
    let robots = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/robots");
    let robots = robots.to_str().unwrap().to_string();
    let strategy = (0..SCENES.len(), scene_mutation(), any::<bool>());
    let n = std::sync::atomic::AtomicUsize::new(0);
    runner(200)
        .run(&strategy, |(s, m, with_out)| {
            let n = n.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let case = Case::new("scene", n);
            // Robot files by absolute path, so the scene may live in the case folder.
            let src = source(&format!("scenes/{}", SCENES[s])).replace("../robots", &robots);
            let (text, bad) = apply(&src, &m);
            let scene = case.write("scene.ron", &text);
            let args = case.run_lpv_args(scene, with_out);
            let (code, err) = case.run(&args)?;
            let blame = if bad {
                vec!["scene.ron".to_string()]
            } else {
                Vec::new()
            };
            check(&args, code, &err, &blame)?;
            case.check_no_stray_files()
        })
        .unwrap();
}
