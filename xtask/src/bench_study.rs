//! The design-study figures of `cargo xtask bench`: `touchdown sweep` on one and two threads,
//! the accuracy a study buys with each tolerance, and a 10^6-landing grid's time and memory.

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;
use std::process::Command;

use anyhow::{Context, Result, bail};

use crate::reproduce::path;

/// A grid of the sweep figures, `count` by `count`: sink speed by yield stress on the default
/// gear.
fn grid(count: u32) -> String {
    format!(
        "sampling = \"grid\"\n[[axis]]\nkey = \"aircraft.sink_speed\"\nstart = 1.0\nstop = 4.0\ncount = {count}\n[[axis]]\nkey = \"control.yield_stress\"\nstart = 0.0\nstop = 45e3\ncount = {count}\n"
    )
}

/// Columns of `results.csv` that are not compared across tolerances: the index, the axes, the
/// status, the energy residual, which measures the integration itself, and the names of the
/// branch-sensitive metrics (read on their own).
const NOT_COMPARED: [&str; 7] = [
    "index",
    "aircraft.sink_speed",
    "control.yield_stress",
    "status",
    "error",
    "energy_residual_max",
    BRANCH_SENSITIVE,
];

/// The column naming, `;`-joined, the metrics of a landing that hang on a decision taken within
/// the integration's error (docs/model.md, "Branch-sensitive metrics").
const BRANCH_SENSITIVE: &str = "branch_sensitive";

/// Wall time [s] and peak memory [KB] of one `touchdown sweep` of `study` on `threads`, with
/// `--set` overrides.
fn sweep_once(
    exe: &Path,
    study: &Path,
    out: &Path,
    threads: &str,
    sets: &[String],
) -> Result<(f64, u64)> {
    let mut command = Command::new("/usr/bin/time");
    command.args(["-f", "%e %M"]).arg(exe).args([
        "sweep",
        path(study)?,
        "--quiet",
        "--no-plots",
        "--out",
        path(out)?,
    ]);
    for set in sets {
        command.args(["--set", set]);
    }
    let output = command
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .context("run /usr/bin/time touchdown sweep")?;
    if !output.status.success() {
        bail!(
            "touchdown sweep failed: {}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
    let log = String::from_utf8_lossy(&output.stderr);
    let last = log.lines().last().unwrap_or_default();
    let mut parts = last.split_whitespace();
    let seconds = parts
        .next()
        .and_then(|v| v.parse().ok())
        .context("no time")?;
    let kilobytes = parts
        .next()
        .and_then(|v| v.parse().ok())
        .context("no memory")?;
    Ok((seconds, kilobytes))
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Runs of the 10^6-landing grid, each a full sweep.
const MILLION_RUNS: usize = 3;

/// [`MILLION_RUNS`] sweeps of `study` on two threads with `sets`: the median time [s], the
/// fastest and slowest, and the largest peak memory [KiB].
fn timed_runs(exe: &Path, study: &Path, out: &Path, sets: &[String]) -> Result<Timed> {
    let mut times = Vec::new();
    let mut memory = 0;
    for _ in 0..MILLION_RUNS {
        let (t, m) = sweep_once(exe, study, out, "2", sets)?;
        times.push(t);
        memory = memory.max(m);
    }
    let median = median(&mut times);
    Ok(Timed {
        median,
        range: (times[0], times[times.len() - 1]),
        memory_mb: memory as f64 / 1024.0,
    })
}

/// What [`timed_runs`] measured.
struct Timed {
    median: f64,
    range: (f64, f64),
    memory_mb: f64,
}

impl Timed {
    /// `"<median> s (range <fastest>-<slowest> s)"`.
    fn seconds(&self) -> String {
        format!(
            "{:.1} s (range {:.1}-{:.1} s)",
            self.median, self.range.0, self.range.1
        )
    }

    fn verdict(&self) -> &'static str {
        if self.median <= 60.0 {
            "within"
        } else {
            "beyond"
        }
    }
}

/// The compared columns of a `results.csv`, by name, one value per row (`true`/`false` as 1/0,
/// an empty cell as NaN), and each row's branch-sensitive metrics.
struct Columns {
    values: BTreeMap<String, Vec<f64>>,
    flagged: Vec<Vec<String>>,
}

fn columns(file: &Path) -> Result<Columns> {
    let mut reader = csv::Reader::from_path(file).with_context(|| format!("read {file:?}"))?;
    let header: Vec<String> = reader.headers()?.iter().map(str::to_string).collect();
    let mut out: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    let mut flagged = Vec::new();
    for record in reader.records() {
        let record = record?;
        let mut names = Vec::new();
        for (name, field) in header.iter().zip(record.iter()) {
            if name == BRANCH_SENSITIVE {
                names = field
                    .split(';')
                    .filter(|n| !n.is_empty())
                    .map(str::to_string)
                    .collect();
            }
            if NOT_COMPARED.contains(&name.as_str()) {
                continue;
            }
            // An empty cell is a metric the landing does not have (no first stroke's end).
            let value = match field {
                "" => f64::NAN,
                "true" => 1.0,
                "false" => 0.0,
                v => v
                    .parse()
                    .with_context(|| format!("{file:?}: {name} = {v:?}"))?,
            };
            out.entry(name.clone()).or_default().push(value);
        }
        flagged.push(names);
    }
    Ok(Columns {
        values: out,
        flagged,
    })
}

/// Per compared column, the landings whose value deviates from the reference's by more than
/// 0.1 % (a flag: differs) where the run does not name the metric branch-sensitive, and the
/// worst such relative deviation; the landings with any; the landings the run flags.
struct Deviations {
    beyond: BTreeMap<String, (usize, f64)>,
    landings: usize,
    flagged: usize,
    rows: usize,
}

fn deviations(run: &Path, reference: &Path) -> Result<Deviations> {
    let (run, reference) = (columns(run)?, columns(reference)?);
    let rows = reference.values.values().next().map_or(0, Vec::len);
    let mut any = vec![false; rows];
    let mut beyond = BTreeMap::new();
    for (name, want) in &reference.values {
        let got = run.values.get(name).context(format!("no column {name}"))?;
        let mut count = 0;
        let mut worst = 0.0_f64;
        for (i, (&a, &b)) in got.iter().zip(want).enumerate() {
            if run.flagged.get(i).is_some_and(|names| names.contains(name)) {
                continue;
            }
            let scale = b.abs();
            let d = if a.is_nan() || b.is_nan() {
                if a.is_nan() && b.is_nan() {
                    0.0
                } else {
                    f64::INFINITY
                }
            } else if scale > 0.0 {
                (a - b).abs() / scale
            } else {
                (a - b).abs()
            };
            worst = worst.max(d);
            if d > 1e-3 {
                count += 1;
                any[i] = true;
            }
        }
        beyond.insert(name.clone(), (count, worst));
    }
    Ok(Deviations {
        beyond,
        landings: any.iter().filter(|&&a| a).count(),
        flagged: run.flagged.iter().filter(|names| !names.is_empty()).count(),
        rows,
    })
}

/// `touchdown sweep` of a 10 000-landing grid on one and two threads, in alternation (the
/// medians of three each, the ratio, the peak memory); the grid at each tolerance against
/// itself at rtol 1e-11; and one 10^6-landing grid.
pub fn section(root: &Path, exe: &Path, md: &mut String) -> Result<()> {
    if Command::new("/usr/bin/time").arg("true").output().is_err() {
        md.push_str("\n## Design studies\n\n`/usr/bin/time` is missing: not measured.\n");
        return Ok(());
    }
    let dir = root.join("target/bench-sweep");
    fs::create_dir_all(&dir)?;
    let study = dir.join("study.toml");
    fs::write(&study, grid(100))?;
    let (mut one, mut two, mut memory) = (Vec::new(), Vec::new(), 0_u64);
    for _ in 0..3 {
        let (t, m) = sweep_once(exe, &study, &dir.join("one"), "1", &[])?;
        one.push(t);
        memory = memory.max(m);
        let (t, m) = sweep_once(exe, &study, &dir.join("two"), "2", &[])?;
        two.push(t);
        memory = memory.max(m);
    }
    let (one, two) = (median(&mut one), median(&mut two));
    md.push_str(&format!(
        "\n## Design studies\n\n`/usr/bin/time -f \"%e %M\" touchdown sweep study.toml --quiet --no-plots` with\n`RAYON_NUM_THREADS` 1 and 2, three runs each in alternation (medians), on a 100 x 100 grid of\nthe default gear: sink speed 1-4 m/s by yield stress 0-45 kPa, default tolerances, no history\n(the study file is written to `target/bench-sweep/study.toml`).\n\n| threads | 10 000 landings | per landing |\n|---:|---:|---:|\n| 1 | {one:.2} s | {:.0} µs |\n| 2 | {two:.2} s | {:.0} µs |\n\n2 threads against 1: {:.2}x. Peak memory of any run: {:.1} MB.\n",
        one * 100.0,
        two * 100.0,
        one / two,
        memory as f64 / 1024.0,
    ));
    let loosest = tolerance_table(exe, &study, &dir, md)?;
    let hold_elsewhere = kept_back(root, exe, &dir, md, loosest)?;

    let million = dir.join("study-1e6.toml");
    fs::write(&million, grid(1000))?;
    let standard = timed_runs(exe, &million, &dir.join("million"), &[])?;
    md.push_str(&format!(
        "\nThe same grid at 1000 x 1000 (10^6 landings, `target/bench-sweep/study-1e6.toml`), 2 threads,\n{MILLION_RUNS} runs each (medians): at the default tolerances {} ({:.0} µs a landing), {} the 60 s\ntarget, peak memory {:.1} MB.\n",
        standard.seconds(),
        standard.median,
        standard.verdict(),
        standard.memory_mb,
    ));
    if let Some(rtol) = loosest {
        let loose = timed_runs(
            exe,
            &million,
            &dir.join("million-loose"),
            &tolerances(rtol, 1e-9),
        )?;
        let elsewhere = if hold_elsewhere {
            "The kept-back hypercubes hold at that tolerance too."
        } else {
            "The kept-back hypercubes do not all hold at that tolerance (above): it is a tolerance for\nthis gear's grid, not a general one."
        };
        md.push_str(&format!(
            "At rtol {rtol:.0e}, atol 1e-9, the loosest tolerance of the table that holds the grid to 0.1 % with at\nmost 1 % flagged: {}, {} the 60 s target, peak memory {:.1} MB. {elsewhere}\n",
            loose.seconds(),
            loose.verdict(),
            loose.memory_mb,
        ));
    }
    pgo_figures(root, exe, &dir, (&study, &million), md)
}

/// The profile-guided command of `cargo xtask pgo` against the standard one: the 100 x 100
/// grid on one thread, three runs each in alternation (medians, the ratio, whether the results
/// are the same to the bit), and the 10^6-landing grid on two threads.
fn pgo_figures(
    root: &Path,
    exe: &Path,
    dir: &Path,
    (grid, million): (&Path, &Path),
    md: &mut String,
) -> Result<()> {
    md.push_str(
        "
### The command built for speed

",
    );
    if let Err(e) = crate::pgo::profdata_tool() {
        md.push_str(&format!(
            "`cargo xtask pgo` cannot run here ({e}): not measured.
"
        ));
        return Ok(());
    }
    let fast = crate::pgo::build(root, false)?;
    let (mut standard, mut guided) = (Vec::new(), Vec::new());
    for _ in 0..3 {
        standard.push(sweep_once(exe, grid, &dir.join("one"), "1", &[])?.0);
        guided.push(sweep_once(&fast, grid, &dir.join("one-pgo"), "1", &[])?.0);
    }
    let (standard, guided) = (median(&mut standard), median(&mut guided));
    let same = fs::read(dir.join("one/results.csv"))? == fs::read(dir.join("one-pgo/results.csv"))?;
    let million = timed_runs(&fast, million, &dir.join("million-pgo"), &[])?;
    md.push_str(&format!(
        "`cargo xtask pgo` builds `target/pgo/touchdown`: profile-guided (trained on the default\nlanding and the default, orifice and spin-up gears' hypercubes, not on this grid) for this CPU\n(`-Ctarget-cpu=native`). The 100 x 100 grid on one thread, three runs each in alternation\n(medians): {standard:.2} s with the standard build, {guided:.2} s with this one ({:.2}x); its results.csv {}.\nThe 10^6-landing grid at the default tolerances on 2 threads, {MILLION_RUNS} runs (median): {}, {} the\n60 s target, peak memory {:.1} MB.\n",
        standard / guided,
        if same {
            "is the standard build's to the bit"
        } else {
            "DIFFERS from the standard build's"
        },
        million.seconds(),
        million.verdict(),
        million.memory_mb,
    ));
    Ok(())
}

/// The `--set` overrides of a sweep at `rtol`, `atol`.
fn tolerances(rtol: f64, atol: f64) -> Vec<String> {
    vec![
        format!("simulation.rtol={rtol:e}"),
        format!("simulation.atol={atol:e}"),
    ]
}

/// [`tolerances`] with the re-decision switched off (its floor at `rtol` itself): the flags
/// a landing raises before it is decided again.
fn undecided(rtol: f64, atol: f64) -> Vec<String> {
    let mut sets = tolerances(rtol, atol);
    sets.push(format!("simulation.redecide_rtol={rtol:e}"));
    sets
}

/// The landings of a sweep's `results.csv` that flag a metric.
fn flagged(results: &Path) -> Result<usize> {
    let c = columns(results)?;
    Ok(c.flagged.iter().filter(|names| !names.is_empty()).count())
}

/// Whether a study's deviations meet the target: no landing beyond 0.1 % in a metric it does
/// not flag, and at most 1 % of the landings flagged.
fn holds(d: &Deviations) -> bool {
    d.landings == 0 && d.flagged * 100 <= d.rows
}

/// The kept-back latin hypercubes of `benches/studies` (gears other than the default), each at
/// its scenario's tolerance against itself at rtol 1e-11, atol 1e-13, and at `loose` (atol
/// 1e-9) if given: whether every one holds there.
fn kept_back(
    root: &Path,
    exe: &Path,
    dir: &Path,
    md: &mut String,
    loose: Option<f64>,
) -> Result<bool> {
    let mut studies: Vec<_> = fs::read_dir(root.join("benches/studies"))?
        .map(|entry| entry.map(|e| e.path()))
        .collect::<Result<_, _>>()?;
    studies.retain(|p| p.extension().is_some_and(|e| e == "toml"));
    studies.sort();
    let loose_head = loose.map_or(String::new(), |r| {
        format!(" | at rtol {r:.0e}: flagged | beyond 0.1 %")
    });
    let loose_rule = if loose.is_some() { "|---:|---:" } else { "" };
    md.push_str(&format!("\nThe kept-back latin hypercubes of `benches/studies/` (other gears; each file says what it\nvaries), at their scenarios' tolerances (the default rtol 1e-6, atol 1e-9) against themselves\nat rtol 1e-11, atol 1e-13, 2 threads: the landings that flag a metric, those with a metric they\ndo not flag beyond 0.1 %, and the worst deviation of a metric not flagged; then the same two\ncounts at the grid's loosest tolerance that holds (atol 1e-9). \"Before re-decision\": the landings\nflagged with the re-decision switched off (`--set simulation.redecide_rtol=1e-6`); \"flagged\":\nthose still flagged once each was decided again (docs/model.md). \"Cost\": the sweep's time with\nthe re-decision against without, 2 threads, one run each.\n\n| study | landings | before re-decision | flagged | landings beyond 0.1 % | worst deviation not flagged | cost{loose_head} |\n|---|---:|---:|---:|---:|---|---:{loose_rule}|\n"));
    let mut all_hold = true;
    for study in studies {
        let name = study
            .file_stem()
            .and_then(|s| s.to_str())
            .context("a study's name")?;
        let (run, tight) = (dir.join(name), dir.join(format!("{name}-rtol-1e-11")));
        let before = dir.join(format!("{name}-undecided"));
        let (t_before, _) = sweep_once(exe, &study, &before, "2", &undecided(1e-6, 1e-9))?;
        let (t_after, _) = sweep_once(exe, &study, &run, "2", &[])?;
        sweep_once(exe, &study, &tight, "2", &tolerances(1e-11, 1e-13))?;
        let d = deviations(&run.join("results.csv"), &tight.join("results.csv"))?;
        let flagged_before = flagged(&before.join("results.csv"))?;
        eprintln!(
            "xtask: {name}: {flagged_before} of {} landings flagged before re-decision, {} after",
            d.rows, d.flagged
        );
        let worst = d
            .beyond
            .iter()
            .max_by(|a, b| a.1.1.total_cmp(&b.1.1))
            .map_or("none".to_string(), |(metric, (_, w))| {
                format!("{:.1e} ({metric})", w)
            });
        let loose_cells = match loose {
            Some(rtol) => {
                let out = dir.join(format!("{name}-rtol-{rtol:e}"));
                sweep_once(exe, &study, &out, "2", &tolerances(rtol, 1e-9))?;
                let l = deviations(&out.join("results.csv"), &tight.join("results.csv"))?;
                all_hold &= holds(&l);
                format!(" | {} | {}", l.flagged, l.landings)
            }
            None => String::new(),
        };
        md.push_str(&format!(
            "| `{name}` | {} | {flagged_before} | {} | {} | {worst} | {:.2}x{loose_cells} |\n",
            d.rows,
            d.flagged,
            d.landings,
            t_after / t_before,
        ));
    }
    Ok(all_hold)
}

/// The tolerances of the study table; the reference is rtol 1e-11, atol 1e-13.
const RTOLS: [f64; 4] = [1e-3, 1e-4, 1e-5, 1e-6];

/// The 100 x 100 grid at each of [`RTOLS`] (atol 1e-9) on 2 threads, each landing against
/// itself at rtol 1e-11: how many landings keep every metric within 0.1 %, and which do not.
/// Returns the loosest rtol at which the grid [`holds`].
fn tolerance_table(exe: &Path, study: &Path, dir: &Path, md: &mut String) -> Result<Option<f64>> {
    let sets = tolerances;
    let reference = dir.join("rtol-1e-11");
    sweep_once(exe, study, &reference, "2", &sets(1e-11, 1e-13))?;
    md.push_str("\nThe same grid at looser tolerances (`--set simulation.rtol=<rtol> --set simulation.atol=1e-9`,\n2 threads, one run each), every landing against itself at rtol 1e-11, atol 1e-13: the landings\nthat flag a metric `branch_sensitive` (docs/model.md), the landings with any metric of\n`results.csv` they do not flag (all but `energy_residual_max`) beyond 0.1 %, and per metric the\nlandings beyond it and the worst relative deviation. The target: none beyond, at most 1 % flagged.\n\"Before re-decision\": the landings flagged with it switched off (`--set simulation.redecide_rtol=<rtol>`).\n\n| rtol | 10 000 landings | 10^6 at this rate | before re-decision | flagged | landings beyond 0.1 % | metrics beyond 0.1 %: landings (worst) |\n|---:|---:|---:|---:|---:|---:|---|\n");
    let mut loosest = None;
    for rtol in RTOLS {
        let out = dir.join(format!("rtol-{rtol:e}"));
        let (t, _) = sweep_once(exe, study, &out, "2", &sets(rtol, 1e-9))?;
        let d = deviations(&out.join("results.csv"), &reference.join("results.csv"))?;
        let before = dir.join(format!("rtol-{rtol:e}-undecided"));
        sweep_once(exe, study, &before, "2", &undecided(rtol, 1e-9))?;
        let flagged_before = flagged(&before.join("results.csv"))?;
        eprintln!(
            "xtask: grid at rtol {rtol:e}: {flagged_before} of {} landings flagged before re-decision, {} after",
            d.rows, d.flagged
        );
        if loosest.is_none() && holds(&d) {
            loosest = Some(rtol);
        }
        let named: Vec<String> = d
            .beyond
            .iter()
            .filter(|(_, (count, _))| *count > 0)
            .map(|(name, (count, worst))| format!("{name}: {count} ({worst:.1e})"))
            .collect();
        let named = if named.is_empty() {
            "none".to_string()
        } else {
            named.join(", ")
        };
        md.push_str(&format!(
            "| {rtol:.0e} | {t:.2} s | {:.0} s | {flagged_before} | {} | {} | {named} |\n",
            t * 100.0,
            d.flagged,
            d.landings
        ));
    }
    Ok(loosest)
}
