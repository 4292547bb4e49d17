//! Drawing one prepared series (line, line with markers, faint, dashed, markers) and its legend
//! entry onto a panel's chart.

use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::error::DrawError;
use super::figure::SeriesStyle;
use super::render::{Prepared, LINE_WIDTH, MARKER_RADIUS};

/// The chart a panel draws on.
pub(crate) type Chart<'a, DB, X> = ChartContext<'a, DB, Cartesian2d<X, RangedCoordf64>>;

/// One prepared series and its legend entry.
pub(crate) fn draw_series<'a, DB, X>(
    chart: &mut Chart<'a, DB, X>,
    s: &Prepared,
) -> Result<(), DrawError>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let style = ShapeStyle {
        color: s.color.to_rgba(),
        filled: false,
        stroke_width: LINE_WIDTH,
    };
    let filled = s.color.filled();
    let faint = ShapeStyle {
        color: s.color.mix(0.35),
        filled: false,
        stroke_width: 1,
    };
    let markers = || {
        s.pieces
            .iter()
            .flatten()
            .map(move |&p| Circle::new(p, MARKER_RADIUS, filled))
    };
    let annotation = match s.style {
        SeriesStyle::Line => {
            chart.draw_series(s.pieces.iter().map(|p| PathElement::new(p.clone(), style)))?
        }
        SeriesStyle::LineMarkers => {
            chart.draw_series(s.pieces.iter().map(|p| PathElement::new(p.clone(), style)))?;
            chart.draw_series(markers())?
        }
        SeriesStyle::Faint => {
            chart.draw_series(s.pieces.iter().map(|p| PathElement::new(p.clone(), faint)))?
        }
        SeriesStyle::Dashed => chart.draw_series(
            s.pieces
                .iter()
                .flat_map(|p| DashedLineSeries::new(p.clone(), 8, 5, style)),
        )?,
        SeriesStyle::Points => chart.draw_series(markers())?,
    };
    if s.label.is_empty() {
        return Ok(());
    }
    annotation.label(s.label.as_str());
    match s.style {
        SeriesStyle::Line => {
            annotation.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], style));
        }
        SeriesStyle::LineMarkers => {
            annotation.legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (22, 0)], style)
                    + Circle::new((11, 0), MARKER_RADIUS, filled)
            });
        }
        SeriesStyle::Faint => {
            annotation.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], faint));
        }
        SeriesStyle::Dashed => {
            annotation.legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (8, 0)], style)
                    + PathElement::new(vec![(13, 0), (22, 0)], style)
            });
        }
        SeriesStyle::Points => {
            annotation.legend(move |(x, y)| Circle::new((x + 11, y), MARKER_RADIUS, filled));
        }
    }
    Ok(())
}
