//! Owns the geometry the instance reader and the verifier share: float bounding boxes to find
//! candidate pairs quickly (exact predicates decide afterwards), a point-in-polygon locator,
//! and exact sums of cross products that keep integer terms apart ([`cross`], [`ExactSum`]).
//! A polygon's area is `nonobtuse_exact::polygon_area2`'s.
//!
//! Boxes are widened so that they always contain the exact geometry, even though the float
//! approximations of rational coordinates are rounded: a pair that is *not* reported provably
//! does not meet, and every reported pair is then decided with exact predicates.

use std::ops::ControlFlow;

use nonobtuse_exact::{
    BigInt, BigRational, Orientation, Point, PolygonPosition, SegmentPosition, on_segment, orient,
};
use num_traits::{One, ToPrimitive};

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
///
/// Small boxes go into a uniform grid of about one cell per box (a pair is reported in the
/// first cell both occupy); boxes spanning many cells, like long boundary segments, are
/// handled by a sweep over x. A triangulation's edges are short, so this is close to linear.
pub fn for_each_overlapping_pair(
    boxes: &[Aabb],
    visit: impl FnMut(usize, usize) -> ControlFlow<()>,
) {
    pairs_core(boxes, None, visit);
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
/// returns `Break`. Same method as [`for_each_overlapping_pair`].
pub fn for_each_overlapping_pair_between(
    a: &[Aabb],
    b: &[Aabb],
    mut visit: impl FnMut(usize, usize) -> ControlFlow<()>,
) {
    let mut all = a.to_vec();
    all.extend_from_slice(b);
    let tags: Vec<bool> = (0..all.len()).map(|i| i >= a.len()).collect();
    let na = a.len();
    // In the combined list, every cross pair has its `a` index first.
    pairs_core(&all, Some(&tags), |i, j| visit(i, j - na));
}

/// Boxes spanning more grid cells than this are swept instead.
const MAX_CELLS_PER_BOX: usize = 16;

/// Reports overlapping pairs `i < j`; with `tags`, only pairs whose tags differ.
fn pairs_core(
    boxes: &[Aabb],
    tags: Option<&[bool]>,
    mut visit: impl FnMut(usize, usize) -> ControlFlow<()>,
) {
    let n = boxes.len();
    let wanted = |i: usize, j: usize| tags.is_none_or(|t| t[i] != t[j]);
    let finite = |b: &Aabb| {
        b.min_x.is_finite() && b.max_x.is_finite() && b.min_y.is_finite() && b.max_y.is_finite()
    };
    let (mut x0, mut y0, mut x1, mut y1) = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    for b in boxes.iter().filter(|b| finite(b)) {
        x0 = x0.min(b.min_x);
        y0 = y0.min(b.min_y);
        x1 = x1.max(b.max_x);
        y1 = y1.max(b.max_y);
    }
    let g = ((n as f64).sqrt().ceil() as usize).clamp(1, 2048);
    let (w, h) = ((x1 - x0) / g as f64, (y1 - y0) / g as f64);
    let all: Vec<usize> = (0..n).collect();
    if n < 64 || !(w > 0.0 && h > 0.0 && w.is_finite() && h.is_finite()) {
        sweep(boxes, &all, &wanted, &mut visit);
        return;
    }
    let cell =
        |v: f64, lo: f64, size: f64| (((v - lo) / size).floor().max(0.0) as usize).min(g - 1);
    let mut range = vec![[0usize; 4]; n];
    let mut big = Vec::new();
    let mut cells: Vec<Vec<usize>> = vec![Vec::new(); g * g];
    for (i, b) in boxes.iter().enumerate() {
        if !finite(b) {
            big.push(i);
            continue;
        }
        let r = [
            cell(b.min_x, x0, w),
            cell(b.max_x, x0, w),
            cell(b.min_y, y0, h),
            cell(b.max_y, y0, h),
        ];
        if (r[1] - r[0] + 1) * (r[3] - r[2] + 1) > MAX_CELLS_PER_BOX {
            big.push(i);
            continue;
        }
        range[i] = r;
        for cy in r[2]..=r[3] {
            for cx in r[0]..=r[1] {
                cells[cy * g + cx].push(i);
            }
        }
    }
    for cy in 0..g {
        for cx in 0..g {
            let list = &cells[cy * g + cx];
            for (k, &i) in list.iter().enumerate() {
                for &j in &list[k + 1..] {
                    // Report each pair once: in the first cell both boxes occupy.
                    let first = (range[i][0].max(range[j][0]), range[i][2].max(range[j][2]));
                    if first == (cx, cy)
                        && wanted(i, j)
                        && boxes[i].overlaps(&boxes[j])
                        && visit(i.min(j), i.max(j)).is_break()
                    {
                        return;
                    }
                }
            }
        }
    }
    if big.is_empty() {
        return;
    }
    // Big boxes against everything by a sweep in which small boxes only meet open big ones.
    let mut is_big = vec![false; n];
    for &i in &big {
        is_big[i] = true;
    }
    let mut order = all;
    order.sort_by(|&i, &j| boxes[i].min_x.total_cmp(&boxes[j].min_x).then(i.cmp(&j)));
    let mut open_big: Vec<usize> = Vec::new();
    let mut open_small: Vec<usize> = Vec::new();
    for &i in &order {
        let b = &boxes[i];
        let lists: &mut [&mut Vec<usize>] = if is_big[i] {
            &mut [&mut open_big, &mut open_small]
        } else {
            &mut [&mut open_big]
        };
        for list in lists.iter_mut() {
            let mut k = 0;
            while k < list.len() {
                let j = list[k];
                if boxes[j].max_x < b.min_x {
                    list.swap_remove(k);
                    continue;
                }
                if wanted(i, j) && boxes[j].overlaps(b) && visit(i.min(j), i.max(j)).is_break() {
                    return;
                }
                k += 1;
            }
        }
        if is_big[i] {
            open_big.push(i);
        } else {
            open_small.push(i);
        }
    }
}

/// Sweep over x: sort by `min_x`, keep the boxes still open, test the new box against them.
fn sweep(
    boxes: &[Aabb],
    items: &[usize],
    wanted: &dyn Fn(usize, usize) -> bool,
    visit: &mut impl FnMut(usize, usize) -> ControlFlow<()>,
) {
    let mut order = items.to_vec();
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
            if wanted(i, j) && boxes[j].overlaps(b) && visit(i.min(j), i.max(j)).is_break() {
                return;
            }
            k += 1;
        }
        active.push(i);
    }
}

/// A simple polygon prepared for many exact point-location queries.
///
/// Same answers as [`nonobtuse_exact::point_in_polygon`] (winding number, exact), in time that
/// grows with the edges near the query's height rather than with the polygon: the edges are
/// listed per horizontal band of their float boxes, and float boxes that contain the exact
/// vertices and query settle most comparisons (an edge wholly left of the query cannot change
/// the winding number; one wholly right of it that spans the query's height changes it by its
/// direction). Only edges whose box contains the query's x need an exact orientation test.
/// The verifier locates every Steiner point: with 10,000 boundary vertices and 30,000 points a
/// scan of every edge per query took seconds.
#[derive(Debug, Clone)]
pub struct PolygonLocator {
    pts: Vec<Point>,
    /// Each vertex's box (contains it exactly).
    vboxes: Vec<Aabb>,
    /// Each edge's box.
    boxes: Vec<Aabb>,
    /// Non-degenerate edges by band: band `k` covers `[y0 + k·h, y0 + (k + 1)·h]`, and an edge
    /// is listed in every band its box meets. One band (all edges) when the boxes are unbounded.
    bands: Vec<Vec<u32>>,
    y0: f64,
    h: f64,
}

/// Edge entries per polygon vertex the bands may hold (bands are merged until they fit).
const MAX_BAND_ENTRIES: usize = 48;

impl PolygonLocator {
    /// Prepares the polygon with vertices `pts` (either orientation).
    pub fn new(pts: Vec<Point>) -> PolygonLocator {
        let n = pts.len();
        let vboxes: Vec<Aabb> = pts.iter().map(Aabb::of_point).collect();
        let boxes: Vec<Aabb> = (0..n)
            .map(|i| Aabb::of_segment(&pts[i], &pts[(i + 1) % n]))
            .collect();
        let edges: Vec<u32> = (0..n)
            .filter(|&i| pts[i] != pts[(i + 1) % n])
            .map(|i| i as u32)
            .collect();
        let y0 = boxes.iter().map(|b| b.min_y).fold(f64::INFINITY, f64::min);
        let y1 = boxes
            .iter()
            .map(|b| b.max_y)
            .fold(f64::NEG_INFINITY, f64::max);
        let mut bands_n = ((n as f64).sqrt() * 4.0).ceil() as usize;
        if !(y0.is_finite() && y1.is_finite() && y1 > y0) || n < 32 {
            bands_n = 1;
        }
        loop {
            let h = if bands_n > 1 {
                (y1 - y0) / bands_n as f64
            } else {
                f64::INFINITY
            };
            let band = |y: f64| (((y - y0) / h).floor().max(0.0) as usize).min(bands_n - 1);
            let entries: usize = if bands_n == 1 {
                edges.len()
            } else {
                edges
                    .iter()
                    .map(|&e| band(boxes[e as usize].max_y) - band(boxes[e as usize].min_y) + 1)
                    .sum()
            };
            if bands_n > 1 && entries > MAX_BAND_ENTRIES * n.max(1) {
                bands_n /= 2;
                continue;
            }
            let mut bands = vec![Vec::new(); bands_n];
            for &e in &edges {
                let b = &boxes[e as usize];
                let (lo, hi) = if bands_n == 1 {
                    (0, 0)
                } else {
                    (band(b.min_y), band(b.max_y))
                };
                for list in &mut bands[lo..=hi] {
                    list.push(e);
                }
            }
            return PolygonLocator {
                pts,
                vboxes,
                boxes,
                bands,
                y0,
                h,
            };
        }
    }

    /// The polygon's vertices.
    pub fn vertices(&self) -> &[Point] {
        &self.pts
    }

    /// Where `p` is: inside, on the boundary, or outside (winding number, exact).
    pub fn locate(&self, p: &Point) -> PolygonPosition {
        let pb = Aabb::of_point(p);
        let n = self.pts.len();
        let nb = self.bands.len();
        let band = |y: f64| {
            if nb == 1 || y.is_nan() {
                0
            } else {
                (((y - self.y0) / self.h).floor().max(0.0) as usize).min(nb - 1)
            }
        };
        let (lo, hi) = (band(pb.min_y), band(pb.max_y));
        let mut winding = 0i64;
        let mut visit = |i: usize| -> Option<PolygonPosition> {
            let e = &self.boxes[i];
            // Edges entirely above or below p neither contain p nor change the winding.
            if e.max_y < pb.min_y || e.min_y > pb.max_y {
                return None;
            }
            let (iu, iv) = (i, (i + 1) % n);
            let (u, v) = (&self.pts[iu], &self.pts[iv]);
            if e.overlaps(&pb) && on_segment(p, u, v) != SegmentPosition::Off {
                return Some(PolygonPosition::Boundary);
            }
            // Wholly left of p: p is right of an upward edge and left of a downward one, so
            // neither counts.
            if e.max_x < pb.min_x {
                return None;
            }
            let right = e.min_x > pb.max_x;
            if self.y_le(iu, p, &pb) {
                if !self.y_le(iv, p, &pb)
                    && (right || orient(u, v, p) == Orientation::CounterClockwise)
                {
                    winding += 1;
                }
            } else if self.y_le(iv, p, &pb) && (right || orient(u, v, p) == Orientation::Clockwise)
            {
                winding -= 1;
            }
            None
        };
        if lo == hi {
            for &i in &self.bands[lo] {
                if let Some(r) = visit(i as usize) {
                    return r;
                }
            }
        } else {
            // p's box meets two bands (it lies on a band border): every edge, once.
            for i in 0..n {
                if self.pts[i] != self.pts[(i + 1) % n]
                    && let Some(r) = visit(i)
                {
                    return r;
                }
            }
        }
        if winding != 0 {
            PolygonPosition::Inside
        } else {
            PolygonPosition::Outside
        }
    }

    /// Vertex `i`'s y is at most p's, from the boxes when they are apart, else exactly.
    fn y_le(&self, i: usize, p: &Point, pb: &Aabb) -> bool {
        let b = &self.vboxes[i];
        if b.max_y < pb.min_y {
            true
        } else if b.min_y > pb.max_y {
            false
        } else {
            self.pts[i].y() <= p.y()
        }
    }
}

/// `a.x·b.y − a.y·b.x` exactly, with an `i128` path for integer points and a single
/// reduction otherwise (`BigRational` arithmetic would reduce after every operation).
pub fn cross(a: &Point, b: &Point) -> BigRational {
    if let (Some([ax, ay]), Some([bx, by])) = (small(a), small(b)) {
        let v = ax as i128 * by as i128 - ay as i128 * bx as i128;
        return BigRational::from_integer(BigInt::from(v));
    }
    let (p, q) = (a.x().numer(), a.x().denom());
    let (t, u) = (a.y().numer(), a.y().denom());
    let (v, w) = (b.x().numer(), b.x().denom());
    let (r, s) = (b.y().numer(), b.y().denom());
    BigRational::new(p * r * u * w - t * v * q * s, q * s * u * w)
}

/// Both coordinates as integers below 2^62 in magnitude (so products fit in `i128`).
fn small(p: &Point) -> Option<[i64; 2]> {
    if !p.is_integral() {
        return None;
    }
    let x = p.x().numer().to_i64()?;
    let y = p.y().numer().to_i64()?;
    const LIMIT: i64 = 1 << 62;
    (x.abs() < LIMIT && y.abs() < LIMIT).then_some([x, y])
}

/// Sums exact values, keeping integers apart so that the common integer terms never pay for
/// a gcd.
#[derive(Debug, Default)]
pub struct ExactSum {
    int: BigInt,
    frac: BigRational,
}

impl ExactSum {
    /// Adds `v`.
    pub fn add(&mut self, v: BigRational) {
        if v.denom().is_one() {
            self.int += v.numer();
        } else {
            self.frac += v;
        }
    }

    /// The total.
    pub fn total(self) -> BigRational {
        self.frac + BigRational::from_integer(self.int)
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

    /// Histogram polygons (many edges at every height, the locator's worst case) and star
    /// polygons, queried at vertices, edge points, random rationals and points just off the
    /// edges: the banded locator answers as the plain exact scan does.
    #[test]
    fn banded_locator_matches_exact_point_in_polygon() {
        let mut s = 11u64;
        let mut next = |m: i64| -> i64 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 33) as i64) % m
        };
        for round in 0..12 {
            let poly: Vec<Point> = if round % 2 == 0 {
                let cols = 20 + next(60);
                let mut h: Vec<i64> = Vec::new();
                for i in 0..cols {
                    let mut v = 1 + next(200);
                    while i > 0 && v == h[i as usize - 1] {
                        v = 1 + next(200);
                    }
                    h.push(v);
                }
                let mut pts = vec![(0, 0), (cols * 4, 0), (cols * 4, h[cols as usize - 1])];
                for i in (1..cols).rev() {
                    pts.push((i * 4, h[i as usize]));
                    pts.push((i * 4, h[i as usize - 1]));
                }
                pts.push((0, h[0]));
                pts.into_iter()
                    .map(|(x, y)| Point::from_i64(x, y))
                    .collect()
            } else {
                let k = 40 + next(100) as usize;
                (0..k)
                    .map(|i| {
                        let a = i as f64 / k as f64 * std::f64::consts::TAU;
                        let r = 50.0 + next(100) as f64;
                        Point::from_i64((r * a.cos()).round() as i64, (r * a.sin()).round() as i64)
                    })
                    .collect()
            };
            let loc = PolygonLocator::new(poly.clone());
            let mut queries: Vec<Point> = poly.clone();
            for i in 0..poly.len() {
                let (a, b) = (&poly[i], &poly[(i + 1) % poly.len()]);
                queries.push(Point::midpoint(a, b));
                let (ax, ay) = a.to_f64();
                let (bx, by) = b.to_f64();
                // Just off the edge's midpoint on either side.
                let (mx, my) = ((ax + bx) / 2.0, (ay + by) / 2.0);
                for d in [-1, 1] {
                    queries.push(
                        Point::from_ratios(
                            (mx * 1000.0).round() as i64 + d,
                            1000,
                            (my * 1000.0).round() as i64 - d,
                            1000,
                        )
                        .unwrap(),
                    );
                }
            }
            for _ in 0..400 {
                queries.push(
                    Point::from_ratios(next(50_000) - 5_000, 97, next(50_000) - 20_000, 89)
                        .unwrap(),
                );
            }
            for p in &queries {
                assert_eq!(
                    loc.locate(p),
                    point_in_polygon(p, &poly),
                    "round {round}: {p}"
                );
            }
        }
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
