//! Constants derived from a robot's fields that the numerical layer depends on, their bounds,
//! and the check that blames a violation on the field furthest from Table I.

use super::{InvalidParameter, Robot};

/// Bounds on the constants derived from a robot's fields (see [`Robot::derived_constants`]).
///
/// - The electrical time constant l_a / r_a must lie in [1e-9 s, 1e6 s]: a nanosecond is six
///   decades below Table I's 0.57 ms, and a motor whose current takes longer than 11 days to
///   settle is no motor.
/// - The spin-inertia ratios m_hat / m and I_hat / I must be at most 1e6: beyond that the
///   wheels' spin inertia swamps the body's mass and inertia so much that the c.g.-offset terms
///   of eq. (2) (m_c d omega / m_hat, ...) fall twelve decades below the motor rates, and A_p is
///   numerically singular (wheel_radius 1e-9 with Table I's other values, ratio 9.8e11, made
///   `inner` fail with "singular matrix" before this bound).
/// - Every entry of A_p and B_p of eq. (3) at rest (v = omega = 0) must be finite and at most
///   1e12 in magnitude, the bound of `model::conditioning::MAX_ENTRY`; the entries through which
///   the motors act (current to acceleration, voltage to current) at least 1e-12
///   ([`limits::MIN_AUTHORITY`]).
pub mod limits {
    /// Shortest electrical time constant l_a / r_a, s.
    pub const MIN_ELECTRICAL_TIME_CONSTANT: f64 = 1e-9;
    /// Longest electrical time constant l_a / r_a, s.
    pub const MAX_ELECTRICAL_TIME_CONSTANT: f64 = 1e6;
    /// Largest m_hat / m and I_hat / I.
    pub const MAX_SPIN_RATIO: f64 = 1e6;
    /// Largest magnitude of an entry of A_p or B_p at rest.
    pub const MAX_RATE_ENTRY: f64 = 1e12;
    /// Smallest motor authority: the current-to-acceleration gains k_t k_g / (m_hat r) and
    /// k_t k_g d_w / (2 I_hat r) and the input gain 1 / l_a. Below it the motors cannot move the
    /// robot in any run: at 1e-12 m/s^2 per ampere, 1 A takes 1e12 s (30 000 years) to reach
    /// 1 m/s.
    pub const MIN_AUTHORITY: f64 = 1e-12;
}

/// One constant derived from the robot's fields, with its admitted range and the fields it is
/// computed from.
#[derive(Clone, Debug, PartialEq)]
pub struct DerivedConstant {
    /// What it is, with its formula.
    pub name: &'static str,
    /// Its value (SI).
    pub value: f64,
    /// Admitted range, inclusive.
    pub range: (f64, f64),
    /// The dotted fields it depends on.
    pub fields: &'static [&'static str],
}

fn constant(
    name: &'static str,
    value: f64,
    range: (f64, f64),
    fields: &'static [&'static str],
) -> DerivedConstant {
    DerivedConstant {
        name,
        value,
        range,
        fields,
    }
}

const MOTOR_RATE_FIELDS: &[&str] = &[
    "motor.torque_constant",
    "motor.gear_ratio",
    "wheel_radius",
    "chassis_mass",
    "wheel_mass",
    "wheel_inertia",
];

impl Robot {
    /// The constants derived from the fields that the numerical layer depends on: the
    /// electrical time constant, the spin-inertia ratios, and the entries of A_p and B_p of
    /// eq. (3) at rest (`model::LpvPlant::new(robot, 0.0, 0.0)` has exactly these entries).
    pub fn derived_constants(&self) -> Vec<DerivedConstant> {
        let mut all = self.time_and_inertia_constants();
        all.extend(self.authority_constants());
        all.extend(self.rate_constants());
        all
    }

    /// The electrical time constant and the two spin-inertia ratios.
    fn time_and_inertia_constants(&self) -> Vec<DerivedConstant> {
        use limits::*;
        vec![
            constant(
                "electrical time constant l_a / r_a (s)",
                self.motor.inductance / self.motor.resistance,
                (MIN_ELECTRICAL_TIME_CONSTANT, MAX_ELECTRICAL_TIME_CONSTANT),
                &["motor.inductance", "motor.resistance"][..],
            ),
            constant(
                "spin-inertia ratio m_hat / m = 1 + 2 I_w / (m r^2)",
                self.m_hat() / self.total_mass(),
                (1.0, MAX_SPIN_RATIO),
                &[
                    "wheel_radius",
                    "wheel_inertia",
                    "chassis_mass",
                    "wheel_mass",
                ][..],
            ),
            constant(
                "spin-inertia ratio I_hat / I = 1 + d_w^2 I_w / (2 I r^2)",
                self.i_hat() / self.yaw_inertia,
                (1.0, MAX_SPIN_RATIO),
                &[
                    "wheel_radius",
                    "wheel_inertia",
                    "yaw_inertia",
                    "wheel_separation",
                ][..],
            ),
        ]
    }

    /// The entries through which the motors act: the input gain 1 / l_a and the
    /// current-to-acceleration gains of A_p.
    fn authority_constants(&self) -> Vec<DerivedConstant> {
        use limits::*;
        let m = &self.motor;
        let (r, dw) = (self.wheel_radius, self.wheel_separation);
        let (mh, ih) = (self.m_hat(), self.i_hat());
        let kt = m.torque_constant * m.gear_ratio;
        let authority = (MIN_AUTHORITY, MAX_RATE_ENTRY);
        vec![
            constant(
                "input gain 1 / l_a of B_p (A/(V s))",
                1.0 / m.inductance,
                authority,
                &["motor.inductance"][..],
            ),
            constant(
                "A_p[v][i] = k_t k_g / (m_hat r) (m/(s^2 A))",
                kt / (mh * r),
                authority,
                MOTOR_RATE_FIELDS,
            ),
            constant(
                "A_p[omega][i] = k_t k_g d_w / (2 I_hat r) (1/(s^2 A))",
                kt * dw / (2.0 * ih * r),
                authority,
                &[
                    "motor.torque_constant",
                    "motor.gear_ratio",
                    "wheel_radius",
                    "wheel_separation",
                    "yaw_inertia",
                    "wheel_inertia",
                ][..],
            ),
        ]
    }

    /// The back-EMF entries and the damping rates of A_p.
    fn rate_constants(&self) -> Vec<DerivedConstant> {
        use limits::*;
        let m = &self.motor;
        let (r, dw, la) = (self.wheel_radius, self.wheel_separation, m.inductance);
        let (mh, ih) = (self.m_hat(), self.i_hat());
        let kg = m.gear_ratio;
        let (kb, bw) = (m.back_emf_constant * kg, m.damping * kg * kg);
        let rate = (-MAX_RATE_ENTRY, MAX_RATE_ENTRY);
        vec![
            constant(
                "A_p[i][v] = k_b k_g / (l_a r) (A/m)",
                kb / (la * r),
                rate,
                &[
                    "motor.back_emf_constant",
                    "motor.gear_ratio",
                    "motor.inductance",
                    "wheel_radius",
                ][..],
            ),
            constant(
                "A_p[i][omega] = k_b k_g d_w / (2 l_a r) (A)",
                kb * dw / (2.0 * la * r),
                rate,
                &[
                    "motor.back_emf_constant",
                    "motor.gear_ratio",
                    "motor.inductance",
                    "wheel_radius",
                    "wheel_separation",
                ][..],
            ),
            constant(
                "damping rate 2 beta k_g^2 / (m_hat r^2) (1/s)",
                2.0 * bw / (mh * r * r),
                rate,
                &[
                    "motor.damping",
                    "motor.gear_ratio",
                    "wheel_radius",
                    "chassis_mass",
                    "wheel_mass",
                    "wheel_inertia",
                ][..],
            ),
            constant(
                "damping rate d_w^2 beta k_g^2 / (2 I_hat r^2) (1/s)",
                dw * dw * bw / (2.0 * ih * r * r),
                rate,
                &[
                    "motor.damping",
                    "motor.gear_ratio",
                    "wheel_radius",
                    "wheel_separation",
                    "yaw_inertia",
                    "wheel_inertia",
                ][..],
            ),
        ]
    }

    /// Derived constants outside their range (see [`limits`]), each blamed on the field among
    /// its inputs that lies furthest (in decades) from its Table I value.
    pub fn derived_violations(&self) -> Vec<InvalidParameter> {
        let mut bad = Vec::new();
        for k in self.derived_constants() {
            let ok = k.value.is_finite() && k.value >= k.range.0 && k.value <= k.range.1;
            if ok {
                continue;
            }
            let field = self.furthest_from_table1(k.fields);
            bad.push(InvalidParameter {
                field: field.into(),
                reason: format!(
                    "{} = {} lies outside [{}, {}] (computed from {}; see the input limits in \
                     the README)",
                    k.name,
                    short(k.value),
                    short(k.range.0),
                    short(k.range.1),
                    k.fields.join(", ")
                ),
            });
        }
        bad
    }

    fn furthest_from_table1(&self, fields: &[&'static str]) -> &'static str {
        let nominal = Robot::table1();
        let distance = |f: &str| {
            let (x, x0) = (self.field(f), nominal.field(f));
            if x > 0.0 && x0 > 0.0 {
                (x / x0).log10().abs()
            } else {
                0.0
            }
        };
        let mut best = fields[0];
        for &f in fields {
            if distance(f) > distance(best) {
                best = f;
            }
        }
        best
    }

    /// The value of a positive scalar field by its dotted name (0 for other names).
    fn field(&self, name: &str) -> f64 {
        let m = &self.motor;
        match name {
            "chassis_mass" => self.chassis_mass,
            "wheel_mass" => self.wheel_mass,
            "wheel_inertia" => self.wheel_inertia,
            "yaw_inertia" => self.yaw_inertia,
            "wheel_radius" => self.wheel_radius,
            "wheel_separation" => self.wheel_separation,
            "motor.inductance" => m.inductance,
            "motor.resistance" => m.resistance,
            "motor.back_emf_constant" => m.back_emf_constant,
            "motor.torque_constant" => m.torque_constant,
            "motor.gear_ratio" => m.gear_ratio,
            "motor.damping" => m.damping,
            _ => 0.0,
        }
    }
}

/// A number for a message: four significant digits in scientific notation outside
/// [1e-3, 1e6) (so a 300-digit value prints as `1.000e300`), otherwise at most four decimals.
pub fn short(x: f64) -> String {
    if x.is_finite() && x != 0.0 && !(1e-3..1e6).contains(&x.abs()) {
        format!("{x:.3e}")
    } else if x.is_finite() {
        format!("{}", (x * 1e4).round() / 1e4)
    } else {
        format!("{x}")
    }
}

/// User text quoted in a message, shortened: every run of more than 12 digits becomes its first
/// 6 digits and `...(N digits)`, and every word longer than 80 characters its first 40 and `...`
/// (a 300-digit number or a 5 000-character name must not flood the message).
pub fn clip_message(text: &str) -> String {
    let mut out = String::with_capacity(text.len().min(1024));
    let mut digits = String::new();
    let flush = |digits: &mut String, out: &mut String| {
        if digits.len() > 12 {
            out.push_str(&digits[..6]);
            out.push_str(&format!("...({} digits)", digits.len()));
        } else {
            out.push_str(digits);
        }
        digits.clear();
    };
    for c in text.chars() {
        if c.is_ascii_digit() {
            digits.push(c);
        } else {
            flush(&mut digits, &mut out);
            out.push(c);
        }
    }
    flush(&mut digits, &mut out);
    out.split(' ')
        .map(|w| {
            if w.chars().count() > 80 {
                format!("{}...", w.chars().take(40).collect::<String>())
            } else {
                w.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}
