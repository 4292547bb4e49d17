//! The x/y (and v/omega) rows of the prediction as a function of the absolute inputs, for the
//! lifted QP:
//! p_k = g_k + sum_{j <= k} G_kj u_j (k, j = 1..H), with G_kj = C_xy A_k ... A_{j+1} B_j and
//! g_k = C_xy (A_k ... A_1 x0 + the E terms).
//!
//! Built by a forward recursion on 11x2 blocks, M_kj = A_k M_{k-1,j} (M_jj = B_j), that skips
//! A_k's structural zeros (the kinematic rows 0..3 touch states 0..5 only, the inner rows 3..11
//! touch states 3..11 only; B_k's kinematic rows are zero) and keeps only the x/y rows of each
//! block. The full-state constant x_k = A_k x_{k-1} + E_k is carried along the same way.

use super::model::{InputMatrix, State, StepModel, NX};
use nalgebra::{Matrix2, SMatrix, Vector2};

/// G and g of the module documentation, for one horizon.
#[derive(Clone, Debug, PartialEq)]
pub struct PositionSensitivity {
    horizon: usize,
    /// G_kj at k * H + j (j <= k).
    blocks: Vec<Matrix2<f64>>,
    /// g_k.
    constants: Vec<Vector2<f64>>,
    /// The (v, omega) rows of M_kj at k * H + j (j <= k), for the friction circle and the
    /// terminal speed.
    speed_blocks: Vec<Matrix2<f64>>,
    /// (v, omega) of the constant x_k.
    speed_constants: Vec<Vector2<f64>>,
    /// Work space: M_kj for the current k.
    work: Vec<InputMatrix>,
}

/// `A * m` for an 11x2 block `m`, with A laid out as a step model's A (see the module docs).
#[inline]
fn a_times(a: &SMatrix<f64, NX, NX>, m: &InputMatrix) -> InputMatrix {
    let mut out = InputMatrix::zeros();
    for c in 0..2 {
        for i in 0..3 {
            let mut s = 0.0;
            for j in 0..5 {
                s += a[(i, j)] * m[(j, c)];
            }
            out[(i, c)] = s;
        }
        for i in 3..NX {
            let mut s = 0.0;
            for j in 3..NX {
                s += a[(i, j)] * m[(j, c)];
            }
            out[(i, c)] = s;
        }
    }
    out
}

impl PositionSensitivity {
    /// Zeros for horizon `h`.
    pub fn zeros(h: usize) -> PositionSensitivity {
        PositionSensitivity {
            horizon: h,
            blocks: vec![Matrix2::zeros(); h * h],
            constants: vec![Vector2::zeros(); h],
            speed_blocks: vec![Matrix2::zeros(); h * h],
            speed_constants: vec![Vector2::zeros(); h],
            work: vec![InputMatrix::zeros(); h],
        }
    }

    /// Builds G and g for the step models `steps` from x(0) = `x0`.
    pub fn build(steps: &[StepModel], x0: &State) -> PositionSensitivity {
        let mut s = PositionSensitivity::zeros(steps.len());
        s.rebuild(steps, x0);
        s
    }

    /// Rebuilds in place (no allocation when the horizon is unchanged).
    pub fn rebuild(&mut self, steps: &[StepModel], x0: &State) {
        let h = steps.len();
        if h != self.horizon {
            *self = PositionSensitivity::zeros(h);
        }
        let mut x = *x0;
        for (k, m) in steps.iter().enumerate() {
            x = m.a * x + m.e;
            self.constants[k] = Vector2::new(x[0], x[1]);
            self.speed_constants[k] = Vector2::new(x[3], x[4]);
            for j in 0..k {
                self.work[j] = a_times(&m.a, &self.work[j]);
            }
            self.work[k] = m.b;
            for j in 0..=k {
                self.blocks[k * h + j] = self.work[j].fixed_view::<2, 2>(0, 0).into();
                self.speed_blocks[k * h + j] = self.work[j].fixed_view::<2, 2>(3, 0).into();
            }
        }
    }

    /// Horizon H_p.
    pub fn horizon(&self) -> usize {
        self.horizon
    }

    /// G_kj (0-based steps, j <= k), the 2x2 map from u_j to p_k.
    pub fn block(&self, k: usize, j: usize) -> Matrix2<f64> {
        debug_assert!(j <= k);
        self.blocks[k * self.horizon + j]
    }

    /// The 2x2 map from u_j to (v_k, omega_k) (0-based steps, j <= k).
    pub fn speed_block(&self, k: usize, j: usize) -> Matrix2<f64> {
        debug_assert!(j <= k);
        self.speed_blocks[k * self.horizon + j]
    }

    /// (v_k, omega_k) for zero inputs (0-based).
    pub fn speed_constant(&self, k: usize) -> Vector2<f64> {
        self.speed_constants[k]
    }

    /// g_k (0-based), the position p_k for zero inputs.
    pub fn constant(&self, k: usize) -> Vector2<f64> {
        self.constants[k]
    }
}
