//! A piece of the fore-aft motion: a Runge-Kutta step with its dense output (a sliding
//! tyre, whose drag follows the normal load), or the closed form of a free damped oscillator
//! (a rolling tyre, or none on the ground: the motion is then linear with constant
//! coefficients and does not depend on the load).

use super::{Axle, DAMPING_WORK, DRAG_WORK, OMEGA, V, X};
use crate::rk;
use crate::spin_up::SpinUp;

/// One piece of the fore-aft motion, read like a step: its start, size, end and the state at
/// any fraction of it.
#[derive(Debug, Clone)]
pub(super) enum Segment {
    /// A Runge-Kutta step.
    Numeric(rk::Step<6>),
    /// The closed-form motion over `[t0, t0 + h]`.
    Free(Free),
}

impl Segment {
    pub(super) fn t0(&self) -> f64 {
        match self {
            Self::Numeric(s) => s.t0,
            Self::Free(f) => f.t0,
        }
    }

    pub(super) fn h(&self) -> f64 {
        match self {
            Self::Numeric(s) => s.h,
            Self::Free(f) => f.h,
        }
    }

    pub(super) fn t1(&self) -> f64 {
        self.t0() + self.h()
    }

    /// The state at the end.
    pub(super) fn y1(&self) -> Axle {
        match self {
            Self::Numeric(s) => s.y1,
            Self::Free(f) => f.y1,
        }
    }

    /// The state at `t0 + θ h`.
    pub(super) fn interpolate(&self, theta: f64) -> Axle {
        match self {
            Self::Numeric(s) => s.interpolate(theta),
            Self::Free(f) => f.at_fraction(theta),
        }
    }

    /// Component `i` of the state at `t0 + θ h`.
    pub(super) fn interpolate_component(&self, theta: f64, i: usize) -> f64 {
        match self {
            Self::Numeric(s) => s.interpolate_component(theta, i),
            Self::Free(f) => f.at_fraction(theta)[i],
        }
    }

    /// The state at time `t` [s] within the piece.
    pub(super) fn at(&self, t: f64) -> Axle {
        let h = self.h();
        let theta = if h == 0.0 {
            1.0
        } else {
            ((t - self.t0()) / h).clamp(0.0, 1.0)
        };
        self.interpolate(theta)
    }
}

/// The free motion of the axle from `z0` at `t0` over `h`: `M ẍ + c_x ẋ + k_x x = 0`, with
/// `M = m_x + I_w / r_e²` on a rolling tyre (the wheel's spin tied to the axle's motion by
/// `v_s = 0`) and `M = m_x` off the ground (the wheel coasting).
#[derive(Debug, Clone, Copy)]
pub(super) struct Free {
    t0: f64,
    h: f64,
    z0: Axle,
    y1: Axle,
    /// The state at `θ = 1/4, 1/2, 3/4` (the guard's interior checks) and 1 (`y1`), from one
    /// exponential and one sine and cosine by the addition theorems.
    quarters: [Axle; 4],
    motion: Oscillator,
    /// Rolling: the rim's radius r_e [m], `I_w / r_e²` [kg] and V_H [m/s], which tie the wheel
    /// speed and the drag's work to the axle's velocity.
    rolling: Option<(f64, f64, f64)>,
}

impl Free {
    /// The free motion of `model`'s axle from `z0` at `t0` over `h` [s], rolling or in the air.
    pub(super) fn new(model: &SpinUp, rolling: bool, t0: f64, z0: Axle, h: f64) -> Self {
        let r = model.rolling_radius();
        let inertia = model.wheel_inertia() / (r * r);
        let mass = model.mass() + if rolling { inertia } else { 0.0 };
        let mut free = Self {
            t0,
            h,
            z0,
            y1: z0,
            quarters: [z0; 4],
            motion: Oscillator::new(mass, model.stiffness(), model.damping()),
            rolling: rolling.then_some((r, inertia, model.forward_speed())),
        };
        free.fill_quarters();
        free
    }

    /// The same motion over the first `theta` of it.
    pub(super) fn cut(&self, theta: f64) -> Self {
        let mut cut = *self;
        cut.h = theta * self.h;
        cut.fill_quarters();
        cut
    }

    fn fill_quarters(&mut self) {
        let (x0, v0) = (self.z0[X], self.z0[V]);
        let states = self.motion.states(x0, v0, 0.25 * self.h);
        self.quarters = states.map(|(x, v)| self.with_axle(x, v));
        self.y1 = self.quarters[3];
    }

    /// The state at `θ = (k + 1) / 4`, `k` in `0..4`.
    pub(super) fn quarter(&self, k: usize) -> Axle {
        self.quarters[k.min(3)]
    }

    /// The state at the start.
    pub(super) fn start(&self) -> Axle {
        self.z0
    }

    /// The fraction where `ẋ` first reaches zero (an extremum of the deflection), in closed
    /// form for an under-damped motion.
    pub(super) fn velocity_zero(&self) -> Option<f64> {
        self.first_zero(0.0, 1.0)
    }

    /// The fraction where the rate of `k_x x + c_x ẋ` (the rolling drag's) first reaches zero:
    /// `k ẋ + c ẍ = -c ω_n² x + (k - 2 a c) ẋ`.
    pub(super) fn spring_rate_zero(&self, stiffness: f64, damping: f64) -> Option<f64> {
        let (omega2, a) = (self.motion.omega2, self.motion.decay);
        self.first_zero(-damping * omega2, stiffness - 2.0 * a * damping)
    }

    /// The first fraction in `(0, 1]` where `p x + q ẋ` is zero, for an under-damped motion.
    fn first_zero(&self, p: f64, q: f64) -> Option<f64> {
        let tau = self.motion.first_zero(self.z0[X], self.z0[V], p, q)?;
        (self.h > 0.0).then(|| (tau / self.h).clamp(0.0, 1.0))
    }

    /// The state at `t0 + θ h`: the axle in closed form; the wheel speed, the drag's work and
    /// the damping's from it exactly (rolling: `ω r_e = V_H - ẋ` keeps `∫F_x dt = -I_w Δẋ /
    /// r_e²`; the damping takes what the oscillator's energy loses).
    fn at_fraction(&self, theta: f64) -> Axle {
        let (x0, v0) = (self.z0[X], self.z0[V]);
        let (x, v) = self.motion.state(x0, v0, theta * self.h);
        self.with_axle(x, v)
    }

    /// The state with the axle at `(x, ẋ)`.
    fn with_axle(&self, x: f64, v: f64) -> Axle {
        let (x0, v0) = (self.z0[X], self.z0[V]);
        let mut z = self.z0;
        z[X] = x;
        z[V] = v;
        if let Some((r, inertia, forward_speed)) = self.rolling {
            z[OMEGA] = self.z0[OMEGA] - (v - v0) / r;
            z[DRAG_WORK] = self.z0[DRAG_WORK] - forward_speed * inertia * (v - v0);
        }
        z[DAMPING_WORK] =
            self.z0[DAMPING_WORK] + self.motion.energy(x0, v0) - self.motion.energy(x, v);
        z
    }
}

/// A damped linear oscillator `M ẍ + c ẋ + k x = 0`, solved exactly in every regime.
#[derive(Debug, Clone, Copy)]
pub(super) struct Oscillator {
    mass: f64,
    stiffness: f64,
    /// `ω_n² = k / M` [1/s²] and the decay rate `a = c / (2M)` [1/s].
    omega2: f64,
    decay: f64,
    /// `b² = ω_n² - a²`: positive under-damped, negative over-damped.
    b2: f64,
}

impl Oscillator {
    pub(super) fn new(mass: f64, stiffness: f64, damping: f64) -> Self {
        let omega2 = stiffness / mass;
        let decay = 0.5 * damping / mass;
        Self {
            mass,
            stiffness,
            omega2,
            decay,
            b2: omega2 - decay * decay,
        }
    }

    /// The natural frequency `ω_n` [rad/s].
    pub(super) fn natural_frequency(&self) -> f64 {
        self.omega2.sqrt()
    }

    /// `½ M ẋ² + ½ k x²` [J].
    pub(super) fn energy(&self, x: f64, v: f64) -> f64 {
        0.5 * (self.mass * v * v + self.stiffness * x * x)
    }

    /// `(x, ẋ)` at `τ, 2τ, 3τ, 4τ` [s] after `(x0, v0)`: [`Oscillator::state`] at the first,
    /// the rest by the addition theorems (a few ulps from the direct evaluation).
    pub(super) fn states(&self, x0: f64, v0: f64, tau: f64) -> [(f64, f64); 4] {
        let a = self.decay;
        let mut out = [(x0, v0); 4];
        if self.b2 > 0.0 {
            let b = self.b2.sqrt();
            let e1 = (-a * tau).exp();
            let (s1, c1) = (b * tau).sin_cos();
            let (mut e, mut s, mut c) = (e1, s1, c1);
            for slot in &mut out {
                let (ec, es) = (e * c, e * s / b);
                *slot = (
                    x0 * (ec + a * es) + v0 * es,
                    v0 * (ec - a * es) - self.omega2 * x0 * es,
                );
                (s, c) = (s * c1 + c * s1, c * c1 - s * s1);
                e *= e1;
            }
        } else {
            for (k, slot) in out.iter_mut().enumerate() {
                *slot = self.state(x0, v0, (k + 1) as f64 * tau);
            }
        }
        out
    }

    /// The first time `τ > 0` [s] where `p x + q ẋ` is zero on the motion from `(x0, v0)`, if
    /// it is under-damped: there `p x + q ẋ = e^{-aτ} (P cos bτ + Q sin bτ) = e^{-aτ} R cos(bτ
    /// - δ)`, zero at `bτ = δ + π/2 (mod π)`.
    pub(super) fn first_zero(&self, x0: f64, v0: f64, p: f64, q: f64) -> Option<f64> {
        if self.b2 <= 0.0 {
            return None;
        }
        let (a, b) = (self.decay, self.b2.sqrt());
        let big_p = p * x0 + q * v0;
        let big_q = (p * (v0 + a * x0) - q * (a * v0 + self.omega2 * x0)) / b;
        let pi = std::f64::consts::PI;
        let mut phase = (big_q.atan2(big_p) + 0.5 * pi).rem_euclid(pi);
        if phase == 0.0 {
            // Zero at the start: the next one.
            phase = pi;
        }
        Some(phase / b)
    }

    /// `(x, ẋ)` a time `tau` [s] after `(x0, v0)`: `e^{-aτ} [x0 (C + a S) + v0 S]` and
    /// `e^{-aτ} [v0 (C - a S) - ω_n² x0 S]`, with `C = cos bτ`, `S = sin(bτ)/b` (their
    /// hyperbolic forms over-damped, written as two decaying exponentials so that nothing
    /// overflows).
    pub(super) fn state(&self, x0: f64, v0: f64, tau: f64) -> (f64, f64) {
        let a = self.decay;
        // e^{-aτ} C and e^{-aτ} S.
        let (ec, es) = if self.b2 > 0.0 {
            let b = self.b2.sqrt();
            let e = (-a * tau).exp();
            let (sin, cos) = (b * tau).sin_cos();
            (e * cos, e * sin / b)
        } else if self.b2 < 0.0 {
            let beta = (-self.b2).sqrt();
            // The slow root without cancellation: a - β = ω_n² / (a + β).
            let slow = (-self.omega2 / (a + beta) * tau).exp();
            let fast = (-(a + beta) * tau).exp();
            (0.5 * (slow + fast), 0.5 * (slow - fast) / beta)
        } else {
            let e = (-a * tau).exp();
            (e, e * tau)
        };
        (
            x0 * (ec + a * es) + v0 * es,
            v0 * (ec - a * es) - self.omega2 * x0 * es,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The oscillator against a fine RK4 integration in each regime.
    #[test]
    fn the_closed_form_is_the_oscillators_motion_in_every_regime() {
        for damping in [0.0, 50.0, 2.0 * (4e5_f64 * 20.0).sqrt(), 2e5] {
            let o = Oscillator::new(20.0, 4e5, damping);
            let (mut x, mut v) = (0.01, -0.3);
            let f = |x: f64, v: f64| (v, -(4e5 * x + damping * v) / 20.0);
            let h = 1e-6;
            for _ in 0..20_000 {
                let k1 = f(x, v);
                let k2 = f(x + 0.5 * h * k1.0, v + 0.5 * h * k1.1);
                let k3 = f(x + 0.5 * h * k2.0, v + 0.5 * h * k2.1);
                let k4 = f(x + h * k3.0, v + h * k3.1);
                x += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
                v += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            }
            let (xc, vc) = o.state(0.01, -0.3, 0.02);
            assert_relative_eq!(xc, x, epsilon = 1e-12, max_relative = 1e-9);
            assert_relative_eq!(vc, v, epsilon = 1e-10, max_relative = 1e-9);
        }
    }

    #[test]
    fn the_quarter_points_are_the_closed_form_at_them() {
        for damping in [0.0, 500.0, 2e5] {
            let o = Oscillator::new(20.0, 4e5, damping);
            for (k, (x, v)) in o.states(0.01, -0.3, 0.002).into_iter().enumerate() {
                let (xd, vd) = o.state(0.01, -0.3, (k + 1) as f64 * 0.002);
                assert_relative_eq!(x, xd, epsilon = 1e-16, max_relative = 1e-13);
                assert_relative_eq!(v, vd, epsilon = 1e-14, max_relative = 1e-13);
            }
        }
    }

    #[test]
    fn the_first_zero_of_a_combination_is_where_it_changes_sign() {
        let o = Oscillator::new(20.0, 4e5, 300.0);
        for (p, q) in [
            (0.0, 1.0),
            (-300.0 * 2e4, 4e5 - 300.0 * 300.0 / 20.0),
            (1.0, 0.0),
        ] {
            let l = |t: f64| {
                let (x, v) = o.state(0.01, -0.3, t);
                p * x + q * v
            };
            let tau = o.first_zero(0.01, -0.3, p, q).unwrap();
            assert!(l(tau).abs() <= 1e-9 * l(0.0).abs().max(1e-9), "{}", l(tau));
            // No earlier sign change.
            let positive = l(0.0) > 0.0;
            assert!((1..100).all(|i| (l(tau * f64::from(i) / 100.0) > 0.0) == positive));
        }
    }

    #[test]
    fn a_strongly_overdamped_axle_creeps_without_overflow() {
        let o = Oscillator::new(1e-3, 1.0, 1e8);
        let (x, v) = o.state(1.0, 0.0, 100.0);
        assert!(x.is_finite() && v.is_finite() && x > 0.0 && x < 1.0);
    }
}
