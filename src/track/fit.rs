//! Does a robot fit on a track? A track is refused when it is not wider, at its narrowest, than
//! the robot needs:
//!
//! - the chassis must fit across: width > w_chassis;
//! - the racing MPC keeps the axle centre `inset` inside each border (the border inset, see
//!   `MpcConfig::border_margin`), so the corridor left to the axle centre, width - 2 inset, must
//!   be positive: width > 2 inset.
//!
//! The required width is the larger of the two (with an inset of at least half the chassis width,
//! as both the paper's plain reading and our half-diagonal default are, it is 2 inset: the chassis
//! plus, on each side, the margin of the inset beyond its half-width).

use super::Track;

/// A track too narrow for the robot, with what is needed to fix it.
#[derive(Clone, Debug, PartialEq)]
pub struct TooNarrow {
    /// The track's name.
    pub track: String,
    /// The track's narrowest width at its current scale, m.
    pub min_width: f64,
    /// The scale the track was loaded at.
    pub scale: f64,
    /// The scale the track file asks for.
    pub intended_scale: f64,
    /// The chassis width, m.
    pub chassis_width: f64,
    /// The border inset of the axle centre, m.
    pub inset: f64,
}

impl TooNarrow {
    /// The width the robot needs, m: max(w_chassis, 2 inset).
    pub fn required_width(&self) -> f64 {
        self.chassis_width.max(2.0 * self.inset)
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
             than {:.3} m (its chassis is {:.3} m wide and the MPC keeps the axle centre {:.3} m \
             inside each border): set `scale` above {:.3} (the track's intended scale is {})",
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

/// Refuses `track` when its narrowest width is not larger than max(`chassis_width`, 2 `inset`)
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

impl Track {
    /// Checks that a robot `width_m` wide fits: the narrowest track width must exceed it.
    pub fn validate_for_robot(&self, width_m: f64) -> Result<(), String> {
        let w = self.min_width();
        if !(width_m.is_finite() && width_m > 0.0) {
            return Err(format!("robot width must be positive, got {width_m}"));
        }
        if w <= width_m {
            return Err(format!(
                "track `{}` is {w:.3} m wide at its narrowest, not wider than the robot ({width_m:.3} m); scale it up",
                self.name
            ));
        }
        Ok(())
    }
}
