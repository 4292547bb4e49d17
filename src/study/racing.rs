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
    on_done: impl Fn() + Sync,
) -> Result<Vec<(PlantKind, Vec<RacingRow>)>, SceneError> {
    let mut jobs = Vec::new();
    for &(robot, file) in &RACE_SCENES {
        let mut scene = load_scene(&dir.join(file))?;
        if no_back_emf {
            for (_, r) in &mut scene.robots {
                r.motor.back_emf_constant = 0.0;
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
            let result = run_case(&scene, 0, p, |_| {});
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

/// Metric `get` of `robot`'s run at horizon `h` (NaN when there is none).
pub fn metric(rows: &[RacingRow], robot: &str, h: usize, get: fn(&RacingMetrics) -> f64) -> f64 {
    rows.iter()
        .find(|r| r.robot == robot && r.horizon == h)
        .and_then(|r| r.result.metrics.racing().map(get))
        .unwrap_or(f64::NAN)
}

fn lap(m: &RacingMetrics) -> f64 {
    m.lap_time_s
}

fn delta_e(m: &RacingMetrics) -> f64 {
    m.common.max_abs_delta_voltage
}

/// Verdicts on C14 (lap time falls with H_p for both; P2 always faster; the two converge) and
/// C15 (max |delta_e| of P2 below 0.8 x P1's at H_p = 15, "far below" read as 20 % lower).
pub fn racing_verdicts(
    rows: &[RacingRow],
    horizons: &[usize],
) -> Vec<(&'static str, Verdict, Vec<String>)> {
    let mut parts = Vec::new();
    let mut reasons = Vec::new();
    for robot in ["P1", "P2"] {
        let laps: Vec<f64> = horizons
            .iter()
            .map(|&h| metric(rows, robot, h, lap))
            .collect();
        let falls = laps.windows(2).all(|w| w[1] <= w[0]);
        reasons.push(format!(
            "{robot} lap times over H_p {horizons:?}: {laps:.2?}"
        ));
        parts.push(Verdict::from_counts(falls as usize, 1));
    }
    let faster = horizons
        .iter()
        .filter(|&&h| metric(rows, "P2", h, lap) < metric(rows, "P1", h, lap))
        .count();
    reasons.push(format!(
        "P2 faster at {faster} of {} horizons",
        horizons.len()
    ));
    parts.push(Verdict::from_counts(faster, horizons.len()));
    if let (Some(&h0), Some(&h1)) = (horizons.first(), horizons.last()) {
        let gap = |h| (metric(rows, "P2", h, lap) - metric(rows, "P1", h, lap)).abs();
        let conv = gap(h1) < gap(h0);
        reasons.push(format!(
            "|lap P2 - lap P1|: {:.2} s at H_p {h0}, {:.2} s at H_p {h1}",
            gap(h0),
            gap(h1)
        ));
        parts.push(Verdict::from_counts(conv as usize, 1));
    }
    let c14 = if rows
        .iter()
        .all(|r| r.result.metrics.racing().map(|m| m.laps_completed) == Some(1))
    {
        Verdict::combine(&parts)
    } else {
        reasons.push("some runs did not complete a lap".into());
        Verdict::combine(&parts)
    };
    let d1 = metric(rows, "P1", 15, delta_e);
    let d2 = metric(rows, "P2", 15, delta_e);
    let c15 = if d1.is_nan() || d2.is_nan() {
        Verdict::NotChecked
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
                "max |delta_e| at H_p = 15: P1 {d1:.2} V, P2 {d2:.2} V"
            )],
        ),
    ]
}
