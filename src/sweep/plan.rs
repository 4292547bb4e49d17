//! Reading a sweep file into a checked plan: every field path, every axis value and every
//! sample's scene is validated before anything runs; an error names the sweep file's
//! line:column and field.

use super::case::{build_scene, check_path, load_base, target, Base, Target};
use super::results::fnv1a;
use super::sample::{grid, sobol_indices, SOBOL_MAX_DIM};
use super::spec::{Samples, SweepSpec, Values, KNOWN_KEYS};
use crate::plant::PlantKind;
use crate::scene::{locate_field, locate_item_field, outer_position, parse_ron, Scene, SceneError};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// A checked sweep.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The sweep file.
    pub path: PathBuf,
    /// Its contents.
    pub spec: SweepSpec,
    /// The base scene.
    pub base: Base,
    /// Where each axis points.
    pub targets: Vec<Target>,
    /// Each axis's values.
    pub values: Vec<Vec<Value>>,
    /// Each sample's value index per axis.
    pub samples: Vec<Vec<usize>>,
    /// See [`super::results::Manifest::hash`].
    pub hash: String,
}

/// One case: a sample on a plant.
#[derive(Clone, Debug)]
pub struct Case {
    /// `sample * plants + plant`.
    pub index: usize,
    /// The sample.
    pub sample: usize,
    /// The plant.
    pub plant: PlantKind,
}

impl Plan {
    /// Number of cases: samples times plants.
    pub fn case_count(&self) -> usize {
        self.samples.len() * self.spec.plants.len()
    }

    /// Case `index`.
    pub fn case(&self, index: usize) -> Case {
        let n = self.spec.plants.len();
        Case {
            index,
            sample: index / n,
            plant: self.spec.plants[index % n],
        }
    }

    /// The values of sample `s`, axis by axis.
    pub fn sample_values(&self, s: usize) -> Vec<Value> {
        self.samples[s]
            .iter()
            .zip(&self.values)
            .map(|(&i, v)| v[i].clone())
            .collect()
    }

    /// The scene of sample `s`.
    pub fn scene(&self, s: usize) -> Result<Scene, String> {
        build_scene(&self.base, &self.targets, &self.sample_values(s))
    }
}

/// Reads and checks a sweep file.
pub fn load_plan(path: &Path) -> Result<Plan, SceneError> {
    let src = crate::scene::read_source(path)?;
    let spec: SweepSpec = parse_ron(path, &src)?;
    let at = SweepFile { path, src: &src };
    check_header(&spec, &at)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let base = load_base(&dir.join(&spec.base)).map_err(|e| {
        if e.line == 0 {
            at.err("base", e.to_string())
        } else {
            e
        }
    })?;
    let (targets, values) = check_axes(&spec, &base, &at)?;
    let sizes: Vec<usize> = values.iter().map(Vec::len).collect();
    let samples = draw_samples(&spec.samples, &sizes, &at)?;
    let mut texts = vec![src.clone().into_bytes()];
    for f in &base.files {
        texts.push(std::fs::read(f).map_err(|e| at.err("base", format!("{}: {e}", f.display())))?);
    }
    let parts: Vec<&[u8]> = texts.iter().map(Vec::as_slice).collect();
    let plan = Plan {
        path: path.to_path_buf(),
        hash: fnv1a(&parts),
        spec,
        base,
        targets,
        values,
        samples,
    };
    for s in 0..plan.samples.len() {
        plan.scene(s).map_err(|m| {
            let pos = locate_field(&src, "axes").unwrap_or_else(|| outer_position(&src));
            SceneError::at(path, pos, Some("axes".into()), format!("sample {s}: {m}"))
        })?;
    }
    Ok(plan)
}

/// Where errors of one sweep file point: the file and its text.
struct SweepFile<'a> {
    path: &'a Path,
    src: &'a str,
}

impl SweepFile<'_> {
    fn err(&self, field: &str, message: String) -> SceneError {
        SceneError::field(self.path, self.src, field, message)
    }

    fn axis_err(&self, i: usize, field: &str, message: String) -> SceneError {
        let pos = locate_item_field(self.src, "axes", i, field)
            .unwrap_or_else(|| outer_position(self.src));
        SceneError::at(self.path, pos, Some(format!("axes[{i}].{field}")), message)
    }
}

/// The sweep's axes, plants, stability speed and objectives.
fn check_header(spec: &SweepSpec, at: &SweepFile) -> Result<(), SceneError> {
    if spec.axes.is_empty() {
        return Err(at.err("axes", "a sweep needs at least one axis".into()));
    }
    if spec.plants.is_empty() {
        return Err(at.err("plants", "a sweep needs at least one plant".into()));
    }
    if !spec.stability_omega.is_finite() {
        return Err(at.err("stability_omega", "must be finite".into()));
    }
    for o in &spec.objectives {
        if !KNOWN_KEYS.contains(&o.key()) {
            return Err(at.err(
                "objectives",
                format!(
                    "unknown objective `{}` (known: {})",
                    o.key(),
                    KNOWN_KEYS.join(", ")
                ),
            ));
        }
    }
    Ok(())
}

/// Each axis's target and values, every value checked on the base scene alone.
fn check_axes(
    spec: &SweepSpec,
    base: &Base,
    at: &SweepFile,
) -> Result<(Vec<Target>, Vec<Vec<Value>>), SceneError> {
    let mut targets = Vec::new();
    let mut values = Vec::new();
    for (i, axis) in spec.axes.iter().enumerate() {
        let t = target(&axis.field).map_err(|m| at.axis_err(i, "field", m))?;
        let vals = axis.values.expand();
        if let Values::Range { from, to, steps } = axis.values {
            if !from.is_finite() || !to.is_finite() {
                return Err(at.axis_err(i, "values", "the range's ends must be finite".into()));
            }
            if steps == 0 {
                return Err(at.axis_err(i, "values", "the range has no steps".into()));
            }
        }
        if vals.is_empty() {
            return Err(at.axis_err(i, "values", "the axis has no values".into()));
        }
        if spec.axes[..i].iter().any(|a| a.field == axis.field) {
            return Err(at.axis_err(i, "field", format!("`{}` is swept twice", axis.field)));
        }
        check_path(base, &t).map_err(|m| at.axis_err(i, "field", m))?;
        for v in &vals {
            build_scene(base, std::slice::from_ref(&t), std::slice::from_ref(v))
                .map_err(|m| at.axis_err(i, "values", format!("`{}` = {v}: {m}", axis.field)))?;
        }
        targets.push(t);
        values.push(vals);
    }
    Ok((targets, values))
}

/// The samples' value indices: the full grid, or a Sobol draw.
fn draw_samples(
    samples: &Samples,
    sizes: &[usize],
    at: &SweepFile,
) -> Result<Vec<Vec<usize>>, SceneError> {
    Ok(match *samples {
        Samples::Grid => grid(sizes),
        Samples::Sobol { count, seed } => {
            if count == 0 {
                return Err(at.err("samples", "a Sobol sample needs count >= 1".into()));
            }
            if sizes.len() > SOBOL_MAX_DIM {
                return Err(at.err(
                    "samples",
                    format!("Sobol samples take at most {SOBOL_MAX_DIM} axes"),
                ));
            }
            sobol_indices(sizes, count, seed)
        }
    })
}
