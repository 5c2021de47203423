//! The control laws: each maps a measurement to a yield-stress command in `[0, τ_max]`.

use roots::{SimpleConvergency, find_root_brent};
use touchdown_core::{
    Control, Damper, GasSpring, Measurement, ParamError, check_non_negative, check_positive,
};

use crate::surfaces::{Quantity, jumps_near};

/// The field off: zero yield stress throughout.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Off;

impl Control for Off {
    fn yield_stress(&self, _measurement: &Measurement) -> f64 {
        0.0
    }

    fn constant(&self) -> Option<f64> {
        Some(0.0)
    }
}

/// A constant yield stress for the whole landing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constant {
    yield_stress: f64,
}

impl Constant {
    /// Apply `yield_stress` [Pa] (finite, non-negative) throughout.
    pub fn new(yield_stress: f64) -> Result<Self, ParamError> {
        Ok(Self {
            yield_stress: check_non_negative("yield stress", yield_stress)?,
        })
    }
}

impl Control for Constant {
    fn yield_stress(&self, _measurement: &Measurement) -> f64 {
        self.yield_stress
    }

    fn constant(&self) -> Option<f64> {
        Some(self.yield_stress)
    }
}

/// How a hook law turns its wanted force into a command.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Switching {
    /// `τ_max` when the wanted force can be produced, 0 otherwise (blended for the hybrid).
    OnOff,
    /// The yield stress whose valve force equals the wanted force, capped at `τ_max`.
    Continuous,
}

/// Skyhook, groundhook and their hybrid: `α` weights the skyhook part (1: skyhook, 0:
/// groundhook), `gain` c [N·s/m] scales the wanted force.
#[derive(Debug, Clone, PartialEq)]
pub struct Hook<D> {
    damper: D,
    gain: f64,
    alpha: f64,
    max_yield_stress: f64,
    switching: Switching,
}

impl<D: Damper> Hook<D> {
    /// The hybrid law with skyhook weight `alpha` in [0, 1], `gain` c [N·s/m] (>= 0),
    /// `max_yield_stress` τ_max [Pa] (> 0), acting on `damper` (the strut's valve, for the
    /// continuous inversion).
    pub fn hybrid(
        damper: D,
        gain: f64,
        alpha: f64,
        max_yield_stress: f64,
        switching: Switching,
    ) -> Result<Self, ParamError> {
        let alpha = check_non_negative("alpha", alpha)?;
        if alpha > 1.0 {
            return Err(ParamError::AboveLimit {
                name: "alpha",
                value: alpha,
                limit: 1.0,
                reason: "a weight",
            });
        }
        Ok(Self {
            damper,
            gain: check_non_negative("gain", gain)?,
            alpha,
            max_yield_stress: check_positive("maximum yield stress", max_yield_stress)?,
            switching,
        })
    }

    /// Skyhook: a damper between the sprung mass and the sky.
    pub fn skyhook(
        damper: D,
        gain: f64,
        max_yield_stress: f64,
        switching: Switching,
    ) -> Result<Self, ParamError> {
        Self::hybrid(damper, gain, 1.0, max_yield_stress, switching)
    }

    /// Groundhook: a damper between the unsprung mass and the ground.
    pub fn groundhook(
        damper: D,
        gain: f64,
        max_yield_stress: f64,
        switching: Switching,
    ) -> Result<Self, ParamError> {
        Self::hybrid(damper, gain, 0.0, max_yield_stress, switching)
    }
}

impl<D: Damper> Control for Hook<D> {
    fn yield_stress(&self, m: &Measurement) -> f64 {
        let rate = m.stroke_rate;
        // The strut pushes the upper mass up and the lower mass down along ṡ: it can oppose
        // v_u when v_u ṡ > 0, and v_l when v_l ṡ < 0.
        let sky = m.upper_velocity * rate > 0.0;
        let ground = m.lower_velocity * rate < 0.0;
        let (a, b) = (self.alpha, 1.0 - self.alpha);
        match self.switching {
            Switching::OnOff => {
                let on = a * f64::from(u8::from(sky)) + b * f64::from(u8::from(ground));
                self.max_yield_stress * on
            }
            Switching::Continuous => {
                let wanted = self.gain
                    * (a * if sky { m.upper_velocity.abs() } else { 0.0 }
                        + b * if ground { m.lower_velocity.abs() } else { 0.0 });
                if wanted > 0.0 {
                    yield_stress_for(&self.damper, rate, wanted, self.max_yield_stress)
                } else {
                    0.0
                }
            }
        }
    }

    fn decided_within(&self, m: &Measurement, resolution: &Measurement) -> bool {
        // The signs of v_u ṡ and v_l ṡ switch each part on and off.
        let surfaces = [
            (Quantity::StrokeRate, 0.0),
            (Quantity::UpperVelocity, 0.0),
            (Quantity::LowerVelocity, 0.0),
        ];
        let command = |p: &Measurement| self.yield_stress(p);
        jumps_near(command, m, resolution, &surfaces, self.max_yield_stress)
    }
}

/// Force targeting: the constant strut force that stops the sink within the remaining stroke.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceTarget<D, G> {
    damper: D,
    gas: G,
    upper_mass: f64,
    net_weight: f64,
    margin: f64,
    max_yield_stress: f64,
}

impl<D: Damper, G: GasSpring> ForceTarget<D, G> {
    /// The law for a strut of `damper` and `gas`, a sprung mass `upper_mass` [kg] of weight
    /// under `gravity` [m/s²] with an assumed lift of `lift_ratio` λ of it (so a net weight
    /// `(1 - λ) m_u g`), keeping `margin` [m] of stroke in reserve, capped at
    /// `max_yield_stress` [Pa].
    pub fn new(
        damper: D,
        gas: G,
        upper_mass: f64,
        gravity: f64,
        lift_ratio: f64,
        margin: f64,
        max_yield_stress: f64,
    ) -> Result<Self, ParamError> {
        let upper_mass = check_positive("upper mass", upper_mass)?;
        let gravity = check_positive("gravity", gravity)?;
        let lift_ratio = check_non_negative("assumed lift ratio", lift_ratio)?;
        let margin = check_non_negative("stroke margin", margin)?;
        if margin >= gas.stroke_limit() {
            return Err(ParamError::AboveLimit {
                name: "stroke margin",
                value: margin,
                limit: gas.stroke_limit(),
                reason: "the total stroke",
            });
        }
        Ok(Self {
            damper,
            gas,
            upper_mass,
            net_weight: (1.0 - lift_ratio) * upper_mass * gravity,
            margin,
            max_yield_stress: check_positive("maximum yield stress", max_yield_stress)?,
        })
    }

    /// The strut force [N] the law aims at in this state (while sinking): the least
    /// constant force `F*` that stops the sprung mass within the stroke left,
    /// `F* (s_e - s) = ½ m_u v_u² + W_net (s_e - s)`, and that a valve can hold, which needs
    /// `F* >= F_g(s_e)` at the stroke `s_e` where it stops (the valve can only add to the gas
    /// force). With the whole stroke, `s_e = S_tot - margin`; where the gas spring there
    /// exceeds that force, the plan stops earlier, at the `s_e` where `F* = F_g(s_e)`.
    pub fn target_force(&self, m: &Measurement) -> f64 {
        let end = self.gas.stroke_limit() - self.margin;
        let kinetic = 0.5 * self.upper_mass * m.upper_velocity * m.upper_velocity;
        let force_to_stop_at = |s_e: f64| kinetic / (s_e - m.stroke) + self.net_weight;
        let full = force_to_stop_at(end);
        if full >= self.gas.force(end) || kinetic <= 0.0 {
            return full;
        }
        // `force_to_stop_at` falls and the gas force rises with s_e: one crossing in (s, end).
        let excess = |s_e: f64| force_to_stop_at(s_e) - self.gas.force(s_e);
        let (mut lo, mut hi) = (m.stroke, end);
        for _ in 0..STOP_SEARCH_ITERATIONS {
            let mid = 0.5 * (lo + hi);
            if excess(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        self.gas.force(hi)
    }
}

impl<D: Damper, G: GasSpring> Control for ForceTarget<D, G> {
    fn yield_stress(&self, m: &Measurement) -> f64 {
        let remaining = self.gas.stroke_limit() - self.margin - m.stroke;
        if m.stroke_rate < 0.0 || remaining <= 0.0 {
            // Extending (damp the rebound) or out of stroke (all it has).
            return self.max_yield_stress;
        }
        if m.upper_velocity <= 0.0 {
            // The sprung mass has stopped while the strut still compresses (the wheel rising
            // under it): the plan is done, and any field would only add load.
            return 0.0;
        }
        let hydraulic = self.target_force(m) - self.gas.force(m.stroke);
        if hydraulic <= 0.0 {
            return 0.0;
        }
        yield_stress_for(
            &self.damper,
            m.stroke_rate.max(0.0),
            hydraulic,
            self.max_yield_stress,
        )
    }

    fn decided_within(&self, m: &Measurement, resolution: &Measurement) -> bool {
        // Extending or not, out of stroke or not, the sprung mass stopped or not.
        let end = self.gas.stroke_limit() - self.margin;
        let surfaces = [
            (Quantity::StrokeRate, 0.0),
            (Quantity::Stroke, end),
            (Quantity::UpperVelocity, 0.0),
        ];
        let command = |p: &Measurement| self.yield_stress(p);
        jumps_near(command, m, resolution, &surfaces, self.max_yield_stress)
    }
}

/// Bisections of the stroke at which a feasible constant-force plan stops: 2^-48 of the stroke
/// left, far below any stroke the integration resolves.
const STOP_SEARCH_ITERATIONS: usize = 48;

/// Relative tolerance of the valve-law inversion, on yield stress.
const INVERSION_RTOL: f64 = 1e-10;

/// The yield stress in `[0, max]` [Pa] at which `damper` gives a force of magnitude `force`
/// [N] at stroke rate `rate` [m/s] (at rest: the breakaway force); the nearest end when the
/// force is out of reach. The valve force grows with yield stress, so the root is unique;
/// found by Brent's method (`roots`), bisection as the fallback.
pub fn yield_stress_for<D: Damper>(damper: &D, rate: f64, force: f64, max: f64) -> f64 {
    let magnitude = |tau: f64| {
        if rate == 0.0 {
            damper.breakaway_force(tau)
        } else {
            damper.force(rate, tau).abs()
        }
    };
    let target = force.abs();
    // Also catches a NaN target.
    if target.partial_cmp(&magnitude(0.0)) != Some(std::cmp::Ordering::Greater) {
        return 0.0;
    }
    if target >= magnitude(max) {
        return max;
    }
    let residual = |tau: f64| magnitude(tau) - target;
    let mut conv = SimpleConvergency {
        eps: INVERSION_RTOL * max,
        max_iter: 100,
    };
    find_root_brent(0.0, max, residual, &mut conv)
        .unwrap_or_else(|_| {
            let (mut lo, mut hi) = (0.0, max);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if residual(mid) < 0.0 {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            0.5 * (lo + hi)
        })
        .clamp(0.0, max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A Bingham-like test damper: `F = c ṡ + sign(ṡ) k τ`, breakaway `k τ`.
    #[derive(Debug, Clone)]
    struct Plastic;
    impl Damper for Plastic {
        fn force(&self, rate: f64, tau: f64) -> f64 {
            200.0 * rate + (0.1 * tau).copysign(rate)
        }
        fn breakaway_force(&self, tau: f64) -> f64 {
            0.1 * tau
        }
    }

    /// A linear gas spring over 0.3 m.
    #[derive(Debug, Clone)]
    struct Spring;
    impl GasSpring for Spring {
        fn force(&self, s: f64) -> f64 {
            1.0e4 + 5.0e4 * s
        }
        fn stiffness(&self, _s: f64) -> f64 {
            5.0e4
        }
        fn energy(&self, s: f64) -> f64 {
            1.0e4 * s + 2.5e4 * s * s
        }
        fn stroke_limit(&self) -> f64 {
            0.3
        }
    }

    fn m(v_u: f64, v_l: f64, rate: f64) -> Measurement {
        Measurement {
            stroke_rate: rate,
            upper_velocity: v_u,
            lower_velocity: v_l,
            ..Measurement::default()
        }
    }

    #[test]
    fn constant_and_off() {
        let any = m(3.0, 1.0, 2.0);
        assert_eq!(
            Constant::new(1.0e4).unwrap().yield_stress(&any).to_bits(),
            1.0e4_f64.to_bits()
        );
        assert_eq!(Off.yield_stress(&any).to_bits(), 0.0_f64.to_bits());
        assert!(Constant::new(-1.0).is_err());
        assert!(Constant::new(f64::NAN).is_err());
    }

    #[test]
    fn skyhook_on_off_acts_only_when_it_can_oppose_the_sprung_velocity() {
        let law = Hook::skyhook(Plastic, 1e4, 5e4, Switching::OnOff).unwrap();
        assert_eq!(
            law.yield_stress(&m(2.0, 1.0, 1.0)).to_bits(),
            5e4_f64.to_bits()
        ); // sinking, compressing
        assert_eq!(
            law.yield_stress(&m(-2.0, -1.0, -1.0)).to_bits(),
            5e4_f64.to_bits()
        ); // rising, extending
        assert_eq!(
            law.yield_stress(&m(2.0, 3.0, -1.0)).to_bits(),
            0.0_f64.to_bits()
        ); // sinking, extending
        assert_eq!(
            law.yield_stress(&m(-1.0, -3.0, 2.0)).to_bits(),
            0.0_f64.to_bits()
        ); // rising, compressing
    }

    #[test]
    fn groundhook_and_hybrid_rules() {
        let g = Hook::groundhook(Plastic, 1e4, 5e4, Switching::OnOff).unwrap();
        assert_eq!(
            g.yield_stress(&m(0.0, -1.0, 1.0)).to_bits(),
            5e4_f64.to_bits()
        ); // wheel up, compressing
        assert_eq!(
            g.yield_stress(&m(0.0, 1.0, 1.0)).to_bits(),
            0.0_f64.to_bits()
        );
        let h = Hook::hybrid(Plastic, 1e4, 0.25, 4e4, Switching::OnOff).unwrap();
        // Sky on, ground off: α τ_max; both on: τ_max.
        assert!((h.yield_stress(&m(1.0, 1.0, 1.0)) - 1e4).abs() < 1e-9);
        assert!((h.yield_stress(&m(1.0, -1.0, 1.0)) - 4e4).abs() < 1e-9);
        assert!(Hook::hybrid(Plastic, 1e4, 1.5, 4e4, Switching::OnOff).is_err());
    }

    #[test]
    fn continuous_hook_produces_the_wanted_force() {
        let law = Hook::skyhook(Plastic, 2.0e3, 1.0e5, Switching::Continuous).unwrap();
        let meas = m(1.5, 0.5, 1.0);
        let tau = law.yield_stress(&meas);
        // Wanted c v_u = 3000 N from F = 200 ṡ + 0.1 τ: τ = 28 000 Pa.
        assert!((tau - 28_000.0).abs() < 1e-3, "{tau}");
        assert!((Plastic.force(1.0, tau) - 3000.0).abs() < 1e-6);
        // Out of reach: capped; below the passive force: zero.
        let strong = Hook::skyhook(Plastic, 1.0e6, 1.0e5, Switching::Continuous).unwrap();
        assert_eq!(strong.yield_stress(&meas).to_bits(), 1.0e5_f64.to_bits());
        let weak = Hook::skyhook(Plastic, 10.0, 1.0e5, Switching::Continuous).unwrap();
        assert_eq!(weak.yield_stress(&meas).to_bits(), 0.0_f64.to_bits());
    }

    /// The resolution of a study at rtol 1e-5: the stroke to 3e-5 m, the speeds to 1e-4 m/s.
    fn resolution() -> Measurement {
        Measurement {
            stroke: 3e-5,
            upper_velocity: 1e-4,
            lower_velocity: 1e-4,
            ..Measurement::default()
        }
    }

    #[test]
    fn force_target_parked_at_its_margin_with_the_mass_rising_is_undecided() {
        // Out of stroke at 0.28 m it holds the field; just short of it, with the sprung mass
        // already rising, it releases it: a stroke within the resolution decides which.
        let law = ForceTarget::new(Plastic, Spring, 1000.0, 10.0, 0.0, 0.02, 1.0e6).unwrap();
        let parked = |stroke: f64, v_u: f64| Measurement {
            stroke,
            ..m(v_u, v_u, 0.0)
        };
        assert!(law.decided_within(&parked(0.28 - 5e-7, -0.01), &resolution()));
        assert!(law.decided_within(&parked(0.28 + 5e-7, -0.01), &resolution()));
        // Far from the margin, or sinking (it holds the field on either side): decided.
        assert!(!law.decided_within(&parked(0.27, -0.01), &resolution()));
        assert!(!law.decided_within(&parked(0.28 - 5e-7, 0.5), &resolution()));
        // An exact stroke decides it whatever it is.
        let exact = Measurement {
            stroke: 0.0,
            ..resolution()
        };
        assert!(!law.decided_within(&parked(0.28 - 5e-7, -0.01), &exact));
    }

    #[test]
    fn on_off_skyhook_is_undecided_only_where_the_sprung_velocity_is_unresolved() {
        let law = Hook::skyhook(Plastic, 1e4, 5e4, Switching::OnOff).unwrap();
        assert!(law.decided_within(&m(5e-5, 1.0, 1.0), &resolution()));
        assert!(!law.decided_within(&m(0.5, 1.0, 1.0), &resolution()));
        // The groundhook ignores the sprung mass: its sign decides nothing there.
        let ground = Hook::groundhook(Plastic, 1e4, 5e4, Switching::OnOff).unwrap();
        assert!(!ground.decided_within(&m(5e-5, 1.0, 1.0), &resolution()));
        assert!(ground.decided_within(&m(1.0, -5e-5, 1.0), &resolution()));
    }

    #[test]
    fn force_target_aims_at_the_energy_over_the_remaining_stroke() {
        let law = ForceTarget::new(Plastic, Spring, 1000.0, 10.0, 1.0, 0.0, 1.0e6).unwrap();
        let meas = Measurement {
            stroke: 0.1,
            stroke_rate: 2.0,
            upper_velocity: 2.0,
            ..Measurement::default()
        };
        // Over the whole stroke F* would be ½ 1000 · 4 / 0.2 = 10 000 N (lift = weight), but the
        // gas spring reaches 25 000 N at its end: the valve cannot hold a force below it. The
        // plan stops where 2000 J / (s_e - 0.1) = F_g(s_e) = 1e4 + 5e4 s_e, the root of
        // s_e² + 0.1 s_e - 0.06 = 0: s_e = 0.2, F* = F_g(0.2) = 20 000 N.
        assert!((law.target_force(&meas) - 20_000.0).abs() < 1e-6);
        // Hydraulic 20 000 - F_g(0.1) = 5 000 N = 200 · 2 + 0.1 τ -> τ = 46 000 Pa.
        let tau = law.yield_stress(&meas);
        assert!((tau - 46_000.0).abs() < 1e-2, "{tau}");
        // A slow sink (0.5 m/s: the plan stops at s_e = 0.10811, F* = 15 406 N) on a stroke
        // rate of 3 m/s, whose viscous 600 N already exceeds the 406 N wanted: no field.
        let slow = Measurement {
            upper_velocity: 0.5,
            stroke_rate: 3.0,
            ..meas
        };
        assert_eq!(law.yield_stress(&slow).to_bits(), 0.0_f64.to_bits());
        let fast = Measurement {
            upper_velocity: 4.0,
            ..meas
        };
        // F* = 40 000 N over the whole stroke, above F_g(0.3): hydraulic 25 000 N = 200 · 2 + 0.1 τ
        // -> τ = 246 000 Pa.
        let tau = law.yield_stress(&fast);
        assert!((tau - 246_000.0).abs() < 1e-2, "{tau}");
        // The sprung mass rising while the strut still compresses (the wheel rising faster):
        // the plan is done and no field is added.
        let rising = Measurement {
            upper_velocity: -0.5,
            ..meas
        };
        assert_eq!(law.yield_stress(&rising).to_bits(), 0.0_f64.to_bits());
        // Extending: full field to damp the rebound.
        let rebound = Measurement {
            stroke_rate: -0.5,
            ..rising
        };
        assert_eq!(law.yield_stress(&rebound).to_bits(), 1.0e6_f64.to_bits());
        assert!(ForceTarget::new(Plastic, Spring, 1000.0, 10.0, 1.0, 0.3, 1.0e6).is_err());
    }

    proptest! {
        /// Every law's command stays in [0, τ_max] over velocities ±6 m/s, rates ±6 m/s, strokes
        /// over the whole range (and beyond the margin).
        #[test]
        fn commands_stay_in_range(v_u in -6.0..6.0_f64, v_l in -6.0..6.0_f64, rate in -6.0..6.0_f64, s in 0.0..0.3_f64) {
            let tau_max = 4.4e4;
            let meas = Measurement { stroke: s, stroke_rate: rate, upper_velocity: v_u, lower_velocity: v_l, time: 0.1 };
            let laws: Vec<Box<dyn Control>> = vec![
                Box::new(Hook::skyhook(Plastic, 5e3, tau_max, Switching::OnOff).unwrap()),
                Box::new(Hook::skyhook(Plastic, 5e3, tau_max, Switching::Continuous).unwrap()),
                Box::new(Hook::groundhook(Plastic, 5e3, tau_max, Switching::Continuous).unwrap()),
                Box::new(Hook::hybrid(Plastic, 5e3, 0.4, tau_max, Switching::Continuous).unwrap()),
                Box::new(Hook::hybrid(Plastic, 5e3, 0.4, tau_max, Switching::OnOff).unwrap()),
                Box::new(ForceTarget::new(Plastic, Spring, 1000.0, 9.81, 1.0, 0.01, tau_max).unwrap()),
            ];
            for law in &laws {
                let tau = law.yield_stress(&meas);
                prop_assert!((0.0..=tau_max).contains(&tau), "{tau}");
            }
        }

        /// The inversion hits the force wherever it is reachable.
        #[test]
        fn inversion_is_exact(rate in 0.01..5.0_f64, frac in 0.0..1.0_f64) {
            let max = 1.0e5;
            let (lo, hi) = (Plastic.force(rate, 0.0), Plastic.force(rate, max));
            let target = lo + frac * (hi - lo);
            let tau = yield_stress_for(&Plastic, rate, target, max);
            prop_assert!((Plastic.force(rate, tau) - target).abs() <= 1e-6 * target);
        }
    }
}
