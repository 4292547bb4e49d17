//! The animated lap: an SVG (SMIL animation, no script, no network) of the robot's footprint
//! moving along the track at the simulated pace, with the MPC's predicted horizon shown from the
//! outer tick at which it was computed until the next captured one.

use std::fmt::Write as _;

/// What the animation shows. Positions in m, angles in rad, times in s (simulated).
#[derive(Clone, Copy, Debug)]
pub struct LapAnimation<'a> {
    /// Track borders (polylines).
    pub borders: &'a [Vec<(f64, f64)>],
    /// Times of the poses (the outer ticks), increasing.
    pub t: &'a [f64],
    /// Recorded x of the robot at those times.
    pub x: &'a [f64],
    /// Recorded y.
    pub y: &'a [f64],
    /// Recorded heading theta.
    pub theta: &'a [f64],
    /// Predicted horizons (polylines) and the time each was computed at.
    pub horizons: &'a [(f64, Vec<(f64, f64)>)],
    /// Chassis length and width (m): the footprint drawn, centred on (x, y).
    pub footprint: (f64, f64),
    /// A line of text drawn at the top (scene, robot, plant, outcome).
    pub title: &'a str,
}

const WIDTH: f64 = 800.0;
const PAD: f64 = 20.0;
const TITLE_H: f64 = 24.0;

struct Map {
    x0: f64,
    y1: f64,
    s: f64,
}

impl Map {
    fn pt(&self, x: f64, y: f64) -> (f64, f64) {
        (
            PAD + (x - self.x0) * self.s,
            TITLE_H + PAD + (self.y1 - y) * self.s,
        )
    }
    fn polyline(&self, pts: &[(f64, f64)]) -> String {
        pts.iter()
            .map(|&(x, y)| {
                let (a, b) = self.pt(x, y);
                format!("{a:.1},{b:.1}")
            })
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// The bounding box (x0, x1, y0, y1) of the borders and the first `n` poses (finite points).
fn bounds(a: &LapAnimation, n: usize) -> (f64, f64, f64, f64) {
    let all = a
        .borders
        .iter()
        .flatten()
        .copied()
        .chain((0..n).map(|i| (a.x[i], a.y[i])));
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in all.filter(|p| p.0.is_finite() && p.1.is_finite()) {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    (x0, x1, y0, y1)
}

/// The animation as SVG markup (one `<svg>` element), or `None` without poses.
pub fn lap_svg(a: &LapAnimation) -> Option<String> {
    let n = a.t.len().min(a.x.len()).min(a.y.len()).min(a.theta.len());
    if n < 2 {
        return None;
    }
    let (x0, x1, y0, y1) = bounds(a, n);
    let s = (WIDTH - 2.0 * PAD) / (x1 - x0).max(1e-9);
    let m = Map { x0, y1, s };
    let height = TITLE_H + 2.0 * PAD + (y1 - y0) * s;
    let (t0, dur) = (a.t[0], (a.t[n - 1] - a.t[0]).max(1e-3));
    let key = |t: f64| ((t - t0) / dur).clamp(0.0, 1.0);
    let mut svg = String::new();
    let _ = write!(
        svg,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {WIDTH:.0} {height:.0}\" \
         width=\"{WIDTH:.0}\" height=\"{height:.0}\" font-family=\"sans-serif\">\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\
         <text x=\"{PAD}\" y=\"18\" font-size=\"14\">{}</text>",
        super::doc::escape_html(a.title)
    );
    for b in a.borders {
        let _ = write!(
            svg,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"#444\" stroke-width=\"1.5\"/>",
            m.polyline(b)
        );
    }
    let driven: Vec<(f64, f64)> = (0..n).map(|i| (a.x[i], a.y[i])).collect();
    let _ = write!(svg, "<polyline points=\"{}\" fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"1\" stroke-opacity=\"0.5\"/>", m.polyline(&driven));
    write_horizons(&mut svg, a, &m, t0, dur);
    write_footprint(&mut svg, a, &m, n, &key, dur);
    Some(svg)
}

/// Each predicted horizon, shown from its outer tick until the next captured one.
fn write_horizons(svg: &mut String, a: &LapAnimation, m: &Map, t0: f64, dur: f64) {
    let key = |t: f64| ((t - t0) / dur).clamp(0.0, 1.0);
    for (i, (th, pts)) in a.horizons.iter().enumerate() {
        let end = a.horizons.get(i + 1).map_or(t0 + dur, |h| h.0);
        let (k0, k1) = (key(*th), key(end));
        let keys = if k0 <= 0.0 {
            format!("0;{k1:.5}")
        } else {
            format!("0;{k0:.5};{k1:.5}")
        };
        let vals = if k0 <= 0.0 { "1;0" } else { "0;1;0" };
        let _ = write!(
            svg,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"2\" opacity=\"0\">\
             <animate attributeName=\"opacity\" values=\"{vals}\" keyTimes=\"{keys}\" calcMode=\"discrete\" \
             dur=\"{dur:.3}s\" repeatCount=\"indefinite\"/></polyline>",
            m.polyline(pts)
        );
    }
}

/// The footprint moving and turning through the `n` poses, and the closing tags.
fn write_footprint(
    svg: &mut String,
    a: &LapAnimation,
    m: &Map,
    n: usize,
    key: &dyn Fn(f64) -> f64,
    dur: f64,
) {
    let moves: Vec<String> = (0..n)
        .map(|i| {
            let (p, q) = m.pt(a.x[i], a.y[i]);
            format!("{p:.1} {q:.1}")
        })
        .collect();
    // SVG's y axis points down, so a heading theta (counter-clockwise) is a rotation by -theta.
    let turns: Vec<String> = (0..n)
        .map(|i| format!("{:.1}", -a.theta[i].to_degrees()))
        .collect();
    let times: Vec<String> = (0..n).map(|i| format!("{:.5}", key(a.t[i]))).collect();
    let (l, w) = (a.footprint.0 * m.s, a.footprint.1 * m.s);
    let _ = write!(
        svg,
        "<g><animateTransform attributeName=\"transform\" type=\"translate\" values=\"{}\" keyTimes=\"{}\" \
         dur=\"{dur:.3}s\" repeatCount=\"indefinite\"/><g><animateTransform attributeName=\"transform\" \
         type=\"rotate\" values=\"{}\" keyTimes=\"{}\" dur=\"{dur:.3}s\" repeatCount=\"indefinite\"/>\
         <rect x=\"{:.2}\" y=\"{:.2}\" width=\"{l:.2}\" height=\"{w:.2}\" fill=\"#2ca02c\" fill-opacity=\"0.8\" stroke=\"black\" stroke-width=\"0.5\"/>\
         <line x1=\"0\" y1=\"0\" x2=\"{:.2}\" y2=\"0\" stroke=\"black\" stroke-width=\"1\"/></g></g></svg>",
        moves.join(";"),
        times.join(";"),
        turns.join(";"),
        times.join(";"),
        -l / 2.0,
        -w / 2.0,
        l / 2.0,
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    fn straight() -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..=4).map(|i| i as f64 * 0.5).collect();
        let x: Vec<f64> = t.iter().map(|t| 2.0 * t).collect();
        (t, x, vec![0.0; 5], vec![std::f64::consts::FRAC_PI_2; 5])
    }

    #[test]
    fn poses_map_to_the_page_and_the_animation_lasts_the_lap() {
        let (t, x, y, th) = straight();
        let hz = vec![
            (0.0, vec![(0.0, 0.0), (1.0, 0.0)]),
            (1.0, vec![(2.0, 0.0), (3.0, 0.0)]),
        ];
        let svg = lap_svg(&LapAnimation {
            borders: &[],
            t: &t,
            x: &x,
            y: &y,
            theta: &th,
            horizons: &hz,
            footprint: (0.28, 0.2),
            title: "a & b",
        })
        .unwrap();
        // x spans 0..4 m over 760 px: 190 px/m; y = 0 sits at the top padding (44 px).
        assert!(
            svg.contains("values=\"20.0 44.0;210.0 44.0;400.0 44.0;590.0 44.0;780.0 44.0\""),
            "{svg}"
        );
        // The lap lasts 2 s of simulated time.
        assert!(svg.contains("dur=\"2.000s\""));
        // theta = pi/2 (counter-clockwise) is -90 degrees on a y-down page.
        assert!(svg.contains("values=\"-90.0;-90.0"));
        // The second horizon is shown from t = 1 s (key 0.5) to the end.
        assert!(svg.contains("values=\"0;1;0\" keyTimes=\"0;0.50000;1.00000\""));
        assert!(svg.contains("a &amp; b"));
    }

    #[test]
    fn too_few_poses_give_no_animation() {
        assert!(lap_svg(&LapAnimation {
            borders: &[],
            t: &[0.0],
            x: &[0.0],
            y: &[0.0],
            theta: &[0.0],
            horizons: &[],
            footprint: (0.1, 0.1),
            title: "",
        })
        .is_none());
    }
}
