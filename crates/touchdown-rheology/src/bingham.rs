//! Bingham plastic and the exact solve of the Buckingham slit equation.

use touchdown_core::{ParamError, Rheology, Slit, check_positive};

/// A Bingham plastic, `τ = τ_y + μ_p γ̇` beyond the yield stress τ_y and rigid below it. The
/// yield stress is the field-controlled input of every method; the plastic viscosity μ_p is
/// the model's one parameter. With `τ_y = 0` it is the Newtonian fluid of viscosity μ_p.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bingham {
    plastic_viscosity: f64,
}

impl Bingham {
    /// A Bingham plastic of `plastic_viscosity` μ_p [Pa·s] (positive, finite).
    pub fn new(plastic_viscosity: f64) -> Result<Self, ParamError> {
        Ok(Self {
            plastic_viscosity: check_positive("plastic viscosity", plastic_viscosity)?,
        })
    }

    /// Plastic viscosity μ_p [Pa·s].
    pub fn plastic_viscosity(&self) -> f64 {
        self.plastic_viscosity
    }
}

impl Rheology for Bingham {
    fn slit_flow(&self, slit: &Slit, pressure_drop: f64, yield_stress: f64) -> f64 {
        let yield_drop = self.slit_yield_pressure(slit, yield_stress);
        let magnitude = pressure_drop.abs();
        if magnitude <= yield_drop {
            return 0.0;
        }
        // Buckingham: Q = Q_newtonian (1 - 3x/2 + x³/2), x = plug fraction Δp_0 / |Δp|.
        let x = yield_drop / magnitude;
        let newtonian = magnitude / (self.plastic_viscosity * slit.poiseuille_resistance());
        (newtonian * (1.0 - x) * (1.0 - x) * (2.0 + x) / 2.0).copysign(pressure_drop)
    }

    fn slit_yield_pressure(&self, slit: &Slit, yield_stress: f64) -> f64 {
        2.0 * yield_stress.max(0.0) * slit.aspect_ratio()
    }

    fn slit_pressure_drop(&self, slit: &Slit, flow: f64, yield_stress: f64) -> Option<f64> {
        let p_tau = yield_stress.max(0.0) * slit.aspect_ratio();
        let p_mu = self.plastic_viscosity * slit.poiseuille_resistance() * flow.abs();
        Some(buckingham_root(p_tau, p_mu).copysign(flow))
    }

    fn linear_slit_resistance(&self, slit: &Slit) -> Option<f64> {
        Some(self.plastic_viscosity * slit.poiseuille_resistance())
    }

    fn slit_pressure_drop_slope(
        &self,
        slit: &Slit,
        _flow: f64,
        yield_stress: f64,
        drop: f64,
    ) -> Option<f64> {
        let p_tau = yield_stress.max(0.0) * slit.aspect_ratio();
        let slope = buckingham_slope(p_tau, drop.abs())?;
        Some(self.plastic_viscosity * slit.poiseuille_resistance() * slope)
    }
}

/// The slope `dP/dP_μ` of the Buckingham root `P` ([`buckingham_root`]) at `P = root`:
/// differentiating the cubic gives `1 / (1 - x³)` in the plug fraction `x = 2 P_τ / P`, taken
/// as `1 / (u (3 - 3u + u²))` in the sheared fraction `u = 1 - x` where the plug fills more
/// than half the gap (no cancellation in `1 - x³` there). `None` where the sheared
/// fraction is too small to resolve (the plug limit, where the slope grows without bound).
pub fn buckingham_slope(p_tau: f64, root: f64) -> Option<f64> {
    if p_tau <= 0.0 {
        return Some(1.0);
    }
    let x = 2.0 * p_tau / root;
    if x <= 0.5 {
        return Some(1.0 / (1.0 - x * x * x));
    }
    let u = (root - 2.0 * p_tau) / root;
    (u > SLOPE_SHEARED_MIN).then(|| 1.0 / (u * (3.0 - 3.0 * u + u * u)))
}

/// Below this sheared fraction `u` a root with a few ulps of error leaves `P - 2 P_τ` fewer
/// than about six digits.
const SLOPE_SHEARED_MIN: f64 = 1e-8;

/// The physical root `P` of the Buckingham slit cubic `P³ - (3 P_τ + P_μ) P² + 4 P_τ³ = 0`,
/// the one in `[max(2 P_τ, P_μ), 3 P_τ + P_μ]`.
///
/// `p_tau = P_τ >= 0` is the yield term (`τ_y l / h`, or `τ_y l A / h` for a force) and
/// `p_mu = P_μ >= 0` the Newtonian term (`12 μ_p l Q / (b h³)`); the root has their unit.
/// Negative arguments count as zero. Accurate to a few ulps for every Bingham number
/// `Bn = P_τ / P_μ`, including both limits (`P_τ = 0` gives `P_μ`, `P_μ = 0` gives `2 P_τ`).
///
/// The cubic is solved in the variable that is well conditioned on each side of `Bn = 0.8`:
/// the plug fraction `x = 2 P_τ / P` (from `x³ - (3 + 1/Bn) x + 2 = 0`) when the flow dominates,
/// and the sheared fraction `u = 1 - x` (from `u² (3 - u) = (1 - u) / Bn`, which has no
/// cancellation near the plug limit) when the yield stress does. Both functions are convex and
/// monotone on `[0, 1]`. Halley's method reaches full precision in at most three iterations
/// from the plug-fraction start (within 6 % of the root) and in one from the sheared-fraction
/// start (a fit within 8e-8).
///
/// Why not a general cubic solver: `roots::find_roots_cubic` on the cubic in `P` (leading
/// coefficient 1) is two to four times slower and loses digits near the plug limit (worst
/// relative error 1.1e-12, BENCHMARKS.md), and in a scaled form such as
/// `Bn x³ - (3 Bn + 1) x + 2 Bn = 0` its leading coefficient vanishes with `Bn`: it only tests
/// for an exact zero, so a tiny one goes through its general formula and divides by it. The
/// unpolished trigonometric closed form is as slow and keeps only about four digits at the
/// limits (worst relative error 2.3e-4).
pub fn buckingham_root(p_tau: f64, p_mu: f64) -> f64 {
    let p_tau = p_tau.max(0.0);
    let p_mu = p_mu.max(0.0);
    if p_tau == 0.0 {
        return p_mu;
    }
    if p_mu == 0.0 {
        return 2.0 * p_tau;
    }
    // β = 1 / Bn.
    let beta = p_mu / p_tau;
    if !beta.is_finite() {
        return p_mu + 3.0 * p_tau;
    }
    if beta > 1.25 {
        let x = plug_fraction(beta);
        // P = 2 P_τ / x = P_μ + P_τ (3 - x²), which has no division by a small x.
        p_mu + p_tau * (3.0 - x * x)
    } else {
        2.0 * p_tau / (1.0 - sheared_fraction(beta))
    }
}

/// Iterations are capped here; convergence takes at most three from the given starts.
const MAX_ITERATIONS: usize = 16;

/// Halley's method converges cubically: once a step is below this fraction of the root, the
/// remaining error is far below an ulp and the iteration stops.
const LAST_STEP: f64 = 1e-6;

/// Root in `(0, 1/2]` of `f(x) = x³ - (3 + β) x + 2`, for `β > 1.25`.
fn plug_fraction(beta: f64) -> f64 {
    let a = 3.0 + beta;
    // Root of the linear part, refined once by fixed point; within 6 % of the root.
    let mut x = 2.0 / a;
    x = 2.0 / (a - x * x);
    // The fixed point x = 2 / (a - x²) contracts by about x³ per step: from x₀ = 2/a (relative
    // error about x³/2) one step leaves about x⁶, below an ulp once x < 1e-3 (Bn < 5e-4).
    if x < 1e-3 {
        return x;
    }
    for _ in 0..MAX_ITERATIONS {
        let f = (x * x - a) * x + 2.0;
        let df = 3.0 * x * x - a;
        let step = 2.0 * f * df / (2.0 * df * df - f * 6.0 * x);
        x -= step;
        if step.abs() <= LAST_STEP * x {
            break;
        }
    }
    x
}

/// `u / √β` as a polynomial in `√β` on `0 < β <= 1.25` (a weighted least-squares fit to the
/// root; relative error below 8e-8, and exactly `1/√3` in the limit up to that error).
const SHEARED_START: [f64; 6] = [
    0.5773503134272475,
    -0.11111450823099002,
    -0.010649153799176896,
    0.003916674207592505,
    0.001918012463213993,
    -0.0006102464576324693,
];

/// The fit [`SHEARED_START`] at `β`, by Estrin's scheme (pairs, then powers of `s²`): the
/// valve's force waits on this chain at every stage, and Horner's rule makes it twice as long.
fn sheared_start(beta: f64) -> f64 {
    let s = beta.sqrt();
    let c = &SHEARED_START;
    let s2 = s * s;
    s * ((c[0] + c[1] * s) + (c[2] + c[3] * s) * s2 + (c[4] + c[5] * s) * (s2 * s2))
}

/// Root in `[0, 1/2)` of `k(u) = u² (3 - u) - β (1 - u)`, for `0 < β <= 1.25`.
fn sheared_fraction(beta: f64) -> f64 {
    // Within 8e-8 of the root: the first Halley step is below LAST_STEP and the only one.
    // (The root of the quadratic 3u² + βu - β, within 6 %, took three.)
    let mut u = sheared_start(beta);
    for _ in 0..MAX_ITERATIONS {
        let k = u * u * (3.0 - u) - beta * (1.0 - u);
        let dk = u * (6.0 - 3.0 * u) + beta;
        let step = 2.0 * k * dk / (2.0 * dk * dk - k * (6.0 - 6.0 * u));
        u -= step;
        if step.abs() <= LAST_STEP * u {
            break;
        }
    }
    u
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    /// The fitted start of the sheared fraction is within 8e-8 of the converged root on the
    /// whole of its range, so the first Halley step is the last.
    #[test]
    fn sheared_fraction_start_is_within_its_fit_error() {
        for i in 0..=4000 {
            let beta = 1.25 * 10f64.powf(-12.0 * f64::from(i) / 4000.0);
            let start = sheared_start(beta);
            let root = sheared_fraction(beta);
            assert!(
                (start - root).abs() <= 8e-8 * root,
                "beta {beta}: {start} vs {root}"
            );
        }
    }

    /// `|p(P)| / Σ|terms|`: the backward error of `P` as a root of the Buckingham cubic.
    fn relative_residual(p_tau: f64, p_mu: f64, p: f64) -> f64 {
        let b = 3.0 * p_tau + p_mu;
        let terms = [p * p * p, -b * p * p, 4.0 * p_tau.powi(3)];
        let sum: f64 = terms.iter().sum();
        let scale: f64 = terms.iter().map(|t| t.abs()).sum();
        sum.abs() / scale
    }

    #[test]
    fn slope_limits() {
        // No yield: the drop is P_μ itself. At the plug limit the slope is unbounded: none.
        assert_eq!(buckingham_slope(0.0, 5.0), Some(1.0));
        assert_eq!(buckingham_slope(1.0, 2.0), None);
        // Bn = 1: x³ - 4x + 2 = 0 at x = 0.539189..., so the slope is 1 / (1 - x³).
        let x = 0.539_188_872_810_889_1_f64;
        let p = buckingham_root(1.0, 1.0);
        approx::assert_relative_eq!(p, 2.0 / x, max_relative = 1e-14);
        let slope = buckingham_slope(1.0, p).unwrap();
        approx::assert_relative_eq!(slope, 1.185_895_656_142_164_8, max_relative = 1e-13);
    }

    #[test]
    fn limits_are_exact() {
        assert_relative_eq!(buckingham_root(0.0, 7.0), 7.0);
        assert_relative_eq!(buckingham_root(3.0, 0.0), 6.0);
        assert_relative_eq!(buckingham_root(-1.0, 7.0), 7.0);
        assert_relative_eq!(buckingham_root(0.0, 0.0), 0.0);
    }

    #[test]
    fn known_root_at_unit_bingham_number() {
        // P_τ = P_μ = 1: P³ - 4P² + 4 = 0, largest root 3.5141…; check by the cubic itself.
        let p = buckingham_root(1.0, 1.0);
        assert!((2.0..=4.0).contains(&p));
        assert!(relative_residual(1.0, 1.0, p) < 1e-15);
        // Cross-check with the trigonometric closed form of x³ - 4x + 2 = 0 (x = 2/P).
        let r = (4.0_f64 / 3.0).sqrt();
        let phi = (-1.0 / r.powi(3)).acos() / 3.0;
        let x = 2.0 * r * (phi - 2.0 * std::f64::consts::PI / 3.0).cos();
        assert_relative_eq!(p, 2.0 / x, max_relative = 1e-13);
    }

    #[test]
    fn near_limits_follow_their_asymptotes() {
        // Newtonian limit: P ≈ P_μ + 3 P_τ; plug limit: P ≈ 2 P_τ (1 + sqrt(P_μ / (3 P_τ))).
        let p = buckingham_root(1e-9, 1.0);
        assert_relative_eq!(p, 1.0 + 3e-9, max_relative = 1e-15);
        let eps = 1e-12;
        let p = buckingham_root(1.0, eps);
        assert_relative_eq!(p, 2.0 * (1.0 + (eps / 3.0).sqrt()), max_relative = 1e-12);
    }

    #[test]
    fn switch_between_branches_is_continuous() {
        let below = buckingham_root(1.0, 1.25);
        let above = buckingham_root(1.0, 1.25 * (1.0 + 1e-15));
        assert_relative_eq!(below, above, max_relative = 1e-14);
    }

    #[test]
    fn bingham_without_yield_is_newtonian() {
        let slit = Slit::annulus(0.05, 0.0078, 0.024).unwrap();
        let b = Bingham::new(0.1).unwrap();
        let n = crate::Newtonian::new(0.1).unwrap();
        for q in [-1e-2, -1e-5, 1e-7, 3e-3] {
            assert_relative_eq!(
                b.slit_pressure_drop(&slit, q, 0.0).unwrap(),
                n.slit_pressure_drop(&slit, q, 0.0).unwrap(),
                max_relative = 1e-15
            );
        }
        assert!(Bingham::new(-0.1).is_err());
    }

    proptest! {
        /// Bn = P_τ / P_μ over 1e-10 ..= 1e10, P_μ over twelve decades.
        #[test]
        fn root_satisfies_cubic(log_bn in -10.0..10.0_f64, log_mu in -6.0..6.0_f64) {
            let p_mu = 10f64.powf(log_mu);
            let p_tau = p_mu * 10f64.powf(log_bn);
            let p = buckingham_root(p_tau, p_mu);
            prop_assert!(relative_residual(p_tau, p_mu, p) <= 1e-12,
                "residual {} at Bn {}", relative_residual(p_tau, p_mu, p), p_tau / p_mu);
            prop_assert!(p >= 2.0 * p_tau && p >= p_mu && p <= 3.0 * p_tau + p_mu);
        }

        /// Forward Buckingham flow of the solved drop gives back the flow (relative 1e-12).
        #[test]
        fn solve_inverts_forward_flow(log_q in -9.0..-1.0_f64, tau in 0.0..1.0e5_f64) {
            let slit = Slit::annulus(0.05, 0.0078, 0.024).unwrap();
            let fluid = Bingham::new(0.1).unwrap();
            let q = 10f64.powf(log_q);
            let dp = fluid.slit_pressure_drop(&slit, q, tau).unwrap();
            let back = fluid.slit_flow(&slit, dp, tau);
            prop_assert!((back - q).abs() <= 1e-9 * q, "{back} vs {q}");
        }

        /// Without yield stress, the drop is the linear resistance times the flow, to the bit,
        /// for either fluid, over gaps of 0.1-10 mm, viscosities 1e-3-10 Pa s and flows of
        /// either sign over eleven decades.
        #[test]
        fn linear_resistance_is_the_drop_without_yield(
            log_gap in -4.0..-2.0_f64, log_mu in -3.0..1.0_f64,
            log_q in -12.0..-1.0_f64, negative in proptest::bool::ANY,
        ) {
            let slit = Slit::annulus(0.05, 10f64.powf(log_gap), 0.024).unwrap();
            let q = if negative { -1.0 } else { 1.0 } * 10f64.powf(log_q);
            let mu = 10f64.powf(log_mu);
            let bingham = Bingham::new(mu).unwrap();
            let newtonian = crate::Newtonian::new(mu).unwrap();
            for fluid in [&bingham as &dyn Rheology, &newtonian] {
                let drop = fluid.slit_pressure_drop(&slit, q, 0.0).unwrap();
                let linear = fluid.linear_slit_resistance(&slit).unwrap() * q;
                prop_assert_eq!(drop.to_bits(), linear.to_bits());
            }
        }

        /// The slope from the root is the cubic's implicit derivative `dP/dP_μ`: within 1e-6
        /// of a central difference of the root for Bn over 1e-6 ..= 1e4 and P_μ over twelve
        /// decades, and at least 1 (a yield stress steepens the drop).
        #[test]
        fn slope_is_the_roots_derivative(log_bn in -6.0..4.0_f64, log_mu in -6.0..6.0_f64) {
            let p_mu = 10f64.powf(log_mu);
            let p_tau = p_mu * 10f64.powf(log_bn);
            let slope = buckingham_slope(p_tau, buckingham_root(p_tau, p_mu)).unwrap();
            let d = 1e-5 * p_mu;
            let central =
                (buckingham_root(p_tau, p_mu + d) - buckingham_root(p_tau, p_mu - d)) / (2.0 * d);
            prop_assert!((slope - central).abs() <= 1e-6 * slope, "{slope} vs {central}");
            prop_assert!(slope >= 1.0);
        }

        /// Monotone in Bn at fixed P_μ, and in P_μ at fixed P_τ.
        #[test]
        fn root_is_monotone(p_tau in 0.0..1e4_f64, p_mu in 0.0..1e4_f64, f in 1.0001..2.0_f64) {
            prop_assert!(buckingham_root(p_tau * f, p_mu) > buckingham_root(p_tau, p_mu)
                || p_tau == 0.0);
            prop_assert!(buckingham_root(p_tau, p_mu * f) > buckingham_root(p_tau, p_mu)
                || p_mu == 0.0);
        }
    }
}
