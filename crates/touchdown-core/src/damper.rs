//! The hydraulic part of a strut, a valve or a damper with internal state, as the other
//! component traits are (`traits.rs` forwards it through `&T` and `Box<T>`).

/// The hydraulic part of a strut: the force of the fluid forced through its orifice or valve.
pub trait Damper {
    /// Hydraulic force [N] at stroke rate `rate` [m/s] (compression positive) under the applied
    /// `yield_stress` [Pa]. Positive when `rate > 0`; for a yield-stress fluid it tends to
    /// `± breakaway_force` as `rate -> 0±`.
    fn force(&self, rate: f64, yield_stress: f64) -> f64;

    /// The force [N] the fluid holds without flowing at `yield_stress` [Pa] (0 without yield):
    /// the half-width of the stick band of a strut at rest.
    fn breakaway_force(&self, yield_stress: f64) -> f64;

    /// The hydraulic force [N] at `stroke` [m], for a valve whose law changes along the stroke
    /// (a metering pin); by default the force does not depend on it.
    fn force_at(&self, stroke: f64, rate: f64, yield_stress: f64) -> f64 {
        let _ = stroke;
        self.force(rate, yield_stress)
    }

    /// The slope `dF/dṡ` [N·s/m] of the force in the rate at `rate` [m/s] ≠ 0, given the force
    /// there, `force` = [`Damper::force_at`] [N], where the law does not depend on the stroke
    /// and has the slope in closed form from the force (no second solve); `None` otherwise
    /// (the caller differentiates the force itself).
    fn rate_slope(&self, rate: f64, yield_stress: f64, force: f64) -> Option<f64> {
        let _ = (rate, yield_stress, force);
        None
    }

    /// The segment of the stroke [m] a valve law that is piecewise smooth in stroke is on, for
    /// a motion at `rate` [m/s] (the one it enters at a kink); 0 for a smooth law.
    fn stroke_segment(&self, stroke: f64, rate: f64) -> usize {
        let _ = (stroke, rate);
        0
    }

    /// How far `stroke` [m] is inside `segment` from the kinks of the law [m]: positive inside,
    /// negative past a kink; infinite for a smooth law. An integrator locates its zeros.
    fn kink_margin(&self, segment: usize, stroke: f64) -> f64 {
        let _ = (segment, stroke);
        f64::INFINITY
    }

    /// Whether the law has kinks in stroke at all (an integrator then watches them).
    fn has_kinks(&self) -> bool {
        false
    }

    /// Whether the force carries memory in internal states ([`DamperStates`]) that the
    /// integrator carries beside the motion: a hysteretic damper. A valve has none: its force
    /// is a function of the stroke and rate.
    fn has_states(&self) -> bool {
        false
    }

    /// The internal states at rest at `stroke` [m] under `yield_stress` [Pa].
    fn initial_states(&self, stroke: f64, yield_stress: f64) -> DamperStates {
        let _ = (stroke, yield_stress);
        [0.0; 3]
    }

    /// The force [N] with internal states `states`, held in the representation of `segment`
    /// ([`Damper::state_margin`]), at `stroke` [m] and `rate` [m/s]: for a damper with
    /// states, continuous through `rate = 0` (no breakaway band); without them,
    /// [`Damper::force_at`].
    fn force_with_states(
        &self,
        states: &DamperStates,
        segment: usize,
        stroke: f64,
        rate: f64,
        yield_stress: f64,
    ) -> f64 {
        let _ = (states, segment);
        self.force_at(stroke, rate, yield_stress)
    }

    /// The internal states' rates in the representation of `segment` at `stroke` [m] and
    /// `rate` [m/s] under `yield_stress` [Pa] (0 without states).
    fn state_rates(
        &self,
        states: &DamperStates,
        segment: usize,
        stroke: f64,
        rate: f64,
        yield_stress: f64,
    ) -> DamperStates {
        let _ = (states, segment, stroke, rate, yield_stress);
        [0.0; 3]
    }

    /// [`Damper::force_with_states`] and [`Damper::state_rates`] at once, as a stroking
    /// strut's evaluation takes both: a hysteretic damper shares its inner motion between them.
    fn force_and_state_rates(
        &self,
        states: &DamperStates,
        segment: usize,
        stroke: f64,
        rate: f64,
        yield_stress: f64,
    ) -> (f64, DamperStates) {
        (
            self.force_with_states(states, segment, stroke, rate, yield_stress),
            self.state_rates(states, segment, stroke, rate, yield_stress),
        )
    }

    /// The force's rate [N/s] along the motion at `states` with `state_rates` (both in
    /// `segment`'s representation) at `(stroke, rate, acceleration)` [m, m/s, m/s²]: `None`
    /// where the damper gives no closed form (an integrator then differences the force), as
    /// for a damper without states.
    fn force_rate_with_states(
        &self,
        states: &DamperStates,
        state_rates: &DamperStates,
        segment: usize,
        motion: (f64, f64, f64),
    ) -> Option<f64> {
        let _ = (states, state_rates, segment, motion);
        None
    }

    /// How far the states are inside `segment`, a branch of the law they follow, positive
    /// inside; infinite for a law of one branch. An integrator locates its zeros (a kink) and
    /// there calls [`Damper::enter_state_segment`].
    fn state_margin(&self, segment: usize, states: &DamperStates, stroke: f64, rate: f64) -> f64 {
        let _ = (segment, states, stroke, rate);
        f64::INFINITY
    }

    /// How each state's error is measured in `segment`'s representation, as `(factor, range)`:
    /// its absolute tolerance is `factor atol + rtol range`. A state in its physical unit has
    /// factor 1; one carried in another (the loading branch's dimensionless `φ` for `z` [m])
    /// the inverse of the physical state's largest slope in it, so that `atol` means one
    /// physical error in every segment. `range` is the span a bounded state swings over (`z`'s
    /// bound, the voltage's top): passing through zero, its error is then still measured
    /// against its range, as the wheel's velocity is against the sprung mass's, not against
    /// `atol` alone. `(1, 0)` for a state with neither.
    fn state_error_scales(&self, segment: usize) -> [(f64, f64); 3] {
        let _ = segment;
        [(1.0, 0.0); 3]
    }

    /// The segment the states enter from `segment` at `stroke` [m] and `rate` [m/s], the
    /// states rewritten in its representation (each representation is exact: the states
    /// mean the same physical state in both). `crossed`: at a located zero of the margin,
    /// which may lie on either side of zero by the location's tolerance, the next segment;
    /// else `segment` itself while the margin is not negative.
    fn enter_state_segment(
        &self,
        segment: usize,
        states: &mut DamperStates,
        stroke: f64,
        rate: f64,
        crossed: bool,
    ) -> usize {
        let _ = (states, stroke, rate, crossed);
        segment
    }
}

/// The internal states of a damper with memory (a hysteretic MR damper model's `z`, `y`, `u`);
/// a valve has none.
pub type DamperStates = [f64; 3];
