//! Every kind of chart the command draws (run, compare, a one-axis sweep, a grid, a scatter,
//! certify, correlate), rendered with `rsvg-convert` and read back: the units in the axis
//! titles, the ticks' text and spacing, and each line chart's legend against what it draws.
//! `TOUCHDOWN_RENDER=1` makes a missing `rsvg-convert` a failure (CI installs it); without it
//! the SVGs are still read and checked.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

use common::{s, scratch, touchdown};

/// The units an axis title or colour bar may show: engineering forms, never a force in N
/// above 1 kN (the ticks below check that).
const UNITS: [&str; 24] = [
    "s", "ms", "m/s", "mm", "m", "N", "kN", "MN", "Pa", "kPa", "MPa", "N/m", "kN/m", "MN/m", "kg",
    "-", "rad/s", "J", "kJ", "MJ", "V", "cm", "Hz", "N s/m",
];

/// Units scaled by a prefix: their ticks stay below 1000 (else the next prefix is due).
const PREFIXED: [&str; 10] = [
    "N", "kN", "Pa", "kPa", "N/m", "kN/m", "J", "kJ", "MPa", "MN/m",
];

/// A `<text>` of an SVG: its content and where and how it is drawn.
struct Text {
    content: String,
    x: f64,
    y: f64,
    anchor: String,
    rotated: bool,
    fill: String,
}

fn texts(doc: &roxmltree::Document) -> Vec<Text> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| Text {
            content: n.text().unwrap_or("").trim().to_string(),
            x: n.attribute("x")
                .and_then(|v| v.parse().ok())
                .unwrap_or(f64::NAN),
            y: n.attribute("y")
                .and_then(|v| v.parse().ok())
                .unwrap_or(f64::NAN),
            anchor: n.attribute("text-anchor").unwrap_or("").to_string(),
            rotated: n
                .attribute("transform")
                .is_some_and(|t| t.contains("rotate")),
            fill: n.attribute("fill").unwrap_or("").to_string(),
        })
        .collect()
}

/// The unit in a title's last brackets.
fn unit(title: &str) -> Option<&str> {
    let (_, rest) = title.rsplit_once('[')?;
    rest.split_once(']').map(|(u, _)| u)
}

/// Significant digits of a tick's text.
fn significant(text: &str) -> usize {
    let digits: String = text.chars().filter(char::is_ascii_digit).collect();
    let trimmed = digits.trim_start_matches('0');
    let trimmed = if text.contains('.') {
        trimmed
    } else {
        trimmed.trim_end_matches('0')
    };
    trimmed.len()
}

/// Checks one group of ticks (one axis): round values evenly spaced on a linear axis, 1, 1.5,
/// 2, 3, 4, 5, 6 or 8 times a power of ten on a log one (or evenly spaced there too, for an
/// axis spanning too little).
fn check_ticks(file: &str, values: &[f64], log: bool) {
    if values.len() < 3 {
        return;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let steps: Vec<f64> = v.windows(2).map(|w| w[1] - w[0]).collect();
    let even = steps
        .iter()
        .all(|d| (d - steps[0]).abs() <= 1e-6 * steps[0].abs().max(v[v.len() - 1].abs()));
    let round_step = {
        let p = 10f64.powf(steps[0].log10().floor());
        [1.0, 2.0, 2.5, 5.0, 10.0]
            .iter()
            .any(|m| (steps[0] / p - m).abs() < 1e-6)
    };
    let decade = v.iter().all(|x| {
        let m = x / 10f64.powf(x.log10().floor());
        [1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0]
            .iter()
            .any(|r| (m - r).abs() < 1e-6)
    });
    let ok = if log {
        decade || (even && round_step)
    } else {
        even && round_step
    };
    assert!(ok, "{file}: ticks {v:?} are not round (log: {log})");
}

/// Everything one SVG promises, checked; `rendered` says whether it was rendered too.
fn check_svg(path: &Path, render: bool) {
    let file = path.file_name().unwrap().to_string_lossy().to_string();
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{file}: {e}"));
    if render {
        let png = path.with_extension("png");
        let o = Command::new("rsvg-convert")
            .args(["-w", "1200", s(path), "-o", s(&png)])
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{file}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let bytes = std::fs::read(&png).unwrap();
        assert!(
            bytes.starts_with(b"\x89PNG") && bytes.len() > 5_000,
            "{file}: a blank image"
        );
    }
    let all = texts(&doc);
    // The axis titles: the y axis's (rotated) carries a unit, and every unit shown is one of
    // the engineering forms.
    let titles: Vec<&Text> = all.iter().filter(|t| unit(&t.content).is_some()).collect();
    assert!(
        all.iter().any(|t| t.rotated && unit(&t.content).is_some()),
        "{file}: no y axis title with a unit"
    );
    for t in &titles {
        let u = unit(&t.content).unwrap();
        assert!(UNITS.contains(&u), "{file}: unit [{u}] in {:?}", t.content);
    }
    // Ticks: numbers with no exponent and at most four significant digits, grouped by axis
    // (a vertical axis's share their x and anchor, a horizontal axis's their y).
    let numeric: Vec<&Text> = (all.iter())
        .filter(|t| !t.content.is_empty() && t.content.parse::<f64>().is_ok())
        .collect();
    for t in &numeric {
        assert!(
            !t.content.contains(['e', 'E']) && significant(&t.content) <= 4,
            "{file}: tick {:?}",
            t.content
        );
    }
    let mut groups: Vec<(String, bool, f64, Vec<f64>)> = Vec::new();
    for t in &numeric {
        let vertical = t.anchor != "middle";
        let at = if vertical { t.x } else { t.y };
        let value: f64 = t.content.parse().unwrap();
        // A vertical axis's labels may be aligned left or right: within 30 px is one axis.
        let near = if vertical { 30.0 } else { 0.5 };
        match (groups.iter_mut()).find(|g| g.1 == vertical && (g.2 - at).abs() < near) {
            Some(g) => g.3.push(value),
            None => groups.push((t.anchor.clone(), vertical, at, vec![value])),
        }
    }
    let log_axis = |vertical: bool| {
        titles
            .iter()
            .any(|t| t.rotated == vertical && t.content.contains("log scale"))
    };
    for (_, vertical, _, values) in &groups {
        check_ticks(&file, values, log_axis(*vertical));
    }
    // A prefixed unit's ticks stay below 1000.
    for t in titles.iter().filter(|t| !t.content.contains("log scale")) {
        let u = unit(&t.content).unwrap();
        if !PREFIXED.contains(&u) || u.starts_with('M') {
            continue;
        }
        // The title's own ticks: the group of its orientation nearest to it.
        let vertical = t.rotated;
        let at = if vertical { t.x } else { t.y };
        let own = (groups.iter().filter(|g| g.1 == vertical))
            .min_by(|a, b| (a.2 - at).abs().total_cmp(&(b.2 - at).abs()));
        if let Some((.., values)) = own {
            let top = values.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            assert!(top < 1000.0, "{file}: [{u}] ticks up to {top}");
        }
    }
    if text.contains("width=\"1060\"") {
        check_line_legend(&file, &doc, &all);
    }
}

/// The line charts' legend (beside the plot, right of x = 8480 in the drawn coordinates): each
/// entry's colour is a curve's, each curve's colour an entry's, and the event codes it
/// explains are those marked on the curves.
fn check_line_legend(file: &str, doc: &roxmltree::Document, all: &[Text]) {
    const LEGEND_X: f64 = 8480.0;
    let mut curves = BTreeSet::new();
    let mut swatches = BTreeSet::new();
    for n in doc.descendants().filter(|n| n.has_tag_name("polyline")) {
        let stroke = n.attribute("stroke").unwrap_or("").to_uppercase();
        let points: Vec<f64> = (n.attribute("points").unwrap_or("").split([' ', ',']))
            .filter_map(|v| v.parse().ok())
            .collect();
        let xs: Vec<f64> = points.iter().step_by(2).copied().collect();
        if xs.is_empty() || ["#EEEEEE", "#D7D7D7", "#000000", ""].contains(&stroke.as_str()) {
            continue;
        }
        if xs.iter().all(|x| *x >= LEGEND_X) {
            swatches.insert(stroke);
        } else if xs.iter().all(|x| *x < LEGEND_X) {
            curves.insert(stroke);
        }
    }
    assert_eq!(
        swatches, curves,
        "{file}: legend colours against the curves'"
    );
    let codes = ["B", "U", "K", "S", "P", "X", "T", "L", "C", "^"];
    let marked: BTreeSet<&str> = (all.iter())
        .filter(|t| t.x < LEGEND_X && codes.contains(&t.content.as_str()))
        .map(|t| t.content.as_str())
        .collect();
    let explained: BTreeSet<&str> = (all.iter())
        .filter(|t| t.x >= LEGEND_X)
        .filter_map(|t| t.content.split_once("  ").map(|(c, _)| c))
        .filter(|c| codes.contains(c))
        .collect();
    assert_eq!(
        explained, marked,
        "{file}: event codes explained against marked"
    );
    assert!(
        all.iter().all(|t| t.fill.is_empty() || t.x.is_finite()),
        "{file}: a text without a place"
    );
}

/// Every SVG in `dir`, checked.
fn check_all(dir: &Path, render: bool) -> Vec<String> {
    let mut names = Vec::new();
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .collect();
    entries.sort();
    for p in entries {
        check_svg(&p, render);
        names.push(p.file_name().unwrap().to_string_lossy().to_string());
    }
    names
}

/// Whether to render: `rsvg-convert` present (required under `TOUCHDOWN_RENDER=1`).
fn renderer() -> bool {
    let found = Command::new("rsvg-convert")
        .arg("--version")
        .output()
        .is_ok();
    if std::env::var("TOUCHDOWN_RENDER").is_ok_and(|v| v == "1") {
        assert!(
            found,
            "TOUCHDOWN_RENDER=1 but rsvg-convert is missing (apt-get install librsvg2-bin)"
        );
    }
    if !found {
        eprintln!("rsvg-convert not found: the SVGs are checked, not rendered");
    }
    found
}

fn ok(o: &std::process::Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn every_chart_kind_renders_with_its_units_ticks_and_legend() {
    let render = renderer();
    let dir = scratch("plots");
    // A run of a gear of our own with spin-up, and one that chatters.
    let spin_up = root().join("scenarios/spin-up.toml");
    let run = dir.join("run");
    ok(&touchdown(&[
        "run",
        s(&spin_up),
        "--set",
        "simulation.duration=0.5",
        "--out",
        s(&run),
    ]));
    let drawn = check_all(&run, render);
    for f in ["forces.svg", "drag.svg", "wheel.svg", "load-stroke.svg"] {
        assert!(drawn.iter().any(|d| d == f), "{f} not drawn: {drawn:?}");
    }
    let sky = dir.join("skyhook");
    let creep = root().join("tests/it/fixtures/skyhook-creep.toml");
    ok(&touchdown(&["run", s(&creep), "--out", s(&sky)]));
    check_all(&sky, render);
    let forces = std::fs::read_to_string(sky.join("forces.svg")).unwrap();
    assert!(
        forces.contains("(envelope)"),
        "the chattering curves drawn as envelopes"
    );

    // compare: laws on the spin-up gear (a drag and a wheel chart per run), normalised.
    let cmp = dir.join("compare");
    ok(&touchdown(&[
        "compare",
        s(&spin_up),
        "--set",
        "simulation.duration=0.4",
        "--normalised",
        "--out",
        s(&cmp),
    ]));
    let drawn = check_all(&cmp, render);
    for f in [
        "drag-inactive.svg",
        "wheel-25-kpa.svg",
        "load-stroke-normalised.svg",
    ] {
        assert!(drawn.iter().any(|d| d == f), "{f} not drawn: {drawn:?}");
    }

    // Studies of the regional gear: one axis on a log scale, a grid, a latin hypercube.
    let gear = root().join("tests/it/fixtures/regional-gear.toml");
    let study = |name: &str, body: &str| -> PathBuf {
        let file = dir.join(format!("{name}.toml"));
        std::fs::write(&file, format!("scenario = {:?}\n{body}", s(&gear))).unwrap();
        let out = dir.join(name);
        ok(&touchdown(&[
            "sweep",
            s(&file),
            "--quiet",
            "--out",
            s(&out),
        ]));
        out
    };
    let axis = |key: &str, start: f64, stop: f64, count: u32, log: bool| {
        let scale = if log { "scale = \"log\"\n" } else { "" };
        format!(
            "[[axis]]\nkey = \"{key}\"\nstart = {start:?}\nstop = {stop:?}\ncount = {count}\n{scale}"
        )
    };
    let one = study("one-axis", &axis("tyre.stiffness", 3e5, 3e6, 12, true));
    check_all(&one, render);
    let grid_body = format!(
        "sampling = \"grid\"\n{}{}",
        axis("aircraft.sink_speed", 1.0, 3.5, 8, false),
        axis("control.yield_stress", 0.0, 60e3, 7, false)
    );
    let grid = study("grid", &grid_body);
    check_all(&grid, render);
    let lhs_body = "sampling = \"latin-hypercube\"\ncount = 60\nseed = 3\n[[axis]]\nkey = \"aircraft.upper_mass\"\nstart = 7000.0\nstop = 12000.0\n[[axis]]\nkey = \"tyre.stiffness\"\nstart = 6e5\nstop = 2.5e6\nscale = \"log\"\n";
    let lhs = study("scatter", lhs_body);
    let drawn = check_all(&lhs, render);
    assert!(
        drawn.iter().any(|d| d.contains("-vs-tyre.stiffness")),
        "{drawn:?}"
    );

    // certify: the shipped CS-25 file.
    let cert = dir.join("certify");
    let file = root().join("scenarios/certify-cs25.toml");
    ok(&touchdown(&["certify", s(&file), "--out", s(&cert)]));
    check_all(&cert, render);

    // correlate: a drop recorded from a run, read back.
    let truth = dir.join("truth");
    ok(&touchdown(&[
        "run",
        "--set",
        "simulation.duration=0.4",
        "--no-plots",
        "--out",
        s(&truth),
    ]));
    let measured = dir.join("drop.csv");
    let history = std::fs::read_to_string(truth.join("history.csv")).unwrap();
    let mut lines = history.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (t, st, ev) = (col("time"), col("stroke"), col("event"));
    let mut csv = String::from("time [s],stroke [m]\n");
    // The samples alone: an event's row repeats its instant.
    for f in lines.map(|l| l.split(',').collect::<Vec<_>>()) {
        if f[ev].is_empty() {
            csv.push_str(&format!("{},{}\n", f[t], f[st]));
        }
    }
    std::fs::write(&measured, csv).unwrap();
    let cor = dir.join("correlate");
    ok(&touchdown(&[
        "correlate",
        s(&measured),
        "--set",
        "simulation.duration=0.4",
        "--out",
        s(&cor),
    ]));
    assert!(!check_all(&cor, render).is_empty());
    let _ = std::fs::remove_dir_all(dir);
}
