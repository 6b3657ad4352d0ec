//! Exact geometric predicates with a floating-point filter.
//!
//! Each predicate tries three stages, cheapest first:
//! 1. f64 on the cached approximations, accepted only when the result exceeds a forward
//!    error bound (coordinates carry a relative error of at most 2^-53 from rounding, and
//!    every operation adds one more rounding; the constants below over-approximate both);
//! 2. `i128` when every point is a small integer, or (orient, angle) when every point's
//!    homogeneous form has entries below 2^31 (short rationals, most Steiner points); the
//!    angle (dot-product sign) also for entries below 2^62: exact `i128` differences, a float
//!    filter on them, 256-bit products for what it cannot decide;
//! 3. big integers on the homogeneous form (`x = X/W`, `y = Y/W`, `W > 0`).

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use crate::point::Point;

/// Unit round-off, doubled for safety margin on the conversion from rationals.
const EPS: f64 = f64::EPSILON; // 2^-52

/// Which side of the directed line a→b a point c is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Orientation {
    /// c is to the right of a→b.
    Clockwise,
    /// a, b and c are on one line.
    Collinear,
    /// c is to the left of a→b.
    CounterClockwise,
}

/// The class of the angle at a corner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AngleClass {
    /// Less than 90°.
    Acute,
    /// Exactly 90°.
    Right,
    /// More than 90° (the dot product of the two edge vectors is negative).
    Obtuse,
}

/// Where a point is with respect to a circle (or a closed disk).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CircleSide {
    /// Strictly inside.
    Inside,
    /// On the circle.
    On,
    /// Strictly outside.
    Outside,
}

/// Where a point is with respect to a segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SegmentPosition {
    /// Not on the closed segment.
    Off,
    /// Equal to one of the endpoints.
    Endpoint,
    /// In the relative interior of the segment.
    Interior,
}

/// How two closed segments meet.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SegmentIntersection {
    /// They have no point in common.
    None,
    /// Their relative interiors cross at one point that is an endpoint of neither.
    Proper(Point),
    /// They meet in exactly one point that is an endpoint of at least one of them.
    Touch(Point),
    /// They are collinear and share a piece of positive length.
    Overlap,
}

/// Where a point is with respect to a simple polygon.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PolygonPosition {
    /// In the open interior.
    Inside,
    /// On an edge or a vertex.
    Boundary,
    /// In the open exterior.
    Outside,
}

fn sign_f64(det: f64, bound: f64) -> Option<i8> {
    if !bound.is_finite() {
        return None;
    }
    if det > bound {
        Some(1)
    } else if det < -bound {
        Some(-1)
    } else {
        None
    }
}

fn sign_i128(v: i128) -> i8 {
    v.signum() as i8
}

fn sign_big(v: &BigInt) -> i8 {
    if v.is_positive() {
        1
    } else if v.is_negative() {
        -1
    } else {
        0
    }
}

fn det3(m: [[&BigInt; 3]; 3]) -> BigInt {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

/// [`det3`] for entries below 2^31 in magnitude: every 2×2 minor fits i64, every term is
/// below 2^94.
fn det3_small(m: [[i64; 3]; 3]) -> i128 {
    let minor = |r: usize, c1: usize, c2: usize| {
        i128::from(m[1][c1] * m[2][c2] - m[1][c2] * m[2][c1]) * i128::from(m[0][r])
    };
    minor(0, 1, 2) - minor(1, 0, 2) + minor(2, 0, 1)
}

/// `a · b` as the 256-bit `(high, low)` pair, from four 64×64-bit products.
fn mul_wide(a: u128, b: u128) -> (u128, u128) {
    const LOW: u128 = u64::MAX as u128;
    let (a1, a0) = (a >> 64, a & LOW);
    let (b1, b0) = (b >> 64, b & LOW);
    // a·b = hh·2^128 + (lh + hl)·2^64 + ll; a carry out of lh + hl is worth 2^192.
    let (ll, lh, hl, hh) = (a0 * b0, a0 * b1, a1 * b0, a1 * b1);
    let (mid, carry_mid) = lh.overflowing_add(hl);
    let (lo, carry_lo) = ll.overflowing_add(mid << 64);
    let hi = hh + (mid >> 64) + (u128::from(carry_mid) << 64) + u128::from(carry_lo);
    (hi, lo)
}

/// Sign of `p·q + r·s` for `|p|, |q|, |r|, |s| < 2^126`, exactly.
///
/// Filter: each `i128 → f64` conversion has relative error at most u = 2^-53, and the two
/// products and the sum add one rounding each, so the float value differs from the exact one
/// by at most ((1+u)^4 − 1)/((1−u)^4) · M < 5u·M, where M is the float sum of the two
/// products' magnitudes (no overflow: |products| < 2^252; no underflow: integers). The
/// threshold 4·EPS·M = 8u·M covers that; below it (exact zeros: right angles) the products
/// are compared as 256-bit magnitudes.
fn sum_of_products_sign(p: i128, q: i128, r: i128, s: i128) -> i8 {
    let (fp, fr) = ((p as f64) * (q as f64), (r as f64) * (s as f64));
    if let Some(sign) = sign_f64(fp + fr, 4.0 * EPS * (fp.abs() + fr.abs())) {
        return sign;
    }
    let (s1, s2) = (p.signum() * q.signum(), r.signum() * s.signum());
    if s1 == 0 || s1 == s2 {
        return s2 as i8;
    }
    if s2 == 0 {
        return s1 as i8;
    }
    // Opposite signs: the larger magnitude wins.
    let m1 = mul_wide(p.unsigned_abs(), q.unsigned_abs());
    let m2 = mul_wide(r.unsigned_abs(), s.unsigned_abs());
    match m1.cmp(&m2) {
        std::cmp::Ordering::Greater => s1 as i8,
        std::cmp::Ordering::Less => s2 as i8,
        std::cmp::Ordering::Equal => 0,
    }
}

/// Sign of the cross product (b − a) × (c − a).
fn orient_sign(a: &Point, b: &Point, c: &Point) -> i8 {
    if a.filter_ok() && b.filter_ok() && c.filter_ok() {
        let [ax, ay] = a.approx;
        let [bx, by] = b.approx;
        let [cx, cy] = c.approx;
        let det = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
        let mag = (bx.abs() + ax.abs()) * (cy.abs() + ay.abs())
            + (by.abs() + ay.abs()) * (cx.abs() + ax.abs());
        if let Some(s) = sign_f64(det, 16.0 * EPS * mag) {
            return s;
        }
    }
    if let (Some([ax, ay]), Some([bx, by]), Some([cx, cy])) = (a.small(), b.small(), c.small()) {
        let (ax, ay, bx, by, cx, cy) = (
            ax as i128, ay as i128, bx as i128, by as i128, cx as i128, cy as i128,
        );
        return sign_i128((bx - ax) * (cy - ay) - (by - ay) * (cx - ax));
    }
    if let (Some(pa), Some(pb), Some(pc)) = (a.hsmall(), b.hsmall(), c.hsmall()) {
        return sign_i128(det3_small([pa, pb, pc]));
    }
    sign_big(&det3([
        [a.hx(), a.hy(), a.hw()],
        [b.hx(), b.hy(), b.hw()],
        [c.hx(), c.hy(), c.hw()],
    ]))
}

/// Orientation of the triple (a, b, c).
pub fn orient(a: &Point, b: &Point, c: &Point) -> Orientation {
    match orient_sign(a, b, c) {
        1 => Orientation::CounterClockwise,
        -1 => Orientation::Clockwise,
        _ => Orientation::Collinear,
    }
}

/// Sign of (a − b) · (c − b).
fn dot_sign(a: &Point, b: &Point, c: &Point) -> i8 {
    if a.filter_ok() && b.filter_ok() && c.filter_ok() {
        let [ax, ay] = a.approx;
        let [bx, by] = b.approx;
        let [cx, cy] = c.approx;
        let det = (ax - bx) * (cx - bx) + (ay - by) * (cy - by);
        let mag = (ax.abs() + bx.abs()) * (cx.abs() + bx.abs())
            + (ay.abs() + by.abs()) * (cy.abs() + by.abs());
        if let Some(s) = sign_f64(det, 16.0 * EPS * mag) {
            return s;
        }
    }
    if let (Some([ax, ay]), Some([bx, by]), Some([cx, cy])) = (a.small(), b.small(), c.small()) {
        let (ax, ay, bx, by, cx, cy) = (
            ax as i128, ay as i128, bx as i128, by as i128, cx as i128, cy as i128,
        );
        return sign_i128((ax - bx) * (cx - bx) + (ay - by) * (cy - by));
    }
    if let (Some([ax, ay, aw]), Some([bx, by, bw]), Some([cx, cy, cw])) =
        (a.hsmall(), b.hsmall(), c.hsmall())
    {
        // Entries below 2^31: each difference of products fits i64, each product of two
        // differences is below 2^126.
        let (ux, uy) = (ax * bw - bx * aw, ay * bw - by * aw);
        let (vx, vy) = (cx * bw - bx * cw, cy * bw - by * cw);
        return sign_i128(ux as i128 * vx as i128 + uy as i128 * vy as i128);
    }
    if let (Some([ax, ay, aw]), Some([bx, by, bw]), Some([cx, cy, cw])) =
        (a.hmid(), b.hmid(), c.hmid())
    {
        // Entries below 2^62: each difference of products is below 2^125, exact in i128.
        let m = |p: i64, q: i64| i128::from(p) * i128::from(q);
        let (ux, uy) = (m(ax, bw) - m(bx, aw), m(ay, bw) - m(by, aw));
        let (vx, vy) = (m(cx, bw) - m(bx, cw), m(cy, bw) - m(by, cw));
        return sum_of_products_sign(ux, vx, uy, vy);
    }
    let ux = a.hx() * b.hw() - b.hx() * a.hw();
    let uy = a.hy() * b.hw() - b.hy() * a.hw();
    let vx = c.hx() * b.hw() - b.hx() * c.hw();
    let vy = c.hy() * b.hw() - b.hy() * c.hw();
    sign_big(&(ux * vx + uy * vy))
}

/// The class of the angle at `b` in the corner a–b–c.
///
/// Right angles are exact: `(a − b)·(c − b) = 0`. If `a` or `c` equals `b` the dot product is
/// zero and the result is `Right`; callers check degenerate triangles with [`orient`].
pub fn angle_at(a: &Point, b: &Point, c: &Point) -> AngleClass {
    match dot_sign(a, b, c) {
        1 => AngleClass::Acute,
        -1 => AngleClass::Obtuse,
        _ => AngleClass::Right,
    }
}

/// Where `x` is with respect to the closed disk that has segment ab as a diameter (Thales):
/// `Inside` exactly when the angle a–x–b is obtuse.
pub fn diametral_side(a: &Point, b: &Point, x: &Point) -> CircleSide {
    match dot_sign(a, x, b) {
        1 => CircleSide::Outside,
        -1 => CircleSide::Inside,
        _ => CircleSide::On,
    }
}

const INCIRCLE_SMALL: i64 = 1 << 28;

/// Sign of the lifted determinant; positive iff d is inside the circle of CCW (a, b, c).
fn incircle_sign(a: &Point, b: &Point, c: &Point, d: &Point) -> i8 {
    if a.filter_ok() && b.filter_ok() && c.filter_ok() && d.filter_ok() {
        let [dx, dy] = d.approx;
        let (adx, ady) = (a.approx[0] - dx, a.approx[1] - dy);
        let (bdx, bdy) = (b.approx[0] - dx, b.approx[1] - dy);
        let (cdx, cdy) = (c.approx[0] - dx, c.approx[1] - dy);
        let alift = adx * adx + ady * ady;
        let blift = bdx * bdx + bdy * bdy;
        let clift = cdx * cdx + cdy * cdy;
        let det = adx * (bdy * clift - cdy * blift) - ady * (bdx * clift - cdx * blift)
            + alift * (bdx * cdy - cdx * bdy);
        let m = |p: &Point| (p.approx[0].abs() + dx.abs(), p.approx[1].abs() + dy.abs());
        let (amx, amy) = m(a);
        let (bmx, bmy) = m(b);
        let (cmx, cmy) = m(c);
        let (al, bl, cl) = (
            amx * amx + amy * amy,
            bmx * bmx + bmy * bmy,
            cmx * cmx + cmy * cmy,
        );
        let perm = amx * (bmy * cl + cmy * bl)
            + amy * (bmx * cl + cmx * bl)
            + al * (bmx * cmy + cmx * bmy);
        if let Some(s) = sign_f64(det, 64.0 * EPS * perm) {
            return s;
        }
    }
    if let (Some(pa), Some(pb), Some(pc), Some(pd)) = (a.small(), b.small(), c.small(), d.small())
        && [pa, pb, pc, pd]
            .iter()
            .all(|p| p[0].abs() < INCIRCLE_SMALL && p[1].abs() < INCIRCLE_SMALL)
    {
        let rel = |p: [i64; 2]| ((p[0] - pd[0]) as i128, (p[1] - pd[1]) as i128);
        let (adx, ady) = rel(pa);
        let (bdx, bdy) = rel(pb);
        let (cdx, cdy) = rel(pc);
        let alift = adx * adx + ady * ady;
        let blift = bdx * bdx + bdy * bdy;
        let clift = cdx * cdx + cdy * cdy;
        let det = adx * (bdy * clift - cdy * blift) - ady * (bdx * clift - cdx * blift)
            + alift * (bdx * cdy - cdx * bdy);
        return sign_i128(det);
    }
    // Homogeneous rows relative to d, each scaled by its positive squared denominator.
    let row = |p: &Point| {
        let nx = p.hx() * d.hw() - d.hx() * p.hw();
        let ny = p.hy() * d.hw() - d.hy() * p.hw();
        let den = p.hw() * d.hw();
        let lift = &nx * &nx + &ny * &ny;
        [nx * &den, ny * den, lift]
    };
    let (ra, rb, rc) = (row(a), row(b), row(c));
    sign_big(&det3([
        [&ra[0], &ra[1], &ra[2]],
        [&rb[0], &rb[1], &rb[2]],
        [&rc[0], &rc[1], &rc[2]],
    ]))
}

/// Where `d` is with respect to the circle through `a`, `b`, `c` (in either orientation).
/// If a, b, c are collinear there is no circle and the result is `On`.
pub fn incircle(a: &Point, b: &Point, c: &Point, d: &Point) -> CircleSide {
    let s = incircle_sign(a, b, c, d) * orient_sign(a, b, c);
    match s {
        1 => CircleSide::Inside,
        -1 => CircleSide::Outside,
        _ => CircleSide::On,
    }
}

/// Where `p` is with respect to the closed segment ab (`a != b`).
pub fn on_segment(p: &Point, a: &Point, b: &Point) -> SegmentPosition {
    if p == a || p == b {
        return SegmentPosition::Endpoint;
    }
    if orient_sign(a, b, p) != 0 {
        return SegmentPosition::Off;
    }
    // Collinear: inside iff the angle at p between a and b is a straight angle.
    if dot_sign(a, p, b) < 0 {
        SegmentPosition::Interior
    } else {
        SegmentPosition::Off
    }
}

/// How the closed segments ab and cd meet (both of positive length).
pub fn segment_intersection(a: &Point, b: &Point, c: &Point, d: &Point) -> SegmentIntersection {
    let o1 = orient_sign(a, b, c);
    let o2 = orient_sign(a, b, d);
    let o3 = orient_sign(c, d, a);
    let o4 = orient_sign(c, d, b);
    if o1 == 0 && o2 == 0 {
        // Collinear: along a line the lexicographic order is monotone.
        let (lo1, hi1) = if a < b { (a, b) } else { (b, a) };
        let (lo2, hi2) = if c < d { (c, d) } else { (d, c) };
        let lo = lo1.max(lo2);
        let hi = hi1.min(hi2);
        return match lo.cmp(hi) {
            std::cmp::Ordering::Less => SegmentIntersection::Overlap,
            std::cmp::Ordering::Equal => SegmentIntersection::Touch(lo.clone()),
            std::cmp::Ordering::Greater => SegmentIntersection::None,
        };
    }
    if o1 * o2 > 0 || o3 * o4 > 0 {
        return SegmentIntersection::None;
    }
    for (o, p) in [(o1, c), (o2, d), (o3, a), (o4, b)] {
        if o == 0 {
            return SegmentIntersection::Touch(p.clone());
        }
    }
    // a + t (b − a) with t = ((c − a) × (d − c)) / ((b − a) × (d − c)).
    let cross =
        |ux: &BigRational, uy: &BigRational, vx: &BigRational, vy: &BigRational| ux * vy - uy * vx;
    let (bax, bay) = (b.x() - a.x(), b.y() - a.y());
    let (dcx, dcy) = (d.x() - c.x(), d.y() - c.y());
    let (cax, cay) = (c.x() - a.x(), c.y() - a.y());
    let t = cross(&cax, &cay, &dcx, &dcy) / cross(&bax, &bay, &dcx, &dcy);
    SegmentIntersection::Proper(Point::lerp(a, b, &t))
}

/// Where `p` is with respect to the simple polygon `poly` (either orientation).
pub fn point_in_polygon(p: &Point, poly: &[Point]) -> PolygonPosition {
    let mut winding = 0i64;
    for i in 0..poly.len() {
        let u = &poly[i];
        let v = &poly[(i + 1) % poly.len()];
        if u != v && on_segment(p, u, v) != SegmentPosition::Off {
            return PolygonPosition::Boundary;
        }
        if u.y() <= p.y() {
            if v.y() > p.y() && orient_sign(u, v, p) > 0 {
                winding += 1;
            }
        } else if v.y() <= p.y() && orient_sign(u, v, p) < 0 {
            winding -= 1;
        }
    }
    if winding != 0 {
        PolygonPosition::Inside
    } else {
        PolygonPosition::Outside
    }
}

/// Twice the signed area of a polygon (positive when counter-clockwise), exactly: the sum of
/// the cross products of consecutive vertices. Terms between integer vertices are summed as
/// integers (`i128` while small) and only the others as fractions, since every fraction
/// addition costs a gcd; the value is the same.
pub fn polygon_area2(poly: &[Point]) -> BigRational {
    let n = poly.len();
    let mut small: i128 = 0;
    let mut int = BigInt::zero();
    let mut frac = BigRational::zero();
    for i in 0..n {
        let (u, v) = (&poly[i], &poly[(i + 1) % n]);
        if let (Some([ux, uy]), Some([vx, vy])) = (u.small(), v.small()) {
            // |coordinates| < 2^61, so |term| < 2^123.
            let term = ux as i128 * vy as i128 - uy as i128 * vx as i128;
            small = small.checked_add(term).unwrap_or_else(|| {
                int += small;
                term
            });
        } else {
            let cross = u.hx() * v.hy() - v.hx() * u.hy();
            if u.hw().is_one() && v.hw().is_one() {
                int += cross;
            } else {
                frac += BigRational::new(cross, u.hw() * v.hw());
            }
        }
    }
    frac + BigRational::from_integer(int + small)
}

#[cfg(test)]
mod tests;
