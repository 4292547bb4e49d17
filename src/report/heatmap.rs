//! Filled maps over a rectangular grid (stability regions, DC-gain maps), saved as SVG and PNG.

use std::path::{Path, PathBuf};

use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::contour::{class_boundary, zero_contour, Segment};
use super::error::{DrawError, ReportError};
use super::figure::{DEFAULT_HEIGHT, DEFAULT_WIDTH};
use super::font::FAMILY;
use super::heatmap_legend::draw_legend_rows;
use super::output::{self, Render};
use super::palette::{viridis, BINARY_FALSE, BINARY_TRUE, UNDEFINED_GREY};
use super::range::{
    format_log_tick, format_tick, on_linear_axis, on_log_axis, pad_range, AXIS_MAX_ABS,
};

/// Number of colour levels of a continuous map (cells are quantised to these, which keeps the
/// SVG small because runs of equal colour merge into one rectangle).
pub const CONTINUOUS_LEVELS: usize = 64;

/// How cell values are turned into colours.
#[derive(Debug, Clone, PartialEq)]
pub enum HeatKind {
    /// The viridis colour scale with a colour bar; `log` colours by `log10(z)` (cells with
    /// `z <= 0` are then undefined). Non-finite cells (and |z| > 1e100, or z outside
    /// [1e-100, 1e100] for `log`) are grey and labelled "undefined".
    Continuous {
        /// Logarithmic colour scale.
        log: bool,
    },
    /// Two colours: `z > 0` is "true", `z <= 0` is "false", NaN is undefined (grey).
    Binary {
        /// Legend text of cells with `z > 0` (e.g. "stable").
        true_label: String,
        /// Legend text of cells with `z <= 0` (e.g. "unstable").
        false_label: String,
    },
}

/// A filled map: cell `z[iy][ix]` is centred on `(x[ix], y[iy])`; cell edges lie half-way
/// between neighbouring centres.
#[derive(Debug, Clone, PartialEq)]
pub struct Heatmap {
    /// Title above the map (may be empty).
    pub title: String,
    /// Label of the x axis, with units.
    pub x_label: String,
    /// Label of the y axis, with units.
    pub y_label: String,
    /// Cell-centre x coordinates, finite and strictly increasing.
    pub x: Vec<f64>,
    /// Cell-centre y coordinates, finite and strictly increasing.
    pub y: Vec<f64>,
    /// Cell values, one row per y: `z.len() == y.len()`, `z[iy].len() == x.len()`.
    pub z: Vec<Vec<f64>>,
    /// Label of the colour bar (continuous) or title of the legend (binary; may be empty).
    pub colorbar_label: String,
    /// Continuous or binary colouring.
    pub kind: HeatKind,
    /// Overlay the `z = 0` contour (continuous: marching squares on the raw values; binary: the
    /// cell-edge boundary between true and false cells).
    pub contour_zero: bool,
}

/// Colour class of one cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Cell {
    Undefined,
    Level(usize),
}

impl Heatmap {
    /// Write `<dir>/<stem>.svg` and `<dir>/<stem>.png` at the default 900x600 px.
    pub fn save(&self, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, ReportError> {
        self.save_sized(dir, stem, DEFAULT_WIDTH, DEFAULT_HEIGHT)
    }

    /// Write `<dir>/<stem>.svg` and `<dir>/<stem>.png` at `width` x `height` px.
    pub fn save_sized(
        &self,
        dir: &Path,
        stem: &str,
        width: u32,
        height: u32,
    ) -> Result<Vec<PathBuf>, ReportError> {
        self.check()?;
        output::save_both(self, dir, stem, width, height)
    }

    /// Reject grids whose shape or coordinates are inconsistent.
    fn check(&self) -> Result<(), ReportError> {
        let bad = |msg: String| Err(ReportError::InvalidHeatmap(msg));
        for (axis, c) in [("x", &self.x), ("y", &self.y)] {
            if c.is_empty() {
                return bad(format!("{axis} has no cell centres"));
            }
            if c.iter().any(|&v| !on_linear_axis(v)) || c.windows(2).any(|w| w[1] <= w[0]) {
                return bad(format!(
                    "{axis} must be strictly increasing and within ±{AXIS_MAX_ABS:e}"
                ));
            }
        }
        if self.z.len() != self.y.len() {
            return bad(format!(
                "z has {} rows but y has {} values",
                self.z.len(),
                self.y.len()
            ));
        }
        if let Some((iy, row)) = self
            .z
            .iter()
            .enumerate()
            .find(|(_, r)| r.len() != self.x.len())
        {
            return bad(format!(
                "z row {iy} has {} values but x has {}",
                row.len(),
                self.x.len()
            ));
        }
        Ok(())
    }

    /// Value used for colouring (log10 for log maps), `None` when undefined.
    fn colour_value(&self, z: f64) -> Option<f64> {
        match self.kind {
            HeatKind::Continuous { log: true } => on_log_axis(z).then(|| z.log10()),
            _ => on_linear_axis(z).then_some(z),
        }
    }

    /// Range of the colour values (log10 for log maps), widened if degenerate.
    fn colour_range(&self) -> (f64, f64) {
        let values = self
            .z
            .iter()
            .flatten()
            .filter_map(|&z| self.colour_value(z));
        let extent = values.fold(None, |acc: Option<(f64, f64)>, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        });
        match extent {
            Some((lo, hi)) if hi > lo => (lo, hi),
            Some(r) => pad_range(r, 0.0),
            None => (0.0, 1.0),
        }
    }

    /// Colour class of every cell.
    fn classify(&self, range: (f64, f64)) -> Vec<Vec<Cell>> {
        self.z
            .iter()
            .map(|row| {
                row.iter()
                    .map(|&z| match &self.kind {
                        HeatKind::Binary { .. } => {
                            if z.is_nan() {
                                Cell::Undefined
                            } else {
                                Cell::Level(usize::from(z > 0.0))
                            }
                        }
                        HeatKind::Continuous { .. } => match self.colour_value(z) {
                            None => Cell::Undefined,
                            Some(v) => {
                                let t = (v - range.0) / (range.1 - range.0);
                                let level = (t * CONTINUOUS_LEVELS as f64).floor();
                                Cell::Level((level.max(0.0) as usize).min(CONTINUOUS_LEVELS - 1))
                            }
                        },
                    })
                    .collect()
            })
            .collect()
    }

    /// Colour of a cell class.
    fn colour(&self, cell: Cell) -> RGBColor {
        match (cell, &self.kind) {
            (Cell::Undefined, _) => UNDEFINED_GREY,
            (Cell::Level(1), HeatKind::Binary { .. }) => BINARY_TRUE,
            (Cell::Level(_), HeatKind::Binary { .. }) => BINARY_FALSE,
            (Cell::Level(k), HeatKind::Continuous { .. }) => {
                viridis((k as f64 + 0.5) / CONTINUOUS_LEVELS as f64)
            }
        }
    }
}

/// Cell edges from cell centres: half-way between neighbours, half a step beyond the ends.
fn edges(c: &[f64]) -> Vec<f64> {
    match c {
        [] => Vec::new(),
        [only] => {
            let (lo, hi) = pad_range((*only, *only), 0.0);
            vec![lo, hi]
        }
        [first, second, ..] => {
            let n = c.len();
            let mut e = Vec::with_capacity(n + 1);
            e.push(first - 0.5 * (second - first));
            e.extend(c.windows(2).map(|w| 0.5 * (w[0] + w[1])));
            e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
            e
        }
    }
}

pub(crate) const MARGIN_TOP: u32 = 10;
const MARGIN_BOTTOM: u32 = 8;
const MARGIN_LEFT: u32 = 8;
const MARGIN_RIGHT: u32 = 16;
const X_LABEL_AREA: u32 = 52;
const Y_LABEL_AREA: u32 = 78;
const TITLE_PX: f64 = 22.0;
const AXIS_LABEL_PX: f64 = 16.0;
const TICK_PX: f64 = 14.0;
pub(crate) const LEGEND_PX: f64 = 14.0;
/// Height of one legend row (swatch plus text) in pixels.
pub(crate) const ROW_PX: i32 = 26;
/// Width of the colour bar in pixels.
const BAR_PX: u32 = 22;

impl Render for Heatmap {
    type Out = ();

    fn render<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError> {
        let area = if self.title.is_empty() {
            root.clone()
        } else {
            // A few pixels between the image's top edge and the title's glyphs.
            root.margin(6, 0, 0, 0)
                .titled(&self.title, (FAMILY, TITLE_PX))?
        };
        let range = self.colour_range();
        let cells = self.classify(range);
        let any_undefined = cells.iter().flatten().any(|&c| c == Cell::Undefined);
        let (ex, ey) = (edges(&self.x), edges(&self.y));

        let contour = self.contour(&cells, &ex, &ey);

        // Side column: colour bar or legend, sized to its text.
        let legend_texts: Vec<&str> = match &self.kind {
            HeatKind::Binary {
                true_label,
                false_label,
            } => vec![true_label, false_label, &self.colorbar_label],
            HeatKind::Continuous { .. } => vec![],
        };
        let longest = legend_texts
            .iter()
            .map(|s| s.chars().count())
            .chain([9, 12]) // "undefined", "zero contour"
            .max()
            .unwrap_or(12);
        let side_w = (40 + 9 * longest as u32).max(150);
        let (w, _) = area.dim_in_pixel();
        let (map_area, side) = area.split_horizontally(w.saturating_sub(side_w));

        self.draw_map(&map_area, &ex, &ey, &cells, &contour)?;

        let mut extras: Vec<(Option<RGBColor>, &str)> = Vec::new();
        if any_undefined {
            extras.push((Some(UNDEFINED_GREY), "undefined"));
        }
        if !contour.is_empty() {
            let label = match self.kind {
                HeatKind::Binary { .. } => "boundary",
                HeatKind::Continuous { .. } => "zero contour",
            };
            extras.push((None, label));
        }
        match &self.kind {
            HeatKind::Binary {
                true_label,
                false_label,
            } => {
                // A swatch only for a class the map has: an all-stable map does not show an
                // "unstable" entry.
                let has = |t: bool| {
                    cells
                        .iter()
                        .flatten()
                        .any(|&c| matches!(c, Cell::Level(k) if (k == 1) == t))
                };
                let mut rows = Vec::new();
                if has(true) {
                    rows.push((Some(BINARY_TRUE), true_label.as_str()));
                }
                if has(false) {
                    rows.push((Some(BINARY_FALSE), false_label.as_str()));
                }
                rows.extend(extras);
                draw_legend_rows(&side, &self.colorbar_label, &rows)
            }
            HeatKind::Continuous { log } => {
                let (_, h) = side.dim_in_pixel();
                let extra_px = ROW_PX as u32 * extras.len() as u32;
                let bottom = MARGIN_BOTTOM + X_LABEL_AREA + extra_px;
                let bar_bottom = h.saturating_sub(bottom) as i32;
                let (lo, hi) = if *log {
                    (10f64.powf(range.0), 10f64.powf(range.1))
                } else {
                    range
                };
                // A log axis labels powers of ten (and their multiples): under a decade it may
                // have none to label, so the bar is then drawn on a linear value axis, each
                // colour still at the value it stands for.
                if *log && range.1 - range.0 >= 1.0 {
                    self.draw_colour_bar(&side, bottom, (lo..hi).log_scale(), range)?;
                } else {
                    self.draw_colour_bar(&side, bottom, lo..hi, range)?;
                }
                let legend = side.margin(bar_bottom as u32 + 6, 0, 0, 0);
                draw_legend_rows(&legend, "", &extras)
            }
        }
    }
}

impl Heatmap {
    /// The zero contour (continuous) or the class boundary (binary), if asked for.
    fn contour(&self, cells: &[Vec<Cell>], ex: &[f64], ey: &[f64]) -> Vec<Segment> {
        if !self.contour_zero {
            Vec::new()
        } else if let HeatKind::Binary { .. } = self.kind {
            let class: Vec<Vec<Option<bool>>> = cells
                .iter()
                .map(|r| {
                    r.iter()
                        .map(|c| match c {
                            Cell::Undefined => None,
                            Cell::Level(k) => Some(*k == 1),
                        })
                        .collect()
                })
                .collect();
            class_boundary(ex, ey, &class)
        } else {
            zero_contour(&self.x, &self.y, &self.z)
        }
    }

    /// Draw the cells, axes and contour.
    fn draw_map<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        ex: &[f64],
        ey: &[f64],
        cells: &[Vec<Cell>],
        contour: &[Segment],
    ) -> Result<(), DrawError> {
        let (x_range, y_range) = ((ex[0], ex[ex.len() - 1]), (ey[0], ey[ey.len() - 1]));
        let mut chart = ChartBuilder::on(area)
            .margin_top(MARGIN_TOP)
            .margin_bottom(MARGIN_BOTTOM)
            .margin_left(MARGIN_LEFT)
            .margin_right(MARGIN_RIGHT)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)?;

        // One rectangle per run of equal-colour cells in a row.
        let mut rects = Vec::new();
        for (iy, row) in cells.iter().enumerate() {
            let mut start = 0;
            for ix in 1..=row.len() {
                if ix == row.len() || row[ix] != row[start] {
                    rects.push(Rectangle::new(
                        [(ex[start], ey[iy]), (ex[ix], ey[iy + 1])],
                        self.colour(row[start]).filled(),
                    ));
                    start = ix;
                }
            }
        }
        chart.draw_series(rects)?;

        let plot_px = chart.plotting_area().dim_in_pixel();
        let (xs, ys) = (x_range.1 - x_range.0, y_range.1 - y_range.0);
        let x_fmt = |v: &f64| format_tick(*v, xs);
        let y_fmt = |v: &f64| format_tick(*v, ys);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .axis_desc_style((FAMILY, AXIS_LABEL_PX))
            .label_style((FAMILY, TICK_PX))
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .x_labels((plot_px.0 / 90).clamp(3, 10) as usize)
            .y_labels((plot_px.1 / 45).clamp(3, 10) as usize)
            .axis_style(BLACK.mix(0.8))
            .draw()?;

        chart.draw_series(std::iter::once(Rectangle::new(
            [(x_range.0, y_range.0), (x_range.1, y_range.1)],
            BLACK.mix(0.8),
        )))?;
        let style = ShapeStyle {
            color: BLACK.to_rgba(),
            filled: false,
            stroke_width: 2,
        };
        chart.draw_series(
            contour
                .iter()
                .map(|&(a, b)| PathElement::new(vec![a, b], style)),
        )?;
        Ok(())
    }

    /// Draw a vertical colour bar with ticks and label on its right; `bottom` is the space left
    /// below it in pixels and `range` the colour-value range (log10 for log maps).
    fn draw_colour_bar<DB, YS>(
        &self,
        side: &DrawingArea<DB, Shift>,
        bottom: u32,
        y_spec: YS,
        range: (f64, f64),
    ) -> Result<(), DrawError>
    where
        DB: DrawingBackend,
        YS: AsRangedCoord<Value = f64> + Clone,
        YS::CoordDescType: ValueFormatter<f64>,
    {
        let (w, _) = side.dim_in_pixel();
        // Tick labels plus the rotated colour-bar label; the rest of the column stays empty.
        let label_area = 78u32.min(w.saturating_sub(BAR_PX + 4));
        let mut chart = ChartBuilder::on(side)
            .margin_top(MARGIN_TOP)
            .margin_bottom(bottom)
            .margin_left(4)
            .margin_right(w.saturating_sub(4 + BAR_PX + label_area))
            .right_y_label_area_size(label_area)
            .build_cartesian_2d(0f64..1f64, y_spec.clone())?
            .set_secondary_coord(0f64..1f64, y_spec);

        let log = matches!(self.kind, HeatKind::Continuous { log: true });
        let to_value = |c: f64| if log { 10f64.powf(c) } else { c };
        let step = (range.1 - range.0) / CONTINUOUS_LEVELS as f64;
        chart.draw_series((0..CONTINUOUS_LEVELS).map(|k| {
            let c0 = range.0 + step * k as f64;
            Rectangle::new(
                [(0.0, to_value(c0)), (1.0, to_value(c0 + step))],
                viridis((k as f64 + 0.5) / CONTINUOUS_LEVELS as f64).filled(),
            )
        }))?;
        chart.draw_series(std::iter::once(Rectangle::new(
            [(0.0, to_value(range.0)), (1.0, to_value(range.1))],
            BLACK.mix(0.6),
        )))?;

        let span = to_value(range.1) - to_value(range.0);
        let fmt = |v: &f64| {
            if log {
                format_log_tick(*v)
            } else {
                format_tick(*v, span)
            }
        };
        chart
            .configure_secondary_axes()
            .y_desc(self.colorbar_label.as_str())
            .axis_desc_style((FAMILY, AXIS_LABEL_PX))
            .label_style((FAMILY, TICK_PX))
            .y_label_formatter(&fmt)
            .y_labels(8)
            .set_all_tick_mark_size(6)
            .draw()?;
        Ok(())
    }
}
