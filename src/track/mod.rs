//! Race tracks (Section IV-B, after Liniger et al. 2015): a closed centre line C(s) sampled at
//! points T_C,i with arc length s_i, unit tangents f_i, normals n_i = [[0,-1],[1,0]] f_i, borders
//! T_L,i = T_C,i + w_L,i n_i and T_R,i = T_C,i - w_R,i n_i (w_L = w_R = w/2 for a constant width),
//! curvature kappa_i, and a start line at arc length `s_start`.
//!
//! Conventions:
//! - The centre line is closed by the implied segment from the last point back to the first. A
//!   file may repeat the first point at the end; the repeat is dropped. A gap between the last
//!   and the first point longer than [`MAX_CLOSING_GAP_RATIO`] times the median segment length
//!   means the track is open, which is an error.
//! - Tangents are central differences of the neighbouring points, normalised; curvature is the
//!   signed Menger curvature of each point and its two neighbours (exact on a sampled circle),
//!   smoothed by a circular moving average over [`CURVATURE_SMOOTHING`] points on each side
//!   (the ORCA data are piecewise, and the raw three-point curvature is noisy at the joins).
//! - The centre line is also a closed parry polyline; projection onto it goes through parry's
//!   point queries (see [`projection`]) and returns the segment, the interpolated arc length,
//!   and the signed lateral offset (positive to the left).
//!
//! Files:
//! - [`geometry`]: the [`Track`] value and its arc-length bookkeeping;
//! - [`build`]: building and validating a track;
//! - [`projection`]: nearest-point projection and distance outside the track;
//! - [`violations`]: the footprint-outside-the-track definition;
//! - [`fit`]: whether a robot fits on a track;
//! - [`hull`]: convex-hull perimeters and the shortest possible lap;
//! - `laps`: progress and lap counting.
//!
//! Files are RON (`scenes/tracks/*.ron`), loaded by [`crate::scene::load_track`] with errors that
//! name the file, line:column and field.

pub mod build;
mod error;
pub mod fit;
pub mod geometry;
pub mod hull;
mod laps;
pub mod projection;
pub mod violations;

pub use build::{
    border_on_wrong_side, first_self_intersection, segments_intersect, widths_from_borders,
    TrackWidth, CURVATURE_SMOOTHING, MAX_CLOSING_GAP_RATIO,
};
pub use error::TrackError;
pub use fit::{check_fits, TooNarrow};
pub use geometry::{left_normal, Track};
pub use hull::hull_perimeter;
pub use laps::{analyse_run, LapCounter, LapReport, ProgressTracker};
pub use projection::{Projection, PROJECTION_WINDOW};
pub use violations::{track_violations, Footprint, ViolationStats};
