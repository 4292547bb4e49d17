//! The effects study (`study effects`, `reproduce --effects`) as text, JSON, report tables,
//! the report's description of what it runs, and a figure per plant.

use super::json::finite_or_null;
use super::{Figure, Panel, ReportError, Series, SeriesStyle};
use crate::plant::PlantKind;
use crate::study::effects::{
    DelayRow, EffectsRow, EffectsStudy, Level, DELAY_RANGE, DESIGNS, HORIZON,
};
use std::path::{Path, PathBuf};

/// Full voltage of one lithium-ion cell, V: names the battery pack by its cell count.
const CELL_FULL_V: f64 = 4.2;

/// What the study runs, in one paragraph, from its settings.
pub fn description() -> String {
    let fx = Level::Realistic.effects();
    let ticks = fx
        .encoder_ticks_per_rev
        .map_or("ideal".into(), |n| format!("{n}-tick"));
    let pwm = fx
        .pwm_bits
        .map_or("continuous".into(), |b| format!("{b}-bit"));
    let battery = fx.battery.map_or("no battery".into(), |b| {
        format!(
            "an {:.0}S battery of {} ohm",
            b.voltage_full / CELL_FULL_V,
            b.internal_resistance
        )
    });
    format!(
        "P1 (D-I) and P2 (D-II) with the c.g. at d = -4..+4 cm on the pi/3 tracking scene and the \
         ORCA x5 race (H_p = {HORIZON}, recommended MPC), with the effects off, at a realistic set \
         ({ticks} encoders read to {} tick, {} ms actuation and {} ms compute delay, {pwm} \
         PWM, {battery}) and at twice each effect; then the compute delay, with \
         the other effects realistic, at which each design loses its lap (bisection on [{}, {}] \
         s). docs/effects.md explains each effect.",
        fx.encoder_noise_ticks,
        1000.0 * fx.actuation_delay,
        1000.0 * fx.compute_delay,
        DELAY_RANGE.0,
        DELAY_RANGE.1,
    )
}

/// The table of one plant: each design at each level, then the delay search.
pub fn table_text(study: &EffectsStudy, plant: PlantKind) -> String {
    let mut t = format!(
        "\n== plant: {} (race: H_p = {HORIZON}, recommended MPC) ==\n\
         robot  d_m     effects    max|y_e|_m  tracking   lap_time_s  race\n",
        plant.name()
    );
    for r in study.rows.iter().filter(|r| r.plant == plant) {
        t.push_str(&format!(
            "{:<6} {:+.3} {:<10} {:>10} {:<10} {:>10}  {}\n",
            r.robot,
            r.cg_offset,
            r.level.name(),
            cell(r.max_y_error(), 4),
            r.tracking.label(),
            cell(r.lap_time(), 2),
            crate::study::racing::end_text(&r.race),
        ));
    }
    t.push_str(&format!(
        "compute delay that loses the lap (other effects realistic; searched in [{}, {}] s):\n",
        DELAY_RANGE.0, DELAY_RANGE.1
    ));
    for d in study.delays.iter().filter(|d| d.plant == plant) {
        t.push_str(&format!(
            "{:<6} {:+.3}  {}\n",
            d.robot,
            d.cg_offset,
            delay_text(d)
        ));
    }
    if let Some(best) = most_robust(study, plant) {
        t.push_str(&format!(
            "longest compute delay that still finishes the lap: {} at d = {:+.3} m ({})\n",
            best.robot,
            best.cg_offset,
            delay_text(best)
        ));
    }
    t
}

/// "laps up to 0.120 s, loses it at 0.130 s (off_track)".
fn delay_text(d: &DelayRow) -> String {
    match (d.last_lap_s, d.first_loss_s) {
        (Some(a), Some(b)) => format!(
            "laps up to {a:.3} s, loses it at {b:.3} s ({})",
            d.loss_outcome.as_deref().unwrap_or("?")
        ),
        (Some(a), None) => format!("laps at every delay up to {a:.3} s"),
        (None, Some(b)) => format!(
            "no lap even at {b:.3} s ({})",
            d.loss_outcome.as_deref().unwrap_or("?")
        ),
        (None, None) => "not run".into(),
    }
}

/// The design with the longest compute delay that still laps on `plant` (ties: the first).
fn most_robust(study: &EffectsStudy, plant: PlantKind) -> Option<&DelayRow> {
    study
        .delays
        .iter()
        .filter(|d| d.plant == plant && d.last_lap_s.is_some())
        .fold(None, |best: Option<&DelayRow>, d| match best {
            Some(b) if b.last_lap_s >= d.last_lap_s => Some(b),
            _ => Some(d),
        })
}

/// One run of the study as JSON.
fn row_json(r: &EffectsRow) -> serde_json::Value {
    serde_json::json!({
        "robot": r.robot,
        "cg_offset_m": r.cg_offset,
        "plant": r.plant.name(),
        "effects": r.level.name(),
        "max_abs_y_error_m": finite_or_null(r.max_y_error()),
        "tracking_outcome": r.tracking.label(),
        "lap_time_s": finite_or_null(r.lap_time()),
        "race_outcome": r.race.label(),
    })
}

/// The whole study as JSON: the levels, every run and the delay search.
pub fn summary_json(study: &EffectsStudy) -> serde_json::Value {
    let delays: Vec<serde_json::Value> = study
        .delays
        .iter()
        .map(|d| {
            serde_json::json!({
                "robot": d.robot,
                "cg_offset_m": d.cg_offset,
                "plant": d.plant.name(),
                "last_lap_compute_delay_s": d.last_lap_s,
                "first_loss_compute_delay_s": d.first_loss_s,
                "loss_outcome": d.loss_outcome,
            })
        })
        .collect();
    serde_json::json!({
        "horizon": HORIZON,
        "levels": Level::ALL.iter().map(|l| serde_json::json!({
            "name": l.name(),
            "effects": l.effects().echo(1000.0),
        })).collect::<Vec<_>>(),
        "rows": study.rows.iter().map(row_json).collect::<Vec<_>>(),
        "delay_search": delays,
    })
}

/// max |y_e|, lap time and the losing delay against the c.g. offset, one line per robot and
/// level; returns the files written.
pub fn effects_figure(
    study: &EffectsStudy,
    plant: PlantKind,
    out: &Path,
) -> Result<Vec<PathBuf>, ReportError> {
    // The offsets span -4..+4 cm; a range of +-5 cm gives the axis labels at -5, 0 and +5.
    let span = (-5.0, 5.0);
    let mut y_e = Panel::new(
        "Tracking (pi/3 corners)",
        "c.g. offset d (cm)",
        "max |y_e| (m)",
    )
    .x_range(span.0, span.1);
    let mut lap = Panel::new(
        format!("Race, ORCA x5, H_p = {HORIZON}"),
        "c.g. offset d (cm)",
        "lap time (s); no point: no lap",
    )
    .x_range(span.0, span.1);
    for &(robot, _, _) in &DESIGNS {
        for level in Level::ALL {
            let rows: Vec<&EffectsRow> = study
                .rows
                .iter()
                .filter(|r| r.plant == plant && r.robot == robot && r.level == level)
                .collect();
            let xs: Vec<f64> = rows.iter().map(|r| 100.0 * r.cg_offset).collect();
            let label = format!("{robot}, effects {}", level.name());
            y_e = y_e.series(Series::new(
                label.clone(),
                xs.clone(),
                rows.iter().map(|r| r.max_y_error()).collect::<Vec<_>>(),
                SeriesStyle::LineMarkers,
            ));
            lap = lap.series(Series::new(
                label,
                xs,
                rows.iter().map(|r| r.lap_time()).collect::<Vec<_>>(),
                SeriesStyle::LineMarkers,
            ));
        }
    }
    let mut delay = Panel::new(
        "Compute delay that loses the lap (other effects realistic)",
        "c.g. offset d (cm)",
        "longest delay with a lap (s)",
    )
    .x_range(span.0, span.1);
    for &(robot, _, _) in &DESIGNS {
        let rows: Vec<&DelayRow> = study
            .delays
            .iter()
            .filter(|d| d.plant == plant && d.robot == robot)
            .collect();
        delay = delay.series(Series::new(
            robot,
            rows.iter().map(|d| 100.0 * d.cg_offset).collect::<Vec<_>>(),
            rows.iter()
                .map(|d| d.last_lap_s.unwrap_or(f64::NAN))
                .collect::<Vec<_>>(),
            SeriesStyle::LineMarkers,
        ));
    }
    Figure::grid(
        format!("Real-robot effects on the {} plant", plant.name()),
        vec![y_e, lap, delay],
        3,
    )
    .with_size(1500, 520)
    .save(out, &format!("effects-{}", plant.name()))
}

/// The study as report tables: (header, rows) of the runs of every plant, then of the delay
/// search.
pub fn report_tables(study: &EffectsStudy) -> [(Vec<String>, Vec<Vec<String>>); 2] {
    let runs = study
        .rows
        .iter()
        .map(|r| {
            vec![
                r.plant.name().to_string(),
                r.robot.to_string(),
                cm(r.cg_offset),
                r.level.name().to_string(),
                cell(r.max_y_error(), 4),
                cell(r.lap_time(), 2),
                crate::study::racing::end_text(&r.race),
            ]
        })
        .collect();
    let delays = study
        .delays
        .iter()
        .map(|d| {
            vec![
                d.plant.name().to_string(),
                d.robot.to_string(),
                cm(d.cg_offset),
                delay_text(d),
            ]
        })
        .collect();
    let h = |cols: &[&str]| cols.iter().map(|c| c.to_string()).collect::<Vec<_>>();
    [
        (
            h(&[
                "plant",
                "robot",
                "d (cm)",
                "effects",
                "max |y_e| (m)",
                "lap time (s)",
                "race",
            ]),
            runs,
        ),
        (
            h(&[
                "plant",
                "robot",
                "d (cm)",
                "compute delay that loses the lap",
            ]),
            delays,
        ),
    ]
}

/// A c.g. offset in whole centimetres with its sign ("-4", "0", "+2").
fn cm(d: f64) -> String {
    let c = (100.0 * d).round();
    if c == 0.0 {
        "0".into()
    } else {
        format!("{c:+.0}")
    }
}

/// `x` to `digits` decimals, "-" when it does not exist (no completed run).
fn cell(x: f64, digits: usize) -> String {
    if x.is_finite() {
        format!("{x:.digits$}")
    } else {
        "-".into()
    }
}
