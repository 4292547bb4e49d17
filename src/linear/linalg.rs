//! Small dense linear-algebra helpers shared by the toolkit (checked solves, finiteness).

use nalgebra::{Complex, DMatrix};

use super::error::{LinearError, Result};

/// Returns an error naming `what` if any entry of `m` is NaN or infinite.
pub fn check_finite(m: &DMatrix<f64>, what: &str) -> Result<()> {
    if m.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(LinearError::NonFinite(format!(
            "{what} has a NaN or infinite entry"
        )))
    }
}

/// Returns an error naming `what` if `x` is NaN or infinite.
pub fn check_finite_scalar(x: f64, what: &str) -> Result<()> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(LinearError::NonFinite(format!(
            "{what} = {x} is not finite"
        )))
    }
}

/// Solves `a x = b` by LU with partial pivoting; reports [`LinearError::Singular`] when a
/// pivot is zero or negligible relative to the 1-norm of `a` (relative size below
/// `n * f64::EPSILON`), or when the result is not finite.
pub fn solve(a: &DMatrix<f64>, b: &DMatrix<f64>, what: &str) -> Result<DMatrix<f64>> {
    let n = a.nrows();
    if a.ncols() != n || b.nrows() != n {
        return Err(LinearError::DimensionMismatch(format!(
            "{what}: cannot solve a {}x{} system with a {}x{} right-hand side",
            a.nrows(),
            a.ncols(),
            b.nrows(),
            b.ncols()
        )));
    }
    if n == 0 {
        return Ok(b.clone());
    }
    let norm = one_norm(a);
    let lu = a.clone().lu();
    let u = lu.u();
    let tol = (n as f64) * f64::EPSILON * norm;
    if norm == 0.0 || (0..n).any(|i| u[(i, i)].abs() <= tol) {
        return Err(LinearError::Singular(what.to_string()));
    }
    match lu.solve(b) {
        Some(x) if x.iter().all(|v| v.is_finite()) => Ok(x),
        _ => Err(LinearError::Singular(what.to_string())),
    }
}

/// Complex version of [`solve`]; returns `None` if the matrix is (numerically) singular.
pub fn solve_complex(
    a: DMatrix<Complex<f64>>,
    b: &DMatrix<Complex<f64>>,
) -> Option<DMatrix<Complex<f64>>> {
    let n = a.nrows();
    if n == 0 {
        return Some(b.clone());
    }
    let norm = (0..n)
        .map(|j| a.column(j).iter().map(|v| v.norm()).sum::<f64>())
        .fold(0.0, f64::max);
    let lu = a.lu();
    let u = lu.u();
    let tol = (n as f64) * f64::EPSILON * norm;
    if norm == 0.0 || (0..n).any(|i| u[(i, i)].norm() <= tol) {
        return None;
    }
    lu.solve(b)
}

/// Matrix 1-norm (maximum absolute column sum).
pub fn one_norm(a: &DMatrix<f64>) -> f64 {
    (0..a.ncols())
        .map(|j| a.column(j).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Largest singular value of a real matrix (0 for an empty matrix, `+inf` if an entry is not
/// finite). The matrix is scaled by its largest entry before the SVD, so finite entries up to
/// `f64::MAX` cannot overflow inside it (nalgebra's SVD panics on the NaN an overflow makes);
/// `sigma(c M) = c sigma(M)` undoes the scaling exactly up to rounding.
pub fn sigma_max_real(d: &DMatrix<f64>) -> f64 {
    if d.is_empty() {
        return 0.0;
    }
    if d.iter().any(|v| !v.is_finite()) {
        return f64::INFINITY;
    }
    let scale = d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if scale == 0.0 {
        return 0.0;
    }
    if d.len() == 1 {
        return scale;
    }
    (d / scale)
        .singular_values()
        .iter()
        .copied()
        .fold(0.0, f64::max)
        * scale
}

/// Singular values (unsorted) of a complex matrix whose entries are all finite, computed on the
/// matrix scaled by its largest entry modulus (see [`sigma_max_real`]); all zero for a zero
/// matrix.
pub fn scaled_singular_values(g: &DMatrix<Complex<f64>>) -> Vec<f64> {
    let scale = g.iter().fold(0.0f64, |m, v| m.max(v.norm()));
    let k = g.nrows().min(g.ncols());
    if scale == 0.0 || !scale.is_finite() {
        return vec![if scale == 0.0 { 0.0 } else { f64::INFINITY }; k];
    }
    // Divide (not multiply by 1 / scale, which overflows for a subnormal scale).
    g.map(|v| v / scale)
        .singular_values()
        .iter()
        .map(|v| v * scale)
        .collect()
}

/// Converts a real matrix to a complex one.
pub fn to_complex(a: &DMatrix<f64>) -> DMatrix<Complex<f64>> {
    a.map(|v| Complex::new(v, 0.0))
}
