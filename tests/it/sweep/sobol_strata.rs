//! The stratification of the sweeps' Sobol points (`sweep::sample::sobol`), from the defining
//! property of a (t, m, s)-net in base 2: in one dimension the first 2^m points fall one in each
//! of 2^m equal bins; in dimensions 1 and 2 (van der Corput and Joe and Kuo's first, a (0, 2)
//! sequence) every block of 2^m consecutive points from a multiple of 2^m puts exactly one
//! point in each elementary interval [i / 2^k, (i + 1) / 2^k) x [j / 2^(m-k), (j + 1) / 2^(m-k)).
//! A seeded digital shift XORs each coordinate with a constant, which permutes those intervals,
//! so the property holds shifted too.

use diffdrive::sweep::sample::{sobol, SOBOL_MAX_DIM};

/// The bin of `u` among `2^bits` equal bins of [0, 1).
fn bin(u: f64, bits: u32) -> usize {
    (u * f64::from(1u32 << bits)) as usize
}

#[test]
fn the_first_two_to_the_m_points_fill_each_of_two_to_the_m_bins_once_in_every_dimension() {
    for seed in [0, 7] {
        let p = sobol(1 << 10, SOBOL_MAX_DIM, seed);
        for d in 0..SOBOL_MAX_DIM {
            for m in 0..=10u32 {
                let mut hits = vec![0usize; 1 << m];
                for x in &p[..1 << m] {
                    hits[bin(x[d], m)] += 1;
                }
                assert!(
                    hits.iter().all(|&h| h == 1),
                    "seed {seed}, dimension {d}, 2^{m} points: {hits:?}"
                );
            }
        }
    }
}

#[test]
fn the_first_two_dimensions_put_one_point_in_every_elementary_interval() {
    for seed in [0, 3] {
        let p = sobol(1 << 11, 2, seed);
        for m in 1..=10u32 {
            for block in p.chunks(1 << m).take(2) {
                for k in 0..=m {
                    let mut hits = vec![0usize; 1 << m];
                    for x in block {
                        hits[(bin(x[0], k) << (m - k)) | bin(x[1], m - k)] += 1;
                    }
                    assert!(
                        hits.iter().all(|&h| h == 1),
                        "seed {seed}, 2^{m} points, 2^{k} x 2^{} boxes: {hits:?}",
                        m - k
                    );
                }
            }
        }
    }
}
