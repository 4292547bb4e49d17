//! Building the scene of one sample: the base scene and its robot files as serde trees, the
//! sample's values set at their paths, written as RON into a scratch folder and loaded by the
//! normal scene loader (so every value is validated as in a hand-written scene).

use super::path::{parse_path, set, Segment};
use crate::robot::Robot;
use crate::scene::schema::{SceneSpec, Task};
use crate::scene::{load_robot, load_ron, Scene};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Where a path points: the scene file, or the robot file of `robots[i]`.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    /// A field of the scene file.
    Scene(Vec<Segment>),
    /// A field of the robot file that `robots[i]` references.
    Robot(usize, Vec<Segment>),
}

/// Splits a field path into its target: `robots[i].robot.<rest>` is `<rest>` in robot file i.
pub fn target(path: &str) -> Result<Target, String> {
    let segs = parse_path(path)?;
    if segs.len() > 2
        && segs[0].name == "robots"
        && segs[0].index.len() == 1
        && segs[1].name == "robot"
        && segs[1].index.is_empty()
    {
        return Ok(Target::Robot(segs[0].index[0], segs[2..].to_vec()));
    }
    Ok(Target::Scene(segs))
}

/// The base scene and its robot files, as absolute paths and serde trees.
#[derive(Clone, Debug)]
pub struct Base {
    /// The base scene file.
    pub path: PathBuf,
    /// The scene as a tree, with its robot and track paths made absolute.
    pub scene: Value,
    /// Robot file of each `robots[i]`, as trees (every field, defaults included).
    pub robots: Vec<Value>,
    /// The files the scene reads (scene, robots, track), for the sweep's hash.
    pub files: Vec<PathBuf>,
}

fn abs(dir: &Path, rel: &str) -> PathBuf {
    let p = dir.join(rel);
    std::fs::canonicalize(&p).unwrap_or(p)
}

/// Loads the base scene (validating it) and its robot files.
pub fn load_base(path: &Path) -> Result<Base, crate::scene::SceneError> {
    crate::scene::load_scene(path)?;
    let mut spec = load_ron::<SceneSpec>(path)?.value;
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut files = vec![path.to_path_buf()];
    let mut robots = Vec::new();
    for case in &mut spec.robots {
        let file = abs(dir, &case.file);
        let robot: Robot = load_robot(&file)?;
        robots.push(serde_json::to_value(&robot).unwrap_or(Value::Null));
        case.file = file.to_string_lossy().into_owned();
        files.push(file);
    }
    if let Task::Racing { track, .. } = &mut spec.task {
        let file = abs(dir, track);
        *track = file.to_string_lossy().into_owned();
        files.push(file);
    }
    Ok(Base {
        path: path.to_path_buf(),
        scene: serde_json::to_value(&spec).unwrap_or(Value::Null),
        robots,
        files,
    })
}

static SCRATCH: AtomicUsize = AtomicUsize::new(0);

fn ron_text<T: serde::Serialize>(v: &T) -> Result<String, String> {
    ron::Options::default()
        .with_default_extension(
            ron::extensions::Extensions::IMPLICIT_SOME
                | ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES,
        )
        .to_string_pretty(v, ron::ser::PrettyConfig::default())
        .map_err(|e| format!("cannot write the edited file as RON: {e}"))
}

/// The scene of one sample: `values[k]` set at `fields[k]`. The error is the first value that
/// does not fit, or the scene loader's message about the edited scene.
pub fn build_scene(base: &Base, fields: &[Target], values: &[Value]) -> Result<Scene, String> {
    let mut scene = base.scene.clone();
    let mut robots = base.robots.clone();
    let mut edited = vec![false; robots.len()];
    for (t, v) in fields.iter().zip(values) {
        match t {
            Target::Scene(p) => set(&mut scene, p, v)?,
            Target::Robot(i, p) => {
                let tree = robots.get_mut(*i).ok_or_else(|| {
                    format!("the scene has {} robots, so no robots[{i}]", edited.len())
                })?;
                set(tree, p, v)?;
                edited[*i] = true;
            }
        }
    }
    let mut spec: SceneSpec =
        serde_json::from_value(scene).map_err(|e| format!("the edited scene: {e}"))?;
    let dir = std::env::temp_dir().join(format!(
        "diffdrive-sweep-{}-{}",
        std::process::id(),
        SCRATCH.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let result = (|| {
        for (i, tree) in robots.iter().enumerate().filter(|(i, _)| edited[*i]) {
            let robot: Robot = serde_json::from_value(tree.clone())
                .map_err(|e| format!("the edited robot of robots[{i}]: {e}"))?;
            let file = dir.join(format!("robot-{i}.ron"));
            std::fs::write(&file, ron_text(&robot)?).map_err(|e| e.to_string())?;
            spec.robots[i].file = file.to_string_lossy().into_owned();
        }
        let file = dir.join("scene.ron");
        std::fs::write(&file, ron_text(&spec)?).map_err(|e| e.to_string())?;
        let mut s = crate::scene::load_scene(&file).map_err(|e| {
            // The scratch file is gone after this; keep the loader's field and message.
            match &e.field {
                Some(f) => format!("the edited scene is invalid: field `{f}`: {}", e.message),
                None => format!("the edited scene is invalid: {}", e.message),
            }
        })?;
        s.path = base.path.clone();
        Ok(s)
    })();
    let _ = std::fs::remove_dir_all(&dir);
    result
}

/// Checks that a target's path exists in the base (without setting anything).
pub fn check_path(base: &Base, t: &Target) -> Result<(), String> {
    match t {
        Target::Scene(p) => super::path::slot(&mut base.scene.clone(), p).map(|_| ()),
        Target::Robot(i, p) => {
            let mut tree = base.robots.get(*i).cloned().ok_or_else(|| {
                format!(
                    "the scene has {} robots, so no robots[{i}]",
                    base.robots.len()
                )
            })?;
            super::path::slot(&mut tree, p).map(|_| ())
        }
    }
}
