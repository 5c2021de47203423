//! Scatters of a metric against an axis: a dot per landing, coloured by another axis, or
//! binned above the exact limit.

use plotters::prelude::*;

use super::*;
use crate::raster::{Key, UNDEFINED, viridis};

impl Study<'_> {
    /// The metric against axis `a`, each landing a dot coloured by the next axis, ringed black
    /// where the strut bottoms.
    pub(super) fn scatter(&self, m: usize, a: usize, rows: &[Row]) -> Result<String, String> {
        let dye = self.colouring(a);
        let bar = self.dye_range(&dye);
        let colour = bar.as_ref().map_or(0.0..1.0, |b| b.0.clone());
        let failed = rows.iter().filter(|r| !r.metrics[m].is_finite()).count() as u64;
        let blue = RGBColor(31, 119, 180);
        // Dots shrink and thin out as the landings grow, so that a crowd shows its density:
        // 3 px and opaque up to 500 landings, 2 px and half opaque from 2000.
        let n = rows.len().max(1) as f64;
        let radius = (3.0 * (500.0 / n).sqrt()).clamp(1.5, 3.0).round() as i32;
        let opacity = (500.0 / n).sqrt().clamp(0.5, 1.0);
        let draw =
            |canvas: &mut crate::raster::Canvas| -> Result<(), String> {
                let dots = rows.iter().filter(|r| r.metrics[m].is_finite()).map(|r| {
                    let fill = match self.dye(&dye, r) {
                        Some(v) => viridis(v, colour.start, colour.end),
                        None => blue,
                    };
                    (self.views[a].at(r.axes[a]), r.metrics[m], fill, r.bottomed)
                });
                let dots: Vec<_> = dots.collect();
                canvas
                    .draw_series(dots.iter().map(|&(x, y, fill, _)| {
                        Circle::new((x, y), radius, fill.mix(opacity).filled())
                    }))
                    .map_err(|e| e.to_string())?;
                canvas
                    .draw_series(dots.iter().filter(|d| d.3).map(|&(x, y, _, _)| {
                        Circle::new((x, y), radius + 1, BLACK.stroke_width(1))
                    }))
                    .map_err(|e| e.to_string())?;
                Ok(())
            };
        let legend = vec![
            Key::Fill(UNDEFINED, format!("failed, not drawn ({failed})")),
            Key::Line(BLACK, "black ring: the strut bottoms".to_string()),
        ];
        let colour_label = bar.map_or_else(|| "-".to_string(), |b| b.1);
        let title = format!("{} against {}", self.name(m), self.keys[a]);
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
    pub(super) fn binned_scatter(
        &self,
        m: usize,
        a: usize,
    ) -> Result<Result<String, String>, String> {
        let (bx, by) = BINS;
        let dye = self.colouring(a);
        let bar = self.dye_range(&dye);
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
            cell.0 += self.dye(&dye, &r).unwrap_or(1.0);
            cell.1 += 1;
        })?;
        let coloured = bar.is_some();
        let value = |&(sum, n): &(f64, u32)| match (n, coloured) {
            (0, _) => f64::NAN,
            (_, true) => sum / f64::from(n),
            (_, false) => f64::from(n),
        };
        let mut range = Extent::EMPTY;
        for v in sums.iter().map(value) {
            range.add(v);
        }
        let colour = match &bar {
            Some(b) => b.0.clone(),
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
        let colour_label = match bar {
            Some(b) => format!("mean {}", b.1),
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
}
