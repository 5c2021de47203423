//! The hybrid driver: integrates one mode at a time, locates every switch on the dense output,
//! redoes the step up to it, applies the transition, and records history, events and metrics.
//!
//! This file holds the loop and the driver's state; its stages live beside it:
//! [`guards`] (the switch functions and their location), [`schedule`] (breakpoints, sample
//! instants, holds), [`transitions`] (what a switch does), [`record`] (history and energy
//! account) and [`metrics`] (extrema and the first compression stroke). A new force element
//! belongs in the gear's right-hand side (and its stick band), not here.

mod approach;
mod branch;
mod finish;
mod fore_aft;
mod guards;
mod kernel;
mod locate;
mod max_stroke;
mod metrics;
mod record;
mod redecide;
mod rhs;
mod schedule;
mod start;
mod tracker;
mod transitions;
mod wheel;

use nalgebra::SVector;
use touchdown_core::{Control, Damper, Friction, GasSpring, Hold, Lift, Tyre};

use crate::findings::{Impact, Stop};
use crate::gear::{Direction, Evaluation, Gear, Mode, State};
use crate::rk;
use crate::settings::{Settings, SolveError};
use crate::{Event, EventKind, Metrics, Sample, Simulation};
use guards::Guard;
use tracker::Tracker;

/// Integrated state: the motion `[x_u, ẋ_u, x_l, ẋ_l]`, the energy integrals (valve
/// dissipation, tyre work, work against lift, work on elastic stops), read by the names
/// below, and for a damper with internal states ([`Damper::has_states`]) those states.
type Full<const N: usize> = SVector<f64, N>;

/// x_u, the sprung mass's displacement [m].
const X_U: usize = 0;
/// ẋ_u [m/s].
const V_U: usize = 1;
/// x_l, the wheel's displacement [m].
const X_L: usize = 2;
/// ẋ_l [m/s].
const V_L: usize = 3;
/// `∫F_h ṡ dt`, the valve's dissipation [J].
const VALVE_WORK: usize = 4;
/// `∫F_t ẋ_l dt`, the work done on the tyre [J].
const TYRE_WORK: usize = 5;
/// `∫F_L ẋ_u dt`, the work done against lift [J].
const LIFT_WORK: usize = 6;
/// `∫F_stop ṡ dt`, the work done on elastic stops [J]: integrated, not error-controlled (its
/// integrand is a function of the controlled motion).
const STOP_WORK: usize = 7;

/// The integrated vector's width for a gear whose damper has no internal states; its stages
/// read the motion alone.
const WIDTH: usize = 8;
/// What those stages read: the motion.
const HEAD: usize = 4;
/// Where a damper's internal states `[z, y, u]` sit, after the integrals, in the vector of a
/// gear that has them (the stages then read the whole vector).
const DAMPER_STATES: usize = WIDTH;
/// That vector's width.
const WITH_STATES: usize = WIDTH + 3;

/// The strut's stroke and rate from the integrated vector.
trait Strut {
    /// `s = x_u - x_l` [m].
    fn stroke(&self) -> f64;
    /// `ṡ = ẋ_u - ẋ_l` [m/s].
    fn stroke_rate(&self) -> f64;
}

/// The motion alone (`State`) and the integrated vector (`Full<N>`) both lead with the motion.
impl<const N: usize> Strut for SVector<f64, N> {
    fn stroke(&self) -> f64 {
        const { assert!(N >= 4, "the motion's four components lead") };
        self[X_U] - self[X_L]
    }

    fn stroke_rate(&self) -> f64 {
        const { assert!(N >= 4, "the motion's four components lead") };
        self[V_U] - self[V_L]
    }
}

/// Events closer in time than this fraction of the duration count as one burst.
const BURST_WINDOW: f64 = 1e-11;
/// Events in one burst beyond which the solve reports chatter.
const BURST_LIMIT: usize = 64;

/// What a history row records.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Point {
    /// A sample at the output interval.
    Sample,
    /// The state after a transition: one row per event it pushed.
    Event,
    /// The state before an impact at a stop.
    BeforeImpact,
}

/// The start of the step to come: the derivative and evaluation there, the guards and the
/// offsets that arm them.
struct Phase<const N: usize> {
    f0: Full<N>,
    ev: Evaluation,
    guards: guards::Guards,
    offsets: [f64; guards::SLOTS],
}

/// Simulate one landing from first contact.
pub fn simulate<G, D, T, L, C, F>(
    gear: &Gear<G, D, T, L, C, F>,
    settings: &Settings,
) -> Result<Simulation, SolveError>
where
    G: GasSpring,
    D: Damper,
    T: Tyre,
    L: Lift,
    C: Control,
    F: Friction,
{
    match simulate_to_failure(gear, settings)? {
        (run, None) => Ok(run),
        (_, Some(error)) => Err(error),
    }
}

/// Simulate one landing from first contact, keeping what a failed solve had: the landing up
/// to the failure (its history, events and metrics so far) and the error, so that it can be
/// diagnosed. Invalid settings fail before the start.
pub fn simulate_to_failure<G, D, T, L, C, F>(
    gear: &Gear<G, D, T, L, C, F>,
    settings: &Settings,
) -> Result<(Simulation, Option<SolveError>), SolveError>
where
    G: GasSpring,
    D: Damper,
    T: Tyre,
    L: Lift,
    C: Control,
    F: Friction,
{
    settings.validate()?;
    Ok(redecide::solved(gear, settings))
}

struct Driver<'a, G, D, T, L, C, F, const N: usize, const M: usize> {
    gear: &'a Gear<G, D, T, L, C, F>,
    settings: &'a Settings,
    /// The two velocities share their scale; displacements and energy integrals have their own.
    tolerance: rk::Tolerance<N>,
    force_tol: f64,
    t: f64,
    y: Full<N>,
    mode: Mode,
    on_ground: bool,
    impact_loss: f64,
    /// Kinetic energy of the relative motion left when a strut sticks (its rate is zero there
    /// to the location's tolerance) [J].
    stick_loss: f64,
    samples: Vec<Sample>,
    events: Vec<Event>,
    next_output: usize,
    tracker: Tracker,
    steps: usize,
    rejected: usize,
    /// Stops at breakpoints and sample instants, bounded with the steps.
    stops: usize,
    /// Impacts at the stops.
    impacts: Vec<Impact>,
    /// Events that have their history row.
    events_recorded: usize,
    evaluations: usize,
    burst: (f64, usize),
    /// Force rates at the end of the last accepted step, reused as the next step's start.
    rate_cache: Option<(f64, [f64; 2])>,
    /// The same at the end of the trial step in hand, where they were needed before the step
    /// was finished (a locked phase's guard prediction).
    end_rate_cache: Option<(f64, [f64; 2])>,
    /// Lift and control breakpoints still ahead, latest first.
    breakpoints: Vec<f64>,
    /// A sampled controller's period [s] and its current hold.
    period: Option<f64>,
    /// The yield stress of a continuous law that commands the same throughout: the law is
    /// not called in the right-hand side.
    fixed_yield_stress: Option<f64>,
    hold: Option<Hold>,
    /// Index of the next sample instant `k · period`.
    next_sample: u64,
    /// The segments of the tyre's and the valve's piecewise-smooth laws the motion is on.
    tyre_segment: usize,
    valve_segment: usize,
    /// Whether the tyre or the valve has kinks to watch.
    kinks: bool,
    /// The elastic stop the strut is in contact with.
    in_stop: Option<Stop>,
    /// The friction's work in the stroking phases closed so far [J].
    friction_work: f64,
    /// Where the stroking phase under way began: stroke [m] and gas energy [J].
    friction_phase: Option<(f64, f64)>,
    /// How far beyond its stick band [N] the load of a strut stuck at its rate's resolution
    /// may lie: the valve force the unresolved rate leaves undetermined.
    stick_margin: f64,
    /// The last located zero of the stroke rate after a resolved stroke: its time [s] and how
    /// far it may move at the speed resolution (that over |s̈| there) [s]. A sample inside
    /// that window sees a mode another tolerance may not have reached yet.
    rate_zero: Option<(f64, f64)>,
    /// The largest |ṡ| at a step end of the stroking phase under way [m/s].
    phase_rate_max: f64,
    /// Accepted steps of the stroking phase under way.
    phase_steps: usize,
    /// The stick about to be applied is of a strut that crept to rest.
    creeping: bool,
    /// The wheel's spin and the axle's fore-aft motion, for a gear with spin-up.
    fore_aft: Option<fore_aft::ForeAft>,
    /// The earliest decision taken within the integration's error: when, its kind, and
    /// whether the first stroke's end was undecided then.
    branch: Option<(f64, branch::Decision, bool)>,
    /// How the locked phase under way approaches its force guard's zero.
    force_watch: branch::ForceWatch,
    /// When a load guard's dip inside the last step came within the error of zero (set while
    /// the step's crossings are sought, noted as a branch after).
    near_dip: std::cell::Cell<Option<f64>>,
    /// The rate along the flow [1/s] of a damper's kink guard at the end of the last accepted
    /// step, and that end's time: the next step's start, within the phase.
    kink_rate: std::cell::Cell<Option<(f64, f64)>>,
    /// What the stroking phase under way has learned of steps that cross `ṡ = 0`.
    approach: approach::Approach,
    /// When a step of the stroking phase under way ended grazing `ṡ = 0`, while it is not yet
    /// known whether the zero follows.
    pending_graze: Option<f64>,
    /// The damper's states are stiff: the steps take the additive kernel
    /// ([`Driver::watch_stiffness`]).
    stiff: bool,
    /// Accepted steps in a row that would switch the kernel.
    switch_votes: u32,
}

impl<
    'a,
    G: GasSpring,
    D: Damper,
    T: Tyre,
    L: Lift,
    C: Control,
    F: Friction,
    const N: usize,
    const M: usize,
> Driver<'a, G, D, T, L, C, F, N, M>
{
    /// Integrate the landing to its end; an error leaves the driver where it failed.
    fn integrate(&mut self) -> Result<(), SolveError> {
        if self.period.is_some() {
            // The coil is off before first contact; the first command is issued at t = 0.
            let m = self.gear.measurement(0.0, &Self::mech(&self.y));
            self.hold = Some(Hold {
                time: 0.0,
                command: self.gear.control().yield_stress(&m),
                initial: 0.0,
            });
        }
        let ev0 = self.evaluate(self.mode, 0.0, &self.y);
        self.push_event(EventKind::Touchdown, &ev0)?;
        self.settle()?;
        self.settle_grip()?;
        let duration = self.settings.duration;
        let mut h = (1.0e-4_f64).min(duration).min(self.settings.max_step);
        let mut control = rk::Controller::default();
        let mut phase = self.begin_phase(true);
        while self.t < duration {
            // Stops at sample instants count too: samples closer than the time resolves
            // would otherwise loop without stepping.
            if self.work() >= self.settings.max_steps {
                return Err(SolveError::TooManySteps {
                    time: self.t,
                    steps: self.work(),
                });
            }
            let limit = self.next_stop();
            if limit < duration && limit - self.t <= 1e-12 * limit.max(1.0) {
                // At a breakpoint or sample instant (reached by a step or by an event there):
                // the applied yield stress may jump.
                self.t = limit;
                self.stops += 1;
                self.arrive_at_stop()?;
                // The forces just after a jump of the applied yield stress (an on-off law) can
                // be the peak: no later point of the step sees them.
                phase = self.begin_phase(false);
                continue;
            }
            let mut h_try = h.min(limit - self.t).min(self.settings.max_step);
            if let Some((speed, deceleration)) = self.stroking_approach(&self.y, &phase.f0) {
                h_try = self.approach.limit(self.t, speed, deceleration, h_try);
            }
            let min_step = 1e-13 * self.t.abs().max(duration);
            if h_try < min_step && limit - self.t > min_step {
                return Err(SolveError::StepSizeTooSmall {
                    time: self.t,
                    step: h_try,
                });
            }
            let (t0, y0) = (self.t, self.y);
            let mut ev1 = phase.ev;
            let trial = self.step(
                t0,
                &y0,
                (&phase.f0, phase.ev.forces.gas),
                h_try.max(min_step.min(limit - t0)),
                &mut ev1,
            );
            let accepted = trial.error <= 1.0; // false for NaN too
            if !accepted {
                self.rejected += 1;
                h = control.reject(h_try, trial.error);
                if let Some(end) = self.stroking_approach(&trial.y1, &trial.f1) {
                    self.approach.rejected(h_try, trial.error, end);
                }
                if !trial.y1.iter().all(|v| v.is_finite()) && h < min_step {
                    return Err(SolveError::NonFinite { time: self.t });
                }
                continue;
            }
            self.steps += 1;
            h = control.accept(h_try, trial.error);
            self.watch_stiffness(&trial);
            if let Some((_, deceleration)) = self.stroking_approach(&y0, &phase.f0) {
                self.approach.accepted(t0, deceleration);
            }
            let new_guards = self.guards(self.mode, self.on_ground, &trial.y1, &ev1);
            let rates = branch::force_guard(&phase.guards)
                .is_some()
                .then(|| self.end_rates(&trial, &phase.f0, &phase.ev, &ev1));
            let crossing = self.earliest_crossing(
                &trial,
                (&y0, &phase.f0),
                (&phase.ev, &ev1),
                &phase.guards,
                &new_guards,
                &phase.offsets,
                rates,
            );
            if let Some(t) = self.near_dip.take() {
                self.note_branch(t, branch::Decision::Rest);
            }
            match crossing {
                None => {
                    self.finish_step(&trial, &phase.f0, &phase.ev, &ev1)?;
                    self.phase_rate_max = self.phase_rate_max.max(trial.y1.stroke_rate().abs());
                    self.phase_steps += 1;
                    self.check_graze(y0.stroke_rate());
                    self.watch_force_guard(&new_guards, &ev1);
                    if self.creeping_to_rest(y0.stroke_rate()) {
                        self.close_graze(true);
                        self.creeping = true;
                        self.transition(Guard::RateZero, &ev1)?;
                        phase = self.begin_phase(true);
                        self.restart(&mut control);
                        continue;
                    }
                    phase.f0 = trial.f1;
                    phase.ev = ev1;
                    phase.guards = new_guards;
                    // A guard that has risen clear of its slack now counts from zero.
                    for (offset, (kind, value)) in phase.offsets.iter_mut().zip(phase.guards) {
                        if value > self.slack(kind) {
                            *offset = 0.0;
                        }
                    }
                }
                Some((slot, t_event)) => {
                    // Redo the step to the event so that no stage sees the next mode's field.
                    let t0 = self.t;
                    let (y0, f_start, ev_start) = (self.y, phase.f0, phase.ev);
                    let mut cut = if t_event > t0 {
                        self.step(
                            t0,
                            &y0,
                            (&f_start, ev_start.forces.gas),
                            t_event - t0,
                            &mut ev1,
                        )
                    } else {
                        trial.clone()
                    };
                    // A stop is a known surface: put the stroke on it (the step's end differs
                    // from the located point by the local error).
                    let guard = phase.guards[slot].0;
                    let snapped = match guard {
                        Guard::TopStop => Some(cut.y1[X_L]),
                        Guard::BottomStop => Some(cut.y1[X_L] + self.gear.stroke_limit()),
                        _ => None,
                    };
                    if let Some(x_u) = snapped {
                        cut.y1[X_U] = x_u;
                    }
                    let (y_event, ev_event) = if t_event > t0 {
                        // The redone step's last stage evaluated its end; a snapped end anew.
                        let e = match snapped {
                            Some(_) => self.evaluate(self.mode, cut.t1(), &cut.y1),
                            None => ev1,
                        };
                        self.finish_step(&cut, &f_start, &ev_start, &e)?;
                        (cut.y1, e)
                    } else {
                        (y0, ev_start)
                    };
                    self.t = t_event;
                    self.y = y_event;
                    self.phase_rate_max = self.phase_rate_max.max(y_event.stroke_rate().abs());
                    self.phase_steps += 1;
                    self.force_guard_crossed(guard, &ev_event);
                    self.close_graze(guard == Guard::RateZero);
                    self.transition(guard, &ev_event)?;
                    phase = self.begin_phase(true);
                    // Restart prudently: the new field may be far stiffer than the old one.
                    h = h.min((t_event - t0).max(1e-6 * duration));
                    self.restart(&mut control);
                }
            }
        }
        self.close_graze(false);
        // A stroke still growing (or stuck) at the end of the run ends there.
        if self.mode == Mode::Stroking(Direction::Compression) || self.tracker.paused.is_some() {
            self.end_first_stroke();
        }
        Ok(())
    }

    /// Restart the step-size control after a switch: a locked mode's field is smooth from
    /// the switch on, a stroking one leaves rest through the valve law's `sqrt`.
    fn restart(&self, control: &mut rk::Controller) {
        if self.mode.is_locked() {
            control.restart_into_smooth_field();
        } else {
            control.restart();
        }
    }

    /// A stroking strut's speed in its direction [m/s] and its deceleration [m/s²] at `y` with
    /// derivative `f`: what [`approach::Approach`] reads. `None` in a locked mode. Inlined:
    /// the loop asks at every trial.
    #[inline(always)]
    fn stroking_approach(&self, y: &Full<N>, f: &Full<N>) -> Option<(f64, f64)> {
        let Mode::Stroking(direction) = self.mode else {
            return None;
        };
        let sign = direction.sign();
        Some((sign * y.stroke_rate(), -sign * f.stroke_rate()))
    }

    /// Start a phase at the current point: its right-hand side, the point observed for the
    /// metrics (and recorded, after a transition, as the events' rows), the guards armed.
    fn begin_phase(&mut self, after_transition: bool) -> Phase<N> {
        self.approach = approach::Approach::default();
        self.kink_rate.set(None);
        if after_transition {
            self.start_kernel();
        }
        let (f0, ev) = self.rhs(self.mode, self.t, &Self::head(&self.y), None);
        self.evaluations += 1;
        if after_transition {
            self.record(self.t, &self.y.clone(), &ev.clone(), Point::Event);
        }
        let y = self.y;
        self.observe(self.t, &y, &ev);
        let guards = self.guards(self.mode, self.on_ground, &self.y, &ev);
        let offsets = self.offsets(&guards);
        Phase {
            f0,
            ev,
            guards,
            offsets,
        }
    }
}
