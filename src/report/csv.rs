//! CSV tables of f64 columns, written with shortest round-trip number formatting: the `csv`
//! crate quotes and joins the fields, [`format_value`] writes each number.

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

    /// The CSV text: a header row, then one line per row, each ending in `\n`; a field with a
    /// comma, quote or line break is quoted (RFC 4180), and so is a row whose only cell is
    /// empty (`""`: a blank line would be skipped by readers). A table without columns is one
    /// empty line.
    pub fn to_csv_string(&self) -> Result<String, ReportError> {
        let n = self.rows()?;
        if self.headers.is_empty() {
            return Ok("\n".to_string());
        }
        let invalid = |e: &dyn std::fmt::Display| ReportError::InvalidTable(e.to_string());
        let mut w = csv::WriterBuilder::new()
            .flexible(true)
            .from_writer(Vec::new());
        w.write_record(&self.headers).map_err(|e| invalid(&e))?;
        let mut row = Vec::with_capacity(self.columns.len());
        for r in 0..n {
            row.clear();
            row.extend(self.columns.iter().map(|col| format_value(col[r])));
            w.write_record(&row).map_err(|e| invalid(&e))?;
        }
        let bytes = w.into_inner().map_err(|e| invalid(&e))?;
        String::from_utf8(bytes).map_err(|e| invalid(&e))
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
