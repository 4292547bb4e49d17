//! Speed of the Rapier plant: one physics step (1 ms, the default internal step) with Coulomb
//! wheel contact gripping, with NoSlip contact on the same drive, and with Coulomb contact
//! sliding (mu = 0.1, 12 V and 6 V: both wheels spin on the floor every motor step); one step of
//! the discrete PI inner loop; and 10 s of simulated time with the inner loop at 1 kHz on each
//! contact model (the real-time factor is 10 s divided by the time of that run).

use criterion::{criterion_group, criterion_main, Criterion};
use diffdrive::control::{Command, ScriptedCommands};
use diffdrive::control::{Discretization, PiController, PiGains};
use diffdrive::model::Pose;
use diffdrive::plant::{PhysicsPlant, Plant, WheelContact};
use diffdrive::robot::Robot;
use diffdrive::sim::{simulate, SimConfig};
use std::hint::black_box;

fn robot() -> Robot {
    Robot::table1().with_cg_offset(-0.04)
}

fn step_benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("physics_step_1ms");
    for (name, contact) in [
        ("coulomb", WheelContact::Coulomb),
        ("noslip", WheelContact::NoSlip),
    ] {
        g.bench_function(name, |b| {
            let mut plant = PhysicsPlant::new(robot(), Pose::default()).with_wheel_contact(contact);
            b.iter(|| {
                plant.step(black_box(6.0), black_box(5.0), 1e-3);
                black_box(plant.measurement())
            })
        });
    }
    g.bench_function("coulomb_sliding", |b| {
        let mut slippery = robot();
        slippery.contact.friction_coefficient = 0.1;
        let mut plant = PhysicsPlant::new(slippery, Pose::default());
        b.iter(|| {
            plant.step(black_box(12.0), black_box(6.0), 1e-3);
            black_box(plant.measurement())
        })
    });
    g.finish();
    c.bench_function("pi_voltages", |b| {
        let mut pi = PiController::new(&robot(), PiGains::D2, 1e-3, Discretization::Tustin);
        b.iter(|| pi.voltages(black_box(1.9), black_box(1.1), 2.0, 1.2))
    });
}

fn closed_loop_benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("closed_loop");
    g.sample_size(10);
    for (name, contact) in [
        ("physics_10s_inner_1kHz_coulomb", WheelContact::Coulomb),
        ("physics_10s_inner_1kHz_noslip", WheelContact::NoSlip),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut plant =
                    PhysicsPlant::new(robot(), Pose::default()).with_wheel_contact(contact);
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
    }
    g.finish();
}

criterion_group!(physics, step_benches, closed_loop_benches);
criterion_main!(physics);
