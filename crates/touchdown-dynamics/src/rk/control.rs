//! Step-size control across trials, for a pair whose error estimate is of order 4 (Tsitouras
//! 5(4), ARK5(4)8L[2]SA).

use super::ERROR_ORDER;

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

    #[test]
    fn the_standard_factor_is_bounded() {
        assert_relative_eq!(step_factor(0.0), 5.0);
        assert_relative_eq!(step_factor(f64::NAN), 0.2);
        assert_relative_eq!(
            step_factor(1e-3),
            0.9 * 1e-3_f64.powf(-0.2),
            max_relative = 1e-12
        );
        assert_relative_eq!(FLOOR_ROOT, 0.01_f64.powf(-0.2), max_relative = 1e-15);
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
