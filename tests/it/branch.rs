//! Decisions taken within the integration's error: a slip whose load dips across its band's
//! edge inside one step is located, and a landing built on the boundary between sticking and
//! slipping on says which metrics hang on it.

use touchdown::Scenario;
use touchdown_dynamics::Metrics;

/// The default gear at 1.03 m/s with yield stress `tau` [Pa], at tolerance `rtol`.
fn landing(tau: f64, rtol: f64) -> Metrics {
    touchdown::simulate_metrics(stick_boundary_gear(tau, rtol))
        .unwrap()
        .metrics
}

/// The scenario of [`landing`].
fn stick_boundary_gear(tau: f64, rtol: f64) -> Scenario {
    let mut s = Scenario::default();
    s.aircraft.sink_speed = 1.030_303_030_303_030_3;
    s.control = touchdown::scenario::ControlSpec::Constant { yield_stress: tau };
    if rtol < 1e-6 {
        s.simulation.rtol = rtol;
        s.simulation.atol = 1e-13;
    }
    s
}

/// [`landing`] as the first solve decides it, with no re-decision: what the branch rules
/// flag.
fn first_solve(tau: f64, rtol: f64) -> Metrics {
    let mut s = stick_boundary_gear(tau, rtol);
    s.simulation.redecide_rtol = s.simulation.rtol;
    touchdown::simulate_metrics(s).unwrap().metrics
}

/// The gear of the scenario `text` at sprung mass, sink speed and tyre stiffness `point` (as
/// a study's axes give them), at tolerances `rtol`, `atol`, as its first solve decides it (no
/// re-decision: what the branch rules flag).
fn fixture_landing(text: &str, point: [&str; 3], rtol: &str, atol: &str) -> Metrics {
    redecided_fixture_landing(text, point, rtol, atol, rtol)
}

/// [`fixture_landing`] re-decided down to `floor`.
fn redecided_fixture_landing(
    text: &str,
    point: [&str; 3],
    rtol: &str,
    atol: &str,
    floor: &str,
) -> Metrics {
    let keys = [
        "aircraft.upper_mass",
        "aircraft.sink_speed",
        "tyre.stiffness",
    ];
    let overrides: Vec<touchdown::scenario::Override> = keys
        .iter()
        .zip(point)
        .map(|(k, v)| format!("{k}={v}"))
        .chain([
            format!("simulation.rtol={rtol}"),
            format!("simulation.atol={atol}"),
            format!("simulation.redecide_rtol={floor}"),
        ])
        .map(|o| o.parse().unwrap())
        .collect();
    touchdown::simulate_metrics(Scenario::from_toml_with(text, &overrides).unwrap())
        .unwrap()
        .metrics
}

/// The metric of `got` (by `summary.json`'s key, the energy residual aside) furthest from
/// `want`'s, relatively, and how far.
fn worst_deviation(got: &Metrics, want: &Metrics) -> (&'static str, f64) {
    let want_rows = touchdown::report::metric_rows(want);
    let mut worst = ("none", 0.0);
    for ((key, .., a), (.., b)) in touchdown::report::metric_rows(got)
        .into_iter()
        .zip(want_rows)
    {
        let (Some(a), Some(b)) = (a, b) else {
            assert_eq!(a.is_some(), b.is_some(), "{key}: {a:?} against {b:?}");
            continue;
        };
        let d = if b == 0.0 {
            a.abs()
        } else {
            (a / b - 1.0).abs()
        };
        if key != "energy_residual_max" && d > worst.1 {
            worst = (key, d);
        }
    }
    let ends = (got.first_stroke_end, want.first_stroke_end);
    if let (Some(a), Some(b)) = ends
        && (a / b - 1.0).abs() > worst.1
    {
        worst = ("first_stroke_end", (a / b - 1.0).abs());
    }
    worst
}

/// Stuck after its first stroke, the strut's load rises to its band's edge and, at the tight
/// tolerance, over it for a moment inside a step whose ends both lie inside the band: the
/// strut slips on and its first stroke ends later. The default tolerance finds that slip too.
#[test]
fn a_slip_inside_one_step_is_located_at_the_default_tolerance() {
    let tau = 43_181.818_181_818_18;
    let (loose, tight) = (landing(tau, 1e-6), landing(tau, 1e-11));
    let (a, b) = (
        loose.first_stroke_end.unwrap(),
        tight.first_stroke_end.unwrap(),
    );
    assert!(
        (a / b - 1.0).abs() < 1e-3,
        "first stroke ends {a} against {b}"
    );
    assert!(
        b > 0.08,
        "the tight landing slips on: its first stroke ends at {b}"
    );
}

/// Stuck after its first stroke at 1.15 m/s and 2.3 kPa, the strut bounces on its tyre and its
/// load swings over the band's edge for about a millisecond. At rtol 1e-5 a stuck step spans
/// 18 ms, the whole swing, and the load at its two ends and at the one before lies well
/// inside the band: only the load's rates at the step's ends show the swing. The slip is
/// found and the first stroke ends where the tight tolerance ends it.
#[test]
fn a_slip_narrower_than_a_step_is_located_from_the_loads_rates() {
    let run = |rtol: f64, atol: f64| {
        let mut s = Scenario::default();
        s.aircraft.sink_speed = 1.151_515_151_515_151_6;
        s.control = touchdown::scenario::ControlSpec::Constant {
            yield_stress: 2_272.727_272_727_272_5,
        };
        s.simulation.rtol = rtol;
        s.simulation.atol = atol;
        touchdown::simulate_metrics(s).unwrap().metrics
    };
    let (loose, tight) = (run(1e-5, 1e-9), run(1e-11, 1e-13));
    let (a, b) = (
        loose.first_stroke_end.unwrap(),
        tight.first_stroke_end.unwrap(),
    );
    assert!(
        b > 0.11,
        "the tight landing slips on: its first stroke ends at {b}"
    );
    assert!(
        (a / b - 1.0).abs() < 1e-3,
        "first stroke ends {a} against {b}"
    );
}

/// The yield stresses [Pa] either side of where `landing`'s first stroke ends 5 ms or more
/// apart, the strut staying stuck on the one side and slipping on at the other: 45 bisections
/// of 43-44 kPa.
fn stick_boundary(landing: impl Fn(f64) -> Metrics) -> (f64, f64) {
    let (mut lo, mut hi) = (43_000.0, 44_000.0);
    let ends = |tau: f64| landing(tau).first_stroke_end.unwrap();
    let (end_lo, end_hi) = (ends(lo), ends(hi));
    assert!(
        end_lo - end_hi > 0.005,
        "no boundary in the bracket: {end_lo}, {end_hi}"
    );
    for _ in 0..45 {
        let mid = 0.5 * (lo + hi);
        if (ends(mid) - end_lo).abs() < 0.005 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo, hi)
}

/// On the boundary between staying stuck and slipping on (found by bisection on the yield
/// stress), both neighbours are flagged, and the first stroke's end among their metrics; a
/// landing far from any boundary is not.
#[test]
fn a_landing_on_the_stick_boundary_is_branch_sensitive() {
    let (lo, hi) = stick_boundary(|tau| landing(tau, 1e-6));
    assert!(hi - lo < 1e-8 * hi);
    for tau in [lo, hi] {
        let m = landing(tau, 1e-6);
        for name in ["first_stroke_end", "efficiency", "strut_force_max"] {
            assert!(
                m.branch_sensitive.contains(name),
                "{tau}: {name} not in {:?}",
                m.branch_sensitive.names()
            );
        }
    }
    assert!(landing(25e3, 1e-6).branch_sensitive.is_empty());
    let default = touchdown::simulate_metrics(Scenario::default())
        .unwrap()
        .metrics;
    assert!(default.branch_sensitive.is_empty());
}

/// The boundary of the default tolerance's first solve between sticking and slipping on
/// (bisection on the yield stress, no re-decision) is not the tight tolerance's: both its
/// neighbours are flagged, and one of them ends its first stroke on the other branch from the
/// landing at rtol 1e-11. Solved again at tighter tolerances (down to the floor, 1e-10, for
/// both), the decision lies outside the resolution: neither is flagged, and every metric of
/// each is within 0.1 % of rtol 1e-11's.
#[test]
fn a_decision_within_the_default_resolution_is_decided_at_a_tighter_one() {
    let (lo, hi) = stick_boundary(|tau| first_solve(tau, 1e-6));
    let mut other_branch = 0;
    for tau in [lo, hi] {
        let first = first_solve(tau, 1e-6);
        assert!(
            first.branch_sensitive.contains("first_stroke_end"),
            "{tau}: {:?}",
            first.branch_sensitive.names()
        );
        let tight = landing(tau, 1e-11);
        let end = |m: &Metrics| m.first_stroke_end.unwrap();
        if (end(&first) / end(&tight) - 1.0).abs() > 1e-3 {
            other_branch += 1;
        }
        let run = touchdown::simulate_metrics(stick_boundary_gear(tau, 1e-6)).unwrap();
        assert!(run.redecided_rtol.is_some(), "{tau}");
        assert!(
            run.metrics.branch_sensitive.is_empty(),
            "{tau}: {:?}",
            run.metrics.branch_sensitive.names()
        );
        let (key, off) = worst_deviation(&run.metrics, &tight);
        assert!(off < 1e-3, "{tau}: {key} {off:e} from rtol 1e-11");
    }
    assert_eq!(
        other_branch, 1,
        "the first solves' boundary is not apart from the tight one's: the case no longer tests the rule"
    );
}

/// Under the ten-tonne gear's force-target law, sampled every millisecond, the strut comes to
/// rest again and again after its first stroke. In this landing a step cut at a sample
/// instant ends just short of such a rest, its rate within the resolution of zero, and the next
/// step locates the zero with the load well inside the stick band. Every tolerance finds that
/// zero, so it is not a graze (before the deferred graze rule the landing listed
/// `upper_velocity_min` for it). The sample itself sees a strut extending at a rate within the
/// resolution of zero, which another tolerance may see at rest with another command: the
/// sample rule flags what follows it, `upper_velocity_min` alone, and the tight tolerance
/// agrees.
#[test]
fn a_step_ending_just_short_of_a_located_rest_is_not_a_graze() {
    let run = |rtol: &str, atol: &str| {
        let text = include_str!("fixtures/ten-tonne-gear.toml");
        fixture_landing(
            text,
            ["12486.0", "2.3268666666666666", "358746.7054243049"],
            rtol,
            atol,
        )
    };
    let (default, tight) = (run("1e-6", "1e-9"), run("1e-11", "1e-13"));
    assert_eq!(default.branch_sensitive.names(), ["upper_velocity_min"]);
    approx::assert_relative_eq!(
        default.upper_velocity_min,
        tight.upper_velocity_min,
        max_relative = 1e-3
    );
}

/// The three-tonne gear's force-target law holds the field once the stroke reaches its margin
/// and releases it when the sprung mass rises short of it. Stuck with the mass bouncing on the
/// tyre, the strut parks 6e-7 m short of the margin at rtol 1e-5 and 2e-7 m past it at rtol
/// 1e-11: the next sample slips it on at the one and holds it at the other, and the first
/// stroke's peak force differs by 0.6 %. The sample's decision is flagged.
#[test]
fn a_law_switching_within_the_strokes_resolution_is_branch_sensitive() {
    let run = |rtol: &str, atol: &str| {
        let text = include_str!("fixtures/three-tonne-gear.toml");
        fixture_landing(
            text,
            ["3421.04", "3.432733333333333", "1171623.0882349145"],
            rtol,
            atol,
        )
    };
    let (loose, tight) = (run("1e-5", "1e-9"), run("1e-11", "1e-13"));
    let off = (loose.strut_force_max - tight.strut_force_max).abs() / tight.strut_force_max;
    assert!(
        off > 1e-3,
        "the branches agree ({off:e}): the case no longer tests the rule"
    );
    for name in ["strut_force_max", "efficiency", "first_stroke_end"] {
        assert!(
            loose.branch_sensitive.contains(name),
            "{name} not flagged: {:?}",
            loose.branch_sensitive.names()
        );
    }
    assert_decided_as_tight(
        include_str!("fixtures/three-tonne-gear.toml"),
        ["3421.04", "3.432733333333333", "1171623.0882349145"],
        &tight,
    );
}

/// The landing of `text` at `point` at rtol 1e-5, atol 1e-9, re-decided down to the default
/// floor: decided, and within 0.1 % of `tight` in every metric.
fn assert_decided_as_tight(text: &str, point: [&str; 3], tight: &Metrics) {
    let decided = redecided_fixture_landing(text, point, "1e-5", "1e-9", "1e-10");
    assert!(
        decided.branch_sensitive.is_empty(),
        "{:?}",
        decided.branch_sensitive.names()
    );
    let (key, off) = worst_deviation(&decided, tight);
    assert!(off < 1e-3, "{key} {off:e} from rtol 1e-11");
}

/// The ten-tonne gear's force-target law holds a rebounding strut in stick/slip cycles of one
/// sample each. At 8570 kg, 3.45 m/s and a tyre of 6.7e5 N/m one stick falls on a sample
/// instant at rtol 1e-5 and 3.5e-8 s after it at rtol 1e-11: the sample sees a stuck strut at
/// the one and an extending one at the other, the cycles part, and the rebound's speed differs
/// by 0.18 %. A sample within the rest's time resolution is flagged.
#[test]
fn a_sample_within_the_resolution_of_a_rest_is_branch_sensitive() {
    let run = |rtol: &str, atol: &str| {
        let text = include_str!("fixtures/ten-tonne-gear.toml");
        fixture_landing(text, ["8570.0", "3.4518", "672132.0240377503"], rtol, atol)
    };
    let (loose, tight) = (run("1e-5", "1e-9"), run("1e-11", "1e-13"));
    let off = (loose.upper_velocity_min / tight.upper_velocity_min - 1.0).abs();
    assert!(
        off > 1e-3,
        "the branches agree ({off:e}): the case no longer tests the rule"
    );
    assert!(
        loose.branch_sensitive.contains("upper_velocity_min"),
        "{:?}",
        loose.branch_sensitive.names()
    );
    assert_decided_as_tight(
        include_str!("fixtures/ten-tonne-gear.toml"),
        ["8570.0", "3.4518", "672132.0240377503"],
        &tight,
    );
}

/// Stuck after its first stroke, the default gear's strut (1481 kg, 2.28 m/s, 742.5 Pa, 0.73
/// MPa, a tyre of 1.29e6 N/m) holds a load that swings across its band's edge and back within
/// one 5.5 ms step at rtol 1e-5. The cubic through the load guard's ends and rates dips to
/// 2.4 N where the guard goes to -4.2 N: below both ends, above a quarter of them, the rule
/// that missed the slip and ended the first stroke 2.6 ms early. The slip is located.
#[test]
fn a_slip_the_ends_cubic_underestimates_is_located() {
    let run = |rtol: &str, atol: &str| {
        let overrides: Vec<touchdown::scenario::Override> = [
            "aircraft.upper_mass=1480.85",
            "aircraft.sink_speed=2.2785",
            "control.yield_stress=742.5",
            "gas.pressure=730266.6666666667",
            "tyre.stiffness=1293523.3006130776",
            &format!("simulation.rtol={rtol}"),
            &format!("simulation.atol={atol}"),
        ]
        .iter()
        .map(|o| o.parse().unwrap())
        .collect();
        let s =
            Scenario::from_toml_with(touchdown::scenario::DEFAULT_SCENARIO, &overrides).unwrap();
        touchdown::simulate_metrics(s).unwrap().metrics
    };
    let (loose, tight) = (run("1e-5", "1e-9"), run("1e-11", "1e-13"));
    let (got, want) = (
        loose.first_stroke_end.unwrap(),
        tight.first_stroke_end.unwrap(),
    );
    approx::assert_relative_eq!(got, want, max_relative = 1e-3);
}

/// The skyhook gear of `fixtures/skyhook-creep.toml` creeps back towards its first stroke's
/// maximum in one-sample stick/slip cycles. One stick at 0.39 s comes 0.7 ms apart between
/// rtol 1e-6 and 1e-11; at the tight tolerance the creep passes the first maximum before the
/// run ends, at the default one it stays 0.1 % short. The maximum was reached before that
/// decision, but the creep after it comes back within 2 % of it (`NEAR_EXTREMUM`): flagged.
#[test]
fn an_extremum_a_later_excursion_comes_back_near_is_branch_sensitive() {
    let run = |rtol: &str, atol: &str| {
        let text = include_str!("fixtures/skyhook-creep.toml");
        fixture_landing(text, ["2691.25", "1.0604", "493423.0"], rtol, atol)
    };
    let (loose, tight) = (run("1e-6", "1e-9"), run("1e-11", "1e-13"));
    let off = (loose.stroke_max / tight.stroke_max - 1.0).abs();
    assert!(
        off > 1e-3,
        "the branches agree ({off:e}): the case no longer tests the rule"
    );
    assert!(
        loose.time_of_stroke_max < 0.39,
        "{}",
        loose.time_of_stroke_max
    );
    for name in ["stroke_max", "time_of_stroke_max", "gas_pressure_max"] {
        assert!(
            loose.branch_sensitive.contains(name),
            "{name} not flagged: {:?}",
            loose.branch_sensitive.names()
        );
    }
    // Solved again at rtol 1e-8 the stick is taken outside its resolution, on the tight
    // tolerance's branch.
    let text = include_str!("fixtures/skyhook-creep.toml");
    let decided = redecided_fixture_landing(
        text,
        ["2691.25", "1.0604", "493423.0"],
        "1e-6",
        "1e-9",
        "1e-10",
    );
    assert!(decided.branch_sensitive.is_empty());
    let (key, off) = worst_deviation(&decided, &tight);
    assert!(off < 1e-3, "{key} {off:e} from rtol 1e-11");
}
