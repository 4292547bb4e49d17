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
            check_sequence_ranges(sequence, robots, inner_rate, at)?;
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
            check_laps_fit(&track, *laps, *max_time, cfg.v_max, at)?;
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

/// The plausible ranges of a command sequence: durations, speeds and yaw rates, a chirp's
/// amplitude and frequencies (rising, below the inner loop's Nyquist rate), and every command
/// within each robot's reach (both wheels at most the robot's top wheel speed).
fn check_sequence_ranges(
    sequence: &[CommandPiece],
    robots: &[(RobotCase, Robot)],
    inner_rate: f64,
    at: &Locator,
) -> Result<(), SceneError> {
    use super::ranges::{
        wheel_reach, CHIRP_AMPLITUDE, CHIRP_FREQUENCY, PIECE_DURATION, SPEED, WHEEL_SPEED, YAW_RATE,
    };
    let short = crate::robot::short;
    for (i, p) in sequence.iter().enumerate() {
        let item = |f: &str, why: String| at.item_err("sequence", i, f, why);
        PIECE_DURATION
            .check(p.duration())
            .map_err(|w| item("duration", w))?;
        let (v_c, omega_c, swing) = match *p {
            CommandPiece::Hold { v_c, omega_c, .. } => (v_c, omega_c, 0.0),
            CommandPiece::Sweep {
                v_c,
                omega_c,
                amplitude,
                f0_hz,
                f1_hz,
                ..
            } => {
                CHIRP_AMPLITUDE
                    .check(amplitude)
                    .map_err(|w| item("amplitude", w))?;
                CHIRP_FREQUENCY.check(f0_hz).map_err(|w| item("f0_hz", w))?;
                CHIRP_FREQUENCY.check(f1_hz).map_err(|w| item("f1_hz", w))?;
                if f0_hz > f1_hz {
                    return Err(item(
                        "f0_hz",
                        format!(
                            "a chirp rises: f0_hz = {} Hz must not exceed f1_hz = {} Hz",
                            short(f0_hz),
                            short(f1_hz)
                        ),
                    ));
                }
                let nyquist = 0.5 * inner_rate;
                if f1_hz >= nyquist {
                    return Err(item(
                        "f1_hz",
                        format!(
                            "must be below the inner loop's Nyquist rate {} Hz (half its {} Hz, else the loop \
                             samples an alias), got {} Hz",
                            short(nyquist),
                            short(inner_rate),
                            short(f1_hz)
                        ),
                    ));
                }
                (v_c, omega_c, amplitude.abs())
            }
        };
        SPEED.check(v_c).map_err(|w| item("v_c", w))?;
        YAW_RATE.check(omega_c).map_err(|w| item("omega_c", w))?;
        YAW_RATE
            .check(omega_c.abs() + swing)
            .map_err(|w| item("amplitude", format!("|omega_c| + amplitude {w}")))?;
        for (case, robot) in robots {
            let ask = v_c.abs() + (omega_c.abs() + swing) * 0.5 * robot.wheel_separation;
            let reach = wheel_reach(robot);
            if ask > reach && !super::ranges::let_through(&WHEEL_SPEED, ask) {
                return Err(item(
                    "v_c",
                    format!(
                        "asks the outer wheel of robot `{}` for |v_c| + |omega_c| d_w / 2 = {} \
                         m/s, beyond its reach {} m/s ({}); a deliberate study beyond it \
                         passes `--outside-range {}`",
                        case.name,
                        short(ask),
                        short(reach),
                        WHEEL_SPEED.reason,
                        WHEEL_SPEED.name
                    ),
                ));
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
    check_tracking_ranges(rate_hz, gains, at)?;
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
    check_reference_ranges(reference, at)?;
    Ok(SceneTask::Tracking {
        rate_hz,
        gains: resolved,
        reference: reference.clone(),
    })
}

/// The plausible ranges of the tracker: its rate and its design or explicit gains.
fn check_tracking_ranges(
    rate_hz: f64,
    gains: &TrackingGainsSpec,
    at: &Locator,
) -> Result<(), SceneError> {
    use super::ranges::{
        DAMPING_RATIO, NATURAL_FREQUENCY, OUTER_RATE, SPEED, TRACKING_GAIN, YAW_RATE,
    };
    OUTER_RATE
        .check(rate_hz)
        .map_err(|w| at.err("task.rate_hz", w))?;
    let checks: Vec<(&str, f64, &super::ranges::Range)> = match gains {
        TrackingGainsSpec::Design(d) => vec![
            ("zeta_1", d.zeta_1, &DAMPING_RATIO),
            ("omega_n1", d.omega_n1, &NATURAL_FREQUENCY),
            ("zeta_2", d.zeta_2, &DAMPING_RATIO),
            ("omega_n2", d.omega_n2, &NATURAL_FREQUENCY),
            ("v_r", d.v_r, &SPEED),
            ("omega_r", d.omega_r, &YAW_RATE),
        ],
        TrackingGainsSpec::Gains(g) => vec![
            ("k_x", g.k_x, &TRACKING_GAIN),
            ("k_y", g.k_y, &TRACKING_GAIN),
            ("k_theta", g.k_theta, &TRACKING_GAIN),
        ],
    };
    for (f, v, r) in checks {
        r.check(v).map_err(|w| at.err(&format!("gains.{f}"), w))?;
    }
    if let TrackingGainsSpec::Design(d) = gains {
        let g = d.gains();
        for (f, v) in [("k_x", g.k_x), ("k_y", g.k_y), ("k_theta", g.k_theta)] {
            TRACKING_GAIN
                .check(v)
                .map_err(|w| at.err("gains", format!("the designed {f} {w}")))?;
        }
    }
    Ok(())
}

/// The plausible ranges of a reference: its speed and its segments' lengths and angles.
fn check_reference_ranges(reference: &Reference, at: &Locator) -> Result<(), SceneError> {
    use super::ranges::{REFERENCE_SPEED, SEGMENT_ANGLE, SEGMENT_LENGTH};
    use crate::reference::Segment;
    REFERENCE_SPEED
        .check(reference.speed)
        .map_err(|w| at.err("reference.speed", w))?;
    for (i, seg) in reference.segments.iter().enumerate() {
        let (field, v, r) = match *seg {
            Segment::Line { length } => ("length", length, &SEGMENT_LENGTH),
            Segment::Arc { angle, .. } => ("angle", angle, &SEGMENT_ANGLE),
        };
        r.check(v)
            .map_err(|w| at.item_err("segments", i, field, w))?;
        if let Segment::Arc { .. } = seg {
            SEGMENT_LENGTH.check(seg.length()).map_err(|w| {
                at.item_err("segments", i, "angle", format!("the arc's length {w}"))
            })?;
        }
    }
    Ok(())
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
    use super::ranges::{LAPS, MAX_TIME, TRACK_SCALE};
    if let Some(scale) = scale {
        TRACK_SCALE.check(scale).map_err(|w| at.err("scale", w))?;
    }
    LAPS.check_count(laps as u64)
        .map_err(|w| at.err("laps", w))?;
    MAX_TIME
        .check(max_time)
        .map_err(|w| at.err("max_time", w))?;
    Ok(())
}

/// Refuses laps that could not even begin before `max_time`: a lap is at least
/// [`Track::min_lap_length`](crate::track::Track::min_lap_length) long and is driven at most at
/// v_max, so lap k starts no earlier than (k - 1) times that length over v_max.
fn check_laps_fit(
    track: &crate::track::Track,
    laps: usize,
    max_time: f64,
    v_max: f64,
    at: &Locator,
) -> Result<(), SceneError> {
    let lap = track.min_lap_length();
    let first_start_of_last = (laps.saturating_sub(1)) as f64 * lap / v_max;
    if laps > 1
        && first_start_of_last >= max_time
        && !super::ranges::let_through(&super::ranges::LAPS, laps as f64)
    {
        return Err(at.err(
            "laps",
            format!(
                "{laps} laps of at least {} m at v_max = {} m/s cannot all begin within \
                 max_time = {} s (lap {laps} starts after {} s at the earliest); a deliberate \
                 study beyond it passes `--outside-range {}`",
                crate::robot::short(lap),
                crate::robot::short(v_max),
                crate::robot::short(max_time),
                crate::robot::short(first_start_of_last),
                super::ranges::LAPS.name
            ),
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
    check_mpc_ranges(mpc, at)?;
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

/// The plausible ranges and work budgets of the MPC and of Clarabel.
fn check_mpc_ranges(mpc: &MpcSpec, at: &Locator) -> Result<(), SceneError> {
    use super::ranges::*;
    HORIZON
        .check_count(mpc.horizon as u64)
        .map_err(|w| at.err("horizon", w))?;
    for (f, v, r) in [
        ("mpc.rate_hz", mpc.rate_hz, &OUTER_RATE),
        ("q_rho", mpc.q_rho, &Q_RHO),
        (
            "slack_linear_weight",
            mpc.slack_linear_weight,
            &SLACK_LINEAR_WEIGHT,
        ),
        ("mpc.r", mpc.r, &R_WEIGHT),
        ("trust_region", mpc.trust_region, &TRUST_REGION),
        ("v_max", mpc.v_max, &V_MAX),
        ("solver.tolerance", mpc.solver.tolerance, &SOLVER_TOLERANCE),
    ] {
        r.check(v).map_err(|w| at.err(f, w))?;
    }
    SOLVER_MAX_ITER
        .check_count(u64::from(mpc.solver.max_iter))
        .map_err(|w| at.err("solver.max_iter", w))?;
    SOLVER_EQUILIBRATE
        .check_count(u64::from(mpc.solver.equilibrate_max_iter))
        .map_err(|w| at.err("solver.equilibrate_max_iter", w))?;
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
