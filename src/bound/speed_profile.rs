//! The minimum-time speed profile on a fixed path (Lipp and Boyd, "Minimum-time speed
//! optimisation over a fixed path", 2014) as an SOCP in b = v^2.
//!
//! The path is a polygon: nodes j with signed curvature kappa_j, segments i of length ds_i
//! from node i to node i + 1. On a segment the tangential acceleration a_i is constant, so b is
//! linear in arc length: b_(i+1) - b_i = 2 a_i ds_i, and the segment takes
//! dt_i = 2 ds_i / (sqrt(b_i) + sqrt(b_(i+1))). With c_j <= sqrt(b_j) (the rotated cone
//! ||(2 c_j, b_j - 1)|| <= b_j + 1) and d_i >= 1 / (c_i + c_(i+1)) (the rotated cone
//! ||(2, d_i - c_i - c_(i+1))|| <= d_i + c_i + c_(i+1)), minimising sum_i 2 ds_i d_i is convex
//! and at the optimum the cones are tight, so it minimises the lap time.
//!
//! Constraints at node j (speed is monotone along a segment, so limits at the nodes hold
//! along it):
//! - b_j <= v_max^2;
//! - the yaw rate omega = kappa_j v within [omega_min, omega_max]: b_j <= (omega_max/kappa_j)^2
//!   when kappa_j > 0, (omega_min/kappa_j)^2 when kappa_j < 0;
//! - both wheels' rim speeds |v +- omega d_w/2| <= v_wheel: b_j <= (v_wheel/(1 + |kappa_j| d_w/2))^2;
//! - the friction circle ||(a_i, kappa_j b_j)|| <= mu g_eff at both ends j of every segment i.
//!
//! A closed lap identifies node N with node 0 (b_0 = b_N); an open path fixes the end speeds.

use super::socp::{Affine, Socp};
use super::BoundError;

/// The limits the profile respects.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Highest speed, m/s.
    pub v_max: f64,
    /// Highest yaw rate (left turns), rad/s, >= 0.
    pub omega_max: f64,
    /// Lowest yaw rate (right turns), rad/s, <= 0.
    pub omega_min: f64,
    /// Highest rim speed of either wheel, m/s (`None`: no limit).
    pub wheel_speed: Option<f64>,
    /// Half the wheel separation d_w/2, m.
    pub half_track: f64,
    /// Radius of the friction circle mu g_eff, m/s^2.
    pub grip: f64,
}

impl Limits {
    /// The highest speed at a node of signed curvature `kappa` from the speed, yaw-rate and
    /// wheel limits, m/s.
    pub fn node_speed_cap(&self, kappa: f64) -> f64 {
        let mut cap = self.v_max;
        if kappa > 0.0 {
            cap = cap.min(self.omega_max / kappa);
        } else if kappa < 0.0 {
            cap = cap.min(self.omega_min / kappa);
        }
        if let Some(w) = self.wheel_speed {
            cap = cap.min(w / (1.0 + kappa.abs() * self.half_track));
        }
        cap.max(0.0)
    }
}

/// How the path's ends are tied.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Ends {
    /// A closed lap: the last segment ends at node 0 (b_0 = b_N).
    Closed,
    /// An open path with given speeds at its first and last node, m/s.
    Open {
        /// Speed at the first node.
        v_start: f64,
        /// Speed at the last node.
        v_end: f64,
    },
}

/// A solved profile.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    /// Speed at each node, m/s.
    pub v: Vec<f64>,
    /// Tangential acceleration on each segment, m/s^2.
    pub a: Vec<f64>,
    /// Time on each segment, s (2 ds / (v_i + v_(i+1))).
    pub dt: Vec<f64>,
    /// Total time, s.
    pub time: f64,
}

/// The minimum-time profile on the path of segment lengths `ds` and node curvatures `kappa`
/// (as many as segments for a closed lap, one more for an open path).
pub fn speed_profile(
    ds: &[f64],
    kappa: &[f64],
    limits: &Limits,
    ends: Ends,
) -> Result<Profile, BoundError> {
    let n = ds.len();
    let m = match ends {
        Ends::Closed => n,
        Ends::Open { .. } => n + 1,
    };
    if kappa.len() != m || n == 0 {
        return Err(BoundError::Path(format!(
            "{n} segments need {m} node curvatures, got {}",
            kappa.len()
        )));
    }
    let next = |i: usize| (i + 1) % m;
    let (b, c, a, d) = (0, m, 2 * m, 2 * m + n);
    let mut prog = Socp::new(2 * m + 2 * n);
    let mut eq = Vec::with_capacity(n + 2);
    for (i, &len) in ds.iter().enumerate() {
        prog.linear_cost(d + i, 2.0 * len);
        eq.push(
            Affine::var(b + next(i), 1.0)
                .plus(b + i, -1.0)
                .plus(a + i, -2.0 * len),
        );
    }
    if let Ends::Open { v_start, v_end } = ends {
        eq.push(Affine::var(b, 1.0).plus_constant(-v_start * v_start));
        eq.push(Affine::var(b + n, 1.0).plus_constant(-v_end * v_end));
    }
    prog.zero(&eq);
    let mut lin = Vec::with_capacity(2 * m);
    for (j, &k) in kappa.iter().enumerate() {
        let cap = limits.node_speed_cap(k);
        lin.push(Affine::var(b + j, -1.0).plus_constant(cap * cap));
        lin.push(Affine::var(c + j, 1.0));
    }
    prog.nonnegative(&lin);
    for j in 0..m {
        // c_j^2 <= b_j * 1.
        prog.second_order(&[
            Affine::var(b + j, 1.0).plus_constant(1.0),
            Affine::var(c + j, 2.0),
            Affine::var(b + j, 1.0).plus_constant(-1.0),
        ]);
    }
    for i in 0..n {
        // d_i (c_i + c_(i+1)) >= 1.
        let j = next(i);
        prog.second_order(&[
            Affine::var(d + i, 1.0).plus(c + i, 1.0).plus(c + j, 1.0),
            Affine::constant(2.0),
            Affine::var(d + i, 1.0).plus(c + i, -1.0).plus(c + j, -1.0),
        ]);
        for e in [i, j] {
            prog.second_order(&[
                Affine::constant(limits.grip),
                Affine::var(a + i, 1.0),
                Affine::var(b + e, kappa[e]),
            ]);
        }
    }
    let sol = prog.solve("speed profile")?;
    let mut v: Vec<f64> = (0..m).map(|j| sol.x[b + j].max(0.0).sqrt()).collect();
    if let Ends::Open { v_start, v_end } = ends {
        // The ends are given: take them as given rather than through the square root of the
        // solver's b, which turns a residual of 1e-11 at rest into a speed of 3e-6.
        v[0] = v_start;
        v[n] = v_end;
    }
    let acc: Vec<f64> = (0..n).map(|i| sol.x[a + i]).collect();
    let dt: Vec<f64> = (0..n).map(|i| 2.0 * ds[i] / (v[i] + v[next(i)])).collect();
    let time: f64 = dt.iter().sum();
    if !time.is_finite() {
        return Err(BoundError::Path(
            "the speed profile stops on a segment (two consecutive nodes at rest)".into(),
        ));
    }
    Ok(Profile {
        v,
        a: acc,
        dt,
        time,
    })
}
