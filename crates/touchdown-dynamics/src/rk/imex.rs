//! ARK5(4)8L[2]SA, the additive Runge-Kutta pair of C. A. Kennedy and M. H. Carpenter
//! ("Additive Runge-Kutta schemes for convection-diffusion-reaction equations", *Applied
//! Numerical Mathematics* 44 (2003) 139-181), split by component: the state's leading
//! components (the motion, the energy integrals) take the explicit tableau, three stiff ones from
//! index `first` on (a damper's internal states) the L-stable, stiffly accurate ESDIRK with
//! `γ = 1/4`. Both share the weights, the nodes and the 3rd-order embedded weights.
//!
//! Why: a damper's hysteresis relaxes before yield at `α A / (c0 + c1)`, thousands per second
//! for an MR damper of a gear's size, and an explicit step is held to a few over that wherever
//! the relaxation's mode is present, however still the motion (docs/model.md, "Step-size
//! control").
//!
//! Eight stages: the first is the last step's end, seven are evaluated and the end once more
//! (the explicit tableau's last row is not its weights): [`EVALUATIONS`] a step, against
//! Tsitouras's six. Each implicit stage solves for
//! its stiff components alone, by simplified Newton on the stiff rates `g` (a damper's rates,
//! far cheaper than the gear's whole evaluation) with their 3 × 3 Jacobian formed by
//! differences once per step and again where the iteration slows. The dense output is the
//! cubic Hermite interpolant of the step's ends.

use nalgebra::{Matrix3, SVector, Vector3};

use super::{Step, Tolerance, head};

/// Stages; the first is the last step's end.
const STAGES: usize = 8;

/// Right-hand-side evaluations in one step: the stages after the first, and the end (the
/// explicit tableau's last row is not its weights).
pub const EVALUATIONS: usize = STAGES;

/// The nodes.
const C: [f64; STAGES] = [
    0.0,
    41.0 / 100.0,
    2_935_347_310_677.0 / 11_292_855_782_101.0,
    1_426_016_391_358.0 / 7_196_633_302_097.0,
    92.0 / 100.0,
    24.0 / 100.0,
    3.0 / 5.0,
    1.0,
];

/// The explicit tableau, below its diagonal.
const AE: [[f64; STAGES - 1]; STAGES] = [
    [0.0; 7],
    [41.0 / 100.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [
        367_902_744_464.0 / 2_072_280_473_677.0,
        677_623_207_551.0 / 8_224_143_866_563.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        1_268_023_523_408.0 / 10_340_822_734_521.0,
        0.0,
        1_029_933_939_417.0 / 13_636_558_850_479.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        14_463_281_900_351.0 / 6_315_353_703_477.0,
        0.0,
        66_114_435_211_212.0 / 5_879_490_589_093.0,
        -54_053_170_152_839.0 / 4_284_798_021_562.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        14_090_043_504_691.0 / 34_967_701_212_078.0,
        0.0,
        15_191_511_035_443.0 / 11_219_624_916_014.0,
        -18_461_159_152_457.0 / 12_425_892_160_975.0,
        -281_667_163_811.0 / 9_011_619_295_870.0,
        0.0,
        0.0,
    ],
    [
        19_230_459_214_898.0 / 13_134_317_526_959.0,
        0.0,
        21_275_331_358_303.0 / 2_942_455_364_971.0,
        -38_145_345_988_419.0 / 4_862_620_318_723.0,
        -1.0 / 8.0,
        -1.0 / 8.0,
        0.0,
    ],
    [
        -19_977_161_125_411.0 / 11_928_030_595_625.0,
        0.0,
        -40_795_976_796_054.0 / 6_384_907_823_539.0,
        177_454_434_618_887.0 / 12_078_138_498_510.0,
        782_672_205_425.0 / 8_267_701_900_261.0,
        -69_563_011_059_811.0 / 9_646_580_694_205.0,
        7_356_628_210_526.0 / 4_942_186_776_405.0,
    ],
];

/// The implicit tableau's diagonal.
const GAMMA: f64 = 41.0 / 200.0;

/// The implicit tableau, below its diagonal.
const AI: [[f64; STAGES - 1]; STAGES] = [
    [0.0; 7],
    [41.0 / 200.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [
        41.0 / 400.0,
        -567_603_406_766.0 / 11_931_857_230_679.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        683_785_636_431.0 / 9_252_920_307_686.0,
        0.0,
        -110_385_047_103.0 / 1_367_015_193_373.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        3_016_520_224_154.0 / 10_081_342_136_671.0,
        0.0,
        30_586_259_806_659.0 / 12_414_158_314_087.0,
        -22_760_509_404_356.0 / 11_113_319_521_817.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        218_866_479_029.0 / 1_489_978_393_911.0,
        0.0,
        638_256_894_668.0 / 5_436_446_318_841.0,
        -1_179_710_474_555.0 / 5_321_154_724_896.0,
        -60_928_119_172.0 / 8_023_461_067_671.0,
        0.0,
        0.0,
    ],
    [
        1_020_004_230_633.0 / 5_715_676_835_656.0,
        0.0,
        25_762_820_946_817.0 / 25_263_940_353_407.0,
        -2_161_375_909_145.0 / 9_755_907_335_909.0,
        -211_217_309_593.0 / 5_846_859_502_534.0,
        -4_269_925_059_573.0 / 7_827_059_040_749.0,
        0.0,
    ],
    [B[0], B[1], B[2], B[3], B[4], B[5], B[6]],
];

/// The weights (the implicit tableau's last row: stiffly accurate).
const B: [f64; STAGES] = [
    -872_700_587_467.0 / 9_133_579_230_613.0,
    0.0,
    0.0,
    22_348_218_063_261.0 / 9_555_858_737_531.0,
    -1_143_369_518_992.0 / 8_141_816_002_931.0,
    -39_379_526_789_629.0 / 19_018_526_304_540.0,
    32_727_382_324_388.0 / 42_900_044_865_799.0,
    41.0 / 200.0,
];

/// The embedded 4th-order weights.
const B_EMBEDDED: [f64; STAGES] = [
    -975_461_918_565.0 / 9_796_059_967_033.0,
    0.0,
    0.0,
    78_070_527_104_295.0 / 32_432_590_147_079.0,
    -548_382_580_838.0 / 3_424_219_808_633.0,
    -33_438_840_321_285.0 / 15_594_753_105_479.0,
    3_629_800_801_594.0 / 4_656_183_773_603.0,
    4_035_322_873_751.0 / 18_575_991_585_200.0,
];

/// Newton iterations a stage may take before the step is given up as failed.
const NEWTON_ITERATIONS: usize = 12;

/// A stage's Newton iteration has converged when the error it leaves, estimated from its last
/// correction and its contraction, is this fraction of the components' error scale: far below
/// the step's own (Hairer & Wanner, *Solving ODEs II*, §IV.8, take 0.03 to 1e-3).
const NEWTON_TOLERANCE: f64 = 1e-3;

/// A contraction slower than this forms the Jacobian anew at the stage's current point.
const SLOW_CONTRACTION: f64 = 0.3;

/// The stiff components: a damper's three internal states.
const K: usize = 3;

/// Take one step of size `h` from `(t0, y0)` with `f0 = f(t0, y0)`, its error measured by
/// `tol`: `f` the whole right-hand side (told, as for [`super::step_marking_end`], whether it is
/// evaluated at the step's end), `g` the rates of the three stiff components `FIRST..FIRST + 3`
/// alone, which must agree with `f`'s. Both read the first `M` components.
///
/// A stage whose Newton iteration does not converge returns a step of infinite error: the
/// caller rejects it and shrinks the step, as for an error too large. With `estimate`, the step
/// carries the spectral radius of the Newton Jacobian formed last ([`Step::stiffness`]); a
/// caller that does not read it (a held strut keeps this kernel) spares its estimate.
#[allow(clippy::too_many_arguments)]
pub fn step<const N: usize, const M: usize, const FIRST: usize>(
    f: &mut impl FnMut(f64, &SVector<f64, M>, bool) -> SVector<f64, N>,
    g: &mut impl FnMut(f64, &SVector<f64, M>) -> [f64; K],
    t0: f64,
    y0: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    h: f64,
    tol: &Tolerance<N>,
    estimate: bool,
) -> Step<N> {
    const { assert!(M <= N, "the stages read at most the whole state") };
    if FIRST + K > M {
        // Stiff components beyond what the stages read: no step (an instantiation the caller
        // never takes, as for a vector without a damper's states).
        return Step::hermite(t0, h, y0, f0, *y0, *f0, f64::INFINITY);
    }
    let first = FIRST;
    let stiff = first..first + K;
    let scale = |s: &[f64; K]| -> [f64; K] { std::array::from_fn(|q| tol.scale(first + q, s[q])) };
    let mut k = [*f0; STAGES];
    let mut newton: Option<Newton> = None;
    let y0m = head::<N, M>(y0);
    for i in 1..STAGES {
        let t = t0 + C[i] * h;
        let mut x = y0m;
        for (j, kj) in k.iter().enumerate().take(i) {
            if AE[i][j] != 0.0 {
                x += head::<N, M>(kj) * (h * AE[i][j]);
            }
        }
        let base: [f64; K] = std::array::from_fn(|q| {
            let c = first + q;
            y0[c] + h * (0..i).map(|j| AI[i][j] * k[j][c]).sum::<f64>()
        });
        // The last stage's slope of the stiff components predicts this one's.
        let mut s: [f64; K] = std::array::from_fn(|q| base[q] + h * GAMMA * k[i - 1][first + q]);
        let solved = solve_stage(
            g,
            t,
            &mut x,
            &base,
            &mut s,
            h * GAMMA,
            first,
            &scale,
            &mut newton,
        );
        if !solved {
            return Step::hermite(t0, h, y0, f0, *y0, *f0, f64::INFINITY);
        }
        let mut ki = f(t, &x, false);
        for (q, c) in stiff.clone().enumerate() {
            ki[c] = (s[q] - base[q]) / (h * GAMMA);
        }
        k[i] = ki;
    }
    let mut y1 = *y0;
    for (j, kj) in k.iter().enumerate() {
        if B[j] != 0.0 {
            y1 += kj * (h * B[j]);
        }
    }
    let f1 = f(t0 + h, &head(&y1), true);
    let mut err = SVector::<f64, N>::zeros();
    for (j, kj) in k.iter().enumerate() {
        let e = B[j] - B_EMBEDDED[j];
        if e != 0.0 {
            err += kj * (h * e);
        }
    }
    let error = tol.norm(&err, y0, &y1);
    let mut step = Step::hermite(t0, h, y0, f0, y1, f1, error);
    if estimate && let Some(n) = newton {
        step.stiffness = spectral_radius(&n.jacobian, &n.scale);
    }
    step
}

/// Solve a stage's stiff components `s = base + hγ g(t, x(s))` in place, `x` carrying the
/// stage's other components and, on return, `s`. False when the iteration diverges, stalls or
/// meets a singular matrix.
#[allow(clippy::too_many_arguments)]
fn solve_stage<const M: usize>(
    g: &mut impl FnMut(f64, &SVector<f64, M>) -> [f64; K],
    t: f64,
    x: &mut SVector<f64, M>,
    base: &[f64; K],
    s: &mut [f64; K],
    h_gamma: f64,
    first: usize,
    scale: &impl Fn(&[f64; K]) -> [f64; K],
    newton: &mut Option<Newton>,
) -> bool {
    let mut refreshed = false;
    let mut last: Option<f64> = None;
    for _ in 0..NEWTON_ITERATIONS {
        for q in 0..K {
            x[first + q] = s[q];
        }
        let rates = g(t, x);
        let residual = Vector3::from(std::array::from_fn(|q| s[q] - base[q] - h_gamma * rates[q]));
        if newton.is_none() {
            *newton = newton_matrix(g, t, x, &rates, h_gamma, first, &scale(s));
            refreshed = true;
        }
        let Some(n) = newton else {
            return false;
        };
        let delta = n.inverse * residual;
        let w = scale(s);
        let size = (0..K)
            .map(|q| (delta[q] / w[q]).powi(2))
            .sum::<f64>()
            .sqrt();
        if !size.is_finite() {
            return false;
        }
        for q in 0..K {
            s[q] -= delta[q];
        }
        // Left after this correction: about θ/(1 - θ) of it, θ the contraction seen. A
        // stage's first correction takes the θ its matrix last showed, at least 1e-4 and
        // raised to the power 1/2 for safety (Hairer & Wanner's RADAU5 carries it so, to the
        // power 0.8), so a first correction passes alone only below a tenth of the error
        // scale; unknown, the correction counts itself.
        let left = match (last, n.contraction) {
            (Some(previous), _) if size < previous => {
                n.contraction = Some(size / previous);
                size * size / (previous - size)
            }
            (None, Some(theta)) if theta.sqrt() < 1.0 => {
                let theta = theta.max(1e-4).sqrt();
                size * theta / (1.0 - theta)
            }
            _ => size,
        };
        if left <= NEWTON_TOLERANCE {
            for q in 0..K {
                x[first + q] = s[q];
            }
            return true;
        }
        if let Some(previous) = last
            && size > SLOW_CONTRACTION * previous
        {
            if refreshed {
                return false;
            }
            // The Jacobian of an earlier point no longer serves: form it here, once.
            *newton = None;
            refreshed = true;
        }
        last = Some(size);
    }
    false
}

/// A stage's Newton iteration matrix: the inverse of `I - hγ ∂g/∂s`, with the Jacobian
/// `∂g/∂s` and the error scales it was formed at (what its spectral radius reads).
#[derive(Clone, Copy)]
struct Newton {
    inverse: Matrix3<f64>,
    jacobian: Matrix3<f64>,
    scale: [f64; K],
    /// The contraction its iterations last showed.
    contraction: Option<f64>,
}

/// The Newton matrix at `x` ([`jacobian_from`] at `x`, where `g` is `rates`); `None` when
/// singular or not finite.
#[allow(clippy::too_many_arguments)]
fn newton_matrix<const M: usize>(
    g: &mut impl FnMut(f64, &SVector<f64, M>) -> [f64; K],
    t: f64,
    x: &SVector<f64, M>,
    rates: &[f64; K],
    h_gamma: f64,
    first: usize,
    w: &[f64; K],
) -> Option<Newton> {
    let jacobian = jacobian_from(g, t, x, rates, first, w);
    let inverse = (Matrix3::identity() - jacobian * h_gamma).try_inverse()?;
    inverse.iter().all(|v| v.is_finite()).then_some(Newton {
        inverse,
        jacobian,
        scale: *w,
        contraction: None,
    })
}

/// The spectral radius [1/s] of the stiff components' Jacobian `∂g/∂s` at `x` (those from
/// `first` on, their error scales `w`): what a stroke's stiffness is confirmed by before its
/// kernel switches. Four evaluations of `g`.
pub fn states_stiffness<const M: usize>(
    g: &mut impl FnMut(f64, &SVector<f64, M>) -> [f64; K],
    t: f64,
    x: &SVector<f64, M>,
    first: usize,
    w: &[f64; K],
) -> f64 {
    let rates = g(t, x);
    spectral_radius(&jacobian_from(g, t, x, &rates, first, w), w)
}

/// `∂g/∂s` at `x`, where `g` is `rates`, by forward differences of a step scaled to the
/// components' magnitudes or error scales `w`.
fn jacobian_from<const M: usize>(
    g: &mut impl FnMut(f64, &SVector<f64, M>) -> [f64; K],
    t: f64,
    x: &SVector<f64, M>,
    rates: &[f64; K],
    first: usize,
    w: &[f64; K],
) -> Matrix3<f64> {
    let mut jacobian = Matrix3::<f64>::zeros();
    for q in 0..K {
        let mut shifted = *x;
        let delta = f64::EPSILON.sqrt() * x[first + q].abs().max(w[q]);
        shifted[first + q] += delta;
        let delta = shifted[first + q] - x[first + q];
        let moved = g(t, &shifted);
        for p in 0..K {
            jacobian[(p, q)] = (moved[p] - rates[p]) / delta;
        }
    }
    jacobian
}

/// An estimate of the spectral radius of `jacobian`: Gelfand's `‖J⁸‖^(1/8)` in the 1-norm of
/// `J` scaled to the components' error scales `w` (which leaves its eigenvalues as
/// they are and its entries of one order where the states' units differ). Within a factor of
/// `κ^(1/8)` of the radius, `κ` the condition of `J`'s eigenvectors.
fn spectral_radius(jacobian: &Matrix3<f64>, w: &[f64; K]) -> f64 {
    let norm = |m: &Matrix3<f64>| m.abs().column_sum().max();
    let mut power = Matrix3::from_fn(|p, q| jacobian[(p, q)] * w[q] / w[p]);
    // `log ‖J^k‖` carried beside a normalised power: the eighth power of a stiff Jacobian
    // overflows.
    let mut log_scale = 0.0;
    for k in [1.0, 2.0, 4.0] {
        let n = norm(&power);
        if n == 0.0 || !n.is_finite() {
            return n;
        }
        power /= n;
        log_scale += n.ln() / k;
        power = power * power;
    }
    let n = norm(&power);
    if n == 0.0 {
        return 0.0;
    }
    (log_scale + n.ln() / 8.0).exp()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    type V5 = SVector<f64, 5>;

    #[test]
    fn the_tableaux_meet_the_order_conditions() {
        // Each tableau's rows sum to its nodes; the weights meet every condition of order 5
        // with either tableau at each node (the coupled trees included) and the embedded
        // weights those of order 4. Three tableau products stand for the trees up to 5th
        // order: `A c^k`, `A (c A c)` and `A A c` in any mix of the two tableaux.
        let full = |a: &[[f64; STAGES - 1]; STAGES], diagonal: f64| -> [[f64; STAGES]; STAGES] {
            std::array::from_fn(|i| {
                std::array::from_fn(|j| match j {
                    _ if j < i => a[i][j],
                    _ if j == i && i > 0 => diagonal,
                    _ => 0.0,
                })
            })
        };
        type Row = [f64; STAGES];
        let tableaux = [full(&AE, 0.0), full(&AI, GAMMA)];
        let times = |a: &[Row; STAGES], v: &Row| -> Row {
            std::array::from_fn(|i| (0..STAGES).map(|j| a[i][j] * v[j]).sum())
        };
        let each = |u: &Row, v: &Row| -> Row { std::array::from_fn(|i| u[i] * v[i]) };
        let c_power = |k: i32| -> Row { std::array::from_fn(|i| C[i].powi(k)) };
        for a in &tableaux {
            for i in 0..STAGES {
                assert_relative_eq!(a[i].iter().sum::<f64>(), C[i], epsilon = 1e-14);
            }
        }
        for (weights, order) in [(&B, 5), (&B_EMBEDDED, 4)] {
            let dot = |v: &Row| (0..STAGES).map(|i| weights[i] * v[i]).sum::<f64>();
            let check = |v: Row, value: f64, tree: &str| {
                let got = dot(&v);
                assert!(
                    (got - value).abs() < 1e-13,
                    "order {order}, {tree}: {got} against {value}"
                );
            };
            for k in 0..order {
                check(c_power(k), 1.0 / f64::from(k + 1), "c^k");
            }
            for a in &tableaux {
                check(times(a, &C), 1.0 / 6.0, "Ac");
                for b in &tableaux {
                    check(times(a, &times(b, &C)), 1.0 / 24.0, "AAc");
                    check(each(&C, &times(a, &C)), 1.0 / 8.0, "cAc");
                    check(times(a, &c_power(2)), 1.0 / 12.0, "Ac²");
                    if order == 5 {
                        check(times(a, &c_power(3)), 1.0 / 20.0, "Ac³");
                        check(each(&c_power(2), &times(a, &C)), 1.0 / 10.0, "c²Ac");
                        check(each(&times(a, &C), &times(b, &C)), 1.0 / 20.0, "AcAc");
                        check(each(&C, &times(a, &c_power(2))), 1.0 / 15.0, "cAc²");
                        check(each(&C, &times(a, &times(b, &C))), 1.0 / 30.0, "cAAc");
                        check(times(a, &each(&C, &times(b, &C))), 1.0 / 40.0, "AcAc'");
                        check(times(a, &times(b, &c_power(2))), 1.0 / 60.0, "AAc²");
                        for d in &tableaux {
                            check(times(a, &times(b, &times(d, &C))), 1.0 / 120.0, "AAAc");
                        }
                    }
                }
            }
        }
        assert_eq!(AI[STAGES - 1][..], B[..STAGES - 1], "stiffly accurate");
    }

    /// A coupled pair: an oscillator `x'' = -x + (s0 - x)` and three stiff states relaxing at
    /// `λ` onto functions of the motion, `s = (x, x', x²)`: on the exact solution `x = sin t`
    /// they sit on those functions and the coupling vanishes.
    fn coupled(lambda: f64) -> impl FnMut(f64, &V5, bool) -> V5 {
        move |_t, y, _| {
            let (x, v) = (y[0], y[1]);
            let targets = [(x, v), (v, -x), (x * x, 2.0 * x * v)];
            let mut d = V5::zeros();
            d[0] = v;
            d[1] = -x + (y[2] - x);
            for (q, (value, rate)) in targets.into_iter().enumerate() {
                d[2 + q] = -lambda * (y[2 + q] - value) + rate;
            }
            d
        }
    }

    fn stiff_part(lambda: f64) -> impl FnMut(f64, &V5) -> [f64; 3] {
        let mut f = coupled(lambda);
        move |t, y| {
            let d = f(t, y, false);
            [d[2], d[3], d[4]]
        }
    }

    /// The largest deviation from the exact solution at t = 1 in `n` fixed steps.
    fn global_error(lambda: f64, n: usize) -> f64 {
        let tol = Tolerance::componentwise(1e-6, V5::repeat(1e-9));
        let (mut f, mut g) = (coupled(lambda), stiff_part(lambda));
        let h = 1.0 / n as f64;
        let mut y = V5::from([0.0, 1.0, 0.0, 1.0, 0.0]);
        for i in 0..n {
            let t = i as f64 * h;
            let f0 = f(t, &y, false);
            let s = step::<5, 5, 2>(&mut f, &mut g, t, &y, &f0, h, &tol, true);
            assert!(s.error.is_finite(), "step {i} at λ = {lambda}");
            y = s.y1;
        }
        let t = 1.0_f64;
        let exact = [t.sin(), t.cos(), t.sin(), t.cos(), t.sin().powi(2)];
        (0..5).map(|i| (y[i] - exact[i]).abs()).fold(0.0, f64::max)
    }

    #[test]
    fn fifth_order_on_a_mild_coupling() {
        let (e1, e2) = (global_error(1.0, 10), global_error(1.0, 20));
        let order = (e1 / e2).log2();
        assert!((4.6..5.6).contains(&order), "order {order}: {e1:e}, {e2:e}");
        assert!(e2 < 1e-6, "{e2:e}");
    }

    #[test]
    fn stable_and_accurate_far_beyond_an_explicit_steps_reach() {
        // hλ = 1e4: an explicit step would grow the stiff states' error a thousandfold each
        // step. Here the error stays at the non-stiff motion's and falls with the step.
        let (e1, e2) = (global_error(1e5, 10), global_error(1e5, 20));
        assert!(e1 < 1e-4 && e2 < e1, "{e1:e}, {e2:e}");
    }

    #[test]
    fn the_error_estimate_falls_as_the_fifth_power() {
        let tol = Tolerance::componentwise(1e-6, V5::repeat(1e-9));
        let (mut f, mut g) = (coupled(1.0), stiff_part(1.0));
        let y = V5::from([0.3, 0.9, 0.3, 0.9, 0.09]);
        let f0 = f(0.0, &y, false);
        let e1 = step::<5, 5, 2>(&mut f, &mut g, 0.0, &y, &f0, 0.08, &tol, true).error;
        let e2 = step::<5, 5, 2>(&mut f, &mut g, 0.0, &y, &f0, 0.04, &tol, true).error;
        let order = (e1 / e2).log2();
        assert!((4.6..5.4).contains(&order), "order {order}: {e1:e}, {e2:e}");
    }

    #[test]
    fn the_interpolant_meets_the_steps_ends_and_slopes() {
        let tol = Tolerance::componentwise(1e-6, V5::repeat(1e-9));
        let (mut f, mut g) = (coupled(50.0), stiff_part(50.0));
        let y0 = V5::from([0.2, 0.8, 0.25, 0.7, 0.05]);
        let f0 = f(0.0, &y0, false);
        let s = step::<5, 5, 2>(&mut f, &mut g, 0.0, &y0, &f0, 0.05, &tol, true);
        assert_eq!(s.interpolate(0.0), y0);
        let d = 1e-6;
        for i in 0..5 {
            assert_relative_eq!(
                s.interpolate(1.0)[i],
                s.y1[i],
                max_relative = 4.0 * f64::EPSILON
            );
            let slope = (s.interpolate(1.0)[i] - s.interpolate(1.0 - d)[i]) / (d * s.h);
            assert_relative_eq!(slope, s.f1[i], epsilon = 1e-4, max_relative = 1e-4);
        }
    }

    #[test]
    fn the_spectral_radius_is_estimated_within_a_small_factor() {
        let w = [1e-9, 1e-6, 1e-3];
        // Diagonal: exact. A rotation scaled by 30: exact though no power of it converges.
        let diagonal = Matrix3::from_diagonal(&Vector3::new(-1500.0, -2.0, -190.0));
        assert_relative_eq!(spectral_radius(&diagonal, &w), 1500.0, max_relative = 1e-12);
        let rotation = Matrix3::new(0.0, -30.0, 0.0, 30.0, 0.0, 0.0, 0.0, 0.0, -1.0);
        assert_relative_eq!(
            spectral_radius(&rotation, &[1.0; 3]),
            30.0,
            max_relative = 1e-12
        );
        // Coupled across units (a hysteresis state per metre of lag): within 2x where the
        // plain norm is off by a thousandfold.
        let coupled = Matrix3::new(-1880.0, 5.0e5, 0.0, 2.0e-3, -0.2, 0.0, 0.0, 0.0, -217.0);
        let exact = coupled
            .complex_eigenvalues()
            .iter()
            .map(|l| l.norm())
            .fold(0.0, f64::max);
        let estimate = spectral_radius(&coupled, &[1e-6, 1e-9, 1e-9]);
        assert!(
            estimate >= exact && estimate < 2.0 * exact,
            "{estimate} against {exact}"
        );
        let plain = coupled.abs().column_sum().max();
        assert!(plain > 100.0 * exact, "{plain}");
        assert!(spectral_radius(&Matrix3::zeros(), &w).abs() < f64::MIN_POSITIVE);
    }

    #[test]
    fn a_stage_that_cannot_be_solved_fails_the_step() {
        let tol = Tolerance::componentwise(1e-6, V5::repeat(1e-9));
        let mut f = coupled(1.0);
        let mut g = |_t: f64, _y: &V5| [f64::NAN; 3];
        let y0 = V5::from([0.0, 1.0, 0.0, 1.0, 0.0]);
        let f0 = f(0.0, &y0, false);
        let s = step::<5, 5, 2>(&mut f, &mut g, 0.0, &y0, &f0, 0.1, &tol, true);
        assert!(s.error.is_infinite() && s.error > 0.0);
        assert_eq!(s.y1, y0);
        // Stiff components past what the stages read: no step either.
        let mut g = stiff_part(1.0);
        let s = step::<5, 5, 3>(&mut f, &mut g, 0.0, &y0, &f0, 0.1, &tol, true);
        assert!(s.error.is_infinite() && s.error > 0.0);
    }
}
