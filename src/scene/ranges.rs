//! The plausible range of every numeric input and the ceiling of every work knob, in one table
//! ([`ALL`]), each entry with the physical reason for its bounds. The validators of the input
//! files and of the command line check values against these entries where the value is parsed
//! (a refusal is an input error, exit status 2, naming the file, line:column, field and range);
//! `docs/input-ranges.md` is generated from this table ([`markdown`]).
//!
//! A range is not a hard limit: a deliberate study outside it (a "what if mu = 5") names the
//! entry with the global flag `--outside-range NAME` (repeatable), and every value let through
//! this way is reported on standard error. The hard checks (finite, sign, the derived
//! constants of [`crate::robot::limits`], the sample cap) still apply.

use std::collections::BTreeSet;
use std::sync::{Mutex, OnceLock};

/// What an entry bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A physical quantity: outside the range the input describes no robot, floor or task of
    /// this testbed.
    Plausible,
    /// A work knob: above the ceiling one run takes longer than its result is worth.
    Budget,
}

/// One row of the table: the admitted values of one input and why.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// The input's name, as written in the file (dotted from the file's outer struct) or as the
    /// flag; also the name `--outside-range` takes.
    pub name: &'static str,
    /// SI unit ("" for a pure number).
    pub unit: &'static str,
    /// Smallest admitted value (of the magnitude, when [`Range::magnitude`]).
    pub low: f64,
    /// Largest admitted value (of the magnitude, when [`Range::magnitude`]).
    pub high: f64,
    /// `low` itself is excluded.
    pub low_open: bool,
    /// Exactly 0 is also admitted, below `low` (an idealisation such as a frictionless floor).
    pub zero: bool,
    /// The bounds apply to |value| (either sign is admitted).
    pub magnitude: bool,
    /// Plausible range or work budget.
    pub kind: Kind,
    /// The physical reason for the bounds, one line.
    pub reason: &'static str,
}

impl Range {
    const fn closed(
        name: &'static str,
        unit: &'static str,
        low: f64,
        high: f64,
        reason: &'static str,
    ) -> Range {
        Range {
            name,
            unit,
            low,
            high,
            low_open: false,
            zero: false,
            magnitude: false,
            kind: Kind::Plausible,
            reason,
        }
    }

    const fn open_low(self) -> Range {
        Range {
            low_open: true,
            ..self
        }
    }

    const fn or_zero(self) -> Range {
        Range { zero: true, ..self }
    }

    const fn abs(self) -> Range {
        Range {
            magnitude: true,
            ..self
        }
    }

    const fn budget(self) -> Range {
        Range {
            kind: Kind::Budget,
            ..self
        }
    }

    /// Whether `v` lies in the range (NaN never does; -0.0 is not the admitted 0 of
    /// [`Range::zero`], which is written `0.0`).
    pub fn contains(&self, v: f64) -> bool {
        if v.is_nan() {
            return false;
        }
        let x = if self.magnitude { v.abs() } else { v };
        if self.zero && x == 0.0 && x.is_sign_positive() {
            return true;
        }
        let above_low = if self.low_open {
            x > self.low
        } else {
            x >= self.low
        };
        above_low && x <= self.high
    }

    /// The admitted values in words, e.g. `[0.001, 1000] kg`, `0 or [0.001, 3]`, `[-50, 50] m/s`
    /// (a bound on the magnitude).
    pub fn interval(&self) -> String {
        let num = |x: f64| crate::robot::short(x);
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        let lo = if self.low_open { "(" } else { "[" };
        let body = if self.magnitude && self.low == 0.0 && !self.low_open {
            format!("[-{h}, {h}]", h = num(self.high))
        } else if self.magnitude {
            format!("+-{lo}{}, {}]", num(self.low), num(self.high))
        } else {
            format!("{lo}{}, {}]", num(self.low), num(self.high))
        };
        if self.zero {
            format!("0 or {body}{unit}")
        } else {
            format!("{body}{unit}")
        }
    }

    /// Checks `v`: `Ok` inside the range, or outside it when `--outside-range` names this entry
    /// (reported on standard error once per entry); otherwise the message for the field.
    pub fn check(&self, v: f64) -> Result<(), String> {
        if self.contains(v) {
            return Ok(());
        }
        if v.is_finite() && overridden(self.name) {
            note_override(self, v);
            return Ok(());
        }
        Err(self.refusal(&crate::robot::short(v)))
    }

    /// [`Range::check`] for a count (an integer knob).
    pub fn check_count(&self, n: u64) -> Result<(), String> {
        if self.contains(n as f64) {
            return Ok(());
        }
        if overridden(self.name) {
            note_override(self, n as f64);
            return Ok(());
        }
        Err(self.refusal(&n.to_string()))
    }

    fn refusal(&self, got: &str) -> String {
        let what = match self.kind {
            Kind::Plausible => "plausible range",
            Kind::Budget => "work budget",
        };
        format!(
            "must be in {} ({what}: {}), got {got}; a deliberate study beyond it passes \
             `--outside-range {}`",
            self.interval(),
            self.reason,
            self.name
        )
    }
}

static OVERRIDES: OnceLock<BTreeSet<String>> = OnceLock::new();
static NOTED: Mutex<BTreeSet<&'static str>> = Mutex::new(BTreeSet::new());

fn overridden(name: &str) -> bool {
    OVERRIDES.get().is_some_and(|set| set.contains(name))
}

fn note_override(r: &Range, v: f64) {
    let mut noted = NOTED.lock().unwrap_or_else(|e| e.into_inner());
    if noted.insert(r.name) {
        eprintln!(
            "note: `{}` = {} lies outside its range {} ({}); let through by `--outside-range {}`",
            r.name,
            crate::robot::short(v),
            r.interval(),
            r.reason,
            r.name
        );
    }
}

/// Whether `--outside-range` names `r`, so that `v`, outside a bound that depends on more than
/// the entry (e.g. a robot's reach), is let through; reported on standard error once per entry.
pub fn let_through(r: &Range, v: f64) -> bool {
    let through = v.is_finite() && overridden(r.name);
    if through {
        note_override(r, v);
    }
    through
}

/// Sets the entries whose range is lifted for this process (the CLI's `--outside-range`), once.
/// Every name must be an entry of [`ALL`]; the error names the first that is not.
pub fn allow_outside(names: &[String]) -> Result<(), String> {
    for n in names {
        if find(n).is_none() {
            return Err(format!(
                "--outside-range: `{}` is no entry of the table of ranges \
                 (docs/input-ranges.md lists them)",
                crate::robot::clip_message(n)
            ));
        }
    }
    let set: BTreeSet<String> = names.iter().cloned().collect();
    OVERRIDES
        .set(set)
        .map_err(|_| "--outside-range: the overrides are already set".to_string())
}

/// The entry named `name`.
pub fn find(name: &str) -> Option<&'static Range> {
    ALL.iter().copied().find(|r| r.name == name)
}

// ---- The robot (robot files; `robots[i].cg_offset` of a scene) ----

/// m_c.
pub const CHASSIS_MASS: Range = Range::closed(
    "chassis_mass",
    "kg",
    1e-3,
    1e3,
    "a robot of 1 g (a micro-robot) to 1 t (a warehouse tug)",
);
/// m_w.
pub const WHEEL_MASS: Range = Range::closed(
    "wheel_mass",
    "kg",
    1e-4,
    1e3,
    "one wheel with its motor, 0.1 g (a micro-robot's) to 1 t",
);
/// I_w.
pub const WHEEL_INERTIA: Range = Range::closed(
    "wheel_inertia",
    "kg m^2",
    1e-12,
    1e3,
    "m r^2 / 2 of a 0.1 g wheel of 1 mm radius (5e-11, with room below) to a 1 t wheel of \
     1.4 m radius",
);
/// I.
pub const YAW_INERTIA: Range = Range::closed(
    "yaw_inertia",
    "kg m^2",
    1e-9,
    1e4,
    "m l^2 / 12 of a 1 g robot 3 mm long (8e-10) to a 1 t robot 10 m long (8e3)",
);
/// r.
pub const WHEEL_RADIUS: Range = Range::closed(
    "wheel_radius",
    "m",
    1e-3,
    2.0,
    "a 1 mm micro-robot wheel to a 2 m tractor wheel",
);
/// l.
pub const CHASSIS_LENGTH: Range = Range::closed(
    "chassis_length",
    "m",
    1e-3,
    10.0,
    "a 1 mm micro-robot to a 10 m vehicle",
);
/// w.
pub const CHASSIS_WIDTH: Range = Range::closed(
    "chassis_width",
    "m",
    1e-3,
    10.0,
    "a 1 mm micro-robot to a 10 m vehicle",
);
/// d_w.
pub const WHEEL_SEPARATION: Range = Range::closed(
    "wheel_separation",
    "m",
    1e-3,
    10.0,
    "the track of a 1 mm micro-robot to a 10 m vehicle (and at most twice the width)",
);
/// d (also `robots[i].cg_offset` of a scene and `--cg-offset`).
pub const CG_OFFSET: Range = Range::closed(
    "cg_offset",
    "m",
    0.0,
    5.0,
    "within half the longest chassis (10 m); also checked against the robot's own l/2",
)
.abs();
/// l_a.
pub const INDUCTANCE: Range = Range::closed(
    "motor.inductance",
    "H",
    1e-7,
    10.0,
    "0.1 uH (a coreless micro-motor's is ~10 uH) to 10 H (a large slow winding)",
);
/// r_a.
pub const RESISTANCE: Range = Range::closed(
    "motor.resistance",
    "ohm",
    1e-3,
    1e3,
    "1 mOhm (a kW traction motor) to 1 kOhm (a fine high-voltage micro-motor winding)",
);
/// k_b.
pub const BACK_EMF: Range = Range::closed(
    "motor.back_emf_constant",
    "V s/rad",
    1e-5,
    10.0,
    "0 is the paper's no-back-EMF variant; 1e-5 (a tiny fast motor) to 10 (a large traction motor)",
)
.or_zero();
/// k_t.
pub const TORQUE_CONSTANT: Range = Range::closed(
    "motor.torque_constant",
    "N m/A",
    1e-5,
    10.0,
    "a tiny fast motor (1e-5) to a large traction motor (10); k_t = k_b in SI for an ideal motor",
);
/// k_g.
pub const GEAR_RATIO: Range = Range::closed(
    "motor.gear_ratio",
    "",
    0.1,
    1e4,
    "a 1:10 overdrive to a 10 000:1 harmonic or worm train",
);
/// beta.
pub const DAMPING: Range = Range::closed(
    "motor.damping",
    "N m s",
    0.0,
    1.0,
    "motor-side viscous friction; 1 N m s brakes a motor at 100 rad/s with 100 N m",
);
/// The supply's voltage limit.
pub const SUPPLY_VOLTAGE: Range = Range::closed(
    "motor.supply_voltage",
    "V",
    1.0,
    1e3,
    "a supply of 1 V (one cell, nearly flat) to 1 kV (a traction battery)",
);
/// mu.
pub const FRICTION: Range = Range::closed(
    "contact.friction_coefficient",
    "",
    1e-3,
    3.0,
    "0 is the frictionless floor (an idealisation); wet ice is ~0.01, a soft compound on a sticky \
     floor ~2.5",
)
.or_zero();
/// The c.g. height.
pub const CG_HEIGHT: Range = Range::closed(
    "contact.cg_height",
    "m",
    0.0,
    10.0,
    "on the floor to 10 m up (and below the chassis length)",
);
/// c_rr.
pub const CASTER_ROLLING_RESISTANCE: Range = Range::closed(
    "contact.caster_rolling_resistance",
    "",
    0.0,
    1.0,
    "steel on steel 0.001, a caster in sand 0.3; above 1 it drags harder than sliding rubber",
);

// ---- Speeds and rates shared by several inputs ----

/// A speed: commanded, reference, design, MPC limit or operating point.
pub const SPEED: Range = Range::closed(
    "speed",
    "m/s",
    0.0,
    crate::control::mpc::MAX_SPEED,
    "50 m/s (180 km/h): Table I's 42 mm wheels would turn at 1 190 rad/s, 60 000 rad/s at the \
     motor",
)
.abs();
/// A yaw rate: commanded, reference, design, operating point, a sweep's `stability_omega`.
pub const YAW_RATE: Range = Range::closed(
    "yaw_rate",
    "rad/s",
    0.0,
    100.0,
    "16 turns a second: the corners of a 28 cm chassis would pull 1 400 m/s^2 (140 g)",
)
.abs();
/// The wheel speed a command sequence asks for, |v_c| + |omega_c| d_w / 2 (plus a chirp's
/// amplitude), against the robot's reach.
pub const WHEEL_SPEED: Range = Range::closed(
    "sequence.wheel_speed",
    "m/s",
    0.0,
    crate::control::mpc::MAX_SPEED,
    "a command must be within the robot's reach: its wheels' no-load speed r V / (k_b k_g) at \
     the supply, or 50 m/s",
);

// ---- The scene ----

/// The inner loop's rate.
pub const INNER_RATE: Range = Range::closed(
    "inner.rate_hz",
    "Hz",
    10.0,
    1e5,
    "an inner loop slower than 10 Hz cannot follow a motor (Table I: l_a / r_a = 0.57 ms); 100 \
     kHz is beyond any PWM-synchronised current loop",
);
/// The tracker's and the MPC's rate.
pub const OUTER_RATE: Range = Range::closed(
    "task.rate_hz",
    "Hz",
    0.1,
    1e3,
    "an outer loop of 0.1 Hz to 1 kHz (the paper's 15 Hz); also at most the inner rate",
);
/// The physics plant's steps per inner sample.
pub const SUBSTEPS: Range = Range::closed(
    "plant.substeps",
    "",
    1.0,
    100.0,
    "100 substeps at 1 kHz is a 10 us step, 57 times below the motor's 0.57 ms time constant; \
     finer steps only add work",
)
.budget();
/// The LPV plant's re-linearisation period.
pub const RELINEARIZE_PERIOD: Range = Range::closed(
    "plant.lpv_relinearize_period",
    "s",
    1e-5,
    1e4,
    "every sample of a 100 kHz loop to once in 2.8 hours (a frozen model for any run)",
);
/// A command piece's duration.
pub const PIECE_DURATION: Range = Range::closed(
    "sequence.duration",
    "s",
    1e-5,
    1e7,
    "one sample at 100 kHz to 116 days (the run's sample cap is checked too)",
);
/// A chirp's amplitude.
pub const CHIRP_AMPLITUDE: Range = Range::closed(
    "sequence.amplitude",
    "rad/s",
    0.0,
    100.0,
    "a yaw-rate swing within the yaw-rate range",
)
.abs();
/// A chirp's frequencies.
pub const CHIRP_FREQUENCY: Range = Range::closed(
    "sequence.frequency",
    "Hz",
    1e-4,
    1e4,
    "one cycle in 2.8 hours to 10 kHz; also f0_hz <= f1_hz and below the inner loop's Nyquist \
     rate",
)
.open_low();
/// A reference's speed v_r.
pub const REFERENCE_SPEED: Range = Range::closed(
    "reference.speed",
    "m/s",
    1e-3,
    crate::control::mpc::MAX_SPEED,
    "1 mm/s (a creeping micro-robot) to 50 m/s",
);
/// A reference line's length.
pub const SEGMENT_LENGTH: Range = Range::closed(
    "segments.length",
    "m",
    1e-4,
    1e5,
    "0.1 mm to 100 km of path",
);
/// A reference arc's turning angle.
pub const SEGMENT_ANGLE: Range = Range::closed(
    "segments.angle",
    "rad",
    0.0,
    1e4,
    "up to 1 600 turns of a circle",
)
.open_low();
/// The tracker's design damping ratios.
pub const DAMPING_RATIO: Range = Range::closed(
    "gains.zeta",
    "",
    1e-3,
    10.0,
    "a barely damped loop (0.001) to an overdamped one (10) whose slow pole does nothing",
);
/// The tracker's design natural frequencies.
pub const NATURAL_FREQUENCY: Range = Range::closed(
    "gains.omega_n",
    "rad/s",
    1e-3,
    1e3,
    "a tracker settling in hours to one at 160 Hz, beyond any inner loop it sits on",
);
/// The tracker's explicit gains.
pub const TRACKING_GAIN: Range = Range::closed(
    "gains.k",
    "1/s, 1/m^2, 1/m",
    1e-6,
    1e4,
    "k_x, k_y, k_theta: 1e4 corrects a 1 mm error with 10 m/s, or ten times per 1 kHz sample",
);
/// The PI gains g1, z1, g2, z2 (scene `Gains(..)`, `--gains`).
pub const PI_GAIN: Range = Range::closed(
    "gains.pi",
    "",
    1e-6,
    1e6,
    "g1, z1, g2, z2: six decades either side of the paper's 3.5 to 16.5",
);
/// The racing track's scale factor.
pub const TRACK_SCALE: Range = Range::closed(
    "task.scale",
    "",
    1e-2,
    100.0,
    "the bundled tracks are model-car circuits of a few metres: a few cm to a few hundred m",
);
/// Laps of a race.
pub const LAPS: Range = Range::closed(
    "task.laps",
    "",
    1.0,
    1e3,
    "1 to 1000 laps; laps that could not start before max_time at v_max are refused too",
)
.budget();
/// The longest race.
pub const MAX_TIME: Range = Range::closed(
    "task.max_time",
    "s",
    1e-3,
    1e5,
    "a millisecond to 28 hours (the run's sample cap is checked too)",
);

// ---- The racing MPC and Clarabel ----

/// H_p.
pub const HORIZON: Range = Range::closed(
    "mpc.horizon",
    "",
    1.0,
    crate::control::mpc::MAX_HORIZON as f64,
    "the paper runs 10..25 stages; 200 stages of a 15 Hz MPC look 13 s ahead",
)
.budget();
/// q_rho.
pub const Q_RHO: Range = Range::closed(
    "mpc.q_rho",
    "",
    1e-3,
    1e10,
    "the border slack's weight against a progress term of order 1 m (the paper's 1e6): beyond \
     1e10 the KKT entries span more decades than a 1e-8 tolerance resolves",
);
/// The linear slack weight.
pub const SLACK_LINEAR_WEIGHT: Range = Range::closed(
    "mpc.slack_linear_weight",
    "",
    0.0,
    1e10,
    "0 (the paper's) to the same ceiling as q_rho",
);
/// R.
pub const R_WEIGHT: Range = Range::closed(
    "mpc.r",
    "",
    1e-6,
    1e6,
    "the weight on input changes, six decades either side of the paper's 1.5",
);
/// L.
pub const TRUST_REGION: Range = Range::closed(
    "mpc.trust_region",
    "m",
    1e-3,
    100.0,
    "a 1 mm region freezes the plan; beyond 100 m it exceeds a horizon's travel at 50 m/s",
);
/// v_max.
pub const V_MAX: Range = Range::closed(
    "mpc.v_max",
    "m/s",
    1e-3,
    crate::control::mpc::MAX_SPEED,
    "1 mm/s to 50 m/s, as every speed",
);
/// Clarabel's tolerances.
pub const SOLVER_TOLERANCE: Range = Range::closed(
    "mpc.solver.tolerance",
    "",
    1e-12,
    1e-2,
    "below 1e-12 an f64 KKT solve cannot certify the gap; above 1e-2 the plan is 1 % off",
);
/// Clarabel's iteration cap.
pub const SOLVER_MAX_ITER: Range = Range::closed(
    "mpc.solver.max_iter",
    "",
    1.0,
    1e3,
    "these QPs converge in 10 to 30 interior-point iterations; 1000 bounds a failing tick to \
     about a second",
)
.budget();
/// Clarabel's equilibration passes.
pub const SOLVER_EQUILIBRATE: Range = Range::closed(
    "mpc.solver.equilibrate_max_iter",
    "",
    1.0,
    100.0,
    "Clarabel's default is 10 Ruiz passes, which converge in a few; beyond 100 they cost more \
     than the solve",
)
.budget();

// ---- The command line ----

/// `tune --starts`.
pub const TUNE_STARTS: Range = Range::closed(
    "tune.starts",
    "",
    0.0,
    20.0,
    "one start costs up to 400 evaluations of gamma, about 0.75 s here: 20 starts stay well \
     under a minute",
)
.budget();

/// Every entry, in the order of `docs/input-ranges.md`.
pub const ALL: &[&Range] = &[
    &CHASSIS_MASS,
    &WHEEL_MASS,
    &WHEEL_INERTIA,
    &YAW_INERTIA,
    &WHEEL_RADIUS,
    &CHASSIS_LENGTH,
    &CHASSIS_WIDTH,
    &WHEEL_SEPARATION,
    &CG_OFFSET,
    &INDUCTANCE,
    &RESISTANCE,
    &BACK_EMF,
    &TORQUE_CONSTANT,
    &GEAR_RATIO,
    &DAMPING,
    &SUPPLY_VOLTAGE,
    &FRICTION,
    &CG_HEIGHT,
    &CASTER_ROLLING_RESISTANCE,
    &SPEED,
    &YAW_RATE,
    &WHEEL_SPEED,
    &INNER_RATE,
    &OUTER_RATE,
    &SUBSTEPS,
    &RELINEARIZE_PERIOD,
    &PIECE_DURATION,
    &CHIRP_AMPLITUDE,
    &CHIRP_FREQUENCY,
    &REFERENCE_SPEED,
    &SEGMENT_LENGTH,
    &SEGMENT_ANGLE,
    &DAMPING_RATIO,
    &NATURAL_FREQUENCY,
    &TRACKING_GAIN,
    &PI_GAIN,
    &TRACK_SCALE,
    &LAPS,
    &MAX_TIME,
    &HORIZON,
    &Q_RHO,
    &SLACK_LINEAR_WEIGHT,
    &R_WEIGHT,
    &TRUST_REGION,
    &V_MAX,
    &SOLVER_TOLERANCE,
    &SOLVER_MAX_ITER,
    &SOLVER_EQUILIBRATE,
    &TUNE_STARTS,
];

/// The robot's fields checked against the table, as (dotted field, value, entry), in the
/// order of the file.
fn robot_fields(robot: &crate::robot::Robot) -> Vec<(&'static str, f64, &'static Range)> {
    let m = &robot.motor;
    let c = &robot.contact;
    let mut v = vec![
        ("chassis_mass", robot.chassis_mass, &CHASSIS_MASS),
        ("wheel_mass", robot.wheel_mass, &WHEEL_MASS),
        ("wheel_inertia", robot.wheel_inertia, &WHEEL_INERTIA),
        ("yaw_inertia", robot.yaw_inertia, &YAW_INERTIA),
        ("wheel_radius", robot.wheel_radius, &WHEEL_RADIUS),
        ("chassis_length", robot.chassis_length, &CHASSIS_LENGTH),
        ("chassis_width", robot.chassis_width, &CHASSIS_WIDTH),
        (
            "wheel_separation",
            robot.wheel_separation,
            &WHEEL_SEPARATION,
        ),
        ("cg_offset", robot.cg_offset, &CG_OFFSET),
        ("motor.inductance", m.inductance, &INDUCTANCE),
        ("motor.resistance", m.resistance, &RESISTANCE),
        ("motor.back_emf_constant", m.back_emf_constant, &BACK_EMF),
        ("motor.torque_constant", m.torque_constant, &TORQUE_CONSTANT),
        ("motor.gear_ratio", m.gear_ratio, &GEAR_RATIO),
        ("motor.damping", m.damping, &DAMPING),
    ];
    if let Some(s) = m.supply_voltage {
        v.push(("motor.supply_voltage", s, &SUPPLY_VOLTAGE));
    }
    v.extend([
        (
            "contact.friction_coefficient",
            c.friction_coefficient,
            &FRICTION,
        ),
        ("contact.cg_height", c.cg_height, &CG_HEIGHT),
        (
            "contact.caster_rolling_resistance",
            c.caster_rolling_resistance,
            &CASTER_ROLLING_RESISTANCE,
        ),
    ]);
    v
}

/// The first field of `robot` outside its range, as (dotted field, message).
pub fn robot_problem(robot: &crate::robot::Robot) -> Option<crate::robot::InvalidParameter> {
    robot_fields(robot)
        .into_iter()
        .find_map(|(field, v, r)| r.check(v).err().map(|why| (field, why)))
        .map(|(field, reason)| crate::robot::InvalidParameter {
            field: field.into(),
            reason,
        })
}

/// The first problem of `robot`: a hard check of [`crate::robot::Robot::validate`], else a
/// field outside its plausible range.
pub fn first_problem(robot: &crate::robot::Robot) -> Option<crate::robot::InvalidParameter> {
    robot
        .validate()
        .into_iter()
        .next()
        .or_else(|| robot_problem(robot))
}

/// The fastest the robot's wheels can turn the floor, m/s: the no-load speed r V / (k_b k_g) at
/// the supply when it has one and back-EMF, else the speed ceiling ([`SPEED`]), whichever is
/// lower.
pub fn wheel_reach(robot: &crate::robot::Robot) -> f64 {
    let m = &robot.motor;
    match m.supply_voltage {
        Some(v) if m.back_emf_constant > 0.0 => {
            (robot.wheel_radius * v / (m.back_emf_constant * m.gear_ratio)).min(SPEED.high)
        }
        _ => SPEED.high,
    }
}

/// The table as Markdown (the body of `docs/input-ranges.md`).
pub fn markdown() -> String {
    let mut s = String::new();
    for (kind, title) in [
        (Kind::Plausible, "Plausible ranges"),
        (Kind::Budget, "Work budgets"),
    ] {
        s.push_str(&format!(
            "## {title}\n\n| name | admitted | reason |\n|---|---|---|\n"
        ));
        for r in ALL.iter().filter(|r| r.kind == kind) {
            s.push_str(&format!(
                "| `{}` | {} | {} |\n",
                r.name,
                r.interval(),
                r.reason
            ));
        }
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_bounds_ordered() {
        let mut seen = BTreeSet::new();
        for r in ALL {
            assert!(seen.insert(r.name), "{} twice", r.name);
            assert!(r.low <= r.high, "{}", r.name);
            assert!(!r.reason.is_empty(), "{}", r.name);
        }
    }

    #[test]
    fn edges_and_zero() {
        assert!(CHASSIS_MASS.contains(1e-3) && CHASSIS_MASS.contains(1e3));
        assert!(!CHASSIS_MASS.contains(0.999e-3) && !CHASSIS_MASS.contains(1.001e3));
        assert!(FRICTION.contains(0.0) && !FRICTION.contains(-0.0));
        assert!(!FRICTION.contains(1e-300) && FRICTION.contains(3.0));
        assert!(SPEED.contains(-50.0) && !SPEED.contains(-50.1));
        assert!(!CHIRP_FREQUENCY.contains(1e-4) && CHIRP_FREQUENCY.contains(1.1e-4));
        assert!(!CHASSIS_MASS.contains(f64::NAN));
    }
}
