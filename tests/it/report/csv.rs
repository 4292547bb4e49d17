//! Guarantees of the report layer's CSV and JSON output: CSV values round-trip bit for bit
//! (NaN, a missing value, as an empty cell), inconsistent tables are errors rather than panics, and JSON never contains
//! NaN or infinity.

use std::path::PathBuf;

use diffdrive::report::{
    finite_array, finite_or_null, write_json, write_rows, CsvTable, ReportError,
};

/// A fresh, unique output directory under the system temp dir.
fn out_dir(name: &str) -> PathBuf {
    crate::support::scratch::fresh_dir("csv", name)
}

/// Naive CSV reader for plain numeric tables: headers, then columns.
fn read_csv(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).expect("read csv");
    let mut lines = text.lines();
    let headers: Vec<String> = lines
        .next()
        .expect("header row")
        .split(',')
        .map(str::to_string)
        .collect();
    let mut columns = vec![Vec::new(); headers.len()];
    for line in lines {
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(fields.len(), headers.len(), "row {line:?}");
        for (c, f) in fields.iter().enumerate() {
            // An empty cell is a missing value, held as NaN in the table.
            let v = if f.is_empty() {
                f64::NAN
            } else {
                f.parse::<f64>().expect("number")
            };
            columns[c].push(v);
        }
    }
    (headers, columns)
}

/// Same bits, except that any NaN equals any NaN.
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

fn awkward_values() -> Vec<f64> {
    vec![
        0.0,
        -0.0,
        0.1,
        1.0 / 3.0,
        std::f64::consts::PI,
        -2.5e-300,
        f64::MIN_POSITIVE,
        5e-324,
        f64::MAX,
        f64::MIN,
        1e21,
        123_456_789.123_456_79,
        f64::EPSILON,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ]
}

#[test]
fn csv_round_trips_bit_for_bit() {
    let a = awkward_values();
    let b: Vec<f64> = a.iter().map(|v| v * 7.0 + 1e-9).collect();
    let table = CsvTable::new(vec!["t [s]".into(), "v [m/s]".into()], vec![a, b]);
    let path = out_dir("roundtrip").join("table.csv");
    table.write(&path).expect("write");

    let text = std::fs::read_to_string(&path).expect("read");
    assert!(text.starts_with("t [s],v [m/s]\n"));
    assert!(
        text.contains("\n,\n"),
        "NaN written as an empty cell:\n{text}"
    );
    assert!(!text.to_lowercase().contains("nan"), "no NaN text:\n{text}");

    let (headers, columns) = read_csv(&path);
    assert_eq!(headers, table.headers);
    assert_eq!(columns.len(), table.columns.len());
    for (got, want) in columns.iter().zip(&table.columns) {
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(want) {
            assert!(same(*g, *w), "{g:?} != {w:?}");
        }
    }
}

#[test]
fn write_rows_matches_columns() {
    let dir = out_dir("rows");
    let rows = vec![vec![0.0, 1.5], vec![0.1, f64::NAN], vec![0.2, -3e-7]];
    write_rows(&dir.join("rows.csv"), &["x", "y"], &rows).expect("write rows");
    let (headers, columns) = read_csv(&dir.join("rows.csv"));
    assert_eq!(headers, ["x", "y"]);
    for (r, row) in rows.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            assert!(same(columns[c][r], *v));
        }
    }
}

#[test]
fn mismatched_lengths_are_errors() {
    let dir = out_dir("mismatch");
    let table = CsvTable::new(
        vec!["a".into(), "b".into()],
        vec![vec![1.0, 2.0], vec![1.0]],
    );
    let err = table.write(&dir.join("bad.csv")).unwrap_err();
    assert!(matches!(err, ReportError::InvalidTable(_)), "{err}");
    assert!(!dir.join("bad.csv").exists(), "nothing written on error");

    let headers_vs_columns = CsvTable::new(vec!["a".into()], vec![vec![1.0], vec![2.0]]);
    assert!(matches!(
        headers_vs_columns.write(&dir.join("bad2.csv")),
        Err(ReportError::InvalidTable(_))
    ));

    let ragged = vec![vec![1.0, 2.0], vec![3.0]];
    assert!(matches!(
        write_rows(&dir.join("bad3.csv"), &["a", "b"], &ragged),
        Err(ReportError::InvalidTable(_))
    ));
}

#[test]
fn io_errors_name_the_path() {
    let path = out_dir("io").join("missing-dir").join("t.csv");
    let err = CsvTable::new(vec!["a".into()], vec![vec![1.0]])
        .write(&path)
        .unwrap_err();
    assert!(matches!(err, ReportError::Write { .. }));
    assert!(err.to_string().contains("missing-dir"), "{err}");
}

#[test]
fn json_has_no_nan_or_infinity() {
    assert_eq!(finite_or_null(f64::NAN), serde_json::Value::Null);
    assert_eq!(finite_or_null(f64::INFINITY), serde_json::Value::Null);
    assert_eq!(finite_or_null(1.5), serde_json::json!(1.5));
    let v = serde_json::json!({ "gains": finite_array(&[1.0, f64::NAN, f64::NEG_INFINITY]) });
    let path = out_dir("json").join("out.json");
    write_json(&path, &v).expect("write json");
    let text = std::fs::read_to_string(&path).expect("read json");
    let back: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
    assert_eq!(back["gains"], serde_json::json!([1.0, null, null]));
}
