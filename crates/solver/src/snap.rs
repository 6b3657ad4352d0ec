//! Owns simple rationals near float positions: the simplest fraction in an interval
//! (continued fractions in floating point) and snapping a float point to a simple exact one.
//!
//! Two flavours exist because the constructor and the improver grew them separately and
//! their corner cases differ (merging them changes the search's output, so it is a measured
//! follow-up, not part of a refactor):
//! - [`simplest_f64`] / [`simple_near`] / [`snap`]: when the float search gives up, fall back
//!   to the exact simplest rational between the interval's float ends (used by Phase A);
//! - [`fast_simple_near`] / [`fast_snap`]: when the float search gives up, use the float
//!   itself (used by Phase B, polish and hole filling, where a failed snap is just dropped).
//!
//! Results are exact rationals; they lie in the requested interval only up to float
//! rounding, so every user checks what it builds exactly.

use nonobtuse_exact::{BigRational, Point, number::simplest_in_closed};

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
    if !(lo.is_finite() && hi.is_finite()) || lo > hi {
        return None;
    }
    if lo <= 0.0 && hi >= 0.0 {
        return Some((0, 1));
    }
    if hi < 0.0 {
        return simplest_f64(-hi, -lo).map(|(p, q)| (-p, q));
    }
    // 0 < lo <= hi. Convergents h/k of the continued fraction.
    let (mut lo, mut hi) = (lo, hi);
    let (mut h0, mut h1): (i128, i128) = (0, 1);
    let (mut k0, mut k1): (i128, i128) = (1, 0);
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
            return None;
        }
        let ai = a as i128;
        let h2 = ai.checked_mul(h1)?.checked_add(h0)?;
        let k2 = ai.checked_mul(k1)?.checked_add(k0)?;
        (h0, h1, k0, k1) = (h1, h2, k1, k2);
        if a != f || lo == f {
            return Some((h1, k1));
        }
        // a = floor(lo) = floor(hi): recurse on the reciprocals of the fractional parts.
        let (nlo, nhi) = (1.0 / (hi - f), 1.0 / (lo - f));
        if !(nlo.is_finite() && nhi.is_finite()) {
            return Some((h1, k1));
        }
        (lo, hi) = (nlo, nhi);
    }
    None
}

/// The simplest rational in `[v - r, v + r]` (r > 0).
pub fn simple_near(v: f64, r: f64) -> Option<BigRational> {
    if let Some((p, q)) = simplest_f64(v - r, v + r) {
        return Some(BigRational::new(p.into(), q.into()));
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
    let approx = |v: f64| simplest_f64(v - r, v + r).map(|(p, q)| p as f64 / q as f64);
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

// ------------------------------------------------------------------ the float-fallback flavour

/// The simplest fraction `p/q` in the closed interval `[lo, hi]` (0 <= lo <= hi), by the
/// continued-fraction recursion in floating point. `None` when the recursion gets too deep
/// or the numbers too large.
pub(crate) fn fast_simplest_f64(lo: f64, hi: f64, depth: u32) -> Option<(i128, i128)> {
    if depth > 40 || !lo.is_finite() || !hi.is_finite() || hi > 1e15 {
        return None;
    }
    let fl = lo.floor();
    if fl == lo {
        return Some((fl as i128, 1));
    }
    if fl + 1.0 <= hi {
        return Some((fl as i128 + 1, 1));
    }
    // lo, hi in (fl, fl + 1): fl + 1 / x with x in [1/(hi - fl), 1/(lo - fl)].
    let (p, q) = fast_simplest_f64(1.0 / (hi - fl), 1.0 / (lo - fl), depth + 1)?;
    let num = (fl as i128).checked_mul(p)?.checked_add(q)?;
    if num.unsigned_abs() > 1 << 100 || p.unsigned_abs() > 1 << 100 {
        return None;
    }
    Some((num, p))
}

/// The simple rational near `v` that [`fast_simple_near`] builds, as numerator and
/// denominator (`None` inside: no simple one found, the caller falls back to `v` itself).
fn fast_simple_parts(v: f64, r: f64) -> Option<Option<(i128, i128)>> {
    if !v.is_finite() || !r.is_finite() || r <= 0.0 {
        return None;
    }
    let (lo, hi) = (v - r, v + r);
    let (neg, lo, hi) = if hi < 0.0 {
        (true, -hi, -lo)
    } else if lo <= 0.0 {
        return Some(Some((0, 1)));
    } else {
        (false, lo, hi)
    };
    Some(match fast_simplest_f64(lo, hi, 0) {
        Some((p, q)) if q != 0 => Some((if neg { -p } else { p }, q)),
        _ => None,
    })
}

/// A simple rational within about `r` of `v` (floating-point search, so the bound is only
/// approximate; the result is exact and is checked by whoever uses it). Much cheaper than
/// the exact search over the float's full binary expansion.
pub fn fast_simple_near(v: f64, r: f64) -> Option<BigRational> {
    match fast_simple_parts(v, r)? {
        Some((p, q)) => Some(BigRational::new(p.into(), q.into())),
        None => BigRational::from_float(v),
    }
}

/// [`fast_simple_near`] in floating point, to test a snap before building it exactly.
fn fast_simple_f64(v: f64, r: f64) -> Option<f64> {
    Some(match fast_simple_parts(v, r)? {
        Some((p, q)) => p as f64 / q as f64,
        None => v,
    })
}

/// The simple point in the box of half-width `r` around `(x, y)` (see [`fast_simple_near`]).
pub fn fast_snap(x: f64, y: f64, r: f64) -> Option<Point> {
    Some(Point::new(fast_simple_near(x, r)?, fast_simple_near(y, r)?))
}

/// [`fast_snap`] through [`screened`].
pub(crate) fn fast_snap_if(
    x: f64,
    y: f64,
    r: f64,
    pf: &[(f64, f64)],
    max_violations: usize,
) -> Option<Point> {
    let approx = (fast_simple_f64(x, r)?, fast_simple_f64(y, r)?);
    screened(Some(approx), pf, max_violations, || fast_snap(x, y, r))
}

/// A simple point strictly inside the triangle abc, near its centroid (exact centroid as a
/// fallback).
pub(crate) fn fast_inner_point(a: &Point, b: &Point, c: &Point) -> Point {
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
        if let Some(p) = fast_snap(gx, gy, scale / div)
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
    fn fast_simple_near_is_close_and_simple() {
        for (v, r) in [
            (3.17, 0.01),
            (-2.73, 0.01),
            (0.3333, 0.001),
            (1234.5678, 0.5),
            (-0.004, 0.01),
            (1e-7, 1e-9),
            (2.0, 1e-12),
        ] {
            let x = fast_simple_near(v, r).unwrap();
            let f = num_traits::ToPrimitive::to_f64(&x).unwrap();
            assert!((f - v).abs() <= r * 1.000001, "{v} {r}: {x}");
        }
        assert_eq!(
            fast_simple_near(0.3333, 0.001).unwrap(),
            BigRational::new(1.into(), 3.into())
        );
        assert_eq!(fast_simple_near(-0.004, 0.01).unwrap(), BigRational::zero());
        assert_eq!(
            fast_simple_near(1234.5678, 0.5).unwrap(),
            BigRational::from_integer(1235.into())
        );
        // The exact search agrees on simple cases.
        let s = simple_near(3.17, 0.01).unwrap();
        assert_eq!(fast_simple_near(3.17, 0.01).unwrap(), s);
    }
}
