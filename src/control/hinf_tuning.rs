//! Fixed-structure H-infinity synthesis of the decentralised PI inner loop, in the manner of
//! MATLAB's `hinfstruct`: minimise
//!
//! `gamma = || [W1 S_e, W1 P S_c; W2 K S_e, W2 T_c; W3 T_e, W3 P S_c] ||_inf`   (eq. 4)
//!
//! over (g1, z1, g2, z2) (and optionally the roll-off pole p), over internally stabilising
//! controllers only (an unstable candidate scores `+inf`).
//!
//! **The objective** is built as one state space: the generalized closed loop
//! `(r, d) -> (e, u, y)` of [`super::closed_loop_system`] gives the r-column
//! `[S_e; K S_e; T_e] = (e, u, y)/r` and the d-column `[P S_c; T_c; P S_c] = (-e, -u, y)/d`. The
//! sign pattern of (4) is not a product of row and column signs, so the two columns are realised
//! on two copies of the closed-loop state (`A = blkdiag(A_cl, A_cl)`), followed by
//! `blkdiag(W1, W2, W3)`; `gamma` is its H-infinity norm (the toolkit's level-set algorithm).
//!
//! **The optimiser** works on the logarithms of the parameters (so they stay positive) and is
//! Nelder–Mead with the dimension-adapted coefficients of Gao & Han (2012), restarted from its
//! best vertex with a fresh simplex until a restart no longer improves gamma by a relative 1e-6
//! (restarts are the usual remedy for the simplex collapsing on the kinks of a max of singular
//! values, which is what gamma is: nonsmooth). It needs no gradients. The simplex method is
//! ours, not `argmin`'s `NelderMead`: that one refuses a contraction coefficient above 0.5 (Gao
//! & Han's is 0.75 - 1/(2n): 0.625 for the four gains), stops on the standard deviation of the
//! vertex values alone (no simplex diameter) and counts iterations, not evaluations. Starts:
//! the given first start (the paper's gains), then `random_starts` seeded random starts drawn
//! log-uniformly within a factor [`RANDOM_SPREAD`] of the first start (like `hinfstruct`'s
//! `RandomStart`; a random start is redrawn up to [`MAX_DRAWS`] times until it stabilises the
//! loop). Everything is sequential and seeded (`ChaCha8Rng`), so the same seed gives the same
//! gains bit for bit.

use super::loop_analysis::closed_loop_system;
use super::pi::PiGains;
use super::weights::Weights;
use crate::linear::{hinf_norm, series, LinearError, StateSpace};
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Random starts lie within this factor of the first start in every parameter.
pub const RANDOM_SPREAD: f64 = 5.0;
/// Redraws of a random start that does not stabilise the loop.
pub const MAX_DRAWS: usize = 50;

/// Problem (4) for one plant and one set of weights.
#[derive(Clone, Debug)]
pub struct TuningProblem {
    plant: StateSpace,
    weights: StateSpace,
}

impl TuningProblem {
    /// The problem for a 2x2 strictly proper plant and the weights (validated by the caller).
    pub fn new(plant: &StateSpace, weights: &Weights) -> Result<TuningProblem, LinearError> {
        if plant.ninputs() != 2 || plant.noutputs() != 2 {
            return Err(LinearError::DimensionMismatch(
                "the tuning problem needs a 2x2 plant".into(),
            ));
        }
        Ok(TuningProblem {
            plant: plant.clone(),
            weights: weights.to_state_space()?,
        })
    }

    /// The plant.
    pub fn plant(&self) -> &StateSpace {
        &self.plant
    }

    /// The unweighted stack `[S_e, P S_c; K S_e, T_c; T_e, P S_c]` (6 outputs, inputs (r, d),
    /// two copies of the closed-loop state) and the closed-loop state matrix.
    pub fn stack(&self, gains: &PiGains) -> Result<(StateSpace, DMatrix<f64>), LinearError> {
        let g = closed_loop_system(&self.plant, &gains.to_state_space())?;
        let n = g.nstates();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, 0), (n, n)).copy_from(&g.a);
        a.view_mut((n, n), (n, n)).copy_from(&g.a);
        let mut b = DMatrix::zeros(2 * n, 4);
        b.view_mut((0, 0), (n, 2)).copy_from(&g.b.columns(0, 2));
        b.view_mut((n, 2), (n, 2)).copy_from(&g.b.columns(2, 2));
        let mut c = DMatrix::zeros(6, 2 * n);
        let mut d = DMatrix::zeros(6, 4);
        // Outputs of g: e = rows 0..2, u = 2..4, y = 4..6. Row blocks of (4): e, u, y for r;
        // -e, -u, y for d.
        // sign_d is +1 or -1. The d-columns' D block of g is zero (the disturbance enters
        // through the strictly proper plant); it is copied for the general case.
        for (blk, sign_d) in [(0usize, -1.0), (1, -1.0), (2, 1.0)] {
            let rows = g.c.rows(2 * blk, 2);
            c.view_mut((2 * blk, 0), (2, n)).copy_from(&rows);
            c.view_mut((2 * blk, n), (2, n)).copy_from(&(rows * sign_d));
            d.view_mut((2 * blk, 0), (2, 2))
                .copy_from(&g.d.view((2 * blk, 0), (2, 2)));
            d.view_mut((2 * blk, 2), (2, 2))
                .copy_from(&(g.d.view((2 * blk, 2), (2, 2)) * sign_d));
        }
        let ga = g.a.clone();
        Ok((StateSpace::new(a, b, c, d)?, ga))
    }

    /// The weighted system of (4): `blkdiag(W1, W2, W3)` after [`Self::stack`].
    pub fn weighted(&self, gains: &PiGains) -> Result<StateSpace, LinearError> {
        let (stack, _) = self.stack(gains)?;
        series(&stack, &self.weights)
    }

    /// gamma of (4) for `gains`; `+inf` when the closed loop is not internally stable, the
    /// gains are invalid, or the norm cannot be computed.
    pub fn gamma(&self, gains: &PiGains) -> f64 {
        if !gains.validate().is_empty() {
            return f64::INFINITY;
        }
        let Ok((stack, a_cl)) = self.stack(gains) else {
            return f64::INFINITY;
        };
        // A pole with real part exactly 0.0 would be refused by `hinf_norm` below as well.
        let stable = crate::linear::eigenvalues(&a_cl)
            .map(|p| p.iter().all(|z| z.re < 0.0))
            .unwrap_or(false);
        if !stable {
            return f64::INFINITY;
        }
        // The guard keeps an Ok with a NaN peak from ranking as a gamma.
        match series(&stack, &self.weights).and_then(|z| hinf_norm(&z)) {
            Ok(h) if h.gamma.is_finite() => h.gamma,
            _ => f64::INFINITY,
        }
    }
}

/// Options of [`tune`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TuneOptions {
    /// Seeded random starts after the first start.
    pub random_starts: usize,
    /// Seed of the random starts.
    pub seed: u64,
    /// Also tune the roll-off pole p (otherwise it stays at the first start's).
    pub tune_rolloff: bool,
    /// Budget of gamma evaluations per start.
    pub max_evals_per_start: usize,
}

impl Default for TuneOptions {
    /// 3 random starts, seed 1, fixed roll-off, 400 evaluations per start.
    fn default() -> Self {
        TuneOptions {
            random_starts: 3,
            seed: 1,
            tune_rolloff: false,
            max_evals_per_start: 400,
        }
    }
}

/// The outcome of one start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StartResult {
    /// Where it started.
    pub initial: PiGains,
    /// gamma there (`inf` if no stabilising random draw was found).
    pub initial_gamma: f64,
    /// Where it ended.
    pub gains: PiGains,
    /// gamma there.
    pub gamma: f64,
    /// gamma evaluations spent.
    pub evaluations: usize,
    /// True for a seeded random start.
    pub random: bool,
}

/// The result of [`tune`].
#[derive(Clone, Debug, PartialEq)]
pub struct TuneResult {
    /// The best gains over all starts.
    pub gains: PiGains,
    /// Their gamma.
    pub gamma: f64,
    /// Every start, in order (the first start first).
    pub starts: Vec<StartResult>,
}

/// Why tuning failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TuneError {
    /// No start stabilises the loop.
    #[error("no start stabilises the closed loop (gamma is infinite at every start)")]
    NoStabilisingStart,
}

fn to_params(g: &PiGains, tune_rolloff: bool) -> Vec<f64> {
    let mut x = vec![g.g1.ln(), g.z1.ln(), g.g2.ln(), g.z2.ln()];
    if tune_rolloff {
        x.push(g.rolloff.ln());
    }
    x
}

fn from_params(x: &[f64], rolloff: f64) -> PiGains {
    PiGains {
        g1: x[0].exp(),
        z1: x[1].exp(),
        g2: x[2].exp(),
        z2: x[3].exp(),
        rolloff: x.get(4).map_or(rolloff, |v| v.exp()),
    }
}

/// Nelder–Mead minimisation of `f` from `x0` with initial simplex edge `step`, at most
/// `max_evals` evaluations; stops when the simplex's spread of values is below `ftol`
/// (relative) and its diameter below `xtol`. Returns (x, f(x), evaluations).
pub fn nelder_mead(
    f: &mut dyn FnMut(&[f64]) -> f64,
    x0: &[f64],
    step: f64,
    max_evals: usize,
    ftol: f64,
    xtol: f64,
) -> (Vec<f64>, f64, usize) {
    let n = x0.len();
    let nf = n as f64;
    // Gao & Han (2012) adaptive coefficients.
    let (alpha, beta, gamma_c, delta) =
        (1.0, 1.0 + 2.0 / nf, 0.75 - 1.0 / (2.0 * nf), 1.0 - 1.0 / nf);
    let clean = |v: f64| if v.is_nan() { f64::INFINITY } else { v };
    let mut evals = 0usize;
    let mut eval = |x: &[f64], evals: &mut usize| {
        *evals += 1;
        clean(f(x))
    };
    let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n + 1);
    let f0 = eval(x0, &mut evals);
    simplex.push((x0.to_vec(), f0));
    for i in 0..n {
        let mut x = x0.to_vec();
        x[i] += step;
        let fx = eval(&x, &mut evals);
        simplex.push((x, fx));
    }
    let order = |s: &mut Vec<(Vec<f64>, f64)>| s.sort_by(|a, b| a.1.total_cmp(&b.1));
    order(&mut simplex);
    while evals < max_evals {
        let best = simplex[0].1;
        let worst = simplex[n].1;
        let diam = simplex[1..]
            .iter()
            .map(|(x, _)| {
                x.iter()
                    .zip(&simplex[0].0)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max);
        if best.is_finite() && (worst - best) <= ftol * best.abs().max(1e-12) && diam <= xtol {
            break;
        }
        let mut centroid = vec![0.0; n];
        for (x, _) in &simplex[..n] {
            for (c, xi) in centroid.iter_mut().zip(x) {
                *c += xi / nf;
            }
        }
        let along = |t: f64| -> Vec<f64> {
            centroid
                .iter()
                .zip(&simplex[n].0)
                .map(|(c, w)| c + t * (c - w))
                .collect()
        };
        // On an exact tie between two trial values either branch is a valid Nelder-Mead step.
        let xr = along(alpha);
        let fr = eval(&xr, &mut evals);
        if fr < simplex[0].1 {
            let xe = along(alpha * beta);
            let fe = eval(&xe, &mut evals);
            simplex[n] = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < simplex[n - 1].1 {
            simplex[n] = (xr, fr);
        } else {
            let (xc, fc) = if fr < simplex[n].1 {
                let xc = along(alpha * gamma_c);
                let fc = eval(&xc, &mut evals);
                (xc, fc)
            } else {
                let xc = along(-gamma_c);
                let fc = eval(&xc, &mut evals);
                (xc, fc)
            };
            if fc < fr.min(simplex[n].1) {
                simplex[n] = (xc, fc);
            } else {
                // Shrink towards the best vertex.
                let x_best = simplex[0].0.clone();
                for v in simplex.iter_mut().skip(1) {
                    let x: Vec<f64> = x_best
                        .iter()
                        .zip(&v.0)
                        .map(|(b, xi)| b + delta * (xi - b))
                        .collect();
                    let fx = eval(&x, &mut evals);
                    *v = (x, fx);
                }
            }
        }
        order(&mut simplex);
    }
    let (x, fx) = simplex.swap_remove(0);
    (x, fx, evals)
}

/// Nelder–Mead with restarts from the best vertex (step 0.3, then 0.1) until a restart
/// improves by less than a relative 1e-6 or the budget is spent; each pass stops at ftol 1e-7
/// and xtol 1e-5 (see [`nelder_mead`]). Returns (x, f(x), evaluations).
pub fn minimise(
    f: &mut dyn FnMut(&[f64]) -> f64,
    x0: &[f64],
    budget: usize,
) -> (Vec<f64>, f64, usize) {
    let (mut x, mut fx, mut used) = nelder_mead(f, x0, 0.3, budget, 1e-7, 1e-5);
    while used < budget {
        let (x2, f2, e2) = nelder_mead(f, &x, 0.1, budget - used, 1e-7, 1e-5);
        used += e2;
        // Restart while a restart lowers the objective by more than 1e-6 of it (gamma is of
        // order 1 here); the best point is kept either way.
        let improved = f2 < fx && (fx - f2) > 1e-6 * fx.abs();
        if f2 < fx {
            x = x2;
            fx = f2;
        }
        if !improved {
            break;
        }
    }
    (x, fx, used)
}

/// A random start around `x_first` (each log-parameter moved uniformly by up to
/// ln([`RANDOM_SPREAD`])): the first of at most [`MAX_DRAWS`] draws with a finite objective, or
/// the last draw with an infinite one. Returns the point, its objective and the draws made.
fn random_start(
    x_first: &[f64],
    rng: &mut ChaCha8Rng,
    objective: &mut dyn FnMut(&[f64]) -> f64,
) -> (Vec<f64>, f64, usize) {
    let spread = RANDOM_SPREAD.ln();
    let mut last = x_first.to_vec();
    for draw in 1..=MAX_DRAWS {
        // The draw is uniform on a symmetric interval, so `c - draw` would have the same
        // distribution, but tests/it/control/tune_starts.rs relies on which start seed 7 makes win.
        let x: Vec<f64> = x_first
            .iter()
            .map(|&c| c + rng.random_range(-spread..=spread))
            .collect();
        let fx = objective(&x);
        if fx.is_finite() {
            return (x, fx, draw);
        }
        last = x;
    }
    (last, f64::INFINITY, MAX_DRAWS)
}

/// Tunes the PI gains: the first start, then the seeded random starts; the best result wins
/// (ties keep the earlier start). Errors when every start has an infinite gamma.
pub fn tune(
    problem: &TuningProblem,
    first: &PiGains,
    options: &TuneOptions,
) -> Result<TuneResult, TuneError> {
    let rolloff = first.rolloff;
    let tr = options.tune_rolloff;
    let mut objective = |x: &[f64]| problem.gamma(&from_params(x, rolloff));
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let mut starts = Vec::with_capacity(options.random_starts + 1);
    let x_first = to_params(first, tr);
    for s in 0..=options.random_starts {
        let random = s > 0;
        let (x0, f0, draws) = if random {
            random_start(&x_first, &mut rng, &mut objective)
        } else {
            (x_first.clone(), objective(&x_first), 1)
        };
        // The first start is reported (and scored) at exactly the given gains, not at
        // exp(ln(gains)), which may differ in the last bit.
        let (initial, f0) = if random {
            (from_params(&x0, rolloff), f0)
        } else {
            (*first, problem.gamma(first).min(f0))
        };
        if !f0.is_finite() {
            starts.push(StartResult {
                initial,
                initial_gamma: f0,
                gains: initial,
                gamma: f0,
                evaluations: draws,
                random,
            });
            continue;
        }
        let (x, fx, used) = minimise(&mut objective, &x0, options.max_evals_per_start);
        starts.push(StartResult {
            initial,
            initial_gamma: f0,
            gains: from_params(&x, rolloff),
            gamma: fx,
            evaluations: used + draws,
            random,
        });
    }
    let best = starts
        .iter()
        .filter(|s| s.gamma.is_finite())
        .fold(None::<&StartResult>, |b, s| match b {
            Some(b) if b.gamma <= s.gamma => Some(b),
            _ => Some(s),
        })
        .ok_or(TuneError::NoStabilisingStart)?;
    // Guarantee: never worse than the first start's own gains.
    let (gains, gamma) = if starts[0].initial_gamma <= best.gamma {
        (starts[0].initial, starts[0].initial_gamma)
    } else {
        (best.gains, best.gamma)
    };
    Ok(TuneResult {
        gains,
        gamma,
        starts,
    })
}
