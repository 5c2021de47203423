//! SVG plots of one or several runs, rendered to strings.

use plotters::prelude::*;
use touchdown::Simulation;
use touchdown::dynamics::Sample;

/// One curve: a label and its points.
pub struct Curve {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
];

/// A line chart of `curves` with axis labels, as an SVG document.
pub fn chart(
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve],
) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 540)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for (x, y) in curves.iter().flat_map(|c| c.points.iter()) {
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
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(72)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|e| e.to_string())?;
        for (i, curve) in curves.iter().enumerate() {
            let color = PALETTE[i % PALETTE.len()];
            chart
                .draw_series(LineSeries::new(
                    curve.points.iter().copied(),
                    color.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?
                .label(curve.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                });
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

/// An axis tick label: a few significant digits, and no "-0".
fn tick(v: f64) -> String {
    let v = if v.abs() < 1e-12 { 0.0 } else { v };
    let magnitude = v.abs();
    if magnitude >= 1000.0 || magnitude == 0.0 {
        format!("{v:.0}")
    } else if magnitude >= 10.0 {
        format!("{v:.1}")
    } else if magnitude >= 0.1 {
        format!("{v:.2}")
    } else {
        format!("{v:.3}")
    }
}

/// A curve of `y` against `x` over a run's history.
pub fn series(
    run: &Simulation,
    label: &str,
    x: impl Fn(&touchdown::dynamics::Sample) -> f64,
    y: impl Fn(&touchdown::dynamics::Sample) -> f64,
) -> Curve {
    Curve {
        label: label.to_string(),
        points: run.samples.iter().map(|s| (x(s), y(s))).collect(),
    }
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
            keep[offset + i] |= s.row != touchdown::dynamics::Row::Sample;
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
