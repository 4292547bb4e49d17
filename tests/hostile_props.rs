//! Issue 13: property tests of hostile input for `analyze`, `inner` and `tune`.
//!
//! Each case mutates a valid robot file (a field set to a value from a pool of extremes, deleted,
//! duplicated, an unknown field added) and the numeric flags (values from the same pool), runs
//! the real binary in a fresh folder, and asserts:
//! - it returns within [`TIME_LIMIT`] (no hang) and does not panic (status 101) or die of a signal;
//! - it exits 0 or 2, never 1 (exit 1 is for internal failures only);
//! - a status 2 comes with an `error:` message, and input that is certainly bad (a NaN,
//!   an infinity or a non-number anywhere, a deleted required field, a duplicated or unknown
//!   field) is status 2 with a message naming the robot file or the flag;
//! - no file appears outside the case's input and `--out` folders.
//!
//! The default number of cases per property keeps the suite near a minute in
//! `cargo test --release`; `DIFFDRIVE_PROPTEST_CASES=N` runs N cases per property instead, and
//! `DIFFDRIVE_PROPTEST_RANDOM=1` draws a fresh seed (the default seed is fixed, so a run is
//! reproducible).

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A case taking longer than this is a hang (a valid `tune` with two random starts takes about a
/// second on one core; the bound leaves room for a machine shared with other jobs).
const TIME_LIMIT: Duration = Duration::from_secs(60);

/// Values that are certainly invalid wherever a number is expected.
const NON_NUMBERS: &[&str] = &["NaN", "inf", "-inf", "\"2.5\"", "()", "é", "Some(1.0)"];
/// Extreme but syntactically valid numbers.
const NUMBERS: &[&str] = &[
    "1e308", "-1e308", "1e-308", "-1e-308", "0", "-0", "0.0", "-0.0", "1e-200", "1e200", "1e80",
    "1e-9", "1e150", "-1", "2.5", "0.04", "-0.04", "1e16", "5e-324",
];

fn huge_digits() -> String {
    format!("1{}", "0".repeat(300))
}

fn long_text() -> String {
    "ä".repeat(5000)
}

/// A value from the pool: (text, certainly invalid as a number).
fn pool_value() -> impl Strategy<Value = (String, bool)> {
    prop_oneof![
        4 => proptest::sample::select(NUMBERS).prop_map(|s| (s.to_string(), false)),
        2 => proptest::sample::select(NON_NUMBERS).prop_map(|s| (s.to_string(), true)),
        1 => Just((huge_digits(), false)),
        1 => Just((long_text(), true)),
    ]
}

/// The numeric fields of a robot file and whether a file without them is invalid.
const FIELDS: &[(&str, bool)] = &[
    ("chassis_mass", true),
    ("wheel_mass", true),
    ("wheel_inertia", true),
    ("yaw_inertia", true),
    ("wheel_radius", true),
    ("chassis_length", true),
    ("chassis_width", true),
    ("wheel_separation", true),
    ("cg_offset", true),
    ("inductance", true),
    ("resistance", true),
    ("back_emf_constant", true),
    ("torque_constant", true),
    ("gear_ratio", true),
    ("damping", true),
    ("supply_voltage", false),
];

#[derive(Clone, Debug)]
enum Mutation {
    Set(usize, String, bool),
    Delete(usize),
    Duplicate(usize),
    Unknown(String),
    None,
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let field = 0..FIELDS.len();
    prop_oneof![
        6 => (field.clone(), pool_value()).prop_map(|(f, (v, bad))| Mutation::Set(f, v, bad)),
        1 => field.clone().prop_map(Mutation::Delete),
        1 => field.prop_map(Mutation::Duplicate),
        1 => proptest::sample::select(&["lap", "lenght", "inductanse", "é"][..])
            .prop_map(|s| Mutation::Unknown(s.to_string())),
        1 => Just(Mutation::None),
    ]
}

/// Applies one mutation to the robot file's text; returns the text and whether the file is
/// certainly invalid.
fn apply(src: &str, m: &Mutation) -> (String, bool) {
    let find = |name: &str| {
        src.lines()
            .position(|l| l.trim_start().starts_with(&format!("{name}:")))
            .unwrap()
    };
    let lines: Vec<String> = src.lines().map(str::to_string).collect();
    let mut out = lines.clone();
    let bad = match m {
        Mutation::Set(f, v, bad) => {
            let (name, _) = FIELDS[*f];
            let k = find(name);
            let indent = &lines[k][..lines[k].len() - lines[k].trim_start().len()];
            let value = if name == "supply_voltage" {
                format!("Some({v})")
            } else {
                v.clone()
            };
            out[k] = format!("{indent}{name}: {value},");
            *bad
        }
        Mutation::Delete(f) => {
            out.remove(find(FIELDS[*f].0));
            FIELDS[*f].1
        }
        Mutation::Duplicate(f) => {
            let k = find(FIELDS[*f].0);
            out.insert(k, lines[k].clone());
            true
        }
        Mutation::Unknown(name) => {
            let k = find("chassis_mass");
            out.insert(k, format!("    {name}: 1.0,"));
            true
        }
        Mutation::None => false,
    };
    (out.join("\n"), bad)
}

/// One flag: `--name value`, and whether the value is certainly invalid.
fn flag(name: &'static str) -> impl Strategy<Value = Option<(String, String, bool)>> {
    proptest::option::weighted(
        0.5,
        pool_value().prop_map(move |(v, bad)| (name.to_string(), v, bad)),
    )
}

struct Case {
    dir: PathBuf,
}

impl Case {
    fn new(tag: &str, n: usize) -> Case {
        let dir = std::env::temp_dir().join(format!(
            "diffdrive-hostile-{tag}-{}-{n}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("in")).unwrap();
        Case { dir }
    }

    fn write(&self, name: &str, text: &str) -> String {
        let p = self.dir.join("in").join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    }

    fn out(&self) -> String {
        self.dir.join("out").to_str().unwrap().to_string()
    }

    /// Runs the binary in the case folder; returns (status code, stderr).
    fn run(&self, args: &[String]) -> Result<(Option<i32>, String), TestCaseError> {
        let mut child = Command::new(env!("CARGO_BIN_EXE_diffdrive"))
            .args(args)
            .current_dir(&self.dir)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut stderr = child.stderr.take().unwrap();
        let reader = std::thread::spawn(move || {
            let mut s = String::new();
            std::io::Read::read_to_string(&mut stderr, &mut s).ok();
            s
        });
        let start = Instant::now();
        let status = loop {
            if let Some(st) = child.try_wait().unwrap() {
                break st;
            }
            if start.elapsed() > TIME_LIMIT {
                child.kill().ok();
                child.wait().ok();
                return Err(TestCaseError::fail(format!(
                    "{args:?} did not return within {TIME_LIMIT:?}"
                )));
            }
            std::thread::sleep(Duration::from_millis(5));
        };
        Ok((status.code(), reader.join().unwrap()))
    }

    /// Every file under the case folder lies in `in/` or `out/`.
    fn check_no_stray_files(&self) -> Result<(), TestCaseError> {
        for e in std::fs::read_dir(&self.dir).unwrap() {
            let name = e.unwrap().file_name();
            if name != "in" && name != "out" {
                return Err(TestCaseError::fail(format!(
                    "a file appeared outside the input and output folders: {name:?}"
                )));
            }
        }
        Ok(())
    }
}

impl Drop for Case {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn source(rel: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)).unwrap()
}

/// Checks the outcome of one run against the properties of the module doc; a non-empty `bad`
/// means the run must be refused with a message naming one of these inputs.
fn check(
    args: &[String],
    code: Option<i32>,
    err: &str,
    bad: &[String],
) -> Result<(), TestCaseError> {
    prop_assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    prop_assert!(
        code == Some(0) || code == Some(2),
        "{args:?} exited with {code:?} (only 0 or 2 allowed): {err}"
    );
    if code == Some(2) {
        prop_assert!(err.contains("error"), "{args:?}: exit 2 without a message");
        // Issue 13, class 7: no 300-digit numbers in messages (40 digits in a row is already
        // more than any shortened number prints).
        let longest = err
            .split(|c: char| !c.is_ascii_digit())
            .map(str::len)
            .max()
            .unwrap_or(0);
        prop_assert!(longest < 40, "{args:?}: a {longest}-digit number in: {err}");
    }
    if !bad.is_empty() {
        prop_assert_eq!(code, Some(2), "{:?} should be refused: {}", args, err);
        prop_assert!(
            bad.iter().any(|b| err.contains(b.as_str())),
            "{:?}: the message names none of {:?}: {}",
            args,
            bad,
            err
        );
    }
    Ok(())
}

fn runner(default_cases: u32) -> TestRunner {
    let cases = std::env::var("DIFFDRIVE_PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default_cases);
    let config = Config {
        cases,
        failure_persistence: None,
        max_shrink_iters: 64,
        ..Config::default()
    };
    if std::env::var_os("DIFFDRIVE_PROPTEST_RANDOM").is_some() {
        TestRunner::new(config)
    } else {
        TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha))
    }
}

/// Builds the argument list: command, robot file, the flags that are `Some`; also returns each
/// flag's name with whether its value is certainly bad.
fn args_of(
    cmd: &str,
    robot: &str,
    flags: &[Option<(String, String, bool)>],
    extra: &[&str],
) -> (Vec<String>, Vec<(String, bool)>) {
    let mut args = vec![cmd.to_string(), robot.to_string()];
    let mut bad = Vec::new();
    for (name, value, is_bad) in flags.iter().flatten() {
        args.push(format!("--{name}"));
        args.push(value.clone());
        bad.push((format!("--{name}"), *is_bad));
    }
    args.extend(extra.iter().map(|s| s.to_string()));
    (args, bad)
}

/// The inputs a message may blame: every altered input, if any of them is certainly bad (then
/// the run must be refused); otherwise none (the run may succeed or be refused for an extreme
/// value). An input is `(name in messages, certainly bad)`.
fn blamable(inputs: &[(String, bool)]) -> Vec<String> {
    if inputs.iter().any(|(_, bad)| *bad) {
        inputs.iter().map(|(n, _)| n.clone()).collect()
    } else {
        Vec::new()
    }
}

#[test]
fn analyze_survives_hostile_robots_and_flags() {
    let src = source("scenes/robots/p2.ron");
    let strategy = (
        mutation(),
        flag("v"),
        flag("omega"),
        flag("cg-offset"),
        any::<bool>(),
    );
    let n = std::sync::atomic::AtomicUsize::new(0);
    runner(160)
        .run(&strategy, |(m, v, w, d, json)| {
            let n = n.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let case = Case::new("analyze", n);
            let (text, bad_file) = apply(&src, &m);
            let robot = case.write("robot.ron", &text);
            let extra: &[&str] = if json { &["--json"] } else { &[] };
            let (args, bad_flags) = args_of("analyze", &robot, &[v, w, d], extra);
            let (code, err) = case.run(&args)?;
            let mut inputs = bad_flags;
            if !matches!(m, Mutation::None) {
                inputs.push(("robot.ron".into(), bad_file));
            }
            check(&args, code, &err, &blamable(&inputs))?;
            case.check_no_stray_files()
        })
        .unwrap();
}

#[test]
fn inner_survives_hostile_robots_and_flags() {
    let src = source("scenes/robots/p2.ron");
    let gains = proptest::option::weighted(
        0.3,
        prop_oneof![
            proptest::collection::vec(pool_value(), 4).prop_map(|v| {
                let bad = v.iter().any(|(_, b)| *b);
                let text: Vec<String> = v.into_iter().map(|(s, _)| s).collect();
                ("gains".to_string(), text.join(","), bad)
            }),
            pool_value().prop_map(|(s, _)| ("gains".to_string(), s, true)),
        ],
    );
    let strategy = (
        mutation(),
        (flag("v"), flag("omega"), flag("cg-offset")),
        gains,
        flag("rolloff"),
        any::<bool>(),
    );
    let n = std::sync::atomic::AtomicUsize::new(0);
    runner(120)
        .run(&strategy, |(m, (v, w, d), g, p, with_out)| {
            let n = n.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let case = Case::new("inner", n);
            let (text, bad_file) = apply(&src, &m);
            let robot = case.write("robot.ron", &text);
            let out = case.out();
            let mut extra = vec!["--json"];
            if with_out {
                extra.extend(["--out", out.as_str()]);
            }
            let (args, bad_flags) = args_of("inner", &robot, &[v, w, d, g, p], &extra);
            let (code, err) = case.run(&args)?;
            let mut inputs = bad_flags;
            if !matches!(m, Mutation::None) {
                inputs.push(("robot.ron".into(), bad_file));
            }
            check(&args, code, &err, &blamable(&inputs))?;
            case.check_no_stray_files()
        })
        .unwrap();
}

#[test]
fn tune_survives_hostile_robots_weights_and_flags() {
    let robot_src = source("scenes/robots/p2.ron");
    let weights_src = source("scenes/weights/default.ron");
    // A weights mutation: one of the twelve numbers replaced by a pool value.
    let weights = proptest::option::weighted(0.5, (0..12usize, pool_value()));
    let starts = proptest::sample::select(
        &[
            "0",
            "1",
            "2",
            "101",
            "1000000",
            "-1",
            "x",
            "18446744073709551616",
        ][..],
    );
    let strategy = (mutation(), (flag("v"), flag("omega")), weights, starts);
    let n = std::sync::atomic::AtomicUsize::new(0);
    runner(20)
        .run(&strategy, |(m, (v, w), wm, s)| {
            let n = n.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let case = Case::new("tune", n);
            let (text, bad_file) = apply(&robot_src, &m);
            let robot = case.write("robot.ron", &text);
            let mut extra = vec!["--json".to_string(), "--starts".into(), s.to_string()];
            let mut bad_weights = false;
            if let Some((k, (value, bad))) = &wm {
                let mut count = 0;
                let text = mutate_nth_number(&weights_src, *k, value, &mut count);
                bad_weights = *bad;
                extra.extend(["--weights".to_string(), case.write("w.ron", &text)]);
            }
            let extra_ref: Vec<&str> = extra.iter().map(String::as_str).collect();
            let (args, mut inputs) = args_of("tune", &robot, &[v, w], &extra_ref);
            let (code, err) = case.run(&args)?;
            if !matches!(m, Mutation::None) {
                inputs.push(("robot.ron".into(), bad_file));
            }
            if !matches!(s, "0" | "1" | "2") {
                inputs.push(("--starts".into(), true));
            }
            if wm.is_some() {
                inputs.push(("w.ron".into(), bad_weights));
            }
            check(&args, code, &err, &blamable(&inputs))?;
            case.check_no_stray_files()
        })
        .unwrap();
}

/// Replaces the `k`-th number after a `:` or `(` in the weights file by `value`.
fn mutate_nth_number(src: &str, k: usize, value: &str, count: &mut usize) -> String {
    let mut out = String::new();
    for line in src.split_inclusive('\n') {
        if line.trim_start().starts_with("//") {
            out.push_str(line);
            continue;
        }
        let mut rest = line;
        let mut done = String::new();
        while let Some(p) = rest.find(": ") {
            let (head, tail) = rest.split_at(p + 2);
            let end = tail
                .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'))
                .unwrap_or(tail.len());
            done.push_str(head);
            if *count == k {
                done.push_str(value);
            } else {
                done.push_str(&tail[..end]);
            }
            *count += 1;
            rest = &tail[end..];
        }
        done.push_str(rest);
        out.push_str(&done);
    }
    out
}
