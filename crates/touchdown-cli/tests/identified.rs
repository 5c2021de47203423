//! The README's gear on an identified damper, run as the README runs it: the gear's own valve
//! on the rig, a Spencer damper fitted to its force, and the landing of
//! `scenarios/spencer-gear.toml`, whose `[damper]` must be what that fit gives.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{EXE, read_json, s, scratch};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The README's command that starts with `touchdown damper <rig>`, its continuation lines
/// joined, as arguments after `touchdown`.
fn readme_command(rig: &str) -> Vec<String> {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let start = format!("touchdown damper {rig}");
    let mut lines = readme.lines().skip_while(|l| !l.starts_with(&start));
    let mut text = String::new();
    for line in lines.by_ref() {
        let line = line.split(" # ").next().unwrap().trim_end();
        match line.strip_suffix('\\') {
            Some(head) => text.push_str(head),
            None => {
                text.push_str(line);
                break;
            }
        }
    }
    assert!(!text.is_empty(), "the README runs {start}");
    text.split_whitespace().skip(1).map(String::from).collect()
}

/// `touchdown ARGS` in `dir`, which must succeed.
fn run_in(dir: &Path, args: &[String]) {
    let o = Command::new(EXE)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn the_spencer_gear_is_the_fit_of_its_valves_force_and_lands_as_the_valve() {
    let dir = scratch("identified");
    // The rig files as shipped, in a copy of the tree's layout: the valve's record by its
    // absolute path, the Spencer rig reading the valve's history from `../gear-valve`.
    std::fs::create_dir_all(dir.join("scenarios")).unwrap();
    let record = root().join("tests/data/mr-damper/ranran_50.csv");
    let valve = std::fs::read_to_string(root().join("scenarios/damper-gear-valve.toml")).unwrap();
    let valve = valve.replace("../tests/data/mr-damper/ranran_50.csv", s(&record));
    std::fs::write(dir.join("scenarios/damper-gear-valve.toml"), valve).unwrap();
    std::fs::copy(
        root().join("scenarios/damper-gear-spencer.toml"),
        dir.join("scenarios/damper-gear-spencer.toml"),
    )
    .unwrap();
    run_in(&dir, &readme_command("scenarios/damper-gear-valve.toml"));
    let fit = readme_command("scenarios/damper-gear-spencer.toml");
    assert!(fit.iter().any(|a| a == "--fit"), "{fit:?}");
    run_in(&dir, &fit);
    let out = fit.iter().position(|a| a == "--out").unwrap();
    let rig = read_json(&dir.join(&fit[out + 1]).join("rig.json"));

    // The shipped scenario holds the fitted values.
    let text = std::fs::read_to_string(root().join("scenarios/spencer-gear.toml")).unwrap();
    let table: toml::Table = text.parse().unwrap();
    let damper = table["damper"].as_table().unwrap();
    for (key, value) in rig["damper"].as_object().unwrap() {
        let fitted = value.as_f64().unwrap();
        let shipped = damper[key].as_float().unwrap();
        assert!(
            (fitted - shipped).abs() <= 1e-9 * fitted.abs(),
            "damper.{key}: fitted {fitted}, shipped {shipped}"
        );
    }
    // Held out: the last 15 % of the record within R² 0.9.
    let held_out = &rig["errors"].as_array().unwrap()[1];
    assert!(held_out["r2"].as_f64().unwrap() > 0.9, "{held_out}");

    // Identified at the rig's low speeds, the damper lands as the valve does at 3.2 m/s: the
    // stroke and the peak strut force within 1.5 %.
    let metrics = |scenario: &Path, out: &str| {
        let out = dir.join(out);
        let args = ["run", s(scenario), "--out", s(&out), "--no-plots"].map(String::from);
        run_in(&dir, &args);
        read_json(&out.join("summary.json"))
    };
    let damped = metrics(&root().join("scenarios/spencer-gear.toml"), "damped");
    let default = dir.join("default.toml");
    std::fs::write(&default, common::default_scenario()).unwrap();
    let valve = metrics(&default, "valve");
    for key in ["stroke_max", "strut_force_peak", "tyre_force_max"] {
        let (a, b) = (damped[key].as_f64().unwrap(), valve[key].as_f64().unwrap());
        assert!((a - b).abs() <= 0.015 * b, "{key}: damper {a}, valve {b}");
    }
    let _ = std::fs::remove_dir_all(dir);
}
