//! Loading a scene: parse, resolve its robot files, and validate every value, pointing at the
//! offending field with file, line and column.

use super::error::{line_col, locate_field, SceneError};
use super::load::load_ron;
use super::robot_file::load_robot;
use super::schema::{CommandPiece, RobotCase, SceneSpec, Task, TrackingGainsSpec};
use crate::control::tracking::TrackingGains;
use crate::robot::Robot;
use std::path::{Path, PathBuf};

/// A validated scene with its robots loaded.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The parsed file.
    pub spec: SceneSpec,
    /// The robots, in the order of `spec.robots`, with `cg_offset` overrides applied.
    pub robots: Vec<(RobotCase, Robot)>,
    /// Where the scene file is.
    pub path: PathBuf,
    /// The race track of a racing scene, scaled and validated.
    pub track: Option<crate::track::Track>,
}

impl Scene {
    /// The tracker gains of a tracking scene.
    pub fn tracking_gains(&self) -> Option<TrackingGains> {
        match &self.spec.task {
            Task::Tracking { gains, .. } => Some(match gains {
                TrackingGainsSpec::Design(d) => d.gains(),
                TrackingGainsSpec::Gains(g) => *g,
            }),
            _ => None,
        }
    }

    /// Duration of the task, s: the command sequence's length, or the reference's travel time.
    pub fn duration(&self) -> f64 {
        match &self.spec.task {
            Task::Commands { sequence } => sequence.iter().map(CommandPiece::duration).sum(),
            Task::Tracking { reference, .. } => reference.duration(),
            Task::Racing { max_time, .. } => *max_time,
        }
    }
}

/// Finds the 1-based position of `field` inside item `index` of the list written after the key
/// `list_key` (searched after the position of `after`, if given). Falls back to the list key.
pub fn locate_item_field(
    src: &str,
    list_key: &str,
    index: usize,
    field: &str,
) -> Option<(usize, usize)> {
    let key_pos = locate_field(src, list_key)?;
    let start = byte_of(src, key_pos);
    let open = start + src[start..].find('[')?;
    let bytes = src.as_bytes();
    let (mut depth, mut item, mut i) = (0i32, 0usize, open + 1);
    let mut item_start = open + 1;
    while i < bytes.len() {
        match bytes[i] {
            b'(' | b'[' | b'{' => depth += 1,
            b')' | b']' | b'}' => {
                if depth == 0 {
                    break;
                }
                depth -= 1;
            }
            b',' if depth == 0 => {
                if item == index {
                    break;
                }
                item += 1;
                item_start = i + 1;
            }
            b'/' if bytes.get(i + 1) == Some(&b'/') => {
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
            }
            _ => {}
        }
        i += 1;
    }
    if item != index {
        return Some(key_pos);
    }
    let seg = &src[item_start..i.min(src.len())];
    match locate_field(seg, field) {
        Some(_) => {
            let rel = seg.find(&format!("{field}:")).or_else(|| seg.find(field))?;
            Some(line_col(src, item_start + rel))
        }
        None => {
            let lead = seg.len() - seg.trim_start().len();
            Some(line_col(src, item_start + lead))
        }
    }
}

fn byte_of(src: &str, (line, col): (usize, usize)) -> usize {
    let mut off = 0;
    for (i, l) in src.split_inclusive('\n').enumerate() {
        if i + 1 == line {
            return off + col - 1;
        }
        off += l.len();
    }
    off
}

/// Loads and validates a scene file and the robot files it names.
pub fn load_scene(path: &Path) -> Result<Scene, SceneError> {
    let loaded = load_ron::<SceneSpec>(path)?;
    let src = &loaded.source;
    let spec = loaded.value;
    let err = |field: &str, msg: String| SceneError::field(path, src, field, msg);
    let item_err = |list: &str, i: usize, field: &str, msg: String| {
        let pos = locate_item_field(src, list, i, field).unwrap_or((1, 1));
        SceneError::at(path, pos, Some(format!("{list}[{i}].{field}")), msg)
    };
    if spec.robots.is_empty() {
        return Err(err("robots", "a scene needs at least one robot".into()));
    }
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut robots = Vec::new();
    for (i, case) in spec.robots.iter().enumerate() {
        let file = dir.join(&case.file);
        let mut robot = load_robot(&file).map_err(|mut e| {
            if e.line == 0 {
                // The robot file itself is missing: point at the reference to it.
                let pos = locate_item_field(src, "robots", i, "file").unwrap_or((1, 1));
                e = SceneError::at(path, pos, Some(format!("robots[{i}].file")), e.to_string());
            }
            e
        })?;
        if let Some(d) = case.cg_offset {
            robot.cg_offset = d;
            if let Some(bad) = robot.validate().into_iter().next() {
                return Err(item_err("robots", i, "cg_offset", bad.reason));
            }
        }
        if let Some((f, why)) = case.gains.gains().validate().into_iter().next() {
            return Err(item_err("robots", i, "gains", format!("{f} {why}")));
        }
        robots.push((case.clone(), robot));
    }
    let rate = spec.inner.rate_hz;
    if !rate.is_finite() || rate <= 0.0 || rate > 1e6 {
        return Err(err(
            "rate_hz",
            format!("the inner-loop rate must be in (0, 1e6] Hz, got {rate}"),
        ));
    }
    if spec.plant.substeps == 0 || spec.plant.substeps > 10_000 {
        return Err(err(
            "substeps",
            format!("must be between 1 and 10000, got {}", spec.plant.substeps),
        ));
    }
    let relin = spec.plant.lpv_relinearize_period;
    if !relin.is_finite() || relin <= 0.0 {
        return Err(err(
            "lpv_relinearize_period",
            format!("must be finite and positive, got {relin}"),
        ));
    }
    match &spec.task {
        Task::Racing { .. } => {}
        Task::Commands { sequence } => {
            if sequence.is_empty() {
                return Err(err("sequence", "the command sequence is empty".into()));
            }
            for (i, p) in sequence.iter().enumerate() {
                let d = p.duration();
                if !d.is_finite() || d <= 0.0 {
                    return Err(item_err(
                        "sequence",
                        i,
                        "duration",
                        format!("must be finite and positive, got {d}"),
                    ));
                }
                let values: Vec<(&str, f64)> = match *p {
                    CommandPiece::Hold { v_c, omega_c, .. } => {
                        vec![("v_c", v_c), ("omega_c", omega_c)]
                    }
                    CommandPiece::Sweep {
                        v_c,
                        omega_c,
                        amplitude,
                        f0_hz,
                        f1_hz,
                        ..
                    } => {
                        for (f, v) in [("f0_hz", f0_hz), ("f1_hz", f1_hz)] {
                            if !v.is_finite() || v <= 0.0 {
                                return Err(item_err(
                                    "sequence",
                                    i,
                                    f,
                                    format!("must be finite and positive, got {v}"),
                                ));
                            }
                        }
                        vec![("v_c", v_c), ("omega_c", omega_c), ("amplitude", amplitude)]
                    }
                };
                for (f, v) in values {
                    if !v.is_finite() {
                        return Err(item_err(
                            "sequence",
                            i,
                            f,
                            format!("must be finite, got {v}"),
                        ));
                    }
                }
            }
        }
        Task::Tracking {
            rate_hz,
            gains,
            reference,
        } => {
            if !rate_hz.is_finite() || *rate_hz <= 0.0 || *rate_hz > rate {
                return Err(err(
                    "task.rate_hz",
                    format!(
                        "the outer-loop rate must be positive and at most the inner rate \
                         {rate} Hz, got {rate_hz}"
                    ),
                ));
            }
            let problems = match gains {
                TrackingGainsSpec::Design(d) => d.validate(),
                TrackingGainsSpec::Gains(g) => g.validate(),
            };
            if let Some((f, why)) = problems.into_iter().next() {
                return Err(err(&format!("gains.{f}"), why));
            }
            if let Some(g) = match gains {
                TrackingGainsSpec::Design(d) => Some(d.gains()),
                TrackingGainsSpec::Gains(_) => None,
            } {
                if let Some((f, why)) = g.validate().into_iter().next() {
                    return Err(err("gains", format!("the designed {f} {why}")));
                }
            }
            if let Some(bad) = reference.validate().into_iter().next() {
                return Err(match bad.segment {
                    Some(i) => item_err("segments", i, bad.field, bad.reason),
                    None => err(&format!("reference.{}", bad.field), bad.reason),
                });
            }
        }
    }
    let mut track = None;
    if let Task::Racing {
        track: file,
        scale,
        laps,
        max_time,
        mpc,
    } = &spec.task
    {
        if !scale.is_finite() || *scale <= 0.0 {
            return Err(err(
                "scale",
                format!("must be finite and positive, got {scale}"),
            ));
        }
        if *laps == 0 || *laps > 1000 {
            return Err(err(
                "laps",
                format!("must be between 1 and 1000, got {laps}"),
            ));
        }
        if !max_time.is_finite() || *max_time <= 0.0 {
            return Err(err(
                "max_time",
                format!("must be finite and positive, got {max_time}"),
            ));
        }
        if mpc.horizon == 0 || mpc.horizon > super::schema::MAX_HORIZON {
            return Err(err(
                "horizon",
                format!(
                    "must be between 1 and {}, got {}",
                    super::schema::MAX_HORIZON,
                    mpc.horizon
                ),
            ));
        }
        for (f, v) in [
            ("mpc.rate_hz", mpc.rate_hz),
            ("q_rho", mpc.q_rho),
            ("mpc.r", mpc.r),
            ("trust_region", mpc.trust_region),
            ("v_max", mpc.v_max),
        ] {
            if !v.is_finite() || v <= 0.0 {
                return Err(err(f, format!("must be finite and positive, got {v}")));
            }
        }
        if let Err(e) = mpc.config(*laps) {
            return Err(err(e.field, e.why));
        }
        if mpc.rate_hz > rate {
            return Err(err(
                "mpc.rate_hz",
                format!(
                    "must not exceed the inner rate {rate} Hz, got {}",
                    mpc.rate_hz
                ),
            ));
        }
        let tpath = dir.join(file);
        let t = crate::track::load_track(&tpath, *scale).map_err(|mut e| {
            if e.line == 0 {
                let pos = locate_field(src, "track").unwrap_or((1, 1));
                e = SceneError::at(path, pos, Some("track".into()), e.to_string());
            }
            e
        })?;
        for (i, (_, robot)) in robots.iter().enumerate() {
            if let Err(why) = t.validate_for_robot(robot.chassis_width) {
                return Err(item_err("robots", i, "file", why));
            }
        }
        track = Some(t);
    }
    Ok(Scene {
        spec,
        robots,
        path: path.to_path_buf(),
        track,
    })
}
