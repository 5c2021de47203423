//! The `touchdown` command: simulate a landing scenario, compare the inactive and the
//! semi-active strut, print the default scenario.
//!
//! Exit status: 0 on success, 2 for bad input (file, TOML, values, output folder), 1 when the
//! solve itself fails.

mod output;
mod plot;
mod report;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use touchdown::{DEFAULT_SCENARIO, Scenario, Simulation};

use crate::output::Bundle;
use crate::plot::{Curve, chart, series};

#[derive(Parser)]
#[command(
    name = "touchdown",
    version,
    about = "Touchdown of a landing gear with an MR-valve shock strut"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate a scenario (the embedded default without a file); write summary.json,
    /// history.csv and SVG plots, and print the key figures.
    Run {
        /// Scenario file (TOML); the embedded default scenario if omitted.
        scenario: Option<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "touchdown-out")]
        out: PathBuf,
    },
    /// The scenario with the field off (inactive) against the scenario as given: a table of
    /// each metric, both values and the change, and overlaid plots.
    Compare {
        /// Scenario file (TOML); the embedded default scenario if omitted.
        scenario: Option<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "touchdown-out")]
        out: PathBuf,
    },
    /// Print the default scenario as a commented TOML file to start from.
    Scenario,
}

/// A failure and the exit status it maps to.
struct Failure {
    message: String,
    status: u8,
}

impl Failure {
    fn input(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
            status: 2,
        }
    }
}

impl From<touchdown::Error> for Failure {
    fn from(e: touchdown::Error) -> Self {
        let status = if matches!(e, touchdown::Error::Solve(_)) {
            1
        } else {
            2
        };
        Self {
            message: e.to_string(),
            status,
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run { scenario, out } => run(scenario.as_deref(), &out),
        Command::Compare { scenario, out } => compare(scenario.as_deref(), &out),
        Command::Scenario => {
            print!("{DEFAULT_SCENARIO}");
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("touchdown: {}", f.message);
            ExitCode::from(f.status)
        }
    }
}

/// The scenario and a name for it.
fn load(path: Option<&Path>) -> Result<(Scenario, String), Failure> {
    match path {
        None => Ok((Scenario::default(), "default".to_string())),
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| {
                Failure::input(format!("cannot read scenario {}: {e}", p.display()))
            })?;
            let scenario = Scenario::from_toml(&text)
                .map_err(|e| Failure::input(format!("{}: {e}", p.display())))?;
            Ok((scenario, p.display().to_string()))
        }
    }
}

fn simulate(scenario: &Scenario) -> Result<Simulation, Failure> {
    Ok(touchdown::simulate(scenario)?)
}

fn run(path: Option<&Path>, out: &Path) -> Result<(), Failure> {
    let (scenario, name) = load(path)?;
    let sim = simulate(&scenario)?;
    let mut bundle = Bundle::new();
    let summary = report::summary(&sim, &name);
    bundle.add("summary.json", pretty(&summary)?);
    bundle.add(
        "history.csv",
        report::history(&sim).map_err(Failure::input)?,
    );
    for (file, svg) in plots(&[("", &sim)])? {
        bundle.add(&file, svg);
    }
    let written = bundle.write(out).map_err(Failure::input)?;
    let header = vec![
        "metric".to_string(),
        "value".to_string(),
        "unit".to_string(),
    ];
    let rows: Vec<Vec<String>> = report::metric_rows(&sim.metrics)
        .into_iter()
        .map(|(_, label, unit, v)| vec![label.to_string(), report::figure(v), unit.to_string()])
        .collect();
    println!(
        "touchdown run: {name}, {} events, energy residual {:.1e}",
        sim.events.len(),
        sim.metrics.energy_residual_max
    );
    print!("{}", report::table(&header, &rows));
    println!("wrote {} files to {}", written.len(), out.display());
    Ok(())
}

fn compare(path: Option<&Path>, out: &Path) -> Result<(), Failure> {
    let (scenario, name) = load(path)?;
    let inactive = simulate(&scenario.inactive())?;
    let active = simulate(&scenario)?;
    let label = control_label(&scenario);
    let header = vec![
        "metric".to_string(),
        "inactive".to_string(),
        label.clone(),
        "change".to_string(),
        "unit".to_string(),
    ];
    let mut rows = Vec::new();
    let mut changes = serde_json::Map::new();
    for ((key, label_m, unit, a), (_, _, _, b)) in report::metric_rows(&inactive.metrics)
        .into_iter()
        .zip(report::metric_rows(&active.metrics))
    {
        let change = match (a, b) {
            (Some(a), Some(b)) if a != 0.0 => Some(100.0 * (b - a) / a.abs()),
            _ => None,
        };
        changes.insert(key.to_string(), serde_json::json!(change));
        rows.push(vec![
            label_m.to_string(),
            report::figure(a),
            report::figure(b),
            change.map_or("-".to_string(), |c| format!("{c:+.1} %")),
            unit.to_string(),
        ]);
    }
    let summary = serde_json::json!({
        "scenario": name,
        "inactive": report::summary(&inactive, &name),
        "semi_active": report::summary(&active, &name),
        "change_percent": changes,
    });
    let mut bundle = Bundle::new();
    bundle.add("compare.json", pretty(&summary)?);
    bundle.add(
        "inactive-history.csv",
        report::history(&inactive).map_err(Failure::input)?,
    );
    bundle.add(
        "semi-active-history.csv",
        report::history(&active).map_err(Failure::input)?,
    );
    for (file, svg) in plots(&[("inactive", &inactive), (&label, &active)])? {
        bundle.add(&file, svg);
    }
    let written = bundle.write(out).map_err(Failure::input)?;
    println!("touchdown compare: {name}");
    print!("{}", report::table(&header, &rows));
    println!("wrote {} files to {}", written.len(), out.display());
    Ok(())
}

fn control_label(s: &Scenario) -> String {
    match (s.control.model, s.control.yield_stress) {
        (touchdown::scenario::ControlModel::Constant, Some(tau)) => format!("{:.0} kPa", tau / 1e3),
        (model, _) => format!("{model:?}").to_lowercase(),
    }
}

fn pretty(v: &serde_json::Value) -> Result<String, Failure> {
    serde_json::to_string_pretty(v)
        .map(|s| s + "\n")
        .map_err(|e| Failure::input(e.to_string()))
}

/// The four charts of one or several labelled runs: displacements, velocities, forces
/// against time, and strut force against stroke.
fn plots(runs: &[(&str, &Simulation)]) -> Result<Vec<(String, String)>, Failure> {
    let tag = |run: &str, what: &str| {
        if run.is_empty() {
            what.to_string()
        } else {
            format!("{what} ({run})")
        }
    };
    let single = runs.len() == 1;
    let mut displacements = Vec::new();
    let mut velocities = Vec::new();
    let mut forces = Vec::new();
    let mut load_stroke = Vec::new();
    for (name, run) in runs {
        displacements.push(series(
            run,
            &tag(name, "upper x_u"),
            |s| s.time,
            |s| s.upper_displacement,
        ));
        if single {
            displacements.push(series(
                run,
                "lower x_l",
                |s| s.time,
                |s| s.lower_displacement,
            ));
            displacements.push(series(run, "stroke s", |s| s.time, |s| s.stroke));
        }
        velocities.push(series(
            run,
            &tag(name, "upper ẋ_u"),
            |s| s.time,
            |s| s.upper_velocity,
        ));
        if single {
            velocities.push(series(run, "lower ẋ_l", |s| s.time, |s| s.lower_velocity));
            velocities.push(series(run, "stroke rate ṡ", |s| s.time, |s| s.stroke_rate));
        }
        forces.push(series(
            run,
            &tag(name, "strut F_s"),
            |s| s.time,
            |s| s.strut_force,
        ));
        forces.push(series(
            run,
            &tag(name, "tyre F_t"),
            |s| s.time,
            |s| s.tyre_force,
        ));
        if single {
            forces.push(series(run, "gas F_g", |s| s.time, |s| s.gas_force));
            forces.push(series(
                run,
                "hydraulic F_h",
                |s| s.time,
                |s| s.hydraulic_force,
            ));
        }
        load_stroke.push(first_stroke_curve(run, &tag(name, "strut force")));
    }
    let render = |file: &str, title: &str, x: &str, y: &str, curves: &[Curve]| {
        chart(title, x, y, curves)
            .map(|svg| (file.to_string(), svg))
            .map_err(|e| Failure::input(format!("plot {file}: {e}")))
    };
    Ok(vec![
        render(
            "displacements.svg",
            "Displacements (positive down)",
            "time [s]",
            "displacement [m]",
            &displacements,
        )?,
        render(
            "velocities.svg",
            "Velocities (positive down)",
            "time [s]",
            "velocity [m/s]",
            &velocities,
        )?,
        render("forces.svg", "Forces", "time [s]", "force [N]", &forces)?,
        render(
            "load-stroke.svg",
            "Load-stroke diagram",
            "stroke [m]",
            "strut force [N]",
            &load_stroke,
        )?,
    ])
}

/// Strut force against stroke over the whole run (the load-stroke loop).
fn first_stroke_curve(run: &Simulation, label: &str) -> Curve {
    series(run, label, |s| s.stroke, |s| s.strut_force)
}
