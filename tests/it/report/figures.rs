//! Guarantees of the report layer's figures and heatmaps: `save` writes a well-formed SVG (with
//! the title and axis-label text) and a PNG of exactly the requested size, non-finite data never
//! fails a save, and equal-aspect ranges give equal metres per pixel.

use std::path::{Path, PathBuf};

use diffdrive::report::{
    equal_aspect_ranges, Figure, HeatKind, Heatmap, Panel, ReportError, Series, SeriesStyle,
};

/// A fresh, unique output directory under the system temp dir.
fn out_dir(name: &str) -> PathBuf {
    crate::support::scratch::fresh_dir("report", name)
}

/// Width and height from the PNG's IHDR chunk, after checking the signature.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).expect("read png");
    assert!(bytes.len() > 24, "PNG too short");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR", "first chunk is IHDR");
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    (be(&bytes[16..20]), be(&bytes[20..24]))
}

fn read_svg(path: &Path) -> String {
    let svg = std::fs::read_to_string(path).expect("read svg");
    let start = svg.trim_start();
    assert!(
        start.starts_with("<svg") || start.starts_with("<?xml"),
        "SVG starts with {:?}",
        &start[..start.len().min(40)]
    );
    assert!(svg.contains("<svg"));
    assert!(svg.trim_end().ends_with("</svg>"), "SVG is closed");
    svg
}

fn two_panel_figure() -> Figure {
    let t: Vec<f64> = (0..=200).map(|i| f64::from(i) * 0.05).collect();
    let v: Vec<f64> = t.iter().map(|t| 1.0 - (-t / 1.5).exp()).collect();
    let v_ref: Vec<f64> = t.iter().map(|_| 1.0).collect();
    let w: Vec<f64> = (0..=120)
        .map(|i| 10f64.powf(-1.0 + f64::from(i) * 0.025))
        .collect();
    let mag: Vec<f64> = w
        .iter()
        .map(|w| -10.0 * (1.0 + (w / 2.0).powi(2)).log10())
        .collect();
    let step = Panel::new("Step response", "time [s]", "speed [m/s]")
        .line("measured v", t.clone(), v)
        .dashed("reference", t, v_ref)
        .hline(0.95, "95 %");
    let bode = Panel::new("Bode magnitude", "frequency [rad/s]", "|G| [dB]")
        .log_x()
        .line("G(jw)", w, mag);
    Figure::grid("Speed loop", vec![step, bode], 2)
}

#[test]
fn two_panels_one_log_x_save_svg_and_png() {
    let dir = out_dir("two-panels");
    let paths = two_panel_figure().save(&dir, "speed").expect("save");
    assert_eq!(paths, vec![dir.join("speed.svg"), dir.join("speed.png")]);
    let svg = read_svg(&paths[0]);
    for text in [
        "Speed loop",
        "Step response",
        "time [s]",
        "speed [m/s]",
        "frequency [rad/s]",
        "|G| [dB]",
        "measured v",
    ] {
        assert!(svg.contains(text), "SVG lacks {text:?}");
    }
    // Decade tick labels of the log axis, including the lowest decade.
    for tick in ["0.1", "1", "10", "100"] {
        assert!(svg.contains(&format!("\n{tick}\n")), "no tick label {tick}");
    }
    assert_eq!(png_size(&paths[1]), (900, 600));
}

#[test]
fn requested_size_is_honoured() {
    let dir = out_dir("size");
    let fig = Figure::single(Panel::new("p", "x [m]", "y [m]").line("a", [0.0, 1.0], [0.0, 1.0]))
        .with_size(640, 480);
    let paths = fig.save(&dir, "small").expect("save");
    assert_eq!(png_size(&paths[1]), (640, 480));
}

#[test]
fn non_finite_points_do_not_fail() {
    let dir = out_dir("nonfinite");
    let x = vec![0.0, 1.0, f64::NAN, 3.0, 4.0, f64::INFINITY, 6.0];
    let y = vec![0.0, f64::NEG_INFINITY, 2.0, 3.0, f64::NAN, 5.0, 6.0];
    let panel = Panel::new("Gaps", "x [m]", "y [m]")
        .line("line", x.clone(), y.clone())
        .points("points", x.clone(), y.clone())
        .dashed("dashed", x, y)
        .line("empty", Vec::new(), Vec::new());
    let all_nan = Panel::new("Nothing finite", "f [Hz]", "gain [-]")
        .log_x()
        .line("nan", [f64::NAN, -1.0], [1.0, 2.0]);
    let fig = Figure::grid("Non-finite data", vec![panel, all_nan], 1);
    let paths = fig.save(&dir, "gaps").expect("save with NaN/inf");
    let svg = read_svg(&paths[0]);
    assert!(svg.contains("no data"));
    assert_eq!(png_size(&paths[1]), (900, 600));
}

#[test]
fn mismatched_series_is_an_error_not_a_panic() {
    let fig = Figure::single(Panel::new("p", "x", "y").line("bad", [0.0, 1.0], [0.0]));
    let err = fig.save(&out_dir("mismatch"), "bad").unwrap_err();
    assert!(matches!(err, ReportError::InvalidFigure(_)), "{err}");
}

#[test]
fn equal_aspect_ranges_by_arithmetic() {
    let ((x0, x1), (y0, y1)) = equal_aspect_ranges((0.0, 10.0), (0.0, 1.0), 900, 600);
    let (mx, my) = ((x1 - x0) / 900.0, (y1 - y0) / 600.0);
    assert!((mx - my).abs() <= 1e-15 * mx, "{mx} vs {my} m/px");
    // x is the binding axis: it is kept, y grows symmetrically about its centre.
    assert_eq!((x0, x1), (0.0, 10.0));
    assert!((y1 - y0 - 10.0 * 600.0 / 900.0).abs() < 1e-12);
    assert!((0.5 * (y0 + y1) - 0.5).abs() < 1e-12);
    // A tall range widens x instead.
    let ((a0, a1), (b0, b1)) = equal_aspect_ranges((0.0, 1.0), (0.0, 10.0), 900, 600);
    assert_eq!((b0, b1), (0.0, 10.0));
    assert!(((a1 - a0) / 900.0 - (b1 - b0) / 600.0).abs() < 1e-15);
}

#[test]
fn equal_aspect_figure_has_equal_metres_per_pixel() {
    let x: Vec<f64> = (0..=100).map(|i| f64::from(i) * 0.1).collect();
    let y: Vec<f64> = x.iter().map(|x| 0.5 + 0.5 * (x * 0.6).sin()).collect();
    let fig = Figure::single(
        Panel::new("Path", "x [m]", "y [m]")
            .equal_aspect()
            .line("robot", x, y)
            .points("start", [0.0], [0.5]),
    );
    let layout = fig.layout().expect("layout");
    let l = layout[0];
    let mx = (l.x_range.1 - l.x_range.0) / f64::from(l.plot_px.0);
    let my = (l.y_range.1 - l.y_range.0) / f64::from(l.plot_px.1);
    assert!((mx - my).abs() <= 1e-12 * mx, "{mx} vs {my} m/px");
    assert!(l.x_range.0 <= 0.0 && l.x_range.1 >= 10.0);
    assert!(l.y_range.0 <= 0.0 && l.y_range.1 >= 1.0);
    let paths = fig.save(&out_dir("aspect"), "path").expect("save");
    assert_eq!(png_size(&paths[1]), (900, 600));
}

#[test]
fn explicit_ranges_clip_and_styles_render() {
    let x: Vec<f64> = (0..50).map(f64::from).collect();
    let y: Vec<f64> = x.iter().map(|x| x * x).collect();
    let panel = Panel::new("Clipped", "x [m]", "y [m²]")
        .x_range(10.0, 30.0)
        .y_range(0.0, 500.0)
        .series(Series::new("x²", x.clone(), y.clone(), SeriesStyle::Line).with_color(3))
        .points("samples", x, y);
    let paths = Figure::single(panel)
        .save(&out_dir("clip"), "clip")
        .expect("save");
    read_svg(&paths[0]);
}

#[test]
fn heatmaps_binary_and_continuous_with_nan_save_both_files() {
    let x: Vec<f64> = (0..201).map(|i| -1.0 + f64::from(i) * 0.01).collect();
    let y: Vec<f64> = (0..101).map(|i| f64::from(i) * 0.02).collect();
    let margin: Vec<Vec<f64>> = y
        .iter()
        .map(|&yy| x.iter().map(|&xx| 1.0 - xx * xx - 0.5 * yy).collect())
        .collect();
    let dir = out_dir("heatmap");

    let binary = Heatmap {
        title: "Stability region".into(),
        x_label: "c.g. offset d [m]".into(),
        y_label: "speed v [m/s]".into(),
        x: x.clone(),
        y: y.clone(),
        z: margin.clone(),
        colorbar_label: String::new(),
        kind: HeatKind::Binary {
            true_label: "stable".into(),
            false_label: "unstable".into(),
        },
        contour_zero: true,
    };
    let paths = binary.save(&dir, "stability").expect("binary save");
    let svg = read_svg(&paths[0]);
    assert!(svg.contains("stable") && svg.contains("unstable"));
    assert!(
        svg.len() < 2_000_000,
        "binary SVG is {} bytes; runs should be merged",
        svg.len()
    );
    assert_eq!(png_size(&paths[1]), (900, 600));

    let mut gain = margin;
    for row in gain.iter_mut().take(20) {
        for v in row.iter_mut().take(30) {
            *v = f64::NAN;
        }
    }
    let continuous = Heatmap {
        title: "DC gain".into(),
        colorbar_label: "gain [-]".into(),
        kind: HeatKind::Continuous { log: false },
        ..binary.clone()
    };
    let continuous = Heatmap {
        z: gain.clone(),
        ..continuous
    };
    let paths = continuous.save(&dir, "gain").expect("continuous save");
    let svg = read_svg(&paths[0]);
    assert!(svg.contains("undefined") && svg.contains("gain [-]"));
    assert_eq!(png_size(&paths[1]), (900, 600));

    let log_map = Heatmap {
        title: "DC gain (log)".into(),
        kind: HeatKind::Continuous { log: true },
        z: gain
            .iter()
            .map(|r| r.iter().map(|v| v.abs() + 1e-3).collect())
            .collect(),
        ..continuous
    };
    let paths = log_map.save(&dir, "gain_log").expect("log save");
    assert_eq!(png_size(&paths[1]), (900, 600));
}

#[test]
fn heatmap_shape_mismatch_is_an_error() {
    let map = Heatmap {
        title: "bad".into(),
        x_label: "x".into(),
        y_label: "y".into(),
        x: vec![0.0, 1.0],
        y: vec![0.0, 1.0],
        z: vec![vec![0.0, 1.0]],
        colorbar_label: String::new(),
        kind: HeatKind::Continuous { log: false },
        contour_zero: false,
    };
    let err = map.save(&out_dir("bad-heatmap"), "bad").unwrap_err();
    assert!(matches!(err, ReportError::InvalidHeatmap(_)), "{err}");
}

#[test]
fn extreme_and_degenerate_data_do_not_panic() {
    let dir = out_dir("extreme");
    let panels = vec![
        Panel::new("huge", "x", "y").line("h", [-1e308, 1e308], [f64::MAX, -f64::MAX]),
        Panel::new("single point", "x", "y").points("p", [2.0], [3.0]),
        Panel::new("tiny span", "x", "y").line("t", [1.0, 1.0 + 1e-15], [5.0, 5.0 + 1e-15]),
        Panel::new("wide log", "f", "g")
            .log_x()
            .line("w", [1e-300, 1e300], [0.0, 1.0]),
        Panel::new("constant", "x", "y")
            .equal_aspect()
            .line("c", [0.0, 0.0], [0.0, 0.0]),
        Panel::new("", "", "").hline(f64::NAN, "nan line"),
    ];
    let fig = Figure::grid("", panels, 3).with_size(1200, 700);
    fig.save(&dir, "extreme").expect("save extreme data");
}

#[test]
fn degenerate_heatmaps_do_not_panic() {
    let dir = out_dir("heatmap-degenerate");
    let base = Heatmap {
        title: "degenerate".into(),
        x_label: "x [m]".into(),
        y_label: "y [m]".into(),
        x: vec![0.0, 1.0, 2.0],
        y: vec![0.0, 1.0],
        z: vec![vec![f64::MAX, -f64::MAX, 0.0], vec![1e99, -1e99, f64::NAN]],
        colorbar_label: "z [-]".into(),
        kind: HeatKind::Continuous { log: false },
        contour_zero: true,
    };
    base.save(&dir, "huge").expect("huge values");
    let all_nan = Heatmap {
        z: vec![vec![f64::NAN; 3]; 2],
        kind: HeatKind::Continuous { log: true },
        ..base.clone()
    };
    all_nan.save(&dir, "all_nan").expect("all NaN");
    let single = Heatmap {
        x: vec![5.0],
        y: vec![0.0],
        z: vec![vec![1.0]],
        kind: HeatKind::Binary {
            true_label: "stable".into(),
            false_label: "unstable".into(),
        },
        ..base
    };
    single.save(&dir, "single").expect("single cell");
}

/// The numbers drawn as text in an SVG, in document order.
fn svg_numbers(svg: &str) -> Vec<f64> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = t.split_once('>')?.1.split_once("</text>")?.0;
            body.trim().parse::<f64>().ok()
        })
        .collect()
}

/// A log-coloured map whose values span less than a decade (the DC-gain map's 0.2 to 0.73)
/// still labels its colour bar: at least three tick values inside the data range that are not
/// the axes' (the axes run over 0..9 here, the bar over 0.2..0.73).
#[test]
fn a_log_colour_bar_under_a_decade_has_tick_labels() {
    for log in [true, false] {
        let x: Vec<f64> = (0..10).map(f64::from).collect();
        let y = x.clone();
        let z: Vec<Vec<f64>> = y
            .iter()
            .map(|&b| x.iter().map(|&a| 0.2 + 0.53 * (a + b) / 18.0).collect())
            .collect();
        let map = Heatmap {
            title: "gain".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            x,
            y,
            z,
            colorbar_label: "gain (1)".into(),
            kind: HeatKind::Continuous { log },
            contour_zero: false,
        };
        let dir = out_dir("log-bar");
        map.save(&dir, "map").expect("save");
        let svg = read_svg(&dir.join("map.svg"));
        let bar: Vec<f64> = svg_numbers(&svg)
            .into_iter()
            .filter(|v| (0.2..=0.73).contains(v) && v.fract() != 0.0)
            .collect();
        assert!(bar.len() >= 3, "log {log}: bar ticks {bar:?}");
    }
}

/// The legend of a binary map lists only the classes its cells have: a grid of one class
/// has no swatch for the other, a mixed grid has both.
#[test]
fn a_binary_legend_lists_only_the_classes_on_the_map() {
    let dir = out_dir("binary-legend");
    let map = |z: Vec<Vec<f64>>| Heatmap {
        title: "classes".into(),
        x_label: "x".into(),
        y_label: "y".into(),
        x: vec![0.0, 1.0, 2.0],
        y: vec![0.0, 1.0],
        z,
        colorbar_label: String::new(),
        kind: HeatKind::Binary {
            true_label: "class-yes".into(),
            false_label: "class-no".into(),
        },
        contour_zero: false,
    };
    let legend_of = |z: Vec<Vec<f64>>, stem: &str| {
        let paths = map(z).save(&dir, stem).expect("binary save");
        let svg = read_svg(&paths[0]);
        (svg.contains("class-yes"), svg.contains("class-no"))
    };
    assert_eq!(legend_of(vec![vec![1.0; 3]; 2], "all-yes"), (true, false));
    assert_eq!(legend_of(vec![vec![-1.0; 3]; 2], "all-no"), (false, true));
    assert_eq!(
        legend_of(vec![vec![1.0, -1.0, 1.0], vec![1.0; 3]], "mixed"),
        (true, true)
    );
}
