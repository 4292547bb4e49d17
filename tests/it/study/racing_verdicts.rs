//! Claims C14 and C15 as `study::racing::racing_verdicts` decides them, on lap times and
//! voltages made up here so that each verdict's rule (its doc) gives a known answer: C14 is the
//! combination of "lap time non-increasing in H_p" (per robot), "P2 faster at every H_p" and "the
//! gap shrinks from the first to the last H_p"; C15 compares P2's max |delta_e| at H_p = 15 with
//! 0.8 x and 1 x P1's. A run that did not complete makes a comparison that needs it "not measured".

use diffdrive::plant::PlantKind;
use diffdrive::sim::{Outcome, Record};
use diffdrive::study::racing::{racing_verdicts, RacingRow};
use diffdrive::study::verdict::Verdict;
use diffdrive::study::{Flags, Metrics, RacingMetrics, RunResult};

const H: [usize; 3] = [10, 15, 20];

fn row(robot: &'static str, horizon: usize, lap: f64, delta_e: f64, done: bool) -> RacingRow {
    let mut m = RacingMetrics {
        lap_time_s: lap,
        ..Default::default()
    };
    m.common.max_abs_delta_voltage = delta_e;
    RacingRow {
        robot,
        horizon,
        result: RunResult {
            scene: "made-up".into(),
            robot: robot.to_lowercase(),
            plant: PlantKind::Lpv,
            record: Record::default(),
            metrics: Metrics::Racing(m),
            outcome: if done {
                Outcome::Completed
            } else {
                Outcome::TimedOut { t: 120.0 }
            },
            flags: Flags::default(),
            notes: Vec::new(),
            borders: Vec::new(),
            mpc_horizon: Some(horizon),
            horizons: Vec::new(),
            settings: None,
        },
    }
}

/// Rows from lap times per horizon of P1 and P2 and their max |delta_e| (same at every H_p).
fn rows(p1: [f64; 3], p2: [f64; 3], de: (f64, f64)) -> Vec<RacingRow> {
    let mut v = Vec::new();
    for (i, &h) in H.iter().enumerate() {
        v.push(row("P1", h, p1[i], de.0, true));
        v.push(row("P2", h, p2[i], de.1, true));
    }
    v
}

fn verdict(rows: &[RacingRow], id: &str) -> Verdict {
    racing_verdicts(rows, &H)
        .into_iter()
        .find(|(c, _, _)| *c == id)
        .map(|(_, v, _)| v)
        .expect("claim present")
}

#[test]
fn c14_holds_only_when_every_part_holds() {
    // Laps fall with H_p for both, P2 faster everywhere, the gap shrinks 3 s -> 1 s.
    let good = rows([50.0, 45.0, 42.0], [47.0, 43.0, 41.0], (10.0, 5.0));
    assert_eq!(verdict(&good, "C14"), Verdict::Holds);
    // P1's lap rises at H_p 20 (so the gap grows, 3 s -> 5 s): two of four parts fail.
    let rising = rows([50.0, 45.0, 46.0], [47.0, 43.0, 41.0], (10.0, 5.0));
    assert_eq!(verdict(&rising, "C14"), Verdict::Partly);
    // A tie counts as non-increasing (the rule is b <= a); the gap still shrinks, 3 s -> 1 s.
    let flat = rows([50.0, 42.0, 42.0], [47.0, 41.0, 41.0], (10.0, 5.0));
    assert_eq!(verdict(&flat, "C14"), Verdict::Holds);
    // P2 slower at every H_p, laps rising for both, the gap growing: nothing holds.
    let bad = rows([40.0, 41.0, 42.0], [41.0, 43.0, 45.0], (10.0, 5.0));
    assert_eq!(verdict(&bad, "C14"), Verdict::DoesNotHold);
}

#[test]
fn c14_is_not_measured_when_a_needed_run_did_not_complete() {
    let mut r = rows([50.0, 45.0, 42.0], [47.0, 43.0, 41.0], (10.0, 5.0));
    r[2] = row("P1", 15, 45.0, 10.0, false);
    assert_eq!(verdict(&r, "C14"), Verdict::NotMeasured);
}

#[test]
fn c15_compares_p2_with_0_8_and_1_times_p1_at_h_15() {
    let laps = ([50.0, 45.0, 42.0], [47.0, 43.0, 41.0]);
    assert_eq!(
        verdict(&rows(laps.0, laps.1, (10.0, 7.9)), "C15"),
        Verdict::Holds
    );
    assert_eq!(
        verdict(&rows(laps.0, laps.1, (10.0, 8.1)), "C15"),
        Verdict::Partly
    );
    assert_eq!(
        verdict(&rows(laps.0, laps.1, (10.0, 10.5)), "C15"),
        Verdict::DoesNotHold
    );
    let mut r = rows(laps.0, laps.1, (10.0, 5.0));
    r[3] = row("P2", 15, 43.0, 5.0, false);
    assert_eq!(verdict(&r, "C15"), Verdict::NotMeasured);
}
