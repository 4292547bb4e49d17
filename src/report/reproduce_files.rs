//! Files `diffdrive reproduce` writes besides the figures: text files, and run reports whose
//! CSVs keep the outer-tick rows only (unless the full rate is asked for).

use std::path::{Path, PathBuf};

use super::run_report::write_run;
use super::ReportError;
use crate::study::RunResult;

/// Writes `text` to `path`, creating its folder.
pub fn write_text(path: &Path, text: &str) -> Result<(), ReportError> {
    if let Some(d) = path.parent() {
        std::fs::create_dir_all(d).map_err(|source| ReportError::CreateDir {
            path: d.to_path_buf(),
            source,
        })?;
    }
    std::fs::write(path, text).map_err(|source| ReportError::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// Writes a run's report into `dir`; unless `full_rate`, its CSV keeps only the rows of the
/// outer ticks (the `outer_tick` column is 1), the rate at which the controller acts, and the
/// SVG copies of its figures are removed (the PNGs stay); returns the files left.
pub fn write_run_csv(
    r: &RunResult,
    dir: &Path,
    full_rate: bool,
) -> Result<Vec<PathBuf>, ReportError> {
    let files = write_run(r, dir)?;
    if !full_rate {
        for f in files
            .iter()
            .filter(|f| f.extension().is_some_and(|e| e == "csv"))
        {
            let text = std::fs::read_to_string(f).map_err(|source| ReportError::Read {
                path: f.to_path_buf(),
                source,
            })?;
            write_text(f, &outer_rate_rows(&text))?;
        }
        for f in files
            .iter()
            .filter(|f| f.extension().is_some_and(|e| e == "svg"))
        {
            std::fs::remove_file(f).map_err(|source| ReportError::Write {
                path: f.to_path_buf(),
                source,
            })?;
        }
        return Ok(files
            .into_iter()
            .filter(|f| f.extension().is_none_or(|e| e != "svg"))
            .collect());
    }
    Ok(files)
}

/// The header and the rows whose `outer_tick` field is `1` (all rows without that column).
pub fn outer_rate_rows(csv: &str) -> String {
    let mut lines = csv.lines();
    let Some(header) = lines.next() else {
        return String::new();
    };
    let Some(col) = header.split(',').position(|h| h == "outer_tick") else {
        return csv.to_string();
    };
    let mut out = format!("{header}\n");
    for l in lines.filter(|l| l.split(',').nth(col) == Some("1")) {
        out.push_str(l);
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn outer_rate_keeps_the_header_and_the_outer_tick_rows() {
        let csv = "t,x,outer_tick\n0,1,1\n0.001,2,0\n0.002,3,1\n";
        assert_eq!(
            super::outer_rate_rows(csv),
            "t,x,outer_tick\n0,1,1\n0.002,3,1\n"
        );
        assert_eq!(super::outer_rate_rows("t,x\n0,1\n"), "t,x\n0,1\n");
    }
}
