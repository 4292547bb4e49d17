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
//!     // borders: Borders(left: [ (x, y), ... ], right: [ ... ]),
//! )
//! ```
//!
//! `borders` is optional, and written without `Some(..)`: `Some(Borders(left: ..))` is refused,
//! because with the RON extensions the loader enables (implicit `Some`, unwrapped newtypes) a
//! struct inside `Some(..)` is read without its name.
//!
//! With `borders`, the half-widths at each centre-line point are its distances to the left and to
//! the right border polylines (closed). The scene's own scale factor multiplies the file's.

use super::error::{line_col, locate_field, outer_position, SceneError};
use super::load::parse_ron;
use crate::reference::MAX_COORDINATE;
use crate::track::{border_on_wrong_side, widths_from_borders, Track, TrackError, TrackWidth};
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
    let from_scene = scale.is_some();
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
    check_extent(path, source, &file, scale, from_scene)?;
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
                outer_position(source),
                Some("width".into()),
                "missing field `width` (or `borders`) in `Track`",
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
    for (name, border, is_left) in [("left", &left, true), ("right", &right, false)] {
        if let Some(i) = border_on_wrong_side(pts, border, is_left) {
            let (side, other) = if is_left {
                ("left", "right")
            } else {
                ("right", "left")
            };
            return Err(SceneError::field(
                path,
                source,
                &format!("borders.{name}"),
                format!(
                    "the {name} border is not on the {side} of the centre line at centre-line \
                     point {i} (its nearest point there is on the line or to the {other}): each \
                     border must lie on its own side of the direction of travel"
                ),
            ));
        }
    }
    Ok(widths_from_borders(pts, &left, &right))
}

/// Refuses coordinates and widths beyond [`MAX_COORDINATE`] m, in the file (blamed on the
/// value), after the file's `scale` (blamed on `scale`) or after the scene's factor too (an
/// error at line 0 with field `scale`, which the scene loader points at the scene's `scale`; or,
/// when the scene names no factor, blamed on the file's `intended_scale`). Non-finite values are
/// left to the checks that name them.
fn check_extent(
    path: &Path,
    source: &str,
    file: &TrackFile,
    scene_scale: f64,
    from_scene: bool,
) -> Result<(), SceneError> {
    let flat = |v: &[(f64, f64)]| v.iter().flat_map(|&(x, y)| [x, y]).collect::<Vec<_>>();
    let mut lists = vec![("centre".to_string(), flat(&file.centre))];
    if let Some(b) = &file.borders {
        lists.push(("borders.left".into(), flat(&b.left)));
        lists.push(("borders.right".into(), flat(&b.right)));
    }
    if let Some(w) = file.width {
        lists.push(("width".into(), vec![w]));
    }
    let limit = format!("the limit of {MAX_COORDINATE:e} m on any coordinate or width");
    for (field, values) in &lists {
        for (j, &v) in values.iter().enumerate().filter(|(_, v)| v.is_finite()) {
            let in_file = v * file.scale;
            let (i, what) = (
                j / 2,
                if field == "width" {
                    "width"
                } else {
                    "coordinate"
                },
            );
            if v.abs() > MAX_COORDINATE {
                let msg = format!("{what} {v} is beyond {limit}");
                return Err(if field == "width" {
                    SceneError::field(path, source, field, msg)
                } else {
                    item_error(path, source, field, i, msg)
                });
            }
            if in_file.abs() > MAX_COORDINATE {
                return Err(SceneError::field(
                    path,
                    source,
                    "scale",
                    format!(
                        "scale {} makes the {what} {v} of `{field}` {in_file} m, beyond {limit}",
                        file.scale
                    ),
                ));
            }
            if (in_file * scene_scale).abs() > MAX_COORDINATE {
                let msg = |whose: &str| {
                    format!(
                        "{whose} {scene_scale} makes the {what} {v} of `{field}` in `{}` {} m, \
                         beyond {limit}",
                        path.display(),
                        in_file * scene_scale
                    )
                };
                return Err(if from_scene {
                    let msg = msg("the scene's scale factor");
                    SceneError::at(path, (0, 0), Some("scale".into()), msg)
                } else {
                    let msg = msg("intended_scale");
                    SceneError::field(path, source, "intended_scale", msg)
                });
            }
        }
    }
    Ok(())
}

/// Position of the `index`-th `(` of the list that follows `field:`.
fn locate_item(source: &str, field: &str, index: usize) -> Option<(usize, usize)> {
    // Comments and strings blanked, so brackets inside them do not count.
    let code = super::error::blank_comments(source);
    let bytes = code.as_bytes();
    let mut i = super::error::field_offset(&code, field)?;
    let mut seen = 0usize;
    let mut in_list = false;
    while i < bytes.len() {
        match bytes[i] {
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
        .unwrap_or_else(|| outer_position(source));
    SceneError::at(path, pos, Some(format!("{field}[{index}]")), msg)
}

fn locate_error(path: &Path, source: &str, e: &TrackError, _dropped_last: bool) -> SceneError {
    let msg = e.to_string();
    match e {
        TrackError::TooFewPoints(_) | TrackError::Open { .. } | TrackError::Collinear { .. } => {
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
                let pos =
                    locate_item(source, "centre", *a).unwrap_or_else(|| outer_position(source));
                SceneError::at(
                    path,
                    pos,
                    Some("width".into()),
                    format!("{msg} (at centre-line point {a}: the track is too wide for its curvature here)"),
                )
            }
        }
        TrackError::BorderFolds { index, .. } => {
            let pos =
                locate_item(source, "centre", *index).unwrap_or_else(|| outer_position(source));
            SceneError::at(path, pos, Some("width".into()), msg)
        }
        TrackError::BadWidth { .. } | TrackError::WidthLength { .. } => {
            SceneError::field(path, source, "width", msg)
        }
        TrackError::BadStart(_) => SceneError::field(path, source, "s_start", msg),
        TrackError::BadScale(_) => SceneError::field(path, source, "scale", msg),
    }
}
