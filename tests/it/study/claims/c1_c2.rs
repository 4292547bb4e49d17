//! Claims C1 and C2 as `study::claims::model_claims` computes them, for both robot worlds
//! (Table I, and Table I with k_b = 0), against values derived in this file from the rigid-body
//! equations of an offset-c.g. chassis on two wheels (no motor terms: eq. (2) alone):
//!
//!   m_hat v' = m_c d omega^2 + F,   I_hat omega' = -m_c d v omega + tau,
//!
//! with m_hat = m + 2 I_w / r^2 and I_hat = I + 2 I_w (d_w / 2)^2 / r^2 (wheel spin inertia on both
//! axes). Linearised at (v, omega) its A is [[0, 2 m_c d omega / m_hat], [-m_c d omega / I_hat,
//! -m_c d v / I_hat]]: trace -m_c d v / I_hat, determinant 2 (m_c d omega)^2 / (m_hat I_hat) > 0,
//! so for v > 0 both eigenvalues have the sign of -d (C2), and d = 0 makes A zero (C1).

use diffdrive::robot::Robot;
use diffdrive::study::claims::model_claims;
use diffdrive::study::verdict::Verdict;
use serde_json::Value;

fn worlds() -> [(&'static str, Robot); 2] {
    let mut no_kb = Robot::table1();
    no_kb.motor.back_emf_constant = 0.0;
    [("Table I", Robot::table1()), ("k_b = 0", no_kb)]
}

fn lpv_of<'a>(claims: &'a [diffdrive::study::claims::Claim], id: &str) -> (&'a Value, Verdict) {
    let c = claims.iter().find(|c| c.id == id).expect("claim present");
    let (plant, value, verdict, _) = &c.plants[0];
    assert_eq!(*plant, "lpv");
    (value, *verdict)
}

fn count(v: &Value, key: &str) -> usize {
    v[key]
        .as_u64()
        .unwrap_or_else(|| panic!("{key} is not a count: {v}")) as usize
}

/// (trace, determinant) of eq. (2)'s A at (v, omega) for `robot` (module docs).
fn trace_det(robot: &Robot, v: f64, w: f64) -> (f64, f64) {
    let mc_d = robot.chassis_mass * robot.cg_offset;
    let r2 = robot.wheel_radius * robot.wheel_radius;
    let m_hat = robot.chassis_mass + 2.0 * robot.wheel_mass + 2.0 * robot.wheel_inertia / r2;
    let i_hat =
        robot.yaw_inertia + 2.0 * robot.wheel_inertia * (robot.wheel_separation / 2.0).powi(2) / r2;
    let a = [
        [0.0, 2.0 * mc_d * w / m_hat],
        [-mc_d * w / i_hat, -mc_d * v / i_hat],
    ];
    (a[0][0] + a[1][1], a[0][0] * a[1][1] - a[0][1] * a[1][0])
}

#[test]
fn c1_zero_offset_gives_a_zero_a_and_no_cross_dc_gain() {
    for (name, robot) in worlds() {
        let claims = model_claims(&robot, None);
        let (value, verdict) = lpv_of(&claims, "C1");
        // A is m_c d times constants (module docs): exactly zero at d = 0.
        assert_eq!(
            value["max_abs_A_eq2"].as_f64(),
            Some(0.0),
            "{name}: {value}"
        );
        // With A zero the mechanical channels decouple and eq. (3)'s off-diagonal DC gains
        // vanish (up to rounding in -C A^-1 B).
        let cross = value["max_cross_dc_gain_eq3"].as_f64().expect("a number");
        println!("{name}: C1 max cross DC gain {cross:e}");
        assert!(cross.abs() < 1e-12, "{name}: cross DC gain {cross}");
        assert_eq!(verdict, Verdict::Holds, "{name}");
    }
}

#[test]
fn c2_counts_match_the_sign_of_the_trace_on_the_stated_grid() {
    // The claim's note states the grid: d in {+-0.5, 2, 4, 6 cm} x v in {0.5, 1, 2, 3, 5} m/s,
    // omega = 1.2 rad/s: 20 points per sign of d.
    let ds = [-0.06, -0.04, -0.02, -0.005, 0.005, 0.02, 0.04, 0.06];
    let vs = [0.5, 1.0, 2.0, 3.0, 5.0];
    for (name, robot) in worlds() {
        let claims = model_claims(&robot, None);
        let (value, verdict) = lpv_of(&claims, "C2");
        let (mut pos, mut neg) = ([0usize; 2], [0usize; 2]);
        for &d in &ds {
            for &v in &vs {
                let (tr, det) = trace_det(&robot.clone().with_cg_offset(d), v, 1.2);
                assert!(det > 0.0);
                // det > 0: both eigenvalues have the sign of the trace.
                if d > 0.0 {
                    pos[0] += 1;
                    pos[1] += (tr < 0.0) as usize;
                } else {
                    neg[0] += 1;
                    neg[1] += (tr > 0.0) as usize;
                }
            }
        }
        assert_eq!((pos[0], neg[0]), (20, 20), "the stated grid");
        assert_eq!(count(value, "d_positive_points"), pos[0], "{name}: {value}");
        assert_eq!(count(value, "d_positive_stable"), pos[1], "{name}: {value}");
        assert_eq!(count(value, "d_negative_points"), neg[0], "{name}: {value}");
        assert_eq!(
            count(value, "d_negative_unstable"),
            neg[1],
            "{name}: {value}"
        );
        assert_eq!(count(value, "grid_points"), 40, "{name}");
        assert_eq!(
            count(value, "grid_points_agreeing"),
            pos[1] + neg[1],
            "{name}"
        );
        // Every point agrees in both worlds (det > 0 and the trace has the sign of -d), so
        // the claim holds; a miscount or a wrong grid fails the counts above first.
        assert_eq!(pos[1] + neg[1], 40, "{name}: the closed form");
        assert_eq!(verdict, Verdict::Holds, "{name}");
    }
}

#[test]
fn a_claim_as_json_carries_its_id_statement_and_every_plant() {
    // claims.json is these objects: the id, the paper's words, and per plant the value, the
    // verdict's label and the note, exactly as the claim holds them.
    let claims = model_claims(&Robot::table1(), None);
    let c1 = claims.iter().find(|c| c.id == "C1").expect("C1");
    let j = c1.to_json();
    assert_eq!(j["id"], "C1");
    assert_eq!(j["paper"], c1.paper);
    let plants = j["plants"].as_object().expect("plants object");
    assert_eq!(plants.len(), c1.plants.len());
    for (plant, value, verdict, note) in &c1.plants {
        let p = &plants[*plant];
        assert_eq!(&p["value"], value, "{plant}");
        assert_eq!(p["verdict"], verdict.label(), "{plant}");
        assert_eq!(p["note"], note.as_str(), "{plant}");
    }
    assert_eq!(plants["lpv"]["verdict"], Verdict::Holds.label());
}
