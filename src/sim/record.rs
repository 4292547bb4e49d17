//! The time series of a run, at the inner-loop rate.

use super::Outcome;
use crate::control::Command;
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
    /// True where the inner loop's output was clamped by the supply.
    pub saturated: Vec<bool>,
    /// Outer-loop telemetry columns (name, values), held between outer ticks.
    pub extra: Vec<(String, Vec<f64>)>,
    /// True at the inner samples where the outer loop ran (its tick instants).
    pub outer_tick: Vec<bool>,
    /// Plant events.
    pub events: Vec<PlantEvent>,
    /// How the run ended.
    pub outcome: Option<Outcome>,
}

impl Record {
    /// The telemetry column `name`, if recorded.
    pub fn extra(&self, name: &str) -> Option<&[f64]> {
        self.extra
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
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

    pub(crate) fn push_telemetry(&mut self, telemetry: &[(&'static str, f64)]) {
        for (name, value) in telemetry {
            match self.extra.iter_mut().find(|(n, _)| n == name) {
                Some((_, col)) => col.push(*value),
                None => {
                    let mut col = vec![f64::NAN; self.t.len() - 1];
                    col.push(*value);
                    self.extra.push((name.to_string(), col));
                }
            }
        }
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
