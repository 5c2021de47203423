//! Axis units and ticks as a loads report prints them: SI data shown in engineering units (kN,
//! MPa, mm) chosen per axis from the data's magnitude, ticks at round values (steps of 1, 2,
//! 2.5 or 5 times a power of ten; on a log axis at 1, 2 and 5 times the powers of ten), and tick
//! text with no float noise and no exponent.

use std::ops::Range;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;

/// A linear coordinate whose ticks are the given values (the range's own would be chosen by
/// plotters, which puts a log axis's at 10^5.4).
pub struct Ticked {
    inner: RangedCoordf64,
    ticks: Vec<f64>,
}

impl Ticked {
    /// `range` with its ticks at `ticks`.
    pub fn new(range: Range<f64>, ticks: Vec<f64>) -> Self {
        Self {
            inner: range.into(),
            ticks,
        }
    }
}

impl Ranged for Ticked {
    type ValueType = f64;
    // Every chart gives its own label formatter; this only satisfies the mesh's bounds.
    type FormatOption = DefaultFormatting;

    fn range(&self) -> Range<f64> {
        self.inner.range()
    }

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }
}

/// An axis title's unit (`force [N]`, or `key [N/m], log scale`) in engineering form for data
/// up to `largest` in it: the new title and the factor from SI.
pub fn engineering(label: &str, largest: f64) -> (String, f64) {
    let (head, tail) = match label.rsplit_once("], ") {
        Some((head, tail)) => (format!("{head}]"), format!(", {tail}")),
        None => (label.to_string(), String::new()),
    };
    let Some((name, unit)) = head.strip_suffix(']').and_then(|l| l.rsplit_once('[')) else {
        return (label.to_string(), 1.0);
    };
    let big = |base: &str| -> (String, f64) {
        if largest >= 1e6 {
            (format!("M{base}"), 1e-6)
        } else if largest >= 1e3 {
            (format!("k{base}"), 1e-3)
        } else {
            (base.to_string(), 1.0)
        }
    };
    let (unit, factor) = match unit {
        "N" | "Pa" | "N/m" | "J" | "W" | "N s/m" | "N·s/m" => big(unit),
        "m" if largest < 1.0 && largest > 0.0 => ("mm".to_string(), 1e3),
        other => (other.to_string(), 1.0),
    };
    (format!("{name}[{unit}]{tail}"), factor)
}

/// Round tick values over `lo..=hi`: about `count` of them, at a step of 1, 2, 2.5 or 5 times a
/// power of ten.
pub fn linear(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Vec::new();
    }
    let raw = (hi - lo) / count.max(1) as f64;
    let power = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .map(|m| m * power)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * power);
    // A tick within round-off of an end (10^log10(2.5e6) is 2499999.9999999995) is kept.
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last)
        .map(|k| {
            let v = k as f64 * step;
            // No "-0" and no float noise at a tick that is zero.
            if k == 0 { 0.0 } else { v }
        })
        .collect()
}

/// Ticks of a log axis over the exponents `lo..=hi` (base 10), as values: the powers of ten,
/// with 2 and 5 times them where the axis spans less than three decades, and 1.5, 3, 4, 6 and
/// 8 times them too where it spans less than one; round linear ticks where even those are
/// fewer than three.
pub fn log(lo: f64, hi: f64) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Vec::new();
    }
    let mantissas: &[f64] = if hi - lo < 1.0 {
        &[1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0]
    } else if hi - lo < 3.0 {
        &[1.0, 2.0, 5.0]
    } else {
        &[1.0]
    };
    let inside = |v: f64| {
        let e = v.log10();
        e >= lo - 1e-9 && e <= hi + 1e-9
    };
    let mut ticks: Vec<f64> = (lo.floor() as i32..=hi.ceil() as i32)
        .flat_map(|k| mantissas.iter().map(move |m| m * 10f64.powi(k)))
        .filter(|v| inside(*v))
        .collect();
    if ticks.len() < 3 {
        ticks = linear(10f64.powf(lo), 10f64.powf(hi), 5)
            .into_iter()
            .filter(|v| *v > 0.0)
            .collect();
    }
    ticks
}

/// A tick's text: the value to at most four significant digits, no float noise, no exponent
/// between 1e-4 and 1e7 (the engineering units keep a report's values there).
pub fn text(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v.is_finite() {
            "0".into()
        } else {
            format!("{v}")
        };
    }
    if v.abs() >= 1e7 || v.abs() < 1e-4 {
        return tidy(v);
    }
    let decimals = (3 - v.abs().log10().floor() as i32).clamp(0, 8) as usize;
    let text = format!("{v:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// A tick's text: a few significant digits, no float noise ("10204.08", not
/// "10204.081632653062"), exponent form outside 1e-3..1e5.
pub fn tidy(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v.is_finite() {
            "0".into()
        } else {
            format!("{v}")
        };
    }
    if v.abs() >= 1e5 || v.abs() < 1e-3 {
        let text = format!("{v:.3e}");
        let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        return format!("{mantissa}e{exponent}");
    }
    let decimals = (5 - v.abs().log10().floor() as i32).clamp(0, 8) as usize;
    let text = format!("{v:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// The decimals that show every one of `ticks` exactly (at most 8): one axis's ticks are all
/// written with these, so that they line up ("0.88, 0.90, 0.92", not "0.9").
pub fn decimals(ticks: &[f64]) -> usize {
    (ticks.iter())
        .map(|&v| {
            (0..=8)
                .find(|&d| {
                    let p = 10f64.powi(d as i32);
                    ((v * p).round() / p - v).abs() <= 1e-9 * v.abs().max(1e-12)
                })
                .unwrap_or(8)
        })
        .max()
        .unwrap_or(0)
}

/// A tick's text with `decimals` decimals, [`text`]'s form outside 1e-4..1e7.
pub fn text_with(v: f64, decimals: usize) -> String {
    // A value the decimals round to zero is a zero's round-off (plotters' -2.2e-16).
    let shown = v.abs() >= 0.5 * 10f64.powi(-(decimals as i32));
    if v.abs() >= 1e7 || (shown && v.abs() < 1e-4) {
        return text(v);
    }
    let text = format!("{v:.decimals$}");
    // No "-0.00".
    if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        text.trim_start_matches('-').to_string()
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_short() {
        assert_eq!(tidy(10204.081632653062), "10204.1");
        assert_eq!(tidy(0.30000000000000004), "0.3");
        assert_eq!(tidy(250000.0), "2.5e5");
        assert_eq!(tidy(-2.5), "-2.5");
        assert_eq!(tidy(0.0), "0");
        assert_eq!(tidy(1e-4), "1e-4");
    }

    #[test]
    fn units_follow_the_magnitude() {
        assert_eq!(engineering("force [N]", 1.5e5), ("force [kN]".into(), 1e-3));
        assert_eq!(engineering("force [N]", 500.0), ("force [N]".into(), 1.0));
        assert_eq!(
            engineering("tyre.stiffness [N/m], log scale", 2.5e6),
            ("tyre.stiffness [MN/m], log scale".into(), 1e-6)
        );
        assert_eq!(engineering("stroke [m]", 0.3), ("stroke [mm]".into(), 1e3));
        assert_eq!(engineering("time [s]", 1.0), ("time [s]".into(), 1.0));
        assert_eq!(engineering("efficiency", 1.0), ("efficiency".into(), 1.0));
    }

    #[test]
    fn linear_ticks_are_round() {
        assert_eq!(
            linear(0.0, 1.0, 5),
            vec![0.0, 0.2, 0.4, 0.6000000000000001, 0.8, 1.0]
        );
        assert_eq!(linear(-3.0, 47.0, 5), vec![0.0, 10.0, 20.0, 30.0, 40.0]);
        assert_eq!(linear(0.8, 3.6, 6), vec![1.0, 1.5, 2.0, 2.5, 3.0, 3.5]);
        assert!(linear(1.0, 1.0, 5).is_empty());
    }

    #[test]
    fn log_ticks_are_one_two_five() {
        // 3e5..3e6: 5e5, 1e6, 2e6.
        let t = log(3e5f64.log10(), 3e6f64.log10());
        assert_eq!(t, vec![5e5, 1e6, 2e6]);
        // 0.6e6..2.5e6, less than a decade.
        let t = log(6e5f64.log10(), 2.5e6f64.log10());
        assert_eq!(t, vec![6e5, 8e5, 1e6, 1.5e6, 2e6]);
        // 1.1..1.3: round linear ticks.
        let t = log(1.1f64.log10(), 1.3f64.log10());
        assert_eq!(t.len(), 5, "{t:?}");
        let t = log(0.0, 4.0);
        assert_eq!(t, vec![1.0, 10.0, 100.0, 1000.0, 10000.0]);
    }

    #[test]
    fn an_axis_writes_its_ticks_alike() {
        let t = [0.88, 0.9, 0.92];
        let d = decimals(&t);
        assert_eq!(d, 2);
        let texts: Vec<String> = t.iter().map(|v| text_with(*v, d)).collect();
        assert_eq!(texts, ["0.88", "0.90", "0.92"]);
        assert_eq!(decimals(&[0.0, 20.0, 40.0]), 0);
        assert_eq!(text_with(-0.0, 1), "0.0");
        assert_eq!(text_with(-2.2e-16, 2), "0.00");
    }

    #[test]
    fn tick_text_is_short() {
        assert_eq!(text(0.6000000000000001), "0.6");
        assert_eq!(text(150.0), "150");
        assert_eq!(text(2.5), "2.5");
        assert_eq!(text(-0.125), "-0.125");
        assert_eq!(text(1234.5678), "1235");
    }
}
