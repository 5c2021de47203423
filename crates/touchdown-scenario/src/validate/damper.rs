//! `[damper]`'s values: each model's parameters, the voltage range, and the coil's lag, which
//! the model's own `eta` filter is.

use super::super::Scenario;
use super::super::check::{Checker, Value, between, non_negative, positive};
use super::super::damper::{DamperSection, HystereticSpec};

/// The parameters of either model by key, with their ranges: any MR damper from a
/// laboratory's 3 kN to a landing gear's MN.
pub(super) fn damper(c: &mut Checker, s: &Scenario) {
    let Some(DamperSection { model, voltage }) = &s.damper else {
        return;
    };
    let damping = non_negative(1e9);
    let stiffness = non_negative(1e10);
    // The keys both models share: c0 and α in the voltage, k0, x0.
    let shared = |c: &mut Checker, [c0a, c0b, k0, x0, alpha_a, alpha_b]: [f64; 6]| {
        c.range("damper.c0a", c0a, damping);
        c.range("damper.c0b", c0b, damping);
        c.range("damper.k0", k0, stiffness);
        c.range("damper.x0", x0, between(-10.0, 10.0));
        c.range("damper.alpha_a", alpha_a, stiffness);
        c.range("damper.alpha_b", alpha_b, stiffness);
    };
    let (gamma, beta, a, n, eta) = match model {
        HystereticSpec::Spencer(k) => {
            shared(c, [k.c0a, k.c0b, k.k0, k.x0, k.alpha_a, k.alpha_b]);
            c.range("damper.c1a", k.c1a, damping);
            c.range("damper.c1b", k.c1b, damping);
            c.range("damper.k1", k.k1, stiffness);
            c.require("damper.c1a", k.c0a + k.c1a > 0.0, || {
                format!(
                    "{} with damper.c0a = {}: c0a + c1a must be positive (the inner motion's dashpot)",
                    Value(k.c1a),
                    Value(k.c0a)
                )
            });
            (k.gamma, k.beta, k.a, k.n, k.eta)
        }
        HystereticSpec::BoucWen(k) => {
            shared(c, [k.c0a, k.c0b, k.k0, k.x0, k.alpha_a, k.alpha_b]);
            (k.gamma, k.beta, k.a, k.n, k.eta)
        }
    };
    c.range("damper.gamma", gamma, non_negative(1e12));
    c.range("damper.beta", beta, non_negative(1e12));
    c.range("damper.a", a, non_negative(1e6));
    c.range("damper.n", n, between(0.5, 4.0));
    c.range("damper.eta", eta, between(1e-3, 1e6));
    c.range("damper.voltage_min", voltage.voltage_min, non_negative(1e3));
    if c.range("damper.voltage_max", voltage.voltage_max, non_negative(1e3)) {
        c.relate(
            "damper.voltage_max",
            &["damper.voltage_min"],
            voltage.voltage_max >= voltage.voltage_min,
            || {
                format!(
                    "{} must be at least damper.voltage_min = {}",
                    Value(voltage.voltage_max),
                    Value(voltage.voltage_min)
                )
            },
        );
    }
    c.range(
        "damper.full_yield_stress",
        voltage.full_yield_stress,
        positive(1e6),
    );
    if let Some(a) = &s.actuator
        && a.time_constant > 0.0
    {
        c.relate("actuator.time_constant", &["damper.eta"], false, || {
            format!(
                "{} with a [damper]: its coil's lag is the model's eta filter, so the \
                 actuator's must be 0",
                Value(a.time_constant)
            )
        });
    }
}
