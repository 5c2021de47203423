//! The approach of a stroking strut to the end of its stroke, `ṡ → 0`.
//!
//! Near `ṡ = 0` the valve law of a yield-stress fluid rises as a fractional power of the rate
//! (`sqrt` for Bingham flow in a slit), so the solution has a singular second derivative at
//! the stroke's end. A step that stops short of that instant is accurate; one that reaches or
//! crosses it is far less so, and its error falls with its size far slower than `h⁵`. The
//! controller sees only the short steps' small errors and proposes one that crosses, which is
//! rejected; halved, it stops short again and is accepted, and so on: one rejection for every
//! halving of the distance to the zero.
//!
//! Once a crossing has been rejected, [`Approach`] bounds the steps that may cross by what the
//! rejection showed, and until the zero is that near it ends the steps short of it, at a
//! fraction of the distance predicted from the rate and its derivative at the step's start.
//! Nothing is smoothed: it only chooses step sizes, and the zero is located as before.

/// The fraction of the predicted distance to the zero a step that may not cross takes.
const SHORT_OF: f64 = 0.7;
/// The order at which a crossing step's error is taken to fall with its size: the errors of
/// rejected crossings on the reference gear fall as `h^1.5` to `h^3`; the middle one.
const CROSSING_ORDER: f64 = 1.5;
/// A crossing step's size, as a multiple of the predicted distance, and its least, as a
/// fraction of the crossing size.
const PAST: f64 = 1.25;
const CROSSING_FLOOR: f64 = 0.25;
/// The error norm a crossing step is sized for.
const CROSSING_TARGET: f64 = 0.5;
/// The smallest fraction of a rejected crossing's size the next crossing is allowed.
const SHRINK_FLOOR: f64 = 0.01;

/// What the stroking phase under way has learned of the steps that cross `ṡ = 0`.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Approach {
    /// The largest step that may cross the zero [s], once a crossing has been rejected.
    crossing: Option<f64>,
    /// The start of the last accepted step: time [s] and deceleration [m/s²].
    previous: Option<(f64, f64)>,
}

impl Approach {
    /// The step size to try instead of `h` [s] from `t` [s], where the strut's speed in its
    /// direction is `speed` [m/s] and its deceleration `deceleration` [m/s²].
    pub(super) fn limit(&self, t: f64, speed: f64, deceleration: f64, h: f64) -> f64 {
        let Some(crossing) = self.crossing else {
            return h;
        };
        let distance = self.distance(t, speed, deceleration);
        if h <= SHORT_OF * distance {
            h
        } else if distance <= crossing {
            // Just past the zero: the error is of the stretch before it.
            h.min(crossing.min((PAST * distance).max(CROSSING_FLOOR * crossing)))
        } else {
            // Never below the crossing size: the approach cannot stall.
            h.min((SHORT_OF * distance).max(crossing))
        }
    }

    /// The time to the zero [s] predicted from the speed, the deceleration and, where it
    /// grows, the deceleration's rate since the step before (infinite if not heading there).
    fn distance(&self, t: f64, speed: f64, deceleration: f64) -> f64 {
        if !(speed > 0.0 && deceleration > 0.0) {
            return f64::INFINITY;
        }
        let linear = speed / deceleration;
        let jerk = match self.previous {
            Some((t0, a0)) if t > t0 => (deceleration - a0) / (t - t0),
            _ => 0.0,
        };
        if jerk > 0.0 {
            // The root of speed - a τ - j τ²/2, in the form that stays exact as j -> 0.
            let root = 2.0 * speed
                / (deceleration + (deceleration * deceleration + 2.0 * jerk * speed).sqrt());
            root.min(linear)
        } else {
            linear
        }
    }

    /// A step from `t` [s] was accepted, with the deceleration `deceleration` [m/s²] there.
    pub(super) fn accepted(&mut self, t: f64, deceleration: f64) {
        self.previous = Some((t, deceleration));
    }

    /// A trial of size `h` [s] with error norm `error` was rejected, ending at the speed and
    /// deceleration `end`. It teaches the crossing size where it crossed the zero or ended
    /// within its own size of it (as predicted from its end).
    pub(super) fn rejected(&mut self, h: f64, error: f64, end: (f64, f64)) {
        let (speed, deceleration) = end;
        let short_of_it = speed > 0.0 && speed >= h * deceleration;
        if short_of_it {
            return;
        }
        let factor = if error.is_finite() && error > 0.0 {
            (CROSSING_TARGET / error)
                .powf(1.0 / CROSSING_ORDER)
                .clamp(SHRINK_FLOOR, 1.0)
        } else {
            SHRINK_FLOOR
        };
        let size = h * factor;
        self.crossing = Some(self.crossing.map_or(size, |c| c.min(size)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nothing_is_limited_before_a_crossing_is_rejected() {
        let a = Approach::default();
        approx::assert_relative_eq!(a.limit(0.0, 1.0, 1000.0, 0.01), 0.01);
    }

    #[test]
    fn after_a_rejected_crossing_steps_stop_short_until_the_zero_is_near() {
        let mut a = Approach::default();
        // A step of 1 ms crossing the zero had an error 50 times the tolerance: steps of at
        // most 1 ms · (0.5 / 50)^(1/1.5) = 46.4 µs may cross.
        a.rejected(1e-3, 50.0, (-0.1, 1000.0));
        let crossing = 1e-3 * 0.01_f64.powf(1.0 / 1.5);
        // The zero 0.5 ms ahead: stop at 0.7 of the way.
        approx::assert_relative_eq!(
            a.limit(0.0, 0.5, 1000.0, 1e-3),
            0.35e-3,
            max_relative = 1e-12
        );
        // 40 µs ahead: cross, by a quarter of the distance, within the crossing size.
        approx::assert_relative_eq!(a.limit(0.0, 0.04, 1000.0, 1e-3), 5e-5_f64.min(crossing));
        approx::assert_relative_eq!(
            a.limit(0.0, 0.02, 1000.0, 1e-3),
            2.5e-5,
            max_relative = 1e-12
        );
        // So near that a quarter of the crossing size is the least.
        approx::assert_relative_eq!(a.limit(0.0, 1e-4, 1000.0, 1e-3), 0.25 * crossing);
        // Not heading for the zero, or farther than the step: the step as proposed.
        approx::assert_relative_eq!(a.limit(0.0, 0.5, -1000.0, 1e-3), 1e-3);
        approx::assert_relative_eq!(a.limit(0.0, 5.0, 1000.0, 1e-3), 1e-3);
    }

    #[test]
    fn a_rejection_far_from_the_zero_teaches_nothing_and_a_failed_one_the_floor() {
        let mut a = Approach::default();
        a.rejected(1e-3, 50.0, (2.0, 1000.0));
        approx::assert_relative_eq!(a.limit(0.0, 0.05, 1000.0, 1e-3), 1e-3);
        // A non-finite error teaches the floor, a hundredth of the trial.
        a.rejected(1e-3, f64::NAN, (0.5, 1000.0));
        approx::assert_relative_eq!(
            a.limit(0.0, 0.005, 1000.0, 1e-3),
            6.25e-6,
            max_relative = 1e-12
        );
    }

    #[test]
    fn a_growing_deceleration_brings_the_predicted_zero_nearer() {
        let mut a = Approach::default();
        a.rejected(1e-3, 50.0, (-0.1, 1000.0));
        // 1 m/s at 1000 m/s² is 1 ms from the zero when the deceleration holds; grown from
        // 500 m/s² over the last 0.5 ms (jerk 1e6 m/s³), the root of 1 - 1000 τ - 5e5 τ² is
        // 0.732 ms, so the step stops at 0.7 of that.
        a.accepted(0.0, 500.0);
        let expected = 0.7 * (3.0_f64.sqrt() - 1.0) * 1e-3;
        approx::assert_relative_eq!(
            a.limit(0.5e-3, 1.0, 1000.0, 2e-3),
            expected,
            max_relative = 1e-12
        );
    }
}
