//! Charts of many cells or points: the axes, ticks and labels drawn as SVG, and what lies
//! inside the plot drawn into a bitmap of the plot's size, embedded as one PNG image. So a heat
//! map of 10^5 cells or a scatter of 10^5 landings is a file of tens of kB, not megabytes. A
//! colour bar with its values and unit, and a legend, stand beside the plot.

use std::ops::Range;

use base64::Engine;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

use crate::ticks;

/// The chart's size [px].
const WIDTH: u32 = 1000;
const HEIGHT: u32 = 620;
/// The width of the column beside the plot, for the colour bar and the legend [px].
const SIDE: u32 = 230;

/// What a raster chart draws into, in the plot's coordinates.
pub type Canvas<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The colour of a value in `lo..hi` on the perceptual map (viridis).
pub fn viridis(v: f64, lo: f64, hi: f64) -> RGBColor {
    let u = if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
    ViridisRGB::get_color(u.clamp(0.0, 1.0) as f32)
}

/// The colour of a cell with no value: a failed landing, or none.
pub const UNDEFINED: RGBColor = RGBColor(190, 190, 190);

/// A legend entry: a swatch (a filled square, or a line) and its text.
pub enum Key {
    /// A filled square of the colour.
    Fill(RGBColor, String),
    /// A line of the colour.
    Line(RGBColor, String),
}

/// A raster chart.
pub struct Raster<'f> {
    /// The title above the plot.
    pub title: String,
    /// The x axis's title, with its unit.
    pub x_label: String,
    /// The y axis's title, with its unit.
    pub y_label: String,
    /// The x axis's range, in the plotted coordinate (the logarithm on a log axis).
    pub x: Range<f64>,
    /// The y axis's range, likewise.
    pub y: Range<f64>,
    /// Whether an axis is drawn in the base-10 logarithm of its values (its ticks then show
    /// the values).
    pub x_log: bool,
    /// Whether the y axis is, likewise.
    pub y_log: bool,
    /// The colour bar: its label (with the unit) and range.
    pub colour_label: String,
    /// The colour bar's range.
    pub colour: Range<f64>,
    /// The legend's entries below the colour bar.
    pub legend: Vec<Key>,
    /// Draws the plot's content.
    pub draw: &'f dyn Fn(&mut Canvas) -> Result<(), String>,
}

/// A range that is not empty: a flat one is widened by half of its size (or by a half).
pub fn widened(lo: f64, hi: f64) -> Range<f64> {
    if !(lo.is_finite() && hi.is_finite()) {
        return 0.0..1.0;
    }
    if hi > lo {
        lo..hi
    } else {
        let pad = if lo == 0.0 { 0.5 } else { 0.5 * lo.abs() };
        (lo - pad)..(hi + pad)
    }
}

/// Render the chart as SVG.
pub fn render(chart: &Raster) -> Result<String, String> {
    let e = |e: &dyn std::fmt::Display| e.to_string();
    let mut svg = String::new();
    let image;
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(|x| e(&x))?;
        let (main, side) = root.split_horizontally(WIDTH - SIDE);
        let x_axis = Axis::of(&chart.x_label, &chart.x, chart.x_log);
        let y_axis = Axis::of(&chart.y_label, &chart.y, chart.y_log);
        let mut axes = ChartBuilder::on(&main)
            .caption(&chart.title, ("sans-serif", 18))
            .margin(14)
            .x_label_area_size(48)
            .y_label_area_size(86)
            .build_cartesian_2d(
                ticks::Ticked::new(chart.x.clone(), x_axis.ticks.clone()),
                ticks::Ticked::new(chart.y.clone(), y_axis.ticks.clone()),
            )
            .map_err(|x| e(&x))?;
        axes.configure_mesh()
            .disable_mesh()
            .x_desc(&x_axis.label)
            .y_desc(&y_axis.label)
            .x_label_formatter(&|v| x_axis.text(*v))
            .y_label_formatter(&|v| y_axis.text(*v))
            .draw()
            .map_err(|x| e(&x))?;
        let (xs, ys) = axes.plotting_area().get_pixel_range();
        image = plot_image(chart, xs, ys)?;
        colour_bar(&side, chart)?;
        root.present().map_err(|x| e(&x))?;
    }
    // The plot's content under nothing but its frame: inserted before the closing tag.
    let at = svg.rfind("</svg>").ok_or("no SVG was drawn")?;
    svg.insert_str(at, &image);
    Ok(svg)
}

/// An axis as drawn: its title in engineering units, its ticks at round values (in the
/// plotted coordinate: the logarithm on a log axis) and the factor from SI to its unit.
pub struct Axis {
    /// The title, with its unit.
    pub label: String,
    /// The ticks, in the plotted coordinate.
    pub ticks: Vec<f64>,
    log: bool,
    factor: f64,
    /// The decimals every tick is written with.
    decimals: usize,
}

impl Axis {
    /// The axis titled `label` (SI unit) over `range` of the plotted coordinate.
    pub fn of(label: &str, range: &Range<f64>, log: bool) -> Self {
        let value = |v: f64| if log { 10f64.powf(v) } else { v };
        let largest = value(range.start).abs().max(value(range.end).abs());
        let (label, factor) = ticks::engineering(label, largest);
        let (lo, hi) = (range.start.min(range.end), range.start.max(range.end));
        let ticks: Vec<f64> = if log {
            ticks::log(lo + factor.log10(), hi + factor.log10())
                .into_iter()
                .map(|v| v.log10() - factor.log10())
                .collect()
        } else {
            ticks::linear(lo * factor, hi * factor, 6)
                .into_iter()
                .map(|v| v / factor)
                .collect()
        };
        let shown: Vec<f64> = (ticks.iter())
            .map(|&v| if log { 10f64.powf(v) } else { v } * factor)
            .collect();
        Self {
            label,
            ticks,
            log,
            factor,
            decimals: ticks::decimals(&shown),
        }
    }

    /// The text of the tick at `v` of the plotted coordinate, in the axis's unit.
    pub fn text(&self, v: f64) -> String {
        let si = if self.log { 10f64.powf(v) } else { v };
        if self.log {
            // A log axis's ticks span decades: each written as short as it is.
            ticks::text(si * self.factor)
        } else {
            ticks::text_with(si * self.factor, self.decimals)
        }
    }
}

/// The plot's content as an `<image>` element at the plot's pixels.
fn plot_image(chart: &Raster, xs: Range<i32>, ys: Range<i32>) -> Result<String, String> {
    let (w, h) = (
        (xs.end - xs.start).max(1) as u32,
        (ys.end - ys.start).max(1) as u32,
    );
    let mut pixels = vec![255_u8; (w * h * 3) as usize];
    {
        let area = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
        let mut canvas = ChartBuilder::on(&area)
            .build_cartesian_2d(chart.x.clone(), chart.y.clone())
            .map_err(|x| x.to_string())?;
        (chart.draw)(&mut canvas)?;
        area.present().map_err(|x| x.to_string())?;
    }
    let mut png_bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut png_bytes, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        // A balanced deflate: a fraction of a strong one's time for files a little larger.
        encoder.set_compression(png::Compression::Balanced);
        let mut writer = encoder.write_header().map_err(|x| x.to_string())?;
        writer
            .write_image_data(&pixels)
            .map_err(|x| x.to_string())?;
    }
    let data = base64::engine::general_purpose::STANDARD.encode(&png_bytes);
    Ok(format!(
        "<image x=\"{}\" y=\"{}\" width=\"{w}\" height=\"{h}\" preserveAspectRatio=\"none\" \
         style=\"image-rendering:pixelated\" href=\"data:image/png;base64,{data}\"/>\n",
        xs.start, ys.start
    ))
}

/// The colour bar, its values and unit, and the legend under it.
fn colour_bar(side: &DrawingArea<SVGBackend, Shift>, chart: &Raster) -> Result<(), String> {
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let (bar, legend) = side.split_vertically(HEIGHT * 3 / 5);
    let axis = Axis::of(&chart.colour_label, &chart.colour, false);
    let mut scale = ChartBuilder::on(&bar)
        .margin_top(46)
        .margin_bottom(10)
        .margin_left(8)
        .margin_right(8)
        .y_label_area_size(0)
        .right_y_label_area_size(86)
        .build_cartesian_2d(0.0..1.0, chart.colour.clone())
        .map_err(|x| e(&x))?
        .set_secondary_coord(
            0.0..1.0,
            ticks::Ticked::new(chart.colour.clone(), axis.ticks.clone()),
        );
    scale
        .configure_secondary_axes()
        .y_desc(&axis.label)
        .y_label_formatter(&|v| axis.text(*v))
        .draw()
        .map_err(|x| e(&x))?;
    let (lo, hi) = (chart.colour.start, chart.colour.end);
    let steps = 64;
    scale
        .draw_series((0..steps).map(|i| {
            let (a, b) = (i as f64 / steps as f64, (i + 1) as f64 / steps as f64);
            let (va, vb) = (lo + (hi - lo) * a, lo + (hi - lo) * b);
            // Each band reaches half into the next: abutting bands leave seams where a
            // renderer antialiases their shared edge.
            let top = if i + 1 < steps {
                vb + 0.5 * (vb - va)
            } else {
                vb
            };
            Rectangle::new(
                [(0.0, va), (1.0, top)],
                viridis(0.5 * (va + vb), lo, hi).filled(),
            )
        }))
        .map_err(|x| e(&x))?;
    for (i, key) in chart.legend.iter().enumerate() {
        let y = 14 + 24 * i as i32;
        let (colour, text, line) = match key {
            Key::Fill(c, t) => (c, t, false),
            Key::Line(c, t) => (c, t, true),
        };
        let swatch = if line {
            legend.draw(&PathElement::new(
                vec![(10, y + 7), (30, y + 7)],
                colour.stroke_width(3),
            ))
        } else {
            legend.draw(&Rectangle::new([(10, y), (30, y + 14)], colour.filled()))
        };
        swatch.map_err(|x| e(&x))?;
        legend
            .draw(&Text::new(text.clone(), (38, y), ("sans-serif", 13)))
            .map_err(|x| e(&x))?;
    }
    Ok(())
}
