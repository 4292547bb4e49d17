//! Guarantee: a CSV table's bytes follow the documented format: a header row then one line per
//! row, each ending in `\n`; cells joined by `,`; each number in Rust's shortest round-trip
//! `Display` (`inf`, `-inf`, `-0`), NaN as an empty cell; a header with a comma, quote or line
//! break quoted, its quotes doubled (RFC 4180); a row whose only cell is empty is `""`.
//! Expected bytes are written out by hand.

use diffdrive::report::CsvTable;

fn table(headers: &[&str], columns: Vec<Vec<f64>>) -> String {
    let headers = headers.iter().map(|h| h.to_string()).collect();
    CsvTable::new(headers, columns)
        .to_csv_string()
        .expect("a consistent table")
}

#[test]
fn numbers_use_the_shortest_display_and_nan_is_an_empty_cell() {
    let got = table(
        &["a", "b", "c"],
        vec![
            vec![1.0, f64::NAN, 0.1],
            vec![f64::INFINITY, -0.0, 1e-7],
            vec![f64::NEG_INFINITY, 2.5, -3.0],
        ],
    );
    assert_eq!(got, "a,b,c\n1,inf,-inf\n,-0,2.5\n0.1,0.0000001,-3\n");
}

#[test]
fn headers_with_commas_quotes_or_line_breaks_are_quoted() {
    let got = table(
        &["plain", "x, m", "say \"hi\"", "two\nlines"],
        vec![vec![1.0]; 4],
    );
    assert_eq!(
        got,
        "plain,\"x, m\",\"say \"\"hi\"\"\",\"two\nlines\"\n1,1,1,1\n"
    );
}

/// A row whose only cell is empty is written `""`, not as a blank line, which CSV readers skip
/// (RFC 4180 has no empty record).
#[test]
fn a_table_of_one_column_writes_a_nan_as_a_quoted_empty_cell() {
    assert_eq!(
        table(&["x"], vec![vec![1.0, f64::NAN, 2.0]]),
        "x\n1\n\"\"\n2\n"
    );
}

#[test]
fn a_table_without_columns_is_one_empty_line() {
    assert_eq!(table(&[], vec![]), "\n");
}

#[test]
fn a_table_without_rows_is_its_header_line() {
    assert_eq!(table(&["t", "v"], vec![vec![], vec![]]), "t,v\n");
}
