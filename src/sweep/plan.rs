//! Reading a sweep file into a checked plan: every field path, every axis value and every
//! sample's scene is validated before anything runs; an error names the sweep file's
//! line:column and field.
//!
//! The plan is sized before anything is expanded: each axis's number of values, the number of
//! samples (the grid's product of axis sizes, or the Sobol count) and the number of cases
//! (samples times plants) are counted with overflow-checked arithmetic and compared with the
//! case limit ([`DEFAULT_MAX_CASES`], raised with `sweep --max-cases N` up to
//! [`MAX_CASES_CEILING`]) before any value list, sample table or scene is built.

use super::case::{build_scene, check_path, load_base, target, Base, Target};
use super::results::fnv1a;
use super::sample::{grid, sobol_indices, SOBOL_MAX_DIM};
use super::spec::{Samples, SweepSpec, Values, KNOWN_KEYS};
use crate::plant::PlantKind;
use crate::scene::{locate_field, locate_item_field, outer_position, parse_ron, Scene, SceneError};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// Default largest number of cases (samples times plants) of one sweep: 1000 times the
/// bundled `cg-vs-grip` sweep (104 cases), days of work on one machine at about a second a case.
pub const DEFAULT_MAX_CASES: usize = 100_000;

/// Largest case limit `sweep --max-cases` accepts. Loading a plan builds and checks the scene
/// of every sample and keeps every sample's value indices (at most 10 axes: 104 bytes a
/// sample, twice that while a Sobol sample is drawn), so 1e6 cases cost about 200 MB and the
/// scene checks of a million samples before the first case runs.
pub const MAX_CASES_CEILING: usize = 1_000_000;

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

/// Reads and checks a sweep file, with the default case limit [`DEFAULT_MAX_CASES`].
pub fn load_plan(path: &Path) -> Result<Plan, SceneError> {
    load_plan_limited(path, DEFAULT_MAX_CASES)
}

/// Reads and checks a sweep file of at most `max_cases` cases (samples times plants); a larger
/// sweep is refused before any of its values, samples or scenes is built.
pub fn load_plan_limited(path: &Path, max_cases: usize) -> Result<Plan, SceneError> {
    let src = crate::scene::read_source(path)?;
    let spec: SweepSpec = parse_ron(path, &src)?;
    let at = SweepFile { path, src: &src };
    check_header(&spec, &at)?;
    check_size(&spec, &at, max_cases)?;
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
        texts.push(
            crate::scene::read_capped(f)
                .map_err(|e| at.err("base", format!("{}: {e}", f.display())))?,
        );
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
    crate::scene::ranges::YAW_RATE
        .check(spec.stability_omega)
        .map_err(|why| at.err("stability_omega", format!("the yaw rate {why}")))?;
    if spec.objectives.is_empty() {
        return Err(at.err(
            "objectives",
            "a sweep needs at least one objective (each axis's figure plots every objective; \
             omit the field for the default three)"
                .into(),
        ));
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

/// Number of values of an axis, counted without expanding it.
fn axis_len(values: &Values) -> usize {
    match values {
        Values::Range { steps, .. } => *steps,
        Values::List(v) => v.len(),
    }
}

/// The product of `sizes`, `None` when it does not fit in a `usize`.
pub fn checked_product(sizes: &[usize]) -> Option<usize> {
    sizes.iter().try_fold(1usize, |p, &n| p.checked_mul(n))
}

/// A count for a message: exact up to 1e6, four significant digits beyond.
fn count_text(n: f64) -> String {
    crate::robot::short(n)
}

/// Refuses a sweep of more than `max` cases, naming the field that takes it over the limit:
/// an axis with more values than the limit, the axis at which the grid's running product
/// passes it, the Sobol `samples` count, or the `plants` that multiply the samples past it.
fn check_size(spec: &SweepSpec, at: &SweepFile, max: usize) -> Result<(), SceneError> {
    let beyond = |what: String| {
        format!(
            "{what}, beyond the limit of {max} cases of a sweep (raise it with \
             `sweep --max-cases N`, at most {MAX_CASES_CEILING})"
        )
    };
    let sizes: Vec<usize> = spec.axes.iter().map(|a| axis_len(&a.values)).collect();
    for (i, &n) in sizes.iter().enumerate() {
        if n > max {
            let what = format!("the axis has {} values", count_text(n as f64));
            return Err(at.axis_err(i, "values", beyond(what)));
        }
    }
    let samples = match spec.samples {
        Samples::Grid => {
            for k in 1..=sizes.len() {
                match checked_product(&sizes[..k]) {
                    Some(p) if p <= max => {}
                    _ => {
                        // The size in f64, which cannot overflow, for the message.
                        let p: f64 = sizes[..k].iter().map(|&n| n as f64).product();
                        let factors: Vec<String> =
                            sizes[..k].iter().map(usize::to_string).collect();
                        let what = format!(
                            "the grid of axes 0 to {} has {} = {} samples",
                            k - 1,
                            factors.join(" x "),
                            count_text(p)
                        );
                        return Err(at.axis_err(k - 1, "values", beyond(what)));
                    }
                }
            }
            checked_product(&sizes).unwrap_or(usize::MAX)
        }
        Samples::Sobol { count, .. } => {
            if count > max {
                let what = format!("the Sobol sample has {} samples", count_text(count as f64));
                return Err(at.err("samples", beyond(what)));
            }
            count
        }
    };
    let plants = spec.plants.len();
    match samples.checked_mul(plants) {
        Some(c) if c <= max => Ok(()),
        _ => {
            let what = format!(
                "{} samples on {plants} plants are {} cases",
                count_text(samples as f64),
                count_text(samples as f64 * plants as f64)
            );
            Err(at.err("plants", beyond(what)))
        }
    }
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

#[cfg(test)]
mod tests {
    use super::checked_product;

    #[test]
    #[cfg(target_pointer_width = "64")]
    fn the_case_count_product_reports_overflow() {
        // (2^32 - 1)^2 = 18446744065119617025 fits in 64 bits; a third factor does not.
        let n = u32::MAX as usize;
        assert_eq!(checked_product(&[n, n]), Some(18_446_744_065_119_617_025));
        assert_eq!(checked_product(&[n, n, n]), None);
        assert_eq!(checked_product(&[n, n, 0]), Some(0));
        assert_eq!(checked_product(&[4, 2, 13]), Some(104));
        assert_eq!(checked_product(&[]), Some(1));
    }
}
