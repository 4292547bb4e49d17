//! Validating a scene's task and resolving it into a [`SceneTask`]: the command sequence, the
//! tracker's gains and reference, or the race's track and MPC settings.

use super::error::{locate_field, outer_position, SceneError};
use super::scene_file::{Locator, SceneTask};
use super::schema::{CommandPiece, MpcSpec, SceneSpec, Task, TrackingGainsSpec};
use crate::reference::Reference;
use crate::robot::Robot;
use crate::scene::RobotCase;
use std::path::Path;

/// The scene's task, validated and resolved.
pub(crate) fn validate_task(
    spec: &SceneSpec,
    robots: &[(RobotCase, Robot)],
    at: &Locator,
) -> Result<SceneTask, SceneError> {
    let inner_rate = spec.inner.rate_hz;
    match &spec.task {
        Task::Commands { sequence } => {
            check_sequence(sequence, at)?;
            Ok(SceneTask::Commands {
                sequence: sequence.clone(),
            })
        }
        Task::Tracking {
            rate_hz,
            gains,
            reference,
        } => tracking(*rate_hz, gains, reference, inner_rate, at),
        Task::Racing {
            track,
            scale,
            laps,
            max_time,
            mpc,
            track_limits,
        } => {
            check_race(*scale, *laps, *max_time, at)?;
            check_mpc(mpc, inner_rate, at)?;
            let cfg = mpc.to_config(*laps);
            let track = load_race_track(track, *scale, robots, &cfg.border_inset, at)?;
            Ok(SceneTask::Racing {
                track: Box::new(track),
                mpc: cfg,
                max_time: *max_time,
                track_limits: *track_limits,
            })
        }
    }
}

fn check_sequence(sequence: &[CommandPiece], at: &Locator) -> Result<(), SceneError> {
    if sequence.is_empty() {
        return Err(at.err("sequence", "the command sequence is empty".into()));
    }
    let must = |i: usize, f: &str, v: f64, positive: bool| -> Result<(), SceneError> {
        if !v.is_finite() || (positive && v <= 0.0) {
            let what = if positive {
                "finite and positive"
            } else {
                "finite"
            };
            return Err(at.item_err("sequence", i, f, format!("must be {what}, got {v}")));
        }
        Ok(())
    };
    for (i, p) in sequence.iter().enumerate() {
        must(i, "duration", p.duration(), true)?;
        match *p {
            CommandPiece::Hold { v_c, omega_c, .. } => {
                must(i, "v_c", v_c, false)?;
                must(i, "omega_c", omega_c, false)?;
            }
            CommandPiece::Sweep {
                v_c,
                omega_c,
                amplitude,
                f0_hz,
                f1_hz,
                ..
            } => {
                must(i, "f0_hz", f0_hz, true)?;
                must(i, "f1_hz", f1_hz, true)?;
                must(i, "v_c", v_c, false)?;
                must(i, "omega_c", omega_c, false)?;
                must(i, "amplitude", amplitude, false)?;
            }
        }
    }
    Ok(())
}

fn tracking(
    rate_hz: f64,
    gains: &TrackingGainsSpec,
    reference: &Reference,
    inner_rate: f64,
    at: &Locator,
) -> Result<SceneTask, SceneError> {
    if !rate_hz.is_finite() || rate_hz <= 0.0 || rate_hz > inner_rate {
        return Err(at.err(
            "task.rate_hz",
            format!(
                "the outer-loop rate must be positive and at most the inner rate \
                 {inner_rate} Hz, got {rate_hz}"
            ),
        ));
    }
    let problems = match gains {
        TrackingGainsSpec::Design(d) => d.validate(),
        TrackingGainsSpec::Gains(g) => g.validate(),
    };
    if let Some((f, why)) = problems.into_iter().next() {
        return Err(at.err(&format!("gains.{f}"), why));
    }
    let resolved = match gains {
        TrackingGainsSpec::Design(d) => {
            let g = d.gains();
            if let Some((f, why)) = g.validate().into_iter().next() {
                return Err(at.err("gains", format!("the designed {f} {why}")));
            }
            g
        }
        TrackingGainsSpec::Gains(g) => *g,
    };
    if let Some(bad) = reference.validate().into_iter().next() {
        return Err(match bad.segment {
            Some(i) => at.item_err("segments", i, bad.field, bad.reason),
            None => at.err(&format!("reference.{}", bad.field), bad.reason),
        });
    }
    Ok(SceneTask::Tracking {
        rate_hz,
        gains: resolved,
        reference: reference.clone(),
    })
}

fn check_race(
    scale: Option<f64>,
    laps: usize,
    max_time: f64,
    at: &Locator,
) -> Result<(), SceneError> {
    if let Some(scale) = scale.filter(|s| !s.is_finite() || *s <= 0.0) {
        return Err(at.err("scale", format!("must be finite and positive, got {scale}")));
    }
    if laps == 0 || laps > 1000 {
        return Err(at.err("laps", format!("must be between 1 and 1000, got {laps}")));
    }
    if !max_time.is_finite() || max_time <= 0.0 {
        return Err(at.err(
            "max_time",
            format!("must be finite and positive, got {max_time}"),
        ));
    }
    Ok(())
}

fn check_mpc(mpc: &MpcSpec, inner_rate: f64, at: &Locator) -> Result<(), SceneError> {
    if mpc.horizon == 0 || mpc.horizon > super::schema::MAX_HORIZON {
        return Err(at.err(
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
            return Err(at.err(f, format!("must be finite and positive, got {v}")));
        }
    }
    if let Err(e) = mpc.config(1) {
        return Err(at.err(e.field, e.why));
    }
    if mpc.rate_hz > inner_rate {
        return Err(at.err(
            "mpc.rate_hz",
            format!(
                "must not exceed the inner rate {inner_rate} Hz, got {}",
                mpc.rate_hz
            ),
        ));
    }
    Ok(())
}

fn load_race_track(
    file: &str,
    scale: Option<f64>,
    robots: &[(RobotCase, Robot)],
    inset: &crate::control::mpc::BorderInset,
    at: &Locator,
) -> Result<crate::track::Track, SceneError> {
    let dir = at.path.parent().unwrap_or(Path::new("."));
    let t = super::track_file::load_track_scaled(&dir.join(file), scale).map_err(|mut e| {
        if e.line == 0 && e.field.as_deref() == Some("scale") {
            // The scene's own factor is at fault: point at it.
            e = at.err("scale", e.message.clone());
        } else if e.line == 0 {
            let pos = locate_field(at.src, "track").unwrap_or_else(|| outer_position(at.src));
            e = SceneError::at(at.path, pos, Some("track".into()), e.to_string());
        }
        e
    })?;
    for (case, robot) in robots {
        let fp = crate::track::Footprint::of(robot);
        if let Err(mut why) = crate::track::check_fits(&t, fp.width, inset.metres(&fp)) {
            // Say it in the scene's terms: its factor (or the file's intended one it fell back
            // to), which scales the width in proportion.
            why.scale = scale.unwrap_or(t.intended_scale());
            // The fix is the scale (or a narrower robot): point at the scale.
            let pos = locate_field(at.src, "scale")
                .or_else(|| locate_field(at.src, "track"))
                .unwrap_or_else(|| outer_position(at.src));
            return Err(SceneError::at(
                at.path,
                pos,
                Some("scale".into()),
                format!("{why} (robot `{}`)", case.name),
            ));
        }
    }
    Ok(t)
}
