//! How good can a lap be? A certified lower bound on the lap time of a race, and an offline
//! minimum-time reference lap, per (track, robot, MPC settings).
//!
//! # The lower bound
//!
//! `lower_bound_s` = L / v_max, with L the length of the shortest closed polygon of the
//! reference point (the axle centre) through the cross-sections of the corridor the chassis
//! physically allows, and v_max the MPC's speed limit. Why each step keeps it a bound on every
//! lap that keeps the whole l x w chassis inside the track and the axle centre's speed at most
//! v_max:
//!
//! 1. *Corridor* ([`corridor`]). Section i is the piece [-a_R, a_L] of the normal line through
//!    centre-line point c_i inside the track set T, cut down to [lo, hi] = [-a_R + m, a_L - m]
//!    with m = min(l, w)/2. A chassis inside T contains the disc of radius m about its axle
//!    centre at any heading (its inscribed circle), so an axle centre on the section is at
//!    least m from where the line leaves T: [lo, hi] contains every offset at which a lap can
//!    cross the section. This is not the MPC's border inset, a soft constraint whose slack can
//!    be crossed, and it is the least any heading needs (half the smaller side), so it never
//!    excludes a pose the chassis can take.
//! 2. *Crossing in order.* The kept sections are pairwise disjoint (a section that meets a
//!    kept one is dropped, which happens in bends tighter than the half-width), and each runs
//!    from the right border to the left border, so they cut the track's ring into cells in
//!    sequence. A lap (a closed curve winding once around the ring in the direction of travel)
//!    must then cross them in order: lifted to the universal cover of the ring, it runs from
//!    section 0 to the copy of section 0 one lap on, and every section in between separates
//!    those two, so there are times t_0 <= t_1 <= ... at which it is on sections 0, 1, ....
//! 3. *Polygon.* The polygon through those crossing points is a feasible point of the SOCP
//!    ([`shortest_path`]), and each of its edges is a chord of the lap's arc between two
//!    crossings, so it is no longer than the lap (triangle inequality). Hence every lap is at
//!    least L long. The SOCP's reported length is the smaller of its dual objective and the
//!    clipped primal polygon's length, so rounding does not lift it above the optimum by more
//!    than Clarabel's 1e-8 tolerance.
//! 4. *Speed.* A lap of length at least L driven at a speed of at most v_max takes at least
//!    L / v_max. The speed limit is the MPC's: its plans keep 0 <= v_c <= v_max (26c), and the
//!    motors of the bundled robots have no supply limit (`supply_voltage: None`), so no other
//!    top speed exists; a plant whose tracking overshoots v_c can exceed v_max briefly, and a
//!    lap faster than the bound is evidence of exactly that.
//!
//! The friction circle is left out of the bound: it limits speed on the shortest path's own
//! curvature, but another path with gentler bends is not bound by it, so it does not bound all
//! paths without a minimum-time argument over all of them.
//!
//! # The reference lap
//!
//! `reference_lap_s` is the time of an offline minimum-time lap ([`reference_lap`]) of the
//! axle centre through the same sections, with the speed profile of Lipp and Boyd
//! ([`speed_profile`]) under v_max, the MPC's yaw-rate bound |omega| <= v_max |kappa|_max of
//! the centre line, the wheels' rim-speed limit (the motors' no-load speed when a supply
//! voltage is set) and the friction circle ||(a_x, a_y)|| <= mu g_eff, where g_eff = g times
//! the wheels' share of the weight: the physics plant puts the static normal loads of
//! [`Robot::static_normal_loads`] on the two wheels and the caster, and the caster (an ideal
//! swivel) carries no horizontal force, so only the wheels' loads give grip.
//!
//! # Use
//!
//! [`for_race`] computes both for a track, a robot and the MPC's settings;
//! [`cache::cached_for_race`] keeps the answer in an output folder, keyed by a hash of
//! everything the answer depends on. [`LapBounds::gap_to_reference`] and
//! [`LapBounds::ratio_to_bound`] turn a lap time into the two comparisons.

pub mod cache;
pub mod corridor;
pub mod figure;
pub mod reference_lap;
pub mod shortest_path;
pub mod socp;
pub mod speed_profile;

use crate::control::mpc::MpcConfig;
use crate::model::GRAVITY;
use crate::robot::Robot;
use crate::track::Track;
use serde::{Deserialize, Serialize};

pub use corridor::{chassis_inset, Corridor, Section};
pub use reference_lap::{ReferenceLap, ScpSettings};
pub use speed_profile::{Ends, Limits, Profile};

/// Why a bound could not be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BoundError {
    /// The track is narrower than the chassis needs at a centre-line point.
    #[error(
        "the track is {width:.3} m wide at centre-line point {index}, not wider than the \
         chassis needs (2 x {inset:.3} m)"
    )]
    TooNarrow {
        /// Centre-line point.
        index: usize,
        /// Width of the normal line inside the track there, m.
        width: f64,
        /// Inset of the axle centre, m.
        inset: f64,
    },
    /// Fewer than three sections were left after dropping those that meet a neighbour.
    #[error("only {0} cross-sections of the corridor do not meet a neighbour (3 needed)")]
    TooFewSections(usize),
    /// Clarabel did not solve a program.
    #[error("Clarabel did not solve the {what} SOCP: {status}")]
    Solver {
        /// Which program.
        what: &'static str,
        /// Clarabel's status.
        status: String,
    },
    /// A path the speed profile cannot use.
    #[error("speed profile: {0}")]
    Path(String),
    /// A robot or MPC setting out of range.
    #[error("{0}")]
    Input(String),
    /// The cache folder could not be read or written.
    #[error("bound cache: {0}")]
    Cache(String),
}

/// Both lap-time figures of a (track, robot, MPC settings) triple and how they were found.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LapBounds {
    /// Certified lower bound on the lap time, s (see the module documentation).
    pub lower_bound_s: f64,
    /// Time of the offline minimum-time reference lap, s.
    pub reference_lap_s: f64,
    /// Length of the shortest closed polygon through the corridor, m.
    pub shortest_path_m: f64,
    /// The MPC's speed limit, m/s.
    pub v_max: f64,
    /// The yaw-rate bounds the reference lap keeps, rad/s (lower, upper).
    pub omega_bounds: (f64, f64),
    /// The rim-speed limit of either wheel, m/s (`None`: no supply limit).
    pub wheel_speed_max: Option<f64>,
    /// Friction coefficient of the wheel contacts.
    pub mu: f64,
    /// The wheels' share of the weight (static loads).
    pub wheel_share: f64,
    /// Radius of the friction circle mu g_eff, m/s^2.
    pub grip_mps2: f64,
    /// Inset of the axle centre from where the sections leave the track, m.
    pub inset_m: f64,
    /// Cross-sections kept.
    pub sections: usize,
    /// Cross-sections dropped because they met a neighbour.
    pub dropped_sections: usize,
    /// Path steps of the reference lap's iteration.
    pub iterations: usize,
    /// Relative change of the reference lap time at the last step.
    pub final_change: f64,
    /// Wall-clock time of the computation, s (not part of the result's identity).
    pub solve_s: f64,
    /// The reference lap's samples.
    pub reference: ReferenceLap,
}

impl LapBounds {
    /// lap / reference - 1: how much slower than the reference a lap of `lap_s` seconds is.
    pub fn gap_to_reference(&self, lap_s: f64) -> f64 {
        lap_s / self.reference_lap_s - 1.0
    }

    /// lap / lower bound: at least 1 for any lap that keeps the bound's premises.
    pub fn ratio_to_bound(&self, lap_s: f64) -> f64 {
        lap_s / self.lower_bound_s
    }
}

/// What the computation may be told besides the race (the reference lap's iteration).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BoundSettings {
    /// The reference lap's sequential convex programming.
    pub scp: ScpSettings,
}

/// The limits of the reference lap's speed profile for `robot` under `mpc` on `track` (see the
/// module documentation). Only the magnitudes of the yaw-rate bounds are kept: a bound that
/// excludes omega = 0 (a track turning one way only) would be a minimum speed, not a limit.
pub fn limits(track: &Track, robot: &Robot, mpc: &MpcConfig) -> Limits {
    let (omega_min, omega_max) = (mpc.v_max * track.kappa_min(), mpc.v_max * track.kappa_max());
    Limits {
        v_max: mpc.v_max,
        omega_max: omega_max.max(0.0),
        omega_min: omega_min.min(0.0),
        wheel_speed: wheel_speed_max(robot),
        half_track: 0.5 * robot.wheel_separation,
        grip: robot.contact.friction_coefficient * GRAVITY * wheel_share(robot),
    }
}

/// The wheels' share of the weight at rest: the MPC's friction circle uses the same one
/// ([`crate::control::mpc::wheel_share`]).
pub fn wheel_share(robot: &Robot) -> f64 {
    crate::control::mpc::wheel_share(robot)
}

/// The rim speed of a wheel at the motor's no-load speed, r e_max / (k_b k_g), m/s; `None`
/// without a supply limit (or without back-EMF, when nothing limits the speed).
pub fn wheel_speed_max(robot: &Robot) -> Option<f64> {
    let m = &robot.motor;
    let volts = m.supply_voltage?;
    (m.back_emf_constant > 0.0)
        .then(|| robot.wheel_radius * volts / (m.back_emf_constant * m.gear_ratio))
}

/// [`for_race_with`] with the default settings.
pub fn for_race(track: &Track, robot: &Robot, mpc: &MpcConfig) -> Result<LapBounds, BoundError> {
    for_race_with(track, robot, mpc, &BoundSettings::default())
}

/// The lower bound and the reference lap of `robot` on `track` under the MPC settings `mpc`
/// (its v_max; the yaw-rate bounds follow from v_max and the track's curvature).
pub fn for_race_with(
    track: &Track,
    robot: &Robot,
    mpc: &MpcConfig,
    settings: &BoundSettings,
) -> Result<LapBounds, BoundError> {
    let started = std::time::Instant::now();
    mpc.validate()
        .map_err(|e| BoundError::Input(e.to_string()))?;
    if let Some(bad) = robot.validate().into_iter().next() {
        return Err(BoundError::Input(format!(
            "robot field `{}` {}",
            bad.field, bad.reason
        )));
    }
    let inset = chassis_inset(robot.chassis_length, robot.chassis_width);
    let corridor = Corridor::new(track, inset)?;
    let shortest = shortest_path::shortest_path(&corridor)?;
    let lim = limits(track, robot, mpc);
    let reference = reference_lap::reference_lap(&corridor, &lim, &settings.scp)?;
    Ok(LapBounds {
        lower_bound_s: shortest.length / mpc.v_max,
        reference_lap_s: reference.time,
        shortest_path_m: shortest.length,
        v_max: mpc.v_max,
        omega_bounds: (lim.omega_min, lim.omega_max),
        wheel_speed_max: lim.wheel_speed,
        mu: robot.contact.friction_coefficient,
        wheel_share: wheel_share(robot),
        grip_mps2: lim.grip,
        inset_m: inset,
        sections: corridor.len(),
        dropped_sections: corridor.dropped,
        iterations: reference.iterations,
        final_change: reference.final_change,
        solve_s: started.elapsed().as_secs_f64(),
        reference,
    })
}
