//! The valve's force solve: the Buckingham cubic across Bingham numbers by several solvers
//! (speed here, accuracy printed before the runs), and the valve forces per evaluation.

// Benchmarks set up known-good reference values.
#![allow(clippy::unwrap_used)]

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use touchdown::core::{Damper, Rheology};
use touchdown::rheology::{Bingham, Newtonian, buckingham_root};
use touchdown::valve::{MrValve, Orifice};
use touchdown_benches::{brent, newton_naive, reference_root, roots_cubic, trigonometric};

type Solver = (&'static str, fn(f64, f64) -> f64);

const SOLVERS: [Solver; 5] = [
    ("library", buckingham_root),
    ("trigonometric", trigonometric),
    ("roots_cubic", roots_cubic),
    ("roots_brent", brent),
    ("newton_naive", newton_naive),
];

/// Bingham numbers Bn = F_τ / F_μ of the sweep, with F_μ = 1 kN.
const BINGHAM: [f64; 7] = [1e-6, 1e-4, 1e-2, 1.0, 1e2, 1e4, 1e6];

/// Worst relative error of each solver against the exactly rounded root, over 2001 Bingham
/// numbers log-spaced in 1e-8 ..= 1e8; printed, and written to
/// `target/criterion/valve_accuracy.json` for the benchmark report, so each speed has its
/// accuracy beside it.
fn report_accuracy() {
    eprintln!(
        "\nvalve/bingham_root accuracy: worst relative error vs the exactly rounded root, Bn 1e-8..1e8"
    );
    let mut entries = Vec::new();
    for (name, solve) in SOLVERS {
        let mut worst: f64 = 0.0;
        for i in 0..=2000 {
            let bn = 10f64.powf(-8.0 + 16.0 * f64::from(i) / 2000.0);
            let (f_tau, f_mu) = (1.0e3 * bn, 1.0e3);
            let exact = reference_root(f_tau, f_mu);
            let err = ((solve(f_tau, f_mu) - exact) / exact).abs();
            worst = worst.max(if err.is_nan() { f64::INFINITY } else { err });
        }
        eprintln!("  {name:>14}: {worst:.2e}");
        entries.push(format!(
            "\"{name}\": {}",
            if worst.is_finite() {
                format!("{worst:e}")
            } else {
                "null".into()
            }
        ));
    }
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/criterion");
    if std::fs::create_dir_all(&dir).is_ok() {
        let _ = std::fs::write(
            dir.join("valve_accuracy.json"),
            format!("{{{}}}\n", entries.join(", ")),
        );
    }
}

fn bingham_root(c: &mut Criterion) {
    report_accuracy();
    let mut group = c.benchmark_group("valve/bingham_root");
    for (name, solve) in SOLVERS {
        for bn in BINGHAM {
            group.bench_with_input(
                BenchmarkId::new(name, format!("Bn={bn:e}")),
                &bn,
                |b, &bn| b.iter(|| solve(black_box(1.0e3 * bn), black_box(1.0e3))),
            );
        }
    }
    group.finish();
}

/// The seed's valve geometry with `fluid`.
fn seed_valve<R: Rheology>(fluid: R) -> MrValve<R> {
    MrValve::new(fluid, 0.0165, 0.024, 0.024, 0.0078, 0.05).unwrap()
}

fn valve_force(c: &mut Criterion) {
    let mut group = c.benchmark_group("valve/force");
    let bingham = seed_valve(Bingham::new(0.1).unwrap());
    let newtonian = seed_valve(Newtonian::new(0.1).unwrap());
    let orifice = Orifice::new(0.0165, 1.2e-3, 3.6e-4, 0.7, 850.0).unwrap();
    let boxed: Box<dyn Damper> = Box::new(bingham.clone());
    group.bench_function("mr_bingham_25kPa", |b| {
        b.iter(|| bingham.force(black_box(1.3), black_box(25.0e3)))
    });
    group.bench_function("mr_bingham_25kPa_boxed", |b| {
        b.iter(|| boxed.force(black_box(1.3), black_box(25.0e3)))
    });
    group.bench_function("mr_newtonian", |b| {
        b.iter(|| newtonian.force(black_box(1.3), black_box(25.0e3)))
    });
    group.bench_function("orifice", |b| {
        b.iter(|| orifice.force(black_box(1.3), black_box(0.0)))
    });
    group.finish();
}

// Short defaults for the many solver-by-Bn cases, set where `--warm-up-time` and
// `--measurement-time` on the command line still override them.
criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2));
    targets = bingham_root, valve_force
}
criterion_main!(benches);
