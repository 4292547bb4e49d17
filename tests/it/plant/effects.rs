//! Real-robot effects (`src/plant/effects`): each effect against its closed form, the seeded
//! noise's determinism, the delays as exact shifts on the inner clock, and the scene section's
//! validation (exit 2 naming the field).

use diffdrive::model::{LpvPlant, Pose};
use diffdrive::plant::effects::{
    quantize, Battery, BatterySpec, EffectsPlant, EffectsSpec, Encoder, NormalStream, StreamId,
};
use diffdrive::plant::{
    ContactForces, LpvModelPlant, Measurement, NonlinearPlant, PhysicsPlant, Plant, PlantEvent,
};
use diffdrive::robot::Robot;
use diffdrive::scene::load_scene;
use diffdrive::study::run_case;
use std::f64::consts::TAU;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Arc, Mutex};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A 6S lithium-ion battery (25.2 V full, 21.0 V empty, 2.2 A h, 0.4 ohm).
const PACK: BatterySpec = BatterySpec {
    voltage_full: 25.2,
    voltage_empty: 21.0,
    capacity_ah: 2.2,
    internal_resistance: 0.4,
};

// ---------------------------------------------------------------- encoders

#[test]
fn a_count_is_the_floor_of_the_ticks_passed() {
    // count = floor(angle N / 2 pi): 10.5 ticks of angle are 10 whole ticks (ceil would say 11,
    // round 11), -0.5 ticks are -1 (truncation towards zero would say 0).
    let n = 4096;
    let enc = Encoder::new(n, 0.0, NormalStream::new(0, StreamId::EncoderRight), 0.0);
    let tick = TAU / n as f64;
    assert_eq!(enc.count_at(10.5 * tick), 10.0);
    assert_eq!(enc.count_at(10.999 * tick), 10.0);
    assert_eq!(enc.count_at(11.001 * tick), 11.0);
    assert_eq!(enc.count_at(-0.5 * tick), -1.0);
    assert_eq!(enc.count_at(0.0), 0.0);
}

#[test]
fn tick_quantisation_bounds_the_speed_error_by_one_tick_per_sample() {
    // A wheel at w(t) = 12 + 8 sin(3 t) rad/s, angle(t) = 12 t + (8/3)(1 - cos 3t), latched
    // every dt = 1 ms: with the counts exact, the differenced speed is the mean speed over the
    // sample, (angle_k - angle_{k-1}) / dt, to within one tick per sample, 2 pi / (N dt)
    // (two floors differ from the exact difference by less than 1). The error is not zero: the
    // mean speed is not a whole number of ticks per sample.
    let (n, dt) = (4096u64, 1e-3);
    let bound = TAU / (n as f64 * dt);
    let angle = |t: f64| 12.0 * t + 8.0 / 3.0 * (1.0 - (3.0 * t).cos());
    let mut enc = Encoder::new(n, 0.0, NormalStream::new(0, StreamId::EncoderRight), 12.0);
    let mut worst: f64 = 0.0;
    for k in 1..=5000 {
        let (t0, t1) = ((k - 1) as f64 * dt, k as f64 * dt);
        enc.advance(angle(t1) - angle(t0));
        let speed = enc.latch(dt);
        let mean = (angle(t1) - angle(t0)) / dt;
        let err = (speed - mean).abs();
        assert!(err < bound, "sample {k}: error {err} >= {bound}");
        worst = worst.max(err);
    }
    assert!(worst > 0.5 * bound, "largest error {worst} of {bound}");
}

/// A wrapped plant held at the straight-line equilibrium of `v0` by its equilibrium voltages.
fn at_equilibrium(
    plant: Box<dyn Plant>,
    robot: &Robot,
    spec: &EffectsSpec,
    v0: f64,
) -> (EffectsPlant, f64) {
    let (x, u) = LpvPlant::new(robot, v0, 0.0).equilibrium().unwrap();
    let mut p = EffectsPlant::new(plant, robot, spec, 1000.0, 1);
    p.set_motion(x[0], x[1], x[2], x[3]);
    (p, u[0])
}

#[test]
fn encoder_speeds_are_within_a_tick_per_sample_on_every_plant() {
    // Through the wrapper on the three plants at 1.5 m/s: each wheel's encoder speed is within
    // 2 pi / (N dt) of the wheel's mean speed over the sample, which lies between the spin
    // rates at the sample's two ends (the wheels barely accelerate near the equilibrium), so
    // |w_enc - w_end| <= 2 pi / (N dt) + |w_end - w_start|.
    let robot = Robot::table1().with_cg_offset(0.04);
    let (n, dt) = (1024u64, 1e-3);
    let bound = TAU / (n as f64 * dt);
    let spec = EffectsSpec {
        encoder_ticks_per_rev: Some(n),
        ..EffectsSpec::default()
    };
    let plants: Vec<Box<dyn Plant>> = vec![
        Box::new(LpvModelPlant::new(
            robot.clone(),
            Pose::default(),
            1.0 / 15.0,
        )),
        Box::new(NonlinearPlant::new(robot.clone(), Pose::default())),
        Box::new(PhysicsPlant::new(robot.clone(), Pose::default())),
    ];
    for plant in plants {
        let name = plant.name();
        let (mut p, e) = at_equilibrium(plant, &robot, &spec, 1.5);
        let mut worst: f64 = 0.0;
        for k in 0..2000 {
            let before = p.measurement();
            p.step(e, e, dt);
            let after = p.measurement();
            let enc = p.encoders().unwrap();
            for (w_enc, w0, w1) in [
                (enc[0].speed(), before.wheel_speed_r, after.wheel_speed_r),
                (enc[1].speed(), before.wheel_speed_l, after.wheel_speed_l),
            ] {
                let err = (w_enc - w1).abs();
                assert!(
                    err <= bound + (w1 - w0).abs() + 1e-9,
                    "{name}, sample {k}: {w_enc} vs {w1} (bound {bound})"
                );
                worst = worst.max(err);
            }
        }
        // 1.5 m/s on r = 4.2 cm is 35.7 rad/s, 5.82 ticks a sample: never a whole number.
        assert!(worst > 0.1 * bound, "{name}: {worst}");
        // The inner loop sees the encoders' (v, omega).
        let (v, _) = p.encoder_motion();
        let enc = p.encoders().unwrap();
        let v_enc = robot.wheel_radius * 0.5 * (enc[0].speed() + enc[1].speed());
        assert_eq!(v, v_enc, "{name}");
    }
}

#[test]
fn the_reading_error_has_the_standard_deviation_it_is_given() {
    // A wheel at a constant 40 rad/s read with sigma = 4 ticks: the speed error of one sample is
    // (e_k - e_{k-1} + q) 2 pi / (N dt), e ~ N(0, sigma^2) independent, q the quantisation
    // (|q| < 1, variance at most 1/6 for two uniform remainders). Its variance is 2 sigma^2 plus
    // at most 1/6 ticks^2: the sample standard deviation over 20000 samples lies within 3 %
    // of sqrt(2) sigma (the quantisation adds 0.26 %; the sampling error of a variance of
    // n = 20000 correlated pairs is about 1 %).
    let (n, dt, sigma) = (4096u64, 1e-3, 4.0);
    let mut enc = Encoder::new(n, sigma, NormalStream::new(3, StreamId::EncoderRight), 40.0);
    let unit = TAU / (n as f64 * dt);
    let errs: Vec<f64> = (0..20000)
        .map(|_| {
            enc.advance(40.0 * dt);
            (enc.latch(dt) - 40.0) / unit
        })
        .collect();
    let mean = errs.iter().sum::<f64>() / errs.len() as f64;
    let sd = (errs.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / errs.len() as f64).sqrt();
    let expected = 2f64.sqrt() * sigma;
    assert!(
        (sd / expected - 1.0).abs() < 0.03,
        "sd {sd} ticks vs {expected}"
    );
}

// ---------------------------------------------------------------- noise streams

#[test]
fn the_same_seed_gives_the_same_numbers_and_another_seed_others() {
    let draw = |seed, id| {
        let mut s = NormalStream::new(seed, id);
        (0..1000).map(|_| s.next_normal()).collect::<Vec<f64>>()
    };
    let a = draw(7, StreamId::EncoderRight);
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
    assert_eq!(bits(&a), bits(&draw(7, StreamId::EncoderRight)));
    let other_seed = draw(8, StreamId::EncoderRight);
    let other_stream = draw(7, StreamId::EncoderLeft);
    // Independent streams share no value (a coincidence of two f64 draws has probability ~0).
    assert!(a.iter().zip(&other_seed).all(|(x, y)| x != y));
    assert!(a.iter().zip(&other_stream).all(|(x, y)| x != y));
    // Standard normal: over 1e5 draws the mean is within 5 standard errors (5/sqrt(n)) of 0
    // and the variance within 5 sqrt(2/n) of 1.
    let mut s = NormalStream::new(11, StreamId::EncoderLeft);
    let n = 100_000;
    let z: Vec<f64> = (0..n).map(|_| s.next_normal()).collect();
    let mean = z.iter().sum::<f64>() / n as f64;
    let var = z.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
    assert!(mean.abs() < 5.0 / (n as f64).sqrt(), "mean {mean}");
    assert!(
        (var - 1.0).abs() < 5.0 * (2.0 / n as f64).sqrt(),
        "variance {var}"
    );
}

#[test]
fn a_scene_run_with_noise_is_the_same_bit_for_bit_and_a_new_seed_changes_it() {
    let path = root().join("scenes/effects/p1-d1-pi3-effects.ron");
    let mut scene = load_scene(&path).unwrap();
    let kind = diffdrive::plant::PlantKind::Lpv;
    let a = run_case(&scene, 0, kind, |_| {});
    let b = run_case(&scene, 0, kind, |_| {});
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
    assert_eq!(bits(&a.record.v_meas), bits(&b.record.v_meas));
    assert_eq!(bits(&a.record.x), bits(&b.record.x));
    assert_eq!(
        bits(&a.record.supply_voltage),
        bits(&b.record.supply_voltage)
    );
    scene.effects.seed += 1;
    let c = run_case(&scene, 0, kind, |_| {});
    assert_ne!(bits(&a.record.v_meas), bits(&c.record.v_meas));
}

// ---------------------------------------------------------------- battery

#[test]
fn a_battery_at_constant_current_sags_by_r_i_and_discharges_by_i_t() {
    // 6 A for 600 s in 1 ms draws: charge = i t = 6 * 600 / 3600 = 1 A h; the open circuit
    // falls linearly in the charge, 25.2 - (25.2 - 21.0) * 1 / 2.2; the terminal voltage is R i
    // = 0.4 * 6 = 2.4 V below it.
    let (i, dt, steps) = (6.0, 1e-3, 600_000);
    let mut b = Battery::new(PACK);
    assert_eq!(b.open_circuit_voltage(), 25.2);
    for _ in 0..steps {
        b.draw(i, dt);
    }
    let t = steps as f64 * dt;
    let used = i * t / 3600.0;
    assert!(
        (b.charge_used_ah() - used).abs() < 1e-9,
        "{}",
        b.charge_used_ah()
    );
    let ocv = 25.2 - (25.2 - 21.0) * used / 2.2;
    assert!((b.open_circuit_voltage() - ocv).abs() < 1e-9);
    assert!((b.open_circuit_voltage() - b.terminal_voltage(i) - 0.4 * i).abs() < 1e-12);
    assert!((b.voltage() - (ocv - 0.4 * i)).abs() < 1e-9);
    // Two more A h, 3 A h in all, past the 2.2 A h: the open circuit stays at voltage_empty.
    for _ in 0..2 * steps {
        b.draw(i, dt);
    }
    assert!(b.charge_used_ah() > PACK.capacity_ah);
    assert_eq!(b.open_circuit_voltage(), 21.0);
}

/// The voltages a [`Probe`] was given, shared with the test.
type Log = Arc<Mutex<Vec<(f64, f64)>>>;

/// A plant that logs the voltages it is given and holds fixed currents (wheels at rest).
struct Probe {
    log: Log,
    currents: (f64, f64),
    t: f64,
}

impl Plant for Probe {
    fn name(&self) -> &'static str {
        "probe"
    }
    fn step(&mut self, e_r: f64, e_l: f64, dt: f64) {
        self.log.lock().unwrap().push((e_r, e_l));
        self.t += dt;
    }
    fn measurement(&self) -> Measurement {
        Measurement {
            t: self.t,
            i_r: self.currents.0,
            i_l: self.currents.1,
            ..Measurement::default()
        }
    }
    fn contact_forces(&self) -> Option<ContactForces> {
        None
    }
    fn drain_events(&mut self) -> Vec<PlantEvent> {
        Vec::new()
    }
    fn set_motion(&mut self, _: f64, _: f64, _: f64, _: f64) {}
}

/// A probe with currents `currents` wrapped in `spec` (1 kHz, `substeps` steps a sample), and
/// its log.
fn probe(
    currents: (f64, f64),
    spec: &EffectsSpec,
    robot: &Robot,
    substeps: usize,
) -> (EffectsPlant, Log) {
    let log: Log = Arc::new(Mutex::new(Vec::new()));
    let p = Probe {
        log: log.clone(),
        currents,
        t: 0.0,
    };
    (
        EffectsPlant::new(Box::new(p), robot, spec, 1000.0, substeps),
        log,
    )
}

#[test]
fn the_battery_clamps_the_armature_voltages_to_its_sagging_supply() {
    // Armature currents of 2 A and 3 A held with both wheels driven forward: the battery
    // delivers i = 5 A, so after k steps of dt it has given 5 k dt / 3600 A h and its supply is
    // ocv - R i = 25.2 - 4.2 (used / 2.2) - 0.4 * 5; a 100 V demand is clamped to exactly that.
    // Driven backwards with currents (-2, -3) A, the bridges draw the same 5 A (sgn(e) i).
    let robot = Robot::table1();
    let spec = EffectsSpec {
        battery: Some(PACK),
        ..EffectsSpec::default()
    };
    let dt = 1e-3;
    for (sign, currents) in [(1.0, (2.0, 3.0)), (-1.0, (-2.0, -3.0))] {
        let (mut p, log) = probe(currents, &spec, &robot, 1);
        for k in 0..1000 {
            p.step(100.0 * sign, 100.0 * sign, dt);
            let used = 5.0 * k as f64 * dt / 3600.0;
            let supply = 25.2 - 4.2 * used / 2.2 - 0.4 * 5.0;
            let (e_r, e_l) = log.lock().unwrap()[k];
            assert!(
                (e_r - sign * supply).abs() < 1e-9,
                "step {k}: {e_r} vs {supply}"
            );
            assert_eq!(e_r, e_l);
        }
        let s = p.supply().unwrap();
        assert!((s.charge_used_ah - 5.0 * 1000.0 * dt / 3600.0).abs() < 1e-12);
    }
}

// ---------------------------------------------------------------- PWM

#[test]
fn pwm_levels_are_within_half_a_level_of_the_demand() {
    // 10 bits on 24 V: levels of 24 / 1024 V. Rounding to the nearest level errs by at most
    // half a level, supply / 2^11, inside the bound supply / 2^10; and a demand between
    // levels is not met exactly.
    let (supply, bits) = (24.0, 10);
    let level = supply / 1024.0;
    let mut worst: f64 = 0.0;
    for k in 0..=20_000 {
        let e = -supply + 2.0 * supply * k as f64 / 20_000.0 + 1e-7;
        let q = quantize(e, supply, bits);
        let err = (q - e.clamp(-supply, supply)).abs();
        assert!(err <= level / 2.0 + 1e-12, "{e}: {q}");
        assert!(err <= supply / 1024.0);
        assert!(
            ((q / level) - (q / level).round()).abs() < 1e-9,
            "{q} is not a level"
        );
        worst = worst.max(err);
    }
    assert!(worst > 0.49 * level, "{worst}");
    // 2.3 and 2.7 levels: the nearer level, 2 and 3 (floor would give 2 for both).
    assert!((quantize(2.3 * level, supply, bits) - 2.0 * level).abs() < 1e-12);
    assert!((quantize(2.7 * level, supply, bits) - 3.0 * level).abs() < 1e-12);
    assert!((quantize(-2.7 * level, supply, bits) + 3.0 * level).abs() < 1e-12);
    // Beyond the supply: the full supply, a level itself.
    assert_eq!(quantize(30.0, supply, bits), supply);
}

#[test]
fn pwm_through_the_plant_uses_the_robot_supply() {
    // A robot with a 24 V supply and 8-bit drivers: 5 V comes out as the nearest multiple of
    // 24/256 V, 53 levels = 4.96875 V (5 / 0.09375 = 53.33).
    let mut robot = Robot::table1();
    robot.motor.supply_voltage = Some(24.0);
    let spec = EffectsSpec {
        pwm_bits: Some(8),
        ..EffectsSpec::default()
    };
    let (mut p, log) = probe((0.0, 0.0), &spec, &robot, 1);
    p.step(5.0, -5.0, 1e-3);
    assert_eq!(log.lock().unwrap()[0], (4.96875, -4.96875));
}

// ---------------------------------------------------------------- delays

#[test]
fn the_actuation_delay_holds_each_sample_for_exactly_k_samples() {
    // 3 ms at 1 kHz, 4 plant steps a sample: the voltages of sample n reach the plant in every
    // step of sample n + 3; before, the line holds the voltages of the plant's motion at the
    // start (0 V at rest).
    let robot = Robot::table1();
    let spec = EffectsSpec {
        actuation_delay: 0.003,
        ..EffectsSpec::default()
    };
    let (mut p, log) = probe((0.0, 0.0), &spec, &robot, 4);
    for n in 0..20 {
        for _ in 0..4 {
            p.step(n as f64, -(n as f64), 2.5e-4);
        }
    }
    let log = log.lock().unwrap();
    for (j, &(e_r, e_l)) in log.iter().enumerate() {
        let sample = j / 4;
        let expected = sample.saturating_sub(3) as f64 * f64::from(u8::from(sample >= 3));
        assert_eq!((e_r, e_l), (expected, -expected), "step {j}");
    }
}

/// v, omega and the currents of the frozen LPV plant (linear time-invariant: re-linearised
/// only at the start) driven open loop by a voltage step from sample 0, with the actuation delay
/// `delay` s.
fn lpv_step(delay: f64) -> Vec<[f64; 5]> {
    let robot = Robot::table1().with_cg_offset(0.04);
    let lpv = LpvModelPlant::new(robot.clone(), Pose::default(), f64::INFINITY);
    let spec = EffectsSpec {
        actuation_delay: delay,
        ..EffectsSpec::default()
    };
    let mut p = EffectsPlant::new(Box::new(lpv), &robot, &spec, 1000.0, 1);
    (0..400)
        .map(|_| {
            p.step(6.0, 4.0, 1e-3);
            let m = p.measurement();
            [m.v, m.omega, m.i_r, m.i_l, m.pose.x]
        })
        .collect()
}

#[test]
fn a_delay_of_k_steps_shifts_the_lpv_step_response_by_k_samples() {
    // The frozen LPV plant is linear and time-invariant and starts at rest with 0 V: delaying
    // its input by k samples delays its whole response by k samples, bit for bit, and leaves
    // it at rest before.
    let k = 7;
    let base = lpv_step(0.0);
    let late = lpv_step(k as f64 * 1e-3);
    for n in 0..base.len() {
        if n < k {
            assert_eq!(late[n], [0.0; 5], "sample {n}");
        } else {
            assert_eq!(late[n], base[n - k], "sample {n}");
        }
    }
    assert!(base[50][0] > 0.0);
}

/// A command step on the LPV plant through a whole scene run (`run_case`), with the scene's
/// `effects` section `effects` (RON), and its recorded speed, yaw rate and voltages.
fn scene_step(name: &str, effects: &str) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<String>) {
    let dir = std::env::temp_dir().join(format!("diffdrive-effects-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let robot = root().join("scenes/robots/p1.ron");
    let text = format!(
        r#"Scene(
    name: "step",
    robots: [RobotCase(name: "p1", file: "{}", gains: D1)],
    // Re-linearised only at the start (the period, 1e4 s, is far beyond the run): the closed
    // loop is linear and time-invariant.
    plant: PlantSettings(default: Lpv, lpv_relinearize_period: 1e4),
    effects: {effects},
    task: Commands(sequence: [Hold(duration: 0.5, v_c: 1.0, omega_c: 0.5)]),
)"#,
        robot.display()
    );
    let path = dir.join("step.ron");
    std::fs::write(&path, text).unwrap();
    let scene = load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
    let r = run_case(&scene, 0, diffdrive::plant::PlantKind::Lpv, |_| {});
    (r.record.v, r.record.omega, r.record.e_r, r.notes)
}

#[test]
fn a_compute_delay_of_k_steps_shifts_a_closed_loop_step_by_k_samples() {
    // The command sequence's outer loop runs at the inner rate; with the command landing k
    // samples late, the closed loop (PI and frozen LPV plant, at rest with zero error until the
    // command lands) answers the same step k samples later, bit for bit.
    let k = 12;
    let (v0, w0, e0, _) = scene_step("c0", "Effects()");
    let (v1, w1, e1, notes) = scene_step("c12", "Effects(compute_delay: 0.012)");
    assert!(
        notes.iter().all(|n| !n.contains("compute_delay")),
        "{notes:?}"
    );
    let n = v0.len();
    assert_eq!(v1.len(), n);
    for j in 0..n {
        let (a, b) = if j < k {
            ((0.0, 0.0, 0.0), (v1[j], w1[j], e1[j]))
        } else {
            ((v0[j - k], w0[j - k], e0[j - k]), (v1[j], w1[j], e1[j]))
        };
        assert_eq!(a, b, "sample {j}");
    }
    assert!(v0[100] > 0.1);
}

#[test]
fn a_delay_between_steps_is_rounded_and_said_so() {
    // 4.3 ms at 1 kHz: 4 steps, 4 ms, with a note naming both values.
    let (_, _, _, notes) = scene_step("c43", "Effects(actuation_delay: 0.0043)");
    let note = notes
        .iter()
        .find(|n| n.contains("effects.actuation_delay"))
        .expect("a note on the rounding");
    assert!(
        note.contains("0.0043") && note.contains("4 steps = 0.004 s"),
        "{note}"
    );
}

// ---------------------------------------------------------------- the run's JSON

#[test]
fn the_run_json_echoes_the_effects_and_carries_the_battery_metrics() {
    let o = Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .args([
            "run",
            "scenes/effects/p1-d1-pi3-effects.ron",
            "--plant",
            "lpv",
            "--json",
        ])
        .arg("--out")
        .arg(std::env::temp_dir().join(format!("diffdrive-effects-json-{}", std::process::id())))
        .current_dir(root())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let fx = &v["settings"]["effects"];
    assert_eq!(fx["seed"], 7);
    assert_eq!(fx["encoder_ticks_per_rev"], 4096);
    assert_eq!(fx["actuation_delay_steps"], 4);
    assert_eq!(fx["compute_delay_steps"], 20);
    assert_eq!(fx["compute_delay_s"], 0.02);
    assert_eq!(fx["pwm_bits"], 10);
    assert_eq!(fx["battery"]["voltage_full"], 33.6);
    // The supply never exceeds the open circuit when full and stays above the pack's empty
    // voltage less R times the stall current of both motors at full voltage,
    // 2 * 33.6 / r_a (a bound, not the value).
    let m = &v["metrics"];
    let vmin = m["min_supply_voltage"].as_f64().unwrap();
    let r_a = 3.01;
    assert!(
        vmin <= 33.6 && vmin > 28.0 - 0.4 * 2.0 * 33.6 / r_a,
        "{vmin}"
    );
    // The charge is below what both motors at their stall current would draw over the run.
    let used = m["charge_used_ah"].as_f64().unwrap();
    let t = m["duration_s"].as_f64().unwrap();
    assert!(used > 0.0 && used < 2.0 * 33.6 / r_a * t / 3600.0, "{used}");
    // Without the section: no effects key, no battery metrics.
    let o = Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .args([
            "run",
            "scenes/tracking/p1-d1-pi3.ron",
            "--plant",
            "lpv",
            "--json",
        ])
        .arg("--out")
        .arg(std::env::temp_dir().join(format!("diffdrive-effects-json0-{}", std::process::id())))
        .current_dir(root())
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["settings"].is_null());
    assert!(v["metrics"].get("min_supply_voltage").is_none());
}

// ---------------------------------------------------------------- validation

/// Runs `diffdrive run` on the example scene with `from` replaced by `to`.
fn run_variant(tag: &str, from: &str, to: &str) -> (i32, String, String) {
    let src = std::fs::read_to_string(root().join("scenes/effects/p1-d1-pi3-effects.ron")).unwrap();
    assert!(src.contains(from), "{from}");
    let text = src.replacen(from, to, 1).replace(
        "../robots/p1.ron",
        &root().join("scenes/robots/p1.ron").display().to_string(),
    );
    let path = std::env::temp_dir().join(format!(
        "diffdrive-effects-bad-{}-{tag}.ron",
        std::process::id()
    ));
    std::fs::write(&path, &text).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .arg("run")
        .arg(&path)
        .arg("--json")
        .output()
        .unwrap();
    let line = text
        .lines()
        .position(|l| l.contains(to.split(':').next().unwrap().trim()))
        .map_or(0, |i| i + 1);
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).to_string(),
        format!("{}:{line}:", path.display()),
    )
}

#[test]
fn every_bad_effects_value_exits_2_naming_file_line_and_field() {
    let cases = [
        ("ticks0", "encoder_ticks_per_rev: 4096", "encoder_ticks_per_rev: 0", "effects.encoder_ticks_per_rev"),
        ("ticksbig", "encoder_ticks_per_rev: 4096", "encoder_ticks_per_rev: 33554432", "effects.encoder_ticks_per_rev"),
        ("noiseneg", "encoder_noise_ticks: 0.5", "encoder_noise_ticks: -0.5", "effects.encoder_noise_ticks"),
        ("noisenan", "encoder_noise_ticks: 0.5", "encoder_noise_ticks: NaN", "effects.encoder_noise_ticks"),
        ("noisenoticks", "encoder_ticks_per_rev: 4096,", "", "effects.encoder_noise_ticks"),
        ("actneg", "actuation_delay: 0.004", "actuation_delay: -0.004", "effects.actuation_delay"),
        ("actbig", "actuation_delay: 0.004", "actuation_delay: 1.5", "effects.actuation_delay"),
        ("compinf", "compute_delay: 0.02", "compute_delay: inf", "effects.compute_delay"),
        ("pwm0", "pwm_bits: 10", "pwm_bits: 0", "effects.pwm_bits"),
        ("pwmbig", "pwm_bits: 10", "pwm_bits: 25", "effects.pwm_bits"),
        (
            "pwmnosupply",
            "battery: Battery(voltage_full: 33.6, voltage_empty: 28.0, capacity_ah: 2.2,\n                         internal_resistance: 0.4),",
            "",
            "effects.pwm_bits",
        ),
        ("vfull", "voltage_full: 33.6", "voltage_full: 27.0", "effects.battery.voltage_full"),
        ("vempty", "voltage_empty: 28.0", "voltage_empty: 0.0", "effects.battery.voltage_empty"),
        ("cap", "capacity_ah: 2.2", "capacity_ah: 0.0", "effects.battery.capacity_ah"),
        ("res", "internal_resistance: 0.4", "internal_resistance: -0.1", "effects.battery.internal_resistance"),
        ("resinf", "internal_resistance: 0.4", "internal_resistance: inf", "effects.battery.internal_resistance"),
    ];
    for (tag, from, to, field) in cases {
        let (code, err, at) = run_variant(tag, from, to);
        assert_eq!(code, 2, "{tag}: {err}");
        assert!(err.contains(&format!("field `{field}`")), "{tag}: {err}");
        if !to.is_empty() {
            assert!(err.contains(&at), "{tag}: {err} (expected {at})");
        }
    }
    // An unknown field of the section is refused by name.
    let (code, err, _) = run_variant("unknown", "seed: 7,", "seed: 7, jitter: 0.1,");
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("jitter"), "{err}");
}

#[test]
fn the_bundled_effects_scene_loads() {
    let scene = load_scene(Path::new(
        &root().join("scenes/effects/p1-d1-pi3-effects.ron"),
    ))
    .unwrap();
    assert_eq!(scene.effects.encoder_ticks_per_rev, Some(4096));
    assert_eq!(scene.effects.battery.map(|b| b.capacity_ah), Some(2.2));
}
