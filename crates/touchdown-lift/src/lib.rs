//! Aerodynamic lift during touchdown, as a [`touchdown_core::Lift`].
//!
//! - [`TanhLift`]: `F_L = W (r_∞ + (r_0 - r_∞)(1 - tanh(k t)))`; the seed's eq. 8,
//!   `F_L = (1.2 - 0.9 tanh(3t)) W`, is [`TanhLift::seed`] (`r_0 = 1.2`, `r_∞ = 0.3`, `k = 3/s`).
//! - [`ConstantLift`]: a constant ratio of the weight, as certification drop tests use
//!   (lift = W for CS/FAR 25.473 and 25.723, up to 2/3 W for Part 23).
//! - [`TableLift`]: ratios tabulated against time, interpolated linearly, held beyond the ends.
//!
//! `W` is the total weight `(m_u + m_l) g` [N]; lift is positive upward.
//!
//! # Example
//! ```
//! use touchdown_core::Lift;
//! use touchdown_lift::{TableLift, TanhLift};
//!
//! let w = 11_332.0; // [N]
//! let seed = TanhLift::seed(w)?;
//! approx::assert_relative_eq!(seed.force(0.0), 1.2 * w);
//! approx::assert_relative_eq!(seed.force(100.0), 0.3 * w, max_relative = 1e-12);
//! let table = TableLift::new(w, vec![0.0, 0.5], vec![1.0, 0.5])?;
//! approx::assert_relative_eq!(table.force(0.25), 0.75 * w);
//! # Ok::<(), touchdown_core::ParamError>(())
//! ```

use touchdown_core::{
    Lift, ParamError, check_finite, check_non_negative, check_positive, elementary,
};

/// The tanh-decaying lift schedule of the seed's eq. 8, generalised.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TanhLift {
    weight: f64,
    /// r_∞.
    last: f64,
    /// r_0 - r_∞.
    decay: f64,
    rate: f64,
}

impl TanhLift {
    /// Lift falling from `initial_ratio` · W at `t = 0` to `final_ratio` · W as `t -> ∞`, at
    /// `rate` k [1/s]; `weight` W [N].
    pub fn new(
        weight: f64,
        initial_ratio: f64,
        final_ratio: f64,
        rate: f64,
    ) -> Result<Self, ParamError> {
        let weight = check_positive("weight", weight)?;
        let initial = check_non_negative("initial lift ratio", initial_ratio)?;
        let last = check_non_negative("final lift ratio", final_ratio)?;
        let rate = check_positive("lift decay rate", rate)?;
        Ok(Self {
            weight,
            last,
            decay: initial - last,
            rate,
        })
    }

    /// The seed's eq. 8: `(1.2 - 0.9 tanh(3t)) W`.
    pub fn seed(weight: f64) -> Result<Self, ParamError> {
        Self::new(weight, 1.2, 0.3, 3.0)
    }
}

impl Lift for TanhLift {
    fn force(&self, time: f64) -> f64 {
        // r_0 - (r_0 - r_∞) tanh(kt) = r_∞ + (r_0 - r_∞)(1 - tanh(kt)), and 1 - tanh x =
        // 2e / (1 + e) with e = exp(-2x) in (0, 1]: one exp, no cancellation at any t.
        let e = elementary::exp(-2.0 * self.rate * time.max(0.0));
        self.weight * (self.last + self.decay * (2.0 * e / (1.0 + e)))
    }
}

/// Lift as a constant ratio of the weight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantLift {
    force: f64,
}

impl ConstantLift {
    /// Lift `ratio` · `weight` [N], `ratio >= 0`.
    pub fn new(weight: f64, ratio: f64) -> Result<Self, ParamError> {
        let weight = check_positive("weight", weight)?;
        Ok(Self {
            force: weight * check_non_negative("lift ratio", ratio)?,
        })
    }
}

impl Lift for ConstantLift {
    fn force(&self, _time: f64) -> f64 {
        self.force
    }
}

/// Lift ratios tabulated against time.
#[derive(Debug, Clone, PartialEq)]
pub struct TableLift {
    weight: f64,
    times: Vec<f64>,
    ratios: Vec<f64>,
}

impl TableLift {
    /// `ratios[i]` · W at `times[i]` [s]; times strictly increasing, at least one entry,
    /// ratios non-negative, both finite and of equal length.
    pub fn new(weight: f64, times: Vec<f64>, ratios: Vec<f64>) -> Result<Self, ParamError> {
        let weight = check_positive("weight", weight)?;
        if times.is_empty() {
            return Err(ParamError::BadTable {
                name: "lift table",
                index: 0,
                problem: "no entries",
            });
        }
        if times.len() != ratios.len() {
            return Err(ParamError::BadTable {
                name: "lift table",
                index: times.len().min(ratios.len()),
                problem: "times and ratios differ in length",
            });
        }
        for (i, (&t, &r)) in times.iter().zip(&ratios).enumerate() {
            check_finite("lift table time", t)?;
            check_non_negative("lift table ratio", r)?;
            if i > 0 && t <= times[i - 1] {
                return Err(ParamError::BadTable {
                    name: "lift table",
                    index: i,
                    problem: "times must increase",
                });
            }
        }
        Ok(Self {
            weight,
            times,
            ratios,
        })
    }

    /// Lift ratio at `time` [s].
    pub fn ratio(&self, time: f64) -> f64 {
        let i = self.times.partition_point(|&t| t <= time);
        match (i, self.times.len()) {
            (0, _) => self.ratios[0],
            (i, n) if i == n => self.ratios[n - 1],
            (i, _) => {
                let (t0, t1) = (self.times[i - 1], self.times[i]);
                let w = (time - t0) / (t1 - t0);
                self.ratios[i - 1] + w * (self.ratios[i] - self.ratios[i - 1])
            }
        }
    }
}

impl Lift for TableLift {
    fn force(&self, time: f64) -> f64 {
        self.weight * self.ratio(time)
    }

    fn breakpoints(&self) -> &[f64] {
        &self.times
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    #[test]
    fn constant_and_table_known_values() {
        assert_relative_eq!(
            ConstantLift::new(100.0, 2.0 / 3.0).unwrap().force(7.0),
            200.0 / 3.0
        );
        let t = TableLift::new(10.0, vec![0.1, 0.2, 0.4], vec![1.0, 0.0, 0.5]).unwrap();
        assert_relative_eq!(t.force(0.0), 10.0);
        assert_relative_eq!(t.force(0.15), 5.0);
        assert_relative_eq!(t.force(0.3), 2.5);
        assert_relative_eq!(t.force(9.0), 5.0);
        assert_eq!(t.breakpoints(), &[0.1, 0.2, 0.4]);
    }

    #[test]
    fn rejects_bad_tables_and_ratios() {
        assert!(TableLift::new(10.0, vec![], vec![]).is_err());
        assert!(TableLift::new(10.0, vec![0.0, 0.0], vec![1.0, 1.0]).is_err());
        assert!(TableLift::new(10.0, vec![0.0, 1.0], vec![1.0]).is_err());
        assert!(TableLift::new(10.0, vec![0.0], vec![-1.0]).is_err());
        assert!(TableLift::new(10.0, vec![f64::NAN], vec![1.0]).is_err());
        assert!(ConstantLift::new(-1.0, 1.0).is_err());
        assert!(TanhLift::new(1.0, 1.2, 0.3, 0.0).is_err());
    }

    proptest! {
        #[test]
        fn tanh_schedule_matches_its_closed_form(t in 0.0..20.0_f64, k in 0.1..50.0_f64, r0 in 0.0..2.0_f64, r1 in 0.0..2.0_f64) {
            let lift = TanhLift::new(1000.0, r0, r1, k).unwrap();
            let direct = 1000.0 * (r0 - (r0 - r1) * (k * t).tanh());
            prop_assert!((lift.force(t) - direct).abs() <= 1e-12 * 1000.0 * (r0 + r1).max(1e-3), "{} vs {}", lift.force(t), direct);
        }

        /// The seed schedule falls monotonically from 1.2 W to 0.3 W over t in [0, 100] s.
        #[test]
        fn seed_schedule_bounds(t in 0.0..100.0_f64, dt in 1e-6..1.0_f64) {
            let w = 1.0e4;
            let s = TanhLift::seed(w).unwrap();
            prop_assert!(s.force(t) <= 1.2 * w && s.force(t) >= 0.3 * w * (1.0 - 1e-15));
            prop_assert!(s.force(t + dt) <= s.force(t));
        }

        /// Table interpolation stays within the ratios' range.
        #[test]
        fn table_stays_in_range(t in -1.0..2.0_f64, r in proptest::collection::vec(0.0..2.0_f64, 1..6)) {
            let times: Vec<f64> = (0..r.len()).map(|i| i as f64 * 0.2).collect();
            let lo = r.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = r.iter().copied().fold(0.0, f64::max);
            let table = TableLift::new(1.0, times, r).unwrap();
            prop_assert!(table.force(t) >= lo - 1e-12 && table.force(t) <= hi + 1e-12);
        }
    }
}
