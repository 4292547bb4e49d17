//! The report layer's files and figures (`src/report`).

mod captions;
mod csv;
mod csv_bytes;
mod figures;
mod no_nan;
mod raster;
mod run_csv_columns;
