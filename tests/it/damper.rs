//! A landing on a damper with internal state (`[damper]`): against an independent fixed-step
//! integration of the same equations, against the linear valve it reduces to, its energy
//! account, and its section's errors.

use touchdown::{DEFAULT_SCENARIO, Scenario};

/// Spencer's 1997 preset with its forces ten times larger (a damper of the reference gear's
/// size) and no accumulator spring, commanded over 0-2.25 V by the default's 25 kPa of 50 kPa.
const SPENCER_X10: &str = r#"
[damper]
model = "spencer"
c0a = 21000.0
c0b = 3500.0
k0 = 46900.0
c1a = 283000.0
c1b = 2950.0
k1 = 0.0
x0 = 0.143
alpha_a = 140000.0
alpha_b = 695000.0
gamma = 3630000.0
beta = 3630000.0
a = 301.0
n = 2.0
eta = 190.0
voltage_max = 2.25
full_yield_stress = 50000.0
"#;

/// The default scenario with `extra` sections appended.
fn with(extra: &str) -> Scenario {
    Scenario::from_toml(&format!("{DEFAULT_SCENARIO}\n{extra}")).unwrap()
}

/// Spencer's states' rates `[ż, ẏ, u̇]` and force at displacement `x`, velocity `xd` and
/// voltage `v`, written out from the model's equations (docs/model.md) for `n = 2`.
fn spencer(s: [f64; 3], x: f64, xd: f64, v: f64) -> ([f64; 3], f64) {
    let [z, y, u] = s;
    let alpha = 140_000.0 + 695_000.0 * u;
    let c0 = 21_000.0 + 3_500.0 * u;
    let c1 = 283_000.0 + 2_950.0 * u;
    let yd = (alpha * z + c0 * xd + 46_900.0 * (x - y)) / (c0 + c1);
    let w = xd - yd;
    let zd = -3.63e6 * w.abs() * z * z.abs() - 3.63e6 * w * z * z + 301.0 * w;
    ([zd, yd, -190.0 * (u - v)], c1 * yd)
}

/// The reference gear's first compression stroke on [`SPENCER_X10`], integrated by the
/// classical Runge-Kutta method at a fixed 1 µs from first contact: locked at full extension
/// until the load the strut holds exceeds the gas preload, then stroking, to the stroke's
/// maximum. Returns the maximum stroke [m], its time [s] and the peak strut force [N].
fn fixed_step_first_stroke() -> (f64, f64, f64) {
    let (m_u, m_l, g) = (1139.1, 16.45, 9.80665);
    let weight = (m_u + m_l) * g;
    let (area, p0, v0, n) = (0.0182, 662_324.17, 0.010, 1.1);
    let gas = |s: f64| area * p0 * (v0 / (v0 - area * s)).powf(n);
    let (k_t, c_t) = (5.0e5, 500.0);
    let lift = |t: f64| (1.2 - 0.9 * (3.0 * t).tanh()) * weight;
    let volts = 2.25 * 25_000.0 / 50_000.0;
    // [x_u, ẋ_u, x_l, ẋ_l, z, y, u]; locked, the masses move together.
    let rates = |t: f64, q: &[f64; 7], locked: bool| -> ([f64; 7], f64, f64) {
        let (s, sd) = (q[0] - q[2], q[1] - q[3]);
        let tyre = (k_t * q[2] + c_t * q[3]).max(0.0);
        let (ds, damper) = spencer([q[4], q[5], q[6]], s, sd, volts);
        let strut = gas(s) + damper;
        let locking = (m_u * tyre - m_l * lift(t)) / (m_u + m_l);
        let (a_u, a_l) = if locked {
            let a = g - (lift(t) + tyre) / (m_u + m_l);
            (a, a)
        } else {
            (g - (lift(t) + strut) / m_u, g + (strut - tyre) / m_l)
        };
        ([q[1], a_u, q[3], a_l, ds[0], ds[1], ds[2]], strut, locking)
    };
    let step = |t: f64, q: &[f64; 7], h: f64, locked: bool| -> [f64; 7] {
        let add = |a: &[f64; 7], k: &[f64; 7], c: f64| std::array::from_fn(|i| a[i] + c * k[i]);
        let k1 = rates(t, q, locked).0;
        let k2 = rates(t + h / 2.0, &add(q, &k1, h / 2.0), locked).0;
        let k3 = rates(t + h / 2.0, &add(q, &k2, h / 2.0), locked).0;
        let k4 = rates(t + h, &add(q, &k3, h), locked).0;
        std::array::from_fn(|i| q[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
    };
    let h = 1.0e-6;
    let (mut t, mut q) = (0.0, [0.0, 3.2, 0.0, 3.2, 0.0, 0.0, volts]);
    // The breakout: bisect the step in which the held load passes the preload.
    let held = |t: f64, q: &[f64; 7]| rates(t, q, true).2 - gas(0.0);
    while held(t + h, &step(t, &q, h, true)) < 0.0 {
        q = step(t, &q, h, true);
        t += h;
    }
    let (mut lo, mut hi) = (0.0, h);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if held(t + mid, &step(t, &q, mid, true)) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    q = step(t, &q, hi, true);
    t += hi;
    let (mut stroke_max, mut time_max, mut force_max) = (0.0_f64, 0.0, 0.0_f64);
    loop {
        let next = step(t, &q, h, false);
        force_max = force_max.max(rates(t + h, &next, false).1);
        let s = next[0] - next[2];
        if s > stroke_max {
            (stroke_max, time_max) = (s, t + h);
        }
        if next[1] - next[3] < 0.0 {
            return (stroke_max, time_max, force_max);
        }
        q = next;
        t += h;
    }
}

/// The landing's first stroke against the fixed-step integration of the same equations: the
/// maximum stroke and the peak strut force within 1e-5, its time within 2 µs (the fixed
/// steps' spacing twice).
#[test]
fn a_spencer_damper_landing_matches_a_fixed_step_integration_of_its_equations() {
    let run = touchdown::simulate_metrics(with(SPENCER_X10)).unwrap();
    let m = &run.metrics;
    let (stroke, time, force) = fixed_step_first_stroke();
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(
        rel(m.stroke_max, stroke) < 1e-5,
        "{} {stroke}",
        m.stroke_max
    );
    assert!(
        (m.time_of_stroke_max - time).abs() < 2e-6,
        "{} {time}",
        m.time_of_stroke_max
    );
    assert!(
        rel(m.strut_force_peak, force) < 1e-5,
        "{} {force}",
        m.strut_force_peak
    );
    assert!(m.energy_residual_max < 1e-8, "{}", m.energy_residual_max);
}

/// A Bouc-Wen damper without hysteresis or spring (`α = k0 = 0`) is the dashpot `c0 ṡ`: with
/// `c0` the Newtonian MR valve's linear resistance it lands as that valve does, every event
/// and metric alike within 1e-5.
#[test]
fn a_bouc_wen_damper_without_hysteresis_lands_as_the_linear_valve_it_equals() {
    let text = DEFAULT_SCENARIO
        .replace("model = \"bingham\"", "model = \"newtonian\"")
        .replace("model = \"constant\"", "model = \"off\"")
        .replace("yield_stress = 25000.0", "");
    assert_ne!(text, DEFAULT_SCENARIO);
    let valve = Scenario::from_toml(&text).unwrap();
    let c0 = {
        use touchdown_core::Damper;
        valve.gear().unwrap().damper().force(1.0, 0.0)
    };
    let dashpot = format!(
        "[damper]\nmodel = \"bouc-wen\"\nc0a = {c0:?}\nc0b = 0.0\nk0 = 0.0\nalpha_a = 0.0\n\
         alpha_b = 0.0\ngamma = 0.0\nbeta = 0.0\na = 0.0\nn = 2.0\neta = 100.0\n\
         voltage_max = 1.0\nfull_yield_stress = 1.0\n"
    );
    let damped = Scenario::from_toml(&format!("{text}\n{dashpot}")).unwrap();
    let a = touchdown::simulate(&valve).unwrap();
    let b = touchdown::simulate(&damped).unwrap();
    let kinds = |r: &touchdown::Simulation| r.events.iter().map(|e| e.kind).collect::<Vec<_>>();
    assert_eq!(kinds(&a), kinds(&b));
    for (ea, eb) in a.events.iter().zip(&b.events) {
        assert!(
            (ea.time - eb.time).abs() < 1e-5 * ea.time.max(1e-3),
            "{ea:?} {eb:?}"
        );
    }
    let (ma, mb) = (&a.metrics, &b.metrics);
    for (name, x, y) in [
        ("stroke_max", ma.stroke_max, mb.stroke_max),
        ("strut_force_peak", ma.strut_force_peak, mb.strut_force_peak),
        ("tyre_force_max", ma.tyre_force_max, mb.tyre_force_max),
        (
            "upper_velocity_min",
            ma.upper_velocity_min,
            mb.upper_velocity_min,
        ),
    ] {
        assert!((x - y).abs() <= 1e-5 * x.abs(), "{name}: {x} {y}");
    }
    // Both accounts close to the integration's tolerance (rtol 1e-6).
    assert!(
        mb.energy_residual_max < 1e-6 && ma.energy_residual_max < 1e-6,
        "{} {}",
        ma.energy_residual_max,
        mb.energy_residual_max
    );
}

/// The energy account books the damper's work, `∫F_d ṡ dt` (what it dissipates and what its
/// springs hold), and closes; the landing's events stay located.
#[test]
fn a_spencer_landing_books_the_dampers_work_and_stays_located() {
    let run = touchdown::simulate(&with(SPENCER_X10)).unwrap();
    let m = &run.metrics;
    assert!(m.energy_residual_max < 1e-8, "{}", m.energy_residual_max);
    let account = &run.energy;
    // The damper's work is positive (it dissipates more than it stores) and within the
    // touch-down energy.
    let touchdown_energy = 0.5 * (1139.1 + 16.45) * 3.2 * 3.2;
    assert!(
        account.valve_dissipation > 0.0 && account.valve_dissipation < 2.0 * touchdown_energy,
        "{account:?}"
    );
    // The first stroke ends at a located zero of the stroke rate.
    assert!(m.first_stroke_end.is_some());
    assert!(run.events.len() > 2, "{:?}", run.events);
}

/// Each bad value of the section is reported under its own key; unknown keys and an
/// actuator lag beside the model's own filter are refused.
#[test]
fn a_damper_section_reports_each_bad_value_under_its_key() {
    let base = format!("{DEFAULT_SCENARIO}\n{SPENCER_X10}");
    for (key, value) in [
        ("c0a", "-1.0"),
        ("k0", "nan"),
        ("x0", "20.0"),
        ("n", "0.1"),
        ("eta", "0.0"),
        ("gamma", "1e13"),
        ("voltage_max", "-2.0"),
        ("full_yield_stress", "0.0"),
    ] {
        let text = base.replace(
            &format!("\n{key} = "),
            &format!("\n{key} = {value}\n# was: "),
        );
        let e = Scenario::from_toml(&text).unwrap_err();
        assert!(e.is_input(), "{key} = {value}: {e}");
        assert!(
            e.to_string().contains(&format!("damper.{key}")),
            "{key} = {value}: {e}"
        );
    }
    let unknown = format!("{base}\nviscosity = 1.0\n");
    let e = Scenario::from_toml(&unknown).unwrap_err();
    assert!(e.to_string().contains("viscosity"), "{e}");
    let below = base.replace(
        "\nvoltage_max = 2.25\n",
        "\nvoltage_max = 2.25\nvoltage_min = 3.0\n",
    );
    let e = Scenario::from_toml(&below).unwrap_err();
    assert!(e.to_string().contains("damper.voltage_max"), "{e}");
    let lagging = format!("{base}\n[actuator]\ntime_constant = 0.01\nsample_rate = 1000.0\n");
    let e = Scenario::from_toml(&lagging).unwrap_err();
    assert!(e.to_string().contains("actuator.time_constant"), "{e}");
}

/// Every control law drives the damper through its voltage: each lands on the damper with its
/// energy account closed, a semi-active law within the passive ones' stroke range, and a
/// stronger constant command (more volts) strokes less.
#[test]
fn every_control_law_drives_the_damper_through_its_voltage() {
    let landing = |control: &str| {
        let text = DEFAULT_SCENARIO
            .replace("model = \"constant\"", "")
            .replace("yield_stress = 25000.0", "")
            .replace("[control]", &format!("[control]\n{control}"));
        let s = Scenario::from_toml(&format!("{text}\n{SPENCER_X10}")).unwrap();
        let run = touchdown::simulate_metrics(s).unwrap();
        assert!(
            run.metrics.energy_residual_max < 1e-6,
            "{control}: {}",
            run.metrics.energy_residual_max
        );
        run.metrics.stroke_max
    };
    let off = landing("model = \"off\"");
    let half = landing("model = \"constant\"\nyield_stress = 25000.0");
    let full = landing("model = \"constant\"\nyield_stress = 50000.0");
    assert!(off > half && half > full, "{off} {half} {full}");
    for law in [
        "model = \"skyhook\"\ngain = 2e4",
        "model = \"skyhook\"\ngain = 2e4\nswitching = \"on-off\"",
        "model = \"groundhook\"\ngain = 2e4",
        "model = \"hybrid\"\ngain = 2e4\nalpha = 0.5\nswitching = \"on-off\"",
        "model = \"force-target\"",
    ] {
        let stroke = landing(law);
        assert!(
            stroke <= off * 1.0001 && stroke >= full * 0.9999,
            "{law}: {stroke} outside {full}..{off}"
        );
    }
}

/// A rig file read as a scenario, and a scenario read as a rig file, say which command takes
/// them.
#[test]
fn rig_files_and_scenarios_name_their_command() {
    let rig = "[damper]\nmodel = \"spencer\"\n[drive]\nkind = \"sine\"\namplitude = 0.01\n\
               frequency = 2.0\ncycles = 1\n";
    let e = Scenario::from_toml(rig).unwrap_err();
    assert!(e.to_string().contains("`touchdown damper`"), "{e}");
    let e =
        touchdown::rig::Rig::from_toml(DEFAULT_SCENARIO, std::path::Path::new(".")).unwrap_err();
    assert!(e.to_string().contains("`touchdown run`"), "{e}");
    assert!(touchdown::rig::Rig::from_toml(rig, std::path::Path::new(".")).is_ok());
}

/// A Bouc-Wen damper of `n = 1.5`, its hysteresis carried as `z` itself: near saturation
/// `ż` relaxes at `n (β + γ) |z|^(n-1) |ẋ|`, some 10^5 /s at a metre per second here.
const BOUC_WEN_N15: &str = r#"
[damper]
model = "bouc-wen"
c0a = 20000.0
c0b = 4000.0
k0 = 1000.0
alpha_a = 300000.0
alpha_b = 100000.0
gamma = 3.0e6
beta = 3.0e6
a = 300.0
n = 1.5
eta = 100.0
voltage_max = 2.25
full_yield_stress = 50000.0
"#;

/// The landing of `scenario` at `rtol = 1e-6` and at `1e-10` (both `atol = 1e-13`): the
/// looser run and the worst relative deviation of its metrics from the tighter.
fn against_a_tight_run(scenario: &Scenario) -> (touchdown::Simulation, f64) {
    let mut loose = scenario.clone();
    loose.simulation.atol = 1e-13;
    let mut tight = loose.clone();
    tight.simulation.rtol = 1e-10;
    let (a, b) = (
        touchdown::simulate(&loose).unwrap(),
        touchdown::simulate(&tight).unwrap(),
    );
    let (ma, mb) = (&a.metrics, &b.metrics);
    let worst = [
        (ma.stroke_max, mb.stroke_max),
        (ma.strut_force_max, mb.strut_force_max),
        (ma.tyre_force_max, mb.tyre_force_max),
        (ma.time_of_stroke_max, mb.time_of_stroke_max),
        (ma.efficiency.unwrap_or(0.0), mb.efficiency.unwrap_or(1.0)),
    ]
    .into_iter()
    .map(|(x, y)| (x - y).abs() / y.abs())
    .fold(0.0, f64::max);
    (a, worst)
}

/// A stroke whose damper saturates stiffly switches to the kernel implicit in the damper's
/// states once Tsitouras's steps are held at their stability bound: a few hundred steps where
/// Tsitouras alone took 28 000, and the landing converges with the tolerance.
#[test]
fn a_stiff_saturation_switches_the_stroke_to_the_implicit_states() {
    let (run, worst) = against_a_tight_run(&with(BOUC_WEN_N15));
    assert!(run.steps < 1500, "{} steps", run.steps);
    assert!(worst < 1e-5, "{worst:e}");
    assert!(
        run.metrics.energy_residual_max < 1e-8,
        "{}",
        run.metrics.energy_residual_max
    );
}

/// Held at full extension in the air, a Spencer damper's hysteresis relaxes to rest at its
/// pre-yield rate (some 10^3 /s): the held phase takes the implicit kernel, so the landing
/// after top-out takes a handful of steps as the valve's does, not one per ~2 ms, and converges
/// with the tolerance.
#[test]
fn a_held_damper_relaxes_without_holding_the_steps() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenarios/spencer-gear.toml"
    );
    let scenario = Scenario::load(std::path::Path::new(file)).unwrap();
    let (run, worst) = against_a_tight_run(&scenario);
    let top_out = run
        .events
        .iter()
        .find(|e| e.kind == touchdown_dynamics::EventKind::TopOut)
        .unwrap();
    assert!(top_out.time < 0.5, "{top_out:?}");
    // 0.6 s held in the air: the landing takes 597 steps with Tsitouras alone, 249 now, the
    // valve's 163.
    within_the_valves_steps(&run, &Scenario::default());
    assert!(worst < 1e-5, "{worst:e}");
}

/// The damper's landing `run` takes fewer than 200 steps more than the valve's gear `valve`.
fn within_the_valves_steps(run: &touchdown::Simulation, valve: &Scenario) {
    let valve = touchdown::simulate(valve).unwrap();
    assert!(
        run.steps < valve.steps + 200,
        "{} against the valve's {}",
        run.steps,
        valve.steps
    );
}

/// Held after top-out, the states relax to rest, where the hysteresis's branch margin (a
/// velocity) hovers at zero by rounding. A switch there is taken only past the speed
/// resolution, so the hold does not switch branch at every step: at 3.5 m/s and 12.5 kPa the
/// identified gear switched every 0.8 ms of its 0.6 s hold (918 steps) before; it lands in
/// about as many more steps than the valve as at the default's speed and command.
#[test]
fn a_damper_at_rest_in_a_held_strut_does_not_switch_branch_by_rounding() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenarios/spencer-gear.toml"
    );
    let mut scenario = Scenario::load(std::path::Path::new(file)).unwrap();
    let mut valve = Scenario::default();
    for s in [&mut scenario, &mut valve] {
        s.aircraft.sink_speed = 3.5;
        s.control = touchdown::scenario::ControlSpec::Constant {
            yield_stress: 12.5e3,
        };
    }
    let (run, worst) = against_a_tight_run(&scenario);
    within_the_valves_steps(&run, &valve);
    assert!(worst < 1e-5, "{worst:e}");
}
