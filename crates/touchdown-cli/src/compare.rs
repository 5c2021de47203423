//! `touchdown compare`: laws on one scenario (the field off, as given, each `--control`) or
//! designs side by side: a table of every metric, compare.json, the histories and overlaid
//! plots.

use std::path::{Path, PathBuf};

use touchdown::scenario::ControlSpec;
use touchdown::{Scenario, Simulation};

use crate::common::{Common, Failure, load, pretty, print, warn};
use crate::output::Output;
use crate::report;
use crate::run::{gear_plots, write_history};

pub fn compare(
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
    // Every run's rows, by key: a run without a metric (no `[spin_up]`) shows `-` in its row.
    let all_rows: Vec<_> = runs
        .iter()
        .map(|r| report::metric_rows(&r.metrics))
        .collect();
    let longest = all_rows
        .iter()
        .max_by_key(|rows| rows.len())
        .cloned()
        .unwrap_or_default();
    for (key, label, unit, _) in longest {
        let values: Vec<Option<f64>> = all_rows
            .iter()
            .map(|rows| rows.iter().find(|r| r.0 == key).and_then(|r| r.3))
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
            svgs.push(
                touchdown_plot::runs::normalised_load_stroke(&name, &sized)
                    .map_err(Failure::failed)?,
            );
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

/// The laws compared on one scenario: inactive, as given, and each `--control` law.
fn laws(
    path: Option<&Path>,
    overrides: &[touchdown::scenario::Override],
    controls: &[String],
) -> Result<(String, Vec<Scenario>, Vec<String>), Failure> {
    let (scenario, name) = load(path, overrides)?;
    let name = scenario.heading(&name);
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
    let labels = distinct(labels, &variants);
    Ok((name, variants, labels))
}

/// The control and actuator keys of a run as `key = value` texts, flattened.
fn law_keys(v: &Scenario) -> Vec<(String, String)> {
    fn flatten(prefix: &str, value: &serde_json::Value, out: &mut Vec<(String, String)>) {
        match value {
            serde_json::Value::Object(t) => {
                for (k, v) in t {
                    flatten(&format!("{prefix}.{k}"), v, out);
                }
            }
            other => out.push((prefix.to_string(), other.to_string())),
        }
    }
    let mut out = Vec::new();
    for (section, value) in [
        ("control", serde_json::to_value(v.control).ok()),
        (
            "actuator",
            v.actuator.and_then(|a| serde_json::to_value(a).ok()),
        ),
    ] {
        if let Some(value) = value {
            flatten(section, &value, &mut out);
        }
    }
    out
}

/// Labels made distinct: where runs share a label, each names the keys of its law in which
/// they differ (`skyhook, 1000 Hz (control.gain = 300000.0)`).
fn distinct(labels: Vec<String>, variants: &[Scenario]) -> Vec<String> {
    let keys: Vec<Vec<(String, String)>> = variants.iter().map(law_keys).collect();
    labels
        .iter()
        .enumerate()
        .map(|(i, label)| {
            let same: Vec<usize> = (0..labels.len()).filter(|&j| labels[j] == *label).collect();
            if same.len() < 2 {
                return label.clone();
            }
            let value = |j: usize, key: &str| {
                keys[j]
                    .iter()
                    .find(|(k, _)| k == key)
                    .map(|(_, v)| v.clone())
            };
            let differing: Vec<String> = keys[i]
                .iter()
                .filter(|(k, v)| same.iter().any(|&j| value(j, k).as_ref() != Some(v)))
                .map(|(k, v)| format!("{k} = {v}"))
                .collect();
            if differing.is_empty() {
                format!("{label} (#{})", i + 1)
            } else {
                format!("{label} ({})", differing.join(", "))
            }
        })
        .collect()
}

/// Designs side by side: each file as given, labelled by its title or else its name.
fn designs(
    paths: &[PathBuf],
    overrides: &[touchdown::scenario::Override],
) -> Result<(String, Vec<Scenario>, Vec<String>), Failure> {
    let mut variants = Vec::new();
    let mut labels: Vec<String> = Vec::new();
    for p in paths {
        let variant = load(Some(p), overrides)?.0;
        let stem = p.file_stem().map_or_else(
            || p.display().to_string(),
            |s| s.to_string_lossy().into_owned(),
        );
        let stem = variant.heading(&stem);
        variants.push(variant);
        let label = if labels.contains(&stem) {
            p.display().to_string()
        } else {
            stem
        };
        labels.push(label);
    }
    Ok((labels.join(" vs "), variants, labels))
}
