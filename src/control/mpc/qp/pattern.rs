//! Sparse matrices with a fixed pattern, and the QP's row layout (named once).

use clarabel::algebra::CscMatrix;

/// A sparse matrix assembled from triplets pushed in the same order every step: the first
/// assembly fixes the CSC pattern, later ones only refill the values.
#[derive(Clone, Debug)]
pub(crate) struct Patterned {
    m: usize,
    n: usize,
    rows: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<f64>,
    cursor: usize,
    /// Triplet index -> nzval index.
    perm: Vec<usize>,
    csc: Option<CscMatrix<f64>>,
}

impl Patterned {
    pub(crate) fn new(m: usize, n: usize) -> Patterned {
        Patterned {
            m,
            n,
            rows: Vec::new(),
            cols: Vec::new(),
            vals: Vec::new(),
            cursor: 0,
            perm: Vec::new(),
            csc: None,
        }
    }

    pub(crate) fn begin(&mut self) {
        self.cursor = 0;
    }

    pub(crate) fn push(&mut self, r: usize, c: usize, v: f64) {
        if self.csc.is_none() {
            self.rows.push(r);
            self.cols.push(c);
            self.vals.push(v);
        } else {
            debug_assert_eq!((self.rows[self.cursor], self.cols[self.cursor]), (r, c));
            self.vals[self.cursor] = v;
        }
        self.cursor += 1;
    }

    pub(crate) fn finish(&mut self) -> &CscMatrix<f64> {
        if self.csc.is_none() {
            let nt = self.rows.len();
            let mut order: Vec<usize> = (0..nt).collect();
            order.sort_by_key(|&i| (self.cols[i], self.rows[i]));
            let mut colptr = vec![0usize; self.n + 1];
            let mut rowval = Vec::with_capacity(nt);
            self.perm = vec![0; nt];
            let mut last: Option<(usize, usize)> = None;
            for &i in &order {
                let key = (self.cols[i], self.rows[i]);
                if last != Some(key) {
                    rowval.push(key.1);
                    colptr[key.0 + 1] += 1;
                    last = Some(key);
                }
                self.perm[i] = rowval.len() - 1;
            }
            for c in 0..self.n {
                colptr[c + 1] += colptr[c];
            }
            let nnz = rowval.len();
            self.csc = Some(CscMatrix::new(
                self.m,
                self.n,
                colptr,
                rowval,
                vec![0.0; nnz],
            ));
        }
        assert_eq!(self.cursor, self.rows.len(), "triplet count changed");
        let csc = self.csc.as_mut().expect("built above");
        csc.nzval.iter_mut().for_each(|v| *v = 0.0);
        for (i, &k) in self.perm.iter().enumerate() {
            csc.nzval[k] += self.vals[i];
        }
        csc
    }
}

/// The rows of the QP's constraint matrix, named once for every form: first `eq` equality rows
/// (the zero cone: the dynamics of the sparse form, the position rows of the lifted form, none
/// in the condensed form), then the inequality rows `A z <= b` (the non-negative cone) in this
/// order: two border rows per step (left, right: 20-21 softened by rho), four trust-region rows
/// per step (x upper, x lower, y upper, y lower: 26e), four input rows per step (v_c upper,
/// v_c lower, omega_c upper, omega_c lower: 26c-d), and the one row rho >= 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RowLayout {
    /// Horizon H_p.
    pub horizon: usize,
    /// Equality rows before the inequalities.
    pub eq: usize,
}

/// Border rows per step.
pub const BORDER_ROWS: usize = 2;
/// Trust-region rows per step.
pub const TRUST_ROWS: usize = 4;
/// Input-limit rows per step.
pub const INPUT_ROWS: usize = 4;

impl RowLayout {
    /// The layout for horizon `horizon` with `eq` equality rows.
    pub fn new(horizon: usize, eq: usize) -> RowLayout {
        RowLayout { horizon, eq }
    }
    /// Inequality rows: (2 + 4 + 4) per step plus rho >= 0.
    pub fn inequalities(&self) -> usize {
        (BORDER_ROWS + TRUST_ROWS + INPUT_ROWS) * self.horizon + 1
    }
    /// All rows.
    pub fn rows(&self) -> usize {
        self.eq + self.inequalities()
    }
    /// Border row of step `k`: `side` 0 is the left border, 1 the right.
    pub fn border(&self, k: usize, side: usize) -> usize {
        self.eq + BORDER_ROWS * k + side
    }
    /// Trust-region row of step `k`, coordinate `c` (0 x, 1 y), `lower` false for the upper bound.
    pub fn trust(&self, k: usize, c: usize, lower: bool) -> usize {
        self.eq + BORDER_ROWS * self.horizon + TRUST_ROWS * k + 2 * c + usize::from(lower)
    }
    /// Input row of step `k`, input `c` (0 v_c, 1 omega_c), `lower` false for the upper bound.
    pub fn input(&self, k: usize, c: usize, lower: bool) -> usize {
        self.eq
            + (BORDER_ROWS + TRUST_ROWS) * self.horizon
            + INPUT_ROWS * k
            + 2 * c
            + usize::from(lower)
    }
    /// The row rho >= 0 (written -rho <= 0).
    pub fn slack(&self) -> usize {
        self.eq + (BORDER_ROWS + TRUST_ROWS + INPUT_ROWS) * self.horizon
    }
}

impl Patterned {
    /// The assembled matrix (after the first [`Patterned::finish`]).
    pub(crate) fn csc(&self) -> Option<&CscMatrix<f64>> {
        self.csc.as_ref()
    }
}
