//! Evaluating a run: everything derived from its record — the typed metrics of its task, its
//! flags, its outcome and notes — computed once here, into the [`RunResult`] that the report,
//! the studies and the sweeps read.

use super::flags::Flags;
use super::metrics::{CommonMetrics, Metrics, RacingMetrics, TrackingMetrics};
use super::run::{run_settings, Simulated};
use crate::control::mpc::MpcStats;
use crate::plant::PlantEvent;
use crate::plant::PlantKind;
use crate::robot::Robot;
use crate::scene::{Scene, SceneTask};
use crate::sim::columns::{Column, DELTA_E, THETA_E, X_E, Y_E};
use crate::sim::Record;
use crate::sim::{Outcome, TrackLimitMode};
use crate::track::{analyse_run, Footprint, Track};

/// The result of one run.
#[derive(Clone, Debug)]
pub struct RunResult {
    /// Scene name.
    pub scene: String,
    /// Robot name (from the scene).
    pub robot: String,
    /// Plant it ran on.
    pub plant: PlantKind,
    /// The time series.
    pub record: Record,
    /// The metrics of the run's task.
    pub metrics: Metrics,
    /// How the run ended.
    pub outcome: Outcome,
    /// What happened on the way (saturation, slip), with when.
    pub flags: Flags,
    /// Human-readable notes (how a bad end happened, guideline warnings).
    pub notes: Vec<String>,
    /// Track borders (for figures), empty without a track.
    pub borders: Vec<Vec<(f64, f64)>>,
    /// The racing MPC's prediction horizon H_p; `None` without an MPC.
    pub mpc_horizon: Option<usize>,
    /// MPC predicted horizons (x, y), one every [`super::observers::HORIZON_EVERY`] steps; empty
    /// without an MPC.
    pub horizons: Vec<Vec<(f64, f64)>>,
    /// A race's settings as run (horizon, contact, mu, v_max, border inset, track limits and
    /// the MPC's options); `None` for other tasks.
    pub settings: Option<serde_json::Value>,
}

impl RunResult {
    /// The outcome's name, the cause of the run's end (`completed`, `off_track`, `aborted`,
    /// ...); the flags raised on the way are in `flags`, each with its time.
    pub fn label(&self) -> String {
        self.outcome.name().to_string()
    }
}

/// Evaluates the simulated run of robot `case` of `scene` on `plant`: its metrics, flags,
/// outcome and notes.
pub fn evaluate(scene: &Scene, case: usize, plant: PlantKind, sim: Simulated) -> RunResult {
    let Simulated {
        record,
        mut notes,
        walls,
        mut race,
    } = sim;
    let (_, robot) = &scene.robots[case];
    let metrics = match (&scene.task, &race) {
        (SceneTask::Racing { .. }, Some(r)) => Metrics::Racing(racing_metrics(
            &record,
            r.limits.track(),
            robot,
            &r.stats,
            &r.step_ms,
        )),
        (SceneTask::Tracking { reference, .. }, _) => {
            let w_r = reference.max_curvature() * reference.speed;
            Metrics::Tracking(tracking_metrics(&record, w_r))
        }
        _ => Metrics::Commands(common_metrics(&record)),
    };
    let outcome = record.outcome.clone().unwrap_or(Outcome::Completed);
    if let (Some(b), Some(&used)) = (scene.effects.battery, record.charge_used_ah.last()) {
        if used > b.capacity_ah {
            notes.push(format!(
                "note: the battery ran past empty ({used:.3} A h drawn of {} A h): its open \
                 circuit stayed at voltage_empty = {} V",
                b.capacity_ah, b.voltage_empty
            ));
        }
    }
    if let Some(why) = outcome.describe() {
        notes.push(why);
    }
    let limits = race.as_mut().map(|r| &mut r.limits);
    let first_violation = limits.as_ref().and_then(|l| l.first);
    let flags = match limits {
        Some(l) => {
            let mode = l.mode;
            let flags = Flags::of(&record, Some(&mut |x, y| l.s_of(x, y)), first_violation);
            if let (Some(v), TrackLimitMode::Count) = (first_violation, mode) {
                notes.push(format!(
                    "track limits (Count): first violation at t = {:.3} s, s = {:.2} m, {:.3} m \
                     beyond the border; the race went on",
                    v.t, v.s, v.depth
                ));
            }
            flags
        }
        None => Flags::of(&record, None, None),
    };
    RunResult {
        scene: scene.name.clone(),
        robot: scene.robots[case].0.name.clone(),
        plant,
        flags,
        settings: run_settings(scene, case, plant),
        record,
        metrics,
        outcome,
        notes,
        borders: walls,
        mpc_horizon: match &scene.task {
            SceneTask::Racing { mpc, .. } => Some(mpc.horizon),
            _ => None,
        },
        horizons: race.map(|r| r.horizons).unwrap_or_default(),
    }
}

/// Friction use above which a real robot would slip.
pub const SLIP_THRESHOLD: f64 = 1.0;

/// The largest |x_i| (NaN samples skipped; 0 for none) and the time t_i it happened (NaN for none).
fn peak(x: &[f64], t: &[f64]) -> (f64, f64) {
    x.iter().zip(t).fold((0.0, f64::NAN), |(m, tm), (v, &ti)| {
        if !v.is_nan() && v.abs() > m {
            (v.abs(), ti)
        } else {
            (m, tm)
        }
    })
}

/// The metrics every run has.
pub fn common_metrics(r: &Record) -> CommonMetrics {
    let delta = DELTA_E.series(r);
    let sat = r.saturated.iter().filter(|&&s| s).count();
    let (max_delta, t_delta) = peak(&delta, &r.t);
    let (max_r, t_r) = peak(&r.e_r, &r.t);
    let (max_l, t_l) = peak(&r.e_l, &r.t);
    let (max_v, t_v) = if max_l > max_r {
        (max_l, t_l)
    } else {
        (max_r, t_r)
    };
    let (max_fu, t_fu) = peak(&r.friction_use, &r.t);
    CommonMetrics {
        max_abs_delta_voltage: max_delta,
        t_max_abs_delta_voltage: t_delta,
        max_abs_voltage: max_v,
        t_max_abs_voltage: t_v,
        max_friction_use: max_fu,
        t_max_friction_use: t_fu,
        saturated_fraction: if r.is_empty() {
            0.0
        } else {
            sat as f64 / r.len() as f64
        },
        max_lateral_slip: peak(&r.lateral_slip, &r.t).0,
        max_wheel_slip: peak(&r.wheel_slip_r, &r.t)
            .0
            .max(peak(&r.wheel_slip_l, &r.t).0),
        sliding_fraction: if r.is_empty() {
            0.0
        } else {
            r.sliding.iter().filter(|&&s| s).count() as f64 / r.len() as f64
        },
        duration_s: r.t.last().copied().unwrap_or(0.0),
        min_supply_voltage: (!r.supply_voltage.is_empty()).then(|| {
            r.supply_voltage
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min)
        }),
        charge_used_ah: r.charge_used_ah.last().copied(),
    }
}

/// Tracking metrics; `omega_r_max` is the largest reference yaw rate, rad/s.
pub fn tracking_metrics(r: &Record, omega_r_max: f64) -> TrackingMetrics {
    let col = |c: Column| c.series(r);
    let (xe, ye, te) = (col(X_E), col(Y_E), col(THETA_E));
    let rms = if ye.is_empty() {
        0.0
    } else {
        (ye.iter().map(|v| v * v).sum::<f64>() / ye.len() as f64).sqrt()
    };
    let (max_omega, t_omega) = peak(&r.omega, &r.t);
    let omega_overshoot = if omega_r_max > 0.0 {
        ((max_omega - omega_r_max) / omega_r_max * 100.0).max(0.0)
    } else {
        0.0
    };
    let (max_x, t_x) = peak(&xe, &r.t);
    let (max_y, t_y) = peak(&ye, &r.t);
    let (max_h, t_h) = peak(&te, &r.t);
    TrackingMetrics {
        common: common_metrics(r),
        max_abs_x_error: max_x,
        t_max_abs_x_error: t_x,
        max_abs_y_error: max_y,
        t_max_abs_y_error: t_y,
        max_abs_heading_error: max_h,
        t_max_abs_heading_error: t_h,
        rms_y_error: rms,
        omega_overshoot,
        t_max_abs_omega: t_omega,
    }
}

/// Racing metrics: laps and violations from the record on `track`, the QP failures the MPC
/// counted (`stats`), and the step wall times `step_ms` (ms) an observer collected.
pub fn racing_metrics(
    r: &Record,
    track: &Track,
    robot: &Robot,
    stats: &MpcStats,
    step_ms: &[f64],
) -> RacingMetrics {
    let fp = Footprint::of(robot);
    let rep = analyse_run(track, &fp, &r.t, &r.x, &r.y, &r.theta);
    let wall_collisions = r
        .events
        .iter()
        .filter(|e| matches!(e, PlantEvent::Collision { .. }))
        .count();
    let mut ticks: Vec<f64> = step_ms.iter().copied().filter(|v| v.is_finite()).collect();
    ticks.sort_by(f64::total_cmp);
    let q = |f: f64| -> f64 {
        if ticks.is_empty() {
            f64::NAN
        } else {
            ticks[((ticks.len() - 1) as f64 * f).round() as usize]
        }
    };
    RacingMetrics {
        common: common_metrics(r),
        lap_time_s: rep.lap_times.first().copied().unwrap_or(f64::NAN),
        laps_completed: rep.lap_times.len(),
        // A wall contact is a violation too (the chassis is at the border, within the contact
        // distance): each counts as one violating sample.
        track_violations: rep.violations.violating + wall_collisions,
        max_violation_m: rep.violations.max_depth,
        qp_failures: stats.qp_failures,
        mpc_reinitializations: stats.reinitializations,
        mpc_reinit_solves: stats.reinit_solves,
        mpc_inset_crossings: stats.inset_crossings,
        wall_collisions,
        mpc_step_ms_median: q(0.5),
        mpc_step_ms_p99: q(0.99),
        mpc_step_ms_max: q(1.0),
        reference_lap_s: f64::NAN,
        lower_bound_s: f64::NAN,
        gap_to_reference: f64::NAN,
        ratio_to_bound: f64::NAN,
    }
}
