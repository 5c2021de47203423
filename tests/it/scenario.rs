//! The scenario format against every bad value: each numeric key of the default scenario set
//! to each value that breaks some range is reported under that key alone, and a value that is
//! accepted builds a gear.

use touchdown::scenario::Problems;
use touchdown::{DEFAULT_SCENARIO, Error, Scenario};

/// Every numeric key of the default scenario, as `section.key`.
fn numeric_keys() -> Vec<(String, String)> {
    let table: toml::Table = DEFAULT_SCENARIO.parse().unwrap();
    let mut keys = Vec::new();
    for (section, body) in &table {
        for (key, value) in body.as_table().unwrap() {
            if value.is_float() || value.is_integer() {
                keys.push((section.clone(), key.clone()));
            }
        }
    }
    keys
}

/// The default scenario with `section.key = value` (TOML text of the value).
fn mutated(section: &str, key: &str, value: &str) -> String {
    let mut table: toml::Table = DEFAULT_SCENARIO.parse().unwrap();
    let body = table[section].as_table_mut().unwrap();
    body.insert(key.to_string(), value.parse::<toml::Value>().unwrap());
    toml::to_string(&table).unwrap()
}

/// The keys an error names.
fn check(section: &str, key: &str, value: &str) {
    let text = mutated(section, key, value);
    let own = format!("{section}.{key}");
    match Scenario::from_toml(&text) {
        Err(e) => {
            // One problem: under this key, or under a key it is related to (the gap must be
            // below the diameter: a small diameter is reported as the gap's problem, with
            // the diameter named beside it).
            assert!(e.is_input(), "{own} = {value}: {e}");
            let Error::Invalid(Problems(problems)) = &e else {
                assert_eq!(e.keys(), std::slice::from_ref(&own), "{own} = {value}: {e}");
                assert!(
                    e.to_string().starts_with(&format!("{own}: ")),
                    "{own} = {value}: {e}"
                );
                return;
            };
            assert_eq!(problems.len(), 1, "{own} = {value}: {e}");
            let p = &problems[0];
            assert!(
                p.key == own || p.related.contains(&own),
                "{own} = {value}: {e}"
            );
            assert!(e.to_string().contains(&own), "{own} = {value}: {e}");
        }
        Ok(s) => {
            assert!(
                s.gear().is_ok(),
                "{own} = {value} accepted but does not build"
            );
            assert!(
                s.settings().is_ok(),
                "{own} = {value} accepted but does not build"
            );
        }
    }
}

const BAD: [&str; 7] = ["0.0", "-1.0", "nan", "inf", "-inf", "1e308", "1e-308"];

#[test]
fn every_numeric_key_set_to_every_bad_value_is_reported_under_its_own_key() {
    let keys = numeric_keys();
    assert!(keys.len() >= 20, "{keys:?}");
    for (section, key) in &keys {
        for value in BAD {
            check(section, key, value);
        }
    }
}

#[test]
fn a_zero_or_negative_mass_stiffness_or_area_is_refused() {
    for own in [
        "aircraft.upper_mass",
        "aircraft.lower_mass",
        "gas.area",
        "gas.volume",
        "valve.gap",
        "tyre.stiffness",
        "simulation.duration",
    ] {
        let (section, key) = own.split_once('.').unwrap();
        for value in ["0.0", "-1.0"] {
            let e = Scenario::from_toml(&mutated(section, key, value)).unwrap_err();
            assert_eq!(e.keys(), [own.to_string()]);
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 256, ..Default::default() })]

    /// Any finite or infinite value, of any magnitude and sign, in any numeric key: an error
    /// names that key alone, or the scenario builds.
    #[test]
    fn any_value_in_any_key_is_reported_under_it_or_builds(
        index in 0usize..64,
        mantissa in -10.0f64..10.0,
        exponent in -320i32..310,
        special in 0usize..8,
    ) {
        let keys = numeric_keys();
        let (section, key) = &keys[index % keys.len()];
        let value = match special {
            0 => "nan".to_string(),
            1 => "inf".to_string(),
            2 => "-inf".to_string(),
            _ => format!("{:e}", mantissa * 10f64.powi(exponent)),
        };
        check(section, key, &value);
    }
}
