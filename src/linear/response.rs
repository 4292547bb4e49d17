//! Time responses: step response (exact ZOH sampling for continuous systems) and discrete
//! simulation (`lsim`, `initial`).

use nalgebra::{DMatrix, DVector};

use super::discretize::{c2d, C2dMethod};
use super::error::{LinearError, Result};
use super::linalg::check_finite_scalar;
use super::state_space::StateSpace;

/// Largest number of samples a response function will produce.
const MAX_SAMPLES: usize = 100_000_000;

/// Step responses of every input-output channel.
#[derive(Clone, Debug, PartialEq)]
pub struct StepResponse {
    /// Sample instants `t[k] = k * dt`, starting at 0.
    pub t: Vec<f64>,
    /// `y[output][input][k]`: output `output` at `t[k]` for a unit step applied at t = 0 on
    /// input `input` (all other inputs zero, zero initial state). `y[..][..][0] = D`.
    pub y: Vec<Vec<Vec<f64>>>,
}

/// Number of samples 0, dt, ..., up to and including `t_final` (with a 1e-9 relative slack so
/// that `t_final = N dt` includes the last sample despite rounding).
fn sample_count(t_final: f64, dt: f64) -> Result<usize> {
    check_finite_scalar(t_final, "final time")?;
    check_finite_scalar(dt, "sample time")?;
    if t_final < 0.0 || dt <= 0.0 {
        return Err(LinearError::InvalidArgument(format!(
            "need t_final >= 0 and dt > 0, got t_final = {t_final}, dt = {dt}"
        )));
    }
    let k = (t_final / dt * (1.0 + 1e-9)).floor();
    if k >= MAX_SAMPLES as f64 {
        return Err(LinearError::InvalidArgument(format!(
            "t_final / dt = {} samples is too many",
            t_final / dt
        )));
    }
    Ok(k as usize + 1)
}

/// Step response of every channel from t = 0 to `t_final`.
///
/// A continuous system is discretised exactly by zero-order hold at `dt_sample` (a step is
/// piecewise constant, so the samples equal the continuous response at `t = k dt_sample` up to
/// rounding). A discrete system is simulated with its own sample time and `dt_sample` is
/// ignored.
pub fn step_response(sys: &StateSpace, t_final: f64, dt_sample: f64) -> Result<StepResponse> {
    sys.validate()?;
    let (dsys, dt) = match sys.dt {
        Some(dt) => (sys.clone(), dt),
        None => {
            sample_count(t_final, dt_sample)?;
            (c2d(sys, dt_sample, C2dMethod::Zoh)?, dt_sample)
        }
    };
    let nk = sample_count(t_final, dt)?;
    let (p, m) = (sys.noutputs(), sys.ninputs());
    let mut y = vec![vec![Vec::with_capacity(nk); m]; p];
    // All inputs at once: column j of X is the state for a step on input j.
    let mut x = DMatrix::<f64>::zeros(sys.nstates(), m);
    let mut yk = DMatrix::<f64>::zeros(p, m);
    for _ in 0..nk {
        yk.copy_from(&dsys.d);
        yk.gemm(1.0, &dsys.c, &x, 1.0);
        for (i, row) in y.iter_mut().enumerate() {
            for (j, ch) in row.iter_mut().enumerate() {
                ch.push(yk[(i, j)]);
            }
        }
        x = &dsys.a * &x + &dsys.b;
    }
    let t = (0..nk).map(|k| k as f64 * dt).collect();
    Ok(StepResponse { t, y })
}

/// Step response of one channel (input `inp` to output `out`): `(t, y)`. See
/// [`step_response`].
pub fn step_response_siso(
    sys: &StateSpace,
    out: usize,
    inp: usize,
    t_final: f64,
    dt: f64,
) -> Result<(Vec<f64>, Vec<f64>)> {
    let sub = sys.subsystem(&[out], &[inp])?;
    let mut r = step_response(&sub, t_final, dt)?;
    let y = r.y.pop().and_then(|mut row| row.pop()).unwrap_or_default();
    Ok((r.t, y))
}

/// Result of a discrete-time simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct Simulation {
    /// Sample instants `t[k] = k * dt`.
    pub t: Vec<f64>,
    /// State `x[k]` at each instant (`x[0] = x0`).
    pub x: Vec<DVector<f64>>,
    /// Output `y[k] = C x[k] + D u[k]`.
    pub y: Vec<DVector<f64>>,
}

/// Simulates a discrete-time system `x[k+1] = A x[k] + B u[k]`, `y[k] = C x[k] + D u[k]` for
/// `k = 0 .. u.len()-1` from `x0`.
///
/// Errors: continuous system (discretise it first with [`c2d`] or use [`lsim_zoh`]), wrong
/// input or state length, non-finite data.
pub fn lsim(sys: &StateSpace, u: &[DVector<f64>], x0: &DVector<f64>) -> Result<Simulation> {
    sys.validate()?;
    let dt = sys.dt.ok_or_else(|| {
        LinearError::InvalidArgument("lsim needs a discrete-time system (use lsim_zoh)".into())
    })?;
    let (n, m) = (sys.nstates(), sys.ninputs());
    if x0.nrows() != n {
        return Err(LinearError::DimensionMismatch(format!(
            "x0 has {} entries, the system has {n} states",
            x0.nrows()
        )));
    }
    if let Some(k) = u.iter().position(|uk| uk.nrows() != m) {
        return Err(LinearError::DimensionMismatch(format!(
            "u[{k}] has {} entries, the system has {m} inputs",
            u[k].nrows()
        )));
    }
    if x0.iter().chain(u.iter().flat_map(|uk| uk.iter())).any(|v| !v.is_finite()) {
        return Err(LinearError::NonFinite("lsim input or initial state".into()));
    }
    let mut x = x0.clone();
    let mut xs = Vec::with_capacity(u.len());
    let mut ys = Vec::with_capacity(u.len());
    for uk in u {
        ys.push(&sys.c * &x + &sys.d * uk);
        let next = &sys.a * &x + &sys.b * uk;
        xs.push(std::mem::replace(&mut x, next));
    }
    let t = (0..u.len()).map(|k| k as f64 * dt).collect();
    Ok(Simulation { t, x: xs, y: ys })
}

/// Simulates a continuous-time system with the inputs held constant over each step of length
/// `dt` (exact ZOH discretisation, then [`lsim`]).
pub fn lsim_zoh(
    sys: &StateSpace,
    u: &[DVector<f64>],
    x0: &DVector<f64>,
    dt: f64,
) -> Result<Simulation> {
    let dsys = c2d(sys, dt, C2dMethod::Zoh)?;
    lsim(&dsys, u, x0)
}

/// Free response of a discrete-time system from `x0` over `n_steps` samples (zero input).
pub fn initial(sys: &StateSpace, x0: &DVector<f64>, n_steps: usize) -> Result<Simulation> {
    let u = vec![DVector::zeros(sys.ninputs()); n_steps];
    lsim(sys, &u, x0)
}

/// A step-response horizon from the slowest stable pole, in the spirit of python-control's
/// automatic time vector: `7 / min |Re p|` seconds over poles with `Re p < 0` (discrete poles
/// mapped by `s = ln(z) / dt`), clamped to `[1e-3, 1e6]`; 10 s when there is no such pole.
pub fn default_step_time(sys: &StateSpace) -> f64 {
    let mut slowest = f64::INFINITY;
    for p in sys.poles() {
        let s = match sys.dt {
            None => p,
            Some(dt) => {
                if p.norm() == 0.0 {
                    continue;
                }
                p.ln() / dt
            }
        };
        if s.re < 0.0 && s.re.is_finite() {
            slowest = slowest.min(-s.re);
        }
    }
    if slowest.is_finite() {
        (7.0 / slowest).clamp(1e-3, 1e6)
    } else {
        10.0
    }
}
