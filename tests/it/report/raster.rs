//! Guarantees of the PNG rasterisation: a saved figure's PNG is its SVG drawn pixel for pixel —
//! the same width and height, filled shapes in their colour where the SVG puts them, text drawn
//! with the bundled font inside the box the SVG gives it (rotated labels rotated) — and the same
//! bytes on every save.

use std::path::{Path, PathBuf};

use diffdrive::report::palette::{BINARY_FALSE, BINARY_TRUE};
use diffdrive::report::{Figure, HeatKind, Heatmap, Panel};

/// A fresh output directory under the system temp dir.
fn out_dir(name: &str) -> PathBuf {
    crate::support::scratch::fresh_dir("raster", name)
}

/// A decoded PNG as 8-bit RGB rows.
struct Image {
    width: u32,
    height: u32,
    rgb: Vec<u8>,
}

impl Image {
    fn read(path: &Path) -> Image {
        let file = std::fs::File::open(path).expect("open png");
        let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
        decoder.set_transformations(png::Transformations::EXPAND);
        let mut reader = decoder.read_info().expect("png header");
        let mut buf = vec![0; reader.output_buffer_size()];
        let frame = reader.next_frame(&mut buf).expect("png data");
        let channels = match frame.color_type {
            png::ColorType::Rgb => 3,
            png::ColorType::Rgba => 4,
            other => panic!("unexpected PNG colour type {other:?}"),
        };
        let rgb = buf[..frame.buffer_size()]
            .chunks_exact(channels)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect();
        Image {
            width: frame.width,
            height: frame.height,
            rgb,
        }
    }

    fn pixel(&self, x: u32, y: u32) -> (u8, u8, u8) {
        let i = 3 * (y as usize * self.width as usize + x as usize);
        (self.rgb[i], self.rgb[i + 1], self.rgb[i + 2])
    }

    /// Bounding box (x0, y0, x1, y1, inclusive) of the dark pixels (every channel below 128)
    /// inside the box, clamped to the image; `None` when there are none.
    fn ink(&self, x0: f64, y0: f64, x1: f64, y1: f64) -> Option<(u32, u32, u32, u32)> {
        let clamp = |v: f64, n: u32| v.round().clamp(0.0, f64::from(n - 1)) as u32;
        let (x0, x1) = (clamp(x0, self.width), clamp(x1, self.width));
        let (y0, y1) = (clamp(y0, self.height), clamp(y1, self.height));
        let mut bbox: Option<(u32, u32, u32, u32)> = None;
        for y in y0..=y1 {
            for x in x0..=x1 {
                let (r, g, b) = self.pixel(x, y);
                if r < 128 && g < 128 && b < 128 {
                    bbox = Some(match bbox {
                        None => (x, y, x, y),
                        Some((a, b, c, d)) => (a.min(x), b.min(y), c.max(x), d.max(y)),
                    });
                }
            }
        }
        bbox
    }
}

/// The value of attribute `name` in the tag text `tag`.
fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    let len = tag[start..].find('"')?;
    Some(&tag[start..start + len])
}

/// A numeric attribute.
fn num(tag: &str, name: &str) -> f64 {
    attr(tag, name)
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("attribute {name} in {tag}"))
}

/// Every opening tag `<name ...>` of the SVG, with the text up to the next tag.
fn tags<'a>(svg: &'a str, name: &str) -> Vec<(&'a str, &'a str)> {
    let open = format!("<{name} ");
    svg.match_indices(&open)
        .map(|(i, _)| {
            let rest = &svg[i..];
            let end = rest.find('>').expect("closed tag") + 1;
            let body = &rest[end..];
            let text = &body[..body.find('<').unwrap_or(body.len())];
            (&rest[..end], text.trim())
        })
        .collect()
}

/// Width and height of the root `<svg>` element.
fn svg_size(svg: &str) -> (f64, f64) {
    let (root, _) = tags(svg, "svg")[0];
    (num(root, "width"), num(root, "height"))
}

fn save(fig: &Figure, name: &str) -> (String, Image) {
    let dir = out_dir(name);
    let files = fig.save(&dir, name).expect("save");
    let svg = std::fs::read_to_string(&files[0]).expect("read svg");
    (svg, Image::read(&files[1]))
}

fn step_figure(title: &str) -> Figure {
    let t: Vec<f64> = (0..=100).map(|i| f64::from(i) * 0.1).collect();
    let v: Vec<f64> = t.iter().map(|t| 1.0 - (-t).exp()).collect();
    Figure::grid(
        title,
        vec![Panel::new("", "time (s)", "speed (m/s)").line("v", t, v)],
        1,
    )
}

/// Two cells side by side: x < 0 true (stable), x > 0 false (unstable).
fn two_cell_map() -> Heatmap {
    Heatmap {
        title: String::new(),
        x_label: "x".into(),
        y_label: "y".into(),
        x: vec![-1.0, 1.0],
        y: vec![0.0],
        z: vec![vec![1.0, -1.0]],
        colorbar_label: String::new(),
        kind: HeatKind::Binary {
            true_label: "stable".into(),
            false_label: "unstable".into(),
        },
        contour_zero: false,
    }
}

#[test]
fn the_png_has_the_width_and_height_of_its_svg() {
    let (svg, png) = save(&step_figure("Sizes").with_size(640, 430), "size-figure");
    assert_eq!(svg_size(&svg), (640.0, 430.0));
    assert_eq!((png.width, png.height), (640, 430));

    let dir = out_dir("size-heatmap");
    let files = two_cell_map()
        .save_sized(&dir, "map", 517, 389)
        .expect("save");
    let svg = std::fs::read_to_string(&files[0]).expect("read svg");
    let png = Image::read(&files[1]);
    assert_eq!(svg_size(&svg), (517.0, 389.0));
    assert_eq!((png.width, png.height), (517, 389));
}

#[test]
fn a_filled_cell_has_its_colour_at_its_centre_pixel() {
    let dir = out_dir("cells");
    let files = two_cell_map().save(&dir, "map").expect("save");
    let svg = std::fs::read_to_string(&files[0]).expect("read svg");
    let png = Image::read(&files[1]);
    for colour in [BINARY_TRUE, BINARY_FALSE] {
        let fill = format!("#{:02X}{:02X}{:02X}", colour.0, colour.1, colour.2);
        // The map's cell is the largest rectangle of that colour (the legend swatch is small).
        let cell = tags(&svg, "rect")
            .into_iter()
            .map(|(tag, _)| tag)
            .filter(|tag| attr(tag, "fill").is_some_and(|f| f.eq_ignore_ascii_case(&fill)))
            .max_by(|a, b| {
                let area = |t: &str| num(t, "width") * num(t, "height");
                area(a).total_cmp(&area(b))
            })
            .unwrap_or_else(|| panic!("no rectangle filled {fill}"));
        let (x, y) = (
            num(cell, "x") + 0.5 * num(cell, "width"),
            num(cell, "y") + 0.5 * num(cell, "height"),
        );
        assert!(
            num(cell, "width") > 50.0 && num(cell, "height") > 50.0,
            "{cell}"
        );
        assert_eq!(
            png.pixel(x as u32, y as u32),
            (colour.0, colour.1, colour.2),
            "centre ({x}, {y}) of {cell}"
        );
    }
}

#[test]
fn the_title_is_drawn_centred_where_the_svg_puts_it() {
    let title = "Wheel speeds";
    let (svg, png) = save(&step_figure(title), "title");
    let (tag, _) = tags(&svg, "text")
        .into_iter()
        .find(|(_, text)| *text == title)
        .expect("title text");
    assert_eq!(attr(tag, "text-anchor"), Some("middle"), "{tag}");
    assert_eq!(attr(tag, "dy"), Some("0.76em"), "{tag}");
    let (x, y, size) = (num(tag, "x"), num(tag, "y"), num(tag, "font-size"));
    // With dy = 0.76 em the baseline is at y + 0.76 size; capitals and ascenders reach about
    // 0.73 em above it, so the ink lies within [y, y + size]. Search a wider band around it.
    let band = (
        x - 10.0 * size,
        y - 0.5 * size,
        x + 10.0 * size,
        y + 1.2 * size,
    );
    let (x0, y0, x1, y1) = png
        .ink(band.0, band.1, band.2, band.3)
        .expect("the title leaves ink in the PNG");
    let centre = 0.5 * f64::from(x0 + x1);
    assert!(
        (centre - x).abs() <= 3.0,
        "ink {x0}..{x1} centred on {centre}, SVG x = {x}"
    );
    // DejaVu Sans averages about 0.6 em per character: 12 characters are 5 to 9 em wide.
    let width = f64::from(x1 - x0 + 1);
    assert!(
        width > 5.0 * size && width < 9.0 * size,
        "ink width {width} px at {size} px"
    );
    assert!(
        f64::from(y0) >= y - 1.0 && f64::from(y1) <= y + size + 1.0,
        "ink rows {y0}..{y1}, SVG y = {y}, size {size}"
    );
}

#[test]
fn a_rotated_axis_label_is_drawn_upright() {
    let label = "speed (m/s)";
    let (svg, png) = save(&step_figure(""), "rotated");
    let (tag, _) = tags(&svg, "text")
        .into_iter()
        .find(|(_, text)| *text == label)
        .expect("y label text");
    assert!(
        attr(tag, "transform").is_some_and(|t| t.starts_with("rotate(270")),
        "{tag}"
    );
    let (x, y, size) = (num(tag, "x"), num(tag, "y"), num(tag, "font-size"));
    // Turned a quarter left about (x, y): the text runs upwards, centred on y, and its glyphs
    // (dy = 0.76 em before the turn) lie within one em to the right of x.
    let half = 6.0 * size;
    let (x0, y0, x1, y1) = png
        .ink(x - 0.5 * size, y - half, x + 1.5 * size, y + half)
        .expect("the y label leaves ink in the PNG");
    let (w, h) = (f64::from(x1 - x0 + 1), f64::from(y1 - y0 + 1));
    assert!(h > 3.0 * w, "ink {w} x {h} px is not upright");
    let centre = 0.5 * f64::from(y0 + y1);
    assert!(
        (centre - y).abs() <= 3.0,
        "ink rows {y0}..{y1}, SVG y = {y}"
    );
}

#[test]
fn saving_twice_writes_the_same_png_bytes() {
    let fig = step_figure("Same bytes");
    let a = fig.save(&out_dir("twice-a"), "fig").expect("save");
    let b = fig.save(&out_dir("twice-b"), "fig").expect("save");
    let read = |p: &PathBuf| std::fs::read(p).expect("read");
    assert_eq!(read(&a[1]), read(&b[1]));
    assert_eq!(read(&a[0]), read(&b[0]));
}
