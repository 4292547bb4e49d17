//! One gamma evaluation of problem (4) (the tuner's unit of work) and one loop analysis.
//! A full default tune is about (1 + 3 starts) x 400 evaluations.

use criterion::{criterion_group, criterion_main, Criterion};
use diffdrive::control::{LoopAnalysis, PiGains, TuningProblem, Weights};
use diffdrive::model::LpvPlant;
use diffdrive::robot::Robot;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    for (name, d, gains) in [("p1", 0.04, PiGains::D1), ("p2", -0.04, PiGains::D2)] {
        let robot = Robot::table1().with_cg_offset(d);
        let plant = LpvPlant::new(&robot, 2.0, 1.2).to_state_space();
        let problem = TuningProblem::new(&plant, &Weights::default()).unwrap();
        c.bench_function(&format!("gamma_eq4_{name}"), |b| {
            b.iter(|| problem.gamma(black_box(&gains)))
        });
        c.bench_function(&format!("loop_analysis_{name}"), |b| {
            b.iter(|| LoopAnalysis::new(black_box(&plant), black_box(&gains)).unwrap())
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
