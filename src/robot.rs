//! Robot parameters (Table I of the paper), the constants derived from them, and their validation.
//!
//! A robot is read from a RON file (see [`crate::scene::load_robot`]); every field is in SI units.
//! The frame convention throughout: the body x axis points forward, the wheel axle lies along the
//! body y axis, and the c.g. of the base sits a distance `cg_offset` (d) ahead of the axle centre.

use serde::{Deserialize, Serialize};

mod derived;
pub use derived::{clip_message, limits, short, DerivedConstant};

/// The armature-controlled DC motor that drives each wheel through a gearbox.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Motor {
    /// Armature inductance l_a, H.
    pub inductance: f64,
    /// Armature resistance r_a, ohm.
    pub resistance: f64,
    /// Back-EMF constant k_b, V s/rad (motor side).
    pub back_emf_constant: f64,
    /// Torque constant k_t, N m/A (motor side).
    pub torque_constant: f64,
    /// Gear (down) ratio k_g, motor turns per wheel turn.
    pub gear_ratio: f64,
    /// Viscous damping beta, N m s, motor side (beta k_g^2 at the wheel).
    pub damping: f64,
    /// `Some(volts)` clamps each armature voltage to +-volts; `None` means no supply limit.
    pub supply_voltage: Option<f64>,
}

/// The floor contacts: where the passive caster sits, how much the floor grips the wheels, and
/// how high the c.g. is (for the load transfer). The physics plant uses all of it (Coulomb wheel
/// cones, normal loads); the model plants only report friction use. Defaults: the caster at the
/// chassis end on the c.g.'s side of the axle (x = +l/2 when d >= 0, -l/2 when d < 0, so that
/// the c.g. lies inside the support triangle), mu = 0.8 (rubber on a hard floor), c.g. height 0
/// (static loads), caster rolling resistance 0.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Contact {
    /// Longitudinal position of the caster in the body frame, m (forward positive). `None`: the
    /// chassis end on the c.g.'s side of the axle.
    #[serde(default)]
    pub caster_x: Option<f64>,
    /// Coulomb friction coefficient between the wheels and the floor: 0 (a frictionless floor)
    /// or in [0.001, 3] (`scene::ranges::FRICTION`).
    #[serde(default = "default_mu")]
    pub friction_coefficient: f64,
    /// Height of the whole robot's centre of mass above the floor, m (>= 0, below the chassis
    /// length): the quasi-static load transfer between axle and caster and between the wheels.
    #[serde(default)]
    pub cg_height: f64,
    /// Rolling resistance coefficient of the caster (>= 0): a force c_rr N_caster against the
    /// caster's velocity. The ideal swivel carries no other horizontal force.
    #[serde(default)]
    pub caster_rolling_resistance: f64,
}

fn default_mu() -> f64 {
    0.8
}

impl Default for Contact {
    fn default() -> Self {
        Contact {
            caster_x: None,
            friction_coefficient: default_mu(),
            cg_height: 0.0,
            caster_rolling_resistance: 0.0,
        }
    }
}

impl Contact {
    /// The invalid contact fields of a robot with chassis length `chassis_length` (m), with the
    /// reason (the caster position is checked by [`Robot::validate`], which knows the c.g.).
    pub fn validate(&self, chassis_length: f64) -> Vec<InvalidParameter> {
        let mut bad = Vec::new();
        let mu = self.friction_coefficient;
        if !mu.is_finite() || mu < 0.0 {
            bad.push(InvalidParameter {
                field: "contact.friction_coefficient".into(),
                reason: format!("must be finite and non-negative, got {mu}"),
            });
        }
        let h = self.cg_height;
        if !h.is_finite() || h < 0.0 {
            bad.push(InvalidParameter {
                field: "contact.cg_height".into(),
                reason: format!("must be finite and non-negative, got {h} m"),
            });
        } else if chassis_length.is_finite() && h >= chassis_length {
            bad.push(InvalidParameter {
                field: "contact.cg_height".into(),
                reason: format!(
                    "{h} m is not below the chassis length {chassis_length} m (a tower, not a \
                     rover: the quasi-static load transfer would not hold)"
                ),
            });
        }
        let crr = self.caster_rolling_resistance;
        if !crr.is_finite() || crr < 0.0 {
            bad.push(InvalidParameter {
                field: "contact.caster_rolling_resistance".into(),
                reason: format!("must be finite and non-negative, got {crr}"),
            });
        }
        bad
    }
}

/// A differential-drive robot: chassis, wheels and motors (Table I field names, SI units).
/// A robot file's values must also lie in the plausible ranges of [`crate::scene::ranges`]
/// (`docs/input-ranges.md`), checked when the file is read.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Robot {
    /// m_c, kg: mass of the base without wheels and motors.
    pub chassis_mass: f64,
    /// m_w, kg: mass of one wheel with its motor.
    pub wheel_mass: f64,
    /// I_w, kg m^2: wheel+motor inertia about the axle.
    pub wheel_inertia: f64,
    /// I, kg m^2: whole robot, about the vertical axis through the axle centre.
    pub yaw_inertia: f64,
    /// r, m: wheel radius.
    pub wheel_radius: f64,
    /// l, m: chassis length.
    pub chassis_length: f64,
    /// w, m: chassis width.
    pub chassis_width: f64,
    /// d_w, m: distance between the wheels.
    pub wheel_separation: f64,
    /// d, m: c.g. of the base ahead of the axle (negative: behind).
    pub cg_offset: f64,
    /// The motors (both identical).
    pub motor: Motor,
    /// Caster, friction and c.g. height: the floor contacts. Optional; see [`Contact`] for defaults.
    #[serde(default)]
    pub contact: Contact,
}

/// A parameter that fails validation: which field and why.
#[derive(Clone, Debug, PartialEq)]
pub struct InvalidParameter {
    /// Dotted field path, e.g. `motor.inductance`.
    pub field: String,
    /// What is wrong with it.
    pub reason: String,
}

impl Robot {
    /// The nominal robot of Table I (d = 0.025 m).
    pub fn table1() -> Robot {
        Robot {
            chassis_mass: 2.76,
            wheel_mass: 0.32,
            wheel_inertia: 1.67e-6,
            yaw_inertia: 0.0521,
            wheel_radius: 0.042,
            chassis_length: 0.28,
            chassis_width: 0.25,
            wheel_separation: 0.25,
            cg_offset: 0.025,
            motor: Motor {
                inductance: 1.729e-3,
                resistance: 3.01,
                back_emf_constant: 9.5e-3,
                torque_constant: 9.5e-3,
                gear_ratio: 50.0,
                damping: 3.29e-6,
                supply_voltage: None,
            },
            contact: Contact::default(),
        }
    }

    /// The same robot with its c.g. moved to `d` metres ahead of the axle.
    #[must_use]
    pub fn with_cg_offset(mut self, d: f64) -> Robot {
        self.cg_offset = d;
        self
    }

    /// Total mass m = m_c + 2 m_w, kg.
    pub fn total_mass(&self) -> f64 {
        self.chassis_mass + 2.0 * self.wheel_mass
    }

    /// m_hat = m + 2 I_w / r^2, kg: translational mass including the wheels' spin inertia.
    pub fn m_hat(&self) -> f64 {
        self.total_mass() + 2.0 * self.wheel_inertia / self.wheel_radius.powi(2)
    }

    /// I_hat = I + d_w^2 I_w / (2 r^2), kg m^2: yaw inertia including the wheels' spin inertia.
    pub fn i_hat(&self) -> f64 {
        self.yaw_inertia
            + self.wheel_separation.powi(2) * self.wheel_inertia / (2.0 * self.wheel_radius.powi(2))
    }

    /// Distance of the whole robot's centre of mass ahead of the axle centre, m: m_c d / m
    /// (the wheels and motors sit on the axle).
    pub fn com_offset(&self) -> f64 {
        self.chassis_mass * self.cg_offset / self.total_mass()
    }

    /// Caster position in the body frame, m (see [`Contact`] for the default).
    pub fn caster_x(&self) -> f64 {
        self.contact.caster_x.unwrap_or(if self.cg_offset >= 0.0 {
            0.5 * self.chassis_length
        } else {
            -0.5 * self.chassis_length
        })
    }

    /// Static normal loads (each wheel, caster) in N under gravity 9.81 m/s^2: moment balance
    /// of the c.g. (at [`Robot::com_offset`]) about the axle against the caster.
    pub fn static_normal_loads(&self) -> (f64, f64) {
        let weight = self.total_mass() * 9.81;
        let caster = weight * self.com_offset() / self.caster_x();
        (0.5 * (weight - caster), caster)
    }

    /// Every field that is not finite or is physically impossible, with the reason.
    pub fn validate(&self) -> Vec<InvalidParameter> {
        let mut bad = self.sign_violations();
        bad.extend(self.geometry_violations());
        bad.extend(self.contact.validate(self.chassis_length));
        bad.extend(self.caster_violation());
        if bad.is_empty() {
            bad.extend(self.derived_violations().into_iter().take(1));
        }
        if bad.is_empty() {
            bad.extend(self.inertia_floor_violation());
        }
        bad
    }

    /// Fields that must be finite and positive, or finite and non-negative.
    fn sign_violations(&self) -> Vec<InvalidParameter> {
        let mut bad = Vec::new();
        let mut positive = |field: &str, v: f64| {
            if !v.is_finite() {
                bad.push(InvalidParameter {
                    field: field.into(),
                    reason: format!("must be finite, got {}", short(v)),
                });
            } else if v <= 0.0 {
                bad.push(InvalidParameter {
                    field: field.into(),
                    reason: format!("must be positive, got {}", short(v)),
                });
            }
        };
        positive("chassis_mass", self.chassis_mass);
        positive("wheel_mass", self.wheel_mass);
        positive("wheel_inertia", self.wheel_inertia);
        positive("yaw_inertia", self.yaw_inertia);
        positive("wheel_radius", self.wheel_radius);
        positive("chassis_length", self.chassis_length);
        positive("chassis_width", self.chassis_width);
        positive("wheel_separation", self.wheel_separation);
        positive("motor.inductance", self.motor.inductance);
        positive("motor.resistance", self.motor.resistance);
        positive("motor.torque_constant", self.motor.torque_constant);
        positive("motor.gear_ratio", self.motor.gear_ratio);
        if let Some(v) = self.motor.supply_voltage {
            positive("motor.supply_voltage", v);
        }
        let mut non_negative = |field: &str, v: f64| {
            if !v.is_finite() || v < 0.0 {
                bad.push(InvalidParameter {
                    field: field.into(),
                    reason: format!("must be finite and non-negative, got {}", short(v)),
                });
            }
        };
        non_negative("motor.back_emf_constant", self.motor.back_emf_constant);
        non_negative("motor.damping", self.motor.damping);
        bad
    }

    /// The c.g. offset within the chassis, and the wheel separation not absurd.
    fn geometry_violations(&self) -> Vec<InvalidParameter> {
        let mut bad = Vec::new();
        if !self.cg_offset.is_finite() {
            bad.push(InvalidParameter {
                field: "cg_offset".into(),
                reason: format!("must be finite, got {}", short(self.cg_offset)),
            });
        } else if self.chassis_length.is_finite()
            && self.cg_offset.abs() > 0.5 * self.chassis_length
        {
            bad.push(InvalidParameter {
                field: "cg_offset".into(),
                reason: format!(
                    "|cg_offset| = {} m lies beyond the chassis (half length {} m)",
                    short(self.cg_offset.abs()),
                    short(0.5 * self.chassis_length)
                ),
            });
        }
        // Wheels outside the chassis footprint are allowed by some designs; the paper's robot
        // has d_w ~ w. We only reject absurd values (more than twice the width).
        if self.wheel_separation.is_finite()
            && self.chassis_width.is_finite()
            && self.wheel_separation > self.chassis_width + 1e-12
            && self.wheel_separation > 2.0 * self.chassis_width
        {
            bad.push(InvalidParameter {
                field: "wheel_separation".into(),
                reason: format!(
                    "{} m is more than twice the chassis width {} m",
                    short(self.wheel_separation),
                    short(self.chassis_width)
                ),
            });
        }
        bad
    }

    /// An explicit caster position: on the chassis, off the axle, and beyond the c.g.
    fn caster_violation(&self) -> Option<InvalidParameter> {
        let cx = self.contact.caster_x?;
        let reason = if !cx.is_finite() || cx.abs() > 0.5 * self.chassis_length + 1e-12 {
            format!("must lie on the chassis (|x| <= l/2), got {}", short(cx))
        } else if cx.abs() < 1e-9 {
            "the caster cannot sit on the axle".into()
        } else if !(0.0..1.0).contains(&(self.com_offset() / cx)) {
            format!(
                "the c.g. ({} m ahead of the axle) must lie between the axle and the caster, or \
                 the robot tips over",
                short(self.com_offset())
            )
        } else {
            return None;
        };
        Some(InvalidParameter {
            field: "contact.caster_x".into(),
            reason,
        })
    }

    /// The yaw inertia about the axle must be at least the parallel-axis part m_c d^2 of the
    /// base plus the wheel masses at +-d_w/2: otherwise the inertia about the c.g. would be
    /// negative.
    fn inertia_floor_violation(&self) -> Option<InvalidParameter> {
        let floor = self.chassis_mass * self.cg_offset.powi(2)
            + 2.0 * self.wheel_mass * (0.5 * self.wheel_separation).powi(2);
        (self.yaw_inertia <= floor).then(|| InvalidParameter {
            field: "yaw_inertia".into(),
            reason: format!(
                "{} kg m^2 is not above m_c d^2 + 2 m_w (d_w/2)^2 = {} kg m^2",
                short(self.yaw_inertia),
                short(floor)
            ),
        })
    }
}
