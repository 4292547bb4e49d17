//! Running one robot of a scene on one plant: build the plant, the inner loop and the task's
//! outer loop, simulate, and compute the metrics a report needs.

use crate::control::mpc::RacingMpc;
use crate::control::{PiController, TrackingController};
use crate::model::{LpvPlant, Pose};
use crate::plant::build_plant;
use crate::plant::Measurement;
use crate::scene::schema::{sequence_at, PlantKind, Task};
use crate::scene::Scene;
use crate::sim::{simulate, Command, OuterLoop, Record, ScriptedCommands, SimConfig};
use crate::track::{analyse_run, Footprint};
use std::collections::BTreeMap;

/// A placeholder outer loop (never run: the racing MPC is driven directly).
struct NoOuter;

impl OuterLoop for NoOuter {
    fn command(&mut self, _m: &Measurement) -> Command {
        Command::default()
    }
}

/// The result of one run.
#[derive(Clone, Debug)]
pub struct RunResult {
    /// Scene name.
    pub scene: String,
    /// Robot name (from the scene).
    pub robot: String,
    /// Plant it ran on.
    pub plant: PlantKind,
    /// The time series.
    pub record: Record,
    /// Named metrics in SI units (see [`tracking_metrics`]).
    pub metrics: BTreeMap<String, f64>,
    /// `completed`, `diverged`, `aborted`, plus `+saturation` / `+slip` when they happened.
    pub outcome: String,
    /// Human-readable notes (divergence time, guideline warnings).
    pub notes: Vec<String>,
    /// Track borders (for figures), empty without a track.
    pub borders: Vec<Vec<(f64, f64)>>,
    /// MPC predicted horizons (x, y), one every [`HORIZON_EVERY`] steps; empty without an MPC.
    pub horizons: Vec<Vec<(f64, f64)>>,
}

impl RunResult {
    /// The metrics as a JSON object (non-finite values become null).
    pub fn metrics_json(&self) -> serde_json::Map<String, serde_json::Value> {
        self.metrics
            .iter()
            .map(|(k, v)| (k.clone(), crate::report::finite_or_null(*v)))
            .collect()
    }
}

/// Friction use above which a real robot would slip.
pub const SLIP_THRESHOLD: f64 = 1.0;

/// Runs robot `case` of `scene` on `plant`. `on_tick` gets the simulated time at every outer
/// tick (for progress bars).
pub fn run_case(
    scene: &Scene,
    case: usize,
    plant: PlantKind,
    on_tick: impl FnMut(f64),
) -> RunResult {
    run_case_dumping(scene, case, plant, None, on_tick)
}

/// An MPC that keeps a predicted horizon every [`HORIZON_EVERY`] steps (for figures) and, when
/// given a folder, writes each step's QP as JSON (`qp-00000.json`, ...; the format is documented
/// on [`crate::control::mpc::qp::QpExport`]).
struct DumpingMpc<'a> {
    mpc: &'a mut RacingMpc,
    dir: Option<std::path::PathBuf>,
    step: usize,
    errors: usize,
    horizons: Vec<Vec<(f64, f64)>>,
}

/// One predicted horizon is kept every this many MPC steps (1 s at 15 Hz).
pub const HORIZON_EVERY: usize = 15;

impl OuterLoop for DumpingMpc<'_> {
    fn command(&mut self, m: &Measurement) -> Command {
        let c = self.mpc.command(m);
        if let (Some(dir), Some(qp)) = (&self.dir, self.mpc.export_qp()) {
            let path = dir.join(format!("qp-{:05}.json", self.step));
            if qp.write_json(&path).is_err() {
                self.errors += 1;
            }
            // Beside it, the same QP in Clarabel's own file format (load_from_file reads it).
            let native = dir.join(format!("qp-{:05}.clarabel.json", self.step));
            if self.mpc.save_qp_clarabel(&native).is_err() {
                self.errors += 1;
            }
        }
        if self.step.is_multiple_of(HORIZON_EVERY) {
            self.horizons.push(self.mpc.predicted_path());
        }
        self.step += 1;
        c
    }
    fn telemetry(&self) -> Vec<(&'static str, f64)> {
        self.mpc.telemetry()
    }
    fn finished(&self, m: &Measurement) -> bool {
        self.mpc.finished(m)
    }
    fn abort(&self) -> Option<String> {
        self.mpc.abort()
    }
}

/// [`run_case`], writing each MPC step's QP into `dump_qp` when given (racing scenes only).
pub fn run_case_dumping(
    scene: &Scene,
    case: usize,
    plant: PlantKind,
    dump_qp: Option<&std::path::Path>,
    on_tick: impl FnMut(f64),
) -> RunResult {
    let (rc, robot) = &scene.robots[case];
    let spec = &scene.spec;
    let gains = rc.gains.gains();
    let inner_dt = 1.0 / spec.inner.rate_hz;
    let mut inner = PiController::new(robot, gains, inner_dt, spec.inner.discretization);
    let (start, v0, outer_rate): (Pose, f64, f64) = match &spec.task {
        Task::Commands { .. } => (Pose::default(), 0.0, spec.inner.rate_hz),
        Task::Tracking {
            reference, rate_hz, ..
        } => {
            let (x, y, theta) = reference.start;
            (Pose { x, y, theta }, reference.speed, *rate_hz)
        }
        Task::Racing { mpc, .. } => {
            let track = scene.track.as_ref().expect("a racing scene has a track");
            let (p0, f0, _) = track.at(track.s_start());
            (
                Pose {
                    x: p0.x,
                    y: p0.y,
                    theta: f0.y.atan2(f0.x),
                },
                0.0,
                mpc.rate_hz,
            )
        }
    };
    let walls: Vec<Vec<(f64, f64)>> = match &scene.track {
        Some(track) => [track.left_border(), track.right_border()]
            .iter()
            .map(|b| {
                let mut w: Vec<(f64, f64)> = b.iter().map(|p| (p.x, p.y)).collect();
                if let Some(&first) = w.first() {
                    w.push(first);
                }
                w
            })
            .collect(),
        None => Vec::new(),
    };
    let mut p = build_plant(plant, robot, start, &spec.plant, &walls);
    if v0 != 0.0 {
        // Start on the reference at its speed, at the equilibrium of a straight run, with the
        // inner loop's integrators holding the equilibrium voltages (bumpless start).
        if let Some((x, u)) = LpvPlant::new(robot, v0, 0.0).equilibrium() {
            p.set_motion(x[0], x[1], x[2], x[3]);
            inner.preload(u[0], u[1]);
        }
    }
    let mut notes = Vec::new();
    let mut mpc_ctl: Option<RacingMpc> = None;
    let mut outer: Box<dyn OuterLoop> = match &spec.task {
        Task::Commands { sequence } => {
            let seq = sequence.clone();
            Box::new(ScriptedCommands(move |t| {
                let (v_c, omega_c) = sequence_at(&seq, t);
                Command { v_c, omega_c }
            }))
        }
        Task::Tracking { reference, .. } => {
            let g = scene.tracking_gains().expect("a tracking task has gains");
            Box::new(TrackingController::new(reference.clone(), g))
        }
        Task::Racing { laps, mpc, .. } => {
            let track = scene.track.clone().expect("a racing scene has a track");
            let cfg = mpc
                .config(*laps)
                .expect("the scene loader validated the MPC settings");
            mpc_ctl = Some(RacingMpc::new(track, robot.clone(), gains, cfg));
            Box::new(NoOuter)
        }
    };
    let mut dumping = mpc_ctl.as_mut().map(|m| DumpingMpc {
        mpc: m,
        dir: dump_qp.map(|d| d.to_path_buf()),
        step: 0,
        errors: 0,
        horizons: Vec::new(),
    });
    let outer_ref: &mut dyn OuterLoop = match dumping.as_mut() {
        Some(d) => d,
        None => outer.as_mut(),
    };
    if let Task::Tracking { reference, .. } = &spec.task {
        let g = scene.tracking_gains().expect("a tracking task has gains");
        let w_r = reference.max_curvature() * reference.speed;
        let (b_v, b_w) = paper_bandwidths(gains);
        for w in g.guideline_warnings(reference.speed, w_r, b_v, b_w) {
            notes.push(format!("warning: {w} (B_v, B_omega of Table II)"));
        }
    }
    let cfg = SimConfig {
        outer_rate_hz: outer_rate,
        inner_rate_hz: spec.inner.rate_hz,
        plant_substeps: spec.plant.substeps,
        t_final: scene.duration(),
        stop_on_collision: matches!(spec.task, Task::Racing { .. }),
    };
    let record = simulate(p.as_mut(), &mut inner, outer_ref, &cfg, on_tick);
    let horizons = dumping
        .as_mut()
        .map(|d| std::mem::take(&mut d.horizons))
        .unwrap_or_default();
    if let Some(d) = &dumping {
        if d.errors > 0 {
            notes.push(format!("{} QP files could not be written", d.errors));
        }
    }
    drop(dumping);
    let mut metrics = match &spec.task {
        Task::Tracking { reference, .. } => {
            tracking_metrics(&record, reference.max_curvature() * reference.speed)
        }
        Task::Commands { .. } | Task::Racing { .. } => common_metrics(&record),
    };
    if let (Some(m), Some(track)) = (&mpc_ctl, &scene.track) {
        let fp = Footprint {
            length: robot.chassis_length,
            width: robot.chassis_width,
        };
        let rep = analyse_run(track, &fp, &record.t, &record.x, &record.y, &record.theta);
        metrics.insert(
            "lap_time_s".into(),
            rep.lap_times.first().copied().unwrap_or(f64::NAN),
        );
        metrics.insert("laps_completed".into(), rep.lap_times.len() as f64);
        metrics.insert("track_violations".into(), rep.violations.violating as f64);
        metrics.insert("max_violation_m".into(), rep.violations.max_depth);
        metrics.insert("qp_failures".into(), m.stats().qp_failures as f64);
        metrics.insert(
            "mpc_reinitializations".into(),
            m.stats().reinitializations as f64,
        );
        metrics.insert("mpc_reinit_solves".into(), m.stats().reinit_solves as f64);
        metrics.insert(
            "mpc_inset_crossings".into(),
            m.stats().inset_crossings as f64,
        );
        let collisions = record
            .events
            .iter()
            .filter(|e| matches!(e, crate::plant::PlantEvent::Collision { .. }))
            .count();
        metrics.insert("wall_collisions".into(), collisions as f64);
        let ratio = ((spec.inner.rate_hz / cfg.outer_rate_hz).round() as usize).max(1);
        let mut ticks: Vec<f64> = record
            .extra("mpc_tick_ms")
            .unwrap_or(&[])
            .iter()
            .step_by(ratio)
            .copied()
            .filter(|v| v.is_finite())
            .collect();
        ticks.sort_by(f64::total_cmp);
        let q = |f: f64| -> f64 {
            if ticks.is_empty() {
                f64::NAN
            } else {
                ticks[((ticks.len() - 1) as f64 * f).round() as usize]
            }
        };
        metrics.insert("mpc_step_ms_median".into(), q(0.5));
        metrics.insert("mpc_step_ms_p99".into(), q(0.99));
        metrics.insert("mpc_step_ms_max".into(), q(1.0));
    }
    let mut outcome = record
        .outcome
        .as_ref()
        .map_or("completed", |o| o.name())
        .to_string();
    if let Some(
        crate::sim::Outcome::Diverged { t, reason } | crate::sim::Outcome::Aborted { t, reason },
    ) = &record.outcome
    {
        notes.push(format!("{outcome} at t = {t:.3} s: {reason}"));
    }
    if record.saturated.iter().any(|&s| s) {
        outcome.push_str("+saturation");
    }
    if metrics
        .get("max_friction_use")
        .is_some_and(|&f| f > SLIP_THRESHOLD)
    {
        outcome.push_str("+slip");
    }
    RunResult {
        scene: spec.name.clone(),
        robot: rc.name.clone(),
        plant,
        record,
        metrics,
        outcome,
        notes,
        borders: walls,
        horizons,
    }
}

/// The inner-loop bandwidths (B_v, B_omega) the paper's Table II gives for its designs, used for
/// the tracker's guideline check when the gains are D-I or D-II; otherwise those of D-I.
pub fn paper_bandwidths(gains: crate::control::PiGains) -> (f64, f64) {
    if gains == crate::control::PiGains::D2 {
        (9.05, 19.05)
    } else {
        (9.02, 18.26)
    }
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter()
        .fold(0.0, |m: f64, v| if v.is_nan() { m } else { m.max(v.abs()) })
}

/// Metrics every run has: `max_abs_delta_voltage`, `max_abs_voltage` (V),
/// `max_friction_use`, `saturated_fraction`, `duration_s`.
pub fn common_metrics(r: &Record) -> BTreeMap<String, f64> {
    let delta: Vec<f64> = r.e_r.iter().zip(&r.e_l).map(|(a, b)| a - b).collect();
    let mut m = BTreeMap::new();
    m.insert("max_abs_delta_voltage".into(), max_abs(&delta));
    m.insert(
        "max_abs_voltage".into(),
        max_abs(&r.e_r).max(max_abs(&r.e_l)),
    );
    m.insert("max_friction_use".into(), max_abs(&r.friction_use));
    let sat = r.saturated.iter().filter(|&&s| s).count();
    m.insert(
        "saturated_fraction".into(),
        if r.is_empty() {
            0.0
        } else {
            sat as f64 / r.len() as f64
        },
    );
    m.insert("duration_s".into(), r.t.last().copied().unwrap_or(0.0));
    m
}

/// Tracking metrics (SI): `max_abs_x_error`, `max_abs_y_error` (m), `max_abs_heading_error`
/// (rad), `rms_y_error` (m), `omega_overshoot` (% of the largest reference yaw rate
/// `omega_r_max`, by which the peak |omega| exceeds it), plus [`common_metrics`].
pub fn tracking_metrics(r: &Record, omega_r_max: f64) -> BTreeMap<String, f64> {
    let mut m = common_metrics(r);
    let col = |n: &str| r.extra(n).unwrap_or(&[]);
    m.insert("max_abs_x_error".into(), max_abs(col("x_e")));
    m.insert("max_abs_y_error".into(), max_abs(col("y_e")));
    m.insert("max_abs_heading_error".into(), max_abs(col("theta_e")));
    let ye = col("y_e");
    let rms = if ye.is_empty() {
        0.0
    } else {
        (ye.iter().map(|v| v * v).sum::<f64>() / ye.len() as f64).sqrt()
    };
    m.insert("rms_y_error".into(), rms);
    let overshoot = if omega_r_max > 0.0 {
        ((max_abs(&r.omega) - omega_r_max) / omega_r_max * 100.0).max(0.0)
    } else {
        0.0
    };
    m.insert("omega_overshoot".into(), overshoot);
    m
}
