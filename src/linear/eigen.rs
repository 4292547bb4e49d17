//! Eigenvalues of a general real square matrix.
//!
//! The algorithm is the classical EISPACK route: balancing (`balanc`), reduction to upper
//! Hessenberg form by stabilised elementary similarity transformations (`elmhes`), then the
//! Francis implicit double-shift QR iteration with exceptional shifts (`hqr`). Only the
//! eigenvalues are computed (no Schur vectors), which keeps it fast enough for the
//! Hamiltonian matrices of the H-infinity norm iteration.
//!
//! `nalgebra`'s Schur decomposition is not used because it neither balances nor takes
//! exceptional shifts. Unbalanced, the badly scaled companion matrix of `tests/it/linear/eigen.rs`
//! loses its eigenvalues to 1e-5 relative (1e-11 here). With the standard shift on every sweep,
//! its iteration stalls on matrices such as the even-sized cyclic permutations: the iteration
//! limit of `Schur::try_new` only turns that into a `None` (and its eigenvalues-only methods,
//! which skip the Schur vectors, run with no limit at all). Here the exceptional shifts make
//! those converge, and at most 60 sweeps per eigenvalue bound the time.

use nalgebra::{Complex, DMatrix};

use super::error::{LinearError, Result};

/// Maximum number of QR sweeps spent on one eigenvalue (or pair) before giving up.
const MAX_ITS: usize = 60;

/// Reusable workspace for [`eigenvalues`], so repeated calls on matrices of the same size do
/// not allocate.
#[derive(Clone, Debug, Default)]
pub struct EigenWorkspace {
    /// Padded (n+1)x(n+1) row-major copy of the matrix, indexed from 1.
    a: Vec<f64>,
    /// Real parts (indexed from 1).
    wr: Vec<f64>,
    /// Imaginary parts (indexed from 1).
    wi: Vec<f64>,
}

impl EigenWorkspace {
    /// Creates an empty workspace (it grows on first use).
    pub fn new() -> Self {
        Self::default()
    }

    /// Loads a column-major `n x n` matrix given by an element accessor.
    fn load(&mut self, n: usize, get: impl Fn(usize, usize) -> f64) {
        let n1 = n + 1;
        self.a.clear();
        self.a.resize(n1 * n1, 0.0);
        for i in 0..n {
            for j in 0..n {
                self.a[(i + 1) * n1 + j + 1] = get(i, j);
            }
        }
        self.wr.clear();
        self.wr.resize(n1, 0.0);
        self.wi.clear();
        self.wi.resize(n1, 0.0);
    }

    /// Computes the eigenvalues of the `n x n` matrix whose entry (i, j) is `get(i, j)` and
    /// writes them (unsorted, conjugate pairs adjacent) into `out`.
    ///
    /// Returns an error if an input entry is not finite, an eigenvalue overflows, or the QR
    /// iteration does not converge (at most 60 sweeps per eigenvalue, so it always returns).
    pub fn compute(
        &mut self,
        n: usize,
        get: impl Fn(usize, usize) -> f64,
        out: &mut Vec<Complex<f64>>,
    ) -> Result<()> {
        out.clear();
        if n == 0 {
            return Ok(());
        }
        self.load(n, get);
        if self.a.iter().any(|v| !v.is_finite()) {
            return Err(LinearError::NonFinite(
                "matrix passed to the eigenvalue solver".into(),
            ));
        }
        if n == 1 {
            out.push(Complex::new(self.a[n + 2], 0.0));
            return Ok(());
        }
        // Entries beyond 1e150 (or all below 1e-150) would overflow (underflow) in the
        // products of the QR sweeps: scale by a power of two, which is exact, and scale the
        // eigenvalues back. Matrices in between are left untouched (results unchanged).
        let big = self.a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let scale = if big > 1e150 || (big > 0.0 && big < 1e-150) {
            2f64.powi(big.log2().floor() as i32)
        } else {
            1.0
        };
        if scale != 1.0 {
            self.a.iter_mut().for_each(|v| *v /= scale);
        }
        balance(&mut self.a, n);
        hessenberg(&mut self.a, n);
        hqr(&mut self.a, n, &mut self.wr, &mut self.wi)?;
        out.extend((1..=n).map(|i| Complex::new(self.wr[i] * scale, self.wi[i] * scale)));
        if out.iter().any(|z| !z.re.is_finite() || !z.im.is_finite()) {
            out.clear();
            return Err(LinearError::NonFinite(
                "an eigenvalue overflowed (the matrix's entries are too large)".into(),
            ));
        }
        Ok(())
    }
}

/// Eigenvalues of a real square matrix, sorted by real part then imaginary part.
///
/// Returns [`LinearError::DimensionMismatch`] for a non-square matrix,
/// [`LinearError::NonFinite`] for NaN/infinite entries and [`LinearError::NoConvergence`] if
/// the QR iteration fails (extremely rare thanks to exceptional shifts).
pub fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex<f64>>> {
    if a.nrows() != a.ncols() {
        return Err(LinearError::DimensionMismatch(format!(
            "eigenvalues need a square matrix, got {}x{}",
            a.nrows(),
            a.ncols()
        )));
    }
    let mut ws = EigenWorkspace::new();
    let mut out = Vec::with_capacity(a.nrows());
    ws.compute(a.nrows(), |i, j| a[(i, j)], &mut out)?;
    sort_eigenvalues(&mut out);
    Ok(out)
}

/// Sorts eigenvalues deterministically: by real part, then by imaginary part (total order on
/// `f64`, so NaNs cannot cause a panic).
pub fn sort_eigenvalues(v: &mut [Complex<f64>]) {
    v.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
}

/// Parlett–Reinsch balancing by powers of two (EISPACK `balanc`), 1-based padded storage.
fn balance(a: &mut [f64], n: usize) {
    const RADIX: f64 = 2.0;
    let sqrdx = RADIX * RADIX;
    let n1 = n + 1;
    let mut done = false;
    // Each sweep either changes nothing (and stops) or reduces the norm by >= 5 %, so this
    // terminates; the cap is a belt-and-braces guard.
    let mut sweeps = 0;
    while !done && sweeps < 200 {
        sweeps += 1;
        done = true;
        for i in 1..=n {
            let mut r = 0.0;
            let mut c = 0.0;
            for j in 1..=n {
                if j != i {
                    c += a[j * n1 + i].abs();
                    r += a[i * n1 + j].abs();
                }
            }
            if c != 0.0 && r != 0.0 {
                let mut g = r / RADIX;
                let mut f = 1.0;
                let s = c + r;
                while c < g {
                    f *= RADIX;
                    c *= sqrdx;
                }
                g = r * RADIX;
                while c > g {
                    f /= RADIX;
                    c /= sqrdx;
                }
                if (c + r) / f < 0.95 * s {
                    done = false;
                    let g = 1.0 / f;
                    for j in 1..=n {
                        a[i * n1 + j] *= g;
                    }
                    for j in 1..=n {
                        a[j * n1 + i] *= f;
                    }
                }
            }
        }
    }
}

/// Reduction to upper Hessenberg form by Gaussian elimination with partial pivoting
/// (EISPACK `elmhes`); entries below the subdiagonal are zeroed afterwards.
fn hessenberg(a: &mut [f64], n: usize) {
    let n1 = n + 1;
    for m in 2..n {
        let mut x = 0.0f64;
        let mut i = m;
        for j in m..=n {
            if a[j * n1 + m - 1].abs() > x.abs() {
                x = a[j * n1 + m - 1];
                i = j;
            }
        }
        if i != m {
            for j in (m - 1)..=n {
                a.swap(i * n1 + j, m * n1 + j);
            }
            for j in 1..=n {
                a.swap(j * n1 + i, j * n1 + m);
            }
        }
        if x != 0.0 {
            for i in (m + 1)..=n {
                let mut y = a[i * n1 + m - 1];
                if y != 0.0 {
                    y /= x;
                    a[i * n1 + m - 1] = y;
                    for j in m..=n {
                        a[i * n1 + j] -= y * a[m * n1 + j];
                    }
                    for j in 1..=n {
                        a[j * n1 + m] += y * a[j * n1 + i];
                    }
                }
            }
        }
    }
    for i in 3..=n {
        for j in 1..(i - 1) {
            a[i * n1 + j] = 0.0;
        }
    }
}

#[inline]
fn sign(a: f64, b: f64) -> f64 {
    if b >= 0.0 {
        a.abs()
    } else {
        -a.abs()
    }
}

/// Francis double-shift QR on an upper Hessenberg matrix (EISPACK `hqr`), eigenvalues only.
#[allow(clippy::many_single_char_names)]
fn hqr(a: &mut [f64], n: usize, wr: &mut [f64], wi: &mut [f64]) -> Result<()> {
    let n1 = n + 1;
    let at = |i: usize, j: usize| i * n1 + j;
    let mut anorm = 0.0;
    for i in 1..=n {
        for j in i.saturating_sub(1).max(1)..=n {
            anorm += a[at(i, j)].abs();
        }
    }
    let mut nn = n;
    let mut t = 0.0;
    let (mut p, mut q, mut r): (f64, f64, f64);
    let (mut x, mut y, mut z, mut w);
    while nn >= 1 {
        let mut its = 0;
        loop {
            // Look for a single small subdiagonal element.
            let mut l = nn;
            while l >= 2 {
                let mut s = a[at(l - 1, l - 1)].abs() + a[at(l, l)].abs();
                if s == 0.0 {
                    s = anorm;
                }
                if a[at(l, l - 1)].abs() + s == s {
                    a[at(l, l - 1)] = 0.0;
                    break;
                }
                l -= 1;
            }
            x = a[at(nn, nn)];
            if l == nn {
                // One root found.
                wr[nn] = x + t;
                wi[nn] = 0.0;
                nn -= 1;
                break;
            }
            y = a[at(nn - 1, nn - 1)];
            w = a[at(nn, nn - 1)] * a[at(nn - 1, nn)];
            if l == nn - 1 {
                // Two roots found.
                p = 0.5 * (y - x);
                q = p * p + w;
                z = q.abs().sqrt();
                x += t;
                if q >= 0.0 {
                    z = p + sign(z, p);
                    wr[nn - 1] = x + z;
                    wr[nn] = x + z;
                    if z != 0.0 {
                        wr[nn] = x - w / z;
                    }
                    wi[nn - 1] = 0.0;
                    wi[nn] = 0.0;
                } else {
                    wr[nn - 1] = x + p;
                    wr[nn] = x + p;
                    wi[nn - 1] = -z;
                    wi[nn] = z;
                }
                nn = nn.saturating_sub(2);
                break;
            }
            // No roots found yet: continue iterating.
            if its == MAX_ITS {
                return Err(LinearError::NoConvergence(
                    "QR eigenvalue iteration exceeded its iteration limit".into(),
                ));
            }
            if its == 10 || its == 20 || its == 40 {
                // Exceptional shift.
                t += x;
                for i in 1..=nn {
                    a[at(i, i)] -= x;
                }
                let s = a[at(nn, nn - 1)].abs() + a[at(nn - 1, nn - 2)].abs();
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            its += 1;
            // Form shift and look for two consecutive small subdiagonal elements.
            let mut m = nn - 2;
            loop {
                z = a[at(m, m)];
                r = x - z;
                let s0 = y - z;
                p = (r * s0 - w) / a[at(m + 1, m)] + a[at(m, m + 1)];
                q = a[at(m + 1, m + 1)] - z - r - s0;
                r = a[at(m + 2, m + 1)];
                let s = p.abs() + q.abs() + r.abs();
                p /= s;
                q /= s;
                r /= s;
                if m == l {
                    break;
                }
                let u = a[at(m, m - 1)].abs() * (q.abs() + r.abs());
                let v = p.abs() * (a[at(m - 1, m - 1)].abs() + z.abs() + a[at(m + 1, m + 1)].abs());
                if u + v == v {
                    break;
                }
                m -= 1;
            }
            for i in (m + 2)..=nn {
                a[at(i, i - 2)] = 0.0;
                if i != m + 2 {
                    a[at(i, i - 3)] = 0.0;
                }
            }
            // Double QR step on rows l..nn and columns m..nn.
            let mut k = m;
            while k < nn {
                if k != m {
                    p = a[at(k, k - 1)];
                    q = a[at(k + 1, k - 1)];
                    r = 0.0;
                    if k != nn - 1 {
                        r = a[at(k + 2, k - 1)];
                    }
                    x = p.abs() + q.abs() + r.abs();
                    if x != 0.0 {
                        p /= x;
                        q /= x;
                        r /= x;
                    }
                }
                let s = sign((p * p + q * q + r * r).sqrt(), p);
                if s != 0.0 {
                    if k == m {
                        if l != m {
                            a[at(k, k - 1)] = -a[at(k, k - 1)];
                        }
                    } else {
                        a[at(k, k - 1)] = -s * x;
                    }
                    p += s;
                    x = p / s;
                    y = q / s;
                    z = r / s;
                    q /= p;
                    r /= p;
                    // Row operations on rows k, k+1 (, k+2), columns k..=nn, on disjoint
                    // row slices (no per-element bounds checks).
                    {
                        let (head, tail) = a.split_at_mut((k + 1) * n1);
                        let rk = &mut head[k * n1 + k..k * n1 + nn + 1];
                        let (r1, r2) = tail.split_at_mut(n1);
                        let rk1 = &mut r1[k..nn + 1];
                        if k != nn - 1 {
                            let rk2 = &mut r2[k..nn + 1];
                            for ((e0, e1), e2) in rk.iter_mut().zip(rk1.iter_mut()).zip(rk2) {
                                let pp = *e0 + q * *e1 + r * *e2;
                                *e2 -= pp * z;
                                *e1 -= pp * y;
                                *e0 -= pp * x;
                            }
                        } else {
                            for (e0, e1) in rk.iter_mut().zip(rk1.iter_mut()) {
                                let pp = *e0 + q * *e1;
                                *e1 -= pp * y;
                                *e0 -= pp * x;
                            }
                        }
                    }
                    let mmin = if nn < k + 3 { nn } else { k + 3 };
                    for i in l..=mmin {
                        let width = if k != nn - 1 { 3 } else { 2 };
                        let row = &mut a[i * n1 + k..i * n1 + k + width];
                        if width == 3 {
                            let pp = x * row[0] + y * row[1] + z * row[2];
                            row[2] -= pp * r;
                            row[1] -= pp * q;
                            row[0] -= pp;
                        } else {
                            let pp = x * row[0] + y * row[1];
                            row[1] -= pp * q;
                            row[0] -= pp;
                        }
                    }
                }
                k += 1;
            }
        }
    }
    Ok(())
}
