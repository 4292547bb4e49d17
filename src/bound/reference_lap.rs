//! An offline minimum-time lap: a closed path through the corridor's sections, p_i = c_i +
//! alpha_i n_i, and its speed profile ([`super::speed_profile`]), improved by sequential convex
//! programming.
//!
//! 1. Start: the minimum-curvature path, the QP min sum_i ||p_(i+1) - 2 p_i + p_(i-1)||^2 over
//!    lo_i <= alpha_i <= hi_i (exactly convex: the second differences are linear in alpha).
//!    It trades length for speed in the bends, as racing lines do.
//! 2. Step (linearised time): with target speeds u_j held fixed, the time is about
//!    sum_i |p_(i+1) - p_i| / u_i, convex in alpha (an SOCP with one cone per segment). The
//!    step minimises it within a trust region |alpha - alpha_k| <= r, with each node's
//!    curvature, linearised about the current path, inside what u_j allows (the yaw-rate,
//!    wheel and friction limits at u_j; soft, at [`SLACK_WEIGHT`] seconds per 1/m, so the step
//!    is always feasible). The targets are u = v + reach (v_max - v) from the current profile
//!    v, with reach from [`REACH`]: first half-way to v_max (a step that straightens the bends
//!    where the speed is limited, so the speed can rise), then the current speeds (a step that
//!    shortens the path where the speeds allow).
//! 3. The speed profile is solved again on the new path. The first reach whose step lowers
//!    the lap time is accepted; when none does, the trust region is halved and the step tried
//!    again from the same path. The iteration stops when two accepted steps in a row
//!    change the time by less than `tolerance` (relative; one small step can be followed by a
//!    large one, since the speeds it frees are only used by the next step), when the trust
//!    region falls below [`MIN_TRUST_REGION`], or after `max_iterations` steps.
//!
//! Every path is feasible by construction (offsets within the sections), and every time is
//! the exact optimum of the speed SOCP on that path, so the lap reported is a real lap of the
//! polygon through the kept sections, whatever the linearisation's accuracy.

use super::corridor::Corridor;
use super::socp::{Affine, Socp};
use super::speed_profile::{speed_profile, Ends, Limits, Profile};
use super::BoundError;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// First trust region on the offsets, m.
pub const FIRST_TRUST_REGION: f64 = 0.5;

/// Smallest trust region tried, m: below it the path is taken as converged.
pub const MIN_TRUST_REGION: f64 = 1e-4;

/// The fractions of the way from the current speed to v_max at which a step's curvature
/// limits and time weights are set, tried in this order: first a step that makes room for
/// higher speeds, then one that keeps the current speeds.
pub const REACH: [f64; 2] = [0.5, 0.0];

/// Cost of a unit (1/m) of curvature beyond a node's limit in a step, s: the limits are soft
/// so that a step is always feasible; the speed profile then decides what the excess costs.
pub const SLACK_WEIGHT: f64 = 10.0;

/// Settings of the iteration.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScpSettings {
    /// Relative change of the lap time below which an accepted step ends the iteration.
    pub tolerance: f64,
    /// Most path steps tried (accepted or not).
    pub max_iterations: usize,
}

impl Default for ScpSettings {
    fn default() -> Self {
        ScpSettings {
            tolerance: 1e-3,
            max_iterations: 40,
        }
    }
}

/// The reference lap: samples at the path's nodes, closed (the last sample repeats the first
/// position at the lap time), and how the iteration went.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReferenceLap {
    /// Time of each sample, s (from 0 to the lap time).
    pub t: Vec<f64>,
    /// x, m.
    pub x: Vec<f64>,
    /// y, m.
    pub y: Vec<f64>,
    /// Heading: direction of the chord from the previous to the next node, unwrapped, rad.
    pub theta: Vec<f64>,
    /// Speed, m/s.
    pub v: Vec<f64>,
    /// Yaw rate kappa v, rad/s.
    pub omega: Vec<f64>,
    /// Lap time, s.
    pub time: f64,
    /// Path steps tried.
    pub iterations: usize,
    /// Relative change of the lap time at the last step tried.
    pub final_change: f64,
}

/// Signed Menger curvature of node j of a closed polygon, 1/m.
fn menger(pts: &[Vector2<f64>], j: usize) -> f64 {
    let n = pts.len();
    let (a, b, c) = (pts[(j + n - 1) % n], pts[j], pts[(j + 1) % n]);
    let (u, v) = (b - a, c - b);
    2.0 * cross(&u, &v) / (u.norm() * v.norm() * (c - a).norm())
}

fn cross(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Segment lengths and node curvatures of the closed polygon `pts`.
pub fn polygon_geometry(pts: &[Vector2<f64>]) -> (Vec<f64>, Vec<f64>) {
    let n = pts.len();
    let ds = (0..n).map(|i| (pts[(i + 1) % n] - pts[i]).norm()).collect();
    let kappa = (0..n).map(|j| menger(pts, j)).collect();
    (ds, kappa)
}

fn profile_of(corridor: &Corridor, alpha: &[f64], limits: &Limits) -> Result<Profile, BoundError> {
    let (ds, kappa) = polygon_geometry(&corridor.points(alpha));
    speed_profile(&ds, &kappa, limits, Ends::Closed)
}

/// The minimum-curvature offsets (step 1 of the module documentation).
pub fn minimum_curvature(corridor: &Corridor) -> Result<Vec<f64>, BoundError> {
    let s = &corridor.sections;
    let n = s.len();
    let mean_ds = (0..n)
        .map(|i| (s[(i + 1) % n].centre - s[i].centre).norm())
        .sum::<f64>()
        / n as f64;
    // Second differences divided by ds^2 are curvatures (1/m), which keeps the objective's
    // scale near 1 whatever the track's size.
    let scale = 1.0 / (mean_ds * mean_ds);
    let mut prog = Socp::new(n);
    for j in 0..n {
        let (jm, jp) = ((j + n - 1) % n, (j + 1) % n);
        let r = (s[jp].centre - 2.0 * s[j].centre + s[jm].centre) * scale;
        let cols = [(jm, 1.0), (j, -2.0), (jp, 1.0)];
        for k in 0..2 {
            // ||r + sum g alpha||^2: P += 2 g g', q += 2 r g.
            let g: Vec<(usize, f64)> = cols
                .iter()
                .map(|&(col, w)| (col, w * s[col].normal[k] * scale))
                .collect();
            for (x, &(ci, gi)) in g.iter().enumerate() {
                prog.linear_cost(ci, 2.0 * r[k] * gi);
                for &(cj, gj) in &g[x..] {
                    prog.quadratic_cost(ci, cj, 2.0 * gi * gj);
                }
            }
        }
    }
    let bounds: Vec<Affine> = s
        .iter()
        .enumerate()
        .flat_map(|(i, sec)| {
            [
                Affine::var(i, 1.0).plus_constant(-sec.lo),
                Affine::var(i, -1.0).plus_constant(sec.hi),
            ]
        })
        .collect();
    prog.nonnegative(&bounds);
    let sol = prog.solve("minimum-curvature path")?;
    Ok(s.iter()
        .enumerate()
        .map(|(i, sec)| sol.x[i].clamp(sec.lo, sec.hi))
        .collect())
}

/// The curvature each node may have at speed `v` with tangential accelerations up to `a`
/// (1/m), left (positive) and right (as a positive number).
fn curvature_caps(limits: &Limits, v: f64, a: f64) -> (f64, f64) {
    if v <= 0.0 {
        return (f64::INFINITY, f64::INFINITY);
    }
    let lateral = (limits.grip * limits.grip - a * a).max(0.0).sqrt() / (v * v);
    let wheel = limits.wheel_speed.map_or(f64::INFINITY, |w| {
        (w / v - 1.0).max(0.0) / limits.half_track
    });
    let left = (limits.omega_max / v).min(lateral).min(wheel);
    let right = (-limits.omega_min / v).min(lateral).min(wheel);
    (left, right)
}

/// One linearised-time step (step 2 of the module documentation) from `alpha` with speeds
/// `prof`, within trust region `radius`.
fn time_step(
    corridor: &Corridor,
    alpha: &[f64],
    prof: &Profile,
    limits: &Limits,
    radius: f64,
    reach: f64,
) -> Result<Vec<f64>, BoundError> {
    let s = &corridor.sections;
    let n = s.len();
    let pts = corridor.points(alpha);
    let (_, kappa) = polygon_geometry(&pts);
    let target: Vec<f64> = prof
        .v
        .iter()
        .map(|&v| v + reach * (limits.v_max - v).max(0.0))
        .collect();
    let (t, slack) = (|i: usize| n + i, |j: usize| 2 * n + j);
    let mut prog = Socp::new(3 * n);
    let mut lin = Vec::with_capacity(7 * n);
    for i in 0..n {
        let j = (i + 1) % n;
        // Seconds per metre on segment i at the target speeds.
        prog.linear_cost(t(i), 2.0 / (target[i] + target[j]));
        prog.linear_cost(slack(i), SLACK_WEIGHT);
        lin.push(Affine::var(slack(i), 1.0));
        let d = s[j].centre - s[i].centre;
        let coord = |k: usize| {
            Affine::constant(d[k])
                .plus(j, s[j].normal[k])
                .plus(i, -s[i].normal[k])
        };
        prog.second_order(&[Affine::var(t(i), 1.0), coord(0), coord(1)]);
        let lo = s[i].lo.max(alpha[i] - radius);
        let hi = s[i].hi.min(alpha[i] + radius);
        lin.push(Affine::var(i, 1.0).plus_constant(-lo));
        lin.push(Affine::var(i, -1.0).plus_constant(hi));
    }
    for jn in 0..n {
        let (jm, jp) = ((jn + n - 1) % n, (jn + 1) % n);
        let (u, v) = (pts[jn] - pts[jm], pts[jp] - pts[jn]);
        let denom = u.norm() * v.norm() * (pts[jp] - pts[jm]).norm();
        // cross(u, v) linearised in the offsets: u = p_j - p_(j-1), v = p_(j+1) - p_j.
        let (nm, nj, np) = (s[jm].normal, s[jn].normal, s[jp].normal);
        let g = [
            (jm, -cross(&nm, &v)),
            (jn, cross(&nj, &v) - cross(&u, &nj)),
            (jp, cross(&u, &np)),
        ];
        let k0 = 2.0 * cross(&u, &v) / denom;
        let mut kappa_lin = Affine::constant(k0);
        for &(col, c) in &g {
            let c = 2.0 * c / denom;
            kappa_lin = kappa_lin.plus(col, c).plus_constant(-c * alpha[col]);
        }
        let a_near = prof.a[jm].abs().max(prof.a[jn].abs());
        let (mut left, mut right) = curvature_caps(limits, target[jn], a_near);
        if reach == 0.0 {
            // At the current speeds the current curvature is allowed (up to the solver's
            // tolerance): keep it so.
            (left, right) = (left.max(kappa[jn]), right.max(-kappa[jn]));
        }
        if left.is_finite() {
            let mut e = kappa_lin.clone().plus(slack(jn), -1.0);
            e.terms.iter_mut().for_each(|t| t.1 = -t.1);
            e.constant = left - e.constant;
            lin.push(e);
        }
        if right.is_finite() {
            lin.push(kappa_lin.plus_constant(right).plus(slack(jn), 1.0));
        }
    }
    prog.nonnegative(&lin);
    let sol = prog.solve("reference path step")?;
    Ok(s.iter()
        .enumerate()
        .map(|(i, sec)| sol.x[i].clamp(sec.lo, sec.hi))
        .collect())
}

/// The reference lap on `corridor` under `limits` (see the module documentation).
pub fn reference_lap(
    corridor: &Corridor,
    limits: &Limits,
    settings: &ScpSettings,
) -> Result<ReferenceLap, BoundError> {
    let mut alpha = minimum_curvature(corridor)?;
    let mut prof = profile_of(corridor, &alpha, limits)?;
    let mut radius = FIRST_TRUST_REGION;
    let mut iterations = 0;
    let mut final_change = 0.0;
    // Accepted steps in a row that changed the time by less than the tolerance.
    let mut small = 0;
    while iterations < settings.max_iterations && radius >= MIN_TRUST_REGION {
        iterations += 1;
        let mut best: Option<(Vec<f64>, Profile)> = None;
        for reach in REACH {
            let trial = time_step(corridor, &alpha, &prof, limits, radius, reach)?;
            let trial_prof = profile_of(corridor, &trial, limits)?;
            let improves = trial_prof.time < prof.time;
            if best.as_ref().is_none_or(|(_, p)| trial_prof.time < p.time) {
                best = Some((trial, trial_prof));
            }
            if improves {
                break;
            }
        }
        let (trial, trial_prof) = best.expect("REACH is not empty");
        final_change = (trial_prof.time - prof.time) / prof.time;
        if trial_prof.time < prof.time {
            alpha = trial;
            prof = trial_prof;
            if -final_change < settings.tolerance {
                small += 1;
                if small == 2 {
                    break;
                }
            } else {
                small = 0;
            }
        } else {
            radius *= 0.5;
        }
    }
    Ok(samples(
        &corridor.points(&alpha),
        &prof,
        iterations,
        final_change,
    ))
}

/// The closed sample list of the lap on `pts` with profile `prof`.
fn samples(
    pts: &[Vector2<f64>],
    prof: &Profile,
    iterations: usize,
    final_change: f64,
) -> ReferenceLap {
    let n = pts.len();
    let (_, kappa) = polygon_geometry(pts);
    let mut lap = ReferenceLap {
        t: Vec::with_capacity(n + 1),
        x: Vec::with_capacity(n + 1),
        y: Vec::with_capacity(n + 1),
        theta: Vec::with_capacity(n + 1),
        v: Vec::with_capacity(n + 1),
        omega: Vec::with_capacity(n + 1),
        time: prof.time,
        iterations,
        final_change,
    };
    let mut time = 0.0;
    let mut last_theta: Option<f64> = None;
    for k in 0..=n {
        let j = k % n;
        let chord = pts[(j + 1) % n] - pts[(j + n - 1) % n];
        let mut th = chord.y.atan2(chord.x);
        if let Some(prev) = last_theta {
            th += std::f64::consts::TAU * ((prev - th) / std::f64::consts::TAU).round();
        }
        last_theta = Some(th);
        lap.t.push(time);
        lap.x.push(pts[j].x);
        lap.y.push(pts[j].y);
        lap.theta.push(th);
        lap.v.push(prof.v[j]);
        lap.omega.push(kappa[j] * prof.v[j]);
        if k < n {
            time += prof.dt[j];
        }
    }
    lap
}
