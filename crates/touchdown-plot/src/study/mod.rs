//! A study's plots, from its results file (streamed: a study of any size is plotted in bounded
//! memory), or from the rows a sweep made as it wrote them. A one-axis study: each metric
//! against its axis. A two-axis grid: a heat map of each metric with the region where the strut
//! bottoms outlined. Any other study (zip, latin
//! hypercube, grids of three or more axes): each metric against each axis, each landing a dot
//! coloured by the next axis. Above [`MOST_EXACT`] landings the cells and dots are binned.
//! Heat maps and scatters are [`raster`] charts: a colour bar with values and units, a legend
//! for the failed, undefined and bottomed landings, axis names with units.

use std::collections::HashSet;
use std::ops::Range;
use std::path::Path;

mod colour;
mod heat_map;
mod scatter;

use crate::raster::{Axis, Key, Raster, UNDEFINED, render, widened};
use plotters::prelude::*;

/// The metrics plotted, with their labels.
const PLOTTED: [(&str, &str); 7] = [
    ("stroke_max", "max stroke [m]"),
    ("strut_force_peak", "peak strut force, whole landing [N]"),
    ("tyre_force_max", "peak tyre force [N]"),
    ("efficiency", "strut efficiency [-]"),
    ("ground_load_factor", "ground load factor [-]"),
    ("upper_velocity_min", "min upper velocity [m/s]"),
    ("gas_pressure_max", "peak gas pressure [Pa]"),
];

/// The metrics plotted beside them for a gear with spin-up (when the results have them).
const SPIN_UP_PLOTTED: [(&str, &str); 3] = [
    ("axle_load_aft_max", "spin-up load, peak aft axle load [N]"),
    (
        "axle_load_forward_max",
        "springback load, peak forward axle load [N]",
    ),
    ("spin_up_time", "time to spin-up [s]"),
];

/// The most landings plotted one by one; a larger study's are binned.
pub const MOST_EXACT: u64 = 100_000;
/// The bins of a binned plot, across and up.
const BINS: (usize, usize) = (320, 220);
/// The most landings a one-axis plot marks one by one (the line joins them all).
const MOST_MARKED: usize = 2000;

/// One landing's numbers: axis values, the plotted metrics (NaN where failed or absent) and
/// whether the strut bottomed.
pub struct Row {
    axes: Vec<f64>,
    metrics: Vec<f64>,
    bottomed: bool,
    /// The metric that colours the scatters (NaN where none).
    colour: f64,
}

/// The results file's columns of interest.
pub struct Columns {
    axes: Vec<usize>,
    plotted: Vec<(&'static str, &'static str)>,
    metrics: Vec<Option<usize>>,
    bottomed: Option<usize>,
    /// The column of a metric that colours the scatters, if one does.
    colour: Option<usize>,
}

fn open(path: &Path) -> Result<csv::Reader<std::fs::File>, String> {
    csv::Reader::from_path(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

fn columns(reader: &mut csv::Reader<std::fs::File>, layout: &Layout) -> Result<Columns, String> {
    let header = reader.headers().map_err(|e| e.to_string())?.clone();
    Ok(Columns::of(&header.iter().collect::<Vec<_>>(), layout))
}

impl Columns {
    /// The columns of interest of a results file with `header`, for a study of `layout`.
    pub fn of(header: &[&str], layout: &Layout) -> Self {
        let keys: Vec<&str> = layout.axes.iter().map(|a| a.key.as_str()).collect();
        let column = |name: &str| header.iter().position(|h| *h == name);
        // A metric that colours the scatters (an axis's key colours by its axis).
        let colour = layout
            .colour
            .as_deref()
            .filter(|c| *c != "none" && !keys.contains(c))
            .and_then(column);
        let spin_up = column(SPIN_UP_PLOTTED[0].0).is_some();
        let plotted: Vec<_> = PLOTTED
            .into_iter()
            .chain(SPIN_UP_PLOTTED.into_iter().filter(|_| spin_up))
            .filter(|(k, _)| column(k).is_some())
            .collect();
        Columns {
            axes: keys.iter().filter_map(|k| column(k)).collect(),
            metrics: plotted.iter().map(|(k, _)| column(k)).collect(),
            plotted,
            bottomed: column("bottomed"),
            colour,
        }
    }

    /// A landing's row from its cells, `cell(i)` the number in column `i` (NaN where none) and
    /// `bottomed` whether the strut bottomed.
    pub fn row(&self, cell: impl Fn(usize) -> f64, bottomed: bool) -> Row {
        Row {
            axes: self.axes.iter().map(|&c| cell(c)).collect(),
            metrics: self
                .metrics
                .iter()
                .map(|&c| c.map_or(f64::NAN, &cell))
                .collect(),
            bottomed: bottomed && self.bottomed.is_some(),
            colour: self.colour.map_or(f64::NAN, &cell),
        }
    }
}

/// Every row of the file, one at a time.
fn for_each_row(path: &Path, columns: &Columns, mut f: impl FnMut(Row)) -> Result<(), String> {
    let mut reader = open(path)?;
    let mut record = csv::StringRecord::new();
    while reader.read_record(&mut record).map_err(|e| e.to_string())? {
        let value = |i: Option<usize>| {
            i.and_then(|i| record.get(i))
                .and_then(|v| v.parse::<f64>().ok())
                .unwrap_or(f64::NAN)
        };
        f(Row {
            axes: columns.axes.iter().map(|&c| value(Some(c))).collect(),
            metrics: columns.metrics.iter().map(|&c| value(c)).collect(),
            bottomed: columns.bottomed.and_then(|c| record.get(c)) == Some("true"),
            colour: value(columns.colour),
        });
    }
    Ok(())
}

/// The finite range of a column.
#[derive(Clone, Copy)]
struct Extent {
    lo: f64,
    hi: f64,
}

impl Extent {
    const EMPTY: Self = Self {
        lo: f64::INFINITY,
        hi: f64::NEG_INFINITY,
    };

    fn add(&mut self, v: f64) {
        if v.is_finite() {
            self.lo = self.lo.min(v);
            self.hi = self.hi.max(v);
        }
    }

    fn range(&self) -> Range<f64> {
        widened(self.lo, self.hi)
    }

    /// [`Extent::range`] with a margin, so that the extreme dots are not cut at the frame.
    fn padded(&self) -> Range<f64> {
        let r = self.range();
        let pad = 0.04 * (r.end - r.start);
        (r.start - pad)..(r.end + pad)
    }
}

/// What a study's plots need of the study: its axes, in order, and whether it is a grid.
pub struct Layout {
    /// The axes.
    pub axes: Vec<LayoutAxis>,
    /// Whether the study is a grid (two axes of a grid are drawn as a heat map).
    pub grid: bool,
    /// What colours a scatter's dots: an axis's key, a metric's (a column of the results), or
    /// `"none"`; `None`: the next axis.
    pub colour: Option<String>,
}

/// An axis of a study: its key (the results' column), its label with unit, and whether its
/// values are spaced in the logarithm.
pub struct LayoutAxis {
    /// The scenario key, the results file's column.
    pub key: String,
    /// The axis title, with the unit (`aircraft.sink_speed [m/s]`).
    pub label: String,
    /// Whether the axis is drawn in the logarithm.
    pub log: bool,
}

/// An axis of a plot: its label and whether it is drawn in the logarithm.
struct AxisView {
    label: String,
    log: bool,
}

impl AxisView {
    fn of(layout: &Layout, i: usize) -> Self {
        let axis = &layout.axes[i];
        let log = axis.log;
        let label = axis.label.clone();
        Self {
            label: if log {
                format!("{label}, log scale")
            } else {
                label
            },
            log,
        }
    }

    fn at(&self, v: f64) -> f64 {
        if self.log { v.log10() } else { v }
    }
}

/// The plots, as `(file name, SVG)`.
pub fn plots(layout: &Layout, results: &Path) -> Result<Vec<(String, String)>, String> {
    plots_of(layout, results, None)
}

/// [`plots`], given the file's rows where the caller has them all in order (a sweep that ran
/// every landing of a study of at most [`MOST_EXACT`]), so that the file is not read again.
pub fn plots_of(
    layout: &Layout,
    results: &Path,
    known: Option<Vec<Row>>,
) -> Result<Vec<(String, String)>, String> {
    let keys: Vec<&str> = layout.axes.iter().map(|a| a.key.as_str()).collect();
    let mut reader = open(results)?;
    let columns = columns(&mut reader, layout)?;
    drop(reader);
    if columns.axes.len() != keys.len() {
        return Err(format!(
            "{}: the results lack an axis column",
            results.display()
        ));
    }
    let views: Vec<AxisView> = (0..keys.len()).map(|i| AxisView::of(layout, i)).collect();
    // First pass: the extents (in the plotted coordinates), and the rows while few.
    let mut count = 0_u64;
    let mut axis_extents = vec![Extent::EMPTY; keys.len()];
    let mut metric_extents = vec![Extent::EMPTY; columns.plotted.len()];
    let mut colour_extent = Extent::EMPTY;
    let mut rows = Vec::new();
    // A two-axis grid's values on each axis, for bins of whole grid cells.
    let two_axis_grid = keys.len() == 2 && layout.grid;
    let mut grid_values = [HashSet::new(), HashSet::new()];
    let mut visit = |row: Row| {
        count += 1;
        if two_axis_grid {
            for ((set, v), view) in grid_values.iter_mut().zip(&row.axes).zip(&views) {
                set.insert(view.at(*v).to_bits());
            }
        }
        colour_extent.add(row.colour);
        for ((e, v), view) in axis_extents.iter_mut().zip(&row.axes).zip(&views) {
            e.add(view.at(*v));
        }
        for (e, v) in metric_extents.iter_mut().zip(&row.metrics) {
            e.add(*v);
        }
        if count <= MOST_EXACT {
            rows.push(row);
        } else {
            rows = Vec::new();
        }
    };
    match known {
        Some(known) => known.into_iter().for_each(&mut visit),
        None => for_each_row(results, &columns, visit)?,
    }
    let exact = count <= MOST_EXACT;
    let grid_values = grid_values.map(|set| {
        let mut v: Vec<f64> = set
            .into_iter()
            .map(f64::from_bits)
            .filter(|x| x.is_finite())
            .collect();
        v.sort_by(f64::total_cmp);
        v
    });
    let study = Study {
        grid_values: &grid_values,
        keys: &keys,
        views: &views,
        columns: &columns,
        results,
        count,
        axis_extents: &axis_extents,
        metric_extents: &metric_extents,
        colour: colour::Colour::of(layout, &keys, columns.colour.is_some()),
        colour_extent,
    };
    // The plots one by one, drawn in parallel and kept in their order.
    let mut jobs = Vec::new();
    for m in 0..columns.plotted.len() {
        if (keys.len() == 1 && exact) || (keys.len() == 2 && layout.grid) {
            jobs.push((m, None));
        } else {
            jobs.extend((0..keys.len()).map(|a| (m, Some(a))));
        }
    }
    use rayon::prelude::*;
    let out = jobs
        .par_iter()
        .map(|&(m, axis)| {
            let name = columns.plotted[m].0;
            let e = |x: String| format!("plot {name}: {x}");
            match axis {
                None if keys.len() == 1 => {
                    Ok((format!("{name}.svg"), study.line(m, &rows).map_err(e)?))
                }
                None => {
                    let svg = if exact {
                        study.heat_map(m, &rows)
                    } else {
                        study.binned_heat_map(m)?
                    };
                    Ok((format!("{name}.svg"), svg.map_err(e)?))
                }
                Some(a) => {
                    let svg = if exact {
                        study.scatter(m, a, &rows)
                    } else {
                        study.binned_scatter(m, a)?
                    };
                    Ok((format!("{name}-vs-{}.svg", keys[a]), svg.map_err(e)?))
                }
            }
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok(out)
}

/// What the plots of one study share.
struct Study<'a> {
    /// A two-axis grid's distinct values per axis, in the plotted coordinate, in order.
    grid_values: &'a [Vec<f64>; 2],
    keys: &'a [&'a str],
    views: &'a [AxisView],
    columns: &'a Columns,
    results: &'a Path,
    count: u64,
    axis_extents: &'a [Extent],
    metric_extents: &'a [Extent],
    colour: colour::Colour,
    colour_extent: Extent,
}

/// The legend entry of landings with no value.
fn undefined_key(failed: u64) -> Key {
    Key::Fill(UNDEFINED, format!("failed or undefined ({failed})"))
}

impl Study<'_> {
    fn label(&self, m: usize) -> &'static str {
        self.columns.plotted[m].1
    }

    /// The metric's label without its unit, for a title: the axes give the unit, in the
    /// chart's engineering form.
    fn name(&self, m: usize) -> &'static str {
        let label = self.label(m);
        label
            .rsplit_once(" [")
            .filter(|(_, unit)| unit.ends_with(']'))
            .map_or(label, |(name, _)| name)
    }

    /// A one-axis study: the metric against its axis, a line through every landing, each
    /// marked (bottomed ones in red) while few.
    fn line(&self, m: usize, rows: &[Row]) -> Result<String, String> {
        let view = &self.views[0];
        let mut points: Vec<(f64, f64, bool)> = rows
            .iter()
            .map(|r| (view.at(r.axes[0]), r.metrics[m], r.bottomed))
            .filter(|(x, y, _)| x.is_finite() && y.is_finite())
            .collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let failed = rows.len() - points.len();
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (900, 540)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| e.to_string())?;
            let y = self.metric_extents[m].range();
            let pad = 0.05 * (y.end - y.start);
            let title = match failed {
                0 => format!("{} against {}", self.name(m), self.keys[0]),
                n => format!(
                    "{} against {} ({n} failed or undefined, not drawn)",
                    self.name(m),
                    self.keys[0]
                ),
            };
            let (x, y) = (self.axis_extents[0].range(), (y.start - pad)..(y.end + pad));
            let x_axis = Axis::of(&view.label, &x, view.log);
            let y_axis = Axis::of(self.label(m), &y, false);
            let mut chart = ChartBuilder::on(&root)
                .caption(title, ("sans-serif", 18))
                .margin(14)
                .x_label_area_size(48)
                .y_label_area_size(86)
                .build_cartesian_2d(
                    crate::ticks::Ticked::new(x, x_axis.ticks.clone()),
                    crate::ticks::Ticked::new(y, y_axis.ticks.clone()),
                )
                .map_err(|e| e.to_string())?;
            chart
                .configure_mesh()
                .x_desc(&x_axis.label)
                .y_desc(&y_axis.label)
                .x_label_formatter(&|v| x_axis.text(*v))
                .y_label_formatter(&|v| y_axis.text(*v))
                .draw()
                .map_err(|e| e.to_string())?;
            let blue = RGBColor(31, 119, 180);
            chart
                .draw_series(LineSeries::new(
                    points.iter().map(|p| (p.0, p.1)),
                    blue.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?
                .label("landings")
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], blue));
            if points.len() <= MOST_MARKED {
                chart
                    .draw_series(points.iter().map(|&(x, y, b)| {
                        Circle::new((x, y), 3, if b { RED } else { blue }.filled())
                    }))
                    .map_err(|e| e.to_string())?;
                if points.iter().any(|p| p.2) {
                    chart
                        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                        .map_err(|e| e.to_string())?
                        .label("the strut bottoms")
                        .legend(|(x, y)| Circle::new((x + 10, y), 4, RED.filled()));
                }
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(|e| e.to_string())?;
            root.present().map_err(|e| e.to_string())?;
        }
        Ok(svg)
    }

    /// A raster chart over `x` of axis `a` across and, up, `y` of axis `b` (or of metric `m`
    /// when `b` is none).
    #[allow(clippy::too_many_arguments)]
    fn render(
        &self,
        title: String,
        (a, x): (usize, Range<f64>),
        (b, m, y): (Option<usize>, usize, Range<f64>),
        (colour, colour_label): (Range<f64>, String),
        legend: Vec<Key>,
        draw: &dyn Fn(&mut crate::raster::Canvas) -> Result<(), String>,
    ) -> Result<String, String> {
        let y_label = match b {
            Some(b) => self.views[b].label.clone(),
            None => self.label(m).to_string(),
        };
        let chart = Raster {
            title,
            x_label: self.views[a].label.clone(),
            y_label,
            x,
            y,
            x_log: self.views[a].log,
            y_log: b.is_some_and(|b| self.views[b].log),
            colour_label,
            colour,
            legend,
            draw,
        };
        render(&chart)
    }
}

/// The bin of `v` among `n` equal bins of `r` (the last one holds `r.end`).
fn bin(v: f64, r: &Range<f64>, n: usize) -> usize {
    (((v - r.start) / (r.end - r.start) * n as f64) as usize).min(n - 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A results file of `rows` synthetic landings over the axes `keys` (values from `point`),
    /// its metrics a smooth function of them; every 97th landing failed, every 5th bottomed.
    fn results(
        dir: &Path,
        keys: &[&str],
        rows: u64,
        point: impl Fn(u64) -> Vec<f64>,
    ) -> std::path::PathBuf {
        use std::io::Write;
        let path = dir.join("results.csv");
        let mut out = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
        let metrics = [
            "stroke_max",
            "strut_force_peak",
            "tyre_force_max",
            "efficiency",
            "ground_load_factor",
            "upper_velocity_min",
            "gas_pressure_max",
            "bottomed",
            "topped_out",
        ];
        writeln!(
            out,
            "index,{},{},status,error",
            keys.join(","),
            metrics.join(",")
        )
        .unwrap();
        for i in 0..rows {
            let p = point(i);
            let axes: Vec<String> = p.iter().map(|v| format!("{v:?}")).collect();
            let cells: Vec<String> = if i % 97 == 0 {
                vec![String::new(); metrics.len()]
            } else {
                metrics
                    .iter()
                    .map(|m| match *m {
                        "bottomed" => (i % 5 == 0).to_string(),
                        "topped_out" => "false".into(),
                        _ => format!("{:?}", p.iter().sum::<f64>().sin()),
                    })
                    .collect()
            };
            let status = if i % 97 == 0 { "failed,\"bad\"" } else { "ok," };
            writeln!(out, "{i},{},{},{status}", axes.join(","), cells.join(",")).unwrap();
        }
        path
    }

    fn plotted(layout: &Layout, path: &Path) -> Vec<(String, String)> {
        plots(layout, path).unwrap_or_else(|f| panic!("{f}"))
    }

    /// A study's layout: `(key, unit, log)` of each axis.
    fn layout(axes: &[(&str, &str, bool)], grid: bool) -> Layout {
        Layout {
            axes: axes
                .iter()
                .map(|&(key, unit, log)| LayoutAxis {
                    key: key.to_string(),
                    label: format!("{key} [{unit}]"),
                    log,
                })
                .collect(),
            grid,
            colour: None,
        }
    }

    #[test]
    fn studies_above_the_exact_limit_are_plotted_binned_in_small_files() {
        let dir = std::env::temp_dir().join(format!("touchdown-binned-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // A 400 x 400 grid: 160 000 landings, binned heat maps.
        let grid = layout(
            &[
                ("aircraft.sink_speed", "m/s", false),
                ("gas.pressure", "Pa", false),
            ],
            true,
        );
        let path = results(
            &dir,
            &["aircraft.sink_speed", "gas.pressure"],
            160_000,
            |i| {
                vec![
                    1.0 + 3.0 * (i / 400) as f64 / 399.0,
                    5e5 + 4e5 * (i % 400) as f64 / 399.0,
                ]
            },
        );
        let drawn = plotted(&grid, &path);
        assert_eq!(drawn.len(), PLOTTED.len());
        for (name, svg) in &drawn {
            assert!(svg.contains("binned: 160000 landings"), "{name}");
            assert!(svg.contains("data:image/png;base64,"), "{name}");
            assert!(svg.len() < 400_000, "{name}: {} bytes", svg.len());
            // The pressure axis in engineering units: 0.5-0.9 MPa reads in kPa.
            assert!(
                svg.contains("aircraft.sink_speed [m/s]") && svg.contains("gas.pressure [kPa]")
            );
        }
        // A latin hypercube of 120 000 over three axes: each metric against each axis.
        let lhs = layout(
            &[
                ("aircraft.sink_speed", "m/s", false),
                ("tyre.stiffness", "N/m", true),
                ("control.yield_stress", "Pa", false),
            ],
            false,
        );
        // Scattered points: each axis a different stride through its range.
        let point = |i: u64| {
            let at = |stride: u64| ((i * stride) % 120_000) as f64 / 120_000.0;
            vec![
                1.0 + 3.0 * at(7919),
                2e5 * 5.0_f64.powf(at(104_729)),
                5e4 * at(15_485_863),
            ]
        };
        let keys = [
            "aircraft.sink_speed",
            "tyre.stiffness",
            "control.yield_stress",
        ];
        let path = results(&dir, &keys, 120_000, point);
        let drawn = plotted(&lhs, &path);
        assert_eq!(drawn.len(), 3 * PLOTTED.len());
        assert!(
            drawn
                .iter()
                .any(|(n, _)| n == "stroke_max-vs-tyre.stiffness.svg")
        );
        for (name, svg) in &drawn {
            assert!(svg.contains("binned: 120000 landings"), "{name}");
            assert!(svg.len() < 400_000, "{name}: {} bytes", svg.len());
            assert!(svg.contains("failed, not drawn (1238)"), "{name}");
        }
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn a_heat_map_has_a_colour_bar_units_and_a_legend() {
        let dir = std::env::temp_dir().join(format!("touchdown-heat-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let grid = layout(
            &[
                ("aircraft.sink_speed", "m/s", false),
                ("aircraft.upper_mass", "kg", false),
            ],
            true,
        );
        let path = results(
            &dir,
            &["aircraft.sink_speed", "aircraft.upper_mass"],
            147,
            |i| {
                vec![
                    1.0 + (i / 49) as f64,
                    500.0 + 1000.0 * (i % 49) as f64 / 48.0,
                ]
            },
        );
        let drawn = plotted(&grid, &path);
        let (_, svg) = drawn.iter().find(|(n, _)| n == "stroke_max.svg").unwrap();
        for text in [
            "aircraft.sink_speed [m/s]",
            "aircraft.upper_mass [kg]",
            // A stroke below a metre reads in mm.
            "max stroke [mm]",
            "failed or undefined (2)",
            "edge of where the strut bottoms",
        ] {
            assert!(svg.contains(text), "no {text:?}");
        }
        // The ticks are rounded: no float noise such as 520.8333333333334.
        assert!(!svg.contains("520.83333"), "unrounded tick");
        assert!(svg.len() < 100_000, "{} bytes", svg.len());
        let _ = std::fs::remove_dir_all(dir);
    }
}
