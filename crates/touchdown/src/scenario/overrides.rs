//! Overrides of a scenario's keys from the command line: `section.key=value`, the value in
//! TOML (`3.0`, `"orifice"`, `[0.0, 0.1]`, `{ model = "coulomb", force = 800.0 }`); a bare
//! word is taken as a string (`tyre.model=table`).

use std::str::FromStr;

use crate::Error;

/// One override: a dotted key and its value as TOML text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Override {
    /// The dotted key, as `aircraft.sink_speed`.
    pub key: String,
    /// The value, as TOML text.
    pub value: String,
}

impl FromStr for Override {
    type Err = Error;

    fn from_str(text: &str) -> Result<Self, Error> {
        let bad = |message: &str| Error::Syntax {
            key: "--set".into(),
            message: format!("{message}, got {text:?}"),
        };
        let (key, value) = text
            .split_once('=')
            .ok_or_else(|| bad("give section.key=value"))?;
        let key = key.trim();
        let valid = !key.is_empty()
            && key.split('.').all(|part| {
                !part.is_empty()
                    && part
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
            });
        if !valid {
            return Err(bad("the key is dotted names of letters, digits, _ and -"));
        }
        Ok(Self {
            key: key.to_string(),
            value: value.trim().to_string(),
        })
    }
}

impl Override {
    /// The override `--set key=<value as TOML>` gives: a front end that holds values, not
    /// text, sets keys as the command does, with its errors.
    pub fn new(key: &str, value: &toml::Value) -> Result<Self, Error> {
        format!("{key}={value}").parse()
    }

    /// The value as TOML: parsed as a value, else taken as a bare string.
    fn toml_value(&self) -> Result<toml::Value, Error> {
        if self.value.contains(['\n', '\r']) {
            return Err(Error::Syntax {
                key: format!("--set {}", self.key),
                message: "the value must be on one line".into(),
            });
        }
        let parsed = toml::from_str::<toml::Table>(&format!("v = {}", self.value))
            .ok()
            .and_then(|mut t| t.remove("v"));
        Ok(parsed.unwrap_or_else(|| toml::Value::String(self.value.clone())))
    }

    /// Set this key of `table`, making the tables on its path.
    pub(crate) fn apply(&self, table: &mut toml::Table) -> Result<(), Error> {
        set(table, &self.key, self.toml_value()?)
    }
}

/// Set the dotted `key` of `table` to `value`, making the tables on its path.
pub(crate) fn set(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), Error> {
    let parts: Vec<&str> = key.split('.').collect();
    let (last, path) = parts.split_last().ok_or_else(|| Error::Syntax {
        key: "--set".into(),
        message: "an empty key".into(),
    })?;
    let mut here = table;
    for part in path {
        let entry = here
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        here = entry.as_table_mut().ok_or_else(|| Error::Syntax {
            key: format!("--set {key}"),
            message: format!("{part} is a value, not a section"),
        })?;
    }
    here.insert(last.to_string(), value);
    Ok(())
}

/// The scenario of `table` with each of `values`' keys set to its number (unchecked: call
/// [`super::Scenario::validate`]); a table that does not fit the format is an error under
/// `blame`.
pub(crate) fn with_numbers<'a>(
    table: &toml::Table,
    values: impl IntoIterator<Item = (&'a str, f64)>,
    blame: &str,
) -> Result<super::Scenario, Error> {
    let mut table = table.clone();
    for (key, value) in values {
        set(&mut table, key, toml::Value::Float(value))?;
    }
    toml::Value::Table(table)
        .try_into()
        .map_err(|e: toml::de::Error| Error::Syntax {
            key: blame.to_string(),
            message: e.message().trim().to_string(),
        })
}

/// `text` with `overrides` applied, as TOML text (the same text when there are none).
pub fn applied(text: &str, overrides: &[Override]) -> Result<String, Error> {
    if overrides.is_empty() {
        return Ok(text.to_string());
    }
    let mut table: toml::Table = super::parse::from_toml(text)?;
    for o in overrides {
        o.apply(&mut table)?;
    }
    Ok(toml::to_string(&table).unwrap_or_default())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_parse_values_and_bare_words() {
        let o: Override = "aircraft.sink_speed=3.0".parse().unwrap();
        assert_eq!(o.key, "aircraft.sink_speed");
        assert_eq!(o.toml_value().unwrap(), toml::Value::Float(3.0));
        let o: Override = "tyre.model=table".parse().unwrap();
        assert_eq!(o.toml_value().unwrap(), toml::Value::String("table".into()));
        let o: Override = "lift.times=[0.0, 0.5]".parse().unwrap();
        assert!(o.toml_value().unwrap().is_array());
        assert!("no-equals".parse::<Override>().is_err());
        assert!("a..b=1".parse::<Override>().is_err());
        assert!("=1".parse::<Override>().is_err());
    }

    #[test]
    fn an_override_sets_a_key_or_a_whole_section() {
        let mut t: toml::Table = "[a]\nx = 1\n".parse().unwrap();
        "a.x=2".parse::<Override>().unwrap().apply(&mut t).unwrap();
        assert_eq!(t["a"]["x"].as_integer(), Some(2));
        "b={ y = 3 }"
            .parse::<Override>()
            .unwrap()
            .apply(&mut t)
            .unwrap();
        assert_eq!(t["b"]["y"].as_integer(), Some(3));
        let e = "a.x.z=1"
            .parse::<Override>()
            .unwrap()
            .apply(&mut t)
            .unwrap_err();
        assert_eq!(e.to_string(), "--set a.x.z: x is a value, not a section");
    }
}
