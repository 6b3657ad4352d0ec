//! Owns points on a constrained segment: parameters t of x(t) = a + t (b − a) at which a
//! fan over a chain of polygon edges is non-obtuse (each edge's slab and the outside of its
//! diametral disk are intervals in t), turned into simple rationals, plus the exact feet of
//! the chain vertices (where an interval degenerates to a right angle). One generator,
//! [`segment_candidates`], serves both phases; a [`SegmentEffort`] says how much it screens.

use nonobtuse_exact::{BigRational, Point};
use num_traits::{One, Signed};

use crate::geom::foot_inside;
use crate::screen::{Disk, dot, fan_edge_ok_f, in_all_f, segment_meets_all, sub};
use crate::snap::simplest_f64;

/// How much a [`segment_candidates`] call screens (the values per phase are written once in
/// [`crate::strategy`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SegmentEffort {
    /// Build a chain vertex's exact foot on ab only when its float position lies strictly
    /// inside the segment, in every disk of `need` and violates at most one fan condition
    /// (repairs, where failed proposals are the cost); otherwise every foot strictly inside
    /// ab is built (construction).
    pub screen_feet: bool,
}

/// Points strictly inside the segment ab at which a fan over `chain` would be non-obtuse, as
/// far as floats can tell: `chain` lists polygon edges (p, q) seen from the segment, oriented
/// so the segment is on their left, and x(t) = a + t (b − a) must lie in each edge's slab and
/// outside its diametral disk, and in every disk of `need` (empty: no disk). Each feasible
/// t-interval gives one simple rational; the exact feet of the chain vertices on ab (which
/// bound such intervals: right angles) are added as `effort` says. Sorted, no duplicates.
pub(crate) fn segment_candidates(
    a: &Point,
    b: &Point,
    chain: &[(Point, Point)],
    need: &[Disk],
    effort: &SegmentEffort,
) -> Vec<Point> {
    let (af, bf) = (a.to_f64(), b.to_f64());
    let d = sub(bf, af);
    let d2 = dot(d, d);
    let mut out: Vec<Point> = Vec::new();
    if d2 <= 0.0 || !segment_meets_all(af, bf, need) {
        return out;
    }
    let cf: Vec<((f64, f64), (f64, f64))> = chain
        .iter()
        .map(|(p, q)| (p.to_f64(), q.to_f64()))
        .collect();
    // Feasible parameters as sorted disjoint closed intervals within [0, 1].
    let mut feas: Vec<(f64, f64)> = vec![(0.0, 1.0)];
    fn clip(feas: &mut Vec<(f64, f64)>, lo: f64, hi: f64) {
        feas.retain_mut(|iv| {
            iv.0 = iv.0.max(lo);
            iv.1 = iv.1.min(hi);
            iv.0 <= iv.1
        });
    }
    fn cut(feas: &mut Vec<(f64, f64)>, lo: f64, hi: f64) {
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
    }
    for &(c, r2) in need {
        let w = sub(af, c);
        let bq = dot(w, d);
        let cq = dot(w, w) - r2 * (1.0 + 1e-6);
        let disc = bq * bq - d2 * cq;
        if disc < 0.0 {
            return out;
        }
        let sq = disc.sqrt();
        clip(&mut feas, (-bq - sq) / d2, (-bq + sq) / d2);
    }
    for &(pf, qf) in &cf {
        let e = sub(qf, pf);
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
        let u = sub(pf, af);
        let v = sub(qf, af);
        let bq = -dot(d, (u.0 + v.0, u.1 + v.1));
        let cq = dot(u, v);
        let disc = bq * bq - 4.0 * d2 * cq;
        if disc > 0.0 {
            let sq = disc.sqrt();
            cut(&mut feas, (-bq - sq) / (2.0 * d2), (-bq + sq) / (2.0 * d2));
        }
    }
    for &(lo, hi) in &feas {
        let w = hi - lo;
        if w > 1e-9 {
            let m = w * 0.05;
            if let Some((p, q)) = simplest_f64(lo + m, hi - m)
                && q != 0
                && let t = BigRational::new(p.into(), q.into())
                && t.is_positive()
                && t < BigRational::one()
            {
                out.push(Point::lerp(a, b, &t));
            }
        }
    }
    // Exact feet (right angles where an interval degenerates to a point).
    if !effort.screen_feet {
        for (p, q) in chain {
            for v in [p, q] {
                if let Some(f) = foot_inside(v, a, b) {
                    out.push(f);
                }
            }
        }
    } else {
        let pts: Vec<(f64, f64)> = cf
            .iter()
            .map(|e| e.0)
            .chain(cf.iter().map(|e| e.1))
            .collect();
        let chain_pts: Vec<&Point> = chain
            .iter()
            .map(|e| &e.0)
            .chain(chain.iter().map(|e| &e.1))
            .collect();
        let mut done: Vec<usize> = Vec::new();
        for (i, &vf) in pts.iter().enumerate() {
            let t = dot(sub(vf, af), d) / d2;
            if !(t > 0.0 && t < 1.0) {
                continue;
            }
            let x = (af.0 + t * d.0, af.1 + t * d.1);
            if !in_all_f(x, need) {
                continue;
            }
            let bad = cf
                .iter()
                .filter(|&&(p, q)| !fan_edge_ok_f(x, p, q, 1e-9))
                .count();
            if bad > 1 || done.iter().any(|&j| chain_pts[j] == chain_pts[i]) {
                continue;
            }
            done.push(i);
            if let Some(f) = foot_inside(chain_pts[i], a, b) {
                out.push(f);
            }
        }
    }
    out.sort();
    out.dedup();
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::strategy::{CONSTRUCTION_CANDIDATES, REPAIR_CANDIDATES};
    use nonobtuse_exact::{SegmentPosition, on_segment};

    const REPAIR: SegmentEffort = REPAIR_CANDIDATES.segment;
    use num_traits::Zero;

    fn p(x: i64, y: i64) -> Point {
        Point::from_i64(x, y)
    }

    #[test]
    fn segment_interval_and_feet() {
        // Segment (0,0)-(10,0); a chain above it: (10,0)->(5,5)->(0,0) seen from below... use
        // the chain edges oriented with the segment on their left.
        let a = p(0, 0);
        let b = p(10, 0);
        let edges = vec![(p(10, 0), p(5, 5)), (p(5, 5), p(0, 0))];
        let c = segment_candidates(&a, &b, &edges, &[], &CONSTRUCTION_CANDIDATES.segment);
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
    fn segment_candidates_lie_inside_the_segment_and_the_needed_disks() {
        let (a, b) = (Point::from_i64(0, 0), Point::from_i64(10, 0));
        // Chain above the segment (segment on the left of each edge): 10,0 -> 5,5 -> 0,0.
        let chain = vec![
            (Point::from_i64(10, 0), Point::from_i64(5, 5)),
            (Point::from_i64(5, 5), Point::from_i64(0, 0)),
        ];
        let c = segment_candidates(&a, &b, &chain, &[], &REPAIR);
        // The foot of the apex gives two right isosceles triangles.
        assert!(c.contains(&Point::from_i64(5, 0)));
        for x in &c {
            assert_eq!(on_segment(x, &a, &b), SegmentPosition::Interior);
        }
        // A needed disk around (2, 0) of radius 1 excludes the foot at (5, 0).
        let need = [((2.0, 0.0), 1.0)];
        for x in segment_candidates(&a, &b, &chain, &need, &REPAIR) {
            let (fx, fy) = x.to_f64();
            assert!((fx - 2.0).powi(2) + fy * fy <= 1.0 + 1e-6, "{x}");
        }
        // A needed disk away from the segment leaves nothing.
        assert!(segment_candidates(&a, &b, &chain, &[((5.0, 20.0), 1.0)], &REPAIR).is_empty());
    }
}
