//! Guarantees of the `reproduce` report's map captions: they are made from the grid the map
//! draws, so a map with no unstable point never points the reader at an unstable region, and a
//! map with some counts them.

use diffdrive::report::reproduce_doc::{caption, data_caption, dc_gain_caption, stability_caption};

/// A grid CSV (`d,v_eq,value`) with the value `cell(d, v)` on d in {-0.04, 0.04} and
/// v in {0, 1, 2}; `None` writes an empty cell.
fn grid(cell: impl Fn(f64, f64) -> Option<f64>) -> String {
    let mut csv = String::from("d,v_eq,value\n");
    for v in [0.0, 1.0, 2.0] {
        for d in [-0.04, 0.04] {
            let value = cell(d, v).map_or(String::new(), |z| z.to_string());
            csv.push_str(&format!("{d},{v},{value}\n"));
        }
    }
    csv
}

#[test]
fn an_all_stable_map_says_so_and_claims_no_unstable_point() {
    // Largest real pole -1 everywhere: all six points stable.
    let c = stability_caption(&grid(|_, _| Some(-1.0))).expect("a grid");
    assert!(
        c.contains("Every one of its 6 grid points is stable"),
        "{c}"
    );
    assert!(!c.contains("are unstable"), "{c}");
    assert!(!c.contains("lowest unstable speed"), "{c}");
}

#[test]
fn a_map_with_unstable_points_counts_them_and_gives_the_lowest_speed() {
    // Unstable (pole >= 0) at d < 0 from v = 1 up: 2 of 6 points, the lowest at 1 m/s.
    let c = stability_caption(&grid(|d, v| {
        Some(if d < 0.0 && v >= 1.0 { 0.5 } else { -1.0 })
    }))
    .expect("a grid");
    assert!(c.contains("2 of 6 grid points are unstable"), "{c}");
    assert!(
        c.contains("lowest unstable speed on the grid is 1.00 m/s"),
        "{c}"
    );
    assert!(!c.contains("Every one"), "{c}");
}

#[test]
fn a_dc_gain_map_with_a_gain_everywhere_has_no_grey_points() {
    // Gains 0.25 .. 0.75: min at (0.04, 0), max at (-0.04, 2).
    let c = dc_gain_caption(&grid(|d, v| Some(0.5 - 2.5 * d + 0.0625 * (v - 1.0) * 2.0)))
        .expect("a grid");
    assert!(
        c.contains("All 6 grid points are stable and have a DC gain"),
        "{c}"
    );
    assert!(c.contains("from 0.2750 to 0.7250 (rad/s)/V"), "{c}");
    assert!(!c.contains("grey"), "{c}");
    assert!(!c.contains("unstable"), "{c}");
}

#[test]
fn a_dc_gain_map_with_empty_cells_counts_them_as_grey() {
    // No gain (empty) at d < 0 from v = 1 up: 2 of 6 points; the others are 0.3 and 0.6.
    let c = dc_gain_caption(&grid(|d, v| {
        if d < 0.0 && v >= 1.0 {
            None
        } else if d < 0.0 {
            Some(0.6)
        } else {
            Some(0.3)
        }
    }))
    .expect("a grid");
    assert!(c.contains("2 of 6 grid points have no DC gain"), "{c}");
    assert!(c.contains("are grey"), "{c}");
    assert!(c.contains("from 0.3000 to 0.6000 (rad/s)/V"), "{c}");
    assert!(!c.contains("All 6"), "{c}");
}

#[test]
fn map_captions_come_from_the_csv_beside_the_figure() {
    let stable = grid(|_, _| Some(-1.0));
    let gains = grid(|_, _| Some(0.5));
    let read = |name: &str| match name {
        "stability_max_real_pole.csv" => Some(stable.clone()),
        "dc_gain.csv" => Some(gains.clone()),
        _ => None,
    };
    let s = data_caption("table1/stability.png", read).expect("stability caption");
    assert!(
        s.contains("Every one of its 6 grid points is stable"),
        "{s}"
    );
    let g = data_caption("no-backemf/dc_gain.png", read).expect("DC-gain caption");
    assert!(g.contains("All 6 grid points"), "{g}");
    assert!(data_caption("table1/sigma.png", read).is_none());
    // Without its data a map's caption states no finding.
    for file in ["table1/stability.png", "table1/dc_gain.png"] {
        assert!(data_caption(file, |_| None).is_none());
        let c = caption(file);
        assert!(!c.contains("Look for the unstable"), "{c}");
        assert!(!c.contains("unstable points"), "{c}");
    }
}
