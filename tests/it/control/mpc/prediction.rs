//! The condensed prediction of eq. (17) equals the step-by-step simulation of eq. (16); the
//! MPC's own discretisation of eq. (5) agrees with `crate::linear::c2d_affine`.

use diffdrive::control::mpc::{
    discretize_inner, simulate, Condensed, InnerDiscretizer, InnerMethod, LpvInner, State,
    StepModel,
};
use diffdrive::control::PiGains;
use diffdrive::linear::{c2d_affine, C2dMethod};
use diffdrive::robot::Robot;
use nalgebra::{DMatrix, DVector, Vector2};

fn inner(d: f64, gains: PiGains, method: InnerMethod) -> LpvInner {
    LpvInner {
        robot: Robot::table1().with_cg_offset(d),
        gains,
        method,
    }
}

/// Step models along a curving operating trajectory.
fn steps(disc: &dyn InnerDiscretizer, h: usize, dt: f64) -> Vec<StepModel> {
    (0..h)
        .map(|k| {
            let s = k as f64;
            StepModel::linearize(disc, 0.3 + 0.2 * s, 1.5 + 0.03 * s, 1.2 - 0.1 * s, dt)
        })
        .collect()
}

fn check_condensed(disc: &dyn InnerDiscretizer, h: usize) {
    let dt = 1.0 / 15.0;
    let st = steps(disc, h, dt);
    let mut x0 = State::zeros();
    for i in 0..11 {
        x0[i] = 0.1 * (i as f64 + 1.0) * if i % 2 == 0 { 1.0 } else { -1.0 };
    }
    x0[3] = 1.4;
    x0[4] = 0.9;
    let u0 = Vector2::new(1.9, 0.7);
    let du = DVector::from_fn(2 * h, |i, _| 0.05 * ((i as f64) * 0.7).sin());
    let c = Condensed::build(&st);
    let pred = c.predict(&x0, &u0, &du);
    let inputs = Condensed::inputs(&u0, &du);
    let sim = simulate(&st, &x0, &inputs);
    assert_eq!(pred.len(), h);
    for (k, (a, b)) in pred.iter().zip(&sim).enumerate() {
        let scale = 1.0 + b.amax();
        let err = (a - b).amax() / scale;
        assert!(err < 1e-10, "step {k}: relative error {err:e}");
    }
    // U = I u0 + K dU, and T, V, W, Z have the printed shapes.
    assert_eq!(inputs[0], u0 + Vector2::new(du[0], du[1]));
    assert_eq!((c.t.nrows(), c.t.ncols()), (11 * h, 11));
    assert_eq!((c.v.nrows(), c.v.ncols()), (11 * h, 2));
    assert_eq!(c.w.len(), 11 * h);
    assert_eq!((c.z.nrows(), c.z.ncols()), (11 * h, 2 * h));
    // Z is block lower triangular.
    for k in 0..h {
        for j in (k + 1)..h {
            assert!(c.z.view((11 * k, 2 * j), (11, 2)).amax() == 0.0);
        }
    }
}

#[test]
fn condensed_equals_forward_simulation_zoh() {
    for h in [1, 5, 15, 25] {
        check_condensed(&inner(0.04, PiGains::D1, InnerMethod::Zoh), h);
        check_condensed(&inner(-0.04, PiGains::D2, InnerMethod::Zoh), h);
    }
}

#[test]
fn condensed_equals_forward_simulation_tustin() {
    check_condensed(&inner(-0.04, PiGains::D2, InnerMethod::Tustin), 15);
}

#[test]
fn discretisation_matches_the_linear_toolkit() {
    let dt = 1.0 / 15.0;
    for (d, g) in [(0.04, PiGains::D1), (-0.04, PiGains::D2)] {
        for (method, lin) in [
            (InnerMethod::Zoh, C2dMethod::Zoh),
            (InnerMethod::Tustin, C2dMethod::Tustin { prewarp: None }),
        ] {
            let li = inner(d, g, method);
            let cl = li.continuous(2.0, 1.2);
            let ours = discretize_inner(&cl, dt, method);
            let a = DMatrix::from_column_slice(8, 8, cl.a.as_slice());
            let b = DMatrix::from_column_slice(8, 2, cl.b.as_slice());
            let e = DVector::from_column_slice(cl.e.as_slice());
            let (ad, bd, ed) = c2d_affine(&a, &b, &e, dt, lin).unwrap();
            let rel = |x: &[f64], y: &[f64]| {
                let m = y.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                x.iter()
                    .zip(y)
                    .map(|(p, q)| (p - q).abs())
                    .fold(0.0, f64::max)
                    / m
            };
            assert!(
                rel(ours.a.as_slice(), ad.as_slice()) < 1e-10,
                "{method:?} A"
            );
            assert!(
                rel(ours.b.as_slice(), bd.as_slice()) < 1e-10,
                "{method:?} B"
            );
            assert!(
                rel(ours.e.as_slice(), ed.as_slice()) < 1e-10,
                "{method:?} E"
            );
        }
    }
}

#[test]
fn zoh_step_matches_fine_integration_of_the_continuous_loop() {
    // The ZOH model is exact for a held command: compare with 20000 RK4 steps.
    let li = inner(-0.04, PiGains::D2, InnerMethod::Zoh);
    let cl = li.continuous(2.0, 1.2);
    let dt = 1.0 / 15.0;
    let d = li.discrete(2.0, 1.2, dt);
    let u = nalgebra::Vector2::new(2.0, 1.0);
    let mut x = nalgebra::SVector::<f64, 8>::zeros();
    x[0] = 1.8;
    x[1] = 1.1;
    let expected = d.a * x + d.b * u + d.e;
    let n = 20000;
    let h = dt / n as f64;
    let f = |x: &nalgebra::SVector<f64, 8>| cl.a * x + cl.b * u + cl.e;
    for _ in 0..n {
        let k1 = f(&x);
        let k2 = f(&(x + k1 * (0.5 * h)));
        let k3 = f(&(x + k2 * (0.5 * h)));
        let k4 = f(&(x + k3 * h));
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    let err = (x - expected).amax() / (1.0 + x.amax());
    assert!(err < 1e-9, "relative error {err:e}");
}
