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
/// v_c lower, omega_c upper, omega_c lower: 26c-d), one row rho_i >= 0 per border slack (one,
/// the paper's, or one per stage), one row sigma_k >= 0 per friction-circle stage, and the
/// terminal speed row when there is one; last, three rows per friction-circle stage, each
/// triple a second-order cone.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RowLayout {
    /// Horizon H_p.
    pub horizon: usize,
    /// Equality rows before the inequalities.
    pub eq: usize,
    /// Border slacks: 1 (shared) or H (per stage).
    pub slacks: usize,
    /// Stages with a friction circle: 0 or H.
    pub grips: usize,
    /// Terminal speed rows: 0 or 1.
    pub terminal: usize,
}

/// Border rows per step.
pub const BORDER_ROWS: usize = 2;
/// Trust-region rows per step.
pub const TRUST_ROWS: usize = 4;
/// Input-limit rows per step.
pub const INPUT_ROWS: usize = 4;
/// Rows of one friction-circle cone.
pub const CONE_ROWS: usize = 3;

impl RowLayout {
    /// The layout of the paper's QP for horizon `horizon` with `eq` equality rows: one
    /// shared slack, no friction circle, no terminal row.
    pub fn new(horizon: usize, eq: usize) -> RowLayout {
        RowLayout {
            horizon,
            eq,
            slacks: 1,
            grips: 0,
            terminal: 0,
        }
    }
    /// The layout with `shape`'s slacks, friction circles and terminal row.
    pub fn with_shape(horizon: usize, eq: usize, shape: &QpShape) -> RowLayout {
        RowLayout {
            horizon,
            eq,
            slacks: if shape.per_stage_slack { horizon } else { 1 },
            grips: if shape.grip { horizon } else { 0 },
            terminal: usize::from(shape.terminal),
        }
    }
    /// Rows of the non-negative cone: (2 + 4 + 4) per step, the slack, friction-excess and
    /// terminal rows.
    pub fn inequalities(&self) -> usize {
        (BORDER_ROWS + TRUST_ROWS + INPUT_ROWS) * self.horizon
            + self.slacks
            + self.grips
            + self.terminal
    }
    /// All rows.
    pub fn rows(&self) -> usize {
        self.eq + self.inequalities() + CONE_ROWS * self.grips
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
    /// The row rho >= 0 of the first (or only) slack (written -rho <= 0).
    pub fn slack(&self) -> usize {
        self.slack_of(0)
    }
    /// The row rho_i >= 0 of slack `i`.
    pub fn slack_of(&self, i: usize) -> usize {
        self.eq + (BORDER_ROWS + TRUST_ROWS + INPUT_ROWS) * self.horizon + i
    }
    /// The row sigma_k >= 0 of stage `k`'s friction-circle excess.
    pub fn grip_excess(&self, k: usize) -> usize {
        self.slack_of(self.slacks) + k
    }
    /// The terminal speed row (when `terminal` is 1).
    pub fn terminal_row(&self) -> usize {
        self.slack_of(self.slacks) + self.grips
    }
    /// The first of stage `k`'s three cone rows.
    pub fn cone(&self, k: usize) -> usize {
        self.eq + self.inequalities() + CONE_ROWS * k
    }
    /// The slack whose column border rows of step `k` use.
    pub fn slack_index(&self, k: usize) -> usize {
        if self.slacks == 1 {
            0
        } else {
            k
        }
    }
}

/// The optional parts of the QP beyond the paper's (26).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct QpShape {
    /// One border slack per stage instead of one for the horizon.
    pub per_stage_slack: bool,
    /// A soft friction circle (second-order cone) per stage.
    pub grip: bool,
    /// A bound on the predicted speed at the end of the horizon.
    pub terminal: bool,
}

impl Patterned {
    /// The assembled matrix (after the first [`Patterned::finish`]).
    pub(crate) fn csc(&self) -> Option<&CscMatrix<f64>> {
        self.csc.as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 3 x 2 matrix [[1, 0], [0, 5], [2, -1]] pushed out of column order, with (2, 1) pushed
    /// as -3 + 2: CSC by columns, rows ascending, a position pushed twice holding the sum.
    fn push_example(p: &mut Patterned, scale: f64) {
        p.begin();
        p.push(2, 1, -3.0 * scale);
        p.push(0, 0, 1.0 * scale);
        p.push(1, 1, 5.0 * scale);
        p.push(2, 0, 2.0 * scale);
        p.push(2, 1, 2.0 * scale);
    }

    #[test]
    fn triplets_become_csc_with_duplicates_summed() {
        let mut p = Patterned::new(3, 2);
        assert!(p.csc().is_none());
        push_example(&mut p, 1.0);
        let c = p.finish().clone();
        assert_eq!((c.m, c.n), (3, 2));
        assert_eq!(c.colptr, [0, 2, 4]);
        assert_eq!(c.rowval, [0, 2, 1, 2]);
        assert_eq!(c.nzval, [1.0, 2.0, 5.0, -1.0]);
        // A refill with other values keeps the pattern and replaces (not adds to) the values.
        push_example(&mut p, 3.0);
        let again = p.finish();
        assert_eq!((&again.colptr, &again.rowval), (&c.colptr, &c.rowval));
        assert_eq!(again.nzval, [3.0, 6.0, 15.0, -3.0]);
        assert_eq!(p.csc().map(|c| c.nzval.len()), Some(4));
    }

    #[test]
    fn rows_follow_the_documented_order() {
        // Horizon 3 with 5 equality rows: border rows 5..11, trust 11..23, inputs 23..35, the
        // slack row 35, 36 rows in all.
        let l = RowLayout::new(3, 5);
        assert_eq!((l.inequalities(), l.rows()), (31, 36));
        assert_eq!((l.border(0, 0), l.border(0, 1), l.border(2, 1)), (5, 6, 10));
        assert_eq!((l.trust(0, 0, false), l.trust(0, 0, true)), (11, 12));
        assert_eq!((l.trust(0, 1, false), l.trust(2, 1, true)), (13, 22));
        assert_eq!((l.input(0, 0, false), l.input(0, 0, true)), (23, 24));
        assert_eq!((l.input(0, 1, false), l.input(2, 1, true)), (25, 34));
        assert_eq!(l.slack(), 35);
    }
}
