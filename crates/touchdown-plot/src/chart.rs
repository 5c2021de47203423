//! SVG line charts rendered with plotters: one colour per run, one line style per quantity,
//! the legend beside the plot, event markers on the curves. The chart is drawn at ten times
//! its size and shown at its size (the SVG's viewBox), so that coordinates, which plotters
//! rounds to whole units, have a tenth of a pixel's precision.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use touchdown_dynamics::{EventKind, Row, Sample};

mod legend;

use crate::envelope;
use crate::ticks::engineering;
use legend::legend;
use plotters::coord::types::RangedCoordf64;

/// The factor the chart is drawn at.
const SCALE: i32 = 10;
/// The chart's size as shown [px].
const WIDTH: i32 = 1060;
const HEIGHT: i32 = 560;
/// The legend's width beside the plot [px]: a fifth of the chart's.
const LEGEND: i32 = WIDTH / 5;
/// The most characters of a legend line; a longer label wraps at a space.
const LEGEND_CHARS: usize = 27;

/// One curve: a label, its points, the run it belongs to (its colour), the quantity (its
/// line style), and its event markers `(x, y, code)`.
pub struct Curve {
    /// The legend's text.
    pub label: String,
    /// The points `(x, y)`, in the axes' units.
    pub points: Vec<(f64, f64)>,
    /// The run, which picks the colour ([`REFERENCE_CURVE`] for a reference in black).
    pub run: usize,
    /// The quantity, which picks the line style.
    pub style: usize,
    /// Event markers `(x, y, code)`.
    pub markers: Vec<(f64, f64, &'static str)>,
}

/// Tableau's ten colours, distinct to most eyes; further runs take evenly spaced hues.
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
];

/// The "run" of a reference curve (the static gas spring), drawn in dark grey.
pub const REFERENCE_CURVE: usize = usize::MAX;

/// The colour of run `i`.
fn colour(i: usize) -> RGBColor {
    match PALETTE.get(i) {
        Some(c) => *c,
        None if i == REFERENCE_CURVE => RGBColor(70, 70, 70),
        None => {
            let hue = (i as f64 * 0.618_034).fract();
            let c = HSLColor(hue, 0.65, 0.42).to_rgba();
            RGBColor(c.0, c.1, c.2)
        }
    }
}

/// The codes of the events marked on time plots, and what they mean.
pub const EVENT_CODES: [(&str, &str); 10] = [
    ("B", "breakout"),
    ("U", "spin-up"),
    ("K", "skid"),
    ("S", "stick"),
    ("P", "slip"),
    ("X", "bottoming"),
    ("T", "top-out"),
    ("L", "lift-off"),
    ("C", "touch-down again"),
    ("^", "a summary's peak"),
];

/// The marker code of an event row, if its kind is marked.
pub fn event_code(row: Row) -> Option<&'static str> {
    let Row::Event(kind) = row else { return None };
    Some(match kind {
        EventKind::Breakout => "B",
        EventKind::Stick => "S",
        EventKind::Slip(_) => "P",
        EventKind::Bottoming => "X",
        EventKind::TopOut => "T",
        EventKind::LiftOff => "L",
        EventKind::Contact => "C",
        EventKind::SpinUp => "U",
        EventKind::Skid => "K",
        EventKind::PeakStrutForce
        | EventKind::PeakTyreForce
        | EventKind::MaxStroke
        | EventKind::PeakGroundDrag
        | EventKind::PeakGroundDragForward
        | EventKind::PeakAxleLoadAft
        | EventKind::PeakAxleLoadForward => "^",
        _ => return None,
    })
}

/// What a chart shows.
pub struct Chart<'a> {
    /// The title above the plot.
    pub title: String,
    /// The x axis's title, with its unit.
    pub x_label: &'a str,
    /// The y axis's title, with its unit.
    pub y_label: &'a str,
    /// The curves, drawn in order.
    pub curves: Vec<Curve>,
    /// Whether to explain the event codes in the legend.
    pub events: bool,
}

/// A coordinate as drawn: scaled.
fn px(v: i32) -> i32 {
    v * SCALE
}

/// The chart as an SVG document.
pub fn render(chart: &Chart) -> Result<String, String> {
    // Engineering units per axis, from the data's magnitude: the data stay SI, the chart
    // reads in kN, MPa or mm.
    let (mut x_abs, mut y_abs) = (0.0_f64, 0.0_f64);
    for (x, y) in chart.curves.iter().flat_map(|c| c.points.iter()) {
        if x.is_finite() {
            x_abs = x_abs.max(x.abs());
        }
        if y.is_finite() {
            y_abs = y_abs.max(y.abs());
        }
    }
    let (x_label, x_scale) = engineering(chart.x_label, x_abs);
    let (y_label, y_scale) = engineering(chart.y_label, y_abs);
    if x_scale.to_bits() != 1f64.to_bits() || y_scale.to_bits() != 1f64.to_bits() {
        let scaled = Chart {
            title: chart.title.clone(),
            x_label: &x_label,
            y_label: &y_label,
            curves: chart
                .curves
                .iter()
                .map(|c| Curve {
                    label: c.label.clone(),
                    points: c
                        .points
                        .iter()
                        .map(|(x, y)| (x * x_scale, y * y_scale))
                        .collect(),
                    run: c.run,
                    style: c.style,
                    markers: c
                        .markers
                        .iter()
                        .map(|(x, y, code)| (x * x_scale, y * y_scale, *code))
                        .collect(),
                })
                .collect(),
            events: chart.events,
        };
        return render_si(&scaled);
    }
    render_si(chart)
}

fn render_si(chart: &Chart) -> Result<String, String> {
    let mut svg = String::new();
    {
        let size = (px(WIDTH) as u32, px(HEIGHT) as u32);
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (plot_area, legend_area) = root.split_horizontally(px(WIDTH - LEGEND));
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for (x, y) in chart.curves.iter().flat_map(|c| c.points.iter()) {
            x0 = x0.min(*x);
            x1 = x1.max(*x);
            y0 = y0.min(*y);
            y1 = y1.max(*y);
        }
        if !(x0.is_finite() && x1.is_finite() && y0.is_finite() && y1.is_finite()) {
            (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
        }
        let pad = 0.05 * (y1 - y0).abs().max(1e-9);
        let x1 = if x1 > x0 { x1 } else { x0 + 1.0 };
        let (y0, y1) = (y0 - pad, y1 + pad);
        let mut ctx = ChartBuilder::on(&plot_area)
            .caption(&chart.title, ("sans-serif", px(20)))
            .margin(px(12))
            .x_label_area_size(px(44))
            .y_label_area_size(px(78))
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        let x_ticks = Ticks::over(x0, x1);
        let y_ticks = Ticks::over(y0, y1);
        ctx.configure_mesh()
            .x_desc(chart.x_label)
            .y_desc(chart.y_label)
            .x_labels(10)
            .y_labels(10)
            .x_label_formatter(&|v| x_ticks.label(*v))
            .y_label_formatter(&|v| y_ticks.label(*v))
            .label_style(("sans-serif", px(13)))
            .axis_desc_style(("sans-serif", px(15)))
            .light_line_style(RGBColor(238, 238, 238).stroke_width(px(1) as u32))
            .bold_line_style(RGBColor(215, 215, 215).stroke_width(px(1) as u32))
            .axis_style(BLACK.stroke_width(px(1) as u32))
            .draw()
            .map_err(|e| e.to_string())?;
        let span = (x0, x1);
        let enveloped: Vec<bool> = (chart.curves.iter())
            .map(|c| envelope::oscillates(&c.points, span))
            .collect();
        for (curve, &band) in chart.curves.iter().zip(&enveloped) {
            let style = colour(curve.run).stroke_width((2 * SCALE) as u32);
            let points = curve.points.iter().copied();
            if band {
                draw_envelope(&mut ctx, curve, span)?;
            }
            let drawn = match curve.style % 4 {
                _ if band => None,
                0 => Some(ctx.draw_series(LineSeries::new(points, style)).err()),
                1 => Some(
                    ctx.draw_series(DashedLineSeries::new(points, px(9), px(5), style))
                        .err(),
                ),
                2 => Some(
                    ctx.draw_series(DashedLineSeries::new(points, px(2), px(4), style))
                        .err(),
                ),
                _ => Some(
                    ctx.draw_series(DashedLineSeries::new(points, px(16), px(5), style))
                        .err(),
                ),
            };
            if let Some(Some(e)) = drawn {
                return Err(e.to_string());
            }
            let run_colour = colour(curve.run);
            // Markers of one code within about 6 px drawn once; on a chart with a chattering
            // curve, once in about 40 px.
            let gap = if enveloped.contains(&true) { 7.0 } else { 1.0 };
            for (x, y, code) in &envelope::sparse_markers(&curve.markers, span, gap) {
                let fill = run_colour.filled();
                ctx.draw_series(std::iter::once(Circle::new((*x, *y), px(3), fill)))
                    .map_err(|e| e.to_string())?;
                let style = TextStyle::from(("sans-serif", px(11)).into_font())
                    .color(&run_colour)
                    .pos(Pos::new(HPos::Center, VPos::Bottom));
                ctx.draw_series(std::iter::once(Text::new(
                    code.to_string(),
                    (*x, *y),
                    style,
                )))
                .map_err(|e| e.to_string())?;
            }
        }
        legend(&legend_area, chart, &enveloped)?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(shown_at_size(&svg))
}

/// A curve that oscillates faster than a pixel: the band between its least and greatest value
/// in each pixel column, lightly filled, its two edges drawn thin.
fn draw_envelope<DB: DrawingBackend>(
    ctx: &mut ChartContext<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    curve: &Curve,
    span: (f64, f64),
) -> Result<(), String> {
    let band = envelope::envelope(&curve.points, span);
    let c = colour(curve.run);
    let outline: Vec<(f64, f64)> = (band.iter().map(|b| (b.0, b.2)))
        .chain(band.iter().rev().map(|b| (b.0, b.1)))
        .collect();
    let e = |x: &dyn std::fmt::Display| x.to_string();
    ctx.draw_series(std::iter::once(Polygon::new(outline, c.mix(0.3).filled())))
        .map_err(|x| e(&x))?;
    for edge in [
        |b: &(f64, f64, f64)| (b.0, b.1),
        |b: &(f64, f64, f64)| (b.0, b.2),
    ] {
        ctx.draw_series(LineSeries::new(
            band.iter().map(edge),
            c.stroke_width(SCALE as u32),
        ))
        .map_err(|x| e(&x))?;
    }
    Ok(())
}

/// The SVG drawn at [`SCALE`] times its size, declared at its size.
fn shown_at_size(svg: &str) -> String {
    let drawn = format!("width=\"{}\" height=\"{}\"", px(WIDTH), px(HEIGHT));
    let shown = format!("width=\"{WIDTH}\" height=\"{HEIGHT}\"");
    svg.replacen(&drawn, &shown, 1)
}

/// Tick labels of one axis, all with the decimals its tick spacing needs.
struct Ticks {
    decimals: usize,
}

impl Ticks {
    fn over(low: f64, high: f64) -> Self {
        // plotters puts about ten ticks on a round step.
        let step = ((high - low).abs() / 10.0).max(f64::MIN_POSITIVE);
        let decimals = (-step.log10().floor()).clamp(0.0, 9.0) as usize;
        Self { decimals }
    }

    fn label(&self, v: f64) -> String {
        crate::ticks::text_with(v, self.decimals)
    }
}

/// The markers of a curve of `y` against `x`: its run's marked events.
pub fn markers(
    samples: &[Sample],
    x: impl Fn(&Sample) -> f64,
    y: impl Fn(&Sample) -> f64,
) -> Vec<(f64, f64, &'static str)> {
    samples
        .iter()
        .filter_map(|s| event_code(s.row).map(|code| (x(s), y(s), code)))
        .collect()
}

/// The plotted quantities, whose extrema a thinned history keeps.
const PLOTTED: [fn(&Sample) -> f64; 10] = [
    |s| s.upper_displacement,
    |s| s.lower_displacement,
    |s| s.stroke,
    |s| s.upper_velocity,
    |s| s.lower_velocity,
    |s| s.stroke_rate,
    |s| s.strut_force,
    |s| s.tyre_force,
    |s| s.gas_force,
    |s| s.hydraulic_force,
];

/// A history thinned to about `points` samples for plotting: the samples are cut into
/// buckets, and each bucket keeps its first sample and the samples where any plotted
/// quantity has its least and greatest value, so no peak is lost. Event points are kept.
pub fn thin(samples: &[Sample], points: usize) -> Vec<Sample> {
    let per_bucket = 2 * PLOTTED.len() + 1;
    let buckets = (points / per_bucket).max(1);
    if samples.len() <= points {
        return samples.to_vec();
    }
    let size = samples.len().div_ceil(buckets);
    let mut keep = vec![false; samples.len()];
    for (b, bucket) in samples.chunks(size).enumerate() {
        let offset = b * size;
        keep[offset] = true;
        for q in PLOTTED {
            let (mut lo, mut hi) = (0, 0);
            for (i, s) in bucket.iter().enumerate() {
                if q(s) < q(&bucket[lo]) {
                    lo = i;
                }
                if q(s) > q(&bucket[hi]) {
                    hi = i;
                }
            }
            keep[offset + lo] = true;
            keep[offset + hi] = true;
        }
        for (i, s) in bucket.iter().enumerate() {
            keep[offset + i] |= s.row != touchdown_dynamics::Row::Sample;
        }
    }
    if let Some(last) = keep.last_mut() {
        *last = true;
    }
    samples
        .iter()
        .zip(keep)
        .filter_map(|(s, k)| k.then_some(*s))
        .collect()
}
