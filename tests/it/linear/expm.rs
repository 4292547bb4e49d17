//! Checks the matrix exponential against closed forms (rotation, diagonal, nilpotent,
//! triangular) on every Padé branch, including heavy scaling and squaring.

use approx::assert_relative_eq;
use diffdrive::linear::expm;
use nalgebra::DMatrix;

fn max_abs_diff(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).iter().map(|v| v.abs()).fold(0.0, f64::max)
}

#[test]
fn rotation_generator() {
    // expm([[0, t], [-t, 0]]) = [[cos t, sin t], [-sin t, cos t]]; norms from 1e-3 to 100
    // exercise Padé 3..13 and up to 5 squarings.
    for &t in &[1e-3f64, 0.1, 0.5, 1.5, 3.0, 10.0, 100.0] {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, t, -t, 0.0]);
        let want = DMatrix::from_row_slice(2, 2, &[t.cos(), t.sin(), -t.sin(), t.cos()]);
        let e = expm(&a).unwrap();
        // Rounding of t itself makes cos/sin of 100 uncertain at ~1e-14 relative to t.
        assert!(max_abs_diff(&e, &want) < 2e-14 * t.max(1.0), "t = {t}: {e}");
    }
}

#[test]
fn diagonal() {
    let d = [-20.0, -1.0, 0.0, 0.3, 2.0, 7.0];
    let a = DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&d));
    let e = expm(&a).unwrap();
    for i in 0..d.len() {
        assert_relative_eq!(e[(i, i)], d[i].exp(), max_relative = 1e-14);
        for j in 0..d.len() {
            if i != j {
                assert_eq!(e[(i, j)], 0.0);
            }
        }
    }
}

#[test]
fn nilpotent() {
    // N^3 = 0, so expm(N t) = I + N t + N^2 t^2 / 2 exactly.
    for &t in &[0.01f64, 1.0, 50.0] {
        let n = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]) * t;
        let want = DMatrix::identity(3, 3) + &n + &n * &n * 0.5;
        let e = expm(&n).unwrap();
        assert!(
            max_abs_diff(&e, &want) < 1e-14 * want.norm(),
            "t = {t}: {e}"
        );
    }
}

#[test]
fn upper_triangular_two_by_two() {
    // expm([[a, b], [0, c]]) = [[e^a, b (e^a - e^c)/(a - c)], [0, e^c]] (closed form).
    let (a, b, c) = (-1.0f64, 5.0f64, -3.0f64);
    let m = DMatrix::from_row_slice(2, 2, &[a, b, 0.0, c]);
    let e = expm(&m).unwrap();
    assert_relative_eq!(e[(0, 0)], a.exp(), max_relative = 1e-14);
    assert_relative_eq!(e[(1, 1)], c.exp(), max_relative = 1e-14);
    assert_relative_eq!(
        e[(0, 1)],
        b * (a.exp() - c.exp()) / (a - c),
        max_relative = 1e-14
    );
    assert_eq!(e[(1, 0)], 0.0);
}

#[test]
fn errors_and_empty() {
    assert!(expm(&DMatrix::zeros(2, 3)).is_err());
    assert!(expm(&DMatrix::from_element(2, 2, f64::NAN)).is_err());
    assert!(expm(&DMatrix::from_element(1, 1, 1e6)).is_err());
    assert_eq!(expm(&DMatrix::zeros(0, 0)).unwrap().shape(), (0, 0));
    assert_eq!(
        expm(&DMatrix::zeros(3, 3)).unwrap(),
        DMatrix::identity(3, 3)
    );
}
