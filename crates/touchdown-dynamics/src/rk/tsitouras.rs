//! Tsitouras 5(4) with its 4th-order dense output (Ch. Tsitouras, "Runge-Kutta pairs of order
//! 5(4) satisfying only the first column simplifying assumption", *Computers & Mathematics with
//! Applications* 62 (2011) 770-775).
//!
//! Like Dormand-Prince 5(4) it takes seven stages, the last the first of the next step, and its
//! interpolant needs no further stage; its principal error is smaller, so a landing takes fewer
//! steps at one tolerance (docs/model.md, "Step-size control").

use nalgebra::SVector;

use super::{Step, Tolerance, head};

const C2: f64 = 0.161;
const C3: f64 = 0.327;
const C4: f64 = 0.9;
const C5: f64 = 0.980_025_540_904_509_7;
const A21: f64 = 0.161;
const A31: f64 = -0.008_480_655_492_356_989;
const A32: f64 = 0.335_480_655_492_357;
const A41: f64 = 2.897_153_057_105_493_5;
const A42: f64 = -6.359_448_489_975_075;
const A43: f64 = 4.362_295_432_869_581_5;
const A51: f64 = 5.325_864_828_439_257;
const A52: f64 = -11.748_883_564_062_828;
const A53: f64 = 7.495_539_342_889_836_5;
const A54: f64 = -0.092_495_066_361_755_25;
const A61: f64 = 5.861_455_442_946_42;
const A62: f64 = -12.920_969_317_847_11;
const A63: f64 = 8.159_367_898_576_159;
const A64: f64 = -0.071_584_973_281_401;
const A65: f64 = -0.028_269_050_394_068_383;
const A71: f64 = 0.096_460_766_818_065_23;
const A72: f64 = 0.01;
const A73: f64 = 0.479_889_650_414_499_6;
const A74: f64 = 1.379_008_574_103_742;
const A75: f64 = -3.290_069_515_436_081;
const A76: f64 = 2.324_710_524_099_774;
/// The 5th-order weights less the embedded 4th-order ones.
const E1: f64 = 0.001_780_011_052_225_777;
const E2: f64 = 0.000_816_434_459_656_746_9;
const E3: f64 = -0.007_880_878_010_261_995;
const E4: f64 = 0.144_711_007_173_262_9;
const E5: f64 = -0.582_357_165_452_555_2;
const E6: f64 = 0.458_082_105_929_186_97;
const E7: f64 = -1.0 / 66.0;
/// The interpolant's weights `b_i(θ) = Σ_j R_ij θ^j`: `R_i1` is 1 for the first stage and 0
/// for the rest; the `θ⁴` column is what brings `y(1)` to the step's end exactly.
const R12: f64 = -2.763_706_197_274_826;
const R13: f64 = 2.913_255_461_821_912_6;
const R22: f64 = 0.131_7;
const R23: f64 = -0.223_4;
const R32: f64 = 3.930_296_236_894_751_6;
const R33: f64 = -5.941_033_872_131_505;
const R42: f64 = -12.411_077_166_933_676;
const R43: f64 = 30.338_188_630_282_32;
const R52: f64 = 37.509_313_416_511_04;
const R53: f64 = -88.178_904_894_766_4;
const R62: f64 = -27.896_526_289_197_286;
const R63: f64 = 65.091_894_674_793_66;
const R72: f64 = 1.5;
const R73: f64 = -4.0;

/// The embedded pair's order for step-size control (the error estimate is of order 4).
pub const ERROR_ORDER: f64 = 5.0;

/// Right-hand-side evaluations in one step (the first stage is the last step's end).
pub const EVALUATIONS: usize = 6;

/// measured by `tol`.
/// The right-hand side reads the first `M` components of the state (`M = N` for a system that
/// reads all): the rest are integrals no stage depends on, carried along but not formed at the
/// stages.
pub fn step<const N: usize, const M: usize>(
    f: &mut impl FnMut(f64, &SVector<f64, M>) -> SVector<f64, N>,
    t0: f64,
    y0: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    h: f64,
    tol: &Tolerance<N>,
) -> Step<N> {
    step_marking_end(&mut |t, x, _| f(t, x), t0, y0, f0, h, tol)
}

/// [`step`] with a right-hand side told whether it is evaluated at the step's end (the last
/// stage, reused as the next step's first): a system keeps what it computes beside the rates
/// only there.
pub fn step_marking_end<const N: usize, const M: usize>(
    f: &mut impl FnMut(f64, &SVector<f64, M>, bool) -> SVector<f64, N>,
    t0: f64,
    y0: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    h: f64,
    tol: &Tolerance<N>,
) -> Step<N> {
    tsitouras::<N, M, false>(f, t0, y0, f0, h, tol)
}

/// [`step_marking_end`] with [`Step::stiffness`] estimated from the last two stages, both at
/// the step's end (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.10, as DOPRI5 detects
/// stiffness): `‖k7 - k6‖ / ‖y1 - Y6‖` over the components the stages read, each scaled to its
/// error scale.
pub fn step_estimating_stiffness<const N: usize, const M: usize>(
    f: &mut impl FnMut(f64, &SVector<f64, M>, bool) -> SVector<f64, N>,
    t0: f64,
    y0: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    h: f64,
    tol: &Tolerance<N>,
) -> Step<N> {
    tsitouras::<N, M, true>(f, t0, y0, f0, h, tol)
}

/// The step, with the stiffness estimated when `ESTIMATE`.
#[inline(always)]
fn tsitouras<const N: usize, const M: usize, const ESTIMATE: bool>(
    f: &mut impl FnMut(f64, &SVector<f64, M>, bool) -> SVector<f64, N>,
    t0: f64,
    y0: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    h: f64,
    tol: &Tolerance<N>,
) -> Step<N> {
    const { assert!(M <= N, "the stages read at most the whole state") };
    let head = head::<N, M>;
    let k1 = f0;
    let (y0m, k1m) = (head(y0), head(k1));
    // Each stage's point is summed with its newest stage last and its weight times `h` taken
    // beforehand: the next evaluation waits on one multiply-add after that stage, not on the
    // whole sum (every stage of a step waits on the one before).
    let k2 = f(t0 + C2 * h, &(y0m + k1m * (h * A21)), false);
    let k2m = head(&k2);
    let k3 = f(
        t0 + C3 * h,
        &(y0m + k1m * (h * A31) + k2m * (h * A32)),
        false,
    );
    let k3m = head(&k3);
    let y4 = y0m + (k1m * A41 + k2m * A42) * h;
    let k4 = f(t0 + C4 * h, &(y4 + k3m * (h * A43)), false);
    let k4m = head(&k4);
    let y5 = y0m + (k1m * A51 + k2m * A52 + k3m * A53) * h;
    let k5 = f(t0 + C5 * h, &(y5 + k4m * (h * A54)), false);
    let k5m = head(&k5);
    let y6 = y0m + (k1m * A61 + k2m * A62 + k3m * A63 + k4m * A64) * h;
    let point6 = y6 + k5m * (h * A65);
    let k6 = f(t0 + h, &point6, false);
    let y1 = y0 + (k1 * A71 + k2 * A72 + k3 * A73 + k4 * A74 + k5 * A75) * h + k6 * (h * A76);
    let k7 = f(t0 + h, &head(&y1), true);
    let err = (k1 * E1 + k2 * E2 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
    let error = tol.norm(&err, y0, &y1);
    let p1 = k1 * h;
    let p2 = (k1 * R12 + k2 * R22 + k3 * R32 + k4 * R42 + k5 * R52 + k6 * R62 + k7 * R72) * h;
    let p3 = (k1 * R13 + k2 * R23 + k3 * R33 + k4 * R43 + k5 * R53 + k6 * R63 + k7 * R73) * h;
    let p4 = (y1 - y0) - p1 - p2 - p3;
    let dense = [*y0, p1, p2, p3, p4];
    let stiffness = if ESTIMATE {
        // Each component against its error scale: the quotient then reads the Jacobian
        // scaled alike, whose eigenvalues are its own, and no unit outweighs another.
        let (mut rise, mut run) = (0.0, 0.0);
        for q in 0..M {
            let scale = tol.scale(q, y1[q]);
            if scale < f64::INFINITY {
                rise += ((k7[q] - k6[q]) / scale).powi(2);
                run += ((y1[q] - point6[q]) / scale).powi(2);
            }
        }
        (rise / run).sqrt()
    } else {
        f64::NAN
    };
    Step {
        t0,
        h,
        y1,
        f1: k7,
        error,
        stiffness,
        dense,
    }
}
#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::Vector2;

    /// Harmonic oscillator y'' = -y with fixed steps: global error falls as h⁵ and the dense
    /// output is accurate to 4th order between steps.
    #[test]
    fn fifth_order_and_dense_output_on_the_oscillator() {
        let mut f = |_t: f64, y: &Vector2<f64>| Vector2::new(y[1], -y[0]);
        let tol = Tolerance::componentwise(1e-12, Vector2::repeat(1e-12));
        let run = |n: usize, f: &mut dyn FnMut(f64, &Vector2<f64>) -> Vector2<f64>| {
            let h = 1.0 / n as f64;
            let (mut t, mut y) = (0.0, Vector2::new(1.0, 0.0));
            let mut mid_error: f64 = 0.0;
            for _ in 0..n {
                let f0 = f(t, &y);
                let mut g = |t: f64, y: &Vector2<f64>| f(t, y);
                let s = step(&mut g, t, &y, &f0, h, &tol);
                let ym = s.interpolate(0.37);
                mid_error = mid_error.max((ym[0] - (t + 0.37 * h).cos()).abs());
                t += h;
                y = s.y1;
            }
            ((y[0] - 1.0_f64.cos()).abs(), mid_error)
        };
        let (e1, d1) = run(10, &mut f);
        let (e2, d2) = run(20, &mut f);
        let order = (e1 / e2).log2();
        assert!((4.7..5.6).contains(&order), "order {order}");
        let dense_order = (d1 / d2).log2();
        assert!(dense_order > 3.7, "dense order {dense_order}");
        assert!(e2 < 1e-8);
    }

    #[test]
    fn error_estimate_vanishes_on_polynomials_it_integrates_exactly() {
        // y' = t⁴ is integrated exactly by a 5th-order method (and by the 4th-order embedded
        // one only approximately): a cubic y' = t³ gives error zero.
        let mut f = |t: f64, _y: &Vector2<f64>| Vector2::new(t.powi(3), 0.0);
        let y0 = Vector2::zeros();
        let f0 = f(0.0, &y0);
        let tol = Tolerance::componentwise(1e-9, Vector2::repeat(1e-9));
        let s = step(&mut f, 0.0, &y0, &f0, 1.0, &tol);
        assert_relative_eq!(s.y1[0], 0.25, max_relative = 1e-14);
        assert!(s.error < 1e-3);
        assert_relative_eq!(s.at(0.5)[0], 0.5_f64.powi(4) / 4.0, max_relative = 1e-12);
    }
}
