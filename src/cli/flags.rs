//! Validation of the numeric flags shared by `analyze`, `inner` and `tune`: the operating point
//! (its plant must pass [`crate::model::check_plant`]) and the PI gains with their bounds. Bad
//! values are input errors (exit 2) naming the flag.

use super::CliError;
use crate::control::PiGains;
use crate::robot::Robot;
use std::path::Path;

/// Refuses an operating point whose plant fails [`crate::model::check_plant`] (exit 2), naming
/// `--v`, `--omega`, both, or the robot file (with `--cg-offset` if given) as the cause.
pub fn operating_point_error(
    file: &Path,
    robot: &Robot,
    v: f64,
    omega: f64,
    need_dc_gain: bool,
) -> Result<(), CliError> {
    use crate::model::Blame;
    match crate::model::check_operating_point(robot, v, omega, need_dc_gain) {
        Ok(()) => Ok(()),
        Err((blame, reason)) => {
            let who = match blame {
                Blame::Robot => format!("{} (d = {} m)", file.display(), robot.cg_offset),
                Blame::Speed => format!("--v {}", crate::robot::short(v)),
                Blame::YawRate => format!("--omega {}", crate::robot::short(omega)),
                Blame::Both => format!(
                    "--v {} with --omega {}",
                    crate::robot::short(v),
                    crate::robot::short(omega)
                ),
            };
            Err(CliError::Input(format!(
                "{who}: the plant of eq. (3) at this operating point is refused: {reason}"
            )))
        }
    }
}

/// Checks `--v` and `--omega` against the plausible speed and yaw rate of
/// [`crate::scene::ranges`] (exit 2 naming the flag).
pub fn operating_point_ranges(v: f64, omega: f64) -> Result<(), CliError> {
    use crate::scene::ranges::{SPEED, YAW_RATE};
    SPEED
        .check(v)
        .map_err(|why| CliError::Input(format!("--v: the operating speed {why}")))?;
    YAW_RATE
        .check(omega)
        .map_err(|why| CliError::Input(format!("--omega: the operating yaw rate {why}")))
}

/// Largest admitted PI gain or zero (g1, z1, g2, z2): the gains multiply B_p's entries (at most
/// 1e12) in the closed loop; the paper's gains are 3.5 to 16.5, so 1e6 is five decades beyond
/// (the top of [`crate::scene::ranges::PI_GAIN`]).
pub const MAX_GAIN: f64 = crate::scene::ranges::PI_GAIN.high;

/// Checks gains (finite, positive, including the roll-off) for the CLI.
///
/// Every gain must be finite and positive ([`PiGains::validate`]'s rule, with shortened numbers
/// in the message); this also bounds g1, z1, g2, z2 by [`MAX_GAIN`] and the roll-off pole by
/// [`crate::model::conditioning::MAX_RATE`] (a faster pole than any admitted plant mode).
pub fn check_gains(gains: &PiGains, what: &str) -> Result<(), CliError> {
    let max_rate = crate::model::conditioning::MAX_RATE;
    for (field, v, max) in [
        ("g1", gains.g1, MAX_GAIN),
        ("z1", gains.z1, MAX_GAIN),
        ("g2", gains.g2, MAX_GAIN),
        ("z2", gains.z2, MAX_GAIN),
        ("rolloff", gains.rolloff, max_rate),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(CliError::Input(format!(
                "{what}: {field} must be finite and positive, got {}",
                crate::robot::short(v)
            )));
        }
        if v > max {
            return Err(CliError::Input(format!(
                "{what}: {field} = {} exceeds the limit {max:e}",
                crate::robot::short(v)
            )));
        }
        if field != "rolloff" {
            crate::scene::ranges::PI_GAIN
                .check(v)
                .map_err(|why| CliError::Input(format!("{what}: {field} {why}")))?;
        }
    }
    Ok(())
}

/// User text for a message: at most 32 characters, the rest replaced by `...` (so a pasted
/// 300-digit number or a 5 000-character string does not flood the message).
pub fn clip(text: &str) -> String {
    const MAX: usize = 32;
    if text.chars().count() <= MAX {
        text.to_string()
    } else {
        let head: String = text.chars().take(MAX).collect();
        format!("{head}...")
    }
}
