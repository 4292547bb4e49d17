//! Drawing a [`Figure`] with plotters: grid layout, axes, series, legend and reference lines.

use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::clip::Window;
use super::error::{DrawError, ReportError};
use super::figure::{Figure, Panel, PanelLayout, SeriesStyle};
use super::font::FAMILY;
use super::legend::legend_corner;
use super::output::Render;
use super::palette::tab10;
use super::range::{
    equal_aspect_ranges, finite_extent, format_log_tick, format_tick, on_linear_axis, on_log_axis,
    pad_log_range, pad_range, AXIS_MAX_ABS, LOG_AXIS_MIN,
};
use super::series_draw::{draw_series, Chart};

/// Space between a panel's border and its axes, in pixels.
const MARGIN_TOP: u32 = 8;
const MARGIN_BOTTOM: u32 = 8;
const MARGIN_LEFT: u32 = 8;
const MARGIN_RIGHT: u32 = 22;
/// Room for the x tick labels and the x axis label.
const X_LABEL_AREA: u32 = 52;
/// Room for the y tick labels and the (rotated) y axis label.
const Y_LABEL_AREA: u32 = 72;
/// Font sizes in pixels.
const FIGURE_TITLE_PX: f64 = 26.0;
const PANEL_TITLE_PX: f64 = 19.0;
const AXIS_LABEL_PX: f64 = 16.0;
const TICK_PX: f64 = 14.0;
const LEGEND_PX: f64 = 14.0;
/// Space above a figure title, in pixels.
const TITLE_TOP_PX: u32 = 6;
/// Line width of series, in pixels.
pub(crate) const LINE_WIDTH: u32 = 2;
/// Marker radius of point series, in pixels.
pub(crate) const MARKER_RADIUS: i32 = 3;
/// Smallest grid cell a panel may get, in pixels.
const MIN_CELL: (u32, u32) = (180, 140);

/// Reject figure descriptions that cannot be drawn meaningfully.
pub(crate) fn check_figure(fig: &Figure) -> Result<(), ReportError> {
    let bad = |msg: String| Err(ReportError::InvalidFigure(msg));
    if fig.panels.is_empty() {
        return bad("a figure needs at least one panel".into());
    }
    let (cols, rows) = grid_shape(fig);
    let (cell_w, cell_h) = (fig.width / cols as u32, fig.height / rows as u32);
    if cell_w < MIN_CELL.0 || cell_h < MIN_CELL.1 {
        return bad(format!(
            "{} panels in {cols} columns leave {cell_w}x{cell_h} px each on a {}x{} px figure; \
             at least {}x{} px are needed",
            fig.panels.len(),
            fig.width,
            fig.height,
            MIN_CELL.0,
            MIN_CELL.1
        ));
    }
    for p in &fig.panels {
        let name = &p.title;
        if p.log_x && p.equal_aspect {
            return bad(format!(
                "panel {name:?}: equal aspect cannot be combined with a log x axis"
            ));
        }
        for (axis, r) in [("x", p.x_range), ("y", p.y_range)] {
            if let Some((lo, hi)) = r {
                if !(on_linear_axis(lo) && on_linear_axis(hi) && lo < hi) {
                    return bad(format!(
                        "panel {name:?}: {axis} range ({lo}, {hi}) must be increasing and \
                         within ±{AXIS_MAX_ABS:e}"
                    ));
                }
            }
        }
        if let (true, Some((lo, _))) = (p.log_x, p.x_range) {
            if !on_log_axis(lo) {
                return bad(format!(
                    "panel {name:?}: a log x range must start at or above {LOG_AXIS_MIN:e}, \
                     got lower bound {lo}"
                ));
            }
        }
        for s in &p.series {
            if s.x.len() != s.y.len() {
                return bad(format!(
                    "panel {name:?}, series {:?}: x has {} values but y has {}",
                    s.label,
                    s.x.len(),
                    s.y.len()
                ));
            }
        }
    }
    Ok(())
}

/// (columns, rows) of the panel grid.
fn grid_shape(fig: &Figure) -> (usize, usize) {
    let n = fig.panels.len().max(1);
    let cols = fig.columns.clamp(1, n);
    (cols, n.div_ceil(cols))
}

impl Render for Figure {
    type Out = Vec<PanelLayout>;

    fn render<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<Vec<PanelLayout>, DrawError> {
        let area = if self.title.is_empty() {
            root.clone()
        } else {
            // A few pixels between the image's top edge and the title's glyphs.
            root.margin(TITLE_TOP_PX, 0, 0, 0)
                .titled(&self.title, (FAMILY, FIGURE_TITLE_PX))?
        };
        let (cols, rows) = grid_shape(self);
        let cells = area.split_evenly((rows, cols));
        self.panels
            .iter()
            .zip(cells.iter())
            .map(|(panel, cell)| draw_panel(cell, panel))
            .collect()
    }
}

/// Axis ranges of a panel and whether it has any drawable data.
struct Plan {
    x: (f64, f64),
    y: (f64, f64),
    has_data: bool,
}

/// Whether a data point can be drawn on the panel's axes.
fn drawable(panel: &Panel, x: f64, y: f64) -> bool {
    on_linear_axis(y)
        && if panel.log_x {
            on_log_axis(x)
        } else {
            on_linear_axis(x)
        }
}

/// Choose the axis ranges for a plotting area of `plot_px` pixels.
fn plan_ranges(panel: &Panel, plot_px: (u32, u32)) -> Plan {
    let points = || {
        panel.series.iter().flat_map(|s| {
            s.x.iter()
                .zip(&s.y)
                .map(|(&x, &y)| (x, y))
                .filter(|&(x, y)| drawable(panel, x, y))
        })
    };
    let has_data = points().next().is_some();
    let x_pad = if panel.equal_aspect { 0.05 } else { 0.0 };
    let x = match panel.x_range {
        Some(r) => r,
        None => match finite_extent(points().map(|p| p.0)) {
            Some(r) if panel.log_x => pad_log_range(r, x_pad),
            Some(r) => pad_range(r, x_pad),
            None if panel.log_x => (1.0, 10.0),
            None => (0.0, 1.0),
        },
    };
    let y = match panel.y_range {
        Some(r) => r,
        None => {
            let ys = points()
                .filter(|&(px, _)| panel.x_range.is_none() || (px >= x.0 && px <= x.1))
                .map(|p| p.1)
                .chain(
                    panel
                        .hlines
                        .iter()
                        .map(|h| h.0)
                        .filter(|&h| on_linear_axis(h)),
                );
            finite_extent(ys).map_or((0.0, 1.0), |r| pad_range(r, 0.05))
        }
    };
    let (x, y) = if panel.equal_aspect {
        // The widened axis keeps the data at its low end (left, bottom) unless its range was
        // fixed: the slack is then on the right or at the top, where the legend goes on ties
        // (upper right), so the legend sits beside a path (a race track) rather than on it.
        let (wx, wy) = equal_aspect_ranges(x, y, plot_px.0, plot_px.1);
        let at_low_end = |fixed: bool, data: (f64, f64), wide: (f64, f64)| {
            if fixed {
                wide
            } else {
                (data.0, data.0 + (wide.1 - wide.0))
            }
        };
        (
            at_low_end(panel.x_range.is_some(), x, wx),
            at_low_end(panel.y_range.is_some(), y, wy),
        )
    } else {
        (x, y)
    };
    Plan { x, y, has_data }
}

/// Draw one panel (title, axes, data, legend) into its grid cell.
fn draw_panel<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> Result<PanelLayout, DrawError> {
    let area = if panel.title.is_empty() {
        cell.clone()
    } else {
        cell.titled(&panel.title, (FAMILY, PANEL_TITLE_PX))?
    };
    let (w, h) = area.dim_in_pixel();
    let plot_px = (
        w.saturating_sub(MARGIN_LEFT + MARGIN_RIGHT + Y_LABEL_AREA),
        h.saturating_sub(MARGIN_TOP + MARGIN_BOTTOM + X_LABEL_AREA),
    );
    let plan = plan_ranges(panel, plot_px);
    if panel.log_x {
        // Widen by a hair so that decades at the very ends still get a tick label despite
        // rounding in plotters' decade search.
        let (lo, hi) = (plan.x.0 * (1.0 - 1e-9), plan.x.1 * (1.0 + 1e-9));
        draw_axes(&area, panel, &plan, (lo..hi).log_scale())
    } else {
        draw_axes(&area, panel, &plan, plan.x.0..plan.x.1)
    }
}

/// A series prepared for drawing: clipped pieces (lines) or visible points, in data space.
pub(crate) struct Prepared {
    /// Legend text (empty: not in the legend).
    pub(crate) label: String,
    /// How it is drawn.
    pub(crate) style: SeriesStyle,
    /// Its colour.
    pub(crate) color: RGBColor,
    /// Clipped polyline pieces, or (for markers) one piece of the visible points.
    pub(crate) pieces: Vec<Vec<(f64, f64)>>,
}

/// Split each series into finite runs and clip them to the visible window.
fn prepare(panel: &Panel, plan: &Plan) -> (Vec<Prepared>, Window) {
    let log = panel.log_x;
    let to_axis = |x: f64| if log { x.log10() } else { x };
    let from_axis = |x: f64| if log { 10f64.powf(x) } else { x };
    let win = Window {
        x0: to_axis(plan.x.0),
        x1: to_axis(plan.x.1),
        y0: plan.y.0,
        y1: plan.y.1,
    };
    let prepared = panel
        .series
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
            for (&x, &y) in s.x.iter().zip(&s.y) {
                if drawable(panel, x, y) {
                    if let Some(run) = runs.last_mut() {
                        run.push((to_axis(x), y));
                    }
                } else if runs.last().is_some_and(|r| !r.is_empty()) {
                    runs.push(Vec::new());
                }
            }
            let pieces: Vec<Vec<(f64, f64)>> = match s.style {
                SeriesStyle::Points => vec![runs
                    .into_iter()
                    .flatten()
                    .filter(|&p| win.contains(p))
                    .collect()],
                SeriesStyle::Line
                | SeriesStyle::LineMarkers
                | SeriesStyle::Dashed
                | SeriesStyle::Faint => runs.iter().flat_map(|r| win.clip_polyline(r)).collect(),
            };
            let pieces = pieces
                .into_iter()
                .map(|p| p.into_iter().map(|(x, y)| (from_axis(x), y)).collect())
                .collect();
            Prepared {
                label: s.label.clone(),
                style: s.style,
                color: tab10(s.color.unwrap_or(i)),
                pieces,
            }
        })
        .collect();
    (prepared, win)
}

/// Draw axes, grid, series, reference lines and legend with the given x coordinate kind.
fn draw_axes<DB, XS>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    plan: &Plan,
    x_spec: XS,
) -> Result<PanelLayout, DrawError>
where
    DB: DrawingBackend,
    XS: AsRangedCoord<Value = f64>,
    XS::CoordDescType: ValueFormatter<f64>,
{
    let mut chart = ChartBuilder::on(area)
        .margin_top(MARGIN_TOP)
        .margin_bottom(MARGIN_BOTTOM)
        .margin_left(MARGIN_LEFT)
        .margin_right(MARGIN_RIGHT)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(x_spec, plan.y.0..plan.y.1)?;
    let plot_px = chart.plotting_area().dim_in_pixel();
    draw_mesh(&mut chart, panel, plan, plot_px)?;
    let (prepared, win) = prepare(panel, plan);
    // Reference lines first, so data is drawn over them.
    draw_hlines(&mut chart, panel, plan)?;
    for s in &prepared {
        draw_series(&mut chart, s)?;
    }
    if !plan.has_data {
        let centre_x = if panel.log_x {
            (plan.x.0 * plan.x.1).sqrt()
        } else {
            0.5 * (plan.x.0 + plan.x.1)
        };
        let centre = (centre_x, 0.5 * (plan.y.0 + plan.y.1));
        let style = (FAMILY, AXIS_LABEL_PX)
            .into_font()
            .color(&RGBColor(110, 110, 110))
            .pos(Pos::new(HPos::Center, VPos::Center));
        chart.draw_series(std::iter::once(Text::new("no data", centre, style)))?;
    }
    // Frame the plotting area (plotters only draws the left and bottom axes).
    chart.draw_series(std::iter::once(Rectangle::new(
        [(plan.x.0, plan.y.0), (plan.x.1, plan.y.1)],
        BLACK.mix(0.8),
    )))?;
    if prepared.iter().any(|s| !s.label.is_empty()) {
        let position = legend_corner(&prepared, &win, panel.log_x, plot_px);
        chart
            .configure_series_labels()
            .position(position)
            .margin(10)
            .label_font((FAMILY, LEGEND_PX))
            .background_style(WHITE.mix(0.88))
            .border_style(BLACK.mix(0.45))
            .draw()?;
    }
    Ok(PanelLayout {
        plot_px,
        x_range: plan.x,
        y_range: plan.y,
    })
}

/// Grid, axes, tick labels and axis labels.
fn draw_mesh<DB, X>(
    chart: &mut Chart<'_, DB, X>,
    panel: &Panel,
    plan: &Plan,
    plot_px: (u32, u32),
) -> Result<(), DrawError>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let x_span = plan.x.1 - plan.x.0;
    let y_span = plan.y.1 - plan.y.0;
    let log_x = panel.log_x;
    let x_fmt = |v: &f64| {
        if log_x {
            format_log_tick(*v)
        } else {
            format_tick(*v, x_span)
        }
    };
    let y_fmt = |v: &f64| format_tick(*v, y_span);
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .axis_desc_style((FAMILY, AXIS_LABEL_PX))
        .label_style((FAMILY, TICK_PX))
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .x_labels((plot_px.0 / 90).clamp(3, 10) as usize)
        .y_labels((plot_px.1 / 45).clamp(3, 10) as usize)
        .bold_line_style(BLACK.mix(0.16))
        .light_line_style(BLACK.mix(0.05))
        .axis_style(BLACK.mix(0.8))
        .draw()?;
    Ok(())
}

/// The panel's horizontal reference lines, dashed grey, each with its label at the right end.
fn draw_hlines<DB, X>(
    chart: &mut Chart<'_, DB, X>,
    panel: &Panel,
    plan: &Plan,
) -> Result<(), DrawError>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let grey = RGBColor(90, 90, 90);
    let ref_style = ShapeStyle {
        color: grey.to_rgba(),
        filled: false,
        stroke_width: 1,
    };
    let ref_text = (FAMILY, TICK_PX)
        .into_font()
        .color(&grey)
        .pos(Pos::new(HPos::Right, VPos::Bottom));
    for (y, label) in &panel.hlines {
        if !(on_linear_axis(*y) && *y >= plan.y.0 && *y <= plan.y.1) {
            continue;
        }
        chart.draw_series(DashedLineSeries::new(
            vec![(plan.x.0, *y), (plan.x.1, *y)],
            6,
            4,
            ref_style,
        ))?;
        if !label.is_empty() {
            chart.draw_series(std::iter::once(
                EmptyElement::at((plan.x.1, *y))
                    + Text::new(label.clone(), (-6, -3), ref_text.clone()),
            ))?;
        }
    }
    Ok(())
}
