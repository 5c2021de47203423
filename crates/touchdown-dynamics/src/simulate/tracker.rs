//! The running drop-test metrics: the extrema so far with their rows, the first compression
//! stroke, and the revisits of each extremum after a branch decision.

use super::max_stroke::MaxStroke;
use super::{Full, Strut, V_U, X_L, X_U};
use crate::gear::{Direction, Evaluation, Mode};
use crate::{EventKind, Sample};

/// An extremum reached before the decision hangs on it too where, after it, the quantity falls
/// more than this fraction below it and comes back as near: the other branch's later
/// excursion may pass it.
pub(super) const NEAR_EXTREMUM: f64 = 0.02;

/// Running drop-test metrics.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Tracker {
    pub(super) max_stroke: MaxStroke,
    pub(super) strut_force_max: f64,
    pub(super) tyre_force_max: f64,
    pub(super) upper_displacement_max: f64,
    pub(super) upper_velocity_min: f64,
    /// When the largest x_u and the smallest ẋ_u were first reached [s].
    pub(super) upper_displacement_time: f64,
    pub(super) upper_velocity_time: f64,
    pub(super) first_stroke: Option<FirstStroke>,
    /// A stick that may end the first stroke, and the peak strut force while stuck.
    pub(super) paused: Option<(FirstStroke, f64)>,
    pub(super) broke_out: bool,
    pub(super) residual_max: f64,
    /// The largest strut force at any point, locked phases included [N].
    pub(super) strut_force_peak: f64,
    /// The history rows at the extrema.
    pub(super) rows: ExtremumRows,
    /// From the earliest branch-sensitive decision noted on, the running extrema revisited.
    pub(super) after_decision: Option<Revisits>,
}

/// How near a quantity came again to its running maximum after a branch decision: once it has
/// fallen more than [`NEAR_EXTREMUM`] below the maximum, the largest value since. A later
/// excursion that comes that near may pass the maximum on the other branch.
#[derive(Debug, Clone, Copy)]
pub(super) struct Revisit {
    pub(super) departed: bool,
    pub(super) peak: f64,
}

impl Revisit {
    const NONE: Self = Self {
        departed: false,
        peak: f64::NEG_INFINITY,
    };

    fn observe(&mut self, value: f64, max: f64) {
        if self.departed {
            self.peak = self.peak.max(value);
        } else {
            self.departed = value < max - NEAR_EXTREMUM * max.abs();
        }
    }

    /// Whether a later excursion came within the margin of `max`.
    pub(super) fn came_near(&self, max: f64) -> bool {
        self.departed && self.peak >= max - NEAR_EXTREMUM * max.abs()
    }
}

/// The revisits, since the earliest branch decision, of the quantities behind the summary's
/// running extrema (the upper velocity's minimum as the maximum of its negative).
#[derive(Debug, Clone, Copy)]
pub(super) struct Revisits {
    pub(super) stroke: Revisit,
    pub(super) tyre_force: Revisit,
    pub(super) strut_force: Revisit,
    pub(super) upper_displacement: Revisit,
    pub(super) upper_velocity_negated: Revisit,
}

impl Revisits {
    /// Nothing observed yet.
    pub(super) const NONE: Self = Self {
        stroke: Revisit::NONE,
        tyre_force: Revisit::NONE,
        strut_force: Revisit::NONE,
        upper_displacement: Revisit::NONE,
        upper_velocity_negated: Revisit::NONE,
    };
}

/// The state at each extremum the summary reports, as its history row: kept as the running
/// value moves, written into the history when the run ends, so that the history's maximum of
/// each quantity is the summary's.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct ExtremumRows {
    /// At the first compression stroke's peak strut force.
    pub(super) first_stroke: Option<Sample>,
    /// At the peak strut force of a stick that may yet end the first stroke.
    pub(super) paused: Option<Sample>,
    /// At the landing's peak strut force.
    pub(super) landing: Option<Sample>,
    /// At the peak tyre force.
    pub(super) tyre: Option<Sample>,
    /// Where the max stroke is first reached.
    pub(super) stroke: Option<Sample>,
}

impl ExtremumRows {
    /// When the peak tyre force was reached.
    pub(super) fn tyre_time(&self) -> Option<f64> {
        self.tyre.map(|r| r.time)
    }

    /// When the landing's peak strut force was reached.
    pub(super) fn landing_time(&self) -> Option<f64> {
        self.landing.map(|r| r.time)
    }
}

/// The end of the first compression stroke: when, at what stroke, and `∫F_s ds` up to it.
#[derive(Debug, Clone, Copy)]
pub(super) struct FirstStroke {
    pub(super) time: f64,
    pub(super) stroke: f64,
    pub(super) work: f64,
}

impl Tracker {
    /// Still in the first compression stroke (not ended, not paused in a stick).
    pub(super) fn first_stroke_open(&self) -> bool {
        self.first_stroke.is_none() && self.paused.is_none()
    }

    /// A stick ends the first compression stroke unless the strut slips on in compression
    /// (a law can lock it for a moment early in the stroke): keep the end pending until then.
    /// `work` is `∫F_s ds` up to `y` [J].
    pub(super) fn pause_first_stroke<const N: usize>(&mut self, t: f64, y: &Full<N>, work: f64) {
        if self.first_stroke_open() && self.broke_out {
            self.paused = Some((
                FirstStroke {
                    time: t,
                    stroke: y.stroke(),
                    work,
                },
                0.0,
            ));
        }
    }

    /// Leaving a stick: compression resumes the first stroke (its stuck phase counts);
    /// extension confirms the end at the stick.
    pub(super) fn slip(&mut self, direction: Direction) {
        let paused_row = self.rows.paused.take();
        if let Some((end, peak)) = self.paused.take() {
            match direction {
                Direction::Compression => {
                    if peak > self.strut_force_max {
                        self.strut_force_max = peak;
                        self.rows.first_stroke = paused_row.or(self.rows.first_stroke);
                    }
                }
                Direction::Extension => self.first_stroke = Some(end),
            }
        }
    }

    /// Observe the point `(t, y)` with evaluation `ev` in `mode`; `row` makes its history row,
    /// kept (only when it is called) as the row of each extremum the point sets.
    pub(super) fn observe_point<const N: usize>(
        &mut self,
        t: f64,
        y: &Full<N>,
        ev: &Evaluation,
        mode: Mode,
        row: impl Fn() -> Sample,
    ) {
        if self.max_stroke.observe(t, y[X_U], y[X_L], mode) {
            let mut at_max = row();
            // The stroke as the metric has it (snapped onto a rigid stop).
            at_max.stroke = self.max_stroke.value;
            self.rows.stroke = Some(at_max);
        }
        self.observe_tyre(ev.forces.tyre, &row);
        if y[X_U] > self.upper_displacement_max {
            self.upper_displacement_max = y[X_U];
            self.upper_displacement_time = t;
        }
        if y[V_U] < self.upper_velocity_min {
            self.upper_velocity_min = y[V_U];
            self.upper_velocity_time = t;
        }
        self.observe_landing_peak(ev.forces.strut, &row);
        let strut = ev.forces.strut;
        if self.first_stroke_open() {
            if strut > self.strut_force_max || self.rows.first_stroke.is_none() {
                self.strut_force_max = self.strut_force_max.max(strut);
                self.rows.first_stroke = Some(row());
            }
        } else if let Some((_, peak)) = &mut self.paused
            && (strut > *peak || self.rows.paused.is_none())
        {
            *peak = peak.max(strut);
            self.rows.paused = Some(row());
        }
        if mode != Mode::LockedTop {
            self.broke_out = true;
        }
        if self.after_decision.is_some() {
            self.observe_revisits(y, ev);
        }
    }

    /// After a branch decision: how near the point comes to each running extremum. Out of
    /// line: most landings take no such decision, and the point's other work is the hot path.
    #[inline(never)]
    fn observe_revisits<const N: usize>(&mut self, y: &Full<N>, ev: &Evaluation) {
        if let Some(after) = &mut self.after_decision {
            after.stroke.observe(y.stroke(), self.max_stroke.value);
            after
                .tyre_force
                .observe(ev.forces.tyre, self.tyre_force_max);
            after
                .strut_force
                .observe(ev.forces.strut, self.strut_force_peak);
            after
                .upper_displacement
                .observe(y[X_U], self.upper_displacement_max);
            after
                .upper_velocity_negated
                .observe(-y[V_U], -self.upper_velocity_min);
        }
    }

    /// A tyre force the history shows (a sample's, or a located peak's).
    pub(super) fn observe_tyre(&mut self, tyre: f64, row: &impl Fn() -> Sample) {
        if tyre > self.tyre_force_max || self.rows.tyre.is_none() {
            self.tyre_force_max = self.tyre_force_max.max(tyre);
            self.rows.tyre = Some(row());
        }
    }

    /// A strut force that counts for the landing's peak alone.
    pub(super) fn observe_landing_peak(&mut self, strut: f64, row: &impl Fn() -> Sample) {
        if strut > self.strut_force_peak || self.rows.landing.is_none() {
            self.strut_force_peak = self.strut_force_peak.max(strut);
            self.rows.landing = Some(row());
        }
    }

    /// The rows of the extrema the summary reports, each tagged with its event kind, in time
    /// order; the first stroke's peak strut force only where it is not the landing's.
    pub(super) fn peak_rows(&self) -> Vec<(EventKind, Sample)> {
        let r = &self.rows;
        let same = |a: &Sample, b: &Sample| {
            a.time.to_bits() == b.time.to_bits()
                && a.strut_force.to_bits() == b.strut_force.to_bits()
        };
        let first = r
            .first_stroke
            .filter(|f| !r.landing.as_ref().is_some_and(|l| same(f, l)));
        let mut rows: Vec<(EventKind, Sample)> = [
            (EventKind::PeakStrutForce, first),
            (EventKind::PeakStrutForce, r.landing),
            (EventKind::PeakTyreForce, r.tyre),
            (EventKind::MaxStroke, r.stroke),
        ]
        .into_iter()
        .filter_map(|(kind, row)| row.map(|row| (kind, row)))
        .collect();
        rows.sort_by(|a, b| a.1.time.total_cmp(&b.1.time));
        rows
    }

    /// `work` is `∫F_s ds` up to `y` [J].
    pub(super) fn end_first_stroke<const N: usize>(&mut self, t: f64, y: &Full<N>, work: f64) {
        if let Some((end, _)) = self.paused.take() {
            self.rows.paused = None;
            self.first_stroke = self.first_stroke.or(Some(end));
        }
        if self.first_stroke.is_none() && self.broke_out {
            self.first_stroke = Some(FirstStroke {
                time: t,
                stroke: y.stroke(),
                work,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_an_excursion_that_left_the_maximum_and_came_back_near_is_a_revisit() {
        // Staying within 2 % of the maximum after the decision is the same excursion.
        let mut r = Revisit::NONE;
        for v in [0.10, 0.099, 0.0985] {
            r.observe(v, 0.10);
        }
        assert!(!r.came_near(0.10));
        // Falling to 60 % and climbing back to 99 %: a later excursion that may pass it.
        for v in [0.06, 0.08, 0.099] {
            r.observe(v, 0.10);
        }
        assert!(r.came_near(0.10));
        // Back only to 97 %: short of the margin.
        let mut r = Revisit::NONE;
        for v in [0.10, 0.05, 0.097] {
            r.observe(v, 0.10);
        }
        assert!(!r.came_near(0.10));
        // A negative maximum (the upper velocity's minimum, negated) measures the margin on
        // its magnitude.
        let mut r = Revisit::NONE;
        for v in [-1.0, -2.0, -1.01] {
            r.observe(v, -1.0);
        }
        assert!(r.came_near(-1.0));
    }
}
