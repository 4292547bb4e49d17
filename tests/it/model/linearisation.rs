//! Every linearisation in `model` equals central finite differences of the nonlinear right-hand
//! side it comes from, to 1e-6 (relative to the entry scale), and the affine terms make the
//! linear models exact at their operating points.
#![allow(clippy::needless_range_loop)] // index loops mirror the matrix notation

use diffdrive::model::{
    accelerations, nonlinear_rhs, LinearDynamics, LpvKinematics, LpvPlant, NonlinearState, Pose,
};
use diffdrive::robot::Robot;

fn operating_points() -> Vec<(f64, f64, f64)> {
    // (d, v_eq, omega_eq): the paper's P1/P2 at (2, 1.2), plus off-nominal points.
    vec![
        (0.04, 2.0, 1.2),
        (-0.04, 2.0, 1.2),
        (0.025, 0.5, -0.7),
        (-0.06, 3.7, 2.5),
    ]
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-6 * scale.max(1.0)
}

#[test]
fn eq2_linearisation_matches_finite_differences() {
    for (d, v, w) in operating_points() {
        let robot = Robot::table1().with_cg_offset(d);
        let lin = LinearDynamics::new(&robot, v, w);
        let h = 1e-6;
        let f = |v: f64, w: f64| accelerations(&robot, v, w, 0.0, 0.0);
        let (fv_p, fv_m) = (f(v + h, w), f(v - h, w));
        let (fw_p, fw_m) = (f(v, w + h), f(v, w - h));
        let fd = [
            [(fv_p.0 - fv_m.0) / (2.0 * h), (fw_p.0 - fw_m.0) / (2.0 * h)],
            [(fv_p.1 - fv_m.1) / (2.0 * h), (fw_p.1 - fw_m.1) / (2.0 * h)],
        ];
        for i in 0..2 {
            for j in 0..2 {
                assert!(
                    close(lin.a[(i, j)], fd[i][j], 1.0),
                    "A[{i},{j}] = {} vs FD {} at d={d}",
                    lin.a[(i, j)],
                    fd[i][j]
                );
            }
        }
        // Affine term: A x_eq + E = f(x_eq).
        let f0 = f(v, w);
        let ax = lin.a * nalgebra::Vector2::new(v, w) + lin.e;
        assert!(close(ax[0], f0.0, 1.0) && close(ax[1], f0.1, 1.0));
        // B = diag(1/m_hat, 1/I_hat): derivative with respect to F and tau.
        let (df, _) = accelerations(&robot, v, w, 1.0, 0.0);
        assert!(close(lin.b[(0, 0)], df - f0.0, 1.0));
    }
}

#[test]
fn eq3_lpv_plant_matches_finite_differences_of_the_full_model() {
    for (d, v, w) in operating_points() {
        let robot = Robot::table1().with_cg_offset(d);
        let p = LpvPlant::new(&robot, v, w);
        let (x_eq, u_eq) = p.equilibrium().expect("equilibrium exists");
        let (er, el) = (u_eq[0] + 0.5 * u_eq[1], u_eq[0] - 0.5 * u_eq[1]);
        let state = |x: [f64; 4]| NonlinearState {
            v: x[0],
            omega: x[1],
            i_r: x[2],
            i_l: x[3],
            pose: Pose::default(),
        };
        let rhs = |x: [f64; 4], er: f64, el: f64| {
            let r = nonlinear_rhs(&robot, &state(x), er, el);
            [r.v, r.omega, r.i_r, r.i_l]
        };
        let x0 = [x_eq[0], x_eq[1], x_eq[2], x_eq[3]];
        // The equilibrium of the linear model is an equilibrium of the nonlinear one (an
        // independent check of the affine term and of `equilibrium`).
        let f0 = rhs(x0, er, el);
        for (i, fi) in f0.iter().enumerate() {
            assert!(
                fi.abs() < 1e-8,
                "rate {i} = {fi} at the equilibrium (d={d})"
            );
        }
        for j in 0..4 {
            let h = 1e-6 * x0[j].abs().max(1.0);
            let (mut xp, mut xm) = (x0, x0);
            xp[j] += h;
            xm[j] -= h;
            let (fp, fm) = (rhs(xp, er, el), rhs(xm, er, el));
            for i in 0..4 {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                let scale = p.a.column(j).amax();
                assert!(
                    close(p.a[(i, j)], fd, scale),
                    "A_p[{i},{j}] = {} vs FD {fd} (d={d}, v={v}, w={w})",
                    p.a[(i, j)]
                );
            }
        }
        // B_p: derivative with respect to (e_bar, delta_e) through M.
        for (k, (der, del)) in [(1.0, 1.0), (0.5, -0.5)].into_iter().enumerate() {
            let h = 1e-3;
            let fp = rhs(x0, er + h * der, el + h * del);
            for i in 0..4 {
                let fd = (fp[i] - f0[i]) / h;
                assert!(close(p.b[(i, k)], fd, 1e3), "B_p[{i},{k}]");
            }
        }
        // E_p makes the linear model exact at the operating point: A x_eq + B u_eq + E = 0.
        let lin = p.a * x_eq + p.b * u_eq + p.e;
        assert!(lin.amax() < 1e-8);
    }
}

#[test]
fn eq1_lpv_kinematics_matches_the_euler_unicycle_to_first_order() {
    let dt = 1.0 / 15.0;
    for (theta_r, v_r) in [(0.3, 2.0), (-2.5, 1.1), (4.0, 0.2)] {
        let k = LpvKinematics::new(theta_r, v_r, dt);
        let euler = |x: f64, y: f64, th: f64, v: f64, w: f64| {
            [x + dt * v * th.cos(), y + dt * v * th.sin(), th + dt * w]
        };
        // Exact at the linearisation point.
        let (x, y) = (1.5, -0.7);
        let lin = k.step(&nalgebra::Vector3::new(x, y, theta_r), v_r, 0.4);
        let nl = euler(x, y, theta_r, v_r, 0.4);
        for i in 0..3 {
            assert!((lin[i] - nl[i]).abs() < 1e-12);
        }
        // Jacobians by central differences.
        let h = 1e-6;
        let fd_theta: Vec<f64> = (0..3)
            .map(|i| {
                (euler(x, y, theta_r + h, v_r, 0.4)[i] - euler(x, y, theta_r - h, v_r, 0.4)[i])
                    / (2.0 * h)
            })
            .collect();
        let fd_v: Vec<f64> = (0..3)
            .map(|i| {
                (euler(x, y, theta_r, v_r + h, 0.4)[i] - euler(x, y, theta_r, v_r - h, 0.4)[i])
                    / (2.0 * h)
            })
            .collect();
        for i in 0..3 {
            assert!((k.a[(i, 2)] - fd_theta[i]).abs() < 1e-8);
            assert!((k.b[(i, 0)] - fd_v[i]).abs() < 1e-8);
        }
    }
}
