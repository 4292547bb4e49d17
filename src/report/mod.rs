//! Report layer: figures (SVG + PNG), heatmaps, CSV tables and JSON files.
//!
//! Figures are described declaratively ([`Figure`], [`Panel`], [`Series`], [`Heatmap`]) and drawn
//! by plotters with the bundled DejaVu Sans font, so no system font library is needed.

mod clip;
mod contour;
mod font;
mod output;
mod render;

pub mod error;
pub mod figure;
pub mod heatmap;
pub mod palette;
pub mod range;

pub use error::ReportError;
pub use figure::{Figure, Panel, PanelLayout, Series, SeriesStyle, DEFAULT_HEIGHT, DEFAULT_WIDTH};
pub use range::equal_aspect_ranges;
pub use heatmap::{HeatKind, Heatmap, CONTINUOUS_LEVELS};
