//! The exponential and the natural logarithm that the force laws take at every stage of every
//! step (the gas law's power, the lift's decay).
//!
//! Both follow the table-driven reduction of ARM's optimized routines, which glibc has used
//! since 2.28: a 128-entry table and a short polynomial. Called through the C library, the call
//! and its `errno` wrapper cost about as many instructions as the algorithm itself. Here both
//! are inlined, and the rare arguments (overflow, underflow, subnormal, zero, negative,
//! infinite, NaN) are handed to the library.
//!
//! Accuracy, as the tests check against the standard library over the whole range:
//! - [`exp`] within 1 ulp of `f64::exp`;
//! - [`ln`] within 2 ulp of `f64::ln`.
//!
//! Neither is correctly rounded, and neither is the standard library's. Results that go through
//! them differ from those computed with `f64::exp` and `f64::ln` in the last bits.

mod tables;

use tables::{EXP_TABLE, LN_TABLE};

/// `128 / ln 2`.
const INV_LN2_128: f64 = 184.664_965_233_787_3;
/// `ln 2 / 128` split in a head of 33 significant bits (its product with any index of the
/// range is exact) and the rest.
const LN2_128_HI: f64 = 0.005_415_212_347_543_274_5;
const LN2_128_LO: f64 = 5.812_982_117_197_185e-13;
/// `1.5 · 2^52`: added to a float of magnitude below `2^51`, it rounds it to an integer held in
/// the low bits of the sum's mantissa.
const SHIFT: f64 = 6_755_399_441_055_744.0;
/// Beyond this magnitude `exp` overflows or leaves the normal range: the library's.
const EXP_RANGE: f64 = 708.0;
const SIGN_BIT: u64 = 1 << 63;

/// `ln 2` split in a head of 39 significant bits (its product with any exponent is exact) and
/// the rest.
const LN2_HI: f64 = 0.693_147_180_558_298_7;
const LN2_LO: f64 = 1.646_594_958_289_708_2e-12;
/// The bits of 0.6875: the reduced argument of [`ln`] lies in `[0.6875, 1.375)`.
const LN_OFFSET: u64 = 0x3fe6_0000_0000_0000;
/// The bits of `1 - 2^-7` and the span of bits up to `1 + 2^-7`: there [`ln`] takes the series
/// in `x - 1`, whose sum with a table entry would cancel.
const NEAR_ONE_LOW: u64 = 0x3fef_c000_0000_0000;
const NEAR_ONE_SPAN: u64 = 0x3ff0_2000_0000_0000 - NEAR_ONE_LOW;
/// The bits of the smallest normal double and of infinity.
const MIN_NORMAL_BITS: u64 = 0x0010_0000_0000_0000;
const INFINITY_BITS: u64 = 0x7ff0_0000_0000_0000;

/// `e^x`, within 1 ulp of [`f64::exp`].
///
/// `x = (128 q + i) ln 2 / 128 + r` with `|r| <= ln 2 / 256`; then
/// `e^x = 2^q · 2^(i/128) · e^r`, with the table's `2^(i/128)` and `e^r` to degree 5.
#[inline]
pub fn exp(x: f64) -> f64 {
    // Without its sign, a magnitude of at least the range's, an infinity or a NaN has bits at
    // least the range's.
    if x.to_bits() & !SIGN_BIT >= EXP_RANGE.to_bits() {
        return x.exp();
    }
    let shifted = x * INV_LN2_128 + SHIFT;
    let index_bits = shifted.to_bits();
    let k = shifted - SHIFT;
    let r = x - k * LN2_128_HI - k * LN2_128_LO;
    let (scale_bits, tail) = EXP_TABLE[(index_bits % 128) as usize];
    // The index's bits above the table's seven, moved into the exponent field (modulo 2^64,
    // which a negative index needs).
    let scale = f64::from_bits(scale_bits.wrapping_add(index_bits << 45));
    let r2 = r * r;
    let expm1 =
        tail + r + r2 * (1.0 / 2.0 + r * (1.0 / 6.0)) + r2 * r2 * (1.0 / 24.0 + r * (1.0 / 120.0));
    scale + scale * expm1
}

/// `ln x`, within 2 ulp of [`f64::ln`].
///
/// `x = 2^k z` with `z` in `[0.6875, 1.375)`, `z` in the interval of centre `c`; then
/// `ln x = k ln 2 + ln c + ln(1 + r)` with `r = (z - c) / c`, `|r| <= 2^-8`, and the series of
/// `ln(1 + r)` to degree 7. Within `2^-7` of 1, the series of `ln x` in `x - 1` to degree 8.
#[inline]
pub fn ln(x: f64) -> f64 {
    let bits = x.to_bits();
    if bits.wrapping_sub(NEAR_ONE_LOW) < NEAR_ONE_SPAN {
        // Exact: x is within a factor of 2 of 1.
        let r = x - 1.0;
        let tail = -1.0 / 2.0
            + r * (1.0 / 3.0
                + r * (-1.0 / 4.0
                    + r * (1.0 / 5.0 + r * (-1.0 / 6.0 + r * (1.0 / 7.0 + r * (-1.0 / 8.0))))));
        return r + r * r * tail;
    }
    // Zero, negative (the sign bit makes the bits large), subnormal, infinite, NaN.
    if bits.wrapping_sub(MIN_NORMAL_BITS) >= INFINITY_BITS - MIN_NORMAL_BITS {
        return x.ln();
    }
    let from_offset = bits.wrapping_sub(LN_OFFSET);
    let (centre, inverse_centre, ln_centre) = LN_TABLE[((from_offset >> 45) % 128) as usize];
    let k = ((from_offset as i64) >> 52) as f64;
    let z = f64::from_bits(bits.wrapping_sub(from_offset & (0xfff << 52)));
    // Exact: z and its centre are within a factor of 2.
    let r = (z - centre) * inverse_centre;
    let tail = -1.0 / 2.0
        + r * (1.0 / 3.0 + r * (-1.0 / 4.0 + r * (1.0 / 5.0 + r * (-1.0 / 6.0 + r * (1.0 / 7.0)))));
    (k * LN2_HI + ln_centre) + (r + (k * LN2_LO + r * r * tail))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The distance in ulp between two finite doubles of one sign.
    fn ulps(a: f64, b: f64) -> u64 {
        a.to_bits().abs_diff(b.to_bits())
    }

    /// `n` points evenly spread over `[lo, hi]`, with a fixed irrational offset so that no
    /// point falls on a table's grid by construction.
    fn spread(lo: f64, hi: f64, n: u32) -> impl Iterator<Item = f64> {
        (0..n).map(move |i| lo + (hi - lo) * ((f64::from(i) + 0.618_034) / f64::from(n)))
    }

    #[test]
    fn exp_is_within_one_ulp_over_its_range() {
        let mut worst = 0;
        let ranges = [(-708.0, 708.0), (-1.0, 1.0), (-1e-3, 1e-3), (-1e-12, 1e-12)];
        for (lo, hi) in ranges {
            for x in spread(lo, hi, 400_000) {
                worst = worst.max(ulps(exp(x), x.exp()));
            }
        }
        assert!(worst <= 1, "exp off by {worst} ulp");
    }

    #[test]
    fn ln_is_within_two_ulp_over_its_range() {
        let mut worst = 0;
        let ranges = [
            (0.5, 2.0),
            (0.98, 1.02),
            (1.0 - 1e-9, 1.0 + 1e-9),
            (0.01, 100.0),
        ];
        for (lo, hi) in ranges {
            for x in spread(lo, hi, 400_000) {
                worst = worst.max(ulps(ln(x), x.ln()));
            }
        }
        for e in -1022..1024 {
            for m in spread(1.0, 2.0, 64) {
                let x = m * 2f64.powi(e);
                if x.is_finite() {
                    worst = worst.max(ulps(ln(x), x.ln()));
                }
            }
        }
        assert!(worst <= 2, "ln off by {worst} ulp");
    }

    #[test]
    fn rare_arguments_are_the_librarys() {
        for x in [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            709.0,
            -709.0,
            750.0,
            -750.0,
            708.0,
            -708.0,
        ] {
            assert_eq!(exp(x).to_bits(), x.exp().to_bits(), "exp({x})");
        }
        assert_eq!(exp(0.0).to_bits(), 1f64.to_bits());
        assert!(exp(-707.999).is_normal());
        for x in [
            0.0,
            -0.0,
            -1.0,
            f64::MIN_POSITIVE / 3.0,
            5e-324,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            let (ours, theirs) = (ln(x), x.ln());
            assert!(
                ours.to_bits() == theirs.to_bits() || (ours.is_nan() && theirs.is_nan()),
                "ln({x}): {ours} against {theirs}"
            );
        }
        assert_eq!(ln(1.0).to_bits(), 0f64.to_bits());
        assert!(ulps(ln(f64::MIN_POSITIVE), f64::MIN_POSITIVE.ln()) <= 2);
        assert!(ulps(ln(f64::MAX), f64::MAX.ln()) <= 2);
    }

    #[test]
    fn table_entries_are_the_nearest_doubles() {
        for (i, &(bits, tail)) in EXP_TABLE.iter().enumerate() {
            let value = f64::from_bits(bits.wrapping_add((i as u64) << 45));
            let exact = (i as f64 / 128.0 * std::f64::consts::LN_2).exp();
            assert!(ulps(value, exact) <= 1, "2^({i}/128)");
            assert!(tail.abs() <= f64::EPSILON, "tail {i}");
        }
        for (i, &(centre, inverse, ln_centre)) in LN_TABLE.iter().enumerate() {
            let z = f64::from_bits(LN_OFFSET + ((i as u64) << 45));
            let next = f64::from_bits(LN_OFFSET + ((i as u64 + 1) << 45));
            assert_eq!(centre.to_bits(), (0.5 * (z + next)).to_bits(), "centre {i}");
            assert!(ulps(inverse, 1.0 / centre) <= 1, "1/c {i}");
            assert!(ulps(ln_centre, centre.ln()) <= 1, "ln c {i}");
        }
    }

    proptest! {
        #[test]
        fn exp_matches_the_library_anywhere(x in -745.0f64..710.0) {
            let (ours, theirs) = (exp(x), x.exp());
            prop_assert!(ulps(ours, theirs) <= 1, "exp({}) = {} against {}", x, ours, theirs);
        }

        #[test]
        fn ln_matches_the_library_on_any_positive_double(bits in 1u64..0x7ff0_0000_0000_0000) {
            let x = f64::from_bits(bits);
            let (ours, theirs) = (ln(x), x.ln());
            prop_assert!(ulps(ours, theirs) <= 2, "ln({}) = {} against {}", x, ours, theirs);
        }

        #[test]
        fn exp_undoes_ln(x in 1e-300f64..1e300) {
            prop_assert!((exp(ln(x)) / x - 1.0).abs() < 2e-13 * ln(x).abs().max(1.0));
        }
    }
}
