//! The dynamics: the right-hand side per step, one reference landing, and a batch of 1000
//! landings over a grid of sink speed and yield stress, serial and parallel.

// Benchmarks set up known-good reference values.
#![allow(clippy::unwrap_used)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rayon::prelude::*;
use touchdown::dynamics::{Direction, Mode, State, simulate};
use touchdown::scenario::ControlSpec;
use touchdown::{Scenario, simulate as simulate_scenario};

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

fn landing(c: &mut Criterion) {
    let scenario = Scenario::default();
    let gear = scenario.gear().unwrap();
    let settings = scenario.settings().unwrap();
    let mut group = c.benchmark_group("dynamics/landing");
    group.bench_function("reference_25kPa_1s", |b| {
        b.iter(|| simulate(black_box(&gear), black_box(&settings)).unwrap())
    });
    let inactive = scenario.inactive().gear().unwrap();
    group.bench_function("reference_inactive_1s", |b| {
        b.iter(|| simulate(black_box(&inactive), &settings).unwrap())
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

/// The grid serial and on two threads: with a design study's 10 ms history (the metrics come
/// from located events, not from the history) and with the default 1 ms history.
fn batch(c: &mut Criterion) {
    let peak = |s: &Scenario| {
        simulate_scenario(s)
            .map(|r| r.metrics.strut_force_max)
            .unwrap_or(f64::NAN)
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let mut group = c.benchmark_group("dynamics/batch_1000");
    group.sample_size(10);
    for (suffix, interval) in [("", 0.01), ("_1ms_history", 0.001)] {
        let scenarios = grid(interval);
        group.bench_function(format!("serial{suffix}"), |b| {
            b.iter(|| scenarios.iter().map(peak).sum::<f64>())
        });
        group.bench_function(format!("parallel_2_threads{suffix}"), |b| {
            b.iter(|| pool.install(|| scenarios.par_iter().map(peak).sum::<f64>()))
        });
    }
    group.finish();
}

criterion_group!(benches, rhs, landing, batch);
criterion_main!(benches);
