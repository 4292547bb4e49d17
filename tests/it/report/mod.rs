//! The report layer's files and figures (`src/report`).

mod csv;
mod figures;
mod no_nan;
