//! Interconnections of state-space systems: series, parallel, feedback and append.
//!
//! Conventions follow python-control: `series(g1, g2)` is `g2 * g1`, `feedback(g, h, -1.0)`
//! is negative feedback `g / (1 + h g)`. The state vector of every result is `[x_g1; x_g2]`.

use nalgebra::DMatrix;

use super::error::{LinearError, Result};
use super::linalg::solve;
use super::state_space::StateSpace;

/// Common sample time of two systems.
///
/// Both continuous, or both discrete with sample times equal to 1e-12 relative, are
/// compatible. A stateless continuous system (a pure gain) is compatible with anything and
/// takes the other system's sample time.
fn common_dt(g1: &StateSpace, g2: &StateSpace) -> Result<Option<f64>> {
    match (g1.dt, g2.dt) {
        (None, None) => Ok(None),
        (Some(a), Some(b)) if (a - b).abs() <= 1e-12 * a.abs().max(b.abs()) => Ok(Some(a)),
        (None, Some(b)) if g1.nstates() == 0 => Ok(Some(b)),
        (Some(a), None) if g2.nstates() == 0 => Ok(Some(a)),
        (a, b) => Err(LinearError::SampleTimeMismatch(format!(
            "cannot interconnect systems with sample times {a:?} and {b:?}"
        ))),
    }
}

/// Block-diagonal matrix `[[m1, 0], [0, m2]]`.
fn block_diag(m1: &DMatrix<f64>, m2: &DMatrix<f64>) -> DMatrix<f64> {
    let (r1, c1) = m1.shape();
    let (r2, c2) = m2.shape();
    let mut out = DMatrix::zeros(r1 + r2, c1 + c2);
    out.view_mut((0, 0), (r1, c1)).copy_from(m1);
    out.view_mut((r1, c1), (r2, c2)).copy_from(m2);
    out
}

/// Stacks `[top; bottom]`.
fn vstack(top: &DMatrix<f64>, bottom: &DMatrix<f64>) -> DMatrix<f64> {
    let c = top.ncols();
    let mut out = DMatrix::zeros(top.nrows() + bottom.nrows(), c);
    out.view_mut((0, 0), top.shape()).copy_from(top);
    out.view_mut((top.nrows(), 0), bottom.shape())
        .copy_from(bottom);
    out
}

/// Joins `[left, right]`.
fn hstack(left: &DMatrix<f64>, right: &DMatrix<f64>) -> DMatrix<f64> {
    let r = left.nrows();
    let mut out = DMatrix::zeros(r, left.ncols() + right.ncols());
    out.view_mut((0, 0), left.shape()).copy_from(left);
    out.view_mut((0, left.ncols()), right.shape())
        .copy_from(right);
    out
}

/// Series connection `g2 * g1`: the output of `g1` drives the input of `g2`.
///
/// Requires `g1.noutputs() == g2.ninputs()` and compatible sample times.
pub fn series(g1: &StateSpace, g2: &StateSpace) -> Result<StateSpace> {
    g1.validate()?;
    g2.validate()?;
    let dt = common_dt(g1, g2)?;
    if g1.noutputs() != g2.ninputs() {
        return Err(LinearError::DimensionMismatch(format!(
            "series: g1 has {} outputs but g2 has {} inputs",
            g1.noutputs(),
            g2.ninputs()
        )));
    }
    let (n1, n2) = (g1.nstates(), g2.nstates());
    let mut a = block_diag(&g1.a, &g2.a);
    a.view_mut((n1, 0), (n2, n1)).copy_from(&(&g2.b * &g1.c));
    let b = vstack(&g1.b, &(&g2.b * &g1.d));
    let c = hstack(&(&g2.d * &g1.c), &g2.c);
    let d = &g2.d * &g1.d;
    Ok(StateSpace { a, b, c, d, dt })
}

/// Parallel connection `g1 + g2` (same input, outputs summed).
///
/// Requires equal input and output counts and compatible sample times.
pub fn parallel(g1: &StateSpace, g2: &StateSpace) -> Result<StateSpace> {
    g1.validate()?;
    g2.validate()?;
    let dt = common_dt(g1, g2)?;
    if g1.ninputs() != g2.ninputs() || g1.noutputs() != g2.noutputs() {
        return Err(LinearError::DimensionMismatch(format!(
            "parallel: g1 is {}x{} but g2 is {}x{} (outputs x inputs)",
            g1.noutputs(),
            g1.ninputs(),
            g2.noutputs(),
            g2.ninputs()
        )));
    }
    Ok(StateSpace {
        a: block_diag(&g1.a, &g2.a),
        b: vstack(&g1.b, &g2.b),
        c: hstack(&g1.c, &g2.c),
        d: &g1.d + &g2.d,
        dt,
    })
}

/// Feedback connection: `y = g e`, `e = r + sign * h y` (python-control's
/// `feedback(sys1, sys2, sign)`; `sign = -1.0` is negative feedback, giving `g / (1 + h g)` in
/// the SISO case). Input is `r`, output is `y`.
///
/// Requires `h.ninputs() == g.noutputs()` and `h.noutputs() == g.ninputs()`. Returns
/// [`LinearError::AlgebraicLoop`] if `I - sign * D_h D_g` is singular.
pub fn feedback(g: &StateSpace, h: &StateSpace, sign: f64) -> Result<StateSpace> {
    g.validate()?;
    h.validate()?;
    if !sign.is_finite() {
        return Err(LinearError::NonFinite("feedback sign".into()));
    }
    let dt = common_dt(g, h)?;
    if h.ninputs() != g.noutputs() || h.noutputs() != g.ninputs() {
        return Err(LinearError::DimensionMismatch(format!(
            "feedback: g is {}x{} so h must be {}x{}, got {}x{} (outputs x inputs)",
            g.noutputs(),
            g.ninputs(),
            g.ninputs(),
            g.noutputs(),
            h.noutputs(),
            h.ninputs()
        )));
    }
    let (n1, n2) = (g.nstates(), h.nstates());
    let m = g.ninputs();
    // e = E (r + sign D_h C_g x_g + sign C_h x_h), with E = (I - sign D_h D_g)^-1.
    let f = DMatrix::identity(m, m) - (&h.d * &g.d) * sign;
    let e = solve(&f, &DMatrix::identity(m, m), "I - sign*D_h*D_g").map_err(|_| {
        LinearError::AlgebraicLoop("I - sign*D_h*D_g is singular: the loop is not well posed".into())
    })?;
    let ex = hstack(&(&e * &h.d * &g.c * sign), &(&e * &h.c * sign));
    let b_e = vstack(&g.b, &(&h.b * &g.d));
    let mut a = block_diag(&g.a, &h.a);
    a.view_mut((n1, 0), (n2, n1)).copy_from(&(&h.b * &g.c));
    let a = a + &b_e * &ex;
    let b = &b_e * &e;
    let c = hstack(&g.c, &DMatrix::zeros(g.noutputs(), n2)) + &g.d * &ex;
    let d = &g.d * &e;
    Ok(StateSpace { a, b, c, d, dt })
}

/// Block-diagonal append: inputs `[u1; u2]`, outputs `[y1; y2]`, no coupling.
pub fn append(g1: &StateSpace, g2: &StateSpace) -> Result<StateSpace> {
    g1.validate()?;
    g2.validate()?;
    let dt = common_dt(g1, g2)?;
    Ok(StateSpace {
        a: block_diag(&g1.a, &g2.a),
        b: block_diag(&g1.b, &g2.b),
        c: block_diag(&g1.c, &g2.c),
        d: block_diag(&g1.d, &g2.d),
        dt,
    })
}
