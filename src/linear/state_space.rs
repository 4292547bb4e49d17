//! Linear time-invariant systems in state-space form, continuous or discrete.

use nalgebra::{Complex, DMatrix};

use super::eigen::eigenvalues;
use super::error::{LinearError, Result};
use super::linalg::{check_finite, check_finite_scalar, solve, solve_complex, to_complex};

/// A linear time-invariant system `x' = A x + B u, y = C x + D u` (continuous, `dt = None`) or
/// `x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k]` (discrete with sample time `dt = Some(T)`).
///
/// Dimensions: `a` is n x n, `b` is n x m, `c` is p x n and `d` is p x m (n states, m inputs,
/// p outputs). A pure static gain has n = 0. Construct with [`StateSpace::new`] or
/// [`StateSpace::new_discrete`] so that dimensions and finiteness are checked; the fields are
/// public for convenience, and every consumer in this toolkit re-validates what it relies on.
#[derive(Clone, Debug, PartialEq)]
pub struct StateSpace {
    /// State matrix A (n x n).
    pub a: DMatrix<f64>,
    /// Input matrix B (n x m).
    pub b: DMatrix<f64>,
    /// Output matrix C (p x n).
    pub c: DMatrix<f64>,
    /// Feedthrough matrix D (p x m).
    pub d: DMatrix<f64>,
    /// `None` for a continuous-time system, `Some(T)` for a discrete-time system with sample
    /// time `T` seconds.
    pub dt: Option<f64>,
}

impl StateSpace {
    /// Creates a continuous-time system after checking dimensions and finiteness.
    pub fn new(a: DMatrix<f64>, b: DMatrix<f64>, c: DMatrix<f64>, d: DMatrix<f64>) -> Result<Self> {
        let sys = StateSpace {
            a,
            b,
            c,
            d,
            dt: None,
        };
        sys.validate()?;
        Ok(sys)
    }

    /// Creates a discrete-time system with sample time `dt` (> 0, finite) after checking
    /// dimensions and finiteness.
    pub fn new_discrete(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
        dt: f64,
    ) -> Result<Self> {
        let sys = StateSpace {
            a,
            b,
            c,
            d,
            dt: Some(dt),
        };
        sys.validate()?;
        Ok(sys)
    }

    /// A pure (continuous-time, stateless) gain `y = D u`.
    pub fn static_gain(d: DMatrix<f64>) -> Result<Self> {
        let (p, m) = d.shape();
        Self::new(
            DMatrix::zeros(0, 0),
            DMatrix::zeros(0, m),
            DMatrix::zeros(p, 0),
            d,
        )
    }

    /// Checks that the matrix dimensions fit together, all entries are finite and, for a
    /// discrete system, that the sample time is positive and finite.
    pub fn validate(&self) -> Result<()> {
        let n = self.a.nrows();
        if self.a.ncols() != n {
            return Err(LinearError::DimensionMismatch(format!(
                "A must be square, got {}x{}",
                n,
                self.a.ncols()
            )));
        }
        if self.b.nrows() != n {
            return Err(LinearError::DimensionMismatch(format!(
                "B must have {n} rows (the number of states), got {}",
                self.b.nrows()
            )));
        }
        if self.c.ncols() != n {
            return Err(LinearError::DimensionMismatch(format!(
                "C must have {n} columns (the number of states), got {}",
                self.c.ncols()
            )));
        }
        if self.d.nrows() != self.c.nrows() || self.d.ncols() != self.b.ncols() {
            return Err(LinearError::DimensionMismatch(format!(
                "D must be {}x{} (outputs x inputs), got {}x{}",
                self.c.nrows(),
                self.b.ncols(),
                self.d.nrows(),
                self.d.ncols()
            )));
        }
        check_finite(&self.a, "A")?;
        check_finite(&self.b, "B")?;
        check_finite(&self.c, "C")?;
        check_finite(&self.d, "D")?;
        if let Some(dt) = self.dt {
            check_finite_scalar(dt, "sample time")?;
            if dt <= 0.0 {
                return Err(LinearError::InvalidArgument(format!(
                    "sample time must be positive, got {dt}"
                )));
            }
        }
        Ok(())
    }

    /// Number of states n.
    pub fn nstates(&self) -> usize {
        self.a.nrows()
    }

    /// Number of inputs m.
    pub fn ninputs(&self) -> usize {
        self.b.ncols()
    }

    /// Number of outputs p.
    pub fn noutputs(&self) -> usize {
        self.c.nrows()
    }

    /// `true` for a discrete-time system.
    pub fn is_discrete(&self) -> bool {
        self.dt.is_some()
    }

    /// `true` for a single-input single-output system.
    pub fn is_siso(&self) -> bool {
        self.ninputs() == 1 && self.noutputs() == 1
    }

    /// Poles (eigenvalues of A), sorted by real part then imaginary part.
    ///
    /// If the eigenvalue iteration fails (non-finite A, or no convergence, both practically
    /// unreachable for a validated system), every entry is NaN, so [`Self::is_stable`] then
    /// answers `false`. Use [`Self::try_poles`] to get the error instead.
    pub fn poles(&self) -> Vec<Complex<f64>> {
        self.try_poles()
            .unwrap_or_else(|_| vec![Complex::new(f64::NAN, f64::NAN); self.nstates()])
    }

    /// Poles (eigenvalues of A) sorted by real part then imaginary part, or the error of the
    /// eigenvalue solver.
    pub fn try_poles(&self) -> Result<Vec<Complex<f64>>> {
        eigenvalues(&self.a)
    }

    /// Asymptotic stability: continuous, every pole has Re < 0; discrete, every pole has
    /// |z| < 1. A system without states is stable.
    pub fn is_stable(&self) -> bool {
        let poles = self.poles();
        if self.is_discrete() {
            poles.iter().all(|p| p.norm() < 1.0)
        } else {
            poles.iter().all(|p| p.re < 0.0)
        }
    }

    /// Steady-state gain: continuous `D - C A^-1 B`, discrete `D + C (I - A)^-1 B`.
    ///
    /// Returns [`LinearError::Singular`] when the system has a pole at s = 0 (z = 1).
    pub fn dc_gain(&self) -> Result<DMatrix<f64>> {
        let n = self.nstates();
        if n == 0 {
            return Ok(self.d.clone());
        }
        if self.is_discrete() {
            let ima = DMatrix::identity(n, n) - &self.a;
            let x = solve(&ima, &self.b, "I - A in the discrete DC gain (pole at z = 1)")?;
            Ok(&self.d + &self.c * x)
        } else {
            let x = solve(&self.a, &self.b, "A in the DC gain (pole at s = 0)")?;
            Ok(&self.d - &self.c * x)
        }
    }

    /// Transfer matrix `C (sI - A)^-1 B + D` at an arbitrary complex point `s` (or `z` for a
    /// discrete system). At a pole every entry is `NaN + NaN i`.
    pub fn eval(&self, s: Complex<f64>) -> DMatrix<Complex<f64>> {
        let n = self.nstates();
        let dc = to_complex(&self.d);
        if n == 0 {
            return dc;
        }
        let mut m = to_complex(&self.a).map(|v| -v);
        for i in 0..n {
            m[(i, i)] += s;
        }
        match solve_complex(m, &to_complex(&self.b)) {
            Some(x) => to_complex(&self.c) * x + dc,
            None => DMatrix::from_element(
                self.noutputs(),
                self.ninputs(),
                Complex::new(f64::NAN, f64::NAN),
            ),
        }
    }

    /// Frequency response at angular frequency `w` (rad/s): `G(j w)` for a continuous system,
    /// `G(e^{j w dt})` for a discrete one. Entries are NaN if `w` hits a pole.
    pub fn freq_response(&self, w: f64) -> DMatrix<Complex<f64>> {
        let s = match self.dt {
            None => Complex::new(0.0, w),
            Some(dt) => Complex::from_polar(1.0, w * dt),
        };
        self.eval(s)
    }

    /// The subsystem from the listed inputs to the listed outputs (same states).
    ///
    /// Returns [`LinearError::InvalidArgument`] if an index is out of range.
    pub fn subsystem(&self, outputs: &[usize], inputs: &[usize]) -> Result<StateSpace> {
        if let Some(&o) = outputs.iter().find(|&&o| o >= self.noutputs()) {
            return Err(LinearError::InvalidArgument(format!(
                "output index {o} out of range (system has {} outputs)",
                self.noutputs()
            )));
        }
        if let Some(&i) = inputs.iter().find(|&&i| i >= self.ninputs()) {
            return Err(LinearError::InvalidArgument(format!(
                "input index {i} out of range (system has {} inputs)",
                self.ninputs()
            )));
        }
        let n = self.nstates();
        let b = DMatrix::from_fn(n, inputs.len(), |r, k| self.b[(r, inputs[k])]);
        let c = DMatrix::from_fn(outputs.len(), n, |k, col| self.c[(outputs[k], col)]);
        let d = DMatrix::from_fn(outputs.len(), inputs.len(), |r, k| {
            self.d[(outputs[r], inputs[k])]
        });
        Ok(StateSpace {
            a: self.a.clone(),
            b,
            c,
            d,
            dt: self.dt,
        })
    }
}
