//! Choosing samples from the axes: the full grid, or points of the Sobol sequence
//! (Joe and Kuo's direction numbers, `new-joe-kuo-6.21201`, first ten dimensions) with an
//! optional seeded digital shift. A sample is one value index per axis. Not `sobol_burley`:
//! its sequence ends at 2^16 points (checked only in debug builds), fewer than the 100 000
//! samples a sweep may draw, it yields f32 and it has no unscrambled sequence for seed 0.

use rand::{RngCore, SeedableRng};

/// The most axes a Sobol sample supports (the direction numbers written here).
pub const SOBOL_MAX_DIM: usize = 10;

/// Every combination of `sizes[k]` values per axis, the last axis fastest.
pub fn grid(sizes: &[usize]) -> Vec<Vec<usize>> {
    let total: usize = sizes.iter().product();
    (0..total)
        .map(|mut i| {
            let mut idx = vec![0; sizes.len()];
            for k in (0..sizes.len()).rev() {
                idx[k] = i % sizes[k];
                i /= sizes[k];
            }
            idx
        })
        .collect()
}

/// (s, a, m_1..m_s) of dimensions 2.. of Joe and Kuo's table; dimension 1 is van der Corput.
const JOE_KUO: [(u32, u32, &[u32]); SOBOL_MAX_DIM - 1] = [
    (1, 0, &[1]),
    (2, 1, &[1, 3]),
    (3, 1, &[1, 3, 1]),
    (3, 2, &[1, 1, 1]),
    (4, 1, &[1, 1, 3, 3]),
    (4, 4, &[1, 3, 5, 13]),
    (5, 2, &[1, 1, 5, 5, 17]),
    (5, 4, &[1, 1, 5, 5, 5]),
    (5, 7, &[1, 1, 7, 11, 19]),
];

const BITS: usize = 32;

/// Direction numbers v_1..v_32 (scaled by 2^32) of dimension `dim` (0-based).
fn directions(dim: usize) -> [u32; BITS] {
    let mut v = [0u32; BITS];
    if dim == 0 {
        for (k, vk) in v.iter_mut().enumerate() {
            *vk = 1 << (BITS - 1 - k);
        }
        return v;
    }
    let (s, a, m) = JOE_KUO[dim - 1];
    let s = s as usize;
    for k in 0..s.min(BITS) {
        v[k] = m[k] << (BITS - 1 - k);
    }
    for k in s..BITS {
        let mut x = v[k - s] ^ (v[k - s] >> s);
        for j in 1..s {
            if (a >> (s - 1 - j)) & 1 == 1 {
                x ^= v[k - j];
            }
        }
        v[k] = x;
    }
    v
}

/// The first `count` points of the `dims`-dimensional Sobol sequence in [0, 1), in Gray-code
/// order, starting at the origin; `seed` != 0 XORs every coordinate with a random 32-bit mask
/// drawn from ChaCha8 seeded with `seed` (a digital shift, which keeps the net property).
pub fn sobol(count: usize, dims: usize, seed: u64) -> Vec<Vec<f64>> {
    assert!(dims <= SOBOL_MAX_DIM, "at most {SOBOL_MAX_DIM} dimensions");
    let dirs: Vec<[u32; BITS]> = (0..dims).map(directions).collect();
    let shift: Vec<u32> = if seed == 0 {
        vec![0; dims]
    } else {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..dims).map(|_| rng.next_u32()).collect()
    };
    let mut x = vec![0u32; dims];
    let mut out = Vec::with_capacity(count);
    for i in 0..count {
        if i > 0 {
            let c = (i - 1).trailing_ones() as usize;
            for (xd, d) in x.iter_mut().zip(&dirs) {
                *xd ^= d[c.min(BITS - 1)];
            }
        }
        let scale = 1.0 / (1u64 << BITS) as f64;
        out.push(
            x.iter()
                .zip(&shift)
                .map(|(v, s)| f64::from(v ^ s) * scale)
                .collect(),
        );
    }
    out
}

/// `count` Sobol samples: coordinate `u` of axis k picks value `floor(u * sizes[k])`.
pub fn sobol_indices(sizes: &[usize], count: usize, seed: u64) -> Vec<Vec<usize>> {
    sobol(count, sizes.len(), seed)
        .into_iter()
        .map(|p| {
            p.iter()
                .zip(sizes)
                .map(|(u, &n)| ((u * n as f64) as usize).min(n - 1))
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_is_row_major() {
        let g = grid(&[2, 3]);
        assert_eq!(g.len(), 6);
        assert_eq!(g[0], vec![0, 0]);
        assert_eq!(g[1], vec![0, 1]);
        assert_eq!(g[3], vec![1, 0]);
        assert_eq!(g[5], vec![1, 2]);
    }

    #[test]
    fn sobol_matches_the_published_first_points() {
        // The first eight 2-D Sobol points in Gray-code order (Joe and Kuo 2008; also the output
        // of scipy.stats.qmc.Sobol(d=2, scramble=False)).
        let want = [
            (0.0, 0.0),
            (0.5, 0.5),
            (0.75, 0.25),
            (0.25, 0.75),
            (0.375, 0.375),
            (0.875, 0.875),
            (0.625, 0.125),
            (0.125, 0.625),
        ];
        let got = sobol(8, 2, 0);
        for (g, w) in got.iter().zip(want) {
            assert_eq!((g[0], g[1]), w);
        }
    }

    #[test]
    fn sobol_is_balanced_in_every_dimension() {
        // A (t, m, s)-net property: the first 2^m points put exactly 2^(m-1) points in each half
        // of every coordinate, in every dimension, shifted or not.
        for seed in [0, 7] {
            let p = sobol(64, SOBOL_MAX_DIM, seed);
            for d in 0..SOBOL_MAX_DIM {
                let low = p.iter().filter(|x| x[d] < 0.5).count();
                assert_eq!(low, 32, "dimension {d}, seed {seed}");
            }
        }
        assert_eq!(sobol(16, 3, 5), sobol(16, 3, 5));
        assert_ne!(sobol(16, 3, 5), sobol(16, 3, 6));
    }
}
