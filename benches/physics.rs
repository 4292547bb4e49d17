//! Speed of the Rapier plant: one physics step (1 ms, the default internal step), one step of the
//! discrete PI inner loop, and 10 s of simulated time with the inner loop at 1 kHz (the real-time
//! factor is 10 s divided by the time of that run).

use criterion::{criterion_group, criterion_main, Criterion};
use diffdrive::control::{Command, ScriptedCommands};
use diffdrive::control::{Discretization, PiController, PiGains};
use diffdrive::model::Pose;
use diffdrive::plant::{PhysicsPlant, Plant};
use diffdrive::robot::Robot;
use diffdrive::sim::{simulate, SimConfig};
use std::hint::black_box;

fn robot() -> Robot {
    Robot::table1().with_cg_offset(-0.04)
}

fn benches(c: &mut Criterion) {
    c.bench_function("physics_step_1ms", |b| {
        let mut plant = PhysicsPlant::new(robot(), Pose::default());
        b.iter(|| {
            plant.step(black_box(6.0), black_box(5.0), 1e-3);
            black_box(plant.measurement())
        })
    });
    c.bench_function("pi_voltages", |b| {
        let mut pi = PiController::new(&robot(), PiGains::D2, 1e-3, Discretization::Tustin);
        b.iter(|| pi.voltages(black_box(1.9), black_box(1.1), 2.0, 1.2))
    });
    let mut g = c.benchmark_group("closed_loop");
    g.sample_size(10);
    g.bench_function("physics_10s_inner_1kHz", |b| {
        b.iter(|| {
            let mut plant = PhysicsPlant::new(robot(), Pose::default());
            let mut pi = PiController::new(&robot(), PiGains::D2, 1e-3, Discretization::Tustin);
            let mut outer = ScriptedCommands(|t: f64| Command {
                v_c: if t < 1.0 { 1.0 } else { 2.0 },
                omega_c: 1.2,
            });
            let cfg = SimConfig {
                t_final: 10.0,
                ..Default::default()
            };
            black_box(simulate(&mut plant, &mut pi, &mut outer, &cfg, &mut ()))
        })
    });
    g.finish();
}

criterion_group!(physics, benches);
criterion_main!(physics);
