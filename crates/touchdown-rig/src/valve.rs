//! The strut's MR valve on the rig: a damper without hysteresis, its yield stress following the
//! filtered voltage.

use touchdown_core::{Damper as _, ParamError, check_non_negative, check_positive};
use touchdown_damper::{Hysteretic, States, U};
use touchdown_rheology::Bingham;
use touchdown_valve::MrValve;

use serde::{Deserialize, Serialize};

/// The MR valve in the rig: the strut's valve (its geometry as `[valve]` has it) at the flow
/// `A ẋ`, a Bingham fluid of `viscosity`, the yield stress `yield_stress_a + yield_stress_b u`
/// with `u̇ = -η (u - v)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MrValveKeys {
    /// The piston's hydraulic area [m²].
    pub hydraulic_area: f64,
    /// The valve's lengths without and with field [m].
    #[serde(default)]
    pub inactive_length: f64,
    /// See `inactive_length`.
    pub active_length: f64,
    /// The annular gap [m].
    pub gap: f64,
    /// The valve's mean diameter [m].
    pub diameter: f64,
    /// The fluid's plastic viscosity [Pa s].
    pub viscosity: f64,
    /// The yield stress at 0 V [Pa] and per volt [Pa/V].
    pub yield_stress_a: f64,
    /// See `yield_stress_a`.
    pub yield_stress_b: f64,
    /// η [1/s].
    pub eta: f64,
}

/// The valve at the flow `A ẋ`: `F = F_valve(ẋ, τ_y(u))`, `τ_y = τa + τb u`.
#[derive(Debug, Clone)]
pub struct ValveDamper {
    valve: MrValve<Bingham>,
    yield_stress_a: f64,
    yield_stress_b: f64,
    eta: f64,
}

impl ValveDamper {
    /// The valve of `k`, every value checked.
    pub fn new(k: &MrValveKeys) -> Result<Self, ParamError> {
        let valve = MrValve::new(
            Bingham::new(k.viscosity)?,
            k.hydraulic_area,
            k.inactive_length,
            k.active_length,
            k.gap,
            k.diameter,
        )?;
        Ok(Self {
            valve,
            yield_stress_a: check_non_negative("yield_stress_a", k.yield_stress_a)?,
            yield_stress_b: check_non_negative("yield_stress_b", k.yield_stress_b)?,
            eta: check_positive("eta", k.eta)?,
        })
    }
}

impl Hysteretic for ValveDamper {
    fn rates(&self, s: &States, _x: f64, _xd: f64, v: f64) -> States {
        [0.0, 0.0, self.filter_rate(s[U], v)]
    }

    fn drive(&self, _s: &States, _x: f64, xd: f64) -> (f64, f64) {
        (xd, 0.0)
    }

    fn filter_rate(&self, u: f64, v: f64) -> f64 {
        -self.eta * (u - v)
    }

    fn force(&self, s: &States, _x: f64, xd: f64) -> f64 {
        let tau = self.yield_stress_a + self.yield_stress_b * s[U].max(0.0);
        self.valve.force(xd, tau)
    }

    fn z_bound(&self) -> f64 {
        0.0
    }

    fn stiffness(&self, _xd: f64) -> f64 {
        self.eta
    }

    /// No hysteresis: the valve's memory is its coil's alone.
    fn hysteresis(&self) -> [f64; 4] {
        [0.0, 0.0, 0.0, 1.0]
    }
}
