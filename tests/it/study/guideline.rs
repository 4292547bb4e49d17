//! The tracker's guideline check (eqs. 14-15) uses Table II's bandwidths only for the designs
//! Table II describes: with D-I it runs, and on scenes/tracking/p1-d1-pi3.ron (k_x = 2 (1/sqrt 2)
//! 1.27 = 1.796, k_y = (3.8^2 - 2^2)/2^2 = 2.61, v_r = 2, omega_r = kappa v_r = 2.094) eq. (14)
//! holds (1.796 < 9.02/5 = 1.804) and eq. (15) does not (omega_n2 = sqrt(2.094^2 + 2.61 * 2^2) =
//! 3.85 > 18.26/5 = 3.652), so exactly one warning; with other gains it is skipped, with a note.

use diffdrive::control::PiGains;
use diffdrive::plant::PlantKind;
use diffdrive::scene::load_scene;
use diffdrive::scene::schema::GainsSpec;
use diffdrive::study::run::build;

#[test]
fn guideline_check_only_for_the_papers_designs() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut scene = load_scene(&root.join("scenes/tracking/p1-d1-pi3.ron")).unwrap();
    let notes = build(&scene, 0, PlantKind::Lpv).notes;
    // D-I: eq. (14) holds (1.796 < 1.804), eq. (15) does not (3.85 > 3.652), so one warning.
    let warnings: Vec<_> = notes.iter().filter(|n| n.starts_with("warning:")).collect();
    assert_eq!(warnings.len(), 1, "{notes:?}");
    assert!(warnings[0].contains("eq. 15"), "{notes:?}");
    assert!(!notes.iter().any(|n| n.contains("skipped")), "{notes:?}");
    scene.robots[0].0.gains = GainsSpec::Gains(PiGains {
        g2: 9.0,
        ..PiGains::D1
    });
    let notes = build(&scene, 0, PlantKind::Lpv).notes;
    assert!(
        !notes.iter().any(|n| n.starts_with("warning:")),
        "{notes:?}"
    );
    assert!(notes.iter().any(|n| n.contains("skipped")), "{notes:?}");
}
