//! From TOML text to a [`Scenario`]: a syntax or format error names its key and quotes its
//! line (the first 80 characters of it), and a file of the previous format is told what moved.

use serde::de::DeserializeOwned;

use super::Scenario;
use super::check::Value;
use super::sections::{ActuatorSpec, ControlSpec};
use crate::Error;

/// The most bytes a scenario (or study) file may hold: far more than any scenario needs,
/// little enough to read and echo safely.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// The most characters of a line a message quotes.
const QUOTED_LINE: usize = 80;

/// The keys of `[actuator]`, which lived in `[control]` before.
const ACTUATOR_KEYS: [&str; 9] = [
    "max_field",
    "max_current",
    "coil_turns",
    "coil_length",
    "volume_fraction",
    "curve_scale",
    "time_constant",
    "sample_rate",
    "fail_time",
];

/// Parse TOML `text` as `T`, with messages that name the key and quote the line.
pub fn from_toml<T: DeserializeOwned>(text: &str) -> Result<T, Error> {
    toml::from_str(text).map_err(|e| located(text, &e))
}

/// A scenario from TOML text; a file of the previous format gets one message saying what moved.
/// The scenario of a parsed document (no line to quote: an error here is only a verdict; the
/// text path, [`scenario`], words it).
pub(super) fn scenario_of_table(table: toml::Table) -> Result<Scenario, Error> {
    if let Some((key, message)) = moved(&table) {
        return Err(Error::Syntax { key, message });
    }
    toml::Value::Table(table)
        .try_into()
        .map_err(|e: toml::de::Error| Error::Syntax {
            key: String::new(),
            message: e.message().trim().to_string(),
        })
}

pub(super) fn scenario(text: &str) -> Result<Scenario, Error> {
    let table: toml::Table = from_toml(text)?;
    if let Some(message) = moved(&table) {
        return Err(Error::Syntax {
            key: message.0,
            message: message.1,
        });
    }
    toml::from_str(text).map_err(|e| refine(text, &table, located(text, &e)))
}

/// A format error located only at its section (a tagged section is read as a whole, so the
/// parser knows no finer place), narrowed to the key at fault and its line.
fn refine(text: &str, table: &toml::Table, error: Error) -> Error {
    let Error::Syntax {
        key: section,
        message,
    } = &error
    else {
        return error;
    };
    let Some(entries) = table.get(section).and_then(toml::Value::as_table) else {
        return error;
    };
    let what = message
        .rsplit_once(" (line ")
        .map_or(message.as_str(), |(m, _)| m);
    let named = ["missing field `", "unknown field `"]
        .iter()
        .find_map(|p| what.strip_prefix(p))
        .and_then(|rest| rest.split_once('`'))
        .map(|(name, _)| name.to_string());
    // A wrong type names no key: the key is the one whose removal changes the error.
    let culprit = named.or_else(|| {
        entries
            .keys()
            .filter(|k| *k != "model")
            .find(|k| {
                let mut fewer = table.clone();
                if let Some(t) = fewer.get_mut(section).and_then(toml::Value::as_table_mut) {
                    t.remove(*k);
                }
                match toml::Value::Table(fewer).try_into::<Scenario>() {
                    Ok(_) => true,
                    Err(e) => shortened(e.message().trim()) != what,
                }
            })
            .cloned()
    });
    let Some(name) = culprit else {
        return error;
    };
    if name == *section {
        // An unknown section: the section is the key.
        return error;
    }
    let model = entries.get("model").and_then(toml::Value::as_str);
    let what = match model {
        Some(m) if what.contains(" field `") => format!("{what} in model \"{m}\""),
        _ => what.to_string(),
    };
    match line_of_key(text, section, &name) {
        Some((number, line)) => Error::Syntax {
            key: format!("{section}.{name}"),
            message: format!("{what} (line {number}: {})", quote(line)),
        },
        None => Error::Syntax {
            key: format!("{section}.{name}"),
            message: match message.rsplit_once(" (line ") {
                Some((_, place)) => format!("{what} (line {place}"),
                None => what,
            },
        },
    }
}

/// An error found in the document that `overrides` rewrote from `text`, placed where the user
/// wrote it: at the `--set` that gave the key, or at the key's line in `text` (the rewritten
/// document's lines are not the file's). A key left without its model by a `--set` of the
/// model alone is told to give the whole table.
pub(crate) fn relocated(error: Error, text: &str, overrides: &[super::Override]) -> Error {
    let Error::Syntax { key, message } = error else {
        return error;
    };
    let what = message
        .rsplit_once(" (line ")
        .map_or(message.as_str(), |(m, _)| m)
        .to_string();
    let (section, name) = key.rsplit_once('.').unwrap_or(("", key.as_str()));
    let given = overrides
        .iter()
        .rev()
        .find(|o| o.key == key || key.starts_with(&format!("{}.", o.key)));
    let message = if let Some(o) = given {
        format!("{what} (from --set {}={})", o.key, o.value)
    } else if let Some((number, line)) = line_of_key(text, section, name).or_else(|| {
        // A section at fault, or a key missing from it, is found by the section's header.
        [key.as_str(), section].iter().find_map(|wanted| {
            text.lines()
                .enumerate()
                .find(|(_, l)| header(l).as_deref() == Some(*wanted))
                .map(|(i, l)| (i + 1, l))
        })
    }) {
        let model = overrides
            .iter()
            .find(|o| o.key == format!("{section}.model"));
        match model {
            Some(o) => format!(
                "{what} (line {number}: {}); --set {}={} changes the model alone, and this \
                 key of the file's model stays: give the whole table, as --set '{section}={{model={}}}'",
                quote(line),
                o.key,
                o.value,
                toml::Value::String(o.value.trim_matches('"').to_string())
            ),
            None => format!("{what} (line {number}: {})", quote(line)),
        }
    } else {
        what
    };
    Error::Syntax { key, message }
}

/// The line that sets `name` in `[section]`, and its number.
fn line_of_key<'t>(text: &'t str, section: &str, name: &str) -> Option<(usize, &'t str)> {
    let mut inside = false;
    for (i, line) in text.lines().enumerate() {
        if let Some(h) = header(line) {
            inside = h == section;
        } else if inside {
            let key = line
                .split_once('=')
                .map(|(k, _)| k.trim().trim_matches('"'));
            if key == Some(name) {
                return Some((i + 1, line));
            }
        }
    }
    None
}

/// What moved since the previous format, if `table` is written in it.
fn moved(table: &toml::Table) -> Option<(String, String)> {
    if table.contains_key("drive") && !table.contains_key("aircraft") {
        return Some((
            "drive".to_string(),
            "this is a damper rig file (it has [drive] and no [aircraft]): run it with \
             `touchdown damper`"
                .to_string(),
        ));
    }
    let control = table.get("control").and_then(toml::Value::as_table);
    if let Some(control) = control {
        let old: Vec<&str> = ACTUATOR_KEYS
            .into_iter()
            .filter(|k| control.contains_key(*k))
            .collect();
        if let Some(first) = old.first() {
            return Some((
                format!("control.{first}"),
                format!(
                    "the actuator keys now live in [actuator]: move {} there",
                    old.iter()
                        .map(|k| format!("control.{k}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        }
    }
    let fluid = table.get("fluid").and_then(toml::Value::as_table)?;
    let herschel_bulkley =
        fluid.get("model").and_then(toml::Value::as_str) == Some("herschel-bulkley");
    (herschel_bulkley && fluid.contains_key("viscosity")).then(|| {
        (
            "fluid.viscosity".to_string(),
            "a Herschel-Bulkley fluid's consistency K [Pa·sⁿ] is now fluid.consistency \
             (it was fluid.viscosity)"
                .to_string(),
        )
    })
}

/// One `[control]` table written inline, as `model = "skyhook", gain = 2e3`, optionally with
/// its own actuator: `model = "constant", yield_stress = 25e3, actuator = { fail_time = 0.1 }`.
pub(super) fn inline_control(text: &str) -> Result<(ControlSpec, Option<ActuatorSpec>), Error> {
    let bad = |message: String| Error::Syntax {
        key: "--control".into(),
        message: format!("{message} in {}", quote(text)),
    };
    // A comment or a second line would let text after the table's end pass unread.
    if let Some(c) = text.chars().find(|c| matches!(c, '#' | '\n' | '\r')) {
        return Err(bad(format!(
            "{c:?} is not allowed: give the keys on one line, without comments"
        )));
    }
    let value: toml::Value = format!("{{ {text} }}")
        .parse()
        .map_err(|e: toml::de::Error| bad(e.message().trim().to_string()))?;
    let mut table = match value {
        toml::Value::Table(t) => t,
        _ => return Err(bad("not the keys of a table".into())),
    };
    let actuator = match table.remove("actuator") {
        Some(a) => Some(
            a.try_into::<ActuatorSpec>()
                .map_err(|e| bad(format!("actuator: {}", e.message().trim())))?,
        ),
        None => None,
    };
    if let Some(m) = moved(&toml::Table::from_iter([(
        "control".to_string(),
        toml::Value::Table(table.clone()),
    )])) {
        return Err(bad(format!("{}: {}", m.0, m.1)));
    }
    let control = toml::Value::Table(table)
        .try_into::<ControlSpec>()
        .map_err(|e| bad(e.message().trim().to_string()))?;
    Ok((control, actuator))
}

/// A TOML error as a message: the key at fault, what is wrong, and the line it is on.
fn located(text: &str, e: &toml::de::Error) -> Error {
    let message = shortened(e.message().trim());
    let Some(span) = e.span() else {
        return Error::Syntax {
            key: String::new(),
            message,
        };
    };
    let start = span.start.min(text.len());
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
    let line = &text[line_start..line_end];
    let number = text[..line_start].matches('\n').count() + 1;
    let section = text[..line_start].lines().rev().find_map(header);
    let key_here = line
        .split_once('=')
        .map(|(k, _)| k.trim().trim_matches('"').to_string())
        .filter(|k| !k.is_empty() && !k.starts_with('[') && !k.contains(' '));
    let key = match (header(line), section, key_here) {
        (Some(h), ..) => h,
        (None, Some(s), Some(k)) => format!("{s}.{k}"),
        (None, None, Some(k)) => k,
        (None, Some(s), None) => s,
        (None, None, None) => String::new(),
    };
    Error::Syntax {
        key,
        message: format!("{message} (line {number}: {})", quote(line)),
    }
}

/// A parser's message made readable: a float it quotes shown to 6 significant digits, a
/// string it quotes cut to 40 characters.
fn shortened(message: &str) -> String {
    const FLOAT: &str = "floating point `";
    const STRING: &str = "string \"";
    let mut out = message.to_string();
    if let Some(start) = out.find(FLOAT).map(|i| i + FLOAT.len())
        && let Some(len) = out[start..].find('`')
        && let Ok(v) = out[start..start + len].parse::<f64>()
    {
        out.replace_range(start..start + len, &Value(v).to_string());
    }
    if let Some(start) = out.find(STRING).map(|i| i + STRING.len()) {
        let end = out[start..].rfind("\", ").map_or(out.len(), |i| start + i);
        let quoted: String = out[start..end].chars().collect();
        if quoted.chars().count() > 40 {
            let cut: String = quoted.chars().take(40).collect();
            out.replace_range(start..end, &format!("{cut}…"));
        }
    }
    out
}

/// The section a `[header]` line opens.
fn header(line: &str) -> Option<String> {
    let t = line.trim();
    let inner = t.strip_prefix('[')?;
    let end = inner.find(']')?;
    Some(inner[..end].trim_matches(['[', ' ']).to_string())
}

/// A line in backquotes, cut to its first [`QUOTED_LINE`] characters.
fn quote(line: &str) -> String {
    let line = line.trim_end();
    let shown: String = line.chars().take(QUOTED_LINE).collect();
    if shown.len() < line.len() {
        format!("`{shown}…`")
    } else {
        format!("`{shown}`")
    }
}

/// Read a scenario or study file: a regular file of at most [`MAX_FILE_BYTES`], as UTF-8.
pub fn read(path: &std::path::Path) -> Result<String, Error> {
    read_bounded(path, MAX_FILE_BYTES, "a scenario file")
}

/// Read a regular file of at most `bound` bytes, as UTF-8; `what` names the kind of file in
/// the message when it is larger.
pub fn read_bounded(path: &std::path::Path, bound: u64, what: &str) -> Result<String, Error> {
    use std::io::Read;
    let fail = |reason: String| Error::Read {
        path: path.display().to_string(),
        reason,
    };
    let meta = std::fs::metadata(path).map_err(|e| fail(e.to_string()))?;
    if !meta.is_file() {
        return Err(fail("not a regular file".into()));
    }
    if meta.len() > bound {
        return Err(fail(format!(
            "{} bytes is larger than the most {what} may hold, {bound}",
            meta.len()
        )));
    }
    let file = std::fs::File::open(path).map_err(|e| fail(e.to_string()))?;
    let mut bytes = Vec::new();
    // The file may grow between the check and the read: read one byte past the bound at most.
    file.take(bound + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| fail(e.to_string()))?;
    if bytes.len() as u64 > bound {
        return Err(fail(format!(
            "larger than the most {what} may hold, {bound} bytes"
        )));
    }
    String::from_utf8(bytes).map_err(|e| fail(format!("not UTF-8 text: {e}")))
}
