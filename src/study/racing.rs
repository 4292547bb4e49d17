//! The racing study behind claims C14 and C15: P1 (D-I) and P2 (D-II) on the bundled race
//! scenes over a range of horizons, in parallel.

use super::metrics::RacingMetrics;
use super::run::{run_case, RunResult};
use super::verdict::Verdict;
use crate::plant::PlantKind;
use crate::scene::{load_scene, SceneError, SceneTask};
use rayon::prelude::*;
use std::path::Path;

/// The scenes compared: (robot label, file).
pub const RACE_SCENES: [(&str, &str); 2] = [("P1", "p1-d1-orca.ron"), ("P2", "p2-d2-orca.ron")];

/// Which MPC formulation a racing study runs: the bundled scenes' recommended options, or their
/// `-paper` copies with the paper's QP (26).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum RaceFormulation {
    /// `p1-d1-orca.ron`, `p2-d2-orca.ron`: the recommended options.
    #[default]
    Recommended,
    /// `p1-d1-orca-paper.ron`, `p2-d2-orca-paper.ron`: the paper's formulation.
    Paper,
}

impl RaceFormulation {
    /// The scene file of a bundled race scene `file` (`p1-d1-orca.ron`) for this formulation.
    pub fn file(self, file: &str) -> String {
        match self {
            RaceFormulation::Recommended => file.to_string(),
            RaceFormulation::Paper => file.replace(".ron", "-paper.ron"),
        }
    }
}

/// One run of the study.
#[derive(Clone, Debug)]
pub struct RacingRow {
    /// `P1` or `P2`.
    pub robot: &'static str,
    /// Prediction horizon.
    pub horizon: usize,
    /// The run.
    pub result: RunResult,
}

/// Runs both race scenes found in `dir` at every horizon on every plant (with k_b = 0 when
/// `no_back_emf`).
pub fn run_racing_study(
    dir: &Path,
    horizons: &[usize],
    plants: &[PlantKind],
    no_back_emf: bool,
    formulation: RaceFormulation,
    bounds_cache: Option<&Path>,
    on_done: impl Fn() + Sync,
) -> Result<Vec<(PlantKind, Vec<RacingRow>)>, SceneError> {
    let mut jobs = Vec::new();
    let mut bounds = Vec::new();
    for &(robot, file) in &RACE_SCENES {
        let mut scene = load_scene(&dir.join(formulation.file(file)))?;
        if no_back_emf {
            for (_, r) in &mut scene.robots {
                r.motor.back_emf_constant = 0.0;
            }
        }
        // The bounds depend on the track, the robot and v_max, not on the horizon.
        if let Some(cache) = bounds_cache {
            if let Ok(Some(b)) = super::lap_gap::bounds_for(&scene, 0, cache) {
                bounds.push((robot, b));
            }
        }
        for &h in horizons {
            let mut s = scene.clone();
            if let SceneTask::Racing { mpc, .. } = &mut s.task {
                mpc.horizon = h;
            }
            for &p in plants {
                jobs.push((robot, h, s.clone(), p));
            }
        }
    }
    let rows: Vec<(PlantKind, RacingRow)> = jobs
        .into_par_iter()
        .map(|(robot, horizon, scene, p)| {
            let mut result = run_case(&scene, 0, p, |_| {});
            if let Some((_, b)) = bounds.iter().find(|(r, _)| *r == robot) {
                super::lap_gap::attach(&mut result, b);
            }
            on_done();
            (
                p,
                RacingRow {
                    robot,
                    horizon,
                    result,
                },
            )
        })
        .collect();
    Ok(plants
        .iter()
        .map(|&p| {
            (
                p,
                rows.iter()
                    .filter(|(q, _)| *q == p)
                    .map(|(_, r)| r.clone())
                    .collect(),
            )
        })
        .collect())
}

/// Metric `get` of `robot`'s run at horizon `h`, from completed runs only (NaN when the run is
/// missing or did not complete its laps: a timed-out or aborted race has no lap time to compare).
pub fn metric(rows: &[RacingRow], robot: &str, h: usize, get: fn(&RacingMetrics) -> f64) -> f64 {
    rows.iter()
        .find(|r| r.robot == robot && r.horizon == h && r.result.outcome.is_completed())
        .and_then(|r| r.result.metrics.racing().map(get))
        .unwrap_or(f64::NAN)
}

fn lap(m: &RacingMetrics) -> f64 {
    m.lap_time_s
}

fn delta_e(m: &RacingMetrics) -> f64 {
    m.common.max_abs_delta_voltage
}

/// The runs that did not complete, as reasons ("P2 at H_p 20: timed_out").
fn incomplete(rows: &[RacingRow]) -> Vec<String> {
    let mut v: Vec<&RacingRow> = rows
        .iter()
        .filter(|r| !r.result.outcome.is_completed())
        .collect();
    v.sort_by_key(|r| (r.robot, r.horizon));
    v.iter()
        .map(|r| {
            format!(
                "{} at H_p {} did not complete: {} (not measured)",
                r.robot,
                r.horizon,
                r.result.label()
            )
        })
        .collect()
}

/// Verdicts on C14 (lap time falls with H_p for both; P2 always faster; the two converge) and
/// C15 (max |delta_e| of P2 below 0.8 x P1's at H_p = 15, "far below" read as 20 % lower). Only
/// completed runs count; a comparison that needs a run that did not complete is "not measured".
pub fn racing_verdicts(
    rows: &[RacingRow],
    horizons: &[usize],
) -> Vec<(&'static str, Verdict, Vec<String>)> {
    let mut parts = Vec::new();
    let mut reasons = incomplete(rows);
    for robot in ["P1", "P2"] {
        let laps: Vec<f64> = horizons
            .iter()
            .map(|&h| metric(rows, robot, h, lap))
            .collect();
        reasons.push(format!(
            "{robot} lap times over H_p {horizons:?}: {laps:.2?}"
        ));
        let gaps: Vec<String> = horizons
            .iter()
            .map(|&h| {
                let g = metric(rows, robot, h, |m| m.gap_to_reference);
                if g.is_finite() {
                    format!("{:+.1} %", 100.0 * g)
                } else {
                    "-".into()
                }
            })
            .collect();
        if gaps.iter().any(|g| g != "-") {
            // One reference per robot and track: the gap falls exactly when the lap time does.
            reasons.push(format!(
                "{robot} gap to the reference lap over H_p {horizons:?}: [{}]",
                gaps.join(", ")
            ));
        }
        let steps: Vec<Verdict> = laps
            .windows(2)
            .map(|w| Verdict::compare(w[0], w[1], |a, b| b <= a))
            .collect();
        parts.push(if steps.contains(&Verdict::NotMeasured) {
            Verdict::NotMeasured
        } else {
            Verdict::from_counts(steps.iter().all(|v| *v == Verdict::Holds) as usize, 1)
        });
    }
    let faster: Vec<Verdict> = horizons
        .iter()
        .map(|&h| {
            Verdict::compare(
                metric(rows, "P2", h, lap),
                metric(rows, "P1", h, lap),
                |a, b| a < b,
            )
        })
        .collect();
    let n_faster = faster.iter().filter(|v| **v == Verdict::Holds).count();
    reasons.push(format!(
        "P2 faster at {n_faster} of {} horizons",
        horizons.len()
    ));
    parts.push(if faster.contains(&Verdict::NotMeasured) {
        Verdict::NotMeasured
    } else {
        Verdict::from_counts(n_faster, horizons.len())
    });
    if let (Some(&h0), Some(&h1)) = (horizons.first(), horizons.last()) {
        let gap = |h| (metric(rows, "P2", h, lap) - metric(rows, "P1", h, lap)).abs();
        reasons.push(format!(
            "|lap P2 - lap P1|: {:.2} s at H_p {h0}, {:.2} s at H_p {h1}",
            gap(h0),
            gap(h1)
        ));
        parts.push(Verdict::compare(gap(h1), gap(h0), |a, b| a < b));
    }
    let c14 = Verdict::combine(&parts);
    let d1 = metric(rows, "P1", 15, delta_e);
    let d2 = metric(rows, "P2", 15, delta_e);
    let c15 = if d1.is_nan() || d2.is_nan() {
        Verdict::NotMeasured
    } else if d2 < 0.8 * d1 {
        Verdict::Holds
    } else if d2 < d1 {
        Verdict::Partly
    } else {
        Verdict::DoesNotHold
    };
    vec![
        ("C14", c14, reasons),
        (
            "C15",
            c15,
            vec![format!(
                "max |delta_e| at H_p = 15 (completed runs only): P1 {}, P2 {}",
                volts(d1),
                volts(d2)
            )],
        ),
    ]
}

/// A race's end for tables: `completed`, or the outcome with when and where along the centre
/// line it ended (`off_track (t 7.73 s, s 12.37 m)`).
pub fn end_text(r: &super::RunResult) -> String {
    let Some(t) = r.outcome.time() else {
        return r.label();
    };
    let s = match &r.outcome {
        crate::sim::Outcome::OffTrack { s, .. } => Some(*s),
        _ => [r.flags.wall, r.flags.off_track]
            .into_iter()
            .flatten()
            .find(|f| f.ended_run)
            .and_then(|f| f.s),
    };
    match s {
        Some(s) => format!("{} (t {t:.2} s, s {s:.2} m)", r.label()),
        None => format!("{} (t {t:.2} s)", r.label()),
    }
}

/// A voltage for a reason, `n/a` when it is missing (NaN: no completed run).
fn volts(v: f64) -> String {
    if v.is_nan() {
        "n/a".into()
    } else {
        format!("{v:.2} V")
    }
}
