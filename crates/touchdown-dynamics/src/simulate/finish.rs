//! The driver's end: the extremum rows put in place, the metrics and the energy account read
//! off the tracker, the simulation handed back.

use touchdown_core::{Control, Damper, Friction, GasSpring, Lift, Tyre};

use super::*;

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
    pub(super) fn finish(mut self) -> Simulation {
        self.insert_extremum_rows();
        let energy = self.account(&self.y);
        let a = self.gear.aircraft();
        let gas = self.gear.gas();
        let t = &self.tracker;
        let efficiency = t.first_stroke.and_then(|fs| {
            let denom = t.strut_force_max * fs.stroke;
            (denom > 0.0).then(|| fs.work / denom)
        });
        let metrics = Metrics {
            stroke_max: t.max_stroke.value,
            time_of_stroke_max: t.max_stroke.time,
            strut_force_max: t.strut_force_max,
            tyre_force_max: t.tyre_force_max,
            upper_displacement_max: t.upper_displacement_max,
            upper_velocity_min: t.upper_velocity_min,
            efficiency,
            ground_load_factor: t.tyre_force_max / a.total_weight(),
            first_stroke_end: t.first_stroke.map(|fs| fs.time),
            energy_residual_max: t.residual_max.max(energy.residual.abs()),
            strut_force_peak: t.strut_force_peak.max(t.strut_force_max),
            gas_pressure_max: gas
                .pneumatic_area()
                .map(|area| gas.force(t.max_stroke.value) / area),
            static_stroke: static_stroke(gas, a.upper_mass() * a.gravity()),
            compression_ratio: gas
                .pneumatic_area()
                .zip(gas.extended_volume())
                .map(|(area, v0)| v0 / (v0 - area * gas.stroke_limit())),
            bottomed: self.events.iter().any(|e| e.kind == EventKind::Bottoming),
            topped_out: self.events.iter().any(|e| e.kind == EventKind::TopOut),
            spin_up: self.fore_aft.as_ref().map(|fa| fa.metrics()),
            branch_sensitive: crate::BranchSensitive::NONE,
        };
        let mut metrics = metrics;
        metrics.branch_sensitive = self.branch_sensitive(&metrics);
        let (wheel_steps, wheel_rejected, wheel_evaluations) = self
            .fore_aft
            .as_ref()
            .map_or((0, 0, 0), |fa| (fa.steps, fa.rejected, fa.evaluations));
        Simulation {
            samples: self.samples,
            events: self.events,
            metrics,
            energy,
            steps: self.steps + wheel_steps,
            rejected_steps: self.rejected + wheel_rejected,
            evaluations: self.evaluations + wheel_evaluations,
            impacts: self.impacts,
            duration: self.settings.duration,
            pneumatic_area: gas.pneumatic_area(),
            redecided_rtol: None,
        }
    }
}

/// The stroke at which the gas force equals `weight` [N], the force rising with the stroke:
/// 0 if the preload already carries it, the total stroke if the gas never does. Bisection to
/// the last bit (at most 64 halvings of `[0, S_tot]`).
fn static_stroke<G: GasSpring>(gas: &G, weight: f64) -> f64 {
    let limit = gas.stroke_limit();
    if gas.force(0.0) >= weight {
        return 0.0;
    }
    if gas.force(limit) <= weight {
        return limit;
    }
    let (mut lo, mut hi) = (0.0, limit);
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if gas.force(mid) < weight {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}
