//! The LPV model frozen at (2 m/s, 1.2 rad/s) departs from the nonlinear model as the manoeuvre
//! leaves the operating point, and only at second order: the linearisation error of a smooth
//! nonlinearity is c2 a^2 + c3 a^3 + ... in the departure a, so the exponent
//! p(a) = log2(D(2a) / D(a)) of the difference D tends to 2 as a -> 0, its distance from 2
//! shrinking in proportion to a (the cubic term's relative weight c3 a / c2), so the
//! extrapolated limit of p is 2 (a first-order error, a wrong entry of A say, adds a term
//! linear in a, whose exponent is 1); at zero departure
//! both rest at the same equilibrium. (Against the physics plant the same study has a floor of a
//! few mrad/s from its first-order 1 ms step, which `diffdrive validate` reports.)

use diffdrive::plant::PlantKind;
use diffdrive::scene::load_scene;
use diffdrive::study::validate::departure_study;
use std::path::Path;

#[test]
fn difference_grows_quadratically_with_departure() {
    let scene =
        load_scene(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/validation/validate.ron"))
            .unwrap();
    let amps = [0.0, 0.025, 0.05, 0.1, 0.2];
    let dep = departure_study(&scene, PlantKind::Nonlinear, &amps);
    for robot in ["p1", "p2"] {
        let d: Vec<_> = dep.iter().filter(|d| d.robot == robot).collect();
        assert_eq!(d.len(), amps.len());
        // At the operating point both models hold the same equilibrium.
        assert!(d[0].max_abs_omega < 1e-9, "{robot}: {:?}", d[0]);
        let p: Vec<f64> = (1..amps.len() - 1)
            .map(|k| (d[k + 1].max_abs_omega / d[k].max_abs_omega).log2())
            .collect();
        println!("{robot}: exponents {p:?} for a = 0.025..0.05, 0.05..0.1, 0.1..0.2");
        // The deviation from 2 is O(a): it halves with a (the a^2 term of the deviation may
        // move the ratio off 1/2; 0.65 leaves it 30 % of the halving).
        for w in p.windows(2) {
            let (small, large) = ((w[0] - 2.0).abs(), (w[1] - 2.0).abs());
            assert!(small < 0.65 * large, "{robot}: exponents {p:?}");
        }
        // So the limit a -> 0 is the Richardson extrapolation 2 p(a) - p(2a) (the O(a) part
        // cancels): it must be 2, to well within the deviation it removed (a tenth of it).
        let limit = 2.0 * p[0] - p[1];
        assert!(
            (limit - 2.0).abs() < 0.1 * (p[0] - 2.0).abs(),
            "{robot}: limit {limit}, exponents {p:?}"
        );
    }
}
