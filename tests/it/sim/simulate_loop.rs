//! Guarantee: the simulation loop (`sim::simulate`, its clock, record, outcome and observers)
//! does what its docs say, checked on a scripted plant whose state, contact telemetry and wall
//! events the test sets, so every expected number follows from the loop's documented contract
//! (not from a run of it): the plant steps `plant_substeps` times per inner sample with
//! dt = 1 / (f_inner substeps); a state is a runaway strictly past `RUNAWAY`; a wall event ends
//! the run only when `stop_on_collision`; an outer loop above the inner rate fires once per
//! sample; telemetry columns are held between ticks and NaN before their first value; observers
//! see every tick.

use diffdrive::control::{
    Command, Discretization, OuterLoop, OuterStatus, PiController, PiGains, Telemetry,
    TrackingTelemetry,
};
use diffdrive::model::{NormalLoads, Pose, SlipTelemetry};
use diffdrive::plant::{ContactForces, Measurement, Plant, PlantEvent};
use diffdrive::robot::Robot;
use diffdrive::sim::{
    columns, simulate, Observer, OnOuterTick, Outcome, OuterClock, Record, SimConfig,
};

/// A plant whose measured state is fixed by the test: it records every step and reports a wall
/// event, contact forces and slip telemetry when told to.
struct Scripted {
    /// (v, omega, i_r, i_l) of every measurement.
    state: (f64, f64, f64, f64),
    /// Every `step` call: (e_r, e_l, dt).
    steps: Vec<(f64, f64, f64)>,
    /// Report a collision at (x, y) = (1, 2) m after this many steps.
    collide_after: Option<usize>,
    pending: Vec<PlantEvent>,
    forces: Option<ContactForces>,
    slip: Option<SlipTelemetry>,
}

impl Scripted {
    fn new(state: (f64, f64, f64, f64)) -> Scripted {
        Scripted {
            state,
            steps: Vec::new(),
            collide_after: None,
            pending: Vec::new(),
            forces: None,
            slip: None,
        }
    }
}

impl Plant for Scripted {
    fn name(&self) -> &'static str {
        "scripted"
    }
    fn step(&mut self, e_r: f64, e_l: f64, dt: f64) {
        self.steps.push((e_r, e_l, dt));
        if self.collide_after == Some(self.steps.len()) {
            self.pending.push(PlantEvent::Collision {
                t: 0.123,
                x: 1.0,
                y: 2.0,
            });
        }
    }
    fn measurement(&self) -> Measurement {
        let (v, omega, i_r, i_l) = self.state;
        Measurement {
            t: -1.0, // overwritten by the loop's clock
            pose: Pose {
                x: 0.5,
                y: -0.25,
                theta: 0.1,
            },
            v,
            omega,
            i_r,
            i_l,
            wheel_speed_r: 0.0,
            wheel_speed_l: 0.0,
        }
    }
    fn contact_forces(&self) -> Option<ContactForces> {
        self.forces
    }
    fn slip_telemetry(&self) -> Option<SlipTelemetry> {
        self.slip
    }
    fn drain_events(&mut self) -> Vec<PlantEvent> {
        std::mem::take(&mut self.pending)
    }
    fn set_motion(&mut self, v: f64, omega: f64, i_r: f64, i_l: f64) {
        self.state = (v, omega, i_r, i_l);
    }
}

/// An outer loop with a constant command; it counts its ticks, publishes no telemetry for its
/// first two ticks and tracking telemetry from the third (x_e the tick count, y_e ten times it),
/// and ends the run as told.
#[derive(Default)]
struct Outer {
    ticks: usize,
    finish_at_tick: Option<usize>,
    diverge_at_tick: Option<usize>,
    abort_at_tick: Option<usize>,
}

impl OuterLoop for Outer {
    fn command(&mut self, _m: &Measurement) -> Command {
        self.ticks += 1;
        Command {
            v_c: 0.3,
            omega_c: -0.2,
        }
    }
    fn telemetry(&self) -> Telemetry {
        let k = self.ticks as f64;
        if self.ticks >= 3 {
            Telemetry::Tracking(TrackingTelemetry {
                x_e: k,
                y_e: 10.0 * k,
                ..TrackingTelemetry::default()
            })
        } else {
            Telemetry::None
        }
    }
    fn status(&self, _m: &Measurement) -> OuterStatus {
        let at = |tick: Option<usize>| tick.is_some_and(|k| self.ticks >= k);
        if at(self.finish_at_tick) {
            OuterStatus::Finished
        } else if at(self.diverge_at_tick) {
            OuterStatus::Diverged("prediction blew up".into())
        } else if at(self.abort_at_tick) {
            OuterStatus::Aborted("left the track".into())
        } else {
            OuterStatus::Running
        }
    }
}

/// 10 inner samples of 1 ms (t_final = 10 ms), the outer loop at 500 Hz (every 2nd sample).
fn cfg() -> SimConfig {
    SimConfig {
        outer_rate_hz: 500.0,
        inner_rate_hz: 1000.0,
        t_final: 0.01,
        ..SimConfig::default()
    }
}

fn run(plant: &mut Scripted, outer: &mut Outer, cfg: &SimConfig) -> Record {
    let robot = Robot::table1();
    let dt = 1.0 / cfg.inner_rate_hz;
    let mut pi = PiController::new(&robot, PiGains::D1, dt, Discretization::Tustin);
    simulate(plant, &mut pi, outer, cfg, &mut ())
}

#[test]
fn the_plant_steps_substeps_times_per_sample_with_dt_over_substeps() {
    // Doc of `SimConfig::plant_substeps` and the module: 4 plant steps per 1 ms sample, each of
    // 1 ms / 4 = 0.25 ms, with the sample's voltages held: 10 samples are 40 steps and 10 ms.
    let mut plant = Scripted::new((0.0, 0.0, 0.0, 0.0));
    let c = SimConfig {
        plant_substeps: 4,
        ..cfg()
    };
    let rec = run(&mut plant, &mut Outer::default(), &c);
    assert_eq!(plant.steps.len(), 40);
    for (j, &(e_r, e_l, dt)) in plant.steps.iter().enumerate() {
        assert!((dt - 2.5e-4).abs() < 1e-18, "step {j}: dt = {dt}");
        assert_eq!((e_r, e_l), (rec.e_r[j / 4], rec.e_l[j / 4]), "step {j}");
    }
    let total: f64 = plant.steps.iter().map(|s| s.2).sum();
    assert!((total - 0.01).abs() < 1e-15, "{total}");
    // 0 substeps means 1 (`max(1)`): one 1 ms step per sample.
    let mut plant = Scripted::new((0.0, 0.0, 0.0, 0.0));
    let c = SimConfig {
        plant_substeps: 0,
        ..cfg()
    };
    run(&mut plant, &mut Outer::default(), &c);
    assert_eq!(plant.steps.len(), 10);
    assert!(plant.steps.iter().all(|s| (s.2 - 1e-3).abs() < 1e-18));
}

/// The outcome of a 10-sample run of a plant held at (v, omega, i_r, i_l).
fn outcome_at(state: (f64, f64, f64, f64)) -> Outcome {
    let rec = run(&mut Scripted::new(state), &mut Outer::default(), &cfg());
    rec.outcome.unwrap()
}

#[test]
fn a_runaway_is_a_state_strictly_past_the_limits() {
    // `RUNAWAY` doc: |v| 50 m/s, |omega| 200 rad/s, |i| 1000 A are the limits *past which* a
    // state is a runaway: at the limit the run completes, a hair past it (either sign, either
    // wheel) it diverges at the first sample (t = 0), naming the quantity.
    let (v, w, i) = (50.0, 200.0, 1000.0);
    assert_eq!(diffdrive::sim::RUNAWAY, (v, w, i));
    for at_limit in [(v, w, i, i), (-v, -w, -i, -i), (0.0, 0.0, 0.0, 0.0)] {
        assert_eq!(outcome_at(at_limit), Outcome::Completed, "{at_limit:?}");
    }
    let past = |x: f64| x.next_up();
    let cases = [
        ((past(v), 0.0, 0.0, 0.0), "|v|"),
        ((-past(v), 0.0, 0.0, 0.0), "|v|"),
        ((0.0, past(w), 0.0, 0.0), "|omega|"),
        ((0.0, -past(w), 0.0, 0.0), "|omega|"),
        ((0.0, 0.0, past(i), 0.0), "|i|"),
        ((0.0, 0.0, 0.0, -past(i)), "|i|"),
        ((0.0, 0.0, f64::NAN, 0.0), "non-finite"),
    ];
    for (state, name) in cases {
        match outcome_at(state) {
            Outcome::Diverged { t, why } => {
                assert_eq!(t, 0.0, "{state:?}");
                assert!(why.contains(name), "{state:?}: {why}");
            }
            other => panic!("{state:?}: expected a divergence, got {other:?}"),
        }
    }
}

#[test]
fn a_wall_event_is_recorded_and_ends_the_run_only_when_asked() {
    let mut plant = Scripted::new((0.0, 0.0, 0.0, 0.0));
    plant.collide_after = Some(3);
    let c = SimConfig {
        stop_on_collision: true,
        ..cfg()
    };
    let rec = run(&mut plant, &mut Outer::default(), &c);
    // The event comes out of the 3rd step, after sample 2 was recorded: 3 samples, then the end
    // at the event's own time and place.
    assert_eq!(rec.len(), 3);
    assert_eq!(plant.steps.len(), 3);
    assert_eq!(rec.events.len(), 1);
    match rec.outcome.unwrap() {
        Outcome::Aborted { t, why } => {
            assert_eq!(t, 0.123);
            assert!(why.contains("wall at (1.00, 2.00) m"), "{why}");
        }
        other => panic!("expected an abort, got {other:?}"),
    }
    // Without stop_on_collision the run goes on to t_final and keeps the event.
    let mut plant = Scripted::new((0.0, 0.0, 0.0, 0.0));
    plant.collide_after = Some(3);
    let rec = run(&mut plant, &mut Outer::default(), &cfg());
    assert_eq!(rec.outcome, Some(Outcome::Completed));
    assert_eq!(rec.len(), 10);
    assert_eq!(
        rec.events,
        vec![PlantEvent::Collision {
            t: 0.123,
            x: 1.0,
            y: 2.0
        }]
    );
}

#[test]
fn the_outer_loop_ends_the_run_at_its_tick() {
    // Ticks at samples 0, 2, 4, ... (500 Hz over 1 kHz). `status` is asked before `command`:
    // an outer loop that is finished after 2 commands ends the run at its 3rd tick, sample 4,
    // t = 4 ms, with 4 samples recorded.
    let c = cfg();
    let mut o = Outer {
        finish_at_tick: Some(2),
        ..Outer::default()
    };
    let rec = run(&mut Scripted::new((0.0, 0.0, 0.0, 0.0)), &mut o, &c);
    assert_eq!((rec.len(), o.ticks), (4, 2));
    assert_eq!(rec.outcome, Some(Outcome::Completed));
    let mut o = Outer {
        diverge_at_tick: Some(2),
        abort_at_tick: Some(1),
        ..Outer::default()
    };
    let rec = run(&mut Scripted::new((0.0, 0.0, 0.0, 0.0)), &mut o, &c);
    // The abort is due first (after 1 command, at sample 2).
    let end = Outcome::Aborted {
        t: 0.002,
        why: "left the track".into(),
    };
    assert_eq!(rec.outcome, Some(end));
    // A divergence ends the run as diverged, not aborted.
    let mut o = Outer {
        diverge_at_tick: Some(1),
        ..Outer::default()
    };
    let rec = run(&mut Scripted::new((0.0, 0.0, 0.0, 0.0)), &mut o, &c);
    let end = Outcome::Diverged {
        t: 0.002,
        why: "prediction blew up".into(),
    };
    assert_eq!(rec.outcome, Some(end));
    // A task with its own end that reaches t_final has timed out at the last sample, 9 ms.
    let c = SimConfig {
        task_ends_at_t_final: false,
        ..cfg()
    };
    let rec = run(
        &mut Scripted::new((0.0, 0.0, 0.0, 0.0)),
        &mut Outer::default(),
        &c,
    );
    assert_eq!(rec.outcome, Some(Outcome::TimedOut { t: 0.009 }));
}

#[test]
fn an_outer_rate_above_the_inner_rate_fires_once_per_sample() {
    // `OuterClock::fires_at`: 3 kHz over 1 kHz owes 3 ticks per sample; it fires once at each
    // and keeps up (tick k is due at sample ceil(k / 3), so after sample n the next is 3n + 3).
    let mut clock = OuterClock::new(3000.0, 1000.0);
    for n in 0..20 {
        assert!(clock.fires_at(n), "sample {n}");
    }
    // In a run: a command at every one of the 10 samples, none after the last.
    let c = SimConfig {
        outer_rate_hz: 3000.0,
        ..cfg()
    };
    let mut o = Outer::default();
    let rec = run(&mut Scripted::new((0.0, 0.0, 0.0, 0.0)), &mut o, &c);
    assert_eq!(o.ticks, 10);
    assert!(rec.outer_tick.iter().all(|&t| t));
}

#[test]
fn the_record_holds_state_command_voltages_telemetry_and_contacts() {
    let mut plant = Scripted::new((0.4, -0.3, 1.5, -2.5));
    plant.forces = Some(ContactForces {
        friction_use: [0.3, 0.7],
        ..ContactForces::default()
    });
    plant.slip = Some(SlipTelemetry {
        lateral_slip: 0.01,
        wheel_slip: [0.02, -0.03],
        loads: NormalLoads {
            right: 4.0,
            left: 5.0,
            caster: 6.0,
            lifted: [false; 3],
        },
        on_cone: [false, true],
        lifted: [true, false, false],
        ..SlipTelemetry::default()
    });
    let rec = run(&mut plant, &mut Outer::default(), &cfg());
    assert!(!rec.is_empty() && Record::default().is_empty());
    assert_eq!(rec.len(), 10);
    let t: Vec<f64> = (0..10).map(|k| k as f64 / 1000.0).collect();
    assert_eq!(rec.t, t);
    assert_eq!(
        rec.outer_tick_times(),
        vec![0.0, 0.002, 0.004, 0.006, 0.008]
    );
    for k in 0..10 {
        assert_eq!((rec.x[k], rec.y[k], rec.theta[k]), (0.5, -0.25, 0.1));
        assert_eq!((rec.v[k], rec.omega[k]), (0.4, -0.3));
        assert_eq!((rec.i_r[k], rec.i_l[k]), (1.5, -2.5));
        assert_eq!((rec.v_c[k], rec.omega_c[k]), (0.3, -0.2));
        assert_eq!(
            (rec.e_r[k], rec.e_l[k]),
            (plant.steps[k].0, plant.steps[k].1)
        );
        // The larger friction use of the two wheels.
        assert_eq!(rec.friction_use[k], 0.7);
        // The plant has no wheel encoders of its own: the body motion is what the inner loop
        // was fed.
        assert_eq!((rec.v_meas[k], rec.omega_meas[k]), (0.4, -0.3));
        assert_eq!(rec.lateral_slip[k], 0.01);
        assert_eq!((rec.wheel_slip_r[k], rec.wheel_slip_l[k]), (0.02, -0.03));
        let loads = (rec.normal_load_r[k], rec.normal_load_l[k]);
        assert_eq!((loads, rec.normal_load_caster[k]), ((4.0, 5.0), 6.0));
        // Either wheel on its cone is sliding; either driven wheel lifted is a lift.
        assert!(rec.sliding[k] && rec.wheel_lift[k]);
    }
    // Tracking telemetry from the third tick (sample 4) on, held between ticks: x_e 3, 3, 4,
    // 4, 5, 5 and y_e ten times that; NaN before it; no racing columns.
    let x_e = columns::X_E.series(&rec);
    assert_eq!(x_e.len(), 10);
    assert!(x_e[..4].iter().all(|x| x.is_nan()), "{x_e:?}");
    assert_eq!(&x_e[4..], &[3.0, 3.0, 4.0, 4.0, 5.0, 5.0]);
    let y_e = columns::Y_E.series(&rec);
    assert_eq!(&y_e[4..], &[30.0, 30.0, 40.0, 40.0, 50.0, 50.0]);
    assert!(columns::MPC_PROGRESS.values(&rec).is_none());
}

#[test]
fn slip_flags_ignore_the_caster_and_a_plant_without_contacts_records_nan_loads() {
    let mut plant = Scripted::new((0.0, 0.0, 0.0, 0.0));
    plant.slip = Some(SlipTelemetry {
        on_cone: [true, false],
        lifted: [false, false, true],
        ..SlipTelemetry::default()
    });
    let rec = run(&mut plant, &mut Outer::default(), &cfg());
    // The right wheel slides; only the caster lifted, and `wheel_lift` is about driven wheels.
    assert!(rec.sliding.iter().all(|&s| s) && rec.wheel_lift.iter().all(|&l| !l));
    let mut plant = Scripted::new((0.0, 0.0, 0.0, 0.0));
    plant.slip = Some(SlipTelemetry {
        lifted: [false, true, false],
        ..SlipTelemetry::default()
    });
    let rec = run(&mut plant, &mut Outer::default(), &cfg());
    assert!(rec.sliding.iter().all(|&s| !s) && rec.wheel_lift.iter().all(|&l| l));
    // No telemetry, no forces: slips 0, loads and friction use NaN, no flags (Record docs).
    let rec = run(
        &mut Scripted::new((0.0, 0.0, 0.0, 0.0)),
        &mut Outer::default(),
        &cfg(),
    );
    assert_eq!(rec.lateral_slip, vec![0.0; 10]);
    assert_eq!(rec.wheel_slip_l, vec![0.0; 10]);
    assert!(rec.normal_load_r.iter().all(|x| x.is_nan()));
    assert!(rec.friction_use.iter().all(|x| x.is_nan()));
    assert!(rec.sliding.iter().chain(&rec.wheel_lift).all(|&f| !f));
}

#[test]
fn outcome_names_and_sentences() {
    // The names and sentences of the `Outcome` docs.
    let d = Outcome::Diverged {
        t: 0.25,
        why: "x".into(),
    };
    let a = Outcome::Aborted {
        t: 1.0,
        why: "y".into(),
    };
    let o = Outcome::TimedOut { t: 1.5 };
    let names: Vec<&str> = [&Outcome::Completed, &o, &d, &a].map(|o| o.name()).to_vec();
    assert_eq!(names, ["completed", "timed_out", "diverged", "aborted"]);
    assert!(Outcome::Completed.is_completed());
    assert!(!o.is_completed() && !d.is_completed() && !a.is_completed());
    assert_eq!(Outcome::Completed.describe(), None);
    let timed_out = "timed_out at t = 1.500 s: the time limit came before the task was done";
    assert_eq!(o.describe().as_deref(), Some(timed_out));
    assert_eq!(d.describe().as_deref(), Some("diverged at t = 0.250 s: x"));
    assert_eq!(a.describe().as_deref(), Some("aborted at t = 1.000 s: y"));
}

/// Counts the ticks it is told about.
#[derive(Default)]
struct Count {
    inner: usize,
    outer: usize,
}

impl<O: ?Sized> Observer<O> for Count {
    fn on_inner_tick(&mut self, _m: &Measurement, _cmd: &Command) {
        self.inner += 1;
    }
    fn on_outer_tick(&mut self, _m: &Measurement, _cmd: &Command, _outer: &O) {
        self.outer += 1;
    }
}

#[test]
fn observers_see_every_tick_through_pairs_and_references() {
    // 10 inner samples, outer ticks at 0, 2, 4, 6, 8 ms. A pair of `&mut` observers forwards
    // both hooks to both; `OnOuterTick` gets the tick times.
    let robot = Robot::table1();
    let mut pi = PiController::new(&robot, PiGains::D1, 1e-3, Discretization::Tustin);
    let (mut first, mut second) = (Count::default(), Count::default());
    let mut times = Vec::new();
    let mut progress = OnOuterTick(|t| times.push(t));
    let mut pair = ((&mut first, &mut second), &mut progress);
    let mut plant = Scripted::new((0.0, 0.0, 0.0, 0.0));
    let rec = simulate(
        &mut plant,
        &mut pi,
        &mut Outer::default(),
        &cfg(),
        &mut pair,
    );
    assert_eq!((first.inner, first.outer), (10, 5));
    assert_eq!((second.inner, second.outer), (10, 5));
    assert_eq!(times, rec.outer_tick_times());
    assert_eq!(times, vec![0.0, 0.002, 0.004, 0.006, 0.008]);
}
