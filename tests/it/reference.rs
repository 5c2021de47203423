//! The four reference cases of docs/model.md, to 0.5 % in every column: the embedded default
//! and the scenario files of `scenarios/` against `scenarios/reference-results.toml`.

use std::path::{Path, PathBuf};

use touchdown::Scenario;
use touchdown::dynamics::Metrics;

/// The metrics the reference table holds, by their `summary.json` keys.
pub const COLUMNS: [&str; 7] = Metrics::REFERENCE_KEYS;

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

/// The reference cases: name, scenario file, expected values in [`COLUMNS`] order.
fn cases() -> Vec<(String, PathBuf, [f64; 7])> {
    let text = std::fs::read_to_string(scenarios().join("reference-results.toml")).unwrap();
    let table: toml::Table = text.parse().unwrap();
    table["case"]
        .as_array()
        .unwrap()
        .iter()
        .map(|case| {
            let value = |key: &str| case[key].as_float().unwrap();
            (
                case["name"].as_str().unwrap().to_string(),
                scenarios().join(case["scenario"].as_str().unwrap()),
                COLUMNS.map(value),
            )
        })
        .collect()
}

#[test]
fn the_four_reference_cases_match_to_half_a_percent() {
    let cases = cases();
    assert_eq!(cases.len(), 4);
    for (name, file, want) in cases {
        let scenario = if file.ends_with("default") {
            Scenario::embedded().unwrap()
        } else {
            Scenario::load(&file).unwrap()
        };
        let got = touchdown::simulate(&scenario)
            .unwrap()
            .metrics
            .reference_values();
        let bad: Vec<String> = (0..7)
            .filter(|&i| {
                let rel = (got[i] - want[i]).abs() / want[i].abs();
                let within = rel <= 5e-3; // false for NaN
                !within
            })
            .map(|i| format!("{}: {} vs {}", COLUMNS[i], got[i], want[i]))
            .collect();
        assert!(bad.is_empty(), "{name}: {bad:?}");
    }
}

#[test]
fn the_25_kpa_case_is_the_embedded_default() {
    let (_, file, _) = cases()
        .into_iter()
        .find(|(name, ..)| name.contains("25 kPa"))
        .unwrap();
    assert!(file.ends_with("default"), "{}", file.display());
    assert_eq!(
        Scenario::default().control,
        touchdown::scenario::ControlSpec::constant(25.0e3)
    );
}
