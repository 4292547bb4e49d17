//! Helpers shared by the hostile-input property suites: the pool of extreme values, a case
//! folder that runs the binary with a time limit, and the checks of the properties.
#![allow(dead_code)] // each suite uses a subset

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A case taking longer than this is a hang (a valid `tune` with two random starts takes about a
/// second on one core; the bound leaves room for a machine shared with other jobs).
pub const TIME_LIMIT: Duration = Duration::from_secs(60);

/// Values that are certainly invalid wherever a number is expected.
pub const NON_NUMBERS: &[&str] = &["NaN", "inf", "-inf", "\"2.5\"", "()", "é", "Some(1.0)"];
/// Extreme but syntactically valid numbers.
pub const NUMBERS: &[&str] = &[
    "1e308", "-1e308", "1e-308", "-1e-308", "0", "-0", "0.0", "-0.0", "1e-200", "1e200", "1e80",
    "1e-9", "1e150", "-1", "2.5", "0.04", "-0.04", "1e16", "5e-324",
];

pub fn huge_digits() -> String {
    format!("1{}", "0".repeat(300))
}

pub fn long_text() -> String {
    "ä".repeat(5000)
}

/// A value from the pool: (text, certainly invalid as a number).
pub fn pool_value() -> impl Strategy<Value = (String, bool)> {
    prop_oneof![
        4 => proptest::sample::select(NUMBERS).prop_map(|s| (s.to_string(), false)),
        2 => proptest::sample::select(NON_NUMBERS).prop_map(|s| (s.to_string(), true)),
        1 => Just((huge_digits(), false)),
        1 => Just((long_text(), true)),
    ]
}

pub struct Case {
    /// The case folder (the binary runs here).
    pub dir: PathBuf,
}

impl Case {
    pub fn new(tag: &str, n: usize) -> Case {
        let dir = std::env::temp_dir().join(format!(
            "diffdrive-hostile-{tag}-{}-{n}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("in")).unwrap();
        Case { dir }
    }

    pub fn write(&self, name: &str, text: &str) -> String {
        let p = self.dir.join("in").join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    }

    pub fn out(&self) -> String {
        self.dir.join("out").to_str().unwrap().to_string()
    }

    /// The arguments of `run SCENE --plant lpv --json`, with `--out` into the case folder when
    /// `with_out` (without it the run writes under the case folder's `out/<scene name>`).
    pub fn run_lpv_args(&self, scene: String, with_out: bool) -> Vec<String> {
        let mut args = vec!["run".to_string(), scene, "--plant".into(), "lpv".into()];
        args.push("--json".into());
        if with_out {
            args.extend(["--out".to_string(), self.out()]);
        }
        args
    }

    /// Runs the binary in the case folder; returns (status code, stderr).
    pub fn run(&self, args: &[String]) -> Result<(Option<i32>, String), TestCaseError> {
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
    pub fn check_no_stray_files(&self) -> Result<(), TestCaseError> {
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

pub fn source(rel: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)).unwrap()
}

/// Checks the outcome of one run against the properties of the module doc; a non-empty `bad`
/// means the run must be refused with a message naming one of these inputs.
pub fn check(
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
        // No 300-digit numbers in messages (40 digits in a row is already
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

pub fn runner(default_cases: u32) -> TestRunner {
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

/// The inputs a message may blame: every altered input, if any of them is certainly bad (then
/// the run must be refused); otherwise none (the run may succeed or be refused for an extreme
/// value). An input is `(name in messages, certainly bad)`.
pub fn blamable(inputs: &[(String, bool)]) -> Vec<String> {
    if inputs.iter().any(|(_, bad)| *bad) {
        inputs.iter().map(|(n, _)| n.clone()).collect()
    } else {
        Vec::new()
    }
}

/// Replaces the `k`-th number after a `:` or `(` in the weights file by `value`.
pub fn mutate_nth_number(src: &str, k: usize, value: &str, count: &mut usize) -> String {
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
