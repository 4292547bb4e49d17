//! Running one robot of a scene on one plant, in three steps: [`build`] the plant, the inner loop
//! and the task's outer loop; simulate them ([`simulate_setup`], [`crate::sim::simulate`]);
//! evaluate the record ([`super::evaluate::evaluate`]) into a [`RunResult`].

pub use super::evaluate::RunResult;
use super::observers::RacingCapture;
use crate::control::mpc::{MpcStats, RacingMpc};
use crate::control::{Command, OuterLoop, PiController, ScriptedCommands, TrackingController};
use crate::model::{LpvPlant, Pose};
use crate::plant::{build_plant, Plant, PlantKind};
use crate::scene::schema::{sequence_at, CommandPiece};
use crate::scene::{Scene, SceneTask};
use crate::sim::{
    simulate, simulate_on_track, Observer, OnOuterTick, Record, SimConfig, TrackLimitMode,
    TrackLimits,
};
use std::path::PathBuf;

/// The settings a race ran with, for its JSON: every option that changes the lap.
pub(super) fn race_settings(
    scene: &Scene,
    case: usize,
    plant: PlantKind,
) -> Option<serde_json::Value> {
    let SceneTask::Racing {
        mpc, track_limits, ..
    } = &scene.task
    else {
        return None;
    };
    let (_, robot) = &scene.robots[case];
    let footprint = crate::track::Footprint::of(robot);
    let contact = match plant {
        PlantKind::Physics => format!("{:?}", scene.plant.wheel_contact),
        _ => "model (wheels always grip)".to_string(),
    };
    Some(serde_json::json!({
        "horizon": mpc.horizon,
        "rate_hz": mpc.rate_hz,
        "contact": contact,
        "mu": robot.contact.friction_coefficient,
        "v_max": mpc.v_max,
        "border_inset": mpc.border_inset.metres(&footprint),
        "track_limits": track_limits.name(),
        "kinematics": format!("{:?}", mpc.kinematics),
        "border_slack": format!("{:?}", mpc.border_slack),
        "grip": mpc.grip.map(|g| serde_json::json!({"fraction": g.fraction, "weight": g.weight})),
        "terminal_decel": mpc.terminal_decel,
        "recovery": format!("{:?}", mpc.recovery),
        "restart_below": mpc.restart_below,
        "q_rho": mpc.q_rho,
        "r": mpc.r.0,
        "trust_region": mpc.trust_region,
        "formulation": mpc.formulation.name(),
    }))
}

/// The settings of a run for its JSON: a race's ([`race_settings`]), and `effects` with the
/// effective values when the scene has an `effects` section that changes anything; `None` for
/// other runs.
pub(super) fn run_settings(
    scene: &Scene,
    case: usize,
    plant: PlantKind,
) -> Option<serde_json::Value> {
    let race = race_settings(scene, case, plant);
    if scene.effects == crate::plant::effects::EffectsSpec::default() {
        return race;
    }
    let mut obj = match race {
        Some(serde_json::Value::Object(m)) => m,
        _ => serde_json::Map::new(),
    };
    obj.insert("effects".into(), scene.effects.echo(scene.inner.rate_hz));
    Some(serde_json::Value::Object(obj))
}

/// Options of a run beyond the scene.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Write each MPC step's QP into this folder (racing scenes only).
    pub dump_qp: Option<PathBuf>,
}

/// The task's outer loop, by type, so that observers can read the racing MPC's plan.
pub enum Outer {
    /// A scripted command sequence.
    Commands(ScriptedCommands<Box<dyn Fn(f64) -> Command + Send>>),
    /// The Lyapunov tracker.
    Tracking(TrackingController),
    /// The racing MPC.
    Racing(Box<RacingMpc>),
}

/// Everything a run needs, built from a scene: [`simulate`] it.
pub struct Setup {
    /// The plant, at the task's start.
    pub plant: Box<dyn Plant>,
    /// The inner loop, preloaded for a start in motion.
    pub inner: PiController,
    /// The outer loop.
    pub outer: Outer,
    /// Rates and duration.
    pub sim: SimConfig,
    /// Track walls (closed polylines, m), empty without a track.
    pub walls: Vec<Vec<(f64, f64)>>,
    /// Notes made while building (guideline warnings).
    pub notes: Vec<String>,
}

/// Where a task starts: the reference's start, the track's start line heading along the
/// centre line, or the origin.
fn start_pose(task: &SceneTask) -> Pose {
    match task {
        SceneTask::Commands { .. } => Pose::default(),
        SceneTask::Tracking { reference, .. } => {
            let (x, y, theta) = reference.start;
            Pose { x, y, theta }
        }
        SceneTask::Racing { track, .. } => track.start_pose(),
    }
}

/// The track's borders as closed polylines (the physics plant's walls, the figures' borders).
fn walls_of(task: &SceneTask) -> Vec<Vec<(f64, f64)>> {
    let SceneTask::Racing { track, .. } = task else {
        return Vec::new();
    };
    [track.left_border(), track.right_border()]
        .iter()
        .map(|b| {
            let mut w: Vec<(f64, f64)> = b.iter().map(|p| (p.x, p.y)).collect();
            if let Some(&first) = w.first() {
                w.push(first);
            }
            w
        })
        .collect()
}

/// Builds the plant, inner loop and outer loop for robot `case` of `scene` on `plant`.
pub fn build(scene: &Scene, case: usize, plant: PlantKind) -> Setup {
    let (rc, robot) = &scene.robots[case];
    let gains = rc.gains.gains();
    let fx = &scene.effects;
    let mut inner = PiController::new(
        &fx.inner_loop_robot(robot),
        gains,
        1.0 / scene.inner.rate_hz,
        scene.inner.discretization,
    );
    let (start, v0) = (start_pose(&scene.task), scene.start_speed());
    let walls = walls_of(&scene.task);
    let p = build_plant(plant, &fx.plant_robot(robot), start, &scene.plant, &walls);
    let rate = scene.inner.rate_hz;
    let mut p = crate::plant::effects::with_effects(p, robot, fx, rate, scene.plant.substeps);
    if v0 != 0.0 {
        // Start on the reference at its speed, at the equilibrium of a straight run, with the
        // inner loop's integrators holding the equilibrium voltages (bumpless start).
        if let Some((x, u)) = LpvPlant::new(robot, v0, 0.0).equilibrium() {
            p.set_motion(x[0], x[1], x[2], x[3]);
            inner.preload(u[0], u[1]);
        }
    }
    let mut notes = fx.rounding_notes(rate);
    let outer = match &scene.task {
        SceneTask::Commands { sequence } => {
            let seq: Vec<CommandPiece> = sequence.clone();
            let f: Box<dyn Fn(f64) -> Command + Send> = Box::new(move |t| {
                let (v_c, omega_c) = sequence_at(&seq, t);
                Command { v_c, omega_c }
            });
            Outer::Commands(ScriptedCommands(f))
        }
        SceneTask::Tracking {
            reference,
            gains: g,
            ..
        } => {
            let w_r = reference.max_curvature() * reference.speed;
            if let Some((b_v, b_w)) = paper_bandwidths(gains) {
                for w in g.guideline_warnings(reference.speed, w_r, b_v, b_w) {
                    notes.push(format!("warning: {w} (B_v, B_omega of Table II)"));
                }
            } else {
                notes.push(
                    "note: guideline check of eqs. (14-15) skipped: the inner-loop gains are \
                     neither D-I nor D-II, and Table II gives bandwidths only for those"
                        .into(),
                );
            }
            Outer::Tracking(TrackingController::new(reference.clone(), *g))
        }
        SceneTask::Racing { track, mpc, .. } => Outer::Racing(Box::new(RacingMpc::new(
            (**track).clone(),
            robot.clone(),
            gains,
            *mpc,
        ))),
    };
    let sim = SimConfig {
        outer_rate_hz: scene.outer_rate_hz(),
        inner_rate_hz: scene.inner.rate_hz,
        plant_substeps: scene.plant.substeps,
        t_final: scene.duration(),
        stop_on_collision: matches!(scene.task, SceneTask::Racing { .. }),
        task_ends_at_t_final: !matches!(scene.task, SceneTask::Racing { .. }),
        feedback: scene.plant.feedback,
        compute_delay_steps: crate::plant::effects::StepDelay::new(fx.compute_delay, rate).steps,
        initial_command: Command {
            v_c: v0,
            omega_c: 0.0,
        },
    };
    Setup {
        plant: p,
        inner,
        outer,
        sim,
        walls,
        notes,
    }
}

/// Runs robot `case` of `scene` on `plant`. `on_tick` gets the simulated time at every outer
/// tick (for progress bars).
pub fn run_case(
    scene: &Scene,
    case: usize,
    plant: PlantKind,
    on_tick: impl FnMut(f64),
) -> RunResult {
    run_case_with(scene, case, plant, &RunOptions::default(), on_tick)
}

/// [`run_case`] with options (QP dumps): [`build`], [`simulate_setup`], then
/// [`super::evaluate::evaluate`].
pub fn run_case_with(
    scene: &Scene,
    case: usize,
    plant: PlantKind,
    opts: &RunOptions,
    on_tick: impl FnMut(f64),
) -> RunResult {
    let setup = build(scene, case, plant);
    let simulated = simulate_setup(setup, scene, case, opts, on_tick);
    super::evaluate::evaluate(scene, case, plant, simulated)
}

/// What a race adds to its record for the evaluation.
pub struct RaceRun {
    /// The track-limit rule as it stands at the end of the run (its first violation).
    pub limits: TrackLimits,
    /// The MPC's counters at the end.
    pub stats: MpcStats,
    /// Wall time of each MPC step, ms (not part of the record: it differs from run to run).
    pub step_ms: Vec<f64>,
    /// Predicted horizons (x, y), one every [`super::observers::HORIZON_EVERY`] steps.
    pub horizons: Vec<Vec<(f64, f64)>>,
}

/// A run simulated and not yet evaluated.
pub struct Simulated {
    /// The time series and the outcome.
    pub record: Record,
    /// Notes made while building and running.
    pub notes: Vec<String>,
    /// Track walls (closed polylines, m), empty without a track.
    pub walls: Vec<Vec<(f64, f64)>>,
    /// The race's extras; `None` for other tasks.
    pub race: Option<RaceRun>,
}

/// Simulates `s` (built from robot `case` of `scene`); `on_tick` gets the simulated time at
/// every outer tick.
pub fn simulate_setup(
    mut s: Setup,
    scene: &Scene,
    case: usize,
    opts: &RunOptions,
    on_tick: impl FnMut(f64),
) -> Simulated {
    let mut progress = OnOuterTick(on_tick);
    let (record, race) = match &mut s.outer {
        Outer::Commands(c) => (
            run(&mut s.plant, &mut s.inner, c, &s.sim, &mut progress),
            None,
        ),
        Outer::Tracking(c) => (
            run(&mut s.plant, &mut s.inner, c, &s.sim, &mut progress),
            None,
        ),
        Outer::Racing(mpc) => {
            let mut capture = RacingCapture::new(opts.dump_qp.clone());
            let (_, robot) = &scene.robots[case];
            let mode = match &scene.task {
                SceneTask::Racing { track_limits, .. } => *track_limits,
                _ => TrackLimitMode::Stop,
            };
            let footprint = crate::track::Footprint::of(robot);
            let mut limits = TrackLimits::new(mpc.track().clone(), footprint, mode);
            let rec = simulate_on_track(
                s.plant.as_mut(),
                &mut s.inner,
                mpc.as_mut(),
                &s.sim,
                &mut (&mut progress, &mut capture),
                Some(&mut limits),
            );
            if capture.dump_errors > 0 {
                s.notes.push(format!(
                    "{} QP files could not be written",
                    capture.dump_errors
                ));
            }
            let race = RaceRun {
                limits,
                stats: mpc.stats(),
                step_ms: capture.step_ms,
                horizons: capture.horizons,
            };
            (rec, Some(race))
        }
    };
    Simulated {
        record,
        notes: s.notes,
        walls: s.walls,
        race,
    }
}

fn run<O: OuterLoop + ?Sized, V: Observer<O> + ?Sized>(
    plant: &mut Box<dyn Plant>,
    inner: &mut PiController,
    outer: &mut O,
    cfg: &SimConfig,
    observer: &mut V,
) -> Record {
    simulate(plant.as_mut(), inner, outer, cfg, observer)
}

/// The inner-loop bandwidths (B_v, B_omega) the paper's Table II gives for its designs, used for
/// the tracker's guideline check: D-I's for [`PiGains::D1`](crate::control::PiGains::D1), D-II's
/// for [`PiGains::D2`](crate::control::PiGains::D2), and `None` for any other gains (Table II
/// has no bandwidths for them).
pub fn paper_bandwidths(gains: crate::control::PiGains) -> Option<(f64, f64)> {
    use crate::control::loop_analysis::PaperTable2;
    use crate::control::PiGains;
    if gains == PiGains::D1 {
        Some((PaperTable2::D1.b_v, PaperTable2::D1.b_omega))
    } else if gains == PiGains::D2 {
        Some((PaperTable2::D2.b_v, PaperTable2::D2.b_omega))
    } else {
        None
    }
}
