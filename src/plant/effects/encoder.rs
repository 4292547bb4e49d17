//! A quadrature wheel encoder read as a motor driver reads it: an integer count of the ticks
//! passed, latched once per inner-loop sample, and the wheel speed from the difference of two
//! latched counts.
//!
//! count = floor(angle ticks / 2 pi), plus a Gaussian reading error of standard deviation
//! `noise_ticks` (the jitter of the latch instant against the tick edges; it is not rounded, so a
//! small error is not lost to rounding); speed = (reading_k - reading_{k-1}) 2 pi / (ticks dt).
//! Without noise the speed is the wheel's mean speed over the sample to within one tick:
//! |speed - (angle_k - angle_{k-1}) / dt| < 2 pi / (ticks dt).

use super::rng::NormalStream;
use std::f64::consts::TAU;

/// One wheel's encoder.
#[derive(Clone, Debug)]
pub struct Encoder {
    ticks_per_rev: f64,
    noise_ticks: f64,
    noise: NormalStream,
    /// The wheel angle, rad (integrated by the owner through [`Encoder::advance`]).
    angle: f64,
    /// The last latched reading, ticks.
    reading: f64,
    /// The speed computed at the last latch, rad/s.
    speed: f64,
}

impl Encoder {
    /// An encoder of `ticks_per_rev` ticks a revolution with a reading error of standard
    /// deviation `noise_ticks` drawn from `noise`, on a wheel at angle 0 turning at `speed`
    /// (rad/s, reported until the first latch).
    pub fn new(ticks_per_rev: u64, noise_ticks: f64, noise: NormalStream, speed: f64) -> Encoder {
        let mut e = Encoder {
            ticks_per_rev: ticks_per_rev as f64,
            noise_ticks,
            noise,
            angle: 0.0,
            reading: 0.0,
            speed,
        };
        e.reading = e.read();
        e
    }

    /// The whole ticks passed at wheel angle `angle` (rad): floor(angle ticks / 2 pi).
    pub fn count_at(&self, angle: f64) -> f64 {
        (angle * self.ticks_per_rev / TAU).floor()
    }

    /// The count now with its reading error, ticks (draws from the noise stream only when the
    /// error is on).
    fn read(&mut self) -> f64 {
        let count = self.count_at(self.angle);
        if self.noise_ticks > 0.0 {
            count + self.noise_ticks * self.noise.next_normal()
        } else {
            count
        }
    }

    /// Turns the wheel by `d_angle` rad.
    pub fn advance(&mut self, d_angle: f64) {
        self.angle += d_angle;
    }

    /// Latches a reading `dt` seconds after the previous one and returns the speed the driver
    /// computes from the two, rad/s.
    pub fn latch(&mut self, dt: f64) -> f64 {
        let reading = self.read();
        self.speed = (reading - self.reading) * TAU / (self.ticks_per_rev * dt);
        self.reading = reading;
        self.speed
    }

    /// Restarts the count from the present angle and reports `speed` until the next latch (a
    /// driver started on a wheel already turning).
    pub fn restart(&mut self, speed: f64) {
        self.reading = self.read();
        self.speed = speed;
    }

    /// The speed computed at the last latch, rad/s.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// The wheel angle, rad.
    pub fn angle(&self) -> f64 {
        self.angle
    }
}
