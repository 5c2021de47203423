//! The valve over the real rheologies: the properties the dynamics relies on.

use crate::common::{mr_valve, seed_valve};
use proptest::prelude::*;
use touchdown_core::Damper;
use touchdown_rheology::{HerschelBulkley, Newtonian};

/// Seed eq. 3 over both lengths: `12 μ (l_i + l_mr) A_h² ṡ / (π d h³)`.
fn newtonian_force(rate: f64) -> f64 {
    12.0 * 0.1 * 0.048 * 0.0165_f64.powi(2) * rate
        / (std::f64::consts::PI * 0.05 * 0.0078_f64.powi(3))
}

/// `2 F_τ = 2 l_mr A_h τ_y / h`.
fn yield_force(tau: f64) -> f64 {
    2.0 * 0.024 * 0.0165 * tau / 0.0078
}

#[test]
fn limits_of_the_bingham_valve() {
    let valve = mr_valve();
    // ṡ -> 0: the breakaway force 2 F_τ, approached like sqrt(ṡ).
    let tau = 25.0e3;
    assert_eq!(
        valve.breakaway_force(tau).to_bits(),
        yield_force(tau).to_bits()
    );
    let f_small = valve.force(1e-12, tau);
    assert!((f_small - yield_force(tau)) / yield_force(tau) < 1e-5);
    // τ_y -> 0: the Newtonian force.
    let f = valve.force(2.0, 1e-9);
    assert!((f - newtonian_force(2.0)).abs() <= 1e-9 * newtonian_force(2.0));
}

#[test]
fn a_new_rheology_joins_without_valve_changes() {
    // Herschel-Bulkley has no closed-form inverse: the valve inverts its forward law. With
    // n = 1 it must agree with Bingham's exact solve.
    let hb = seed_valve(HerschelBulkley::new(0.1, 1.0).unwrap());
    let exact = mr_valve();
    for rate in [1e-6, 1e-3, 0.1, 1.0, 5.0] {
        for tau in [0.0, 1.0e3, 25.0e3, 50.0e3] {
            let (a, b) = (hb.force(rate, tau), exact.force(rate, tau));
            assert!(
                (a - b).abs() <= 1e-10 * b,
                "rate {rate} tau {tau}: {a} vs {b}"
            );
        }
    }
    // A shear-thinning fluid gives less force at high rate than the Bingham plastic.
    let thin = seed_valve(HerschelBulkley::new(0.1, 0.8).unwrap());
    assert!(thin.force(3.0, 25.0e3) < exact.force(3.0, 25.0e3));
}

proptest! {
    /// Rates 1e-6 .. 10 m/s, yield stresses 0 .. 100 kPa.
    #[test]
    fn odd_and_strictly_increasing(rate in 1e-6..10.0_f64, tau in 0.0..1.0e5_f64, f in 1.001..2.0_f64) {
        let valve = mr_valve();
        prop_assert_eq!(valve.force(-rate, tau).to_bits(), (-valve.force(rate, tau)).to_bits());
        prop_assert!(valve.force(rate * f, tau) > valve.force(rate, tau));
        prop_assert!(valve.force(rate, tau * f + 1.0) > valve.force(rate, tau));
        prop_assert!(valve.force(rate, tau) >= valve.breakaway_force(tau));
        prop_assert!(valve.force(rate, tau) >= newtonian_force(rate) * (1.0 - 1e-14));
    }

    /// The slope a valve gives from its force (what the peak location uses instead of a second
    /// solve) is the force's derivative in the rate: within 1e-6 of a central difference over
    /// rates of either sign, 1e-4 .. 10 m/s, and yield stresses 0 .. 100 kPa, for the Bingham
    /// and the Newtonian valve and the square-law orifice. A Herschel-Bulkley fluid, with no
    /// closed form, gives none.
    #[test]
    fn rate_slope_is_the_forces_derivative(
        log_rate in -4.0..1.0_f64, tau in 0.0..1.0e5_f64, negative in proptest::bool::ANY,
    ) {
        let rate = if negative { -1.0 } else { 1.0 } * 10f64.powf(log_rate);
        let (bingham, newtonian) = (mr_valve(), seed_valve(Newtonian::new(0.1).unwrap()));
        let orifice = crate::common::orifice();
        for valve in [&bingham as &dyn Damper, &newtonian, &orifice] {
            let force = valve.force(rate, tau);
            let slope = valve.rate_slope(rate, tau, force).unwrap();
            let d = 1e-6 * rate.abs();
            let central = (valve.force(rate + d, tau) - valve.force(rate - d, tau)) / (2.0 * d);
            prop_assert!(
                (slope - central).abs() <= 1e-6 * slope.abs(),
                "slope {slope} against {central} at {rate} m/s, {tau} Pa"
            );
            prop_assert!(slope > 0.0);
        }
        let hb = seed_valve(HerschelBulkley::new(0.1, 0.8).unwrap());
        prop_assert!(hb.rate_slope(rate, tau, hb.force(rate, tau)).is_none());
    }

    /// Zero yield stress is exactly the Newtonian valve (eq. 3) for any Bingham valve.
    #[test]
    fn zero_yield_is_newtonian(rate in -10.0..10.0_f64) {
        let bingham = mr_valve().force(rate, 0.0);
        let newton = seed_valve(Newtonian::new(0.1).unwrap());
        prop_assert!((bingham - newtonian_force(rate)).abs() <= 1e-13 * newtonian_force(rate).abs());
        prop_assert!((newton.force(rate, 3e4) - bingham).abs() <= 1e-13 * bingham.abs());
    }
}
