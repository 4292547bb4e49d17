//! One racing-MPC step (linearise along the shifted plan, build the QP, solve it with Clarabel)
//! at H_p = 10, 15, 20, 25, on ORCA x5 with P2 / D-II: the paper's QP in the lifted, condensed
//! and sparse forms (each with the MPC's default Clarabel settings), and beside it the
//! recommended options ([`MpcConfig::recommended`]: exact kinematics, per-stage slacks, the
//! friction cones), lifted. Each
//! sample advances the LPV plant by one outer period first (not timed), so the steps are the
//! real sequence of a lap.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use diffdrive::control::mpc::{Formulation, MpcConfig, RacingMpc};
use diffdrive::control::{Discretization, PiController, PiGains};
use diffdrive::plant::{LpvModelPlant, Plant};
use diffdrive::robot::Robot;
use diffdrive::scene::load_track;
use diffdrive::sim::OuterClock;
use std::path::Path;
use std::time::{Duration, Instant};

struct Rig {
    mpc: RacingMpc,
    plant: LpvModelPlant,
    inner: PiController,
    /// The product's exact clock: 1000 / 15 inner samples per tick is not an integer.
    clock: OuterClock,
    /// Outer periods advanced.
    ticks: u64,
}

impl Rig {
    fn new(horizon: usize, base: MpcConfig) -> Rig {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let robot = Robot::table1().with_cg_offset(-0.04);
        let track = load_track(&root.join("scenes/tracks/orca.ron"), 5.0).unwrap();
        let pose = track.start_pose();
        let cfg = MpcConfig {
            horizon,
            laps: usize::MAX,
            ..base
        };
        let mut rig = Rig {
            mpc: RacingMpc::new(track, robot.clone(), PiGains::D2, cfg),
            plant: LpvModelPlant::new(robot.clone(), pose, 1.0 / 15.0),
            inner: PiController::new(&robot, PiGains::D2, 1e-3, Discretization::Tustin),
            clock: OuterClock::new(15.0, 1000.0),
            ticks: 0,
        };
        // Get going (past the standing start and the warm-up solves).
        for _ in 0..30 {
            let m = rig.plant.measurement();
            let c = rig.mpc.step(&m);
            rig.advance(c.v_c, c.omega_c);
        }
        rig
    }

    /// One outer period: the inner steps from this tick's sample to the next one's.
    fn advance(&mut self, v_c: f64, omega_c: f64) {
        let k = self.ticks;
        self.ticks += 1;
        for _ in self.clock.sample_of_tick(k)..self.clock.sample_of_tick(k + 1) {
            let m = self.plant.measurement();
            let (er, el) = self.inner.voltages(m.v, m.omega, v_c, omega_c);
            self.plant.step(er, el, 1e-3);
        }
    }
}

fn bench_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("mpc_step");
    g.sample_size(50);
    g.measurement_time(Duration::from_secs(4));
    let paper = |formulation| MpcConfig {
        formulation,
        ..MpcConfig::default()
    };
    for (form, base) in [
        ("Lifted", paper(Formulation::Lifted)),
        ("Recommended", MpcConfig::recommended()),
        ("Condensed", paper(Formulation::Condensed)),
        ("Sparse", paper(Formulation::Sparse)),
    ] {
        for h in [10usize, 15, 20, 25] {
            let mut rig = Rig::new(h, base);
            g.bench_with_input(BenchmarkId::new(form, h), &h, |b, _| {
                b.iter_custom(|iters| {
                    let mut total = Duration::ZERO;
                    for _ in 0..iters {
                        let m = rig.plant.measurement();
                        let t0 = Instant::now();
                        let cmd = rig.mpc.step(&m);
                        total += t0.elapsed();
                        rig.advance(cmd.v_c, cmd.omega_c);
                    }
                    total
                })
            });
            let st = rig.mpc.stats();
            eprintln!(
                "{form} H_p={h}: {} ticks, {:.1} Clarabel iterations per solve, {} QP failures \
                 ({} re-initialisations, {} solves), \
                 discretisations {} computed / {} reused, solver built {} times, \
                 linearise {:.3} ms + solve {:.3} ms per tick",
                st.ticks,
                st.total_iterations as f64 / st.solves.max(1) as f64,
                st.qp_failures,
                st.reinitializations,
                st.reinit_solves,
                st.discretizations,
                st.discretization_reuses,
                st.solver_builds,
                1e3 * st.total_linearize_s / st.ticks as f64,
                1e3 * st.total_solve_s / st.ticks as f64,
            );
        }
    }
    g.finish();
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
