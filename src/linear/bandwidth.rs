//! Bandwidth of a SISO system: the first frequency where the gain drops a given number of dB
//! below its DC gain (MATLAB's `bandwidth`, python-control's `bandwidth`).

use super::error::{LinearError, Result};
use super::frequency::logspace;
use super::state_space::StateSpace;
use crate::numeric::{bisect, Stop};

/// Grid density used to bracket the crossing (points per decade).
pub(crate) const POINTS_PER_DECADE: usize = 100;

/// Log-frequency search range from the pole magnitudes: two decades below the smallest
/// non-zero pole magnitude to two decades above the largest (`[1e-3, 1e3]` without poles),
/// capped below the Nyquist frequency for a discrete system.
pub(crate) fn search_range(sys: &StateSpace) -> (f64, f64) {
    let mags: Vec<f64> = sys
        .poles()
        .iter()
        .map(|p| match sys.dt {
            None => p.norm(),
            Some(dt) if p.norm() > 0.0 => (p.ln() / dt).norm(),
            Some(_) => 0.0,
        })
        .filter(|m| m.is_finite() && *m > 0.0)
        .collect();
    let (mut lo, mut hi) = if mags.is_empty() {
        (-3.0, 3.0)
    } else {
        let mn = mags.iter().copied().fold(f64::INFINITY, f64::min);
        let mx = mags.iter().copied().fold(0.0, f64::max);
        (mn.log10().floor() - 2.0, mx.log10().ceil() + 2.0)
    };
    if let Some(dt) = sys.dt {
        let nyq = (std::f64::consts::PI / dt).log10();
        hi = hi.min(nyq);
        lo = lo.min(hi - 3.0);
    }
    (lo, hi)
}

/// Widest search range, in decades: 64 decades (6 401 grid points) bound the work of
/// [`bandwidth`] and [`crate::linear::margins`]; poles spreading wider than that (beyond what any
/// physical system here has: the robot's rates are capped at 1e12) are refused.
pub(crate) const MAX_DECADES: f64 = 64.0;

/// The log grid of [`search_range`] at [`POINTS_PER_DECADE`]; an error if the range is wider
/// than [`MAX_DECADES`] or not finite.
pub(crate) fn search_grid(sys: &StateSpace) -> Result<Vec<f64>> {
    let (lo, hi) = search_range(sys);
    if !(lo.is_finite() && hi.is_finite()) || hi - lo > MAX_DECADES {
        return Err(LinearError::InvalidArgument(format!(
            "the poles span 10^{lo}..10^{hi} rad/s, more than {MAX_DECADES} decades"
        )));
    }
    let npts = ((hi - lo) * POINTS_PER_DECADE as f64).ceil() as usize + 1;
    Ok(logspace(lo, hi, npts))
}

/// First frequency (rad/s) at which `|G(j w)|` falls `|db_drop|` dB below `|G(0)|`
/// (`db_drop < 0`, e.g. -3.0), or `None` if the gain never drops that far on the search range
/// (python-control returns `inf` there).
///
/// Method (python-control's): the first sample of a log grid (100 points per decade, two
/// decades beyond the poles) below the threshold brackets the crossing with the sample
/// before it (or 0), then bisection to 1e-10 relative.
///
/// Errors: not SISO, `db_drop >= 0` or not finite, poles spread over more than
/// [`MAX_DECADES`], infinite DC gain (a pole at s = 0 or
/// z = 1; python-control returns NaN).
pub fn bandwidth(sys: &StateSpace, db_drop: f64) -> Result<Option<f64>> {
    sys.validate()?;
    if !sys.is_siso() {
        return Err(LinearError::DimensionMismatch(
            "bandwidth needs a SISO system".into(),
        ));
    }
    if !db_drop.is_finite() || db_drop >= 0.0 {
        return Err(LinearError::InvalidArgument(format!(
            "db_drop must be a negative number of dB, got {db_drop}"
        )));
    }
    let grid = search_grid(sys)?;
    let dc = sys.dc_gain()?[(0, 0)].abs();
    let target = dc * 10f64.powf(db_drop / 20.0);
    let gain = |w: f64| sys.freq_response(w)[(0, 0)].norm();
    let below = |w: f64| gain(w) - target < 0.0;
    let Some(idx) = grid.iter().position(|&w| below(w)) else {
        return Ok(None);
    };
    let a = if idx == 0 { 0.0 } else { grid[idx - 1] };
    // gain(a) >= target, gain(b) < target.
    let stop = Stop::RelativeWidth {
        rtol: 1e-10,
        max: 200,
    };
    Ok(Some(bisect(a, grid[idx], stop, below).mid()))
}
