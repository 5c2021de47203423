//! Known answers and invariants of the hybrid dynamics beyond the reference table.

use crate::common::*;
use proptest::prelude::*;
use touchdown_control::{Constant, Off};
use touchdown_core::{Damper, Tyre};
use touchdown_dynamics::{EventKind, Gear, Metrics, Mode, Settings, SolveError, simulate};
use touchdown_gas::Polytropic;
use touchdown_lift::ConstantLift;
use touchdown_rheology::Newtonian;
use touchdown_tyre::LinearTyre;
use touchdown_valve::MrValve;

/// A valve without any force: all hydraulic damping removed.
struct NoDamping;

impl Damper for NoDamping {
    fn force(&self, _rate: f64, _yield_stress: f64) -> f64 {
        0.0
    }
    fn breakaway_force(&self, _yield_stress: f64) -> f64 {
        0.0
    }
}

fn newtonian_valve(viscosity: f64) -> MrValve<Newtonian> {
    seed_valve(Newtonian::new(viscosity).unwrap())
}

fn constant_lift(ratio: f64) -> ConstantLift {
    ConstantLift::new(aircraft().total_weight(), ratio).unwrap()
}

/// A strut whose preload no landing can overcome is rigid: the gear is one mass M on the
/// tyre, `M ẍ + c ẋ + k x = W`, a damped oscillator, until the tyre unloads.
#[test]
fn rigid_strut_on_linear_tyre_is_a_damped_oscillator() {
    let (k, c) = (5.0e5, 500.0);
    let rigid = Polytropic::new(0.0182, 1.0e9, 0.010, 1.1, 0.30).unwrap();
    let tyre = LinearTyre::new(k, c, true).unwrap();
    let gear = Gear::new(aircraft(), rigid, mr_valve(), tyre, constant_lift(0.0), Off);
    let tight = Settings {
        rtol: 1e-10,
        atol: 1e-11,
        ..Settings::new(1.0)
    };
    let run = simulate(&gear, &tight).unwrap();
    let m = aircraft().total_mass();
    let w = aircraft().total_weight();
    let omega = (k / m).sqrt();
    let zeta = c / (2.0 * (k * m).sqrt());
    let omega_d = omega * (1.0 - zeta * zeta).sqrt();
    let x_eq = w / k;
    let b = (*SINK_SPEED - zeta * omega * x_eq) / omega_d;
    let exact = |t: f64| {
        x_eq + (-zeta * omega * t).exp() * (-x_eq * (omega_d * t).cos() + b * (omega_d * t).sin())
    };
    let lift_off = run
        .events
        .iter()
        .find(|e| e.kind == EventKind::LiftOff)
        .map_or(1.0, |e| e.time);
    let mut checked = 0;
    for s in run.samples.iter().filter(|s| s.time <= lift_off) {
        assert!(
            (s.lower_displacement - exact(s.time)).abs() <= 1e-8,
            "t = {}",
            s.time
        );
        assert!((s.upper_displacement - s.lower_displacement).abs() <= 1e-12);
        assert_eq!(s.mode, Mode::LockedTop);
        checked += 1;
    }
    assert!(checked > 100, "{checked}");
    assert!(run.metrics.efficiency.is_none());
    assert!(run.metrics.stroke_max.abs() <= 1e-12);
}

/// No valve force, no tyre damping, constant lift: the only losses are the plastic impacts,
/// and the account closes to 1e-8.
#[test]
fn undamped_energy_account_closes() {
    let tyre = LinearTyre::new(5.0e5, 0.0, false).unwrap();
    let gear = Gear::new(aircraft(), gas(), NoDamping, tyre, constant_lift(0.6), Off);
    let tight = Settings {
        rtol: 1e-10,
        atol: 1e-11,
        ..Settings::new(2.0)
    };
    let run = simulate(&gear, &tight).unwrap();
    let e = run.energy;
    assert!(run.metrics.energy_residual_max < 1e-8, "{:?}", run.metrics);
    assert!(e.valve_dissipation.abs() < 1e-9 * e.initial_kinetic);
    assert!(e.tyre_dissipation.abs() < 1e-8 * e.initial_kinetic, "{e:?}");
    // An impact is booked only where the strut met a stop.
    assert_eq!(e.impact_loss > 0.0, stop_impacts(&run) > 0, "{e:?}");
}

/// The impacts at a stop (top-out or bottoming) of a landing.
fn stop_impacts(run: &touchdown_dynamics::Simulation) -> usize {
    run.events
        .iter()
        .filter(|e| {
            matches!(
                e.kind,
                touchdown_dynamics::EventKind::TopOut | touchdown_dynamics::EventKind::Bottoming
            )
        })
        .count()
}

#[test]
fn reference_cases_keep_their_energy_account() {
    for tau in [0.0, 25.0e3, 50.0e3] {
        let run = simulate(&mr_gear(tau), &Settings::new(1.0)).unwrap();
        assert!(
            run.metrics.energy_residual_max < 1e-6,
            "{tau}: {:?}",
            run.metrics
        );
        let e = run.energy;
        assert!(e.valve_dissipation > 0.0 && e.tyre_dissipation > 0.0);
        assert_eq!(e.impact_loss > 0.0, stop_impacts(&run) > 0, "{tau}: {e:?}");
    }
    let run = simulate(&gear(orifice(), Off), &Settings::new(1.0)).unwrap();
    assert!(run.metrics.energy_residual_max < 1e-6);
}

/// Halving the tolerance moves each metric by no more than a small multiple of it.
#[test]
fn metrics_converge_with_tolerance() {
    let at = |rtol: f64| {
        let settings = Settings {
            rtol,
            atol: rtol * 0.1,
            ..Settings::new(1.0)
        };
        simulate(&mr_gear(25.0e3), &settings).unwrap().metrics
    };
    let (coarse, fine, finest) = (at(1e-6), at(5e-7), at(1e-10));
    let pairs = [
        (coarse.stroke_max, fine.stroke_max, finest.stroke_max),
        (
            coarse.time_of_stroke_max,
            fine.time_of_stroke_max,
            finest.time_of_stroke_max,
        ),
        (
            coarse.strut_force_max,
            fine.strut_force_max,
            finest.strut_force_max,
        ),
        (
            coarse.tyre_force_max,
            fine.tyre_force_max,
            finest.tyre_force_max,
        ),
        (
            coarse.upper_displacement_max,
            fine.upper_displacement_max,
            finest.upper_displacement_max,
        ),
        (
            coarse.upper_velocity_min,
            fine.upper_velocity_min,
            finest.upper_velocity_min,
        ),
        (
            coarse.efficiency.unwrap(),
            fine.efficiency.unwrap(),
            finest.efficiency.unwrap(),
        ),
    ];
    for (i, (c, f, x)) in pairs.into_iter().enumerate() {
        let (err_c, err_f) = ((c - x).abs() / x.abs(), (f - x).abs() / x.abs());
        assert!(err_c <= 100.0 * 1e-6, "metric {i}: {err_c}");
        assert!(err_f <= 100.0 * 5e-7, "metric {i}: {err_f}");
    }
}

/// With a lift below the weight and no yield stress, the gear comes to rest where the gas
/// carries W_u - L and the tyre W_u + W_l - L.
#[test]
fn settles_at_static_equilibrium() {
    let soft = Polytropic::new(0.0182, 3.0e5, 0.010, 1.1, 0.30).unwrap();
    let ratio = 0.3;
    let gear = Gear::new(
        aircraft(),
        soft,
        newtonian_valve(5.0),
        tyre(),
        constant_lift(ratio),
        Off,
    );
    let run = simulate(&gear, &Settings::new(20.0)).unwrap();
    let last = run.samples.last().unwrap();
    let a = aircraft();
    let lift = ratio * a.total_weight();
    let w_u = a.upper_mass() * a.gravity();
    assert!((last.time - 20.0).abs() < 1e-9);
    assert!(
        (last.gas_force - (w_u - lift)).abs() <= 1e-6 * w_u,
        "{last:?}"
    );
    assert!(
        (last.tyre_force - (a.total_weight() - lift)).abs() <= 1e-6 * w_u,
        "{last:?}"
    );
    assert!(last.upper_velocity.abs() < 1e-7 && last.stroke_rate.abs() < 1e-7);
    assert!(run.metrics.energy_residual_max < 1e-6);
}

/// A Bingham strut at rest sticks: it ends stuck inside the stroke with the band holding.
#[test]
fn yield_stress_strut_ends_stuck_or_on_a_stop() {
    let gear = Gear::new(
        aircraft(),
        gas(),
        mr_valve(),
        tyre(),
        constant_lift(0.3),
        Constant::new(25.0e3).unwrap(),
    );
    let run = simulate(&gear, &Settings::new(5.0)).unwrap();
    let last = run.samples.last().unwrap();
    assert!(
        matches!(last.mode, Mode::Stuck | Mode::LockedTop),
        "{:?}",
        last.mode
    );
    let band = mr_valve().breakaway_force(25.0e3);
    if last.mode == Mode::Stuck {
        assert!((last.strut_force - last.gas_force).abs() <= band * (1.0 + 1e-9));
    }
    assert!(run.events.iter().any(|e| e.kind == EventKind::Stick));
}

#[test]
fn pathological_inputs_end_with_a_result_or_a_typed_error() {
    let settings = Settings::new(1.0);
    // A tyre a thousand times too stiff.
    let hard = LinearTyre::new(5.0e10, 500.0, false).unwrap();
    let g = Gear::new(
        aircraft(),
        gas(),
        mr_valve(),
        hard,
        seed_lift(),
        Constant::new(25.0e3).unwrap(),
    );
    match simulate(&g, &settings) {
        Ok(run) => assert!(run.metrics.tyre_force_max.is_finite()),
        Err(e) => assert!(matches!(
            e,
            SolveError::TooManySteps { .. } | SolveError::StepSizeTooSmall { .. }
        )),
    }
    // No damping anywhere.
    let bare = LinearTyre::new(5.0e5, 0.0, false).unwrap();
    let g = Gear::new(aircraft(), gas(), NoDamping, bare, seed_lift(), Off);
    let run = simulate(&g, &settings).unwrap();
    assert!(run.metrics.energy_residual_max < 1e-6);
    // A sink speed that bottoms the strut: it hits the stop and the impact is booked.
    let fast = touchdown_dynamics::Aircraft::new(*UPPER_MASS, *LOWER_MASS, 6.0, *GRAVITY).unwrap();
    let g = Gear::new(fast, gas(), mr_valve(), tyre(), seed_lift(), Off);
    let run = simulate(&g, &settings).unwrap();
    assert!(run.events.iter().any(|e| e.kind == EventKind::Bottoming));
    // Located to the event tolerance, then set exactly by the impact.
    assert!(
        (run.metrics.stroke_max - 0.30).abs() < 1e-9,
        "{}",
        run.metrics.stroke_max
    );
    assert!(run.energy.impact_loss > 0.0 && run.metrics.energy_residual_max < 1e-6);
    // A yield stress that locks the strut for the whole landing.
    let run = simulate(&mr_gear(2.0e6), &settings).unwrap();
    assert!(run.metrics.stroke_max.abs() < 1e-12);
    assert!(run.metrics.efficiency.is_none());
    assert!(run.events.iter().all(|e| e.kind != EventKind::Breakout));
    // Bounds are honoured: a step budget too small is a typed error, not a hang.
    let tight = Settings {
        max_steps: 10,
        ..Settings::new(1.0)
    };
    assert!(matches!(
        simulate(&mr_gear(25.0e3), &tight),
        Err(SolveError::TooManySteps { steps: 10, .. })
    ));
    let bad = Settings {
        rtol: f64::NAN,
        ..Settings::new(1.0)
    };
    assert!(matches!(
        simulate(&mr_gear(25.0e3), &bad),
        Err(SolveError::InvalidSetting { name: "rtol", .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Sink speed 0.5-6 m/s, sprung mass 300-8000 kg, unsprung 5-300 kg, yield stress 0-60 kPa,
    /// tyre 1e5-5e6 N/m and 0-5000 N·s/m, constant lift 0-1.1 W: every metric at rtol 1e-6 is
    /// within 1e-3 of the same landing at rtol 1e-10 (random landings show at most a few
    /// hundred times rtol, where an event's time is ill-conditioned). Round-off ties, a missed
    /// switch or a stroke ended early show here as errors of 1e-2 to 1.
    #[test]
    fn metrics_agree_with_a_tight_tolerance(
        v0 in 0.5..6.0_f64, m_u in 300.0..8000.0_f64, m_l in 5.0..300.0_f64,
        tau in 0.0..6.0e4_f64, k in 1.0e5..5.0e6_f64, c in 0.0..5000.0_f64,
        ratio in 0.0..1.1_f64,
    ) {
        let a = touchdown_dynamics::Aircraft::new(m_u, m_l, v0, *GRAVITY).unwrap();
        let lift = ConstantLift::new(a.total_weight(), ratio).unwrap();
        let tyre = LinearTyre::new(k, c, false).unwrap();
        let g = Gear::new(a, gas(), mr_valve(), tyre, lift, Constant::new(tau).unwrap());
        let run = |rtol: f64, atol: f64| {
            simulate(&g, &Settings { rtol, atol, ..Settings::new(1.0) }).unwrap().metrics
        };
        let (loose, tight) = (run(1e-6, 1e-9), run(1e-10, 1e-12));
        prop_assert_eq!(loose.efficiency.is_some(), tight.efficiency.is_some());
        let values = loose.reference_values().into_iter().zip(tight.reference_values());
        for (name, (a, b)) in Metrics::REFERENCE_KEYS.into_iter().zip(values) {
            let both_none = a.is_nan() && b.is_nan(); // efficiency, the strut never stroking
            prop_assert!(both_none || (a - b).abs() <= 1e-3 * b.abs() + 1e-9, "{}: {} vs {}", name, a, b);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Sink speed 0.5-5 m/s, sprung mass 300-3000 kg, unsprung 5-150 kg, yield stress
    /// 0-60 kPa, constant lift 0-1.1 W: no NaN, stroke within [0, S_tot], contact state
    /// consistent with the tyre, energy account closed to 1e-6.
    #[test]
    fn landings_over_physical_ranges(
        v0 in 0.5..5.0_f64, m_u in 300.0..3000.0_f64, m_l in 5.0..150.0_f64,
        tau in 0.0..6.0e4_f64, ratio in 0.0..1.1_f64,
    ) {
        let a = touchdown_dynamics::Aircraft::new(m_u, m_l, v0, *GRAVITY).unwrap();
        let lift = ConstantLift::new(a.total_weight(), ratio).unwrap();
        let valve = mr_valve();
        let g = Gear::new(a, gas(), valve, tyre(), lift, Constant::new(tau).unwrap());
        let settings = Settings { rtol: 1e-8, atol: 1e-9, ..Settings::new(1.0) };
        let run = simulate(&g, &settings).unwrap();
        let t = tyre();
        for s in &run.samples {
            prop_assert!(s.stroke.is_finite() && s.strut_force.is_finite() && s.tyre_force.is_finite());
            prop_assert!(s.stroke >= -1e-9 && s.stroke <= 0.30 + 1e-9, "stroke {}", s.stroke);
            let margin = t.contact_margin(s.lower_displacement, s.lower_velocity);
            if s.on_ground { prop_assert!(margin >= -1e-6); } else { prop_assert!(margin <= 1e-6); }
        }
        prop_assert!(run.metrics.energy_residual_max < 1e-6, "{:?}", run.metrics);
    }
}

/// Regression: a top-out impact that reverses the wheel's velocity unloads the tyre at the
/// impact itself, and the contact state must follow (it used to stay "on the ground").
#[test]
fn impact_that_unloads_the_tyre_switches_contact() {
    let a = touchdown_dynamics::Aircraft::new(2856.95, 125.36, 3.829, *GRAVITY).unwrap();
    let lift = ConstantLift::new(a.total_weight(), 1.0806).unwrap();
    let g = Gear::new(
        a,
        gas(),
        mr_valve(),
        tyre(),
        lift,
        Constant::new(22088.0).unwrap(),
    );
    let run = simulate(
        &g,
        &Settings {
            rtol: 1e-8,
            atol: 1e-9,
            ..Settings::new(1.0)
        },
    )
    .unwrap();
    let top_out = run
        .events
        .iter()
        .position(|e| e.kind == EventKind::TopOut)
        .unwrap();
    assert_eq!(run.events[top_out + 1].kind, EventKind::LiftOff);
    assert!((run.events[top_out + 1].time - run.events[top_out].time).abs() < 1e-15);
    let t = tyre();
    for s in &run.samples {
        let margin = t.contact_margin(s.lower_displacement, s.lower_velocity);
        assert!(!s.on_ground || margin >= -1e-6, "t = {}", s.time);
    }
}

/// A batch gives each scenario's own result, in order, bit for bit the serial one, and keeps
/// a bad scenario's error in its place.
#[test]
fn a_batch_is_the_serial_runs_in_order() {
    let mut scenarios: Vec<touchdown::Scenario> = (0..12)
        .map(|i| {
            let mut s = touchdown::Scenario::default();
            s.aircraft.sink_speed = 1.0 + 0.4 * f64::from(i);
            s.simulation.output_interval = 0.01;
            s
        })
        .collect();
    scenarios[5].aircraft.upper_mass = -1.0;
    let batch = touchdown::simulate_batch(&scenarios, |r| r.map(|s| s.metrics));
    assert_eq!(batch.len(), scenarios.len());
    for (i, (scenario, got)) in scenarios.iter().zip(&batch).enumerate() {
        let want = touchdown::simulate(scenario).map(|s| s.metrics);
        assert_eq!(got, &want, "scenario {i}");
    }
    assert!(batch[5].is_err());
}

/// Regression: a located lift-off is the redone step's end, off the located zero by the local
/// error; at rtol 1e-6 that exceeded the contact slack and the driver switched straight back
/// (lift-off, contact, lift-off within 2 ns). A contact switch never follows its own reverse
/// within a microsecond, at any tolerance, over a range of sink speeds.
#[test]
fn a_located_lift_off_does_not_switch_back() {
    for rtol in [1e-5, 1e-6, 1e-7] {
        for sink in [1.5, 2.5, 3.2, 4.0] {
            let mut scenario = touchdown::Scenario::default();
            scenario.aircraft.sink_speed = sink;
            scenario.simulation.rtol = rtol;
            let run = touchdown::simulate(&scenario).unwrap();
            let contacts: Vec<_> = run
                .events
                .iter()
                .filter(|e| matches!(e.kind, EventKind::LiftOff | EventKind::Contact))
                .collect();
            for pair in contacts.windows(2) {
                assert!(
                    pair[1].time - pair[0].time > 1e-6,
                    "rtol {rtol}, sink {sink}: {:?} then {:?}",
                    pair[0],
                    pair[1]
                );
            }
        }
    }
}

/// The default scenario with another aircraft (upper and lower mass [kg], sink speed [m/s]),
/// constant yield stress [Pa] and tyre (stiffness [N/m], damping [N·s/m]).
fn landing(aircraft: (f64, f64, f64), yield_stress: f64, tyre: (f64, f64)) -> touchdown::Scenario {
    let mut s = touchdown::Scenario::default();
    (
        s.aircraft.upper_mass,
        s.aircraft.lower_mass,
        s.aircraft.sink_speed,
    ) = aircraft;
    s.control = touchdown::scenario::ControlSpec::constant(yield_stress);
    s.tyre = touchdown::scenario::TyreSpec::Linear {
        stiffness: tyre.0,
        damping: tyre.1,
        tension: false,
    };
    s
}

/// A strut that bottoms twice reaches its max stroke, the stroke limit, first at the first
/// bottoming. At the stop `(x_l + S) - x_l` misses `S` by an ulp either way, which once let the
/// second bottoming take the time (these landings are ones where it did).
#[test]
fn a_second_bottoming_does_not_take_the_time_of_max_stroke() {
    // (upper mass [kg], lower mass [kg], sink speed [m/s], yield stress [Pa], k_t [N/m],
    // c_t [N·s/m]).
    let landings = [
        (5031.63, 132.898, 4.41082, 11644.8, 432747.0, 1431.84),
        (2394.02, 188.807, 4.28314, 7902.34, 121788.0, 257.526),
        (1121.98, 97.1712, 6.43044, 2905.76, 449255.0, 2170.77),
    ];
    for (m_u, m_l, v0, tau, k, c) in landings {
        let mut s = landing((m_u, m_l, v0), tau, (k, c));
        s.simulation.rtol = 1e-5;
        let run = touchdown::simulate(&s).unwrap();
        let bottomings: Vec<f64> = run
            .events
            .iter()
            .filter(|e| e.kind == EventKind::Bottoming)
            .map(|e| e.time)
            .collect();
        assert!(bottomings.len() >= 2, "{m_u} kg: {bottomings:?}");
        let (stroke, time) = (run.metrics.stroke_max, run.metrics.time_of_stroke_max);
        assert_eq!(
            stroke.to_bits(),
            s.gas.stroke.to_bits(),
            "{m_u} kg: {stroke}"
        );
        assert_eq!(time.to_bits(), bottomings[0].to_bits(), "{m_u} kg: {time}");
    }
}

/// A strut that sticks at its max stroke and later slips into extension reaches the max at the
/// stick. While stuck, the stroke drifts by round-off (here up by 2e-16 over 0.25 s at rtol
/// 1e-11); that drift once passed for a new max just after the slip.
#[test]
fn round_off_drift_while_stuck_does_not_move_the_time_of_max_stroke() {
    let mut s = landing((4066.96, 58.632, 1.79627), 56925.7, (348797.0, 3326.47));
    s.simulation.rtol = 1e-11;
    s.simulation.atol = 1e-13;
    assert_max_stroke_at_the_stick(&touchdown::simulate(&s).unwrap());
}

/// `run` sticks, slips into extension, and reaches its max stroke at the first stick.
fn assert_max_stroke_at_the_stick(run: &touchdown::Simulation) {
    let extension = EventKind::Slip(touchdown_dynamics::Direction::Extension);
    assert!(
        run.events.iter().any(|e| e.kind == extension),
        "{:?}",
        run.events
    );
    assert_max_stroke_at_the_first_stick(run);
}

/// `run` sticks and reaches its max stroke at the first stick.
fn assert_max_stroke_at_the_first_stick(run: &touchdown::Simulation) {
    let stick = run.events.iter().find(|e| e.kind == EventKind::Stick);
    let stick = stick.unwrap_or_else(|| panic!("no stick: {:?}", run.events));
    let time = run.metrics.time_of_stroke_max;
    assert_eq!(
        time.to_bits(),
        stick.time.to_bits(),
        "{time} vs {}",
        stick.time
    );
}

/// A wheel that hops on a stiff tyre lifts off and touches down again within one step. The
/// guard of contact starts the airborne phase about `atol` below zero (the switch point comes
/// from the redone step, not the dense output), and the touch-down 0.8 ms later was once
/// missed: the wheel flew on 1.7 mm inside the ground. At rtol 1e-5 the events are those of
/// rtol 1e-10, to within 1e-5 s.
#[test]
fn a_touch_down_right_after_a_lift_off_is_located() {
    let mut s = landing((5066.65, 144.046, 1.20282), 8958.78, (6.94188e6, 1217.94));
    s.simulation.rtol = 1e-5;
    let loose = touchdown::simulate(&s).unwrap();
    s.simulation.rtol = 1e-10;
    s.simulation.atol = 1e-12;
    let tight = touchdown::simulate(&s).unwrap();
    let kinds = |r: &touchdown::Simulation| r.events.iter().map(|e| e.kind).collect::<Vec<_>>();
    assert_eq!(kinds(&loose), kinds(&tight));
    for (a, b) in loose.events.iter().zip(&tight.events) {
        assert!(
            (a.time - b.time).abs() < 1e-5,
            "{:?}: {} vs {}",
            a.kind,
            a.time,
            b.time
        );
    }
}

/// A strut that sticks at its max stroke and slips into extension reaches the max at the stick.
/// Just after the slip, the stroke of the first step may lie above the plateau by the local
/// error (here about 1e-9 m at rtol 1e-6); extending, the stroke falls, and such a point once
/// took the time of max stroke.
#[test]
fn a_slip_into_extension_does_not_take_the_time_of_max_stroke() {
    let s =
        touchdown::Scenario::from_toml(include_str!("fixtures/slip-into-extension.toml")).unwrap();
    assert_max_stroke_at_the_stick(&touchdown::simulate(&s).unwrap());
}

/// A heavily damped strut strokes so slowly after breakout that its stroke rate lies within the
/// dense output's error of zero. A zero of the rate that the strut compresses on through is not
/// the end of the first stroke: that once ended at breakout, with an efficiency of 2e-7.
#[test]
fn a_rate_that_touches_zero_does_not_end_the_first_stroke() {
    let s =
        touchdown::Scenario::from_toml(include_str!("fixtures/rate-touches-zero.toml")).unwrap();
    let run = touchdown::simulate(&s).unwrap();
    let reversal = run
        .events
        .iter()
        .find(|e| e.kind == EventKind::Reversal(touchdown_dynamics::Direction::Extension))
        .unwrap_or_else(|| panic!("no reversal: {:?}", run.events));
    assert_eq!(run.metrics.first_stroke_end, Some(reversal.time));
    let efficiency = run.metrics.efficiency.unwrap();
    assert!((0.5..1.0).contains(&efficiency), "{efficiency}");
}

/// A strut that slows to a stick at a small deceleration reaches its max stroke at the stick.
/// The stroke rises through the compression, but on so flat an approach the local error could
/// put an earlier point above the stick's, which once left the time 19 µs early at rtol 1e-7.
#[test]
fn a_flat_approach_to_a_stick_keeps_the_time_of_max_stroke_at_the_stick() {
    let s = touchdown::Scenario::from_toml(include_str!("fixtures/flat-approach-to-a-stick.toml"))
        .unwrap();
    assert_max_stroke_at_the_first_stick(&touchdown::simulate(&s).unwrap());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// Over sink speeds 0.5-5 m/s, sprung masses 300-4000 kg, unsprung 5-150 kg, yield
    /// stresses 0-50 kPa and tyres 1e5-2e6 N/m (many of these bottom, many top out): the
    /// landing's peak strut force is at least every strut force of the history and the
    /// first-stroke peak; the stop flags follow the impacts; the impacts' energy losses add up
    /// to the energy account's impact loss, to 1e-12 of the touch-down energy.
    #[test]
    fn the_landings_peak_load_and_impacts_account_for_everything(
        v0 in 0.5..5.0_f64, m_u in 300.0..4000.0_f64, m_l in 5.0..150.0_f64,
        tau in 0.0..5.0e4_f64, k_t in 1.0e5..2.0e6_f64,
    ) {
        let run = touchdown::simulate(&landing((m_u, m_l, v0), tau, (k_t, 500.0))).unwrap();
        let m = run.metrics;
        let history_max = run.samples.iter().map(|s| s.strut_force).fold(f64::MIN, f64::max);
        prop_assert!(m.strut_force_peak >= history_max, "{} < {history_max}", m.strut_force_peak);
        prop_assert!(m.strut_force_peak >= m.strut_force_max);
        let stops = |stop| run.impacts.iter().any(|i| i.stop == stop);
        prop_assert_eq!(m.bottomed, stops(touchdown_dynamics::Stop::Bottom));
        prop_assert_eq!(m.topped_out, stops(touchdown_dynamics::Stop::Top));
        prop_assert_eq!(m.bottomed, run.warnings().iter().any(|w| w.kind == touchdown_dynamics::WarningKind::Bottomed));
        let lost: f64 = run.impacts.iter().map(|i| i.energy_lost).sum();
        let scale = run.energy.initial_kinetic;
        prop_assert!((lost - run.energy.impact_loss).abs() <= 1e-12 * scale,
            "impacts {lost} J, account {} J", run.energy.impact_loss);
        for i in &run.impacts {
            let reduced = m_u * m_l / (m_u + m_l);
            prop_assert!((i.impulse - reduced * i.relative_velocity.abs()).abs() <= 1e-12 * i.impulse.max(1.0));
        }
    }
}

/// A heavy aircraft on the reference strut bottoms: the landing's peak strut force is the load
/// on the stop, far above the first stroke's metered peak, and the result says so.
#[test]
fn a_bottoming_landing_reports_the_load_on_the_stop() {
    let mut s = touchdown::Scenario::default();
    s.aircraft.upper_mass = 2500.0;
    let run = touchdown::simulate(&s).unwrap();
    let m = run.metrics;
    assert!(m.bottomed);
    assert!(m.strut_force_peak > 2.0 * m.strut_force_max, "{m:?}");
    let bottom = run
        .impacts
        .iter()
        .find(|i| i.stop == touchdown_dynamics::Stop::Bottom)
        .unwrap();
    assert!(bottom.relative_velocity > 0.0 && bottom.impulse > 0.0);
    let kinds: Vec<_> = run.warnings().iter().map(|w| w.kind).collect();
    assert!(kinds.contains(&touchdown_dynamics::WarningKind::Bottomed));
    assert!(kinds.contains(&touchdown_dynamics::WarningKind::EfficiencyOnStop));
}

/// The reference landings do not bottom.
#[test]
fn the_reference_landings_do_not_bottom() {
    for tau in [0.0, 25.0e3, 50.0e3] {
        let run = simulate(&mr_gear(tau), &Settings::new(1.0)).unwrap();
        assert!(!run.metrics.bottomed, "{tau}");
    }
}

/// A strut creeping to rest (fixture's header): the landing ends, at rest in the top stop, in
/// a few tens of thousands of steps, with the energy account closed. Before the strut was put
/// at rest once its rate fell below its resolution, the steps shrank with the rate and the
/// landing gave up after 500 000.
#[test]
fn a_strut_creeping_to_its_stick_band_comes_to_rest() {
    let mut s =
        touchdown::Scenario::from_toml(include_str!("fixtures/creeping-into-the-top-stop.toml"))
            .unwrap();
    // The first solve (a strut creeping at its rate's resolution is flagged at every
    // tolerance; its re-decision is bounded by `a_creep_the_re_decision_cannot_settle_...`).
    s.simulation.redecide_rtol = s.simulation.rtol;
    let run = touchdown::simulate(&s).unwrap();
    let last = run.events.last().unwrap();
    assert_eq!(last.kind, EventKind::Stick, "{:?}", run.events);
    assert!(last.stroke < 0.0, "in the elastic top stop: {last:?}");
    assert!(run.steps < 100_000, "{} steps", run.steps);
    assert!(run.metrics.energy_residual_max < 1e-6, "{:?}", run.energy);
    // Stuck to the end.
    assert!(run.samples.last().unwrap().mode == Mode::Stuck);
}

/// A strut hovering at its stick band's edge at a rate it never resolves (the fixtures'
/// headers) is at rest: each landing ends in a few thousand steps, where each once gave up
/// after 500 000.
#[test]
fn a_strut_at_its_band_edge_at_an_unresolved_rate_comes_to_rest() {
    for text in [
        include_str!("fixtures/creeping-at-the-band-edge.toml"),
        include_str!("fixtures/zeros-at-the-band-edge.toml"),
    ] {
        let mut s = touchdown::Scenario::from_toml(text).unwrap();
        s.simulation.redecide_rtol = s.simulation.rtol;
        let run = touchdown::simulate(&s).unwrap();
        assert!(run.steps < 20_000, "{} steps", run.steps);
        assert!(run.metrics.energy_residual_max < 1e-6, "{:?}", run.energy);
    }
}

/// A strut creeping at its rate's resolution creeps at every tolerance, and each tighter solve
/// needs far more steps. Its re-decision stops at the budget of 8 times the first solve's
/// steps: the first solve stands, flagged, and the landing costs at most 17 first solves.
#[test]
fn a_creep_the_re_decision_cannot_settle_costs_a_bounded_multiple() {
    for text in [
        include_str!("fixtures/creeping-into-the-top-stop.toml"),
        include_str!("fixtures/creeping-at-the-band-edge.toml"),
        include_str!("fixtures/zeros-at-the-band-edge.toml"),
    ] {
        let mut s = touchdown::Scenario::from_toml(text).unwrap();
        let redecided = touchdown::simulate(&s).unwrap();
        s.simulation.redecide_rtol = s.simulation.rtol;
        let first = touchdown::simulate(&s).unwrap();
        assert!(!first.metrics.branch_sensitive.is_empty());
        let work = |r: &touchdown::Simulation| r.steps + r.rejected_steps;
        assert!(
            work(&redecided) <= 17 * work(&first).max(10_000 / 8),
            "{} steps against {}",
            work(&redecided),
            work(&first)
        );
        if redecided.redecided_rtol.is_none() {
            assert_eq!(redecided.metrics, first.metrics);
        } else {
            assert!(redecided.metrics.energy_residual_max < 1e-6);
        }
    }
}

/// A strut that strokes into a stiff elastic stop has its first-stroke peak there. The rate
/// that locates the peak once left the stop's force out of the force a step ahead, and found a
/// zero while the force still rose: 0.19 % below the peak at rtol 1e-11, with a history row
/// above it.
#[test]
fn a_peak_inside_an_elastic_stop_is_located_with_the_stops_force() {
    let text = include_str!("fixtures/orifice-into-an-elastic-stop.toml");
    let s = touchdown::Scenario::from_toml(text).unwrap();
    let run = touchdown::simulate(&s).unwrap();
    assert!(run.events.iter().any(|e| e.kind == EventKind::Bottoming));
    let mut tight = s.clone();
    tight.simulation.rtol = 1e-11;
    tight.simulation.atol = 1e-13;
    let reference = touchdown::simulate(&tight).unwrap();
    let (got, want) = (
        run.metrics.strut_force_max,
        reference.metrics.strut_force_max,
    );
    assert!((got - want).abs() <= 1e-5 * want, "{got} vs {want}");
}
