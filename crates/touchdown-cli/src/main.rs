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
use crate::plot::{chart, series};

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
    /// The scenario with the field off (inactive) against the scenario as given, and against
    /// every `--control` law: a table of each metric side by side (with the change from the
    /// inactive strut when there are two), and overlaid plots.
    Compare {
        /// Scenario file (TOML); the embedded default scenario if omitted.
        scenario: Option<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "touchdown-out")]
        out: PathBuf,
        /// A further control law: the keys of a [control] table written inline, e.g.
        /// 'model = "skyhook", gain = 2e3'. Repeat for several.
        #[arg(long = "control", value_name = "KEYS")]
        controls: Vec<String>,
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
        Command::Compare {
            scenario,
            out,
            controls,
        } => compare(scenario.as_deref(), &out, &controls),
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

fn compare(path: Option<&Path>, out: &Path, controls: &[String]) -> Result<(), Failure> {
    let (scenario, name) = load(path)?;
    let mut variants = vec![scenario.inactive(), scenario.clone()];
    for text in controls {
        let control = touchdown::scenario::ControlSpec::from_inline(text)?;
        variants.push(Scenario {
            control,
            ..scenario.clone()
        });
    }
    // Build every variant before simulating any, so bad input fails fast.
    for v in &variants {
        v.gear()?;
    }
    let labels: Vec<String> = variants
        .iter()
        .enumerate()
        .map(|(i, v)| {
            if i == 0 {
                "inactive".to_string()
            } else {
                v.control.label()
            }
        })
        .collect();
    let runs = touchdown::simulate_batch(&variants, |r| r)
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?;
    let base = &runs[0].metrics;
    let two_way = runs.len() == 2;
    let mut header = vec!["metric".to_string()];
    header.extend(labels.iter().cloned());
    if two_way {
        header.push("change".to_string());
    }
    header.push("unit".to_string());
    let percent = |c: Option<f64>| c.map_or("-".to_string(), |c| format!("{c:+.1} %"));
    let mut rows = Vec::new();
    for (i, (_, label, unit, _)) in report::metric_rows(base).into_iter().enumerate() {
        let values: Vec<Option<f64>> = runs
            .iter()
            .map(|r| report::metric_rows(&r.metrics)[i].3)
            .collect();
        let mut row = vec![label.to_string()];
        row.extend(values.iter().map(|v| report::figure(*v)));
        if two_way {
            row.push(percent(report::change(values[0], values[1])));
        }
        row.push(unit.to_string());
        rows.push(row);
    }
    let speeds: Vec<f64> = runs
        .iter()
        .map(|r| report::rebound_speed(&r.metrics))
        .collect();
    let mut rebound = vec!["rebound speed".to_string()];
    rebound.extend(speeds.iter().map(|v| report::figure(Some(*v))));
    if two_way {
        rebound.push(percent(report::change(Some(speeds[0]), Some(speeds[1]))));
    }
    rebound.push("m/s".to_string());
    rows.push(rebound);

    let entries: Vec<serde_json::Value> = runs
        .iter()
        .zip(&labels)
        .zip(&variants)
        .map(|((run, label), v)| {
            let mut summary = report::summary(run, &name);
            summary["label"] = serde_json::json!(label);
            summary["control"] = serde_json::to_value(v.control).unwrap_or_default();
            summary["rebound_speed"] = serde_json::json!(report::rebound_speed(&run.metrics));
            summary["change_percent"] = report::changes(base, &run.metrics);
            summary
        })
        .collect();
    let mut document = serde_json::json!({ "scenario": name, "runs": entries });
    if two_way {
        document["inactive"] = report::summary(&runs[0], &name);
        document["semi_active"] = report::summary(&runs[1], &name);
        document["change_percent"] = report::changes(base, &runs[1].metrics);
    }
    let mut bundle = Bundle::new();
    bundle.add("compare.json", pretty(&document)?);
    for (i, run) in runs.iter().enumerate() {
        bundle.add(
            &format!("history-{i}.csv"),
            report::history(run).map_err(Failure::input)?,
        );
    }
    let labelled: Vec<(&str, &Simulation)> =
        labels.iter().map(String::as_str).zip(runs.iter()).collect();
    for (file, svg) in plots(&labelled)? {
        bundle.add(&file, svg);
    }
    let written = bundle.write(out).map_err(Failure::input)?;
    println!("touchdown compare: {name}");
    print!("{}", report::table(&header, &rows));
    println!("wrote {} files to {}", written.len(), out.display());
    Ok(())
}

fn pretty(v: &serde_json::Value) -> Result<String, Failure> {
    serde_json::to_string_pretty(v)
        .map(|s| s + "\n")
        .map_err(|e| Failure::input(e.to_string()))
}

/// A quantity of a sample, for plotting.
type Quantity = fn(&touchdown::dynamics::Sample) -> f64;

/// One chart: file, title, axis labels, x quantity, the curves drawn for every run and the
/// curves drawn only when there is a single run.
struct ChartSpec {
    file: &'static str,
    title: &'static str,
    x_label: &'static str,
    y_label: &'static str,
    x: Quantity,
    every_run: &'static [(&'static str, Quantity)],
    single_run: &'static [(&'static str, Quantity)],
}

const CHARTS: [ChartSpec; 4] = [
    ChartSpec {
        file: "displacements.svg",
        title: "Displacements (positive down)",
        x_label: "time [s]",
        y_label: "displacement [m]",
        x: |s| s.time,
        every_run: &[("upper x_u", |s| s.upper_displacement)],
        single_run: &[
            ("lower x_l", |s| s.lower_displacement),
            ("stroke s", |s| s.stroke),
        ],
    },
    ChartSpec {
        file: "velocities.svg",
        title: "Velocities (positive down)",
        x_label: "time [s]",
        y_label: "velocity [m/s]",
        x: |s| s.time,
        every_run: &[("upper v_u", |s| s.upper_velocity)],
        single_run: &[
            ("lower v_l", |s| s.lower_velocity),
            ("stroke rate", |s| s.stroke_rate),
        ],
    },
    ChartSpec {
        file: "forces.svg",
        title: "Forces",
        x_label: "time [s]",
        y_label: "force [N]",
        x: |s| s.time,
        every_run: &[
            ("strut F_s", |s| s.strut_force),
            ("tyre F_t", |s| s.tyre_force),
        ],
        single_run: &[
            ("gas F_g", |s| s.gas_force),
            ("hydraulic F_h", |s| s.hydraulic_force),
        ],
    },
    ChartSpec {
        file: "load-stroke.svg",
        title: "Load-stroke diagram",
        x_label: "stroke [m]",
        y_label: "strut force [N]",
        x: |s| s.stroke,
        every_run: &[("strut force", |s| s.strut_force)],
        single_run: &[],
    },
];

/// The charts of one or several labelled runs: displacements, velocities, forces against
/// time, and strut force against stroke (the load-stroke loop).
fn plots(runs: &[(&str, &Simulation)]) -> Result<Vec<(String, String)>, Failure> {
    let single = runs.len() == 1;
    CHARTS
        .iter()
        .map(|spec| {
            let mut curves = Vec::new();
            for (name, run) in runs {
                for (what, y) in spec.every_run {
                    let label = if name.is_empty() {
                        what.to_string()
                    } else {
                        format!("{what} ({name})")
                    };
                    curves.push(series(run, &label, spec.x, y));
                }
                if single {
                    curves.extend(
                        spec.single_run
                            .iter()
                            .map(|(what, y)| series(run, what, spec.x, y)),
                    );
                }
            }
            chart(spec.title, spec.x_label, spec.y_label, &curves)
                .map(|svg| (spec.file.to_string(), svg))
                .map_err(|e| Failure::input(format!("plot {}: {e}", spec.file)))
        })
        .collect()
}
