//! `touchdown sweep` and `touchdown merge` on study files: rows that equal single runs,
//! shards that merge into the unsharded file byte for byte, a killed study resumed into the
//! same file, the Slurm scripts, and bad studies refused.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

use common::*;

const GRID: &str = "sampling = \"grid\"\n\
    [[axis]]\nkey = \"aircraft.sink_speed\"\nvalues = [1.5, 2.5, 3.5]\n\
    [[axis]]\nkey = \"control.yield_stress\"\nstart = 0.0\nstop = 50e3\ncount = 4\n";

const LHS: &str = "sampling = \"latin-hypercube\"\ncount = 12\nseed = 7\n\
    [[axis]]\nkey = \"aircraft.upper_mass\"\nstart = 600.0\nstop = 2600.0\n\
    [[axis]]\nkey = \"tyre.stiffness\"\nstart = 2e5\nstop = 1e6\nscale = \"log\"\n";

/// Run `touchdown sweep STUDY ARGS... --out OUT` quietly and expect success.
fn swept(study: &Path, out: &Path, args: &[&str]) {
    let mut all = vec!["sweep", s(study), "--quiet", "--out", s(out)];
    all.extend_from_slice(args);
    let o = touchdown(&all);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn study(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// The rows of a results file, as (header, rows of cells).
fn rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut reader = csv::Reader::from_path(path).unwrap();
    let header = reader.headers().unwrap().iter().map(String::from).collect();
    let rows = reader
        .records()
        .map(|r| r.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

#[test]
fn each_row_is_the_run_of_its_point() {
    let dir = scratch("rows");
    for (name, text, points) in [("grid.toml", GRID, 12), ("lhs.toml", LHS, 12)] {
        let file = study(&dir, name, text);
        let out = dir.join(name.replace(".toml", ""));
        let o = touchdown(&["sweep", s(&file), "--quiet", "--out", s(&out)]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let (header, rows) = rows(&out.join("results.csv"));
        assert_eq!(rows.len(), points);
        assert_eq!(header[0], "index");
        let axes: Vec<String> = header[1..3].to_vec();
        // A sample of the rows against `touchdown run --set`.
        for row in rows.iter().step_by(5) {
            let single = dir.join(format!("single-{}", row[0]));
            let sets: Vec<String> = axes
                .iter()
                .zip(&row[1..3])
                .map(|(k, v)| format!("{k}={v}"))
                .collect();
            let mut args = vec!["run", "--no-plots", "--out", s(&single)];
            for set in &sets {
                args.extend(["--set", set.as_str()]);
            }
            assert!(touchdown(&args).status.success());
            let summary: serde_json::Value = serde_json::from_str(
                &std::fs::read_to_string(single.join("summary.json")).unwrap(),
            )
            .unwrap();
            for (key, cell) in header.iter().zip(row).skip(3) {
                if let Some(v) = summary[key.as_str()].as_f64() {
                    let cell: f64 = cell.parse().unwrap();
                    assert_eq!(cell.to_bits(), v.to_bits(), "{name} row {}: {key}", row[0]);
                }
            }
            assert_eq!(row[header.len() - 2], "ok");
        }
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("study.json")).unwrap())
                .unwrap();
        assert_eq!(summary["points"], points);
        assert_eq!(summary["failed"], 0);
        assert_eq!(summary["hash"].as_str().unwrap().len(), 64);
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn shards_merge_into_the_unsharded_file_byte_for_byte() {
    let dir = scratch("shards");
    let file = study(&dir, "grid.toml", GRID);
    let whole = dir.join("whole");
    swept(&file, &whole, &[]);
    let mut shards = Vec::new();
    for k in 0..5 {
        let out = dir.join(format!("shard-{k}"));
        let o = touchdown(&[
            "sweep",
            s(&file),
            "--quiet",
            "--shard",
            &format!("{k}/5"),
            "--out",
            s(&out),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        shards.push(out);
    }
    let merged = dir.join("merged");
    let mut args = vec!["merge".to_string(), s(&merged).to_string()];
    args.extend(shards.iter().map(|p| s(p).to_string()));
    let o = Command::new(EXE).args(&args).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read(merged.join("results.csv")).unwrap(),
        std::fs::read(whole.join("results.csv")).unwrap()
    );
    // The sweep plots the numbers it made, the merge reads them from the file: the same plots.
    let mut plotted = 0;
    for entry in std::fs::read_dir(&whole).unwrap() {
        let name = entry.unwrap().file_name();
        if name.to_string_lossy().ends_with(".svg") {
            assert_eq!(
                std::fs::read(merged.join(&name)).unwrap(),
                std::fs::read(whole.join(&name)).unwrap(),
                "{name:?}"
            );
            plotted += 1;
        }
    }
    assert!(plotted >= 7, "{plotted} plots");
    // A missing shard and a shard given twice are refused with the indices.
    let o = touchdown(&[
        "merge",
        s(&dir.join("bad")),
        s(&shards[0]),
        s(&shards[2]),
        s(&shards[2]),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.starts_with("touchdown: the shards do not cover the study once: missing indices: 2, 3, 7, 8, 9, 10, 11; indices in two shards: 4, 5, 6"),
        "{stderr}"
    );
    // A shard of another study is refused.
    let other = study(&dir, "other.toml", &GRID.replace("3.5]", "3.6]"));
    let foreign = dir.join("foreign");
    assert!(
        touchdown(&[
            "sweep",
            s(&other),
            "--quiet",
            "--shard",
            "1/5",
            "--out",
            s(&foreign)
        ])
        .status
        .success()
    );
    let o = touchdown(&["merge", s(&dir.join("bad")), s(&shards[0]), s(&foreign)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is a shard of another study"));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_killed_study_resumed_equals_an_uninterrupted_one() {
    let dir = scratch("resume");
    // Enough landings that a kill lands in the middle (several blocks of rows).
    let text = "sampling = \"grid\"\n[[axis]]\nkey = \"aircraft.sink_speed\"\nstart = 1.0\nstop = 4.0\ncount = 50\n\
                [[axis]]\nkey = \"control.yield_stress\"\nstart = 0.0\nstop = 50e3\ncount = 60\n";
    let file = study(&dir, "big.toml", text);
    let whole = dir.join("whole");
    swept(&file, &whole, &["--no-plots"]);
    let out = dir.join("out");
    let mut killed_mid_way = false;
    let partial = dir.join(".out.staging-resumable/results.csv");
    let rows_written = || std::fs::read_to_string(&partial).map_or(0, |text| text.lines().count());
    // Killed once the staging file holds a first block of rows, then later ones: whatever the
    // machine's speed, each kill lands while rows are being written.
    for least_rows in [2, 600, 1500] {
        let _ = std::fs::remove_dir_all(&out);
        let mut child = Command::new(EXE)
            .args(["sweep", s(&file), "--quiet", "--no-plots", "--out", s(&out)])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        while rows_written() < least_rows && child.try_wait().unwrap().is_none() {
            std::thread::sleep(Duration::from_millis(2));
        }
        let _ = child.kill();
        let status = child.wait().unwrap();
        if !status.success() && partial.exists() {
            let rows = rows_written();
            killed_mid_way |= rows > 1 && rows < 3001;
            let o = touchdown(&[
                "sweep",
                s(&file),
                "--quiet",
                "--no-plots",
                "--resume",
                "--out",
                s(&out),
            ]);
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            assert_eq!(
                std::fs::read(out.join("results.csv")).unwrap(),
                std::fs::read(whole.join("results.csv")).unwrap(),
                "resumed after a kill at {rows} rows"
            );
        }
    }
    assert!(killed_mid_way, "no kill landed in the middle of the study");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn slurm_scripts_run_the_shards_as_an_array_and_merge_after_them() {
    let dir = scratch("slurm");
    let file = study(&dir, "grid.toml", GRID);
    let out = dir.join("cluster");
    let o = touchdown(&["sweep", s(&file), "--slurm", "4", "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let shard = std::fs::read_to_string(out.join("shard.sh")).unwrap();
    for line in [
        "#SBATCH --array=0-3",
        "#SBATCH --requeue",
        "#SBATCH --open-mode=append",
    ] {
        assert!(shard.contains(line), "{line} not in {shard}");
    }
    assert!(shard.contains("--shard \"$SLURM_ARRAY_TASK_ID/4\" --resume"));
    let submit = std::fs::read_to_string(out.join("submit.sh")).unwrap();
    assert!(
        submit.contains("--dependency=afterok:\"$array\""),
        "{submit}"
    );
    for script in ["shard.sh", "merge.sh", "submit.sh"] {
        let check = Command::new("bash")
            .arg("-n")
            .arg(out.join(script))
            .status()
            .unwrap();
        assert!(check.success(), "{script} is not valid bash");
    }
    // What a job runs, run here: each array task, then the merge, equals the unsharded study.
    for k in 0..4 {
        let o = Command::new("bash")
            .arg(out.join("shard.sh"))
            .env("SLURM_ARRAY_TASK_ID", k.to_string())
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    assert!(
        Command::new("bash")
            .arg(out.join("merge.sh"))
            .status()
            .unwrap()
            .success()
    );
    let whole = dir.join("whole");
    swept(&file, &whole, &["--no-plots"]);
    assert_eq!(
        std::fs::read(out.join("results/results.csv")).unwrap(),
        std::fs::read(whole.join("results.csv")).unwrap()
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_path_that_would_break_out_of_a_slurm_script_is_refused_and_every_path_is_absolute() {
    let dir = scratch("slurm-paths");
    let file = study(&dir, "grid.toml", GRID);
    // A newline would end the `#SBATCH --output=` line (which cannot be quoted) and run the
    // next one: refused before anything is written.
    let out = dir.join("out/nl\ntouch PWNED\n#");
    let o = Command::new(EXE)
        .current_dir(&dir)
        .args(["sweep", s(&file), "--slurm", "2", "--out", s(&out)])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.starts_with("touchdown: --out: \"")
            && stderr.contains("holds the control character '\\n'"),
        "{stderr}"
    );
    assert!(!dir.join("out").exists(), "something was written");
    assert!(!dir.join("PWNED").exists());
    // A relative --out: the #SBATCH lines name it absolutely, like every other path.
    let o = Command::new(EXE)
        .current_dir(&dir)
        .args(["sweep", "grid.toml", "--slurm", "2", "--out", "cluster"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let absolute = std::path::absolute(dir.join("cluster")).unwrap();
    for script in ["shard.sh", "merge.sh"] {
        let text = std::fs::read_to_string(dir.join("cluster").join(script)).unwrap();
        let output = text
            .lines()
            .find(|l| l.starts_with("#SBATCH --output="))
            .unwrap();
        assert!(
            output.starts_with(&format!("#SBATCH --output={}/logs/", absolute.display())),
            "{output}"
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn an_axis_the_base_scenario_does_not_take_is_refused_before_any_landing() {
    let dir = scratch("bad-key");
    for (key, why) in [
        ("aircraft.bogus", "unknown field `bogus`"),
        ("valve.strokes", "unknown field `strokes`"),
        ("lift.ratio", "unknown field `ratio`"),
    ] {
        // No `sampling`: a grid.
        let file = study(
            &dir,
            "key.toml",
            &format!("[[axis]]\nkey = \"{key}\"\nvalues = [1.0, 2.0]\n"),
        );
        let out = dir.join("o");
        let o = touchdown(&["sweep", s(&file), "--quiet", "--out", s(&out)]);
        assert_eq!(o.status.code(), Some(2), "{key}");
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(
            stderr.starts_with(&format!(
                "touchdown: {}: axis[0].key: {key} is not a key the base scenario takes: {why}",
                file.display()
            )),
            "{stderr}"
        );
        assert!(!out.exists(), "{key}: a results folder was written");
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn bad_studies_and_failed_landings_are_reported() {
    let dir = scratch("bad");
    let file = study(
        &dir,
        "bad.toml",
        "sampling = \"zip\"\n[[axis]]\nkey = \"aircraft.sink_speed\"\nvalues = [1.0]\n[[axis]]\nkey = \"gas.stroke\"\nvalues = [0.3, 0.2]\n",
    );
    let o = touchdown(&["sweep", s(&file), "--out", s(&dir.join("o"))]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        format!(
            "touchdown: {}: axis[1]: 2 values beside 1: zip takes axes of one length\n",
            file.display()
        )
    );
    // A point out of range is a failed row, not the end of the study; the exit says so.
    let file = study(
        &dir,
        "range.toml",
        "sampling = \"grid\"\n[[axis]]\nkey = \"aircraft.sink_speed\"\nvalues = [2.0, 50.0, 3.0]\n",
    );
    let out = dir.join("range");
    let o = touchdown(&["sweep", s(&file), "--quiet", "--no-plots", "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(1));
    let (header, rows) = rows(&out.join("results.csv"));
    assert_eq!(rows.len(), 3);
    let status = header.iter().position(|h| h == "status").unwrap();
    let statuses: Vec<&str> = rows.iter().map(|r| r[status].as_str()).collect();
    assert_eq!(statuses, ["ok", "failed", "ok"]);
    assert_eq!(
        rows[1][status + 1],
        "invalid aircraft.sink_speed: 50 is above the largest value 20"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn the_scatters_colour_key_is_chosen_in_the_study_file() {
    let dir = scratch("colour");
    let base = "sampling = \"latin-hypercube\"\ncount = 40\nseed = 1\n[[axis]]\nkey = \"aircraft.sink_speed\"\n\
                start = 1.5\nstop = 3.0\n[[axis]]\nkey = \"control.yield_stress\"\nstart = 0.0\n\
                stop = 40e3\n";
    let bar = |colour: Option<&str>| {
        let file = dir.join("study.toml");
        let text = match colour {
            Some(c) => format!("{base}[plot]\ncolour = {c:?}\n"),
            None => base.to_string(),
        };
        std::fs::write(&file, text).unwrap();
        let out = dir.join("out");
        let o = touchdown(&["sweep", s(&file), "--quiet", "--out", s(&out)]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(out.join("stroke_max-vs-aircraft.sink_speed.svg")).unwrap()
    };
    // By default the next axis; by a metric; by nothing (no colour bar's label). The colour
    // bar reads in engineering units: 0-40 kPa, forces in kN.
    assert!(bar(None).contains("control.yield_stress [kPa]"));
    assert!(bar(Some("strut_force_peak")).contains("peak strut force, whole landing [kN]"));
    let plain = bar(Some("none"));
    assert!(!plain.contains("control.yield_stress [kPa]"));
    // A key that is neither is refused by its name.
    std::fs::write(
        dir.join("bad.toml"),
        format!("{base}[plot]\ncolour = \"strok\"\n"),
    )
    .unwrap();
    let o = touchdown(&[
        "sweep",
        s(&dir.join("bad.toml")),
        "--out",
        s(&dir.join("bad")),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("plot.colour: \"strok\" is neither"));
    let _ = std::fs::remove_dir_all(dir);
}
