//! Rational numbers as CG:SHOP writes them, and the simplest rational in an interval.
//!
//! The reader accepts what the official C++ parser (`str_to_exact` in `cgshop2025_pyutils`)
//! accepts: surrounding whitespace, a leading `+`, leading zeros, a sign on the numerator or
//! on the denominator (`"2/-1"`), and integers of any length. It rejects a second `/`, a zero
//! denominator, empty parts and any other character.

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use thiserror::Error;

/// Longest digit string accepted in one part of a coordinate. Longer numbers are refused
/// with an error instead of making every later computation crawl (first-place solutions
/// use at most 87 digits).
pub const MAX_DIGITS: usize = 4096;

/// Why a coordinate string is not a rational number.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum ParseNumberError {
    /// The string (after trimming) is empty, or one side of the `/` is.
    #[error("empty number")]
    Empty,
    /// A character other than digits, one `/`, signs, and surrounding whitespace.
    #[error("unexpected character {0:?}")]
    BadChar(char),
    /// More than one `/`.
    #[error("more than one '/'")]
    TwoSlashes,
    /// The denominator is zero.
    #[error("zero denominator")]
    ZeroDenominator,
    /// More than [`MAX_DIGITS`] digits in a part.
    #[error("number has {0} digits, more than the {MAX_DIGITS} accepted")]
    TooLong(usize),
}

fn parse_integer_part(s: &str) -> Result<BigInt, ParseNumberError> {
    let s = s.trim();
    let s = s.strip_prefix('+').unwrap_or(s);
    let (negative, digits) = match s.strip_prefix('-') {
        Some(rest) => (true, rest.trim_start()),
        None => (false, s),
    };
    if digits.is_empty() {
        return Err(ParseNumberError::Empty);
    }
    if let Some(c) = digits.chars().find(|c| !c.is_ascii_digit()) {
        return Err(ParseNumberError::BadChar(c));
    }
    let digits = digits.trim_start_matches('0');
    if digits.len() > MAX_DIGITS {
        return Err(ParseNumberError::TooLong(digits.len()));
    }
    let magnitude = if digits.is_empty() {
        BigInt::zero()
    } else {
        BigInt::parse_bytes(digits.as_bytes(), 10).ok_or(ParseNumberError::Empty)?
    };
    Ok(if negative { -magnitude } else { magnitude })
}

/// Parses `"p"` or `"p/q"` (see the module docs for the accepted syntax).
///
/// ```
/// use nonobtuse_exact::{parse_rational, format_rational};
/// assert_eq!(format_rational(&parse_rational(" +0012/-8 ").unwrap()), "-3/2");
/// assert!(parse_rational("1/0").is_err());
/// ```
pub fn parse_rational(s: &str) -> Result<BigRational, ParseNumberError> {
    let mut parts = s.split('/');
    let numerator = parse_integer_part(parts.next().unwrap_or(""))?;
    let denominator = match parts.next() {
        None => BigInt::one(),
        Some(d) => parse_integer_part(d)?,
    };
    if parts.next().is_some() {
        return Err(ParseNumberError::TwoSlashes);
    }
    if denominator.is_zero() {
        return Err(ParseNumberError::ZeroDenominator);
    }
    Ok(BigRational::new(numerator, denominator))
}

/// `p / q` reduced, as `BigRational::new` gives it, with the reduction in machine integers
/// (a big-integer gcd costs far more, on wasm32 most of all). `None` when `q` is zero.
///
/// ```
/// use nonobtuse_exact::number::ratio_i128;
/// assert_eq!(ratio_i128(6, -4).unwrap().to_string(), "-3/2");
/// assert!(ratio_i128(1, 0).is_none());
/// ```
pub fn ratio_i128(p: i128, q: i128) -> Option<BigRational> {
    if q == 0 {
        return None;
    }
    if p == i128::MIN || q == i128::MIN {
        return Some(BigRational::new(p.into(), q.into()));
    }
    let g = crate::point::gcd_u128(p.unsigned_abs(), q.unsigned_abs()) as i128;
    let (p, q) = if q < 0 {
        (-p / g, -q / g)
    } else {
        (p / g, q / g)
    };
    Some(BigRational::new_raw(p.into(), q.into()))
}

/// Writes a reduced `"p"` or `"p/q"` with `q > 0`.
pub fn format_rational(r: &BigRational) -> String {
    // `BigRational` is always kept reduced with a positive denominator.
    if r.denom().is_one() {
        r.numer().to_string()
    } else {
        format!("{}/{}", r.numer(), r.denom())
    }
}

/// Orders rationals by simplicity: smaller denominator first, then smaller |numerator|.
fn simpler(a: &BigRational, b: &BigRational) -> bool {
    (a.denom(), a.numer().abs()) < (b.denom(), b.numer().abs())
}

/// Simplest rational strictly between `lo` and `hi` for `0 <= lo < hi` (`hi = None` is +∞).
fn simplest_open_nonnegative(lo: &BigRational, hi: Option<&BigRational>) -> BigRational {
    let floor = lo.floor();
    let next = &floor + BigRational::one();
    if hi.is_none_or(|h| &next < h) {
        return next;
    }
    let hi = hi.expect("checked above");
    // lo, hi in [floor, floor + 1]: continue with the reciprocals of the fractional parts.
    let lo_frac = lo - &floor;
    let hi_frac = hi - &floor;
    let new_lo = hi_frac.recip();
    let new_hi = if lo_frac.is_zero() {
        None
    } else {
        Some(lo_frac.recip())
    };
    floor + simplest_open_nonnegative(&new_lo, new_hi.as_ref()).recip()
}

/// The simplest rational (smallest denominator, then smallest |numerator|) strictly between
/// `lo` and `hi`. Returns `None` when `lo >= hi`.
///
/// ```
/// use nonobtuse_exact::{parse_rational, simplest_between, format_rational};
/// let lo = parse_rational("31/100").unwrap();
/// let hi = parse_rational("35/100").unwrap();
/// assert_eq!(format_rational(&simplest_between(&lo, &hi).unwrap()), "1/3");
/// ```
pub fn simplest_between(lo: &BigRational, hi: &BigRational) -> Option<BigRational> {
    if let (Some(a), Some(b), Some(c), Some(d)) = (
        lo.numer().to_i64(),
        lo.denom().to_i64(),
        hi.numer().to_i64(),
        hi.denom().to_i64(),
    ) {
        return simplest_between_i64(a, b, c, d);
    }
    if lo >= hi {
        return None;
    }
    if lo.is_negative() && hi.is_positive() {
        return Some(BigRational::zero());
    }
    if !hi.is_positive() {
        return Some(-simplest_open_nonnegative(&-hi, Some(&-lo)));
    }
    Some(simplest_open_nonnegative(lo, Some(hi)))
}

/// [`simplest_between`] for `lo = a/b` and `hi = c/d` (reduced, `b, d > 0`) in machine
/// integers: the same recursion, so the same (unique) rational, without big-integer steps.
fn simplest_between_i64(a: i64, b: i64, c: i64, d: i64) -> Option<BigRational> {
    let (a, b, c, d) = (i128::from(a), i128::from(b), i128::from(c), i128::from(d));
    if a * d >= c * b {
        return None;
    }
    let (p, q) = if a < 0 && c > 0 {
        (0, 1)
    } else if c <= 0 {
        let (p, q) = simplest_open_nonnegative_i128(-c, d, Some((-a, b)));
        (-p, q)
    } else {
        simplest_open_nonnegative_i128(a, b, Some((c, d)))
    };
    // Continued-fraction convergents are reduced, with positive denominators.
    Some(BigRational::new_raw(p.into(), q.into()))
}

/// [`simplest_open_nonnegative`] for `lo = a/b`, `hi = c/d` (`None`: +∞), `a >= 0`,
/// `b, d > 0`, entries below 2^63: every value in the recursion (the partial quotients'
/// remainders, and the convergents, which are at most the answer, itself at most the mediant
/// `(a + c) / (b + d)`) stays below 2^64, every product below 2^127.
fn simplest_open_nonnegative_i128(a: i128, b: i128, hi: Option<(i128, i128)>) -> (i128, i128) {
    let floor = a / b;
    let next = floor + 1;
    let Some((c, d)) = hi.filter(|&(c, d)| next * d >= c) else {
        return (next, 1);
    };
    // lo, hi in [floor, floor + 1]: continue with the reciprocals of the fractional parts.
    let (lo_frac, hi_frac) = (a - floor * b, c - floor * d);
    let new_hi = (lo_frac != 0).then_some((b, lo_frac));
    let (p, q) = simplest_open_nonnegative_i128(d, hi_frac, new_hi);
    // floor + 1 / (p / q)
    (floor * p + q, p)
}

/// The simplest rational in the closed interval `[lo, hi]`; `None` when `lo > hi`.
pub fn simplest_in_closed(lo: &BigRational, hi: &BigRational) -> Option<BigRational> {
    if lo > hi {
        return None;
    }
    if lo == hi {
        return Some(lo.clone());
    }
    let mut best = simplest_between(lo, hi).expect("lo < hi");
    for end in [lo, hi] {
        if simpler(end, &best) {
            best = end.clone();
        }
    }
    Some(best)
}

/// Number of bits in the numerator and denominator together: a size measure for candidate
/// coordinates (the solver prefers short ones).
pub fn bit_size(r: &BigRational) -> u64 {
    r.numer().bits() + r.denom().bits()
}

/// Greatest common divisor helper re-exported for callers that build homogeneous forms.
pub fn lcm(a: &BigInt, b: &BigInt) -> BigInt {
    a.lcm(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(s: &str) -> BigRational {
        parse_rational(s).unwrap()
    }

    #[test]
    fn parses_official_forms() {
        assert_eq!(q("4975"), BigRational::from_integer(4975.into()));
        assert_eq!(format_rational(&q("52383/10")), "52383/10");
        assert_eq!(format_rational(&q("2/-1")), "-2");
        assert_eq!(format_rational(&q("-7/3")), "-7/3");
        assert_eq!(format_rational(&q("  +000/5 ")), "0");
        assert_eq!(format_rational(&q("6/4")), "3/2");
        let big = "123456789012345678901234567890123456789";
        assert_eq!(format_rational(&q(big)), big);
    }

    #[test]
    fn machine_integer_reduction_matches_big_rationals() {
        let edge = [
            i128::MIN,
            i128::MIN + 1,
            -(1 << 100),
            -7,
            -1,
            0,
            1,
            6,
            1 << 100,
            i128::MAX,
        ];
        let small = (-12i128..=12).chain(edge);
        for p in small.clone() {
            for q in small.clone() {
                let expected = (q != 0).then(|| BigRational::new(p.into(), q.into()));
                let got = ratio_i128(p, q);
                assert_eq!(got, expected, "{p}/{q}");
                // Reduced with a positive denominator, like `BigRational::new`.
                if let Some(r) = got {
                    assert!(r.denom().is_positive(), "{p}/{q}");
                    assert!(r.numer().gcd(r.denom()).is_one(), "{p}/{q}");
                }
            }
        }
    }

    #[test]
    fn rejects_malformed() {
        assert_eq!(parse_rational(""), Err(ParseNumberError::Empty));
        assert_eq!(parse_rational("1/"), Err(ParseNumberError::Empty));
        assert_eq!(parse_rational("1/2/3"), Err(ParseNumberError::TwoSlashes));
        assert_eq!(
            parse_rational("5/0"),
            Err(ParseNumberError::ZeroDenominator)
        );
        assert_eq!(parse_rational("1.5"), Err(ParseNumberError::BadChar('.')));
        assert_eq!(parse_rational("1e3"), Err(ParseNumberError::BadChar('e')));
        assert_eq!(parse_rational("--1"), Err(ParseNumberError::BadChar('-')));
        let long = "9".repeat(MAX_DIGITS + 1);
        assert_eq!(
            parse_rational(&long),
            Err(ParseNumberError::TooLong(MAX_DIGITS + 1))
        );
    }

    proptest::proptest! {
        #[test]
        fn simplest_in_machine_integers_is_the_big_one(
            a in proptest::prelude::any::<i64>(), b in 1i64..=i64::MAX,
            c in proptest::prelude::any::<i64>(), d in 1i64..=i64::MAX,
            small in 0u32..62,
        ) {
            // Small and full-width entries, both orders, intervals around and beside zero.
            for (a, b, c, d) in [(a, b, c, d), (a >> small, b >> small, c >> small, d >> small)] {
                let (b, d) = (b.max(1), d.max(1));
                let (lo, hi) = (BigRational::new(a.into(), b.into()), BigRational::new(c.into(), d.into()));
                for (lo, hi) in [(&lo, &hi), (&hi, &lo)] {
                    let big = if lo >= hi {
                        None
                    } else if lo.is_negative() && hi.is_positive() {
                        Some(BigRational::zero())
                    } else if !hi.is_positive() {
                        Some(-simplest_open_nonnegative(&-hi, Some(&-lo)))
                    } else {
                        Some(simplest_open_nonnegative(lo, Some(hi)))
                    };
                    let got = simplest_between(lo, hi);
                    proptest::prop_assert_eq!(&got, &big);
                    if let Some(g) = got {
                        // Reduced with a positive denominator, as `BigRational::new` leaves it.
                        proptest::prop_assert_eq!(BigRational::new(g.numer().clone(), g.denom().clone()), g.clone());
                        proptest::prop_assert!(g.denom().is_positive());
                    }
                }
            }
        }
    }

    #[test]
    fn simplest_rational() {
        let s = |a: &str, b: &str| simplest_between(&q(a), &q(b)).map(|r| format_rational(&r));
        assert_eq!(s("0", "1").as_deref(), Some("1/2"));
        assert_eq!(s("1/3", "1/2").as_deref(), Some("2/5"));
        assert_eq!(s("-5/2", "-7/3").as_deref(), Some("-12/5"));
        assert_eq!(s("-1/2", "3").as_deref(), Some("0"));
        assert_eq!(s("3", "10").as_deref(), Some("4"));
        assert_eq!(s("-10", "-3").as_deref(), Some("-4"));
        assert_eq!(s("2", "2"), None);
        assert_eq!(
            format_rational(&simplest_in_closed(&q("1/3"), &q("1/2")).unwrap()),
            "1/2"
        );
    }

    #[test]
    fn simplest_is_inside_and_minimal_on_small_grid() {
        // Brute force: every fraction with denominator <= 6 in a small range.
        let fracs: Vec<BigRational> = (1..=6i64)
            .flat_map(|d| (-8..=8i64).map(move |n| BigRational::new(n.into(), d.into())))
            .collect();
        for lo in &fracs {
            for hi in &fracs {
                if lo >= hi {
                    continue;
                }
                let s = simplest_between(lo, hi).unwrap();
                assert!(lo < &s && &s < hi);
                for f in &fracs {
                    if lo < f && f < hi {
                        assert!(!simpler(f, &s), "{f} simpler than {s} in ({lo}, {hi})");
                    }
                }
            }
        }
    }
}
