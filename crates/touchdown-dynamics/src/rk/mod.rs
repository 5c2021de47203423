//! Single-step kernels and what they share: a trial step's state, derivative, error and dense
//! output ([`Step`]), how its error is measured ([`Tolerance`]) and the step-size control across
//! trials ([`Controller`]).
//!
//! Two kernels: Tsitouras 5(4) ([`step`]), explicit, for every gear; and the additive pair
//! ARK5(4)8L[2]SA ([`imex::step`]), explicit in the motion and implicit in a damper's internal
//! states, for a gear whose damper has them (their pre-yield relaxation is stiff).
//!
//! A kernel takes one trial step and reports its error norm; the caller owns step-size
//! control and the loop, because the hybrid driver must cut steps at events, redo them, and
//! switch vector fields between steps.

use nalgebra::SVector;

mod control;
pub mod imex;
mod tsitouras;

pub use control::{Controller, step_factor};
pub use tsitouras::{ERROR_ORDER, EVALUATIONS, step, step_estimating_stiffness, step_marking_end};

/// One completed trial step: the new state, its derivative (first stage of the next step),
/// the scaled error norm (accept when `<= 1`), and the dense-output polynomial.
#[derive(Debug, Clone)]
pub struct Step<const N: usize> {
    /// Start time [s].
    pub t0: f64,
    /// Step size [s].
    pub h: f64,
    /// State at `t0 + h`.
    pub y1: SVector<f64, N>,
    /// Derivative at `t0 + h`.
    pub f1: SVector<f64, N>,
    /// RMS error norm relative to the tolerances.
    pub error: f64,
    /// An estimate of a Jacobian's spectral radius [1/s], what the step's stiffness is judged
    /// by: Tsitouras's from its last two stages ([`step_estimating_stiffness`]), the additive
    /// kernel's of its stiff components' Newton Jacobian ([`imex::step`]); NaN where neither.
    pub stiffness: f64,
    /// The interpolant's coefficients of `θ⁰ … θ⁴`.
    dense: [SVector<f64, N>; 5],
}

impl<const N: usize> Step<N> {
    /// End time [s].
    pub fn t1(&self) -> f64 {
        self.t0 + self.h
    }

    /// State at `t0`.
    pub fn start(&self) -> &SVector<f64, N> {
        &self.dense[0]
    }

    /// The step from `(t0, y0)` with derivative `f0` to `y1` with `f1` and the error norm
    /// `error`, its dense output the cubic Hermite interpolant of its ends.
    #[allow(clippy::too_many_arguments)]
    fn hermite(
        t0: f64,
        h: f64,
        y0: &SVector<f64, N>,
        f0: &SVector<f64, N>,
        y1: SVector<f64, N>,
        f1: SVector<f64, N>,
        error: f64,
    ) -> Self {
        let rise = y1 - y0;
        let p1 = f0 * h;
        let p2 = rise * 3.0 - (f0 * 2.0 + f1) * h;
        let p3 = rise * -2.0 + (f0 + f1) * h;
        // Zero but for rounding: it brings the interpolant to `y1` exactly.
        let p4 = rise - p1 - p2 - p3;
        Self {
            t0,
            h,
            y1,
            f1,
            error,
            stiffness: f64::NAN,
            dense: [*y0, p1, p2, p3, p4],
        }
    }

    /// Dense output at `t0 + θ h`, `θ ∈ [0, 1]`: 4th order for a Tsitouras step, 3rd for an
    /// additive one.
    pub fn interpolate(&self, theta: f64) -> SVector<f64, N> {
        let [p0, p1, p2, p3, p4] = &self.dense;
        p0 + (p1 + (p2 + (p3 + p4 * theta) * theta) * theta) * theta
    }

    /// The first `M` components of the dense output at `t0 + θ h` (the motion, where the rest
    /// are integrals a caller does not need there).
    #[inline]
    pub fn interpolate_head<const M: usize>(&self, theta: f64) -> SVector<f64, M> {
        const { assert!(M <= N, "a head of at most the whole state") };
        let [p0, p1, p2, p3, p4] = self.dense.each_ref().map(head::<N, M>);
        p0 + (p1 + (p2 + (p3 + p4 * theta) * theta) * theta) * theta
    }

    /// Component `i` of the dense output at `t0 + θ h`: one polynomial of [`Step::interpolate`].
    #[inline]
    pub fn interpolate_component(&self, theta: f64, i: usize) -> f64 {
        let [p0, p1, p2, p3, p4] = &self.dense;
        p0[i] + (p1[i] + (p2[i] + (p3[i] + p4[i] * theta) * theta) * theta) * theta
    }

    /// Dense output at time `t` [s] within the step.
    pub fn at(&self, t: f64) -> SVector<f64, N> {
        let theta = if self.h == 0.0 {
            1.0
        } else {
            ((t - self.t0) / self.h).clamp(0.0, 1.0)
        };
        self.interpolate(theta)
    }
}

/// How a trial step's error is measured: component `i` against `atol[i] + rtol m_i`, where
/// `m_i` is the larger magnitude at the step's two ends of component `i` and of the component it
/// shares its scale with (itself unless [`Tolerance::shared`] says otherwise).
///
/// Two components that measure one kind of quantity of one motion (the two masses' velocities)
/// share their scale, so that one of them passing through zero does not shrink its error scale
/// to `atol` while the other still moves: the wheel's velocity crossing zero in its hop would
/// otherwise hold the steps to a fraction of what the motion needs. A component with an
/// infinite `atol[i]` is integrated but left out of the norm (an integral that no step decision
/// should depend on).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance<const N: usize> {
    rtol: f64,
    atol: SVector<f64, N>,
    /// The component each one takes the larger magnitude with (itself for its own).
    partner: [usize; N],
    /// The number of components in the norm, those of finite `atol`.
    controlled: f64,
}

impl<const N: usize> Tolerance<N> {
    /// Every component scaled by its own magnitude (Hairer's `atol + rtol max(|y0|, |y1|)`).
    pub fn componentwise(rtol: f64, atol: SVector<f64, N>) -> Self {
        let controlled = atol.iter().filter(|a| **a < f64::INFINITY).count().max(1);
        Self {
            rtol,
            atol,
            partner: std::array::from_fn(|i| i),
            controlled: controlled as f64,
        }
    }

    /// Components `i` and `j` scaled by the larger of their magnitudes; indices out of range
    /// change nothing.
    pub fn shared(mut self, i: usize, j: usize) -> Self {
        if i < N && j < N {
            self.partner[i] = j;
            self.partner[j] = i;
        }
        self
    }

    /// Component `i`'s absolute tolerance, now `atol` (an index out of range changes
    /// nothing): a component whose representation changes mid-run.
    pub fn set_atol(&mut self, i: usize, atol: f64) {
        if i < N {
            self.atol[i] = atol;
        }
    }

    /// Component `i`'s error scale at magnitude `y` [its unit]: `atol[i] + rtol |y|`.
    pub fn scale(&self, i: usize, y: f64) -> f64 {
        self.atol[i] + self.rtol * y.abs()
    }

    /// The RMS of the error `err` over the controlled components, scaled at the ends `y0`, `y1`.
    fn norm(&self, err: &SVector<f64, N>, y0: &SVector<f64, N>, y1: &SVector<f64, N>) -> f64 {
        // Plain comparisons rather than `f64::max`: a NaN end counts as no magnitude (its error
        // is NaN and rejects the step anyway), and the loops stay a few instructions.
        let larger = |a: f64, b: f64| if a > b { a } else { b };
        let magnitude: [f64; N] = std::array::from_fn(|i| larger(y0[i].abs(), y1[i].abs()));
        let mut sum = 0.0;
        for i in 0..N {
            // A component of infinite tolerance rides along uncontrolled.
            if self.atol[i] < f64::INFINITY {
                let m = larger(magnitude[i], magnitude[self.partner[i]]);
                let q = err[i] / (self.atol[i] + self.rtol * m);
                sum += q * q;
            }
        }
        (sum / self.controlled).sqrt()
    }
}

/// The first `M` components of `v`, copied element by element from its array (a view's
/// `into_owned` goes through a generic iterator, several times the cost for a wide head).
#[inline(always)]
pub fn head<const N: usize, const M: usize>(v: &SVector<f64, N>) -> SVector<f64, M> {
    const { assert!(M <= N, "a head of at most the whole vector") };
    let a: [f64; N] = (*v).into();
    SVector::from(std::array::from_fn(|i| a[i]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::Vector2;

    #[test]
    fn shared_components_take_the_larger_magnitude() {
        // y = (sin t, 3 cos t) over a step across t = π: the first component passes through
        // zero, where its own scale is about atol; shared, it is measured against the second.
        let mut f = |t: f64, _y: &Vector2<f64>| Vector2::new(t.cos(), -3.0 * t.sin());
        let (t0, h) = (std::f64::consts::PI - 0.02, 0.04);
        let y0 = Vector2::new(t0.sin(), 3.0 * t0.cos());
        let f0 = f(t0, &y0);
        let own_scale = Tolerance::componentwise(1e-6, Vector2::repeat(1e-12));
        let own = step(&mut f, t0, &y0, &f0, h, &own_scale);
        let shared = step(&mut f, t0, &y0, &f0, h, &own_scale.shared(0, 1));
        assert_eq!(own.y1, shared.y1);
        let ratio = shared.error / own.error;
        assert!(ratio < 0.1, "{} vs {}", shared.error, own.error);
        // An index out of range changes nothing.
        let stray = step(&mut f, t0, &y0, &f0, h, &own_scale.shared(0, 7));
        assert_eq!(stray.error.to_bits(), own.error.to_bits());
    }

    #[test]
    fn interpolant_meets_the_steps_ends() {
        // A nonlinear system over a step of 0.3: the interpolant starts at y0 and ends at y1 to
        // rounding, so a guard read off it agrees with the step's end.
        let mut f =
            |t: f64, y: &Vector2<f64>| Vector2::new(y[1] * t.cos() + 0.1 * y[0] * y[0], -y[0]);
        let y0 = Vector2::new(1.0, 0.5);
        let f0 = f(0.2, &y0);
        let tol = Tolerance::componentwise(1e-6, Vector2::repeat(1e-9));
        let s = step(&mut f, 0.2, &y0, &f0, 0.3, &tol);
        assert_eq!(s.interpolate(0.0), y0);
        assert_eq!(*s.start(), y0);
        for i in 0..2 {
            assert_relative_eq!(
                s.interpolate(1.0)[i],
                s.y1[i],
                max_relative = 4.0 * f64::EPSILON
            );
            assert_relative_eq!(
                s.interpolate_component(1.0, i),
                s.y1[i],
                max_relative = 4.0 * f64::EPSILON
            );
        }
        assert_relative_eq!(
            s.at(0.5)[0],
            s.interpolate(1.0)[0],
            max_relative = 4.0 * f64::EPSILON
        );
    }
}
