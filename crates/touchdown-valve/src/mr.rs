//! The MR valve over an arbitrary rheology.

use roots::{Convergency, find_root_brent};
use touchdown_core::{Damper, ParamError, Rheology, Slit, check_non_negative, check_positive};

/// The seed's MR valve: an annular gap split into an inactive length (outside the field) and
/// an active length (inside the coil's field), in series, carrying the flow `A_h ṡ`.
#[derive(Debug, Clone, PartialEq)]
pub struct MrValve<R> {
    rheology: R,
    hydraulic_area: f64,
    inactive: Option<Slit>,
    active: Slit,
    /// The inactive length's yield pressure [Pa] (the rheology's at zero applied stress: a
    /// fluid may yield with the field off), fixed at construction.
    inactive_yield_pressure: f64,
    /// The inactive length's pressure drop per unit flow [Pa·s/m³], where the rheology is
    /// linear at zero applied stress: the drop is then one product.
    inactive_resistance: Option<f64>,
}

impl<R: Rheology> MrValve<R> {
    /// A valve of `hydraulic_area` A_h [m²] whose gap of height `gap` h [m] and mean
    /// `diameter` d [m] has an `inactive_length` l_i [m] (may be zero) and an
    /// `active_length` l_mr [m], filled with `rheology`.
    pub fn new(
        rheology: R,
        hydraulic_area: f64,
        inactive_length: f64,
        active_length: f64,
        gap: f64,
        diameter: f64,
    ) -> Result<Self, ParamError> {
        let hydraulic_area = check_positive("hydraulic area", hydraulic_area)?;
        let inactive_length = check_non_negative("inactive length", inactive_length)?;
        let active_length = check_positive("active length", active_length)?;
        let gap = check_positive("gap", gap)?;
        let diameter = check_positive("valve diameter", diameter)?;
        let inactive = if inactive_length > 0.0 {
            Some(Slit::annulus(diameter, gap, inactive_length)?)
        } else {
            None
        };
        let inactive_yield_pressure = inactive
            .as_ref()
            .map_or(0.0, |slit| rheology.slit_yield_pressure(slit, 0.0));
        let inactive_resistance = inactive
            .as_ref()
            .and_then(|slit| rheology.linear_slit_resistance(slit));
        Ok(Self {
            rheology,
            hydraulic_area,
            inactive,
            active: Slit::annulus(diameter, gap, active_length)?,
            inactive_yield_pressure,
            inactive_resistance,
        })
    }

    /// The fluid.
    pub fn rheology(&self) -> &R {
        &self.rheology
    }

    /// Hydraulic area A_h [m²].
    pub fn hydraulic_area(&self) -> f64 {
        self.hydraulic_area
    }

    /// The active (field) length as a slit.
    pub fn active_slit(&self) -> &Slit {
        &self.active
    }

    /// The inactive length as a slit, if it has one.
    pub fn inactive_slit(&self) -> Option<&Slit> {
        self.inactive.as_ref()
    }

    /// Pressure drop [Pa] across the whole valve at stroke rate `rate` [m/s].
    pub fn pressure_drop(&self, rate: f64, yield_stress: f64) -> f64 {
        let flow = self.hydraulic_area * rate;
        let inactive = match (self.inactive_resistance, &self.inactive) {
            (Some(resistance), _) => resistance * flow,
            (None, Some(slit)) => slit_drop(&self.rheology, slit, flow, 0.0),
            (None, None) => 0.0,
        };
        inactive + slit_drop(&self.rheology, &self.active, flow, yield_stress)
    }
}

impl<R: Rheology> Damper for MrValve<R> {
    fn force(&self, rate: f64, yield_stress: f64) -> f64 {
        self.hydraulic_area * self.pressure_drop(rate, yield_stress)
    }

    fn breakaway_force(&self, yield_stress: f64) -> f64 {
        self.hydraulic_area
            * (self.inactive_yield_pressure
                + self
                    .rheology
                    .slit_yield_pressure(&self.active, yield_stress))
    }

    fn rate_slope(&self, rate: f64, yield_stress: f64, force: f64) -> Option<f64> {
        // The active length's drop is the valve's less the inactive length's, which is linear
        // where it is known at all without a solve.
        let area = self.hydraulic_area;
        let flow = area * rate;
        let inactive = match (self.inactive_resistance, &self.inactive) {
            (Some(resistance), _) => resistance,
            (None, Some(_)) => return None,
            (None, None) => 0.0,
        };
        let active_drop = force / area - inactive * flow;
        let active = self.rheology.slit_pressure_drop_slope(
            &self.active,
            flow,
            yield_stress,
            active_drop,
        )?;
        Some(area * area * (inactive + active))
    }
}

/// The pressure drop that drives `flow` through `slit`: the rheology's own solve if it has
/// one, else the inversion of its forward law.
fn slit_drop<R: Rheology>(rheology: &R, slit: &Slit, flow: f64, yield_stress: f64) -> f64 {
    match rheology.slit_pressure_drop(slit, flow, yield_stress) {
        Some(drop) => drop,
        None => invert_flow(rheology, slit, flow, yield_stress),
    }
}

/// Relative tolerance of the generic inversion, on pressure drop.
const DROP_RTOL: f64 = 1e-14;
/// Iteration cap of the generic inversion (Brent converges in a few dozen at most).
const INVERSION_ITERATIONS: usize = 200;

/// Brent's convergence test on pressure drop, relative to the bracket's scale.
struct RelativeDrop {
    scale: f64,
}

impl Convergency<f64> for RelativeDrop {
    fn is_root_found(&mut self, residual: f64) -> bool {
        residual == 0.0
    }
    fn is_converged(&mut self, a: f64, b: f64) -> bool {
        (a - b).abs() <= DROP_RTOL * self.scale
    }
    fn is_iteration_limit_reached(&mut self, iter: usize) -> bool {
        iter >= INVERSION_ITERATIONS
    }
}

/// Solve `slit_flow(Δp) = flow` for Δp, bracketed between the yield pressure and a bound found
/// by doubling. Total: a bracket is always found for finite flow (the forward law is
/// unbounded), and when Brent gives up the bisection midpoint is returned.
fn invert_flow<R: Rheology>(rheology: &R, slit: &Slit, flow: f64, yield_stress: f64) -> f64 {
    let target = flow.abs();
    let low = rheology.slit_yield_pressure(slit, yield_stress);
    if target == 0.0 || !target.is_finite() {
        return if target == 0.0 {
            low.copysign(flow)
        } else {
            flow
        };
    }
    let residual = |dp: f64| rheology.slit_flow(slit, dp, yield_stress) - target;
    let mut high = low.max(1.0) * 2.0;
    let mut doublings = 0;
    while residual(high) < 0.0 && doublings < 2100 {
        high *= 2.0;
        doublings += 1;
    }
    let mut convergency = RelativeDrop { scale: high };
    let drop = find_root_brent(low, high, &residual, &mut convergency)
        .unwrap_or_else(|_| bisect(&residual, low, high));
    drop.copysign(flow)
}

/// Plain bisection to the same tolerance; the fallback when Brent reports failure.
fn bisect(residual: &impl Fn(f64) -> f64, mut low: f64, mut high: f64) -> f64 {
    let scale = high;
    for _ in 0..INVERSION_ITERATIONS {
        let mid = 0.5 * (low + high);
        if residual(mid) < 0.0 {
            low = mid;
        } else {
            high = mid;
        }
        if high - low <= DROP_RTOL * scale {
            break;
        }
    }
    0.5 * (low + high)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    /// A Bingham plastic that only knows its forward law: exercises the generic inversion
    /// against the exact solve, which the tests reimplement from the Buckingham flow relation.
    struct ForwardBingham {
        mu: f64,
    }

    impl Rheology for ForwardBingham {
        fn slit_flow(&self, slit: &Slit, dp: f64, tau: f64) -> f64 {
            let y = self.slit_yield_pressure(slit, tau);
            if dp.abs() <= y {
                return 0.0;
            }
            let x = y / dp.abs();
            (dp.abs() / (self.mu * slit.poiseuille_resistance()) * (1.0 - x).powi(2) * (2.0 + x)
                / 2.0)
                .copysign(dp)
        }
        fn slit_yield_pressure(&self, slit: &Slit, tau: f64) -> f64 {
            2.0 * tau.max(0.0) * slit.length() / slit.height()
        }
    }

    /// A Newtonian fluid with its closed-form inverse.
    #[derive(Debug)]
    struct Oil {
        mu: f64,
    }

    impl Rheology for Oil {
        fn slit_flow(&self, slit: &Slit, dp: f64, _tau: f64) -> f64 {
            dp / (self.mu * slit.poiseuille_resistance())
        }
        fn slit_yield_pressure(&self, _slit: &Slit, _tau: f64) -> f64 {
            0.0
        }
        fn slit_pressure_drop(&self, slit: &Slit, q: f64, _tau: f64) -> Option<f64> {
            Some(self.mu * slit.poiseuille_resistance() * q)
        }
    }

    fn seed_valve<R: Rheology>(r: R) -> MrValve<R> {
        MrValve::new(r, 0.0165, 0.024, 0.024, 0.0078, 0.05).unwrap()
    }

    /// Seed eq. 3 for both lengths: `12 μ (l_i + l_mr) A_h² ṡ / (π d h³)`.
    fn newtonian_closed_form(rate: f64) -> f64 {
        12.0 * 0.1 * 0.048 * 0.0165_f64.powi(2) * rate
            / (std::f64::consts::PI * 0.05 * 0.0078_f64.powi(3))
    }

    #[test]
    fn a_rheology_without_closed_forms_leaves_the_slope_to_the_caller() {
        let valve = seed_valve(Oil { mu: 0.1 });
        assert!(valve.rate_slope(1.0, 0.0, valve.force(1.0, 0.0)).is_none());
        let valve = seed_valve(ForwardBingham { mu: 0.1 });
        assert!(valve.rate_slope(1.0, 1e4, valve.force(1.0, 1e4)).is_none());
    }

    #[test]
    fn newtonian_valve_known_answer() {
        // 12 · 0.1 · 0.048 · 0.0165² / (π · 0.05 · 0.0078³) = 210.37 N·s/m.
        let valve = seed_valve(Oil { mu: 0.1 });
        assert_relative_eq!(valve.force(1.0, 0.0), 210.37, max_relative = 1e-4);
        assert_relative_eq!(
            valve.force(2.5, 9e9),
            newtonian_closed_form(2.5),
            max_relative = 1e-14
        );
        assert_relative_eq!(valve.breakaway_force(5e4), 0.0);
    }

    #[test]
    fn generic_inversion_handles_rest_and_extremes() {
        let valve = seed_valve(ForwardBingham { mu: 0.1 });
        let yield_force = valve.breakaway_force(3e4);
        assert_relative_eq!(valve.force(0.0, 3e4), yield_force);
        assert_relative_eq!(valve.force(-0.0, 3e4), -yield_force);
        assert!(valve.force(1e6, 3e4).is_finite());
        assert!(valve.force(f64::NAN, 3e4).is_nan());
    }

    #[test]
    fn rejects_non_physical_geometry() {
        let make = |a, li, lmr, h, d| MrValve::new(Oil { mu: 0.1 }, a, li, lmr, h, d);
        assert!(make(0.0, 0.024, 0.024, 0.0078, 0.05).is_err());
        assert!(make(0.0165, -0.024, 0.024, 0.0078, 0.05).is_err());
        assert!(make(0.0165, 0.024, 0.0, 0.0078, 0.05).is_err());
        assert!(make(0.0165, 0.024, 0.024, f64::NAN, 0.05).is_err());
        assert!(make(0.0165, 0.024, 0.024, 0.0078, -0.05).is_err());
        assert!(make(0.0165, 0.0, 0.024, 0.0078, 0.05).is_ok());
        let err = make(0.0165, 0.024, 0.024, -0.0078, 0.05).unwrap_err();
        assert_eq!(
            err,
            ParamError::NotPositive {
                name: "gap",
                value: -0.0078
            }
        );
    }

    proptest! {
        /// The generic (Brent) inversion solves the Buckingham cubic to a relative residual
        /// of 1e-12 over rates 1e-6 .. 10 m/s and yield stresses 0 .. 100 kPa.
        #[test]
        fn inversion_solves_buckingham(log_rate in -6.0..1.0_f64, tau in 0.0..1.0e5_f64) {
            let valve = seed_valve(ForwardBingham { mu: 0.1 });
            let rate = 10f64.powf(log_rate);
            let slit = *valve.active_slit();
            // Both halves carry the same flow; the inactive half is Newtonian.
            let p_mu = 0.1 * slit.poiseuille_resistance() * 0.0165 * rate;
            let p = valve.pressure_drop(rate, tau) - p_mu;
            let p_tau = tau * slit.length() / slit.height();
            let terms = [p * p * p, -(3.0 * p_tau + p_mu) * p * p, 4.0 * p_tau.powi(3)];
            let residual = terms.iter().sum::<f64>().abs() / terms.iter().map(|t| t.abs()).sum::<f64>();
            prop_assert!(residual <= 1e-12, "residual {residual}");
        }

        #[test]
        fn odd_and_increasing_in_rate(rate in 1e-6..10.0_f64, tau in 0.0..1.0e5_f64, f in 1.001..3.0_f64) {
            let valve = seed_valve(ForwardBingham { mu: 0.1 });
            prop_assert_eq!(valve.force(-rate, tau).to_bits(), (-valve.force(rate, tau)).to_bits());
            prop_assert!(valve.force(rate * f, tau) > valve.force(rate, tau));
        }
    }
}
