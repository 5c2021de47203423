//! The four reference cases of REFERENCE.md, to 0.5 % in every column.

use crate::common::*;
use touchdown_control::Off;
use touchdown_dynamics::{Metrics, Settings, simulate};

/// max stroke, time of max stroke, peak strut force, peak tyre force, max x_u, min ẋ_u, efficiency.
type Row = [f64; 7];

const INACTIVE: Row = [0.27738, 0.18983, 26118.0, 26544.0, 0.33044, -2.5642, 0.6850];
const TAU_25: Row = [0.24746, 0.17490, 25973.0, 26243.0, 0.29951, -2.0889, 0.7713];
const TAU_50: Row = [0.22118, 0.16529, 26507.0, 26848.0, 0.27466, -1.6803, 0.8349];
const ORIFICE: Row = [0.20869, 0.16125, 28244.0, 28740.0, 0.24976, -1.0262, 0.8837];

fn row(m: &Metrics) -> Row {
    [
        m.stroke_max,
        m.time_of_stroke_max,
        m.strut_force_max,
        m.tyre_force_max,
        m.upper_displacement_max,
        m.upper_velocity_min,
        m.efficiency.unwrap_or(f64::NAN),
    ]
}

fn check(name: &str, got: &Metrics, want: &Row) {
    let names = [
        "stroke_max",
        "time_of_stroke_max",
        "strut_force_max",
        "tyre_force_max",
        "upper_displacement_max",
        "upper_velocity_min",
        "efficiency",
    ];
    let got = row(got);
    let mut bad = Vec::new();
    for i in 0..7 {
        let rel = (got[i] - want[i]).abs() / want[i].abs();
        let within = rel <= 5e-3; // false for NaN
        if !within {
            bad.push(format!(
                "{}: {} vs {} ({:.3} %)",
                names[i],
                got[i],
                want[i],
                100.0 * rel
            ));
        }
    }
    assert!(bad.is_empty(), "{name}: {bad:?}");
}

#[test]
fn inactive_strut() {
    let run = simulate(&gear(mr_valve(), Off), &Settings::new(1.0)).unwrap();
    println!("{:?}\n{:?}", run.metrics, run.events);
    check("inactive", &run.metrics, &INACTIVE);
}

#[test]
fn semi_active_25_kpa() {
    let run = simulate(&mr_gear(25.0e3), &Settings::new(1.0)).unwrap();
    println!("{:?}\n{:?}", run.metrics, run.events);
    check("25 kPa", &run.metrics, &TAU_25);
}

#[test]
fn semi_active_50_kpa() {
    let run = simulate(&mr_gear(50.0e3), &Settings::new(1.0)).unwrap();
    check("50 kPa", &run.metrics, &TAU_50);
}

#[test]
fn passive_orifice() {
    let run = simulate(&gear(orifice(), Off), &Settings::new(1.0)).unwrap();
    println!("{:?}\n{:?}", run.metrics, run.events);
    check("orifice", &run.metrics, &ORIFICE);
}
