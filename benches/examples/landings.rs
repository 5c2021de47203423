//! Run the default landing `N` times (first argument, default 1), with the history interval
//! of the second argument if given [s], and print the sum of the peak strut forces; a third
//! argument names a scenario file to land instead of the default. For
//! counting the instructions of one landing under callgrind, where wall-clock time on a shared
//! machine is too noisy: the count of `N = 2` minus that of `N = 1` is one landing.

// A benchmark driver on a known-good scenario.
#![allow(clippy::unwrap_used)]

use touchdown::Scenario;
use touchdown::dynamics::simulate;

fn main() {
    let mut args = std::env::args().skip(1);
    let runs: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(1);
    let interval: Option<f64> = args.next().and_then(|s| s.parse().ok());
    let scenario = match args.next() {
        Some(path) => Scenario::load(std::path::Path::new(&path)).unwrap(),
        None => Scenario::default(),
    };
    let gear = scenario.gear().unwrap();
    let mut settings = scenario.settings().unwrap();
    if let Some(interval) = interval {
        settings.output_interval = interval;
    }
    let total: f64 = (0..runs)
        .map(|_| simulate(&gear, &settings).unwrap().metrics.strut_force_max)
        .sum();
    println!("{total}");
}
