//! Benchmarks of the linear-systems toolkit hot paths (H-infinity norm of a 12-state system).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use diffdrive::linear::{c2d, eigenvalues, hinf_norm, C2dMethod, StateSpace};
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Seeded random stable system (A + A^T < 0).
fn random_stable(seed: u64, n: usize, m: usize, p: usize) -> StateSpace {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut r = |rows, cols| DMatrix::from_fn(rows, cols, |_, _| rng.random_range(-1.0..1.0));
    let s = r(n, n);
    let k = r(n, n) * 3.0;
    let a = -(&s * s.transpose()) * 0.5 - DMatrix::identity(n, n) * 0.05 + (&k - k.transpose());
    StateSpace::new(a, r(n, m), r(p, n), r(p, m) * 0.3).unwrap()
}

fn bench(c: &mut Criterion) {
    let sys12 = random_stable(7, 12, 2, 2);
    c.bench_function("hinf_norm 12 states 2x2", |b| {
        b.iter(|| hinf_norm(black_box(&sys12)).unwrap())
    });
    let sys12_siso = random_stable(11, 12, 1, 1);
    c.bench_function("hinf_norm 12 states SISO", |b| {
        b.iter(|| hinf_norm(black_box(&sys12_siso)).unwrap())
    });
    let d12 = c2d(&sys12, 0.01, C2dMethod::Zoh).unwrap();
    c.bench_function("hinf_norm 12 states 2x2 discrete", |b| {
        b.iter(|| hinf_norm(black_box(&d12)).unwrap())
    });
    let h = DMatrix::from_fn(24, 24, |i, j| ((3 * i + 7 * j + 1) as f64).sin());
    c.bench_function("eigenvalues 24x24", |b| {
        b.iter(|| eigenvalues(black_box(&h)).unwrap())
    });
    c.bench_function("c2d zoh 12 states", |b| {
        b.iter(|| c2d(black_box(&sys12), 0.01, C2dMethod::Zoh).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
