//! The driver's right-hand side: the gear's evaluation in the phase's mode and contact, the
//! energy integrals' rates beside the motion's, and a damper's internal states' rates.

use touchdown_core::{Control, Damper, DamperStates, Friction, GasSpring, Lift, Tyre};

use super::*;

/// A damper's internal states in `v`, a vector that leads with the motion and carries them
/// from [`DAMPER_STATES`] on; `None` in a vector too short to carry them (a gear without).
#[inline(always)]
pub(super) fn damper_states<const K: usize>(v: &SVector<f64, K>) -> Option<DamperStates> {
    (K >= WITH_STATES).then(|| {
        let i = DAMPER_STATES;
        [v[i], v[i + 1], v[i + 2]]
    })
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
    /// Steps taken, rejected and stops made, the fore-aft integration's included: what
    /// `Settings::max_steps` bounds.
    pub(super) fn work(&self) -> usize {
        let wheel = self
            .fore_aft
            .as_ref()
            .map_or(0, |fa| fa.steps + fa.rejected);
        self.steps + self.rejected + self.stops + wheel
    }

    pub(super) fn mech<const K: usize>(y: &SVector<f64, K>) -> State {
        rk::head(y)
    }

    /// What the stages read of the integrated vector: the motion, and the damper's states
    /// with the integrals for a gear that has them.
    pub(super) fn head(y: &Full<N>) -> SVector<f64, M> {
        rk::head(y)
    }

    /// The gear's evaluation in `mode` at `(t, y)`: forces and the mechanical derivative.
    pub(super) fn evaluate(&self, mode: Mode, t: f64, y: &Full<N>) -> Evaluation {
        self.evaluate_motion(mode, t, &Self::mech(y), damper_states(y).as_ref(), None)
    }

    /// [`Driver::evaluate`] from the motion and the damper's states, all the gear reads;
    /// with `gas_base`, the gas force at a nearby stroke ([`Gear::evaluate_near`]).
    pub(super) fn evaluate_motion(
        &self,
        mode: Mode,
        t: f64,
        x: &State,
        states: Option<&DamperStates>,
        gas_base: Option<(f64, f64)>,
    ) -> Evaluation {
        let tau = self.applied_yield_stress(t, x);
        let contact = (self.on_ground, self.in_stop);
        match states {
            None => self.gear.evaluate_near(mode, contact, t, x, tau, gas_base),
            Some(s) => self.gear.evaluate_with_states(
                mode,
                contact,
                t,
                x,
                tau,
                gas_base,
                Some((s, self.valve_segment)),
            ),
        }
    }

    /// [`Driver::evaluate_motion`] with the damper's states `s`, and their rates beside it
    /// from the same evaluation of the damper.
    fn evaluate_with_rates(
        &self,
        mode: Mode,
        t: f64,
        x: &State,
        s: &DamperStates,
        gas_base: Option<(f64, f64)>,
    ) -> (Evaluation, DamperStates) {
        let tau = self.applied_yield_stress(t, x);
        let contact = (self.on_ground, self.in_stop);
        self.gear.evaluate_with_state_rates(
            mode,
            contact,
            t,
            x,
            tau,
            gas_base,
            Some((s, self.valve_segment)),
        )
    }

    /// The full right-hand side in `mode` at the stages' vector `x` (`gas_base` as for
    /// [`Driver::evaluate_motion`]): the energy integrals' rates are functions of the motion,
    /// so no stage forms them. Inlined into the step: a call per stage cost a gear run
    /// through the scenario's part enums 1.5 % of its instructions.
    #[inline(always)]
    pub(super) fn rhs(
        &self,
        mode: Mode,
        t: f64,
        x: &SVector<f64, M>,
        gas_base: Option<(f64, f64)>,
    ) -> (Full<N>, Evaluation) {
        let motion = Self::mech(x);
        if let Some(s) = damper_states(x) {
            // The damper's states' rates from the evaluation of its force.
            let (ev, ds) = self.evaluate_with_rates(mode, t, &motion, &s, gas_base);
            return (self.full_rates(mode, x, &ev, &ds), ev);
        }
        let ev = self.evaluate_motion(mode, t, &motion, None, gas_base);
        (self.full_rates(mode, x, &ev, &[0.0; 3]), ev)
    }

    /// The whole vector's rates at the stages' vector `x` from its evaluation `ev` in `mode`
    /// and the damper's states' rates `ds`.
    #[inline(always)]
    fn full_rates(
        &self,
        mode: Mode,
        x: &SVector<f64, M>,
        ev: &Evaluation,
        ds: &DamperStates,
    ) -> Full<N> {
        let d = ev.derivative;
        let rate = x[V_U] - x[V_L];
        let valve_power = if mode.is_locked() {
            0.0
        } else {
            (ev.forces.hydraulic - ev.forces.friction) * rate
        };
        let rates = [
            d[X_U],
            d[V_U],
            d[X_L],
            d[V_L],
            valve_power,
            ev.forces.tyre * x[V_L],
            ev.forces.lift * x[V_U],
            ev.forces.stop * rate,
        ];
        Full::<N>::from(std::array::from_fn(|i| match i {
            0..WIDTH => rates[i],
            _ => ds[i - DAMPER_STATES],
        }))
    }

    /// The damper's internal states' rates alone at the stages' vector `x`, as [`Driver::rhs`]
    /// forms them: what an additive step's implicit stages solve with.
    #[inline(always)]
    pub(super) fn state_rates_at(&self, t: f64, x: &SVector<f64, M>) -> DamperStates {
        let Some(s) = damper_states(x) else {
            return [0.0; 3];
        };
        let tau = crate::gear::sanitize(self.applied_yield_stress(t, &Self::mech(x)));
        self.damper_rates(&s, x, tau)
    }

    /// The damper's states' rates at `x` under the applied yield stress `tau` [Pa].
    #[inline(always)]
    fn damper_rates(&self, s: &DamperStates, x: &SVector<f64, M>, tau: f64) -> DamperStates {
        let stroke = x[X_U] - x[X_L];
        let rate = x[V_U] - x[V_L];
        self.gear
            .damper()
            .state_rates(s, self.valve_segment, stroke, rate, tau)
    }
}
