//! Checks the eigenvalue solver (poles) against polynomial roots, closed forms and matrix
//! invariants, including badly non-normal and defective matrices.

use approx::assert_relative_eq;
use diffdrive::linear::{eigenvalues, StateSpace};
use nalgebra::{Complex, DMatrix};

fn close(a: Complex<f64>, b: Complex<f64>, tol: f64) -> bool {
    (a - b).norm() <= tol * (1.0 + b.norm())
}

/// Asserts that `got` and `want` are the same multiset up to `tol`.
fn same_set(got: &[Complex<f64>], want: &[Complex<f64>], tol: f64) {
    assert_eq!(got.len(), want.len());
    let mut used = vec![false; want.len()];
    for g in got {
        let k = (0..want.len())
            .find(|&k| !used[k] && close(*g, want[k], tol))
            .unwrap_or_else(|| panic!("eigenvalue {g} not expected; want {want:?}"));
        used[k] = true;
    }
}

#[test]
fn empty_and_scalar() {
    assert!(eigenvalues(&DMatrix::zeros(0, 0)).unwrap().is_empty());
    let e = eigenvalues(&DMatrix::from_element(1, 1, -3.5)).unwrap();
    assert_eq!(e, vec![Complex::new(-3.5, 0.0)]);
    assert!(eigenvalues(&DMatrix::zeros(2, 3)).is_err());
    assert!(eigenvalues(&DMatrix::from_element(2, 2, f64::NAN)).is_err());
}

#[test]
fn companion_matrix_roots() {
    // (s+1)(s+2)(s+3)(s^2+2s+5) = s^5 + 8 s^4 + 28 s^3 + 58 s^2 + 67 s + 30 (expanded by
    // hand); roots -1, -2, -3, -1 +- 2j.
    let coeffs = [8.0, 28.0, 58.0, 67.0, 30.0];
    let n = coeffs.len();
    let mut a = DMatrix::zeros(n, n);
    for j in 0..n {
        a[(0, j)] = -coeffs[j];
    }
    for i in 1..n {
        a[(i, i - 1)] = 1.0;
    }
    let want = [
        Complex::new(-3.0, 0.0),
        Complex::new(-2.0, 0.0),
        Complex::new(-1.0, -2.0),
        Complex::new(-1.0, 0.0),
        Complex::new(-1.0, 2.0),
    ];
    let got = eigenvalues(&a).unwrap();
    // The three roots with real part -1 tie in the sort key, so compare as a set.
    same_set(&got, &want, 1e-12);
    // Sorted by real part (up to rounding).
    assert!(got.windows(2).all(|w| w[0].re <= w[1].re + 1e-12));
}

#[test]
fn poles_are_sorted_by_real_then_imaginary_part() {
    // Block diagonal: rotation generator (+-2j), -1, and 3.
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[
            0.0, 2.0, 0.0, 0.0, -2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0, -1.0,
        ],
    );
    let sys = StateSpace::new(
        a,
        DMatrix::zeros(4, 1),
        DMatrix::zeros(1, 4),
        DMatrix::zeros(1, 1),
    )
    .unwrap();
    let p = sys.poles();
    assert_relative_eq!(p[0].re, -1.0, epsilon = 1e-14);
    assert!(p[1].re.abs() < 1e-14 && (p[1].im + 2.0).abs() < 1e-14);
    assert!(p[2].re.abs() < 1e-14 && (p[2].im - 2.0).abs() < 1e-14);
    assert_relative_eq!(p[3].re, 3.0, epsilon = 1e-14);
    assert!(!sys.is_stable());
}

#[test]
fn non_normal_triangular_matrix() {
    // Upper triangular with off-diagonal entries 10x the diagonal: the eigenvalues are the
    // diagonal exactly. (With 1e3-1e4 off-diagonals the eigenvalues are so ill-conditioned
    // that rounding in the similarity below already moves them by O(1); no solver can do
    // better, so the test stays in the meaningful range.)
    let n = 6;
    let diag = [-1.0, -2.0, -3.0, -4.0, -5.0, -6.0];
    let a = DMatrix::from_fn(n, n, |i, j| {
        if i == j {
            diag[i]
        } else if j > i {
            10.0 * ((i + 2 * j) as f64).sin()
        } else {
            0.0
        }
    });
    // A similarity with a fixed well-conditioned matrix hides the triangular structure.
    let t = DMatrix::from_fn(n, n, |i, j| {
        if i == j {
            2.0
        } else {
            0.1 * ((i * n + j) as f64).cos()
        }
    });
    let ti = t.clone().try_inverse().unwrap();
    let m = &t * a * ti;
    let want: Vec<Complex<f64>> = diag.iter().map(|&d| Complex::new(d, 0.0)).collect();
    same_set(&eigenvalues(&m).unwrap(), &want, 1e-10);
}

#[test]
fn badly_scaled_matrix_is_balanced() {
    // D A D^-1 with D = diag(2^0, 2^15, 2^30, 2^45): exact in floating point, entries range
    // over 1e-14..1e13, same eigenvalues as A (the roots of the companion polynomial
    // (s+1)(s+2)(s+3)(s+4) = s^4 + 10 s^3 + 35 s^2 + 50 s + 24).
    let coeffs = [10.0, 35.0, 50.0, 24.0];
    let n = 4;
    let a = DMatrix::from_fn(n, n, |i, j| {
        let base = if i == 0 {
            -coeffs[j]
        } else if i == j + 1 {
            1.0
        } else {
            0.0
        };
        base * 2f64.powi(15 * i as i32 - 15 * j as i32)
    });
    let want: Vec<Complex<f64>> = (1..=4).map(|k| Complex::new(-(k as f64), 0.0)).collect();
    same_set(&eigenvalues(&a).unwrap(), &want, 1e-11);
}

#[test]
fn defective_jordan_block() {
    // Jordan block J_3(-2): eigenvalue -2 (triple); perturbation theory allows eps^(1/3) error.
    let a = DMatrix::from_row_slice(3, 3, &[-2.0, 1.0, 0.0, 0.0, -2.0, 1.0, 0.0, 0.0, -2.0]);
    for e in eigenvalues(&a).unwrap() {
        assert!((e - Complex::new(-2.0, 0.0)).norm() < 1e-4, "{e}");
    }
}

#[test]
fn invariants_of_a_dense_matrix() {
    // Sum of eigenvalues = trace, product = determinant, conjugate pairs (independent checks).
    let n = 12;
    let a = DMatrix::from_fn(n, n, |i, j| {
        ((3 * i + 7 * j + 1) as f64).sin() * 2.0 + if i == j { -1.0 } else { 0.0 }
    });
    let e = eigenvalues(&a).unwrap();
    let sum: Complex<f64> = e.iter().sum();
    let prod: Complex<f64> = e.iter().product();
    assert_relative_eq!(sum.re, a.trace(), epsilon = 1e-10 * a.norm());
    assert!(sum.im.abs() < 1e-10 * a.norm());
    let det = a.clone().determinant();
    assert!(
        (prod.re - det).abs() < 1e-9 * det.abs().max(1.0),
        "{prod} vs {det}"
    );
    // Each eigenvalue makes A - lambda I singular (smallest singular value tiny).
    for l in &e {
        let m = a.map(|v| Complex::new(v, 0.0)) - DMatrix::<Complex<f64>>::identity(n, n) * *l;
        let sv = m.singular_values();
        let smin = sv.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(smin < 1e-12 * a.norm(), "sigma_min {smin} at {l}");
    }
}

#[test]
fn permutation_matrix_needs_exceptional_shifts() {
    // The cyclic permutation stalls the Francis iteration with the standard shift alone (for
    // even n, nalgebra's `Schur::try_new` reaches any iteration limit); its eigenvalues are the
    // n-th roots of unity.
    for n in [5, 6, 8, 16] {
        let a = DMatrix::from_fn(n, n, |i, j| if (i + 1) % n == j { 1.0 } else { 0.0 });
        let want: Vec<Complex<f64>> = (0..n)
            .map(|k| Complex::from_polar(1.0, 2.0 * std::f64::consts::PI * k as f64 / n as f64))
            .collect();
        same_set(&eigenvalues(&a).unwrap(), &want, 1e-12);
    }
}
