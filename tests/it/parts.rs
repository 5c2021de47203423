//! The strut parts beyond the seed's: a measured tyre curve and a metering pin, each against
//! the model it generalises, and on landings of their own.

use touchdown::Scenario;
use touchdown::scenario::{TyreSpec, ValveSpec};

fn orifice_scenario() -> Scenario {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenarios/reference-orifice.toml"
    );
    Scenario::load(std::path::Path::new(file)).unwrap()
}

/// Every metric of `a` within `rel` of `b`'s.
fn close(a: &touchdown::dynamics::Metrics, b: &touchdown::dynamics::Metrics, rel: f64) {
    for (x, y) in a.reference_values().iter().zip(b.reference_values()) {
        assert!((x - y).abs() <= rel * y.abs(), "{a:?}\nvs {b:?}");
    }
}

#[test]
fn a_two_point_tyre_table_on_the_linear_tyres_slope_lands_as_the_linear_tyre() {
    let linear = Scenario::default();
    let mut table = linear.clone();
    // 62 500 N at 0.125 m: 5e5 N/m exactly.
    table.tyre = TyreSpec::Table {
        deflections: vec![0.0, 0.125],
        forces: vec![0.0, 62_500.0],
        damping: 500.0,
        tension: false,
    };
    let (a, b) = (
        touchdown::simulate(&table).unwrap(),
        touchdown::simulate(&linear).unwrap(),
    );
    close(&a.metrics, &b.metrics, 1e-9);
    assert_eq!(a.events.len(), b.events.len());
}

/// To the integration's accuracy (1e-6): the pin's kinks are located as switches, which
/// restarts the step control there, so the two integrate along slightly different steps.
#[test]
fn a_metering_pin_of_equal_areas_lands_as_the_orifice() {
    let orifice = orifice_scenario();
    let mut pin = orifice.clone();
    pin.valve = ValveSpec::MeteringPin {
        hydraulic_area: 0.0165,
        strokes: vec![0.0, 0.1, 0.3],
        areas: vec![1.2e-3; 3],
        recoil_area: 3.6e-4,
        discharge_coefficient: 0.7,
        density: 850.0,
    };
    let (a, b) = (
        touchdown::simulate(&pin).unwrap(),
        touchdown::simulate(&orifice).unwrap(),
    );
    close(&a.metrics, &b.metrics, 1e-6);
}

/// A pin that closes along the stroke and a measured tyre with kinks: the landing converges
/// with the tolerance (every metric at rtol 1e-6 within 1e-5 of rtol 1e-10), its energy
/// account closes to 1e-6, and a closing pin strokes less than the open orifice it starts as.
#[test]
fn a_landing_on_a_metering_pin_and_a_measured_tyre_converges_and_keeps_its_energy() {
    let mut s = orifice_scenario();
    s.valve = ValveSpec::MeteringPin {
        hydraulic_area: 0.0165,
        strokes: vec![0.0, 0.10, 0.20, 0.30],
        areas: vec![1.4e-3, 1.2e-3, 0.8e-3, 0.5e-3],
        recoil_area: 3.6e-4,
        discharge_coefficient: 0.7,
        density: 850.0,
    };
    s.tyre = TyreSpec::Table {
        deflections: vec![0.0, 0.02, 0.05, 0.10],
        forces: vec![0.0, 9.0e3, 2.6e4, 6.0e4],
        damping: 500.0,
        tension: false,
    };
    let run = touchdown::simulate(&s).unwrap();
    assert!(run.metrics.energy_residual_max < 1e-6, "{:?}", run.metrics);
    let mut tight = s.clone();
    tight.simulation.rtol = 1e-10;
    tight.simulation.atol = 1e-12;
    let reference = touchdown::simulate(&tight).unwrap();
    close(&run.metrics, &reference.metrics, 1e-5);
    let mut open = s.clone();
    open.valve = ValveSpec::MeteringPin {
        hydraulic_area: 0.0165,
        strokes: vec![0.0, 0.3],
        areas: vec![1.4e-3; 2],
        recoil_area: 3.6e-4,
        discharge_coefficient: 0.7,
        density: 850.0,
    };
    let wide = touchdown::simulate(&open).unwrap();
    assert!(run.metrics.stroke_max < wide.metrics.stroke_max);
}

#[test]
fn bad_tables_are_reported_under_their_keys() {
    let mut s = orifice_scenario();
    s.tyre = TyreSpec::Table {
        deflections: vec![0.0, 0.02, 0.01],
        forces: vec![0.0, 9.0e3, 8.0e3],
        damping: 500.0,
        tension: false,
    };
    assert_eq!(
        s.validate().unwrap_err().to_string(),
        "2 invalid values:\n  tyre.deflections[2]: 0.01 does not exceed the entry before it, \
         0.02: entries must increase\n  tyre.forces[2]: 8000 does not exceed the force before \
         it, 9000: forces must increase with deflection"
    );
    s.valve = ValveSpec::MeteringPin {
        hydraulic_area: 0.0165,
        strokes: vec![0.0, 0.1],
        areas: vec![1.2e-3, 0.02],
        recoil_area: 3.6e-4,
        discharge_coefficient: 0.7,
        density: 850.0,
    };
    let e = s.validate().unwrap_err();
    assert!(e.keys().contains(&"valve.areas[1]".to_string()), "{e}");
}

/// A heavy aircraft that bottoms the reference strut, on rigid or on elastic stops.
fn bottoming(stops: touchdown::scenario::StopsSpec) -> Scenario {
    let mut s = Scenario::default();
    s.aircraft.upper_mass = 2500.0;
    s.stops = stops;
    s
}

/// Very stiff, overdamped elastic stops (restitution near zero) land as the rigid, plastic
/// ones: every motion metric within 1 % (the stop takes about 0.1 ms to stop the relative
/// motion, against the rigid stop's instant). The first compression stroke goes on into an
/// elastic stop until the stroke turns, so its peak strut force is the stop's finite spike
/// (its damping times the rate at contact), where a rigid stop's is an impulse and its first
/// stroke ends at the stop.
#[test]
fn very_stiff_elastic_stops_land_as_rigid_ones() {
    use touchdown::scenario::StopsSpec;
    let rigid = touchdown::simulate(&bottoming(StopsSpec::Rigid {})).unwrap();
    let elastic = touchdown::simulate(&bottoming(StopsSpec::Elastic {
        stiffness: 1.0e10,
        damping: 2.0e6,
    }))
    .unwrap();
    assert!(rigid.metrics.bottomed && elastic.metrics.bottomed);
    let (r, e) = (rigid.metrics, elastic.metrics);
    for (name, a, b) in [
        ("stroke_max", e.stroke_max, r.stroke_max),
        ("tyre_force_max", e.tyre_force_max, r.tyre_force_max),
        (
            "upper_displacement_max",
            e.upper_displacement_max,
            r.upper_displacement_max,
        ),
        (
            "upper_velocity_min",
            e.upper_velocity_min,
            r.upper_velocity_min,
        ),
    ] {
        assert!((a - b).abs() <= 0.01 * b.abs(), "{name}: {a} vs {b}");
    }
    assert!(e.strut_force_peak.is_finite());
    // The stop's damping times the rate at contact (the rigid stop's impact rate).
    let spike = 2.0e6 * rigid.impacts[0].relative_velocity;
    assert!(
        e.strut_force_max > 0.5 * spike
            && e.strut_force_max.to_bits() == e.strut_force_peak.to_bits(),
        "{e:?}"
    );
    assert!(e.strut_force_max > r.strut_force_max);
    assert!(
        e.strut_force_peak >= 0.9 * r.strut_force_peak,
        "{e:?}\nvs {r:?}"
    );
    assert!(elastic.impacts.is_empty());
    assert!(
        elastic.metrics.energy_residual_max < 1e-6,
        "{:?}",
        elastic.energy
    );
}

/// A soft elastic bottom stop: the strut passes its end by the stop's deflection, the entry and
/// the release are events, the peak load is the stop's (finite), and the energy account closes.
#[test]
fn a_soft_elastic_stop_deflects_and_keeps_the_energy_account() {
    use touchdown::scenario::StopsSpec;
    let run = touchdown::simulate(&bottoming(StopsSpec::Elastic {
        stiffness: 5.0e6,
        damping: 2.0e4,
    }))
    .unwrap();
    let m = run.metrics;
    assert!(m.bottomed);
    assert!(m.stroke_max > 0.30 && m.stroke_max < 0.32, "{m:?}");
    let kinds: Vec<_> = run.events.iter().map(|e| e.kind).collect();
    let entry = kinds
        .iter()
        .position(|k| *k == touchdown_dynamics::EventKind::Bottoming)
        .unwrap();
    assert!(
        kinds[entry..].contains(&touchdown_dynamics::EventKind::StopRelease),
        "{kinds:?}"
    );
    assert!(run.energy.stop_dissipation > 0.0);
    assert!(m.energy_residual_max < 1e-6, "{:?}", run.energy);
    // The first stroke goes on into the stop: its peak is the stop's load, and it ends where
    // the stroke turns, in the stop.
    let entry_time = run.events[entry].time;
    assert!(m.first_stroke_end.is_some_and(|t| t > entry_time), "{m:?}");
    let peak = run
        .events
        .iter()
        .find(|e| {
            e.kind == touchdown_dynamics::EventKind::PeakStrutForce
                && e.strut_force.to_bits() == m.strut_force_max.to_bits()
        })
        .unwrap();
    assert!(peak.time > entry_time && peak.strut_force > run.events[entry].strut_force);
}
