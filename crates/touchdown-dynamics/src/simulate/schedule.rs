//! The schedule: breakpoints of the lift and control, and the sample instants of a digital
//! controller, where the integration stops and the held command changes.

use touchdown_core::{Control, Damper, Friction, GasSpring, Hold, Lift, Measurement, Tyre};

use super::Driver;
use super::branch::{BRANCH_FACTOR, Decision};
use crate::gear::State;
use crate::settings::SolveError;

impl<G: GasSpring, D: Damper, T: Tyre, L: Lift, C: Control, F: Friction>
    Driver<'_, G, D, T, L, C, F>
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
    /// velocities to the speed resolution. The stroke rate's sign is the mode's, decided by the
    /// stick rules (a locked strut's rate is exactly 0, a stroking one's never crosses 0
    /// unlocated), so a law's switch on it is decided there, not here.
    fn measurement_resolution(&self) -> Measurement {
        let speed = self.speed_resolution(&self.y);
        let stroke = self.gear.stroke_limit();
        Measurement {
            time: 0.0,
            stroke: BRANCH_FACTOR * (self.settings.atol + self.settings.rtol * stroke),
            stroke_rate: 0.0,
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
