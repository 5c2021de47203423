//! The transitions: what each guard's zero does to the mode, the velocities (a stop is a
//! plastic impact) and the tyre contact, and the events they push.

use touchdown_core::{Control, Damper, Friction, GasSpring, Lift, Tyre};

use super::branch::Decision;
use super::guards::Guard;
use super::{
    BURST_LIMIT, BURST_WINDOW, Driver, Full, Point, Strut, V_L, V_U, WITH_STATES, X_L, X_U,
};
use crate::findings::{Impact, Stop};
use crate::gear::{Direction, Evaluation, Mode};
use crate::settings::SolveError;
use crate::{Event, EventKind};

/// Accepted steps after which a stroking phase whose rate never rose above ten times its
/// resolution, and is below it, counts as at rest: a strut leaving rest resolves its rate within a few steps, one creeping
/// along its stick band's edge at an unresolved rate takes ever smaller steps forever.
const UNRESOLVED_STEPS: usize = 1000;

/// The decision a stop's guard takes.
fn stop_decision(guard: Guard) -> Decision {
    if guard == Guard::TopStop {
        Decision::Top
    } else {
        Decision::Bottom
    }
}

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
    /// Apply the switch a guard reported, then settle into a consistent mode.
    pub(super) fn transition(&mut self, guard: Guard, ev: &Evaluation) -> Result<(), SolveError> {
        self.rate_cache = None;
        self.end_rate_cache = None;
        match guard {
            Guard::Breakout => {
                self.set_mode(Mode::Stroking(Direction::Compression));
                self.push_event(EventKind::Breakout, ev)?;
            }
            Guard::Release => {
                self.set_mode(Mode::Stroking(Direction::Extension));
                self.push_event(EventKind::Rebound, ev)?;
            }
            Guard::Slip => {
                let dir = Direction::of(ev.forces.locking - ev.forces.elastic);
                self.set_mode(Mode::Stroking(dir));
                self.tracker.slip(dir);
                self.push_event(EventKind::Slip(dir), ev)?;
            }
            Guard::RateZero => {
                let was = self.mode;
                let resolution = self.speed_resolution(&self.y);
                let acceleration = (ev.derivative[1] - ev.derivative[3]).abs();
                self.rate_zero =
                    (self.phase_rate_max > resolution).then(|| (self.t, resolution / acceleration));
                // A strut that crept to rest sticks within the band widened by the load its
                // unresolved rate leaves undetermined; at a located zero the band is the band.
                let creeping = std::mem::take(&mut self.creeping);
                let margin = if creeping || self.never_resolved() {
                    let direction = match was {
                        Mode::Stroking(d) => d,
                        _ => Direction::Compression,
                    };
                    let tau = self.evaluate(was, self.t, &self.y).yield_stress;
                    self.unresolved_margin(direction, tau).unwrap_or(0.0)
                } else {
                    0.0
                };
                self.stick_loss += self.lock_velocities();
                let compressing = was == Mode::Stroking(Direction::Compression);
                let e = self.evaluate(Mode::Stuck, self.t, &self.y);
                let load = e.forces.locking - e.forces.elastic;
                let band = e.forces.breakaway + self.force_tol + margin;
                self.check_rest(&e, load, band, margin);
                if load.abs() <= band && e.forces.breakaway > 0.0 {
                    if compressing {
                        let work = self.strut_work(&self.y);
                        self.tracker.pause_first_stroke(self.t, &self.y, work);
                    }
                    self.set_mode(Mode::Stuck);
                    self.stick_margin = margin;
                    self.push_event(EventKind::Stick, &e)?;
                } else {
                    let dir = Direction::of(load);
                    // A rate that only touches zero and compresses on does not end the stroke.
                    if compressing && dir == Direction::Extension {
                        self.end_first_stroke();
                    }
                    let (rate_max, steps) = (self.phase_rate_max, self.phase_steps);
                    self.set_mode(Mode::Stroking(dir));
                    if Mode::Stroking(dir) != was {
                        self.push_event(EventKind::Reversal(dir), &e)?;
                    } else {
                        // The same stroke goes on.
                        (self.phase_rate_max, self.phase_steps) = (rate_max, steps);
                    }
                }
            }
            Guard::TopStop | Guard::BottomStop if self.gear.stops().is_elastic() => {
                self.check_arrival(stop_decision(guard), self.y.stroke_rate());
                // Into an elastic stop: the strut strokes on into it, the stop pushing back. The
                // first compression stroke goes on into the stop until the stroke turns, so its
                // peak and its work both hold the stop's force.
                let (kind, stop) = if guard == Guard::TopStop {
                    (EventKind::TopOut, Stop::Top)
                } else {
                    (EventKind::Bottoming, Stop::Bottom)
                };
                self.in_stop = Some(stop);
                let e = self.evaluate(self.mode, self.t, &self.y);
                self.push_event(kind, &e)?;
            }
            Guard::StopContact => {
                self.in_stop = None;
                let e = self.evaluate(self.mode, self.t, &self.y);
                self.push_event(EventKind::StopRelease, &e)?;
            }
            Guard::TopStop | Guard::BottomStop => {
                self.check_arrival(stop_decision(guard), self.y.stroke_rate());
                let (kind, mode) = if guard == Guard::TopStop {
                    (EventKind::TopOut, Mode::LockedTop)
                } else {
                    self.end_first_stroke();
                    (EventKind::Bottoming, Mode::LockedBottom)
                };
                // The state before, then the plastic impact: momentum kept, relative motion lost.
                self.record(self.t, &self.y.clone(), ev, Point::BeforeImpact);
                let rate = self.y.stroke_rate();
                let reduced = self.gear.aircraft().reduced_mass();
                self.impacts.push(Impact {
                    time: self.t,
                    stop: if guard == Guard::TopStop {
                        Stop::Top
                    } else {
                        Stop::Bottom
                    },
                    relative_velocity: rate,
                    impulse: reduced * rate.abs(),
                    energy_lost: 0.5 * reduced * rate * rate,
                });
                self.impact_loss += self.lock_velocities();
                let stroke = if mode == Mode::LockedTop {
                    0.0
                } else {
                    self.gear.stroke_limit()
                };
                self.y[X_U] = self.y[X_L] + stroke;
                self.set_mode(mode);
                let e = self.evaluate(self.mode, self.t, &self.y);
                self.push_event(kind, &e)?;
            }
            // Its value is +∞: it never crosses.
            Guard::Never => {}
            // A kink of a force law: the field is smooth on the segment entered.
            Guard::Kink => {
                self.refresh_segments(true);
                return Ok(());
            }
            Guard::Contact => {
                self.check_arrival(Decision::Contact, self.y[V_L]);
                self.on_ground = !self.on_ground;
                let kind = if self.on_ground {
                    EventKind::Contact
                } else {
                    EventKind::LiftOff
                };
                self.push_event(kind, ev)?;
            }
        }
        let settled = if guard == Guard::Contact {
            self.settle_mode()
        } else {
            self.settle()
        };
        self.refresh_segments(false);
        settled?;
        self.settle_grip()
    }

    /// Enter `mode`, closing the friction's account of the stroking phase it ends (its work
    /// over a monotone stroke is exact from the travel and the gas energy there).
    pub(super) fn set_mode(&mut self, mode: Mode) {
        self.close_force_watch();
        self.stick_margin = 0.0;
        self.phase_rate_max = 0.0;
        self.phase_steps = 0;
        let s = self.y.stroke();
        let gas = self.gear.gas().energy(s);
        self.friction_work = self.friction_work_at(&self.y, gas);
        self.friction_phase = (!mode.is_locked()).then_some((s, gas));
        self.mode = mode;
    }

    /// The friction's work [J] up to the state `y` of the phase under way, where the gas
    /// energy is `gas` [J]: the closed phases and this one.
    pub(super) fn friction_work_at(&self, y: &Full<N>, gas: f64) -> f64 {
        match self.friction_phase {
            Some((s0, e0)) => {
                let travel = y.stroke() - s0;
                self.friction_work + self.gear.friction().work(travel, gas - e0)
            }
            None => self.friction_work,
        }
    }

    /// The segments of the piecewise-smooth laws at the current point, for the motion there.
    /// At a kink (`at_kink`), a damper's states enter their next branch if theirs is the
    /// margin that crossed: the least of the kink guard's margins.
    pub(super) fn refresh_segments(&mut self, at_kink: bool) {
        self.tyre_segment = self
            .gear
            .tyre()
            .deflection_segment(self.y[X_L], self.y[V_L]);
        let (stroke, rate) = (self.y.stroke(), self.y.stroke_rate());
        let damper = self.gear.damper();
        self.valve_segment = match super::rhs::damper_states(&self.y) {
            // The branch the states enter, and the states in its representation.
            Some(mut s) => {
                let crossed = at_kink && {
                    let margin = damper.state_margin(self.valve_segment, &s, stroke, rate)
                        + self.branch_margin_resolution(&self.y);
                    let head = Self::head(&self.y);
                    let least = self.state_guard(Guard::Kink, self.mode, self.on_ground, &head);
                    margin <= least
                };
                let segment =
                    damper.enter_state_segment(self.valve_segment, &mut s, stroke, rate, crossed);
                for (i, v) in s.into_iter().enumerate() {
                    self.y[super::DAMPER_STATES + i] = v;
                }
                self.measure_states_in(segment);
                segment
            }
            None => damper.stroke_segment(stroke, rate),
        };
    }

    /// The damper's states' absolute tolerances in `segment`'s representation
    /// ([`Damper::state_error_scales`]).
    pub(super) fn measure_states_in(&mut self, segment: usize) {
        if N < WITH_STATES {
            return;
        }
        let scales = self.gear.damper().state_error_scales(segment);
        for (i, (factor, range)) in scales.into_iter().enumerate() {
            let atol = factor * self.settings.atol + self.settings.rtol * range;
            self.tolerance.set_atol(super::DAMPER_STATES + i, atol);
        }
    }

    pub(super) fn end_first_stroke(&mut self) {
        let work = self.strut_work(&self.y);
        self.tracker.end_first_stroke(self.t, &self.y, work);
    }

    /// A stroking strut creeping to rest at the edge of its stick band (its rate fell from
    /// above ten times its resolution and is still falling, or has stayed below ten times it
    /// for [`UNRESOLVED_STEPS`] steps): where a load the stroke itself
    /// relieves (a spring, an elastic stop) drives the strut against a viscoplastic valve, the
    /// rate falls only as `1/t²` and never reaches zero, and the valve's slope at `ṡ → 0`
    /// (Buckingham's law: infinite) shrinks the steps with it. Once the rate is below what the
    /// integration resolves of it (`atol + rtol |ẋ|`, the velocities' error bound) and the
    /// locked load lies within the stick band widened by the valve force that unresolved rate
    /// leaves undetermined, the strut is at rest, and the caller applies the stick.
    /// `previous_rate` [m/s] is the rate a step before: a rate rising from a slip is not
    /// creeping.
    pub(super) fn creeping_to_rest(&self, previous_rate: f64) -> bool {
        let Mode::Stroking(direction) = self.mode else {
            return false;
        };
        let y = &self.y;
        let resolution = self.rate_resolution();
        let rate = direction.sign() * y.stroke_rate();
        let fell =
            rate < direction.sign() * previous_rate && self.phase_rate_max > 10.0 * resolution;
        if rate > resolution || !(fell || self.never_resolved()) {
            return false;
        }
        let e = self.evaluate(Mode::Stuck, self.t, y);
        let load = e.forces.locking - e.forces.elastic;
        self.unresolved_margin(direction, e.yield_stress)
            .is_some_and(|margin| load.abs() <= e.forces.breakaway + margin)
    }

    /// The stroke rate the integration resolves at the current point [m/s]: the velocities'
    /// error bound, `atol + rtol max(|ẋ_u|, |ẋ_l|)`.
    fn rate_resolution(&self) -> f64 {
        let y = &self.y;
        self.settings.atol + self.settings.rtol * y[V_U].abs().max(y[V_L].abs())
    }

    /// The stroking phase under way never clearly resolved its rate (never above ten times its
    /// resolution), over more steps than any start from rest takes: a strut hovering at its
    /// stick band's edge. Its zeros of the rate are decided on the band widened as for a creep.
    fn never_resolved(&self) -> bool {
        let resolution = self.rate_resolution();
        self.phase_steps >= UNRESOLVED_STEPS && self.phase_rate_max <= 10.0 * resolution
    }

    /// Twice the valve force [N] that a rate below its resolution leaves undetermined, beyond
    /// the breakaway force at yield stress `tau` [Pa] while stroking in `direction`, plus the
    /// force tolerance: how far the stick band widens for a strut put at rest at that
    /// resolution. `None` for a valve without a yield force (nothing to stick on).
    fn unresolved_margin(&self, direction: Direction, tau: f64) -> Option<f64> {
        let (y, resolution) = (&self.y, self.rate_resolution());
        let damper = self.gear.damper();
        let valve_breakaway = damper.breakaway_force(tau);
        if valve_breakaway <= 0.0 {
            return None;
        }
        let unresolved = (damper
            .force_at(y.stroke(), direction.sign() * resolution, tau)
            .abs()
            - valve_breakaway)
            .abs();
        Some(2.0 * unresolved + self.force_tol)
    }

    /// Give both masses their common, momentum-weighted velocity; the kinetic energy of their
    /// relative motion that this removes [J]: all of it at an impact on a stop, a trace at a
    /// stick (the rate is zero there to the location's tolerance).
    pub(super) fn lock_velocities(&mut self) -> f64 {
        let a = self.gear.aircraft();
        let (m_u, m_l) = (a.upper_mass(), a.lower_mass());
        let v = (m_u * self.y[V_U] + m_l * self.y[V_L]) / a.total_mass();
        let rate = self.y.stroke_rate();
        self.y[V_U] = v;
        self.y[V_L] = v;
        0.5 * a.reduced_mass() * rate * rate
    }

    /// Settle the tyre contact and the mode after a transition (e.g. a top-out under a load
    /// beyond breakout leaves the top stop at once).
    pub(super) fn settle(&mut self) -> Result<(), SolveError> {
        self.settle_contact()?;
        self.settle_mode()
    }

    /// A state reset (a plastic impact) can unload or load the tyre at once. Not after a
    /// located contact switch: the state there is the redone step's end, off the located zero
    /// by the step's local error, which can exceed the slack and would switch straight back.
    pub(super) fn settle_contact(&mut self) -> Result<(), SolveError> {
        let margin = self.gear.tyre().contact_margin(self.y[X_L], self.y[V_L]);
        let slack = self.slack(Guard::Contact);
        if (self.on_ground && margin < -slack) || (!self.on_ground && margin > slack) {
            self.on_ground = !self.on_ground;
            let e = self.evaluate(self.mode, self.t, &self.y);
            let kind = if self.on_ground {
                EventKind::Contact
            } else {
                EventKind::LiftOff
            };
            self.push_event(kind, &e)?;
        }
        Ok(())
    }

    /// Leave a locked mode at once when the load already exceeds its band; repeated for chains
    /// of such switches.
    pub(super) fn settle_mode(&mut self) -> Result<(), SolveError> {
        for _ in 0..4 {
            let e = self.evaluate(self.mode, self.t, &self.y);
            let f = e.forces;
            let tol = self.force_tol;
            let next = match self.mode {
                Mode::LockedTop if f.locking > f.elastic + f.breakaway + tol => {
                    Some((Mode::Stroking(Direction::Compression), EventKind::Breakout))
                }
                Mode::LockedBottom if f.locking < f.elastic - f.breakaway - tol => {
                    Some((Mode::Stroking(Direction::Extension), EventKind::Rebound))
                }
                Mode::Stuck
                    if (f.locking - f.elastic).abs() > f.breakaway + tol + self.stick_margin =>
                {
                    let dir = Direction::of(f.locking - f.elastic);
                    self.tracker.slip(dir);
                    Some((Mode::Stroking(dir), EventKind::Slip(dir)))
                }
                _ => None,
            };
            match next {
                Some((mode, kind)) => {
                    self.set_mode(mode);
                    self.push_event(kind, &e)?;
                }
                None => return Ok(()),
            }
        }
        Ok(())
    }

    pub(super) fn push_event(
        &mut self,
        kind: EventKind,
        ev: &Evaluation,
    ) -> Result<(), SolveError> {
        let (t, y) = (self.t, self.y);
        self.push_event_at(kind, t, &y, ev)
    }

    /// [`Driver::push_event`] at the point `(t, y)` of the piece under way (a switch of the
    /// wheel's grip inside it).
    pub(super) fn push_event_at(
        &mut self,
        kind: EventKind,
        t: f64,
        y: &Full<N>,
        ev: &Evaluation,
    ) -> Result<(), SolveError> {
        let window = BURST_WINDOW * self.settings.duration;
        if t - self.burst.0 <= window && !self.events.is_empty() {
            self.burst.1 += 1;
            if self.burst.1 > BURST_LIMIT {
                return Err(SolveError::EventChatter {
                    time: t,
                    events: self.burst.1,
                });
            }
        } else {
            self.burst = (t, 1);
        }
        if self.events.len() >= self.settings.max_events {
            return Err(SolveError::TooManyEvents {
                time: t,
                events: self.events.len(),
            });
        }
        self.events.push(Event {
            time: t,
            kind,
            stroke: y.stroke(),
            stroke_rate: y.stroke_rate(),
            strut_force: ev.forces.strut,
            tyre_force: ev.forces.tyre,
        });
        Ok(())
    }
}
