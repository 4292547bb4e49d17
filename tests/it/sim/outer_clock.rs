//! Guarantee: the outer loop runs on the simulated clock. Outer tick k fires at the first inner
//! sample at or after k / f_outer, so 15 Hz over a 1 kHz inner loop gives exactly 150 ticks in
//! 10 s with less than one inner period of lag (the old integer ratio, every 67 samples, gave
//! 14.925 Hz and 150 ticks only by running 10.05 s); 7 Hz / 1 kHz gives 70; 15 Hz / 1.5 kHz
//! (ratio exactly 100) fires exactly at k / 15. And the tracking errors of a scene no longer
//! depend on whether the inner rate is a multiple of the outer one: max |y_e| at 1 kHz agrees with
//! the 1.5 kHz run of the same scene.

use diffdrive::control::{Command, Discretization, OuterLoop, PiController, PiGains};
use diffdrive::model::Pose;
use diffdrive::plant::{Measurement, NonlinearPlant, PlantKind};
use diffdrive::robot::Robot;
use diffdrive::scene::load_scene;
use diffdrive::sim::{simulate, OuterClock, SimConfig};
use std::path::Path;

/// An outer loop that holds a constant command and remembers when it was asked.
struct Recorder(Vec<f64>);

impl OuterLoop for Recorder {
    fn command(&mut self, m: &Measurement) -> Command {
        self.0.push(m.t);
        Command {
            v_c: 0.5,
            omega_c: 0.0,
        }
    }
}

/// The tick instants of a 10 s run at (outer, inner) rates.
fn ticks(outer_hz: f64, inner_hz: f64) -> Vec<f64> {
    let robot = Robot::table1().with_cg_offset(0.04);
    let mut plant = NonlinearPlant::new(robot.clone(), Pose::default());
    let mut pi = PiController::new(&robot, PiGains::D1, 1.0 / inner_hz, Discretization::Tustin);
    let mut outer = Recorder(Vec::new());
    let cfg = SimConfig {
        outer_rate_hz: outer_hz,
        inner_rate_hz: inner_hz,
        t_final: 10.0,
        ..SimConfig::default()
    };
    let rec = simulate(&mut plant, &mut pi, &mut outer, &cfg, &mut ());
    // The record marks the same instants the outer loop saw.
    assert_eq!(rec.outer_tick_times(), outer.0);
    outer.0
}

/// Checks count and instants: tick k lies in [k / f_o, k / f_o + 1 / f_i).
fn check(outer_hz: f64, inner_hz: f64, expected: usize) {
    let t = ticks(outer_hz, inner_hz);
    assert_eq!(t.len(), expected, "{outer_hz} Hz over {inner_hz} Hz");
    for (k, &tk) in t.iter().enumerate() {
        let ideal = k as f64 / outer_hz;
        assert!(
            tk >= ideal - 1e-9 && tk < ideal + 1.0 / inner_hz - 1e-9,
            "tick {k} at {tk} s, ideal {ideal} s"
        );
    }
}

#[test]
fn fifteen_hertz_over_one_kilohertz_is_150_ticks_in_10_s() {
    check(15.0, 1000.0, 150);
}

#[test]
fn seven_hertz_over_one_kilohertz_is_70_ticks_in_10_s() {
    check(7.0, 1000.0, 70);
}

#[test]
fn fifteen_hertz_over_1500_hertz_fires_exactly_every_100_samples() {
    let t = ticks(15.0, 1500.0);
    assert_eq!(t.len(), 150);
    let clock = OuterClock::new(15.0, 1500.0);
    for k in 0..150u64 {
        assert_eq!(clock.sample_of_tick(k), 100 * k);
    }
}

#[test]
fn clock_samples_are_the_ceiling_of_k_times_the_ratio() {
    // 1000 / 15 = 66.67: ticks at samples 0, 67, 134, 200, 267, ... (ceil(66.67 k)).
    let c = OuterClock::new(15.0, 1000.0);
    let got: Vec<u64> = (0..6).map(|k| c.sample_of_tick(k)).collect();
    assert_eq!(got, vec![0, 67, 134, 200, 267, 334]);
}

/// max |y_e| of `scene` on the nonlinear plant with the inner loop at `inner_hz`.
fn max_lateral_error(scene: &str, inner_hz: f64) -> f64 {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut s = load_scene(&root.join(scene)).unwrap();
    s.inner.rate_hz = inner_hz;
    let r = diffdrive::study::run_case(&s, 0, PlantKind::Nonlinear, |_| {});
    assert!(r.outcome.is_completed(), "{:?}", r.outcome);
    r.metrics.tracking().unwrap().max_abs_y_error
}

#[test]
fn tracking_errors_do_not_depend_on_the_inner_rate_ratio() {
    // Between 1 kHz and 1.5 kHz the inner loop's sampling delay changes by 1/6 ms, a phase of
    // 0.2 degrees at its 19 rad/s bandwidth, and the outer ticks move by under 1 ms of their
    // 67 ms period: the errors may move by a few percent at most. With the old integer ratio
    // (67 vs 100 samples) they moved by 8-24 %.
    for scene in [
        "scenes/tracking/p1-d1-pi3.ron",
        "scenes/tracking/p2-d2-pi4.ron",
    ] {
        let a = max_lateral_error(scene, 1000.0);
        let b = max_lateral_error(scene, 1500.0);
        assert!(
            (a - b).abs() <= 0.03 * a.max(b),
            "{scene}: max |y_e| {a} m at 1 kHz, {b} m at 1.5 kHz"
        );
    }
}
