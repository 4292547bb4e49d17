//! The racing MPC's guards: a validated configuration (no silent clamp), a prediction that
//! blows up ends in "diverged: ..." instead of a hang, and a failed QP costs at most two solves
//! on the next tick.

use diffdrive::control::mpc::{
    DiscreteInner, Formulation, InnerDiscretizer, MpcConfig, RacingMpc, SolverSettings,
};
use diffdrive::control::PiGains;
use diffdrive::plant::{LpvModelPlant, Plant};
use diffdrive::robot::Robot;
use nalgebra::{SMatrix, SVector};

use crate::support::mpc_rig as common;

#[test]
fn invalid_settings_are_refused_by_name() {
    assert!(MpcConfig::default().validate().is_ok());
    let bad = [
        (
            MpcConfig {
                horizon: 0,
                ..MpcConfig::default()
            },
            "horizon",
        ),
        (
            MpcConfig {
                horizon: 201,
                ..MpcConfig::default()
            },
            "horizon",
        ),
        (
            MpcConfig {
                q_rho: -1.0,
                ..MpcConfig::default()
            },
            "q_rho",
        ),
        (
            MpcConfig {
                rate_hz: f64::NAN,
                ..MpcConfig::default()
            },
            "rate_hz",
        ),
        (
            MpcConfig {
                trust_region: 0.0,
                ..MpcConfig::default()
            },
            "trust_region",
        ),
        (
            MpcConfig {
                speed_band: Some(3.0),
                ..MpcConfig::default()
            },
            "speed_band",
        ),
        (
            MpcConfig {
                reinit_solves: 3,
                ..MpcConfig::default()
            },
            "reinit_solves",
        ),
        (
            MpcConfig {
                laps: 0,
                ..MpcConfig::default()
            },
            "laps",
        ),
        (
            MpcConfig {
                solver: SolverSettings {
                    tolerance: 0.0,
                    ..SolverSettings::default()
                },
                ..MpcConfig::default()
            },
            "solver.tolerance",
        ),
    ];
    let (track, _) = common::orca();
    for (cfg, field) in bad {
        let e = cfg.validate().expect_err(field);
        assert_eq!(e.field, field);
        let made = RacingMpc::try_new(track.clone(), Robot::table1(), PiGains::D1, cfg);
        assert!(made.is_err(), "{field}");
    }
    // H_p = 1 is a valid horizon now (it used to be clamped to 2 silently).
    let one = RacingMpc::try_new(
        track,
        Robot::table1(),
        PiGains::D1,
        MpcConfig {
            horizon: 1,
            ..MpcConfig::default()
        },
    )
    .unwrap();
    assert_eq!(one.config().horizon, 1);
}

/// An inner loop whose discrete model grows by a factor 3 a step: its prediction blows up.
struct Exploding;

impl InnerDiscretizer for Exploding {
    fn discrete(&self, _v: f64, _omega: f64, _dt: f64) -> DiscreteInner {
        DiscreteInner {
            a: SMatrix::<f64, 8, 8>::identity() * 3.0,
            b: SMatrix::<f64, 8, 2>::from_element(0.1),
            e: SVector::<f64, 8>::zeros(),
        }
    }
}

#[test]
fn a_blown_up_prediction_is_reported_as_diverged() {
    let (track, pose) = common::orca();
    let robot = Robot::table1().with_cg_offset(0.04);
    let cfg = MpcConfig {
        horizon: 25,
        ..MpcConfig::default()
    };
    let mut mpc =
        RacingMpc::with_discretizer(track, robot.clone(), PiGains::D1, Box::new(Exploding), cfg)
            .unwrap();
    let plant = LpvModelPlant::new(robot, pose, 1.0 / 15.0);
    let m = plant.measurement();
    use diffdrive::control::{OuterLoop, OuterStatus};
    assert_eq!(mpc.status(&m), OuterStatus::Running);
    let c = mpc.command(&m);
    let why = mpc
        .diverged()
        .expect("the controller reports the blow-up")
        .to_string();
    assert!(why.starts_with("diverged:"), "{why}");
    // The outer-loop interface (what the sim loop reads) gives the same reason, as a divergence.
    assert_eq!(mpc.status(&m), OuterStatus::Diverged(why.clone()));
    assert_eq!((c.v_c, c.omega_c), (0.0, 0.0));
    // Later ticks do not solve again.
    let solves = mpc.stats().solves;
    mpc.command(&m);
    assert_eq!(mpc.stats().solves, solves);
}

#[test]
fn a_non_finite_measurement_is_reported_as_diverged() {
    let (track, pose) = common::orca();
    let robot = Robot::table1();
    let mut mpc = RacingMpc::new(track, robot.clone(), PiGains::D1, MpcConfig::default());
    let mut m = LpvModelPlant::new(robot, pose, 1.0 / 15.0).measurement();
    m.v = f64::NAN;
    mpc.step(&m);
    assert!(mpc
        .diverged()
        .unwrap()
        .starts_with("diverged: the measured state"));
}

#[test]
fn a_failed_qp_costs_at_most_two_solves_on_the_next_tick() {
    let (track, pose) = common::orca();
    let robot = Robot::table1().with_cg_offset(-0.04);
    let cfg = MpcConfig {
        horizon: 15,
        formulation: Formulation::Lifted,
        ..MpcConfig::default()
    };
    let mut mpc = RacingMpc::new(track, robot.clone(), PiGains::D2, cfg);
    let mut rig = common::Rig::new(&robot, pose);
    rig.run(&mut mpc, 30);
    let plant = &rig.plant;
    assert_eq!((mpc.stats().qp_failures, mpc.qp_failures()), (0, 0));
    assert!(mpc.failures().is_empty());
    // Teleport the measured robot 4 m sideways: the shifted plan's trust region (L = 1.5 m,
    // not softened) cannot be met, so this QP fails and the next tick re-initialises.
    let mut m = plant.measurement();
    m.pose.x += 4.0 * m.pose.theta.sin();
    m.pose.y -= 4.0 * m.pose.theta.cos();
    mpc.step(&m);
    let st = mpc.stats();
    assert_eq!(st.qp_failures, 1, "the teleported tick's QP fails");
    assert_eq!(
        mpc.failures()[0].0,
        m.t,
        "the failure is logged at its tick's time"
    );
    assert_eq!(mpc.qp_failures(), 1);
    assert_eq!(mpc.failures().len(), 1);
    assert_eq!(mpc.failures()[0].1, mpc.last_status());
    let before = st.solves;
    mpc.step(&plant.measurement());
    let st = mpc.stats();
    assert_eq!(st.reinitializations, 1);
    assert!(st.solves - before <= 2, "{} solves", st.solves - before);
    assert_eq!(st.reinit_solves, st.solves - before);
}

#[test]
fn a_divergence_outranks_leaving_the_track() {
    use diffdrive::control::{OuterLoop, OuterStatus};
    let (track, pose) = common::orca();
    let width = track.min_width();
    let robot = Robot::table1().with_cg_offset(0.04);
    let mut mpc = RacingMpc::new(track, robot.clone(), PiGains::D1, MpcConfig::default());
    let plant = LpvModelPlant::new(robot, pose, 1.0 / 15.0);
    // 50 m off the start (ORCA x5 is about 20 m across): beyond the border by far more than
    // the track's width, the abort limit.
    let mut m = plant.measurement();
    m.pose.x += 50.0;
    mpc.command(&m);
    let OuterStatus::Aborted(why) = mpc.status(&m) else {
        panic!("off the track: {:?}", mpc.status(&m))
    };
    assert!(why.contains("left the track"), "{why} (limit {width} m)");
    // The next measurement is not finite: the controller has diverged, and that is what it
    // reports, though it is still off the track.
    m.t += 1.0 / 15.0;
    m.v = f64::NAN;
    mpc.command(&m);
    let OuterStatus::Diverged(why) = mpc.status(&m) else {
        panic!("a divergence is reported first: {:?}", mpc.status(&m))
    };
    assert!(why.contains("not finite"), "{why}");
}
