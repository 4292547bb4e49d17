//! Real-robot sensing and actuation effects around any plant: wheel encoders of finite
//! resolution with a noisy reading, a delay between computing a voltage and applying it, PWM
//! drivers of finite resolution, and a battery whose voltage sags under load.
//!
//! They are a [`Plant`] wrapping the real one ([`EffectsPlant`]), because they sit between the
//! controllers and the body exactly where the [`Plant`] interface does: voltages go in through
//! the delay line, the supply clamp of the battery and the PWM levels before they reach the inner
//! plant; the wheel speeds come out of the encoders. So the same effects act on every plant, and
//! the controllers cannot tell them from the plant (they never know which plant they drive).
//! The outer loop's compute delay is not a plant effect: the simulation loop holds the command
//! back ([`crate::sim::SimConfig::compute_delay_steps`]).
//!
//! The wrapper works on the inner clock: the simulation loop steps the plant exactly
//! `substeps` times per inner sample with the sample's voltages, so every `substeps`-th step
//! starts a sample. There the delay line takes the new voltages and gives out the ones computed
//! `actuation_delay_steps` samples before, and after the sample's last step the encoders latch.
//!
//! No plant exposes wheel angles, so the wrapper integrates each wheel's spin rate
//! (`Measurement::wheel_speed_r/l`) over every plant step by the trapezoid rule: the error is
//! of order dt^3 times the wheel's jerk per step, far below one tick (2 pi / 4096 = 1.5 mrad).
//! Adding angles to the three plants would have meant three integrators for one reader.

mod battery;
mod delay;
mod encoder;
mod pwm;
mod rng;
mod spec;

pub use battery::Battery;
pub use delay::DelayLine;
pub use encoder::Encoder;
pub use pwm::{clamp_to, quantize};
pub use rng::{NormalStream, StreamId};
pub use spec::{BatterySpec, EffectsSpec, StepDelay};

use super::{ContactForces, Measurement, Plant, PlantEvent};
use crate::model::SlipTelemetry;
use crate::robot::Robot;

/// The battery as the record sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SupplyState {
    /// Terminal voltage at the last current drawn, V.
    pub voltage: f64,
    /// Charge drawn since full, A h.
    pub charge_used_ah: f64,
}

/// A plant with sensing and actuation effects.
pub struct EffectsPlant {
    inner: Box<dyn Plant>,
    robot: Robot,
    substeps: usize,
    /// Plant steps taken in the present inner sample.
    step_in_sample: usize,
    /// Time since the sample began, s.
    sample_time: f64,
    actuation: DelayLine<(f64, f64)>,
    /// The voltages the delay line gave out for this sample, V.
    held: (f64, f64),
    pwm_bits: Option<u32>,
    /// The supply without a battery (the robot file's `supply_voltage`), V.
    fixed_supply: Option<f64>,
    battery: Option<Battery>,
    /// Right and left.
    encoders: Option<[Encoder; 2]>,
}

/// The battery current of the two H-bridges: each connects its armature to the battery with the
/// polarity of its voltage, so it draws sgn(e) i (i_r + i_l when both drive forward;
/// a wheel driven backwards draws too, a braking one gives back, an idle bridge, e = 0, draws
/// nothing). The full armature current is drawn whatever the duty cycle, as in Gazebo's
/// LinearBatteryPlugin: this over-states the drain at a partial duty.
pub fn bridge_current((e_r, e_l): (f64, f64), (i_r, i_l): (f64, f64)) -> f64 {
    let sgn = |e: f64| {
        if e > 0.0 {
            1.0
        } else if e < 0.0 {
            -1.0
        } else {
            0.0
        }
    };
    sgn(e_r) * i_r + sgn(e_l) * i_l
}

impl EffectsPlant {
    /// `inner` (built for [`EffectsSpec::plant_robot`]) with the plant-side effects of `spec`,
    /// for `robot` (the robot file's, for its supply) stepped `substeps` times per inner sample
    /// at `inner_rate_hz`. The delay line starts full of the voltages that hold the inner
    /// plant's present motion (0 V at rest), the encoders at the present wheel speeds.
    pub fn new(
        inner: Box<dyn Plant>,
        robot: &Robot,
        spec: &EffectsSpec,
        inner_rate_hz: f64,
        substeps: usize,
    ) -> EffectsPlant {
        let m = inner.measurement();
        let steps = StepDelay::new(spec.actuation_delay, inner_rate_hz).steps;
        let fill = m.steady_voltages(robot);
        let encoders = spec.encoder_ticks_per_rev.map(|ticks| {
            let enc = |id, speed| {
                Encoder::new(
                    ticks,
                    spec.encoder_noise_ticks,
                    NormalStream::new(spec.seed, id),
                    speed,
                )
            };
            [
                enc(StreamId::EncoderRight, m.wheel_speed_r),
                enc(StreamId::EncoderLeft, m.wheel_speed_l),
            ]
        });
        EffectsPlant {
            inner,
            robot: robot.clone(),
            substeps: substeps.max(1),
            step_in_sample: 0,
            sample_time: 0.0,
            actuation: DelayLine::new(steps, fill),
            held: fill,
            pwm_bits: spec.pwm_bits,
            fixed_supply: robot.motor.supply_voltage,
            battery: spec.battery.map(Battery::new),
            encoders,
        }
    }

    /// The supply the drivers switch for voltages `e` at the present currents, V (`None`: no
    /// supply limit).
    fn supply_for(&self, e: (f64, f64), m: &Measurement) -> Option<f64> {
        match &self.battery {
            Some(b) => Some(b.terminal_voltage(bridge_current(e, (m.i_r, m.i_l)))),
            None => self.fixed_supply,
        }
    }

    /// The voltages the drivers put out for the demand `e` on `supply`.
    fn drive(&self, e: f64, supply: Option<f64>) -> f64 {
        match (supply, self.pwm_bits) {
            (Some(s), Some(bits)) => quantize(e, s, bits),
            (Some(s), None) => clamp_to(e, s.max(0.0)),
            (None, _) => e,
        }
    }

    /// The battery, if the robot has one.
    pub fn battery_model(&self) -> Option<&Battery> {
        self.battery.as_ref()
    }

    /// The encoders (right, left), if the wheel speeds come from ticks.
    pub fn encoders(&self) -> Option<&[Encoder; 2]> {
        self.encoders.as_ref()
    }
}

impl Plant for EffectsPlant {
    fn name(&self) -> &'static str {
        self.inner.name()
    }

    fn step(&mut self, e_r: f64, e_l: f64, dt: f64) {
        if self.step_in_sample == 0 {
            self.held = self.actuation.push((e_r, e_l));
            self.sample_time = 0.0;
        }
        let m0 = self.inner.measurement();
        let supply = self.supply_for(self.held, &m0);
        let e = (
            self.drive(self.held.0, supply),
            self.drive(self.held.1, supply),
        );
        self.inner.step(e.0, e.1, dt);
        let m1 = self.inner.measurement();
        if let Some(b) = self.battery.as_mut() {
            let i0 = bridge_current(e, (m0.i_r, m0.i_l));
            let i1 = bridge_current(e, (m1.i_r, m1.i_l));
            b.draw(0.5 * (i0 + i1), dt);
        }
        self.sample_time += dt;
        self.step_in_sample = (self.step_in_sample + 1) % self.substeps;
        if let Some([r, l]) = self.encoders.as_mut() {
            r.advance(0.5 * (m0.wheel_speed_r + m1.wheel_speed_r) * dt);
            l.advance(0.5 * (m0.wheel_speed_l + m1.wheel_speed_l) * dt);
            if self.step_in_sample == 0 {
                r.latch(self.sample_time);
                l.latch(self.sample_time);
            }
        }
    }

    fn measurement(&self) -> Measurement {
        self.inner.measurement()
    }

    fn contact_forces(&self) -> Option<ContactForces> {
        self.inner.contact_forces()
    }

    /// (v, omega) from the encoders' wheel speeds, r (w_r + w_l)/2 and r (w_r - w_l)/d_w; the
    /// inner plant's own without encoders.
    fn encoder_motion(&self) -> (f64, f64) {
        match &self.encoders {
            Some([r, l]) => {
                let (wr, wl) = (r.speed(), l.speed());
                let rad = self.robot.wheel_radius;
                (
                    rad * (wr + wl) * 0.5,
                    rad * (wr - wl) / self.robot.wheel_separation,
                )
            }
            None => self.inner.encoder_motion(),
        }
    }

    fn slip_telemetry(&self) -> Option<SlipTelemetry> {
        self.inner.slip_telemetry()
    }

    fn drain_events(&mut self) -> Vec<PlantEvent> {
        self.inner.drain_events()
    }

    /// Sets the inner plant's motion, refills the delay line with the voltages that hold it and
    /// restarts the encoders at its wheel speeds (a robot that was already running).
    fn set_motion(&mut self, v: f64, omega: f64, i_r: f64, i_l: f64) {
        self.inner.set_motion(v, omega, i_r, i_l);
        let m = self.inner.measurement();
        let fill = m.steady_voltages(&self.robot);
        self.actuation.fill(fill);
        self.held = fill;
        if let Some([r, l]) = self.encoders.as_mut() {
            r.restart(m.wheel_speed_r);
            l.restart(m.wheel_speed_l);
        }
    }

    fn supply(&self) -> Option<SupplyState> {
        self.battery.as_ref().map(|b| SupplyState {
            voltage: b.voltage(),
            charge_used_ah: b.charge_used_ah(),
        })
    }
}

/// `plant` with the plant-side effects of `spec` (see [`EffectsPlant::new`]), or `plant` itself
/// when they change nothing (the run is then bit for bit the run without effects).
pub fn with_effects(
    plant: Box<dyn Plant>,
    robot: &Robot,
    spec: &EffectsSpec,
    inner_rate_hz: f64,
    substeps: usize,
) -> Box<dyn Plant> {
    if spec.plant_side_off(inner_rate_hz) {
        plant
    } else {
        Box::new(EffectsPlant::new(
            plant,
            robot,
            spec,
            inner_rate_hz,
            substeps,
        ))
    }
}
