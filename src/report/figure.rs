//! A small declarative figure description (panels of line/scatter series), saved as SVG and PNG.

use std::path::{Path, PathBuf};

use super::error::ReportError;
use super::output;
use super::render;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SeriesStyle {
    /// A solid line through the points.
    #[default]
    Line,
    /// A solid line with a filled marker at every point (for series of few points).
    LineMarkers,
    /// A dashed line through the points.
    Dashed,
    /// Filled circular markers at the points, no line.
    Points,
    /// A thin, translucent solid line: context drawn under the data (predicted horizons).
    Faint,
}

/// One data series of a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text; an empty label keeps the series out of the legend.
    pub label: String,
    /// Abscissae; must have the same length as `y`. Non-finite points (and points beyond
    /// ±1e100, or outside [1e-100, 1e100] on a log axis) are skipped; lines break there.
    pub x: Vec<f64>,
    /// Ordinates; must have the same length as `x`. Non-finite points are skipped.
    pub y: Vec<f64>,
    /// Line, dashed line or markers.
    pub style: SeriesStyle,
    /// Index into the tab10 palette; `None` uses the series' position in its panel.
    pub color: Option<usize>,
}

impl Series {
    /// A series with the given label, data and style, coloured by its position in the panel.
    pub fn new(
        label: impl Into<String>,
        x: impl Into<Vec<f64>>,
        y: impl Into<Vec<f64>>,
        style: SeriesStyle,
    ) -> Self {
        Self {
            label: label.into(),
            x: x.into(),
            y: y.into(),
            style,
            color: None,
        }
    }

    /// Use tab10 colour `index` (wrapping after ten) instead of the positional colour.
    pub fn with_color(mut self, index: usize) -> Self {
        self.color = Some(index);
        self
    }
}

/// One set of axes: title, axis labels (put units in them, e.g. `"time [s]"`), series and
/// optional horizontal reference lines.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// Panel title, drawn above the axes (may be empty).
    pub title: String,
    /// Label of the x axis, with units.
    pub x_label: String,
    /// Label of the y axis, with units.
    pub y_label: String,
    /// The data series, drawn in order.
    pub series: Vec<Series>,
    /// Logarithmic x axis (points with x <= 0 are skipped).
    pub log_x: bool,
    /// One x unit covers as many pixels as one y unit (for x-y paths); the ranges are widened
    /// as needed. Cannot be combined with `log_x`.
    pub equal_aspect: bool,
    /// Fixed x range; `None` fits the data.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range; `None` fits the data (within the x range, if that is fixed).
    pub y_range: Option<(f64, f64)>,
    /// Horizontal reference lines `(y, label)`, drawn dashed grey with their label.
    pub hlines: Vec<(f64, String)>,
}

impl Panel {
    /// An empty panel with a title and axis labels.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Self::default()
        }
    }

    /// Use a logarithmic x axis.
    pub fn log_x(mut self) -> Self {
        self.log_x = true;
        self
    }

    /// Use equal scales on x and y (1 m in x is as long as 1 m in y).
    pub fn equal_aspect(mut self) -> Self {
        self.equal_aspect = true;
        self
    }

    /// Fix the x range to `[lo, hi]`.
    pub fn x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x_range = Some((lo, hi));
        self
    }

    /// Fix the y range to `[lo, hi]`.
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }

    /// Add a horizontal reference line at `y` with a label.
    pub fn hline(mut self, y: f64, label: impl Into<String>) -> Self {
        self.hlines.push((y, label.into()));
        self
    }

    /// Make series that repeat an earlier series distinguishable: a later series with the same
    /// abscissae whose every ordinate lies within `tol` (in `unit`) of the earlier one's is
    /// drawn as markers at about 30 of its points, on top of the earlier curve, and its legend
    /// entry says which curve it lies on. A second (third) series on the same curve gets its
    /// markers a third (two thirds) of the marker spacing later, so the markers do not hide
    /// each other.
    pub fn mark_coincident(mut self, tol: f64, unit: &str) -> Self {
        let mut marked_on = vec![0usize; self.series.len()];
        for j in 1..self.series.len() {
            let Some(i) = (0..j).find(|&i| coincide(&self.series[i], &self.series[j], tol)) else {
                continue;
            };
            let earlier = self.series[i].label.clone();
            let s = &mut self.series[j];
            let step = (s.x.len() / 30).max(1);
            let phase = (marked_on[i] % 3) * step / 3;
            marked_on[i] += 1;
            s.x = s.x.iter().skip(phase).step_by(step).copied().collect();
            s.y = s.y.iter().skip(phase).step_by(step).copied().collect();
            s.style = SeriesStyle::Points;
            s.label = format!("{} (dots: on {earlier}, within {tol} {unit})", s.label);
        }
        self
    }

    /// Add a series.
    pub fn series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Add a solid-line series.
    pub fn line(
        self,
        label: impl Into<String>,
        x: impl Into<Vec<f64>>,
        y: impl Into<Vec<f64>>,
    ) -> Self {
        self.series(Series::new(label, x, y, SeriesStyle::Line))
    }

    /// Add a dashed-line series.
    pub fn dashed(
        self,
        label: impl Into<String>,
        x: impl Into<Vec<f64>>,
        y: impl Into<Vec<f64>>,
    ) -> Self {
        self.series(Series::new(label, x, y, SeriesStyle::Dashed))
    }

    /// Add a scatter (markers only) series.
    pub fn points(
        self,
        label: impl Into<String>,
        x: impl Into<Vec<f64>>,
        y: impl Into<Vec<f64>>,
    ) -> Self {
        self.series(Series::new(label, x, y, SeriesStyle::Points))
    }
}

/// Whether `b` lies on `a`: same abscissae, every ordinate within `tol` (non-finite in both
/// counts as equal), and at least one point.
fn coincide(a: &Series, b: &Series, tol: f64) -> bool {
    !a.x.is_empty()
        && a.x == b.x
        && a.y.len() == b.y.len()
        && a.y
            .iter()
            .zip(&b.y)
            .all(|(p, q)| (p - q).abs() <= tol || (!p.is_finite() && !q.is_finite()))
}

/// Default figure width in pixels.
pub const DEFAULT_WIDTH: u32 = 900;
/// Default figure height in pixels.
pub const DEFAULT_HEIGHT: u32 = 600;

/// A figure: an optional overall title and panels laid out in a grid, row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Overall title above all panels (may be empty).
    pub title: String,
    /// The panels, filled into the grid row by row.
    pub panels: Vec<Panel>,
    /// Number of grid columns (0 is treated as 1; more than the panel count is reduced).
    pub columns: usize,
    /// Width in pixels (also the SVG's size).
    pub width: u32,
    /// Height in pixels (also the SVG's size).
    pub height: u32,
}

/// What was actually drawn for one panel: the plotting area in pixels and the axis ranges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PanelLayout {
    /// Width and height of the plotting area (inside the axes) in pixels.
    pub plot_px: (u32, u32),
    /// The x range shown.
    pub x_range: (f64, f64),
    /// The y range shown.
    pub y_range: (f64, f64),
}

impl Figure {
    /// A figure with one panel and no overall title, at the default size.
    pub fn single(panel: Panel) -> Self {
        Self::grid("", vec![panel], 1)
    }

    /// A figure with an overall title and panels in `columns` columns, at the default size.
    pub fn grid(title: impl Into<String>, panels: Vec<Panel>, columns: usize) -> Self {
        Self {
            title: title.into(),
            panels,
            columns,
            width: DEFAULT_WIDTH,
            height: DEFAULT_HEIGHT,
        }
    }

    /// Set the size in pixels.
    pub fn with_size(mut self, width: u32, height: u32) -> Self {
        self.width = width;
        self.height = height;
        self
    }

    /// Write `<dir>/<stem>.svg` and `<dir>/<stem>.png` (creating `dir` if needed) and return
    /// their paths, SVG first.
    pub fn save(&self, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, ReportError> {
        render::check_figure(self)?;
        output::save_both(self, dir, stem, self.width, self.height)
    }

    /// Lay the figure out (without writing files) and report, per panel, the plotting-area
    /// size and the axis ranges that `save` draws.
    pub fn layout(&self) -> Result<Vec<PanelLayout>, ReportError> {
        render::check_figure(self)?;
        output::svg_string(self, self.width, self.height).map(|(_, layout)| layout)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_repeated_series_becomes_dots_and_says_on_which_curve() {
        let x: Vec<f64> = (0..300).map(f64::from).collect();
        let y: Vec<f64> = x.iter().map(|v| v.sin()).collect();
        let near: Vec<f64> = y.iter().map(|v| v + 0.05).collect();
        let far: Vec<f64> = y.iter().map(|v| v + 0.2).collect();
        let p = Panel::new("", "", "")
            .line("a", x.clone(), y)
            .dashed("b", x.clone(), near)
            .line("c", x, far)
            .mark_coincident(0.1, "dB");
        // b lies within 0.1 of a: markers at every 10th of its 300 points, named after a.
        assert_eq!(p.series[1].style, SeriesStyle::Points);
        assert_eq!(p.series[1].x.len(), 30);
        assert_eq!(p.series[1].label, "b (dots: on a, within 0.1 dB)");
        // c is 0.2 away from a (and 0.15 from b): unchanged.
        assert_eq!(p.series[2].style, SeriesStyle::Line);
        assert_eq!(p.series[2].label, "c");
        assert_eq!(p.series[2].x.len(), 300);
    }

    #[test]
    fn two_series_on_one_curve_get_markers_at_different_points() {
        // 300 points: marker spacing 10; the second series on `a` starts a third of it (3
        // points) later, so its markers fall at x = 3, 13, ... and not on the first one's.
        let x: Vec<f64> = (0..300).map(f64::from).collect();
        let y: Vec<f64> = x.iter().map(|v| v.sin()).collect();
        let p = Panel::new("", "", "")
            .line("a", x.clone(), y.clone())
            .line("b", x.clone(), y.clone())
            .line("c", x, y)
            .mark_coincident(0.1, "A");
        assert_eq!(p.series[1].x[..2], [0.0, 10.0]);
        assert_eq!(p.series[2].x[..2], [3.0, 13.0]);
        assert_eq!(p.series[2].label, "c (dots: on a, within 0.1 A)");
    }

    #[test]
    fn equal_aspect_puts_the_slack_on_the_right_where_the_legend_goes() {
        // A path 1 m wide and 10 m tall on a wide figure: x is widened. The data's x range
        // padded by 5 % is (-0.05, 1.05); the widened range starts there, so the empty strip
        // (for the upper-right legend) is on the right, not split on both sides.
        let fig = Figure::single(Panel::new("", "x (m)", "y (m)").equal_aspect().line(
            "path",
            [0.0, 1.0],
            [0.0, 10.0],
        ));
        let l = fig.layout().expect("layout")[0];
        assert!((l.x_range.0 + 0.05).abs() < 1e-12, "{:?}", l.x_range);
        assert!(l.x_range.1 > 5.0, "{:?}", l.x_range);
    }
}
