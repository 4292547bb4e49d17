//! The multi-rate simulation loop: an outer controller at its rate (e.g. 15 Hz) sets
//! (v_c, omega_c); the inner loop at its rate (e.g. 1 kHz) turns them into armature voltages; the
//! plant advances in `plant_substeps` steps per inner sample. Everything is recorded at the inner
//! rate. A bad end (divergence) is an [`Outcome`], never a panic.

use crate::control::PiController;
use crate::plant::{Measurement, Plant, PlantEvent};

/// The command the outer loop sends the inner loop.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Command {
    /// Commanded speed v_c, m/s.
    pub v_c: f64,
    /// Commanded yaw rate omega_c, rad/s.
    pub omega_c: f64,
}

/// An outer-loop controller (tracking, racing MPC, or a scripted command sequence).
pub trait OuterLoop: Send {
    /// The command for the next outer period, from the current measurement.
    fn command(&mut self, m: &Measurement) -> Command;
    /// Named values to record at each outer tick (held between ticks), e.g. tracking errors.
    fn telemetry(&self) -> Vec<(&'static str, f64)> {
        Vec::new()
    }
    /// True when the task is over (reference finished, laps done); the run then completes.
    fn finished(&self, _m: &Measurement) -> bool {
        false
    }
    /// A reason to stop early that is the outer loop's to report (e.g. left the track).
    fn abort(&self) -> Option<String> {
        None
    }
}

/// A scripted outer loop: a piecewise-defined command as a function of time.
pub struct ScriptedCommands<F: Fn(f64) -> Command + Send>(pub F);

impl<F: Fn(f64) -> Command + Send> OuterLoop for ScriptedCommands<F> {
    fn command(&mut self, m: &Measurement) -> Command {
        (self.0)(m.t)
    }
}

/// Rates and duration of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig {
    /// Outer-loop rate, Hz.
    pub outer_rate_hz: f64,
    /// Inner-loop rate, Hz.
    pub inner_rate_hz: f64,
    /// Plant steps per inner-loop sample.
    pub plant_substeps: usize,
    /// Longest run, s.
    pub t_final: f64,
    /// End the run (as [`Outcome::Aborted`]) when the chassis hits a wall: on a race track a
    /// real robot's lap ends there.
    pub stop_on_collision: bool,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            outer_rate_hz: 15.0,
            inner_rate_hz: 1000.0,
            plant_substeps: 1,
            t_final: 10.0,
            stop_on_collision: false,
        }
    }
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// Ran to the end (time up or the task finished).
    Completed,
    /// The state became non-finite or ran away.
    Diverged {
        /// When, s.
        t: f64,
        /// What ran away.
        reason: String,
    },
    /// The outer loop stopped the run (e.g. the robot left the track).
    Aborted {
        /// When, s.
        t: f64,
        /// Why.
        reason: String,
    },
}

impl Outcome {
    /// A short name: `completed`, `diverged`, `aborted`.
    pub fn name(&self) -> &'static str {
        match self {
            Outcome::Completed => "completed",
            Outcome::Diverged { .. } => "diverged",
            Outcome::Aborted { .. } => "aborted",
        }
    }
}

/// Time series at the inner-loop rate, plus events and the outcome.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Record {
    /// Time, s.
    pub t: Vec<f64>,
    /// Axle-centre x, m.
    pub x: Vec<f64>,
    /// Axle-centre y, m.
    pub y: Vec<f64>,
    /// Heading, rad.
    pub theta: Vec<f64>,
    /// Speed, m/s.
    pub v: Vec<f64>,
    /// Yaw rate, rad/s.
    pub omega: Vec<f64>,
    /// Commanded speed, m/s.
    pub v_c: Vec<f64>,
    /// Commanded yaw rate, rad/s.
    pub omega_c: Vec<f64>,
    /// Right armature voltage applied, V.
    pub e_r: Vec<f64>,
    /// Left armature voltage applied, V.
    pub e_l: Vec<f64>,
    /// Right armature current, A.
    pub i_r: Vec<f64>,
    /// Left armature current, A.
    pub i_l: Vec<f64>,
    /// Larger friction use of the two wheels (NaN when the plant cannot tell).
    pub friction_use: Vec<f64>,
    /// True where the inner loop's output was clamped by the supply.
    pub saturated: Vec<bool>,
    /// Outer-loop telemetry columns (name, values), held between outer ticks.
    pub extra: Vec<(String, Vec<f64>)>,
    /// Plant events.
    pub events: Vec<PlantEvent>,
    /// How the run ended.
    pub outcome: Option<Outcome>,
}

impl Record {
    /// The telemetry column `name`, if recorded.
    pub fn extra(&self, name: &str) -> Option<&[f64]> {
        self.extra
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    fn push(&mut self, m: &Measurement, cmd: Command, e: (f64, f64), fu: f64, sat: bool) {
        self.t.push(m.t);
        self.x.push(m.pose.x);
        self.y.push(m.pose.y);
        self.theta.push(m.pose.theta);
        self.v.push(m.v);
        self.omega.push(m.omega);
        self.v_c.push(cmd.v_c);
        self.omega_c.push(cmd.omega_c);
        self.e_r.push(e.0);
        self.e_l.push(e.1);
        self.i_r.push(m.i_r);
        self.i_l.push(m.i_l);
        self.friction_use.push(fu);
        self.saturated.push(sat);
    }
}

/// Limits past which a state is called a runaway: |v| (m/s), |omega| (rad/s), |i| (A).
pub const RUNAWAY: (f64, f64, f64) = (50.0, 200.0, 1000.0);

fn runaway(m: &Measurement) -> Option<String> {
    if !m.is_finite() {
        return Some("non-finite state".into());
    }
    if m.v.abs() > RUNAWAY.0 {
        return Some(format!(
            "|v| = {:.3e} m/s exceeds {} m/s",
            m.v.abs(),
            RUNAWAY.0
        ));
    }
    if m.omega.abs() > RUNAWAY.1 {
        return Some(format!(
            "|omega| = {:.3e} rad/s exceeds {} rad/s",
            m.omega.abs(),
            RUNAWAY.1
        ));
    }
    let i = m.i_r.abs().max(m.i_l.abs());
    if i > RUNAWAY.2 {
        return Some(format!("|i| = {i:.3e} A exceeds {} A", RUNAWAY.2));
    }
    None
}

/// Runs `outer` and `inner` on `plant` until `cfg.t_final`, the outer loop's `finished`, or a bad
/// end. `on_tick` is called at every outer tick with the time (for progress bars).
pub fn simulate(
    plant: &mut dyn Plant,
    inner: &mut PiController,
    outer: &mut dyn OuterLoop,
    cfg: &SimConfig,
    mut on_tick: impl FnMut(f64),
) -> Record {
    let dt_inner = 1.0 / cfg.inner_rate_hz;
    let substeps = cfg.plant_substeps.max(1);
    let dt_plant = dt_inner / substeps as f64;
    // The outer loop runs every `ratio` inner samples (rounded: rates are given as in the paper).
    let ratio = ((cfg.inner_rate_hz / cfg.outer_rate_hz).round() as usize).max(1);
    let n_steps = (cfg.t_final * cfg.inner_rate_hz).round() as usize;
    let mut rec = Record::default();
    let mut cmd = Command::default();
    let mut telemetry: Vec<(&'static str, f64)> = Vec::new();
    let mut outcome = Outcome::Completed;
    for k in 0..=n_steps {
        let m = plant.measurement();
        if let Some(reason) = runaway(&m) {
            outcome = Outcome::Diverged { t: m.t, reason };
            break;
        }
        if k % ratio == 0 {
            if outer.finished(&m) {
                break;
            }
            if let Some(reason) = outer.abort() {
                outcome = Outcome::Aborted { t: m.t, reason };
                break;
            }
            cmd = outer.command(&m);
            telemetry = outer.telemetry();
            on_tick(m.t);
        }
        if k == n_steps {
            break;
        }
        let (e_r, e_l) = inner.voltages(m.v, m.omega, cmd.v_c, cmd.omega_c);
        let fu = plant
            .contact_forces()
            .map_or(f64::NAN, |c| c.friction_use[0].max(c.friction_use[1]));
        rec.push(&m, cmd, (e_r, e_l), fu, inner.saturated);
        for (name, value) in &telemetry {
            match rec.extra.iter_mut().find(|(n, _)| n == name) {
                Some((_, col)) => col.push(*value),
                None => {
                    let mut col = vec![f64::NAN; rec.t.len() - 1];
                    col.push(*value);
                    rec.extra.push((name.to_string(), col));
                }
            }
        }
        for _ in 0..substeps {
            plant.step(e_r, e_l, dt_plant);
        }
        let events = plant.drain_events();
        // Every plant event is a collision so far: the first one is the hit.
        let hit = events
            .iter()
            .map(|e| match e {
                PlantEvent::Collision { t, x, y } => (*t, *x, *y),
            })
            .next();
        rec.events.extend(events);
        if let (true, Some((t, x, y))) = (cfg.stop_on_collision, hit) {
            outcome = Outcome::Aborted {
                t,
                reason: format!("the chassis hit a track wall at ({x:.2}, {y:.2}) m"),
            };
            break;
        }
    }
    rec.outcome = Some(outcome);
    rec
}
