//! The dynamics: the right-hand side per step, one reference landing (with its history and
//! metrics only), the default landing at six tolerances beside the precision each gives, and
//! a batch of 1000 landings over a grid of sink speed and yield stress, serial and parallel.

// Benchmarks set up known-good reference values.
#![allow(clippy::unwrap_used)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use touchdown::dynamics::{Direction, Metrics, Mode, Settings, State};
use touchdown::scenario::ControlSpec;
use touchdown::{
    Scenario, Simulation, simulate as simulate_scenario, simulate_batch, simulate_gear,
};

fn rhs(c: &mut Criterion) {
    let scenario = Scenario::default();
    let gear = scenario.gear().unwrap();
    let y = State::new(0.12, 2.1, 0.03, 1.4);
    let mut group = c.benchmark_group("dynamics/evaluate");
    group.bench_function("stroking", |b| {
        b.iter(|| {
            gear.evaluate(
                black_box(Mode::Stroking(Direction::Compression)),
                black_box(0.05),
                black_box(&y),
            )
        })
    });
    group.bench_function("stuck", |b| {
        b.iter(|| gear.evaluate(black_box(Mode::Stuck), black_box(0.05), black_box(&y)))
    });
    group.finish();
}

/// Relative tolerances of the work-precision sweep (atol stays at its default). The loosest
/// is MATLAB's and SciPy's default.
const TOLERANCES: [f64; 6] = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8];

/// The reference scenarios: the embedded default (25 kPa) and those of `scenarios/`.
fn reference_scenarios() -> Vec<(String, Scenario)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let mut scenarios = vec![("reference-25kpa".to_string(), Scenario::default())];
    scenarios.extend(
        ["reference-50kpa", "reference-inactive", "reference-orifice"]
            .iter()
            .map(|name| {
                let file = dir.join(format!("{name}.toml"));
                (name.to_string(), Scenario::load(&file).unwrap())
            }),
    );
    scenarios
}

/// The metrics a user reads, in one row: docs/model.md's ([`Metrics::REFERENCE_KEYS`]), then the
/// end of the first stroke (a missing value as zero).
fn metrics_row(s: &Scenario) -> ([f64; 8], usize) {
    let run = simulate_scenario(s).unwrap();
    let m = run.metrics;
    let mut row = [m.first_stroke_end.unwrap_or(0.0); 8];
    for (cell, value) in row.iter_mut().zip(m.reference_values()) {
        *cell = if value.is_nan() { 0.0 } else { value };
    }
    (row, run.evaluations)
}

/// The metrics of [`Metrics::REFERENCE_KEYS`] from `row`, as a JSON object.
fn metrics_json(row: &[f64; 8]) -> String {
    let fields: Vec<String> = Metrics::REFERENCE_KEYS
        .iter()
        .zip(row)
        .map(|(key, value)| format!("\"{key}\": {value:e}"))
        .collect();
    format!("{{{}}}", fields.join(", "))
}

/// Work against precision on the four reference landings: for each relative tolerance, the
/// right-hand-side evaluations and the worst relative deviation of any metric from a run at
/// `rtol = 1e-11`, `atol = 1e-13`. Printed, and written to
/// `target/criterion/landing_precision.json` for the benchmark report, with the metrics of
/// the 25 kPa landing themselves (converged and at each tolerance) in
/// `target/criterion/landing_metrics.json`, for the comparison with SciPy at equal accuracy.
fn report_precision() {
    eprintln!("\ndynamics/tolerance: evaluations and worst metric deviation from rtol 1e-11");
    let mut entries = Vec::new();
    let mut metrics = String::new();
    for (name, scenario) in reference_scenarios() {
        let mut exact = scenario.clone();
        exact.simulation.rtol = 1e-11;
        exact.simulation.atol = 1e-13;
        let (reference, _) = metrics_row(&exact);
        let mut rows = Vec::new();
        let mut swept = Vec::new();
        for rtol in TOLERANCES {
            let mut s = scenario.clone();
            s.simulation.rtol = rtol;
            let (row, evaluations) = metrics_row(&s);
            swept.push(format!("\"{rtol:e}\": {}", metrics_json(&row)));
            let worst = (0..row.len())
                .map(|i| {
                    let scale = reference[i].abs().max(f64::MIN_POSITIVE);
                    (row[i] - reference[i]).abs() / scale
                })
                .fold(0.0, f64::max);
            eprintln!(
                "  {name:>18} rtol {rtol:.0e}: {evaluations:>5} evaluations, worst {worst:.1e}"
            );
            rows.push(format!(
                "{{\"rtol\": {rtol:e}, \"evaluations\": {evaluations}, \"worst\": {worst:e}}}"
            ));
        }
        entries.push(format!("\"{name}\": [{}]", rows.join(", ")));
        if name == "reference-25kpa" {
            metrics = format!(
                "{{\"converged\": {}, \"swept\": {{{}}}}}\n",
                metrics_json(&reference),
                swept.join(", ")
            );
        }
    }
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/criterion");
    if std::fs::create_dir_all(&dir).is_ok() {
        let _ = std::fs::write(
            dir.join("landing_precision.json"),
            format!("{{{}}}\n", entries.join(", ")),
        );
        let _ = std::fs::write(dir.join("landing_metrics.json"), metrics);
    }
}

/// The default landing at each tolerance of the sweep, with its 1 ms history and with its
/// metrics alone (as a solver compared with it computes them: no history).
fn tolerance(c: &mut Criterion) {
    report_precision();
    let scenario = Scenario::default();
    let gear = scenario.gear().unwrap();
    let defaults = scenario.settings().unwrap();
    for (name, output_interval) in [
        ("dynamics/tolerance", defaults.output_interval),
        ("dynamics/tolerance_metrics_only", defaults.duration),
    ] {
        let mut group = c.benchmark_group(name);
        for rtol in TOLERANCES {
            let settings = Settings {
                rtol,
                output_interval,
                ..defaults
            };
            group.bench_function(format!("rtol={rtol:.0e}"), |b| {
                b.iter(|| simulate_gear(black_box(&gear), black_box(&settings)).unwrap())
            });
        }
        group.finish();
    }
}

fn landing(c: &mut Criterion) {
    let scenario = Scenario::default();
    let gear = scenario.gear().unwrap();
    let settings = scenario.settings().unwrap();
    let mut group = c.benchmark_group("dynamics/landing");
    group.bench_function("reference_25kPa_1s", |b| {
        b.iter(|| simulate_gear(black_box(&gear), black_box(&settings)).unwrap())
    });
    // Metrics only: a design study that reads the located events, not a history.
    let metrics_only = Settings {
        output_interval: settings.duration,
        ..settings
    };
    group.bench_function("reference_25kPa_1s_metrics_only", |b| {
        b.iter(|| simulate_gear(black_box(&gear), black_box(&metrics_only)).unwrap())
    });
    let inactive = scenario.inactive().gear().unwrap();
    group.bench_function("reference_inactive_1s", |b| {
        b.iter(|| simulate_gear(black_box(&inactive), &settings).unwrap())
    });
    group.finish();
}

/// 1000 scenarios: 40 sink speeds in 1-5 m/s by 25 yield stresses in 0-48 kPa, with the
/// history sampled every `interval` [s].
fn grid(interval: f64) -> Vec<Scenario> {
    let mut out = Vec::with_capacity(1000);
    for i in 0..40 {
        for j in 0..25 {
            let mut s = Scenario::default();
            s.aircraft.sink_speed = 1.0 + 4.0 * f64::from(i) / 39.0;
            s.control = ControlSpec::constant(48.0e3 * f64::from(j) / 24.0);
            s.simulation.output_interval = interval;
            out.push(s);
        }
    }
    out
}

/// The grid once serial, summing the peak strut forces.
fn serial_peaks(scenarios: &[Scenario]) -> f64 {
    scenarios
        .iter()
        .map(|s| {
            simulate_scenario(s)
                .map(|r| r.metrics.strut_force_max)
                .unwrap_or(f64::NAN)
        })
        .sum()
}

/// The grid once through `simulate_batch` on `pool`, summing the peak strut forces.
fn parallel_peaks(pool: &rayon::ThreadPool, scenarios: &[Scenario]) -> f64 {
    let peak = |r: Result<Simulation, _>| r.map_or(f64::NAN, |s| s.metrics.strut_force_max);
    pool.install(|| simulate_batch(scenarios, peak))
        .iter()
        .sum()
}

/// Serial and parallel runs of the grid in alternation, seven pairs: each pair's ratio
/// compares the two under the same load on a shared machine, where criterion's groups, a
/// minute apart, may not. The median ratio and the range are printed and written to
/// `target/criterion/batch_scaling.json`.
fn report_scaling(pool: &rayon::ThreadPool) {
    let mut entries = Vec::new();
    for (name, interval) in [("10ms_history", 0.01), ("1ms_history", 0.001)] {
        let scenarios = grid(interval);
        let mut ratios: Vec<f64> = (0..7)
            .map(|_| {
                let start = std::time::Instant::now();
                black_box(serial_peaks(&scenarios));
                let serial = start.elapsed().as_secs_f64();
                let start = std::time::Instant::now();
                black_box(parallel_peaks(pool, &scenarios));
                serial / start.elapsed().as_secs_f64()
            })
            .collect();
        ratios.sort_by(f64::total_cmp);
        let (low, median, high) = (ratios[0], ratios[3], ratios[6]);
        eprintln!(
            "dynamics/batch_1000 {name}: 2 threads / 1, median of 7 interleaved pairs {median:.2}x (range {low:.2}-{high:.2})"
        );
        entries.push(format!(
            "\"{name}\": {{\"median\": {median}, \"low\": {low}, \"high\": {high}}}"
        ));
    }
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/criterion");
    if std::fs::create_dir_all(&dir).is_ok() {
        let _ = std::fs::write(
            dir.join("batch_scaling.json"),
            format!("{{{}}}\n", entries.join(", ")),
        );
    }
}

/// The grid serial and on two threads: with a design study's 10 ms history (the metrics come
/// from located events, not from the history) and with the default 1 ms history.
fn batch(c: &mut Criterion) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    report_scaling(&pool);
    let mut group = c.benchmark_group("dynamics/batch_1000");
    group.sample_size(10);
    for (suffix, interval) in [("", 0.01), ("_1ms_history", 0.001)] {
        let scenarios = grid(interval);
        group.bench_function(format!("serial{suffix}"), |b| {
            b.iter(|| serial_peaks(&scenarios))
        });
        group.bench_function(format!("parallel_2_threads{suffix}"), |b| {
            b.iter(|| parallel_peaks(&pool, &scenarios))
        });
    }
    group.finish();
}

criterion_group!(benches, rhs, landing, tolerance, batch);
criterion_main!(benches);
