//! The legend beside a line chart: a line sample and the label of each curve, a note where a
//! curve is drawn as its envelope, then the codes of the events marked.

use plotters::prelude::*;

use super::{Chart, EVENT_CODES, LEGEND_CHARS, SCALE, colour, px};

/// The legend, beside the plot: a line sample and the label of each curve, then the event codes.
pub(super) fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    chart: &Chart,
    enveloped: &[bool],
) -> Result<(), String> {
    let font = ("sans-serif", px(12)).into_font();
    let mut y = px(52);
    let line_height = px(18);
    // One entry per distinct curve: a quantity drawn in pieces is named once.
    let mut shown: Vec<(&str, usize, usize)> = Vec::new();
    for (curve, &band) in chart.curves.iter().zip(enveloped) {
        let entry = (curve.label.as_str(), curve.run, curve.style);
        if curve.label.is_empty() || shown.contains(&entry) {
            continue;
        }
        shown.push(entry);
        let style = colour(curve.run).stroke_width((2 * SCALE) as u32);
        let (x0, x1) = (px(4), px(34));
        let sample = vec![(x0, y), (x1, y)];
        match curve.style % 4 {
            0 => area.draw(&PathElement::new(sample, style)),
            n => {
                let (dash, gap) = match n {
                    1 => (px(9), px(5)),
                    2 => (px(2), px(4)),
                    _ => (px(16), px(5)),
                };
                let mut x = x0;
                while x < x1 {
                    let end = (x + dash).min(x1);
                    area.draw(&PathElement::new(vec![(x, y), (end, y)], style))
                        .map_err(|e| e.to_string())?;
                    x = end + gap;
                }
                Ok(())
            }
        }
        .map_err(|e| e.to_string())?;
        let label = if band {
            format!("{} (envelope)", curve.label)
        } else {
            curve.label.clone()
        };
        for (k, line) in wrapped(&label).into_iter().enumerate() {
            if k > 0 {
                y += line_height;
            }
            area.draw(&Text::new(line, (px(42), y - px(7)), font.clone()))
                .map_err(|e| e.to_string())?;
        }
        y += line_height;
    }
    if enveloped.contains(&true) {
        for line in
            wrapped("envelope: the band a curve fills where it swings faster than a few pixels")
        {
            area.draw(&Text::new(line, (px(4), y - px(7)), font.clone()))
                .map_err(|e| e.to_string())?;
            y += line_height;
        }
    }
    // The codes of the events the curves mark, and no other.
    let drawn: Vec<&str> = chart
        .curves
        .iter()
        .flat_map(|c| c.markers.iter().map(|m| m.2))
        .collect();
    let codes: Vec<(&str, &str)> = EVENT_CODES
        .into_iter()
        .filter(|(code, _)| drawn.contains(code))
        .collect();
    if chart.events && !codes.is_empty() {
        y += line_height / 2;
        area.draw(&Text::new(
            "events:".to_string(),
            (px(4), y - px(7)),
            font.clone(),
        ))
        .map_err(|e| e.to_string())?;
        for (code, meaning) in codes {
            y += line_height;
            area.draw(&Text::new(
                format!("{code}  {meaning}"),
                (px(14), y - px(7)),
                font.clone(),
            ))
            .map_err(|e| e.to_string())?;
        }
    }
    Ok(())
}

/// A legend's label in lines of at most [`LEGEND_CHARS`] characters, broken at spaces.
fn wrapped(label: &str) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in label.split(' ') {
        let last = lines.last_mut().map_or(0, |l| l.chars().count());
        if last > 0 && last + 1 + word.chars().count() > LEGEND_CHARS {
            lines.push(String::new());
        }
        if let Some(line) = lines.last_mut() {
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(word);
        }
    }
    lines
}
