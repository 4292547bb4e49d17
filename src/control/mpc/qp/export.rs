//! The documented JSON export of one step's QP.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    NonnegativeConeT, SecondOrderConeT, SolverStatus, SupportedConeT, ZeroConeT,
};
use serde::Serialize;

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
    /// `zero`, `nonnegative` or `second_order`.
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
    /// `sparse`, `condensed` or `lifted`.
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
    /// The export of one QP and its solution `x`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        form: &'static str,
        horizon: usize,
        p: &CscMatrix<f64>,
        q: &[f64],
        a: &CscMatrix<f64>,
        b: &[f64],
        cones: &[SupportedConeT<f64>],
        x: &[f64],
        status: SolverStatus,
    ) -> QpExport {
        let cones = cones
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
                SecondOrderConeT(n) => ConeExport {
                    kind: "second_order",
                    dim: *n,
                },
                _ => ConeExport {
                    kind: "other",
                    dim: 0,
                },
            })
            .collect();
        QpExport {
            format: "diffdrive-mpc-qp/1",
            convention: "minimise 1/2 x'Px + q'x subject to A x + s = b, s in the cones in order \
                         (zero cone: equalities, nonnegative cone: A x <= b, second-order cone: \
                         s_0 >= ||s_1..||); P is the upper \
                         triangle, CSC with 0-based indices",
            form,
            horizon,
            n: q.len(),
            m: b.len(),
            p: CscExport::from(p),
            q: q.to_vec(),
            a: CscExport::from(a),
            b: b.to_vec(),
            cones,
            x: x.to_vec(),
            status: format!("{status:?}"),
        }
    }

    /// Writes the export as pretty JSON.
    pub fn write_json(&self, path: &std::path::Path) -> std::io::Result<()> {
        let s = serde_json::to_string_pretty(self).map_err(std::io::Error::other)?;
        std::fs::write(path, s)
    }
}
