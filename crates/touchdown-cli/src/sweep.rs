//! `touchdown sweep` and `touchdown merge`: a study's landings in parallel, streamed to
//! `results.csv` in index order (blocks of landings run on every core, then are written in
//! order, so memory does not grow with the study), restartable, split in shards that merge
//! into the file one process would write, and sent to a Slurm cluster as a job array.

use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use rayon::prelude::*;
use serde_json::json;
use touchdown::Study;
use touchdown::dynamics::Metrics;
use touchdown::report::{Cell, metric_cells};

use crate::output::Output;
use crate::{Failure, pretty, print};

/// Landings run in parallel between two writes: the first block, and the most. Blocks double
/// while one takes less than [`BLOCK_TIME`], so rows reach the disk early and often.
const FIRST_BLOCK: u64 = 64;
const MOST_BLOCK: u64 = 4096;
const BLOCK_TIME: Duration = Duration::from_millis(500);
/// The most landings a study plots (its results file holds them all).
const MOST_PLOTTED: u64 = 100_000;

/// The columns of `results.csv`.
fn header(study: &Study) -> String {
    let mut cells = vec!["index".to_string()];
    cells.extend(study.keys().iter().map(|k| k.to_string()));
    cells.extend(study.metric_columns().iter().map(|c| c.to_string()));
    cells.push("status".into());
    cells.push("error".into());
    cells.join(",") + "\n"
}

/// A number as results.csv writes it: the shortest text that reads back to the same bits.
fn number(v: f64) -> String {
    format!("{v:?}")
}

/// One landing's row.
fn row(study: &Study, index: u64) -> String {
    let mut cells = vec![index.to_string()];
    cells.extend(study.point(index).into_iter().map(number));
    let metrics = |m: &Metrics| {
        metric_cells(m).into_iter().map(|cell| match cell {
            Cell::Number(v) => v.map(number).unwrap_or_default(),
            Cell::Flag(flag) => flag.to_string(),
        })
    };
    match study.run(index) {
        Ok(run) => {
            cells.extend(metrics(&run.metrics));
            cells.push("ok".into());
            cells.push(String::new());
        }
        Err(e) => {
            cells.extend(std::iter::repeat_n(
                String::new(),
                study.metric_columns().len(),
            ));
            cells.push("failed".into());
            // A CSV field: quoted, quotes doubled, on one line.
            let message = touchdown::report::one_line(&e).replace('"', "\"\"");
            cells.push(format!("\"{message}\""));
        }
    }
    cells.join(",") + "\n"
}

/// `K/N` of `--shard`.
pub fn parse_shard(text: &str) -> Result<(u64, u64), Failure> {
    let bad = || Failure::input(format!("--shard takes K/N with 0 <= K < N, got {text:?}"));
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (k, n) = (
        k.trim().parse::<u64>().map_err(|_| bad())?,
        n.trim().parse::<u64>().map_err(|_| bad())?,
    );
    if n == 0 || k >= n {
        return Err(bad());
    }
    Ok((k, n))
}

/// What `touchdown sweep` was asked.
pub struct SweepArgs<'a> {
    pub study: &'a Path,
    pub out: &'a Path,
    pub overrides: &'a [touchdown::scenario::Override],
    pub shard: Option<(u64, u64)>,
    pub resume: bool,
    pub quiet: bool,
    pub no_plots: bool,
}

/// Run a study (or one shard of it) into `out`.
pub fn sweep(args: &SweepArgs) -> Result<(), Failure> {
    let started = Instant::now();
    let study = Study::load(args.study, args.overrides)?;
    let (k, n) = args.shard.unwrap_or((0, 1));
    let range = study.shard(k, n)?;
    let output = Output::open_resumable(args.out, args.resume)?;
    // What a killed run left: its complete rows are kept, the rest is redone.
    let done = if args.resume {
        resumable_rows(&output, &study, (k, n))?
    } else {
        0
    };
    let journal = json!({ "hash": study.hash(), "shard": [k, n] });
    output.write("resume.json", pretty(&journal)?.as_bytes())?;
    let mut file = output.append("results.csv")?;
    if done == 0 {
        file.writer()
            .write_all(header(&study).as_bytes())
            .map_err(|e| output.write_error("results.csv", &e))?;
    }
    let total = range.end - range.start;
    let progress = Progress::new(total, done, args.quiet);
    let mut next = range.start + done;
    let mut block = FIRST_BLOCK;
    while next < range.end {
        let block_start = Instant::now();
        let end = (next + block).min(range.end);
        let indices: Vec<u64> = (next..end).collect();
        let rows: Vec<String> = indices
            .par_iter()
            .with_max_len(1)
            .map(|&i| row(&study, i))
            .collect();
        for text in &rows {
            file.writer()
                .write_all(text.as_bytes())
                .map_err(|e| output.write_error("results.csv", &e))?;
        }
        // A block on disk is a block a resumed run keeps.
        file.writer()
            .flush()
            .map_err(|e| output.write_error("results.csv", &e))?;
        next = end;
        progress.set(next - range.start);
        if block_start.elapsed() < BLOCK_TIME {
            block = (2 * block).min(MOST_BLOCK);
        }
    }
    progress.finish();
    output.finish(file)?;
    // Counted from the file, which holds the rows of a resumed run's earlier attempts too.
    let failed = failed_indices(&output.staging().join("results.csv"))?;
    let summary = json!({
        "study": serde_json::to_value(&study.spec).unwrap_or_default(),
        "hash": study.hash(),
        "points": study.len(),
        "shard": args.shard.map(|(k, n)| json!({ "index": k, "count": n, "first": range.start, "end": range.end })),
        "rows": total,
        "failed": failed.len(),
        "failed_indices": failed,
        "wall_time_s": started.elapsed().as_secs_f64(),
        "version": env!("CARGO_PKG_VERSION"),
    });
    output.write("study.json", pretty(&summary)?.as_bytes())?;
    let _ = std::fs::remove_file(output.staging().join("resume.json"));
    let plots = if args.no_plots || total > MOST_PLOTTED {
        Vec::new()
    } else {
        crate::study_plots::plots(&study, &output.staging().join("results.csv"))?
    };
    for (name, svg) in &plots {
        output.write(name, svg.as_bytes())?;
    }
    output.commit()?;
    let failed_count = summary["failed"].as_u64().unwrap_or(0);
    print(&format!(
        "touchdown sweep: {} landings{}, {failed_count} failed, in {:.1} s; wrote {}\n",
        total,
        args.shard.map_or(String::new(), |(k, n)| format!(
            " (shard {k}/{n} of {})",
            study.len()
        )),
        started.elapsed().as_secs_f64(),
        args.out.display()
    ))?;
    if failed_count > 0 {
        return Err(Failure::failed(format!(
            "{failed_count} landing(s) failed; their rows in results.csv say why"
        )));
    }
    Ok(())
}

/// The complete rows a killed run of this study and shard left in the staging folder (the
/// file cut after the last complete row); 0 if there are none, or they are another study's.
fn resumable_rows(output: &Output, study: &Study, shard: (u64, u64)) -> Result<u64, Failure> {
    let staging = output.staging();
    let journal = std::fs::read_to_string(staging.join("resume.json")).unwrap_or_default();
    let journal: serde_json::Value = serde_json::from_str(&journal).unwrap_or_default();
    let same = journal["hash"] == study.hash() && journal["shard"] == json!([shard.0, shard.1]);
    let path = staging.join("results.csv");
    let text = std::fs::read(&path).unwrap_or_default();
    let header = header(study);
    if !same || !text.starts_with(header.as_bytes()) {
        let _ = std::fs::remove_file(&path);
        return Ok(0);
    }
    let complete = text.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let rows = text[header.len()..complete]
        .iter()
        .filter(|&&b| b == b'\n')
        .count() as u64;
    let file = std::fs::OpenOptions::new()
        .write(true)
        .open(&path)
        .map_err(|e| output.write_error("results.csv", &e))?;
    file.set_len(complete as u64)
        .map_err(|e| output.write_error("results.csv", &e))?;
    Ok(rows)
}

/// The indices whose status is `failed` in a results file.
fn failed_indices(path: &Path) -> Result<Vec<u64>, Failure> {
    let file = std::fs::File::open(path)
        .map_err(|e| Failure::failed(format!("cannot read {}: {e}", path.display())))?;
    let mut reader = csv::Reader::from_reader(std::io::BufReader::new(file));
    let status = reader
        .headers()
        .map_err(|e| Failure::failed(e.to_string()))?
        .iter()
        .position(|h| h == "status")
        .unwrap_or(0);
    let mut failed = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| Failure::failed(e.to_string()))?;
        if record.get(status) == Some("failed") {
            failed.push(record.get(0).and_then(|i| i.parse().ok()).unwrap_or(0));
        }
    }
    Ok(failed)
}

/// Progress on stderr: a bar on a terminal, a line every few seconds otherwise, nothing quiet.
struct Progress {
    bar: Option<indicatif::ProgressBar>,
    total: u64,
    start: Instant,
    last: std::cell::Cell<Instant>,
    quiet: bool,
}

impl Progress {
    fn new(total: u64, done: u64, quiet: bool) -> Self {
        use std::io::IsTerminal;
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let bar = indicatif::ProgressBar::new(total);
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} landings, {per_sec}, ETA {eta}",
            ) {
                bar.set_style(style);
            }
            bar.set_position(done);
            bar
        });
        Self {
            bar,
            total,
            start: Instant::now(),
            last: std::cell::Cell::new(Instant::now()),
            quiet,
        }
    }

    fn set(&self, done: u64) {
        if let Some(bar) = &self.bar {
            bar.set_position(done);
        } else if !self.quiet && self.last.get().elapsed() >= Duration::from_secs(5) {
            self.last.set(Instant::now());
            let rate = done as f64 / self.start.elapsed().as_secs_f64().max(1e-9);
            let _ = writeln!(
                std::io::stderr(),
                "touchdown sweep: {done}/{} landings, {rate:.0} per second",
                self.total
            );
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// `touchdown merge OUT DIR...`: the shards of one study into the results one run writes.
pub fn merge(out: &Path, dirs: &[PathBuf]) -> Result<(), Failure> {
    if dirs.is_empty() {
        return Err(Failure::input("merge needs the shards' folders"));
    }
    let mut hash: Option<String> = None;
    let mut points = 0_u64;
    let mut spec = serde_json::Value::Null;
    let mut rows: Vec<(u64, String)> = Vec::new();
    let mut header_line: Option<String> = None;
    for dir in dirs {
        let summary: serde_json::Value = std::fs::read_to_string(dir.join("study.json"))
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .ok_or_else(|| {
                Failure::input(format!(
                    "{}: no study.json of a finished shard",
                    dir.display()
                ))
            })?;
        let h = summary["hash"].as_str().unwrap_or_default().to_string();
        match &hash {
            None => {
                hash = Some(h);
                points = summary["points"].as_u64().unwrap_or(0);
                spec = summary["study"].clone();
            }
            Some(first) if *first != h => {
                return Err(Failure::input(format!(
                    "{} is a shard of another study (hash {h}, not {first})",
                    dir.display()
                )));
            }
            Some(_) => {}
        }
        let file = std::fs::File::open(dir.join("results.csv"))
            .map_err(|e| Failure::input(format!("{}: {e}", dir.join("results.csv").display())))?;
        let mut lines = std::io::BufReader::new(file).lines();
        let head = lines
            .next()
            .transpose()
            .map_err(|e| Failure::input(e.to_string()))?
            .unwrap_or_default();
        match &header_line {
            None => header_line = Some(head),
            Some(h) if *h != head => {
                return Err(Failure::input(format!(
                    "{}: its columns differ from the first shard's",
                    dir.display()
                )));
            }
            Some(_) => {}
        }
        for line in lines {
            let line = line.map_err(|e| Failure::input(e.to_string()))?;
            let index = line
                .split(',')
                .next()
                .and_then(|i| i.parse::<u64>().ok())
                .ok_or_else(|| {
                    Failure::input(format!("{}: a row without an index", dir.display()))
                })?;
            rows.push((index, line));
        }
    }
    rows.sort_by_key(|(i, _)| *i);
    let mut missing = Vec::new();
    let mut duplicated = Vec::new();
    let mut expected = 0_u64;
    for (i, _) in &rows {
        if *i < expected {
            duplicated.push(*i);
            continue;
        }
        missing.extend(expected..(*i).min(points));
        expected = i + 1;
    }
    missing.extend(expected..points);
    if let Some(i) = rows.iter().map(|(i, _)| *i).find(|&i| i >= points) {
        return Err(Failure::input(format!(
            "index {i} is beyond the study's {points} points"
        )));
    }
    if !missing.is_empty() || !duplicated.is_empty() {
        let list = |v: &[u64]| {
            let shown: Vec<String> = v.iter().take(20).map(ToString::to_string).collect();
            let more = if v.len() > 20 {
                format!(" and {} more", v.len() - 20)
            } else {
                String::new()
            };
            format!("{}{more}", shown.join(", "))
        };
        let mut parts = Vec::new();
        if !missing.is_empty() {
            parts.push(format!("missing indices: {}", list(&missing)));
        }
        if !duplicated.is_empty() {
            parts.push(format!("indices in two shards: {}", list(&duplicated)));
        }
        return Err(Failure::input(format!(
            "the shards do not cover the study once: {}",
            parts.join("; ")
        )));
    }
    let output = Output::open(out)?;
    let mut file = output.create("results.csv")?;
    let mut failed = Vec::new();
    let write =
        |file: &mut crate::output::StagedFile, text: &str| file.writer().write_all(text.as_bytes());
    write(&mut file, &(header_line.unwrap_or_default() + "\n"))
        .map_err(|e| output.write_error("results.csv", &e))?;
    for (i, line) in &rows {
        if line.contains(",failed,") {
            failed.push(*i);
        }
        write(&mut file, &format!("{line}\n"))
            .map_err(|e| output.write_error("results.csv", &e))?;
    }
    output.finish(file)?;
    let summary = json!({
        "study": spec,
        "hash": hash,
        "points": points,
        "shard": null,
        "rows": points,
        "failed": failed.len(),
        "failed_indices": failed,
        "merged_from": dirs.iter().map(|d| d.display().to_string()).collect::<Vec<_>>(),
        "version": env!("CARGO_PKG_VERSION"),
    });
    output.write("study.json", pretty(&summary)?.as_bytes())?;
    output.commit()?;
    print(&format!(
        "touchdown merge: {points} landings from {} shards, {} failed; wrote {}\n",
        dirs.len(),
        failed.len(),
        out.display()
    ))
}
