//! Float bounding boxes to find candidate pairs quickly; exact predicates decide afterwards.
//!
//! Boxes are widened so that they always contain the exact geometry, even though the float
//! approximations of rational coordinates are rounded: a pair that is *not* reported provably
//! does not meet, and every reported pair is then decided with exact predicates.

use std::ops::ControlFlow;

use nonobtuse_exact::{Orientation, Point, PolygonPosition, SegmentPosition, on_segment, orient};

/// An axis-aligned box `[min_x, max_x] × [min_y, max_y]` in f64 that contains the exact object.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// Smallest x.
    pub min_x: f64,
    /// Smallest y.
    pub min_y: f64,
    /// Largest x.
    pub max_x: f64,
    /// Largest y.
    pub max_y: f64,
}

/// Relative widening; f64 conversion of a rational errs by at most 2^-52 relative.
const REL: f64 = 1e-12;

fn widen(lo: f64, hi: f64) -> (f64, f64) {
    if !lo.is_finite() || !hi.is_finite() {
        // Overflowed or NaN approximations: fall back to an unbounded range (always tested).
        return (f64::NEG_INFINITY, f64::INFINITY);
    }
    let m = lo.abs().max(hi.abs()) * REL + f64::MIN_POSITIVE * 1e10;
    (lo - m, hi + m)
}

impl Aabb {
    /// The box of a point.
    pub fn of_point(p: &Point) -> Aabb {
        let (x, y) = p.to_f64();
        let (min_x, max_x) = widen(x, x);
        let (min_y, max_y) = widen(y, y);
        Aabb {
            min_x,
            min_y,
            max_x,
            max_y,
        }
    }

    /// The box of the segment `ab`.
    pub fn of_segment(a: &Point, b: &Point) -> Aabb {
        let (ax, ay) = a.to_f64();
        let (bx, by) = b.to_f64();
        let (min_x, max_x) = widen(ax.min(bx), ax.max(bx));
        let (min_y, max_y) = widen(ay.min(by), ay.max(by));
        Aabb {
            min_x,
            min_y,
            max_x,
            max_y,
        }
    }

    /// The boxes intersect (closed boxes).
    pub fn overlaps(&self, other: &Aabb) -> bool {
        self.min_x <= other.max_x
            && other.min_x <= self.max_x
            && self.min_y <= other.max_y
            && other.min_y <= self.max_y
    }
}

/// All pairs `(i, j)` with `i < j` whose boxes overlap, in ascending order.
///
/// A sweep over x (sort by `min_x`, keep the boxes still open) instead of all pairs: a
/// triangulation's edges are short, so few boxes are open at any x.
pub fn overlapping_pairs(boxes: &[Aabb]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for_each_overlapping_pair(boxes, |i, j| {
        out.push((i, j));
        ControlFlow::Continue(())
    });
    out.sort_unstable();
    out
}

/// Calls `visit(i, j)` (with `i < j`) for every pair of overlapping boxes, in a deterministic
/// order, until it returns `Break`. Uses no memory per pair, so callers can cap the work on
/// pathological input.
pub fn for_each_overlapping_pair(
    boxes: &[Aabb],
    mut visit: impl FnMut(usize, usize) -> ControlFlow<()>,
) {
    let mut order: Vec<usize> = (0..boxes.len()).collect();
    order.sort_by(|&i, &j| boxes[i].min_x.total_cmp(&boxes[j].min_x).then(i.cmp(&j)));
    let mut active: Vec<usize> = Vec::new();
    for &i in &order {
        let b = &boxes[i];
        let mut k = 0;
        while k < active.len() {
            let j = active[k];
            if boxes[j].max_x < b.min_x {
                active.swap_remove(k);
                continue;
            }
            if boxes[j].overlaps(b) && visit(i.min(j), i.max(j)).is_break() {
                return;
            }
            k += 1;
        }
        active.push(i);
    }
}

/// All pairs `(i, j)` with `a[i]` overlapping `b[j]`, in ascending order.
pub fn overlapping_pairs_between(a: &[Aabb], b: &[Aabb]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for_each_overlapping_pair_between(a, b, |i, j| {
        out.push((i, j));
        ControlFlow::Continue(())
    });
    out.sort_unstable();
    out
}

/// Calls `visit(i, j)` for every `a[i]` overlapping `b[j]`, in a deterministic order, until it
/// returns `Break`.
pub fn for_each_overlapping_pair_between(
    a: &[Aabb],
    b: &[Aabb],
    mut visit: impl FnMut(usize, usize) -> ControlFlow<()>,
) {
    // Items tagged by set: (set, index).
    let mut order: Vec<(usize, usize)> = (0..a.len()).map(|i| (0, i)).collect();
    order.extend((0..b.len()).map(|j| (1, j)));
    let get = |&(s, i): &(usize, usize)| if s == 0 { &a[i] } else { &b[i] };
    order.sort_by(|p, q| get(p).min_x.total_cmp(&get(q).min_x).then(p.cmp(q)));
    let mut active: [Vec<usize>; 2] = [Vec::new(), Vec::new()];
    for item in &order {
        let (s, i) = *item;
        let bx = get(item);
        let other = 1 - s;
        let set_other = if other == 0 { a } else { b };
        let list = &mut active[other];
        let mut k = 0;
        while k < list.len() {
            let j = list[k];
            if set_other[j].max_x < bx.min_x {
                list.swap_remove(k);
                continue;
            }
            if set_other[j].overlaps(bx) {
                let (x, y) = if s == 0 { (i, j) } else { (j, i) };
                if visit(x, y).is_break() {
                    return;
                }
            }
            k += 1;
        }
        active[s].push(i);
    }
}

/// A simple polygon prepared for many exact point-location queries.
///
/// Same answers as [`nonobtuse_exact::point_in_polygon`], but edges whose box cannot reach the
/// query point's height are skipped with a float comparison first.
#[derive(Debug, Clone)]
pub struct PolygonLocator {
    pts: Vec<Point>,
    boxes: Vec<Aabb>,
}

impl PolygonLocator {
    /// Prepares the polygon with vertices `pts` (either orientation).
    pub fn new(pts: Vec<Point>) -> PolygonLocator {
        let n = pts.len();
        let boxes = (0..n)
            .map(|i| Aabb::of_segment(&pts[i], &pts[(i + 1) % n]))
            .collect();
        PolygonLocator { pts, boxes }
    }

    /// The polygon's vertices.
    pub fn vertices(&self) -> &[Point] {
        &self.pts
    }

    /// Where `p` is: inside, on the boundary, or outside (winding number, exact).
    pub fn locate(&self, p: &Point) -> PolygonPosition {
        let pb = Aabb::of_point(p);
        let n = self.pts.len();
        let mut winding = 0i64;
        for i in 0..n {
            let e = &self.boxes[i];
            // Edges entirely above or below p neither contain p nor change the winding.
            if e.max_y < pb.min_y || e.min_y > pb.max_y {
                continue;
            }
            let u = &self.pts[i];
            let v = &self.pts[(i + 1) % n];
            if u == v {
                continue;
            }
            if e.overlaps(&pb) && on_segment(p, u, v) != SegmentPosition::Off {
                return PolygonPosition::Boundary;
            }
            if u.y() <= p.y() {
                if v.y() > p.y() && orient(u, v, p) == Orientation::CounterClockwise {
                    winding += 1;
                }
            } else if v.y() <= p.y() && orient(u, v, p) == Orientation::Clockwise {
                winding -= 1;
            }
        }
        if winding != 0 {
            PolygonPosition::Inside
        } else {
            PolygonPosition::Outside
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nonobtuse_exact::point_in_polygon;

    fn brute(boxes: &[Aabb]) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        for i in 0..boxes.len() {
            for j in i + 1..boxes.len() {
                if boxes[i].overlaps(&boxes[j]) {
                    out.push((i, j));
                }
            }
        }
        out
    }

    fn lcg(state: &mut u64) -> i64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*state >> 33) % 50) as i64
    }

    #[test]
    fn sweep_matches_all_pairs() {
        let mut s = 7u64;
        let boxes: Vec<Aabb> = (0..300)
            .map(|_| {
                let a = Point::from_i64(lcg(&mut s), lcg(&mut s));
                let b = Point::from_i64(lcg(&mut s) / 5 + a.to_f64().0 as i64, lcg(&mut s));
                Aabb::of_segment(&a, &b)
            })
            .collect();
        assert_eq!(overlapping_pairs(&boxes), brute(&boxes));
        let (left, right) = boxes.split_at(120);
        let mut expected = Vec::new();
        for (i, x) in left.iter().enumerate() {
            for (j, y) in right.iter().enumerate() {
                if x.overlaps(y) {
                    expected.push((i, j));
                }
            }
        }
        assert_eq!(overlapping_pairs_between(left, right), expected);
    }

    #[test]
    fn locator_matches_exact_point_in_polygon() {
        let poly: Vec<Point> = [(0, 0), (10, 0), (10, 10), (5, 3), (0, 10)]
            .iter()
            .map(|&(x, y)| Point::from_i64(x, y))
            .collect();
        let loc = PolygonLocator::new(poly.clone());
        for x in -1..=11 {
            for y in -1..=11 {
                let p = Point::from_i64(x, y);
                assert_eq!(loc.locate(&p), point_in_polygon(&p, &poly), "{p}");
            }
        }
    }
}
