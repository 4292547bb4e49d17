//! Report layer: figures (SVG + PNG), heatmaps, CSV tables and JSON files.
//!
//! Figures are described declaratively ([`Figure`], [`Panel`], [`Series`], [`Heatmap`]), drawn
//! once to SVG by plotters and rasterised to PNG by resvg, both with the bundled DejaVu Sans font,
//! so no system font library is needed.

mod clip;
mod contour;
mod font;
mod heatmap_legend;
mod legend;
mod output;
mod raster;
mod render;
mod series_draw;

pub mod claim_text;
pub mod csv;
pub mod doc;
pub mod effects_report;
pub mod error;
pub mod figure;
pub mod heatmap;
pub mod json;
pub mod lap_svg;
pub mod lap_time_figure;
pub mod loop_report;
pub mod loop_summary;
pub mod palette;
pub mod plant_text;
pub mod range;
pub mod reproduce_doc;
pub mod reproduce_files;
pub mod reproduce_json;
pub mod run_report;
pub mod run_summary;
pub mod sweep_figures;
pub mod sweep_summary;
pub mod validate_figures;

pub use csv::{format_value, write_rows, CsvTable};
pub use error::ReportError;
pub use figure::{Figure, Panel, PanelLayout, Series, SeriesStyle, DEFAULT_HEIGHT, DEFAULT_WIDTH};
pub use heatmap::{HeatKind, Heatmap, CONTINUOUS_LEVELS};
pub use json::{finite_array, finite_or_null, write_json, write_json_value};
pub use range::equal_aspect_ranges;
