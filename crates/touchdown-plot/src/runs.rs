//! What the command plots: displacements, velocities and forces against time, the
//! load-stroke diagram with the static gas-spring curve, and the applied yield stress when it
//! is not constant. Each run has its colour, each quantity its line style (a single run's
//! quantities differ by colour as well).

use touchdown_dynamics::Sample;
use touchdown_dynamics::Simulation;

use crate::chart::{Chart, Curve, REFERENCE_CURVE, markers, render};

/// A quantity of a sample, for plotting.
type Quantity = fn(&Sample) -> f64;

/// One chart: file, title, axis labels, x quantity, the curves drawn for every run and the
/// curves drawn only when there is a single run.
struct ChartSpec {
    file: &'static str,
    title: &'static str,
    x_label: &'static str,
    y_label: &'static str,
    x: Quantity,
    every_run: &'static [(&'static str, Quantity)],
    single_run: &'static [(&'static str, Quantity)],
}

const CHARTS: [ChartSpec; 4] = [
    ChartSpec {
        file: "displacements.svg",
        title: "displacements (positive down)",
        x_label: "time [s]",
        y_label: "displacement [m]",
        x: |s| s.time,
        every_run: &[("upper x_u", |s| s.upper_displacement)],
        single_run: &[
            ("lower x_l", |s| s.lower_displacement),
            ("stroke s", |s| s.stroke),
        ],
    },
    ChartSpec {
        file: "velocities.svg",
        title: "velocities (positive down)",
        x_label: "time [s]",
        y_label: "velocity [m/s]",
        x: |s| s.time,
        every_run: &[("upper v_u", |s| s.upper_velocity)],
        single_run: &[
            ("lower v_l", |s| s.lower_velocity),
            ("stroke rate", |s| s.stroke_rate),
        ],
    },
    ChartSpec {
        file: "forces.svg",
        title: "forces",
        x_label: "time [s]",
        y_label: "force [N]",
        x: |s| s.time,
        every_run: &[
            ("strut F_s", |s| s.strut_force),
            ("tyre F_t", |s| s.tyre_force),
        ],
        single_run: &[
            ("gas F_g", |s| s.gas_force),
            (HYDRAULIC, |s| s.hydraulic_force),
        ],
    },
    ChartSpec {
        file: "load-stroke.svg",
        title: "load-stroke diagram",
        x_label: "stroke [m]",
        y_label: "strut force [N]",
        x: |s| s.stroke,
        every_run: &[("strut F_s", |s| s.strut_force)],
        single_run: &[],
    },
];

/// The yield-stress chart, drawn when the applied yield stress of some run varies.
const YIELD_STRESS: ChartSpec = ChartSpec {
    file: "yield-stress.svg",
    title: "yield stress, applied and commanded",
    x_label: "time [s]",
    y_label: "yield stress [Pa]",
    x: |s| s.time,
    every_run: &[
        ("applied τ_y", |s| s.yield_stress),
        ("commanded", |s| s.commanded_yield_stress),
    ],
    single_run: &[],
};

/// The hydraulic force's curve label: on a stop, the same sample is the stop's reaction.
const HYDRAULIC: &str = "hydraulic F_h";

/// The hydraulic force in pieces: the valve's where the fluid flows or sticks, the stops'
/// reaction (its own curve, named so) where the strut rests on a stop.
fn hydraulic_and_stops(
    run: &Simulation,
    label: &str,
    single: bool,
    run_index: usize,
    style: usize,
) -> Vec<Curve> {
    use touchdown_dynamics::Mode;
    let on_stop = |s: &Sample| matches!(s.mode, Mode::LockedTop | Mode::LockedBottom);
    let mut curves: Vec<Curve> = Vec::new();
    let mut last: Option<bool> = None;
    for s in &run.samples {
        let stop = on_stop(s);
        if last != Some(stop) {
            // Each piece starts where the last one ended, so the curve stays joined.
            let start = curves.last().and_then(|c| c.points.last().copied());
            // The stops' reaction in the reference's grey, dashed.
            let (what, piece_style, colour) = if stop {
                ("stop reaction", 1, REFERENCE_CURVE)
            } else {
                (HYDRAULIC, style, if single { style } else { run_index })
            };
            curves.push(Curve {
                label: curve_label(what, label),
                points: start.into_iter().collect(),
                run: colour,
                style: piece_style,
                markers: Vec::new(),
            });
            last = Some(stop);
        }
        if let Some(c) = curves.last_mut() {
            c.points.push((s.time, s.hydraulic_force));
        }
    }
    if let Some(c) = curves.iter_mut().find(|c| c.run != REFERENCE_CURVE) {
        c.markers = markers(&run.samples, |s| s.time, |s| s.hydraulic_force);
    }
    curves
}

/// A curve's legend: the quantity, and the run's label when there is one.
fn curve_label(what: &str, run: &str) -> String {
    if run.is_empty() {
        what.to_string()
    } else {
        format!("{what} ({run})")
    }
}

/// Points of the static gas-spring curve across the stroke, for the load-stroke diagram.
const GAS_POINTS: usize = 200;

/// The charts of one or several labelled runs of the scenario `name`, with the static curve of
/// their gas spring `(force [N] at a stroke [m], total stroke [m])` when they share one.
pub fn plots(
    name: &str,
    runs: &[(&str, &Simulation)],
    gas: Option<(&dyn Fn(f64) -> f64, f64)>,
) -> Result<Vec<(String, String)>, String> {
    let single = runs.len() == 1;
    let varies = runs.iter().any(|(_, run)| {
        let (lo, hi) =
            run.samples
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
                    let both = s.yield_stress.min(s.commanded_yield_stress);
                    let top = s.yield_stress.max(s.commanded_yield_stress);
                    (lo.min(both), hi.max(top))
                });
        hi > lo
    });
    let specs = CHARTS.iter().chain(varies.then_some(&YIELD_STRESS));
    specs
        .map(|spec| {
            let time_plot = spec.file != "load-stroke.svg";
            let mut curves = Vec::new();
            for (run_index, (label, run)) in runs.iter().enumerate() {
                let quantities =
                    spec.every_run
                        .iter()
                        .chain(if single { spec.single_run } else { &[] });
                for (style, (what, y)) in quantities.enumerate() {
                    if *what == HYDRAULIC {
                        curves.extend(hydraulic_and_stops(run, label, single, run_index, style));
                        continue;
                    }
                    curves.push(Curve {
                        label: curve_label(what, label),
                        points: run.samples.iter().map(|s| ((spec.x)(s), y(s))).collect(),
                        // A single run's quantities differ by colour too; in a comparison
                        // the colour is the run's.
                        run: if single { style } else { run_index },
                        style,
                        markers: if time_plot {
                            markers(&run.samples, spec.x, y)
                        } else {
                            Vec::new()
                        },
                    });
                }
            }
            if let (false, Some((gas_force, stroke))) = (time_plot, gas) {
                curves.push(Curve {
                    label: "static gas spring F_g(s)".to_string(),
                    points: (0..=GAS_POINTS)
                        .map(|i| {
                            let s = stroke * i as f64 / GAS_POINTS as f64;
                            (s, gas_force(s))
                        })
                        .collect(),
                    run: REFERENCE_CURVE,
                    style: 1,
                    markers: Vec::new(),
                });
            }
            let chart = Chart {
                title: format!("{name}: {}", spec.title),
                x_label: spec.x_label,
                y_label: spec.y_label,
                curves,
                events: time_plot,
            };
            render(&chart)
                .map(|svg| (spec.file.to_string(), svg))
                .map_err(|e| format!("plot {}: {e}", spec.file))
        })
        .collect()
}

/// A quantity of a sample that may capture its surroundings.
type SampleValue<'a> = dyn Fn(&Sample) -> f64 + 'a;

/// The spin-up charts of runs of a gear with `[spin_up]` of rolling radius `radius` [m]: the
/// drag with the vertical force against time (`drag.svg`), and the wheel's speed against the
/// speed at which it would roll, `(V_H - ẋ) / r_e` (`wheel.svg`); of several runs, one pair per
/// run, named by its label. None unless every run has the wheel modelled.
pub fn spin_up_plots(
    name: &str,
    runs: &[(&str, &Simulation)],
    radius: f64,
) -> Result<Vec<(String, String)>, String> {
    if runs.is_empty() || runs.iter().any(|(_, r)| r.metrics.spin_up.is_none()) {
        return Ok(Vec::new());
    }
    if runs.len() > 1 {
        // Three quantities of several runs on one chart lie on top of each other: one chart
        // per run, named by its label (`drag-inactive.svg`, `wheel-25-kpa.svg`; `drag-run1.svg`
        // where labels do not tell the files apart), each headed with the label.
        let slugs: Vec<String> = runs.iter().map(|(label, _)| slug(label)).collect();
        let distinct = slugs
            .iter()
            .enumerate()
            .all(|(i, s)| !s.is_empty() && !slugs[..i].contains(s));
        let mut out = Vec::new();
        for (i, &(label, run)) in runs.iter().enumerate() {
            let heading = format!("{name}, {label}");
            let tag = if distinct {
                slugs[i].clone()
            } else {
                format!("run{}", i + 1)
            };
            for (file, svg) in spin_up_plots(&heading, &[("", run)], radius)? {
                let stem = file.trim_end_matches(".svg");
                out.push((format!("{stem}-{tag}.svg"), svg));
            }
        }
        return Ok(out);
    }
    let drag: Quantity = |s| s.drag.map_or(0.0, |d| d.drag_force);
    let axle: Quantity = |s| s.drag.map_or(0.0, |d| d.axle_load);
    let tyre: Quantity = |s| s.tyre_force;
    let rim = move |s: &Sample| s.drag.map_or(0.0, |d| d.wheel_speed * radius);
    let chart = |file: &str,
                 title: &str,
                 y_label: &'static str,
                 quantities: &[(&str, &SampleValue)]|
     -> Result<(String, String), String> {
        let mut curves = Vec::new();
        for (label, run) in runs {
            for (style, (what, y)) in quantities.iter().enumerate() {
                curves.push(Curve {
                    label: curve_label(what, label),
                    points: run.samples.iter().map(|s| (s.time, y(s))).collect(),
                    run: style,
                    style,
                    // The wheel's events and the drag's peaks on the first quantity.
                    markers: if style == 0 {
                        markers(&run.samples, |s| s.time, |s| y(s))
                    } else {
                        Vec::new()
                    },
                });
            }
        }
        let chart = Chart {
            title: format!("{name}: {title}"),
            x_label: "time [s]",
            y_label,
            curves,
            events: true,
        };
        render(&chart)
            .map(|svg| (file.to_string(), svg))
            .map_err(|e| format!("plot {file}: {e}"))
    };
    // The ground speed at the contact patch, `V_H - ẋ = ω r_e + v_s`.
    let ground = move |s: &Sample| {
        s.drag
            .map_or(0.0, |d| d.wheel_speed * radius + d.slip_velocity)
    };
    Ok(vec![
        chart(
            "drag.svg",
            "axle load, ground drag (aft +), tyre force",
            "force [N]",
            &[
                ("axle load k_x x + c_x ẋ", &axle),
                ("ground drag F_x", &drag),
                ("tyre F_t", &tyre),
            ],
        )?,
        chart(
            "wheel.svg",
            "rim and ground speed",
            "speed [m/s]",
            &[("rim ω r_e", &rim), ("ground V_H - ẋ", &ground)],
        )?,
    ])
}

/// The load-stroke diagram of gears of different sizes on one chart: each run's strut load
/// factor `F_s / (m_u g)` against its stroke over its total stroke. `runs` are `(label, run,
/// total stroke [m], sprung weight m_u g [N])`.
pub fn normalised_load_stroke(
    name: &str,
    runs: &[(&str, &Simulation, f64, f64)],
) -> Result<(String, String), String> {
    let file = "load-stroke-normalised.svg";
    let curves = runs
        .iter()
        .enumerate()
        .map(|(i, &(label, run, stroke, weight))| Curve {
            label: curve_label("F_s / m_u g", label),
            points: run
                .samples
                .iter()
                .map(|s| (s.stroke / stroke, s.strut_force / weight))
                .collect(),
            run: i,
            style: 0,
            markers: Vec::new(),
        })
        .collect::<Vec<_>>();
    // The axis runs to the full stroke, drawn, so that the stroke left over shows.
    let top = curves
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.1))
        .fold(0.0_f64, f64::max);
    let mut curves = curves;
    curves.push(Curve {
        label: "full stroke".to_string(),
        points: vec![(1.0, 0.0), (1.0, top)],
        run: REFERENCE_CURVE,
        style: 1,
        markers: Vec::new(),
    });
    let chart = Chart {
        title: format!("{name}: load-stroke diagram, normalised"),
        x_label: "stroke / total stroke [-]",
        y_label: "strut load factor F_s / (m_u g) [-]",
        curves,
        events: false,
    };
    render(&chart)
        .map(|svg| (file.to_string(), svg))
        .map_err(|e| format!("plot {file}: {e}"))
}

/// A run's label as a file name's part: lower-case letters and digits, other runs of
/// characters one `-` (`25 kPa` is `25-kpa`); at most 40 characters.
fn slug(label: &str) -> String {
    let mut out = String::new();
    for c in label.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.is_empty() && !out.ends_with('-') {
            out.push('-');
        }
    }
    let mut out: String = out.trim_end_matches('-').chars().take(40).collect();
    while out.ends_with('-') {
        out.pop();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::slug;

    #[test]
    fn a_label_becomes_a_file_name_part() {
        assert_eq!(slug("25 kPa"), "25-kpa");
        assert_eq!(slug("inactive"), "inactive");
        assert_eq!(slug("skyhook (gain = 1e5)"), "skyhook-gain-1e5");
        assert_eq!(slug("--"), "");
        assert_eq!(slug(&"a ".repeat(30)).len(), 39);
    }
}
