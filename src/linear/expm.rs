//! Matrix exponential by scaling and squaring with Padé approximants (Higham 2005).
//!
//! N. J. Higham, "The scaling and squaring method for the matrix exponential revisited",
//! SIAM J. Matrix Anal. Appl. 26(4), 2005: Padé degree 3, 5, 7, 9 or 13 chosen from the
//! 1-norm, with the theta_m bounds of Table 2.3, giving backward error below the unit
//! roundoff in exact arithmetic.

use nalgebra::DMatrix;

use super::error::{LinearError, Result};
use super::linalg::{check_finite, one_norm, solve};

/// theta_m for m = 3, 5, 7, 9, 13 (Higham 2005, Table 2.3, double precision).
const THETA: [f64; 5] = [
    1.495_585_217_958_292e-2,
    2.539_398_330_063_23e-1,
    9.504_178_996_162_932e-1,
    2.097_847_961_257_068,
    5.371_920_351_148_152,
];

/// Padé coefficients b_0..b_m for m = 3, 5, 7, 9.
const PADE3: [f64; 4] = [120.0, 60.0, 12.0, 1.0];
const PADE5: [f64; 6] = [30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0];
const PADE7: [f64; 8] = [
    17_297_280.0,
    8_648_640.0,
    1_995_840.0,
    277_200.0,
    25_200.0,
    1_512.0,
    56.0,
    1.0,
];
const PADE9: [f64; 10] = [
    17_643_225_600.0,
    8_821_612_800.0,
    2_075_673_600.0,
    302_702_400.0,
    30_270_240.0,
    2_162_160.0,
    110_880.0,
    3_960.0,
    90.0,
    1.0,
];
/// Padé coefficients b_0..b_13 for m = 13.
const PADE13: [f64; 14] = [
    64_764_752_532_480_000.0,
    32_382_376_266_240_000.0,
    7_771_770_303_897_600.0,
    1_187_353_796_428_800.0,
    129_060_195_264_000.0,
    10_559_470_521_600.0,
    670_442_572_800.0,
    33_522_128_640.0,
    1_323_241_920.0,
    40_840_800.0,
    960_960.0,
    16_380.0,
    182.0,
    1.0,
];

/// Matrix exponential `e^A` of a square real matrix.
///
/// Errors: non-square or non-finite input, or a norm so large that the result overflows.
pub fn expm(a: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(LinearError::DimensionMismatch(format!(
            "expm needs a square matrix, got {}x{}",
            n,
            a.ncols()
        )));
    }
    check_finite(a, "expm argument")?;
    if n == 0 {
        return Ok(a.clone());
    }
    let norm = one_norm(a);
    let eye = DMatrix::<f64>::identity(n, n);
    let small: [(f64, &[f64]); 4] = [
        (THETA[0], &PADE3),
        (THETA[1], &PADE5),
        (THETA[2], &PADE7),
        (THETA[3], &PADE9),
    ];
    for (theta, coeffs) in small {
        if norm <= theta {
            return pade_small(a, &eye, coeffs);
        }
    }
    // Degree 13 with scaling by 2^-s.
    let s = if norm > THETA[4] {
        (norm / THETA[4]).log2().ceil().max(0.0) as i32
    } else {
        0
    };
    if s > 1000 {
        return Err(LinearError::NonFinite(
            "expm argument norm is too large (result overflows)".into(),
        ));
    }
    let a = a * 2f64.powi(-s);
    let b = &PADE13;
    let a2 = &a * &a;
    let a4 = &a2 * &a2;
    let a6 = &a4 * &a2;
    let u_inner = &a6 * (&a6 * b[13] + &a4 * b[11] + &a2 * b[9])
        + &a6 * b[7]
        + &a4 * b[5]
        + &a2 * b[3]
        + &eye * b[1];
    let u = &a * u_inner;
    let v = &a6 * (&a6 * b[12] + &a4 * b[10] + &a2 * b[8])
        + &a6 * b[6]
        + &a4 * b[4]
        + &a2 * b[2]
        + &eye * b[0];
    let mut r = solve(&(&v - &u), &(&v + &u), "Padé denominator in expm")?;
    for _ in 0..s {
        r = &r * &r;
    }
    check_finite(&r, "expm result")?;
    Ok(r)
}

/// Padé approximant of degree m = coeffs.len() - 1 (odd, <= 9) without scaling.
fn pade_small(a: &DMatrix<f64>, eye: &DMatrix<f64>, coeffs: &[f64]) -> Result<DMatrix<f64>> {
    let a2 = a * a;
    // Even powers A^0, A^2, A^4, ...
    let mut pow = eye.clone();
    let mut u_inner = DMatrix::zeros(a.nrows(), a.ncols());
    let mut v = DMatrix::zeros(a.nrows(), a.ncols());
    for k in 0..coeffs.len() / 2 {
        v += &pow * coeffs[2 * k];
        u_inner += &pow * coeffs[2 * k + 1];
        pow = &pow * &a2;
    }
    let u = a * u_inner;
    solve(&(&v - &u), &(&v + &u), "Padé denominator in expm")
}
