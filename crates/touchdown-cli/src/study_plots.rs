//! A study's plots, from its results file: each metric against the axis of a one-axis study,
//! a heat map of each metric over a two-axis grid with the region where the strut bottoms
//! outlined, and otherwise each metric against the first axis, a point per landing.

use plotters::prelude::*;
use touchdown::study::Sampling;
use touchdown::study::StudySpec;

use crate::Failure;

/// The metrics plotted, with their labels.
const PLOTTED: [(&str, &str); 6] = [
    ("stroke_max", "max stroke [m]"),
    ("strut_force_peak", "peak strut force, whole landing [N]"),
    ("tyre_force_max", "peak tyre force [N]"),
    ("efficiency", "strut efficiency [-]"),
    ("ground_load_factor", "ground load factor [-]"),
    ("upper_velocity_min", "min upper velocity [m/s]"),
];

/// The metrics plotted beside them for a gear with spin-up (when the results have them).
const SPIN_UP_PLOTTED: [(&str, &str); 3] = [
    ("drag_force_max", "peak drag (spin-up), aft [N]"),
    ("springback_force_max", "peak forward drag (springback) [N]"),
    ("spin_up_time", "time to spin-up [s]"),
];

/// The rows of a results file: axis values, the plotted metrics (NaN where failed or absent)
/// and whether the strut bottomed.
struct Rows {
    axes: Vec<Vec<f64>>,
    plotted: Vec<(&'static str, &'static str)>,
    metrics: Vec<Vec<f64>>,
    bottomed: Vec<bool>,
}

fn read(keys: &[&str], path: &std::path::Path) -> Result<Rows, Failure> {
    let mut reader = csv::Reader::from_path(path)
        .map_err(|e| Failure::failed(format!("cannot read {}: {e}", path.display())))?;
    let header = reader
        .headers()
        .map_err(|e| Failure::failed(e.to_string()))?
        .clone();
    let column = |name: &str| header.iter().position(|h| h == name);
    let axis_columns: Vec<usize> = keys.iter().filter_map(|k| column(k)).collect();
    let spin_up = column(SPIN_UP_PLOTTED[0].0).is_some();
    let plotted: Vec<_> = PLOTTED
        .into_iter()
        .chain(SPIN_UP_PLOTTED.into_iter().filter(|_| spin_up))
        .collect();
    let metric_columns: Vec<Option<usize>> = plotted.iter().map(|(k, _)| column(k)).collect();
    let bottomed_column = column("bottomed");
    let mut rows = Rows {
        axes: vec![Vec::new(); axis_columns.len()],
        metrics: vec![Vec::new(); plotted.len()],
        plotted,
        bottomed: Vec::new(),
    };
    for record in reader.records() {
        let record = record.map_err(|e| Failure::failed(e.to_string()))?;
        let value = |i: Option<usize>| {
            i.and_then(|i| record.get(i))
                .and_then(|v| v.parse::<f64>().ok())
                .unwrap_or(f64::NAN)
        };
        for (axis, &c) in rows.axes.iter_mut().zip(&axis_columns) {
            axis.push(value(Some(c)));
        }
        for (metric, &c) in rows.metrics.iter_mut().zip(&metric_columns) {
            metric.push(value(c));
        }
        rows.bottomed
            .push(bottomed_column.and_then(|c| record.get(c)) == Some("true"));
    }
    Ok(rows)
}

/// The plots, as `(file name, SVG)`.
pub fn plots(
    spec: &StudySpec,
    results: &std::path::Path,
) -> Result<Vec<(String, String)>, Failure> {
    let keys: Vec<&str> = spec.axes.iter().map(|a| a.key.as_str()).collect();
    let rows = read(&keys, results)?;
    let grid2 = spec.sampling == Sampling::Grid && keys.len() == 2;
    rows.plotted
        .iter()
        .zip(&rows.metrics)
        .map(|((name, label), values)| {
            let svg = if grid2 {
                heat_map(&keys, label, &rows.axes, values, &rows.bottomed)
            } else {
                against_axis(
                    keys[0],
                    label,
                    &rows.axes[0],
                    values,
                    &rows.bottomed,
                    keys.len() == 1,
                )
            }
            .map_err(|e| Failure::failed(format!("plot {name}: {e}")))?;
            Ok((format!("{name}.svg"), svg))
        })
        .collect()
}

/// The range of the finite values, widened when flat.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, hi + 0.5)
    }
}

/// A metric against one axis: a line for a one-axis study, points otherwise; bottomed
/// landings in red.
fn against_axis(
    key: &str,
    label: &str,
    axis: &[f64],
    values: &[f64],
    bottomed: &[bool],
    line: bool,
) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 540)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (x0, x1) = range(axis.iter().copied());
        let (y0, y1) = range(values.iter().copied());
        let pad = 0.05 * (y1 - y0);
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("{label} against {key}"), ("sans-serif", 20))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(78)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(key)
            .y_desc(label)
            .draw()
            .map_err(|e| e.to_string())?;
        let mut points: Vec<(f64, f64, bool)> = axis
            .iter()
            .zip(values)
            .zip(bottomed)
            .filter(|((x, y), _)| x.is_finite() && y.is_finite())
            .map(|((x, y), b)| (*x, *y, *b))
            .collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let blue = RGBColor(31, 119, 180);
        if line {
            chart
                .draw_series(LineSeries::new(
                    points.iter().map(|p| (p.0, p.1)),
                    blue.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?;
        }
        chart
            .draw_series(points.iter().map(|&(x, y, b)| {
                let colour = if b { RED } else { blue };
                Circle::new((x, y), 3, colour.filled())
            }))
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

/// A metric over a two-axis grid: a cell per landing coloured by its value, the edges
/// between bottomed and not-bottomed cells drawn black.
fn heat_map(
    keys: &[&str],
    label: &str,
    axes: &[Vec<f64>],
    values: &[f64],
    bottomed: &[bool],
) -> Result<String, String> {
    let distinct = |v: &[f64]| {
        let mut d: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
        d.sort_by(f64::total_cmp);
        d.dedup();
        d
    };
    let (xs, ys) = (distinct(&axes[0]), distinct(&axes[1]));
    let (nx, ny) = (xs.len(), ys.len());
    // The values came from the same text: equal to the bit.
    let cell = |v: f64, d: &[f64]| d.iter().position(|x| x.to_bits() == v.to_bits());
    let mut grid = vec![vec![(f64::NAN, false); ny]; nx];
    for i in 0..values.len() {
        if let (Some(a), Some(b)) = (cell(axes[0][i], &xs), cell(axes[1][i], &ys)) {
            grid[a][b] = (values[i], bottomed[i]);
        }
    }
    let (lo, hi) = range(values.iter().copied());
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("{label}, {lo:.5} to {hi:.5} (black line: where the strut bottoms)"),
                ("sans-serif", 18),
            )
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(78)
            // Cell i spans [i - 0.5, i + 0.5]: the integer ticks fall on the cells' centres.
            .build_cartesian_2d(-0.5..nx as f64 - 0.5, -0.5..ny as f64 - 0.5)
            .map_err(|e| e.to_string())?;
        let tick = |v: &f64, d: &[f64]| {
            let i = v.round();
            if (v - i).abs() > 1e-9 || i < 0.0 {
                return String::new();
            }
            d.get(i as usize).map_or(String::new(), |x| format!("{x}"))
        };
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(keys[0])
            .y_desc(keys[1])
            .x_labels(nx.min(10))
            .y_labels(ny.min(10))
            .x_label_formatter(&|v| tick(v, &xs))
            .y_label_formatter(&|v| tick(v, &ys))
            .draw()
            .map_err(|e| e.to_string())?;
        let colour = |v: f64| {
            if !v.is_finite() {
                return RGBColor(200, 200, 200);
            }
            let u = ((v - lo) / (hi - lo)).clamp(0.0, 1.0);
            let c = HSLColor(0.66 * (1.0 - u), 0.75, 0.5).to_rgba();
            RGBColor(c.0, c.1, c.2)
        };
        chart
            .draw_series((0..nx).flat_map(|a| {
                let grid = &grid;
                (0..ny).map(move |b| {
                    let (x, y) = (a as f64 - 0.5, b as f64 - 0.5);
                    Rectangle::new([(x, y), (x + 1.0, y + 1.0)], colour(grid[a][b].0).filled())
                })
            }))
            .map_err(|e| e.to_string())?;
        // The outline of the bottoming region: the edges between a bottomed cell and one not.
        let mut edges = Vec::new();
        for a in 0..nx {
            for b in 0..ny {
                let here = grid[a][b].1;
                let (x, y) = (a as f64 - 0.5, b as f64 - 0.5);
                if a + 1 < nx && grid[a + 1][b].1 != here {
                    edges.push(vec![(x + 1.0, y), (x + 1.0, y + 1.0)]);
                }
                if b + 1 < ny && grid[a][b + 1].1 != here {
                    edges.push(vec![(x, y + 1.0), (x + 1.0, y + 1.0)]);
                }
            }
        }
        chart
            .draw_series(
                edges
                    .into_iter()
                    .map(|e| PathElement::new(e, BLACK.stroke_width(3))),
            )
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}
