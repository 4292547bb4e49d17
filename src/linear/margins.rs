//! Classical gain and phase margins of a SISO loop transfer function.

use nalgebra::Complex;

use super::bandwidth::search_grid;
use super::error::{LinearError, Result};
use super::state_space::StateSpace;
use crate::numeric::{bisect_sign_change, Stop};

/// Gain and phase margins of a loop `L` (closed with unity negative feedback).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Margins {
    /// Gain margin (absolute, not dB): `1 / |L(j w_pc)|` at the phase crossover where this is
    /// smallest; `f64::INFINITY` if the phase never crosses -180 degrees.
    pub gain_margin: f64,
    /// Phase-crossover frequency (rad/s) of `gain_margin` (NaN if none).
    pub phase_crossover: f64,
    /// Phase margin in degrees, `180 + angle L(j w_gc)` wrapped to (-180, 180], the smallest
    /// over all gain crossovers; `f64::INFINITY` if `|L|` never crosses 1.
    pub phase_margin: f64,
    /// Gain-crossover frequency (rad/s) of `phase_margin` (NaN if none).
    pub gain_crossover: f64,
}

/// The crossing of a sign change of `f` on `[a, b]`: the midpoint of the bracket bisected to
/// 1e-12 relative (200 halvings at most).
pub(crate) fn bisect(f: &dyn Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let stop = Stop::RelativeWidth {
        rtol: 1e-12,
        max: 200,
    };
    bisect_sign_change(a, b, stop, f).mid()
}

/// Gain margin and phase margin of the SISO loop `sys`.
///
/// Crossovers are bracketed on a log grid (100 points per decade, two decades beyond the
/// poles) and refined by bisection: phase crossovers are sign changes of `Im L` with
/// `Re L < 0` (plus `w = 0` if `L(0) < 0`), gain crossovers are sign changes of `|L| - 1`.
///
/// Errors: not SISO, invalid system, or poles spread over more than 64 decades.
pub fn margins(sys: &StateSpace) -> Result<Margins> {
    sys.validate()?;
    if !sys.is_siso() {
        return Err(LinearError::DimensionMismatch(
            "margins need a SISO system".into(),
        ));
    }
    let grid = search_grid(sys)?;
    Ok(margins_on_grid(
        &|w: f64| sys.freq_response(w)[(0, 0)],
        &grid,
    ))
}

/// Gain and phase margins of the SISO loop whose frequency response at `w` rad/s is `l(w)`
/// (`L(j w)`, or `L(e^{j w T})` for a discrete loop), with the crossovers bracketed on the
/// increasing frequency `grid` and refined by bisection as in [`margins`]. Samples where `l`
/// is not finite (a pole on the grid) bracket nothing.
pub fn margins_on_grid(l: &dyn Fn(f64) -> Complex<f64>, grid: &[f64]) -> Margins {
    let mut out = Margins {
        gain_margin: f64::INFINITY,
        phase_crossover: f64::NAN,
        phase_margin: f64::INFINITY,
        gain_crossover: f64::NAN,
    };
    let l0 = l(0.0);
    if l0.re.is_finite() && l0.re < 0.0 {
        out.gain_margin = 1.0 / l0.norm();
        out.phase_crossover = 0.0;
    }
    let im = |w: f64| l(w).im;
    let mag = |w: f64| l(w).norm() - 1.0;
    for pair in grid.windows(2) {
        let (w0, w1) = (pair[0], pair[1]);
        let (l0, l1) = (l(w0), l(w1));
        if !(l0.re.is_finite() && l1.re.is_finite()) {
            continue;
        }
        if (l0.im > 0.0) != (l1.im > 0.0) {
            let wc = bisect(&im, w0, w1);
            let lc = l(wc);
            if lc.re < 0.0 {
                let gm = 1.0 / lc.norm();
                if gm < out.gain_margin {
                    out.gain_margin = gm;
                    out.phase_crossover = wc;
                }
            }
        }
        if (l0.norm() > 1.0) != (l1.norm() > 1.0) {
            let wc = bisect(&mag, w0, w1);
            let mut pm = 180.0 + l(wc).arg().to_degrees();
            if pm > 180.0 {
                pm -= 360.0;
            }
            if pm.abs() < out.phase_margin.abs() {
                out.phase_margin = pm;
                out.gain_crossover = wc;
            }
        }
    }
    out
}
