//! Owns the exact point constructions every candidate generator shares: altitude feet,
//! circumcentres, strict triangle containment, the simplest point on a segment, and the size
//! cap on candidate coordinates. Everything here is exact (rationals); float heuristics live
//! in [`crate::screen`] and [`crate::snap`].

use nonobtuse_exact::{BigRational, Orientation, Point, orient, simplest_between};
use num_traits::Zero;

/// Candidates larger than this (bits of all numerators and denominators) are dropped unless
/// nothing else is available.
pub const MAX_CANDIDATE_BITS: u64 = 256;

/// The foot of `p` on the segment ab when it lies strictly inside the segment.
pub fn foot_inside(p: &Point, a: &Point, b: &Point) -> Option<Point> {
    Point::foot_inside_segment(p, a, b)
}

/// The exact circumcentre of a non-degenerate triangle.
pub fn circumcenter(a: &Point, b: &Point, c: &Point) -> Option<Point> {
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

    #[test]
    fn foot_gives_right_angle() {
        let (a, b, q) = (p(0, 0), p(10, 0), p(3, 2));
        let f = foot_inside(&q, &a, &b).unwrap();
        assert_eq!(angle_at(&q, &f, &a), AngleClass::Right);
        assert!(foot_inside(&p(-3, 2), &a, &b).is_none());
    }
}
