//! Strut friction: against a closed form, in the energy account, and sticking a passive strut.

use touchdown::Scenario;
use touchdown::scenario::FrictionSpec;
use touchdown_core::{Control, Damper, GasSpring, Lift, Measurement};
use touchdown_dynamics::{Aircraft, EventKind, Gear, Mode, Settings, simulate};
use touchdown_friction::Coulomb;
use touchdown_tyre::LinearTyre;

/// A gas spring of constant force: no preload change over the stroke.
struct ConstantGas(f64);
impl GasSpring for ConstantGas {
    fn force(&self, _s: f64) -> f64 {
        self.0
    }
    fn stiffness(&self, _s: f64) -> f64 {
        0.0
    }
    fn energy(&self, s: f64) -> f64 {
        self.0 * s
    }
    fn stroke_limit(&self) -> f64 {
        0.3
    }
}
struct NoValve;
impl Damper for NoValve {
    fn force(&self, _rate: f64, _tau: f64) -> f64 {
        0.0
    }
    fn breakaway_force(&self, _tau: f64) -> f64 {
        0.0
    }
}
struct NoLift;
impl Lift for NoLift {
    fn force(&self, _t: f64) -> f64 {
        0.0
    }
}
struct Off;
impl Control for Off {
    fn yield_stress(&self, _m: &Measurement) -> f64 {
        0.0
    }
}

/// With a constant gas force F0, no valve, no lift and an undamped tyre k, the gear falls as
/// one mass M on the tyre, `x(t) = (W/k)(1 - cos ωt) + (v0/ω) sin ωt` with `ω² = k/M`, until
/// the strut's share of the tyre force `m_u k x / M` exceeds the breakout force
/// `F0 + F_f`; then the sprung mass, pushed by the constant `F0 + F_f` while the strut slides,
/// decelerates at `g - (F0 + F_f)/m_u` exactly.
#[test]
fn a_strut_with_friction_follows_its_closed_form() {
    let (m_u, m_l, v0, g) = (1000.0, 20.0, 2.0, 9.81);
    let (f0, friction, k) = (8000.0, 3000.0, 4.0e5);
    let gear = Gear::new(
        Aircraft::new(m_u, m_l, v0, g).unwrap(),
        ConstantGas(f0),
        NoValve,
        LinearTyre::new(k, 0.0, false).unwrap(),
        NoLift,
        Off,
    )
    .with_friction(Coulomb::new(friction, 0.0).unwrap());
    let settings = Settings {
        rtol: 1e-10,
        atol: 1e-12,
        ..Settings::new(0.3)
    };
    let run = simulate(&gear, &settings).unwrap();
    // The breakout, from the closed form of the locked fall (bisection on its first rise).
    let m = m_u + m_l;
    let w = m * g;
    let omega = (k / m).sqrt();
    let x = |t: f64| w / k * (1.0 - (omega * t).cos()) + v0 / omega * (omega * t).sin();
    let x_b = (f0 + friction) * m / (m_u * k);
    let (mut lo, mut hi) = (0.0, std::f64::consts::PI / omega);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if x(mid) < x_b { lo = mid } else { hi = mid }
    }
    let t_b = 0.5 * (lo + hi);
    let breakout = run
        .events
        .iter()
        .find(|e| e.kind == EventKind::Breakout)
        .unwrap();
    assert!(
        (breakout.time - t_b).abs() < 1e-9,
        "{} vs {t_b}",
        breakout.time
    );
    // Sliding: the sprung mass's velocity falls linearly.
    let v_b = w / k * omega * (omega * t_b).sin() + v0 * (omega * t_b).cos();
    let a = g - (f0 + friction) / m_u;
    // The first sliding phase: from the breakout to the first stick (the strut then slips
    // and sticks again as the wheel's oscillation loads and unloads it).
    let compressing = Mode::Stroking(touchdown_dynamics::Direction::Compression);
    let sliding: Vec<_> = run
        .samples
        .iter()
        .skip_while(|s| s.time <= t_b)
        .take_while(|s| s.mode == compressing && s.row == touchdown_dynamics::Row::Sample)
        .collect();
    assert!(sliding.len() > 20, "{}", sliding.len());
    for s in sliding {
        let want = v_b + a * (s.time - t_b);
        assert!(
            (s.upper_velocity - want).abs() < 1e-8,
            "t = {}: {} vs {want}",
            s.time,
            s.upper_velocity
        );
    }
    // Friction does work, and the account closes with it.
    assert!(run.energy.friction_work > 0.0);
    assert!(run.metrics.energy_residual_max < 1e-9, "{:?}", run.energy);
}

fn with_friction(mut s: Scenario, force: f64, gas_coefficient: f64) -> Scenario {
    s.friction = Some(FrictionSpec::Coulomb {
        force,
        gas_coefficient,
    });
    s
}

#[test]
fn the_energy_account_closes_with_friction() {
    for base in [Scenario::default(), orifice()] {
        let run = touchdown::simulate(&with_friction(base, 800.0, 0.02)).unwrap();
        assert!(run.energy.friction_work > 0.0);
        assert!(run.metrics.energy_residual_max < 1e-6, "{:?}", run.energy);
    }
}

fn orifice() -> Scenario {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenarios/reference-orifice.toml"
    );
    Scenario::load(std::path::Path::new(file)).unwrap()
}

/// A passive orifice has no stick band; friction gives it one, so its strut sticks.
#[test]
fn friction_makes_a_passive_strut_stick() {
    let sticks = |s: &Scenario| {
        let run = touchdown::simulate(s).unwrap();
        run.events.iter().any(|e| e.kind == EventKind::Stick)
    };
    assert!(!sticks(&orifice()));
    assert!(sticks(&with_friction(orifice(), 2000.0, 0.0)));
}

/// Zero friction is no friction, to the bit.
#[test]
fn zero_friction_changes_nothing() {
    let plain = touchdown::simulate(&Scenario::default()).unwrap();
    let zero = touchdown::simulate(&with_friction(Scenario::default(), 0.0, 0.0)).unwrap();
    assert_eq!(plain.metrics, zero.metrics);
    assert_eq!(plain.events, zero.events);
}

/// Friction and soft elastic stops together, on a landing that bottoms: the account closes.
#[test]
fn the_energy_account_closes_with_friction_and_elastic_stops() {
    let mut s = with_friction(Scenario::default(), 800.0, 0.02);
    s.aircraft.upper_mass = 2500.0;
    s.stops = touchdown::scenario::StopsSpec::Elastic {
        stiffness: 5.0e6,
        damping: 2.0e4,
    };
    let run = touchdown::simulate(&s).unwrap();
    assert!(run.metrics.bottomed);
    assert!(run.energy.friction_work > 0.0 && run.energy.stop_dissipation > 0.0);
    assert!(run.metrics.energy_residual_max < 1e-6, "{:?}", run.energy);
}

proptest::proptest! {
    /// The strut force the peak rates compose (`Gear::strut_force_in_contact`) is the one the
    /// evaluation integrates, to the bit, for a gear with friction and elastic stops, stroking
    /// either way, in contact with either stop or none: a part one of them left out would move
    /// the located peaks off the history's.
    #[test]
    fn the_peaks_strut_force_is_the_evaluations(
        stroke in -0.01..0.31_f64,
        rate in -5.0..5.0_f64,
        tau in 0.0..50e3_f64,
        x_l in 0.0..0.05_f64,
    ) {
        use touchdown_dynamics::{Direction, Stop, Stops};
        let gear = crate::common::mr_gear(tau)
            .with_friction(Coulomb::new(800.0, 0.02).unwrap())
            .with_stops(Stops::elastic(5e7, 2e4).unwrap());
        let y = touchdown_dynamics::State::new(x_l + stroke, rate, x_l, 0.0);
        // The stroke and rate as the evaluation forms them from the state.
        let (stroke, rate) = (y[0] - y[2], y[1] - y[3]);
        for direction in [Direction::Compression, Direction::Extension] {
            for stop in [None, Some(Stop::Bottom), Some(Stop::Top)] {
                let mode = Mode::Stroking(direction);
                let evaluated = gear.evaluate_in_contact(mode, true, stop, 0.1, &y, tau).forces;
                let composed =
                    gear.strut_force_in_contact(mode, stop, stroke, rate, tau, evaluated.gas);
                proptest::prop_assert_eq!(composed.to_bits(), evaluated.strut.to_bits());
            }
        }
    }
}
