//! The `touchdown` binary on good and bad input: files present and consistent with the
//! library, the reference rows reproduced, and every kind of bad input refused cleanly.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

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

/// The reference row of a scenario file (docs/model.md), from `scenarios/reference-results.toml`.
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
    // The reference 25 kPa row, to 0.5 %.
    for (key, want) in reference_row("default") {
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

/// Run with a scenario built from the default by replacing `from` with `to` (appending `to`
/// if `from` is empty); expect exit 2, exactly `message` on stderr after the file's name, and
/// no output folder.
fn refused(from: &str, to: &str, message: &str) {
    let dir = scratch("refused");
    let file = dir.join("bad.toml");
    let text = default_scenario();
    assert!(text.contains(from), "{from}");
    let bad = if from.is_empty() {
        text + to
    } else {
        text.replacen(from, to, 1)
    };
    std::fs::write(&file, bad).unwrap();
    let out = dir.join("out");
    let o = touchdown(&["run", s(&file), "--out", s(&out)]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert_eq!(
        stderr,
        format!("touchdown: {}: {message}\n", file.display())
    );
    assert!(!out.exists(), "output written");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn bad_input_of_every_kind_is_refused_cleanly() {
    let line = |n: usize, text: &str| format!("(line {n}: `{text}`)");
    // The number of the default scenario's first line that starts with `start`.
    let default = default_scenario();
    let at = |start: &str| default.lines().position(|l| l.starts_with(start)).unwrap() + 1;
    let end = default.lines().count();
    refused(
        "upper_mass = 1139.1 ",
        "upper_mass = = 1139.1",
        &format!(
            "aircraft.upper_mass: extra `=`, expected nothing {}",
            line(
                at("upper_mass"),
                "upper_mass = = 1139.1       # sprung mass m_u [kg]"
            )
        ),
    );
    let fields = "expected one of `aircraft`, `lift`, `gas`, `valve`, `fluid`, `control`, \
                  `actuator`, `stops`, `friction`, `tyre`, `simulation`";
    refused(
        "",
        "\n[brakes]\ntorque = 1.0\n",
        &format!(
            "brakes: unknown field `brakes`, {fields} {}",
            line(end + 2, "[brakes]")
        ),
    );
    refused(
        "[gas]",
        "[gaz]",
        &format!(
            "gaz: unknown field `gaz`, {fields} {}",
            line(at("[gas]"), "[gaz]")
        ),
    );
    refused(
        "[tyre]\n",
        "[tyre]\nradius = 0.3\n",
        &format!(
            "tyre.radius: unknown field `radius`, expected one of `stiffness`, `damping`, \
             `tension` in model \"linear\" {}",
            line(at("[tyre]") + 1, "radius = 0.3")
        ),
    );
    refused(
        "tension = false",
        "tension = 3",
        &format!(
            "tyre.tension: invalid type: integer `3`, expected a boolean {}",
            line(
                at("tension"),
                "tension = 3            # true: the paper's unclamped force, which may pull the w…"
            )
        ),
    );
    refused(
        "sink_speed = 3.2 ",
        "# sink_speed",
        &format!(
            "aircraft.sink_speed: missing field `sink_speed` {}",
            line(at("[aircraft]"), "[aircraft]")
        ),
    );
    refused(
        "model = \"bingham\"          # \"bingham\" | \"newtonian\" (viscosity) | \"herschel-bulkley\"",
        "model = \"casson\"",
        &format!(
            "fluid.model: unknown variant `casson`, expected one of `newtonian`, `bingham`, \
             `herschel-bulkley` {}",
            line(at("[fluid]") + 1, "model = \"casson\"")
        ),
    );
    refused(
        "gap = 0.0078 ",
        "# gap",
        &format!(
            "valve.gap: missing field `gap` in model \"mr\" {}",
            line(at("[valve]"), "[valve]")
        ),
    );
    refused(
        "[valve]\n",
        "[valve]\ndensity = 850.0\n",
        &format!(
            "valve.density: unknown field `density`, expected one of `hydraulic_area`, \
             `inactive_length`, `active_length`, `gap`, `diameter` in model \"mr\" {}",
            line(at("[valve]") + 1, "density = 850.0")
        ),
    );
    let text = default_scenario();
    let fluid = &text[text.find("[fluid]").unwrap()..text.find("[control]").unwrap()];
    refused(
        fluid,
        "",
        "invalid fluid: the MR valve (valve.model = \"mr\") needs a [fluid] section",
    );
}

#[test]
fn bad_values_are_refused_with_their_key_value_and_bound() {
    for (from, to, message) in [
        (
            "upper_mass = 1139.1",
            "upper_mass = -1139.1",
            "invalid aircraft.upper_mass: -1139.1 is below the least value 0.001",
        ),
        (
            "gap = 0.0078",
            "gap = 0.0",
            "invalid valve.gap: 0 is below the least value 1e-6",
        ),
        (
            "viscosity = 0.1",
            "viscosity = nan",
            "invalid fluid.viscosity: NaN is not a finite number",
        ),
        (
            "pressure = 662324.17",
            "pressure = inf",
            "invalid gas.pressure: inf is not a finite number",
        ),
        (
            "polytropic_index = 1.1",
            "polytropic_index = 0.8",
            "invalid gas.polytropic_index: 0.8 is below the least value 1",
        ),
        (
            "volume = 0.010",
            "volume = 0.005",
            "invalid gas.volume: 0.005 must exceed gas.area × gas.stroke = 0.00546 (the stroke would exhaust the gas)",
        ),
        (
            "yield_stress = 25000.0",
            "yield_stress = -3.0",
            "invalid control.yield_stress: -3 is below the least value 0",
        ),
        (
            "rtol = 1.0e-6",
            "rtol = 0.0",
            "invalid simulation.rtol: 0 is below the least value 1e-14",
        ),
        (
            "atol = 1.0e-9",
            "atol = 1e308",
            "invalid simulation.atol: 1e308 is above the largest value 1",
        ),
        (
            "diameter = 0.05",
            "diameter = 1e6",
            "invalid valve.diameter: 1e6 is above the largest value 10",
        ),
        (
            "stiffness = 5.0e5",
            "stiffness = 1e-300",
            "invalid tyre.stiffness: 1e-300 is below the least value 1",
        ),
        (
            "[simulation]",
            "[actuator]\nsample_rate = 1e12\n\n[simulation]",
            "invalid actuator.sample_rate: 1e12 is above the largest value 1e7",
        ),
        (
            "[simulation]",
            "[actuator]\nsample_rate = 2e6\n\n[simulation]",
            "invalid actuator.sample_rate: 2e6 Hz over simulation.duration = 1 s is more than 1e6 samples",
        ),
    ] {
        refused(from, to, message);
    }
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
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        "touchdown: --control: missing field `gain` in `model = \"skyhook\"`\n"
    );
    assert!(!bad.exists());
    // Not TOML at all.
    let o = touchdown(&["compare", "--out", s(&bad), "--control", "skyhook please"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!bad.exists());
    let _ = std::fs::remove_dir_all(dir);
}

/// Spawn the command and wait at most `limit`; `None` if it had to be killed.
fn wait_at_most(mut cmd: Command, limit: Duration) -> Option<Output> {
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

#[test]
fn paths_that_are_not_regular_files_or_too_large_are_refused_at_once() {
    let dir = scratch("paths");
    let fifo = dir.join("fifo.toml");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let big = dir.join("big.toml");
    std::fs::write(&big, "# padding\n".repeat(300_000)).unwrap();
    for (path, reason) in [
        (fifo.clone(), "not a regular file".to_string()),
        (PathBuf::from("/dev/zero"), "not a regular file".to_string()),
        (dir.clone(), "not a regular file".to_string()),
        (
            dir.join("nope.toml"),
            "No such file or directory (os error 2)".to_string(),
        ),
        (
            big.clone(),
            "3000000 bytes is larger than the most a scenario file may hold, 1048576".to_string(),
        ),
    ] {
        let mut cmd = Command::new(EXE);
        cmd.args(["run", s(&path), "--out", s(&dir.join("o"))]);
        let o = wait_at_most(cmd, Duration::from_secs(20)).expect("ends at once");
        assert_eq!(o.status.code(), Some(2));
        assert_eq!(
            String::from_utf8_lossy(&o.stderr),
            format!("touchdown: cannot read {}: {reason}\n", path.display())
        );
        assert!(!dir.join("o").exists());
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_run_that_hits_its_step_bound_ends_within_seconds() {
    let dir = scratch("bound");
    let file = dir.join("stiff.toml");
    // A wheel-hop frequency of 3e6 rad/s: an explicit method takes steps below 1 µs.
    let text = default_scenario()
        .replacen("lower_mass = 16.45", "lower_mass = 0.001", 1)
        .replacen("stiffness = 5.0e5", "stiffness = 1e10", 1)
        .replacen("max_steps = 500000", "max_steps = 100000", 1);
    std::fs::write(&file, text).unwrap();
    let mut cmd = Command::new(EXE);
    cmd.args(["run", s(&file), "--out", s(&dir.join("o"))]);
    let o = wait_at_most(cmd, Duration::from_secs(120)).expect("ends within the limit");
    assert_eq!(o.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.starts_with("touchdown: simulation failed: gave up after 100000 steps at t = "),
        "{stderr}"
    );
    assert!(!dir.join("o").exists());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn an_output_folder_that_cannot_be_made_is_refused() {
    let dir = scratch("io");
    // An output folder below a regular file cannot be created, even by root.
    let blocker = dir.join("file");
    std::fs::write(&blocker, "x").unwrap();
    let o = touchdown(&["run", "--out", s(&blocker.join("out"))]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        format!(
            "touchdown: cannot create the folder of --out {}: File exists (os error 17)\n",
            blocker.display()
        )
    );
    // A folder of other files is not replaced.
    let mine = dir.join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("thesis.tex"), "precious").unwrap();
    let o = touchdown(&["run", "--out", s(&mine)]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        format!(
            "touchdown: --out {} holds files touchdown did not write; choose a new or empty folder\n",
            mine.display()
        )
    );
    assert_eq!(
        std::fs::read_to_string(mine.join("thesis.tex")).unwrap(),
        "precious"
    );
    // A bad argument is clap's usage error, also status 2.
    assert_eq!(touchdown(&["run", "--bogus"]).status.code(), Some(2));
    let _ = std::fs::remove_dir_all(dir);
}

/// Every file of a folder, by name, with its bytes.
fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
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
fn leftovers(dir: &Path, prefix: &str) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(prefix))
        .collect()
}

/// A scenario of `duration` seconds at sink speed `sink` [m/s] in `dir`, and its path.
fn landing_file(dir: &Path, name: &str, sink: f64, duration: f64) -> PathBuf {
    let text = default_scenario()
        .replacen("sink_speed = 3.2 ", &format!("sink_speed = {sink} "), 1)
        .replacen("duration = 1.0 ", &format!("duration = {duration} "), 1);
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_command_replaces_the_whole_folder_and_leaves_no_stale_files() {
    let dir = scratch("stale");
    let out = dir.join("out");
    assert!(touchdown(&["compare", "--out", s(&out)]).status.success());
    assert!(out.join("compare.json").exists() && out.join("history-1.csv").exists());
    assert!(touchdown(&["run", "--out", s(&out)]).status.success());
    let names: Vec<String> = snapshot(&out).into_keys().collect();
    assert_eq!(
        names,
        [
            ".touchdown-output",
            "displacements.svg",
            "forces.svg",
            "history.csv",
            "load-stroke.svg",
            "summary.json",
            "velocities.svg"
        ]
    );
    assert!(leftovers(&dir, ".out.staging-").is_empty());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn concurrent_writers_never_mix_and_exactly_one_succeeds() {
    let dir = scratch("race");
    // Long enough (12 s of landing) that the two runs of a trial always overlap.
    let a = landing_file(&dir, "a.toml", 3.0, 12.0);
    let b = landing_file(&dir, "b.toml", 3.2, 12.0);
    // What each writes alone.
    for (file, reference) in [(&a, "ref-a"), (&b, "ref-b")] {
        assert!(
            touchdown(&["run", s(file), "--out", s(&dir.join(reference))])
                .status
                .success()
        );
    }
    let (ref_a, ref_b) = (snapshot(&dir.join("ref-a")), snapshot(&dir.join("ref-b")));
    let out = dir.join("out");
    for trial in 0..20 {
        let spawn = |file: &Path| {
            Command::new(EXE)
                .args(["run", s(file), "--out", s(&out)])
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        };
        let (first, second) = if trial % 2 == 0 { (&a, &b) } else { (&b, &a) };
        let one = spawn(first);
        let two = spawn(second);
        let results = [
            one.wait_with_output().unwrap(),
            two.wait_with_output().unwrap(),
        ];
        let ok: Vec<bool> = results.iter().map(|o| o.status.success()).collect();
        assert_eq!(
            ok.iter().filter(|&&x| x).count(),
            1,
            "trial {trial}: {ok:?}"
        );
        let loser = results.iter().find(|o| !o.status.success()).unwrap();
        assert_eq!(loser.status.code(), Some(2));
        assert_eq!(
            String::from_utf8_lossy(&loser.stderr),
            format!(
                "touchdown: {} is being written by another touchdown command; wait for it or \
                 choose another --out\n",
                out.display()
            )
        );
        let winner_is_first = ok[0];
        let want = if winner_is_first == (first == &a) {
            &ref_a
        } else {
            &ref_b
        };
        assert!(
            snapshot(&out) == *want,
            "trial {trial}: the folder is not the winner's"
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_write_failure_leaves_the_previous_results_byte_identical() {
    let dir = scratch("full");
    let out = dir.join("out");
    let old = landing_file(&dir, "old.toml", 3.0, 1.0);
    let new = landing_file(&dir, "new.toml", 3.2, 1.0);
    assert!(
        touchdown(&["run", s(&old), "--out", s(&out)])
            .status
            .success()
    );
    let before = snapshot(&out);
    // A file size limit makes a write fail part way (SIGXFSZ ignored: the write returns
    // EFBIG), at a different file and offset for each limit [512-byte blocks].
    for blocks in [0, 1, 7, 40, 150, 300] {
        let o = Command::new("sh")
            .arg("-c")
            .arg(format!(
                "trap '' XFSZ; ulimit -f {blocks}; exec \"$0\" run \"$1\" --out \"$2\""
            ))
            .args([EXE, s(&new), s(&out)])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1), "limit {blocks}");
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(
            stderr.starts_with(&format!("touchdown: cannot write {}/", out.display()))
                && stderr.ends_with(&format!(
                    ": File too large (os error 27); {} is unchanged\n",
                    out.display()
                )),
            "{stderr}"
        );
        assert!(
            snapshot(&out) == before,
            "limit {blocks}: the old results changed"
        );
        assert!(
            leftovers(&dir, ".out.staging-").is_empty(),
            "limit {blocks}"
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_kill_while_writing_leaves_the_old_or_the_new_results_whole() {
    let dir = scratch("kill");
    let out = dir.join("out");
    let old = landing_file(&dir, "old.toml", 3.0, 3.0);
    let new = landing_file(&dir, "new.toml", 3.2, 3.0);
    assert!(
        touchdown(&["run", s(&new), "--out", s(&dir.join("ref-new"))])
            .status
            .success()
    );
    let after = snapshot(&dir.join("ref-new"));
    assert!(
        touchdown(&["run", s(&old), "--out", s(&out)])
            .status
            .success()
    );
    let before = snapshot(&out);
    // How long a run takes, to spread the kills over it.
    let start = Instant::now();
    assert!(
        touchdown(&["run", s(&new), "--out", s(&dir.join("timing"))])
            .status
            .success()
    );
    let span = start.elapsed().as_micros() as u64;
    for trial in 0..16u64 {
        let mut child = Command::new(EXE)
            .args(["run", s(&new), "--out", s(&out)])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // Spread over the run by a fixed pseudo-random sequence.
        let at = (trial * 7919 % 16 + 1) * span / 17;
        std::thread::sleep(Duration::from_micros(at));
        let _ = child.kill(); // SIGKILL
        let _ = child.wait();
        let now = snapshot(&out);
        assert!(
            now == before || now == after,
            "trial {trial}: a mixed folder"
        );
        if now == after {
            // Put the old results back for the next trial.
            assert!(
                touchdown(&["run", s(&old), "--out", s(&out)])
                    .status
                    .success()
            );
        }
    }
    // The next run clears what the killed ones left.
    assert!(
        touchdown(&["run", s(&new), "--out", s(&out)])
            .status
            .success()
    );
    assert!(snapshot(&out) == after);
    assert!(leftovers(&dir, ".out.staging-").is_empty());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_closed_stdout_ends_quietly_and_a_full_one_is_an_error() {
    let dir = scratch("stdout");
    for args in [vec!["scenario"], vec!["run", "--out", s(&dir.join("o"))]] {
        let mut child = Command::new(EXE)
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take()); // the reader is gone before anything is written
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(0), "{args:?}");
        // Only the run's warnings, which go to stderr after the table.
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(
            stderr.lines().all(|l| l.starts_with("warning (")),
            "{args:?}: {stderr}"
        );
        let full = std::fs::File::create("/dev/full").unwrap();
        let o = Command::new(EXE).args(&args).stdout(full).output().unwrap();
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        assert_eq!(
            String::from_utf8_lossy(&o.stderr),
            "touchdown: cannot write to stdout: No space left on device (os error 28)\n"
        );
    }
    // The run's files were written before its table was printed.
    assert!(dir.join("o/summary.json").exists());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_bottoming_landing_is_the_loudest_thing_in_every_output() {
    let dir = scratch("bottom");
    let text = default_scenario().replacen("upper_mass = 1139.1 ", "upper_mass = 2500.0 ", 1);
    let file = dir.join("heavy.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("run");
    let o = touchdown(&["run", s(&file), "--out", s(&out)]);
    assert!(o.status.success());
    let stdout = String::from_utf8(o.stdout).unwrap();
    assert!(
        stdout.contains("| bottomed                        |      YES |    - |"),
        "{stdout}"
    );
    let stderr = String::from_utf8(o.stderr).unwrap();
    assert!(
        stderr.starts_with("warning (bottomed): the strut bottomed at t = "),
        "{stderr}"
    );
    let summary = read_json(&out.join("summary.json"));
    assert_eq!(summary["bottomed"], true);
    let impacts = summary["impacts"].as_array().unwrap();
    let bottom = impacts.iter().find(|i| i["stop"] == "bottom").unwrap();
    assert!(bottom["impulse"].as_f64().unwrap() > 0.0);
    assert!(bottom["energy_lost"].as_f64().unwrap() > 0.0);
    let kinds: Vec<&str> = summary["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["kind"].as_str().unwrap())
        .collect();
    assert!(
        kinds.contains(&"bottomed") && kinds.contains(&"efficiency-on-stop"),
        "{kinds:?}"
    );
    // The landing's peak is at least every strut force of the history, and far above the
    // first stroke's metered peak.
    let peak = summary["strut_force_peak"].as_f64().unwrap();
    let mut reader = csv::Reader::from_path(out.join("history.csv")).unwrap();
    let column = reader
        .headers()
        .unwrap()
        .iter()
        .position(|h| h == "strut_force")
        .unwrap();
    let history_max = reader
        .records()
        .map(|r| r.unwrap()[column].parse::<f64>().unwrap())
        .fold(f64::MIN, f64::max);
    assert!(peak >= history_max, "{peak} < {history_max}");
    assert!(peak > 2.0 * summary["strut_force_max"].as_f64().unwrap());
    // The parameters it ran with are in the file.
    assert_eq!(summary["parameters"]["aircraft"]["upper_mass"], 2500.0);
    // compare says it per run.
    let cmp = dir.join("cmp");
    let o = touchdown(&["compare", s(&file), "--out", s(&cmp)]);
    assert!(o.status.success());
    let stdout = String::from_utf8(o.stdout).unwrap();
    assert!(stdout.contains("| bottomed "), "{stdout}");
    let stderr = String::from_utf8(o.stderr).unwrap();
    assert!(
        stderr.contains("warning (inactive, bottomed): "),
        "{stderr}"
    );
    assert!(stderr.contains("warning (25 kPa, bottomed): "), "{stderr}");
    let c = read_json(&cmp.join("compare.json"));
    assert!(
        c["runs"]
            .as_array()
            .unwrap()
            .iter()
            .all(|r| r["bottomed"] == true)
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn the_history_names_each_event_once_and_repeats_no_row() {
    let dir = scratch("events");
    let out = dir.join("o");
    assert!(touchdown(&["run", "--out", s(&out)]).status.success());
    let summary = read_json(&out.join("summary.json"));
    let kinds: Vec<String> = summary["events"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["kind"].as_str().unwrap().to_string())
        .collect();
    let mut reader = csv::Reader::from_path(out.join("history.csv")).unwrap();
    let header = reader.headers().unwrap().clone();
    let columns: Vec<&str> = summary["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(header.iter().collect::<Vec<_>>(), columns);
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    let events: Vec<String> = rows
        .iter()
        .map(|r| r[18].to_string())
        .filter(|e| !e.is_empty())
        .collect();
    assert_eq!(events, kinds);
    for pair in rows.windows(2) {
        assert_ne!(pair[0], pair[1], "a repeated row");
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn overrides_and_no_plots_change_the_run_as_a_file_would() {
    let dir = scratch("set");
    let out = dir.join("set");
    let o = touchdown(&[
        "run",
        "--set",
        "aircraft.sink_speed=2.5",
        "--set",
        "friction={ model = \"coulomb\", force = 800.0 }",
        "--no-plots",
        "--out",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let names: Vec<String> = snapshot(&out).into_keys().collect();
    assert_eq!(names, [".touchdown-output", "history.csv", "summary.json"]);
    // The same as the file with those keys.
    let text = default_scenario()
        .replacen("sink_speed = 3.2 ", "sink_speed = 2.5 ", 1)
        .replacen(
            "[tyre]",
            "[friction]\nmodel = \"coulomb\"\nforce = 800.0\n\n[tyre]",
            1,
        );
    let file = dir.join("edited.toml");
    std::fs::write(&file, text).unwrap();
    let by_file = dir.join("file");
    assert!(
        touchdown(&["run", s(&file), "--out", s(&by_file)])
            .status
            .success()
    );
    let (a, b) = (
        read_json(&out.join("summary.json")),
        read_json(&by_file.join("summary.json")),
    );
    for key in ["stroke_max", "strut_force_peak", "efficiency"] {
        assert_eq!(a[key], b[key], "{key}");
    }
    assert_eq!(a["parameters"], b["parameters"]);
    // A bad override names its key.
    let o = touchdown(&[
        "run",
        "--set",
        "aircraft.sink_speed=-1",
        "--out",
        s(&dir.join("x")),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        "touchdown: invalid aircraft.sink_speed: -1 is below the least value 0\n"
    );
    let o = touchdown(&["run", "--set", "sink_speed", "--out", s(&dir.join("x"))]);
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        "touchdown: --set: give section.key=value, got \"sink_speed\"\n"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn compare_takes_several_designs_side_by_side() {
    let dir = scratch("designs");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let (a, b) = (
        root.join("reference-50kpa.toml"),
        root.join("reference-orifice.toml"),
    );
    let out = dir.join("cmp");
    let o = touchdown(&["compare", s(&a), s(&b), "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8(o.stdout).unwrap();
    assert!(
        stdout.starts_with("touchdown compare: reference-50kpa vs reference-orifice\n"),
        "{stdout}"
    );
    let c = read_json(&out.join("compare.json"));
    let runs = c["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    assert_eq!(runs[0]["label"], "reference-50kpa");
    assert_eq!(runs[1]["parameters"]["valve"]["model"], "orifice");
    let o = touchdown(&[
        "compare",
        s(&a),
        s(&b),
        "--control",
        "model = \"off\"",
        "--out",
        s(&out),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        "touchdown: --control compares laws on one scenario; give one scenario file, or none\n"
    );
    let _ = std::fs::remove_dir_all(dir);
}
