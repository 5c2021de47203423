//! `touchdown certify`: the rules' landing cases, each as a landing and on the drop-test rig,
//! into `certify.json`, a `certify.md` report and plots per case.

use std::fmt::Write as _;
use std::path::Path;

use serde_json::json;
use touchdown::certify::{CaseReport, CaseResult, Certification, Kind};

use touchdown_plot::chart::{Chart, Curve, REFERENCE_CURVE, render};

mod loads;
mod markdown;
mod units;

use markdown::{markdown, rules_title};

use crate::common::{Failure, pretty, print};
use crate::output::Output;
use crate::run::{gear_plots, write_history};

/// The exit status when every case ran and one fails: apart from bad input (2) and a failed
/// solve (1).
pub const FAILED_CASE: u8 = 3;

/// Run a certification file's cases into `out`.
pub fn certify(path: &Path, out: &Path, no_plots: bool) -> Result<(), Failure> {
    let cert = Certification::load(path)?;
    let output = Output::open(out)?;
    let mut results = cert.run()?;
    let name = path.display().to_string();
    let passed = results.iter().filter(|r| r.report.pass).count();
    let all = passed == results.len();
    let reports: Vec<&CaseReport> = results.iter().map(|r| &r.report).collect();
    let mut limits = json!({
        "limit_load_factor": cert.spec.limits.limit_load_factor,
        "stroke_margin": cert.spec.limits.stroke_margin,
        "ultimate_load_factor": cert.ultimate_load_factor(),
    });
    for (key, value) in [
        ("axle_load_aft", cert.spec.limits.axle_load_aft),
        ("axle_load_forward", cert.spec.limits.axle_load_forward),
    ] {
        if let Some(v) = value {
            limits[key] = json!(v);
        }
    }
    let document = json!({
        "file": name,
        "rules": cert.spec.rules,
        "aircraft": cert.spec.aircraft,
        "limits": limits,
        "pass": all,
        "cases": reports,
        "gear": gear_as_run(&cert)?,
        "version": env!("CARGO_PKG_VERSION"),
    });
    output.write("certify.json", pretty(&document)?.as_bytes())?;
    let mut files = 1;
    if results.iter().any(|r| !r.report.loads.is_empty()) {
        output.write("loads.csv", loads::loads_csv(&results).as_bytes())?;
        files += 1;
    }
    // The histories beside the plots (writing one thins it for the plots).
    for r in &mut results {
        for (what, run) in [("landing", &mut r.landing), ("rig", &mut r.rig)] {
            write_history(&output, &format!("{}-{what}.csv", r.report.name), run)?;
            files += 1;
        }
    }
    let mut plotted = Vec::new();
    if !no_plots {
        for r in &results {
            let runs = [("landing", &r.landing), ("rig", &r.rig)];
            let title = format!("{} ({})", r.report.name, r.report.rule);
            let mut svgs = gear_plots(&[&cert.gear], &title, &runs)?;
            svgs.extend(limit_plots(&cert, r, &title)?);
            for (file, svg) in svgs {
                let file = format!("{}-{file}", r.report.name);
                output.write(&file, svg.as_bytes())?;
                files += 1;
                plotted.push(file);
            }
        }
    }
    output.write(
        "certify.md",
        markdown(&cert, &cert.gear.heading(&name), &results, &plotted).as_bytes(),
    )?;
    files += 1;
    output.commit()?;
    let reports: Vec<&CaseReport> = results.iter().map(|r| &r.report).collect();

    let mut text = format!(
        "touchdown certify: {name}, {}: {passed} of {} cases pass\n",
        rules_title(cert.spec.rules),
        results.len()
    );
    for r in &reports {
        let _ = writeln!(
            text,
            "  {:<22} {:<30} n = {:.3} (landing {:.3}), stroke {:.4} m  {}",
            r.name,
            r.rule,
            r.n,
            r.landing.n,
            r.stroke_max,
            if r.pass { "pass" } else { "FAIL" }
        );
        for reason in &r.reasons {
            let _ = writeln!(text, "      {reason}");
        }
    }
    for r in &results {
        if !r.report.loads.is_empty() {
            let _ = writeln!(text, "  {} (landing):", r.report.name);
            loads::summary_lines(&mut text, r);
        }
    }
    let _ = writeln!(text, "wrote {files} files to {}", out.display());
    print(&text)?;
    if all {
        Ok(())
    } else {
        Err(Failure {
            message: format!(
                "{} of {} cases fail (see {})",
                results.len() - passed,
                results.len(),
                out.join("certify.md").display()
            ),
            status: FAILED_CASE,
        })
    }
}

/// The gear's scenario as the cases ran it: its `[spin_up]` without the forward speed, which
/// each case sets (`cases[].landing.drag.speeds`).
fn gear_as_run(cert: &Certification) -> Result<serde_json::Value, Failure> {
    let mut gear = serde_json::to_value(&cert.gear).map_err(|e| Failure {
        message: format!("cannot write the gear's scenario: {e}"),
        status: 1,
    })?;
    if let Some(w) = gear.get_mut("spin_up").and_then(|w| w.as_object_mut()) {
        w.remove("forward_speed");
    }
    Ok(gear)
}

/// A horizontal line at `y` over `times`, drawn as a reference.
fn level(label: String, y: f64, times: (f64, f64), style: usize) -> Curve {
    Curve {
        label,
        points: vec![(times.0, y), (times.1, y)],
        run: REFERENCE_CURVE,
        style,
        markers: Vec::new(),
    }
}

/// The plots that hold a case against its limits: the inertia load factor from the drop
/// mass's deceleration over time with the limit and ultimate factors, and the stroke with the
/// stroke margin and the full stroke, each for the landing and the rig.
fn limit_plots(
    cert: &Certification,
    result: &CaseResult,
    title: &str,
) -> Result<Vec<(String, String)>, Failure> {
    let r = &result.report;
    let g = cert.gear.aircraft.gravity;
    let lower = cert.gear.aircraft.lower_mass;
    let weight = r.gear_mass * g;
    // n(t) = F_s / W_u + L on the landing, (F_s / W_u) W_e / W + L on the rig.
    let runs = [
        (
            "landing",
            &result.landing,
            (r.gear_mass - lower) * g,
            1.0,
            r.lift_ratio,
        ),
        (
            "rig",
            &result.rig,
            (r.effective_mass - lower) * g,
            r.effective_mass * g / weight,
            r.rig_lift_ratio,
        ),
    ];
    let end = runs
        .iter()
        .filter_map(|(_, run, ..)| run.samples.last().map(|s| s.time))
        .fold(0.0_f64, f64::max);
    let span = (0.0, end);
    let mut n_curves: Vec<Curve> = runs
        .iter()
        .enumerate()
        .map(|(i, (label, run, upper_weight, scale, lift))| Curve {
            label: format!("n, {label}"),
            points: run
                .samples
                .iter()
                .map(|s| (s.time, s.strut_force / upper_weight * scale + lift))
                .collect(),
            run: i,
            style: 0,
            markers: Vec::new(),
        })
        .collect();
    let limits = &cert.spec.limits;
    // Each plot holds its case to its own criterion: a limit case to the limit load factor
    // and the stroke margin, the reserve case to the ultimate factor.
    let (criterion, factor) = match r.kind {
        Kind::Limit => ("limit", limits.limit_load_factor),
        Kind::Reserve => ("ultimate", cert.ultimate_load_factor()),
    };
    n_curves.push(level(format!("{criterion} {factor}"), factor, span, 1));
    let stroke = cert.gear.gas.stroke;
    let mut s_curves: Vec<Curve> = runs
        .iter()
        .enumerate()
        .map(|(i, (label, run, ..))| Curve {
            label: format!("stroke, {label}"),
            points: run.samples.iter().map(|s| (s.time, s.stroke)).collect(),
            run: i,
            style: 0,
            markers: Vec::new(),
        })
        .collect();
    if r.kind == Kind::Limit {
        s_curves.push(level(
            format!("stroke less the margin {} m", limits.stroke_margin),
            stroke - limits.stroke_margin,
            span,
            1,
        ));
    }
    s_curves.push(level(format!("full stroke {stroke} m"), stroke, span, 2));
    let chart = |file: &str, what: &str, y_label: &str, curves: Vec<Curve>| {
        render(&Chart {
            title: format!("{title}: {what}"),
            x_label: "time [s]",
            y_label,
            curves,
            events: false,
        })
        .map(|svg| (file.to_string(), svg))
        .map_err(|e| Failure::failed(format!("plot {file}: {e}")))
    };
    Ok(vec![
        chart(
            "load-factor.svg",
            "inertia load factor from the drop mass",
            "n [-]",
            n_curves,
        )?,
        chart(
            "stroke.svg",
            if r.kind == Kind::Limit {
                "stroke against its margin"
            } else {
                "stroke against the full stroke"
            },
            "stroke [m]",
            s_curves,
        )?,
    ])
}
