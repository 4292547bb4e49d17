//! Refusing, at load, runs too large to record or too short to mean anything.
//!
//! The simulation records one sample per inner-loop step, so a run of `T` seconds at the inner
//! rate `f` records `T f + 1` samples. A sample holds 23 `f64` columns (two of them the
//! battery's), 4 flags and the outer loop's telemetry (one 56-byte value for the shipped
//! controllers): at most 244 bytes, counted as [`BYTES_PER_SAMPLE`] = 256. The default cap [`DEFAULT_MAX_SAMPLES`] = 2e6
//! samples (2 000 s at 1 kHz, about 512 MB, twice that while a `Vec` grows) is 16 times the
//! longest shipped scene (racing, 120 s at 1 kHz); `run --max-samples N` raises it.
//!
//! The plant steps `plant.substeps` times per sample, so the run's plant steps, samples times
//! substeps, are capped at [`PLANT_STEPS_PER_SAMPLE_CAP`] times the sample cap.
//!
//! A run shorter than one outer-loop period never gives the outer loop a second tick: it would
//! end "completed" with an empty record, so it is refused.

use super::scene_file::{Locator, Scene, SceneTask};
use super::SceneError;

/// Bytes counted per recorded sample (see the module doc).
pub const BYTES_PER_SAMPLE: f64 = 256.0;
/// Default largest number of recorded samples of one run.
pub const DEFAULT_MAX_SAMPLES: f64 = 2e6;
/// Largest number of plant steps (samples times `plant.substeps`) per admitted sample: the
/// plant steps of one run are capped at this times the sample cap, 2e7 by default. A physics
/// step costs a few microseconds to tens of them, so the default keeps a run to minutes; the
/// longest shipped scene (racing, 120 s at 1 kHz, 1 substep) takes 1.2e5.
pub const PLANT_STEPS_PER_SAMPLE_CAP: f64 = 10.0;

/// Samples the run of `scene` records: duration times inner rate, plus one.
pub fn estimated_samples(scene: &Scene) -> f64 {
    scene.duration() * scene.inner.rate_hz + 1.0
}

/// Checks the run's size against `max_samples` and its length against one outer period.
pub(crate) fn check_run_size(
    scene: &Scene,
    at: &Locator,
    max_samples: f64,
) -> Result<(), SceneError> {
    let field = match scene.task {
        SceneTask::Commands { .. } => "sequence",
        SceneTask::Tracking { .. } => "reference",
        SceneTask::Racing { .. } => "max_time",
    };
    let t = scene.duration();
    let rate = scene.inner.rate_hz;
    let samples = estimated_samples(scene);
    if samples.is_nan() || samples > max_samples {
        return Err(at.err(
            field,
            format!(
                "the run would last {} s at the inner rate {} Hz: {} samples, about {} MB, \
                 beyond the limit of {} samples (raise it with `run --max-samples`)",
                crate::robot::short(t),
                crate::robot::short(rate),
                crate::robot::short(samples),
                crate::robot::short(samples * BYTES_PER_SAMPLE / 1e6),
                crate::robot::short(max_samples)
            ),
        ));
    }
    let steps = samples * scene.plant.substeps as f64;
    let max_steps = PLANT_STEPS_PER_SAMPLE_CAP * max_samples;
    if steps > max_steps {
        return Err(at.err(
            "plant.substeps",
            format!(
                "the run would take {} plant steps ({} samples times {} substeps), beyond the \
                 limit of {} ({PLANT_STEPS_PER_SAMPLE_CAP} times the sample limit; raise it with \
                 `run --max-samples`)",
                crate::robot::short(steps),
                crate::robot::short(samples),
                scene.plant.substeps,
                crate::robot::short(max_steps)
            ),
        ));
    }
    let period = 1.0 / scene.outer_rate_hz();
    if t.is_nan() || t < period {
        return Err(at.err(
            field,
            format!(
                "the run would last {} s, less than one outer-loop period ({} s): it would \
                 record nothing",
                crate::robot::short(t),
                crate::robot::short(period)
            ),
        ));
    }
    Ok(())
}
