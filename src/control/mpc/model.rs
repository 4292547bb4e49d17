//! The 11-state prediction model of eq. (16) and its condensed form, eq. (17).
//!
//! State x = (x, y, theta, v, omega, i_r, i_l, x1_v, x2_v, x1_omega, x2_omega): the pose of the
//! kinematics (eq. 1) followed by the 8 states of the inner closed loop (eq. 5, the order of
//! [`InnerClosedLoop`]). Input u = (v_c, omega_c). One step k (from x_{k-1} to x_k, input u_k
//! held over dt):
//!
//! A_k = [[A_K, 0] + B_K M_p; [0, A_d]], B_k = [0; B_d], E_k = [E_K; E_d],
//!
//! with (A_K, B_K, E_K) the Euler-discretised kinematics linearised about the operating heading
//! and speed, and (A_d, B_d, E_d) the inner closed loop linearised about the operating (v, omega)
//! and discretised over dt (ZOH by default, Tustin selectable, or any [`InnerDiscretizer`]).

use crate::control::{InnerClosedLoop, PiGains};
use crate::model::{LpvKinematics, LpvPlant};
use crate::robot::Robot;
use nalgebra::{DMatrix, DVector, SMatrix, SVector, Vector2};

/// Number of prediction-model states.
pub const NX: usize = 11;
/// Number of inputs (v_c, omega_c).
pub const NU: usize = 2;

/// An 11-vector.
pub type State = SVector<f64, NX>;
/// An 11x11 matrix.
pub type StateMatrix = SMatrix<f64, NX, NX>;
/// An 11x2 matrix.
pub type InputMatrix = SMatrix<f64, NX, NU>;

/// A discrete inner closed loop x_d(k+1) = A_d x_d(k) + B_d u_c(k) + E_d (eq. 5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiscreteInner {
    /// A_d (8x8).
    pub a: SMatrix<f64, 8, 8>,
    /// B_d (8x2).
    pub b: SMatrix<f64, 8, 2>,
    /// E_d (8).
    pub e: SVector<f64, 8>,
}

/// How the continuous inner closed loop is discretised.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum InnerMethod {
    /// Zero-order hold, exact for commands held over the period (the default):
    /// [A_d B_d E_d] from e^{[A B E; 0 0 0] dt}, computed by [`zoh_structured`].
    #[default]
    Zoh,
    /// Trapezoidal (Tustin) integration of the held-command system:
    /// A_d = (I - A dt/2)^-1 (I + A dt/2), B_d = (I - A dt/2)^-1 B dt, E_d likewise. Caution: at
    /// dt = 1/15 s the armature pole (about -1740 1/s) maps near -1, so the current states ring
    /// from step to step in the prediction.
    Tustin,
    /// Forward Euler (for tests only: unstable at the MPC's dt for this stiff loop).
    Euler,
}

/// ZOH of the inner loop through the full augmented exponential e^{[A B E; 0 0 0] dt}
/// ([`crate::linear::expm`], Higham's scaling and squaring on the 11x11 matrix). The
/// reference for [`zoh_structured`]; non-finite data give a NaN result.
pub fn zoh_by_expm(cl: &InnerClosedLoop, dt: f64) -> DiscreteInner {
    let mut m = DMatrix::<f64>::zeros(11, 11);
    m.view_mut((0, 0), (8, 8)).copy_from(&(cl.a * dt));
    m.view_mut((0, 8), (8, 2)).copy_from(&(cl.b * dt));
    m.view_mut((0, 10), (8, 1)).copy_from(&(cl.e * dt));
    match crate::linear::expm(&m) {
        Ok(phi) => DiscreteInner {
            a: phi.fixed_view::<8, 8>(0, 0).into(),
            b: phi.fixed_view::<8, 2>(0, 8).into(),
            e: phi.fixed_view::<8, 1>(0, 10).into(),
        },
        Err(_) => DiscreteInner {
            a: SMatrix::repeat(f64::NAN),
            b: SMatrix::repeat(f64::NAN),
            e: SVector::repeat(f64::NAN),
        },
    }
}

/// ZOH of the inner loop exploiting the augmented matrix's three zero rows: with
/// M = [X W; 0 0] (X = A dt, W = [B E] dt), e^M = [e^X, S W; 0, I] where
/// S = sum_{k>=0} X^k / (k+1)!. Scaling and squaring on the pair (Phi, Psi) = (e^X, S W):
/// X is scaled by 2^-s so that its 1-norm (largest absolute column sum) is at most 1/4, the
/// pair is evaluated by a degree-16 Taylor series in Horner form (truncation below
/// 0.25^17 / 17! ~ 2e-25 relative), and squared s times with (Phi, Psi) -> (Phi^2, Phi Psi +
/// Psi). Only 8x8 and 8x3 products.
pub fn zoh_structured(cl: &InnerClosedLoop, dt: f64) -> DiscreteInner {
    let x = cl.a * dt;
    let mut w = SMatrix::<f64, 8, 3>::zeros();
    w.fixed_view_mut::<8, 2>(0, 0).copy_from(&(cl.b * dt));
    w.fixed_view_mut::<8, 1>(0, 2).copy_from(&(cl.e * dt));
    let norm = x.abs().row_sum().max();
    // Bounded: a non-finite or huge norm gives at most 1100 squarings (then the result is NaN
    // or infinite, which the MPC reports as a divergence). A norm of at most 0.25 needs no
    // squaring.
    let squarings = if norm.is_finite() && norm > 0.25 {
        ((norm / 0.25).log2().ceil() as u32).min(1100)
    } else if norm.is_finite() {
        0
    } else {
        return DiscreteInner {
            a: SMatrix::repeat(f64::NAN),
            b: SMatrix::repeat(f64::NAN),
            e: SVector::repeat(f64::NAN),
        };
    };
    let scale = 0.5f64.powi(squarings as i32);
    let xs = x * scale;
    let ws = w * scale;
    let id = SMatrix::<f64, 8, 8>::identity();
    // S = I + X/2! + X^2/3! + ... = I + X/2 (I + X/3 (I + ...)).
    let mut s = id;
    for k in (2..=17).rev() {
        s = id + xs * s / k as f64;
    }
    let mut phi = id + xs * s;
    let mut psi = s * ws;
    for _ in 0..squarings {
        psi = phi * psi + psi;
        phi = phi * phi;
    }
    DiscreteInner {
        a: phi,
        b: psi.fixed_view::<8, 2>(0, 0).into(),
        e: psi.fixed_view::<8, 1>(0, 2).into(),
    }
}

/// Discretises the continuous inner closed loop over `dt`.
pub fn discretize_inner(cl: &InnerClosedLoop, dt: f64, method: InnerMethod) -> DiscreteInner {
    match method {
        InnerMethod::Zoh => zoh_structured(cl, dt),
        InnerMethod::Tustin => {
            let id = SMatrix::<f64, 8, 8>::identity();
            let lhs = id - cl.a * (0.5 * dt);
            let lu = lhs.lu();
            let a = lu.solve(&(id + cl.a * (0.5 * dt))).unwrap_or(id);
            let b = lu.solve(&(cl.b * dt)).unwrap_or_else(SMatrix::zeros);
            let e = lu.solve(&(cl.e * dt)).unwrap_or_else(SVector::zeros);
            DiscreteInner { a, b, e }
        }
        InnerMethod::Euler => DiscreteInner {
            a: SMatrix::<f64, 8, 8>::identity() + cl.a * dt,
            b: cl.b * dt,
            e: cl.e * dt,
        },
    }
}

/// Produces the discrete inner loop at an operating point (v, omega). The MPC asks one of these
/// for every step of the horizon; tests can plug in a simple one.
pub trait InnerDiscretizer: Send {
    /// (A_d, B_d, E_d) linearised at (v, omega), discretised over `dt`.
    fn discrete(&self, v: f64, omega: f64, dt: f64) -> DiscreteInner;
}

/// The robot's LPV plant (eq. 3) under the PI gains, discretised by `method`.
#[derive(Clone, Debug, PartialEq)]
pub struct LpvInner {
    /// The robot.
    pub robot: Robot,
    /// The inner-loop gains.
    pub gains: PiGains,
    /// The discretisation.
    pub method: InnerMethod,
}

impl LpvInner {
    /// The continuous closed loop at (v, omega).
    pub fn continuous(&self, v: f64, omega: f64) -> InnerClosedLoop {
        InnerClosedLoop::new(&LpvPlant::new(&self.robot, v, omega), &self.gains)
    }
}

impl InnerDiscretizer for LpvInner {
    fn discrete(&self, v: f64, omega: f64, dt: f64) -> DiscreteInner {
        discretize_inner(&self.continuous(v, omega), dt, self.method)
    }
}

/// One step of eq. (16): x_k = A x_{k-1} + B u_k + E.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepModel {
    /// A (11x11).
    pub a: StateMatrix,
    /// B (11x2).
    pub b: InputMatrix,
    /// E (11).
    pub e: State,
}

impl StepModel {
    /// Assembles eq. (16) from the kinematics and the discrete inner loop.
    pub fn assemble(kin: &LpvKinematics, inner: &DiscreteInner) -> StepModel {
        let mut a = StateMatrix::zeros();
        a.fixed_view_mut::<3, 3>(0, 0).copy_from(&kin.a);
        // B_K M_p: the kinematic inputs are the states v (3) and omega (4).
        a.fixed_view_mut::<3, 2>(0, 3).copy_from(&kin.b);
        a.fixed_view_mut::<8, 8>(3, 3).copy_from(&inner.a);
        let mut b = InputMatrix::zeros();
        b.fixed_view_mut::<8, 2>(3, 0).copy_from(&inner.b);
        let mut e = State::zeros();
        e.fixed_rows_mut::<3>(0).copy_from(&kin.e);
        e.fixed_rows_mut::<8>(3).copy_from(&inner.e);
        StepModel { a, b, e }
    }

    /// [`StepModel::linearize`] with the kinematics discretised by `method`.
    pub fn linearize_with(
        disc: &dyn InnerDiscretizer,
        theta: f64,
        v: f64,
        omega: f64,
        dt: f64,
        method: crate::model::KinematicsMethod,
    ) -> StepModel {
        StepModel::assemble(
            &LpvKinematics::with_method(theta, v, omega, dt, method),
            &disc.discrete(v, omega, dt),
        )
    }

    /// Linearises about heading `theta`, speed `v` (kinematics, the paper's Euler step) and
    /// (v, omega) (inner loop).
    pub fn linearize(
        disc: &dyn InnerDiscretizer,
        theta: f64,
        v: f64,
        omega: f64,
        dt: f64,
    ) -> StepModel {
        StepModel::assemble(
            &LpvKinematics::new(theta, v, dt),
            &disc.discrete(v, omega, dt),
        )
    }

    /// One step.
    pub fn step(&self, x: &State, u: &Vector2<f64>) -> State {
        self.a * x + self.b * u + self.e
    }
}

/// Forward simulation of eq. (16) step by step: returns x_1..x_H for inputs u_1..u_H.
pub fn simulate(steps: &[StepModel], x0: &State, u: &[Vector2<f64>]) -> Vec<State> {
    let mut x = *x0;
    steps
        .iter()
        .zip(u)
        .map(|(m, uk)| {
            x = m.step(&x, uk);
            x
        })
        .collect()
}

/// The condensed prediction of eq. (17), X = T x0 + V u0 + W + Z dU, and eq. (18),
/// U = I u0 + K dU, where dU = (du_1..du_H) and u_k = u0 + du_1 + ... + du_k.
#[derive(Clone, Debug, PartialEq)]
pub struct Condensed {
    /// Horizon H_p.
    pub horizon: usize,
    /// T (11H x 11).
    pub t: DMatrix<f64>,
    /// V (11H x 2).
    pub v: DMatrix<f64>,
    /// W (11H).
    pub w: DVector<f64>,
    /// Z (11H x 2H), block lower triangular.
    pub z: DMatrix<f64>,
}

impl Condensed {
    /// Empty matrices for horizon `h`.
    pub fn zeros(h: usize) -> Condensed {
        Condensed {
            horizon: h,
            t: DMatrix::zeros(NX * h, NX),
            v: DMatrix::zeros(NX * h, NU),
            w: DVector::zeros(NX * h),
            z: DMatrix::zeros(NX * h, NU * h),
        }
    }

    /// Builds the matrices from the step models (recursively: T_k = A_k T_{k-1},
    /// V_k = A_k V_{k-1} + B_k, W_k = A_k W_{k-1} + E_k, Z_{k,j} = A_k Z_{k-1,j} + B_k for j <= k).
    pub fn build(steps: &[StepModel]) -> Condensed {
        let mut c = Condensed::zeros(steps.len());
        c.rebuild(steps);
        c
    }

    /// Rebuilds in place (no allocation when the horizon is unchanged).
    pub fn rebuild(&mut self, steps: &[StepModel]) {
        let h = steps.len();
        if h != self.horizon {
            *self = Condensed::zeros(h);
        }
        self.z.fill(0.0);
        for (k, m) in steps.iter().enumerate() {
            let r = NX * k;
            if k == 0 {
                self.t.view_mut((0, 0), (NX, NX)).copy_from(&m.a);
                self.v.view_mut((0, 0), (NX, NU)).copy_from(&m.b);
                self.w.rows_mut(0, NX).copy_from(&m.e);
                self.z.view_mut((0, 0), (NX, NU)).copy_from(&m.b);
                continue;
            }
            let rp = r - NX;
            let tp: StateMatrix = self.t.fixed_view::<NX, NX>(rp, 0).into();
            self.t.fixed_view_mut::<NX, NX>(r, 0).copy_from(&(m.a * tp));
            let vp: InputMatrix = self.v.fixed_view::<NX, NU>(rp, 0).into();
            self.v
                .fixed_view_mut::<NX, NU>(r, 0)
                .copy_from(&(m.a * vp + m.b));
            let wp: State = self.w.fixed_rows::<NX>(rp).into();
            self.w.fixed_rows_mut::<NX>(r).copy_from(&(m.a * wp + m.e));
            for j in 0..k {
                let zp: InputMatrix = self.z.fixed_view::<NX, NU>(rp, NU * j).into();
                self.z
                    .fixed_view_mut::<NX, NU>(r, NU * j)
                    .copy_from(&(m.a * zp + m.b));
            }
            self.z.fixed_view_mut::<NX, NU>(r, NU * k).copy_from(&m.b);
        }
    }

    /// The constant term b = T x0 + V u0 + W.
    pub fn constant(&self, x0: &State, u0: &Vector2<f64>) -> DVector<f64> {
        &self.t * x0 + &self.v * u0 + &self.w
    }

    /// X = b + Z dU, as x_1..x_H.
    pub fn predict(&self, x0: &State, u0: &Vector2<f64>, du: &DVector<f64>) -> Vec<State> {
        let x = self.constant(x0, u0) + &self.z * du;
        (0..self.horizon)
            .map(|k| x.fixed_rows::<NX>(NX * k).into())
            .collect()
    }

    /// U = I u0 + K dU, as u_1..u_H.
    pub fn inputs(u0: &Vector2<f64>, du: &DVector<f64>) -> Vec<Vector2<f64>> {
        let mut u = *u0;
        (0..du.len() / NU)
            .map(|k| {
                u += Vector2::new(du[NU * k], du[NU * k + 1]);
                u
            })
            .collect()
    }
}
