//! A piecewise-linear table `y(x)`: linear between its points, held or extended beyond its
//! ends, with the segments between its kinks, so that an integrator can locate a crossing of
//! a kink as a switch (the function is smooth between kinks).

use crate::{ParamError, check_finite};

/// How a table continues beyond its last point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Beyond {
    /// The last value, held (and the first, before the first point).
    Held,
    /// The first and last segments' lines, extended.
    Extended,
}

/// A piecewise-linear function of `x` through points with strictly increasing `x`.
#[derive(Debug, Clone, PartialEq)]
pub struct PiecewiseLinear {
    xs: Vec<f64>,
    ys: Vec<f64>,
    beyond: Beyond,
}

impl PiecewiseLinear {
    /// The table through `(xs[i], ys[i])`, at least two points, `xs` strictly increasing,
    /// all finite; `name` names it in errors.
    pub fn new(
        name: &'static str,
        xs: Vec<f64>,
        ys: Vec<f64>,
        beyond: Beyond,
    ) -> Result<Self, ParamError> {
        if xs.len() < 2 || xs.len() != ys.len() {
            return Err(ParamError::BadTable {
                name,
                index: xs.len().min(ys.len()),
                problem: "a table needs two or more points, as many values as abscissae",
            });
        }
        for (i, (&x, &y)) in xs.iter().zip(&ys).enumerate() {
            check_finite(name, x)?;
            check_finite(name, y)?;
            if i > 0 && x <= xs[i - 1] {
                return Err(ParamError::BadTable {
                    name,
                    index: i,
                    problem: "abscissae must increase",
                });
            }
        }
        Ok(Self { xs, ys, beyond })
    }

    /// The abscissae.
    pub fn xs(&self) -> &[f64] {
        &self.xs
    }

    /// The values.
    pub fn ys(&self) -> &[f64] {
        &self.ys
    }

    /// The segment `x` lies on. Segment `k` runs from `xs[k - 1]` to `xs[k]`; segment 0 lies
    /// below the table and segment `n` above it (`n` points). For [`Beyond::Extended`] the
    /// outer segments share the line of their neighbours and are merged with them.
    pub fn segment(&self, x: f64) -> usize {
        let n = self.xs.len();
        let k = self.xs.iter().take_while(|&&b| b <= x).count();
        match self.beyond {
            Beyond::Held => k,
            Beyond::Extended => k.clamp(1, n - 1),
        }
    }

    /// The segment a motion at `x` with rate `rate` is in or about to enter: at a kink (to
    /// `1e-9` of the table's span) the one on the side it moves to.
    pub fn segment_entered(&self, x: f64, rate: f64) -> usize {
        let span = self.xs[self.xs.len() - 1] - self.xs[0];
        self.segment(x + 1e-9 * span * rate.signum())
    }

    /// The value at `x`.
    pub fn value(&self, x: f64) -> f64 {
        let n = self.xs.len();
        match self.segment(x) {
            0 => self.ys[0],
            k if k == n => self.ys[n - 1],
            k => self.ys[k - 1] + self.slope(k) * (x - self.xs[k - 1]),
        }
    }

    /// The slope of the line of segment `k` between two points (`1..n-1`).
    pub fn slope(&self, k: usize) -> f64 {
        (self.ys[k] - self.ys[k - 1]) / (self.xs[k] - self.xs[k - 1])
    }

    /// Whether the point `i` is a kink: every point of a held table, the interior ones of an
    /// extended table.
    fn is_kink(&self, i: usize) -> bool {
        match self.beyond {
            Beyond::Held => true,
            Beyond::Extended => i >= 1 && i + 2 <= self.xs.len(),
        }
    }

    /// Whether the table has a kink at all.
    pub fn has_kinks(&self) -> bool {
        (0..self.xs.len()).any(|i| self.is_kink(i))
    }

    /// How far `x` is inside segment `k` from its kinks [same unit as x]: positive inside,
    /// negative outside, infinite where the segment ends in no kink.
    pub fn kink_margin(&self, k: usize, x: f64) -> f64 {
        let below = match k.checked_sub(1) {
            Some(i) if self.is_kink(i) => x - self.xs[i],
            _ => f64::INFINITY,
        };
        let above = if k < self.xs.len() && self.is_kink(k) {
            self.xs[k] - x
        } else {
            f64::INFINITY
        };
        below.min(above)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(beyond: Beyond) -> PiecewiseLinear {
        PiecewiseLinear::new("t", vec![0.0, 1.0, 3.0], vec![0.0, 2.0, 3.0], beyond).unwrap()
    }

    #[test]
    fn values_follow_the_segments_and_the_ends() {
        let t = table(Beyond::Extended);
        assert_eq!((t.value(0.5)).to_bits(), (1.0_f64).to_bits());
        assert_eq!((t.value(2.0)).to_bits(), (2.5_f64).to_bits());
        assert_eq!((t.value(5.0)).to_bits(), (4.0_f64).to_bits()); // last slope 0.5, extended
        assert_eq!((t.value(-1.0)).to_bits(), (-2.0_f64).to_bits()); // first slope 2, extended
        let h = table(Beyond::Held);
        assert_eq!((h.value(5.0)).to_bits(), (3.0_f64).to_bits());
        assert_eq!((h.value(-1.0)).to_bits(), (0.0_f64).to_bits());
    }

    #[test]
    fn the_margin_changes_sign_at_a_kink_of_the_segment_held() {
        let t = table(Beyond::Extended);
        // Extended: segments 1 and 2, one kink at x = 1.
        assert_eq!(t.segment(-3.0), 1);
        assert_eq!(t.segment(0.5), 1);
        assert_eq!(t.segment(1.0), 2);
        assert_eq!(t.segment(7.0), 2);
        assert_eq!((t.kink_margin(1, 0.25)).to_bits(), (0.75_f64).to_bits());
        assert_eq!((t.kink_margin(1, -5.0)).to_bits(), (6.0_f64).to_bits());
        assert_eq!((t.kink_margin(1, 1.5)).to_bits(), (-0.5_f64).to_bits());
        assert_eq!((t.kink_margin(2, 2.0)).to_bits(), (1.0_f64).to_bits());
        assert_eq!((t.kink_margin(2, 0.5)).to_bits(), (-0.5_f64).to_bits());
        // Entering at the kink, the motion's side decides.
        assert_eq!(t.segment_entered(1.0, 1.0), 2);
        assert_eq!(t.segment_entered(1.0, -1.0), 1);
        // Held: the ends are kinks too, and the regions beyond are segments of their own.
        let h = table(Beyond::Held);
        assert_eq!(h.segment(-1.0), 0);
        assert_eq!(h.segment(5.0), 3);
        assert_eq!((h.kink_margin(0, -1.0)).to_bits(), (1.0_f64).to_bits());
        assert_eq!((h.kink_margin(3, 5.0)).to_bits(), (2.0_f64).to_bits());
        assert_eq!((h.kink_margin(3, 2.5)).to_bits(), (-0.5_f64).to_bits());
    }

    #[test]
    fn a_table_is_continuous_at_its_kinks() {
        for beyond in [Beyond::Held, Beyond::Extended] {
            let t = table(beyond);
            for &x in t.xs() {
                let (below, above) = (t.value(x - 1e-12), t.value(x + 1e-12));
                assert!((below - above).abs() < 1e-10, "{beyond:?} at {x}");
            }
        }
    }

    #[test]
    fn bad_tables_are_refused() {
        let bad = |xs: Vec<f64>, ys: Vec<f64>| PiecewiseLinear::new("t", xs, ys, Beyond::Held);
        assert!(bad(vec![0.0], vec![0.0]).is_err());
        assert!(bad(vec![0.0, 0.0], vec![0.0, 1.0]).is_err());
        assert!(bad(vec![0.0, 1.0], vec![0.0]).is_err());
        assert!(bad(vec![0.0, f64::NAN], vec![0.0, 1.0]).is_err());
    }
}
