//! Tsitouras 5(4) with its 4th-order dense output (Ch. Tsitouras, "Runge-Kutta pairs of order
//! 5(4) satisfying only the first column simplifying assumption", *Computers & Mathematics with
//! Applications* 62 (2011) 770-775), as a single-step kernel.
//!
//! Like Dormand-Prince 5(4) it takes seven stages, the last the first of the next step, and its
//! interpolant needs no further stage; its principal error is smaller, so a landing takes fewer
//! steps at one tolerance (docs/model.md, "Step-size control").
//!
//! The kernel takes one trial step and reports its error norm; the caller owns step-size
//! control and the loop, because the hybrid driver must cut steps at events, redo them, and
//! switch vector fields between steps.

use nalgebra::SVector;

const C2: f64 = 0.161;
const C3: f64 = 0.327;
const C4: f64 = 0.9;
const C5: f64 = 0.980_025_540_904_509_7;
const A21: f64 = 0.161;
const A31: f64 = -0.008_480_655_492_356_989;
const A32: f64 = 0.335_480_655_492_357;
const A41: f64 = 2.897_153_057_105_493_5;
const A42: f64 = -6.359_448_489_975_075;
const A43: f64 = 4.362_295_432_869_581_5;
const A51: f64 = 5.325_864_828_439_257;
const A52: f64 = -11.748_883_564_062_828;
const A53: f64 = 7.495_539_342_889_836_5;
const A54: f64 = -0.092_495_066_361_755_25;
const A61: f64 = 5.861_455_442_946_42;
const A62: f64 = -12.920_969_317_847_11;
const A63: f64 = 8.159_367_898_576_159;
const A64: f64 = -0.071_584_973_281_401;
const A65: f64 = -0.028_269_050_394_068_383;
const A71: f64 = 0.096_460_766_818_065_23;
const A72: f64 = 0.01;
const A73: f64 = 0.479_889_650_414_499_6;
const A74: f64 = 1.379_008_574_103_742;
const A75: f64 = -3.290_069_515_436_081;
const A76: f64 = 2.324_710_524_099_774;
/// The 5th-order weights less the embedded 4th-order ones.
const E1: f64 = 0.001_780_011_052_225_777;
const E2: f64 = 0.000_816_434_459_656_746_9;
const E3: f64 = -0.007_880_878_010_261_995;
const E4: f64 = 0.144_711_007_173_262_9;
const E5: f64 = -0.582_357_165_452_555_2;
const E6: f64 = 0.458_082_105_929_186_97;
const E7: f64 = -1.0 / 66.0;
/// The interpolant's weights `b_i(θ) = Σ_j R_ij θ^j`: `R_i1` is 1 for the first stage and 0
/// for the rest; the `θ⁴` column is what brings `y(1)` to the step's end exactly.
const R12: f64 = -2.763_706_197_274_826;
const R13: f64 = 2.913_255_461_821_912_6;
const R22: f64 = 0.131_7;
const R23: f64 = -0.223_4;
const R32: f64 = 3.930_296_236_894_751_6;
const R33: f64 = -5.941_033_872_131_505;
const R42: f64 = -12.411_077_166_933_676;
const R43: f64 = 30.338_188_630_282_32;
const R52: f64 = 37.509_313_416_511_04;
const R53: f64 = -88.178_904_894_766_4;
const R62: f64 = -27.896_526_289_197_286;
const R63: f64 = 65.091_894_674_793_66;
const R72: f64 = 1.5;
const R73: f64 = -4.0;

/// The embedded pair's order for step-size control (the error estimate is of order 4).
pub const ERROR_ORDER: f64 = 5.0;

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

    /// Dense output at `t0 + θ h`, `θ ∈ [0, 1]`, 4th order.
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

/// Right-hand-side evaluations in one step (the first stage is the last step's end).
pub const EVALUATIONS: usize = 6;

/// The first `M` components of `v`, copied element by element from its array (a view's
/// `into_owned` goes through a generic iterator, several times the cost for a wide head).
#[inline(always)]
pub fn head<const N: usize, const M: usize>(v: &SVector<f64, N>) -> SVector<f64, M> {
    const { assert!(M <= N, "a head of at most the whole vector") };
    let a: [f64; N] = (*v).into();
    SVector::from(std::array::from_fn(|i| a[i]))
}

/// Take one Tsitouras step of size `h` from `(t0, y0)` with `f0 = f(t0, y0)`, its error
/// measured by `tol`.
/// The right-hand side reads the first `M` components of the state (`M = N` for a system that
/// reads all): the rest are integrals no stage depends on, carried along but not formed at the
/// stages.
pub fn step<const N: usize, const M: usize>(
    f: &mut impl FnMut(f64, &SVector<f64, M>) -> SVector<f64, N>,
    t0: f64,
    y0: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    h: f64,
    tol: &Tolerance<N>,
) -> Step<N> {
    step_marking_end(&mut |t, x, _| f(t, x), t0, y0, f0, h, tol)
}

/// [`step`] with a right-hand side told whether it is evaluated at the step's end (the last
/// stage, reused as the next step's first): a system keeps what it computes beside the rates
/// only there.
pub fn step_marking_end<const N: usize, const M: usize>(
    f: &mut impl FnMut(f64, &SVector<f64, M>, bool) -> SVector<f64, N>,
    t0: f64,
    y0: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    h: f64,
    tol: &Tolerance<N>,
) -> Step<N> {
    const { assert!(M <= N, "the stages read at most the whole state") };
    let head = head::<N, M>;
    let k1 = f0;
    let (y0m, k1m) = (head(y0), head(k1));
    // Each stage's point is summed with its newest stage last and its weight times `h` taken
    // beforehand: the next evaluation waits on one multiply-add after that stage, not on the
    // whole sum (every stage of a step waits on the one before).
    let k2 = f(t0 + C2 * h, &(y0m + k1m * (h * A21)), false);
    let k2m = head(&k2);
    let k3 = f(
        t0 + C3 * h,
        &(y0m + k1m * (h * A31) + k2m * (h * A32)),
        false,
    );
    let k3m = head(&k3);
    let y4 = y0m + (k1m * A41 + k2m * A42) * h;
    let k4 = f(t0 + C4 * h, &(y4 + k3m * (h * A43)), false);
    let k4m = head(&k4);
    let y5 = y0m + (k1m * A51 + k2m * A52 + k3m * A53) * h;
    let k5 = f(t0 + C5 * h, &(y5 + k4m * (h * A54)), false);
    let k5m = head(&k5);
    let y6 = y0m + (k1m * A61 + k2m * A62 + k3m * A63 + k4m * A64) * h;
    let k6 = f(t0 + h, &(y6 + k5m * (h * A65)), false);
    let y1 = y0 + (k1 * A71 + k2 * A72 + k3 * A73 + k4 * A74 + k5 * A75) * h + k6 * (h * A76);
    let k7 = f(t0 + h, &head(&y1), true);
    let err = (k1 * E1 + k2 * E2 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
    let error = tol.norm(&err, y0, &y1);
    let p1 = k1 * h;
    let p2 = (k1 * R12 + k2 * R22 + k3 * R32 + k4 * R42 + k5 * R52 + k6 * R62 + k7 * R72) * h;
    let p3 = (k1 * R13 + k2 * R23 + k3 * R33 + k4 * R43 + k5 * R53 + k6 * R63 + k7 * R73) * h;
    let p4 = (y1 - y0) - p1 - p2 - p3;
    let dense = [*y0, p1, p2, p3, p4];
    Step {
        t0,
        h,
        y1,
        f1: k7,
        error,
        dense,
    }
}

/// The step-size factor after a step with error norm `error`: the standard controller with
/// safety 0.9, bounded to [0.2, 5].
pub fn step_factor(error: f64) -> f64 {
    if error == 0.0 {
        return 5.0;
    }
    if !error.is_finite() {
        return 0.2;
    }
    (0.9 * inverse_fifth_root(error)).clamp(0.2, 5.0)
}

/// `x^(-1/5)` for a positive finite `x`, to about 1e-13: the controller takes one per step,
/// and the general `powf` costs about twice its instructions.
fn inverse_fifth_root(x: f64) -> f64 {
    if !(f64::MIN_POSITIVE..f64::INFINITY).contains(&x) {
        return x.powf(-1.0 / ERROR_ORDER);
    }
    // The bits of a float are about `2^52 (log2 x + 1023)`: scaling them by -1/5 about the
    // bias gives `x^(-1/5)` within 8 %. Five Newton steps on `y⁻⁵ = x` follow, each leaving
    // about three times the square of the relative error: 2e-2, 1e-3, 3e-6, 3e-11, 1e-16.
    const BIAS: u64 = 1023 << 52;
    let mut y = f64::from_bits(BIAS + BIAS / 5 - x.to_bits() / 5);
    for _ in 0..5 {
        let y2 = y * y;
        y *= 1.2 - 0.2 * x * (y2 * y2 * y);
    }
    y
}

/// `0.01^(-1/5)`: the root of the smallest error the prediction of the next step counts.
const FLOOR_ROOT: f64 = 2.511_886_431_509_58;

/// Step-size control across trials: [`step_factor`], with four refinements.
/// - After an accepted step, the next is also no larger than Gustafsson's prediction from the
///   last two accepted errors (Hairer & Wanner, *Solving ODEs II*, §IV.8, as in RADAU5). An
///   error that rises step after step (the wheel's velocity nearing zero shrinks its error
///   scale) is met before it forces a rejection.
/// - A step right after a rejection may not grow (Hairer's rule).
/// - A second rejection from the same point shrinks by the order the two errors show rather
///   than the asymptotic one. Near a non-smooth point (the valve law's `sqrt` at `ṡ = 0`, a
///   breakaway) the error falls far slower than `h⁵` and the asymptotic rule would reject
///   again and again.
/// - After [`Controller::restart_into_smooth_field`] the first step may grow by up to 100
///   rather than 5: the driver restarts small on purpose (the new field may be far stiffer
///   than the old), and a first step that passes with a tiny error would otherwise take
///   several more to reach the field's scale. Not after a plain restart: where the field is
///   not smooth at the start (a stroke leaving rest through the valve's `sqrt`) the error
///   estimate of a small first step says little of a larger one.
#[derive(Debug, Clone, Copy, Default)]
pub struct Controller {
    /// The last rejected trial from the current point: its size and error norm.
    rejected: Option<(f64, f64)>,
    /// The last accepted step taken at its full proposed size: its size and `error^(-1/5)`.
    accepted: Option<(f64, f64)>,
    /// The last step size proposed.
    proposed: Option<f64>,
    /// No trial accepted since [`Controller::restart_into_smooth_field`].
    restarted: bool,
}

/// The growth allowed after the first step into a smooth field, against 5 for the others.
const RESTART_GROWTH_MAX: f64 = 100.0;

impl Controller {
    /// The next trial size after rejecting a trial of size `h` with error norm `error`.
    pub fn reject(&mut self, h: f64, error: f64) -> f64 {
        let factor = match self.rejected {
            Some((h_prev, e_prev)) if error.is_finite() && e_prev.is_finite() && h < h_prev => {
                let order = ((e_prev / error).ln() / (h_prev / h).ln()).clamp(1.0, ERROR_ORDER);
                (0.9 * error.powf(-1.0 / order)).clamp(0.01, 0.9)
            }
            _ => step_factor(error),
        };
        self.rejected = Some((h, error));
        self.propose(h * factor)
    }

    /// The next step size after accepting a step of size `h` with error norm `error`.
    pub fn accept(&mut self, h: f64, error: f64) -> f64 {
        // A step cut short of the proposal (at a stop, by `max_step`) says nothing of the trend.
        let cut = self.proposed.is_some_and(|p| h < p);
        // error^(-1/5), taken once: the standard factor and the prediction both use it.
        let root = (error > 0.0 && error.is_finite()).then(|| inverse_fifth_root(error));
        let mut factor = root.map_or_else(|| step_factor(error), |r| (0.9 * r).clamp(0.2, 5.0));
        if let (Some(r), Some((h_prev, r_prev)), false) = (root, self.accepted, cut) {
            // 0.9 (h / h_prev) (error_prev / error²)^(1/5)
            let predicted = 0.9 * (h / h_prev) * r * r / r_prev;
            factor = factor.min(predicted.clamp(0.2, 5.0));
        }
        if std::mem::take(&mut self.restarted)
            && let Some(r) = root
        {
            factor = factor.max((0.9 * r).min(RESTART_GROWTH_MAX));
        }
        // The floor on the error (1e-2) keeps a step with a vanishing error from predicting a
        // collapse of the next.
        self.accepted = (!cut).then_some((h, root.map_or(FLOOR_ROOT, |r| r.min(FLOOR_ROOT))));
        if self.rejected.take().is_some() {
            factor = factor.min(1.0);
        }
        self.propose(h * factor)
    }

    fn propose(&mut self, h: f64) -> f64 {
        self.proposed = Some(h);
        h
    }

    /// Forget the trials so far (after a switch, the integration restarts).
    pub fn restart(&mut self) {
        *self = Self::default();
    }

    /// [`Controller::restart`] into a field smooth from the restart on (no `sqrt` or kink at
    /// the start): the first accepted step may grow by up to 100.
    pub fn restart_into_smooth_field(&mut self) {
        *self = Self {
            restarted: true,
            ..Self::default()
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::Vector2;

    /// Harmonic oscillator y'' = -y with fixed steps: global error falls as h⁵ and the dense
    /// output is accurate to 4th order between steps.
    #[test]
    fn fifth_order_and_dense_output_on_the_oscillator() {
        let mut f = |_t: f64, y: &Vector2<f64>| Vector2::new(y[1], -y[0]);
        let tol = Tolerance::componentwise(1e-12, Vector2::repeat(1e-12));
        let run = |n: usize, f: &mut dyn FnMut(f64, &Vector2<f64>) -> Vector2<f64>| {
            let h = 1.0 / n as f64;
            let (mut t, mut y) = (0.0, Vector2::new(1.0, 0.0));
            let mut mid_error: f64 = 0.0;
            for _ in 0..n {
                let f0 = f(t, &y);
                let mut g = |t: f64, y: &Vector2<f64>| f(t, y);
                let s = step(&mut g, t, &y, &f0, h, &tol);
                let ym = s.interpolate(0.37);
                mid_error = mid_error.max((ym[0] - (t + 0.37 * h).cos()).abs());
                t += h;
                y = s.y1;
            }
            ((y[0] - 1.0_f64.cos()).abs(), mid_error)
        };
        let (e1, d1) = run(10, &mut f);
        let (e2, d2) = run(20, &mut f);
        let order = (e1 / e2).log2();
        assert!((4.7..5.6).contains(&order), "order {order}");
        let dense_order = (d1 / d2).log2();
        assert!(dense_order > 3.7, "dense order {dense_order}");
        assert!(e2 < 1e-8);
    }

    #[test]
    fn error_estimate_vanishes_on_polynomials_it_integrates_exactly() {
        // y' = t⁴ is integrated exactly by a 5th-order method (and by the 4th-order embedded
        // one only approximately): a cubic y' = t³ gives error zero.
        let mut f = |t: f64, _y: &Vector2<f64>| Vector2::new(t.powi(3), 0.0);
        let y0 = Vector2::zeros();
        let f0 = f(0.0, &y0);
        let tol = Tolerance::componentwise(1e-9, Vector2::repeat(1e-9));
        let s = step(&mut f, 0.0, &y0, &f0, 1.0, &tol);
        assert_relative_eq!(s.y1[0], 0.25, max_relative = 1e-14);
        assert!(s.error < 1e-3);
        assert_relative_eq!(s.at(0.5)[0], 0.5_f64.powi(4) / 4.0, max_relative = 1e-12);
        assert_relative_eq!(step_factor(0.0), 5.0);
        assert_relative_eq!(step_factor(f64::NAN), 0.2);
    }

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

    #[test]
    fn inverse_fifth_root_matches_the_power() {
        // Errors a step reports, from a vanishing one to an overflowing trial.
        for i in 0..=4000 {
            let x = 10f64.powf(-300.0 + 0.15 * f64::from(i)) * (1.0 + 0.37 * f64::from(i % 7));
            let y = inverse_fifth_root(x);
            assert_relative_eq!(y, x.powf(-0.2), max_relative = 1e-13);
        }
        assert!(inverse_fifth_root(f64::NAN).is_nan());
        assert!(inverse_fifth_root(f64::INFINITY) == 0.0);
        assert!(inverse_fifth_root(1e-310).is_finite());
    }

    #[test]
    fn controller_learns_the_order_the_errors_show() {
        // An error that falls as h² (a non-smooth point): the asymptotic rule alone would need
        // several more rejections.
        let error_of = |h: f64| 100.0 * h * h;
        let mut control = Controller::default();
        let h1 = control.reject(1.0, error_of(1.0));
        assert_relative_eq!(h1, step_factor(100.0));
        let h2 = control.reject(h1, error_of(h1));
        assert!(error_of(h2) <= 1.0, "h2 = {h2}");
        // After a rejection the accepted step does not grow, then growth resumes.
        assert!(control.accept(h2, 1e-6) <= h2);
        assert!(control.accept(h2, 1e-6) > h2);
    }

    #[test]
    fn controller_meets_a_rising_error_before_it_rejects() {
        // The error quadruples while the step grows by a quarter, faster than h⁵ explains:
        // the prediction from the trend binds before the standard factor does.
        let mut control = Controller::default();
        let h = control.accept(1e-3, 0.2);
        let next = control.accept(h, 0.8);
        let standard = h * step_factor(0.8);
        let predicted = h * 0.9 * (h / 1e-3) * (0.2_f64 / 0.64).powf(0.2);
        assert!(predicted < 0.95 * standard, "{predicted} vs {standard}");
        assert_relative_eq!(next, predicted, max_relative = 1e-12);
        // A step cut short of the proposal (at a stop) says nothing of the trend: the
        // standard factor alone, and no prediction from it for the step after.
        let cut = 0.1 * next;
        assert_relative_eq!(control.accept(cut, 0.01), cut * step_factor(0.01));
        let full = cut * step_factor(0.01);
        assert_relative_eq!(control.accept(full, 0.5), full * step_factor(0.5));
    }

    #[test]
    fn a_restarts_first_step_reaches_the_scale_its_error_shows() {
        // A first step after a restart with error 1e-10 predicts 0.9 · 1e2 of its size; the
        // growth is bounded by 100 there and by 5 from the next step on.
        let mut control = Controller::default();
        control.restart_into_smooth_field();
        assert_relative_eq!(
            control.accept(1e-6, 1e-10),
            1e-6 * 90.0,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            control.accept(9e-5, 1e-10),
            9e-5 * 5.0,
            max_relative = 1e-12
        );
        control.restart_into_smooth_field();
        assert_relative_eq!(
            control.accept(1e-6, 1e-20),
            1e-6 * 100.0,
            max_relative = 1e-12
        );
        // A first step accepted after a rejection still may not grow, nor may one after a
        // plain restart or at the start of the integration.
        control.restart_into_smooth_field();
        let h = control.reject(1e-3, 4.0);
        assert!(control.accept(h, 1e-10) <= h);
        control.restart();
        assert_relative_eq!(control.accept(1e-6, 1e-10), 5e-6, max_relative = 1e-12);
        let mut fresh = Controller::default();
        assert_relative_eq!(fresh.accept(1e-6, 1e-10), 5e-6, max_relative = 1e-12);
    }
}
