//! A two-axis grid's heat maps: one cell per landing, or binned above the exact limit, with the
//! edge of where the strut bottoms.

use plotters::prelude::*;

use super::*;
use crate::raster::{Key, UNDEFINED, viridis};

impl Study<'_> {
    /// A two-axis grid: a cell per landing, coloured by the metric, the edges between bottomed
    /// and not-bottomed cells drawn black.
    pub(super) fn heat_map(&self, m: usize, rows: &[Row]) -> Result<String, String> {
        // The grid's values on each axis, gathered with the extents.
        let [xs, ys] = self.grid_values;
        let (nx, ny) = (xs.len(), ys.len());
        let mut grid = vec![(f64::NAN, false); nx * ny];
        for r in rows {
            let (x, y) = (self.views[0].at(r.axes[0]), self.views[1].at(r.axes[1]));
            // The values came from the same text: equal to the bit.
            let find = |d: &[f64], v: f64| d.binary_search_by(|p| p.total_cmp(&v)).ok();
            if let (Some(a), Some(b)) = (find(xs, x), find(ys, y)) {
                grid[a * ny + b] = (r.metrics[m], r.bottomed);
            }
        }
        let failed = grid.iter().filter(|c| !c.0.is_finite()).count() as u64;
        self.cells(m, &edges(xs), &edges(ys), &grid, failed, None)
    }

    /// A two-axis grid of more landings than are drawn one by one: the mean of each bin, the
    /// bins where most landings bottom outlined. A bin is a block of whole grid cells (`k`
    /// consecutive values of each axis), so every bin holds the same landings and none is
    /// empty: equal bins over the range would hold two grid columns or three in turn, or
    /// none where the grid is coarser than the bins, and draw stripes.
    pub(super) fn binned_heat_map(&self, m: usize) -> Result<Result<String, String>, String> {
        let distinct = self.grid_values;
        let blocks = [
            Blocks::of(&distinct[0], BINS.0),
            Blocks::of(&distinct[1], BINS.1),
        ];
        let (bx, by) = (blocks[0].count, blocks[1].count);
        let mut sums = vec![(0.0, 0_u32, 0_u32, 0_u32); bx * by];
        for_each_row(self.results, self.columns, |r| {
            let (x, y) = (self.views[0].at(r.axes[0]), self.views[1].at(r.axes[1]));
            let (Some(a), Some(b)) = (blocks[0].of_value(x), blocks[1].of_value(y)) else {
                return;
            };
            let cell = &mut sums[a * by + b];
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
        let note = format!("binned: {} landings in {bx} × {by} bins", self.count);
        Ok(self.cells(
            m,
            &blocks[0].edges,
            &blocks[1].edges,
            &grid,
            failed,
            Some(note),
        ))
    }

    /// Draw cells between `x_edges` and `y_edges` (`grid[a * ny + b]`: value and bottomed).
    pub(super) fn cells(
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
            Some(n) => format!("{} ({n})", self.name(m)),
            None => self.name(m).to_string(),
        };
        let (x, y) = (x_edges[0]..x_edges[nx], y_edges[0]..y_edges[ny]);
        let colour = (lo..hi, self.label(m).to_string());
        self.render(title, (0, x), (Some(1), m, y), colour, legend, &draw)
    }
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

/// An axis's grid values grouped into blocks of `k` consecutive ones (the last may hold
/// fewer), at most `most` blocks.
struct Blocks<'v> {
    values: &'v [f64],
    k: usize,
    count: usize,
    /// The blocks' edges: the grid cells' edges at every `k`-th value.
    edges: Vec<f64>,
}

impl<'v> Blocks<'v> {
    fn of(values: &'v [f64], most: usize) -> Self {
        let n = values.len().max(1);
        let k = n.div_ceil(most.max(1));
        let count = n.div_ceil(k);
        let cells = edges(values);
        let edges = (0..=count).map(|j| cells[(j * k).min(n)]).collect();
        Self {
            values,
            k,
            count,
            edges,
        }
    }

    /// The block of a grid value (exactly one of `values`: they came from the same text).
    fn of_value(&self, v: f64) -> Option<usize> {
        let i = self.values.binary_search_by(|p| p.total_cmp(&v)).ok()?;
        Some(i / self.k)
    }
}
