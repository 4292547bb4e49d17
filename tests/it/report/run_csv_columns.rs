//! Guarantee: a run's CSV has the documented columns in their order (the state, the commands,
//! the voltages and delta_e = e_r - e_l, the currents, the contact columns, the outer-tick
//! marks, then the outer loop's telemetry), and every cell is the recorded value it names: a
//! tracking scene on the LPV plant, checked row by row against its record.

use diffdrive::plant::PlantKind;
use diffdrive::report::run_report::write_run;
use diffdrive::scene::load_scene;
use diffdrive::study::run_case;

const TRACKING_HEADER: &str = "t,x,y,theta,v,omega,v_c,omega_c,e_r,e_l,delta_e,i_r,i_l,\
friction_use,v_meas,omega_meas,lateral_slip,wheel_slip_r,wheel_slip_l,normal_load_r,\
normal_load_l,normal_load_caster,outer_tick,x_ref,y_ref,theta_ref,x_e,y_e,theta_e";

fn cell(s: &str) -> f64 {
    if s.is_empty() {
        f64::NAN
    } else {
        s.parse().expect("a number")
    }
}

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

#[test]
fn a_tracking_run_writes_its_record_in_the_documented_columns() {
    let scene = load_scene(std::path::Path::new("scenes/tracking/p1-d1-pi5.ron")).expect("scene");
    let r = run_case(&scene, 0, PlantKind::Lpv, |_| {});
    let dir = std::env::temp_dir().join(format!("diffdrive-run-csv-{}", std::process::id()));
    let files = write_run(&r, &dir).expect("report");
    let text = std::fs::read_to_string(&files[0]).expect("the CSV comes first");
    let _ = std::fs::remove_dir_all(&dir);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(TRACKING_HEADER));
    let rec = &r.record;
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(cell).collect()).collect();
    assert_eq!(rows.len(), rec.len());
    let mut tick_x_e = f64::NAN;
    for (i, row) in rows.iter().enumerate() {
        let want = [
            rec.t[i],
            rec.x[i],
            rec.y[i],
            rec.theta[i],
            rec.v[i],
            rec.omega[i],
            rec.v_c[i],
            rec.omega_c[i],
            rec.e_r[i],
            rec.e_l[i],
            rec.e_r[i] - rec.e_l[i],
            rec.i_r[i],
            rec.i_l[i],
            rec.friction_use[i],
            rec.v_meas[i],
            rec.omega_meas[i],
            rec.lateral_slip[i],
            rec.wheel_slip_r[i],
            rec.wheel_slip_l[i],
            rec.normal_load_r[i],
            rec.normal_load_l[i],
            rec.normal_load_caster[i],
            f64::from(u8::from(rec.outer_tick[i])),
        ];
        for (c, (&got, &want)) in row.iter().zip(&want).enumerate() {
            assert!(same(got, want), "row {i} column {c}: {got} vs {want}");
        }
        let tel = rec.telemetry[i].tracking().expect("tracking telemetry");
        let want_tel = [
            tel.x_ref,
            tel.y_ref,
            tel.theta_ref,
            tel.x_e,
            tel.y_e,
            tel.theta_e,
        ];
        for (c, (&got, &want)) in row[23..].iter().zip(&want_tel).enumerate() {
            assert!(same(got, want), "row {i} telemetry {c}: {got} vs {want}");
        }
        // The telemetry is held between outer ticks: x_e changes only at a tick.
        if rec.outer_tick[i] {
            tick_x_e = row[26];
        } else {
            assert!(
                same(row[26], tick_x_e),
                "row {i}: x_e changed between ticks"
            );
        }
    }
}
