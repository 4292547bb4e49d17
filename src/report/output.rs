//! Writing anything drawable to `<stem>.svg`, and to `<stem>.png` by rasterising that SVG.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, DrawingBackend, IntoDrawingArea, SVGBackend};
use plotters::style::WHITE;

use super::error::{DrawError, ReportError};
use super::font::ensure_font;
use super::raster::svg_to_png;

/// Smallest accepted image side in pixels (smaller images cannot hold axes and labels).
pub(crate) const MIN_SIDE: u32 = 100;

/// Something that draws itself onto a plotters root area of any backend.
pub(crate) trait Render {
    /// What drawing reports back (e.g. the layout of the panels).
    type Out;
    /// Draw onto `root` (already filled white).
    fn render<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<Self::Out, DrawError>;
}

/// Check the image size shared by figures and heatmaps.
fn check_size(width: u32, height: u32) -> Result<(), ReportError> {
    if width < MIN_SIDE || height < MIN_SIDE {
        return Err(ReportError::InvalidFigure(format!(
            "image size {width}x{height} px is too small (each side must be at least {MIN_SIDE} px)"
        )));
    }
    Ok(())
}

/// Check that `stem` is a plain file-name stem.
fn check_stem(stem: &str) -> Result<(), ReportError> {
    if stem.is_empty() || stem.contains(['/', '\\']) || stem == "." || stem == ".." {
        return Err(ReportError::InvalidFigure(format!(
            "file stem {stem:?} must be a non-empty name without path separators"
        )));
    }
    Ok(())
}

/// Render `item` to an SVG string of the given size.
pub(crate) fn svg_string<R: Render>(
    item: &R,
    width: u32,
    height: u32,
) -> Result<(String, R::Out), ReportError> {
    check_size(width, height)?;
    ensure_font()?;
    let mut svg = String::new();
    let out = {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        let in_memory = || PathBuf::from("<in-memory SVG>");
        root.fill(&WHITE)
            .map_err(|e| DrawError::from(e).at(in_memory()))?;
        let out = item.render(&root).map_err(|e| e.at(in_memory()))?;
        root.present()
            .map_err(|e| DrawError::from(e).at(in_memory()))?;
        out
    };
    Ok((svg, out))
}

/// Write `<dir>/<stem>.svg` and `<dir>/<stem>.png`, creating `dir` if needed. The item is drawn
/// once; the PNG is that SVG rasterised, so both files hold the same picture.
pub(crate) fn save_both<R: Render>(
    item: &R,
    dir: &Path,
    stem: &str,
    width: u32,
    height: u32,
) -> Result<Vec<PathBuf>, ReportError> {
    check_stem(stem)?;
    let (svg, _) = svg_string(item, width, height)?;
    std::fs::create_dir_all(dir).map_err(|source| ReportError::CreateDir {
        path: dir.to_path_buf(),
        source,
    })?;
    let svg_path = dir.join(format!("{stem}.svg"));
    let png_path = dir.join(format!("{stem}.png"));
    let png = svg_to_png(&svg).map_err(|message| ReportError::Draw {
        path: png_path.clone(),
        message,
    })?;
    for (path, bytes) in [(&svg_path, svg.as_bytes()), (&png_path, png.as_slice())] {
        std::fs::write(path, bytes).map_err(|source| ReportError::Write {
            path: path.clone(),
            source,
        })?;
    }
    Ok(vec![svg_path, png_path])
}
