//! Owns the floating-point pre-tests: cheap necessary conditions checked before any exact
//! construction, so that most failing candidates and moves cost no big-rational work. A
//! screen may only *drop* work that the exact test would reject anyway (or, for the
//! disk tests, that could not help); every acceptance is decided exactly by the kernel.
//!
//! **Error bounds.** Let u = 2^-53, M the largest coordinate magnitude involved, L the
//! length of the edge (p, q) under test and D ≥ L a bound on |x − p| and |x − q|. Every input
//! is the `f64` image of an exact rational (absolute error ≤ u·M), so each computed
//! difference is off by at most 2uM + u·D, each product of two differences by at most
//! 4uMD + 3uD², and each fan quantity (a cross or dot product: two products and a
//! subtraction) by at most E = 8u(MD + D²). The fan screens use a slack of `tol·L²` with
//! `tol = 1e-9`, which exceeds E whenever MD + D² < 1.1·10⁶·L² (for example M ≤ 10⁵·L with
//! x within 10 edge lengths). Under that condition:
//! - [`clear_violations_f64`] (orientation must *fail* by more than the slack) never counts
//!   a violation the exact test does not see: it is a lower bound on the exact count, so
//!   [`screened`] only drops candidates the exact count would reject;
//! - [`violations_f64`] (orientation must *pass* by more than the slack) may count extra
//!   violations at exact right angles; it only ranks candidates.
//!
//! Beyond that condition (tiny edges far from the origin) a screen may, rarely, drop a
//! candidate the exact test would have accepted: a lost proposal, never a wrong answer,
//! since nothing is accepted without the exact kernel. The disk tests ([`in_all_f`],
//! [`disks_meet`], [`two_cover`], [`segment_meets_all`]) compare squared distances with a
//! relative slack of 1e-6 on r², which covers the same error terms for M up to about 10⁸·r.
//! `tests::clear_float_violations_never_exceed_the_exact_count` checks the lower bound on a
//! lattice that includes exact right angles.

use nonobtuse_cdt::{Cdt, TriId};
use nonobtuse_exact::Point;

pub(crate) fn sub(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    (a.0 - b.0, a.1 - b.1)
}

pub(crate) fn dot(a: (f64, f64), b: (f64, f64)) -> f64 {
    a.0 * b.0 + a.1 * b.1
}

/// A disk as (f64 centre, squared radius).
pub(crate) type Disk = ((f64, f64), f64);

/// The circumcentre of the float triangle (o, p, q), with its offset from `o`; `None` when
/// the triangle is degenerate in floats. The constructor snaps near it, and
/// [`tri_disk`] gives the obtuse triangles' disks.
pub(crate) fn circumcentre_f64(
    o: (f64, f64),
    p: (f64, f64),
    q: (f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (bx, by) = (p.0 - o.0, p.1 - o.1);
    let (cx, cy) = (q.0 - o.0, q.1 - o.1);
    let d = 2.0 * (bx * cy - by * cx);
    if d == 0.0 || !d.is_finite() {
        return None;
    }
    let b2 = bx * bx + by * by;
    let c2 = cx * cx + cy * cy;
    let ux = (cy * b2 - by * c2) / d;
    let uy = (bx * c2 - cx * b2) / d;
    Some(((o.0 + ux, o.1 + uy), (ux, uy)))
}

/// The circumdisk of triangle `t` in floating point.
pub(crate) fn tri_disk(cdt: &Cdt, t: TriId) -> Option<Disk> {
    let [a, b, c] = cdt.triangle_points(t).map(|p| p.to_f64());
    let (centre, (ux, uy)) = circumcentre_f64(a, b, c)?;
    Some((centre, ux * ux + uy * uy))
}

/// Circumdisks (f64 centre and squared radius) of the obtuse region triangles.
pub(crate) fn obtuse_disks(cdt: &Cdt) -> Vec<Disk> {
    cdt.obtuse_triangles()
        .into_iter()
        .filter_map(|t| tri_disk(cdt, t))
        .collect()
}

/// `(x, y)` lies in every disk (closed, with the slack of [`in_all_disks`]).
pub(crate) fn in_all_f(x: (f64, f64), disks: &[Disk]) -> bool {
    disks
        .iter()
        .all(|&(c, r2)| (x.0 - c.0).powi(2) + (x.1 - c.1).powi(2) <= r2 * (1.0 + 1e-6))
}

/// `p` lies in every disk (closed, with a small relative slack).
pub(crate) fn in_all_disks(p: &Point, disks: &[Disk]) -> bool {
    in_all_f(p.to_f64(), disks)
}

/// Some point of the segment ab lies in every disk (floating point, with slack).
pub(crate) fn segment_meets_all(a: (f64, f64), b: (f64, f64), disks: &[Disk]) -> bool {
    let d = (b.0 - a.0, b.1 - a.1);
    let d2 = d.0 * d.0 + d.1 * d.1;
    if d2 <= 0.0 {
        return in_all_f(a, disks);
    }
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for &(c, r2) in disks {
        // |a + t d - c|^2 <= r2: t^2 d2 + 2 t (a-c)·d + |a-c|^2 - r2 <= 0.
        let w = (a.0 - c.0, a.1 - c.1);
        let bq = w.0 * d.0 + w.1 * d.1;
        let cq = w.0 * w.0 + w.1 * w.1 - r2 * (1.0 + 1e-6);
        let disc = bq * bq - d2 * cq;
        if disc < 0.0 {
            return false;
        }
        let s = disc.sqrt();
        let slack = 1e-9;
        lo = lo.max((-bq - s) / d2 - slack);
        hi = hi.min((-bq + s) / d2 + slack);
        if lo > hi {
            return false;
        }
    }
    true
}

/// Every two disks overlap (with a small relative slack): a necessary condition for one
/// point to lie in all of them.
pub(crate) fn disks_meet(disks: &[Disk]) -> bool {
    for (i, &(c1, r1)) in disks.iter().enumerate() {
        for &(c2, r2) in &disks[i + 1..] {
            let d = ((c1.0 - c2.0).powi(2) + (c1.1 - c2.1).powi(2)).sqrt();
            let (r1, r2) = (r1.sqrt(), r2.sqrt());
            if d > (r1 + r2) * (1.0 + 1e-6) {
                return false;
            }
        }
    }
    true
}

/// The disks split into two groups of pairwise overlapping disks (the complement of the
/// overlap graph is bipartite): a necessary condition for two points to meet every disk.
pub(crate) fn two_cover(disks: &[Disk]) -> bool {
    let n = disks.len();
    if n <= 2 {
        return true;
    }
    let meet = |i: usize, j: usize| {
        let ((c1, r1), (c2, r2)) = (disks[i], disks[j]);
        let d = ((c1.0 - c2.0).powi(2) + (c1.1 - c2.1).powi(2)).sqrt();
        d <= (r1.sqrt() + r2.sqrt()) * (1.0 + 1e-6)
    };
    let mut color = vec![0u8; n];
    for start in 0..n {
        if color[start] != 0 {
            continue;
        }
        color[start] = 1;
        let mut stack = vec![start];
        while let Some(i) = stack.pop() {
            for j in 0..n {
                if j == i || meet(i, j) {
                    continue;
                }
                if color[j] == 0 {
                    color[j] = 3 - color[i];
                    stack.push(j);
                } else if color[j] == color[i] {
                    return false;
                }
            }
        }
    }
    true
}

/// The fan conditions of [`geom::fan_edge_ok`] in floating point with a relative slack.
pub(crate) fn fan_edge_ok_f(x: (f64, f64), p: (f64, f64), q: (f64, f64), tol: f64) -> bool {
    let e = sub(q, p);
    let t = tol * dot(e, e);
    let cross = e.0 * (x.1 - p.1) - e.1 * (x.0 - p.0);
    cross > t
        && dot(sub(x, p), e) >= -t
        && dot(sub(x, q), (-e.0, -e.1)) >= -t
        && dot(sub(p, x), sub(q, x)) >= -t
}

/// The float foot of `q` on the line ab.
pub(crate) fn foot_f(q: (f64, f64), a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    let e = (b.0 - a.0, b.1 - a.1);
    let l2 = e.0 * e.0 + e.1 * e.1;
    if l2 <= 0.0 {
        return a;
    }
    let t = ((q.0 - a.0) * e.0 + (q.1 - a.1) * e.1) / l2;
    (a.0 + t * e.0, a.1 + t * e.1)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::candidates::center::fan_violations;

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
    fn two_cover_needs_two_groups_of_overlapping_disks() {
        let unit = |x: f64, y: f64| ((x, y), 1.0);
        // Two separated pairs: two points suffice.
        assert!(two_cover(&[
            unit(0.0, 0.0),
            unit(1.0, 0.0),
            unit(10.0, 0.0),
            unit(11.0, 0.0)
        ]));
        // Three pairwise far-apart disks: no two points meet all three.
        assert!(!two_cover(&[
            unit(0.0, 0.0),
            unit(10.0, 0.0),
            unit(20.0, 0.0)
        ]));
        assert!(two_cover(&[unit(0.0, 0.0), unit(10.0, 0.0)]));
        assert!(disks_meet(&[unit(0.0, 0.0), unit(1.5, 0.0)]));
        assert!(!disks_meet(&[unit(0.0, 0.0), unit(2.5, 0.0)]));
    }
}
