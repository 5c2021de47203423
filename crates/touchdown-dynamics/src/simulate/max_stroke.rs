//! The max stroke and the first time it is reached, free of the integration's round-off and
//! local error. Each rule below has its unit test.

use crate::gear::{Direction, Mode};

/// A locked strut's stroke drifts by round-off only: a rise of less than this [m] while
/// locked, or at the release of a lock, is drift.
const LOCKED_DRIFT: f64 = 1e-12;

/// The running max stroke and its time.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct MaxStroke {
    /// The largest stroke so far [m].
    pub(super) value: f64,
    /// The first time it was reached [s].
    pub(super) time: f64,
    /// The stroke limit [m].
    limit: f64,
    /// The integration's tolerances, for the noise on a stroke.
    rtol: f64,
    atol: f64,
    /// The last point observed was in a locked mode.
    was_locked: bool,
    /// The max was set in the compression phase still running.
    max_in_phase: bool,
    /// The largest stroke seen in a locked mode without passing the max [m]: the max's
    /// plateau with its round-off drift.
    held_level: f64,
}

impl MaxStroke {
    /// For a strut of stroke `limit` [m], integrated to `rtol` and `atol` [m].
    pub(super) fn new(limit: f64, rtol: f64, atol: f64) -> Self {
        Self {
            limit,
            rtol,
            atol,
            ..Self::default()
        }
    }

    /// Observe the point `(t, x_u, x_l)` [s, m, m] in `mode`; whether it set the max or its
    /// time.
    pub(super) fn observe(&mut self, t: f64, x_u: f64, x_l: f64, mode: Mode) -> bool {
        // Rule 1: on the bottom stop the stroke is the limit, but `(x_l + S) - x_l` may miss
        // `S` by an ulp either way; snapped, a later bottoming cannot displace the first. (An
        // elastic stop lets the stroke pass the limit by more: that is not snapped.)
        let stroke = x_u - x_l;
        let round_off = 4.0 * f64::EPSILON * (x_u.abs() + x_l.abs());
        let stroke = if (stroke - self.limit).abs() <= round_off {
            self.limit
        } else {
            stroke
        };
        // Rule 2: strictly greater keeps the first time of a plateau. Rule 3: a locked strut
        // holds its stroke, which drifts by round-off only, up to the point where it is
        // released: the margin ignores that drift. Stroking, a margin would bias the time
        // early (by sqrt(2 margin / s̈) at a stick), so there is none.
        let held = mode.is_locked() || self.was_locked;
        self.was_locked = mode.is_locked();
        // Rule 4: the level a point must pass is the max so far, or the drifted stroke of a
        // hold on it, so that the drift does not count once the strut strokes again.
        let level = self.value.max(self.held_level);
        let margin = if held { LOCKED_DRIFT } else { 0.0 };
        // Rule 5: extending, the stroke falls; a point there above the max (just after a slip
        // or a rebound from a plateau) is above it by the local error only.
        let extending = mode == Mode::Stroking(Direction::Extension);
        // Rule 6: compressing, the stroke rises; once the max is set in a compression phase,
        // every later point of that phase is truly above it, even one the local error puts a
        // little below. Without this, a flat approach to a stick (ṡ → 0 at a small s̈) leaves
        // the time early by up to sqrt(2 error / s̈).
        let compressing = mode == Mode::Stroking(Direction::Compression);
        let noise = self.atol + self.rtol * stroke.abs();
        let set = if compressing && self.max_in_phase && stroke > level - noise {
            self.value = self.value.max(stroke);
            self.time = t;
            true
        } else if stroke > level + margin && !extending {
            self.value = stroke;
            self.time = t;
            self.max_in_phase = compressing;
            true
        } else {
            if held {
                self.held_level = self.held_level.max(stroke);
            }
            false
        };
        self.max_in_phase &= compressing;
        set
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const COMPRESSING: Mode = Mode::Stroking(Direction::Compression);
    const EXTENDING: Mode = Mode::Stroking(Direction::Extension);

    fn tracker() -> MaxStroke {
        MaxStroke::new(0.3, 1e-6, 1e-9)
    }

    #[test]
    fn rule_1_a_stroke_an_ulp_off_the_bottom_stop_is_the_limit() {
        let mut m = tracker();
        let x_l: f64 = 0.15;
        m.observe(0.0, 0.1, 0.0, COMPRESSING);
        // (x_l + S) - x_l misses S by an ulp (below it).
        let x_u = x_l + 0.3;
        assert_ne!((x_u - x_l).to_bits(), 0.3_f64.to_bits());
        m.observe(1.0, x_u, x_l, Mode::LockedBottom);
        assert_eq!(m.value.to_bits(), 0.3_f64.to_bits());
        // A second bottoming, exactly on the limit, does not take the time.
        m.observe(2.0, 0.3, 0.0, COMPRESSING);
        m.observe(2.0, 0.3, 0.0, Mode::LockedBottom);
        assert_eq!(m.time.to_bits(), 1.0_f64.to_bits());
    }

    #[test]
    fn rule_2_a_plateau_keeps_its_first_time() {
        let mut m = tracker();
        m.observe(1.0, 0.2, 0.0, COMPRESSING);
        m.observe(1.5, 0.2, 0.0, Mode::Stuck);
        m.observe(2.0, 0.2, 0.0, Mode::Stuck);
        assert_eq!(m.time.to_bits(), 1.0_f64.to_bits());
    }

    #[test]
    fn rule_3_a_locked_strut_drifting_by_round_off_keeps_the_time() {
        let mut m = tracker();
        m.observe(1.0, 0.2, 0.0, COMPRESSING);
        m.observe(1.5, 0.2 + 5e-13, 0.0, Mode::Stuck);
        assert_eq!(m.time.to_bits(), 1.0_f64.to_bits());
        // A rise beyond the drift while locked counts.
        m.observe(2.0, 0.2 + 1e-9, 0.0, Mode::Stuck);
        assert_eq!(m.time.to_bits(), 2.0_f64.to_bits());
    }

    #[test]
    fn rule_4_the_drift_of_a_hold_does_not_count_once_the_strut_strokes_again() {
        let mut m = tracker();
        m.observe(1.0, 0.2, 0.0, COMPRESSING);
        m.observe(1.5, 0.2 + 8e-13, 0.0, Mode::Stuck);
        // Released: the first stroking point is still on the drifted plateau.
        m.observe(2.0, 0.2 + 8e-13, 0.0, COMPRESSING);
        assert_eq!(m.time.to_bits(), 1.0_f64.to_bits());
        // Truly above it, it counts.
        m.observe(2.5, 0.2 + 1e-6, 0.0, COMPRESSING);
        assert_eq!(m.time.to_bits(), 2.5_f64.to_bits());
    }

    #[test]
    fn rule_5_no_point_while_extending_counts() {
        let mut m = tracker();
        m.observe(1.0, 0.2, 0.0, COMPRESSING);
        m.observe(1.1, 0.2 + 1e-8, 0.0, EXTENDING);
        assert_eq!(m.value.to_bits(), 0.2_f64.to_bits());
        assert_eq!(m.time.to_bits(), 1.0_f64.to_bits());
    }

    #[test]
    fn rule_6_within_a_compression_phase_the_latest_point_near_the_max_takes_the_time() {
        let mut m = tracker();
        m.observe(1.0, 0.2, 0.0, COMPRESSING);
        // The local error puts the next point a little below: still rising, it takes the time.
        m.observe(1.1, 0.2 - 1e-8, 0.0, COMPRESSING);
        assert_eq!(m.time.to_bits(), 1.1_f64.to_bits());
        assert_eq!(m.value.to_bits(), 0.2_f64.to_bits());
        // In a new phase the same point does not.
        let mut fresh = tracker();
        fresh.observe(1.0, 0.2, 0.0, COMPRESSING);
        fresh.observe(1.05, 0.2, 0.0, Mode::Stuck);
        fresh.observe(1.1, 0.2 - 1e-8, 0.0, COMPRESSING);
        assert_eq!(fresh.time.to_bits(), 1.0_f64.to_bits());
    }
}
