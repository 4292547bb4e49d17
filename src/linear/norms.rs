//! H-infinity and L-infinity norms by the Hamiltonian level-set iteration.
//!
//! Continuous time: the Bruinsma–Steinbuch (1990) two-step algorithm, a quadratically
//! convergent refinement of Boyd–Balakrishnan (1990). For `gamma > sigma_max(D)` the
//! Hamiltonian
//!
//! ```text
//! H(gamma) = [ A + B R^-1 D^T C          B R^-1 B^T             ]
//!            [ -C^T (I + D R^-1 D^T) C   -(A + B R^-1 D^T C)^T  ],   R = gamma^2 I - D^T D,
//! ```
//!
//! has `j w` as an eigenvalue exactly when `gamma` is a singular value of `G(j w)` (A with no
//! imaginary-axis eigenvalue). Starting from a lower bound `gamma_lb` (the gain at DC, at
//! infinity and at frequencies derived from the poles), each step tests
//! `gamma = (1 + 2 tol) gamma_lb`: with no imaginary eigenvalue the norm lies in
//! `[gamma_lb, gamma]` and we stop; otherwise the midpoints of consecutive crossing
//! frequencies are evaluated and the largest gain becomes the new `gamma_lb`.
//!
//! Discrete time: the system is mapped to continuous time by the bilinear transform
//! `z = (1 + s T/2) / (1 - s T/2)`, which maps the unit circle onto the imaginary axis
//! (`w_c = (2/T) tan(w_d T/2)`), so the peak gain is unchanged; the peak frequency is mapped
//! back by `w_d = (2/T) atan(w_c T/2)` (infinity maps to the Nyquist frequency `pi/T`).

use nalgebra::{Complex, DMatrix};

use super::eigen::EigenWorkspace;
use super::error::{LinearError, Result};
use super::freq_eval::FreqEvaluator;
use super::linalg::{sigma_max_real, solve};
use super::state_space::StateSpace;

/// Relative gap of the level-set test: the returned `gamma` is within a factor `1 + 2 TOL` of
/// the true peak gain.
const TOL: f64 = 1e-10;
/// Maximum number of level-set iterations (the method converges quadratically; 5-10 is
/// typical).
const MAX_ITER: usize = 60;

/// Peak gain of a system over frequency.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HinfNorm {
    /// Peak gain: `sup_w sigma_max(G(j w))` (continuous) or `sup_w sigma_max(G(e^{j w T}))`
    /// (discrete).
    pub gamma: f64,
    /// Frequency (rad/s) where the peak is attained: 0 at DC, `f64::INFINITY` when the peak is
    /// the feedthrough at infinite frequency of a continuous system (`pi/T`, the Nyquist
    /// frequency, for a discrete one).
    pub omega: f64,
}

/// H-infinity norm of a stable system (continuous or discrete).
///
/// Errors: [`LinearError::Unstable`] when a pole has `Re >= 0` (continuous) or `|z| >= 1`
/// (discrete), as the norm is then infinite; invalid systems; [`LinearError::NoConvergence`]
/// if the eigenvalue solver or the iteration fails.
pub fn hinf_norm(sys: &StateSpace) -> Result<HinfNorm> {
    peak_gain(sys, true)
}

/// L-infinity norm: the peak gain over the imaginary axis (or unit circle) regardless of
/// stability.
///
/// Errors: [`LinearError::PoleOnBoundary`] when a pole lies on the imaginary axis (unit
/// circle), where the gain is unbounded; otherwise as [`hinf_norm`].
pub fn linf_norm(sys: &StateSpace) -> Result<HinfNorm> {
    peak_gain(sys, false)
}

fn peak_gain(sys: &StateSpace, require_stable: bool) -> Result<HinfNorm> {
    sys.validate()?;
    let mut ws = EigenWorkspace::new();
    let mut poles = Vec::new();
    let a = &sys.a;
    ws.compute(a.nrows(), |i, j| a[(i, j)], &mut poles)?;
    match sys.dt {
        None => {
            for p in &poles {
                if require_stable && p.re >= 0.0 {
                    return Err(LinearError::Unstable(format!(
                        "pole {p} has a non-negative real part: the H-infinity norm is infinite"
                    )));
                }
                if p.re.abs() <= 1e-14 * p.norm().max(1.0) {
                    return Err(LinearError::PoleOnBoundary(format!(
                        "pole {p} is on the imaginary axis"
                    )));
                }
            }
            let (gamma, omega) = continuous_peak(&sys.a, &sys.b, &sys.c, &sys.d, &poles, &mut ws)?;
            Ok(HinfNorm { gamma, omega })
        }
        Some(dt) => {
            for p in &poles {
                if require_stable && p.norm() >= 1.0 {
                    return Err(LinearError::Unstable(format!(
                        "pole {p} is on or outside the unit circle: the H-infinity norm is \
                         infinite"
                    )));
                }
                if (p.norm() - 1.0).abs() <= 1e-14 {
                    return Err(LinearError::PoleOnBoundary(format!(
                        "pole {p} is on the unit circle"
                    )));
                }
            }
            let (ac, bc, cc, dc) = bilinear_to_continuous(sys, dt)?;
            let mut cpoles = Vec::new();
            ws.compute(ac.nrows(), |i, j| ac[(i, j)], &mut cpoles)?;
            let (gamma, wc) = continuous_peak(&ac, &bc, &cc, &dc, &cpoles, &mut ws)?;
            let omega = if wc.is_infinite() {
                std::f64::consts::PI / dt
            } else {
                2.0 / dt * (wc * dt / 2.0).atan()
            };
            Ok(HinfNorm { gamma, omega })
        }
    }
}

/// Continuous-time equivalent under `z = (1 + s T/2)/(1 - s T/2)`, i.e. `G_c(s) = G_d(z)`:
/// with `k = 2/T`, `A_c = k (A + I)^-1 (A - I)`, `B_c = k (A + I)^-1 B`,
/// `C_c = 2 C (A + I)^-1`, `D_c = D - C (A + I)^-1 B`.
type Abcd = (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>);
fn bilinear_to_continuous(sys: &StateSpace, dt: f64) -> Result<Abcd> {
    let n = sys.nstates();
    let k = 2.0 / dt;
    let eye = DMatrix::<f64>::identity(n, n);
    let apl = &sys.a + &eye;
    let what = "A + I in the bilinear map (pole at z = -1)";
    let x = solve(&apl, &(&sys.a - &eye), what)?;
    let y = solve(&apl, &sys.b, what)?;
    let ct = solve(&apl.transpose(), &sys.c.transpose(), what)?.transpose();
    let ac = x * k;
    let bc = &y * k;
    let cc = &ct * 2.0;
    let dc = &sys.d - &sys.c * &y;
    Ok((ac, bc, cc, dc))
}

/// Brent's method (golden section with parabolic steps) for a local maximum of the gain on
/// `[lo, hi]` (in log-frequency when `lo > 0`), updating `best` / `w_best` with every
/// evaluation that improves on them. Any evaluated value is a valid lower bound of the norm,
/// so the result is safe even when the gain is not unimodal on the interval.
fn polish_max(ev: &mut FreqEvaluator, lo: f64, hi: f64, best: &mut f64, w_best: &mut f64) {
    if !(lo.is_finite() && hi.is_finite() && hi > lo && lo >= 0.0) {
        return;
    }
    let log = lo > 0.0;
    let (mut a, mut b) = if log { (lo.ln(), hi.ln()) } else { (lo, hi) };
    // Absolute tolerance on the search variable: 1e-7 in ln(w) is a 1e-7 relative frequency
    // error, i.e. ~1e-14 relative in the gain at a smooth peak.
    let tol_abs = if log { 1e-7 } else { 1e-7 * hi };
    // Minimise f = -gain.
    let mut f = |x: f64, best: &mut f64, w_best: &mut f64| -> f64 {
        let w = if log { x.exp() } else { x };
        let g = ev.gain(w);
        if g > *best {
            *best = g;
            *w_best = w;
        }
        if g.is_finite() {
            -g
        } else {
            f64::NEG_INFINITY
        }
    };
    const CGOLD: f64 = 0.381_966_011_250_105_1;
    let mut x = a + CGOLD * (b - a);
    let (mut w, mut v) = (x, x);
    let mut fx = f(x, best, w_best);
    let (mut fw, mut fv) = (fx, fx);
    let (mut d, mut e): (f64, f64) = (0.0, 0.0);
    for _ in 0..100 {
        let xm = 0.5 * (a + b);
        let tol1 = 1e-10 * x.abs() + tol_abs;
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            // Parabolic fit through x, w, v.
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            let etemp = e;
            if p.abs() < (0.5 * q * etemp).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = if xm >= x { tol1 } else { -tol1 };
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { a - x } else { b - x };
            d = CGOLD * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = f(u, best, w_best);
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            v = w;
            fv = fw;
            w = x;
            fw = fx;
            x = u;
            fx = fu;
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                v = w;
                fv = fw;
                w = u;
                fw = fu;
            } else if fu <= fv || v == x || v == w {
                v = u;
                fv = fu;
            }
        }
    }
}

/// Bruinsma–Steinbuch iteration for a continuous system whose poles are off the imaginary
/// axis. Returns `(gamma, omega)`.
fn continuous_peak(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    c: &DMatrix<f64>,
    d: &DMatrix<f64>,
    poles: &[Complex<f64>],
    ws: &mut EigenWorkspace,
) -> Result<(f64, f64)> {
    let n = a.nrows();
    let (p, m) = (c.nrows(), b.ncols());
    let gain_inf = sigma_max_real(d);
    let mut ev = FreqEvaluator::new(a, b, c, d);
    if n == 0 || p == 0 || m == 0 {
        return Ok((gain_inf, 0.0));
    }

    // Initial lower bound: DC, pole-derived frequencies, then infinity.
    let mut lb = ev.gain(0.0);
    let mut w_lb = 0.0;
    let mut try_w = |w: f64, lb: &mut f64, w_lb: &mut f64| {
        if w.is_finite() && w > 0.0 {
            let g = ev.gain(w);
            if g > *lb {
                *lb = g;
                *w_lb = w;
            }
        }
    };
    for pole in poles {
        if pole.im > 0.0 {
            try_w(pole.im, &mut lb, &mut w_lb);
            try_w(pole.norm(), &mut lb, &mut w_lb);
        } else if pole.im == 0.0 {
            try_w(pole.norm(), &mut lb, &mut w_lb);
        }
    }
    if gain_inf > lb {
        lb = gain_inf;
        w_lb = f64::INFINITY;
    }
    if !lb.is_finite() {
        return Err(LinearError::PoleOnBoundary(
            "the gain is unbounded on the imaginary axis".into(),
        ));
    }
    if lb == 0.0 {
        return Ok((0.0, 0.0));
    }
    // Polish the best candidate locally: the Hamiltonian test is far more expensive than a
    // gain evaluation, and a near-exact lower bound usually leaves a single (certifying)
    // Hamiltonian eigenvalue problem.
    if w_lb.is_finite() && w_lb > 0.0 {
        let w0 = w_lb;
        polish_max(&mut ev, w0 / 3.0, w0 * 3.0, &mut lb, &mut w_lb);
    }

    let dt = d.transpose();
    let mut eigs: Vec<Complex<f64>> = Vec::with_capacity(2 * n);
    let mut freqs: Vec<f64> = Vec::with_capacity(2 * n + 1);
    let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
    for _ in 0..MAX_ITER {
        let gamma = (1.0 + 2.0 * TOL) * lb;
        // R = gamma^2 I - D^T D (positive definite since gamma > sigma_max(D)).
        let r = DMatrix::<f64>::identity(m, m) * (gamma * gamma) - &dt * d;
        let rinv = match r.cholesky() {
            Some(ch) => ch.inverse(),
            None => {
                return Err(LinearError::NoConvergence(
                    "gamma^2 I - D^T D is not positive definite in the norm iteration".into(),
                ))
            }
        };
        let brinv = b * &rinv;
        let h11 = a + &brinv * &dt * c;
        let h12 = &brinv * b.transpose();
        let q = DMatrix::<f64>::identity(p, p) + d * &rinv * &dt;
        let h21 = -(c.transpose() * q * c);
        h.view_mut((0, 0), (n, n)).copy_from(&h11);
        h.view_mut((0, n), (n, n)).copy_from(&h12);
        h.view_mut((n, 0), (n, n)).copy_from(&h21);
        h.view_mut((n, n), (n, n)).copy_from(&(-h11.transpose()));
        ws.compute(2 * n, |i, j| h[(i, j)], &mut eigs)?;

        let scale = eigs.iter().map(|e| e.norm()).fold(0.0, f64::max);
        freqs.clear();
        freqs.push(0.0);
        for e in &eigs {
            if e.im >= 0.0 && e.re.abs() <= 1e-6 * e.norm().max(1e-3 * scale) {
                freqs.push(e.im);
            }
        }
        if freqs.len() == 1 {
            return Ok((lb, w_lb));
        }
        freqs.sort_by(f64::total_cmp);
        let mut best = lb;
        let mut w_best = w_lb;
        for pair in freqs.windows(2) {
            let wm = 0.5 * (pair[0] + pair[1]);
            let g = ev.gain(wm);
            if g > best {
                best = g;
                w_best = wm;
            }
            if g > gamma {
                // The gain exceeds gamma on the whole interval between the two crossings, so
                // a peak lies inside it: polish it.
                polish_max(&mut ev, pair[0], pair[1], &mut best, &mut w_best);
            }
        }
        if best <= gamma {
            // No midpoint rose above the test level: the crossings were spurious (eigenvalues
            // near, not on, the axis) and the peak lies in [lb, gamma].
            if best > lb {
                return Ok((best, w_best));
            }
            return Ok((lb, w_lb));
        }
        lb = best;
        w_lb = w_best;
    }
    Err(LinearError::NoConvergence(
        "H-infinity level-set iteration did not converge".into(),
    ))
}
