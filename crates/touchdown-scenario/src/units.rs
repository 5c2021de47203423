//! The unit of each numeric scenario key, as the README's scenario reference gives it: what a
//! study's plots write beside an axis; the imperial units that rules and measured files use.

/// One foot [m].
pub const FOOT: f64 = 0.3048;
/// One inch [m].
pub const INCH: f64 = 0.0254;
/// One pound (mass) [kg].
pub const POUND: f64 = 0.453_592_37;
/// One pound-force [N].
pub const POUND_FORCE: f64 = 4.448_221_615_260_5;
/// One square foot [m²].
pub const SQUARE_FOOT: f64 = FOOT * FOOT;

/// `(key, unit)` of every numeric key of every model; `-` is dimensionless.
const UNITS: [(&str, &str); 76] = [
    ("aircraft.upper_mass", "kg"),
    ("aircraft.lower_mass", "kg"),
    ("aircraft.sink_speed", "m/s"),
    ("aircraft.gravity", "m/s²"),
    ("lift.ratio", "-"),
    ("gas.area", "m²"),
    ("gas.pressure", "Pa"),
    ("gas.volume", "m³"),
    ("gas.polytropic_index", "-"),
    ("gas.stroke", "m"),
    ("valve.hydraulic_area", "m²"),
    ("valve.inactive_length", "m"),
    ("valve.active_length", "m"),
    ("valve.gap", "m"),
    ("valve.diameter", "m"),
    ("valve.area", "m²"),
    ("valve.recoil_area", "m²"),
    ("valve.discharge_coefficient", "-"),
    ("valve.density", "kg/m³"),
    ("fluid.viscosity", "Pa·s"),
    ("fluid.consistency", "Pa·sⁿ"),
    ("fluid.flow_index", "-"),
    ("control.yield_stress", "Pa"),
    ("control.gain", "N·s/m"),
    ("control.alpha", "-"),
    ("control.stroke_margin", "m"),
    ("control.assumed_lift_ratio", "-"),
    ("actuator.max_field", "A/m"),
    ("actuator.max_current", "A"),
    ("actuator.coil_turns", "-"),
    ("actuator.coil_length", "m"),
    ("actuator.volume_fraction", "-"),
    ("actuator.curve_scale", "-"),
    ("actuator.time_constant", "s"),
    ("actuator.sample_rate", "Hz"),
    ("actuator.fail_time", "s"),
    ("damper.c0a", "N·s/m"),
    ("damper.c0b", "N·s/(m·V)"),
    ("damper.k0", "N/m"),
    ("damper.c1a", "N·s/m"),
    ("damper.c1b", "N·s/(m·V)"),
    ("damper.k1", "N/m"),
    ("damper.x0", "m"),
    ("damper.alpha_a", "N/m"),
    ("damper.alpha_b", "N/(m·V)"),
    ("damper.gamma", "1/mⁿ"),
    ("damper.beta", "1/mⁿ"),
    ("damper.a", "-"),
    ("damper.n", "-"),
    ("damper.eta", "1/s"),
    ("damper.voltage_min", "V"),
    ("damper.voltage_max", "V"),
    ("damper.full_yield_stress", "Pa"),
    ("friction.force", "N"),
    ("friction.gas_coefficient", "-"),
    ("stops.stiffness", "N/m"),
    ("stops.damping", "N·s/m"),
    ("spin_up.forward_speed", "m/s"),
    ("spin_up.friction", "-"),
    ("spin_up.static_friction", "-"),
    ("spin_up.wheel_inertia", "kg·m²"),
    ("spin_up.rolling_radius", "m"),
    ("spin_up.pre_rotation", "m/s"),
    ("spin_up.fore_aft_stiffness", "N/m"),
    ("spin_up.fore_aft_damping", "N·s/m"),
    ("spin_up.fore_aft_mass", "kg"),
    ("tyre.stiffness", "N/m"),
    ("tyre.damping", "N·s/m"),
    ("simulation.duration", "s"),
    ("simulation.output_interval", "s"),
    ("simulation.rtol", "-"),
    ("simulation.atol", "-"),
    ("simulation.max_step", "s"),
    ("simulation.max_steps", "-"),
    ("simulation.max_events", "-"),
    ("simulation.redecide_rtol", "-"),
];

/// The unit of a numeric scenario key (`-` if it has none), or `None` for a key this table
/// does not know.
pub fn unit_of(key: &str) -> Option<&'static str> {
    UNITS.iter().find(|(k, _)| *k == key).map(|(_, u)| *u)
}

/// A key as an axis is labelled: `key [unit]`, or the key alone when its unit is unknown or
/// it has none.
pub fn axis_label(key: &str) -> String {
    match unit_of(key) {
        Some(unit) if unit != "-" => format!("{key} [{unit}]"),
        Some(_) => format!("{key} [-]"),
        None => key.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every number of the default scenario and of its commented sections has a unit.
    #[test]
    fn every_numeric_key_of_the_template_has_a_unit() {
        let text = crate::DEFAULT_SCENARIO;
        let mut section = String::new();
        for line in text.lines() {
            let line = line.trim_start_matches('#').trim();
            if let Some(name) = line.strip_prefix('[').and_then(|l| l.split(']').next()) {
                section = name.to_string();
                continue;
            }
            let Some((key, rest)) = line.split_once('=') else {
                continue;
            };
            let (key, value) = (key.trim(), rest.split('#').next().unwrap_or("").trim());
            let numeric = value.parse::<f64>().is_ok();
            if numeric && !key.contains(' ') && !section.is_empty() {
                let full = format!("{section}.{key}");
                assert!(unit_of(&full).is_some(), "{full} has no unit");
            }
        }
        assert_eq!(
            axis_label("aircraft.sink_speed"),
            "aircraft.sink_speed [m/s]"
        );
        assert_eq!(axis_label("lift.ratio"), "lift.ratio [-]");
        assert_eq!(axis_label("a.b"), "a.b");
    }
}
