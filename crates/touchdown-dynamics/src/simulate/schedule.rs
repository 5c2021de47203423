//! The schedule: breakpoints of the lift and control, and the sample instants of a digital
//! controller, where the integration stops and the held command changes.

use touchdown_core::{Control, Damper, Friction, GasSpring, Hold, Lift, Measurement, Tyre};

use super::branch::{BRANCH_FACTOR, Decision};
use super::{Driver, Strut};
use crate::gear::{Mode, State};
use crate::settings::SolveError;

impl<
    G: GasSpring,
    D: Damper,
    T: Tyre,
    L: Lift,
    C: Control,
    F: Friction,
    const N: usize,
    const M: usize,
> Driver<'_, G, D, T, L, C, F, N, M>
{
    /// The yield stress applied at `(t, x)` [Pa]: the sampled command's held response, or the
    /// continuous law's.
    pub(super) fn applied_yield_stress(&self, t: f64, x: &State) -> f64 {
        if let Some(tau) = self.fixed_yield_stress {
            return tau;
        }
        match &self.hold {
            Some(hold) => self.gear.control().applied(hold, t),
            None => self.gear.yield_stress(t, x),
        }
    }

    /// What the integration resolves of each measured quantity, as the branch rules count it
    /// (docs/model.md, "Branch-sensitive metrics"): the stroke to `K (atol + rtol S_tot)`, the
    /// velocities to the speed resolution. The stroke rate's sign is the mode's (a locked
    /// strut's rate is exactly 0, a stroking one's never crosses 0 unlocated), and the stick
    /// rules decide it, except where the sample and the rate's zero fall within the zero's
    /// resolution of each other: a stroke falling to within the speed resolution of zero, or
    /// a rest reached less than its time resolution ago. There another tolerance may take the
    /// sample in the other mode, and the rate counts at the speed resolution.
    fn measurement_resolution(&self) -> Measurement {
        let speed = self.speed_resolution(&self.y);
        let stroke = self.gear.stroke_limit();
        let undecided_rate = match self.mode {
            Mode::Stroking(_) => self.y.stroke_rate().abs() <= speed && self.phase_rate_max > speed,
            _ => self
                .rate_zero
                .is_some_and(|(t, window)| window.is_nan() || self.t - t <= window),
        };
        Measurement {
            time: 0.0,
            stroke: BRANCH_FACTOR * (self.settings.atol + self.settings.rtol * stroke),
            stroke_rate: if undecided_rate { speed } else { 0.0 },
            upper_velocity: speed,
            lower_velocity: speed,
        }
    }

    /// The next time the integration must stop at: a breakpoint, a sample instant, the end.
    pub(super) fn next_stop(&self) -> f64 {
        let mut stop = self.settings.duration;
        if let Some(&b) = self.breakpoints.last() {
            stop = stop.min(b);
        }
        if let Some(p) = self.period {
            stop = stop.min(self.next_sample as f64 * p);
        }
        stop
    }

    /// At a breakpoint or sample instant: drop passed breakpoints, take a new sample (the
    /// command of the law, held from here, starting from the yield stress applied now), and
    /// settle the mode under the new yield stress.
    pub(super) fn arrive_at_stop(&mut self) -> Result<(), SolveError> {
        self.rate_cache = None;
        self.end_rate_cache = None;
        while self.breakpoints.last().is_some_and(|&b| b <= self.t) {
            self.breakpoints.pop();
        }
        if let (Some(p), Some(old)) = (self.period, self.hold) {
            let due = self.next_sample as f64 * p;
            if (self.t - due).abs() <= 1e-12 * due.max(1.0) {
                let control = self.gear.control();
                let m = self.gear.measurement(self.t, &Self::mech(&self.y));
                let initial = control.applied(&old, self.t);
                let command = control.yield_stress(&m);
                if control.decided_within(&m, &self.measurement_resolution()) {
                    self.note_branch(self.t, Decision::Law);
                }
                self.hold = Some(Hold {
                    time: self.t,
                    command,
                    initial,
                });
                self.next_sample += 1;
            }
        }
        self.settle()
    }
}
