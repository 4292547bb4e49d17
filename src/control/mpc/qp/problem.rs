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
    /// One border slack per stage (else one for the horizon, the paper's).
    pub per_stage_slack: bool,
    /// The friction circle per stage, when it is on.
    pub grip: Option<GripData>,
    /// Upper bound on the predicted speed at the last stage, m/s, when one is set.
    pub terminal_speed: Option<f64>,
}

/// The data of the friction circle ||(a_x, a_y)|| <= a_max + sigma_k (see
/// [`crate::control::mpc::GripLimit`]): the limit, the weight of the excess, the c.g. offset and
/// step, and the previous plan's (v, omega) at each stage, about which v omega and omega^2 are
/// linearised.
#[derive(Clone, Debug, PartialEq)]
pub struct GripData {
    /// fraction mu g (wheel share of the weight), m/s^2.
    pub a_max: f64,
    /// Weight of each stage's excess sigma_k (linear and quadratic).
    pub weight: f64,
    /// c.g. offset d ahead of the axle, m.
    pub d: f64,
    /// Step, s.
    pub dt: f64,
    /// v~ at stages 1..H, m/s.
    pub v_ref: Vec<f64>,
    /// omega~ at stages 1..H, rad/s.
    pub omega_ref: Vec<f64>,
}

impl QpProblem {
    /// Horizon H_p.
    pub fn horizon(&self) -> usize {
        self.steps.len()
    }

    /// The optional parts of this problem.
    pub fn shape(&self) -> super::pattern::QpShape {
        super::pattern::QpShape {
            per_stage_slack: self.per_stage_slack,
            grip: self.grip.is_some(),
            terminal: self.terminal_speed.is_some(),
        }
    }

    /// The common objective (26a, unhalved): sum du'R du + q_rho rho^2 + q_lin rho - f'p_H,
    /// summed over the border slacks (one, or one per stage), plus w (sigma^2 + sigma) for each
    /// friction-circle excess.
    pub fn objective(&self, plan: &Plan) -> f64 {
        let mut j = 0.0;
        let mut prev = self.u0;
        for u in &plan.u {
            let d = u - prev;
            j += d.x * d.x * self.weights.r.x + d.y * d.y * self.weights.r.y;
            prev = *u;
        }
        let single = [plan.rho];
        let slacks: &[f64] = if plan.slacks.is_empty() {
            &single
        } else {
            &plan.slacks
        };
        for r in slacks {
            j += self.weights.q_rho * r * r + self.weights.q_rho_linear * r;
        }
        if let Some(g) = &self.grip {
            j += plan
                .grip_excess
                .iter()
                .map(|s| g.weight * (s * s + s))
                .sum::<f64>();
        }
        let last = plan.x[plan.x.len() - 1];
        j - self.progress_dir.dot(&Vector2::new(last[0], last[1]))
    }
}

/// A predicted plan: states x_1..x_H, inputs u_1..u_H, slacks.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Plan {
    /// Predicted states.
    pub x: Vec<State>,
    /// Inputs.
    pub u: Vec<Vector2<f64>>,
    /// The largest border slack rho (the only one with a shared slack).
    pub rho: f64,
    /// Every border slack (one, or one per stage); empty for a plan not from a solve.
    pub slacks: Vec<f64>,
    /// Each stage's friction-circle excess sigma_k, m/s^2; empty without the circle.
    pub grip_excess: Vec<f64>,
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
            slacks: self.slacks.clone(),
            grip_excess: self.grip_excess.clone(),
        }
    }
}
