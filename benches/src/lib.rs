//! Alternative solvers of the Buckingham slit cubic, for the benchmarks to compare against the
//! library's ([`touchdown::rheology::buckingham_root`]), and an exactly rounded reference root.
//!
//! The cubic: `F³ - (3F_τ + F_μ) F² + 4F_τ³ = 0`, physical root in `[2F_τ, 3F_τ + F_μ]`.

use roots::{Roots, SimpleConvergency, find_root_brent, find_roots_cubic};

/// Trigonometric closed form (three real roots, Viète), no polishing. In the plug fraction
/// `x = 2F_τ / F`: `x³ - (3 + β) x + 2 = 0`, `β = F_μ / F_τ`, root `2r cos(φ - 2π/3)`.
pub fn trigonometric(f_tau: f64, f_mu: f64) -> f64 {
    if f_tau <= 0.0 {
        return f_mu;
    }
    let beta = f_mu / f_tau;
    let r = (1.0 + beta / 3.0).sqrt();
    let phi = (-1.0 / (r * r * r)).clamp(-1.0, 1.0).acos() / 3.0;
    let x = 2.0 * r * (phi - 2.0 * std::f64::consts::PI / 3.0).cos();
    2.0 * f_tau / x
}

/// `roots::find_roots_cubic` on the cubic in F, taking the largest real root.
pub fn roots_cubic(f_tau: f64, f_mu: f64) -> f64 {
    let b = 3.0 * f_tau + f_mu;
    let found = find_roots_cubic(1.0, -b, 0.0, 4.0 * f_tau.powi(3));
    match found {
        Roots::No(_) => f64::NAN,
        Roots::One([a]) => a,
        Roots::Two([a, b]) => a.max(b),
        Roots::Three([a, b, c]) => a.max(b).max(c),
        Roots::Four([a, b, c, d]) => a.max(b).max(c).max(d),
    }
}

/// Brent's method (`roots::find_root_brent`) on the bracket `[2F_τ, 3F_τ + F_μ]`.
pub fn brent(f_tau: f64, f_mu: f64) -> f64 {
    let b = 3.0 * f_tau + f_mu;
    let c = 4.0 * f_tau.powi(3);
    // p(max(2F_τ, F_μ)) <= 0 < p(3F_τ + F_μ) = 4F_τ³.
    let (lo, hi) = ((2.0 * f_tau).max(f_mu), b);
    let mut conv = SimpleConvergency {
        eps: 1e-15 * hi,
        max_iter: 200,
    };
    find_root_brent(lo, hi, |f: f64| (f - b) * f * f + c, &mut conv).unwrap_or(f64::NAN)
}

/// Plain Newton on the cubic in F from the upper end of the bracket, `3F_τ + F_μ` (where the
/// cubic is positive and convex, so it descends monotonically onto the root).
pub fn newton_naive(f_tau: f64, f_mu: f64) -> f64 {
    let b = 3.0 * f_tau + f_mu;
    let c = 4.0 * f_tau.powi(3);
    let mut f = b;
    for _ in 0..200 {
        let p = (f - b) * f * f + c;
        let dp = (3.0 * f - 2.0 * b) * f;
        if dp == 0.0 {
            break;
        }
        let step = p / dp;
        f -= step;
        if step.abs() <= 1e-16 * f {
            break;
        }
    }
    f
}

/// A double-double number `hi + lo`, for evaluating the cubic's sign exactly enough.
#[derive(Clone, Copy)]
struct Dd(f64, f64);

fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd(s, (a - (s - bb)) + (b - bb))
}

fn two_prod(a: f64, b: f64) -> Dd {
    let p = a * b;
    Dd(p, a.mul_add(b, -p))
}

fn add(x: Dd, y: Dd) -> Dd {
    let s = two_sum(x.0, y.0);
    let e = s.1 + x.1 + y.1;
    two_sum(s.0, e)
}

fn mul(x: Dd, y: Dd) -> Dd {
    let p = two_prod(x.0, y.0);
    let e = p.1 + (x.0 * y.1 + x.1 * y.0);
    two_sum(p.0, e)
}

/// Sign of the cubic at `f`, evaluated in double-double arithmetic (about 106 bits).
fn cubic_sign(f_tau: f64, f_mu: f64, f: f64) -> f64 {
    let b = add(two_prod(3.0, f_tau), Dd(f_mu, 0.0));
    let t = Dd(f_tau, 0.0);
    let c = mul(Dd(4.0, 0.0), mul(t, mul(t, t)));
    let x = Dd(f, 0.0);
    let x2 = mul(x, x);
    let p = add(add(mul(x2, x), mul(Dd(-b.0, -b.1), x2)), c);
    p.0 + p.1
}

/// The physical root to the last bit: bisection on adjacent floats with the sign of the cubic
/// evaluated in double-double. The accuracy reference.
pub fn reference_root(f_tau: f64, f_mu: f64) -> f64 {
    if f_tau <= 0.0 {
        return f_mu;
    }
    let mut lo = (2.0 * f_tau).max(f_mu);
    let mut hi = 3.0 * f_tau + f_mu;
    // p(lo) <= 0 <= p(hi) on the physical branch.
    for _ in 0..2200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if cubic_sign(f_tau, f_mu, mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    if cubic_sign(f_tau, f_mu, lo).abs() < cubic_sign(f_tau, f_mu, hi).abs() {
        lo
    } else {
        hi
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use touchdown::rheology::buckingham_root;

    /// The library's solve against the exactly rounded root over Bn 1e-8 ..= 1e8: within
    /// 1e-12 relative (the benchmark's accuracy table prints the actual worst case).
    #[test]
    fn library_root_is_accurate_over_the_whole_range() {
        for i in 0..=2000 {
            let bn = 10f64.powf(-8.0 + 16.0 * f64::from(i) / 2000.0);
            let (f_tau, f_mu) = (1.0e3 * bn, 1.0e3);
            let exact = reference_root(f_tau, f_mu);
            let err = ((buckingham_root(f_tau, f_mu) - exact) / exact).abs();
            assert!(err <= 1e-12, "Bn {bn}: {err}");
        }
    }

    #[test]
    fn reference_root_satisfies_the_cubic_exactly_rounded() {
        // At Bn = 1: the root brackets a sign change of the cubic between adjacent floats.
        let r = reference_root(1.0, 1.0);
        let below = f64::from_bits(r.to_bits() - 1);
        let above = f64::from_bits(r.to_bits() + 1);
        assert!(cubic_sign(1.0, 1.0, below) * cubic_sign(1.0, 1.0, above) <= 0.0);
    }
}
