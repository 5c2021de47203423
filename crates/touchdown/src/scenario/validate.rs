//! Every value of a scenario against its documented range, and the rules that relate
//! sections (an orifice has no field). The ranges are wide enough for any landing gear, from
//! a drone's to an airliner's, and keep the solve well posed; the README lists them.

use super::Scenario;
use super::check::{
    Checker, Problems, Value, between, finite_non_negative, non_negative, positive,
};
use super::sections::{
    ActuatorSpec, ControlSpec, FluidSpec, FrictionSpec, LiftSpec, SpinUpSpec, StopsSpec, TyreSpec,
    ValveSpec,
};

/// The most history samples, or controller samples, one run may ask for.
pub const MAX_SAMPLES: f64 = 1.0e6;
/// The largest step bound: at about 0.5 µs a step, a run that hits it ends within seconds.
pub const MAX_STEPS: u64 = 5_000_000;
/// The largest event bound: a located event costs a few µs.
pub const MAX_EVENTS: u64 = 1_000_000;
/// The longest lift table.
pub const MAX_TABLE_LEN: usize = 10_000;
/// The largest `atol` as a fraction of the stroke: a looser one no longer controls the motion.
pub const MAX_ATOL_PER_STROKE: f64 = 1.0e-3;

/// Check every value and every rule between sections; report all problems at once.
pub fn validate(s: &Scenario) -> Result<(), Problems> {
    let mut c = Checker::default();
    aircraft(&mut c, s);
    lift(&mut c, &s.lift);
    gas(&mut c, s);
    valve(&mut c, &s.valve);
    fluid(&mut c, s);
    control(&mut c, s);
    if let Some(a) = &s.actuator {
        actuator(&mut c, a, s.simulation.duration);
    }
    if let Some(FrictionSpec::Coulomb {
        force,
        gas_coefficient,
    }) = s.friction
    {
        c.range("friction.force", force, non_negative(1e7));
        c.range(
            "friction.gas_coefficient",
            gas_coefficient,
            non_negative(1.0),
        );
    }
    if let StopsSpec::Elastic { stiffness, damping } = s.stops {
        c.range("stops.stiffness", stiffness, between(1e3, 1e12));
        c.range("stops.damping", damping, non_negative(1e9));
    }
    tyre(&mut c, &s.tyre);
    if let Some(w) = &s.spin_up {
        spin_up(&mut c, w);
    }
    simulation(&mut c, s);
    c.finish()
}

/// The ranges of `[spin_up]`: any wheel from a drone's to an airliner's bogie.
fn spin_up(c: &mut Checker, w: &SpinUpSpec) {
    c.range(
        "spin_up.forward_speed",
        w.forward_speed,
        non_negative(200.0),
    );
    let friction = c.range("spin_up.friction", w.friction, non_negative(2.0));
    if let Some(mu_s) = w.static_friction
        && c.range("spin_up.static_friction", mu_s, non_negative(2.0))
        && friction
    {
        c.relate(
            "spin_up.static_friction",
            &["spin_up.friction"],
            mu_s >= w.friction,
            || {
                format!(
                    "{} is below spin_up.friction = {}: a rolling tyre holds at least what a sliding one does",
                    Value(mu_s),
                    Value(w.friction)
                )
            },
        );
    }
    c.range("spin_up.wheel_inertia", w.wheel_inertia, between(1e-6, 1e5));
    c.range(
        "spin_up.rolling_radius",
        w.rolling_radius,
        between(1e-3, 5.0),
    );
    c.range("spin_up.pre_rotation", w.pre_rotation, non_negative(200.0));
    c.range(
        "spin_up.fore_aft_stiffness",
        w.fore_aft_stiffness,
        between(1.0, 1e10),
    );
    c.range(
        "spin_up.fore_aft_damping",
        w.fore_aft_damping,
        non_negative(1e8),
    );
    if let Some(m) = w.fore_aft_mass {
        c.range("spin_up.fore_aft_mass", m, between(1e-3, 1e6));
    }
}

fn aircraft(c: &mut Checker, s: &Scenario) {
    let a = &s.aircraft;
    c.range("aircraft.upper_mass", a.upper_mass, between(1e-3, 1e6));
    c.range("aircraft.lower_mass", a.lower_mass, between(1e-3, 1e6));
    c.range("aircraft.sink_speed", a.sink_speed, non_negative(20.0));
    c.range("aircraft.gravity", a.gravity, positive(100.0));
}

fn lift(c: &mut Checker, l: &LiftSpec) {
    match l {
        LiftSpec::Seed {} => {}
        LiftSpec::Constant { ratio } => {
            c.range("lift.ratio", *ratio, non_negative(10.0));
        }
        LiftSpec::Table { times, ratios } => {
            let len_ok = |n: usize| (2..=MAX_TABLE_LEN).contains(&n);
            c.require("lift.times", len_ok(times.len()), || {
                format!(
                    "a table needs 2 to {MAX_TABLE_LEN} entries, got {}",
                    times.len()
                )
            });
            c.require("lift.ratios", ratios.len() == times.len(), || {
                format!(
                    "{} ratios for {} times: give one ratio per time",
                    ratios.len(),
                    times.len()
                )
            });
            for (i, t) in times.iter().enumerate() {
                let key = format!("lift.times[{i}]");
                if c.range(&key, *t, finite_non_negative()) && i > 0 && times[i - 1] < *t {
                    continue;
                }
                if i > 0 && !c.failed(&key) {
                    c.fail(
                        key,
                        format!(
                            "{} does not exceed the time before it, {}: times must increase",
                            Value(*t),
                            Value(times[i - 1])
                        ),
                    );
                }
            }
            for (i, r) in ratios.iter().enumerate() {
                c.range(&format!("lift.ratios[{i}]"), *r, non_negative(10.0));
            }
        }
    }
}

fn gas(c: &mut Checker, s: &Scenario) {
    let g = &s.gas;
    let area = c.range("gas.area", g.area, between(1e-6, 10.0));
    c.range("gas.pressure", g.pressure, positive(1e9));
    let volume = c.range("gas.volume", g.volume, positive(1e3));
    c.range(
        "gas.polytropic_index",
        g.polytropic_index,
        between(1.0, 2.0),
    );
    let stroke = c.range("gas.stroke", g.stroke, between(1e-3, 10.0));
    if area && volume && stroke {
        let swept = g.area * g.stroke;
        c.relate(
            "gas.volume",
            &["gas.area", "gas.stroke"],
            g.volume > swept,
            || {
                format!(
                    "{} must exceed gas.area × gas.stroke = {} (the stroke would exhaust the gas)",
                    Value(g.volume),
                    Value(swept)
                )
            },
        );
    }
}

fn valve(c: &mut Checker, v: &ValveSpec) {
    match v {
        ValveSpec::Mr {
            hydraulic_area,
            inactive_length,
            active_length,
            gap,
            diameter,
        } => {
            let (gap, diameter) = (*gap, *diameter);
            c.range("valve.hydraulic_area", *hydraulic_area, between(1e-6, 10.0));
            c.range(
                "valve.inactive_length",
                *inactive_length,
                non_negative(10.0),
            );
            c.range("valve.active_length", *active_length, between(1e-6, 10.0));
            let gap_ok = c.range("valve.gap", gap, between(1e-6, 0.1));
            let diameter_ok = c.range("valve.diameter", diameter, between(1e-4, 10.0));
            if gap_ok && diameter_ok {
                c.relate("valve.gap", &["valve.diameter"], gap < diameter, || {
                    format!(
                        "{} must be below valve.diameter = {} (the gap is a slit around it)",
                        Value(gap),
                        Value(diameter)
                    )
                });
            }
        }
        ValveSpec::Orifice {
            hydraulic_area,
            area,
            recoil_area,
            discharge_coefficient,
            density,
        } => {
            let hydraulic_area = *hydraulic_area;
            let a_h = c.range("valve.hydraulic_area", hydraulic_area, between(1e-6, 10.0));
            for (key, value) in [("valve.area", *area), ("valve.recoil_area", *recoil_area)] {
                if c.range(key, value, between(1e-9, 10.0)) && a_h {
                    c.relate(
                        key,
                        &["valve.hydraulic_area"],
                        value < hydraulic_area,
                        || {
                            format!(
                                "{} must be below valve.hydraulic_area = {}",
                                Value(value),
                                Value(hydraulic_area)
                            )
                        },
                    );
                }
            }
            c.range(
                "valve.discharge_coefficient",
                *discharge_coefficient,
                positive(1.0),
            );
            c.range("valve.density", *density, between(1.0, 1e5));
        }
        ValveSpec::MeteringPin {
            hydraulic_area,
            strokes,
            areas,
            recoil_area,
            discharge_coefficient,
            density,
        } => {
            let a_h = c.range("valve.hydraulic_area", *hydraulic_area, between(1e-6, 10.0));
            table(
                c,
                "valve.strokes",
                strokes,
                "valve.areas",
                areas.len(),
                10.0,
            );
            for (i, &a) in areas.iter().enumerate() {
                let key = format!("valve.areas[{i}]");
                if c.range(&key, a, between(1e-9, 10.0)) && a_h {
                    c.relate(&key, &["valve.hydraulic_area"], a < *hydraulic_area, || {
                        format!(
                            "{} must be below valve.hydraulic_area = {}",
                            Value(a),
                            Value(*hydraulic_area)
                        )
                    });
                }
            }
            if c.range("valve.recoil_area", *recoil_area, between(1e-9, 10.0)) && a_h {
                c.relate(
                    "valve.recoil_area",
                    &["valve.hydraulic_area"],
                    recoil_area < hydraulic_area,
                    || {
                        format!(
                            "{} must be below valve.hydraulic_area = {}",
                            Value(*recoil_area),
                            Value(*hydraulic_area)
                        )
                    },
                );
            }
            c.range(
                "valve.discharge_coefficient",
                *discharge_coefficient,
                positive(1.0),
            );
            c.range("valve.density", *density, between(1.0, 1e5));
        }
    }
}

/// A table's abscissae under `key` (finite, from 0, strictly increasing, at most `most`),
/// with `values` entries under `values_key`, 2 to [`MAX_TABLE_LEN`] of them.
fn table(c: &mut Checker, key: &str, xs: &[f64], values_key: &str, values: usize, most: f64) {
    c.require(key, (2..=MAX_TABLE_LEN).contains(&xs.len()), || {
        format!(
            "a table needs 2 to {MAX_TABLE_LEN} entries, got {}",
            xs.len()
        )
    });
    c.require(values_key, values == xs.len(), || {
        format!(
            "{values} entries for {} in {key}: give one per entry",
            xs.len()
        )
    });
    for (i, &x) in xs.iter().enumerate() {
        let entry = format!("{key}[{i}]");
        if !c.range(&entry, x, between(0.0, most)) {
            continue;
        }
        if i == 0 {
            c.require(&entry, x == 0.0, || {
                format!("{} must be 0: a table starts there", Value(x))
            });
        } else if x <= xs[i - 1] {
            c.fail(
                entry,
                format!(
                    "{} does not exceed the entry before it, {}: entries must increase",
                    Value(x),
                    Value(xs[i - 1])
                ),
            );
        }
    }
}

fn fluid(c: &mut Checker, s: &Scenario) {
    match (&s.valve, &s.fluid) {
        (ValveSpec::Mr { .. }, None) => c.fail(
            "fluid",
            "the MR valve (valve.model = \"mr\") needs a [fluid] section",
        ),
        (v, Some(_)) if v.is_orifice() => c.fail(
            "fluid",
            format!(
                "{} takes no [fluid]: its law carries the density and it has no field; \
                 remove the section",
                article(v)
            ),
        ),
        (_, Some(FluidSpec::Newtonian { viscosity } | FluidSpec::Bingham { viscosity })) => {
            c.range("fluid.viscosity", *viscosity, between(1e-6, 1e4));
        }
        (
            _,
            Some(FluidSpec::HerschelBulkley {
                consistency,
                flow_index,
            }),
        ) => {
            c.range("fluid.consistency", *consistency, between(1e-6, 1e4));
            c.range("fluid.flow_index", *flow_index, between(0.1, 3.0));
        }
        (_, None) => {}
    }
}

/// "an orifice" or "a metering pin".
fn article(v: &ValveSpec) -> &'static str {
    match v {
        ValveSpec::MeteringPin { .. } => "a metering pin",
        _ => "an orifice",
    }
}

/// Why the strut cannot use a field, if it cannot.
fn no_field(s: &Scenario) -> Option<&'static str> {
    match (&s.valve, &s.fluid) {
        (ValveSpec::Orifice { .. }, _) => Some("an orifice has no field"),
        (ValveSpec::MeteringPin { .. }, _) => Some("a metering pin has no field"),
        (_, Some(FluidSpec::Newtonian { .. })) => Some("a Newtonian fluid has no yield stress"),
        _ => None,
    }
}

fn control(c: &mut Checker, s: &Scenario) {
    if let Some(why) = no_field(s) {
        c.require("control.model", s.control == ControlSpec::off(), || {
            format!(
                "\"{}\" needs a field, but {why}: leave [control] out or set model = \"off\"",
                s.control.model()
            )
        });
        c.require("actuator", s.actuator.is_none(), || {
            format!("{why}: remove [actuator]")
        });
    } else if s.control == ControlSpec::off() {
        c.require("actuator", s.actuator.is_none(), || {
            "the field is off (control.model = \"off\"): an actuator has nothing to drive; \
             remove [actuator]"
                .to_string()
        });
    }
    match s.control {
        ControlSpec::Off {} => {}
        ControlSpec::Constant { yield_stress } => {
            c.range("control.yield_stress", yield_stress, non_negative(1e6));
        }
        ControlSpec::Skyhook { gain, .. } | ControlSpec::Groundhook { gain, .. } => {
            c.range("control.gain", gain, non_negative(1e9));
        }
        ControlSpec::Hybrid { gain, alpha, .. } => {
            c.range("control.gain", gain, non_negative(1e9));
            c.range("control.alpha", alpha, between(0.0, 1.0));
        }
        ControlSpec::ForceTarget {
            stroke_margin,
            assumed_lift_ratio,
        } => {
            if c.range("control.stroke_margin", stroke_margin, non_negative(10.0))
                && !c.failed("gas.stroke")
            {
                c.relate(
                    "control.stroke_margin",
                    &["gas.stroke"],
                    stroke_margin < s.gas.stroke,
                    || {
                        format!(
                            "{} must be below gas.stroke = {}",
                            Value(stroke_margin),
                            Value(s.gas.stroke)
                        )
                    },
                );
            }
            c.range(
                "control.assumed_lift_ratio",
                assumed_lift_ratio,
                non_negative(10.0),
            );
        }
    }
}

fn actuator(c: &mut Checker, a: &ActuatorSpec, duration: f64) {
    match (a.max_field, a.max_current) {
        (Some(_), Some(_)) => c.fail(
            "actuator.max_current",
            "give either actuator.max_field or actuator.max_current, not both",
        ),
        (Some(h), None) => {
            c.range("actuator.max_field", h, positive(2e6));
        }
        (None, Some(current)) => {
            let ok = c.range("actuator.max_current", current, positive(1e3));
            let turns = a.coil_turns.unwrap_or(f64::NAN);
            let length = a.coil_length.unwrap_or(f64::NAN);
            for (key, value) in [
                ("actuator.coil_turns", a.coil_turns),
                ("actuator.coil_length", a.coil_length),
            ] {
                c.require(key, value.is_some(), || {
                    "actuator.max_current needs the coil: give coil_turns and coil_length".into()
                });
            }
            let turns_ok =
                a.coil_turns.is_some() && c.range("actuator.coil_turns", turns, between(1.0, 1e6));
            let length_ok = a.coil_length.is_some()
                && c.range("actuator.coil_length", length, between(1e-6, 1.0));
            if ok && turns_ok && length_ok {
                let field = current * turns / length;
                c.relate(
                    "actuator.max_current",
                    &["actuator.coil_turns", "actuator.coil_length"],
                    field <= 2e6,
                    || {
                        format!(
                            "{} gives a field N I / l = {} A/m, above the largest value 2e6",
                            Value(current),
                            Value(field)
                        )
                    },
                );
            }
        }
        (None, None) => {
            for (key, value) in [
                ("actuator.coil_turns", a.coil_turns),
                ("actuator.coil_length", a.coil_length),
            ] {
                c.require(key, value.is_none(), || {
                    "the coil keys go with actuator.max_current".into()
                });
            }
        }
    }
    c.range(
        "actuator.volume_fraction",
        a.volume_fraction,
        between(0.01, 0.6),
    );
    c.range("actuator.curve_scale", a.curve_scale, positive(100.0));
    if c.range(
        "actuator.time_constant",
        a.time_constant,
        non_negative(10.0),
    ) {
        c.require(
            "actuator.time_constant",
            a.time_constant == 0.0 || a.sample_rate.is_some(),
            || "a field lag needs a sampled controller: give actuator.sample_rate".into(),
        );
    }
    if let Some(rate) = a.sample_rate
        && c.range("actuator.sample_rate", rate, between(1.0, 1e7))
        && duration.is_finite()
    {
        c.relate(
            "actuator.sample_rate",
            &["simulation.duration"],
            rate * duration <= MAX_SAMPLES,
            || {
                format!(
                    "{} Hz over simulation.duration = {} s is more than {} samples",
                    Value(rate),
                    Value(duration),
                    Value(MAX_SAMPLES)
                )
            },
        );
    }
    if let Some(t) = a.fail_time {
        c.range("actuator.fail_time", t, finite_non_negative());
    }
}

fn tyre(c: &mut Checker, t: &TyreSpec) {
    match t {
        TyreSpec::Linear {
            stiffness, damping, ..
        } => {
            c.range("tyre.stiffness", *stiffness, between(1.0, 1e10));
            c.range("tyre.damping", *damping, non_negative(1e8));
        }
        TyreSpec::Table {
            deflections,
            forces,
            damping,
            ..
        } => {
            table(
                c,
                "tyre.deflections",
                deflections,
                "tyre.forces",
                forces.len(),
                10.0,
            );
            for (i, &f) in forces.iter().enumerate() {
                let key = format!("tyre.forces[{i}]");
                if !c.range(&key, f, between(0.0, 1e9)) {
                    continue;
                }
                if i == 0 {
                    c.require(&key, f == 0.0, || {
                        format!(
                            "{} must be 0: the tyre carries nothing undeflected",
                            Value(f)
                        )
                    });
                } else if f <= forces[i - 1] {
                    c.fail(
                        key,
                        format!(
                            "{} does not exceed the force before it, {}: forces must increase \
                             with deflection",
                            Value(f),
                            Value(forces[i - 1])
                        ),
                    );
                }
            }
            // The first slope sets the contact's stiffness scale, as tyre.stiffness does.
            if let ([0.0, x1, ..], [_, f1, ..]) = (deflections.as_slice(), forces.as_slice()) {
                let slope = f1 / x1;
                c.require("tyre.forces[1]", slope.is_nan() || slope <= 1e10, || {
                    format!(
                        "the first segment's stiffness {} N/m is above the largest value 1e10",
                        Value(slope)
                    )
                });
            }
            c.range("tyre.damping", *damping, non_negative(1e8));
        }
    }
}

fn simulation(c: &mut Checker, s: &Scenario) {
    let m = &s.simulation;
    let duration = c.range("simulation.duration", m.duration, positive(100.0));
    if c.range(
        "simulation.output_interval",
        m.output_interval,
        positive(100.0),
    ) && duration
    {
        c.relate(
            "simulation.output_interval",
            &["simulation.duration"],
            m.duration / m.output_interval <= MAX_SAMPLES,
            || {
                format!(
                    "{} s over simulation.duration = {} s is more than {} samples",
                    Value(m.output_interval),
                    Value(m.duration),
                    Value(MAX_SAMPLES)
                )
            },
        );
    }
    c.range("simulation.rtol", m.rtol, between(1e-14, 0.1));
    if c.range("simulation.atol", m.atol, between(1e-15, 1.0)) && !c.failed("gas.stroke") {
        let most = MAX_ATOL_PER_STROKE * s.gas.stroke;
        c.relate("simulation.atol", &["gas.stroke"], m.atol <= most, || {
            format!(
                "{} m is larger than the motion it controls: at most {} of gas.stroke, {}",
                Value(m.atol),
                Value(MAX_ATOL_PER_STROKE),
                Value(most)
            )
        });
    }
    let steps_ok = (1..=MAX_STEPS).contains(&m.max_steps);
    c.require("simulation.max_steps", steps_ok, || {
        format!("{} is outside 1..={MAX_STEPS}", m.max_steps)
    });
    c.require(
        "simulation.max_events",
        (1..=MAX_EVENTS).contains(&m.max_events),
        || format!("{} is outside 1..={MAX_EVENTS}", m.max_events),
    );
    if c.range("simulation.max_step", m.max_step, positive(100.0)) && duration && steps_ok {
        // Steps that small cannot reach the end within the step bound.
        let least = m.duration / m.max_steps as f64;
        c.relate("simulation.max_step", &["simulation.duration", "simulation.max_steps"], m.max_step >= least, || {
            format!(
                "{} s cannot reach simulation.duration within simulation.max_steps: at least {} s",
                Value(m.max_step),
                Value(least)
            )
        });
    }
}
