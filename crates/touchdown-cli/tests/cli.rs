//! The `touchdown` binary on good and bad input: files present and consistent with the
//! library, the reference rows reproduced, and every kind of bad input refused cleanly.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

use serde_json::Value;

const EXE: &str = env!("CARGO_BIN_EXE_touchdown");

/// A fresh, empty scratch folder for one test.
fn scratch(tag: &str) -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, Ordering::SeqCst);
    let dir = std::env::temp_dir().join(format!("touchdown-cli-{}-{tag}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn touchdown(args: &[&str]) -> Output {
    Command::new(EXE).args(args).output().expect("runs")
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn read_json(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn default_scenario() -> String {
    String::from_utf8(touchdown(&["scenario"]).stdout).unwrap()
}

/// REFERENCE.md's row for a scenario file, from `scenarios/reference-results.toml`.
fn reference_row(scenario: &str) -> Vec<(String, f64)> {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/reference-results.toml");
    let table: toml::Table = std::fs::read_to_string(file).unwrap().parse().unwrap();
    let case = table["case"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["scenario"].as_str() == Some(scenario))
        .unwrap();
    case.as_table()
        .unwrap()
        .iter()
        .filter_map(|(k, v)| v.as_float().map(|f| (k.clone(), f)))
        .collect()
}

fn within(got: f64, want: f64, rel: f64) -> bool {
    (got - want).abs() <= rel * want.abs()
}

#[test]
fn run_writes_consistent_files_and_reproduces_the_25_kpa_row() {
    let dir = scratch("run");
    let out = dir.join("out");
    let o = touchdown(&["run", "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8(o.stdout).unwrap();
    assert!(
        stdout.contains("max stroke") && stdout.contains("0.24746"),
        "{stdout}"
    );

    let summary = read_json(&out.join("summary.json"));
    for key in [
        "stroke_max",
        "strut_force_max",
        "tyre_force_max",
        "upper_displacement_max",
        "upper_velocity_min",
        "time_of_stroke_max",
        "efficiency",
        "load_factor",
    ] {
        assert!(summary[key].is_f64(), "{key}");
    }
    assert!(summary["energy"]["residual"].as_f64().unwrap().abs() < 1e-6);
    assert!(
        summary["events"]
            .as_array()
            .unwrap()
            .iter()
            .any(|e| e["kind"] == "stick")
    );
    // REFERENCE.md's 25 kPa row, to 0.5 %.
    for (key, want) in reference_row("reference-25kpa.toml") {
        assert!(within(summary[&key].as_f64().unwrap(), want, 5e-3), "{key}");
    }
    // Same numbers as the library computes.
    let lib = touchdown::simulate(&touchdown::Scenario::default()).unwrap();
    assert_eq!(
        summary["stroke_max"].as_f64().unwrap().to_bits(),
        lib.metrics.stroke_max.to_bits()
    );
    assert_eq!(
        summary["events"].as_array().unwrap().len(),
        lib.events.len()
    );

    // The CSV parses, has the documented columns, and one row per sample.
    let mut reader = csv::Reader::from_path(out.join("history.csv")).unwrap();
    let header = reader.headers().unwrap().clone();
    assert_eq!(header.get(0), Some("time"));
    assert!(header.iter().any(|h| h == "strut_force") && header.iter().any(|h| h == "mode"));
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), lib.samples.len());
    let t_last: f64 = rows.last().unwrap()[0].parse().unwrap();
    assert!(within(t_last, 1.0, 1e-9));

    // The SVGs are well-formed XML with an <svg> root and drawn content.
    for svg in [
        "displacements.svg",
        "velocities.svg",
        "forces.svg",
        "load-stroke.svg",
    ] {
        let text = std::fs::read_to_string(out.join(svg)).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{svg}: {e}"));
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        assert!(
            doc.descendants()
                .filter(|n| n.has_tag_name("polyline"))
                .count()
                >= 1,
            "{svg}"
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn compare_reproduces_the_inactive_row() {
    let dir = scratch("compare");
    let out = dir.join("cmp");
    let o = touchdown(&["compare", "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8(o.stdout).unwrap();
    assert!(
        stdout.contains("inactive") && stdout.contains("25 kPa") && stdout.contains('%'),
        "{stdout}"
    );
    let c = read_json(&out.join("compare.json"));
    let inactive = &c["inactive"];
    for (key, want) in reference_row("reference-inactive.toml") {
        assert!(
            within(inactive[&key].as_f64().unwrap(), want, 5e-3),
            "{key}"
        );
    }
    let change = c["change_percent"]["upper_displacement_max"]
        .as_f64()
        .unwrap();
    assert!(within(change, -9.36, 0.02), "{change}");
    for f in [
        "displacements.svg",
        "velocities.svg",
        "load-stroke.svg",
        "history-0.csv",
        "history-1.csv",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn the_printed_default_scenario_runs_as_a_file() {
    let dir = scratch("scenario");
    let file = dir.join("s.toml");
    std::fs::write(&file, default_scenario()).unwrap();
    let o = touchdown(&["run", s(&file), "--out", s(&dir.join("o"))]);
    assert!(o.status.success());
    let summary = read_json(&dir.join("o/summary.json"));
    assert!(within(
        summary["stroke_max"].as_f64().unwrap(),
        0.24746,
        5e-3
    ));
    let _ = std::fs::remove_dir_all(dir);
}

/// Run with a scenario built from the default by `edit`; expect exit 2, a message that
/// contains every `needle`, no panic, and no output folder.
fn refused(tag: &str, edit: impl Fn(String) -> String, needles: &[&str]) {
    let dir = scratch(tag);
    let file = dir.join("bad.toml");
    std::fs::write(&file, edit(default_scenario())).unwrap();
    let out = dir.join("out");
    let o = touchdown(&["run", s(&file), "--out", s(&out)]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{tag}: {stderr}");
    assert!(!stderr.contains("panicked"), "{tag}: {stderr}");
    for needle in needles {
        assert!(stderr.contains(needle), "{tag}: {needle:?} not in {stderr}");
    }
    assert!(!out.exists(), "{tag}: output written");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn bad_input_of_every_kind_is_refused_cleanly() {
    refused(
        "syntax",
        |t| t.replace("upper_mass = 1139.1", "upper_mass = = 1139.1"),
        &["upper_mass", "line"],
    );
    refused(
        "unknown-key",
        |t| t.replace("[tyre]\n", "[tyre]\nradius = 0.3\n"),
        &["radius"],
    );
    refused(
        "unknown-section",
        |t| t + "\n[brakes]\ntorque = 1.0\n",
        &["brakes"],
    );
    refused(
        "wrong-type",
        |t| t.replace("stiffness = 5.0e5", "stiffness = \"stiff\""),
        &["stiffness", "stiff"],
    );
    refused(
        "wrong-type-bool",
        |t| t.replace("tension = false", "tension = 3"),
        &["tension", "3"],
    );
    refused(
        "missing-key",
        |t| t.replace("sink_speed = 3.2", ""),
        &["sink_speed"],
    );
    refused("missing-section", |t| t.replace("[gas]", "[gaz]"), &["gaz"]);
    refused(
        "unknown-model",
        |t| t.replace("model = \"bingham\"", "model = \"casson\""),
        &["casson"],
    );
    refused(
        "negative-mass",
        |t| t.replace("upper_mass = 1139.1", "upper_mass = -1139.1"),
        &["aircraft.upper_mass", "-1139.1"],
    );
    refused(
        "zero-gap",
        |t| t.replace("gap = 0.0078", "gap = 0.0"),
        &["valve.gap", "0"],
    );
    refused(
        "nan",
        |t| t.replace("viscosity = 0.1", "viscosity = nan"),
        &["fluid.viscosity", "NaN"],
    );
    refused(
        "inf",
        |t| t.replace("pressure = 662324.17", "pressure = inf"),
        &["gas.pressure", "inf"],
    );
    refused(
        "index",
        |t| t.replace("polytropic_index = 1.1", "polytropic_index = 0.8"),
        &["gas.polytropic_index", "0.8"],
    );
    refused(
        "exhausted",
        |t| t.replace("volume = 0.010", "volume = 0.005"),
        &["gas.volume", "0.005", "0.00546"],
    );
    refused(
        "yield",
        |t| t.replace("yield_stress = 25000.0", "yield_stress = -3.0"),
        &["control.yield_stress", "-3"],
    );
    refused(
        "setting",
        |t| t.replace("rtol = 1.0e-6", "rtol = 0.0"),
        &["simulation.rtol", "0"],
    );
    refused(
        "model-key-missing",
        |t| t.replace("gap = 0.0078", ""),
        &["valve.gap", "mr"],
    );
    refused(
        "other-models-key",
        |t| t.replace("[valve]\n", "[valve]\ndensity = 850.0\n"),
        &["valve.density", "mr"],
    );
    refused(
        "no-fluid",
        |t| {
            t.replace(
                "[fluid]\nmodel = \"bingham\"",
                "[fluid_unused]\nmodel = \"bingham\"",
            )
        },
        &["fluid"],
    );
}

#[test]
fn missing_file_and_unwritable_folder_are_refused() {
    let dir = scratch("io");
    let o = touchdown(&["run", s(&dir.join("nope.toml")), "--out", s(&dir.join("o"))]);
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("nope.toml") && !stderr.contains("panicked"),
        "{stderr}"
    );
    assert!(!dir.join("o").exists());
    // An output folder below a regular file cannot be created, even by root.
    let blocker = dir.join("file");
    std::fs::write(&blocker, "x").unwrap();
    let o = touchdown(&["run", "--out", s(&blocker.join("out"))]);
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("output folder") && stderr.contains("file"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        1,
        "only the blocker remains"
    );
    // A bad argument is clap's usage error, also status 2.
    assert_eq!(touchdown(&["run", "--bogus"]).status.code(), Some(2));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn compare_tabulates_several_laws_and_refuses_a_bad_one() {
    let dir = scratch("laws");
    let out = dir.join("laws");
    let o = touchdown(&[
        "compare",
        "--out",
        s(&out),
        "--control",
        r#"model = "skyhook", gain = 2e3, switching = "on-off""#,
        "--control",
        r#"model = "force-target""#,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8(o.stdout).unwrap();
    for column in [
        "inactive",
        "25 kPa",
        "skyhook on-off, 1000 Hz",
        "force-target",
        "rebound speed",
    ] {
        assert!(stdout.contains(column), "{column} not in {stdout}");
    }
    let c = read_json(&out.join("compare.json"));
    let runs = c["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 4);
    assert_eq!(runs[2]["control"]["model"], "skyhook");
    assert!(
        runs.iter()
            .all(|r| r["rebound_speed"].as_f64().unwrap() > 0.0)
    );
    // A law missing its gain: exit 2, the key named, nothing written.
    let bad = dir.join("bad");
    let o = touchdown(&[
        "compare",
        "--out",
        s(&bad),
        "--control",
        r#"model = "skyhook""#,
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("control.gain"));
    assert!(!bad.exists());
    // Not TOML at all.
    let o = touchdown(&["compare", "--out", s(&bad), "--control", "skyhook please"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!bad.exists());
    let _ = std::fs::remove_dir_all(dir);
}
