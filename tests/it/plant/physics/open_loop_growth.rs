//! Guarantee: with the back-EMF removed (k_b = 0), the physics plant of P2 (d = -0.04 m) held
//! open loop at the equilibrium (v_eq, omega_eq) = (2 m/s, 1.2 rad/s), at a 0.1 ms physics step,
//! departs from it at the rate of the LPV model's unstable pole: the measured exponential growth rate of a 1e-4 rad/s
//! yaw-rate perturbation lies within the range of the largest real eigenvalue of `LpvPlant::a`
//! (eq. 3, about 1.39 1/s per docs/paper-notes.md) at the two runs' own (v, omega) over the fit
//! window (a range 0.3 % wide). The reference numbers are the eigenvalues of
//! `LpvPlant::new(..).a` computed here with nalgebra; the holding voltages and currents come from
//! `LpvPlant::equilibrium`.

use diffdrive::model::{voltages_from_average_difference, LpvPlant, Pose};
use diffdrive::plant::{PhysicsPlant, Plant};
use diffdrive::robot::Robot;

/// Rapier steps per 1 ms plant step: a 0.1 ms physics step (0.02 ms motor steps). The scheme is
/// first order in the step, so its discretised equilibrium differs from the continuous one by
/// O(h); the unstable mode amplifies that offset (e^{1.39 t}), and the base run must stay near
/// (2, 1.2) over the fit window for the linearisation to apply.
const SUBSTEPS: usize = 10;

/// The fit window, s: the stable modes (-2.7 1/s and the armatures) have died out by 0.5 s.
const WINDOW: (f64, f64) = (0.5, 3.0);

#[test]
fn p2_without_back_emf_grows_at_the_lpv_pole() {
    let mut robot = Robot::table1().with_cg_offset(-0.04);
    robot.motor.back_emf_constant = 0.0;
    let lpv = LpvPlant::new(&robot, 2.0, 1.2);
    let pole = lpv
        .a
        .complex_eigenvalues()
        .iter()
        .map(|z| z.re)
        .fold(f64::MIN, f64::max);
    println!("LPV eigenvalues: {:?}", lpv.a.complex_eigenvalues());
    assert!(pole > 1.0 && pole < 2.0, "unexpected pole {pole}");
    let (x, u) = lpv.equilibrium().expect("equilibrium");
    let (e_r, e_l) = voltages_from_average_difference(u[0], u[1]);
    println!(
        "equilibrium currents ({:.4}, {:.4}) A, voltages ({e_r:.4}, {e_l:.4}) V",
        x[2], x[3]
    );

    let start = |dw: f64| {
        let mut p = PhysicsPlant::new(robot.clone(), Pose::default());
        p.substeps = SUBSTEPS;
        p.set_state(x[0], x[1] + dw, x[2], x[3]);
        p
    };
    // The deviation is measured against the unperturbed run, so the slow drift of the
    // discretised equilibrium itself does not enter.
    let (mut base, mut pert) = (start(0.0), start(1e-4));
    let dt = 1e-3;
    let mut samples = Vec::new();
    // The LPV pole at the two runs' own (v, omega) over the fit window.
    let mut pole_range = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 1..=(WINDOW.1 / dt).round() as usize {
        base.step(e_r, e_l, dt);
        pert.step(e_r, e_l, dt);
        let dev = pert.measurement().omega - base.measurement().omega;
        if k % 50 == 0 && k as f64 * dt >= WINDOW.0 - 1e-9 {
            for mb in [base.measurement(), pert.measurement()] {
                let lam = LpvPlant::new(&robot, mb.v, mb.omega)
                    .a
                    .complex_eigenvalues()
                    .iter()
                    .map(|z| z.re)
                    .fold(f64::MIN, f64::max);
                pole_range = (pole_range.0.min(lam), pole_range.1.max(lam));
            }
        }
        if k % 50 == 0 {
            samples.push((k as f64 * dt, dev.abs().ln()));
        }
    }
    let drift = (base.measurement().omega - 1.2).abs();
    println!(
        "unperturbed run: omega drifted by {drift:.3e} rad/s in {} s",
        WINDOW.1
    );
    assert!(drift < 0.1, "the unperturbed run left the equilibrium");
    // Least-squares slope of ln|deviation| over the window.
    let fit: Vec<_> = samples
        .iter()
        .filter(|(t, _)| *t >= WINDOW.0 - 1e-9)
        .copied()
        .collect();
    let n = fit.len() as f64;
    let (st, sy) = fit.iter().fold((0.0, 0.0), |a, (t, y)| (a.0 + t, a.1 + y));
    let (mt, my) = (st / n, sy / n);
    let (num, den) = fit.iter().fold((0.0, 0.0), |a, (t, y)| {
        (a.0 + (t - mt) * (y - my), a.1 + (t - mt) * (t - mt))
    });
    let rate = num / den;
    let dev_end = samples.last().unwrap().1.exp();
    println!(
        "growth rate {rate:.4} 1/s vs LPV pole {pole:.4} 1/s ({:+.2} %), deviation at the end {dev_end:.3e} rad/s",
        100.0 * (rate / pole - 1.0)
    );
    println!(
        "LPV pole along the two runs: [{:.5}, {:.5}]",
        pole_range.0, pole_range.1
    );
    assert!(dev_end < 0.01, "the deviation left the linear range");
    // The difference of two nearby runs grows at the unstable pole of the linearisation
    // between them (mean-value theorem), which moves with the runs' slow drift from (2, 1.2):
    // the fitted rate must lie in the range of that pole along the two runs over the window
    // (0.3 % wide here). The stable mode's residual (decayed by e^{-(2.69 + 1.39) 0.5} = 0.13
    // at the window's start against the unstable one) and the scheme's O(h) error at the 0.1 ms
    // step must stay inside that range too.
    assert!(
        rate >= pole_range.0 && rate <= pole_range.1,
        "rate {rate} outside the pole range {pole_range:?}"
    );
    assert!(
        pole_range.1 - pole_range.0 < 0.01 * pole,
        "the runs left the operating point"
    );
}
