//! The rig against known answers: a viscous damper's loop in closed form, the record read as
//! written, and a damper's keys identified back from a record it made.

#![allow(clippy::unwrap_used)]

use std::path::Path;

use approx::assert_relative_eq;
use touchdown_rig::{Drive, DriveSpec, Rig, errors, fit, run};

/// The white-noise record of `tests/data/mr-damper`, with its measured force.
fn record() -> Drive {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/mr-damper");
    let spec = DriveSpec::Record {
        file: "ranran_50.csv".into(),
        sample_rate: 3004.8,
        displacement: "D".into(),
        voltage: "Y".into(),
        force: Some("F".into()),
    };
    Drive::of(&spec, &dir).unwrap()
}

fn rig(text: &str) -> Rig {
    Rig::from_toml(text, Path::new(".")).unwrap()
}

#[test]
fn a_viscous_damper_takes_pi_c_omega_x_squared_per_cycle() {
    // Bouc-Wen with no hysteresis and no spring: F = c0 ẋ, so the loop's work per cycle is
    // π c0 ω X²: 1000 N s/m at 2 Hz and 10 mm gives 1.2566 J.
    let r = rig(
        "[damper]\nmodel = \"bouc-wen\"\nc0a = 1000.0\nc0b = 0.0\nk0 = 0.0\nalpha_a = 0.0\n\
                 alpha_b = 0.0\ngamma = 0.0\nbeta = 0.0\na = 0.0\nn = 2.0\neta = 100.0\n\
                 [drive]\nkind = \"sine\"\namplitude = 0.01\nfrequency = 2.0\ncycles = 2\n",
    );
    let force = r.force();
    let cycles = touchdown_rig::cycles(&r.drive, &force, r.drive.per_cycle.unwrap());
    assert_eq!(cycles.len(), 2);
    let expected = std::f64::consts::PI * 1000.0 * (std::f64::consts::TAU * 2.0) * 1e-4;
    assert_relative_eq!(cycles[1].work, expected, max_relative = 1e-5);
    assert_relative_eq!(
        cycles[1].force_max,
        1000.0 * std::f64::consts::TAU * 2.0 * 0.01,
        max_relative = 1e-5
    );
    // A triangle drive's strokes are at 4 X f: the force is ±c0 · 0.08 m/s.
    let t = rig(
        "[damper]\nmodel = \"bouc-wen\"\nc0a = 1000.0\nc0b = 0.0\nk0 = 0.0\nalpha_a = 0.0\n\
                 alpha_b = 0.0\ngamma = 0.0\nbeta = 0.0\na = 0.0\nn = 2.0\neta = 100.0\n\
                 [drive]\nkind = \"triangle\"\namplitude = 0.01\nfrequency = 2.0\ncycles = 1\n",
    );
    let f = t.force();
    assert_relative_eq!(f[10], 80.0, max_relative = 1e-12);
    assert_relative_eq!(f[1000], -80.0, max_relative = 1e-12);
}

#[test]
fn the_record_is_read_in_si_with_its_time_rebuilt() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/mr-damper");
    let spec = DriveSpec::Record {
        file: "ranran_50.csv".into(),
        sample_rate: 3004.8,
        displacement: "D".into(),
        voltage: "Y".into(),
        force: Some("F".into()),
    };
    let d = Drive::of(&spec, &dir).unwrap();
    assert_eq!(d.time.len(), 74_068);
    // The first row: 0.021147 cm, 2.2551 V, 946.961 N; the last time (74 067 / 3004.8 s).
    assert_relative_eq!(d.displacement[0], 0.021147e-2);
    assert_relative_eq!(d.voltage[0], 2.2551);
    assert_relative_eq!(d.measured.as_ref().unwrap()[0], 946.961);
    assert_relative_eq!(d.time[74_067], 74_067.0 / 3004.8);
    // The README's ranges: force -1910 to 1863 N, displacement -0.56 to 0.67 cm.
    let m = d.measured.as_ref().unwrap();
    let (lo, hi) = m
        .iter()
        .fold((0.0_f64, 0.0_f64), |(a, b), v| (a.min(*v), b.max(*v)));
    assert!(
        (-1911.0..-1900.0).contains(&lo) && (1860.0..1870.0).contains(&hi),
        "{lo} {hi}"
    );
    // A column that is not there, and a unit that does not fit, are named.
    let bad = |displacement: &str| {
        let spec = DriveSpec::Record {
            file: "ranran_50.csv".into(),
            sample_rate: 3004.8,
            displacement: displacement.into(),
            voltage: "Y".into(),
            force: None,
        };
        Drive::of(&spec, &dir).unwrap_err().to_string()
    };
    assert!(
        bad("X").contains("drive.displacement: \"X\" is not a column"),
        "{}",
        bad("X")
    );
    assert!(
        bad("F").contains("unit \"N\" is not one a displacement takes"),
        "{}",
        bad("F")
    );
}

#[test]
fn keys_are_identified_back_from_a_record_the_model_made() {
    // A 0.5 s sine-sweep-like drive from a sum of sines, the voltage switching at 0.25 s; the
    // "measured" force is Spencer's with c0a, alpha_b and eta changed, and 1 % noise. The
    // fit from the preset brings them back within 1 %.
    let n: usize = 3000;
    let rate = 6000.0;
    let mut csv = String::from("x [mm],v [V],F [N]\n");
    let truth: touchdown_rig::DamperSpec = touchdown_scenario::from_toml(
        "model = \"spencer\"\nc0a = 2600.0\nalpha_b = 60000.0\neta = 150.0\n",
    )
    .unwrap();
    let drive = {
        let time: Vec<f64> = (0..n).map(|i| i as f64 / rate).collect();
        let x: Vec<f64> = time
            .iter()
            .map(|t| {
                0.004 * (17.0 * t).sin() + 0.002 * (61.0 * t).sin() + 0.001 * (143.0 * t).sin()
            })
            .collect();
        let v: Vec<f64> = time
            .iter()
            .map(|t| if *t < 0.25 { 0.4 } else { 2.0 })
            .collect();
        (time, x, v)
    };
    let (time, x, v) = drive;
    let velocity: Vec<f64> = (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            (x[b] - x[a]) / (time[b] - time[a])
        })
        .collect();
    let made = Drive {
        time: time.clone(),
        displacement: x.clone(),
        velocity,
        voltage: v.clone(),
        measured: None,
        per_cycle: None,
    };
    let force = run(&truth.build().unwrap(), &made, usize::MAX);
    let peak = force.iter().fold(0.0_f64, |m, f| m.max(f.abs()));
    // Deterministic noise: a linear congruential sequence, uniform with 1 % of the peak RMS.
    let mut seed = 12345_u64;
    for i in 0..n {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let u = (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
        csv.push_str(&format!(
            "{},{},{}\n",
            x[i] * 1e3,
            v[i],
            force[i] + 0.01 * peak * u * 12f64.sqrt()
        ));
    }
    let dir = std::env::temp_dir().join(format!("touchdown-rig-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("made.csv"), csv).unwrap();
    let spec = DriveSpec::Record {
        file: "made.csv".into(),
        sample_rate: rate,
        displacement: "x".into(),
        voltage: "v".into(),
        force: Some("F".into()),
    };
    let record = Drive::of(&spec, &dir).unwrap();
    let start: touchdown_rig::DamperSpec =
        touchdown_scenario::from_toml("model = \"spencer\"").unwrap();
    let keys: Vec<fit::FitKey> = ["damper.c0a", "damper.alpha_b", "damper.eta"]
        .iter()
        .map(|k| k.parse().unwrap())
        .collect();
    let f = fit::fit(&start, &record, &keys, (0.0, 0.8)).unwrap();
    for (k, truth) in f.keys.iter().zip([2600.0, 60000.0, 150.0]) {
        assert!(
            (k.value - truth).abs() <= 0.01 * truth,
            "{}: {} against {truth}",
            k.key,
            k.value
        );
        assert!((k.value - truth).abs() <= 4.0 * k.standard_error, "{k:?}");
    }
    // What is left on the held-out fifth is the noise: 1 % of the peak.
    let fitted = run(&f.damper.build().unwrap(), &record, usize::MAX);
    let held_out = errors(&fitted, record.measured.as_ref().unwrap(), (0.8, 1.0));
    assert!(
        held_out.rmse < 0.012 * peak,
        "{held_out:?} against a peak of {peak}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

/// One pass of the record through Spencer's preset at the rig's sub-steps (`h λ <= 1.5`)
/// against one at a fiftieth of their length: 0.35 N RMS, 10.8 N at worst (where the voltage
/// switches), against the 43 N RMS by which a fitted model misses the measurement.
#[test]
fn the_rigs_sub_steps_resolve_the_record_to_a_fraction_of_a_newton() {
    let d = record();
    let spencer: touchdown_rig::DamperSpec =
        touchdown_scenario::from_toml("model = \"spencer\"").unwrap();
    let damper = spencer.build().unwrap();
    let fine = touchdown_rig::schedule(&damper, &d, touchdown_rig::STEP_RATE / 50.0);
    let reference = touchdown_rig::run_with(&damper, &d, usize::MAX, &fine);
    let f = run(&damper, &d, usize::MAX);
    let n = f.len() as f64;
    let rms = (f.iter().zip(&reference))
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        / n;
    let worst = (f.iter().zip(&reference)).fold(0.0_f64, |w, (a, b)| w.max((a - b).abs()));
    assert!(
        rms.sqrt() < 0.5 && worst < 15.0,
        "{} N RMS, {worst} N worst",
        rms.sqrt()
    );
}
