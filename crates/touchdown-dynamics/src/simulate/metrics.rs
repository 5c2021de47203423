//! Extrema located inside steps: where the strut and tyre forces, the upper displacement and
//! velocity peak within a step, and the forces' rates along the motion; the tracker
//! (`tracker.rs`) keeps the running values.

use touchdown_core::{Control, Damper, Friction, GasSpring, Lift, Tyre};

use super::locate::{PEAK_THETA_TOL, locate};
use super::rhs::damper_states;
use super::{Driver, Full, STOP_WORK, Strut, V_L, V_U, VALVE_WORK, X_L};
use crate::gear::{Evaluation, Mode};
use crate::rk;
use crate::{Row, Sample};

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
    /// Locate and record the interior maxima and minima the metrics need: max x_u (ẋ_u = 0),
    /// min ẋ_u (ẍ_u = 0), peak tyre force and, during the first compression stroke, peak strut
    /// force (zero of their rate along the flow).
    pub(super) fn observe_extrema(
        &mut self,
        step: &rk::Step<N>,
        f0: &Full<N>,
        ev0: &Evaluation,
        ev1: &Evaluation,
    ) {
        let (r0, r1) = self.end_rates(step, f0, ev0, ev1);
        self.end_rate_cache = None;
        let mode = self.mode;
        let y0 = *step.start();
        let at = |theta: f64| {
            let y = step.interpolate(theta);
            let t = step.t0 + theta * step.h;
            let (f, ev) = self.rhs(mode, t, &Self::head(&y), None);
            (t, y, f, ev)
        };
        let mut found: [Option<f64>; 4] = [None; 4];
        // Max x_u: ẋ_u from + to -.
        let (v0, v1) = (y0[V_U], step.y1[V_U]);
        if v0 > 0.0 && v1 <= 0.0 {
            found[0] = Some(locate(
                &|th| step.interpolate_component(th, V_U),
                v0,
                v1,
                PEAK_THETA_TOL,
            ));
        }
        // Min ẋ_u: ẍ_u from - to +.
        let (a0, a1) = (f0[V_U], step.f1[V_U]);
        if a0 < 0.0 && a1 >= 0.0 {
            found[1] = Some(locate(&|th| -at(th).2[V_U], -a0, -a1, PEAK_THETA_TOL));
        }
        // Peaks of tyre and strut force: their rates along the flow from + to -, where the
        // peak could set a maximum.
        let rate_at = |slot: usize, th: f64| {
            let (t, y, f, ev) = at(th);
            if slot == 0 {
                self.tyre_rate(&y, &f)
            } else {
                self.force_rates(mode, t, &y, &f, &ev)[slot]
            }
        };
        let tracker = &self.tracker;
        let tyre_max = if tracker.rows.tyre.is_some() {
            tracker.tyre_force_max
        } else {
            f64::NEG_INFINITY
        };
        let tyre = (ev0.forces.tyre, ev1.forces.tyre);
        if r0[0] > 0.0
            && r1[0] <= 0.0
            && tyre.0 > 0.0
            && peak_may_exceed(tyre, (r0[0], r1[0]), step.h, tyre_max)
        {
            found[2] = Some(locate(&|th| rate_at(0, th), r0[0], r1[0], PEAK_THETA_TOL));
        }
        // In the first stroke or a stick that may end it, every peak counts for a metric.
        let strut_max = if tracker.rows.landing.is_some()
            && !tracker.first_stroke_open()
            && tracker.paused.is_none()
        {
            tracker.strut_force_peak
        } else {
            f64::NEG_INFINITY
        };
        let strut = (ev0.forces.strut, ev1.forces.strut);
        if r0[1] > 0.0 && r1[1] <= 0.0 && peak_may_exceed(strut, (r0[1], r1[1]), step.h, strut_max)
        {
            // Outside the first stroke, a peak counts for the landing's peak alone.
            found[3] = Some(locate(&|th| rate_at(1, th), r0[1], r1[1], PEAK_THETA_TOL));
        }
        // Evaluated first, observed after: the tracker cannot be borrowed while `at` is.
        let mut points: [Option<(f64, Full<N>, Evaluation)>; 4] = [None; 4];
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
                |p: &Option<(f64, Full<N>, Evaluation)>| p.as_ref().map_or(f64::INFINITY, |p| p.0);
            points.sort_by(|a, b| time(a).total_cmp(&time(b)));
        }
        for (t, y, ev) in points.iter().flatten() {
            self.observe(*t, y, ev);
        }
    }

    /// The tyre and strut force rates at the two ends of `step` (the start's derivative `f0`
    /// and evaluation `ev0`, the end's `ev1`), each computed once: the start's were the last
    /// step's end's, and the end's may have been asked for before the step was finished.
    pub(super) fn end_rates(
        &mut self,
        step: &rk::Step<N>,
        f0: &Full<N>,
        ev0: &Evaluation,
        ev1: &Evaluation,
    ) -> ([f64; 2], [f64; 2]) {
        let mode = self.mode;
        let cached = |cache: Option<(f64, [f64; 2])>, t: f64| {
            cache.and_then(|(at, r)| (at.to_bits() == t.to_bits()).then_some(r))
        };
        let r0 = cached(self.rate_cache, step.t0)
            .unwrap_or_else(|| self.force_rates(mode, step.t0, step.start(), f0, ev0));
        let r1 = cached(self.end_rate_cache.take(), step.t1())
            .unwrap_or_else(|| self.force_rates(mode, step.t1(), &step.y1, &step.f1, ev1));
        self.rate_cache = Some((step.t0, r0));
        self.end_rate_cache = Some((step.t1(), r1));
        (r0, r1)
    }

    /// Observe a point of the current mode for the metrics, with its history row at hand for
    /// the extrema it sets.
    pub(super) fn observe(&mut self, t: f64, y: &Full<N>, ev: &Evaluation) {
        let mode = self.mode;
        let row = self.row_maker(t, y, ev);
        self.tracker.observe_point(t, y, ev, mode, row);
    }

    /// A maker of the history row of `(t, y)` with evaluation `ev`, tagged as a sample. It
    /// borrows the point rather than copying it: most points set no extremum, and their row
    /// is never made.
    pub(super) fn row_maker<'p>(
        &self,
        t: f64,
        y: &'p Full<N>,
        ev: &'p Evaluation,
    ) -> impl Fn() -> Sample + use<'p, G, D, T, L, C, F, N, M> {
        let discrete = self.discrete();
        let drag = self.drag_at(t, ev.forces.tyre);
        move || super::record::row(t, y, ev, discrete, drag, Row::Sample)
    }

    /// `∫F_s ds` from touch-down to the state `y` [J], with every force of the strut: the gas
    /// spring's energy, the valve's dissipation, the friction's work and an elastic stop's.
    /// The efficiency's numerator, from the same strut force as its peak.
    pub(super) fn strut_work(&self, y: &Full<N>) -> f64 {
        let gas = self.gear.gas().energy(y.stroke());
        gas + y[VALVE_WORK] + self.friction_work_at(y, gas) + y[STOP_WORK]
    }

    /// The time step [s] of the force rates' differences.
    fn rate_delta(&self) -> f64 {
        1e-7 * self.settings.duration.min(1.0)
    }

    /// The tyre force's rate of change [N/s] along the flow at `y` with derivative `f`, by a
    /// central difference along the motion (zero off the ground).
    fn tyre_rate(&self, y: &Full<N>, f: &Full<N>) -> f64 {
        if !self.on_ground {
            return 0.0;
        }
        let delta = self.rate_delta();
        let tyre = self.gear.tyre();
        (tyre.contact_force(y[X_L] + delta * f[X_L], y[V_L] + delta * f[V_L])
            - tyre.contact_force(y[X_L] - delta * f[X_L], y[V_L] - delta * f[V_L]))
            / (2.0 * delta)
    }

    /// Rates of change [N/s] of the tyre force and the strut force along the flow at `(t, y)`
    /// with derivative `f` and evaluation `ev` there. The tyre's by central differences along
    /// the motion; the strut's, which costs a valve solve per point, by a forward difference
    /// from `ev`'s strut force: its error of order `δ F̈` moves the located peak by about `δ/2`
    /// (`δ` = 1e-7 s), which changes the peak force by a relative 1e-15. Only the force laws
    /// are evaluated, at the yield stress applied at `t + δ` (a lagging actuator's or a
    /// continuous law's moves along the flow too), except for the locked strut, whose
    /// constraint force needs the whole right-hand side.
    pub(super) fn force_rates(
        &self,
        mode: Mode,
        t: f64,
        y: &Full<N>,
        f: &Full<N>,
        ev: &Evaluation,
    ) -> [f64; 2] {
        let delta = self.rate_delta();
        let tyre_rate = self.tyre_rate(y, f);
        // The first compression stroke's peak is a metric; later ones count for the landing's
        // peak strut force.
        if mode.is_locked() && !self.tracker.first_stroke_open() {
            // Locked, the strut force is `(m_u F_t - m_l F_L) / M`: its rate from the tyre's and
            // the lift's, without a second evaluation of the gear.
            let a = self.gear.aircraft();
            let lift_rate = (self.gear.lift().force(t + delta) - ev.forces.lift) / delta;
            let strut_rate =
                (a.upper_mass() * tyre_rate - a.lower_mass() * lift_rate) / a.total_mass();
            return [tyre_rate, strut_rate];
        }
        if let Some(strut_rate) = self.strut_rate_in_closed_form(mode, y, f, ev, delta) {
            return [tyre_rate, strut_rate];
        }
        let y_ahead = y + f * delta;
        let ahead = if mode.is_locked() {
            self.evaluate(mode, t + delta, &y_ahead).forces.strut
        } else {
            // The gas force ahead from its stiffness: its error, of the stroke step squared, is
            // far below the difference's own.
            let (stroke, gas) = (y.stroke(), ev.forces.gas);
            let stiffness = self.gear.gas().stiffness_at_force(stroke, gas);
            let gas_ahead = gas + stiffness * (y_ahead.stroke() - stroke);
            let (stroke, rate) = (y_ahead.stroke(), y_ahead.stroke_rate());
            let tau = self.applied_yield_stress(t + delta, &Self::mech(&y_ahead));
            // A damper's states move the force too: its force reads them ahead.
            match (mode, damper_states(&y_ahead)) {
                (Mode::Stroking(direction), Some(states)) => self.gear.strut_force_with_states(
                    direction,
                    self.in_stop,
                    stroke,
                    rate,
                    tau,
                    gas_ahead,
                    (&states, self.valve_segment),
                ),
                _ => self.gear.strut_force_in_contact(
                    mode,
                    self.in_stop,
                    stroke,
                    rate,
                    tau,
                    gas_ahead,
                ),
            }
        };
        let strut_rate = (ahead - ev.forces.strut) / delta;
        [tyre_rate, strut_rate]
    }

    /// A stroking strut's force rate [N/s] without solving the valve again, where the yield
    /// stress is fixed, no elastic stop is in contact and the valve has its slope from its
    /// force ([`Damper::rate_slope`]): the gas stiffness times the stroke rate, the valve's
    /// slope times the stroke's acceleration, and the friction's change over `delta` (it
    /// follows the gas force). `None` elsewhere, where [`Driver::force_rates`] differentiates.
    fn strut_rate_in_closed_form(
        &self,
        mode: Mode,
        y: &Full<N>,
        f: &Full<N>,
        ev: &Evaluation,
        delta: f64,
    ) -> Option<f64> {
        let Mode::Stroking(direction) = mode else {
            return None;
        };
        if self.in_stop.is_some() {
            return None;
        }
        let sign = direction.sign();
        let (rate, acceleration) = (y.stroke_rate(), f.stroke_rate());
        let forces = &ev.forces;
        let valve_rate = if let (Some(s), Some(ds)) = (damper_states(y), damper_states(f)) {
            // A damper with states: its force's rate from its states' rates, under any law
            // (the command moves the force through the voltage's rate alone).
            let motion = (y.stroke(), rate, acceleration);
            self.gear
                .damper()
                .force_rate_with_states(&s, &ds, self.valve_segment, motion)?
        } else if self.fixed_yield_stress.is_none() {
            return None;
        } else if sign * rate > 0.0 {
            // Past `ṡ = 0` the valve law is continued at its breakaway value: no slope.
            let valve = forces.hydraulic - forces.friction;
            let slope = self
                .gear
                .damper()
                .rate_slope(rate, ev.yield_stress, valve)?;
            slope * acceleration
        } else {
            0.0
        };
        let stiffness = self.gear.gas().stiffness_at_force(y.stroke(), forces.gas);
        let gas_rate = stiffness * rate;
        let friction = self.gear.friction();
        let friction_rate = sign
            * (friction.force(forces.gas + gas_rate * delta) - friction.force(forces.gas))
            / delta;
        Some(gas_rate + valve_rate + friction_rate)
    }
}

/// Whether a force with `values` and `rates` (`r0 > 0 >= r1`) at the two ends of a step of
/// `h` [s] may peak inside it above `max`. Between two rates of opposite sign a force that
/// the step resolves is concave, below its tangents at both ends, so its peak is at most
/// where they meet. The test allows twice that rise above the larger end: a peak is only left
/// unlocated where it cannot set a maximum.
pub(super) fn peak_may_exceed(values: (f64, f64), rates: (f64, f64), h: f64, max: f64) -> bool {
    let ((f0, f1), (r0, r1)) = (values, rates);
    // The tangents F0 + r0 t and F1 + r1 (t - h) meet at t; r0 - r1 > 0.
    let t = ((f1 - f0 - r1 * h) / (r0 - r1)).clamp(0.0, h);
    let larger = if f0 > f1 { f0 } else { f1 };
    // At least both ends (up to rounding); NaN anywhere locates.
    let rise = f0 + r0 * t - larger;
    let bound = larger + 2.0 * rise;
    bound.is_nan() || bound >= max
}

#[cfg(test)]
mod tests {
    use super::peak_may_exceed;
    use proptest::prelude::*;

    #[test]
    fn a_peak_below_the_maximum_is_ruled_out_and_one_above_is_not() {
        // F = 1 - (t - 0.5)²: ends 0.75, rates ±1, peak 1 at t = 0.5; the tangents meet at 1.25,
        // a rise of 0.5, allowed twice: 1.75.
        let (values, rates) = ((0.75, 0.75), (1.0, -1.0));
        assert!(!peak_may_exceed(values, rates, 1.0, 1.76));
        assert!(peak_may_exceed(values, rates, 1.0, 1.74));
        assert!(peak_may_exceed(values, rates, 1.0, 1.0));
        assert!(peak_may_exceed(values, rates, 1.0, f64::NEG_INFINITY));
        assert!(peak_may_exceed((f64::NAN, 0.75), rates, 1.0, 1e9));
    }

    proptest! {
        /// A sinusoid of amplitude 1-1e6 N about a mean of ±1e6 N, over a step of up to a third
        /// of its period holding its peak: a maximum below the true peak is never ruled out.
        #[test]
        fn a_resolved_peak_above_the_maximum_is_never_ruled_out(
            amplitude in 1.0..1e6_f64, mean in -1e6..1e6_f64, omega in 1.0..1e3_f64,
            span in 0.01..2.0_f64, before in 0.01..0.99_f64, below in 1e-9..1.0_f64,
        ) {
            let h = span / omega;
            let phase = std::f64::consts::FRAC_PI_2 - before * span;
            let force = |t: f64| mean + amplitude * (omega * t + phase).sin();
            let rate = |t: f64| amplitude * omega * (omega * t + phase).cos();
            let peak = mean + amplitude;
            let max = peak - below * amplitude;
            prop_assert!(peak_may_exceed((force(0.0), force(h)), (rate(0.0), rate(h)), h, max));
        }
    }
}
