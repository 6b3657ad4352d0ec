//! Owns the exact point constructions every candidate generator shares: altitude feet,
//! circumcentres, strict triangle containment, the simplest point on a segment, and the size
//! cap on candidate coordinates. Everything here is exact (rationals); float heuristics live
//! in [`crate::screen`] and [`crate::snap`].

use nonobtuse_exact::{BigInt, BigRational, Orientation, Point, orient, simplest_between};
use num_traits::Zero;

/// Candidates larger than this (bits of all numerators and denominators) are dropped unless
/// nothing else is available.
pub const MAX_CANDIDATE_BITS: u64 = 256;

/// The foot of `p` on the segment ab when it lies strictly inside the segment.
pub fn foot_inside(p: &Point, a: &Point, b: &Point) -> Option<Point> {
    Point::foot_inside_segment(p, a, b)
}

/// The exact circumcentre of a non-degenerate triangle.
///
/// In homogeneous integers, with b′ = (B − A)·Wa·Wb, c′ = (C − A)·Wa·Wc, K = b′ × c′,
/// |b′|² and |c′|²: x = (2K·Wb·Wc·Xa + c′y·|b′|²·Wc − b′y·|c′|²·Wb) / (2K·Wa·Wb·Wc), and y
/// likewise; one reduction at the end instead of one per rational operation.
pub fn circumcenter(a: &Point, b: &Point, c: &Point) -> Option<Point> {
    if let (Some(pa), Some(pb), Some(pc)) = (
        a.homogeneous_i64(),
        b.homogeneous_i64(),
        c.homogeneous_i64(),
    ) && let Some(r) = circumcenter_i128(pa, pb, pc)
    {
        return r;
    }
    let h = |p: &Point| {
        let (x, y, w) = p.homogeneous();
        [x.clone(), y.clone(), w.clone()]
    };
    let ([ax, ay, aw], [bx, by, bw], [cx, cy, cw]) = (h(a), h(b), h(c));
    let (bx, by) = (&bx * &aw - &ax * &bw, &by * &aw - &ay * &bw);
    let (cx, cy) = (&cx * &aw - &ax * &cw, &cy * &aw - &ay * &cw);
    let k = &bx * &cy - &by * &cx;
    if k.is_zero() {
        return None;
    }
    let (b2, c2) = (&bx * &bx + &by * &by, &cx * &cx + &cy * &cy);
    let k2 = BigInt::from(2) * k * &bw * &cw;
    let x = &k2 * &ax + &cy * &b2 * &cw - &by * &c2 * &bw;
    let y = &k2 * &ay + &bx * &c2 * &bw - &cx * &b2 * &cw;
    Point::from_homogeneous(x, y, k2 * aw)
}

/// [`circumcenter`] in checked `i128` arithmetic; `None` when an intermediate overflows
/// (then the big-integer path decides), else the same answer.
fn circumcenter_i128(
    [ax, ay, aw]: [i64; 3],
    [bx, by, bw]: [i64; 3],
    [cx, cy, cw]: [i64; 3],
) -> Option<Option<Point>> {
    let m = |p: i64, q: i64| i128::from(p) * i128::from(q);
    // Entries below 2^62: each difference of two products is below 2^125.
    let (bx, by) = (m(bx, aw) - m(ax, bw), m(by, aw) - m(ay, bw));
    let (cx, cy) = (m(cx, aw) - m(ax, cw), m(cy, aw) - m(ay, cw));
    let k = bx.checked_mul(cy)?.checked_sub(by.checked_mul(cx)?)?;
    if k == 0 {
        return Some(None);
    }
    let sq = |u: i128, v: i128| u.checked_mul(u)?.checked_add(v.checked_mul(v)?);
    let (b2, c2) = (sq(bx, by)?, sq(cx, cy)?);
    let (bw, cw, aw) = (i128::from(bw), i128::from(cw), i128::from(aw));
    let k2 = k.checked_mul(2)?.checked_mul(bw)?.checked_mul(cw)?;
    let term = |u: i128, s: i128, w: i128| u.checked_mul(s)?.checked_mul(w);
    let x = k2
        .checked_mul(i128::from(ax))?
        .checked_add(term(cy, b2, cw)?)?
        .checked_sub(term(by, c2, bw)?)?;
    let y = k2
        .checked_mul(i128::from(ay))?
        .checked_add(term(bx, c2, bw)?)?
        .checked_sub(term(cx, b2, cw)?)?;
    Some(Point::from_homogeneous_i128(x, y, k2.checked_mul(aw)?))
}

/// `p` is strictly inside the triangle abc (any orientation).
pub fn strictly_inside(p: &Point, a: &Point, b: &Point, c: &Point) -> bool {
    let o = orient(a, b, c);
    if o == Orientation::Collinear {
        return false;
    }
    orient(a, b, p) == o && orient(b, c, p) == o && orient(c, a, p) == o
}

/// The shortest edge length of a polygon (f64), a local scale for snapping.
pub fn poly_scale(poly: &[Point]) -> f64 {
    let m = poly.len();
    (0..m)
        .map(|i| Point::distance2_f64(&poly[i], &poly[(i + 1) % m]).sqrt())
        .fold(f64::INFINITY, f64::min)
}

/// The simplest point strictly inside segment ab (parameter in the open interval
/// `(lo, hi)` ⊂ (0, 1)).
pub fn simplest_on_segment(
    a: &Point,
    b: &Point,
    lo: &BigRational,
    hi: &BigRational,
) -> Option<Point> {
    let t = simplest_between(lo, hi)?;
    Some(Point::lerp(a, b, &t))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nonobtuse_exact::{AngleClass, angle_at};

    fn p(x: i64, y: i64) -> Point {
        Point::from_i64(x, y)
    }

    #[test]
    fn circumcenter_is_equidistant() {
        let (a, b, c) = (p(0, 0), p(7, 1), p(2, 5));
        let o = circumcenter(&a, &b, &c).unwrap();
        assert_eq!(Point::distance2(&o, &a), Point::distance2(&o, &b));
        assert_eq!(Point::distance2(&o, &a), Point::distance2(&o, &c));
        assert!(circumcenter(&p(0, 0), &p(1, 1), &p(2, 2)).is_none());
    }

    /// The rational formula (the definition the homogeneous stages must match).
    fn circumcenter_by_rationals(a: &Point, b: &Point, c: &Point) -> Option<Point> {
        let bx = b.x() - a.x();
        let by = b.y() - a.y();
        let cx = c.x() - a.x();
        let cy = c.y() - a.y();
        let d = (&bx * &cy - &by * &cx) * BigRational::from_integer(2.into());
        if d.is_zero() {
            return None;
        }
        let b2 = &bx * &bx + &by * &by;
        let c2 = &cx * &cx + &cy * &cy;
        let ux = (&cy * &b2 - &by * &c2) / &d;
        let uy = (&bx * &c2 - &cx * &b2) / &d;
        Some(Point::new(a.x() + ux, a.y() + uy))
    }

    #[test]
    fn circumcenters_match_the_rational_formula() {
        // Small integers (the i128 stage), short rationals (i128 or its overflow fallback),
        // long ones (big integers), and collinear triples.
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = |m: i64| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s % (2 * m as u64)) as i64 - m
        };
        let sizes = [20, 1 << 20, 1 << 31, 1 << 45, i64::MAX / 2];
        for i in 0..3000 {
            let (m, dm) = (sizes[i % 5], [1, 2, 12, 1 << 20, 1 << 40][i / 5 % 5]);
            let mut pt = || {
                let d = |v: i64| v.abs().max(1);
                Point::from_ratios(next(m), d(next(dm)), next(m), d(next(dm))).unwrap()
            };
            let (a, b) = (pt(), pt());
            let c = if i % 7 == 0 {
                Point::midpoint(&a, &b)
            } else {
                pt()
            };
            let want = circumcenter_by_rationals(&a, &b, &c);
            assert_eq!(circumcenter(&a, &b, &c), want, "{a:?} {b:?} {c:?}");
            assert_eq!(circumcenter(&c, &a, &b), want, "{a:?} {b:?} {c:?}");
        }
    }

    #[test]
    fn foot_gives_right_angle() {
        let (a, b, q) = (p(0, 0), p(10, 0), p(3, 2));
        let f = foot_inside(&q, &a, &b).unwrap();
        assert_eq!(angle_at(&q, &f, &a), AngleClass::Right);
        assert!(foot_inside(&p(-3, 2), &a, &b).is_none());
    }
}
