//! Evaluating a run: the typed metrics of its record, and its outcome flags.

use super::metrics::{CommonMetrics, RacingMetrics, TrackingMetrics};
use crate::plant::PlantEvent;
use crate::robot::Robot;
use crate::sim::Record;
use crate::track::{analyse_run, Footprint, Track};

/// Friction use above which a real robot would slip.
pub const SLIP_THRESHOLD: f64 = 1.0;

fn max_abs(x: &[f64]) -> f64 {
    x.iter()
        .fold(0.0, |m: f64, v| if v.is_nan() { m } else { m.max(v.abs()) })
}

/// The metrics every run has.
pub fn common_metrics(r: &Record) -> CommonMetrics {
    let delta: Vec<f64> = r.e_r.iter().zip(&r.e_l).map(|(a, b)| a - b).collect();
    let sat = r.saturated.iter().filter(|&&s| s).count();
    CommonMetrics {
        max_abs_delta_voltage: max_abs(&delta),
        max_abs_voltage: max_abs(&r.e_r).max(max_abs(&r.e_l)),
        max_friction_use: max_abs(&r.friction_use),
        saturated_fraction: if r.is_empty() {
            0.0
        } else {
            sat as f64 / r.len() as f64
        },
        duration_s: r.t.last().copied().unwrap_or(0.0),
    }
}

/// Tracking metrics; `omega_r_max` is the largest reference yaw rate, rad/s.
pub fn tracking_metrics(r: &Record, omega_r_max: f64) -> TrackingMetrics {
    let col = |n: &str| r.extra(n).unwrap_or(&[]);
    let ye = col("y_e");
    let rms = if ye.is_empty() {
        0.0
    } else {
        (ye.iter().map(|v| v * v).sum::<f64>() / ye.len() as f64).sqrt()
    };
    let omega_overshoot = if omega_r_max > 0.0 {
        ((max_abs(&r.omega) - omega_r_max) / omega_r_max * 100.0).max(0.0)
    } else {
        0.0
    };
    TrackingMetrics {
        common: common_metrics(r),
        max_abs_x_error: max_abs(col("x_e")),
        max_abs_y_error: max_abs(ye),
        max_abs_heading_error: max_abs(col("theta_e")),
        rms_y_error: rms,
        omega_overshoot,
    }
}

/// Racing metrics: laps and violations from the record on `track`, the QP failures the MPC
/// counted, and the step wall times `step_ms` (ms) an observer collected.
pub fn racing_metrics(
    r: &Record,
    track: &Track,
    robot: &Robot,
    qp_failures: usize,
    step_ms: &[f64],
) -> RacingMetrics {
    let fp = Footprint {
        length: robot.chassis_length,
        width: robot.chassis_width,
    };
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
        track_violations: rep.violations.violating,
        max_violation_m: rep.violations.max_depth,
        qp_failures,
        wall_collisions,
        mpc_step_ms_median: q(0.5),
        mpc_step_ms_p99: q(0.99),
        mpc_step_ms_max: q(1.0),
    }
}
