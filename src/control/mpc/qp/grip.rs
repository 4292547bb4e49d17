//! The lifted form's optional rows: a soft friction circle per stage (a second-order cone) and
//! the terminal speed bound, both on the predicted (v, omega), which the lifted form does not
//! hold as variables: they are affine in the inputs, (v_k, omega_k) = c_k + sum_{j <= k} S_kj u_j
//! ([`PositionSensitivity::speed_block`]), so each row is dense in u_1..u_k.
//!
//! Stage k's cone (rows [`RowLayout::cone`]): s = b - A z in the second-order cone
//! {s_0 >= ||(s_1, s_2)||} with s_0 = a_max + sigma_k, s_1 = a_x, s_2 = a_y, where, with v~, omega~
//! the previous plan's values at the stage and differences over one step dt,
//! a_x = (v_k - v_{k-1}) / dt - d (2 omega~ omega_k - omega~^2),
//! a_y = v~ omega_k + omega~ v_k - v~ omega~ + d (omega_k - omega_{k-1}) / dt,
//! (v_0, omega_0) being x(0)'s. These are the c.g.'s body-frame accelerations: the axle
//! centre's (dv/dt, v omega) plus the c.g.'s rotation about it at distance d ahead of the axle,
//! (-d omega^2, d domega/dt), each linearised about the previous plan.
//!
//! [`RowLayout::cone`]: super::RowLayout::cone

use super::forms::Assembly;
use super::problem::QpProblem;
use crate::control::mpc::sensitivity::PositionSensitivity;
use nalgebra::Vector2;

/// An affine function c + sum_j g_j' u_j of the inputs u_0..u_k.
struct Affine {
    c: f64,
    g: Vec<Vector2<f64>>,
}

impl Affine {
    fn zero(n: usize) -> Affine {
        Affine {
            c: 0.0,
            g: vec![Vector2::zeros(); n],
        }
    }

    /// self += a * (row `r` of stage `k`'s speed map: 0 for v, 1 for omega).
    fn add_speed(&mut self, sens: &PositionSensitivity, k: usize, r: usize, a: f64) {
        self.c += a * sens.speed_constant(k)[r];
        for j in 0..=k {
            let s = sens.speed_block(k, j);
            self.g[j] += Vector2::new(s[(r, 0)], s[(r, 1)]) * a;
        }
    }
}

/// The friction-circle rows of every stage, the excess sigma_k at column `sigma + k`, input `c`
/// of step `j` at column `ui(j, c)`. Nothing when the problem has no circle.
pub(crate) fn grip_rows(
    asm: &mut Assembly,
    prob: &QpProblem,
    sens: &PositionSensitivity,
    ui: impl Fn(usize, usize) -> usize,
    sigma: usize,
) {
    let Some(g) = &prob.grip else {
        return;
    };
    let l = asm.rows;
    let inv_dt = 1.0 / g.dt;
    for k in 0..l.grips {
        let (vb, wb) = (g.v_ref[k], g.omega_ref[k]);
        let n = k + 1;
        let mut ax = Affine::zero(n);
        let mut ay = Affine::zero(n);
        ax.add_speed(sens, k, 0, inv_dt);
        ax.add_speed(sens, k, 1, -2.0 * g.d * wb);
        ax.c += g.d * wb * wb;
        ay.add_speed(sens, k, 1, vb + g.d * inv_dt);
        ay.add_speed(sens, k, 0, wb);
        ay.c -= vb * wb;
        if k == 0 {
            ax.c -= prob.x0[3] * inv_dt;
            ay.c -= g.d * prob.x0[4] * inv_dt;
        } else {
            ax.add_speed(sens, k - 1, 0, -inv_dt);
            ay.add_speed(sens, k - 1, 1, -g.d * inv_dt);
        }
        let r0 = l.cone(k);
        asm.a.push(r0, sigma + k, -1.0);
        asm.b[r0] = g.a_max;
        for (i, f) in [(1, &ax), (2, &ay)] {
            let row = r0 + i;
            for (j, gj) in f.g.iter().enumerate() {
                asm.a.push(row, ui(j, 0), -gj.x);
                asm.a.push(row, ui(j, 1), -gj.y);
            }
            asm.b[row] = f.c;
        }
    }
}

/// The row v_H <= terminal speed, when the problem has one.
pub(crate) fn terminal_row(
    asm: &mut Assembly,
    prob: &QpProblem,
    sens: &PositionSensitivity,
    ui: impl Fn(usize, usize) -> usize,
) {
    let Some(v_end) = prob.terminal_speed else {
        return;
    };
    let l = asm.rows;
    let k = l.horizon - 1;
    let mut v = Affine::zero(k + 1);
    v.add_speed(sens, k, 0, 1.0);
    let row = l.terminal_row();
    for (j, gj) in v.g.iter().enumerate() {
        asm.a.push(row, ui(j, 0), gj.x);
        asm.a.push(row, ui(j, 1), gj.y);
    }
    asm.b[row] = v_end - v.c;
}
