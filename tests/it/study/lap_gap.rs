//! A race's gaps to its lap-time bounds (`study::lap_gap::attach_if_lapped`): the bounds are
//! computed, cached and attached only for a run that completed a lap.

use diffdrive::bound::for_race;
use diffdrive::plant::PlantKind;
use diffdrive::scene::{load_scene, SceneTask};
use diffdrive::study::lap_gap::attach_if_lapped;
use diffdrive::study::{run_case, Metrics};
use std::path::Path;

#[test]
fn bounds_are_attached_to_a_race_with_a_lap_and_not_computed_without_one() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut scene = load_scene(&root.join("scenes/racing/p2-d2-orca.ron")).unwrap();
    let SceneTask::Racing { max_time, .. } = &mut scene.task else {
        panic!("a racing scene")
    };
    // 0.5 s at v_max = 2 m/s covers at most 1 m of a lap about 70 m long: no lap completes.
    *max_time = 0.5;
    let mut r = run_case(&scene, 0, PlantKind::Lpv, |_| {});
    let dir = crate::support::scratch::fresh_dir("lap-gap", "short");
    attach_if_lapped(&mut r, &scene, 0, &dir).unwrap();
    let Metrics::Racing(m) = &mut r.metrics else {
        panic!("a race has racing metrics")
    };
    assert!(m.lap_time_s.is_nan(), "no lap in 0.5 s");
    assert!(m.lower_bound_s.is_nan() && m.reference_lap_s.is_nan());
    assert!(m.gap_to_reference.is_nan() && m.ratio_to_bound.is_nan());
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "no bound was computed, so none was cached"
    );

    // The same run given a lap time gets the bounds `for_race` computes, and the gaps of
    // that lap time: lap / reference - 1 and lap / bound.
    m.lap_time_s = 40.0;
    attach_if_lapped(&mut r, &scene, 0, &dir).unwrap();
    let SceneTask::Racing { track, mpc, .. } = &scene.task else {
        unreachable!()
    };
    let b = for_race(track, &scene.robots[0].1, mpc).unwrap();
    let Metrics::Racing(m) = &r.metrics else {
        unreachable!()
    };
    assert_eq!(m.lower_bound_s, b.lower_bound_s);
    assert_eq!(m.reference_lap_s, b.reference_lap_s);
    assert_eq!(m.gap_to_reference, 40.0 / b.reference_lap_s - 1.0);
    assert_eq!(m.ratio_to_bound, 40.0 / b.lower_bound_s);
    assert!(
        std::fs::read_dir(&dir).unwrap().count() > 0,
        "the bounds are cached"
    );
}
