//! Run a landing `N` times (first argument, default 1), with the history interval of the second
//! argument if given [s], and print the sum of the peak strut forces. The third argument names
//! a scenario file to land instead of the default, or is `compiled-out`: the default gear built
//! from concrete part types with no friction, no tables, rigid stops and no spin-up, so that
//! none of those parts exists in the compiled landing (`touchdown::DynGear` chooses its parts at
//! run time, and `touchdown::simulate` runs the common composition through concrete types: the
//! two must cost the same). For counting the instructions of one landing under
//! callgrind, where wall-clock time on a shared machine is too noisy: the count of `N = 2` minus
//! that of `N = 1` is one landing.

// A benchmark driver on known-good scenarios.
#![allow(clippy::unwrap_used, clippy::panic)]

use touchdown::Scenario;
use touchdown::control::Constant;
use touchdown::core::{Control, Damper, Friction, GasSpring, Lift, Tyre};
use touchdown::dynamics::{Gear, Settings, simulate};
use touchdown::gas::Polytropic;
use touchdown::lift::TanhLift;
use touchdown::rheology::Bingham;
use touchdown::scenario::{ControlSpec, ScenarioLift, ScenarioTyre, ScenarioValve};
use touchdown::tyre::LinearTyre;
use touchdown::valve::MrValve;

/// The default scenario's gear with every part's type known at build time.
type CompiledOut = Gear<Polytropic, MrValve<Bingham>, LinearTyre, TanhLift, Constant>;

/// The parts of the default scenario's built gear, unwrapped from the scenario's enums, with a
/// constant law in place of the boxed one.
fn compiled_out(s: &Scenario) -> CompiledOut {
    let gear = s.gear().unwrap();
    let (ScenarioValve::MrBingham(valve), ScenarioTyre::Linear(tyre), ScenarioLift::Seed(lift)) =
        (gear.damper(), gear.tyre(), gear.lift())
    else {
        panic!(
            "compiled-out is the default gear: an MR valve with a Bingham fluid, a linear tyre, the seed's lift"
        );
    };
    let ControlSpec::Constant { yield_stress } = s.control else {
        panic!("compiled-out has a constant yield stress");
    };
    let control = Constant::new(yield_stress).unwrap();
    Gear::new(
        *gear.aircraft(),
        *gear.gas(),
        valve.clone(),
        *tyre,
        *lift,
        control,
    )
}

fn land<G, D, T, L, C, F>(gear: &Gear<G, D, T, L, C, F>, settings: &Settings, runs: usize) -> f64
where
    G: GasSpring,
    D: Damper,
    T: Tyre,
    L: Lift,
    C: Control,
    F: Friction,
{
    (0..runs)
        .map(|_| simulate(gear, settings).unwrap().metrics.strut_force_max)
        .sum()
}

fn main() {
    let mut args = std::env::args().skip(1);
    let runs: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(1);
    let interval: Option<f64> = args.next().and_then(|s| s.parse().ok());
    let which = args.next();
    let scenario = match which.as_deref() {
        Some("compiled-out") | None => Scenario::default(),
        Some(path) => Scenario::load(std::path::Path::new(path)).unwrap(),
    };
    let mut settings = scenario.settings().unwrap();
    if let Some(interval) = interval {
        settings.output_interval = interval;
    }
    let total = if which.as_deref() == Some("compiled-out") {
        land(&compiled_out(&scenario), &settings, runs)
    } else {
        // As `touchdown::simulate` runs it: the common composition through its concrete types.
        let gear = scenario.gear().unwrap();
        (0..runs)
            .map(|_| {
                let run = touchdown::simulate_gear(&gear, &settings).unwrap();
                run.metrics.strut_force_max
            })
            .sum()
    };
    println!("{total}");
}
