//! Track queries on ORCA x5 (489 points): projection with a hint from the previous sample
//! (windowed), without one (the whole centre line), the footprint violation of one pose with and
//! without a hint, and the laps-and-violations analysis of a 10 000-sample weaving lap.

use criterion::{criterion_group, criterion_main, Criterion};
use diffdrive::model::Pose;
use diffdrive::scene::load_track;
use diffdrive::track::{analyse_run, Footprint, Track};
use nalgebra::Vector2;
use std::hint::black_box;
use std::path::Path;

/// 10 000 poses once round the track, weaving 1.2 half-widths either side of the centre line.
fn weaving_lap(t: &Track) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = 10_000;
    let (mut ts, mut xs, mut ys, mut th) = (vec![], vec![], vec![], vec![]);
    for k in 0..n {
        let s = t.length() * k as f64 / n as f64;
        let (p, f, _) = t.at(s);
        let phase = std::f64::consts::TAU * s / 7.0;
        let q = p + Vector2::new(-f.y, f.x) * (1.2 * t.max_half_width() * phase.sin());
        ts.push(k as f64 * 1e-3);
        xs.push(q.x);
        ys.push(q.y);
        th.push(f.y.atan2(f.x) + 0.3 * (3.0 * phase).sin());
    }
    (ts, xs, ys, th)
}

fn bench_track(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let t = load_track(&root.join("scenes/tracks/orca.ron"), 5.0).unwrap();
    let (ts, xs, ys, th) = weaving_lap(&t);
    let fp = Footprint {
        length: 0.28,
        width: 0.25,
    };
    let pts: Vec<Vector2<f64>> = xs
        .iter()
        .zip(&ys)
        .map(|(&x, &y)| Vector2::new(x, y))
        .collect();
    let hints: Vec<usize> = pts.iter().map(|p| t.project(p, None).segment).collect();
    let mut g = c.benchmark_group("track");
    g.bench_function("project_hinted_10k", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for (p, &h) in pts.iter().zip(&hints) {
                acc += t.project(black_box(p), Some(h)).s;
            }
            acc
        })
    });
    g.bench_function("project_global_10k", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for p in &pts {
                acc += t.project(black_box(p), None).s;
            }
            acc
        })
    });
    let poses: Vec<Pose> = (0..xs.len())
        .map(|k| Pose {
            x: xs[k],
            y: ys[k],
            theta: th[k],
        })
        .collect();
    for (name, hinted) in [
        ("violation_unhinted_10k", false),
        ("violation_hinted_10k", true),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for (pose, &h) in poses.iter().zip(&hints) {
                    acc += fp.violation(&t, black_box(pose), hinted.then_some(h));
                }
                acc
            })
        });
    }
    g.bench_function("analyse_run_10k", |b| {
        b.iter(|| {
            analyse_run(&t, &fp, &ts, black_box(&xs), &ys, &th)
                .violations
                .violating
        })
    });
    g.finish();
}

criterion_group!(benches, bench_track);
criterion_main!(benches);
