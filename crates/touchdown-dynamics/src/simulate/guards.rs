//! The guards: one function per switch, positive while its mode holds, and the location of
//! their zeros on the dense output.

use nalgebra::SVector;
use touchdown_core::{Control, Damper, Friction, GasSpring, Lift, Tyre};

use super::locate::{EVENT_THETA_TOL, hermite_dip, locate};
use super::rhs::damper_states;
use super::{Driver, Full, HEAD, Strut, V_L, V_U, WITH_STATES, X_L};
use crate::gear::{Direction, Evaluation, Mode};
use crate::rk;

/// Which switch a guard watches. A guard is positive while its mode holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Guard {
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
    /// In an elastic stop: its contact margin (deflection, or force over stiffness).
    StopContact,
    /// The distance to the nearest kink of a piecewise-smooth force law (a measured tyre curve
    /// on the ground, a metering pin while stroking) from inside the segment held.
    Kink,
    /// An unused slot: always `+∞`.
    Never,
}

impl Guard {
    /// A function of the state alone (no force law): checkable inside a step on the dense
    /// output at no cost.
    pub(super) fn of_state_alone(self) -> bool {
        matches!(
            self,
            Self::RateZero
                | Self::TopStop
                | Self::BottomStop
                | Self::Contact
                | Self::StopContact
                | Self::Kink
        )
    }
}

/// The number of guard slots.
pub(super) const SLOTS: usize = 4;

/// Guard values, by slot: the mode's guard, the stop guard, the contact guard, the kink guard.
pub(super) type Guards = [(Guard, f64); SLOTS];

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
    pub(super) fn guards(
        &self,
        mode: Mode,
        on_ground: bool,
        y: &Full<N>,
        ev: &Evaluation,
    ) -> Guards {
        let f = &ev.forces;
        let never = (Guard::Never, f64::INFINITY);
        let head = Self::head(y);
        let state = |kind| (kind, self.state_guard(kind, mode, on_ground, &head));
        let (first, second) = match mode {
            Mode::LockedTop => (
                (Guard::Breakout, f.elastic + f.breakaway - f.locking),
                never,
            ),
            Mode::Stuck => (
                (
                    Guard::Slip,
                    f.breakaway + self.stick_margin - (f.locking - f.elastic).abs(),
                ),
                never,
            ),
            Mode::LockedBottom => (
                (Guard::Release, f.locking - (f.elastic - f.breakaway)),
                never,
            ),
            // In an elastic stop, the stop's contact; else the stop ahead.
            Mode::Stroking(_) if self.in_stop.is_some() => {
                (state(Guard::RateZero), state(Guard::StopContact))
            }
            Mode::Stroking(Direction::Compression) => {
                (state(Guard::RateZero), state(Guard::BottomStop))
            }
            Mode::Stroking(Direction::Extension) => (state(Guard::RateZero), state(Guard::TopStop)),
        };
        // A gear without kinked laws leaves the kink slot unused, at no cost.
        let kink = if self.kinks {
            state(Guard::Kink)
        } else {
            never
        };
        [first, second, state(Guard::Contact), kink]
    }

    /// The value of a guard of the state alone ([`Guard::of_state_alone`]) at `y`, a vector
    /// that leads with the motion (the kink guard of a damper with states reads them too);
    /// infinite for the others.
    pub(super) fn state_guard<const K: usize>(
        &self,
        kind: Guard,
        mode: Mode,
        on_ground: bool,
        y: &SVector<f64, K>,
    ) -> f64 {
        let stroke = y.stroke();
        match (kind, mode) {
            (Guard::RateZero, Mode::Stroking(dir)) => dir.sign() * (y.stroke_rate()),
            (Guard::BottomStop, _) => self.gear.stroke_limit() - stroke,
            (Guard::TopStop, _) => stroke,
            (Guard::Contact, _) => {
                let margin = self.gear.tyre().contact_margin(y[X_L], y[V_L]);
                if on_ground { margin } else { -margin }
            }
            (Guard::StopContact, _) => match self.in_stop {
                Some(stop) => self.gear.stops().contact_margin(
                    stop,
                    stroke,
                    y.stroke_rate(),
                    self.gear.stroke_limit(),
                ),
                None => f64::INFINITY,
            },
            (Guard::Kink, _) => {
                let tyre = if on_ground {
                    self.gear.tyre().kink_margin(self.tyre_segment, y[X_L])
                } else {
                    f64::INFINITY
                };
                let damper = self.gear.damper();
                let valve = if mode.is_locked() {
                    f64::INFINITY
                } else {
                    damper.kink_margin(self.valve_segment, stroke)
                };
                // A damper's states switch branch in every mode: held, its inner motion goes on.
                let states = match damper_states(y) {
                    Some(s) => {
                        let margin =
                            damper.state_margin(self.valve_segment, &s, stroke, y.stroke_rate());
                        margin + self.branch_margin_resolution(y)
                    }
                    None => f64::INFINITY,
                };
                tyre.min(valve).min(states)
            }
            _ => f64::INFINITY,
        }
    }

    /// The velocity [m/s] within which a damper's branch margin (a velocity,
    /// [`Damper::state_margin`]) is inside the integration's error at `y`: `atol + rtol
    /// max(|ẋ_u|, |ẋ_l|)`. Its kink guard is the margin plus this, so a branch switches where
    /// the margin passes it below zero. A held strut's states relax to rest, where the margin
    /// hovers at zero by rounding; crossings there would switch the branch every step.
    pub(super) fn branch_margin_resolution<const K: usize>(&self, y: &SVector<f64, K>) -> f64 {
        self.settings.atol + self.settings.rtol * y[V_U].abs().max(y[V_L].abs())
    }

    /// How far below its starting value an unarmed guard (one that starts a phase at or below
    /// zero) may go before it counts as crossed: guards that start at zero must first rise.
    pub(super) fn slack(&self, guard: Guard) -> f64 {
        match guard {
            Guard::Breakout | Guard::Slip | Guard::Release => self.force_tol,
            Guard::RateZero
            | Guard::TopStop
            | Guard::BottomStop
            | Guard::Contact
            | Guard::StopContact
            | Guard::Kink => self.settings.atol,
            Guard::Never => 0.0,
        }
    }

    /// The offsets that arm a phase's guards: zero for a guard that starts positive; for one
    /// that starts at or below zero, its slack below the starting value. A switch point comes
    /// from the step redone up to it, which differs from the dense output the zero was found on
    /// by the local error: a guard may start the next phase below zero by about `atol`, and if
    /// it then rose and fell back within one step, a fixed slack would miss the crossing.
    pub(super) fn offsets(&self, g: &Guards) -> [f64; SLOTS] {
        g.map(|(kind, value)| {
            if value > 0.0 {
                0.0
            } else {
                self.slack(kind) - value
            }
        })
    }

    /// The first guard that crosses within the step, and when. A guard of the state alone that
    /// is positive at both ends is also checked inside the step, so that a dip below zero and
    /// back (a wheel that touches and leaves within one step) is not missed.
    /// `rates` are the tyre and strut force rates at the step's two ends, where the phase has
    /// a force guard; `start` the step's start and the derivative there.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn earliest_crossing(
        &self,
        step: &rk::Step<N>,
        start: (&Full<N>, &Full<N>),
        ends: (&Evaluation, &Evaluation),
        before: &Guards,
        after: &Guards,
        offsets: &[f64; SLOTS],
        rates: Option<([f64; 2], [f64; 2])>,
    ) -> Option<(usize, f64)> {
        const INSIDE: [f64; 3] = [0.25, 0.5, 0.75];
        // The sampled guards of the state alone read the motion alone: a damper's states
        // only enter the kink guard, which a gear with them checks by its dip.
        let mut inside: [Option<SVector<f64, HEAD>>; 3] = [None; 3];
        let mut best: Option<(usize, f64)> = None;
        for slot in 0..SLOTS {
            let (kind, offset) = (before[slot].0, offsets[slot]);
            let (g0, g1) = (before[slot].1 + offset, after[slot].1 + offset);
            let positive = g0 > 0.0; // false for NaN
            if !positive {
                continue;
            }
            let state_only = kind.of_state_alone();
            let end = if g1 <= 0.0 {
                Some((1.0, g1))
            } else if kind == Guard::Kink && N >= WITH_STATES {
                self.kink_dip(step, start, (before[slot].1, after[slot].1))
                    .and_then(|theta| {
                        let y: SVector<f64, M> = step.interpolate_head(theta);
                        let g = self.state_guard(kind, self.mode, self.on_ground, &y) + offset;
                        (g <= 0.0).then_some((theta, g))
                    })
            } else if state_only {
                INSIDE.iter().enumerate().find_map(|(i, &theta)| {
                    let y = *inside[i].get_or_insert_with(|| step.interpolate_head(theta));
                    let g = self.state_guard(kind, self.mode, self.on_ground, &y) + offset;
                    (g <= 0.0).then_some((theta, g))
                })
            } else {
                // A load guard costs an evaluation inside the step: only where the cubic
                // through its values and rates at the step's ends, or the parabola through its
                // last three step ends, dips inside this step.
                let (g0, g1) = (before[slot].1, after[slot].1);
                rates
                    .and_then(|(r0, r1)| {
                        let d0 = force_guard_rate(kind, ends.0, r0[1]);
                        let d1 = force_guard_rate(kind, ends.1, r1[1]);
                        hermite_dip(g0, d0, g1, d1, step.h)
                    })
                    .map(|theta| step.t0 + theta * step.h)
                    .or_else(|| {
                        self.force_watch
                            .predicted_dip((step.t0, g0), (step.t1(), g1))
                    })
                    .and_then(|t| {
                        let theta = (t - step.t0) / step.h;
                        let y = step.interpolate(theta);
                        let ev = self.evaluate(self.mode, t, &y);
                        let g = self.guards(self.mode, self.on_ground, &y, &ev)[slot].1 + offset;
                        // A dip to within the error of zero, crossing or not, is a decision
                        // another tolerance may take the other way.
                        if g.abs() <= self.force_resolution(&ev) + self.stick_margin {
                            self.near_dip.set(Some(t));
                        }
                        (g <= 0.0).then_some((theta, g))
                    })
            };
            let Some((theta_end, g_end)) = end else {
                continue;
            };
            let value = |u: f64| {
                let theta = u * theta_end;
                if state_only {
                    let g = if kind == Guard::Kink {
                        let y: SVector<f64, M> = step.interpolate_head(theta);
                        self.state_guard(kind, self.mode, self.on_ground, &y)
                    } else {
                        let y: SVector<f64, HEAD> = step.interpolate_head(theta);
                        self.state_guard(kind, self.mode, self.on_ground, &y)
                    };
                    return g + offset;
                }
                let y = step.interpolate(theta);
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
    /// Where inside `step` the kink guard of a damper with states (its branch's margin) may
    /// dip below zero and back: the minimum of the cubic through its values `g` and its rates
    /// along the flow at the step's ends ([`hermite_dip`]), the rates by forward differences
    /// and the start's that of the last step's end: one margin a step, where sampling its
    /// inside at three points takes three interpolations and three margins; a dip the cubic
    /// shows is checked wherever in the step it lies, not at three points.
    fn kink_dip(
        &self,
        step: &rk::Step<N>,
        (y0, f0): (&Full<N>, &Full<N>),
        (g0, g1): (f64, f64),
    ) -> Option<f64> {
        let delta = 1e-7 * step.h;
        let rate = |y: &Full<N>, f: &Full<N>, g: f64| {
            let ahead: SVector<f64, M> = rk::head(&(y + f * delta));
            (self.state_guard(Guard::Kink, self.mode, self.on_ground, &ahead) - g) / delta
        };
        let d0 = match self.kink_rate.get() {
            // The same instant to the bit: the last accepted step ended here.
            Some((t, d)) if t.to_bits() == step.t0.to_bits() => d,
            _ => rate(y0, f0, g0),
        };
        let d1 = rate(&step.y1, &step.f1, g1);
        self.kink_rate.set(Some((step.t1(), d1)));
        hermite_dip(g0, d0, g1, d1, step.h)
    }
}

/// The rate [N/s] of a locked phase's force guard `kind`, from the locking force's rate
/// `locking_rate` at the evaluation `e` (the strut's held load in a locked mode; the gas
/// force and the breakaway load are constant while the stroke is held, up to a control law's
/// change of the yield stress, which the prediction leaves out).
pub(super) fn force_guard_rate(kind: Guard, e: &Evaluation, locking_rate: f64) -> f64 {
    let f = &e.forces;
    match kind {
        Guard::Breakout => -locking_rate,
        Guard::Slip => -(f.locking - f.elastic).signum() * locking_rate,
        Guard::Release => locking_rate,
        _ => f64::NAN,
    }
}
