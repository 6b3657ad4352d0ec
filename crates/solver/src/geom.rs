//! Owns the exact point constructions every candidate generator shares: altitude feet,
//! circumcentres, strict triangle containment, the simplest point on a segment, and the size
//! cap on candidate coordinates. Everything here is exact (rationals); float heuristics live
//! in [`crate::screen`] and [`crate::snap`].

use nonobtuse_exact::staged::{self, Formula, Int};
use nonobtuse_exact::{BigRational, Orientation, Point, orient, simplest_between};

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
/// likewise; one reduction at the end instead of one per rational operation, in the
/// narrowest integers that provably hold it ([`staged`]).
pub fn circumcenter(a: &Point, b: &Point, c: &Point) -> Option<Point> {
    let pts = [a, b, c];
    // K = 0 (collinear) makes W = 0, and then there is no point.
    staged::evaluate(&Circumcentre, staged::homogeneous_small(&pts), || {
        staged::homogeneous_big(&pts)
    })
    .point(0, 1, 2)
}

/// [`circumcenter`]'s formula: inputs `[Xa, Ya, Wa, Xb, Yb, Wb, Xc, Yc, Wc]`, outputs
/// `[X, Y, W]`.
struct Circumcentre;
impl Formula<9, 3> for Circumcentre {
    fn eval<T: Int>(&self, [ax, ay, aw, bx, by, bw, cx, cy, cw]: [T; 9]) -> [T; 3] {
        let (bx, by) = (
            bx * aw.clone() - ax.clone() * bw.clone(),
            by * aw.clone() - ay.clone() * bw.clone(),
        );
        let (cx, cy) = (
            cx * aw.clone() - ax.clone() * cw.clone(),
            cy * aw.clone() - ay.clone() * cw.clone(),
        );
        let k = bx.clone() * cy.clone() - by.clone() * cx.clone();
        let b2 = bx.clone() * bx.clone() + by.clone() * by.clone();
        let c2 = cx.clone() * cx.clone() + cy.clone() * cy.clone();
        let k2 = T::from(2) * k * bw.clone() * cw.clone();
        let x = k2.clone() * ax + cy * b2.clone() * cw.clone() - by * c2.clone() * bw.clone();
        let y = k2.clone() * ay + bx * c2 * bw - cx * b2 * cw;
        [x, y, k2 * aw]
    }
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
    use num_traits::Zero;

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
