//! Errors in track geometry, located by point index where there is one.

use super::build::{MAX_CLOSING_GAP_RATIO, MAX_COLLINEAR_SPREAD};

/// A problem with track geometry, located by point index where there is one.
#[derive(Clone, Debug, PartialEq)]
pub enum TrackError {
    /// Fewer than three distinct points.
    TooFewPoints(usize),
    /// A coordinate or width is not finite.
    NonFinite {
        /// Point index.
        index: usize,
    },
    /// Two consecutive points coincide.
    RepeatedPoint {
        /// Index of the second point.
        index: usize,
    },
    /// The last point is too far from the first for an implied closing segment.
    Open {
        /// Gap, m.
        gap: f64,
        /// Median segment length, m.
        median: f64,
    },
    /// The centre line's points lie on one straight line ([`MAX_COLLINEAR_SPREAD`]): the closed
    /// curve runs out and back along it and encloses nothing.
    Collinear {
        /// Largest distance of a point from the first, m.
        extent: f64,
        /// Largest distance of a point from the line, m.
        spread: f64,
    },
    /// Two non-adjacent segments of a curve cross.
    SelfIntersecting {
        /// `centre line`, `left border` or `right border`.
        curve: &'static str,
        /// First segment (starts at this point index).
        a: usize,
        /// Second segment.
        b: usize,
    },
    /// A border segment runs backwards against its centre-line segment (the track is wider
    /// than twice its radius of curvature there).
    BorderFolds {
        /// `left border` or `right border`.
        curve: &'static str,
        /// Segment index.
        index: usize,
    },
    /// A width is not positive.
    BadWidth {
        /// Point index (0 for a constant width).
        index: usize,
        /// The value.
        value: f64,
    },
    /// The per-point width lists do not match the centre line.
    WidthLength {
        /// Points on the centre line.
        expected: usize,
        /// Entries given.
        got: usize,
    },
    /// The start line is outside [0, S).
    BadStart(f64),
    /// A scale factor is not finite and positive.
    BadScale(f64),
}

impl std::fmt::Display for TrackError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TrackError::TooFewPoints(n) => {
                write!(f, "a track needs at least 3 distinct points, got {n}")
            }
            TrackError::NonFinite { index } => write!(f, "point {index} is not finite"),
            TrackError::RepeatedPoint { index } => {
                write!(f, "point {index} repeats the point before it")
            }
            TrackError::Open { gap, median } => write!(
                f,
                "the track is open: the last point is {gap:.4} m from the first, more than \
                 {MAX_CLOSING_GAP_RATIO} x the median segment ({median:.4} m); close it or \
                 repeat the first point at the end"
            ),
            TrackError::Collinear { extent, spread } => write!(
                f,
                "the centre line's points lie on one line (at most {spread:.4e} m off it over \
                 {extent:.4} m, below {MAX_COLLINEAR_SPREAD:e} of the extent): a closed track \
                 needs points off any one line"
            ),
            TrackError::SelfIntersecting { curve, a, b } => write!(
                f,
                "the {curve} intersects itself: segment {a} crosses segment {b}"
            ),
            TrackError::BorderFolds { curve, index } => write!(
                f,
                "the {curve} folds back at segment {index}: the track is wider than twice its \
                 radius of curvature there"
            ),
            TrackError::BadWidth { index, value } => {
                write!(f, "width at point {index} must be finite and positive, got {value}")
            }
            TrackError::WidthLength { expected, got } => write!(
                f,
                "per-point widths: expected {expected} entries (one per centre-line point), got {got}"
            ),
            TrackError::BadStart(s) => write!(f, "start line s_start = {s} is outside [0, S)"),
            TrackError::BadScale(s) => write!(f, "scale must be finite and positive, got {s}"),
        }
    }
}

impl std::error::Error for TrackError {}
