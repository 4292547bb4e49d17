//! SISO transfer functions `num(s) / den(s)` and their state-space realisation.

use nalgebra::{Complex, DMatrix};

use super::error::{LinearError, Result};
use super::state_space::StateSpace;

/// A single-input single-output rational transfer function `num(s) / den(s)`, coefficients in
/// descending powers of `s` (so `[1.0, 2.0]` is `s + 2`).
///
/// Only proper transfer functions (`deg num <= deg den`) are accepted by
/// [`TransferFunction::new`]; leading zeros of `num` are removed.
#[derive(Clone, Debug, PartialEq)]
pub struct TransferFunction {
    /// Numerator coefficients, descending powers of s.
    pub num: Vec<f64>,
    /// Denominator coefficients, descending powers of s; the first is non-zero.
    pub den: Vec<f64>,
}

impl TransferFunction {
    /// Creates a proper transfer function.
    ///
    /// Errors: non-finite coefficients, an empty or zero-leading denominator, or an improper
    /// ratio (numerator degree above denominator degree).
    pub fn new(num: Vec<f64>, den: Vec<f64>) -> Result<Self> {
        if num.iter().chain(den.iter()).any(|v| !v.is_finite()) {
            return Err(LinearError::NonFinite(
                "transfer function coefficient".into(),
            ));
        }
        match den.first() {
            None => {
                return Err(LinearError::InvalidArgument(
                    "empty denominator".into(),
                ))
            }
            Some(&d0) if d0 == 0.0 => {
                return Err(LinearError::InvalidArgument(
                    "the leading denominator coefficient must be non-zero".into(),
                ))
            }
            _ => {}
        }
        let first = num.iter().position(|&v| v != 0.0).unwrap_or(num.len());
        let mut num: Vec<f64> = num[first..].to_vec();
        if num.is_empty() {
            num.push(0.0);
        }
        if num.len() > den.len() {
            return Err(LinearError::InvalidArgument(format!(
                "improper transfer function: numerator degree {} > denominator degree {}",
                num.len() - 1,
                den.len() - 1
            )));
        }
        Ok(TransferFunction { num, den })
    }

    /// Evaluates `num(s) / den(s)` by Horner's rule (infinite or NaN at a pole).
    pub fn eval(&self, s: Complex<f64>) -> Complex<f64> {
        horner(&self.num, s) / horner(&self.den, s)
    }

    /// Controllable canonical realisation (the `scipy.signal.tf2ss` / python-control form):
    /// `A` has `-a_1 .. -a_n` in its first row and ones on the subdiagonal, `B = e_1`,
    /// `C = [b_1 - a_1 b_0, ..., b_n - a_n b_0]`, `D = b_0`, after normalising the denominator
    /// to be monic (b_0 is the direct feedthrough).
    pub fn to_ss(&self) -> Result<StateSpace> {
        let d0 = match self.den.first() {
            Some(&v) if v != 0.0 && v.is_finite() => v,
            _ => {
                return Err(LinearError::InvalidArgument(
                    "the leading denominator coefficient must be non-zero".into(),
                ))
            }
        };
        let n = self.den.len() - 1;
        if self.num.len() > n + 1 {
            return Err(LinearError::InvalidArgument(
                "improper transfer function".into(),
            ));
        }
        let den: Vec<f64> = self.den.iter().map(|v| v / d0).collect();
        let mut num = vec![0.0; n + 1 - self.num.len()];
        num.extend(self.num.iter().map(|v| v / d0));
        let b0 = num[0];
        let mut a = DMatrix::zeros(n, n);
        for j in 0..n {
            a[(0, j)] = -den[j + 1];
        }
        for i in 1..n {
            a[(i, i - 1)] = 1.0;
        }
        let mut b = DMatrix::zeros(n, 1);
        if n > 0 {
            b[(0, 0)] = 1.0;
        }
        let c = DMatrix::from_fn(1, n, |_, j| num[j + 1] - den[j + 1] * b0);
        let d = DMatrix::from_element(1, 1, b0);
        StateSpace::new(a, b, c, d)
    }
}

/// Horner evaluation of a polynomial with coefficients in descending powers.
fn horner(p: &[f64], s: Complex<f64>) -> Complex<f64> {
    p.iter()
        .fold(Complex::new(0.0, 0.0), |acc, &c| acc * s + Complex::new(c, 0.0))
}
