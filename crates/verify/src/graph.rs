//! Rebuilds the planar straight-line graph of a solution, the way the official verifier's
//! arrangement does: all points, the solution's edges, and the boundary and constraint
//! segments inserted by the verifier itself (split at every point lying on them).
//!
//! Unlike the official verifier, crossings and points inside edges are *errors* here, so a
//! valid solution needs no new vertices. Candidate pairs come from a float bounding-box sweep;
//! every decision is exact.

use nonobtuse_exact::{
    Orientation, Point, SegmentIntersection, SegmentPosition, on_segment, orient,
    segment_intersection,
};
use std::ops::ControlFlow;

use nonobtuse_model::geom::{Aabb, for_each_overlapping_pair, for_each_overlapping_pair_between};
use nonobtuse_model::{Instance, Solution};

use crate::order::cmp_points;
use crate::report::{Issue, IssueKind, issue};

/// An undirected edge between canonical vertices `u < v`, with where it came from.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Edge {
    pub u: usize,
    pub v: usize,
    /// Part of the region boundary.
    pub boundary: bool,
    /// Part of a constraint segment.
    pub constraint: bool,
}

/// The graph plus the facts later stages need.
pub(crate) struct Graph {
    /// All points: input points, then Steiner points, then crossing points added by the
    /// verifier (only when edges cross, which is an error).
    pub pts: Vec<Point>,
    /// Number of input points.
    pub n: usize,
    /// Number of input plus Steiner points.
    pub total: usize,
    /// `canon[i]`: smallest index with the same coordinates as point `i`.
    pub canon: Vec<usize>,
    /// Unique edges, sorted by `(u, v)`.
    pub edges: Vec<Edge>,
    /// Boundary pieces directed counter-clockwise (the region is on their left).
    pub ccw_boundary: Vec<(usize, usize)>,
}

impl Graph {
    /// Index of the edge `{a, b}` if present.
    pub fn find(&self, a: usize, b: usize) -> Option<usize> {
        let key = (a.min(b), a.max(b));
        self.edges.binary_search_by(|e| (e.u, e.v).cmp(&key)).ok()
    }
}

/// A straight piece to insert: a solution edge or a boundary / constraint segment.
struct Piece {
    a: usize,
    b: usize,
    boundary: bool,
    constraint: bool,
    solution: bool,
}

/// Builds the graph and reports duplicate points, bad edge indices, self-loops, points in
/// edge interiors, and crossings.
pub(crate) fn build(inst: &Instance, sol: &Solution, errors: &mut Vec<Issue>) -> Graph {
    let n = inst.points.len();
    let mut pts = inst.points.clone();
    pts.extend(sol.steiner.iter().cloned());
    let total = pts.len();

    // Duplicates: sort exactly, the smallest index of each group stands for it.
    let mut order: Vec<usize> = (0..total).collect();
    order.sort_by(|&a, &b| cmp_points(&pts[a], &pts[b]).then(a.cmp(&b)));
    let mut canon: Vec<usize> = (0..total).collect();
    for w in 1..order.len() {
        let (first, i) = (canon[order[w - 1]], order[w]);
        if pts[first] == pts[i] {
            canon[i] = first;
            errors.push(
                issue(
                    IssueKind::DuplicatePoint,
                    format!("points {first} and {i} are both at {}", pts[i]),
                )
                .points([first, i])
                .at(&pts[i]),
            );
        }
    }

    let mut pieces: Vec<Piece> = Vec::new();
    let k = inst.boundary.len();
    for i in 0..k {
        let (a, b) = (canon[inst.boundary[i]], canon[inst.boundary[(i + 1) % k]]);
        pieces.push(Piece {
            a,
            b,
            boundary: true,
            constraint: false,
            solution: false,
        });
    }
    for c in &inst.constraints {
        let (a, b) = (canon[c[0]], canon[c[1]]);
        pieces.push(Piece {
            a,
            b,
            boundary: false,
            constraint: true,
            solution: false,
        });
    }
    let num_segments = pieces.len();
    for (pos, e) in sol.edges.iter().enumerate() {
        let [a, b] = *e;
        if a >= total || b >= total {
            let bad: Vec<usize> = [a, b].into_iter().filter(|&i| i >= total).collect();
            errors.push(
                issue(
                    IssueKind::EdgeOutOfRange,
                    format!(
                        "edges[{pos}] = ({a}, {b}) names point {} but there are only {total} points \
                         ({n} input + {} Steiner)",
                        bad[0],
                        total - n
                    ),
                )
                .edges([[a, b]]),
            );
            continue;
        }
        if canon[a] == canon[b] {
            let why = if a == b {
                String::new()
            } else {
                format!(" (points {a} and {b} coincide)")
            };
            errors.push(
                issue(
                    IssueKind::SelfLoop,
                    format!("edges[{pos}] = ({a}, {b}) joins a point to itself{why}"),
                )
                .edges([[a, b]])
                .points([a])
                .at(&pts[a]),
            );
            continue;
        }
        pieces.push(Piece {
            a: canon[a],
            b: canon[b],
            boundary: false,
            constraint: false,
            solution: true,
        });
    }

    // Points lying inside pieces.
    let verts: Vec<usize> = (0..total).filter(|&i| canon[i] == i).collect();
    let vboxes: Vec<Aabb> = verts.iter().map(|&i| Aabb::of_point(&pts[i])).collect();
    let pboxes: Vec<Aabb> = pieces
        .iter()
        .map(|p| Aabb::of_segment(&pts[p.a], &pts[p.b]))
        .collect();
    let mut inner: Vec<Vec<usize>> = vec![Vec::new(); pieces.len()];
    for_each_overlapping_pair_between(&pboxes, &vboxes, |pi, vi| {
        let (p, w) = (&pieces[pi], verts[vi]);
        if w != p.a
            && w != p.b
            && on_segment(&pts[w], &pts[p.a], &pts[p.b]) == SegmentPosition::Interior
        {
            inner[pi].push(w);
        }
        ControlFlow::Continue(())
    });

    // Segments split at their inner points.
    let mut raw: Vec<Raw> = Vec::new();
    for (si, p) in pieces[..num_segments].iter().enumerate() {
        let chain = along(&pts, p.a, p.b, &inner[si]);
        for w in chain.windows(2) {
            raw.push(Raw::new(w[0], w[1], p.boundary, p.constraint, Vec::new()));
        }
    }
    let mut segment_pieces: Vec<(usize, usize)> = raw.iter().map(Raw::key).collect();
    segment_pieces.sort_unstable();
    for (pi, p) in pieces.iter().enumerate().skip(num_segments) {
        debug_assert!(p.solution);
        // Listing a boundary or constraint segment unsplit (or any run of collinear segment
        // pieces) is harmless, as in the official arrangement: the pieces are there already.
        if !inner[pi].is_empty()
            && along(&pts, p.a, p.b, &inner[pi]).windows(2).all(|w| {
                segment_pieces
                    .binary_search(&(w[0].min(w[1]), w[0].max(w[1])))
                    .is_ok()
            })
        {
            continue;
        }
        for &w in &inner[pi] {
            errors.push(
                issue(
                    IssueKind::TJunction,
                    format!(
                        "point {w} at {} lies inside edge ({}, {})",
                        pts[w], p.a, p.b
                    ),
                )
                .points([w])
                .edges([[p.a, p.b]])
                .at(&pts[w]),
            );
        }
        raw.push(Raw::new(p.a, p.b, false, false, inner[pi].clone()));
    }
    let mut raw = dedup(raw);

    // Like the official arrangement, split edges where they cross (at new vertices) and where
    // points lie inside them, so the faces stay meaningful even for broken solutions.
    let crossings = report_crossings(&pts, &raw, errors);
    if !crossings.is_empty() {
        let mut sorted: Vec<usize> = (0..total).filter(|&i| canon[i] == i).collect();
        sorted.sort_by(|&a, &b| cmp_points(&pts[a], &pts[b]));
        let mut cps: Vec<Point> = crossings.iter().map(|c| c.2.clone()).collect();
        cps.sort_by(cmp_points);
        cps.dedup();
        let mut ids = Vec::with_capacity(cps.len());
        for cp in &cps {
            match sorted.binary_search_by(|&v| cmp_points(&pts[v], cp)) {
                Ok(k) => ids.push(sorted[k]),
                Err(_) => {
                    ids.push(pts.len());
                    pts.push(cp.clone());
                    canon.push(canon.len());
                }
            }
        }
        for (i, j, cp) in crossings {
            let id = ids[cps
                .binary_search(&cp)
                .expect("invariant: crossing point listed")];
            raw[i].inner.push(id);
            raw[j].inner.push(id);
        }
    }
    let mut split = Vec::with_capacity(raw.len());
    for r in raw {
        if r.inner.is_empty() {
            split.push(r);
            continue;
        }
        let chain = along(&pts, r.from, r.to, &r.inner);
        for w in chain.windows(2) {
            split.push(Raw::new(w[0], w[1], r.boundary, r.constraint, Vec::new()));
        }
    }
    let raw = dedup(split);
    let ccw_boundary = raw
        .iter()
        .filter(|r| r.boundary)
        .map(|r| (r.from, r.to))
        .collect();
    let edges = raw
        .iter()
        .map(|r| Edge {
            u: r.from.min(r.to),
            v: r.from.max(r.to),
            boundary: r.boundary,
            constraint: r.constraint,
        })
        .collect();
    Graph {
        pts,
        n,
        total,
        canon,
        edges,
        ccw_boundary,
    }
}

/// An edge while the graph is being built: boundary pieces keep their counter-clockwise
/// direction `from → to`; `inner` lists vertices where it must still be split.
struct Raw {
    from: usize,
    to: usize,
    boundary: bool,
    constraint: bool,
    inner: Vec<usize>,
}

impl Raw {
    fn new(from: usize, to: usize, boundary: bool, constraint: bool, inner: Vec<usize>) -> Raw {
        Raw {
            from,
            to,
            boundary,
            constraint,
            inner,
        }
    }
    fn key(&self) -> (usize, usize) {
        (self.from.min(self.to), self.from.max(self.to))
    }
}

/// One entry per undirected edge, sorted by key; a boundary direction wins.
fn dedup(mut raw: Vec<Raw>) -> Vec<Raw> {
    raw.sort_by_key(|r| (r.key(), !r.boundary));
    let mut out: Vec<Raw> = Vec::with_capacity(raw.len());
    for r in raw {
        match out.last_mut() {
            Some(last) if last.key() == r.key() => {
                last.constraint |= r.constraint;
                last.inner.extend(r.inner);
                last.inner.sort_unstable();
                last.inner.dedup();
            }
            _ => out.push(r),
        }
    }
    out
}

/// `a`, the points `inner` (on segment ab) and `b`, in order from `a` to `b`.
fn along(pts: &[Point], a: usize, b: usize, inner: &[usize]) -> Vec<usize> {
    let mut chain = inner.to_vec();
    chain.push(a);
    chain.push(b);
    // Along a line, lexicographic order is the order along the segment.
    chain.sort_by(|&x, &y| cmp_points(&pts[x], &pts[y]));
    chain.dedup();
    if cmp_points(&pts[a], &pts[b]) == std::cmp::Ordering::Greater {
        chain.reverse();
    }
    chain
}

fn describe(e: &Raw) -> &'static str {
    if e.boundary {
        "boundary segment"
    } else if e.constraint {
        "constraint segment"
    } else {
        "edge"
    }
}

/// Pairs of edges that cross in their interiors. Edges sharing an endpoint cannot cross, and
/// collinear overlaps always put an endpoint inside the other edge (a T-junction, already
/// reported), so only proper crossings are left to find.
fn report_crossings(
    pts: &[Point],
    edges: &[Raw],
    errors: &mut Vec<Issue>,
) -> Vec<(usize, usize, Point)> {
    let boxes: Vec<Aabb> = edges
        .iter()
        .map(|e| Aabb::of_segment(&pts[e.from], &pts[e.to]))
        .collect();
    let mut found = Vec::new();
    for_each_overlapping_pair(&boxes, |i, j| {
        let (e, f) = (&edges[i], &edges[j]);
        let ([eu, ev], [fu, fv]) = ([e.key().0, e.key().1], [f.key().0, f.key().1]);
        if eu == fu || eu == fv || ev == fu || ev == fv {
            return ControlFlow::Continue(());
        }
        if !crosses_properly(&pts[eu], &pts[ev], &pts[fu], &pts[fv]) {
            return ControlFlow::Continue(());
        }
        if let SegmentIntersection::Proper(at) =
            segment_intersection(&pts[eu], &pts[ev], &pts[fu], &pts[fv])
        {
            let segment = [e, f].into_iter().find(|x| x.boundary || x.constraint);
            let kind = if segment.is_some() {
                IssueKind::UncoveredSegment
            } else {
                IssueKind::Crossing
            };
            let message = match segment {
                Some(s) => {
                    let other = if std::ptr::eq(s, e) { f } else { e };
                    format!(
                        "{} ({}, {}) is not covered by edges: {} ({}, {}) crosses it at {at}",
                        describe(s),
                        s.key().0,
                        s.key().1,
                        describe(other),
                        other.key().0,
                        other.key().1
                    )
                }
                None => format!("edges ({eu}, {ev}) and ({fu}, {fv}) cross at {at}"),
            };
            errors.push(issue(kind, message).edges([[eu, ev], [fu, fv]]).at(&at));
            found.push((i, j, at));
            if found.len() >= MAX_CROSSINGS {
                errors.push(issue(
                    IssueKind::Crossing,
                    format!("more crossings not listed (stopped after {MAX_CROSSINGS})"),
                ));
                return ControlFlow::Break(());
            }
        }
        ControlFlow::Continue(())
    });
    found
}

/// Segments ab and cd cross at a point interior to both. Exits at the first flat or
/// same-side orientation: in a triangulation most candidate pairs are decided by one or two
/// orientations, and exact zeros (collinear points are common) are the expensive ones.
fn crosses_properly(a: &Point, b: &Point, c: &Point, d: &Point) -> bool {
    let side = |p: &Point, q: &Point, r: &Point| match orient(p, q, r) {
        Orientation::CounterClockwise => 1i8,
        Orientation::Clockwise => -1,
        Orientation::Collinear => 0,
    };
    let o1 = side(a, b, c);
    if o1 == 0 {
        return false;
    }
    let o2 = side(a, b, d);
    if o2 != -o1 {
        return false;
    }
    let o3 = side(c, d, a);
    if o3 == 0 {
        return false;
    }
    side(c, d, b) == -o3
}

/// Crossings listed (and split) at most; past this the solution is hopeless anyway, and
/// stopping bounds the time spent on adversarial files.
const MAX_CROSSINGS: usize = 10_000;
