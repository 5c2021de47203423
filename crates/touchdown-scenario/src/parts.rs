//! The parts a scenario can choose, each a closed set of models dispatched by a match: the
//! right-hand side calls them several times per evaluation, and a match on a variant that
//! never changes within a landing is predicted perfectly and lets the model inline, where a
//! boxed trait object would cost an indirect call and stop inlining at it.

use touchdown_core::{Damper, DamperStates, Lift, Tyre};
use touchdown_damper::{BoucWen, Spencer, StrutDamper};
use touchdown_lift::{ConstantLift, TableLift, TanhLift};
use touchdown_rheology::{Bingham, HerschelBulkley, Newtonian};
use touchdown_tyre::{LinearTyre, TableTyre};
use touchdown_valve::{MeteringPin, MrValve, Orifice};

/// The tyre a scenario chose: a closed set dispatched by a match, so the tyre stays inlined in
/// the right-hand side.
#[derive(Debug, Clone, PartialEq)]
pub enum ScenarioTyre {
    /// `model = "linear"`.
    Linear(LinearTyre),
    /// `model = "table"`.
    Table(TableTyre),
}

macro_rules! each_tyre {
    ($self:ident, $t:ident => $e:expr) => {
        match $self {
            ScenarioTyre::Linear($t) => $e,
            ScenarioTyre::Table($t) => $e,
        }
    };
}

impl Tyre for ScenarioTyre {
    #[inline(always)]
    fn force(&self, deflection: f64, rate: f64) -> f64 {
        each_tyre!(self, t => t.force(deflection, rate))
    }

    #[inline(always)]
    fn contact_force(&self, deflection: f64, rate: f64) -> f64 {
        each_tyre!(self, t => t.contact_force(deflection, rate))
    }

    #[inline(always)]
    fn contact_margin(&self, deflection: f64, rate: f64) -> f64 {
        each_tyre!(self, t => t.contact_margin(deflection, rate))
    }

    #[inline(always)]
    fn stored_energy(&self, deflection: f64) -> f64 {
        each_tyre!(self, t => t.stored_energy(deflection))
    }

    #[inline(always)]
    fn deflection_segment(&self, deflection: f64, rate: f64) -> usize {
        each_tyre!(self, t => t.deflection_segment(deflection, rate))
    }

    #[inline(always)]
    fn kink_margin(&self, segment: usize, deflection: f64) -> f64 {
        each_tyre!(self, t => t.kink_margin(segment, deflection))
    }

    #[inline(always)]
    fn has_kinks(&self) -> bool {
        each_tyre!(self, t => t.has_kinks())
    }
}

/// The valve a scenario chose, with its fluid for an MR valve.
#[derive(Debug, Clone, PartialEq)]
pub enum ScenarioValve {
    /// `model = "mr"` with a Newtonian fluid.
    MrNewtonian(MrValve<Newtonian>),
    /// `model = "mr"` with a Bingham fluid.
    MrBingham(MrValve<Bingham>),
    /// `model = "mr"` with a Herschel-Bulkley fluid.
    MrHerschelBulkley(MrValve<HerschelBulkley>),
    /// `model = "orifice"`.
    Orifice(Orifice),
    /// `model = "metering_pin"`.
    MeteringPin(MeteringPin),
    /// `[damper] model = "spencer"`, in place of the valve.
    Spencer(StrutDamper<Spencer>),
    /// `[damper] model = "bouc-wen"`, in place of the valve.
    BoucWen(StrutDamper<BoucWen>),
}

macro_rules! each_valve {
    ($self:ident, $v:ident => $e:expr) => {
        match $self {
            ScenarioValve::MrNewtonian($v) => $e,
            ScenarioValve::MrBingham($v) => $e,
            ScenarioValve::MrHerschelBulkley($v) => $e,
            ScenarioValve::Orifice($v) => $e,
            ScenarioValve::MeteringPin($v) => $e,
            ScenarioValve::Spencer($v) => $e,
            ScenarioValve::BoucWen($v) => $e,
        }
    };
}

impl Damper for ScenarioValve {
    #[inline(always)]
    fn force(&self, rate: f64, yield_stress: f64) -> f64 {
        each_valve!(self, v => v.force(rate, yield_stress))
    }

    #[inline(always)]
    fn breakaway_force(&self, yield_stress: f64) -> f64 {
        each_valve!(self, v => v.breakaway_force(yield_stress))
    }

    #[inline(always)]
    fn force_at(&self, stroke: f64, rate: f64, yield_stress: f64) -> f64 {
        each_valve!(self, v => v.force_at(stroke, rate, yield_stress))
    }

    #[inline(always)]
    fn rate_slope(&self, rate: f64, yield_stress: f64, force: f64) -> Option<f64> {
        each_valve!(self, v => v.rate_slope(rate, yield_stress, force))
    }

    #[inline(always)]
    fn stroke_segment(&self, stroke: f64, rate: f64) -> usize {
        each_valve!(self, v => v.stroke_segment(stroke, rate))
    }

    #[inline(always)]
    fn kink_margin(&self, segment: usize, stroke: f64) -> f64 {
        each_valve!(self, v => v.kink_margin(segment, stroke))
    }

    #[inline(always)]
    fn has_kinks(&self) -> bool {
        each_valve!(self, v => v.has_kinks())
    }

    #[inline(always)]
    fn has_states(&self) -> bool {
        each_valve!(self, v => v.has_states())
    }

    #[inline(always)]
    fn initial_states(&self, stroke: f64, yield_stress: f64) -> DamperStates {
        each_valve!(self, v => v.initial_states(stroke, yield_stress))
    }

    #[inline(always)]
    fn force_with_states(
        &self,
        states: &DamperStates,
        segment: usize,
        stroke: f64,
        rate: f64,
        yield_stress: f64,
    ) -> f64 {
        each_valve!(self, v => v.force_with_states(states, segment, stroke, rate, yield_stress))
    }

    #[inline(always)]
    fn state_rates(
        &self,
        states: &DamperStates,
        segment: usize,
        stroke: f64,
        rate: f64,
        yield_stress: f64,
    ) -> DamperStates {
        each_valve!(self, v => v.state_rates(states, segment, stroke, rate, yield_stress))
    }

    #[inline(always)]
    fn force_and_state_rates(
        &self,
        states: &DamperStates,
        segment: usize,
        stroke: f64,
        rate: f64,
        yield_stress: f64,
    ) -> (f64, DamperStates) {
        each_valve!(self, v => v.force_and_state_rates(states, segment, stroke, rate, yield_stress))
    }

    #[inline(always)]
    fn state_margin(&self, segment: usize, states: &DamperStates, stroke: f64, rate: f64) -> f64 {
        each_valve!(self, v => v.state_margin(segment, states, stroke, rate))
    }

    #[inline(always)]
    fn enter_state_segment(
        &self,
        segment: usize,
        states: &mut DamperStates,
        stroke: f64,
        rate: f64,
        crossed: bool,
    ) -> usize {
        each_valve!(self, v => v.enter_state_segment(segment, states, stroke, rate, crossed))
    }

    #[inline(always)]
    fn force_rate_with_states(
        &self,
        states: &DamperStates,
        state_rates: &DamperStates,
        segment: usize,
        motion: (f64, f64, f64),
    ) -> Option<f64> {
        each_valve!(self, v => v.force_rate_with_states(states, state_rates, segment, motion))
    }

    #[inline(always)]
    fn state_error_scales(&self, segment: usize) -> [(f64, f64); 3] {
        each_valve!(self, v => v.state_error_scales(segment))
    }
}

/// The lift schedule a scenario chose.
#[derive(Debug, Clone, PartialEq)]
pub enum ScenarioLift {
    /// `model = "seed"`: the seed's tanh schedule.
    Seed(TanhLift),
    /// `model = "constant"`.
    Constant(ConstantLift),
    /// `model = "table"`.
    Table(TableLift),
}

macro_rules! each_lift {
    ($self:ident, $l:ident => $e:expr) => {
        match $self {
            ScenarioLift::Seed($l) => $e,
            ScenarioLift::Constant($l) => $e,
            ScenarioLift::Table($l) => $e,
        }
    };
}

impl Lift for ScenarioLift {
    #[inline(always)]
    fn force(&self, time: f64) -> f64 {
        each_lift!(self, l => l.force(time))
    }

    #[inline(always)]
    fn breakpoints(&self) -> &[f64] {
        each_lift!(self, l => l.breakpoints())
    }
}

/// The most common composition, the default's (an MR valve with a Bingham fluid, the linear
/// tyre, the tanh lift, no strut friction), with its parts' types known at build time.
pub type CommonGear<'a> = touchdown_dynamics::Gear<
    &'a touchdown_gas::Polytropic,
    &'a MrValve<Bingham>,
    &'a LinearTyre,
    &'a TanhLift,
    &'a Box<dyn touchdown_core::Control + Send + Sync>,
>;

/// `gear` as a [`CommonGear`] when it is one: a landing of this composition then runs with no
/// dispatch on its parts, as fast as with the others compiled out; any other runs as built.
pub fn as_common(gear: &super::DynGear) -> Option<CommonGear<'_>> {
    let (ScenarioValve::MrBingham(valve), ScenarioTyre::Linear(tyre), ScenarioLift::Seed(lift)) =
        (gear.damper(), gear.tyre(), gear.lift())
    else {
        return None;
    };
    (*gear.friction() == touchdown_friction::Coulomb::none())
        .then(|| gear.borrowed_as(valve, tyre, lift))
}
