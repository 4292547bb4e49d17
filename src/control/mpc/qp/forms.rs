//! The three forms of the QP (26): the same function of the inputs, three choices of variables.
//!
//! Every form writes Clarabel's data (P upper triangle, q, A, b) through fixed-pattern
//! [`Patterned`] matrices, in the row order of [`RowLayout`]. The objective is the unhalved
//! J = sum dU' R dU + q_rho rho^2 + q_lin rho - f'p_H, so P holds 2 R and 2 q_rho.

use super::pattern::{Patterned, RowLayout};
use super::problem::QpProblem;
use crate::control::mpc::model::{Condensed, NU, NX};
use crate::control::mpc::sensitivity::PositionSensitivity;
use nalgebra::DVector;

/// The QP data being assembled.
pub(crate) struct Assembly {
    /// P (upper triangle).
    pub p: Patterned,
    /// A.
    pub a: Patterned,
    /// q.
    pub q: Vec<f64>,
    /// b.
    pub b: Vec<f64>,
    /// The row layout.
    pub rows: RowLayout,
}

/// The rows shared by the forms whose inputs are absolute variables (sparse and lifted):
/// P and q of the rate penalty (block tridiagonal in u), the input limits, the slack row,
/// with input `c` of step `k` at column `ui(k, c)` and rho at column `rho`.
fn absolute_input_rows(
    asm: &mut Assembly,
    prob: &QpProblem,
    ui: impl Fn(usize, usize) -> usize,
    rho: usize,
) {
    let h = prob.horizon();
    let w = &prob.weights;
    asm.p.begin();
    for k in 0..h {
        for c in 0..NU {
            let rc = w.r[c];
            let diag = if k + 1 < h { 4.0 * rc } else { 2.0 * rc };
            if k > 0 {
                asm.p.push(ui(k - 1, c), ui(k, c), -2.0 * rc);
            }
            asm.p.push(ui(k, c), ui(k, c), diag);
        }
    }
    slack_objective(asm, prob, rho);
    asm.p.finish();
    asm.q.iter_mut().for_each(|v| *v = 0.0);
    for c in 0..NU {
        asm.q[ui(0, c)] = -2.0 * w.r[c] * prob.u0[c];
    }
    slack_linear_terms(asm, prob, rho);
    let l = asm.rows;
    for k in 0..h {
        let limits = [(w.v_max, -w.v_min), (w.omega_max, -w.omega_min)];
        for (c, (hi, neg_lo)) in limits.into_iter().enumerate() {
            asm.a.push(l.input(k, c, false), ui(k, c), 1.0);
            asm.b[l.input(k, c, false)] = hi;
            asm.a.push(l.input(k, c, true), ui(k, c), -1.0);
            asm.b[l.input(k, c, true)] = neg_lo;
        }
    }
    slack_rows(asm, rho);
}

/// P's entries of the slacks from column `rho` on: 2 q_rho for each border slack, 2 w for each
/// friction-circle excess (they follow the border slacks).
fn slack_objective(asm: &mut Assembly, prob: &QpProblem, rho: usize) {
    let l = asm.rows;
    for i in 0..l.slacks {
        asm.p.push(rho + i, rho + i, 2.0 * prob.weights.q_rho);
    }
    let w = prob.grip.as_ref().map_or(0.0, |g| g.weight);
    for k in 0..l.grips {
        let c = rho + l.slacks + k;
        asm.p.push(c, c, 2.0 * w);
    }
}

/// q's entries of the slacks: q_lin for each border slack, w for each friction-circle excess.
fn slack_linear_terms(asm: &mut Assembly, prob: &QpProblem, rho: usize) {
    let l = asm.rows;
    for i in 0..l.slacks {
        asm.q[rho + i] = prob.weights.q_rho_linear;
    }
    let w = prob.grip.as_ref().map_or(0.0, |g| g.weight);
    for k in 0..l.grips {
        asm.q[rho + l.slacks + k] = w;
    }
}

/// The rows rho_i >= 0 and sigma_k >= 0.
fn slack_rows(asm: &mut Assembly, rho: usize) {
    let l = asm.rows;
    for i in 0..l.slacks {
        asm.a.push(l.slack_of(i), rho + i, -1.0);
        asm.b[l.slack_of(i)] = 0.0;
    }
    for k in 0..l.grips {
        asm.a.push(l.grip_excess(k), rho + l.slacks + k, -1.0);
        asm.b[l.grip_excess(k)] = 0.0;
    }
}

/// Border and trust-region rows on position variables: the x, y of step `k` at columns
/// `pi(k, 0)`, `pi(k, 1)`.
fn position_rows(
    asm: &mut Assembly,
    prob: &QpProblem,
    pi: impl Fn(usize, usize) -> usize,
    rho: usize,
) {
    let l = asm.rows;
    for k in 0..prob.horizon() {
        let n = prob.normals[k];
        let (left, right) = (l.border(k, 0), l.border(k, 1));
        let rk = rho + l.slack_index(k);
        asm.a.push(left, pi(k, 0), n.x);
        asm.a.push(left, pi(k, 1), n.y);
        asm.a.push(left, rk, -1.0);
        asm.b[left] = prob.left_bound[k];
        asm.a.push(right, pi(k, 0), -n.x);
        asm.a.push(right, pi(k, 1), -n.y);
        asm.a.push(right, rk, -1.0);
        asm.b[right] = -prob.right_bound[k];
        for c in 0..2 {
            let p = prob.p_ref[k][c];
            asm.a.push(l.trust(k, c, false), pi(k, c), 1.0);
            asm.b[l.trust(k, c, false)] = p + prob.weights.trust_region;
            asm.a.push(l.trust(k, c, true), pi(k, c), -1.0);
            asm.b[l.trust(k, c, true)] = prob.weights.trust_region - p;
        }
    }
}

/// Sparse form: z = (x_1..x_H, u_1..u_H, rho), the dynamics (16) as 11H equality rows.
pub(crate) fn build_sparse(asm: &mut Assembly, prob: &QpProblem) {
    let h = prob.horizon();
    let xi = |k: usize, i: usize| NX * k + i;
    let ui = |k: usize, c: usize| NX * h + NU * k + c;
    let rho = (NX + NU) * h;
    asm.a.begin();
    absolute_input_rows(asm, prob, ui, rho);
    asm.q[xi(h - 1, 0)] = -prob.progress_dir.x;
    asm.q[xi(h - 1, 1)] = -prob.progress_dir.y;
    for (k, m) in prob.steps.iter().enumerate() {
        let ax0 = m.a * prob.x0;
        for i in 0..NX {
            let row = NX * k + i;
            asm.a.push(row, xi(k, i), 1.0);
            if k > 0 {
                for j in kin_pattern(i) {
                    asm.a.push(row, xi(k - 1, j), -m.a[(i, j)]);
                }
            }
            if i >= 3 {
                for c in 0..NU {
                    asm.a.push(row, ui(k, c), -m.b[(i, c)]);
                }
            }
            asm.b[row] = m.e[i] + if k == 0 { ax0[i] } else { 0.0 };
        }
    }
    position_rows(asm, prob, xi, rho);
    asm.a.finish();
}

/// Lifted form: z = (u_1..u_H, p_1..p_H, rho) with the predicted positions as variables tied
/// to the inputs by 2H dense equality rows p_k - sum_j G_kj u_j = g_k (the x/y rows of the
/// prediction, [`PositionSensitivity`]); every border row then has 3 nonzeros.
pub(crate) fn build_lifted(asm: &mut Assembly, prob: &QpProblem, sens: &mut PositionSensitivity) {
    let h = prob.horizon();
    let ui = |k: usize, c: usize| NU * k + c;
    let pi = |k: usize, c: usize| NU * h + NU * k + c;
    let rho = 2 * NU * h;
    sens.rebuild(&prob.steps, &prob.x0);
    asm.a.begin();
    absolute_input_rows(asm, prob, ui, rho);
    asm.q[pi(h - 1, 0)] = -prob.progress_dir.x;
    asm.q[pi(h - 1, 1)] = -prob.progress_dir.y;
    for k in 0..h {
        for c in 0..2 {
            let row = 2 * k + c;
            asm.a.push(row, pi(k, c), 1.0);
            for j in 0..=k {
                let g = sens.block(k, j);
                asm.a.push(row, ui(j, 0), -g[(c, 0)]);
                asm.a.push(row, ui(j, 1), -g[(c, 1)]);
            }
            asm.b[row] = sens.constant(k)[c];
        }
    }
    position_rows(asm, prob, pi, rho);
    super::grip::grip_rows(asm, prob, sens, ui, rho + asm.rows.slacks);
    super::grip::terminal_row(asm, prob, sens, ui);
    asm.a.finish();
}

/// Condensed form (eqs. 17, 18, 22, 23, 26): z = (dU, rho), every row dense in dU.
pub(crate) fn build_condensed(
    asm: &mut Assembly,
    prob: &QpProblem,
    condensed: &mut Condensed,
    bconst: &mut DVector<f64>,
) {
    let h = prob.horizon();
    let w = &prob.weights;
    let rho = NU * h;
    condensed.rebuild(&prob.steps);
    let z = &condensed.z;
    *bconst = condensed.constant(&prob.x0, &prob.u0);
    asm.p.begin();
    for k in 0..h {
        for c in 0..NU {
            asm.p.push(NU * k + c, NU * k + c, 2.0 * w.r[c]);
        }
    }
    slack_objective(asm, prob, rho);
    asm.p.finish();
    let (xr, yr) = (NX * (h - 1), NX * (h - 1) + 1);
    let f = prob.progress_dir;
    for j in 0..NU * h {
        asm.q[j] = -(f.x * z[(xr, j)] + f.y * z[(yr, j)]);
    }
    slack_linear_terms(asm, prob, rho);
    asm.a.begin();
    let l = asm.rows;
    for k in 0..h {
        let (xr, yr) = (NX * k, NX * k + 1);
        let n = prob.normals[k];
        let nb = n.x * bconst[xr] + n.y * bconst[yr];
        // The columns of du_0..du_k; the last block is zero, as B has no x, y rows (eq. 16):
        // the positions of step k do not depend on du_k.
        let ncols = NU * (k + 1);
        for (side, sign) in [(0, 1.0), (1, -1.0)] {
            let row = l.border(k, side);
            for j in 0..ncols {
                asm.a
                    .push(row, j, sign * (n.x * z[(xr, j)] + n.y * z[(yr, j)]));
            }
            asm.a.push(row, rho + l.slack_index(k), -1.0);
            asm.b[row] = if side == 0 {
                prob.left_bound[k] - nb
            } else {
                -prob.right_bound[k] + nb
            };
        }
        for c in 0..2 {
            let r = NX * k + c;
            let p = prob.p_ref[k][c];
            for (lower, sign) in [(false, 1.0), (true, -1.0)] {
                let row = l.trust(k, c, lower);
                for j in 0..ncols {
                    asm.a.push(row, j, sign * z[(r, j)]);
                }
                asm.b[row] = w.trust_region + sign * (p - bconst[r]);
            }
        }
        let limits = [(w.v_max, -w.v_min), (w.omega_max, -w.omega_min)];
        for (c, (hi, neg_lo)) in limits.into_iter().enumerate() {
            for (lower, sign, bound) in [
                (false, 1.0, hi - prob.u0[c]),
                (true, -1.0, neg_lo + prob.u0[c]),
            ] {
                let row = l.input(k, c, lower);
                for j in 0..=k {
                    asm.a.push(row, NU * j + c, sign);
                }
                asm.b[row] = bound;
            }
        }
    }
    slack_rows(asm, rho);
    asm.a.finish();
}

/// The state columns a kinematic row of A_k touches (x: x, theta, v; y: y, theta, v;
/// theta: theta, omega); the inner rows touch v..x2_omega.
fn kin_pattern(i: usize) -> std::ops::Range<usize> {
    match i {
        0 | 1 => 0..5, // x or y row: x, y, theta, v, omega (the other of x/y, and omega with
        // Euler kinematics, are structural zeros)
        2 => 2..5, // theta row: theta, v (zero), omega
        _ => 3..NX,
    }
}
