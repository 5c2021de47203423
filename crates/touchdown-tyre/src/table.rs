//! A tyre from its measured static force-deflection curve, with linear damping.

use touchdown_core::{Beyond, ParamError, PiecewiseLinear, Tyre, check_non_negative};

/// A tyre whose static force is a measured curve: linear between the points, extended with
/// the last segment's slope beyond the last, plus `c ẋ_l` damping; zero off the ground and,
/// without tension, never negative. The kinks of the curve are located as switches
/// ([`Tyre::kink_margin`]), so a landing integrates a smooth field between them.
#[derive(Debug, Clone, PartialEq)]
pub struct TableTyre {
    curve: PiecewiseLinear,
    /// `∫₀^{x_i} F dx` at each point [J].
    energies: Vec<f64>,
    damping: f64,
    tension: bool,
}

impl TableTyre {
    /// A tyre through `(deflections[i], forces[i])` [m, N]: from `(0, 0)`, both strictly
    /// increasing, two points or more; `damping` c [N·s/m] >= 0; `tension` lets the force go
    /// negative on the ground.
    pub fn new(
        deflections: Vec<f64>,
        forces: Vec<f64>,
        damping: f64,
        tension: bool,
    ) -> Result<Self, ParamError> {
        let damping = check_non_negative("tyre damping", damping)?;
        let curve = PiecewiseLinear::new("tyre table", deflections, forces, Beyond::Extended)?;
        let (xs, ys) = (curve.xs(), curve.ys());
        if xs[0] != 0.0 || ys[0] != 0.0 {
            return Err(ParamError::BadTable {
                name: "tyre table",
                index: 0,
                problem: "the curve starts at zero deflection and zero force",
            });
        }
        if let Some(i) = (1..ys.len()).find(|&i| ys[i] <= ys[i - 1]) {
            return Err(ParamError::BadTable {
                name: "tyre table",
                index: i,
                problem: "forces must increase with deflection",
            });
        }
        let mut energies = vec![0.0];
        for i in 1..xs.len() {
            let e = energies[i - 1] + 0.5 * (ys[i] + ys[i - 1]) * (xs[i] - xs[i - 1]);
            energies.push(e);
        }
        Ok(Self {
            curve,
            energies,
            damping,
            tension,
        })
    }

    /// The static force [N] at `deflection` [m] on the curve (extended below zero with the
    /// first slope, so the contact law continues smoothly past touch-down).
    pub fn static_force(&self, deflection: f64) -> f64 {
        self.curve.value(deflection)
    }
}

impl Tyre for TableTyre {
    fn force(&self, deflection: f64, rate: f64) -> f64 {
        crate::ground_force(deflection, self.tension, || {
            self.contact_force(deflection, rate)
        })
    }

    fn contact_force(&self, deflection: f64, rate: f64) -> f64 {
        self.static_force(deflection) + self.damping * rate
    }

    fn contact_margin(&self, deflection: f64, rate: f64) -> f64 {
        if self.tension {
            deflection
        } else {
            // Positive iff x > 0 and F(x) + c v > 0, in metres: the force over the first
            // slope, continuous across both switches.
            let first_slope = self.curve.slope(1);
            deflection.min(self.contact_force(deflection, rate) / first_slope)
        }
    }

    fn stored_energy(&self, deflection: f64) -> f64 {
        let x = deflection.max(0.0);
        // The trapezoid from the start of x's segment.
        let i = self.curve.segment(x) - 1;
        let (x_i, f_i) = (self.curve.xs()[i], self.curve.ys()[i]);
        self.energies[i] + 0.5 * (f_i + self.static_force(x)) * (x - x_i)
    }

    fn deflection_segment(&self, deflection: f64, rate: f64) -> usize {
        self.curve.segment_entered(deflection, rate)
    }

    fn kink_margin(&self, segment: usize, deflection: f64) -> f64 {
        self.curve.kink_margin(segment, deflection)
    }

    fn has_kinks(&self) -> bool {
        self.curve.has_kinks()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::LinearTyre;
    use proptest::prelude::*;

    fn measured() -> TableTyre {
        TableTyre::new(
            vec![0.0, 0.02, 0.05, 0.10],
            vec![0.0, 9.0e3, 2.6e4, 6.0e4],
            500.0,
            false,
        )
        .unwrap()
    }

    #[test]
    fn a_two_point_table_is_the_linear_tyre() {
        let table = TableTyre::new(vec![0.0, 0.1], vec![0.0, 5.0e4], 500.0, false).unwrap();
        let linear = LinearTyre::new(5.0e5, 500.0, false).unwrap();
        for (x, v) in [(0.01, 1.0), (0.2, -3.0), (-0.01, 2.0), (0.001, -10.0)] {
            assert!((table.force(x, v) - linear.force(x, v)).abs() < 1e-9);
            assert!((table.contact_margin(x, v) - linear.contact_margin(x, v)).abs() < 1e-15);
            assert!((table.stored_energy(x) - linear.stored_energy(x)).abs() < 1e-9);
        }
        assert!(
            table
                .kink_margin(table.deflection_segment(0.05, 1.0), 0.05)
                .is_infinite()
        );
    }

    #[test]
    fn the_curve_is_followed_and_extended() {
        let t = measured();
        assert_eq!((t.force(0.02, 0.0)).to_bits(), (9.0e3_f64).to_bits());
        assert_eq!((t.force(0.075, 0.0)).to_bits(), (4.3e4_f64).to_bits());
        // Beyond the last point, the last slope (6.8e5 N/m).
        assert!((t.force(0.12, 0.0) - 7.36e4).abs() < 1e-6);
        // Energy: trapezoids, 90 + 525 + 2150 J up to 0.1 m.
        assert!((t.stored_energy(0.1) - 2765.0).abs() < 1e-9);
    }

    #[test]
    fn bad_curves_are_refused() {
        let bad = |xs: Vec<f64>, fs: Vec<f64>| TableTyre::new(xs, fs, 0.0, false).is_err();
        assert!(bad(vec![0.01, 0.02], vec![0.0, 1.0]));
        assert!(bad(vec![0.0, 0.02], vec![5.0, 10.0]));
        assert!(bad(vec![0.0, 0.02, 0.03], vec![0.0, 10.0, 10.0]));
        assert!(bad(vec![0.0, 0.02, 0.01], vec![0.0, 10.0, 20.0]));
        assert!(TableTyre::new(vec![0.0, 0.1], vec![0.0, 1.0], -1.0, false).is_err());
    }

    proptest! {
        /// Deflections -0.05..0.3 m, rates ±20 m/s: the force is continuous across every kink
        /// and never negative without tension, the margin is positive exactly where the tyre
        /// carries load, the stored energy's derivative is the static force, and the kink
        /// margin of the segment entered is not negative.
        #[test]
        fn table_tyre_laws(x in -0.05..0.3_f64, v in -20.0..20.0_f64) {
            let t = measured();
            let f = t.force(x, v);
            prop_assert!(f >= 0.0);
            prop_assert_eq!(t.contact_margin(x, v) > 0.0, f > 0.0);
            let h = 1e-7;
            if x > h {
                let derivative = (t.stored_energy(x + h) - t.stored_energy(x - h)) / (2.0 * h);
                prop_assert!((derivative - t.static_force(x)).abs() <= 1e-4 * t.static_force(x).max(1.0));
            }
            prop_assert!(t.kink_margin(t.deflection_segment(x, v), x) >= -1e-9);
            for &k in &[0.02, 0.05] {
                prop_assert!((t.static_force(k - 1e-12) - t.static_force(k + 1e-12)).abs() < 1e-3);
            }
        }
    }
}
