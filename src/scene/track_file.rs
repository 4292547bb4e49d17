//! Track files in RON:
//!
//! ```ron
//! // provenance comment
//! Track(
//!     name: "orca",
//!     width: Some(0.37),      // constant width, m (or give `borders` instead)
//!     scale: 1.0,             // optional, default 1: multiplies every length in the file
//!     s_start: 0.0,           // optional, default 0: start line, as arc length in file units
//!     centre: [ (x, y), ... ],// closed centre line, m (closure implied, see the track module)
//!     // borders: Some(Borders(left: [ (x, y), ... ], right: [ ... ])),
//! )
//! ```
//!
//! With `borders`, the half-widths at each centre-line point are its distances to the left and to
//! the right border polylines (closed). The scene's own scale factor multiplies the file's.

use super::error::{line_col, locate_field, SceneError};
use super::load::parse_ron;
use crate::track::{widths_from_borders, Track, TrackError, TrackWidth};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Explicit borders, each a closed polyline.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Borders {
    /// Left border points (to the left of the direction of travel), m.
    pub left: Vec<(f64, f64)>,
    /// Right border points, m.
    pub right: Vec<(f64, f64)>,
}

/// The contents of a track file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Track")]
pub struct TrackFile {
    /// Name of the track.
    pub name: String,
    /// Constant width, m.
    #[serde(default)]
    pub width: Option<f64>,
    /// Explicit borders (when `width` is not given).
    #[serde(default)]
    pub borders: Option<Borders>,
    /// Scale applied to every length in the file (a unit conversion; default 1).
    #[serde(default = "one")]
    pub scale: f64,
    /// The factor a racing scene applies on top of `scale` when it names none: the size the
    /// track is meant to be driven at (default 1; the bundled 1:43 tracks say 5, which makes
    /// them 1.85 m wide for the 28 x 25 cm robot of the paper).
    #[serde(default = "one")]
    pub intended_scale: f64,
    /// Start line as an arc length along the centre line, in file units.
    #[serde(default)]
    pub s_start: f64,
    /// Centre-line points, m.
    pub centre: Vec<(f64, f64)>,
}

fn one() -> f64 {
    1.0
}

/// Loads a track file and scales it by `scale` (the scene's factor) on top of the file's own.
pub fn load_track(path: &Path, scale: f64) -> Result<Track, SceneError> {
    load_track_scaled(path, Some(scale))
}

/// Loads a track file scaled by the scene's factor, or by the file's `intended_scale` when the
/// scene names none.
pub fn load_track_scaled(path: &Path, scale: Option<f64>) -> Result<Track, SceneError> {
    let source = crate::scene::read_source(path)?;
    parse_track_scaled(path, &source, scale)
}

/// Parses and validates track text (`path` is only used in messages), scaled by `scale`.
pub fn parse_track(path: &Path, source: &str, scale: f64) -> Result<Track, SceneError> {
    parse_track_scaled(path, source, Some(scale))
}

/// [`parse_track`] with the file's `intended_scale` when `scale` is `None`.
pub fn parse_track_scaled(
    path: &Path,
    source: &str,
    scale: Option<f64>,
) -> Result<Track, SceneError> {
    let file: TrackFile = parse_ron(path, source)?;
    let intended = file.intended_scale;
    if !intended.is_finite() || intended <= 0.0 {
        return Err(SceneError::field(
            path,
            source,
            "intended_scale",
            format!("must be finite and positive, got {intended}"),
        ));
    }
    let scale = scale.unwrap_or(intended);
    if !scale.is_finite() || scale <= 0.0 {
        return Err(SceneError::at(
            path,
            (0, 0),
            Some("scale".into()),
            format!("the scene's scale factor must be finite and positive, got {scale}"),
        ));
    }
    if !file.scale.is_finite() || file.scale <= 0.0 {
        return Err(SceneError::field(
            path,
            source,
            "scale",
            TrackError::BadScale(file.scale).to_string(),
        ));
    }
    let k = file.scale * scale;
    let pts: Vec<Vector2<f64>> = file
        .centre
        .iter()
        .map(|&(x, y)| Vector2::new(x, y) * k)
        .collect();
    let width = match (&file.width, &file.borders) {
        (Some(w), None) => TrackWidth::Constant(w * k),
        (None, Some(b)) => border_widths(path, source, &pts, b, k)?,
        (Some(_), Some(_)) => {
            return Err(SceneError::field(
                path,
                source,
                "borders",
                "give either `width` or `borders`, not both",
            ))
        }
        (None, None) => {
            return Err(SceneError::at(
                path,
                (1, 1),
                Some("width".into()),
                "missing field `width` (or `borders`)",
            ))
        }
    };
    let dropped_last = pts.len() >= 2 && pts[0] == pts[pts.len() - 1];
    let track = Track::new(&file.name, &pts, width, file.s_start * k)
        .map_err(|e| locate_error(path, source, &e, dropped_last))?;
    Ok(track.with_scale(k).with_intended_scale(intended))
}

fn border_widths(
    path: &Path,
    source: &str,
    pts: &[Vector2<f64>],
    b: &Borders,
    k: f64,
) -> Result<TrackWidth, SceneError> {
    let conv = |v: &[(f64, f64)], name: &str| -> Result<Vec<Vector2<f64>>, SceneError> {
        let out: Vec<Vector2<f64>> = v.iter().map(|&(x, y)| Vector2::new(x, y) * k).collect();
        if out.len() < 3 {
            return Err(SceneError::field(
                path,
                source,
                &format!("borders.{name}"),
                format!("a border needs at least 3 points, got {}", out.len()),
            ));
        }
        if let Some(i) = out
            .iter()
            .position(|p| !p.x.is_finite() || !p.y.is_finite())
        {
            return Err(item_error(
                path,
                source,
                &format!("borders.{name}"),
                i,
                format!("point {i} is not finite"),
            ));
        }
        if let Some((a, bb)) = crate::track::first_self_intersection(&out) {
            return Err(item_error(
                path,
                source,
                &format!("borders.{name}"),
                a,
                format!("the {name} border intersects itself: segment {a} crosses segment {bb}"),
            ));
        }
        Ok(out)
    };
    let left = conv(&b.left, "left")?;
    let right = conv(&b.right, "right")?;
    Ok(widths_from_borders(pts, &left, &right))
}

/// Position of the `index`-th `(` of the list that follows `field:`.
fn locate_item(source: &str, field: &str, index: usize) -> Option<(usize, usize)> {
    let (line, col) = locate_field(source, field)?;
    // Byte offset of (line, col).
    let mut offset = 0;
    for (i, l) in source.split_inclusive('\n').enumerate() {
        if i + 1 == line {
            offset += col - 1;
            break;
        }
        offset += l.len();
    }
    let bytes = source.as_bytes();
    let mut i = offset;
    let mut seen = 0usize;
    let mut in_list = false;
    while i < bytes.len() {
        match bytes[i] {
            b'/' if i + 1 < bytes.len() && bytes[i + 1] == b'/' => {
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            b'[' if !in_list => in_list = true,
            b'(' if in_list => {
                if seen == index {
                    return Some(line_col(source, i));
                }
                seen += 1;
            }
            b']' if in_list => return None,
            _ => {}
        }
        i += 1;
    }
    None
}

fn item_error(path: &Path, source: &str, field: &str, index: usize, msg: String) -> SceneError {
    let pos = locate_item(source, field, index)
        .or_else(|| locate_field(source, field))
        .unwrap_or((1, 1));
    SceneError::at(path, pos, Some(format!("{field}[{index}]")), msg)
}

fn locate_error(path: &Path, source: &str, e: &TrackError, _dropped_last: bool) -> SceneError {
    let msg = e.to_string();
    match e {
        TrackError::TooFewPoints(_) | TrackError::Open { .. } => {
            SceneError::field(path, source, "centre", msg)
        }
        TrackError::NonFinite { index } | TrackError::RepeatedPoint { index } => {
            item_error(path, source, "centre", *index, msg)
        }
        TrackError::SelfIntersecting { curve, a, .. } => {
            let field = if *curve == "centre line" {
                "centre"
            } else {
                "width"
            };
            if field == "centre" {
                item_error(path, source, field, *a, msg)
            } else {
                // The borders are derived from the centre line and the width: point at the
                // centre-line point where the border folds, and name the width.
                let pos = locate_item(source, "centre", *a).unwrap_or((1, 1));
                SceneError::at(
                    path,
                    pos,
                    Some("width".into()),
                    format!("{msg} (at centre-line point {a}: the track is too wide for its curvature here)"),
                )
            }
        }
        TrackError::BorderFolds { index, .. } => {
            let pos = locate_item(source, "centre", *index).unwrap_or((1, 1));
            SceneError::at(path, pos, Some("width".into()), msg)
        }
        TrackError::BadWidth { .. } | TrackError::WidthLength { .. } => {
            SceneError::field(path, source, "width", msg)
        }
        TrackError::BadStart(_) => SceneError::field(path, source, "s_start", msg),
        TrackError::BadScale(_) => SceneError::field(path, source, "scale", msg),
    }
}
