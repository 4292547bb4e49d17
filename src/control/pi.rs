//! The decentralised PI inner loop with roll-off (Section III):
//! K(s) = diag(g1 (s + z1)/s, g2 (s + z2)/s) * p/(s + p), from the (v, omega) errors to
//! (e_bar, delta_e), and its discrete implementation that turns measured (v, omega) and commanded
//! (v_c, omega_c) into the two armature voltages at the inner-loop rate.

use crate::linear::StateSpace;
use crate::model::voltages_from_average_difference;
use crate::robot::Robot;
use nalgebra::{DMatrix, Matrix2, Vector2};
use serde::{Deserialize, Serialize};

/// The gains of the two decentralised channels and the roll-off pole.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PiGains {
    /// g1, V per (m/s): proportional gain of the v channel (to e_bar).
    pub g1: f64,
    /// z1, rad/s: zero of the v channel.
    pub z1: f64,
    /// g2, V per (rad/s): proportional gain of the omega channel (to delta_e).
    pub g2: f64,
    /// z2, rad/s: zero of the omega channel.
    pub z2: f64,
    /// p, rad/s: the roll-off pole p/(s + p) on both channels (the paper: 100).
    #[serde(default = "default_rolloff")]
    pub rolloff: f64,
}

fn default_rolloff() -> f64 {
    100.0
}

impl PiGains {
    /// The paper's design D-I (for P1, d = +0.04 m).
    pub const D1: PiGains = PiGains {
        g1: 10.8,
        z1: 12.5,
        g2: 10.0,
        z2: 16.5,
        rolloff: 100.0,
    };
    /// The paper's design D-II (for P2, d = -0.04 m).
    pub const D2: PiGains = PiGains {
        g1: 10.8,
        z1: 12.5,
        g2: 8.5,
        z2: 3.5,
        rolloff: 100.0,
    };

    /// The problems with these gains (non-finite, non-positive), as (field, reason).
    pub fn validate(&self) -> Vec<(&'static str, String)> {
        let mut bad = Vec::new();
        for (name, v) in [
            ("g1", self.g1),
            ("z1", self.z1),
            ("g2", self.g2),
            ("z2", self.z2),
            ("rolloff", self.rolloff),
        ] {
            if !v.is_finite() || v <= 0.0 {
                bad.push((name, format!("must be finite and positive, got {v}")));
            }
        }
        bad
    }

    /// (g, z) of channel 0 (v) or 1 (omega).
    pub fn channel(&self, k: usize) -> (f64, f64) {
        if k == 0 {
            (self.g1, self.z1)
        } else {
            (self.g2, self.z2)
        }
    }
}

impl PiGains {
    /// The discrete controller [`PiController`] runs every `dt` seconds with `method`, as a
    /// discrete state space (sample time `dt`) from the errors (e_v, e_omega) to
    /// (e_bar, delta_e): 2 inputs, 2 outputs, 4 states ordered (x1_v, x2_v, x1_omega,
    /// x2_omega). The supply clamp and its anti-windup are not part of it (they are inactive
    /// while the voltages stay inside the supply).
    pub fn discrete_state_space(&self, dt: f64, method: Discretization) -> StateSpace {
        let mut a = DMatrix::zeros(4, 4);
        let mut b = DMatrix::zeros(4, 2);
        let mut c = DMatrix::zeros(2, 4);
        let mut d = DMatrix::zeros(2, 2);
        for k in 0..2 {
            let (g, z) = self.channel(k);
            let ch = DiscreteChannel::new(g, z, self.rolloff, dt, method);
            for i in 0..2 {
                for j in 0..2 {
                    a[(2 * k + i, 2 * k + j)] = ch.a[(i, j)];
                }
                b[(2 * k + i, k)] = ch.b[i];
                c[(k, 2 * k + i)] = ch.c[i];
            }
            d[(k, k)] = ch.d;
        }
        StateSpace {
            a,
            b,
            c,
            d,
            dt: Some(dt),
        }
    }
}

/// How the discrete controller is obtained from K(s).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Discretization {
    /// Bilinear (Tustin) transform, as the paper's text says.
    #[default]
    Tustin,
    /// Zero-order hold on the error.
    Zoh,
}

/// One channel of K(s) in state-space form: states (integral of the error, roll-off output),
/// x1' = e, x2' = p (g (e + z x1) - x2), u = x2.
fn channel_matrices(g: f64, z: f64, p: f64) -> (Matrix2<f64>, Vector2<f64>) {
    (
        Matrix2::new(0.0, 0.0, p * g * z, -p),
        Vector2::new(1.0, p * g),
    )
}

/// A discrete channel: x(k+1) = A x(k) + B e(k), u(k) = C x(k) + D e(k).
#[derive(Clone, Copy, Debug, PartialEq)]
struct DiscreteChannel {
    a: Matrix2<f64>,
    b: Vector2<f64>,
    c: Vector2<f64>,
    d: f64,
    x: Vector2<f64>,
}

impl DiscreteChannel {
    fn new(g: f64, z: f64, p: f64, dt: f64, method: Discretization) -> DiscreteChannel {
        let (a, b) = channel_matrices(g, z, p);
        let c = Vector2::new(0.0, 1.0);
        match method {
            Discretization::Tustin => {
                // A_d = (I - A dt/2)^-1 (I + A dt/2), B_d = (I - A dt/2)^-1 B dt,
                // C_d = C (I - A dt/2)^-1, D_d = C (I - A dt/2)^-1 B dt/2
                // (the realisation MATLAB's c2d(..., 'tustin') uses).
                let i = Matrix2::identity();
                let m = (i - a * (0.5 * dt))
                    .try_inverse()
                    .unwrap_or_else(Matrix2::identity);
                let ad = m * (i + a * (0.5 * dt));
                let bd = m * b * dt;
                let cd = (c.transpose() * m).transpose();
                let dd = (c.transpose() * m * b)[0] * 0.5 * dt;
                DiscreteChannel {
                    a: ad,
                    b: bd,
                    c: cd,
                    d: dd,
                    x: Vector2::zeros(),
                }
            }
            Discretization::Zoh => {
                // Exact ZOH of the 2x2 system: the integrator and the first-order roll-off.
                let e = (-p * dt).exp();
                let a21 = (1.0 - e) * g * z;
                let b1 = dt;
                // x2(k+1) = e x2 + (1-e) g e_k + g z [ (1-e) x1 + (dt - (1-e)/p) e_k ]
                let b2 = (1.0 - e) * g + g * z * (dt - (1.0 - e) / p);
                DiscreteChannel {
                    a: Matrix2::new(1.0, 0.0, a21, e),
                    b: Vector2::new(b1, b2),
                    c,
                    d: 0.0,
                    x: Vector2::zeros(),
                }
            }
        }
    }

    fn output(&self, e: f64) -> f64 {
        self.c.dot(&self.x) + self.d * e
    }

    fn update(&mut self, e: f64) {
        self.x = self.a * self.x + self.b * e;
    }
}

/// The inner loop as it runs in a simulation: measured (v, omega) and commanded (v_c, omega_c)
/// in, armature voltages (e_r, e_l) out, at a fixed rate. When the supply clamps a voltage, the
/// channel whose error pushes further into the limit does not integrate (conditional
/// integration anti-windup).
#[derive(Clone, Debug, PartialEq)]
pub struct PiController {
    gains: PiGains,
    dt: f64,
    method: Discretization,
    channels: [DiscreteChannel; 2],
    supply_voltage: Option<f64>,
    /// True when the last output was clamped by the supply.
    pub saturated: bool,
}

impl PiController {
    /// A controller for `robot` (for its supply clamp) running every `dt` seconds.
    pub fn new(robot: &Robot, gains: PiGains, dt: f64, method: Discretization) -> PiController {
        let ch = |k: usize| {
            let (g, z) = gains.channel(k);
            DiscreteChannel::new(g, z, gains.rolloff, dt, method)
        };
        PiController {
            gains,
            dt,
            method,
            channels: [ch(0), ch(1)],
            supply_voltage: robot.motor.supply_voltage,
            saturated: false,
        }
    }

    /// The gains in use.
    pub fn gains(&self) -> PiGains {
        self.gains
    }

    /// The sample time, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The discretisation method.
    pub fn method(&self) -> Discretization {
        self.method
    }

    /// Sets the controller states so that it outputs (e_bar, delta_e) at zero error (bumpless
    /// start at an equilibrium). Both realisations have a lower-triangular A_d with an
    /// integrator eigenvalue 1; the state is put on that eigenvector, scaled to the output.
    pub fn preload(&mut self, e_bar: f64, delta_e: f64) {
        for (ch, u) in self.channels.iter_mut().zip([e_bar, delta_e]) {
            let dir = Vector2::new(1.0, ch.a[(1, 0)] / (1.0 - ch.a[(1, 1)]));
            let scale = u / ch.c.dot(&dir);
            if scale.is_finite() {
                ch.x = dir * scale;
            }
        }
    }

    /// One sample: returns (e_r, e_l), clamped by the supply if it has a limit.
    pub fn voltages(&mut self, v: f64, omega: f64, v_c: f64, omega_c: f64) -> (f64, f64) {
        let err = [v_c - v, omega_c - omega];
        let demand = [
            self.channels[0].output(err[0]),
            self.channels[1].output(err[1]),
        ];
        let (er, el) = voltages_from_average_difference(demand[0], demand[1]);
        let (er_c, el_c) = match self.supply_voltage {
            Some(lim) => (er.clamp(-lim, lim), el.clamp(-lim, lim)),
            None => (er, el),
        };
        self.saturated = er_c != er || el_c != el;
        if !self.saturated {
            for (ch, e) in self.channels.iter_mut().zip(err) {
                ch.update(e);
            }
            return (er_c, el_c);
        }
        let achieved = [0.5 * (er_c + el_c), er_c - el_c];
        for k in 0..2 {
            let excess = demand[k] - achieved[k];
            // Integrate unless the output is limited and the error drives it further out.
            // The clamp is monotone and 1-Lipschitz, so `achieved[k]` lies between 0 and
            // `demand[k]`: `demand - achieved` and `demand + achieved` have the same sign, and the
            // two differ in this test only when the excess is within the tolerance (a wheel over
            // its limit by less than ~1e-12 V). The tolerance itself (`1e-12 * max(|d|, 1)`, a
            // relative rounding allowance; `>` or `>=` against it) decides only such excesses.
            let winding = excess.abs() > 1e-12 * demand[k].abs().max(1.0)
                && excess.signum() == err[k].signum();
            if !winding {
                self.channels[k].update(err[k]);
            }
        }
        (er_c, el_c)
    }
}
