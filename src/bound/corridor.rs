//! Cross-sections of the corridor the chassis allows the reference point (the axle centre).
//!
//! Section i lies on the normal line through the centre-line point c_i, p = c_i + alpha n_i.
//! Its *full* extent [-a_R,i, a_L,i] is the connected piece of that line inside the track set
//! T through c_i: T is the project's one definition of "inside"
//! ([`crate::track::Track::outside_distance`] is 0), and a_L, a_R are found by marching out
//! from c_i in steps of a sixteenth of the half-width and bisecting the first step that leaves
//! T. On a straight or the outside of a bend a_L = w_L; on the inside of a polygonal bend the
//! normal line stays in T a little beyond the border point (1/cos of half the turn), and the
//! march finds that.
//!
//! The allowed part is [lo_i, hi_i] = [-a_R,i + m, a_L,i - m], m = min(l, w)/2 (the chassis'
//! inscribed circle): a chassis inside T contains the disc of radius m about its axle centre,
//! whatever its heading, so p +- m n_i are in T and joined to p inside T; hence
//! alpha + m <= a_L and alpha - m >= -a_R. This is a superset of where the axle centre can
//! cross the section, which is what the lower bound needs.
//!
//! A lap crosses the sections in order only when they are pairwise disjoint (then they cut the
//! track into cells in sequence). In a bend tighter than the half-width neighbouring normals
//! meet inside the track; [`Corridor::new`] keeps a section only when its full extent meets no
//! section kept before it (every kept pair is tested, so the last sections are tested against
//! the first ones too). Dropping a section removes constraints, so the bound stays a bound.

use super::BoundError;
use crate::numeric::{bisect, Stop};
use crate::track::{segments_intersect, Track};
use nalgebra::Vector2;

/// Marching steps per half-width when looking for where a normal line leaves the track.
const MARCH_STEPS: usize = 16;

/// Bisection steps on the step that leaves the track (each halves the step: 2^-48 of it).
const BISECTIONS: usize = 48;

/// One cross-section of the corridor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    /// Index of the centre-line point it goes through.
    pub index: usize,
    /// The centre-line point c_i, m.
    pub centre: Vector2<f64>,
    /// The unit left normal n_i.
    pub normal: Vector2<f64>,
    /// Lowest allowed offset of the axle centre along n_i, m (negative: right of c_i).
    pub lo: f64,
    /// Highest allowed offset, m.
    pub hi: f64,
    /// Where the normal line leaves the track on the right, m (negative).
    pub full_lo: f64,
    /// Where it leaves the track on the left, m.
    pub full_hi: f64,
}

impl Section {
    /// The point c_i + alpha n_i.
    pub fn point(&self, alpha: f64) -> Vector2<f64> {
        self.centre + self.normal * alpha
    }
}

/// The kept cross-sections in track order, and the inset used.
#[derive(Clone, Debug, PartialEq)]
pub struct Corridor {
    /// The kept sections, in the order of the centre line.
    pub sections: Vec<Section>,
    /// The inset m of the axle centre from where the normal lines leave the track, m.
    pub inset: f64,
    /// Sections dropped because they met a neighbour.
    pub dropped: usize,
}

/// The chassis' inset: half the smaller side of the footprint, m (its inscribed circle).
pub fn chassis_inset(chassis_length: f64, chassis_width: f64) -> f64 {
    0.5 * chassis_length.min(chassis_width)
}

/// Distance along `dir` from `c` at which the line first leaves the track (`width` a typical
/// half-width on that side, setting the marching step).
fn exit_distance(
    track: &Track,
    c: &Vector2<f64>,
    dir: &Vector2<f64>,
    width: f64,
    hint: usize,
) -> f64 {
    let outside = |t: f64| track.outside_distance(&(c + dir * t), Some(hint)).0 > 0.0;
    let step = width / MARCH_STEPS as f64;
    let mut inside_at = 0.0;
    let mut k = 1;
    // The track is bounded, so a march of a few widths of the whole track always leaves it;
    // the count is only a guard against a malformed track.
    while k < 1_000_000 {
        let t = step * k as f64;
        if outside(t) {
            return bisect(inside_at, t, Stop::Halvings(BISECTIONS), outside).b;
        }
        inside_at = t;
        k += 1;
    }
    inside_at
}

impl Corridor {
    /// The corridor of `track` for an axle centre kept `inset` metres inside (see the module
    /// documentation). An error when the track is narrower than 2 `inset` somewhere or fewer
    /// than three sections are left.
    pub fn new(track: &Track, inset: f64) -> Result<Corridor, BoundError> {
        let n = track.len();
        let mut all = Vec::with_capacity(n);
        for i in 0..n {
            let c = track.points()[i];
            let nrm = track.normals()[i];
            let a_l = exit_distance(track, &c, &nrm, track.half_widths_left()[i], i);
            let a_r = exit_distance(track, &c, &(-nrm), track.half_widths_right()[i], i);
            let (lo, hi) = (-a_r + inset, a_l - inset);
            if lo > hi {
                return Err(BoundError::TooNarrow {
                    index: i,
                    width: a_l + a_r,
                    inset,
                });
            }
            all.push(Section {
                index: i,
                centre: c,
                normal: nrm,
                lo,
                hi,
                full_lo: -a_r,
                full_hi: a_l,
            });
        }
        let ends = |s: &Section| (s.point(s.full_lo), s.point(s.full_hi));
        let mut kept: Vec<Section> = Vec::with_capacity(n);
        for s in &all {
            let (p1, p2) = ends(s);
            let meets = kept.iter().any(|k| {
                let (q1, q2) = ends(k);
                segments_intersect(&p1, &p2, &q1, &q2)
            });
            if !meets {
                kept.push(*s);
            }
        }
        let dropped = n - kept.len();
        if kept.len() < 3 {
            return Err(BoundError::TooFewSections(kept.len()));
        }
        Ok(Corridor {
            sections: kept,
            inset,
            dropped,
        })
    }

    /// Number of kept sections.
    pub fn len(&self) -> usize {
        self.sections.len()
    }

    /// Never true for a built corridor (kept for the `len` convention).
    pub fn is_empty(&self) -> bool {
        self.sections.is_empty()
    }

    /// The points c_i + alpha_i n_i of the kept sections.
    pub fn points(&self, alpha: &[f64]) -> Vec<Vector2<f64>> {
        self.sections
            .iter()
            .zip(alpha)
            .map(|(s, &a)| s.point(a))
            .collect()
    }
}
