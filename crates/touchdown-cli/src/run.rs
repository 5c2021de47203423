//! `touchdown run`: one landing, its summary, history and plots, and the key figures printed.

use std::path::Path;

use touchdown::{Scenario, Simulation};
use touchdown_plot::thin;

use crate::common::{Common, Failure, load, pretty, print, warn};
use crate::output::Output;
use crate::report;

/// The most points a plotted curve keeps; a longer history is thinned for the plot only,
/// keeping every extremum ([`touchdown_plot::thin`]).
const PLOT_POINTS: usize = 4000;

/// Write a run's history into the output, then keep only a thinned copy for its plots.
pub fn write_history(output: &Output, name: &str, run: &mut Simulation) -> Result<(), Failure> {
    let mut file = output.create(name)?;
    report::write_history(run, file.writer()).map_err(|e| output.write_error(name, &e))?;
    output.finish(file)?;
    run.samples = thin(&run.samples, PLOT_POINTS);
    Ok(())
}

pub fn run(path: Option<&Path>, common: &Common) -> Result<(), Failure> {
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
        gear_plots(&[&scenario], &scenario.heading(&name), &[("", &sim)])?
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
        "touchdown run: {}, {} events, energy residual {:.1e}\n{}wrote {files} files to {}\n",
        scenario.heading(&name),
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

/// The plots of runs of `scenarios`, with their static gas-spring curve when they share one.
pub fn gear_plots(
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
    let mut svgs = touchdown_plot::runs::plots(name, runs, curve).map_err(Failure::failed)?;
    // The wheel's charts where every gear has one of the same radius.
    let radius = scenarios[0].spin_up.map(|w| w.rolling_radius);
    if let Some(r) = radius
        && scenarios
            .iter()
            .all(|s| s.spin_up.map(|w| w.rolling_radius) == Some(r))
    {
        svgs.extend(touchdown_plot::runs::spin_up_plots(name, runs, r).map_err(Failure::failed)?);
    }
    Ok(svgs)
}
