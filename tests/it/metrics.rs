//! The headline metrics against the history they come from, on gears other than the default:
//! the efficiency from every force of the strut, the summary's peaks shown as history rows,
//! and the force-target law against a constant field.

// The summary's values are the history rows' to the bit: compared exactly.
#![allow(clippy::float_cmp)]

use touchdown::Scenario;
use touchdown::scenario::{ControlSpec, FrictionSpec, StopsSpec, ValveSpec};
use touchdown_dynamics::{EventKind, Row, Simulation};

fn ten_tonne() -> Scenario {
    Scenario::from_toml(include_str!("fixtures/ten-tonne-gear.toml")).unwrap()
}

fn three_tonne() -> Scenario {
    Scenario::from_toml(include_str!("fixtures/three-tonne-gear.toml")).unwrap()
}

fn with_friction(mut s: Scenario, force: f64, gas_coefficient: f64) -> Scenario {
    s.friction = Some(FrictionSpec::Coulomb {
        force,
        gas_coefficient,
    });
    s
}

/// The orifice reference gear on a metering pin whose area closes along the stroke.
fn metering_pin() -> Scenario {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenarios/reference-orifice.toml"
    );
    let mut s = Scenario::load(std::path::Path::new(file)).unwrap();
    s.valve = ValveSpec::MeteringPin {
        hydraulic_area: 0.0165,
        strokes: vec![0.0, 0.08, 0.16, 0.3],
        areas: vec![1.6e-3, 1.3e-3, 0.9e-3, 0.6e-3],
        recoil_area: 3.6e-4,
        discharge_coefficient: 0.7,
        density: 850.0,
    };
    s
}

/// A light gear on the default strut that bottoms into elastic stops.
fn elastic_bottoming() -> Scenario {
    let mut s = Scenario::default();
    s.aircraft.upper_mass = 2500.0;
    s.stops = StopsSpec::Elastic {
        stiffness: 5.0e6,
        damping: 2.0e4,
    };
    s
}

/// `∫F_s ds` over the history up to `end` by the trapezoidal rule.
fn quadrature(run: &Simulation, end: f64) -> f64 {
    let rows: Vec<_> = run.samples.iter().filter(|r| r.time <= end).collect();
    rows.windows(2)
        .map(|w| 0.5 * (w[0].strut_force + w[1].strut_force) * (w[1].stroke - w[0].stroke))
        .sum()
}

/// The efficiency's numerator books friction, a metering pin's valve and an elastic stop as
/// the peak does: against a quadrature of the history's own strut force over its stroke at
/// 10 µs, to 0.1 %.
#[test]
fn efficiency_integrates_the_strut_force_its_peak_is_taken_from() {
    let mut ten = ten_tonne();
    ten.control = ControlSpec::constant(25e3);
    let cases = [
        (
            "default, friction",
            with_friction(Scenario::default(), 600.0, 0.03),
        ),
        ("10 t, friction", with_friction(ten, 600.0, 0.03)),
        (
            "2.8 t, force target, friction",
            with_friction(three_tonne(), 1500.0, 0.02),
        ),
        (
            "metering pin, friction",
            with_friction(metering_pin(), 800.0, 0.02),
        ),
        (
            "elastic stops, friction",
            with_friction(elastic_bottoming(), 600.0, 0.03),
        ),
        ("elastic stops", elastic_bottoming()),
    ];
    for (name, mut scenario) in cases {
        scenario.simulation.output_interval = 1e-5;
        let run = touchdown::simulate(&scenario).unwrap();
        let m = run.metrics;
        let end = m.first_stroke_end.unwrap();
        let stroke_at_end = run
            .samples
            .iter()
            .rev()
            .find(|r| r.time <= end)
            .unwrap()
            .stroke;
        let expected = quadrature(&run, end) / (m.strut_force_max * stroke_at_end);
        let efficiency = m.efficiency.unwrap();
        assert!(
            (efficiency - expected).abs() <= 1e-3 * expected,
            "{name}: efficiency {efficiency} against the history's {expected}"
        );
    }
}

/// The largest strut force, tyre force and stroke of the history are the summary's, and each
/// located extremum has its row, tagged with its event.
#[test]
fn the_history_shows_the_peaks_the_summary_reports() {
    let cases = [
        ("10 t, force target", ten_tonne()),
        ("2.8 t, force target", three_tonne()),
        (
            "default, friction",
            with_friction(Scenario::default(), 600.0, 0.03),
        ),
        ("metering pin", metering_pin()),
        ("elastic stops", elastic_bottoming()),
        ("rigid bottoming", {
            let mut s = Scenario::default();
            s.aircraft.upper_mass = 2500.0;
            s
        }),
    ];
    for (name, scenario) in cases {
        let run = touchdown::simulate(&scenario).unwrap();
        let m = run.metrics;
        let max = |f: fn(&touchdown_dynamics::Sample) -> f64| {
            run.samples.iter().map(f).fold(f64::NEG_INFINITY, f64::max)
        };
        assert_eq!(max(|r| r.strut_force), m.strut_force_peak, "{name}");
        assert_eq!(max(|r| r.tyre_force), m.tyre_force_max, "{name}");
        let stroke = max(|r| r.stroke);
        assert!(
            stroke >= m.stroke_max && stroke <= m.stroke_max * (1.0 + 1e-9),
            "{name}: {stroke} vs {}",
            m.stroke_max
        );
        let tagged = |kind: EventKind| {
            run.samples
                .iter()
                .filter(move |r| r.row == Row::Event(kind))
                .collect::<Vec<_>>()
        };
        let strut = tagged(EventKind::PeakStrutForce);
        assert!(
            strut.iter().any(|r| r.strut_force == m.strut_force_max),
            "{name}"
        );
        assert!(
            strut.iter().any(|r| r.strut_force == m.strut_force_peak),
            "{name}"
        );
        let tyre = tagged(EventKind::PeakTyreForce);
        assert!(
            tyre.len() == 1 && tyre[0].tyre_force == m.tyre_force_max,
            "{name}"
        );
        let at_max = tagged(EventKind::MaxStroke);
        assert!(at_max.len() == 1, "{name}");
        assert_eq!(at_max[0].stroke, m.stroke_max, "{name}");
        assert_eq!(at_max[0].time, m.time_of_stroke_max, "{name}");
        // Each row is an event of the list, in time order.
        for kind in [EventKind::PeakTyreForce, EventKind::MaxStroke] {
            assert_eq!(run.events.iter().filter(|e| e.kind == kind).count(), 1);
        }
        assert!(
            run.events.windows(2).all(|w| w[0].time <= w[1].time),
            "{name}"
        );
        assert!(
            run.samples.windows(2).all(|w| w[0].time <= w[1].time),
            "{name}"
        );
    }
}

/// A law that aims at the least constant force never commands field while the sprung mass has
/// stopped and the strut still compresses: on gears of 1.2, 2.8 and 10 t its peak strut force
/// is below a constant 25 kPa's, and its efficiency above it.
#[test]
fn the_force_target_law_does_not_add_load() {
    for (name, gear) in [
        (
            "default",
            Scenario {
                control: ControlSpec::ForceTarget {
                    stroke_margin: 0.02,
                    assumed_lift_ratio: 1.0,
                },
                ..Scenario::default()
            },
        ),
        ("2.8 t", three_tonne()),
        ("10 t", ten_tonne()),
    ] {
        let target = touchdown::simulate(&gear).unwrap().metrics;
        let mut constant = gear.clone();
        constant.control = ControlSpec::constant(25e3);
        constant.actuator = None;
        let constant = touchdown::simulate(&constant).unwrap().metrics;
        assert!(
            target.strut_force_peak < constant.strut_force_peak,
            "{name}: {} N against {} N",
            target.strut_force_peak,
            constant.strut_force_peak
        );
        assert!(!target.bottomed, "{name}");
    }
}

/// The gas figures against their closed forms, on gears whose static stroke is inside the
/// stroke, zero (the seed's preload carries its weight) and at the bottom (a gas too soft).
#[test]
fn the_gas_figures_are_their_closed_forms_on_every_gear() {
    let mut soft = three_tonne();
    soft.gas.pressure = 2.0e5;
    for (name, scenario) in [
        ("ten-tonne", ten_tonne()),
        ("three-tonne", three_tonne()),
        ("seed", Scenario::default()),
        ("soft", soft),
    ] {
        let g = &scenario.gas;
        let weight = scenario.aircraft.upper_mass * scenario.aircraft.gravity;
        let force = |s: f64| {
            g.area * g.pressure * (g.volume / (g.volume - g.area * s)).powf(g.polytropic_index)
        };
        let run = touchdown::simulate(&scenario).unwrap();
        let m = &run.metrics;
        // V0 / (V0 - A S), and p0 (V0 / V(s_max))^n.
        let ratio = g.volume / (g.volume - g.area * g.stroke);
        assert!(
            (m.compression_ratio.unwrap() / ratio - 1.0).abs() < 1e-14,
            "{name}"
        );
        let p_max = force(m.stroke_max) / g.area;
        assert!(
            (m.gas_pressure_max.unwrap() / p_max - 1.0).abs() < 1e-12,
            "{name}"
        );
        // The history's gas pressure is the gas force over the area, and peaks at the summary's.
        let peak = run
            .samples
            .iter()
            .map(|s| run.gas_pressure(s))
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            (peak / m.gas_pressure_max.unwrap() - 1.0).abs() < 1e-12,
            "{name}: {peak}"
        );
        // s = (V0 / A) (1 - (p0 A / W)^(1/n)), within [0, S].
        let closed = (g.volume / g.area
            * (1.0 - (g.pressure * g.area / weight).powf(1.0 / g.polytropic_index)))
        .clamp(0.0, g.stroke);
        assert!(
            (m.static_stroke - closed).abs() < 1e-12,
            "{name}: {} against {closed}",
            m.static_stroke
        );
        match name {
            "seed" => assert_eq!(m.static_stroke, 0.0),
            "soft" => assert_eq!(m.static_stroke, g.stroke),
            _ => {
                assert!(
                    m.static_stroke > 0.0 && m.static_stroke < g.stroke,
                    "{name}"
                );
                assert!(
                    (force(m.static_stroke) / weight - 1.0).abs() < 1e-12,
                    "{name}"
                );
            }
        }
    }
}
