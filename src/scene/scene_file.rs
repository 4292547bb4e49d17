//! Loading a scene: parse, resolve its robot files, and validate every value, pointing at the
//! offending field with file, line and column.

use super::error::{blank_comments, field_offset, line_col, outer_position, SceneError};
use super::load::load_ron;
use super::robot_file::load_robot;
use super::schema::{CommandPiece, InnerSpec, RobotCase, SceneSpec, Start};
use crate::control::mpc::MpcConfig;
use crate::control::tracking::TrackingGains;
use crate::plant::PlantSettings;
use crate::reference::Reference;
use crate::robot::Robot;
use crate::track::Track;
use std::path::{Path, PathBuf};

/// A validated scene with its robots loaded and its task resolved.
#[derive(Clone, Debug)]
pub struct Scene {
    /// A short name, used in reports and output file names (checked by
    /// [`super::names::name_problem`]).
    pub name: String,
    /// The inner loop's rate and discretisation.
    pub inner: InnerSpec,
    /// Plant settings.
    pub plant: PlantSettings,
    /// The robots, in the order of the file's `robots`, with `cg_offset` overrides applied.
    pub robots: Vec<(RobotCase, Robot)>,
    /// Where the scene file is.
    pub path: PathBuf,
    /// The task, validated, with its track loaded and its controller settings converted.
    pub task: SceneTask,
    /// How the run starts (the file's choice or the task's default).
    pub start: Start,
    /// Sensing and actuation effects.
    pub effects: crate::plant::effects::EffectsSpec,
}

/// A scene's task with everything it needs: no lookups or `expect`s left for the runner.
#[derive(Clone, Debug)]
pub enum SceneTask {
    /// A scripted sequence of (v_c, omega_c) commands fed straight to the inner loop.
    Commands {
        /// The pieces, played in order.
        sequence: Vec<CommandPiece>,
    },
    /// Trajectory tracking with the Lyapunov tracker.
    Tracking {
        /// Outer-loop rate, Hz.
        rate_hz: f64,
        /// The tracker's gains (designed from the guideline or given).
        gains: TrackingGains,
        /// The path to follow.
        reference: Reference,
    },
    /// Racing with the progress-maximising MPC.
    Racing {
        /// The track, scaled and checked against every robot's width.
        track: Box<Track>,
        /// The MPC's settings (including the laps to drive).
        mpc: MpcConfig,
        /// Longest run, s.
        max_time: f64,
        /// What a violation of the track limits does.
        track_limits: crate::sim::TrackLimitMode,
    },
}

impl Scene {
    /// The tracker gains of a tracking scene.
    pub fn tracking_gains(&self) -> Option<TrackingGains> {
        match &self.task {
            SceneTask::Tracking { gains, .. } => Some(*gains),
            _ => None,
        }
    }

    /// The race track of a racing scene.
    pub fn track(&self) -> Option<&Track> {
        match &self.task {
            SceneTask::Racing { track, .. } => Some(track),
            _ => None,
        }
    }

    /// Duration of the task, s: the command sequence's length, the reference's travel time, or
    /// the race's time limit.
    pub fn duration(&self) -> f64 {
        match &self.task {
            SceneTask::Commands { sequence } => sequence.iter().map(CommandPiece::duration).sum(),
            SceneTask::Tracking { reference, .. } => reference.duration(),
            SceneTask::Racing { max_time, .. } => *max_time,
        }
    }

    /// The speed a run starts at, m/s: 0 at rest; at speed, the reference speed (tracking) or
    /// the MPC's v_max (racing).
    pub fn start_speed(&self) -> f64 {
        match (self.start, &self.task) {
            (Start::Rest, _) | (_, SceneTask::Commands { .. }) => 0.0,
            (Start::AtSpeed, SceneTask::Tracking { reference, .. }) => reference.speed,
            (Start::AtSpeed, SceneTask::Racing { mpc, .. }) => mpc.v_max,
        }
    }

    /// The outer loop's rate, Hz (for a scripted sequence: the inner rate).
    pub fn outer_rate_hz(&self) -> f64 {
        match &self.task {
            SceneTask::Commands { .. } => self.inner.rate_hz,
            SceneTask::Tracking { rate_hz, .. } => *rate_hz,
            SceneTask::Racing { mpc, .. } => mpc.rate_hz,
        }
    }
}

/// Finds the 1-based position of `field` inside item `index` of the list written after the key
/// `list_key`. Falls back to the item's start when the item does not write `field`, and to the
/// list key when the list has no item `index`.
pub fn locate_item_field(
    src: &str,
    list_key: &str,
    index: usize,
    field: &str,
) -> Option<(usize, usize)> {
    // Scan the text with comments and strings blanked, so brackets, commas and keys inside
    // them do not count (byte offsets are the same as in `src`).
    let code = blank_comments(src);
    let start = field_offset(&code, list_key)?;
    let open = start + code[start..].find('[')?;
    let bytes = code.as_bytes();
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
            _ => {}
        }
        i += 1;
    }
    if item != index {
        return Some(line_col(src, start));
    }
    let seg = &code[item_start..i.min(code.len())];
    let at = match field_offset(seg, field) {
        Some(rel) => rel,
        None => seg.len() - seg.trim_start().len(),
    };
    Some(line_col(src, item_start + at))
}

/// Where errors of one scene file point: the file and its text.
pub(crate) struct Locator<'a> {
    /// The scene file.
    pub path: &'a Path,
    /// Its text.
    pub src: &'a str,
}

impl Locator<'_> {
    /// An error at the first `field:` of the file.
    pub fn err(&self, field: &str, msg: String) -> SceneError {
        SceneError::field(self.path, self.src, field, msg)
    }

    /// An error at `field` of item `i` of the list `list`.
    pub fn item_err(&self, list: &str, i: usize, field: &str, msg: String) -> SceneError {
        let pos =
            locate_item_field(self.src, list, i, field).unwrap_or_else(|| outer_position(self.src));
        SceneError::at(self.path, pos, Some(format!("{list}[{i}].{field}")), msg)
    }
}

/// Loads and validates a scene file and the robot files it names, refusing runs beyond
/// [`super::run_size::DEFAULT_MAX_SAMPLES`] recorded samples.
pub fn load_scene(path: &Path) -> Result<Scene, SceneError> {
    load_scene_with(path, super::run_size::DEFAULT_MAX_SAMPLES)
}

/// [`load_scene`] with another cap on the recorded samples of one run.
pub fn load_scene_with(path: &Path, max_samples: f64) -> Result<Scene, SceneError> {
    let loaded = load_ron::<SceneSpec>(path)?;
    let spec = loaded.value;
    let at = Locator {
        path,
        src: &loaded.source,
    };
    super::names::check_names(&spec, &at)?;
    let robots = load_robots(&spec, &at)?;
    check_inner_and_plant(&spec, &at)?;
    super::effects_check::check_effects(&spec.effects, &robots, &at)?;
    let task = super::task::validate_task(&spec, &robots, &at)?;
    let start = match (spec.start, &task) {
        (Some(Start::AtSpeed), SceneTask::Commands { .. }) => {
            return Err(at.err(
                "start",
                "AtSpeed needs a task with a speed (Tracking or Racing); a command sequence \
                 starts at rest"
                    .into(),
            ))
        }
        (Some(s), _) => s,
        (None, SceneTask::Commands { .. }) => Start::Rest,
        (None, _) => Start::AtSpeed,
    };
    let scene = Scene {
        name: spec.name,
        inner: spec.inner,
        plant: spec.plant,
        robots,
        path: path.to_path_buf(),
        task,
        start,
        effects: spec.effects,
    };
    super::run_size::check_run_size(&scene, &at, max_samples)?;
    Ok(scene)
}

/// The scene's robots, loaded from their files with the scene's overrides applied.
fn load_robots(spec: &SceneSpec, at: &Locator) -> Result<Vec<(RobotCase, Robot)>, SceneError> {
    if spec.robots.is_empty() {
        return Err(at.err("robots", "a scene needs at least one robot".into()));
    }
    let dir = at.path.parent().unwrap_or(Path::new("."));
    let mut robots = Vec::new();
    for (i, case) in spec.robots.iter().enumerate() {
        let file = dir.join(&case.file);
        let mut robot = load_robot(&file).map_err(|mut e| {
            if e.line == 0 {
                // The robot file itself is missing: point at the reference to it.
                let pos = locate_item_field(at.src, "robots", i, "file")
                    .unwrap_or_else(|| outer_position(at.src));
                e = SceneError::at(
                    at.path,
                    pos,
                    Some(format!("robots[{i}].file")),
                    e.to_string(),
                );
            }
            e
        })?;
        if let Some(d) = case.cg_offset {
            robot.cg_offset = d;
            if let Some(bad) = crate::scene::ranges::first_problem(&robot) {
                return Err(at.item_err("robots", i, "cg_offset", bad.reason));
            }
        }
        if let Some((f, why)) = case.gains.gains().validate().into_iter().next() {
            return Err(at.item_err("robots", i, "gains", format!("{f} {why}")));
        }
        let g = case.gains.gains();
        for (f, v) in [("g1", g.g1), ("z1", g.z1), ("g2", g.g2), ("z2", g.z2)] {
            if let Err(why) = super::ranges::PI_GAIN.check(v) {
                return Err(at.item_err("robots", i, "gains", format!("{f} {why}")));
            }
        }
        robots.push((case.clone(), robot));
    }
    Ok(robots)
}

/// The inner loop's rate and the plant settings.
fn check_inner_and_plant(spec: &SceneSpec, at: &Locator) -> Result<(), SceneError> {
    use super::ranges::{INNER_RATE, RELINEARIZE_PERIOD, SUBSTEPS};
    let rate = spec.inner.rate_hz;
    if !rate.is_finite() || rate <= 0.0 || rate > 1e6 {
        return Err(at.err(
            "rate_hz",
            format!("the inner-loop rate must be in (0, 1e6] Hz, got {rate}"),
        ));
    }
    INNER_RATE
        .check(rate)
        .map_err(|why| at.err("inner.rate_hz", why))?;
    if spec.plant.substeps == 0 || spec.plant.substeps > 10_000 {
        return Err(at.err(
            "substeps",
            format!("must be between 1 and 10000, got {}", spec.plant.substeps),
        ));
    }
    SUBSTEPS
        .check_count(spec.plant.substeps as u64)
        .map_err(|why| at.err("plant.substeps", why))?;
    let relin = spec.plant.lpv_relinearize_period;
    if !relin.is_finite() || relin <= 0.0 {
        return Err(at.err(
            "lpv_relinearize_period",
            format!("must be finite and positive, got {relin}"),
        ));
    }
    RELINEARIZE_PERIOD
        .check(relin)
        .map_err(|why| at.err("plant.lpv_relinearize_period", why))?;
    Ok(())
}
