//! The `touchdown` command: simulate a landing scenario, compare laws or designs, run design
//! studies (sharded, on Slurm), certification cases and drop-test correlations, print the
//! default scenario.
//!
//! Exit status: 0 on success, 2 for bad input (file, TOML, values, output folder), 1 when the
//! solve itself fails or a result cannot be written, 3 when `certify` ran every case and one
//! fails. A closed stdout ends the command
//! quietly; files are written whole or not at all ([`output`]).

mod certify;
mod charts;
mod correlate;
mod merge;
mod output;
mod plot;
mod raster;
mod report;
mod slurm;
mod study_plots;
mod sweep;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use touchdown::scenario::ControlSpec;
use touchdown::{DEFAULT_SCENARIO, Scenario, Simulation};

use crate::charts::plots;
use crate::output::{Output, OutputError};
use crate::plot::thin;

/// The most points a plotted curve keeps; a longer history is thinned for the plot only,
/// keeping every extremum ([`plot::thin`]).
const PLOT_POINTS: usize = 4000;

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
        #[command(flatten)]
        common: Common,
    },
    /// With one scenario (or none: the default), the scenario with the field off (inactive)
    /// against the scenario as given and every `--control` law; with several, the designs
    /// side by side. A table of each metric (with the change from the first when there are
    /// two), and overlaid plots.
    Compare {
        /// Scenario files (TOML); the embedded default scenario if none.
        scenarios: Vec<PathBuf>,
        #[command(flatten)]
        common: Common,
        /// A further control law: the keys of a [control] table written inline, e.g.
        /// 'model = "skyhook", gain = 2e3', with an optional 'actuator = { ... }' of its own.
        /// Repeat for several. With one scenario only.
        #[arg(long = "control", value_name = "KEYS")]
        controls: Vec<String>,
        /// Also plot each run's strut load factor F_s / (m_u g) against its stroke over its
        /// total stroke (load-stroke-normalised.svg): gears of different sizes on one chart.
        #[arg(long)]
        normalised: bool,
    },
    /// Run a design study: every landing of STUDY.toml's axes, in parallel, into results.csv
    /// (one row per landing, in index order), study.json and plots.
    Sweep {
        /// The study file (TOML).
        study: PathBuf,
        #[command(flatten)]
        common: Common,
        /// Run only shard K of N (a contiguous range of the indices), as K/N.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        /// Continue a killed run of the same study (and shard) from its last complete row.
        #[arg(long)]
        resume: bool,
        /// No progress on stderr.
        #[arg(long)]
        quiet: bool,
        /// Write DIR/submit.sh, a Slurm job array of N shards and a merge that waits for them,
        /// instead of running the study here.
        #[arg(long, value_name = "N")]
        slurm: Option<u64>,
        /// With --slurm: also submit it (runs DIR/submit.sh, which calls sbatch).
        #[arg(long, requires = "slurm")]
        submit: bool,
        /// Exit 0 when the results are written and only landings failed (their rows say
        /// why); faults of input and output still exit non-zero. Slurm shards run so, so that
        /// the merge runs and reports the failures.
        #[arg(long)]
        allow_failed: bool,
    },
    /// Merge the shards of one study (folders written by `sweep --shard`) into OUT: the
    /// results one unsharded run writes.
    Merge {
        /// The output folder, replaced as a whole.
        out: PathBuf,
        /// The shards' folders.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
    },
    /// Run the landing cases of certification rules (CS-25 or 14 CFR 23) for a gear, each as a
    /// landing and on the drop-test rig, into certify.json, certify.md and plots. Exit status
    /// 3 if a case fails.
    Certify {
        /// The certification file (TOML).
        file: PathBuf,
        /// Output folder, replaced as a whole.
        #[arg(long, default_value = "touchdown-certify")]
        out: PathBuf,
        /// Write no plots.
        #[arg(long)]
        no_plots: bool,
    },
    /// A measured drop (CSV: time and any of stroke, tyre_force, strut_force,
    /// upper_acceleration, upper_displacement) against the simulated one: peak and RMS errors,
    /// overlaid plots, and with --fit the named scenario keys identified by least squares.
    Correlate {
        /// The measured drop (CSV, units in the header as `stroke [mm]` or by --unit).
        measured: PathBuf,
        /// The scenario of the drop; the embedded default if omitted.
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// Keys to identify, comma-separated, each as section.key or section.key=LOWER:UPPER
        /// (default bounds: half and twice the scenario's value).
        #[arg(long, value_name = "KEY,...", value_delimiter = ',')]
        fit: Vec<String>,
        /// A channel's unit, as CHANNEL=UNIT (time: s, ms; lengths: m, mm, in; forces: N,
        /// kN, lbf; acceleration: m/s^2, g). Repeat for several.
        #[arg(long = "unit", value_name = "CHANNEL=UNIT")]
        units: Vec<String>,
        #[command(flatten)]
        common: Common,
    },
    /// Print the default scenario as a commented TOML file to start from.
    Scenario,
}

/// What every simulating command takes.
#[derive(clap::Args)]
struct Common {
    /// Output folder, replaced as a whole.
    #[arg(long, default_value = "touchdown-out")]
    out: PathBuf,
    /// Override a key of the scenario, as section.key=value (the value in TOML; a bare word
    /// is a string). Repeat for several.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Write no plots.
    #[arg(long)]
    no_plots: bool,
}

impl Common {
    fn overrides(&self) -> Result<Vec<touchdown::scenario::Override>, Failure> {
        self.sets
            .iter()
            .map(|s| s.parse().map_err(Failure::from))
            .collect()
    }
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

    fn failed(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
            status: 1,
        }
    }
}

impl From<touchdown::Error> for Failure {
    fn from(e: touchdown::Error) -> Self {
        Self {
            status: if e.is_input() { 2 } else { 1 },
            message: e.to_string(),
        }
    }
}

impl From<OutputError> for Failure {
    fn from(e: OutputError) -> Self {
        Self {
            status: if e.input { 2 } else { 1 },
            message: e.message,
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run { scenario, common } => run(scenario.as_deref(), &common),
        Command::Compare {
            scenarios,
            common,
            controls,
            normalised,
        } => compare(&scenarios, &common, &controls, normalised),
        Command::Sweep {
            study,
            common,
            shard,
            resume,
            quiet,
            slurm,
            submit,
            allow_failed,
        } => match slurm {
            Some(n) => slurm::write(&study, &common, n, submit),
            None => common.overrides().and_then(|overrides| {
                let shard = shard.as_deref().map(sweep::parse_shard).transpose()?;
                sweep::sweep(&sweep::SweepArgs {
                    study: &study,
                    out: &common.out,
                    overrides: &overrides,
                    shard,
                    resume,
                    quiet,
                    no_plots: common.no_plots,
                    allow_failed,
                })
            }),
        },
        Command::Merge { out, shards } => merge::merge(&out, &shards),
        Command::Certify {
            file,
            out,
            no_plots,
        } => certify::certify(&file, &out, no_plots),
        Command::Correlate {
            measured,
            scenario,
            fit,
            units,
            common,
        } => correlate::correlate(&correlate::CorrelateArgs {
            measured: &measured,
            scenario: scenario.as_deref(),
            fit: &fit,
            units: &units,
            common: &common,
        }),
        Command::Scenario => print(DEFAULT_SCENARIO),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            // Nothing more can be done if stderr is closed too.
            let _ = writeln!(std::io::stderr(), "touchdown: {}", f.message);
            ExitCode::from(f.status)
        }
    }
}

/// Write `text` to stdout. A closed pipe (`| head`) ends the command quietly, as the reader
/// wanted no more; any other failure (a full disk) is an error.
fn print(text: &str) -> Result<(), Failure> {
    let mut out = std::io::stdout().lock();
    // The standard library drops writes to a stdout that is not open (EBADF) without a word;
    // a command that prints nothing must not claim success.
    #[cfg(unix)]
    {
        use rustix::fs::{OFlags, fcntl_getfl};
        match fcntl_getfl(&out) {
            Ok(flags) if (flags & OFlags::ACCMODE) == OFlags::RDONLY => {
                return Err(Failure::failed(
                    "cannot write to stdout: it is open for reading only",
                ));
            }
            Ok(_) => {}
            Err(e) => {
                return Err(Failure::failed(format!(
                    "cannot write to stdout: {}",
                    std::io::Error::from(e)
                )));
            }
        }
    }
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(Failure::failed(format!("cannot write to stdout: {e}"))),
    }
}

/// The scenario with `overrides`, and a name for it.
fn load(
    path: Option<&Path>,
    overrides: &[touchdown::scenario::Override],
) -> Result<(Scenario, String), Failure> {
    match path {
        None if overrides.is_empty() => Ok((Scenario::embedded()?, "default".to_string())),
        None => Ok((
            Scenario::from_toml_with(DEFAULT_SCENARIO, overrides)?,
            "default".to_string(),
        )),
        Some(p) => Ok((Scenario::load_with(p, overrides)?, p.display().to_string())),
    }
}

/// Write a run's history into the output, then keep only a thinned copy for its plots.
fn write_history(output: &Output, name: &str, run: &mut Simulation) -> Result<(), Failure> {
    let mut file = output.create(name)?;
    report::write_history(run, file.writer()).map_err(|e| output.write_error(name, &e))?;
    output.finish(file)?;
    run.samples = thin(&run.samples, PLOT_POINTS);
    Ok(())
}

fn run(path: Option<&Path>, common: &Common) -> Result<(), Failure> {
    let out = common.out.as_path();
    let (scenario, name) = load(path, &common.overrides()?)?;
    let output = Output::open(out)?;
    let (settings, gear) = scenario.build()?;
    // A failed solve still writes what it had, for diagnosis, then exits 1.
    let (mut sim, failure) = touchdown::dynamics::simulate_to_failure(&gear, &settings)
        .map_err(touchdown::Error::from)?;
    let failure = failure.map(|e| Failure::from(touchdown::Error::from(e)));
    let error = failure.as_ref().map(|f| f.message.as_str());
    let summary = report::summary_of(&sim, &name, &scenario, error);
    output.write("summary.json", pretty(&summary)?.as_bytes())?;
    write_history(&output, "history.csv", &mut sim)?;
    let plots = if common.no_plots {
        Vec::new()
    } else {
        gear_plots(&[&scenario], &name, &[("", &sim)])?
    };
    for (file, svg) in &plots {
        output.write(file, svg.as_bytes())?;
    }
    let files = plots.len() + 2;
    output.commit()?;
    if let Some(failure) = failure {
        // The message is the solve's, as the Python package raises it; summary.json's status
        // says the output holds the landing up to the failure.
        return Err(failure);
    }
    let header = vec![
        "metric".to_string(),
        "value".to_string(),
        "unit".to_string(),
    ];
    let mut rows: Vec<Vec<String>> = report::metric_rows(&sim.metrics)
        .into_iter()
        .map(|(_, label, unit, v)| {
            vec![
                label.to_string(),
                report::table_figure(v, unit),
                report::table_unit(unit).0.to_string(),
            ]
        })
        .collect();
    rows.push(stop_row("bottomed", sim.metrics.bottomed));
    rows.push(stop_row("topped out", sim.metrics.topped_out));
    print(&format!(
        "touchdown run: {name}, {} events, energy residual {:.1e}\n{}wrote {files} files to {}\n",
        sim.events.len(),
        sim.metrics.energy_residual_max,
        report::table(&header, &rows),
        out.display()
    ))?;
    warn(&report::warning_lines("", &sim));
    Ok(())
}

/// A table row for a stop flag.
fn stop_row(label: &str, flag: bool) -> Vec<String> {
    vec![label.to_string(), report::yes_no(flag), "-".to_string()]
}

/// Warnings go to stderr, after the table; a closed stderr loses them silently, as it
/// would lose an error.
fn warn(lines: &str) {
    let _ = std::io::stderr().write_all(lines.as_bytes());
}

fn compare(
    paths: &[PathBuf],
    common: &Common,
    controls: &[String],
    normalised: bool,
) -> Result<(), Failure> {
    let out = common.out.as_path();
    let overrides = common.overrides()?;
    let designs_compared = paths.len() >= 2;
    let (name, variants, labels) = if designs_compared {
        if !controls.is_empty() {
            return Err(Failure::input(
                "--control compares laws on one scenario; give one scenario file, or none",
            ));
        }
        designs(paths, &overrides)?
    } else {
        laws(paths.first().map(PathBuf::as_path), &overrides, controls)?
    };
    // Build every variant before simulating any, so bad input fails fast.
    for v in &variants {
        v.gear()?;
    }
    let output = Output::open(out)?;
    // One landing at a time: each history goes to its file and only a thinned copy stays,
    // so memory does not grow with the number of laws.
    let mut runs = Vec::with_capacity(variants.len());
    for (i, v) in variants.iter().enumerate() {
        let mut run = touchdown::simulate(v)?;
        write_history(&output, &format!("history-{i}.csv"), &mut run)?;
        runs.push(run);
    }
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
        row.extend(values.iter().map(|v| report::table_figure(*v, unit)));
        if two_way {
            row.push(percent(report::change(values[0], values[1])));
        }
        row.push(report::table_unit(unit).0.to_string());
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
    for (label, flag) in [
        (
            "bottomed",
            runs.iter().map(|r| r.metrics.bottomed).collect::<Vec<_>>(),
        ),
        (
            "topped out",
            runs.iter().map(|r| r.metrics.topped_out).collect(),
        ),
    ] {
        let mut row = vec![label.to_string()];
        row.extend(flag.into_iter().map(report::yes_no));
        if two_way {
            row.push("-".to_string());
        }
        row.push("-".to_string());
        rows.push(row);
    }

    // Each run's summary names its own scenario: its file when designs are compared.
    let scenario_name = |i: usize| match paths.get(i) {
        Some(p) if designs_compared => p.display().to_string(),
        _ => name.clone(),
    };
    let entries: Vec<serde_json::Value> = runs
        .iter()
        .zip(&labels)
        .zip(&variants)
        .enumerate()
        .map(|(i, ((run, label), v))| {
            let mut summary = report::summary(run, &scenario_name(i), v);
            summary["label"] = serde_json::json!(label);
            summary["control"] = serde_json::to_value(v.control).unwrap_or_default();
            summary["actuator"] = serde_json::to_value(v.actuator).unwrap_or_default();
            summary["rebound_speed"] = serde_json::json!(report::rebound_speed(&run.metrics));
            summary["change_percent"] = report::changes(base, &run.metrics);
            summary
        })
        .collect();
    let mut document = serde_json::json!({ "scenario": name, "runs": entries });
    if two_way {
        // The field off against on is the seed's comparison; two designs are their files.
        if !designs_compared {
            document["inactive"] = report::summary(&runs[0], &name, &variants[0]);
            document["semi_active"] = report::summary(&runs[1], &name, &variants[1]);
        }
        document["change_percent"] = report::changes(base, &runs[1].metrics);
        document["change_of"] = serde_json::json!(format!("{} against {}", labels[1], labels[0]));
    }
    output.write("compare.json", pretty(&document)?.as_bytes())?;
    let labelled: Vec<(&str, &Simulation)> =
        labels.iter().map(String::as_str).zip(runs.iter()).collect();
    let plots = if common.no_plots {
        Vec::new()
    } else {
        let scenarios: Vec<&Scenario> = variants.iter().collect();
        let mut svgs = gear_plots(&scenarios, &name, &labelled)?;
        if normalised {
            let sized: Vec<_> = labelled
                .iter()
                .zip(&variants)
                .map(|(&(label, run), v)| {
                    let weight = v.aircraft.upper_mass * v.aircraft.gravity;
                    (label, run, v.gas.stroke, weight)
                })
                .collect();
            svgs.push(crate::charts::normalised_load_stroke(&name, &sized)?);
        }
        svgs
    };
    for (file, svg) in &plots {
        output.write(file, svg.as_bytes())?;
    }
    let files = plots.len() + runs.len() + 1;
    output.commit()?;
    print(&format!(
        "touchdown compare: {name}\n{}wrote {files} files to {}\n",
        report::table(&header, &rows),
        out.display()
    ))?;
    let lines: String = labels
        .iter()
        .zip(&runs)
        .map(|(label, run)| report::warning_lines(label, run))
        .collect();
    warn(&lines);
    Ok(())
}

/// The plots of runs of `scenarios`, with their static gas-spring curve when they share one.
fn gear_plots(
    scenarios: &[&Scenario],
    name: &str,
    runs: &[(&str, &Simulation)],
) -> Result<Vec<(String, String)>, Failure> {
    use touchdown::core::GasSpring;
    let gear = scenarios[0].gear()?;
    let gas = |s: f64| gear.gas().force(s);
    let shared = scenarios.iter().all(|s| s.gas == scenarios[0].gas);
    let curve: Option<(&dyn Fn(f64) -> f64, f64)> =
        shared.then_some((&gas as &dyn Fn(f64) -> f64, gear.stroke_limit()));
    let mut svgs = plots(name, runs, curve)?;
    // The wheel's charts where every gear has one of the same radius.
    let radius = scenarios[0].spin_up.map(|w| w.rolling_radius);
    if let Some(r) = radius
        && scenarios
            .iter()
            .all(|s| s.spin_up.map(|w| w.rolling_radius) == Some(r))
    {
        svgs.extend(crate::charts::spin_up_plots(name, runs, r)?);
    }
    Ok(svgs)
}

/// The laws compared on one scenario: inactive, as given, and each `--control` law.
fn laws(
    path: Option<&Path>,
    overrides: &[touchdown::scenario::Override],
    controls: &[String],
) -> Result<(String, Vec<Scenario>, Vec<String>), Failure> {
    let (scenario, name) = load(path, overrides)?;
    let mut variants = vec![scenario.inactive(), scenario.clone()];
    for text in controls {
        let (control, actuator) = ControlSpec::from_inline(text)?;
        variants.push(scenario.with_control(control, actuator));
    }
    let labels = variants
        .iter()
        .enumerate()
        .map(|(i, v)| {
            if i == 0 {
                "inactive".to_string()
            } else {
                v.control_label()
            }
        })
        .collect();
    Ok((name, variants, labels))
}

/// Designs side by side: each file as given, labelled by its name.
fn designs(
    paths: &[PathBuf],
    overrides: &[touchdown::scenario::Override],
) -> Result<(String, Vec<Scenario>, Vec<String>), Failure> {
    let mut variants = Vec::new();
    let mut labels: Vec<String> = Vec::new();
    for p in paths {
        variants.push(load(Some(p), overrides)?.0);
        let stem = p.file_stem().map_or_else(
            || p.display().to_string(),
            |s| s.to_string_lossy().into_owned(),
        );
        let label = if labels.contains(&stem) {
            p.display().to_string()
        } else {
            stem
        };
        labels.push(label);
    }
    Ok((labels.join(" vs "), variants, labels))
}

fn pretty(v: &serde_json::Value) -> Result<String, Failure> {
    serde_json::to_string_pretty(v)
        .map(|s| s + "\n")
        .map_err(|e| Failure::failed(e.to_string()))
}
