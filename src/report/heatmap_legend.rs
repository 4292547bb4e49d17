//! The legend column of a binary heatmap (or the rows under a colour bar): colour swatches or
//! a line sample, each with its text.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::error::DrawError;
use super::font::FAMILY;
use super::heatmap::{LEGEND_PX, MARGIN_TOP, ROW_PX};

/// Draw legend rows (swatch or line sample plus text) from the top of `area`, under an optional
/// heading. A row with no colour shows a black line sample (the contour).
pub(crate) fn draw_legend_rows<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    heading: &str,
    rows: &[(Option<RGBColor>, &str)],
) -> Result<(), DrawError> {
    let text = (FAMILY, LEGEND_PX)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let x0 = 12;
    let mut y = MARGIN_TOP as i32 + ROW_PX / 2;
    if !heading.is_empty() {
        area.draw_text(heading, &text, (x0, y))?;
        y += ROW_PX;
    }
    for (colour, label) in rows {
        match colour {
            Some(c) => {
                area.draw(&Rectangle::new([(x0, y - 8), (x0 + 16, y + 8)], c.filled()))?;
                area.draw(&Rectangle::new(
                    [(x0, y - 8), (x0 + 16, y + 8)],
                    BLACK.mix(0.5),
                ))?;
            }
            None => {
                let style = ShapeStyle {
                    color: BLACK.to_rgba(),
                    filled: false,
                    stroke_width: 2,
                };
                area.draw(&PathElement::new(vec![(x0, y), (x0 + 16, y)], style))?;
            }
        }
        area.draw_text(label, &text, (x0 + 24, y))?;
        y += ROW_PX;
    }
    Ok(())
}
