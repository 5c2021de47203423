//! The run's files: summary JSON, history CSV, and the text table.

use serde_json::{Value, json};
use touchdown::Simulation;
use touchdown::dynamics::Metrics;

/// The metrics as `(key, label, unit, value)` rows, in the order tables show them.
pub fn metric_rows(m: &Metrics) -> Vec<(&'static str, &'static str, &'static str, Option<f64>)> {
    vec![
        ("stroke_max", "max stroke", "m", Some(m.stroke_max)),
        (
            "time_of_stroke_max",
            "time of max stroke",
            "s",
            Some(m.time_of_stroke_max),
        ),
        (
            "strut_force_max",
            "peak strut force",
            "N",
            Some(m.strut_force_max),
        ),
        (
            "tyre_force_max",
            "peak tyre force",
            "N",
            Some(m.tyre_force_max),
        ),
        (
            "upper_displacement_max",
            "max upper displacement",
            "m",
            Some(m.upper_displacement_max),
        ),
        (
            "upper_velocity_min",
            "min upper velocity",
            "m/s",
            Some(m.upper_velocity_min),
        ),
        ("efficiency", "strut efficiency", "-", m.efficiency),
        ("load_factor", "load factor", "-", Some(m.load_factor)),
    ]
}

/// Relative change from `a` to `b` [%].
pub fn change(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(a), Some(b)) if a != 0.0 => Some(100.0 * (b - a) / a.abs()),
        _ => None,
    }
}

/// Every metric's change from `base` to `run` [%], by key.
pub fn changes(base: &Metrics, run: &Metrics) -> Value {
    let mut object = serde_json::Map::new();
    for ((key, _, _, a), (_, _, _, b)) in metric_rows(base).into_iter().zip(metric_rows(run)) {
        object.insert(key.into(), json!(change(a, b)));
    }
    let rebound = change(Some(rebound_speed(base)), Some(rebound_speed(run)));
    object.insert("rebound_speed".into(), json!(rebound));
    Value::Object(object)
}

/// The largest upward speed of the sprung mass after touch-down [m/s] (0 if it never rises).
pub fn rebound_speed(m: &Metrics) -> f64 {
    (-m.upper_velocity_min).max(0.0)
}

/// `summary.json` of one run: the metrics at top level, then the energy account, the events
/// and the solver's counts.
pub fn summary(run: &Simulation, scenario: &str) -> Value {
    let mut object = serde_json::Map::new();
    object.insert("scenario".into(), json!(scenario));
    for (key, _, _, value) in metric_rows(&run.metrics) {
        object.insert(key.into(), json!(value));
    }
    object.insert(
        "first_stroke_end".into(),
        json!(run.metrics.first_stroke_end),
    );
    let e = &run.energy;
    object.insert(
        "energy".into(),
        json!({
            "initial_kinetic": e.initial_kinetic,
            "kinetic": e.kinetic,
            "potential": e.potential,
            "gas": e.gas,
            "tyre_stored": e.tyre_stored,
            "lift_work": e.lift_work,
            "valve_dissipation": e.valve_dissipation,
            "tyre_dissipation": e.tyre_dissipation,
            "impact_loss": e.impact_loss,
            "residual": e.residual,
            "residual_max": run.metrics.energy_residual_max,
        }),
    );
    let events: Vec<Value> = run
        .events
        .iter()
        .map(|ev| {
            json!({
                "time": ev.time,
                "kind": ev.kind.name(),
                "stroke": ev.stroke,
                "stroke_rate": ev.stroke_rate,
                "strut_force": ev.strut_force,
                "tyre_force": ev.tyre_force,
            })
        })
        .collect();
    object.insert("events".into(), Value::Array(events));
    object.insert(
        "solver".into(),
        json!({ "steps": run.steps, "rejected_steps": run.rejected_steps, "evaluations": run.evaluations }),
    );
    Value::Object(object)
}

/// The CSV header of `history.csv`.
pub const HISTORY_COLUMNS: [&str; 18] = [
    "time",
    "upper_displacement",
    "upper_velocity",
    "lower_displacement",
    "lower_velocity",
    "upper_acceleration",
    "lower_acceleration",
    "stroke",
    "stroke_rate",
    "gas_force",
    "hydraulic_force",
    "strut_force",
    "tyre_force",
    "lift_force",
    "yield_stress",
    "mode",
    "on_ground",
    "event",
];

/// Write the history as CSV to `out`: a header of [`HISTORY_COLUMNS`], then every sample.
pub fn write_history(run: &Simulation, out: impl std::io::Write) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record(HISTORY_COLUMNS)?;
    for s in &run.samples {
        let numbers = [
            s.time,
            s.upper_displacement,
            s.upper_velocity,
            s.lower_displacement,
            s.lower_velocity,
            s.upper_acceleration,
            s.lower_acceleration,
            s.stroke,
            s.stroke_rate,
            s.gas_force,
            s.hydraulic_force,
            s.strut_force,
            s.tyre_force,
            s.lift_force,
            s.yield_stress,
        ];
        for v in numbers {
            w.write_field(format!("{v:e}"))?;
        }
        w.write_field(s.mode.name())?;
        w.write_field(if s.on_ground { "true" } else { "false" })?;
        w.write_field(if s.event_point { "true" } else { "false" })?;
        w.write_record(None::<&[u8]>)?;
    }
    w.flush()
}

/// A number with four significant digits, or a dash.
pub fn figure(value: Option<f64>) -> String {
    match value {
        Some(v) if v != 0.0 && (v.abs() >= 1e5 || v.abs() < 1e-3) => format!("{v:.4e}"),
        Some(v) if v.abs() >= 1000.0 => format!("{v:.0}"),
        Some(v) => format!("{v:.5}"),
        None => "-".to_string(),
    }
}

/// A plain-text table: a header row, then rows; columns padded to fit.
pub fn table(header: &[String], rows: &[Vec<String>]) -> String {
    let mut widths: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for row in rows {
        for (i, cell) in row.iter().enumerate() {
            widths[i] = widths[i].max(cell.chars().count());
        }
    }
    let line = |cells: &[String]| {
        let padded: Vec<String> = cells
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let pad = widths[i] - c.chars().count();
                if i == 0 {
                    format!("{c}{}", " ".repeat(pad))
                } else {
                    format!("{}{c}", " ".repeat(pad))
                }
            })
            .collect();
        format!("| {} |", padded.join(" | "))
    };
    let mut out = line(header);
    out.push('\n');
    let rule: Vec<String> = widths
        .iter()
        .enumerate()
        .map(|(i, w)| {
            if i == 0 {
                "-".repeat(*w)
            } else {
                format!("{}:", "-".repeat(w - 1))
            }
        })
        .collect();
    out.push_str(&format!("| {} |\n", rule.join(" | ")));
    for row in rows {
        out.push_str(&line(row));
        out.push('\n');
    }
    out
}
