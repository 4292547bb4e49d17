//! Continuous-to-discrete conversion (`c2d`): zero-order hold and Tustin (bilinear).

use nalgebra::{DMatrix, DVector};

use super::error::{LinearError, Result};
use super::expm::expm;
use super::linalg::{check_finite, check_finite_scalar, solve};
use super::state_space::StateSpace;

/// Discretisation method for [`c2d`] and [`c2d_affine`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum C2dMethod {
    /// Zero-order hold on the inputs (exact for piecewise-constant inputs).
    Zoh,
    /// Tustin / bilinear transform `s = (2/T) (z - 1)/(z + 1)`; with `prewarp: Some(w)` the
    /// map `s = (w / tan(w T / 2)) (z - 1)/(z + 1)` makes the discrete and continuous frequency
    /// responses agree exactly at `w` rad/s (MATLAB's `'PrewarpFrequency'`).
    Tustin {
        /// Optional prewarp frequency in rad/s (0 < w < pi/T).
        prewarp: Option<f64>,
    },
}

fn check_dt(dt: f64) -> Result<()> {
    check_finite_scalar(dt, "sample time")?;
    if dt <= 0.0 {
        return Err(LinearError::InvalidArgument(format!(
            "sample time must be positive, got {dt}"
        )));
    }
    Ok(())
}

/// Effective step `T'` of the Tustin map `s = (2/T') (z - 1)/(z + 1)`: `T` itself, or
/// `2 tan(w T / 2) / w` with prewarping at `w`.
fn tustin_step(dt: f64, prewarp: Option<f64>) -> Result<f64> {
    match prewarp {
        None => Ok(dt),
        Some(w) => {
            check_finite_scalar(w, "prewarp frequency")?;
            if w <= 0.0 || w * dt >= std::f64::consts::PI {
                return Err(LinearError::InvalidArgument(format!(
                    "prewarp frequency must be in (0, pi/T) = (0, {}), got {w}",
                    std::f64::consts::PI / dt
                )));
            }
            Ok(2.0 * (w * dt / 2.0).tan() / w)
        }
    }
}

/// ZOH discretisation of `(A, B)`: `[A_d, B_d] = top block row of expm([[A, B], [0, 0]] T)`.
fn zoh_ab(a: &DMatrix<f64>, b: &DMatrix<f64>, dt: f64) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
    let n = a.nrows();
    let m = b.ncols();
    let mut big = DMatrix::zeros(n + m, n + m);
    big.view_mut((0, 0), (n, n)).copy_from(&(a * dt));
    big.view_mut((0, n), (n, m)).copy_from(&(b * dt));
    let e = expm(&big)?;
    Ok((
        e.view((0, 0), (n, n)).into_owned(),
        e.view((0, n), (n, m)).into_owned(),
    ))
}

/// Converts a continuous-time system to discrete time with sample time `dt`.
///
/// - ZOH: `A_d = e^{A T}`, `B_d = int_0^T e^{A s} ds B` (via [`expm`] of the augmented matrix),
///   `C_d = C`, `D_d = D`.
/// - Tustin (MATLAB / scipy `bilinear` realisation, with `T'` the prewarped step or `T`):
///   `A_d = (I - A T'/2)^-1 (I + A T'/2)`, `B_d = (I - A T'/2)^-1 B T'`,
///   `C_d = C (I - A T'/2)^-1`, `D_d = D + C (I - A T'/2)^-1 B T'/2`.
///
/// Errors: `sys` already discrete, invalid `dt` or prewarp, or `I - A T'/2` singular (a pole
/// at `s = 2/T'`).
pub fn c2d(sys: &StateSpace, dt: f64, method: C2dMethod) -> Result<StateSpace> {
    sys.validate()?;
    if sys.is_discrete() {
        return Err(LinearError::InvalidArgument(
            "c2d needs a continuous-time system".into(),
        ));
    }
    check_dt(dt)?;
    let n = sys.nstates();
    match method {
        C2dMethod::Zoh => {
            let (ad, bd) = zoh_ab(&sys.a, &sys.b, dt)?;
            StateSpace::new_discrete(ad, bd, sys.c.clone(), sys.d.clone(), dt)
        }
        C2dMethod::Tustin { prewarp } => {
            let tp = tustin_step(dt, prewarp)?;
            let eye = DMatrix::identity(n, n);
            let ima = &eye - &sys.a * (tp / 2.0);
            let ipa = &eye + &sys.a * (tp / 2.0);
            let ad = solve(&ima, &ipa, "I - A T/2 in the Tustin transform")?;
            let bd = solve(&ima, &(&sys.b * tp), "I - A T/2 in the Tustin transform")?;
            // C (I - A T/2)^-1 = ((I - A T/2)^-T C^T)^T
            let cd = solve(
                &ima.transpose(),
                &sys.c.transpose(),
                "I - A T/2 in the Tustin transform",
            )?
            .transpose();
            let dd = &sys.d + &sys.c * &bd * 0.5;
            StateSpace::new_discrete(ad, bd, cd, dd, dt)
        }
    }
}

/// Discretises the affine system `x' = A x + B u + E` (constant `E`) with the input and `E`
/// held constant over each step, returning `(A_d, B_d, E_d)` such that
/// `x[k+1] = A_d x[k] + B_d u[k] + E_d` (the state keeps its physical meaning).
///
/// - ZOH: exact; `E` is treated as an extra input column held at 1.
/// - Tustin: the trapezoidal rule on the state with `u` and `E` constant over the step:
///   `A_d = (I - A T'/2)^-1 (I + A T'/2)`, `B_d = (I - A T'/2)^-1 B T'`,
///   `E_d = (I - A T'/2)^-1 E T'` (`T'` = `T`, or the prewarped step).
pub fn c2d_affine(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    e: &DVector<f64>,
    dt: f64,
    method: C2dMethod,
) -> Result<(DMatrix<f64>, DMatrix<f64>, DVector<f64>)> {
    let n = a.nrows();
    if a.ncols() != n || b.nrows() != n || e.nrows() != n {
        return Err(LinearError::DimensionMismatch(format!(
            "c2d_affine: A {}x{}, B {}x{}, E {} do not fit",
            a.nrows(),
            a.ncols(),
            b.nrows(),
            b.ncols(),
            e.nrows()
        )));
    }
    check_finite(a, "A")?;
    check_finite(b, "B")?;
    if e.iter().any(|v| !v.is_finite()) {
        return Err(LinearError::NonFinite("E has a NaN or infinite entry".into()));
    }
    check_dt(dt)?;
    let m = b.ncols();
    let mut be = DMatrix::zeros(n, m + 1);
    be.view_mut((0, 0), (n, m)).copy_from(b);
    be.set_column(m, e);
    let (ad, bed) = match method {
        C2dMethod::Zoh => zoh_ab(a, &be, dt)?,
        C2dMethod::Tustin { prewarp } => {
            let tp = tustin_step(dt, prewarp)?;
            let eye = DMatrix::identity(n, n);
            let ima = &eye - a * (tp / 2.0);
            let ipa = &eye + a * (tp / 2.0);
            let ad = solve(&ima, &ipa, "I - A T/2 in the Tustin transform")?;
            let bed = solve(&ima, &(&be * tp), "I - A T/2 in the Tustin transform")?;
            (ad, bed)
        }
    };
    let bd = bed.view((0, 0), (n, m)).into_owned();
    let ed = bed.column(m).into_owned();
    Ok((ad, bd, ed))
}
