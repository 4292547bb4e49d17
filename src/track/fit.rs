//! Does a robot fit on a track? The rule: a track is refused when, at its narrowest, it is
//! not wider than the robot's footprint plus its margin, i.e. than
//!
//!   w_chassis + 2 inset,
//!
//! where `inset` is the distance the racing MPC keeps the axle centre inside each border (its
//! border inset, `MpcConfig::border_inset` in metres for the robot's footprint). Then the corridor left to the axle centre,
//! width - 2 inset, is wider than the chassis itself. The rule is a choice, not a feasibility
//! limit: the MPC's border constraints leave the axle centre a corridor as soon as
//! width > 2 inset. A race at scale 1 on a 0.46 m wide track with the 0.25 m robot ended with
//! 43 490 track violations; with an inset of half the chassis width (0.125 m) the rule asks for
//! 0.5 m, with half the footprint's diagonal (0.188 m) for 0.625 m.

use super::Track;

/// A track too narrow for the robot, with what is needed to fix it.
#[derive(Clone, Debug, PartialEq)]
pub struct TooNarrow {
    /// The track's name.
    pub track: String,
    /// The track's narrowest width at its current scale, m.
    pub min_width: f64,
    /// The scale the track was loaded at ([`Track::scale`] from [`check_fits`]; a scene loader
    /// may restate it as the scene's own factor, to which the width is also proportional).
    pub scale: f64,
    /// The factor the track file asks for when a scene names none ([`Track::intended_scale`]).
    pub intended_scale: f64,
    /// The chassis width, m.
    pub chassis_width: f64,
    /// The border inset of the axle centre, m.
    pub inset: f64,
}

impl TooNarrow {
    /// The width the robot needs, m: w_chassis + 2 inset.
    pub fn required_width(&self) -> f64 {
        self.chassis_width + 2.0 * self.inset
    }

    /// The scale at which the narrowest width equals the required width (any larger scale fits).
    pub fn min_scale(&self) -> f64 {
        self.scale * self.required_width() / self.min_width
    }
}

impl std::fmt::Display for TooNarrow {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "track `{}` at scale {} is {:.3} m wide at its narrowest, and the robot needs more \
             than {:.3} m (its {:.3} m wide chassis plus the MPC's {:.3} m border inset on each \
             side): set `scale` above {:.3} (the track's intended scale is {})",
            self.track,
            self.scale,
            self.min_width,
            self.required_width(),
            self.chassis_width,
            self.inset,
            self.min_scale(),
            self.intended_scale
        )
    }
}

impl std::error::Error for TooNarrow {}

/// Refuses `track` when its narrowest width is not larger than `chassis_width` + 2 `inset`
/// (see the module documentation). Both lengths in m; a chassis width that is not finite and
/// positive, or an inset that is not finite and non-negative, is refused too.
pub fn check_fits(track: &Track, chassis_width: f64, inset: f64) -> Result<(), TooNarrow> {
    let err = TooNarrow {
        track: track.name().to_string(),
        min_width: track.min_width(),
        scale: track.scale(),
        intended_scale: track.intended_scale(),
        chassis_width,
        inset,
    };
    let ok = chassis_width.is_finite()
        && inset.is_finite()
        && chassis_width > 0.0
        && inset >= 0.0
        && err.min_width > err.required_width();
    if ok {
        Ok(())
    } else {
        Err(err)
    }
}
