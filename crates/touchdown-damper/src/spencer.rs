//! Spencer's modified Bouc-Wen model of an MR damper and the paper's identified values.

use touchdown_core::{ParamError, check_non_negative, check_positive};

use super::{Hysteretic, States, U, Y, Z, bound};

/// The parameters of Spencer's model, in SI; `_a` the value at 0 V, `_b` its rise per volt of
/// the filtered voltage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpencerParams {
    /// c0 at 0 V [N s/m] and per volt [N s/(m V)]: the viscous damping at high velocity.
    pub c0a: f64,
    /// See `c0a`.
    pub c0b: f64,
    /// k0 [N/m]: the stiffness at high velocity.
    pub k0: f64,
    /// c1 at 0 V [N s/m] and per volt [N s/(m V)]: the roll-off at low velocity.
    pub c1a: f64,
    /// See `c1a`.
    pub c1b: f64,
    /// k1 [N/m]: the accumulator's stiffness.
    pub k1: f64,
    /// x0 [m]: the accumulator's initial displacement (with `k1`, the force offset).
    pub x0: f64,
    /// α at 0 V [N/m] and per volt [N/(m V)]: the hysteresis's weight.
    pub alpha_a: f64,
    /// See `alpha_a`.
    pub alpha_b: f64,
    /// γ [1/m^n].
    pub gamma: f64,
    /// β [1/m^n].
    pub beta: f64,
    /// A [-].
    pub a: f64,
    /// n [-].
    pub n: f64,
    /// η [1/s]: the coil's first-order filter.
    pub eta: f64,
}

/// The 1997 paper's values for its prototype damper (Spencer, Dyke, Sain and Carlson, J. Eng.
/// Mech. 123(3) 230-238, 1997, Table 1), from N, cm, s: c0a 21.0 N s/cm, c0b 3.50 N s/(cm V),
/// k0 46.9 N/cm, c1a 283 N s/cm, c1b 2.95 N s/(cm V), k1 5.00 N/cm, x0 14.3 cm, αa 140 N/cm,
/// αb 695 N/(cm V), γ = β = 363 cm⁻², A 301, n 2, η 190 s⁻¹.
pub const SPENCER_1997: SpencerParams = SpencerParams {
    c0a: 21.0e2,
    c0b: 3.50e2,
    k0: 46.9e2,
    c1a: 283.0e2,
    c1b: 2.95e2,
    k1: 5.00e2,
    x0: 14.3e-2,
    alpha_a: 140.0e2,
    alpha_b: 695.0e2,
    gamma: 363.0e4,
    beta: 363.0e4,
    a: 301.0,
    n: 2.0,
    eta: 190.0,
};

/// Spencer's model, its parameters checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spencer {
    p: SpencerParams,
}

impl Spencer {
    /// The model of `p`: every damping, stiffness and rate non-negative, `c0a + c1a`, `n` and
    /// `η` positive.
    pub fn new(p: SpencerParams) -> Result<Self, ParamError> {
        for (name, v) in [
            ("c0a", p.c0a),
            ("c0b", p.c0b),
            ("k0", p.k0),
            ("c1a", p.c1a),
            ("c1b", p.c1b),
            ("k1", p.k1),
            ("alpha_a", p.alpha_a),
            ("alpha_b", p.alpha_b),
            ("gamma", p.gamma),
            ("beta", p.beta),
            ("a", p.a),
        ] {
            check_non_negative(name, v)?;
        }
        check_positive("c0a + c1a", p.c0a + p.c1a)?;
        check_positive("n", p.n)?;
        check_positive("eta", p.eta)?;
        touchdown_core::check_finite("x0", p.x0)?;
        Ok(Self { p })
    }

    /// The parameters.
    pub fn params(&self) -> &SpencerParams {
        &self.p
    }

    /// `ẏ` at the states `s`, displacement `x` and velocity `xd`.
    #[inline]
    fn inner_rate(&self, s: &States, x: f64, xd: f64) -> f64 {
        let p = &self.p;
        let u = s[U];
        let (alpha, c0, c1) = (
            p.alpha_a + p.alpha_b * u,
            p.c0a + p.c0b * u,
            p.c1a + p.c1b * u,
        );
        (alpha * s[Z] + c0 * xd + p.k0 * (x - s[Y])) / (c0 + c1)
    }
}

impl Hysteretic for Spencer {
    fn drive(&self, s: &States, x: f64, xd: f64) -> (f64, f64) {
        let yd = self.inner_rate(s, x, xd);
        (xd - yd, yd)
    }

    fn filter_rate(&self, u: f64, v: f64) -> f64 {
        -self.p.eta * (u - v)
    }

    fn force(&self, s: &States, x: f64, xd: f64) -> f64 {
        let p = &self.p;
        let c1 = p.c1a + p.c1b * s[U];
        c1 * self.inner_rate(s, x, xd) + p.k1 * (x - p.x0)
    }

    fn force_driven(&self, s: &States, x: f64, _xd: f64, yd: f64) -> f64 {
        let p = &self.p;
        let c1 = p.c1a + p.c1b * s[U];
        c1 * yd + p.k1 * (x - p.x0)
    }

    /// `Ḟ = c1b u̇ ẏ + c1 ÿ + k1 ẋ`, with `ÿ = (Ṅ - ẏ (c0b + c1b) u̇) / (c0 + c1)` and
    /// `Ṅ = αb u̇ z + α ż + c0b u̇ ẋ + c0 ẍ + k0 (ẋ - ẏ)` the rate of `ẏ`'s numerator.
    fn force_rate(&self, s: &States, sd: &States, x: f64, xd: f64, xdd: f64) -> Option<f64> {
        let p = &self.p;
        let (u, ud) = (s[U], sd[U]);
        let (alpha, c0, c1) = (
            p.alpha_a + p.alpha_b * u,
            p.c0a + p.c0b * u,
            p.c1a + p.c1b * u,
        );
        let c = c0 + c1;
        let yd = (alpha * s[Z] + c0 * xd + p.k0 * (x - s[Y])) / c;
        let numerator_rate =
            p.alpha_b * ud * s[Z] + alpha * sd[Z] + p.c0b * ud * xd + c0 * xdd + p.k0 * (xd - yd);
        let ydd = (numerator_rate - yd * (p.c0b + p.c1b) * ud) / c;
        Some(p.c1b * ud * yd + c1 * ydd + p.k1 * xd)
    }

    fn z_bound(&self) -> f64 {
        bound(self.p.a, self.p.beta, self.p.gamma, self.p.n)
    }

    fn stiffness(&self, xd: f64) -> f64 {
        let p = &self.p;
        let zmax = self.z_bound().min(1.0);
        let hysteresis = (p.gamma + p.beta) * p.n * xd.abs() * crate::power(zmax, p.n - 1.0);
        let c = p.c0a + p.c1a;
        hysteresis + p.eta + (p.k0 + (p.alpha_a + 5.0 * p.alpha_b)) / c
    }

    fn hysteresis(&self) -> [f64; 4] {
        let p = &self.p;
        [p.gamma, p.beta, p.a, p.n]
    }
}
