//! Characteristic loci of a square loop transfer matrix L (1x1 or 2x2) and the delay margin
//! they give: the smallest common delay `tau` in every loop channel that destabilises the
//! closed loop `(I + L)^-1`.
//!
//! A common delay `e^{-s tau} I` multiplies every eigenvalue `lambda_k(j w)` of `L(j w)` by
//! `e^{-j w tau}`: it turns each locus clockwise by `w tau` and leaves its modulus alone. By the
//! generalised Nyquist criterion a stable loop first becomes unstable when a locus passes
//! through -1, which can only happen at a frequency `w_c` where `|lambda_k| = 1`, after a turn
//! of `phi = arg(lambda_k(j w_c)) + pi` (taken in [0, 2 pi)). So
//! `tau = min over the unit crossings of phi / w_c`.
//!
//! Discrete loops are evaluated at `z = e^{j w T}` for `0 < w <= pi / T`; the delay is then a
//! time (seconds) as well, and a delay of `n` samples is `tau = n T`.

use nalgebra::{Complex, DMatrix};

use super::bandwidth::{search_range, MAX_DECADES};
use super::error::{LinearError, Result};
use super::frequency::logspace;
use super::interconnect::feedback;
use super::margins::{bisect, margins_on_grid, Margins};
use super::state_space::StateSpace;

type C64 = Complex<f64>;

/// Grid density of the crossing search, points per decade (four times [`super::margins`]'s).
pub const LOCI_POINTS_PER_DECADE: usize = 400;

/// Eigenvalues of the complex 2x2 matrix `[[a, b], [c, d]]` in closed form:
/// `(a + d)/2 +- sqrt(((a - d)/2)^2 + b c)` (the form without `tr^2/4 - det`, which cancels
/// when the two are close).
pub fn eigenvalues_2x2(m: [[C64; 2]; 2]) -> [C64; 2] {
    let [[a, b], [c, d]] = m;
    let mean = (a + d) * 0.5;
    let half = (a - d) * 0.5;
    let root = (half * half + b * c).sqrt();
    [mean + root, mean - root]
}

/// The characteristic loci (eigenvalues) of a 1x1 or 2x2 complex matrix; an error for any
/// other shape.
pub fn loci_of(m: &DMatrix<C64>) -> Result<Vec<C64>> {
    match m.shape() {
        (1, 1) => Ok(vec![m[(0, 0)]]),
        (2, 2) => Ok(eigenvalues_2x2([[m[(0, 0)], m[(0, 1)]], [m[(1, 0)], m[(1, 1)]]]).to_vec()),
        (p, q) => Err(LinearError::DimensionMismatch(format!(
            "characteristic loci need a 1x1 or 2x2 loop, got {p}x{q}"
        ))),
    }
}

/// One frequency where a characteristic locus has unit modulus.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocusCrossing {
    /// The crossing frequency w_c, rad/s.
    pub omega: f64,
    /// The locus there (modulus 1 up to the bisection tolerance).
    pub lambda: C64,
    /// The phase margin of this crossing: the clockwise turn `arg(lambda) + pi` in [0, 2 pi)
    /// that puts it on -1, rad.
    pub phase_margin: f64,
    /// The delay that makes that turn, `phase_margin / omega`, s.
    pub delay: f64,
}

impl LocusCrossing {
    /// The crossing of locus value `lambda` at `omega` rad/s.
    pub fn new(omega: f64, lambda: C64) -> LocusCrossing {
        let phase_margin = (lambda.arg() + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU);
        LocusCrossing {
            omega,
            lambda,
            phase_margin,
            delay: phase_margin / omega,
        }
    }
}

/// Every unit crossing of the loci `loci(w)` on the increasing frequency `grid`.
///
/// The eigenvalues are not tracked by branch: at each frequency their moduli are sorted, and
/// the k-th smallest modulus is a continuous function of `w` even where two loci swap order.
/// A sign change of (k-th modulus - 1) between two grid points brackets a crossing, which
/// bisection refines; the locus reported there is the one whose modulus is that k-th one.
/// Intervals with a non-finite sample (a pole on the grid) bracket nothing.
pub fn unit_crossings(loci: &dyn Fn(f64) -> Vec<C64>, grid: &[f64]) -> Vec<LocusCrossing> {
    let sorted = |w: f64| -> Vec<(f64, C64)> {
        let mut v: Vec<(f64, C64)> = loci(w).into_iter().map(|l| (l.norm(), l)).collect();
        v.sort_by(|x, y| x.0.total_cmp(&y.0));
        v
    };
    let mut out = Vec::new();
    let mut prev: Option<(f64, Vec<(f64, C64)>)> = None;
    for &w in grid {
        let here = sorted(w);
        let finite = here.iter().all(|(m, _)| m.is_finite());
        if let (Some((w0, before)), true) = (&prev, finite) {
            for k in 0..here.len().min(before.len()) {
                if (before[k].0 > 1.0) != (here[k].0 > 1.0) {
                    let f = |x: f64| sorted(x).get(k).map_or(f64::NAN, |p| p.0) - 1.0;
                    let wc = bisect(&f, *w0, w);
                    if let Some(&(_, lambda)) = sorted(wc).get(k) {
                        out.push(LocusCrossing::new(wc, lambda));
                    }
                }
            }
        }
        prev = if finite { Some((w, here)) } else { None };
    }
    out
}

/// The log grid of the crossing search for loop `l`: two decades beyond its poles (as
/// [`super::margins`]) at [`LOCI_POINTS_PER_DECADE`], ending at the Nyquist frequency `pi / T`
/// for a discrete loop.
pub fn loci_grid(l: &StateSpace) -> Result<Vec<f64>> {
    let (lo, hi) = search_range(l);
    if !(lo.is_finite() && hi.is_finite()) || hi - lo > MAX_DECADES {
        return Err(LinearError::InvalidArgument(format!(
            "the poles span 10^{lo}..10^{hi} rad/s, more than {MAX_DECADES} decades"
        )));
    }
    let npts = ((hi - lo) * LOCI_POINTS_PER_DECADE as f64).ceil() as usize + 1;
    let mut grid = logspace(lo, hi, npts);
    if let (Some(dt), Some(last)) = (l.dt, grid.last_mut()) {
        *last = last.min(std::f64::consts::PI / dt);
    }
    Ok(grid)
}

/// The delay margin of a loop and the crossings it comes from.
#[derive(Clone, Debug, PartialEq)]
pub struct DelayMargin {
    /// Whether the closed loop `(I + L)^-1` (of `L`'s realisation, every state included) is
    /// stable without delay. If not, there is no margin: `critical` is `None`.
    pub stable: bool,
    /// Every unit crossing of the loci on the search grid, by frequency.
    pub crossings: Vec<LocusCrossing>,
    /// The crossing with the smallest delay; `None` when the loop is unstable or no locus
    /// crosses unit modulus (then no common delay destabilises it: the margin is infinite).
    pub critical: Option<LocusCrossing>,
}

impl DelayMargin {
    /// The delay margin, s: `Some(tau)` for a stable loop with a crossing, `None` otherwise
    /// (see [`DelayMargin::stable`] for which).
    pub fn delay(&self) -> Option<f64> {
        self.critical.map(|c| c.delay)
    }
}

/// Checks that `l` is a valid square 1x1 or 2x2 loop.
fn check_loop(l: &StateSpace) -> Result<()> {
    l.validate()?;
    let (p, m) = (l.noutputs(), l.ninputs());
    if p != m || !(1..=2).contains(&m) {
        return Err(LinearError::DimensionMismatch(format!(
            "a loop for the characteristic loci must be 1x1 or 2x2, got {p}x{m}"
        )));
    }
    Ok(())
}

/// Whether the unity negative-feedback loop around `l` is stable.
fn closed_loop_stable(l: &StateSpace) -> Result<bool> {
    let m = l.ninputs();
    let eye = StateSpace::static_gain(DMatrix::identity(m, m))?;
    Ok(feedback(l, &eye, -1.0)?.is_stable())
}

/// The delay margin of the loop `l` (1x1 or 2x2, continuous or discrete, closed with unity
/// negative feedback): the loci's unit crossings on [`loci_grid`] and the smallest
/// `phase_margin / omega` among them (see the module documentation).
///
/// A continuous loop must have `|eig(D)| < 1` (strictly proper loops have D = 0): otherwise
/// a locus ends at or outside the unit circle as `w -> inf`, where any delay spins it round -1
/// without bound, and no finite crossing list describes the margin.
///
/// Errors: a non-square or larger loop, an invalid system, an algebraic loop (`I + D`
/// singular), a continuous loop with `|eig(D)| >= 1`, or poles spread over more than 64
/// decades.
pub fn delay_margin(l: &StateSpace) -> Result<DelayMargin> {
    check_loop(l)?;
    if l.dt.is_none() {
        let d = l.d.map(|v| C64::new(v, 0.0));
        if let Some(big) = loci_of(&d)?.iter().find(|e| e.norm() >= 1.0) {
            return Err(LinearError::InvalidArgument(format!(
                "a continuous loop whose feedthrough has an eigenvalue of modulus {} >= 1 \
                 has no finite delay margin",
                big.norm()
            )));
        }
    }
    let stable = closed_loop_stable(l)?;
    let grid = loci_grid(l)?;
    let loci = |w: f64| loci_of(&l.freq_response(w)).unwrap_or_default();
    let crossings = unit_crossings(&loci, &grid);
    let critical = if stable {
        crossings
            .iter()
            .copied()
            .min_by(|a, b| a.delay.total_cmp(&b.delay))
    } else {
        None
    };
    Ok(DelayMargin {
        stable,
        crossings,
        critical,
    })
}

/// The loop-at-a-time margins of a 2x2 loop `l` (1x1: its own margins): channel k broken
/// with the other channel closed, whose SISO loop is
/// `l_k = L_kk - L_kj L_jk / (1 + L_jj)` (j the other channel), with [`margins_on_grid`] on
/// [`loci_grid`].
///
/// Errors: as [`delay_margin`].
pub fn loop_at_a_time_margins(l: &StateSpace) -> Result<Vec<Margins>> {
    check_loop(l)?;
    let grid = loci_grid(l)?;
    let m = l.ninputs();
    Ok((0..m)
        .map(|k| {
            let lk = |w: f64| {
                let g = l.freq_response(w);
                if m == 1 {
                    return g[(0, 0)];
                }
                let j = 1 - k;
                g[(k, k)] - g[(k, j)] * g[(j, k)] / (C64::new(1.0, 0.0) + g[(j, j)])
            };
            margins_on_grid(&lk, &grid)
        })
        .collect())
}
