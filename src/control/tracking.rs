//! The Lyapunov trajectory tracker of Section IV-A (eqs. 6-15).
//!
//! Errors in the leader's frame (eq. 6), the control law (eqs. 8-9)
//! v_c = v_r cos(theta_e) + k_x x_e, omega_c = omega_r + k_y v_r y_e + k_theta v_r sin(theta_e),
//! the gain design from (zeta_1, omega_n1, zeta_2, omega_n2, v_r, omega_r), the bandwidth
//! guidelines (14-15), and the linearised error dynamics (13).

use crate::control::{Command, OuterLoop, OuterStatus, Telemetry, TrackingTelemetry};
use crate::model::Pose;
use crate::plant::Measurement;
use crate::reference::Reference;
use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};

/// The tracker's gains.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackingGains {
    /// k_x, 1/s.
    pub k_x: f64,
    /// k_y, 1/m^2.
    pub k_y: f64,
    /// k_theta, 1/m.
    pub k_theta: f64,
}

/// The design parameters of the paper's gain guideline.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackingDesign {
    /// zeta_1 of the longitudinal (first-order) loop.
    pub zeta_1: f64,
    /// omega_n1, rad/s.
    pub omega_n1: f64,
    /// zeta_2 of the lateral (second-order) loop.
    pub zeta_2: f64,
    /// omega_n2, rad/s: the lateral bandwidth B_lat.
    pub omega_n2: f64,
    /// v_r the design assumes, m/s.
    pub v_r: f64,
    /// omega_r the design assumes, rad/s.
    pub omega_r: f64,
}

impl TrackingDesign {
    /// Gains by matching Phi(s) = (s + 2 zeta_1 omega_n1)(s^2 + 2 zeta_2 omega_n2 s + omega_n2^2):
    /// k_x = 2 zeta_1 omega_n1, k_y = (omega_n2^2 - omega_r^2)/v_r^2, k_theta = 2 zeta_2 omega_n2/v_r.
    pub fn gains(&self) -> TrackingGains {
        TrackingGains {
            k_x: 2.0 * self.zeta_1 * self.omega_n1,
            k_y: (self.omega_n2.powi(2) - self.omega_r.powi(2)) / self.v_r.powi(2),
            k_theta: 2.0 * self.zeta_2 * self.omega_n2 / self.v_r,
        }
    }

    /// Problems with the parameters, as (field, reason).
    pub fn validate(&self) -> Vec<(&'static str, String)> {
        let mut bad = Vec::new();
        for (f, v) in [
            ("zeta_1", self.zeta_1),
            ("omega_n1", self.omega_n1),
            ("zeta_2", self.zeta_2),
            ("omega_n2", self.omega_n2),
            ("v_r", self.v_r),
        ] {
            if !v.is_finite() || v <= 0.0 {
                bad.push((f, format!("must be finite and positive, got {v}")));
            }
        }
        if !self.omega_r.is_finite() {
            bad.push(("omega_r", "must be finite".into()));
        } else if self.omega_r.abs() >= self.omega_n2 {
            bad.push((
                "omega_r",
                format!(
                    "|omega_r| = {} must be below omega_n2 = {} or k_y is not positive",
                    self.omega_r.abs(),
                    self.omega_n2
                ),
            ));
        }
        bad
    }
}

impl TrackingGains {
    /// Problems with the gains, as (field, reason): each must be finite and positive.
    pub fn validate(&self) -> Vec<(&'static str, String)> {
        [
            ("k_x", self.k_x),
            ("k_y", self.k_y),
            ("k_theta", self.k_theta),
        ]
        .into_iter()
        .filter(|(_, v)| !v.is_finite() || *v <= 0.0)
        .map(|(f, v)| (f, format!("must be finite and positive, got {v}")))
        .collect()
    }

    /// The lateral bandwidth omega_n2 = sqrt(omega_r^2 + k_y v_r^2) these gains give.
    pub fn lateral_bandwidth(&self, v_r: f64, omega_r: f64) -> f64 {
        (omega_r * omega_r + self.k_y * v_r * v_r).sqrt()
    }

    /// The guideline warnings (eqs. 14-15) for an inner loop with bandwidths `b_v`, `b_omega`
    /// (rad/s): 0 < k_x < B_v/5 and 0 < omega_n2 < B_omega/5.
    pub fn guideline_warnings(
        &self,
        v_r: f64,
        omega_r: f64,
        b_v: f64,
        b_omega: f64,
    ) -> Vec<String> {
        let mut w = Vec::new();
        if !(self.k_x > 0.0 && self.k_x < b_v / 5.0) {
            w.push(format!(
                "k_x = {:.3} 1/s breaks 0 < k_x < B_v/5 = {:.3} (eq. 14)",
                self.k_x,
                b_v / 5.0
            ));
        }
        let wn2 = self.lateral_bandwidth(v_r, omega_r);
        if !(wn2 > 0.0 && wn2 < b_omega / 5.0) {
            w.push(format!(
                "omega_n2 = {wn2:.3} rad/s breaks 0 < omega_n2 < B_omega/5 = {:.3} (eq. 15)",
                b_omega / 5.0
            ));
        }
        w
    }

    /// The linearised error dynamics of eq. (13) at (v_r, omega_r).
    pub fn error_dynamics(&self, v_r: f64, omega_r: f64) -> Matrix3<f64> {
        Matrix3::new(
            -self.k_x,
            omega_r,
            0.0,
            -omega_r,
            0.0,
            v_r,
            0.0,
            -self.k_y * v_r,
            -self.k_theta * v_r,
        )
    }

    /// Coefficients (a_2, a_1, a_0) of det(sI - A) = s^3 + a_2 s^2 + a_1 s + a_0 for eq. (13).
    pub fn characteristic_polynomial(&self, v_r: f64, omega_r: f64) -> (f64, f64, f64) {
        let (kx, ky, kt) = (self.k_x, self.k_y, self.k_theta);
        (
            kx + kt * v_r,
            ky * v_r * v_r + kt * kx * v_r + omega_r * omega_r,
            kx * ky * v_r * v_r + kt * v_r * omega_r * omega_r,
        )
    }
}

/// Tracking errors (x_e, y_e, theta_e) in the leader's frame, eq. (6) (the heading error wrapped
/// to (-pi, pi]).
pub fn tracking_errors(leader: &Pose, robot: &Pose) -> (f64, f64, f64) {
    let (dx, dy) = (leader.x - robot.x, leader.y - robot.y);
    let (s, c) = robot.theta.sin_cos();
    let dth = leader.theta - robot.theta;
    let wrapped = dth.sin().atan2(dth.cos());
    (c * dx + s * dy, -s * dx + c * dy, wrapped)
}

/// The control law of eqs. (8-9).
pub fn tracking_command(
    g: &TrackingGains,
    errors: (f64, f64, f64),
    v_r: f64,
    omega_r: f64,
) -> Command {
    let (xe, ye, te) = errors;
    Command {
        v_c: v_r * te.cos() + g.k_x * xe,
        omega_c: omega_r + g.k_y * v_r * ye + g.k_theta * v_r * te.sin(),
    }
}

/// The tracker as an outer loop: follows `reference` from t = 0 and finishes at its end.
#[derive(Clone, Debug)]
pub struct TrackingController {
    reference: Reference,
    gains: TrackingGains,
    last: TrackingTelemetry,
    end_time: f64,
}

impl TrackingController {
    /// A tracker of `reference` with `gains`.
    pub fn new(reference: Reference, gains: TrackingGains) -> TrackingController {
        let end_time = reference.duration();
        TrackingController {
            reference,
            gains,
            last: TrackingTelemetry::default(),
            end_time,
        }
    }
}

impl OuterLoop for TrackingController {
    fn command(&mut self, m: &Measurement) -> Command {
        let leader = self.reference.leader(m.t);
        let errors = tracking_errors(&leader.pose, &m.pose);
        self.last = TrackingTelemetry {
            x_ref: leader.pose.x,
            y_ref: leader.pose.y,
            theta_ref: leader.pose.theta,
            x_e: errors.0,
            y_e: errors.1,
            theta_e: errors.2,
        };
        tracking_command(&self.gains, errors, leader.v_r, leader.omega_r)
    }

    fn telemetry(&self) -> Telemetry {
        Telemetry::Tracking(self.last)
    }

    fn status(&self, m: &Measurement) -> OuterStatus {
        if m.t >= self.end_time {
            OuterStatus::Finished
        } else {
            OuterStatus::Running
        }
    }
}
