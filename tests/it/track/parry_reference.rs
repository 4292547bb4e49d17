//! The parry-based projection, distances and violations against the hand-written routines they
//! replaced (kept below, verbatim apart from taking the track's public accessors, as the
//! reference): the same numbers to 1e-9 on the bundled tracks at their intended scale.

use diffdrive::model::Pose;
use diffdrive::scene::load_track_scaled;
use diffdrive::track::{
    analyse_run, track_violations, Footprint, Projection, Track, PROJECTION_WINDOW,
};
use nalgebra::Vector2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::Path;

// ---- The reference: today's (pre-parry) routines of src/track/mod.rs and laps.rs. ----

fn cross(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

fn ref_project_segment(tr: &Track, p: &Vector2<f64>, i: usize) -> Projection {
    let n = tr.len();
    let a = tr.points()[i];
    let b = tr.points()[(i + 1) % n];
    let d = b - a;
    let len2 = d.norm_squared();
    let t = ((p - a).dot(&d) / len2).clamp(0.0, 1.0);
    let point = a + d * t;
    let r = p - point;
    let distance = r.norm();
    let side = cross(&d, &r);
    let lateral = if side >= 0.0 { distance } else { -distance };
    let seg_len = len2.sqrt();
    Projection {
        segment: i,
        t,
        s: tr.wrap_s(tr.arc_lengths()[i] + t * seg_len),
        point,
        lateral,
        distance,
    }
}

fn ref_project(tr: &Track, p: &Vector2<f64>, hint: Option<usize>) -> Projection {
    let window = PROJECTION_WINDOW;
    let n = tr.len();
    if let Some(h) = hint {
        if 2 * window + 1 < n {
            let mut best = ref_project_segment(tr, p, h % n);
            let mut best_k = 0isize;
            for k in -(window as isize)..=(window as isize) {
                let i = (h as isize + k).rem_euclid(n as isize) as usize;
                let pr = ref_project_segment(tr, p, i);
                if pr.distance < best.distance {
                    best = pr;
                    best_k = k;
                }
            }
            let on_edge = best_k.unsigned_abs() == window;
            if !on_edge && best.distance <= 2.0 * tr.max_half_width() {
                return best;
            }
        }
    }
    let mut best = ref_project_segment(tr, p, 0);
    for i in 1..n {
        let pr = ref_project_segment(tr, p, i);
        if pr.distance < best.distance {
            best = pr;
        }
    }
    best
}

fn ref_nearest_index(tr: &Track, p: &Vector2<f64>, hint: Option<usize>) -> usize {
    let pr = ref_project(tr, p, hint);
    let n = tr.len();
    let (a, b) = (pr.segment, (pr.segment + 1) % n);
    let mut best = a;
    let mut bd = (tr.points()[a] - p).norm_squared();
    for i in [(a + n - 1) % n, b, (b + 1) % n] {
        let d = (tr.points()[i] - p).norm_squared();
        if d < bd {
            bd = d;
            best = i;
        }
    }
    best
}

fn ref_outside_distance(tr: &Track, p: &Vector2<f64>, hint: Option<usize>) -> f64 {
    let pr = ref_project(tr, p, hint);
    let n = tr.len();
    let j = (pr.segment + 1) % n;
    let lerp = |w: &[f64]| w[pr.segment] * (1.0 - pr.t) + w[j] * pr.t;
    let depth = if pr.lateral >= 0.0 {
        pr.lateral - lerp(tr.half_widths_left())
    } else {
        -pr.lateral - lerp(tr.half_widths_right())
    };
    depth.max(0.0)
}

fn ref_violation(tr: &Track, fp: &Footprint, pose: &Pose, hint: Option<usize>) -> f64 {
    fp.corners(pose)
        .iter()
        .map(|c| ref_outside_distance(tr, c, hint))
        .fold(0.0, f64::max)
}

/// Today's analyse_run violations: the axle centre projected around the previous sample's
/// segment (as the lap counter's progress tracker does), the corners around the result.
fn ref_violations(tr: &Track, fp: &Footprint, x: &[f64], y: &[f64], th: &[f64]) -> (usize, f64) {
    let (mut violating, mut max_depth) = (0, 0.0f64);
    let mut hint = None;
    for k in 0..x.len() {
        let pr = ref_project(tr, &Vector2::new(x[k], y[k]), hint);
        hint = Some(pr.segment);
        let pose = Pose {
            x: x[k],
            y: y[k],
            theta: th[k],
        };
        let d = ref_violation(tr, fp, &pose, hint);
        if d > 0.0 {
            violating += 1;
            max_depth = max_depth.max(d);
        }
    }
    (violating, max_depth)
}

// ---- The comparisons. ----

const TOL: f64 = 1e-9;

fn bundled(name: &str) -> Track {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenes/tracks/{name}.ron"));
    let t = load_track_scaled(&path, None).unwrap();
    assert_eq!(t.scale(), 5.0, "the bundled tracks' intended scale");
    t
}

/// The paper's robot: 28 cm x 25 cm.
const FP: Footprint = Footprint {
    length: 0.28,
    width: 0.25,
};

/// Points all around the track, inside and outside it, with hints near and far.
fn samples(t: &Track, seed: u64) -> Vec<(Vector2<f64>, Option<usize>)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = t.len();
    let w = t.max_half_width();
    let mut out = Vec::new();
    for i in 0..n {
        for _ in 0..6 {
            let a = t.points()[i] + (t.points()[(i + 1) % n] - t.points()[i]) * rng.random::<f64>();
            let q = a + t.normals()[i] * (w * rng.random_range(-2.5..2.5));
            let hint = match rng.random_range(0..5) {
                0 => None,
                1 => Some(i),
                2 => Some((i + rng.random_range(0..40)) % n),
                3 => Some((i + n - PROJECTION_WINDOW) % n),
                _ => Some(rng.random_range(0..n)),
            };
            out.push((q, hint));
        }
    }
    out
}

fn same_projection(a: &Projection, b: &Projection, t: &Track) -> Result<(), String> {
    let close = (t.ds(a.s, b.s)).abs() < TOL
        && (a.lateral - b.lateral).abs() < TOL
        && (a.distance - b.distance).abs() < TOL
        && (a.point - b.point).norm() < TOL;
    // Different segments only at a shared vertex (the end of one is the start of the next).
    let same_place = a.segment == b.segment && (a.t - b.t).abs() < TOL
        || ((a.t - 1.0).abs() < TOL || a.t < TOL) && ((b.t - 1.0).abs() < TOL || b.t < TOL);
    if close && same_place {
        Ok(())
    } else {
        Err(format!("parry {a:?} vs reference {b:?}"))
    }
}

#[test]
fn projection_distance_and_nearest_index_match_the_reference_on_orca_and_rcp() {
    for name in ["orca", "rcp"] {
        let t = bundled(name);
        let (mut vertex_ties, mut unhinted) = (0, 0);
        for (q, hint) in samples(&t, 7) {
            let new = t.project(&q, hint);
            let old = ref_project(&t, &q, hint);
            same_projection(&new, &old, &t)
                .unwrap_or_else(|e| panic!("{name} {q:?} {hint:?}: {e}"));
            vertex_ties += usize::from(new.segment != old.segment);
            unhinted += usize::from(hint.is_none());
            let g = t.project_global(&q);
            same_projection(&g, &ref_project(&t, &q, None), &t).unwrap();
            assert_eq!(t.nearest_index(&q, hint), ref_nearest_index(&t, &q, hint));
            let (d_new, _) = t.outside_distance(&q, hint);
            let d_old = ref_outside_distance(&t, &q, hint);
            assert!((d_new - d_old).abs() < TOL, "{name}: {d_new} vs {d_old}");
        }
        // The samples exercise the unhinted (global) search, and the two searches break some
        // ties between the two segments that share a vertex differently (same point, same s).
        assert!(unhinted > 100, "{name}: {unhinted}");
        assert!(vertex_ties > 0, "{name}: no vertex ties were exercised");
    }
}

#[test]
fn footprint_violations_match_the_reference_on_orca_and_rcp() {
    for name in ["orca", "rcp"] {
        let t = bundled(name);
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut outside = 0;
        for (q, _) in samples(&t, 3) {
            // The hints the callers pass: none (the MPC), the axle centre's own segment
            // (`track_violations`), and one a few segments off it (a stale one).
            let own = t.project(&q, None).segment;
            let hint = match rng.random_range(0..3) {
                0 => None,
                1 => Some(own),
                _ => Some((own + t.len() + rng.random_range(0..21) - 10) % t.len()),
            };
            let pose = Pose {
                x: q.x,
                y: q.y,
                theta: rng.random_range(-3.2..3.2),
            };
            let new = FP.violation(&t, &pose, hint);
            let old = ref_violation(&t, &FP, &pose, hint);
            assert!(
                (new - old).abs() < TOL,
                "{name} {pose:?} {hint:?}: {new} vs {old}; unhinted {}",
                ref_violation(&t, &FP, &pose, None)
            );
            outside += usize::from(old > 0.0);
        }
        // Both kinds of pose are exercised (the samples reach 2.5 half-widths out).
        assert!(outside > 500, "{name}: {outside} violating poses");
    }
}

#[test]
fn run_violations_match_the_reference_on_a_weaving_lap() {
    for name in ["orca", "rcp"] {
        let t = bundled(name);
        // A lap that weaves across the track and out past both borders: offset
        // 1.2 w/2 sin(2 pi s / 7 m), heading along the centre line plus 0.3 rad sin(...).
        let (mut ts, mut x, mut y, mut th) = (vec![], vec![], vec![], vec![]);
        let steps = 20_000;
        let half = t.max_half_width();
        for k in 0..steps {
            let s = t.length() * k as f64 / steps as f64;
            let (p, f, _) = t.at(s);
            let phase = std::f64::consts::TAU * s / 7.0;
            let q = p + Vector2::new(-f.y, f.x) * (1.2 * half * phase.sin());
            ts.push(k as f64 * 1e-3);
            x.push(q.x);
            y.push(q.y);
            th.push(f.y.atan2(f.x) + 0.3 * (3.0 * phase).sin());
        }
        let (violating, max_depth) = ref_violations(&t, &FP, &x, &y, &th);
        let stats = track_violations(&t, &FP, &x, &y, &th);
        assert_eq!(stats.samples, steps);
        assert_eq!(stats.violating, violating, "{name}");
        assert!((stats.max_depth - max_depth).abs() < TOL, "{name}");
        assert!(
            violating > steps / 10 && violating < steps / 2,
            "{name}: {violating}"
        );
        let rep = analyse_run(&t, &FP, &ts, &x, &y, &th);
        assert_eq!(rep.violations, stats);
    }
}
