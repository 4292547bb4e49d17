//! The pass rules of the model claims (`study::claim_rules`) at and around each threshold, with
//! numbers chosen by hand from the rule the claim states (docs/paper-notes.md, C7-C10).

use diffdrive::study::claim_rules::{c7_verdict, c8_verdict, c9_parts, within_ten_percent};
use diffdrive::study::verdict::Verdict;

#[test]
fn c7_holds_below_ten_percent_spread_only() {
    assert_eq!(c7_verdict(0.0), Verdict::Holds);
    assert_eq!(c7_verdict(0.099), Verdict::Holds);
    // "below 10 %": exactly 10 % does not hold.
    assert_eq!(c7_verdict(0.1), Verdict::DoesNotHold);
    assert_eq!(c7_verdict(0.5), Verdict::DoesNotHold);
}

#[test]
fn c8_holds_near_1_15_partly_elsewhere_in_the_right_half_plane() {
    // Within 10 % of 1.15: (1.035, 1.265).
    for pole in [1.15, 1.04, 1.26] {
        assert_eq!(c8_verdict(pole), Verdict::Holds, "{pole}");
    }
    for pole in [1.03, 1.27, 1.3926, 1e-9, 20.0] {
        assert_eq!(c8_verdict(pole), Verdict::Partly, "{pole}");
    }
    // On the imaginary axis or left of it: no right-half-plane pole.
    for pole in [0.0, -1e-9, -1.15, -30.0] {
        assert_eq!(c8_verdict(pole), Verdict::DoesNotHold, "{pole}");
    }
}

#[test]
fn c9_parts_each_within_3_db_of_the_papers_figure() {
    // The paper's figures exactly: P1 [sigma_max, sigma_min] = [-10, -20] dB, P2 = [10, -20] dB
    // (sigma_max of P2 20 dB above P1's).
    assert_eq!(c9_parts([-10.0, -20.0], [10.0, -20.0]), [true; 4]);
    // Each part off by 4 dB alone (the others kept at the figure).
    assert_eq!(
        c9_parts([-10.0, -24.0], [10.0, -20.0]),
        [false, true, true, true]
    );
    assert_eq!(
        c9_parts([-10.0, -20.0], [10.0, -16.0]),
        [true, false, true, true]
    );
    // sigma_max of P2 at 14 dB and P1's moved with it: only the 10 dB part fails.
    assert_eq!(
        c9_parts([-6.0, -20.0], [14.0, -20.0]),
        [true, true, false, true]
    );
    // P1's sigma_max 4 dB higher: only the 20 dB gap fails.
    assert_eq!(
        c9_parts([-6.0, -20.0], [10.0, -20.0]),
        [true, true, true, false]
    );
    // Exactly 3 dB off is not within 3 dB (-23 + 20, -17 + 20, 13 - 10 and 13 + 10 - 20 are
    // exact in f64).
    assert_eq!(c9_parts([-10.0, -23.0], [13.0, -17.0]), [false; 4]);
    // 2.9 dB off in either direction passes (the gap 12.9 - (-10) = 22.9 dB too).
    assert_eq!(c9_parts([-10.0, -17.1], [12.9, -22.9]), [true; 4]);
}

#[test]
fn table2_entries_match_within_ten_percent_inclusive() {
    assert!(within_ten_percent(110.0, 100.0));
    assert!(within_ten_percent(90.0, 100.0));
    assert!(!within_ten_percent(111.0, 100.0));
    assert!(!within_ten_percent(89.0, 100.0));
    // Relative to the paper's magnitude, whatever its sign.
    assert!(within_ten_percent(-95.0, -100.0));
    assert!(!within_ten_percent(100.0, -100.0));
    assert!(!within_ten_percent(f64::NAN, 100.0));
}
