//! The paper's analysis over c.g. position and speed (Section II-C): the stability region of
//! eq. (3) over a (d, v_eq) grid (Figure 2), the DC gain of P(delta_e -> omega) (Figure 3), and
//! the singular values of P1 and P2 over frequency (Figure 4).

use crate::model::LpvPlant;
use crate::numeric::{bisect, Stop};
use crate::robot::Robot;
use nalgebra::{Complex, Matrix2};

/// A grid of c.g. offsets and speeds at one yaw rate.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// c.g. offsets d, m.
    pub d: Vec<f64>,
    /// Speeds v_eq, m/s.
    pub v: Vec<f64>,
    /// Yaw rate omega_eq, rad/s.
    pub omega: f64,
}

impl Grid {
    /// The paper's grid: d in [-6, 6] cm, v_eq in [0, 5] m/s, omega_eq = 1.2, with `nd` x `nv`
    /// points (the default map is 201 x 101).
    pub fn paper(nd: usize, nv: usize) -> Grid {
        let lin = |a: f64, b: f64, n: usize| -> Vec<f64> {
            (0..n)
                .map(|i| a + (b - a) * i as f64 / (n.max(2) - 1) as f64)
                .collect()
        };
        Grid {
            d: lin(-0.06, 0.06, nd),
            v: lin(0.0, 5.0, nv),
            omega: 1.2,
        }
    }
}

/// The largest real part of the poles of eq. (3) (negative: stable).
pub fn max_real_pole(robot: &Robot, v_eq: f64, omega_eq: f64) -> f64 {
    LpvPlant::new(robot, v_eq, omega_eq)
        .a
        .complex_eigenvalues()
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// DC gain matrix of P(e_bar, delta_e) -> (v, omega): -C A^-1 B; `None` if A is singular.
pub fn dc_gain(p: &LpvPlant) -> Option<Matrix2<f64>> {
    let inv = p.a.try_inverse()?;
    Some(-(p.c * inv * p.b))
}

/// Singular values (descending) of P(j w).
pub fn plant_sigma(p: &LpvPlant, w: f64) -> [f64; 2] {
    let s = Complex::new(0.0, w);
    let mut m = nalgebra::Matrix4::<Complex<f64>>::identity() * s;
    m -= p.a.map(|x| Complex::new(x, 0.0));
    let inv = match m.try_inverse() {
        Some(i) => i,
        None => return [f64::INFINITY, f64::INFINITY],
    };
    let g = p.c.map(|x| Complex::new(x, 0.0)) * inv * p.b.map(|x| Complex::new(x, 0.0));
    let sv = g.singular_values();
    [sv[0].max(sv[1]), sv[0].min(sv[1])]
}

/// Max real pole over the grid: `z[iv][id]`.
pub fn stability_map(robot: &Robot, grid: &Grid) -> Vec<Vec<f64>> {
    grid.v
        .iter()
        .map(|&v| {
            grid.d
                .iter()
                .map(|&d| max_real_pole(&robot.clone().with_cg_offset(d), v, grid.omega))
                .collect()
        })
        .collect()
}

/// DC gain of P(delta_e -> omega) over the grid, NaN where the plant is unstable (the DC gain
/// is then undefined): `z[iv][id]`.
pub fn dc_gain_map(robot: &Robot, grid: &Grid) -> Vec<Vec<f64>> {
    grid.v
        .iter()
        .map(|&v| {
            grid.d
                .iter()
                .map(|&d| {
                    let r = robot.clone().with_cg_offset(d);
                    let p = LpvPlant::new(&r, v, grid.omega);
                    if max_real_pole(&r, v, grid.omega) >= 0.0 {
                        return f64::NAN;
                    }
                    dc_gain(&p).map_or(f64::NAN, |g| g[(1, 1)])
                })
                .collect()
        })
        .collect()
}

/// For each speed of the grid, the smallest offset d on the grid at which the plant is still
/// stable scanning down from d = 0 (the marginal d = -rho of the paper), or NaN if it is stable
/// over the whole negative range.
pub fn marginal_offsets(robot: &Robot, grid: &Grid) -> Vec<f64> {
    grid.v
        .iter()
        .map(|&v| {
            let f = |d: f64| max_real_pole(&robot.clone().with_cg_offset(d), v, grid.omega);
            let dmin = grid.d.iter().copied().fold(f64::INFINITY, f64::min);
            if f(0.0) >= 0.0 {
                return 0.0;
            }
            if f(dmin) < 0.0 {
                return f64::NAN;
            }
            // Bisection between dmin (unstable) and 0 (stable).
            bisect(dmin, 0.0, Stop::Halvings(60), |d| f(d) < 0.0).b
        })
        .collect()
}
