//! The gear: the two masses, the strut's parts, the tyre, the lift and the control law, and
//! the right-hand side of its equations of motion in each mode (`evaluate`).

mod aircraft;
mod evaluate;
mod modes;
mod stops;

use crate::{SpinUp, Stop};
use nalgebra::SVector;
use touchdown_core::{
    Control, Damper, DamperStates, Friction, GasSpring, Lift, Measurement, NoFriction, Tyre,
};

pub use aircraft::Aircraft;
pub(crate) use evaluate::sanitize;
pub use modes::{Direction, Mode};
pub use stops::Stops;

/// Mechanical state `[x_u, ẋ_u, x_l, ẋ_l]` [m, m/s], positive downward from first contact.
pub type State = SVector<f64, 4>;

/// Every force at an instant [N]. Strut forces push the masses apart; tyre and lift push up.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Forces {
    /// Gas spring force F_g.
    pub gas: f64,
    /// Hydraulic force F_h. In a locked mode: what the fluid and the stop carry beyond the gas.
    pub hydraulic: f64,
    /// Strut force F_s = F_g + F_h; in a locked mode the constraint force that keeps `s̈ = 0`.
    pub strut: f64,
    /// Tyre force F_t.
    pub tyre: f64,
    /// Lift F_L.
    pub lift: f64,
    /// The strut force that would keep the stroke from changing (`s̈ = 0`), in every mode.
    pub locking: f64,
    /// The force the strut holds at rest beyond the gas force: the valve's breakaway (yield)
    /// force at the applied yield stress plus the friction's magnitude.
    pub breakaway: f64,
    /// The friction force in the strut: opposing the stroke while it moves (its sign is the
    /// stroke rate's, like the strut force's), 0 while locked. Part of `hydraulic`.
    pub friction: f64,
    /// An elastic stop's force, positive pushing the masses apart (0 off the stops).
    pub stop: f64,
    /// The strut's elastic force: the gas spring's plus an elastic stop's spring, and held at
    /// rest a damper with states' force there. The stick band lies around it.
    pub elastic: f64,
}

/// The right-hand side at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// `[ẋ_u, ẍ_u, ẋ_l, ẍ_l]`.
    pub derivative: State,
    /// The forces.
    pub forces: Forces,
    /// The applied yield stress [Pa].
    pub yield_stress: f64,
}

/// A main landing gear: aircraft masses, a strut (gas spring and damper), a tyre, a lift
/// schedule and a control law for the valve's yield stress.
#[derive(Debug, Clone)]
pub struct Gear<G, D, T, L, C, F = NoFriction> {
    aircraft: Aircraft,
    gas: G,
    damper: D,
    tyre: T,
    lift: L,
    control: C,
    friction: F,
    stops: Stops,
    spin_up: Option<SpinUp>,
    /// `1/m_u`, `1/m_l`, `1/(m_u + m_l)`: the right-hand side multiplies (a division's
    /// latency, several per evaluation, is most of what the arithmetic costs).
    inverse_masses: [f64; 3],
}

impl<G: GasSpring, D: Damper, T: Tyre, L: Lift, C: Control> Gear<G, D, T, L, C> {
    /// Assemble a gear from validated parts, without strut friction.
    pub fn new(aircraft: Aircraft, gas: G, damper: D, tyre: T, lift: L, control: C) -> Self {
        let inverse_masses = [
            1.0 / aircraft.upper_mass,
            1.0 / aircraft.lower_mass,
            1.0 / aircraft.total_mass(),
        ];
        Self {
            aircraft,
            gas,
            damper,
            tyre,
            lift,
            control,
            friction: NoFriction,
            stops: Stops::Rigid,
            spin_up: None,
            inverse_masses,
        }
    }
}

impl<G: GasSpring, D: Damper, T: Tyre, L: Lift, C: Control, F: Friction> Gear<G, D, T, L, C, F> {
    /// The same gear with strut `friction`.
    pub fn with_friction<F2: Friction>(self, friction: F2) -> Gear<G, D, T, L, C, F2> {
        Gear {
            aircraft: self.aircraft,
            gas: self.gas,
            damper: self.damper,
            tyre: self.tyre,
            lift: self.lift,
            control: self.control,
            friction,
            stops: self.stops,
            spin_up: self.spin_up,
            inverse_masses: self.inverse_masses,
        }
    }

    /// This gear borrowed, with `damper`, `tyre` and `lift` in place of its own and without
    /// friction: how a front end that holds its parts as enums runs a composition it recognises
    /// through concrete types, so that the right-hand side has no dispatch on them. The caller
    /// passes what its own parts are, and only where its friction is none.
    pub fn borrowed_as<D2, T2, L2>(
        &self,
        damper: D2,
        tyre: T2,
        lift: L2,
    ) -> Gear<&G, D2, T2, L2, &C, NoFriction> {
        Gear {
            aircraft: self.aircraft,
            gas: &self.gas,
            damper,
            tyre,
            lift,
            control: &self.control,
            friction: NoFriction,
            stops: self.stops,
            spin_up: self.spin_up,
            inverse_masses: self.inverse_masses,
        }
    }

    /// The same gear with `stops`.
    pub fn with_stops(self, stops: Stops) -> Self {
        Self { stops, ..self }
    }

    /// The stops.
    pub fn stops(&self) -> &Stops {
        &self.stops
    }

    /// The same gear with the wheel's spin-up and the gear's fore-aft motion (`None`: vertical
    /// loads only).
    pub fn with_spin_up(self, spin_up: Option<SpinUp>) -> Self {
        Self { spin_up, ..self }
    }

    /// The wheel's spin-up and the gear's fore-aft motion, if modelled.
    pub fn spin_up(&self) -> Option<&SpinUp> {
        self.spin_up.as_ref()
    }

    /// The strut friction.
    pub fn friction(&self) -> &F {
        &self.friction
    }

    /// The aircraft.
    pub fn aircraft(&self) -> &Aircraft {
        &self.aircraft
    }

    /// The gas spring.
    pub fn gas(&self) -> &G {
        &self.gas
    }

    /// The damper.
    pub fn damper(&self) -> &D {
        &self.damper
    }

    /// The tyre.
    pub fn tyre(&self) -> &T {
        &self.tyre
    }

    /// The lift schedule.
    pub fn lift(&self) -> &L {
        &self.lift
    }

    /// The control law.
    pub fn control(&self) -> &C {
        &self.control
    }

    /// Total stroke S_tot [m].
    pub fn stroke_limit(&self) -> f64 {
        self.gas.stroke_limit()
    }

    /// The state at first contact: both masses at 0, moving down at the sink speed.
    pub fn initial_state(&self) -> State {
        let v0 = self.aircraft.sink_speed;
        State::new(0.0, v0, 0.0, v0)
    }

    /// What the controller measures at `(t, y)`.
    pub fn measurement(&self, t: f64, y: &State) -> Measurement {
        Measurement {
            time: t,
            stroke: y[0] - y[2],
            stroke_rate: y[1] - y[3],
            upper_velocity: y[1],
            lower_velocity: y[3],
        }
    }

    /// The yield stress a continuous control law applies at `(t, y)` [Pa]; a non-finite or
    /// negative command counts as zero (field off).
    pub fn yield_stress(&self, t: f64, y: &State) -> f64 {
        sanitize(self.control.yield_stress(&self.measurement(t, y)))
    }

    /// The yield stress [Pa] of a control law that commands the same at every instant, as
    /// [`Gear::yield_stress`] gives it; `None` for the others.
    pub fn constant_yield_stress(&self) -> Option<f64> {
        self.control.constant().map(sanitize)
    }

    /// The valve force while stroking in `direction` at `rate` [m/s]: the valve law, continued
    /// at its breakaway value `breakaway` [N] past `ṡ = 0`.
    fn hydraulic_force(
        &self,
        direction: Direction,
        stroke: f64,
        rate: f64,
        tau: f64,
        breakaway: f64,
    ) -> f64 {
        let sign = direction.sign();
        let speed = (sign * rate).max(0.0);
        if speed > 0.0 {
            self.damper.force_at(stroke, sign * speed, tau)
        } else {
            sign * breakaway
        }
    }

    /// The strut force [N] of a stroking strut at `stroke` [m], `rate` [m/s] and yield stress
    /// `tau` [Pa] (in a locked mode, the gas force alone: the rest is a constraint force).
    pub fn strut_force(&self, mode: Mode, stroke: f64, rate: f64, tau: f64) -> f64 {
        self.strut_force_in_contact(mode, None, stroke, rate, tau, self.gas.force(stroke))
    }

    /// [`Gear::strut_force`] in contact with the elastic stop `stop` (its force included, as
    /// the evaluation includes it), with the gas force `gas` [N] at `stroke` given.
    pub fn strut_force_in_contact(
        &self,
        mode: Mode,
        stop: Option<Stop>,
        stroke: f64,
        rate: f64,
        tau: f64,
        gas: f64,
    ) -> f64 {
        match mode {
            Mode::Stroking(direction) => {
                let tau = sanitize(tau);
                let breakaway = self.damper.breakaway_force(tau);
                let friction = direction.sign() * self.friction.force(gas);
                let (stop_force, _) = self.stops.force(stop, stroke, rate, self.stroke_limit());
                gas + self.hydraulic_force(direction, stroke, rate, tau, breakaway)
                    + friction
                    + stop_force
            }
            _ => gas,
        }
    }

    /// [`Gear::strut_force_in_contact`] of a stroking strut whose damper has internal states,
    /// at `states` held in the representation of `segment`: the strut force as the
    /// evaluation composes it, without the rest of the evaluation.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn strut_force_with_states(
        &self,
        direction: Direction,
        stop: Option<Stop>,
        stroke: f64,
        rate: f64,
        tau: f64,
        gas: f64,
        (states, segment): (&DamperStates, usize),
    ) -> f64 {
        let friction = direction.sign() * self.friction.force(gas);
        let (stop_force, _) = self.stops.force(stop, stroke, rate, self.stroke_limit());
        let valve = self
            .damper
            .force_with_states(states, segment, stroke, rate, sanitize(tau));
        gas + valve + friction + stop_force
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Stiffness 1e3..1e12 N/m, damping 0..1e7 N·s/m, strokes -0.01..0.31 m of a 0.3 m
        /// strut, rates ±10 m/s: in contact, the stop's force less the rate of its stored
        /// energy is `c ṡ²` (its dissipation never negative); the bottom stop pushes the masses
        /// apart and the top one pulls them together while the margin says they carry load;
        /// the stored energy's derivative is the spring force; rigid stops exert nothing.
        #[test]
        fn stop_energy_bounds(k in 1e3..1e12_f64, c in 0.0..1e7_f64, s in -0.01..0.31_f64, v in -10.0..10.0_f64) {
            let stops = Stops::elastic(k, c).unwrap();
            let limit = 0.3;
            for stop in [Stop::Bottom, Stop::Top] {
                let (force, spring) = stops.force(Some(stop), s, v, limit);
                let stored_rate = spring * v; // d/dt ½ k δ² = k δ δ̇ = spring · ṡ (either stop)
                let dissipation = force * v - stored_rate;
                prop_assert!(dissipation >= -1e-9 * (force * v).abs().max(1.0));
                // The stored energy's rate is the spring force times the rate. The central
                // difference is exact on the quadratic but for rounding, so its step is a small
                // part of the deflection: a fixed step in time loses the difference to the
                // energy's last digits for a stiff stop and a slow stroke.
                let deflection = match stop {
                    Stop::Bottom => s - limit,
                    Stop::Top => s,
                };
                let ds = 1e-6 * (deflection.abs() + 1e-6);
                let slope = (stops.stored_energy(Some(stop), s + ds, limit)
                    - stops.stored_energy(Some(stop), s - ds, limit))
                    / (2.0 * ds);
                let numeric = slope * v;
                prop_assert!((numeric - stored_rate).abs() <= 1e-5 * stored_rate.abs().max(1.0));
                if stops.contact_margin(stop, s, v, limit) > 0.0 {
                    match stop {
                        Stop::Bottom => prop_assert!(force >= 0.0),
                        Stop::Top => prop_assert!(force <= 0.0),
                    }
                }
            }
            let (force, spring) = Stops::Rigid.force(Some(Stop::Bottom), s, v, limit);
            prop_assert!(force.abs() < f64::MIN_POSITIVE && spring.abs() < f64::MIN_POSITIVE);
        }
    }
}
