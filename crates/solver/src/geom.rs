//! Candidate geometry on exact points: altitude feet, circumcentres, simple rationals near a
//! float position, the polygon-centre (fan) conditions of a Steiner point, and the 1-D feasible
//! intervals on a segment.
//!
//! Candidates are only *proposals*: the search inserts each one into the exact CDT on trial
//! and keeps it only if the exact result is good. Floats here steer the proposals; they never
//! decide geometry.

use nonobtuse_exact::{
    AngleClass, BigInt, BigRational, Orientation, Point, angle_at, number::simplest_in_closed,
    orient, simplest_between,
};
use num_traits::{Signed, Zero};

/// Candidates larger than this (bits of all numerators and denominators) are dropped unless
/// nothing else is available.
pub const MAX_CANDIDATE_BITS: u64 = 256;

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

/// `build()`s a snapped candidate only if its float position `approx` (when known) does not
/// already show more than `max_violations` clear fan violations over `pf` (see
/// [`clear_violations_f64`]): most snaps that fail are dropped before big-rational work.
pub(crate) fn screened(
    approx: Option<(f64, f64)>,
    pf: &[(f64, f64)],
    max_violations: usize,
    build: impl FnOnce() -> Option<Point>,
) -> Option<Point> {
    if let Some(a) = approx
        && clear_violations_f64(a, pf, 1e-9) > max_violations
    {
        return None;
    }
    build()
}

/// [`snap`] through [`screened`].
fn snap_if(x: f64, y: f64, r: f64, pf: &[(f64, f64)], max_violations: usize) -> Option<Point> {
    // The float value of what `snap` will build (when it takes the float path).
    let approx = |v: f64| simplest_f64(v - r, v + r).map(|(p, q)| p as f64 / q as f64);
    let a = approx(x).zip(approx(y));
    screened(a, pf, max_violations, || snap(x, y, r))
}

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

/// `p` is strictly inside the triangle abc (any orientation).
pub fn strictly_inside(p: &Point, a: &Point, b: &Point, c: &Point) -> bool {
    let o = orient(a, b, c);
    if o == Orientation::Collinear {
        return false;
    }
    orient(a, b, p) == o && orient(b, c, p) == o && orient(c, a, p) == o
}

/// Number of edges of the CCW polygon `poly` at which the fan from `x` fails the
/// polygon-centre conditions (a) x strictly left, (b) x in the perpendicular slab, (c) x
/// outside the open diametral disk (algorithms.md §2.3). Zero means the fan is valid and
/// non-obtuse.
pub fn fan_violations(x: &Point, poly: &[Point]) -> usize {
    let m = poly.len();
    (0..m)
        .filter(|&i| !fan_edge_ok(x, &poly[i], &poly[(i + 1) % m]))
        .count()
}

/// The three conditions for one polygon edge (p, q).
pub fn fan_edge_ok(x: &Point, p: &Point, q: &Point) -> bool {
    orient(p, q, x) == Orientation::CounterClockwise
        && angle_at(x, p, q) != AngleClass::Obtuse
        && angle_at(x, q, p) != AngleClass::Obtuse
        && angle_at(p, x, q) != AngleClass::Obtuse
}

fn sub(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    (a.0 - b.0, a.1 - b.1)
}
fn dot(a: (f64, f64), b: (f64, f64)) -> f64 {
    a.0 * b.0 + a.1 * b.1
}

/// How a fan-centre candidate is constructed (exactly) from the polygon.
#[derive(Clone, Copy)]
pub(crate) enum Recipe {
    /// Intersection of slab sides `i` and `j` (slab side `2e` passes through the start of
    /// edge `e`, `2e + 1` through its end).
    Lines(usize, usize),
    /// Second intersection of slab side `l` (through vertex `v`) with the diametral circle of
    /// the edge `(u, w)` through `v`.
    LineCircle(usize, usize, usize, usize),
    /// Foot of vertex `i` on the line of its two neighbours.
    Foot(usize),
}

/// Slab side `s` of the polygon as integers `(a, b, c)` of the line `a·x + b·y = c`: the
/// line through the start (even `s`) or end (odd `s`) of edge `s / 2`, normal to the edge.
fn slab_line(poly: &[Point], s: usize) -> (BigInt, BigInt, BigInt) {
    let m = poly.len();
    let e = s / 2;
    let (p, q) = (&poly[e], &poly[(e + 1) % m]);
    let at = if s.is_multiple_of(2) { p } else { q };
    let ((px, py, pw), (qx, qy, qw)) = (p.homogeneous(), q.homogeneous());
    let (ax, ay, aw) = at.homogeneous();
    let nx = qx * pw - px * qw;
    let ny = qy * pw - py * qw;
    let c = &nx * ax + &ny * ay;
    (nx * aw, ny * aw, c)
}

/// The exact point a recipe describes (homogeneous integer arithmetic, one reduction at
/// the end); `None` when it degenerates.
pub(crate) fn build_recipe(poly: &[Point], r: Recipe) -> Option<Point> {
    let m = poly.len();
    match r {
        Recipe::Lines(i, j) => {
            let (a1, b1, c1) = slab_line(poly, i);
            let (a2, b2, c2) = slab_line(poly, j);
            let det = &a1 * &b2 - &b1 * &a2;
            let x = &c1 * &b2 - &b1 * &c2;
            let y = &a1 * &c2 - &c1 * &a2;
            Point::from_homogeneous(x, y, det)
        }
        Recipe::LineCircle(s, v, u, w) => {
            // x = p + t·d on the circle with diameter uw, where p is on it too:
            // t = −((p − u) + (p − w))·d / |d|², the other root being t = 0.
            let (nx, ny, _) = slab_line(poly, s);
            let (dx, dy) = (-ny, nx);
            let dd = &dx * &dx + &dy * &dy;
            let ((px, py, pw), (ux, uy, uw), (wx, wy, ww)) = (
                poly[v].homogeneous(),
                poly[u].homogeneous(),
                poly[w].homogeneous(),
            );
            let uww = uw * ww;
            let k = pw * &uww;
            let gx = BigInt::from(2) * px * &uww - ux * pw * ww - wx * pw * uw;
            let gy = BigInt::from(2) * py * &uww - uy * pw * ww - wy * pw * uw;
            let gd = &gx * &dx + &gy * &dy;
            if gd.is_zero() || dd.is_zero() {
                return None;
            }
            let x = px * &uww * &dd - &gd * &dx;
            let y = py * &uww * &dd - &gd * &dy;
            Point::from_homogeneous(x, y, k * dd)
        }
        Recipe::Foot(i) => Point::foot(&poly[i], &poly[(i + m - 1) % m], &poly[(i + 1) % m]),
    }
}

/// Fan-condition violations of `x` over `poly` in floating point with a relative slack
/// `tol`: an edge passes if `x` is left of it by more than the slack and within the slack of
/// its slab and outside its diametral disk.
pub(crate) fn violations_f64(x: (f64, f64), poly: &[(f64, f64)], tol: f64) -> usize {
    violations_with(x, poly, tol, tol)
}

/// Edges that clearly fail the fan conditions at `x` (each test gets the slack `tol`):
/// a lower bound on the exact count, to drop candidates before building them exactly.
pub(crate) fn clear_violations_f64(x: (f64, f64), poly: &[(f64, f64)], tol: f64) -> usize {
    violations_with(x, poly, -tol, tol)
}

/// The fan test with the orientation threshold `cross_tol` and slack `dot_tol` (relative to
/// the squared edge length).
fn violations_with(x: (f64, f64), poly: &[(f64, f64)], cross_tol: f64, dot_tol: f64) -> usize {
    let m = poly.len();
    let mut bad = 0;
    for i in 0..m {
        let p = poly[i];
        let q = poly[(i + 1) % m];
        let e = sub(q, p);
        let l2 = dot(e, e);
        let (tc, td) = (cross_tol * l2, dot_tol * l2);
        let cross = e.0 * (x.1 - p.1) - e.1 * (x.0 - p.0);
        let ok = cross > tc
            && dot(sub(x, p), e) >= -td
            && dot(sub(x, q), (-e.0, -e.1)) >= -td
            && dot(sub(p, x), sub(q, x)) >= -td;
        if !ok {
            bad += 1;
        }
    }
    bad
}

/// The float positions of the rational vertices of a polygon's fan-centre arrangement (slab
/// sides pairwise, slab side with a diametral circle through its vertex, vertex feet on the
/// line of its neighbours), each with the recipe that builds it exactly. Shared by
/// [`polygon_center_candidates`] and the improver's hole filling, which snap differently.
pub(crate) fn center_recipes(pf: &[(f64, f64)]) -> Vec<(Recipe, (f64, f64))> {
    let m = pf.len();
    // slab side s: through vertex sv(s), normal = direction of its edge.
    let sv = |s: usize| {
        if s.is_multiple_of(2) {
            s / 2
        } else {
            (s / 2 + 1) % m
        }
    };
    let snormal = |s: usize| {
        let e = s / 2;
        sub(pf[(e + 1) % m], pf[e])
    };
    let mut recipes: Vec<(Recipe, (f64, f64))> = Vec::new();
    let ns = 2 * m;
    for i in 0..ns {
        for j in i + 1..ns {
            let (n1, n2) = (snormal(i), snormal(j));
            let (p1, p2) = (pf[sv(i)], pf[sv(j)]);
            let c1 = dot(n1, p1);
            let c2 = dot(n2, p2);
            let det = n1.0 * n2.1 - n1.1 * n2.0;
            if det.abs() <= 1e-12 * dot(n1, n1).sqrt() * dot(n2, n2).sqrt() {
                continue;
            }
            let x = (c1 * n2.1 - n1.1 * c2) / det;
            let y = (n1.0 * c2 - c1 * n2.0) / det;
            recipes.push((Recipe::Lines(i, j), (x, y)));
        }
    }
    for s in 0..ns {
        let v = sv(s);
        let n = snormal(s);
        let d = (-n.1, n.0);
        let d2 = dot(d, d);
        let prev = (v + m - 1) % m;
        let next = (v + 1) % m;
        for (u, w) in [(prev, v), (v, next)] {
            let sx = sub(pf[v], pf[u]);
            let sw = sub(pf[v], pf[w]);
            let t = -dot((sx.0 + sw.0, sx.1 + sw.1), d) / d2;
            if t.abs() > 1e-12 {
                recipes.push((
                    Recipe::LineCircle(s, v, u, w),
                    (pf[v].0 + t * d.0, pf[v].1 + t * d.1),
                ));
            }
        }
    }
    for i in 0..m {
        let a = pf[(i + m - 1) % m];
        let b = pf[(i + 1) % m];
        let e = sub(b, a);
        let t = dot(sub(pf[i], a), e) / dot(e, e);
        recipes.push((Recipe::Foot(i), (a.0 + t * e.0, a.1 + t * e.1)));
    }
    recipes
}

/// Candidates for a fan centre of the CCW polygon `poly` (algorithms.md §2.3): vertices of
/// the arrangement of slab sides and diametral circles that have rational coordinates
/// (pairwise intersections of slab sides, second intersections of a slab side through a
/// vertex with a diametral circle through that vertex, feet of each vertex on the line of its
/// neighbours), screened in floating point; the best `keep` are built exactly, each with its
/// exact number of fan violations, together with a simple rational snapped into the middle of
/// the best group. Sorted by (violations, bit size).
pub fn polygon_center_candidates(poly: &[Point], keep: usize) -> Vec<(usize, Point)> {
    let m = poly.len();
    if m < 3 {
        return Vec::new();
    }
    let pf: Vec<(f64, f64)> = poly.iter().map(|p| p.to_f64()).collect();
    let scale = poly_scale(poly);
    let recipes = center_recipes(&pf);
    let tol = 1e-9;
    let mut scored: Vec<(usize, usize)> = recipes
        .iter()
        .enumerate()
        .filter(|(_, (_, x))| x.0.is_finite() && x.1.is_finite())
        .map(|(k, (_, x))| (violations_f64(*x, &pf, tol), k))
        .collect();
    scored.sort();
    let Some(&(best, _)) = scored.first() else {
        return Vec::new();
    };
    let mut out: Vec<(usize, Point)> = Vec::new();
    // A simple point inside the best group's cell.
    let group: Vec<(f64, f64)> = scored
        .iter()
        .filter(|s| s.0 == best)
        .map(|s| recipes[s.1].1)
        .collect();
    if group.len() >= 2 {
        let k = group.len() as f64;
        let cx = group.iter().map(|p| p.0).sum::<f64>() / k;
        let cy = group.iter().map(|p| p.1).sum::<f64>() / k;
        for div in [20.0, 500.0] {
            if let Some(x) = snap_if(cx, cy, scale / div, &pf, best) {
                let v = fan_violations(&x, poly);
                if v <= best {
                    out.push((v, x));
                    break;
                }
            }
        }
    }
    for (rank, &(fv, k)) in scored.iter().take(keep).enumerate() {
        // A simple point next to the arrangement vertex (cheap, usually inside its cell).
        let (fx, fy) = recipes[k].1;
        if let Some(s) = snap_if(fx, fy, scale / 1000.0, &pf, fv)
            && !poly.contains(&s)
        {
            let v = fan_violations(&s, poly);
            if v <= fv {
                out.push((v, s));
                if rank >= 2 {
                    continue;
                }
            }
        }
        if rank >= 2 {
            continue;
        }
        // The exact vertex (right angles where the cell degenerates), for the best two.
        let x = build_recipe(poly, recipes[k].0);
        let Some(x) = x else {
            continue;
        };
        if poly.contains(&x) {
            continue;
        }
        out.push((fan_violations(&x, poly), x));
    }
    out.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.bit_size().cmp(&b.1.bit_size())));
    out.dedup_by(|a, b| a.1 == b.1);
    out
}

/// The shortest edge length of a polygon (f64), a local scale for snapping.
pub fn poly_scale(poly: &[Point]) -> f64 {
    let m = poly.len();
    (0..m)
        .map(|i| Point::distance2_f64(&poly[i], &poly[(i + 1) % m]).sqrt())
        .fold(f64::INFINITY, f64::min)
}

/// Points strictly inside the segment ab at which a fan over each chain would be non-obtuse,
/// as far as floats can tell: for every chain (a list of polygon edges (p, q) seen from the
/// segment, oriented so the segment is on their left), x(t) = a + t (b - a) must lie in each
/// edge's slab and outside its diametral disk. Returns simple rationals inside the feasible
/// t-intervals plus the exact feet of the chain vertices on ab (which bound such intervals).
pub fn segment_candidates(a: &Point, b: &Point, edges: &[(Point, Point)]) -> Vec<Point> {
    let af = a.to_f64();
    let bf = b.to_f64();
    let d = sub(bf, af);
    let d2 = dot(d, d);
    let mut out: Vec<Point> = Vec::new();
    if d2 <= 0.0 {
        return out;
    }
    // Feasible set as a sorted list of disjoint intervals within (0, 1).
    let mut feas: Vec<(f64, f64)> = vec![(0.0, 1.0)];
    let clip = |feas: &mut Vec<(f64, f64)>, lo: f64, hi: f64| {
        // keep only [lo, hi]
        let mut next = Vec::new();
        for &(l, h) in feas.iter() {
            let (l2, h2) = (l.max(lo), h.min(hi));
            if l2 <= h2 {
                next.push((l2, h2));
            }
        }
        *feas = next;
    };
    let cut = |feas: &mut Vec<(f64, f64)>, lo: f64, hi: f64| {
        // remove the open interval (lo, hi)
        let mut next = Vec::new();
        for &(l, h) in feas.iter() {
            if h <= lo || l >= hi {
                next.push((l, h));
                continue;
            }
            if l <= lo {
                next.push((l, lo));
            }
            if h >= hi {
                next.push((hi, h));
            }
        }
        *feas = next;
    };
    for (p, q) in edges {
        let pf = p.to_f64();
        let qf = q.to_f64();
        let e = sub(qf, pf);
        // (x - p)·e >= 0 and (x - q)·(-e) >= 0, with x = a + t d: linear in t.
        for (base, dir) in [(pf, e), (qf, (-e.0, -e.1))] {
            let c0 = dot(sub(af, base), dir);
            let c1 = dot(d, dir);
            if c1.abs() < 1e-300 {
                if c0 < 0.0 {
                    feas.clear();
                }
            } else if c1 > 0.0 {
                clip(&mut feas, -c0 / c1, f64::INFINITY);
            } else {
                clip(&mut feas, f64::NEG_INFINITY, -c0 / c1);
            }
        }
        // (p - x)·(q - x) >= 0: u·v - t d·(u+v) + t² |d|² >= 0, u = p - a, v = q - a.
        let u = sub(pf, af);
        let v = sub(qf, af);
        let bq = -dot(d, (u.0 + v.0, u.1 + v.1));
        let cq = dot(u, v);
        let disc = bq * bq - 4.0 * d2 * cq;
        if disc > 0.0 {
            let s = disc.sqrt();
            cut(&mut feas, (-bq - s) / (2.0 * d2), (-bq + s) / (2.0 * d2));
        }
    }
    for (lo, hi) in feas {
        let w = hi - lo;
        if w > 1e-9 {
            let m = w * 0.05;
            if let Some((p, q)) = simplest_f64(lo + m, hi - m)
                && let t = BigRational::new(p.into(), q.into())
                && t.is_positive()
                && t < BigRational::from_integer(1.into())
            {
                out.push(Point::lerp(a, b, &t));
            }
        }
    }
    for (p, q) in edges {
        for v in [p, q] {
            if let Some(f) = foot_inside(v, a, b) {
                out.push(f);
            }
        }
    }
    out.sort();
    out.dedup();
    out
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

    fn p(x: i64, y: i64) -> Point {
        Point::from_i64(x, y)
    }

    #[test]
    fn clear_float_violations_never_exceed_the_exact_count() {
        // The float pre-filter may only drop candidates that the exact test would reject:
        // on a lattice around a hexagon, including points on slab lines and diametral
        // circles (exact right angles), it never counts more violations than exact.
        let poly = [p(0, 0), p(8, 0), p(12, 6), p(8, 12), p(0, 12), p(-4, 6)];
        let pf: Vec<(f64, f64)> = poly.iter().map(|q| q.to_f64()).collect();
        let mut fewer = 0;
        for x in -8..=16 {
            for y in -4..=16 {
                let exact = fan_violations(&p(x, y), &poly);
                let clear = clear_violations_f64((x as f64, y as f64), &pf, 1e-9);
                assert!(clear <= exact, "({x}, {y}): float {clear} > exact {exact}");
                fewer += usize::from(clear < exact);
            }
        }
        // Points on an edge's line fail exactly (orientation zero) but not clearly.
        assert!(fewer > 0);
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

    /// Every recipe's exact point satisfies the equations that define it: on both slab
    /// sides; on the slab side and the diametral circle (a right angle); on the neighbours'
    /// line at a right angle.
    #[test]
    fn recipes_build_points_on_their_defining_curves() {
        let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
        let poly = vec![
            p(0, 0),
            Point::new(q(17, 2), q(-1, 3)),
            p(11, 6),
            Point::new(q(9, 4), q(29, 5)),
            p(-2, 3),
        ];
        let m = poly.len();
        let pf: Vec<(f64, f64)> = poly.iter().map(|x| x.to_f64()).collect();
        let dot =
            |u: (BigRational, BigRational), v: (BigRational, BigRational)| u.0 * v.0 + u.1 * v.1;
        let d = |a: &Point, b: &Point| (b.x() - a.x(), b.y() - a.y());
        // Slab side s: through vertex at(s), normal to edge s / 2.
        let on_side = |x: &Point, s: usize| {
            let e = s / 2;
            let at = if s.is_multiple_of(2) { e } else { (e + 1) % m };
            dot(d(&poly[at], x), d(&poly[e], &poly[(e + 1) % m])).is_zero()
        };
        let mut built = 0;
        for (r, approx) in center_recipes(&pf) {
            let Some(x) = build_recipe(&poly, r) else {
                continue;
            };
            built += 1;
            let (fx, fy) = x.to_f64();
            assert!(
                (fx - approx.0).abs() + (fy - approx.1).abs() < 1e-6,
                "float screen agrees"
            );
            match r {
                Recipe::Lines(i, j) => assert!(on_side(&x, i) && on_side(&x, j)),
                Recipe::LineCircle(s, _, u, w) => {
                    assert!(on_side(&x, s));
                    assert_eq!(angle_at(&poly[u], &x, &poly[w]), AngleClass::Right);
                }
                Recipe::Foot(i) => {
                    let (a, b) = (&poly[(i + m - 1) % m], &poly[(i + 1) % m]);
                    assert_eq!(orient(a, b, &x), Orientation::Collinear);
                    assert!(dot(d(&x, &poly[i]), d(a, b)).is_zero());
                }
            }
        }
        assert!(built > 2 * m, "most recipes are non-degenerate: {built}");
    }

    #[test]
    fn fan_conditions() {
        // Unit square: its centre is a valid fan centre (four right isosceles triangles).
        let sq = [p(0, 0), p(2, 0), p(2, 2), p(0, 2)];
        assert_eq!(fan_violations(&p(1, 1), &sq), 0);
        // A point near a corner makes obtuse angles.
        assert!(fan_violations(&Point::new(rq(1, 10), rq(1, 10)), &sq) > 0);
        let cands = polygon_center_candidates(&sq, 4);
        assert_eq!(cands[0].0, 0);
        assert_eq!(fan_violations(&cands[0].1, &sq), 0);
    }

    #[test]
    fn obtuse_quad_gets_a_centre() {
        // Triangle obtuse at q = (5, 1) over ab, plus the apex w below: the quad q a w b.
        let quad = [p(5, 1), p(0, 0), p(5, -6), p(10, 0)];
        // reorder CCW: a(0,0), w(5,-6), b(10,0), q(5,1)
        let ccw = [
            quad[1].clone(),
            quad[2].clone(),
            quad[3].clone(),
            quad[0].clone(),
        ];
        let cands = polygon_center_candidates(&ccw, 8);
        assert!(!cands.is_empty());
        for (v, x) in &cands {
            assert_eq!(*v, fan_violations(x, &ccw));
        }
    }

    fn rq(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn segment_interval_and_feet() {
        // Segment (0,0)-(10,0); a chain above it: (10,0)->(5,5)->(0,0) seen from below... use
        // the chain edges oriented with the segment on their left.
        let a = p(0, 0);
        let b = p(10, 0);
        let edges = vec![(p(10, 0), p(5, 5)), (p(5, 5), p(0, 0))];
        let c = segment_candidates(&a, &b, &edges);
        // The foot of (5,5) is (5,0): a fan from it over the chain is two right isosceles
        // triangles.
        assert!(c.contains(&p(5, 0)));
        let poly = [a.clone(), b.clone(), p(5, 5)];
        let _ = poly;
        for x in &c {
            assert!(x.y().is_zero());
        }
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
}
