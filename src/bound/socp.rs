//! A small builder for the second-order cone programs of this module, solved with Clarabel.
//!
//! Clarabel solves min 1/2 x'Px + q'x subject to Ax + s = b, s in K, with K a product of cones
//! listed in the order of the rows. The builder collects rows block by block (each block one
//! cone: equalities, non-negative rows, or one second-order cone ||s_1..|| <= s_0), so the cone
//! list always matches the rows. A row is written as the affine expression s = b - A x that must
//! lie in its cone.

use super::BoundError;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SecondOrderConeT,
    SolverStatus, SupportedConeT, ZeroConeT,
};

/// Clarabel's gap and feasibility tolerances for every program here (its default, 1e-8).
pub const TOLERANCE: f64 = 1e-8;

/// An affine expression b + sum_k coef_k x_k in the program's variables.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Affine {
    /// The constant b.
    pub constant: f64,
    /// (variable index, coefficient) pairs; repeated indices add up.
    pub terms: Vec<(usize, f64)>,
}

impl Affine {
    /// The constant `c`.
    pub fn constant(c: f64) -> Affine {
        Affine {
            constant: c,
            terms: Vec::new(),
        }
    }

    /// coef x_var.
    pub fn var(var: usize, coef: f64) -> Affine {
        Affine {
            constant: 0.0,
            terms: vec![(var, coef)],
        }
    }

    /// This expression plus coef x_var.
    #[must_use]
    pub fn plus(mut self, var: usize, coef: f64) -> Affine {
        self.terms.push((var, coef));
        self
    }

    /// This expression plus the constant `c`.
    #[must_use]
    pub fn plus_constant(mut self, c: f64) -> Affine {
        self.constant += c;
        self
    }
}

/// An SOCP under construction: variables, a linear objective, an optional quadratic one, and
/// cone blocks of rows.
#[derive(Clone, Debug, Default)]
pub struct Socp {
    n: usize,
    q: Vec<f64>,
    p: Vec<(usize, usize, f64)>,
    rows: usize,
    a: Vec<(usize, usize, f64)>,
    b: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
}

/// A solved program: the primal point and both objective values.
#[derive(Clone, Debug, PartialEq)]
pub struct SocpSolution {
    /// The primal solution x.
    pub x: Vec<f64>,
    /// The primal objective.
    pub primal: f64,
    /// The dual objective (a lower bound on the optimum up to the dual residual).
    pub dual: f64,
    /// Interior-point iterations.
    pub iterations: u32,
}

impl Socp {
    /// A program over `n` variables with zero objective and no rows.
    pub fn new(n: usize) -> Socp {
        Socp {
            n,
            q: vec![0.0; n],
            ..Socp::default()
        }
    }

    /// Number of variables.
    pub fn variables(&self) -> usize {
        self.n
    }

    /// Adds `coef` x_var to the linear objective.
    pub fn linear_cost(&mut self, var: usize, coef: f64) {
        self.q[var] += coef;
    }

    /// Adds `value` to the quadratic form's entry (`i`, `j`) and (`j`, `i`) of P (the objective
    /// is 1/2 x'Px, so a call with i == j adds value/2 x_i^2).
    pub fn quadratic_cost(&mut self, i: usize, j: usize, value: f64) {
        self.p.push((i.min(j), i.max(j), value));
    }

    fn push_rows(&mut self, exprs: &[Affine]) {
        for e in exprs {
            self.b.push(e.constant);
            for &(k, c) in &e.terms {
                // s = b - A x, so the expression's coefficient c enters A as -c.
                self.a.push((self.rows, k, -c));
            }
            self.rows += 1;
        }
    }

    /// Every expression equal to zero.
    pub fn zero(&mut self, exprs: &[Affine]) {
        if exprs.is_empty() {
            return;
        }
        self.push_rows(exprs);
        self.cones.push(ZeroConeT(exprs.len()));
    }

    /// Every expression non-negative.
    pub fn nonnegative(&mut self, exprs: &[Affine]) {
        if exprs.is_empty() {
            return;
        }
        self.push_rows(exprs);
        self.cones.push(NonnegativeConeT(exprs.len()));
    }

    /// ||(exprs[1], exprs[2], ...)|| <= exprs[0].
    pub fn second_order(&mut self, exprs: &[Affine]) {
        self.push_rows(exprs);
        self.cones.push(SecondOrderConeT(exprs.len()));
    }

    /// Solves with Clarabel (quiet, [`TOLERANCE`]); any status but solved (or solved to
    /// Clarabel's reduced accuracy) is an error naming `what`.
    pub fn solve(&self, what: &'static str) -> Result<SocpSolution, BoundError> {
        let (pi, pj, pv) = unzip3(&self.p);
        let p = CscMatrix::new_from_triplets(self.n, self.n, pi, pj, pv);
        let (ai, aj, av) = unzip3(&self.a);
        let a = CscMatrix::new_from_triplets(self.rows, self.n, ai, aj, av);
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .tol_gap_abs(TOLERANCE)
            .tol_gap_rel(TOLERANCE)
            .tol_feas(TOLERANCE)
            .max_iter(200)
            .build()
            .expect("every field is set to a valid value");
        let mut solver = DefaultSolver::new(&p, &self.q, &a, &self.b, &self.cones, settings)
            .map_err(|e| BoundError::Solver {
                what,
                status: format!("{e:?}"),
            })?;
        solver.solve();
        let sol = &solver.solution;
        match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(SocpSolution {
                x: sol.x.clone(),
                primal: sol.obj_val,
                dual: sol.obj_val_dual,
                iterations: sol.iterations,
            }),
            status => Err(BoundError::Solver {
                what,
                status: format!("{status:?}"),
            }),
        }
    }
}

fn unzip3(t: &[(usize, usize, f64)]) -> (Vec<usize>, Vec<usize>, Vec<f64>) {
    let mut i = Vec::with_capacity(t.len());
    let mut j = Vec::with_capacity(t.len());
    let mut v = Vec::with_capacity(t.len());
    for &(a, b, c) in t {
        i.push(a);
        j.push(b);
        v.push(c);
    }
    (i, j, v)
}
