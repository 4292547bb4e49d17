//! The analysis `diffdrive analyze` prints: poles and stability of eq. (3), the poles of
//! eq. (2) alone, the DC gain and the low-frequency singular values at one operating point.
//! Serialised as the `analyze --json` object (units in `docs/json-units.md`).

use super::maps::{dc_gain, plant_sigma};
use crate::model::{mechanical_eigenvalues, LpvPlant};
use crate::robot::Robot;
use serde::Serialize;

/// A pole, 1/s.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Pole {
    /// Real part, 1/s.
    pub re: f64,
    /// Imaginary part, 1/s.
    pub im: f64,
}

/// The singular values of P(j omega) at one low frequency.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LowFrequencySigma {
    /// The frequency, rad/s.
    pub omega: f64,
    /// sigma_max and sigma_min, dB.
    pub sigma_db: [f64; 2],
}

/// The analysis of eq. (3) at one operating point.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlantAnalysis {
    /// The robot file, as given.
    pub robot: String,
    /// c.g. offset d, m.
    pub cg_offset: f64,
    /// Operating speed, m/s.
    pub v_eq: f64,
    /// Operating yaw rate, rad/s.
    pub omega_eq: f64,
    /// Every pole of eq. (3) in the open left half-plane.
    pub stable: bool,
    /// The poles of eq. (3), 1/s.
    pub poles: Vec<Pole>,
    /// DC gain from (e_bar, delta_e) (columns) to (v, omega) (rows), (m/s)/V and (rad/s)/V;
    /// `None` when A is singular.
    pub dc_gain: Option<[[f64; 2]; 2]>,
    /// Whether the DC gain is a steady state (the plant is stable).
    pub dc_gain_meaningful: bool,
    /// The poles of eq. (2) alone (no motors), sorted by real then imaginary part, 1/s.
    pub mechanical_poles: Vec<Pole>,
    /// Singular values at 0.01 rad/s.
    pub low_frequency_sigma: LowFrequencySigma,
}

/// The frequency of [`PlantAnalysis::low_frequency_sigma`], rad/s.
pub const LOW_OMEGA: f64 = 1e-2;

/// Analyses `robot` (read from `file`) at (v, omega); `Err` when the poles cannot be computed.
pub fn analyze_plant(
    file: &str,
    robot: &Robot,
    v: f64,
    omega: f64,
) -> Result<PlantAnalysis, String> {
    let p = LpvPlant::new(robot, v, omega);
    let a_p = nalgebra::DMatrix::from_column_slice(4, 4, p.a.as_slice());
    let poles = crate::linear::eigenvalues(&a_p).map_err(|e| e.to_string())?;
    let stable = poles.iter().all(|z| z.re < 0.0);
    let mut mech = mechanical_eigenvalues(robot, v, omega).to_vec();
    mech.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    let pole = |z: &nalgebra::Complex<f64>| Pole { re: z.re, im: z.im };
    let sv = plant_sigma(&p, LOW_OMEGA);
    let db = |x: f64| 20.0 * x.log10();
    Ok(PlantAnalysis {
        robot: file.to_string(),
        cg_offset: robot.cg_offset,
        v_eq: v,
        omega_eq: omega,
        stable,
        poles: poles.iter().map(pole).collect(),
        dc_gain: dc_gain(&p).map(|g| [[g[(0, 0)], g[(0, 1)]], [g[(1, 0)], g[(1, 1)]]]),
        dc_gain_meaningful: stable,
        mechanical_poles: mech.iter().map(pole).collect(),
        low_frequency_sigma: LowFrequencySigma {
            omega: LOW_OMEGA,
            sigma_db: [db(sv[0]), db(sv[1])],
        },
    })
}
