//! A race's lap set against its certified lower bound and the offline reference lap
//! ([`crate::bound`]): `gap_to_reference` = lap / reference - 1, `ratio_to_bound` = lap / bound,
//! written into the race's metrics. The order bound <= reference <= lap is what the bounds
//! promise; a lap below the reference is reported in the run's notes as a defect of the
//! reference (it is then not the optimum), never hidden.

use super::run::RunResult;
use crate::bound::cache::cached_for_race;
use crate::bound::{BoundSettings, LapBounds};
use crate::scene::{Scene, SceneTask};
use std::path::Path;

/// The bounds of robot `case` of race `scene`, through the cache in `dir` (`None` for a scene
/// that is not a race, or when the bounds cannot be computed: the reason is returned instead).
pub fn bounds_for(scene: &Scene, case: usize, dir: &Path) -> Result<Option<LapBounds>, String> {
    let SceneTask::Racing { track, mpc, .. } = &scene.task else {
        return Ok(None);
    };
    let (_, robot) = &scene.robots[case];
    cached_for_race(dir, track, robot, mpc, &BoundSettings::default())
        .map(|(b, _)| Some(b))
        .map_err(|e| e.to_string())
}

/// Attaches the bounds of robot `case` of race `scene` (through the cache in `dir`) to `r` when
/// the run completed a lap, and does nothing otherwise: the gaps compare a lap time with the
/// bounds, so a race that ends before its first lap (a short `max_time`, a crash) has nothing
/// to compare and its `lower_bound_s` and `reference_lap_s` stay null, without spending the
/// bound's SOCPs. Returns why, when the bounds could not be computed.
pub fn attach_if_lapped(
    r: &mut RunResult,
    scene: &Scene,
    case: usize,
    dir: &Path,
) -> Result<(), String> {
    let super::Metrics::Racing(m) = &r.metrics else {
        return Ok(());
    };
    if !m.lap_time_s.is_finite() {
        return Ok(());
    }
    if let Some(b) = bounds_for(scene, case, dir)? {
        attach(r, &b);
    }
    Ok(())
}

/// Writes the lap's gaps to `b` into `r`'s racing metrics (NaN, written as null, without a lap),
/// and a note when the lap beats the reference or the bound.
pub fn attach(r: &mut RunResult, b: &LapBounds) {
    let super::Metrics::Racing(m) = &mut r.metrics else {
        return;
    };
    m.reference_lap_s = b.reference_lap_s;
    m.lower_bound_s = b.lower_bound_s;
    m.gap_to_reference = b.gap_to_reference(m.lap_time_s);
    m.ratio_to_bound = b.ratio_to_bound(m.lap_time_s);
    if m.lap_time_s < b.lower_bound_s {
        r.notes.push(format!(
            "defect: the lap {:.3} s beats the certified lower bound {:.3} s",
            m.lap_time_s, b.lower_bound_s
        ));
    } else if m.lap_time_s < b.reference_lap_s {
        r.notes.push(format!(
            "defect: the lap {:.3} s beats the reference lap {:.3} s, which is then not optimal",
            m.lap_time_s, b.reference_lap_s
        ));
    }
}
