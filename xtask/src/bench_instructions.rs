//! The instruction counts of `cargo xtask bench`: callgrind on whole landings, which do not
//! depend on the machine's load. One landing is the count of two landings less that of one
//! (`benches/examples/landings.rs`); a study landing is the count of an 800-landing
//! `touchdown sweep` less a 400-landing one, over 400, on one thread.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};

use crate::reproduce::path;

/// The targets the counts are held against [instructions].
const DEFAULT_TARGET: f64 = 1.2e6;
const STUDY_TARGET: f64 = 1.3e6;

/// The parts added one at a time to the default scenario: a name, the section, its table.
const PARTS: [(&str, &str, &str); 3] = [
    (
        "strut friction",
        "friction",
        "model = \"coulomb\"\nforce = 800.0\ngas_coefficient = 0.02\n",
    ),
    (
        "elastic stops",
        "stops",
        "model = \"elastic\"\nstiffness = 5.0e7\ndamping = 2.0e4\n",
    ),
    (
        "table tyre (the linear tyre's law as four points)",
        "tyre",
        "model = \"table\"\ndeflections = [0.0, 0.02, 0.05, 0.1]\nforces = [0.0, 10000.0, 25000.0, 50000.0]\ndamping = 0.0\n",
    ),
];

/// Instructions counted by callgrind for `command`.
fn callgrind(root: &Path, command: &mut Command) -> Result<u64> {
    let out_file = root.join("target/callgrind.out");
    let mut valgrind = Command::new("valgrind");
    valgrind
        .arg("--tool=callgrind")
        .arg(format!("--callgrind-out-file={}", path(&out_file)?))
        .arg(command.get_program())
        .args(command.get_args());
    for (key, value) in command.get_envs() {
        if let Some(value) = value {
            valgrind.env(key, value);
        }
    }
    let out = valgrind.output().context("run valgrind")?;
    let log = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() {
        bail!("valgrind {:?} failed: {log}", command.get_program());
    }
    log.lines()
        .find_map(|l| l.split("Collected :").nth(1))
        .and_then(|n| n.trim().parse().ok())
        .with_context(|| format!("no instruction count from callgrind: {log}"))
}

/// One landing of the example: `N = 2` less `N = 1`, with the history `interval` [s] and an
/// optional scenario file or `compiled-out`.
fn landing(root: &Path, interval: &str, which: Option<&str>) -> Result<u64> {
    let exe = root.join("target/release/examples/landings");
    let run = |runs: &str| {
        let mut command = Command::new(&exe);
        command.args([runs, interval]);
        if let Some(which) = which {
            command.arg(which);
        }
        callgrind(root, &mut command)
    };
    Ok(run("2")?.saturating_sub(run("1")?))
}

/// The default scenario with `section` replaced by `table`, written to `dir/<section>.toml`.
fn with_part(default_toml: &Path, dir: &Path, section: &str, table: &str) -> Result<PathBuf> {
    let text = fs::read_to_string(default_toml)?;
    let mut scenario: toml::Table = text.parse().context("parse the default scenario")?;
    let mut part: toml::Table = table.parse().context("parse a part's table")?;
    if section == "tyre" {
        // The table tyre keeps the linear tyre's damping and tension.
        let tyre = scenario.get("tyre").and_then(toml::Value::as_table);
        for key in ["damping", "tension"] {
            if let Some(v) = tyre.and_then(|t| t.get(key)) {
                part.insert(key.to_string(), v.clone());
            }
        }
    }
    scenario.insert(section.to_string(), toml::Value::Table(part));
    let file = dir.join(format!("{section}.toml"));
    fs::write(&file, toml::to_string(&scenario)?)?;
    Ok(file)
}

/// A grid over the default gear of `count` yield stresses by 20 sink speeds.
fn study_grid(count: u32) -> String {
    format!(
        "sampling = \"grid\"\n[[axis]]\nkey = \"aircraft.sink_speed\"\nstart = 1.0\nstop = 4.0\ncount = 20\n[[axis]]\nkey = \"control.yield_stress\"\nstart = 0.0\nstop = 45e3\ncount = {count}\n"
    )
}

/// One study landing: `touchdown sweep` of 800 landings less 400, over 400, on one thread.
fn study_landing(root: &Path, exe: &Path, dir: &Path, sets: &[&str]) -> Result<f64> {
    let mut counts = Vec::new();
    for count in [20, 40] {
        let study = dir.join(format!("study-{count}.toml"));
        fs::write(&study, study_grid(count))?;
        let out = dir.join(format!("study-{count}"));
        if out.exists() {
            fs::remove_dir_all(&out)?;
        }
        let mut command = Command::new(exe);
        command
            .args(["sweep", path(&study)?, "--quiet", "--out", path(&out)?])
            .env("RAYON_NUM_THREADS", "1");
        for set in sets {
            command.args(["--set", set]);
        }
        counts.push(callgrind(root, &mut command)?);
    }
    Ok(counts[1].saturating_sub(counts[0]) as f64 / 400.0)
}

/// The right-hand-side evaluations of one landing (`touchdown run`, summary.json's
/// `solver.evaluations`): of `file`, or of the embedded default.
fn evaluations(exe: &Path, dir: &Path, file: Option<&Path>, name: &str) -> Result<f64> {
    let out = dir.join(format!("evaluations-{name}"));
    let mut command = Command::new(exe);
    command.arg("run");
    if let Some(file) = file {
        command.arg(path(file)?);
    }
    let status = command
        .args(["--out", path(&out)?])
        .stdout(std::process::Stdio::null())
        .status()?;
    anyhow::ensure!(status.success(), "touchdown run for {name} failed");
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json"))?)?;
    summary["solver"]["evaluations"]
        .as_f64()
        .with_context(|| format!("{name}: no solver.evaluations in summary.json"))
}

fn millions(n: f64) -> String {
    format!("{:.3} M", n / 1e6)
}

/// The section: the default landing (history and metrics), the same gear with its absent
/// parts compiled out, each part added, and a study landing; printed to stderr as well.
pub fn section(root: &Path, exe: &Path, default_toml: &Path, md: &mut String) -> Result<()> {
    if Command::new("valgrind").arg("--version").output().is_err() {
        md.push_str(
            "## Instructions per landing\n\n(valgrind not found: no instruction count.)\n\n",
        );
        return Ok(());
    }
    crate::reproduce::build_release(root, "touchdown-benches", &["--example", "landings"])?;
    let dir = root.join("target/bench-instructions");
    fs::create_dir_all(&dir)?;
    let history = landing(root, "0.001", None)? as f64;
    let metrics = landing(root, "10", None)? as f64;
    let compiled_out = landing(root, "10", Some("compiled-out"))? as f64;
    let mut parts = Vec::new();
    for (name, section, table) in PARTS {
        let file = with_part(default_toml, &dir, section, table)?;
        parts.push((name, landing(root, "10", Some(path(&file)?))? as f64));
    }
    let spin_up = root.join("scenarios/spin-up.toml");
    parts.push((
        "spin-up and springback (`scenarios/spin-up.toml`)",
        landing(root, "10", Some(path(&spin_up)?))? as f64,
    ));
    let damped = root.join("scenarios/spencer-gear.toml");
    let damped_full = landing(root, "10", Some(path(&damped)?))? as f64;
    // Over the first 0.4 s (the impact and the rebound): the valve's strut sticks at the
    // maximum stroke, where a damper without a yield keeps turning small hysteresis loops.
    let short = |file: &Path, name: &str| -> Result<f64> {
        let text = fs::read_to_string(file)?;
        let mut scenario: toml::Table = text.parse().context("parse a scenario")?;
        let simulation = scenario
            .entry("simulation")
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        if let Some(t) = simulation.as_table_mut() {
            t.insert("duration".into(), toml::Value::Float(0.4));
        }
        let short = dir.join(format!("{name}-0.4s.toml"));
        fs::write(&short, toml::to_string(&scenario)?)?;
        Ok(landing(root, "10", Some(path(&short)?))? as f64)
    };
    let valve_evaluations = evaluations(exe, &dir, None, "default")?;
    let damped_evaluations = evaluations(exe, &dir, Some(&damped), "spencer-gear")?;
    let valve_short = short(default_toml, "default")?;
    let damped_short = short(&damped, "spencer-gear")?;
    let study = study_landing(root, exe, &dir, &[])?;
    let undecided = study_landing(root, exe, &dir, &["simulation.redecide_rtol=1e-6"])?;

    let mut s = String::new();
    s.push_str("## Instructions per landing\n\n");
    s.push_str("Counted by callgrind, so they do not depend on the machine's load. A landing is the count of\n`cargo run --release -p touchdown-benches --example landings 2 <interval> [scenario]` less that\nof `... landings 1 ...`; a study landing is the count of `RAYON_NUM_THREADS=1 touchdown sweep\nstudy.toml --quiet` on a grid of 20 sink speeds (1-4 m/s) by 40 yield stresses (0-45 kPa) less\nthat on 20 by 20, over 400 (the study files are written to `target/bench-instructions/`).\n\n");
    s.push_str("| landing | instructions | against the default |\n|---|---:|---:|\n");
    let mut row = |name: &str, count: f64| {
        s.push_str(&format!(
            "| {name} | {} | {:.3}x |\n",
            millions(count),
            count / metrics
        ));
    };
    row("default, 1 ms history", history);
    row("default, metrics only", metrics);
    row(
        "default with its absent parts compiled out (`landings 2 10 compiled-out`)",
        compiled_out,
    );
    for (name, count) in &parts {
        row(&format!("default + {name}"), *count);
    }
    row(
        "the Spencer damper identified from the valve (`scenarios/spencer-gear.toml`)",
        damped_full,
    );
    row("a study landing (the grid above, no history)", study);
    row(
        "the same without re-decision (`--set simulation.redecide_rtol=1e-6`)",
        undecided,
    );
    s.push('\n');
    s.push_str(&format!(
        "Targets: the default landing with its metrics at most {} ({}), a study landing at most\n{} ({}); a gear without friction, tables, elastic stops or spin-up costs what it costs\nwith them compiled out (`compiled-out` builds the default gear from concrete part types with\nnone of them): {:+.1} %. Each landing runs as `touchdown::simulate` runs it: the common\ncomposition (an MR valve with a Bingham fluid, the linear tyre, the tanh lift, no friction)\nthrough its concrete types, any other through the scenario's part enums, which the friction\nand table-tyre rows pay beside their part.\n\n",
        millions(DEFAULT_TARGET),
        if metrics <= DEFAULT_TARGET { "met" } else { "not met" },
        millions(STUDY_TARGET),
        if study <= STUDY_TARGET { "met" } else { "not met" },
        100.0 * (metrics / compiled_out - 1.0),
    ));
    s.push_str(&format!(
        "A landing on a damper with internal state costs {:.2}x the valve's over the default's\n\
         1 s and {:.2}x over its first 0.4 s (the impact and the rebound: {} against {}; target\n\
         at most 2x, {} there). Held, in the air after the top-out, the damper's states relax\n\
         at their pre-yield rate (1880 /s for this damper at 1.125 V) and take the implicit\n\
         kernel, so the steps grow there as the valve's do (docs/model.md, \"Step-size\n\
         control\"). What is left is the stroke's evaluations, {} over 1 s against the\n\
         valve's {} ({:.2}x; `touchdown run FILE`, summary.json's `solver.evaluations`), and\n\
         their cost, {:.2} k instructions each against {:.2} k. The evaluations are the model's:\n\
         where the stroke turns at its maximum, the valve's strut sticks rigid and Spencer's\n\
         creeps on its pre-yield stiffness, the wheel ringing on it, and there the steps follow\n\
         the accuracy as much as the stability (docs/model.md, \"Step-size control\"). At the\n\
         valve's cost per evaluation the damper's landing would cost {:.2}x; 2x asks at most\n\
         {:.2} k instructions an evaluation, its gear's evaluation and its states' rates, the\n\
         kernel, the guards and the metrics included.\n\n",
        damped_full / metrics,
        damped_short / valve_short,
        millions(damped_short),
        millions(valve_short),
        if damped_short <= 2.0 * valve_short {
            "met"
        } else {
            "not met"
        },
        damped_evaluations,
        valve_evaluations,
        damped_evaluations / valve_evaluations,
        damped_full / damped_evaluations / 1e3,
        metrics / valve_evaluations / 1e3,
        damped_evaluations / valve_evaluations,
        2.0 * metrics / damped_evaluations / 1e3,
    ));
    eprint!("{s}");
    md.push_str(&s);
    Ok(())
}
