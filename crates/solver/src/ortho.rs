//! Owns axis-parallel inputs: detection from the geometry, and Gwamegi's grid insertion
//! (second place, `slothetic/CG2025`): cast an axis-parallel ray from the obtuse vertex into
//! its triangle and put the point on the ray at the median coordinate of the triangle it
//! lands in, so Steiner points stay on the Hanan grid of the input.

use nonobtuse_cdt::{Cdt, TriId};
use nonobtuse_exact::{BigRational, Orientation, Point, orient};
use nonobtuse_model::Instance;

use crate::geom::strictly_inside;

/// Every boundary and constraint segment of the instance is horizontal or vertical.
pub fn is_axis_parallel(instance: &Instance) -> bool {
    let pts = &instance.points;
    let m = instance.boundary.len();
    let axis = |i: usize, j: usize| -> bool {
        match (pts.get(i), pts.get(j)) {
            (Some(a), Some(b)) => a.x() == b.x() || a.y() == b.y(),
            _ => false,
        }
    };
    m >= 3
        && (0..m).all(|k| axis(instance.boundary[k], instance.boundary[(k + 1) % m]))
        && instance.constraints.iter().all(|c| axis(c[0], c[1]))
}

/// The four axis directions.
const DIRS: [(i64, i64); 4] = [(1, 0), (0, 1), (-1, 0), (0, -1)];

/// Gwamegi's grid candidate for triangle `t`, obtuse at corner `k`.
pub fn grid_candidate(cdt: &Cdt, t: TriId, k: u8) -> Option<Point> {
    let tri = cdt.triangle(t);
    let k = k as usize;
    let q = cdt.point(tri[k]).clone();
    let r = cdt.point(tri[(k + 1) % 3]);
    let s = cdt.point(tri[(k + 2) % 3]);
    let one = BigRational::from_integer(1.into());
    let (dx, dy) = DIRS.into_iter().find(|&(dx, dy)| {
        let qd = Point::new(
            q.x() + BigRational::from_integer(dx.into()) * &one,
            q.y() + BigRational::from_integer(dy.into()) * &one,
        );
        orient(&q, r, &qd) == Orientation::CounterClockwise
            && orient(&q, &qd, s) == Orientation::CounterClockwise
    })?;
    let horizontal = dy == 0;
    let sign = if horizontal { dx } else { dy };
    // Coordinate along the ray (varying) and across it (fixed at q's value).
    let along = |p: &Point| -> BigRational {
        if horizontal {
            p.x().clone()
        } else {
            p.y().clone()
        }
    };
    let across = |p: &Point| -> BigRational {
        if horizontal {
            p.y().clone()
        } else {
            p.x().clone()
        }
    };
    let make = |a: BigRational| -> Point {
        if horizontal {
            Point::new(a, q.y().clone())
        } else {
            Point::new(q.x().clone(), a)
        }
    };
    let q_along = along(&q);
    let q_across = across(&q);
    let beyond = |a: &BigRational| -> bool { if sign > 0 { a > &q_along } else { a < &q_along } };
    let mut cur = t;
    for _ in 0..10_000 {
        let tv = cdt.triangle(cur);
        let p: Vec<&Point> = tv.iter().map(|&v| cdt.point(v)).collect();
        let mut al: Vec<BigRational> = p.iter().map(|x| along(x)).collect();
        al.sort();
        let cand = make(al[1].clone());
        if beyond(&al[1]) && strictly_inside(&cand, p[0], p[1], p[2]) {
            return Some(cand);
        }
        // Exit edge: the edge crossed by the ray farthest along it.
        let mut best: Option<(BigRational, u8)> = None;
        for i in 0..3u8 {
            let u = p[(i as usize + 1) % 3];
            let w = p[(i as usize + 2) % 3];
            let cu = across(u) - &q_across;
            let cw = across(w) - &q_across;
            let crosses = (cu <= BigRational::from_integer(0.into())
                && cw >= BigRational::from_integer(0.into()))
                || (cu >= BigRational::from_integer(0.into())
                    && cw <= BigRational::from_integer(0.into()));
            if !crosses || cu == cw {
                continue;
            }
            let au = along(u);
            let aw = along(w);
            // along coordinate of the crossing: au + (0 - cu) (aw - au) / (cw - cu)
            let a = &au + (-&cu) * (&aw - &au) / (&cw - &cu);
            if !beyond(&a) {
                continue;
            }
            let farther = match &best {
                None => true,
                Some((b, _)) => {
                    if sign > 0 {
                        &a > b
                    } else {
                        &a < b
                    }
                }
            };
            if farther {
                best = Some((a, i));
            }
        }
        let (a, i) = best?;
        let hit = make(a);
        if tv.iter().any(|&v| cdt.point(v) == &hit) {
            return None; // the ray runs through a vertex
        }
        match cdt.neighbor(cur, i) {
            Some(n) if !cdt.is_constrained(cur, i) && cdt.in_region(n) => cur = n,
            _ => return Some(hit),
        }
    }
    None
}
