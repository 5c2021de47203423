//! Every value of a scenario against its documented range, and the rules that relate
//! sections (an orifice has no field). The ranges are wide enough for any landing gear, from
//! a drone's to an airliner's, and keep the solve well posed; the README lists them.

mod control;
mod damper;
mod valve;

use super::Scenario;
use super::check::{
    Checker, Problems, Value, between, finite_non_negative, non_negative, positive,
};
use super::sections::{FrictionSpec, LiftSpec, SpinUpSpec, StopsSpec, TyreSpec};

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

use control::{actuator, control};
use valve::{fluid, valve};

/// The most characters of a scenario's title: it heads a plot 1060 px wide.
const MAX_TITLE: usize = 80;

/// Check every value and every rule between sections; report all problems at once.
pub fn validate(s: &Scenario) -> Result<(), Problems> {
    let mut c = Checker::default();
    if let Some(title) = &s.title {
        let chars = title.chars().count();
        c.require(
            "title",
            (1..=MAX_TITLE).contains(&chars) && !title.chars().any(char::is_control),
            || format!("{title:?} is not a one-line title of 1 to {MAX_TITLE} characters"),
        );
    }
    aircraft(&mut c, s);
    lift(&mut c, &s.lift);
    gas(&mut c, s);
    valve(&mut c, &s.valve);
    fluid(&mut c, s);
    damper::damper(&mut c, s);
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

/// A table's abscissae under `key` (finite, from 0, strictly increasing, at most `most`),
/// with `values` entries under `values_key`, 2 to [`MAX_TABLE_LEN`] of them.
pub(super) fn table(
    c: &mut Checker,
    key: &str,
    xs: &[f64],
    values_key: &str,
    values: usize,
    most: f64,
) {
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
    c.range(
        "simulation.redecide_rtol",
        m.redecide_rtol,
        between(1e-14, 0.1),
    );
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
