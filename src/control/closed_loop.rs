//! The inner (v, omega) closed loop in continuous time: the LPV plant of eq. (3) under the
//! decentralised PI controller with roll-off, commands (v_c, omega_c) in, (v, omega) out.
//!
//! State order (the paper's x_d = [x_p x_k], eq. 5 and the last 8 states of eq. 16):
//! (v, omega, i_r, i_l, x1_v, x2_v, x1_omega, x2_omega), where per channel x1 is the integral of
//! the error and x2 the roll-off output (the voltage e_bar or delta_e):
//! x1' = e, x2' = p (g (e + z x1) - x2).

use super::pi::PiGains;
use crate::model::LpvPlant;
use nalgebra::{SMatrix, SVector};

/// x' = A x + B u_c + E, y = C x, for the 8-state inner closed loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InnerClosedLoop {
    /// A_cl (8x8).
    pub a: SMatrix<f64, 8, 8>,
    /// B_cl (8x2), inputs (v_c, omega_c).
    pub b: SMatrix<f64, 8, 2>,
    /// C_cl (2x8), outputs (v, omega).
    pub c: SMatrix<f64, 2, 8>,
    /// Affine term E_cl = (E_p, 0).
    pub e: SVector<f64, 8>,
}

impl InnerClosedLoop {
    /// Closes the loop of `plant` with `gains`.
    pub fn new(plant: &LpvPlant, gains: &PiGains) -> InnerClosedLoop {
        let mut a = SMatrix::<f64, 8, 8>::zeros();
        let mut b = SMatrix::<f64, 8, 2>::zeros();
        a.fixed_view_mut::<4, 4>(0, 0).copy_from(&plant.a);
        let p = gains.rolloff;
        for k in 0..2 {
            let (g, z) = gains.channel(k);
            let (i1, i2) = (4 + 2 * k, 5 + 2 * k);
            // The controller output x2 drives the plant input k.
            for row in 0..4 {
                a[(row, i2)] = plant.b[(row, k)];
            }
            a[(i1, k)] = -1.0;
            b[(i1, k)] = 1.0;
            a[(i2, k)] = -p * g;
            a[(i2, i1)] = p * g * z;
            a[(i2, i2)] = -p;
            b[(i2, k)] = p * g;
        }
        let mut e = SVector::<f64, 8>::zeros();
        e.fixed_rows_mut::<4>(0).copy_from(&plant.e);
        let mut c = SMatrix::<f64, 2, 8>::zeros();
        c[(0, 0)] = 1.0;
        c[(1, 1)] = 1.0;
        InnerClosedLoop { a, b, c, e }
    }

    /// Closed-loop poles (eigenvalues of A_cl).
    pub fn poles(&self) -> Vec<nalgebra::Complex<f64>> {
        self.a.complex_eigenvalues().iter().copied().collect()
    }

    /// True when every closed-loop pole has a negative real part.
    pub fn is_stable(&self) -> bool {
        // `<` and `<=` differ only for a real part of exactly 0.0, which the eigenvalue solver
        // does not return even for a marginal loop (zero gains leave the error integrators
        // uncoupled, eigenvalue 0 in exact arithmetic: computed -5.8e-13 and +7.1e-16 for
        // table I at (2, 1.2)).
        self.poles().iter().all(|p| p.re < 0.0)
    }
}

/// The discrete inner closed loop of eq. (5): x_d(k+1) = A_d x_d(k) + B_d u_c(k) + E_d,
/// y_d = C_d x_d, with commands held over the sample (zero-order hold, exact for held commands)
/// or by Tustin's method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiscreteInnerLoop {
    /// A_d (8x8).
    pub a: SMatrix<f64, 8, 8>,
    /// B_d (8x2).
    pub b: SMatrix<f64, 8, 2>,
    /// C_d (2x8).
    pub c: SMatrix<f64, 2, 8>,
    /// E_d (8).
    pub e: SVector<f64, 8>,
    /// Sample time, s.
    pub dt: f64,
}

impl InnerClosedLoop {
    /// The closed loop as a continuous state-space system (v_c, omega_c) -> (v, omega), without
    /// the affine term.
    pub fn to_state_space(&self) -> crate::linear::StateSpace {
        use nalgebra::DMatrix;
        crate::linear::StateSpace {
            a: DMatrix::from_column_slice(8, 8, self.a.as_slice()),
            b: DMatrix::from_column_slice(8, 2, self.b.as_slice()),
            c: DMatrix::from_column_slice(2, 8, self.c.as_slice()),
            d: DMatrix::zeros(2, 2),
            dt: None,
        }
    }

    /// Eq. (5) at sample time `dt` by `method` (`Zoh` or `Tustin`).
    pub fn discretize(
        &self,
        dt: f64,
        method: crate::linear::C2dMethod,
    ) -> Result<DiscreteInnerLoop, crate::linear::LinearError> {
        use nalgebra::{DMatrix, DVector};
        let (ad, bd, ed) = crate::linear::c2d_affine(
            &DMatrix::from_column_slice(8, 8, self.a.as_slice()),
            &DMatrix::from_column_slice(8, 2, self.b.as_slice()),
            &DVector::from_column_slice(self.e.as_slice()),
            dt,
            method,
        )?;
        Ok(DiscreteInnerLoop {
            a: SMatrix::from_column_slice(ad.as_slice()),
            b: SMatrix::from_column_slice(bd.as_slice()),
            c: self.c,
            e: SVector::from_column_slice(ed.as_slice()),
            dt,
        })
    }
}
