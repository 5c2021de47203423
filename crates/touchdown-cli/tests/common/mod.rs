//! Helpers shared by the command's tests: the binary, scratch folders, the default scenario.

#![allow(dead_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use serde_json::Value;

pub const EXE: &str = env!("CARGO_BIN_EXE_touchdown");

/// A fresh, empty scratch folder for one test.
pub fn scratch(tag: &str) -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, Ordering::SeqCst);
    let dir = std::env::temp_dir().join(format!("touchdown-cli-{}-{tag}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

pub fn touchdown(args: &[&str]) -> Output {
    Command::new(EXE).args(args).output().expect("runs")
}

pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

pub fn read_json(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

pub fn default_scenario() -> String {
    String::from_utf8(touchdown(&["scenario"]).stdout).unwrap()
}

/// The reference row of a scenario file (docs/model.md), from `scenarios/reference-results.toml`.
pub fn reference_row(scenario: &str) -> Vec<(String, f64)> {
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

pub fn within(got: f64, want: f64, rel: f64) -> bool {
    (got - want).abs() <= rel * want.abs()
}

/// Spawn the command and wait at most `limit`; `None` if it had to be killed.
pub fn wait_at_most(mut cmd: Command, limit: Duration) -> Option<Output> {
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while start.elapsed() < limit {
        if child.try_wait().unwrap().is_some() {
            return Some(child.wait_with_output().unwrap());
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let _ = child.kill();
    let _ = child.wait();
    None
}

/// Every file of a folder, by name, with its bytes.
pub fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect()
}

/// The names in `dir` that start with `prefix`.
pub fn leftovers(dir: &Path, prefix: &str) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(prefix))
        .collect()
}

/// A scenario of `duration` seconds at sink speed `sink` [m/s] in `dir`, and its path.
pub fn landing_file(dir: &Path, name: &str, sink: f64, duration: f64) -> PathBuf {
    let text = default_scenario()
        .replacen("sink_speed = 3.2 ", &format!("sink_speed = {sink} "), 1)
        .replacen("duration = 1.0 ", &format!("duration = {duration} "), 1);
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}
