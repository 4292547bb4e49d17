//! One lap of ORCA x5 driven by the racing MPC on the LPV plant under the PI inner loop:
//! P1 (d = +0.04 m) with D-I, P2 (d = -0.04 m) with D-II, at H_p = 10, 15, 20, 25 (the paper's
//! Fig. 10, left), with the bundled racing scenes' MPC settings (the defaults, with the border
//! inset of half the footprint diagonal). The eight laps take about 20 s on one core.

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
    /// Largest speed of the axle centre over the run, m/s.
    v_peak: f64,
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
        v_peak: rec.v.iter().cloned().fold(0.0, f64::max),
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

/// The lap time against the horizon (the paper's Fig. 10, left), for both robots.
#[test]
fn lap_time_against_horizon() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let track = load_track(&root.join("scenes/tracks/orca.ron"), 5.0).unwrap();
    // Every lap winds once around the track's inner border, so its path is at least the
    // perimeter of that border's convex hull (checked against closed forms in track::hull).
    let inner = track.min_lap_length();
    // The border inset: the axle centre is kept this far inside the borders, so the footprint
    // (l x w about the axle centre) cannot leave the track while the axle centre keeps it.
    let inset = 0.5 * 0.28f64.hypot(0.25);
    println!(
        "inner border hull {inner:.3} m, centre line {:.3} m",
        track.length()
    );
    for (robot, gains) in [("p1.ron", PiGains::D1), ("p2.ron", PiGains::D2)] {
        let mut laps = Vec::new();
        for h in [10, 15, 20, 25] {
            let r = run_lap(robot, gains, h);
            report(&format!("{robot} H_p = {h}"), &r);
            let lap = r.lap_time.expect("a lap was completed");
            // Path length <= peak speed x time.
            assert!(
                lap >= inner / r.v_peak,
                "{robot} H_p {h}: lap {lap} s too fast"
            );
            // The axle centre never crosses a border: no footprint corner leaves the track by
            // more than the inset (the MPC's margin), whatever the violations between the
            // constraint samples.
            assert!(
                r.max_depth < inset,
                "{robot} H_p {h}: {} m deep",
                r.max_depth
            );
            if h >= 15 {
                // From H_p = 15 (1 s of preview, 2 m at v_max) the MPC races: a lap at least
                // as fast as the centre line driven at v_max = 2 m/s (the racing line is
                // shorter than the centre line and v_max is the speed bound).
                assert!(lap < track.length() / 2.0, "{robot} H_p {h}: lap {lap} s");
            }
            laps.push(lap);
        }
        // Fig. 10: the lap time does not grow with the horizon. Plans are made at 15 Hz, so
        // two equally fast laps can end up to one outer tick (1/15 s) apart.
        for w in laps.windows(2) {
            assert!(w[1] <= w[0] + 1.0 / 15.0, "{robot}: laps {laps:?}");
        }
    }
}
