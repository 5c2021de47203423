//! A study's plots, from its results file (streamed: a study of any size is plotted in bounded
//! memory), or from the rows a sweep made as it wrote them. A one-axis study: each metric
//! against its axis. A two-axis grid: a heat map of each metric with the region where the strut
//! bottoms outlined. Any other study (zip, latin
//! hypercube, grids of three or more axes): each metric against each axis, each landing a dot
//! coloured by the next axis. Above [`MOST_EXACT`] landings the cells and dots are binned.
//! Heat maps and scatters are [`raster`] charts: a colour bar with values and units, a legend
//! for the failed, undefined and bottomed landings, axis names with units.

use std::ops::Range;
use std::path::Path;

use plotters::prelude::*;
use touchdown::scenario::axis_label;
use touchdown::study::{Sampling, Scale, StudySpec};

use crate::Failure;
use crate::raster::{Key, Raster, UNDEFINED, render, tidy, viridis, widened};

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
    ("drag_force_max", "peak drag (spin-up), aft [N]"),
    ("springback_force_max", "peak forward drag (springback) [N]"),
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
}

/// The results file's columns of interest.
pub struct Columns {
    axes: Vec<usize>,
    plotted: Vec<(&'static str, &'static str)>,
    metrics: Vec<Option<usize>>,
    bottomed: Option<usize>,
}

fn open(path: &Path) -> Result<csv::Reader<std::fs::File>, Failure> {
    csv::Reader::from_path(path)
        .map_err(|e| Failure::failed(format!("cannot read {}: {e}", path.display())))
}

fn columns(reader: &mut csv::Reader<std::fs::File>, keys: &[&str]) -> Result<Columns, Failure> {
    let header = reader
        .headers()
        .map_err(|e| Failure::failed(e.to_string()))?
        .clone();
    Ok(Columns::of(&header.iter().collect::<Vec<_>>(), keys))
}

impl Columns {
    /// The columns of interest of a results file with `header`, for a study of axes `keys`.
    pub fn of(header: &[&str], keys: &[&str]) -> Self {
        let column = |name: &str| header.iter().position(|h| *h == name);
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
        }
    }
}

/// Every row of the file, one at a time.
fn for_each_row(path: &Path, columns: &Columns, mut f: impl FnMut(Row)) -> Result<(), Failure> {
    let mut reader = open(path)?;
    let mut record = csv::StringRecord::new();
    while reader
        .read_record(&mut record)
        .map_err(|e| Failure::failed(e.to_string()))?
    {
        let value = |i: Option<usize>| {
            i.and_then(|i| record.get(i))
                .and_then(|v| v.parse::<f64>().ok())
                .unwrap_or(f64::NAN)
        };
        f(Row {
            axes: columns.axes.iter().map(|&c| value(Some(c))).collect(),
            metrics: columns.metrics.iter().map(|&c| value(c)).collect(),
            bottomed: columns.bottomed.and_then(|c| record.get(c)) == Some("true"),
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

/// An axis of a plot: its label and whether it is drawn in the logarithm.
struct AxisView {
    label: String,
    log: bool,
}

impl AxisView {
    fn of(spec: &StudySpec, i: usize) -> Self {
        let axis = &spec.axes[i];
        let log = axis.scale == Some(Scale::Log);
        let label = axis_label(&axis.key);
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
pub fn plots(spec: &StudySpec, results: &Path) -> Result<Vec<(String, String)>, Failure> {
    plots_of(spec, results, None)
}

/// [`plots`], given the file's rows where the caller has them all in order (a sweep that ran
/// every landing of a study of at most [`MOST_EXACT`]), so that the file is not read again.
pub fn plots_of(
    spec: &StudySpec,
    results: &Path,
    known: Option<Vec<Row>>,
) -> Result<Vec<(String, String)>, Failure> {
    let keys: Vec<&str> = spec.axes.iter().map(|a| a.key.as_str()).collect();
    let mut reader = open(results)?;
    let columns = columns(&mut reader, &keys)?;
    drop(reader);
    if columns.axes.len() != keys.len() {
        return Err(Failure::failed(format!(
            "{}: the results lack an axis column",
            results.display()
        )));
    }
    let views: Vec<AxisView> = (0..keys.len()).map(|i| AxisView::of(spec, i)).collect();
    // First pass: the extents (in the plotted coordinates), and the rows while few.
    let mut count = 0_u64;
    let mut axis_extents = vec![Extent::EMPTY; keys.len()];
    let mut metric_extents = vec![Extent::EMPTY; columns.plotted.len()];
    let mut rows = Vec::new();
    let mut visit = |row: Row| {
        count += 1;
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
    let study = Study {
        keys: &keys,
        views: &views,
        columns: &columns,
        results,
        count,
        axis_extents: &axis_extents,
        metric_extents: &metric_extents,
    };
    let mut out = Vec::new();
    for m in 0..columns.plotted.len() {
        let name = columns.plotted[m].0;
        let e = |x: String| Failure::failed(format!("plot {name}: {x}"));
        if keys.len() == 1 && exact {
            out.push((format!("{name}.svg"), study.line(m, &rows).map_err(e)?));
        } else if keys.len() == 2 && spec.sampling == Sampling::Grid {
            let svg = if exact {
                study.heat_map(m, &rows)
            } else {
                study.binned_heat_map(m)?
            };
            out.push((format!("{name}.svg"), svg.map_err(e)?));
        } else {
            for (a, key) in keys.iter().enumerate() {
                let svg = if exact {
                    study.scatter(m, a, &rows)
                } else {
                    study.binned_scatter(m, a)?
                };
                out.push((format!("{name}-vs-{key}.svg"), svg.map_err(e)?));
            }
        }
    }
    Ok(out)
}

/// What the plots of one study share.
struct Study<'a> {
    keys: &'a [&'a str],
    views: &'a [AxisView],
    columns: &'a Columns,
    results: &'a Path,
    count: u64,
    axis_extents: &'a [Extent],
    metric_extents: &'a [Extent],
}

/// The legend entry of landings with no value.
fn undefined_key(failed: u64) -> Key {
    Key::Fill(UNDEFINED, format!("failed or undefined ({failed})"))
}

impl Study<'_> {
    fn label(&self, m: usize) -> &'static str {
        self.columns.plotted[m].1
    }

    /// The colouring axis of a scatter against axis `a`: the next one (none for one axis).
    fn colouring(&self, a: usize) -> Option<usize> {
        (self.keys.len() > 1).then(|| (a + 1) % self.keys.len())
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
                0 => format!("{} against {}", self.label(m), self.keys[0]),
                n => format!(
                    "{} against {} ({n} failed or undefined, not drawn)",
                    self.label(m),
                    self.keys[0]
                ),
            };
            let mut chart = ChartBuilder::on(&root)
                .caption(title, ("sans-serif", 18))
                .margin(14)
                .x_label_area_size(48)
                .y_label_area_size(86)
                .build_cartesian_2d(self.axis_extents[0].range(), (y.start - pad)..(y.end + pad))
                .map_err(|e| e.to_string())?;
            let log = view.log;
            chart
                .configure_mesh()
                .x_desc(&view.label)
                .y_desc(self.label(m))
                .x_label_formatter(&|v| tidy(if log { 10f64.powf(*v) } else { *v }))
                .y_label_formatter(&|v| tidy(*v))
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

    /// A two-axis grid: a cell per landing, coloured by the metric, the edges between bottomed
    /// and not-bottomed cells drawn black.
    fn heat_map(&self, m: usize, rows: &[Row]) -> Result<String, String> {
        let distinct = |a: usize| {
            let mut d: Vec<f64> = rows
                .iter()
                .map(|r| self.views[a].at(r.axes[a]))
                .filter(|x| x.is_finite())
                .collect();
            d.sort_by(f64::total_cmp);
            d.dedup();
            d
        };
        let (xs, ys) = (distinct(0), distinct(1));
        let (nx, ny) = (xs.len(), ys.len());
        let mut grid = vec![(f64::NAN, false); nx * ny];
        for r in rows {
            let (x, y) = (self.views[0].at(r.axes[0]), self.views[1].at(r.axes[1]));
            // The values came from the same text: equal to the bit.
            let find = |d: &[f64], v: f64| d.binary_search_by(|p| p.total_cmp(&v)).ok();
            if let (Some(a), Some(b)) = (find(&xs, x), find(&ys, y)) {
                grid[a * ny + b] = (r.metrics[m], r.bottomed);
            }
        }
        let failed = grid.iter().filter(|c| !c.0.is_finite()).count() as u64;
        self.cells(m, &edges(&xs), &edges(&ys), &grid, failed, None)
    }

    /// A two-axis grid of more landings than are drawn one by one: the mean of each bin, the
    /// bins where most landings bottom outlined.
    fn binned_heat_map(&self, m: usize) -> Result<Result<String, String>, Failure> {
        let (bx, by) = BINS;
        let (rx, ry) = (self.axis_extents[0].range(), self.axis_extents[1].range());
        let mut sums = vec![(0.0, 0_u32, 0_u32, 0_u32); bx * by];
        for_each_row(self.results, self.columns, |r| {
            let (x, y) = (self.views[0].at(r.axes[0]), self.views[1].at(r.axes[1]));
            if !(x.is_finite() && y.is_finite()) {
                return;
            }
            let cell = &mut sums[bin(x, &rx, bx) * by + bin(y, &ry, by)];
            if r.metrics[m].is_finite() {
                cell.0 += r.metrics[m];
                cell.1 += 1;
            } else {
                cell.3 += 1;
            }
            cell.2 += u32::from(r.bottomed);
        })?;
        let failed = sums.iter().map(|c| u64::from(c.3)).sum();
        let grid: Vec<(f64, bool)> = sums
            .iter()
            .map(|&(sum, n, bottomed, bad)| {
                let total = n + bad;
                let mean = if n > 0 { sum / f64::from(n) } else { f64::NAN };
                (mean, total > 0 && 2 * bottomed > total)
            })
            .collect();
        let spaced = |r: &Range<f64>, n: usize| -> Vec<f64> {
            (0..=n)
                .map(|i| r.start + (r.end - r.start) * i as f64 / n as f64)
                .collect()
        };
        let note = format!("binned: {} landings in {bx} × {by} bins", self.count);
        Ok(self.cells(
            m,
            &spaced(&rx, bx),
            &spaced(&ry, by),
            &grid,
            failed,
            Some(note),
        ))
    }

    /// Draw cells between `x_edges` and `y_edges` (`grid[a * ny + b]`: value and bottomed).
    fn cells(
        &self,
        m: usize,
        x_edges: &[f64],
        y_edges: &[f64],
        grid: &[(f64, bool)],
        failed: u64,
        note: Option<String>,
    ) -> Result<String, String> {
        let (nx, ny) = (x_edges.len() - 1, y_edges.len() - 1);
        let extent = self.metric_extents[m];
        let (lo, hi) = (extent.range().start, extent.range().end);
        let any = grid.iter().any(|c| c.1);
        let all = grid.iter().all(|c| c.1);
        let draw = |canvas: &mut crate::raster::Canvas| -> Result<(), String> {
            canvas
                .draw_series((0..nx * ny).map(|i| {
                    let (a, b) = (i / ny, i % ny);
                    let v = grid[i].0;
                    let colour = if v.is_finite() {
                        viridis(v, lo, hi)
                    } else {
                        UNDEFINED
                    };
                    Rectangle::new(
                        [(x_edges[a], y_edges[b]), (x_edges[a + 1], y_edges[b + 1])],
                        colour.filled(),
                    )
                }))
                .map_err(|e| e.to_string())?;
            let mut lines = Vec::new();
            for a in 0..nx {
                for b in 0..ny {
                    let here = grid[a * ny + b].1;
                    if a + 1 < nx && grid[(a + 1) * ny + b].1 != here {
                        lines.push(vec![
                            (x_edges[a + 1], y_edges[b]),
                            (x_edges[a + 1], y_edges[b + 1]),
                        ]);
                    }
                    if b + 1 < ny && grid[a * ny + b + 1].1 != here {
                        lines.push(vec![
                            (x_edges[a], y_edges[b + 1]),
                            (x_edges[a + 1], y_edges[b + 1]),
                        ]);
                    }
                }
            }
            canvas
                .draw_series(
                    lines
                        .into_iter()
                        .map(|l| PathElement::new(l, BLACK.stroke_width(3))),
                )
                .map_err(|e| e.to_string())?;
            Ok(())
        };
        let mut legend = vec![undefined_key(failed)];
        legend.push(Key::Line(
            BLACK,
            match (any, all) {
                (false, _) => "no landing bottoms".to_string(),
                (true, true) => "every landing bottoms".to_string(),
                _ => "edge of where the strut bottoms".to_string(),
            },
        ));
        let title = match note {
            Some(n) => format!("{} ({n})", self.label(m)),
            None => self.label(m).to_string(),
        };
        let (x, y) = (x_edges[0]..x_edges[nx], y_edges[0]..y_edges[ny]);
        let colour = (lo..hi, self.label(m).to_string());
        self.render(title, (0, x), (Some(1), m, y), colour, legend, &draw)
    }

    /// The metric against axis `a`, each landing a dot coloured by the next axis, ringed black
    /// where the strut bottoms.
    fn scatter(&self, m: usize, a: usize, rows: &[Row]) -> Result<String, String> {
        let c = self.colouring(a);
        let colour = c.map_or(0.0..1.0, |c| self.axis_extents[c].range());
        let failed = rows.iter().filter(|r| !r.metrics[m].is_finite()).count() as u64;
        let blue = RGBColor(31, 119, 180);
        let draw = |canvas: &mut crate::raster::Canvas| -> Result<(), String> {
            let dots = rows.iter().filter(|r| r.metrics[m].is_finite()).map(|r| {
                let fill = match c {
                    Some(c) => viridis(self.views[c].at(r.axes[c]), colour.start, colour.end),
                    None => blue,
                };
                (self.views[a].at(r.axes[a]), r.metrics[m], fill, r.bottomed)
            });
            let dots: Vec<_> = dots.collect();
            canvas
                .draw_series(
                    dots.iter()
                        .map(|&(x, y, fill, _)| Circle::new((x, y), 3, fill.filled())),
                )
                .map_err(|e| e.to_string())?;
            canvas
                .draw_series(
                    dots.iter()
                        .filter(|d| d.3)
                        .map(|&(x, y, _, _)| Circle::new((x, y), 4, BLACK.stroke_width(1))),
                )
                .map_err(|e| e.to_string())?;
            Ok(())
        };
        let legend = vec![
            Key::Fill(UNDEFINED, format!("failed, not drawn ({failed})")),
            Key::Line(BLACK, "black ring: the strut bottoms".to_string()),
        ];
        let colour_label = c.map_or_else(|| "-".to_string(), |c| self.views[c].label.clone());
        let title = format!("{} against {}", self.label(m), self.keys[a]);
        let (x, y) = (
            self.axis_extents[a].padded(),
            self.metric_extents[m].padded(),
        );
        self.render(
            title,
            (a, x),
            (None, m, y),
            (colour.clone(), colour_label),
            legend,
            &draw,
        )
    }

    /// [`Study::scatter`] of more landings than are drawn one by one: each bin of the axis and
    /// the metric coloured by the mean of the next axis over its landings (one axis: by their
    /// number).
    fn binned_scatter(&self, m: usize, a: usize) -> Result<Result<String, String>, Failure> {
        let (bx, by) = BINS;
        let c = self.colouring(a);
        let (rx, ry) = (self.axis_extents[a].range(), self.metric_extents[m].range());
        let mut sums = vec![(0.0, 0_u32); bx * by];
        let mut failed = 0_u64;
        for_each_row(self.results, self.columns, |r| {
            let (x, y) = (self.views[a].at(r.axes[a]), r.metrics[m]);
            if !(x.is_finite() && y.is_finite()) {
                failed += 1;
                return;
            }
            let cell = &mut sums[bin(x, &rx, bx) * by + bin(y, &ry, by)];
            cell.0 += c.map_or(1.0, |c| self.views[c].at(r.axes[c]));
            cell.1 += 1;
        })?;
        let value = |&(sum, n): &(f64, u32)| match (n, c) {
            (0, _) => f64::NAN,
            (_, Some(_)) => sum / f64::from(n),
            (_, None) => f64::from(n),
        };
        let mut range = Extent::EMPTY;
        for v in sums.iter().map(value) {
            range.add(v);
        }
        let colour = match c {
            Some(c) => self.axis_extents[c].range(),
            None => range.range(),
        };
        let (wx, wy) = (
            (rx.end - rx.start) / bx as f64,
            (ry.end - ry.start) / by as f64,
        );
        let draw = |canvas: &mut crate::raster::Canvas| -> Result<(), String> {
            canvas
                .draw_series(
                    sums.iter()
                        .enumerate()
                        .filter(|(_, s)| s.1 > 0)
                        .map(|(i, s)| {
                            let (p, q) = ((i / by) as f64, (i % by) as f64);
                            let (x, y) = (rx.start + p * wx, ry.start + q * wy);
                            Rectangle::new(
                                [(x, y), (x + wx, y + wy)],
                                viridis(value(s), colour.start, colour.end).filled(),
                            )
                        }),
                )
                .map_err(|e| e.to_string())?;
            Ok(())
        };
        let legend = vec![
            Key::Fill(UNDEFINED, format!("failed, not drawn ({failed})")),
            Key::Fill(WHITE, "white: no landing".to_string()),
        ];
        let colour_label = match c {
            Some(c) => format!("mean {}", self.views[c].label),
            None => "landings per bin".to_string(),
        };
        let title = format!(
            "{} against {} (binned: {} landings in {bx} × {by} bins)",
            self.label(m),
            self.keys[a],
            self.count
        );
        Ok(self.render(
            title,
            (a, rx.clone()),
            (None, m, ry.clone()),
            (colour.clone(), colour_label),
            legend,
            &draw,
        ))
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

/// The edges of cells centred on sorted values: midway between neighbours, and as far beyond
/// the ends as the nearest neighbour (a single value: a tenth of it, or a half, either side).
fn edges(values: &[f64]) -> Vec<f64> {
    match values {
        [] => vec![0.0, 1.0],
        [v] => {
            let half = if *v == 0.0 { 0.5 } else { 0.1 * v.abs() };
            vec![v - half, v + half]
        }
        _ => {
            let n = values.len();
            let mut e = Vec::with_capacity(n + 1);
            e.push(values[0] - 0.5 * (values[1] - values[0]));
            e.extend(values.windows(2).map(|w| 0.5 * (w[0] + w[1])));
            e.push(values[n - 1] + 0.5 * (values[n - 1] - values[n - 2]));
            e
        }
    }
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
        let metrics = touchdown::report::metric_columns(false);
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

    fn plotted(spec: &StudySpec, path: &Path) -> Vec<(String, String)> {
        plots(spec, path).unwrap_or_else(|f| panic!("{}", f.message))
    }

    fn spec(text: &str) -> StudySpec {
        toml::from_str(text).unwrap()
    }

    #[test]
    fn studies_above_the_exact_limit_are_plotted_binned_in_small_files() {
        let dir = std::env::temp_dir().join(format!("touchdown-binned-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // A 400 x 400 grid: 160 000 landings, binned heat maps.
        let grid = spec(
            "[[axis]]\nkey = \"aircraft.sink_speed\"\nstart = 1.0\nstop = 4.0\ncount = 400\n\
             [[axis]]\nkey = \"gas.pressure\"\nstart = 5e5\nstop = 9e5\ncount = 400\n",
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
            assert!(svg.contains("aircraft.sink_speed [m/s]") && svg.contains("gas.pressure [Pa]"));
        }
        // A latin hypercube of 120 000 over three axes: each metric against each axis.
        let lhs = spec(
            "sampling = \"latin-hypercube\"\ncount = 120000\nseed = 1\n\
             [[axis]]\nkey = \"aircraft.sink_speed\"\nstart = 1.0\nstop = 4.0\n\
             [[axis]]\nkey = \"tyre.stiffness\"\nstart = 2e5\nstop = 1e6\nscale = \"log\"\n\
             [[axis]]\nkey = \"control.yield_stress\"\nstart = 0.0\nstop = 5e4\n",
        );
        let points = touchdown::study::Points::new(&lhs).unwrap();
        let keys = [
            "aircraft.sink_speed",
            "tyre.stiffness",
            "control.yield_stress",
        ];
        let path = results(&dir, &keys, 120_000, |i| points.point(i));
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
        let grid = spec(
            "[[axis]]\nkey = \"aircraft.sink_speed\"\nvalues = [1.0, 2.0, 3.0]\n\
             [[axis]]\nkey = \"aircraft.upper_mass\"\nstart = 500.0\nstop = 1500.0\ncount = 49\n",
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
            "max stroke [m]",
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
