//! The command on bad input: every class refused with exit 2 and the whole message, files
//! that are not regular or too large, a run that hits its step bound, output folders that
//! cannot be made or hold other files.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use common::*;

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
    let fields = "expected one of `title`, `aircraft`, `lift`, `gas`, `valve`, `fluid`, `damper`, \
                  `control`, `actuator`, `stops`, `friction`, `tyre`, `spin_up`, `simulation`";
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
    // What it had is written, for diagnosis: the summary says it failed and why, and the
    // history runs up to the failure.
    let summary = common::read_json(&dir.join("o/summary.json"));
    assert_eq!(summary["status"], "failed");
    let error = summary["error"].as_str().unwrap();
    assert!(
        error.starts_with("simulation failed: gave up after 100000 steps"),
        "{error}"
    );
    let history = std::fs::read_to_string(dir.join("o/history.csv")).unwrap();
    assert!(history.lines().count() > 2, "{history}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_spin_up_landing_too_fine_fore_aft_stays_within_its_bounds_under_a_memory_cap() {
    // A gram of axle on 1e8 N s/m: a fore-aft time scale of 1e-11 s. At a step bound of 1000
    // it stops there; at 5 000 000 within one vertical step's bound on its pieces. Either way
    // within a 1 GB address space, with a message and no staging left behind.
    let dir = scratch("fore-aft-bound");
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/spin-up.toml");
    for (max_steps, expected) in [
        (1000, "gave up after 1000 steps at t = "),
        (
            5_000_000,
            "the wheel's fore-aft motion took more than 65536 steps within one step",
        ),
    ] {
        let out = dir.join(format!("o-{max_steps}"));
        let command = format!(
            "ulimit -v 1000000 && exec {EXE} run {} --no-plots --out {} --set \
             spin_up.fore_aft_mass=1e-3 --set spin_up.fore_aft_damping=1e8 --set \
             simulation.max_steps={max_steps}",
            s(&scenario),
            s(&out)
        );
        let mut cmd = Command::new("bash");
        cmd.args(["-c", &command]);
        let o = wait_at_most(cmd, Duration::from_secs(120)).expect("ends within the limit");
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{stderr}");
        assert!(stderr.contains(expected), "{stderr}");
        let names: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert!(!names.iter().any(|n| n.contains("staging")), "{names:?}");
    }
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
    // Nor is a file, and a refused target leaves no lock file beside it.
    let afile = dir.join("afile");
    std::fs::write(&afile, "x").unwrap();
    let o = touchdown(&["run", "--out", s(&afile)]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        format!(
            "touchdown: --out {} is not a folder; choose a new or empty folder\n",
            afile.display()
        )
    );
    for name in [".mine.lock", ".afile.lock"] {
        assert!(!dir.join(name).exists(), "{name} left behind");
    }
    // A bad argument is clap's usage error, also status 2.
    assert_eq!(touchdown(&["run", "--bogus"]).status.code(), Some(2));
    let _ = std::fs::remove_dir_all(dir);
}
