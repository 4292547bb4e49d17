//! The lap-time bound and the reference lap (`src/bound`) against closed forms: the shortest
//! lap of a circular track, the constant speed on a circle, the triangle and trapezoid
//! profiles of a straight, the reference lap's limits read back from its CSV, the order
//! bound <= reference on the bundled race scenes, the cache, and the command's exit status.

use diffdrive::bound::cache::{cache_key, cached_for_race};
use diffdrive::bound::speed_profile::{speed_profile, Ends, Limits};
use diffdrive::bound::{for_race, BoundSettings};
use diffdrive::control::mpc::MpcConfig;
use diffdrive::robot::Robot;
use diffdrive::track::Track;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::process::Command;

const G: f64 = 9.81;

fn diffdrive(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

fn scratch(name: &str) -> PathBuf {
    crate::support::scratch::fresh_dir("lap-bound", name)
}

/// The wheels' share of the weight of `robot` with its caster at the chassis end on the
/// c.g.'s side, by the moment balance about the axle: N_c = W x_g / x_c, x_g = m_c d / m.
fn wheel_share(robot: &Robot) -> f64 {
    let m = robot.chassis_mass + 2.0 * robot.wheel_mass;
    let x_g = robot.chassis_mass * robot.cg_offset / m;
    let x_c = 0.5 * robot.chassis_length * robot.cg_offset.signum();
    1.0 - x_g / x_c
}

/// A regular n-gon of radius rho: its perimeter 2 n rho sin(pi/n).
fn polygon_perimeter(n: usize, rho: f64) -> f64 {
    2.0 * n as f64 * rho * (PI / n as f64).sin()
}

/// Circle of radius R = 10 m, width w = 2 m, n = 400 points; Table I's chassis (0.28 x
/// 0.25 m, inset m = 0.125 m). Along the inward normal at a vertex the polygonal track ends at
/// (w/2)/cos(pi/n) (the adjacent edges are nearer than the vertex), so the shortest lap is the
/// regular n-gon of radius rho = R - (w/2)/cos(pi/n) + m through the inner ends of the
/// sections, and the bound is its perimeter over v_max, which is within 2e-5 (relative) of
/// the circle's 2 pi (R - w/2 + m) / v_max.
#[test]
fn circle_bound_is_the_inner_polygon_over_v_max() {
    let (r, w, n) = (10.0, 2.0, 400);
    let track = Track::circle(r, n, w).unwrap();
    let robot = Robot::table1();
    let mpc = MpcConfig::default();
    let b = for_race(&track, &robot, &mpc).unwrap();
    let m = 0.125;
    assert_eq!(b.inset_m, m);
    assert_eq!(b.dropped_sections, 0);
    let rho = r - 0.5 * w / (PI / n as f64).cos() + m;
    let expected = polygon_perimeter(n, rho) / mpc.v_max;
    assert!(
        (b.lower_bound_s - expected).abs() <= 1e-7 * expected,
        "{} vs {expected}",
        b.lower_bound_s
    );
    let circle = 2.0 * PI * (r - 0.5 * w + m) / mpc.v_max;
    assert!(
        (expected - circle).abs() <= 2e-5 * circle,
        "{expected} vs {circle}"
    );
    assert!(b.lower_bound_s <= b.reference_lap_s);
}

/// On the circle of the previous test the reference lap runs on the inner n-gon (the
/// minimum-curvature and the shortest path agree there) at the constant speed
/// min(v_max, omega_max rho, sqrt(mu g_eff rho)): the Menger curvature of a regular n-gon's
/// vertices is exactly 1/rho, the MPC's yaw-rate bound is v_max / R, and g_eff is g times the
/// wheels' share of the weight. With mu = 0.03 the friction circle sets the speed
/// (sqrt(0.03 g_eff rho) = 1.51 m/s < 1.83 m/s), with mu = 0.8 the yaw-rate bound does.
#[test]
fn circle_reference_speed_is_the_closed_form() {
    let (r, w, n) = (10.0, 2.0, 400);
    let track = Track::circle(r, n, w).unwrap();
    let mpc = MpcConfig::default();
    let rho = r - 0.5 * w / (PI / n as f64).cos() + 0.125;
    for mu in [0.03, 0.8] {
        let mut robot = Robot::table1();
        robot.contact.friction_coefficient = mu;
        let b = for_race(&track, &robot, &mpc).unwrap();
        let grip = mu * G * wheel_share(&robot);
        assert!((b.grip_mps2 - grip).abs() <= 1e-12 * grip);
        let v = mpc.v_max.min(mpc.v_max * rho / r).min((grip * rho).sqrt());
        let friction_binds = (grip * rho).sqrt() < mpc.v_max * rho / r;
        assert_eq!(
            friction_binds,
            mu < 0.5,
            "the two cases are the two regimes"
        );
        for (k, &vk) in b.reference.v.iter().enumerate() {
            assert!(
                (vk - v).abs() <= 1e-6 * v,
                "mu {mu}, sample {k}: {vk} vs {v}"
            );
        }
        let time = polygon_perimeter(n, rho) / v;
        assert!(
            (b.reference_lap_s - time).abs() <= 1e-6 * time,
            "mu {mu}: {} vs {time}",
            b.reference_lap_s
        );
    }
}

fn straight_limits(v_max: f64, accel: f64) -> Limits {
    Limits {
        v_max,
        omega_max: 1.0,
        omega_min: -1.0,
        wheel_speed: None,
        half_track: 0.125,
        grip: accel,
    }
}

/// A straight from rest to rest with |a| <= a_max (the friction circle with no curvature):
/// L = 4 m, a_max = 1 m/s^2, v_max = 10 m/s never reached: the triangle, 2 sqrt(L / a_max) =
/// 4 s, peak speed sqrt(a_max L) = 2 m/s at the middle; L = 10 m, v_max = 2 m/s: the
/// trapezoid, L / v_max + v_max / a_max = 7 s. The ramps end on nodes (every 0.1 m), where
/// b = v^2, linear in arc length on each segment, represents the profiles exactly. Clarabel's
/// 1e-8 gap leaves the node speeds within about 1e-5 of the profile (an interior point
/// approaches a flat optimum at the square root of its gap), the times within 1e-6.
#[test]
fn straight_profiles_are_the_triangle_and_the_trapezoid() {
    let rest = Ends::Open {
        v_start: 0.0,
        v_end: 0.0,
    };
    let tri = speed_profile(&[0.1; 40], &[0.0; 41], &straight_limits(10.0, 1.0), rest).unwrap();
    assert!((tri.time - 4.0).abs() <= 4e-6, "{}", tri.time);
    assert!((tri.v[20] - 2.0).abs() <= 2e-5, "{}", tri.v[20]);
    let trap = speed_profile(&[0.1; 100], &[0.0; 101], &straight_limits(2.0, 1.0), rest).unwrap();
    assert!((trap.time - 7.0).abs() <= 7e-6, "{}", trap.time);
    for i in 20..=80 {
        assert!((trap.v[i] - 2.0).abs() <= 2e-5, "node {i}: {}", trap.v[i]);
    }
}

/// A closed circle path of radius r = 5 m (a regular 200-gon, Menger curvature 1/r at every
/// vertex) with a loose yaw-rate bound: the speed is min(v_max, sqrt(grip r)) everywhere,
/// v_max = 2 m/s when grip = 1 m/s^2 (sqrt 5 > 2), sqrt(0.5 * 5) when grip = 0.5 m/s^2.
#[test]
fn circle_profile_speed_is_min_of_v_max_and_friction() {
    let (n, r) = (200, 5.0);
    let ds = vec![2.0 * r * (PI / n as f64).sin(); n];
    let kappa = vec![1.0 / r; n];
    for grip in [1.0, 0.5] {
        let lim = Limits {
            omega_max: 10.0,
            ..straight_limits(2.0, grip)
        };
        let p = speed_profile(&ds, &kappa, &lim, Ends::Closed).unwrap();
        let v = 2.0_f64.min((grip * r).sqrt());
        for (k, &vk) in p.v.iter().enumerate() {
            assert!(
                (vk - v).abs() <= 1e-6 * v,
                "grip {grip}, node {k}: {vk} vs {v}"
            );
        }
    }
}

/// Reads a CSV of f64 columns: the header and the rows.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// A copy of the P2 racing scene whose robot grips with mu = 0.15, so that the friction
/// circle (1.13 m/s^2) binds in the bends; paths are absolute so the copy can live anywhere.
fn low_grip_scene(dir: &Path) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let robot = std::fs::read_to_string(root.join("scenes/robots/p2.ron")).unwrap();
    let robot = robot.replacen(
        "    // Optional: contact:",
        "    contact: Contact(friction_coefficient: 0.15),\n    // Optional: contact:",
        1,
    );
    std::fs::write(dir.join("p2-low-grip.ron"), robot).unwrap();
    let scene = std::fs::read_to_string(root.join("scenes/racing/p2-d2-orca.ron")).unwrap();
    let scene = scene
        .replace(
            "\"../robots/p2.ron\"",
            &format!("{:?}", dir.join("p2-low-grip.ron").display().to_string()),
        )
        .replace(
            "\"../tracks/orca.ron\"",
            &format!(
                "{:?}",
                root.join("scenes/tracks/orca.ron").display().to_string()
            ),
        );
    let path = dir.join("low-grip.ron");
    std::fs::write(&path, scene).unwrap();
    path
}

/// The reference lap's CSV (header t,x,y,theta,v,omega): no speed above v_max and, on every
/// segment, the tangential acceleration dv/dt with the lateral acceleration v omega at either
/// end inside the friction circle mu g_eff; both limits are reached somewhere (so the checks
/// test binding constraints), and the CSV's last time is the lap time of the JSON.
#[test]
fn reference_lap_csv_keeps_v_max_and_the_friction_circle() {
    let dir = scratch("csv");
    let scene = low_grip_scene(&dir);
    let out = dir.join("out");
    let o = diffdrive(&[
        "bound",
        scene.to_str().unwrap(),
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let r = &json[0];
    for k in [
        "robot",
        "lower_bound_s",
        "reference_lap_s",
        "mu",
        "v_max",
        "inset_m",
        "iterations",
        "solve_s",
    ] {
        assert!(r.get(k).is_some(), "missing {k}");
    }
    let robot = diffdrive::scene::load_robot(&dir.join("p2-low-grip.ron")).unwrap();
    let grip = 0.15 * G * wheel_share(&robot);
    let v_max = 2.0;
    assert_eq!(r["mu"], 0.15);
    assert!(out.join("p2-reference-lap.svg").exists());
    let (header, rows) = read_csv(&out.join("p2-reference-lap.csv"));
    assert_eq!(header, ["t", "x", "y", "theta", "v", "omega"]);
    let (mut top, mut use_max) = (0.0_f64, 0.0_f64);
    for pair in rows.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        assert!(a[4] <= v_max * (1.0 + 1e-7), "v = {} above v_max", a[4]);
        top = top.max(a[4]);
        let accel = (b[4] - a[4]) / (b[0] - a[0]);
        for lateral in [a[4] * a[5], b[4] * b[5]] {
            let used = accel.hypot(lateral) / grip;
            assert!(used <= 1.0 + 1e-6, "friction use {used} at t = {}", a[0]);
            use_max = use_max.max(used);
        }
    }
    assert!(top >= 0.999 * v_max, "v_max never reached: {top}");
    assert!(
        use_max >= 0.999,
        "the friction circle never binds: {use_max}"
    );
    let t_end = rows.last().unwrap()[0];
    let lap = r["reference_lap_s"].as_f64().unwrap();
    assert!((t_end - lap).abs() <= 1e-9 * lap, "{t_end} vs {lap}");
    assert!(r["lower_bound_s"].as_f64().unwrap() <= lap);
}

/// Both bundled race scenes: the bound lies below the reference lap, the bound is the
/// shortest path over v_max = 2 m/s, the shortest path is shorter than the centre line (89 m
/// at scale 5), and the reference iteration ends on a change below 0.1 % (or its step limit).
#[test]
fn bundled_scenes_bound_below_reference() {
    for scene in [
        "scenes/racing/p1-d1-orca.ron",
        "scenes/racing/p2-d2-orca.ron",
    ] {
        let o = diffdrive(&["bound", scene, "--json"]);
        assert!(
            o.status.success(),
            "{scene}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let r = &json[0];
        let bound = r["lower_bound_s"].as_f64().unwrap();
        let reference = r["reference_lap_s"].as_f64().unwrap();
        assert!(bound < reference, "{scene}: {bound} vs {reference}");
        let length = r["shortest_path_m"].as_f64().unwrap();
        let track =
            diffdrive::scene::load_track_scaled(Path::new("scenes/tracks/orca.ron"), Some(5.0))
                .unwrap();
        assert!(length < track.length(), "{length} vs {}", track.length());
        assert!((bound - length / 2.0).abs() <= 1e-12 * bound);
        assert!(r["iterations"].as_u64().unwrap() >= 1);
        assert!(r["final_change"].as_f64().unwrap().abs() < 1e-3 || r["iterations"] == 40);
    }
}

/// The cache: a second call is a hit with the same answer; another v_max is another key.
#[test]
fn cache_returns_the_stored_answer() {
    let dir = scratch("cache");
    let track = Track::circle(5.0, 120, 1.5).unwrap();
    let robot = Robot::table1();
    let mpc = MpcConfig::default();
    let s = BoundSettings::default();
    let (first, hit1) = cached_for_race(&dir, &track, &robot, &mpc, &s).unwrap();
    let (second, hit2) = cached_for_race(&dir, &track, &robot, &mpc, &s).unwrap();
    assert!(!hit1 && hit2);
    assert!((first.lower_bound_s - second.lower_bound_s).abs() <= 1e-15 * first.lower_bound_s);
    assert!(
        (first.reference_lap_s - second.reference_lap_s).abs() <= 1e-15 * first.reference_lap_s
    );
    let slower = MpcConfig { v_max: 1.5, ..mpc };
    assert_ne!(
        cache_key(&track, &robot, &mpc, &s),
        cache_key(&track, &robot, &slower, &s)
    );
}

/// `bound` on a scene with a syntax error, a missing file and a scene without a race: exit
/// status 2 with a message naming the file (and, for the syntax error, its line).
#[test]
fn bound_on_a_bad_scene_exits_2() {
    let dir = scratch("bad");
    let bad = dir.join("broken.ron");
    std::fs::write(&bad, "Scene(\n  name: \"x\",\n  robots: [,\n)\n").unwrap();
    let o = diffdrive(&["bound", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("broken.ron:3:"), "{err}");
    let o = diffdrive(&["bound", "scenes/racing/no-such-scene.ron"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no-such-scene.ron"));
    let o = diffdrive(&["bound", "scenes/tracking/p2-d2-pi3.ron"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("Racing"));
}
