//! The gear's evaluation: its forces and the right-hand side of its equations of motion in
//! each mode, with a damper's states' rates beside them where it has states.

use touchdown_core::{Control, Damper, DamperStates, Friction, GasSpring, Lift, Tyre};

use super::{Evaluation, Forces, Gear, Mode, State};
use crate::Stop;

impl<G: GasSpring, D: Damper, T: Tyre, L: Lift, C: Control, F: Friction> Gear<G, D, T, L, C, F> {
    /// The right-hand side of the equations of motion (seed eq. 7) in `mode` at `(t, y)`:
    /// `m_u ẍ_u = W_u - F_L - F_s`, `m_l ẍ_l = W_l + F_s - F_t`. Stroking, the strut force is
    /// `F_g(s) + F_h(ṡ)` with the valve law continued at its breakaway value past `ṡ = 0` (so an
    /// integrator may overshoot the stop of the stroke smoothly); locked, the masses move
    /// together and `F_s` is the constraint force. Total: any finite input gives finite output.
    pub fn evaluate(&self, mode: Mode, t: f64, y: &State) -> Evaluation {
        self.evaluate_with(mode, t, y, self.yield_stress(t, y))
    }

    /// [`Gear::evaluate`] with the applied yield stress `yield_stress` [Pa] given, as for a
    /// sampled controller whose output between samples is a function of time alone.
    pub fn evaluate_with(&self, mode: Mode, t: f64, y: &State, yield_stress: f64) -> Evaluation {
        let known = Known {
            tyre: self.tyre.force(y[2], y[3]),
            stop: None,
            gas_base: None,
            states: None,
        };
        self.assemble(mode, t, y, yield_stress, known)
    }

    /// [`Gear::evaluate_with`] with the contact state given rather than read from the tyre's
    /// force law: on the ground the tyre's contact law, continued past lift-off, and off it no
    /// tyre force. This is the vector field of one phase of the hybrid system, smooth up to and
    /// past its contact switch, which the integrator locates.
    pub fn evaluate_on_ground(
        &self,
        mode: Mode,
        on_ground: bool,
        t: f64,
        y: &State,
        yield_stress: f64,
    ) -> Evaluation {
        self.evaluate_in_contact(mode, on_ground, None, t, y, yield_stress)
    }

    /// [`Gear::evaluate_on_ground`] with the contact of an elastic stop given too: in contact
    /// with `stop`, its contact law continued past its release.
    pub fn evaluate_in_contact(
        &self,
        mode: Mode,
        on_ground: bool,
        stop: Option<Stop>,
        t: f64,
        y: &State,
        yield_stress: f64,
    ) -> Evaluation {
        self.evaluate_near(mode, (on_ground, stop), t, y, yield_stress, None)
    }

    /// [`Gear::evaluate_in_contact`] (the contacts as `(on_ground, stop)`) where the caller has
    /// the gas force at a nearby point, `gas_base` = `(stroke, force)` [m, N], as an
    /// integrator has at its step's start: the gas force from there
    /// ([`GasSpring::force_near`]), equal to the law's within a relative 1e-14.
    pub fn evaluate_near(
        &self,
        mode: Mode,
        (on_ground, stop): (bool, Option<Stop>),
        t: f64,
        y: &State,
        yield_stress: f64,
        gas_base: Option<(f64, f64)>,
    ) -> Evaluation {
        self.evaluate_with_states(mode, (on_ground, stop), t, y, yield_stress, gas_base, None)
    }

    /// [`Gear::evaluate_near`] for a damper with internal states ([`Damper::has_states`]),
    /// at `states` held in the representation of a segment: its force in place of the valve law, continuous through `ṡ = 0`, and in
    /// a locked mode part of the elastic force the stick band lies around (its breakaway is
    /// the friction's alone). `None`: the valve law.
    #[allow(clippy::too_many_arguments)]
    pub fn evaluate_with_states(
        &self,
        mode: Mode,
        (on_ground, stop): (bool, Option<Stop>),
        t: f64,
        y: &State,
        yield_stress: f64,
        gas_base: Option<(f64, f64)>,
        states: Option<(&DamperStates, usize)>,
    ) -> Evaluation {
        let known = self.known((on_ground, stop), y, gas_base, states);
        self.assemble_with_rates::<false>(mode, t, y, yield_stress, known)
            .0
    }

    /// [`Gear::evaluate_with_states`] and, beside it, the damper's states' rates (zero
    /// without states), from the one evaluation of the damper.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn evaluate_with_state_rates(
        &self,
        mode: Mode,
        (on_ground, stop): (bool, Option<Stop>),
        t: f64,
        y: &State,
        yield_stress: f64,
        gas_base: Option<(f64, f64)>,
        states: Option<(&DamperStates, usize)>,
    ) -> (Evaluation, DamperStates) {
        let known = self.known((on_ground, stop), y, gas_base, states);
        self.assemble_with_rates::<true>(mode, t, y, yield_stress, known)
    }

    /// What the evaluation is given beside the state, in contact `(on_ground, stop)`.
    #[inline(always)]
    fn known<'s>(
        &self,
        (on_ground, stop): (bool, Option<Stop>),
        y: &State,
        gas_base: Option<(f64, f64)>,
        states: Option<(&'s DamperStates, usize)>,
    ) -> Known<'s> {
        let tyre = if on_ground {
            self.tyre.contact_force(y[2], y[3])
        } else {
            0.0
        };
        Known {
            tyre,
            stop,
            gas_base,
            states,
        }
    }

    fn assemble(
        &self,
        mode: Mode,
        t: f64,
        y: &State,
        yield_stress: f64,
        known: Known,
    ) -> Evaluation {
        self.assemble_with_rates::<false>(mode, t, y, yield_stress, known)
            .0
    }

    /// The evaluation, and with `RATES` the damper's states' rates beside it (zero without
    /// states or without `RATES`): a compile-time choice, so that an evaluation without them
    /// compiles as it would alone.
    #[inline(always)]
    fn assemble_with_rates<const RATES: bool>(
        &self,
        mode: Mode,
        t: f64,
        y: &State,
        yield_stress: f64,
        Known {
            tyre,
            stop,
            gas_base,
            states,
        }: Known,
    ) -> (Evaluation, DamperStates) {
        let a = &self.aircraft;
        let (m_u, m_l, g) = (a.upper_mass, a.lower_mass, a.gravity);
        let [inv_u, inv_l, inv_total] = self.inverse_masses;
        let stroke = y[0] - y[2];
        let rate = y[1] - y[3];
        let tau = sanitize(yield_stress);
        // A damper with states has no breakaway band: its force is continuous through rest.
        let valve_breakaway = match states {
            Some(_) => 0.0,
            None => self.damper.breakaway_force(tau),
        };
        let lift = self.lift.force(t);
        let gas = match gas_base {
            Some((base_stroke, base_force)) => self.gas.force_near(stroke, base_stroke, base_force),
            None => self.gas.force(stroke),
        };
        let friction_magnitude = self.friction.force(gas);
        let breakaway = valve_breakaway + friction_magnitude;
        let (stop_force, stop_spring) = self.stops.force(stop, stroke, rate, self.stroke_limit());
        // m_r ((W_u - F_L)/m_u - (W_l - F_t)/m_l), with the weights cancelled.
        let locking = (m_u * tyre - m_l * lift) * inv_total;
        let mut state_rates = [0.0; 3];
        let (strut, friction, stop_force, acc_u, acc_l) = match mode {
            Mode::Stroking(direction) => {
                let friction = direction.sign() * friction_magnitude;
                let valve = match states {
                    Some((z, segment)) if RATES => {
                        let (force, rates) = self
                            .damper
                            .force_and_state_rates(z, segment, stroke, rate, tau);
                        state_rates = rates;
                        force
                    }
                    Some((z, segment)) => {
                        self.damper.force_with_states(z, segment, stroke, rate, tau)
                    }
                    None => self.hydraulic_force(direction, stroke, rate, tau, valve_breakaway),
                };
                let strut = gas + valve + friction + stop_force;
                (
                    strut,
                    friction,
                    stop_force,
                    g - (lift + strut) * inv_u,
                    g + (strut - tyre) * inv_l,
                )
            }
            _ => {
                let acc = g - (lift + tyre) * inv_total;
                (locking, 0.0, stop_spring, acc, acc)
            }
        };
        // Held at rest, a damper with states pushes with its force at zero rate.
        let held = match (states, mode) {
            (Some((z, segment)), m) if m.is_locked() => {
                if RATES {
                    state_rates = self.damper.state_rates(z, segment, stroke, rate, tau);
                }
                self.damper.force_with_states(z, segment, stroke, 0.0, tau)
            }
            _ => 0.0,
        };
        let evaluation = Evaluation {
            derivative: State::new(y[1], acc_u, y[3], acc_l),
            forces: Forces {
                gas,
                hydraulic: strut - gas - stop_force,
                strut,
                tyre,
                lift,
                locking,
                breakaway,
                friction,
                stop: stop_force,
                elastic: gas + stop_spring + held,
            },
            yield_stress: tau,
        };
        (evaluation, state_rates)
    }
}

/// What [`Gear::assemble`] is given beside the state: the tyre force, the elastic stop in
/// contact, the gas force at a nearby point if the caller has one, and a damper's states.
struct Known<'a> {
    tyre: f64,
    stop: Option<Stop>,
    gas_base: Option<(f64, f64)>,
    states: Option<(&'a DamperStates, usize)>,
}

/// A yield stress as the valve may take it: negative, NaN or infinite count as zero.
pub(crate) fn sanitize(tau: f64) -> f64 {
    if tau > 0.0 && tau.is_finite() {
        tau
    } else {
        0.0
    }
}
