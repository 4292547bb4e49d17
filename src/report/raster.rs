//! PNG images made by rasterising a figure's SVG with resvg, so the PNG is the picture the SVG
//! describes.
//!
//! Text is shaped with the bundled DejaVu Sans alone: no system font is loaded, so the PNG has the
//! same bytes on every machine, and a fresh machine without fonts still gets its labels. The
//! figures name that font's family first (`font.rs`); the generic sans-serif family resolves to
//! it too, and so does any other family: usvg falls back to the generic serif family, which is
//! mapped to it as well.

use std::sync::{Arc, OnceLock};

use resvg::tiny_skia::{Pixmap, Transform};
use resvg::usvg::{fontdb, Options, Tree};

use super::font::DEJAVU_SANS;

/// The family name inside the bundled font file.
const BUNDLED_FAMILY: &str = "DejaVu Sans";

/// The font database holding the bundled font only, built once per process.
fn fonts() -> Arc<fontdb::Database> {
    static DB: OnceLock<Arc<fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = fontdb::Database::new();
        db.load_font_data(DEJAVU_SANS.to_vec());
        db.set_sans_serif_family(BUNDLED_FAMILY);
        db.set_serif_family(BUNDLED_FAMILY);
        Arc::new(db)
    })
    .clone()
}

/// The PNG bytes of `svg`, drawn at the SVG's own width and height in pixels (one SVG user unit
/// per pixel). Errors are returned as text (the caller knows the file).
pub(crate) fn svg_to_png(svg: &str) -> Result<Vec<u8>, String> {
    let options = Options {
        font_family: BUNDLED_FAMILY.to_string(),
        fontdb: fonts(),
        ..Options::default()
    };
    let tree = Tree::from_str(svg, &options).map_err(|e| format!("cannot parse the SVG: {e}"))?;
    let size = tree.size().to_int_size();
    let mut pixmap = Pixmap::new(size.width(), size.height())
        .ok_or_else(|| format!("cannot allocate {}x{} px", size.width(), size.height()))?;
    resvg::render(&tree, Transform::identity(), &mut pixmap.as_mut());
    encode_rgb(&pixmap).map_err(|e| format!("cannot encode the PNG: {e}"))
}

/// The pixmap as an 8-bit RGB PNG, composited over white. Figures paint an opaque white
/// background first, so no pixel is transparent and the alpha channel would only add bytes.
fn encode_rgb(pixmap: &Pixmap) -> Result<Vec<u8>, png::EncodingError> {
    // tiny-skia stores premultiplied RGBA: over white, each channel becomes c + (255 - a)
    // (c <= a, so the sum fits in a byte).
    let rgb: Vec<u8> = pixmap
        .data()
        .chunks_exact(4)
        .flat_map(|p| {
            let white = 255 - p[3];
            [
                p[0].saturating_add(white),
                p[1].saturating_add(white),
                p[2].saturating_add(white),
            ]
        })
        .collect();
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, pixmap.width(), pixmap.height());
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Default);
    encoder.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(&rgb)?;
    writer.finish()?;
    Ok(bytes)
}
