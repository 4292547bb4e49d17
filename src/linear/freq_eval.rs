//! Fast repeated evaluation of the peak gain `sigma_max(C (j w I - A)^-1 B + D)` at many
//! frequencies: A is reduced once to upper Hessenberg form by an orthogonal similarity, after
//! which each frequency costs one O(n^2 m) Hessenberg solve and no allocation.

use nalgebra::{Complex, DMatrix};

type C64 = Complex<f64>;

/// Precomputed Hessenberg realisation `(H, Q^T B, C Q, D)` of a continuous system plus the
/// work buffers for one evaluation.
pub(crate) struct FreqEvaluator {
    n: usize,
    m: usize,
    p: usize,
    /// Upper Hessenberg H = Q^T A Q, row-major n x n.
    h: Vec<f64>,
    /// Q^T B, row-major n x m.
    bt: Vec<f64>,
    /// C Q, row-major p x n.
    ct: Vec<f64>,
    /// D, row-major p x m.
    d: Vec<f64>,
    /// Work: j w I - H (row-major n x n).
    wm: Vec<C64>,
    /// Work: solution X (row-major n x m).
    wx: Vec<C64>,
    /// Work: G (row-major p x m).
    wg: Vec<C64>,
}

impl FreqEvaluator {
    /// Builds the evaluator (one Hessenberg reduction of `a`).
    pub(crate) fn new(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        c: &DMatrix<f64>,
        d: &DMatrix<f64>,
    ) -> Self {
        let n = a.nrows();
        let (p, m) = d.shape();
        let (h, bt, ct) = if n == 0 {
            (DMatrix::zeros(0, 0), b.clone(), c.clone())
        } else if n <= 2 {
            (a.clone(), b.clone(), c.clone())
        } else {
            let (q, h) = nalgebra::linalg::Hessenberg::new(a.clone()).unpack();
            (h, q.transpose() * b, c * q)
        };
        let row_major = |x: &DMatrix<f64>| -> Vec<f64> {
            let mut v = Vec::with_capacity(x.len());
            for i in 0..x.nrows() {
                for j in 0..x.ncols() {
                    v.push(x[(i, j)]);
                }
            }
            v
        };
        let zero = C64::new(0.0, 0.0);
        FreqEvaluator {
            n,
            m,
            p,
            h: row_major(&h),
            bt: row_major(&bt),
            ct: row_major(&ct),
            d: row_major(d),
            wm: vec![zero; n * n],
            wx: vec![zero; n * m],
            wg: vec![zero; p * m],
        }
    }

    /// `sigma_max(G(j w))`; `+inf` at a pole.
    pub(crate) fn gain(&mut self, w: f64) -> f64 {
        let (n, m, p) = (self.n, self.m, self.p);
        if p == 0 || m == 0 {
            return 0.0;
        }
        if !self.solve(w) {
            return f64::INFINITY;
        }
        // G = (C Q) X + D.
        for i in 0..p {
            for k in 0..m {
                let mut acc = C64::new(self.d[i * m + k], 0.0);
                for j in 0..n {
                    acc += self.wx[j * m + k] * self.ct[i * n + j];
                }
                self.wg[i * m + k] = acc;
            }
        }
        sigma_max_rowmajor(&self.wg, p, m)
    }

    /// Solves `(j w I - H) X = Q^T B` into `wx` by Gaussian elimination with partial pivoting
    /// adapted to the Hessenberg structure. Returns `false` if a pivot vanishes.
    fn solve(&mut self, w: f64) -> bool {
        let (n, m) = (self.n, self.m);
        let wm = &mut self.wm;
        let wx = &mut self.wx;
        for i in 0..n {
            for j in 0..n {
                wm[i * n + j] = C64::new(-self.h[i * n + j], 0.0);
            }
            wm[i * n + i] += C64::new(0.0, w);
        }
        for (x, &b) in wx.iter_mut().zip(self.bt.iter()) {
            *x = C64::new(b, 0.0);
        }
        let scale = self.h.iter().fold(w.abs(), |s, v| s.max(v.abs()));
        let tiny = scale * (n as f64) * f64::EPSILON;
        for k in 0..n {
            if k + 1 < n && wm[(k + 1) * n + k].norm_sqr() > wm[k * n + k].norm_sqr() {
                for j in k..n {
                    wm.swap(k * n + j, (k + 1) * n + j);
                }
                for j in 0..m {
                    wx.swap(k * m + j, (k + 1) * m + j);
                }
            }
            let piv = wm[k * n + k];
            if piv.norm() <= tiny {
                return false;
            }
            if k + 1 < n {
                let l = wm[(k + 1) * n + k] / piv;
                if l != C64::new(0.0, 0.0) {
                    for j in (k + 1)..n {
                        let v = wm[k * n + j];
                        wm[(k + 1) * n + j] -= l * v;
                    }
                    for j in 0..m {
                        let v = wx[k * m + j];
                        wx[(k + 1) * m + j] -= l * v;
                    }
                }
            }
        }
        for k in (0..n).rev() {
            let inv = C64::new(1.0, 0.0) / wm[k * n + k];
            for j in 0..m {
                let mut acc = wx[k * m + j];
                for i in (k + 1)..n {
                    acc -= wm[k * n + i] * wx[i * m + j];
                }
                wx[k * m + j] = acc * inv;
            }
        }
        wx.iter().all(|v| v.re.is_finite() && v.im.is_finite())
    }
}

/// Largest singular value of a row-major p x m complex matrix: closed forms for rank-one
/// shapes and 2 x k, an SVD otherwise, all on the matrix scaled by its largest entry modulus
/// (so squares of entries up to `f64::MAX` cannot overflow); `+inf` if an entry is not finite.
pub(crate) fn sigma_max_rowmajor(g: &[C64], p: usize, m: usize) -> f64 {
    if p == 0 || m == 0 {
        return 0.0;
    }
    if g.iter().any(|v| !v.re.is_finite() || !v.im.is_finite()) {
        return f64::INFINITY;
    }
    let scale = g.iter().fold(0.0f64, |s, v| s.max(v.norm()));
    if scale == 0.0 {
        return 0.0;
    }
    if !scale.is_finite() {
        return f64::INFINITY;
    }
    // Divide (not multiply by 1 / scale, which overflows for a subnormal scale).
    let g: Vec<C64> = g.iter().map(|v| v / scale).collect();
    scale * sigma_max_unit(&g, p, m)
}

/// [`sigma_max_rowmajor`] of a finite matrix whose entries have modulus at most 1.
fn sigma_max_unit(g: &[C64], p: usize, m: usize) -> f64 {
    if p == 1 || m == 1 {
        return g.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
    }
    if p == 2 || m == 2 {
        // Gram matrix of the short side: [[a, b], [conj b, c]], lambda_max in closed form.
        let (a, b, c) = if p == 2 {
            let (r0, r1) = (&g[..m], &g[m..2 * m]);
            let a: f64 = r0.iter().map(|v| v.norm_sqr()).sum();
            let c: f64 = r1.iter().map(|v| v.norm_sqr()).sum();
            let b: C64 = r0.iter().zip(r1).map(|(x, y)| x * y.conj()).sum();
            (a, b, c)
        } else {
            let a: f64 = (0..p).map(|i| g[i * 2].norm_sqr()).sum();
            let c: f64 = (0..p).map(|i| g[i * 2 + 1].norm_sqr()).sum();
            let b: C64 = (0..p).map(|i| g[i * 2].conj() * g[i * 2 + 1]).sum();
            (a, b, c)
        };
        let half = 0.5 * (a - c);
        let lmax = 0.5 * (a + c) + (half * half + b.norm_sqr()).sqrt();
        return lmax.max(0.0).sqrt();
    }
    let gm = DMatrix::from_row_slice(p, m, g);
    gm.singular_values().iter().copied().fold(0.0, f64::max)
}
