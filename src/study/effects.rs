//! The robustness study of the real-robot effects: for the bundled robots (P1 with D-I, P2 with
//! D-II) with the c.g. moved across the paper's range, the tracking error and the lap time with
//! the effects off, at a realistic set and at twice it, and the outer-loop delay at which each
//! design loses its lap. Every run is an ordinary scene run ([`run_case`]) with the scene's
//! `effects` and the robot's `cg_offset` replaced, in parallel.

use super::run::{run_case, RunResult};
use crate::plant::effects::{BatterySpec, EffectsSpec};
use crate::plant::PlantKind;
use crate::scene::{load_scene, Scene, SceneError, SceneTask};
use rayon::prelude::*;
use std::path::Path;

/// The c.g. offsets d of the study, m: the paper's two robots sit at -0.04 and +0.04.
pub const OFFSETS: [f64; 5] = [-0.04, -0.02, 0.0, 0.02, 0.04];

/// The designs: (label, tracking scene, race scene), relative to the bundled `scenes/` folder.
pub const DESIGNS: [(&str, &str, &str); 2] = [
    ("P1", "tracking/p1-d1-pi3.ron", "racing/p1-d1-orca.ron"),
    ("P2", "tracking/p2-d2-pi3.ron", "racing/p2-d2-orca.ron"),
];

/// The race horizon of the study (the bundled race scenes' own).
pub const HORIZON: usize = 15;

/// The seed of every random draw of the study's runs.
pub const SEED: u64 = 7;

/// The compute delays of the search for the delay that loses the lap: bisection on
/// [`DELAY_RANGE`] to [`DELAY_RESOLUTION`], s.
pub const DELAY_RANGE: (f64, f64) = (0.0, 0.4);

/// The bracket width at which the delay search stops, s.
pub const DELAY_RESOLUTION: f64 = 0.01;

/// How much of the effects a run has.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Level {
    /// Exact sensing, instant exact actuation.
    Off,
    /// A robot as built: 4096-tick encoders read to half a tick, a 4 ms actuation delay, a
    /// 20 ms compute delay, 10-bit PWM, an 8S lithium-ion pack of 0.4 ohm.
    Realistic,
    /// Twice each effect of [`Level::Realistic`]: half the ticks, twice the reading error, twice
    /// both delays, one PWM bit less (twice the voltage step), twice the internal resistance.
    Double,
}

impl Level {
    /// Every level, in order.
    pub const ALL: [Level; 3] = [Level::Off, Level::Realistic, Level::Double];

    /// The name used in tables and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Level::Off => "off",
            Level::Realistic => "realistic",
            Level::Double => "double",
        }
    }

    /// The effects of this level.
    pub fn effects(self) -> EffectsSpec {
        let k = match self {
            Level::Off => return EffectsSpec::default(),
            Level::Realistic => 1.0,
            Level::Double => 2.0,
        };
        EffectsSpec {
            seed: SEED,
            encoder_ticks_per_rev: Some((4096.0 / k) as u64),
            encoder_noise_ticks: 0.5 * k,
            actuation_delay: 0.004 * k,
            compute_delay: 0.02 * k,
            pwm_bits: Some(if k > 1.0 { 9 } else { 10 }),
            battery: Some(BatterySpec {
                // 8S lithium-ion: 4.2 V and 3.5 V a cell. P1 and P2 need about 25 V a motor at
                // 2 m/s, more in corners, so a 6S pack (25.2 V full) would saturate.
                voltage_full: 33.6,
                voltage_empty: 28.0,
                capacity_ah: 2.2,
                internal_resistance: 0.4 * k,
            }),
        }
    }
}

/// One design on one plant at one level.
#[derive(Clone, Debug)]
pub struct EffectsRow {
    /// `P1` or `P2`.
    pub robot: &'static str,
    /// c.g. offset d, m.
    pub cg_offset: f64,
    /// The plant.
    pub plant: PlantKind,
    /// The effects.
    pub level: Level,
    /// The tracking run.
    pub tracking: RunResult,
    /// The race.
    pub race: RunResult,
}

impl EffectsRow {
    /// max |y_e| of the tracking run, m (NaN when it did not complete).
    pub fn max_y_error(&self) -> f64 {
        completed_metric(&self.tracking, |r| {
            r.metrics.tracking().map(|m| m.max_abs_y_error)
        })
    }

    /// The lap time, s (NaN when the race did not complete its lap).
    pub fn lap_time(&self) -> f64 {
        completed_metric(&self.race, |r| r.metrics.racing().map(|m| m.lap_time_s))
    }
}

fn completed_metric(r: &RunResult, get: impl Fn(&RunResult) -> Option<f64>) -> f64 {
    if r.outcome.is_completed() {
        get(r).unwrap_or(f64::NAN)
    } else {
        f64::NAN
    }
}

/// Where a design loses its lap as the compute delay grows (the other effects realistic).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DelayRow {
    /// `P1` or `P2`.
    pub robot: &'static str,
    /// c.g. offset d, m.
    pub cg_offset: f64,
    /// The plant.
    pub plant: PlantKind,
    /// The longest compute delay tried that still finished the lap, s (`None`: not even the
    /// shortest).
    pub last_lap_s: Option<f64>,
    /// The shortest compute delay tried that lost it, s (`None`: none up to the range's end).
    pub first_loss_s: Option<f64>,
    /// How the first losing race ended.
    pub loss_outcome: Option<String>,
}

/// The runs of a study on `plants`: every design, offset, plant and level, and one delay
/// search for each design, offset and plant (for a progress count).
pub fn run_count(plants: &[PlantKind]) -> usize {
    DESIGNS.len() * OFFSETS.len() * plants.len() * (Level::ALL.len() + 1)
}

/// The whole study.
#[derive(Clone, Debug)]
pub struct EffectsStudy {
    /// Every design, plant and level.
    pub rows: Vec<EffectsRow>,
    /// The delay search of every design and plant.
    pub delays: Vec<DelayRow>,
}

/// `scene` with robot 0's c.g. at `d`, the given effects and, for a race, the study's horizon.
fn variant(scene: &Scene, d: f64, effects: EffectsSpec) -> Scene {
    let mut s = scene.clone();
    s.robots[0].1.cg_offset = d;
    s.robots[0].0.cg_offset = Some(d);
    s.effects = effects;
    if let SceneTask::Racing { mpc, .. } = &mut s.task {
        mpc.horizon = HORIZON;
    }
    s
}

/// Runs the study on the bundled scenes under `scenes` (the folder holding `tracking/` and
/// `racing/`) on every plant of `plants`; `on_done` is called after each run.
pub fn run_effects_study(
    scenes: &Path,
    plants: &[PlantKind],
    on_done: impl Fn() + Sync,
) -> Result<EffectsStudy, SceneError> {
    let mut bases = Vec::new();
    for &(robot, tracking, race) in &DESIGNS {
        bases.push((
            robot,
            load_scene(&scenes.join(tracking))?,
            load_scene(&scenes.join(race))?,
        ));
    }
    let mut jobs = Vec::new();
    for (robot, tracking, race) in &bases {
        for &d in &OFFSETS {
            for &p in plants {
                for level in Level::ALL {
                    jobs.push((*robot, d, p, level, tracking, race));
                }
            }
        }
    }
    let rows = jobs
        .into_par_iter()
        .map(|(robot, d, plant, level, tracking, race)| {
            let fx = level.effects();
            let t = run_case(&variant(tracking, d, fx), 0, plant, |_| {});
            let r = run_case(&variant(race, d, fx), 0, plant, |_| {});
            on_done();
            EffectsRow {
                robot,
                cg_offset: d,
                plant,
                level,
                tracking: t,
                race: r,
            }
        })
        .collect();
    let mut searches = Vec::new();
    for (robot, _, race) in &bases {
        for &d in &OFFSETS {
            for &p in plants {
                searches.push((*robot, d, p, race));
            }
        }
    }
    let delays = searches
        .into_par_iter()
        .map(|(robot, d, plant, race)| {
            let row = delay_search(robot, d, plant, race);
            on_done();
            row
        })
        .collect();
    Ok(EffectsStudy { rows, delays })
}

/// The race of `race` with robot c.g. `d` on `plant` at the realistic effects with compute
/// delay `delay`: `None` when it finishes its lap, else how it ended.
fn loses_lap(race: &Scene, d: f64, plant: PlantKind, delay: f64) -> Option<String> {
    let fx = EffectsSpec {
        compute_delay: delay,
        ..Level::Realistic.effects()
    };
    let r = run_case(&variant(race, d, fx), 0, plant, |_| {});
    (!r.outcome.is_completed()).then(|| r.label())
}

/// Bisection for the compute delay at which the race loses its lap, on whole inner steps,
/// assuming one loss threshold in [`DELAY_RANGE`].
fn delay_search(robot: &'static str, d: f64, plant: PlantKind, race: &Scene) -> DelayRow {
    let step = 1.0 / race.inner.rate_hz;
    let on_clock = |t: f64| (t / step).round() * step;
    let (mut lo, mut hi) = DELAY_RANGE;
    let mut row = DelayRow {
        robot,
        cg_offset: d,
        plant,
        last_lap_s: None,
        first_loss_s: None,
        loss_outcome: None,
    };
    if let Some(why) = loses_lap(race, d, plant, lo) {
        row.first_loss_s = Some(lo);
        row.loss_outcome = Some(why);
        return row;
    }
    row.last_lap_s = Some(lo);
    match loses_lap(race, d, plant, hi) {
        None => {
            row.last_lap_s = Some(hi);
            return row;
        }
        Some(why) => row.loss_outcome = Some(why),
    }
    // Not `numeric::bisect`: each midpoint is rounded onto the inner-step clock (a rounding
    // back onto an end stops the search) and the losing probe's outcome is kept.
    while hi - lo > DELAY_RESOLUTION {
        let mid = on_clock(0.5 * (lo + hi));
        if mid <= lo || mid >= hi {
            break;
        }
        match loses_lap(race, d, plant, mid) {
            None => lo = mid,
            Some(why) => {
                hi = mid;
                row.loss_outcome = Some(why);
            }
        }
    }
    row.last_lap_s = Some(lo);
    row.first_loss_s = Some(hi);
    row
}
