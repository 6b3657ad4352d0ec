//! Owns simple rationals near float positions: the simplest fraction in an interval
//! (continued fractions in floating point) and snapping a float point to a simple exact one.
//!
//! One search serves both phases: [`simplest_f64`] runs the continued-fraction recursion in
//! floats, and [`simple_near`] falls back to the exact simplest rational between the
//! interval's float ends when the float search gives up (numbers beyond i128 or 10^15
//! partial quotients). [`snap`] and [`inner_point`] build on it; [`snap_if`] screens a snap
//! by its float preview before building it.
//!
//! Results are exact rationals; they lie in the requested interval only up to float
//! rounding, so every user checks what it builds exactly.

use nonobtuse_exact::number::{ratio_i128, simplest_in_closed};
use nonobtuse_exact::{BigRational, Point};

use crate::geom::strictly_inside;
use crate::screen::screened;

/// A rational from an f64 (exact value of the float); `None` for NaN/infinite.
pub fn rat(f: f64) -> Option<BigRational> {
    if f.is_finite() {
        BigRational::from_float(f)
    } else {
        None
    }
}

/// The simplest rational in `[lo, hi]` (smallest denominator), found by continued fractions
/// in floating point; `None` if the interval is empty or the numbers get too large. The
/// result is exact; it lies in the interval up to float rounding (callers check exactly).
pub fn simplest_f64(lo: f64, hi: f64) -> Option<(i128, i128)> {
    match simplest_f64_in::<i64>(lo, hi) {
        Ok(r) => r.map(|(p, q)| (p.into(), q.into())),
        Err(Overflow) => simplest_f64_in::<i128>(lo, hi).ok().flatten(),
    }
}

/// [`simplest_f64`] when its convergents fit `i64`: `Err` when they do not.
fn simplest_f64_i64(lo: f64, hi: f64) -> Result<Option<(i64, i64)>, Overflow> {
    simplest_f64_in::<i64>(lo, hi)
}

/// A convergent left the integer type.
struct Overflow;

/// The continued-fraction search of [`simplest_f64`] with convergents in `T`: `i64` first,
/// because on wasm32 every `i128` product is a library call, and `i128` when that overflows
/// (the float recursion is the same, so the answer is too).
fn simplest_f64_in<T>(lo: f64, hi: f64) -> Result<Option<(T, T)>, Overflow>
where
    T: num_traits::PrimInt + num_traits::Signed + num_traits::NumCast,
{
    if !(lo.is_finite() && hi.is_finite()) || lo > hi {
        return Ok(None);
    }
    if lo <= 0.0 && hi >= 0.0 {
        return Ok(Some((T::zero(), T::one())));
    }
    if hi < 0.0 {
        return Ok(simplest_f64_in::<T>(-hi, -lo)?.map(|(p, q)| (-p, q)));
    }
    // 0 < lo <= hi. Convergents h/k of the continued fraction.
    let (mut lo, mut hi) = (lo, hi);
    let (mut h0, mut h1) = (T::zero(), T::one());
    let (mut k0, mut k1) = (T::one(), T::zero());
    let step = |a: T, x1: T, x0: T| a.checked_mul(&x1)?.checked_add(&x0);
    for _ in 0..64 {
        let f = lo.floor();
        let a = if lo == f {
            f
        } else if f + 1.0 <= hi {
            f + 1.0
        } else {
            f
        };
        if a > 1e15 {
            return Ok(None);
        }
        // 0 <= a <= 10^15 is an integer: exact in both types.
        let ai: T = num_traits::cast(a).ok_or(Overflow)?;
        let h2 = step(ai, h1, h0).ok_or(Overflow)?;
        let k2 = step(ai, k1, k0).ok_or(Overflow)?;
        (h0, h1, k0, k1) = (h1, h2, k1, k2);
        if a != f || lo == f {
            return Ok(Some((h1, k1)));
        }
        // a = floor(lo) = floor(hi): recurse on the reciprocals of the fractional parts.
        let (nlo, nhi) = (1.0 / (hi - f), 1.0 / (lo - f));
        if !(nlo.is_finite() && nhi.is_finite()) {
            return Ok(Some((h1, k1)));
        }
        (lo, hi) = (nlo, nhi);
    }
    Ok(None)
}

/// The simplest rational in `[v - r, v + r]` (r > 0).
pub fn simple_near(v: f64, r: f64) -> Option<BigRational> {
    if let Some((p, q)) = simplest_f64(v - r, v + r) {
        return ratio_i128(p, q);
    }
    let lo = rat(v - r)?;
    let hi = rat(v + r)?;
    simplest_in_closed(&lo, &hi)
}

/// The simplest point in the box of half-width `r` around `(x, y)`.
pub fn snap(x: f64, y: f64, r: f64) -> Option<Point> {
    if r.is_nan() || r <= 0.0 || !r.is_finite() {
        return None;
    }
    // Usually both fractions are short: build the point from machine integers (no big
    // rationals); `simple_near` would start with the same float search.
    let short = |v: f64| simplest_f64_i64(v - r, v + r).ok().flatten();
    if let (Some((xn, xd)), Some((yn, yd))) = (short(x), short(y)) {
        return Point::from_ratios(xn, xd, yn, yd);
    }
    Some(Point::new(simple_near(x, r)?, simple_near(y, r)?))
}

/// [`snap`] through [`screened`].
pub(crate) fn snap_if(
    x: f64,
    y: f64,
    r: f64,
    pf: &[(f64, f64)],
    max_violations: usize,
) -> Option<Point> {
    // The float value of what `snap` will build (when it takes the float path).
    // From i64 when it fits: the same correctly rounded conversions, and `i128 → f64` is a
    // library call on wasm32.
    let approx = |v: f64| match simplest_f64_i64(v - r, v + r) {
        Ok(s) => s.map(|(p, q)| p as f64 / q as f64),
        Err(Overflow) => simplest_f64(v - r, v + r).map(|(p, q)| p as f64 / q as f64),
    };
    let a = approx(x).zip(approx(y));
    screened(a, pf, max_violations, || snap(x, y, r))
}

/// The centroid of a triangle, snapped to a simple rational strictly inside it (falls back to
/// the exact centroid).
pub fn inner_point(a: &Point, b: &Point, c: &Point) -> Point {
    let (ax, ay) = a.to_f64();
    let (bx, by) = b.to_f64();
    let (cx, cy) = c.to_f64();
    let gx = (ax + bx + cx) / 3.0;
    let gy = (ay + by + cy) / 3.0;
    let scale = [
        Point::distance2_f64(a, b),
        Point::distance2_f64(b, c),
        Point::distance2_f64(c, a),
    ]
    .iter()
    .fold(f64::INFINITY, |m, v| m.min(v.sqrt()));
    for div in [20.0, 200.0, 2000.0] {
        if let Some(p) = snap(gx, gy, scale / div)
            && strictly_inside(&p, a, b, c)
        {
            return p;
        }
    }
    let three = BigRational::from_integer(3.into());
    Point::new(
        (a.x() + b.x() + c.x()) / &three,
        (a.y() + b.y() + c.y()) / &three,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_traits::Zero;

    fn p(x: i64, y: i64) -> Point {
        Point::from_i64(x, y)
    }

    #[test]
    fn simplest_f64_matches_exact() {
        for (lo, hi) in [
            (0.31, 0.35),
            (2.5, 2.6),
            (-2.5, -2.3),
            (3.0, 3.0),
            (0.0001, 0.0002),
        ] {
            let (p, q) = simplest_f64(lo, hi).unwrap();
            let f = p as f64 / q as f64;
            assert!(
                f >= lo - 1e-12 && f <= hi + 1e-12,
                "{p}/{q} not in [{lo}, {hi}]"
            );
            let exact = simplest_in_closed(&rat(lo).unwrap(), &rat(hi).unwrap()).unwrap();
            assert!(exact.denom() <= &BigRational::new(q.into(), 1.into()).to_integer());
        }
        assert_eq!(simplest_f64(0.31, 0.35), Some((1, 3)));
        assert!(simplest_f64(2.0, 1.0).is_none());
    }

    #[test]
    fn snapping_is_simple_and_close() {
        let s = snap(3.17, -2.73, 0.01).unwrap();
        let (x, y) = s.to_f64();
        assert!((x - 3.17).abs() <= 0.01 && (y + 2.73).abs() <= 0.01);
        assert!(s.bit_size() < 30);
        let c = inner_point(&p(0, 0), &p(9, 0), &p(0, 9));
        assert!(strictly_inside(&c, &p(0, 0), &p(9, 0), &p(0, 9)));
    }

    #[test]
    fn snap_takes_the_same_point_on_its_short_path() {
        // The machine-integer construction must give exactly the point of the two simplest
        // rationals, also where one coordinate's float search gives up.
        let mut s = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for i in 0..4000 {
            let scale = [1e-3, 1.0, 1e4, 1e9, 1e15][i % 5];
            let (x, y) = ((next() - 0.5) * scale, (next() - 0.5) * scale);
            let r = [1e-9, 1e-4, 0.01, 0.5, f64::EPSILON][i / 5 % 5] * scale.max(1.0);
            // The i64 stage (or its fallback) agrees with the search in i128 alone.
            let wide = |v: f64| simplest_f64_in::<i128>(v - r, v + r).ok().flatten();
            assert_eq!(simplest_f64(x - r, x + r), wide(x), "{x} {r}");
            let slow = simple_near(x, r)
                .zip(simple_near(y, r))
                .map(|(a, b)| Point::new(a, b));
            let fast = snap(x, y, r);
            assert_eq!(fast, slow, "{x} {y} {r}");
            if let (Some(f), Some(s)) = (&fast, &slow) {
                assert_eq!(f.bit_size(), s.bit_size());
                assert_eq!(f.to_f64(), s.to_f64());
            }
        }
        let (v, r) = (1.0 + 2.0 * f64::EPSILON, f64::EPSILON);
        assert_eq!(
            snap(v, 0.25, r),
            Some(Point::new(
                simple_near(v, r).unwrap(),
                simple_near(0.25, r).unwrap()
            ))
        );
    }

    #[test]
    fn simple_near_is_close_and_simple() {
        for (v, r) in [
            (3.17, 0.01),
            (-2.73, 0.01),
            (0.3333, 0.001),
            (1234.5678, 0.5),
            (-0.004, 0.01),
            (1e-7, 1e-9),
            (2.0, 1e-12),
        ] {
            let x = simple_near(v, r).unwrap();
            let f = num_traits::ToPrimitive::to_f64(&x).unwrap();
            assert!((f - v).abs() <= r * 1.000001, "{v} {r}: {x}");
        }
        assert_eq!(
            simple_near(0.3333, 0.001).unwrap(),
            BigRational::new(1.into(), 3.into())
        );
        assert_eq!(simple_near(-0.004, 0.01).unwrap(), BigRational::zero());
        assert_eq!(
            simple_near(1234.5678, 0.5).unwrap(),
            BigRational::from_integer(1235.into())
        );
        // Where the float search gives up (a partial quotient beyond 10^15: an interval
        // just above an integer), the exact fallback still finds a rational inside.
        let (v, r) = (1.0 + 2.0 * f64::EPSILON, f64::EPSILON);
        let (lo, hi) = (v - r, v + r);
        assert!(simplest_f64(lo, hi).is_none());
        let x = simple_near(v, r).unwrap();
        let f = num_traits::ToPrimitive::to_f64(&x).unwrap();
        assert!(f >= lo && f <= hi, "{x}");
    }
}
