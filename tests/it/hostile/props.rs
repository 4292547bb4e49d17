//! Property tests of hostile input for `analyze`, `inner` and `tune`.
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

use crate::support::hostile as hostile_common;

use hostile_common::*;
use proptest::prelude::*;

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
    runner(400)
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
    runner(300)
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
    runner(60)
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
