//! The time series of a run, at the inner-loop rate.
//!
//! A struct of typed columns, not a `Vec` of samples: a figure or a metric reads one signal over
//! the whole run as a contiguous slice (a panel's series, a peak), and 2e6 samples of ~25 `f64`
//! pack without per-sample padding. Signals that come as one group per tick from one source (the
//! outer loop's [`Telemetry`]) are stored as one typed value per sample. [`super::columns`] lists
//! every signal with its name, unit and accessor; the CSV and the run figures read them there.

use super::Outcome;
use crate::control::{Command, Telemetry};
use crate::model::SlipTelemetry;
use crate::plant::{Measurement, PlantEvent};

/// Time series at the inner-loop rate, plus events and the outcome.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Record {
    /// Time, s.
    pub t: Vec<f64>,
    /// Axle-centre x, m.
    pub x: Vec<f64>,
    /// Axle-centre y, m.
    pub y: Vec<f64>,
    /// Heading, rad.
    pub theta: Vec<f64>,
    /// Speed, m/s.
    pub v: Vec<f64>,
    /// Yaw rate, rad/s.
    pub omega: Vec<f64>,
    /// Commanded speed, m/s.
    pub v_c: Vec<f64>,
    /// Commanded yaw rate, rad/s.
    pub omega_c: Vec<f64>,
    /// Right armature voltage applied, V.
    pub e_r: Vec<f64>,
    /// Left armature voltage applied, V.
    pub e_l: Vec<f64>,
    /// Right armature current, A.
    pub i_r: Vec<f64>,
    /// Left armature current, A.
    pub i_l: Vec<f64>,
    /// Larger friction use of the two wheels (NaN when the plant cannot tell).
    pub friction_use: Vec<f64>,
    /// Speed the inner loop was fed (the wheel encoders' or the body's, per the feedback), m/s.
    pub v_meas: Vec<f64>,
    /// Yaw rate the inner loop was fed, rad/s.
    pub omega_meas: Vec<f64>,
    /// Lateral velocity of the axle centre in the body frame after the last contact solve of
    /// the previous plant step, m/s (0 on the plants whose wheels cannot slip).
    pub lateral_slip: Vec<f64>,
    /// Right wheel: r omega_w minus its contact point's forward speed, m/s (0 where it cannot
    /// slip).
    pub wheel_slip_r: Vec<f64>,
    /// Left wheel: r omega_w minus its contact point's forward speed, m/s.
    pub wheel_slip_l: Vec<f64>,
    /// Normal load on the right wheel, N (NaN when the plant does not compute it).
    pub normal_load_r: Vec<f64>,
    /// Normal load on the left wheel, N.
    pub normal_load_l: Vec<f64>,
    /// Normal load on the caster, N.
    pub normal_load_caster: Vec<f64>,
    /// True where a wheel's force lay on its friction cone in the previous plant step.
    pub sliding: Vec<bool>,
    /// True where a driven wheel's balance asked for a negative load in the previous plant step.
    pub wheel_lift: Vec<bool>,
    /// True where the inner loop's output was clamped by the supply.
    pub saturated: Vec<bool>,
    /// The battery's terminal voltage, V (empty without a battery).
    pub supply_voltage: Vec<f64>,
    /// Charge drawn from the battery since the start, A h (empty without a battery).
    pub charge_used_ah: Vec<f64>,
    /// The outer loop's telemetry, held between outer ticks: empty while it has reported
    /// nothing ([`Telemetry::None`]), else one per sample ([`Telemetry::None`] before its first
    /// report). Wall-clock timings are not telemetry: the same scene records the same values.
    pub telemetry: Vec<Telemetry>,
    /// True at the inner samples where the outer loop ran (its tick instants).
    pub outer_tick: Vec<bool>,
    /// Plant events.
    pub events: Vec<PlantEvent>,
    /// How the run ended.
    pub outcome: Option<Outcome>,
}

impl Record {
    /// An empty record with room for `n` samples in every per-sample column.
    // The room only saves reallocations: a column without it grows as it is pushed to and
    // holds the same samples.
    pub fn with_capacity(n: usize) -> Record {
        let f = || Vec::with_capacity(n);
        let b = || Vec::with_capacity(n);
        Record {
            t: f(),
            x: f(),
            y: f(),
            theta: f(),
            v: f(),
            omega: f(),
            v_c: f(),
            omega_c: f(),
            e_r: f(),
            e_l: f(),
            i_r: f(),
            i_l: f(),
            friction_use: f(),
            v_meas: f(),
            omega_meas: f(),
            lateral_slip: f(),
            wheel_slip_r: f(),
            wheel_slip_l: f(),
            normal_load_r: f(),
            normal_load_l: f(),
            normal_load_caster: f(),
            sliding: b(),
            wheel_lift: b(),
            saturated: b(),
            supply_voltage: Vec::new(),
            charge_used_ah: Vec::new(),
            telemetry: Vec::new(),
            outer_tick: b(),
            events: Vec::new(),
            outcome: None,
        }
    }

    /// The instants at which the outer loop ran, s.
    pub fn outer_tick_times(&self) -> Vec<f64> {
        self.t
            .iter()
            .zip(&self.outer_tick)
            .filter(|(_, &tick)| tick)
            .map(|(&t, _)| t)
            .collect()
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Records `telemetry` for the sample just pushed; nothing while every report so far is
    /// [`Telemetry::None`].
    pub(crate) fn push_telemetry(&mut self, telemetry: Telemetry) {
        if self.telemetry.is_empty() {
            if telemetry == Telemetry::None {
                return;
            }
            self.telemetry = vec![Telemetry::None; self.t.len() - 1];
        }
        self.telemetry.push(telemetry);
    }

    /// The difference of the armature voltages e_r - e_l at sample `i`, V.
    pub fn delta_e_at(&self, i: usize) -> f64 {
        self.e_r[i] - self.e_l[i]
    }

    /// The inner loop's inputs and the plant's slip telemetry of the step that led to this sample.
    pub(crate) fn push_contact(&mut self, meas: (f64, f64), tel: Option<SlipTelemetry>) {
        self.v_meas.push(meas.0);
        self.omega_meas.push(meas.1);
        let nan = f64::NAN;
        let (lat, sr, sl, nr, nl, nc, sliding, lift) = match tel {
            Some(t) => (
                t.lateral_slip,
                t.wheel_slip[0],
                t.wheel_slip[1],
                t.loads.right,
                t.loads.left,
                t.loads.caster,
                t.on_cone[0] || t.on_cone[1],
                t.lifted[0] || t.lifted[1],
            ),
            None => (0.0, 0.0, 0.0, nan, nan, nan, false, false),
        };
        self.lateral_slip.push(lat);
        self.wheel_slip_r.push(sr);
        self.wheel_slip_l.push(sl);
        self.normal_load_r.push(nr);
        self.normal_load_l.push(nl);
        self.normal_load_caster.push(nc);
        self.sliding.push(sliding);
        self.wheel_lift.push(lift);
    }

    pub(crate) fn push(
        &mut self,
        m: &Measurement,
        cmd: Command,
        e: (f64, f64),
        fu: f64,
        sat: bool,
    ) {
        self.t.push(m.t);
        self.x.push(m.pose.x);
        self.y.push(m.pose.y);
        self.theta.push(m.pose.theta);
        self.v.push(m.v);
        self.omega.push(m.omega);
        self.v_c.push(cmd.v_c);
        self.omega_c.push(cmd.omega_c);
        self.e_r.push(e.0);
        self.e_l.push(e.1);
        self.i_r.push(m.i_r);
        self.i_l.push(m.i_l);
        self.friction_use.push(fu);
        self.saturated.push(sat);
    }
}
