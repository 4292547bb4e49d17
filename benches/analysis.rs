//! Criterion benches of the paper's analysis maps (the stability map of a 201 x 101 grid should
//! take well under a second) and of one tracking-controller step.

use criterion::{criterion_group, criterion_main, Criterion};
use diffdrive::control::tracking::{tracking_command, tracking_errors, TrackingGains};
use diffdrive::model::Pose;
use diffdrive::reference::{Reference, Segment};
use diffdrive::robot::Robot;
use diffdrive::study::maps::{stability_map, Grid};
use std::hint::black_box;

fn maps(c: &mut Criterion) {
    let robot = Robot::table1();
    let grid = Grid::paper(201, 101);
    c.bench_function("stability_map_201x101", |b| {
        b.iter(|| stability_map(black_box(&robot), black_box(&grid)))
    });
}

fn tracking_step(c: &mut Criterion) {
    let reference = Reference {
        speed: 2.0,
        start: (0.0, 0.0, 0.0),
        segments: vec![
            Segment::Line { length: 5.0 },
            Segment::Arc {
                curvature: 1.0,
                angle: 1.5,
            },
            Segment::Line { length: 5.0 },
        ],
    };
    let g = TrackingGains {
        k_x: 1.8,
        k_y: 2.6,
        k_theta: 2.7,
    };
    let robot = Pose {
        x: 5.1,
        y: 0.2,
        theta: 0.3,
    };
    c.bench_function("tracking_step", |b| {
        b.iter(|| {
            let leader = reference.leader(black_box(2.7));
            let e = tracking_errors(&leader.pose, black_box(&robot));
            tracking_command(&g, e, leader.v_r, leader.omega_r)
        })
    });
}

criterion_group!(benches, maps, tracking_step);
criterion_main!(benches);
