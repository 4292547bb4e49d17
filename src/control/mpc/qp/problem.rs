//! The data of one step's QP (eq. 26) and the plan it produces, independent of the form.

use crate::control::mpc::model::{State, StepModel};
use nalgebra::Vector2;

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
    /// Lower bound on v_c, m/s (26c: v_max - epsilon; 0 without the speed band).
    pub v_min: f64,
    /// Upper bound on v_c, m/s (26c: v_max + epsilon; v_max without the speed band).
    pub v_max: f64,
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
