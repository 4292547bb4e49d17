//! Property tests of hostile track files and racing scenes for `run` (on the LPV plant) and
//! `bound`.
//!
//! Each case starts from a valid racing scene (a short race: `max_time: 0.5`, `horizon: 5`) on a
//! valid track (a 16-gon of radius 10 m, 2 m wide, or the bundled ORCA track, both scaled x5), mutates the track
//! file or the scene (a number replaced by a value from the pool of extremes, the name replaced
//! by an unsafe one, a line deleted or duplicated), runs `diffdrive run` in a fresh folder with
//! or without `--out` (a race that short completes no lap, so it computes no lap-time bounds),
//! or `diffdrive bound` (which computes them on the mutated track), and asserts what
//! `tests/it/hostile/props.rs` asserts: it returns within the
//! time limit, does not panic, exits 0 or 2 (2 with a message naming the mutated file when the
//! input is certainly bad), prints no 40-digit number, and leaves no file outside the case's
//! input and output folders. `DIFFDRIVE_PROPTEST_CASES` and `DIFFDRIVE_PROPTEST_RANDOM` work as
//! in `hostile_props.rs`.

use crate::support::hostile as hostile_common;

use hostile_common::*;
use proptest::prelude::*;

const UNSAFE_NAMES: &[&str] = &["/abs/path/R", "../../X", "a/b", "..", "é", ".hidden"];

/// A 16-gon of radius 10 m, counter-clockwise, 2 m wide, start line at 1 m.
fn polygon_track() -> String {
    let pts: Vec<String> = (0..16)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / 16.0;
            format!("({:.6}, {:.6})", 10.0 * a.cos(), 10.0 * a.sin())
        })
        .collect();
    format!(
        "Track(\n    name: \"poly\",\n    width: Some(2.0),\n    scale: 1.0,\n    \
         intended_scale: 1.0,\n    s_start: 1.0,\n    centre: [\n        {}\n    ],\n)\n",
        pts.join(",\n        ")
    )
}

/// The bundled racing scene made short, pointing at `track.ron` beside it (at the scene's
/// scale 5: the 16-gon becomes 100 m in radius and 10 m wide, ORCA 1.85 m wide), robots by
/// absolute path.
fn race_scene() -> String {
    let robots = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/robots");
    let src = source("scenes/racing/p1-d1-orca.ron")
        .replace("../robots", robots.to_str().unwrap())
        .replace("../tracks/orca.ron", "track.ron")
        .replace("max_time: 120.0", "max_time: 0.5")
        .replace("horizon: 15", "horizon: 5");
    assert!(src.contains("max_time: 0.5") && src.contains("horizon: 5"));
    src
}

#[derive(Clone, Debug)]
enum Mutation {
    /// The k-th `key: number` replaced by a pool value (certainly bad if a non-number).
    Number(usize, String, bool),
    /// The k-th number inside a `(x, y)` point replaced by a pool value.
    Point(usize, String, bool),
    /// The `name: "..."` replaced by an unsafe name.
    Name(String),
    /// The k-th line deleted.
    Delete(usize),
    /// The k-th line duplicated.
    Duplicate(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (0..16usize, number_value()).prop_map(|(k, (v, bad))| Mutation::Number(k, v, bad)),
        3 => (0..40usize, pool_value()).prop_map(|(k, (v, bad))| Mutation::Point(k, v, bad)),
        1 => prop_oneof![
            proptest::sample::select(UNSAFE_NAMES).prop_map(str::to_string),
            Just("x".repeat(5000)),
        ]
        .prop_map(Mutation::Name),
        1 => (0..40usize).prop_map(Mutation::Delete),
        1 => (0..40usize).prop_map(Mutation::Duplicate),
    ]
}

/// A pool value, or (as often) NaN or an infinity: a value that must be refused wherever a
/// number is written.
fn number_value() -> impl Strategy<Value = (String, bool)> {
    prop_oneof![
        1 => pool_value(),
        1 => proptest::sample::select(&["NaN", "inf", "-inf"][..]).prop_map(|s| (s.to_string(), true)),
    ]
}

/// The `k`-th number that starts right after `(` or `, ` (a point's coordinate), comments
/// (`//` to the end of the line) skipped.
fn mutate_nth_coordinate(src: &str, k: usize, value: &str) -> String {
    let mut seen = 0;
    let mut out = String::new();
    for line in src.split_inclusive('\n') {
        let cut = line.find("//").unwrap_or(line.len());
        let (code, comment) = line.split_at(cut);
        let b = code.as_bytes();
        let mut i = 0;
        while i < b.len() {
            let starts = (b[i] == b'-' || b[i].is_ascii_digit())
                && i >= 1
                && (b[i - 1] == b'(' || (i >= 2 && b[i - 1] == b' ' && b[i - 2] == b','));
            if starts {
                let end = code[i..]
                    .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'))
                    .map_or(code.len(), |e| i + e);
                out.push_str(if seen == k { value } else { &code[i..end] });
                seen += 1;
                i = end;
            } else {
                let c = code[i..].chars().next().unwrap();
                out.push(c);
                i += c.len_utf8();
            }
        }
        out.push_str(comment);
    }
    out
}

/// The `k`-th number written as a field's value (`key: 1.5`, also inside `Some(..)`), comments
/// skipped, replaced by `value`; `None` when there are fewer.
fn mutate_nth_value(src: &str, k: usize, value: &str) -> Option<String> {
    let mut seen = 0;
    let mut out = String::new();
    let mut done = false;
    for line in src.split_inclusive('\n') {
        let cut = line.find("//").unwrap_or(line.len());
        let (mut code, comment) = line.split_at(cut);
        while let Some(p) = code.find(": ") {
            let (head, tail) = code.split_at(p + 2);
            out.push_str(head);
            let num = tail.strip_prefix("Some(").unwrap_or(tail);
            out.push_str(&tail[..tail.len() - num.len()]);
            let end = num
                .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'))
                .unwrap_or(num.len());
            if end > 0 && !done && seen == k {
                out.push_str(value);
                done = true;
            } else {
                out.push_str(&num[..end]);
            }
            if end > 0 {
                seen += 1;
            }
            code = &num[end..];
        }
        out.push_str(code);
        out.push_str(comment);
    }
    done.then_some(out)
}

/// Applies the mutation; returns the text and whether it is certainly bad.
fn apply(src: &str, m: &Mutation) -> (String, bool) {
    match m {
        Mutation::Number(k, v, bad) => match mutate_nth_value(src, *k, v) {
            Some(out) => (out, *bad),
            None => (src.to_string(), false),
        },
        Mutation::Point(k, v, bad) => {
            let out = mutate_nth_coordinate(src, *k, v);
            let changed = out != src;
            (out, *bad && changed)
        }
        Mutation::Name(n) => {
            let Some(p) = src.find("name: \"") else {
                return (src.to_string(), false);
            };
            let (head, tail) = src.split_at(p + 7);
            let end = tail.find('"').unwrap();
            (format!("{head}{n}{}", &tail[end..]), false)
        }
        Mutation::Delete(k) | Mutation::Duplicate(k) => {
            let mut lines: Vec<&str> = src.lines().collect();
            let k = k % lines.len();
            if matches!(m, Mutation::Delete(_)) {
                lines.remove(k);
            } else {
                lines.insert(k, lines[k]);
            }
            (lines.join("\n"), false)
        }
    }
}

/// Which command a case runs.
#[derive(Clone, Copy, Debug)]
enum Cmd {
    /// `run SCENE --plant lpv --json`, with `--out` or without.
    Run { with_out: bool },
    /// `bound SCENE --out DIR`.
    Bound,
}

/// Runs one case: `mutate_track` picks which file is mutated.
fn run_case(
    n: usize,
    tag: &str,
    track: &str,
    m: &Mutation,
    mutate_track: bool,
    cmd: Cmd,
) -> Result<(), TestCaseError> {
    let case = Case::new(tag, n);
    let scene = race_scene();
    let (track_text, scene_text, bad, blamed) = if mutate_track {
        let (t, bad) = apply(track, m);
        (t, scene, bad, "track.ron")
    } else {
        let (s, bad) = apply(&scene, m);
        (track.to_string(), s, bad, "scene.ron")
    };
    case.write("track.ron", &track_text);
    let scene = case.write("scene.ron", &scene_text);
    let args = match cmd {
        Cmd::Run { with_out } => case.run_lpv_args(scene, with_out),
        Cmd::Bound => vec!["bound".to_string(), scene, "--out".into(), case.out()],
    };
    let (code, err) = case.run(&args)?;
    // A bad track is reported in the track file, or (when it is unreadable as a whole) in the
    // scene at its `track` field: either names the file.
    let blame = if bad {
        vec![blamed.to_string()]
    } else {
        Vec::new()
    };
    check(&args, code, &err, &blame)?;
    case.check_no_stray_files()
}

#[test]
fn run_survives_hostile_track_files() {
    let poly = polygon_track();
    let orca = source("scenes/tracks/orca.ron");
    let strategy = (any::<bool>(), mutation(), any::<bool>());
    let n = std::sync::atomic::AtomicUsize::new(0);
    runner(100)
        .run(&strategy, |(use_orca, m, with_out)| {
            let n = n.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let track = if use_orca { &orca } else { &poly };
            run_case(n, "track", track, &m, true, Cmd::Run { with_out })
        })
        .unwrap();
}

#[test]
fn bound_survives_hostile_track_files() {
    let poly = polygon_track();
    let orca = source("scenes/tracks/orca.ron");
    // Mostly the 16-gon: its bound takes tens of milliseconds, ORCA's about a second.
    let strategy = (prop_oneof![9 => Just(false), 1 => Just(true)], mutation());
    let n = std::sync::atomic::AtomicUsize::new(0);
    runner(40)
        .run(&strategy, |(use_orca, m)| {
            let n = n.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let track = if use_orca { &orca } else { &poly };
            run_case(n, "bound", track, &m, true, Cmd::Bound)
        })
        .unwrap();
}

#[test]
fn run_survives_hostile_racing_scenes() {
    let poly = polygon_track();
    let strategy = (mutation(), any::<bool>());
    let n = std::sync::atomic::AtomicUsize::new(0);
    runner(100)
        .run(&strategy, |(m, with_out)| {
            let n = n.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            run_case(n, "race", &poly, &m, false, Cmd::Run { with_out })
        })
        .unwrap();
}

#[test]
fn every_number_of_a_racing_scene_set_to_nan_or_inf_is_refused() {
    let poly = polygon_track();
    let scene = race_scene();
    let mut n = 0;
    for k in 0.. {
        let Some(_) = mutate_nth_value(&scene, k, "0") else {
            assert!(k >= 12, "only {k} numbers found in the racing scene");
            break;
        };
        for v in ["NaN", "inf", "-inf"] {
            let case = Case::new("race-nan", n);
            n += 1;
            case.write("track.ron", &poly);
            let text = mutate_nth_value(&scene, k, v).unwrap();
            let path = case.write("scene.ron", &text);
            let args = case.run_lpv_args(path, true);
            let (code, err) = case.run(&args).unwrap();
            check(&args, code, &err, &["scene.ron".to_string()]).unwrap();
        }
    }
}
