//! The QP of eq. (26) in two equivalent forms, solved with Clarabel.
//!
//! Clarabel's convention: minimise 1/2 z'Pz + q'z subject to A z + s = b, s in K, with P upper
//! triangular (CSC) and K a product of a zero cone (equalities) and a non-negative cone.
//!
//! - **Condensed** (eqs. 17, 18, 22, 23, 26): z = (dU, rho), 2H + 1 variables; all predicted
//!   positions are b + Z dU, so the track, trust-region and input rows are dense in dU.
//! - **Sparse**: z = (x_1..x_H, u_1..u_H, rho), 13H + 1 variables, the dynamics of eq. (16) as
//!   11H equality rows; the rate penalty sum (u_k - u_{k-1})' R (u_k - u_{k-1}) is block
//!   tridiagonal in u.
//!
//! Both minimise the same function of the inputs, sum dU' R dU + q_rho rho^2 + q_lin rho minus
//! f'p_H (26a with the linearised progress of 25; the two forms differ by a constant).
//! The small linear slack weight `q_lin` makes the penalty exact for small violations (a purely
//! quadratic penalty always lets rho = lambda / (2 q_rho) through when a border is active).
//!
//! Each form keeps its sparsity pattern fixed (structural zeros are kept), so after the first
//! step the solver is updated in place (`update_P/q/A/b`, presolve off) instead of re-created.

use super::model::{Condensed, State, StepModel, NU, NX};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT,
    SolverStatus, SupportedConeT, ZeroConeT,
};
use nalgebra::{DVector, Vector2};
use serde::Serialize;

/// Which QP form to build.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Formulation {
    /// States and inputs as variables, dynamics as equalities.
    Sparse,
    /// dU as the only variables (eqs. 17-26 as printed). The default: in `benches/mpc.rs` it
    /// was as fast or faster than the sparse form at every H_p from 10 to 25 (16 Clarabel
    /// iterations of a 2H+1-variable KKT system against 11 of a 13H+1-variable one), and it
    /// failed less often.
    #[default]
    Condensed,
}

/// Weights and limits of eq. (26).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QpWeights {
    /// Diagonal of R (per input: v_c, omega_c).
    pub r: Vector2<f64>,
    /// q_rho, quadratic slack weight.
    pub q_rho: f64,
    /// Linear slack weight (see the module documentation).
    pub q_rho_linear: f64,
    /// Trust region L, m (box on x and y around the previous prediction).
    pub trust_region: f64,
    /// v_max, m/s (26c).
    pub v_max: f64,
    /// epsilon of (26c), m/s.
    pub v_eps: f64,
    /// omega_min, rad/s (26d).
    pub omega_min: f64,
    /// omega_max, rad/s (26d).
    pub omega_max: f64,
}

/// The data of one step's QP: the linearised model along the horizon and the track data
/// picked from the previous prediction.
#[derive(Clone, Debug, PartialEq)]
pub struct QpProblem {
    /// Current state x(0).
    pub x0: State,
    /// Previous command u(0).
    pub u0: Vector2<f64>,
    /// Step models k = 1..H.
    pub steps: Vec<StepModel>,
    /// Previous predicted positions p~_k (trust-region centres), k = 1..H.
    pub p_ref: Vec<Vector2<f64>>,
    /// Normals n_j(p~_k).
    pub normals: Vec<Vector2<f64>>,
    /// n' T_L (minus the border margin): n' p_k - rho <= left_bound_k.
    pub left_bound: Vec<f64>,
    /// n' T_R (plus the border margin): n' p_k + rho >= right_bound_k.
    pub right_bound: Vec<f64>,
    /// Tangent f_j(p~_H) of the progress objective (25).
    pub progress_dir: Vector2<f64>,
    /// Weights and limits.
    pub weights: QpWeights,
}

impl QpProblem {
    /// Horizon H_p.
    pub fn horizon(&self) -> usize {
        self.steps.len()
    }

    /// The common objective (26a, unhalved): sum du'R du + q_rho rho^2 + q_lin rho - f'p_H.
    pub fn objective(&self, plan: &Plan) -> f64 {
        let mut j = 0.0;
        let mut prev = self.u0;
        for u in &plan.u {
            let d = u - prev;
            j += d.x * d.x * self.weights.r.x + d.y * d.y * self.weights.r.y;
            prev = *u;
        }
        j += self.weights.q_rho * plan.rho * plan.rho + self.weights.q_rho_linear * plan.rho;
        let last = plan.x[plan.x.len() - 1];
        j - self.progress_dir.dot(&Vector2::new(last[0], last[1]))
    }
}

/// A predicted plan: states x_1..x_H, inputs u_1..u_H, slack.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Plan {
    /// Predicted states.
    pub x: Vec<State>,
    /// Inputs.
    pub u: Vec<Vector2<f64>>,
    /// Slack rho.
    pub rho: f64,
}

impl Plan {
    /// The plan one step later: drops the first step, repeats the last input and extrapolates
    /// the last state linearly.
    pub fn shifted(&self) -> Plan {
        let h = self.x.len();
        let mut x: Vec<State> = self.x[1.min(h)..].to_vec();
        if h >= 2 {
            x.push(self.x[h - 1] * 2.0 - self.x[h - 2]);
        } else if h == 1 {
            x.push(self.x[0]);
        }
        let mut u: Vec<Vector2<f64>> = self.u[1.min(self.u.len())..].to_vec();
        if let Some(last) = self.u.last() {
            u.push(*last);
        }
        Plan {
            x,
            u,
            rho: self.rho,
        }
    }
}

/// A sparse matrix assembled from triplets pushed in the same order every step: the first
/// assembly fixes the CSC pattern, later ones only refill the values.
#[derive(Clone, Debug)]
struct Patterned {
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
    fn new(m: usize, n: usize) -> Patterned {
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

    fn begin(&mut self) {
        self.cursor = 0;
    }

    fn push(&mut self, r: usize, c: usize, v: f64) {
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

    fn finish(&mut self) -> &CscMatrix<f64> {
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

/// What one solve produced.
#[derive(Clone, Debug, PartialEq)]
pub struct QpOutcome {
    /// Clarabel's status.
    pub status: SolverStatus,
    /// The plan (only meaningful when `status` is `Solved`).
    pub plan: Plan,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Solver time, s (Clarabel's own measure).
    pub solve_time: f64,
    /// The common objective of [`QpProblem::objective`].
    pub objective: f64,
}

/// Builds and solves the QP of one form, keeping the solver between steps.
pub struct QpSolver {
    form: Formulation,
    horizon: usize,
    p: Patterned,
    a: Patterned,
    q: Vec<f64>,
    b: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
    solver: Option<DefaultSolver<f64>>,
    settings: DefaultSettings<f64>,
    /// Condensed matrices (condensed form only).
    condensed: Condensed,
    bconst: DVector<f64>,
    du: DVector<f64>,
    last_z: Vec<f64>,
    last_status: SolverStatus,
    /// Re-creations of the Clarabel solver (1 after the first solve when updates work).
    pub solver_builds: usize,
}

/// The default Clarabel settings used here: quiet, presolve off (required for data updates).
pub fn default_settings() -> DefaultSettings<f64> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .presolve_enable(false)
        .max_iter(100)
        .build()
        .expect("valid settings")
}

impl QpSolver {
    /// A solver for `form` and horizon `horizon` with [`default_settings`].
    pub fn new(form: Formulation, horizon: usize) -> QpSolver {
        QpSolver::with_settings(form, horizon, default_settings())
    }

    /// A solver with explicit Clarabel settings (presolve must stay off for updates).
    pub fn with_settings(
        form: Formulation,
        horizon: usize,
        settings: DefaultSettings<f64>,
    ) -> QpSolver {
        let h = horizon;
        let (n, m_eq) = match form {
            Formulation::Sparse => ((NX + NU) * h + 1, NX * h),
            Formulation::Condensed => (NU * h + 1, 0),
        };
        let m_in = 10 * h + 1;
        let mut cones = Vec::new();
        if m_eq > 0 {
            cones.push(ZeroConeT(m_eq));
        }
        cones.push(NonnegativeConeT(m_in));
        QpSolver {
            form,
            horizon: h,
            p: Patterned::new(n, n),
            a: Patterned::new(m_eq + m_in, n),
            q: vec![0.0; n],
            b: vec![0.0; m_eq + m_in],
            cones,
            solver: None,
            settings,
            condensed: Condensed::zeros(h),
            bconst: DVector::zeros(NX * h),
            du: DVector::zeros(NU * h),
            last_z: Vec::new(),
            last_status: SolverStatus::Unsolved,
            solver_builds: 0,
        }
    }

    /// The form.
    pub fn formulation(&self) -> Formulation {
        self.form
    }

    /// Number of variables.
    pub fn num_variables(&self) -> usize {
        self.q.len()
    }

    /// Number of constraint rows.
    pub fn num_constraints(&self) -> usize {
        self.b.len()
    }

    /// Builds the QP data of `prob` (P, q, A, b) without solving.
    pub fn build(&mut self, prob: &QpProblem) {
        assert_eq!(prob.horizon(), self.horizon, "horizon mismatch");
        match self.form {
            Formulation::Sparse => self.build_sparse(prob),
            Formulation::Condensed => self.build_condensed(prob),
        }
    }

    fn build_sparse(&mut self, prob: &QpProblem) {
        let h = self.horizon;
        let w = &prob.weights;
        let xi = |k: usize, i: usize| NX * k + i;
        let ui = |k: usize, c: usize| NX * h + NU * k + c;
        let rho = (NX + NU) * h;
        // P (upper triangle): 2 R on (u_k - u_{k-1}) terms, 2 q_rho on rho.
        self.p.begin();
        for k in 0..h {
            for c in 0..NU {
                let rc = w.r[c];
                let diag = if k + 1 < h { 4.0 * rc } else { 2.0 * rc };
                if k > 0 {
                    self.p.push(ui(k - 1, c), ui(k, c), -2.0 * rc);
                }
                self.p.push(ui(k, c), ui(k, c), diag);
            }
        }
        self.p.push(rho, rho, 2.0 * w.q_rho);
        self.p.finish();
        self.q.iter_mut().for_each(|v| *v = 0.0);
        for c in 0..NU {
            self.q[ui(0, c)] = -2.0 * w.r[c] * prob.u0[c];
        }
        self.q[xi(h - 1, 0)] = -prob.progress_dir.x;
        self.q[xi(h - 1, 1)] = -prob.progress_dir.y;
        self.q[rho] = w.q_rho_linear;
        // A and b.
        self.a.begin();
        let mut row = 0;
        for (k, m) in prob.steps.iter().enumerate() {
            let ax0 = m.a * prob.x0;
            for i in 0..NX {
                self.a.push(row, xi(k, i), 1.0);
                if k > 0 {
                    for j in kin_pattern(i) {
                        self.a.push(row, xi(k - 1, j), -m.a[(i, j)]);
                    }
                }
                if i >= 3 {
                    for c in 0..NU {
                        self.a.push(row, ui(k, c), -m.b[(i, c)]);
                    }
                }
                self.b[row] = m.e[i] + if k == 0 { ax0[i] } else { 0.0 };
                row += 1;
            }
        }
        for k in 0..h {
            let n = prob.normals[k];
            self.a.push(row, xi(k, 0), n.x);
            self.a.push(row, xi(k, 1), n.y);
            self.a.push(row, rho, -1.0);
            self.b[row] = prob.left_bound[k];
            row += 1;
            self.a.push(row, xi(k, 0), -n.x);
            self.a.push(row, xi(k, 1), -n.y);
            self.a.push(row, rho, -1.0);
            self.b[row] = -prob.right_bound[k];
            row += 1;
        }
        for k in 0..h {
            for c in 0..2 {
                let p = prob.p_ref[k][c];
                self.a.push(row, xi(k, c), 1.0);
                self.b[row] = p + w.trust_region;
                row += 1;
                self.a.push(row, xi(k, c), -1.0);
                self.b[row] = w.trust_region - p;
                row += 1;
            }
        }
        for k in 0..h {
            self.a.push(row, ui(k, 0), 1.0);
            self.b[row] = w.v_max + w.v_eps;
            row += 1;
            self.a.push(row, ui(k, 0), -1.0);
            self.b[row] = -(w.v_max - w.v_eps);
            row += 1;
            self.a.push(row, ui(k, 1), 1.0);
            self.b[row] = w.omega_max;
            row += 1;
            self.a.push(row, ui(k, 1), -1.0);
            self.b[row] = -w.omega_min;
            row += 1;
        }
        self.a.push(row, rho, -1.0);
        self.b[row] = 0.0;
        self.a.finish();
    }

    fn build_condensed(&mut self, prob: &QpProblem) {
        let h = self.horizon;
        let w = &prob.weights;
        let rho = NU * h;
        self.condensed.rebuild(&prob.steps);
        let z = &self.condensed.z;
        self.bconst = self.condensed.constant(&prob.x0, &prob.u0);
        self.p.begin();
        for k in 0..h {
            for c in 0..NU {
                self.p.push(NU * k + c, NU * k + c, 2.0 * w.r[c]);
            }
        }
        self.p.push(rho, rho, 2.0 * w.q_rho);
        self.p.finish();
        let (xr, yr) = (NX * (h - 1), NX * (h - 1) + 1);
        let f = prob.progress_dir;
        for j in 0..NU * h {
            self.q[j] = -(f.x * z[(xr, j)] + f.y * z[(yr, j)]);
        }
        self.q[rho] = w.q_rho_linear;
        self.a.begin();
        let mut row = 0;
        for k in 0..h {
            let (xr, yr) = (NX * k, NX * k + 1);
            let n = prob.normals[k];
            let nb = n.x * self.bconst[xr] + n.y * self.bconst[yr];
            let ncols = NU * (k + 1);
            for sign in [1.0, -1.0] {
                for j in 0..ncols {
                    self.a
                        .push(row, j, sign * (n.x * z[(xr, j)] + n.y * z[(yr, j)]));
                }
                self.a.push(row, rho, -1.0);
                self.b[row] = if sign > 0.0 {
                    prob.left_bound[k] - nb
                } else {
                    -prob.right_bound[k] + nb
                };
                row += 1;
            }
        }
        for k in 0..h {
            let ncols = NU * (k + 1);
            for c in 0..2 {
                let r = NX * k + c;
                let p = prob.p_ref[k][c];
                for sign in [1.0, -1.0] {
                    for j in 0..ncols {
                        self.a.push(row, j, sign * z[(r, j)]);
                    }
                    self.b[row] = w.trust_region + sign * (p - self.bconst[r]);
                    row += 1;
                }
            }
        }
        for k in 0..h {
            let limits = [
                (0, w.v_max + w.v_eps, -(w.v_max - w.v_eps)),
                (1, w.omega_max, -w.omega_min),
            ];
            for (c, hi, neg_lo) in limits {
                for j in 0..=k {
                    self.a.push(row, NU * j + c, 1.0);
                }
                self.b[row] = hi - prob.u0[c];
                row += 1;
                for j in 0..=k {
                    self.a.push(row, NU * j + c, -1.0);
                }
                self.b[row] = neg_lo + prob.u0[c];
                row += 1;
            }
        }
        self.a.push(row, rho, -1.0);
        self.b[row] = 0.0;
        self.a.finish();
    }

    /// Builds and solves. A failure (any status but `Solved`) is reported in the outcome; the
    /// caller decides the fallback.
    pub fn solve(&mut self, prob: &QpProblem) -> QpOutcome {
        self.build(prob);
        let p = self.p.csc.as_ref().expect("built");
        let a = self.a.csc.as_ref().expect("built");
        let mut updated = false;
        if let Some(s) = self.solver.as_mut() {
            updated = s.update_P(&p.nzval).is_ok()
                && s.update_q(&self.q).is_ok()
                && s.update_A(&a.nzval).is_ok()
                && s.update_b(&self.b).is_ok();
        }
        if !updated {
            match DefaultSolver::new(p, &self.q, a, &self.b, &self.cones, self.settings.clone()) {
                Ok(s) => {
                    self.solver = Some(s);
                    self.solver_builds += 1;
                }
                Err(_) => {
                    self.solver = None;
                    self.last_status = SolverStatus::NumericalError;
                    return QpOutcome {
                        status: SolverStatus::NumericalError,
                        plan: Plan::default(),
                        iterations: 0,
                        solve_time: 0.0,
                        objective: f64::NAN,
                    };
                }
            }
        }
        let solver = self.solver.as_mut().expect("just built");
        solver.solve();
        let sol = &solver.solution;
        let (status, iterations, solve_time) = (sol.status, sol.iterations, sol.solve_time);
        self.last_status = status;
        self.last_z.clear();
        self.last_z.extend_from_slice(&sol.x);
        let plan = self.extract(prob);
        let objective = prob.objective(&plan);
        QpOutcome {
            status,
            plan,
            iterations,
            solve_time,
            objective,
        }
    }

    fn extract(&mut self, prob: &QpProblem) -> Plan {
        let h = self.horizon;
        let z = &self.last_z;
        match self.form {
            Formulation::Sparse => Plan {
                x: (0..h)
                    .map(|k| State::from_column_slice(&z[NX * k..NX * (k + 1)]))
                    .collect(),
                u: (0..h)
                    .map(|k| Vector2::new(z[NX * h + NU * k], z[NX * h + NU * k + 1]))
                    .collect(),
                rho: z[(NX + NU) * h],
            },
            Formulation::Condensed => {
                self.du.copy_from_slice(&z[..NU * h]);
                Plan {
                    x: self.condensed.predict(&prob.x0, &prob.u0, &self.du),
                    u: Condensed::inputs(&prob.u0, &self.du),
                    rho: z[NU * h],
                }
            }
        }
    }

    /// The last QP (data, solution, status) for export.
    pub fn export(&self) -> Option<QpExport> {
        let p = self.p.csc.as_ref()?;
        let a = self.a.csc.as_ref()?;
        let cones = self
            .cones
            .iter()
            .map(|c| match c {
                ZeroConeT(n) => ConeExport {
                    kind: "zero",
                    dim: *n,
                },
                NonnegativeConeT(n) => ConeExport {
                    kind: "nonnegative",
                    dim: *n,
                },
                _ => ConeExport {
                    kind: "other",
                    dim: 0,
                },
            })
            .collect();
        Some(QpExport {
            format: "diffdrive-mpc-qp/1",
            convention: "minimise 1/2 x'Px + q'x subject to A x + s = b, s in the cones in order \
                         (zero cone: equalities, nonnegative cone: A x <= b); P is the upper \
                         triangle, CSC with 0-based indices",
            form: match self.form {
                Formulation::Sparse => "sparse",
                Formulation::Condensed => "condensed",
            },
            horizon: self.horizon,
            n: self.q.len(),
            m: self.b.len(),
            p: CscExport::from(p),
            q: self.q.clone(),
            a: CscExport::from(a),
            b: self.b.clone(),
            cones,
            x: self.last_z.clone(),
            status: format!("{:?}", self.last_status),
        })
    }
}

/// The state columns a kinematic row of A_k touches (x: x, theta, v; y: y, theta, v;
/// theta: theta, omega); the inner rows touch v..x2_omega.
fn kin_pattern(i: usize) -> std::ops::Range<usize> {
    match i {
        0 | 1 => 0..4, // x or y row: x, y, theta, v (the other of x/y is a structural zero)
        2 => 2..5,     // theta row: theta, v (zero), omega
        _ => 3..NX,
    }
}

/// A CSC matrix in the export.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CscExport {
    /// Rows.
    pub m: usize,
    /// Columns.
    pub n: usize,
    /// Column pointers (n + 1).
    pub colptr: Vec<usize>,
    /// Row indices.
    pub rowval: Vec<usize>,
    /// Values.
    pub nzval: Vec<f64>,
}

impl From<&CscMatrix<f64>> for CscExport {
    fn from(c: &CscMatrix<f64>) -> Self {
        CscExport {
            m: c.m,
            n: c.n,
            colptr: c.colptr.clone(),
            rowval: c.rowval.clone(),
            nzval: c.nzval.clone(),
        }
    }
}

/// A cone in the export.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ConeExport {
    /// `zero` or `nonnegative`.
    #[serde(rename = "type")]
    pub kind: &'static str,
    /// Dimension.
    pub dim: usize,
}

/// One step's QP as JSON (see `convention` inside it).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct QpExport {
    /// Format tag.
    pub format: &'static str,
    /// The meaning of the fields.
    pub convention: &'static str,
    /// `sparse` or `condensed`.
    pub form: &'static str,
    /// H_p.
    pub horizon: usize,
    /// Variables.
    pub n: usize,
    /// Constraint rows.
    pub m: usize,
    /// P (upper triangle).
    #[serde(rename = "P")]
    pub p: CscExport,
    /// q.
    pub q: Vec<f64>,
    /// A.
    #[serde(rename = "A")]
    pub a: CscExport,
    /// b.
    pub b: Vec<f64>,
    /// Cones, in row order.
    pub cones: Vec<ConeExport>,
    /// Solution.
    pub x: Vec<f64>,
    /// Clarabel status.
    pub status: String,
}

impl QpExport {
    /// Writes the export as pretty JSON.
    pub fn write_json(&self, path: &std::path::Path) -> std::io::Result<()> {
        let s = serde_json::to_string_pretty(self).map_err(std::io::Error::other)?;
        std::fs::write(path, s)
    }
}
