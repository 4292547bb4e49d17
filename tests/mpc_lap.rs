//! One lap of ORCA x5 driven by the racing MPC on the LPV plant under the PI inner loop:
//! P1 (d = +0.04 m) with D-I, P2 (d = -0.04 m) with D-II, H_p = 15, with the bundled racing
//! scenes' MPC settings (the defaults, with the border inset of half the footprint diagonal).

use diffdrive::control::mpc::{BorderInset, MpcConfig, RacingMpc};
use diffdrive::control::{Discretization, PiController, PiGains};
use diffdrive::plant::{LpvModelPlant, Plant};
use diffdrive::scene::load_robot;
use diffdrive::scene::load_track;
use diffdrive::sim::{simulate, SimConfig};
use diffdrive::track::{analyse_run, check_fits, Footprint};
use std::path::Path;
use std::time::Instant;

struct LapResult {
    lap_time: Option<f64>,
    violating: usize,
    samples: usize,
    max_depth: f64,
    qp_failures: usize,
    wall_s: f64,
    mean_tick_ms: f64,
    max_tick_ms: f64,
}

fn run_lap(robot_file: &str, gains: PiGains, horizon: usize) -> LapResult {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let robot = load_robot(&root.join("scenes/robots").join(robot_file)).unwrap();
    let track = load_track(&root.join("scenes/tracks/orca.ron"), 5.0).unwrap();
    let pose = track.start_pose();
    let cfg = MpcConfig {
        horizon,
        border_inset: BorderInset::HalfDiagonal,
        ..MpcConfig::default()
    };
    let fp = Footprint {
        length: robot.chassis_length,
        width: robot.chassis_width,
    };
    check_fits(&track, fp.width, cfg.border_inset.metres(&fp)).unwrap();
    let mut mpc = RacingMpc::new(track.clone(), robot.clone(), gains, cfg);
    let mut plant = LpvModelPlant::new(robot.clone(), pose, 1.0 / 15.0);
    let mut inner = PiController::new(&robot, gains, 1e-3, Discretization::Tustin);
    let sim = SimConfig {
        outer_rate_hz: 15.0,
        inner_rate_hz: 1000.0,
        plant_substeps: 1,
        t_final: 120.0,
        stop_on_collision: false,
        task_ends_at_t_final: false,
        ..SimConfig::default()
    };
    let start = Instant::now();
    let rec = simulate(&mut plant, &mut inner, &mut mpc, &sim, &mut ());
    let wall_s = start.elapsed().as_secs_f64();
    assert_eq!(
        rec.outcome.as_ref().map(|o| o.name()),
        Some("completed"),
        "{:?}",
        rec.outcome
    );
    let rep = analyse_run(&track, &fp, &rec.t, &rec.x, &rec.y, &rec.theta);
    let st = mpc.stats();
    let _ = plant.measurement();
    LapResult {
        lap_time: rep.lap_times.first().copied(),
        violating: rep.violations.violating,
        samples: rep.violations.samples,
        max_depth: rep.violations.max_depth,
        qp_failures: st.qp_failures,
        wall_s,
        mean_tick_ms: 1e3 * st.total_tick_s / st.ticks.max(1) as f64,
        max_tick_ms: 1e3 * st.max_tick_s,
    }
}

fn report(name: &str, r: &LapResult) {
    eprintln!(
        "{name}: lap {:?} s, violating samples {}/{} (deepest {:.3} m), QP failures {}, \
         wall {:.2} s, tick mean {:.3} ms max {:.3} ms",
        r.lap_time,
        r.violating,
        r.samples,
        r.max_depth,
        r.qp_failures,
        r.wall_s,
        r.mean_tick_ms,
        r.max_tick_ms
    );
}

#[test]
fn p1_and_p2_complete_a_lap_of_orca_x5() {
    let p1 = run_lap("p1.ron", PiGains::D1, 15);
    report("P1 / D-I, H_p = 15", &p1);
    let p2 = run_lap("p2.ron", PiGains::D2, 15);
    report("P2 / D-II, H_p = 15", &p2);
    for r in [&p1, &p2] {
        let lap = r.lap_time.expect("a lap was completed");
        // 89 m at 2 m/s is 44.6 s along the centre line; a racing line is shorter.
        assert!(lap > 30.0 && lap < 60.0, "lap time {lap}");
        // The footprint may leave the track in under a tenth of the samples, by under 0.5 m
        // (footprint corners, with the axle centre kept 0.19 m inside the borders).
        assert!(r.violating * 10 < r.samples, "too many violations");
        assert!(r.max_depth < 0.5, "deepest violation {} m", r.max_depth);
    }
}

/// The lap time against the horizon (the paper's Fig. 10, left). Slow: run with --ignored.
#[test]
#[ignore]
fn lap_time_against_horizon() {
    for h in [10, 15, 20, 25] {
        report(
            &format!("P1 / D-I, H_p = {h}"),
            &run_lap("p1.ron", PiGains::D1, h),
        );
        report(
            &format!("P2 / D-II, H_p = {h}"),
            &run_lap("p2.ron", PiGains::D2, h),
        );
    }
}
