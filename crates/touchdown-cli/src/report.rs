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
            "peak strut force, first stroke",
            "N",
            Some(m.strut_force_max),
        ),
        (
            "strut_force_peak",
            "peak strut force, whole landing",
            "N",
            Some(m.strut_force_peak),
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
pub fn summary(run: &Simulation, name: &str, scenario: &touchdown::Scenario) -> Value {
    let mut object = serde_json::Map::new();
    object.insert("scenario".into(), json!(name));
    for (key, _, _, value) in metric_rows(&run.metrics) {
        object.insert(key.into(), json!(value));
    }
    object.insert(
        "first_stroke_end".into(),
        json!(run.metrics.first_stroke_end),
    );
    object.insert("bottomed".into(), json!(run.metrics.bottomed));
    object.insert("topped_out".into(), json!(run.metrics.topped_out));
    let impacts: Vec<Value> = run
        .impacts
        .iter()
        .map(|i| {
            json!({
                "time": i.time,
                "stop": i.stop.name(),
                "relative_velocity": i.relative_velocity,
                "impulse": i.impulse,
                "energy_lost": i.energy_lost,
            })
        })
        .collect();
    object.insert("impacts".into(), Value::Array(impacts));
    object.insert("warnings".into(), warnings(run));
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
            "stick_loss": e.stick_loss,
            "friction_work": e.friction_work,
            "stop_stored": e.stop_stored,
            "stop_dissipation": e.stop_dissipation,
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
    object.insert("impacts_note".into(), json!(IMPACTS_NOTE));
    // The scenario as it ran, every default filled in: the file describes itself.
    object.insert(
        "parameters".into(),
        serde_json::to_value(scenario).unwrap_or(Value::Null),
    );
    let columns: Vec<Value> = HISTORY_COLUMNS
        .iter()
        .map(|(name, unit, meaning)| json!({ "name": name, "unit": unit, "meaning": meaning }))
        .collect();
    object.insert("columns".into(), Value::Array(columns));
    Value::Object(object)
}

/// The CSV header of `history.csv`.
pub const HISTORY_COLUMNS: [(&str, &str, &str); 19] = [
    ("time", "s", "time from first contact"),
    (
        "upper_displacement",
        "m",
        "x_u, sprung mass, positive down from first contact",
    ),
    ("upper_velocity", "m/s", "ẋ_u, positive down"),
    (
        "lower_displacement",
        "m",
        "x_l, unsprung mass (wheel), positive down",
    ),
    ("lower_velocity", "m/s", "ẋ_l, positive down"),
    ("upper_acceleration", "m/s²", "ẍ_u, positive down"),
    ("lower_acceleration", "m/s²", "ẍ_l, positive down"),
    ("stroke", "m", "s = x_u - x_l, positive in compression"),
    ("stroke_rate", "m/s", "ṡ, positive in compression"),
    ("gas_force", "N", "F_g, gas spring"),
    (
        "hydraulic_force",
        "N",
        "F_h = F_s - F_g: the valve's force, or the constraint's share when locked",
    ),
    (
        "strut_force",
        "N",
        "F_s, positive pushing the masses apart; locked, the force that keeps them together",
    ),
    ("tyre_force", "N", "F_t, positive up"),
    ("lift_force", "N", "F_L, positive up"),
    ("yield_stress", "Pa", "applied yield stress τ_y"),
    (
        "commanded_yield_stress",
        "Pa",
        "yield stress the controller commands (held between samples; the actuator's lag follows it)",
    ),
    (
        "mode",
        "-",
        "strut mode: locked-top, compressing, extending, stuck, locked-bottom",
    ),
    ("on_ground", "-", "true while the tyre is on the ground"),
    (
        "event",
        "-",
        "the event at this row (a kind of summary.json's events), empty for a sample and for the state just before an impact",
    ),
];

/// What the impulse of an impact at a stop means.
const IMPACTS_NOTE: &str = "the stops are rigid: an impact is an impulse (N·s) that stops the \
    relative motion in no time, not a force; its energy_lost is booked in energy.impact_loss";

/// The warnings as JSON: `{kind, time, message}` each.
pub fn warnings(run: &Simulation) -> Value {
    Value::Array(
        run.warnings
            .iter()
            .map(|w| json!({ "kind": w.kind.name(), "time": w.time, "message": w.message }))
            .collect(),
    )
}

/// Write the history as CSV to `out`: a header of [`HISTORY_COLUMNS`], then every sample.
pub fn write_history(run: &Simulation, out: impl std::io::Write) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record(HISTORY_COLUMNS.iter().map(|c| c.0))?;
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
            s.commanded_yield_stress,
        ];
        for v in numbers {
            w.write_field(format!("{v:e}"))?;
        }
        w.write_field(s.mode.name())?;
        w.write_field(if s.on_ground { "true" } else { "false" })?;
        w.write_field(s.row.event_name())?;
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

/// "yes" or "no", for the stop flags in tables.
pub fn yes_no(flag: bool) -> String {
    if flag { "YES" } else { "no" }.to_string()
}

/// The warning lines printed after a table: `warning (<label>, <kind>): <message>`.
pub fn warning_lines(label: &str, run: &Simulation) -> String {
    run.warnings
        .iter()
        .map(|w| {
            let kind = w.kind.name();
            if label.is_empty() {
                format!("warning ({kind}): {}\n", w.message)
            } else {
                format!("warning ({label}, {kind}): {}\n", w.message)
            }
        })
        .collect()
}
