//! The plain Bouc-Wen damper: a viscous dashpot, a spring and a hysteretic element in parallel.

use touchdown_core::{ParamError, check_non_negative, check_positive};

use super::{Hysteretic, States, U, Z, bound};

/// `F = c0 ẋ + k0 (x - x0) + α z`, with `c0` and `α` linear in the filtered voltage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoucWen {
    /// c0 at 0 V [N s/m] and per volt [N s/(m V)].
    pub c0a: f64,
    /// See `c0a`.
    pub c0b: f64,
    /// k0 [N/m].
    pub k0: f64,
    /// x0 [m].
    pub x0: f64,
    /// α at 0 V [N/m] and per volt [N/(m V)].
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
    /// η [1/s].
    pub eta: f64,
}

impl BoucWen {
    /// Check every parameter: dampings, stiffness, weights and rates non-negative, `n` and
    /// `η` positive.
    pub fn checked(self) -> Result<Self, ParamError> {
        for (name, v) in [
            ("c0a", self.c0a),
            ("c0b", self.c0b),
            ("k0", self.k0),
            ("alpha_a", self.alpha_a),
            ("alpha_b", self.alpha_b),
            ("gamma", self.gamma),
            ("beta", self.beta),
            ("a", self.a),
        ] {
            check_non_negative(name, v)?;
        }
        check_positive("n", self.n)?;
        check_positive("eta", self.eta)?;
        touchdown_core::check_finite("x0", self.x0)?;
        Ok(self)
    }
}

impl Hysteretic for BoucWen {
    fn drive(&self, _s: &States, _x: f64, xd: f64) -> (f64, f64) {
        (xd, 0.0)
    }

    fn filter_rate(&self, u: f64, v: f64) -> f64 {
        -self.eta * (u - v)
    }

    fn force(&self, s: &States, x: f64, xd: f64) -> f64 {
        let u = s[U];
        (self.c0a + self.c0b * u) * xd
            + self.k0 * (x - self.x0)
            + (self.alpha_a + self.alpha_b * u) * s[Z]
    }

    /// `Ḟ = c0b u̇ ẋ + c0 ẍ + k0 ẋ + αb u̇ z + α ż`.
    fn force_rate(&self, s: &States, sd: &States, _x: f64, xd: f64, xdd: f64) -> Option<f64> {
        let (u, ud) = (s[U], sd[U]);
        let c0 = self.c0a + self.c0b * u;
        let alpha = self.alpha_a + self.alpha_b * u;
        Some(
            self.c0b * ud * xd + c0 * xdd + self.k0 * xd + self.alpha_b * ud * s[Z] + alpha * sd[Z],
        )
    }

    fn z_bound(&self) -> f64 {
        bound(self.a, self.beta, self.gamma, self.n)
    }

    fn stiffness(&self, xd: f64) -> f64 {
        let zmax = self.z_bound().min(1.0);
        (self.gamma + self.beta) * self.n * xd.abs() * crate::power(zmax, self.n - 1.0) + self.eta
    }

    fn hysteresis(&self) -> [f64; 4] {
        [self.gamma, self.beta, self.a, self.n]
    }
}
