//! Branch-sensitive decisions: a discrete choice (stick or stroke on, a stop reached or not,
//! lift-off or not) taken with a margin inside what the integration resolves. At another
//! tolerance such a landing may take the other branch, and every metric set from then on may
//! change by far more than the tolerance; the landing says which ones.

use touchdown_core::{Control, Damper, Friction, GasSpring, Lift, Tyre};

use super::guards::{Guard, Guards};
use super::tracker::Revisits;
use super::{Driver, Full, Strut, V_L, V_U};
use crate::gear::{Evaluation, Mode};
use crate::{BranchSensitive, EventKind, Metrics};

/// A margin counts as inside the integration's error when it is below this many times the
/// resolution of what it compares (`rtol` of the forces, `atol + rtol |v|` of a rate, `atol +
/// rtol S` of the stroke): the local error bound, grown by the steps since.
pub const BRANCH_FACTOR: f64 = 10.0;

/// The approach of a locked phase's force guard (breakout, slip, release) to zero: its value at
/// the last step end [N], and when it came within the error of zero while falling.
#[derive(Debug, Clone, Copy)]
pub(super) struct ForceWatch {
    last: f64,
    close: Option<f64>,
    /// The step end before the last, `(t, value)`: with the step's two ends, the parabola
    /// that predicts a dip inside the next step.
    before: Option<(f64, f64)>,
    last_t: f64,
}

impl Default for ForceWatch {
    fn default() -> Self {
        Self {
            last: f64::INFINITY,
            close: None,
            before: None,
            last_t: f64::NAN,
        }
    }
}

impl ForceWatch {
    /// Where the parabola through the step end before the last, `(t0, g0)` and `(t1, g1)` has
    /// a minimum inside `(t0, t1)` that falls below a quarter of the ends' smaller value: a
    /// dip of the guard the ends do not show. The time of that minimum.
    pub(super) fn predicted_dip(&self, (t0, g0): (f64, f64), (t1, g1): (f64, f64)) -> Option<f64> {
        let (tm, gm) = self.before?;
        if !(tm < t0 && t0 < t1) || self.last_t.to_bits() != t0.to_bits() {
            return None;
        }
        let (d1, d2) = ((g0 - gm) / (t0 - tm), (g1 - g0) / (t1 - t0));
        let c = (d2 - d1) / (t1 - tm);
        if c.is_nan() || c <= 0.0 {
            return None;
        }
        let t = 0.5 * (t0 + t1) - d2 / (2.0 * c);
        let p = g0 + d2 * (t - t0) + c * (t - t0) * (t - t1);
        (t > t0 && t < t1 && p < 0.25 * g0.min(g1)).then_some(t)
    }
}

/// The value of the force guard among `guards`, if the phase has one.
pub(super) fn force_guard(guards: &Guards) -> Option<f64> {
    guards
        .iter()
        .find(|(g, _)| matches!(g, Guard::Breakout | Guard::Slip | Guard::Release))
        .map(|(_, v)| *v)
}

/// The kind of a branch-sensitive decision.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Decision {
    /// Stick or stroke on where the stroke rate reaches or grazes zero.
    Rest,
    /// The bottom stop reached or not.
    Bottom,
    /// The top stop reached or not.
    Top,
    /// The tyre leaving the ground or touching it again, or not.
    Contact,
    /// A sampled control law's command, taken within the resolution of a switching surface
    /// across which it jumps.
    Law,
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
    /// Keep the earliest branch-sensitive decision, at time `t`.
    /// Whether the first stroke's end was still undecided then (open, or paused in a stick it
    /// may slip out of in compression) is kept with it.
    pub(super) fn note_branch(&mut self, t: f64, decision: Decision) {
        if self.branch.is_none_or(|(t0, ..)| t < t0) {
            let first_undecided = self.tracker.first_stroke.is_none();
            self.branch = Some((t, decision, first_undecided));
        }
        self.tracker.after_decision.get_or_insert(Revisits::NONE);
    }

    /// The force [N] below which a stick decision on the evaluation `e` is inside the
    /// integration's error.
    pub(super) fn force_resolution(&self, e: &Evaluation) -> f64 {
        let f = &e.forces;
        BRANCH_FACTOR
            * (self.settings.rtol * (f.locking.abs() + f.elastic.abs() + f.breakaway)
                + self.force_tol)
    }

    /// The speed [m/s] below which a rate at `y` is inside the integration's error.
    pub(super) fn speed_resolution(&self, y: &Full<N>) -> f64 {
        BRANCH_FACTOR * (self.settings.atol + self.settings.rtol * y[V_U].abs().max(y[V_L].abs()))
    }

    /// At a located zero of the stroke rate: whether the stick decision, `|load| <= band`,
    /// had a margin inside the error.
    /// `widened` [N] is how far the band was widened for a strut that crept to rest: a load in
    /// the widening is held by what the integration leaves unresolved, so its stick hangs on
    /// the tolerance too.
    pub(super) fn check_rest(&mut self, e: &Evaluation, load: f64, band: f64, widened: f64) {
        // A zero before the phase ever resolved its rate is the tail of its start from rest
        // (a breakout, a slip): a load at its band's edge is leaving it, and a stick there
        // would slip at once; the decision is the load's direction, not a margin.
        if widened == 0.0 && self.phase_rate_max <= self.speed_resolution(&self.y) {
            return;
        }
        let resolution = self.force_resolution(e);
        let near_edge = (load.abs() - band).abs() <= resolution;
        let in_widening = widened > 0.0 && load.abs() > band - widened - resolution;
        if e.forces.breakaway > 0.0 && (near_edge || in_widening) {
            self.note_branch(self.t, Decision::Rest);
        }
    }

    /// After a step with no located switch: a stroke rate that fell from a resolved value to
    /// within the error of zero without crossing it, with a load the stick band would hold,
    /// is a zero another tolerance may find (and stick at). It is noted once the rate leaves
    /// without a zero found ([`Driver::close_graze`]): where the next steps find the zero,
    /// every tolerance does, and the stick's own margin decides ([`Driver::check_rest`]).
    pub(super) fn check_graze(&mut self, previous_rate: f64) {
        let grazing = self.grazes(previous_rate);
        match (grazing, self.pending_graze.take()) {
            (true, pending) => self.pending_graze = Some(pending.unwrap_or(self.t)),
            (false, Some(t)) => self.note_branch(t, Decision::Rest),
            (false, None) => {}
        }
    }

    /// Whether the step just taken ended grazing `ṡ = 0` (see [`Driver::check_graze`]).
    fn grazes(&self, previous_rate: f64) -> bool {
        let Mode::Stroking(direction) = self.mode else {
            return false;
        };
        let rate = direction.sign() * self.y.stroke_rate();
        let resolution = self.speed_resolution(&self.y);
        let falling = rate < direction.sign() * previous_rate;
        if !(falling && rate <= resolution && self.phase_rate_max > 10.0 * resolution) {
            return false;
        }
        let e = self.evaluate(Mode::Stuck, self.t, &self.y);
        let load = e.forces.locking - e.forces.elastic;
        e.forces.breakaway > 0.0
            && load.abs() <= e.forces.breakaway + self.force_tol + self.force_resolution(&e)
    }

    /// A graze awaiting its outcome ends: dropped where the phase ends at the zero it
    /// approached (`at_zero`), noted otherwise.
    pub(super) fn close_graze(&mut self, at_zero: bool) {
        if let Some(t) = self.pending_graze.take()
            && !at_zero
        {
            self.note_branch(t, Decision::Rest);
        }
    }

    /// After a step with no located switch, in a locked phase: a load that came within the
    /// error of its band's edge and turned back without crossing is a slip (or breakout)
    /// another tolerance may take.
    pub(super) fn watch_force_guard(&mut self, guards: &Guards, e: &Evaluation) {
        let Some(v) = force_guard(guards) else {
            return;
        };
        // A stick held by a widened band: the widening is unresolved load.
        let resolution = self.force_resolution(e) + self.stick_margin;
        let t = self.t;
        let watch = &mut self.force_watch;
        if watch.last.is_finite() {
            watch.before = Some((watch.last_t, watch.last));
        }
        watch.last_t = t;
        if v <= resolution && v < watch.last {
            watch.close.get_or_insert(self.t);
        } else if v > watch.last
            && let Some(t) = watch.close.take()
        {
            self.note_branch(t, Decision::Rest);
        }
        self.force_watch.last = v;
    }

    /// At the located crossing of a locked phase's force guard: an approach that was already
    /// within the error of zero at the last step end is a graze another tolerance may miss.
    /// Starts the next phase's watch.
    pub(super) fn force_guard_crossed(&mut self, guard: Guard, e: &Evaluation) {
        let watch = std::mem::take(&mut self.force_watch);
        if matches!(guard, Guard::Breakout | Guard::Slip | Guard::Release)
            && watch.last <= self.force_resolution(e) + self.stick_margin
        {
            self.note_branch(self.t, Decision::Rest);
        }
    }

    /// At the end of the run, or of a locked phase left otherwise: an approach still within
    /// the error counts as a near miss.
    pub(super) fn close_force_watch(&mut self) {
        if let Some(t) = std::mem::take(&mut self.force_watch).close {
            self.note_branch(t, Decision::Rest);
        }
    }

    /// At a stop or a contact switch: whether the motion reached it at a rate inside the
    /// error (a graze another tolerance may miss).
    pub(super) fn check_arrival(&mut self, decision: Decision, rate: f64) {
        if rate.abs() <= self.speed_resolution(&self.y) {
            self.note_branch(self.t, decision);
        }
    }

    /// The metrics that hang on the earliest branch-sensitive decision, if any: those set at
    /// or after it (a first stroke still open then, extrema reached then or later, stops and
    /// spin-up after it), and the stop flag a stop decision decides.
    pub(super) fn branch_sensitive(&mut self, m: &Metrics) -> BranchSensitive {
        self.close_force_watch();
        let limit = self.gear.stroke_limit();
        let near_bottom = BRANCH_FACTOR * (self.settings.atol + self.settings.rtol * limit);
        if !m.bottomed && limit - m.stroke_max <= near_bottom {
            self.note_branch(m.time_of_stroke_max, Decision::Bottom);
        }
        let Some((tb, decision, first_undecided)) = self.branch else {
            return BranchSensitive::NONE;
        };
        let t = &self.tracker;
        let revisits = t.after_decision.unwrap_or(Revisits::NONE);
        let stroke_open = m.time_of_stroke_max >= tb || revisits.stroke.came_near(m.stroke_max);
        let tyre_open =
            at_or_after(t.rows.tyre_time(), tb) || revisits.tyre_force.came_near(m.tyre_force_max);
        let mut out = BranchSensitive::NONE;
        let mut flag = |name: &str, on: bool| {
            if on {
                out.insert(name);
            }
        };
        let first_open = first_undecided || m.first_stroke_end.is_none_or(|end| end >= tb);
        for name in ["strut_force_max", "efficiency", "first_stroke_end"] {
            flag(name, first_open);
        }
        for name in ["stroke_max", "time_of_stroke_max", "gas_pressure_max"] {
            flag(name, stroke_open);
        }
        flag("tyre_force_max", tyre_open);
        flag("ground_load_factor", tyre_open);
        flag(
            "strut_force_peak",
            at_or_after(t.rows.landing_time(), tb)
                || revisits.strut_force.came_near(m.strut_force_peak),
        );
        flag(
            "upper_displacement_max",
            t.upper_displacement_time >= tb
                || revisits
                    .upper_displacement
                    .came_near(m.upper_displacement_max),
        );
        flag(
            "upper_velocity_min",
            t.upper_velocity_time >= tb
                || revisits
                    .upper_velocity_negated
                    .came_near(-m.upper_velocity_min),
        );
        let after = |kind: EventKind| self.events.iter().any(|e| e.kind == kind && e.time >= tb);
        flag(
            "bottomed",
            decision == Decision::Bottom || after(EventKind::Bottoming),
        );
        flag(
            "topped_out",
            decision == Decision::Top || after(EventKind::TopOut),
        );
        if let Some(w) = &m.spin_up {
            let spin_after = w.spin_up_time.is_none_or(|time| time >= tb);
            for name in [
                "ground_drag_max",
                "spin_up_time",
                "vertical_force_at_ground_drag_max",
            ] {
                flag(name, spin_after);
            }
            flag("axle_deflection_max", spin_after);
            let aft_after = spin_after || w.axle_load_aft.time >= tb;
            for name in AXLE_LOAD_AFT {
                flag(name, aft_after);
            }
            // Springback follows the spin-up, and the forward swing any later load change.
            flag("ground_drag_forward_max", true);
            for name in AXLE_LOAD_FORWARD {
                flag(name, true);
            }
            flag("axle_deflection_min", true);
        }
        out
    }
}

/// The spin-up load pair's metrics.
const AXLE_LOAD_AFT: [&str; 4] = [
    "axle_load_aft_max",
    "axle_load_aft_max_time",
    "vertical_force_at_axle_load_aft_max",
    "stroke_at_axle_load_aft_max",
];

/// The springback load pair's metrics.
const AXLE_LOAD_FORWARD: [&str; 4] = [
    "axle_load_forward_max",
    "axle_load_forward_max_time",
    "vertical_force_at_axle_load_forward_max",
    "stroke_at_axle_load_forward_max",
];

/// Whether an extremum reached at `time` (none yet: still to come) is at or after `tb`.
fn at_or_after(time: Option<f64>, tb: f64) -> bool {
    time.is_none_or(|time| time >= tb)
}
