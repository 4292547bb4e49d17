//! The supply voltage Table I implies, and what a 24 V supply does.
//!
//! Closed form (steady straight run at v, the motor equations of `src/model/motor.rs`): each
//! wheel spins at omega_w = v / r; holding a constant speed the wheel torque is zero (the motor
//! damping is the only drag in the model), so k_t k_g i = beta k_g^2 omega_w, i.e.
//! i = beta k_g omega_w / k_t; the armature then needs e = k_b k_g omega_w + r_a i. With Table I
//! (r = 0.042 m, k_b = k_t = 9.5e-3, k_g = 50, beta = 3.29e-6 N m s, r_a = 3.01 ohm) at 2 m/s:
//! omega_w = 47.62 rad/s, back-EMF 22.62 V, i = 0.8246 A, r_a i = 2.48 V, e = 25.10 V.

use diffdrive::model::LpvPlant;
use diffdrive::plant::PlantKind;
use diffdrive::scene::{load_robot, load_scene};
use diffdrive::study::run_case;
use std::path::{Path, PathBuf};

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// The closed form above for robot `file` at speed `v` (m/s).
fn straight_voltage(file: &str, v: f64) -> f64 {
    let rb = load_robot(&repo(file)).expect("robot");
    let m = &rb.motor;
    let w = v / rb.wheel_radius;
    let i = m.damping * m.gear_ratio * w / m.torque_constant;
    m.back_emf_constant * m.gear_ratio * w + m.resistance * i
}

#[test]
fn table1_needs_about_25_volts_per_motor_at_2_m_per_s() {
    let e = straight_voltage("scenes/robots/p2.ron", 2.0);
    // 25.10 V by hand (module docs).
    assert!((e - 25.10).abs() < 0.005, "{e} V");
    // The LPV model's own equilibrium at (2 m/s, 0 rad/s), from eq. (3)'s matrices: the same
    // average voltage e_bar and no difference.
    let rb = load_robot(&repo("scenes/robots/p2.ron")).expect("robot");
    let (_, u) = LpvPlant::new(&rb, 2.0, 0.0)
        .equilibrium()
        .expect("equilibrium");
    assert!((u[0] - e).abs() < 1e-6 * e, "e_bar {} V vs {e} V", u[0]);
    assert!(u[1].abs() < 1e-9, "delta_e {} V", u[1]);
}

#[test]
fn a_24_volt_supply_saturates_at_2_m_per_s_and_table1_does_not() {
    let limited = load_scene(&repo("scenes/tracking/p2-24v-d2-pi3.ron")).expect("scene");
    let robot = &limited.robots[0].1;
    assert_eq!(robot.motor.supply_voltage, Some(24.0));
    let r = run_case(&limited, 0, PlantKind::Lpv, |_| {});
    let m = r.metrics.common();
    // 24 V is below the 25.1 V a straight at 2 m/s needs: the clamp is active at times, and no
    // armature ever sees more than the supply.
    assert!(r.flags.saturation.is_some(), "{:?}", r.flags);
    assert!(m.saturated_fraction > 0.0);
    assert!(m.max_abs_voltage <= 24.0 + 1e-12, "{} V", m.max_abs_voltage);
    let free = load_scene(&repo("scenes/tracking/p2-d2-pi3.ron")).expect("scene");
    let f = run_case(&free, 0, PlantKind::Lpv, |_| {});
    assert!(f.flags.saturation.is_none());
    assert_eq!(f.metrics.common().saturated_fraction, 0.0);
    // Without a limit the same run asks for more than 24 V (at least the straight's 25.1 V).
    assert!(f.metrics.common().max_abs_voltage > 25.0);
}
