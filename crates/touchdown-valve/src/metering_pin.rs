//! The metering pin: an orifice whose area in compression is set by a pin along the stroke.

use touchdown_core::{Beyond, Damper, ParamError, PiecewiseLinear, check_positive};

/// A square-law orifice whose compression area `A(s)` is tabulated against stroke (the pin's
/// profile), linear between the points and held beyond the ends, with a fixed recoil area in
/// extension: `F_h = ρ A_h³ / (2 (C_d A)²) ṡ|ṡ|`. The kinks of the profile are switches an
/// integrator locates ([`Damper::kink_margin`]); the field is smooth between them. No yield.
#[derive(Debug, Clone, PartialEq)]
pub struct MeteringPin {
    areas: PiecewiseLinear,
    /// `ρ A_h³ / (2 C_d²)` [kg·m⁶/m³]: the damping coefficient times the area squared.
    numerator: f64,
    extension: f64,
}

impl MeteringPin {
    /// A pin giving compression `areas` [m²] at `strokes` [m] (strictly increasing, two or
    /// more points, each area positive and below `hydraulic_area`), a `recoil_area` [m²] in
    /// extension, in a strut of `hydraulic_area` A_h [m²], with `discharge_coefficient` C_d
    /// in (0, 1] and fluid `density` ρ [kg/m³].
    pub fn new(
        hydraulic_area: f64,
        strokes: Vec<f64>,
        areas: Vec<f64>,
        recoil_area: f64,
        discharge_coefficient: f64,
        density: f64,
    ) -> Result<Self, ParamError> {
        let a_h = check_positive("hydraulic area", hydraulic_area)?;
        let a_r = crate::check_orifice_area("recoil area", recoil_area, a_h)?;
        let cd = crate::check_discharge_coefficient(discharge_coefficient)?;
        let rho = check_positive("density", density)?;
        let areas = PiecewiseLinear::new("metering pin", strokes, areas, Beyond::Held)?;
        for &area in areas.ys() {
            crate::check_orifice_area("metering pin area", area, a_h)?;
        }
        let numerator = rho * a_h.powi(3) / (2.0 * cd * cd);
        Ok(Self {
            areas,
            numerator,
            extension: numerator / (a_r * a_r),
        })
    }

    /// The compression area [m²] at `stroke` [m].
    pub fn area(&self, stroke: f64) -> f64 {
        self.areas.value(stroke)
    }
}

impl Damper for MeteringPin {
    /// The force at the start of the stroke; the strut uses [`Damper::force_at`].
    fn force(&self, rate: f64, yield_stress: f64) -> f64 {
        self.force_at(self.areas.xs()[0], rate, yield_stress)
    }

    fn breakaway_force(&self, _yield_stress: f64) -> f64 {
        0.0
    }

    fn force_at(&self, stroke: f64, rate: f64, _yield_stress: f64) -> f64 {
        let c = if rate >= 0.0 {
            let a = self.area(stroke);
            self.numerator / (a * a)
        } else {
            self.extension
        };
        c * rate * rate.abs()
    }

    fn stroke_segment(&self, stroke: f64, rate: f64) -> usize {
        self.areas.segment_entered(stroke, rate)
    }

    fn kink_margin(&self, segment: usize, stroke: f64) -> f64 {
        self.areas.kink_margin(segment, stroke)
    }

    fn has_kinks(&self) -> bool {
        self.areas.has_kinks()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Orifice;
    use proptest::prelude::*;

    fn pin() -> MeteringPin {
        MeteringPin::new(
            0.0165,
            vec![0.0, 0.10, 0.20, 0.30],
            vec![1.4e-3, 1.2e-3, 0.8e-3, 0.5e-3],
            3.6e-4,
            0.7,
            850.0,
        )
        .unwrap()
    }

    #[test]
    fn equal_areas_are_the_orifice() {
        let flat =
            MeteringPin::new(0.0165, vec![0.0, 0.3], vec![1.2e-3; 2], 3.6e-4, 0.7, 850.0).unwrap();
        let orifice = Orifice::new(0.0165, 1.2e-3, 3.6e-4, 0.7, 850.0).unwrap();
        for (s, v) in [(0.0, 2.0), (0.15, 3.5), (0.29, -1.0), (0.4, 0.5)] {
            let (a, b) = (flat.force_at(s, v, 0.0), orifice.force(v, 0.0));
            assert!((a - b).abs() <= 1e-12 * b.abs(), "{s} {v}: {a} vs {b}");
        }
    }

    #[test]
    fn the_profile_is_followed_and_held() {
        let p = pin();
        assert!((p.area(0.05) - 1.3e-3).abs() < 1e-15);
        assert!((p.area(0.5) - 0.5e-3).abs() < 1e-15);
        assert!((p.area(-0.1) - 1.4e-3).abs() < 1e-15);
        // A smaller area, a larger force: F ∝ 1/A².
        let ratio = p.force_at(0.3, 1.0, 0.0) / p.force_at(0.0, 1.0, 0.0);
        assert!((ratio - (1.4f64 / 0.5).powi(2)).abs() < 1e-9);
    }

    #[test]
    fn bad_pins_are_refused() {
        let make = |strokes: Vec<f64>, areas: Vec<f64>| {
            MeteringPin::new(0.0165, strokes, areas, 3.6e-4, 0.7, 850.0)
        };
        assert!(make(vec![0.0, 0.1], vec![1e-3, 0.0]).is_err());
        assert!(make(vec![0.0, 0.1], vec![1e-3, 0.02]).is_err());
        assert!(make(vec![0.1, 0.0], vec![1e-3, 1e-3]).is_err());
        assert!(make(vec![0.0], vec![1e-3]).is_err());
    }

    proptest! {
        /// Strokes -0.1..0.4 m, rates ±8 m/s: the force has the sign of the rate, is
        /// continuous in stroke at every kink, and grows with rate.
        #[test]
        fn metering_pin_laws(s in -0.1..0.4_f64, v in -8.0..8.0_f64) {
            let p = pin();
            let f = p.force_at(s, v, 0.0);
            prop_assert!(f * v >= 0.0);
            prop_assert!(p.force_at(s, v.abs() + 0.1, 0.0) > p.force_at(s, v.abs(), 0.0));
            for &k in &[0.0, 0.1, 0.2, 0.3] {
                let (a, b) = (p.force_at(k - 1e-12, 2.0, 0.0), p.force_at(k + 1e-12, 2.0, 0.0));
                prop_assert!((a - b).abs() <= 1e-6 * a.abs());
            }
            prop_assert!(p.kink_margin(p.stroke_segment(s, v), s) >= -1e-9);
        }
    }
}
