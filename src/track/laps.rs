//! Progress, laps and track violations.
//!
//! - Progress is the arc length of the projection, unwrapped across the lap seam (steps between
//!   samples are wrapped into [-S/2, S/2)).
//! - Laps: the distance travelled past the start line is d(t) = (unwrapped progress) - s_start,
//!   with d(0) wrapped into [-S/2, S/2). The lap clock starts when d first reaches 0 (at t = 0
//!   for a start on or just past the line) and lap k completes when d reaches k S; the crossing
//!   time is interpolated linearly between the two samples around it.
//! - Violations: see [`super::violations`]; [`analyse_run`] counts them with
//!   [`super::track_violations`].

use super::{track_violations, Footprint, Projection, Track, ViolationStats};
use nalgebra::Vector2;

/// Follows the projected arc length of a moving point and unwraps it.
#[derive(Clone, Debug, PartialEq)]
pub struct ProgressTracker {
    hint: Option<usize>,
    last_s: f64,
    unwrapped: f64,
    started: bool,
}

impl Default for ProgressTracker {
    fn default() -> Self {
        Self::new()
    }
}

impl ProgressTracker {
    /// A tracker with no history.
    pub fn new() -> ProgressTracker {
        ProgressTracker {
            hint: None,
            last_s: 0.0,
            unwrapped: 0.0,
            started: false,
        }
    }

    /// Projects `p` (windowed around the last projection) and returns the unwrapped progress.
    pub fn update(&mut self, track: &Track, p: &Vector2<f64>) -> (f64, Projection) {
        let pr = track.project(p, self.hint);
        self.hint = Some(pr.segment);
        if self.started {
            self.unwrapped += track.ds(pr.s, self.last_s);
        } else {
            self.unwrapped = pr.s;
            self.started = true;
        }
        self.last_s = pr.s;
        (self.unwrapped, pr)
    }

    /// The last unwrapped progress, m.
    pub fn progress(&self) -> f64 {
        self.unwrapped
    }

    /// The last segment index (a hint for other searches).
    pub fn hint(&self) -> Option<usize> {
        self.hint
    }
}

/// Counts laps from a sequence of (time, position) samples.
#[derive(Clone, Debug, PartialEq)]
pub struct LapCounter {
    progress: ProgressTracker,
    /// d at the previous sample.
    last_d: Option<(f64, f64)>,
    /// Distance from the start line at the first sample.
    d0: f64,
    clock_start: Option<f64>,
    crossings: Vec<f64>,
}

impl Default for LapCounter {
    fn default() -> Self {
        Self::new()
    }
}

impl LapCounter {
    /// A counter with no samples.
    pub fn new() -> LapCounter {
        LapCounter {
            progress: ProgressTracker::new(),
            last_d: None,
            d0: 0.0,
            clock_start: None,
            crossings: Vec::new(),
        }
    }

    /// Feeds one sample; returns the lap time when this sample completes a lap.
    pub fn update(&mut self, track: &Track, t: f64, p: &Vector2<f64>) -> Option<f64> {
        let (u, _) = self.progress.update(track, p);
        let d = match self.last_d {
            None => {
                self.d0 = track.ds(u, track.s_start()) - u;
                let d = u + self.d0;
                if d >= 0.0 && d < 0.25 * track.length() {
                    self.clock_start = Some(t);
                }
                self.last_d = Some((t, d));
                return None;
            }
            Some(_) => u + self.d0,
        };
        let (t_prev, d_prev) = self.last_d.unwrap_or((t, d));
        self.last_d = Some((t, d));
        let cross_time = |level: f64| {
            if d == d_prev {
                t
            } else {
                t_prev + (t - t_prev) * (level - d_prev) / (d - d_prev)
            }
        };
        if self.clock_start.is_none() {
            if d_prev < 0.0 && d >= 0.0 {
                self.clock_start = Some(cross_time(0.0));
            }
            return None;
        }
        let next = (self.crossings.len() + 1) as f64 * track.length();
        if d_prev < next && d >= next {
            let tc = cross_time(next);
            let prev = self.crossings.last().copied().or(self.clock_start)?;
            self.crossings.push(tc);
            return Some(tc - prev);
        }
        None
    }

    /// Completed laps.
    pub fn laps(&self) -> usize {
        self.crossings.len()
    }

    /// Times of the completed laps, s.
    pub fn lap_times(&self) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.crossings.len());
        let mut prev = match self.clock_start {
            Some(t) => t,
            None => return out,
        };
        for &c in &self.crossings {
            out.push(c - prev);
            prev = c;
        }
        out
    }

    /// Unwrapped progress, m.
    pub fn progress(&self) -> f64 {
        self.progress.progress()
    }

    /// Distance travelled past the start line (the d of the module documentation), m.
    pub fn distance_past_start(&self) -> f64 {
        self.last_d.map_or(0.0, |(_, d)| d)
    }
}

/// Laps and violations of a recorded run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LapReport {
    /// Completed lap times, s.
    pub lap_times: Vec<f64>,
    /// Footprint violations over every sample.
    pub violations: ViolationStats,
    /// Final unwrapped progress, m.
    pub progress: f64,
}

/// Analyses a recorded trajectory (e.g. `sim::Record`'s t, x, y, theta): laps from the axle
/// centre's progress, violations by [`track_violations`] (the one definition).
pub fn analyse_run(
    track: &Track,
    footprint: &Footprint,
    t: &[f64],
    x: &[f64],
    y: &[f64],
    theta: &[f64],
) -> LapReport {
    let n = t.len().min(x.len()).min(y.len()).min(theta.len());
    let mut laps = LapCounter::new();
    for k in 0..n {
        laps.update(track, t[k], &Vector2::new(x[k], y[k]));
    }
    LapReport {
        lap_times: laps.lap_times(),
        violations: track_violations(track, footprint, &x[..n], &y[..n], &theta[..n]),
        progress: laps.progress(),
    }
}
