//! A run's results as every front end reports them: the metrics by key with their labels and
//! units, `summary.json`, the history's columns, and a study row's metric cells. The command
//! writes these; the Python package returns them, so both say the same thing.

use serde_json::{Value, json};
use touchdown_dynamics::Metrics;

use touchdown_dynamics::Simulation;
use touchdown_scenario::{Error, Scenario};

mod cells;
mod history;
mod rows;

pub use cells::{
    Cell, FLAG_COLUMNS, METRIC_COLUMNS, NAMES_COLUMN, SPIN_UP_COLUMNS, joined_names, metric_cells,
    metric_columns,
};
pub use history::{DRAG_COLUMNS, HISTORY_COLUMNS, drag_numbers, history_columns, sample_numbers};
pub use rows::{RENAMED_METRICS, metric_rows, rebound_speed, renamed_metric};

/// The metrics as `summary.json` has them at its top level, by key.
pub fn metrics(m: &Metrics) -> serde_json::Map<String, Value> {
    let mut object = serde_json::Map::new();
    for (key, _, _, value) in metric_rows(m) {
        object.insert(key.into(), json!(value));
    }
    object.insert("first_stroke_end".into(), json!(m.first_stroke_end));
    object.insert("bottomed".into(), json!(m.bottomed));
    object.insert("topped_out".into(), json!(m.topped_out));
    object.insert("branch_sensitive".into(), json!(m.branch_sensitive.names()));
    object
}

/// `summary.json` of one run: the metrics at top level, then the energy account, the events
/// and the solver's counts.
pub fn summary(run: &Simulation, name: &str, scenario: &Scenario) -> Value {
    summary_of(run, name, scenario, None)
}

/// [`summary`] of a landing that may have failed: `status` is `"failed"` and `error` says why
/// when `error` is given (the metrics, events and history are then the landing's up to the
/// failure), else `"ok"` and empty.
pub fn summary_of(run: &Simulation, name: &str, scenario: &Scenario, error: Option<&str>) -> Value {
    let mut object = serde_json::Map::new();
    object.insert("scenario".into(), json!(name));
    object.insert(
        "status".into(),
        json!(if error.is_some() { "failed" } else { "ok" }),
    );
    object.insert("error".into(), json!(error.unwrap_or("")));
    object.extend(metrics(&run.metrics));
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
    if let (Some(w), Some(Value::Object(energy))) = (&e.fore_aft, object.get_mut("energy")) {
        for (key, value) in [
            ("drag_work", w.drag_work),
            ("slip_loss", w.slip_loss),
            ("initial_wheel_kinetic", w.initial_wheel_kinetic),
            ("wheel_kinetic", w.wheel_kinetic),
            ("fore_aft_kinetic", w.fore_aft_kinetic),
            ("fore_aft_stored", w.fore_aft_stored),
            ("fore_aft_dissipation", w.fore_aft_dissipation),
        ] {
            energy.insert(key.into(), json!(value));
        }
    }
    object.insert("events".into(), events(run));
    object.insert(
        "solver".into(),
        json!({
            "steps": run.steps,
            "rejected_steps": run.rejected_steps,
            "evaluations": run.evaluations,
            "redecided_rtol": run.redecided_rtol,
        }),
    );
    object.insert("impacts_note".into(), json!(IMPACTS_NOTE));
    // The scenario as it ran, every default filled in: the file describes itself.
    object.insert(
        "parameters".into(),
        serde_json::to_value(scenario).unwrap_or(Value::Null),
    );
    let columns: Vec<Value> = history_columns(run)
        .iter()
        .map(|(name, unit, meaning)| json!({ "name": name, "unit": unit, "meaning": meaning }))
        .collect();
    object.insert("columns".into(), Value::Array(columns));
    Value::Object(object)
}

/// What the impulse of an impact at a stop means.
const IMPACTS_NOTE: &str = "the stops are rigid: an impact is an impulse (N·s) that stops the \
    relative motion in no time, not a force; its energy_lost is booked in energy.impact_loss";

/// The located events as JSON: `{time, kind, stroke, stroke_rate, strut_force, tyre_force}`
/// each, as `summary.json` lists them.
pub fn events(run: &Simulation) -> Value {
    Value::Array(
        run.events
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
            .collect(),
    )
}

/// The warnings as JSON: `{kind, time, message}` each.
pub fn warnings(run: &Simulation) -> Value {
    Value::Array(
        run.warnings()
            .iter()
            .map(|w| json!({ "kind": w.kind.name(), "time": w.time, "message": w.message }))
            .collect(),
    )
}

/// An error as a study's row holds it: its message on one line.
pub fn one_line(e: &Error) -> String {
    e.to_string().replace(['\n', '\r'], " ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_flag_columns_are_the_flag_cells() {
        let run = touchdown_scenario::simulate_metrics(Scenario::default()).unwrap();
        for (name, cell) in METRIC_COLUMNS.iter().zip(metric_cells(&run.metrics)) {
            assert_eq!(
                FLAG_COLUMNS.contains(name),
                matches!(cell, Cell::Flag(_)),
                "{name}"
            );
            assert_eq!(
                *name == NAMES_COLUMN,
                matches!(cell, Cell::Names(_)),
                "{name}"
            );
        }
        // A branch-sensitive metric is one of the study's columns.
        for name in touchdown_dynamics::BranchSensitive::NAMES {
            assert!(metric_columns(true).contains(&name), "{name}");
        }
    }
}
