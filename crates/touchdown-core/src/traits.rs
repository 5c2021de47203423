//! The component traits. Each has one job, is object safe, and is implemented for `&T` and
//! `Box<T>` so a model picked at run time (`Box<dyn Damper>`) works wherever a static one does.

use crate::Slit;
pub use crate::damper::{Damper, DamperStates};

/// A fluid's constitutive law, expressed as its flow relation through a plane [`Slit`].
///
/// The forward relation (flow from pressure drop) is explicit for the usual viscoplastic models,
/// so it is the one required method. A model with an exact inverse provides
/// [`Rheology::slit_pressure_drop`]; without one the valve solves the forward relation itself,
/// so a new model (Herschel-Bulkley, bi-viscous) joins without any change to the valve.
pub trait Rheology {
    /// Volumetric flow [m³/s] through `slit` under `pressure_drop` [Pa] at `yield_stress` [Pa]
    /// (negative values count as zero; a model without yield ignores it). Odd in
    /// `pressure_drop`, zero while `|pressure_drop| <= slit_yield_pressure`, strictly
    /// increasing beyond it.
    fn slit_flow(&self, slit: &Slit, pressure_drop: f64, yield_stress: f64) -> f64;

    /// The pressure drop [Pa] below which the fluid in `slit` does not flow (0 without yield).
    fn slit_yield_pressure(&self, slit: &Slit, yield_stress: f64) -> f64;

    /// The pressure drop [Pa] that drives `flow` [m³/s], when the model has an exact solve;
    /// `None` asks the caller to invert [`Rheology::slit_flow`]. Odd in `flow`; tends to
    /// `± slit_yield_pressure` as `flow -> 0±`.
    fn slit_pressure_drop(&self, slit: &Slit, flow: f64, yield_stress: f64) -> Option<f64> {
        let _ = (slit, flow, yield_stress);
        None
    }

    /// The pressure drop per unit flow [Pa·s/m³] through `slit` at zero applied yield stress,
    /// where the law is linear there (a Newtonian fluid, a Bingham one); `None` where it is not.
    /// [`Rheology::slit_pressure_drop`] at zero yield stress is then this times the flow, to the
    /// bit: a valve's length outside the field takes one product per evaluation.
    fn linear_slit_resistance(&self, slit: &Slit) -> Option<f64> {
        let _ = slit;
        None
    }

    /// The slope `dΔP/dQ` [Pa·s/m³] of the pressure drop in the flow at `flow` [m³/s] ≠ 0,
    /// given the drop there, `drop` = [`Rheology::slit_pressure_drop`] [Pa]: where the law has
    /// it in closed form from the drop (no second solve); `None` where it has not (the caller
    /// differentiates the drop itself).
    fn slit_pressure_drop_slope(
        &self,
        slit: &Slit,
        flow: f64,
        yield_stress: f64,
        drop: f64,
    ) -> Option<f64> {
        let _ = (slit, flow, yield_stress, drop);
        None
    }
}

/// The pneumatic part of a strut: a gas spring over a finite stroke.
pub trait GasSpring {
    /// Gas force [N] at stroke `stroke` [m] (compression positive). Increasing in stroke.
    fn force(&self, stroke: f64) -> f64;

    /// Stiffness `dF/ds` [N/m] at `stroke` [m].
    fn stiffness(&self, stroke: f64) -> f64;

    /// Work [J] done on the gas from full extension to `stroke`: `∫₀ˢ F ds`.
    fn energy(&self, stroke: f64) -> f64;

    /// [`GasSpring::stiffness`] at `stroke` [m] where the caller already has the force,
    /// `force` = [`GasSpring::force`]`(stroke)` [N]: a spring whose stiffness follows from its
    /// force takes it from there instead of solving its law again.
    fn stiffness_at_force(&self, stroke: f64, force: f64) -> f64 {
        let _ = force;
        self.stiffness(stroke)
    }

    /// [`GasSpring::force`] at `stroke` [m] where the caller has the force `base_force` =
    /// [`GasSpring::force`]`(base_stroke)` [N] at a nearby stroke `base_stroke` [m] (an
    /// integrator's stages about its step's start): a spring whose law has a cheap expansion
    /// about a known point uses it. Equal to `force(stroke)` within a relative 1e-14.
    fn force_near(&self, stroke: f64, base_stroke: f64, base_force: f64) -> f64 {
        let _ = (base_stroke, base_force);
        self.force(stroke)
    }

    /// [`GasSpring::energy`] at `stroke` [m] from the force there, as
    /// [`GasSpring::stiffness_at_force`]; equal to it within round-off of `force · stroke`.
    fn energy_at_force(&self, stroke: f64, force: f64) -> f64 {
        let _ = force;
        self.energy(stroke)
    }

    /// Total stroke `S_tot` [m]: the strut moves in `[0, S_tot]`.
    fn stroke_limit(&self) -> f64;

    /// The pneumatic area `A_a` [m²] the gas pressure acts on, so that the pressure is
    /// `force / A_a`; `None` for a spring that is not a gas over an area (its pressure is then
    /// not reported).
    fn pneumatic_area(&self) -> Option<f64> {
        None
    }

    /// The gas volume `V_0` [m³] at full extension, if the spring has one (its compression
    /// ratio `V_0 / (V_0 - A_a S_tot)` is then reported).
    fn extended_volume(&self) -> Option<f64> {
        None
    }
}

/// Friction in the strut's bearings and seals: a force that opposes the stroke while it moves
/// and holds up to its magnitude while it is at rest, so it widens the stick band.
pub trait Friction {
    /// The friction force's magnitude [N] when the gas spring pushes with `gas_force` [N]
    /// (seal friction grows with the gas pressure).
    fn force(&self, gas_force: f64) -> f64;

    /// The work [J] friction takes over a monotone `travel` [m] of the stroke during which the
    /// gas spring's energy changed by `gas_work` [J] (both as magnitudes): exact, since the
    /// force depends on the stroke through the gas force alone.
    fn work(&self, travel: f64, gas_work: f64) -> f64;
}

/// A strut without friction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct NoFriction;

impl Friction for NoFriction {
    fn force(&self, _gas_force: f64) -> f64 {
        0.0
    }

    fn work(&self, _travel: f64, _gas_work: f64) -> f64 {
        0.0
    }
}

/// The tyre: the force between the ground and the wheel.
pub trait Tyre {
    /// Ground force on the wheel [N], positive upward, at `deflection` [m] (the wheel's
    /// downward displacement from first contact) and its rate [m/s].
    fn force(&self, deflection: f64, rate: f64) -> f64;

    /// The force law [N] while the tyre is in contact, continued smoothly past the zero of
    /// [`Tyre::contact_margin`]: equal to [`Tyre::force`] where the margin is positive. An
    /// integrator that has not yet located lift-off (or touch-down) steps through this
    /// continuation instead of a kink.
    fn contact_force(&self, deflection: f64, rate: f64) -> f64;

    /// A continuous function [m] that is positive while the tyre carries load and crosses zero
    /// where the force law switches (touch-down, lift-off). An integrator locates its zeros.
    fn contact_margin(&self, deflection: f64, rate: f64) -> f64;

    /// Elastic energy [J] stored in the tyre's spring at `deflection` [m] (0 off the ground).
    /// `∫ force · rate dt` minus its change is the tyre's dissipation, never negative.
    fn stored_energy(&self, deflection: f64) -> f64;

    /// The segment of the deflection [m] a piecewise-smooth force law (a measured curve) is
    /// on, for a motion at `rate` [m/s] (the one it enters at a kink); 0 for a smooth law.
    fn deflection_segment(&self, deflection: f64, rate: f64) -> usize {
        let _ = (deflection, rate);
        0
    }

    /// How far `deflection` [m] is inside `segment` from the kinks of the law [m]: positive
    /// inside, negative past a kink; infinite for a smooth law. An integrator locates its
    /// zeros.
    fn kink_margin(&self, segment: usize, deflection: f64) -> f64 {
        let _ = (segment, deflection);
        f64::INFINITY
    }

    /// Whether the law has kinks in deflection at all (an integrator then watches them).
    fn has_kinks(&self) -> bool {
        false
    }
}

/// The aerodynamic lift on the aircraft as a function of time since touch-down.
pub trait Lift {
    /// Lift [N], positive upward, at `time` [s] after first contact.
    fn force(&self, time: f64) -> f64;

    /// Times [s] where the schedule is not smooth (table breakpoints); an integrator steps to
    /// them exactly. Empty for a smooth schedule.
    fn breakpoints(&self) -> &[f64] {
        &[]
    }
}

/// What a controller can measure on the gear at an instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measurement {
    /// Time since first contact [s].
    pub time: f64,
    /// Stroke `s` [m], compression positive.
    pub stroke: f64,
    /// Stroke rate `ṡ` [m/s].
    pub stroke_rate: f64,
    /// Upper (sprung) mass velocity [m/s], positive downward.
    pub upper_velocity: f64,
    /// Lower (unsprung) mass velocity [m/s], positive downward.
    pub lower_velocity: f64,
}

/// A held controller output: the command issued at a sample instant and the yield stress that
/// was applied at that instant (where a lagging actuator starts from).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Hold {
    /// Sample instant [s].
    pub time: f64,
    /// Yield stress commanded at that instant [Pa].
    pub command: f64,
    /// Yield stress applied at that instant [Pa].
    pub initial: f64,
}

/// A semi-active control law with its actuator: the yield stress the valve gets.
///
/// A continuous controller ([`Control::sample_period`] `None`) applies
/// [`Control::yield_stress`] of the current measurement at every instant. A digital one is
/// sampled every period: at each sample instant the integrator asks for a new command and
/// holds it (zero-order hold); between samples the applied yield stress is
/// [`Control::applied`], a function of time alone (an actuator's lag has a closed form), so
/// each hold interval integrates smoothly.
pub trait Control {
    /// The yield stress [Pa] the law commands at this measurement; never negative.
    fn yield_stress(&self, measurement: &Measurement) -> f64;

    /// The yield stress [Pa] of a law that commands the same at every measurement, so that an
    /// integrator may skip the law in its right-hand side; `None` (the default) for the others.
    fn constant(&self) -> Option<f64> {
        None
    }

    /// Sample period [s] of a digital controller; `None` for a continuous one.
    fn sample_period(&self) -> Option<f64> {
        None
    }

    /// The yield stress [Pa] applied at `time` [s] within `hold`; the default applies the
    /// command at once.
    fn applied(&self, hold: &Hold, time: f64) -> f64 {
        let _ = time;
        hold.command
    }

    /// Times [s] at which the applied yield stress jumps (a fail-safe cut-off); an
    /// integrator steps to them exactly.
    fn breakpoints(&self) -> &[f64] {
        &[]
    }

    /// Whether the command at `measurement` hangs on a comparison the measurement does not
    /// decide: a switching surface of the law (a sign, a threshold) within `resolution` of it
    /// (per quantity, what the integration resolves of each; 0 for one that is exact, such as
    /// the rate of a locked strut), across which the command jumps. An integrator flags what
    /// such a sample decides as branch-sensitive. The default: a law without such surfaces.
    fn decided_within(&self, measurement: &Measurement, resolution: &Measurement) -> bool {
        let _ = (measurement, resolution);
        false
    }
}

/// An MR fluid's yield stress against magnetic field strength.
pub trait FieldResponse {
    /// Yield stress [Pa] at field `field` [A/m].
    fn yield_stress(&self, field: f64) -> f64;

    /// The field [A/m] that gives `yield_stress` [Pa]; `None` at or beyond saturation.
    fn field(&self, yield_stress: f64) -> Option<f64>;
}

macro_rules! forward {
    ($tr:ident { $( fn $m:ident(&self $(, $a:ident : $t:ty)*) -> $r:ty; )* }) => {
        impl<T: $tr + ?Sized> $tr for &T {
            $( fn $m(&self $(, $a: $t)*) -> $r { (**self).$m($($a),*) } )*
        }
        impl<T: $tr + ?Sized> $tr for Box<T> {
            $( fn $m(&self $(, $a: $t)*) -> $r { (**self).$m($($a),*) } )*
        }
    };
}

forward!(Rheology {
    fn slit_flow(&self, slit: &Slit, pressure_drop: f64, yield_stress: f64) -> f64;
    fn slit_yield_pressure(&self, slit: &Slit, yield_stress: f64) -> f64;
    fn slit_pressure_drop(&self, slit: &Slit, flow: f64, yield_stress: f64) -> Option<f64>;
    fn linear_slit_resistance(&self, slit: &Slit) -> Option<f64>;
    fn slit_pressure_drop_slope(&self, slit: &Slit, flow: f64, yield_stress: f64, drop: f64) -> Option<f64>;
});
forward!(Damper {
    fn force(&self, rate: f64, yield_stress: f64) -> f64;
    fn breakaway_force(&self, yield_stress: f64) -> f64;
    fn force_at(&self, stroke: f64, rate: f64, yield_stress: f64) -> f64;
    fn rate_slope(&self, rate: f64, yield_stress: f64, force: f64) -> Option<f64>;
    fn stroke_segment(&self, stroke: f64, rate: f64) -> usize;
    fn kink_margin(&self, segment: usize, stroke: f64) -> f64;
    fn has_kinks(&self) -> bool;
    fn has_states(&self) -> bool;
    fn initial_states(&self, stroke: f64, yield_stress: f64) -> DamperStates;
    fn force_with_states(&self, states: &DamperStates, segment: usize, stroke: f64, rate: f64, yield_stress: f64) -> f64;
    fn state_rates(&self, states: &DamperStates, segment: usize, stroke: f64, rate: f64, yield_stress: f64) -> DamperStates;
    fn force_and_state_rates(&self, states: &DamperStates, segment: usize, stroke: f64, rate: f64, yield_stress: f64) -> (f64, DamperStates);
    fn state_margin(&self, segment: usize, states: &DamperStates, stroke: f64, rate: f64) -> f64;
    fn enter_state_segment(&self, segment: usize, states: &mut DamperStates, stroke: f64, rate: f64, crossed: bool) -> usize;
    fn state_error_scales(&self, segment: usize) -> [(f64, f64); 3];
    fn force_rate_with_states(&self, states: &DamperStates, state_rates: &DamperStates, segment: usize, motion: (f64, f64, f64)) -> Option<f64>;
});
forward!(GasSpring {
    fn force(&self, stroke: f64) -> f64;
    fn stiffness(&self, stroke: f64) -> f64;
    fn energy(&self, stroke: f64) -> f64;
    fn stiffness_at_force(&self, stroke: f64, force: f64) -> f64;
    fn energy_at_force(&self, stroke: f64, force: f64) -> f64;
    fn force_near(&self, stroke: f64, base_stroke: f64, base_force: f64) -> f64;
    fn stroke_limit(&self) -> f64;
    fn pneumatic_area(&self) -> Option<f64>;
    fn extended_volume(&self) -> Option<f64>;
});
forward!(Tyre {
    fn force(&self, deflection: f64, rate: f64) -> f64;
    fn contact_force(&self, deflection: f64, rate: f64) -> f64;
    fn contact_margin(&self, deflection: f64, rate: f64) -> f64;
    fn stored_energy(&self, deflection: f64) -> f64;
    fn deflection_segment(&self, deflection: f64, rate: f64) -> usize;
    fn kink_margin(&self, segment: usize, deflection: f64) -> f64;
    fn has_kinks(&self) -> bool;
});
forward!(Lift {
    fn force(&self, time: f64) -> f64;
    fn breakpoints(&self) -> &[f64];
});
forward!(Control {
    fn yield_stress(&self, measurement: &Measurement) -> f64;
    fn constant(&self) -> Option<f64>;
    fn sample_period(&self) -> Option<f64>;
    fn applied(&self, hold: &Hold, time: f64) -> f64;
    fn breakpoints(&self) -> &[f64];
    fn decided_within(&self, measurement: &Measurement, resolution: &Measurement) -> bool;
});
forward!(Friction {
    fn force(&self, gas_force: f64) -> f64;
    fn work(&self, travel: f64, gas_work: f64) -> f64;
});
forward!(FieldResponse {
    fn yield_stress(&self, field: f64) -> f64;
    fn field(&self, yield_stress: f64) -> Option<f64>;
});

#[cfg(test)]
mod tests {
    use super::*;

    struct Flat(f64);
    impl Lift for Flat {
        fn force(&self, _time: f64) -> f64 {
            self.0
        }
    }

    #[test]
    fn references_and_boxes_forward_to_the_model() {
        let boxed: Box<dyn Lift> = Box::new(Flat(3.0));
        let by_ref: &dyn Lift = &Flat(4.0);
        approx::assert_relative_eq!(boxed.force(1.0), 3.0);
        approx::assert_relative_eq!(by_ref.force(1.0), 4.0);
        assert!(boxed.breakpoints().is_empty());
    }

    /// A gas spring with its optional geometry: what the pressure and compression-ratio
    /// metrics read.
    struct Chamber;
    impl GasSpring for Chamber {
        fn force(&self, _stroke: f64) -> f64 {
            1.0
        }
        fn stiffness(&self, _stroke: f64) -> f64 {
            0.0
        }
        fn energy(&self, _stroke: f64) -> f64 {
            0.0
        }
        fn stiffness_at_force(&self, _stroke: f64, force: f64) -> f64 {
            2.0 * force
        }
        fn energy_at_force(&self, _stroke: f64, force: f64) -> f64 {
            3.0 * force
        }
        fn stroke_limit(&self) -> f64 {
            0.3
        }
        fn pneumatic_area(&self) -> Option<f64> {
            Some(0.01)
        }
        fn extended_volume(&self) -> Option<f64> {
            Some(0.002)
        }
    }

    #[test]
    fn methods_with_a_default_forward_too() {
        fn geometry<G: GasSpring>(gas: &G) -> (Option<f64>, Option<f64>) {
            (gas.pneumatic_area(), gas.extended_volume())
        }
        let by_ref: &dyn GasSpring = &Chamber;
        let boxed: Box<dyn GasSpring> = Box::new(Chamber);
        let want = (Some(0.01), Some(0.002));
        assert_eq!(geometry(&by_ref), want);
        assert_eq!(geometry(&boxed), want);
        assert_eq!(geometry(&&Chamber), want);
        fn from_force<G: GasSpring>(gas: &G) -> (f64, f64) {
            (
                gas.stiffness_at_force(0.1, 5.0),
                gas.energy_at_force(0.1, 5.0),
            )
        }
        assert_eq!(from_force(&by_ref), (10.0, 15.0));
        assert_eq!(from_force(&boxed), (10.0, 15.0));
    }
}
