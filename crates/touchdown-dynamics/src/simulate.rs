//! The hybrid driver: integrates one mode at a time, locates every switch on the dense output,
//! redoes the step up to it, applies the transition, and records history, events and metrics.

use nalgebra::SVector;
use roots::{Convergency, find_root_regula_falsi};
use touchdown_core::{Control, Damper, GasSpring, Hold, Lift, Tyre};

use crate::findings::{self, Impact, Stop};
use crate::gear::{Direction, Evaluation, Gear, Mode, State};
use crate::rk;
use crate::settings::{Settings, SolveError};
use crate::{EnergyAccount, Event, EventKind, Metrics, Row, Sample, Simulation};

/// Integrated state: `[x_u, ẋ_u, x_l, ẋ_l, valve dissipation, tyre work, work against lift]`.
type Full = SVector<f64, 7>;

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

/// Which switch a guard watches. A guard is positive while its mode holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Guard {
    /// Locked at the top: breakout load minus the locking force.
    Breakout,
    /// Stroking: the stroke rate in the stroking direction.
    RateZero,
    /// Extending: the stroke.
    TopStop,
    /// Compressing: the stroke left.
    BottomStop,
    /// Stuck: the stick band minus the load on the fluid.
    Slip,
    /// On the bottom stop: the locking force minus the rebound load.
    Release,
    /// The tyre's contact margin, signed so that it is positive in the current contact state.
    Contact,
    /// An unused slot: always `+∞`.
    Never,
}

impl Guard {
    /// A function of the state alone (no force law): checkable inside a step on the dense
    /// output at no cost.
    fn of_state_alone(self) -> bool {
        matches!(
            self,
            Self::RateZero | Self::TopStop | Self::BottomStop | Self::Contact
        )
    }
}

/// Guard values, by slot: the mode's guard, the stop guard, the contact guard.
type Guards = [(Guard, f64); 3];

/// Simulate one landing from first contact.
pub fn simulate<G, D, T, L, C>(
    gear: &Gear<G, D, T, L, C>,
    settings: &Settings,
) -> Result<Simulation, SolveError>
where
    G: GasSpring,
    D: Damper,
    T: Tyre,
    L: Lift,
    C: Control,
{
    settings.validate()?;
    Driver::new(gear, settings).run()
}

struct Driver<'a, G, D, T, L, C> {
    gear: &'a Gear<G, D, T, L, C>,
    settings: &'a Settings,
    atol: Full,
    force_tol: f64,
    t: f64,
    y: Full,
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
    /// Lift and control breakpoints still ahead, latest first.
    breakpoints: Vec<f64>,
    /// A sampled controller's period [s] and its current hold.
    period: Option<f64>,
    hold: Option<Hold>,
    /// Index of the next sample instant `k · period`.
    next_sample: u64,
}

impl<'a, G: GasSpring, D: Damper, T: Tyre, L: Lift, C: Control> Driver<'a, G, D, T, L, C> {
    fn new(gear: &'a Gear<G, D, T, L, C>, settings: &'a Settings) -> Self {
        let a = gear.aircraft();
        let energy_scale = a
            .touchdown_energy()
            .max(a.total_weight() * gear.stroke_limit());
        let mut atol = Full::repeat(settings.atol);
        for i in 4..7 {
            atol[i] = settings.atol * energy_scale;
        }
        let y0 = gear.initial_state();
        let mut y = Full::zeros();
        y.fixed_rows_mut::<4>(0).copy_from(&y0);
        let mut breakpoints: Vec<f64> = (gear.lift().breakpoints().iter())
            .chain(gear.control().breakpoints())
            .copied()
            .filter(|&b| b > 0.0 && b < settings.duration)
            .collect();
        breakpoints.sort_by(|a, b| b.total_cmp(a));
        let period = gear
            .control()
            .sample_period()
            .filter(|p| p.is_finite() && *p > 0.0);
        Self {
            gear,
            settings,
            atol,
            force_tol: 1e-10 * (a.total_weight() + gear.gas().force(0.0)),
            t: 0.0,
            y,
            mode: Mode::LockedTop,
            on_ground: true,
            impact_loss: 0.0,
            stick_loss: 0.0,
            // One allocation for the whole history: regrowing it costs copies and, for a
            // history this size, page mappings that serialise parallel runs.
            samples: Vec::with_capacity(
                (settings.duration / settings.output_interval) as usize + 64,
            ),
            events: Vec::new(),
            next_output: 0,
            tracker: Tracker {
                upper_velocity_min: f64::INFINITY,
                stroke_limit: gear.stroke_limit(),
                rtol: settings.rtol,
                atol: settings.atol,
                ..Tracker::default()
            },
            steps: 0,
            rejected: 0,
            stops: 0,
            impacts: Vec::new(),
            events_recorded: 0,
            evaluations: 0,
            burst: (0.0, 0),
            breakpoints,
            period,
            rate_cache: None,
            hold: None,
            next_sample: 1,
        }
    }

    fn mech(y: &Full) -> State {
        y.fixed_rows::<4>(0).into_owned()
    }

    /// The yield stress applied at `(t, y)` [Pa]: the sampled command's held response, or the
    /// continuous law's.
    fn applied_yield_stress(&self, t: f64, y: &Full) -> f64 {
        match &self.hold {
            Some(hold) => self.gear.control().applied(hold, t),
            None => self.gear.yield_stress(t, &Self::mech(y)),
        }
    }

    /// The gear's evaluation in `mode` at `(t, y)`: forces and the mechanical derivative.
    fn evaluate(&self, mode: Mode, t: f64, y: &Full) -> Evaluation {
        let tau = self.applied_yield_stress(t, y);
        self.gear
            .evaluate_on_ground(mode, self.on_ground, t, &Self::mech(y), tau)
    }

    /// The full right-hand side in `mode`.
    fn rhs(&self, mode: Mode, t: f64, y: &Full) -> (Full, Evaluation) {
        let ev = self.evaluate(mode, t, y);
        let d = ev.derivative;
        let rate = y[1] - y[3];
        let valve_power = if mode.is_locked() {
            0.0
        } else {
            ev.forces.hydraulic * rate
        };
        let full = Full::from([
            d[0],
            d[1],
            d[2],
            d[3],
            valve_power,
            ev.forces.tyre * y[3],
            ev.forces.lift * y[1],
        ]);
        (full, ev)
    }

    fn guards(&self, mode: Mode, on_ground: bool, y: &Full, ev: &Evaluation) -> Guards {
        let f = &ev.forces;
        let never = (Guard::Never, f64::INFINITY);
        let state = |kind| (kind, self.state_guard(kind, mode, on_ground, y));
        let (first, second) = match mode {
            Mode::LockedTop => ((Guard::Breakout, f.gas + f.breakaway - f.locking), never),
            Mode::Stuck => (
                (Guard::Slip, f.breakaway - (f.locking - f.gas).abs()),
                never,
            ),
            Mode::LockedBottom => ((Guard::Release, f.locking - (f.gas - f.breakaway)), never),
            Mode::Stroking(Direction::Compression) => {
                (state(Guard::RateZero), state(Guard::BottomStop))
            }
            Mode::Stroking(Direction::Extension) => (state(Guard::RateZero), state(Guard::TopStop)),
        };
        [first, second, state(Guard::Contact)]
    }

    /// The value of a guard of the state alone ([`Guard::of_state_alone`]); infinite for the
    /// others.
    fn state_guard(&self, kind: Guard, mode: Mode, on_ground: bool, y: &Full) -> f64 {
        let stroke = y[0] - y[2];
        match (kind, mode) {
            (Guard::RateZero, Mode::Stroking(dir)) => dir.sign() * (y[1] - y[3]),
            (Guard::BottomStop, _) => self.gear.stroke_limit() - stroke,
            (Guard::TopStop, _) => stroke,
            (Guard::Contact, _) => {
                let margin = self.gear.tyre().contact_margin(y[2], y[3]);
                if on_ground { margin } else { -margin }
            }
            _ => f64::INFINITY,
        }
    }

    /// How far below its starting value an unarmed guard (one that starts a phase at or below
    /// zero) may go before it counts as crossed: guards that start at zero must first rise.
    fn slack(&self, guard: Guard) -> f64 {
        match guard {
            Guard::Breakout | Guard::Slip | Guard::Release => self.force_tol,
            Guard::RateZero | Guard::TopStop | Guard::BottomStop | Guard::Contact => {
                self.settings.atol
            }
            Guard::Never => 0.0,
        }
    }

    /// The offsets that arm a phase's guards: zero for a guard that starts positive; for one
    /// that starts at or below zero, its slack below the starting value. A switch point comes
    /// from the step redone up to it, which differs from the dense output the zero was found on
    /// by the local error: a guard may start the next phase below zero by about `atol`, and if
    /// it then rose and fell back within one step, a fixed slack would miss the crossing.
    fn offsets(&self, g: &Guards) -> [f64; 3] {
        g.map(|(kind, value)| {
            if value > 0.0 {
                0.0
            } else {
                self.slack(kind) - value
            }
        })
    }

    fn run(mut self) -> Result<Simulation, SolveError> {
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
        let duration = self.settings.duration;
        let mut h = (1.0e-4_f64).min(duration).min(self.settings.max_step);
        let mut control = rk::Controller::default();
        let (mut f0, mut ev) = self.rhs(self.mode, self.t, &self.y);
        self.evaluations += 1;
        self.record(self.t, &self.y.clone(), &ev.clone(), Point::Event);
        self.tracker.observe_point(self.t, &self.y, &ev, self.mode);
        let mut guards = self.guards(self.mode, self.on_ground, &self.y, &ev);
        let mut offsets = self.offsets(&guards);
        while self.t < duration {
            // Stops at sample instants count too: samples closer than the time resolves
            // would otherwise loop without stepping.
            if self.steps + self.rejected + self.stops >= self.settings.max_steps {
                return Err(SolveError::TooManySteps {
                    time: self.t,
                    steps: self.steps + self.rejected + self.stops,
                });
            }
            let limit = self.next_stop();
            if limit < duration && limit - self.t <= 1e-12 * limit.max(1.0) {
                // At a breakpoint or sample instant (reached by a step or by an event there):
                // the applied yield stress may jump.
                self.t = limit;
                self.stops += 1;
                self.arrive_at_stop()?;
                let (f, e) = self.rhs(self.mode, self.t, &self.y);
                self.evaluations += 1;
                f0 = f;
                ev = e;
                // The forces just after a jump of the applied yield stress (an on-off law) can
                // be the peak: no later point of the step sees them.
                self.tracker.observe_point(self.t, &self.y, &ev, self.mode);
                guards = self.guards(self.mode, self.on_ground, &self.y, &ev);
                offsets = self.offsets(&guards);
                continue;
            }
            let h_try = h.min(limit - self.t).min(self.settings.max_step);
            let min_step = 1e-13 * self.t.abs().max(duration);
            if h_try < min_step && limit - self.t > min_step {
                return Err(SolveError::StepSizeTooSmall {
                    time: self.t,
                    step: h_try,
                });
            }
            let (t0, y0) = (self.t, self.y);
            let (trial, ev1) = self.step(t0, &y0, &f0, h_try.max(min_step.min(limit - t0)));
            let accepted = trial.error <= 1.0; // false for NaN too
            if !accepted {
                self.rejected += 1;
                h = control.reject(h_try, trial.error);
                if !trial.y1.iter().all(|v| v.is_finite()) && h < min_step {
                    return Err(SolveError::NonFinite { time: self.t });
                }
                continue;
            }
            self.steps += 1;
            h = control.accept(h_try, trial.error);
            let new_guards = self.guards(self.mode, self.on_ground, &trial.y1, &ev1);
            match self.earliest_crossing(&trial, &guards, &new_guards, &offsets) {
                None => {
                    self.finish_step(&trial, &f0, &ev, &ev1);
                    f0 = trial.f1;
                    ev = ev1;
                    guards = new_guards;
                    // A guard that has risen clear of its slack now counts from zero.
                    for (offset, (kind, value)) in offsets.iter_mut().zip(guards) {
                        if value > self.slack(kind) {
                            *offset = 0.0;
                        }
                    }
                }
                Some((slot, t_event)) => {
                    // Redo the step to the event so that no stage sees the next mode's field.
                    let t0 = self.t;
                    let (y0, f_start, ev_start) = (self.y, f0, ev);
                    let mut cut = if t_event > t0 {
                        self.step(t0, &y0, &f_start, t_event - t0).0
                    } else {
                        trial.clone()
                    };
                    // A stop is a known surface: put the stroke on it (the step's end differs
                    // from the located point by the local error).
                    match guards[slot].0 {
                        Guard::TopStop => cut.y1[0] = cut.y1[2],
                        Guard::BottomStop => cut.y1[0] = cut.y1[2] + self.gear.stroke_limit(),
                        _ => {}
                    }
                    let (y_event, ev_event) = if t_event > t0 {
                        let e = self.evaluate(self.mode, cut.t1(), &cut.y1);
                        self.finish_step(&cut, &f_start, &ev_start, &e);
                        (cut.y1, e)
                    } else {
                        (y0, ev_start)
                    };
                    self.t = t_event;
                    self.y = y_event;
                    self.transition(guards[slot].0, &ev_event)?;
                    let (f, e) = self.rhs(self.mode, self.t, &self.y);
                    self.evaluations += 1;
                    f0 = f;
                    ev = e;
                    self.record(self.t, &self.y.clone(), &ev.clone(), Point::Event);
                    self.tracker.observe_point(self.t, &self.y, &ev, self.mode);
                    guards = self.guards(self.mode, self.on_ground, &self.y, &ev);
                    offsets = self.offsets(&guards);
                    // Restart prudently: the new field may be far stiffer than the old one.
                    h = h.min((t_event - t0).max(1e-6 * duration));
                    control.restart();
                }
            }
        }
        // A stroke still growing (or stuck) at the end of the run ends there.
        if self.mode == Mode::Stroking(Direction::Compression) || self.tracker.paused.is_some() {
            self.end_first_stroke();
        }
        Ok(self.finish())
    }

    /// The next time the integration must stop at: a breakpoint, a sample instant, the end.
    fn next_stop(&self) -> f64 {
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
    fn arrive_at_stop(&mut self) -> Result<(), SolveError> {
        self.rate_cache = None;
        while self.breakpoints.last().is_some_and(|&b| b <= self.t) {
            self.breakpoints.pop();
        }
        if let (Some(p), Some(old)) = (self.period, self.hold) {
            let due = self.next_sample as f64 * p;
            if (self.t - due).abs() <= 1e-12 * due.max(1.0) {
                let control = self.gear.control();
                let m = self.gear.measurement(self.t, &Self::mech(&self.y));
                let initial = control.applied(&old, self.t);
                self.hold = Some(Hold {
                    time: self.t,
                    command: control.yield_stress(&m),
                    initial,
                });
                self.next_sample += 1;
            }
        }
        self.settle()
    }

    /// One trial step in the current mode, with the evaluation at its end (the last stage is
    /// evaluated there, so its forces come for free).
    fn step(&mut self, t0: f64, y0: &Full, f0: &Full, h: f64) -> (rk::Step<7>, Evaluation) {
        let mode = self.mode;
        let mut count = 0;
        let mut last = None;
        let mut f = |t: f64, y: &Full| {
            count += 1;
            let (d, e) = self.rhs(mode, t, y);
            last = Some(e);
            d
        };
        let s = rk::step(&mut f, t0, y0, f0, h, self.settings.rtol, &self.atol);
        self.evaluations += count;
        let end = last.unwrap_or_else(|| self.evaluate(mode, s.t1(), &s.y1));
        (s, end)
    }

    /// The first guard that crosses within the step, and when. A guard of the state alone that
    /// is positive at both ends is also checked inside the step, so that a dip below zero and
    /// back (a wheel that touches and leaves within one step) is not missed.
    fn earliest_crossing(
        &self,
        step: &rk::Step<7>,
        before: &Guards,
        after: &Guards,
        offsets: &[f64; 3],
    ) -> Option<(usize, f64)> {
        const INSIDE: [f64; 3] = [0.25, 0.5, 0.75];
        let mut inside: [Option<Full>; 3] = [None; 3];
        let mut best: Option<(usize, f64)> = None;
        for slot in 0..3 {
            let (kind, offset) = (before[slot].0, offsets[slot]);
            let (g0, g1) = (before[slot].1 + offset, after[slot].1 + offset);
            let positive = g0 > 0.0; // false for NaN
            if !positive {
                continue;
            }
            let state_only = kind.of_state_alone();
            let end = if g1 <= 0.0 {
                Some((1.0, g1))
            } else if state_only {
                INSIDE.iter().enumerate().find_map(|(i, &theta)| {
                    let y = *inside[i].get_or_insert_with(|| step.interpolate(theta));
                    let g = self.state_guard(kind, self.mode, self.on_ground, &y) + offset;
                    (g <= 0.0).then_some((theta, g))
                })
            } else {
                None
            };
            let Some((theta_end, g_end)) = end else {
                continue;
            };
            let value = |u: f64| {
                let theta = u * theta_end;
                let y = step.interpolate(theta);
                if state_only {
                    return self.state_guard(kind, self.mode, self.on_ground, &y) + offset;
                }
                let ev = self.evaluate(self.mode, step.t0 + theta * step.h, &y);
                self.guards(self.mode, self.on_ground, &y, &ev)[slot].1 + offset
            };
            let theta = theta_end * locate(&value, g0, g_end, EVENT_THETA_TOL);
            let t = step.t0 + theta * step.h;
            if best.is_none_or(|(_, tb)| t < tb) {
                best = Some((slot, t));
            }
        }
        best
    }

    /// Bookkeeping for an accepted step that ends without a switch: extrema inside it, the
    /// sampled history, and the step's end point.
    fn finish_step(&mut self, step: &rk::Step<7>, f0: &Full, ev0: &Evaluation, ev1: &Evaluation) {
        self.observe_extrema(step, f0, ev0, ev1);
        let dt = self.settings.output_interval;
        loop {
            let t_out = self.next_output as f64 * dt;
            if t_out > step.t1() || t_out > self.settings.duration * (1.0 + 1e-12) {
                break;
            }
            // A sample at the instant of the row before it (the start, an event) would repeat it.
            let repeated = self
                .samples
                .last()
                .is_some_and(|last| last.time.to_bits() == t_out.to_bits());
            if t_out >= step.t0 && !repeated {
                let y = step.at(t_out);
                let ev = self.evaluate(self.mode, t_out, &y);
                self.record(t_out, &y, &ev, Point::Sample);
            }
            self.next_output += 1;
        }
        self.t = step.t1();
        self.y = step.y1;
        self.check_energy(&step.y1);
        self.tracker.observe_point(self.t, &self.y, ev1, self.mode);
    }

    /// Locate and record the interior maxima and minima the metrics need: max x_u (ẋ_u = 0),
    /// min ẋ_u (ẍ_u = 0), peak tyre force and, during the first compression stroke, peak strut
    /// force (zero of their rate along the flow).
    fn observe_extrema(
        &mut self,
        step: &rk::Step<7>,
        f0: &Full,
        ev0: &Evaluation,
        ev1: &Evaluation,
    ) {
        let mode = self.mode;
        let y0 = step.interpolate(0.0);
        let at = |theta: f64| {
            let y = step.interpolate(theta);
            let t = step.t0 + theta * step.h;
            let (f, ev) = self.rhs(mode, t, &y);
            (t, y, f, ev)
        };
        let mut found: [Option<f64>; 4] = [None; 4];
        // Max x_u: ẋ_u from + to -.
        let (v0, v1) = (y0[1], step.y1[1]);
        if v0 > 0.0 && v1 <= 0.0 {
            found[0] = Some(locate(
                &|th| step.interpolate(th)[1],
                v0,
                v1,
                PEAK_THETA_TOL,
            ));
        }
        // Min ẋ_u: ẍ_u from - to +.
        let (a0, a1) = (f0[1], step.f1[1]);
        if a0 < 0.0 && a1 >= 0.0 {
            found[1] = Some(locate(&|th| -at(th).2[1], -a0, -a1, PEAK_THETA_TOL));
        }
        // Peaks of tyre and strut force: their rates along the flow from + to -.
        let r0 = match self.rate_cache {
            Some((t, r)) if t.to_bits() == step.t0.to_bits() => r,
            _ => self.force_rates(mode, step.t0, &y0, f0, ev0),
        };
        let r1 = self.force_rates(mode, step.t1(), &step.y1, &step.f1, ev1);
        let rate_at = |slot: usize, th: f64| {
            let (t, y, f, ev) = at(th);
            self.force_rates(mode, t, &y, &f, &ev)[slot]
        };
        if r0[0] > 0.0 && r1[0] <= 0.0 && ev0.forces.tyre > 0.0 {
            found[2] = Some(locate(&|th| rate_at(0, th), r0[0], r1[0], PEAK_THETA_TOL));
        }
        let strut_peak = r0[1] > 0.0 && r1[1] <= 0.0;
        let mut later_peak = None;
        if self.tracker.first_stroke_open() && strut_peak {
            found[3] = Some(locate(&|th| rate_at(1, th), r0[1], r1[1], PEAK_THETA_TOL));
        } else if strut_peak {
            // A later peak counts for the landing's peak alone, not the first-stroke metrics.
            let theta = locate(&|th| rate_at(1, th), r0[1], r1[1], PEAK_THETA_TOL);
            later_peak = Some(at(theta).3.forces.strut);
        }
        // Evaluated first, observed after: the tracker cannot be borrowed while `at` is.
        let mut points: [Option<(f64, Full, Evaluation)>; 4] = [None; 4];
        for (point, theta) in points.iter_mut().zip(found) {
            if let Some(theta) = theta {
                let (t, y, _, ev) = at(theta);
                *point = Some((t, y, ev));
            }
        }
        self.rate_cache = Some((step.t1(), r1));
        // In time order: the max stroke's time follows the latest point of a compression.
        if points.iter().flatten().count() > 1 {
            let time =
                |p: &Option<(f64, Full, Evaluation)>| p.as_ref().map_or(f64::INFINITY, |p| p.0);
            points.sort_by(|a, b| time(a).total_cmp(&time(b)));
        }
        for (t, y, ev) in points.iter().flatten() {
            self.tracker.observe_point(*t, y, ev, mode);
        }
        if let Some(peak) = later_peak {
            self.tracker.strut_force_peak = self.tracker.strut_force_peak.max(peak);
        }
    }

    /// Rates of change [N/s] of the tyre force and the strut force along the flow at `(t, y)`
    /// with derivative `f` and evaluation `ev` there. The tyre's by central differences along
    /// the motion; the strut's, which costs a valve solve per point, by a forward difference
    /// from `ev`'s strut force: its error of order `δ F̈` moves the located peak by about `δ/2`
    /// (`δ` = 1e-7 s), which changes the peak force by a relative 1e-15. Only the force laws
    /// are evaluated, at the yield stress applied at `t + δ` (a lagging actuator's or a
    /// continuous law's moves along the flow too), except for the locked strut, whose
    /// constraint force needs the whole right-hand side.
    fn force_rates(&self, mode: Mode, t: f64, y: &Full, f: &Full, ev: &Evaluation) -> [f64; 2] {
        let delta = 1e-7 * self.settings.duration.min(1.0);
        let tyre = self.gear.tyre();
        let tyre_rate = if self.on_ground {
            (tyre.contact_force(y[2] + delta * f[2], y[3] + delta * f[3])
                - tyre.contact_force(y[2] - delta * f[2], y[3] - delta * f[3]))
                / (2.0 * delta)
        } else {
            0.0
        };
        // The first compression stroke's peak is a metric; later ones count for the landing's
        // peak strut force.
        let y_ahead = y + f * delta;
        let ahead = if mode.is_locked() {
            self.evaluate(mode, t + delta, &y_ahead).forces.strut
        } else {
            self.gear.strut_force(
                mode,
                y_ahead[0] - y_ahead[2],
                y_ahead[1] - y_ahead[3],
                self.applied_yield_stress(t + delta, &y_ahead),
            )
        };
        let strut_rate = (ahead - ev.forces.strut) / delta;
        [tyre_rate, strut_rate]
    }

    /// Apply the switch a guard reported, then settle into a consistent mode.
    fn transition(&mut self, guard: Guard, ev: &Evaluation) -> Result<(), SolveError> {
        self.rate_cache = None;
        match guard {
            Guard::Breakout => {
                self.mode = Mode::Stroking(Direction::Compression);
                self.push_event(EventKind::Breakout, ev)?;
            }
            Guard::Release => {
                self.mode = Mode::Stroking(Direction::Extension);
                self.push_event(EventKind::Rebound, ev)?;
            }
            Guard::Slip => {
                let dir = Direction::of(ev.forces.locking - ev.forces.gas);
                self.mode = Mode::Stroking(dir);
                self.tracker.slip(dir);
                self.push_event(EventKind::Slip(dir), ev)?;
            }
            Guard::RateZero => {
                let was = self.mode;
                self.stick_loss += self.lock_velocities();
                let compressing = was == Mode::Stroking(Direction::Compression);
                let e = self.evaluate(Mode::Stuck, self.t, &self.y);
                let load = e.forces.locking - e.forces.gas;
                if load.abs() <= e.forces.breakaway + self.force_tol && e.forces.breakaway > 0.0 {
                    if compressing {
                        let gas = self.gear.gas().energy(self.y[0] - self.y[2]);
                        self.tracker.pause_first_stroke(self.t, &self.y, gas);
                    }
                    self.mode = Mode::Stuck;
                    self.push_event(EventKind::Stick, &e)?;
                } else {
                    let dir = Direction::of(load);
                    // A rate that only touches zero and compresses on does not end the stroke.
                    if compressing && dir == Direction::Extension {
                        self.end_first_stroke();
                    }
                    self.mode = Mode::Stroking(dir);
                    if Mode::Stroking(dir) != was {
                        self.push_event(EventKind::Reversal(dir), &e)?;
                    }
                }
            }
            Guard::TopStop | Guard::BottomStop => {
                let (kind, mode) = if guard == Guard::TopStop {
                    (EventKind::TopOut, Mode::LockedTop)
                } else {
                    self.end_first_stroke();
                    (EventKind::Bottoming, Mode::LockedBottom)
                };
                // The state before, then the plastic impact: momentum kept, relative motion lost.
                self.record(self.t, &self.y.clone(), ev, Point::BeforeImpact);
                let rate = self.y[1] - self.y[3];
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
                self.y[0] = self.y[2] + stroke;
                self.mode = mode;
                let e = self.evaluate(self.mode, self.t, &self.y);
                self.push_event(kind, &e)?;
            }
            // Its value is +∞: it never crosses.
            Guard::Never => {}
            Guard::Contact => {
                self.on_ground = !self.on_ground;
                let kind = if self.on_ground {
                    EventKind::Contact
                } else {
                    EventKind::LiftOff
                };
                self.push_event(kind, ev)?;
            }
        }
        if guard == Guard::Contact {
            self.settle_mode()
        } else {
            self.settle()
        }
    }

    fn end_first_stroke(&mut self) {
        let gas = self.gear.gas().energy(self.y[0] - self.y[2]);
        self.tracker.end_first_stroke(self.t, &self.y, gas);
    }

    /// Give both masses their common, momentum-weighted velocity; the kinetic energy of their
    /// relative motion that this removes [J]: all of it at an impact on a stop, a trace at a
    /// stick (the rate is zero there to the location's tolerance).
    fn lock_velocities(&mut self) -> f64 {
        let a = self.gear.aircraft();
        let (m_u, m_l) = (a.upper_mass(), a.lower_mass());
        let v = (m_u * self.y[1] + m_l * self.y[3]) / a.total_mass();
        let rate = self.y[1] - self.y[3];
        self.y[1] = v;
        self.y[3] = v;
        0.5 * a.reduced_mass() * rate * rate
    }

    /// Settle the tyre contact and the mode after a transition (e.g. a top-out under a load
    /// beyond breakout leaves the top stop at once).
    fn settle(&mut self) -> Result<(), SolveError> {
        self.settle_contact()?;
        self.settle_mode()
    }

    /// A state reset (a plastic impact) can unload or load the tyre at once. Not after a
    /// located contact switch: the state there is the redone step's end, off the located zero
    /// by the step's local error, which can exceed the slack and would switch straight back.
    fn settle_contact(&mut self) -> Result<(), SolveError> {
        let margin = self.gear.tyre().contact_margin(self.y[2], self.y[3]);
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
    fn settle_mode(&mut self) -> Result<(), SolveError> {
        for _ in 0..4 {
            let e = self.evaluate(self.mode, self.t, &self.y);
            let f = e.forces;
            let tol = self.force_tol;
            let next = match self.mode {
                Mode::LockedTop if f.locking > f.gas + f.breakaway + tol => {
                    Some((Mode::Stroking(Direction::Compression), EventKind::Breakout))
                }
                Mode::LockedBottom if f.locking < f.gas - f.breakaway - tol => {
                    Some((Mode::Stroking(Direction::Extension), EventKind::Rebound))
                }
                Mode::Stuck if (f.locking - f.gas).abs() > f.breakaway + tol => {
                    let dir = Direction::of(f.locking - f.gas);
                    self.tracker.slip(dir);
                    Some((Mode::Stroking(dir), EventKind::Slip(dir)))
                }
                _ => None,
            };
            match next {
                Some((mode, kind)) => {
                    self.mode = mode;
                    self.push_event(kind, &e)?;
                }
                None => return Ok(()),
            }
        }
        Ok(())
    }

    fn push_event(&mut self, kind: EventKind, ev: &Evaluation) -> Result<(), SolveError> {
        let window = BURST_WINDOW * self.settings.duration;
        if self.t - self.burst.0 <= window && !self.events.is_empty() {
            self.burst.1 += 1;
            if self.burst.1 > BURST_LIMIT {
                return Err(SolveError::EventChatter {
                    time: self.t,
                    events: self.burst.1,
                });
            }
        } else {
            self.burst = (self.t, 1);
        }
        if self.events.len() >= self.settings.max_events {
            return Err(SolveError::TooManyEvents {
                time: self.t,
                events: self.events.len(),
            });
        }
        self.events.push(Event {
            time: self.t,
            kind,
            stroke: self.y[0] - self.y[2],
            stroke_rate: self.y[1] - self.y[3],
            strut_force: ev.forces.strut,
            tyre_force: ev.forces.tyre,
        });
        Ok(())
    }

    /// Add rows to the history: a sample, the state before an impact, or one row for each
    /// event pushed since the last event row (a transition may push several).
    fn record(&mut self, t: f64, y: &Full, ev: &Evaluation, point: Point) {
        self.tracker.strut_force_peak = self.tracker.strut_force_peak.max(ev.forces.strut);
        match point {
            Point::Sample => self.push_row(t, y, ev, Row::Sample),
            Point::BeforeImpact => {
                self.check_energy(y);
                self.push_row(t, y, ev, Row::BeforeImpact);
            }
            Point::Event => {
                self.check_energy(y);
                for i in self.events_recorded.min(self.events.len())..self.events.len() {
                    let kind = self.events[i].kind;
                    self.push_row(t, y, ev, Row::Event(kind));
                }
                self.events_recorded = self.events.len();
            }
        }
    }

    fn push_row(&mut self, t: f64, y: &Full, ev: &Evaluation, row: Row) {
        self.samples.push(Sample {
            time: t,
            upper_displacement: y[0],
            upper_velocity: y[1],
            lower_displacement: y[2],
            lower_velocity: y[3],
            upper_acceleration: ev.derivative[1],
            lower_acceleration: ev.derivative[3],
            stroke: y[0] - y[2],
            stroke_rate: y[1] - y[3],
            gas_force: ev.forces.gas,
            hydraulic_force: ev.forces.hydraulic,
            strut_force: ev.forces.strut,
            tyre_force: ev.forces.tyre,
            lift_force: ev.forces.lift,
            yield_stress: ev.yield_stress,
            commanded_yield_stress: self.hold.map_or(ev.yield_stress, |h| h.command),
            mode: self.mode,
            on_ground: self.on_ground,
            row,
        });
    }

    /// Track the largest energy residual, at step ends and event points.
    fn check_energy(&mut self, y: &Full) {
        let residual = self.account(y).residual;
        self.tracker.residual_max = self.tracker.residual_max.max(residual.abs());
    }

    fn account(&self, y: &Full) -> EnergyAccount {
        let a = self.gear.aircraft();
        let (m_u, m_l, g) = (a.upper_mass(), a.lower_mass(), a.gravity());
        let kinetic = 0.5 * (m_u * y[1] * y[1] + m_l * y[3] * y[3]);
        let potential = -g * (m_u * y[0] + m_l * y[2]);
        let gas = self.gear.gas().energy(y[0] - y[2]);
        let tyre_stored = self.gear.tyre().stored_energy(y[2]);
        let initial = a.touchdown_energy();
        let total =
            kinetic + potential + gas + y[5] + y[4] + y[6] + self.impact_loss + self.stick_loss;
        let scale = initial.max(a.total_weight() * self.gear.stroke_limit());
        EnergyAccount {
            initial_kinetic: initial,
            kinetic,
            potential,
            gas,
            tyre_stored,
            lift_work: y[6],
            valve_dissipation: y[4],
            tyre_dissipation: y[5] - tyre_stored,
            impact_loss: self.impact_loss,
            stick_loss: self.stick_loss,
            residual: (total - initial) / scale,
        }
    }

    fn finish(self) -> Simulation {
        let energy = self.account(&self.y);
        let a = self.gear.aircraft();
        let t = &self.tracker;
        let efficiency = t.first_stroke.and_then(|fs| {
            let denom = t.strut_force_max * fs.stroke;
            (denom > 0.0).then(|| fs.work / denom)
        });
        let metrics = Metrics {
            stroke_max: t.stroke_max,
            time_of_stroke_max: t.time_of_stroke_max,
            strut_force_max: t.strut_force_max,
            tyre_force_max: t.tyre_force_max,
            upper_displacement_max: t.upper_displacement_max,
            upper_velocity_min: t.upper_velocity_min,
            efficiency,
            load_factor: t.tyre_force_max / a.total_weight(),
            first_stroke_end: t.first_stroke.map(|fs| fs.time),
            energy_residual_max: t.residual_max.max(energy.residual.abs()),
            strut_force_peak: t.strut_force_peak.max(t.strut_force_max),
            bottomed: self.impacts.iter().any(|i| i.stop == Stop::Bottom),
            topped_out: self.impacts.iter().any(|i| i.stop == Stop::Top),
        };
        let warnings = findings::warnings(
            &metrics,
            &self.events,
            &self.impacts,
            self.settings.duration,
        );
        Simulation {
            samples: self.samples,
            events: self.events,
            metrics,
            energy,
            steps: self.steps,
            rejected_steps: self.rejected,
            evaluations: self.evaluations,
            impacts: self.impacts,
            warnings,
        }
    }
}

/// Running drop-test metrics.
#[derive(Debug, Clone, Copy, Default)]
struct Tracker {
    stroke_max: f64,
    time_of_stroke_max: f64,
    strut_force_max: f64,
    tyre_force_max: f64,
    upper_displacement_max: f64,
    upper_velocity_min: f64,
    first_stroke: Option<FirstStroke>,
    /// A stick that may end the first stroke, and the peak strut force while stuck.
    paused: Option<(FirstStroke, f64)>,
    broke_out: bool,
    /// The last point observed was in a locked mode.
    was_locked: bool,
    /// The gear's stroke limit [m].
    stroke_limit: f64,
    /// The integration's tolerances, for the noise on a stroke.
    rtol: f64,
    atol: f64,
    /// The max stroke was set in the compression phase still running.
    max_in_phase: bool,
    /// The largest stroke seen in a locked mode without passing the max [m]: the max's
    /// plateau with its round-off drift.
    held_level: f64,
    residual_max: f64,
    /// The largest strut force at any point, locked phases included [N].
    strut_force_peak: f64,
}

/// The end of the first compression stroke: when, at what stroke, and `∫F_s ds` up to it.
#[derive(Debug, Clone, Copy)]
struct FirstStroke {
    time: f64,
    stroke: f64,
    work: f64,
}

impl Tracker {
    /// Still in the first compression stroke (not ended, not paused in a stick).
    fn first_stroke_open(&self) -> bool {
        self.first_stroke.is_none() && self.paused.is_none()
    }

    /// A stick ends the first compression stroke unless the strut slips on in compression
    /// (a law can lock it for a moment early in the stroke): keep the end pending until then.
    fn pause_first_stroke(&mut self, t: f64, y: &Full, gas: f64) {
        if self.first_stroke_open() && self.broke_out {
            self.paused = Some((
                FirstStroke {
                    time: t,
                    stroke: y[0] - y[2],
                    work: gas + y[4],
                },
                0.0,
            ));
        }
    }

    /// Leaving a stick: compression resumes the first stroke (its stuck phase counts);
    /// extension confirms the end at the stick.
    fn slip(&mut self, direction: Direction) {
        if let Some((end, peak)) = self.paused.take() {
            match direction {
                Direction::Compression => self.strut_force_max = self.strut_force_max.max(peak),
                Direction::Extension => self.first_stroke = Some(end),
            }
        }
    }

    fn observe_point(&mut self, t: f64, y: &Full, ev: &Evaluation, mode: Mode) {
        // On the bottom stop the stroke is the limit, but `(x_l + S) - x_l` may miss `S` by an
        // ulp either way: snapped, a later bottoming cannot displace the first.
        let stroke = y[0] - y[2];
        let round_off = 4.0 * f64::EPSILON * (y[0].abs() + y[2].abs());
        let stroke = if stroke >= self.stroke_limit - round_off {
            self.stroke_limit
        } else {
            stroke
        };
        // Strictly greater keeps the first time of a plateau. A locked strut holds its stroke,
        // which drifts by round-off only, up to the point where it is released: the margin
        // ignores that drift. Stroking, a margin would bias the time early (by
        // sqrt(2 margin / s̈) at a stick), so there is none.
        let held = mode.is_locked() || self.was_locked;
        self.was_locked = mode.is_locked();
        // The level a point must pass: the max so far, or the drifted stroke of a hold on it,
        // so that the drift does not count once the strut strokes again.
        let level = self.stroke_max.max(self.held_level);
        let margin = if held { 1e-12 } else { 0.0 };
        // Extending, the stroke falls: a point there above the max (just after a slip or a
        // rebound from a plateau) is above it by the local error only.
        let extending = mode == Mode::Stroking(Direction::Extension);
        // Compressing, the stroke rises: once the max is set in a compression phase, every
        // later point of that phase is truly above it, even one the local error puts a little
        // below. Without this, a flat approach to a stick (ṡ → 0 at a small s̈) leaves the time
        // early by up to sqrt(2 error / s̈).
        let compressing = mode == Mode::Stroking(Direction::Compression);
        let noise = self.atol + self.rtol * stroke.abs();
        if compressing && self.max_in_phase && stroke > level - noise {
            self.stroke_max = self.stroke_max.max(stroke);
            self.time_of_stroke_max = t;
        } else if stroke > level + margin && !extending {
            self.stroke_max = stroke;
            self.time_of_stroke_max = t;
            self.max_in_phase = compressing;
        } else if held {
            self.held_level = self.held_level.max(stroke);
        }
        self.max_in_phase &= compressing;
        self.tyre_force_max = self.tyre_force_max.max(ev.forces.tyre);
        self.upper_displacement_max = self.upper_displacement_max.max(y[0]);
        self.upper_velocity_min = self.upper_velocity_min.min(y[1]);
        self.strut_force_peak = self.strut_force_peak.max(ev.forces.strut);
        if self.first_stroke_open() {
            self.strut_force_max = self.strut_force_max.max(ev.forces.strut);
        } else if let Some((_, peak)) = &mut self.paused {
            *peak = peak.max(ev.forces.strut);
        }
        if mode != Mode::LockedTop {
            self.broke_out = true;
        }
    }

    /// `gas` is the gas spring's energy at the current stroke [J].
    fn end_first_stroke(&mut self, t: f64, y: &Full, gas: f64) {
        if let Some((end, _)) = self.paused.take() {
            self.first_stroke = self.first_stroke.or(Some(end));
        }
        if self.first_stroke.is_none() && self.broke_out {
            // ∫F_s ds = ∫(F_g + F_h) ṡ dt = gas energy + valve dissipation.
            self.first_stroke = Some(FirstStroke {
                time: t,
                stroke: y[0] - y[2],
                work: gas + y[4],
            });
        }
    }
}

/// Tolerance on the located fraction of a step for a switch: its time is reported and the
/// next mode starts there.
const EVENT_THETA_TOL: f64 = 1e-13;

/// Tolerance on the located fraction of a step for an extremum, whose value alone is reported.
/// At a smooth extremum the value errs by `½ |g''| (δθ h)²`: for a step that resolves the
/// curvature, a relative 1e-15 or less at `δθ = 1e-7`.
const PEAK_THETA_TOL: f64 = 1e-7;

struct ThetaConvergence(f64);

impl Convergency<f64> for ThetaConvergence {
    fn is_root_found(&mut self, value: f64) -> bool {
        value == 0.0
    }
    fn is_converged(&mut self, a: f64, b: f64) -> bool {
        (a - b).abs() <= self.0
    }
    fn is_iteration_limit_reached(&mut self, iter: usize) -> bool {
        iter >= 100
    }
}

/// The zero in `[0, 1]`, to within `tol`, of a function with `g_start > 0` at 0 and
/// `g_end <= 0` at 1, by the Illinois method (`roots`' regula falsi), falling back to
/// bisection. Illinois takes one evaluation per iteration and closes the bracket from both
/// sides; `roots`' Brent evaluates twice per iteration and, on a rate known only to a forward
/// difference's round-off, can stall near the root for dozens of them.
fn locate(g: &dyn Fn(f64) -> f64, g_start: f64, g_end: f64, tol: f64) -> f64 {
    if g_end == 0.0 {
        return 1.0;
    }
    // The ends are known: the method's first two evaluations are free.
    let known = |theta: f64| {
        if theta <= 0.0 {
            g_start
        } else if theta >= 1.0 {
            g_end
        } else {
            g(theta)
        }
    };
    let root =
        find_root_regula_falsi(0.0, 1.0, known, &mut ThetaConvergence(tol)).unwrap_or_else(|_| {
            let (mut a, mut b) = (0.0, 1.0);
            while b - a > tol {
                let m = 0.5 * (a + b);
                if g(m) > 0.0 { a = m } else { b = m }
            }
            b
        });
    root.clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    #[test]
    fn locate_finds_a_smooth_zero_to_its_tolerance() {
        let root = 0.3141592653589793;
        let g = |x: f64| (root - x) * (1.0 + x * x);
        let found = locate(&g, g(0.0), g(1.0), EVENT_THETA_TOL);
        assert!((found - root).abs() <= 2.0 * EVENT_THETA_TOL, "{found}");
    }

    #[test]
    fn locate_takes_few_evaluations_on_a_rate_known_to_round_off() {
        // A forward-difference rate: its zero is fuzzy at the level of round-off over δ.
        let calls = Cell::new(0);
        let delta = 1e-7;
        let force = |x: f64| 26_000.0 * (1.0 - (x - 0.6).powi(2));
        let rate = |x: f64| {
            calls.set(calls.get() + 1);
            (force(x + delta) - force(x)) / delta
        };
        let found = locate(&rate, 1.0, -1.0, PEAK_THETA_TOL);
        assert!((found - 0.6).abs() < 1e-6, "{found}");
        assert!(calls.get() <= 12, "{} evaluations", calls.get());
        // The known ends are not evaluated again.
        calls.set(0);
        locate(&rate, 1.0, -1.0, EVENT_THETA_TOL);
        assert!(calls.get() <= 60, "{} evaluations", calls.get());
    }
}
