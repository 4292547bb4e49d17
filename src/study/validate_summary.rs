//! The `validate --json` object (also written as `validate.json`): the plant comparisons, the
//! outcomes, the Coulomb-wheel comparisons, the grip map and the departure study. Serialised
//! through `serde_json::Value`, so its keys come out sorted; the fields are listed in that
//! order. Non-finite numbers come out as `null`.

use super::grip_map::GripPoint;
use super::validate::{Comparison, Departure};
use super::RunResult;
use serde::Serialize;

/// One signal of one robot compared between two plants.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ComparisonRow {
    /// First plant (`lpv`, `nonlinear`, `physics`).
    pub a: &'static str,
    /// Second plant.
    pub b: &'static str,
    /// Whether both runs completed the whole sequence. When not, the difference covers only the
    /// samples before a run ended and is no agreement, however small.
    pub complete: bool,
    /// Largest |a - b| over the common samples, in the signal's unit.
    pub max_abs: f64,
    /// Range (max - min) of the signal on plant `b`, in the signal's unit.
    pub range: f64,
    /// RMS of a - b, in the signal's unit.
    pub rms: f64,
    /// Robot name.
    pub robot: String,
    /// Signal name (`v` m/s, `omega` rad/s, `x`, `y` m, `theta` rad, `i_r`, `i_l` A).
    pub signal: &'static str,
}

impl ComparisonRow {
    /// The row of `c`, complete when both of its runs in `runs` completed.
    pub fn new(c: &Comparison, runs: &[RunResult]) -> Self {
        ComparisonRow {
            complete: both_completed(c, runs),
            a: c.a.name(),
            b: c.b.name(),
            max_abs: c.max_abs,
            range: c.range,
            rms: c.rms,
            robot: c.robot.clone(),
            signal: c.signal,
        }
    }
}

/// Whether the runs of both plants of `c` (its robot) completed the whole sequence.
pub fn both_completed(c: &Comparison, runs: &[RunResult]) -> bool {
    [c.a, c.b].iter().all(|p| {
        runs.iter()
            .any(|r| r.robot == c.robot && r.plant == *p && r.outcome.is_completed())
    })
}

/// One signal of one robot on the physics plant with Coulomb wheels at friction `mu`, against
/// its nonlinear run on the same commands.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CoulombRow {
    /// Largest |physics - nonlinear|, in the signal's unit.
    pub max_abs: f64,
    /// Coulomb friction coefficient of the wheels (dimensionless).
    pub mu: f64,
    /// Outcome label of the Coulomb run.
    pub outcome: String,
    /// Range (max - min) of the signal on the nonlinear run, in the signal's unit.
    pub range: f64,
    /// RMS of physics - nonlinear, in the signal's unit.
    pub rms: f64,
    /// Robot name.
    pub robot: String,
    /// Signal name.
    pub signal: &'static str,
}

/// One point of the departure study: the LPV model frozen at the operating point against the
/// physics plant.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DepartureRow {
    /// The frozen model: always `lpv-frozen`.
    pub a: &'static str,
    /// The plant it is compared with: always `physics`.
    pub b: &'static str,
    /// Largest |omega_lpv - omega_physics| over the run, rad/s.
    pub max_abs_omega: f64,
    /// Largest |v_lpv - v_physics|, m/s.
    pub max_abs_v: f64,
    /// Largest position difference, m.
    pub max_position: f64,
    /// Step in omega_c away from the operating point, rad/s (the step in v_c is half of it in
    /// m/s).
    pub omega_step: f64,
    /// Robot name.
    pub robot: String,
}

impl From<&Departure> for DepartureRow {
    fn from(d: &Departure) -> Self {
        DepartureRow {
            a: "lpv-frozen",
            b: "physics",
            max_abs_omega: d.max_abs_omega,
            max_abs_v: d.max_abs_v,
            max_position: d.max_position,
            omega_step: d.amplitude,
            robot: d.robot.clone(),
        }
    }
}

/// The outcome of one robot on one plant.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OutcomeRow {
    /// Outcome label (outcome name and flags).
    pub outcome: String,
    /// Plant name.
    pub plant: &'static str,
    /// Robot name.
    pub robot: String,
}

/// The whole `validate --json` object.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ValidateSummary {
    /// Every signal of every robot compared between plant pairs.
    pub comparisons: Vec<ComparisonRow>,
    /// Coulomb-wheel physics runs against the nonlinear runs.
    pub coulomb: Vec<CoulombRow>,
    /// The departure study.
    pub departure: Vec<DepartureRow>,
    /// The grip map: closed-form and measured slide speeds.
    pub grip_map: Vec<GripPoint>,
    /// The outcome of every robot on every plant.
    pub outcomes: Vec<OutcomeRow>,
}

impl ValidateSummary {
    /// The summary of the validation runs `runs` with their comparisons `cmp`, the Coulomb
    /// rows, the grip map and the departure study.
    pub fn new(
        runs: &[RunResult],
        cmp: &[Comparison],
        coulomb: Vec<CoulombRow>,
        grip_map: Vec<GripPoint>,
        dep: &[Departure],
    ) -> Self {
        ValidateSummary {
            comparisons: cmp.iter().map(|c| ComparisonRow::new(c, runs)).collect(),
            coulomb,
            departure: dep.iter().map(DepartureRow::from).collect(),
            grip_map,
            outcomes: runs
                .iter()
                .map(|r| OutcomeRow {
                    outcome: r.label(),
                    plant: r.plant.name(),
                    robot: r.robot.clone(),
                })
                .collect(),
        }
    }
}
