//! The tracking study behind claims C12 and C13: the six bundled scenes (P1 with D-I and P2
//! with D-II at corner curvatures pi/5, pi/4, pi/3 rad/m) on each plant, and a verdict per claim
//! per plant.

use super::metrics::TrackingMetrics;
use super::run::{run_case, RunResult};
use super::verdict::Verdict;
use crate::plant::PlantKind;
use crate::scene::{load_scene, SceneError};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// The curvature tags in the bundled scenes' file names (`p1-d1-pi5.ron`: corners of pi/5
/// rad/m). They only say which files to read: each row's curvature is read from its scene's
/// reference ([`crate::reference::Reference::max_curvature`]).
pub const CURVATURE_TAGS: [&str; 3] = ["pi5", "pi4", "pi3"];

/// The designs compared: (robot, design, scene-file prefix).
pub const DESIGNS: [(&str, &str, &str); 2] = [("P1", "D-I", "p1-d1"), ("P2", "D-II", "p2-d2")];

/// One row of the study table.
#[derive(Clone, Debug)]
pub struct TrackingRow {
    /// `D-I` or `D-II`.
    pub design: &'static str,
    /// Corner curvature, rad/m.
    pub curvature: f64,
    /// The run.
    pub result: RunResult,
}

/// A claim's verdict on one plant, with the reasons.
#[derive(Clone, Debug)]
pub struct ClaimVerdict {
    /// `C12` or `C13`.
    pub claim: &'static str,
    /// The plant.
    pub plant: PlantKind,
    /// The verdict.
    pub verdict: Verdict,
    /// One line per sub-check.
    pub reasons: Vec<String>,
}

/// Runs the six scenes found in `dir` on `plants`, in parallel (with k_b = 0 when
/// `no_back_emf`); `on_done` is called after each.
pub fn run_tracking_study(
    dir: &Path,
    plants: &[PlantKind],
    no_back_emf: bool,
    on_done: impl Fn() + Sync,
) -> Result<Vec<(PlantKind, Vec<TrackingRow>)>, SceneError> {
    let mut jobs = Vec::new();
    let mut seen: Vec<(&str, f64, PathBuf)> = Vec::new();
    for &(_, design, prefix) in &DESIGNS {
        for tag in CURVATURE_TAGS {
            let path: PathBuf = dir.join(format!("{prefix}-{tag}.ron"));
            let mut scene = load_scene(&path)?;
            let kappa = scene_curvature(&scene, &path, design, &seen)?;
            seen.push((design, kappa, path.clone()));
            if no_back_emf {
                // The variant under which the paper's stability numbers hold (docs/paper-notes.md).
                for (_, robot) in &mut scene.robots {
                    robot.motor.back_emf_constant = 0.0;
                }
            }
            for &p in plants {
                jobs.push((design, kappa, scene.clone(), p));
            }
        }
    }
    check_same_curvatures(&seen)?;
    let rows: Vec<(PlantKind, TrackingRow)> = jobs
        .into_par_iter()
        .map(|(design, curvature, scene, p)| {
            let result = run_case(&scene, 0, p, |_| {});
            on_done();
            (
                p,
                TrackingRow {
                    design,
                    curvature,
                    result,
                },
            )
        })
        .collect();
    Ok(plants
        .iter()
        .map(|&p| {
            let mine = rows
                .iter()
                .filter(|(q, _)| *q == p)
                .map(|(_, r)| r.clone())
                .collect();
            (p, mine)
        })
        .collect())
}

/// The corner curvature of a study scene, rad/m: the largest |curvature| of its reference. A
/// scene that is not a tracking scene, or repeats a curvature of the same design, is refused.
fn scene_curvature(
    scene: &crate::scene::Scene,
    path: &Path,
    design: &str,
    seen: &[(&str, f64, PathBuf)],
) -> Result<f64, SceneError> {
    let crate::scene::SceneTask::Tracking { reference, .. } = &scene.task else {
        let msg = "the tracking study needs a Tracking scene";
        return Err(SceneError::field(path, &read_text(path), "task", msg));
    };
    let kappa = reference.max_curvature();
    if let Some((_, _, other)) = seen.iter().find(|(d, k, _)| *d == design && *k == kappa) {
        return Err(SceneError::field(
            path,
            &read_text(path),
            "segments",
            format!(
                "corner curvature {kappa} rad/m, the same as {}: the study needs three \
                 different curvatures per design",
                other.display()
            ),
        ));
    }
    Ok(kappa)
}

/// Both designs must be run at the same curvatures, or the verdicts compare nothing.
fn check_same_curvatures(seen: &[(&str, f64, PathBuf)]) -> Result<(), SceneError> {
    for (design, kappa, path) in seen {
        let partner = seen.iter().any(|(d, k, _)| d != design && k == kappa);
        if !partner {
            return Err(SceneError::field(
                path,
                &read_text(path),
                "segments",
                format!(
                    "corner curvature {kappa} rad/m ({design}) has no scene of the other design \
                     at the same curvature: the verdicts compare the designs curvature by \
                     curvature"
                ),
            ));
        }
    }
    Ok(())
}

fn read_text(path: &Path) -> String {
    crate::scene::read_source(path).unwrap_or_default()
}

/// The distinct curvatures of `rows`, ascending, rad/m.
pub fn curvatures(rows: &[TrackingRow]) -> Vec<f64> {
    let mut ks: Vec<f64> = rows.iter().map(|r| r.curvature).collect();
    ks.sort_by(f64::total_cmp);
    ks.dedup();
    ks
}

/// Reads one tracking metric.
pub type Getter = fn(&TrackingMetrics) -> f64;

/// The tracking study's table: each metric's key and how to read it.
pub const TABLE: [(&str, Getter); 8] = [
    ("max_abs_x_error", |m| m.max_abs_x_error),
    ("max_abs_y_error", |m| m.max_abs_y_error),
    ("max_abs_heading_error", |m| m.max_abs_heading_error),
    ("rms_y_error", |m| m.rms_y_error),
    ("max_abs_delta_voltage", |m| m.common.max_abs_delta_voltage),
    ("max_abs_voltage", |m| m.common.max_abs_voltage),
    ("omega_overshoot", |m| m.omega_overshoot),
    ("max_friction_use", |m| m.common.max_friction_use),
];

/// Metric `get` of the run of `design` at curvature `kappa` (NaN when there is none).
pub fn metric(rows: &[TrackingRow], design: &str, kappa: f64, get: Getter) -> f64 {
    rows.iter()
        .find(|r| r.design == design && (r.curvature - kappa).abs() < 1e-12)
        .and_then(|r| r.result.metrics.tracking().map(get))
        .unwrap_or(f64::NAN)
}

/// The parts of C12 (lateral and heading errors smaller for D-II and growing more slowly; x_e
/// unaffected) with their reasons.
fn c12_parts(rows: &[TrackingRow], ks: &[f64]) -> (Vec<Verdict>, Vec<String>) {
    let mut c12 = Vec::new();
    let mut reasons12 = Vec::new();
    let errors: [(&str, Getter); 2] = [
        ("max_abs_y_error", |m| m.max_abs_y_error),
        ("max_abs_heading_error", |m| m.max_abs_heading_error),
    ];
    for (name, get) in errors {
        let smaller = ks
            .iter()
            .filter(|&&k| metric(rows, "D-II", k, get) < metric(rows, "D-I", k, get))
            .count();
        reasons12.push(format!(
            "{name} smaller for D-II at {smaller} of {} curvatures",
            ks.len()
        ));
        c12.push(Verdict::from_counts(smaller, ks.len()));
        let slope =
            |d: &str| (metric(rows, d, ks[2], get) - metric(rows, d, ks[0], get)) / (ks[2] - ks[0]);
        let (s1, s2) = (slope("D-I"), slope("D-II"));
        reasons12.push(format!(
            "{name} growth with curvature: D-I {s1:.4}, D-II {s2:.4} per rad/m"
        ));
        c12.push(if s2 < s1 {
            Verdict::Holds
        } else {
            Verdict::DoesNotHold
        });
    }
    let x_same = ks
        .iter()
        .filter(|&&k| {
            let (a, b) = (
                metric(rows, "D-I", k, |m| m.max_abs_x_error),
                metric(rows, "D-II", k, |m| m.max_abs_x_error),
            );
            (a - b).abs() <= 0.25 * a.max(b)
        })
        .count();
    reasons12.push(format!(
        "max |x_e| within 25 % between designs at {x_same} of {} curvatures",
        ks.len()
    ));
    c12.push(Verdict::from_counts(x_same, ks.len()));
    (c12, reasons12)
}

/// The parts of C13 (delta_e smaller for D-II; omega overshoot larger) with their reasons.
fn c13_parts(rows: &[TrackingRow], ks: &[f64]) -> (Vec<Verdict>, Vec<String>) {
    let mut c13 = Vec::new();
    let mut reasons13 = Vec::new();
    let de = ks
        .iter()
        .filter(|&&k| {
            metric(rows, "D-II", k, |m| m.common.max_abs_delta_voltage)
                < metric(rows, "D-I", k, |m| m.common.max_abs_delta_voltage)
        })
        .count();
    reasons13.push(format!(
        "max |delta_e| smaller for D-II at {de} of {} curvatures",
        ks.len()
    ));
    c13.push(Verdict::from_counts(de, ks.len()));
    let os = ks
        .iter()
        .filter(|&&k| {
            metric(rows, "D-II", k, |m| m.omega_overshoot)
                > metric(rows, "D-I", k, |m| m.omega_overshoot)
        })
        .count();
    reasons13.push(format!(
        "omega overshoot larger for D-II at {os} of {} curvatures",
        ks.len()
    ));
    c13.push(Verdict::from_counts(os, ks.len()));
    (c13, reasons13)
}

/// Verdicts on C12 (lateral errors smaller for D-II at every curvature and growing more slowly;
/// x_e unaffected, here: within 25 % between the designs) and C13 (delta_e smaller for D-II
/// while cornering; omega overshoot larger for D-II) for one plant's rows.
pub fn verdicts(plant: PlantKind, rows: &[TrackingRow]) -> Vec<ClaimVerdict> {
    let all_completed = rows.iter().all(|r| r.result.outcome.is_completed());
    let ks = curvatures(rows);
    let (c12, mut reasons12) = c12_parts(rows, &ks);
    let (c13, mut reasons13) = c13_parts(rows, &ks);
    let failed: Vec<String> = rows
        .iter()
        .filter(|r| !r.result.outcome.is_completed())
        .map(|r| {
            format!(
                "{} at curvature {:.4} did not complete: {} (not measured)",
                r.design,
                r.curvature,
                r.result.label()
            )
        })
        .collect();
    reasons12.extend(failed.iter().cloned());
    reasons13.extend(failed.iter().cloned());
    let finish = |v: Verdict| {
        if all_completed {
            v
        } else {
            Verdict::NotMeasured
        }
    };
    vec![
        ClaimVerdict {
            claim: "C12",
            plant,
            verdict: finish(Verdict::combine(&c12)),
            reasons: reasons12,
        },
        ClaimVerdict {
            claim: "C13",
            plant,
            verdict: finish(Verdict::combine(&c13)),
            reasons: reasons13,
        },
    ]
}
