//! CSV tables of f64 columns, written with shortest round-trip number formatting.

use std::path::Path;

use super::error::ReportError;

/// A table of named f64 columns of equal length.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CsvTable {
    /// Column names, one per column.
    pub headers: Vec<String>,
    /// Column data: `columns[c][r]` is row `r` of column `c`.
    pub columns: Vec<Vec<f64>>,
}

/// Format one value: Rust's shortest round-trip `Display` of f64 (infinities are `inf` /
/// `-inf`), and NaN, which every table uses for a value that does not exist (no marginal
/// offset, no finished lap, no contact on a plant without one), as an empty cell. Every
/// non-empty output parses back with `str::parse::<f64>` to the same bits.
pub fn format_value(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else {
        v.to_string()
    }
}

/// Quote a header field if it contains a comma, quote or line break (RFC 4180).
fn quote_header(h: &str) -> String {
    if h.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", h.replace('"', "\"\""))
    } else {
        h.to_string()
    }
}

impl CsvTable {
    /// A table with the given headers and columns (checked when written).
    pub fn new(headers: Vec<String>, columns: Vec<Vec<f64>>) -> Self {
        Self { headers, columns }
    }

    /// Append a named column.
    pub fn push_column(&mut self, header: impl Into<String>, values: Vec<f64>) {
        self.headers.push(header.into());
        self.columns.push(values);
    }

    /// Number of data rows, or an error if the headers and columns are inconsistent.
    pub fn rows(&self) -> Result<usize, ReportError> {
        if self.headers.len() != self.columns.len() {
            return Err(ReportError::InvalidTable(format!(
                "{} headers but {} columns",
                self.headers.len(),
                self.columns.len()
            )));
        }
        let n = self.columns.first().map_or(0, Vec::len);
        if let Some((i, c)) = self.columns.iter().enumerate().find(|(_, c)| c.len() != n) {
            return Err(ReportError::InvalidTable(format!(
                "column {:?} has {} rows but column {:?} has {n}",
                self.headers[i],
                c.len(),
                self.headers[0]
            )));
        }
        Ok(n)
    }

    /// The CSV text: a header row, then one line per row, each ending in `\n`.
    pub fn to_csv_string(&self) -> Result<String, ReportError> {
        let n = self.rows()?;
        let mut out = String::new();
        let header: Vec<String> = self.headers.iter().map(|h| quote_header(h)).collect();
        out.push_str(&header.join(","));
        out.push('\n');
        for r in 0..n {
            for (c, col) in self.columns.iter().enumerate() {
                if c > 0 {
                    out.push(',');
                }
                out.push_str(&format_value(col[r]));
            }
            out.push('\n');
        }
        Ok(out)
    }

    /// Write the table to `path` (the parent directory must exist).
    pub fn write(&self, path: &Path) -> Result<(), ReportError> {
        let text = self.to_csv_string()?;
        std::fs::write(path, text).map_err(|source| ReportError::Write {
            path: path.to_path_buf(),
            source,
        })
    }
}

/// Write a table given row by row: every row must have one value per header.
pub fn write_rows<S: AsRef<str>>(
    path: &Path,
    headers: &[S],
    rows: &[Vec<f64>],
) -> Result<(), ReportError> {
    if let Some((i, row)) = rows
        .iter()
        .enumerate()
        .find(|(_, r)| r.len() != headers.len())
    {
        return Err(ReportError::InvalidTable(format!(
            "row {i} has {} values but there are {} headers",
            row.len(),
            headers.len()
        )));
    }
    let columns = (0..headers.len())
        .map(|c| rows.iter().map(|r| r[c]).collect())
        .collect();
    let headers = headers.iter().map(|h| h.as_ref().to_string()).collect();
    CsvTable::new(headers, columns).write(path)
}
