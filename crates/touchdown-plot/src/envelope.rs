//! Curves denser than the pixels they are drawn on. A law that chatters (a skyhook sampled at
//! 1 kHz) swings a force up and down many times within one pixel column, and its polyline
//! paints a solid block that hides the curves beneath. Such a curve is drawn as its envelope,
//! the band between its least and greatest value in each column; markers of events that repeat
//! within a few pixels are drawn once.

/// The columns the plot is divided into for the envelope: about 6 px each of its 850 (a
/// history thinned for plotting keeps about one point per pixel, so a swing within one pixel
/// shows as one within a few).
pub const COLUMNS: usize = 140;

/// A column whose curve turns back at least this often oscillates within it.
const TURNS: usize = 3;

/// A curve oscillates faster than the eye can follow where at least this many columns do.
const OSCILLATING_COLUMNS: usize = 6;

/// The column of `x` over `x0..x1`.
fn column(x: f64, (x0, x1): (f64, f64)) -> usize {
    let u = (x - x0) / (x1 - x0);
    ((u * COLUMNS as f64) as usize).min(COLUMNS - 1)
}

/// Whether `points` (in x order) turn back [`TURNS`] times within a column in at least
/// [`OSCILLATING_COLUMNS`] columns.
pub fn oscillates(points: &[(f64, f64)], span: (f64, f64)) -> bool {
    let mut turns = vec![0_usize; COLUMNS];
    let mut last_rise: Option<bool> = None;
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        if !(a.0.is_finite() && a.1.is_finite() && b.0.is_finite() && b.1.is_finite()) {
            continue;
        }
        let rise = match b.1.partial_cmp(&a.1) {
            Some(std::cmp::Ordering::Greater) => true,
            Some(std::cmp::Ordering::Less) => false,
            _ => continue,
        };
        if last_rise.is_some_and(|r| r != rise) {
            turns[column(a.0, span)] += 1;
        }
        last_rise = Some(rise);
    }
    turns.iter().filter(|&&t| t >= TURNS).count() >= OSCILLATING_COLUMNS
}

/// The envelope of `points`: per column that holds any, `(x, least, greatest)` at the
/// column's centre, in x order; the curve's first and last points keep their own x.
pub fn envelope(points: &[(f64, f64)], span: (f64, f64)) -> Vec<(f64, f64, f64)> {
    let mut bands: Vec<Option<(f64, f64)>> = vec![None; COLUMNS];
    for &(x, y) in points {
        if !(x.is_finite() && y.is_finite()) {
            continue;
        }
        let band = &mut bands[column(x, span)];
        *band = Some(band.map_or((y, y), |(lo, hi)| (lo.min(y), hi.max(y))));
    }
    let width = (span.1 - span.0) / COLUMNS as f64;
    bands
        .iter()
        .enumerate()
        .filter_map(|(i, band)| band.map(|(lo, hi)| (span.0 + (i as f64 + 0.5) * width, lo, hi)))
        .collect()
}

/// `markers` with each code drawn at most once within `columns` columns of the last one
/// drawn; a summary's peak (`^`) is always drawn.
pub fn sparse_markers(
    markers: &[(f64, f64, &'static str)],
    span: (f64, f64),
    columns: f64,
) -> Vec<(f64, f64, &'static str)> {
    let gap = columns * (span.1 - span.0) / COLUMNS as f64;
    let mut last: Vec<(&str, f64)> = Vec::new();
    let mut kept = Vec::new();
    for &(x, y, code) in markers {
        let near = last
            .iter()
            .any(|&(c, at)| c == code && (x - at).abs() < gap);
        if code == "^" || !near {
            last.retain(|&(c, _)| c != code);
            last.push((code, x));
            kept.push((x, y, code));
        }
    }
    kept
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chatter_is_an_oscillation_and_a_smooth_curve_is_not() {
        let span = (0.0, 1.0);
        let smooth: Vec<(f64, f64)> = (0..10_000)
            .map(|i| {
                let t = i as f64 / 10_000.0;
                (t, (6.0 * t).sin())
            })
            .collect();
        assert!(!oscillates(&smooth, span));
        // A 1 kHz square-ish chatter after t = 0.5: 10 samples per millisecond.
        let chatter: Vec<(f64, f64)> = (0..10_000)
            .map(|i| {
                let t = i as f64 / 10_000.0;
                let y = if t > 0.5 && (i / 5) % 2 == 0 {
                    1.0
                } else {
                    0.0
                };
                (t, y + 0.1 * t)
            })
            .collect();
        assert!(oscillates(&chatter, span));
        let band = envelope(&chatter, span);
        let late = band.iter().find(|b| b.0 > 0.8).unwrap();
        assert!(late.1 < 0.1 && late.2 > 1.0, "{late:?}");
    }

    #[test]
    fn repeated_markers_are_drawn_once_per_few_pixels() {
        let span = (0.0, 1.0);
        let markers: Vec<(f64, f64, &str)> = (0..1000)
            .map(|i| (i as f64 / 1000.0, 0.0, if i % 2 == 0 { "S" } else { "P" }))
            .collect();
        let kept = sparse_markers(&markers, span, 1.0);
        assert!(kept.len() < 400 && kept.len() > 100, "{}", kept.len());
        assert!(kept.iter().any(|m| m.2 == "S") && kept.iter().any(|m| m.2 == "P"));
    }
}
