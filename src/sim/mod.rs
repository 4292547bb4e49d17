//! The multi-rate simulation loop: an outer controller at its rate (e.g. 15 Hz) sets
//! (v_c, omega_c); the inner loop at its rate (e.g. 1 kHz) turns them into armature voltages; the
//! plant advances in `plant_substeps` steps per inner sample. Everything is recorded at the inner
//! rate; [`Observer`]s watch every tick. A bad end (divergence) is an [`Outcome`], never a panic.

pub mod columns;
mod observer;
mod outcome;
mod record;
mod track_limit;

pub use observer::{Observer, OnOuterTick};
pub use outcome::Outcome;
pub use record::Record;
pub use track_limit::{TrackLimitMode, TrackLimits, Violation};

use crate::control::{Command, OuterLoop, OuterStatus, PiController, Telemetry};
use crate::plant::{Feedback, Measurement, Plant, PlantEvent};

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
    /// What reaching `t_final` means: `true` when the task is the duration itself (a scripted
    /// sequence, a reference path: the run is [`Outcome::Completed`]); `false` when the task has
    /// its own end (laps: the run is [`Outcome::TimedOut`]).
    pub task_ends_at_t_final: bool,
    /// What the inner loop measures (default the wheel encoders).
    pub feedback: Feedback,
    /// Inner samples between an outer tick and the sample its command lands at (default 0:
    /// at the tick itself). The outer loop computes from the tick's measurement; the inner loop
    /// tracks the previous command until the new one lands.
    pub compute_delay_steps: usize,
    /// The command the inner loop tracks until the first outer command lands (default 0, 0): a
    /// run started in motion gives the command of that motion, as if the outer loop had been
    /// running before the start. Without a compute delay the first command lands at once.
    pub initial_command: Command,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            outer_rate_hz: 15.0,
            inner_rate_hz: 1000.0,
            plant_substeps: 1,
            t_final: 10.0,
            stop_on_collision: false,
            task_ends_at_t_final: true,
            feedback: Feedback::Encoders,
            compute_delay_steps: 0,
            initial_command: Command::default(),
        }
    }
}

/// When the outer loop runs: tick `k` is at the first inner sample at or after `k / f_outer`
/// on the simulated clock (not every `round(f_inner / f_outer)` samples, which made 15 Hz over a
/// 1 kHz inner loop run at 14.925 Hz). "At or after" because a controller cannot act before its
/// instant: a real scheduler fires it at the first inner-loop interrupt past its deadline. The
/// jitter is below one inner period, and the long-run rate is exactly `f_outer`.
#[derive(Clone, Copy, Debug)]
pub struct OuterClock {
    /// Inner samples per outer period (need not be an integer).
    samples_per_tick: f64,
    /// The next outer tick's index.
    next: u64,
}

impl OuterClock {
    /// A clock for an outer loop at `outer_hz` over an inner loop at `inner_hz`.
    pub fn new(outer_hz: f64, inner_hz: f64) -> OuterClock {
        OuterClock {
            samples_per_tick: inner_hz / outer_hz,
            next: 0,
        }
    }

    /// The inner sample at which outer tick `k` fires: the least n with n >= k f_i / f_o (a
    /// 1e-9-sample tolerance absorbs the rounding of k f_i / f_o when it is an integer).
    pub fn sample_of_tick(&self, k: u64) -> u64 {
        ((k as f64 * self.samples_per_tick) - 1e-9).ceil().max(0.0) as u64
    }

    /// True when an outer tick fires at inner sample `n` (call with n = 0, 1, 2, ... in order).
    pub fn fires_at(&mut self, n: usize) -> bool {
        let n = n as u64;
        if n < self.sample_of_tick(self.next) {
            return false;
        }
        // Every tick due by this sample is taken now and the clock fires once: the loop advances
        // `next` past all of them (more than one only when the outer rate is above the inner
        // rate), so `next` is then the first tick due after sample `n`.
        while self.sample_of_tick(self.next) <= n {
            self.next += 1;
        }
        true
    }
}

/// Samples [`simulate`] reserves in its record before the run starts (a speed matter only:
/// see `Record::with_capacity`).
pub const RESERVED_SAMPLES: usize = 1 << 14;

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

/// The end the outer loop asks for at an outer tick: done, blown up, or stopped.
fn outer_end<O: OuterLoop + ?Sized>(outer: &O, m: &Measurement) -> Option<Outcome> {
    match outer.status(m) {
        OuterStatus::Running => None,
        OuterStatus::Finished => Some(Outcome::Completed),
        OuterStatus::Diverged(why) => Some(Outcome::Diverged { t: m.t, why }),
        OuterStatus::Aborted(why) => Some(Outcome::Aborted { t: m.t, why }),
    }
}

/// Moves the plant's events into the record; the end of the run when the chassis hit a wall and
/// the run stops on collisions.
fn wall_hit(plant: &mut dyn Plant, rec: &mut Record, cfg: &SimConfig) -> Option<Outcome> {
    let events = plant.drain_events();
    // Every plant event is a collision so far: the first one is the hit.
    let hit = events
        .iter()
        .map(|e| match e {
            PlantEvent::Collision { t, x, y } => (*t, *x, *y),
        })
        .next();
    rec.events.extend(events);
    match (cfg.stop_on_collision, hit) {
        (true, Some((t, x, y))) => Some(Outcome::Aborted {
            t,
            why: format!("the chassis hit a track wall at ({x:.2}, {y:.2}) m"),
        }),
        _ => None,
    }
}

/// Runs `outer` and `inner` on `plant` until `cfg.t_final`, the outer loop's end of its task, or a bad
/// end, telling `observer` about every tick.
pub fn simulate<O, V>(
    plant: &mut dyn Plant,
    inner: &mut PiController,
    outer: &mut O,
    cfg: &SimConfig,
    observer: &mut V,
) -> Record
where
    O: OuterLoop + ?Sized,
    V: Observer<O> + ?Sized,
{
    simulate_on_track(plant, inner, outer, cfg, observer, None)
}

/// [`simulate`] with the track-limit rule `limits` checked at every inner sample (after the
/// sample is recorded): in [`TrackLimitMode::Stop`] the first violation ends the run as
/// [`Outcome::OffTrack`]; either way the first one is kept in `limits.first`.
pub fn simulate_on_track<O, V>(
    plant: &mut dyn Plant,
    inner: &mut PiController,
    outer: &mut O,
    cfg: &SimConfig,
    observer: &mut V,
    mut limits: Option<&mut TrackLimits>,
) -> Record
where
    O: OuterLoop + ?Sized,
    V: Observer<O> + ?Sized,
{
    let dt_inner = 1.0 / cfg.inner_rate_hz;
    let substeps = cfg.plant_substeps.max(1);
    let dt_plant = dt_inner / substeps as f64;
    let n_steps = (cfg.t_final * cfg.inner_rate_hz).round() as usize;
    let mut clock = OuterClock::new(cfg.outer_rate_hz, cfg.inner_rate_hz);
    // Room for the first RESERVED_SAMPLES samples at once (a whole run of up to ~16 s at
    // 1 kHz); longer runs grow their columns as they go. Reserving a race's whole max_time
    // (often three times the lap it ends at) measured slower than growing.
    let mut rec = Record::with_capacity((n_steps + 1).min(RESERVED_SAMPLES));
    let mut cmd = cfg.initial_command;
    // Commands computed but not landed yet, with the sample each lands at (in order).
    let mut in_flight: std::collections::VecDeque<(usize, Command)> =
        std::collections::VecDeque::new();
    let mut telemetry = Telemetry::None;
    let mut outcome = None;
    for k in 0..=n_steps {
        let mut m = plant.measurement();
        // The simulated clock is the sample count: n / f_inner, not the plant's sum of steps,
        // whose rounding (5.999999999 s after 6000 steps of 1 ms) would put an event due at
        // exactly 6 s on either side of a reference's corner, depending on the inner rate.
        m.t = k as f64 / cfg.inner_rate_hz;
        if let Some(why) = runaway(&m) {
            outcome = Some(Outcome::Diverged { t: m.t, why });
            break;
        }
        while in_flight.front().is_some_and(|&(at, _)| at <= k) {
            if let Some((_, c)) = in_flight.pop_front() {
                cmd = c;
            }
        }
        let tick = k < n_steps && clock.fires_at(k);
        if tick {
            if let Some(end) = outer_end(outer, &m) {
                outcome = Some(end);
                break;
            }
            let new = outer.command(&m);
            telemetry = outer.telemetry();
            observer.on_outer_tick(&m, &new, outer);
            if cfg.compute_delay_steps == 0 {
                cmd = new;
            } else {
                in_flight.push_back((k + cfg.compute_delay_steps, new));
            }
        }
        if k == n_steps {
            break;
        }
        let (v_meas, omega_meas) = match cfg.feedback {
            Feedback::Encoders => plant.encoder_motion(),
            Feedback::Body => (m.v, m.omega),
        };
        let (e_r, e_l) = inner.voltages(v_meas, omega_meas, cmd.v_c, cmd.omega_c);
        observer.on_inner_tick(&m, &cmd);
        let fu = plant
            .contact_forces()
            .map_or(f64::NAN, |c| c.friction_use[0].max(c.friction_use[1]));
        rec.push(&m, cmd, (e_r, e_l), fu, inner.saturated);
        rec.push_contact((v_meas, omega_meas), plant.slip_telemetry());
        if let Some(s) = plant.supply() {
            rec.supply_voltage.push(s.voltage);
            rec.charge_used_ah.push(s.charge_used_ah);
        }
        rec.outer_tick.push(tick);
        rec.push_telemetry(telemetry);
        if let Some(lim) = limits.as_deref_mut() {
            if let Some(v) = lim.check(m.t, &m.pose) {
                if lim.mode == TrackLimitMode::Stop {
                    outcome = Some(Outcome::OffTrack {
                        t: v.t,
                        s: v.s,
                        depth: v.depth,
                    });
                    break;
                }
            }
        }
        for _ in 0..substeps {
            plant.step(e_r, e_l, dt_plant);
        }
        if let Some(end) = wall_hit(plant, &mut rec, cfg) {
            outcome = Some(end);
            break;
        }
    }
    rec.outcome = Some(outcome.unwrap_or_else(|| {
        if cfg.task_ends_at_t_final {
            Outcome::Completed
        } else {
            Outcome::TimedOut {
                t: rec.t.last().copied().unwrap_or(0.0),
            }
        }
    }));
    rec
}
