//! The control laws and the actuator on the reference landing.

use crate::common::*;
use touchdown::Scenario;
use touchdown::scenario::ControlSpec;
use touchdown_control::{Actuated, Actuator, Constant};
use touchdown_core::FieldResponse;
use touchdown_dynamics::{Settings, Simulation, simulate};
use touchdown_rheology::FieldCurve;

fn with_control(text: &str) -> Scenario {
    let (control, actuator) = ControlSpec::from_inline(text).unwrap();
    Scenario::default().with_control(control, actuator)
}

fn run(text: &str) -> Simulation {
    touchdown::simulate(&with_control(text)).unwrap()
}

/// τ_max at the default saturation field, 250 kA/m on MRF-132DG.
fn tau_max() -> f64 {
    FieldCurve::mrf_132dg().yield_stress(250.0e3)
}

#[test]
fn constant_through_an_ideal_actuator_is_the_constant_case_exactly() {
    // Tight enough that the two integrations below differ by far less than the bound.
    let settings = Settings {
        rtol: 1e-8,
        ..Settings::new(1.0)
    };
    let plain = simulate(&mr_gear(25.0e3), &settings).unwrap();
    let actuator = Actuator::new(FieldCurve::mrf_132dg(), 250.0e3, 0.0, None, None).unwrap();
    let law = Actuated::new(Constant::new(25.0e3).unwrap(), actuator);
    let ideal = simulate(&gear(mr_valve(), law), &settings).unwrap();
    assert_eq!(plain.metrics, ideal.metrics);
    assert_eq!(plain.events, ideal.events);
    // Sampled without lag: the same landing, integrated with stops at every sample.
    let mut scenario = with_control(
        r#"model = "constant", yield_stress = 25e3, actuator = { sample_rate = 1000.0 }"#,
    );
    scenario.simulation.rtol = settings.rtol;
    let sampled = touchdown::simulate(&scenario).unwrap();
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(rel(sampled.metrics.stroke_max, plain.metrics.stroke_max) < 1e-8);
    assert!(
        rel(
            sampled.metrics.upper_velocity_min,
            plain.metrics.upper_velocity_min
        ) < 1e-8
    );
}

#[test]
fn field_lag_follows_its_closed_form_through_the_landing() {
    let t_c = 5.0e-3;
    let sim = run(
        r#"model = "constant", yield_stress = 30e3, actuator = { time_constant = 5e-3, sample_rate = 1000.0 }"#,
    );
    let curve = FieldCurve::mrf_132dg();
    let h_cmd = FieldResponse::field(&curve, 30.0e3).unwrap();
    let mut checked = 0;
    for s in sim.samples.iter().filter(|s| s.time <= 0.1) {
        let want = FieldResponse::yield_stress(&curve, h_cmd * (1.0 - (-s.time / t_c).exp()));
        assert!(
            (s.yield_stress - want).abs() <= 1e-9 * 30.0e3,
            "t = {}: {} vs {want}",
            s.time,
            s.yield_stress
        );
        checked += 1;
    }
    assert!(checked > 90);
}

#[test]
fn a_sampled_law_holds_its_command_between_samples() {
    let sim = run(
        r#"model = "skyhook", gain = 2e3, switching = "on-off", actuator = { sample_rate = 100.0 }"#,
    );
    let mut last: Option<(i64, f64)> = None;
    let mut changes = 0;
    // Samples at a sample instant may show the hold before or after it; the rest must not
    // change within an interval.
    for s in sim
        .samples
        .iter()
        .filter(|s| ((s.time * 100.0) - (s.time * 100.0).round()).abs() > 1e-9)
    {
        let k = (s.time * 100.0).floor() as i64;
        if let Some((k0, tau0)) = last {
            if k == k0 {
                assert_eq!(s.yield_stress.to_bits(), tau0.to_bits(), "t = {}", s.time);
            } else if s.yield_stress.to_bits() != tau0.to_bits() {
                changes += 1;
            }
        }
        last = Some((k, s.yield_stress));
    }
    assert!(changes >= 2, "the on-off law switched {changes} times");
    assert!(
        sim.samples
            .iter()
            .all(|s| s.yield_stress.to_bits() == 0 || (s.yield_stress - tau_max()).abs() < 0.01)
    );
}

#[test]
fn every_law_lands_within_its_limits() {
    let inactive = touchdown::simulate(&Scenario::default().inactive()).unwrap();
    let laws = [
        r#"model = "skyhook", gain = 2e3"#,
        r#"model = "skyhook", gain = 2e3, switching = "on-off""#,
        r#"model = "groundhook", gain = 2e3"#,
        r#"model = "hybrid", gain = 2e3, alpha = 0.5"#,
        r#"model = "hybrid", gain = 2e3, alpha = 0.5, switching = "on-off""#,
        r#"model = "force-target""#,
        r#"model = "force-target", stroke_margin = 0.02, actuator = { time_constant = 5e-3, sample_rate = 1000.0 }"#,
        r#"model = "constant", yield_stress = 25e3, actuator = { fail_time = 0.1 }"#,
        r#"model = "constant", yield_stress = 60e3, actuator = { max_current = 2.0, coil_turns = 300, coil_length = 0.0024 }"#,
    ];
    for law in laws {
        let sim = run(law);
        assert!(
            sim.metrics.energy_residual_max < 1e-6,
            "{law}: {:?}",
            sim.metrics
        );
        for s in &sim.samples {
            assert!(
                (0.0..=tau_max()).contains(&s.yield_stress),
                "{law}: {} at {}",
                s.yield_stress,
                s.time
            );
        }
        assert!(
            sim.metrics.stroke_max > 0.1 && sim.metrics.stroke_max <= 0.3,
            "{law}"
        );
    }
    // What each is for: skyhook on-off damps the rebound, force targeting flattens the stroke.
    let sky = run(r#"model = "skyhook", gain = 2e3, switching = "on-off""#);
    assert!(-sky.metrics.upper_velocity_min < -inactive.metrics.upper_velocity_min);
    let target = run(r#"model = "force-target""#);
    assert!(target.metrics.efficiency.unwrap() > inactive.metrics.efficiency.unwrap());
    // The fail-safe: no field after 0.1 s.
    let failed = run(r#"model = "constant", yield_stress = 25e3, actuator = { fail_time = 0.1 }"#);
    assert!(
        failed
            .samples
            .iter()
            .filter(|s| s.time >= 0.1)
            .all(|s| s.yield_stress.to_bits() == 0)
    );
    assert!(
        failed
            .samples
            .iter()
            .filter(|s| s.time < 0.1)
            .all(|s| s.yield_stress.to_bits() == 25.0e3_f64.to_bits())
    );
    // Current as the command: 2 A through 300 turns over 2.4 mm is 250 kA/m: saturation.
    let by_current = run(
        r#"model = "constant", yield_stress = 60e3, actuator = { max_current = 2.0, coil_turns = 300, coil_length = 0.0024 }"#,
    );
    assert!(
        by_current
            .samples
            .iter()
            .all(|s| (s.yield_stress - tau_max()).abs() < 0.01)
    );
}

#[test]
fn control_keys_are_checked() {
    let bad = |text: &str| match ControlSpec::from_inline(text) {
        Err(e) => e.to_string(),
        Ok((control, actuator)) => {
            touchdown::simulate(&Scenario::default().with_control(control, actuator))
                .unwrap_err()
                .to_string()
        }
    };
    let inline = |text: &str, message: &str| format!("--control: {message} in `{text}`");
    let text = r#"model = "skyhook""#;
    assert_eq!(bad(text), inline(text, "missing field `gain`"));
    let text = r#"model = "skyhook", gain = 2e3, alpha = 0.5"#;
    assert_eq!(
        bad(text),
        inline(
            text,
            "unknown field `alpha`, expected `gain` or `switching`"
        )
    );
    assert_eq!(
        bad(r#"model = "hybrid", gain = 2e3, alpha = 1.5"#),
        "invalid control.alpha: 1.5 is above the largest value 1"
    );
    assert_eq!(
        bad(r#"model = "constant", yield_stress = 1e4, actuator = { time_constant = 5e-3 }"#),
        "invalid actuator.time_constant: a field lag needs a sampled controller: give \
         actuator.sample_rate"
    );
    assert_eq!(
        bad(r#"model = "off", actuator = { sample_rate = 100.0 }"#),
        "invalid actuator: the field is off (control.model = \"off\"): an actuator has \
         nothing to drive; remove [actuator]"
    );
    assert_eq!(
        bad(r#"model = "constant", yield_stress = 1e4, actuator = { max_current = 2.0 }"#),
        "2 invalid values:\n  actuator.coil_turns: actuator.max_current needs the coil: give \
         coil_turns and coil_length\n  actuator.coil_length: actuator.max_current needs the \
         coil: give coil_turns and coil_length"
    );
    assert_eq!(
        bad(r#"model = "force-target", stroke_margin = 0.5"#),
        "invalid control.stroke_margin: 0.5 must be below gas.stroke = 0.3"
    );
}

/// Regression: a hook law breaks out with the field off (ṡ = 0), switches it on at the next
/// sample and sticks for a moment at almost no stroke. That stick, followed by a slip in
/// compression, must not end the first compression stroke (it ended it at 0.007 s).
#[test]
fn a_brief_stick_early_in_the_stroke_does_not_end_it() {
    let sim = run(r#"model = "skyhook", gain = 2e3, switching = "on-off""#);
    let kinds: Vec<_> = sim.events.iter().map(|e| e.kind.name()).collect();
    assert!(
        kinds.windows(2).any(|w| w == ["stick", "slip-compression"]),
        "{kinds:?}"
    );
    let end = sim.metrics.first_stroke_end.unwrap();
    assert!(end > 0.15, "first stroke ended at {end}");
    assert!(sim.metrics.strut_force_max > 20.0e3, "{:?}", sim.metrics);
}

/// Regression: when an event falls on a breakpoint (here the fail-safe time), the breakpoint
/// used to stay pending and the step size collapsed to zero there.
#[test]
fn an_event_on_a_breakpoint_does_not_stall_the_solve() {
    let mut scenario = with_control(
        r#"model = "constant", yield_stress = 59707.54, actuator = { fail_time = 0.12 }"#,
    );
    scenario.aircraft.sink_speed = 0.8880681394544923;
    scenario.aircraft.upper_mass = 2345.4852827828454;
    scenario.aircraft.lower_mass = 86.82769982373216;
    let sim = touchdown::simulate(&scenario).unwrap();
    assert!(
        sim.samples
            .iter()
            .filter(|s| s.time >= 0.12)
            .all(|s| s.yield_stress.to_bits() == 0)
    );
}

/// Regression: the force target switches to τ_max when the aircraft stops sinking; run
/// continuously it chattered there until the step bound (500 000 steps). It runs sampled.
#[test]
fn the_force_target_does_not_chatter_where_the_sink_stops() {
    let mut scenario = with_control(r#"model = "force-target", stroke_margin = 0.01"#);
    scenario.aircraft.sink_speed = 1.4435579767958233;
    scenario.aircraft.upper_mass = 2408.5890675614796;
    scenario.aircraft.lower_mass = 51.570941007124034;
    assert_eq!(scenario.control_sample_rate(), Some(1000.0));
    let sim = touchdown::simulate(&scenario).unwrap();
    assert!(sim.steps < 20_000, "{} steps", sim.steps);
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 24, ..Default::default() })]

    /// Every law (sampled at 200 Hz-5 kHz, with or without a lag, with a fail-safe time in
    /// 0-0.5 s) over sink speeds 0.3-6 m/s, sprung masses 300-5000 kg and unsprung 5-200 kg:
    /// the solve ends, the yield stress stays in [0, τ_max], the energy account closes to
    /// ten times the relative tolerance.
    #[test]
    fn laws_over_physical_ranges(
        law in 0usize..6, v0 in 0.3..6.0_f64, m_u in 300.0..5000.0_f64, m_l in 5.0..200.0_f64,
        rate in proptest::sample::select(vec![200.0, 1000.0, 5000.0]), lag in 0.0..0.01_f64,
        fail in 0.0..0.5_f64, gain in 100.0..3.0e4_f64,
    ) {
        let keys = match law {
            0 => format!(r#"model = "skyhook", gain = {gain}, actuator = {{ sample_rate = {rate}, time_constant = {lag} }}"#),
            1 => format!(r#"model = "groundhook", gain = {gain}, switching = "on-off", actuator = {{ sample_rate = {rate} }}"#),
            2 => format!(r#"model = "hybrid", gain = {gain}, alpha = 0.5, actuator = {{ fail_time = {fail} }}"#),
            3 => format!(r#"model = "force-target", actuator = {{ sample_rate = {rate}, time_constant = {lag} }}"#),
            4 => format!(r#"model = "constant", yield_stress = 3e4, actuator = {{ sample_rate = {rate}, time_constant = {lag}, fail_time = {fail} }}"#),
            _ => r#"model = "off""#.to_string(),
        };
        let mut scenario = with_control(&keys);
        scenario.aircraft.sink_speed = v0;
        scenario.aircraft.upper_mass = m_u;
        scenario.aircraft.lower_mass = m_l;
        let sim = touchdown::simulate(&scenario).unwrap();
        // The residual is integration error: it closes to the tolerance.
        let bound = 10.0 * scenario.simulation.rtol;
        proptest::prop_assert!(sim.metrics.energy_residual_max < bound, "{keys}: {:?}", sim.metrics);
        for s in &sim.samples {
            proptest::prop_assert!((0.0..=tau_max()).contains(&s.yield_stress), "{keys}: {}", s.yield_stress);
            proptest::prop_assert!(s.strut_force.is_finite() && s.stroke <= 0.3 + 1e-9);
        }
    }
}

/// Regression: an on-off law's yield stress jumps at sample instants, and the peak strut force
/// can come right after a jump. It was observed only at step ends, so the peak moved with the
/// step pattern (27897 N at rtol 1e-7, 27906 N at 1e-6; 27950 N located).
#[test]
fn a_peak_right_after_a_sampled_jump_is_seen_at_every_tolerance() {
    let peak = |rtol: f64| {
        let mut scenario =
            with_control(r#"model = "hybrid", gain = 2000.0, alpha = 0.5, switching = "on-off""#);
        scenario.simulation.rtol = rtol;
        touchdown::simulate(&scenario)
            .unwrap()
            .metrics
            .strut_force_max
    };
    let (loose, tight) = (peak(1e-5), peak(1e-9));
    assert!((loose - tight).abs() <= 1e-5 * tight, "{loose} vs {tight}");
}

/// A lagging, sampled actuator moves the yield stress along the flow: the strut force's rate
/// that locates its peak takes the applied yield stress at the point ahead. Held at the
/// point's own, the located peak was once 0.3 % low at rtol 1e-6.
#[test]
fn a_lagging_actuators_peak_strut_force_is_located() {
    let mut s =
        touchdown::Scenario::from_toml(include_str!("fixtures/lagging-actuator.toml")).unwrap();
    let loose = touchdown::simulate(&s).unwrap().metrics.strut_force_max;
    s.simulation.rtol = 1e-10;
    s.simulation.atol = 1e-12;
    let tight = touchdown::simulate(&s).unwrap().metrics.strut_force_max;
    assert!((loose - tight).abs() < 1e-5 * tight, "{loose} vs {tight}");
}
