//! The QP of eq. (26) in three equivalent forms, solved with Clarabel.
//!
//! Clarabel's convention: minimise 1/2 z'Pz + q'z subject to A z + s = b, s in K, with P upper
//! triangular (CSC) and K a product of a zero cone (equalities) and a non-negative cone.
//!
//! - **Lifted**: z = (u_1..u_H, p_1..p_H, rho), 4H + 1 variables; the predicted positions are
//!   variables tied to the inputs by 2H dense equality rows (the x/y rows of the prediction,
//!   [`crate::control::mpc::sensitivity`]), so each border row has 3 nonzeros and each
//!   trust-region and input row 1.
//! - **Condensed** (eqs. 17, 18, 22, 23, 26): z = (dU, rho), 2H + 1 variables; all predicted
//!   positions are b + Z dU, so the track, trust-region and input rows are dense in dU.
//! - **Sparse**: z = (x_1..x_H, u_1..u_H, rho), 13H + 1 variables, the dynamics of eq. (16) as
//!   11H equality rows; the rate penalty sum (u_k - u_{k-1})' R (u_k - u_{k-1}) is block
//!   tridiagonal in u.
//!
//! All minimise the same function of the inputs, sum dU' R dU + q_rho rho^2 + q_lin rho minus
//! f'p_H (26a with the linearised progress of 25; the forms differ by a constant).
//! The optional linear slack weight `q_lin` makes the penalty exact for small violations (a
//! purely quadratic penalty always lets rho = lambda / (2 q_rho) through when a border is active).
//!
//! The rows are laid out once, in [`RowLayout`]. Each form keeps its sparsity pattern fixed
//! (structural zeros are kept), so after the first step the solver is updated in place
//! (`update_P/q/A/b`, presolve off) instead of re-created.

pub mod export;
mod forms;
mod grip;
pub mod pattern;
pub mod problem;

pub use export::{ConeExport, CscExport, QpExport};
pub use pattern::{QpShape, RowLayout};
pub use problem::{GripData, Plan, QpProblem, QpWeights};

use super::model::{simulate, Condensed, State, NU, NX};
use super::sensitivity::PositionSensitivity;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT,
    SecondOrderConeT, SolverJSONReadWrite, SolverStatus, SupportedConeT, ZeroConeT,
};
use forms::Assembly;
use nalgebra::{DVector, Vector2};
use pattern::Patterned;

/// Which QP form to build.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Formulation {
    /// States and inputs as variables, dynamics as equalities.
    Sparse,
    /// dU as the only variables (eqs. 17-26 as printed).
    Condensed,
    /// Inputs and predicted positions as variables, positions tied to the inputs by 2H
    /// equality rows. The default: the fastest form in `benches/mpc.rs` at every H_p from 10
    /// to 25.
    #[default]
    Lifted,
}

impl Formulation {
    /// The name used in exports and scene files (`sparse`, `condensed`, `lifted`).
    pub fn name(self) -> &'static str {
        match self {
            Formulation::Sparse => "sparse",
            Formulation::Condensed => "condensed",
            Formulation::Lifted => "lifted",
        }
    }

    /// (variables, equality rows) at horizon `h` of the paper's QP (one slack).
    pub fn size(self, h: usize) -> (usize, usize) {
        self.size_with(h, &QpShape::default())
    }

    /// (variables, equality rows) at horizon `h` with the optional parts of `shape`: the
    /// border slacks (1 or H) and the friction-circle excesses (0 or H) follow the form's
    /// other variables.
    pub fn size_with(self, h: usize, shape: &QpShape) -> (usize, usize) {
        let extra = if shape.per_stage_slack { h } else { 1 } + if shape.grip { h } else { 0 };
        match self {
            Formulation::Sparse => ((NX + NU) * h + extra, NX * h),
            Formulation::Condensed => (NU * h + extra, 0),
            Formulation::Lifted => (2 * NU * h + extra, NU * h),
        }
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
    asm: Assembly,
    cones: Vec<SupportedConeT<f64>>,
    solver: Option<DefaultSolver<f64>>,
    settings: DefaultSettings<f64>,
    /// Condensed matrices (condensed form only).
    condensed: Condensed,
    /// Position sensitivity (lifted form only).
    sensitivity: PositionSensitivity,
    bconst: DVector<f64>,
    du: DVector<f64>,
    last_z: Vec<f64>,
    last_status: SolverStatus,
    /// Re-creations of the Clarabel solver (1 after the first solve when updates work).
    pub solver_builds: usize,
}

/// Clarabel's settings with only the two this code needs changed: quiet, and presolve off
/// (required for in-place data updates); max_iter 100.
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
        QpSolver::with_shape(form, horizon, QpShape::default(), settings)
    }

    /// A solver for problems with the optional parts `shape` (every problem it solves must
    /// have that shape).
    pub fn with_shape(
        form: Formulation,
        horizon: usize,
        shape: QpShape,
        settings: DefaultSettings<f64>,
    ) -> QpSolver {
        let h = horizon;
        let (n, m_eq) = form.size_with(h, &shape);
        let rows = RowLayout::with_shape(h, m_eq, &shape);
        let mut cones = Vec::new();
        if m_eq > 0 {
            cones.push(ZeroConeT(m_eq));
        }
        cones.push(NonnegativeConeT(rows.inequalities()));
        for _ in 0..rows.grips {
            cones.push(SecondOrderConeT(pattern::CONE_ROWS));
        }
        QpSolver {
            form,
            horizon: h,
            asm: Assembly {
                p: Patterned::new(n, n),
                a: Patterned::new(rows.rows(), n),
                q: vec![0.0; n],
                b: vec![0.0; rows.rows()],
                rows,
            },
            cones,
            solver: None,
            settings,
            // Only the form in use gets sized buffers; these sizes save a first allocation
            // only, as each is re-sized before use (by `Condensed::rebuild`,
            // `PositionSensitivity::rebuild` and the assignment of the constant term in
            // `forms::build_condensed`).
            condensed: Condensed::zeros(if form == Formulation::Condensed { h } else { 0 }),
            sensitivity: PositionSensitivity::zeros(if form == Formulation::Lifted {
                h
            } else {
                0
            }),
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
        self.asm.q.len()
    }

    /// Number of constraint rows.
    pub fn num_constraints(&self) -> usize {
        self.asm.b.len()
    }

    /// The row layout.
    pub fn rows(&self) -> RowLayout {
        self.asm.rows
    }

    /// Builds the QP data of `prob` (P, q, A, b) without solving.
    pub fn build(&mut self, prob: &QpProblem) {
        assert_eq!(prob.horizon(), self.horizon, "horizon mismatch");
        let l = self.asm.rows;
        assert_eq!(
            RowLayout::with_shape(l.horizon, l.eq, &prob.shape()),
            l,
            "problem shape mismatch"
        );
        match self.form {
            Formulation::Sparse => forms::build_sparse(&mut self.asm, prob),
            Formulation::Condensed => {
                forms::build_condensed(&mut self.asm, prob, &mut self.condensed, &mut self.bconst)
            }
            Formulation::Lifted => forms::build_lifted(&mut self.asm, prob, &mut self.sensitivity),
        }
    }

    /// Builds and solves. A failure (any status but `Solved`) is reported in the outcome; the
    /// caller decides the fallback.
    pub fn solve(&mut self, prob: &QpProblem) -> QpOutcome {
        self.build(prob);
        let p = self.asm.p.csc().expect("built");
        let a = self.asm.a.csc().expect("built");
        let mut updated = false;
        if let Some(s) = self.solver.as_mut() {
            updated = s.update_P(&p.nzval).is_ok()
                && s.update_q(&self.asm.q).is_ok()
                && s.update_A(&a.nzval).is_ok()
                && s.update_b(&self.asm.b).is_ok();
        }
        if !updated {
            let built = DefaultSolver::new(
                p,
                &self.asm.q,
                a,
                &self.asm.b,
                &self.cones,
                self.settings.clone(),
            );
            match built {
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

    /// The plan of the last solution `z` (states by simulation of the step models where they
    /// are not variables).
    fn extract(&mut self, prob: &QpProblem) -> Plan {
        let h = self.horizon;
        let mut plan = self.extract_motion(prob);
        let l = self.asm.rows;
        let rho = match self.form {
            Formulation::Sparse => (NX + NU) * h,
            Formulation::Condensed => NU * h,
            Formulation::Lifted => 2 * NU * h,
        };
        let z = &self.last_z;
        plan.slacks = z[rho..rho + l.slacks].to_vec();
        plan.rho = plan.slacks.iter().copied().fold(0.0, f64::max);
        plan.grip_excess = z[rho + l.slacks..rho + l.slacks + l.grips].to_vec();
        plan
    }

    /// The states and inputs of the last solution (slacks left empty).
    fn extract_motion(&mut self, prob: &QpProblem) -> Plan {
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
                ..Plan::default()
            },
            Formulation::Condensed => {
                self.du.copy_from_slice(&z[..NU * h]);
                Plan {
                    x: self.condensed.predict(&prob.x0, &prob.u0, &self.du),
                    u: Condensed::inputs(&prob.u0, &self.du),
                    ..Plan::default()
                }
            }
            Formulation::Lifted => {
                let u: Vec<Vector2<f64>> = (0..h)
                    .map(|k| Vector2::new(z[NU * k], z[NU * k + 1]))
                    .collect();
                Plan {
                    x: simulate(&prob.steps, &prob.x0, &u),
                    u,
                    ..Plan::default()
                }
            }
        }
    }

    /// The last QP (data, solution, status) for export.
    pub fn export(&self) -> Option<QpExport> {
        let p = self.asm.p.csc()?;
        let a = self.asm.a.csc()?;
        Some(QpExport::new(
            self.form.name(),
            self.horizon,
            p,
            &self.asm.q,
            a,
            &self.asm.b,
            &self.cones,
            &self.last_z,
            self.last_status,
        ))
    }

    /// Writes the last QP in Clarabel's own JSON file format (`save_to_file`: P, q, A, b,
    /// cones and the settings, unscaled), which `DefaultSolver::load_from_file` reads back.
    pub fn save_clarabel(&self, path: &std::path::Path) -> std::io::Result<()> {
        let solver = self
            .solver
            .as_ref()
            .ok_or_else(|| std::io::Error::other("no QP has been set up yet"))?;
        let mut file = std::fs::File::create(path)?;
        solver.save_to_file(&mut file)
    }
}
