//! The actuator: saturation from the field curve, first-order field lag, sampling with
//! zero-order hold, fail-safe cut-off.

use touchdown_core::{
    Control, FieldResponse, Hold, Measurement, ParamError, check_non_negative, check_positive,
    elementary,
};

/// The coil and fluid between a law's command and the valve.
#[derive(Debug, Clone, PartialEq)]
pub struct Actuator<F> {
    curve: F,
    max_yield_stress: f64,
    time_constant: f64,
    period: Option<f64>,
    fail: Vec<f64>,
}

impl<F: FieldResponse> Actuator<F> {
    /// An actuator on the fluid's field `curve`, saturating at `max_field` [A/m] (so
    /// `τ_max = τ_y(max_field)`), with field lag `time_constant` [s] (0: none; a lag needs a
    /// sampled controller), a controller `sample_rate` [Hz] (`None`: continuous) and an optional
    /// `fail_time` [s] from which the field is zero.
    pub fn new(
        curve: F,
        max_field: f64,
        time_constant: f64,
        sample_rate: Option<f64>,
        fail_time: Option<f64>,
    ) -> Result<Self, ParamError> {
        let max_field = check_positive("maximum field", max_field)?;
        let time_constant = check_non_negative("time constant", time_constant)?;
        let period = match sample_rate {
            Some(rate) => Some(1.0 / check_positive("sample rate", rate)?),
            None => None,
        };
        if time_constant > 0.0 && period.is_none() {
            return Err(ParamError::AboveLimit {
                name: "time constant",
                value: time_constant,
                limit: 0.0,
                reason: "a field lag needs a sampled controller: give a sample rate",
            });
        }
        let fail = match fail_time {
            Some(t) => vec![check_non_negative("fail time", t)?],
            None => Vec::new(),
        };
        let max_yield_stress = curve.yield_stress(max_field);
        if !(max_yield_stress > 0.0 && curve.field(max_yield_stress).is_some()) {
            return Err(ParamError::AboveLimit {
                name: "maximum field",
                value: max_field,
                limit: max_field,
                reason: "the field curve must be below saturation there",
            });
        }
        Ok(Self {
            curve,
            max_yield_stress,
            time_constant,
            period,
            fail,
        })
    }

    /// The saturated yield stress τ_max [Pa].
    pub fn max_yield_stress(&self) -> f64 {
        self.max_yield_stress
    }

    fn failed(&self, time: f64) -> bool {
        self.fail.first().is_some_and(|&t| time >= t)
    }

    fn field(&self, yield_stress: f64) -> f64 {
        self.curve
            .field(yield_stress.clamp(0.0, self.max_yield_stress))
            .unwrap_or(0.0)
    }
}

/// A law behind an actuator.
#[derive(Debug, Clone, PartialEq)]
pub struct Actuated<L, F> {
    law: L,
    actuator: Actuator<F>,
}

impl<L: Control, F: FieldResponse> Actuated<L, F> {
    /// `law` driven through `actuator`.
    pub fn new(law: L, actuator: Actuator<F>) -> Self {
        Self { law, actuator }
    }

    /// The actuator.
    pub fn actuator(&self) -> &Actuator<F> {
        &self.actuator
    }
}

impl<L: Control, F: FieldResponse> Control for Actuated<L, F> {
    fn yield_stress(&self, m: &Measurement) -> f64 {
        if self.actuator.failed(m.time) {
            return 0.0;
        }
        let tau = self.law.yield_stress(m);
        if tau.is_finite() {
            tau.clamp(0.0, self.actuator.max_yield_stress)
        } else {
            0.0
        }
    }

    fn decided_within(&self, m: &Measurement, resolution: &Measurement) -> bool {
        // A failed coil commands nothing, whatever the law would.
        !self.actuator.failed(m.time) && self.law.decided_within(m, resolution)
    }

    fn sample_period(&self) -> Option<f64> {
        self.actuator.period
    }

    fn constant(&self) -> Option<f64> {
        // Unsampled and without a failure, a constant law's command is applied as it is.
        if self.actuator.period.is_some() || !self.actuator.fail.is_empty() {
            return None;
        }
        let tau = self.law.constant()?;
        Some(if tau.is_finite() {
            tau.clamp(0.0, self.actuator.max_yield_stress)
        } else {
            0.0
        })
    }

    fn applied(&self, hold: &Hold, time: f64) -> f64 {
        let a = &self.actuator;
        if a.failed(time) {
            return 0.0;
        }
        let command = hold.command.clamp(0.0, a.max_yield_stress);
        if a.time_constant == 0.0 {
            return command;
        }
        // T dH/dt = H_cmd - H from H(t_k) = H_k: exponential approach in the field domain.
        let (h_k, h_cmd) = (a.field(hold.initial), a.field(command));
        let decay = elementary::exp(-(time - hold.time).max(0.0) / a.time_constant);
        a.curve
            .yield_stress(h_cmd + (h_k - h_cmd) * decay)
            .clamp(0.0, a.max_yield_stress)
    }

    fn breakpoints(&self) -> &[f64] {
        &self.actuator.fail
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Constant;
    use proptest::prelude::*;

    /// The MRF-132DG fit, written out (the rheology crate has the real one).
    #[derive(Debug, Clone)]
    struct Mrf;
    impl FieldResponse for Mrf {
        fn yield_stress(&self, h: f64) -> f64 {
            47_861.65 * (6.33e-6 * h.abs()).tanh()
        }
        fn field(&self, tau: f64) -> Option<f64> {
            let r = tau.max(0.0) / 47_861.65;
            (r < 1.0).then(|| r.atanh() / 6.33e-6)
        }
    }

    #[test]
    fn saturation_comes_from_the_field_curve() {
        let a = Actuator::new(Mrf, 250.0e3, 0.0, None, None).unwrap();
        assert!((a.max_yield_stress() - 43_984.45).abs() < 0.1);
        let law = Actuated::new(Constant::new(60.0e3).unwrap(), a);
        assert!((law.yield_stress(&Measurement::default()) - 43_984.45).abs() < 0.1);
        assert!(Actuator::new(Mrf, -1.0, 0.0, None, None).is_err());
        assert!(
            Actuator::new(Mrf, 250.0e3, 5e-3, None, None).is_err(),
            "a lag needs sampling"
        );
        assert!(Actuator::new(Mrf, 250.0e3, 0.0, Some(0.0), None).is_err());
    }

    #[test]
    fn a_constant_law_through_an_unsampled_sound_actuator_is_constant() {
        let actuated = |rate, fail| {
            Actuated::new(
                Constant::new(60.0e3).unwrap(),
                Actuator::new(Mrf, 250.0e3, 0.0, rate, fail).unwrap(),
            )
        };
        // Saturated at the curve's maximum, as every measurement gives it.
        let law = actuated(None, None);
        let each = law.yield_stress(&Measurement::default());
        assert_eq!(law.constant().map(f64::to_bits), Some(each.to_bits()));
        // Sampled, or failing at an instant: a function of time.
        assert_eq!(actuated(Some(500.0), None).constant(), None);
        assert_eq!(actuated(None, Some(0.1)).constant(), None);
    }

    #[test]
    fn lag_follows_the_exponential_in_the_field() {
        let t_c = 4.0e-3;
        let law = Actuated::new(
            Constant::new(30.0e3).unwrap(),
            Actuator::new(Mrf, 250.0e3, t_c, Some(500.0), None).unwrap(),
        );
        let hold = Hold {
            time: 0.01,
            command: 30.0e3,
            initial: 5.0e3,
        };
        let (h0, hc) = (Mrf.field(5.0e3).unwrap(), Mrf.field(30.0e3).unwrap());
        for dt in [0.0, 1e-3, 4e-3, 1e-2] {
            let want = Mrf.yield_stress(hc + (h0 - hc) * (-dt / t_c).exp());
            let got = law.applied(&hold, 0.01 + dt);
            assert!((got - want).abs() <= 1e-9 * want, "{dt}: {got} vs {want}");
        }
        // Field, not yield stress, is first order: after one time constant the field has gone
        // 1 - 1/e of the way.
        let h = Mrf.field(law.applied(&hold, 0.01 + t_c)).unwrap();
        assert!(((h - h0) / (hc - h0) - (1.0 - (-1.0_f64).exp())).abs() < 1e-9);
        assert_eq!(law.sample_period(), Some(2.0e-3));
    }

    #[test]
    fn fail_safe_drops_the_field() {
        let law = Actuated::new(
            Constant::new(30.0e3).unwrap(),
            Actuator::new(Mrf, 250.0e3, 0.0, None, Some(0.1)).unwrap(),
        );
        let before = Measurement {
            time: 0.0999,
            ..Measurement::default()
        };
        let after = Measurement {
            time: 0.1,
            ..Measurement::default()
        };
        assert!(law.yield_stress(&before) > 0.0);
        assert_eq!(law.yield_stress(&after).to_bits(), 0.0_f64.to_bits());
        assert_eq!(
            law.applied(
                &Hold {
                    time: 0.0,
                    command: 3e4,
                    initial: 3e4
                },
                0.2
            )
            .to_bits(),
            0.0_f64.to_bits()
        );
        assert_eq!(law.breakpoints(), &[0.1]);
    }

    proptest! {
        /// The applied yield stress never leaves [0, τ_max], whatever the hold and the time.
        #[test]
        fn applied_stays_in_range(cmd in -1e5..1e5_f64, init in 0.0..4.3e4_f64, dt in 0.0..0.1_f64, tc in 0.0..0.02_f64) {
            let a = Actuator::new(Mrf, 250.0e3, tc, Some(1000.0), None).unwrap();
            let max = a.max_yield_stress();
            let law = Actuated::new(Constant::new(0.0).unwrap(), a);
            let tau = law.applied(&Hold { time: 0.0, command: cmd, initial: init.min(max) }, dt);
            prop_assert!((0.0..=max).contains(&tau));
        }
    }
}
