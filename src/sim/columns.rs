//! Every signal of a [`Record`] a reader sees: its CSV column name, its unit and how to read it
//! from the record. [`COLUMNS`] is the CSV's header and column order; the run figures take their
//! series from the same constants, so a new signal is one constant and one entry in the list.

use super::Record;
use crate::control::{RacingTelemetry, Telemetry, TrackingTelemetry};
use std::borrow::Cow;

/// How a column's values are read from a record.
#[derive(Clone, Copy, Debug)]
pub enum Access {
    /// A stored column, present in every record.
    Stored(fn(&Record) -> &[f64]),
    /// A stored column that is empty when the plant does not have the signal (the battery's).
    Optional(fn(&Record) -> &[f64]),
    /// A value computed from each sample.
    Derived(fn(&Record, usize) -> f64),
    /// A flag per sample, as 1 (true) or 0.
    Flag(fn(&Record) -> &[bool]),
    /// A field of the tracker's telemetry: present when the tracker reported, NaN before.
    Tracking(fn(&TrackingTelemetry) -> f64),
    /// A field of the racing MPC's telemetry: present when the MPC reported, NaN before.
    Racing(fn(&RacingTelemetry) -> f64),
}

/// One signal of a record.
#[derive(Clone, Copy, Debug)]
pub struct Column {
    /// The CSV column name, also the figures' series label.
    pub name: &'static str,
    /// SI unit (`1` for a ratio or a flag, `count` for a count).
    pub unit: &'static str,
    /// How to read it.
    pub access: Access,
}

impl Column {
    /// The values of this signal in `r`, one per sample; `None` when `r` does not have it.
    pub fn values<'a>(&self, r: &'a Record) -> Option<Cow<'a, [f64]>> {
        let telemetry = |get: &dyn Fn(&Telemetry) -> Option<f64>| {
            r.telemetry.iter().any(|t| get(t).is_some()).then(|| {
                Cow::Owned(
                    r.telemetry
                        .iter()
                        .map(|t| get(t).unwrap_or(f64::NAN))
                        .collect(),
                )
            })
        };
        match self.access {
            Access::Stored(get) => Some(Cow::Borrowed(get(r))),
            Access::Optional(get) => Some(get(r)).filter(|c| !c.is_empty()).map(Cow::Borrowed),
            Access::Derived(get) => Some(Cow::Owned((0..r.len()).map(|i| get(r, i)).collect())),
            Access::Flag(get) => Some(Cow::Owned(
                get(r).iter().map(|&b| f64::from(u8::from(b))).collect(),
            )),
            Access::Tracking(get) => telemetry(&|t| t.tracking().map(get)),
            Access::Racing(get) => telemetry(&|t| t.racing().map(get)),
        }
    }

    /// [`Column::values`] as an owned series (empty when `r` does not have the signal).
    pub fn series(&self, r: &Record) -> Vec<f64> {
        self.values(r).map(Cow::into_owned).unwrap_or_default()
    }

    /// The axis label `name (unit)`.
    pub fn axis(&self) -> String {
        format!("{} ({})", self.name, self.unit)
    }
}

const fn stored(name: &'static str, unit: &'static str, get: fn(&Record) -> &[f64]) -> Column {
    Column {
        name,
        unit,
        access: Access::Stored(get),
    }
}

const fn tracking(
    name: &'static str,
    unit: &'static str,
    get: fn(&TrackingTelemetry) -> f64,
) -> Column {
    Column {
        name,
        unit,
        access: Access::Tracking(get),
    }
}

const fn racing(
    name: &'static str,
    unit: &'static str,
    get: fn(&RacingTelemetry) -> f64,
) -> Column {
    Column {
        name,
        unit,
        access: Access::Racing(get),
    }
}

/// Time.
pub const T: Column = stored("t", "s", |r| &r.t);
/// Axle-centre x.
pub const X: Column = stored("x", "m", |r| &r.x);
/// Axle-centre y.
pub const Y: Column = stored("y", "m", |r| &r.y);
/// Heading.
pub const THETA: Column = stored("theta", "rad", |r| &r.theta);
/// Speed.
pub const V: Column = stored("v", "m/s", |r| &r.v);
/// Yaw rate.
pub const OMEGA: Column = stored("omega", "rad/s", |r| &r.omega);
/// Commanded speed.
pub const V_C: Column = stored("v_c", "m/s", |r| &r.v_c);
/// Commanded yaw rate.
pub const OMEGA_C: Column = stored("omega_c", "rad/s", |r| &r.omega_c);
/// Right armature voltage.
pub const E_R: Column = stored("e_r", "V", |r| &r.e_r);
/// Left armature voltage.
pub const E_L: Column = stored("e_l", "V", |r| &r.e_l);
/// The voltage difference e_r - e_l (the paper's Delta e).
pub const DELTA_E: Column = Column {
    name: "delta_e",
    unit: "V",
    access: Access::Derived(Record::delta_e_at),
};
/// Right armature current.
pub const I_R: Column = stored("i_r", "A", |r| &r.i_r);
/// Left armature current.
pub const I_L: Column = stored("i_l", "A", |r| &r.i_l);
/// The larger friction use |F| / (mu N) of the two wheels (NaN when the plant cannot tell).
pub const FRICTION_USE: Column = stored("friction_use", "1", |r| &r.friction_use);
/// The speed the inner loop was fed.
pub const V_MEAS: Column = stored("v_meas", "m/s", |r| &r.v_meas);
/// The yaw rate the inner loop was fed.
pub const OMEGA_MEAS: Column = stored("omega_meas", "rad/s", |r| &r.omega_meas);
/// Lateral slip velocity of the axle centre.
pub const LATERAL_SLIP: Column = stored("lateral_slip", "m/s", |r| &r.lateral_slip);
/// Right wheel's longitudinal slip velocity.
pub const WHEEL_SLIP_R: Column = stored("wheel_slip_r", "m/s", |r| &r.wheel_slip_r);
/// Left wheel's longitudinal slip velocity.
pub const WHEEL_SLIP_L: Column = stored("wheel_slip_l", "m/s", |r| &r.wheel_slip_l);
/// Normal load on the right wheel.
pub const NORMAL_LOAD_R: Column = stored("normal_load_r", "N", |r| &r.normal_load_r);
/// Normal load on the left wheel.
pub const NORMAL_LOAD_L: Column = stored("normal_load_l", "N", |r| &r.normal_load_l);
/// Normal load on the caster.
pub const NORMAL_LOAD_CASTER: Column = stored("normal_load_caster", "N", |r| &r.normal_load_caster);
/// The battery's terminal voltage (only with a battery).
pub const SUPPLY_VOLTAGE: Column = Column {
    name: "supply_voltage",
    unit: "V",
    access: Access::Optional(|r| &r.supply_voltage),
};
/// Charge drawn from the battery (only with a battery).
pub const CHARGE_USED_AH: Column = Column {
    name: "charge_used_ah",
    unit: "A h",
    access: Access::Optional(|r| &r.charge_used_ah),
};
/// 1 at the samples where the outer loop ran.
pub const OUTER_TICK: Column = Column {
    name: "outer_tick",
    unit: "1",
    access: Access::Flag(|r| &r.outer_tick),
};
/// The tracker's leader x.
pub const X_REF: Column = tracking("x_ref", "m", |t| t.x_ref);
/// The tracker's leader y.
pub const Y_REF: Column = tracking("y_ref", "m", |t| t.y_ref);
/// The tracker's leader heading.
pub const THETA_REF: Column = tracking("theta_ref", "rad", |t| t.theta_ref);
/// Longitudinal tracking error.
pub const X_E: Column = tracking("x_e", "m", |t| t.x_e);
/// Lateral tracking error.
pub const Y_E: Column = tracking("y_e", "m", |t| t.y_e);
/// Heading error.
pub const THETA_E: Column = tracking("theta_e", "rad", |t| t.theta_e);
/// The MPC's progress along the centre line.
pub const MPC_PROGRESS: Column = racing("mpc_progress", "m", |t| t.progress);
/// The MPC's completed laps.
pub const MPC_LAPS: Column = racing("mpc_laps", "count", |t| t.laps as f64);
/// The MPC's QP failures so far.
pub const MPC_QP_FAILURES: Column = racing("mpc_qp_failures", "count", |t| t.qp_failures as f64);
/// Clarabel iterations of the MPC's last solve.
pub const MPC_ITERATIONS: Column = racing("mpc_iterations", "count", |t| f64::from(t.iterations));
/// Slack of the MPC's last accepted plan.
pub const MPC_RHO: Column = racing("mpc_rho", "m", |t| t.rho);
/// How far the chassis reaches beyond a border.
pub const MPC_OUTSIDE: Column = racing("mpc_outside", "m", |t| t.outside);

/// The CSV's columns, in order; a column the record does not have is left out.
pub const COLUMNS: &[Column] = &[
    T,
    X,
    Y,
    THETA,
    V,
    OMEGA,
    V_C,
    OMEGA_C,
    E_R,
    E_L,
    DELTA_E,
    I_R,
    I_L,
    FRICTION_USE,
    V_MEAS,
    OMEGA_MEAS,
    LATERAL_SLIP,
    WHEEL_SLIP_R,
    WHEEL_SLIP_L,
    NORMAL_LOAD_R,
    NORMAL_LOAD_L,
    NORMAL_LOAD_CASTER,
    SUPPLY_VOLTAGE,
    CHARGE_USED_AH,
    OUTER_TICK,
    X_REF,
    Y_REF,
    THETA_REF,
    X_E,
    Y_E,
    THETA_E,
    MPC_PROGRESS,
    MPC_LAPS,
    MPC_QP_FAILURES,
    MPC_ITERATIONS,
    MPC_RHO,
    MPC_OUTSIDE,
];
