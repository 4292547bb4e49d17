//! Model-vs-physics validation: the same inner loop and command sequence on every plant, and
//! the differences between each pair of plants per signal. Also the LPV model frozen at one
//! operating point against the physics plant, for manoeuvres of growing size, to show how the
//! difference grows with how far the motion leaves the operating point.

use super::run::{run_case, RunResult};
use crate::control::PiController;
use crate::control::{Command, ScriptedCommands};
use crate::model::{LpvPlant, Pose};
use crate::plant::PlantKind;
use crate::plant::{build_plant, LpvModelPlant, Plant};
use crate::scene::Scene;
use crate::sim::columns::{self, Column};
use crate::sim::{simulate, Record, SimConfig};
use rayon::prelude::*;
use std::borrow::Cow;

/// The signals compared, from the record's column table (name, unit, accessor).
pub const SIGNALS: [Column; 7] = [
    columns::V,
    columns::OMEGA,
    columns::X,
    columns::Y,
    columns::THETA,
    columns::I_R,
    columns::I_L,
];

/// The values of column `c` in `r` (empty when `r` does not have it).
pub fn signal<'a>(r: &'a Record, c: &Column) -> Cow<'a, [f64]> {
    c.values(r).unwrap_or(Cow::Borrowed(&[]))
}

/// The difference of one signal between two plants.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// First plant.
    pub a: PlantKind,
    /// Second plant.
    pub b: PlantKind,
    /// Robot name.
    pub robot: String,
    /// Signal name.
    pub signal: &'static str,
    /// Largest |a - b| over the common samples.
    pub max_abs: f64,
    /// RMS of a - b.
    pub rms: f64,
    /// Range (max - min) of the signal on plant `b`, to judge the difference against.
    pub range: f64,
}

/// Max and RMS of the difference of two series over their common length.
pub fn difference(a: &[f64], b: &[f64]) -> (f64, f64) {
    let n = a.len().min(b.len());
    if n == 0 {
        return (f64::NAN, f64::NAN);
    }
    let (mut mx, mut ss) = (0.0f64, 0.0);
    for i in 0..n {
        let d = a[i] - b[i];
        mx = mx.max(d.abs());
        ss += d * d;
    }
    (mx, (ss / n as f64).sqrt())
}

/// max - min of `x` (NaN-free input; -inf for an empty one).
pub fn range(x: &[f64]) -> f64 {
    let lo = x.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    hi - lo
}

/// Runs every robot of a command-sequence scene on all three plants (in parallel) and compares
/// each pair per signal. Returns the runs too, for figures.
pub fn validate(scene: &Scene) -> (Vec<RunResult>, Vec<Comparison>) {
    let jobs: Vec<(usize, PlantKind)> = (0..scene.robots.len())
        .flat_map(|i| PlantKind::ALL.iter().map(move |&p| (i, p)))
        .collect();
    let runs: Vec<RunResult> = jobs
        .par_iter()
        .map(|&(i, p)| run_case(scene, i, p, |_| {}))
        .collect();
    let mut cmp = Vec::new();
    for (i, (case, _)) in scene.robots.iter().enumerate() {
        let of =
            |p: PlantKind| &runs[i * 3 + PlantKind::ALL.iter().position(|q| *q == p).unwrap_or(0)];
        for (a, b) in [
            (PlantKind::Lpv, PlantKind::Nonlinear),
            (PlantKind::Lpv, PlantKind::Physics),
            (PlantKind::Nonlinear, PlantKind::Physics),
        ] {
            for c in &SIGNALS {
                let (sa, sb) = (signal(&of(a).record, c), signal(&of(b).record, c));
                let (max_abs, rms) = difference(&sa, &sb);
                cmp.push(Comparison {
                    a,
                    b,
                    robot: case.name.clone(),
                    signal: c.name,
                    max_abs,
                    rms,
                    range: range(&sb),
                });
            }
        }
    }
    (runs, cmp)
}

/// One point of the departure study.
#[derive(Clone, Debug, PartialEq)]
pub struct Departure {
    /// Robot name.
    pub robot: String,
    /// Size of the manoeuvre: the step in omega_c (rad/s) away from the operating point; the
    /// step in v_c is half of it in m/s.
    pub amplitude: f64,
    /// Largest |omega_lpv - omega_physics| over the run, rad/s.
    pub max_abs_omega: f64,
    /// Largest |v_lpv - v_physics|, m/s.
    pub max_abs_v: f64,
    /// Largest position difference, m.
    pub max_position: f64,
}

/// Starts at the equilibrium of (2 m/s, 1.2 rad/s) and steps (v_c, omega_c) by
/// (a/2, a) for 1.5 s then back for 1.5 s, on the LPV model *frozen* at (2, 1.2) and on `other`
/// (normally the physics plant), for each amplitude a.
pub fn departure_study(scene: &Scene, other: PlantKind, amplitudes: &[f64]) -> Vec<Departure> {
    let (v0, w0) = (2.0, 1.2);
    let mut jobs = Vec::new();
    for (case, robot) in &scene.robots {
        for &a in amplitudes {
            jobs.push((case.clone(), robot.clone(), a));
        }
    }
    jobs.par_iter()
        .map(|(case, robot, a)| {
            let a = *a;
            let gains = case.gains.gains();
            let inner_dt = 1.0 / scene.inner.rate_hz;
            let eq = LpvPlant::new(robot, v0, w0).equilibrium();
            let run = |plant: &mut dyn Plant| {
                let mut inner =
                    PiController::new(robot, gains, inner_dt, scene.inner.discretization);
                if let Some((x, u)) = eq {
                    plant.set_motion(x[0], x[1], x[2], x[3]);
                    inner.preload(u[0], u[1]);
                }
                let mut outer = ScriptedCommands(move |t| {
                    if t < 1.5 {
                        Command {
                            v_c: v0 + 0.5 * a,
                            omega_c: w0 + a,
                        }
                    } else {
                        Command {
                            v_c: v0,
                            omega_c: w0,
                        }
                    }
                });
                let cfg = SimConfig {
                    outer_rate_hz: scene.inner.rate_hz,
                    inner_rate_hz: scene.inner.rate_hz,
                    plant_substeps: scene.plant.substeps,
                    t_final: 3.0,
                    ..SimConfig::default()
                };
                simulate(plant, &mut inner, &mut outer, &cfg, &mut ())
            };
            let mut frozen = LpvModelPlant::new(robot.clone(), Pose::default(), f64::INFINITY);
            let r_lpv = run(&mut frozen);
            let mut p = build_plant(other, robot, Pose::default(), &scene.plant, &[]);
            let r_oth = run(p.as_mut());
            let (dw, _) = difference(&r_lpv.omega, &r_oth.omega);
            let (dv, _) = difference(&r_lpv.v, &r_oth.v);
            let n = r_lpv.len().min(r_oth.len());
            let dp = (0..n)
                .map(|k| (r_lpv.x[k] - r_oth.x[k]).hypot(r_lpv.y[k] - r_oth.y[k]))
                .fold(0.0, f64::max);
            Departure {
                robot: case.name.clone(),
                amplitude: a,
                max_abs_omega: dw,
                max_abs_v: dv,
                max_position: dp,
            }
        })
        .collect()
}
