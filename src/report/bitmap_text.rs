//! Text in PNG figures, laid out glyph by glyph at the font's own positions.
//!
//! plotters 0.3.7 draws bitmap text in `style/font/ab_glyph.rs` (`FontDataInternal::draw`): it
//! rasterises each glyph at the origin and copies its pixels starting at the pen position, but
//! the pixels `OutlinedGlyph::draw` hands out are relative to the glyph's bounding box, whose
//! left edge lies one left side bearing to the right of the pen. The bearing is dropped, so every
//! glyph is drawn shifted left by its own bearing (and the pen is rounded down to whole pixels
//! per glyph). Glyphs with a wide bearing (`l`, `p`, `n` in DejaVu Sans) move towards their left
//! neighbour and leave a gap after them, while `v`, `y`, `a` (narrow bearings) stay put: "lpv"
//! reads "lp v". The SVG backend is not affected (a browser lays out its `<text>`).
//!
//! [`TextFix`] wraps a bitmap backend, passes every drawing call through unchanged and draws text
//! itself: each glyph is outlined at its fractional pen position and its pixels are offset by its
//! bounding box, so the bearing is kept. The text's layout box (for anchoring and for the space
//! plotters reserves) is plotters' own estimate, which already sums advances and kerning, so the
//! figure layout is unchanged; the vertical placement is plotters' too.

use ab_glyph::{point, Font, FontRef, ScaleFont};
use plotters::prelude::DrawingBackend;
use plotters::style::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};

use super::font::DEJAVU_SANS;

/// A drawing backend whose text is laid out with each glyph's side bearing (see the module docs).
pub(crate) struct TextFix<DB>(pub DB);

/// The pen position (in pixels, from the start of the text) of each glyph of `text` at `size`
/// pixels: the sum of the advances and kerning of the glyphs before it.
pub(crate) fn pen_positions(font: &FontRef<'_>, size: f32, text: &str) -> Vec<f32> {
    let scaled = font.as_scaled(size);
    let mut pen = 0.0f32;
    let mut prev = None;
    let mut out = Vec::with_capacity(text.len());
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = prev {
            pen += scaled.kern(p, id);
        }
        out.push(pen);
        pen += scaled.h_advance(id);
        prev = Some(id);
    }
    out
}

/// Calls `pixel(x, y, coverage)` for every covered pixel of `text` at `size` pixels, relative to
/// the text's origin (pen at x = 0, the baseline where plotters puts it).
pub(crate) fn rasterize(text: &str, size: f64, mut pixel: impl FnMut(i32, i32, f32)) {
    let Ok(font) = FontRef::try_from_slice(DEJAVU_SANS) else {
        return;
    };
    let scale = size as f32;
    let pens = pen_positions(&font, scale, text);
    for (c, pen) in text.chars().zip(pens) {
        let glyph = font
            .glyph_id(c)
            .with_scale_and_position(scale, point(pen, 0.0));
        if let Some(outlined) = font.outline_glyph(glyph) {
            let bounds = outlined.px_bounds();
            let (x0, y0) = (bounds.min.x as i32, (scale / 2.0 + bounds.min.y) as i32);
            outlined.draw(|x, y, cov| pixel(x0 + x as i32, y0 + y as i32, cov));
        }
    }
}

impl<DB: DrawingBackend> DrawingBackend for TextFix<DB> {
    type ErrorType = DB::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.0.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        (iw, ih): (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.blit_bitmap(pos, (iw, ih), src)
    }

    /// plotters' default `draw_text` (anchor, layout box, rotation, clipping), with the glyphs
    /// from [`rasterize`] instead of plotters' own.
    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let ((min_x, min_y), (max_x, max_y)) = style
            .layout_box(text)
            .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
        let (width, height) = (max_x - min_x, max_y - min_y);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0,
            HPos::Right => -width,
            HPos::Center => -width / 2,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0,
            VPos::Center => -height / 2,
            VPos::Bottom => -height,
        };
        let trans = style.transform();
        let (w, h) = self.get_size();
        let mut result = Ok(());
        rasterize(text, style.size(), |x, y, cov| {
            if result.is_err() {
                return;
            }
            let (x, y) = trans.transform(x + dx - min_x, y + dy - min_y);
            let (x, y) = (pos.0 + x, pos.1 + y);
            if x >= 0 && x < w as i32 && y >= 0 && y < h as i32 {
                result = self.0.draw_pixel((x, y), color.mix(f64::from(cov)));
            }
        });
        result
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Leftmost covered pixel column of `text` at `size` px.
    fn first_column(text: &str, size: f64) -> i32 {
        let mut min = i32::MAX;
        rasterize(text, size, |x, _, cov| {
            if cov > 0.0 {
                min = min.min(x)
            }
        });
        min
    }

    #[test]
    fn a_glyph_starts_one_side_bearing_right_of_its_pen() {
        // The ink of a glyph starts at its pen position plus its left side bearing (read from
        // the font's hmtx table through ab_glyph), rounded down to a pixel column. plotters'
        // own drawing starts every glyph's ink at the pen (column 0 for a lone glyph).
        let font = FontRef::try_from_slice(DEJAVU_SANS).expect("the bundled font parses");
        for size in [14.0f32, 19.0, 26.0] {
            let scaled = font.as_scaled(size);
            for c in ['l', 'p', 'n', 'v', 'T'] {
                let bearing = scaled.h_side_bearing(scaled.glyph_id(c));
                assert_eq!(
                    first_column(&c.to_string(), f64::from(size)),
                    bearing.floor() as i32,
                    "{c:?} at {size} px (bearing {bearing} px)"
                );
            }
            // The l's bearing (above one pixel at these sizes) keeps "lp" off column 0.
            assert!(first_column("lp", f64::from(size)) >= 1);
        }
    }

    #[test]
    fn pens_advance_by_the_advance_widths_and_kerning() {
        let font = FontRef::try_from_slice(DEJAVU_SANS).expect("the bundled font parses");
        let scaled = font.as_scaled(14.0);
        let id = |c| scaled.glyph_id(c);
        let pens = pen_positions(&font, 14.0, "lpv");
        assert_eq!(pens[0], 0.0);
        let p1 = scaled.h_advance(id('l')) + scaled.kern(id('l'), id('p'));
        let p2 = p1 + scaled.h_advance(id('p')) + scaled.kern(id('p'), id('v'));
        assert!((pens[1] - p1).abs() < 1e-4 && (pens[2] - p2).abs() < 1e-4);
    }
}
