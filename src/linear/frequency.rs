//! Frequency-domain evaluation: log-spaced grids, singular values and Bode data.

use nalgebra::{Complex, DMatrix};

use super::error::{LinearError, Result};
use super::linalg::scaled_singular_values;
use super::state_space::StateSpace;

/// `n` points logarithmically spaced from `10^lo_exp` to `10^hi_exp` inclusive (like numpy's
/// `logspace`). `n = 1` gives `[10^lo_exp]`, `n = 0` an empty vector.
pub fn logspace(lo_exp: f64, hi_exp: f64, n: usize) -> Vec<f64> {
    match n {
        0 => Vec::new(),
        1 => vec![10f64.powf(lo_exp)],
        _ => (0..n)
            .map(|k| {
                let e = lo_exp + (hi_exp - lo_exp) * (k as f64) / ((n - 1) as f64);
                10f64.powf(e)
            })
            .collect(),
    }
}

/// Singular values of a complex matrix in descending order; all `+inf` if an entry is not
/// finite (for example at a pole). Entries of any finite size are accepted: the SVD runs on
/// the matrix scaled by its largest entry, so it cannot overflow.
pub fn singular_values(g: &DMatrix<Complex<f64>>) -> Vec<f64> {
    let k = g.nrows().min(g.ncols());
    if k == 0 {
        return Vec::new();
    }
    if g.iter().any(|v| !v.re.is_finite() || !v.im.is_finite()) {
        return vec![f64::INFINITY; k];
    }
    if g.len() == 1 {
        return vec![g[(0, 0)].norm()];
    }
    let mut sv = scaled_singular_values(g);
    sv.sort_by(|a, b| b.total_cmp(a));
    sv
}

/// Largest singular value of a complex matrix (0 for an empty matrix, `+inf` if an entry is
/// not finite).
pub fn sigma_max(g: &DMatrix<Complex<f64>>) -> f64 {
    singular_values(g).first().copied().unwrap_or(0.0)
}

/// Singular values (descending) of the frequency response at each frequency of `w` (rad/s);
/// continuous systems at `s = j w`, discrete at `z = e^{j w dt}`.
pub fn sigma(sys: &StateSpace, w: &[f64]) -> Vec<Vec<f64>> {
    w.iter()
        .map(|&wk| singular_values(&sys.freq_response(wk)))
        .collect()
}

/// Bode data of a SISO system: `(magnitude, phase)` at each frequency of `w` (rad/s), with
/// the magnitude as an absolute value (not dB) and the phase in radians, unwrapped along `w`
/// (consecutive values differ by less than pi).
///
/// Returns [`LinearError::DimensionMismatch`] if `sys` is not SISO.
pub fn bode_siso(sys: &StateSpace, w: &[f64]) -> Result<(Vec<f64>, Vec<f64>)> {
    if !sys.is_siso() {
        return Err(LinearError::DimensionMismatch(format!(
            "bode_siso needs a SISO system, got {}x{}",
            sys.noutputs(),
            sys.ninputs()
        )));
    }
    let mut mag = Vec::with_capacity(w.len());
    let mut phase: Vec<f64> = Vec::with_capacity(w.len());
    for &wk in w {
        let g = sys.freq_response(wk)[(0, 0)];
        mag.push(g.norm());
        let mut ph = g.arg();
        if let Some(&prev) = phase.last() {
            if prev.is_finite() && ph.is_finite() {
                let two_pi = 2.0 * std::f64::consts::PI;
                ph += two_pi * ((prev - ph) / two_pi).round();
            }
        }
        phase.push(ph);
    }
    Ok((mag, phase))
}
